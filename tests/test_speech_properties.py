"""Property tests of the audio loader: whatever file it is given, ``load_audio`` returns a checked
16 kHz mono recording with finite samples in [-1, 1], or raises ``AudioError`` - never another
exception, never a half-checked array. Files are arbitrary bytes, WAV headers with any field
value, and files written by soundfile with any rate, channel count, length, sample type and
content (noise, speech-like bursts, NaN, inf, values beyond full scale)."""

from __future__ import annotations

import struct

import numpy as np
import pytest
import soundfile as sf
from hypothesis import HealthCheck, assume, event, given, settings
from hypothesis import strategies as st
from hypothesis.control import currently_in_test_context

from saygrasp.core.errors import AudioError
from saygrasp.speech.audio import MAX_SECONDS, SAMPLE_RATE, Audio, load_audio

SETTINGS = settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
SUBTYPES = {"int16": "PCM_16", "int32": "PCM_32", "float32": "FLOAT", "float64": "DOUBLE"}


def _event(name: str) -> None:
    if currently_in_test_context():  # shown by --hypothesis-show-statistics: both outcomes are reached
        event(name)


def _check(path_or_array, rate: int | None = None) -> Audio | None:
    """The property: a valid Audio or AudioError (with a problem and a fix to tell the user)."""
    try:
        audio = load_audio(path_or_array, rate)
    except AudioError as err:
        assert err.problem and err.fix
        _event("refused")
        return None
    _event("loaded")
    assert isinstance(audio, Audio)
    assert audio.sample_rate == SAMPLE_RATE and audio.samples.ndim == 1 and audio.samples.dtype == np.float32
    assert audio.samples.size > 0 and np.all(np.isfinite(audio.samples))
    assert float(np.max(np.abs(audio.samples))) <= 1.0
    assert 0 < audio.duration <= MAX_SECONDS + 0.01
    assert 0.0 <= audio.vad.start < audio.vad.end <= audio.duration + 1e-6
    assert audio.speech_samples().size > 0 and np.isfinite(audio.bandwidth_hz)
    return audio


@st.composite
def signals(draw) -> np.ndarray:
    """(frames, channels) float64: noise, a speech-like burst in silence, constants, or specials."""
    frames = draw(st.integers(0, 40_000))
    channels = draw(st.integers(1, 6))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    kind = draw(st.sampled_from(["noise", "burst", "constant", "loud"]))
    scale = draw(st.sampled_from([0.0, 1e-6, 0.01, 0.3, 1.0, 3.0, 1e6]))
    x = np.zeros((frames, channels))
    if kind == "noise":
        x = scale * rng.standard_normal((frames, channels))
    elif kind == "burst" and frames:  # silence, a modulated noise burst, silence: a VAD finds it
        a, b = frames // 4, 3 * frames // 4
        t = np.arange(b - a)
        x[a:b] = scale * (np.sin(2 * np.pi * t / 400.0) * rng.standard_normal(b - a))[:, None]
    elif kind == "constant":
        x[:] = scale
    elif kind == "loud":
        x = np.sign(rng.standard_normal((frames, channels))) * scale
    specials = draw(st.lists(st.sampled_from([np.nan, np.inf, -np.inf, 1e300, -1e300]), max_size=3))
    for value in specials:
        if frames:
            x[rng.integers(frames), rng.integers(channels)] = value
    return x


@given(data=st.binary(max_size=4096), suffix=st.sampled_from([".wav", ".flac", ".ogg", ".mp3", ""]))
@SETTINGS
def test_any_bytes(tmp_path, data, suffix):
    path = tmp_path / f"any{suffix}"
    path.write_bytes(data)
    _check(path)


def _wav_header(rate: int, channels: int, bits: int, tag: int, frames: int, declared: int | None) -> bytes:
    block = (channels * bits // 8) & 0xFFFF
    size = frames * block
    fmt = struct.pack("<HHIIHH", tag, channels, rate, (rate * block) & 0xFFFFFFFF, block, bits)
    data_len = size if declared is None else declared
    return b"RIFF" + struct.pack("<I", (36 + size) & 0xFFFFFFFF) + b"WAVEfmt " + struct.pack("<I", 16) + fmt + \
        b"data" + struct.pack("<I", data_len & 0xFFFFFFFF)


@given(
    rate=st.one_of(st.sampled_from([0, 1, 2, 7999, 8000, 16000, 44100, 44101, 384000, 384001, 2**31, 2**32 - 1]),
                   st.integers(0, 2**32 - 1)),
    channels=st.one_of(st.sampled_from([0, 1, 2, 64, 65, 1024, 65535]), st.integers(0, 65535)),
    bits=st.sampled_from([0, 8, 16, 24, 32, 64, 7, 65535]),
    tag=st.sampled_from([1, 3, 0, 2, 0xFFFE, 0x1234]),
    frames=st.integers(0, 2000),
    declared=st.one_of(st.none(), st.integers(0, 2**32 - 1)),
    seed=st.integers(0, 2**32 - 1),
)
@SETTINGS
def test_any_wav_header(tmp_path, rate, channels, bits, tag, frames, declared, seed):
    header = _wav_header(rate, channels, bits, tag, frames, declared)
    body = np.random.default_rng(seed).bytes(min(frames * max(channels, 1) * max(bits, 8) // 8, 200_000))
    path = tmp_path / "header.wav"
    path.write_bytes(header + body)
    _check(path)


@given(
    signal=signals(),
    rate=st.one_of(st.sampled_from([1, 100, 4000, 8000, 11025, 16000, 22050, 44100, 48000, 96000, 192000]),
                   st.integers(1, 400_000)),
    dtype=st.sampled_from(sorted(SUBTYPES)),
    fmt=st.sampled_from(["WAV", "FLAC"]),
)
@SETTINGS
def test_any_written_file(tmp_path, signal, rate, dtype, fmt):
    subtype = SUBTYPES[dtype]
    if fmt == "FLAC":
        subtype = "PCM_16"  # FLAC holds integers only
    if subtype.startswith("PCM"):  # integer files: the writer clips to full scale, NaN is no integer
        signal = np.nan_to_num(np.clip(signal, -1.0, 1.0))
    path = tmp_path / f"written.{fmt.lower()}"
    try:
        sf.write(path, signal, rate, subtype=subtype, format=fmt)
    except (sf.LibsndfileError, ValueError, RuntimeError):
        assume(False)  # soundfile cannot write this combination (e.g. FLAC above 655 kHz): no file to test
    audio = _check(path)
    if audio is not None:
        assert audio.original_rate == rate and audio.channels == signal.shape[1]


@given(signal=signals(), rate=st.one_of(st.integers(-10, 400_000), st.sampled_from([0, 8000, 16000, 48000])),
       dtype=st.sampled_from(["int16", "int32", "uint8", "float32", "float64", "complex64", "bool"]))
@SETTINGS
def test_any_array(signal, rate, dtype):
    if dtype in ("int16", "int32", "uint8"):
        info = np.iinfo(dtype)
        with np.errstate(over="ignore", invalid="ignore"):
            samples = np.clip(np.nan_to_num(signal) * info.max, info.min, info.max).astype(dtype)
    else:
        with np.errstate(over="ignore", invalid="ignore"):
            samples = signal.astype(dtype)
    _check(samples, rate)


def test_speech_like_burst_loads(tmp_path):
    """The property tests' "burst" signal really reaches the success path (not only refusals)."""
    rng = np.random.default_rng(0)
    x = np.zeros(32000)
    t = np.arange(16000)
    x[8000:24000] = 0.3 * np.sin(2 * np.pi * t / 400.0) * rng.standard_normal(16000)
    path = tmp_path / "burst.wav"
    sf.write(path, np.stack([x, x], axis=1), 48000, subtype="FLOAT")
    assert _check(path) is not None


@pytest.mark.parametrize("kind", ["fifo", "folder", "unreadable", "huge", "long_header"])
def test_file_level_refusals(tmp_path, kind):
    """Refused from the file system or the header alone, before any sample is decoded."""
    import os

    path = tmp_path / "cmd.wav"
    if kind == "fifo":
        os.mkfifo(path)  # reading it would block forever
    elif kind == "folder":
        path.mkdir()
    elif kind == "unreadable":
        sf.write(path, np.zeros(16000), 16000)
        path.chmod(0)
        if os.access(path, os.R_OK):
            pytest.skip("running as root: permissions do not stop reading")
    elif kind == "huge":  # a sparse 200 MB file: refused by its size, never read
        with open(path, "wb") as f:
            f.truncate(200 * 1024 * 1024)
    elif kind == "long_header":  # a header claiming 10 minutes of audio, with 1 s present
        with sf.SoundFile(path, "w", 16000, 1, subtype="PCM_16") as f:
            f.write(np.zeros(16000))
        data = bytearray(path.read_bytes())
        data[40:44] = struct.pack("<I", 600 * 16000 * 2)
        path.write_bytes(bytes(data))
    with pytest.raises(AudioError) as err:
        load_audio(path)
    assert err.value.fix
