"""A compiled MuJoCo tabletop world: model, data, the placed object instances, the cameras, the
robot (or none), physics stepping and rendering.

``World`` (``world.py``) builds one from a scene (placement rule, settling); the layouts that
need physics or visibility (``pile.py``, ``occluded.py``) build table-only ones directly.
``T_world_cam`` read back from MuJoCo is OpenCV (``saygrasp.sim.camera``).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import ArrayLike, NDArray

from saygrasp.arms.models import RobotModel
from saygrasp.core.camera import CameraIntrinsics, RGBDFrame
from saygrasp.core.errors import SceneError
from saygrasp.objects.entry import ObjectEntry
from saygrasp.objects.library import ObjectLibrary
from saygrasp.sim.camera import intrinsics, opencv_T_world_cam
from saygrasp.sim.depth_noise import PRESETS
from saygrasp.sim.layout import OccludedLayout, Placement
from saygrasp.sim.render import SimRenderer, configure_visual, make_renderer
from saygrasp.sim.scene import CameraSpec, Scene

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Instance:
    """One object in the world: its instance name, library entry and MuJoCo body."""

    name: str
    entry: ObjectEntry
    body_id: int
    rgba: tuple[float, float, float, float]


class CompiledWorld:
    """A compiled tabletop world: model, data, object instances, cameras, robot, renderers."""

    def __init__(
        self, spec: mujoco.MjSpec, scene: Scene, library: ObjectLibrary | None,
        placements: list[Placement], robot: RobotModel | None = None, layout: OccludedLayout | None = None,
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
            # A textured object is drawn in its texture whatever colour the scene gave it (mjcf.add_object).
            rgba = tuple(p.rgba) if p.rgba is not None and not p.entry.textured else tuple(p.entry.rgba)
            self.instances[p.instance] = Instance(p.instance, p.entry, bid, rgba)  # type: ignore[arg-type]
        if robot is not None:
            self._go_home()
        mujoco.mj_forward(self.model, self.data)

    # ------------------------------------------------------------------ robot

    def _go_home(self) -> None:
        assert self.robot is not None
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

    def _camera(self, camera: str | None) -> CameraSpec:
        return self.scene.camera(camera)

    # ------------------------------------------------------------------ cameras

    def intrinsics(self, camera: str | None = None) -> CameraIntrinsics:
        cam = self._camera(camera)
        return intrinsics(cam.fovy_deg, cam.width, cam.height)

    def T_world_cam(self, camera: str | None = None) -> NDArray[np.float64]:
        """OpenCV camera pose, read back from MuJoCo (so it is what was rendered)."""
        cam = self._camera(camera)
        cid = self.model.camera(cam.name).id
        return opencv_T_world_cam(self.data.cam_xpos[cid], self.data.cam_xmat[cid])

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
            depth = PRESETS[noise].apply(depth, self.noise_rng)
        return RGBDFrame(rgb=rgb, depth=depth, intrinsics=self.intrinsics(camera), T_world_cam=self.T_world_cam(camera))

    def close(self) -> None:
        for r in self._renderers.values():
            r.close()
        self._renderers.clear()

    def __enter__(self) -> CompiledWorld:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

