"""Plan and run one straight push (``grasp/push.py`` chose where): the fingers closed, down beside the
object, along the table through it, and straight up again.

The hand points down and its fingers' front faces the push (TCP x along the push; the half-turn twin is
tried too, as for grasps). Down to the push height: clear of the object, and of everything else by the
approach's contact clearance (``MotionOptions.contact_clearance``). The stroke and the rise: the hand may
touch the object (its observed points are the scene's target), never anything else, and the arm never.
Down and up at ``cartesian_speed_scale`` of the limits, the stroke at half that. A blocked stroke stops
where it is (the driver's tracking check); the hand then backs out along the stroke and goes up the way
it came down.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from saygrasp.arms.models import RobotModel
from saygrasp.core.errors import MotionError
from saygrasp.core.push import Push
from saygrasp.robot.cartesian import cartesian_path, track_pose
from saygrasp.robot.collision import PlanningScene
from saygrasp.robot.driver import RobotDriver
from saygrasp.robot.joint_path import plan_joint_path
from saygrasp.robot.planning import MotionOptions, robot_ik, timed
from saygrasp.robot.trajectory import Trajectory

Array = NDArray[np.float64]
RISE = 0.10  # m above the push's start: where the hand comes down from
# After the push the hand rises until its fingertips are this far (m) above the object's top: the next view's
# obstacles (the object, seen from the camera, grown by the planner's clearance) must not take the arm in.
CLEAR_ABOVE = 0.12


@dataclass(frozen=True)
class PushPlan:
    """transit (fingers closed) -> above the start, down, the stroke, up."""

    push: Push
    transit: Trajectory
    down: Trajectory
    stroke: Trajectory
    up: Trajectory
    planning_time: float
    back: Trajectory | None = None  # from the top of the rise back to where the arm started (out of the view)


@dataclass(frozen=True)
class PushOutcome:
    success: bool
    reason: str
    hand_clear: bool = False  # the hand rose from the stroke, finished or not (not stopped on the way)


def push_poses(push: Push) -> list[Array]:
    """The TCP pose at the stroke's start, in both half-turn twins: pointing down, x along the push."""
    d = np.array([push.direction[0], push.direction[1], 0.0])
    z = np.array([0.0, 0.0, -1.0])
    T = np.eye(4)
    T[:3, :3] = np.column_stack([d, np.cross(z, d), z])
    T[:3, 3] = push.start
    twin = T.copy()
    twin[:3, :2] *= -1.0  # turned half a turn about the approach axis
    return [T, twin]


def _shifted(T: Array, offset: ArrayLike) -> Array:
    out = T.copy()
    out[:3, 3] += np.asarray(offset, float)
    return out


def plan_push(robot: RobotModel, scene: PlanningScene, push: Push, q_start: ArrayLike,
              options: MotionOptions | None = None, back: bool = False) -> PushPlan:
    """The push's four moves (and with ``back`` a fifth, from the top of the rise back to ``q_start``: the
    next view then sees the table without the arm over it), or ``MotionError`` (nothing moved) when none of
    its twins can be made."""
    opts = options or MotionOptions()
    t0 = time.perf_counter()
    q_start = np.asarray(q_start, float)
    up = np.array([0.0, 0.0, RISE])
    travel = np.array([push.direction[0], push.direction[1], 0.0]) * push.travel
    problems = []
    for T_start in push_poses(push):
        try:
            T_above = _shifted(T_start, up)
            q, pe, re = track_pose(scene, q_start, T_above, iterations=60)
            if pe > opts.ik_position_tol or re > opts.ik_rotation_tol:
                res = robot_ik(scene, T_above, q_start)
                if not res.success:
                    raise MotionError(f"no IK solution above the push ({res.message})", "")
                q = np.asarray(res.q, float)

            def clear(q: Array) -> list:  # the way down beside the object: as close to others as an approach
                return scene.collisions(q, 0.0, clearance=opts.contact_clearance)

            def touching(q: Array) -> list:
                return scene.collisions(q, 0.0, allow_target=True, clearance=opts.contact_clearance)

            if scene.collisions(q, 0.0):
                raise MotionError(f"above the push the arm would collide ({scene.collisions(q, 0.0)[0][0]})", "")
            kw = dict(position_tol=opts.ik_position_tol, rotation_tol=opts.ik_rotation_tol)
            down = cartesian_path(scene, q, T_start, what="way down to the push", check=clear, **kw)
            stroke = cartesian_path(scene, down[-1], _shifted(T_start, travel), what="push", check=touching, **kw)
            T_end = _shifted(T_start, travel)
            T_end[2, 3] = max(T_end[2, 3] + RISE, push.top + CLEAR_ABOVE)
            rise = cartesian_path(scene, stroke[-1], T_end, what="rise after the push", check=touching, **kw)
            remaining = max(0.05, opts.total_time_limit - (time.perf_counter() - t0))
            transit = plan_joint_path(lambda q: scene.is_valid(q, 0.0), q_start, q, robot.joint_lower,
                                      robot.joint_upper, time_limit=min(opts.time_limit, remaining),
                                      resolution=opts.resolution)
            home = None
            if back:
                home = plan_joint_path(lambda q: scene.is_valid(q, 0.0), rise[-1], q_start, robot.joint_lower,
                                       robot.joint_upper, time_limit=min(opts.time_limit, remaining),
                                       resolution=opts.resolution)
        except MotionError as err:
            problems.append(err.problem)
            continue
        slow = opts.cartesian_speed_scale
        return PushPlan(push, timed(robot, opts, transit, opts.speed_scale, True, opts.acceleration_scale),
                        timed(robot, opts, down, slow, False), timed(robot, opts, stroke, 0.5 * slow, False),
                        timed(robot, opts, rise, slow, False), time.perf_counter() - t0,
                        None if home is None else timed(robot, opts, home, opts.speed_scale, True,
                                                        opts.acceleration_scale))
    raise MotionError(f"the push cannot be made ({problems[0]})", "clear some space around it")


def execute_push(driver: RobotDriver, plan: PushPlan, force: float) -> PushOutcome:
    """Close the fingers, make the push, rise. A stroke the arm could not finish (blocked) still rises
    from where it stopped, unless someone stopped the arm."""
    driver.close_gripper(force)
    for name, move in (("transit", plan.transit), ("way down", plan.down)):
        if not driver.move_joints(move):
            return PushOutcome(False, f"the arm stopped on the {name} to the push")
    pushed = driver.move_joints(plan.stroke)
    if driver.halted:
        return PushOutcome(False, "stopped on request during the push: the arm holds where it is")
    rise = plan.up if pushed else _rise_from(driver, plan)
    if not driver.move_joints(rise):
        return PushOutcome(False, "the arm stopped while rising after the push")
    if pushed and plan.back is not None and not driver.move_joints(plan.back):
        return PushOutcome(False, "the arm stopped on its way back after the push")
    return PushOutcome(pushed, "pushed" if pushed else "the push was blocked part way; the hand rose from there", True)


def _rise_from(driver: RobotDriver, plan: PushPlan) -> Trajectory:
    """Back along the stroke from its sample nearest to where the arm stopped, then up the way it came
    down (each sample at its planned speed, reversed: never jumping ahead)."""
    stroke, down = plan.stroke, plan.down
    q_now = driver.joint_positions()
    k = int(np.argmin(np.linalg.norm(stroke.positions - q_now, axis=1)))
    pos = np.vstack([q_now[None], stroke.positions[k::-1], down.positions[::-1]])
    vel = np.vstack([np.zeros((1, len(q_now))), -stroke.velocities[k::-1], -down.velocities[::-1]])
    return Trajectory(np.arange(len(pos)) * stroke.dt, pos, vel, stroke.dt)
