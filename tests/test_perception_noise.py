"""Perception on depth with a real camera's noise: the table plane measures the noise and the object mask allows for it."""

from __future__ import annotations

import numpy as np
import pytest

from saygrasp.core.camera import CameraIntrinsics, RGBDFrame
from saygrasp.perception.points import backproject
from saygrasp.perception.table import fit_table, object_mask
from saygrasp.sim.depth_noise import DepthNoise


def _table_with_a_box(noise: DepthNoise | None) -> tuple[RGBDFrame, np.ndarray]:
    """A camera 0.9 m above a table looking straight down, a 4 cm tall box in the middle; the box's pixels."""
    w, h = 160, 120
    intr = CameraIntrinsics.from_fovy(np.deg2rad(60), w, h)
    T = np.eye(4)
    T[:3, :3] = np.diag([1.0, -1.0, -1.0])  # camera z looks down the world's -z
    T[:3, 3] = [0.5, 0.0, 0.9]
    depth = np.full((h, w), 0.9, np.float32)
    box = np.zeros((h, w), dtype=bool)
    box[50:70, 70:90] = True
    depth[box] = 0.86
    rgb = np.full((h, w, 3), 150, np.uint8)
    rgb[box] = (200, 30, 30)
    if noise is not None:
        depth = noise.apply(depth, np.random.default_rng(0))
    return RGBDFrame(rgb, depth, intr, T), box


@pytest.mark.parametrize("sigma", [0.002, 0.004])
def test_table_fit_measures_the_depth_noise_and_the_mask_keeps_only_the_box(sigma: float) -> None:
    frame, box = _table_with_a_box(DepthNoise(sigma_at_1m=sigma, edge_dropout=0.0, hole_rate=0.0, quantum_m=0.0))
    cloud = backproject(frame)
    table, inliers = fit_table(cloud, np.random.default_rng(0))
    assert table.noise_at_1m == pytest.approx(sigma, rel=0.15)
    assert table.height == pytest.approx(0.0, abs=0.002)
    mask, _ = object_mask(cloud, table, inliers, frame.rgb)
    # Without the noise allowance 6 % of the table became "objects" at sigma 4 mm (measured);
    # the 3-sigma floor leaves 0.16 %, isolated specks that the speckle filter removes.
    assert mask[~box].mean() < 0.0005
    assert mask[box].mean() > 0.95


def test_exact_depth_measures_no_noise() -> None:
    frame, box = _table_with_a_box(None)
    cloud = backproject(frame)
    table, inliers = fit_table(cloud, np.random.default_rng(0))
    assert table.noise_at_1m < 1e-4
    mask, _ = object_mask(cloud, table, inliers, frame.rgb)
    assert mask[box].all() and not mask[~box].any()


def test_smoothing_quiets_the_noise_and_keeps_depth_edges() -> None:
    from saygrasp.perception.denoise import smooth_depth

    model = DepthNoise(sigma_at_1m=0.004, edge_dropout=0.0, hole_rate=0.0, quantum_m=0.0)
    frame, box = _table_with_a_box(model)
    smooth = smooth_depth(frame.depth, 0.004)
    interior = np.zeros_like(box)
    interior[10:40, 10:150] = True  # table pixels away from the box
    raw_err = np.nanstd(frame.depth[interior] - 0.9)
    assert np.nanstd(smooth[interior] - 0.9) < raw_err / 3
    # Across the 4 cm step nothing is averaged with the other side: no pixel lands in between.
    ring = np.zeros_like(box)
    ring[48:72, 68:92] = True
    between = (smooth[ring] > 0.86 + 0.012) & (smooth[ring] < 0.9 - 0.012)
    assert between.mean() < 0.01
