"""Rigid transforms as 4x4 numpy arrays.

Naming: ``T_a_b`` maps points in frame b to frame a. Rotations are 3x3
matrices; quaternions appear only at boundaries, in MuJoCo's ``wxyz`` order.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial.transform import Rotation


def make_transform(R: ArrayLike, t: ArrayLike) -> NDArray[np.float64]:
    """A 4x4 transform from a 3x3 rotation and a translation."""
    T = np.eye(4)
    T[:3, :3] = np.asarray(R, dtype=float)
    T[:3, 3] = np.asarray(t, dtype=float)
    return T


def invert(T: ArrayLike) -> NDArray[np.float64]:
    """Inverse of a rigid transform (cheaper and exacter than ``np.linalg.inv``)."""
    T = np.asarray(T, dtype=float)
    R, t = T[:3, :3], T[:3, 3]
    out = np.eye(4)
    out[:3, :3] = R.T
    out[:3, 3] = -R.T @ t
    return out


def apply(T: ArrayLike, points: ArrayLike) -> NDArray[np.float64]:
    """Transform an (N, 3) array of points."""
    T = np.asarray(T, dtype=float)
    P = np.asarray(points, dtype=float)
    return P @ T[:3, :3].T + T[:3, 3]


def quat_wxyz_to_matrix(quat_wxyz: ArrayLike) -> NDArray[np.float64]:
    """Rotation matrix of a (not necessarily unit) quaternion in MuJoCo's ``wxyz`` order."""
    w, x, y, z = np.asarray(quat_wxyz, dtype=float)
    return Rotation.from_quat([x, y, z, w]).as_matrix()


def matrix_to_quat_wxyz(R: ArrayLike) -> NDArray[np.float64]:
    """Unit quaternion ``wxyz`` of a rotation matrix, the sign chosen with w >= 0."""
    x, y, z, w = Rotation.from_matrix(np.asarray(R, dtype=float)).as_quat()
    q = np.array([w, x, y, z])
    return q if q[0] >= 0 else -q


def rotvec_to_matrix(w: ArrayLike) -> NDArray[np.float64]:
    """Rotation matrix of the rotation vector ``w`` (axis times angle)."""
    return Rotation.from_rotvec(np.asarray(w, dtype=float)).as_matrix()


def turn_about(rotvec: ArrayLike, point: ArrayLike) -> NDArray[np.float64]:
    """The rigid motion that turns by ``rotvec`` (axis times angle, radians) about the line through ``point``."""
    p = np.asarray(point, dtype=float)
    R = rotvec_to_matrix(rotvec)
    return make_transform(R, p - R @ p)


def rot_z(angle: float) -> NDArray[np.float64]:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def look_at(eye: ArrayLike, target: ArrayLike, up: ArrayLike = (0.0, 0.0, 1.0)) -> NDArray[np.float64]:
    """``T_world_cam`` of an OpenCV camera (x right, y down, z forward) at ``eye`` looking at ``target``."""
    eye, target, up = (np.asarray(v, dtype=float) for v in (eye, target, up))
    z = target - eye
    z /= np.linalg.norm(z)
    x = np.cross(z, up)
    if np.linalg.norm(x) < 1e-9:  # looking straight along `up`: pick any x
        x = np.cross(z, [1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.cross(z, [0.0, 1.0, 0.0])
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    return make_transform(np.column_stack([x, y, z]), eye)


def rotation_angle(R_a: ArrayLike, R_b: ArrayLike) -> float:
    """Geodesic angle in radians between two rotations."""
    R = np.asarray(R_a, dtype=float).T @ np.asarray(R_b, dtype=float)
    return float(np.arccos(np.clip((np.trace(R) - 1.0) / 2.0, -1.0, 1.0)))
