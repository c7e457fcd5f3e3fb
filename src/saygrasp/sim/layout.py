"""What the layouts place and what they return: items (an instance to place) and placements
(an instance posed in the world), with the footprint tests every layout shares.

All randomness comes from the ``numpy.random.Generator`` passed in, so a seed gives the same
layout every time (``packed.py``, ``pile.py``, ``occluded.py``; ``clutter.py`` applies a scene's rule).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.colours import COLOURS, colour_rgba
from saygrasp.core.transforms import make_transform, rot_z
from saygrasp.objects.entry import ObjectEntry
from saygrasp.objects.library import ObjectLibrary
from saygrasp.sim.footprint import Footprint, footprint_overlap, object_footprint

Region = tuple[float, float, float, float]  # x_min, y_min, x_max, y_max
RGBA = tuple[float, float, float, float]


@dataclass(frozen=True)
class ClutterItem:
    """An object to place: instance name, library entry, model-frame vertices (N, 3), colour."""

    instance: str
    entry: ObjectEntry
    vertices: NDArray[np.float64]
    rgba: RGBA | None = None

    @cached_property
    def hull_xy(self) -> NDArray[np.float64]:
        """Convex outline (M, 2) of the upright model: yaw only rotates it, so compute it once."""
        return object_footprint(self.vertices, np.eye(3), np.zeros(3)).hull_xy

    @cached_property
    def z_range(self) -> tuple[float, float]:
        return float(self.vertices[:, 2].min()), float(self.vertices[:, 2].max())


@dataclass(frozen=True)
class Placement:
    """Where an instance goes: ``T_world_obj`` maps its model frame to the world."""

    instance: str
    entry: ObjectEntry
    T_world_obj: NDArray[np.float64]
    rgba: RGBA | None = None

    @property
    def object_name(self) -> str:
        return self.entry.name


@dataclass(frozen=True)
class OccludedLayout:
    """An occluded layout: all placements, the hidden target, its occluder and its visible fraction.

    ``World.from_scene`` replaces ``visible_fraction`` by the value measured in
    the built world (full resolution, robot present, after settling).
    """

    placements: list[Placement]
    target: str
    occluder: str
    visible_fraction: float



def items_from_names(
    library: ObjectLibrary, names: Sequence[str], rng: np.random.Generator | None = None,
    colours: Sequence[str | None] | None = None,
) -> list[ClutterItem]:
    """Items for library names, numbered per name (apple_0, apple_1); random listed colours with ``rng``."""
    counts: dict[str, int] = {}
    items = []
    for i, name in enumerate(names):
        entry = library.get(name)
        k = counts.get(entry.name, 0)
        counts[entry.name] = k + 1
        colour = colours[i] if colours is not None else None
        rgba = colour_rgba(colour) if colour else (random_colour(entry, rng) if rng is not None else None)
        items.append(ClutterItem(f"{entry.name}_{k}", entry, np.asarray(library.mesh(entry.name).vertices), rgba))
    return items


def random_colour(entry: ObjectEntry, rng: np.random.Generator) -> RGBA | None:
    """One of the colours the library lists for the object (None when it lists none we know, or when it
    is textured: it is drawn in its own colours)."""
    if entry.textured:
        return None
    known = [c for c in entry.colours if c in COLOURS]
    return COLOURS[known[int(rng.integers(len(known)))]] if known else None


def bounding_radius(vertices: NDArray[np.float64]) -> float:
    """Horizontal distance from the model origin to its farthest vertex."""
    return float(np.linalg.norm(vertices[:, :2], axis=1).max())


def upright_pose(x: float, y: float, yaw: float, table_height: float) -> NDArray[np.float64]:
    # Model frames stand on z = 0, so z = table height rests the object on the top.
    return make_transform(rot_z(yaw), [x, y, table_height])


def item_footprint(item: ClutterItem, T: NDArray[np.float64]) -> Footprint:
    """The item's footprint posed by ``T`` (upright poses rotate the cached outline)."""
    if T[2, 2] > 1.0 - 1e-12:
        z0, z1 = item.z_range
        return Footprint(item.hull_xy @ T[:2, :2].T + T[:2, 3], z0 + T[2, 3], z1 + T[2, 3])
    return object_footprint(item.vertices, T[:3, :3], T[:3, 3])


def inside_and_clear(fp: Footprint, lo: NDArray[np.float64], hi: NDArray[np.float64], others: Sequence[Footprint],
                     gap: float) -> bool:
    """Inside the box [lo, hi] and at least ``gap`` from every other footprint."""
    return bool(np.all(fp.hull_xy >= lo) and np.all(fp.hull_xy <= hi)) and all(
        footprint_overlap(fp, o) < -gap for o in others)
