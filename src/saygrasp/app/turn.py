"""One command on its way through the pipeline's steps: its inputs, the result so far, the clock."""

from __future__ import annotations

import logging
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from saygrasp.app.results import PipelineResult, Stage, Status
from saygrasp.core.camera import RGBDFrame
from saygrasp.core.command import Command
from saygrasp.grasp.tried import FailedGrasp
from saygrasp.perception.look import SceneLook
from saygrasp.robot.collision import PlanningScene
from saygrasp.robot.driver import RobotDriver
from saygrasp.speech.audio import Audio

log = logging.getLogger("saygrasp.app.pipeline")

AudioInput = Audio | str | Path  # a recording: loaded (and so checked) already, or its path


class Timer:
    def __init__(self) -> None:
        self.timings: dict[str, float] = {}

    @contextmanager
    def stage(self, name: str) -> Iterator[None]:
        start = time.perf_counter()
        try:
            yield
        finally:
            self.timings[name] = self.timings.get(name, 0.0) + time.perf_counter() - start


@dataclass
class Turn:
    """One command on its way through the steps: the inputs, the result filled in step by step, the clock."""

    frame: RGBDFrame | None  # None only when running a plan made earlier (Pipeline.execute)
    driver: RobotDriver
    text: str | None
    audio: AudioInput | None
    question_path: Path | None
    result: PipelineResult
    timer: Timer
    command: Command | None = None  # already understood (a session's dialogue merged it): not parsed again
    doubted: str = ""  # what Whisper heard, when the command rests on the recogniser's guesses
    motion_scene: PlanningScene | None = None
    # Asked before anything moves: a sentence saying why the plan needs a yes first, or "" to go on.
    confirm: Callable[[PipelineResult], str] | None = None
    # The frame's command-free perception made ahead (or a callable waiting for it); None: look now.
    scene: SceneLook | Callable[[], SceneLook] | None = None
    failed_grasps: tuple[FailedGrasp, ...] = ()  # grasps that failed on the object: not tried again

    def look(self) -> SceneLook | None:
        """The look made ahead, waited for; None when there is none."""
        return self.scene() if callable(self.scene) else self.scene

    @property
    def spoken(self) -> bool:
        return self.audio is not None

    def stop(self, status: Status, stage: Stage, reason: str) -> PipelineResult:
        result = self.result
        result.status, result.stage, result.reason = status, stage, reason
        log.info("%s at %s: %s", status, stage, reason)
        return result
