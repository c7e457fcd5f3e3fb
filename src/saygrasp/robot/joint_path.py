"""Collision-free joint paths: OMPL's RRT-Connect between two configurations, then shortcutting and
corner smoothing, checked with the caller's validity test (a ``PlanningScene``)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import ompl.base as ob
import ompl.geometric as og
import ompl.util as ou
from numpy.typing import ArrayLike, NDArray

from saygrasp.core.errors import MotionError
from saygrasp.robot.trajectory import segment_is_valid, shortcut, smooth_corners

Array = NDArray[np.float64]

# OMPL logs every solve to stdout at INFO; keep its warnings and errors only.
ou.setLogLevel(ou.LogLevel.LOG_WARN)


def plan_joint_path(
    is_valid: Callable[[Array], bool],
    q_start: ArrayLike,
    q_goal: ArrayLike,
    lower: ArrayLike,
    upper: ArrayLike,
    time_limit: float = 1.0,
    resolution: float = 0.03,
    rng: np.random.Generator | None = None,
    simplify: bool = True,
) -> Array:
    """A collision-free joint path (K, n) from ``q_start`` to ``q_goal`` (straight if that is free).

    Raises ``MotionError`` when the start or goal is in collision or RRT-Connect
    finds no path within ``time_limit`` seconds. ``resolution``: the largest
    joint step (rad) between checked states along every edge.
    """
    q_start, q_goal = np.asarray(q_start, float), np.asarray(q_goal, float)
    lower, upper = np.asarray(lower, float), np.asarray(upper, float)
    rng = rng or np.random.default_rng(0)
    if not is_valid(q_start):
        raise MotionError("the arm's start configuration is in collision",
                          "move the arm clear of the table and objects first")
    if not is_valid(q_goal):
        raise MotionError("the goal configuration is in collision", "choose another grasp or goal")
    if segment_is_valid(q_start, q_goal, is_valid, resolution):
        return np.stack([q_start, q_goal])
    raw = _rrt_connect(is_valid, q_start, q_goal, lower, upper, time_limit, resolution)
    path = _simplified(raw, is_valid, rng, resolution) if simplify else raw
    # Edges were checked every `resolution` rad; a joint step that size can move the hand
    # centimetres, so a corner may clip an obstacle between checks. Verify the result
    # three times finer, and if it fails, simplify again at that resolution.
    fine = resolution / 3.0
    if not _path_is_valid(path, is_valid, fine):
        if not _path_is_valid(raw, is_valid, fine):
            if resolution <= 0.005:
                raise MotionError("the planner's path grazes an obstacle between its checks",
                                  "clear the way or plan with a finer resolution")
            return plan_joint_path(is_valid, q_start, q_goal, lower, upper, time_limit, fine, rng, simplify)
        path = _simplified(raw, is_valid, rng, fine) if simplify else raw
    return path


def _rrt_connect(is_valid: Callable[[Array], bool], q_start: Array, q_goal: Array, lower: Array, upper: Array,
                 time_limit: float, resolution: float) -> Array:
    """RRT-Connect's raw path (K, n), its ends exactly ``q_start`` and ``q_goal``."""
    n = q_start.size
    space = ob.RealVectorStateSpace(n)
    bounds = ob.RealVectorBounds(n)
    for i in range(n):
        bounds.setLow(i, float(lower[i]))
        bounds.setHigh(i, float(upper[i]))
    space.setBounds(bounds)
    setup = og.SimpleSetup(space)

    def check(state: ob.State) -> bool:
        return bool(is_valid(np.fromiter((state[i] for i in range(n)), float, n)))

    setup.setStateValidityChecker(check)
    info = setup.getSpaceInformation()
    # OMPL's resolution is a fraction of the space's extent; ours is a joint step.
    info.setStateValidityCheckingResolution(min(0.5, resolution / space.getMaximumExtent()))
    start, goal = space.allocState(), space.allocState()
    for i in range(n):
        start[i], goal[i] = float(q_start[i]), float(q_goal[i])
    setup.setStartAndGoalStates(start, goal)
    setup.setPlanner(og.RRTConnect(info))
    solved = setup.solve(float(time_limit))
    if not solved or not setup.haveExactSolutionPath():
        raise MotionError(f"the planner found no collision-free path within {time_limit:.1f} s",
                          "clear the way or give the planner more time (time_limit)")
    path_geo = setup.getSolutionPath()
    raw = np.array([[path_geo.getState(k)[i] for i in range(n)] for k in range(path_geo.getStateCount())])
    raw[0], raw[-1] = q_start, q_goal
    return raw


def _simplified(raw: Array, is_valid: Callable[[Array], bool], rng: np.random.Generator, resolution: float) -> Array:
    path = shortcut(raw, is_valid, rng, resolution=resolution)
    return smooth_corners(path, is_valid, resolution=resolution)


def _path_is_valid(path: Array, is_valid: Callable[[Array], bool], resolution: float) -> bool:
    return all(segment_is_valid(a, b, is_valid, resolution) for a, b in zip(path[:-1], path[1:]))
