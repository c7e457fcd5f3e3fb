"""The fingers open during the transit only where the transit is clear at every finger gap on the way.

``PlanningScene.finger_sweep`` / ``sweep_clear`` check a joint path with the fingers anywhere between two
gaps; ``plan_pick(start_gap=)`` records the range in ``PickPlan.transit_gaps``; ``execute_pick`` then starts
the opening (``RobotDriver.start_opening``) before the transit and waits for the rest before the approach.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from test_motion_units import _box_points, _ik, _obj_z, _scene, _sim_world, _top_grasp

from saygrasp.robot.driver import DryRunDriver
from saygrasp.robot.drivers.sim import SimDriver
from saygrasp.robot.execution import execute_pick
from saygrasp.robot.planning import plan_pick


def test_finger_sweep_leaves_no_gap_between_the_checked_finger_boxes():
    scene, arm = _scene()
    g = arm.gripper
    gaps = scene.finger_sweep(0.07, 0.0)
    assert gaps[0] == 0.0 and gaps[-1] == pytest.approx(0.07)
    # Each finger moves half the change in gap: neighbouring boxes touch or overlap.
    assert np.all(np.diff(gaps) / 2 <= g.finger_thickness + 1e-12)
    assert scene.finger_sweep(0.03, 0.03).tolist() == [0.03, 0.03]
    assert scene.finger_sweep(-1.0, 1.0)[[0, -1]].tolist() == [0.0, g.max_opening]  # clipped to the stroke


def test_a_post_between_the_fingers_blocks_closed_fingers_but_not_open_ones():
    # A thin post under the hand, between where the open fingers are: clear at the grasp's opening (70 mm),
    # hit at any gap below about 40 mm. The transit must not be used for opening from closed fingers.
    arm_scene, arm = _scene()
    tip = arm.gripper.pad_depth / 2
    T = _top_grasp(0.45, 0.0, 0.08 + tip, 0.0).T_world_tcp
    q = _ik(arm_scene, T, arm.home_qpos).q
    post = _box_points([0.45, 0.0, 0.04], [0.004, 0.004, 0.08], n=400)
    scene, _ = _scene(points=post)
    path = np.array([q, q + 0.01])
    assert scene.is_valid(q, 0.07) and scene.path_clear_for_gaps(path, 0.07, 0.07, 0.03)
    assert not scene.is_valid(q, 0.0)
    assert not scene.path_clear_for_gaps(path, 0.0, 0.07, 0.03)
    assert scene.sweep_clear(path, 0.0, 0.07, 0.03) is None
    assert scene.sweep_clear(path, 0.068, 0.07, 0.03) == pytest.approx((0.066, 0.072))


def _names(driver: DryRunDriver) -> list[str]:
    return [c[0] for c in driver.commands]


def test_execution_opens_during_the_transit_only_where_the_plan_checked_it():
    scene, arm = _scene()
    grasp = _top_grasp(0.45, 0.0, 0.035, 0.04)
    plan = plan_pick(arm, scene, [grasp], arm.home_qpos, ik=_ik, start_gap=0.0)
    assert plan.transit_gaps == pytest.approx((0.0, 0.072))
    driver = DryRunDriver(arm.home_qpos, closes_to=0.04)
    assert execute_pick(driver, plan).success
    assert _names(driver) == ["start_opening", "move_joints", "open_gripper", "move_joints", "close_gripper",
                              "move_joints"]
    # No start gap given: the transit is checked at the opening only, so the fingers open first.
    first = plan_pick(arm, scene, [grasp], arm.home_qpos, ik=_ik)
    assert first.transit_gaps is None
    driver = DryRunDriver(arm.home_qpos, closes_to=0.04)
    assert execute_pick(driver, first).success
    assert _names(driver)[:2] == ["open_gripper", "move_joints"]
    # The gripper moved since planning (a plan confirmed later): its gap is outside the checked range.
    driver = DryRunDriver(arm.home_qpos, closes_to=0.04)
    driver.opening = 0.0
    assert execute_pick(driver, replace(plan, transit_gaps=(0.03, 0.072))).success
    assert _names(driver)[:2] == ["open_gripper", "move_joints"]


def test_sim_pick_opening_in_transit_reaches_the_opening_before_the_approach():
    size = (0.04, 0.04, 0.06)
    world = _sim_world(size)
    c = [0.45, 0.0, 0.03]
    scene, arm = _scene(points=_box_points(c, size), target_points=_box_points(c, size), box=(c, size))
    driver = SimDriver(world)
    plan = plan_pick(arm, scene, [_top_grasp(0.45, 0.0, 0.035, 0.04)], world.robot.home_qpos, ik=_ik,
                     start_gap=driver.gripper_opening())
    assert plan.transit_gaps is not None
    gaps_at_moves = []
    move = driver.move_joints

    def recording_move(trajectory):
        gaps_at_moves.append(driver.gripper_opening())
        return move(trajectory)

    driver.move_joints = recording_move
    z0 = _obj_z(world)
    out = execute_pick(driver, plan)
    assert out.success, out.reason
    assert _obj_z(world) - z0 > 0.10
    # The approach (the second move) starts with the fingers at the grasp's opening, as it was checked.
    assert gaps_at_moves[1] == pytest.approx(plan.grasp.opening, abs=1e-3)
    assert list(out.timings) == ["transit", "open", "approach", "close", "lift"]
    assert out.timings["open"] < 0.1  # the opening was done during the transit: only the stillness check is left
    assert sum(out.timings.values()) == pytest.approx(driver.sim_time)


def test_stop_during_a_transit_that_opens_ends_stopped_without_another_gripper_command():
    world = _sim_world(obj_xy=(0.45, 0.3))
    scene, arm = _scene()
    calls = []

    def stop_half_way(d: SimDriver) -> None:
        if d.sim_time > 0.3 and not d.halted:
            d.stop()

    driver = SimDriver(world, monitor=stop_half_way)
    plan = plan_pick(arm, scene, [_top_grasp(0.45, 0.0, 0.035, 0.04)], world.robot.home_qpos, ik=_ik,
                     start_gap=driver.gripper_opening())
    for name in ("open_gripper", "close_gripper"):
        original = getattr(driver, name)
        setattr(driver, name, lambda *a, _n=name, _f=original: (calls.append(_n), _f(*a))[1])
    out = execute_pick(driver, plan)
    assert out.stopped and out.stage == "transit" and not out.success
    assert calls == []
    assert driver.sim_time < plan.transit.duration
