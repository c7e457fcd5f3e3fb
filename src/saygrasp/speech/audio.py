"""Loading a spoken command: any file soundfile reads (WAV, FLAC, OGG), any rate and
channel count, to 16 kHz mono float32, with the checks that make a bad recording
an ``AudioError`` instead of a confident wrong transcript."""

from __future__ import annotations

import logging
import os
from dataclasses import dataclass, field
from math import gcd
from pathlib import Path

import numpy as np
import soundfile as sf
from scipy.signal import resample_poly

from saygrasp.errors import AudioError
from saygrasp.speech.frontend import estimate_snr_db, recognition_span
from saygrasp.speech.vad import VadResult, detect_speech

log = logging.getLogger(__name__)

SAMPLE_RATE = 16_000  # what Whisper expects
MAX_SECONDS = 30.0  # one Whisper window; a command is a sentence, not a speech
MIN_SPEECH_SECONDS = 0.3
SILENCE_PEAK = 10 ** (-70 / 20)  # -70 dBFS: nothing a microphone would call a signal
CLIP_LEVEL = 0.999
CLIP_FRACTION = 1e-3  # one sample in a thousand at full scale is audible distortion
FORMATS_HINT = "give a WAV, FLAC or OGG recording"


@dataclass(frozen=True)
class Audio:
    """A command recording, 16 kHz mono float32 in [-1, 1].

    ``samples`` is the whole recording; ``vad`` says where the speech is and
    ``speech_samples()`` returns just that part (what the recogniser hears).
    ``original_rate`` / ``channels`` describe the input before conversion.
    ``snr_db`` is the estimated speech-to-background ratio (``inf``: too short to tell).
    """

    samples: np.ndarray
    duration: float
    original_rate: int
    channels: int
    vad: VadResult
    warnings: tuple[str, ...] = ()
    source: str = ""
    sample_rate: int = field(default=SAMPLE_RATE)
    snr_db: float = float("inf")

    @property
    def speech_duration(self) -> float:
        return self.vad.end - self.vad.start

    def speech_samples(self, widen_in_noise: bool = True) -> np.ndarray:
        """The padded speech span found by voice-activity detection; in noise a wider one
        (``widen_in_noise``: the VAD misses weak word edges under noise, frontend.py)."""
        start, end = recognition_span(self.vad, self.snr_db, self.duration, widen_in_noise)
        a = int(start * self.sample_rate)
        b = int(np.ceil(end * self.sample_rate))
        return self.samples[a:b]


def resample(samples: np.ndarray, rate_in: int, rate_out: int = SAMPLE_RATE) -> np.ndarray:
    """Polyphase resampling (Kaiser-windowed FIR): exact ratio, no spectral leakage of FFT resampling."""
    if rate_in == rate_out:
        return samples.astype(np.float32, copy=False)
    g = gcd(int(rate_in), int(rate_out))
    out = resample_poly(samples, rate_out // g, rate_in // g, axis=0, window=("kaiser", 5.0))
    return out.astype(np.float32)


def read_mono(path: str | os.PathLike) -> tuple[np.ndarray, int]:
    """A file's samples mixed down to mono, at its own rate, unchecked (for benchmarks that add
    noise before ``load_audio``); unreadable files raise ``AudioError`` as ``load_audio`` does."""
    data, rate = _read_file(Path(path))
    return data.mean(axis=1), rate


def _read_file(path: Path) -> tuple[np.ndarray, int]:
    if not path.exists():
        raise AudioError(f"audio file {path} does not exist", "check the path")
    if path.is_dir():
        raise AudioError(f"{path} is a folder, not an audio file", FORMATS_HINT)
    if path.stat().st_size == 0:
        raise AudioError(f"audio file {path} is empty (0 bytes)", "record the command again")
    try:
        data, rate = sf.read(str(path), dtype="float32", always_2d=True)
    except (sf.LibsndfileError, RuntimeError, TypeError, ValueError) as err:
        raise AudioError(
            f"cannot read {path.name} as audio ({str(err).splitlines()[0][:120]})",
            f"the file is corrupt or not a supported format: {FORMATS_HINT}",
        ) from None
    except PermissionError:
        raise AudioError(f"no permission to read {path}", "check the file's permissions") from None
    return data, int(rate)


def load_audio(path_or_array: str | os.PathLike | np.ndarray, sample_rate: int | None = None) -> Audio:
    """Load, convert and check a recording of one spoken command.

    ``path_or_array``: a WAV/FLAC/OGG path, or samples shaped (n,) or
    (n, channels) with their ``sample_rate``. Raises ``AudioError`` for a
    missing, unreadable, corrupt or empty file, audio longer than 30 s, silence,
    or less than 0.3 s of speech. Clipping is a warning (in ``warnings`` and
    the log): the words may still be recognisable.
    """
    if isinstance(path_or_array, np.ndarray):
        if sample_rate is None or sample_rate <= 0:
            raise AudioError("samples were given without a sample rate", "pass sample_rate=, e.g. 16000")
        raw = np.asarray(path_or_array)
        if np.issubdtype(raw.dtype, np.integer):  # PCM integers: scale to [-1, 1]
            data = (raw / float(np.iinfo(raw.dtype).max)).astype(np.float32)
        else:
            data = raw.astype(np.float32, copy=False)
        if data.ndim == 1:
            data = data[:, None]
        if data.ndim != 2:
            raise AudioError(f"samples have shape {data.shape}", "pass (n,) or (n, channels) samples")
        rate, source = int(sample_rate), "<array>"
    else:
        path = Path(path_or_array).expanduser()
        data, rate = _read_file(path)
        source = str(path)
        if sample_rate is not None and sample_rate != rate:
            log.warning("%s: file says %d Hz, caller said %d Hz; using the file's rate", path, rate, sample_rate)
    return _check_and_convert(data, rate, source)


def _check_and_convert(data: np.ndarray, rate: int, source: str) -> Audio:
    name = Path(source).name if source != "<array>" else "the audio"
    frames, channels = data.shape
    if frames == 0 or channels == 0:
        raise AudioError(f"{name} contains no samples", "record the command again")
    if not np.all(np.isfinite(data)):
        raise AudioError(f"{name} contains NaN or infinite samples", "re-export the recording as 16-bit PCM WAV")
    duration = frames / rate
    if duration > MAX_SECONDS:
        raise AudioError(
            f"{name} is {duration:.1f} s long; a command may be at most {MAX_SECONDS:.0f} s",
            "trim the recording to the spoken command",
        )
    warnings: list[str] = []
    clipped = float(np.mean(np.abs(data) >= CLIP_LEVEL))
    if clipped > CLIP_FRACTION:
        msg = f"{name} is clipped ({100 * clipped:.1f} % of samples at full scale); recognition may suffer"
        warnings.append(msg)
        log.warning("%s; record with lower input gain", msg)
    mono = data.mean(axis=1) if channels > 1 else data[:, 0]
    if float(np.max(np.abs(mono))) < SILENCE_PEAK:
        raise AudioError(f"{name} is silent (peak below -70 dBFS)", "check the microphone and record again")
    samples = resample(mono, rate)
    vad = detect_speech(samples, SAMPLE_RATE)
    if not vad.found:
        raise AudioError(
            f"no speech found in {name} (only steady background sound)",
            "speak the command closer to the microphone, in a quieter place",
        )
    if vad.speech_seconds < MIN_SPEECH_SECONDS:
        raise AudioError(
            f"{name} has only {vad.speech_seconds:.2f} s of speech; at least {MIN_SPEECH_SECONDS} s is needed",
            "say the whole command, e.g. 'pick up the red apple'",
        )
    return Audio(
        samples=samples,
        duration=len(samples) / SAMPLE_RATE,
        original_rate=rate,
        channels=channels,
        vad=vad,
        warnings=tuple(warnings),
        source=source,
        snr_db=estimate_snr_db(samples, SAMPLE_RATE),
    )


def record(seconds: float = 5.0, sample_rate: int = SAMPLE_RATE, device: int | str | None = None) -> Audio:
    """Record a command from the microphone (needs the optional ``sounddevice`` package)."""
    try:
        import sounddevice  # optional: only people with a microphone need PortAudio
    except ImportError:
        raise AudioError(
            "microphone capture needs the 'sounddevice' package, which is not installed",
            "pip install sounddevice==0.5.6 (and apt-get install libportaudio2), or record a WAV file and pass its path",
        ) from None
    except OSError as err:  # sounddevice installed but PortAudio missing
        raise AudioError(f"sounddevice cannot start: {err}", "apt-get install libportaudio2") from None
    if not 0 < seconds <= MAX_SECONDS:
        raise AudioError(f"cannot record {seconds} s", f"choose 0 < seconds <= {MAX_SECONDS:.0f}")
    try:
        data = sounddevice.rec(int(seconds * sample_rate), samplerate=sample_rate, channels=1, dtype="float32", device=device)
        sounddevice.wait()
    except Exception as err:  # PortAudioError and friends: no device, busy device
        raise AudioError(f"microphone recording failed: {err}", "check that a microphone is connected and not in use") from None
    return _check_and_convert(np.asarray(data, dtype=np.float32).reshape(-1, 1), sample_rate, "<microphone>")


def record_microphone(out_path: str | os.PathLike, seconds: float = 5.0) -> Path:
    """Record ``seconds`` from the microphone, check it like a file, save it as a 16 kHz WAV."""
    audio = record(seconds)
    out = Path(out_path)
    out.parent.mkdir(parents=True, exist_ok=True)
    sf.write(str(out), audio.samples, audio.sample_rate, subtype="PCM_16")
    return out
