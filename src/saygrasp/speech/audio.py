"""Loading a spoken command: any file soundfile reads (WAV, FLAC, OGG), any rate and
channel count, to 16 kHz mono float32 in [-1, 1], with the checks that make a bad recording
an ``AudioError`` instead of a confident wrong transcript.

Every check a file can fail runs here, before any model is loaded, so that the app can load
and check the audio first and only then spend seconds on Whisper. The order matters for big or
hostile files: the file system (exists, a regular file, readable, not empty, not huge) first,
then the header (``soundfile.info``: format, sample rate, channels, length), and only then the
samples, of which at most one command's worth is ever decoded.
"""

from __future__ import annotations

import logging
import os
from dataclasses import dataclass, field
from math import gcd
from pathlib import Path

import numpy as np
import soundfile as sf
from scipy.signal import resample as fft_resample
from scipy.signal import resample_poly, welch

from saygrasp.core.errors import AudioError
from saygrasp.speech.frontend import estimate_snr_db, recognition_span
from saygrasp.speech.vad import VadResult, detect_speech

log = logging.getLogger(__name__)

SAMPLE_RATE = 16_000  # what Whisper expects
MAX_SECONDS = 30.0  # one Whisper window; a command is a sentence, not a speech
MIN_SPEECH_SECONDS = 0.3
SILENCE_PEAK = 10 ** (-70 / 20)  # -70 dBFS: nothing a microphone would call a signal
CLIP_LEVEL = 0.999
CLIP_FRACTION = 1e-3  # one sample in a thousand at full scale is audible distortion
# A quarter of the samples at full scale is a square wave, not speech: an overdriven input.
OVERDRIVEN_FRACTION = 0.25
# Telephone speech (8 kHz) is the narrowest rate that still carries words; 384 kHz is the fastest
# audio converter sold. Outside these a header is broken or the file is not a recording.
MIN_RATE = 8_000
MAX_RATE = 384_000
MAX_CHANNELS = 64  # a large microphone array; more is not one recording of one speaker
# Refused before decoding: 100 MB is 30 s of 48 kHz 8-channel float64, far beyond any command.
MAX_FILE_BYTES = 100 * 1024 * 1024
# At most this many values (frames x channels) are decoded: 30 s of 48 kHz x 11 channels, 134 MB as float64.
MAX_VALUES = 2**24
# Polyphase resampling needs a filter as long as the ratio's terms; odd rates (44101 Hz) give
# ratios like 16000/44101 whose filter takes seconds to run, so those go through the FFT.
MAX_POLYPHASE_FACTOR = 1000
# Narrow-band detection (telephone lines, 8 kHz recordings played back at 16 kHz): the
# bandwidth is the highest frequency whose power on the speech span is within
# BANDWIDTH_FLOOR_DB of the speech band's (300-3400 Hz) mean. Measured on 20 en-joe and zh-baker
# recordings and 3 espeak voices: 7.5-8 kHz clean, 4.4-4.6 kHz after 16 -> 8 -> 16 kHz.
SPEECH_BAND_HZ = (300.0, 3400.0)
BANDWIDTH_FLOOR_DB = 50.0
NARROW_BAND_HZ = 5_000.0
FORMATS_HINT = "give a WAV, FLAC or OGG recording"


@dataclass(frozen=True)
class Audio:
    """A command recording, 16 kHz mono float32 in [-1, 1].

    ``samples`` is the whole recording; ``vad`` says where the speech is and
    ``speech_samples()`` returns just that part (what the recogniser hears).
    ``original_rate`` / ``channels`` describe the input before conversion.
    ``snr_db`` is the estimated speech-to-background ratio (``inf``: too short to tell).
    ``bandwidth_hz`` is the highest frequency the speech reaches (``narrow_band``: a telephone
    line or an 8 kHz recording, where Whisper hears words less surely).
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
    bandwidth_hz: float = SAMPLE_RATE / 2

    @property
    def speech_duration(self) -> float:
        return self.vad.end - self.vad.start

    @property
    def narrow_band(self) -> bool:
        return self.bandwidth_hz < NARROW_BAND_HZ

    def speech_samples(self, widen_in_noise: bool = True) -> np.ndarray:
        """The padded speech span found by voice-activity detection; in noise a wider one
        (``widen_in_noise``: the VAD misses weak word edges under noise, frontend.py)."""
        start, end = recognition_span(self.vad, self.snr_db, self.duration, widen_in_noise)
        a = int(start * self.sample_rate)
        b = int(np.ceil(end * self.sample_rate))
        return self.samples[a:b]


def resample(samples: np.ndarray, rate_in: int, rate_out: int = SAMPLE_RATE) -> np.ndarray:
    """Polyphase resampling (Kaiser-windowed FIR): exact ratio, no spectral leakage of FFT
    resampling; FFT resampling only for odd rates whose exact ratio needs a huge filter."""
    if rate_in == rate_out:
        return samples.astype(np.float32, copy=False)
    g = gcd(int(rate_in), int(rate_out))
    up, down = rate_out // g, rate_in // g
    if max(up, down) > MAX_POLYPHASE_FACTOR:
        n_out = max(1, int(round(samples.shape[0] * rate_out / rate_in)))
        return fft_resample(samples, n_out, axis=0).astype(np.float32)
    out = resample_poly(samples, up, down, axis=0, window=("kaiser", 5.0))
    return out.astype(np.float32)


def bandwidth_hz(samples: np.ndarray, sample_rate: int = SAMPLE_RATE) -> float:
    """The highest frequency at which ``samples`` (the speech span) still has power within
    ``BANDWIDTH_FLOOR_DB`` of the speech band's mean (Welch periodogram, 32 ms segments)."""
    nperseg = min(512, len(samples))
    if nperseg < 64:
        return sample_rate / 2
    freqs, power = welch(samples.astype(np.float64), fs=sample_rate, nperseg=nperseg)
    band = (freqs >= SPEECH_BAND_HZ[0]) & (freqs <= SPEECH_BAND_HZ[1])
    level = float(power[band].mean()) if band.any() else 0.0
    if level <= 0.0:
        return sample_rate / 2
    above = freqs[power >= level * 10 ** (-BANDWIDTH_FLOOR_DB / 10)]
    return float(above.max()) if above.size else 0.0


def read_mono(path: str | os.PathLike) -> tuple[np.ndarray, int]:
    """A file's samples mixed down to mono, at its own rate, unchecked (for benchmarks that add
    noise before ``load_audio``); unreadable files raise ``AudioError`` as ``load_audio`` does."""
    data, rate = _read_file(Path(path))
    return data.mean(axis=1).astype(np.float32), rate


def _error_text(err: BaseException) -> str:
    return (str(err).splitlines() or [type(err).__name__])[0][:120]


def _check_path(path: Path) -> None:
    """The file-system checks: exists, a regular file (not a folder, FIFO or device), readable, size."""
    try:
        if not path.exists():
            raise AudioError(f"audio file {path} does not exist", "check the path")
        if path.is_dir():
            raise AudioError(f"{path} is a folder, not an audio file", FORMATS_HINT)
        if not path.is_file():  # a FIFO would block the reader, a device never ends
            raise AudioError(f"{path} is not a regular file (a device, pipe or socket)", FORMATS_HINT)
        size = path.stat().st_size
    except OSError as err:  # name too long, a loop of links, an unreadable folder on the way
        raise AudioError(f"cannot open {path} ({_error_text(err)})", "check the path") from None
    if not os.access(path, os.R_OK):
        raise AudioError(f"no permission to read {path}", "check the file's permissions")
    if size == 0:
        raise AudioError(f"audio file {path} is empty (0 bytes)", "record the command again")
    if size > MAX_FILE_BYTES:
        raise AudioError(
            f"audio file {path.name} is {size / 2**20:.0f} MB; a spoken command is at most "
            f"{MAX_SECONDS:.0f} s (well under {MAX_FILE_BYTES // 2**20} MB)",
            "trim the recording to the spoken command",
        )


def _check_header(name: str, rate: int, channels: int, frames: int | None) -> None:
    """Sample rate, channel count and length as the header (or the caller) states them."""
    if not MIN_RATE <= rate <= MAX_RATE:
        raise AudioError(
            f"{name} says its sample rate is {rate} Hz; a speech recording is {MIN_RATE}-{MAX_RATE} Hz",
            "the header is broken or this is not a recording: re-export it as a 16 kHz (or 44.1/48 kHz) WAV",
        )
    if channels <= 0:
        raise AudioError(f"{name} has no audio channels", "record the command again")
    if channels > MAX_CHANNELS:
        raise AudioError(
            f"{name} has {channels} channels; a command recording has at most {MAX_CHANNELS}",
            "export one channel (mono) of the recording",
        )
    if frames is None:
        return
    if frames <= 0:
        raise AudioError(f"{name} contains no samples", "record the command again")
    duration = frames / rate
    if duration > MAX_SECONDS:
        raise AudioError(
            f"{name} is {duration:.1f} s long; a command may be at most {MAX_SECONDS:.0f} s",
            "trim the recording to the spoken command",
        )
    if frames * channels > MAX_VALUES:
        raise AudioError(
            f"{name} holds {frames * channels} samples ({channels} channels x {duration:.1f} s at {rate} Hz), "
            "more than one spoken command",
            "export one channel (mono) at 16 kHz",
        )


def _read_file(path: Path) -> tuple[np.ndarray, int]:
    """(frames x channels float64, rate) of a checked file; at most one command's worth is decoded."""
    _check_path(path)
    try:
        info = sf.info(str(path))
    except PermissionError:
        raise AudioError(f"no permission to read {path}", "check the file's permissions") from None
    except (sf.LibsndfileError, RuntimeError, TypeError, ValueError, OSError, EOFError) as err:
        raise AudioError(
            f"cannot read {path.name} as audio ({_error_text(err)})",
            f"the file is corrupt or not a supported format: {FORMATS_HINT}",
        ) from None
    rate, channels = int(info.samplerate), int(info.channels)
    # Some streams (OGG without a length) report no frame count or an absurd one: then the
    # decode below is capped instead, and the length is checked on what was decoded.
    frames = int(info.frames) if 0 <= info.frames < 2**62 else None
    _check_header(path.name, rate, channels, frames)
    cap = min(int(MAX_SECONDS * rate) + 1, MAX_VALUES // channels + 1)
    try:
        with sf.SoundFile(str(path)) as f:
            data = f.read(frames=cap, dtype="float64", always_2d=True)
    except (sf.LibsndfileError, RuntimeError, TypeError, ValueError, OSError, EOFError, MemoryError) as err:
        raise AudioError(
            f"cannot read {path.name} as audio ({_error_text(err)})",
            f"the file is corrupt or not a supported format: {FORMATS_HINT}",
        ) from None
    _check_header(path.name, rate, channels, data.shape[0])
    return data, rate


def _as_samples(raw: np.ndarray) -> np.ndarray:
    """Caller's samples as (n, channels) float64 in their own scale; PCM integers scaled to [-1, 1]."""
    if raw.dtype.kind == "i":  # signed PCM: full scale is the type's range
        data = raw.astype(np.float64) / float(-np.iinfo(raw.dtype).min)
    elif raw.dtype.kind == "u":  # unsigned PCM (8-bit WAV style): silence is mid-scale
        mid = (float(np.iinfo(raw.dtype).max) + 1.0) / 2.0
        data = (raw.astype(np.float64) - mid) / mid
    elif raw.dtype.kind == "f":
        data = raw.astype(np.float64)
    else:
        raise AudioError(f"samples of type {raw.dtype} are not audio", "pass float or integer PCM samples")
    if data.ndim == 1:
        data = data[:, None]
    if data.ndim != 2:
        raise AudioError(f"samples have shape {data.shape}", "pass (n,) or (n, channels) samples")
    return data


def load_audio(path_or_array: str | os.PathLike | np.ndarray | Audio, sample_rate: int | None = None) -> Audio:
    """Load, convert and check a recording of one spoken command.

    ``path_or_array``: a WAV/FLAC/OGG path, or samples shaped (n,) or
    (n, channels) with their ``sample_rate``. Raises ``AudioError`` (and nothing else) for a
    missing, unreadable, non-regular, corrupt, empty or oversized file, a sample rate outside
    8-384 kHz, no or too many channels, NaN or infinite samples, audio longer than 30 s or
    overdriven, silence, or less than 0.3 s of speech. Mild clipping and a narrow band (a
    telephone line) are warnings (in ``warnings`` and the log): the words may still be
    recognisable, and the recogniser weighs them against its own doubt.
    """
    if isinstance(path_or_array, Audio):  # already loaded and checked (the app checks before loading models)
        return path_or_array
    if isinstance(path_or_array, np.ndarray):
        if (sample_rate is None or isinstance(sample_rate, bool) or not isinstance(sample_rate, (int, float, np.number))
                or not np.isfinite(sample_rate) or sample_rate <= 0):
            raise AudioError("samples were given without a sample rate", "pass sample_rate=, e.g. 16000")
        data = _as_samples(np.asarray(path_or_array))
        rate, source = int(round(float(sample_rate))), "<array>"
    elif isinstance(path_or_array, (str, os.PathLike)):
        try:
            path = Path(path_or_array).expanduser()
        except (RuntimeError, TypeError, ValueError) as err:  # "~nosuchuser", NUL in the name
            raise AudioError(f"{path_or_array!r} is not a usable path ({_error_text(err)})", "check the path") from None
        if "\x00" in str(path):
            raise AudioError(f"{str(path)!r} is not a usable path (it contains a NUL byte)", "check the path")
        data, rate = _read_file(path)
        source = str(path)
        if sample_rate is not None and sample_rate != rate:
            log.warning("%s: file says %d Hz, caller said %d Hz; using the file's rate", path, rate, sample_rate)
    else:
        raise AudioError(f"cannot load audio from a {type(path_or_array).__name__}",
                         "pass a file path or a numpy array of samples")
    return _check_and_convert(data, rate, source)


def _check_and_convert(data: np.ndarray, rate: int, source: str) -> Audio:
    name = Path(source).name if source not in ("<array>", "<microphone>") else "the audio"
    frames, channels = data.shape
    _check_header(name, rate, channels, frames)
    if not np.all(np.isfinite(data)):
        raise AudioError(f"{name} contains NaN or infinite samples", "re-export the recording as 16-bit PCM WAV")
    if frames / rate < MIN_SPEECH_SECONDS:
        raise AudioError(
            f"{name} is only {frames / rate:.2f} s long; a command needs at least {MIN_SPEECH_SECONDS} s of speech",
            "say the whole command, e.g. 'pick up the red apple'",
        )
    warnings: list[str] = []
    peak = float(np.max(np.abs(data)))
    if peak > 1.0:
        # Float files may hold values beyond full scale without distortion; scale, don't clip.
        data = data / peak
        msg = f"{name} goes beyond full scale (peak {peak:.3g}); scaled to fit"
        warnings.append(msg)
        log.warning("%s", msg)
    clipped = float(np.mean(np.abs(data) >= CLIP_LEVEL))
    if clipped >= OVERDRIVEN_FRACTION:
        raise AudioError(
            f"{name} is overdriven ({100 * clipped:.0f} % of samples at full scale): that is distortion, not speech",
            "record again with lower input gain",
        )
    if clipped > CLIP_FRACTION:
        msg = f"{name} is clipped ({100 * clipped:.1f} % of samples at full scale); recognition may suffer"
        warnings.append(msg)
        log.warning("%s; record with lower input gain", msg)
    mono = data.mean(axis=1) if channels > 1 else data[:, 0]
    if float(np.max(np.abs(mono))) < SILENCE_PEAK:
        raise AudioError(f"{name} is silent (peak below -70 dBFS)", "check the microphone and record again")
    # Resampling rings at sharp edges (a Gibbs overshoot of a few per cent): keep [-1, 1].
    samples = np.clip(resample(mono, rate), -1.0, 1.0).astype(np.float32)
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
    span = samples[int(vad.start * SAMPLE_RATE): int(np.ceil(vad.end * SAMPLE_RATE))]
    band = min(bandwidth_hz(span), rate / 2)
    if band < NARROW_BAND_HZ:
        msg = (f"{name} sounds like a telephone line (no sound above {band / 1000:.1f} kHz); "
               "words may be misheard")
        warnings.append(msg)
        log.warning("%s; record at 16 kHz or more with a full-band microphone", msg)
    return Audio(
        samples=samples,
        duration=len(samples) / SAMPLE_RATE,
        original_rate=rate,
        channels=channels,
        vad=vad,
        warnings=tuple(warnings),
        source=source,
        snr_db=estimate_snr_db(samples, SAMPLE_RATE),
        bandwidth_hz=band,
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
