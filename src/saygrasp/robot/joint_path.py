"""Collision-free joint paths: OMPL's RRT-Connect between two configurations, then OMPL's
``PathSimplifier`` shortcuts and our corner cuts (``trajectory.smooth_corners``), every new edge checked
with the caller's validity test (a ``PlanningScene``).

OMPL's shortcutting replaced a hand-written one (a greedy pass, then 60 random
pairs). On ``bench_grasp_motion.py --quick`` every one of the 132 trials kept
its outcome and grasp; on transits around a 25 cm wall (6 goals x 4 runs per
arm) the joint paths came out 4.7 -> 2.9 rad (Panda) and 9.2 -> 2.7 rad
(UR5e) long, the timed transits 3.8 -> 2.6 s and 5.1 -> 2.6 s. OMPL's
``smoothBSpline`` in place of the corner cuts was no better there (2.5 s vs
2.6 s Panda, 2.4 s vs 2.3 s UR5e) and planned slower. The planner and the
simplifier draw from OMPL's own random generator, seeded from the plan's inputs before each plan
(``_seed_from``): the same start, goal and scene give the same path in any process, so a run replays.
"""

from __future__ import annotations

import zlib
from collections.abc import Callable

import numpy as np
import ompl.base as ob
import ompl.geometric as og
import ompl.util as ou
from numpy.typing import ArrayLike, NDArray

from saygrasp.core.errors import MotionError
from saygrasp.robot.trajectory import segment_is_valid, smooth_corners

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
    simplify: bool = True,
) -> Array:
    """A collision-free joint path (K, n) from ``q_start`` to ``q_goal`` (straight if that is free).

    Raises ``MotionError`` when the start or goal is in collision or RRT-Connect
    finds no path within ``time_limit`` seconds. ``resolution``: the largest
    joint step (rad) between checked states along every edge.
    """
    q_start, q_goal = np.asarray(q_start, float), np.asarray(q_goal, float)
    lower, upper = np.asarray(lower, float), np.asarray(upper, float)
    if not is_valid(q_start):
        raise MotionError("the arm's start configuration is in collision",
                          "move the arm clear of the table and objects first")
    if not is_valid(q_goal):
        raise MotionError("the goal configuration is in collision", "choose another grasp or goal")
    if segment_is_valid(q_start, q_goal, is_valid, resolution):
        return np.stack([q_start, q_goal])
    raw = _rrt_connect(is_valid, q_start, q_goal, lower, upper, time_limit, resolution)
    path = simplify_path(raw, is_valid, lower, upper, resolution) if simplify else raw
    # Edges were checked every `resolution` rad; a joint step that size can move the hand
    # centimetres, so a corner may clip an obstacle between checks. Verify the result
    # three times finer, and if it fails, simplify again at that resolution.
    fine = resolution / 3.0
    if not _path_is_valid(path, is_valid, fine):
        if not _path_is_valid(raw, is_valid, fine):
            if resolution <= 0.005:
                raise MotionError("the planner's path grazes an obstacle between its checks",
                                  "clear the way or plan with a finer resolution")
            return plan_joint_path(is_valid, q_start, q_goal, lower, upper, time_limit, fine, simplify)
        path = simplify_path(raw, is_valid, lower, upper, fine) if simplify else raw
    return path


def _space_information(is_valid: Callable[[Array], bool], lower: Array, upper: Array,
                       resolution: float) -> tuple[ob.RealVectorStateSpace, ob.SpaceInformation]:
    """The joint space within its limits, states checked with ``is_valid``, edges every ``resolution`` rad."""
    n = lower.size
    space = ob.RealVectorStateSpace(n)
    bounds = ob.RealVectorBounds(n)
    for i in range(n):
        bounds.setLow(i, float(lower[i]))
        bounds.setHigh(i, float(upper[i]))
    space.setBounds(bounds)
    info = ob.SpaceInformation(space)

    def check(state: ob.State) -> bool:
        return bool(is_valid(np.fromiter((state[i] for i in range(n)), float, n)))

    info.setStateValidityChecker(check)
    # OMPL's resolution is a fraction of the space's extent; ours is a joint step.
    info.setStateValidityCheckingResolution(min(0.5, resolution / space.getMaximumExtent()))
    info.setup()
    return space, info


def _state(space: ob.RealVectorStateSpace, q: Array) -> ob.State:
    st = space.allocState()
    for i in range(q.size):
        st[i] = float(q[i])
    return st


def _as_array(path: og.PathGeometric, n: int) -> Array:
    return np.array([[path.getState(k)[i] for i in range(n)] for k in range(path.getStateCount())])


def _seed_from(*arrays: Array) -> None:
    """Seed OMPL's generator of random-number streams from the plan's inputs (rounded to 1e-6 rad).

    Every sampler and simplifier made after this draws a stream fixed by that seed, so a plan no
    longer depends on how many plans the process made before it (a test's outcome on the suite's order).
    OMPL reports an error when the seed changes after its first use; that is the point here, so it is hushed.
    """
    data = b"".join(np.round(np.asarray(a, float), 6).tobytes() for a in arrays)
    seed = (zlib.crc32(data) & 0x7FFFFFFF) or 1  # OMPL ignores a seed of 0
    ou.setLogLevel(ou.LogLevel.LOG_NONE)
    try:
        ou.RNG.setSeed(seed)
    finally:
        ou.setLogLevel(ou.LogLevel.LOG_WARN)


def _rrt_connect(is_valid: Callable[[Array], bool], q_start: Array, q_goal: Array, lower: Array, upper: Array,
                 time_limit: float, resolution: float) -> Array:
    """RRT-Connect's raw path (K, n), its ends exactly ``q_start`` and ``q_goal``."""
    _seed_from(q_start, q_goal, lower, upper)
    space, info = _space_information(is_valid, lower, upper, resolution)
    setup = og.SimpleSetup(info)
    setup.setStartAndGoalStates(_state(space, q_start), _state(space, q_goal))
    setup.setPlanner(og.RRTConnect(info))
    solved = setup.solve(float(time_limit))
    if not solved or not setup.haveExactSolutionPath():
        raise MotionError(f"the planner found no collision-free path within {time_limit:.1f} s",
                          "clear the way or give the planner more time (time_limit)")
    raw = _as_array(setup.getSolutionPath(), q_start.size)
    raw[0], raw[-1] = q_start, q_goal
    return raw


def simplify_path(raw: ArrayLike, is_valid: Callable[[Array], bool], lower: ArrayLike, upper: ArrayLike,
                  resolution: float) -> Array:
    """A shorter path with the same ends, inside the free space: OMPL's shortcutting (its greedy rope
    pass, then random vertex pairs), then corner cuts; every new edge checked every ``resolution`` rad."""
    raw, lower, upper = np.asarray(raw, float), np.asarray(lower, float), np.asarray(upper, float)
    _seed_from(raw, lower, upper)
    space, info = _space_information(is_valid, lower, upper, resolution)
    path = og.PathGeometric(info)
    for q in raw:
        path.append(_state(space, q))
    simplifier = og.PathSimplifier(info)
    simplifier.ropeShortcutPath(path)
    simplifier.reduceVertices(path)
    short = _as_array(path, raw.shape[1])
    short[0], short[-1] = raw[0], raw[-1]
    return smooth_corners(short, is_valid, resolution=resolution)


def _path_is_valid(path: Array, is_valid: Callable[[Array], bool], resolution: float) -> bool:
    return all(segment_is_valid(a, b, is_valid, resolution) for a, b in zip(path[:-1], path[1:]))
