"""Upside-down resting poses: a bowl or cup on its rim shows its closed bottom to the camera.

Registered with the upright pose only, an upside-down bowl was read as upright (its bottom
taken for the rim, fitness ~0.25) and the grasp closed on nothing (clutter_pile).
Tests may read the simulator's ground truth; perception does not.
"""

from __future__ import annotations

import numpy as np
import pytest

from saygrasp.core.command import Command, NounPhrase
from saygrasp.perception import perceive, templates_for
from saygrasp.perception.templates import PROFILE_TOL, top_profile
from saygrasp.sim import ground_truth
from saygrasp.sim.scene_file import parse_scene
from saygrasp.sim.world import World

UP, DOWN = "[1, 0, 0, 0]", "[0, 1, 0, 0]"  # quat_wxyz: as modelled / half a turn about x
SCENE = f"""
robot: {{name: panda}}
objects:
  - {{name: bowl, instance: red_bowl, colour: red, position: [0.45, -0.18], quat_wxyz: {DOWN}}}
  - {{name: bowl, instance: white_bowl, colour: white, position: [0.45, 0.02], quat_wxyz: {UP}}}
  - {{name: cup, instance: blue_cup, colour: blue, position: [0.60, -0.10], quat_wxyz: {DOWN}}}
  - {{name: mug, instance: green_mug, colour: green, position: [0.62, 0.15], quat_wxyz: {DOWN}}}
"""


@pytest.fixture(scope="module")
def scene(library):
    with World.from_scene(parse_scene(SCENE), library, settle_s=0.3) as world:
        return world.render_rgbd(), ground_truth.object_poses(world)


def _ups(bank, name: str) -> list[float]:
    """z of the model's own up axis in each resting pose (+1 upright, -1 upside down)."""
    return [float(r.T_rest_model[:3, :3][2, 2]) for r in bank[name].resting]


def test_open_objects_get_an_upside_down_pose_and_closed_ones_do_not(library):
    bank = templates_for(library)
    for name in ("bowl", "cup", "cup_large", "mug"):
        ups = _ups(bank, name)
        assert any(u > 0.99 for u in ups) and any(u < -0.99 for u in ups), (name, ups)
        flipped = next(r for r in bank[name].resting if r.T_rest_model[2, 2] < -0.99)
        upright = bank[name].resting[0]
        # Same height and footprint: the recognition prior sees them as one pose.
        assert abs(flipped.height - upright.height) < 0.006
        assert flipped.alike_probability == pytest.approx(upright.alike_probability)
        assert flipped.alike_probability == pytest.approx(flipped.probability + upright.probability)
    for name in ("can", "toy_block", "cereal_box", "sponge"):  # flipped, they look the same: one pose
        assert not any(u < -0.99 for u in _ups(bank, name)), name
    assert len(bank["mug"].spin_axes) == 1  # upright and upside down share the line


def test_top_profile_tells_an_open_top_from_a_closed_one(library):
    bank = templates_for(library)
    pts = bank["bowl"].points
    up = top_profile(pts)
    down = top_profile(pts * [1, -1, -1])  # half a turn about x
    assert up[0] < 0.3 and down[0] > 0.9  # middle: the bowl's floor vs its upturned bottom
    block = bank["toy_block"].points
    assert np.nanmax(np.abs(top_profile(block) - top_profile(block * [1, -1, -1]))) < PROFILE_TOL / 4


@pytest.mark.parametrize("instance,colour,noun", [("red_bowl", "red", "bowl"), ("white_bowl", "white", "bowl"),
                                                   ("blue_cup", "blue", "cup"), ("green_mug", "green", "mug")])
def test_registration_tells_upright_from_upside_down(scene, library, instance, colour, noun):
    frame, poses = scene
    cmd = Command("pick", NounPhrase(noun, colours=(colour,), object_names=(noun,), grounding_scores=(1.0,)))
    result = perceive(frame, cmd, library)
    assert result.status == "ok" and result.target_object == noun
    z_est, z_true = result.pose.T_world_obj[:3, 2], poses[instance][:3, 2]
    assert float(z_est @ z_true) > np.cos(np.radians(15)), (z_est, z_true)
    assert result.pose.fitness > 0.8
