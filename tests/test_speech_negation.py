"""A negation lost (or added) by the recogniser is asked about, never acted on (speech/polarity.py).

The alternative generation and the decision without a model (fast), then espeak audio through
Whisper (slow): the reported "pick up the apple, not the red one" is read with its negation or doubted,
and a plain command with no boundary is neither doubted nor costs a scoring."""

from __future__ import annotations

import shutil
import subprocess

import pytest

from saygrasp.language import parse
from saygrasp.speech import vocabulary_prompts
from saygrasp.speech.polarity import (
    NEGATION_MARGIN,
    NEGATION_MARKERS_EN,
    alternatives,
    check_polarity,
    polarity_key,
)
from saygrasp.core.command import slot_key

needs_espeak = pytest.mark.skipif(shutil.which("espeak-ng") is None or shutil.which("sox") is None,
                                  reason="espeak-ng or sox is not installed")


def _texts(heard, language="en"):
    return [a.text for a in alternatives(heard, language)]


# -- generating the rival readings ----------------------------------------------------------------

def test_a_marker_is_inserted_at_a_comma_fragment_with_and_without_a_determiner():
    texts = _texts(["Pick up the apple, red one."])
    assert "Pick up the apple, not red one." in texts
    assert "Pick up the apple, not the red one." in texts
    assert any("except" in t for t in texts) and any("but not" in t for t in texts)
    # Only the boundary gets a marker; the words of the reading are otherwise kept.
    for t in texts:
        assert t.startswith("Pick up the apple, ") and t.endswith("red one.")


def test_a_fragment_with_its_own_determiner_gets_no_second_one():
    texts = _texts(["Grab the mug, the blue one."])
    assert "Grab the mug, not the blue one." in texts
    assert not any("the the" in t for t in texts)


def test_a_new_sentence_takes_a_capitalised_marker():
    texts = _texts(["Pick up the apple. Red one."])
    assert "Pick up the apple. Not red one." in texts


def test_a_heard_marker_is_removed():
    texts = _texts(["Pick up the apple, not the red one."])
    assert "Pick up the apple, the red one." in texts
    assert "Pick up the apple, red one." in texts
    assert not any(" not " in t for t in texts)  # nothing inserted next to the marker already there


def test_every_marker_of_the_table_is_removed_where_heard():
    for marker in NEGATION_MARKERS_EN:
        texts = _texts([f"Give me the cup {marker} the red one."])
        assert "Give me the cup the red one." in texts, marker


def test_no_boundary_and_no_marker_gives_no_alternative():
    assert _texts(["Pick up the red apple."]) == []
    assert _texts(["Put the cup to the left of the bowl."]) == []


def test_alternatives_of_two_heard_texts_are_unique_and_never_a_heard_text():
    heard = ["Pick up the apple, red one.", "Pick up the apple red one"]
    texts = _texts(heard)
    assert len(texts) == len(set(texts))
    assert not set(texts) & set(heard)


def test_mandarin_marker_before_a_de_phrase():
    assert "拿苹果，不要红色的" in _texts(["拿苹果，红色的"], "zh")
    assert "拿苹果不是红色的" in _texts(["拿苹果红色的"], "zh")
    assert "拿苹果，红色的" in _texts(["拿苹果，不要红色的"], "zh")
    assert _texts(["拿起红色的苹果"], "zh") == []


# -- the decision, with a scorer given ----------------------------------------------------------

def _check(library, heard, scores, language="en"):
    """check_polarity with a scorer that returns ``scores[text]`` (unknown texts: very unlikely)."""
    calls = []

    def score(texts):
        calls.append(list(texts))
        return [scores.get(t, -9.0) for t in texts]

    command = parse(heard[0], library, language=language)
    check = check_polarity(heard, command, language, lambda t: parse(t, library, language=language), score, score)
    return check, calls


def test_a_rival_within_the_margin_doubts_the_reading_and_names_both(library):
    heard = "Pick up the apple, red one."
    check, _ = _check(library, [heard], {heard: -0.30, "Pick up the apple, not the red one.": -0.30 - NEGATION_MARGIN / 2})
    doubt = check.doubt()
    assert doubt is not None and doubt.reason == "negation"
    assert "red one" in doubt.message() and "not the red one" in doubt.message() and "again" in doubt.message()


def test_a_rival_beyond_the_margin_leaves_the_reading(library):
    heard = "Pick up the apple, red one."
    check, _ = _check(library, [heard], {heard: -0.30, "Pick up the apple, not the red one.": -0.31 - NEGATION_MARGIN})
    assert check.rival is not None and check.doubt() is None


def test_a_reading_without_boundary_scores_nothing(library):
    check, calls = _check(library, ["Pick up the red apple."], {})
    assert check.rival is None and calls == [] and check.doubt() is None


def test_only_rivals_asking_for_another_object_are_scored(library):
    # "the apple, the red one" and "the apple, red one" ask for the same red apple; a rival is only one
    # that changes the target or the exclusions.
    heard = "Pick up the apple, red one."
    command = parse(heard, library, language="en")
    _, calls = _check(library, [heard], {})
    for batch in calls:
        for text in batch:
            if text != heard:
                assert polarity_key(parse(text, library, language="en")) != polarity_key(command)


def test_a_refused_command_is_not_checked(library):
    check, calls = _check(library, ["Pick up the teapot, red one."], {})
    assert calls == [] and check.doubt() is None


def test_slot_key_tells_an_exclusion_from_a_narrowing(library):
    narrowing = parse("pick up the apple, the red one", library, language="en")
    excluding = parse("pick up the apple, not the red one", library, language="en")
    plain = parse("pick up the apple", library, language="en")
    assert slot_key(narrowing) != slot_key(excluding)
    assert slot_key(excluding) != slot_key(plain)  # same target words; the exclusion differs
    assert slot_key(excluding) == slot_key(parse("pick up the apple, but not the red one", library, language="en"))


# -- through Whisper -----------------------------------------------------------------------------

@pytest.fixture(scope="module")
def prompts(library):
    return vocabulary_prompts(library)


def _espeak(tmp_path, text):
    """As the report reproduced it: espeak-ng's en-us voice at its default speed, resampled by sox to 16 kHz."""
    raw, out = tmp_path / "raw.wav", tmp_path / "say.wav"
    subprocess.run(["espeak-ng", "-v", "en-us", "-w", str(raw), text], check=True, capture_output=True)
    subprocess.run(["sox", str(raw), "-r", "16000", str(out)], check=True, capture_output=True)
    return out


@pytest.mark.slow
@needs_espeak
def test_the_reported_negation_is_read_or_doubted(recognizer, library, prompts, tmp_path):
    transcript = recognizer.transcribe(_espeak(tmp_path, "pick up the apple, not the red one"), prompt=prompts,
                                       library=library)
    command = parse(transcript.text, library, language="en")
    read_with_it = any("red" in e.colours for e in command.exclusions) and "red" not in command.target.colours
    doubted = transcript.status == "unclear" and transcript.doubt == "negation"
    # Whichever reading Whisper makes on this CPU, the command is never acted on as "the red apple": it is
    # read with its exclusion, or the recogniser doubts it, or the parse asks about the words it cannot use.
    assert read_with_it or doubted or command.status == "ambiguous", (transcript, command)
    assert not (command.status == "ok" and not doubted and "red" in command.target.colours)
    if doubted:
        assert "not" in transcript.message and "again" in transcript.message


@pytest.mark.slow
@needs_espeak
def test_a_plain_command_is_not_doubted(recognizer, library, prompts, tmp_path):
    transcript = recognizer.transcribe(_espeak(tmp_path, "pick up the red apple"), prompt=prompts, library=library)
    assert transcript.ok and transcript.doubt == "", transcript
    assert parse(transcript.text, library, language="en").exclusions == ()


def test_a_marker_misheard_as_a_sound_alike_is_replaced_but_no_verb_is():
    assert "Grab the bottle, except the green one." in _texts(["Grab the bottle, accept the green one."])
    assert "Pick up the cup, not the marker." in _texts(["Pick up the cup, hot the marker."])
    assert not any(t.endswith("Not the red banana on the table.") for t in _texts(["Well. Put the red banana on the table."]))


@pytest.mark.parametrize("text", [
    "Pick up the apple, not yellow one.", "hot the marker", "pick up anything but the block",
    "Give me the cup, not the bowel.", "don't pick up the bowel", "pick up the bowel except the red one",
])
def test_a_transcript_correction_never_changes_polarity(library, text):
    """Correction fixes misheard words; adding or removing a 'not' would invert the command instead."""
    from saygrasp.speech.correction import TranscriptCorrector
    from saygrasp.speech.polarity import polarity_words

    corrected = TranscriptCorrector(library).correct(text, "en").text
    assert polarity_words(corrected, "en") == polarity_words(text, "en")


def test_a_marker_misheard_between_two_noun_phrases_gets_a_rival():
    """No comma: "the mug accept the yellow one" (Whisper for "except") is a place a marker can stand."""
    from saygrasp.speech.polarity import alternatives

    texts = [a.text for a in alternatives(["hand me the mug accept the yellow one."], "en")]
    assert "hand me the mug except the yellow one." in texts
    assert not alternatives(["pick up the cup on the plate"], "en")  # function words are never markers
    assert not alternatives(["grab the bowl behind the mug"], "en")
    # Relation words join two phrases by meaning: "beside" sounds like "but not" but is no marker here.
    assert not alternatives(["put the pen beside the phone"], "en")
    assert not alternatives(["move the can near the plate"], "en")
