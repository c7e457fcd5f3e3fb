"""The record of what the arm did, kept whatever happens to the run.

``RecordingDriver`` wraps any ``RobotDriver`` (simulator, real arm, dry run) and
logs every command it forwards, so a run that is interrupted, or whose report
cannot be written, can still say what moved. ``write_record`` writes
``result.json`` into the run's folder, and where that fails (disk full, the
folder gone) into a fallback file whose path it returns, so the message can
name it.
"""

from __future__ import annotations

import logging
import tempfile
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterator

import numpy as np

from saygrasp.app.outputs import OutputError, OutputFolder
from saygrasp.core.io import atomic_write_json
from saygrasp.robot.driver import RobotDriver
from saygrasp.robot.trajectory import Trajectory

log = logging.getLogger(__name__)

# Commands that change the world (joint_positions / gripper_opening only read it).
_MOTIONS = ("move_joints", "open_gripper", "start_opening", "close_gripper")


@dataclass
class MotionLog:
    """The commands sent to the arm, in order, with the time each was sent (s since the log began)."""

    entries: list[dict[str, Any]] = field(default_factory=list)
    started: float = field(default_factory=time.monotonic)
    in_progress: str | None = None  # the command being executed when the log was read

    @property
    def moved(self) -> bool:
        return bool(self.entries)

    def to_dict(self) -> dict[str, Any]:
        return {"moved": self.moved, "commands": list(self.entries), "interrupted_during": self.in_progress}


class RecordingDriver:
    """Forwards to ``driver`` and logs each command that moves the arm or the gripper."""

    def __init__(self, driver: RobotDriver, log_: MotionLog | None = None) -> None:
        self._driver = driver
        self.motion = log_ or MotionLog()

    def __getattr__(self, name: str) -> Any:  # reads (joint_positions, world, ...) pass straight through: any type
        return getattr(self._driver, name)

    def _call(self, name: str, details: dict[str, object], *args: object) -> Any:  # the command's own result
        entry = {"command": name, "t": round(time.monotonic() - self.motion.started, 3), **details}
        self.motion.entries.append(entry)  # logged before it is sent: an interrupt mid-motion still shows it
        self.motion.in_progress = name
        result = getattr(self._driver, name)(*args)
        self.motion.in_progress = None
        entry["result"] = _plain(result)
        return result

    def move_joints(self, trajectory: Trajectory) -> bool:
        return self._call("move_joints", {"duration": round(float(trajectory.duration), 3),
                                          "start": _plain(trajectory.start), "end": _plain(trajectory.end)},
                          trajectory)

    def open_gripper(self, opening: float | None = None) -> float:
        return self._call("open_gripper", {"opening": opening}, opening)

    def start_opening(self, opening: float) -> None:
        self._call("start_opening", {"opening": opening}, opening)

    def close_gripper(self, force: float) -> float:
        return self._call("close_gripper", {"force": float(force)}, force)

    def stop(self) -> None:
        """Halt the arm now (the driver's own stop call, where it has one)."""
        stop = getattr(self._driver, "stop", None)
        if stop is None:
            return
        try:
            stop()
            self.motion.entries.append({"command": "stop", "t": round(time.monotonic() - self.motion.started, 3)})
        except Exception as err:  # a stop that fails must not hide the interrupt that asked for it
            log.error("the arm's stop call failed: %s", err)


def _plain(value: object) -> object:
    if isinstance(value, np.ndarray):
        return np.round(value.astype(float), 5).tolist()
    if isinstance(value, (np.floating, np.integer, np.bool_)):
        return value.item()
    return value


def write_record(folder: OutputFolder | None, record: dict[str, Any]) -> Path:
    """Write ``record`` as the run's ``result.json``; if that fails, to a fallback file. Returns where."""
    if folder is not None:
        try:
            return atomic_write_json(folder.file("result.json"), record)
        except (OSError, OutputError) as err:  # the folder went away or filled up mid-run
            log.error("cannot write %s: %s", folder.path / "result.json", err)
    fallback_dir = Path(tempfile.gettempdir()) / "saygrasp-records"
    fallback_dir.mkdir(parents=True, exist_ok=True)
    path = fallback_dir / f"result-{time.strftime('%Y%m%d-%H%M%S')}-{time.monotonic_ns() % 10**6}.json"
    return atomic_write_json(path, record)


def interrupted_record(err: BaseException, request: dict[str, Any], motion: MotionLog) -> dict[str, Any]:
    """``result.json`` for a run that did not finish: what was asked, why it stopped, what moved."""
    interrupted = isinstance(err, KeyboardInterrupt)
    return {
        "status": "interrupted" if interrupted else "error",
        "reason": "interrupted (Ctrl-C)" if interrupted else f"{type(err).__name__}: {err}",
        "request": request,
        "motion": motion.to_dict(),
    }


@contextmanager
def recorded_run(driver: RecordingDriver, folder: OutputFolder | None, request: dict[str, Any]) -> Iterator[None]:
    """Around the part of a run that may move the arm: on Ctrl-C or a crash, stop the arm, write the
    "interrupted" / "error" record of what it was sent, name where in the exception, and let it go on."""
    try:
        yield
    except BaseException as err:
        if folder is not None:
            driver.stop()
            where = write_record(folder, interrupted_record(err, request, driver.motion))
            err.add_note(f"the record of this run is {where}")
        raise
