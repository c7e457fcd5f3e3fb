"""Why the best candidate is asked about instead of taken: the command does not single it out, or what
the camera sees says it is something else."""

from __future__ import annotations

from saygrasp.core.command import Command
from saygrasp.perception.grounding import UNKNOWN
from saygrasp.perception.matching import MatchOutcome
from saygrasp.perception.result import ProposalVerdict
from saygrasp.perception.templates import TemplateBank

# A candidate that recognition takes for another listed object this many times more than for the named one,
# and whose points that object's model explains at least as well, is that other object as far as the
# camera can tell: asked about, never taken (set by hand; a white widget 0.69 / 0.31 was taken for a
# white gewgaw whose own blue-capped top failed the colour). decide._explains_better is the second test.
LOOKS_OTHER_RATIO = 2.0


def looks_like_another(command: Command, verdict: ProposalVerdict) -> str:
    """The other listed object the chosen candidate looks like (``LOOKS_OTHER_RATIO``); "" when none.
    A phrase that names no kind ("the white thing") may mean any object, so it never asks this."""
    other = verdict.best_object
    if command.target.unlisted or other == UNKNOWN or other in command.target.object_names:
        return ""
    if verdict.best_object_probability < LOOKS_OTHER_RATIO * max(verdict.s_sem, 1e-9):
        return ""
    return other


def is_wildcard(command: Command, bank: TemplateBank) -> bool:
    """The target may be any library object ("anything", "the red one", "the cylinder")."""
    if command.target.shapes and not command.target.object_names:
        return True
    names = set(bank.names())
    return len(names) > 1 and names <= set(command.target.object_names)


def indistinguishable(command: Command, m: MatchOutcome, verdicts: list[ProposalVerdict], best: int, runner: int,
                 best_score: float, runner_score: float, target_object: str) -> bool:
    """Two instances of the same object that the command cannot tell apart ("the red apple", two red apples).

    Their scores may still differ (one is seen more fully, so its shape fits
    better), but nothing the user said prefers it: ask back instead of guessing.
    A relation or a selector ("left of the mug", "the second", "the biggest")
    is what tells them apart, so then the ranking stands.
    """
    if command.relation is not None or command.selector is not None:
        return False
    if m.target_object_per_proposal[runner] != target_object:
        return False
    appe = {v.proposal_index: v.s_appe for v in verdicts}
    return appe.get(runner, 0.0) >= 0.8 * appe.get(best, 0.0) and runner_score >= 0.85 * best_score
