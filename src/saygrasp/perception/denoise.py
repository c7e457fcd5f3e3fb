"""Edge-preserving depth smoothing for real cameras' noisy depth (what RealSense's spatial filter does).

Shape cues (normal tilts, heights, footprints, registration) come from
neighbouring pixels' depths; at a few millimetres of noise and ~1.5 mm between
pixels the raw normals are random and outline points scatter by a centimetre.
Most pixels take the box mean of the valid pixels in their window, which cuts
the noise by about the square root of the pixels averaged. Where that mean
differs from the pixel's own depth by more than a few noise stds the window
straddles a depth edge: those pixels (a few per cent) average only the
neighbours within the same few stds of their own depth, so objects do not bleed
into each other or into the table.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.ndimage import uniform_filter

# Below this (std at 1 m) depth is clean enough to use as it is: exact simulated depth measures ~0.
NOISY_AT_1M = 0.0005


def smooth_depth(depth: NDArray[np.floating], noise_at_1m: float, window: int = 7,
                 edge_stds: float = 3.0) -> NDArray[np.float32]:
    """``depth`` (NaN = no reading) averaged over ``window`` x ``window`` valid pixels, edge-aware."""
    z = np.asarray(depth, dtype=np.float64)
    h, w = z.shape
    valid = np.isfinite(z)
    filled = np.where(valid, z, 0.0)
    count = uniform_filter(valid.astype(np.float64), size=window, mode="constant")
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = uniform_filter(filled, size=window, mode="constant") / count
    tol = edge_stds * noise_at_1m * np.square(filled)
    out = np.where(np.abs(mean - filled) <= tol, mean, z)
    # Edge pixels: the mean of the same-side neighbours only (a bilateral filter, on these pixels alone).
    ei, ej = np.nonzero(valid & ~(np.abs(mean - filled) <= tol))
    if len(ei):
        r = window // 2
        dy, dx = np.mgrid[-r : r + 1, -r : r + 1]
        ni = np.clip(ei[:, None] + dy.ravel(), 0, h - 1)
        nj = np.clip(ej[:, None] + dx.ravel(), 0, w - 1)
        nb = z[ni, nj]  # (edges, window^2), NaN where invalid
        with np.errstate(invalid="ignore"):
            same = np.abs(nb - z[ei, ej][:, None]) <= tol[ei, ej][:, None]
        out[ei, ej] = np.where(same, nb, 0.0).sum(axis=1) / np.maximum(same.sum(axis=1), 1)
    return np.where(valid, out, np.nan).astype(np.float32)
