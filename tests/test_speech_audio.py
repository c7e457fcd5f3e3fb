"""Audio loading, conversion, checks and voice-activity trimming (no model needed)."""

from __future__ import annotations

import numpy as np
import pytest
import soundfile as sf

from saygrasp.core.errors import AudioError
from saygrasp.speech.audio import SAMPLE_RATE, load_audio, record, resample
from saygrasp.speech.frontend import NOISE_PAD_S
from saygrasp.speech.noise import active_power, babble_noise, mix_at_snr, white_noise
from saygrasp.speech.tts import speak, synthesize, to_pinyin
from saygrasp.speech.vad import detect_speech


@pytest.fixture(scope="module")
def speech() -> tuple[np.ndarray, int]:
    """A real espeak-ng command at its own rate (22.05 kHz)."""
    return synthesize("pick up the red apple to the left of the mug", voice="en-us", speed=160)


@pytest.mark.parametrize("fmt,ext", [("WAV", "wav"), ("FLAC", "flac"), ("OGG", "ogg")])
@pytest.mark.parametrize("rate,channels", [(8000, 1), (44100, 2)])
def test_formats_rates_channels(tmp_path, speech, fmt, ext, rate, channels):
    x, sr = speech
    y = resample(x, sr, rate)
    data = np.stack([y, 0.5 * y], axis=1) if channels == 2 else y
    path = tmp_path / f"cmd.{ext}"
    sf.write(path, data, rate, format=fmt)
    audio = load_audio(path)
    assert audio.original_rate == rate and audio.channels == channels
    assert audio.sample_rate == SAMPLE_RATE and audio.samples.dtype == np.float32 and audio.samples.ndim == 1
    assert audio.duration == pytest.approx(len(x) / sr, abs=0.02)
    # Same signal after conversion: compare with a direct 22.05k -> 16k resampling.
    ref = resample(x, sr, SAMPLE_RATE)
    n = min(len(ref), len(audio.samples))
    mono_gain = 0.75 if channels == 2 else 1.0
    corr = np.corrcoef(ref[:n], audio.samples[:n] / mono_gain)[0, 1]
    assert corr > (0.6 if rate == 8000 else 0.97)  # 8 kHz loses everything above 4 kHz
    if rate == 8000:  # a telephone-band recording is said to be one, not refused
        assert audio.narrow_band and audio.bandwidth_hz <= 4000
        assert len(audio.warnings) == 1 and "telephone" in audio.warnings[0]
    else:
        assert not audio.narrow_band and audio.bandwidth_hz > 7000
        assert not audio.warnings


def test_array_input_needs_rate(speech):
    x, sr = speech
    assert load_audio(x, sr).original_rate == sr
    pcm = load_audio((x * 32767).astype(np.int16), sr)  # integer PCM is scaled, not clipped
    assert not pcm.warnings and np.abs(pcm.samples).max() <= 1.0
    with pytest.raises(AudioError, match="sample rate"):
        load_audio(x)


def _write(tmp_path, name, data, rate=16000):
    path = tmp_path / name
    sf.write(path, data, rate)
    return path


def test_missing_file(tmp_path):
    with pytest.raises(AudioError, match="does not exist") as err:
        load_audio(tmp_path / "nope.wav")
    assert err.value.fix


def test_empty_file(tmp_path):
    path = tmp_path / "empty.wav"
    path.write_bytes(b"")
    with pytest.raises(AudioError, match="empty"):
        load_audio(path)


def test_zero_samples(tmp_path):
    with pytest.raises(AudioError, match="no samples"):
        load_audio(_write(tmp_path, "zero.wav", np.zeros(0, dtype=np.float32)))


@pytest.mark.parametrize("payload", [b"RIFF\x24\x00\x00\x00WAVEfmt garbage" * 3, b"this is not audio\n" * 50])
def test_corrupt_or_wrong_format(tmp_path, payload):
    path = tmp_path / "bad.wav"
    path.write_bytes(payload)
    with pytest.raises(AudioError, match="cannot read") as err:
        load_audio(path)
    assert "WAV, FLAC or OGG" in err.value.fix


def test_truncated_flac(tmp_path, speech):
    x, sr = speech
    path = tmp_path / "cut.flac"
    sf.write(path, x, sr, format="FLAC")
    path.write_bytes(path.read_bytes()[:60])
    with pytest.raises(AudioError):
        load_audio(path)


def test_silence(tmp_path):
    with pytest.raises(AudioError, match="silent"):
        load_audio(_write(tmp_path, "silence.wav", np.zeros(32000, dtype=np.float32)))


def test_noise_without_speech():
    rng = np.random.default_rng(0)
    with pytest.raises(AudioError, match="no speech"):
        load_audio(0.05 * white_noise(3 * SAMPLE_RATE, rng), SAMPLE_RATE)


def test_too_short_speech(speech):
    x, sr = speech
    rng = np.random.default_rng(1)
    burst = x[int(0.3 * sr) : int(0.45 * sr)]  # 0.15 s of speech
    signal = np.concatenate([np.zeros(sr), burst, np.zeros(sr)]) + 1e-4 * rng.standard_normal(2 * sr + len(burst))
    with pytest.raises(AudioError, match="only 0."):
        load_audio(signal.astype(np.float32), sr)


def test_too_long(speech):
    x, sr = speech
    long = np.tile(x, int(np.ceil(31 * sr / len(x))))
    with pytest.raises(AudioError, match="at most 30 s"):
        load_audio(long, sr)


def test_nan_samples(speech):
    x, sr = speech
    y = x.copy()
    y[100] = np.nan
    with pytest.raises(AudioError, match="NaN"):
        load_audio(y, sr)


def test_clipping_warns(speech):
    x, sr = speech
    audio = load_audio(np.clip(8 * x, -1, 1), sr)
    assert any("clipped" in w for w in audio.warnings)


def test_vad_trims_silence_and_survives_noise(speech):
    x, sr = speech
    y = resample(x, sr, SAMPLE_RATE)
    inner = detect_speech(y, SAMPLE_RATE)
    pad = np.zeros(SAMPLE_RATE, dtype=np.float32)
    padded = np.concatenate([pad, y, pad])
    rng = np.random.default_rng(2)
    for snr in (None, 10.0):
        signal = padded if snr is None else mix_at_snr(padded, white_noise(len(padded), rng), snr, SAMPLE_RATE)
        audio = load_audio(signal, SAMPLE_RATE)
        # The speech span moves by the 1 s of padding and keeps its length within a few frames.
        assert audio.vad.start == pytest.approx(1.0 + inner.start, abs=0.12)
        assert audio.vad.end == pytest.approx(1.0 + inner.end, abs=0.2)
        assert audio.speech_duration < audio.duration - 1.6
        assert len(audio.speech_samples(widen_in_noise=False)) == pytest.approx(audio.speech_duration * SAMPLE_RATE, abs=2)
        extra = 0.0 if snr is None else 2 * NOISE_PAD_S  # in noise the recogniser hears a wider span (frontend.py)
        assert len(audio.speech_samples()) == pytest.approx((audio.speech_duration + extra) * SAMPLE_RATE, abs=2)


def test_mix_at_snr_hits_target(speech):
    x, sr = speech
    y = resample(x, sr, SAMPLE_RATE)
    rng = np.random.default_rng(3)
    others = [resample(synthesize(t)[0], 22050, SAMPLE_RATE) for t in ("give me the banana", "grab the cup")]
    for noise in (white_noise(len(y), rng), babble_noise(len(y), others, rng, talkers=4)):
        for snr in (20.0, 0.0):
            mix = mix_at_snr(y, noise, snr, SAMPLE_RATE)
            residual = mix - y * _gain(mix, y)
            measured = 10 * np.log10(active_power(y * _gain(mix, y), SAMPLE_RATE) / np.mean(residual**2))
            assert measured == pytest.approx(snr, abs=1.0)


def _gain(mix: np.ndarray, clean: np.ndarray) -> float:
    """The overall scale mix_at_snr applied against clipping (least squares of mix on clean)."""
    return float(np.dot(mix, clean) / np.dot(clean, clean))


def test_pinyin_with_tone_digits():
    assert to_pinyin("给我一个红色的苹果") == "gei3 wo3 yi2 ge4 hong2 se4 de5 ping2 guo3"


def test_speak_writes_wav(tmp_path):
    en = speak("which cup do you mean", tmp_path / "q.wav")
    zh = speak("你要哪个杯子", tmp_path / "q_zh.wav", speed=150)
    for path in (en, zh):
        data, rate = sf.read(path)
        assert rate == 22050 and len(data) > 0.5 * rate and np.abs(data).max() > 0.05


def test_microphone_without_sounddevice():
    try:
        import sounddevice  # noqa: F401
    except (ImportError, OSError):
        with pytest.raises(AudioError, match="pip install sounddevice"):
            record(1.0)
    else:
        pytest.skip("sounddevice is installed here; the missing-package message cannot be checked")


def test_error_rates():
    from saygrasp.speech.metrics import cer, wer

    assert wer("pick up the red apple", "Pick up, the red apple.") == 0.0
    assert wer("pick up the red apple", "pick the bread apple") == pytest.approx(2 / 5)
    assert cer("给我一个红色的苹果", "给我一个红色的，平果。") == pytest.approx(1 / 9)


def test_loaded_audio_passes_through(speech):
    """The app loads and checks the audio before the models; the recogniser takes the checked Audio."""
    x, sr = speech
    audio = load_audio(x, sr)
    assert load_audio(audio) is audio
