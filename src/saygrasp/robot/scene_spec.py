"""The MuJoCo spec of a planning scene (``robot/collision.py``): the robot, stand-in finger boxes, the
table plane, the observed obstacles as boxes, the target (its posed mesh, its convex parts, or columns
of its points) and a copy of the target that rides in the hand once it is held.

Obstacles come from the observation only (never the simulator's state): the
scene's points minus the target's (within ``target_exclusion`` of its points
or inside its posed mesh's grown box), turned into boxes by ``occupancy.py``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import mujoco
import numpy as np
import trimesh
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import cKDTree

from saygrasp.arms.models import RobotModel
from saygrasp.arms.registry import add_robot
from saygrasp.core.errors import MotionError
from saygrasp.core.table_edge import TableEdge
from saygrasp.core.transforms import apply, invert, matrix_to_quat_wxyz
from saygrasp.robot.occupancy import (
    obstacle_samples,
    occupancy_boxes,
    stray_filter,
    voxel_columns,
)

Array = NDArray[np.float64]
Box = tuple[Array, Array]  # (centre, half extents)
RobotBuilder = Callable[[mujoco.MjSpec], RobotModel]

FINGER_PREFIX = "planning/finger_"
PARKED = np.array([0.0, 0.0, 100.0])  # where the held-object copy waits while nothing is held


def robot_builder(robot: str | RobotBuilder, T_world_base: Array) -> RobotBuilder:
    """``robot`` may be a name ("panda", "ur5e") or a callable spec -> RobotModel (tests stand in an arm)."""
    if callable(robot):
        return robot
    return lambda spec: add_robot(spec, str(robot), T_world_base=T_world_base)


def finite_points(points: ArrayLike | None, what: str) -> Array:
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


def add_planning_fingers(spec: mujoco.MjSpec, robot: RobotModel) -> None:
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


def observed_obstacles(
    scene_pts: Array,
    tgt_pts: Array | None,
    target_mesh: trimesh.Trimesh | None,
    T_world_target: ArrayLike | None,
    table_height: float,
    voxel: float,
    target_exclusion: float,
    camera_position: ArrayLike | None,
    shadow_depth: float,
    robot_space: Callable[[Array], NDArray[np.bool_]] | None = None,
) -> list[Box]:
    """Boxes of the observed obstacles: the scene's points that are not the target's (see the module
    doc), and none in the space the robot fills now (``robot_space``)."""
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

    def free(P: Array) -> NDArray[np.bool_]:
        """Where an obstacle may be: outside the target's box and the robot."""
        out = outside_target(P)
        if robot_space is not None and len(P):
            out &= ~robot_space(P)
        return out

    if camera_position is None:
        return voxel_columns(scene_pts[keep & free(scene_pts)], table_height, voxel)
    cam = np.asarray(camera_position, dtype=float).reshape(-1)
    if cam.shape != (3,) or not np.all(np.isfinite(cam)):
        raise MotionError(f"camera_position must be 3 finite numbers, got {camera_position!r}",
                          "pass the camera's position in the world frame (T_world_cam[:3, 3])")
    samples = obstacle_samples(stray_filter(scene_pts[keep], table_height, voxel), scene_pts, cam,
                               table_height, shadow_depth)
    # Where an obstacle's shadow falls on the target, the target's model says what is there.
    return occupancy_boxes(samples[free(samples)], table_height, voxel)


def add_table_and_obstacles(spec: mujoco.MjSpec, table_height: float, obstacles: list[Box], margin: float,
                            table_edge: TableEdge | None = None) -> None:
    """The table (a plane at its height; with a seen ``table_edge``, boxes that leave the space below
    the top free beyond the seen stretch of the edge) and the obstacle boxes."""
    if table_edge is None:
        spec.worldbody.add_geom(name="planning/table", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0.0, 0.0, 1.0],
                                pos=[0.0, 0.0, table_height], margin=margin)
    else:
        for k, (centre, half, yaw) in enumerate(table_boxes(table_edge)):
            spec.worldbody.add_geom(name=f"planning/table_{k}", type=mujoco.mjtGeom.mjGEOM_BOX, size=list(half),
                                    pos=list(centre), quat=[np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)], margin=margin)
    for k, (c, h) in enumerate(obstacles):
        spec.worldbody.add_geom(
            name=f"planning/obstacle_{k}", type=mujoco.mjtGeom.mjGEOM_BOX, size=h, pos=c, margin=margin
        )


TABLE_REACH = 2.0  # m: how far the table boxes reach into the table and along and past the edge
TABLE_DEPTH = 1.0  # m below the top


def table_boxes(edge: TableEdge) -> list[tuple[Array, Array, float]]:
    """(centre, half extents, yaw) of the boxes standing for the table by a seen edge: one inside the
    edge's line, and two past the line beyond the ends of its seen stretch (the table may go on there).
    At a corner end (``TableEdge.corner_at_start`` / ``_end``) the table stops: the inside box ends there
    and no box stands past it."""
    n, e = edge.outward, edge.along
    yaw = float(np.arctan2(n[1], n[0]))  # the boxes' x along the outward normal
    z = edge.height - TABLE_DEPTH / 2
    lo = 0.0 if edge.corner_at_start else -TABLE_REACH  # along the edge from its start
    hi = edge.length if edge.corner_at_end else edge.length + TABLE_REACH
    mid = edge.start + (lo + hi) / 2 * e
    inside = (np.array([*(mid - TABLE_REACH * n), z]), np.array([TABLE_REACH, (hi - lo) / 2, TABLE_DEPTH / 2]), yaw)
    boxes = [inside]
    for end, sign, corner in ((edge.start, -1.0, edge.corner_at_start), (edge.end, 1.0, edge.corner_at_end)):
        if corner:
            continue
        c = end + sign * TABLE_REACH / 2 * e + TABLE_REACH / 2 * n
        boxes.append((np.array([*c, z]), np.array([TABLE_REACH / 2, TABLE_REACH / 2, TABLE_DEPTH / 2]), yaw))
    return boxes


def add_target(
    spec: mujoco.MjSpec,
    tgt_pts: Array | None,
    target_mesh: trimesh.Trimesh | None,
    T_world_target: ArrayLike | None,
    target_parts: Sequence[trimesh.Trimesh] | None,
    table_height: float,
    voxel: float,
    margin: float,
) -> bool:
    """The target's geoms (its posed mesh or parts plus the parked held copy, else columns of its points).

    Returns whether the target is modelled by its convex parts.
    """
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
        held = spec.worldbody.add_body(name="planning/held", pos=PARKED)
        held.add_freejoint(name="planning/held")
        held.add_geom(name="planning/held", type=mujoco.mjtGeom.mjGEOM_MESH, meshname="planning/target_mesh",
                      margin=margin)
    elif tgt_pts is not None and len(tgt_pts):
        for k, (c, h) in enumerate(voxel_columns(tgt_pts, table_height, voxel / 2, min_points=1)):
            spec.worldbody.add_geom(
                name=f"planning/target_{k}", type=mujoco.mjtGeom.mjGEOM_BOX, size=h, pos=c, margin=margin
            )
    return with_parts
