"""One simulated run: build the scene, run the pipeline on its camera, report.

This code owns the simulator and hands the pipeline only what a real robot would give
it (one RGB-D frame, the robot model, a driver). The simulator's ground truth is read
only by an ``EpisodeJudge`` the caller hands in (``eval.episode.GroundTruthJudge``):
``saygrasp demo`` / ``run`` put its score in the report, the benchmarks count it.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Protocol, Sequence

import numpy as np
from numpy.typing import NDArray

from saygrasp.app.clear_way import run_clearing
from saygrasp.app.config import GraspStrategy, PipelineConfig
from saygrasp.app.outputs import OutputFolder
from saygrasp.app.pipeline import AudioInput, Pipeline
from saygrasp.app.record import RecordingDriver, recorded_run, write_record
from saygrasp.app.report import result_images, summarise, write_report
from saygrasp.app.results import PipelineResult
from saygrasp.core.camera import RGBDFrame
from saygrasp.core.errors import SceneError
from saygrasp.objects.library import ObjectLibrary
from saygrasp.robot.drivers.sim import SimDriver
from saygrasp.sim.objects import unlisted_names
from saygrasp.sim.scene import RobotSpec, Scene
from saygrasp.sim.scene_file import load_scene
from saygrasp.sim.world import World
from saygrasp.speech.audio import Audio, load_audio

log = logging.getLogger(__name__)

SceneInput = Scene | dict | str | Path  # a Scene, its fields, or a scene file


class EpisodeJudge(Protocol):
    """Reads the simulator's ground truth around one run: ``observe`` whenever a camera frame is taken
    (the first before anything moves, then each look after a set-aside, push or slide), ``judge`` once
    the run ended; what it returns is the report's ``ground_truth`` (JSON-able)."""

    def observe(self, world: World, camera: str) -> None: ...

    def judge(self, world: World, result: PipelineResult) -> dict[str, object]: ...


def _looking(world: World, camera: str, judge: EpisodeJudge | None) -> Callable[[], RGBDFrame]:
    """A fresh camera frame each call, the judge told of each (it scores the frame a target was chosen in)."""
    def look() -> RGBDFrame:
        if judge is not None:
            judge.observe(world, camera)
        return world.render_rgbd(camera)
    return look


@dataclass
class Overrides:
    """The command a benchmark's ``prepare(world)`` decides once the world is built (e.g. one naming
    the object that ended up in front of an occluded target), instead of the run's ``say`` / ``audio``."""

    say: str | None = None
    audio: AudioInput | None = None


class FrameRecorder:
    """Collects camera frames during execution for the report's GIF (every ``period`` s of sim time)."""

    def __init__(self, world: World, camera: str | None, period: float = 0.25, max_frames: int = 60) -> None:
        self.world, self.camera, self.period, self.max_frames = world, camera, period, max_frames
        self.frames: list[NDArray[np.uint8]] = []
        self._next = 0.0

    def __call__(self, driver: SimDriver) -> None:
        t = float(self.world.data.time)
        if t >= self._next and len(self.frames) < self.max_frames:
            self.frames.append(self.world.render_rgb(self.camera))
            self._next = t + self.period


def load_world_scene(scene: SceneInput, library: ObjectLibrary, robot: str | None = None) -> Scene:
    """A Scene from a path, a dict or a Scene object, with the robot optionally swapped."""
    if isinstance(scene, dict):
        scene = Scene.model_validate(scene)
    elif not isinstance(scene, Scene):
        scene = load_scene(scene, library)
    if scene.robot is None and robot is None:
        raise SceneError("the scene has no robot", "add `robot: {name: panda}` to the scene or pass --robot")
    if robot is not None:
        base = scene.robot or RobotSpec()
        scene = scene.model_copy(update={"robot": base.model_copy(update={"name": robot})})
    return scene


def run_episode(
    scene: SceneInput,
    out_dir: Path | OutputFolder | None = None,
    say: str | None = None,
    audio: AudioInput | None = None,
    robot: str | None = None,
    camera: str | None = None,
    extra_libraries: Sequence[Path] = (),
    whisper_model: str | None = None,
    language: str | None = None,
    grasp_strategy: GraspStrategy = "full",
    seed: int | None = None,
    title: str = "saygrasp run",
    record_frames: bool = True,
    library: ObjectLibrary | None = None,
    pipeline_factory: Callable[[World], Pipeline] | None = None,
    prepare: Callable[[World], Overrides] | None = None,
    judge: EpisodeJudge | None = None,
    move_others: bool = True, announce: Callable[[str], None] | None = None, slide_flat: bool = True,
) -> PipelineResult:
    """Run one command on one scene in simulation; write the report into ``out_dir``.

    Everything that can fail without the robot is checked before the arm moves, in this order:
    the scene, the camera name, the recording, the models, the output folder (``app.outputs``:
    writable, and never a file the user owns). Then ``result.json`` says "running" (an earlier
    run's report is gone), the command runs, and the report is written with ``result.json`` last.
    An interrupt or crash mid-run leaves an "interrupted" / "error" record with every command the
    arm was sent. ``seed`` None places objects with the scene's own ``placement.seed``.
    ``prepare(world)`` (benchmarks) may change the command once the world is built; ``judge``
    scores the run against ground truth. ``move_others``: set aside what is in the way (``app.clear_way``);
    ``slide_flat``: slide a target lying flat over a table edge (``app.slide_to_edge``).
    The world has every object; the pipeline (a factory's too) lacks the ``library: false`` ones."""
    if isinstance(out_dir, (str, Path)):
        OutputFolder.check(out_dir)  # a file or an unwritable place fails now, not after the models load
    if library is None:
        library = ObjectLibrary.from_folders(*extra_libraries) if extra_libraries else ObjectLibrary.builtin()
    world_scene = load_world_scene(scene, library, robot)
    if camera is not None:
        world_scene.camera(camera)  # an unknown name fails here, naming the scene's cameras
    if audio is not None and not isinstance(audio, Audio):
        audio = load_audio(audio)  # a bad recording is refused before any model loads
    world = World.from_scene(world_scene, library, seed=seed)
    try:
        cam = camera or world.camera_names[0]
        if prepare is not None:
            overrides = prepare(world)
            say, audio = overrides.say, overrides.audio
        config = PipelineConfig(whisper_model=whisper_model, language=language, grasp_strategy=grasp_strategy,
                                move_others=move_others, slide_flat=slide_flat)
        pipeline = _pipeline(world, library, config, pipeline_factory)
        setup_s = pipeline.preload(speech=audio is not None) if out_dir is not None else 0.0
        # Inputs and models are good: now the output folder (made only for a run that can start).
        out = OutputFolder.open(out_dir, "run") if isinstance(out_dir, (str, Path)) else out_dir
        frame = world.render_rgbd(cam)
        if judge is not None:
            judge.observe(world, cam)
        recorder = FrameRecorder(world, cam) if record_frames and out is not None else None
        driver = RecordingDriver(SimDriver(world, monitor=recorder))
        if recorder is not None:
            recorder.frames.append(frame.rgb)
        request = {"say": say, "audio": getattr(audio, "source", None) if audio is not None else None,
                   "scene": str(getattr(world_scene, "path", None) or "<scene>"), "seed": seed, "title": title}
        _start_record(out, request)
        question_path = out.file("question.wav") if out is not None else None
        with recorded_run(driver, out, request):  # Ctrl-C or a crash: the record of what moved is written first
            result = run_clearing(pipeline, frame, driver, look=_looking(world, cam, judge), announce=announce,
                                  text=say, audio=audio, question_audio_path=question_path)
        if setup_s:
            result.timings["setup"] = result.timings.get("setup", 0.0) + setup_s
        ground_truth = judge.judge(world, result) if judge is not None else None
        if out is not None:
            if recorder is not None and result.outcome is not None:
                recorder.frames.append(world.render_rgb(cam))
            summary = summarise(result, ground_truth)
            summary["request"], summary["motion"] = request, driver.motion.to_dict()
            result.out = out
            result.record_path = write_report(out, summary, result_images(frame, result, world.robot.gripper),
                                              recorder.frames if recorder is not None else (), title=title)
        return result
    finally:
        world.close()


def _pipeline(world: World, library: ObjectLibrary, config: PipelineConfig,
              factory: Callable[[World], Pipeline] | None) -> Pipeline:
    """The run's pipeline, whose library lacks the scene's ``library: false`` objects (the world has them)."""
    unlisted = unlisted_names(world.scene)
    if factory is None:
        return Pipeline(library.without(unlisted), world.robot, config, T_world_base=world.scene.robot.T_world_base)
    pipeline = factory(world)
    if pipeline.library.without(unlisted) is not pipeline.library:
        raise ValueError(f"the pipeline_factory's pipeline knows the scene's library: false objects "
                         f"({', '.join(sorted(unlisted))}): give it sim.objects.pipeline_library(world.scene, ...)")
    return pipeline


def _start_record(out: OutputFolder | None, request: dict) -> None:
    """An earlier run's report goes; ``result.json`` says "running" until this one ends."""
    if out is not None:
        out.clear_previous()
        write_record(out, {"status": "running", "request": request})
