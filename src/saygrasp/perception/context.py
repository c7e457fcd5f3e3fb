"""The context score s_context of WSGS eq. 6-7: a relation to reference objects, or the
candidate an ordinal, superlative or size word selects.

A relation ("left of the mug", "between the cans") scores a Gaussian of the distance to the
best matching reference object times how well the direction holds, from 3D positions in the
``SpeakerFrame``; a selector gives 1 to the candidate it picks (and part of that to a close
runner-up, so that ties show as ambiguous).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.command import Command, Relation
from saygrasp.core.lexicon import SIDE_SUPERLATIVES
from saygrasp.core.spatial import SpeakerFrame
from saygrasp.perception.grounding import phrase_scores, with_unknown
from saygrasp.perception.observed import Observed
from saygrasp.perception.result import Proposal

SIZE_TO_SUPERLATIVE = {"big": "biggest", "large": "biggest", "small": "smallest", "little": "smallest", "tall": "tallest", "short": "shortest", "long": "longest"}


def _direction(kind: str, p: NDArray, k: NDArray, speaker: SpeakerFrame) -> float:
    soft = 0.01
    if kind in ("left_of", "right_of"):
        d = float(speaker.leftness(p[None])[0] - speaker.leftness(k[None])[0])
        d = d if kind == "left_of" else -d
        return float(1 / (1 + np.exp(-(d - 0.02) / soft)))
    if kind in ("in_front_of", "behind"):
        d = float(speaker.frontness(p[None])[0] - speaker.frontness(k[None])[0])
        d = d if kind == "in_front_of" else -d
        return float(1 / (1 + np.exp(-(d - 0.02) / soft)))
    if kind == "on":
        return float(np.exp(-0.5 * (np.linalg.norm(p[:2] - k[:2]) / 0.03) ** 2) * (p[2] > k[2]))
    return 1.0  # near: the distance term of eq. 6 says it all


def _between(p: NDArray, a: NDArray, b: NDArray) -> float:
    ab = b[:2] - a[:2]
    L = np.linalg.norm(ab) + 1e-9
    t = float((p[:2] - a[:2]) @ ab / L**2)
    perp = abs(float(np.cross(ab / L, p[:2] - a[:2])))
    inside = 1 / (1 + np.exp(-(min(t, 1 - t) - 0.05) / 0.03))
    return float(inside * np.exp(-0.5 * (perp / 0.08) ** 2))


def superlative_key(prop: str, p: Proposal, o: Observed, speaker: SpeakerFrame) -> float:
    c = p.centroid_world
    if prop == "leftmost":
        return float(speaker.leftness(c[None])[0])
    if prop == "rightmost":
        return -float(speaker.leftness(c[None])[0])
    if prop == "frontmost":
        return float(speaker.frontness(c[None])[0])
    if prop == "backmost":
        return -float(speaker.frontness(c[None])[0])
    if prop in ("nearest", "farthest"):
        d = float(np.linalg.norm(c[:2] - speaker.speaker_position[:2]))
        return -d if prop == "nearest" else d
    if prop in ("biggest", "smallest"):
        return o.volume_proxy if prop == "biggest" else -o.volume_proxy
    if prop in ("tallest", "shortest"):
        return o.top if prop == "tallest" else -o.top
    if prop == "longest":
        return float(o.footprint[0])
    raise ValueError(prop)


def relation_context(rel: Relation, proposals: list[Proposal], P: NDArray, names: list[str], obs: list[Observed],
                     colp: NDArray, candidates: list[int], speaker: SpeakerFrame, sigma_m: float,
                     relation_floor: float) -> tuple[NDArray, str]:
    """Eq. 6 for every proposal (sigma ``sigma_m``), and the problem when the reference is not seen."""
    n_p = len(proposals)
    s_ctx = np.zeros(n_p)
    problem = ""
    r_sem, r_appe, r_obj = phrase_scores(rel.reference, P, names, obs)
    colp_u = with_unknown(colp)
    r_appe[np.isnan(r_appe)] = colp_u[np.arange(n_p), r_obj][np.isnan(r_appe)]
    ref_w = r_sem * (0.3 + 0.7 * r_appe) if rel.reference.colours else r_sem
    if rel.kind == "between" and rel.reference2 is not None:
        r2_sem, r2_appe, r2_obj = phrase_scores(rel.reference2, P, names, obs)
        r2_appe[np.isnan(r2_appe)] = colp_u[np.arange(n_p), r2_obj][np.isnan(r2_appe)]
        ref2_w = r2_sem * (0.3 + 0.7 * r2_appe) if rel.reference2.colours else r2_sem
    if ref_w.max() < 0.05:
        problem = f"I cannot see the reference object '{rel.reference.words or rel.reference.head}'"
    ref_floor = max(0.05, 0.3 * ref_w.max())  # weak references count only when nothing better exists
    for i in range(n_p):
        best = 0.0
        ci = proposals[i].centroid_world
        for k in range(n_p):
            if k == i or ref_w[k] < ref_floor:
                continue
            ck = proposals[k].centroid_world
            if rel.kind == "between" and rel.reference2 is not None:
                for k2 in range(n_p):
                    if k2 in (i, k) or ref2_w[k2] < max(0.05, 0.3 * ref2_w.max()):
                        continue
                    c2 = proposals[k2].centroid_world
                    v = ref_w[k] * ref2_w[k2] * _between(ci, ck, c2)
                    best = max(best, float(v))
                continue
            d = np.linalg.norm(ci - ck)
            v = ref_w[k] / ref_w.max() * _direction(rel.kind, ci, ck, speaker) * np.exp(-0.5 * d**2 / sigma_m**2)
            best = max(best, float(v))
        s_ctx[i] = best
    # Eq. 6 is relative: the candidate that holds the relation best holds it. Its Gaussian
    # falls off with distance (sigma 0.15 m), so a can 20 cm behind the figure scored 0.27 and
    # lost to a nearer-looking can that is not behind it at all (0.00). Scale the candidates'
    # context so the best one gets 1 (only when one holds it at all).
    if candidates:
        top = float(s_ctx[candidates].max())
        if top >= relation_floor:
            s_ctx[candidates] = np.minimum(1.0, s_ctx[candidates] / top)
    return s_ctx, problem


def selector_superlative(command: Command) -> str | None:
    """The ranking an ordinal, superlative or size word asks for ("leftmost", "biggest"), if any."""
    sel = command.selector
    sup = None
    if sel is not None:
        sup = sel.superlative if sel.kind == "superlative" else SIDE_SUPERLATIVES.get(sel.direction or "left", "leftmost")
    elif command.target.sizes:
        sup = SIZE_TO_SUPERLATIVE.get(command.target.sizes[0])
    return sup


def selector_context(command: Command, sup: str, candidates: list[int], s_ctx: NDArray, t_sem: NDArray,
                     t_appe: NDArray, excluded: NDArray, proposals: list[Proposal], obs: list[Observed],
                     speaker: SpeakerFrame) -> tuple[NDArray, str]:
    """1 for the candidate the selector picks by ``sup`` (a close neighbour in the ranking partly),
    and the problem when fewer candidates are seen than it counts."""
    sel, rel = command.selector, command.relation
    n_p = len(proposals)
    problem = ""
    pool = candidates
    if rel is not None:  # "the second cup left of the bowl": rank those the relation allows
        pool = [i for i in candidates if s_ctx[i] > 0.3] or candidates
    ctx_sel = np.zeros(n_p)
    rank_index = (sel.index or 1) if (sel is not None and sel.kind == "ordinal") else 1
    if len(pool) < rank_index:
        # Count what looks most like the named object before giving up: recognition in
        # clutter is unsure, and counting needs every instance (still scored by s_sem).
        order_sem = [int(i) for i in np.argsort(-t_sem) if t_sem[i] > 0.08 and not excluded[i]
                     and (not command.target.colours or t_appe[i] > 0.35)]
        if len(order_sem) >= rank_index:
            pool = sorted(set(pool) | set(order_sem[: max(rank_index, len(pool))]))
    if len(pool) < rank_index:
        problem = f"I see {len(pool)} matching object(s), fewer than the {rank_index} the command counts"
    else:
        keys = np.array([superlative_key(sup, proposals[i], obs[i], speaker) for i in pool])
        order = [pool[k] for k in np.argsort(-keys)]
        ctx_sel[order[rank_index - 1]] = 1.0
        # Runner-up for the selector: its neighbour in the ranking, partly credited so ties show as ambiguous.
        ks = np.sort(keys)[::-1]
        gap = ks[rank_index - 1] - ks[rank_index] if len(ks) > rank_index else np.inf
        gap_prev = ks[rank_index - 2] - ks[rank_index - 1] if rank_index >= 2 else np.inf
        near = min(gap, gap_prev)
        scale = 0.01 if sup in ("leftmost", "rightmost", "frontmost", "backmost", "nearest", "farthest", "longest", "tallest", "shortest") else 0.15 * abs(ks[0]) + 1e-9
        if np.isfinite(near) and near < scale:
            nb = order[rank_index] if gap <= gap_prev else order[rank_index - 2]
            ctx_sel[nb] = 1.0 - near / scale
    return ctx_sel, problem
