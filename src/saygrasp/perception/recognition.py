"""Recognition: how well each library object explains each proposal, and P(o | m).

Each proposal is compared with every library object by shape (height and footprint of the
object's stable poses against what is seen, the geometric score, trusted by the visibility
ratio r_vis) and by colour (does the region look like one of the colours the object comes
in). That gives a distribution over "what is this", P(o | m), with a reject slot for things
that are no library object.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from saygrasp.perception.colour import NAMES, canonical, similarity_to_rgb
from saygrasp.perception.observed import Observed
from saygrasp.perception.result import Proposal
from saygrasp.perception.templates import ELEVATIONS, ObjectTemplate

POSE_FREE_CAP = 0.5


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
    A textured object is judged by its whole look: the share of its colours the region shows
    (``look_overlap``), so a red-and-white one does not explain an all-red region as well as a red one does.
    """
    wsum = obs.weights.sum() + 1e-12
    if tpl.colour_shares is not None:
        return look_overlap(named if named is not None else named_colour_shares(obs), tpl.colour_shares)
    idx = [NAMES.index(c) for c in tpl.colour_names]
    if idx:
        if named is None:
            named = named_colour_shares(obs)
        return float(named[idx].max())
    return max(float((similarity_to_rgb(obs.lab, rgb) * obs.weights).sum() / wsum) for rgb in tpl.colour_rgbs)


def look_overlap(seen: NDArray[np.float64], expected: NDArray[np.float64]) -> float:
    """Histogram intersection of a region's colour shares and an object's, over the object's: 1 when the
    region shows every colour of it in its proportions, the share of them it shows otherwise."""
    return float(np.minimum(seen, expected).sum() / max(float(expected.sum()), 1e-12))


def named_colour_shares(obs: Observed) -> NDArray[np.float64]:
    """(C,) region-weighted similarity of the sampled pixels to each named colour (``colour.NAMES`` order)."""
    return (obs.colour_sim * obs.weights[:, None]).sum(axis=0) / (obs.weights.sum() + 1e-12)


def commanded_colour_score(obs: Observed, names: tuple[str, ...]) -> float:
    """Eq. 5 with colour words: region-weighted share of pixels that are the said colour."""
    cols = [NAMES.index(c) for c in (canonical(n) for n in names) if c]
    if not cols:
        return 1.0
    p = obs.name_prob[:, cols].sum(axis=1)
    return float((p * obs.weights).sum() / (obs.weights.sum() + 1e-12))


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


def recognise(like: NDArray, reject_likelihood: float, temperature: float) -> NDArray:
    """P(o | m), (proposals, objects + 1): a softened normalisation of the likelihoods with a
    reject slot (the last column) for unknown things."""
    n_p = len(like)
    logits = np.log(np.concatenate([like, np.full((n_p, 1), reject_likelihood)], axis=1) + 1e-9)
    logits /= temperature
    logits -= logits.max(axis=1, keepdims=True)
    P = np.exp(logits)
    P /= P.sum(axis=1, keepdims=True)
    return P
