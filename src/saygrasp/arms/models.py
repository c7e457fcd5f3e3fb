"""Robot models built with ``MjSpec``: the arm, its gripper and the ``RobotModel`` handle.

``add_robot(spec, "panda" | "ur5e", T_world_base, prefix)`` adds a position-
controlled arm with a parallel gripper to a spec and returns a ``RobotModel``:
the names, limits and gripper numbers other stages need, without the simulator.

Modelling choices shared by both robots (the arm-specific numbers live in
``panda.py`` and ``ur5e.py``):

- Kinematics exactly from the published parameters (Franka's modified DH,
  UR's standard DH), one MuJoCo body per link, every hinge about the body's z.
- Primitive link geometry (capsules, cylinders, boxes) approximating the real
  links; visual geoms in group 2 (no contacts), collision geoms in group 3.
- ``body.gravcomp = 1`` on every moving body: the real controllers compensate
  gravity, and without it the position servos sag (GUIDE.md: 6 mm -> 0.6 mm).
- Arm actuators: position servos (``kp``, ``kv``) with the joints' torque limits
  as ``forcerange``; joints carry armature and damping.
- Gripper: two slide fingers coupled by a joint equality (they move
  symmetrically); one position actuator drives the fixed tendon
  ``finger_left + finger_right`` = the finger gap, so **ctrl = finger opening in
  metres**; its ``forcerange`` is the gripper's grip-force limit (N), which is
  also the squeeze force between the pads, because the tendon has coefficient 1
  on each finger.
- The ``tcp`` site follows ``robot/gripper.py``: origin between the fingertip
  pads (middle of the pads' depth), z = approach, y = closing axis.

Worlds that include a robot should use ``timestep = 0.002`` and the
``implicitfast`` integrator (``MjSpec.attach`` does not carry a child's
``<option>``, and this builder never touches ``spec.option``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import mujoco
import numpy as np
from numpy.typing import ArrayLike, NDArray

from saygrasp.core.transforms import matrix_to_quat_wxyz
from saygrasp.core.errors import MotionError
from saygrasp.core.gripper import GripperGeometry

RobotName = Literal["panda", "ur5e"]
ROBOT_NAMES: tuple[str, ...] = ("panda", "ur5e")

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
    acceleration_limits: NDArray[np.float64]  # rad/s^2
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


def add_robot(
    spec: mujoco.MjSpec,
    name: str,
    T_world_base: ArrayLike = np.eye(4),
    prefix: str = "robot/",
) -> RobotModel:
    """Add the robot ``name`` ("panda" or "ur5e") to ``spec`` with its base at ``T_world_base``.

    Sets ``spec.compiler.degree = False`` (all angles here are radians). Raises
    ``MotionError`` for an unknown robot name (API misuse).
    """
    T = np.asarray(T_world_base, dtype=float)
    if T.shape != (4, 4):
        raise MotionError(f"T_world_base has shape {T.shape}", "pass a 4x4 homogeneous transform")
    spec.compiler.degree = False
    if name == "panda":
        from saygrasp.arms.panda import build_panda

        return build_panda(spec, T, prefix)
    if name == "ur5e":
        from saygrasp.arms.ur5e import build_ur5e

        return build_ur5e(spec, T, prefix)
    raise MotionError(f"unknown robot {name!r}", f"use one of {', '.join(ROBOT_NAMES)}")


# ---------------------------------------------------------------------------
# Building blocks shared by panda.py and ur5e.py
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class Inertial:
    mass: float
    ipos: tuple[float, float, float]
    # Either a full inertia (ixx, iyy, izz, ixy, ixz, iyz) or a diagonal one with its frame.
    fullinertia: tuple[float, ...] | None = None
    diaginertia: tuple[float, float, float] | None = None
    iquat_wxyz: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)


def set_inertial(body: mujoco.MjsBody, inertial: Inertial) -> None:
    body.explicitinertial = True
    body.mass = inertial.mass
    body.ipos = list(inertial.ipos)
    if inertial.fullinertia is not None:
        body.fullinertia = list(inertial.fullinertia)
    else:
        assert inertial.diaginertia is not None
        body.inertia = list(inertial.diaginertia)
        body.iquat = list(inertial.iquat_wxyz)


def cylinder_inertia(mass: float, radius: float, length: float, axis: int) -> tuple[float, float, float]:
    """Diagonal inertia of a solid cylinder about its centre, ``axis`` 0/1/2 = its long axis."""
    axial = 0.5 * mass * radius**2
    transverse = mass * (3 * radius**2 + length**2) / 12.0
    out = [transverse, transverse, transverse]
    out[axis] = axial
    return (out[0], out[1], out[2])


def add_shape(
    body: mujoco.MjsBody,
    name: str,
    kind: str,
    *,
    fromto: ArrayLike | None = None,
    size: ArrayLike | None = None,
    pos: ArrayLike | None = None,
    quat_wxyz: ArrayLike | None = None,
    rgba: ArrayLike = (0.9, 0.9, 0.9, 1.0),
    friction: ArrayLike | None = None,
    condim: int = 3,
    solref: ArrayLike | None = None,
    solimp: ArrayLike | None = None,
    mass_free: bool = True,
    priority: int = 0,
) -> str:
    """Add a visual geom (group 2) and a collision geom (group 3) of the same shape.

    Returns the collision geom's name (``name``); the visual one is ``name + "_vis"``.
    Geoms carry no mass (``mass_free``): the bodies have explicit inertials.
    """
    types = {
        "capsule": mujoco.mjtGeom.mjGEOM_CAPSULE,
        "cylinder": mujoco.mjtGeom.mjGEOM_CYLINDER,
        "box": mujoco.mjtGeom.mjGEOM_BOX,
        "sphere": mujoco.mjtGeom.mjGEOM_SPHERE,
    }
    for suffix, group in (("_vis", VISUAL_GROUP), ("", COLLISION_GROUP)):
        g = body.add_geom()
        g.name = name + suffix
        g.type = types[kind]
        if fromto is not None:
            g.fromto = list(np.asarray(fromto, dtype=float))
        if size is not None:
            sz = list(np.asarray(size, dtype=float))
            g.size = sz + [0.0] * (3 - len(sz))
        if pos is not None:
            g.pos = list(np.asarray(pos, dtype=float))
        if quat_wxyz is not None:
            g.quat = list(np.asarray(quat_wxyz, dtype=float))
        g.group = group
        if mass_free:
            g.mass = 0.0
        if group == VISUAL_GROUP:
            g.contype = 0
            g.conaffinity = 0
            g.rgba = list(rgba)
        else:
            g.rgba = [0.6, 0.3, 0.3, 0.4]
            g.condim = condim
            if friction is not None:
                g.friction = list(friction)
            if solref is not None:
                g.solref = list(solref)
            if solimp is not None:
                g.solimp = list(solimp)
            g.priority = priority
    return name


def to_body_frame(T_world_body: NDArray[np.float64], points_world: ArrayLike) -> NDArray[np.float64]:
    """Express points given in the arm's zero-pose base frame in a body's frame."""
    P = np.asarray(points_world, dtype=float).reshape(-1, 3)
    R, t = T_world_body[:3, :3], T_world_body[:3, 3]
    return (P - t) @ R


def fromto_in(T_zero_body: NDArray[np.float64], p0: ArrayLike, p1: ArrayLike) -> NDArray[np.float64]:
    """A ``fromto`` (6,) in body coordinates from two zero-pose base-frame points."""
    return to_body_frame(T_zero_body, np.array([p0, p1], dtype=float)).reshape(6)


@dataclass(frozen=True)
class GripperBuild:
    """Numbers for ``add_parallel_gripper`` that ``GripperGeometry`` does not hold."""

    tcp_z: float  # TCP along the hand body's z (m)
    hand_mass: float  # kg, palm without fingers
    finger_mass: float  # kg, each
    pad_thickness: float  # m, along y, the rubber pad in front of the finger
    pad_friction: tuple[float, float, float]
    kp: float  # N/m on the finger gap
    kv: float  # N s/m on the finger gap
    # Per-finger joint damping (N s/m) and armature (kg) stand in for the geared
    # drive: at the force limit F each finger moves at about F / finger_damping, the
    # real gripper's speed. The armature must be large against dt * damping: with
    # light fingers (15 g) and heavy damping the implicit damping and the contact
    # solver disagree and the pads chatter on the object (measured: 3-5 mm
    # breathing, contacts lost); with armature >= dt * damping they sit still.
    finger_damping: float
    finger_armature: float
    pad_solref: tuple[float, float] = (0.004, 1.0)
    pad_solimp: tuple[float, float, float, float, float] = (0.95, 0.99, 0.001, 0.5, 2.0)
    palm_extra: tuple[tuple[str, dict], ...] = ()  # extra palm shapes (kind, kwargs) in hand coords
    rgba_palm: tuple[float, float, float, float] = (0.2, 0.2, 0.2, 1.0)
    rgba_finger: tuple[float, float, float, float] = (0.3, 0.3, 0.3, 1.0)
    rgba_pad: tuple[float, float, float, float] = (0.05, 0.05, 0.05, 1.0)


@dataclass(frozen=True)
class GripperNames:
    tcp_site: str
    actuator: str
    finger_joints: tuple[str, str]
    palm_geoms: tuple[str, ...]
    finger_geoms: tuple[str, ...]
    pad_geoms: tuple[str, ...]


def add_link_shapes(body: mujoco.MjsBody, shapes: list, name_prefix: str, T_frame_body: NDArray[np.float64]) -> list[str]:
    """Add a link's primitive shapes, given as (kind, name, p0, p1, radius, rgba) in some fixed frame
    (the arm's zero pose or DH base), to ``body``, which sits at ``T_frame_body`` in that frame."""
    return [
        add_shape(body, f"{name_prefix}_{name}", kind, fromto=fromto_in(T_frame_body, p0, p1), size=(r,), rgba=rgba)
        for kind, name, p0, p1, r, rgba in shapes
    ]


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


def assemble_robot_model(
    name: str, prefix: str, limits: ArmLimits, gripper: GripperGeometry, names: "GripperNames",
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
    )


def add_parallel_gripper(
    spec: mujoco.MjSpec,
    hand: mujoco.MjsBody,
    prefix: str,
    geom: GripperGeometry,
    build: GripperBuild,
) -> GripperNames:
    """Palm, two coupled slide fingers with rubber pads, a ``tcp`` site and the gripper actuator.

    ``hand`` is a body whose frame is the TCP frame shifted back by
    ``build.tcp_z`` along z (z = approach, y = closing axis). Each finger's
    frame sits at the finger root with its inner pad surface at y = joint
    value, so the gap between the pads equals the sum of the finger joints.
    """
    hand.gravcomp = 1.0
    set_inertial(
        hand,
        Inertial(build.hand_mass, (0.0, 0.0, build.tcp_z - geom.finger_length - geom.palm_half_extents[2]),
                 diaginertia=_box_inertia(build.hand_mass, geom.palm_half_extents)),
    )
    palm_c, palm_h = geom.palm_box()
    palm_names = [
        add_shape(hand, f"{prefix}palm", "box", size=palm_h, pos=palm_c + [0, 0, build.tcp_z],
                  rgba=build.rgba_palm)
    ]
    for i, (kind, kwargs) in enumerate(build.palm_extra):
        palm_names.append(add_shape(hand, f"{prefix}palm_{i}", kind, rgba=build.rgba_palm, **kwargs))

    site = hand.add_site()
    site.name = f"{prefix}tcp"
    site.pos = [0.0, 0.0, build.tcp_z]
    site.size = [0.006, 0.006, 0.006]
    site.rgba = [1.0, 0.8, 0.0, 0.0]  # invisible by default; the frame is what matters
    site.group = 4

    root_z = build.tcp_z + geom.pad_depth / 2 - geom.finger_length
    half_x = geom.finger_width / 2
    body_t = geom.finger_thickness - build.pad_thickness  # finger structure behind the pad
    finger_geoms: list[str] = []
    pad_geoms: list[str] = []
    joints: list[str] = []
    for side, quat in (("left", (1.0, 0.0, 0.0, 0.0)), ("right", (0.0, 0.0, 0.0, 1.0))):
        f = hand.add_body()
        f.name = f"{prefix}finger_{side}"
        f.pos = [0.0, 0.0, root_z]
        f.quat = list(quat)  # the right finger is the left one turned half a turn about z
        f.gravcomp = 1.0
        set_inertial(
            f,
            Inertial(build.finger_mass, (0.0, geom.finger_thickness / 2, geom.finger_length / 2),
                     diaginertia=_box_inertia(build.finger_mass,
                                              (half_x, geom.finger_thickness / 2, geom.finger_length / 2))),
        )
        j = f.add_joint()
        j.name = f"{prefix}finger_{side}_joint"
        j.type = mujoco.mjtJoint.mjJNT_SLIDE
        j.axis = [0.0, 1.0, 0.0]
        j.range = [0.0, geom.max_opening / 2]
        j.armature = build.finger_armature
        j.damping = [build.finger_damping, 0.0, 0.0]
        joints.append(j.name)
        finger_geoms.append(
            add_shape(f, f"{prefix}finger_{side}", "box",
                      size=(half_x, body_t / 2, geom.finger_length / 2),
                      pos=(0.0, build.pad_thickness + body_t / 2, geom.finger_length / 2),
                      rgba=build.rgba_finger)
        )
        # Rubber pad: high friction, torsional friction (condim 4) so held objects do
        # not spin about the closing axis. Priority 1: the pad's own friction and
        # contact stiffness govern pad-object contacts (not a mix with the object's).
        pad = add_shape(f, f"{prefix}pad_{side}", "box",
                        size=(half_x * 0.95, build.pad_thickness / 2, geom.pad_depth / 2),
                        pos=(0.0, build.pad_thickness / 2, geom.finger_length - geom.pad_depth / 2),
                        rgba=build.rgba_pad, friction=build.pad_friction, condim=4,
                        solref=build.pad_solref, solimp=build.pad_solimp, priority=1)
        pad_geoms.append(pad)
        finger_geoms.append(pad)

    eq = spec.add_equality()
    eq.name = f"{prefix}finger_coupling"
    eq.type = mujoco.mjtEq.mjEQ_JOINT
    eq.name1, eq.name2 = joints
    eq.data = [0.0, 1.0] + [0.0] * 10  # polycoef: left = 0 + 1 * right
    eq.solref = [0.005, 1.0]
    eq.solimp = [0.95, 0.99, 0.001, 0.5, 2.0]

    tendon = spec.add_tendon()
    tendon.name = f"{prefix}finger_gap"
    for jn in joints:
        tendon.wrap_joint(jn, 1.0)

    act = spec.add_actuator()
    act.name = f"{prefix}gripper"
    act.trntype = mujoco.mjtTrn.mjTRN_TENDON
    act.target = tendon.name
    act.set_to_position(kp=build.kp, kv=build.kv)
    act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
    act.ctrlrange = [0.0, geom.max_opening]
    act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
    act.forcerange = [-geom.force_limit, geom.force_limit]

    return GripperNames(
        tcp_site=site.name,
        actuator=act.name,
        finger_joints=(joints[0], joints[1]),
        palm_geoms=tuple(palm_names),
        finger_geoms=tuple(finger_geoms),
        pad_geoms=tuple(pad_geoms),
    )


def _box_inertia(mass: float, half: ArrayLike) -> tuple[float, float, float]:
    x, y, z = (2 * np.asarray(half, dtype=float)) ** 2
    return (mass * (y + z) / 12.0, mass * (x + z) / 12.0, mass * (x + y) / 12.0)


def add_arm_joint(
    body: mujoco.MjsBody,
    name: str,
    lower: float,
    upper: float,
    armature: float,
    damping: float,
) -> mujoco.MjsJoint:
    j = body.add_joint()
    j.name = name
    j.type = mujoco.mjtJoint.mjJNT_HINGE
    j.axis = [0.0, 0.0, 1.0]
    j.range = [lower, upper]
    j.limited = mujoco.mjtLimited.mjLIMITED_TRUE
    j.armature = armature
    j.damping = [damping, 0.0, 0.0]  # mujoco 4: polynomial damping coefficients
    return j


def add_position_actuator(
    spec: mujoco.MjSpec, name: str, joint: str, kp: float, kv: float, lower: float, upper: float, effort: float
) -> str:
    a = spec.add_actuator()
    a.name = name
    a.trntype = mujoco.mjtTrn.mjTRN_JOINT
    a.target = joint
    a.set_to_position(kp=kp, kv=kv)
    a.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
    a.ctrlrange = [lower, upper]
    a.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
    a.forcerange = [-effort, effort]
    return name


def place_base(spec: mujoco.MjSpec, name: str, T_world_base: NDArray[np.float64]) -> mujoco.MjsBody:
    base = spec.worldbody.add_body()
    base.name = name
    base.pos = list(T_world_base[:3, 3])
    base.quat = list(matrix_to_quat_wxyz(T_world_base[:3, :3]))
    return base


def exclude_pairs(spec: mujoco.MjSpec, bodies: list[str], gap: int = 2) -> None:
    """Exclude contacts between links ``gap`` apart: their primitive shapes overlap near the joints.

    (MuJoCo already ignores parent-child pairs.)
    """
    for i in range(len(bodies)):
        for k in range(2, gap + 1):
            if i + k < len(bodies):
                ex = spec.add_exclude()
                ex.bodyname1 = bodies[i]
                ex.bodyname2 = bodies[i + k]
