"""perception stage: depth to points, table plane, instance proposals, the WSGS matching score, 6D pose.

Public API: ``perceive(frame, command, library, speaker=None, options=None, scene=None) -> PerceptionResult``,
``look(frame, library) -> SceneLook`` (the command-free part, made ahead while a command is said)
and ``annotate(frame, result) -> (H, W, 3) uint8``. Nothing here reads simulator ground truth:
the same code runs on a real camera's RGB-D view. Modules of this package import each other by
their own names, never through this file.
"""

from saygrasp.perception.annotate import annotate
from saygrasp.perception.options import PerceptionOptions
from saygrasp.perception.look import look, templates_for
from saygrasp.perception.pipeline import perceive
from saygrasp.perception.result import (
    MatchScore,
    PerceptionResult,
    Proposal,
    ProposalVerdict,
    TablePlane,
)

__all__ = ["MatchScore", "PerceptionOptions", "PerceptionResult", "Proposal", "ProposalVerdict", "TablePlane", "annotate", "look",
           "perceive", "templates_for"]
