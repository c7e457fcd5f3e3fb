"""The actions one request took, and why: the grasp of what was asked for, and what was done first to
get at it (another object set aside, another look). ``PipelineResult.actions`` lists them in order;
the report, the CLI and the benchmarks read them from there."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Literal

from saygrasp.perception.grounding import UNKNOWN

ActionKind = Literal["grasp", "set_aside", "look", "push", "slide"]
ActionStatus = Literal["done", "failed", "refused"]


@dataclass(frozen=True)
class Action:
    """One thing the robot did (or tried) for a request.

    ``kind``: grasp (the named object), set_aside (another object picked and put down elsewhere on the
    table), look (a fresh camera view after the scene changed), push (another object slid along the table,
    app.push_aside), slide (the named object, lying flat, slid until it overhangs a table edge,
    app.slide_to_edge). ``object`` is the
    library name of what it acted on; ``reason`` why it was done; ``status`` how it went and ``detail``
    what the stage said (e.g. the place spot, or why it failed)."""

    kind: ActionKind
    object: str
    reason: str
    status: ActionStatus = "done"
    detail: str = ""
    where: tuple[float, float, float] | None = None  # where a set-aside put it down / a push should leave it (world, m)
    # A failed action after which the hand is clear and holds nothing: its grasp closed on nothing or the
    # object slipped out, or its push was blocked and the hand rose. The scene may have changed: look again.
    hand_clear: bool = False

    def to_dict(self) -> dict[str, object]:
        return asdict(self)

    def sentence(self) -> str:
        """One line for the CLI: "set aside can (it was in the way of the phone): done"."""
        what = {"grasp": "grasp", "set_aside": "set aside", "look": "look again at", "push": "push",
                "slide": "slide"}[self.kind]
        noun = words(self.object)
        tail = f": {self.status}" + (f" ({self.detail})" if self.detail and self.status != "done" else "")
        return f"{what} {noun} ({self.reason}){tail}"


def moved_others(actions: list[Action]) -> int:
    """How many objects the person did not name were moved (set-asides and pushes that were carried out)."""
    return sum(a.kind in ("set_aside", "push") and a.status == "done" for a in actions)


def words(name: str) -> str:
    """"cereal box" for ``cereal_box``; "object" for one recognition does not know (``UNKNOWN``)."""
    return "object" if name == UNKNOWN else name.replace("_", " ")
