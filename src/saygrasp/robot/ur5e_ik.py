"""Closed-form inverse kinematics of the UR5e from its standard DH table (``arms/ur5e_dh.py``).

Frames: ``T_dh_flange`` is the flange ("tool0") in the DH base frame. The
robot model (``ur5e.py``) turns its public base frame half a turn about z
onto the DH base so that the arm reaches toward +x at zero angles, like ROS's
``base_link`` vs ``base``.

The solution follows Hawkins, "Analytic inverse kinematics for the Universal
Robots UR-5/UR-10 arms" (2013): shoulder (2 choices), wrist 2 (2), elbow (2),
so up to 8 branches.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from saygrasp.arms.ur5e_dh import A2, A3, D1, D4, D5, D6, DH_A, DH_ALPHA, DH_D, dh_transform

_EPS = 1e-9


def fk(q: ArrayLike, alpha: ArrayLike = DH_ALPHA) -> NDArray[np.float64]:
    """``T_dh_flange`` for joint angles ``q`` (6,)."""
    T = np.eye(4)
    for i, th in enumerate(np.asarray(q, dtype=float)):
        T = T @ dh_transform(th, DH_D[i], DH_A[i], float(np.asarray(alpha)[i]))
    return T


def _wrap(a: NDArray[np.float64] | float) -> NDArray[np.float64]:
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def ik_all(T_base_tool: ArrayLike, q6_when_singular: float = 0.0) -> NDArray[np.float64]:
    """Every closed-form solution (k, 6), k <= 8, angles in [-pi, pi), for the flange pose ``T_base_tool``.

    ``T_base_tool`` is the flange in the DH base frame (see module doc). An
    empty (0, 6) array means the pose is out of reach. At a wrist singularity
    (sin q5 = 0) q6 is free: it is set to ``q6_when_singular`` and q4 takes up the rest.
    """
    T = np.asarray(T_base_tool, dtype=float)
    p05 = T @ np.array([0.0, 0.0, -D6, 1.0])
    r = np.hypot(p05[0], p05[1])
    if r < D4 - _EPS:
        return np.zeros((0, 6))  # the wrist centre is inside the shoulder offset cylinder
    psi = np.arctan2(p05[1], p05[0])
    phi = np.arccos(np.clip(D4 / r, -1.0, 1.0))
    Tinv = np.linalg.inv(T)
    X60, Y60 = Tinv[:3, 0], Tinv[:3, 1]
    p06 = T[:3, 3]
    out = []
    for s1 in (1.0, -1.0):
        q1 = psi + s1 * phi + np.pi / 2
        c1, sn1 = np.cos(q1), np.sin(q1)
        c5 = (p06[0] * sn1 - p06[1] * c1 - D4) / D6
        if abs(c5) > 1.0 + 1e-9:
            continue
        for s5 in (1.0, -1.0):
            q5 = s5 * np.arccos(np.clip(c5, -1.0, 1.0))
            sn5 = np.sin(q5)
            if abs(sn5) < 1e-10:
                q6 = q6_when_singular
            else:
                q6 = np.arctan2((-X60[1] * sn1 + Y60[1] * c1) / sn5, (X60[0] * sn1 - Y60[0] * c1) / sn5)
            T01 = dh_transform(q1, D1, 0.0, DH_ALPHA[0])
            T45 = dh_transform(q5, D5, 0.0, DH_ALPHA[4])
            T56 = dh_transform(q6, D6, 0.0, DH_ALPHA[5])
            T14 = np.linalg.inv(T01) @ T @ np.linalg.inv(T45 @ T56)
            # Joints 2-4 are parallel to z1: the elbow is a planar 2-link arm in frame 1's x-y plane.
            px, py = T14[0, 3], T14[1, 3]
            L2 = px * px + py * py
            c3 = (L2 - A2 * A2 - A3 * A3) / (2 * A2 * A3)
            if abs(c3) > 1.0 + 1e-9 or L2 < _EPS:
                continue
            for s3 in (1.0, -1.0):
                q3 = s3 * np.arccos(np.clip(c3, -1.0, 1.0))
                q2 = np.arctan2(py, px) - np.arctan2(A3 * np.sin(q3), A2 + A3 * np.cos(q3))
                T13 = dh_transform(q2, 0.0, A2, 0.0) @ dh_transform(q3, 0.0, A3, 0.0)
                T34 = np.linalg.inv(T13) @ T14
                q4 = np.arctan2(T34[1, 0], T34[0, 0])
                out.append([q1, q2, q3, q4, q5, q6])
    if not out:
        return np.zeros((0, 6))
    return _wrap(np.array(out))


def wrap_to_limits(
    q: ArrayLike, seed: ArrayLike, lower: ArrayLike, upper: ArrayLike
) -> NDArray[np.float64] | None:
    """Shift each angle by multiples of 2 pi to the value inside [lower, upper] nearest the seed.

    None if some joint has no such value.
    """
    q, seed = np.asarray(q, dtype=float), np.asarray(seed, dtype=float)
    lower, upper = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
    k = np.round((seed - q) / (2 * np.pi))  # the representative nearest the seed
    out = q + 2 * np.pi * k
    # Step back inside the limits where the nearest one lies outside them.
    out = np.where(out > upper + 1e-12, out - 2 * np.pi, out)
    out = np.where(out < lower - 1e-12, out + 2 * np.pi, out)
    if np.any(out > upper + 1e-12) or np.any(out < lower - 1e-12):
        return None
    return out


def nearest_solution(
    T_base_tool: ArrayLike, seed: ArrayLike, lower: ArrayLike, upper: ArrayLike
) -> tuple[NDArray[np.float64] | None, int]:
    """The valid branch nearest ``seed`` (wrapped to the limits) and how many branches were valid."""
    seed = np.asarray(seed, dtype=float)
    sols = ik_all(T_base_tool, q6_when_singular=float(seed[5]))
    best, best_d, n_valid = None, np.inf, 0
    for q in sols:
        w = wrap_to_limits(q, seed, lower, upper)
        if w is None:
            continue
        n_valid += 1
        dist = float(np.sum((w - seed) ** 2))
        if dist < best_d:
            best, best_d = w, dist
    return best, n_valid
