"""How noisy a recording is, and how much of it the recogniser hears because of that.

The energy VAD (vad.py) puts its threshold between the background and the loud frames. In
noise the background rises and a command's weak edges (a final "-ple" or "-ck", an unvoiced
onset) fall below it: at white noise 10 dB SNR the span ends up to ~0.2 s early on the
recorded voice's commands and Whisper hears "closest handle" for "closest apple". Whisper can
still make those sounds out through the noise, so when a recording is noisy its speech span is
widened by ``NOISE_PAD_S`` either side. Clean recordings keep the VAD's span exactly.

Denoising was measured too (Wiener filter with the decision-directed a-priori SNR, background
from each band's quietest frames, gain floors -6 / -12 / -20 dB), 60 en-joe dev commands at white
10 dB: 80.0 / 83.3 / 80.0 % slot accuracy against 80.0 % unfiltered, as many commands turned wrong
as right (it also removes noise-like speech: "hand me" -> "and need"); with no trimming the filter
gave 83.3 % against 86.7 % without it. Whisper, trained on noisy speech, copes with the hiss better
than with the filter's damage, so there is none here.
"""

from __future__ import annotations

import numpy as np
from scipy.signal import stft

from saygrasp.speech.vad import VadResult

NPERSEG = 512  # 32 ms at 16 kHz: fine enough in frequency to see between a voice's harmonics
HOP = 128
NOISE_QUANTILE = 0.05  # the clips have few gaps: 0.2 puts 14 of 481 clean en-joe clips below 22 dB
# A low quantile of an exponentially distributed power (one noise-only bin) is -ln(1 - q) * mean.
QUANTILE_BIAS = float(-np.log1p(-NOISE_QUANTILE))
MIN_FRAMES = 8  # below this (~0.1 s) a quantile over frames says nothing about the background
# All recorded clean commands estimate >= 28.7 dB, white noise at 20 dB SNR 16.7-18.7 dB.
NOISY_SNR_DB = 22.0
# Added to the VAD's own 0.15 s pad (0.4 s in all). bench_speech dev, white 10 dB, without -> with:
# en-joe (233) 83.3 -> 84.1 % slot accuracy, WER 0.085 -> 0.071, false accepts 3 -> 0 of 27;
# zh-baker (107) 71.0 -> 73.8 %, CER 0.100 -> 0.082. A small gain: the lost endings were not
# what most noisy commands got wrong. (A first 60-command subset had shown 80.0 -> 88.3 %.)
NOISE_PAD_S = 0.25


def estimate_snr_db(samples: np.ndarray, sample_rate: int) -> float:
    """Speech-to-background ratio in dB; ``inf`` when there is too little audio or no background.

    The background of each frequency band is a low quantile of the band's power over the clip:
    the short command recordings have little silence around the speech, but in every band
    speech leaves gaps (between words, in closures, between harmonics).
    """
    if len(samples) < NPERSEG + MIN_FRAMES * HOP:
        return float("inf")
    _, _, z = stft(samples.astype(np.float32, copy=False), fs=sample_rate, window="hann", nperseg=NPERSEG,
                   noverlap=NPERSEG - HOP, boundary="even", padded=True)
    power = np.abs(z) ** 2
    noise = float(np.quantile(power, NOISE_QUANTILE, axis=1).sum()) / QUANTILE_BIAS
    if noise <= 0.0:
        return float("inf")
    signal = float(power.mean(axis=1).sum()) - noise
    return 10.0 * float(np.log10(max(signal, 1e-12) / noise))


def recognition_span(vad: VadResult, snr_db: float, duration: float, widen: bool = True) -> tuple[float, float]:
    """(start, end) in seconds of what the recogniser hears: the VAD's span, wider in noise."""
    if not widen or not snr_db < NOISY_SNR_DB:
        return vad.start, vad.end
    return max(0.0, vad.start - NOISE_PAD_S), min(duration, vad.end + NOISE_PAD_S)
