"""Franka Panda through ``panda-python`` (``pip install 'saygrasp[panda]'``): a thin ``RobotDriver`` adapter.

Joint trajectories go to panda-python's joint-waypoint motion generator (which
times them itself within the robot's limits, so our waypoints are thinned to
every ``waypoint_stride``-th sample); the Franka Hand via libfranka's gripper:
``move`` to open, ``grasp`` with a force limit to close, its ``is_grasped``
flag as the contact signal.
"""

from __future__ import annotations

import logging
import threading

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.extras import DriverError, require
from saygrasp.robot.trajectory import Trajectory

log = logging.getLogger(__name__)


class PandaDriver:
    def __init__(self, hostname: str, speed_factor: float = 0.2, waypoint_stride: int = 50,
                 gripper_speed: float = 0.05) -> None:
        self._halt = threading.Event()  # set by stop() (any thread): later moves are refused
        panda_py = require("panda_py", "panda", "panda-python")
        libfranka = require("panda_py.libfranka", "panda", "panda-python")
        try:
            self._panda = panda_py.Panda(hostname)
            self._gripper = libfranka.Gripper(hostname)
        except Exception as err:  # the library raises its own network/permission errors
            raise DriverError(f"cannot connect to the Panda at {hostname!r}: {err}",
                              "check the robot's IP, that FCI is enabled and the brakes are open") from None
        self.speed_factor = speed_factor
        self.waypoint_stride = waypoint_stride
        self.gripper_speed = gripper_speed
        self.max_opening = 0.08

    def joint_positions(self) -> NDArray[np.float64]:
        return np.asarray(self._panda.get_state().q, dtype=float)

    def move_joints(self, trajectory: Trajectory) -> bool:
        if self.halted:
            return False
        waypoints = list(trajectory.positions[:: self.waypoint_stride]) + [trajectory.end]
        try:
            return bool(self._panda.move_to_joint_position(waypoints, speed_factor=self.speed_factor))
        except Exception as err:
            log.error("Panda motion failed: %s", err)
            return False

    @property
    def halted(self) -> bool:
        return self._halt.is_set()

    def resume(self) -> None:
        self._halt.clear()

    def stop(self) -> None:
        """Stop the running motion controller: libfranka brings the arm to rest."""
        self._halt.set()
        self._panda.stop_controller()

    def open_gripper(self, opening: float | None = None) -> float:
        if self.halted:  # after a stop nothing moves, the fingers neither (RobotDriver.stop)
            return self.gripper_opening()
        width = self.max_opening if opening is None else float(min(opening, self.max_opening))
        self._gripper.move(width, self.gripper_speed)
        return self.gripper_opening()

    def start_opening(self, opening: float) -> None:
        # libfranka's Gripper.move blocks until the fingers are there: open before the arm moves.
        if not self.halted:
            self.open_gripper(opening)

    def close_gripper(self, force: float) -> float:
        if self.halted:
            return self.gripper_opening()
        # Wide epsilons: succeed wherever the fingers stop between fully open and fully closed.
        self._gripper.grasp(0.0, self.gripper_speed, float(force), 0.08, 0.08)
        return self.gripper_opening()

    def gripper_opening(self) -> float:
        return float(self._gripper.read_once().width)

    def in_contact(self) -> bool | None:
        return bool(self._gripper.read_once().is_grasped)
