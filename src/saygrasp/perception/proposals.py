"""Instance proposals: the SISM role of WSGS eq. 3-4, from geometry and colour.

The default ``GeometricSegmenter`` splits the points standing on the table
into connected regions of the organised image, cutting between neighbouring
pixels where depth jumps (objects at different distances), where the surface
normal folds sharply, or where colour changes (touching objects of different
colours). It is "semantic-guided" as eq. 4 asks: when the command names a
colour, the boundary between pixels of that colour and pixels of other
colours is cut as well, so the named object separates from a touching
neighbour of similar shade.

A learned segmenter (SAM and its kin) plugs in through the ``Segmenter``
protocol: it gets the frame, the on-table mask and the command's hints
(prompt points at colour-matching regions) and returns masks with confidences.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Protocol

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from saygrasp.core.camera import RGBDFrame
from saygrasp.perception.colour import (
    L_WEIGHT,
    NAMES,
    canonical,
    classify_rgb8,
    shading_distance,
)
from saygrasp.perception.points import CloudImage, srgb_to_lab
from saygrasp.perception.result import Proposal
from saygrasp.perception.surfaces import SurfaceOptions, smooth_surfaces


@dataclass(frozen=True)
class SegmentationHints:
    """What the command tells the segmenter (WSGS eq. 4's P_sem): colour words and prompt points."""

    colours: tuple[str, ...] = ()
    prompt_pixels: NDArray[np.int64] = field(default_factory=lambda: np.zeros((0, 2), dtype=np.int64))  # (K, 2) row, col


@dataclass(frozen=True)
class RawMask:
    mask: NDArray[np.bool_]
    confidence: float
    surface: int = -1  # masks sharing an id lie on one smooth surface, cut apart by colour only (surfaces.py)


class Segmenter(Protocol):
    """Anything that proposes instance masks for the on-table pixels."""

    def propose(self, frame: RGBDFrame, cloud: CloudImage, on_table: NDArray[np.bool_], hints: SegmentationHints) -> list[RawMask]: ...


def bbox_slices(mask: NDArray[np.bool_], margin: int) -> tuple[slice, slice]:
    """Row and column slices around a mask's pixels, grown by ``margin`` and clipped to the image."""
    rows = np.flatnonzero(mask.any(axis=1))
    cols = np.flatnonzero(mask.any(axis=0))
    h, w = mask.shape
    return (slice(max(0, rows[0] - margin), min(h, rows[-1] + margin + 1)), slice(max(0, cols[0] - margin), min(w, cols[-1] + margin + 1)))


def pixel_normals(points: NDArray[np.float64]) -> NDArray[np.float64]:
    """(H, W, 3) unit normals from an organised (H, W, 3) world cloud (central differences)."""
    p = points
    dx = np.zeros_like(p)
    dy = np.zeros_like(p)
    dx[:, 1:-1] = p[:, 2:] - p[:, :-2]
    dy[1:-1] = p[2:] - p[:-2]
    n = np.cross(dx, dy)
    norm = np.linalg.norm(n, axis=-1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        n = n / norm
    return n


@dataclass(frozen=True)
class GeometricSegmenter:
    """Connected components with depth, normal and colour edges on the organised image."""

    depth_jump_m: float = 0.006  # neighbours further apart in 3D than this (plus slope allowance) are cut
    chroma_jump: float = 0.035  # intensity-free chromaticity step between neighbours that cuts
    normal_fold_cos: float = -1.0  # disabled: box edges fold by 90 deg and must not split a box
    min_pixels: int = 30

    merge_colour_dist: float = 12.0  # region mean colours closer than this (weighted Lab) are one object
    merge_min_links: int = 6
    # Regions cut only by colour where the surface runs on smoothly are marked as one surface
    # (``RawMask.surface``, join_colours.py): pieces of one multi-coloured object, or two objects.
    surface: SurfaceOptions = field(default_factory=SurfaceOptions)

    def _merge_colour_splits(
        self, labels: NDArray, n_comp: int, lab_fg: NDArray, la: NDArray, lb: NDArray, hint: NDArray,
    ) -> NDArray[np.int64]:
        """Re-join regions that touch without a depth jump and have the same colour overall.

        Pixel-level colour edges are noisy on dark or glossy surfaces (a black mug
        falls apart into body and handle); the region means are not. Cuts made by
        the command's colour hint are kept.
        """
        if len(la) == 0 or n_comp < 2:
            return labels
        ra, rb = labels[la], labels[lb]
        diff = (ra != rb) & ~hint
        if not diff.any():
            return labels
        counts = np.bincount(labels, minlength=n_comp).astype(float)
        mean = np.stack([np.bincount(labels, weights=lab_fg[:, k], minlength=n_comp) for k in range(3)], axis=1) / np.maximum(counts, 1)[:, None]
        lo, hi = np.minimum(ra[diff], rb[diff]), np.maximum(ra[diff], rb[diff])
        key = lo * n_comp + hi
        uniq, cnt = np.unique(key, return_counts=True)
        pairs = []
        for k, c in zip(uniq, cnt):
            a, b = divmod(int(k), n_comp)
            d = mean[a] - mean[b]
            d[0] *= L_WEIGHT
            if c >= self.merge_min_links and np.linalg.norm(d) < self.merge_colour_dist:
                pairs.append((a, b))
        if not pairs:
            return labels
        return _union_find_relabel(n_comp, pairs)[labels]

    def propose(self, frame: RGBDFrame, cloud: CloudImage, on_table: NDArray[np.bool_], hints: SegmentationHints) -> list[RawMask]:
        H, W = on_table.shape
        n_fg = int(on_table.sum())
        if n_fg == 0:
            return []
        # Work on the crop around the on-table pixels only (objects fill a small part of a view).
        crop = bbox_slices(on_table, 2)
        full_on = on_table
        on_table = on_table[crop]
        h, w = on_table.shape
        idx = np.full((h, w), -1, dtype=np.int64)
        idx[on_table] = np.arange(n_fg)
        pts = cloud.points_world[crop]
        lab = cloud.lab(crop)
        z = cloud.points_cam[..., 2][crop]
        nrm = pixel_normals(pts)
        # Towards the camera, so that a fold's sign says valley or ridge.
        nrm *= np.where(np.einsum("hwk,hwk->hw", nrm, frame.T_world_cam[:3, 3] - pts) < 0, -1.0, 1.0)[..., None]
        fx = frame.intrinsics.fx
        rgb = np.asarray(frame.rgb[crop], dtype=np.float32) / 255.0
        chroma = rgb / (rgb.sum(axis=2, keepdims=True) + 0.06)  # the offset calms dark, noisy pixels
        match = None
        if hints.colours:
            names = [c for c in (canonical(x) for x in hints.colours) if c]
            if names:
                cls = np.full((h, w), -1)
                cls[on_table] = classify_rgb8(frame.rgb[crop][on_table])
                wanted = [NAMES.index(c) for c in names]
                match = np.isin(cls, wanted)
        rows, cols = [], []
        geo_a, geo_b, hint_cut, n_a, n_b = [], [], [], [], []  # depth-continuous links cut by colour only
        for (di, dj) in ((0, 1), (1, 0), (1, 1), (1, -1)):
            a_sl = (slice(0, h - di), slice(max(0, -dj), w - max(0, dj)))
            b_sl = (slice(di, h), slice(max(0, dj), w - max(0, -dj)))
            both = on_table[a_sl] & on_table[b_sl]
            pa, pb = pts[a_sl][both], pts[b_sl][both]
            gap = np.linalg.norm(pa - pb, axis=1)
            # A surface seen at a slant spreads neighbours apart: allow 3 pixel footprints.
            footprint = z[a_sl][both] / fx * np.hypot(di, dj)
            keep = gap < self.depth_jump_m + 3.0 * footprint
            geo_ok = keep.copy()
            # Colour edges in chromaticity (r, g, b)/(r + g + b): shading across a box edge
            # scales intensity but keeps chromaticity, a different object changes it.
            dc = np.abs(chroma[a_sl][both] - chroma[b_sl][both]).sum(axis=1)
            keep &= dc < self.chroma_jump
            na, nb = nrm[a_sl][both], nrm[b_sl][both]
            cosn = np.abs(np.einsum("ij,ij->i", na, nb))
            keep &= np.nan_to_num(cosn, nan=1.0) > self.normal_fold_cos
            hint = np.zeros_like(keep)
            if match is not None:
                hint = (match[a_sl][both] != match[b_sl][both]) & (dc >= 0.4 * self.chroma_jump)
                keep &= ~hint
            rows.append(idx[a_sl][both][keep])
            cols.append(idx[b_sl][both][keep])
            cut = geo_ok & ~keep
            geo_a.append(idx[a_sl][both][cut])
            geo_b.append(idx[b_sl][both][cut])
            hint_cut.append(hint[cut])
            n_a.append(np.stack([pa[cut], na[cut]], axis=1))  # (k, 2, 3): point and normal
            n_b.append(np.stack([pb[cut], nb[cut]], axis=1))
        r = np.concatenate(rows)
        c = np.concatenate(cols)
        graph = coo_matrix((np.ones(len(r), dtype=np.int8), (r, c)), shape=(n_fg, n_fg))
        n_comp, labels = connected_components(graph, directed=False)
        la, lb = np.concatenate(geo_a), np.concatenate(geo_b)
        labels = self._merge_colour_splits(labels, n_comp, lab[on_table], la, lb, np.concatenate(hint_cut))
        n_comp = int(labels.max()) + 1
        surface = smooth_surfaces(labels[la], labels[lb], np.concatenate(n_a), np.concatenate(n_b), n_comp,
                                  self.surface)
        del full_on
        return self._raw_masks(labels, n_comp, surface, on_table, crop, (H, W))

    def _raw_masks(self, labels: NDArray[np.int64], n_comp: int, surface: NDArray[np.int64], on_table: NDArray[np.bool_],
                   crop: tuple[slice, slice], shape: tuple[int, int]) -> list[RawMask]:
        """One full-image mask per component of at least ``min_pixels``, its pinholes closed."""
        sizes = np.bincount(labels, minlength=n_comp)
        label_img = np.full(on_table.shape, -1)
        label_img[on_table] = labels
        out = []
        # Pixels of crumbs (components too small to be proposals) may fill a mask's pinholes;
        # pixels of another proposal may not (closing would take a neighbour's corner).
        crumbs = on_table & (sizes[np.maximum(label_img, 0)] < self.min_pixels)
        for k in np.flatnonzero(sizes >= self.min_pixels):
            m = label_img == k
            sl = bbox_slices(m, 2)
            m[sl] = ndimage.binary_closing(m[sl], iterations=1) & crumbs[sl] | m[sl]
            full = np.zeros(shape, dtype=bool)
            full[crop] = m
            conf = float(min(1.0, sizes[k] / (4.0 * self.min_pixels)))
            out.append(RawMask(full, conf, int(surface[k])))
        return out


def _border_flags(sl: tuple[slice, slice], shape: tuple[int, int]) -> tuple[bool, bool, bool, bool]:
    """Which crop sides (top, bottom, left, right) are the image border."""
    return (sl[0].start == 0, sl[0].stop == shape[0], sl[1].start == 0, sl[1].stop == shape[1])


def _union_find_relabel(n: int, pairs: list[tuple[int, int]]) -> NDArray[np.int64]:
    parent = np.arange(n)

    def find(a: int) -> int:
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for a, b in pairs:
        ra, rb = find(a), find(b)
        if ra != rb:
            parent[max(ra, rb)] = min(ra, rb)
    roots = np.array([find(i) for i in range(n)])
    _, compact = np.unique(roots, return_inverse=True)
    return compact


def visibility_ratio(
    mask: NDArray[np.bool_], depth_cam: NDArray[np.float64], valid: NDArray[np.bool_], tol: float = 0.01,
    at_border: tuple[bool, bool, bool, bool] = (True, True, True, True),
) -> float:
    """1 - the share of the mask's outline hidden by a nearer surface or cut by the image border.

    ``mask`` may be a crop; ``at_border`` says which crop sides are the real image border.
    """
    h, w = mask.shape
    inner = ndimage.binary_erosion(mask, border_value=0)
    edge = mask & ~inner
    ei, ej = np.nonzero(edge)
    if len(ei) == 0:
        return 0.0
    occluded = np.zeros(len(ei), dtype=bool)
    z_own = depth_cam[ei, ej]
    for di, dj in ((0, 1), (0, -1), (1, 0), (-1, 0)):
        ni, nj = ei + di, ej + dj
        out = ((ni < 0) & at_border[0]) | ((ni >= h) & at_border[1]) | ((nj < 0) & at_border[2]) | ((nj >= w) & at_border[3])
        occluded |= out
        ni, nj = np.clip(ni, 0, h - 1), np.clip(nj, 0, w - 1)
        other = ~mask[ni, nj] & valid[ni, nj]
        zo = depth_cam[ni, nj]
        occluded |= other & (np.nan_to_num(zo, nan=np.inf) < z_own - tol)
    return float(1.0 - occluded.mean())


def touches_tall_structure(mask: NDArray[np.bool_], tall: NDArray[np.bool_], depth_cam: NDArray[np.float64], tol: float = 0.02) -> bool:
    """Whether the region continues (in depth) into something above the object zone: the robot arm."""
    ring = ndimage.binary_dilation(mask, iterations=2) & ~mask & tall
    if not ring.any():
        return False
    edge = mask & ~ndimage.binary_erosion(mask)
    z_edge = np.nanmedian(depth_cam[edge]) if edge.any() else np.inf
    z_ring = depth_cam[ring]
    return bool(np.mean(np.abs(z_ring - z_edge) < 4 * tol) > 0.3 and ring.sum() > 20)


def build_proposals(
    frame: RGBDFrame,
    cloud: CloudImage,
    on_table: NDArray[np.bool_],
    heights: NDArray[np.float64],
    tall: NDArray[np.bool_],
    segmenter: Segmenter,
    hints: SegmentationHints,
) -> list[Proposal]:
    """Run the segmenter and attach points, colours, normals and visibility to each mask."""
    raw = segmenter.propose(frame, cloud, on_table, hints)
    # Normals once for the whole object zone (central differences: a pixel's normal needs only
    # its neighbours, so one crop with a margin gives every mask the same values as its own crop).
    normals = None
    if on_table.any():
        sl = bbox_slices(on_table, 4)
        normals = np.full(cloud.points_world.shape, np.nan)
        normals[sl] = pixel_normals(cloud.points_world[sl])
    out: list[Proposal] = []
    for r in raw:
        p = proposal_from_mask(frame, cloud, r.mask & on_table, heights, tall, r.confidence, normals)
        if p is not None:
            out.append(replace(p, surface=r.surface))
    return out


def proposal_from_mask(
    frame: RGBDFrame,
    cloud: CloudImage,
    m: NDArray[np.bool_],
    heights: NDArray[np.float64],
    tall: NDArray[np.bool_] | None,
    confidence: float,
    normals_world: NDArray[np.float64] | None = None,
) -> Proposal | None:
    """Points, colours, normals and visibility of one on-table mask; None for slivers and the robot arm.

    ``normals_world`` (H, W, 3): the organised cloud's pixel normals when already computed.
    """
    # Per-mask work on the mask's crop (a margin for the outline tests); a crop keeps the
    # pixels in the full image's row-major order.
    sl = bbox_slices(m, 4) if m.any() else (slice(0, 0), slice(0, 0))
    mc = m[sl]
    if mc.sum() < 20:
        return None
    depth_cam = cloud.points_cam[..., 2]
    if tall is not None and touches_tall_structure(mc, tall[sl], depth_cam[sl]):
        return None
    pts = cloud.points_world[sl][mc]
    n = (pixel_normals(cloud.points_world[sl]) if normals_world is None else normals_world[sl])[mc]
    # Orient normals toward the camera (needed by point-to-plane terms).
    cam = frame.T_world_cam[:3, 3]
    flip = np.einsum("ij,ij->i", n, cam - pts) < 0
    n[flip] *= -1
    n = np.nan_to_num(n)
    return Proposal(
        mask=m,
        confidence=confidence,
        points_world=pts,
        centroid_world=pts.mean(axis=0),
        lab=srgb_to_lab(cloud.rgb[sl][mc]),
        normals_world=n,
        r_vis=visibility_ratio(mc, depth_cam[sl], cloud.valid[sl], at_border=_border_flags(sl, m.shape)),
        heights=heights[sl][mc],
    )


def merge_fragments(a: Proposal, b: Proposal, model_extents: NDArray[np.float64], max_gap_m: float = 0.02, max_colour: float = 10.0) -> Proposal | None:
    """One proposal from two pieces of the same object (an occluder cut it in two), or None.

    The pieces must have the same colour overall (up to a brightness ratio:
    ``colour.shading_distance``) and together still fit inside the
    model's extents; pieces further apart than ``max_gap_m`` must both be partly
    hidden (r_vis < 0.95), as when the occluder covers the middle.
    """
    # Shading-tolerant: an occluder or a rim often divides one surface into a lit and a shaded piece.
    if shading_distance(a.lab.mean(axis=0), b.lab.mean(axis=0)) > max_colour:
        return None
    sa = a.points_world[:: max(1, len(a.points_world) // 400)]
    sb = b.points_world[:: max(1, len(b.points_world) // 400)]
    gap, _ = cKDTree(sa).query(sb)
    if gap.min() > max_gap_m and max(a.r_vis, b.r_vis) > 0.95:
        return None
    pts = np.vstack([a.points_world, b.points_world])
    X = pts - pts.mean(axis=0)
    _, vecs = np.linalg.eigh(X.T @ X)
    proj = np.sort(X @ vecs, axis=0)
    lo, hi = int(0.01 * (len(proj) - 1)), int(0.99 * (len(proj) - 1))
    ext = np.sort(proj[hi] - proj[lo])[::-1]
    if np.any(ext > 1.1 * np.asarray(model_extents) + 0.01):
        return None
    mask = a.mask | b.mask
    # Keep the per-pixel arrays in the mask's row-major order (as build_proposals makes them).
    order_a = np.flatnonzero(a.mask.ravel())
    order_b = np.flatnonzero(b.mask.ravel())
    idx = np.concatenate([order_a, order_b])
    sort = np.argsort(idx, kind="stable")
    cat = lambda u, v: np.concatenate([u, v])[sort]
    return Proposal(
        mask=mask,
        confidence=min(a.confidence, b.confidence),
        points_world=cat(a.points_world, b.points_world),
        centroid_world=pts.mean(axis=0),
        lab=cat(a.lab, b.lab),
        normals_world=cat(a.normals_world, b.normals_world),
        r_vis=min(a.r_vis, b.r_vis),
        heights=cat(a.heights, b.heights),
    )
