"""Where the observed obstacles may be, from one camera view: samples of the occupied space and boxes
that cover them (the planning scene's obstacle geoms, ``robot/collision.py``).

Given where the camera was (``camera_position``, from its extrinsics):
the seen surface, the far side behind its steep parts along the camera's rays,
and the support column under it where the camera did not see through
(``obstacle_samples``), one box per vertical run of occupied ``voxel`` cells
(``occupancy_boxes``). Without the camera: one column per ``voxel`` x
``voxel`` cell from the table up to the highest point seen there
(``voxel_columns``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import cKDTree

Array = NDArray[np.float64]

# How much of the space behind a seen steep surface counts as the object's unseen far side. 6 cm
# walled off the gaps between packed objects (clutter_packed, Panda, 100 rounds: 20 approach / pre-grasp
# collision refusals and 89.7 % success, against 10 and 91.6 % with plain columns); 3 cm: 12, 91.7 %.
SHADOW_DEPTH = 0.03


def voxel_columns(points: Array, table_height: float, voxel: float, min_points: int = 2,
                  pad: float = 0.003) -> list[tuple[Array, Array]]:
    """(centre, half_extents) of one box per occupied xy cell, from the table to the highest point in it.

    Each box is shrunk to the xy extent of the points in its cell (grown by
    ``pad`` for the gaps between samples), so neighbouring objects are not
    inflated by up to a cell: fingers must fit into centimetre gaps in clutter.
    """
    P = np.asarray(points, dtype=float).reshape(-1, 3)
    P = P[np.isfinite(P).all(axis=1) & (P[:, 2] > table_height + 0.004)]
    if len(P) == 0:
        return []
    cells = np.floor(P[:, :2] / voxel).astype(np.int64)
    keys, inverse, counts = np.unique(cells, axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.ravel()
    top = np.full(len(keys), -np.inf)
    lo = np.full((len(keys), 2), np.inf)
    hi = np.full((len(keys), 2), -np.inf)
    np.maximum.at(top, inverse, P[:, 2])
    np.minimum.at(lo, inverse, P[:, :2])
    np.maximum.at(hi, inverse, P[:, :2])
    cell_lo = keys * voxel
    lo = np.maximum(lo - pad, cell_lo)  # never beyond the cell: neighbours cover their own points
    hi = np.minimum(hi + pad, cell_lo + voxel)
    boxes = []
    for k in np.nonzero(counts >= min_points)[0]:  # fewer = a stray depth pixel, not an object
        h = max(top[k] - table_height, 0.005) / 2
        c_xy, h_xy = (lo[k] + hi[k]) / 2, np.maximum((hi[k] - lo[k]) / 2, 1e-3)
        boxes.append((np.array([c_xy[0], c_xy[1], table_height + h]), np.array([h_xy[0], h_xy[1], h])))
    return boxes


def _flat_keys(cells: NDArray[np.int64]) -> NDArray[np.int64]:
    """One int64 per row of small integer cell indices (21 bits an axis), so that sorting and
    ``np.unique`` run on a flat array (several times faster than row-wise)."""
    c = cells - cells.min(axis=0)
    key = np.zeros(len(c), dtype=np.int64)
    for k in range(c.shape[1]):
        key = (key << 21) | c[:, k]
    return key


def _one_per_cell(points: Array, size: float) -> Array:
    """The first of the points in each ``size`` cube (their shadows or columns coincide within it)."""
    _, first = np.unique(_flat_keys(np.floor(points / size).astype(np.int64)), return_index=True)
    return points[first]


def _along(starts: Array, directions: Array, lengths: Array, step: float) -> Array:
    """Samples every ``step`` along each ray from ``starts`` (not the start itself), the last at its
    ``lengths`` end."""
    n = np.floor(lengths / step).astype(np.int64) + 1
    ray = np.repeat(np.arange(len(starts)), n)
    k = np.arange(len(ray)) - np.repeat(np.cumsum(n) - n, n) + 1  # 1, 2, ..., n along each ray
    s = np.minimum(k * step, lengths[ray])
    return starts[ray] + s[:, None] * directions[ray]


def steep_surface(query: Array, points: Array, max_up: float = 0.7, k: int = 12,
                  view: Array | None = None, min_facing: float = 0.5) -> NDArray[np.bool_]:
    """Whether the surface the ``points`` sample is steep at each query point (its normal, from the
    ``k`` nearest points, is within acos(``max_up``) of horizontal): a wall or side, not a top.
    ``view``: the unit rays from the camera to the queries; then the surface must also face the
    camera within acos(``min_facing``) (a side seen at a grazing angle, near an object's outline,
    says little about how deep the object is behind it)."""
    if len(query) == 0 or len(points) < 3:
        return np.zeros(len(query), dtype=bool)
    _, idx = cKDTree(points).query(query, k=min(k, len(points)))
    nb = points[idx]  # (Q, k, 3)
    nb = nb - nb.mean(axis=1, keepdims=True)
    _, vecs = np.linalg.eigh(np.einsum("qki,qkj->qij", nb, nb))
    normal = vecs[:, :, 0]  # the smallest-variance direction
    steep = np.abs(normal[:, 2]) < max_up
    if view is not None:
        steep &= np.abs(np.einsum("qi,qi->q", normal, view)) > min_facing
    return steep


def shadow_samples(points: Array, camera_position: ArrayLike, table_height: float, step: float = 0.005,
                   spacing: float = 0.01, max_length: float = 1.0, steep_only: bool = False) -> Array:
    """The seen points plus samples of the space they hide: each point's camera ray continued past it,
    every ``step`` metres, for ``max_length`` or until it meets the table.

    What the camera saw at a pixel is the first surface along its ray: the space
    between the camera and that surface is known to be free, the space behind it
    is not known (the object's own far side, or whatever stands in its shadow).
    Points closer than ``spacing`` to each other cast one ray (their shadows
    coincide to within the spacing). ``steep_only``: only points on steep
    surfaces facing the camera cast one (a side facing the camera has the object
    behind it; a top has it below, which the support columns cover).
    """
    P = np.asarray(points, dtype=float).reshape(-1, 3)
    if len(P) == 0:
        return P
    c = np.asarray(camera_position, dtype=float).reshape(3)
    Q = _one_per_cell(P, spacing)
    u = Q - c
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    if steep_only:
        # Normals from the points thinned to 4 mm (enough for a plane fit over ~1 cm, a quarter of the cost).
        steep = steep_surface(Q, _one_per_cell(P, 0.004), k=8, view=u)
        Q, u = Q[steep], u[steep]
    length = np.full(len(Q), float(max_length))
    down = u[:, 2] < -1e-6
    length[down] = np.clip((Q[down, 2] - table_height) / -u[down, 2], 0.0, max_length)
    return np.vstack([P, _along(Q, u, length, step)])


def _view_frame(directions: Array) -> Array:
    """Rows: an orthonormal frame whose third axis is the mean of the given unit directions."""
    z = directions.mean(axis=0)
    z /= np.linalg.norm(z)
    x = np.cross(z, [0.0, 0.0, 1.0]) if abs(z[2]) < 0.99 else np.cross(z, [1.0, 0.0, 0.0])
    x /= np.linalg.norm(x)
    return np.stack([x, np.cross(z, x), z])


def hidden_from_camera(queries: Array, seen: Array, camera_position: ArrayLike, angle: float = 0.004,
                       tolerance: float = 0.01) -> NDArray[np.bool_]:
    """Which query points lie behind a seen point along the camera's view (their space is unknown),
    as a depth buffer of the seen points: bins of ``angle`` rad, the nearest range in each. A query in
    a bin with nothing seen (the camera saw the table there) or in front of what was seen is known free."""
    Qs, P = np.asarray(queries, float).reshape(-1, 3), np.asarray(seen, float).reshape(-1, 3)
    if len(Qs) == 0 or len(P) == 0:
        return np.zeros(len(Qs), dtype=bool)
    c = np.asarray(camera_position, float).reshape(3)
    dp = P - c
    rp = np.linalg.norm(dp, axis=1)
    R = _view_frame(dp / rp[:, None])

    def bins_and_range(D: Array) -> tuple[NDArray[np.int64], Array]:
        local = D @ R.T
        depth = np.maximum(local[:, 2], 1e-6)
        ij = np.floor(local[:, :2] / depth[:, None] / angle).astype(np.int64)
        return ij, np.linalg.norm(D, axis=1)

    ij_p, _ = bins_and_range(dp)
    ij_q, rq = bins_and_range(Qs - c)
    lo = np.minimum(ij_p.min(axis=0), ij_q.min(axis=0))
    span = np.maximum(ij_p.max(axis=0), ij_q.max(axis=0)) - lo + 1
    key_p = (ij_p[:, 0] - lo[0]) * span[1] + (ij_p[:, 1] - lo[1])
    key_q = (ij_q[:, 0] - lo[0]) * span[1] + (ij_q[:, 1] - lo[1])
    order = np.argsort(key_p, kind="stable")
    key_p, rp = key_p[order], rp[order]
    starts = np.flatnonzero(np.r_[True, key_p[1:] != key_p[:-1]])
    bins, nearest = key_p[starts], np.minimum.reduceat(rp, starts)
    at = np.clip(np.searchsorted(bins, key_q), 0, len(bins) - 1)
    return (bins[at] == key_q) & (rq > nearest[at] + tolerance)


def column_samples(points: Array, table_height: float, step: float = 0.005, spacing: float = 0.01) -> Array:
    """Samples straight down from each point to the table (points closer than ``spacing`` share one line)."""
    P = np.asarray(points, dtype=float).reshape(-1, 3)
    if len(P) == 0:
        return P
    Q = _one_per_cell(P, spacing)
    down = np.tile([0.0, 0.0, -1.0], (len(Q), 1))
    return _along(Q, down, np.maximum(Q[:, 2] - table_height, 0.0), step)


def obstacle_samples(obstacle_points: Array, seen_points: Array, camera_position: ArrayLike, table_height: float,
                     shadow_depth: float = SHADOW_DEPTH) -> Array:
    """Samples of the space the obstacles may fill, from one view.

    * the seen surface itself;
    * behind each steep surface (a side facing the camera), ``shadow_depth`` of its
      shadow along the camera's rays: the object's far side, which the camera cannot
      see and columns leave out (an arm reaching from the robot's side met the back of
      a can whose front was seen). Only so deep: the shadow as a whole is unknown, but
      all of it as an obstacle would wall off every object standing behind another
      (a target behind an occluder is in its shadow) and the gaps fingers use in a pile;
    * under each seen point, the column down to the table (objects stand on
      something), except where the camera saw through it: under an overhang facing the
      camera, the rays that reached the table passed there.

    ``seen_points``: everything the camera saw, the target too (it hides things as well).
    """
    below = column_samples(obstacle_points, table_height)
    return np.vstack([
        shadow_samples(obstacle_points, camera_position, table_height, max_length=shadow_depth, steep_only=True),
        below[hidden_from_camera(below, seen_points, camera_position)],
    ])


def occupancy_boxes(samples: Array, table_height: float, voxel: float, z_voxel: float = 0.01,
                    pad: float = 0.003) -> list[tuple[Array, Array]]:
    """(centre, half_extents) boxes covering the occupied space given as samples: one box per vertical run
    of occupied ``voxel`` x ``voxel`` x ``z_voxel`` cells, shrunk to the samples' extent in the run (grown
    by ``pad``; never beyond the cell in x and y), so a seen surface stays where it was seen."""
    S = np.asarray(samples, dtype=float).reshape(-1, 3)
    S = S[np.isfinite(S).all(axis=1) & (S[:, 2] >= table_height)]
    if len(S) == 0:
        return []
    ij = np.floor(S[:, :2] / voxel).astype(np.int64)
    kz = np.floor((S[:, 2] - table_height) / z_voxel).astype(np.int64)
    key = _flat_keys(np.column_stack([ij, kz]))  # sorted keys order cells by (i, j, k)
    order = np.argsort(key, kind="stable")
    key, S, ij, kz = key[order], S[order], ij[order], kz[order]
    first = np.flatnonzero(np.r_[True, key[1:] != key[:-1]])  # first sample of each occupied cell
    # A new run starts where the column (i, j) changes or the cell above the last one is empty.
    cij, ck = ij[first], kz[first]
    new_run = np.r_[True, np.any(cij[1:] != cij[:-1], axis=1) | (ck[1:] != ck[:-1] + 1)]
    starts = first[new_run]
    lo = np.minimum.reduceat(S, starts, axis=0)
    hi = np.maximum.reduceat(S, starts, axis=0)
    cell_lo = ij[starts] * voxel
    lo[:, :2] = np.maximum(lo[:, :2] - pad, cell_lo)
    hi[:, :2] = np.minimum(hi[:, :2] + pad, cell_lo + voxel)
    lo[:, 2] = np.maximum(lo[:, 2] - pad, table_height)
    hi[:, 2] += pad
    half = np.maximum((hi - lo) / 2, 1e-3)
    return list(zip((lo + hi) / 2, half))


def stray_filter(points: Array, table_height: float, voxel: float, min_points: int = 2) -> Array:
    """The points above the table (by 4 mm: its own noise) in ``voxel`` x ``voxel`` cells holding at least
    ``min_points`` of them: fewer is a stray depth pixel, not an object (as ``voxel_columns`` rules)."""
    P = np.asarray(points, dtype=float).reshape(-1, 3)
    P = P[np.isfinite(P).all(axis=1) & (P[:, 2] > table_height + 0.004)]
    if len(P) == 0:
        return P
    _, inverse, counts = np.unique(_flat_keys(np.floor(P[:, :2] / voxel).astype(np.int64)), return_inverse=True,
                                   return_counts=True)
    return P[counts[inverse] >= min_points]
