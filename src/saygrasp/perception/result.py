"""Typed results of the perception stage (frozen dataclasses, numpy inside)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import ConvexHull

from saygrasp.core.pose import ObjectPose
from saygrasp.core.table_edge import TableEdge

PerceptionStatus = Literal["ok", "not_found", "ambiguous"]


@dataclass(frozen=True)
class TablePlane:
    """The support plane found in the data: points p with ``normal @ p + offset == 0``.

    ``normal`` points up (world z > 0). ``height`` is the plane's z under the
    observed table region's centre. ``hull_xy`` (K, 2) is the convex hull of the
    table points in world x/y: objects are what stands above it inside it.
    """

    normal: NDArray[np.float64]
    offset: float
    height: float
    hull_xy: NDArray[np.float64]
    inlier_fraction: float = 0.0
    # Depth noise measured on the table itself: std (m) at 1 m, growing with depth squared
    # (stereo and time-of-flight cameras); ~0 for exact (simulated) depth.
    noise_at_1m: float = 0.0
    # The stretches of the outline the camera saw the table end at (``perception.table_edges``), longest first.
    edges: tuple[TableEdge, ...] = ()

    def noise_std(self, depth: NDArray[np.float64]) -> NDArray[np.float64]:
        """Expected depth-noise std (m) at camera depths ``depth`` (m)."""
        return self.noise_at_1m * np.square(np.asarray(depth, dtype=float))

    def signed_height(self, points: NDArray[np.float64]) -> NDArray[np.float64]:
        """Height of (N, 3) world points above the plane, metres."""
        return np.asarray(points, dtype=float) @ self.normal + self.offset

    def inside_xy(self, points: NDArray[np.float64], margin: float = 0.0) -> NDArray[np.bool_]:
        """Whether points' x/y lie inside the table hull, grown by ``margin`` metres."""
        pts = np.asarray(points, dtype=float)[:, :2]
        hull = ConvexHull(self.hull_xy)
        eq = hull.equations  # (F, 3): a x + b y + c <= 0 inside
        return np.all(pts @ eq[:, :2].T + eq[:, 2] <= margin, axis=1)


@dataclass(frozen=True)
class Proposal:
    """One instance candidate (the SISM role of WSGS eq. 3-4).

    ``mask`` (H, W) bool; ``points_world`` (N, 3) its observed points,
    ``lab`` (N, 3) their CIELAB colours, ``normals_world`` (N, 3) unit normals;
    ``r_vis`` in [0, 1]: 1 - the share of its outline hidden by something nearer
    the camera or cut by the image border (the visibility ratio of eq. 7).
    """

    mask: NDArray[np.bool_]
    confidence: float
    points_world: NDArray[np.float64]
    centroid_world: NDArray[np.float64]
    lab: NDArray[np.float64]
    normals_world: NDArray[np.float64]
    r_vis: float
    heights: NDArray[np.float64]
    # Proposals sharing an id (>= 0) lie on one smooth surface, cut apart by colour only: maybe one
    # multi-coloured object (perception/join_colours.py).
    surface: int = -1

    @property
    def n_pixels(self) -> int:
        return int(self.mask.sum())


@dataclass(frozen=True)
class MatchScore:
    """WSGS eq. 5-7 terms for one proposal against one library object."""

    proposal_index: int
    object_name: str
    s_sem: float
    s_appe: float
    s_geo: float
    s_context: float
    r_vis: float
    total: float


@dataclass(frozen=True)
class ProposalVerdict:
    """What a proposal is (recognition over the whole library) and how well it fits the command."""

    proposal_index: int
    best_object: str
    best_object_probability: float
    s_sem: float
    s_appe: float
    s_geo: float
    s_context: float
    r_vis: float
    total: float


@dataclass(frozen=True)
class PerceptionResult:
    """Everything perception found in one view for one command."""

    status: PerceptionStatus
    reason: str
    proposals: tuple[Proposal, ...]
    scores: tuple[MatchScore, ...]
    verdicts: tuple[ProposalVerdict, ...]
    target_index: int | None
    target_object: str | None
    target_score: float
    runner_up_index: int | None
    runner_up_score: float
    ambiguous: bool
    pose: ObjectPose | None
    table: TablePlane | None
    scene_points_world: NDArray[np.float64]
    timings: dict[str, float] = field(default_factory=dict)
    # Asked back because the named object is here only in other colours: those colours.
    seen_colours: tuple[str, ...] = ()
    # Asked back because several objects remain after the exclusions (or for an "anything"): them,
    # as "the green apple", in the order of their scores.
    options: tuple[str, ...] = ()
    # Proposals left out because they match one of the command's exclusions.
    excluded: tuple[int, ...] = ()
    # Not found: what may be the target but shows too little of it to tell (perception.doubt.glimpsed).
    glimpses: tuple[int, ...] = ()

    @property
    def target(self) -> Proposal | None:
        return None if self.target_index is None else self.proposals[self.target_index]

    def score(self, proposal_index: int, object_name: str) -> MatchScore:
        for s in self.scores:
            if s.proposal_index == proposal_index and s.object_name == object_name:
                return s
        raise KeyError((proposal_index, object_name))

    def to_dict(self) -> dict:
        """A JSON-ready summary (no masks or point clouds)."""
        pose = None
        if self.pose is not None:
            pose = {
                "object_name": self.pose.object_name,
                "T_world_obj": self.pose.T_world_obj.round(6).tolist(),
                "fitness": round(float(self.pose.fitness), 4),
                "rmse_m": round(float(self.pose.rmse), 6),
                "box": {
                    "center": self.pose.box.center.round(5).tolist(),
                    "R": self.pose.box.R.round(6).tolist(),
                    "half_extents": self.pose.box.half_extents.round(5).tolist(),
                },
            }
        return {
            "status": self.status,
            "reason": self.reason,
            "target_index": self.target_index,
            "target_object": self.target_object,
            "target_score": round(float(self.target_score), 4),
            "runner_up_index": self.runner_up_index,
            "runner_up_score": round(float(self.runner_up_score), 4),
            "ambiguous": self.ambiguous,
            "options": list(self.options),
            "excluded": list(self.excluded),
            "pose": pose,
            "table": None
            if self.table is None
            else {"normal": self.table.normal.round(5).tolist(), "offset": round(self.table.offset, 5), "height": round(self.table.height, 5)},
            "proposals": [
                {
                    "index": v.proposal_index,
                    "pixels": self.proposals[v.proposal_index].n_pixels,
                    "confidence": round(self.proposals[v.proposal_index].confidence, 3),
                    "centroid_world": self.proposals[v.proposal_index].centroid_world.round(4).tolist(),
                    "looks_like": v.best_object,
                    "looks_like_probability": round(v.best_object_probability, 3),
                    "s_sem": round(v.s_sem, 3),
                    "s_appe": round(v.s_appe, 3),
                    "s_geo": round(v.s_geo, 3),
                    "s_context": round(v.s_context, 3),
                    "r_vis": round(v.r_vis, 3),
                    "score": round(v.total, 4),
                }
                for v in self.verdicts
            ],
            "timings_s": {k: round(v, 4) for k, v in self.timings.items()},
        }
