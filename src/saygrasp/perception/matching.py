"""The matching score of WSGS eq. 5-7 for every proposal against every library object.

Recognition first (``recognition``): each proposal against every library object by shape and
colour, giving P(o | m) with a reject slot. Then each proposal is scored against the command
(eq. 7):
  s_sem     = sum_o P(o | m) * grounding(o)   (``grounding``: the target words vs. the object's names)
  s_appe    = eq. 5: region-weighted share of the proposal's pixels whose colour is the commanded
              colour, else the recognised object's colours (``grounding``, ``observed``)
  s_geo     = the geometric score against the target object, times r_vis in eq. 7
  s_context = eq. 6 for a relation, or 1 for the candidate an ordinal / superlative / size word
              selects (``context``)

Exclusions ("the apple, not the red one") are constraints, not scores: every
proposal that matches one (``excluded_proposals``) leaves the candidate set
before ordinals, superlatives and the ambiguity decision see it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.command import Command
from saygrasp.core.spatial import SpeakerFrame
from saygrasp.perception.context import (
    SIZE_TO_SUPERLATIVE,
    relation_context,
    selector_context,
    selector_superlative,
    superlative_key,
)
from saygrasp.perception.grounding import UNKNOWN, grounding, phrase_scores, shape_fit, with_unknown
from saygrasp.perception.observed import Observed, describe
from saygrasp.perception.recognition import (
    commanded_colour_score,
    likelihood,
    recognise,
    shape_tables,
)
from saygrasp.perception.result import MatchScore, Proposal, ProposalVerdict
from saygrasp.perception.templates import TemplateBank

VERIFIED_SEM_CAP = 0.6
VERIFIED_FLOOR = 0.6
VERIFIED_MIN_PIXELS = 50  # fewer observed pixels than this are no evidence (a pen in view has 65 or more)


@dataclass(frozen=True)
class MatchOptions:
    sigma_context_m: float = 0.15  # eq. 6
    reject_likelihood: float = 0.03  # "none of the library objects"
    recognition_temperature: float = 0.25
    max_pixels: int = 500  # pixels per proposal used as appearance "patches"
    candidate_margin: float = 0.35  # share of the best s_sem a candidate for ordinals needs
    # Counting also takes proposals the named object explains nearly as well as their best
    # guess (a white mug whose best guess is a wide box is still one of the mugs to count).
    plausible_ratio: float = 0.9  # likelihood of the named object / the proposal's best likelihood
    plausible_geo: float = 0.3  # and the named object's shape must fit this much
    relation_floor: float = 0.1  # the best candidate's eq. 6 context below this: no candidate holds the relation
    # A proposal is the excluded object when it looks like it this much (s_sem) and, when the exclusion
    # says a colour, has it this much (eq. 5). Both are below the target's own bars (0.25, 0.35): when
    # unsure whether a proposal is what must not be taken, it is left out.
    exclude_semantic: float = 0.2
    exclude_colour: float = 0.3


@dataclass(frozen=True)
class MatchOutcome:
    scores: tuple[MatchScore, ...]
    verdicts: tuple[ProposalVerdict, ...]
    target_object_per_proposal: tuple[str, ...]
    problem: str  # non-empty when the command cannot be satisfied in this view
    candidate_indices: tuple[int, ...]
    w_context: float
    grounding_of_target: dict[str, float]
    observed: list[Observed]
    shape_colour: tuple[NDArray, NDArray]  # (geo, colour prior), (proposals, objects)
    excluded: tuple[bool, ...] = ()  # per proposal: it matches one of the command's exclusions


def excluded_proposals(command: Command, P: NDArray, names: list[str], obs: list[Observed], colp: NDArray,
                       proposals: list[Proposal], speaker: SpeakerFrame, o: MatchOptions) -> NDArray[np.bool_]:
    """(proposals,) True where a proposal matches an exclusion: the same object (s_sem) and, if said,
    its colour; with a size word ("not the big one") the one that size selects among those matching."""
    out = np.zeros(len(proposals), dtype=bool)
    for ex in command.exclusions:
        e_sem, e_appe, _ = phrase_scores(ex, P, names, obs)
        hit = e_sem >= o.exclude_semantic
        if ex.colours:
            hit &= e_appe >= o.exclude_colour
        idx = np.flatnonzero(hit)
        if ex.sizes and len(idx) >= 2:
            sup = SIZE_TO_SUPERLATIVE.get(ex.sizes[0])
            if sup is not None:
                keys = np.array([superlative_key(sup, proposals[i], obs[i], speaker) for i in idx])
                hit = np.zeros_like(hit)
                # Ties within 15 % of the size are both left out: which one is "the big one" is not clear.
                hit[idx[keys >= keys.max() - 0.15 * abs(keys.max())]] = True
        out |= hit
    return out


def match(
    proposals: list[Proposal],
    bank: TemplateBank,
    command: Command,
    speaker: SpeakerFrame,
    rng: np.random.Generator,
    camera_world: NDArray,
    table_normal: NDArray,
    options: MatchOptions | None = None,
    verified: dict[int, float] | None = None,
    observed: list[Observed] | None = None,
    shape_colour: tuple[NDArray, NDArray] | None = None,
) -> MatchOutcome:
    """Score every proposal; ``verified`` maps proposal index -> registration score of the target model."""
    o = options or MatchOptions()
    names = bank.names()
    tpls = [bank[n] for n in names]
    obs = observed if observed is not None else [describe(p, rng, o.max_pixels, camera_world, table_normal) for p in proposals]
    n_p = len(proposals)
    # A second pass (after verification) reuses the first's tables.
    geo, colp = shape_colour if shape_colour is not None else shape_tables(proposals, obs, tpls)
    like = likelihood(geo, colp)
    P = recognise(like, o.reject_likelihood, o.recognition_temperature)

    t_sem, t_appe, t_obj = phrase_scores(command.target, P, names, obs)
    t_geo = with_unknown(geo)[np.arange(n_p), t_obj]
    g_t = grounding(command.target, names)
    _credit_verified(verified or {}, proposals, t_sem, t_geo, g_t, t_obj, shape_fit(command.target, obs))
    no_colour = np.isnan(t_appe)
    t_appe[no_colour] = with_unknown(colp)[np.arange(n_p), t_obj][no_colour]

    excluded = np.zeros(n_p, dtype=bool)
    candidates: list[int] = []
    if n_p:
        excluded = excluded_proposals(command, P, names, obs, colp, proposals, speaker, o)
        candidates = _candidates(command, t_sem, t_appe, like, geo, g_t, excluded, o)

    s_ctx = np.zeros(n_p)
    w_ctx = 0.0
    problem = ""
    rel = command.relation
    if rel is not None and n_p:
        w_ctx = 1.0
        s_ctx, problem = relation_context(rel, proposals, P, names, obs, colp, candidates, speaker,
                                          o.sigma_context_m, o.relation_floor)
    sup = selector_superlative(command)
    if sup is not None and n_p:
        ctx_sel, counted = selector_context(command, sup, candidates, s_ctx, t_sem, t_appe, excluded, proposals, obs, speaker)
        problem = problem or counted
        s_ctx = ctx_sel if rel is None else s_ctx * ctx_sel
        w_ctx = 1.0

    r_vis = np.array([p.r_vis for p in proposals])
    scores = _score_table(command, obs, names, P, g_t, colp, geo, s_ctx, w_ctx, r_vis)
    verdicts = _verdicts(names, P, t_sem, t_appe, t_geo, s_ctx, w_ctx, r_vis)
    return MatchOutcome(
        scores, verdicts, tuple([*names, UNKNOWN][j] for j in t_obj), problem, tuple(candidates), w_ctx, {n: float(g) for n, g in zip(names, g_t)}, obs, (geo, colp),
        tuple(bool(x) for x in excluded),
    )


def _credit_verified(verified: dict[int, float], proposals: list[Proposal], t_sem: NDArray, t_geo: NDArray,
                     g_t: NDArray, t_obj: NDArray, shaped: NDArray) -> None:
    """Raise s_sem and s_geo (in place) of the proposals the target model was registered to (s_sem
    no higher than the shape said allows: ``shaped``, per proposal)."""
    for i, score in verified.items():
        if t_obj[i] >= len(g_t):  # no model was registered to an object the library lacks
            continue
        # Registration says "the target model explains these points". Measured here: the
        # right model scores 0.9-1.0, wrong ones 0.2-0.75 (a small cube half-fits an apple),
        # so only the part above VERIFIED_FLOOR counts, and it stays capped below a
        # confident recognition (a cup's points also fit a mug model).
        evidence = float(np.clip((score - VERIFIED_FLOOR) / (0.95 - VERIFIED_FLOOR), 0.0, 1.0))
        if proposals[i].n_pixels < VERIFIED_MIN_PIXELS:
            # Any model "explains" a sliver: 32 pixels of a sponge peeking between two others
            # registered as a whole sponge and was counted as the backmost one.
            evidence = 0.0
        t_sem[i] = max(t_sem[i], VERIFIED_SEM_CAP * g_t[t_obj[i]] * evidence * shaped[i])
        t_geo[i] = max(t_geo[i], evidence)


def _candidates(command: Command, t_sem: NDArray, t_appe: NDArray, like: NDArray, geo: NDArray, g_t: NDArray,
                excluded: NDArray, o: MatchOptions) -> list[int]:
    """The proposals that may be the target (those ordinals, superlatives and relations rank)."""
    cand_ok = (t_sem >= o.candidate_margin * max(t_sem.max(), 1e-9)) & (t_sem > 0.2)
    if command.target.colours:
        cand_ok &= t_appe > 0.35
    cand_ok &= ~excluded
    candidates = [int(i) for i in np.flatnonzero(cand_ok)]
    if command.selector is not None or command.target.sizes:
        named = g_t > 0
        if named.any():
            like_named = (like[:, named] * g_t[None, named]).max(axis=1)
            geo_named = geo[:, named].max(axis=1)
            plaus = (like_named >= o.plausible_ratio * like.max(axis=1)) & (geo_named >= o.plausible_geo) & (t_sem > 0.08)
            if command.target.colours:
                plaus &= t_appe > 0.35
            plaus &= ~excluded
            candidates = sorted(set(candidates) | {int(i) for i in np.flatnonzero(plaus)})
    return candidates


def _score_table(command: Command, obs: list[Observed], names: list[str], P: NDArray, g_t: NDArray, colp: NDArray,
                 geo: NDArray, s_ctx: NDArray, w_ctx: float, r_vis: NDArray) -> tuple[MatchScore, ...]:
    """Eq. 7 for every proposal against every library object."""
    scores = []
    for i in range(len(r_vis)):
        said = commanded_colour_score(obs[i], command.target.colours) if command.target.colours else None
        for j, n in enumerate(names):
            s_sem_ij = float(P[i, j] * g_t[j])
            s_appe_ij = float(said) if said is not None else float(colp[i, j])
            tot = (s_sem_ij + s_appe_ij + w_ctx * s_ctx[i] + r_vis[i] * geo[i, j]) / (2 + w_ctx + r_vis[i])
            scores.append(MatchScore(i, n, s_sem_ij, s_appe_ij, float(geo[i, j]), float(s_ctx[i]), float(r_vis[i]), float(tot)))
    return tuple(scores)


def _verdicts(names: list[str], P: NDArray, t_sem: NDArray, t_appe: NDArray, t_geo: NDArray, s_ctx: NDArray,
              w_ctx: float, r_vis: NDArray) -> tuple[ProposalVerdict, ...]:
    """Eq. 7 for every proposal against the command's target, with its best guess of what it is."""
    n_o = len(names)
    total = (t_sem + t_appe + w_ctx * s_ctx + r_vis * t_geo) / (2 + w_ctx + r_vis)
    return tuple(
        ProposalVerdict(
            i,
            names[int(np.argmax(P[i, :n_o]))] if P[i, :n_o].max() > P[i, n_o] else "unknown",
            float(P[i, :n_o].max()),
            float(t_sem[i]),
            float(t_appe[i]),
            float(t_geo[i]),
            float(s_ctx[i]),
            float(r_vis[i]),
            float(total[i]),
        )
        for i in range(len(t_sem))
    )
