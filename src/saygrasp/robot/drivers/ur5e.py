"""UR5e through ``ur-rtde`` (``pip install 'saygrasp[ur5e]'``) with a Robotiq 2F-85 on the URCap socket.

Joint trajectories are streamed with ``servoJ`` at the trajectory's own rate
(it was timed within the limits by ``robot/trajectory.py``). The gripper speaks
the Robotiq URCap's ASCII protocol on port 63352 (``SET POS/SPE/FOR``,
``GET POS/OBJ``); its object-detection status is the contact signal.
"""

from __future__ import annotations

import logging
import threading
import socket
import time

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.extras import DriverError, require
from saygrasp.robot.trajectory import Trajectory

log = logging.getLogger(__name__)

MAX_OPENING = 0.085  # 2F-85 stroke, m


class RobotiqSocket:
    """The Robotiq URCap's socket protocol: positions 0 (open) .. 255 (closed)."""

    def __init__(self, host: str, port: int = 63352, timeout: float = 2.0) -> None:
        try:
            self._sock = socket.create_connection((host, port), timeout=timeout)
        except OSError as err:
            raise DriverError(f"cannot reach the Robotiq gripper at {host}:{port}: {err}",
                              "install and start the Robotiq URCap on the UR controller") from None
        self._cmd("SET ACT 1")
        self._cmd("SET GTO 1")

    def _cmd(self, text: str) -> str:
        self._sock.sendall((text + "\n").encode())
        return self._sock.recv(1024).decode().strip()

    def get(self, var: str) -> int:
        return int(self._cmd(f"GET {var}").split()[-1])

    def move(self, pos: int, speed: int = 128, force: int = 128, timeout: float = 3.0) -> None:
        self._cmd(f"SET POS {int(np.clip(pos, 0, 255))}")
        self._cmd(f"SET SPE {int(np.clip(speed, 0, 255))}")
        self._cmd(f"SET FOR {int(np.clip(force, 0, 255))}")
        t0 = time.monotonic()
        while self.get("OBJ") == 0 and time.monotonic() - t0 < timeout:  # 0 = still moving
            time.sleep(0.02)


class UR5eDriver:
    def __init__(self, host: str, max_force: float = 235.0, lookahead: float = 0.1, gain: int = 300) -> None:
        self._halt = threading.Event()  # set by stop() (any thread): the servo loop ends at its next period
        rtde_control = require("rtde_control", "ur5e", "ur-rtde")
        rtde_receive = require("rtde_receive", "ur5e", "ur-rtde")
        try:
            self._ctrl = rtde_control.RTDEControlInterface(host)
            self._recv = rtde_receive.RTDEReceiveInterface(host)
        except Exception as err:
            raise DriverError(f"cannot connect to the UR5e at {host!r}: {err}",
                              "check the IP and that the robot is in remote control mode") from None
        self._gripper = RobotiqSocket(host)
        self.max_force = max_force
        self.lookahead = lookahead
        self.gain = gain

    def joint_positions(self) -> NDArray[np.float64]:
        return np.asarray(self._recv.getActualQ(), dtype=float)

    def move_joints(self, trajectory: Trajectory) -> bool:
        if self.halted:
            return False
        try:
            for q in trajectory.positions:
                if self._halt.is_set():
                    return False  # stop() has already ended servoing and decelerated the joints
                t_start = self._ctrl.initPeriod()
                self._ctrl.servoJ(list(map(float, q)), 0.0, 0.0, trajectory.dt, self.lookahead, self.gain)
                self._ctrl.waitPeriod(t_start)
            self._ctrl.servoStop()
        except Exception as err:
            log.error("UR5e motion failed: %s", err)
            return False
        return float(np.max(np.abs(self.joint_positions() - trajectory.end))) < 0.02

    @property
    def halted(self) -> bool:
        return self._halt.is_set()

    def resume(self) -> None:
        self._halt.clear()

    def stop(self) -> None:
        """End servoing and decelerate the joints to rest (ur-rtde's stopJ, 2 rad/s^2)."""
        self._halt.set()
        self._ctrl.servoStop()
        self._ctrl.stopJ(2.0)

    def _pos_to_opening(self, pos: int) -> float:
        return MAX_OPENING * (1.0 - pos / 255.0)

    def open_gripper(self, opening: float | None = None) -> float:
        if self.halted:  # after a stop nothing moves, the fingers neither (RobotDriver.stop)
            return self.gripper_opening()
        width = MAX_OPENING if opening is None else float(np.clip(opening, 0.0, MAX_OPENING))
        self._gripper.move(round(255 * (1.0 - width / MAX_OPENING)))
        return self.gripper_opening()

    def start_opening(self, opening: float) -> None:
        # RobotiqSocket.move waits until the fingers stop: open before the arm moves.
        if not self.halted:
            self.open_gripper(opening)

    def close_gripper(self, force: float) -> float:
        if self.halted:
            return self.gripper_opening()
        self._gripper.move(255, force=round(255 * min(1.0, force / self.max_force)))
        return self.gripper_opening()

    def gripper_opening(self) -> float:
        return self._pos_to_opening(self._gripper.get("POS"))

    def in_contact(self) -> bool | None:
        return self._gripper.get("OBJ") in (1, 2)  # 1/2 = stopped on an object while opening/closing
