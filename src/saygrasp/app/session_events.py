"""What a session tells its front end while a turn runs: stages, what was seen, the motion as it plays.

A front end passes ``on_event(kind, data)`` to ``Session.turn``; ``TurnEvents`` calls it from the
session's thread (the one that steps and renders the world) with these kinds:

- ``turn_start`` {turn, utterance}; ``stage`` {stage}: speech, language, perception, grasp, motion,
  execution (and "place" for a put-down); ``heard`` {text}; ``command`` {command: Command.to_dict()}
- ``perception`` {mask (H, W) bool or None, scene_points (N, 3), target_points (M, 3) or None,
  box {T_world_obj 4x4, center (3,), extents (3,)} (the model's box in its own frame) or None,
  grasp {T_world_tcp 4x4, opening} or None}: once perception is done, again once a grasp is chosen
- ``view`` {rgb (H, W, 3) uint8, depth (H, W) float32 metres (0 = no reading), sim_time}: at the start
  of the turn and every ``view_period_s`` of simulated time while the arm moves
- ``say`` {text}: what the robot will do that the person did not ask for, before it moves
  ("the can is in the way of the phone; I will move it to the right first", ``app.clear_way``)
- ``done`` {result: TurnResult}

``pace`` (simulated seconds per wall second) slows the simulated motion down to be watched (1.0 =
real time); None runs it as fast as the CPU allows. Arrays are numpy; the front end encodes them.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from saygrasp.app.results import PipelineResult
from saygrasp.core.camera import RGBDFrame
from saygrasp.core.errors import SaygraspError
from saygrasp.objects.library import ObjectLibrary
from saygrasp.robot.planning import PickPlan

if TYPE_CHECKING:
    from saygrasp.robot.drivers.sim import SimDriver

EventHandler = Callable[[str, dict], None]
MAX_CLOUD_POINTS = 20_000  # a browser draws this many points smoothly; more only slows the page


class TurnEvents:
    """The events of one session (``on_event`` set per turn) and the pacing of its simulated motion."""

    def __init__(self, render: Callable[[], RGBDFrame], library: ObjectLibrary, pace: float | None = None,
                 view_period_s: float = 0.2) -> None:
        if pace is not None and pace <= 0:
            raise ValueError(f"pace must be positive (simulated seconds per wall second), not {pace}")
        self.render = render
        self.library = library
        self.pace = pace
        self.view_period_s = view_period_s
        self.on_event: EventHandler | None = None
        self._clock: tuple[float, float] | None = None  # (wall, sim) when the current motion started
        self._next_view = 0.0

    def emit(self, kind: str, **data: object) -> None:
        if self.on_event is not None:
            self.on_event(kind, data)

    def view(self, sim_time: float = 0.0) -> None:
        if self.on_event is None:
            return
        try:
            frame = self.render()
        except SaygraspError:  # a frame folder mid-rewrite: the turn itself says so, the view can wait
            return
        self.emit("view", rgb=frame.rgb, depth=np.nan_to_num(frame.depth, nan=0.0).astype(np.float32),
                  sim_time=float(sim_time))

    # -- the pipeline's progress -------------------------------------------------

    def progress(self, stage: str, result: PipelineResult) -> None:
        """``Pipeline.run``'s progress callback: the stage, and what the stage before it produced."""
        if stage == "language" and result.transcript is not None:
            self.emit("heard", text=result.transcript.text)
        if stage == "perception" and result.command is not None:
            self.emit("command", command=result.command.to_dict())
        if stage == "grasp" or stage == "execution":
            self.seen(result, result.plan if stage == "execution" else None)
        self.emit("stage", stage=stage)
        if stage == "execution":
            self.motion_starts()

    def seen(self, result: PipelineResult, plan: PickPlan | None) -> None:
        perception = result.perception
        if self.on_event is None or perception is None:
            return
        points = np.asarray(perception.scene_points_world, dtype=np.float32).reshape(-1, 3)
        if len(points) > MAX_CLOUD_POINTS:  # an even thinning keeps the cloud's shape
            points = points[:: -(-len(points) // MAX_CLOUD_POINTS)]
        target = perception.target
        box = None
        if perception.pose is not None:
            lo, hi = np.asarray(self.library.shape_of(perception.pose).bounds, dtype=float)
            box = {"T_world_obj": perception.pose.T_world_obj, "center": (lo + hi) / 2, "extents": hi - lo}
        grasp = None if plan is None else {"T_world_tcp": plan.grasp.T_world_tcp,
                                           "opening": float(plan.grasp.opening)}
        self.emit("perception", mask=None if target is None else target.mask, scene_points=points,
                  target_points=None if target is None else np.asarray(target.points_world, dtype=np.float32),
                  box=box, grasp=grasp)

    # -- the motion as it plays ----------------------------------------------------

    def motion_starts(self) -> None:
        self._clock = None
        self._next_view = 0.0

    def monitor(self, driver: SimDriver) -> None:
        """Called after every control sample: keep simulated time to ``pace``, show a view now and then."""
        if self.pace is None and self.on_event is None:
            return
        now, sim = time.perf_counter(), driver.sim_time
        if self._clock is None:
            self._clock = (now, sim)
            self._next_view = sim
        if self.pace is not None:
            ahead = self._clock[0] + (sim - self._clock[1]) / self.pace - now
            if ahead > 0:
                time.sleep(ahead)
        if self.on_event is not None and sim >= self._next_view:
            self._next_view = sim + self.view_period_s
            self.view(sim)
