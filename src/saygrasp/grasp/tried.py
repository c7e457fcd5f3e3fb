"""What a failed grasp teaches: the fingers closed on nothing, or the object slipped out, with the hand at
that place on the object. The grasps of a new plan that take the object the same way are not tried again.

A grasp is kept in the object's frame (``T_obj_tcp``, from the pose estimated when it was chosen), so it is
recognised on the next view's pose even when the object moved. Two grasps take it the same way when their
TCPs are within ``SAME_PLACE`` of each other and their approach axes within ``SAME_TURN``, the closing axis
too up to its sign (a parallel gripper turned half a turn about its approach is the same grasp).

When the object is seen again moved along the failed grasp's approach (by ``PUSHED_AWAY`` or more), the hand
pushed it away as it came in (a mug on its side rolls): grasps coming in from that side, their approach
within ``SAME_SIDE`` of it in the world, would push it again and are not tried either. Where it was is its
box centre, which does not depend on which end the pose put the model's origin at.

Where the view could not tell the pose from another (``ObjectPose.alternatives``: a mug lying across the
view, turned end to end), a failed grasp also speaks against the pose it was chosen under: the next plan is
made under the pose least like it (``untried_pose``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.errors import GraspError
from saygrasp.core.grasp import Grasp
from saygrasp.core.pose import ObjectPose
from saygrasp.core.transforms import rotation_angle
from saygrasp.grasp.plan import GraspPlan

Array = NDArray[np.float64]
SAME_PLACE = 0.015  # m
SAME_TURN = np.deg2rad(30.0)
PUSHED_AWAY = 0.01  # m
SAME_SIDE = np.deg2rad(45.0)


@dataclass(frozen=True)
class FailedGrasp:
    """A grasp of the object that failed: in the object's frame, and where the object was then (world)."""

    T_obj_tcp: Array
    approach: Array  # (3,) the hand's approach direction, world
    position: Array  # (3,) the object's estimated centre when it was chosen, world
    R_world_obj: Array  # (3, 3) the estimated orientation it was chosen under

    @classmethod
    def of(cls, T_world_obj: Array, T_world_tcp: Array, centre: Array | None = None) -> FailedGrasp:
        """The grasp ``T_world_tcp`` chosen under the pose ``T_world_obj``; ``centre`` the object's box centre
        then (default the pose's origin)."""
        T_world_obj, T_world_tcp = np.asarray(T_world_obj, float), np.asarray(T_world_tcp, float)
        at = T_world_obj[:3, 3] if centre is None else np.asarray(centre, float)
        return cls(in_object_frame(T_world_obj, T_world_tcp), T_world_tcp[:3, 2].copy(), at.copy(),
                   T_world_obj[:3, :3].copy())

    def pushed_away(self, centre: Array) -> bool:
        """Whether the object, its centre now at ``centre``, moved along this grasp's approach: the hand pushed it."""
        return float((np.asarray(centre, float)[:3] - self.position) @ self.approach) >= PUSHED_AWAY


def in_object_frame(T_world_obj: Array, T_world_tcp: Array) -> Array:
    return np.linalg.inv(np.asarray(T_world_obj, float)) @ np.asarray(T_world_tcp, float)


def same_grasp(T_obj_a: Array, T_obj_b: Array) -> bool:
    """Whether two object-frame TCP poses take the object the same way."""
    if float(np.linalg.norm(T_obj_a[:3, 3] - T_obj_b[:3, 3])) > SAME_PLACE:
        return False
    cos = np.cos(SAME_TURN)
    return bool(T_obj_a[:3, 2] @ T_obj_b[:3, 2] >= cos and abs(T_obj_a[:3, 1] @ T_obj_b[:3, 1]) >= cos)


def untried_pose(pose: ObjectPose, failed: Sequence[FailedGrasp]) -> ObjectPose:
    """The pose to plan the next grasp under: of ``pose`` and its alternatives, the one turned furthest from
    every pose a failed grasp was chosen under (the others in its ``alternatives``); ``pose`` itself when
    there are no alternatives or no failures."""
    if not failed or not pose.alternatives:
        return pose
    options = (pose, *pose.alternatives)
    untried = max(options, key=lambda p: min(rotation_angle(p.R, f.R_world_obj) for f in failed))
    if untried is pose:
        return pose
    return replace(untried, alternatives=tuple(p for p in options if p is not untried))


def without_failed(plan: GraspPlan, T_world_obj: Array, failed: Sequence[FailedGrasp],
                   centre: Array | None = None) -> GraspPlan:
    """``plan`` less the candidates that take the object as one of the ``failed`` grasps did (object frame), and
    those coming in from the side of one that pushed it away (``centre``: the object's box centre now, default
    the pose's origin); ``GraspError`` when that leaves none."""
    if not failed:
        return plan
    at = np.asarray(T_world_obj, float)[:3, 3] if centre is None else np.asarray(centre, float)
    pushers = [f.approach for f in failed if f.pushed_away(at)]
    cos = np.cos(SAME_SIDE)

    def tried(g: Grasp) -> bool:
        T_obj_tcp = in_object_frame(T_world_obj, g.T_world_tcp)
        return (any(same_grasp(T_obj_tcp, f.T_obj_tcp) for f in failed)
                or any(float(g.approach @ a) >= cos for a in pushers))

    kept = [g for g in plan.candidates if not tried(g)]
    if not kept:
        raise GraspError(f"every grasp of the {plan.object_name.replace('_', ' ')} left takes it the way that "
                         f"just failed, or from the side it was pushed away from ({len(failed)} tried)",
                         "move the object or give the camera another view")
    return replace(plan, candidates=kept)
