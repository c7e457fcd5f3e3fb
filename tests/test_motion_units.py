"""Motion stage on a small test arm: trajectories, collision scene, planning, execution, drivers, bad input."""

from __future__ import annotations

from types import SimpleNamespace

import mujoco
import numpy as np
import pytest
from motion_test_arm import add_test_arm

from saygrasp.core.errors import MotionError
from saygrasp.core.grasp import Grasp
from saygrasp.robot.collision import PlanningScene
from saygrasp.robot.occupancy import voxel_columns
from saygrasp.robot.driver import DryRunDriver, RobotDriver
from saygrasp.robot.drivers.sim import SimDriver
from saygrasp.robot.execution import execute_pick
from saygrasp.robot.cartesian import track_pose
from saygrasp.robot.joint_path import plan_joint_path, simplify_path
from saygrasp.robot.planning import plan_pick
from saygrasp.robot.trajectory import segment_is_valid, smooth_corners, time_parameterise

TOP_DOWN = np.diag([1.0, -1.0, -1.0])  # TCP z (approach) pointing down


def _ik(scene, T, q_seed):
    """IK stand-in for the robot stage's solver: damped least squares from a few seeds."""
    best = None
    for seed in (q_seed, scene.robot.home_qpos):
        q, pe, re = track_pose(scene, seed, T, iterations=300)
        if best is None or pe + 0.1 * re < best[1] + 0.1 * best[2]:
            best = (q, pe, re)
    q, pe, re = best
    return SimpleNamespace(q=q, success=pe < 1e-3 and re < 1e-2, position_error=pe, rotation_error=re,
                           message=f"{pe * 1000:.1f} mm, {np.rad2deg(re):.1f} deg")


def _scene(points=None, target_points=None, box=None):
    holder = {}

    def build(spec):
        holder["arm"] = add_test_arm(spec)
        return holder["arm"]

    import trimesh

    mesh = T = None
    if box is not None:
        centre, size = box
        mesh = trimesh.creation.box(extents=size)
        T = np.eye(4)
        T[:3, 3] = centre
    scene = PlanningScene.from_observation(build, 0.0, points, target_points=target_points, target_mesh=mesh,
                                           T_world_target=T)
    return scene, holder["arm"]


def _box_points(centre, size, n=400, seed=0):
    rng = np.random.default_rng(seed)
    return np.asarray(centre) + rng.uniform(-0.5, 0.5, (n, 3)) * np.asarray(size)


def _top_grasp(x, y, z, width, opening=0.07):
    T = np.eye(4)
    T[:3, :3] = TOP_DOWN
    T[:3, 3] = [x, y, z]
    return Grasp(T_world_tcp=T, opening=opening, object_width=width, kind="top_down", score=1.0)


# ------------------------------------------------------------------ trajectories
def test_time_parameterise_respects_limits_and_endpoints():
    rng = np.random.default_rng(1)
    path = rng.uniform(-1, 1, (5, 6))
    vmax, amax = np.linspace(1.0, 2.0, 6), np.linspace(3.0, 6.0, 6)
    for stop in (True, False):
        tr = time_parameterise(path, vmax, amax, dt=0.002, speed_scale=0.8, stop_at_waypoints=stop)
        assert np.allclose(tr.start, path[0]) and np.allclose(tr.end, path[-1])
        assert np.all(np.diff(tr.times) > 0)
        assert np.all(np.abs(tr.velocities) <= 0.8 * vmax + 1e-9)
        # Finite-difference velocity agrees with the reported one and stays under the limit.
        fd = np.diff(tr.positions, axis=0) / tr.dt
        assert np.all(np.abs(fd) <= 0.8 * vmax + 1e-6)
        if stop:  # every corner is sharp here: it stops there, so accelerations stay bounded too
            acc = np.diff(tr.velocities, axis=0) / tr.dt
            assert np.all(np.abs(acc) <= 0.8 * amax + 1e-6)
            for q in path[1:-1]:  # passes through each waypoint
                assert np.min(np.linalg.norm(tr.positions - q, axis=1)) < 1e-9


def test_shortcut_and_smoothing_keep_path_valid():
    # Free space: outside a ball of radius 0.5 around the origin (2-D).
    def valid(q):
        return bool(np.linalg.norm(q) > 0.5)

    zigzag = np.array([[-1, -0.2], [-0.8, 0.9], [-0.3, 0.6], [0.1, 1.0], [0.6, 0.7], [1, 0.2]], float)
    # OMPL's shortcutting (then the corner cuts) drops the detours.
    short = simplify_path(zigzag, valid, [-2.0, -2.0], [2.0, 2.0], resolution=0.01)
    smooth = smooth_corners(short, valid, resolution=0.01)
    for path in (short, smooth):
        assert np.allclose(path[0], zigzag[0]) and np.allclose(path[-1], zigzag[-1])
        for a, b in zip(path[:-1], path[1:]):
            assert segment_is_valid(a, b, valid, 0.005)
    length = lambda p: np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1))  # noqa: E731
    assert length(short) < 0.8 * length(zigzag)  # 3.49 -> about 2.5 around the ball


# ------------------------------------------------------------------ collision scene
def test_voxel_columns_cover_points_from_the_table_up():
    pts = _box_points([0.4, 0.0, 0.05], [0.06, 0.06, 0.1])
    cols = voxel_columns(pts, 0.0, 0.02)
    assert 9 <= len(cols) <= 25
    for c, h in cols:
        assert abs(c[2] - h[2]) < 1e-9  # starts at the table
        assert c[2] + h[2] <= 0.1 + 1e-6


def test_planning_scene_target_may_touch_hand_not_arm():
    target_c, size = [0.45, 0.0, 0.04], [0.05, 0.05, 0.08]
    scene, arm = _scene(points=_box_points(target_c, size), target_points=_box_points(target_c, size),
                        box=(target_c, size))
    assert scene.n_obstacle_boxes == 0  # the target's points went to the target, not the obstacles
    assert scene.is_valid(arm.home_qpos)
    # TCP 2 cm below the object's top: open fingers straddle it, nearly closed ones cut into it.
    g = _top_grasp(0.45, 0.0, 0.06, 0.05)
    res = _ik(scene, g.T_world_tcp, arm.home_qpos)
    assert res.success
    assert scene.is_valid(res.q, 0.07)
    assert not scene.is_valid(res.q, 0.02)
    assert scene.is_valid(res.q, 0.02, allow_target=True)
    # Deep down the palm hits the target too; still allowed for the hand, but the table is not.
    res_low = _ik(scene, _top_grasp(0.45, 0.0, -0.02, 0.05).T_world_tcp, res.q)
    assert res_low.success
    assert not scene.is_valid(res_low.q, 0.07, allow_target=True)


def test_obstacles_keep_clearance():
    scene, arm = _scene(points=_box_points([0.45, 0.0, 0.1], [0.1, 0.1, 0.2]))
    assert scene.n_obstacle_boxes > 0
    tip = arm.gripper.pad_depth / 2  # fingertips reach this far past the TCP
    for z_tip, free in ((0.25, True), (0.205, False), (0.17, False)):  # clear / within the 1 cm clearance / inside
        res = _ik(scene, _top_grasp(0.45, 0.0, z_tip + tip, 0.0).T_world_tcp, arm.home_qpos)
        assert res.success
        hits = scene.collisions(res.q, 0.07)
        assert (not hits) == free, (z_tip, hits)
        assert free or any("obstacle" in a + b for a, b, _ in hits)


# ------------------------------------------------------------------ planning
def test_plan_joint_path_goes_around_an_obstacle():
    # A wall between two configurations on either side of it.
    pts = _box_points([0.45, 0.0, 0.2], [0.12, 0.04, 0.4], n=2000)
    scene, arm = _scene(points=pts)
    qa = _ik(scene, _top_grasp(0.45, 0.22, 0.12, 0.0).T_world_tcp, arm.home_qpos)
    qb = _ik(scene, _top_grasp(0.45, -0.22, 0.12, 0.0).T_world_tcp, arm.home_qpos)
    assert qa.success and qb.success
    valid = scene.is_valid
    assert not segment_is_valid(qa.q, qb.q, valid, 0.03)  # straight line is blocked
    path = plan_joint_path(valid, qa.q, qb.q, arm.joint_lower, arm.joint_upper, time_limit=5.0)
    assert np.allclose(path[0], qa.q) and np.allclose(path[-1], qb.q)
    for a, b in zip(path[:-1], path[1:]):
        assert segment_is_valid(a, b, valid, 0.01)


def test_a_plan_is_the_same_whatever_was_planned_before_it():
    """OMPL's random streams are seeded from the plan's inputs: a replayed round plans the same paths."""
    def outside_ball(q):
        return float(np.linalg.norm(q)) > 0.5

    lower, upper = -np.ones(3), np.ones(3)
    qa, qb = np.array([-0.8, 0.05, 0.0]), np.array([0.8, -0.05, 0.0])
    first = plan_joint_path(outside_ball, qa, qb, lower, upper, simplify=False)
    plan_joint_path(outside_ball, qb, qa, lower, upper)  # something else in between
    again = plan_joint_path(outside_ball, qa, qb, lower, upper, simplify=False)
    assert len(first) > 2 and first.shape == again.shape and np.array_equal(first, again)
    assert np.array_equal(plan_joint_path(outside_ball, qa, qb, lower, upper),
                          plan_joint_path(outside_ball, qa, qb, lower, upper))


def test_plan_pick_tries_candidates_in_order_and_reports_why():
    target_c, size = [0.45, 0.0, 0.03], [0.04, 0.04, 0.06]
    scene, arm = _scene(points=_box_points(target_c, size), target_points=_box_points(target_c, size),
                        box=(target_c, size))
    far = _top_grasp(2.0, 0.0, 0.03, 0.04)  # out of reach
    low = _top_grasp(0.45, 0.0, -0.05, 0.04)  # fingers through the table
    good = _top_grasp(0.45, 0.0, 0.03, 0.04)
    plan = plan_pick(arm, scene, [far, low, good], arm.home_qpos, ik=_ik)
    assert plan.grasp_index == 2
    assert len(plan.rejected) == 2 and "IK" in plan.rejected[0][1]
    assert np.allclose(plan.transit.start, arm.home_qpos)
    assert np.allclose(plan.transit.end, plan.approach.start)
    assert np.allclose(plan.approach.end, plan.lift.start)
    assert np.allclose(scene.tcp_pose(plan.lift.end)[2, 3] - scene.tcp_pose(plan.approach.end)[2, 3],
                       plan.lift_height, atol=2e-3)
    with pytest.raises(MotionError, match="none of the 2"):
        plan_pick(arm, scene, [far, low], arm.home_qpos, ik=_ik)


def test_start_in_collision_and_planner_timeout_are_motion_errors():
    pts = _box_points([0.45, 0.0, 0.2], [0.12, 0.04, 0.4], n=2000)
    scene, arm = _scene(points=pts)
    inside = _ik(scene, _top_grasp(0.45, 0.0, 0.2, 0.0).T_world_tcp, arm.home_qpos)
    with pytest.raises(MotionError, match="start configuration is in collision"):
        plan_joint_path(scene.is_valid, inside.q, arm.home_qpos, arm.joint_lower, arm.joint_upper)
    # Joint 1 may not cross zero: no path exists, the planner must give up at its time limit.
    qa, qb = arm.home_qpos.copy(), arm.home_qpos.copy()
    qa[0], qb[0] = -0.5, 0.5
    with pytest.raises(MotionError, match="no collision-free path within 0.2 s"):
        plan_joint_path(lambda q: abs(q[0]) > 0.1, qa, qb, arm.joint_lower, arm.joint_upper, time_limit=0.2)


# ------------------------------------------------------------------ drivers and execution
def _sim_world(obj_size=(0.04, 0.04, 0.06), obj_xy=(0.45, 0.0), mass=0.1):
    spec = mujoco.MjSpec()
    spec.option.timestep = 0.002
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = 10
    spec.worldbody.add_geom(name="table", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.6, 0.6, 0.02],
                            pos=[0.4, 0, -0.02])
    arm = add_test_arm(spec)
    body = spec.worldbody.add_body(name="obj", pos=[obj_xy[0], obj_xy[1], obj_size[2] / 2])
    body.add_freejoint()
    body.add_geom(name="obj_geom", type=mujoco.mjtGeom.mjGEOM_BOX, size=np.asarray(obj_size) / 2, mass=mass,
                  friction=[1.0, 0.01, 0.001], condim=4)
    model = spec.compile()
    data = mujoco.MjData(model)
    for j, q in zip(arm.arm_joints, arm.home_qpos):
        data.qpos[model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, j)]] = q
    data.ctrl[: len(arm.home_qpos)] = arm.home_qpos
    mujoco.mj_forward(model, data)
    return SimpleNamespace(model=model, data=data, robot=arm)


def _obj_z(world):
    return float(world.data.body("obj").xpos[2])


def test_sim_pick_succeeds_and_agrees_with_the_object_rising():
    size = (0.04, 0.04, 0.06)
    world = _sim_world(size)
    c = [0.45, 0.0, 0.03]
    scene, arm = _scene(points=_box_points(c, size), target_points=_box_points(c, size), box=(c, size))
    plan = plan_pick(arm, scene, [_top_grasp(0.45, 0.0, 0.035, 0.04)], world.robot.home_qpos, ik=_ik)
    contacts_before_close = []

    def monitor(d: SimDriver) -> None:
        if d.closed_once:
            return
        for k in range(d.data.ncon):
            names = {d.model.geom(int(g)).name for g in d.data.contact.geom[k]}
            if any(n.startswith("arm/") for n in names) and "obj_geom" not in names and "table" in names:
                contacts_before_close.append(names)

    driver = SimDriver(world, monitor=monitor)
    assert isinstance(driver, RobotDriver)
    z0 = _obj_z(world)
    out = execute_pick(driver, plan)
    assert out.success, out.reason
    assert out.stage == "done" and out.in_contact
    assert 0.03 < out.finger_opening < 0.05
    assert _obj_z(world) - z0 > 0.10  # the scorer's view agrees with the robot's
    assert not contacts_before_close
    # The stages are timed on the simulation clock: together they are the whole run's simulated time,
    # and each move takes at least its trajectory (then settles).
    assert sum(out.timings.values()) == pytest.approx(driver.sim_time)
    for name in ("transit", "approach", "lift"):
        assert out.timings[name] >= getattr(plan, name).duration


def test_sim_pick_of_nothing_fails_and_retreats():
    world = _sim_world(obj_xy=(0.45, 0.3))  # the object is elsewhere: the fingers close on air
    scene, arm = _scene()
    plan = plan_pick(arm, scene, [_top_grasp(0.45, 0.0, 0.035, 0.04)], world.robot.home_qpos, ik=_ik)
    driver = SimDriver(world)
    out = execute_pick(driver, plan)
    assert not out.success and out.stage == "close" and out.retreated
    assert "nothing between them" in out.reason
    assert np.allclose(driver.joint_positions(), plan.retreat.end, atol=0.03)


def test_sim_pick_of_something_thinner_than_planned_lifts_it():
    # A 3 mm plate where the plan expected 40 mm (a spoon's handle turned between the fingers): the fingers
    # stop at 3 mm with the pads in contact, which is not "closed fully"; the lift shows it is held.
    size = (0.04, 0.003, 0.06)
    world = _sim_world(size, mass=0.05)
    c = [0.45, 0.0, 0.03]
    scene, arm = _scene(points=_box_points(c, size), target_points=_box_points(c, size), box=(c, size))
    plan = plan_pick(arm, scene, [_top_grasp(0.45, 0.0, 0.035, 0.04)], world.robot.home_qpos, ik=_ik)
    z0 = _obj_z(world)
    out = execute_pick(SimDriver(world), plan)
    assert out.success, out.reason
    assert 0.002 < out.finger_opening < 0.004 and _obj_z(world) - z0 > 0.10


def test_dry_run_logs_the_sequence():
    scene, arm = _scene()
    plan = plan_pick(arm, scene, [_top_grasp(0.45, 0.0, 0.035, 0.04)], arm.home_qpos, ik=_ik)
    driver = DryRunDriver(arm.home_qpos, closes_to=0.04)
    out = execute_pick(driver, plan)
    assert out.success
    names = [c[0] for c in driver.commands]
    assert names == ["open_gripper", "move_joints", "move_joints", "close_gripper", "move_joints"]
    assert driver.commands[3][1]["force"] == arm.gripper.force_limit
    assert np.allclose(driver.joint_positions(), plan.lift.end)


def test_real_drivers_say_which_extra_is_missing():
    from saygrasp.core.extras import DriverError
    from saygrasp.robot.drivers.panda import PandaDriver
    from saygrasp.robot.drivers.ur5e import UR5eDriver

    for cls, extra in ((PandaDriver, "panda"), (UR5eDriver, "ur5e")):
        try:
            cls("192.0.2.1")
        except DriverError as err:
            assert extra in err.fix
        else:  # pragma: no cover - only where the extra and a robot exist
            pytest.skip("real driver installed")


def test_bad_start_vector_is_a_motion_error():
    scene, arm = _scene()
    with pytest.raises(MotionError, match="joints"):
        plan_pick(arm, scene, [_top_grasp(0.45, 0.0, 0.035, 0.04)], np.zeros(3), ik=_ik)
    with pytest.raises(MotionError, match="no grasp candidates"):
        plan_pick(arm, scene, [], arm.home_qpos, ik=_ik)


# ------------------------------------------------------------------ place
def test_sim_pick_and_place_puts_the_object_down_there():
    from saygrasp.robot.execution import execute_place
    from saygrasp.robot.planning import plan_place

    size = (0.04, 0.04, 0.06)
    world = _sim_world(size)
    c = [0.45, 0.0, 0.03]
    scene, arm = _scene(points=_box_points(c, size), target_points=_box_points(c, size), box=(c, size))
    grasp = _top_grasp(0.45, 0.0, 0.035, 0.04)
    pick = plan_pick(arm, scene, [grasp], world.robot.home_qpos, ik=_ik)
    driver = SimDriver(world)
    assert execute_pick(driver, pick).success
    T_obj = np.eye(4)
    T_obj[:3, 3] = c  # the estimate the grasp was planned from (box mesh frame: centred)
    T_place = T_obj.copy()
    T_place[:3, 3] = [0.40, 0.22, 0.033]  # 3 mm above its support
    place = plan_place(arm, scene, pick, T_obj, T_place, driver.joint_positions(), ik=_ik)
    out = execute_place(driver, place)
    assert out.success, out.reason
    driver._run(0.5)
    pos = world.data.body("obj").xpos
    assert np.linalg.norm(pos[:2] - [0.40, 0.22]) < 0.02
    assert abs(pos[2] - 0.03) < 0.005  # standing on the table, not dropped on its side
    # Bad input: a spot out of reach is refused before anything moves.
    far = T_place.copy()
    far[:3, 3] = [1.5, 0.0, 0.033]
    with pytest.raises(MotionError, match="out of reach"):
        plan_place(arm, scene, pick, T_obj, far, driver.joint_positions(), ik=_ik)


def test_carried_object_must_clear_obstacles():
    c, size = [0.45, 0.0, 0.03], (0.04, 0.04, 0.06)
    wall = _box_points([0.45, 0.2, 0.1], [0.2, 0.02, 0.2], n=1500)
    pts = np.vstack([_box_points(c, size), wall])
    scene, arm = _scene(points=pts, target_points=_box_points(c, size), box=(c, size))
    grasp = _top_grasp(0.45, 0.0, 0.035, 0.04)
    pick = plan_pick(arm, scene, [grasp], arm.home_qpos, ik=_ik)
    T_tcp_obj = np.linalg.inv(grasp.T_world_tcp) @ np.eye(4)
    T_tcp_obj[:3, 3] = np.linalg.inv(grasp.T_world_tcp)[:3, :3] @ (np.asarray(c) - grasp.T_world_tcp[:3, 3])
    # Fingertips 1.5 cm above the wall's top: free alone, but the carried box hangs 2.6 cm below them.
    tip = arm.gripper.pad_depth / 2
    res = _ik(scene, _top_grasp(0.45, 0.2, 0.2 + 0.015 + tip, 0.0).T_world_tcp, pick.q_lift)
    assert res.success
    assert scene.is_valid(res.q, 0.04)
    scene.hold(T_tcp_obj)
    assert any("held" in a + b for a, b, _ in scene.collisions(res.q, 0.04))
    scene.hold(None)
    assert scene.is_valid(res.q, 0.04)


def test_target_parts_catch_a_finger_through_a_wall():
    import trimesh

    # A hollow square tube (6 cm outside, 5 mm walls, 8 cm high) as four convex parts; its hull is solid.
    walls = []
    for dx, dy, sx, sy in ((0.0275, 0, 0.005, 0.06), (-0.0275, 0, 0.005, 0.06), (0, 0.0275, 0.05, 0.005),
                           (0, -0.0275, 0.05, 0.005)):
        w = trimesh.creation.box(extents=(sx, sy, 0.08))
        w.apply_translation((dx, dy, 0.04))
        walls.append(w)
    tube = trimesh.util.concatenate(walls)
    T = np.eye(4)
    T[:3, 3] = [0.45, 0.0, 0.0]
    holder = {}

    def build(spec):
        holder["arm"] = add_test_arm(spec)
        return holder["arm"]

    with_parts = PlanningScene.from_observation(build, 0.0, None, target_mesh=tube, T_world_target=T,
                                                target_parts=walls)
    hull_only = PlanningScene.from_observation(build, 0.0, None, target_mesh=tube, T_world_target=T)
    arm = holder["arm"]
    assert with_parts.target_is_parts and not hull_only.target_is_parts
    # Fingers straddling the +x wall (one in the cavity, one outside): free with parts.
    T_grasp = _top_grasp(0.45 + 0.0275, 0.0, 0.06, 0.005, opening=0.03).T_world_tcp
    T_grasp[:3, :3] = [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]]  # fingers close along world x
    straddle = _ik(with_parts, T_grasp, arm.home_qpos)
    assert straddle.success
    assert with_parts.is_valid(straddle.q, 0.03, allow_target=True, target_depth=0.004)
    # Closed, with one finger centred on the wall: it cuts through the wall itself. Only the parts see it.
    T_cut = T_grasp.copy()
    T_cut[0, 3] -= arm.gripper.finger_thickness / 2
    cut = _ik(with_parts, T_cut, straddle.q)
    assert cut.success
    assert not with_parts.is_valid(cut.q, 0.0, allow_target=True, target_depth=0.004)
    assert hull_only.is_valid(cut.q, 0.0, allow_target=True, target_depth=0.004)
    assert not hull_only.is_valid(straddle.q, 0.03)  # without allow_target, the hull forbids it all


def test_blocked_approach_stops_and_backs_out_from_where_it_stopped():
    # The box is there in the world but was not observed: the planned approach runs into its top.
    world = _sim_world((0.06, 0.06, 0.08))
    scene, arm = _scene()
    plan = plan_pick(arm, scene, [_top_grasp(0.45, 0.0, 0.03, 0.02, opening=0.02)], world.robot.home_qpos, ik=_ik)
    driver = SimDriver(world)
    out = execute_pick(driver, plan)
    assert not out.success and out.stage == "approach" and out.retreated
    # Backed out to the pre-grasp, without first pushing on towards the grasp.
    assert np.allclose(driver.joint_positions(), plan.approach.start, atol=0.03)
    assert world.data.body("obj").xpos[2] < 0.05  # the box was not lifted or thrown


def test_planning_scene_bad_input_is_a_motion_error():
    with pytest.raises(MotionError, match=r"\(N, 3\)"):
        _scene(points=np.zeros((10, 2)))
    with pytest.raises(MotionError, match="table height"):
        PlanningScene.from_observation(add_test_arm, float("nan"), None)
    scene, arm = _scene(points=np.array([[np.nan, 0, 0], [0.4, 0.0, 0.05], [0.4, 0.0, 0.06]]))
    assert scene.n_obstacle_boxes == 1  # NaN points dropped, the two real ones make one column


def test_real_drivers_refuse_the_gripper_after_a_stop():
    """After stop(), open and close do nothing (the fingers are part of the motion), until resume()."""
    import threading
    from types import SimpleNamespace

    from saygrasp.robot.drivers.panda import PandaDriver
    from saygrasp.robot.drivers.ur5e import UR5eDriver

    calls: list[str] = []
    state = SimpleNamespace(width=0.05, is_grasped=False)
    franka_hand = SimpleNamespace(move=lambda *a: calls.append("move"), grasp=lambda *a: calls.append("grasp"),
                                  read_once=lambda: state)
    panda = object.__new__(PandaDriver)
    panda.__dict__.update(_halt=threading.Event(), _gripper=franka_hand, gripper_speed=0.05, max_opening=0.08,
                          _panda=SimpleNamespace(stop_controller=lambda: calls.append("stop_controller")))
    robotiq = SimpleNamespace(move=lambda *a, **k: calls.append("robotiq"), get=lambda key: 128)
    ur5e = object.__new__(UR5eDriver)
    ur5e.__dict__.update(_halt=threading.Event(), _gripper=robotiq, max_force=100.0,
                         _ctrl=SimpleNamespace(servoStop=lambda: calls.append("servoStop"),
                                               stopJ=lambda a: calls.append("stopJ")))
    for driver in (panda, ur5e):
        calls.clear()
        driver.stop()
        before = driver.gripper_opening()
        assert driver.open_gripper(0.06) == before and driver.close_gripper(20.0) == before
        driver.start_opening(0.06)
        assert all(c in ("stop_controller", "servoStop", "stopJ") for c in calls), calls
        driver.resume()
        driver.open_gripper(0.06)
        driver.close_gripper(20.0)
        assert len([c for c in calls if c in ("move", "grasp", "robotiq")]) == 2
