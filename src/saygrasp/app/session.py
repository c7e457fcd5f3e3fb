"""A live session: one simulated world, models loaded once, one utterance per turn.

``Session(scene, library, robot).turn(utterance)`` renders the camera from the world as it is now
(what was picked is still in the gripper, what was placed stays placed), reads the utterance against
the conversation so far, runs the pipeline, and returns a ``TurnResult``. The conversation:
- a question asked back is answered by the next utterance (``app.dialogue``: "the left one", "no,
  the other one", "cancel");
- a plan made on an uncertain decision waits for "yes" (``app.confirm``); anything else drops it;
- a follow-up leans on the last command (``app.followup``: "now the banana", "the one next to it");
- "put it ..." sets down what the hand holds (``app.session_put``).
``stop()`` (any thread) halts the arm; the turn ends "stopped" and the session goes on. The session
does no I/O (front ends print; ``on_event`` streams a turn's progress, ``app.session_events``), and it
never reads the simulator's ground truth: each turn sees one fresh RGB-D frame, like a real robot.
"""

from __future__ import annotations

import logging
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from saygrasp.app.cells import FrameCell, SimCell
from saygrasp.app.config import PipelineConfig
from saygrasp.app.confirm import CONFIRM_MARGIN, doubt, what_it_will_do
from saygrasp.app.dialogue import NO_WORDS, YES_WORDS, Candidate, Dialogue, is_cancel, normalise
from saygrasp.app.followup import Recent, follow_up, name_it, said_name, says_it
from saygrasp.app.heard import heard_problem
from saygrasp.app.clear_way import run_clearing
from saygrasp.app.interpret import SceneCheck, check_on_look, checkable
from saygrasp.app.hear_ahead import HearAhead
from saygrasp.app.look_ahead import LookAhead
from saygrasp.app.pipeline import Pipeline
from saygrasp.app.results import PipelineResult
from saygrasp.app.session_events import EventHandler, TurnEvents
from saygrasp.app.session_put import Held, put_down
from saygrasp.app.sim_run import SceneInput
from saygrasp.app.turn_result import TurnResult, TurnStatus
from saygrasp.core.camera import RGBDFrame
from saygrasp.core.command import Command
from saygrasp.core.errors import SaygraspError
from saygrasp.language.parse import parse
from saygrasp.objects.library import ObjectLibrary
from saygrasp.perception.result import PerceptionResult
from saygrasp.speech.audio import SAMPLE_RATE, Audio, load_audio
from saygrasp.app.plausibility import review
from saygrasp.speech.transcript import Transcript

log = logging.getLogger(__name__)

class Session:
    """One world and one pipeline for many turns. ``robot`` overrides the scene's arm; ``pace`` plays
    the simulated motion at that many simulated seconds per wall second (1.0 = real time, to watch)."""

    def __init__(self, scene: SceneInput | None = None, library: ObjectLibrary | None = None,
                 robot: str | None = None, camera: str | None = None, config: PipelineConfig | None = None,
                 pace: float | None = None, confirm_uncertain: bool = True, frame: str | Path | None = None,
                 host: str | None = None, look_while_listening: bool = True) -> None:
        """A simulated ``scene``, or a real camera's ``frame`` folder and the arm at ``host`` (no host:
        a dry run that plans every command and moves nothing; ``app.cells``). ``look_while_listening``:
        a recording's turn begins perceiving the table while the words are recognised (off: one after
        the other, as benchmarks/bench_listen_look.py compares). ``library`` builds the world; the session's
        ``library``, the pipeline's, lacks the scene's ``library: false`` objects (docs/scene_format.md)."""
        if (scene is None) == (frame is None):
            raise ValueError("give exactly one of scene or frame")
        if host is not None and frame is None:
            raise SaygraspError("--host drives a real arm, which sees through a real camera", "give --frame DIR too")
        library = library or ObjectLibrary.builtin()
        self.events = TurnEvents(self._frame_for_view, library, pace)
        self.cell: SimCell | FrameCell = (SimCell(scene, library, robot, camera, monitor=self.events.monitor)
                                          if scene is not None else FrameCell(frame, robot, host))
        self.library = self.cell.pipeline_library if isinstance(self.cell, SimCell) else library
        self.events.library = self.library
        self.world = self.cell.world if isinstance(self.cell, SimCell) else None  # for tests and views only
        config = config or PipelineConfig()
        if not self.cell.executes:
            config = replace(config, execute=False)  # a dry run: every command ends "planned"
        self.pipeline = Pipeline(self.library, self.cell.robot, config, T_world_base=self.cell.T_world_base)
        self.driver = self.cell.driver
        self.dialogue = Dialogue(self.pipeline.config.speaker)
        self.confirm_uncertain = confirm_uncertain
        self.confirm_margin = CONFIRM_MARGIN  # perception's lead over its runner-up below which it asks first
        self.held: Held | None = None
        self.recent: Recent | None = None  # the last command acted on, for follow-ups
        self.planned: PipelineResult | None = None  # a plan waiting for "yes"
        self.looking = LookAhead()  # perception begun while the person speaks (listening())
        self.hearing = HearAhead()  # recognition begun at the speaker's first pause (paused())
        self.look_while_listening = look_while_listening
        self.turns = 0

    def _frame_for_view(self) -> RGBDFrame:
        return self.cell.frame()

    def preload(self, speech: bool = False) -> float:
        """Load the models now (seconds taken), so the first turn is as quick as the others and a
        later one never loads a model (memory stays flat over a session: benchmarks/bench_session.py)."""
        return self.pipeline.preload(speech=speech, language=True)

    def close(self) -> None:
        self.hearing.close()
        self.looking.close()
        self.cell.close()

    def listening(self) -> None:
        """The person began to speak: take the frame and begin perceiving the table now, for the next
        turn to decide on (app/look_ahead.py). Call from the session's thread (it renders)."""
        try:
            frame = self.cell.frame()
        except SaygraspError as err:  # the turn takes the frame itself and says what is wrong
            log.info("no frame to look at ahead: %s", err)
            return
        joints, opening = self.driver.joint_positions(), self.driver.gripper_opening()
        self.looking.start(frame, lambda f: self.pipeline.look(f, joints, opening))

    def paused(self, samples: NDArray[np.float32]) -> None:
        """The speaker paused (``speech.microphone.record(on_pause=...)``, the capture so far): begin
        recognising it now; the turn takes it if the capture ends with no more speech (app/hear_ahead.py)."""
        try:
            audio = load_audio(samples, SAMPLE_RATE)
        except SaygraspError:  # too short or silent so far: the whole capture is checked and recognised later
            return
        self.hearing.start(audio, self.pipeline.transcribe)

    def stop(self) -> None:
        """Halt the arm where it is (safe from any thread: "stop" typed or Ctrl-C while a turn runs)."""
        self.driver.stop()

    def render_view(self) -> dict:
        """The camera's view of the world now: {"rgb", "depth"} (call from the session's thread)."""
        frame = self.cell.frame()
        return {"rgb": frame.rgb, "depth": np.nan_to_num(frame.depth, nan=0.0).astype(np.float32)}

    # -- one turn --------------------------------------------------------------

    def resume(self) -> None:
        """Accept motion again (any thread). A front end calls it when it takes an utterance, then
        ``turn(..., resume=False)``: a stop pressed before the turn begins holds for it."""
        self.driver.resume()

    def turn(self, utterance: str | Path | Audio, on_event: EventHandler | None = None,
             resume: bool = True) -> TurnResult:
        """One utterance: typed text, a recording's path, or captured audio (``speech.microphone``).
        ``resume``: accept motion again first (a stop ends the turn it came in, not the session)."""
        self.turns += 1
        if resume:
            self.driver.resume()
        self.events.on_event = on_event
        start = time.perf_counter()
        timings: dict[str, float] = {}
        try:
            self.events.emit("turn_start", turn=self.turns,
                             utterance="<microphone>" if isinstance(utterance, Audio) else str(utterance))
            self.events.view(self.cell.clock())
            transcript = None
            if isinstance(utterance, (Path, Audio)):
                if self.look_while_listening and not self.looking.begun and self.planned is None and self.held is None:
                    self.listening()  # a pick may follow: look while the words are recognised
                heard, transcript, refusal = self._listen(utterance, timings)
                result = refusal if refusal is not None else self._turn_text(heard, timings, transcript)
            else:
                result = self._turn_text(utterance.strip(), timings)
            result.holding = self.held.object_name if self.held is not None else None
            result.timings = {**timings, **result.timings, "turn": time.perf_counter() - start}
            if result.status in ("success", "failed", "stopped"):
                self.events.view(self.cell.clock())  # the table after the motion
            self.events.emit("done", result=result)
            return result
        finally:
            self.looking.forget()  # the next turn sees the world as this one left it
            self.hearing.forget()  # a guess this turn did not take belongs to no later capture
            self.events.on_event = None

    def _listen(self, path: Path | Audio, timings: dict[str, float]) -> tuple[str, Transcript | None, TurnResult | None]:
        """A recording to the text of one turn, with the pipeline's checks on what was heard."""
        self.events.emit("stage", stage="speech")
        t0 = time.perf_counter()
        try:
            audio = path if isinstance(path, Audio) else load_audio(path)  # a corrupt file is refused before the model loads
            ahead = self.hearing.take(audio) if isinstance(path, Audio) else None
            transcript = ahead if ahead is not None else self.pipeline.transcribe(audio)
        except SaygraspError as err:
            return "", None, self._done("", "refused", reason=str(err))
        finally:
            timings["speech"] = time.perf_counter() - t0
        heard = transcript.text
        self.events.emit("heard", text=heard)
        problem = heard_problem(transcript, audio)  # as Pipeline._listen: never act on a doubted reading
        if problem is not None:
            return heard, None, (self._done(heard, "asked", question=problem.message) if problem.ask
                                 else self._done(heard, "refused", reason=problem.message))
        return heard, transcript, None

    def _turn_text(self, text: str, timings: dict[str, float], transcript: Transcript | None = None) -> TurnResult:
        if is_cancel(text):
            self.dialogue.clear()
            self.planned = None
            return self._done(text, "refused", reason="cancelled; nothing moved")
        if self.planned is not None:
            planned, self.planned = self.planned, None  # anything but a yes drops the plan
            words = normalise(text)
            if words in YES_WORDS:
                return self._run_planned(text, planned)
            if words in NO_WORDS:
                return self._done(text, "refused", reason="not confirmed; nothing moved")
        if says_it(text) and self.held is not None and self.dialogue.pending is None:
            return self._put_down(text, timings)
        t0 = time.perf_counter()
        try:
            if says_it(text) and self.recent is not None and self.recent.object_name and self.dialogue.pending is None:
                text_read = name_it(text, self.recent.object_name, self.library)
            else:
                text_read = text
            parsed = parse(text_read, self.library, language=self.pipeline.config.language)
        except SaygraspError as err:
            return self._done(text, "refused", reason=str(err))
        if transcript is not None and parsed.status != "rejected":
            reviewed = review(parsed, transcript, self.library)
            if reviewed is not parsed:  # made of the recogniser's guesses: asked back, not run (nor an answer)
                timings["language"] = time.perf_counter() - t0
                return self._done(text, "asked", command=reviewed, question=reviewed.message)
        if transcript is not None and checkable(parsed) and self.dialogue.pending is None and self.pipeline.config.scene_check:
            t_check = time.perf_counter()
            checked = self._check_in_scene(transcript, parsed)  # waits for the look: timed apart
            timings["scene_check"] = time.perf_counter() - t_check
            if checked.outcome == "ask":
                timings["language"] = time.perf_counter() - t0
                return self._done(text, "asked", command=parsed, question=checked.question)
            if checked.outcome == "adopted":  # a sound-alike reading the table grounds: what was said
                self.events.emit("heard", text=checked.text)
                text, parsed = checked.text, checked.command
        reading = self.dialogue.read(text, parsed)
        timings["language"] = time.perf_counter() - t0
        if reading.kind == "cancel":
            self.dialogue.clear()
            return self._done(text, "refused", reason="cancelled; nothing moved")
        if reading.kind == "unclear":
            return self._done(text, "asked", question=reading.message)
        command = reading.command
        assert command is not None
        if not reading.answer:
            self.dialogue.clear()
            command = follow_up(command, self.recent)
        self.events.emit("command", command=command.to_dict())
        if command.status == "rejected":  # "I don't know 'teapot'": said before anything else
            return self._done(text, "refused", command=command, reason=command.message)
        if self.held is not None:
            name = said_name(self.held.object_name)
            return self._done(text, "refused", command=command,
                              reason=f"I am holding the {name}; say where to put it first (e.g. 'put it in "
                                     "front of me')")
        ahead = self.looking.take()  # begun while the command was said, on the frame of that moment
        try:
            frame = ahead.frame if ahead is not None else self.cell.frame()
        except SaygraspError as err:  # a frame folder rewritten badly, the arm moved since it was taken
            return self._done(text, "failed", command=command, reason=str(err))
        confirm = (lambda r: doubt(r, transcript, self.confirm_margin)) if self.confirm_uncertain else None
        # Objects in the way may be set aside first (app.clear_way), said before the arm moves: a "say" event.
        # Only where the camera gives a fresh view after each move (a frame folder does not).
        look = self.cell.frame if isinstance(self.cell, SimCell) else None
        result = run_clearing(self.pipeline, frame, self.driver, look=look, text=text, command=command,
                              progress=self.events.progress, confirm=confirm,
                              announce=lambda message: self.events.emit("say", text=message),
                              scene=ahead.wait if ahead is not None else None)
        if result.status == "planned" and confirm is not None and self.pipeline.config.execute:
            self.planned = result
            question = f"{what_it_will_do(result, self.pipeline.config.speaker)}: {result.reason}. Shall I? (yes / no)"
            return self._done(text, "asked", command=command, question=question, reason=result.reason,
                              target=_target(result.perception), timings=result.timings)
        return self._from_pipeline(text, result)

    def _check_in_scene(self, transcript: Transcript, command: Command) -> SceneCheck:
        """The spoken command against the table (app/interpret.py), on the look begun while it was said."""
        if not self.looking.begun:
            self.listening()
        ahead = self.looking.peek()
        return check_on_look(transcript, command, ahead.wait if ahead is not None else None,
                             lambda t: parse(t, self.library, language=self.pipeline.config.language))

    def _run_planned(self, text: str, planned: PipelineResult) -> TurnResult:
        """The yes to a confirmation: run the plan it was about (the arm has not moved since)."""
        self.events.emit("stage", stage="execution")
        self.events.motion_starts()
        return self._from_pipeline(text, self.pipeline.execute(planned, self.driver))

    def _from_pipeline(self, text: str, result: PipelineResult) -> TurnResult:
        command = result.command
        perception = result.perception
        if result.status == "ambiguous":
            self.events.seen(result, None)  # the page shows what the question is about
            candidates = _candidates(perception)
            if command is not None:
                self.dialogue.ask(self.dialogue.pending.command if (self.dialogue.pending and command.status != "ok")
                                  else command, result.question, candidates,
                                  perception.seen_colours if perception is not None else ())
            return self._done(text, "asked", command=command, question=result.question, reason=result.reason,
                              timings=result.timings,
                              candidates=[{"proposal": c.proposal, "position": np.round(c.position, 4).tolist()}
                                          for c in candidates])
        self.dialogue.clear()
        target = _target(perception)
        grasp = None
        if result.plan is not None:
            g = result.plan.grasp
            grasp = {"kind": g.kind, "position": np.round(g.T_world_tcp[:3, 3], 4).tolist(),
                     "opening_m": round(float(g.opening), 4), "object_width_m": round(float(g.object_width), 4),
                     "score": round(float(g.score), 4), "placed": result.place_outcome is not None
                     and result.place_outcome.success}
        outcomes = [o for o in (result.outcome, result.place_outcome) if o is not None]
        stopped = any(o.stopped for o in outcomes)
        if command is not None and outcomes:
            self.recent = Recent(command, perception.target_object if perception is not None else None)
        if stopped:
            status: TurnStatus = "stopped"
        elif result.status in ("success", "planned"):
            status = "success"
        elif result.status == "rejected" or (perception is not None and perception.status == "not_found"):
            status = "refused"  # not understood, or not in view: nothing moved
        else:
            status = "failed"
        picked = result.outcome is not None and (result.outcome.success or result.outcome.stopped)
        placed = result.place_outcome is not None and result.place_outcome.success
        if picked and not placed and self._holds_something() and perception is not None and perception.pose:
            # lifted (and not set down yet, or the put-down failed or was stopped): it is in the hand
            pose = perception.pose
            assert result.plan is not None
            self.held = Held(pose.object_name, result.plan, pose.T_world_obj.copy(), pose.R.copy(), pose.observed_mesh)
        return self._done(text, status, command=command, reason=result.reason, target=target, grasp=grasp,
                          timings=result.timings, actions=[a.to_dict() for a in result.actions])

    def _holds_something(self) -> bool:
        """The fingers say so: stopped short of closed, and (where sensed) touching something."""
        return self.driver.gripper_opening() > 0.004 and self.driver.in_contact() is not False

    def _done(self, heard: str, status: TurnStatus, command: Command | dict | None = None, **kw) -> TurnResult:
        as_dict = command.to_dict() if isinstance(command, Command) else command
        return TurnResult(turn=self.turns, heard=heard, status=status, command=as_dict, **kw)

    def _put_down(self, text: str, timings: dict[str, float]) -> TurnResult:
        """"put it ...": parse with the held object named, then set it down (``app.session_put``)."""
        held = self.held
        assert held is not None
        noun = said_name(held.object_name)
        t0 = time.perf_counter()
        try:
            command = parse(name_it(text, held.object_name, self.library), self.library,
                            language=self.pipeline.config.language)
        except SaygraspError as err:
            return self._done(text, "refused", reason=str(err))
        timings["language"] = time.perf_counter() - t0
        self.events.emit("command", command=command.to_dict())
        if command.status != "ok" or command.action not in ("place", "give") or command.destination is None:
            return self._done(text, "asked" if command.status == "ambiguous" else "refused", command=command,
                              question=command.message if command.status == "ambiguous" else "",
                              reason=command.message or f"I am holding the {noun}; say where to put it")

        def progress(stage: str) -> None:
            self.events.emit("stage", stage=stage)
            if stage == "execution":
                self.events.motion_starts()

        try:
            frame = self.cell.frame()
        except SaygraspError as err:
            return self._done(text, "failed", command=command, reason=str(err))
        done = put_down(command, held, frame, self.pipeline, self.driver, timings, progress)
        if done.status == "success":
            self.held = None
        self.recent = Recent(command, held.object_name)
        grasp = None if done.T_place is None else {"placed": done.status == "success",
                                                   "position": np.round(done.T_place[:3, 3], 4).tolist()}
        return self._done(text, done.status, command=command, reason=done.reason,
                          target={"object": held.object_name, "held": True}, grasp=grasp)


def _candidates(perception: PerceptionResult | None) -> list[Candidate]:
    """The objects a question is about, best first: perception's choice and its runner-up."""
    if perception is None:
        return []
    out = []
    for index in (perception.target_index, perception.runner_up_index):
        if index is not None and all(c.proposal != index for c in out):
            out.append(Candidate(index, np.asarray(perception.proposals[index].centroid_world, dtype=float)))
    return out


def _target(perception: PerceptionResult | None) -> dict | None:
    if perception is None or perception.target is None:
        return None
    return {"object": perception.target_object, "proposal": perception.target_index,
            "position": np.round(perception.target.centroid_world, 4).tolist()}
