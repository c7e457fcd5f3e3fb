"""The simulator as a robot: tracks trajectories with the arm's position actuators and steps the physics.

It reads and commands only what a real robot exposes: joint positions, the
finger gap (from the finger joints, as a gripper's encoder would), and a
simulated fingertip contact signal (the finger geoms touching something that is
not the robot, as a tactile pad would); never object poses.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable
from typing import Protocol

import mujoco
import numpy as np
from numpy.typing import NDArray

from saygrasp.arms.models import RobotModel
from saygrasp.robot.trajectory import Trajectory

log = logging.getLogger(__name__)


class SimWorld(Protocol):
    """What ``SimDriver`` drives: a compiled model, its data and the robot in it (``sim.world.World``;
    tests pass stand-ins). A ``step(n)`` method, where the world has one, advances it (else ``mj_step``)."""

    model: mujoco.MjModel
    data: mujoco.MjData
    robot: RobotModel


class SimDriver:
    """``RobotDriver`` over a ``saygrasp.sim.world.World`` (anything with ``model``, ``data``, ``robot``).

    ``monitor(driver)`` is called after every control sample (evaluation code
    uses it to watch contacts); ``closed_once`` tells it whether the gripper
    has started closing yet. ``tracking_tol``: the largest joint error (rad) at
    the end of a move before it counts as blocked.
    """

    def __init__(self, world: SimWorld, monitor: Callable[["SimDriver"], None] | None = None,
                 tracking_tol: float = 0.05, settle_time: float = 0.3) -> None:
        self.world = world
        self.model: mujoco.MjModel = world.model
        self.data: mujoco.MjData = world.data
        self.robot = world.robot
        self.monitor = monitor
        self.tracking_tol = tracking_tol
        self.settle_time = settle_time
        self.closed_once = False
        m = self.model
        self._qadr = np.array([m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, j)]
                               for j in self.robot.arm_joints])
        self._act = np.array([mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, a) for a in self.robot.arm_actuators])
        self._grip = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, self.robot.gripper_actuator)
        self._grip_range = m.actuator_forcerange[self._grip].copy()
        self._grip_limited = bool(m.actuator_forcelimited[self._grip])
        finger_names = set(self.robot.finger_geom_names)
        self._finger_geoms = np.array([g for g in range(m.ngeom)
                                       if (mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, g) or "") in finger_names])
        base = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, self.robot.base_body)
        self._robot_body = np.zeros(m.nbody, dtype=bool)
        for b in range(m.nbody):
            a = b
            while a > 0 and a != base:
                a = int(m.body_parentid[a])
            self._robot_body[b] = a == base and b != 0
        self.sim_time = 0.0
        self._opening_goal: float | None = None  # the gap start_opening sent, until open/close_gripper
        # Set by stop() from any thread (a session's "stop", Ctrl-C); the stepping thread sees it at its
        # next control sample, holds where the arm is and refuses further moves until resume().
        self._halt = threading.Event()

    # -------------------------------------------------------------- stepping
    def _step(self, n: int) -> None:
        if hasattr(self.world, "step"):
            self.world.step(n)
        else:
            mujoco.mj_step(self.model, self.data, nstep=n)
        self.sim_time += n * self.model.opt.timestep

    def _run(self, seconds: float, done: Callable[[], bool] | None = None, chunk: float = 0.02) -> None:
        steps = max(1, int(round(chunk / self.model.opt.timestep)))
        t = 0.0
        while t < seconds and not self._halt.is_set():
            self._step(steps)
            t += steps * self.model.opt.timestep
            if self.monitor:
                self.monitor(self)
            if done and done():
                break

    # -------------------------------------------------------------- RobotDriver
    def joint_positions(self) -> NDArray[np.float64]:
        return self.data.qpos[self._qadr].copy()

    def stop(self) -> None:
        """Halt: the running move ends at its next control sample (within one controller period) and the
        servos hold the joint angles there; every move, open or close after it is refused until
        ``resume()``. Safe to call from another thread than the one stepping the simulation."""
        self._halt.set()

    @property
    def halted(self) -> bool:
        return self._halt.is_set()

    def resume(self) -> None:
        """Accept moves again after a stop (the next command)."""
        self._halt.clear()

    def _hold(self) -> None:
        self.data.ctrl[self._act] = self.joint_positions()

    def move_joints(self, trajectory: Trajectory) -> bool:
        if self._halt.is_set():
            self._hold()
            return False
        if len(trajectory) == 0:
            return True
        steps = max(1, int(round(trajectory.dt / self.model.opt.timestep)))
        # Velocity feed-forward where the robot model offers it (a position servo alone lags by kv/kp * qd).
        servo = getattr(self.robot, "servo_ctrl", None)
        for q, qd in zip(trajectory.positions, trajectory.velocities):
            if self._halt.is_set():
                self._hold()
                return False
            self.data.ctrl[self._act] = servo(q, qd) if servo else q
            self._step(steps)
            if self.monitor:
                self.monitor(self)
        goal = trajectory.end

        def arrived() -> bool:
            return float(np.max(np.abs(self.joint_positions() - goal))) < 0.01

        self._run(self.settle_time, arrived)
        err = float(np.max(np.abs(self.joint_positions() - goal)))
        if err > self.tracking_tol:
            log.info("move ended %.3f rad from its goal: blocked", err)
            self._hold()  # stop where it is, do not push on
            return False
        return not self._halt.is_set()

    def _gripper_until_still(self, max_time: float, lead: float = 0.1) -> float:
        """Step until the fingers move less than 0.2 mm in 50 ms. A new command first gets them going: up
        to ``lead`` s, until they have moved 0.2 mm (else they would count as still before they start)."""
        start = self.gripper_opening()
        last = [start]

        def still() -> bool:
            now = self.gripper_opening()
            moved = abs(now - last[0])
            last[0] = now
            return moved < 2e-4

        if lead > 0.0:
            self._run(lead, lambda: abs(self.gripper_opening() - start) >= 2e-4)
            last[0] = self.gripper_opening()
        self._run(max_time, still, chunk=0.05)
        return self.gripper_opening()

    def _command_opening(self, opening: float | None) -> float:
        g = self.robot.gripper
        target = g.max_opening if opening is None else float(np.clip(opening, 0.0, g.max_opening))
        self.model.actuator_forcerange[self._grip] = self._grip_range
        self.data.ctrl[self._grip] = self.robot.gripper_ctrl(target)
        return target

    def start_opening(self, opening: float) -> None:
        """The finger servo gets the new gap at once and the fingers move with every physics step after,
        the arm's included: nothing waits here."""
        if not self._halt.is_set():
            self._opening_goal = self._command_opening(opening)

    def open_gripper(self, opening: float | None = None) -> float:
        if self._halt.is_set():  # never let go of what it holds after a stop
            return self.gripper_opening()
        started = self._opening_goal
        target = self._command_opening(opening)
        self._opening_goal = None
        # Sent by start_opening already: the fingers are on their way (or there), nothing to get going.
        return self._gripper_until_still(1.0, lead=0.0 if started == target else 0.1)

    def close_gripper(self, force: float) -> float:
        if self._halt.is_set():
            return self.gripper_opening()
        self.closed_once = True
        self._opening_goal = None
        # The model's actuator force range is the gripper's full force; scale it to the asked limit.
        scale = float(np.clip(force / self.robot.gripper.force_limit, 0.05, 1.0))
        if self._grip_limited:
            self.model.actuator_forcerange[self._grip] = self._grip_range * scale
        self.data.ctrl[self._grip] = self.robot.gripper_ctrl(0.0)
        return self._gripper_until_still(1.5)

    def gripper_opening(self) -> float:
        return float(self.robot.gripper_opening(self.model, self.data))

    def in_contact(self) -> bool | None:
        ncon = self.data.ncon
        if ncon == 0 or len(self._finger_geoms) == 0:
            return False
        geom = self.data.contact.geom[:ncon]
        finger = np.isin(geom, self._finger_geoms)
        other_body = self.model.geom_bodyid[geom[:, ::-1]]
        touching = finger & ~self._robot_body[other_body]
        return bool(touching.any())
