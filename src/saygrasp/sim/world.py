"""A MuJoCo tabletop world built from a ``Scene`` with ``MjSpec``.

Built here: floor, table (top + legs), lights, cameras, objects (through the
object library's ``add_object``), and the robot (through
``saygrasp.arms.models.add_robot``; optional, so worlds without an arm work
before/without the robot package). Physics options come from the object
library's tuned constants (``saygrasp.objects.physics``).

Cameras: a scene gives OpenCV poses; MuJoCo cameras look along -z with y up.
The conversion happens once, in ``saygrasp.sim.camera``; ``T_world_cam`` read
back from MuJoCo is OpenCV again.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import mujoco
import numpy as np
from numpy.typing import ArrayLike, NDArray

from saygrasp.core.camera import CameraIntrinsics, RGBDFrame
from saygrasp.core.transforms import matrix_to_quat_wxyz
from saygrasp.core.errors import SceneError
from saygrasp.objects.entry import ObjectEntry
from saygrasp.sim import camera as camconv
from saygrasp.core.colours import colour_rgba
from saygrasp.sim.render import SimRenderer, configure_visual, make_renderer
from saygrasp.sim.scene import Scene

if TYPE_CHECKING:
    from saygrasp.objects.library import ObjectLibrary
    from saygrasp.sim.clutter import Placement

log = logging.getLogger(__name__)

FLOOR_RGBA = (0.42, 0.44, 0.47, 1.0)
TABLE_LEG_SIZE = 0.04  # m, square legs
DEFAULT_SETTLE_S = 0.5


@dataclass(frozen=True)
class Instance:
    """One object in the world: its instance name, library entry and MuJoCo body."""

    name: str
    entry: ObjectEntry
    body_id: int
    rgba: tuple[float, float, float, float]


def _robot_builder():
    """``saygrasp.arms.models.add_robot`` or None when the robot package is not installed yet."""
    try:
        from saygrasp.arms.registry import add_robot
    except ImportError:
        return None
    return add_robot


def _configure_physics(spec: mujoco.MjSpec) -> None:
    try:
        from saygrasp.objects.physics import configure_physics
    except ImportError:  # the object library's tuned constants are missing: MuJoCo defaults that work
        spec.option.timestep = 0.002
        spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
        return
    configure_physics(spec)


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
        R_mj = camconv.mujoco_camera_rotation(cam.T_world_cam)
        spec.worldbody.add_camera(
            name=cam.name, pos=list(cam.position), quat=list(matrix_to_quat_wxyz(R_mj)), fovy=float(cam.fovy_deg)
        )
    spec.visual.global_.offwidth = max([640] + [c.width for c in scene.cameras])
    spec.visual.global_.offheight = max([480] + [c.height for c in scene.cameras])
    spec.visual.quality.offsamples = 0


def build_spec(
    scene: Scene, placements: "list[Placement]", robot_name: str | None
) -> tuple[mujoco.MjSpec, Any]:
    """The full MjSpec and the RobotModel (or None)."""
    from saygrasp.objects.mjcf import add_object

    spec = mujoco.MjSpec()
    spec.modelname = "saygrasp_scene"
    _configure_physics(spec)
    add_table(spec, scene)
    add_lights_and_cameras(spec, scene)
    for p in placements:
        add_object(
            spec, p.entry, p.instance, pos=list(p.T_world_obj[:3, 3]),
            quat_wxyz=list(matrix_to_quat_wxyz(p.T_world_obj[:3, :3])), rgba=p.rgba,
        )
    robot = None
    if robot_name is not None:
        add_robot = _robot_builder()
        if add_robot is None:
            log.warning("saygrasp.arms.models is not available: building the world without a robot")
        else:
            T = scene.robot.T_world_base if scene.robot is not None else np.eye(4)
            robot = add_robot(spec, robot_name, T_world_base=T, prefix="robot/")
    return spec, robot


class World:
    """A compiled tabletop world: model, data, object instances, cameras, robot, renderers."""

    def __init__(
        self, spec: mujoco.MjSpec, scene: Scene, library: "ObjectLibrary | None",
        placements: "list[Placement]", robot: Any = None, layout: Any = None,
    ) -> None:
        self.spec = spec
        try:
            self.model = spec.compile()
        except ValueError as err:
            raise SceneError(f"MuJoCo cannot compile the scene: {err}", "check the object meshes and robot of the scene") from None
        configure_visual(self.model)
        self.data = mujoco.MjData(self.model)
        self.scene = scene
        self.library = library
        self.robot = robot
        self.layout = layout  # what the placement rule reported (e.g. OccludedLayout), or None
        self._renderers: dict[tuple[int, int], SimRenderer] = {}
        self.noise_rng = np.random.default_rng(0)  # for cameras with depth_noise; reseeded by from_scene
        self.instances: dict[str, Instance] = {}
        for p in placements:
            bid = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, p.instance)
            rgba = tuple(p.rgba) if p.rgba is not None else tuple(p.entry.rgba)
            self.instances[p.instance] = Instance(p.instance, p.entry, bid, rgba)  # type: ignore[arg-type]
        if robot is not None:
            self._go_home()
        mujoco.mj_forward(self.model, self.data)

    # ------------------------------------------------------------------ building

    @classmethod
    def from_scene(
        cls, scene: Scene, library: "ObjectLibrary | None" = None, robot: str | None = None,
        seed: int | None = None, settle_s: float = DEFAULT_SETTLE_S, with_robot: bool = True,
    ) -> "World":
        """Build, place (explicit poses or the placement rule with ``seed``) and settle.

        ``robot`` overrides the scene's robot name; ``with_robot=False`` (or
        ``robot: null`` in the scene) builds the world without an arm.
        """
        from saygrasp.sim.clutter import place_scene_objects

        if library is None:
            from saygrasp.objects.library import ObjectLibrary

            library = ObjectLibrary.builtin()
        placements, layout = place_scene_objects(scene, library, seed=seed)
        robot_name = robot or (scene.robot.name if scene.robot is not None else None)
        spec, robot_model = build_spec(scene, placements, robot_name if with_robot else None)
        world = cls(spec, scene, library, placements, robot_model, layout)
        world.noise_rng = np.random.default_rng(seed)
        if settle_s > 0:
            world.settle(settle_s)
        if layout is not None:
            # Re-measure in the finished world (full resolution, robot present, settled): this is the number to score with.
            from dataclasses import replace

            from saygrasp.sim import ground_truth

            cam = scene.placement.camera if scene.placement is not None else None
            frac = ground_truth.visible_fraction(world, cam, layout.target)
            world.layout = replace(layout, visible_fraction=frac)
        return world

    @classmethod
    def from_file(cls, path: str | Path, library: "ObjectLibrary | None" = None, **kwargs: Any) -> "World":
        from saygrasp.sim.scene import load_scene

        if library is None:
            from saygrasp.objects.library import ObjectLibrary

            library = ObjectLibrary.builtin()
        return cls.from_scene(load_scene(path, library), library, **kwargs)

    # ------------------------------------------------------------------ robot

    def _go_home(self) -> None:
        q = np.asarray(self.robot.home_qpos, dtype=float)
        self.set_arm_qpos(q)
        try:
            self.data.ctrl[self.model.actuator(self.robot.gripper_actuator).id] = self.robot.gripper_ctrl(
                self.robot.gripper.max_opening
            )
        except Exception as err:  # the robot package's API is still settling; keep the world usable
            log.warning("could not open the gripper at start: %s", err)

    def set_arm_qpos(self, q: ArrayLike) -> None:
        """Teleport the arm to joint angles ``q`` and hold them there (position targets = q)."""
        if self.robot is None:
            raise SceneError("this world has no robot", "build it from a scene with a robot (robot: {name: panda})")
        q = np.asarray(q, dtype=float)
        for name, act, value in zip(self.robot.arm_joints, self.robot.arm_actuators, q):
            j = self.model.joint(name)
            self.data.qpos[j.qposadr[0]] = value
            self.data.qvel[j.dofadr[0]] = 0.0
            self.data.ctrl[self.model.actuator(act).id] = value
        mujoco.mj_forward(self.model, self.data)

    def arm_qpos(self) -> NDArray[np.float64]:
        if self.robot is None:
            raise SceneError("this world has no robot", "build it from a scene with a robot")
        return np.array([self.data.qpos[self.model.joint(n).qposadr[0]] for n in self.robot.arm_joints])

    # ------------------------------------------------------------------ physics

    def step(self, n: int = 1) -> None:
        mujoco.mj_step(self.model, self.data, nstep=int(n))

    def settle(self, seconds: float) -> None:
        """Let physics run for ``seconds`` (objects come to rest; the arm holds its targets)."""
        n = int(round(seconds / self.model.opt.timestep))
        if n > 0:
            self.step(n)

    @property
    def time(self) -> float:
        return float(self.data.time)

    # ------------------------------------------------------------------ names

    @property
    def instance_names(self) -> list[str]:
        return list(self.instances)

    @property
    def camera_names(self) -> list[str]:
        return [c.name for c in self.scene.cameras]

    def _camera(self, camera: str | None):
        return self.scene.camera(camera)

    # ------------------------------------------------------------------ cameras

    def intrinsics(self, camera: str | None = None) -> CameraIntrinsics:
        cam = self._camera(camera)
        return camconv.intrinsics(cam.fovy_deg, cam.width, cam.height)

    def T_world_cam(self, camera: str | None = None) -> NDArray[np.float64]:
        """OpenCV camera pose, read back from MuJoCo (so it is what was rendered)."""
        cam = self._camera(camera)
        cid = self.model.camera(cam.name).id
        return camconv.opencv_T_world_cam(self.data.cam_xpos[cid], self.data.cam_xmat[cid])

    def renderer(self, width: int, height: int) -> SimRenderer:
        """One renderer per image size, created on first use and reused."""
        key = (int(width), int(height))
        if key not in self._renderers:
            self._renderers[key] = make_renderer(self.model, *key)
        return self._renderers[key]

    def _prepared(self, camera: str | None, option: mujoco.MjvOption | None = None) -> SimRenderer:
        cam = self._camera(camera)
        r = self.renderer(cam.width, cam.height)
        r.update_scene(self.data, camera=cam.name, scene_option=option)
        return r

    def render_rgb(self, camera: str | None = None) -> NDArray[np.uint8]:
        return self._prepared(camera).render()

    def render_depth(self, camera: str | None = None) -> NDArray[np.float32]:
        """Metres along the optical axis; NaN where no surface is within the far clip. Exact (no depth_noise)."""
        return self._prepared(camera).render_depth()

    def render_rgbd(self, camera: str | None = None) -> RGBDFrame:
        """One RGB-D frame in the OpenCV convention, as a real camera would deliver it."""
        rgb, depth = self._prepared(camera).render_rgbd()
        noise = self._camera(camera).depth_noise
        if noise is not None:
            from saygrasp.sim.depth_noise import PRESETS

            depth = PRESETS[noise].apply(depth, self.noise_rng)
        return RGBDFrame(rgb=rgb, depth=depth, intrinsics=self.intrinsics(camera), T_world_cam=self.T_world_cam(camera))

    def close(self) -> None:
        for r in self._renderers.values():
            r.close()
        self._renderers.clear()

    def __enter__(self) -> "World":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
