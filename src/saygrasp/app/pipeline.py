"""The whole chain: speech -> text -> Command -> perception -> pose -> grasp -> motion -> outcome.

This module and ``cli.py`` are the only places that know every stage. Each stage
is timed, and each stage's failure becomes a ``PipelineResult`` with a
``status``, the ``stage`` that stopped and a ``reason``, instead of an exception.
Nothing here reads the simulator's ground truth: the pipeline sees one RGB-D
frame, the object library, the robot's model and a driver.
"""

from __future__ import annotations

import logging
import time
from contextlib import contextmanager
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Iterator, Literal

import numpy as np

from saygrasp.core.camera import RGBDFrame
from saygrasp.core.spatial import SpeakerFrame
from saygrasp.core.errors import SaygraspError

log = logging.getLogger(__name__)

Status = Literal["success", "failed", "ambiguous", "rejected", "error", "planned"]
Stage = Literal["speech", "language", "perception", "grasp", "motion", "execution", "done"]


@dataclass
class PipelineConfig:
    """Choices a user makes once per session."""

    whisper_model: str | None = None  # folder or model name; None = the packaged base model
    language: str | None = None  # force "en" / "zh"; None = detect
    speaker: SpeakerFrame = field(default_factory=SpeakerFrame)
    grasp_strategy: Literal["full", "wsgs_box"] = "full"
    speak_questions: bool = True  # ask back in speech when the command came as speech
    planning_time_s: float = 4.0  # over all grasp candidates
    execute: bool = True  # False = a dry run: stop with status "planned" once the plan exists
    # Motion obstacles: also the unseen far side behind seen steep surfaces, along the camera's rays
    # (robot/collision.py). Safer around an object whose back is hidden, but on these benchmarks it
    # refused more grasps than it saved (docs/benchmarks.md, session 3), so off by default: columns.
    shadow_obstacles: bool = False
    # A registered pose that explains less of the seen points than this is no basis for a grasp: the
    # arm would close on air. In 200 pile rounds (both robots) every lifted object's pose explained
    # >= 53 % of its points; the grasps made on poses under 45 % (cereal boxes and a spoon on top of
    # others, 0-38 %) all closed on nothing.
    min_pose_fitness: float = 0.45


@dataclass
class PipelineResult:
    """What happened. ``status`` is "success" only after a verified grasp (or place);
    "planned" is a dry run's end (``PipelineConfig.execute = False``)."""

    status: Status
    stage: Stage
    reason: str = ""
    transcript: Any = None
    command: Any = None
    perception: Any = None
    grasps: Any = None
    plan: Any = None
    outcome: Any = None
    place_plan: Any = None
    place_outcome: Any = None
    question: str = ""  # for ambiguous commands: what to ask the user
    question_audio: Path | None = None
    timings: dict[str, float] = field(default_factory=dict)
    # Set by the run that wrote the report (app.outputs / app.record), not by the pipeline.
    out: Any = None  # the OutputFolder the files went to
    record_path: Path | None = None  # its result.json, or the fallback file where that failed

    @property
    def ok(self) -> bool:
        return self.status == "success"

    @property
    def total_time(self) -> float:
        return float(sum(self.timings.values()))


class _Timer:
    def __init__(self) -> None:
        self.timings: dict[str, float] = {}

    @contextmanager
    def stage(self, name: str) -> Iterator[None]:
        start = time.perf_counter()
        try:
            yield
        finally:
            self.timings[name] = self.timings.get(name, 0.0) + time.perf_counter() - start


class Pipeline:
    """Runs commands against one robot. Models load lazily, once per ``Pipeline``.

    ``library`` is the object library; ``robot`` the ``RobotModel`` of the arm that
    ``driver`` moves. The pipeline never touches a simulator: a camera frame comes
    in, joint commands go out through the driver.
    """

    def __init__(
        self,
        library: Any,
        robot: Any,
        config: PipelineConfig | None = None,
        T_world_base: np.ndarray | None = None,
    ) -> None:
        self.library = library
        self.robot = robot
        self.config = config or PipelineConfig()
        # Where the arm is mounted: calibration the user gives, not something we observe.
        self.T_world_base = np.eye(4) if T_world_base is None else np.asarray(T_world_base, dtype=float)
        self._recognizer = None
        self._prepared_for: Any = None  # the library the recogniser's corrector was built for
        self._templates = None
        self._self_filter = None

    @property
    def self_filter(self) -> Any:
        """The arm's own model, for taking its pixels out of the camera view."""
        if self._self_filter is None or self._self_filter.robot.name != self.robot.name:
            from saygrasp.robot.self_filter import RobotSelfFilter

            self._self_filter = RobotSelfFilter(self.robot.name, self.T_world_base)
        return self._self_filter

    @property
    def templates(self) -> Any:
        """Per-object views and shape features, built once for the whole library."""
        if self._templates is None:
            from saygrasp.perception.templates import TemplateBank

            self._templates = TemplateBank.from_library(self.library)
        return self._templates

    # -- stages ---------------------------------------------------------------

    @property
    def recognizer(self) -> Any:
        if self._recognizer is None:
            from saygrasp.language import parse
            from saygrasp.speech import Recognizer

            self._recognizer = Recognizer(model=self.config.whisper_model, read_command=parse)
        return self._recognizer

    def _prepare_recognizer(self) -> None:
        """Build the library's correction vocabulary once, not inside the first command's timing."""
        if self._prepared_for is not self.library:
            self.recognizer.prepare(self.library)
            self._prepared_for = self.library

    def preload(self, speech: bool) -> float:
        """Load every model a command will need (Whisper when ``speech``, the library's templates, the
        arm's self-filter) now, so a missing or corrupt model fails before anything moves and outside
        the first command's timing. Returns the seconds it took."""
        start = time.perf_counter()
        if speech:
            self.recognizer.model
            self._prepare_recognizer()
        self.templates, self.self_filter
        return time.perf_counter() - start

    def transcribe(self, audio_path: Any) -> Any:
        """Recognise a recording: a path, or an ``Audio`` that the caller loaded (and so checked) already."""
        from saygrasp.speech import load_audio, vocabulary_prompt, vocabulary_prompts
        from saygrasp.speech.audio import Audio

        audio = audio_path if isinstance(audio_path, Audio) else load_audio(audio_path)
        language = self.config.language
        # Unknown language: one prompt per language; the recogniser uses the detected one's.
        prompt = vocabulary_prompt(self.library, language) if language else vocabulary_prompts(self.library)
        # The library also corrects the transcript against the command vocabulary (known language too).
        return self.recognizer.transcribe(audio, prompt=prompt, language=language, library=self.library)

    def understand(self, text: str) -> Any:
        from saygrasp.language import parse

        return parse(text, self.library, language=self.config.language)

    # -- the whole chain -------------------------------------------------------

    def run(
        self,
        frame: RGBDFrame,
        driver: Any,
        text: str | None = None,
        audio: Any = None,
        question_audio_path: Path | None = None,
    ) -> PipelineResult:
        """Say (``text``) or speak (``audio``) one command; see, grasp, report.

        Every failure comes back as a result with ``stage`` and ``reason``; the arm
        moves only once a reachable, collision-free grasp plan exists.
        """
        if (text is None) == (audio is None):
            raise ValueError("give exactly one of text or audio")
        timer = _Timer()
        result = PipelineResult(status="error", stage="speech", timings=timer.timings)

        def stop(status: Status, stage: Stage, reason: str) -> PipelineResult:
            result.status, result.stage, result.reason = status, stage, reason
            log.info("%s at %s: %s", status, stage, reason)
            return result

        # Speech.
        if audio is not None:
            try:
                with timer.stage("setup"):  # once per Pipeline: load (and verify) the Whisper model
                    self.recognizer.model
                    self._prepare_recognizer()
                with timer.stage("speech"):
                    from saygrasp.speech.audio import Audio, load_audio

                    audio = audio if isinstance(audio, Audio) else load_audio(audio)
                    transcript = self.transcribe(audio)
            except SaygraspError as err:
                return stop("rejected", "speech", str(err))
            result.transcript = transcript
            if transcript.ok and audio.narrow_band:
                # Outside what the recogniser hears reliably: at 8 kHz Whisper reads "green" as "red" with
                # 0.8 confidence (benchmarks/safety_hunt.py), so no score tells a right reading from a wrong
                # one. Never act on it unconfirmed: say what was heard and ask.
                return self._ask_back(
                    result, "speech", f"The recording sounds like a telephone line (no sound above "
                    f"{audio.bandwidth_hz / 1000:.1f} kHz), where words are often misheard; I heard "
                    f"\u201c{transcript.text}\u201d. Please say it again with a full-band microphone (16 kHz or more)",
                    spoken=True, path=question_audio_path, heard=transcript.text, language=transcript.language)
            if transcript.status == "unclear":  # the recogniser doubts its own reading: ask to repeat, say why
                return self._ask_back(result, "speech", transcript.message or "I am not sure I heard you; please "
                                      "say it again", spoken=True, path=question_audio_path,
                                      language=transcript.detected_language or transcript.language)
            if not transcript.ok:  # no speech, a language we do not read: say so, don't parse ""
                return stop("rejected", "speech", transcript.message or f"speech not understood ({transcript.status})")
            text = transcript.text

        # Language.
        result.stage = "language"
        if audio is None:  # typed: a declared language the text is not in is refused, not overridden
            from saygrasp.language.parse import declared_language_mismatch

            mismatch = declared_language_mismatch(text or "", self.config.language)
            if mismatch:
                return stop("rejected", "language", mismatch)
        try:
            with timer.stage("language"):
                command = self.understand(text or "")
                doubted = ""  # what Whisper heard, when the command rests on the recogniser's guesses
                if audio is not None:  # a command made of the recogniser's guesses is asked back, not run
                    from saygrasp.speech.plausibility import review

                    reviewed = review(command, result.transcript, self.library)
                    if reviewed is not command:
                        doubted = result.transcript.raw_text or result.transcript.text
                    command = reviewed
        except SaygraspError as err:
            return stop("rejected", "language", str(err))
        result.command = command
        if command.status == "rejected":
            return stop("rejected", "language", command.message)
        if command.status == "ambiguous":
            return self._ask_back(result, "language", command.message, spoken=audio is not None, path=question_audio_path,
                                  heard=doubted)

        # Perception: find the instance and its pose.
        from saygrasp.perception import perceive

        with timer.stage("setup"):  # once per Pipeline: library templates, the robot's self-filter
            self.templates, self.self_filter

        try:
            with timer.stage("perception"):
                # The arm itself is in view: blank it, posed from its measured joints.
                frame = self.self_filter.filter_frame(frame, driver.joint_positions(), driver.gripper_opening())
                perception = perceive(frame, command, self.library, speaker=self.config.speaker,
                                      templates=self.templates)
        except SaygraspError as err:
            return stop("failed", "perception", str(err))
        result.perception = perception
        if perception.status == "ambiguous":
            return self._ask_back(result, "perception", perception.reason, spoken=audio is not None,
                                  path=question_audio_path, seen_colours=perception.seen_colours)
        if perception.status != "ok" or perception.pose is None:
            return stop("failed", "perception", perception.reason or "the object was not found")
        if perception.pose.fitness < self.config.min_pose_fitness:
            name = perception.pose.object_name.replace("_", " ")
            return stop("failed", "perception",
                        f"I see the {name} but cannot make out how it lies: its model explains only "
                        f"{100 * perception.pose.fitness:.0f} % of the points I see there (a grasp needs "
                        f"{100 * self.config.min_pose_fitness:.0f} %); move what lies on or against it, or "
                        "give the camera another view")

        # Grasp candidates, best first.
        from saygrasp.grasp import plan_grasps

        pose = perception.pose
        try:
            with timer.stage("grasp"):
                grasps = plan_grasps(
                    pose,
                    self.library.mesh(pose.object_name),
                    perception.scene_points_world,
                    perception.table.height,
                    self.robot.gripper,
                    strategy=self.config.grasp_strategy,
                )
        except SaygraspError as err:
            return stop("failed", "grasp", str(err))
        result.grasps = grasps

        # Motion: the first candidate that is reachable and collision-free.
        from saygrasp.robot.collision import PlanningScene
        from saygrasp.robot.planning import MotionOptions, plan_pick

        try:
            with timer.stage("motion"):
                scene = PlanningScene.from_observation(
                    self.robot.name,
                    table_height=perception.table.height,
                    scene_points_world=perception.scene_points_world,
                    target_points=perception.target.points_world,
                    target_mesh=self.library.mesh(pose.object_name),
                    T_world_target=pose.T_world_obj,
                    T_world_base=self.T_world_base,
                    # The target's convex parts, so that a finger sweeping through the object is caught.
                    target_parts=self.library.collision_meshes(pose.object_name),
                    # Where the camera was: what lies in the shadow of a seen surface is not known to be free.
                    camera_position=frame.T_world_cam[:3, 3] if self.config.shadow_obstacles else None,
                )
                plan = plan_pick(self.robot, scene, grasps.candidates, driver.joint_positions(),
                                 options=MotionOptions(total_time_limit=self.config.planning_time_s))
        except SaygraspError as err:
            return stop("failed", "motion", str(err))
        result.plan = plan

        # Place / give: find the spot and plan the way there *before* anything moves,
        # so that "no free space" or "can't reach it" leaves the arm where it is.
        place_plan = None
        if command.action in ("place", "give") and command.destination is not None:
            # A grasp must suit both the pick and the put-down: on a place failure,
            # plan the pick again from the next candidate.
            with timer.stage("place_planning"):
                failures: list[str] = []
                while place_plan is None:
                    try:
                        place_plan = self._plan_place(command.destination, perception, pose, scene, plan)
                    except SaygraspError as err:
                        failures.append(f"grasp {plan.grasp_index}: {err.problem}")
                        remaining = grasps.candidates[plan.grasp_index + 1:]
                        if not remaining or len(failures) >= 4 or "can't see" in err.problem or "no free" in err.problem:
                            return stop("failed", "motion", "; ".join(failures))
                        try:
                            offset = plan.grasp_index + 1
                            plan = plan_pick(self.robot, scene, remaining, driver.joint_positions(),
                                             options=MotionOptions(total_time_limit=self.config.planning_time_s))
                            plan = replace(plan, grasp_index=plan.grasp_index + offset)
                        except SaygraspError as err2:
                            return stop("failed", "motion", "; ".join(failures + [err2.problem]))
            result.plan = plan
        result.place_plan = place_plan

        if not self.config.execute:
            return stop("planned", "execution", "dry run: a collision-free plan is ready; nothing was sent to the arm")

        # Execution: the only step that moves the arm.
        from saygrasp.robot.execution import execute_pick, execute_place

        with timer.stage("execution"):
            outcome = execute_pick(driver, plan)
        result.outcome = outcome
        if not outcome.success:
            return stop("failed", "execution", outcome.reason)
        if place_plan is None:
            return stop("success", "done", outcome.reason or "lifted")
        with timer.stage("execution"):
            placed = execute_place(driver, place_plan)
        result.place_outcome = placed
        if not placed.success:
            return stop("failed", "execution", placed.reason)
        return stop("success", "done", placed.reason or "placed")

    def _plan_place(self, destination: Any, perception: Any, pose: Any, scene: Any, pick: Any) -> Any:
        """Where the destination is (from what perception saw), and a collision-free way to put the object there."""
        from scipy.spatial import cKDTree

        from saygrasp.core.errors import MotionError
        from saygrasp.grasp.placement import Footprint, PlaceReference, TableExtent, find_place_pose
        from saygrasp.robot.planning import plan_place

        references = []
        for phrase in (destination.reference, getattr(destination, "reference2", None)):
            if phrase is None:
                continue
            proposal = self._find_reference(perception, phrase)
            if proposal is None:
                raise MotionError(f"I can't see the {phrase.head} to put it {destination.kind.replace('_', ' ')}",
                                  "make sure the destination object is in the camera's view")
            references.append(PlaceReference.from_points(phrase.head, proposal.points_world))
        # The held object's own points would make its old spot look taken.
        points = np.asarray(perception.scene_points_world, dtype=float).reshape(-1, 3)
        target_points = perception.target.points_world
        if len(points) and len(target_points):
            far = cKDTree(target_points).query(points, distance_upper_bound=0.015)[0] == np.inf
            points = points[far]
        mesh = self.library.mesh(pose.object_name)
        footprint, table = Footprint.from_mesh(mesh, pose.R), TableExtent.from_plane(perception.table)
        # "In front of me" wants the far edge of the reach; if the wrist cannot get there with
        # this grasp, look for the spot a little nearer the robot before giving up.
        for far in (0.78, 0.70, 0.62):
            T_place = find_place_pose(destination, footprint, points, table, references, self.config.speaker,
                                      reach=(0.30, far))
            try:
                return plan_place(self.robot, scene, pick, pose.T_world_obj, T_place)
            except MotionError as err:
                if "out of reach" not in err.problem or far == 0.62:
                    raise
        raise AssertionError("unreachable")  # the loop returns or raises

    @staticmethod
    def _find_reference(perception: Any, phrase: Any) -> Any:
        """The observed proposal (not the target) that best looks like one of ``phrase``'s objects."""
        wanted = set(phrase.object_names)
        best, best_p = None, 0.0
        for verdict in perception.verdicts:
            if verdict.proposal_index == perception.target_index or verdict.best_object not in wanted:
                continue
            if verdict.best_object_probability > best_p:
                best, best_p = perception.proposals[verdict.proposal_index], verdict.best_object_probability
        return best

    def _ask_back(self, result: PipelineResult, stage: Stage, question: str, spoken: bool,
                  path: Path | None, seen_colours: tuple[str, ...] = (), heard: str = "",
                  language: str = "") -> PipelineResult:
        """Do not guess: say what is unclear, and (if the user spoke) say it aloud too, in their language."""
        from saygrasp.app.questions import ask_back_question

        result.status, result.stage, result.reason = "ambiguous", stage, question
        question = ask_back_question(result.command, stage, question, seen_colours, heard, language)
        result.question = question
        if spoken and self.config.speak_questions and path is not None:
            from saygrasp.speech.tts import speak

            try:
                result.question_audio = speak(question, path)
            except SaygraspError as err:  # no espeak-ng: the text question still stands
                log.warning("could not speak the question: %s", err)
        return result
