"""Get the one that was asked for: when the target cannot be grasped because of what is around it, move
those objects aside first, look again, and try the target again.

The planner is a short loop over one choice (``next_move.py``: what to move, from how the last run was
refused: a neighbour in the way of the target's grasps, one that may hide it, one lying against it, or
what hems in a neighbour that could not be picked), plus the target itself when it lies flat (lower than
it is wide, its thickness fits the hand) and no grasp from above fits it with nothing in the way (a book
wider than the hand opens; a phone whose top grasps all touch the table): it is slid over a seen edge of
the table (``slide_to_edge.py``; what stands in the slide's way is set aside or pushed first, and where
no slide can start the target is pushed to where one can) and taken there.

Each set-aside is a normal pick (``set_aside.py``: its own perception, pose, grasps, motion plan) and a
put-down beside the target, further away, said aloud before the arm moves. An object that cannot be picked
itself (a cereal box lying flat) is pushed clear of its place instead (``push_aside.py``). After each, a fresh view
(``look``) and the request again. At most ``PipelineConfig.max_moves`` set-asides per request (and as
many that were refused before anything moved: a neighbour that cannot be picked itself); with
``move_others`` off, or without a camera to look again with, the request refuses as it would alone.
Everything is decided from what the camera saw (proposals, observed points); nothing reads the simulator.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from saygrasp.app.actions import Action
from saygrasp.app.pipeline import Pipeline
from saygrasp.app.next_move import SAME_PLACE, Tried, blocked, hemming, neighbours, next_move, unrecognised
from saygrasp.app.next_move import target_name as _target_name
from saygrasp.app.push_aside import push_aside
from saygrasp.app.results import PipelineResult
from saygrasp.app.retry import failed_grasp_of, not_where_put, put_down, where_it_was
from saygrasp.app.set_aside import Announce, Move, set_aside, words
from saygrasp.app.slide_to_edge import REASON as slide_reason
from saygrasp.app.slide_to_edge import pointless_slide, reposition_for_slide, slide_blocker, slide_to_edge
from saygrasp.core.camera import RGBDFrame
from saygrasp.core.errors import SaygraspError
from saygrasp.core.table_edge import TableEdge
from saygrasp.grasp.options import GraspOptions
from saygrasp.grasp.refusal import box_footprint, lies_flat
from saygrasp.grasp.tried import FailedGrasp
from saygrasp.perception.grounding import UNKNOWN
from saygrasp.perception.look import SceneLook
from saygrasp.perception.result import PerceptionResult
from saygrasp.robot.driver import RobotDriver

Look = Callable[[], RGBDFrame]
# The start of the reason a re-run is refused with when it would take an object just set aside.
MOVED_IT = "what I see there now is"
MAX_SLIDES = 6  # pushes of a flat target toward the table's edge per request (each at most grasp.slide.MAX_STEP)


def run_clearing(pipeline: Pipeline, frame: RGBDFrame, driver: RobotDriver, look: Look | None = None,
                 announce: Announce | None = None, **run_args) -> PipelineResult:
    """``pipeline.run(frame, driver, **run_args)``; when it refuses because of what is around the target and
    ``look`` gives fresh camera views, set objects aside or push them (at most ``max_moves``) and run it
    again (also after a move that failed but left the hand clear and empty); when its grasp closed on nothing
    or slipped, look again and grasp another way (at most ``max_regrasps``). The result's ``actions`` list what was done and why, its last entry the grasp of the
    target."""
    start = time.perf_counter()
    result, view = pipeline.run(frame, driver, **run_args), frame  # view: the frame ``result`` perceived
    final = time.perf_counter() - start  # the last attempt's own time
    config, actions = pipeline.config, []
    say = announce or (lambda message: None)
    tried: list[Tried] = []  # where chosen objects were, and where set-aside ones went
    failed: list[FailedGrasp] = []  # the target's grasps that failed (grasp.tried)
    counts = {"moved": 0, "refused": 0}
    edges: tuple[TableEdge, ...] = ()  # the table's edges the views so far saw (an object slid over one hides it)
    while look is not None and config.execute:
        failed_grasp = failed_grasp_of(result)
        if failed_grasp is not None:
            if len(failed) >= config.max_regrasps:
                break
            failed.append(failed_grasp)
            actions.append(_grasp_action(result))
            why = "the grasp failed"
        else:
            why = _clear_once(pipeline, driver, result, view, look, say, actions, tried, counts)
            if not why:
                break
        command = result.command
        assert command is not None  # a refusal at perception or grasp, or a grasp, comes after the command
        if failed_grasp is not None:
            command = where_it_was(command, result.perception)
        command = not_where_put(command, actions, _target_name(command, result.perception))
        actions.append(Action("look", _target_name(command, result.perception), why))
        last = time.perf_counter()
        edges = _table_edges(result) or edges
        view = look()
        result = pipeline.run(view, driver, text=command.text or "", command=command, failed_grasps=failed,
                              progress=run_args.get("progress"), confirm=_not_moved(actions, run_args.get("confirm")),
                              scene=_look_knowing(pipeline, driver, view, edges))
        final = time.perf_counter() - last
        if result.status == "planned" and result.reason.startswith(MOVED_IT):  # not what was asked for: refuse
            result.status, result.stage = "failed", "perception"
            break
    result.actions = actions + [_grasp_action(result)]
    if actions:  # the stage timings are the last attempt's; the rest: earlier attempts and the moves
        result.timings["clear_way"] = time.perf_counter() - start - final
    if not result.ok and len(actions) and result.status == "failed":
        result.reason = f"{result.reason}; tried first: " + "; ".join(a.sentence() for a in actions if a.kind != "look")
    return result


def _clear_once(pipeline: Pipeline, driver: RobotDriver, result: PipelineResult, view: RGBDFrame, look: Look,
                say: Announce, actions: list[Action], tried: list[Tried], counts: dict[str, int]) -> str:
    """Move one object in the target's way (set aside, else pushed), trying the candidates ``next_move``
    offers until one moves; the actions go to ``actions``. Returns why to look again ("" = stop: nothing
    may or can be moved, or a move went wrong)."""
    config = pipeline.config
    if config.slide_flat and _flat(result, pipeline):  # the target lies flat: over the table's edge
        why = _slide_target(pipeline, driver, result, view, say, actions, counts)
        if why or counts.get("slid", 0) >= MAX_SLIDES:
            return why
        if config.move_others and counts["moved"] < config.max_moves:
            why = _clear_slide(pipeline, driver, result, view, look, say, actions, tried, counts)
        return why or _reposition(pipeline, driver, result, view, say, actions, counts)
    inner: list[tuple[Move, PerceptionResult, RGBDFrame]] = []  # what hems in a neighbour that could not be moved
    while config.move_others and counts["moved"] < config.max_moves and counts["refused"] < config.max_moves:
        move, seen, seen_in = inner.pop() if inner else (next_move(result, pipeline.library, pipeline, tried),
                                                          result.perception, view)
        if move is None:
            return _push_target(pipeline, driver, result, view, say, actions, counts)
        tried.append((move.centroid, move.object_name, False))
        refusals: list[PipelineResult] = []
        if move.object_name == UNKNOWN and seen is not None:  # not known well enough to pick: pushed only
            frame, action = seen_in, push_aside(pipeline, driver, seen, seen_in, move, say)
        else:
            frame = look()
            action = set_aside(pipeline, driver, frame, move, _away_points(result.perception, move), say,
                               refusals=refusals)
            if action.status == "refused" and seen is not None:  # it cannot be picked: push it
                actions.append(action)
                action = push_aside(pipeline, driver, seen, seen_in, move, say)
        actions.append(action)
        if action.where is not None:
            tried.append((np.asarray(action.where), move.object_name, True))
        if action.status == "refused":  # nothing moved: what hems it in, else the next candidate of the same view
            counts["refused"] += 1
            inner += [(m, r.perception, frame) for r in refusals if (m := hemming(pipeline, r, result, tried))]
            continue
        counts["moved"] += 1
        if action.status == "done":
            return "the scene changed"
        # Failed: go on only where the hand came away clear and empty (the object may have been nudged or dropped).
        return "the move failed; the scene may have changed" if action.hand_clear else ""
    return ""


def _push_target(pipeline: Pipeline, driver: RobotDriver, result: PipelineResult, view: RGBDFrame, say: Announce,
                 actions: list[Action], counts: dict[str, int]) -> str:
    """When neighbours hem the target in and none of them can be moved: push the target itself into room
    (once a request). Returns why to look again, or "" when it was not pushed."""
    perception = result.perception
    if counts.get("target_pushed") or blocked(result) is None or perception is None or perception.target is None:
        return ""
    counts["target_pushed"] = 1
    move = Move(perception.target_index, perception.target_object, perception.target.centroid_world,
                "it is hemmed in")
    action = push_aside(pipeline, driver, perception, view, move, say)
    actions.append(action)
    if action.status == "refused":
        return ""
    counts["moved"] += 1
    return "the scene changed" if action.status == "done" else ""


def _slide_target(pipeline: Pipeline, driver: RobotDriver, result: PipelineResult, view: RGBDFrame, say: Announce,
                  actions: list[Action], counts: dict[str, int]) -> str:
    """Slide the target, lying flat, toward a table edge until it overhangs (one push of at most
    ``MAX_SLIDES`` a request; the next view decides the next). Returns why to look again, or "" when it was
    not slid."""
    perception = result.perception
    if counts.get("slid", 0) >= MAX_SLIDES or perception is None or perception.target is None:
        return ""
    if not counts.get("slide_judged"):  # once a request: would a slide lead anywhere? (a bowl upside down: no)
        counts["slide_judged"] = 1
        why_not = pointless_slide(pipeline, perception)
        if why_not:
            counts["slid"] = MAX_SLIDES  # and nothing is set aside to make way for a slide either
            actions.append(Action("slide", perception.target_object, slide_reason, "refused", why_not))
            return ""
    action = slide_to_edge(pipeline, driver, perception, view, say)
    actions.append(action)
    # Only pushes made count against the bound: a refused slide moved nothing, and what it leads to (a
    # neighbour set aside to make way) has its own bound (``max_moves``).
    counts["slid"] = counts.get("slid", 0) + (action.status != "refused")
    return "the scene changed" if action.status == "done" else ""


def _clear_slide(pipeline: Pipeline, driver: RobotDriver, result: PipelineResult, view: RGBDFrame, look: Look,
                 say: Announce, actions: list[Action], tried: list[Tried], counts: dict[str, int]) -> str:
    """No clear way to the edge: set aside the neighbour in the way of the slide (push it, when it is not
    recognised well enough to pick), off the slide's way, so that the next view can slide the target.
    Returns why to look again, or "" when nothing was moved."""
    perception = result.perception
    blocker = None if perception is None else slide_blocker(pipeline, perception,
                                                            neighbours(perception, pipeline.library, tried),
                                                            unrecognised(perception, tried))
    if blocker is None:
        return ""
    move, way = blocker
    tried.append((move.centroid, move.object_name, False))
    if move.object_name == UNKNOWN:  # an apple half hidden against a cereal box, taken for nothing sure
        action = push_aside(pipeline, driver, perception, view, move, say, keep_free=way)
    else:
        action = set_aside(pipeline, driver, look(), move, _away_points(perception, move), say, keep_free=way)
    actions.append(action)
    if action.where is not None:
        tried.append((np.asarray(action.where), move.object_name, True))
    counts["moved" if action.status != "refused" else "refused"] += 1
    return "the scene changed" if action.status == "done" else ""


def _reposition(pipeline: Pipeline, driver: RobotDriver, result: PipelineResult, view: RGBDFrame, say: Announce,
                actions: list[Action], counts: dict[str, int]) -> str:
    """No slide of the flat target can start where it lies, and nothing moved out of its way helps: push it
    to where one can (once a request; ``reposition_for_slide``). Returns why to look again, or ""."""
    perception = result.perception
    if counts.get("repositioned") or perception is None or perception.target is None or perception.table is None:
        return ""
    counts["repositioned"] = 1
    action = reposition_for_slide(pipeline, driver, perception, view, say)
    actions.append(action)
    counts["slid"] = counts.get("slid", 0) + (action.status != "refused")
    return "the scene changed" if action.status == "done" else ""


def _table_edges(result: PipelineResult) -> tuple[TableEdge, ...]:
    table = result.perception.table if result.perception is not None else None
    return table.edges if table is not None else ()


def _look_knowing(pipeline: Pipeline, driver: RobotDriver, view: RGBDFrame, edges: tuple[TableEdge, ...]
                  ) -> SceneLook | None:
    """The look at a fresh view with the table's edges the earlier views saw (the table has not moved);
    None (the run looks itself, and says what is wrong with the view) when none were seen or it fails."""
    if not edges:
        return None
    try:
        return pipeline.look(view, driver.joint_positions(), driver.gripper_opening(), colours="none", known_edges=edges)
    except SaygraspError:
        return None


def _flat(result: PipelineResult, pipeline: Pipeline) -> bool:
    """Whether the target is to be slid: refused as lying flat (``LiesFlat``), or too wide every way with its
    grasps (across an overhang, pinches of a plate's rim there) all out of the arm's reach (slid further,
    the hand gets more room)."""
    if result.lies_flat:
        return True
    perception = result.perception
    if result.status != "failed" or result.stage != "motion" or perception is None or perception.pose is None:
        return False
    assert perception.table is not None
    limit = pipeline.robot.gripper.max_opening - GraspOptions().width_margin
    return lies_flat(*box_footprint(perception.pose.box, perception.table.height), limit)


def _not_moved(actions: list[Action], confirm: Callable[[PipelineResult], str] | None
               ) -> Callable[[PipelineResult], str]:
    """The run's ``confirm`` with one check first: the target chosen in the new view is not an object just
    set aside (one that looks like the named one would otherwise be taken for it): near where it was put
    down, and nearer it than anything else seen there (the object put down is the proposal nearest its place:
    a target uncovered beside it is not)."""
    def check(result: PipelineResult) -> str:
        perception = result.perception
        target = perception.target if perception is not None else None
        name = _target_name(result.command, perception) if result.command is not None else ""
        unlisted = result.command is not None and result.command.target.unlisted
        for action in put_down(actions, name, unlisted):
            assert action.where is not None
            if target is not None and float(np.linalg.norm(target.centroid_world[:2] - np.asarray(action.where)[:2])
                                            ) < SAME_PLACE + 0.02 and _nearest_seen(perception, action.where):
                return (f"{MOVED_IT} the {words(action.object)} I set aside, not the "
                        f"{words(_target_name(result.command, None)) if result.command else 'object'} asked for")
        return confirm(result) if confirm is not None else ""
    return check


def _nearest_seen(perception: PerceptionResult, where: tuple[float, ...]) -> bool:
    """Whether the perceived target is the proposal nearest ``where`` (seen from above)."""
    d = [float(np.linalg.norm(p.centroid_world[:2] - np.asarray(where)[:2])) for p in perception.proposals]
    return int(np.argmin(d)) == perception.target_index


def _away_points(perception: PerceptionResult | None, move: Move) -> NDArray[np.float64]:
    """Where the set-aside object must not go: the target's points, or, when it is not seen, the moved
    object's own (the target may lie under or behind it)."""
    assert perception is not None
    if perception.target is not None:
        return perception.target.points_world
    return perception.proposals[move.proposal_index].points_world


def _grasp_action(result: PipelineResult) -> Action:
    """The request's own grasp: done, failed (the arm went for it) or refused (it did not)."""
    name = _target_name(result.command, result.perception) if result.command is not None else ""
    if result.ok:
        return Action("grasp", name, "asked for", "done", result.reason)
    executed = result.status == "failed" and result.stage == "execution"
    return Action("grasp", name, "asked for", "failed" if executed else "refused", result.reason)
