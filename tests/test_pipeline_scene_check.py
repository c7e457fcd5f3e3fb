"""The spoken command against the table, in the pipeline (app/interpret.py via Pipeline._understand):
a name the library lacks is read as the sound-alike that is in view when the audio fits it as well,
and stays refused when the audio does not."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import pytest

from saygrasp.app.config import PipelineConfig
from saygrasp.app.pipeline import Pipeline
from saygrasp.app.sim_run import run_episode
from saygrasp.language import parse
from saygrasp.speech.hearing import Hypothesis
from saygrasp.speech.transcript import Transcript

DEMO_SCENE = Path(str(resources.files("saygrasp.assets").joinpath("demo_scene.yaml")))
DEMO_WAV = Path(str(resources.files("saygrasp.assets").joinpath("demo_command.wav")))


class FakeHearing:
    def __init__(self, logprobs: dict[str, float]) -> None:
        self.logprobs = logprobs

    def sound_alikes(self, text: str) -> list[str]:
        return [t for t in self.logprobs if t != text]

    def score(self, texts: list[str], prompted: bool = True) -> list[Hypothesis]:
        return [Hypothesis(t, self.logprobs[t]) for t in texts]


class HeardRecognizer:
    """Stands in for Whisper: 'hears' ``text``, judged by the real parser, with sound-alikes scored as given."""

    def __init__(self, text: str, logprobs: dict[str, float]) -> None:
        self.text, self.logprobs, self.read_command, self.model = text, logprobs, parse, None

    def prepare(self, library) -> None:
        pass

    def transcribe(self, audio, prompt=None, language=None, library=None) -> Transcript:
        return Transcript(self.text, "en", 1.0, 0.9, command=parse(self.text, library, language="en"),
                          hearing=FakeHearing({self.text: -3.0, **self.logprobs}))


def _run(library, recognizer: HeardRecognizer, scene_check: bool = True):
    def factory(world):
        pipe = Pipeline(library, world.robot, PipelineConfig(execute=False, scene_check=scene_check, speak_questions=False),
                        T_world_base=world.scene.robot.T_world_base)
        pipe._recognizer = recognizer
        return pipe

    return run_episode(DEMO_SCENE, audio=DEMO_WAV, library=library, pipeline_factory=factory)


@pytest.mark.slow
def test_a_name_the_library_lacks_is_taken_as_the_sound_alike_on_the_table(library):
    heard = "pick up the bandana"
    assert parse(heard, library).status == "rejected"
    result = _run(library, HeardRecognizer(heard, {"pick up the banana": -3.0, "pick up the panda": -3.2}))
    assert result.status == "planned", result.reason
    assert result.command.target.object_name == "banana" and result.perception.target is not None


@pytest.mark.slow
@pytest.mark.parametrize("scene_check,logprob", [(True, -60.0), (False, -3.0)])
def test_it_stays_refused_when_the_audio_does_not_fit_or_the_check_is_off(library, scene_check, logprob):
    result = _run(library, HeardRecognizer("pick up the bandana", {"pick up the banana": logprob}), scene_check)
    assert result.status == "rejected" and result.stage == "language" and "bandana" in result.reason


@pytest.mark.slow
def test_the_session_takes_the_sound_alike_on_the_table_and_says_what_it_heard(library):
    from saygrasp.app.session import Session

    session = Session(DEMO_SCENE, config=PipelineConfig(execute=False, speak_questions=False), look_while_listening=False)
    session.pipeline._recognizer = HeardRecognizer("pick up the bandana", {"pick up the banana": -3.0})
    heard: list[str] = []
    result = session.turn(DEMO_WAV, on_event=lambda kind, data: heard.append(data["text"]) if kind == "heard" else None)
    assert heard == ["pick up the bandana", "pick up the banana"]
    assert result.status not in ("refused", "failed", "asked"), result.reason
    assert result.target is not None and "banana" in str(result.target)
    session.pipeline._recognizer = HeardRecognizer("pick up the bandana", {"pick up the banana": -60.0})
    assert session.turn(DEMO_WAV).status == "refused"
