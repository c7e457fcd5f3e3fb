"""When a session says what it will do and waits for a yes before moving.

A decision that clears the checks but only just is not a guess we may act on unannounced: perception
chose the target over its runner-up by less than ``CONFIRM_MARGIN`` (the question threshold,
``perception.options.ambiguity_margin``, is 0.04: closer than that it asks "which one?"), or the words
acted on are not the ones Whisper first heard (the recogniser's own second guesses or the
vocabulary's correction chose them). Then the session plans, says "I will pick up the red apple on
the left. Shall I? (yes / no)", and moves only on yes.
"""

from __future__ import annotations

import json
from importlib import resources

import numpy as np

from saygrasp.app.results import PipelineResult
from saygrasp.core.spatial import SpeakerFrame
from saygrasp.language.shapes import shape_adjective
from saygrasp.speech.transcript import Transcript


def load_confirm_margin() -> float:
    """The fitted margin: confirm_margin.json beside this module (benchmarks/confirm_margin_fit.py wrote it)."""
    return float(json.loads(resources.files("saygrasp.app").joinpath("confirm_margin.json").read_text("utf-8"))["value"])


# The band where the choice is made but a second candidate is close; fitted on dev scenes, checked on
# held-out ones (docs/decisions/0024-session-confirm-margin.md).
CONFIRM_MARGIN = load_confirm_margin()


def doubt(result: PipelineResult, transcript: Transcript | None, margin: float = CONFIRM_MARGIN) -> str:
    """Why ``result``'s plan should be confirmed before it runs, or "" when it may go ahead."""
    perception = result.perception
    if (perception is not None and perception.runner_up_index is not None
            and perception.target_score - perception.runner_up_score < margin):
        return (f"another object is almost as likely ({perception.target_score:.2f} vs "
                f"{perception.runner_up_score:.2f})")
    if transcript is not None and transcript.corrections and transcript.raw_text:
        return f"I heard \u201c{transcript.raw_text or transcript.text}\u201d and read it as \u201c{transcript.text}\u201d"
    return ""


def what_it_will_do(result: PipelineResult, speaker: SpeakerFrame) -> str:
    """One sentence: the action, the object and, when there is a close second, where it is."""
    command, perception = result.command, result.perception
    assert command is not None and perception is not None and perception.target is not None
    noun = (perception.target_object or command.target.head).replace("_", " ")
    shape = shape_adjective(command.target.shapes, noun)
    name = " ".join([*command.target.sizes, *([shape] if shape else []), *command.target.colours, noun])
    verb = {"pick": "pick up", "place": "put", "give": "hand you"}.get(command.action, command.action)
    where = ""
    if perception.runner_up_index is not None:
        here = np.asarray(perception.target.centroid_world, dtype=float)
        other = np.asarray(perception.proposals[perception.runner_up_index].centroid_world, dtype=float)
        points = np.stack([here, other])
        left, front = speaker.leftness(points), speaker.frontness(points)
        side = ("on the left" if left[0] > left[1] else "on the right") if abs(left[0] - left[1]) >= abs(
            front[0] - front[1]) else ("in front" if front[0] > front[1] else "at the back")
        where = f" {side}"
    destination = f" {command.destination.words}" if command.action == "place" and command.destination else ""
    return f"I will {verb} the {name}{where}{destination}"
