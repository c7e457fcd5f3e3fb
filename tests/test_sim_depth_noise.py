"""Simulated depth with a real camera's errors (sim/depth_noise.py)."""

from __future__ import annotations

import numpy as np
import pytest

from saygrasp.sim.depth_noise import PRESETS, DepthNoise
from saygrasp.sim.scene import Scene


def _step_image() -> np.ndarray:
    """A flat surface at 0.8 m with a box top 0.1 m nearer in the middle, and a hole of no reading."""
    depth = np.full((120, 160), 0.8, np.float32)
    depth[40:80, 60:100] = 0.7
    depth[0:5, 0:5] = np.nan
    return depth


def test_axial_noise_grows_with_the_square_of_distance() -> None:
    model = DepthNoise(sigma_at_1m=0.004, edge_dropout=0.0, hole_rate=0.0, quantum_m=0.0)
    rng = np.random.default_rng(0)
    for z in (0.5, 1.0, 1.5):
        noisy = model.apply(np.full((200, 200), z, np.float32), rng)
        assert np.nanstd(noisy - z) == pytest.approx(0.004 * z * z, rel=0.1)
        assert abs(np.nanmean(noisy - z)) < 0.1 * 0.004 * z * z  # unbiased


def test_readings_go_missing_at_depth_edges_and_stay_missing_where_there_were_none() -> None:
    depth = _step_image()
    noisy = PRESETS["d435"].apply(depth, np.random.default_rng(1))
    assert np.isnan(noisy[0:5, 0:5]).all()
    edge = np.zeros_like(depth, dtype=bool)
    edge[39:41, 60:100] = edge[79:81, 60:100] = True
    edge[40:80, 59:61] = edge[40:80, 99:101] = True
    interior = np.zeros_like(edge)
    interior[50:70, 70:90] = True
    assert np.isnan(noisy[edge]).mean() == pytest.approx(0.6, abs=0.1)
    assert np.isnan(noisy[interior]).mean() < 0.02
    # 1 mm depth units, as a 16-bit millimetre PNG would store them.
    finite = noisy[np.isfinite(noisy)]
    assert np.allclose(finite * 1000, np.round(finite * 1000), atol=1e-3)


def test_same_seed_same_noise_and_the_scene_field_is_validated() -> None:
    depth = _step_image()
    a = PRESETS["azure_kinect"].apply(depth, np.random.default_rng(3))
    b = PRESETS["azure_kinect"].apply(depth, np.random.default_rng(3))
    assert np.array_equal(a, b, equal_nan=True)
    cam = {"name": "front", "look_at": [0.5, 0, 0], "depth_noise": "d435"}
    assert Scene.model_validate({"cameras": [cam]}).cameras[0].depth_noise == "d435"
    with pytest.raises(ValueError, match="depth_noise"):
        Scene.model_validate({"cameras": [{**cam, "depth_noise": "kinect_v9"}]})


def test_a_scene_opened_twice_gives_the_same_noisy_depth() -> None:
    """With no seed given (a session opened on a scene), the scene's own placement seed seeds the noise:
    a replayed command sees the same camera frames (it drew from entropy, and a test's outcome varied)."""
    from saygrasp.sim.world import World

    scene = Scene.model_validate({
        "cameras": [{"name": "front", "look_at": [0.5, 0, 0], "depth_noise": "d435"}],
        "objects": [{"name": "mug"}, {"name": "apple"}],
        "placement": {"layout": "packed", "seed": 11},
    })
    frames = []
    for seed in (None, None, 12):
        world = World.from_scene(scene, with_robot=False, seed=seed)
        try:
            frames.append(world.render_rgbd("front").depth)
        finally:
            world.close()
    assert np.array_equal(frames[0], frames[1], equal_nan=True)
    assert not np.array_equal(frames[0], frames[2], equal_nan=True)  # the noise is there, and a seed changes it
