"""Follow-ups: a command that leans on the one before it ("now the banana", "and the one next to it").

With no question pending, a session reads a new command against the last one it acted on:
- "it" / "它" names the object that command was about ("put it on the plate" after the apple was set
  down; "the one next to it"); the words are rewritten to its name before parsing, as a person
  would say it in full;
- an elliptic "one" ("the green one", "the one next to it") takes that command's noun (one-anaphora);
- a command with no action word ("now the banana", "香蕉呢") takes that command's action and
  destination: after "put the apple in the bowl", "now the banana" puts the banana in the bowl.
Anything a follow-up says itself (its colours, relation, destination) wins. The object in the hand is
the session's business, not this module's (``app.session_put``).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, replace

from saygrasp.core.command import Command, NounPhrase
from saygrasp.core.lexicon import ELLIPTIC_HEADS
from saygrasp.objects.library import ObjectLibrary
from saygrasp.perception.grounding import UNKNOWN

IT_EN = re.compile(r"\bit\b")
IT_ZH = "它"


@dataclass(frozen=True)
class Recent:
    """The last command the session acted on, and the object perception took it to mean."""

    command: Command
    object_name: str | None


def says_it(text: str) -> bool:
    return bool(IT_EN.search(text.lower())) or IT_ZH in text


def said_name(object_name: str) -> str:
    """How the robot says an object's name: "toy block"; "thing" for one it has no model of."""
    return "thing" if object_name == UNKNOWN else object_name.replace("_", " ")


def name_it(text: str, object_name: str, library: ObjectLibrary) -> str:
    """``text`` with "it" / "它" replaced by the object's name in the text's language (an object the
    library has no model of is "the thing" / "东西", which grounds to what is held, not to a name)."""
    noun = said_name(object_name)
    if object_name in library.names():
        zh = library.get(object_name).synonyms_zh
    else:
        zh = ("东西",) if object_name == UNKNOWN else ()
    return IT_EN.sub(f"the {noun}", text).replace(IT_ZH, zh[0] if zh else noun)


def follow_up(parsed: Command, recent: Recent | None) -> Command:
    """``parsed`` completed from the last command where it leaves something out (see the module doc)."""
    if recent is None or parsed.status == "rejected":  # a refusal is never completed into a command
        return parsed
    before = recent.command
    command = parsed
    if command.target.head in ELLIPTIC_HEADS and before.target.head not in ELLIPTIC_HEADS:
        command = replace(command, target=NounPhrase(
            head=before.target.head, object_names=before.target.object_names,
            grounding_scores=before.target.grounding_scores, words=command.target.words,
            colours=command.target.colours, sizes=command.target.sizes,
            # A shape noun's shape is its noun ("the cylinder", then "and the blue one": a blue cylinder).
            shapes=command.target.shapes or (before.target.shapes if not before.target.object_names else ())))
    if (not command.action_said and command.destination is None and before.action in ("place", "give")
            and before.destination is not None):
        command = replace(command, action=before.action, destination=before.destination)
    return command
