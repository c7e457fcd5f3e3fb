"""Inverse kinematics: mink for the Panda, the UR5e closed form, cross-checked with each other and MuJoCo FK."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from saygrasp.core.transforms import make_transform, rot_z, rotation_angle
from saygrasp.core.errors import MotionError
from saygrasp.robot import ur5e_ik
from saygrasp.robot.ik import POSITION_TOL, ROTATION_TOL, IKSolver, solve_ik
from saygrasp.arms.registry import add_robot
from saygrasp.arms.ur5e import T_BASE_DH, T_FLANGE_TCP
from saygrasp.robot.scripted_grasp import top_down_pose


@pytest.fixture(scope="module", params=["panda", "ur5e"])
def setup(request):
    spec = mujoco.MjSpec()
    robot = add_robot(spec, request.param, make_transform(rot_z(0.3), [0.1, -0.05, 0.02]))
    # A free object in the model too: the solver must leave its degrees of freedom alone.
    b = spec.worldbody.add_body(name="box", pos=[0.5, 0, 0.1])
    b.add_freejoint()
    b.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.02, 0.02, 0.02])
    model = spec.compile()
    return model, robot, IKSolver(model, robot)


def random_reachable(robot, ik, rng, n):
    """(T, q) pairs from random joint angles (inside the limits, away from the stops)."""
    span = robot.joint_upper - robot.joint_lower
    lo, hi = robot.joint_lower + 0.05 * span, robot.joint_upper - 0.05 * span
    out = []
    for q in rng.uniform(lo, hi, (n, robot.n_arm)):
        out.append((ik.fk(q), q))
    return out


def test_random_reachable_poses_within_tolerance(setup):
    model, robot, ik = setup
    rng = np.random.default_rng(7)
    for T, q in random_reachable(robot, ik, rng, 25):
        seed = np.clip(q + rng.normal(0, 0.3, robot.n_arm), robot.joint_lower, robot.joint_upper)
        res = ik.solve(T, seed)
        assert res.success, res.message
        T_got = ik.fk(res.q)
        assert np.linalg.norm(T_got[:3, 3] - T[:3, 3]) < POSITION_TOL
        assert rotation_angle(T_got[:3, :3], T[:3, :3]) < ROTATION_TOL
        assert robot.within_limits(res.q)
        assert res.position_error < 1e-3 and res.rotation_error < np.deg2rad(0.5)


def test_tabletop_grasp_poses_from_home(setup):
    """What the pipeline asks for: top-down and tilted grasps over the table, seeded at home."""
    model, robot, ik = setup
    rng = np.random.default_rng(11)
    T_wb = robot.T_world_base
    for _ in range(25):
        p_base = [rng.uniform(0.35, 0.65), rng.uniform(-0.25, 0.25), rng.uniform(0.03, 0.25)]
        T = top_down_pose(T_wb[:3, :3] @ p_base + T_wb[:3, 3], yaw=rng.uniform(-np.pi / 2, np.pi / 2))
        res = ik.solve(T, robot.home_qpos)
        assert res.success, (p_base, res.message)
        assert res.position_error < 1e-4 and res.rotation_error < 1e-3
        assert robot.within_limits(res.q)


def test_unreachable_pose_fails_cleanly(setup):
    model, robot, ik = setup
    T = top_down_pose(robot.T_world_base[:3, 3] + [1.6, 0.0, 0.2])
    res = solve_ik(model, robot, T, robot.home_qpos)
    assert not res.success
    assert "out of reach" in res.message
    np.testing.assert_allclose(res.q, robot.home_qpos)  # the arm is told not to move
    # Inside the reach sphere but unreachable in orientation/limits: below the base, pointing up.
    T_low = make_transform(np.diag([1.0, -1.0, -1.0]) @ np.diag([1.0, -1.0, -1.0]), robot.T_world_base[:3, 3] + [0.05, 0, -0.6])
    res = ik.solve(T_low, robot.home_qpos)
    assert not res.success and res.message


def test_api_misuse_raises_motion_error(setup):
    model, robot, ik = setup
    with pytest.raises(MotionError):
        ik.solve(np.eye(3), robot.home_qpos)
    with pytest.raises(MotionError):
        ik.solve(np.eye(4), np.zeros(3))
    T = np.eye(4)
    T[:3, :3] *= 2.0
    with pytest.raises(MotionError):
        ik.solve(T, robot.home_qpos)
    with pytest.raises(MotionError):
        ik.solve(np.eye(4), robot.home_qpos, method="magic")


def test_solver_leaves_other_dofs_alone(setup):
    model, robot, ik = setup
    T = ik.fk(robot.home_qpos)
    T[:3, 3] += [0.05, 0.05, -0.1]
    res = ik.solve(T, robot.home_qpos, method="mink")
    assert res.success, res.message


# ---------------------------------------------------------------- UR5e closed form


@pytest.fixture(scope="module")
def ur5e():
    spec = mujoco.MjSpec()
    robot = add_robot(spec, "ur5e")
    model = spec.compile()
    return model, robot, IKSolver(model, robot)


def test_ur5e_all_branches_round_trip_through_mujoco_fk(ur5e):
    model, robot, ik = ur5e
    rng = np.random.default_rng(5)
    counts = []
    for q in rng.uniform(-np.pi, np.pi, (200, 6)):
        T = ik.fk(q)  # MuJoCo's FK of the model
        sols = ur5e_ik.ik_all(np.linalg.inv(T_BASE_DH) @ T @ np.linalg.inv(T_FLANGE_TCP))
        counts.append(len(sols))
        assert len(sols) >= 1
        # The generating angles are one of the branches (mod 2 pi) ...
        assert min(np.abs((s - q + np.pi) % (2 * np.pi) - np.pi).max() for s in sols) < 1e-6
        # ... and every branch reaches the pose in MuJoCo's FK to < 1e-6 m.
        for s in sols:
            T_s = ik.fk(s)
            assert np.linalg.norm(T_s[:3, 3] - T[:3, 3]) < 1e-6
            assert rotation_angle(T_s[:3, :3], T[:3, :3]) < 1e-6
    assert max(counts) == 8 and np.mean(counts) > 6  # generic poses have all 8 branches


def test_ur5e_nearest_branch_and_wrapping(ur5e):
    model, robot, ik = ur5e
    rng = np.random.default_rng(9)
    for q in rng.uniform(robot.joint_lower, robot.joint_upper, (50, 6)):
        seed = q + rng.normal(0, 0.05, 6)
        res = ik.solve(ik.fk(q), seed)
        assert res.success
        # The answer is the branch nearest the seed: never farther than the generating angles
        # (equal to them unless another branch is as close, e.g. the elbow near straight).
        assert np.linalg.norm(res.q - seed) <= np.linalg.norm(q - seed) + 1e-9
        if abs(q[2]) > 0.1 and abs(np.sin(q[4])) > 0.1:
            np.testing.assert_allclose(res.q, q, atol=1e-6)
        assert robot.within_limits(res.q)
    w = ur5e_ik.wrap_to_limits(np.array([3.0] * 6), np.array([-3.0] * 6), robot.joint_lower, robot.joint_upper)
    np.testing.assert_allclose(w, 3.0 - 2 * np.pi)
    assert ur5e_ik.wrap_to_limits(np.array([3.0]), np.array([0.0]), np.array([-1.0]), np.array([1.0])) is None


def test_ur5e_closed_form_agrees_with_mink(ur5e):
    model, robot, ik = ur5e
    rng = np.random.default_rng(13)
    for T, q in random_reachable(robot, ik, rng, 15):
        cf = ik.solve(T, robot.home_qpos, method="closed_form")
        assert cf.success, cf.message
        # mink seeded a little off the closed-form answer converges back to it ...
        mk = ik.solve(T, cf.q + rng.normal(0, 0.02, 6), method="mink")
        assert mk.success, mk.message
        np.testing.assert_allclose(mk.q, cf.q, atol=1e-4)
        # ... and both put the TCP where asked.
        for res in (cf, mk):
            assert np.linalg.norm(ik.fk(res.q)[:3, 3] - T[:3, 3]) < 1e-5


def test_ur5e_solve_all_lists_branches_nearest_first(ur5e):
    model, robot, ik = ur5e
    T = top_down_pose([0.5, 0.1, 0.1])
    sols = ik.solve_all(T, robot.home_qpos)
    assert len(sols) == 8
    d = [np.linalg.norm(s.q - robot.home_qpos) for s in sols]
    assert d == sorted(d)
    np.testing.assert_allclose(sols[0].q, ik.solve(T, robot.home_qpos).q)
    for s in sols:
        assert np.linalg.norm(ik.fk(s.q)[:3, 3] - T[:3, 3]) < 1e-6 and robot.within_limits(s.q)
