"""What to move next to get at the target (``app.clear_way``'s one choice), from how the last run was refused.

* The grasp stage refused because every grasp that fits the target would hit a neighbour, or the motion
  planner found the way in to every grasp in collision: the neighbour in the way of most of those grasps
  (of most that it alone blocks first: moving it frees them).
* Perception does not see the named object (mechanical search): of the objects large enough to hide it, the
  highest one lying against a glimpse of what may be it (``PerceptionResult.glimpses``), else the one taking
  most of the view (it may lie under or behind it); when none is recognised, the largest that is not (pushed
  only).
* Perception sees it but its pose does not explain its points: the highest object touching it.
* A neighbour chosen so could not be picked because it is hemmed in itself (``hemming``): what is in *its*
  way, so that moving that first frees it.

Everything is decided from what the camera saw (proposals, observed points); nothing reads the simulator.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from saygrasp.app.pipeline import Pipeline
from saygrasp.app.results import PipelineResult
from saygrasp.app.set_aside import Move, words
from saygrasp.core.command import Command
from saygrasp.grasp.blockers import BlockedGrasps, blocking_counts
from saygrasp.objects.library import ObjectLibrary
from saygrasp.perception.grounding import UNKNOWN
from saygrasp.perception.result import PerceptionResult

Tried = tuple[NDArray[np.float64], str, bool]  # (where, object name, whether it is where it was set aside)
# A proposal recognised with less than this probability is not known well enough to pick on purpose.
MIN_RECOGNISED = 0.3
# An object already moved (or that could not be) is not chosen again within this distance (m).
SAME_PLACE = 0.04
# An object set aside is not chosen again near where it was put (m), though it may look a little shifted
# there (a cup's visible side, seen from elsewhere, or one that rolled when it was let go).
MOVED_RADIUS = 0.12
# The clearance (m) a neighbour must keep from a candidate's hand to be out of the motion planner's way.
MOTION_CLEARANCE = 0.02
# Touching the target: within this distance of its points (m).
TOUCHING = 0.01


def hemming(pipeline: Pipeline, refused: PipelineResult, request: PipelineResult, tried: list[Tried]) -> Move | None:
    """The neighbour in the way of a neighbour's own pick (``refused``: it is hemmed in too), when the request's
    target is seen: moving it first may free the one in the target's way. Never the target itself."""
    perception = request.perception
    if perception is None or perception.target is None or perception.target_object is None:
        return None
    if blocked(refused) is None or refused.perception is None or refused.perception.target is None:
        return None
    target = perception.target_object
    move = next_move(refused, pipeline.library, pipeline, [*tried, (perception.target.centroid_world, target, False)])
    if move is None or move.object_name == target:  # a piece of the target split off looks like it
        return None
    keep_off = tuple(dict.fromkeys((*move.keep_off, target)))  # a fresh view that sees the target there moves nothing
    return replace(move, reason=f"{move.reason}, which is in the way of the {words(target)}", keep_off=keep_off)


def next_move(result: PipelineResult, library: ObjectLibrary, pipeline: Pipeline,
              tried: list[Tried]) -> Move | None:
    """What to set aside next, from how ``result`` was refused, or None (nothing would help)."""
    perception, command = result.perception, result.command
    if result.status != "failed" or perception is None or command is None:
        return None
    target = words(target_name(command, perception))
    others = neighbours(perception, library, tried)
    in_way = blocked(result)
    if in_way is not None:
        if not others:
            return None
        alone, total = blocking_counts(in_way, pipeline.robot.gripper,
                                       [perception.proposals[i].points_world for i in others])
        best = max(range(len(others)), key=lambda k: (alone[k], total[k]))
        if total[best] == 0:
            return None
        return _move(perception, others[best], f"is in the way of the {target}", command)
    if result.stage == "perception" and perception.status == "not_found":
        # A glimpse of what may be it is never moved (it may be it); the rest of it may lie under what lies
        # against that glimpse.
        hiders = [i for i in others if _may_hide(perception, i, library, command) and i not in perception.glimpses]
        over = [i for g in perception.glimpses for i in _touching(perception, hiders, g, plan=True)]
        if over:
            return _move(perception, _highest(perception, over), f"may lie on the {target}", command)
        if hiders:
            best = max(hiders, key=lambda i: perception.proposals[i].n_pixels)
            return _move(perception, best, f"may hide the {target}", command)
        # What recognition does not know well enough to pick may hide it too, and can still be pushed
        # (``clear_way`` only pushes a move of UNKNOWN): a cereal box seen edge-on past the pile's top.
        unknown = [i for i in unrecognised(perception, tried)
                   if _may_hide(perception, i, library, command) and i not in perception.glimpses]
        if unknown:
            best = max(unknown, key=lambda i: perception.proposals[i].n_pixels)
            return replace(_move(perception, best, f"may hide the {target}", command), object_name=UNKNOWN)
        return None
    if result.stage == "perception" and perception.target_index is not None:  # seen, but its pose is unclear
        touching = _touching(perception, others, perception.target_index)
        if touching:
            return _move(perception, _highest(perception, touching), f"lies against the {target}", command)
    return None


def _touching(perception: PerceptionResult, candidates: list[int], index: int, plan: bool = False) -> list[int]:
    """The candidates with a point within ``TOUCHING`` of proposal ``index``'s points (``plan``: seen from
    above, as what lies over the hidden part of a glimpse is, its side face higher up than the glimpse)."""
    axes = slice(0, 2) if plan else slice(0, 3)
    near = cKDTree(perception.proposals[index].points_world[:, axes])
    return [i for i in candidates if np.isfinite(
        near.query(perception.proposals[i].points_world[:, axes], distance_upper_bound=TOUCHING)[0]).any()]


def _highest(perception: PerceptionResult, candidates: list[int]) -> int:
    return max(candidates, key=lambda i: float(np.max(perception.proposals[i].points_world[:, 2])))


def unrecognised(perception: PerceptionResult, tried: list[Tried]) -> list[int]:
    """Proposals other than the target recognised as no library object well enough to pick, not tried already."""
    return [v.proposal_index for v in perception.verdicts
            if v.proposal_index != perception.target_index and len(perception.proposals[v.proposal_index].points_world)
            and (v.best_object == UNKNOWN or v.best_object_probability < MIN_RECOGNISED)
            and not any(_same(perception.proposals[v.proposal_index].centroid_world, UNKNOWN, t) for t in tried)]


def _same(centroid: NDArray[np.float64], name: str, tried: Tried) -> bool:
    """Whether a proposal is an object already tried (near where it was) or set aside (its kind, near the spot)."""
    where, moved_name, set_down = tried
    d = float(np.linalg.norm(centroid[:2] - where[:2]))
    return d < SAME_PLACE or (set_down and name == moved_name and d < MOVED_RADIUS)


def blocked(result: PipelineResult) -> BlockedGrasps | None:
    """The grasps neighbours are in the way of: those the grasp stage refused for it, or, when the motion
    planner found the hand's way in to every candidate in collision, the candidates (tested with a wider
    clearance: the planner's model of the hand and the wrist is larger than the grasp check's)."""
    if result.stage == "grasp" and result.blocked is not None and len(result.blocked):
        return result.blocked
    grasps = result.grasps
    if result.stage == "motion" and grasps is not None and grasps.candidates and "in collision" in result.reason:
        T = np.array([g.T_world_tcp for g in grasps.candidates])
        return BlockedGrasps(T, np.array([g.opening for g in grasps.candidates]),
                             grasps.candidates[0].pregrasp_distance, clearance=MOTION_CLEARANCE)
    return None


def neighbours(perception: PerceptionResult, library: ObjectLibrary, tried: list[Tried]) -> list[int]:
    """Proposals other than the target that are recognised as a library object and not tried already (nor
    recognised as the target's kind: a piece of the target split off by the segmentation looks like that)."""
    names = set(library.names()) - {perception.target_object}
    out = []
    for v in perception.verdicts:
        p = perception.proposals[v.proposal_index]
        if (v.proposal_index == perception.target_index or v.best_object not in names
                or v.best_object_probability < MIN_RECOGNISED or len(p.points_world) == 0):
            continue
        if any(_same(p.centroid_world, v.best_object, t) for t in tried):
            continue
        out.append(v.proposal_index)
    return out


def _may_hide(perception: PerceptionResult, index: int, library: ObjectLibrary, command: Command) -> bool:
    """Whether the proposal is large enough to hide one of the objects the command may mean: as wide
    across and half as high as the named object's smallest side."""
    P = perception.proposals[index].points_world
    table = perception.table.height if perception.table is not None else float(P[:, 2].min())
    width = float(np.max(np.ptp(P[:, :2], axis=0)))
    height = float(P[:, 2].max()) - table
    sides = [np.sort(library.mesh(n).extents)[0] for n in command.target.object_names if n in set(library.names())]
    if not sides:
        return False
    smallest = float(min(sides))
    return width >= smallest and height >= 0.5 * smallest


def _move(perception: PerceptionResult, index: int, why: str, command: Command) -> Move:
    verdict = next(v for v in perception.verdicts if v.proposal_index == index)
    # What a fresh view must not take the moved object for: the target, and what the request may mean by it
    # (not for "the blue thing": that may be anything).
    named = () if command.target.unlisted else command.target.object_names
    target_kinds = tuple(dict.fromkeys(n for n in (perception.target_object, *named) if n))
    return Move(index, verdict.best_object, perception.proposals[index].centroid_world, f"it {why}", target_kinds)


def target_name(command: Command, perception: PerceptionResult | None) -> str:
    if perception is not None and perception.target_object:
        return perception.target_object
    if command.target.unlisted:  # it may be any object, or one with no model: called as it was said
        return " ".join((*command.target.colours, command.target.head))
    names = command.target.object_names
    return names[0] if names else command.target.head
