"""The whole chain: speech -> text -> Command -> perception -> pose -> grasp -> motion -> outcome.

This module is the one place that knows every stage. ``Pipeline.run`` walks one command through named steps
(listen, understand, perceive, grasp, plan the motion, execute); each step is timed, and each step's failure
becomes a ``PipelineResult`` with a ``status``, the ``stage`` that stopped and a ``reason``, instead of an
exception. Nothing here reads the simulator's ground truth: the pipeline sees one RGB-D frame, the object
library, the robot's model and a driver.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from weakref import WeakKeyDictionary

import numpy as np
import trimesh
from numpy.typing import NDArray

from saygrasp.app.config import PipelineConfig
from saygrasp.app.grasp_trials import physics_ranked
from saygrasp.app.heard import heard_problem
from saygrasp.app.interpret import check_spoken_turn, checkable
from saygrasp.app.motion_scene import observed_scene, target_edge
from saygrasp.app.place import plan_pick_and_place, plan_put_down
from saygrasp.app.plausibility import review
from saygrasp.app.questions import ask_back_question
from saygrasp.app.results import PipelineResult, Stage
from saygrasp.app.retry import posed_untried
from saygrasp.app.turn import AudioInput, Timer, Turn
from saygrasp.arms.models import RobotModel
from saygrasp.core.camera import RGBDFrame
from saygrasp.core.command import Command
from saygrasp.core.errors import SaygraspError
from saygrasp.core.pose import ObjectPose
from saygrasp.core.table_edge import TableEdge
from saygrasp.grasp.blockers import LiesFlat
from saygrasp.grasp.plan import plan_grasps
from saygrasp.grasp.planner_boxes import PlannerBoxes
from saygrasp.grasp.tried import FailedGrasp, without_failed
from saygrasp.language.parse import declared_language_mismatch, parse
from saygrasp.language.parse import prepare as prepare_language
from saygrasp.objects.library import ObjectLibrary
from saygrasp.perception.look import SceneLook, look
from saygrasp.perception.pipeline import perceive
from saygrasp.perception.result import PerceptionResult
from saygrasp.perception.templates import TemplateBank
from saygrasp.robot.collision import PlanningScene
from saygrasp.robot.driver import RobotDriver
from saygrasp.robot.execution import execute_pick, execute_place
from saygrasp.robot.planning import MotionOptions, plan_pick
from saygrasp.robot.self_filter import RobotSelfFilter
from saygrasp.speech.audio import Audio, load_audio
from saygrasp.speech.recognizer import Recognizer
from saygrasp.speech.transcript import Transcript
from saygrasp.speech.tts import speak
from saygrasp.speech.vocabulary import vocabulary_prompt, vocabulary_prompts

log = logging.getLogger(__name__)

class Pipeline:
    """Runs commands against one robot. Models load lazily, once per ``Pipeline``.

    ``library`` is the object library; ``robot`` the ``RobotModel`` of the arm that the run's driver moves.
    The pipeline never touches a simulator: a camera frame comes in, joint commands go out through the driver."""

    def __init__(self, library: ObjectLibrary, robot: RobotModel, config: PipelineConfig | None = None,
                 T_world_base: NDArray[np.float64] | None = None) -> None:
        self.library = library
        self.robot = robot
        self.config = config or PipelineConfig()
        # Where the arm is mounted: calibration the user gives, not something we observe.
        self.T_world_base = np.eye(4) if T_world_base is None else np.asarray(T_world_base, dtype=float)
        self._recognizer: Recognizer | None = None
        self._prepared_for: ObjectLibrary | None = None  # the library the recogniser's corrector was built for
        self._templates: WeakKeyDictionary[ObjectLibrary, TemplateBank] = WeakKeyDictionary()  # a scene's may lack some
        self._self_filter: RobotSelfFilter | None = None

    # -- models, loaded once ---------------------------------------------------

    @property
    def self_filter(self) -> RobotSelfFilter:
        """The arm's own model, for taking its pixels out of the camera view."""
        if self._self_filter is None or self._self_filter.robot.name != self.robot.name:
            self._self_filter = RobotSelfFilter(self.robot.name, self.T_world_base)
        return self._self_filter

    @property
    def templates(self) -> TemplateBank:
        """Per-object views and shape features of ``library``, built once per library object (weakly held)."""
        if self.library not in self._templates:
            self._templates[self.library] = TemplateBank.from_library(self.library)
        return self._templates[self.library]

    @property
    def recognizer(self) -> Recognizer:
        if self._recognizer is None:
            c = self.config
            self._recognizer = Recognizer(model=c.whisper_model, window_seconds=c.speech_window_s, read_command=parse)
        return self._recognizer

    def _prepare_recognizer(self) -> None:
        """Build the library's correction vocabulary once, not inside the first command's timing."""
        if self._prepared_for is not self.library:
            self.recognizer.prepare(self.library)
            self._prepared_for = self.library

    def preload(self, speech: bool, language: bool = False) -> float:
        """Load now (seconds taken) what a command needs: Whisper (``speech``), the parser's models
        (``language``), the templates and self-filter; a bad model fails before anything moves."""
        start = time.perf_counter()
        if speech:
            self.recognizer.model
            self._prepare_recognizer()
        if language:
            prepare_language(self.library)
        self.templates, self.self_filter
        return time.perf_counter() - start

    # -- single stages, for callers that want one ------------------------------

    def transcribe(self, audio: AudioInput) -> Transcript:
        """Recognise a recording: a path, or an ``Audio`` that the caller loaded (and so checked) already."""
        audio = audio if isinstance(audio, Audio) else load_audio(audio)
        language = self.config.language
        # Unknown language: one prompt per language; the recogniser uses the detected one's.
        prompt = vocabulary_prompt(self.library, language) if language else vocabulary_prompts(self.library)
        # The library also corrects the transcript against the command vocabulary (known language too).
        return self.recognizer.transcribe(audio, prompt=prompt, language=language, library=self.library)

    def understand(self, text: str) -> Command:
        return parse(text, self.library, language=self.config.language)

    def run(
        self,
        frame: RGBDFrame,
        driver: RobotDriver,
        text: str | None = None,
        audio: AudioInput | None = None,
        question_audio_path: Path | None = None,
        command: Command | None = None,
        progress: Callable[[str, PipelineResult], None] | None = None,
        confirm: Callable[[PipelineResult], str] | None = None,
        scene: SceneLook | Callable[[], SceneLook] | None = None,
        failed_grasps: Sequence[FailedGrasp] = (),
    ) -> PipelineResult:
        """Say (``text``) or speak (``audio``) one command; see, grasp, report.

        ``progress(stage, result)`` is called as each stage starts (speech, language, perception, grasp,
        motion, execution) with the result so far (e.g. the perception by "grasp", the plan by
        "execution"), for front ends that show where a command is. ``confirm(result)``, called once
        the plan is ready, returns why it needs a yes before moving ("" = go on): the run then ends
        "planned" with that reason, and ``execute(result, driver)`` runs it after the yes.

        ``command``: with ``text``, the Command to act on instead of parsing ``text`` again (a session's
        dialogue builds it from a question and its answer; ``text`` is what was said).

        ``scene``: ``look`` of this ``frame`` made ahead (or a callable waiting for it) to decide on.
        ``failed_grasps``: grasps that failed on this object; not tried again (``grasp.tried``).

        Every failure comes back as a result with ``stage`` and ``reason``; the arm moves only once a
        reachable, collision-free grasp plan exists."""
        if (text is None) == (audio is None):
            raise ValueError("give exactly one of text or audio")
        timer = Timer()
        if command is not None and text is None:
            raise ValueError("a given command needs the text it came from")
        turn = Turn(frame, driver, text, audio, question_audio_path,
                     PipelineResult(status="error", stage="speech", timings=timer.timings), timer, command=command,
                    confirm=confirm, scene=scene, failed_grasps=tuple(failed_grasps))
        steps = (("speech", self._listen), ("language", self._understand), ("perception", self._perceive),
                 ("grasp", self._grasp), ("motion", self._plan_motion), ("execution", self._execute))
        for name, step in steps:
            if progress is not None and (name != "speech" or audio is not None):
                progress(name, turn.result)
            stopped = step(turn)
            if stopped is not None:
                return stopped
        raise AssertionError("unreachable")  # _execute always ends the turn

    def _listen(self, turn: Turn) -> PipelineResult | None:
        """Speech: the recording to a transcript we believe, or a question / refusal."""
        if turn.audio is None:
            return None
        result, timer = turn.result, turn.timer
        try:
            with timer.stage("setup"):  # once per Pipeline: load (and verify) the Whisper model
                self.recognizer.model
                self._prepare_recognizer()
            with timer.stage("speech"):
                audio = turn.audio if isinstance(turn.audio, Audio) else load_audio(turn.audio)
                transcript = self.transcribe(audio)
        except SaygraspError as err:
            return turn.stop("rejected", "speech", str(err))
        result.transcript = transcript
        problem = heard_problem(transcript, audio)
        if problem is not None:
            return (self._ask_back(turn, "speech", problem.message, heard=problem.heard, language=problem.language)
                    if problem.ask else turn.stop("rejected", "speech", problem.message))
        turn.text = transcript.text
        return None

    def _understand(self, turn: Turn) -> PipelineResult | None:
        """Language: the text to a Command we may act on, or a question / refusal."""
        result = turn.result
        result.stage = "language"
        text = turn.text or ""
        if not turn.spoken:  # typed: a declared language the text is not in is refused, not overridden
            mismatch = declared_language_mismatch(text, self.config.language)
            if mismatch:
                return turn.stop("rejected", "language", mismatch)
        try:
            with turn.timer.stage("language"):
                command = turn.command or self._heard_command(turn, text) or self.understand(text)
                if result.transcript is not None:  # a command made of the recogniser's guesses is asked back, not run
                    reviewed = review(command, result.transcript, self.library)
                    if reviewed is not command:
                        turn.doubted = result.transcript.raw_text or result.transcript.text
                    command = reviewed
        except SaygraspError as err:
            return turn.stop("rejected", "language", str(err))
        result.command = command
        if result.transcript is not None and turn.command is None and self.config.scene_check and checkable(command):
            # Spoken: checked against the table, even naming an object the library lacks (app/interpret.py).
            with turn.timer.stage("language"):
                checked = check_spoken_turn(turn, result.transcript, command, self.look, self.understand)
            if checked.outcome == "ask":
                return self._ask_back(turn, "language", checked.question, heard=result.transcript.text)
            turn.text, result.command = checked.text, checked.command
            command = checked.command
        if command.status == "rejected":
            return turn.stop("rejected", "language", command.message)
        if command.status == "ambiguous":
            return self._ask_back(turn, "language", command.message, heard=turn.doubted)
        return None

    def _heard_command(self, turn: Turn, text: str) -> Command | None:
        """The Command the recogniser already parsed ``text`` to, judging its readings, so the spoken text
        is parsed once: only when it read with our parser and library (the parser decides the language
        by the script, so the forced or detected language does not change the parse)."""
        transcript = turn.result.transcript
        if (transcript is None or transcript.command is None or transcript.text != text
                or self.recognizer.read_command is not parse or self._prepared_for is not self.library):
            return None
        return transcript.command

    def look(self, frame: RGBDFrame, joints: NDArray[np.float64], opening: float | None, colours: str = "seen",
             known_edges: tuple[TableEdge, ...] = ()) -> SceneLook:
        """Perception's command-free part (``perception.look``) on ``frame``, the arm blanked out as it stood
        then; safe on another thread while this one only listens. ``known_edges``: seen in earlier views."""
        return look(self.self_filter.filter_frame(frame, joints, opening), self.library, templates=self.templates,
                    colours=colours, known_edges=known_edges)

    def _perceive(self, turn: Turn) -> PipelineResult | None:
        """Perception: the instance the command means and its pose, good enough to grasp."""
        result, timer = turn.result, turn.timer
        assert result.command is not None and turn.frame is not None
        with timer.stage("setup"):  # once per Pipeline: library templates, the robot's self-filter
            self.templates, self.self_filter
        try:
            with timer.stage("perception"):
                scene = turn.look()
                if scene is None:
                    # The arm itself is in view: blank it, posed from its measured joints.
                    scene = self.look(turn.frame, turn.driver.joint_positions(), turn.driver.gripper_opening(),
                                      colours="none")
                perception = perceive(scene.frame, result.command, self.library, speaker=self.config.speaker,
                                      templates=self.templates, scene=scene)
        except SaygraspError as err:
            return turn.stop("failed", "perception", str(err))
        result.perception = perception
        if perception.status == "ambiguous":
            return self._ask_back(turn, "perception", perception.reason, seen_colours=perception.seen_colours)
        if perception.status != "ok" or perception.pose is None:
            return turn.stop("failed", "perception", perception.reason or "the object was not found")
        if perception.pose.fitness < self.config.min_pose_fitness:
            name = perception.pose.object_name.replace("_", " ")
            return turn.stop("failed", "perception",
                             f"I see the {name} but cannot make out how it lies: its model explains only "
                             f"{100 * perception.pose.fitness:.0f} % of the points I see there (a grasp needs "
                             f"{100 * self.config.min_pose_fitness:.0f} %); move what lies on or against it, or "
                             "give the camera another view")
        return None

    def _grasp(self, turn: Turn) -> PipelineResult | None:
        """Grasp candidates for the posed object, best first."""
        perception = turn.result.perception = posed_untried(turn.result.perception, turn.failed_grasps)
        assert perception is not None and perception.pose is not None and perception.table is not None
        pose = perception.pose
        try:
            with turn.timer.stage("grasp"):
                # The planner's obstacles first: the grasp stage offers only grasps whose hand clears them.
                assert turn.frame is not None
                turn.motion_scene = self.planning_scene(perception, turn.frame, turn.driver)
                boxes = PlannerBoxes.of(turn.motion_scene.obstacle_boxes(), MotionOptions().contact_clearance)
                grasps = without_failed(plan_grasps(
                    pose, self.library.shape_of(pose), perception.scene_points_world, perception.table.height,
                    self.robot.gripper, strategy=self.config.grasp_strategy, planner_boxes=boxes,
                    parts=self._contact_parts(pose), table_edge=target_edge(perception)),
                    pose.T_world_obj, turn.failed_grasps, pose.box.center)
                turn.result.grasps = physics_ranked(grasps, perception, self.library, self.robot.name, self.config)
        except SaygraspError as err:
            # For app.clear_way: the grasps a neighbour blocks (HemmedIn), whether the target lies flat (LiesFlat).
            turn.result.blocked, turn.result.lies_flat = getattr(err, "blocked", None), isinstance(err, LiesFlat)
            return turn.stop("failed", "grasp", str(err))
        return None

    def _contact_parts(self, pose: ObjectPose) -> list[trimesh.Trimesh] | None:
        """The convex parts a library object's contacts are judged on (None: its visual mesh)."""
        return self.library.parts_of(pose) if self.config.contact_on_parts and pose.observed_mesh is None else None

    def _plan_motion(self, turn: Turn) -> PipelineResult | None:
        """Motion: the first candidate that is reachable and collision-free, and for place / give the
        way to the spot too, all planned before anything moves."""
        result, timer = turn.result, turn.timer
        perception, grasps, command = result.perception, result.grasps, result.command
        assert perception is not None and perception.pose is not None and perception.table is not None
        assert perception.target is not None and grasps is not None and command is not None
        assert turn.frame is not None
        options = MotionOptions(total_time_limit=self.config.planning_time_s)
        try:
            with timer.stage("motion"):
                scene = turn.motion_scene or self.planning_scene(perception, turn.frame, turn.driver)
                # With the finger gap now, the transit is checked for opening the fingers on the way.
                result.plan = plan_pick(self.robot, scene, grasps.candidates, turn.driver.joint_positions(),
                                        options=options, start_gap=turn.driver.gripper_opening())
        except SaygraspError as err:
            return turn.stop("failed", "motion", str(err))
        destination = command.destination
        if command.action in ("place", "give") and destination is not None:
            # A grasp must suit the pick and the put-down: on a place failure, the next candidate (app.place).
            with timer.stage("place_planning"):
                try:
                    result.plan, result.place_plan = plan_pick_and_place(
                        result.plan, grasps.candidates,
                        replan_pick=lambda remaining: plan_pick(self.robot, scene, remaining,
                                                                turn.driver.joint_positions(), options=options,
                                                                start_gap=turn.driver.gripper_opening()),
                        place=lambda pick: plan_put_down(self.robot, scene, self.library, self.config.speaker,
                                                         destination, perception, pick))
                except SaygraspError as err:
                    return turn.stop("failed", "motion", err.problem)
        if not self.config.execute:
            return turn.stop("planned", "execution", "dry run: a collision-free plan is ready; nothing was sent to the arm")
        doubt = turn.confirm(result) if turn.confirm is not None else ""
        if doubt:
            return turn.stop("planned", "execution", doubt)
        return None

    def planning_scene(self, perception: PerceptionResult, frame: RGBDFrame, driver: RobotDriver) -> PlanningScene:
        """The motion planner's obstacles from one view (``app.motion_scene``)."""
        return observed_scene(self.robot.name, self.library, perception, frame, self.T_world_base,
                              self.config.shadow_obstacles, self.self_filter.space_at(driver), target_edge(perception))

    def execute(self, result: PipelineResult, driver: RobotDriver) -> PipelineResult:
        """Run a plan that a ``confirm``-ed run left "planned", after the yes. The arm must still be
        where the plan starts: one that moved since (or was moved by hand) is refused, not jumped."""
        assert result.status == "planned" and result.plan is not None
        if float(np.max(np.abs(driver.joint_positions() - result.plan.transit.start))) > 0.01:
            result.status, result.stage = "failed", "execution"
            result.reason = "the arm has moved since the plan was made; say the command again"
            return result
        timer = Timer()
        timer.timings.update(result.timings)
        result.timings = timer.timings
        return self._execute(Turn(None, driver, result.command.text if result.command else "", None,
                                  None, result, timer))

    def _execute(self, turn: Turn) -> PipelineResult:
        """Execution: the only step that moves the arm."""
        result = turn.result
        assert result.plan is not None
        with turn.timer.stage("execution"):
            result.outcome = execute_pick(turn.driver, result.plan)
        if not result.outcome.success:
            return turn.stop("failed", "execution", result.outcome.reason)
        if result.place_plan is None:
            return turn.stop("success", "done", result.outcome.reason or "lifted")
        with turn.timer.stage("execution"):
            result.place_outcome = execute_place(turn.driver, result.place_plan)
        if not result.place_outcome.success:
            return turn.stop("failed", "execution", result.place_outcome.reason)
        return turn.stop("success", "done", result.place_outcome.reason or "placed")

    def _ask_back(self, turn: Turn, stage: Stage, question: str, seen_colours: tuple[str, ...] = (),
                  heard: str = "", language: str = "") -> PipelineResult:
        """Do not guess: say what is unclear, and (if the user spoke) say it aloud too, in their language."""
        result = turn.result
        result.status, result.stage, result.reason = "ambiguous", stage, question
        question = ask_back_question(result.command, stage, question, seen_colours, heard, language)
        result.question = question
        if turn.spoken and self.config.speak_questions and turn.question_path is not None:
            try:
                result.question_audio = speak(question, turn.question_path)
            except SaygraspError as err:  # no espeak-ng: the text question still stands
                log.warning("could not speak the question: %s", err)
        return result
