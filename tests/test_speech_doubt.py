"""A transcript the recogniser itself doubts is not acted on (speech/doubt.py): the rules on their
own (fast), then on real audio through Whisper (slow): narrow-band telephone audio, names with no
command, recogniser loops, a forced language the speech is not in, and clean speech kept."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
import soundfile as sf

from saygrasp.speech import load_audio, vocabulary_prompts
from saygrasp.speech.doubt import (
    LOG_PROB_THRESHOLD,
    NO_SPEECH_THRESHOLD,
    doubt_language,
    doubt_reading,
    object_list,
    repeated_unit,
    tokens_of,
)
from saygrasp.speech.recordings import Recordings
from saygrasp.speech.tts import speak

RECORDINGS = Path(__file__).parent / "data" / "recordings"
needs_sox = pytest.mark.skipif(shutil.which("sox") is None, reason="sox is not installed")


def _segments(logprob: float, no_speech: float = 0.01, tokens: int = 8) -> list[SimpleNamespace]:
    return [SimpleNamespace(avg_logprob=logprob, no_speech_prob=no_speech, tokens=tokens)]


@pytest.fixture(scope="module")
def prompts(library):
    return vocabulary_prompts(library)


# -- the rules, without a model -----------------------------------------------------------------

@pytest.mark.parametrize("text", ["拼拼拼拼", "名字名字名字", "把桌子拿出来,把桌子拿出来。", "the the the",
                                  "3-4-4-5-5-5-5", "Pick up the, pick up the, pick up the"])
def test_loops_are_found(text):
    assert repeated_unit(tokens_of(text)) is not None


@pytest.mark.parametrize("text", ["pick up the orange orange", "Pick up the red apple.", "给我一个红色的苹果",
                                  "put the cup to the left of the cup", "拿起盘子左边的橙子", "the red, the red one"])
def test_commands_are_no_loops(text):
    assert repeated_unit(tokens_of(text)) is None


@pytest.mark.parametrize("text,language", [("Apple, banana, mug.", "en"), ("Red, green, yellow.", "en"),
                                           ("Toy block and wide box", "en"), ("Apple banana mug.", "en"),
                                           ("red apple tennis ball", "en"), ("苹果、香蕉、马克杯。", "zh"),
                                           ("一个苹果，一个香蕉", "zh")])
def test_names_without_a_command_are_a_list(prompts, text, language):
    assert object_list(text, prompts[language]) is not None


@pytest.mark.parametrize("text,language", [("The red apple.", "en"), ("Mug, please.", "en"),
                                           ("pick up the apple, the red one", "en"), ("apple next to the mug", "en"),
                                           ("green apple", "en"), ("tennis ball", "en"),
                                           ("红色的苹果", "zh"), ("苹果，给我", "zh")])
def test_commands_and_single_names_are_no_list(prompts, text, language):
    assert object_list(text, prompts[language]) is None


def test_each_rule_says_why(prompts):
    sure = _segments(-0.05)
    assert doubt_reading("Pick up the red apple.", sure, prompts["en"]) is None
    low = doubt_reading("Pick up the red apple.", _segments(LOG_PROB_THRESHOLD - 0.2), prompts["en"])
    assert low.reason == "low_logprob" and "unsure" in low.message() and "again" in low.message()
    quiet = doubt_reading("Pick up the red apple.", _segments(-0.3, NO_SPEECH_THRESHOLD + 0.1), prompts["en"])
    assert quiet.reason == "no_speech" and "no speech" in quiet.message()
    loop = doubt_reading("the red " * 12, sure, prompts["en"])
    assert loop.reason == "repetition" and "repeats" in loop.message()
    names = doubt_reading("Apple, banana, mug.", sure, prompts["en"])
    assert names.reason == "object_list" and "object names" in names.message()
    # Narrow band alone is no doubt; with a reading Whisper was unsure of, or no command, it is.
    assert doubt_reading("Pick up the red apple.", sure, prompts["en"], narrow_band=True, bandwidth_hz=3900) is None
    for segments, is_command in ((_segments(-0.7), True), (sure, False)):
        weak = doubt_reading("Give me banana.", segments, prompts["en"], True, 3900, is_command)
        assert weak.reason == "narrow_band" and "telephone" in weak.message() and "3.9 kHz" in weak.message()


def test_forced_language_doubt():
    english = "Pick up the red apple."
    # Detection agrees, or the forced reading is sure and in the forced script: the flag is followed.
    assert doubt_language("en", "en", 0.99, english, _segments(-0.6), None) is None
    assert doubt_language("en", "zh", 0.9, english, _segments(-0.05), None) is None
    for forced, text, logprob in (("zh", "把桌子拿出来。", -0.6), ("zh", english, -0.05), ("en", english, -0.3)):
        detected = "en" if forced == "zh" else "zh"
        doubt = doubt_language(forced, detected, 0.97, text, _segments(logprob), None)
        asked, heard = ("Mandarin", "English") if forced == "zh" else ("English", "Mandarin")
        assert doubt.reason == "language_mismatch"
        assert asked in doubt.message() and heard in doubt.message() and f"--language {forced}" in doubt.message()
    # Detection only unsure of another language, the reading in the forced script: followed when the reading
    # stands, named when the reading is doubted anyway (the flag is then the likelier cause).
    unsure = doubt_reading("把桌子拿出来。", _segments(LOG_PROB_THRESHOLD - 0.15))
    assert doubt_language("zh", "en", 0.3, "把桌子拿出来。", _segments(-0.3), None) is None
    named = doubt_language("zh", "en", 0.3, "把桌子拿出来。", _segments(LOG_PROB_THRESHOLD - 0.15), unsure)
    assert named is not None and "--language zh" in named.message()


def _narrow(path: Path, out: Path) -> Path:
    """A telephone line: down to 8 kHz and back to 16 kHz with sox."""
    low = out.with_suffix(".8k.wav")
    if Path(path).suffix != ".wav":  # sox reads no opus: through soundfile to a WAV first
        data, rate = sf.read(str(path))
        path = out.with_suffix(".src.wav")
        sf.write(str(path), data, rate)
    subprocess.run(["sox", str(path), "-r", "8000", str(low)], check=True)
    subprocess.run(["sox", str(low), "-r", "16000", str(out)], check=True)
    return out


@needs_sox
def test_narrow_band_is_measured(tmp_path):
    wide = speak("pick up the red apple", tmp_path / "wide.wav")
    recorded = Recordings.load(RECORDINGS / "en-joe").audio_for("pick up the red apple")
    for source in (wide, recorded):
        full = load_audio(source)
        assert not full.narrow_band and full.bandwidth_hz > 7000 and not full.warnings
        narrow = load_audio(_narrow(source, tmp_path / f"{Path(source).stem}.nb.wav"))
        assert narrow.narrow_band and narrow.bandwidth_hz < 4500 and narrow.original_rate == 16000
        assert any("telephone" in w for w in narrow.warnings)


# -- through Whisper ---------------------------------------------------------------------------

@pytest.mark.slow
@needs_sox
def test_telephone_names_are_asked_again(tmp_path, recognizer, prompts):
    """Names and no command on a telephone line: the recogniser's list is not taken as a pick."""
    audio = load_audio(_narrow(speak("apple, banana, mug", tmp_path / "list.wav"), tmp_path / "list.nb.wav"))
    tr = recognizer.transcribe(audio, prompt=prompts)
    assert not tr.ok and tr.status == "unclear" and tr.doubt in ("object_list", "narrow_band"), tr
    assert "telephone" in tr.message and "again" in tr.message


@pytest.mark.slow
def test_beeps_are_not_a_command(tmp_path, recognizer, prompts):
    """A tone that passes the voice-activity check: whatever Whisper writes is doubted, and says why."""
    t = np.arange(int(0.3 * 16000)) / 16000
    beep = 0.3 * np.sin(2 * np.pi * 440 * t)
    gap = np.zeros(int(0.3 * 16000))
    path = tmp_path / "beeps.wav"
    sf.write(path, np.concatenate([gap, beep, gap, beep, gap, beep, gap]), 16000)
    tr = recognizer.transcribe(load_audio(path), prompt=prompts)
    assert not tr.ok, tr
    if tr.status == "unclear":
        assert tr.doubt in ("low_logprob", "no_speech", "repetition", "object_list", "narrow_band")
        assert "I am not sure I heard you" in tr.message
    else:
        assert tr.status == "no_speech" and tr.message


def _recording(voice: str, text: str) -> Path:
    return Recordings.load(RECORDINGS / voice).audio_for(text)


@pytest.mark.slow
@pytest.mark.parametrize("voice,text,forced", [("en-joe", "pick up the red apple", "zh"),
                                               ("zh-baker", "拿起红色的苹果", "en")])
def test_forced_language_the_speech_is_not_in(recognizer, prompts, voice, text, forced):
    tr = recognizer.transcribe(load_audio(_recording(voice, text)), prompt=prompts, language=forced)
    spoken = "zh" if forced == "en" else "en"
    assert not tr.ok and tr.detected_language == spoken and tr.detected_probability >= 0.8, tr
    assert tr.doubt == "language_mismatch"
    asked, heard = ("Mandarin", "English") if forced == "zh" else ("English", "Mandarin")
    assert asked in tr.message and heard in tr.message and f"--language {forced}" in tr.message


@pytest.mark.slow
@pytest.mark.parametrize("voice,language", [("en-joe", "en"), ("zh-baker", "zh")])
def test_clean_recordings_are_not_doubted(recognizer, prompts, voice, language):
    """Clean recorded commands, detected or forced to their own language, stay ok (8 per voice)."""
    recordings = Recordings.load(RECORDINGS / voice)
    paths = sorted(recordings.files.values())[::25][:8]
    for path in paths:
        audio = load_audio(path)
        for forced in (None, language):
            tr = recognizer.transcribe(audio, prompt=prompts, language=forced)
            assert tr.status == "ok" and not tr.doubt, (path.name, forced, tr.text, tr.message)
            assert tr.detected_language == language


def _listen(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "saygrasp", "listen", *args], capture_output=True, text=True,
                          timeout=300)


@pytest.mark.slow
@needs_sox
def test_listen_exits_1_when_it_doubts(tmp_path):
    path = _narrow(speak("apple, banana, mug", tmp_path / "list.wav"), tmp_path / "list.nb.wav")
    proc = _listen(str(path))
    assert proc.returncode == 1, proc.stderr
    assert "Traceback" not in proc.stderr and "telephone" in proc.stderr
    assert json.loads(proc.stdout)["transcript"]["status"] == "unclear"
