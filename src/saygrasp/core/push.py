"""A straight push along the table (the grasp stage chooses it, the robot stage plans and runs it)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Push:
    """One straight push: the TCP starts at ``start`` (world) and moves ``travel`` along ``direction``
    (a unit vector in the table plane); the object is expected to end around ``end_centre``."""

    start: Array  # (3,)
    direction: Array  # (2,)
    travel: float
    end_centre: Array  # (3,)
    room: float  # m between the object's expected end and the nearest other point seen
    top: float  # world z of the object's highest point seen
