"""The typed result of command understanding, shared by language and perception.

A ``Command`` says what to do (``action``), which object (``target``, narrowed
by an optional ``relation`` to a reference object and an optional
``selector``), which objects it must not be (``exclusions``: "the apple, not
the red one", "anything but the block"), and for ``place`` where to put it
(``destination``). Each part
keeps the words it came from so that results can be explained.

Directions ("left", "in front of", "closest to me") are the speaker's, as
defined in ``saygrasp.core.spatial``.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Literal

from saygrasp.core.lexicon import WILDCARD_HEADS_EN, WILDCARD_HEADS_ZH

Action = Literal["pick", "place", "give"]

RelationKind = Literal["left_of", "right_of", "in_front_of", "behind", "near", "on", "between"]

# Ordinals count along a direction: "the second cup from the left" is
# Selector(kind="ordinal", index=2, direction="left").
Direction = Literal["left", "right", "front", "back"]

# Superlatives rank candidates by one property.
SuperlativeProperty = Literal[
    "leftmost", "rightmost", "frontmost", "backmost",  # frontmost = closest to the speaker
    "nearest", "farthest",  # to the speaker ("the one closest to me")
    "biggest", "smallest", "tallest", "shortest", "longest",
]

Status = Literal["ok", "ambiguous", "rejected"]


@dataclass(frozen=True)
class NounPhrase:
    """An object description: "the big red apple".

    ``head`` is the noun as said (English, or the Mandarin word);
    ``object_names`` are the library objects it grounds to, best first, with
    ``grounding_scores`` (s_sem of WSGS eq. 7, in [0, 1]) alongside. An empty
    ``object_names`` means "unknown object". ``colours`` are canonical English
    colour names ("red"); ``sizes`` are "big" / "small" / "tall" / "short" /
    "long". ``shapes`` are the shape classes said (``core.lexicon.SHAPES``: "round" is
    ("sphere", "cylinder"), any of which will do).
    """

    head: str
    colours: tuple[str, ...] = ()
    sizes: tuple[str, ...] = ()
    object_names: tuple[str, ...] = ()
    grounding_scores: tuple[float, ...] = ()
    words: str = ""
    shapes: tuple[str, ...] = ()
    at: tuple[float, float, float] | None = None
    # The objects the robot moved for this request and where it put them down (name, world m): the phrase
    # means none of them, seen there as what they are, however much they look like what was asked for.
    not_at: tuple[tuple[str, tuple[float, float, float]], ...] = ()

    @property
    def unlisted(self) -> bool:
        """The phrase may mean an object the library has no model of: it names no kind of object
        ("the blue thing", "the round one") or only a shape ("the cylinder")."""
        return self.head in WILDCARD_HEADS_EN | WILDCARD_HEADS_ZH or (bool(self.shapes) and not self.object_names)

    @property
    def object_name(self) -> str | None:
        """The best library match, or None if the noun matched nothing."""
        return self.object_names[0] if self.object_names else None


@dataclass(frozen=True)
class Relation:
    """A spatial relation of the target to a reference object ("left of the mug")."""

    kind: RelationKind
    reference: NounPhrase
    # Only for "between": the second reference object.
    reference2: NounPhrase | None = None
    words: str = ""


@dataclass(frozen=True)
class Selector:
    """Picks one of several matching objects: an ordinal or a superlative."""

    kind: Literal["ordinal", "superlative"]
    index: int | None = None  # 1-based, for ordinals
    direction: Direction | None = None  # for ordinals
    superlative: SuperlativeProperty | None = None  # for superlatives
    words: str = ""


@dataclass(frozen=True)
class Destination:
    """Where to put the object for ``place`` / ``give``.

    ``reference`` is None when the destination is the speaker ("in front of
    me", "给我"), in which case ``kind`` is relative to the speaker's side of
    the table.
    """

    kind: RelationKind
    reference: NounPhrase | None = None
    words: str = ""
    # Only for "between": the second reference object (optional, added by language).
    reference2: NounPhrase | None = None


@dataclass(frozen=True)
class Command:
    """A parsed command. ``status`` is "ok", "ambiguous" (ask back) or "rejected".

    ``message`` explains a non-ok status in a sentence a user can act on
    ("I don't know 'teapot'; closest: cup, mug, bottle").
    """

    action: Action
    target: NounPhrase
    relation: Relation | None = None
    selector: Selector | None = None
    destination: Destination | None = None
    language: Literal["en", "zh"] = "en"
    text: str = ""
    status: Status = "ok"
    message: str = ""
    keywords: tuple[str, ...] = field(default_factory=tuple)
    # Objects the target must not be. Each is a full description: an elliptic "one" has already
    # inherited the target's noun ("the apple, not the red one" excludes the red apple). Perception
    # removes every proposal that matches one before it decides which object is meant.
    exclusions: tuple[NounPhrase, ...] = ()
    # Whether an action word was said: "now the banana" was not, and a session's follow-up reading lets
    # it take the previous command's action and destination.
    action_said: bool = True

    def noun_phrases(self) -> tuple[NounPhrase, ...]:
        """Every object the command names: the target, the relation's and the destination's references,
        and the exclusions (an excluded object the library lacks is as unknown as any other: it may
        be a misheard name of one that is in view)."""
        phrases = [self.target, *self.exclusions]
        for part in (self.relation, self.destination):
            if part is not None:
                phrases += [np_ for np_ in (part.reference, part.reference2) if np_ is not None]
        return tuple(phrases)

    def to_dict(self) -> dict:
        return asdict(self)


def slot_key(command: Command | None) -> tuple:
    """What a command asks for, without its words: two readings with the same key act alike."""
    if command is None:
        return ("none",)
    t, rel, sel, dest = command.target, command.relation, command.selector, command.destination
    return (
        command.status, command.action, t.object_names, tuple(sorted(t.colours)), tuple(sorted(t.sizes)),
        tuple(sorted(t.shapes)),
        (rel.kind, rel.reference.object_names, rel.reference2.object_names if rel.reference2 else None) if rel else None,
        (sel.kind, sel.index, sel.direction, sel.superlative) if sel else None,
        (dest.kind, dest.reference.object_names if dest.reference else None) if dest else None,
        # "the apple, not the red one" and "the apple, the red one" have the same target noun: the
        # exclusions are what tells them apart (the first must never be taken for the second).
        tuple(sorted((e.object_names, tuple(sorted(e.colours)), tuple(sorted(e.sizes)), tuple(sorted(e.shapes)))
                     for e in command.exclusions)),
    )
