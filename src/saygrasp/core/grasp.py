"""A grasp: where the tool-centre point goes and how wide the fingers open."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

GraspKind = Literal["box", "top_down", "side", "along_axis", "antipodal", "rim"]


@dataclass(frozen=True)
class Grasp:
    """``T_world_tcp``: the tool-centre-point pose at closing time.

    TCP frame (same for every gripper, see ``core/gripper.py``): z is the
    approach direction (out of the palm, toward the object), y the axis the
    fingers close along, x = y cross z. ``opening`` is the finger gap to open
    to before closing (m); ``object_width`` the width the fingers should stop at.
    ``pregrasp_distance``: how far back along -z the approach starts.
    """

    T_world_tcp: NDArray[np.float64]
    opening: float
    object_width: float
    kind: GraspKind
    score: float
    pregrasp_distance: float = 0.10

    @property
    def approach(self) -> NDArray[np.float64]:
        return self.T_world_tcp[:3, 2]

    @property
    def closing_axis(self) -> NDArray[np.float64]:
        return self.T_world_tcp[:3, 1]

    def pregrasp(self) -> NDArray[np.float64]:
        """The TCP pose ``pregrasp_distance`` back along the approach."""
        T = self.T_world_tcp.copy()
        T[:3, 3] -= self.pregrasp_distance * self.approach
        return T
