"""The candidates of one object, generated and checked: the WSGS box grasp first, then the
box-derived families, antipodal pairs and wall pinches (``"full"``), checked in batches, the
likeliest first, until enough feasible grasps are found.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.grasp import Grasp
from saygrasp.grasp.antipodal import antipodal_candidates
from saygrasp.grasp.candidates import (
    box_axis_candidates,
    lift_clear_of_table,
    side_candidates,
    top_down_candidates,
)
from saygrasp.grasp.collision import CheckResult
from saygrasp.grasp.edge import edge_candidates, overhangs_enough
from saygrasp.grasp.envelope import surely_hits_table
from saygrasp.grasp.options import GraspOptions
from saygrasp.grasp.prepare import GraspScene
from saygrasp.grasp.rim import rim_candidates

EDGE_NEAR = 0.12  # m inside a seen table edge within which wall pinches are not refused as under the table unchecked

# (T_world_tcp, opening, width, kind, reason) of refused candidates, as arrays.
RefusedBatch = tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray, NDArray]


def looks_reachable(T_world_tcp: NDArray, opt: GraspOptions) -> NDArray[np.bool_]:
    """(C,) whether the wrist at the pre-grasp pose is within ``opt.reach_xy`` of the arm's base (horizontally)."""
    wrist = T_world_tcp[:, :3, 3] - (opt.wrist_back + opt.pregrasp_distance) * T_world_tcp[:, :3, 2]
    return np.hypot(wrist[:, 0] - opt.base_xy[0], wrist[:, 1] - opt.base_xy[1]) <= opt.reach_xy


@dataclass(frozen=True)
class Candidates:
    """Generated candidates: poses, kinds and family (0 box grasp, 1-3 box families, 4 antipodal, 5 rim,
    6 across an overhang's thickness)."""

    T_world_tcp: NDArray[np.float64]
    kinds: NDArray
    family: NDArray[np.int64]
    dropped: RefusedBatch  # rim pinches refused before the point checks (under the table)

    @property
    def n_dropped(self) -> int:
        return len(self.dropped[0])


def generate(scene: GraspScene, box_grasp: Grasp, strategy: str, rng: np.random.Generator) -> Candidates:
    """The box grasp first, then the families, then antipodal pairs and wall pinches."""
    box, gripper, opt, h = scene.box, scene.gripper, scene.options, scene.table_height
    limit = gripper.max_opening - opt.width_margin
    families = [box_axis_candidates(box, gripper), top_down_candidates(box, gripper), side_candidates(box, gripper)]
    if strategy == "full":
        families.append(antipodal_candidates(scene.samples, scene.normals, limit, opt.friction, rng, opt.antipodal_pairs,
                                             n_sources=opt.antipodal_sources))
        families.append(rim_candidates(scene.samples, scene.normals, gripper, opt.friction, rng, opt.rim_max_wall,
                                       opt.rim_pairs, opt.rim_sources))
    if scene.table_edge is not None and overhangs_enough(scene.samples, scene.table_edge, gripper):
        families.append(edge_candidates(scene.samples, scene.table_edge, gripper, rng))
    family = np.concatenate([np.full(len(f[0]), k + 1) for k, f in enumerate(families)])
    T_all = np.concatenate([f[0] for f in families])
    kinds = np.concatenate([f[1] for f in families])
    # The box families are raised until the fingertips clear the table. Antipodal pairs are not: raised,
    # a pair across a spoon lying flat closed on its upper part and slipped (clutter_pile, both arms,
    # 20 rounds); the contact check sees only what lies between the pads and cannot tell.
    T_all[family < 4] = lift_clear_of_table(T_all[family < 4], gripper, h, opt.table_clearance)
    # Rim pinches are not lifted (they sit at the wall's edge); those whose hand is below the table
    # at any opening (most of a plate's) are rejected here without the point checks, and counted.
    low = (family == 5) & surely_hits_table(T_all, gripper, h, opt.table_clearance, opt.pregrasp_distance,
                                            2 * opt.approach_clearance, opt.wrist)
    if scene.table_edge is not None:  # near a seen edge the hand may reach below the top: the checks decide
        low &= scene.table_edge.beyond(T_all[:, :2, 3]) < -EDGE_NEAR
    n_low = int(low.sum())
    dropped = (T_all[low], np.full(n_low, 2 * opt.approach_clearance), np.full(n_low, np.nan), kinds[low],
               np.full(n_low, "hits_table", dtype=object))
    T_all, kinds, family = T_all[~low], kinds[~low], family[~low]
    T_all = np.concatenate([box_grasp.T_world_tcp[None], T_all])
    kinds = np.concatenate([np.array(["box"], dtype=object), kinds])
    family = np.concatenate([[0], family])
    return Candidates(T_all, kinds, family, dropped)


@dataclass
class Checked:
    """What the checks found so far: feasible grasps, refused batches and their reasons."""

    scene: GraspScene
    feasible: list[Grasp] = field(default_factory=list)
    refused: list[RefusedBatch] = field(default_factory=list)
    counts: dict[str, int] = field(default_factory=dict)
    n_checked: int = 0
    n_reachable: int = 0

    def check(self, T: NDArray[np.float64], kinds: NDArray) -> tuple[CheckResult, NDArray[np.bool_]]:
        """Check one batch; the feasible go to ``feasible``, the rest (with their reason) to ``refused``."""
        opt = self.scene.options
        checks = self.scene.check(T)
        self.n_checked += len(T)
        ok = checks.reason == ""
        s = self.scene.score(checks)
        self.feasible.extend(_grasps(checks, np.nonzero(ok)[0], kinds, s, opt.pregrasp_distance))
        self.n_reachable += int((ok & looks_reachable(checks.T_world_tcp, opt)).sum())
        bad = ~ok
        self.refused.append((checks.T_world_tcp[bad], checks.opening[bad], checks.width[bad], kinds[bad], checks.reason[bad]))
        for r in checks.reason[bad]:
            self.counts[str(r)] = self.counts.get(str(r), 0) + 1
        return checks, ok


def check_in_turn(checked: Checked, cands: Candidates) -> str:
    """Check the likeliest first (gravity-aligned, near the centre of mass), taking the families in
    turn so that one whose every member fails (a mug's body) does not hide the others, and stop
    once enough pass. The paper's grasp is always checked first; returns what its check said."""
    scene, opt = checked.scene, checked.scene.options
    T_all, kinds, family = cands.T_world_tcp, cands.kinds, cands.family
    prior = -T_all[:, 2, 2] - 3.0 * np.linalg.norm(T_all[:, :3, 3] - scene.com, axis=1) / max(scene.object_radius, 1e-3)
    prior -= 10.0 * ~looks_reachable(T_all, opt)
    rank = np.empty(len(T_all))
    for k in np.unique(family):
        members = np.nonzero(family == k)[0]
        rank[members[np.argsort(-prior[members], kind="stable")]] = np.arange(len(members))
    remaining = np.lexsort((family, rank))
    passed = np.zeros(family.max() + 1)
    tried = np.zeros(family.max() + 1)
    box_check = ""
    while len(remaining):
        idx, remaining = remaining[: opt.chunk], remaining[opt.chunk :]
        first = checked.n_checked == 0
        checks, ok = checked.check(T_all[idx], kinds[idx])
        if first:
            box_check = str(checks.reason[0])
        if checked.n_reachable >= opt.enough or len(checked.feasible) >= opt.max_returned * 3:
            break
        # Families that work get checked first from now on (a mug's body fails every box
        # family, its rim and handle pairs do not); ties keep the round-robin order.
        np.add.at(tried, family[idx], 1)
        np.add.at(passed, family[idx], ok)
        rate = passed / np.maximum(tried, 1)
        remaining = remaining[np.argsort(-rate[family[remaining]], kind="stable")]
    return box_check


def check_denser_rims(checked: Checked, rng: np.random.Generator) -> None:
    """A denser second draw of wall pinches (new pairs; the first draw's were all checked), for when
    few feasible grasps leave the motion planner little choice."""
    scene, opt = checked.scene, checked.scene.options
    gripper, h = scene.gripper, scene.table_height
    T_d, kinds_d = rim_candidates(scene.samples, scene.normals, gripper, opt.friction, rng, opt.rim_max_wall,
                                  opt.rim_pairs_dense, opt.rim_sources_dense)
    low_d = surely_hits_table(T_d, gripper, h, opt.table_clearance, opt.pregrasp_distance,
                              2 * opt.approach_clearance, opt.wrist)
    checked.counts["hits_table"] = checked.counts.get("hits_table", 0) + int(low_d.sum())
    T_d, kinds_d = T_d[~low_d], kinds_d[~low_d]
    order = np.argsort(T_d[:, 2, 2] + 3.0 * np.linalg.norm(T_d[:, :3, 3] - scene.com, axis=1) / max(scene.object_radius, 1e-3)
                       + 10.0 * ~looks_reachable(T_d, opt), kind="stable")
    for start in range(0, len(order), opt.chunk):
        idx = order[start:start + opt.chunk]
        checked.check(T_d[idx], kinds_d[idx])
        if checked.n_reachable >= opt.enough:
            break


def check_level_pairs(checked: Checked, rng: np.random.Generator) -> None:
    """The last resort when nothing else fits: antipodal pairs drawn again, each closing level
    (``antipodal.level_copies``: a ring's tube lying flat). Only then: on a spoon, a level copy
    outranked the top-down grasp that lifted it, and slipped (clutter_pile, Panda)."""
    scene, opt = checked.scene, checked.scene.options
    limit = scene.gripper.max_opening - opt.width_margin
    T, kinds = antipodal_candidates(scene.samples, scene.normals, limit, opt.friction, rng, opt.antipodal_pairs,
                                    n_sources=opt.antipodal_sources, level=True)
    for start in range(0, len(T), opt.chunk):
        checked.check(T[start:start + opt.chunk], kinds[start:start + opt.chunk])
        if checked.n_reachable >= opt.enough:
            break


def _grasps(checks: CheckResult, idx: NDArray, kinds: NDArray, scores: NDArray, pregrasp: float) -> list[Grasp]:
    return [
        Grasp(
            T_world_tcp=checks.T_world_tcp[i],
            opening=float(checks.opening[i]),
            object_width=float(checks.width[i]) if np.isfinite(checks.width[i]) else float("nan"),
            kind=str(kinds[i]),
            score=float(scores[i]),
            pregrasp_distance=pregrasp,
        )
        for i in idx
    ]
