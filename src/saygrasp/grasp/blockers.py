"""Which observed neighbours stand in the way of the grasps that fit the object.

A candidate refused as ``hits_scene`` fits the object and clears the table; only something next to
it is in the way (``collision.py`` runs that check last). When every grasp is refused, the refusal
(``HemmedIn``) carries those candidates, and ``blocking_counts`` tells, for groups of observed points
(perception's proposals, handed in as plain arrays: this stage never imports perception), how many of
them each group blocks, and how many it blocks on its own (moving it alone would free those grasps).
The same swept hand as the check (fingers at the grasp's opening and the palm, swept back by the
pre-grasp distance, the gap between the fingers included) and the same clearance.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.errors import GraspError
from saygrasp.core.gripper import GripperGeometry
from saygrasp.grasp.collision import to_tcp_frames, voxel_downsample
from saygrasp.grasp.envelope import Envelope

# At most this many blocked candidates are tested against the neighbours (the best-placed first is not
# known here, so an even subsample): enough to tell which neighbour blocks most.
MAX_TESTED = 400
# Neighbour points are thinned to one per voxel this size (m) before the test.
VOXEL = 0.005


@dataclass(frozen=True)
class BlockedGrasps:
    """The candidates that fit the object but would hit something next to it (world TCP poses)."""

    T_world_tcp: NDArray[np.float64]  # (C, 4, 4)
    opening: NDArray[np.float64]  # (C,)
    pregrasp: float
    clearance: float  # the hand's clearance from obstacle points the check used (m)

    def __len__(self) -> int:
        return len(self.opening)


class LiesFlat(GraspError):
    """No grasp works, nothing is in the way, and the object lies flat (lower than it is wide) with a
    thickness the hand fits: an edge grasp (slid over a table edge, ``grasp/slide.py``) can take it."""


class HemmedIn(GraspError):
    """No grasp works and some fit the object: neighbours are in the way. ``blocked`` holds those grasps."""

    def __init__(self, problem: str, fix: str, blocked: BlockedGrasps) -> None:
        super().__init__(problem, fix)
        self.blocked = blocked


def blocking_counts(blocked: BlockedGrasps, gripper: GripperGeometry,
                    groups: Sequence[NDArray[np.float64]]) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """(alone, total) per group of observed points: how many blocked grasps only that group is in the
    way of, and how many it is in the way of at all. A group of no points blocks nothing."""
    n = len(blocked)
    alone, total = np.zeros(len(groups), dtype=np.int64), np.zeros(len(groups), dtype=np.int64)
    if n == 0 or not groups:
        return alone, total
    pick = np.linspace(0, n - 1, min(n, MAX_TESTED)).round().astype(int)
    T, opening = blocked.T_world_tcp[pick], blocked.opening[pick]
    env = Envelope.of(gripper, opening, blocked.pregrasp)
    hits = np.zeros((len(groups), len(pick)), dtype=bool)
    for g, points in enumerate(groups):
        P = np.asarray(points, dtype=float).reshape(-1, 3)
        P = voxel_downsample(P[np.all(np.isfinite(P), axis=1)], VOXEL)
        if len(P):
            hits[g] = env.distance(*to_tcp_frames(T, P)).min(axis=1) <= blocked.clearance
    sole = hits & (hits.sum(axis=0) == 1)
    return sole.sum(axis=1), hits.sum(axis=1)
