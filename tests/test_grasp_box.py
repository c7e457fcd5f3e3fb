"""WSGS eq. 12-15 (the box grasp) and the grasp stage's bad-input handling."""

import numpy as np
import pytest
import trimesh

from saygrasp.core.pose import ObjectPose, OrientedBox
from saygrasp.core.transforms import make_transform, rot_z
from saygrasp.core.errors import GraspError, SaygraspError
from saygrasp.grasp import plan_grasps
from saygrasp.grasp.box_grasp import GRAVITY, wsgs_approach, wsgs_box_grasp
from saygrasp.grasp.synthetic import STANDIN_SHAPES, object_pose, observed_points, resting_poses
from saygrasp.core.gripper import PANDA_HAND, ROBOTIQ_2F85


def _rot(axis, angle):
    from scipy.spatial.transform import Rotation

    return Rotation.from_rotvec(np.asarray(axis, float) / np.linalg.norm(axis) * angle).as_matrix()


def _box(R, half, centre=(0.5, 0.1, 0.05)):
    return OrientedBox(center=np.array(centre, float), R=np.asarray(R, float), half_extents=np.array(half, float))


def test_eq12_to_15_horizontal_long_axis_gives_top_down_across_the_box():
    box = _box(rot_z(0.3), [0.08, 0.03, 0.02])
    a_prime, v = wsgs_approach(box)
    np.testing.assert_allclose(a_prime, box.R[:, 0])  # eq. 12: the longest edge in the world
    np.testing.assert_allclose(v, GRAVITY, atol=1e-12)  # horizontal a': gravity is already perpendicular
    grasp, reason = wsgs_box_grasp(box, PANDA_HAND, 0.006, 0.012, 0.1)
    assert reason == ""
    np.testing.assert_allclose(grasp.T_world_tcp[:3, 3], box.center)  # centre at the box centre
    np.testing.assert_allclose(np.abs(grasp.closing_axis @ box.R[:, 1]), 1.0, atol=1e-12)
    assert grasp.object_width == pytest.approx(0.06)
    R = grasp.T_world_tcp[:3, :3]
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
    assert np.linalg.det(R) == pytest.approx(1.0)


def test_eq13_to_15_tilted_long_axis_is_closest_to_gravity_among_perpendiculars():
    R = _rot([1.0, 0.4, 0.0], 0.7) @ rot_z(0.2)
    box = _box(R, [0.09, 0.025, 0.02])
    a_prime, v = wsgs_approach(box)
    assert abs(v @ a_prime) < 1e-12 and np.linalg.norm(v) == pytest.approx(1.0)
    # Brute force over the circle of unit vectors perpendicular to a'.
    e1 = np.cross(a_prime, [0.0, 0.0, 1.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(a_prime, e1)
    th = np.linspace(0, 2 * np.pi, 3601)
    circle = np.cos(th)[:, None] * e1 + np.sin(th)[:, None] * e2
    assert v @ GRAVITY >= (circle @ GRAVITY).max() - 1e-6
    g = GRAVITY - (GRAVITY @ a_prime) * a_prime
    np.testing.assert_allclose(v, g / np.linalg.norm(g), atol=1e-12)  # eq. 13-15 literally


def test_vertical_long_axis_approaches_horizontally_across_the_narrow_side():
    box = _box(rot_z(0.4), [0.03, 0.02, 0.11], centre=(0.6, -0.2, 0.11))
    a_prime, v = wsgs_approach(box)
    assert abs(a_prime[2]) == pytest.approx(1.0)
    assert abs(v[2]) < 1e-12
    grasp, reason = wsgs_box_grasp(box, PANDA_HAND, 0.006, 0.012, 0.1)
    assert reason == ""
    assert grasp.object_width == pytest.approx(0.04)  # closes across the 40 mm side, not the 60 mm one
    assert v @ np.array([0.6, -0.2, 0.0]) > 0  # approaches from the robot's side


@pytest.mark.parametrize("gripper, ok_width", [(PANDA_HAND, 0.073), (ROBOTIQ_2F85, 0.078)])
def test_width_limit_with_margin(gripper, ok_width):
    for width, expect in ((ok_width, ""), (ok_width + 0.002, "too_wide")):
        box = _box(np.eye(3), [0.1, width / 2, 0.02])
        _, reason = wsgs_box_grasp(box, gripper, 0.006, 0.012, 0.1)
        assert reason == expect


def test_wsgs_strategy_returns_the_paper_grasp_unchanged_and_refuses_wide_objects():
    mesh = STANDIN_SHAPES["can"]()
    T = resting_poses(mesh)["lying_x"]
    pose = object_pose("can", mesh, T)
    plan = plan_grasps(pose, mesh, None, 0.0, PANDA_HAND, strategy="wsgs_box")
    assert len(plan.candidates) == 1 and plan.best.kind == "box"
    np.testing.assert_allclose(plan.best.T_world_tcp[:3, 3], pose.box.center)
    wide = STANDIN_SHAPES["wide_box"]()
    with pytest.raises(GraspError, match=r"cannot grasp: wide_box is \d+ mm across .* opens 80 mm"):
        plan_grasps(object_pose("wide_box", wide, resting_poses(wide)["upright"]), wide, None, 0.0, PANDA_HAND,
                    strategy="wsgs_box")


def test_full_strategy_names_the_narrowest_width_for_wide_box():
    wide = STANDIN_SHAPES["wide_box"]()  # 120 x 100 x 95 mm
    pose = object_pose("wide_box", wide, resting_poses(wide)["rotated"])
    with pytest.raises(GraspError) as err:
        plan_grasps(pose, wide, None, 0.0, PANDA_HAND)
    assert err.value.problem == "cannot grasp: wide_box is 95 mm at its narrowest, the panda_hand opens 80 mm"
    assert err.value.fix


def _good_inputs():
    mesh = STANDIN_SHAPES["can"]()
    T = resting_poses(mesh)["upright"]
    return object_pose("can", mesh, T), mesh, observed_points(mesh, T, np.random.default_rng(0))


@pytest.mark.parametrize(
    "change, match",
    [
        (dict(strategy="magic"), "unknown grasp strategy"),
        (dict(pose="not a pose"), "must be an ObjectPose"),
        (dict(nan_pose=True), "not a finite 4x4"),
        (dict(shear_pose=True), "no proper rotation"),
        (dict(mesh=trimesh.Trimesh()), "mesh of can is empty"),
        (dict(scene_points_world=np.zeros((10, 2))), r"\(N, 3\) array"),
        (dict(table_height=float("nan")), "table height"),
        (dict(gripper=None), "gripper geometry"),
        (dict(table_height=0.5), "below the table"),
    ],
)
def test_bad_input_is_a_grasp_error_with_a_fix(change, match):
    pose, mesh, pts = _good_inputs()
    kw = dict(pose=pose, mesh=mesh, scene_points_world=pts, table_height=0.0, gripper=PANDA_HAND)
    if change.pop("nan_pose", False):
        T = pose.T_world_obj.copy()
        T[0, 3] = np.nan
        kw["pose"] = ObjectPose("can", T, pose.box)
    if change.pop("shear_pose", False):
        T = pose.T_world_obj.copy()
        T[0, 1] = 0.5
        kw["pose"] = ObjectPose("can", T, pose.box)
    kw.update(change)
    with pytest.raises(GraspError, match=match) as err:
        plan_grasps(**kw)
    assert isinstance(err.value, SaygraspError) and err.value.fix


def test_nan_scene_points_are_ignored_not_fatal():
    pose, mesh, pts = _good_inputs()
    pts = np.concatenate([pts, np.full((50, 3), np.nan)])
    plan = plan_grasps(pose, mesh, pts, 0.0, PANDA_HAND)
    assert plan.candidates


def test_pose_with_translation_moves_grasps_with_it():
    pose, mesh, _ = _good_inputs()
    shift = make_transform(np.eye(3), [0.05, -0.1, 0.0])
    T2 = shift @ pose.T_world_obj
    p1 = plan_grasps(pose, mesh, None, 0.0, PANDA_HAND, rng=np.random.default_rng(3))
    p2 = plan_grasps(object_pose("can", mesh, T2), mesh, None, 0.0, PANDA_HAND, rng=np.random.default_rng(3))
    c1 = np.array([g.T_world_tcp[:3, 3] for g in p1.candidates])
    c2 = np.array([g.T_world_tcp[:3, 3] for g in p2.candidates])
    # Same geometry, shifted: every grasp centre of the second is near a shifted one of the first.
    d = np.linalg.norm(c2[:, None, :] - (c1 + [0.05, -0.1, 0.0])[None], axis=2).min(axis=1)
    assert np.median(d) < 0.01
