"""The table plane, found in the data by RANSAC (never read from a scene file).

The only prior is the camera's extrinsics: the world z axis is up, so the
table is a roughly horizontal plane. Among horizontal planes with enough
support we take the highest one (the floor, if in view, is lower; box tops are
small), then refine it by least squares on its inliers.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.ndimage import uniform_filter
from scipy.spatial import ConvexHull

from saygrasp.core.errors import PerceptionError
from saygrasp.perception.points import _LIN_LUT, CloudImage
from saygrasp.perception.result import TablePlane

MAX_TILT_RAD = np.deg2rad(20.0)
# Residuals beyond this many noise stds are not the table (and lower points not an object).
NOISE_STDS = 3.0
# Approximate CIELAB lightness of an 8-bit "luma" value (weights of sRGB luminance on the encoded values).
_LUMA = np.array([0.2126, 0.7152, 0.0722], dtype=np.float32)
_L_OF_Y = (116.0 * np.cbrt(np.maximum(_LIN_LUT, (6 / 29) ** 3)) - 16.0).astype(np.float32)

OVERHANG_REACH = 0.15  # m past a seen table edge that an object standing on the table may reach

def fit_table(
    cloud: CloudImage,
    rng: np.random.Generator,
    inlier_tol: float = 0.005,
    n_samples: int = 6000,
    n_hypotheses: int = 256,
) -> tuple[TablePlane, NDArray[np.bool_]]:
    """RANSAC the support plane; returns it and the (H, W) mask of its inlier pixels."""
    flat = cloud.points_world.reshape(-1, 3)  # NaN where invalid; no boolean gathers of the whole image
    vidx = np.flatnonzero(cloud.valid.ravel())
    if len(vidx) < 100:
        raise PerceptionError("too few valid depth points to find the table", "point the camera at the table")
    sample = flat[rng.choice(vidx, size=min(n_samples, len(vidx)), replace=False)]
    idx = rng.integers(0, len(sample), size=(n_hypotheses, 3))
    a, b, c = sample[idx[:, 0]], sample[idx[:, 1]], sample[idx[:, 2]]
    n = np.cross(b - a, c - a)
    norm = np.linalg.norm(n, axis=1)
    good = norm > 1e-9
    n = n[good] / norm[good, None]
    n *= np.sign(n[:, 2:3] + 1e-12)  # upward
    a = a[good]
    horizontal = n[:, 2] > np.cos(MAX_TILT_RAD)
    if not horizontal.any():
        raise PerceptionError("no horizontal plane found in the depth data", "check T_world_cam (world z must be up) and that the table is in view")
    n, a = n[horizontal], a[horizontal]
    d = -np.einsum("ij,ij->i", n, a)
    # (hypotheses x samples) inlier counts, in chunks to bound memory.
    counts = np.concatenate(
        [(np.abs(sample @ n[i : i + 64].T + d[i : i + 64]) < inlier_tol).sum(axis=0) for i in range(0, len(n), 64)]
    )
    best = counts.max()
    strong = counts >= 0.35 * best
    # Highest strong plane: its height at the sample centroid.
    centre = sample.mean(axis=0)
    heights = -(n[:, :2] @ centre[:2] + d) / n[:, 2]
    heights[~strong] = -np.inf
    # Among planes at about the same height keep the best supported one.
    top = heights.max()
    near_top = strong & (heights > top - 0.02)
    i = int(np.flatnonzero(near_top)[np.argmax(counts[near_top])])
    normal, offset = n[i], d[i]
    # Least-squares refinement on the inliers of a larger subsample (two passes, tightening);
    # the 3x3 scatter matrix's smallest eigenvector is the normal.
    sub_idx = rng.choice(vidx, size=min(30000, len(vidx)), replace=False)
    sub = flat[sub_idx]
    for tol in (2 * inlier_tol, inlier_tol):
        inl = sub[np.abs(sub @ normal + offset) < tol]
        if len(inl) < 50:
            break
        mu = inl.mean(axis=0)
        X = inl - mu
        _, vecs = np.linalg.eigh(X.T @ X)
        normal = vecs[:, 0] * np.sign(vecs[2, 0])
        offset = -float(normal @ mu)
    noise_at_1m = _noise_at_1m(sub @ normal + offset, cloud.points_cam.reshape(-1, 3)[sub_idx, 2])
    # A real camera's table is a slab a few noise stds thick, thicker far away.
    z = cloud.points_cam[..., 2]
    with np.errstate(invalid="ignore"):
        tol_px = np.maximum(inlier_tol, NOISE_STDS * noise_at_1m * z * z)
        inlier_mask = np.abs(flat @ normal + offset).reshape(cloud.valid.shape) < tol_px
    if inlier_mask.sum() < 100:
        raise PerceptionError("the table plane has too few points", "make sure the table fills a good part of the view")
    hull_src = cloud.points_world[inlier_mask][:, :2]
    if len(hull_src) > 20000:
        hull_src = hull_src[rng.choice(len(hull_src), 20000, replace=False)]
    hull = ConvexHull(hull_src)
    hull_xy = hull_src[hull.vertices]
    cxy = hull_xy.mean(axis=0)
    height = float(-(normal[:2] @ cxy + offset) / normal[2])
    table = TablePlane(normal.astype(float), float(offset), height, hull_xy, float(inlier_mask.sum() / len(vidx)),
                       noise_at_1m=noise_at_1m)
    return table, inlier_mask


def _noise_at_1m(residuals: NDArray[np.float64], depth: NDArray[np.float64]) -> float:
    """Depth-noise std at 1 m from the table's residuals: robust (MAD) fit of |r| = sigma_1m * z^2.

    Only residuals within 2 cm count (the table and the feet of objects on it);
    the median keeps the object points from mattering. Exact depth gives ~0.
    """
    near = np.abs(residuals) < 0.02
    if near.sum() < 200:
        return 0.0
    return float(1.4826 * np.median(np.abs(residuals[near]) / np.square(depth[near])))


def _drop_speckles(mask: NDArray[np.bool_], window: int = 5, min_count: int = 8) -> NDArray[np.bool_]:
    """Remove the noise tail: pixels with fewer than ``min_count`` mask pixels in their window.

    Noisy table pixels that clear the threshold come alone or in twos and threes; a
    real object, even a pen's thin barrel (several pixels wide at table range), fills more.
    """
    counts = uniform_filter(mask.astype(np.float32), size=window, mode="constant") * (window * window)
    return mask & (counts >= min_count - 0.5)


def object_mask(
    cloud: CloudImage,
    table: TablePlane,
    table_inliers: NDArray[np.bool_],
    rgb: NDArray[np.uint8],
    min_height: float = 0.003,
    max_height: float = 0.40,
    hull_margin: float = 0.01,
    chroma_tol: float = 0.045,
    lightness_tol: float = 30.0,
) -> tuple[NDArray[np.bool_], NDArray[np.float64]]:
    """(H, W) mask of points standing on the table, and the (H, W) height map.

    Points must lie above the plane (by more than sensor noise), below
    ``max_height`` (the robot arm hangs higher) and inside the table's hull, or
    up to ``OVERHANG_REACH`` past a seen edge of it (an object slid over the edge).
    Flat things (scissors, a phone lying down) barely rise above the plane, so
    near-plane pixels whose colour differs clearly from the table's own colour
    count as well.
    """
    h = (cloud.points_world.reshape(-1, 3) @ table.normal + table.offset).reshape(cloud.valid.shape)  # NaN where invalid
    # Sensor noise raises table pixels too: an object pixel must clear the table by a few noise stds.
    floor = np.maximum(min_height, NOISE_STDS * table.noise_std(cloud.points_cam[..., 2]))
    with np.errstate(invalid="ignore"):
        raised = ~table_inliers & (h > floor) & (h < max_height)
        # Near-plane band for flat things, widened below the plane as much as the floor rose above it.
        band = (h > -0.002 - (floor - min_height)) & (h <= floor + 0.002)
    ti = np.flatnonzero(table_inliers.ravel())
    ti = ti[:: max(1, len(ti) // 5000)]  # the table's own colour, from a sample of its pixels
    flat_rgb = np.asarray(rgb).reshape(-1, 3)

    def chroma_and_L(idx: NDArray[np.int64]) -> tuple[NDArray, NDArray]:
        c = flat_rgb[idx].astype(np.float32)
        s = c.sum(axis=1, keepdims=True)
        # Lightness from luminance through a lookup table (float32; this runs on most of the image).
        L = _L_OF_Y[np.clip((c @ _LUMA).astype(np.int32), 0, 255)]
        return c / (s + np.float32(0.06 * 255)), L

    ref_c, ref_L = chroma_and_L(ti)
    ref, ref_L = np.median(ref_c, axis=0), float(np.median(ref_L))
    bi = np.flatnonzero(band.ravel())
    cb, Lb = chroma_and_L(bi)
    off = (np.abs(cb - ref).sum(axis=1) > chroma_tol) | (np.abs(Lb - ref_L) > lightness_tol)
    flat = np.zeros(band.size, dtype=bool)
    flat[bi[off]] = True
    flat = flat.reshape(band.shape)
    cand = raised | flat
    if table.noise_at_1m > 1e-4:
        cand = _drop_speckles(cand)
    inside = np.zeros_like(cand)
    P = cloud.points_world[cand]
    on = table.inside_xy(P, margin=hull_margin)
    for edge in table.edges:  # the part of an object that overhangs a seen edge is still the object
        on |= edge.within(P[:, :2]) & (edge.beyond(P[:, :2]) <= OVERHANG_REACH)
    inside[cand] = on
    return inside, h
