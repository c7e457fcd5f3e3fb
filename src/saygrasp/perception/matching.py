"""The matching score of WSGS eq. 5-7 for every proposal against every library object.

Recognition first: each proposal is compared with every library object by
shape (height and footprint of the object's stable poses against what is
seen, the geometric score, trusted by the visibility ratio r_vis) and by
colour (does the region look like one of the colours the object comes in).
That gives a distribution over "what is this", P(o | m), with a reject slot
for things that are no library object.

Then each proposal is scored against the command (eq. 7):
  s_sem     = sum_o P(o | m) * grounding(o)   (the command's target words vs. the object's names)
  s_appe    = eq. 5: region-weighted share of the proposal's pixels whose colour
              (CIELAB, shading tolerant) is the commanded colour, else the
              recognised object's colours; interior pixels weigh more than the
              outline, which mixes in shadow and neighbours
  s_geo     = the geometric score against the target object, times r_vis in eq. 7
  s_context = eq. 6 for a relation (a Gaussian of the distance to the best matching
              reference object times how well the direction holds), or 1 for the
              candidate an ordinal / superlative / size word selects

Exclusions ("the apple, not the red one") are constraints, not scores: every
proposal that matches one (``excluded_proposals``) leaves the candidate set
before ordinals, superlatives and the ambiguity decision see it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage

from saygrasp.core.spatial import SpeakerFrame
from saygrasp.core.command import Command, NounPhrase
from saygrasp.core.lexicon import SIDE_SUPERLATIVES
from saygrasp.perception import colour
from saygrasp.perception.bbox import min_area_rect
from saygrasp.perception.result import MatchScore, Proposal, ProposalVerdict
from saygrasp.perception.templates import ELEVATIONS, N_TILT_BINS, ObjectTemplate, TemplateBank, smooth_tilt_hist, tilt_bins

POSE_FREE_CAP = 0.5
VERIFIED_SEM_CAP = 0.6
VERIFIED_FLOOR = 0.6
VERIFIED_MIN_PIXELS = 50  # fewer observed pixels than this are no evidence (a pen in view has 65 or more)
SIZE_TO_SUPERLATIVE = {"big": "biggest", "large": "biggest", "small": "smallest", "little": "smallest", "tall": "tallest", "short": "shortest", "long": "longest"}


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
class Observed:
    """Shape and colour summary of one proposal."""

    top: float
    bottom: float  # lowest observed point above the table (> 0 when resting on something or cut off)
    footprint: NDArray[np.float64]  # (2,) long, short
    lab: NDArray[np.float64]  # (n, 3) sampled pixels
    weights: NDArray[np.float64]  # (n,) eq. 5 region weights
    volume_proxy: float
    colour_sim: NDArray[np.float64]  # (n, C) similarity of each sampled pixel to each named colour
    name_prob: NDArray[np.float64]  # (n, C) soft colour-name assignment of each sampled pixel
    tilt_hist: NDArray[np.float64]  # (N_TILT_BINS,) observed pixel share per normal-tilt bin, smoothed like the templates'
    extents3: NDArray[np.float64]  # (3,) sorted extents of the points along their principal axes
    elevation: float  # of the camera above the table as seen from the proposal, radians


def describe(p: Proposal, rng: np.random.Generator, max_pixels: int, camera_world: NDArray, table_normal: NDArray) -> Observed:
    # Shape statistics from a subsample: percentiles of a few hundred points are as good and far cheaper.
    sub = rng.choice(len(p.heights), size=min(600, len(p.heights)), replace=False)
    h = p.heights[sub]
    hs = np.sort(h)
    top = float(hs[int(0.98 * (len(hs) - 1))])
    bottom = float(hs[int(0.02 * (len(hs) - 1))])
    _, half, _ = min_area_rect(p.points_world[:, :2])
    fp = np.sort(2 * half)[::-1]
    # Region weights: pixels well inside the mask count fully, the outline less.
    rows, cols = np.flatnonzero(p.mask.any(axis=1)), np.flatnonzero(p.mask.any(axis=0))
    r0, r1, c0, c1 = rows[0], rows[-1] + 1, cols[0], cols[-1] + 1
    ii, jj = np.nonzero(p.mask[r0:r1, c0:c1])
    ii, jj = ii + r0, jj + c0
    crop = np.pad(p.mask[r0:r1, c0:c1], 1)
    dist = ndimage.distance_transform_edt(crop)[1:-1, 1:-1]
    w_img = np.clip(dist / 3.0, 0.2, 1.0)
    # Proposal pixels are stored in row-major mask order, the same order as p.lab.
    w = w_img[ii - r0, jj - c0]
    if len(w) > max_pixels:
        sel = rng.choice(len(w), max_pixels, replace=False)
    else:
        sel = np.arange(len(w))
    # Normal tilts of interior pixels (outline normals straddle depth jumps).
    inner = w >= 0.99
    nz = (p.normals_world[inner] if inner.sum() > 20 else p.normals_world) @ table_normal
    hist = np.bincount(tilt_bins(nz), minlength=N_TILT_BINS).astype(float)
    hist = smooth_tilt_hist(hist / max(hist.sum(), 1.0))
    ray = p.centroid_world - camera_world
    elev = float(np.arcsin(np.clip(-(ray @ table_normal) / np.linalg.norm(ray), 0.0, 1.0)))
    lab = p.lab[sel]
    d = colour.distances(lab)
    logits = -0.5 * (d / colour.SIGMA_LAB) ** 2
    sim = np.exp(logits)
    prob = np.exp(logits - logits.max(axis=1, keepdims=True))
    prob /= prob.sum(axis=1, keepdims=True)
    X = p.points_world[sub] - p.points_world[sub].mean(axis=0)
    _, vecs = np.linalg.eigh(X.T @ X)
    proj = np.sort(X @ vecs, axis=0)
    lo, hi = int(0.01 * (len(proj) - 1)), int(0.99 * (len(proj) - 1))
    ext3 = np.sort(proj[hi] - proj[lo])[::-1]
    return Observed(top, bottom, fp, lab, w[sel], float(top * fp[0] * fp[1]), sim, prob, hist, ext3, elev)


def geometric_score(obs: Observed, tpl: ObjectTemplate, r_vis: float) -> float:
    """Best agreement of the observed height and footprint with one of the object's resting poses.

    Observed footprints are lower bounds (the far side is hidden, and occluders
    hide more), so being smaller than the model costs little, being larger a lot.
    """
    best = 0.0
    for rest in tpl.resting:
        # Standing on the table the top is the height; lying on another object (a pile)
        # its own vertical extent is top - bottom, which occlusion can only shorten.
        sig_h = 0.006 + 0.08 * rest.height
        s_h = np.exp(-0.5 * ((obs.top - rest.height) / sig_h) ** 2)
        if obs.bottom > 0.01:
            d = obs.top - obs.bottom - rest.height
            sig = sig_h if d > 0 else sig_h + 0.5 * (1.0 - r_vis) * rest.height
            s_h = max(s_h, 0.8 * float(np.exp(-0.5 * (d / sig) ** 2)))
        s = s_h
        for k in range(2):
            d = obs.footprint[k] - rest.footprint[k]
            if d > 0:
                sig = 0.006 + 0.08 * rest.footprint[k]
            else:
                sig = 0.008 + (0.25 + 0.5 * (1.0 - r_vis)) * rest.footprint[k]
            s *= np.exp(-0.5 * (d / sig) ** 2)
        # Shape: Bhattacharyya agreement of the normal-tilt histograms (flat faces vs. round surfaces).
        k_e = int(np.argmin(np.abs(ELEVATIONS - obs.elevation)))
        bc = float(np.sqrt(obs.tilt_hist * rest.tilt_hist[k_e]).sum())
        s *= bc**4
        best = max(best, float(s) * (0.6 + 0.4 * min(1.0, rest.alike_probability * 3)))
    return best


def pose_free_score(obs: Observed, tpl: ObjectTemplate, r_vis: float) -> float:
    """Shape agreement without assuming a resting pose (objects lean on each other in a pile).

    The observed points' principal extents must fit inside the model's sorted box
    extents; being smaller costs little (hidden parts), larger a lot.
    """
    s = 1.0
    for k in range(3):
        d = obs.extents3[k] - tpl.extents[k]
        if d > 0:
            sig = 0.006 + 0.08 * tpl.extents[k]
        else:
            sig = 0.01 + (0.35 + 0.5 * (1.0 - r_vis)) * tpl.extents[k]
        s *= np.exp(-0.5 * (d / sig) ** 2)
    return float(s)


def colour_prior(obs: Observed, tpl: ObjectTemplate, named: NDArray[np.float64] | None = None) -> float:
    """How well the region's colour fits one of the colours the object comes in (eq. 5 against its templates).

    ``named``: the region-weighted similarity to every named colour, when already computed for this region.
    """
    wsum = obs.weights.sum() + 1e-12
    idx = [colour.NAMES.index(c) for c in tpl.colour_names]
    if idx:
        if named is None:
            named = named_colour_shares(obs)
        return float(named[idx].max())
    return max(float((colour.similarity_to_rgb(obs.lab, rgb) * obs.weights).sum() / wsum) for rgb in tpl.colour_rgbs)


def named_colour_shares(obs: Observed) -> NDArray[np.float64]:
    """(C,) region-weighted similarity of the sampled pixels to each named colour (``colour.NAMES`` order)."""
    return (obs.colour_sim * obs.weights[:, None]).sum(axis=0) / (obs.weights.sum() + 1e-12)


def commanded_colour_score(obs: Observed, names: tuple[str, ...]) -> float:
    """Eq. 5 with colour words: region-weighted share of pixels that are the said colour."""
    cols = [colour.NAMES.index(c) for c in (colour.canonical(n) for n in names) if c]
    if not cols:
        return 1.0
    p = obs.name_prob[:, cols].sum(axis=1)
    return float((p * obs.weights).sum() / (obs.weights.sum() + 1e-12))


def grounding(np_: NounPhrase, names: list[str]) -> NDArray[np.float64]:
    """g(o): the command's grounding score for each library object (0 if not named)."""
    g = np.zeros(len(names))
    scores = list(np_.grounding_scores) or [1.0] * len(np_.object_names)
    for name, s in zip(np_.object_names, scores):
        if name in names:
            g[names.index(name)] = max(g[names.index(name)], float(s))
    return g


def _phrase_scores(np_: NounPhrase, P: NDArray, names: list[str], obs: list[Observed]) -> tuple[NDArray, NDArray, NDArray]:
    """s_sem, s_appe and the best grounded object index for each proposal and one noun phrase."""
    g = grounding(np_, names)
    s_sem = P[:, : len(names)] @ g
    best_obj = np.argmax(P[:, : len(names)] * g[None, :] + 1e-6 * g[None, :], axis=1)
    if np_.colours:
        s_appe = np.array([commanded_colour_score(o, np_.colours) for o in obs])
    else:
        s_appe = np.full(len(obs), np.nan)  # filled by the caller from the colour prior
    return s_sem, s_appe, best_obj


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


def _superlative_key(prop: str, p: Proposal, o: Observed, speaker: SpeakerFrame) -> float:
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




def shape_tables(proposals: list[Proposal], obs: list[Observed], tpls: list[ObjectTemplate]) -> tuple[NDArray, NDArray]:
    """Geometric score and colour prior of every proposal against every template, (proposals, objects) each."""
    geo = np.zeros((len(proposals), len(tpls)))
    colp = np.zeros((len(proposals), len(tpls)))
    for i, (p, ob) in enumerate(zip(proposals, obs)):
        named = named_colour_shares(ob)  # once per proposal, not once per object
        for j, tpl in enumerate(tpls):
            # A resting pose explains the view best; the pose-free fit is a capped fallback for piles.
            geo[i, j] = max(geometric_score(ob, tpl, p.r_vis), POSE_FREE_CAP * pose_free_score(ob, tpl, p.r_vis))
            colp[i, j] = colour_prior(ob, tpl, named)
    return geo, colp


def likelihood(geo: NDArray, colp: NDArray) -> NDArray:
    """How well each library object explains each proposal: shape, with colour as a soft prior."""
    return geo * (0.25 + 0.75 * colp)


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
        e_sem, e_appe, e_obj = _phrase_scores(ex, P, names, obs)
        hit = e_sem >= o.exclude_semantic
        if ex.colours:
            hit &= e_appe >= o.exclude_colour
        idx = np.flatnonzero(hit)
        if ex.sizes and len(idx) >= 2:
            sup = SIZE_TO_SUPERLATIVE.get(ex.sizes[0])
            if sup is not None:
                keys = np.array([_superlative_key(sup, proposals[i], obs[i], speaker) for i in idx])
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
    n_p, n_o = len(proposals), len(names)
    # A second pass (after verification) reuses the first's tables.
    geo, colp = shape_colour if shape_colour is not None else shape_tables(proposals, obs, tpls)
    like = likelihood(geo, colp)
    # Recognition: a softened normalisation with a reject slot for unknown things.
    logits = np.log(np.concatenate([like, np.full((n_p, 1), o.reject_likelihood)], axis=1) + 1e-9)
    logits /= o.recognition_temperature
    logits -= logits.max(axis=1, keepdims=True)
    P = np.exp(logits)
    P /= P.sum(axis=1, keepdims=True)

    t_sem, t_appe, t_obj = _phrase_scores(command.target, P, names, obs)
    t_geo = geo[np.arange(n_p), t_obj]
    g_t = grounding(command.target, names)
    for i, score in (verified or {}).items():
        # Registration says "the target model explains these points". Measured here: the
        # right model scores 0.9-1.0, wrong ones 0.2-0.75 (a small cube half-fits an apple),
        # so only the part above VERIFIED_FLOOR counts, and it stays capped below a
        # confident recognition (a cup's points also fit a mug model).
        evidence = float(np.clip((score - VERIFIED_FLOOR) / (0.95 - VERIFIED_FLOOR), 0.0, 1.0))
        if proposals[i].n_pixels < VERIFIED_MIN_PIXELS:
            # Any model "explains" a sliver: 32 pixels of a sponge peeking between two others
            # registered as a whole sponge and was counted as the backmost one.
            evidence = 0.0
        t_sem[i] = max(t_sem[i], VERIFIED_SEM_CAP * g_t[t_obj[i]] * evidence)
        t_geo[i] = max(t_geo[i], evidence)
    no_colour = np.isnan(t_appe)
    t_appe[no_colour] = colp[np.arange(n_p), t_obj][no_colour]
    r_vis = np.array([p.r_vis for p in proposals])

    s_ctx = np.zeros(n_p)
    excluded = np.zeros(n_p, dtype=bool)
    w_ctx = 0.0
    problem = ""
    candidates: list[int] = []
    if n_p:
        cand_ok = (t_sem >= o.candidate_margin * max(t_sem.max(), 1e-9)) & (t_sem > 0.2)
        if command.target.colours:
            cand_ok &= t_appe > 0.35
        excluded = excluded_proposals(command, P, names, obs, colp, proposals, speaker, o)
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

    rel = command.relation
    if rel is not None and n_p:
        w_ctx = 1.0
        r_sem, r_appe, r_obj = _phrase_scores(rel.reference, P, names, obs)
        r_appe[np.isnan(r_appe)] = colp[np.arange(n_p), r_obj][np.isnan(r_appe)]
        ref_w = r_sem * (0.3 + 0.7 * r_appe) if rel.reference.colours else r_sem
        if rel.kind == "between" and rel.reference2 is not None:
            r2_sem, r2_appe, r2_obj = _phrase_scores(rel.reference2, P, names, obs)
            r2_appe[np.isnan(r2_appe)] = colp[np.arange(n_p), r2_obj][np.isnan(r2_appe)]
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
                v = ref_w[k] / ref_w.max() * _direction(rel.kind, ci, ck, speaker) * np.exp(-0.5 * d**2 / o.sigma_context_m**2)
                best = max(best, float(v))
            s_ctx[i] = best
        # Eq. 6 is relative: the candidate that holds the relation best holds it. Its Gaussian
        # falls off with distance (sigma 0.15 m), so a can 20 cm behind the figure scored 0.27 and
        # lost to a nearer-looking can that is not behind it at all (0.00). Scale the candidates'
        # context so the best one gets 1 (only when one holds it at all).
        if candidates:
            top = float(s_ctx[candidates].max())
            if top >= o.relation_floor:
                s_ctx[candidates] = np.minimum(1.0, s_ctx[candidates] / top)

    sel = command.selector
    sup = None
    if sel is not None:
        sup = sel.superlative if sel.kind == "superlative" else SIDE_SUPERLATIVES.get(sel.direction or "left", "leftmost")
    elif command.target.sizes:
        sup = SIZE_TO_SUPERLATIVE.get(command.target.sizes[0])
    if sup is not None and n_p:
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
            problem = problem or f"I see {len(pool)} matching object(s), fewer than the {rank_index} the command counts"
        else:
            keys = np.array([_superlative_key(sup, proposals[i], obs[i], speaker) for i in pool])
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
        s_ctx = ctx_sel if rel is None else s_ctx * ctx_sel
        w_ctx = 1.0

    total = (t_sem + t_appe + w_ctx * s_ctx + r_vis * t_geo) / (2 + w_ctx + r_vis)
    scores = []
    for i in range(n_p):
        said = commanded_colour_score(obs[i], command.target.colours) if command.target.colours else None
        for j, n in enumerate(names):
            s_sem_ij = float(P[i, j] * g_t[j])
            s_appe_ij = float(said) if said is not None else float(colp[i, j])
            tot = (s_sem_ij + s_appe_ij + w_ctx * s_ctx[i] + r_vis[i] * geo[i, j]) / (2 + w_ctx + r_vis[i])
            scores.append(MatchScore(i, n, s_sem_ij, s_appe_ij, float(geo[i, j]), float(s_ctx[i]), float(r_vis[i]), float(tot)))
    verdicts = tuple(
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
        for i in range(n_p)
    )
    return MatchOutcome(
        tuple(scores), verdicts, tuple(names[j] for j in t_obj), problem, tuple(candidates), w_ctx, {n: float(g) for n, g in zip(names, g_t)}, obs, (geo, colp),
        tuple(bool(x) for x in excluded),
    )
