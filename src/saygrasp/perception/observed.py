"""What one proposal looks like to the matcher (``describe``): its height, footprint, principal
extents and normal-tilt histogram, and a sample of its pixels' colours with the eq. 5 region
weights (interior pixels count more than the outline, which mixes in shadow and neighbours)."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage

from saygrasp.perception.bbox import min_area_rect
from saygrasp.perception.colour import SIGMA_LAB, distances
from saygrasp.perception.result import Proposal
from saygrasp.perception.shape import shape_features
from saygrasp.perception.templates import N_TILT_BINS, smooth_tilt_hist, tilt_bins


@dataclass(frozen=True)
class Observed:
    """Shape and colour summary of one proposal."""

    top: float
    bottom: float  # lowest observed point above the table (> 0 when resting on something or cut off)
    footprint: NDArray[np.float64]  # (2,) long, short
    lab: NDArray[np.float64]  # (n, 3) sampled pixels
    weights: NDArray[np.float64]  # (n,) eq. 5 region weights
    volume_proxy: float
    colour_sim: NDArray[np.float64]  # (n, C) similarity of each sampled pixel to each named colour
    name_prob: NDArray[np.float64]  # (n, C) soft colour-name assignment of each sampled pixel
    tilt_hist: NDArray[np.float64]  # (N_TILT_BINS,) observed pixel share per normal-tilt bin, smoothed like the templates'
    extents3: NDArray[np.float64]  # (3,) sorted extents of the points along their principal axes
    elevation: float  # of the camera above the table as seen from the proposal, radians
    pixels: int = 0  # the proposal's pixel count
    shape: NDArray[np.float64] | None = None  # perception.shape.shape_features: what it looks like without a model


def describe(p: Proposal, rng: np.random.Generator, max_pixels: int, camera_world: NDArray, table_normal: NDArray) -> Observed:
    """The shape and colour summary of ``p`` (at most ``max_pixels`` sampled pixels, drawn from ``rng``)."""
    # Shape statistics from a subsample: percentiles of a few hundred points are as good and far cheaper.
    sub = rng.choice(len(p.heights), size=min(600, len(p.heights)), replace=False)
    h = p.heights[sub]
    hs = np.sort(h)
    top = float(hs[int(0.98 * (len(hs) - 1))])
    bottom = float(hs[int(0.02 * (len(hs) - 1))])
    _, half, _ = min_area_rect(p.points_world[:, :2])
    fp = np.sort(2 * half)[::-1]
    # Region weights: pixels well inside the mask count fully, the outline less.
    rows, cols = np.flatnonzero(p.mask.any(axis=1)), np.flatnonzero(p.mask.any(axis=0))
    r0, r1, c0, c1 = rows[0], rows[-1] + 1, cols[0], cols[-1] + 1
    ii, jj = np.nonzero(p.mask[r0:r1, c0:c1])
    ii, jj = ii + r0, jj + c0
    crop = np.pad(p.mask[r0:r1, c0:c1], 1)
    dist = ndimage.distance_transform_edt(crop)[1:-1, 1:-1]
    w_img = np.clip(dist / 3.0, 0.2, 1.0)
    # Proposal pixels are stored in row-major mask order, the same order as p.lab.
    w = w_img[ii - r0, jj - c0]
    if len(w) > max_pixels:
        sel = rng.choice(len(w), max_pixels, replace=False)
    else:
        sel = np.arange(len(w))
    # Normal tilts of interior pixels (outline normals straddle depth jumps).
    inner = w >= 0.99
    nz = (p.normals_world[inner] if inner.sum() > 20 else p.normals_world) @ table_normal
    hist = np.bincount(tilt_bins(nz), minlength=N_TILT_BINS).astype(float)
    hist = smooth_tilt_hist(hist / max(hist.sum(), 1.0))
    ray = p.centroid_world - camera_world
    elev = float(np.arcsin(np.clip(-(ray @ table_normal) / np.linalg.norm(ray), 0.0, 1.0)))
    lab = p.lab[sel]
    d = distances(lab)
    logits = -0.5 * (d / SIGMA_LAB) ** 2
    sim = np.exp(logits)
    prob = np.exp(logits - logits.max(axis=1, keepdims=True))
    prob /= prob.sum(axis=1, keepdims=True)
    X = p.points_world[sub] - p.points_world[sub].mean(axis=0)
    _, vecs = np.linalg.eigh(X.T @ X)
    proj = np.sort(X @ vecs, axis=0)
    lo, hi = int(0.01 * (len(proj) - 1)), int(0.99 * (len(proj) - 1))
    ext3 = np.sort(proj[hi] - proj[lo])[::-1]
    obs = Observed(top, bottom, fp, lab, w[sel], float(top * fp[0] * fp[1]), sim, prob, hist, ext3, elev, p.n_pixels)
    # Its own generator: describing the shape must not move the decision's draws.
    return replace(obs, shape=shape_features(p, obs, np.random.default_rng(p.n_pixels)))
