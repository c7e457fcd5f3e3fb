"""Joint-space paths to timed trajectories: edge checks, corner smoothing, time parameterisation.

A *path* is an (N, n) array of joint waypoints joined by straight lines in
joint space. Planned paths come out of the sampling planner with many
needless detours; OMPL's simplifier removes them (``joint_path.py``),
``smooth_corners`` cuts the corners that are left (checking every new piece
with the caller's validity test), and ``time_parameterise`` turns the result
into a trajectory sampled at the controller rate that respects per-joint
velocity and acceleration limits.

Timing is synchronised over all joints: the path is cut into runs at its
sharp corners (where the arm comes to rest, so it follows the
collision-checked polyline exactly), and along each run all joints follow one
scalar trapezoidal (or triangular) profile of the joint-space arc length,
scaled so that the most limited joint on the most demanding segment just
reaches its velocity or acceleration limit. Gentle corners inside a run (the
ones corner smoothing leaves, or the dense waypoints of a Cartesian straight
line) are passed without stopping; there the velocity only turns by a few
degrees. ``stop_at_waypoints=False`` never stops (Cartesian lines).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Trajectory:
    """Joint positions and velocities sampled at ``times`` (s, starting at 0, step ``dt``)."""

    times: Array  # (T,)
    positions: Array  # (T, n)
    velocities: Array  # (T, n)
    dt: float

    @property
    def duration(self) -> float:
        return float(self.times[-1]) if len(self.times) else 0.0

    @property
    def start(self) -> Array:
        return self.positions[0]

    @property
    def end(self) -> Array:
        return self.positions[-1]

    def __len__(self) -> int:
        return len(self.times)

    @staticmethod
    def hold(q: ArrayLike, duration: float, dt: float) -> "Trajectory":
        """Stay at ``q`` for ``duration`` seconds."""
        q = np.asarray(q, dtype=float)
        n = max(1, int(np.ceil(duration / dt)) + 1)
        times = np.arange(n) * dt
        return Trajectory(times, np.tile(q, (n, 1)), np.zeros((n, q.size)), dt)


def segment_is_valid(
    q_a: Array, q_b: Array, is_valid: Callable[[Array], bool], resolution: float
) -> bool:
    """Check the straight joint-space segment a->b at steps of at most ``resolution`` (rad, max-norm)."""
    steps = max(1, int(np.ceil(np.max(np.abs(q_b - q_a)) / resolution)))
    for s in np.linspace(0.0, 1.0, steps + 1)[1:]:
        if not is_valid(q_a + s * (q_b - q_a)):
            return False
    return True


def smooth_corners(
    path: ArrayLike,
    is_valid: Callable[[Array], bool],
    resolution: float = 0.02,
    passes: int = 3,
) -> Array:
    """Cut each corner by a chord between points a quarter and three quarters of the way along its sides.

    A Chaikin-style pass that keeps the path inside the free space (each new
    chord is checked); it shortens sharp turns so the stops at corners are short.
    """
    P = np.asarray(path, dtype=float)
    for _ in range(passes):
        if len(P) <= 2:
            break
        out = [P[0]]
        for k in range(1, len(P) - 1):
            a = P[k] + 0.25 * (P[k - 1] - P[k])
            b = P[k] + 0.25 * (P[k + 1] - P[k])
            if segment_is_valid(a, b, is_valid, resolution):
                out.extend([a, b])
            else:
                out.append(P[k])
        out.append(P[-1])
        P = np.array(out)
    return P


def remove_duplicates(path: ArrayLike, tol: float = 1e-6) -> Array:
    P = np.asarray(path, dtype=float)
    keep = [0] + [k for k in range(1, len(P)) if np.max(np.abs(P[k] - P[k - 1])) > tol]
    return P[keep]


def _profile(length: float, v: float, a: float) -> tuple[float, float, float]:
    """Rest-to-rest trapezoid over ``length``: (accel time, cruise time, peak speed)."""
    if length <= 0.0:
        return 0.0, 0.0, 0.0
    t_acc = v / a
    if a * t_acc * t_acc >= length:  # triangle: never reaches v
        t_acc = float(np.sqrt(length / a))
        return t_acc, 0.0, a * t_acc
    return t_acc, (length - a * t_acc * t_acc) / v, v


def _sample_profile(t: Array, t_acc: float, t_cruise: float, v: float, a: float) -> tuple[Array, Array]:
    """Distance and speed of the trapezoid at times ``t``."""
    t_end = 2 * t_acc + t_cruise
    t = np.clip(t, 0.0, t_end)
    s = np.where(
        t < t_acc,
        0.5 * a * t * t,
        np.where(
            t < t_acc + t_cruise,
            0.5 * a * t_acc * t_acc + v * (t - t_acc),
            0.5 * a * t_acc * t_acc + v * t_cruise + v * (t - t_acc - t_cruise) - 0.5 * a * (t - t_acc - t_cruise) ** 2,
        ),
    )
    sd = np.where(t < t_acc, a * t, np.where(t < t_acc + t_cruise, v, v - a * (t - t_acc - t_cruise)))
    return s, np.maximum(sd, 0.0)


def _polyline_profile(P: Array, vmax: Array, amax: Array, dt: float) -> tuple[Array, Array, Array]:
    """One rest-to-rest profile along a polyline's joint-space arc length: (times, positions, velocities)."""
    seg = np.diff(P, axis=0)
    seg_len = np.linalg.norm(seg, axis=1)
    cum = np.concatenate([[0.0], np.cumsum(seg_len)])
    dirs = seg / seg_len[:, None]
    ad = np.maximum(np.abs(dirs), 1e-12)
    sv = float(np.min(vmax / ad))  # the most demanding segment sets the speed for the whole run
    sa = float(np.min(amax / ad))
    t_acc, t_cr, v = _profile(float(cum[-1]), sv, sa)
    T = 2 * t_acc + t_cr
    n = max(1, int(np.ceil(T / dt)))
    tt = np.append(np.arange(n) * dt, n * dt)
    s, sd = _sample_profile(np.minimum(tt, T), t_acc, t_cr, v, sa)
    k = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(seg) - 1)
    pos = P[k] + (s - cum[k])[:, None] * dirs[k]
    pos[-1] = P[-1]
    vel = sd[:, None] * dirs[k]
    vel[-1] = 0.0
    return tt, pos, vel


def turn_angles(path: ArrayLike) -> Array:
    """Angle (rad) between consecutive segments at each interior waypoint."""
    d = np.diff(np.asarray(path, dtype=float), axis=0)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    return np.arccos(np.clip(np.sum(d[:-1] * d[1:], axis=1), -1.0, 1.0))


def time_parameterise(
    path: ArrayLike,
    velocity_limits: ArrayLike,
    acceleration_limits: ArrayLike,
    dt: float,
    speed_scale: float = 1.0,
    stop_at_waypoints: bool = True,
    corner_angle: float = np.deg2rad(12.0),
) -> Trajectory:
    """Time a joint path within the limits (scaled by ``speed_scale`` in (0, 1]), sampled every ``dt``.

    The path is cut into runs at its sharp corners (turns over ``corner_angle``;
    none when ``stop_at_waypoints`` is False): the
    arm stops at those, and each run is one synchronised trapezoidal profile along
    its arc length. Inside a run a corner turns the velocity direction by at
    most ``corner_angle``, a step the position servos absorb.
    """
    P = remove_duplicates(path)
    vmax = np.asarray(velocity_limits, dtype=float) * speed_scale
    amax = np.asarray(acceleration_limits, dtype=float) * speed_scale
    if P.shape[1] != vmax.size or vmax.size != amax.size:
        raise ValueError(f"path has {P.shape[1]} joints, limits have {vmax.size}/{amax.size}")
    if np.any(vmax <= 0) or np.any(amax <= 0):
        raise ValueError("velocity and acceleration limits must be positive")
    if len(P) == 1:
        return Trajectory.hold(P[0], 0.0, dt)
    limit = corner_angle if stop_at_waypoints else np.pi
    cuts = [0] + [k + 1 for k, a in enumerate(turn_angles(P)) if a > limit] + [len(P) - 1]
    times_list, pos_list, vel_list = [], [], []
    t0 = 0.0
    for a, b in zip(cuts[:-1], cuts[1:]):
        tt, pos, vel = _polyline_profile(P[a : b + 1], vmax, amax, dt)
        # Each run's last sample is the next run's first.
        times_list.append(t0 + tt[:-1])
        pos_list.append(pos[:-1])
        vel_list.append(vel[:-1])
        t0 += tt[-1]
    times_list.append(np.array([t0]))
    pos_list.append(P[-1][None])
    vel_list.append(np.zeros((1, P.shape[1])))
    return Trajectory(np.concatenate(times_list), np.vstack(pos_list), np.vstack(vel_list), dt)


def concatenate(trajectories: list[Trajectory]) -> Trajectory:
    """Join trajectories end to start (each must start where the previous one ended)."""
    trajs = [t for t in trajectories if len(t)]
    dt = trajs[0].dt
    times, pos, vel = [trajs[0].times], [trajs[0].positions], [trajs[0].velocities]
    t0 = trajs[0].duration
    for tr in trajs[1:]:
        times.append(t0 + tr.times[1:])
        pos.append(tr.positions[1:])
        vel.append(tr.velocities[1:])
        t0 += tr.duration
    return Trajectory(np.concatenate(times), np.vstack(pos), np.vstack(vel), dt)
