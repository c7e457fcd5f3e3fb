"""Footprints: an object's convex outline on the table and its z range, and how deep two overlap.

The one geometry the scene checks (objects inside each other) and every layout (packed,
occluded: footprints apart) share.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import ConvexHull


@dataclass(frozen=True)
class Footprint:
    """An object's extent in the world: convex xy outline (M, 2) and z range."""

    hull_xy: NDArray[np.float64]
    z_min: float
    z_max: float


def object_footprint(vertices: NDArray[np.float64], R: NDArray[np.float64], t: NDArray[np.float64]) -> Footprint:
    """Footprint of model-frame ``vertices`` posed by rotation ``R`` and translation ``t``."""
    P = np.asarray(vertices, dtype=float) @ R.T + t
    xy = P[:, :2]
    try:
        hull = xy[ConvexHull(xy).vertices]
    except Exception:  # degenerate (flat in xy): fall back to the xy bounding box
        lo, hi = xy.min(0), xy.max(0)
        hull = np.array([[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]])
    return Footprint(hull, float(P[:, 2].min()), float(P[:, 2].max()))


def footprint_area(vertices: NDArray[np.float64]) -> float:
    """Area of the model's convex outline on the table (0 when degenerate)."""
    try:
        return float(ConvexHull(vertices[:, :2]).volume)
    except Exception:
        return 0.0


def footprint_overlap(a: Footprint, b: Footprint) -> float:
    """Penetration depth in metres of two footprints (<= 0: apart). Separating axes in xy, interval in z."""
    dz = min(a.z_max, b.z_max) - max(a.z_min, b.z_min)
    if dz <= 0:
        return dz
    depth = dz
    for hull in (a.hull_xy, b.hull_xy):
        edges = np.roll(hull, -1, axis=0) - hull
        normals = np.column_stack([-edges[:, 1], edges[:, 0]])
        norms = np.linalg.norm(normals, axis=1)
        normals = normals[norms > 1e-12] / norms[norms > 1e-12, None]
        if len(normals) == 0:  # a hull shrunk to a point: no axis separates it, the z overlap stands
            continue
        pa, pb = a.hull_xy @ normals.T, b.hull_xy @ normals.T
        overlap = np.minimum(pa.max(0), pb.max(0)) - np.maximum(pa.min(0), pb.min(0))
        depth = min(depth, float(overlap.min()))
        if depth <= 0:
            return depth
    return depth
