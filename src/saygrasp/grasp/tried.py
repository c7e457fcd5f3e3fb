"""What a failed grasp teaches: the fingers closed on nothing, or the object slipped out, with the hand at
that place on the object. The grasps of a new plan that take the object the same way are not tried again.

A grasp is kept in the object's frame (``T_obj_tcp``, from the pose estimated when it was chosen), so it is
recognised on the next view's pose even when the object moved. Two grasps take it the same way when their
TCPs are within ``SAME_PLACE`` of each other and their approach axes within ``SAME_TURN``, the closing axis
too up to its sign (a parallel gripper turned half a turn about its approach is the same grasp).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.errors import GraspError
from saygrasp.grasp.plan import GraspPlan

Array = NDArray[np.float64]
SAME_PLACE = 0.015  # m
SAME_TURN = np.deg2rad(30.0)


def in_object_frame(T_world_obj: Array, T_world_tcp: Array) -> Array:
    return np.linalg.inv(np.asarray(T_world_obj, float)) @ np.asarray(T_world_tcp, float)


def same_grasp(T_obj_a: Array, T_obj_b: Array) -> bool:
    """Whether two object-frame TCP poses take the object the same way."""
    if float(np.linalg.norm(T_obj_a[:3, 3] - T_obj_b[:3, 3])) > SAME_PLACE:
        return False
    cos = np.cos(SAME_TURN)
    return bool(T_obj_a[:3, 2] @ T_obj_b[:3, 2] >= cos and abs(T_obj_a[:3, 1] @ T_obj_b[:3, 1]) >= cos)


def without_failed(plan: GraspPlan, T_world_obj: Array, failed: Sequence[Array]) -> GraspPlan:
    """``plan`` less the candidates that take the object as one of the ``failed`` grasps did (object frame);
    ``GraspError`` when that leaves none."""
    if not failed:
        return plan
    kept = [g for g in plan.candidates
            if not any(same_grasp(in_object_frame(T_world_obj, g.T_world_tcp), f) for f in failed)]
    if not kept:
        raise GraspError(f"every grasp of the {plan.object_name.replace('_', ' ')} left takes it the way that "
                         f"just failed ({len(failed)} tried)", "move the object or give the camera another view")
    return replace(plan, candidates=kept)
