"""Refinement: point-to-plane ICP from the best starts of the pose search, each pose verified.

ICP registers the observed points onto the model (observed -> model, then inverted: every
observed point has a partner on the complete model, not the reverse), first in yaw and
translation on the table, then once more in full 6-DoF (objects leaning in a pile).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from saygrasp.core.camera import RGBDFrame
from saygrasp.core.transforms import invert, make_transform, rotvec_to_matrix
from saygrasp.perception.pose_options import PoseOptions
from saygrasp.perception.pose_score import Candidate, doubtful, make_candidate
from saygrasp.perception.pose_search import Hypotheses
from saygrasp.perception.result import TablePlane
from saygrasp.perception.templates import ObjectTemplate


def icp(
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
        D = make_transform(rotvec_to_matrix(omega), tvec)  # moves observed points in the model frame
        T = T @ invert(D)
        if angle < 1e-4 and np.linalg.norm(tvec) < 1e-5:
            break
    return T


def refine(hyp: Hypotheses, T_wt: NDArray, Pd: NDArray, Pw: NDArray, tpl: ObjectTemplate, tree: cKDTree,
           table: TablePlane, frame: RGBDFrame, depth: NDArray, o: PoseOptions) -> tuple[Candidate, Candidate, list[Candidate]]:
    """ICP from the ranked starts (table frame ``T_wt``); (the best scoring, the one that explains the
    most seen points, every pose tried)."""
    best: Candidate | None = None
    most: Candidate | None = None  # the candidate that explains most seen points (a quarter turn keeps that)
    tried: list[Candidate] = []
    for rank, h in enumerate(hyp.order):
        T = T_wt @ hyp.T_table_obj(h)
        # Past the first few, refine only while the best so far is doubtful (a partly hidden
        # object whose seen part fits a wrong resting pose or yaw better before refinement).
        if rank >= o.n_refine and best is not None and not doubtful(best, o) and h not in hyp.must:
            continue
        T = icp(Pd, Pw, tpl, tree, T, o.icp_iters, planar_axis=table.normal)
        cands = [T, icp(Pd, Pw, tpl, tree, T, o.icp_6d_iters, planar_axis=None)] if o.refine_6d else [T]
        for Tc in cands:
            c = make_candidate(Tc, Pd, tpl, tree, frame, depth, o)
            tried.append(c)
            if best is None or c.score > best.score + 1e-9:
                best = c
            if most is None or c.fitness > most.fitness + 1e-9:
                most = c
    assert best is not None and most is not None
    return best, most, tried
