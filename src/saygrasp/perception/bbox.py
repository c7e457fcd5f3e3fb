"""Compact oriented bounding boxes (WSGS section III.C): of a model, and of the model in a pose."""

from __future__ import annotations

import numpy as np
import trimesh
from numpy.typing import NDArray
from scipy.spatial import ConvexHull

from saygrasp.core.pose import OrientedBox


def min_area_rect(xy: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64], float]:
    """Smallest rectangle around 2D points (rotating calipers): centre (2,), half sizes (2,), angle of its first axis."""
    xy = np.asarray(xy, dtype=float)
    try:
        hull = xy[ConvexHull(xy).vertices]
    except Exception:  # degenerate (collinear) input: the axis-aligned box
        lo, hi = xy.min(axis=0), xy.max(axis=0)
        return (lo + hi) / 2, (hi - lo) / 2, 0.0
    edges = np.diff(np.vstack([hull, hull[:1]]), axis=0)
    angles = np.unique(np.mod(np.arctan2(edges[:, 1], edges[:, 0]), np.pi / 2))
    c, s = np.cos(angles), np.sin(angles)
    # Points in each candidate frame: (A, N, 2)
    u = hull[None, :, 0] * c[:, None] + hull[None, :, 1] * s[:, None]
    v = -hull[None, :, 0] * s[:, None] + hull[None, :, 1] * c[:, None]
    area = (u.max(1) - u.min(1)) * (v.max(1) - v.min(1))
    k = int(np.argmin(area))
    uc, vc = (u[k].max() + u[k].min()) / 2, (v[k].max() + v[k].min()) / 2
    half = np.array([(u[k].max() - u[k].min()) / 2, (v[k].max() - v[k].min()) / 2])
    centre = np.array([uc * c[k] - vc * s[k], uc * s[k] + vc * c[k]])
    return centre, half, float(angles[k])


def model_box(vertices: NDArray[np.float64]) -> OrientedBox:
    """The compact box of a model in its own frame, with one axis along the model's z (up).

    Upright boxes are what a top-down or side grasp reasons about; a general 3D
    OBB is used only when it is much tighter (a tilted shape in its own frame).
    """
    v = np.asarray(vertices, dtype=float)
    centre, half, ang = min_area_rect(v[:, :2])
    zlo, zhi = v[:, 2].min(), v[:, 2].max()
    c, s = np.cos(ang), np.sin(ang)
    R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    half3 = np.array([half[0], half[1], (zhi - zlo) / 2])
    box = OrientedBox(np.array([centre[0], centre[1], (zhi + zlo) / 2]), R, half3)
    try:
        obb = trimesh.PointCloud(v).bounding_box_oriented
        if np.prod(obb.primitive.extents) < 0.8 * np.prod(2 * half3):
            T = obb.primitive.transform
            return OrientedBox(T[:3, 3].copy(), T[:3, :3].copy(), np.asarray(obb.primitive.extents) / 2)
    except Exception:  # trimesh's OBB can fail on degenerate inputs; the upright box is still valid
        pass
    return box


def posed_box(box_model: OrientedBox, T_world_obj: NDArray[np.float64]) -> OrientedBox:
    """The model's box carried into the world by ``T_world_obj``."""
    R = T_world_obj[:3, :3]
    return OrientedBox(R @ box_model.center + T_world_obj[:3, 3], R @ box_model.R, box_model.half_extents.copy())
