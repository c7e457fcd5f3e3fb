"""Sound-alike correction of transcripts against the command vocabulary (no Whisper model needed)."""

from __future__ import annotations

import pytest

from saygrasp.eval.slots import load_corpus, slots_match
from saygrasp.language import parse
from saygrasp.speech.correction import (
    TranscriptCorrector, phonetic_key, pinyin, sound_distance_en, sound_distance_zh,
)


@pytest.fixture(scope="module")
def corrector(library):
    return TranscriptCorrector(library)


def test_phonetic_key_ignores_word_boundaries_and_voicing():
    assert phonetic_key("big cup") == phonetic_key("pick up")
    assert phonetic_key("read") == phonetic_key("red")
    assert sound_distance_en("banaba", "banana") < 0.25


def test_pinyin_distance():
    assert pinyin("柠檬") == ["ning", "meng"]
    assert sound_distance_zh(["ta", "qi"], ["na", "qi"]) == pytest.approx(0.25)
    assert sound_distance_zh(["ping", "guo"], ["ping", "guo"]) == 0.0


def test_misheard_english_command_is_corrected(corrector):
    out = corrector.correct("big cup the read apple", "en")
    assert out.text == "pick up the red apple"
    assert ("big cup", "pick up") in out.changes and ("read", "red") in out.changes
    assert corrector.correct("could you big cup the bowl", "en").text == "could you pick up the bowl"
    assert corrector.correct("give me the yelow cup", "en").text == "give me the yellow cup"
    assert corrector.correct("Pick up the banaba.", "en").text == "Pick up the banana."


def test_correct_sentences_are_left_alone(corrector):
    for text in ("pick up the red apple", "the big cup", "big cup", "then pick up the apple",
                 "I love bananas", "grab the pen lying next to the notebook"):
        out = corrector.correct(text, "en")
        assert out.text == text and not out.changed, out
    assert not corrector.correct("把桌子上的那个红色的苹果放在我的前面", "zh").changed


def test_real_unknown_objects_are_not_turned_into_library_objects(corrector):
    # "saucer" and 锤子 (hammer) are real words the library lacks: they must stay unknown.
    assert corrector.correct("put the apple on the saucer", "en").text == "put the apple on the saucer"
    assert corrector.correct("拿起锤子", "zh").text == "拿起锤子"
    # Colours / ordinals are only conjured where a noun follows ("my thirst." stays).
    assert "first" not in corrector.correct("quench my thirst.", "en").text


def test_mandarin_action_sound_alike(corrector):
    assert corrector.correct("它起书。", "zh").text == "拿起书。"
    assert not corrector.correct("最大的", "zh").changed


@pytest.mark.parametrize("language", ["en", "zh"])
def test_correction_never_breaks_a_written_corpus_command(corrector, library, language):
    """Correct text must survive the correction: every corpus command keeps its parse (a few
    changes happen, e.g. Traditional characters or a foreign sentence, but none breaks a slot)."""
    from pathlib import Path

    entries = load_corpus(Path(__file__).parent / "data" / f"commands_{language}.yaml")
    changed = [(e, corrector.correct(e["text"], language)) for e in entries]
    changed = [(e, c) for e, c in changed if c.changed]
    assert len(changed) <= 0.03 * len(entries), [c.text for _, c in changed]
    broken = [c.text for e, c in changed if not slots_match(e, parse(c.text, library, language=language))]
    assert not broken


def test_second_guesses_need_a_named_object_and_skip_unknown_real_objects(library):
    """The recogniser's fallback policy (other language, n-best), without loading Whisper."""
    from saygrasp.speech.recognizer import Recognizer, _no_command, _plausible_command, _Reading

    rec = Recognizer()  # the model loads lazily: never here

    def reading(text, language="en"):
        return rec._finish_reading(_Reading(language, text, text, (), 0.5), library)

    assert _no_command(reading("Big hut mackloss is terrible."))  # noise: look for another reading
    assert not _no_command(reading("Grab a note."))  # an unknown real object: the user said it
    assert not _no_command(reading("拿起锤子", "zh"))
    assert not _no_command(reading("pick up the apple or the banana"))  # ambiguous is a fair question
    assert _plausible_command(reading("Pick up the closest apple."))
    assert not _plausible_command(reading("把桌子上的放在上面。", "zh"))  # no named object
    assert rec._model is None
