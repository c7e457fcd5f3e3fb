"""An object's estimated 6D pose and its compact oriented bounding box."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray


@dataclass(frozen=True)
class OrientedBox:
    """A box in the world frame: centre, rotation (columns = box axes), half extents along those axes."""

    center: NDArray[np.float64]
    R: NDArray[np.float64]
    half_extents: NDArray[np.float64]

    def corners(self) -> NDArray[np.float64]:
        """The 8 corners, (8, 3), in the world frame."""
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
        return self.center + (signs * self.half_extents) @ self.R.T


@dataclass(frozen=True)
class ObjectPose:
    """The pose of a library object in the world: ``T_world_obj`` maps model points to the world.

    ``fitness`` in [0, 1] is the share of observed points the posed model
    explains; ``rmse`` their residual in metres. ``box`` is the model's compact
    bounding box in that pose (WSGS section III.C).

    ``observed_mesh``: for an object the library has no model of, the shape completed from the
    view (a ``trimesh.Trimesh`` in the model frame: z up, standing on z = 0), which the grasp
    and motion stages use in place of the library's mesh; None for a library object.

    ``shown``: the share of the surface the posed model would show the camera, were nothing else there, that
    the view shows (nan where not measured): low for the end of an object that lies under others.

    ``alternatives``: other poses of the object that explain the view about as well (a mug lying across
    the view turned end to end: mouth and base look alike edge-on); a grasp valid under all of them
    does not depend on which one is right.
    """

    object_name: str
    T_world_obj: NDArray[np.float64]
    box: OrientedBox
    fitness: float = 0.0
    rmse: float = float("nan")
    observed_mesh: Any = None  # trimesh.Trimesh; core imports no mesh library
    alternatives: tuple[ObjectPose, ...] = ()
    shown: float = float("nan")

    @property
    def R(self) -> NDArray[np.float64]:
        return self.T_world_obj[:3, :3]

    @property
    def t(self) -> NDArray[np.float64]:
        return self.T_world_obj[:3, 3]
