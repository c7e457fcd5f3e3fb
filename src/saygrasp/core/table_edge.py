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
    horizontal normal pointing off the table. Beyond the line there is free space below the top."""

    start: Array  # (2,)
    end: Array  # (2,)
    outward: Array  # (2,)
    height: float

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
