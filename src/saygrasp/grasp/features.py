"""The input of the learned grasp-quality model (``learned.py``), GQCNN-like: what the camera saw
around a grasp, in the grasp's own frame.

The observed points (the object's and its neighbours') in the TCP frame (z approach, y closing
axis) are binned on a ``CELLS`` x ``CELLS`` grid over x (across the fingers) and y (along the
closing axis), for points within ``DEPTH`` of the TCP along the approach. Channels per cell:
occupied, the mean depth along the approach, the nearest depth (what the fingertips meet first;
``1`` where empty). Scalars: opening, TCP height above the table, how much the approach points
down, how level the closing axis is, and the points between the pads.

Everything is relative to the grasp and the table, so translating the whole scene (points, grasp
and table together) leaves the features unchanged.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from saygrasp.grasp.collision import to_tcp_frames

CELLS = 24
HALF_X = 0.045  # m across the fingers (a finger is 20 mm wide)
HALF_Y = 0.06  # m along the closing axis (the Panda opens 80 mm)
DEPTH = 0.06  # m along the approach, either side of the TCP
CHANNELS = 3
N_SCALARS = 5
MAX_OPENING = 0.08
PAD_HALF = (0.010, 0.009)  # half finger width, half pad depth (Panda hand)


def grasp_features(T_world_tcp: NDArray[np.float64], opening: NDArray[np.float64], points_world: NDArray[np.float64],
                   table_height: float) -> tuple[NDArray[np.float32], NDArray[np.float32]]:
    """(G, CHANNELS, CELLS, CELLS) grids and (G, N_SCALARS) scalars for G grasps (see the module doc)."""
    T = np.asarray(T_world_tcp, dtype=float).reshape(-1, 4, 4)
    opening = np.asarray(opening, dtype=float).reshape(-1)
    G = len(T)
    grid = np.zeros((G, CHANNELS, CELLS, CELLS), dtype=np.float32)
    grid[:, 2] = 1.0
    pts = np.asarray(points_world, dtype=float).reshape(-1, 3)
    between = np.zeros(G, dtype=np.float32)
    if G and len(pts):
        X, Y, Z = to_tcp_frames(T, pts)
        keep = (np.abs(X) < HALF_X) & (np.abs(Y) < HALF_Y) & (np.abs(Z) < DEPTH)
        g, p = np.nonzero(keep)
        ix = np.clip(((X[g, p] + HALF_X) / (2 * HALF_X) * CELLS).astype(np.int64), 0, CELLS - 1)
        iy = np.clip(((Y[g, p] + HALF_Y) / (2 * HALF_Y) * CELLS).astype(np.int64), 0, CELLS - 1)
        z = Z[g, p] / DEPTH
        flat = (g * CELLS + ix) * CELLS + iy
        size = G * CELLS * CELLS
        count = np.bincount(flat, minlength=size).astype(np.float32)
        zsum = np.bincount(flat, weights=z, minlength=size).astype(np.float32)
        nearest = np.ones(size, dtype=np.float32)
        np.minimum.at(nearest, flat, z.astype(np.float32))
        occupied = count > 0
        grid[:, 0] = occupied.reshape(G, CELLS, CELLS)
        grid[:, 1] = np.where(occupied, zsum / np.maximum(count, 1), 0.0).reshape(G, CELLS, CELLS)
        grid[:, 2] = nearest.reshape(G, CELLS, CELLS)
        inside = (np.abs(X) <= PAD_HALF[0]) & (np.abs(Y) <= opening[:, None] / 2) & (np.abs(Z) <= PAD_HALF[1])
        between = inside.sum(axis=1).astype(np.float32)
    scalars = np.column_stack([
        opening / MAX_OPENING,
        (T[:, 2, 3] - table_height) / 0.1,
        -T[:, 2, 2],  # 1: straight down
        np.abs(T[:, 2, 1]),  # 0: the fingers close level
        np.log1p(between) / 4.0,
    ]).astype(np.float32)
    return grid, scalars
