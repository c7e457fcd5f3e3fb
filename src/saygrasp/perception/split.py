"""Splitting a proposal that is two touching objects: cuts along concave creases.

Touching objects of similar colour with no depth step between them come out of
the segmenter as one region (a book with a sponge on it, two remotes side by
side). Where two objects meet, the surface folds *inward*: the book's top runs
into the sponge's side in a valley. An object's own edges (a box's, a can's
rim) fold *outward*. So a concave fold is a cut between objects.

Concavity between pixels a and b a few pixels apart on the organised image,
with normals n turned toward the camera:
    c = (p_b - p_a) . (n_b - n_a) / |p_b - p_a|
is about +sqrt(2) across a convex right-angled edge, -sqrt(2) across a concave
one and near 0 on flat or gently curved surfaces.

Only proposals that no library object explains well are tried (the caller
decides), and the caller keeps a split only when the parts are explained
better than the whole, so a mug's handle or a bottle's shoulder stays put.

The opposite mistake too (``join_appendages``): the segmenter cuts a lying mug's
handle off its body at the depth jump where the handle meets the body's
silhouette; the body alone then looks like a cup and the handle like nothing.
A small, poorly explained piece that touches a bigger one of the same colour is
joined to it when the union is explained about as well as the bigger piece alone.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage
from scipy.spatial import cKDTree

from saygrasp.core.camera import RGBDFrame
from saygrasp.perception.colour import L_WEIGHT
from saygrasp.perception.observed import Observed, describe
from saygrasp.perception.points import CloudImage
from saygrasp.perception.proposals import (
    bbox_slices,
    merge_fragments,
    pixel_normals,
    proposal_from_mask,
)
from saygrasp.perception.recognition import likelihood, shape_tables
from saygrasp.perception.result import Proposal
from saygrasp.perception.templates import ObjectTemplate

DIRECTIONS = ((0, 1), (1, 0), (1, 1), (1, -1))


@dataclass(frozen=True)
class CreaseOptions:
    offset_px: int = 3  # a and b sit this many pixels either side of the tested pixel
    concave: float = -0.6  # c below this is a crease (about a 45 deg inward fold)
    min_part_px: int = 60
    min_part_share: float = 0.06  # of the proposal's pixels
    full_res_below_px: int = 3000


def concave_creases(points: NDArray[np.float64], mask: NDArray[np.bool_], camera_world: NDArray[np.float64], offset_px: int, concave: float) -> NDArray[np.bool_]:
    """(h, w) pixels of ``mask`` that lie on an inward fold of the surface (``points`` an organised crop)."""
    n = pixel_normals(points)
    flip = np.einsum("hwi,hwi->hw", n, camera_world - points) < 0
    n[flip] *= -1
    # Normals need both central-difference neighbours on the object (outline normals straddle depth jumps).
    good = ndimage.binary_erosion(mask) & np.isfinite(n).all(axis=2)
    h, w = mask.shape
    k = offset_px
    crease = np.zeros((h, w), dtype=bool)
    for di, dj in DIRECTIONS:
        oi, oj = di * k, dj * k
        # Pixel x = (i, j) with a = x - (oi, oj) and b = x + (oi, oj), all inside the crop.
        i0, i1 = abs(oi), h - abs(oi)
        j0, j1 = abs(oj), w - abs(oj)
        if i1 <= i0 or j1 <= j0:
            continue
        xa = (slice(i0 - oi, i1 - oi), slice(j0 - oj, j1 - oj))
        xb = (slice(i0 + oi, i1 + oi), slice(j0 + oj, j1 + oj))
        x = (slice(i0, i1), slice(j0, j1))
        ok = good[xa] & good[xb] & mask[x]
        if not ok.any():
            continue
        dp = points[xb][ok] - points[xa][ok]
        dn = n[xb][ok] - n[xa][ok]
        c = np.einsum("ij,ij->i", dp, dn) / (np.linalg.norm(dp, axis=1) + 1e-9)
        sub = crease[x]
        sub[ok] |= c < concave
    return crease


def crease_split(mask: NDArray[np.bool_], points_world: NDArray[np.float64], camera_world: NDArray[np.float64], options: CreaseOptions | None = None) -> list[NDArray[np.bool_]]:
    """Full-size masks of the parts a crease cuts ``mask`` into (every pixel goes to the nearest part); [] if none."""
    o = options or CreaseOptions()
    sl = bbox_slices(mask, o.offset_px + 1)
    m_full = mask[sl]
    # Large regions are searched on every second pixel (a quarter of the work; creases are long).
    s = 2 if m_full.sum() > o.full_res_below_px else 1
    m = m_full[::s, ::s]
    crease = concave_creases(points_world[sl][::s, ::s], m, camera_world, max(2, o.offset_px // s + (s > 1)), o.concave)
    if crease.sum() < 3:
        return []
    cut = ndimage.binary_dilation(crease) & m
    labels, n = ndimage.label(m & ~cut)  # 4-connected, so a diagonal step does not bridge a cut
    if n < 2:
        return []
    sizes = np.bincount(labels.ravel(), minlength=n + 1)
    sizes[0] = 0
    big = np.flatnonzero(sizes >= max(o.min_part_px, o.min_part_share * m_full.sum()) / s**2)
    if len(big) < 2:
        return []
    seeds = np.isin(labels, big) & (labels > 0)
    # Crease pixels and crumbs go to the nearest part, so the parts tile the whole mask.
    _, (ii, jj) = ndimage.distance_transform_edt(~seeds, return_indices=True)
    owner = labels[ii, jj]
    if s > 1:
        owner = np.repeat(np.repeat(owner, s, axis=0), s, axis=1)[: m_full.shape[0], : m_full.shape[1]]
    out = []
    for lab in big:
        part = np.zeros_like(mask)
        part[sl] = m_full & (owner == lab)
        out.append(part)
    return out


@dataclass(frozen=True)
class SplitOptions:
    """When a proposal is tried and when its parts replace it (measured on the 100-scene benchmark's proposals)."""

    # Tried: not explained well by any one library object. Merged pairs scored 0.0003-0.25 here
    # (the score moves by about 0.04 with the pixel subsample), single objects mostly above 0.3
    # (a mug with its handle 0.33-0.40, a bottle 0.35); but a blue block beside a blue book
    # passes for a lying cereal box (0.54), so anything below `try_below` is looked at (40 % of
    # the proposals of 300 pixels or more; 0.7 would be 63 %, 3.4 crease searches a view).
    try_below: float = 0.6
    min_pixels: int = 300
    # Kept when the whole is poorly explained (< `poor`): the best part is explained this much
    # better than the whole (merged pairs 2.7-1000x; a mug cut at its handle, whose body alone
    # looks like a cup, 1.2-1.6x; a bottle at its shoulder 1.0x) and the parts together,
    # pixel-weighted, better too (merged 1.9x and more).
    poor: float = 0.35
    min_best_gain: float = 2.2
    min_mean_gain: float = 1.3
    min_mean_gain_abs: float = 0.1
    # Kept whatever the whole scored: every part is an object on its own (a cut-off handle or
    # neck scored 0.07-0.33, each of a merged pair 0.4-0.97).
    min_every_part: float = 0.6
    min_every_part_gain: float = 0.2
    # Kept whatever the whole scored: no part explained worse than the whole, the parts together
    # (pixel-weighted) this much better.
    min_mean_gain_every: float = 1.5
    crease: CreaseOptions = CreaseOptions()


# A second look when the named object was not found (``perceive``), at the proposals of its colour only:
# a lemon against a sponge, both yellow, passed for a cup (0.61) and was not tried; its parts were a
# lemon (0.54) and a sponge-shaped piece (0.54) that registration then confirmed as the sponge. So:
# tried below 0.8, kept when every part is an object on its own (a cut-off handle: 0.07-0.33).
TARGET_SPLIT = SplitOptions(try_below=0.8, min_every_part=0.5, min_every_part_gain=-1.0)


def parts_explain_better(whole: float, part_likes: NDArray[np.float64], part_px: NDArray[np.float64],
                         o: SplitOptions) -> bool:
    """Whether parts (best likelihoods ``part_likes``, sizes ``part_px``) replace a whole explained ``whole``."""
    mean = float((part_likes * part_px).sum() / part_px.sum())
    poorly = whole < o.poor and part_likes.max() >= o.min_best_gain * whole and \
        mean >= max(o.min_mean_gain * whole, whole + o.min_mean_gain_abs)
    each = part_likes.min() >= max(o.min_every_part, whole + o.min_every_part_gain)
    # Every part explained at least as well as the whole, and together clearly better: a green apple
    # against a green banana (whole 0.354, just above `poor`; parts 0.46 and 0.79). A cut-off
    # handle or neck is explained worse than its object (0.07-0.33), so that stays put.
    better = part_likes.min() >= whole and mean >= o.min_mean_gain_every * whole
    return bool(poorly or each or better)


def split_unexplained(
    proposals: list[Proposal],
    observed: list[Observed],
    geo: NDArray[np.float64],
    colp: NDArray[np.float64],
    templates: list[ObjectTemplate],
    frame: RGBDFrame,
    cloud: CloudImage,
    heights: NDArray[np.float64],
    rng: np.random.Generator,
    table_normal: NDArray[np.float64],
    max_pixels: int,
    options: SplitOptions | None = None,
    consider: list[bool] | None = None,
) -> tuple[list[Proposal], list[Observed], NDArray[np.float64], NDArray[np.float64], int]:
    """Replace proposals that are two touching objects by their parts; returns the new lists and how many were split.

    ``observed``, ``geo`` and ``colp`` are the matching stage's shape tables for
    ``proposals``; the returned ones cover the returned proposals, so matching
    need not describe anything twice. ``consider``: which proposals may be
    tried at all (default: every one).
    """
    o = options or SplitOptions()
    cam = frame.T_world_cam[:3, 3]
    like = likelihood(geo, colp).max(axis=1) if len(proposals) else np.zeros(0)
    out_p, out_o, out_g, out_c = [], [], [], []
    n_split = 0
    for i, p in enumerate(proposals):
        parts: list[Proposal] = []
        if like[i] < o.try_below and p.n_pixels >= o.min_pixels and (consider is None or consider[i]):
            masks = crease_split(p.mask, cloud.points_world, cam, o.crease)
            parts = [q for q in (proposal_from_mask(frame, cloud, mk, heights, None, p.confidence) for mk in masks) if q is not None]
        if len(parts) >= 2:
            obs = [describe(q, rng, max_pixels, cam, table_normal) for q in parts]
            g, c = shape_tables(parts, obs, templates)
            lq = likelihood(g, c).max(axis=1)
            px = np.array([q.n_pixels for q in parts], dtype=float)
            if parts_explain_better(float(like[i]), lq, px, o):
                out_p += parts
                out_o += obs
                out_g += list(g)
                out_c += list(c)
                n_split += 1
                continue
        out_p.append(p)
        out_o.append(observed[i])
        out_g.append(geo[i])
        out_c.append(colp[i])
    n_o = geo.shape[1]
    return out_p, out_o, np.array(out_g).reshape(-1, n_o), np.array(out_c).reshape(-1, n_o), n_split


@dataclass(frozen=True)
class JoinOptions:
    """When a small piece is joined to a neighbour (``join_appendages``)."""

    poor: float = 0.35  # the piece is explained by no library object better than this (a cut-off handle: 0.16-0.21)
    max_share: float = 0.25  # and has at most this share of the neighbour's pixels
    max_gap_m: float = 0.02  # its nearest observed point within this of the neighbour's (a handle's ends: 2-19 mm)
    max_colour: float = 10.0  # region mean colours (Lab, lightness at half weight) at most this far apart
    keep: float = 0.9  # the union's best likelihood at least this share of the neighbour's own
    # ... and the neighbour is an object on its own (a mug's body 0.73-0.74 as a cup); a poorly explained
    # neighbour may itself be two objects (a bowl against a cup, 0.36), where a piece tips the balance.
    min_neighbour: float = 0.5


def join_appendages(
    proposals: list[Proposal],
    observed: list[Observed],
    geo: NDArray[np.float64],
    colp: NDArray[np.float64],
    templates: list[ObjectTemplate],
    rng: np.random.Generator,
    camera_world: NDArray[np.float64],
    table_normal: NDArray[np.float64],
    max_pixels: int,
    options: JoinOptions | None = None,
) -> tuple[list[Proposal], list[Observed], NDArray[np.float64], NDArray[np.float64], int]:
    """Join small pieces no library object explains to the same-coloured neighbour they belong to.

    A piece (under ``max_share`` of the neighbour's pixels, best likelihood under
    ``poor``) is joined to a touching neighbour of the same colour, itself explained
    at least ``min_neighbour``, when the union
    is still explained at least ``keep`` times as well as the neighbour alone
    (a mug's body 0.73-0.74 as a cup, with its handle 0.68-0.78 as a mug). A
    separate object of the same colour lying against it makes a shape no library
    object fits, so it stays apart. Returns the lists as ``split_unexplained`` does,
    and how many pieces were joined.
    """
    o = options or JoinOptions()
    n_o = geo.shape[1]
    props, obs, g, c = list(proposals), list(observed), list(geo), list(colp)
    like = [float(x) for x in likelihood(geo, colp).max(axis=1)] if len(proposals) else []
    n_joined = 0
    order = sorted(range(len(props)), key=lambda k: props[k].n_pixels)  # smallest pieces first
    gone: set[int] = set()
    for s_i in order:
        if s_i in gone or like[s_i] >= o.poor:
            continue
        piece = props[s_i]
        mean_s = piece.lab.mean(axis=0)
        best = None
        for b_i in range(len(props)):
            big = props[b_i]
            if b_i == s_i or b_i in gone or piece.n_pixels > o.max_share * big.n_pixels or like[b_i] < o.min_neighbour:
                continue
            d = big.lab.mean(axis=0) - mean_s
            d[0] *= L_WEIGHT
            if np.linalg.norm(d) > o.max_colour:
                continue
            gap = cKDTree(big.points_world[:: max(1, len(big.points_world) // 1500)]).query(
                piece.points_world[:: max(1, len(piece.points_world) // 300)], distance_upper_bound=o.max_gap_m)[0]
            if not np.isfinite(gap).any():
                continue
            union = merge_fragments(big, piece, np.full(3, np.inf), max_gap_m=np.inf, max_colour=o.max_colour)
            if union is None:
                continue
            ob = describe(union, rng, max_pixels, camera_world, table_normal)
            gu, cu = shape_tables([union], [ob], templates)
            lu = float(likelihood(gu, cu).max())
            if lu >= o.keep * like[b_i] and (best is None or lu > best[0]):
                best = (lu, b_i, union, ob, gu[0], cu[0])
        if best is not None:
            lu, b_i, union, ob, gu, cu = best
            props[b_i], obs[b_i], g[b_i], c[b_i], like[b_i] = union, ob, gu, cu, lu
            gone.add(s_i)
            n_joined += 1
    keep = [k for k in range(len(props)) if k not in gone]
    return ([props[k] for k in keep], [obs[k] for k in keep], np.array([g[k] for k in keep]).reshape(-1, n_o),
            np.array([c[k] for k in keep]).reshape(-1, n_o), n_joined)
