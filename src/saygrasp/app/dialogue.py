"""The dialogue of a session: what was asked, and how the next utterance answers it.

When a command is asked back ("which red apple?"), the session keeps the pending ``Command`` and the
candidates perception saw (observed centroids, best first). The next utterance is then read as an
answer, by one mechanism: the answer is parsed as a noun-phrase refinement ("the left one", "the red
one", "the one behind the bowl", "左边的那个") and its colours, sizes, selector and relation are merged
into the pending target; the merged command is run again on a fresh view. "yes" (the best candidate)
and "no, the other one" (the candidate that is not the best) name a candidate, and are turned into the
same refinement: the superlative ("leftmost", "frontmost", ...) that singles that candidate out by
where it was seen ("yes" to "do you mean the yellow banana?" takes the colour offered). "cancel" / "no" drop the question; nothing moves.

Nothing here moves the arm or reads the simulator: this module only rewrites commands.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.command import Command, Selector
from saygrasp.core.lexicon import ELLIPTIC_HEADS  # an elliptic answer inherits the pending target's noun
from saygrasp.core.spatial import SpeakerFrame

CANCEL_WORDS = frozenset({"cancel", "never mind", "nevermind", "forget it", "取消", "算了"})
YES_WORDS = frozenset({"yes", "yeah", "yep", "ok", "okay", "sure", "that one", "是", "是的", "对", "好", "好的"})
NO_WORDS = frozenset({"no", "nope", "不", "不是", "不要"})
_OTHER = re.compile(r"\b(the )?other( one)?\b|另一个|另外一个|别的")
# A candidate is singled out along a direction only when it is this much further than every other one (m).
MIN_SEPARATION_M = 0.02


@dataclass(frozen=True)
class Candidate:
    """One object the question was about: its proposal index in that view and where it was seen."""

    proposal: int
    position: NDArray[np.float64]  # world centroid of its observed points


@dataclass(frozen=True)
class Pending:
    """A question waiting for its answer."""

    command: Command
    question: str
    candidates: tuple[Candidate, ...] = ()  # best first
    seen_colours: tuple[str, ...] = ()  # "I see no blue banana, but a yellow one": the colours offered


@dataclass(frozen=True)
class Reading:
    """How the session reads one utterance: ``kind`` "command" (run ``command``; ``answer`` when it
    answered the pending question), "cancel" (drop the question, move nothing) or "unclear" (ask
    ``message``, the question stays)."""

    kind: Literal["command", "cancel", "unclear"]
    command: Command | None = None
    answer: bool = False
    message: str = ""


def normalise(text: str) -> str:
    return " ".join(text.strip().lower().rstrip(".!?。！？").replace(",", " ").replace("，", " ").split())


def is_cancel(text: str) -> bool:
    return normalise(text) in CANCEL_WORDS


class Dialogue:
    """The pending question (at most one) and how answers resolve it."""

    def __init__(self, speaker: SpeakerFrame | None = None) -> None:
        self.speaker = speaker or SpeakerFrame()
        self.pending: Pending | None = None

    def ask(self, command: Command, question: str, candidates: Sequence[Candidate] = (),
            seen_colours: Sequence[str] = ()) -> None:
        self.pending = Pending(command, question, tuple(candidates), tuple(seen_colours))

    def clear(self) -> None:
        self.pending = None

    def read(self, text: str, parsed: Command) -> Reading:
        """Read ``text`` (``parsed`` is its own parse) against the pending question, if any."""
        words = normalise(text)
        if words in CANCEL_WORDS:
            return Reading("cancel")
        pending = self.pending
        if pending is None:
            if words in YES_WORDS or words in NO_WORDS or _OTHER.search(words):
                return Reading("unclear", message="there is no question to answer; say a command, e.g. "
                                                  "'pick up the red apple'")
            return Reading("command", parsed)
        if words in NO_WORDS:
            return Reading("cancel")
        if words in YES_WORDS and len(pending.seen_colours) == 1:  # "do you mean the yellow banana?" "yes"
            target = replace(pending.command.target, colours=pending.seen_colours)
            return Reading("command", replace(pending.command, target=target, text=f"{pending.command.text} / {text}"),
                           answer=True)
        if _OTHER.search(words) or words in YES_WORDS:
            which = 0 if words in YES_WORDS else 1
            if len(pending.candidates) <= which or (which == 1 and len(pending.candidates) > 2):
                return Reading("unclear", message=f"which one do you mean? {pending.question}")
            selector = self._singling_out(pending.candidates, which)
            if selector is None:
                return Reading("unclear", message="I cannot tell those apart by where they are; say which one, "
                                                  "e.g. 'the one next to the mug'")
            return Reading("command", merge(pending.command, replace(parsed, selector=selector,
                                                                     relation=None), text), answer=True)
        if parsed.target.head in ELLIPTIC_HEADS or not parsed.target.head:
            if parsed.status == "rejected":
                return Reading("unclear", message=parsed.message)
            return Reading("command", merge(pending.command, parsed, text), answer=True)
        return Reading("command", parsed)  # a new command: the question is dropped

    def _singling_out(self, candidates: Sequence[Candidate], which: int) -> Selector | None:
        """The superlative that picks ``candidates[which]`` out of all of them by where it was seen."""
        points = np.array([c.position for c in candidates], dtype=float)
        best: tuple[float, str] | None = None
        for score, high, low in ((self.speaker.leftness(points), "leftmost", "rightmost"),
                                 (self.speaker.frontness(points), "frontmost", "backmost")):
            others = np.delete(score, which)
            for gap, name in ((score[which] - others.max(), high), (others.min() - score[which], low)):
                if gap > MIN_SEPARATION_M and (best is None or gap > best[0]):
                    best = (float(gap), name)
        if best is None:
            return None
        return Selector(kind="superlative", superlative=best[1], words=best[1])  # type: ignore[arg-type]


def merge(pending: Command, answer: Command, text: str) -> Command:
    """The pending command refined by an answer: the answer's colours, sizes, shapes, selector and relation
    (where it has them) on the pending target; action, noun and destination stay the pending ones."""
    target = replace(pending.target,
                     colours=answer.target.colours or pending.target.colours,
                     sizes=answer.target.sizes or pending.target.sizes,
                     shapes=answer.target.shapes or pending.target.shapes)
    status = "ambiguous" if answer.status == "ambiguous" else "ok"
    return replace(pending, target=target, selector=answer.selector or pending.selector,
                   relation=answer.relation or pending.relation, status=status,
                   message=answer.message if status != "ok" else "",
                   text=f"{pending.text} / {text}", exclusions=pending.exclusions + answer.exclusions)
