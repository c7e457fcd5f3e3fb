"""A fast physics test of one grasp: a floating hand (a mocap body with the project's two slide
fingers and their force-limited drive, ``arms.gripper_build``: the Panda's hand by default, or any
robot's, ``arms.registry.gripper_of``) over the table and the objects, no arm and no motion planning.

``GraspTrial.trial(T_world_tcp, opening)``: the hand opens to ``opening`` at the pre-grasp
(``PREGRASP`` back along the approach), moves in, closes, lifts ``LIFT``; it succeeds when the
object rose at least ``RISE`` (``eval.episode.LIFT_SUCCESS_HEIGHT``) and the fingers still hold
something (their gap has not closed). A hand that would pass through the table fails without
physics: the arm could not put it there. Every trial starts from the same settled state.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import NDArray

from saygrasp.arms.gripper_build import GripperBuild, add_parallel_gripper
from saygrasp.arms.panda import HAND_BUILD
from saygrasp.core.gripper import PANDA_HAND, GripperGeometry
from saygrasp.core.transforms import matrix_to_quat_wxyz
from saygrasp.sim.build import build_spec
from saygrasp.sim.layout import Placement
from saygrasp.sim.scene import Scene

PREGRASP = 0.08  # m back along the approach
LIFT = 0.15  # m
RISE = 0.10  # m: eval.episode.LIFT_SUCCESS_HEIGHT
APPROACH_S, CLOSE_S, LIFT_S, HOLD_S = 0.25, 0.35, 0.45, 0.15
MIN_GAP = 0.002  # m: fingers closer than this hold nothing


@dataclass(frozen=True)
class TrialResult:
    success: bool
    rise: float  # m the object's body rose
    gap: float  # m between the pads at the end
    why: str = ""  # "", "hits_table", "dropped", "empty"


def _hand_pose(T_world_tcp: NDArray[np.float64], tcp_z: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Mocap (pos, quat) of the hand body for a TCP pose (the hand frame is the TCP's, back ``tcp_z``)."""
    R = T_world_tcp[:3, :3]
    return T_world_tcp[:3, 3] - tcp_z * R[:, 2], matrix_to_quat_wxyz(R)


def hand_below(T_world_tcp: NDArray[np.float64], opening: float, table_height: float,
               gripper: GripperGeometry = PANDA_HAND) -> bool:
    """Whether any corner of the palm or the fingers (at ``opening``) is below the table top."""
    boxes = [*gripper.finger_boxes(opening), gripper.palm_box()]
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
    corners = np.vstack([c + signs * h for c, h in boxes])
    z = corners @ T_world_tcp[2, :3] + T_world_tcp[2, 3]
    return bool(z.min() < table_height - 1e-3)


class GraspTrial:
    """The table, the placed objects and a floating hand; ``trial`` tests one grasp of ``target``."""

    def __init__(self, scene: Scene, placements: list[Placement], target: str, settle_s: float = 0.3,
                 gripper: GripperGeometry = PANDA_HAND, build: GripperBuild = HAND_BUILD) -> None:
        self.gripper, self.tcp_z = gripper, build.tcp_z
        spec, _ = build_spec(scene, placements, None)
        # A mocap body drags a free hand through a weld: the hand has a real velocity, so the pads'
        # friction carries the object (a mocap hand itself moves by teleporting, and friction sees it still).
        spec.worldbody.add_body(name="hand_target", mocap=True, pos=[0.0, 0.0, 2.0])
        hand = spec.worldbody.add_body(name="hand", pos=[0.0, 0.0, 2.0])
        hand.add_freejoint(name="hand/free")
        names = add_parallel_gripper(spec, hand, "hand/", gripper, build)
        weld = spec.add_equality(name="hand/weld", type=mujoco.mjtEq.mjEQ_WELD, name1="hand", name2="hand_target",
                                 objtype=mujoco.mjtObj.mjOBJ_BODY)
        weld.solref = [0.004, 1.0]
        weld.solimp = [0.99, 0.999, 0.001, 0.5, 2.0]
        self.model = spec.compile()
        self.data = mujoco.MjData(self.model)
        self.table_height = float(scene.table.height)
        self.target = self.model.body(target).id
        self.act = self.model.actuator(names.actuator).id
        self.fingers = [self.model.joint(j).qposadr[0] for j in names.finger_joints]
        self.hand_adr = self.model.joint("hand/free").qposadr[0]
        self._open(gripper.max_opening)
        mujoco.mj_forward(self.model, self.data)
        n = int(round(settle_s / self.model.opt.timestep))
        mujoco.mj_step(self.model, self.data, nstep=max(n, 1))
        self._qpos0 = self.data.qpos.copy()
        self._time0 = self.data.time

    def _open(self, opening: float) -> None:
        for adr in self.fingers:
            self.data.qpos[adr] = opening / 2
        self.data.ctrl[self.act] = opening

    def _reset(self) -> None:
        mujoco.mj_resetData(self.model, self.data)  # warm starts too: the same trial gives the same result
        self.data.qpos[:] = self._qpos0
        self.data.time = self._time0

    def _move(self, T_from: NDArray[np.float64], T_to: NDArray[np.float64], seconds: float) -> None:
        n = max(1, int(round(seconds / self.model.opt.timestep)))
        p0, q = _hand_pose(T_from, self.tcp_z)
        p1, _ = _hand_pose(T_to, self.tcp_z)
        self.data.mocap_quat[0] = q
        for i in range(1, n + 1):
            s = i / n
            s = 3 * s * s - 2 * s * s * s
            self.data.mocap_pos[0] = (1 - s) * p0 + s * p1
            mujoco.mj_step(self.model, self.data)

    def trial(self, T_world_tcp: NDArray[np.float64], opening: float) -> TrialResult:
        """Open, approach from the pre-grasp, close, lift; see the module doc."""
        T = np.asarray(T_world_tcp, dtype=float)
        opening = float(np.clip(opening, 0.0, self.gripper.max_opening))
        if hand_below(T, opening, self.table_height, self.gripper):
            return TrialResult(False, 0.0, opening, "hits_table")
        self._reset()
        pre = T.copy()
        pre[:3, 3] -= PREGRASP * T[:3, 2]
        self._open(opening)
        pos, quat = _hand_pose(pre, self.tcp_z)
        self.data.mocap_pos[0], self.data.mocap_quat[0] = pos, quat
        self.data.qpos[self.hand_adr:self.hand_adr + 3] = pos
        self.data.qpos[self.hand_adr + 3:self.hand_adr + 7] = quat
        mujoco.mj_forward(self.model, self.data)
        z0 = float(self.data.xpos[self.target][2])
        self._move(pre, T, APPROACH_S)
        self.data.ctrl[self.act] = 0.0
        mujoco.mj_step(self.model, self.data, nstep=int(round(CLOSE_S / self.model.opt.timestep)))
        up = T.copy()
        up[2, 3] += LIFT
        self._move(T, up, LIFT_S)
        mujoco.mj_step(self.model, self.data, nstep=int(round(HOLD_S / self.model.opt.timestep)))
        rise = float(self.data.xpos[self.target][2]) - z0
        gap = float(sum(self.data.qpos[a] for a in self.fingers))
        if gap < MIN_GAP:
            return TrialResult(False, rise, gap, "empty")
        return TrialResult(rise >= RISE, rise, gap, "" if rise >= RISE else "dropped")
