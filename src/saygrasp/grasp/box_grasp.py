"""The adaptive grasp of WSGS section III.C (eq. 12-15), from the compact bounding box alone.

* grasp centre c = the box centre;
* a' = R a (eq. 12), a the model-frame direction of the box's longest edge, so
  a' is simply the longest box axis in the world;
* the approach v is gravity g = (0, 0, -1) with its component along a' removed
  (eq. 13-14) and normalised (eq. 15): as close to gravity as possible while
  perpendicular to a';
* the fingers close in the plane perpendicular to a' (the object's smallest
  cross-section), along y = a' x v, so x = y x v = a' (finger width along the long edge);
* the grasp is refused when the box is wider along y than the gripper opens,
  less a margin.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.pose import OrientedBox
from saygrasp.core.grasp import Grasp
from saygrasp.core.gripper import GripperGeometry

GRAVITY = np.array([0.0, 0.0, -1.0])
# |g'| below this (a' within ~11.5 deg of vertical) counts as vertical: the direction of the
# tiny remainder of gravity is noise, and it would turn the fingers to a box diagonal.
NEAR_VERTICAL = 0.2


def tcp_rotation(approach: NDArray, closing: NDArray) -> NDArray[np.float64]:
    """Rotation [x y z] of the TCP frame from an approach (z) and a closing axis (y, made orthogonal to z)."""
    z = np.asarray(approach, dtype=float)
    z = z / np.linalg.norm(z)
    y = np.asarray(closing, dtype=float)
    y = y - (y @ z) * z
    y = y / np.linalg.norm(y)
    return np.column_stack([np.cross(y, z), y, z])


def box_support(box: OrientedBox, direction: NDArray) -> float:
    """How far the box reaches from its centre along a unit ``direction``."""
    return float(np.abs(box.R.T @ np.asarray(direction, dtype=float)) @ box.half_extents)


def wsgs_approach(box: OrientedBox) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(a', v): the longest box axis in the world (eq. 12) and the grasp direction (eq. 13-15)."""
    a_prime = box.R[:, int(np.argmax(box.half_extents))]  # eq. 12: a' = R a
    proj = (GRAVITY @ a_prime) / (a_prime @ a_prime) * a_prime  # eq. 13
    g_prime = GRAVITY - proj  # eq. 14
    norm = np.linalg.norm(g_prime)
    if norm < NEAR_VERTICAL:
        # a' is (nearly) vertical (an upright bottle): eq. 15 is undefined, or decided by a
        # degree of tilt in the pose estimate, and every horizontal direction is about as
        # close to gravity. Close across the narrower of the other two box axes (the smallest
        # cross-section) and approach along the wider one, from the side facing away from
        # the robot base at the origin.
        others = [i for i in range(3) if i != int(np.argmax(box.half_extents))]
        wide = max(others, key=lambda i: box.half_extents[i])
        g_prime = box.R[:, wide].copy()
        if g_prime @ np.array([box.center[0], box.center[1], 0.0]) < 0:
            g_prime = -g_prime
        norm = np.linalg.norm(g_prime)
    return a_prime, g_prime / norm  # eq. 15


def wsgs_box_grasp(
    box: OrientedBox, gripper: GripperGeometry, width_margin: float, approach_clearance: float, pregrasp: float
) -> tuple[Grasp, str]:
    """The WSGS box grasp and "" if the gripper can open wide enough, else the reason it cannot."""
    a_prime, v = wsgs_approach(box)
    closing = np.cross(a_prime, v)
    R = tcp_rotation(v, closing)
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = box.center
    width = 2.0 * box_support(box, R[:, 1])
    opening = min(gripper.max_opening, width + 2 * approach_clearance)
    grasp = Grasp(T, opening=opening, object_width=width, kind="box", score=0.0, pregrasp_distance=pregrasp)
    limit = gripper.max_opening - width_margin
    reason = "" if width <= limit else "too_wide"
    return grasp, reason
