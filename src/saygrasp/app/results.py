"""What one pipeline run gives back: the status, the stage that ended it, and each stage's product.

Kept apart from ``app.pipeline`` (which runs the stages) so that readers of a result (the
report, the simulated and frame runs, the benchmarks) see its types without the stages.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

from saygrasp.app.actions import Action
from saygrasp.app.outputs import OutputFolder
from saygrasp.core.command import Command
from saygrasp.grasp.blockers import BlockedGrasps
from saygrasp.grasp.plan import GraspPlan
from saygrasp.perception.result import PerceptionResult
from saygrasp.robot.outcome import Outcome
from saygrasp.robot.planning import PickPlan, PlacePlan
from saygrasp.speech.transcript import Transcript

Status = Literal["success", "failed", "ambiguous", "rejected", "error", "planned"]
Stage = Literal["speech", "language", "perception", "grasp", "motion", "execution", "done"]


@dataclass
class PipelineResult:
    """What happened. ``status`` is "success" only after a verified grasp (or place);
    "planned" is a dry run's end (``PipelineConfig.execute = False``). Each stage's product
    is kept once that stage ran; the later ones stay None."""

    status: Status
    stage: Stage
    reason: str = ""
    transcript: Transcript | None = None
    command: Command | None = None
    perception: PerceptionResult | None = None
    grasps: GraspPlan | None = None
    plan: PickPlan | None = None
    outcome: Outcome | None = None
    place_plan: PlacePlan | None = None
    place_outcome: Outcome | None = None
    question: str = ""  # for ambiguous commands: what to ask the user
    question_audio: Path | None = None
    timings: dict[str, float] = field(default_factory=dict)
    # What the request did, in order (app.clear_way): set-asides and looks before the grasp of the target.
    actions: list[Action] = field(default_factory=list)
    # When the grasp stage refused because neighbours block every grasp that fits: those grasps.
    blocked: BlockedGrasps | None = None
    # When the grasp stage refused because the target lies flat, wider than the stroke (``grasp.blockers.LiesFlat``).
    lies_flat: bool = False
    # Set by the run that wrote the report (app.outputs / app.record), not by the pipeline.
    out: OutputFolder | None = None  # the OutputFolder the files went to
    record_path: Path | None = None  # its result.json, or the fallback file where that failed

    @property
    def ok(self) -> bool:
        return self.status == "success"

    @property
    def total_time(self) -> float:
        return float(sum(self.timings.values()))

    def robot_times(self) -> dict[str, object]:
        """The execution on the robot's clock (``Outcome.timings``: the simulation clock in simulation,
        where ``timings["execution"]`` is the wall time of computing the physics): seconds per stage of the
        pick and of the place, and whether the robot says the object was lifted / placed."""
        return {"pick": dict(self.outcome.timings) if self.outcome is not None else {},
                "place": dict(self.place_outcome.timings) if self.place_outcome is not None else {},
                "lifted": bool(self.outcome is not None and self.outcome.success),
                "placed": bool(self.place_outcome is not None and self.place_outcome.success)}
