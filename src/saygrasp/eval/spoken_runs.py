"""Run a command at its table and score what the pipeline chose against the simulator's ground truth.

The pipeline (``app.pipeline.Pipeline``, ``PipelineConfig(execute=False)``) gets the rendered frame and
a dry-run driver at the arm's rest pose, and the typed text or the audio. Which object it goes for is
fixed once perception has chosen its target: by default the run stops as the grasp stage starts
(``until="grasp"``), since grasp and motion planning cost seconds and do not change the object;
``until=None`` runs to the planned motion, and then a grasp or motion failure counts as refused.

A verdict per run: ``right`` (it would move the intended instance), ``wrong`` (another object, or a
mask on no object), ``asked`` (it asked back) or ``refused`` (it said it could not: not heard, not
found, no grasp). The chosen instance is the ground-truth label under most of the chosen proposal's
mask (``sim.ground_truth.segmentation`` from the same camera).

Perception depends only on the frame and the command's slots, so the result for a command already
perceived at a table is reused (``PerceptionCache``): a spoken run whose command equals the typed
one's stops as perception would start and takes the typed run's choice.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from saygrasp.app.pipeline import Pipeline
from saygrasp.app.results import PipelineResult
from saygrasp.core.camera import RGBDFrame
from saygrasp.core.command import Command
from saygrasp.eval.spoken_scenes import SpokenScene
from saygrasp.objects.library import ObjectLibrary
from saygrasp.perception.result import PerceptionResult
from saygrasp.robot.driver import DryRunDriver
from saygrasp.robot.drivers.sim import SimDriver
from saygrasp.sim import ground_truth
from saygrasp.sim.world import World
from saygrasp.speech.audio import Audio

Verdict = Literal["right", "wrong", "asked", "refused"]
MIN_MASK_SHARE = 0.5  # a chosen mask mostly on one object is that object; less is on none


@dataclass(frozen=True)
class TableView:
    """What the pipeline sees of one table (frame, arm state) and what only the scorer may read."""

    frame: RGBDFrame
    q: NDArray[np.float64]
    opening: float
    labels: NDArray[np.int16]  # ground-truth instance ids (H, W), 0 = no object
    label_names: dict[int, str]
    visible_px: dict[str, int]  # pixels of each instance in view


def render_table(spoken: SpokenScene, library: ObjectLibrary, settle_s: float = 0.3) -> TableView:
    with World.from_scene(spoken.scene(), library, settle_s=settle_s) as world:
        frame = world.render_rgbd()
        labels, names = ground_truth.segmentation(world)
        driver = SimDriver(world)
        q, opening = driver.joint_positions(), driver.gripper_opening()
    counts = np.bincount(labels.ravel(), minlength=len(names) + 1)
    return TableView(frame, q, opening, labels.astype(np.int16), dict(names),
                     {n: int(counts[k]) for k, n in names.items()})


@dataclass(frozen=True)
class Acted:
    """What the pipeline did with one command at one table."""

    status: str  # the PipelineResult status, or "chosen" where the run stopped as the grasp began
    stage: str
    reason: str
    question: str
    perception: PerceptionResult | None
    acts: bool  # it would move on perception's target


@dataclass(frozen=True)
class Judgement:
    verdict: Verdict
    chosen: str | None  # the instance it would move (ground truth), None when it would move nothing
    status: str
    stage: str
    reason: str
    question: str
    heard: str | None = None  # the transcript (spoken runs)
    transcript_status: str | None = None
    command: str = ""  # the command's slots, short


def strip_words(value):
    """``value`` (a Command) without the words it was said in: the slots perception acts on."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        blank = {f.name: f.default if f.default is not dataclasses.MISSING else () for f in dataclasses.fields(value)
                 if f.name in ("text", "words", "keywords", "message")}
        rest = {f.name: strip_words(getattr(value, f.name)) for f in dataclasses.fields(value) if f.name not in blank}
        return dataclasses.replace(value, **blank, **rest)
    if isinstance(value, tuple):
        return tuple(strip_words(v) for v in value)
    return value


def command_key(command: Command) -> str:
    return repr(strip_words(command))


def describe(command: Command | None) -> str:
    """The slots in a few words ("pick apple [red] left_of mug")."""
    if command is None:
        return ""
    t = command.target
    parts = [command.status, command.action, t.object_name or t.head, f"{list(t.colours)}" if t.colours else ""]
    if command.relation is not None:
        parts.append(f"{command.relation.kind} {command.relation.reference.object_name}")
    if command.selector is not None:
        s = command.selector
        parts.append(f"{s.kind} {s.index or ''}{s.direction or ''}{s.superlative or ''}")
    return " ".join(p for p in parts if p)


class _Stop(Exception):
    """Raised from the progress callback to end a run early (the pipeline re-raises it)."""

    def __init__(self, stage: str, cached: Acted | None = None) -> None:
        super().__init__(stage)
        self.stage, self.cached = stage, cached


@dataclass
class PerceptionCache:
    """What a table's perception made of each command already run there (one cache per table)."""

    acted: dict[str, Acted] = field(default_factory=dict)


def run_command(pipeline: Pipeline, view: TableView, *, text: str | None = None, audio: Audio | None = None,
                cache: PerceptionCache | None = None, until: str | None = "grasp") -> tuple[Acted, PipelineResult]:
    """Run one typed or spoken command at ``view``; what it did and the (partial) result."""
    driver = DryRunDriver(q=view.q, opening=view.opening)
    seen: dict[str, PipelineResult] = {}

    def progress(stage: str, result: PipelineResult) -> None:
        seen["result"] = result
        if stage == "perception" and cache is not None and result.command is not None:
            hit = cache.acted.get(command_key(result.command))
            if hit is not None:
                raise _Stop(stage, hit)
        if until is not None and stage == until:
            raise _Stop(stage)

    try:
        result = pipeline.run(view.frame, driver, text=text, audio=audio, progress=progress)
    except _Stop as stop:
        result = seen["result"]
        if stop.cached is not None:
            return stop.cached, result
        acted = Acted("chosen", stop.stage, "", "", result.perception, True)
    else:
        acted = Acted(result.status, result.stage, result.reason, result.question, result.perception,
                      result.status in ("planned", "success"))
    if cache is not None and result.command is not None and result.perception is not None:
        cache.acted[command_key(result.command)] = acted
    return acted, result


def chosen_instance(perception: PerceptionResult | None, view: TableView) -> str | None:
    """The ground-truth instance under most of the chosen proposal's mask, else None."""
    if perception is None or perception.target is None:
        return None
    under = view.labels[np.asarray(perception.target.mask, bool)]
    if under.size == 0:
        return None
    counts = np.bincount(under, minlength=len(view.label_names) + 1)
    counts[0] = 0
    best = int(counts.argmax())
    return view.label_names.get(best) if counts[best] >= MIN_MASK_SHARE * under.size else None


def refused(target: str, reason: str) -> Judgement:
    """The verdict on audio refused before recognition (no speech in it): nothing moves."""
    return Judgement("right" if not target else "refused", None, "rejected", "speech", reason, "")


def judge(acted: Acted, result: PipelineResult, view: TableView, target: str) -> Judgement:
    """Right / wrong / asked / refused for one run at ``view`` whose intended instance is ``target``;
    ``target`` "" (the command names nothing on the table): refusing is right, moving anything wrong."""
    transcript = result.transcript
    heard = transcript.text if transcript is not None else None
    t_status = transcript.status if transcript is not None else None
    if acted.acts:
        chosen = chosen_instance(acted.perception, view)
        verdict: Verdict = "right" if target and chosen == target else "wrong"
    else:
        chosen = None
        verdict = "asked" if acted.status == "ambiguous" else "right" if not target else "refused"
    return Judgement(verdict, chosen, acted.status, acted.stage, acted.reason, acted.question, heard, t_status,
                     describe(result.command))
