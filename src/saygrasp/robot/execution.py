"""Run a pick plan on a robot and judge the result from the robot's own signals.

The sequence: open the fingers to the grasp's opening, transit to the
pre-grasp (the two at once where the plan checked the transit at every finger
gap on the way, ``PickPlan.transit_gaps``; the fingers are at the opening
before the approach starts either way), approach, close with the gripper's force limit, lift. Success is
decided only from what the robot itself measures: after closing, the fingers
must have stopped short of fully closed (something is between them); after
the lift they must still be apart (it did not slip out), and where the driver
has a contact signal it must still report contact. On a failure the arm stops
safely: it opens the fingers and backs out along the approach when it is
still at the object; after a failed lift it opens and stays where it is (clear
of the table, above the object's place).
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import TypeVar

import numpy as np
from numpy.typing import NDArray

from saygrasp.robot.driver import RobotDriver
from saygrasp.robot.outcome import Outcome, Stage
from saygrasp.robot.planning import PickPlan, PlacePlan
from saygrasp.robot.trajectory import Trajectory

log = logging.getLogger(__name__)

T = TypeVar("T")


@dataclass(frozen=True)
class ExecutionOptions:
    # The fingers count as "fully closed" (nothing held) below this gap (m). Thin
    # objects lower it to half their planned width, never below 1.5 mm. Where the pads
    # feel contact, only a gap under 1.5 mm is: the fingers stopped on something
    # thinner than planned (a spoon's handle turned 90 degrees between them: 3.9 mm
    # held where 8 mm was planned), and the lift tells whether it is held.
    empty_gap: float = 0.004
    min_empty_gap: float = 0.0015
    # After the lift the gap may shrink at most this much (m) from where it closed.
    max_slip: float = 0.010


def robot_clock(driver: RobotDriver) -> Callable[[], float]:
    """The robot's own clock, for ``Outcome.timings``: the simulator's (``sim_time``, what the arm's motion
    takes in simulated seconds, not what computing the physics took) where the driver has one, else the
    wall clock (a real arm moves in real time)."""
    if hasattr(driver, "sim_time"):
        return lambda: float(getattr(driver, "sim_time"))
    return time.perf_counter


def _empty_gap(plan: PickPlan, opts: ExecutionOptions) -> float:
    return max(opts.min_empty_gap, min(opts.empty_gap, 0.5 * plan.grasp.object_width))


def _nothing_between(gap: float, contact: bool | None, empty: float, opts: ExecutionOptions) -> bool:
    """Whether fingers stopped at ``gap`` hold nothing (``contact``: the pads' contact sense, None if unknown)."""
    return gap < opts.min_empty_gap or (gap < empty and contact is not True)


def _back_out(plan: PickPlan, q_now: NDArray[np.float64]) -> Trajectory:
    """The approach run backwards from the sample nearest to where the arm is now (it may have been
    stopped part way in), to the pre-grasp; starting at the current configuration, never jumping ahead."""
    app = plan.approach
    k = int(np.argmin(np.linalg.norm(app.positions - np.asarray(q_now, dtype=float), axis=1)))
    pos = np.vstack([np.asarray(q_now, dtype=float)[None], app.positions[k::-1]])
    vel = np.vstack([np.zeros((1, pos.shape[1])), -app.velocities[k::-1]])
    return Trajectory(np.arange(len(pos)) * app.dt, pos, vel, app.dt)


def _stopped(driver: RobotDriver, stage: Stage, timings: dict[str, float]) -> Outcome:
    """A run someone stopped: nothing more is sent (no opening, no backing out: the hand keeps what it holds)."""
    log.info("stopped on request during %s", stage)
    return Outcome(False, stage, f"stopped on request during the {stage}: the arm holds where it is",
                   driver.gripper_opening(), driver.in_contact(), False, timings, stopped=True)


def _open_while_moving(driver: RobotDriver, plan: PickPlan) -> bool:
    """Whether the fingers may open during the transit: the plan checked the transit clear at every gap
    in ``plan.transit_gaps`` and the gap now lies in that range (a plan confirmed later, after the
    gripper moved, may have a gap outside it: then it opens first, as the transit was checked at the opening)."""
    gaps = plan.transit_gaps
    return gaps is not None and gaps[0] <= driver.gripper_opening() <= gaps[1]


def execute_pick(driver: RobotDriver, plan: PickPlan, options: ExecutionOptions | None = None) -> Outcome:
    """Execute ``plan`` on ``driver``; the returned Outcome says whether the object is held, and why (not)."""
    opts = options or ExecutionOptions()
    timings: dict[str, float] = {}
    empty = _empty_gap(plan, opts)

    clock = robot_clock(driver)

    def stage(name: str, fn: Callable[[], T]) -> T:
        t = clock()
        result = fn()
        timings[name] = clock() - t
        return result

    def fail(name: Stage, reason: str, retreat: bool) -> Outcome:
        if driver.halted:
            return _stopped(driver, name, timings)
        retreated = False
        driver.open_gripper(plan.grasp.opening)
        if retreat:
            retreated = bool(driver.move_joints(_back_out(plan, driver.joint_positions())))
        log.info("pick failed at %s: %s", name, reason)
        return Outcome(False, name, reason, driver.gripper_opening(), driver.in_contact(), retreated, timings)

    overlap = _open_while_moving(driver, plan)
    if overlap:
        driver.start_opening(plan.grasp.opening)
    else:
        stage("open", lambda: driver.open_gripper(plan.grasp.opening))
    if not stage("transit", lambda: driver.move_joints(plan.transit)):
        if driver.halted:
            return _stopped(driver, "transit", timings)
        return Outcome(False, "transit", "the arm stopped on the way to the object (tracking error or fault)",
                       driver.gripper_opening(), driver.in_contact(), False, timings)
    if overlap:  # the approach is checked at the grasp's opening only: the fingers must be there first
        stage("open", lambda: driver.open_gripper(plan.grasp.opening))
        if driver.halted:
            return _stopped(driver, "open", timings)
    if not stage("approach", lambda: driver.move_joints(plan.approach)):
        return fail("approach", "the arm stopped while approaching the object", retreat=True)
    closed_at = stage("close", lambda: driver.close_gripper(plan.close_force))
    if driver.halted:
        return _stopped(driver, "close", timings)
    if _nothing_between(closed_at, driver.in_contact(), empty, opts):
        return fail("close", f"the fingers closed fully ({closed_at * 1000:.1f} mm): nothing between them",
                    retreat=True)
    if driver.in_contact() is False:
        return fail("close", "the fingers stopped but feel no contact", retreat=True)
    lifted_ok = stage("lift", lambda: driver.move_joints(plan.lift))
    gap, contact = driver.gripper_opening(), driver.in_contact()
    if not lifted_ok:
        return fail("lift", "the arm stopped while lifting", retreat=False)
    if _nothing_between(gap, contact, empty, opts):
        return fail("lift", f"the object slipped out during the lift (finger gap {gap * 1000:.1f} mm)", retreat=False)
    if closed_at - gap > opts.max_slip:
        return fail("lift", f"the fingers closed further by {(closed_at - gap) * 1000:.1f} mm during the lift: "
                    "the object is slipping", retreat=False)
    if contact is False:
        return fail("lift", "the fingers lost contact during the lift", retreat=False)
    return Outcome(True, "done", f"holding the object {plan.lift_height * 100:.0f} cm up, finger gap "
                   f"{gap * 1000:.1f} mm", gap, contact, False, timings)


def execute_place(driver: RobotDriver, plan: PlacePlan, options: ExecutionOptions | None = None) -> Outcome:
    """Carry the held object to ``plan``'s spot, set it down, open, back off.

    Refuses to start (success False, stage "transit") when the fingers say
    nothing is held. A move that stops early ends with the gripper kept closed
    (the object is not dropped mid-air).
    """
    opts = options or ExecutionOptions()
    timings: dict[str, float] = {}
    empty = max(opts.min_empty_gap, min(opts.empty_gap, 0.5 * plan.held_width))

    clock = robot_clock(driver)

    def stage(name: str, fn: Callable[[], T]) -> T:
        t = clock()
        result = fn()
        timings[name] = clock() - t
        return result

    def result(ok: bool, name: Stage, reason: str, retreated: bool = False) -> Outcome:
        if not ok and driver.halted:
            return _stopped(driver, name, timings)
        return Outcome(ok, name, reason, driver.gripper_opening(), driver.in_contact(), retreated, timings)

    if _nothing_between(driver.gripper_opening(), driver.in_contact(), empty, opts):
        return result(False, "transit", "nothing is held (the fingers are closed): nothing to place")
    if not stage("transit", lambda: driver.move_joints(plan.transit)):
        return result(False, "transit", "the arm stopped on the way to the place spot; still holding the object")
    if not stage("place", lambda: driver.move_joints(plan.lower)):
        return result(False, "place", "the arm stopped while setting the object down; still holding it")
    stage("release", lambda: driver.open_gripper(plan.release_opening))
    if not stage("retreat", lambda: driver.move_joints(plan.retreat)):
        return result(False, "retreat", "released the object but the arm stopped while backing off")
    if driver.in_contact():
        return result(False, "retreat", "the fingers still touch the object after backing off")
    return result(True, "done", "the object is set down and the hand is clear", retreated=True)
