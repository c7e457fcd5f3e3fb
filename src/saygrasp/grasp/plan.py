"""``plan_grasps``: from an estimated pose, the object's mesh and the observed scene to a ranked
list of grasps the gripper can close on, or a ``GraspError`` that says why there is none.

Strategies (so each addition's gain can be measured):
* ``"wsgs_box"``: the paper's grasp alone (``box_grasp.py``): box centre, eq. 12-15,
  the gripper's width limit. Returned unchecked, exactly as the paper would send it;
  ``GraspPlan.box_check`` says what the collision and contact checks think of it.
* ``"candidates"``: the box grasp plus the box-derived families (``candidates.py``),
  each checked against the observed scene, the table and the object itself.
* ``"full"`` (default): also antipodal point pairs on the posed mesh (``antipodal.py``) and
  pinches of thin walls at their edge: rims, handles (``rim.py``).

Nothing here reads the simulator: the pose is an estimate, the obstacles are
observed points.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import trimesh
from numpy.typing import NDArray

from saygrasp.core.errors import GraspError
from saygrasp.core.grasp import Grasp
from saygrasp.core.gripper import GripperGeometry
from saygrasp.core.pose import ObjectPose
from saygrasp.core.table_edge import TableEdge
from saygrasp.grasp.blockers import BlockedGrasps, HemmedIn, LiesFlat
from saygrasp.grasp.box_grasp import wsgs_box_grasp
from saygrasp.grasp.options import QUALITY, GraspOptions
from saygrasp.grasp.planner_boxes import PlannerBoxes
from saygrasp.grasp.prepare import GraspScene, prepare_scene, validate
from saygrasp.grasp.refusal import (
    box_footprint,
    failure_fix,
    failure_message,
    lies_flat,
)
from saygrasp.grasp.search import (
    Checked,
    check_denser_rims,
    check_in_turn,
    check_level_pairs,
    generate,
    looks_reachable,
)
from saygrasp.grasp.seen import closing_on_seen

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class _Rejected:
    """The checked-and-failed candidates as arrays (building thousands of Grasp objects up front
    would cost more than checking them)."""

    T_world_tcp: NDArray[np.float64]
    opening: NDArray[np.float64]
    width: NDArray[np.float64]
    kind: NDArray
    reason: NDArray
    pregrasp: float


@dataclass(frozen=True)
class GraspPlan:
    """Feasible grasps best first, and the checked ones that were not, with their reason."""

    object_name: str
    strategy: str
    candidates: list[Grasp]
    reason_counts: dict[str, int] = field(default_factory=dict)
    box_check: str = ""  # "" if the plain WSGS box grasp passes the checks, else why not
    n_generated: int = 0
    n_checked: int = 0
    timings: dict[str, float] = field(default_factory=dict)
    _rejected: _Rejected | None = field(default=None, repr=False)

    @property
    def best(self) -> Grasp:
        return self.candidates[0]

    @property
    def rejected(self) -> list[tuple[Grasp, str]]:
        """(grasp, reason) for every checked candidate that failed; reasons are ``collision.REASONS``."""
        r = self._rejected
        if r is None:
            return []
        return [
            (Grasp(r.T_world_tcp[i], float(r.opening[i]), float(r.width[i]), str(r.kind[i]), 0.0, r.pregrasp), str(r.reason[i]))
            for i in range(len(r.reason))
        ]



def plan_grasps(
    pose: ObjectPose,
    mesh: trimesh.Trimesh,
    scene_points_world: NDArray | None,
    table_height: float,
    gripper: GripperGeometry,
    strategy: str = "full",
    rng: np.random.Generator | None = None,
    options: GraspOptions | None = None,
    planner_boxes: PlannerBoxes | None = None,
    parts: Sequence[trimesh.Trimesh] | None = None,
    table_edge: TableEdge | None = None,
) -> GraspPlan:
    """Ranked grasps for ``pose.object_name`` (see the module doc for the strategies).

    ``mesh`` is the library's model-frame mesh (``pose.T_world_obj`` places it);
    ``scene_points_world`` everything observed above the table (the object's own
    points included: they are told apart by their distance to the posed mesh). ``planner_boxes``: the
    motion planner's obstacles (``PlanningScene.obstacle_boxes``); with them no grasp is offered whose
    hand the planner would find too close to one on its way in. ``parts``: the object's convex parts
    (model frame, as the physics collides it); with them contacts are judged on their outer surface.
    ``table_edge``: a seen table edge; an object overhanging it gets grasps across its thickness there.
    Raises ``GraspError("cannot grasp: ...")`` when no candidate is feasible.
    """
    t0 = time.perf_counter()
    opt = options or GraspOptions()
    rng = rng if rng is not None else np.random.default_rng(0)
    vertices, faces, points = validate(pose, mesh, scene_points_world, table_height, gripper, strategy)
    box_grasp, box_reason = wsgs_box_grasp(pose.box, gripper, opt.width_margin, opt.approach_clearance, opt.pregrasp_distance)
    scene = prepare_scene(pose, vertices, faces, points, table_height, gripper, opt, rng, planner_boxes, parts,
                          table_edge)
    t_prep = time.perf_counter()
    if strategy == "wsgs_box":
        return _box_grasp_only(pose.object_name, scene, box_grasp, box_reason, {"prepare": t_prep - t0}, t0)

    cands = generate(scene, box_grasp, strategy, rng)
    t_gen = time.perf_counter()
    checked = Checked(scene, refused=[cands.dropped], counts={"hits_table": cands.n_dropped} if cands.n_dropped else {})
    box_check = check_in_turn(checked, cands)
    if strategy == "full" and checked.n_reachable < opt.few_feasible:
        check_denser_rims(checked, rng)
    if strategy == "full" and not checked.feasible:
        check_level_pairs(checked, rng)
    t_check = time.perf_counter()
    timings = {"prepare": t_prep - t0, "generate": t_gen - t_prep, "check": t_check - t_gen}
    if not checked.feasible:
        # An object with no model is "the object", not "unknown", in what the person is told.
        raise _refusal("the object" if pose.observed_mesh is not None else pose.object_name, scene, checked.counts,
                       checked.refused)
    # Best first among those that look reachable, then the rest (the motion planner decides).
    feasible = checked.feasible
    if pose.observed_mesh is not None:
        feasible = closing_on_seen(feasible, scene.target_points[len(scene.samples):], gripper)
        if not feasible:
            raise GraspError("cannot grasp: every grasp of the object that fits closes only on the part of it the "
                             "camera did not see", "give the camera another view, or name it if it is in the library")
    T_feasible = np.array([g.T_world_tcp for g in feasible])
    reach = looks_reachable(T_feasible, opt)
    value = np.array([g.score for g in feasible])
    if pose.observed_mesh is not None and opt.quality != "analytic":
        value = ranking_value(feasible, points, table_height, gripper, opt.quality)
        timings["quality"] = time.perf_counter() - t_check
    # Where the view cannot tell the pose from another (ObjectPose.alternatives), the grasps that work
    # under every one of them come first: they do not depend on which one is right.
    robust = np.ones(len(feasible), dtype=bool)
    for other in pose.alternatives:
        robust &= prepare_scene(other, vertices, faces, points, table_height, gripper, opt, rng, planner_boxes, parts,
                                table_edge).check(T_feasible).reason == ""
    order = sorted(range(len(feasible)), key=lambda i: (not reach[i], not robust[i], -value[i]))
    feasible = [feasible[i] for i in order]
    timings["total"] = time.perf_counter() - t0
    n_all = len(cands.T_world_tcp)
    log.debug("grasp %s: %d feasible, %d checked of %d in %.1f ms", pose.object_name, len(feasible), checked.n_checked,
              n_all, 1000 * timings["total"])
    rejected = _Rejected(*(np.concatenate(parts) for parts in zip(*checked.refused)), pregrasp=opt.pregrasp_distance)
    return GraspPlan(pose.object_name, strategy, feasible[: opt.max_returned], checked.counts, box_check,
                     n_all + cands.n_dropped, checked.n_checked, timings, rejected)


def ranking_value(grasps: list[Grasp], points: NDArray, table_height: float, gripper: GripperGeometry,
                  quality: str) -> NDArray[np.float64]:
    """What the feasible grasps of an object with no model are ranked by: ``"learned"`` the learned
    lift probability, ``"both"`` its product with the analytic score."""
    from saygrasp.grasp.learned import rank

    if quality not in QUALITY:
        raise ValueError(f"GraspOptions.quality must be one of {QUALITY}, not {quality!r}")
    p = rank(grasps, points, gripper, table_height)
    return p if quality == "learned" else p * np.array([g.score for g in grasps])


def _box_grasp_only(name: str, scene: GraspScene, box_grasp: Grasp, box_reason: str, timings: dict[str, float],
                    t0: float) -> GraspPlan:
    """The paper's grasp alone, returned unchecked; ``box_check`` says what the checks think of it."""
    gripper, opt = scene.gripper, scene.options
    if box_reason:
        raise GraspError(
            f"cannot grasp: {name} is {1000 * box_grasp.object_width:.0f} mm across where the WSGS box grasp "
            f"closes, the {gripper.name} opens {1000 * gripper.max_opening:.0f} mm",
            "try strategy='full', which also grasps across other sections",
        )
    checks = scene.check(box_grasp.T_world_tcp[None])
    s = scene.score(checks)
    grasp = Grasp(box_grasp.T_world_tcp, box_grasp.opening, box_grasp.object_width, "box", float(s[0]),
                  opt.pregrasp_distance)
    timings = {**timings, "total": time.perf_counter() - t0}
    return GraspPlan(name, "wsgs_box", [grasp], {}, str(checks.reason[0]), 1, 1, timings)


def _refusal(name: str, scene: GraspScene, counts: dict[str, int], refused: list) -> GraspError:
    """The most specific reason nothing works, and its fix (``refusal.py``); ``HemmedIn`` (with the
    grasps that fit but hit a neighbour, for the app to clear the way) when some fit."""
    box, gripper, opt = scene.box, scene.gripper, scene.options
    limit = gripper.max_opening - opt.width_margin
    box_narrowest = 2.0 * float(np.min(box.half_extents))
    problem = failure_message(name, box, scene.table_height, gripper, opt, counts)
    horizontal, top = box_footprint(box, scene.table_height)
    flat = lies_flat(horizontal, top, limit)
    fix = failure_fix(counts, box_narrowest, limit, flat)
    if not counts.get("hits_scene"):
        # Nothing in the way, no grasp from above fits, it is lower than it is wide and its thickness fits the
        # hand: slid over a table edge it can be taken across its thickness (app.slide_to_edge). Wider than the
        # stroke every way is one reason (a book); a phone 71 mm wide under an 80 mm stroke, whose every top
        # grasp hits the table or is too wide by the camera's few mm, is another.
        low = 2.0 * top < horizontal and box_narrowest <= limit
        return LiesFlat(problem, fix) if low else GraspError(problem, fix)
    T, opening, reason = (np.concatenate([batch[k] for batch in refused]) for k in (0, 1, 4))
    hit = reason == "hits_scene"
    return HemmedIn(problem, fix, BlockedGrasps(T[hit], opening[hit], opt.pregrasp_distance, scene.obstacle_clearance))
