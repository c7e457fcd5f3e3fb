"""Hear with the eyes: a spoken command is checked against what is on the table before anything moves.

The recogniser chose its words without seeing the table. Readings that sound alike (``speech.hearing``:
slot words swapped for sound-alike ones, "put" for "pick up") are parsed, and those that would make
the arm do something else and whose objects are all in view (``perception.seen``, at least
``in_view``) are weighed by the audio against the reading heard (log p(text | audio), as the decode
read it).

When the heard command names something that is not in view ("the bowl", where a ball stands: below
``missing``) or that the library does not know at all ("the line", where a lime stands):

- one grounded reading the audio fits nearly as well (within ``adopt_nats``): it is what was said;
  the command becomes it, and the result says so;
- grounded readings within ``ask_nats`` that do different things, or one that the audio fits
  less well: the person is asked, naming them ("did you mean the ball or the bowl?");
- none: the command stands as heard, and perception (or the parser) says what it cannot find.

When what was heard is on the table and so is what a sound-alike reading names ("ball" heard, a ball
and a bowl in view; "pick up the pen" and "put the pen"), the audio must prefer the heard reading by
``rival_nats``, or the person is asked which ("Did you say 'pick up the ball' or 'pick up the bowl'?
I see both here."). Where no such reading is in view nothing is scored. The five numbers are fitted
by ``scripts/fit_interpret.py`` and read from ``interpret.json`` (the fit's command and numbers are
written there); -inf switches a rule off.
"""

from __future__ import annotations

import functools
import json
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from importlib import resources
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from saygrasp.app.turn import Turn
from saygrasp.core.camera import RGBDFrame
from saygrasp.core.command import Command, NounPhrase, slot_key
from saygrasp.core.errors import SaygraspError
from saygrasp.perception.look import SceneLook
from saygrasp.perception.seen import SeenObjects, seen_objects
from saygrasp.speech.transcript import Transcript

# Pipeline.look: (frame, arm joints, gripper opening, colours to segment for) -> the table's look.
Looker = Callable[[RGBDFrame, NDArray[np.float64], "float | None", str], SceneLook]


@dataclass(frozen=True)
class SceneWeights:
    """When a phrase counts as in view, and how far the audio may be overruled by the table (nats)."""

    in_view: float = 0.3  # a sound-alike reading counts as grounded from here
    missing: float = 0.1  # the heard reading is looked past only below this (recognition alone can be unsure)
    adopt_nats: float = 1.0  # -inf: never adopted (then only asked about, within ask_nats)
    ask_nats: float = 4.0  # -inf: a heard object that is not in view is never weighed
    rival_nats: float = 0.0  # heard and a sound-alike both in view: asked when the audio prefers the heard one by
    # less (-inf: never asked, and nothing scored)
    prompted: bool = True  # the audio scored after the decode's prompt (else without it: 3-4x cheaper)

    @staticmethod
    def load() -> SceneWeights:
        data = json.loads(resources.files("saygrasp.app").joinpath("interpret.json").read_text())
        return SceneWeights(**{k: float(v) for k, v in data["weights"].items()}, prompted=data["score"] == "prompted")


@dataclass(frozen=True)
class Weighed:
    """A reading, how well the audio fits it, and how likely its objects are in view (the least of them)."""

    text: str
    command: Command
    logprob: float
    in_view: float


@dataclass(frozen=True)
class SceneCheck:
    """``kept``: the command as heard; ``adopted``: a sound-alike reading the table grounds; ``ask``:
    ``question`` names the readings the table leaves open."""

    outcome: Literal["kept", "adopted", "ask"]
    command: Command
    text: str
    question: str = ""
    weighed: tuple[Weighed, ...] = field(default=())

    def to_dict(self) -> dict:
        return {"outcome": self.outcome, "text": self.text, "question": self.question or None,
                "weighed": [_weighed_dict(w) for w in self.weighed]}


def phrases_in_view(command: Command) -> list[NounPhrase]:
    """The noun phrases that must be on the table: the target and what it is placed by or relative to."""
    out = [command.target]
    if command.relation is not None:
        out += [r for r in (command.relation.reference, command.relation.reference2) if r is not None]
    if command.destination is not None and command.destination.reference is not None:
        out.append(command.destination.reference)
    return [p for p in out if p.object_names]


def names_unknown(command: Command) -> bool:
    """Rejected for naming an object the library does not know ("the line", where "the lime" was said)."""
    return command.status == "rejected" and any(p.head and not p.object_names for p in command.noun_phrases())


def checkable(command: Command) -> bool:
    """A command the table can speak to: one that parsed and names objects, or one that names an
    object the library does not know (a misheard name: its sound-alikes may be on the table)."""
    return bool(phrases_in_view(command)) if command.status == "ok" else names_unknown(command)


def in_view(command: Command, seen: SeenObjects) -> float:
    """How likely every object the command names is on the table (the least likely one); 0 when it
    names none."""
    phrases = phrases_in_view(command)
    if not phrases:
        return 0.0
    return min(seen.best(p.object_names, p.colours)[1] for p in phrases)


@dataclass(frozen=True)
class Evidence:
    """What the table and the audio say about one spoken command: the reading heard, and the
    sound-alike readings that would do something else and are at least ``floor`` likely in view, each
    with log p(text | audio) (``decide`` picks from it; the fit replays it with other weights)."""

    heard: Weighed
    others: tuple[Weighed, ...]  # best fitting first
    missing: str  # the heard reading's least-seen object, as said ("red bowl"), for the question

    def to_dict(self) -> dict:
        return {"heard": _weighed_dict(self.heard), "others": [_weighed_dict(w) for w in self.others],
                "missing": self.missing}

    @staticmethod
    def from_dict(data: dict, read: Callable[[str], Command]) -> Evidence:
        """What ``to_dict`` wrote, each reading parsed again with ``read`` (the fit's replay)."""
        def one(d: dict) -> Weighed:
            return Weighed(d["text"], read(d["text"]), float(d["logprob"]), float(d["in_view"]))
        return Evidence(one(data["heard"]), tuple(one(d) for d in data["others"]), data["missing"])


def gather_evidence(transcript: Transcript, command: Command, seen: SeenObjects, read: Callable[[str], Command],
                    floor: float, rivals_below: float = math.inf, prompted: bool = True) -> Evidence | None:
    """The readings to weigh (see the module doc); None when there is nothing to check (no hearing, a
    command that did not parse or names nothing, no sound-alike naming something else at ``floor``,
    or the heard reading in view at ``rivals_below`` or more): then nothing is scored, the common
    path's cost (scoring takes the whole encoder window: 0.05-0.3 s a reading on 2 cores)."""
    hearing = transcript.hearing
    if hearing is None or not checkable(command):
        return None
    if names_unknown(command):  # what it names is nowhere: the library has no such thing
        gone, heard_in_view = next(p for p in command.noun_phrases() if p.head and not p.object_names), 0.0
    else:
        gone = min(phrases_in_view(command), key=lambda p: seen.best(p.object_names, p.colours)[1])
        heard_in_view = in_view(command, seen)
    if heard_in_view >= rivals_below:
        return None
    heard_key = _what_it_asks(command)
    grounded: list[tuple[str, Command, float]] = []
    for text in hearing.sound_alikes(transcript.text):
        other = read(text)
        if other.status == "ok" and _what_it_asks(other) != heard_key:
            p = in_view(other, seen)
            if p >= floor:
                grounded.append((text, other, p))
    if not grounded:
        return None
    scores = hearing.score([transcript.text, *[g[0] for g in grounded]], prompted=prompted)
    others = sorted((Weighed(t, c, s.logprob, p) for (t, c, p), s in zip(grounded, scores[1:])),
                    key=lambda x: -x.logprob)
    return Evidence(Weighed(transcript.text, command, scores[0].logprob, heard_in_view), tuple(others),
                    " ".join([*gone.colours, gone.head]).strip())


def decide(evidence: Evidence, w: SceneWeights) -> SceneCheck:
    """The command to act on, given what the table and the audio say (see the module doc)."""
    heard = evidence.heard
    base = heard.logprob
    weighed = [x for x in evidence.others if x.in_view >= w.in_view]
    kept = SceneCheck("kept", heard.command, heard.text, weighed=(heard, *weighed) if weighed else ())
    if not weighed:
        return kept
    if heard.in_view >= w.missing:  # both on the table: the audio must tell them apart, or we ask
        rivals = [x for x in weighed if x.logprob >= base - w.rival_nats]
        if not rivals:
            return kept
        question = (f"Did you say \u201c{_plain(heard.text)}\u201d or \u201c{_plain(rivals[0].text)}\u201d? "
                    "I see both here.")
        return SceneCheck("ask", heard.command, heard.text, question=question, weighed=kept.weighed)
    near = [x for x in weighed if x.logprob >= base - w.ask_nats]
    if not near:
        return kept
    best = near[0]
    rivals = [x for x in near[1:] if _what_it_asks(x.command) != _what_it_asks(best.command)]
    if best.logprob >= base - w.adopt_nats and not any(x.logprob >= best.logprob - w.adopt_nats for x in rivals):
        return SceneCheck("adopted", best.command, best.text, weighed=kept.weighed)
    return SceneCheck("ask", heard.command, heard.text, question=_question(heard.text, evidence.missing, near),
                      weighed=kept.weighed)


def check_in_scene(transcript: Transcript, command: Command, seen: SeenObjects, read: Callable[[str], Command],
                   weights: SceneWeights | None = None) -> SceneCheck:
    """The command to act on, given the table (see the module doc). ``read(text)``: the parser."""
    w = weights or SceneWeights.load()
    if w.ask_nats == -math.inf and w.rival_nats == -math.inf:  # nothing would ever be asked or taken
        return SceneCheck("kept", command, transcript.text)
    # rival_nats -inf: a heard reading in view is never asked about, so its rivals need no scoring.
    rivals_below = w.missing if w.rival_nats == -math.inf else math.inf
    evidence = gather_evidence(transcript, command, seen, read, floor=w.in_view, rivals_below=rivals_below,
                               prompted=w.prompted)
    return decide(evidence, w) if evidence is not None else SceneCheck("kept", command, transcript.text)


def _weighed_dict(w: Weighed) -> dict:
    return {"text": w.text, "logprob": round(w.logprob, 3), "in_view": round(w.in_view, 4)}


def _plain(text: str) -> str:
    return text.strip().rstrip(".!?。！？")


def _what_it_asks(command: Command) -> tuple:
    """What the arm would do on it (action, objects, colours, relation, selector, place), not its words."""
    return slot_key(command)[1:]


def _question(heard: str, missing: str, near: list[Weighed]) -> str:
    options = " or ".join(f"\u201c{_plain(x.text)}\u201d" for x in near[:2])
    return f"I heard \u201c{heard.strip()}\u201d, but I see no {missing} here: did you mean {options}?"


def check_on_look(transcript: Transcript, command: Command, scene: Callable[[], SceneLook] | None,
                  read: Callable[[str], Command]) -> SceneCheck:
    """``check_in_scene`` on a look of the table (``scene()`` waits for it); the command as heard when
    there is no look, or it failed (the turn's perception meets the same problem and says so)."""
    try:
        seen = seen_objects(scene()) if scene is not None else None
    except SaygraspError:
        seen = None
    if seen is None:
        return SceneCheck("kept", command, transcript.text)
    return check_in_scene(transcript, command, seen, read)


def check_spoken_turn(turn: Turn, transcript: Transcript, command: Command, look: Looker,
                      read: Callable[[str], Command]) -> SceneCheck:
    """``check_on_look`` for a pipeline turn: on the turn's look made ahead, or on one made now with
    ``look(frame, joints, opening, colours)`` and kept on the turn for its perception to decide on."""
    if turn.scene is None and turn.frame is not None:
        frame, q, opening = turn.frame, turn.driver.joint_positions(), turn.driver.gripper_opening()
        turn.scene = functools.cache(lambda: look(frame, q, opening, "none"))  # made on first use, once
    return check_on_look(transcript, command, turn.look if turn.scene is not None else None, read)
