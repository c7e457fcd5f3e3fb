"""What one session turn comes to, as the front ends show it (``app.session``)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

TurnStatus = Literal["success", "asked", "refused", "failed", "stopped"]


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
    actions: list[dict] = field(default_factory=list)  # what the turn did, in order (app.actions.Action)

    def to_dict(self) -> dict:
        return {"turn": self.turn, "heard": self.heard, "status": self.status, "command": self.command,
                "question": self.question or None, "reason": self.reason, "target": self.target,
                "grasp": self.grasp, "holding": self.holding, "candidates": self.candidates,
                "actions": self.actions,
                "timings": {k: round(float(v), 4) for k, v in self.timings.items()}}
