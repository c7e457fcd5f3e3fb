"""Tokenizer repair, sound-alike candidates and acoustic rescoring (real Whisper base, loaded once)."""

from __future__ import annotations

import numpy as np
import pytest

from saygrasp.language import parse
from saygrasp.speech import load_audio
from saygrasp.speech.acoustic import encoder_frames, score_texts
from saygrasp.speech.candidates import CandidateGenerator, MandarinCandidateGenerator
from saygrasp.speech.rescoring import UNKNOWN_OBJECT_PRIOR, choose, colour_prior, unknown_object_prior
from saygrasp.speech.tts import speak
from saygrasp.speech.vocabulary import EXAMPLES_EN
from speech_accuracy import Case, corpus_sample, tally


@pytest.fixture(scope="module")
def tokenizer(recognizer):
    from faster_whisper.tokenizer import Tokenizer

    m = recognizer.model
    return Tokenizer(m.hf_tokenizer, m.model.is_multilingual, task="transcribe", language="en")


def test_tokenizer_keeps_whole_words_starting_with_t(tokenizer):
    # The shipped tokenizer.json lost the merge "Ġ t": " the" became [220, 3322].
    assert tokenizer.encode(" the") == [264]
    assert len(tokenizer.encode(" to the table")) == 3
    assert tokenizer.decode(tokenizer.encode(" Pick up the toy block.")) == " Pick up the toy block."


def test_candidates_swap_slot_words_not_actions(library):
    gen = CandidateGenerator(library)
    cands = gen.candidates("Pick up the white box.")
    assert "Pick up the wide box." in cands
    assert not any(c.startswith(("Big", "Back")) for c in cands)  # actions are not swapped for sound-alikes ...
    assert "Put the white box." in cands  # ... only "pick (up)" for "put", which Whisper confuses
    assert "Lift the tall white bottle." in gen.candidates("Lift the toy white bottle.", lambda a, b: a == 9)
    assert "Get the apple on the plate." in gen.candidates("Get me apple on the plate.")
    assert "Pick up the cup." in gen.candidates("Pick up the 2nd cup.")
    assert "Pick up the white box." not in cands  # the transcript itself is no alternative
    # Only the words Whisper was unsure of (characters 12-17: "white") are swapped.
    only = gen.candidates("Pick up the white box.", lambda start, end: start >= 11 and end <= 18)
    assert only and all(c.startswith("Pick up the ") and c.endswith(" box.") for c in only)


def test_grammar_swaps_only_where_whisper_was_unsure(library):
    gen = CandidateGenerator(library)
    assert "Drop the ball in the bowl." in gen.candidates("Drop the ball and the bowl.")
    assert "pick the cup up" not in gen.candidates("put the cup up")  # one way only: "put" is heard well
    sure_of_start = gen.candidates("Pick up the pen beside the phone.", lambda start, end: start >= 8)
    assert not any(c.startswith("Put") for c in sure_of_start)
    unsure_of_and = gen.candidates("Drop the ball and the bowl.", lambda start, end: start == 14)
    assert unsure_of_and == ["Drop the ball in the bowl."]


@pytest.mark.parametrize("said, other", [
    ("put the apple next to the banana on the plate", "Pick up the apple next to the banana on the plate."),
    ("pick up the pen closest to the marker", "Put the pen closest to the marker."),
])
def test_the_scoring_context_favours_neither_pick_up_nor_put(recognizer, tokenizer, said, other):
    # After EXAMPLES_EN ("Pick up ...", "Give me ...") Whisper's prior leans to "Pick up": on en-joe
    # at white noise 10 dB the "put" clip lost to "Pick up ..." (-0.2 to -1.0 nats over five noise
    # draws) and was transcribed so; after the scoring context, with both starts, it wins by 2.0-3.0.
    from pathlib import Path

    from saygrasp.speech.audio import read_mono, resample
    from saygrasp.speech.noise import mix_at_snr, white_noise
    from saygrasp.speech.recordings import Recordings
    from saygrasp.speech.vocabulary import SCORING_EXAMPLES_EN

    folder = Path(__file__).parent / "data" / "recordings" / "en-joe"
    clean, rate = read_mono(Recordings.load(folder).audio_for(said))
    clean = resample(clean, rate, 16000)
    noisy = mix_at_snr(clean, white_noise(len(clean), np.random.default_rng(0)), 10.0, 16000)
    encoding = recognizer.encode(load_audio(noisy, 16000).speech_samples())
    features, encoder_output = encoding.features, encoding.output
    texts = [said[0].upper() + said[1:] + ".", other]

    def margin(context: str) -> float:
        own, alt = score_texts(recognizer.model, encoder_output, features.shape[-1] - 1, tokenizer, texts,
                               tokenizer.encode(" " + context), None)
        return own.logprob - alt.logprob

    if said.startswith("put"):
        assert margin(SCORING_EXAMPLES_EN) > 1.0 and margin(SCORING_EXAMPLES_EN) > margin(EXAMPLES_EN) + 2.0
    else:
        assert margin(SCORING_EXAMPLES_EN) > 10.0  # "pick up" said stays far ahead


def test_mandarin_candidates_keep_known_words_whole(library):
    gen = MandarinCandidateGenerator(library)
    assert "拿起最前面的碗。" in gen.candidates("拿起灰线面的碗。")  # hui xian mian ~ zui qian mian
    cands = gen.candidates("把海绵放在绵子后面。")
    assert cands and all(c.startswith("把") and "放在" in c for c in cands)  # 放在 is never split


def test_colour_prior_uses_declared_colours(library):
    assert colour_prior(parse("pick up the yellow banana", library, "en"), library) == 0.0
    assert colour_prior(parse("pick up the blue banana", library, "en"), library) < 0.0
    assert colour_prior(parse("pick up the banana", library, "en"), library) == 0.0


def test_unknown_object_prior_marks_readings_refused_for_an_object_the_library_lacks(library):
    assert unknown_object_prior(parse("grab this foam", library, "en")) == -UNKNOWN_OBJECT_PRIOR
    assert unknown_object_prior(parse("pick up the cup left of the elephant", library, "en")) == -UNKNOWN_OBJECT_PRIOR
    # The second reference of a place "between" counts too.
    assert unknown_object_prior(parse("put the apple between the bowl and the vase", library, "en")) == -UNKNOWN_OBJECT_PRIOR
    assert unknown_object_prior(parse("grab this phone", library, "en")) == 0.0
    assert unknown_object_prior(parse("hello there", library, "en")) == 0.0  # refused, but no object named
    # The transcript refused for "foam" loses to a command Whisper finds 2 nats less likely, not 5.
    orig, alt = "Grab this foam.", "Grab this phone."

    def parser(text):
        return parse(text, library, "en")

    out = choose(orig, parser(orig), [alt], lambda ts: [-5.0, -7.0], parser, library)
    assert out is not None and out.command.target.object_name == "phone"
    assert choose(orig, parser(orig), [alt], lambda ts: [-5.0, -5.0 - UNKNOWN_OBJECT_PRIOR - 1], parser, library) is None


@pytest.fixture(scope="module")
def wide_box(tmp_path_factory, recognizer):
    path = speak("pick up the wide box", tmp_path_factory.mktemp("a") / "wide.wav", voice="en-us", speed=160)
    audio = load_audio(path)
    encoding = recognizer.encode(audio.speech_samples())
    return encoding.features, encoding.output


def test_acoustic_score_prefers_what_was_said(recognizer, tokenizer, wide_box):
    features, encoder_output = wide_box
    content = features.shape[-1] - 1
    prefix = tokenizer.encode(" " + EXAMPLES_EN)
    texts = ["Pick up the wide box.", "Pick up the white ball.", "Pick up the wide blocks."]
    scores = score_texts(recognizer.model, encoder_output, content, tokenizer, texts, prefix)
    assert [s.text for s in scores] == texts and all(s.tokens > 4 for s in scores)
    assert scores[0].logprob > scores[1].logprob + 2 and scores[0].logprob > scores[2].logprob + 2
    assert all(np.isfinite(s.logprob) and s.logprob < 0 for s in scores)
    assert encoder_frames(content, 1500) < 1500 and encoder_frames(content, 1500, None) == 1500
    # Per-token probabilities map back to the text's characters.
    wide = scores[0].min_prob(12, 16)
    assert 0 < wide <= 1 and scores[0].min_prob(0, 0) == 1.0


def test_choose_switches_only_to_a_likelier_command(library):
    def parser(text):
        return parse(text, library, "en")

    orig = "Pick up the white box."
    # A scorer that prefers the alternative by 3 nats switches; by 0.2 it does not.
    out = choose(orig, parser(orig), ["Pick up the wide box."], lambda ts: [-5.0, -2.0], parser, library)
    assert out is not None and out.text == "Pick up the wide box." and out.command.target.object_name == "wide_box"
    assert choose(orig, parser(orig), ["Pick up the wide box."], lambda ts: [-5.0, -4.8], parser, library) is None
    # The exact (full window) score must agree with the cheap one.
    assert choose(orig, parser(orig), ["Pick up the wide box."], lambda ts: [-5.0, -2.0], parser, library,
                  verify=lambda ts: [-3.0, -4.0]) is None
    out = choose(orig, parser(orig), ["Pick up the wide box."], lambda ts: [-5.0, -2.0], parser, library,
                 verify=lambda ts: [-4.0, -3.0])
    assert out is not None and out.acoustic == -3.0
    # A switch the exact check accepts (by its margin, 1 nat) must also pass the confirmation, when given.
    seen = []
    assert choose(orig, parser(orig), ["Pick up the wide box."], lambda ts: [-5.0, -2.0], parser, library,
                  verify=lambda ts: [-4.0, -3.0], confirm=lambda o, t, m: seen.append((o, t, m)) or False) is None
    assert seen == [(orig, "Pick up the wide box.", 1.0)]
    out = choose(orig, parser(orig), ["Pick up the wide box."], lambda ts: [-5.0, -2.0], parser, library,
                 verify=lambda ts: [-4.0, -3.0], confirm=lambda o, t, m: True)
    assert out is not None and out.acoustic == -3.0
    # A likelier text that is no command is never taken.
    assert choose(orig, parser(orig), ["Pick up the zzz."], lambda ts: [-5.0, -1.0], parser, library) is None


# Where rescoring had to decide (en-joe; noise seed: white noise at 10 dB): "bowl" must not be swapped for
# "ball" after the examples alone ("the deciding check reads the texts after the decoding prompt", a swap
# between two prompt words must win after the prompt too); "boat" (no library object) gives way to "book"
# 2.9 nats below it, within the 3.5-nat prior; "foam" to "phone"; "kettle", which the library lacks,
# stays refused. Then a sample of noisy corpus recordings (every 40th command, one noise draw each).
RESCORED = [("pick up the sponge behind the bowl", None), ("pick up the white one behind the bowl", 1),
            ("lift the bowl", 5), ("get the blue book behind the phone", 5), ("grab this phone", None),
            ("hand me the kettle", None)]
# Measured on an AMD EPYC (CTranslate2 with oneDNN) on these 16: 9 right and 4 confidently wrong with the
# second guesses, 7 right and 4 wrong with the free decode alone ("boat" and "Press the green bottle" stay).
# On that CPU Whisper itself writes "ball" for both "bowl" clips and "foam" stays refused; on Intel (MKL)
# the six above were each read as said.
RESCORED_RIGHT, RESCORED_WRONG = 8, 5


def test_second_guesses_read_more_noisy_recordings_right_than_the_free_decode(recognizer, library):
    """The recogniser's second guesses (n-best rescoring by the parser, acoustic rescoring of
    sound-alikes, the vocabulary-only decode) against the free decode alone, on the same recordings:
    more commands read as said, none more acted on wrongly. Counted, since one recording's reading
    turns on the CPU's int8 rounding (tests/speech_accuracy.py)."""
    sample = corpus_sample("en-joe", commands=True, every=40, start=5)
    cases = [Case("en-joe", said, seed) for said, seed in RESCORED]
    cases += [Case("en-joe", said, seed) for seed, said in enumerate(sample)]
    with_guesses = tally(recognizer, library, cases)
    saved = recognizer.rescore, recognizer.acoustic, recognizer.closed
    try:
        recognizer.rescore = recognizer.acoustic = recognizer.closed = False
        free = tally(recognizer, library, cases)
    finally:
        recognizer.rescore, recognizer.acoustic, recognizer.closed = saved
    assert len(cases) == 16, cases
    assert len(with_guesses.right) >= RESCORED_RIGHT and len(with_guesses.wrong) <= RESCORED_WRONG, str(with_guesses)
    assert len(with_guesses.right) > len(free.right) and len(with_guesses.wrong) <= len(free.wrong), \
        f"with the second guesses: {with_guesses}\nthe free decode alone: {free}"
