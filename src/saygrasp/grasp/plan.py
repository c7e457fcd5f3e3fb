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
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.pose import ObjectPose
from saygrasp.core.errors import GraspError
from saygrasp.grasp.antipodal import antipodal_candidates, sample_surface
from saygrasp.grasp.box_grasp import wsgs_box_grasp
from saygrasp.grasp.candidates import (
    box_axis_candidates,
    lift_clear_of_table,
    side_candidates,
    top_down_candidates,
)
from saygrasp.grasp.rim import rim_candidates
from saygrasp.grasp.collision import (
    CheckResult,
    check_candidates,
    split_scene_points,
    surely_hits_table,
    voxel_centres,
    voxel_downsample,
)
from saygrasp.grasp.scoring import score, score_terms
from saygrasp.core.grasp import Grasp
from saygrasp.core.gripper import GripperGeometry

log = logging.getLogger(__name__)

STRATEGIES = ("full", "candidates", "wsgs_box")

REASON_TEXT = {
    "no_contact": "would close on nothing",
    "one_sided": "would touch it with one pad only",
    "too_wide": "are wider than the opening",
    "slips": "would squeeze outside the friction cone",
    "hits_object": "would hit the object with a finger or the palm",
    "hits_scene": "would hit something next to it",
    "hits_table": "would hit the table",
    "from_below": "would come from below",
}


@dataclass(frozen=True)
class GraspOptions:
    """Tunables of ``plan_grasps`` (SI units)."""

    # The object must be this much narrower than the full stroke: 2 mm a side for the pose error
    # across the fingers. Measured on clutter_pile (Panda, 100 rounds, 127 grasps opened to within
    # 15 mm of the object's width): the room the estimate promised each finger and the true pose
    # did not give, p50 0.1 / p90 1.1 / p95 1.7 mm. 6 mm (3 a side) refused the 75 mm apple and
    # the orange wherever the curved wall's sampling slack was added.
    width_margin: float = 0.004
    approach_clearance: float = 0.012  # open this much wider than the object on each side
    table_clearance: float = 0.003  # lowest point of the hand above the table top
    obstacle_clearance: float = 0.002  # free space around the hand beyond the obstacle voxels' own error
    target_tolerance: float = 0.010  # observed points this close to the posed mesh are the object
    pregrasp_distance: float = 0.10
    friction: float = 0.5  # for antipodal pairs: cone half-angle atan(0.5) = 26.6 deg
    sample_spacing: float = 0.006  # mesh surface samples about this far apart...
    mesh_samples: tuple[int, int] = (600, 2500)  # ...within these counts
    antipodal_sources: int = 150  # surface points whose normal line is followed to the far side
    antipodal_pairs: int = 60
    rim_max_wall: float = 0.018  # walls up to this thick are pinched at their edge (rims, handles)
    rim_pairs: int = 40
    rim_sources: int = 200
    # Few feasible grasps leave the motion planner little choice (a lying mug in a pile: its
    # mouth pinches are a few of 40 random wall pairs): then the walls are sampled again, denser.
    few_feasible: int = 4
    rim_pairs_dense: int = 80
    rim_sources_dense: int = 400
    voxel: float = 0.004  # downsampling of observed points
    max_observed_target: int = 400
    max_obstacles: int = 3000  # obstacle voxels kept (the voxel grows beyond this, and the clearance with it)
    chunk: int = 96  # candidates checked per batch
    enough: int = 12  # stop checking once this many feasible grasps are found (that look reachable)
    # The arm stands at the world origin (the project's convention, as for the side grasps): a hand
    # whose wrist, at the pre-grasp pose, is farther than this from the base horizontally comes
    # from beyond the object, out of an arm's reach (a lying mug's mouth facing away: all 12 first
    # feasible pinches were). Such grasps are checked and ranked after the others, never dropped.
    base_xy: tuple[float, float] = (0.0, 0.0)
    reach_xy: float = 0.75
    wrist_back: float = 0.21  # TCP to the wrist along -approach (Franka Hand 0.210 m, 2F-85 0.151 + flange)
    max_returned: int = 20
    clearance_cap: float = 0.03
    wrist: tuple[float, float] = (0.06, 0.16)  # half width and length of the arm's wrist behind the palm (table check)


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


def _validate(pose, mesh, scene_points, table_height, gripper, strategy):
    if strategy not in STRATEGIES:
        raise GraspError(f"unknown grasp strategy {strategy!r}", f"use one of {', '.join(STRATEGIES)}")
    if not isinstance(pose, ObjectPose):
        raise GraspError(f"the pose must be an ObjectPose, got {type(pose).__name__}", "pass perception's pose")
    T = np.asarray(pose.T_world_obj, dtype=float)
    if T.shape != (4, 4) or not np.all(np.isfinite(T)):
        raise GraspError(f"the pose of {pose.object_name} is not a finite 4x4 transform", "re-run pose estimation")
    R = T[:3, :3]
    if np.abs(R.T @ R - np.eye(3)).max() > 1e-3 or np.linalg.det(R) < 0:
        raise GraspError(f"the pose of {pose.object_name} has no proper rotation", "orthonormalise R (det +1)")
    if not np.all(np.isfinite(pose.box.half_extents)) or np.any(np.asarray(pose.box.half_extents) <= 0):
        raise GraspError(f"the bounding box of {pose.object_name} is empty or not finite", "re-run pose estimation")
    vertices = np.asarray(getattr(mesh, "vertices", np.zeros((0, 3))), dtype=float)
    faces = np.asarray(getattr(mesh, "faces", np.zeros((0, 3))), dtype=np.int64)
    if len(vertices) < 3 or len(faces) == 0 or not np.all(np.isfinite(vertices)):
        raise GraspError(f"the mesh of {pose.object_name} is empty or not finite", "check the object library entry")
    if not np.isfinite(table_height):
        raise GraspError("the table height is not finite", "pass perception's table height in metres")
    if not isinstance(gripper, GripperGeometry) or not gripper.max_opening > 0:
        raise GraspError("the gripper geometry is missing or has no opening", "pass the robot's GripperGeometry")
    P = np.zeros((0, 3)) if scene_points is None else np.asarray(scene_points, dtype=float)
    if P.ndim != 2 or (P.size and P.shape[1] != 3):
        raise GraspError(f"scene points must be an (N, 3) array, got shape {P.shape}", "pass points in metres")
    P = P.reshape(-1, 3)
    P = P[np.all(np.isfinite(P), axis=1)]  # depth holes arrive as NaN; they carry no information
    if pose.box.center[2] < table_height - 0.01:
        raise GraspError(
            f"the pose puts {pose.object_name} {1000 * (table_height - pose.box.center[2]):.0f} mm below the table",
            "check the table height and the pose",
        )
    return vertices, faces, P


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


def _failure_message(name: str, box, table_height: float, gripper: GripperGeometry, opt: "GraspOptions",
                     counts: dict) -> str:
    """The most specific reason nothing works: the box's narrowest width, the object's height
    above the table, its narrowest horizontal width when it lies flat, else the tally."""
    limit = gripper.max_opening - opt.width_margin
    opens = f"the {gripper.name} opens {1000 * gripper.max_opening:.0f} mm"
    narrowest = 2.0 * float(np.min(box.half_extents))
    if narrowest > limit:
        blocked = counts.get("hits_scene", 0)
        # Grasps that fit (rim, handle) got as far as the neighbour check only when something is next to it.
        extra = (f"; the {blocked} grasps across narrower parts (a rim, a handle) would hit something next to it"
                 if blocked else "")
        return f"cannot grasp: {name} is {1000 * narrowest:.0f} mm at its narrowest, {opens}{extra}"
    horizontal, top = _footprint(box, table_height)
    if top < opt.table_clearance + 0.002:
        return (f"cannot grasp: {name} stands only {1000 * top:.0f} mm high, the fingertips must stay "
                f"{1000 * opt.table_clearance:.0f} mm above the table")
    if _lies_flat(horizontal, top, limit):
        total = sum(counts.values())
        return (f"cannot grasp: {name} lies flat, {1000 * horizontal:.0f} mm across at its narrowest on the table "
                f"and {1000 * top:.0f} mm high, {opens} (none of {total} grasps works)")
    total = sum(counts.values())
    blocked = counts.get("hits_scene", 0)
    # The neighbour check runs last (collision.check_candidates): those grasps fit the object and
    # clear the table, so the neighbours are what stops them, whatever the other tallies are
    # (a flat phone hemmed in by the pile: most of its thousands of candidates hit the table).
    lead = f": the {blocked} that fit it would hit something next to it" if blocked else ""
    parts = ", ".join(f"{n} {REASON_TEXT[r]}" for r, n in sorted(counts.items(), key=lambda kv: -kv[1])
                      if r != "hits_scene")
    return f"cannot grasp: none of {total} grasps of {name} works{lead} ({'; '.join(filter(None, (parts, opens)))})"


def _footprint(box, table_height: float) -> tuple[float, float]:
    """(narrowest horizontal width, height of the top above the table) of a posed box."""
    top = float(box.center[2] + np.abs(box.R[2, :]) @ box.half_extents) - table_height
    yaw = np.linspace(0, np.pi, 90, endpoint=False)
    dirs = np.stack([np.cos(yaw), np.sin(yaw), np.zeros_like(yaw)], axis=1)
    return 2.0 * float((np.abs(dirs @ box.R) @ box.half_extents).min()), top


def _lies_flat(horizontal: float, top: float, limit: float) -> bool:
    """Wider than the stroke every way across on the table, and lower than it is wide: no way under it."""
    return horizontal > limit and 2.0 * top < horizontal


def _failure_fix(counts: dict, box_narrowest: float, limit: float, lies_flat: bool = False) -> str:
    if lies_flat and box_narrowest <= limit:
        # Narrow only through its thickness, which faces the table: the fingers would have to get under it.
        return ("stand it on its side, or slide it over the table edge so the fingers can close across "
                "its thickness")
    if box_narrowest > limit and counts.get("hits_scene", 0):
        return "clear the objects around it first (a rim or handle pinch would fit), or push it free"
    if box_narrowest > limit:
        return "use a gripper with a wider stroke, or push the object instead"
    if counts.get("hits_scene", 0):  # some grasps fit it; only the neighbours are in the way
        return "clear the objects around it first, or move them apart"
    if counts and max(counts, key=counts.get) == "too_wide":
        return "use a gripper with a wider stroke, or push the object instead"
    return "check the pose estimate and the object's mesh"


def plan_grasps(
    pose: ObjectPose,
    mesh,
    scene_points_world: NDArray | None,
    table_height: float,
    gripper: GripperGeometry,
    strategy: str = "full",
    rng: np.random.Generator | None = None,
    options: GraspOptions | None = None,
) -> GraspPlan:
    """Ranked grasps for ``pose.object_name`` (see the module doc for the strategies).

    ``mesh`` is the library's model-frame mesh (``pose.T_world_obj`` places it);
    ``scene_points_world`` everything observed above the table (the object's own
    points included: they are told apart by their distance to the posed mesh).
    Raises ``GraspError("cannot grasp: ...")`` when no candidate is feasible.
    """
    t0 = time.perf_counter()
    opt = options or GraspOptions()
    rng = rng if rng is not None else np.random.default_rng(0)
    vertices, faces, scene = _validate(pose, mesh, scene_points_world, table_height, gripper, strategy)
    name = pose.object_name
    box = pose.box
    limit = gripper.max_opening - opt.width_margin
    box_narrowest = 2.0 * float(np.min(box.half_extents))

    box_grasp, box_reason = wsgs_box_grasp(box, gripper, opt.width_margin, opt.approach_clearance, opt.pregrasp_distance)

    # Posed mesh samples (complete object, with normals) plus the observed object points.
    R, t = pose.R, pose.t
    area = float(np.linalg.norm(np.cross(vertices[faces[:, 1]] - vertices[faces[:, 0]],
                                         vertices[faces[:, 2]] - vertices[faces[:, 0]]), axis=1).sum() / 2)
    n_samples = int(np.clip(area / opt.sample_spacing**2, *opt.mesh_samples))
    samples, normals = sample_surface(vertices, faces, n_samples, rng)
    # A pad patch holds about this many samples; ask for a share of them on each side.
    spacing = np.sqrt(area / n_samples)
    min_pad_points = int(np.clip(round(0.3 * gripper.finger_width * gripper.pad_depth / spacing**2), 1, 3))
    samples, normals = samples @ R.T + t, normals @ R.T
    # Only points the hand can reach from its pre-grasp pose matter; thin them to one a voxel
    # before anything else so a full-resolution cloud costs little.
    reach = float(np.linalg.norm(box.half_extents)) + gripper.finger_length + opt.pregrasp_distance
    reach += 2 * max(gripper.palm_half_extents)
    scene = voxel_downsample(scene[np.linalg.norm(scene - box.center, axis=1) <= reach], opt.voxel)
    observed_target, obstacles = split_scene_points(scene, samples, opt.target_tolerance)
    if len(observed_target) > opt.max_observed_target:
        observed_target = observed_target[rng.choice(len(observed_target), opt.max_observed_target, replace=False)]
    # Obstacles as voxel centres, the voxel grown until at most max_obstacles remain; every
    # dropped point lies within half a voxel diagonal of a centre, so the clearance grows by that.
    obstacle_voxel = opt.voxel
    obstacles_v = voxel_centres(obstacles, obstacle_voxel)
    while len(obstacles_v) > opt.max_obstacles:
        # Surfaces: the voxel count falls with the square of the voxel size.
        obstacle_voxel *= max(1.2, 1.05 * np.sqrt(len(obstacles_v) / opt.max_obstacles))
        obstacles_v = voxel_centres(obstacles, obstacle_voxel)
    obstacles = obstacles_v
    obstacle_clearance = opt.obstacle_clearance + 0.5 * np.sqrt(3.0) * obstacle_voxel
    target_points = np.concatenate([samples, observed_target])
    target_normals = np.concatenate([normals, np.full((len(observed_target), 3), np.nan)])
    t_prep = time.perf_counter()

    check_kw = dict(
        width_margin=opt.width_margin,
        approach_clearance=opt.approach_clearance,
        table_clearance=opt.table_clearance,
        obstacle_clearance=obstacle_clearance,
        pregrasp=opt.pregrasp_distance,
        clearance_cap=opt.clearance_cap,
        friction=opt.friction,
        wrist=opt.wrist,
        min_pad_points=min_pad_points,
        # Half the sample spacing: a finger passing between two samples may still touch the surface.
        target_margin=float(np.clip(0.5 * spacing, 0.002, 0.005)),
        width_slack=float(np.clip(0.5 * spacing, 0.001, 0.003)),
        box=box,
    )
    object_radius = float(np.linalg.norm(box.half_extents))
    com = _centre_of_mass(vertices, faces) @ R.T + t

    if strategy == "wsgs_box":
        if box_reason:
            raise GraspError(
                f"cannot grasp: {name} is {1000 * box_grasp.object_width:.0f} mm across where the WSGS box grasp "
                f"closes, the {gripper.name} opens {1000 * gripper.max_opening:.0f} mm",
                "try strategy='full', which also grasps across other sections",
            )
        checks = check_candidates(box_grasp.T_world_tcp[None], gripper, target_points, target_normals, obstacles,
                                  table_height, **check_kw)
        s = score(score_terms(checks, com, object_radius, gripper.max_opening, opt.clearance_cap, opt.approach_clearance))
        grasp = Grasp(box_grasp.T_world_tcp, box_grasp.opening, box_grasp.object_width, "box", float(s[0]),
                      opt.pregrasp_distance)
        timings = {"prepare": t_prep - t0, "total": time.perf_counter() - t0}
        return GraspPlan(name, strategy, [grasp], {}, str(checks.reason[0]), 1, 1, timings)

    # Generate: the box grasp first, then the families, then antipodal pairs.
    families = [box_axis_candidates(box, gripper), top_down_candidates(box, gripper), side_candidates(box, gripper)]
    if strategy == "full":
        families.append(
            antipodal_candidates(samples, normals, limit, opt.friction, rng, opt.antipodal_pairs, n_sources=opt.antipodal_sources)
        )
        families.append(rim_candidates(samples, normals, gripper, opt.friction, rng, opt.rim_max_wall,
                                       opt.rim_pairs, opt.rim_sources))
    family = np.concatenate([np.full(len(f[0]), k + 1) for k, f in enumerate(families)])
    T_all = np.concatenate([f[0] for f in families])
    kinds = np.concatenate([f[1] for f in families])
    T_all[family < 4] = lift_clear_of_table(T_all[family < 4], gripper, table_height, opt.table_clearance)
    # Rim pinches are not lifted (they sit at the wall's edge); those whose hand is below the table
    # at any opening (most of a plate's) are rejected here without the point checks, and counted.
    low = (family == 5) & surely_hits_table(T_all, gripper, table_height, opt.table_clearance, opt.pregrasp_distance,
                                            2 * opt.approach_clearance, opt.wrist)
    n_low = int(low.sum())
    dropped = (T_all[low], np.full(n_low, 2 * opt.approach_clearance), np.full(n_low, np.nan), kinds[low],
               np.full(n_low, "hits_table", dtype=object))
    T_all, kinds, family = T_all[~low], kinds[~low], family[~low]
    T_all = np.concatenate([box_grasp.T_world_tcp[None], T_all])
    kinds = np.concatenate([np.array(["box"], dtype=object), kinds])
    family = np.concatenate([[0], family])
    t_gen = time.perf_counter()

    # Check the likeliest first (gravity-aligned, near the centre of mass), taking the families
    # in turn so that one whose every member fails (a mug's body) does not hide the others,
    # and stop once enough pass. The paper's grasp is always checked first.
    prior = -T_all[:, 2, 2] - 3.0 * np.linalg.norm(T_all[:, :3, 3] - com, axis=1) / max(object_radius, 1e-3)
    prior -= 10.0 * ~_looks_reachable(T_all, opt)
    rank = np.empty(len(T_all))
    for k in np.unique(family):
        members = np.nonzero(family == k)[0]
        rank[members[np.argsort(-prior[members], kind="stable")]] = np.arange(len(members))
    remaining = np.lexsort((family, rank))
    passed = np.zeros(family.max() + 1)
    tried = np.zeros(family.max() + 1)
    feasible: list[Grasp] = []
    rej: list[tuple] = [dropped]
    counts: dict[str, int] = {"hits_table": n_low} if n_low else {}
    n_checked = 0
    n_reachable = 0

    def check(T: NDArray, kinds_batch: NDArray) -> tuple[CheckResult, NDArray]:
        """Check one batch; the feasible go to ``feasible``, the rest (with their reason) to ``rej``."""
        nonlocal n_checked, n_reachable
        checks = check_candidates(T, gripper, target_points, target_normals, obstacles, table_height, **check_kw)
        n_checked += len(T)
        ok = checks.reason == ""
        s = score(score_terms(checks, com, object_radius, gripper.max_opening, opt.clearance_cap, opt.approach_clearance))
        feasible.extend(_grasps(checks, np.nonzero(ok)[0], kinds_batch, s, opt.pregrasp_distance))
        n_reachable += int((ok & _looks_reachable(checks.T_world_tcp, opt)).sum())
        bad = ~ok
        rej.append((checks.T_world_tcp[bad], checks.opening[bad], checks.width[bad], kinds_batch[bad], checks.reason[bad]))
        for r in checks.reason[bad]:
            counts[str(r)] = counts.get(str(r), 0) + 1
        return checks, ok

    box_check = ""
    while len(remaining):
        idx, remaining = remaining[: opt.chunk], remaining[opt.chunk :]
        first = n_checked == 0
        checks, ok = check(T_all[idx], kinds[idx])
        if first:
            box_check = str(checks.reason[0])
        if n_reachable >= opt.enough or len(feasible) >= opt.max_returned * 3:
            break
        # Families that work get checked first from now on (a mug's body fails every box
        # family, its rim and handle pairs do not); ties keep the round-robin order.
        np.add.at(tried, family[idx], 1)
        np.add.at(passed, family[idx], ok)
        rate = passed / np.maximum(tried, 1)
        remaining = remaining[np.argsort(-rate[family[remaining]], kind="stable")]
    if strategy == "full" and n_reachable < opt.few_feasible:
        # A denser second draw of wall pinches (new pairs; the first draw's were all checked).
        T_d, kinds_d = rim_candidates(samples, normals, gripper, opt.friction, rng, opt.rim_max_wall,
                                      opt.rim_pairs_dense, opt.rim_sources_dense)
        low_d = surely_hits_table(T_d, gripper, table_height, opt.table_clearance, opt.pregrasp_distance,
                                  2 * opt.approach_clearance, opt.wrist)
        counts["hits_table"] = counts.get("hits_table", 0) + int(low_d.sum())
        T_d, kinds_d = T_d[~low_d], kinds_d[~low_d]
        order = np.argsort(T_d[:, 2, 2] + 3.0 * np.linalg.norm(T_d[:, :3, 3] - com, axis=1) / max(object_radius, 1e-3)
                           + 10.0 * ~_looks_reachable(T_d, opt), kind="stable")
        for start in range(0, len(order), opt.chunk):
            idx = order[start:start + opt.chunk]
            check(T_d[idx], kinds_d[idx])
            if n_reachable >= opt.enough:
                break
    t_check = time.perf_counter()
    rejected = _Rejected(*(np.concatenate(parts) for parts in zip(*rej)), pregrasp=opt.pregrasp_distance)

    timings = {"prepare": t_prep - t0, "generate": t_gen - t_prep, "check": t_check - t_gen}
    if not feasible:
        raise GraspError(_failure_message(name, box, table_height, gripper, opt, counts),
                         _failure_fix(counts, box_narrowest, limit, _lies_flat(*_footprint(box, table_height), limit)))
    # Best first among those that look reachable, then the rest (the motion planner decides).
    reach = _looks_reachable(np.array([g.T_world_tcp for g in feasible]), opt)
    feasible = [g for _, g in sorted(zip(reach, feasible), key=lambda rg: (not rg[0], -rg[1].score))]
    timings["total"] = time.perf_counter() - t0
    log.debug("grasp %s: %d feasible, %d checked of %d in %.1f ms", name, len(feasible), n_checked, len(T_all),
              1000 * timings["total"])
    return GraspPlan(name, strategy, feasible[: opt.max_returned], counts, box_check, len(T_all) + n_low, n_checked, timings,
                     rejected)


def _looks_reachable(T_world_tcp: NDArray, opt: GraspOptions) -> NDArray[np.bool_]:
    """(C,) whether the wrist at the pre-grasp pose is within ``opt.reach_xy`` of the arm's base (horizontally)."""
    wrist = T_world_tcp[:, :3, 3] - (opt.wrist_back + opt.pregrasp_distance) * T_world_tcp[:, :3, 2]
    return np.hypot(wrist[:, 0] - opt.base_xy[0], wrist[:, 1] - opt.base_xy[1]) <= opt.reach_xy


def _centre_of_mass(vertices: NDArray, faces: NDArray) -> NDArray[np.float64]:
    """Centre of mass of a closed mesh of uniform density (signed tetrahedra); the area-weighted
    surface centroid when the mesh is open or flat."""
    tri = vertices[faces]
    vol = np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])) / 6.0
    if abs(vol.sum()) > 1e-12:
        return (vol[:, None] * tri.sum(axis=1) / 4.0).sum(axis=0) / vol.sum()
    area = np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    return (area[:, None] * tri.mean(axis=1)).sum(axis=0) / area.sum()
