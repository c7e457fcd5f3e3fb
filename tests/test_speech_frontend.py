"""The noise front-end (SNR estimate, wider speech span in noise) on the committed neural-voice
recordings with the benchmark's noise; no model needed."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from saygrasp.core.errors import AudioError
from saygrasp.speech.audio import SAMPLE_RATE, load_audio, read_mono, resample
from saygrasp.speech.frontend import NOISE_PAD_S, NOISY_SNR_DB, estimate_snr_db, recognition_span
from saygrasp.speech.noise import babble_noise, mix_at_snr, white_noise
from saygrasp.speech.recordings import Recordings

RECORDINGS = Path(__file__).parent / "data" / "recordings"


def _clips(voice: str, n: int) -> list[np.ndarray]:
    files = sorted(Recordings.load(RECORDINGS / voice).files.values())[:n]
    return [resample(*read_mono(p)) for p in files]


@pytest.fixture(scope="module")
def clips() -> list[np.ndarray]:
    return _clips("en-joe", 6) + _clips("zh-baker", 3)


def test_clean_recordings_keep_the_vad_span(clips):
    for x in clips:
        audio = load_audio(x, SAMPLE_RATE)
        assert audio.snr_db > NOISY_SNR_DB + 5  # clean: far from the gate
        assert np.array_equal(audio.speech_samples(), audio.speech_samples(widen_in_noise=False))


@pytest.mark.parametrize("snr", [20, 10, 0])
def test_white_noise_snr_is_estimated(clips, snr):
    rng = np.random.default_rng(snr)
    for x in clips:
        estimate = estimate_snr_db(mix_at_snr(x, white_noise(len(x), rng), snr, SAMPLE_RATE), SAMPLE_RATE)
        assert abs(estimate - snr) < 4  # mix_at_snr measures over the VAD span, this over the clip


def test_noise_widens_the_span_to_what_the_vad_cut(clips):
    rng = np.random.default_rng(0)
    cut = 0
    for x in clips:
        clean = load_audio(x, SAMPLE_RATE)
        noisy = load_audio(mix_at_snr(x, white_noise(len(x), rng), 10, SAMPLE_RATE), SAMPLE_RATE)
        assert noisy.snr_db < NOISY_SNR_DB
        cut += noisy.vad.end < clean.vad.end - 0.02  # the VAD loses the command's weak ending
        start, end = recognition_span(noisy.vad, noisy.snr_db, noisy.duration)
        assert end >= clean.vad.end - 0.02 and start <= clean.vad.start + 0.02
        assert end - start <= noisy.vad.end - noisy.vad.start + 2 * NOISE_PAD_S + 1e-9
        assert 0.0 <= start and end <= noisy.duration
        assert len(noisy.speech_samples()) > len(noisy.speech_samples(widen_in_noise=False))
    assert cut >= len(clips) // 2


def test_babble_counts_as_noise(clips):
    rng = np.random.default_rng(1)
    for k, x in enumerate(clips):
        others = [c for j, c in enumerate(clips) if j != k]
        assert estimate_snr_db(mix_at_snr(x, babble_noise(len(x), others, rng), 10, SAMPLE_RATE), SAMPLE_RATE) < NOISY_SNR_DB


def test_edge_cases(clips):
    assert estimate_snr_db(np.zeros(SAMPLE_RATE, dtype=np.float32), SAMPLE_RATE) == float("inf")
    assert estimate_snr_db(clips[0][:1000], SAMPLE_RATE) == float("inf")  # 60 ms: too short to tell
    steady = np.random.default_rng(0).standard_normal(SAMPLE_RATE).astype(np.float32) * 0.1
    assert estimate_snr_db(steady, SAMPLE_RATE) < 3  # only background
    x = clips[0].copy()
    x[100] = np.inf
    with pytest.raises(AudioError, match="NaN or infinite"):
        load_audio(x, SAMPLE_RATE)
    with pytest.raises(AudioError, match="silent"):
        load_audio(np.zeros(SAMPLE_RATE, dtype=np.float32), SAMPLE_RATE)


def test_recognizer_hears_the_wider_span_unless_told_not_to(recognizer, clips):
    x = clips[0]
    audio = load_audio(mix_at_snr(x, white_noise(len(x), np.random.default_rng(5)), 10, SAMPLE_RATE), SAMPLE_RATE)
    heard = {}
    try:
        for widen in (True, False):
            recognizer.widen_in_noise = widen
            heard[widen] = recognizer.transcribe(audio, language="en").timings["speech_seconds"]
    finally:
        recognizer.widen_in_noise = True
    assert heard[False] == pytest.approx(len(audio.speech_samples(widen_in_noise=False)) / SAMPLE_RATE)
    assert heard[True] == pytest.approx(len(audio.speech_samples()) / SAMPLE_RATE) and heard[True] > heard[False]
