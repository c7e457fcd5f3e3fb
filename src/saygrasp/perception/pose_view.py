"""What the depth image says about posed model points: where they project, whether the camera
sees them there or sees through them, and which observed points lie at a model part."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.camera import CameraIntrinsics, RGBDFrame
from saygrasp.core.transforms import invert
from saygrasp.perception.templates import ObjectTemplate


def project(p_world: NDArray, n_world: NDArray, frame: RGBDFrame) -> tuple[NDArray, NDArray, NDArray, NDArray, NDArray]:
    """Camera depth, pixel (u, v), faces-the-camera and faces-and-in-the-image, per point."""
    T_cam_world = invert(frame.T_world_cam)
    p = p_world @ T_cam_world[:3, :3].T + T_cam_world[:3, 3]
    n = n_world @ T_cam_world[:3, :3].T
    facing = (np.einsum("ij,ij->i", n, -p) > 0) & (p[:, 2] > 0.05)
    K = frame.intrinsics
    z = np.where(facing, p[:, 2], 1.0)
    u = np.round(K.fx * p[:, 0] / z + K.cx).astype(int)
    v = np.round(K.fy * p[:, 1] / z + K.cy).astype(int)
    inside = facing & (u >= 0) & (u < K.width) & (v >= 0) & (v < K.height)
    return p[:, 2], u, v, facing, inside


def seen_through(p_world: NDArray, n_world: NDArray, frame: RGBDFrame, depth: NDArray,
                 tol: float) -> tuple[NDArray, NDArray, NDArray]:
    """Per point: (faces the camera, ... and is in the image, ... and is in front of what the camera saw there by ``tol``)."""
    z, u, v, facing, inside = project(p_world, n_world, frame)
    d = np.full(len(z), np.nan)
    d[inside] = depth[v[inside], u[inside]]
    with np.errstate(invalid="ignore"):
        bad = inside & np.isfinite(d) & (z < d - tol)
    return facing, inside, bad


def window(u: NDArray, v: NDArray, K: CameraIntrinsics, reach_px: int) -> tuple[NDArray, NDArray]:
    """Pixel rows and columns of the (2 reach + 1)^2 window around each pixel, clipped to the image."""
    r = np.arange(-reach_px, reach_px + 1)
    vv = np.clip(v[:, None] + np.repeat(r, len(r))[None], 0, K.height - 1)
    uu = np.clip(u[:, None] + np.tile(r, len(r))[None], 0, K.width - 1)
    return vv, uu


def feature_in_view(p_world: NDArray, n_world: NDArray, frame: RGBDFrame, depth: NDArray, tol_through: float,
                    tol_seen: float, reach_px: int = 2) -> tuple[NDArray, NDArray]:
    """Per feature point: (seen: a surface at its depth within ``reach_px`` pixels; seen through:
    every surface there is farther by ``tol_through``).

    The depth image, not the proposal, is asked: the segmenter may cut a handle off its mug.
    The window keeps a thin part (a handle) from rounding onto the background beside its outline.
    """
    z, u, v, _, inside = project(p_world, n_world, frame)
    vv, uu = window(u[inside], v[inside], frame.intrinsics, reach_px)
    d = depth[vv, uu]  # (points in view, window)
    zi = z[inside, None]
    seen, through = np.zeros(len(z), bool), np.zeros(len(z), bool)
    with np.errstate(invalid="ignore"):
        seen[inside] = (np.abs(d - zi) < tol_seen).any(axis=1)
        through[inside] = np.isfinite(d).any(axis=1) & ~(d < zi + tol_through).any(axis=1)
    return seen, through


def points_at(p_world: NDArray, n_world: NDArray, frame: RGBDFrame, depth: NDArray, tol: float,
              reach_px: int = 2) -> NDArray:
    """The observed 3D points (world) within ``reach_px`` pixels of where these model points
    project and within ``tol`` of their depth: what the camera saw of that part."""
    z, u, v, _, inside = project(p_world, n_world, frame)
    K = frame.intrinsics
    vv, uu = window(u[inside], v[inside], K, reach_px)
    with np.errstate(invalid="ignore"):
        near = np.abs(depth[vv, uu] - z[inside, None]) < tol
    pix = np.unique(vv[near] * K.width + uu[near])
    vs, us = pix // K.width, pix % K.width
    d = depth[vs, us]
    pc = np.stack([(us - K.cx) / K.fx * d, (vs - K.cy) / K.fy * d, d], axis=1)
    return pc @ frame.T_world_cam[:3, :3].T + frame.T_world_cam[:3, 3]


def free_space_violation(T_world_obj: NDArray, tpl: ObjectTemplate, frame: RGBDFrame, depth: NDArray, tol: float) -> float:
    """Share of the posed model's camera-facing surface that sits in front of what the camera saw."""
    p = tpl.points @ T_world_obj[:3, :3].T + T_world_obj[:3, 3]
    facing, inside, bad = seen_through(p, tpl.normals @ T_world_obj[:3, :3].T, frame, depth, tol)
    if not inside.any():
        return 1.0
    return float(bad.sum() / facing.sum())


def shown_share(T_world_obj: NDArray, tpl: ObjectTemplate, frame: RGBDFrame, depth: NDArray, mask: NDArray[np.bool_],
                tol: float, block_px: int = 4) -> float:
    """Share of the posed model's surface that the camera would see, were nothing else there, that the
    proposal (``mask``) shows at the model's depth (within ``tol``): most of it for a phone in plain view,
    a tenth for the end of one under a box. A model registered to a small part of what it would show is
    weak evidence of what the object is: any model of that colour and size explains a fragment.

    The model is a sparse sample (a point every few pixels), so its own nearest surface is taken per
    ``block_px`` square (a mug's far wall behind its near one is not shown)."""
    p = tpl.points @ T_world_obj[:3, :3].T + T_world_obj[:3, 3]
    z, u, v, _, inside = project(p, tpl.normals @ T_world_obj[:3, :3].T, frame)
    if not inside.any():
        return 0.0
    K = frame.intrinsics
    z, u, v = z[inside], u[inside], v[inside]
    cols = -(-K.width // block_px)
    block = (v // block_px) * cols + u // block_px
    nearest = np.full(cols * -(-K.height // block_px), np.inf)
    np.minimum.at(nearest, block, z)
    visible = z <= nearest[block] + tol
    with np.errstate(invalid="ignore"):
        shown = visible & mask[v, u] & (np.abs(depth[v, u] - z) < tol)
    return float(shown.sum() / max(int(visible.sum()), 1))
