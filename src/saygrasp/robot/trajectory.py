"""Joint-space paths to timed trajectories: edge checks, corner smoothing, time parameterisation.

A *path* is an (N, n) array of joint waypoints joined by straight lines in
joint space. Planned paths come out of the sampling planner with many
needless detours; OMPL's simplifier removes them (``joint_path.py``),
``smooth_corners`` cuts the corners that are left (checking every new piece
with the caller's validity test), and ``time_parameterise`` turns the result
into a trajectory sampled at the controller rate: time-optimal (TOPP-RA,
the ``toppra`` library) under per-joint velocity and acceleration limits.

Why the timed motion stays on the collision-checked path: the path is cut
into runs at its sharp corners, where the arm comes to rest (so there it is
on the polyline exactly), and each run is followed along a cubic spline
through densely spaced points of the polyline that is *measured* to stay
within ``PATH_TOLERANCE`` of it, joint by joint. On straight pieces the
spline is the line itself; only gentle corners (the ones corner smoothing
leaves, or the dense waypoints of a Cartesian straight line) are rounded.
A joint error of at most d rad on every joint moves any point of the arm by
at most d x (the sum of its distances from the joint axes): for the Panda
(7 joints, under 1.2 m each) 2.5e-4 rad is at most 2.1 mm, for the UR5e
(6, under 1.1 m) 1.7 mm, inside both the 3 mm contact clearance of the
approach and lift checks and the 10 mm obstacle clearance of the transit.

Why toppra, not ruckig: toppra follows a given geometric path (the one the
collision checks passed); ruckig's open-source version limits jerk too but
plans state to state, with no intermediate waypoints, so it would have to
stop at every waypoint of a dense Cartesian path. toppra's profile is
bang-bang in acceleration (steps between control samples): the jerk is
bounded only by the sample period; ``benchmarks/bench_trajectory_timing.py``
prints the peak against the arm's jerk limits.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import toppra as ta
import toppra.algorithm  # noqa: F401  (the submodules ``ta.algorithm`` / ``ta.constraint`` below)
import toppra.constraint  # noqa: F401
from numpy.typing import ArrayLike, NDArray

from saygrasp.core.errors import MotionError

Array = NDArray[np.float64]
# rad, on every joint: how far a timed trajectory may round a gentle corner of its path (see above).
PATH_TOLERANCE = 2.5e-4
GRID_PER_KNOT = 2
MIN_SPACING = 1e-3  # rad: the densest spline points; a corner that needs closer ones is stopped at instead
GRID_SPACING = 0.02  # rad of arc length

logging.getLogger("toppra").setLevel(logging.WARNING)  # it logs every solve at INFO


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


def turn_angles(path: ArrayLike) -> Array:
    """Angle (rad) between consecutive segments at each interior waypoint."""
    d = np.diff(np.asarray(path, dtype=float), axis=0)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    return np.arccos(np.clip(np.sum(d[:-1] * d[1:], axis=1), -1.0, 1.0))


def _runs(P: Array, stop_at_waypoints: bool, corner_angle: float) -> list[Array]:
    """The path cut at its sharp corners (turns over ``corner_angle``), where the arm comes to rest."""
    limit = corner_angle if stop_at_waypoints else np.pi
    cuts = [0] + [k + 1 for k, a in enumerate(turn_angles(P)) if a > limit] + [len(P) - 1]
    return [P[a : b + 1] for a, b in zip(cuts[:-1], cuts[1:])]


def _densify(P: Array, spacing: float) -> tuple[Array, Array]:
    """The polyline with points at most ``spacing`` apart on each segment: (points, arc length at each)."""
    seg = np.diff(P, axis=0)
    n = np.maximum(1, np.ceil(np.linalg.norm(seg, axis=1) / spacing).astype(int))
    pts = [P[k] + np.linspace(0.0, 1.0, n[k], endpoint=False)[:, None] * seg[k] for k in range(len(seg))]
    Q = np.vstack(pts + [P[-1][None]])
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(Q, axis=0), axis=1))])
    return Q, s


def _spline_within(P: Array, tolerance: float) -> ta.SplineInterpolator | None:
    """A cubic spline through the run that stays within ``tolerance`` (rad, every joint) of the polyline,
    or None when even points ``MIN_SPACING`` apart round a corner by more.

    The natural spline of points on a straight line, spaced by their arc length, is that line
    exactly; only near a corner does it round off, the less the closer the points. So the points
    are spaced more densely until the deviation, measured against the polyline at the same arc
    length (an upper bound on the distance to it), is within the tolerance.
    """
    length = float(np.sum(np.linalg.norm(np.diff(P, axis=0), axis=1)))
    spacing = min(max(length / 4.0, MIN_SPACING), 0.05)
    while spacing >= MIN_SPACING:
        Q, s = _densify(P, spacing)
        spline = ta.SplineInterpolator(s, Q, bc_type="natural")
        fine = np.linspace(0.0, s[-1], 8 * len(s) + 1)
        polyline = np.stack([np.interp(fine, s, Q[:, j]) for j in range(Q.shape[1])], axis=1)
        if float(np.max(np.abs(spline(fine) - polyline))) <= tolerance:
            return spline
        spacing /= 2.0
    return None


def _followable_runs(P: Array, stop_at_waypoints: bool, corner_angle: float,
                     tolerance: float) -> list[ta.SplineInterpolator]:
    """Each run's spline; a run whose corners cannot be rounded within ``tolerance`` is cut at its sharpest
    corner (the arm stops there, on the polyline) until every piece can (a straight piece always can)."""
    todo, splines = _runs(P, stop_at_waypoints, corner_angle), []
    while todo:
        run = todo.pop(0)
        spline = _spline_within(run, tolerance) if len(run) > 2 else ta.SplineInterpolator(
            np.array([0.0, np.linalg.norm(run[1] - run[0])]), run, bc_type="natural")
        if spline is not None:
            splines.append(spline)
            continue
        k = int(np.argmax(turn_angles(run))) + 1
        todo[:0] = [run[: k + 1], run[k:]]
    return splines


def _grid(knots: Array) -> Array:
    """TOPP-RA's grid: every spline knot and evenly spaced points between, at least ``GRID_PER_KNOT`` per
    knot interval and at most ``GRID_SPACING`` apart (toppra enforces the limits at grid points only)."""
    k = np.maximum(GRID_PER_KNOT, np.ceil(np.diff(knots) / GRID_SPACING)).astype(int)
    pieces = [a + (b - a) * np.arange(n) / n for a, b, n in zip(knots[:-1], knots[1:], k)]
    return np.append(np.concatenate(pieces), knots[-1])


@dataclass(frozen=True)
class _Parameterisation:
    """TOPP-RA's answer: path speed ``sd`` (ds/dt) at the grid points ``s``, constant ds^2/dt^2 between."""

    spline: ta.SplineInterpolator
    s: Array
    sd: Array

    def sample(self, dt: float, stretch: float) -> tuple[Array, Array, Array]:
        """Slowed down by ``stretch`` (>= 1: the same path, every speed / stretch, every acceleration
        / stretch^2), sampled every ``dt``, ending at rest on the path's end: (times, positions, velocities).
        (Vectorised; toppra's own trajectory object evaluates sample by sample in Python.)"""
        s, sd = self.s, self.sd
        ds = np.diff(s)
        sdd = (sd[1:] ** 2 - sd[:-1] ** 2) / (2.0 * ds)  # constant path acceleration on each interval
        t_grid = np.concatenate([[0.0], np.cumsum(2.0 * ds / np.maximum(sd[:-1] + sd[1:], 1e-12))])
        T = float(t_grid[-1]) * stretch
        n = max(1, int(np.ceil(T / dt)))
        tt = np.arange(n + 1) * dt
        ts = np.minimum(tt, T) / stretch
        i = np.clip(np.searchsorted(t_grid, ts, side="right") - 1, 0, len(ds) - 1)
        tau = ts - t_grid[i]
        si = np.minimum(s[i] + sd[i] * tau + 0.5 * sdd[i] * tau**2, s[-1])
        sdi = np.maximum(sd[i] + sdd[i] * tau, 0.0)
        pos = np.array(self.spline(si))
        vel = np.array(self.spline(si, 1)) * (sdi / stretch)[:, None]
        pos[-1], vel[-1] = self.spline(s[-1]), 0.0
        return tt, pos, vel


def _time_optimal(spline: ta.SplineInterpolator, vmax: Array, amax: Array, dt: float) -> tuple[Array, Array, Array]:
    """TOPP-RA along ``spline``, rest to rest, sampled every ``dt``: (times, positions, velocities).

    toppra meets the limits at its grid points, up to its solver's tolerance; between them (and between
    control samples) the curvature term can overshoot by a few per cent on a tight corner. So the samples
    are measured (velocity and acceleration by finite differences, what the servo loop sees) and, where
    they exceed a limit, the whole run is slowed uniformly until they do not.
    """
    constraints = [ta.constraint.JointVelocityConstraint(np.stack([-vmax, vmax], axis=1)),
                   ta.constraint.JointAccelerationConstraint(np.stack([-amax, amax], axis=1))]
    grid = _grid(np.asarray(spline.ss_waypoints, dtype=float))
    solver = ta.algorithm.TOPPRA(constraints, spline, gridpoints=grid)
    _, sd, _ = solver.compute_parameterization(0.0, 0.0)
    if sd is None or not np.all(np.isfinite(sd)):
        raise MotionError("no time parameterisation within the joint limits was found for the planned path",
                          "plan the motion again")
    timed = _Parameterisation(spline, grid, np.asarray(sd, dtype=float))
    stretch = 1.0
    for _ in range(4):
        tt, pos, vel = timed.sample(dt, stretch)
        over_v = float(np.max(np.abs(np.diff(pos, axis=0)) / (dt * vmax)))
        over_a = float(np.max(np.abs(np.diff(vel, axis=0)) / (dt * amax)))
        if over_v <= 1.0 and over_a <= 1.0:
            break
        stretch *= max(over_v, np.sqrt(over_a)) * (1.0 + 1e-4)
    return tt, pos, vel


def time_parameterise(
    path: ArrayLike,
    velocity_limits: ArrayLike,
    acceleration_limits: ArrayLike,
    dt: float,
    speed_scale: float = 1.0,
    stop_at_waypoints: bool = True,
    corner_angle: float = np.deg2rad(12.0),
    tolerance: float = PATH_TOLERANCE,
) -> Trajectory:
    """Time a joint path time-optimally within the limits (scaled by ``speed_scale`` in (0, 1]), sampled every ``dt``.

    The path is cut into runs at its sharp corners (turns over ``corner_angle``; none when
    ``stop_at_waypoints`` is False): the arm stops at those, so there it is exactly on the
    collision-checked polyline. Each run is a cubic spline within ``tolerance`` of the polyline
    (``_spline_within``; where none is, the arm also stops at the run's sharpest corner), timed by TOPP-RA: the fastest rest-to-rest motion along it under the
    per-joint velocity and acceleration limits (it slows down where the spline curves).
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
    times_list, pos_list, vel_list = [], [], []
    t0 = 0.0
    for spline in _followable_runs(P, stop_at_waypoints, corner_angle, tolerance):
        tt, pos, vel = _time_optimal(spline, vmax, amax, dt)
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
