"""One simulated episode: build the scene, run the pipeline on its camera, score it, report.

This is evaluation code: it owns the simulator, hands the pipeline only what a
real robot would give it (one RGB-D frame, the robot model, a driver) and reads
the simulator's ground truth afterwards, to score the run.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from saygrasp.app.outputs import OutputFolder
from saygrasp.app.record import RecordingDriver, recorded_run, write_record
from saygrasp.app.pipeline import Pipeline, PipelineConfig, PipelineResult
from saygrasp.speech.audio import Audio
from saygrasp.app.report import result_images, summarise

log = logging.getLogger(__name__)

LIFT_SUCCESS_HEIGHT = 0.10  # m the object must rise (both papers' criterion: lifted clear of the table)


@dataclass
class EpisodeScore:
    """Ground-truth comparison of one episode (simulation only)."""

    chosen_instance: str | None = None
    expected_instance: str | None = None
    right_instance: bool | None = None
    mask_iou: float | None = None
    centre_error_cm: float | None = None
    rotation_error_deg: float | None = None
    lifted_instance: str | None = None
    lift_height: float | None = None
    grasp_success: bool = False
    robot_said_success: bool = False
    target_visible_fraction: float | None = None
    extra: dict = field(default_factory=dict)


class FrameRecorder:
    """Collects camera frames during execution for the report's GIF (every ``period`` s of sim time)."""

    def __init__(self, world: Any, camera: str | None, period: float = 0.25, max_frames: int = 60) -> None:
        self.world, self.camera, self.period, self.max_frames = world, camera, period, max_frames
        self.frames: list[np.ndarray] = []
        self._next = 0.0

    def __call__(self, driver: Any) -> None:
        t = float(self.world.data.time)
        if t >= self._next and len(self.frames) < self.max_frames:
            self.frames.append(self.world.render_rgb(self.camera))
            self._next = t + self.period


def load_world_scene(scene: Any, library: Any, robot: str | None = None):
    """A Scene from a path, a dict or a Scene object, with the robot optionally swapped."""
    from saygrasp.core.errors import SceneError
    from saygrasp.sim.scene import RobotSpec, Scene, load_scene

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


@dataclass
class Snapshot:
    """Ground truth at the moment the camera frame was taken (before the arm moved anything)."""

    labels: np.ndarray
    id_to_instance: dict[int, str]
    poses: dict[str, np.ndarray]

    @classmethod
    def take(cls, world: Any, camera: str | None) -> "Snapshot":
        from saygrasp.sim import ground_truth as gt

        labels, ids = gt.segmentation(world, camera)
        return cls(labels, ids, gt.object_poses(world))


def score_episode(world: Any, result: PipelineResult, snapshot: Snapshot, expected_instance: str | None) -> EpisodeScore:
    """Compare what the pipeline chose (against the scene as it was seen) and did (now) with ground truth."""
    from saygrasp.eval import perception_metrics as pm
    from saygrasp.sim import ground_truth as gt

    score = EpisodeScore(expected_instance=expected_instance, robot_said_success=result.ok)
    perception = result.perception
    if perception is not None and perception.target is not None:
        ids, id_to_instance = snapshot.labels, snapshot.id_to_instance
        mask = perception.target.mask
        # The chosen instance is the one whose true mask overlaps the chosen proposal most.
        best, best_iou = None, 0.0
        for label, name in id_to_instance.items():
            iou = pm.mask_iou(mask, ids == label)
            if iou > best_iou:
                best, best_iou = name, iou
        score.chosen_instance = best
        if expected_instance is not None:
            score.mask_iou = pm.mask_iou(mask, ids == _label_of(id_to_instance, expected_instance))
            score.right_instance = best == expected_instance and score.mask_iou >= 0.5
        if perception.pose is not None and best is not None:
            instance = expected_instance if expected_instance is not None else best
            T_true = snapshot.poses[instance]
            entry = world.library.get(gt.library_name(world, instance))
            mesh = world.library.mesh(entry.name)
            # E-CPE at the centre of the model's bounding box; box symmetry about the model axes.
            centre = mesh.bounds.mean(axis=0)
            score.centre_error_cm = pm.centre_error_cm(perception.pose.T_world_obj, T_true, centre)
            score.rotation_error_deg = pm.rotation_error_deg(perception.pose.R, T_true[:3, :3], entry.symmetry,
                                                             box_R=np.eye(3), box_half=mesh.extents / 2.0)
    if result.place_outcome is not None and result.command is not None:
        score.extra["placed"] = place_satisfied(world, snapshot, result.command.destination,
                                                expected_instance or score.chosen_instance)
        score.grasp_success = bool(score.extra["placed"] and result.place_outcome.success)
        return score
    # Lift: which object rose, by how much (ground truth, after execution).
    if result.outcome is not None:
        poses = gt.object_poses(world)
        rises = {name: poses[name][2, 3] - T[2, 3] for name, T in snapshot.poses.items() if name in poses}
        if rises:
            lifted = max(rises, key=rises.get)
            score.lifted_instance, score.lift_height = lifted, float(rises[lifted])
            wanted = expected_instance or score.chosen_instance
            score.grasp_success = bool(rises[lifted] >= LIFT_SUCCESS_HEIGHT and (wanted is None or lifted == wanted))
    return score


def place_satisfied(world: Any, snapshot: Snapshot, destination: Any, instance: str | None) -> bool:
    """Ground truth: is ``instance`` now resting where ``destination`` said (speaker's directions)?"""
    from saygrasp.core.spatial import SpeakerFrame
    from saygrasp.sim import ground_truth as gt

    if instance is None or destination is None:
        return False
    now, before = gt.object_poses(world)[instance][:3, 3], snapshot.poses[instance][:3, 3]
    speaker = SpeakerFrame()
    resting = abs(now[2] - before[2]) < 0.03 or destination.kind == "on"
    if not resting or np.linalg.norm((now - before)[:2]) < 0.03:
        return False
    if destination.reference is None:  # relative to the speaker: "in front of me"
        if destination.kind == "in_front_of" or destination.kind == "near":
            return bool(speaker.frontness(now[None])[0] > speaker.frontness(before[None])[0] + 0.03)
        return True
    # The reference: the instance of that kind nearest the spot (ground truth positions).
    names = set(destination.reference.object_names)
    refs = [n for n in snapshot.poses if n != instance and gt.library_name(world, n) in names]
    if not refs:
        return False
    ref = min(refs, key=lambda n: np.linalg.norm(snapshot.poses[n][:2, 3] - now[:2]))
    r = snapshot.poses[ref][:3, 3]
    d = now - r
    checks = {
        "on": np.linalg.norm(d[:2]) < 0.08 and d[2] > 0.0,
        "near": np.linalg.norm(d[:2]) < 0.20,
        "left_of": speaker.leftness(d[None])[0] > 0.03,
        "right_of": speaker.leftness(d[None])[0] < -0.03,
        "in_front_of": speaker.frontness(d[None])[0] > 0.03,
        "behind": speaker.frontness(d[None])[0] < -0.03,
    }
    return bool(checks.get(destination.kind, np.linalg.norm(d[:2]) < 0.25))


def _label_of(id_to_instance: dict[int, str], instance: str) -> int:
    for label, name in id_to_instance.items():
        if name == instance:
            return label
    return -1


def run_episode(
    scene: Any,
    out_dir: "Path | OutputFolder | None" = None,
    say: str | None = None,
    audio: Any = None,
    robot: str | None = None,
    camera: str | None = None,
    extra_libraries: Sequence[Path] = (),
    whisper_model: str | None = None,
    language: str | None = None,
    grasp_strategy: str = "full",
    seed: int | None = None,
    title: str = "saygrasp run",
    expected_instance: str | None = None,
    record_frames: bool = True,
    library: Any = None,
    pipeline_factory: Callable[[Any], Pipeline] | None = None,
    prepare: Callable[[Any], dict[str, Any]] | None = None,
) -> PipelineResult:
    """Run one command on one scene in simulation; write the report into ``out_dir``.

    Everything that can fail without the robot is checked before the arm moves, in
    this order: the scene, the camera name, the recording, the models, the output
    folder (``app.outputs``: writable, and never a file the user owns). Then ``result.json`` says
    "running" (an earlier run's report is gone), the command runs, and the report
    is written with ``result.json`` last. An interrupt or crash mid-run leaves an
    "interrupted" / "error" record with every command the arm was sent.
    ``seed`` None places objects with the scene's own ``placement.seed``.

    ``prepare(world)``, for benchmarks, may return ``say`` / ``audio`` /
    ``expected_instance`` computed from the built world (e.g. naming the object
    that ended up in front of an occluded target). Returns the pipeline's result
    with ``.score`` (an ``EpisodeScore``) attached.
    """
    from saygrasp.objects.library import ObjectLibrary
    from saygrasp.robot.drivers.sim import SimDriver
    from saygrasp.sim.world import World
    from saygrasp.speech.audio import load_audio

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
    world.library = library
    try:
        cam = camera or world.camera_names[0]
        if prepare is not None:
            overrides = prepare(world)
            say = overrides.get("say", say)
            audio = overrides.get("audio", audio)
            expected_instance = overrides.get("expected_instance", expected_instance)
        if pipeline_factory is not None:
            pipeline = pipeline_factory(world)
        else:
            config = PipelineConfig(whisper_model=whisper_model, grasp_strategy=grasp_strategy,  # type: ignore[arg-type]
                                    language=language)
            pipeline = Pipeline(library, world.robot, config, T_world_base=world_scene.robot.T_world_base)
        setup_s = pipeline.preload(speech=audio is not None) if out_dir is not None else 0.0
        # Inputs and models are good: now the output folder (made only for a run that can start).
        out = OutputFolder.open(out_dir, "run") if isinstance(out_dir, (str, Path)) else out_dir
        frame = world.render_rgbd(cam)
        snapshot = Snapshot.take(world, cam)
        recorder = FrameRecorder(world, cam) if record_frames and out is not None else None
        driver = RecordingDriver(SimDriver(world, monitor=recorder))
        if recorder is not None:
            recorder.frames.append(frame.rgb)
        request = {"say": say, "audio": getattr(audio, "source", None) if audio is not None else None,
                   "scene": str(getattr(world_scene, "path", None) or "<scene>"), "seed": seed, "title": title}
        if out is not None:
            out.clear_previous()
            write_record(out, {"status": "running", "request": request})
        question_path = out.file("question.wav") if out is not None else None
        with recorded_run(driver, out, request):  # Ctrl-C or a crash: the record of what moved is written first
            result = pipeline.run(frame, driver, text=say, audio=audio, question_audio_path=question_path)
        if setup_s:
            result.timings["setup"] = result.timings.get("setup", 0.0) + setup_s
        score = score_episode(world, result, snapshot, expected_instance)
        result.score = score  # type: ignore[attr-defined]
        if out is not None:
            from saygrasp.app.report import write_report

            images = result_images(frame, result, world.robot.gripper)
            if recorder is not None and result.outcome is not None:
                recorder.frames.append(world.render_rgb(cam))
            summary = summarise(result, score)
            summary["request"], summary["motion"] = request, driver.motion.to_dict()
            result.out = out
            result.record_path = write_report(
                out, summary, images, recorder.frames if recorder is not None else (), title=title)
        return result
    finally:
        world.close()

