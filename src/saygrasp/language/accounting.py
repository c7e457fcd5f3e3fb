"""Every content word of a command is used by the parse, or the command is asked back.

A parser that meets a word it has no slot for must not drop it: "the left one
on the right" read as "the leftmost one" acts on half of what was said, and
"the big small cup" is no cup anyone can point at. Each parser lists the
content words of the part of the text it read the command from (colours,
sizes, shapes, sides, ordinals, superlatives, object nouns and unknown words; never
fillers, verbs or function words) as ``ContentWord``s; ``unexplained_issue``
checks them against the finished ``Command``. A word is explained when the
command holds its meaning (the colour in a noun phrase, the side in the
selector or a relation, the ordinal's index) or when it is one of the words a
part of the command was read from. Contradictions are named as such.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from typing import Literal

from saygrasp.core.command import Command, NounPhrase
from saygrasp.core.lexicon import SIDE_SUPERLATIVES

Kind = Literal["colour", "size", "shape", "side", "ordinal", "superlative", "noun"]


@dataclass(frozen=True)
class ContentWord:
    """A word of the command that must be used: its text as said, its kind and its meaning
    (canonical colour / size, the shape classes it allows ("sphere cylinder"), side "left", ordinal
    index, superlative property, or the noun)."""

    text: str
    kind: Kind
    value: str | int = ""
    joined: bool = False  # a colour joined to the one before by "and" (a two-coloured object)


_SIDE_RELATION = {"left": "left_of", "right": "right_of", "front": "in_front_of", "back": "behind"}
_OPPOSITE_SIDE = {"left": "right", "right": "left", "front": "back", "back": "front"}
_SIZE_SUPERLATIVE = {"big": "biggest", "small": "smallest", "tall": "tallest", "short": "shortest", "long": "longest"}
# Sizes that cannot describe one object together ("the big small cup").
_OPPOSITE_SIZES = (frozenset({"big", "small"}), frozenset({"tall", "short"}), frozenset({"long", "short"}))
_OPPOSITE_SUPERLATIVE = {"biggest": "small", "smallest": "big", "tallest": "short", "shortest": "tall", "longest": "short"}


def _phrases(c: Command) -> list[NounPhrase]:
    return [np_ for np_ in c.noun_phrases() if np_.head or np_.words]


def _used_tokens(c: Command) -> Counter:
    """The words that parts of the command were read from (each occurrence explains one said word)."""
    strings = [s for np_ in _phrases(c) for s in (np_.words or np_.head,)]
    for part in (c.relation, c.destination, c.selector):
        if part is not None:
            strings.append(part.words)
    tokens: Counter = Counter()
    for s in strings:
        tokens.update(s.split() if c.language == "en" else [s])
    return tokens


def _explained_by_meaning(w: ContentWord, c: Command) -> bool:
    nps = _phrases(c)
    sel = c.selector
    kinds = {part.kind for part in (c.relation, c.destination) if part is not None}
    if w.kind == "colour":
        return any(w.value in np_.colours for np_ in nps)
    if w.kind == "shape":
        return any(set(str(w.value).split()) & set(np_.shapes) for np_ in nps)
    if w.kind == "size":
        return any(w.value in np_.sizes for np_ in nps) or (sel is not None and sel.superlative == _SIZE_SUPERLATIVE.get(str(w.value)))
    if w.kind == "side":
        # "the last apple on the right" counts from the other side: the parser reversed the direction.
        last = sel is not None and sel.kind == "ordinal" and sel.words == "last" and sel.direction == _OPPOSITE_SIDE.get(str(w.value))
        return (sel is not None and (sel.direction == w.value or sel.superlative == SIDE_SUPERLATIVES.get(str(w.value)))) \
            or _SIDE_RELATION.get(str(w.value)) in kinds or last
    if w.kind == "ordinal":
        return sel is not None and sel.kind == "ordinal" and (sel.index == w.value or w.value == -1)
    if w.kind == "superlative":
        return (sel is not None and sel.superlative == w.value) or (w.value == "nearest" and "near" in kinds)
    if w.kind == "noun" and c.language == "zh":
        return any(str(w.value) in (np_.words + np_.head) for np_ in nps)
    return False


def _contradiction(c: Command, content: tuple[ContentWord, ...]) -> str | None:
    said = {w.value: w.text for w in content}
    joined = {w.value for w in content if w.kind == "colour" and w.joined}
    for np_ in _phrases(c):
        colours = list(dict.fromkeys(np_.colours))
        if len(colours) > 1 and not set(colours[1:]) <= joined:
            a, b = (said.get(x, x) for x in colours[:2])
            return f"I could not use '{a}' and '{b}' together: which colour do you mean?"
        for pair in _OPPOSITE_SIZES:
            if pair <= set(np_.sizes):
                a, b = (said.get(x, x) for x in sorted(pair))
                return f"I could not use '{a}' and '{b}' together: which size do you mean?"
    sel = c.selector
    if sel is not None and sel.superlative in _OPPOSITE_SUPERLATIVE and _OPPOSITE_SUPERLATIVE[sel.superlative] in c.target.sizes:
        size = _OPPOSITE_SUPERLATIVE[sel.superlative]
        return f"I could not use '{said.get(size, size)}' and '{sel.words}' together: which one do you mean?"
    return None


def unexplained_issue(c: Command, content: tuple[ContentWord, ...]) -> str | None:
    """The question to ask when a content word contradicts another or the command does not use it; else None."""
    if not content:
        return None
    contradiction = _contradiction(c, content)
    if contradiction:
        return contradiction
    used = _used_tokens(c)
    left: list[ContentWord] = []
    for w in content:
        if _explained_by_meaning(w, c):
            continue
        if used[w.text] > 0:
            used[w.text] -= 1
            continue
        left.append(w)
    if not left:
        return None
    for w in left:
        if w.kind == "side":
            other = _OPPOSITE_SIDE[str(w.value)]
            if any(x.kind == "side" and x.value == other and x not in left for x in content):
                said = next(x.text for x in content if x.kind == "side" and x.value == other)
                return f"I could not use '{said}' and '{w.text}' together: which side do you mean?"
    words = " and ".join(f"'{w}'" for w in dict.fromkeys(w.text for w in left))
    understood = _understood(c)
    return (f"I could not use {words} in this command (I understood: {understood}): "
            "say it again with one object and one way to find it, e.g. 'the red apple left of the mug'")


def _understood(c: Command) -> str:
    """What the command says, in its own words ("the cup on the plate")."""
    parts = [c.target.words or c.target.head]
    if c.selector is not None and c.selector.words not in parts[0].split():
        parts.append(c.selector.words)
    for part in (c.relation, c.destination):
        if part is not None and part.words:
            parts.append(part.words)
    parts += [f"not {e.words or e.head}" for e in c.exclusions]
    return " ".join(p for p in parts if p) or "nothing"
