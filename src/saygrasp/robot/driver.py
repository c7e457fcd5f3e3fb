"""One interface for every robot the motion stage drives: the simulator and real arms.

Execution (``robot/execution.py``) talks only to a ``RobotDriver``; the
simulator driver (``drivers/sim.py``) and the thin real-robot adapters
(``drivers/panda.py``, ``drivers/ur5e.py``) implement it, and ``DryRunDriver``
logs the commands it would send without moving anything (for checking a
plan before it goes to hardware).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from saygrasp.robot.trajectory import Trajectory

log = logging.getLogger(__name__)


@runtime_checkable
class RobotDriver(Protocol):
    """What execution needs from a robot. Distances in metres, forces in newtons, angles in radians."""

    def joint_positions(self) -> NDArray[np.float64]:
        """Current arm joint positions (n,)."""
        ...

    def move_joints(self, trajectory: Trajectory) -> bool:
        """Follow a timed joint trajectory; ``False`` if the robot stopped early (fault, tracking error)."""
        ...

    def open_gripper(self, opening: float | None = None) -> float:
        """Open to ``opening`` (m; ``None`` = fully); returns the finger gap reached."""
        ...

    def start_opening(self, opening: float) -> None:
        """Send the fingers towards ``opening`` (m) and return at once where the gripper can move while
        the arm does (the simulator); a gripper whose commands block (libfranka's ``move``) simply opens
        here. ``open_gripper`` afterwards waits for whatever is left."""
        ...

    def close_gripper(self, force: float) -> float:
        """Close with at most ``force`` N until the fingers stop; returns the finger gap they stopped at."""
        ...

    def gripper_opening(self) -> float:
        """The finger gap now (m)."""
        ...

    def in_contact(self) -> bool | None:
        """Whether the fingers feel an object (``None`` where the hardware has no such signal)."""
        ...

    def stop(self) -> None:
        """Halt the arm at once (Ctrl-C, "stop"): hold the current configuration. Callable from any
        thread; every move, open and close after it is refused (returns at once) until ``resume()``."""
        ...

    @property
    def halted(self) -> bool:
        """Whether ``stop()`` was called since the last ``resume()``."""
        ...

    def resume(self) -> None:
        """Accept motion again (the next command, after a stop)."""
        ...


@dataclass
class DryRunDriver:
    """Logs every command it would send; moves a virtual arm so a whole plan can run through it.

    ``commands`` keeps (name, details) for inspection; the gripper closes to
    ``closes_to`` (default: fully), so a dry run reports a failed grasp unless
    told the width an object would stop the fingers at.
    """

    q: NDArray[np.float64]
    max_opening: float = 0.08
    closes_to: float = 0.0
    commands: list[tuple[str, dict]] = field(default_factory=list)
    opening: float = 0.0
    stopped: bool = False

    def __post_init__(self) -> None:
        self.q = np.asarray(self.q, dtype=float).copy()

    def _send(self, name: str, **details) -> None:
        self.commands.append((name, details))
        log.info("dry run: %s %s", name, details)

    def joint_positions(self) -> NDArray[np.float64]:
        return self.q.copy()

    def move_joints(self, trajectory: Trajectory) -> bool:
        if self.stopped:
            return False
        self._send(
            "move_joints",
            samples=len(trajectory),
            duration=round(trajectory.duration, 3),
            start=np.round(trajectory.start, 4).tolist(),
            end=np.round(trajectory.end, 4).tolist(),
        )
        self.q = trajectory.end.copy()
        return True

    def open_gripper(self, opening: float | None = None) -> float:
        self.opening = self.max_opening if opening is None else float(min(opening, self.max_opening))
        self._send("open_gripper", opening=round(self.opening, 4))
        return self.opening

    def start_opening(self, opening: float) -> None:
        if not self.stopped:
            self._send("start_opening", opening=round(float(min(opening, self.max_opening)), 4))
            self.opening = float(min(opening, self.max_opening))

    def close_gripper(self, force: float) -> float:
        self._send("close_gripper", force=float(force))
        self.opening = float(self.closes_to)
        return self.opening

    def gripper_opening(self) -> float:
        return self.opening

    def stop(self) -> None:
        self._send("stop")
        self.stopped = True

    @property
    def halted(self) -> bool:
        return self.stopped

    def resume(self) -> None:
        self.stopped = False

    def in_contact(self) -> bool | None:
        return None
