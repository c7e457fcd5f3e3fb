"""Grasps tried in physics at the estimated pose: the first of the top ones that lifts the object goes first."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from saygrasp.app.config import PipelineConfig
from saygrasp.app.grasp_trials import physics_ranked
from saygrasp.core.grasp import Grasp
from saygrasp.grasp.plan import GraspPlan


def _top_down(x: float, z: float, width: float) -> Grasp:
    T = np.eye(4)
    T[:3, :3] = np.diag([1.0, -1.0, -1.0])  # approach straight down, fingers closing along world y
    T[:3, 3] = [x, 0.0, z]
    return Grasp(T, opening=0.08, object_width=width, kind="top_down", score=1.0)


def test_a_grasp_that_closes_on_nothing_in_physics_gives_way_to_one_that_lifts(library):
    block = library.get("toy_block")  # a 5 cm cube, resting on the table at x = 0.5
    T = np.eye(4)
    T[:3, 3] = [0.5, 0.0, 0.0]
    seen = SimpleNamespace(pose=SimpleNamespace(object_name=block.name, T_world_obj=T, observed_mesh=None),
                           table=SimpleNamespace(height=0.0))
    beside, across = _top_down(0.58, 0.025, 0.05), _top_down(0.5, 0.025, 0.05)
    plan = GraspPlan(block.name, "full", [beside, across, _top_down(0.42, 0.025, 0.05)])
    ranked = physics_ranked(plan, seen, library, "panda", PipelineConfig(physics_trials=2))
    assert ranked.candidates[0] is across and ranked.candidates[1:] == [beside, plan.candidates[2]]
    # Off, or none of the tried ones lifts it: the order stays.
    assert physics_ranked(plan, seen, library, "panda", PipelineConfig()).candidates == plan.candidates
    assert physics_ranked(plan, seen, library, "panda", PipelineConfig(physics_trials=1)).candidates == plan.candidates
    # An object with no model has no collision geometry to try the grasps on.
    shape = SimpleNamespace(pose=SimpleNamespace(**{**vars(seen.pose), "observed_mesh": object()}), table=seen.table)
    assert physics_ranked(plan, shape, library, "panda", PipelineConfig(physics_trials=2)).candidates == plan.candidates
