"""Symmetry handling: poses the view cannot tell apart by their fit alone.

A partly hidden box whose visible corner also fits a quarter turn away: a pose that puts model
surface where the camera sees through, explains under 90 % of the seen points, or reaches in
under another object's seen top tries the quarter turns, slid over a small grid, and keeps the
better one (``turn_doubtful``). Symmetric objects need no special case: their equivalent
hypotheses score the same, and errors are measured modulo symmetry.

A nearly round object with one feature (a mug: its handle; ``SpinAxis`` in the template) is
turned about its own axis in fine steps instead (``sweep_both_ways``): the body fits every yaw,
the handle seen in the depth image (or the space it cannot be in) picks it. A hidden handle
leaves an arc of yaws the view cannot tell apart; the pose takes its middle and reports its width.

An object lying with both ends seen edge-on (a mug on its side across the view: mouth and base look
alike from there) also fits turned end to end (``half_turn``): half a turn about the table's normal
through its box centre, refined, and for a template with a spin axis swept about it (the handle,
which the turn moved to its other side). The better of the two is the pose; the other, when it
scores within ``PoseOptions.occupied_tie`` and puts the surface elsewhere, is reported with it as a
pose the view cannot rule out (``ObjectPose.alternatives``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from saygrasp.core.camera import RGBDFrame
from saygrasp.core.transforms import invert, make_transform, turn_about
from saygrasp.perception.pose_options import PoseOptions
from saygrasp.perception.pose_refine import icp
from saygrasp.perception.pose_score import Candidate, Columns, make_candidate, with_occupied
from saygrasp.perception.pose_view import feature_in_view, points_at
from saygrasp.perception.result import TablePlane
from saygrasp.perception.templates import ObjectTemplate, SpinAxis

SpinLine = tuple[NDArray, NDArray, SpinAxis]  # a spin axis in the world: (point, unit direction, the template's axis)


def turn_doubtful(best: Candidate, most: Candidate, P: NDArray, Pd: NDArray, Pw: NDArray, tpl: ObjectTemplate,
                  tree: cKDTree, table: TablePlane, frame: RGBDFrame, depth: NDArray, o: PoseOptions,
                  columns: Columns | None) -> Candidate:
    """Turn the best, and the one that explains the most seen points when that is another (a
    partly hidden box seen at the right face, a quarter turn off, pokes into free space and can
    lose to a wrong resting pose that explains fewer points); the better of all."""
    bases = [best] + ([most] if most.fitness > best.fitness + 0.02 else [])
    for b in bases:
        c = _try_quarter_turns(b, P, Pd, Pw, tpl, tree, table, frame, depth, o, columns)
        if c.beats(best, o.occupied_tie):
            best = c
    return best


def _try_quarter_turns(best: Candidate, P: NDArray, Pd: NDArray, Pw: NDArray, tpl: ObjectTemplate, tree: cKDTree,
                       table: TablePlane, frame: RGBDFrame, depth: NDArray, o: PoseOptions,
                       columns: Columns | None) -> Candidate:
    """A partly hidden box fits its visible corner at two yaws a quarter turn apart; the wrong one
    pokes out into space the camera sees to be empty (``best`` has a high violation), leaves
    seen points unexplained (a low fitness), or reaches in under the occluder's top. Turn the pose
    a quarter either way about the seen part, slide it over a small grid, refine the two best starts
    (the better one returned, ``Candidate.beats``)."""
    pivot = P.mean(axis=0)
    steps = np.arange(-2, 3) * o.quarter_turn_step_m
    normal = table.normal / np.linalg.norm(table.normal)
    u = np.cross(normal, [1.0, 0.0, 0.0] if abs(normal[0]) < 0.9 else [0.0, 1.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(normal, u)
    starts = []
    for sign in (1.0, -1.0):
        turn = turn_about(sign * np.pi / 2 * normal, pivot)
        for a in steps:
            for b in steps:
                Ts = make_transform(np.eye(3), a * u + b * v) @ turn @ best.T
                starts.append(make_candidate(Ts, Pd, tpl, tree, frame, depth, o, columns))
    starts.sort(key=lambda c: -c.score)
    for c in starts[:2]:
        Tc = icp(Pd, Pw, tpl, tree, c.T, o.icp_iters, planar_axis=table.normal)
        cand = make_candidate(Tc, Pd, tpl, tree, frame, depth, o, columns)
        if cand.beats(best, o.occupied_tie):
            best = cand
    return best


def half_turn(best: Candidate, Pd: NDArray, Pw: NDArray, tpl: ObjectTemplate, tree: cKDTree, table: TablePlane,
              frame: RGBDFrame, depth: NDArray, o: PoseOptions, columns: Columns | None) -> Candidate:
    """The best pose turned end to end (see the module doc), refined."""
    normal = table.normal / np.linalg.norm(table.normal)
    pivot = best.T[:3, :3] @ tpl.box.center + best.T[:3, 3]
    T = turn_about(np.pi * normal, pivot) @ best.T
    T = icp(Pd, Pw, tpl, tree, T, o.icp_iters, planar_axis=table.normal)
    return spun(make_candidate(T, Pd, tpl, tree, frame, depth, o, columns), Pd, Pw, tpl, tree, table, frame, depth, o,
                columns)


def spun(c: Candidate, Pd: NDArray, Pw: NDArray, tpl: ObjectTemplate, tree: cKDTree, table: TablePlane,
         frame: RGBDFrame, depth: NDArray, o: PoseOptions, columns: Columns | None) -> Candidate:
    """``c`` swept about the template's spin axes however they lie (a mug on its side: the handle's roll about
    the body), where that scores better."""
    for a in tpl.spin_axes:
        d = c.T[:3, :3] @ a.direction
        swept, _ = _spin_sweep(c, (c.T[:3, :3] @ a.point + c.T[:3, 3], d / np.linalg.norm(d), a), Pd, Pw, tpl, tree,
                               table, frame, depth, o)
        if swept.score > c.score:
            c = with_occupied(swept, tpl, columns, o)
    return c


def other_place(a: NDArray, b: NDArray, tpl: ObjectTemplate, away_m: float, share: float) -> bool:
    """Whether poses ``a`` and ``b`` put part of the model's surface in different places: at least ``share``
    of it more than ``away_m`` from the other's (a mug's base where the other has its mouth), not one pose
    of a symmetric shape twice."""
    pa = tpl.points @ a[:3, :3].T + a[:3, 3]
    pb = tpl.points @ b[:3, :3].T + b[:3, 3]
    return float((cKDTree(pb).query(pa)[0] > away_m).mean()) >= share


def spin_axis_world(T: NDArray, tpl: ObjectTemplate, normal: NDArray) -> SpinLine | None:
    """The template's spin axis that stands upright in pose ``T`` (point, direction, axis), if any."""
    for a in tpl.spin_axes:
        d = T[:3, :3] @ a.direction
        if abs(float(d @ normal)) > 0.97:
            return T[:3, :3] @ a.point + T[:3, 3], d / np.linalg.norm(d), a
    return None


def sweep_both_ways(best: Candidate, spin: SpinLine, tried: list[Candidate], Pd: NDArray, Pw: NDArray,
                    tpl: ObjectTemplate, tree: cKDTree, table: TablePlane, frame: RGBDFrame, depth: NDArray,
                    o: PoseOptions) -> tuple[Candidate, float]:
    """The spin sweep from the best pose and from the best one the other way up (a mug upright or
    upside down): before the sweep a wrong yaw leaves the handle's points unexplained, so the wrong
    way up with the handle in place could win (an upright white mug behind a soda bottle: 0.74
    upside down against 0.70 upright before the sweep, 0.87 after it). The better one and its arc."""
    up = spin[1]
    other = [c for c in tried if float((c.T[:3, :3] @ spin[2].direction) @ up) < -0.9]
    best, spread = _spin_sweep(best, spin, Pd, Pw, tpl, tree, table, frame, depth, o)
    if other:
        start = max(other, key=lambda c: c.score)
        axis = spin_axis_world(start.T, tpl, table.normal)
        if axis is not None:
            alt, alt_spread = _spin_sweep(start, axis, Pd, Pw, tpl, tree, table, frame, depth, o)
            if alt.score > best.score:
                best, spread = alt, alt_spread
    return best, spread


def _spin_sweep(best: Candidate, axis: SpinLine, Pd: NDArray, Pw: NDArray, tpl: ObjectTemplate, tree: cKDTree,
                table: TablePlane, frame: RGBDFrame, depth: NDArray, o: PoseOptions) -> tuple[Candidate, float]:
    """Yaw of a nearly round object (a mug) about its own axis, from its one feature (the handle).

    The body fits every yaw equally, so only the feature tells. Evidence per yaw: the seen
    points explained (fitness), plus the share of the feature that the depth image shows at
    its place, less the share that the camera sees through. Every ``spin_steps``-th of a turn
    is tried; the yaws within ``spin_margin`` of the best evidence form an arc. A seen handle
    makes it one or a few steps wide (then searched finer); a hidden one can sit anywhere
    behind the body or an occluder, so the pose takes the arc's middle (the least wrong guess)
    and the arc's width is returned as what the view cannot tell.
    Returns the refined candidate and the arc's width in degrees.
    """
    p0, d, spin = axis
    n = o.spin_steps
    step = 2 * np.pi / n

    def turned(theta: float) -> NDArray:
        return turn_about(theta * d, p0) @ best.T

    evidence = _feature_evidence(best.T, spin, turned, Pd, tpl, table, frame, depth, o)
    e = evidence(np.arange(n) * step)
    good = np.flatnonzero(e >= e.max() - o.spin_margin)
    if len(good) == n:
        return best, 360.0  # nothing in the view tells the yaw: keep it
    start, length = _arc(good, n)
    centre = (start + (length - 1) / 2) * step  # the arc's middle, the yaw least far from any of them
    if length <= 3:
        # A narrow arc: the feature is seen. Find its yaw to a tenth of a step.
        fine = centre + np.linspace(-step, step, 21)
        ef = evidence(fine)
        top = np.flatnonzero(ef >= ef.max() - 0.02)  # the depth test is a few degrees tolerant: its plateau's middle
        centre = float(fine[(top.min() + top.max()) // 2])
    T = turned(centre)
    if length <= 3:
        T = _fit_seen_feature(T, spin, Pd, Pw, tpl, tree, table, frame, depth, step, o)
    out = make_candidate(T, Pd, tpl, tree, frame, depth, o)
    if good[0] == 0:
        # The pose it started from is one the view cannot tell from this one: the model's score
        # is the better of the two (the residual of a turned, sparsely sampled model moves by a
        # few tenths of a millimetre, and the score's tightness term with it).
        out = replace(out, score=max(out.score, best.score))
    return out, float(np.degrees(length * step))


def _feature_evidence(T0: NDArray, spin: SpinAxis, turned: Callable[[float], NDArray], Pd: NDArray,
                      tpl: ObjectTemplate, table: TablePlane, frame: RGBDFrame, depth: NDArray,
                      o: PoseOptions) -> Callable[[NDArray], NDArray]:
    """The evidence for each yaw ``turned`` gives (``_spin_sweep``), as a function of the yaws. A feature
    turned into the table (about a lying axis) counts as seen through: the table is in front of it."""
    F, Fn = tpl.points[spin.feature], tpl.normals[spin.feature]
    # The body turns onto itself, so the seen points it explains are the same at every yaw:
    # only the rest (the handle's, if seen) are matched again, against the feature alone.
    Ti = invert(T0)
    body = cKDTree(tpl.points[~spin.feature]).query(Pd @ Ti[:3, :3].T + Ti[:3, 3])[0] < o.inlier_m
    rest, feature = Pd[~body], cKDTree(F)

    def evidence(thetas: NDArray) -> NDArray:
        Ts = [turned(float(a)) for a in thetas]
        fit = np.full(len(Ts), float(body.mean()))
        if len(rest):
            for k, T in enumerate(Ts):
                Tk = invert(T)
                fit[k] += (feature.query(rest @ Tk[:3, :3].T + Tk[:3, 3])[0] < o.inlier_m).sum() / len(Pd)
        pf = np.concatenate([F @ T[:3, :3].T + T[:3, 3] for T in Ts])
        nf = np.concatenate([Fn @ T[:3, :3].T for T in Ts])
        seen, through = feature_in_view(pf, nf, frame, depth, o.spin_free_space_tol_m, o.spin_seen_tol_m)
        seen_share = seen.reshape(len(Ts), -1).mean(axis=1)
        # A seen handle shows ~half its samples (its camera side); a few points that happen to
        # lie at some surface's depth (the body's outline, a neighbour) are no sighting.
        seen_share = np.where(seen_share >= o.spin_seen_floor, seen_share, 0.0)
        through = through | (table.signed_height(pf) < -o.spin_free_space_tol_m)
        return fit + seen_share - through.reshape(len(Ts), -1).mean(axis=1)

    return evidence


def _arc(good: NDArray, n: int) -> tuple[int, int]:
    """(first step, length in steps) of the smallest arc that holds every equally likely yaw
    ``good`` of ``n`` steps: the complement of the widest gap between them (a hidden handle may
    leave two arcs, one either side of straight behind)."""
    gaps = (np.roll(good, -1) - good) % n
    gaps[gaps == 0] = n  # a single yaw
    i = int(np.argmax(gaps))
    return int(good[(i + 1) % len(good)]), int(n - gaps[i] + 1)


def _fit_seen_feature(T: NDArray, spin: SpinAxis, Pd: NDArray, Pw: NDArray, tpl: ObjectTemplate, tree: cKDTree,
                      table: TablePlane, frame: RGBDFrame, depth: NDArray, step: float, o: PoseOptions) -> NDArray:
    """ICP fits the seen handle closely, with the handle's points from the depth image added
    (the segmenter may have cut the handle off the proposal: ICP on the body alone cannot tell
    the yaw and drifts it). Should it still turn far, the turned pose stands (the turn is about
    the body's own axis: the body stays where the refinement put it)."""
    F, Fn = tpl.points[spin.feature], tpl.normals[spin.feature]
    extra = points_at(F @ T[:3, :3].T + T[:3, 3], Fn @ T[:3, :3].T, frame, depth, 2 * o.spin_seen_tol_m)
    Q = np.concatenate([Pd, extra])
    Qw = np.concatenate([Pw, np.full(len(extra), float(np.mean(Pw)))])
    Tc = icp(Q, Qw, tpl, tree, T, o.icp_iters, planar_axis=table.normal)
    if _angle_between(Tc[:3, :3] @ spin.direction, T[:3, :3] @ spin.direction) < 2.0 and \
            _angle_between(Tc[:3, 0], T[:3, 0]) < np.degrees(step) / 2:
        return Tc
    return T


def _angle_between(a: NDArray, b: NDArray) -> float:
    c = float(a @ b / (np.linalg.norm(a) * np.linalg.norm(b)))
    return float(np.degrees(np.arccos(np.clip(c, -1.0, 1.0))))
