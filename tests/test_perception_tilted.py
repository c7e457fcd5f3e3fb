"""A tilted object (leaning on another, as in a pile) registers with the 6-DoF refinement, quick checks too.

The planar fit (resting pose x yaw) cannot tilt: verification of a can, a sponge or a bowl
lying against others scored 0.0-0.55, the proposal was not taken for the named object and
the command ended in "I don't see ...". Tests may read the simulator's ground truth.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from saygrasp.core.command import Command, NounPhrase
from saygrasp.perception import perceive, templates_for
from saygrasp.perception.pose import estimate_pose
from saygrasp.perception.pose_options import PoseOptions
from saygrasp.sim import ground_truth
from saygrasp.sim.scene_file import parse_scene
from saygrasp.sim.world import World

_H = np.radians(30.0) / 2  # dropped at 30 deg about y: its +x end lands on the block (settles ~39 deg)
SCENE = f"""
robot: {{name: panda}}
objects:
  - {{name: toy_block, instance: block, colour: red, position: [0.555, 0.0], yaw_deg: 0}}
  - {{name: sponge, instance: sponge, colour: yellow, position: [0.50, 0.0, 0.06], quat_wxyz: [{np.cos(_H)}, 0, {-np.sin(_H)}, 0]}}
"""


@pytest.fixture(scope="module")
def leaning(library):
    with World.from_scene(parse_scene(SCENE), library, settle_s=1.0) as world:
        frame, poses = world.render_rgbd(), ground_truth.object_poses(world)
    cmd = Command("pick", NounPhrase("sponge", colours=("yellow",), object_names=("sponge",), grounding_scores=(1.0,)))
    return frame, poses, perceive(frame, cmd, library)


def test_the_sponge_leans(leaning):
    _, poses, _ = leaning
    assert np.degrees(np.arccos(poses["sponge"][2, 2])) > 25.0  # the scene is what the test is about


def test_full_registration_tilts_the_model(leaning):
    _, _, result = leaning
    assert result.status == "ok" and result.target_object == "sponge"
    assert result.pose.fitness > 0.9
    # No model axis stands upright: the pose leans as the sponge does. (Which way is not asked:
    # from this camera the sponge shows mostly its end face, and a sponge turned a quarter about
    # its width explains the same points.)
    R = result.pose.T_world_obj[:3, :3]
    assert float(np.abs(R[2]).max()) < np.cos(np.radians(20.0))


def test_quick_verification_tilts_too(leaning, library):
    frame, _, result = leaning
    depth = np.where(frame.depth > 0, frame.depth, np.nan)
    tpl = templates_for(library)["sponge"]

    def scores(options: PoseOptions) -> list[float]:
        return [estimate_pose(result.target, tpl, result.table, frame, depth, np.random.default_rng(s), None, options).score
                for s in range(3)]

    quick = scores(PoseOptions().quick())
    planar = scores(replace(PoseOptions().quick(), refine_6d=False))
    assert min(quick) > 0.7 and max(planar) < 0.65, (quick, planar)
