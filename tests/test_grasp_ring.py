"""Grasps as general as the shapes (issue 21, section 3): a ring lying flat is pinched across its
tube, and the physics (the floating hand against the ring's convex pieces, as the simulator
collides it) lifts it; where a wide opening would meet the table or a neighbour, the hand opens
only as wide as the room allows."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from saygrasp.arms.registry import gripper_of
from saygrasp.core.gripper import PANDA_HAND, ROBOTIQ_2F85
from saygrasp.grasp.collision import check_candidates
from saygrasp.grasp.envelope import Envelope
from saygrasp.grasp.options import GraspOptions
from saygrasp.grasp.plan import plan_grasps
from saygrasp.grasp.synthetic import object_pose, observed_points, ring_pieces, standin_ring
from saygrasp.sim.grasp_trial import GraspTrial
from saygrasp.sim.layout import Placement
from saygrasp.sim.primitive_objects import entry_from_parts
from saygrasp.sim.scene import Scene

MAJOR, TUBE = 0.045, 0.015  # a 120 mm ring, its tube 30 mm thick: wider than any wall pinch (18 mm)


def _ring_plan(gripper, seed=0):
    T = np.eye(4)
    T[:3, 3] = [0.5, 0.0, 0.0]
    mesh = standin_ring(MAJOR, TUBE)
    pose = object_pose("ring", mesh, T)
    seen = observed_points(mesh, T, np.random.default_rng(seed), count=3000)
    return plan_grasps(pose, mesh, seen, 0.0, gripper, rng=np.random.default_rng(seed))


@pytest.mark.parametrize("gripper", [PANDA_HAND, ROBOTIQ_2F85], ids=lambda g: g.name)
def test_a_ring_lying_flat_is_pinched_across_its_tube_clear_of_the_table(gripper):
    plan = _ring_plan(gripper)
    best = plan.best
    T = best.T_world_tcp
    assert T[2, 2] < -0.9  # from above
    assert 2 * TUBE - 0.002 <= best.object_width <= 2 * TUBE + 0.005
    centre = T[:3, 3]
    assert abs(np.hypot(centre[0] - 0.5, centre[1]) - MAJOR) < 0.006  # on the tube, not across the hole
    opt = GraspOptions()
    env = Envelope.of(gripper, np.array([best.opening]), opt.pregrasp_distance, opt.wrist)
    assert env.lowest_point(T[None])[0] >= opt.table_clearance


@pytest.mark.slow
@pytest.mark.parametrize("robot", ["panda", "ur5e"])
def test_the_physics_lifts_the_ring_by_the_planned_grasp(tmp_path, robot):
    """Each arm's hand, floating, against the ring as convex pieces (as the simulator collides it)."""
    gripper, build = gripper_of(robot)
    entry = entry_from_parts(ring_pieces(standin_ring(MAJOR, TUBE)), tmp_path, "ring", mass=0.1)
    T = np.eye(4)
    T[:3, 3] = [0.5, 0.0, 0.0]
    trial = GraspTrial(Scene(robot=None, objects=[], placement=None), [Placement("ring", entry, T)], "ring",
                       gripper=gripper, build=build)
    plan = _ring_plan(gripper)
    results = [trial.trial(g.T_world_tcp, g.opening) for g in plan.candidates[:3]]
    assert results and sum(r.success for r in results) >= np.ceil(2 * len(results) / 3), results


def _block_beside_a_wall(gap: float):
    """A 40 mm block and, ``gap`` from its +y side, a wall of observed points lower than the palm."""
    block = trimesh.creation.box(extents=[0.04, 0.04, 0.04])
    points, idx = trimesh.sample.sample_surface_even(block, 1200, seed=0)
    wall = np.stack(np.meshgrid(np.linspace(-0.05, 0.05, 26), [0.02 + gap], np.linspace(-0.02, 0.03, 21)),
                    axis=-1).reshape(-1, 3)
    return points, block.face_normals[idx], wall


def test_the_hand_opens_only_as_wide_as_a_neighbour_leaves_room_for():
    points, normals, wall = _block_beside_a_wall(gap=0.026)
    T = np.eye(4)
    T[:3, :3] = np.diag([1.0, -1.0, -1.0])  # from above, closing along world y, toward the wall
    T[:3, 3] = [0.0, 0.0, 0.0]
    args = dict(width_margin=0.004, approach_clearance=0.012, table_clearance=0.003, obstacle_clearance=0.004,
                pregrasp=0.1)
    table = -0.02 - 0.05  # well below: only the wall is in the way
    wide = check_candidates(T[None], PANDA_HAND, points, normals, wall, table, tight_clearance=0.012, **args)
    assert wide.reason[0] == "hits_scene"  # 12 mm of room beside the block, 12 mm of finger: no
    tight = check_candidates(T[None], PANDA_HAND, points, normals, wall, table, **args)
    assert tight.reason[0] == ""
    assert tight.opening[0] == pytest.approx(0.04 + 2 * 0.006, abs=1e-3)
    far = check_candidates(T[None], PANDA_HAND, points, normals, wall[:0] + [0.0, 1.0, 0.0], table, **args)
    assert far.opening[0] == pytest.approx(0.04 + 2 * 0.012, abs=1e-3)  # with room, as wide as ever


def test_every_robot_names_its_gripper_and_an_unknown_one_is_refused():
    from saygrasp.arms.registry import ROBOT_NAMES
    from saygrasp.core.errors import MotionError

    assert {gripper_of(name)[0].name for name in ROBOT_NAMES} == {PANDA_HAND.name, ROBOTIQ_2F85.name}
    with pytest.raises(MotionError, match="unknown robot"):
        gripper_of("kuka")


def test_level_copies_close_level_at_the_same_centre_and_only_for_nearly_level_pairs():
    from saygrasp.grasp.antipodal import level_copies

    tilted = np.array([[np.cos(0.2), 0.0, np.sin(0.2)], [0.0, np.cos(0.5), np.sin(0.5)], [1.0, 0.0, 0.0]])
    centres = np.array([[0.1, 0.0, 0.01], [0.2, 0.0, 0.01], [0.3, 0.0, 0.01]])
    y, c = level_copies(tilted, centres, np.deg2rad(20.0))
    assert np.allclose(y, [[1.0, 0.0, 0.0]]) and np.allclose(c, centres[:1])  # 11 degrees: copied; 29, 0: not
