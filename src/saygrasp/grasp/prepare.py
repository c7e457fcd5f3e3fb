"""What the grasp checks work on, made once per object: the inputs checked, the posed mesh
sampled (points with outward normals), the observed points near the object split into the
object's own and obstacles, the obstacles thinned to voxel centres, and the object's centre of
mass. ``GraspScene.check`` and ``.score`` run the checks and the score on a batch of candidates.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import trimesh
from numpy.typing import NDArray

from saygrasp.core.errors import GraspError
from saygrasp.core.gripper import GripperGeometry
from saygrasp.core.pose import ObjectPose, OrientedBox
from saygrasp.core.table_edge import TableEdge
from saygrasp.grasp.antipodal import sample_surface
from saygrasp.grasp.collision import (
    CheckResult,
    check_candidates,
    split_scene_points,
    voxel_centres,
    voxel_downsample,
)
from saygrasp.grasp.contact_surface import part_surface_samples
from saygrasp.grasp.options import STRATEGIES, GraspOptions
from saygrasp.grasp.planner_boxes import PlannerBoxes
from saygrasp.grasp.scoring import score, score_terms


def validate(
    pose: ObjectPose, mesh: trimesh.Trimesh, scene_points: NDArray | None, table_height: float,
    gripper: GripperGeometry, strategy: str,
) -> tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.float64]]:
    """(vertices, faces, finite scene points) or a ``GraspError`` naming what is wrong with the inputs."""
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


@dataclass(frozen=True)
class GraspScene:
    """The object and its surroundings as the checks see them (world frame)."""

    box: OrientedBox
    gripper: GripperGeometry
    table_height: float
    options: GraspOptions
    samples: NDArray[np.float64]  # posed mesh surface samples (S, 3) ...
    normals: NDArray[np.float64]  # ... and their outward normals
    target_points: NDArray[np.float64]  # the samples plus the observed object points
    target_normals: NDArray[np.float64]  # NaN for the observed points (they have none)
    obstacles: NDArray[np.float64]  # obstacle voxel centres
    obstacle_clearance: float  # the options' clearance plus the obstacle voxels' own error
    spacing: float  # mean distance between mesh samples
    min_pad_points: int
    com: NDArray[np.float64]
    object_radius: float
    planner_boxes: PlannerBoxes | None = None  # the motion planner's obstacles near the object
    table_edge: TableEdge | None = None  # a seen table edge the object may overhang (grasp/edge.py)

    def check(self, T_world_tcp: NDArray[np.float64]) -> CheckResult:
        """``check_candidates`` with this scene's points and the options' clearances."""
        opt = self.options
        return check_candidates(
            T_world_tcp, self.gripper, self.target_points, self.target_normals, self.obstacles, self.table_height,
            width_margin=opt.width_margin,
            approach_clearance=opt.approach_clearance,
            table_clearance=opt.table_clearance,
            obstacle_clearance=self.obstacle_clearance,
            pregrasp=opt.pregrasp_distance,
            clearance_cap=opt.clearance_cap,
            friction=opt.friction,
            wrist=opt.wrist,
            min_pad_points=self.min_pad_points,
            # Half the sample spacing: a finger passing between two samples may still touch the surface.
            target_margin=float(np.clip(0.5 * self.spacing, 0.002, 0.005)),
            width_slack=float(np.clip(0.5 * self.spacing, 0.001, 0.003)),
            box=self.box,
            planner_boxes=self.planner_boxes,
            table_edge=self.table_edge,
        )

    def score(self, checks: CheckResult) -> NDArray[np.float64]:
        opt = self.options
        return score(score_terms(checks, self.com, self.object_radius, self.gripper.max_opening, opt.clearance_cap,
                                 opt.approach_clearance))


def prepare_scene(
    pose: ObjectPose, vertices: NDArray[np.float64], faces: NDArray[np.int64], scene: NDArray[np.float64],
    table_height: float, gripper: GripperGeometry, opt: GraspOptions, rng: np.random.Generator,
    planner_boxes: PlannerBoxes | None = None, parts: Sequence[trimesh.Trimesh] | None = None,
    table_edge: TableEdge | None = None,
) -> GraspScene:
    """Posed mesh samples (complete object, with normals) plus the observed object points; obstacles.
    With ``parts`` (the object's convex parts), the samples are of their outer surface instead: what
    the physics collides (``contact_surface.py``)."""
    box = pose.box
    R, t = pose.R, pose.t
    area = float(np.linalg.norm(np.cross(vertices[faces[:, 1]] - vertices[faces[:, 0]],
                                         vertices[faces[:, 2]] - vertices[faces[:, 0]]), axis=1).sum() / 2)
    n_samples = int(np.clip(area / opt.sample_spacing**2, *opt.mesh_samples))
    if parts:
        samples, normals = part_surface_samples(parts, n_samples, rng)
    else:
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
    obstacles, obstacle_voxel = _obstacle_voxels(obstacles, opt)
    return GraspScene(
        box=box, gripper=gripper, table_height=table_height, options=opt, samples=samples, normals=normals,
        target_points=np.concatenate([samples, observed_target]),
        target_normals=np.concatenate([normals, np.full((len(observed_target), 3), np.nan)]),
        obstacles=obstacles,
        obstacle_clearance=opt.obstacle_clearance + 0.5 * np.sqrt(3.0) * obstacle_voxel,
        spacing=spacing, min_pad_points=min_pad_points,
        com=centre_of_mass(vertices, faces) @ R.T + t,
        object_radius=float(np.linalg.norm(box.half_extents)),
        planner_boxes=None if planner_boxes is None else planner_boxes.near(box.center, reach),
        table_edge=table_edge,
    )


def _obstacle_voxels(obstacles: NDArray[np.float64], opt: GraspOptions) -> tuple[NDArray[np.float64], float]:
    """Obstacles as voxel centres, the voxel grown until at most ``max_obstacles`` remain; every
    dropped point lies within half a voxel diagonal of a centre, so the clearance grows by that."""
    obstacle_voxel = opt.voxel
    obstacles_v = voxel_centres(obstacles, obstacle_voxel)
    while len(obstacles_v) > opt.max_obstacles:
        # Surfaces: the voxel count falls with the square of the voxel size.
        obstacle_voxel *= max(1.2, 1.05 * np.sqrt(len(obstacles_v) / opt.max_obstacles))
        obstacles_v = voxel_centres(obstacles, obstacle_voxel)
    return obstacles_v, obstacle_voxel


def centre_of_mass(vertices: NDArray[np.float64], faces: NDArray[np.int64]) -> NDArray[np.float64]:
    """Centre of mass of a closed mesh of uniform density (signed tetrahedra); the area-weighted
    surface centroid when the mesh is open or flat."""
    tri = vertices[faces]
    vol = np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])) / 6.0
    if abs(vol.sum()) > 1e-12:
        return (vol[:, None] * tri.sum(axis=1) / 4.0).sum(axis=0) / vol.sum()
    area = np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    return (area[:, None] * tri.mean(axis=1)).sum(axis=0) / area.sum()
