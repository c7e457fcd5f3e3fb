"""Place and give: where the destination is, and a pick whose grasp also suits the put-down.

Everything here plans; nothing moves. The spot and the way there are found *before* the
arm leaves, so that "no free space" or "can't reach it" leaves the arm where it is.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Callable, Sequence

import numpy as np
from scipy.spatial import cKDTree

from saygrasp.arms.models import RobotModel
from saygrasp.core.command import Destination, NounPhrase
from saygrasp.core.errors import MotionError, SaygraspError
from saygrasp.core.grasp import Grasp
from saygrasp.core.spatial import SpeakerFrame
from saygrasp.grasp.placement import (
    Footprint,
    PlaceReference,
    TableExtent,
    find_place_pose,
)
from saygrasp.objects.library import ObjectLibrary
from saygrasp.perception.result import PerceptionResult, Proposal
from saygrasp.robot.collision import PlanningScene
from saygrasp.robot.planning import PickPlan, PlacePlan, plan_place

# A grasp must suit both the pick and the put-down: this many picks are tried before giving up.
MAX_PLACE_TRIES = 4
# "In front of me" wants the far edge of the reach; if the wrist cannot get there with this
# grasp, the spot is looked for a little nearer the robot before giving up (m from the base).
FAR_REACHES = (0.78, 0.70, 0.62)


def plan_pick_and_place(
    pick: PickPlan,
    candidates: Sequence[Grasp],
    replan_pick: Callable[[Sequence[Grasp]], PickPlan],
    place: Callable[[PickPlan], PlacePlan],
) -> tuple[PickPlan, PlacePlan]:
    """The pick (``pick``, else a later candidate's, planned by ``replan_pick``) whose put-down
    ``place`` can plan. Raises ``MotionError`` with every failure, joined, when none can."""
    failures: list[str] = []
    while True:
        try:
            return pick, place(pick)
        except SaygraspError as err:
            failures.append(f"grasp {pick.grasp_index}: {err.problem}")
            remaining = candidates[pick.grasp_index + 1:]
            if (not remaining or len(failures) >= MAX_PLACE_TRIES or "can't see" in err.problem
                    or "no free" in err.problem):
                raise MotionError("; ".join(failures)) from None
            try:
                offset = pick.grasp_index + 1
                pick = replan_pick(remaining)
                pick = replace(pick, grasp_index=pick.grasp_index + offset)
            except SaygraspError as err2:
                raise MotionError("; ".join(failures + [err2.problem])) from None


def plan_put_down(
    robot: RobotModel,
    scene: PlanningScene,
    library: ObjectLibrary,
    speaker: SpeakerFrame,
    destination: Destination,
    perception: PerceptionResult,
    pick: PickPlan,
) -> PlacePlan:
    """Where the destination is (from what perception saw), and a collision-free way to put the object there."""
    pose = perception.pose
    assert pose is not None and perception.target is not None  # the pipeline plans a pick only on a posed target
    references = []
    for phrase in (destination.reference, destination.reference2):
        if phrase is None:
            continue
        proposal = find_reference(perception, phrase)
        if proposal is None:
            raise MotionError(f"I can't see the {phrase.head} to put it {destination.kind.replace('_', ' ')}",
                              "make sure the destination object is in the camera's view")
        references.append(PlaceReference.from_points(phrase.head, proposal.points_world))
    # The held object's own points would make its old spot look taken.
    points = np.asarray(perception.scene_points_world, dtype=float).reshape(-1, 3)
    target_points = perception.target.points_world
    if len(points) and len(target_points):
        far = cKDTree(target_points).query(points, distance_upper_bound=0.015)[0] == np.inf
        points = points[far]
    mesh = library.shape_of(pose)
    footprint, table = Footprint.from_mesh(mesh, pose.R), TableExtent.from_plane(perception.table)
    for reach in FAR_REACHES:
        T_place = find_place_pose(destination, footprint, points, table, references, speaker, reach=(0.30, reach))
        try:
            return plan_place(robot, scene, pick, pose.T_world_obj, T_place)
        except MotionError as err:
            if "out of reach" not in err.problem or reach == FAR_REACHES[-1]:
                raise
    raise AssertionError("unreachable")  # the loop returns or raises


def find_reference(perception: PerceptionResult, phrase: NounPhrase) -> Proposal | None:
    """The observed proposal (not the target) that best looks like one of ``phrase``'s objects."""
    wanted = set(phrase.object_names)
    best, best_p = None, 0.0
    for verdict in perception.verdicts:
        if verdict.proposal_index == perception.target_index or verdict.best_object not in wanted:
            continue
        if verdict.best_object_probability > best_p:
            best, best_p = perception.proposals[verdict.proposal_index], verdict.best_object_probability
    return best
