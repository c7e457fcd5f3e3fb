"""Tokenizer repair, sound-alike candidates, teacher-forced scores and the n-best rescoring (real Whisper
base, loaded once)."""

from __future__ import annotations

import numpy as np
import pytest

from saygrasp.speech import load_audio
from saygrasp.speech.acoustic import encoder_frames, score_texts
from saygrasp.speech.candidates import CandidateGenerator, MandarinCandidateGenerator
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


def test_mandarin_candidates_keep_known_words_whole(library):
    gen = MandarinCandidateGenerator(library)
    assert "拿起最前面的碗。" in gen.candidates("拿起灰线面的碗。")  # hui xian mian ~ zui qian mian
    cands = gen.candidates("把海绵放在绵子后面。")
    assert cands and all(c.startswith("把") and "放在" in c for c in cands)  # 放在 is never split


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


# Recordings where a second guess had to decide (en-joe; noise seed: white noise at 10 dB), then a
# sample of noisy corpus recordings (every 40th command, one noise draw each).
RESCORED = [("pick up the sponge behind the bowl", None), ("pick up the white one behind the bowl", 1),
            ("lift the bowl", 5), ("get the blue book behind the phone", 5), ("grab this phone", None),
            ("hand me the kettle", None)]
# Set on an AMD EPYC (CTranslate2 with oneDNN) when the recogniser also rescored sound-alikes itself
# (9 right, 4 confidently wrong; the free decode 7 and 4); the n-best alone still meets them. One
# recording's reading turns on the CPU's int8 rounding, so they are counts, not a transcript.
RESCORED_RIGHT, RESCORED_WRONG = 8, 5


def test_second_guesses_read_more_noisy_recordings_right_than_the_free_decode(recognizer, library):
    """The recogniser's second guess (the beam's n best, judged by the parser) against the free decode
    alone, on the same recordings:
    more commands read as said, none more acted on wrongly. Counted, since one recording's reading
    turns on the CPU's int8 rounding (tests/speech_accuracy.py)."""
    sample = corpus_sample("en-joe", commands=True, every=40, start=5)
    cases = [Case("en-joe", said, seed) for said, seed in RESCORED]
    cases += [Case("en-joe", said, seed) for seed, said in enumerate(sample)]
    with_guesses = tally(recognizer, library, cases)
    saved = recognizer.rescore
    try:
        recognizer.rescore = False
        free = tally(recognizer, library, cases)
    finally:
        recognizer.rescore = saved
    assert len(cases) == 16, cases
    assert len(with_guesses.right) >= RESCORED_RIGHT and len(with_guesses.wrong) <= RESCORED_WRONG, str(with_guesses)
    assert len(with_guesses.right) > len(free.right) and len(with_guesses.wrong) <= len(free.wrong), \
        f"with the second guesses: {with_guesses}\nthe free decode alone: {free}"
