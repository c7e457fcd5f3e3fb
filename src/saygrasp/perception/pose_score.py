"""Verification of a pose against the view: the score (inliers x residual tightness less the
surface the camera sees through), and the space other objects fill (a partly hidden object's
model must not reach in under a neighbour's seen top)."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray
from scipy.ndimage import binary_dilation
from scipy.spatial import cKDTree

from saygrasp.core.camera import RGBDFrame
from saygrasp.core.transforms import invert
from saygrasp.perception.pose_options import PoseOptions
from saygrasp.perception.pose_view import free_space_violation
from saygrasp.perception.result import Proposal
from saygrasp.perception.templates import ObjectTemplate

VIOLATION_WEIGHT = 1.5  # score lost per share of model surface where the view says none can be


@dataclass(frozen=True)
class Candidate:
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

    def beats(self, other: Candidate, tie: float) -> bool:
        """Ranked by score; within ``tie`` of each other by ``key``. Occupancy only breaks near
        ties: a right pose of an object that others lie on is "inside" them too (a wide box
        half under a pile: 0.49 of it, at score 0.82 against 0.42 for a quarter turn)."""
        if abs(self.score - other.score) <= tie:
            return self.key > other.key + 1e-9
        return self.score > other.score


@dataclass(frozen=True)
class Columns:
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


def occupied_columns(proposal: Proposal, tpl: ObjectTemplate, frame: RGBDFrame, depth: NDArray, T_tw: NDArray,
                      top_m: float, cell: float = 0.005) -> Columns:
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
        return Columns(T_tw, reach, cell, np.full((1, 1), -np.inf))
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
    return Columns(T_tw, reach, cell, top)


def with_occupied(c: Candidate, tpl: ObjectTemplate, columns: Columns | None, o: PoseOptions) -> Candidate:
    if columns is None:
        return c
    p = tpl.points @ c.T[:3, :3].T + c.T[:3, 3]
    return replace(c, occupied=float(columns.inside(p, o.occupied_tol_m).mean()))


def score_pose(T: NDArray, Pd: NDArray, tpl: ObjectTemplate, tree: cKDTree, frame: RGBDFrame, depth: NDArray,
               o: PoseOptions) -> tuple[float, float, float, float]:
    """(score, fitness, rmse, free-space violation) of one pose: inliers, residual tightness, seen-through surface."""
    fitness, rmse = evaluate_fit(Pd, tpl, tree, T, o.inlier_m)
    viol = free_space_violation(T, tpl, frame, depth, o.free_space_tol_m)
    # A model of the wrong size still puts most points within the inlier band (a 9 cm
    # ball on an 8 cm orange); their residual tells. Right models leave ~1.5-2 mm here.
    tight = float(np.exp(-0.5 * (max(0.0, rmse - o.rmse_ok_m) / 0.0015) ** 2)) if np.isfinite(rmse) else 0.0
    return fitness * tight - VIOLATION_WEIGHT * viol, fitness, rmse, viol


def doubtful(best: Candidate, o: PoseOptions) -> bool:
    """A pose that puts surface where the camera sees through, explains too few of the seen points,
    or reaches in under another object's seen top."""
    return best.viol > o.quarter_turn_viol or best.fitness < o.quarter_turn_fitness or best.occupied > o.occupied_doubt


def make_candidate(T: NDArray, Pd: NDArray, tpl: ObjectTemplate, tree: cKDTree, frame: RGBDFrame, depth: NDArray,
                   o: PoseOptions, columns: Columns | None = None) -> Candidate:
    score, fitness, rmse, viol = score_pose(T, Pd, tpl, tree, frame, depth, o)
    return with_occupied(Candidate(score, T, fitness, rmse, viol), tpl, columns, o)


def evaluate_fit(obs: NDArray, tpl: ObjectTemplate, tree: cKDTree, T: NDArray, inlier: float) -> tuple[float, float]:
    """(share of the observed points within ``inlier`` of the posed model, their RMS distance)."""
    Ti = invert(T)
    q = obs @ Ti[:3, :3].T + Ti[:3, 3]
    dist, _ = tree.query(q)
    ok = dist < inlier
    rmse = float(np.sqrt(np.mean(dist[ok] ** 2))) if ok.any() else float("inf")
    return float(ok.mean()), rmse
