"""Proposals known by where they are: the robot refers to an object it saw or moved by its place on the
table, not by a name a fresh view may not give it again."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from saygrasp.perception.result import Proposal

# A phrase pinned to where the robot saw its object (``NounPhrase.at``) means the proposal whose centroid
# lies this near it on the table (m): within one view's segmentation and depth noise, short of a neighbour's.
# The same radius finds an object the robot put down (``NounPhrase.not_at``), which the phrase does not mean
# while the view still takes it for what was put down.
PIN_RADIUS = 0.05


def pinned(proposals: list[Proposal], at: tuple[float, float, float]) -> NDArray[np.bool_]:
    """(proposals,) True for the one whose centroid is nearest ``at`` on the table, if within ``PIN_RADIUS``."""
    out = np.zeros(len(proposals), dtype=bool)
    if not proposals:
        return out
    d = np.linalg.norm(np.array([p.centroid_world[:2] for p in proposals]) - np.asarray(at)[:2], axis=1)
    nearest = int(np.argmin(d))
    out[nearest] = d[nearest] <= PIN_RADIUS
    return out


def standing_at(proposals: list[Proposal], seen_as: list[str],
                places: tuple[tuple[str, tuple[float, float, float]], ...]) -> NDArray[np.bool_]:
    """(proposals,) True for what stands where the robot put an object down (``places``: what it was, where)
    and is still taken for that object (``seen_as``: each proposal's likeliest library object)."""
    out = np.zeros(len(proposals), dtype=bool)
    for name, place in places:
        out |= pinned(proposals, place) & (np.asarray(seen_as, dtype=object) == name)
    return out
