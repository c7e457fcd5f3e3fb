"""Pieces of one multi-coloured object, cut apart by its colour boundaries, joined again.

The segmenter cuts where colour changes, because that is often the only sign of two touching
objects. On a textured object (a can with a blue top, a striped toy) it cuts the object itself. From
one view a colour boundary on a smooth surface is either; so the segmenter only marks regions whose
boundary runs on smoothly (``surfaces.smooth_surfaces``), and ``join_colour_cuts`` decides with two
reasons a person would use:

- **support**: pieces that do not reach the table and touch, directly or through each other, just
  one piece of their surface that does are held up by it (a cap, a band, a spot): they are part of
  it, unless it or one of them is a library object on its own and the union is not (a sponge leaning
  on a block; a phone lying on a sponge);
- **a model**: the union is explained by a library object about as well as its best piece alone
  (``keep``, 80 %: a textured library object, whose look has all the colours; vertical stripes each
  reach the table; a piece of an object lying in a pile, whose lowest points rest on others).

Two objects leaning smoothly on each other both reach the table and are each explained on their own:
they stay apart.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage

from saygrasp.core.camera import RGBDFrame
from saygrasp.perception.observed import Observed, describe
from saygrasp.perception.points import CloudImage
from saygrasp.perception.proposals import bbox_slices, proposal_from_mask
from saygrasp.perception.recognition import likelihood, shape_tables
from saygrasp.perception.result import Proposal
from saygrasp.perception.surfaces import ColourJoinOptions
from saygrasp.perception.templates import ObjectTemplate


def _reaches_table(p: Proposal, o: ColourJoinOptions) -> bool:
    return bool(len(p.heights)) and float(np.quantile(p.heights, o.reach_quantile)) <= o.reach_m


def _touching(masks: list[NDArray[np.bool_]]) -> NDArray[np.bool_]:
    """(k, k): which masks touch (within 2 pixels)."""
    sl = bbox_slices(np.logical_or.reduce(masks), 3)
    grown = [ndimage.binary_dilation(m[sl], iterations=2) for m in masks]
    return np.array([[i != j and bool((grown[i] & masks[j][sl]).any()) for j in range(len(masks))]
                     for i in range(len(masks))])


def _held_up(members: list[int], standing: set[int], touch: NDArray[np.bool_]) -> list[list[int]]:
    """Each standing piece with the pieces that do not stand and reach the table only through it: the
    connected pieces that do not stand, with the one standing piece they touch (none or several: left)."""
    loose = [k for k, i in enumerate(members) if i not in standing]
    seen: set[int] = set()
    joined: dict[int, list[int]] = {}
    for start in loose:
        if start in seen:
            continue
        part, todo = [], [start]
        while todo:
            k = todo.pop()
            if k in seen:
                continue
            seen.add(k)
            part.append(k)
            todo += [j for j in loose if touch[k, j] and j not in seen]
        holders = {j for k in part for j in range(len(members)) if touch[k, j] and members[j] in standing}
        if len(holders) == 1:
            joined.setdefault(holders.pop(), []).extend(part)
    return [[members[h], *(members[k] for k in part)] for h, part in joined.items()]


def _groups(proposals: list[Proposal], o: ColourJoinOptions,
            union_like) -> list[list[int]]:
    """Which proposals become one: per surface, all of it when a model explains the union about as well
    as its best piece (``keep`` of it); else each piece that stands on the table with the pieces it holds up."""
    by_surface: dict[int, list[int]] = {}
    for i, p in enumerate(proposals):
        if p.surface >= 0:
            by_surface.setdefault(p.surface, []).append(i)
    out = []
    for members in (m for m in by_surface.values() if len(m) >= 2):
        whole, parts = union_like(members)
        if whole >= o.poor and whole >= o.keep * max(parts):
            out.append(members)
            continue
        standing = {i for i in members if _reaches_table(proposals[i], o)}
        touch = _touching([proposals[i].mask for i in members])
        for group in _held_up(members, standing, touch):
            # Unless one of them is a library object on its own that the union is not: a sponge leaning on
            # a block (block 0.97, both 0.41) is held up by it without being part of it, and a phone lying on
            # a sponge that it mostly hides (phone 0.54, the sponge's rim 0.12, both 0.19) is not part of it.
            whole, parts = union_like(group)
            alone = [p for p in parts if p >= o.alone]
            if not alone or whole >= o.keep * max(alone):
                out.append(group)
    return out


def join_colour_cuts(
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
    options: ColourJoinOptions | None = None,
) -> tuple[list[Proposal], list[Observed], NDArray[np.float64], NDArray[np.float64], int]:
    """The proposals with the pieces of each multi-coloured object joined; the shape tables follow
    (as ``split.split_unexplained`` returns them) and the number of joins made."""
    o = options or ColourJoinOptions()
    cam = frame.T_world_cam[:3, 3]
    like = likelihood(geo, colp).max(axis=1) if len(proposals) else np.zeros(0)
    unions: dict[tuple[int, ...], tuple[Proposal, Observed, NDArray, NDArray] | None] = {}

    def union_like(members: list[int]) -> tuple[float, list[float]]:
        mask = np.logical_or.reduce([proposals[i].mask for i in members])
        q = proposal_from_mask(frame, cloud, mask, heights, None, max(proposals[i].confidence for i in members))
        if q is None:
            unions[tuple(members)] = None
            return 0.0, [1.0]
        q = replace(q, surface=proposals[members[0]].surface)
        ob = describe(q, rng, max_pixels, cam, table_normal)
        g, c = shape_tables([q], [ob], templates)
        unions[tuple(members)] = (q, ob, g[0], c[0])
        return float(likelihood(g, c).max()), [float(like[i]) for i in members]

    groups = [g for g in _groups(proposals, o, union_like) if unions.get(tuple(g)) is not None]
    if not groups:
        return proposals, observed, geo, colp, 0
    joined = {i for g in groups for i in g}
    out_p, out_o, out_g, out_c = [], [], [], []
    for i in range(len(proposals)):
        if i not in joined:
            out_p.append(proposals[i])
            out_o.append(observed[i])
            out_g.append(geo[i])
            out_c.append(colp[i])
    for g in groups:
        q, ob, gg, cc = unions[tuple(g)]
        out_p.append(q)
        out_o.append(ob)
        out_g.append(gg)
        out_c.append(cc)
    n_o = geo.shape[1]
    return out_p, out_o, np.array(out_g).reshape(-1, n_o), np.array(out_c).reshape(-1, n_o), len(groups)
