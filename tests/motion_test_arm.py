"""A small 6-joint MuJoCo arm with a two-finger gripper, for testing the motion stage on its own.

Stand-in for ``saygrasp.arms.registry.add_robot`` (same ``RobotModel`` fields)
so the planner, trajectories, execution and the simulator driver can be tested
without the real Panda / UR5e models. Not used outside tests.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from saygrasp.core.gripper import PANDA_HAND, GripperGeometry


@dataclass(frozen=True)
class TestArm:
    name: str
    prefix: str
    arm_joints: tuple[str, ...]
    arm_actuators: tuple[str, ...]
    gripper_actuator: str
    tcp_site: str
    base_body: str
    home_qpos: np.ndarray
    joint_lower: np.ndarray
    joint_upper: np.ndarray
    velocity_limits: np.ndarray
    acceleration_limits: np.ndarray
    gripper: GripperGeometry
    hand_geom_names: tuple[str, ...]
    finger_geom_names: tuple[str, ...]

    def gripper_ctrl(self, opening_m: float) -> float:
        return float(np.clip(opening_m, 0.0, self.gripper.max_opening)) / 2

    def arm_qpos_adr(self, model: mujoco.MjModel) -> np.ndarray:
        return np.array([model.jnt_qposadr[model.joint(j).id] for j in self.arm_joints])

    def arm_dof_adr(self, model: mujoco.MjModel) -> np.ndarray:
        return np.array([model.jnt_dofadr[model.joint(j).id] for j in self.arm_joints])

    def gripper_opening(self, model: mujoco.MjModel, data: mujoco.MjData) -> float:
        a = model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, self.prefix + "finger_l")]
        b = model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, self.prefix + "finger_r")]
        return float(data.qpos[a] + data.qpos[b])


def add_test_arm(spec: mujoco.MjSpec, prefix: str = "arm/") -> TestArm:
    g = PANDA_HAND
    p = prefix
    spec.compiler.degree = False  # joint ranges below are radians (MjSpec defaults to degrees)
    capsule = mujoco.mjtGeom.mjGEOM_CAPSULE
    box = mujoco.mjtGeom.mjGEOM_BOX
    base = spec.worldbody.add_body(name=p + "base", pos=[0, 0, 0])
    base.add_geom(name=p + "base_geom", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.06, 0.05, 0], pos=[0, 0, 0.05])
    l1 = base.add_body(name=p + "link1", pos=[0, 0, 0.1])
    l1.add_joint(name=p + "j1", armature=0.1, damping=2.0, axis=[0, 0, 1], range=[-2.9, 2.9])
    l1.add_geom(name=p + "link1_geom", type=capsule, fromto=[0, 0, 0.02, 0, 0, 0.25], size=[0.045, 0, 0])
    l2 = l1.add_body(name=p + "link2", pos=[0, 0, 0.3])
    l2.add_joint(name=p + "j2", armature=0.1, damping=2.0, axis=[0, 1, 0], range=[-1.8, 1.8])
    l2.add_geom(name=p + "link2_geom", type=capsule, fromto=[0.05, 0, 0, 0.33, 0, 0], size=[0.04, 0, 0])
    l3 = l2.add_body(name=p + "link3", pos=[0.38, 0, 0])
    l3.add_joint(name=p + "j3", armature=0.1, damping=2.0, axis=[0, 1, 0], range=[-2.6, 2.6])
    l3.add_geom(name=p + "link3_geom", type=capsule, fromto=[0.05, 0, 0, 0.26, 0, 0], size=[0.035, 0, 0])
    l4 = l3.add_body(name=p + "link4", pos=[0.3, 0, 0])
    l4.add_joint(name=p + "j4", armature=0.1, damping=2.0, axis=[1, 0, 0], range=[-2.9, 2.9])
    l4.add_geom(name=p + "link4_geom", type=capsule, fromto=[0.0, 0, 0, 0.04, 0, 0], size=[0.03, 0, 0])
    l5 = l4.add_body(name=p + "link5", pos=[0.06, 0, 0])
    l5.add_joint(name=p + "j5", armature=0.1, damping=2.0, axis=[0, 1, 0], range=[-2.2, 2.2])
    l5.add_geom(name=p + "link5_geom", type=capsule, fromto=[0.0, 0, 0, 0.04, 0, 0], size=[0.03, 0, 0])
    # The hand's z (approach) points along the link's x.
    hand = l5.add_body(name=p + "hand", pos=[0.06, 0, 0], quat=[0.5, 0.5, 0.5, 0.5])
    hand.add_joint(name=p + "j6", armature=0.1, damping=2.0, axis=[0, 0, 1], range=[-2.9, 2.9])
    palm_c, palm_h = g.palm_box()
    tcp_z = -(palm_c[2] - palm_h[2])  # palm back face at the hand origin
    hand.add_geom(name=p + "palm", type=box, size=palm_h, pos=palm_c + [0, 0, tcp_z], mass=0.5)
    hand.add_site(name=p + "tcp", pos=[0, 0, tcp_z])
    (cl, half), _ = g.finger_boxes(0.0)
    for side, sign in (("l", 1), ("r", -1)):
        f = hand.add_body(name=p + f"finger_{side}", pos=[0, sign * cl[1], cl[2] + tcp_z])
        f.add_joint(name=p + f"finger_{side}", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, sign, 0],
                    range=[0, g.max_opening / 2], damping=5.0)
        f.add_geom(name=p + f"finger_{side}_geom", type=box, size=half, mass=0.05, friction=[1.5, 0.01, 0.001],
                   condim=4)
    for b in (l1, l2, l3, l4, l5, hand):
        b.gravcomp = 1.0
    joints = tuple(p + f"j{k}" for k in range(1, 7))
    for j in joints:
        spec.add_actuator(name=j.replace("/j", "/act"), target=j, trntype=mujoco.mjtTrn.mjTRN_JOINT,
                          gainprm=[400] + [0] * 9, biasprm=[0, -400, -40] + [0] * 7,
                          biastype=mujoco.mjtBias.mjBIAS_AFFINE, forcerange=[-150, 150], forcelimited=True)
    spec.add_equality(type=mujoco.mjtEq.mjEQ_JOINT, name1=p + "finger_l", name2=p + "finger_r",
                      objtype=mujoco.mjtObj.mjOBJ_JOINT)
    spec.add_actuator(name=p + "gripper", target=p + "finger_l", trntype=mujoco.mjtTrn.mjTRN_JOINT,
                      gainprm=[2000] + [0] * 9, biasprm=[0, -2000, -50] + [0] * 7,
                      biastype=mujoco.mjtBias.mjBIAS_AFFINE, forcerange=[-g.force_limit / 2, g.force_limit / 2],
                      forcelimited=True)
    n = len(joints)
    return TestArm(
        name="test_arm",
        prefix=p,
        arm_joints=joints,
        arm_actuators=tuple(j.replace("/j", "/act") for j in joints),
        gripper_actuator=p + "gripper",
        tcp_site=p + "tcp",
        base_body=p + "base",
        home_qpos=np.array([0.0, -0.9, 1.9, 0.0, 0.6, 0.0]),
        joint_lower=np.array([-2.9, -1.8, -2.6, -2.9, -2.2, -2.9]),
        joint_upper=np.array([2.9, 1.8, 2.6, 2.9, 2.2, 2.9]),
        velocity_limits=np.full(n, 2.0),
        acceleration_limits=np.full(n, 8.0),
        gripper=g,
        hand_geom_names=(p + "palm", p + "finger_l_geom", p + "finger_r_geom"),
        finger_geom_names=(p + "finger_l_geom", p + "finger_r_geom"),
    )
