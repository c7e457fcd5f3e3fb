"""Grasps tried in physics before the arm moves: the robot's own hand, floating, against the object's
convex parts at its *estimated* pose on the table (``sim.grasp_trial``; the neighbours left out). The
first of the top candidates that lifts the object there goes first; when none does, the order stays.

Why: the grasp stage's contact check is geometric (pads against the visual mesh, a friction cone). On
low rounded objects it passes Panda grasps the physics does not hold: a generated superquadric
57 x 41 x 23 mm held when closed across its long side and slipped across its short side, both
passing the check (docs/grasping.md). The trial judges the grasp with the contact model of the
physics, the object's collision geometry, and nothing the simulator knows about the true scene.
"""

from __future__ import annotations

from dataclasses import replace

from saygrasp.app.config import PipelineConfig
from saygrasp.arms.registry import gripper_of
from saygrasp.grasp.plan import GraspPlan
from saygrasp.objects.library import ObjectLibrary
from saygrasp.perception.result import PerceptionResult
from saygrasp.sim.grasp_trial import GraspTrial
from saygrasp.sim.layout import Placement
from saygrasp.sim.scene import Scene, TableSpec

TARGET = "target"


def physics_ranked(grasps: GraspPlan, perception: PerceptionResult, library: ObjectLibrary, robot: str,
                   config: PipelineConfig) -> GraspPlan:
    """``grasps`` with the first of its top ``config.physics_trials`` candidates that the physics trial
    lifts put first."""
    pose, table, tried = perception.pose, perception.table, config.physics_trials
    if tried <= 0 or pose is None or table is None or pose.observed_mesh is not None or len(grasps.candidates) < 2:
        return grasps  # an object with no model has no collision geometry to try it on
    gripper, build = gripper_of(robot)
    scene = Scene(robot=None, objects=[], placement=None, table=TableSpec(height=table.height))
    trial = GraspTrial(scene, [Placement(TARGET, library.get(pose.object_name), pose.T_world_obj)], TARGET,
                       settle_s=0.05, gripper=gripper, build=build)
    for i, grasp in enumerate(grasps.candidates[:tried]):
        if trial.trial(grasp.T_world_tcp, grasp.opening).success:
            if i == 0:
                return grasps
            rest = grasps.candidates[:i] + grasps.candidates[i + 1:]
            return replace(grasps, candidates=[grasp, *rest])
    return grasps
