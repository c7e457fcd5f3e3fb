"""Energy-based voice-activity detection, for trimming a command before recognition.

Frame energies (20 ms frames) in dB are compared with an adaptive threshold set
between the noise floor (a low percentile of the frame energies) and the level
of the loud frames (a high percentile). Working relative to the floor rather
than with a fixed level keeps it usable on noisy recordings: at 0 dB SNR the
floor rises with the noise and the threshold rises with it. Short gaps are
bridged and short bursts dropped, so one command gives one speech span.

Why not faster-whisper's Silero VAD (``faster_whisper.vad.get_speech_timestamps``): measured in its
place (same 0.3 s gap, 0.06 s burst and 0.15 s pad; the benchmark's noise still mixed at the SNR this
VAD measures), ``bench_speech.py --languages en --conditions clean white10 --split dev --limit 40
--voices espeak`` (commit 8f6cf61, AMD EPYC 2 cores): clean WER 0.103 -> 0.107, slot accuracy
80.0 -> 77.5 %, language detected 100 -> 98 %, false accepts 1 -> 2 of 6; white 10 dB WER
0.336 -> 0.407, slot accuracy 42.5 -> 45.0 %, false accepts 2 -> 1 of 6. Worse words in both and a
worse clean command rate (frontend.py's noise pad was tuned on this VAD's spans), and it would make
``load_audio`` import faster-whisper and ONNX Runtime (seconds) before any model is wanted; so it stays.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

FRAME_S = 0.02
FLOOR_PERCENTILE = 10.0
PEAK_PERCENTILE = 95.0
# Fraction of the floor-to-peak range (in dB) the threshold sits above the floor.
THRESHOLD_FRACTION = 0.35
# Below this spread between loud and quiet frames there is nothing that stands
# out from the background: steady noise or a steady tone, not speech.
MIN_DYNAMIC_RANGE_DB = 6.0
MIN_GAP_S = 0.3  # pauses between words shorter than this stay inside speech
MIN_BURST_S = 0.06  # clicks shorter than this are not speech
PAD_S = 0.15  # kept either side of the speech span: weak onsets and final consonants


@dataclass(frozen=True)
class VadResult:
    """Where the speech is. ``start``/``end`` bound the whole span (seconds, padded)."""

    segments: tuple[tuple[float, float], ...]  # unpadded speech runs, seconds
    start: float
    end: float
    speech_seconds: float  # total length of the runs
    noise_floor_db: float
    threshold_db: float

    @property
    def found(self) -> bool:
        return bool(self.segments)


def frame_energy_db(samples: np.ndarray, sample_rate: int, frame_s: float = FRAME_S) -> np.ndarray:
    """Mean-square energy of consecutive frames, in dB relative to full scale."""
    n = max(1, int(round(frame_s * sample_rate)))
    count = len(samples) // n
    if count == 0:
        return np.zeros(0)
    frames = samples[: count * n].astype(np.float64).reshape(count, n)
    return 10.0 * np.log10(np.mean(frames**2, axis=1) + 1e-12)


def _runs(mask: np.ndarray) -> np.ndarray:
    """(k, 2) start/stop indices of the True runs of a boolean array."""
    padded = np.concatenate([[False], mask, [False]]).astype(np.int8)
    edges = np.flatnonzero(np.diff(padded))
    return edges.reshape(-1, 2)


def detect_speech(samples: np.ndarray, sample_rate: int) -> VadResult:
    """Find the speech span of a mono signal."""
    energy = frame_energy_db(samples, sample_rate)
    duration = len(samples) / sample_rate
    if energy.size == 0:
        return VadResult((), 0.0, 0.0, 0.0, -120.0, -120.0)
    floor = float(np.percentile(energy, FLOOR_PERCENTILE))
    peak = float(np.percentile(energy, PEAK_PERCENTILE))
    threshold = floor + THRESHOLD_FRACTION * (peak - floor)
    if peak - floor < MIN_DYNAMIC_RANGE_DB:
        return VadResult((), 0.0, 0.0, 0.0, floor, threshold)
    runs = _runs(energy > threshold)
    # Bridge short pauses, then drop bursts too short to be speech.
    merged: list[list[int]] = []
    min_gap = MIN_GAP_S / FRAME_S
    for a, b in runs:
        if merged and a - merged[-1][1] < min_gap:
            merged[-1][1] = b
        else:
            merged.append([a, b])
    kept = [(a, b) for a, b in merged if (b - a) * FRAME_S >= MIN_BURST_S]
    if not kept:
        return VadResult((), 0.0, 0.0, 0.0, floor, threshold)
    segments = tuple((a * FRAME_S, b * FRAME_S) for a, b in kept)
    start = max(0.0, segments[0][0] - PAD_S)
    end = min(duration, segments[-1][1] + PAD_S)
    speech = float(sum(b - a for a, b in segments))
    return VadResult(segments, start, end, speech, floor, threshold)
