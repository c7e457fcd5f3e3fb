"""Why the best candidate is asked about instead of taken: the command does not single it out, or what
the camera sees says it is something else."""

from __future__ import annotations

import math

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
# A candidate that recognition does not take for the named object, and that is the named object only because
# the named model's registration explains its points, must show at least this share of what that model would
# show (``ObjectPose.shown``): any model of the colour explains a fragment. The end of a black remote under a
# cereal box, recognised as a marker, registered as the phone asked for at 0.90 while showing 3 % of a phone,
# and the arm went for it. `scripts/fit_min_shown.py` on the dev runs of edb8446 (clutter_pile both arms,
# clutter_heap, unseen_mesh_pile Panda; AMD EPYC): the highest share that stops at most 5 % of the right
# choices that were lifted (0.365: 9 of 186), which stops 2 of the 4 wrong ones (0.10, 0.18).
MIN_SHOWN_UNRECOGNISED = 0.36


def looks_like_another(command: Command, verdict: ProposalVerdict) -> str:
    """The other listed object the chosen candidate looks like (``LOOKS_OTHER_RATIO``); "" when none.
    A phrase that names no kind ("the white thing") may mean any object, so it never asks this."""
    other = verdict.best_object
    if command.target.unlisted or other == UNKNOWN or other in command.target.object_names:
        return ""
    if verdict.best_object_probability < LOOKS_OTHER_RATIO * max(verdict.s_sem, 1e-9):
        return ""
    return other


def glimpsed(command: Command, verdict: ProposalVerdict, shown: float) -> bool:
    """Whether the candidate is too little of the named object to be taken for it (``MIN_SHOWN_UNRECOGNISED``):
    recognition takes it for something else and the view shows only a small part of the named model. A
    phrase that names no kind may mean any object, and one recognised as the named kind is known as that."""
    if command.target.unlisted or verdict.best_object in command.target.object_names or math.isnan(shown):
        return False
    return shown < MIN_SHOWN_UNRECOGNISED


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
