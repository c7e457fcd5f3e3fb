"""Gripper-vs-points checks for a batch of grasp candidates, all vectorised.

Every candidate is a TCP pose (``core/gripper.py`` frame: z approach, y
closing, x = y cross z). Points are moved into every candidate's TCP frame at
once, as three (C, N) coordinate arrays, and each test is then an axis-aligned
comparison there, run only on the candidates that survived the tests before it:

* the *closing column* (the fingers' x and z ranges) tells which object points
  the fingers will squeeze: the closing width (re-centred so both fingers arrive
  together), whether both pads touch the model at its widest point, and whether
  the contact normals lie inside the friction cone;
* the *envelope* (both fingers at the chosen opening plus the palm, each swept
  back along -z by the pre-grasp distance, because the hand travels in from
  there) must hold no object point outside the squeezed part;
* the lowest corner of the swept envelope, and of the wrist behind the palm,
  must stay above the table;
* last, the envelope must keep a clearance from every obstacle point, the gap
  the fingers close through included, and (given them) from the motion
  planner's obstacle boxes (``planner_boxes.py``): a candidate refused as
  ``hits_scene`` would fit the object and clear the table, only a neighbour is
  in the way.

The fingers open ``approach_clearance`` wider than the object on each side;
where that hand would hit the object, the table or a neighbour, they open only
``tight_clearance`` wider (a ring's hole, a tube lying on the table, a 2 cm gap
between packed objects).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from saygrasp.core.gripper import GripperGeometry
from saygrasp.core.pose import OrientedBox
from saygrasp.core.table_edge import TableEdge
from saygrasp.grasp.edge import clear_of_table
from saygrasp.grasp.envelope import Envelope
from saygrasp.grasp.planner_boxes import PlannerBoxes, hits_boxes

# Reasons a candidate is rejected; refusal.py turns the dominant one into a sentence.
REASONS = ("no_contact", "one_sided", "too_wide", "slips", "hits_object", "hits_scene", "hits_table", "from_below")


def to_tcp_frames(T_world_tcp: NDArray, points: NDArray) -> tuple[NDArray, NDArray, NDArray]:
    """Coordinates of N points in each of C candidates' TCP frames, ``R^T (p - t)``, as three
    contiguous (C, N) float32 arrays X, Y, Z (one small matrix product each)."""
    R = T_world_tcp[:, :3, :3]
    t = T_world_tcp[:, :3, 3]
    # A contiguous (3, N) operand: numpy's matmul falls off BLAS (200x slower) for a transposed view.
    PT = np.ascontiguousarray(points.T, dtype=np.float32)
    out = []
    for k in range(3):
        axis = R[:, :, k]  # (C, 3): TCP axis k in the world
        offset = np.einsum("cj,cj->c", axis, t)
        out.append((axis.astype(np.float32) @ PT) - offset[:, None].astype(np.float32))
    return out[0], out[1], out[2]


def split_scene_points(
    scene_points: NDArray, target_surface: NDArray, tolerance: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Split observed points into (target, obstacles): within ``tolerance`` of the posed mesh = target.

    Perception hands over everything it saw above the table; the target's own
    points must not count as obstacles, or every grasp would "collide".
    """
    if len(scene_points) == 0:
        empty = np.zeros((0, 3))
        return empty, empty
    dist, _ = cKDTree(target_surface).query(scene_points, k=1, distance_upper_bound=tolerance)
    near = np.isfinite(dist)
    return scene_points[near], scene_points[~near]


def voxel_downsample(points: NDArray, voxel: float) -> NDArray[np.float64]:
    """One point per occupied voxel (the first seen), to bound the cost of the batch checks."""
    if len(points) == 0:
        return points.reshape(0, 3)
    keys = np.floor(points / voxel).astype(np.int64)
    keys -= keys.min(axis=0)
    # One int64 key per voxel (21 bits an axis: 8 km at 4 mm) makes np.unique 1-D and fast.
    flat = (keys[:, 0] << 42) | (keys[:, 1] << 21) | keys[:, 2]
    _, first = np.unique(flat, return_index=True)
    return points[np.sort(first)]


def voxel_centres(points: NDArray, voxel: float) -> NDArray[np.float64]:
    """The centres of the occupied voxels: every input point is within half a voxel diagonal of one."""
    if len(points) == 0:
        return points.reshape(0, 3)
    keys = np.floor(points / voxel).astype(np.int64)
    lo = keys.min(axis=0)
    keys -= lo
    flat = np.unique((keys[:, 0] << 42) | (keys[:, 1] << 21) | keys[:, 2])
    cells = np.stack([flat >> 42, (flat >> 21) & 0x1FFFFF, flat & 0x1FFFFF], axis=1) + lo
    return (cells + 0.5) * voxel


@dataclass(frozen=True)
class CheckResult:
    """Per-candidate outcome of the checks (arrays of length C).

    ``T_world_tcp`` is re-centred along the closing axis so that the object sits
    midway between the pads (a symmetric gripper would otherwise push it).
    ``reason`` is "" for a feasible candidate, else one of ``REASONS``.
    """

    T_world_tcp: NDArray[np.float64]
    width: NDArray[np.float64]
    opening: NDArray[np.float64]
    reason: NDArray[np.str_]
    pad_coverage: NDArray[np.float64]  # min over both pads of the share of pad cells in contact
    normal_alignment: NDArray[np.float64]  # mean |n . closing axis| of the mesh points at the contacts
    clearance: NDArray[np.float64]  # distance from the envelope to the nearest obstacle or the table (capped)
    contact_points: NDArray[np.float64]  # (C, 2, 3) world, centre of each pad's contact patch


def _masked_extremes(y: NDArray, mask: NDArray) -> tuple[NDArray, NDArray, NDArray]:
    """Per-row max and min of ``y`` over ``mask`` (0 where the mask is empty), and whether any point was in it."""
    any_in = mask.any(axis=1)
    y_max = np.where(mask, y, -np.inf).max(axis=1)
    y_min = np.where(mask, y, np.inf).min(axis=1)
    return np.where(any_in, y_max, 0.0), np.where(any_in, y_min, 0.0), any_in



@dataclass
class _Outcome:
    """Per-candidate results filled in stage by stage; a candidate keeps the first reason it is refused for."""

    reason: NDArray  # "" while feasible (object array: reasons are short strings)
    pad_coverage: NDArray[np.float64]
    normal_alignment: NDArray[np.float64]
    clearance: NDArray[np.float64]
    contact_points: NDArray[np.float64]

    @classmethod
    def start(cls, C: int, clearance_cap: float) -> _Outcome:
        return cls(np.full(C, "", dtype=object), np.zeros(C), np.full(C, 0.5), np.full(C, clearance_cap),
                   np.full((C, 2, 3), np.nan))

    def reject(self, rows: NDArray, mask: NDArray, why: str) -> None:
        """Reject ``rows[mask]`` (rows: candidate indices of the current subset)."""
        r = rows[mask]
        r = r[self.reason[r] == ""]
        self.reason[r] = why

    def alive(self) -> NDArray[np.int64]:
        return np.nonzero(self.reason == "")[0]


def check_candidates(
    T_world_tcp: NDArray,
    gripper: GripperGeometry,
    target_points: NDArray,
    target_normals: NDArray,
    obstacle_points: NDArray,
    table_height: float,
    *,
    width_margin: float,
    approach_clearance: float,
    table_clearance: float,
    obstacle_clearance: float,
    pregrasp: float,
    friction: float = 0.5,
    contact_band: float = 0.002,
    normal_band: float = 0.0015,
    min_pad_points: int = 3,
    clearance_cap: float = 0.03,
    target_margin: float = 0.002,
    tight_clearance: float = 0.006,
    wrist: tuple[float, float] = (0.06, 0.16),
    width_slack: float = 0.0,
    box: OrientedBox | None = None,
    recentre: bool = True,
    planner_boxes: PlannerBoxes | None = None,
    table_edge: TableEdge | None = None,
) -> CheckResult:
    """Run contact, width, friction, collision and table checks on C candidates at once.

    ``target_normals`` holds outward normals for the mesh samples and NaN for
    observed points (which have none). Each stage works only on the candidates
    still alive, so the expensive tests run on few rows. ``planner_boxes``: the motion
    planner's obstacles; a hand that would come within their clearance is ``hits_scene`` too.
    ``table_edge``: a seen edge of the table; beyond it the hand may reach below the top (``grasp/edge.py``).
    """
    T = np.array(T_world_tcp, dtype=float, copy=True)
    C = len(T)
    out = _Outcome.start(C, clearance_cap)
    # 1. Width between the fingers, re-centred on the squeezed part (T is moved in place).
    X, Y, Z, between, width, opening = _closing_width(
        out, T, gripper, target_points, approach_clearance, width_margin, target_margin, width_slack, box, recentre)
    # 2. Both pads touch the model, inside the friction cone.
    _pad_contacts(out, T, X, Y, Z, between, gripper, target_normals, contact_band, normal_band, min_pad_points, friction)
    # 3. The open fingers and the palm, swept in from the pre-grasp pose, miss the object (may narrow ``opening``).
    _object_hits(out, X, Y, Z, width, opening, gripper, pregrasp, target_margin, tight_clearance, approach_clearance)
    # Where the wide opening does not fit (the table, a neighbour), the fingers open only
    # tight_clearance wider than the object on each side: as wide as the room allows.
    tight = np.minimum(opening, np.where(np.isfinite(width), width, 0.0) + 2 * tight_clearance)
    # 4. The lowest corner of the swept hand (and the wrist behind it) stays above the table.
    above = _table_gap(out, T, opening, tight, gripper, pregrasp, wrist, table_height, table_clearance)
    if table_edge is not None:
        low = np.nonzero((above < table_clearance) & (out.reason == ""))[0]
        past = clear_of_table(T[low], opening[low], gripper, pregrasp, wrist, table_edge, table_clearance)
        above[low[past]] = table_clearance
    out.reject(np.arange(C), above < table_clearance, "hits_table")
    # 5. ... and the hand keeps obstacle_clearance from everything else.
    _scene_clearance(out, T, opening, tight, gripper, pregrasp, obstacle_points, obstacle_clearance)
    if planner_boxes is not None and len(planner_boxes):
        alive = out.alive()
        out.reject(alive, hits_boxes(T[alive], opening[alive], gripper, pregrasp, planner_boxes), "hits_scene")
    clearance = np.minimum(out.clearance, np.maximum(above, 0.0))
    return CheckResult(
        T_world_tcp=T,
        width=width,
        opening=opening,
        reason=out.reason.astype(str),
        pad_coverage=out.pad_coverage,
        normal_alignment=out.normal_alignment,
        clearance=clearance,
        contact_points=out.contact_points,
    )


def _closing_width(
    out: _Outcome, T: NDArray[np.float64], gripper: GripperGeometry, target_points: NDArray, approach_clearance: float,
    width_margin: float, target_margin: float, width_slack: float, box: OrientedBox | None, recentre: bool,
) -> tuple[NDArray, NDArray, NDArray, NDArray[np.bool_], NDArray[np.float64], NDArray[np.float64]]:
    """The squeezed width and the opening; refuses from_below, no_contact, too_wide.

    Returns the target points in every (re-centred) TCP frame, which of them lie between the
    fingers, the width and the opening."""
    C = len(T)
    half_fw = gripper.finger_width / 2.0
    z_hi = gripper.pad_depth / 2.0
    z_lo = z_hi - gripper.finger_length
    reach = gripper.max_opening / 2.0
    X, Y, Z = to_tcp_frames(T, target_points)
    # The column the fingers sweep when closing, grown by target_margin: with samples a few mm
    # apart, a part just outside the finger's edge may be the first thing it touches.
    in_col = (np.abs(X) <= half_fw + target_margin) & (Z >= z_lo - target_margin) & (Z <= z_hi)
    between = in_col & (np.abs(Y) <= reach)
    y_max, y_min, any_between = _masked_extremes(Y, between)
    shift = (y_max + y_min) / 2.0 if recentre else np.zeros(C)  # so both fingers arrive together
    T[:, :3, 3] += shift[:, None] * T[:, :3, 1]
    Y -= shift[:, None].astype(np.float32)
    between = in_col & (np.abs(Y) <= reach)
    y_max, y_min, any_between = _masked_extremes(Y, between)
    width = np.where(any_between, y_max - y_min, np.inf)
    opening = np.minimum(gripper.max_opening, np.where(any_between, y_max - y_min, 0.0) + 2 * approach_clearance)
    rows = np.arange(C)
    out.reject(rows, T[:, 2, 2] > 0.25, "from_below")  # approach pointing up: the arm cannot come from under the table
    out.reject(rows, ~any_between, "no_contact")
    # width_slack: sparse samples miss a curved wall's extreme by up to about half their spacing;
    # the object's box along the closing axis bounds the width from above (flat sides are exact).
    width_check = width + width_slack
    if box is not None:
        width_check = np.minimum(width_check, 2.0 * np.abs(T[:, :3, 1] @ box.R) @ box.half_extents)
    out.reject(rows, width_check > gripper.max_opening - width_margin, "too_wide")
    return X, Y, Z, between, width, opening


def _pad_contacts(
    out: _Outcome, T: NDArray[np.float64], X: NDArray, Y: NDArray, Z: NDArray, between: NDArray[np.bool_],
    gripper: GripperGeometry, target_normals: NDArray, contact_band: float, normal_band: float, min_pad_points: int,
    friction: float,
) -> None:
    """Both pads touch the model within contact_band of its widest point between the fingers
    (else the finger meets the object above the pad first); the model, not the noisy observed
    points, sets the extremes. Refuses one_sided and slips; fills pad coverage, normal alignment
    and the contact points."""
    alive = out.alive()
    if not len(alive):
        return
    half_fw = gripper.finger_width / 2.0
    half_pad = gripper.pad_depth / 2.0
    has_n = np.isfinite(target_normals[:, 0])
    Xa, Ya, Za, ba = X[alive], Y[alive], Z[alive], between[alive]
    in_pad = ba & (np.abs(Za) <= half_pad)
    ref = ba & has_n[None, :] if has_n.any() else ba
    yr_max, yr_min, _ = _masked_extremes(Ya, ref)
    near_pos = in_pad & (Ya >= (yr_max - contact_band)[:, None])
    near_neg = in_pad & (Ya <= (yr_min + contact_band)[:, None])
    out.reject(alive, (near_pos.sum(axis=1) < min_pad_points) | (near_neg.sum(axis=1) < min_pad_points), "one_sided")
    if has_n.any():
        _contact_normals(out, alive, T, Ya, in_pad, target_normals, has_n, normal_band, friction)
    # Pad coverage (occupied cells of a 4 x 4 grid over each pad face) and contact centres,
    # only at the few contact points.
    cov = []
    for k, near in enumerate((near_pos, near_neg)):
        ci, ni = np.nonzero(near)
        cx = np.clip(((Xa[ci, ni] + half_fw) * (4.0 / gripper.finger_width)).astype(np.int64), 0, 3)
        cz = np.clip(((Za[ci, ni] + half_pad) * (4.0 / gripper.pad_depth)).astype(np.int64), 0, 3)
        occ = np.zeros((len(alive), 16), dtype=bool)
        occ[ci, cx * 4 + cz] = True
        cov.append(occ.mean(axis=1))
        cnt = np.maximum(np.bincount(ci, minlength=len(alive)), 1)
        local = np.stack([np.bincount(ci, V[ci, ni], minlength=len(alive)) / cnt for V in (Xa, Ya, Za)], axis=1)
        out.contact_points[alive, k] = np.einsum("cij,cj->ci", T[alive, :3, :3], local) + T[alive, :3, 3]
    out.pad_coverage[alive] = np.minimum(cov[0], cov[1])


def _contact_normals(
    out: _Outcome, alive: NDArray[np.int64], T: NDArray[np.float64], Ya: NDArray, in_pad: NDArray[np.bool_],
    target_normals: NDArray, has_n: NDArray[np.bool_], normal_band: float, friction: float,
) -> None:
    """Contact normal per pad: the vector mean of the model normals within normal_band of the
    model's extreme in the pad patch (on a thin cylinder it is the normal where the flat pad
    touches); it must lie in the friction cone around the closing axis."""
    Nm = target_normals[has_n]
    Ym, pad_m = Ya[:, has_n], in_pad[:, has_n]
    ym_max, ym_min, any_m = _masked_extremes(Ym, pad_m)
    aligns = []
    for near, sign in (
        (pad_m & (Ym >= (ym_max - normal_band)[:, None]), 1.0),
        (pad_m & (Ym <= (ym_min + normal_band)[:, None]), -1.0),
    ):
        m = near.astype(np.float64) @ Nm  # (A, 3) summed normals
        norm = np.linalg.norm(m, axis=1)
        ok_n = any_m & (norm > 1e-9)
        dot = sign * (m * T[alive, :3, 1]).sum(axis=1) / np.maximum(norm, 1e-9)
        aligns.append(np.where(ok_n, dot, np.nan))
    align = np.fmin(aligns[0], aligns[1])
    # No model point on a pad: the contact rests on depth noise alone (a 4 mm flat object).
    out.reject(alive, np.isnan(align), "one_sided")
    out.reject(alive, align < np.cos(np.arctan(friction)), "slips")
    out.normal_alignment[alive] = np.where(np.isnan(align), 0.5, align)


def _object_hits(
    out: _Outcome, X: NDArray, Y: NDArray, Z: NDArray, width: NDArray[np.float64], opening: NDArray[np.float64],
    gripper: GripperGeometry, pregrasp: float, target_margin: float, tight_clearance: float, approach_clearance: float,
) -> None:
    """The open fingers and the palm, swept in from the pre-grasp pose, miss the object (grown by
    target_margin for sparse samples), else hits_object; ``opening`` narrows where that helps."""
    alive = out.alive()
    if not len(alive):
        return
    env = Envelope.of(gripper, opening[alive], pregrasp)
    hit = env.contains(X[alive], Y[alive], Z[alive], target_margin).any(axis=1)
    if hit.any() and tight_clearance < approach_clearance:
        # Small features (a scissors ring, a mug handle's hole) leave no room for the wide
        # opening: try again opened only tight_clearance wider than the object on each side.
        h = alive[hit]
        tight = np.minimum(opening[h], np.where(np.isfinite(width[h]), width[h], 0.0) + 2 * tight_clearance)
        env_t = Envelope.of(gripper, tight, pregrasp)
        still = env_t.contains(X[h], Y[h], Z[h], target_margin).any(axis=1)
        opening[h[~still]] = tight[~still]
        hit[np.nonzero(hit)[0][~still]] = False
    out.reject(alive, hit, "hits_object")


def _table_gap(
    out: _Outcome, T: NDArray[np.float64], opening: NDArray[np.float64], tight: NDArray[np.float64],
    gripper: GripperGeometry, pregrasp: float, wrist: tuple[float, float], table_height: float, table_clearance: float,
) -> NDArray[np.float64]:
    """(C,) height of the swept hand's lowest corner above the table; a live candidate that is too
    low at its opening but not at ``tight`` gets the tight opening (``opening`` is changed in place)."""
    above = Envelope.of(gripper, opening, pregrasp, wrist).lowest_point(T) - table_height
    low = np.nonzero((above < table_clearance) & (out.reason == "") & (tight < opening))[0]
    if len(low):
        above_t = Envelope.of(gripper, tight[low], pregrasp, wrist).lowest_point(T[low]) - table_height
        fits = above_t >= table_clearance
        opening[low[fits]] = tight[low[fits]]
        above[low] = np.maximum(above[low], above_t)
    return above


def _scene_clearance(
    out: _Outcome, T: NDArray[np.float64], opening: NDArray[np.float64], tight: NDArray[np.float64],
    gripper: GripperGeometry, pregrasp: float, obstacle_points: NDArray, obstacle_clearance: float,
) -> None:
    """The hand keeps obstacle_clearance from every obstacle point, the gap the fingers close through
    included; a hand that does not, opened wide, is tried at the ``tight`` opening. Last, so that
    "hits_scene" means the grasp fits the object and clears the table, and only a neighbour is in
    the way (the refusal can then say so)."""
    alive = out.alive()
    if len(alive) and len(obstacle_points):
        env = Envelope.of(gripper, opening[alive], pregrasp)
        d = env.distance(*to_tcp_frames(T[alive], obstacle_points)).min(axis=1)
        retry = np.nonzero((d <= obstacle_clearance) & (tight[alive] < opening[alive]))[0]
        if len(retry):
            rows = alive[retry]
            env_t = Envelope.of(gripper, tight[rows], pregrasp)
            d_t = env_t.distance(*to_tcp_frames(T[rows], obstacle_points)).min(axis=1)
            narrower = d_t > obstacle_clearance
            opening[rows[narrower]] = tight[rows[narrower]]
            d[retry] = np.maximum(d[retry], d_t)
        out.reject(alive, d <= obstacle_clearance, "hits_scene")
        out.clearance[alive] = np.minimum(out.clearance[alive], d)
