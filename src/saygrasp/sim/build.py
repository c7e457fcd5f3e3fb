"""The MjSpec of a tabletop world: floor, table (top + legs), lights, cameras, objects (through
the object library's ``add_object``) and the robot (``saygrasp.arms.registry.add_robot``).
Physics options are the object library's tuned constants (``saygrasp.objects.physics``).

Cameras: a scene gives OpenCV poses; MuJoCo cameras look along -z with y up.
The conversion happens once, in ``saygrasp.sim.camera``.
"""

from __future__ import annotations

import mujoco
import numpy as np

from saygrasp.arms.models import RobotModel
from saygrasp.arms.registry import add_robot
from saygrasp.core.colours import colour_rgba
from saygrasp.core.transforms import matrix_to_quat_wxyz
from saygrasp.objects.mjcf import add_object
from saygrasp.objects.physics import configure_physics
from saygrasp.sim.camera import mujoco_camera_rotation
from saygrasp.sim.layout import Placement
from saygrasp.sim.scene import Scene

FLOOR_RGBA = (0.42, 0.44, 0.47, 1.0)
TABLE_LEG_SIZE = 0.04  # m, square legs


def add_table(spec: mujoco.MjSpec, scene: Scene) -> None:
    """Floor, table top (box) and four legs. The top surface is at ``table.height``."""
    t = scene.table
    rgba = list(colour_rgba(t.colour))
    floor_z = t.height - t.thickness - t.leg_height
    spec.worldbody.add_geom(
        name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[4.0, 4.0, 0.1], pos=[0, 0, floor_z], rgba=list(FLOOR_RGBA)
    )
    table = spec.worldbody.add_body(name="table", pos=[t.center[0], t.center[1], t.height])
    hx, hy = t.size[0] / 2, t.size[1] / 2
    table.add_geom(
        name="table/top", type=mujoco.mjtGeom.mjGEOM_BOX, size=[hx, hy, t.thickness / 2],
        pos=[0, 0, -t.thickness / 2], rgba=rgba, friction=[1.0, 0.005, 0.0001],
    )
    leg_h = t.leg_height / 2
    darker = [0.8 * c for c in rgba[:3]] + [1.0]
    inset = TABLE_LEG_SIZE
    for i, (sx, sy) in enumerate(((1, 1), (1, -1), (-1, 1), (-1, -1))):
        table.add_geom(
            name=f"table/leg_{i}", type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[TABLE_LEG_SIZE / 2, TABLE_LEG_SIZE / 2, leg_h],
            pos=[sx * (hx - inset), sy * (hy - inset), -t.thickness - leg_h], rgba=darker,
        )


def add_lights_and_cameras(spec: mujoco.MjSpec, scene: Scene) -> None:
    for i, light in enumerate(scene.lights):
        spec.worldbody.add_light(
            name=f"light_{i}",
            pos=list(light.position),
            dir=list(np.asarray(light.direction) / np.linalg.norm(light.direction)),
            type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL if light.directional else mujoco.mjtLightType.mjLIGHT_SPOT,
            diffuse=[light.diffuse] * 3,
            specular=[light.specular] * 3,
            ambient=[light.ambient] * 3,
            castshadow=False,  # shadows cost ~10x render time on the CPU (GUIDE.md section 4)
        )
    # A soft headlight fills the shadowed sides so that colours stay recognisable.
    spec.visual.headlight.ambient = [0.25, 0.25, 0.25]
    spec.visual.headlight.diffuse = [0.25, 0.25, 0.25]
    spec.visual.headlight.specular = [0.0, 0.0, 0.0]
    for cam in scene.cameras:
        R_mj = mujoco_camera_rotation(cam.T_world_cam)
        spec.worldbody.add_camera(
            name=cam.name, pos=list(cam.position), quat=list(matrix_to_quat_wxyz(R_mj)), fovy=float(cam.fovy_deg)
        )
    spec.visual.global_.offwidth = max([640] + [c.width for c in scene.cameras])
    spec.visual.global_.offheight = max([480] + [c.height for c in scene.cameras])
    spec.visual.quality.offsamples = 0



def build_spec(scene: Scene, placements: list[Placement], robot_name: str | None) -> tuple[mujoco.MjSpec, RobotModel | None]:
    """The full MjSpec and the RobotModel (None without a robot)."""
    spec = mujoco.MjSpec()
    spec.modelname = "saygrasp_scene"
    configure_physics(spec)
    add_table(spec, scene)
    add_lights_and_cameras(spec, scene)
    for p in placements:
        add_object(
            spec, p.entry, p.instance, pos=list(p.T_world_obj[:3, 3]),
            quat_wxyz=list(matrix_to_quat_wxyz(p.T_world_obj[:3, :3])), rgba=p.rgba,
        )
    robot = None
    if robot_name is not None:
        T = scene.robot.T_world_base if scene.robot is not None else np.eye(4)
        robot = add_robot(spec, robot_name, T_world_base=T, prefix="robot/")
    return spec, robot
