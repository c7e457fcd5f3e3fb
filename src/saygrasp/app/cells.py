"""Where a session's arm and camera are: a simulated world, or a real camera's frame folder and arm.

A *cell* gives a session the three things a robot cell has: a fresh RGB-D view (``frame()``), the arm
(``driver``, ``robot``, ``T_world_base``) and a clock for the arm's own time. ``SimCell`` renders the
MuJoCo world and moves it with ``SimDriver``. ``FrameCell`` reads the frame folder again at every turn
(a capture loop, ``saygrasp capture``, may rewrite it between turns) and moves a real Panda or UR5e
(``host``) or nothing at all: without a host it is a dry run, and every plan ends "planned".
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from saygrasp.app.frame_run import robot_model, start_joints, connect_arm
from saygrasp.app.sim_run import SceneInput, load_world_scene
from saygrasp.arms.models import RobotModel
from saygrasp.core.camera import RGBDFrame
from saygrasp.core.errors import SaygraspError
from saygrasp.core.frame_io import read_frame
from saygrasp.objects.library import ObjectLibrary
from saygrasp.robot.driver import DryRunDriver, RobotDriver
from saygrasp.robot.drivers.sim import SimDriver
from saygrasp.sim.objects import pipeline_library
from saygrasp.sim.world import World


class SimCell:
    """The simulated world of a scene file; ``monitor`` is called after every control sample.
    The world holds every object of ``library``; ``pipeline_library`` is what a pipeline on it may
    know: ``library`` less the scene's ``library: false`` objects (``sim.objects.pipeline_library``)."""

    executes = True

    def __init__(self, scene: SceneInput, library: ObjectLibrary, robot: str | None = None,
                 camera: str | None = None, monitor: Callable[[SimDriver], None] | None = None) -> None:
        world_scene = load_world_scene(scene, library, robot)
        if camera is not None:
            world_scene.camera(camera)  # an unknown name fails here, naming the scene's cameras
        self.pipeline_library = pipeline_library(world_scene, library)
        self.world = World.from_scene(world_scene, library)
        self.camera = camera or self.world.camera_names[0]
        self.robot: RobotModel = self.world.robot
        self.T_world_base: NDArray[np.float64] = world_scene.robot.T_world_base
        self.driver: SimDriver = SimDriver(self.world, monitor=monitor)

    def frame(self) -> RGBDFrame:
        return self.world.render_rgbd(self.camera)

    def clock(self) -> float:
        return self.driver.sim_time

    def close(self) -> None:
        self.world.close()


class FrameCell:
    """A recorded or live frame folder, and the real arm at ``host`` (None = a dry run)."""

    def __init__(self, folder: str | Path, robot: str | None = None, host: str | None = None) -> None:
        self.folder = Path(folder)
        _, info = read_frame(self.folder)  # a bad folder fails before any model loads
        name = robot or info.robot
        if name is None:
            raise SaygraspError(f"{self.folder / 'camera.json'} names no robot", "pass --robot panda or --robot ur5e")
        self.robot = robot_model(name, info.T_world_base)
        self.T_world_base = info.T_world_base
        self.real = connect_arm(name, host) if host else None
        self.executes = self.real is not None
        q0 = start_joints(self.robot, info, self.real)
        opening = self.robot.gripper.max_opening
        self.driver: RobotDriver = self.real or DryRunDriver(q0, max_opening=opening, opening=opening)
        self._t0 = time.perf_counter()

    def frame(self) -> RGBDFrame:
        frame, info = read_frame(self.folder)
        if self.real is not None:
            start_joints(self.robot, info, self.real)  # the frame must show the arm where it is now
        return frame

    def clock(self) -> float:
        return time.perf_counter() - self._t0

    def close(self) -> None:
        if self.real is not None:
            self.real.stop()
