"""The ``RobotModel`` handle: what other stages need to know about an arm inside a MuJoCo model.

``arms/registry.py``'s ``add_robot`` builds an arm and returns one; the shared
building blocks are in ``builders.py`` and ``gripper_build.py``, the
arm-specific numbers in ``panda.py`` and ``ur5e.py``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import mujoco
import numpy as np
from numpy.typing import ArrayLike, NDArray

from saygrasp.core.gripper import GripperGeometry

RobotName = Literal["panda", "ur5e"]

VISUAL_GROUP = 2
COLLISION_GROUP = 3


@dataclass(frozen=True, eq=False)
class RobotModel:
    """Names, limits and gripper numbers of one robot inside a MuJoCo model.

    All names are full names (prefix included). Arrays are in the order of
    ``arm_joints``. ``T_world_base`` is where the base was placed.
    """

    name: str
    prefix: str
    arm_joints: tuple[str, ...]
    arm_actuators: tuple[str, ...]
    gripper_actuator: str
    tcp_site: str
    base_body: str
    home_qpos: NDArray[np.float64]
    joint_lower: NDArray[np.float64]
    joint_upper: NDArray[np.float64]
    velocity_limits: NDArray[np.float64]  # rad/s
    acceleration_limits: NDArray[np.float64]  # rad/s^2 (what robot/planning.py times trajectories with)
    gripper: GripperGeometry
    hand_geom_names: tuple[str, ...]  # palm + fingers collision geoms
    finger_geom_names: tuple[str, ...]  # finger + pad collision geoms
    # Additions beyond the shared contract (optional for callers):
    finger_joints: tuple[str, str] = ("", "")
    pad_geom_names: tuple[str, ...] = ()
    arm_geom_names: tuple[str, ...] = ()  # collision geoms of the arm links (not the hand)
    arm_body_names: tuple[str, ...] = ()  # moving arm links, base to flange
    effort_limits: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))  # N m
    servo_kp: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))  # N m / rad
    servo_kv: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))  # N m s / rad
    T_world_base: NDArray[np.float64] = field(default_factory=lambda: np.eye(4))
    # rad/s^3; empty where the maker publishes none (benchmarks report the trajectories' jerk against it).
    jerk_limits: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))

    @property
    def n_arm(self) -> int:
        return len(self.arm_joints)

    def gripper_ctrl(self, opening_m: float) -> float:
        """The gripper actuator's ctrl for a finger gap ``opening_m`` (m), clipped to the stroke.

        ``0.0`` closes on whatever is between the pads with the force limit.
        """
        return float(np.clip(opening_m, 0.0, self.gripper.max_opening))

    def servo_ctrl(self, q_des: ArrayLike, qd_des: ArrayLike | None = None) -> NDArray[np.float64]:
        """Arm ctrl that tracks ``q_des`` moving at ``qd_des`` without lag.

        A position servo's force is ``kp (ctrl - q) - kv qd``: fed ``q_des`` alone it
        trails a moving target by ``kv / kp * qd``. ``ctrl = q_des + kv / kp * qd_des``
        turns it into ``kp (q_des - q) + kv (qd_des - qd)``, a PD tracker. Clipped
        to the joint limits (the actuators' ctrlrange).
        """
        q = np.asarray(q_des, dtype=float)
        if qd_des is not None:
            q = q + (self.servo_kv / self.servo_kp) * np.asarray(qd_des, dtype=float)
        return np.clip(q, self.joint_lower, self.joint_upper)

    def gripper_opening(self, model: mujoco.MjModel, data: mujoco.MjData) -> float:
        """The current finger gap (m), from the two finger joints."""
        adr = [model.jnt_qposadr[model.joint(j).id] for j in self.finger_joints]
        return float(data.qpos[adr[0]] + data.qpos[adr[1]])

    def arm_qpos_adr(self, model: mujoco.MjModel) -> NDArray[np.int64]:
        """qpos addresses of the arm joints, in ``arm_joints`` order."""
        return np.array([model.jnt_qposadr[model.joint(j).id] for j in self.arm_joints])

    def arm_dof_adr(self, model: mujoco.MjModel) -> NDArray[np.int64]:
        """qvel (dof) addresses of the arm joints, in ``arm_joints`` order."""
        return np.array([model.jnt_dofadr[model.joint(j).id] for j in self.arm_joints])

    def actuator_ids(self, model: mujoco.MjModel) -> NDArray[np.int64]:
        return np.array([model.actuator(a).id for a in self.arm_actuators])

    def reset_home(self, model: mujoco.MjModel, data: mujoco.MjData, opening: float | None = None) -> None:
        """Teleport the arm to ``home_qpos`` and the fingers to ``opening`` (default: fully open), targets = state.

        (The geared finger drive takes ~1 s to open from closed; this skips that wait.)
        """
        op = self.gripper.max_opening if opening is None else self.gripper_ctrl(opening)
        data.qpos[self.arm_qpos_adr(model)] = self.home_qpos
        data.qvel[self.arm_dof_adr(model)] = 0.0
        data.ctrl[self.actuator_ids(model)] = self.home_qpos
        for j in self.finger_joints:
            jid = model.joint(j).id
            data.qpos[model.jnt_qposadr[jid]] = op / 2
            data.qvel[model.jnt_dofadr[jid]] = 0.0
        data.ctrl[model.actuator(self.gripper_actuator).id] = op
        mujoco.mj_forward(model, data)

    def within_limits(self, q: ArrayLike, tol: float = 1e-9) -> bool:
        q = np.asarray(q, dtype=float)
        return bool(np.all(q >= self.joint_lower - tol) and np.all(q <= self.joint_upper + tol))


@dataclass(frozen=True, eq=False)
class ArmLimits:
    """One arm's published numbers, in joint order: home pose, limits, servo gains."""

    home_qpos: NDArray[np.float64]
    joint_lower: NDArray[np.float64]
    joint_upper: NDArray[np.float64]
    velocity_limits: NDArray[np.float64]
    acceleration_limits: NDArray[np.float64]
    effort_limits: NDArray[np.float64]
    kp: NDArray[np.float64]
    kv: NDArray[np.float64]
    jerk_limits: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))  # rad/s^3, empty: unpublished


@dataclass(frozen=True)
class GripperNames:
    """Full names of the parts ``add_parallel_gripper`` added."""

    tcp_site: str
    actuator: str
    finger_joints: tuple[str, str]
    palm_geoms: tuple[str, ...]
    finger_geoms: tuple[str, ...]
    pad_geoms: tuple[str, ...]


def assemble_robot_model(
    name: str, prefix: str, limits: ArmLimits, gripper: GripperGeometry, names: GripperNames,
    joints: list[str], actuators: list[str], base_body: str, bodies: list[str], arm_geoms: list[str],
    T_world_base: NDArray[np.float64],
) -> RobotModel:
    """The ``RobotModel`` of an arm the builder has just added (``bodies[0]`` is the fixed base)."""
    return RobotModel(
        name=name,
        prefix=prefix,
        arm_joints=tuple(joints),
        arm_actuators=tuple(actuators),
        gripper_actuator=names.actuator,
        tcp_site=names.tcp_site,
        base_body=base_body,
        home_qpos=limits.home_qpos.copy(),
        joint_lower=limits.joint_lower.copy(),
        joint_upper=limits.joint_upper.copy(),
        velocity_limits=limits.velocity_limits.copy(),
        acceleration_limits=limits.acceleration_limits.copy(),
        gripper=gripper,
        hand_geom_names=names.palm_geoms + names.finger_geoms,
        finger_geom_names=names.finger_geoms,
        finger_joints=names.finger_joints,
        pad_geom_names=names.pad_geoms,
        arm_geom_names=tuple(arm_geoms),
        arm_body_names=tuple(bodies[1:]),
        effort_limits=limits.effort_limits.copy(),
        servo_kp=limits.kp.copy(),
        servo_kv=limits.kv.copy(),
        T_world_base=T_world_base.copy(),
        jerk_limits=limits.jerk_limits.copy(),
    )
