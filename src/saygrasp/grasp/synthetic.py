"""Synthetic inputs for testing and benchmarking the grasp stage in isolation.

Poses are *given* here (issue 5 tests this stage without perception): a mesh is
placed in a resting pose, its compact box is computed from the posed model, and
the "observed" points are surface samples facing a camera, as a depth camera
would see them (self-occlusion by back faces only; other objects' points are
simply added). ``STANDIN_SHAPES`` are simple trimesh stand-ins for library
objects the objects stage has not built yet (clearly not the library's meshes).
"""

from __future__ import annotations

import numpy as np
import trimesh
from numpy.typing import NDArray

from saygrasp.core.pose import ObjectPose, OrientedBox
from saygrasp.core.transforms import make_transform
from saygrasp.grasp.antipodal import sample_surface


def box_from_mesh(mesh: trimesh.Trimesh, T_world_obj: NDArray) -> OrientedBox:
    """The model-frame axis-aligned box of ``mesh``, placed by ``T_world_obj``."""
    lo, hi = mesh.bounds
    R = T_world_obj[:3, :3]
    centre = R @ ((lo + hi) / 2) + T_world_obj[:3, 3]
    return OrientedBox(center=centre, R=R.copy(), half_extents=(hi - lo) / 2)


def object_pose(name: str, mesh: trimesh.Trimesh, T_world_obj: NDArray) -> ObjectPose:
    return ObjectPose(name, np.asarray(T_world_obj, float), box_from_mesh(mesh, T_world_obj), fitness=1.0, rmse=0.0)


def _rot(axis: str, angle: float) -> NDArray[np.float64]:
    c, s = np.cos(angle), np.sin(angle)
    return {
        "x": np.array([[1, 0, 0], [0, c, -s], [0, s, c]]),
        "y": np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]),
        "z": np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]),
    }[axis]


def resting_poses(
    mesh: trimesh.Trimesh, position_xy=(0.5, 0.0), table_height: float = 0.0
) -> dict[str, NDArray[np.float64]]:
    """Upright, upright turned 40 deg, lying on its side (about x and about y) turned 25 deg,
    each set down so its lowest point touches the table."""
    rotations = {
        "upright": np.eye(3),
        "rotated": _rot("z", np.deg2rad(40)),
        "lying_x": _rot("z", np.deg2rad(25)) @ _rot("x", np.pi / 2),
        "lying_y": _rot("z", np.deg2rad(-25)) @ _rot("y", np.pi / 2),
    }
    out = {}
    for key, R in rotations.items():
        z = table_height - float((mesh.vertices @ R.T)[:, 2].min())
        out[key] = make_transform(R, [position_xy[0], position_xy[1], z])
    return out


def observed_points(
    mesh: trimesh.Trimesh,
    T_world_obj: NDArray,
    rng: np.random.Generator,
    camera=(1.1, 0.0, 0.7),
    count: int = 1500,
    noise: float = 0.001,
) -> NDArray[np.float64]:
    """Points of the posed surface whose normals face ``camera``, with Gaussian depth noise."""
    p, n = sample_surface(np.asarray(mesh.vertices), np.asarray(mesh.faces), count, rng)
    R, t = T_world_obj[:3, :3], T_world_obj[:3, 3]
    p, n = p @ R.T + t, n @ R.T
    facing = np.einsum("ij,ij->i", n, np.asarray(camera) - p) > 0
    return p[facing] + rng.normal(scale=noise, size=(int(facing.sum()), 3))


def _on_floor(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    """Shift so the footprint centre is the origin and the object stands on z = 0 (library frame)."""
    lo, hi = mesh.bounds
    mesh = mesh.copy()
    mesh.apply_translation([-(lo[0] + hi[0]) / 2, -(lo[1] + hi[1]) / 2, -lo[2]])
    return mesh


def standin_mug() -> trimesh.Trimesh:
    """A 84 mm wide, 95 mm tall mug with 4 mm walls and a handle: too wide across the body."""
    wall = trimesh.creation.annulus(r_min=0.038, r_max=0.042, height=0.095, sections=48)
    bottom = trimesh.creation.cylinder(radius=0.038, height=0.006, sections=48)
    bottom.apply_translation([0, 0, -0.0445])
    handle = trimesh.creation.box([0.030, 0.010, 0.060])
    handle.apply_translation([0.055, 0, 0.0])
    return _on_floor(trimesh.util.concatenate([wall, bottom, handle]))


def standin_toy_figure() -> trimesh.Trimesh:
    """A 'sheep': a 90 x 60 x 45 mm body on four 8 mm legs, 30 mm long."""
    body = trimesh.creation.box([0.090, 0.060, 0.045])
    body.apply_translation([0, 0, 0.030 + 0.0225])
    parts = [body]
    for sx in (-1, 1):
        for sy in (-1, 1):
            leg = trimesh.creation.cylinder(radius=0.004, height=0.030, sections=12)
            leg.apply_translation([sx * 0.035, sy * 0.022, 0.015])
            parts.append(leg)
    head = trimesh.creation.icosphere(subdivisions=2, radius=0.022)
    head.apply_translation([0.060, 0, 0.070])
    parts.append(head)
    return _on_floor(trimesh.util.concatenate(parts))


def standin_ring(major_radius: float = 0.045, tube_radius: float = 0.015) -> trimesh.Trimesh:
    """A ring (torus) lying flat: 2 x (major + tube) across, its tube 2 x ``tube_radius`` thick."""
    return _on_floor(trimesh.creation.torus(major_radius, tube_radius, major_sections=64, minor_sections=24))


def ring_pieces(ring: trimesh.Trimesh, n: int = 16) -> list[trimesh.Trimesh]:
    """A ring about z as ``n`` convex pieces (the hulls of its arc segments), as a convex
    decomposition gives it to the simulator."""
    angle = np.arctan2(ring.vertices[:, 1], ring.vertices[:, 0])
    pieces = []
    for k in range(n):
        start = -np.pi + 2 * np.pi * k / n
        within = np.mod(angle - start + 1e-6, 2 * np.pi) <= 2 * np.pi / n + 2e-6
        pieces.append(trimesh.convex.convex_hull(ring.vertices[within]))
    return pieces


STANDIN_SHAPES = {
    "ball": lambda: _on_floor(trimesh.creation.icosphere(subdivisions=3, radius=0.033)),
    "can": lambda: _on_floor(trimesh.creation.cylinder(radius=0.033, height=0.122, sections=40)),
    "pen": lambda: _on_floor(trimesh.creation.cylinder(radius=0.006, height=0.140, sections=16)),
    "bottle": lambda: _on_floor(trimesh.creation.cylinder(radius=0.034, height=0.230, sections=40)),
    "book": lambda: _on_floor(trimesh.creation.box([0.200, 0.140, 0.030])),
    "mug": standin_mug,
    "toy_figure": standin_toy_figure,
    "wide_box": lambda: _on_floor(trimesh.creation.box([0.120, 0.100, 0.095])),
    "ring": standin_ring,
}
