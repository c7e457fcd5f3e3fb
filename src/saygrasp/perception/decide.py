"""Deciding which proposal the command means, or why none: the ranking by the matching score,
verification by registration when the call is close, the refusals and questions, the answer.

Every answer is a ``PerceptionResult``: "ok" with the target and its pose, "ambiguous" with the
question to ask back (two look-alikes, several left after exclusions, the named object only in
another colour), or "not_found" with the reason.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.camera import RGBDFrame
from saygrasp.core.colours import COLOURS
from saygrasp.core.command import Command, NounPhrase
from saygrasp.core.spatial import SpeakerFrame
from saygrasp.perception.colour import canonical
from saygrasp.perception.doubt import glimpsed, indistinguishable, is_wildcard, looks_like_another
from saygrasp.perception.grounding import UNKNOWN
from saygrasp.perception.matching import MatchOutcome, match
from saygrasp.perception.observed import Observed
from saygrasp.perception.options import PerceptionOptions
from saygrasp.perception.places import pinned, standing_at
from saygrasp.perception.pose import PoseEstimate, estimate_pose
from saygrasp.perception.pose_observed import observed_pose
from saygrasp.perception.questions import nearest_declared_colour, options_said, other_colours
from saygrasp.perception.proposals import merge_fragments
from saygrasp.perception.result import (
    MatchScore,
    PerceptionResult,
    PerceptionStatus,
    Proposal,
    ProposalVerdict,
    TablePlane,
)
from saygrasp.perception.templates import TemplateBank

# A registration below this is no evidence the model is the object: scripts/no_model_threshold.py on
# 60 packed scenes (2 of 5 objects left out of the library) gave right models median 0.93 (7 % below),
# look-alikes median 0.50 (77 % below).
NO_MODEL_BELOW = 0.7

ShapeTables = tuple[list[Observed], tuple[NDArray[np.float64], NDArray[np.float64]]]  # observed, (geo, colour prior)


@dataclass(frozen=True)
class View:
    """One view made ready for deciding: the table, the points on it, and what was asked."""

    frame: RGBDFrame  # depth smoothed where the camera is noisy
    depth: NDArray[np.float64]  # (H, W) camera depth, for registration
    table: TablePlane
    scene_points: NDArray[np.float64]  # (N, 3) world points above the table
    bank: TemplateBank
    command: Command
    speaker: SpeakerFrame
    rng: np.random.Generator
    camera_world: NDArray[np.float64]
    opt: PerceptionOptions
    timings: dict[str, float]  # filled in as the steps run
    t0: float  # perf_counter() when perceive() started


def empty(status: PerceptionStatus, reason: str, table: TablePlane | None = None, proposals: tuple[Proposal, ...] | list[Proposal] = (),
          scores: tuple[MatchScore, ...] = (), verdicts: tuple[ProposalVerdict, ...] = (),
          scene_points: NDArray[np.float64] | None = None, timings: dict[str, float] | None = None) -> PerceptionResult:
    """A result without a target."""
    return PerceptionResult(
        status=status,
        reason=reason,
        proposals=tuple(proposals),
        scores=tuple(scores),
        verdicts=tuple(verdicts),
        target_index=None,
        target_object=None,
        target_score=0.0,
        runner_up_index=None,
        runner_up_score=0.0,
        ambiguous=False,
        pose=None,
        table=table,
        scene_points_world=np.zeros((0, 3)) if scene_points is None else scene_points,
        timings=timings or {},
    )


def colour_ok(v: ProposalVerdict, command: Command, min_colour: float) -> bool:
    """The proposal has the colour the command said (any, when it said none)."""
    return not command.target.colours or v.s_appe >= min_colour


def decide(v: View, proposals: list[Proposal], allow_merge: bool, tables: ShapeTables | None = None) -> PerceptionResult:
    """The proposal the command means (``tables``: the describe and shape tables of these proposals, when known)."""
    command, opt = v.command, v.opt
    t = time.perf_counter()
    obs, sc = tables if tables is not None else (None, None)
    m = match(proposals, v.bank, command, v.speaker, v.rng, v.camera_world, v.table.normal, opt.match, observed=obs, shape_colour=sc)
    v.timings["matching"] = time.perf_counter() - t
    if not command.target.object_names and not command.target.unlisted:
        return empty("not_found", f"'{_said(command)}' is no object in the library", **_args(v, proposals, m))

    poses = _Poses(v, proposals)
    totals, ok = _ranking(v, m, proposals)
    order = np.argsort(-np.where(ok, totals, totals - 1.0))
    counting = command.selector is not None or bool(command.target.sizes)
    close = bool(m.problem) or not ok.any() or (ok.sum() >= 2 and totals[order[0]] - totals[order[1]] < 0.06) or m.verdicts[order[0]].s_sem < 0.5
    if opt.estimate_pose and (close or counting):
        m, totals, ok = _verify(v, proposals, m, totals, counting, poses)
    refusal = _refusal(v, proposals, m, ok)
    if refusal is not None:
        return refusal
    ok, glimpses = _without_glimpses(v, m, totals, ok, poses)
    if not ok.any():
        name = m.target_object_per_proposal[glimpses[-1]].replace("_", " ")
        return replace(empty("not_found", f"I don't see {_said(command)} here for sure: what may be it shows only "
                             f"{100 * poses.get(glimpses[-1], m).pose.shown:.0f} % of a {name}, too little to tell it "
                             "from another object", **_args(v, proposals, m)), glimpses=tuple(glimpses))
    return _choose(v, proposals, m, totals, ok, allow_merge, poses)


class _Poses:
    """Registrations of the target model to proposals, kept for the decision (a quick one is
    redone in full when the full one is asked for)."""

    def __init__(self, v: View, proposals: list[Proposal]):
        self.v, self.proposals = v, proposals
        self.done: dict[int, tuple[PoseEstimate, bool]] = {}  # index -> (estimate, made with quick settings)
        self.colour = _said_colour(v.command)

    def get(self, i: int, m: MatchOutcome, quick: bool = False) -> PoseEstimate:
        v = self.v
        if m.target_object_per_proposal[i] == UNKNOWN:  # no model to register: the shape as seen
            if i not in self.done:
                self.done[i] = (observed_pose(self.proposals[i], v.table, v.camera_world), False)
            return self.done[i][0]
        if i not in self.done or (not quick and self.done[i][1]):
            tp = time.perf_counter()
            tpl = v.bank[m.target_object_per_proposal[i]]
            if self.colour is not None:
                rgb = np.array(COLOURS[self.colour][:3])
            else:
                rgb = tpl.colour_rgbs[nearest_declared_colour(self.proposals[i].lab, tpl)]
            po = v.opt.pose.quick() if quick else v.opt.pose
            self.done[i] = (estimate_pose(self.proposals[i], tpl, v.table, v.frame, v.depth, v.rng, rgb, po), quick)
            est = self.done[i][0]
            if not quick and v.command.target.unlisted and (est.score < NO_MODEL_BELOW
                                                             or est.pose.box.center[2] < v.table.height):
                # "the yellow thing" that only looks a bit like a library object: its model does not
                # explain the points (a banana registered as a remote: 0.29), or puts it under the table (a
                # spoon as a remote), so the shape as seen is used.
                self.done[i] = (observed_pose(self.proposals[i], v.table, v.camera_world), False)
            v.timings["pose"] = v.timings.get("pose", 0.0) + time.perf_counter() - tp
        return self.done[i][0]


def _without_glimpses(v: View, m: MatchOutcome, totals: NDArray[np.float64], ok: NDArray[np.bool_], poses: _Poses
                      ) -> tuple[NDArray[np.bool_], list[int]]:
    """``ok`` less the best candidates that show too little of the named object to be taken for it
    (``doubt.glimpsed``), best first until one is not; and those left out."""
    ok, out = ok.copy(), []
    while v.opt.estimate_pose and ok.any():
        best = int(np.argmax(np.where(ok, totals, -np.inf)))
        if m.target_object_per_proposal[best] == UNKNOWN or not glimpsed(v.command, m.verdicts[best], poses.get(best, m).pose.shown):
            break
        ok[best] = False
        out.append(best)
    return ok, out


def _explains_better(v: View, proposal: Proposal, other: str, named_fit: float) -> bool:
    """Whether the model of ``other`` explains ``proposal``'s points at least as well as the named one's
    registration did (``named_fit``). Recognition alone is no proof in a pile: of 18 candidates it took
    for another object (50-round clutter and unseen-object runs), 15 were the named one, half hidden (a
    mug seen as a cup); the other model's registration was lower for those (cup 0.66-0.83 against mug
    0.78-0.87) and higher for the wrong ones (a spoon 0.91 against remote 0.78)."""
    tpl = v.bank[other]
    rgb = tpl.colour_rgbs[nearest_declared_colour(proposal.lab, tpl)]
    return estimate_pose(proposal, tpl, v.table, v.frame, v.depth, v.rng, rgb, v.opt.pose).score >= named_fit


def _ranking(v: View, m: MatchOutcome, proposals: list[Proposal]) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Each proposal's total score, and whether it may be the target."""
    totals = np.array([x.total for x in m.verdicts])
    # An excluded proposal is never a candidate, however well it scores.
    ok = np.array([x.s_sem >= v.opt.min_semantic and colour_ok(x, v.command, v.opt.min_colour) and not e
                   for x, e in zip(m.verdicts, m.excluded or [False] * len(m.verdicts))], dtype=bool)
    if v.command.target.at is not None:
        ok &= pinned(proposals, v.command.target.at)
    return totals, ok & ~_moved(proposals, m, v.command)


def _moved(proposals: list[Proposal], m: MatchOutcome, command: Command) -> NDArray[np.bool_]:
    """(proposals,) What the robot put down for this request, seen where it put it as what it is."""
    seen_as = [""] * len(proposals)
    for x in m.verdicts:
        seen_as[x.proposal_index] = x.best_object
    return standing_at(proposals, seen_as, command.target.not_at)


def _verify(v: View, proposals: list[Proposal], m: MatchOutcome, totals: NDArray[np.float64], counting: bool,
            poses: _Poses) -> tuple[MatchOutcome, NDArray[np.float64], NDArray[np.bool_]]:
    """Verification by registration (the geometric score done properly): fit the target model to
    the likely proposals (all plausible ones when the command counts or ranks them); a model that
    explains the points without hiding what the camera sees is evidence for "this is the named
    object". Then score again."""
    opt = v.opt
    t = time.perf_counter()
    sem = np.array([x.s_sem for x in m.verdicts])
    plausible = [int(i) for i in np.argsort(-totals) if colour_ok(m.verdicts[i], v.command, opt.min_colour)
                 and m.target_object_per_proposal[i] != UNKNOWN
                 and m.verdicts[i].s_sem + m.verdicts[i].s_geo > 0.05 and not (m.excluded and m.excluded[i])]
    if counting:
        pool = [i for i in plausible if sem[i] < 0.9][: opt.verify_max]
    else:
        pool = plausible[: opt.verify_top_k]
    verified = {i: poses.get(i, m, quick=True).score for i in pool}
    if verified:
        m = match(proposals, v.bank, v.command, v.speaker, v.rng, v.camera_world, v.table.normal, opt.match,
                  verified=verified, observed=m.observed, shape_colour=m.shape_colour)
    v.timings["verify"] = time.perf_counter() - t
    totals, ok = _ranking(v, m, proposals)
    return m, totals, ok


def _refusal(v: View, proposals: list[Proposal], m: MatchOutcome, ok: NDArray[np.bool_]) -> PerceptionResult | None:
    """The answer when no proposal may be the target (or the command cannot be met here); None otherwise."""
    command = v.command
    said = _said(command)
    if m.problem:
        return empty("not_found", m.problem, **_args(v, proposals, m))
    if ok.any():
        return None
    verdicts = list(m.verdicts)
    excluded = tuple(i for i, x in enumerate(m.excluded) if x)
    if excluded:
        # What was asked for is here only as what must not be taken: refuse, never fall back on it.
        left_out = " or ".join(_phrase(e) for e in command.exclusions)
        return replace(empty("not_found", f"I see no {_with_the(said).split(' ', 1)[1]} that is not the {left_out}: "
                             "nothing is left to pick",
                             **_args(v, proposals, m)), excluded=excluded)
    # "the yellow thing" seen only in blue is no misheard colour: any thing is in some colour.
    other = other_colours(command, m, verdicts, proposals, v.bank, v.opt.min_semantic) \
        if _said_colour(command) and not command.target.unlisted else ()
    if other:
        # The named object is here, in another colour: a misheard or misremembered colour is
        # likelier than an absent object ("red phone" heard for "grey phone"). Ask, do not guess.
        noun = " ".join([*command.target.colours, *command.target.sizes, command.target.head])
        head = command.target.head
        seen = " and ".join(f"a {c} {head}" for c in other)
        ask = f"do you mean the {other[0]} {head}?" if len(other) == 1 else "which one do you mean?"
        return replace(empty("ambiguous", f"I see no {noun}, but there is {seen}: {ask}", **_args(v, proposals, m)),
                       seen_colours=other)
    moved = _moved(proposals, m, command)
    looks = ", ".join(sorted({x.best_object for x in verdicts if x.best_object != "unknown"
                              and not moved[x.proposal_index]})) or "nothing I know"
    if command.target.at is not None:
        return empty("not_found", f"I no longer see {_with_the(said)} where I saw it (I see: {looks})",
                     **_args(v, proposals, m))
    besides = " besides what I moved" if moved.any() else ""
    return empty("not_found", f"I don't see {said} here{besides} (I see: {looks})", **_args(v, proposals, m))


def _choose(v: View, proposals: list[Proposal], m: MatchOutcome, totals: NDArray[np.float64], ok: NDArray[np.bool_],
            allow_merge: bool, poses: _Poses) -> PerceptionResult:
    """The best candidate, or the question to ask when the command does not single one out."""
    command, opt, bank = v.command, v.opt, v.bank
    verdicts = list(m.verdicts)
    excluded = tuple(i for i, x in enumerate(m.excluded) if x)
    order = np.argsort(-np.where(ok, totals, -1.0))
    best = int(order[0])
    runner = int(order[1]) if len(order) > 1 and ok[order[1]] else None
    runner_score = float(totals[runner]) if runner is not None else 0.0
    ambiguous = runner is not None and totals[best] - runner_score < opt.ambiguity_margin
    target_object = m.target_object_per_proposal[best]
    # Two of the same object and colour: say so, whether their scores are within the margin
    # or not (registration noise moves two identical apples' scores by a few hundredths).
    look_alike = runner is not None and indistinguishable(
        command, m, verdicts, best, runner, float(totals[best]), runner_score, target_object)
    ambiguous = ambiguous or look_alike
    # "anything but the block", "the apple, not the red one": what the exclusions leave (or what
    # "anything" allows) is all the user asked for, so two or more left is a question, not a pick.
    open_choice = (runner is not None and command.relation is None and command.selector is None
                   and (bool(command.exclusions) or is_wildcard(command, bank)))
    options = options_said(order, ok, proposals, m, bank, command.target.unlisted) if open_choice else ()
    open_choice = open_choice and int(ok.sum()) >= 2
    ambiguous = ambiguous or open_choice
    other = "" if ambiguous else looks_like_another(command, verdicts[best])
    if other and opt.estimate_pose and not _explains_better(v, proposals[best], other, poses.get(best, m).score):
        other = ""
    ambiguous = ambiguous or bool(other)
    if ambiguous and allow_merge and runner is not None and m.target_object_per_proposal[runner] == target_object != UNKNOWN:
        # Two close candidates of the same object and colour that touch in 3D and
        # together still fit inside the model are one object cut by an occluder.
        merged = merge_fragments(proposals[best], proposals[runner], bank[target_object].extents)
        if merged is not None:
            rest = [q for k, q in enumerate(proposals) if k not in (best, runner)]
            return decide(v, [merged, *rest], allow_merge=False)

    pose = None
    if opt.estimate_pose:
        pose = poses.get(best, m).pose
        target_object = pose.object_name  # no library model explains it: perception.grounding.UNKNOWN
    v.timings["total"] = time.perf_counter() - v.t0
    if open_choice:
        listed = f"{', '.join(options[:-1])} or {options[-1]}" if len(options) > 1 else options[0]
        reason = f"more than one object is left to choose from: which one do you mean, {listed}?"
    elif look_alike:
        noun = " ".join([*command.target.colours, *command.target.sizes, command.target.head])
        reason = (f"I see more than one {noun} ({totals[best]:.3f} vs {runner_score:.3f}): which one? "
                  "Say e.g. 'the one on the left' or 'the one next to the mug'")
    elif other:
        reason = (f"the {_phrase(command.target)} I can see looks more like the {other.replace('_', ' ')} "
                  f"({verdicts[best].best_object_probability:.2f} vs {verdicts[best].s_sem:.2f}): is it the one you mean?")
    elif ambiguous:
        reason = f"two candidates are too close to call ({totals[best]:.3f} vs {runner_score:.3f}): say which one"
    else:
        reason = f"{target_object} at proposal {best} (score {totals[best]:.3f})"
    return PerceptionResult(
        status="ambiguous" if ambiguous else "ok",
        reason=reason,
        proposals=tuple(proposals),
        scores=m.scores,
        verdicts=tuple(verdicts),
        target_index=best,
        target_object=target_object,
        target_score=float(totals[best]),
        runner_up_index=runner,
        runner_up_score=runner_score,
        ambiguous=bool(ambiguous),
        pose=pose,
        table=v.table,
        scene_points_world=v.scene_points,
        timings=v.timings,
        options=options if open_choice else (),
        excluded=excluded,
    )


def _args(v: View, proposals: list[Proposal], m: MatchOutcome) -> dict:
    """What every result of this decision carries (for ``empty``)."""
    return {"table": v.table, "proposals": proposals, "scores": m.scores, "verdicts": m.verdicts,
            "scene_points": v.scene_points, "timings": v.timings}


def _said(command: Command) -> str:
    """The target as the user said it, for messages."""
    return command.target.words or " ".join([*command.target.colours, command.target.head]).strip()


def _with_the(said: str) -> str:
    """"the leftmost grey thing" as said, or with "the" before a phrase said without one ("marker")."""
    return said if said.split(" ", 1)[0].lower() in ("the", "a", "an", "this", "that") else f"the {said}"


def _said_colour(command: Command) -> str | None:
    """The first colour word of the target that names a known colour."""
    return next((canonical(c) for c in command.target.colours if canonical(c)), None)


def _phrase(np_: NounPhrase) -> str:
    """"red apple": a noun phrase as said, for messages."""
    return " ".join([*np_.colours, *np_.sizes, np_.head.replace("_", " ")]).strip()
