"""A planning scene: the robot plus what the camera saw, for checking joint configurations for collisions.

It is a separate MuJoCo model, built only from the observation (never from
the simulator's state): the robot (the same ``add_robot`` as the world), the
table as a plane at the observed height, the observed obstacles as
axis-aligned boxes, and the target on its own: its posed mesh when one is
given (else its points as columns), so that the hand may touch it while
approaching and closing but the arm may not.

Obstacles, given where the camera was (``camera_position``, from its
extrinsics): the seen surface, the far side behind its steep parts along the
camera's rays, and the support column under it where the camera did not see
through (``obstacle_samples``), one box per vertical run of occupied
``voxel`` cells (``occupancy_boxes``). Without the camera: one column per
``voxel`` x ``voxel`` cell from the table up to the highest point seen there.

The robot's own finger geoms are switched off and replaced by two boxes of
the shared ``GripperGeometry`` on slide joints of our own: their gap is set
directly per check, so the same finger model serves the grasp planner (which
checks those boxes against points) and this scene, whatever the gripper's
real linkage.

Checking a configuration = set ``qpos``, ``mj_kinematics``, ``mj_collision``
and read the contacts; every obstacle geom carries a margin so contacts show
up within ``clearance`` of touching.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import mujoco
import numpy as np
import trimesh
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import cKDTree

from saygrasp.core.transforms import apply, invert, matrix_to_quat_wxyz
from saygrasp.core.errors import MotionError

log = logging.getLogger(__name__)

Array = NDArray[np.float64]

# Geom categories.
NONE, ARM, HAND, TABLE, OBSTACLE, TARGET, HELD = 0, 1, 2, 3, 4, 5, 6
CATEGORY_NAMES = {NONE: "none", ARM: "arm", HAND: "hand", TABLE: "table", OBSTACLE: "obstacle", TARGET: "target",
                  HELD: "held"}
_PARKED = np.array([0.0, 0.0, 100.0])  # where the held-object copy waits while nothing is held

FINGER_PREFIX = "planning/finger_"
# How much of the space behind a seen steep surface counts as the object's unseen far side. 6 cm
# walled off the gaps between packed objects (clutter_packed, Panda, 100 rounds: 20 approach / pre-grasp
# collision refusals and 89.7 % success, against 10 and 91.6 % with plain columns); 3 cm: 12, 91.7 %.
SHADOW_DEPTH = 0.03


def _robot_builder(robot: object, T_world_base: Array) -> Callable[[mujoco.MjSpec], object]:
    """``robot`` may be a name ("panda", "ur5e") or a callable spec -> RobotModel."""
    if callable(robot):
        return robot
    from saygrasp.arms.models import add_robot  # the robot stage; imported late so tests can stand in

    return lambda spec: add_robot(spec, str(robot), T_world_base=T_world_base)


def voxel_columns(points: Array, table_height: float, voxel: float, min_points: int = 2,
                  pad: float = 0.003) -> list[tuple[Array, Array]]:
    """(centre, half_extents) of one box per occupied xy cell, from the table to the highest point in it.

    Each box is shrunk to the xy extent of the points in its cell (grown by
    ``pad`` for the gaps between samples), so neighbouring objects are not
    inflated by up to a cell: fingers must fit into centimetre gaps in clutter.
    """
    P = np.asarray(points, dtype=float).reshape(-1, 3)
    P = P[np.isfinite(P).all(axis=1) & (P[:, 2] > table_height + 0.004)]
    if len(P) == 0:
        return []
    cells = np.floor(P[:, :2] / voxel).astype(np.int64)
    keys, inverse, counts = np.unique(cells, axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.ravel()
    top = np.full(len(keys), -np.inf)
    lo = np.full((len(keys), 2), np.inf)
    hi = np.full((len(keys), 2), -np.inf)
    np.maximum.at(top, inverse, P[:, 2])
    np.minimum.at(lo, inverse, P[:, :2])
    np.maximum.at(hi, inverse, P[:, :2])
    cell_lo = keys * voxel
    lo = np.maximum(lo - pad, cell_lo)  # never beyond the cell: neighbours cover their own points
    hi = np.minimum(hi + pad, cell_lo + voxel)
    boxes = []
    for k in np.nonzero(counts >= min_points)[0]:  # fewer = a stray depth pixel, not an object
        h = max(top[k] - table_height, 0.005) / 2
        c_xy, h_xy = (lo[k] + hi[k]) / 2, np.maximum((hi[k] - lo[k]) / 2, 1e-3)
        boxes.append((np.array([c_xy[0], c_xy[1], table_height + h]), np.array([h_xy[0], h_xy[1], h])))
    return boxes


def _flat_keys(cells: NDArray[np.int64]) -> NDArray[np.int64]:
    """One int64 per row of small integer cell indices (21 bits an axis), so that sorting and
    ``np.unique`` run on a flat array (several times faster than row-wise)."""
    c = cells - cells.min(axis=0)
    key = np.zeros(len(c), dtype=np.int64)
    for k in range(c.shape[1]):
        key = (key << 21) | c[:, k]
    return key


def _one_per_cell(points: Array, size: float) -> Array:
    """The first of the points in each ``size`` cube (their shadows or columns coincide within it)."""
    _, first = np.unique(_flat_keys(np.floor(points / size).astype(np.int64)), return_index=True)
    return points[first]


def _along(starts: Array, directions: Array, lengths: Array, step: float) -> Array:
    """Samples every ``step`` along each ray from ``starts`` (not the start itself), the last at its
    ``lengths`` end."""
    n = np.floor(lengths / step).astype(np.int64) + 1
    ray = np.repeat(np.arange(len(starts)), n)
    k = np.arange(len(ray)) - np.repeat(np.cumsum(n) - n, n) + 1  # 1, 2, ..., n along each ray
    s = np.minimum(k * step, lengths[ray])
    return starts[ray] + s[:, None] * directions[ray]


def steep_surface(query: Array, points: Array, max_up: float = 0.7, k: int = 12,
                  view: Array | None = None, min_facing: float = 0.5) -> NDArray[np.bool_]:
    """Whether the surface the ``points`` sample is steep at each query point (its normal, from the
    ``k`` nearest points, is within acos(``max_up``) of horizontal): a wall or side, not a top.
    ``view``: the unit rays from the camera to the queries; then the surface must also face the
    camera within acos(``min_facing``) (a side seen at a grazing angle, near an object's outline,
    says little about how deep the object is behind it)."""
    if len(query) == 0 or len(points) < 3:
        return np.zeros(len(query), dtype=bool)
    _, idx = cKDTree(points).query(query, k=min(k, len(points)))
    nb = points[idx]  # (Q, k, 3)
    nb = nb - nb.mean(axis=1, keepdims=True)
    _, vecs = np.linalg.eigh(np.einsum("qki,qkj->qij", nb, nb))
    normal = vecs[:, :, 0]  # the smallest-variance direction
    steep = np.abs(normal[:, 2]) < max_up
    if view is not None:
        steep &= np.abs(np.einsum("qi,qi->q", normal, view)) > min_facing
    return steep


def shadow_samples(points: Array, camera_position: ArrayLike, table_height: float, step: float = 0.005,
                   spacing: float = 0.01, max_length: float = 1.0, steep_only: bool = False) -> Array:
    """The seen points plus samples of the space they hide: each point's camera ray continued past it,
    every ``step`` metres, for ``max_length`` or until it meets the table.

    What the camera saw at a pixel is the first surface along its ray: the space
    between the camera and that surface is known to be free, the space behind it
    is not known (the object's own far side, or whatever stands in its shadow).
    Points closer than ``spacing`` to each other cast one ray (their shadows
    coincide to within the spacing). ``steep_only``: only points on steep
    surfaces facing the camera cast one (a side facing the camera has the object
    behind it; a top has it below, which the support columns cover).
    """
    P = np.asarray(points, dtype=float).reshape(-1, 3)
    if len(P) == 0:
        return P
    c = np.asarray(camera_position, dtype=float).reshape(3)
    Q = _one_per_cell(P, spacing)
    u = Q - c
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    if steep_only:
        # Normals from the points thinned to 4 mm (enough for a plane fit over ~1 cm, a quarter of the cost).
        steep = steep_surface(Q, _one_per_cell(P, 0.004), k=8, view=u)
        Q, u = Q[steep], u[steep]
    length = np.full(len(Q), float(max_length))
    down = u[:, 2] < -1e-6
    length[down] = np.clip((Q[down, 2] - table_height) / -u[down, 2], 0.0, max_length)
    return np.vstack([P, _along(Q, u, length, step)])


def _view_frame(directions: Array) -> Array:
    """Rows: an orthonormal frame whose third axis is the mean of the given unit directions."""
    z = directions.mean(axis=0)
    z /= np.linalg.norm(z)
    x = np.cross(z, [0.0, 0.0, 1.0]) if abs(z[2]) < 0.99 else np.cross(z, [1.0, 0.0, 0.0])
    x /= np.linalg.norm(x)
    return np.stack([x, np.cross(z, x), z])


def hidden_from_camera(queries: Array, seen: Array, camera_position: ArrayLike, angle: float = 0.004,
                       tolerance: float = 0.01) -> NDArray[np.bool_]:
    """Which query points lie behind a seen point along the camera's view (their space is unknown),
    as a depth buffer of the seen points: bins of ``angle`` rad, the nearest range in each. A query in
    a bin with nothing seen (the camera saw the table there) or in front of what was seen is known free."""
    Qs, P = np.asarray(queries, float).reshape(-1, 3), np.asarray(seen, float).reshape(-1, 3)
    if len(Qs) == 0 or len(P) == 0:
        return np.zeros(len(Qs), dtype=bool)
    c = np.asarray(camera_position, float).reshape(3)
    dp = P - c
    rp = np.linalg.norm(dp, axis=1)
    R = _view_frame(dp / rp[:, None])

    def bins_and_range(D: Array) -> tuple[NDArray[np.int64], Array]:
        local = D @ R.T
        depth = np.maximum(local[:, 2], 1e-6)
        ij = np.floor(local[:, :2] / depth[:, None] / angle).astype(np.int64)
        return ij, np.linalg.norm(D, axis=1)

    ij_p, _ = bins_and_range(dp)
    ij_q, rq = bins_and_range(Qs - c)
    lo = np.minimum(ij_p.min(axis=0), ij_q.min(axis=0))
    span = np.maximum(ij_p.max(axis=0), ij_q.max(axis=0)) - lo + 1
    key_p = (ij_p[:, 0] - lo[0]) * span[1] + (ij_p[:, 1] - lo[1])
    key_q = (ij_q[:, 0] - lo[0]) * span[1] + (ij_q[:, 1] - lo[1])
    order = np.argsort(key_p, kind="stable")
    key_p, rp = key_p[order], rp[order]
    starts = np.flatnonzero(np.r_[True, key_p[1:] != key_p[:-1]])
    bins, nearest = key_p[starts], np.minimum.reduceat(rp, starts)
    at = np.clip(np.searchsorted(bins, key_q), 0, len(bins) - 1)
    return (bins[at] == key_q) & (rq > nearest[at] + tolerance)


def column_samples(points: Array, table_height: float, step: float = 0.005, spacing: float = 0.01) -> Array:
    """Samples straight down from each point to the table (points closer than ``spacing`` share one line)."""
    P = np.asarray(points, dtype=float).reshape(-1, 3)
    if len(P) == 0:
        return P
    Q = _one_per_cell(P, spacing)
    down = np.tile([0.0, 0.0, -1.0], (len(Q), 1))
    return _along(Q, down, np.maximum(Q[:, 2] - table_height, 0.0), step)


def obstacle_samples(obstacle_points: Array, seen_points: Array, camera_position: ArrayLike, table_height: float,
                     shadow_depth: float = SHADOW_DEPTH) -> Array:
    """Samples of the space the obstacles may fill, from one view.

    * the seen surface itself;
    * behind each steep surface (a side facing the camera), ``shadow_depth`` of its
      shadow along the camera's rays: the object's far side, which the camera cannot
      see and columns leave out (an arm reaching from the robot's side met the back of
      a can whose front was seen). Only so deep: the shadow as a whole is unknown, but
      all of it as an obstacle would wall off every object standing behind another
      (a target behind an occluder is in its shadow) and the gaps fingers use in a pile;
    * under each seen point, the column down to the table (objects stand on
      something), except where the camera saw through it: under an overhang facing the
      camera, the rays that reached the table passed there.

    ``seen_points``: everything the camera saw, the target too (it hides things as well).
    """
    below = column_samples(obstacle_points, table_height)
    return np.vstack([
        shadow_samples(obstacle_points, camera_position, table_height, max_length=shadow_depth, steep_only=True),
        below[hidden_from_camera(below, seen_points, camera_position)],
    ])


def occupancy_boxes(samples: Array, table_height: float, voxel: float, z_voxel: float = 0.01,
                    pad: float = 0.003) -> list[tuple[Array, Array]]:
    """(centre, half_extents) boxes covering the occupied space given as samples: one box per vertical run
    of occupied ``voxel`` x ``voxel`` x ``z_voxel`` cells, shrunk to the samples' extent in the run (grown
    by ``pad``; never beyond the cell in x and y), so a seen surface stays where it was seen."""
    S = np.asarray(samples, dtype=float).reshape(-1, 3)
    S = S[np.isfinite(S).all(axis=1) & (S[:, 2] >= table_height)]
    if len(S) == 0:
        return []
    ij = np.floor(S[:, :2] / voxel).astype(np.int64)
    kz = np.floor((S[:, 2] - table_height) / z_voxel).astype(np.int64)
    key = _flat_keys(np.column_stack([ij, kz]))  # sorted keys order cells by (i, j, k)
    order = np.argsort(key, kind="stable")
    key, S, ij, kz = key[order], S[order], ij[order], kz[order]
    first = np.flatnonzero(np.r_[True, key[1:] != key[:-1]])  # first sample of each occupied cell
    # A new run starts where the column (i, j) changes or the cell above the last one is empty.
    cij, ck = ij[first], kz[first]
    new_run = np.r_[True, np.any(cij[1:] != cij[:-1], axis=1) | (ck[1:] != ck[:-1] + 1)]
    starts = first[new_run]
    lo = np.minimum.reduceat(S, starts, axis=0)
    hi = np.maximum.reduceat(S, starts, axis=0)
    cell_lo = ij[starts] * voxel
    lo[:, :2] = np.maximum(lo[:, :2] - pad, cell_lo)
    hi[:, :2] = np.minimum(hi[:, :2] + pad, cell_lo + voxel)
    lo[:, 2] = np.maximum(lo[:, 2] - pad, table_height)
    hi[:, 2] += pad
    half = np.maximum((hi - lo) / 2, 1e-3)
    return list(zip((lo + hi) / 2, half))


def stray_filter(points: Array, table_height: float, voxel: float, min_points: int = 2) -> Array:
    """The points above the table (by 4 mm: its own noise) in ``voxel`` x ``voxel`` cells holding at least
    ``min_points`` of them: fewer is a stray depth pixel, not an object (as ``voxel_columns`` rules)."""
    P = np.asarray(points, dtype=float).reshape(-1, 3)
    P = P[np.isfinite(P).all(axis=1) & (P[:, 2] > table_height + 0.004)]
    if len(P) == 0:
        return P
    _, inverse, counts = np.unique(_flat_keys(np.floor(P[:, :2] / voxel).astype(np.int64)), return_inverse=True,
                                   return_counts=True)
    return P[counts[inverse] >= min_points]


@dataclass
class PlanningScene:
    """Collision checking of arm configurations against the observed scene. Build with ``from_observation``."""

    model: mujoco.MjModel
    data: mujoco.MjData
    robot: object  # RobotModel of the robot inside ``model``
    arm_qpos_adr: NDArray[np.int64]
    finger_qpos_adr: NDArray[np.int64]
    category: NDArray[np.int64]  # per geom
    ignored_pairs: set[tuple[int, int]]
    clearance: float
    table_height: float
    tcp_site_id: int
    n_obstacle_boxes: int = 0
    checks: int = field(default=0)
    ik_solver: object = None  # the planner's cached IK solver for this model
    held_qpos: int = -1  # qpos address of the held-object copy's free joint (-1: no target mesh given)
    T_tcp_held: Array | None = None  # set by ``hold``: the object rides in the hand
    target_is_parts: bool = False  # the target is its convex parts (not one hull)

    # ------------------------------------------------------------------ building
    @classmethod
    def from_observation(
        cls,
        robot: object,
        table_height: float,
        scene_points_world: ArrayLike | None = None,
        target_points: ArrayLike | None = None,
        target_mesh: trimesh.Trimesh | None = None,
        T_world_target: ArrayLike | None = None,
        T_world_base: ArrayLike | None = None,
        voxel: float = 0.02,
        clearance: float = 0.01,
        target_exclusion: float = 0.015,
        target_parts: Sequence[trimesh.Trimesh] | None = None,
        camera_position: ArrayLike | None = None,
        shadow_depth: float = SHADOW_DEPTH,
    ) -> "PlanningScene":
        """Build the scene from what perception saw.

        ``robot``: "panda" / "ur5e" or a callable ``spec -> RobotModel`` (it adds
        the robot to the given spec). ``scene_points_world``: every observed
        point above the table (the target's included; points within
        ``target_exclusion`` of the target's points or inside its posed mesh are
        given to the target, not the obstacles). ``target_mesh`` +
        ``T_world_target``: the target's library mesh in its estimated pose.
        ``clearance``: how far (m) the robot must stay from obstacles.
        ``target_parts``: the target's convex parts (model frame, e.g. the library's
        ``collision_meshes``); with them the target is modelled part by part instead
        of by one convex hull, so a finger sweeping through a mug's wall or a
        book's spine is seen (see ``collisions(target_depth=)``).
        ``camera_position``: where the camera that saw the points was (world, from its
        extrinsics). With it, obstacles are ``obstacle_samples``: what the camera saw,
        ``shadow_depth`` of the unknown space behind its steep surfaces along the
        camera's rays (the far side of a can whose front was seen), and the column
        under each seen point except where the camera saw through it. Without it, a
        column from the table up to each seen point (which leaves out the far side of
        everything and fills the space under overhangs).
        """
        T_world_base = np.eye(4) if T_world_base is None else np.asarray(T_world_base, dtype=float)
        if not np.isfinite(table_height):
            raise MotionError("the table height is not a number", "pass the table plane perception found")
        spec = mujoco.MjSpec()
        spec.modelname = "planning_scene"
        spec.option.gravity = [0.0, 0.0, 0.0]
        robot_model = _robot_builder(robot, T_world_base)(spec)
        _add_planning_fingers(spec, robot_model)  # before the obstacles: it compiles the robot alone

        scene_pts = _points(scene_points_world, "scene_points_world")
        tgt_pts = None if target_points is None else _points(target_points, "target_points")
        keep = np.ones(len(scene_pts), dtype=bool)
        if tgt_pts is not None and len(tgt_pts) and len(scene_pts):
            d, _ = cKDTree(tgt_pts).query(scene_pts, distance_upper_bound=target_exclusion)
            keep &= ~np.isfinite(d)
        def outside_target(P: Array) -> NDArray[np.bool_]:
            """Not inside the posed mesh's (slightly grown) bounding box: that space is the target's."""
            if target_mesh is None or T_world_target is None or len(P) == 0:
                return np.ones(len(P), dtype=bool)
            local = apply(invert(np.asarray(T_world_target, float)), P)
            lo, hi = target_mesh.bounds[0] - target_exclusion, target_mesh.bounds[1] + target_exclusion
            return ~np.all((local >= lo) & (local <= hi), axis=1)

        keep &= outside_target(scene_pts)
        if camera_position is None:
            obstacles = voxel_columns(scene_pts[keep], table_height, voxel)
        else:
            cam = np.asarray(camera_position, dtype=float).reshape(-1)
            if cam.shape != (3,) or not np.all(np.isfinite(cam)):
                raise MotionError(f"camera_position must be 3 finite numbers, got {camera_position!r}",
                                  "pass the camera's position in the world frame (T_world_cam[:3, 3])")
            samples = obstacle_samples(stray_filter(scene_pts[keep], table_height, voxel), scene_pts, cam,
                                       table_height, shadow_depth)
            # Where an obstacle's shadow falls on the target, the target's model says what is there.
            obstacles = occupancy_boxes(samples[outside_target(samples)], table_height, voxel)

        margin = float(clearance)
        spec.worldbody.add_geom(
            name="planning/table",
            type=mujoco.mjtGeom.mjGEOM_PLANE,
            size=[0.0, 0.0, 1.0],
            pos=[0.0, 0.0, table_height],
            margin=margin,
        )
        for k, (c, h) in enumerate(obstacles):
            spec.worldbody.add_geom(
                name=f"planning/obstacle_{k}", type=mujoco.mjtGeom.mjGEOM_BOX, size=h, pos=c, margin=margin
            )
        with_parts = bool(target_parts) and target_mesh is not None and T_world_target is not None
        if target_mesh is not None and T_world_target is not None:
            T = np.asarray(T_world_target, float)
            spec.add_mesh(name="planning/target_mesh", uservert=np.asarray(target_mesh.vertices, float).ravel(),
                          userface=np.asarray(target_mesh.faces).ravel())
            # MuJoCo collides a mesh as its convex hull: one hull, or one per convex part.
            shapes = [(f"planning/target_part_{k}", part) for k, part in enumerate(target_parts)] if with_parts \
                else [("planning/target", None)]
            for name, part in shapes:
                if part is not None:
                    spec.add_mesh(name=name, uservert=np.asarray(part.vertices, float).ravel(),
                                  userface=np.asarray(part.faces).ravel())
                spec.worldbody.add_geom(
                    name=name,
                    type=mujoco.mjtGeom.mjGEOM_MESH,
                    meshname=name if part is not None else "planning/target_mesh",
                    pos=T[:3, 3],
                    quat=matrix_to_quat_wxyz(T[:3, :3]),
                    margin=margin,
                )
            # A copy of the target that rides with the hand once it is held (for placing); parked far away.
            # A free body, not a mocap one: MuJoCo never collides two world-fixed bodies.
            held = spec.worldbody.add_body(name="planning/held", pos=_PARKED)
            held.add_freejoint(name="planning/held")
            held.add_geom(name="planning/held", type=mujoco.mjtGeom.mjGEOM_MESH, meshname="planning/target_mesh",
                          margin=margin)
        elif tgt_pts is not None and len(tgt_pts):
            for k, (c, h) in enumerate(voxel_columns(tgt_pts, table_height, voxel / 2, min_points=1)):
                spec.worldbody.add_geom(
                    name=f"planning/target_{k}", type=mujoco.mjtGeom.mjGEOM_BOX, size=h, pos=c, margin=margin
                )

        model = spec.compile()
        scene = cls._from_model(model, robot_model, clearance, table_height, len(obstacles))
        scene.target_is_parts = with_parts
        return scene

    @classmethod
    def _from_model(cls, model: mujoco.MjModel, robot, clearance: float, table_height: float, n_boxes: int):
        data = mujoco.MjData(model)
        names = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g) or "" for g in range(model.ngeom)]
        finger_names = set(robot.finger_geom_names)
        hand_names = set(robot.hand_geom_names)
        # Bodies of the robot: the base body and everything below it.
        base_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, robot.base_body)
        robot_bodies = {b for b in range(model.nbody) if _is_descendant(model, b, base_id)}
        category = np.zeros(model.ngeom, dtype=np.int64)
        for g, name in enumerate(names):
            body = int(model.geom_bodyid[g])
            is_collision = model.geom_contype[g] != 0 or model.geom_conaffinity[g] != 0
            if name.startswith(FINGER_PREFIX):
                category[g] = HAND
            elif name == "planning/table":
                category[g] = TABLE
            elif name.startswith("planning/obstacle_"):
                category[g] = OBSTACLE
            elif name.startswith("planning/target"):
                category[g] = TARGET
            elif name == "planning/held":
                category[g] = HELD
            elif body in robot_bodies and is_collision and name not in finger_names:
                category[g] = HAND if name in hand_names else ARM
        # Everything we check collides with everything; the category decides what counts.
        on = category != NONE
        model.geom_contype[:] = np.where(on, 1, 0)
        model.geom_conaffinity[:] = np.where(on, 1, 0)
        model.geom_margin[:] = np.where(on, max(clearance, 0.0), 0.0)

        arm_adr = np.array([model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, j)]
                            for j in robot.arm_joints], dtype=np.int64)
        finger_adr = np.array([model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, f"{FINGER_PREFIX}{s}")]
                               for s in ("left", "right")], dtype=np.int64)
        tcp = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, robot.tcp_site)
        scene = cls(model, data, robot, arm_adr, finger_adr, category, set(), clearance, table_height, tcp, n_boxes)
        held_joint = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, "planning/held")
        if held_joint >= 0:
            scene.held_qpos = int(model.jnt_qposadr[held_joint])
        # Robot geom pairs already touching at home (links overlapping at their joints, the base on
        # the table) are part of the robot's build, not collisions.
        scene.ignored_pairs = {tuple(sorted(p)) for p in scene._robot_contact_pairs(robot.home_qpos)}
        if scene.ignored_pairs:
            log.debug("planning scene ignores %d robot pairs touching at home", len(scene.ignored_pairs))
        return scene

    def _robot_contact_pairs(self, q: Array) -> list[tuple[int, int]]:
        self._set(q, self.robot.gripper.max_opening)
        pairs = []
        for k in range(self.data.ncon):
            c = self.data.contact[k]
            g1, g2 = int(c.geom1), int(c.geom2)
            c1, c2 = self.category[g1], self.category[g2]
            if c.dist < 0.0 and (c1 in (ARM, HAND) or c2 in (ARM, HAND)) and TARGET not in (c1, c2) \
                    and OBSTACLE not in (c1, c2):
                pairs.append((g1, g2))
        return pairs

    # ------------------------------------------------------------------ checking
    @property
    def n_joints(self) -> int:
        return len(self.arm_qpos_adr)

    def hold(self, T_tcp_obj: ArrayLike | None) -> None:
        """From now on the target rides in the hand at ``T_tcp_obj`` (``None``: put it back).

        While held, the target's old place no longer counts, and the carried
        object must keep clear of obstacles (and of the table unless ``allow_target``).
        """
        if T_tcp_obj is not None and self.held_qpos < 0:
            raise MotionError("the planning scene has no target mesh to carry",
                              "build it with target_mesh and T_world_target")
        self.T_tcp_held = None if T_tcp_obj is None else np.asarray(T_tcp_obj, dtype=float)
        if self.T_tcp_held is None and self.held_qpos >= 0:
            self.data.qpos[self.held_qpos : self.held_qpos + 7] = [*_PARKED, 1.0, 0.0, 0.0, 0.0]

    def _set(self, q: ArrayLike, opening: float) -> None:
        self.data.qpos[self.arm_qpos_adr] = q
        self.data.qpos[self.finger_qpos_adr] = 0.5 * float(np.clip(opening, 0.0, self.robot.gripper.max_opening))
        mujoco.mj_kinematics(self.model, self.data)
        if self.T_tcp_held is not None:
            T_tcp = np.eye(4)
            T_tcp[:3, :3] = self.data.site_xmat[self.tcp_site_id].reshape(3, 3)
            T_tcp[:3, 3] = self.data.site_xpos[self.tcp_site_id]
            T = T_tcp @ self.T_tcp_held
            a = self.held_qpos
            self.data.qpos[a : a + 3] = T[:3, 3]
            self.data.qpos[a + 3 : a + 7] = matrix_to_quat_wxyz(T[:3, :3])
            mujoco.mj_kinematics(self.model, self.data)  # moves the carried copy
        mujoco.mj_collision(self.model, self.data)

    def collisions(
        self, q: ArrayLike, opening: float | None = None, allow_target: bool = False, clearance: float | None = None,
        target_depth: float | None = None,
    ) -> list[tuple[str, str, float]]:
        """The offending contacts at ``q``: (geom, geom, distance). Empty = free.

        ``opening``: the finger gap (default: fully open). ``allow_target``: the
        hand may touch the target (approach, closing, lift); the arm never may.
        ``target_depth``: with ``allow_target``, how deep (m) the hand may reach
        into the target's convex parts (the approach: a few mm for pose error);
        ignored when the target is a single hull (a mug's hull fills its opening,
        so no depth means anything there). ``clearance``: distance to keep from
        obstacles (default the scene's); the table and the target need only not be penetrated.
        """
        depth_limited = target_depth is not None and self.target_is_parts
        self.checks += 1
        q = np.asarray(q, dtype=float)
        if np.any(q < self.robot.joint_lower - 1e-9) or np.any(q > self.robot.joint_upper + 1e-9):
            return [("joint_limits", "", 0.0)]
        self._set(q, self.robot.gripper.max_opening if opening is None else opening)
        ncon = self.data.ncon
        if ncon == 0:
            return []
        clearance = self.clearance if clearance is None else clearance
        geom = self.data.contact.geom[:ncon]
        dist = self.data.contact.dist[:ncon]
        c1, c2 = self.category[geom[:, 0]], self.category[geom[:, 1]]
        bad = []
        holding = self.T_tcp_held is not None
        for k in range(ncon):
            a, b, d = c1[k], c2[k], float(dist[k])
            if holding and (a == TARGET or b == TARGET):
                continue  # the object left its old place
            if a == HELD or b == HELD:
                other = b if a == HELD else a
                if (other == OBSTACLE and d < clearance) or (other == TABLE and d < 0.0 and not allow_target):
                    bad.append((self._name(int(geom[k, 0])), self._name(int(geom[k, 1])), d))
                continue  # the hand holds it: contacts with the robot are the grasp
            robot_a, robot_b = a in (ARM, HAND), b in (ARM, HAND)
            if not (robot_a or robot_b):
                continue
            if robot_a and robot_b:
                if (a == HAND and b == HAND) or d >= 0.0:
                    continue
                if tuple(sorted((int(geom[k, 0]), int(geom[k, 1])))) in self.ignored_pairs:
                    continue
            else:
                other, mine = (b, a) if robot_a else (a, b)
                if other == OBSTACLE:
                    if d >= clearance:
                        continue
                elif other == TARGET:
                    if d >= 0.0 or (allow_target and mine == HAND and (not depth_limited or d >= -target_depth)):
                        continue
                elif other == TABLE:
                    if d >= 0.0 or tuple(sorted((int(geom[k, 0]), int(geom[k, 1])))) in self.ignored_pairs:
                        continue
            bad.append((self._name(int(geom[k, 0])), self._name(int(geom[k, 1])), d))
        return bad

    def is_valid(self, q: ArrayLike, opening: float | None = None, allow_target: bool = False,
                 clearance: float | None = None, target_depth: float | None = None) -> bool:
        return not self.collisions(q, opening, allow_target, clearance, target_depth)

    def is_arm_geom(self, name: str) -> bool:
        """Whether the geom called ``name`` is part of the arm (links, not the hand or fingers)."""
        g = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_GEOM, name)
        return g >= 0 and self.category[g] == ARM

    def tcp_pose(self, q: ArrayLike) -> Array:
        """``T_world_tcp`` at arm configuration ``q``."""
        self.data.qpos[self.arm_qpos_adr] = q
        mujoco.mj_kinematics(self.model, self.data)
        T = np.eye(4)
        T[:3, :3] = self.data.site_xmat[self.tcp_site_id].reshape(3, 3)
        T[:3, 3] = self.data.site_xpos[self.tcp_site_id]
        return T

    def _name(self, g: int) -> str:
        return mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_GEOM, g) or f"geom{g}"


def _points(points: ArrayLike | None, what: str) -> Array:
    """(N, 3) finite points; ``MotionError`` for anything else."""
    if points is None:
        return np.zeros((0, 3))
    P = np.asarray(points, dtype=float)
    if P.size == 0:
        return np.zeros((0, 3))
    if P.ndim != 2 or P.shape[1] != 3:
        raise MotionError(f"{what} must be an (N, 3) array of points, got shape {P.shape}",
                          "pass world-frame points in metres")
    return P[np.isfinite(P).all(axis=1)]


def _is_descendant(model: mujoco.MjModel, body: int, ancestor: int) -> bool:
    while body > 0:
        if body == ancestor:
            return True
        body = int(model.body_parentid[body])
    return ancestor == 0


def _add_planning_fingers(spec: mujoco.MjSpec, robot) -> None:
    """Two GripperGeometry finger boxes on slide joints in the TCP frame (their gap is set per check)."""
    model = spec.compile()
    site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, robot.tcp_site)
    if site < 0:
        raise MotionError(f"the robot has no TCP site {robot.tcp_site!r}", "check the robot model's tcp_site")
    body_name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, int(model.site_bodyid[site]))
    body = spec.body(body_name)
    R_site = np.zeros(9)
    mujoco.mju_quat2Mat(R_site, model.site_quat[site])
    R_site = R_site.reshape(3, 3)
    g = robot.gripper
    (c_left, half), _ = g.finger_boxes(0.0)
    for side, sign in (("left", 1.0), ("right", -1.0)):
        centre = np.array([c_left[0], sign * c_left[1], c_left[2]])
        child = body.add_body(name=f"{FINGER_PREFIX}{side}", pos=model.site_pos[site] + R_site @ centre,
                              quat=model.site_quat[site])
        child.add_joint(name=f"{FINGER_PREFIX}{side}", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0.0, sign, 0.0],
                        range=[0.0, g.max_opening / 2])
        child.add_geom(name=f"{FINGER_PREFIX}{side}", type=mujoco.mjtGeom.mjGEOM_BOX, size=half,
                       contype=1, conaffinity=1, mass=0.01)
