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
through, or explains under 90 % of the seen points (a partly hidden box whose
visible corner also fits a quarter turn away), tries the quarter turns, slid
over a small grid, and keeps the better score. Symmetric objects need no special case here: their equivalent
hypotheses score the same, and errors are measured modulo symmetry.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from saygrasp.core.camera import RGBDFrame
from saygrasp.core.pose import ObjectPose
from saygrasp.core.transforms import invert, make_transform, rot_z, rotvec_to_matrix
from saygrasp.perception import colour
from saygrasp.perception.bbox import posed_box
from saygrasp.perception.result import Proposal, TablePlane
from saygrasp.perception.templates import ObjectTemplate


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
    rmse_ok_m: float = 0.002  # inlier residual a right model leaves on this (noise-free) depth; raise for real sensors
    refine_6d: bool = True  # a last full 6-DoF ICP (objects leaning in a pile); off for quick checks

    def quick(self) -> "PoseOptions":
        """Cheaper settings for verifying candidates (the chosen one is registered again in full)."""
        return replace(self, n_yaw=6, rounds=4, n_refine=1, icp_iters=6, n_icp_points=250, refine_6d=False)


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


def _free_space_violation(T_world_obj: NDArray, tpl: ObjectTemplate, frame: RGBDFrame, depth: NDArray, tol: float) -> float:
    """Share of the posed model's camera-facing surface that sits in front of what the camera saw."""
    T_cam_world = invert(frame.T_world_cam)
    T = T_cam_world @ T_world_obj
    p = tpl.points @ T[:3, :3].T + T[:3, 3]
    n = tpl.normals @ T[:3, :3].T
    facing = np.einsum("ij,ij->i", n, -p) > 0
    p = p[facing & (p[:, 2] > 0.05)]
    if len(p) == 0:
        return 1.0
    K = frame.intrinsics
    u = np.round(K.fx * p[:, 0] / p[:, 2] + K.cx).astype(int)
    v = np.round(K.fy * p[:, 1] / p[:, 2] + K.cy).astype(int)
    inside = (u >= 0) & (u < K.width) & (v >= 0) & (v < K.height)
    if not inside.any():
        return 1.0
    d = depth[v[inside], u[inside]]
    seen = np.isfinite(d)
    bad = seen & (p[inside, 2] < d - tol)
    return float(bad.sum() / max(1, len(p)))


def _score(T: NDArray, Pd: NDArray, tpl: ObjectTemplate, tree: cKDTree, frame: RGBDFrame, depth: NDArray,
           o: "PoseOptions") -> tuple[float, float, float, float]:
    """(score, fitness, rmse, free-space violation) of one pose: inliers, residual tightness, seen-through surface."""
    fitness, rmse = _evaluate(Pd, tpl, tree, T, o.inlier_m)
    viol = _free_space_violation(T, tpl, frame, depth, o.free_space_tol_m)
    # A model of the wrong size still puts most points within the inlier band (a 9 cm
    # ball on an 8 cm orange); their residual tells. Right models leave ~1.5-2 mm here.
    tight = float(np.exp(-0.5 * (max(0.0, rmse - o.rmse_ok_m) / 0.0015) ** 2)) if np.isfinite(rmse) else 0.0
    return fitness * tight - 1.5 * viol, fitness, rmse, viol


def _doubtful(best: tuple, o: "PoseOptions") -> bool:
    """A pose that puts surface where the camera sees through, or explains too few of the seen points."""
    return best[4] > o.quarter_turn_viol or best[2] < o.quarter_turn_fitness


def _try_quarter_turns(best: tuple, P: NDArray, Pd: NDArray, Pw: NDArray, tpl: ObjectTemplate, tree: cKDTree,
                       table: TablePlane, frame: RGBDFrame, depth: NDArray, o: "PoseOptions") -> tuple:
    """A partly hidden box fits its visible corner at two yaws a quarter turn apart; the wrong one
    pokes out into space the camera sees to be empty (``best`` has a high violation) or leaves
    seen points unexplained (a low fitness). Turn the pose
    a quarter either way about the seen part, slide it over a small grid, refine the two best starts."""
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
                Ts = make_transform(np.eye(3), a * u + b * v) @ turn @ best[1]
                starts.append((_score(Ts, Pd, tpl, tree, frame, depth, o)[0], Ts))
    starts.sort(key=lambda x: -x[0])
    for _, Ts in starts[:2]:
        Tc = _icp(Pd, Pw, tpl, tree, Ts, o.icp_iters, planar_axis=table.normal)
        score, fitness, rmse, viol = _score(Tc, Pd, tpl, tree, frame, depth, o)
        if score > best[0] + 1e-9:
            best = (score, Tc, fitness, rmse, viol)
    return best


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
    hyp_R0 = []
    for rest in tpl.resting:
        R_rest = rest.T_rest_model[:3, :3]
        upright_axis = R_rest @ np.array([0.0, 0.0, 1.0])
        sym_vertical = tpl.symmetry == "sphere" or (tpl.symmetry in ("cylinder", "cylinder_flip") and abs(upright_axis[2]) > 0.99)
        n_yaw = 1 if sym_vertical else o.n_yaw
        for yaw in np.arange(n_yaw) * 2 * np.pi / n_yaw:
            hyp_R0.append(rot_z(yaw) @ R_rest)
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
    order = np.argsort(-fit)[: max(o.n_refine * 2, 6)]

    tree = cKDTree(tpl.points)
    sel_d = rng.choice(len(P), size=min(o.n_icp_points, len(P)), replace=False)
    Pd, Pw = P[sel_d], point_w[sel_d]
    best = None
    for rank, h in enumerate(order):
        R_to = Rz[h] @ R0[h]
        T_table_obj = make_transform(R_to, t[h])
        T = T_wt @ T_table_obj
        # Past the first few, refine only while the best so far is doubtful (a partly hidden
        # object whose seen part fits a wrong resting pose or yaw better before refinement).
        if rank >= o.n_refine and best is not None and not _doubtful(best, o):
            break
        T = _icp(Pd, Pw, tpl, tree, T, o.icp_iters, planar_axis=table.normal)
        cands = [T, _icp(Pd, Pw, tpl, tree, T, max(4, o.icp_iters // 3), planar_axis=None)] if o.refine_6d else [T]
        for Tc in cands:
            score, fitness, rmse, viol = _score(Tc, Pd, tpl, tree, frame, depth, o)
            if best is None or score > best[0] + 1e-9:
                best = (score, Tc, fitness, rmse, viol)
    assert best is not None
    if _doubtful(best, o) and tpl.symmetry not in ("sphere", "cylinder"):  # a turn changes nothing there
        best = _try_quarter_turns(best, P, Pd, Pw, tpl, tree, table, frame, depth, o)
    score, T, fitness, rmse, viol = best
    pose = ObjectPose(object_name=tpl.name, T_world_obj=T, box=posed_box(tpl.box, T), fitness=float(fitness), rmse=float(rmse))
    return PoseEstimate(pose, float(viol), float(np.clip(score, 0.0, 1.0)))
