"""Perception building blocks on synthetic data: table RANSAC, colour words, boxes, symmetric errors, registration maths."""

from __future__ import annotations

import numpy as np
import trimesh

from saygrasp.core.camera import CameraIntrinsics, RGBDFrame
from saygrasp.core.transforms import look_at, make_transform, rot_z
from saygrasp.eval.perception_metrics import add_s, box_symmetries, centre_error_cm, mask_iou, rotation_error_deg, s_aoi
from saygrasp.perception import colour
from saygrasp.perception.bbox import min_area_rect, model_box
from saygrasp.perception.points import backproject, srgb_to_lab
from saygrasp.perception.pose_search import planar_svd
from saygrasp.perception.table import fit_table
from saygrasp.perception.templates import tilt_bins, tilt_histograms
from saygrasp.core.colours import COLOURS


def _plane_frame(height: float, tilt_deg: float = 0.0, noise: float = 0.0, seed: int = 0) -> RGBDFrame:
    """A camera looking down at an infinite plane z = height (optionally tilted about x), ray-cast exactly."""
    intr = CameraIntrinsics.from_fovy(np.deg2rad(50), 160, 120)
    T = look_at([1.0, 0.0, 0.8], [0.3, 0.0, 0.0])
    n = np.array([0.0, -np.sin(np.deg2rad(tilt_deg)), np.cos(np.deg2rad(tilt_deg))])
    u, v = np.meshgrid(np.arange(160), np.arange(120))
    rays_c = np.stack([(u - intr.cx) / intr.fx, (v - intr.cy) / intr.fy, np.ones_like(u, float)], -1)
    rays_w = rays_c @ T[:3, :3].T
    o = T[:3, 3]
    # plane: n . x = height  ->  t = (height - n.o) / (n.r)
    t = (height - n @ o) / (rays_w @ n)
    depth = t * 1.0  # rays have unit z in the camera frame, so t is the optical-axis depth
    depth += np.random.default_rng(seed).normal(0, noise, depth.shape)
    rgb = np.full((120, 160, 3), 150, np.uint8)
    return RGBDFrame(rgb, depth.astype(np.float32), intr, T)


def test_table_ransac_recovers_plane_height_and_normal():
    for h, tilt in ((0.0, 0.0), (0.75, 0.0), (0.2, 8.0)):
        f = _plane_frame(h, tilt, noise=0.001)
        table, inl = fit_table(backproject(f), np.random.default_rng(0))
        n_true = np.array([0.0, -np.sin(np.deg2rad(tilt)), np.cos(np.deg2rad(tilt))])
        assert np.degrees(np.arccos(np.clip(table.normal @ n_true, -1, 1))) < 0.5
        assert abs(-table.offset - h) < 0.003
        assert inl.mean() > 0.9


def test_colour_names_survive_shading():
    for name, rgba in COLOURS.items():
        for s in (0.6, 0.8, 1.0):
            lab = srgb_to_lab(np.clip(np.array(rgba[:3]) * s, 0, 1))
            if name == "white" and s < 0.8:
                continue  # a white surface in shadow is grey: physics, not a bug
            assert colour.NAMES[int(colour.classify(lab)[0])] == name, (name, s)


def test_lab_lookup_matches_formula():
    rgb8 = np.random.default_rng(0).integers(0, 256, (50, 3)).astype(np.uint8)
    np.testing.assert_allclose(srgb_to_lab(rgb8), srgb_to_lab(rgb8 / 255.0), atol=1e-6)


def test_min_area_rect_of_rotated_rectangle():
    rng = np.random.default_rng(1)
    pts = rng.uniform([-0.1, -0.03], [0.1, 0.03], (500, 2)) @ rot_z(0.6)[:2, :2].T + [0.3, -0.2]
    c, half, _ = min_area_rect(pts)
    np.testing.assert_allclose(sorted(2 * half), [0.06, 0.2], atol=0.005)
    np.testing.assert_allclose(c, [0.3, -0.2], atol=0.005)


def test_model_box_is_upright_and_tight():
    box = model_box(trimesh.creation.box([0.1, 0.04, 0.2]).vertices + [0, 0, 0.1])
    np.testing.assert_allclose(sorted(2 * box.half_extents), [0.04, 0.1, 0.2], atol=1e-6)
    np.testing.assert_allclose(box.center, [0, 0, 0.1], atol=1e-6)


def test_planar_svd_recovers_yaw_and_translation():
    rng = np.random.default_rng(2)
    src = rng.normal(size=(1, 80, 3)) * 0.05
    a, t = 0.9, np.array([0.3, -0.1, 0.02])
    dst = src @ rot_z(a).T + t
    ang, tt = planar_svd(src, dst, np.ones((1, 80)))
    assert abs(ang[0] - a) < 1e-9
    np.testing.assert_allclose(tt[0], t, atol=1e-9)


def test_tilt_histogram_separates_box_from_sphere():
    box = trimesh.creation.box([0.06, 0.06, 0.06])
    ball = trimesh.creation.icosphere(3, 0.035)
    hb = tilt_histograms(box.face_normals[np.repeat(np.arange(len(box.faces)), 50)])
    pts, fi = trimesh.sample.sample_surface_even(ball, 2000, seed=0)
    hs = tilt_histograms(ball.face_normals[fi])
    k = 6  # 30 degrees elevation
    assert np.sqrt(hb[k] * hs[k]).sum() < 0.8  # Bhattacharyya: clearly different shapes
    assert abs(hs[k].sum() - 1) < 1e-9


def test_tilt_histogram_ignores_a_hair_of_tilt():
    # A box's vertical sides (nz = 0) must not change bin with the sign of a thousandth:
    # the same box tilted by +-0.3 deg (or a table fitted that much off) looks the same.
    assert len(set(tilt_bins(np.array([-2e-3, -1e-3, 0.0, 1e-3, 2e-3])).tolist())) == 1
    box = trimesh.creation.box([0.06, 0.06, 0.06])
    normals = box.face_normals[np.repeat(np.arange(len(box.faces)), 50)]
    k = 9  # 45 degrees elevation
    for deg in (-0.3, 0.3):
        c, s = np.cos(np.radians(deg)), np.sin(np.radians(deg))
        tilted = normals @ np.array([[1, 0, 0], [0, c, -s], [0, s, c]]).T
        assert np.sqrt(tilt_histograms(normals)[k] * tilt_histograms(tilted)[k]).sum() > 0.99


def test_symmetric_rotation_errors():
    R = rot_z(0.3)
    flipped = R @ np.diag([-1.0, -1.0, 1.0])  # 180 deg about z: the same box
    e = np.array([0.05, 0.03, 0.02])
    assert rotation_error_deg(flipped, R, "box", np.eye(3), e) < 1e-6
    assert rotation_error_deg(flipped, R, "none") > 179
    assert rotation_error_deg(rot_z(1.0), R, "cylinder") < 1e-6
    assert rotation_error_deg(R @ np.diag([1.0, -1.0, -1.0]), R, "cylinder_flip") < 1e-6
    assert abs(rotation_error_deg(R @ np.diag([1.0, -1.0, -1.0]), R, "cylinder") - 180) < 1e-6
    assert rotation_error_deg(rot_z(2.0), R, "sphere") == 0.0
    assert len(box_symmetries(np.eye(3), e)) == 4
    assert len(box_symmetries(np.eye(3), [0.03, 0.03, 0.05])) == 8
    assert len(box_symmetries(np.eye(3), [0.03, 0.03, 0.03])) == 24
    assert abs(rotation_error_deg(rot_z(np.deg2rad(10)), np.eye(3), "box", np.eye(3), e) - 10) < 1e-6


def test_iou_saoi_centre_adds():
    a = np.zeros((10, 10), bool)
    a[:5] = True
    b = np.zeros_like(a)
    b[2:7] = True
    assert abs(mask_iou(a, b) - 30 / 70) < 1e-12
    assert s_aoi([0.4, 0.5, 0.9, 0.1]) == 0.5
    T = make_transform(rot_z(0.2), [0.5, 0.0, 0.0])
    T2 = T.copy()
    T2[:3, 3] += [0.003, 0.004, 0.0]
    assert abs(centre_error_cm(T2, T, [0, 0, 0.05]) - 0.5) < 1e-9
    sphere = trimesh.creation.icosphere(4, 0.04)
    pts, dense = sphere.vertices[::10], sphere.sample(30000, seed=0)
    assert add_s(make_transform(rot_z(1.0), [0.5, 0, 0]), T, pts, dense) < 5e-4  # a sphere turned is the same sphere
    assert 0.0015 < add_s(T2, T, pts, dense) < 0.005  # a 5 mm shift moves surface points 0..5 mm off the surface


def _fragment(cols: slice, lab_value, r_vis: float):
    from saygrasp.perception.result import Proposal

    mask = np.zeros((10, 40), bool)
    mask[4:6, cols] = True
    n = int(mask.sum())
    jj = np.nonzero(mask)[1]
    pts = np.stack([0.5 + 0.0 * jj, -0.1 + 0.004 * jj, np.full(n, 0.005)], axis=1)
    return Proposal(mask, 1.0, pts, pts.mean(axis=0), np.tile(lab_value, (n, 1)), np.tile([0, 0, 1.0], (n, 1)), r_vis, pts[:, 2])


def test_merge_fragments_of_an_occluded_pen():
    from saygrasp.perception.proposals import merge_fragments

    pen = np.array([0.14, 0.014, 0.014])  # a 14 cm pen
    a = _fragment(slice(0, 10), [30.0, 0.0, 0.0], 0.7)
    b = _fragment(slice(22, 32), [31.0, 1.0, 0.0], 0.8)  # 5 cm hidden in between
    m = merge_fragments(a, b, pen)
    assert m is not None and m.n_pixels == a.n_pixels + b.n_pixels
    np.testing.assert_allclose(m.points_world[0], a.points_world[0])
    assert merge_fragments(a, _fragment(slice(22, 32), [60.0, 40.0, 0.0], 0.8), pen) is None  # another colour
    assert merge_fragments(a, _fragment(slice(22, 32), [30.0, 0.0, 0.0], 1.0), pen) is None  # nothing hides the gap
    assert merge_fragments(a, b, np.array([0.06, 0.014, 0.014])) is None  # too long for the model


def test_merge_fragments_of_one_surface_lit_differently():
    """A tilted red bowl in a pile came out as its lit inside (Lab 52.8, 75.1, 56.0) and its shaded
    outside (40.1, 60.9, 44.9): 19 apart in weighted Lab, so they were two "red bowls" and the robot
    asked which one. A brightness ratio explains the difference; another hue does not."""
    from saygrasp.perception import colour
    from saygrasp.perception.proposals import merge_fragments

    bowl = np.array([0.15, 0.15, 0.061])
    lit, shaded = [52.8, 75.1, 56.0], [40.1, 60.9, 44.9]
    assert colour.shading_distance(lit, shaded) < 2.0 and colour.shading_distance(shaded, lit) < 2.0
    a = _fragment(slice(0, 10), lit, 1.0)
    assert merge_fragments(a, _fragment(slice(10, 20), shaded, 0.6), bowl) is not None
    orange = colour.srgb_to_lab(np.array([0.9, 0.45, 0.1]))
    assert colour.shading_distance(lit, orange) > 10.0
    assert merge_fragments(a, _fragment(slice(10, 20), orange, 0.6), bowl) is None
    black, white = colour.srgb_to_lab(np.array([0.1, 0.1, 0.1])), colour.srgb_to_lab(np.array([0.9, 0.9, 0.9]))
    assert colour.shading_distance(white, black) > 10.0  # no lighting turns white into black
