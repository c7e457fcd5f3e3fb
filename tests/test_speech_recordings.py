"""The neural-voice recordings of the command corpora (tests/data/recordings/, made by
benchmarks/record_voices.py): complete, decodable, and understood by the real recogniser."""

from __future__ import annotations

from pathlib import Path

import pytest
import soundfile as sf
import yaml

from saygrasp.core.errors import AudioError
from saygrasp.eval.bench import _check_recorded
from saygrasp.eval.slots import load_corpus
from saygrasp.eval.suites import load_suite, seed2_episodes
from saygrasp.speech.recordings import Recordings, is_recordings_folder
from speech_accuracy import Case, corpus_sample, tally

DATA = Path(__file__).parent / "data"
VOICES = {"en-joe": "en", "zh-baker": "zh"}
# Of the 26 sampled clean recordings (test_recorded_commands_are_understood), measured on an AMD EPYC
# (CTranslate2 with oneDNN): 23 right, 3 confidently wrong ("ball" for "bowl", 记号笔 and 笔 misheard);
# without the vocabulary prompt a fourth is wrong (勺子 beside 碗 heard as 给望碗). One reading of slack
# each way for another CPU's rounding (an Intel CPU reads some of these otherwise): the bounds catch a
# broken recogniser or parser (a few wrong commands more), not the prompt's single reading.
RECORDED_RIGHT, RECORDED_WRONG = 21, 4


def _manifest(voice: str) -> dict:
    return yaml.safe_load((DATA / "recordings" / voice / "manifest.yaml").read_text(encoding="utf-8"))


@pytest.mark.parametrize("voice", sorted(VOICES))
def test_every_corpus_command_is_recorded_or_listed_as_unsayable(voice):
    manifest = _manifest(voice)
    recorded = {r["text"] for r in manifest["recordings"] if r["source"] == "corpus"}
    skipped = set(manifest["skipped"])
    texts = {e["text"].strip() for e in load_corpus(DATA / f"commands_{VOICES[voice]}.yaml")}
    missing = sorted(texts - recorded - skipped)
    assert not missing, f"not recorded (run benchmarks/record_voices.py --voice {voice}): {missing[:5]}"
    assert not recorded - texts, "recordings of texts no longer in the corpus"
    folder = DATA / "recordings" / voice
    assert {p.name for p in folder.glob("*.opus")} == {r["file"] for r in manifest["recordings"]}


@pytest.mark.parametrize("voice", sorted(VOICES))
def test_recordings_decode_to_16k_mono_of_the_listed_length(voice):
    manifest = _manifest(voice)
    for record in manifest["recordings"][::25]:
        info = sf.info(DATA / "recordings" / voice / record["file"])
        assert info.samplerate == 16000 and info.channels == 1
        assert info.duration == pytest.approx(record["seconds"], abs=0.05)


def test_recorded_commands_are_understood(recognizer, library):
    """A sample of the clean corpus recordings of both voices, through the recogniser as the pipeline
    hears them: nearly all parse to the command said (compared by its slots, not its words), and at most
    RECORDED_WRONG to another command the arm would act on. One recording's exact reading turns on the
    CPU's int8 rounding (tests/speech_accuracy.py); the count does not."""
    cases = [Case("en-joe", t) for t in corpus_sample("en-joe", commands=True, every=30)]
    cases += [Case("zh-baker", t) for t in corpus_sample("zh-baker", commands=True, every=20)]
    cases += [Case("en-joe", "pick up the red apple to the left of the mug"),  # the demo's command
              Case("zh-baker", "把桌子上的那个红色的苹果放在我的前面"), Case("zh-baker", "拿起香蕉和柠檬之间的苹果")]
    result = tally(recognizer, library, cases)
    assert len(cases) == 26 and len(result.right) >= RECORDED_RIGHT and len(result.wrong) <= RECORDED_WRONG, str(result)


@pytest.mark.slow  # decodes every recording a suite plays (~20 s)
def test_the_builtin_speech_suites_can_play_in_the_recorded_voice():
    """``saygrasp bench --suite seed2_table --voices tests/data/recordings/en-joe`` has every command
    (remake with ``record_voices.py --list-suite-texts`` and ``--voice en-joe`` after a suite changes)."""
    folder = DATA / "recordings" / "en-joe"
    assert is_recordings_folder(folder) and not is_recordings_folder("en-us")
    for name in ("seed2_table", "speech_noise"):
        suite, _ = load_suite(name)
        voiced = suite.model_copy(update={"speech": suite.speech.model_copy(update={"voices": [str(folder)]})})
        specs = [s for s in seed2_episodes(voiced, "panda") if s.speech is not None]  # same texts for the UR5e
        assert specs and all(s.speech["voice"] == str(folder) for s in specs)
        _check_recorded(specs)  # raises for a command with no recording


def test_recordings_folder_errors_name_the_problem(tmp_path):
    with pytest.raises(AudioError, match="no manifest.yaml"):
        Recordings.load(tmp_path)
    (tmp_path / "manifest.yaml").write_text("recordings: [{text: pick up the cup}]\n")
    with pytest.raises(AudioError, match="malformed"):
        Recordings.load(tmp_path)
    (tmp_path / "manifest.yaml").write_text("recordings: [{text: Pick up the cup., file: cup.opus}]\n")
    recordings = Recordings.load(tmp_path)
    with pytest.raises(AudioError, match="is missing"):
        recordings.audio_for("pick up  the cup")  # found (case, spaces, end punctuation ignored), file absent
    with pytest.raises(AudioError, match="no recording of 'pick up the mug'"):
        recordings.audio_for("pick up the mug")
