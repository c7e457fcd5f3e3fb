"""A pose the view cannot tell from its half turn (perception/pose_symmetry.half_turn): a mug lying across the
camera's view shows both ends edge-on, so mouth and base look alike; the pose is one end, and the other is
reported with it (``ObjectPose.alternatives``). Objects that turn onto themselves get none.

Tests may read the simulator's ground truth; perception does not.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from saygrasp.core.command import Command, NounPhrase
from saygrasp.core.transforms import rotation_angle
from saygrasp.perception import perceive
from saygrasp.sim import ground_truth
from saygrasp.sim.scene_file import parse_scene
from saygrasp.sim.world import World

# Model axes to world: the body's axis (model z) along world -y, across the view of the camera at
# (1.2, 0, 0.75); the handle (model +x) up, then rolled about the body's axis by the test's angle.
ACROSS = np.column_stack([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])


def _lying(library, name: str, colour: str, roll_deg: float):
    R = Rotation.from_rotvec(np.deg2rad(roll_deg) * np.array([0.0, -1.0, 0.0])).as_matrix() @ ACROSS
    x, y, z, w = Rotation.from_matrix(R).as_quat()
    scene = f"""
robot: {{name: panda}}
objects:
  - {{name: {name}, instance: it, colour: {colour}, position: [0.50, 0.05, 0.045], quat_wxyz: [{w}, {x}, {y}, {z}]}}
"""
    with World.from_scene(parse_scene(scene), library, settle_s=0.5) as world:
        frame, truth = world.render_rgbd(), ground_truth.object_poses(world)["it"]
    command = Command("pick", NounPhrase(name, colours=(colour,), object_names=(name,), grounding_scores=(1.0,)))
    result = perceive(frame, command, library)
    assert result.status == "ok" and result.target_object == name
    return result.pose, truth


def _off(T, truth) -> tuple[float, float]:
    return float(np.linalg.norm(T[:3, 3] - truth[:3, 3])), float(np.degrees(rotation_angle(T[:3, :3], truth[:3, :3])))


@pytest.mark.parametrize("roll_deg", [0.0, 60.0])
def test_a_mug_lying_across_the_view_is_posed_at_one_end_or_the_other_and_the_right_one_is_among_them(library,
                                                                                                  roll_deg):
    pose, truth = _lying(library, "mug", "red", roll_deg)
    offs = [_off(p.T_world_obj, truth) for p in (pose, *pose.alternatives)]
    assert min(d for d, a in offs if a < 10.0) < 0.01, offs  # the true pose, to 1 cm and 10 deg, is one of them
    for other in pose.alternatives:  # and each alternative is the pose turned end to end
        assert rotation_angle(other.R, pose.R) > np.deg2rad(150)
        assert abs(np.dot(other.R[:, 2], pose.R[:, 2])) > 0.95  # along the same line, the other way


def test_a_can_lying_the_same_way_has_no_alternative_its_ends_look_alike(library):
    pose, truth = _lying(library, "can", "red", 0.0)
    assert pose.alternatives == ()
    assert _off(pose.T_world_obj, truth)[0] < 0.01
