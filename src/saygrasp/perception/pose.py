"""6D pose by registering the CAD model to the chosen instance (WSGS eq. 8-11).

Hypotheses come from the table prior: the object rests on the found plane in
one of its stable poses, at one of several yaws. Each hypothesis is refined
by rounds of the dual-softmax soft assignment of eq. 9 between observed and
model points (the attention of eq. 8 combines per-point geometric features,
distance, and a background slot for points that belong to something else),
and a weighted SVD (eq. 10) restricted to yaw and translation, with weights
W = alpha * geometric + beta * semantic similarity (eq. 11; the semantic
channel is how well each observed point's colour matches the commanded /
recognised colour, so points of a touching neighbour count less).

The best hypotheses are verified against the depth image (model surface that
would hide what the camera actually sees is penalised) and refined by
point-to-plane ICP of the observed points onto the model (observed -> model,
then inverted: every observed point has a partner on the complete model, not
the reverse). A pose that still puts model surface where the camera sees
through, explains under 90 % of the seen points, or (partly hidden) reaches in
under another object's seen top (a partly hidden box whose visible corner also
fits a quarter turn away), tries the quarter turns, slid over a small grid, and
keeps the better one. Symmetric objects need no special case here: their equivalent
hypotheses score the same, and errors are measured modulo symmetry.

A nearly round object with one feature (a mug: its handle; ``SpinAxis`` in the
template) is turned about its own axis in fine steps instead: the body fits every
yaw, the handle seen in the depth image (or the space it cannot be in) picks it.
A hidden handle leaves an arc of yaws the view cannot tell apart; the pose takes
its middle and reports its width (``PoseEstimate.yaw_spread_deg``).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray
from scipy.ndimage import binary_dilation
from scipy.spatial import cKDTree

from saygrasp.core.camera import CameraIntrinsics, RGBDFrame
from saygrasp.core.pose import ObjectPose
from saygrasp.core.transforms import invert, make_transform, rot_z, rotvec_to_matrix
from saygrasp.perception import colour
from saygrasp.perception.bbox import posed_box
from saygrasp.perception.result import Proposal, TablePlane
from saygrasp.perception.templates import ObjectTemplate, SpinAxis


@dataclass(frozen=True)
class PoseOptions:
    n_yaw: int = 6
    n_obs: int = 100  # observed points in the soft-assignment rounds
    n_model: int = 160
    rounds: int = 5
    sigma_start: float = 0.02
    sigma_end: float = 0.004
    feature_sigma: float = 0.25
    tau: float = 1.0  # temperature of eq. 9 (logits are already scaled by the sigmas)
    alpha: float = 1.0  # eq. 11: geometric weight
    beta: float = 1.0  # eq. 11: semantic (colour) weight
    n_refine: int = 2
    icp_iters: int = 10
    inlier_m: float = 0.005
    free_space_tol_m: float = 0.012
    n_icp_points: int = 400
    quarter_turn_viol: float = 0.15  # a pose this much in front of what was seen also tries quarter turns
    quarter_turn_fitness: float = 0.9  # ... and so does one that explains fewer of the seen points
    quarter_turn_step_m: float = 0.01  # grid step of the slides tried with them (5 x 5)
    spin_steps: int = 36  # yaws tried about a spin axis (a mug's body): every 10 deg
    spin_free_space_tol_m: float = 0.006  # a feature (handle) this far in front of what was seen is seen through
    spin_seen_tol_m: float = 0.004  # ... and this close to it is seen there
    spin_seen_floor: float = 0.15  # ... by at least this share of the feature's samples
    spin_margin: float = 0.03  # yaws whose feature evidence is this close to the best are equally possible
    occupied_tol_m: float = 0.01  # model surface this far under another object's seen surface is inside it
    occupied_doubt: float = 0.03  # a pose with this share of its surface inside another object tries quarter turns
    occupied_top_m: float = 0.40  # how high other objects' tops may be (the table mask's ceiling)
    occupied_r_vis: float = 0.95  # proposals with less of their outline in view are partly hidden
    # Scores this close are one pose as far as the data go (the tightness term moves by 0.05-0.08
    # between poses the view cannot tell apart): then the one less inside other objects wins.
    occupied_tie: float = 0.08
    rmse_ok_m: float = 0.002  # inlier residual a right model leaves on this (noise-free) depth; raise for real sensors
    # A last full 6-DoF ICP from each refined hypothesis (objects leaning in a pile), kept only where
    # it scores better. Quick checks too: verification of a tilted object by the planar fit alone
    # scored 0.0-0.3 (a can, a sponge, a bowl lying against others in clutter_pile: "not found").
    # 12 steps: 4 left a bowl tilted by 43 deg at 0.49, 12 reach it (0.79).
    refine_6d: bool = True
    icp_6d_iters: int = 12

    def quick(self) -> "PoseOptions":
        """Cheaper settings for verifying candidates (the chosen one is registered again in full)."""
        return replace(self, n_yaw=6, rounds=4, n_refine=1, icp_iters=6, n_icp_points=250)


def table_frame(table: TablePlane, centre_world: NDArray[np.float64]) -> NDArray[np.float64]:
    """T_world_table: z along the plane normal, origin on the plane below ``centre_world``."""
    n = table.normal / np.linalg.norm(table.normal)
    x = np.cross([0.0, 1.0, 0.0], n)
    x /= np.linalg.norm(x)
    y = np.cross(n, x)
    origin = centre_world - (table.signed_height(centre_world[None])[0]) * n
    return make_transform(np.column_stack([x, y, n]), origin)


def _features(heights: NDArray, normals_z: NDArray, scale: float) -> NDArray[np.float64]:
    """Yaw-invariant per-point features on a table: relative height and normal tilt."""
    return np.stack([heights / scale, normals_z], axis=-1)


def _planar_svd(src: NDArray, dst: NDArray, w: NDArray) -> tuple[NDArray, NDArray]:
    """Batched weighted Procrustes for yaw + 3D translation: R_z(a) src + t ~ dst.

    src, dst (H, N, 3), w (H, N). Returns angles (H,) and translations (H, 3).
    """
    ws = w.sum(axis=1, keepdims=True) + 1e-12
    cs = (w[..., None] * src).sum(axis=1) / ws
    cd = (w[..., None] * dst).sum(axis=1) / ws
    s = src - cs[:, None]
    d = dst - cd[:, None]
    num = (w * (s[..., 0] * d[..., 1] - s[..., 1] * d[..., 0])).sum(axis=1)
    den = (w * (s[..., 0] * d[..., 0] + s[..., 1] * d[..., 1])).sum(axis=1)
    a = np.arctan2(num, den)
    c, sn = np.cos(a), np.sin(a)
    rx = c * cs[:, 0] - sn * cs[:, 1]
    ry = sn * cs[:, 0] + c * cs[:, 1]
    t = np.stack([cd[:, 0] - rx, cd[:, 1] - ry, cd[:, 2] - cs[:, 2]], axis=1)
    return a, t


def _rotz_batch(a: NDArray) -> NDArray:
    c, s = np.cos(a), np.sin(a)
    R = np.zeros((len(a), 3, 3))
    R[:, 0, 0], R[:, 0, 1], R[:, 1, 0], R[:, 1, 1], R[:, 2, 2] = c, -s, s, c, 1.0
    return R


def _project(p_world: NDArray, n_world: NDArray, frame: RGBDFrame) -> tuple[NDArray, NDArray, NDArray, NDArray, NDArray]:
    """Camera depth, pixel (u, v), faces-the-camera and faces-and-in-the-image, per point."""
    T_cam_world = invert(frame.T_world_cam)
    p = p_world @ T_cam_world[:3, :3].T + T_cam_world[:3, 3]
    n = n_world @ T_cam_world[:3, :3].T
    facing = (np.einsum("ij,ij->i", n, -p) > 0) & (p[:, 2] > 0.05)
    K = frame.intrinsics
    z = np.where(facing, p[:, 2], 1.0)
    u = np.round(K.fx * p[:, 0] / z + K.cx).astype(int)
    v = np.round(K.fy * p[:, 1] / z + K.cy).astype(int)
    inside = facing & (u >= 0) & (u < K.width) & (v >= 0) & (v < K.height)
    return p[:, 2], u, v, facing, inside


def _seen_through(p_world: NDArray, n_world: NDArray, frame: RGBDFrame, depth: NDArray,
                  tol: float) -> tuple[NDArray, NDArray, NDArray]:
    """Per point: (faces the camera, ... and is in the image, ... and is in front of what the camera saw there by ``tol``)."""
    z, u, v, facing, inside = _project(p_world, n_world, frame)
    d = np.full(len(z), np.nan)
    d[inside] = depth[v[inside], u[inside]]
    with np.errstate(invalid="ignore"):
        bad = inside & np.isfinite(d) & (z < d - tol)
    return facing, inside, bad


def _window(u: NDArray, v: NDArray, K: CameraIntrinsics, reach_px: int) -> tuple[NDArray, NDArray]:
    """Pixel rows and columns of the (2 reach + 1)^2 window around each pixel, clipped to the image."""
    r = np.arange(-reach_px, reach_px + 1)
    vv = np.clip(v[:, None] + np.repeat(r, len(r))[None], 0, K.height - 1)
    uu = np.clip(u[:, None] + np.tile(r, len(r))[None], 0, K.width - 1)
    return vv, uu


def _feature_in_view(p_world: NDArray, n_world: NDArray, frame: RGBDFrame, depth: NDArray, tol_through: float,
                     tol_seen: float, reach_px: int = 2) -> tuple[NDArray, NDArray]:
    """Per feature point: (seen: a surface at its depth within ``reach_px`` pixels; seen through:
    every surface there is farther by ``tol_through``).

    The depth image, not the proposal, is asked: the segmenter may cut a handle off its mug.
    The window keeps a thin part (a handle) from rounding onto the background beside its outline.
    """
    z, u, v, _, inside = _project(p_world, n_world, frame)
    vv, uu = _window(u[inside], v[inside], frame.intrinsics, reach_px)
    d = depth[vv, uu]  # (points in view, window)
    zi = z[inside, None]
    seen, through = np.zeros(len(z), bool), np.zeros(len(z), bool)
    with np.errstate(invalid="ignore"):
        seen[inside] = (np.abs(d - zi) < tol_seen).any(axis=1)
        through[inside] = np.isfinite(d).any(axis=1) & ~(d < zi + tol_through).any(axis=1)
    return seen, through


def _points_at(p_world: NDArray, n_world: NDArray, frame: RGBDFrame, depth: NDArray, tol: float,
               reach_px: int = 2) -> NDArray:
    """The observed 3D points (world) within ``reach_px`` pixels of where these model points
    project and within ``tol`` of their depth: what the camera saw of that part."""
    z, u, v, _, inside = _project(p_world, n_world, frame)
    K = frame.intrinsics
    vv, uu = _window(u[inside], v[inside], K, reach_px)
    with np.errstate(invalid="ignore"):
        near = np.abs(depth[vv, uu] - z[inside, None]) < tol
    pix = np.unique(vv[near] * K.width + uu[near])
    vs, us = pix // K.width, pix % K.width
    d = depth[vs, us]
    pc = np.stack([(us - K.cx) / K.fx * d, (vs - K.cy) / K.fy * d, d], axis=1)
    return pc @ frame.T_world_cam[:3, :3].T + frame.T_world_cam[:3, 3]


def _free_space_violation(T_world_obj: NDArray, tpl: ObjectTemplate, frame: RGBDFrame, depth: NDArray, tol: float) -> float:
    """Share of the posed model's camera-facing surface that sits in front of what the camera saw."""
    p = tpl.points @ T_world_obj[:3, :3].T + T_world_obj[:3, 3]
    facing, inside, bad = _seen_through(p, tpl.normals @ T_world_obj[:3, :3].T, frame, depth, tol)
    if not inside.any():
        return 1.0
    return float(bad.sum() / facing.sum())


VIOLATION_WEIGHT = 1.5  # score lost per share of model surface where the view says none can be


@dataclass(frozen=True)
class _Candidate:
    """One verified pose: its score (fitness x tightness - 1.5 x seen-through surface) and the parts of it."""

    score: float
    T: NDArray
    fitness: float
    rmse: float
    viol: float
    occupied: float = 0.0  # share of the model inside another object's column (set where it was measured)

    @property
    def key(self) -> float:
        """The score less what would sit inside another object (weighed as the seen-through
        surface is: both are model surface where none can be)."""
        return self.score - VIOLATION_WEIGHT * self.occupied

    def beats(self, other: "_Candidate", tie: float) -> bool:
        """Ranked by score; within ``tie`` of each other by ``key``. Occupancy only breaks near
        ties: a right pose of an object that others lie on is "inside" them too (a wide box
        half under a pile: 0.49 of it, at score 0.82 against 0.42 for a quarter turn)."""
        if abs(self.score - other.score) <= tie:
            return self.key > other.key + 1e-9
        return self.score > other.score


@dataclass(frozen=True)
class _Columns:
    """Space that other objects fill: a height map, over the table, of the surfaces seen around the proposal.

    Unseen is not empty: an object standing on the table fills the column under its
    seen top, so a model that reaches in under it (the sponge behind the cereal box,
    turned a quarter so that its hidden end lies under the box's top) sits inside that
    object, though the camera sees nothing in front of it. The proposal's own pixels
    are left out. A stacked object (one lying on another) also hides a column it does
    not fill, so this only breaks near ties; it is not part of the returned score.
    """

    T_tw: NDArray  # world -> table frame (origin under the proposal)
    reach: float  # half size of the map, metres
    cell: float
    top: NDArray  # (n, n) highest seen surface above the table per cell, -inf where none

    def inside(self, points_world: NDArray, tol: float) -> NDArray[np.bool_]:
        q = points_world @ self.T_tw[:3, :3].T + self.T_tw[:3, 3]
        ij = np.floor((q[:, :2] + self.reach) / self.cell).astype(int)
        n = self.top.shape[0]
        ok = (ij >= 0).all(axis=1) & (ij < n).all(axis=1)
        out = np.zeros(len(q), dtype=bool)
        out[ok] = self.top[ij[ok, 0], ij[ok, 1]] > q[ok, 2] + tol
        return out


def _columns(proposal: Proposal, tpl: ObjectTemplate, frame: RGBDFrame, depth: NDArray, T_tw: NDArray,
             top_m: float, cell: float = 0.005) -> _Columns:
    """The height map of other surfaces within the model's reach of the proposal.

    Read from the image window that the reach's columns, up to ``top_m`` above the table,
    cover (a tall occluder's top lies far above the hidden object in the image).
    """
    K = frame.intrinsics
    reach = 1.2 * float(tpl.extents[0])
    corners = np.array([[x, y, z] for x in (-reach, reach) for y in (-reach, reach) for z in (0.0, top_m)])
    T_ct = invert(frame.T_world_cam) @ invert(T_tw)
    c = corners @ T_ct[:3, :3].T + T_ct[:3, 3]
    c = c[c[:, 2] > 0.05]
    h, w = depth.shape
    if len(c) == 0:
        return _Columns(T_tw, reach, cell, np.full((1, 1), -np.inf))
    us, vs = K.fx * c[:, 0] / c[:, 2] + K.cx, K.fy * c[:, 1] / c[:, 2] + K.cy
    u0, u1 = int(np.clip(np.floor(us.min()), 0, w)), int(np.clip(np.ceil(us.max()) + 1, 0, w))
    v0, v1 = int(np.clip(np.floor(vs.min()), 0, h)), int(np.clip(np.ceil(vs.max()) + 1, 0, h))
    d = depth[v0:v1, u0:u1]
    # The proposal's own outline pixels (a few the segmenter left out) are not another object.
    own = binary_dilation(proposal.mask[v0:v1, u0:u1], iterations=3)
    with np.errstate(invalid="ignore"):
        vv, uu = np.nonzero(np.isfinite(d) & (d > 0) & ~own)
    z = d[vv, uu]
    pc = np.stack([(uu + u0 - K.cx) / K.fx * z, (vv + v0 - K.cy) / K.fy * z, z], axis=1)
    T = T_tw @ frame.T_world_cam
    q = pc @ T[:3, :3].T + T[:3, 3]
    n = int(np.ceil(2 * reach / cell))
    ij = np.floor((q[:, :2] + reach) / cell).astype(int)
    keep = (q[:, 2] > 0.01) & (ij >= 0).all(axis=1) & (ij < n).all(axis=1)  # above the table: other objects
    top = np.full((n, n), -np.inf)
    np.maximum.at(top, (ij[keep, 0], ij[keep, 1]), q[keep, 2])
    return _Columns(T_tw, reach, cell, top)


def _with_occupied(c: _Candidate, tpl: ObjectTemplate, columns: _Columns | None, o: "PoseOptions") -> _Candidate:
    if columns is None:
        return c
    p = tpl.points @ c.T[:3, :3].T + c.T[:3, 3]
    return replace(c, occupied=float(columns.inside(p, o.occupied_tol_m).mean()))


def _score(T: NDArray, Pd: NDArray, tpl: ObjectTemplate, tree: cKDTree, frame: RGBDFrame, depth: NDArray,
           o: "PoseOptions") -> tuple[float, float, float, float]:
    """(score, fitness, rmse, free-space violation) of one pose: inliers, residual tightness, seen-through surface."""
    fitness, rmse = _evaluate(Pd, tpl, tree, T, o.inlier_m)
    viol = _free_space_violation(T, tpl, frame, depth, o.free_space_tol_m)
    # A model of the wrong size still puts most points within the inlier band (a 9 cm
    # ball on an 8 cm orange); their residual tells. Right models leave ~1.5-2 mm here.
    tight = float(np.exp(-0.5 * (max(0.0, rmse - o.rmse_ok_m) / 0.0015) ** 2)) if np.isfinite(rmse) else 0.0
    return fitness * tight - VIOLATION_WEIGHT * viol, fitness, rmse, viol


def _doubtful(best: _Candidate, o: "PoseOptions") -> bool:
    """A pose that puts surface where the camera sees through, explains too few of the seen points,
    or reaches in under another object's seen top."""
    return best.viol > o.quarter_turn_viol or best.fitness < o.quarter_turn_fitness or best.occupied > o.occupied_doubt


def _candidate(T: NDArray, Pd: NDArray, tpl: ObjectTemplate, tree: cKDTree, frame: RGBDFrame, depth: NDArray,
               o: "PoseOptions", columns: _Columns | None = None) -> _Candidate:
    score, fitness, rmse, viol = _score(T, Pd, tpl, tree, frame, depth, o)
    return _with_occupied(_Candidate(score, T, fitness, rmse, viol), tpl, columns, o)


def _try_quarter_turns(best: _Candidate, P: NDArray, Pd: NDArray, Pw: NDArray, tpl: ObjectTemplate, tree: cKDTree,
                       table: TablePlane, frame: RGBDFrame, depth: NDArray, o: "PoseOptions",
                       columns: _Columns | None) -> _Candidate:
    """A partly hidden box fits its visible corner at two yaws a quarter turn apart; the wrong one
    pokes out into space the camera sees to be empty (``best`` has a high violation), leaves
    seen points unexplained (a low fitness), or reaches in under the occluder's top. Turn the pose
    a quarter either way about the seen part, slide it over a small grid, refine the two best starts
    (the better one returned, ``_Candidate.beats``)."""
    pivot = P.mean(axis=0)
    steps = np.arange(-2, 3) * o.quarter_turn_step_m
    normal = table.normal / np.linalg.norm(table.normal)
    u = np.cross(normal, [1.0, 0.0, 0.0] if abs(normal[0]) < 0.9 else [0.0, 1.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(normal, u)
    starts = []
    for sign in (1.0, -1.0):
        turn = make_transform(rotvec_to_matrix(sign * np.pi / 2 * normal), pivot) @ make_transform(np.eye(3), -pivot)
        for a in steps:
            for b in steps:
                Ts = make_transform(np.eye(3), a * u + b * v) @ turn @ best.T
                starts.append(_candidate(Ts, Pd, tpl, tree, frame, depth, o, columns))
    starts.sort(key=lambda c: -c.score)
    for c in starts[:2]:
        Tc = _icp(Pd, Pw, tpl, tree, c.T, o.icp_iters, planar_axis=table.normal)
        cand = _candidate(Tc, Pd, tpl, tree, frame, depth, o, columns)
        if cand.beats(best, o.occupied_tie):
            best = cand
    return best


def _spin_axis_world(T: NDArray, tpl: ObjectTemplate, normal: NDArray) -> tuple[NDArray, NDArray, SpinAxis] | None:
    """The template's spin axis that stands upright in pose ``T`` (point, direction, axis), if any."""
    for a in tpl.spin_axes:
        d = T[:3, :3] @ a.direction
        if abs(float(d @ normal)) > 0.97:
            return T[:3, :3] @ a.point + T[:3, 3], d / np.linalg.norm(d), a
    return None


def _spin_sweep(best: _Candidate, axis: tuple[NDArray, NDArray, SpinAxis], Pd: NDArray, Pw: NDArray,
                tpl: ObjectTemplate, tree: cKDTree, table: TablePlane, frame: RGBDFrame, depth: NDArray,
                o: "PoseOptions") -> tuple[_Candidate, float]:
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
        return make_transform(rotvec_to_matrix(theta * d), p0) @ make_transform(np.eye(3), -p0) @ best.T

    F, Fn = tpl.points[spin.feature], tpl.normals[spin.feature]
    # The body turns onto itself, so the seen points it explains are the same at every yaw:
    # only the rest (the handle's, if seen) are matched again, against the feature alone.
    Ti = invert(best.T)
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
        seen, through = _feature_in_view(pf, nf, frame, depth, o.spin_free_space_tol_m, o.spin_seen_tol_m)
        seen_share = seen.reshape(len(Ts), -1).mean(axis=1)
        # A seen handle shows ~half its samples (its camera side); a few points that happen to
        # lie at some surface's depth (the body's outline, a neighbour) are no sighting.
        seen_share = np.where(seen_share >= o.spin_seen_floor, seen_share, 0.0)
        return fit + seen_share - through.reshape(len(Ts), -1).mean(axis=1)

    e = evidence(np.arange(n) * step)
    good = np.flatnonzero(e >= e.max() - o.spin_margin)
    if len(good) == n:
        return best, 360.0  # nothing in the view tells the yaw: keep it
    # The smallest arc that holds every equally likely yaw (the complement of the widest gap
    # between them: a hidden handle may leave two arcs, one either side of straight behind)
    # and its middle, the yaw least far from any of them.
    gaps = (np.roll(good, -1) - good) % n
    gaps[gaps == 0] = n  # a single yaw
    i = int(np.argmax(gaps))
    start, length = int(good[(i + 1) % len(good)]), int(n - gaps[i] + 1)
    centre = (start + (length - 1) / 2) * step
    if length <= 3:
        # A narrow arc: the feature is seen. Find its yaw to a tenth of a step.
        fine = centre + np.linspace(-step, step, 21)
        ef = evidence(fine)
        top = np.flatnonzero(ef >= ef.max() - 0.02)  # the depth test is a few degrees tolerant: its plateau's middle
        centre = float(fine[(top.min() + top.max()) // 2])
    T = turned(centre)
    if length <= 3:
        # ICP fits the seen handle closely, with the handle's points from the depth image added
        # (the segmenter may have cut the handle off the proposal: ICP on the body alone cannot
        # tell the yaw and drifts it). Should it still turn far, the turned pose stands (the turn
        # is about the body's own axis: the body stays where the refinement put it).
        extra = _points_at(F @ T[:3, :3].T + T[:3, 3], Fn @ T[:3, :3].T, frame, depth, 2 * o.spin_seen_tol_m)
        Q = np.concatenate([Pd, extra])
        Qw = np.concatenate([Pw, np.full(len(extra), float(np.mean(Pw)))])
        Tc = _icp(Q, Qw, tpl, tree, T, o.icp_iters, planar_axis=table.normal)
        if _angle_between(Tc[:3, :3] @ spin.direction, T[:3, :3] @ spin.direction) < 2.0 and \
                _angle_between(Tc[:3, 0], T[:3, 0]) < np.degrees(step) / 2:
            T = Tc
    out = _candidate(T, Pd, tpl, tree, frame, depth, o)
    if good[0] == 0:
        # The pose it started from is one the view cannot tell from this one: the model's score
        # is the better of the two (the residual of a turned, sparsely sampled model moves by a
        # few tenths of a millimetre, and the score's tightness term with it).
        out = replace(out, score=max(out.score, best.score))
    return out, float(np.degrees(length * step))


def _angle_between(a: NDArray, b: NDArray) -> float:
    c = float(a @ b / (np.linalg.norm(a) * np.linalg.norm(b)))
    return float(np.degrees(np.arccos(np.clip(c, -1.0, 1.0))))


def _icp(
    obs: NDArray, obs_w: NDArray, tpl: ObjectTemplate, tree: cKDTree, T_world_obj: NDArray, iters: int, planar_axis: NDArray | None
) -> NDArray:
    """Point-to-plane ICP of observed points onto the model (in the model frame), then inverted.

    With ``planar_axis`` (the table normal) only yaw about it and translation move.
    """
    T = T_world_obj.copy()
    for it in range(iters):
        Ti = invert(T)
        q = obs @ Ti[:3, :3].T + Ti[:3, 3]  # observed points in the model frame
        dist, j = tree.query(q)
        gate = max(0.004, float(np.percentile(dist, 80)) * 1.5) if it < iters // 2 else 0.006
        sel = dist < gate
        if sel.sum() < 10:
            break
        qs, ms, ns, ws = q[sel], tpl.points[j[sel]], tpl.normals[j[sel]], obs_w[sel]
        # Solve for a small motion (rx, ry, rz, tx, ty, tz) of the observed points in the model frame.
        A = np.hstack([np.cross(qs, ns), ns])
        b = np.einsum("ij,ij->i", ms - qs, ns)
        if planar_axis is not None:
            axis_m = Ti[:3, :3] @ planar_axis
            # Allowed rotation: about axis_m only; translation free.
            A = np.hstack([(A[:, :3] @ axis_m)[:, None], A[:, 3:]])
        sw = np.sqrt(ws)
        x, *_ = np.linalg.lstsq(A * sw[:, None], b * sw, rcond=None)
        if planar_axis is not None:
            omega = x[0] * axis_m
            tvec = x[1:]
        else:
            omega, tvec = x[:3], x[3:]
        angle = np.linalg.norm(omega)
        if angle > 1e-12:
            k = omega / angle
            Kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
            dR = np.eye(3) + np.sin(angle) * Kx + (1 - np.cos(angle)) * Kx @ Kx
        else:
            dR = np.eye(3)
        D = make_transform(dR, tvec)  # moves observed points in the model frame
        T = T @ invert(D)
        if angle < 1e-4 and np.linalg.norm(tvec) < 1e-5:
            break
    return T


def _evaluate(obs: NDArray, tpl: ObjectTemplate, tree: cKDTree, T: NDArray, inlier: float) -> tuple[float, float]:
    Ti = invert(T)
    q = obs @ Ti[:3, :3].T + Ti[:3, 3]
    dist, _ = tree.query(q)
    ok = dist < inlier
    rmse = float(np.sqrt(np.mean(dist[ok] ** 2))) if ok.any() else float("inf")
    return float(ok.mean()), rmse


@dataclass(frozen=True)
class PoseEstimate:
    """A registration result: the pose plus its verification (fitness minus free-space violation)."""

    pose: ObjectPose
    free_space_violation: float
    score: float
    # Width of the arc of yaws the view cannot tell apart, degrees: a mug whose handle is hidden
    # behind its body (~60-200 deg); near one step (10 deg) where the handle is seen; 0 where not measured.
    yaw_spread_deg: float = 0.0


def estimate_pose(
    proposal: Proposal,
    tpl: ObjectTemplate,
    table: TablePlane,
    frame: RGBDFrame,
    depth: NDArray[np.float64],
    rng: np.random.Generator,
    target_rgb: NDArray[np.float64] | None = None,
    options: PoseOptions | None = None,
) -> PoseEstimate:
    """Register ``tpl`` to ``proposal``'s points; returns the pose (fitness, rmse, box) and its verification."""
    o = options or PoseOptions()
    P = proposal.points_world
    Nw = proposal.normals_world
    # Semantic channel (eq. 11): colour agreement of each observed point.
    if target_rgb is not None:
        s_sem_pts = colour.similarity_to_rgb(proposal.lab, target_rgb)
    else:
        s_sem_pts = np.ones(len(P))
    point_w = o.alpha + o.beta * s_sem_pts

    T_wt = table_frame(table, proposal.centroid_world)
    T_tw = invert(T_wt)
    Q = P @ T_tw[:3, :3].T + T_tw[:3, 3]  # observed, table frame
    Qn = Nw @ T_tw[:3, :3].T
    cam_t = T_tw[:3, :3] @ frame.T_world_cam[:3, 3] + T_tw[:3, 3]

    sel_o = rng.choice(len(Q), size=min(o.n_obs, len(Q)), replace=False)
    q, qn, qw = Q[sel_o], Qn[sel_o], point_w[sel_o]
    scale = max(0.02, float(tpl.extents[0]))
    fq = _features(q[:, 2], qn[:, 2], scale)

    sel_m = rng.choice(len(tpl.points), size=min(o.n_model, len(tpl.points)), replace=False)
    mp, mn = tpl.points[sel_m], tpl.normals[sel_m]

    # Hypotheses: resting pose x yaw (fewer yaws where the rest is symmetric about the vertical).
    hyp_R0, hyp_rest = [], []
    for k, rest in enumerate(tpl.resting):
        R_rest = rest.T_rest_model[:3, :3]
        upright_axis = R_rest @ np.array([0.0, 0.0, 1.0])
        sym_vertical = tpl.symmetry == "sphere" or (tpl.symmetry in ("cylinder", "cylinder_flip") and abs(upright_axis[2]) > 0.99)
        n_yaw = 1 if sym_vertical else o.n_yaw
        for yaw in np.arange(n_yaw) * 2 * np.pi / n_yaw:
            hyp_R0.append(rot_z(yaw) @ R_rest)
            hyp_rest.append(k)
    R0 = np.stack(hyp_R0)  # (H, 3, 3) model -> table frame rotation
    H = len(R0)
    M = np.einsum("hij,nj->hni", R0, mp)  # (H, Nm, 3)
    Mn = np.einsum("hij,nj->hni", R0, mn)
    zmin = M[..., 2].min(axis=1)
    # Initial translation: the visible model part's centroid onto the observed centroid, standing on the plane.
    vis = np.einsum("hni,hni->hn", Mn, cam_t[None, None, :] - M) > 0
    vc = (M * vis[..., None]).sum(axis=1) / np.maximum(vis.sum(axis=1, keepdims=True), 1)
    t = np.zeros((H, 3))
    t[:, :2] = q[:, :2].mean(axis=0) - vc[:, :2]
    t[:, 2] = -zmin
    ang = np.zeros(H)

    sigmas = np.geomspace(o.sigma_start, o.sigma_end, o.rounds)
    for sigma in sigmas:
        Rz = _rotz_batch(ang)
        Mw = np.einsum("hij,hnj->hni", Rz, M) + t[:, None, :]
        Mnw = np.einsum("hij,hnj->hni", Rz, Mn)
        vis = np.einsum("hni,hni->hn", Mnw, cam_t[None, None, :] - Mw) > -0.05
        fm = _features(Mw[..., 2], Mnw[..., 2], scale)
        # Squared distances by expansion (one batched matmul instead of a 4D broadcast).
        X = np.concatenate([q / sigma, fq / o.feature_sigma], axis=1).astype(np.float32)  # (No, 5)
        Y = np.concatenate([Mw / sigma, fm / o.feature_sigma], axis=2).astype(np.float32)  # (H, Nm, 5)
        d2 = (X * X).sum(1)[None, :, None] + (Y * Y).sum(2)[:, None, :] - 2.0 * np.matmul(X[None], Y.transpose(0, 2, 1))
        A = -0.5 * np.maximum(d2, 0.0) / o.tau
        A = np.where(vis[:, None, :], A, np.float32(-1e9))
        bg = -4.5 / o.tau  # background slot: a point 3 sigma away is as likely to be background
        # Dual softmax (eq. 9) with a background row/column.
        Ar = np.concatenate([A, np.full((H, A.shape[1], 1), bg)], axis=2)
        Ar = Ar - Ar.max(axis=2, keepdims=True)
        Pr = np.exp(Ar)
        Pr = Pr[..., :-1] / Pr.sum(axis=2, keepdims=True)
        Ac = np.concatenate([A, np.full((H, 1, A.shape[2]), bg)], axis=1)
        Ac = Ac - Ac.max(axis=1, keepdims=True)
        Pc = np.exp(Ac)
        Pc = Pc[:, :-1, :] / Pc.sum(axis=1, keepdims=True)
        S = Pr * Pc
        j = S.argmax(axis=2)  # (H, No) matching model point per observed point
        conf = np.take_along_axis(S, j[..., None], axis=2)[..., 0]
        W = conf * qw[None, :]  # eq. 11 weights
        src = np.take_along_axis(M, j[..., None].repeat(3, axis=2), axis=1)  # model points before this yaw
        dst = np.broadcast_to(q, src.shape)
        ang, t = _planar_svd(src, dst, W + 1e-9)

    # Score each hypothesis by its inlier share on the subsampled points.
    Rz = _rotz_batch(ang)
    Mw = (np.einsum("hij,hnj->hni", Rz, M) + t[:, None, :]).astype(np.float32)
    qf = q.astype(np.float32)
    d2 = (qf * qf).sum(1)[None, :, None] + (Mw * Mw).sum(2)[:, None, :] - 2.0 * np.matmul(qf[None], Mw.transpose(0, 2, 1))
    fit = (d2.min(axis=2) < (2 * o.inlier_m) ** 2).mean(axis=1)
    fit_rank = np.argsort(-fit)
    order = list(fit_rank[: max(o.n_refine * 2, 6)])
    # Poses that look alike in height and footprint (an upright mug and an upside-down one) are
    # told apart only by the refined fit and the free-space test: refine the best start of each,
    # however the soft assignment ranked them (an upright red mug, its handle seen, came out
    # upside down in 3 of 10 draws when only flipped starts made the first two).
    twins = [k for k, r in enumerate(tpl.resting) if r.alike_probability > r.probability + 1e-9]
    must = {int(next(h for h in fit_rank if hyp_rest[h] == k)) for k in twins}
    order += [h for h in must if h not in order]

    tree = cKDTree(tpl.points)
    sel_d = rng.choice(len(P), size=min(o.n_icp_points, len(P)), replace=False)
    Pd, Pw = P[sel_d], point_w[sel_d]
    best: _Candidate | None = None
    most: _Candidate | None = None  # the candidate that explains most seen points (a quarter turn keeps that)
    tried: list[_Candidate] = []
    for rank, h in enumerate(order):
        R_to = Rz[h] @ R0[h]
        T_table_obj = make_transform(R_to, t[h])
        T = T_wt @ T_table_obj
        # Past the first few, refine only while the best so far is doubtful (a partly hidden
        # object whose seen part fits a wrong resting pose or yaw better before refinement).
        if rank >= o.n_refine and best is not None and not _doubtful(best, o) and h not in must:
            continue
        T = _icp(Pd, Pw, tpl, tree, T, o.icp_iters, planar_axis=table.normal)
        cands = [T, _icp(Pd, Pw, tpl, tree, T, o.icp_6d_iters, planar_axis=None)] if o.refine_6d else [T]
        for Tc in cands:
            c = _candidate(Tc, Pd, tpl, tree, frame, depth, o)
            tried.append(c)
            if best is None or c.score > best.score + 1e-9:
                best = c
            if most is None or c.fitness > most.fitness + 1e-9:
                most = c
    assert best is not None and most is not None
    round_ = tpl.symmetry in ("sphere", "cylinder")  # a turn about the vertical changes nothing there
    spin = _spin_axis_world(best.T, tpl, table.normal)
    columns = None
    if spin is None and not round_ and proposal.r_vis < o.occupied_r_vis:
        # Partly hidden: what may sit where the camera cannot see. (Not for a mug's handle: a
        # handle the segmenter cut off is "another object" above the model's own handle.)
        columns = _columns(proposal, tpl, frame, depth, T_tw, o.occupied_top_m)
        best, most = _with_occupied(best, tpl, columns, o), _with_occupied(most, tpl, columns, o)
    spread = 0.0
    if spin is not None:
        # The other way up too (a mug upright or upside down): before the sweep a wrong yaw
        # leaves the handle's points unexplained, so the wrong way up with the handle in place
        # could win (an upright white mug behind a soda bottle: 0.74 upside down against 0.70
        # upright before the sweep, 0.87 after it).
        up = spin[1]
        other = [c for c in tried if float((c.T[:3, :3] @ spin[2].direction) @ up) < -0.9]
        best, spread = _spin_sweep(best, spin, Pd, Pw, tpl, tree, table, frame, depth, o)
        if other:
            start = max(other, key=lambda c: c.score)
            axis = _spin_axis_world(start.T, tpl, table.normal)
            if axis is not None:
                alt, alt_spread = _spin_sweep(start, axis, Pd, Pw, tpl, tree, table, frame, depth, o)
                if alt.score > best.score:
                    best, spread = alt, alt_spread
    elif _doubtful(best, o) and not round_:
        # Turn the best, and the one that explains the most seen points when that is another
        # (a partly hidden box seen at the right face, a quarter turn off, pokes into free space
        # and can lose to a wrong resting pose that explains fewer points).
        bases = [best] + ([most] if most.fitness > best.fitness + 0.02 else [])
        for b in bases:
            c = _try_quarter_turns(b, P, Pd, Pw, tpl, tree, table, frame, depth, o, columns)
            if c.beats(best, o.occupied_tie):
                best = c
    T = best.T
    pose = ObjectPose(object_name=tpl.name, T_world_obj=T, box=posed_box(tpl.box, T), fitness=float(best.fitness),
                      rmse=float(best.rmse))
    return PoseEstimate(pose, float(best.viol), float(np.clip(best.score, 0.0, 1.0)), spread)
