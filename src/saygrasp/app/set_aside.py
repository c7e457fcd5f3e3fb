"""Setting one object aside: pick a neighbour that is in the way (or may hide the target) with the normal
machinery (its own perception, pose, grasps and motion plan, through ``Pipeline.run``) and put it down on
a free spot of the table away from the target, saying so before the arm moves.

Everything is planned before anything moves (the pick, and a put-down that suits that grasp); nothing
here reads the simulator: the place spot comes from the observed points of a fresh view.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from saygrasp.app.actions import Action, words
from saygrasp.app.pipeline import Pipeline
from saygrasp.app.place import plan_pick_and_place
from saygrasp.app.results import PipelineResult
from saygrasp.app.retry import failed_grasp_of
from saygrasp.core.camera import RGBDFrame
from saygrasp.core.command import Command, Destination, NounPhrase
from saygrasp.core.errors import MotionError, SaygraspError
from saygrasp.core.spatial import SpeakerFrame
from saygrasp.grasp.placement import (
    Footprint,
    PlaceReference,
    TableExtent,
    find_place_pose,
)
from saygrasp.robot.driver import RobotDriver
from saygrasp.robot.planning import (
    MotionOptions,
    PickPlan,
    PlacePlan,
    plan_pick,
    plan_place,
)

# The set-aside object goes at least this far (m) beyond the target's outline and its own footprint, so
# that it does not hem the target in again; the spot keeps the first clearance from everything else seen
# when the table has room, else the usual place clearance.
AWAY_GAP = 0.07
CLEARANCES = (0.04, 0.015)
REACH = (0.30, 0.72)
SIDE_WORDS = {"left_of": "to the left", "right_of": "to the right", "in_front_of": "toward you",
              "behind": "further back"}

Announce = Callable[[str], None]


@dataclass(frozen=True)
class Move:
    """A neighbour to set aside: its proposal in the view it was chosen from, what it looks like, why."""

    proposal_index: int
    object_name: str
    centroid: NDArray[np.float64]
    reason: str  # "it is in the way of the phone", "it may hide the toy figure"
    keep_off: tuple[str, ...] = ()  # the request's target kinds: a fresh view that sees one there moves nothing


def pinned_command(move: Move, library_names: list[str]) -> Command:
    """"pick up the marker" meaning the object seen at ``move.centroid``, as whatever library object a fresh
    view takes it for (a marker may now look like a bottle; two markers are no question)."""
    noun = words(move.object_name)
    names = tuple(dict.fromkeys((move.object_name, *library_names)))
    at = tuple(float(c) for c in move.centroid[:3])
    target = NounPhrase(head=noun, object_names=names, grounding_scores=(1.0,) * len(names), words=noun, at=at)
    return Command(action="pick", target=target, text=f"pick up the {noun}")


def set_aside(pipeline: Pipeline, driver: RobotDriver, frame: RGBDFrame, move: Move,
              away_from: NDArray[np.float64], announce: Announce, keep_free: NDArray[np.float64] | None = None,
              refusals: list[PipelineResult] | None = None) -> Action:
    """Pick ``move``'s object and put it down away from the points ``away_from`` (the target's, or where it
    may be hidden), and off the points ``keep_free`` (the way the target will slide). Returns the action:
    done, refused (nothing moved) or failed (the arm moved). When its own pick was refused, that run goes to
    ``refusals`` (what is in *its* way)."""
    command = pinned_command(move, pipeline.library.names())
    sub = pipeline.run(frame, driver, text=command.text, command=command, confirm=lambda result: "set aside first")
    if sub.status != "planned" or sub.perception is None or sub.perception.target is None:
        if refusals is not None:
            refusals.append(sub)
        return Action("set_aside", move.object_name, move.reason, "refused", sub.reason)
    seen_as = sub.perception.target_object or move.object_name  # what this view takes it for
    if seen_as in move.keep_off:
        return Action("set_aside", move.object_name, move.reason, "refused",
                      f"what I see where the {words(move.object_name)} was looks like the {words(seen_as)} asked for")
    noun = words(seen_as)
    try:
        side, pick, place = plan_aside(pipeline, sub, frame, driver, away_from, keep_free)
    except SaygraspError as err:
        return Action("set_aside", move.object_name, move.reason, "refused", err.problem)
    announce(f"the {noun} {move.reason.removeprefix('it ')}; I will move it {SIDE_WORDS[side]} first")
    sub.plan, sub.place_plan = pick, place
    done = pipeline.execute(sub, driver)
    spot = tuple(round(float(v), 4) for v in place.T_world_obj_place[:3, 3])
    return Action("set_aside", move.object_name, move.reason, "done" if done.ok else "failed",
                  f"put down {SIDE_WORDS[side]}" if done.ok else done.reason, where=spot,
                  hand_clear=not done.ok and failed_grasp_of(done) is not None)


def sides(speaker: SpeakerFrame, position: NDArray[np.float64], away: NDArray[np.float64]) -> list[str]:
    """The four sides of ``away`` in the speaker's words, the one ``position`` already lies on first."""
    d = np.asarray(position, float)[None] - np.asarray(away, float)[None]
    left, front = float(speaker.leftness(d)[0]), float(speaker.frontness(d)[0])
    score = {"left_of": left, "right_of": -left, "in_front_of": front, "behind": -front}
    return sorted(score, key=lambda k: -score[k])


def plan_aside(pipeline: Pipeline, sub: PipelineResult, frame: RGBDFrame, driver: RobotDriver,
               away_from: NDArray[np.float64], keep_free: NDArray[np.float64] | None = None
               ) -> tuple[str, PickPlan, PlacePlan]:
    """(side, pick, put-down): a pick of ``sub``'s object whose grasp also suits a put-down on a free spot
    beside ``away_from``, the side it lies on tried first. ``MotionError`` when none can be planned."""
    perception = sub.perception
    assert perception is not None and perception.pose is not None and perception.table is not None
    assert perception.target is not None and sub.plan is not None and sub.grasps is not None
    pose, config = perception.pose, pipeline.config
    scene = pipeline.planning_scene(perception, frame, driver)
    options = MotionOptions(total_time_limit=config.planning_time_s)
    # The held object's own points would make its old spot look taken.
    points = np.asarray(perception.scene_points_world, dtype=float).reshape(-1, 3)
    if len(points) and len(perception.target.points_world):
        points = points[cKDTree(perception.target.points_world).query(points, distance_upper_bound=0.015)[0] == np.inf]
    if keep_free is not None and len(keep_free):  # kept free as if something stood there
        points = np.vstack([points, np.asarray(keep_free, float).reshape(-1, 3)])
    reference = PlaceReference.from_points("target", away_from)
    footprint = Footprint.from_mesh(pipeline.library.shape_of(pose), pose.R)
    table = TableExtent.from_plane(perception.table)
    order = sides(config.speaker, pose.t, reference.center)
    chosen: list[str] = []

    def place(pick: PickPlan) -> PlacePlan:
        problems = []
        for side in order:
            for clearance in CLEARANCES:
                try:
                    T_place = find_place_pose(Destination(kind=side, reference=NounPhrase(head="target")), footprint,
                                              points, table, [reference], config.speaker, gap=AWAY_GAP,
                                              clearance=clearance, reach=REACH)
                    plan = plan_place(pipeline.robot, scene, pick, pose.T_world_obj, T_place, options=options)
                except SaygraspError as err:
                    problems.append(err.problem)
                    continue
                chosen.append(side)
                return plan
        raise MotionError(f"no free spot to set it aside that the arm can reach ({problems[0]})",
                          "clear some space on the table")

    def replan(remaining: list) -> PickPlan:
        return plan_pick(pipeline.robot, scene, remaining, driver.joint_positions(), options=options,
                         start_gap=driver.gripper_opening())

    pick, put = plan_pick_and_place(sub.plan, sub.grasps.candidates, replan_pick=replan, place=place)
    return chosen[-1], pick, put
