"""The grasp stage and the motion planner agree (issue 21, section 3): a grasp is offered only if its
swept hand clears the planner's obstacle boxes by the planner's approach clearance."""

from __future__ import annotations

import numpy as np
import trimesh

from saygrasp.core.gripper import PANDA_HAND
from saygrasp.grasp.planner_boxes import PlannerBoxes, hand_boxes, hits_boxes
from saygrasp.grasp.plan import plan_grasps
from saygrasp.grasp.synthetic import object_pose, observed_points


def _random_pose(rng):
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, rng.uniform(-0.15, 0.15, 3)
    return T


def _brute_force(T, opening, boxes, n=24):
    """Whether any point of a dense grid over the hand's two boxes lies inside a grown obstacle box."""
    centres, halves = hand_boxes(PANDA_HAND, np.array([opening]), 0.1)
    grid = np.stack(np.meshgrid(*[np.linspace(-1, 1, n)] * 3, indexing="ij"), axis=-1).reshape(-1, 3)
    for c, h in zip(centres[0], halves[0]):
        P = (c + grid * h) @ T[:3, :3].T + T[:3, 3]
        inside = np.all(np.abs(P[:, None, :] - boxes.centres[None]) <= boxes.halves[None] + boxes.clearance, axis=2)
        if inside.any():
            return True
    return False


def test_the_separating_axis_test_agrees_with_a_dense_sampling_of_the_hand():
    rng = np.random.default_rng(1)
    boxes = PlannerBoxes(rng.uniform(-0.1, 0.1, (6, 3)), rng.uniform(0.005, 0.02, (6, 3)), 0.003)
    T = np.array([_random_pose(rng) for _ in range(150)])
    opening = rng.uniform(0.0, 0.08, 150)
    exact = hits_boxes(T, opening, PANDA_HAND, 0.1, boxes)
    sampled = np.array([_brute_force(T[i], opening[i], boxes) for i in range(150)])
    assert exact.any() and not exact.all()
    assert not (sampled & ~exact).any()  # a sampled hit is always found
    # A grid misses thin overlaps only: disagreements are rare.
    assert (exact & ~sampled).sum() <= 5


def test_a_grasp_whose_approach_crosses_a_planner_box_is_not_offered():
    can = trimesh.creation.cylinder(radius=0.03, height=0.12, sections=40)
    can.apply_translation([0, 0, 0.06])
    T = np.eye(4)
    T[:3, 3] = [0.5, 0.0, 0.0]
    pose = object_pose("can", can, T)
    seen = observed_points(can, T, np.random.default_rng(0))
    free = plan_grasps(pose, can, seen, 0.0, PANDA_HAND, rng=np.random.default_rng(0))
    top = [g for g in free.candidates if g.T_world_tcp[2, 2] < -0.9]
    assert top  # from above, without the box
    # A box (a shadow the camera could not see into) floating over the can, where no point was seen.
    lid = PlannerBoxes.of([(np.array([0.5, 0.0, 0.2]), np.array([0.05, 0.05, 0.01]))], 0.003)
    boxed = plan_grasps(pose, can, seen, 0.0, PANDA_HAND, rng=np.random.default_rng(0), planner_boxes=lid)
    assert boxed.candidates and not [g for g in boxed.candidates if g.T_world_tcp[2, 2] < -0.9]
    assert not hits_boxes(np.array([g.T_world_tcp for g in boxed.candidates]),
                          np.array([g.opening for g in boxed.candidates]), PANDA_HAND, 0.1, lid).any()
