"""Putting down what the session's gripper holds: "put it on the plate", "放在碗里".

The held object was picked in an earlier turn, so there is no pick to plan: the destination is
found in a fresh view (the held object's own points taken out), a place pose is chosen on the table
and the arm carries the object there from where it is now. Nothing here reads the simulator.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from saygrasp.app.pipeline import Pipeline
from saygrasp.core.camera import RGBDFrame
from saygrasp.core.command import Command, NounPhrase
from saygrasp.core.errors import SaygraspError
from saygrasp.grasp.placement import Footprint, PlaceReference, TableExtent, find_place_pose
from saygrasp.perception.pipeline import perceive
from saygrasp.robot.collision import PlanningScene
from saygrasp.robot.driver import RobotDriver
from saygrasp.robot.execution import execute_place
from saygrasp.robot.planning import MotionOptions, PickPlan, plan_place

PutStatus = Literal["success", "failed", "refused", "stopped"]


@dataclass(frozen=True)
class Held:
    """What the gripper holds since a pick: the plan it was picked with and its pose then (observed)."""

    object_name: str
    pick: PickPlan
    T_world_obj: NDArray[np.float64]
    R_world_obj: NDArray[np.float64]
    observed_mesh: Any = None  # the shape seen, for an object the library has no model of


@dataclass(frozen=True)
class PutDown:
    """How a put-down went: ``T_place`` is where it was (to be) set down, when one was found."""

    status: PutStatus
    reason: str
    T_place: NDArray[np.float64] | None = None


def put_down(command: Command, held: Held, frame: RGBDFrame, pipeline: Pipeline, driver: RobotDriver,
             timings: dict[str, float], progress: Callable[[str], None] | None = None) -> PutDown:
    """Carry ``held`` to ``command``'s destination (a place/give command about the held object).
    ``progress(stage)`` as each stage starts: perception, motion, execution."""
    say = progress or (lambda stage: None)
    destination = command.destination
    assert destination is not None
    library = pipeline.library
    noun = held.object_name.replace("_", " ")
    say("perception")
    t0 = time.perf_counter()
    frame = pipeline.self_filter.filter_frame(frame, driver.joint_positions(), driver.gripper_opening())
    look_for = destination.reference or NounPhrase(head=noun, object_names=(held.object_name,))
    perception = perceive(frame, Command(action="pick", target=look_for, text=command.text), library,
                          speaker=pipeline.config.speaker, templates=pipeline.templates)
    timings["perception"] = time.perf_counter() - t0
    if perception.table is None:
        return PutDown("failed", "I cannot see the table")
    references = []
    if destination.reference is not None:
        if perception.target is None:
            return PutDown("refused", f"I can't see the {destination.reference.head} to put it "
                                      f"{destination.kind.replace('_', ' ')}")
        references.append(PlaceReference.from_points(destination.reference.head, perception.target.points_world))
    # The held object rides lift_height above where it was picked: its own points are not obstacles.
    T_now = held.T_world_obj.copy()
    T_now[2, 3] += held.pick.lift_height
    mesh = library.shape_of(held)
    radius = float(np.linalg.norm(mesh.extents)) / 2 + 0.03
    points = np.asarray(perception.scene_points_world, dtype=float).reshape(-1, 3)
    if len(points):
        points = points[np.linalg.norm(points - T_now[:3, 3], axis=1) > radius]
    say("motion")
    t0 = time.perf_counter()
    try:
        scene = PlanningScene.from_observation(pipeline.robot.name, table_height=perception.table.height,
                                               scene_points_world=points, T_world_base=pipeline.T_world_base,
                                               target_mesh=mesh, T_world_target=T_now,
                                               target_parts=library.parts_of(held),
                                               robot_space=pipeline.self_filter.space_at(driver))
        footprint = Footprint.from_mesh(mesh, held.R_world_obj)
        T_place = find_place_pose(destination, footprint, points, TableExtent.from_plane(perception.table),
                                  references, pipeline.config.speaker)
        plan = plan_place(pipeline.robot, scene, held.pick, held.T_world_obj, T_place,
                          q_start=driver.joint_positions(),
                          options=MotionOptions(total_time_limit=pipeline.config.planning_time_s))
    except SaygraspError as err:
        timings["motion"] = time.perf_counter() - t0
        return PutDown("failed", err.problem)
    timings["motion"] = time.perf_counter() - t0
    say("execution")
    t0 = time.perf_counter()
    outcome = execute_place(driver, plan)
    timings["execution"] = time.perf_counter() - t0
    if outcome.stopped:
        return PutDown("stopped", outcome.reason, np.asarray(T_place))
    return PutDown("success" if outcome.success else "failed",
                   outcome.reason or ("placed" if outcome.success else "the put-down failed"), np.asarray(T_place))
