"""The real Whisper base model on real espeak-ng speech (loaded once for the module)."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from saygrasp.speech import load_audio, to_simplified, vocabulary_prompt, vocabulary_prompts
from saygrasp.speech.metrics import cer, wer
from saygrasp.speech.tts import speak


@pytest.fixture(scope="module")
def prompts(library) -> dict[str, str]:
    return vocabulary_prompts(library)


def test_vocabulary_prompt_lists_objects_and_colours(library):
    en = vocabulary_prompt(None, "en")
    zh = vocabulary_prompt(None, "zh")
    assert "whiteboard marker" in en and "red" in en and "left of" in en
    assert "苹果" in zh and "红色" in zh
    entry = next(iter(library))
    assert entry.name.replace("_", " ") in vocabulary_prompt(library, "en")
    with pytest.raises(ValueError):
        vocabulary_prompt(None, "fr")


def test_english_command(tmp_path, recognizer, prompts):
    text = "pick up the red apple to the left of the mug"
    audio = load_audio(speak(text, tmp_path / "en.wav", voice="en-us", speed=160))
    tr = recognizer.transcribe(audio, prompt=prompts)
    assert tr.ok and tr.language == "en" and tr.language_probability > 0.5
    assert wer(text, tr.text) <= 0.2, tr.text
    assert 0.5 < tr.confidence <= 1.0
    assert {"encode", "decode", "total"} <= tr.timings.keys()
    assert tr.timings["total"] < 15.0  # generous: the 1.2 s target is measured by the benchmark


def test_mandarin_command_is_simplified(tmp_path, recognizer, prompts):
    text = "把桌子上的那个红色的苹果放在我的前面"
    audio = load_audio(speak(text, tmp_path / "zh.wav", speed=150))
    tr = recognizer.transcribe(audio, prompt=prompts)
    assert tr.ok and tr.language == "zh", tr
    assert to_simplified(tr.text) == tr.text  # no Traditional characters left
    assert cer(text, tr.text) <= 0.35, tr.text
    # The colour and the destination must survive; the object word itself is the
    # weak spot of espeak Mandarin (苹果 heard as 瓶 in some runs; see docs/benchmarks.md).
    assert "红色" in tr.text and "前面" in tr.text


def test_traditional_to_simplified():
    assert to_simplified("給我一個紅色的蘋果，放在盤子左邊") == "给我一个红色的苹果，放在盘子左边"


def test_language_can_be_forced(tmp_path, recognizer, prompts):
    audio = load_audio(speak("give me the banana", tmp_path / "b.wav"))
    tr = recognizer.transcribe(audio, prompt=prompts, language="en")
    assert tr.language == "en" and tr.language_probability == 1.0 and "detect" not in tr.timings
    assert "banana" in tr.text.lower()


def test_other_language_is_not_guessed(tmp_path, recognizer, prompts):
    audio = load_audio(speak("Je voudrais la pomme rouge qui est à gauche de la tasse", tmp_path / "fr.wav", voice="fr-fr"))
    tr = recognizer.transcribe(audio, prompt=prompts)
    # Either rejected as another language, or at least not turned into a confident valid command.
    assert tr.status == "unsupported_language" or tr.confidence < 0.6, tr


def _listen(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "saygrasp", "listen", *args], capture_output=True, text=True, timeout=300)


@pytest.mark.slow  # a subprocess that loads Whisper
def test_listen_cli(tmp_path):
    wav = speak("give me the yellow banana", tmp_path / "cmd.wav")
    proc = _listen(str(wav), "--language", "en")
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert "banana" in out["transcript"]["text"].lower() and out["transcript"]["language"] == "en"
    assert "command" in out


# One case stays in the fast subset; each is a subprocess that imports saygrasp (~3 s).
@pytest.mark.parametrize("kind", ["missing", pytest.param("corrupt", marks=pytest.mark.slow),
                                  pytest.param("silent", marks=pytest.mark.slow)])
def test_listen_cli_bad_audio_one_line(tmp_path, kind):
    path = tmp_path / "bad.wav"
    if kind == "corrupt":
        path.write_bytes(b"not a wav file at all" * 20)
    elif kind == "silent":
        import soundfile as sf

        sf.write(path, np.zeros(16000, dtype=np.float32), 16000)
    proc = _listen(str(path))
    assert proc.returncode == 2
    lines = [line for line in proc.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("error:") and "Fix:" in lines[0], proc.stderr
    assert "Traceback" not in proc.stderr and proc.stdout == ""


def test_transcript_is_corrected_against_the_library_vocabulary(tmp_path, recognizer, prompts, library):
    from saygrasp.speech.correction import TranscriptCorrector

    audio = load_audio(speak("pick up the red apple", tmp_path / "c.wav", voice="en-us", speed=160))
    tr = recognizer.transcribe(audio, prompt=prompts)  # the prompts carry the library
    assert tr.ok and tr.raw_text
    expected = TranscriptCorrector(library).correct(tr.raw_text, tr.language)
    assert tr.text == expected.text and tr.corrections == expected.changes
    assert tr.to_dict()["raw_text"] == tr.raw_text
    # A plain string prompt has no library: nothing is corrected.
    plain = recognizer.transcribe(audio, prompt=prompts["en"], language="en")
    assert plain.text == plain.raw_text and plain.corrections == ()
