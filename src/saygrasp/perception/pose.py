"""6D pose by registering the CAD model to the chosen instance (WSGS eq. 8-11).

The steps, one module each:
  pose_search    starts from the table prior (resting pose x yaw), moved by the soft
                 assignment of eq. 9 and the weighted planar SVD of eq. 10, weighted by eq. 11
                 (W = alpha * geometric + beta * semantic similarity: how well each observed
                 point's colour matches the commanded / recognised colour, so points of a
                 touching neighbour count less);
  pose_refine    point-to-plane ICP from the best starts, in the plane and then in 6-DoF;
  pose_score     verification against the depth image (model surface that would hide what
                 the camera actually sees is penalised; for a partly hidden object, surface
                 inside another object's seen column breaks near ties), with pose_view;
  pose_symmetry  poses the fit alone cannot tell apart: quarter turns of a partly hidden box,
                 the yaw of a mug about its body's axis from its handle.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from saygrasp.core.camera import RGBDFrame
from saygrasp.core.pose import ObjectPose
from saygrasp.core.transforms import invert
from saygrasp.perception.bbox import posed_box
from saygrasp.perception.colour import similarity_to_rgb
from saygrasp.perception.pose_options import PoseOptions
from saygrasp.perception.pose_refine import refine
from saygrasp.perception.pose_score import (
    Candidate,
    doubtful,
    occupied_columns,
    with_occupied,
)
from saygrasp.perception.pose_search import search, table_frame
from saygrasp.perception.pose_view import shown_share
from saygrasp.perception.pose_symmetry import (
    half_turn,
    other_place,
    spin_axis_world,
    spun,
    sweep_both_ways,
    turn_doubtful,
)
from saygrasp.perception.result import Proposal, TablePlane
from saygrasp.perception.templates import ObjectTemplate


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
    # Semantic channel (eq. 11): colour agreement of each observed point.
    s_sem_pts = similarity_to_rgb(proposal.lab, target_rgb) if target_rgb is not None else np.ones(len(P))
    point_w = o.alpha + o.beta * s_sem_pts

    T_wt = table_frame(table, proposal.centroid_world)
    T_tw = invert(T_wt)
    hyp = search(P, proposal.normals_world, point_w, tpl, T_tw, frame.T_world_cam[:3, 3], rng, o)

    tree = cKDTree(tpl.points)
    sel_d = rng.choice(len(P), size=min(o.n_icp_points, len(P)), replace=False)
    Pd, Pw = P[sel_d], point_w[sel_d]
    best, most, tried = refine(hyp, T_wt, Pd, Pw, tpl, tree, table, frame, depth, o)

    round_ = tpl.symmetry in ("sphere", "cylinder")  # a turn about the vertical changes nothing there
    spin = spin_axis_world(best.T, tpl, table.normal)
    columns = None
    if spin is None and not round_ and proposal.r_vis < o.occupied_r_vis:
        # Partly hidden: what may sit where the camera cannot see. (Not for a mug's handle: a
        # handle the segmenter cut off is "another object" above the model's own handle.)
        columns = occupied_columns(proposal, tpl, frame, depth, T_tw, o.occupied_top_m)
        best, most = with_occupied(best, tpl, columns, o), with_occupied(most, tpl, columns, o)
    spread = 0.0
    if spin is not None:
        best, spread = sweep_both_ways(best, spin, tried, Pd, Pw, tpl, tree, table, frame, depth, o)
    elif doubtful(best, o) and not round_:
        best = turn_doubtful(best, most, P, Pd, Pw, tpl, tree, table, frame, depth, o, columns)
    others: list[Candidate] = []
    if o.half_turn and spin is None and not _turns_onto_itself(tpl, best.T, table.normal):
        best = spun(best, Pd, Pw, tpl, tree, table, frame, depth, o, columns)  # lying: the feature's roll too
        turned = half_turn(best, Pd, Pw, tpl, tree, table, frame, depth, o, columns)
        if turned.beats(best, o.occupied_tie):
            best, turned = turned, best
        if best.score - turned.score <= o.occupied_tie and other_place(best.T, turned.T, tpl, o.alternative_away_m,
                                                                          o.alternative_share):
            others.append(turned)
    shown = shown_share(best.T, tpl, frame, depth, proposal.mask, o.free_space_tol_m)
    return _estimate(best, tpl, spread, others, shown)


def _turns_onto_itself(tpl: ObjectTemplate, T: NDArray[np.float64], normal: NDArray[np.float64]) -> bool:
    """Whether a half turn about the table's normal changes nothing by the object's symmetry: a sphere, a box,
    a can (either end alike), or a round body standing on end."""
    if tpl.symmetry in ("sphere", "box", "cylinder_flip"):
        return True
    return tpl.symmetry == "cylinder" and abs(float(T[:3, 2] @ normal)) > 0.97 * float(np.linalg.norm(normal))


def _pose(c: Candidate, tpl: ObjectTemplate, alternatives: tuple[ObjectPose, ...] = (), shown: float = float("nan")
          ) -> ObjectPose:
    return ObjectPose(object_name=tpl.name, T_world_obj=c.T, box=posed_box(tpl.box, c.T), fitness=float(c.fitness),
                      rmse=float(c.rmse), alternatives=alternatives, shown=shown)


def _estimate(best: Candidate, tpl: ObjectTemplate, spread: float, others: list[Candidate], shown: float) -> PoseEstimate:
    pose = _pose(best, tpl, tuple(_pose(c, tpl) for c in others), shown)
    return PoseEstimate(pose, float(best.viol), float(np.clip(best.score, 0.0, 1.0)), spread)
