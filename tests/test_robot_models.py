"""Robot models: kinematics against published numbers, limits, gravity compensation, gripper."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from saygrasp.core.transforms import make_transform, rot_z
from saygrasp.core.errors import MotionError
from saygrasp.robot import ur5e_ik
from saygrasp.robot.ik import IKSolver
from saygrasp.arms.models import COLLISION_GROUP, VISUAL_GROUP
from saygrasp.arms.registry import add_robot
from saygrasp.arms.ur5e import T_BASE_DH, T_FLANGE_TCP
from saygrasp.arms.ur5e_dh import PAPER_DH_ALPHA


def build(name: str, T=np.eye(4), with_physics: bool = True):
    spec = mujoco.MjSpec()
    if with_physics:
        spec.option.timestep = 0.002
        spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    robot = add_robot(spec, name, T)
    model = spec.compile()
    return model, mujoco.MjData(model), robot


def hold(model, data, robot, q, seconds, opening=None):
    qadr = robot.arm_qpos_adr(model)
    data.qpos[qadr] = q
    data.qvel[:] = 0
    data.ctrl[robot.actuator_ids(model)] = q
    if opening is not None:
        data.ctrl[model.actuator(robot.gripper_actuator).id] = robot.gripper_ctrl(opening)
    mujoco.mj_step(model, data, nstep=int(round(seconds / model.opt.timestep)))


@pytest.mark.parametrize("name, n", [("panda", 7), ("ur5e", 6)])
def test_structure_and_names(name, n):
    model, data, robot = build(name)
    assert robot.n_arm == n and len(robot.arm_actuators) == n
    assert model.nu == n + 1 and model.nq == n + 2  # arm + two finger slides
    for j in robot.arm_joints:
        assert model.joint(j).type[0] == mujoco.mjtJoint.mjJNT_HINGE
    np.testing.assert_allclose(model.jnt_range[robot.arm_qpos_adr(model)], np.c_[robot.joint_lower, robot.joint_upper])
    for g in robot.hand_geom_names + robot.arm_geom_names:
        assert model.geom(g).group[0] == COLLISION_GROUP
        assert model.geom(g + "_vis").group[0] == VISUAL_GROUP
        assert model.geom(g + "_vis").contype[0] == 0 and model.geom(g + "_vis").conaffinity[0] == 0
    assert set(robot.finger_geom_names) <= set(robot.hand_geom_names)
    assert robot.velocity_limits.shape == robot.acceleration_limits.shape == (n,)
    assert np.all(robot.velocity_limits > 0) and np.all(robot.acceleration_limits > 0)
    assert robot.within_limits(robot.home_qpos)
    # Every moving body is gravity compensated.
    for b in robot.arm_body_names + ("robot/hand", "robot/finger_left", "robot/finger_right"):
        assert model.body_gravcomp[model.body(b).id] == 1.0
    # No self-contact at home with the gripper open (closed on nothing, the pads touch each other).
    hold(model, data, robot, robot.home_qpos, 0.0)
    for f in robot.finger_joints:
        data.qpos[model.joint(f).qposadr[0]] = robot.gripper.max_opening / 2
    mujoco.mj_forward(model, data)
    assert data.ncon == 0


def test_unknown_robot_is_api_misuse():
    with pytest.raises(MotionError):
        add_robot(mujoco.MjSpec(), "kuka")


def test_panda_zero_pose_matches_franka_dh():
    model, data, robot = build("panda")
    ik = IKSolver(model, robot)
    T = ik.fk(np.zeros(7))
    # Flange at (0.088, 0, 0.333 + 0.316 + 0.384 - 0.107), TCP 0.1034 further down, hand turned -45 deg.
    np.testing.assert_allclose(T[:3, 3], [0.088, 0.0, 0.926 - 0.1034], atol=1e-9)
    np.testing.assert_allclose(T[:3, 2], [0, 0, -1], atol=1e-9)
    np.testing.assert_allclose(T[:3, 1], [np.sqrt(0.5), -np.sqrt(0.5), 0], atol=1e-9)
    # Masses: the arm's published link masses plus the 0.73 kg hand.
    hand_mass = sum(model.body(b).mass[0] for b in ("robot/hand", "robot/finger_left", "robot/finger_right"))
    assert hand_mass == pytest.approx(0.73)
    assert model.body_subtreemass[model.body("robot/link1").id] == pytest.approx(16.062 + 0.73, abs=0.01)


def test_ur5e_zero_pose_matches_published_and_paper_alpha5_does_not():
    # UR's zero pose: flange at (-0.8172, -0.2329, 0.0628) in the DH base, tool z along -y.
    T = ur5e_ik.fk(np.zeros(6))
    np.testing.assert_allclose(T[:3, 3], [-0.8172, -0.2329, 0.0628], atol=1e-9)
    np.testing.assert_allclose(T[:3, 2], [0, -1, 0], atol=1e-9)
    # The paper's printed alpha5 = +pi/2 folds the flange back toward the arm.
    T_paper = ur5e_ik.fk(np.zeros(6), PAPER_DH_ALPHA)
    np.testing.assert_allclose(T_paper[:3, 3], [-0.8172, -0.0337, 0.0628], atol=1e-9)
    assert T_paper[1, 2] == pytest.approx(1.0)  # tool pointing back along +y
    # The MuJoCo model is the DH chain (base turned to face +x) plus the gripper's TCP offset.
    model, data, robot = build("ur5e")
    ik = IKSolver(model, robot)
    rng = np.random.default_rng(3)
    for q in rng.uniform(-np.pi, np.pi, (20, 6)):
        np.testing.assert_allclose(ik.fk(q), T_BASE_DH @ ur5e_ik.fk(q) @ T_FLANGE_TCP, atol=1e-12)
    assert sum(model.body(b).mass[0] for b in ("robot/hand", "robot/finger_left", "robot/finger_right")) == \
        pytest.approx(0.925)
    np.testing.assert_allclose([model.body(f"robot/link{i}").mass[0] for i in range(1, 7)],
                               [3.761, 8.058, 2.846, 1.37, 1.3, 0.365])


@pytest.mark.parametrize("name", ["panda", "ur5e"])
def test_base_pose_moves_the_whole_robot(name):
    T_wb = make_transform(rot_z(0.7), [0.3, -0.2, 0.75])
    m0, _, r0 = build(name)
    m1, _, r1 = build(name, T_wb)
    q = r0.home_qpos
    np.testing.assert_allclose(IKSolver(m1, r1).fk(q), T_wb @ IKSolver(m0, r0).fk(q), atol=1e-9)


@pytest.mark.parametrize("name", ["panda", "ur5e"])
def test_gravity_compensation_keeps_sag_under_1mm(name):
    model, data, robot = build(name)
    ik = IKSolver(model, robot)
    T_target = ik.fk(robot.home_qpos)
    hold(model, data, robot, robot.home_qpos, 2.0, opening=robot.gripper.max_opening)
    mujoco.mj_kinematics(model, data)
    tcp = data.site(robot.tcp_site).xpos
    sag = np.linalg.norm(tcp - T_target[:3, 3])
    assert sag < 1e-3, f"{name} TCP moved {sag * 1e3:.2f} mm holding home"


@pytest.mark.parametrize("name", ["panda", "ur5e"])
def test_joint_limits_are_enforced(name):
    model, data, robot = build(name)
    qadr, dadr = robot.arm_qpos_adr(model), robot.arm_dof_adr(model)
    # The servos' ctrlrange is the joint range: a target beyond a limit drives the joint to the limit, no further.
    np.testing.assert_allclose(model.actuator_ctrlrange[robot.actuator_ids(model)],
                               np.c_[robot.joint_lower, robot.joint_upper])
    j = robot.n_arm - 1  # the last wrist joint: nothing to collide with on the way
    hold(model, data, robot, robot.home_qpos, 0.0)
    data.ctrl[robot.actuator_ids(model)[j]] = robot.joint_upper[j] + 1.0
    mujoco.mj_step(model, data, nstep=2000)
    assert robot.joint_upper[j] - 0.01 < data.qpos[qadr[j]] < robot.joint_upper[j] + 0.01
    # ... and a joint pushed hard against its stop stays (nearly) there.
    j = 1
    q = robot.home_qpos.copy()
    q[j] = robot.joint_upper[j] - 0.01
    hold(model, data, robot, q, 0.0)
    data.qfrc_applied[dadr[j]] = 3 * robot.effort_limits[j]
    mujoco.mj_step(model, data, nstep=500)
    assert data.qpos[qadr[j]] < robot.joint_upper[j] + 0.02


@pytest.mark.parametrize("name", ["panda", "ur5e"])
def test_gripper_ctrl_is_opening_and_force_is_limited(name):
    model, data, robot = build(name)
    g = model.actuator(robot.gripper_actuator).id
    for opening in (robot.gripper.max_opening, 0.04, 0.01):
        hold(model, data, robot, robot.home_qpos, 2.0, opening=opening)
        assert robot.gripper_opening(model, data) == pytest.approx(opening, abs=1.5e-3)
        a, b = (model.jnt_qposadr[model.joint(n).id] for n in robot.finger_joints)
        assert data.qpos[a] == pytest.approx(data.qpos[b], abs=5e-4)  # symmetric fingers
    assert robot.gripper_ctrl(1.0) == robot.gripper.max_opening and robot.gripper_ctrl(-1.0) == 0.0
    np.testing.assert_allclose(model.actuator_forcerange[g], [-robot.gripper.force_limit, robot.gripper.force_limit])
    assert robot.gripper.force_limit == {"panda": 70.0, "ur5e": 100.0}[name]
    assert robot.gripper.max_opening == {"panda": 0.080, "ur5e": 0.085}[name]
    # The TCP is between the fingertip pads, on the closing axis.
    mujoco.mj_forward(model, data)
    site = model.site(robot.tcp_site).id
    R, p = data.site_xmat[site].reshape(3, 3), data.site_xpos[site]
    pads = [R.T @ (data.geom_xpos[model.geom(n).id] - p) for n in robot.pad_geom_names]
    np.testing.assert_allclose(pads[0][[0, 2]], [0.0, 0.0], atol=1e-9)
    np.testing.assert_allclose(pads[0], -pads[1], atol=1e-9)  # mirror images about the TCP
    # Pad centres sit half a pad thickness outside the pad surfaces, which are opening/2 from the TCP.
    assert abs(pads[0][1]) == pytest.approx(robot.gripper_opening(model, data) / 2 + 0.002, abs=1e-9)


@pytest.mark.parametrize("name", ["panda", "ur5e"])
def test_servos_track_a_brisk_move(name):
    """A 1.5 s minimum-jerk move of 0.5-0.8 rad per joint (peaks ~1 rad/s): the TCP stays near its path."""
    model, data, robot = build(name)
    act = robot.actuator_ids(model)
    np.testing.assert_allclose(model.actuator_gainprm[act, 0], robot.servo_kp)
    np.testing.assert_allclose(-model.actuator_biasprm[act, 2], robot.servo_kv)
    ik = IKSolver(model, robot)
    q0 = robot.home_qpos
    step = np.array([0.8, -0.5, 0.6, 0.6, -0.8, 0.8, 0.8])[: robot.n_arm]
    q1 = np.clip(q0 + step, robot.joint_lower + 0.05, robot.joint_upper - 0.05)
    qadr = robot.arm_qpos_adr(model)
    T, n = 1.5, int(1.5 / model.opt.timestep)
    worst = {}
    for feed_forward in (False, True):
        robot.reset_home(model, data)
        dev = 0.0
        for i in range(1, n + 1):
            s = i / n
            q_ref = q0 + (10 * s**3 - 15 * s**4 + 6 * s**5) * (q1 - q0)
            qd_ref = (30 * s**2 - 60 * s**3 + 30 * s**4) / T * (q1 - q0)
            data.ctrl[act] = robot.servo_ctrl(q_ref, qd_ref if feed_forward else None)
            mujoco.mj_step(model, data)
            if i % 10 == 0:
                dev = max(dev, np.linalg.norm(ik.fk(data.qpos[qadr])[:3, 3] - ik.fk(q_ref)[:3, 3]))
        worst[feed_forward] = dev
        mujoco.mj_step(model, data, nstep=150)
        assert np.abs(data.qpos[qadr] - q1).max() < 2e-3  # settled on the goal 0.3 s later
    assert worst[False] < 0.03, worst
    assert worst[True] < 0.005, worst
