"""Pushing one object out of the way when it cannot be picked up itself (a cereal box lying flat is wider
than the hand opens): slide it along the table with the closed fingers, clear of the place it took and of
everything else seen, saying so first; where there is no room for that, off half of its place.

Planned from the view the object was chosen in (its observed points, the rest of the scene, the table
outline; ``grasp/push.py`` chooses the push, ``robot/push.py`` plans and runs it). Nothing here reads the
simulator.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from saygrasp.app.actions import Action
from saygrasp.app.pipeline import Pipeline
from saygrasp.app.set_aside import SIDE_WORDS, Announce, Move, sides, words
from saygrasp.core.camera import RGBDFrame
from saygrasp.core.errors import SaygraspError
from saygrasp.core.push import Push
from saygrasp.grasp.placement import TableExtent, inside_convex
from saygrasp.grasp.push import footprint_outline, push_candidates
from saygrasp.perception.result import PerceptionResult
from saygrasp.robot.collision import PlanningScene
from saygrasp.robot.driver import RobotDriver
from saygrasp.robot.planning import MotionOptions
from saygrasp.robot.push import PushPlan, execute_push, plan_push

# Scene points this close to the object's (m) are its own, not something it could be pushed into.
OWN = 0.015
# Of its own length an object is pushed when there is no room to push it clear of its place (a cereal box
# lying flat in a heap, over what the request asks for: there is seldom room for all of its 27 cm).
PART_SHARE = 0.5


def push_aside(pipeline: Pipeline, driver: RobotDriver, perception: PerceptionResult, frame: RGBDFrame,
               move: Move, announce: Announce, keep_free: NDArray[np.float64] | None = None) -> Action:
    """Push ``move``'s object (seen in ``perception``, the view of ``frame``) clear of where it is, to end off
    the table points ``keep_free`` (world; the way a target will slide). The action: done, refused (nothing
    moved) or failed (the arm moved and the push did not go through)."""
    refuse = _refusal(move)
    if perception.table is None:
        return refuse("the table was not found in the view")
    points = perception.proposals[move.proposal_index].points_world
    others = seen_around(perception, points)  # as the plan sees it (run_push)
    table = TableExtent.from_plane(perception.table)
    pushes = push_candidates(points, others, table, pipeline.robot.gripper, pipeline.T_world_base[:2, 3], keep_free)
    if not pushes:  # no room to push it clear of its whole place: off part of it (what it hides or hems may show)
        pushes = push_candidates(points, others, table, pipeline.robot.gripper, pipeline.T_world_base[:2, 3],
                                 keep_free, share=PART_SHARE)
    if not pushes:
        return refuse(f"there is no room to push the {words(move.object_name)} clear of where it is")
    return run_push(pipeline, driver, perception, frame, move, pushes,
                    lambda side: f"the {words(move.object_name)} {move.reason.removeprefix('it ')}; I will push it {side} first",
                    announce)


def run_push(pipeline: Pipeline, driver: RobotDriver, perception: PerceptionResult, frame: RGBDFrame, move: Move,
             pushes: list[Push], saying: Callable[[str], str], announce: Announce, kind: str = "push",
             back: bool = False) -> Action:
    """Plan the first of ``pushes`` (best first) the arm can make within the planning time, say
    ``saying(side)`` (which way it goes, in the speaker's words) and run it. The action is of ``kind``;
    ``back``: the arm goes back to where it started after the push (out of the next view)."""
    refuse = _refusal(move, kind)
    table = perception.table
    assert table is not None
    points = perception.proposals[move.proposal_index].points_world
    scene_points = np.asarray(perception.scene_points_world, float).reshape(-1, 3)
    scene = PlanningScene.from_observation(
        pipeline.robot.name, table_height=table.height, scene_points_world=scene_points,
        target_points=own_column(points, scene_points),
        T_world_base=pipeline.T_world_base,
        camera_position=frame.T_world_cam[:3, 3] if pipeline.config.shadow_obstacles else None,
        robot_space=pipeline.self_filter.space_at(driver))
    plan, problems, start = None, [], time.perf_counter()
    # Best first, within the pipeline's planning time: most fail at once, on the way down beside the object.
    for push in pushes:
        if time.perf_counter() - start > pipeline.config.planning_time_s:
            break
        try:
            plan = plan_push(pipeline.robot, scene, push, driver.joint_positions(),
                             MotionOptions(total_time_limit=pipeline.config.planning_time_s), back=back)
            break
        except SaygraspError as err:
            problems.append(err.problem)
    if plan is None:
        return refuse(problems[0])
    side = SIDE_WORDS[_side(pipeline, plan)]
    announce(saying(side))
    outcome = execute_push(driver, plan, force=pipeline.robot.gripper.force_limit)
    where = tuple(round(float(v), 4) for v in plan.push.end_centre)
    return Action(kind, move.object_name, move.reason, "done" if outcome.success else "failed",
                  f"{'slid' if kind == 'slide' else 'pushed'} {side}" if outcome.success else outcome.reason, where=where,
                  hand_clear=not outcome.success and outcome.hand_clear)


def _refusal(move: Move, kind: str = "push") -> Callable[[str], Action]:
    return lambda why: Action(kind, move.object_name, move.reason, "refused", why)


def seen_around(perception: PerceptionResult, points: NDArray[np.float64]) -> NDArray[np.float64]:
    """The scene points seen besides the object of ``points`` and its ``own_column``: what pushing it must
    keep clear of."""
    scene_points = np.asarray(perception.scene_points_world, float).reshape(-1, 3)
    return without(scene_points, own_column(points, scene_points))


def own_column(points: NDArray[np.float64], scene_points: NDArray[np.float64]) -> NDArray[np.float64]:
    """The object's points and every scene point under its outline (grown by ``OWN``) no higher than its top:
    the lower part of a side face that the object's mask left out is its own, not an obstacle beside it
    (the hand comes down right there to push)."""
    if len(points) == 0 or len(scene_points) == 0:
        return points
    under = inside_convex(scene_points[:, :2], footprint_outline(points[:, :2]), -OWN) & (scene_points[:, 2] <= points[:, 2].max() + 0.005)
    return np.vstack([points, scene_points[under]])


def without(points: NDArray[np.float64], own: NDArray[np.float64], radius: float = OWN) -> NDArray[np.float64]:
    """``points`` minus those within ``radius`` of ``own``."""
    if len(points) == 0 or len(own) == 0:
        return points
    return points[~np.isfinite(cKDTree(own).query(points, distance_upper_bound=radius)[0])]


def _side(pipeline: Pipeline, plan: PushPlan) -> str:
    """Which way the push goes, in the speaker's words."""
    d = np.array([plan.push.direction[0], plan.push.direction[1], 0.0])
    return sides(pipeline.config.speaker, d, np.zeros(3))[0]
