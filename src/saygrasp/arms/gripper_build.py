"""The parallel-jaw gripper both arms carry: palm, two coupled slide fingers with rubber pads, the
``tcp`` site, and one force-limited position actuator on the finger gap (ctrl = opening in metres)."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco

from saygrasp.arms.builders import Inertial, add_shape, box_inertia, set_inertial
from saygrasp.arms.models import GripperNames
from saygrasp.core.gripper import GripperGeometry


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
    palm_extra: tuple[tuple[str, dict[str, object]], ...] = ()  # extra palm shapes (kind, kwargs) in hand coords
    rgba_palm: tuple[float, float, float, float] = (0.2, 0.2, 0.2, 1.0)
    rgba_finger: tuple[float, float, float, float] = (0.3, 0.3, 0.3, 1.0)
    rgba_pad: tuple[float, float, float, float] = (0.05, 0.05, 0.05, 1.0)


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
    palm_names = _add_palm(hand, prefix, geom, build)
    site = _add_tcp_site(hand, prefix, build)
    joints: list[str] = []
    finger_geoms: list[str] = []
    pad_geoms: list[str] = []
    for side, quat in (("left", (1.0, 0.0, 0.0, 0.0)), ("right", (0.0, 0.0, 0.0, 1.0))):
        joint, finger, pad = _add_finger(hand, prefix, side, quat, geom, build)
        joints.append(joint)
        finger_geoms += [finger, pad]
        pad_geoms.append(pad)
    actuator = _add_finger_drive(spec, prefix, joints, geom, build)
    return GripperNames(
        tcp_site=site,
        actuator=actuator,
        finger_joints=(joints[0], joints[1]),
        palm_geoms=tuple(palm_names),
        finger_geoms=tuple(finger_geoms),
        pad_geoms=tuple(pad_geoms),
    )


def _add_palm(hand: mujoco.MjsBody, prefix: str, geom: GripperGeometry, build: GripperBuild) -> list[str]:
    """The hand's inertial and its palm shapes; returns the palm's collision geom names."""
    hand.gravcomp = 1.0
    set_inertial(
        hand,
        Inertial(build.hand_mass, (0.0, 0.0, build.tcp_z - geom.finger_length - geom.palm_half_extents[2]),
                 diaginertia=box_inertia(build.hand_mass, geom.palm_half_extents)),
    )
    palm_c, palm_h = geom.palm_box()
    palm_names = [
        add_shape(hand, f"{prefix}palm", "box", size=palm_h, pos=palm_c + [0, 0, build.tcp_z],
                  rgba=build.rgba_palm)
    ]
    for i, (kind, kwargs) in enumerate(build.palm_extra):
        palm_names.append(add_shape(hand, f"{prefix}palm_{i}", kind, rgba=build.rgba_palm, **kwargs))
    return palm_names


def _add_tcp_site(hand: mujoco.MjsBody, prefix: str, build: GripperBuild) -> str:
    site = hand.add_site()
    site.name = f"{prefix}tcp"
    site.pos = [0.0, 0.0, build.tcp_z]
    site.size = [0.006, 0.006, 0.006]
    site.rgba = [1.0, 0.8, 0.0, 0.0]  # invisible by default; the frame is what matters
    site.group = 4
    return site.name


def _add_finger(hand: mujoco.MjsBody, prefix: str, side: str, quat: tuple[float, float, float, float],
                geom: GripperGeometry, build: GripperBuild) -> tuple[str, str, str]:
    """One finger body on its slide joint, with its structure and its pad: (joint, finger geom, pad geom)."""
    root_z = build.tcp_z + geom.pad_depth / 2 - geom.finger_length
    half_x = geom.finger_width / 2
    body_t = geom.finger_thickness - build.pad_thickness  # finger structure behind the pad
    f = hand.add_body()
    f.name = f"{prefix}finger_{side}"
    f.pos = [0.0, 0.0, root_z]
    f.quat = list(quat)  # the right finger is the left one turned half a turn about z
    f.gravcomp = 1.0
    set_inertial(
        f,
        Inertial(build.finger_mass, (0.0, geom.finger_thickness / 2, geom.finger_length / 2),
                 diaginertia=box_inertia(build.finger_mass,
                                         (half_x, geom.finger_thickness / 2, geom.finger_length / 2))),
    )
    j = f.add_joint()
    j.name = f"{prefix}finger_{side}_joint"
    j.type = mujoco.mjtJoint.mjJNT_SLIDE
    j.axis = [0.0, 1.0, 0.0]
    j.range = [0.0, geom.max_opening / 2]
    j.armature = build.finger_armature
    j.damping = [build.finger_damping, 0.0, 0.0]
    finger = add_shape(f, f"{prefix}finger_{side}", "box",
                       size=(half_x, body_t / 2, geom.finger_length / 2),
                       pos=(0.0, build.pad_thickness + body_t / 2, geom.finger_length / 2),
                       rgba=build.rgba_finger)
    # Rubber pad: high friction, torsional friction (condim 4) so held objects do
    # not spin about the closing axis. Priority 1: the pad's own friction and
    # contact stiffness govern pad-object contacts (not a mix with the object's).
    pad = add_shape(f, f"{prefix}pad_{side}", "box",
                    size=(half_x * 0.95, build.pad_thickness / 2, geom.pad_depth / 2),
                    pos=(0.0, build.pad_thickness / 2, geom.finger_length - geom.pad_depth / 2),
                    rgba=build.rgba_pad, friction=build.pad_friction, condim=4,
                    solref=build.pad_solref, solimp=build.pad_solimp, priority=1)
    return j.name, finger, pad


def _add_finger_drive(spec: mujoco.MjSpec, prefix: str, joints: list[str], geom: GripperGeometry,
                      build: GripperBuild) -> str:
    """Couple the fingers (joint equality) and drive their gap (a tendon) with one position actuator."""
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
    return act.name
