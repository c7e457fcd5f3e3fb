"""Yaw of a nearly round object from its one feature: a mug's handle (perception/pose.py spin sweep).

Tests may read the simulator's ground truth; perception does not.
"""

from __future__ import annotations

import numpy as np
import pytest

from saygrasp.eval.perception_metrics import rotation_error_deg
from saygrasp.core.command import Command, NounPhrase
from saygrasp.perception import perceive, templates_for
from saygrasp.perception.pose import estimate_pose
from saygrasp.sim import ground_truth
from saygrasp.sim.scene_file import parse_scene
from saygrasp.sim.world import World

# The camera stands at (1.2, 0, 0.75) looking at (0.5, 0, 0); a mug's handle points along its
# model +x. Seen handles: beside the red and blue mugs, in front of the white one (the earlier
# six-yaw registration got these 66, 111 and 18 deg wrong). HIDDEN: straight behind the body.
SEEN = """
robot: {name: panda}
objects:
  - {name: mug, instance: red_mug, colour: red, position: [0.50, -0.20], yaw_deg: -100}
  - {name: mug, instance: white_mug, colour: white, position: [0.50, 0.0], yaw_deg: 0}
  - {name: mug, instance: blue_mug, colour: blue, position: [0.50, 0.20], yaw_deg: 100}
"""
HIDDEN = """
robot: {name: panda}
objects:
  - {name: mug, instance: white_mug, colour: white, position: [0.50, 0.0], yaw_deg: 180}
"""


def _render(library, scene: str):
    with World.from_scene(parse_scene(scene), library, settle_s=0.3) as world:
        return world.render_rgbd(), ground_truth.object_poses(world)


@pytest.fixture(scope="module")
def seen(library):
    return _render(library, SEEN)


@pytest.fixture(scope="module")
def hidden(library):
    return _render(library, HIDDEN)


def _mug(colour: str) -> Command:
    return Command("pick", NounPhrase("mug", colours=(colour,), object_names=("mug",), grounding_scores=(1.0,)))


def _yaw_error(T_est, T_true) -> float:
    return rotation_error_deg(T_est[:3, :3], T_true[:3, :3], "none")


def test_mug_template_has_one_spin_axis_and_its_feature_is_the_handle(library):
    bank = templates_for(library)
    (axis,) = bank["mug"].spin_axes  # upright and upside down share the line; lying on its side is not one
    assert abs(axis.direction[2]) > 0.99 and np.linalg.norm(axis.point[:2]) < 0.002
    r = np.linalg.norm(bank["mug"].points[axis.feature, :2], axis=1)
    assert 0.03 < axis.feature.mean() < 0.1 and np.all(r > 0.03) and np.median(r) > 0.045  # out on the handle
    for name in ("cup", "sponge", "toy_block", "banana", "book"):
        assert bank[name].spin_axes == (), name


@pytest.mark.parametrize("colour", ["red", "white", "blue"])
def test_seen_handle_pins_the_yaw(seen, library, colour):
    frame, poses = seen
    result = perceive(frame, _mug(colour), library)
    assert result.status == "ok" and result.target_object == "mug"
    assert _yaw_error(result.pose.T_world_obj, poses[f"{colour}_mug"]) < 3.0
    depth = np.where(frame.depth > 0, frame.depth, np.nan)
    est = estimate_pose(result.target, templates_for(library)["mug"], result.table, frame, depth, np.random.default_rng(0))
    assert est.yaw_spread_deg <= 30.0  # the view tells the yaw


def test_hidden_handle_leaves_an_arc_and_the_pose_takes_its_middle(hidden, library):
    frame, poses = hidden
    result = perceive(frame, _mug("white"), library)
    assert result.status == "ok" and result.target_object == "mug"
    depth = np.where(frame.depth > 0, frame.depth, np.nan)
    est = estimate_pose(result.target, templates_for(library)["mug"], result.table, frame, depth, np.random.default_rng(0))
    # Behind the body the handle may sit anywhere over tens of degrees: the view cannot tell,
    # and the estimate says so. The arc's middle is straight behind, as the truth is here.
    assert est.yaw_spread_deg >= 40.0
    assert _yaw_error(est.pose.T_world_obj, poses["white_mug"]) < 15.0
