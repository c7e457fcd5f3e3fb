"""A benchmark command as speech: espeak-ng (or a recordings folder's recording of it), then noise
at the requested SNR, written as the WAV the episode's recogniser hears."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import soundfile as sf

from saygrasp.speech import noise, tts
from saygrasp.speech.audio import read_mono
from saygrasp.speech.recordings import Recordings, is_recordings_folder

# The talkers behind babble noise.
BABBLE_SENTENCES = ("the weather is nice today", "where did you put the keys", "let us meet at noon")


def synthesise(text: str, speech: dict[str, Any], seed: int, folder: Path) -> Path:
    """``speech`` (an ``EpisodeSpec.speech`` from the suite file): voice (espeak-ng voice or recordings folder), speed (wpm), snr_db (None = clean),
    noise ("white" / "babble"). Returns the path of ``command.wav`` in ``folder``."""
    voice = str(speech.get("voice", "en-us"))
    if is_recordings_folder(voice):
        samples, rate_hz = read_mono(Recordings.load(voice).audio_for(text))
    else:
        samples, rate_hz = tts.synthesize(text, voice=voice, speed=int(speech.get("speed", 160)))
    snr = speech.get("snr_db")
    if snr is not None:
        rng = np.random.default_rng(seed)
        pad = np.zeros(int(0.3 * rate_hz), dtype=np.float32)
        samples = np.concatenate([pad, samples, pad])
        if speech.get("noise") == "babble":
            others = [tts.synthesize(t, voice="en-us", speed=170)[0] for t in BABBLE_SENTENCES]
            n = noise.babble_noise(len(samples), others, rng)
        else:
            n = noise.white_noise(len(samples), rng)
        samples = noise.mix_at_snr(samples, n, float(snr), rate_hz)
    path = folder / "command.wav"
    sf.write(str(path), samples, rate_hz)
    return path
