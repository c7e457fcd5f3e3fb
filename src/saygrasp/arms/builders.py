"""Building blocks shared by ``panda.py`` and ``ur5e.py``: inertials, paired visual/collision shapes,
hinge joints, position servos, the fixed base, contact exclusions.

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
- The ``tcp`` site follows ``core/gripper.py``: origin between the fingertip
  pads (middle of the pads' depth), z = approach, y = closing axis.

Worlds that include a robot should use ``timestep = 0.002`` and the
``implicitfast`` integrator (``MjSpec.attach`` does not carry a child's
``<option>``, and this builder never touches ``spec.option``).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import ArrayLike, NDArray

from saygrasp.arms.models import COLLISION_GROUP, VISUAL_GROUP
from saygrasp.core.transforms import matrix_to_quat_wxyz

# One primitive of a link: (kind, name, p0, p1, radius, rgba), points in a fixed frame of the arm.
LinkShape = tuple[str, str, tuple, tuple, float, tuple]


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


def box_inertia(mass: float, half: ArrayLike) -> tuple[float, float, float]:
    x, y, z = (2 * np.asarray(half, dtype=float)) ** 2
    return (mass * (y + z) / 12.0, mass * (x + z) / 12.0, mass * (x + y) / 12.0)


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


def add_link_shapes(body: mujoco.MjsBody, shapes: list[LinkShape], name_prefix: str, T_frame_body: NDArray[np.float64]) -> list[str]:
    """Add a link's primitive shapes, given as (kind, name, p0, p1, radius, rgba) in some fixed frame
    (the arm's zero pose or DH base), to ``body``, which sits at ``T_frame_body`` in that frame."""
    return [
        add_shape(body, f"{name_prefix}_{name}", kind, fromto=fromto_in(T_frame_body, p0, p1), size=(r,), rgba=rgba)
        for kind, name, p0, p1, r, rgba in shapes
    ]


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
