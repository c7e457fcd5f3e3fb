"""Antipodal point pairs on the posed mesh: grasps for shapes the box misses.

A pair (p, q) of surface points is antipodal when the line between them lies
inside both friction cones: the squeeze at p, along u = (q - p)/|q - p|, is
within atan(mu) of p's inward normal, and the squeeze at q (along -u) within
atan(mu) of q's. Such pairs exist on a mug's rim and handle, across a can lying
down, on a toy's body between its legs - places where the box centre holds
nothing. All source points are paired at once (M x N arrays, no ray casting).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from saygrasp.grasp.candidates import _frames

GRAVITY = np.array([0.0, 0.0, -1.0])


def sample_surface(
    vertices: NDArray, faces: NDArray, count: int, rng: np.random.Generator
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``count`` area-weighted points on a triangle mesh and their face normals (outward)."""
    tri = vertices[faces]  # (F, 3, 3)
    cross = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    area = np.linalg.norm(cross, axis=1)
    keep = area > 1e-12
    tri, cross, area = tri[keep], cross[keep], area[keep]
    idx = rng.choice(len(tri), size=count, p=area / area.sum())
    r1, r2 = rng.random(count), rng.random(count)
    flip = r1 + r2 > 1.0
    r1, r2 = np.where(flip, 1 - r1, r1), np.where(flip, 1 - r2, r2)
    t = tri[idx]
    points = t[:, 0] + r1[:, None] * (t[:, 1] - t[:, 0]) + r2[:, None] * (t[:, 2] - t[:, 0])
    normals = cross[idx] / area[idx, None]
    return points, normals


def antipodal_pairs(
    points: NDArray,
    normals: NDArray,
    max_width: float,
    friction: float,
    rng: np.random.Generator,
    max_pairs: int,
    min_width: float = 0.004,
    n_sources: int = 200,
    local_radius: float = 0.006,
    n_partners: int = 800,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Antipodal contact pairs (p, q) and their quality in [0, 1].

    Random sample pairs are almost never antipodal on thin parts (across a 4 mm
    mug wall the partner must lie within ~2 mm of the normal line), so each
    source point p squeezes along its inward normal u = -n_p, and the exit point
    q is where that line crosses the local tangent plane of a sample q_j whose
    outward normal lies within the friction cone around u, within
    ``local_radius`` of q_j; the nearest such exit is taken. The
    squeeze at p is along its normal; the one at q is within atan(mu).
    ``collision.check_candidates`` then confirms contact on the real points.
    """
    M = min(n_sources, len(points))
    src = rng.choice(len(points), size=M, replace=False)
    p, u = points[src], -normals[src]  # (M, 3)
    if len(points) > n_partners:
        # Fewer partners keep the M x N step cheap; widen the tangent-plane radius to match.
        keep = rng.choice(len(points), size=n_partners, replace=False)
        local_radius *= np.sqrt(len(points) / n_partners)
        points, normals = points[keep], normals[keep]
    cos_cone = np.cos(np.arctan(friction))
    NT = np.ascontiguousarray(normals.T)
    align = u @ NT  # (M, N): n_j . u
    # Only the (few) pairs whose far normal is inside the cone are worth the rest of the arithmetic.
    ii, jj = np.nonzero(align >= cos_cone)
    a = align[ii, jj]
    q, nq, pi, ui = points[jj], normals[jj], p[ii], u[ii]
    t = ((q - pi) * nq).sum(axis=1) / a  # distance along u from p_i to sample j's tangent plane
    exit_point = pi + t[:, None] * ui
    close = ((exit_point - q) ** 2).sum(axis=1) <= local_radius**2
    ok = close & (t >= min_width) & (t <= max_width)
    ii, t, a = ii[ok], t[ok], a[ok]
    if len(ii) == 0:
        return np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0)
    # Per source, the nearest exit (the far side of a wall, not the wall beyond it).
    order = np.lexsort((t, ii))
    ii, t, a = ii[order], t[order], a[order]
    first = np.r_[True, ii[1:] != ii[:-1]]
    ii, t_best, a_best = ii[first], t[first], a[first]
    p, u = p[ii], u[ii]
    quality = (1.0 + a_best) / 2.0
    if len(p) > max_pairs:
        pick = rng.choice(len(p), size=max_pairs, replace=False, p=quality / quality.sum())
        p, u, t_best, quality = p[pick], u[pick], t_best[pick], quality[pick]
    return p, p + t_best[:, None] * u, quality


def antipodal_candidates(
    points: NDArray,
    normals: NDArray,
    max_width: float,
    friction: float,
    rng: np.random.Generator,
    max_pairs: int = 60,
    roll_deg=(0, -30, 30, -60, 60, 90),
    n_sources: int = 150,
    level: bool = False,
    max_tilt: float = np.deg2rad(20.0),
) -> tuple[NDArray, NDArray]:
    """TCP poses centred on antipodal pairs: closing along the pair, approach perpendicular to it,
    starting from gravity projected off the closing axis (as eq. 13-15 does for a') and rolled about it.
    ``level``: instead, the pairs whose axis is within ``max_tilt`` of level (but not level), each closing
    level at the same centre (``level_copies``)."""
    p, q, _ = antipodal_pairs(points, normals, max_width, friction, rng, max_pairs, n_sources=n_sources)
    if len(p) == 0:
        return np.zeros((0, 4, 4)), np.zeros(0, dtype=object)
    y = q - p
    y /= np.linalg.norm(y, axis=1, keepdims=True)
    centres = (p + q) / 2
    if level:
        y, centres = level_copies(y, centres, max_tilt)
    g = GRAVITY - (y @ GRAVITY)[:, None] * y
    gn = np.linalg.norm(g, axis=1)
    # A vertical closing axis has no gravity-like approach: use a horizontal one.
    alt = np.cross(y, np.array([1.0, 0.0, 0.0]))
    g = np.where(gn[:, None] > 1e-3, g, alt)
    z0 = g / np.linalg.norm(g, axis=1, keepdims=True)
    x0 = np.cross(y, z0)
    Ts = []
    for roll in np.deg2rad(roll_deg):
        z = np.cos(roll) * z0 + np.sin(roll) * x0
        keep = z[:, 2] <= 0.25
        if keep.any():
            Ts.append(_frames(z[keep], y[keep], centres[keep]))
    T = np.concatenate(Ts) if Ts else np.zeros((0, 4, 4))
    return T, np.full(len(T), "antipodal", dtype=object)


def level_copies(y: NDArray, centres: NDArray, max_tilt: float) -> tuple[NDArray, NDArray]:
    """For each closing axis within ``max_tilt`` of level (but not level), a level one at the same
    centre. A random pair across a round section (a ring's tube) is tilted by where its source fell;
    from above, the lower finger then reaches below the pair by the tilt times the opening (7 degrees
    and 56 mm: 7 mm, into the table under a 30 mm tube). The checks decide whether the level closing
    still holds (its contacts move to the section's widest line)."""
    tilt = np.abs(y[:, 2])
    near = (tilt > 1e-3) & (tilt < np.sin(max_tilt))
    level = y[near].copy()
    level[:, 2] = 0.0
    return level / np.linalg.norm(level, axis=1, keepdims=True), centres[near]
