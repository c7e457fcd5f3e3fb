"""Physics check (issue 2 item 7): each robot, driven by joint targets from IK, lifts a cube, a can, an apple.

The objects come from the built-in ObjectLibrary and sit at KNOWN positions
(this test may use them; the pipeline may not). The world is a small MjSpec
built here: a table whose top is z = 0, the robot base at the origin, the
object library's physics settings.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from saygrasp.objects.mjcf import add_object
from saygrasp.objects.physics import configure_physics
from saygrasp.arms.registry import add_robot
from saygrasp.robot.scripted_grasp import ScriptedPick, object_in_hand

# Where the TCP closes, as a height above the table: the cube's middle, near the
# can's rim (pads below the top, palm above it), the apple's widest ring.
GRASP_HEIGHT = {"toy_block": 0.025, "can": 0.097, "apple": 0.034}
POSITIONS = {"toy_block": (0.50, 0.10), "can": (0.55, -0.05), "apple": (0.45, 0.0)}


def build_world(robot_name, entry, xy):
    spec = mujoco.MjSpec()
    configure_physics(spec)
    spec.worldbody.add_geom(name="table", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.6, 0.8, 0.02],
                            pos=[0.3, 0.0, -0.02], friction=[1.0, 0.005, 0.0001])
    robot = add_robot(spec, robot_name)
    add_object(spec, entry, "target", pos=(xy[0], xy[1], 0.0))
    model = spec.compile()
    return model, mujoco.MjData(model), robot


@pytest.mark.parametrize("robot_name", ["panda", "ur5e"])
@pytest.mark.parametrize("obj", ["toy_block", "can", "apple"])
def test_pick_and_hold(robot_name, obj, library):
    entry = library.get(obj)
    model, data, robot = build_world(robot_name, entry, POSITIONS[obj])
    body = model.body("target").id
    pick = ScriptedPick(model, data, robot)
    pick.set_home()
    pick.step(0.3)  # let the object settle on the table
    z0 = float(data.xpos[body][2])
    x, y = POSITIONS[obj]
    log = pick.pick((x, y, GRASP_HEIGHT[obj]), body, pregrasp=0.10, lift=0.15, hold=1.0)

    phases = dict(log.phases)
    z = dict(log.object_z)
    rise_lifted = z[phases["lifted"]] - z0
    rise_held = z[phases["held"]] - z0
    assert phases["held"] - phases["lifted"] >= 1.0 - 1e-9
    assert log.max_ik_position_error < 1e-3
    assert rise_lifted >= 0.10, f"{robot_name}/{obj}: rose only {rise_lifted:.3f} m"
    assert rise_held >= 0.10, f"{robot_name}/{obj}: fell to {rise_held:.3f} m during the hold"
    ok, why = object_in_hand(model, data, robot, body)
    assert ok, why
    # Closed on the object, not on air: the gap is about the object's width (pads squeeze < 2 mm).
    width = {"toy_block": 0.050, "can": 0.066, "apple": 0.075}[obj]
    assert width - 2e-3 < robot.gripper_opening(model, data) < width + 1e-3
    # The grip force stayed within the gripper's limit, and the pads really squeeze with it.
    assert abs(data.actuator_force[model.actuator(robot.gripper_actuator).id]) <= robot.gripper.force_limit + 1e-9
    squeeze = pad_normal_force(model, data, robot, body, "left")
    assert 0.9 * robot.gripper.force_limit < squeeze < 1.05 * robot.gripper.force_limit, squeeze


def pad_normal_force(model, data, robot, body, side):
    """Total normal contact force (N) between one finger and the body."""
    finger = {model.geom(n).id for n in robot.finger_geom_names if side in n}
    f, total = np.zeros(6), 0.0
    for i, c in enumerate(data.contact[: data.ncon]):
        if (c.geom1 in finger and model.geom_bodyid[c.geom2] == body) or (
            c.geom2 in finger and model.geom_bodyid[c.geom1] == body
        ):
            mujoco.mj_contactForce(model, data, i, f)
            total += f[0]
    return total


@pytest.mark.parametrize("robot_name", ["panda", "ur5e"])
def test_pick_in_the_sim_world(robot_name, library):
    """The same check inside the sim stage's World (scene file, its table and physics), at a known pose."""
    from importlib.resources import files

    from saygrasp.sim import ground_truth
    from saygrasp.sim.scene_file import load_scene
    from saygrasp.sim.world import World

    scene = load_scene(files("saygrasp.sim") / "scenes" / "tabletop_explicit.yaml", library)
    world = World.from_scene(scene, library, robot=robot_name, seed=0)
    model, data, robot = world.model, world.data, world.robot
    target = next(n for n in world.instance_names if ground_truth.library_name(world, n) == "toy_block")
    T_obj = ground_truth.object_pose(world, target)
    body = world.instances[target].body_id
    pick = ScriptedPick(model, data, robot)
    pick.set_home()
    pick.step(0.3)
    z0 = float(data.xpos[body][2])
    # The block stands yawed; grasp across its faces.
    yaw = float(np.arctan2(T_obj[1, 0], T_obj[0, 0]))
    log = pick.pick(T_obj[:3, 3] + [0.0, 0.0, 0.025], body, yaw=yaw)
    z = dict(log.object_z)
    assert z[dict(log.phases)["held"]] - z0 >= 0.10
    ok, why = object_in_hand(model, data, robot, body)
    assert ok, why
