"""The packed layout: upright objects, random yaw, footprints at least ``gap`` apart inside a region."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from saygrasp.core.errors import SceneError
from saygrasp.sim.footprint import Footprint, footprint_area, footprint_overlap
from saygrasp.sim.layout import ClutterItem, Placement, Region, upright_pose

# How many free spots to compare before taking the most compact one.
COMPACT_CANDIDATES = 12


def packed(
    items: Sequence[ClutterItem], region: Region, rng: np.random.Generator, table_height: float = 0.0,
    obstacles: Sequence[Footprint] = (), gap: float = 0.01, max_tries: int = 300, restarts: int = 20,
) -> list[Placement]:
    """Upright, random yaw, footprints ``gap`` apart and inside ``region``; largest objects first.

    Rejection sampling, restarted from scratch (same generator, so still
    deterministic) when an object finds no spot in ``max_tries`` draws;
    SceneError after ``restarts`` failed layouts.
    """
    order = sorted(range(len(items)), key=lambda i: -footprint_area(items[i].vertices))
    failed = items[order[0]] if order else None
    for _ in range(restarts):
        out, failed = _try_packed([items[i] for i in order], region, rng, table_height, obstacles, gap, max_tries)
        if out is not None:
            return [out[it.instance] for it in items]
    assert failed is not None
    raise SceneError(
        f"cannot fit {failed.instance} into the region {list(region)} with the other {len(items) - 1} objects",
        "enlarge placement.region, use fewer or smaller objects, or another seed",
    )


def _try_packed(
    items: Sequence[ClutterItem], region: Region, rng: np.random.Generator, table_height: float,
    obstacles: Sequence[Footprint], gap: float, max_tries: int,
) -> tuple[dict[str, Placement] | None, ClutterItem | None]:
    lo = np.array(region[:2], dtype=float)
    hi = np.array(region[2:], dtype=float)
    placed: list[Footprint] = list(obstacles)
    # Bounding circles of what is placed: most candidates are cleared (or rejected) by these
    # without the exact separating-axis test.
    centres = [fp.hull_xy.mean(0) for fp in placed]
    radii = [float(np.linalg.norm(fp.hull_xy - c, axis=1).max()) for fp, c in zip(placed, centres)]
    out: dict[str, Placement] = {}
    for item in items:
        # All candidate poses at once: yaw, then x, y (drawn in one block for determinism).
        yaw = rng.uniform(-np.pi, np.pi, size=max_tries)
        xy = rng.uniform(lo, hi, size=(max_tries, 2))
        c, s_ = np.cos(yaw), np.sin(yaw)
        R = np.stack([np.stack([c, -s_], -1), np.stack([s_, c], -1)], -2)  # (K, 2, 2)
        hulls = np.einsum("kij,mj->kmi", R, item.hull_xy) + xy[:, None, :]
        inside = np.all((hulls >= lo) & (hulls <= hi), axis=(1, 2))
        r_i = float(np.linalg.norm(item.hull_xy, axis=1).max())
        if placed:
            dist = np.linalg.norm(xy[:, None, :] - np.array(centres)[None], axis=2)  # (K, P)
            reach = r_i + np.array(radii)[None] + gap
        z0, z1 = item.z_range
        # Among the first few free spots, take the one nearest the objects placed so far
        # (the region's centre for the first): a packed cluster, not a sparse scatter.
        anchor = np.mean(centres[len(obstacles):], axis=0) if len(placed) > len(obstacles) else (lo + hi) / 2
        free: list[int] = []
        for k in np.flatnonzero(inside):
            fp = Footprint(hulls[k], z0 + table_height, z1 + table_height)
            if placed:
                near = np.flatnonzero(dist[k] <= reach[0])
                if not all(footprint_overlap(fp, placed[j]) < -gap for j in near):
                    continue
            free.append(int(k))
            if len(free) >= COMPACT_CANDIDATES:
                break
        if not free:
            return None, item
        k = free[int(np.argmin(np.linalg.norm(xy[free] - anchor, axis=1)))]
        T = upright_pose(xy[k, 0], xy[k, 1], yaw[k], table_height)
        placed.append(Footprint(hulls[k], z0 + table_height, z1 + table_height))
        centres.append(xy[k].copy())
        radii.append(r_i)
        out[item.instance] = Placement(item.instance, item.entry, T, item.rgba)
    return out, None
