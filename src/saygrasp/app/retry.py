"""A request's next look, after its grasp of the target failed or after it moved other objects: what
failed, and what to look for again."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

from saygrasp.app.actions import Action
from saygrasp.app.results import PipelineResult
from saygrasp.core.command import Command
from saygrasp.grasp.tried import FailedGrasp, untried_pose
from saygrasp.perception.result import PerceptionResult


def where_it_was(command: Command, perception: PerceptionResult | None) -> Command:
    """The command of a grasp that failed, for the next try: the object tried, where it was seen.

    A phrase whose referent depends on the rest of the scene ("the leftmost grey thing", "the cup left of
    the bowl", "the big one", "the grey thing") may pick out another object once the failed grasp moved
    things: it is pinned to the tried object's place (``NounPhrase.at``). A kind and a colour ("the red
    cup") still name the same object, and an unmoved pin would refuse one the grasp pushed a little."""
    target = perception.target if perception is not None else None
    scene_dependent = (command.selector is not None or command.relation is not None or bool(command.target.sizes)
                       or command.target.unlisted)
    if target is None or not scene_dependent or command.target.at is not None:
        return command
    at = tuple(float(c) for c in target.centroid_world[:3])
    return replace(command, target=replace(command.target, at=at))


def failed_grasp_of(result: PipelineResult) -> FailedGrasp | None:
    """The target's grasp, when the arm went for it and the fingers closed on nothing or it slipped out (not
    when someone stopped the arm); else None."""
    outcome, plan = result.outcome, result.plan
    pose = result.perception.pose if result.perception is not None else None
    if (result.status != "failed" or result.stage != "execution" or outcome is None or outcome.stopped
            or outcome.stage not in ("close", "lift") or plan is None or pose is None):
        return None
    return FailedGrasp.of(pose.T_world_obj, plan.grasp.T_world_tcp, pose.box.center)


def posed_untried(perception: PerceptionResult | None, failed: Sequence[FailedGrasp]) -> PerceptionResult | None:
    """``perception`` with the pose to plan the next grasp under (``grasp.tried.untried_pose``): after a failed
    grasp, of the poses the view could not tell apart, the one least like the pose it failed under."""
    pose = perception.pose if perception is not None else None
    chosen = pose if pose is None else untried_pose(pose, failed)
    return perception if chosen is pose or perception is None else replace(perception, pose=chosen)


def put_down(actions: list[Action], name: str, unlisted: bool) -> list[Action]:
    """The moves of ``actions`` that put an object other than the target down at a known place. An object
    of the named kind (``name``) that was moved is the target itself, pushed into room: others are never of
    its kind. Any object may be one a phrase without a kind means ("the orange thing")."""
    return [a for a in actions if a.status == "done" and a.where is not None and (unlisted or a.object != name)]


def not_where_put(command: Command, actions: list[Action], name: str) -> Command:
    """``command`` for the next look after ``actions``: its target is none of the objects they put down that
    the view still takes for what was put down (``NounPhrase.not_at``). The sponge set aside to uncover a toy
    block, seen again, may look more like a toy block than anything else in view; the search then goes on
    instead of ending there. What is seen there as something else (the book pushed, seen with the phone it
    carried as "the phone") is not left out."""
    spots = tuple((a.object, tuple(float(c) for c in a.where[:3]))
                  for a in put_down(actions, name, command.target.unlisted) if a.where is not None)
    return replace(command, target=replace(command.target, not_at=spots)) if spots else command
