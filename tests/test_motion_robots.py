"""The planning scene on the real Panda and UR5e models: home is free, self and table collisions are seen."""

from __future__ import annotations

import numpy as np
import pytest

from saygrasp.core.errors import MotionError
from saygrasp.robot.collision import PlanningScene
from saygrasp.robot.joint_path import plan_joint_path
from saygrasp.robot.trajectory import segment_is_valid


@pytest.mark.parametrize("robot", ["panda", "ur5e"])
def test_home_free_and_collisions_seen(robot):
    scene = PlanningScene.from_observation(robot, 0.0, None)
    assert not scene.ignored_pairs  # nothing of the robot touches at home: no pair is excused
    assert scene.is_valid(scene.robot.home_qpos)
    rng = np.random.default_rng(0)
    lo, hi = scene.robot.joint_lower, scene.robot.joint_upper
    hits = [scene.collisions(rng.uniform(lo, hi)) for _ in range(200)]
    names = {n for h in hits for a, b, _ in h for n in (a, b)}
    assert "planning/table" in names  # arm below the table top
    self_hits = [h for h in hits if any(a.startswith("robot/") and b.startswith("robot/") for a, b, _ in h)]
    assert self_hits  # the hand folded into the forearm is caught
    assert scene.collisions(scene.robot.joint_upper + 0.1) == [("joint_limits", "", 0.0)]


@pytest.mark.parametrize("robot", ["panda", "ur5e"])
def test_joint_path_around_a_post(robot):
    # A 40 cm post in front of the robot; swing the arm from one side of it to the other.
    rng = np.random.default_rng(1)
    post = np.column_stack([rng.uniform(0.38, 0.46, 3000), rng.uniform(-0.04, 0.04, 3000), rng.uniform(0, 0.4, 3000)])
    scene = PlanningScene.from_observation(robot, 0.0, post)
    home = scene.robot.home_qpos
    qa, qb = home.copy(), home.copy()
    qa[0], qb[0] = home[0] + 0.9, home[0] - 0.9
    if not (scene.is_valid(qa) and scene.is_valid(qb)):
        pytest.skip("endpoints not free for this robot's home")
    path = plan_joint_path(scene.is_valid, qa, qb, scene.robot.joint_lower, scene.robot.joint_upper, time_limit=5.0)
    # What the planner promises: every waypoint free and every edge free at its verification steps
    # (a third of its 0.03 rad resolution, max-norm). Between those steps a discrete check cannot
    # promise anything; the clearance every obstacle carries (robot/collision.py, 1 cm) is the margin for that.
    assert all(scene.is_valid(q) for q in path)
    assert all(segment_is_valid(a, b, scene.is_valid, 0.01) for a, b in zip(path[:-1], path[1:]))
    lo, hi = scene.robot.joint_lower, scene.robot.joint_upper
    stuck = next(q for q in rng.uniform(lo, hi, (500, lo.size)) if not scene.is_valid(q))
    with pytest.raises(MotionError, match="start configuration is in collision"):
        plan_joint_path(scene.is_valid, stuck, qb, lo, hi)


@pytest.mark.parametrize("robot", ["panda", "ur5e"])
def test_pick_and_place_a_can(robot):
    """The whole pick and place on the real models; the true pose is given (and used to score)."""
    import trimesh

    from saygrasp.core.pose import ObjectPose
    from saygrasp.core.transforms import apply
    from saygrasp.grasp import plan_grasps
    from saygrasp.objects.library import ObjectLibrary
    from saygrasp.perception.bbox import model_box, posed_box
    from saygrasp.robot.drivers.sim import SimDriver
    from saygrasp.robot.execution import execute_pick, execute_place
    from saygrasp.robot.planning import plan_pick, plan_place
    from saygrasp.sim import ground_truth
    from saygrasp.sim.scene import ObjectSpec, Scene
    from saygrasp.sim.world import World

    lib = ObjectLibrary.builtin()
    world = World.from_scene(Scene(robot={"name": robot}, objects=[ObjectSpec(name="can", position=[0.5, 0.12])]), lib)
    T = ground_truth.object_pose(world, "can_0")
    mesh = lib.mesh("can")
    pts = apply(T, trimesh.sample.sample_surface(mesh, 800, seed=0)[0])
    pose = ObjectPose("can", T, posed_box(model_box(np.asarray(mesh.vertices)), T))
    grasps = plan_grasps(pose, mesh, pts, 0.0, world.robot.gripper)
    scene = PlanningScene.from_observation(robot, 0.0, pts, target_points=pts, target_mesh=mesh, T_world_target=T,
                                           T_world_base=world.robot.T_world_base,
                                           target_parts=lib.collision_meshes("can"))
    pick = plan_pick(world.robot, scene, grasps.candidates, world.arm_qpos())
    driver = SimDriver(world)
    assert execute_pick(driver, pick).success
    assert ground_truth.object_pose(world, "can_0")[2, 3] - T[2, 3] > 0.10
    T_place = T.copy()
    T_place[:3, 3] = [0.48, -0.15, T[2, 3] + 0.005]
    out = execute_place(driver, plan_place(world.robot, scene, pick, T, T_place, driver.joint_positions()))
    assert out.success, out.reason
    driver._run(0.5)
    T_now = ground_truth.object_pose(world, "can_0")
    assert np.linalg.norm(T_now[:2, 3] - T_place[:2, 3]) < 0.01
    assert T_now[2, 2] > np.cos(np.deg2rad(3))  # set down upright, not dropped
