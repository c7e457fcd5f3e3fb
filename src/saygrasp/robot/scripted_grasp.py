"""A scripted top-down pick at a KNOWN object position: the robot models' physics check.

Not part of the pipeline (which must find objects itself): the caller passes
where the object is. Used by ``tests/test_robot_physics.py`` (issue 2 item 7:
each robot closes on and lifts a cube, a can and an apple) and by
``benchmarks/render_robots.py``.

Sequence: pre-grasp ``pregrasp`` m above the grasp, a straight descent
(Cartesian waypoints, each solved with ``solve_ik`` seeded by the previous),
close with the force limit, lift ``lift`` m straight up, hold. The arm is
driven only through its position actuators' ctrl (joint targets from IK).
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass, field

import mujoco
import numpy as np
from numpy.typing import ArrayLike, NDArray

from saygrasp.core.errors import MotionError
from saygrasp.robot.ik import IKSolver
from saygrasp.arms.models import RobotModel

log = logging.getLogger(__name__)

# Top-down TCP orientation: x along world x, closing axis y along world -y, approach z down.
R_TOP_DOWN = np.diag([1.0, -1.0, -1.0])


@dataclass
class PickLog:
    """What happened, sampled at every phase boundary (times in s, heights in m)."""

    phases: list[tuple[str, float]] = field(default_factory=list)
    object_z: list[tuple[float, float]] = field(default_factory=list)
    openings: list[tuple[float, float]] = field(default_factory=list)
    max_ik_position_error: float = 0.0


def top_down_pose(position: ArrayLike, yaw: float = 0.0) -> NDArray[np.float64]:
    """``T_world_tcp`` pointing straight down at ``position``, turned ``yaw`` about world z."""
    c, s = np.cos(yaw), np.sin(yaw)
    Rz = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    T = np.eye(4)
    T[:3, :3] = Rz @ R_TOP_DOWN
    T[:3, 3] = np.asarray(position, dtype=float)
    return T


class ScriptedPick:
    """Drives one robot in a compiled model through a known-position pick."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, robot: RobotModel,
                 on_step: Callable[[float], None] | None = None,
                 on_phase: Callable[[str], None] | None = None) -> None:
        self.model, self.data, self.robot = model, data, robot
        self.ik = IKSolver(model, robot)
        self._act = robot.actuator_ids(model)
        self._grip = model.actuator(robot.gripper_actuator).id
        self._qadr = robot.arm_qpos_adr(model)
        self.on_step = on_step  # called after every step with the sim time (e.g. to grab frames)
        self.on_phase = on_phase  # called with the phase name at every phase boundary
        self.log = PickLog()

    # -- primitives -------------------------------------------------------------
    def q(self) -> NDArray[np.float64]:
        return self.data.qpos[self._qadr].copy()

    def set_home(self, opening: float | None = None) -> None:
        """Teleport to the home pose, gripper open, targets = state."""
        self.robot.reset_home(self.model, self.data, opening)

    def step(self, seconds: float) -> None:
        n = max(1, int(round(seconds / self.model.opt.timestep)))
        for _ in range(n):
            mujoco.mj_step(self.model, self.data)
            if self.on_step is not None:
                self.on_step(self.data.time)

    def move_joints(self, q_goal: ArrayLike, seconds: float) -> None:
        """Smooth (minimum-jerk) joint-space move of the targets from the current targets to ``q_goal``."""
        q0 = self.data.ctrl[self._act].copy()
        q1 = np.asarray(q_goal, dtype=float)
        n = max(1, int(round(seconds / self.model.opt.timestep)))
        for i in range(1, n + 1):
            s = i / n
            s = 10 * s**3 - 15 * s**4 + 6 * s**5
            self.data.ctrl[self._act] = q0 + s * (q1 - q0)
            mujoco.mj_step(self.model, self.data)
            if self.on_step is not None:
                self.on_step(self.data.time)

    def solve(self, T: NDArray[np.float64], seed: NDArray[np.float64]) -> NDArray[np.float64]:
        res = self.ik.solve(T, seed)
        if not res.success:
            raise MotionError(f"scripted pick: IK failed: {res.message}", "place the object within reach")
        self.log.max_ik_position_error = max(self.log.max_ik_position_error, res.position_error)
        return res.q

    def move_line(self, T_from: NDArray[np.float64], T_to: NDArray[np.float64], seconds: float,
                  waypoints: int = 10) -> None:
        """Straight-line TCP move: IK at ``waypoints`` points, joint targets interpolated between them."""
        seed = self.data.ctrl[self._act].copy()
        for k in range(1, waypoints + 1):
            T = T_from.copy()
            T[:3, 3] = T_from[:3, 3] + (k / waypoints) * (T_to[:3, 3] - T_from[:3, 3])
            seed = self.solve(T, seed)
            q0 = self.data.ctrl[self._act].copy()
            n = max(1, int(round(seconds / waypoints / self.model.opt.timestep)))
            for i in range(1, n + 1):
                self.data.ctrl[self._act] = q0 + (i / n) * (seed - q0)
                mujoco.mj_step(self.model, self.data)
                if self.on_step is not None:
                    self.on_step(self.data.time)

    def gripper(self, opening: float, seconds: float) -> None:
        self.data.ctrl[self._grip] = self.robot.gripper_ctrl(opening)
        self.step(seconds)

    def _mark(self, phase: str, body_id: int) -> None:
        t = float(self.data.time)
        self.log.phases.append((phase, t))
        self.log.object_z.append((t, float(self.data.xpos[body_id][2])))
        self.log.openings.append((t, self.robot.gripper_opening(self.model, self.data)))
        if self.on_phase is not None:
            self.on_phase(phase)

    # -- the pick ---------------------------------------------------------------
    def pick(self, grasp_position: ArrayLike, body_id: int, pregrasp: float = 0.10, lift: float = 0.15,
             hold: float = 1.0, yaw: float = 0.0) -> PickLog:
        """Pre-grasp, descend, close, lift, hold; returns the log (the caller judges success)."""
        T_grasp = top_down_pose(grasp_position, yaw)
        T_pre = T_grasp.copy()
        T_pre[2, 3] += pregrasp
        T_lift = T_grasp.copy()
        T_lift[2, 3] += lift
        self._mark("start", body_id)
        q_pre = self.solve(T_pre, self.data.ctrl[self._act].copy())
        self.move_joints(q_pre, 1.5)
        self.step(0.3)
        self._mark("pregrasp", body_id)
        self.move_line(T_pre, T_grasp, 1.0)
        self.step(0.3)
        self._mark("grasp", body_id)
        self.gripper(0.0, 1.0)
        self._mark("closed", body_id)
        self.move_line(T_grasp, T_lift, 1.5)
        self.step(0.2)
        self._mark("lifted", body_id)
        self.step(hold)
        self._mark("held", body_id)
        return self.log


def object_in_hand(model: mujoco.MjModel, data: mujoco.MjData, robot: RobotModel, body_id: int) -> tuple[bool, str]:
    """Both fingers touch the object and its centre lies between the finger pads' planes."""
    finger_ids = {model.geom(n).id for n in robot.finger_geom_names}
    left = {model.geom(n).id for n in robot.finger_geom_names if "left" in n}
    touching = set()
    for c in data.contact[: data.ncon]:
        for a, b in ((c.geom1, c.geom2), (c.geom2, c.geom1)):
            if a in finger_ids and model.geom_bodyid[b] == body_id:
                touching.add("left" if a in left else "right")
    site = model.site(robot.tcp_site).id
    R = data.site_xmat[site].reshape(3, 3)
    p_tcp = R.T @ (data.xpos[body_id] - data.site_xpos[site])
    opening = robot.gripper_opening(model, data)
    between = abs(p_tcp[1]) < opening / 2 + 1e-3 and abs(p_tcp[0]) < 0.05
    ok = touching == {"left", "right"} and between
    return ok, f"fingers touching: {sorted(touching)}, object in TCP frame {np.round(p_tcp, 4).tolist()}, opening {opening:.4f} m"
