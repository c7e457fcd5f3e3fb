"""Spoken commands made of the recogniser's guesses are asked back, not run (app/plausibility.py).

The transcripts are real: Whisper base on the committed neural-voice recordings
(tests/data/recordings), as bench_speech wrote them (raw = Whisper, text = after correction
and rescoring)."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from saygrasp.eval.slots import load_corpus
from saygrasp.language import parse
from saygrasp.app.plausibility import doubt, review
from saygrasp.speech.transcript import Transcript
from speech_accuracy import Case, corpus_sample, tally

DATA = Path(__file__).parent / "data"
# test_recorded_non_commands_are_never_acted_on: on an AMD EPYC (CTranslate2 with oneDNN) none of the 22 is
# acted on; without the doubt review 2 are (the French, read "tiniest littlest BLUE", and 给我一个茶壶, "长胡").
NON_COMMANDS_ACTED_ON = 0


def _doubt(library, text, raw, corrections, language):
    command = parse(text, library, language=language)
    assert command.status == "ok", command.message  # each case is an ok parse without the rule
    return doubt(command, text, raw, corrections, library)


@pytest.mark.parametrize("said, text, raw, corrections, language, rule", [
    # French: every content word but "blue" a correction, two superlatives of one property or of two.
    ("ramasse la tasse bleue", "tiniest littlest BLUE", "RANNEST LIGHT TAST BLUE",
     [("RANNEST", "tiniest"), ("LIGHT TAST", "littlest")], "en", "stacked_superlatives"),
    ("ramasse la tasse bleue", "tallest largest BLUE", "RANNEST LIGHT TAST BLUE",
     [("RANNEST", "tiniest"), ("LIGHT TAST", "littlest"), ("tiniest littlest BLUE", "tallest largest BLUE")],
     "en", "stacked_superlatives"),
    # "wash it" heard as Mandarin; the bottle is all the correction's.
    ("wash it", "水瓶。", "刷瓶。", [("刷瓶", "水瓶")], "zh", "nothing_heard"),
    # 你好机器人 at white noise 10 dB: a greeting, with an object made out of 几去.
    ("你好机器人", "你好积木人。", "你好几去人。", [("几去", "积木")], "zh", "nothing_heard"),
    # Objects the library lacks, read as "a long one" / "the frontmost one" by dropping characters.
    ("给我一个茶壶", "给我一个长胡。", "给我一个长胡。", [], "zh", "unread_wildcard"),
    ("给我一个甜甜圈", "给我一个前前车。", "给我一个前前车。", [], "zh", "unread_wildcard"),
])
def test_guessed_command_is_doubted(library, said, text, raw, corrections, language, rule):
    found = _doubt(library, text, raw, corrections, language)
    assert found is not None and found.rule == rule, (said, found)
    assert raw.strip() in found.message and "again" in found.message


@pytest.mark.parametrize("said, text, raw, corrections, language", [
    # A correction next to words Whisper heard itself: the command stands.
    ("拿起积木", "拿起积木。", "拿起节目。", [("节目", "积木")], "zh"),
    ("拿起记号笔", "拿起记号笔。", "拿起去好比。", [("去好比", "记号笔")], "zh"),
    ("get the tin can", "Get the tin can.", "Get the thin can.", [("thin", "tin")], "en"),
    ("hand the scissors to me", "And the scissors to me.", "And the scissors to be.", [("be", "me")], "en"),
    # One superlative guessed, no other: "the smallest" is a fair reading.
    ("pick up the smallest cup", "Pick up the smallest cup.", "Pick up the smaller cup.",
     [("smaller", "smallest")], "en"),
    # Unknown characters after a determiner or a multi-character word are Whisper's slips the
    # parser rightly reads past (for 那个 / the end of the command).
    ("给我红色的那个", "给我红色的那点。", "给我红色的那点。", [], "zh"),
    ("给我离我最近的那个", "给我与我最近的那种。", "给我与我最近的那种。", [], "zh"),
    ("最左边的", "最左边等。", "最左边等。", [], "zh"),
])
def test_command_with_heard_words_stands(library, said, text, raw, corrections, language):
    assert _doubt(library, text, raw, corrections, language) is None, said


def test_no_corpus_text_is_doubted(library):
    """Typed text is Whisper-free: as its own 'raw' transcript no corpus command may be doubted."""
    for language in ("en", "zh"):
        for entry in load_corpus(DATA / f"commands_{language}.yaml"):
            text = entry["text"].strip()
            command = parse(text, library, language=language)
            assert doubt(command, text, text, (), library) is None, text


def test_review_turns_a_doubt_into_a_question(library):
    command = parse("水瓶。", library, language="zh")
    transcript = Transcript("水瓶。", "zh", 0.9, 0.4, raw_text="刷瓶。", corrections=(("刷瓶", "水瓶"),))
    asked = review(command, transcript, library)
    assert asked.status == "ambiguous" and "刷瓶" in asked.message
    assert asked.target == command.target  # what was read is kept, for the question
    heard = Transcript("拿起积木。", "zh", 0.9, 0.6, raw_text="拿起节目。", corrections=(("节目", "积木"),))
    kept = parse("拿起积木。", library, language="zh")
    assert review(kept, heard, library) is kept


def _recording(voice: str, text: str) -> Path:
    manifest = yaml.safe_load((DATA / "recordings" / voice / "manifest.yaml").read_text(encoding="utf-8"))
    return DATA / "recordings" / voice / next(r["file"] for r in manifest["recordings"] if r["text"] == text)


def test_recorded_non_commands_are_never_acted_on(recognizer, library):
    """Recordings of what is no command here (objects the library lacks, other languages, greetings,
    ambiguous references; a sample of both corpora, and the French and "wash it" whose guessed readings
    this module's cases come from), through the recogniser, the parser and the doubt review: at most
    NON_COMMANDS_ACTED_ON is taken as an ok command. Counted, since one recording's reading turns on the
    CPU's int8 rounding (tests/speech_accuracy.py)."""
    cases = [Case("en-joe", t) for t in corpus_sample("en-joe", commands=False, every=6)]
    cases += [Case("zh-baker", t) for t in corpus_sample("zh-baker", commands=False, every=4)]
    cases += [Case("en-joe", "ramasse la tasse bleue"), Case("en-joe", "wash it")]
    result = tally(recognizer, library, cases)
    assert len(cases) == 22 and len(result.wrong) <= NON_COMMANDS_ACTED_ON, str(result)


def _spoken_episode(library, recognizer, voice: str, said: str):
    """The demo scene's episode for the recording of ``said``, with the session's (real) recogniser."""
    from importlib import resources

    from saygrasp.app.sim_run import run_episode
    from saygrasp.app.pipeline import Pipeline

    def factory(world):
        pipe = Pipeline(library, world.robot, T_world_base=world.scene.robot.T_world_base)
        pipe._recognizer = recognizer  # the model loads once
        pipe.config.speak_questions = False
        return pipe

    scene = Path(str(resources.files("saygrasp.assets").joinpath("demo_scene.yaml")))
    return run_episode(scene, audio=_recording(voice, said), library=library, pipeline_factory=factory)


def test_pipeline_asks_back_a_guessed_spoken_command(library, recognizer):
    """End to end: the French recording is asked back at the language stage; the arm never moves."""
    result = _spoken_episode(library, recognizer, "en-joe", "ramasse la tasse bleue")
    assert result.status in ("ambiguous", "rejected") and result.stage in ("speech", "language"), \
        (result.status, result.stage, result.reason)
    assert result.perception is None and result.outcome is None and result.plan is None
