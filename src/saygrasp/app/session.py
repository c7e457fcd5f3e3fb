"""A live session: one simulated world, models loaded once, one utterance per turn.

``Session(scene, library, robot).turn(utterance)`` renders the camera from the world as it is now
(what was picked is still in the gripper, what was placed stays placed), reads the utterance against
the dialogue (``app.dialogue``: answers to a question, "cancel", "it"), runs the pipeline, and returns
a ``TurnResult``. The session itself does no I/O (the front ends print); it never reads the simulator's
ground truth: each turn sees one fresh RGB-D frame, like a real robot.
"""

from __future__ import annotations

import logging
import re
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from saygrasp.app.config import PipelineConfig
from saygrasp.app.dialogue import Candidate, Dialogue, is_cancel
from saygrasp.app.pipeline import Pipeline
from saygrasp.app.results import PipelineResult
from saygrasp.app.sim_run import SceneInput, load_world_scene
from saygrasp.core.command import Command, NounPhrase
from saygrasp.core.errors import SaygraspError
from saygrasp.grasp.placement import (
    Footprint,
    PlaceReference,
    TableExtent,
    find_place_pose,
)
from saygrasp.language.parse import parse
from saygrasp.objects.library import ObjectLibrary
from saygrasp.perception.pipeline import perceive
from saygrasp.perception.result import PerceptionResult
from saygrasp.robot.collision import PlanningScene
from saygrasp.robot.drivers.sim import SimDriver
from saygrasp.robot.execution import execute_place
from saygrasp.robot.planning import MotionOptions, PickPlan, plan_place
from saygrasp.sim.world import World
from saygrasp.speech.audio import load_audio
from saygrasp.speech.plausibility import review
from saygrasp.speech.transcript import Transcript

log = logging.getLogger(__name__)

TurnStatus = Literal["success", "asked", "refused", "failed", "stopped"]
_IT = re.compile(r"\bit\b|它")
_IT_EN = re.compile(r"\bit\b")


@dataclass
class TurnResult:
    """One turn, as the front ends show it (``to_dict`` is the ``--json`` line, docs/cli.md)."""

    turn: int
    heard: str
    status: TurnStatus
    command: dict | None = None
    question: str = ""
    reason: str = ""
    target: dict | None = None  # what perception chose: object, proposal index, observed centroid (m)
    grasp: dict | None = None
    holding: str | None = None  # the object in the gripper after the turn
    candidates: list[dict] = field(default_factory=list)  # asked: the objects the question is about, best first
    timings: dict[str, float] = field(default_factory=dict)

    def to_dict(self) -> dict:
        return {"turn": self.turn, "heard": self.heard, "status": self.status, "command": self.command,
                "question": self.question or None, "reason": self.reason, "target": self.target,
                "grasp": self.grasp, "holding": self.holding, "candidates": self.candidates,
                "timings": {k: round(float(v), 4) for k, v in self.timings.items()}}


@dataclass(frozen=True)
class Held:
    """What the gripper holds since a pick: the plan it was picked with and its pose then (observed)."""

    object_name: str
    pick: PickPlan
    T_world_obj: NDArray[np.float64]
    R_world_obj: NDArray[np.float64]


class Session:
    """One world and one pipeline for many turns. ``robot`` overrides the scene's arm."""

    def __init__(self, scene: SceneInput, library: ObjectLibrary | None = None, robot: str | None = None,
                 camera: str | None = None, config: PipelineConfig | None = None) -> None:
        self.library = library or ObjectLibrary.builtin()
        world_scene = load_world_scene(scene, self.library, robot)
        if camera is not None:
            world_scene.camera(camera)  # an unknown name fails here, naming the scene's cameras
        self.world = World.from_scene(world_scene, self.library)
        self.camera = camera or self.world.camera_names[0]
        self.pipeline = Pipeline(self.library, self.world.robot, config or PipelineConfig(),
                                 T_world_base=world_scene.robot.T_world_base)
        self.driver = SimDriver(self.world)
        self.dialogue = Dialogue(self.pipeline.config.speaker)
        self.held: Held | None = None
        self.turns = 0

    def preload(self, speech: bool = False) -> float:
        """Load the models now (seconds taken), so the first turn is as quick as the others."""
        return self.pipeline.preload(speech=speech)

    def close(self) -> None:
        self.world.close()

    def stop(self) -> None:
        """Halt the arm where it is (Ctrl-C during a motion)."""
        self.driver.stop()

    # -- one turn --------------------------------------------------------------

    def turn(self, utterance: str | Path) -> TurnResult:
        self.turns += 1
        start = time.perf_counter()
        timings: dict[str, float] = {}
        transcript = None
        if isinstance(utterance, Path):
            heard, transcript, refusal = self._listen(utterance, timings)
            if refusal is not None:
                return refusal
        else:
            heard = utterance.strip()
        result = self._turn_text(heard, timings, transcript)
        result.holding = self.held.object_name if self.held is not None else None
        result.timings = {**timings, **result.timings, "turn": time.perf_counter() - start}
        return result

    def _listen(self, path: Path, timings: dict[str, float]) -> tuple[str, Transcript | None, TurnResult | None]:
        """A recording to the text of one turn, with the pipeline's checks on what was heard."""
        t0 = time.perf_counter()
        try:
            audio = load_audio(path)  # a corrupt or empty file is refused before the model loads
            transcript = self.pipeline.transcribe(audio)
        except SaygraspError as err:
            return "", None, self._done("", "refused", reason=str(err))
        finally:
            timings["speech"] = time.perf_counter() - t0
        heard = transcript.text
        if transcript.ok and audio.narrow_band:  # as Pipeline._listen: never act on a telephone-band reading
            return heard, None, self._done(heard, "asked", question=(
                f"the recording sounds like a telephone line, where words are often misheard; I heard "
                f"\u201c{heard}\u201d. Please say it again with a full-band microphone (16 kHz or more)"))
        if transcript.status == "unclear":
            return heard, None, self._done(heard, "asked", question=transcript.message
                                           or "I am not sure I heard you; please say it again")
        if not transcript.ok:
            return heard, None, self._done(heard, "refused",
                                           reason=transcript.message or f"speech not understood ({transcript.status})")
        return heard, transcript, None

    def _turn_text(self, text: str, timings: dict[str, float], transcript: Transcript | None = None) -> TurnResult:
        if is_cancel(text):
            self.dialogue.clear()
            return self._done(text, "refused", reason="cancelled; nothing moved")
        if _IT.search(text.lower()) and self.held is not None and self.dialogue.pending is None:
            return self._put_down(text, timings)
        t0 = time.perf_counter()
        try:
            parsed = parse(text, self.library, language=self.pipeline.config.language)
        except SaygraspError as err:
            return self._done(text, "refused", reason=str(err))
        if transcript is not None and parsed.status != "rejected":
            reviewed = review(parsed, transcript, self.library)
            if reviewed is not parsed:  # made of the recogniser's guesses: asked back, not run (nor an answer)
                timings["language"] = time.perf_counter() - t0
                return self._done(text, "asked", command=reviewed, question=reviewed.message)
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
        if command.status == "rejected":  # "I don't know 'teapot'": said before anything else
            return self._done(text, "refused", command=command, reason=command.message)
        if self.held is not None:
            name = self.held.object_name.replace("_", " ")
            return self._done(text, "refused", command=command,
                              reason=f"I am holding the {name}; say where to put it first (e.g. 'put it in "
                                     "front of me')")
        frame = self.world.render_rgbd(self.camera)
        result = self.pipeline.run(frame, self.driver, text=text, command=command)
        return self._from_pipeline(text, result)

    def _from_pipeline(self, text: str, result: PipelineResult) -> TurnResult:
        command = result.command
        perception = result.perception
        if result.status == "ambiguous":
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
        if result.status == "success":
            if result.place_plan is None and perception is not None and perception.pose is not None:
                pose = perception.pose
                self.held = Held(pose.object_name, result.plan, pose.T_world_obj.copy(), pose.R.copy())
            status: TurnStatus = "success"
        elif result.status == "rejected" or (perception is not None and perception.status == "not_found"):
            status = "refused"  # not understood, or not in view: nothing moved
        elif result.status == "planned":
            status = "success"
        else:
            status = "failed"
        moved = result.outcome is not None
        if status == "failed" and moved and result.outcome is not None and result.outcome.success:
            # picked but the put-down failed: it is still in the hand
            pose = perception.pose if perception is not None else None
            if pose is not None and result.plan is not None:
                self.held = Held(pose.object_name, result.plan, pose.T_world_obj.copy(), pose.R.copy())
        return self._done(text, status, command=command, reason=result.reason, target=target, grasp=grasp,
                          timings=result.timings)

    def _done(self, heard: str, status: TurnStatus, command: Command | dict | None = None, **kw) -> TurnResult:
        as_dict = command.to_dict() if isinstance(command, Command) else command
        return TurnResult(turn=self.turns, heard=heard, status=status, command=as_dict, **kw)

    # -- "put it ...": the object in the hand ------------------------------------

    def _put_down(self, text: str, timings: dict[str, float]) -> TurnResult:
        held = self.held
        assert held is not None
        noun = held.object_name.replace("_", " ")
        t0 = time.perf_counter()
        try:
            zh = self.library.get(held.object_name).synonyms_zh
            named = _IT_EN.sub(f"the {noun}", text).replace("它", zh[0] if zh else noun)
            command = parse(named, self.library, language=self.pipeline.config.language)
        except SaygraspError as err:
            return self._done(text, "refused", reason=str(err))
        timings["language"] = time.perf_counter() - t0
        if command.status != "ok" or command.action not in ("place", "give") or command.destination is None:
            return self._done(text, "asked" if command.status == "ambiguous" else "refused", command=command,
                              question=command.message if command.status == "ambiguous" else "",
                              reason=command.message or f"I am holding the {noun}; say where to put it")
        destination = command.destination
        t0 = time.perf_counter()
        frame = self.world.render_rgbd(self.camera)
        pipeline = self.pipeline
        frame = pipeline.self_filter.filter_frame(frame, self.driver.joint_positions(), self.driver.gripper_opening())
        look_for = destination.reference or NounPhrase(head=noun, object_names=(held.object_name,))
        perception = perceive(frame, Command(action="pick", target=look_for, text=text), self.library,
                              speaker=pipeline.config.speaker, templates=pipeline.templates)
        timings["perception"] = time.perf_counter() - t0
        if perception.table is None:
            return self._done(text, "failed", command=command, reason="I cannot see the table")
        references = []
        if destination.reference is not None:
            if perception.target is None:
                return self._done(text, "refused", command=command,
                                  reason=f"I can't see the {destination.reference.head} to put it "
                                         f"{destination.kind.replace('_', ' ')}")
            references.append(PlaceReference.from_points(destination.reference.head, perception.target.points_world))
        # The held object rides lift_height above where it was picked: its own points are not obstacles.
        T_now = held.T_world_obj.copy()
        T_now[2, 3] += held.pick.lift_height
        mesh = self.library.mesh(held.object_name)
        radius = float(np.linalg.norm(mesh.extents)) / 2 + 0.03
        points = np.asarray(perception.scene_points_world, dtype=float).reshape(-1, 3)
        if len(points):
            points = points[np.linalg.norm(points - T_now[:3, 3], axis=1) > radius]
        t0 = time.perf_counter()
        try:
            scene = PlanningScene.from_observation(self.world.robot.name, table_height=perception.table.height,
                                                   scene_points_world=points, T_world_base=pipeline.T_world_base,
                                                   target_mesh=mesh, T_world_target=T_now,
                                                   target_parts=self.library.collision_meshes(held.object_name))
            footprint = Footprint.from_mesh(mesh, held.R_world_obj)
            T_place = find_place_pose(destination, footprint, points, TableExtent.from_plane(perception.table),
                                      references, pipeline.config.speaker)
            plan = plan_place(self.world.robot, scene, held.pick, held.T_world_obj, T_place,
                              q_start=self.driver.joint_positions(),
                              options=MotionOptions(total_time_limit=pipeline.config.planning_time_s))
        except SaygraspError as err:
            timings["motion"] = time.perf_counter() - t0
            return self._done(text, "failed", command=command, reason=err.problem)
        timings["motion"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        outcome = execute_place(self.driver, plan)
        timings["execution"] = time.perf_counter() - t0
        if outcome.success:
            self.held = None
        return self._done(text, "success" if outcome.success else "failed", command=command,
                          reason=outcome.reason or ("placed" if outcome.success else "the put-down failed"),
                          target={"object": held.object_name, "held": True},
                          grasp={"placed": outcome.success,
                                 "position": np.round(np.asarray(T_place)[:3, 3], 4).tolist()})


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
