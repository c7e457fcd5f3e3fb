"""Perception on rendered scenes, scored against the simulator's ground truth (tests may read it)."""

from __future__ import annotations

import numpy as np
import pytest

from saygrasp.cli import main
from saygrasp.eval.perception_metrics import centre_error_cm, mask_iou, rotation_error_deg
from saygrasp.core.command import Command, NounPhrase, Relation, Selector
from saygrasp.perception import annotate, perceive, templates_for
from saygrasp.sim import ground_truth
from saygrasp.sim.scene_file import parse_scene
from saygrasp.sim.world import World

# Speaker's left = world -y (core/spatial.py): red apple is leftmost, then the can, then the green apple.
SCENE = """
robot: {name: panda}
objects:
  - {name: apple, instance: red_apple, colour: red, position: [0.50, -0.15]}
  - {name: apple, instance: green_apple, colour: green, position: [0.45, 0.12]}
  - {name: can, instance: can, colour: blue, position: [0.55, 0.0], yaw_deg: 30}
  - {name: toy_block_large, instance: big_block, colour: yellow, position: [0.62, -0.10], yaw_deg: 20}
  - {name: toy_block, instance: small_block, colour: red, position: [0.40, 0.02], yaw_deg: 40}
"""


@pytest.fixture(scope="module")
def view(library):
    with World.from_scene(parse_scene(SCENE), library, settle_s=0.3) as world:
        frame = world.render_rgbd()
        ids, id2 = ground_truth.segmentation(world)
        poses = ground_truth.object_poses(world)
        names = {k: ground_truth.library_name(world, k) for k in world.instance_names}
    return frame, ids, {v: k for k, v in id2.items()}, poses, names


def _np(name, colours=()):
    return NounPhrase(name, colours=colours, object_names=(name,), grounding_scores=(1.0,))


def _check(view, library, result, instance, max_cm=0.5, max_deg=5.0):
    frame, ids, label_of, poses, names = view
    assert result.status == "ok", result.reason
    gt_mask = ids == label_of[instance]
    assert mask_iou(result.target.mask, gt_mask) > 0.8
    tpl = templates_for(library)[names[instance]]
    entry = library.get(names[instance])
    T = poses[instance]
    assert centre_error_cm(result.pose.T_world_obj, T, tpl.box.center) < max_cm
    assert rotation_error_deg(result.pose.R, T[:3, :3], entry.symmetry, tpl.box.R, tpl.box.half_extents) < max_deg
    assert result.pose.fitness > 0.8


@pytest.mark.parametrize(
    "command,instance",
    [
        (Command("pick", _np("apple", ("red",))), "red_apple"),
        (Command("pick", _np("apple", ("green",))), "green_apple"),
        (Command("pick", _np("can")), "can"),
        (Command("pick", _np("toy_block_large")), "big_block"),
        (Command("pick", _np("apple"), relation=Relation("left_of", _np("can"))), "red_apple"),
        (Command("pick", _np("apple"), relation=Relation("right_of", _np("can"))), "green_apple"),
        (Command("pick", _np("apple"), selector=Selector("ordinal", index=2, direction="left")), "green_apple"),
        (Command("pick", _np("apple"), selector=Selector("superlative", superlative="leftmost")), "red_apple"),
    ],
)
def test_finds_the_meant_instance_and_its_pose(view, library, command, instance):
    _check(view, library, perceive(view[0], command, library), instance)


def test_table_scene_points_and_robot_excluded(view, library):
    r = perceive(view[0], Command("pick", _np("can")), library)
    assert abs(r.table.height) < 0.003 and r.table.normal[2] > 0.999
    assert len(r.scene_points_world) > 1000
    # No proposal sits on the robot's base (world origin); every object got one.
    assert all(np.linalg.norm(p.centroid_world[:2]) > 0.15 for p in r.proposals)
    assert len(r.proposals) >= 5
    assert r.timings["total"] > 0 and {"proposals", "matching", "pose"} <= set(r.timings)


def test_scores_cover_every_proposal_and_object(view, library):
    r = perceive(view[0], Command("pick", _np("can")), library)
    assert len(r.scores) == len(r.proposals) * len(templates_for(library))
    s = r.score(r.target_index, "can")
    assert 0.0 <= s.s_sem <= 1.0 and 0.0 <= s.r_vis <= 1.0 and s.total > 0.5


def test_annotated_picture(view, library):
    r = perceive(view[0], Command("pick", _np("apple", ("red",))), library)
    img = annotate(view[0], r)
    assert img.shape == view[0].rgb.shape and img.dtype == np.uint8
    red = (img[..., 0] > 200) & (img[..., 1] < 60) & (img[..., 2] < 60)
    assert red.sum() > 100  # the pose box
    assert (img != view[0].rgb).any(axis=2).mean() > 0.02


def test_cli_perceive_writes_picture_and_json(tmp_path):
    rc = main(["perceive", "tabletop_packed", "--say", "pick up the blue mug", "--out", str(tmp_path)])
    assert rc == 0  # docs/cli.md: perceive exits 0 when the object was found (1: not found)
    assert (tmp_path / "annotated.png").stat().st_size > 10000
    import json

    d = json.loads((tmp_path / "perception.json").read_text())
    assert d["status"] == "ok" and d["target_object"] == "mug" and d["proposals"], d["reason"]
    assert d["pose"] is not None
