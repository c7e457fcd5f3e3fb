"""Pose search: starting poses from the table prior, moved by the soft assignment of WSGS eq. 8-11.

The object rests on the found plane in one of its stable poses, at one of several yaws.
Each start is moved by rounds of the dual-softmax soft assignment of eq. 9 between observed
and model points (the attention of eq. 8 combines per-point geometric features, distance,
and a background slot for points that belong to something else) and a weighted SVD (eq. 10)
restricted to yaw and translation, with weights W = alpha * geometric + beta * semantic
similarity (eq. 11). The starts are then ranked by their inlier share for refinement.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.transforms import make_transform, rot_z
from saygrasp.perception.pose_options import PoseOptions
from saygrasp.perception.result import TablePlane
from saygrasp.perception.templates import ObjectTemplate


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


def planar_svd(src: NDArray, dst: NDArray, w: NDArray) -> tuple[NDArray, NDArray]:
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


@dataclass(frozen=True)
class Hypotheses:
    """The starts after the soft-assignment rounds (table frame) and which of them to refine."""

    R0: NDArray  # (H, 3, 3) model -> table frame rotation of each start: a resting pose at a yaw
    Rz: NDArray  # (H, 3, 3) the yaw the rounds added to it
    t: NDArray  # (H, 3) translation, table frame
    order: list[int]  # the starts to refine, best inlier share first
    must: set[int]  # ... of which these are refined in any case (the best start of each twin resting pose)

    def T_table_obj(self, h: int) -> NDArray:
        return make_transform(self.Rz[h] @ self.R0[h], self.t[h])


def search(P: NDArray, Nw: NDArray, point_w: NDArray, tpl: ObjectTemplate, T_tw: NDArray, camera_world: NDArray,
           rng: np.random.Generator, o: PoseOptions) -> Hypotheses:
    """Starts for registering ``tpl`` to the observed points ``P`` (normals ``Nw``, eq. 11 weights ``point_w``)."""
    Q = P @ T_tw[:3, :3].T + T_tw[:3, 3]  # observed, table frame
    Qn = Nw @ T_tw[:3, :3].T
    cam_t = T_tw[:3, :3] @ camera_world + T_tw[:3, 3]

    sel_o = rng.choice(len(Q), size=min(o.n_obs, len(Q)), replace=False)
    q, qn, qw = Q[sel_o], Qn[sel_o], point_w[sel_o]
    scale = max(0.02, float(tpl.extents[0]))
    fq = _features(q[:, 2], qn[:, 2], scale)

    sel_m = rng.choice(len(tpl.points), size=min(o.n_model, len(tpl.points)), replace=False)
    mp, mn = tpl.points[sel_m], tpl.normals[sel_m]
    R0, hyp_rest = _resting_yaws(tpl, o.n_yaw)
    M = np.einsum("hij,nj->hni", R0, mp)  # (H, Nm, 3)
    Mn = np.einsum("hij,nj->hni", R0, mn)
    t = _initial_translation(M, Mn, q, cam_t)
    ang, t = _soft_assignment(q, fq, qw, M, Mn, t, cam_t, scale, o)
    Rz = _rotz_batch(ang)
    order, must = _refine_order(q, M, Rz, t, hyp_rest, tpl, o)
    return Hypotheses(R0, Rz, t, order, must)


def _resting_yaws(tpl: ObjectTemplate, n_yaw_max: int) -> tuple[NDArray, list[int]]:
    """Resting pose x yaw (fewer yaws where the rest is symmetric about the vertical): the (H, 3, 3)
    model -> table rotations and the resting pose of each."""
    hyp_R0, hyp_rest = [], []
    for k, rest in enumerate(tpl.resting):
        R_rest = rest.T_rest_model[:3, :3]
        upright_axis = R_rest @ np.array([0.0, 0.0, 1.0])
        sym_vertical = tpl.symmetry == "sphere" or (tpl.symmetry in ("cylinder", "cylinder_flip") and abs(upright_axis[2]) > 0.99)
        n_yaw = 1 if sym_vertical else n_yaw_max
        for yaw in np.arange(n_yaw) * 2 * np.pi / n_yaw:
            hyp_R0.append(rot_z(yaw) @ R_rest)
            hyp_rest.append(k)
    return np.stack(hyp_R0), hyp_rest


def _initial_translation(M: NDArray, Mn: NDArray, q: NDArray, cam_t: NDArray) -> NDArray:
    """The visible model part's centroid onto the observed centroid, standing on the plane; (H, 3)."""
    H = len(M)
    zmin = M[..., 2].min(axis=1)
    vis = np.einsum("hni,hni->hn", Mn, cam_t[None, None, :] - M) > 0
    vc = (M * vis[..., None]).sum(axis=1) / np.maximum(vis.sum(axis=1, keepdims=True), 1)
    t = np.zeros((H, 3))
    t[:, :2] = q[:, :2].mean(axis=0) - vc[:, :2]
    t[:, 2] = -zmin
    return t


def _soft_assignment(q: NDArray, fq: NDArray, qw: NDArray, M: NDArray, Mn: NDArray, t: NDArray, cam_t: NDArray,
                     scale: float, o: PoseOptions) -> tuple[NDArray, NDArray]:
    """Rounds of eq. 9 (dual softmax with a background slot) and eq. 10 (weighted planar SVD) at a
    shrinking sigma; the yaw (H,) and translation (H, 3) of every start."""
    H = len(M)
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
        ang, t = planar_svd(src, dst, W + 1e-9)
    return ang, t


def _refine_order(q: NDArray, M: NDArray, Rz: NDArray, t: NDArray, hyp_rest: list[int], tpl: ObjectTemplate,
                  o: PoseOptions) -> tuple[list[int], set[int]]:
    """The starts to refine (by inlier share on the subsampled points) and those refined in any case."""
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
    return order, must
