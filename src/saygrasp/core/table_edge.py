"""A straight stretch of the table's outline that the camera saw the table end at (perception finds it,
the grasp and motion stages let the hand go below the table top beyond it)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

Array = NDArray[np.float64]


@dataclass(frozen=True)
class TableEdge:
    """From ``start`` to ``end`` (world x, y, m) along the table top at ``height``; ``outward`` is the unit
    horizontal normal pointing off the table. Beyond the line there is free space below the top.

    Past an end of the seen stretch the table may go on, unless that end is a corner (``corner_at_start``,
    ``corner_at_end``): another seen edge meets it there, the end lies on that edge's line, and beyond it
    is no table (``corners``)."""

    start: Array  # (2,)
    end: Array  # (2,)
    outward: Array  # (2,)
    height: float
    corner_at_start: bool = False
    corner_at_end: bool = False

    @property
    def length(self) -> float:
        return float(np.linalg.norm(self.end - self.start))

    @property
    def along(self) -> Array:
        """Unit vector from ``start`` to ``end``."""
        return (self.end - self.start) / max(self.length, 1e-12)

    def beyond(self, xy: ArrayLike) -> Array:
        """Signed distance (m) of (N, 2) points past the edge line: positive off the table."""
        return (np.asarray(xy, float).reshape(-1, 2) - self.start) @ self.outward

    def within(self, xy: ArrayLike, margin: float = 0.0) -> NDArray[np.bool_]:
        """Whether (N, 2) points lie beside the seen stretch, at least ``margin`` from its ends."""
        s = (np.asarray(xy, float).reshape(-1, 2) - self.start) @ self.along
        return (s >= margin) & (s <= self.length - margin)

    def nearest(self, xy: ArrayLike) -> Array:
        """The point on the stretch nearest to ``xy`` (2,)."""
        s = float(np.clip((np.asarray(xy, float) - self.start) @ self.along, 0.0, self.length))
        return self.start + s * self.along


CORNER_GAP = 0.03  # m an edge's end may lie from another edge's stretch for the two to meet at a corner
CORNER_COS = 0.5  # the two edges' normals at most this aligned (at least 60 degrees apart)


def corners(edges: tuple[TableEdge, ...]) -> tuple[TableEdge, ...]:
    """The edges with each end that meets another edge (within ``CORNER_GAP`` of its stretch, the two at
    least 60 degrees apart) moved onto where the two lines cross, and marked a corner: the camera saw the
    table end on both sides there, and only the last centimetres at the corner were not seen past."""
    out = []
    for i, edge in enumerate(edges):
        ends = {"start": edge.start, "end": edge.end}
        marks = {"start": False, "end": False}
        for j, other in enumerate(edges):
            if i == j or abs(float(edge.outward @ other.outward)) > CORNER_COS:
                continue
            for name, p in ends.items():
                if marks[name] or float(np.linalg.norm(other.nearest(p) - p)) > CORNER_GAP:
                    continue
                # Where this edge's line crosses the other's: p + t along, with other.beyond(...) == 0.
                t = -float(other.beyond(p)[0]) / float(edge.along @ other.outward)
                ends[name], marks[name] = p + t * edge.along, True
        out.append(TableEdge(ends["start"], ends["end"], edge.outward, edge.height,
                             corner_at_start=marks["start"], corner_at_end=marks["end"]))
    return tuple(out)


SAME_LINE_COS = 0.9986  # two edges within 3 degrees of each other ...
SAME_LINE_OFFSET = 0.015  # ... and this close (m) lie on one line


def remembered(seen: tuple[TableEdge, ...], known: tuple[TableEdge, ...]) -> tuple[TableEdge, ...]:
    """The edges of this view (``seen``) with those of earlier views of the same table (``known``): the
    table does not move, but an object slid over an edge hides it from the camera. An edge on the line of
    a seen one widens its stretch to both; one not seen now is kept as it was. Corners are found again."""
    out = list(seen)
    for old in known:
        for k, new in enumerate(out):
            ends = np.vstack([old.start, old.end])
            if float(old.outward @ new.outward) >= SAME_LINE_COS and np.all(np.abs(new.beyond(ends)) <= SAME_LINE_OFFSET):
                s = np.concatenate([[0.0, new.length], (ends - new.start) @ new.along])
                out[k] = TableEdge(new.start + s.min() * new.along, new.start + s.max() * new.along, new.outward,
                                   new.height)
                break
        else:
            out.append(TableEdge(old.start, old.end, old.outward, old.height))
    return corners(tuple(sorted(out, key=lambda e: -e.length)))
