"""Which regions the segmenter cut apart by colour alone lie on one smooth surface.

Where two objects touch, the surface between them folds inwards (LCCP's convexity criterion, Stein
et al. 2014) or turns (one leans on the other), or jumps and no link is left between them. A colour
boundary on one object (a band on a can) runs on smoothly. ``smooth_surfaces`` marks the regions on
either side as one surface; ``join_colours.join_colour_cuts`` decides whether they are one object.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray


@dataclass(frozen=True)
class SurfaceOptions:
    """When a colour boundary runs on smoothly (the segmenter's ``surface`` marks)."""

    smooth_fold_deg: float = 15.0  # neighbours' normals closer than this: a smooth surface, whichever way it bends
    # Set by hand from views with D435 noise: two cans touching fold inwards at 90 % of their links and
    # turn 41 deg; a stripe's edge on a scan-like toy at 31-38 % (noise) and 9-10 deg; a band on a can 2-14 %.
    max_concave_share: float = 0.5  # of a boundary's links folding inwards by more than that
    max_side_turn_deg: float = 20.0  # between the mean normals of the boundary's two sides
    min_links: int = 6  # pixel pairs along the boundary


@dataclass(frozen=True)
class ColourJoinOptions:
    """When marked pieces are joined (``join_colour_cuts``)."""

    reach_m: float = 0.012  # a piece whose lowest points come this close to the table stands on it
    reach_quantile: float = 0.02  # its lowest points: this share of them (depth noise)
    poor: float = 0.35  # explained worse than this: no library object (split.JoinOptions.poor)
    keep: float = 0.8  # a union explained this share as well as the piece that stands may be one object
    # A standing piece explained this well is an object on its own (as split.JoinOptions.min_neighbour):
    # it holds up only pieces whose union it explains about as well (a block 0.97; a tin's body 0.39).
    alone: float = 0.5


def smooth_surfaces(ra: NDArray[np.int64], rb: NDArray[np.int64], a: NDArray[np.float64], b: NDArray[np.float64],
                    n_comp: int, o: SurfaceOptions) -> NDArray[np.int64]:
    """(n_comp,) surface id of each region: regions whose colour-only boundary (links between regions
    ``ra`` and ``rb``, with each end's point and camera-facing normal ``a``, ``b``: (k, 2, 3)) runs on
    smoothly share one."""
    parent = np.arange(n_comp)
    diff = ra != rb
    if not diff.any():
        return parent
    ra, rb, a, b = ra[diff], rb[diff], a[diff], b[diff]
    pa, na, pb, nb = a[:, 0], np.nan_to_num(a[:, 1]), b[:, 0], np.nan_to_num(b[:, 1])
    # (n_a - n_b) . (p_a - p_b) < 0 where the surface folds inwards between the two pixels.
    folded = np.einsum("ij,ij->i", na, nb) < np.cos(np.radians(o.smooth_fold_deg))
    valley = folded & (np.einsum("ij,ij->i", na - nb, pa - pb) < 0)
    lo_first = ra < rb
    key = np.minimum(ra, rb) * n_comp + np.maximum(ra, rb)
    uniq, inverse, links = np.unique(key, return_inverse=True, return_counts=True)
    inverse = inverse.ravel()
    folds = np.bincount(inverse, weights=valley.astype(float), minlength=len(uniq))
    # Each side's normals summed along the boundary (the lower label's side first): depth noise averages out.
    side_lo = np.where(lo_first[:, None], na, nb)
    side_hi = np.where(lo_first[:, None], nb, na)
    sum_lo = np.stack([np.bincount(inverse, weights=side_lo[:, k], minlength=len(uniq)) for k in range(3)], axis=1)
    sum_hi = np.stack([np.bincount(inverse, weights=side_hi[:, k], minlength=len(uniq)) for k in range(3)], axis=1)
    cos = np.einsum("ij,ij->i", sum_lo, sum_hi) / np.maximum(
        np.linalg.norm(sum_lo, axis=1) * np.linalg.norm(sum_hi, axis=1), 1e-12)
    ok = (links >= o.min_links) & (folds <= o.max_concave_share * links) & (cos >= np.cos(np.radians(o.max_side_turn_deg)))

    def find(x: int) -> int:
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = int(parent[x])
        return x

    for k in uniq[ok]:
        r1, r2 = find(int(k) // n_comp), find(int(k) % n_comp)
        if r1 != r2:
            parent[max(r1, r2)] = min(r1, r2)
    return np.array([find(i) for i in range(n_comp)])
