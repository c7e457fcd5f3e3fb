"""A partly hidden box's yaw: the visible corner fits a quarter turn too; free space, and the
space the occluder fills, decide."""

from __future__ import annotations

import numpy as np
import pytest

from saygrasp.app.sim_run import load_world_scene
from saygrasp.eval.suites import _words, load_suite, wsgs_table_episodes
from saygrasp.language import parse
from saygrasp.perception import perceive
from saygrasp.robot.self_filter import RobotSelfFilter
from saygrasp.sim import ground_truth
from saygrasp.sim.world import World


@pytest.mark.parametrize("robot", ["panda", "ur5e"])
def test_sponge_behind_the_cereal_box_gets_its_yaw_right(library, robot):
    """wsgs_table sponge@3: 39 % visible; the pose used to come out a quarter turn off (RE 89.7 deg).

    Panda: the wrong yaw put surface where the camera sees through. UR5e: both yaws fit the
    seen sliver and free space; the wrong one reaches in under the cereal box's seen top."""
    suite, _ = load_suite("wsgs_table")
    spec = next(s for s in wsgs_table_episodes(suite, robot) if s.id == "sponge@3")
    scene = load_world_scene(spec.scene, library, robot)
    with World.from_scene(scene, library, seed=0) as world:
        text = spec.occluder_command.format(occluder=_words(world.instances[world.layout.occluder].entry.name))
        frame = world.render_rgbd()
        frame = RobotSelfFilter(world.robot.name, scene.robot.T_world_base).filter_frame(
            frame, world.arm_qpos(), world.robot.gripper.max_opening)
        result = perceive(frame, parse(text, library), library)
        truth = ground_truth.object_pose(world, spec.expected)
    assert result.status == "ok" and result.target_object == "sponge"
    R = truth[:3, :3].T @ result.pose.T_world_obj[:3, :3]
    half_turn = np.diag([-1.0, -1.0, 1.0])  # the sponge looks the same turned 180 deg about its vertical
    angle = min(np.degrees(np.arccos(np.clip((np.trace(M) - 1) / 2, -1, 1))) for M in (R, R @ half_turn))
    assert angle < 5.0
    assert np.linalg.norm(result.pose.T_world_obj[:3, 3] - truth[:3, 3]) < 0.005
