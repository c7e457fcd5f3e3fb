"""For an object with no model: a grasp must close on what the camera saw, not only on the shape
perception completed behind it (``perception.pose_observed``: a convex hull, which spans the gap
between a spoon's bowl and the end of its handle)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.grasp import Grasp
from saygrasp.core.gripper import GripperGeometry
from saygrasp.grasp.collision import to_tcp_frames

MIN_SEEN = 3  # observed points of the object between the pads (a pad patch on a seen face holds 10 or more)


def seen_between_pads(grasps: list[Grasp], observed: NDArray[np.float64], gripper: GripperGeometry) -> NDArray[np.int64]:
    """(G,) how many ``observed`` points lie in each grasp's closing region: between the pads, as
    wide as a finger and as deep as a pad."""
    if not grasps or not len(observed):
        return np.zeros(len(grasps), dtype=np.int64)
    T = np.array([g.T_world_tcp for g in grasps])
    X, Y, Z = to_tcp_frames(T, observed)
    half_open = np.array([g.opening / 2 for g in grasps], dtype=np.float32)[:, None]
    inside = (np.abs(X) <= gripper.finger_width / 2) & (np.abs(Y) <= half_open) & (np.abs(Z) <= gripper.pad_depth / 2)
    return inside.sum(axis=1)


def closing_on_seen(grasps: list[Grasp], observed: NDArray[np.float64], gripper: GripperGeometry) -> list[Grasp]:
    """The grasps whose closing region holds at least ``MIN_SEEN`` observed points, in their order."""
    counts = seen_between_pads(grasps, observed, gripper)
    return [g for g, n in zip(grasps, counts) if n >= MIN_SEEN]
