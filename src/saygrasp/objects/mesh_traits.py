"""What ``objects add`` reads off a model-frame mesh: colour names, symmetry, resting poses.

Symmetry is tested, not assumed: surface samples are turned by the candidate rotations
(about the model z axis, upside down, the box flips, random turns for a sphere) and the
share landing back on the surface decides. Resting poses are trimesh's quasi-static
estimate on the convex hull (``trimesh.poses.compute_stable_poses``), the most probable kept.
"""

from __future__ import annotations

import numpy as np
import trimesh
from numpy.typing import NDArray
from scipy.spatial import cKDTree
from scipy.spatial.transform import Rotation

from saygrasp.core.colours import COLOURS

N_SAMPLES = 4000
MATCH_SHARE = 0.97  # a turn is a symmetry when this share of the samples lands on the surface
MATCH_TOL = 0.015  # of the bounding-box diagonal, plus the sample spacing
MIN_COLOUR_SHARE = 0.15  # of the surface area, for a colour name to be listed
MAX_POSES = 6
POSE_HULL_VERTICES = 64
MIN_POSE_PROBABILITY = 0.02


def dominant_colours(samples: NDArray | None) -> tuple[list[str], tuple[float, float, float, float]] | None:
    """(colour names by area share, mean rgba of the largest one) from area-uniform colour samples,
    or None without colour data."""
    if samples is None:
        return None
    rgb = samples[np.all(np.isfinite(samples), axis=1)]
    if not len(rgb):
        return None
    table = np.array([COLOURS[n][:3] for n in COLOURS])
    label = np.argmin(np.linalg.norm(rgb[:, None, :] - table[None], axis=2), axis=1)
    share = np.bincount(label, minlength=len(table)) / len(samples)  # uncoloured parts count as area
    order = [int(i) for i in np.argsort(-share) if share[i] >= MIN_COLOUR_SHARE] or [int(np.argmax(share))]
    names = list(COLOURS)
    mean = rgb[label == order[0]].mean(axis=0)
    return [names[i] for i in order[:3]], (float(mean[0]), float(mean[1]), float(mean[2]), 1.0)


def _turn_matches(tree: cKDTree, points: NDArray, R: NDArray, centre: NDArray, tol: float) -> bool:
    moved = (points - centre) @ R.T + centre
    dist, _ = tree.query(moved, distance_upper_bound=tol)
    return float(np.mean(np.isfinite(dist))) >= MATCH_SHARE


def detect_symmetry(mesh: trimesh.Trimesh, seed: int = 0) -> str:
    """``none | box | cylinder | cylinder_flip | sphere`` about the model axes (docs/object_format.md)."""
    rng = np.random.default_rng(seed)
    points, _ = trimesh.sample.sample_surface_even(mesh, N_SAMPLES, seed=seed)
    if len(points) < N_SAMPLES // 2:
        points, _ = trimesh.sample.sample_surface(mesh, N_SAMPLES, seed=seed)
    dense, _ = trimesh.sample.sample_surface(mesh, 4 * N_SAMPLES, seed=seed + 1)
    tree = cKDTree(dense)
    spacing = np.sqrt(mesh.area / len(dense))
    tol = MATCH_TOL * float(np.linalg.norm(mesh.extents)) + spacing
    lo, hi = mesh.bounds
    centre = 0.5 * (lo + hi)
    axis_centre = np.array([0.0, 0.0, centre[2]])  # the model z axis, at mid height

    def matches(rotations: list[NDArray], about: NDArray) -> bool:
        return all(_turn_matches(tree, points, R, about, tol) for R in rotations)

    if matches(list(Rotation.random(6, random_state=seed).as_matrix()), centre):
        return "sphere"
    flip_x = Rotation.from_euler("x", 180, degrees=True).as_matrix()
    spins = [Rotation.from_euler("z", a, degrees=True).as_matrix() for a in rng.uniform(15, 345, 6)]
    if matches(spins, axis_centre):
        return "cylinder_flip" if matches([flip_x], axis_centre) else "cylinder"
    flips = [Rotation.from_euler(ax, 180, degrees=True).as_matrix() for ax in "xyz"]
    if matches(flips, centre):
        return "box"
    return "none"


def _coarse_hull(hull: trimesh.Trimesh, n: int) -> trimesh.Trimesh:
    """The hull of ``n`` farthest-point samples of the hull's vertices (its shape, few faces)."""
    v = np.asarray(hull.vertices)
    if len(v) <= n:
        return hull
    keep = [int(np.argmin(v[:, 2]))]
    dist = np.linalg.norm(v - v[keep[0]], axis=1)
    while len(keep) < n:
        keep.append(int(np.argmax(dist)))
        dist = np.minimum(dist, np.linalg.norm(v - v[keep[-1]], axis=1))
    return trimesh.convex.convex_hull(v[keep])


def inside_hull(hull: trimesh.Trimesh, point: NDArray) -> bool:
    """Whether ``point`` lies strictly inside the convex ``hull`` (behind every face)."""
    return bool(np.all(np.einsum("ij,ij->i", point - hull.triangles_center, hull.face_normals) < 0))


def resting_poses(mesh: trimesh.Trimesh, symmetry: str = "none") -> list[dict]:
    """The most probable resting poses: ``{"quat_wxyz": [...], "probability": p}`` (model -> resting frame).

    Computed on a hull of at most 64 vertices (the full hull of a 50 k-face sphere took 37 s) about the
    mesh's own centre of mass. Poses that differ only by a turn the symmetry allows (a can rolled on
    its side) are one pose with their probabilities summed.
    """
    upright = [{"quat_wxyz": [1.0, 0.0, 0.0, 0.0], "probability": 1.0}]
    if symmetry == "sphere":
        return upright
    hull = _coarse_hull(mesh.convex_hull, POSE_HULL_VERTICES)
    if not hull.is_volume or hull.volume <= 0:
        return upright
    com = mesh.center_mass if mesh.is_watertight and mesh.volume > 0 else hull.center_mass
    if not (np.all(np.isfinite(com)) and inside_hull(hull, com)):
        com = hull.centroid  # trimesh redraws a centre of mass outside the hull for ever (sigma 0: the same one)
    try:
        transforms, probs = trimesh.poses.compute_stable_poses(hull, center_mass=com, n_samples=1, threshold=0.0)
    except Exception:  # degenerate hulls: the object still rests as it was modelled
        return upright
    merged: dict[tuple, list] = {}
    for T, p in sorted(zip(transforms, probs), key=lambda tp: -tp[1]):
        R = np.asarray(T)[:3, :3]
        down = R.T @ np.array([0.0, 0.0, -1.0])  # the model direction that points at the table
        key = (round(float(down[2]), 1),) if symmetry.startswith("cylinder") else tuple(np.round(down, 1))
        merged.setdefault(key, [R, 0.0])[1] += float(p)
    out = []
    for R, p in sorted(merged.values(), key=lambda rp: -rp[1]):
        if p < MIN_POSE_PROBABILITY or len(out) == MAX_POSES:
            break
        x, y, z, w = Rotation.from_matrix(R).as_quat()
        out.append({"quat_wxyz": [round(float(c), 5) + 0.0 for c in (w, x, y, z)], "probability": round(p, 4)})
    return out or upright
