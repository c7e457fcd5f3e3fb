"""perceive(): one RGB-D view + a Command + the object library -> the target instance and its 6D pose."""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from saygrasp.core.camera import RGBDFrame
from saygrasp.core.spatial import SpeakerFrame
from saygrasp.core.errors import PerceptionError
from saygrasp.core.command import Command
from saygrasp.perception import colour
from saygrasp.perception.matching import MatchOptions, describe, match, shape_tables
from saygrasp.perception.denoise import NOISY_AT_1M, smooth_depth
from saygrasp.perception.points import backproject
from saygrasp.perception.pose import PoseEstimate, PoseOptions, estimate_pose
from saygrasp.perception.proposals import GeometricSegmenter, SegmentationHints, Segmenter, build_proposals, merge_fragments
from saygrasp.perception.result import PerceptionResult
from saygrasp.perception.split import TARGET_SPLIT, JoinOptions, SplitOptions, join_appendages, split_unexplained
from saygrasp.perception.table import fit_table, object_mask
from saygrasp.perception.templates import TemplateBank
from saygrasp.core.colours import COLOURS

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class PerceptionOptions:
    seed: int = 0
    segmenter: Segmenter | None = None  # default: GeometricSegmenter()
    max_object_height_m: float = 0.40
    min_object_height_m: float = 0.003  # above the plane: thinner is sensor noise / the table itself
    ambiguity_margin: float = 0.04  # best and runner-up closer than this in s_m: ask back
    min_semantic: float = 0.25  # the chosen proposal must look like the named object this much
    verify_top_k: int = 3  # proposals registered against the target model when the call is close
    # The robot's own base stands on the table at its mounting point (the world origin by the
    # project's convention, from calibration, not from the simulator): nothing there is a target.
    robot_base_xy: tuple[float, float] | None = (0.0, 0.0)
    robot_base_radius_m: float = 0.15
    verify_max: int = 6  # ... and at most this many when the command counts or ranks candidates
    min_colour: float = 0.35  # and have the said colour this much
    estimate_pose: bool = True
    split_merged: bool = True  # cut proposals no library object explains along concave creases (split.py)
    join_pieces: bool = True  # join small unexplained pieces (a cut-off handle) to their same-coloured neighbour (split.py)
    match: MatchOptions = field(default_factory=MatchOptions)
    split: SplitOptions = field(default_factory=SplitOptions)
    target_split: SplitOptions = TARGET_SPLIT  # the second look when the named object is not found
    join: JoinOptions = field(default_factory=JoinOptions)
    pose: PoseOptions = field(default_factory=PoseOptions)


def _library_key(library: Any) -> tuple:
    names = list(library.names())
    return tuple((n, str(getattr(library.get(n), "mesh_path", "")), getattr(library.get(n), "colours", ())) for n in names)


# Templates depend only on the library's meshes and names; build them once per library content.
_BANKS: dict[tuple, TemplateBank] = {}


def templates_for(library: Any) -> TemplateBank:
    """The (cached) templates of a library; PerceptionError if it is empty."""
    if library is None or len(list(library.names())) == 0:
        raise PerceptionError("the object library is empty", "pass ObjectLibrary.builtin() or a folder of objects")
    key = _library_key(library)
    if key not in _BANKS:
        if len(_BANKS) > 8:
            _BANKS.clear()
        _BANKS[key] = TemplateBank.from_library(library)
    return _BANKS[key]


def _empty(status: str, reason: str, table=None, proposals=(), scores=(), verdicts=(), scene_points=None, timings=None) -> PerceptionResult:
    return PerceptionResult(
        status=status,  # type: ignore[arg-type]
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


def perceive(
    frame: RGBDFrame,
    command: Command,
    library: Any,
    speaker: SpeakerFrame | None = None,
    options: PerceptionOptions | None = None,
    templates: TemplateBank | None = None,
) -> PerceptionResult:
    """Find the instance ``command`` means in ``frame`` and estimate its pose.

    Raises PerceptionError for unusable camera data or an empty library;
    returns status "not_found" / "ambiguous" (with the reason) when the view
    does not answer the command with confidence.
    """
    opt = options or PerceptionOptions()
    speaker = speaker or SpeakerFrame()
    rng = np.random.default_rng(opt.seed)
    timings: dict[str, float] = {}
    t0 = time.perf_counter()
    bank = templates or templates_for(library)
    timings["templates"] = time.perf_counter() - t0

    t = time.perf_counter()
    cloud = backproject(frame)
    table, inliers = fit_table(cloud, rng)
    if table.noise_at_1m > NOISY_AT_1M:
        # A real camera's depth: smooth it (edges kept). The table and its noise stay as measured on
        # the raw depth: smoothing lifts table pixels beside an object by up to the raw noise, so the
        # object floor must stay at the raw noise's 3 sigma.
        frame = replace(frame, depth=smooth_depth(frame.depth, table.noise_at_1m))
        cloud = backproject(frame)
    # Nothing in the library is taller than its tallest model: higher points are the arm or people.
    max_h = min(opt.max_object_height_m, 1.3 * max(max(r.height for r in t.resting) for t in bank.templates.values()) + 0.02)
    on_table, heights = object_mask(cloud, table, inliers, frame.rgb, min_height=opt.min_object_height_m, max_height=max_h)
    tall = cloud.valid & (np.nan_to_num(heights, nan=-1) >= max_h)
    scene_points = cloud.points_world[on_table]
    timings["points_table"] = time.perf_counter() - t

    t = time.perf_counter()
    seg = opt.segmenter or GeometricSegmenter()
    hints = SegmentationHints(colours=command.target.colours)
    proposals = build_proposals(frame, cloud, on_table, heights, tall, seg, hints)
    if opt.robot_base_xy is not None:
        base = np.asarray(opt.robot_base_xy, dtype=float)
        proposals = [p for p in proposals if np.linalg.norm(p.centroid_world[:2] - base) > opt.robot_base_radius_m]
    timings["proposals"] = time.perf_counter() - t
    if not proposals:
        return _empty("not_found", "nothing stands on the table in this view", table, scene_points=scene_points, timings=timings)

    cam = frame.T_world_cam[:3, 3]
    t = time.perf_counter()
    # Shape tables once: the splitter needs them and matching reuses them.
    tpls = [bank[n] for n in bank.names()]
    observed = [describe(p, rng, opt.match.max_pixels, cam, table.normal) for p in proposals]
    geo, colp = shape_tables(proposals, observed, tpls)
    if opt.split_merged:
        proposals, observed, geo, colp, _ = split_unexplained(
            proposals, observed, geo, colp, tpls, frame, cloud, heights, rng, table.normal, opt.match.max_pixels, opt.split)
    if opt.join_pieces:
        proposals, observed, geo, colp, _ = join_appendages(
            proposals, observed, geo, colp, tpls, rng, cam, table.normal, opt.match.max_pixels, opt.join)
    timings["describe_split"] = time.perf_counter() - t

    def colour_ok(v) -> bool:  # the proposal has the colour the command said (any, when it said none)
        return not command.target.colours or v.s_appe >= opt.min_colour

    def decide(proposals: list, allow_merge: bool, tables: tuple | None = None) -> PerceptionResult:
        t = time.perf_counter()
        obs, sc = tables if tables is not None else (None, None)
        m = match(proposals, bank, command, speaker, rng, cam, table.normal, opt.match, observed=obs, shape_colour=sc)
        timings["matching"] = time.perf_counter() - t
        said = command.target.words or " ".join([*command.target.colours, command.target.head]).strip()

        def args(mm) -> dict:
            return dict(table=table, proposals=proposals, scores=mm.scores, verdicts=mm.verdicts, scene_points=scene_points, timings=timings)

        if not command.target.object_names:
            return _empty("not_found", f"'{said}' is no object in the library", **args(m))

        poses: dict[int, tuple[PoseEstimate, bool]] = {}  # index -> (estimate, made with quick settings)
        cname = next((colour.canonical(c) for c in command.target.colours if colour.canonical(c)), None)

        def register(i: int, quick: bool = False) -> PoseEstimate:
            if i not in poses or (not quick and poses[i][1]):
                tp = time.perf_counter()
                tpl = bank[m.target_object_per_proposal[i]]
                if cname is not None:
                    rgb = np.array(COLOURS[cname][:3])
                else:
                    rgb = tpl.colour_rgbs[_nearest_declared_colour(proposals[i].lab, tpl)]
                po = opt.pose.quick() if quick else opt.pose
                poses[i] = (estimate_pose(proposals[i], tpl, table, frame, cloud.points_cam[..., 2], rng, rgb, po), quick)
                timings["pose"] = timings.get("pose", 0.0) + time.perf_counter() - tp
            return poses[i][0]

        def ranking(mm) -> tuple[np.ndarray, np.ndarray]:
            totals = np.array([v.total for v in mm.verdicts])
            # An excluded proposal is never a candidate, however well it scores.
            ok = np.array([v.s_sem >= opt.min_semantic and colour_ok(v) and not x
                           for v, x in zip(mm.verdicts, mm.excluded or [False] * len(mm.verdicts))])
            return totals, ok

        totals, ok = ranking(m)
        order = np.argsort(-np.where(ok, totals, totals - 1.0))
        counting = command.selector is not None or bool(command.target.sizes)
        close = bool(m.problem) or not ok.any() or (ok.sum() >= 2 and totals[order[0]] - totals[order[1]] < 0.06) or m.verdicts[order[0]].s_sem < 0.5
        if opt.estimate_pose and (close or counting):
            # Verification by registration (the geometric score done properly): fit the target
            # model to the likely proposals (all plausible ones when the command counts or
            # ranks them); a model that explains the points without hiding what the camera
            # sees is evidence for "this is the named object". Then score again.
            t = time.perf_counter()
            sem = np.array([v.s_sem for v in m.verdicts])
            plausible = [int(i) for i in np.argsort(-totals) if colour_ok(m.verdicts[i]) and m.verdicts[i].s_sem + m.verdicts[i].s_geo > 0.05
                         and not (m.excluded and m.excluded[i])]
            if counting:
                pool = [i for i in plausible if sem[i] < 0.9][: opt.verify_max]
            else:
                pool = plausible[: opt.verify_top_k]
            verified = {i: register(i, quick=True).score for i in pool}
            if verified:
                m = match(proposals, bank, command, speaker, rng, cam, table.normal, opt.match, verified=verified, observed=m.observed, shape_colour=m.shape_colour)
            timings["verify"] = time.perf_counter() - t
            totals, ok = ranking(m)
        if m.problem:
            return _empty("not_found", m.problem, **args(m))
        verdicts = list(m.verdicts)
        excluded = tuple(i for i, x in enumerate(m.excluded) if x)
        if not ok.any() and excluded:
            # What was asked for is here only as what must not be taken: refuse, never fall back on it.
            left_out = " or ".join(_describe(e) for e in command.exclusions)
            return replace(_empty("not_found", f"I see no {said} that is not the {left_out}: nothing is left to pick",
                                  **args(m)), excluded=excluded)
        if not ok.any():
            other = _other_colours(command, m, verdicts, proposals, bank, opt.min_semantic) if cname else ()
            if other:
                # The named object is here, in another colour: a misheard or misremembered colour is
                # likelier than an absent object ("red phone" heard for "grey phone"). Ask, do not guess.
                noun = " ".join([*command.target.colours, *command.target.sizes, command.target.head])
                head = command.target.head
                seen = " and ".join(f"a {c} {head}" for c in other)
                ask = f"do you mean the {other[0]} {head}?" if len(other) == 1 else "which one do you mean?"
                return replace(_empty("ambiguous", f"I see no {noun}, but there is {seen}: {ask}", **args(m)),
                               seen_colours=other)
            looks = ", ".join(sorted({v.best_object for v in verdicts if v.best_object != "unknown"})) or "nothing I know"
            return _empty("not_found", f"I don't see {said} here (I see: {looks})", **args(m))
        order = np.argsort(-np.where(ok, totals, -1.0))
        best = int(order[0])
        runner = int(order[1]) if len(order) > 1 and ok[order[1]] else None
        runner_score = float(totals[runner]) if runner is not None else 0.0
        ambiguous = runner is not None and totals[best] - runner_score < opt.ambiguity_margin
        target_object = m.target_object_per_proposal[best]
        # Two of the same object and colour: say so, whether their scores are within the margin
        # or not (registration noise moves two identical apples' scores by a few hundredths).
        look_alike = runner is not None and _look_alikes(
            command, m, verdicts, best, runner, float(totals[best]), runner_score, target_object)
        ambiguous = ambiguous or look_alike
        # "anything but the block", "the apple, not the red one": what the exclusions leave (or what
        # "anything" allows) is all the user asked for, so two or more left is a question, not a pick.
        open_choice = (runner is not None and command.relation is None and command.selector is None
                       and (bool(command.exclusions) or _is_wildcard(command, bank)))
        options = _options(order, ok, proposals, m, bank) if open_choice else ()
        open_choice = open_choice and int(ok.sum()) >= 2
        ambiguous = ambiguous or open_choice
        if ambiguous and allow_merge and runner is not None and m.target_object_per_proposal[runner] == target_object:
            # Two close candidates of the same object and colour that touch in 3D and
            # together still fit inside the model are one object cut by an occluder.
            merged = merge_fragments(proposals[best], proposals[runner], bank[target_object].extents)
            if merged is not None:
                rest = [q for k, q in enumerate(proposals) if k not in (best, runner)]
                return decide([merged, *rest], allow_merge=False)

        pose = None
        if opt.estimate_pose:
            pose = register(best).pose
        timings["total"] = time.perf_counter() - t0
        status = "ambiguous" if ambiguous else "ok"
        if open_choice:
            listed = f"{', '.join(options[:-1])} or {options[-1]}" if len(options) > 1 else options[0]
            reason = f"more than one object is left to choose from: which one do you mean, {listed}?"
        elif look_alike:
            noun = " ".join([*command.target.colours, *command.target.sizes, command.target.head])
            reason = (f"I see more than one {noun} ({totals[best]:.3f} vs {runner_score:.3f}): which one? "
                      "Say e.g. 'the one on the left' or 'the one next to the mug'")
        elif ambiguous:
            reason = f"two candidates are too close to call ({totals[best]:.3f} vs {runner_score:.3f}): say which one"
        else:
            reason = f"{target_object} at proposal {best} (score {totals[best]:.3f})"
        return PerceptionResult(
            status=status,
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
            table=table,
            scene_points_world=scene_points,
            timings=timings,
            options=options if open_choice else (),
            excluded=excluded,
        )

    first = decide(proposals, allow_merge=True, tables=(observed, (geo, colp)))
    missing = first.status == "not_found" or bool(first.seen_colours)  # not seen as said
    if not missing or not opt.split_merged or not first.verdicts or not command.target.object_names:
        return first
    # "I don't see the yellow sponge": it may touch something of its colour, the two making one
    # region that passes for a third object, which the general split leaves alone. Look again at
    # the proposals of the said colour, with the split rule for this question (split.TARGET_SPLIT);
    # the answer stands only if the target is then found.
    t = time.perf_counter()
    again = split_unexplained(proposals, observed, geo, colp, tpls, frame, cloud, heights, rng, table.normal,
                              opt.match.max_pixels, opt.target_split, consider=[colour_ok(v) for v in first.verdicts])
    timings["target_split"] = time.perf_counter() - t
    if again[4] == 0:
        return first
    second = decide(again[0], allow_merge=True, tables=(again[1], (again[2], again[3])))
    return first if second.status == "not_found" or second.seen_colours else second


def _describe(np_: Any) -> str:
    """"red apple": a noun phrase as said, for messages."""
    return " ".join([*np_.colours, *np_.sizes, np_.head.replace("_", " ")]).strip()


def _is_wildcard(command: Command, bank: Any) -> bool:
    """The target may be any library object ("anything", "the red one")."""
    names = set(bank.names())
    return len(names) > 1 and names <= set(command.target.object_names)


def _options(order: np.ndarray, ok: np.ndarray, proposals: list, m: Any, bank: Any) -> tuple[str, ...]:
    """The remaining candidates as "the green apple", best first; a description seen more than once
    says so ("the green apple (2 of them)"), and counts as that many options."""
    out: list[str] = []
    for i in (int(k) for k in order):
        if not ok[i]:
            continue
        v = m.verdicts[i]
        name = v.best_object if v.best_object != "unknown" else m.target_object_per_proposal[i]
        tpl = bank[name]
        col = tpl.colour_names[_nearest_declared_colour(proposals[i].lab, tpl)] if tpl.colour_names else ""
        text = f"the {col} {name.replace('_', ' ')}".replace("  ", " ")
        out.append(text)
    counts = {t: out.count(t) for t in out}
    return tuple(t if n == 1 else f"{t} ({n} of them)" for t, n in counts.items())


def _nearest_declared_colour(lab: np.ndarray, tpl: Any) -> int:
    """Index of the library colour of ``tpl`` that the observed points look most like."""
    return int(np.argmax([float(colour.similarity_to_rgb(lab, c).mean()) for c in tpl.colour_rgbs]))


def _other_colours(command: Command, m: Any, verdicts: list, proposals: list, bank: Any,
                   min_semantic: float) -> tuple[str, ...]:
    """The colours (of those the library gives the object) in which the named object is seen,
    when it is not seen in the colour the command said."""
    found: list[str] = []
    for v in verdicts:
        name = m.target_object_per_proposal[v.proposal_index]
        if v.s_sem < min_semantic or v.best_object != name or name not in command.target.object_names \
                or (m.excluded and m.excluded[v.proposal_index]):
            continue
        tpl = bank[name]
        if not tpl.colour_names:
            continue
        found.append(tpl.colour_names[_nearest_declared_colour(proposals[v.proposal_index].lab, tpl)])
    said = {colour.canonical(c) for c in command.target.colours}
    return tuple(sorted(set(found) - said))


def _look_alikes(command: Command, m: Any, verdicts: list, best: int, runner: int, best_score: float,
                 runner_score: float, target_object: str) -> bool:
    """Two instances of the same object that the command cannot tell apart ("the red apple", two red apples).

    Their scores may still differ (one is seen more fully, so its shape fits
    better), but nothing the user said prefers it: ask back instead of guessing.
    A relation or a selector ("left of the mug", "the second", "the biggest")
    is what tells them apart, so then the ranking stands.
    """
    if command.relation is not None or command.selector is not None:
        return False
    if m.target_object_per_proposal[runner] != target_object:
        return False
    appe = {v.proposal_index: v.s_appe for v in verdicts}
    return appe.get(runner, 0.0) >= 0.8 * appe.get(best, 0.0) and runner_score >= 0.85 * best_score
