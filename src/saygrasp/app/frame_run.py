"""``saygrasp run --frame DIR``: one command on a recorded RGB-D frame, for a real arm or a dry run.

The frame comes from disk (``core/frame_io.py``), not from a simulator, so this is
the path a user's own camera takes. Without ``host`` nothing moves: the pipeline
stops once a collision-free plan exists (status "planned"), and the commands a
robot would receive are replayed through ``DryRunDriver`` into ``commands.json``.
With ``host`` the plan goes to the real Panda (panda-python) or UR5e (ur-rtde).
"""

from __future__ import annotations

import json
import logging
from pathlib import Path
from typing import Sequence

import mujoco
import numpy as np
from numpy.typing import NDArray

from saygrasp.app.outputs import OutputFolder
from saygrasp.app.config import GraspStrategy, PipelineConfig
from saygrasp.app.pipeline import AudioInput, Pipeline
from saygrasp.app.record import RecordingDriver, recorded_run, write_record
from saygrasp.app.report import result_images, summarise, write_report
from saygrasp.app.results import PipelineResult
from saygrasp.arms.models import RobotModel
from saygrasp.arms.registry import ROBOT_NAMES, add_robot
from saygrasp.core.errors import SaygraspError
from saygrasp.core.frame_io import FrameInfo, read_frame
from saygrasp.core.io import atomic_write_text, to_jsonable
from saygrasp.objects.library import ObjectLibrary
from saygrasp.robot.driver import DryRunDriver, RobotDriver
from saygrasp.robot.drivers.panda import PandaDriver
from saygrasp.robot.drivers.ur5e import UR5eDriver
from saygrasp.robot.execution import execute_pick, execute_place
from saygrasp.speech.audio import Audio, load_audio

log = logging.getLogger(__name__)

# How far (rad, any joint) the arm may be from where the frame says it was: the
# self-filter masks the arm where the frame shows it, and the plan starts there.
JOINT_TOLERANCE_RAD = 0.02


def robot_model(name: str, T_world_base: NDArray[np.float64]) -> RobotModel:
    if name not in ROBOT_NAMES:
        raise SaygraspError(f"unknown robot {name!r}", f"use one of {', '.join(ROBOT_NAMES)}")
    return add_robot(mujoco.MjSpec(), name, T_world_base=T_world_base)


def connect_arm(robot: str, host: str) -> PandaDriver | UR5eDriver:
    """The real arm's driver (its optional extra must be installed: the driver says which if not)."""
    if robot == "panda":
        return PandaDriver(host)
    return UR5eDriver(host)


def start_joints(model: RobotModel, info: FrameInfo, driver: RobotDriver | None) -> NDArray[np.float64]:
    expected = info.joints
    if expected is not None and len(expected) != model.n_arm:
        raise SaygraspError(f"camera.json has {len(expected)} joints but the {model.name} has {model.n_arm}",
                            "record the arm's joint angles in order, in radians, or drop 'joints'")
    if driver is None:
        return model.home_qpos.copy() if expected is None else np.asarray(expected, dtype=float)
    q = driver.joint_positions()
    if expected is not None and np.max(np.abs(q - expected)) > JOINT_TOLERANCE_RAD:
        raise SaygraspError(
            f"the arm has moved {np.degrees(np.max(np.abs(q - expected))):.1f} deg since the frame was taken",
            "take a new frame with the arm where it is now (and its joints in camera.json)")
    return q


def run_frame(
    folder: str | Path,
    out_dir: Path | OutputFolder,
    say: str | None = None,
    audio: AudioInput | None = None,
    robot: str | None = None,
    host: str | None = None,
    extra_libraries: Sequence[Path] = (),
    whisper_model: str | None = None,
    grasp_strategy: GraspStrategy = "full",
    language: str | None = None,
) -> PipelineResult:
    """Run one command on the frame in ``folder``; write ``result.json``, pictures and (dry run) ``commands.json``.

    As in simulation (``app.sim_run.run_episode``), everything that can fail without the
    robot is checked before the real arm is even connected: the frame, the robot model,
    the recording, the models, the output folder. An interrupt stops the arm (its driver's
    stop call) and leaves an "interrupted" record of every command it was sent.
    """
    if isinstance(out_dir, (str, Path)):
        OutputFolder.check(out_dir)  # a file or an unwritable place fails now, not after the models load
    frame, info = read_frame(folder)
    robot = robot or info.robot
    if robot is None:
        raise SaygraspError(f"{Path(folder) / 'camera.json'} names no robot", "pass --robot panda or --robot ur5e")
    model = robot_model(robot, info.T_world_base)
    library = ObjectLibrary.from_folders(*extra_libraries) if extra_libraries else ObjectLibrary.builtin()
    if audio is not None and not isinstance(audio, Audio):
        audio = load_audio(audio)
    config = PipelineConfig(whisper_model=whisper_model, grasp_strategy=grasp_strategy,
                            execute=host is not None, language=language)
    pipeline = Pipeline(library, model, config, T_world_base=info.T_world_base)
    setup_s = pipeline.preload(speech=audio is not None)
    out = OutputFolder.open(out_dir, "run") if isinstance(out_dir, (str, Path)) else out_dir
    real = connect_arm(robot, host) if host else None
    q0 = start_joints(model, info, real)
    dry = DryRunDriver(q0, max_opening=model.gripper.max_opening, opening=model.gripper.max_opening)
    driver = RecordingDriver(real or dry)
    request = {"say": say, "audio": getattr(audio, "source", None), "frame": str(folder), "robot": robot,
               "driver": "dry-run" if real is None else f"{robot} at {host}"}
    out.clear_previous()
    write_record(out, {"status": "running", "request": request})
    with recorded_run(driver, out, request):
        result = pipeline.run(frame, driver, text=say, audio=audio, question_audio_path=out.file("question.wav"))
    result.timings["setup"] = result.timings.get("setup", 0.0) + setup_s

    commands = None
    if result.status == "planned":
        commands = _replay(dry, result)
    images = result_images(frame, result, model.gripper)
    summary = summarise(result)
    summary.update(frame=str(folder), robot=robot, driver=request["driver"], request=request,
                   motion=driver.motion.to_dict())
    if commands is not None:
        atomic_write_text(out.file("commands.json"), json.dumps(to_jsonable(commands), indent=2) + "\n")
    result.out = out
    result.record_path = write_report(out, summary, images, title=f"saygrasp run ({summary['driver']})")
    return result


def _replay(dry: DryRunDriver, result: PipelineResult) -> list[dict[str, object]]:
    """What the robot would receive, step by step: the same execution code, through the logging driver."""
    assert result.plan is not None  # a "planned" result holds its plan
    # The fingers would stop on the object at the width the grasp expects.
    dry.closes_to = float(result.plan.grasp.object_width)
    execute_pick(dry, result.plan)
    if result.place_plan is not None:
        execute_place(dry, result.place_plan)
    return [{"command": name, **details} for name, details in dry.commands]
