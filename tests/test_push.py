"""Pushing what cannot be picked (grasp/push.py chooses the push, robot/push.py plans and runs it,
app/push_aside.py does one): where the pushes go and what stops them, and one push in the simulator."""

from __future__ import annotations

import numpy as np
import pytest

from saygrasp.app.config import PipelineConfig
from saygrasp.app.pipeline import Pipeline
from saygrasp.app.push_aside import push_aside
from saygrasp.app.set_aside import Move
from saygrasp.core.gripper import PANDA_HAND
from saygrasp.grasp.placement import TableExtent
from saygrasp.grasp.push import CLEARANCE, PAST, push_candidates, push_height
from saygrasp.objects.library import ObjectLibrary
from saygrasp.robot.drivers.sim import SimDriver
from saygrasp.sim import ground_truth as gt
from saygrasp.sim.scene import Scene
from saygrasp.sim.world import World

TABLE = TableExtent(0.0, (-0.2, 0.9), (-0.6, 0.6), np.array([[-0.2, -0.6], [0.9, -0.6], [0.9, 0.6], [-0.2, 0.6]]))


def _box(centre, size, step: float = 0.005) -> np.ndarray:
    """Points on the top and sides of a box standing on the table (world, m)."""
    (cx, cy), (sx, sy, sz) = centre, size
    xs, ys = np.arange(-sx / 2, sx / 2 + 1e-9, step), np.arange(-sy / 2, sy / 2 + 1e-9, step)
    X, Y = np.meshgrid(xs, ys)
    top = np.column_stack([X.ravel() + cx, Y.ravel() + cy, np.full(X.size, sz)])
    zs = np.arange(step, sz, step)
    sides = [np.column_stack([np.full(len(zs), cx + dx), np.full(len(zs), cy + dy), zs])
             for dx in (-sx / 2, sx / 2) for dy in ys[::4]]
    return np.vstack([top, *sides])


def _directions(pushes) -> set[int]:
    return {int(round(np.degrees(np.arctan2(p.direction[1], p.direction[0])))) % 360 for p in pushes}


def test_a_box_alone_can_be_pushed_its_own_length_from_behind_it_best_through_its_middle():
    box = _box((0.5, 0.0), (0.19, 0.27, 0.07))
    pushes = push_candidates(box, np.zeros((0, 3)), TABLE, PANDA_HAND)
    assert pushes
    for p in pushes:
        d = np.array([*p.direction, 0.0])
        along = (box - p.start) @ d
        assert along.min() > PANDA_HAND.palm_half_extents[0]  # the hand starts behind it, clear of it
        length = np.ptp(box[:, :2] @ p.direction)
        # the fingers' front travels the gap to the box, then the box's length and a little more
        assert p.travel == pytest.approx(along.min() - PANDA_HAND.finger_width / 2 + length + PAST, abs=1e-6)
        off = box[:, :2].mean(axis=0) - p.start[:2]
        width = np.ptp(box[:, :2] @ np.array([-p.direction[1], p.direction[0]]))
        sideways = abs(p.direction[0] * off[1] - p.direction[1] * off[0])
        assert sideways < (0.01 if p is pushes[0] else 0.25 * width + 0.01)  # the best through its middle  # through its middle
        assert 0.0 < p.start[2] - PANDA_HAND.pad_depth / 2 < 0.07  # fingertips off the table, below its top


def test_neighbours_on_three_sides_leave_only_the_open_side():
    box = _box((0.5, 0.0), (0.10, 0.10, 0.06))
    walls = np.vstack([_box((0.5, 0.12), (0.4, 0.04, 0.06)), _box((0.5, -0.12), (0.4, 0.04, 0.06)),
                       _box((0.62, 0.0), (0.04, 0.28, 0.06))])
    pushes = push_candidates(box, walls, TABLE, PANDA_HAND)
    assert pushes and _directions(pushes) <= {180}  # toward the robot, the one way out
    for p in pushes:
        assert p.room >= CLEARANCE


def test_what_lies_on_it_does_not_stop_a_push_but_a_neighbour_just_ahead_does():
    box = _box((0.45, 0.0), (0.19, 0.27, 0.07))
    on_top = _box((0.45, 0.0), (0.05, 0.05, 0.12))  # on the box, inside its outline
    ahead = _box((0.45 + 0.095 + 0.01 + 0.02, 0.0), (0.04, 0.04, 0.05))  # 1 cm beyond its +x side
    alone = _directions(push_candidates(box, np.zeros((0, 3)), TABLE, PANDA_HAND))
    assert _directions(push_candidates(box, on_top, TABLE, PANDA_HAND)) == alone
    blocked = _directions(push_candidates(box, ahead, TABLE, PANDA_HAND))
    assert 0 in alone and 0 not in blocked


def test_a_push_that_would_leave_it_out_of_reach_or_off_the_table_is_not_offered():
    box = _box((0.62, 0.0), (0.10, 0.10, 0.06))
    assert 0 not in _directions(push_candidates(box, np.zeros((0, 3)), TABLE, PANDA_HAND))  # beyond 0.72 m
    small = TableExtent(0.0, (0.3, 0.7), (-0.2, 0.2), np.array([[0.3, -0.2], [0.7, -0.2], [0.7, 0.2], [0.3, 0.2]]))
    assert push_candidates(_box((0.5, 0.0), (0.19, 0.27, 0.07)), np.zeros((0, 3)), small, PANDA_HAND) == []


def test_something_too_flat_for_the_fingertips_is_not_pushed():
    phone = _box((0.5, 0.0), (0.071, 0.147, 0.008))
    assert push_height(phone, 0.0, PANDA_HAND) is None
    assert push_candidates(phone, np.zeros((0, 3)), TABLE, PANDA_HAND) == []


def test_with_no_room_to_push_it_clear_of_its_place_it_can_be_pushed_off_half_of_it():
    box = _box((0.5, 0.0), (0.10, 0.10, 0.06))
    walls = np.vstack([_box((0.5, 0.12), (0.4, 0.04, 0.06)), _box((0.5, -0.12), (0.4, 0.04, 0.06)),
                       _box((0.62, 0.0), (0.04, 0.28, 0.06)),
                       _box((0.32, 0.0), (0.04, 0.28, 0.06))])  # 11 cm of room toward the robot
    assert push_candidates(box, walls, TABLE, PANDA_HAND) == []  # its own length and 3 cm: 13 cm
    half = push_candidates(box, walls, TABLE, PANDA_HAND, share=0.5)
    assert half and _directions(half) <= {180}
    for p in half:
        assert p.end_centre[0] == pytest.approx(0.5 - 0.05 - PAST, abs=0.006)  # half its length and 3 cm


def test_a_push_kept_off_a_way_goes_on_until_the_object_is_clear_of_it_or_is_not_offered():
    apple = _box((0.45, -0.2), (0.07, 0.07, 0.07))
    free = push_candidates(apple, np.zeros((0, 3)), TABLE, PANDA_HAND)
    # A way 0.1 m wide along x through where the apple would end pushed its own length toward -y or +y.
    xs, ys = np.meshgrid(np.arange(0.3, 0.6, 0.01), np.arange(-0.35, -0.05, 0.01))
    way = np.column_stack([xs.ravel(), ys.ravel(), np.full(xs.size, 0.02)])
    kept = push_candidates(apple, np.zeros((0, 3)), TABLE, PANDA_HAND, keep_free=way)
    assert kept and len(kept) < len(free)
    for p in kept:
        moved = apple[:, :2] + (p.end_centre[:2] - 0.5 * (apple[:, :2].min(axis=0) + apple[:, :2].max(axis=0)))
        gap = np.min(np.linalg.norm(moved[:, None] - way[None, :, :2], axis=2))
        assert gap >= CLEARANCE - 1e-6  # it ends clear of the way
    assert max(p.travel for p in kept) > max(p.travel for p in free)  # pushed on further than its own length
    gx, gy = np.meshgrid(np.arange(-0.2, 0.9, 0.01), np.arange(-0.6, 0.6, 0.01))
    everywhere = np.column_stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)])
    assert push_candidates(apple, np.zeros((0, 3)), TABLE, PANDA_HAND, keep_free=everywhere) == []


@pytest.mark.slow
def test_a_flat_cereal_box_is_pushed_where_the_plan_said_and_the_arm_ends_clear_of_it():
    library = ObjectLibrary.builtin()
    scene = Scene.model_validate({"robot": {"name": "panda"}, "objects": [
        {"name": "cereal_box", "colour": "yellow", "position": [0.5, 0.0], "quat_wxyz": [0.7071068, 0.7071068, 0, 0]}]})
    world = World.from_scene(scene, library, seed=0)
    try:
        cam = world.camera_names[0]
        frame = world.render_rgbd(cam)
        pipeline = Pipeline(library, world.robot, PipelineConfig(), T_world_base=world.scene.robot.T_world_base)
        driver = SimDriver(world)
        refused = pipeline.run(frame, driver, text="pick up the cereal box")  # it lies flat: too wide to pick
        assert refused.status == "failed" and refused.stage == "grasp", refused.reason
        perception = refused.perception
        index = perception.target_index
        before = gt.object_poses(world)["cereal_box_0"]
        said: list[str] = []
        move = Move(index, "cereal_box", perception.proposals[index].centroid_world, "it is in the way of the cup")
        action = push_aside(pipeline, driver, perception, frame, move, said.append)
        assert action.kind == "push" and action.status == "done", action.detail
        assert said and said[0].startswith("the cereal box is in the way of the cup; I will push it ")
        after = gt.object_poses(world)["cereal_box_0"]
        moved = after[:2, 3] - before[:2, 3]
        planned = np.asarray(action.where)[:2] - perception.proposals[index].centroid_world[:2]
        assert np.linalg.norm(moved) > 0.15  # it slid off its place ...
        assert np.linalg.norm(moved - planned) < 0.06  # ... about where the push was meant to leave it
        assert abs(after[2, 3] - before[2, 3]) < 0.01  # still lying flat on the table
    finally:
        world.close()
