"""Hear ahead (app/hear_ahead.py): recognition begun at the speaker's first pause is used when the
capture ends with nothing more said, and dropped when the speaker went on."""

from __future__ import annotations

import threading
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from saygrasp.app.hear_ahead import HearAhead
from saygrasp.speech.audio import SAMPLE_RATE, load_audio
from saygrasp.speech.microphone import CHUNK_S, PAUSE_S, Microphone
from saygrasp.speech.transcript import Transcript
from fake_microphone import played_device

RATE = SAMPLE_RATE
DEMO_SCENE = Path(str(resources.files("saygrasp.assets").joinpath("demo_scene.yaml")))


def _voice(seconds: float) -> np.ndarray:
    t = np.arange(int(seconds * RATE)) / RATE
    return 0.3 * np.sin(2 * np.pi * 4 * t) ** 2 * (np.sin(2 * np.pi * 180 * t) + 0.5 * np.sin(2 * np.pi * 360 * t))


def _quiet(seconds: float, seed: int = 0) -> np.ndarray:
    return 0.002 * np.random.default_rng(seed).standard_normal(int(seconds * RATE))


def _capture(*parts: np.ndarray) -> np.ndarray:
    return np.concatenate(parts).astype(np.float32)


class Recognise:
    """Stands in for the recogniser: says which audio it heard (its length), and counts the calls."""

    def __init__(self) -> None:
        self.calls: list[int] = []
        self.release = threading.Event()
        self.release.set()

    def __call__(self, audio) -> Transcript:
        assert self.release.wait(10)
        self.calls.append(len(audio.samples))
        return Transcript(f"{len(audio.samples)} samples", "en", 1.0, 0.9)


def test_the_guess_is_taken_when_only_quiet_follows():
    spoken = _capture(_quiet(0.5), _voice(1.2), _quiet(PAUSE_S + 0.1))
    whole = _capture(spoken, _quiet(0.6, seed=1))
    hear, recognise = HearAhead(), Recognise()
    try:
        hear.start(load_audio(spoken, RATE), recognise)
        got = hear.take(load_audio(whole, RATE))
        assert got is not None and got.text == f"{len(spoken)} samples" and recognise.calls == [len(spoken)]
        assert hear.take(load_audio(whole, RATE)) is None  # taken once
    finally:
        hear.close()


@pytest.mark.parametrize("after", ["speech", "another capture"])
def test_the_guess_is_dropped_when_the_speaker_went_on(after):
    spoken = _capture(_quiet(0.5), _voice(1.2), _quiet(PAUSE_S + 0.1))
    whole = _capture(spoken, _voice(0.8), _quiet(0.9, seed=1)) if after == "speech" else \
        _capture(_quiet(0.4, seed=2), _voice(1.5), _quiet(0.9, seed=3))
    hear, recognise = HearAhead(), Recognise()
    recognise.release.clear()  # still recognising when the capture ends
    try:
        hear.start(load_audio(spoken, RATE), recognise)
        threading.Timer(0.2, recognise.release.set).start()
        assert hear.take(load_audio(whole, RATE)) is None
        assert recognise.calls == [len(spoken)]  # waited for: the recogniser is free for the turn
    finally:
        hear.close()


def test_the_microphone_calls_back_at_each_pause():
    """Two phrases with a pause between them that is longer than PAUSE_S, shorter than end-pointing:
    on_pause is called after each (with the capture so far), and the capture goes on to the end."""
    capture = _capture(_quiet(0.5), _voice(1.0), _quiet(0.55, seed=1), _voice(0.8), _quiet(1.2, seed=2))
    read_at: list[int] = []
    pauses: list[int] = []
    audio = Microphone(_sd=played_device(capture, read_at)).record(on_pause=lambda samples: pauses.append(len(samples)))
    assert len(pauses) == 2, pauses
    first, second = (p / RATE for p in pauses)
    assert 1.5 + PAUSE_S <= first <= 1.5 + PAUSE_S + 4 * CHUNK_S + 0.2  # soon after the first phrase
    assert 2.85 + PAUSE_S <= second <= 2.85 + PAUSE_S + 4 * CHUNK_S + 0.2
    assert len(audio.samples) >= pauses[1] and read_at[-1] / RATE > 2.85 + 0.8  # ended by end-pointing


@pytest.mark.slow
def test_the_session_takes_the_transcript_made_at_the_pause():
    from saygrasp.app.config import PipelineConfig
    from saygrasp.app.session import Session

    session = Session(DEMO_SCENE, config=PipelineConfig(execute=False, speak_questions=False))
    calls: list[int] = []

    def transcribe(audio):
        calls.append(len(audio.samples))
        return Transcript("pick up the banana", "en", 1.0, 0.9)

    session.pipeline.transcribe = transcribe
    try:
        spoken = _capture(_quiet(0.5), _voice(1.2), _quiet(PAUSE_S + 0.1))
        session.paused(spoken)
        result = session.turn(load_audio(_capture(spoken, _quiet(0.6, seed=1)), RATE))
        assert calls == [len(spoken)] and result.heard == "pick up the banana"
        assert result.status not in ("refused", "failed"), result.reason
        # The speaker went on: the whole capture is recognised, once more.
        session.paused(spoken)
        whole = _capture(spoken, _voice(0.8), _quiet(0.9, seed=2))
        session.turn(load_audio(whole, RATE))
        assert calls[1:] == [len(spoken), len(whole)]
    finally:
        session.close()
