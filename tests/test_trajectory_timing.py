"""Time-optimal trajectory timing (TOPP-RA, robot/trajectory.py) and the robot-clock report rows (eval/metrics.py).

Tolerances: velocities and accelerations are measured by finite differences of the control
samples (what the servo loop sees) and must be within the limits up to 1e-6 relative (floating
point); the reported velocities (toppra's derivative) likewise. Positions must stay within
``PATH_TOLERANCE`` (rad, every joint) of the collision-checked polyline.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from saygrasp.eval.metrics import clock_metrics
from saygrasp.robot.trajectory import PATH_TOLERANCE, smooth_corners, time_parameterise, turn_angles

PANDA_V = np.array([2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61])
PANDA_A = np.array([15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0])
DT = 0.002
REL = 1e-6


def _within_limits(tr, vmax, amax):
    fd_v = np.diff(tr.positions, axis=0) / tr.dt
    fd_a = np.diff(tr.velocities, axis=0) / tr.dt
    assert np.all(np.abs(fd_v) <= vmax * (1 + REL))
    assert np.all(np.abs(fd_a) <= amax * (1 + REL))
    assert np.all(np.abs(tr.velocities) <= vmax * (1 + REL))


def _distance_to_polyline(points, path, spacing=2e-5):
    """Max-norm distance of each point to the polyline (sampled every ``spacing``: exact to spacing / 2)."""
    dense = [a + np.linspace(0.0, 1.0, max(2, int(np.ceil(np.max(np.abs(b - a)) / spacing)) + 1))[:, None] * (b - a)
             for a, b in zip(path[:-1], path[1:])]
    return cKDTree(np.vstack(dense)).query(points, p=np.inf)[0]


def _gentle_path(seed):
    """A planner-like path: a few random waypoints, corners cut three times (many gentle corners left)."""
    rng = np.random.default_rng(seed)
    return smooth_corners(rng.uniform(-1.0, 1.0, (4, 7)), lambda q: True, passes=3)


@pytest.mark.parametrize("stop", [True, False])
@pytest.mark.parametrize("seed", [0, 1])
def test_limits_rest_and_clearance_on_planner_like_paths(stop, seed):
    path = _gentle_path(seed)
    tr = time_parameterise(path, PANDA_V, PANDA_A, DT, speed_scale=0.5, stop_at_waypoints=stop)
    _within_limits(tr, 0.5 * PANDA_V, 0.5 * PANDA_A)
    assert np.all(np.diff(tr.times) > 0) and np.allclose(np.diff(tr.times), DT)
    # Starts and ends at rest, exactly on the path's ends.
    assert np.array_equal(tr.start, path[0]) and np.array_equal(tr.end, path[-1])
    assert not tr.velocities[0].any() and not tr.velocities[-1].any()
    assert np.max(np.abs(tr.positions[1] - tr.positions[0])) < 0.5 * PANDA_A.max() * DT**2
    # Never further from the checked polyline than the stated tolerance (plus the sampling of the check).
    assert np.max(_distance_to_polyline(tr.positions, path)) <= PATH_TOLERANCE + 1e-5


def test_stops_exactly_on_sharp_corners():
    path = np.array([[0.0, 0.0, 0.0], [0.6, 0.1, 0.0], [0.6, 0.8, -0.2], [0.0, 0.9, 0.4]])
    assert np.all(turn_angles(path) > np.deg2rad(12.0))
    vmax, amax = np.array([1.0, 1.5, 2.0]), np.array([4.0, 6.0, 8.0])
    tr = time_parameterise(path, vmax, amax, DT)
    _within_limits(tr, vmax, amax)
    for q in path[1:-1]:
        k = int(np.argmin(np.max(np.abs(tr.positions - q), axis=1)))
        assert np.max(np.abs(tr.positions[k] - q)) < 1e-12  # passes through the corner itself
        assert not tr.velocities[k].any()  # at rest there
    # Between corners the segments are straight, and so is the motion: on the polyline to rounding.
    assert np.max(_distance_to_polyline(tr.positions, path)) <= 1e-5


def test_straight_move_is_the_time_optimal_synchronised_profile():
    # One straight segment: the optimum is the trapezoid of the most limited joint, which TOPP-RA must find.
    a, b = np.zeros(7), np.array([1.2, -0.8, 0.5, -1.5, 0.3, 1.0, -0.2])
    tr = time_parameterise(np.stack([a, b]), PANDA_V, PANDA_A, DT)
    L, d = np.linalg.norm(b - a), (b - a) / np.linalg.norm(b - a)
    v, acc = np.min(PANDA_V / np.abs(d)), np.min(PANDA_A / np.abs(d))
    T = L / v + v / acc if L > v * v / acc else 2 * np.sqrt(L / acc)
    assert T - DT <= tr.duration <= T * 1.01 + DT
    _within_limits(tr, PANDA_V, PANDA_A)


def test_dense_curved_path_is_followed_without_stops():
    # A Cartesian line's joint path: dense waypoints on a smooth curve, timed without stops.
    s = np.linspace(0.0, 1.0, 40)[:, None]
    path = np.hstack([0.8 * s, 0.3 * np.sin(3 * s), -0.5 * s**2, 0.2 * np.cos(2 * s), 0.1 * s, -0.4 * s, 0.6 * s])
    tr = time_parameterise(path, PANDA_V, PANDA_A, DT, speed_scale=0.15, stop_at_waypoints=False)
    _within_limits(tr, 0.15 * PANDA_V, 0.15 * PANDA_A)
    speed = np.linalg.norm(tr.velocities, axis=1)
    assert np.all(speed[len(speed) // 10: -len(speed) // 10] > 0.0)  # no stop along the way
    assert np.max(_distance_to_polyline(tr.positions, path)) <= PATH_TOLERANCE + 1e-5


def test_bad_limits_are_refused():
    path = np.array([[0.0, 0.0], [1.0, 1.0]])
    with pytest.raises(ValueError):
        time_parameterise(path, [1.0], [1.0, 1.0], DT)
    with pytest.raises(ValueError):
        time_parameterise(path, [1.0, 0.0], [1.0, 1.0], DT)


def test_clock_rows_add_thinking_and_motion_on_the_sim_clock():
    think = {"speech": 0.5, "language": 0.1, "perception": 0.3, "grasp": 0.1, "motion": 0.2, "execution": 9.0}
    lifted = {"timings": think, "robot_time": {"pick": {"transit": 2.0, "lift": 1.0}, "place": {}, "lifted": True}}
    failed = {"timings": think, "robot_time": {"pick": {"transit": 1.0}, "place": {}, "lifted": False}}
    refused = {"timings": {"language": 0.1}, "robot_time": {"pick": {}, "place": {}, "lifted": False}}
    placed = {"timings": {**think, "place_planning": 0.4},
              "robot_time": {"pick": {"lift": 3.0}, "place": {"transit": 2.0}, "lifted": True, "placed": True}}
    rows = dict(clock_metrics([lifted, failed, refused]))
    assert rows["robot motion time, sim clock (s)"] == pytest.approx((3.0 + 1.0) / 2)  # the arm moved twice
    # Thinking (not the physics' wall time, "execution") plus the pick on the sim clock, lifted episodes only.
    assert rows["total, speech end -> lifted (s)"] == pytest.approx(1.2 + 3.0)
    assert "total, speech end -> placed (s)" not in rows
    rows = dict(clock_metrics([placed]))
    assert rows["total, speech end -> lifted (s)"] == pytest.approx(1.6 + 3.0)
    assert rows["total, speech end -> placed (s)"] == pytest.approx(1.6 + 5.0)
