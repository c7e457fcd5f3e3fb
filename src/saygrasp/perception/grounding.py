"""Grounding: what a noun phrase of the command says about each proposal.

  s_sem  = sum_o P(o | m) * grounding(o)   (the phrase's object words vs. the object's names)
           + P(unknown | m), the reject slot, for a phrase that may mean an object the library has
           no model of ("the blue thing", "the cylinder": ``NounPhrase.unlisted``), when the
           proposal looks like an object at all; times the shape agreement when a shape was said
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
from saygrasp.perception.shape import object_like, shape_agreement

# What the best grounded object index of a proposal is when the reject slot wins: ``len(names)``.
UNKNOWN = "unknown"
# What an object with no model scores on shape and on colour where the command says neither: no evidence either way.
NO_MODEL_FIT = 0.5


def grounding(np_: NounPhrase, names: list[str]) -> NDArray[np.float64]:
    """g(o): the command's grounding score for each library object (0 if not named); a shape noun
    ("the cylinder") names every object, its shape deciding."""
    if np_.shapes and not np_.object_names:
        return np.ones(len(names))
    g = np.zeros(len(names))
    scores = list(np_.grounding_scores) or [1.0] * len(np_.object_names)
    for name, s in zip(np_.object_names, scores):
        if name in names:
            g[names.index(name)] = max(g[names.index(name)], float(s))
    return g


def phrase_scores(np_: NounPhrase, P: NDArray, names: list[str], obs: list[Observed]) -> tuple[NDArray, NDArray, NDArray]:
    """s_sem, s_appe and the best grounded object index for each proposal and one noun phrase
    (``len(names)`` for an object the library has no model of: ``with_unknown`` extends a table)."""
    n_o = len(names)
    g = grounding(np_, names)
    per_object = P[:, :n_o] * g[None, :]
    unknown = np.zeros(len(P))
    if np_.unlisted:
        unknown = P[:, n_o] * np.array([object_like(o) for o in obs], dtype=float)
    s_sem = per_object.sum(axis=1) + unknown
    best_obj = np.argmax(np.column_stack([per_object + 1e-6 * g[None, :], unknown]), axis=1)
    s_sem = s_sem * shape_fit(np_, obs)
    if np_.colours:
        s_appe = np.array([commanded_colour_score(o, np_.colours) for o in obs])
    else:
        s_appe = np.full(len(obs), np.nan)  # filled by the caller from the colour prior
    return s_sem, s_appe, best_obj


def with_unknown(table: NDArray, value: float = NO_MODEL_FIT) -> NDArray:
    """A (proposals, objects) shape or colour table with a column for "no library object" (index ``len(names)``)."""
    return np.column_stack([table, np.full(len(table), value)])


def shape_fit(np_: NounPhrase, obs: list[Observed]) -> NDArray[np.float64]:
    """(proposals,) how well each proposal has the shape the phrase says (1 where it says none)."""
    if not np_.shapes:
        return np.ones(len(obs))
    return np.array([shape_agreement(o.shape, np_.shapes) if o.shape is not None else 1.0 for o in obs])
