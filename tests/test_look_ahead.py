"""Listen while looking (app/look_ahead.py): the turn decides on the look begun while the person spoke,
and only on a look of the world as it still is."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from saygrasp.app.config import PipelineConfig

DEMO = Path(str(resources.files("saygrasp.assets").joinpath("demo_scene.yaml")))


@pytest.mark.slow
def test_a_turn_decides_on_the_look_begun_while_the_person_spoke():
    from saygrasp.app.session import Session

    session = Session(DEMO, config=PipelineConfig(execute=False))
    looks: list[str] = []
    look = session.pipeline.look

    def counted(frame, joints, opening, colours="seen"):
        looks.append(colours)
        return look(frame, joints, opening, colours)

    session.pipeline.look = counted
    try:
        session.preload()
        plain = session.turn("pick up the blue can")  # a dry run: planned, reported as success, nothing moves
        assert plain.status == "success" and looks == ["none"]  # no look ahead: perception looked itself

        session.listening()  # the voice began: the frame is taken and perceived while the words come
        ahead = session.turn("pick up the blue can")
        assert looks == ["none", "seen"]  # decided on the look made ahead, not looked at again
        assert ahead.status == "success" and ahead.target["object"] == plain.target["object"]
        np.testing.assert_allclose(ahead.target["position"], plain.target["position"], atol=1e-6)
        assert session.looking.take() is None  # a look serves one turn

        session.listening()
        session.looking.forget()  # what a motion does: the look no longer holds (cancelled if not begun)
        session.turn("pick up the banana")
        assert looks[-1] == "none" and looks.count("none") == 2  # the turn looked again
    finally:
        session.close()


def test_the_speech_window_is_the_users_choice(library):
    from saygrasp.app.pipeline import Pipeline

    arm = None  # the recogniser is made without the arm's model
    assert Pipeline(library, arm, PipelineConfig(speech_window_s=8.0)).recognizer.window_seconds == 8.0
    assert Pipeline(library, arm, PipelineConfig()).recognizer.window_seconds is None  # Whisper's 30 s
