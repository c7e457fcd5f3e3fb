"""Clutter generators: packed (non-overlapping, in region, deterministic), pile (settled), occluded (visible fraction)."""

from __future__ import annotations

import numpy as np
import pytest

from saygrasp.core.errors import SceneError
from saygrasp.sim import ground_truth
from saygrasp.sim.layout import items_from_names
from saygrasp.sim.occluded import occluded
from saygrasp.sim.packed import packed
from saygrasp.sim.pile import pile
from saygrasp.sim.scene import CameraSpec, TableSpec
from saygrasp.sim.scene_file import parse_scene
from saygrasp.sim.footprint import footprint_overlap, object_footprint
from saygrasp.sim.world import World

REGION = (0.3, -0.35, 0.7, 0.35)  # the scene default


def _names(library, n, seed=0):
    rng = np.random.default_rng(seed)
    names = library.names()
    return [names[i] for i in rng.integers(len(names), size=n)]


def _footprints(items, placements):
    verts = {it.instance: it.vertices for it in items}
    return [object_footprint(verts[p.instance], p.T_world_obj[:3, :3], p.T_world_obj[:3, 3]) for p in placements]


def test_packed_non_overlapping_upright_in_region(library):
    items = items_from_names(library, _names(library, 10), np.random.default_rng(0))
    placements = packed(items, REGION, np.random.default_rng(1), gap=0.01)
    assert [p.instance for p in placements] == [it.instance for it in items]
    fps = _footprints(items, placements)
    for i in range(len(fps)):
        assert np.all(fps[i].hull_xy >= np.array(REGION[:2]) - 1e-9) and np.all(fps[i].hull_xy <= np.array(REGION[2:]) + 1e-9)
        for j in range(i):
            assert footprint_overlap(fps[i], fps[j]) < -0.0099
    for p in placements:
        np.testing.assert_allclose(p.T_world_obj[:3, 2], [0, 0, 1], atol=1e-12)  # upright
        assert p.T_world_obj[2, 3] == 0.0
    yaws = [np.arctan2(p.T_world_obj[1, 0], p.T_world_obj[0, 0]) for p in placements]
    assert np.std(yaws) > 0.5  # random yaw


def test_packed_deterministic_per_seed(library):
    items = items_from_names(library, _names(library, 6), np.random.default_rng(0))
    a = packed(items, REGION, np.random.default_rng(7))
    b = packed(items, REGION, np.random.default_rng(7))
    c = packed(items, REGION, np.random.default_rng(8))
    for pa, pb in zip(a, b):
        np.testing.assert_array_equal(pa.T_world_obj, pb.T_world_obj)
    assert any(not np.allclose(pa.T_world_obj, pc.T_world_obj) for pa, pc in zip(a, c))


def test_packed_too_many_objects_is_a_scene_error(library):
    items = items_from_names(library, ["toy_block_large"] * 12)
    with pytest.raises(SceneError) as err:
        packed(items, (0.4, -0.1, 0.55, 0.1), np.random.default_rng(0), max_tries=50)
    assert "region" in err.value.fix


def test_packed_scene_settles_without_interpenetration(library):
    scene = parse_scene("robot: null\nplacement: {layout: packed, seed: 5, count: 10}\n")
    with World.from_scene(scene, library, settle_s=0.2) as w:
        before = ground_truth.object_poses(w)
        w.settle(1.0)
        after = ground_truth.object_poses(w)
    for name in before:
        # Placed apart and upright: nothing is pushed, so nothing moves.
        assert np.linalg.norm(after[name][:3, 3] - before[name][:3, 3]) < 0.003, name


def test_pile_settles_deterministically(library):
    names = ["toy_block", "apple", "can", "toy_block_large", "apple"]
    items = items_from_names(library, names, np.random.default_rng(0))
    a = pile(items, REGION, np.random.default_rng(3), TableSpec(), settle_s=2.0)
    b = pile(items, REGION, np.random.default_rng(3), TableSpec(), settle_s=2.0)
    assert len(a) >= 4  # at most one rolled off
    for pa, pb in zip(a, b):
        np.testing.assert_allclose(pa.T_world_obj, pb.T_world_obj, atol=1e-9)
    # Settled on the table, at rest: dropped again with zero velocity they stay put.
    for p in a:
        assert -0.01 < p.T_world_obj[2, 3] < 0.25
        # Nothing that rolled out of GIGA's workspace (the region grown by 8 cm) is kept.
        assert REGION[0] - 0.08 <= p.T_world_obj[0, 3] <= REGION[2] + 0.08
        assert REGION[1] - 0.08 <= p.T_world_obj[1, 3] <= REGION[3] + 0.08
    tilted = [abs(p.T_world_obj[2, 2]) < 0.99 for p in a]
    assert any(tilted) or len({round(p.T_world_obj[2, 3], 3) for p in a}) > 1  # a pile, not a packed row


def test_occluded_visible_fraction_in_band(library):
    cam = CameraSpec(look_at=(0.5, 0.0, 0.0))
    target, *others = items_from_names(library, ["apple", "can", "toy_block"], np.random.default_rng(0))
    layout = occluded(target, others, REGION, np.random.default_rng(4), cam, TableSpec())
    assert layout.target == "apple_0" and layout.occluder == "can_0"  # the tallest hides
    assert 0.3 <= layout.visible_fraction <= 0.8
    # Rebuilt at full resolution, ground truth agrees with the reported fraction.
    scene = parse_scene("robot: null\n")
    from saygrasp.sim.build import build_spec

    spec, _ = build_spec(scene, layout.placements, None)
    with World(spec, scene, library, layout.placements) as w:
        frac = ground_truth.visible_fraction(w, None, "apple_0")
        assert abs(frac - layout.visible_fraction) < 0.1
        # The occluder is nearer to the camera than the target.
        poses = ground_truth.object_poses(w)
        cam_xy = np.array(cam.position[:2])
        assert np.linalg.norm(poses["can_0"][:2, 3] - cam_xy) < np.linalg.norm(poses["apple_0"][:2, 3] - cam_xy)


def test_occluded_scene_rule(library):
    scene = parse_scene(
        """
robot: null
objects:
  - {name: apple, colour: red}
  - {name: can, colour: blue}
  - {name: toy_block, colour: green}
placement: {layout: occluded, seed: 2, target: apple}
"""
    )
    with World.from_scene(scene, library) as w:
        assert w.layout is not None and w.layout.target == "apple_0"
        frac = ground_truth.visible_fraction(w, None, "apple_0")
        assert 0.2 <= frac <= 0.9
        assert w.layout.visible_fraction == pytest.approx(frac)  # re-measured in the built world


def test_pile_scene_is_at_rest_in_the_world(library):
    scene = parse_scene("robot: null\nplacement: {layout: pile, seed: 1, count: 5}\n")
    with World.from_scene(scene, library) as w:
        before = ground_truth.object_poses(w)
        w.settle(1.0)
        after = ground_truth.object_poses(w)
    assert len(before) >= 4
    for name in before:
        assert np.linalg.norm(after[name][:3, 3] - before[name][:3, 3]) < 0.003, name
    assert sum(abs(T[2, 2]) < 0.95 for T in before.values()) >= 1  # random orientations survive settling


def test_rule_avoids_posed_objects(library):
    from saygrasp.sim.clutter import place_scene_objects

    scene = parse_scene(
        "robot: null\nobjects:\n  - {name: plate, instance: plate, position: [0.5, 0.0]}\n"
        "placement: {layout: packed, seed: 4, count: 6}\n"
    )
    placements, _ = place_scene_objects(scene, library)
    assert len(placements) == 7 and placements[0].instance == "plate"
    fps = [object_footprint(np.asarray(library.mesh(p.object_name).vertices), p.T_world_obj[:3, :3], p.T_world_obj[:3, 3]) for p in placements]
    for i in range(1, len(fps)):
        assert footprint_overlap(fps[0], fps[i]) < -0.009
