"""Rim and wall pinches: one finger each side of a thin wall, at the wall's free edge.

A mug, cup or bowl is often wider than the stroke across its body, and a mug
lying on its side is 78 mm across against the Franka Hand's 80 mm. Its wall is
4 mm thick: pinched at the rim (one finger inside, one outside) it fits any
hand. The antipodal sampler (``antipodal.py``) finds pairs across walls, but it
places the TCP where the pair happens to be (often deep inside, where the
finger cannot get) and tries only a few approach directions. Here each thin
pair (width <= ``max_wall``) gets approach directions all around its closing
axis, and for each the TCP slides back along the wall, toward the palm, until
the pads sit just inside the wall's edge: the fingers then only go as deep as
the pads need. A handle's cross-section (11-17 mm) is a thin pair too.
Whether a candidate is reachable without hitting the object, the table or a
neighbour is left to ``collision.check_candidates``, as for every family.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from saygrasp.grasp.antipodal import antipodal_pairs
from saygrasp.grasp.candidates import _frames
from saygrasp.core.gripper import GripperGeometry


def rim_candidates(
    points: NDArray,
    normals: NDArray,
    gripper: GripperGeometry,
    friction: float,
    rng: np.random.Generator,
    max_wall: float = 0.018,
    max_pairs: int = 40,
    n_sources: int = 200,
    n_rolls: int = 16,
    tilts: tuple[int, ...] = (-2, -1, 1, 2),
    edge_inset: float = 0.002,
    slab_margin: float = 0.002,
    min_run: float = 0.01,
) -> tuple[NDArray, NDArray]:
    """TCP poses pinching thin walls at their edge: (C, 4, 4) and kinds ("rim").

    ``points`` / ``normals``: posed mesh samples (world). For every thin pair
    (p, q) with centre c and closing axis y, and each of ``n_rolls`` directions a
    perpendicular to y: the wall near the pair is the samples within its slab
    (|(s - c).y| <= w/2 + slab_margin) under the finger's width (|(s - c).x| <=
    finger_width/2 + slab_margin); ``edge`` = how far it goes on along -a. The
    TCP slides from c along -a to half a pad + ``edge_inset`` short of that edge
    and approaches along a. Along the directions where the wall runs farthest
    (local maxima of ``edge`` over the directions, at least ``min_run``: a
    cylinder's straight line to its mouth, a bowl's flank up to its rim) the
    slide stays on a curved wall, so the approaches tilted from there by
    ``tilts`` roll steps (22.5° each) come over the same edge point: a mug
    lying on its side is pinched at its mouth from 22-45° above, where a level
    approach would put the wrist into the table. Each TCP is then re-centred on
    the wall (``_onto_wall``).
    """
    p, q, _ = antipodal_pairs(points, normals, max_wall, friction, rng, max_pairs, n_sources=n_sources)
    if len(p) == 0:
        return np.zeros((0, 4, 4)), np.zeros(0, dtype=object)
    y = q - p
    w = np.linalg.norm(y, axis=1)
    y /= w[:, None]
    c = (p + q) / 2
    # A basis (u, v) of the plane perpendicular to each closing axis.
    helper = np.where(np.abs(y[:, 2:3]) < 0.9, np.array([[0.0, 0.0, 1.0]]), np.array([[1.0, 0.0, 0.0]]))
    u = np.cross(y, helper)
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    v = np.cross(y, u)
    theta = np.arange(n_rolls) * (2 * np.pi / n_rolls)
    half_fw = gripper.finger_width / 2 + slab_margin
    reach = 0.15  # m: how far along the wall its edge is looked for (a lying mug's whole length)
    centres, approaches, closings = [], [], []
    for i in range(len(c)):
        rel = points - c[i]
        rel = rel[np.abs(rel @ y[i]) <= w[i] / 2 + slab_margin]
        a = np.cos(theta)[:, None] * u[i] + np.sin(theta)[:, None] * v[i]  # (K, 3) directions around y
        x = np.cross(y[i], a)  # finger-width axis of each
        back = -(rel @ a.T)  # (S, K) distance toward the palm
        wall = (np.abs(rel @ x.T) <= half_fw) & (back >= 0) & (back <= reach)
        edge = np.where(wall, back, 0.0).max(axis=0)  # how far the wall goes on toward the palm
        # Signed: a pair nearer the edge than half a pad moves in, so the whole pad is on the wall.
        tcp = c[i] - (edge - gripper.pad_depth / 2 - edge_inset)[:, None] * a  # (K, 3)
        run = (edge >= np.roll(edge, 1)) & (edge >= np.roll(edge, -1)) & (edge >= min_run)
        k_slide = np.concatenate([np.arange(n_rolls)] + [np.nonzero(run)[0]] * len(tilts))
        k_appr = np.concatenate([np.arange(n_rolls)] + [(np.nonzero(run)[0] + t) % n_rolls for t in tilts])
        ok = a[k_appr, 2] <= 0.4  # none from below (checked again once the axis is re-measured)
        centres.append(tcp[k_slide[ok]])
        approaches.append(a[k_appr[ok]])
        closings.append(np.tile(y[i], (int(ok.sum()), 1)))
    centres, a, yy = np.concatenate(centres), np.concatenate(approaches), np.concatenate(closings)
    centres, yy = _onto_wall(points, normals, centres, yy, max_wall)
    # Keep the approach perpendicular to the (re-measured) closing axis.
    a = a - (a * yy).sum(axis=1, keepdims=True) * yy
    a /= np.maximum(np.linalg.norm(a, axis=1, keepdims=True), 1e-9)
    keep = a[:, 2] <= 0.25
    T = _frames(a[keep], yy[keep], centres[keep])
    return T, np.full(len(T), "rim", dtype=object)


def _onto_wall(points: NDArray, normals: NDArray, centres: NDArray, y: NDArray, max_wall: float,
               k: int = 12) -> tuple[NDArray, NDArray]:
    """Re-centre moved pinch points on the wall: the slide runs along the wall's tangent plane at
    the pair, and a curved wall (a lying mug's side) leaves that plane. The wall's normal there is
    the mean of the nearby sample normals (both faces, turned to agree with ``y``); the centre is
    midway between its two faces along that normal."""
    dist, idx = cKDTree(points).query(centres, k=k, distance_upper_bound=max_wall)
    found = np.isfinite(dist)
    idx = np.where(found, idx, 0)
    n = normals[idx]  # (C, k, 3)
    ny = (n * y[:, None, :]).sum(axis=2)
    # Only the wall's two faces: the edge's own face and anything across it would tilt the normal.
    found &= np.abs(ny) >= np.cos(np.deg2rad(45.0))
    sign = np.sign(ny)[..., None]
    m = (np.where(found[..., None], n * sign, 0.0)).sum(axis=1)
    norm = np.linalg.norm(m, axis=1, keepdims=True)
    ok = (found.sum(axis=1) >= 3) & (norm[:, 0] > 1e-6)
    y_new = np.where(ok[:, None], m / np.maximum(norm, 1e-9), y)
    rel = ((points[idx] - centres[:, None, :]) * y_new[:, None, :]).sum(axis=2)  # (C, k) along the normal
    hi = np.where(found, rel, 0.0).max(axis=1, initial=-1.0, where=found)
    lo = np.where(found, rel, 0.0).min(axis=1, initial=1.0, where=found)
    mid = np.where(ok & (hi > lo), (hi + lo) / 2, 0.0)
    return centres + mid[:, None] * y_new, y_new
