"""UR5e with a 2F-85-style parallel gripper, built from the standard DH table.

Kinematics: the DH table of ``ur5e_dh.py`` (Universal Robots' parameters, the
second paper's table with alpha5 = -pi/2; see there why). Standard DH puts
joint i+1 on frame i's z axis, so link i's MuJoCo body sits at frame i-1 with
its hinge about z, and the next body at ``RotZ(0) TransZ(d_i) TransX(a_i) RotX(alpha_i)``.
The model's base frame is the DH base turned half a turn about z
(``T_BASE_DH``), so at zero angles the arm reaches toward +x, the direction
the project's robots face.

Dynamics: link masses and centres of mass from the paper's table (given in
each link's DH frame i); the paper gives no inertias, so each link's is a
solid cylinder of the link's size about its centre of mass (documented
approximation). Limits: +-2 pi on every joint, 180 deg/s (pi rad/s) on every
joint (UR5e datasheet), torques 150 N m (base, shoulder, elbow) and 28 N m
(wrists). UR publishes no joint acceleration limits; we use 8 rad/s^2, well
inside what the arm does under its safety defaults.

Gripper: 2F-85-style: two parallel slide fingers (the real 2F-85 moves its
pads on a four-bar linkage; the pads stay parallel, which is what matters for
grasping), 0-85 mm stroke, force limited to ``ROBOTIQ_2F85.force_limit``,
rubber pads, 0.925 kg with the coupling.
"""

from __future__ import annotations

import mujoco
import numpy as np
from numpy.typing import NDArray

from saygrasp.core.transforms import make_transform, matrix_to_quat_wxyz, rot_z
from saygrasp.core.gripper import ROBOTIQ_2F85
from saygrasp.arms.builders import (
    Inertial,
    LinkShape,
    add_arm_joint,
    add_link_shapes,
    add_position_actuator,
    cylinder_inertia,
    exclude_pairs,
    place_base,
    set_inertial,
)
from saygrasp.arms.gripper_build import GripperBuild, add_parallel_gripper
from saygrasp.arms.models import ArmLimits, RobotModel, assemble_robot_model
from saygrasp.arms.ur5e_dh import DH_A, DH_ALPHA, DH_D, dh_transform

T_BASE_DH = make_transform(rot_z(np.pi), np.zeros(3))
COUPLING = 0.012  # m, flange to gripper body
TCP_OFFSET = COUPLING + 2 * ROBOTIQ_2F85.palm_half_extents[2] + ROBOTIQ_2F85.finger_length - ROBOTIQ_2F85.pad_depth / 2
T_FLANGE_TCP = make_transform(np.eye(3), [0.0, 0.0, TCP_OFFSET])

JOINT_LOWER = np.full(6, -2 * np.pi)
JOINT_UPPER = np.full(6, 2 * np.pi)
# Joint speed: UR5e datasheet (Universal Robots, "UR5e technical specifications"): 180 deg/s on every
# joint. UR publishes no joint acceleration or jerk limit (ur_description's joint_limits.yaml has none
# either): 8 rad/s^2 is our bound, well inside what the arm does under its safety defaults; no jerk limit.
VELOCITY_LIMITS = np.full(6, np.pi)
ACCELERATION_LIMITS = np.full(6, 8.0)
EFFORT_LIMITS = np.array([150.0, 150.0, 150.0, 28.0, 28.0, 28.0])
# Servo gains: 4x Menagerie's UR5e stiffness, kv = 2 sqrt(kp) (see panda.py):
# a brisk move's TCP path error 127 mm -> 15 mm (0.8 mm with velocity feed-forward).
KP = 4.0 * np.array([2000.0, 2000.0, 2000.0, 500.0, 500.0, 500.0])
KV = 2.0 * np.sqrt(KP)
# Tool pointing down (TCP x = world x, closing axis along world y), 0.40 m in
# front of the base and 0.40 m above it, elbow up: the closed-form IK branch
# nearest UR's customary (0, -pi/2, pi/2, -pi/2, -pi/2, 0).
HOME_QPOS = np.array([-0.3397, -1.8208, 1.5989, -1.3489, -np.pi / 2, -1.9105])
LIMITS = ArmLimits(HOME_QPOS, JOINT_LOWER, JOINT_UPPER, VELOCITY_LIMITS, ACCELERATION_LIMITS,
                   EFFORT_LIMITS, KP, KV)

# The paper's table: mass (kg) and centre of mass (m) in DH frame i.
PAPER_MASSES = np.array([3.761, 8.058, 2.846, 1.37, 1.3, 0.365])
PAPER_COMS = np.array(
    [
        [0.0, -0.02561, 0.00193],
        [0.2125, 0.0, 0.11336],
        [0.15, 0.0, 0.0265],
        [0.0, -0.0018, 0.01634],
        [0.0, 0.0018, 0.01634],
        [0.0, 0.0, -0.001159],
    ]
)
# (radius, length, long axis in frame i) of the cylinder each link's inertia is taken from.
_INERTIA_SHAPE = [(0.06, 0.15, 1), (0.054, 0.425, 0), (0.04, 0.392, 0), (0.045, 0.12, 1), (0.045, 0.12, 1),
                  (0.032, 0.03, 2)]
BASE_MASS = 4.0

BLUE = (0.55, 0.72, 0.85, 1.0)
GREY = (0.75, 0.77, 0.80, 1.0)
DARK = (0.2, 0.2, 0.22, 1.0)

# Link geometry in the DH base frame at zero angles (the arm stretched along -x
# at shoulder height 0.1625 m; upper arm offset 0.138 m toward -y, forearm near
# y = 0, wrist 2 at y = -0.1333, flange at (-0.8172, -0.2329, 0.0628) facing -y).
_LINK_SHAPES: dict[int, list[LinkShape]] = {
    0: [("cylinder", "base", (0, 0, 0.0), (0, 0, 0.086), 0.075, GREY)],
    1: [("cylinder", "j1", (0, 0, 0.088), (0, 0, 0.16), 0.06, BLUE),
        ("cylinder", "j2_housing", (0, 0.062, 0.1625), (0, -0.072, 0.1625), 0.06, BLUE)],
    2: [("cylinder", "j2_cap", (0, -0.075, 0.1625), (0, -0.19, 0.1625), 0.06, BLUE),
        ("capsule", "upper", (-0.06, -0.138, 0.1625), (-0.37, -0.138, 0.1625), 0.045, GREY),
        ("cylinder", "elbow", (-0.425, -0.19, 0.1625), (-0.425, -0.09, 0.1625), 0.05, BLUE)],
    3: [("cylinder", "elbow_cap", (-0.425, -0.085, 0.1625), (-0.425, 0.03, 0.1625), 0.048, BLUE),
        ("capsule", "forearm", (-0.47, -0.007, 0.1625), (-0.77, -0.007, 0.1625), 0.038, GREY)],
    4: [("cylinder", "j4", (-0.8172, 0.035, 0.1625), (-0.8172, -0.085, 0.1625), 0.045, BLUE),
        ("cylinder", "j5_housing", (-0.8172, -0.1333, 0.21), (-0.8172, -0.1333, 0.118), 0.045, BLUE)],
    5: [("cylinder", "j5_cap", (-0.8172, -0.1333, 0.115), (-0.8172, -0.1333, 0.10), 0.045, BLUE),
        ("cylinder", "j6_housing", (-0.8172, -0.088, 0.0628), (-0.8172, -0.2, 0.0628), 0.045, BLUE)],
    6: [("cylinder", "flange", (-0.8172, -0.202, 0.0628), (-0.8172, -0.2329, 0.0628), 0.032, DARK)],
}

GRIPPER_BUILD = GripperBuild(
    tcp_z=TCP_OFFSET,
    hand_mass=0.885,  # + 2 x 20 g fingers = the 2F-85's 0.925 kg
    finger_mass=0.02,
    pad_thickness=0.004,
    pad_friction=(1.2, 0.01, 0.0005),
    kp=5000.0,
    kv=0.0,
    finger_damping=1330.0,  # 100 N / 1330 = 75 mm/s per finger: the 2F-85's 150 mm/s top speed
    finger_armature=3.0,
    palm_extra=(("cylinder", dict(fromto=(0, 0, 0.0, 0, 0, COUPLING), size=(0.0375,))),),
    rgba_palm=DARK,
    rgba_finger=(0.35, 0.35, 0.37, 1.0),
)


def link_transforms() -> list[NDArray[np.float64]]:
    """Body-to-next-body transforms at zero angles: ``TransZ(d) TransX(a) RotX(alpha)`` per joint."""
    return [dh_transform(0.0, DH_D[i], DH_A[i], DH_ALPHA[i]) for i in range(6)]


def link_inertial(i: int, T_body_frame: NDArray[np.float64]) -> Inertial:
    """Link i's inertial in its body's coordinates (its DH frame i is ``T_body_frame`` there)."""
    r, length, axis = _INERTIA_SHAPE[i]
    com = T_body_frame[:3, :3] @ PAPER_COMS[i] + T_body_frame[:3, 3]
    return Inertial(
        float(PAPER_MASSES[i]), tuple(com),
        diaginertia=cylinder_inertia(float(PAPER_MASSES[i]), r, length, axis),
        iquat_wxyz=tuple(matrix_to_quat_wxyz(T_body_frame[:3, :3])),
    )


def build_ur5e(spec: mujoco.MjSpec, T_world_base: NDArray[np.float64], prefix: str) -> RobotModel:
    base = place_base(spec, f"{prefix}base", T_world_base)
    set_inertial(base, Inertial(BASE_MASS, (0.0, 0.0, 0.04), diaginertia=cylinder_inertia(BASE_MASS, 0.075, 0.086, 2)))
    Ts = link_transforms()
    T_zero = [np.eye(4)]  # body i's frame (= DH frame i-1) in the DH base frame, zero angles
    for T in Ts:
        T_zero.append(T_zero[-1] @ T)
    # The base body's frame seen from the DH base frame is the inverse half turn.
    arm_geoms = add_link_shapes(base, _LINK_SHAPES[0], f"{prefix}link0", np.linalg.inv(T_BASE_DH))

    parent = base
    joints, actuators, bodies = [], [], [base.name]
    for i in range(6):
        b = parent.add_body()
        b.name = f"{prefix}link{i + 1}"
        T_parent_body = T_BASE_DH if i == 0 else Ts[i - 1]
        b.pos = list(T_parent_body[:3, 3])
        b.quat = list(matrix_to_quat_wxyz(T_parent_body[:3, :3]))
        b.gravcomp = 1.0
        set_inertial(b, link_inertial(i, Ts[i]))
        j = add_arm_joint(b, f"{prefix}joint{i + 1}", JOINT_LOWER[i], JOINT_UPPER[i], armature=0.1, damping=1.0)
        joints.append(j.name)
        actuators.append(
            add_position_actuator(spec, f"{prefix}actuator{i + 1}", j.name, KP[i], KV[i],
                                  JOINT_LOWER[i], JOINT_UPPER[i], EFFORT_LIMITS[i])
        )
        arm_geoms += add_link_shapes(b, _LINK_SHAPES[i + 1], f"{prefix}link{i + 1}", T_zero[i])
        bodies.append(b.name)
        parent = b

    hand = parent.add_body()
    hand.name = f"{prefix}hand"
    hand.pos = list(Ts[5][:3, 3])  # the flange: d6 along link 6's z
    names = add_parallel_gripper(spec, hand, prefix, ROBOTIQ_2F85, GRIPPER_BUILD)
    exclude_pairs(spec, bodies[1:] + [hand.name], gap=2)

    return assemble_robot_model("ur5e", prefix, LIMITS, ROBOTIQ_2F85, names, joints, actuators, base.name,
                                bodies, arm_geoms, T_world_base)
