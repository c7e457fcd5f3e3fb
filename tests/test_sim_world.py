"""World build, RGB-D rendering geometry (metric depth, projection), ground truth consistency."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from saygrasp.core.transforms import apply, invert
from saygrasp.sim import ground_truth
from saygrasp.sim.camera import backproject, project_points
from saygrasp.sim.scene_file import parse_scene
from saygrasp.sim.world import World


@pytest.fixture(scope="module")
def box_world(library):
    scene = parse_scene(
        """
robot: null
cameras:
  - {name: front, position: [1.2, 0.0, 0.75], look_at: [0.5, 0.0, 0.0], fovy_deg: 45}
  - {name: side, position: [0.5, -0.9, 0.6], look_at: [0.5, 0.0, 0.0], fovy_deg: 55, width: 320, height: 240}
objects:
  - {name: toy_block_large, instance: block, colour: red, position: [0.5, 0.05]}
  - {name: can, instance: can, colour: blue, position: [0.45, -0.15]}
"""
    )
    with World.from_scene(scene, library, settle_s=0.3) as world:
        yield world


def _pixel(frame, point):
    uv, z = project_points(frame.T_world_cam, np.rad2deg(2 * np.arctan(frame.intrinsics.height / 2 / frame.intrinsics.fy)),
                           frame.intrinsics.width, frame.intrinsics.height, np.asarray(point)[None])
    return int(round(uv[0, 1])), int(round(uv[0, 0])), float(z[0])


def test_rgbd_frame_shapes_and_conventions(box_world):
    f = box_world.render_rgbd()
    assert f.rgb.shape == (480, 640, 3) and f.rgb.dtype == np.uint8
    assert f.depth.shape == (480, 640) and f.depth.dtype == np.float32
    np.testing.assert_allclose(f.K[0, 0], 240 / np.tan(np.deg2rad(22.5)))
    assert f.K[0, 0] == f.K[1, 1]
    np.testing.assert_allclose(f.T_world_cam, box_world.scene.cameras[0].T_world_cam, atol=1e-6)
    assert f.rgb.std() > 10  # an image, not a blank


def test_depth_is_nan_where_nothing_is_hit(library):
    # An OpenCV camera with identity rotation looks straight up (+z) into the empty sky.
    scene = parse_scene(
        "robot: null\ncameras:\n  - {name: up, position: [0.5, 0, 0.3], quat_wxyz: [1, 0, 0, 0]}\n"
        "  - {name: front, position: [1.2, 0, 0.75], look_at: [0.5, 0, 0]}\n"
    )
    with World(*_spec_args(scene, library)) as w:
        assert np.isnan(w.render_depth("up")).all()
        assert np.isnan(w.render_rgbd("up").depth).all()
        assert np.isfinite(w.render_depth("front")).all()  # table and floor fill the view


def _spec_args(scene, library):
    from saygrasp.sim.build import build_spec

    spec, robot = build_spec(scene, [], None)
    return spec, scene, library, [], robot


def test_one_pass_rgbd_depth_equals_mujoco_depth(box_world):
    f = box_world.render_rgbd()
    r = mujoco.Renderer(box_world.model, 480, 640)
    r.update_scene(box_world.data, "front")
    r.enable_depth_rendering()
    ref = r.render()
    r.close()
    ok = np.isfinite(f.depth)
    assert ok.mean() > 0.9
    np.testing.assert_allclose(f.depth[ok], ref[ok], rtol=1e-5, atol=1e-5)


@pytest.mark.parametrize("camera", ["front", "side"])
def test_backprojected_depth_is_metric(box_world, library, camera):
    f = box_world.render_rgbd(camera)
    T_block = ground_truth.object_pose(box_world, "block")
    ext = library.mesh("toy_block_large").extents
    hx, hz = ext[0] / 2, ext[2]
    # Points on visible faces (block top, table top), in the model frame of the block -> world.
    top = apply(T_block, [[0.0, 0.0, hz], [0.01, -0.01, hz]])
    table_pts = np.array([[0.3, 0.25, 0.0], [0.7, -0.3, 0.0], [0.55, 0.3, 0.0]])
    for p, normal_axis in [*[(q, 2) for q in top], *[(q, 2) for q in table_pts]]:
        v, u, z = _pixel(f, p)
        pts = backproject(f.depth, f.K, f.T_world_cam)
        P = pts[v, u]
        assert abs(P[normal_axis] - p[normal_axis]) < 0.002, (camera, p, P)
        # In the surface, the nearest pixel centre is at most ~half a pixel's footprint away.
        footprint = max(np.linalg.norm(pts[v, u + 1] - P), np.linalg.norm(pts[v + 1, u] - P))
        assert np.linalg.norm(P - p) < 0.75 * footprint + 0.0005
    # The block's side that faces the camera (+x face for "front", -y face for "side").
    n_local = np.array([1.0, 0.0, 0.0]) if camera == "front" else np.array([0.0, -1.0, 0.0])
    n = T_block[:3, :3] @ n_local
    face = apply(T_block, [n_local * hx + [0, 0, hz / 2]])[0]
    v, u, _ = _pixel(f, face)
    P = backproject(f.depth, f.K, f.T_world_cam)[v, u]
    assert abs((P - face) @ n) < 0.002


def test_world_point_projects_onto_its_object(box_world):
    labels, ids = ground_truth.segmentation(box_world, "front")
    poses = ground_truth.object_poses(box_world)
    f = box_world.render_rgbd("front")
    inv = {v: k for k, v in ids.items()}
    for name in ("block", "can"):
        centre = poses[name][:3, 3] + [0, 0, 0.03]
        v, u, _ = _pixel(f, centre)
        assert labels[v, u] == inv[name]
    # Same for the camera that renders at another size.
    labels_s, _ = ground_truth.segmentation(box_world, "side")
    assert labels_s.shape == (240, 320)


def test_segmentation_consistent_with_depth(box_world, library):
    f = box_world.render_rgbd("front")
    labels, ids = ground_truth.segmentation(box_world, "front")
    pts = backproject(f.depth, f.K, f.T_world_cam)
    poses = ground_truth.object_poses(box_world)
    for k, name in ids.items():
        mask = labels == k
        assert mask.sum() > 200
        local = apply(invert(poses[name]), pts[mask])
        verts = np.asarray(library.mesh(ground_truth.library_name(box_world, name)).vertices)
        lo, hi = verts.min(0) - 0.003, verts.max(0) + 0.003
        inside = np.all((local >= lo) & (local <= hi), axis=1)
        assert inside.mean() > 0.99, name
    # Pixels labelled "no object" above the table surface are rare (object edges only).
    above = (pts[..., 2] > 0.01) & (labels == 0) & np.isfinite(f.depth)
    assert above.sum() < 0.002 * above.size


def test_visible_fraction_unoccluded_is_one(box_world):
    assert ground_truth.visible_fraction(box_world, "front", "block") == pytest.approx(1.0, abs=0.01)
    assert ground_truth.library_name(box_world, "can") == "can"


def test_objects_settle_on_the_table(box_world):
    T = ground_truth.object_pose(box_world, "block")
    assert abs(T[2, 3]) < 0.003  # model frames stand on z = 0 = table top
    before = ground_truth.object_poses(box_world)
    box_world.settle(0.5)
    after = ground_truth.object_poses(box_world)
    for name in before:
        assert np.linalg.norm(after[name][:3, 3] - before[name][:3, 3]) < 0.001


def test_packed_scene_builds_and_renders(library):
    scene = parse_scene(
        "robot: null\nplacement: {layout: packed, seed: 2, count: 8}\n"
    )
    with World.from_scene(scene, library) as w:
        assert len(w.instance_names) == 8
        f = w.render_rgbd()
        labels, ids = ground_truth.segmentation(w)
        seen = {ids[k] for k in np.unique(labels) if k}
        assert len(seen) >= 7  # at most one hidden behind another
        assert np.isfinite(f.depth).mean() > 0.9


@pytest.mark.parametrize("robot", ["panda", "ur5e"])
def test_world_with_robot_holds_home_and_renders(library, robot):
    scene = parse_scene(f"robot: {{name: {robot}}}\nobjects:\n  - {{name: apple, colour: red, position: [0.5, 0.0]}}\n")
    with World.from_scene(scene, library, settle_s=0.5) as w:
        assert w.robot is not None and w.robot.name == robot
        np.testing.assert_allclose(w.arm_qpos(), w.robot.home_qpos, atol=0.01)
        q = np.asarray(w.robot.home_qpos, dtype=float).copy()
        q[0] += 0.2
        w.set_arm_qpos(q)
        w.settle(0.5)
        np.testing.assert_allclose(w.arm_qpos(), q, atol=0.01)  # position servos + gravity compensation hold it
        f = w.render_rgbd()
        assert np.isfinite(f.depth).mean() > 0.9
        labels, ids = ground_truth.segmentation(w)
        assert set(ids.values()) == {"apple_0"}
        assert abs(ground_truth.object_pose(w, "apple_0")[2, 3]) < 0.003


def test_user_mesh_file_and_object_folder_in_a_world(tmp_path, library):
    import trimesh

    # A bare mesh file, centred at its middle: re-centred so that it stands on the table.
    trimesh.creation.box([0.06, 0.04, 0.08]).export(tmp_path / "brick.stl")
    folder = tmp_path / "duck"
    folder.mkdir()
    trimesh.creation.icosphere(subdivisions=2, radius=0.03).apply_translation([0, 0, 0.03]).export(folder / "mesh.obj")
    (folder / "object.yaml").write_text(
        "name: duck\ncategory: toy\nsynonyms_en: [rubber duck]\ncolours: [yellow]\nmass: 0.05\nfriction: 0.8\nmesh: mesh.obj\n"
    )
    scene_path = tmp_path / "scene.yaml"
    scene_path.write_text(
        "robot: null\nobjects:\n"
        "  - {mesh: brick.stl, colour: red, position: [0.5, -0.1], yaw_deg: 30}\n"
        "  - {mesh: duck, position: [0.5, 0.1]}\n"
    )
    with World.from_file(scene_path, library, settle_s=0.5) as w:
        assert w.instance_names == ["brick_0", "duck_0"]
        poses = ground_truth.object_poses(w)
        np.testing.assert_allclose(poses["brick_0"][:3, 3], [0.5, -0.1, 0.0], atol=0.003)
        np.testing.assert_allclose(poses["duck_0"][:3, 3], [0.5, 0.1, 0.0], atol=0.003)
        labels, ids = ground_truth.segmentation(w)
        assert {ids[k] for k in np.unique(labels) if k} == {"brick_0", "duck_0"}


@pytest.mark.parametrize("camera", ["front", "side"])
def test_whole_table_top_backprojects_flat(box_world, camera):
    # Every table-top pixel, corners of the image included: a wrong focal length or
    # principal point would tilt or bend this plane.
    f = box_world.render_rgbd(camera)
    labels, _ = ground_truth.segmentation(box_world, camera)
    pts = backproject(f.depth, f.K, f.T_world_cam)
    t = box_world.scene.table
    inner = (np.abs(pts[..., 0] - t.center[0]) < t.size[0] / 2 - 0.02) & (np.abs(pts[..., 1] - t.center[1]) < t.size[1] / 2 - 0.02)
    top = inner & (labels == 0) & (pts[..., 2] > -0.01)
    assert top.sum() > 0.3 * top.size
    # Measured ~0.0002 mm; a half-pixel principal point error gives ~0.9 mm, so 0.3 mm catches it.
    assert np.abs(pts[..., 2][top]).max() < 0.0003
