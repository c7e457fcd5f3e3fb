"""Grounding: what a noun phrase of the command says about each proposal.

  s_sem  = sum_o P(o | m) * grounding(o)   (the phrase's object words vs. the object's names)
  s_appe = eq. 5: region-weighted share of the proposal's pixels whose colour (CIELAB,
           shading tolerant) is the said colour; without a colour word the caller fills it
           from the recognised object's colours
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.command import NounPhrase
from saygrasp.perception.observed import Observed
from saygrasp.perception.recognition import commanded_colour_score


def grounding(np_: NounPhrase, names: list[str]) -> NDArray[np.float64]:
    """g(o): the command's grounding score for each library object (0 if not named)."""
    g = np.zeros(len(names))
    scores = list(np_.grounding_scores) or [1.0] * len(np_.object_names)
    for name, s in zip(np_.object_names, scores):
        if name in names:
            g[names.index(name)] = max(g[names.index(name)], float(s))
    return g


def phrase_scores(np_: NounPhrase, P: NDArray, names: list[str], obs: list[Observed]) -> tuple[NDArray, NDArray, NDArray]:
    """s_sem, s_appe and the best grounded object index for each proposal and one noun phrase."""
    g = grounding(np_, names)
    s_sem = P[:, : len(names)] @ g
    best_obj = np.argmax(P[:, : len(names)] * g[None, :] + 1e-6 * g[None, :], axis=1)
    if np_.colours:
        s_appe = np.array([commanded_colour_score(o, np_.colours) for o in obs])
    else:
        s_appe = np.full(len(obs), np.nan)  # filled by the caller from the colour prior
    return s_sem, s_appe, best_obj
