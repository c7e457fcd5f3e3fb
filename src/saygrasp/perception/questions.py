"""What a question back says: the candidates left to choose from ("the green apple or the red one?"), and
the colours the named object is seen in when it is not seen in the one said ("do you mean the white mug?")."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.command import Command
from saygrasp.perception.colour import canonical, similarity_to_rgb
from saygrasp.perception.grounding import UNKNOWN
from saygrasp.perception.matching import MatchOutcome
from saygrasp.perception.result import Proposal, ProposalVerdict
from saygrasp.perception.shape import describe_unlisted
from saygrasp.perception.templates import ObjectTemplate, TemplateBank

# Options offered for "the yellow thing" are named as the library object only when recognition is this sure.
SAY_GUESS_ABOVE = 0.5


def options_said(order: NDArray[np.int64], ok: NDArray[np.bool_], proposals: list[Proposal], m: MatchOutcome,
             bank: TemplateBank, unlisted: bool = False) -> tuple[str, ...]:
    """The remaining candidates as "the green apple", best first; a description seen more than once
    says so ("the green apple (2 of them)"), and counts as that many options."""
    out: list[str] = []
    for i in (int(k) for k in order):
        if not ok[i]:
            continue
        v = m.verdicts[i]
        name = v.best_object if v.best_object != UNKNOWN else m.target_object_per_proposal[i]
        # A guess at what it is that recognition does not back is not said to the person: what is seen is.
        seen = describe_unlisted(m.observed[i])
        if name == UNKNOWN or (unlisted and v.best_object_probability < SAY_GUESS_ABOVE):
            text = seen
        else:
            tpl = bank[name]
            col = tpl.colour_names[nearest_declared_colour(proposals[i].lab, tpl)] if tpl.colour_names else ""
            # "the grey remote" for a yellow banana the library lacks: say what is seen.
            text = seen if unlisted and col and col not in seen.split() else f"the {col} {name.replace('_', ' ')}".replace("  ", " ")
        out.append(text)
    counts = {t: out.count(t) for t in out}
    return tuple(t if n == 1 else f"{t} ({n} of them)" for t, n in counts.items())


def nearest_declared_colour(lab: NDArray[np.float64], tpl: ObjectTemplate) -> int:
    """Index of the library colour of ``tpl`` that the observed points look most like."""
    return int(np.argmax([float(similarity_to_rgb(lab, c).mean()) for c in tpl.colour_rgbs]))


def other_colours(command: Command, m: MatchOutcome, verdicts: list[ProposalVerdict], proposals: list[Proposal],
                   bank: TemplateBank, min_semantic: float) -> tuple[str, ...]:
    """The colours (of those the library gives the object) in which the named object is seen,
    when it is not seen in the colour the command said."""
    found: list[str] = []
    for v in verdicts:
        name = m.target_object_per_proposal[v.proposal_index]
        if v.s_sem < min_semantic or v.best_object != name or name not in command.target.object_names \
                or (m.excluded and m.excluded[v.proposal_index]):
            continue
        tpl = bank[name]
        if not tpl.colour_names:
            continue
        found.append(tpl.colour_names[nearest_declared_colour(proposals[v.proposal_index].lab, tpl)])
    said = {canonical(c) for c in command.target.colours}
    return tuple(sorted(set(found) - said))
