"""The planner's model of what the camera saw (seen surfaces, their camera shadows, support columns) and
the search over arm configurations that hold the hand at the same pose (Panda self-motion, UR5e branches)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from saygrasp.robot.collision import PlanningScene
from saygrasp.robot.occupancy import (
    column_samples,
    hidden_from_camera,
    obstacle_samples,
    occupancy_boxes,
    shadow_samples,
    steep_surface,
    voxel_columns,
)
from saygrasp.robot.cartesian import arm_alternatives, self_motion, track_pose
from saygrasp.robot.planning import plan_pick

CAMERA = np.array([1.2, 0.0, 0.75])  # the benchmark camera: across the table, looking back at the robot


def _covered(boxes, p) -> bool:
    return any(np.all(np.abs(np.asarray(p) - c) <= h + 1e-9) for c, h in boxes)


def _seen_box_faces(lo, hi, spacing=0.004):
    """The faces of an axis-aligned box a camera at +x, above it, sees: the top and the +x face."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    ys = np.arange(lo[1], hi[1] + 1e-9, spacing)
    xs = np.arange(lo[0], hi[0] + 1e-9, spacing)
    zs = np.arange(lo[2] + spacing, hi[2] + 1e-9, spacing)
    top = np.array([[x, y, hi[2]] for x in xs for y in ys])
    front = np.array([[hi[0], y, z] for y in ys for z in zs])
    return np.vstack([top, front])


def test_hidden_from_camera_is_behind_a_seen_surface_only():
    wall = _seen_box_faces([0.50, -0.05, 0.0], [0.52, 0.05, 0.20])
    queries = np.array([
        [0.45, 0.0, 0.05],  # behind the wall, low: hidden
        [0.60, 0.0, 0.05],  # between the camera and the wall: seen through
        [0.45, 0.30, 0.05],  # beside the wall: the camera saw the table there
        [0.45, 0.0, 0.35],  # above the wall's shadow
    ])
    assert hidden_from_camera(queries, wall, CAMERA).tolist() == [True, False, False, False]


def test_only_steep_surfaces_cast_a_far_side():
    faces = _seen_box_faces([0.40, -0.03, 0.0], [0.46, 0.03, 0.12])
    top, front = faces[np.isclose(faces[:, 2], 0.12)], faces[np.isclose(faces[:, 0], 0.46) & (faces[:, 2] < 0.1)]
    assert not steep_surface(top[::7], faces).any()
    assert steep_surface(front[::7], faces).all()
    # The top casts no shadow past the post's far edge; the front one as deep as asked.
    beyond = [0.40 - 0.02, 0.0, 0.10]  # 2 cm behind the far edge, 2 cm below the top
    only_top = occupancy_boxes(shadow_samples(top, CAMERA, 0.0, max_length=0.06, steep_only=True), 0.0, 0.02)
    assert not _covered(only_top, beyond)
    assert _covered(occupancy_boxes(shadow_samples(top, CAMERA, 0.0, max_length=0.06), 0.0, 0.02), beyond)


def test_far_side_of_a_seen_object_is_an_obstacle_with_the_camera_not_as_columns():
    """A 6 x 6 cm post seen from the camera: its far half is behind what the camera saw. Columns under the
    seen points leave it out (an arm reaching from the robot's side met it), the shadow keeps it."""
    lo, hi = np.array([0.40, -0.03, 0.0]), np.array([0.46, 0.03, 0.12])
    seen = _seen_box_faces(lo, hi)
    seen = seen[seen[:, 2] > 0.006]
    far_side = [0.403, 0.0, 0.06]  # inside the post, 3 mm from its back face, 6 cm below its top
    # A far side as deep as the post (the default, SHADOW_DEPTH, is shallower: packed clutter's gaps).
    model = occupancy_boxes(obstacle_samples(seen, seen, CAMERA, 0.0, shadow_depth=0.06), 0.0, 0.02)
    assert _covered(model, far_side)
    # The whole post is inside the model, but the space well away from it is not.
    rng = np.random.default_rng(0)
    inside = lo + rng.uniform(0.05, 0.95, (300, 3)) * (hi - lo)  # 3 mm in from every face
    assert all(_covered(model, p) for p in inside)
    assert not _covered(model, [0.46 + 0.03, 0.0, 0.06])  # 3 cm in front of the seen face
    assert not _covered(model, [0.40, 0.10, 0.06])  # beside it
    assert not _covered(model, [0.40 - 0.12, 0.0, 0.03])  # 12 cm behind it: beyond the far-side depth
    # The column model cannot see that far side when its top is not seen there (a box seen only from the front).
    front_only = seen[np.isclose(seen[:, 0], hi[0])]
    assert not _covered(voxel_columns(front_only, 0.0, 0.02), far_side)
    assert _covered(occupancy_boxes(shadow_samples(front_only, CAMERA, 0.0, max_length=0.10), 0.0, 0.02),
                    far_side)


def test_space_under_an_overhang_the_camera_saw_through_is_free():
    """A shelf-like plate 10 cm above the table, seen from below-front: the camera looked under it, so
    the support column under it is carved away where the rays passed; columns fill it."""
    xs, ys = np.arange(0.40, 0.50, 0.004), np.arange(-0.05, 0.05, 0.004)
    plate = np.array([[x, y, 0.10] for x in xs for y in ys])
    under_front = np.array([[0.49, 0.0, 0.02]])  # below the plate's camera-side edge
    assert _covered(voxel_columns(plate, 0.0, 0.02), under_front[0])
    below = column_samples(plate, 0.0)
    carved = below[hidden_from_camera(below, plate, CAMERA)]
    assert len(carved) < len(below)
    assert not _covered(occupancy_boxes(carved, 0.0, 0.02), under_front[0])
    assert _covered(occupancy_boxes(carved, 0.0, 0.02), [0.41, 0.0, 0.08])  # the far end is in its shadow


def test_planning_scene_with_camera_keeps_the_target_out_of_obstacles():
    """The occluder's shadow falls on the target's hidden part: that space is the target's, not an obstacle."""
    import trimesh

    occluder = _seen_box_faces([0.52, -0.03, 0.0], [0.58, 0.03, 0.20])
    target = trimesh.creation.box(extents=[0.06, 0.06, 0.08])
    T = np.eye(4)
    T[:3, 3] = [0.45, 0.0, 0.04]
    target_pts = _seen_box_faces([0.42, -0.03, 0.0], [0.48, 0.03, 0.08])
    target_pts = target_pts[target_pts[:, 2] > 0.06]  # only its top shows above the occluder's shadow
    scene = PlanningScene.from_observation("panda", 0.0, np.vstack([occluder, target_pts]), target_points=target_pts,
                                           target_mesh=target, T_world_target=T, camera_position=CAMERA)
    boxes = [(scene.model.geom_pos[g], scene.model.geom_size[g]) for g in range(scene.model.ngeom)
             if (mujoco.mj_id2name(scene.model, mujoco.mjtObj.mjOBJ_GEOM, g) or "").startswith("planning/obstacle")]
    assert boxes and _covered(boxes, [0.53, 0.0, 0.10])  # the occluder's far side
    assert not _covered(boxes, [0.45, 0.0, 0.04])  # the target's hidden middle
    with pytest.raises(Exception, match="camera_position"):
        PlanningScene.from_observation("panda", 0.0, occluder, camera_position=[1.0, np.nan, 0.5])


# ------------------------------------------------------------------ other arm configurations, same hand pose
def _top_down(x, y, z):
    T = np.eye(4)
    T[:3, :3] = np.diag([1.0, -1.0, -1.0])
    T[:3, 3] = [x, y, z]
    return T


def test_panda_self_motion_keeps_the_hand_and_swings_link6():
    scene = PlanningScene.from_observation("panda", 0.0, None)
    T = _top_down(0.55, 0.08, 0.15)
    q, pe, re = track_pose(scene, scene.robot.home_qpos, T, iterations=100)
    assert pe < 1e-3
    link6 = mujoco.mj_name2id(scene.model, mujoco.mjtObj.mjOBJ_GEOM, "robot/link6_j6")
    scene.tcp_pose(q)
    p0 = scene.data.geom_xpos[link6].copy()
    others = self_motion(scene, q, T)
    assert len(others) >= 3
    moved = []
    for q_alt in others:
        T_alt = scene.tcp_pose(q_alt)
        assert np.linalg.norm(T_alt[:3, 3] - T[:3, 3]) < 1e-3
        assert np.allclose(T_alt[:3, :3], T[:3, :3], atol=1e-2)
        assert np.all(q_alt >= scene.robot.joint_lower) and np.all(q_alt <= scene.robot.joint_upper)
        moved.append(np.linalg.norm(scene.data.geom_xpos[link6] - p0))
    assert max(moved) > 0.05  # link 6 swings around the hand by centimetres


def test_plan_pick_turns_the_panda_wrist_away_from_an_obstacle():
    """An obstacle where the first IK solution puts link 6 (beside the hand's path, not on it): the plan
    must use another arm configuration for the same grasp, not give up."""
    from saygrasp.core.grasp import Grasp

    T = _top_down(0.55, 0.08, 0.05)
    grasp = Grasp(T_world_tcp=T, opening=0.07, object_width=0.05, kind="top_down", score=1.0)
    free = PlanningScene.from_observation("panda", 0.0, None)
    q_home = free.robot.home_qpos
    first = plan_pick(None, free, [grasp], q_home)
    # Where link 6 is at the end of that approach: put a post there, below the housing's top.
    link6 = mujoco.mj_name2id(free.model, mujoco.mjtObj.mjOBJ_GEOM, "robot/link6_j6")
    free.tcp_pose(first.approach.end)
    c = free.data.geom_xpos[link6].copy()
    assert np.linalg.norm(c[:2] - T[:2, 3]) > 0.06  # it is off the hand's vertical path
    rng = np.random.default_rng(0)
    post = np.column_stack([rng.uniform(-0.005, 0.005, (1000, 2)) + c[:2],
                            rng.uniform(0.0, c[2] - 0.035, 1000)])  # up into the housing (5 cm radius)
    scene = PlanningScene.from_observation("panda", 0.0, post)
    assert scene.collisions(first.approach.end, 0.07, allow_target=True)  # the first configuration is blocked
    plan = plan_pick(None, scene, [grasp], q_home)
    assert np.linalg.norm(scene.tcp_pose(plan.approach.end)[:3, 3] - T[:3, 3]) < 3e-3
    for q in plan.approach.positions[::20]:
        assert not scene.collisions(q, 0.07, allow_target=True, clearance=0.003)
    assert abs(plan.approach.end[6] - first.approach.end[6]) > 0.2  # the wrist turned


def test_ur5e_alternatives_are_its_other_branches():
    scene = PlanningScene.from_observation("ur5e", 0.0, None)
    T = _top_down(0.5, 0.1, 0.15)
    q, pe, _ = track_pose(scene, scene.robot.home_qpos, T, iterations=100)
    assert pe < 1e-3
    others = arm_alternatives(scene, T, q)
    assert others
    for q_alt in others:
        assert np.linalg.norm(scene.tcp_pose(q_alt)[:3, 3] - T[:3, 3]) < 1e-3
        assert np.max(np.abs(q_alt - q)) > 1e-3


def test_no_obstacle_where_the_arm_stands_now():
    """A surface seen just outside the self-filter's margin casts its far side into the hand: with the
    space the arm fills at its measured joints left out, the arm no longer starts "in collision"."""
    from saygrasp.robot.planning import robot_ik
    from saygrasp.robot.self_filter import RobotSelfFilter

    bare = PlanningScene.from_observation("panda", 0.0)
    ik = robot_ik(bare, _top_down(0.5, 0.0, 0.15), bare.robot.home_qpos)
    assert ik.success
    q, opening = np.asarray(ik.q), 0.0
    robot = RobotSelfFilter("panda")
    # The first point in front of the hand (toward the camera, at the palm's height) the filter keeps.
    xs = np.arange(0.5, 0.7, 0.001)
    ahead = np.stack([xs, np.zeros_like(xs), np.full_like(xs, 0.22)], axis=1)
    x_free = xs[np.argmax(~robot.robot_points(ahead, q, opening))] + 0.002
    ys, zs = np.meshgrid(np.arange(-0.03, 0.031, 0.004), np.arange(0.19, 0.251, 0.004))
    patch = np.stack([np.full(ys.size, x_free), ys.ravel(), zs.ravel()], axis=1)  # faces the camera
    patch = patch[~robot.robot_points(patch, q, opening)]  # what the self-filter leaves: not the arm
    assert len(patch) > 100
    ghost = PlanningScene.from_observation("panda", 0.0, patch, camera_position=CAMERA)
    assert not ghost.is_valid(q, opening)  # its shadow reaches into the hand
    class Standing:  # a driver that reports where the arm is
        def joint_positions(self):
            return q

        def gripper_opening(self):
            return opening

    scene = PlanningScene.from_observation("panda", 0.0, patch, camera_position=CAMERA,
                                           robot_space=robot.space_at(Standing()))
    assert scene.is_valid(q, opening)
    # The patch itself is still there: a hand moved onto it collides.
    ik_on = robot_ik(scene, _top_down(x_free + 0.03, 0.0, 0.15), q)
    assert ik_on.success and not scene.is_valid(ik_on.q, opening)
