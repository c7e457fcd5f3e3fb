"""What happened when a pick or place plan ran on a robot."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

# The stage an execution reached (or failed in). "done" = ran to the end.
Stage = Literal["plan", "open", "transit", "approach", "close", "lift", "place", "release", "retreat", "done"]


@dataclass(frozen=True)
class Outcome:
    """The robot's own verdict on a pick/place: from finger width and contact, never from the simulator.

    ``success``: the object is (or was put down) where the plan wanted it, as far
    as the robot can tell. ``stage``: where the run ended (``"done"`` on
    success, else the stage that failed). ``reason``: one human sentence.
    ``finger_opening``: the finger gap (m) measured after the lift (or at the
    failure). ``in_contact``: the driver's contact signal at that moment
    (``None`` when the hardware has no such signal). ``retreated``: whether the
    arm backed off safely after a failure. ``timings``: stage -> seconds of
    execution on the robot's clock (wall time for real drivers, the simulation clock for the
    simulator: ``execution.robot_clock``).
    ``stopped``: the run ended because someone stopped the arm (``stage`` is where).
    """

    success: bool
    stage: Stage
    reason: str
    finger_opening: float = float("nan")
    in_contact: bool | None = None
    retreated: bool = False
    timings: dict[str, float] = field(default_factory=dict)
    stopped: bool = False
