"""Grasp candidates around the WSGS box grasp: other approach directions, positions along
the long axis, depths, a world top-down family and side grasps from the robot's side.

Each family returns (T_world_tcp (C, 4, 4), kinds (C,)). Nothing is checked here;
``collision.check_candidates`` decides what is feasible.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.pose import OrientedBox
from saygrasp.core.gripper import GripperGeometry

UP = np.array([0.0, 0.0, 1.0])


def _frames(approach: NDArray, closing: NDArray, centres: NDArray) -> NDArray[np.float64]:
    """Stack TCP poses from (C, 3) unit approach / closing axes (orthogonal) and centres."""
    C = len(approach)
    T = np.tile(np.eye(4), (C, 1, 1))
    T[:, :3, 0] = np.cross(closing, approach)
    T[:, :3, 1] = closing
    T[:, :3, 2] = approach
    T[:, :3, 3] = centres
    return T


def _place(
    box: OrientedBox,
    gripper: GripperGeometry,
    approach: NDArray,
    closing: NDArray,
    offset_fractions: tuple[float, ...],
    kinds: NDArray,
) -> tuple[NDArray, NDArray]:
    """TCP poses for K orientations ((K, 3) approach and closing axes): at the centre depth,
    and pulled back so the palm clears the object where it is deeper than the fingers are
    long; each also shifted along x (the finger-width axis) by fractions of the object's
    free length there ("along_axis")."""
    x = np.cross(closing, approach)
    absR = np.abs(approach @ box.R)  # (K, 3): |approach . box axis|
    back = absR @ box.half_extents  # how far the object reaches toward the palm
    palm_depth = gripper.finger_length - gripper.pad_depth / 2 - 0.01 - back
    free = np.maximum(np.abs(x @ box.R) @ box.half_extents - gripper.finger_width / 2, 0.0)
    Ts, ks = [], []
    for depth, use in ((np.zeros(len(back)), np.ones(len(back), bool)), (palm_depth, palm_depth < -0.005)):
        for f in (0.0,) + tuple(offset_fractions):
            sel = use & ((f == 0.0) | (free > 0.01))
            if not sel.any():
                continue
            # depth < 0 pulls the TCP back toward the palm (against the approach).
            centres = box.center + depth[sel, None] * approach[sel] + (f * free[sel])[:, None] * x[sel]
            Ts.append(_frames(approach[sel], closing[sel], centres))
            ks.append(kinds[sel] if f == 0.0 else np.full(int(sel.sum()), "along_axis", dtype=object))
    return np.concatenate(Ts), np.concatenate(ks)


def _kinds(approach: NDArray) -> NDArray:
    z = approach[:, 2]
    return np.where(z < -0.9, "top_down", np.where(np.abs(z) < 0.3, "side", "box")).astype(object)


def box_axis_candidates(
    box: OrientedBox, gripper: GripperGeometry, n_angles: int = 12, offset_fractions=(-0.6, -0.3, 0.3, 0.6)
) -> tuple[NDArray, NDArray]:
    """Close along each box axis in turn; approach from ``n_angles`` directions in the plane
    perpendicular to it (those not from below)."""
    theta = np.arange(n_angles) * (2 * np.pi / n_angles)
    zs, ys = [], []
    for j in range(3):
        k, m = [i for i in range(3) if i != j]
        zs.append(np.cos(theta)[:, None] * box.R[:, k] + np.sin(theta)[:, None] * box.R[:, m])
        ys.append(np.tile(box.R[:, j], (n_angles, 1)))
    z, y = np.concatenate(zs), np.concatenate(ys)
    keep = z[:, 2] <= 0.25
    return _place(box, gripper, z[keep], y[keep], offset_fractions, _kinds(z[keep]))


def top_down_candidates(
    box: OrientedBox, gripper: GripperGeometry, n_yaw: int = 12, offset_fractions=(-0.85, -0.5, 0.5, 0.85)
) -> tuple[NDArray, NDArray]:
    """Approach straight down whatever the box's tilt; the closing axis turns about vertical."""
    yaw = np.arange(n_yaw) * (np.pi / n_yaw)
    y = np.stack([np.cos(yaw), np.sin(yaw), np.zeros(n_yaw)], axis=1)
    z = np.tile(-UP, (n_yaw, 1))
    return _place(box, gripper, z, y, offset_fractions, np.full(n_yaw, "top_down", dtype=object))


def side_candidates(
    box: OrientedBox,
    gripper: GripperGeometry,
    azimuths_deg=(-90, -60, -30, 0, 30, 60, 90),
    tilts_deg=(0, 30),
    height_fractions=(-0.4, 0.4),
) -> tuple[NDArray, NDArray]:
    """Approach horizontally (or tilted down) from the robot's side, fingers closing horizontally."""
    radial = np.array([box.center[0], box.center[1], 0.0])
    base_az = np.arctan2(radial[1], radial[0]) if np.linalg.norm(radial) > 1e-6 else 0.0
    az, tilt = np.meshgrid(np.deg2rad(azimuths_deg) + base_az, np.deg2rad(tilts_deg), indexing="ij")
    az, tilt = az.ravel(), tilt.ravel()
    h = np.stack([np.cos(az), np.sin(az), np.zeros_like(az)], axis=1)
    y = np.cross(UP, h)  # horizontal, perpendicular to the approach
    z = np.cos(tilt)[:, None] * h - np.sin(tilt)[:, None] * UP
    return _place(box, gripper, z, y, height_fractions, np.full(len(z), "side", dtype=object))


def lift_clear_of_table(
    T_world_tcp: NDArray, gripper: GripperGeometry, table_height: float, clearance: float
) -> NDArray[np.float64]:
    """Pull downward-approaching candidates back along their approach until the fingertips
    clear the table (a top-down grasp of a flat object grips its upper part instead)."""
    T = T_world_tcp.copy()
    z_dir = T[:, 2, 2]  # world z of the approach
    half = np.array([gripper.finger_width / 2, gripper.max_opening / 2 + gripper.finger_thickness])
    # Lowest point of the fingertips: tip plane at +pad/2 along z, corners at +-x, +-y.
    tip = T[:, 2, 3] + z_dir * gripper.pad_depth / 2
    spread = np.abs(T[:, 2, 0]) * half[0] + np.abs(T[:, 2, 1]) * half[1]
    lowest = tip - spread
    deficit = table_height + clearance + 1e-4 - lowest
    movable = (deficit > 0) & (z_dir < -0.3)
    back = np.where(movable, deficit / np.maximum(-z_dir, 1e-6), 0.0)
    T[:, :3, 3] -= back[:, None] * T[:, :3, 2]
    return T
