"""The spoken text is parsed once: the pipeline acts on the Command the recogniser judged its reading by,
and parses only when the recogniser had none (or read with another parser)."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from saygrasp.app.pipeline import Pipeline
from saygrasp.app.sim_run import run_episode
from saygrasp.language import parse
from saygrasp.speech.transcript import Transcript

DEMO_SCENE = Path(str(resources.files("saygrasp.assets").joinpath("demo_scene.yaml")))
DEMO_WAV = Path(str(resources.files("saygrasp.assets").joinpath("demo_command.wav")))


class HeardRecognizer:
    """Stands in for Whisper only: 'hears' a fixed text and, like the Recognizer, judges it with the
    real parser when ``judged`` (the Transcript then carries that Command)."""

    def __init__(self, text: str, judged: bool, read_command=parse):
        self.text, self.judged, self.read_command = text, judged, read_command
        self.model = None

    def prepare(self, library) -> None:
        pass

    def transcribe(self, audio, prompt=None, language=None, library=None) -> Transcript:
        command = self.read_command(self.text, library, language="en") if self.judged else None
        return Transcript(self.text, "en", 1.0, 0.9, command=command)


def _run(library, recognizer, monkeypatch):
    calls: list[str] = []
    real = Pipeline.understand

    def counting(self, text):
        calls.append(text)
        return real(self, text)

    monkeypatch.setattr(Pipeline, "understand", counting)

    def factory(world):
        pipe = Pipeline(library, world.robot, T_world_base=world.scene.robot.T_world_base)
        pipe._recognizer = recognizer
        pipe.config.speak_questions = False
        return pipe

    return run_episode(DEMO_SCENE, audio=DEMO_WAV, library=library, pipeline_factory=factory), calls


def test_the_recognisers_command_is_acted_on_without_a_second_parse(library, monkeypatch):
    result, calls = _run(library, HeardRecognizer("pick up the teapot", judged=True), monkeypatch)
    assert calls == []
    assert result.command is result.transcript.command  # the very Command the reading was judged by
    assert result.status == "rejected" and result.stage == "language" and "teapot" in result.reason


def test_without_a_judged_command_the_pipeline_parses_the_text(library, monkeypatch):
    result, calls = _run(library, HeardRecognizer("pick up the teapot", judged=False), monkeypatch)
    assert calls == ["pick up the teapot"]
    assert result.status == "rejected" and result.stage == "language"


def test_a_command_judged_by_another_parser_is_parsed_again(library, monkeypatch):
    def other_parser(text, library, language=None):
        return parse("pick up the mug", library)  # a reader that is not ours: its Command is not trusted

    result, calls = _run(library, HeardRecognizer("pick up the teapot", True, other_parser), monkeypatch)
    assert calls == ["pick up the teapot"] and result.stage == "language" and "teapot" in result.reason
