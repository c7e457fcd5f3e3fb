"""What shape a seen object has, with no model of it: box, cylinder, sphere, flat or irregular.

The words a person uses for a thing they cannot name ("the round thing", "the flat one") are
judged on the observed points alone, from four measurements:
  * flatness: the seen height against the shorter side of the footprint;
  * planarity: the share of surface normals that lie on a few planes (faces of a box);
  * the spread of the normals that lie on no plane: within one plane of directions for a
    cylinder's side (all perpendicular to its axis), in every direction for a sphere;
  * fill: the footprint's convex hull against its smallest rectangle (1 for a box, pi/4 for a
    disc, less for a spoon or a figure); a cylinder lying down (its axis, the direction the
    off-face normals are all across, is level) fills its rectangle, a banana does not.
Each class gets a soft score in [0, 1]; ``shape_agreement`` is how well the proposal fits any of
the classes a phrase allows. The numbers are set from the built-in objects' views
(``scripts/fit_shapes.py`` prints the confusion table).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from scipy.spatial import ConvexHull

from saygrasp.core.lexicon import SHAPES
from saygrasp.perception.bbox import min_area_rect
from saygrasp.perception.colour import NAMES
from saygrasp.perception.result import Proposal

if TYPE_CHECKING:  # observed.py describes a proposal with shape_features: no run-time import back
    from saygrasp.perception.observed import Observed

PLANE_COS = float(np.cos(np.radians(12.0)))  # a normal within 12 degrees of a face's lies on it
N_FACES = 3  # a box shows at most three faces to one camera
FLAT_RATIO = 0.35  # seen height / shorter footprint side below this: flat
BOX_FILL, BOX_PLANAR = 0.9, 0.7  # a box fills its footprint rectangle and shows faces
ROUND_FILL = 0.7  # a disc fills pi/4 of its square; a spoon or a figure much less
LYING_FILL = 0.85  # a marker lying down fills 0.94 of its rectangle, a banana 0.77
SPHERE_SPREAD = 0.185  # off-face normals' least second moment: ~0.1 on a cylinder, ~0.23 on a sphere
MIN_PIXELS, MIN_LENGTH, MIN_HEIGHT = 100, 0.03, 0.008  # a pen seen whole: 100+ pixels, 14 cm long, 8 mm high
SAMPLE = 300
SHAPE_SAID = {"box": "box-shaped", "cylinder": "cylindrical", "sphere": "round", "flat": "flat", "irregular": ""}  # normals sampled for the face search


def shape_features(p: Proposal, obs: Observed, rng: np.random.Generator | None = None) -> NDArray[np.float64]:
    """(flatness ratio, planar share, off-plane spread, footprint fill, how upright the curved part's
    axis is) of one proposal."""
    rng = rng or np.random.default_rng(0)
    height = max(obs.top - max(obs.bottom, 0.0), 1e-3) if obs.bottom > 0.01 else max(obs.top, 1e-3)
    ratio = height / max(float(obs.footprint[1]), 1e-3)
    fill = footprint_fill(np.asarray(p.points_world, dtype=float)[:, :2])
    n = np.asarray(p.normals_world, dtype=float)
    n = n[np.isfinite(n).all(axis=1)]
    if len(n) < 10:
        return np.array([ratio, 0.0, 0.0, fill, 1.0])
    if len(n) > SAMPLE:
        n = n[rng.choice(len(n), SAMPLE, replace=False)]
    near = (n @ n.T) >= PLANE_COS
    free = np.ones(len(n), dtype=bool)
    for _ in range(N_FACES):  # greedy: the direction most normals agree with, then the next of the rest
        counts = (near & free[None, :]).sum(axis=1) * free
        k = int(np.argmax(counts))
        if counts[k] < 0.08 * len(n):
            break
        free &= ~near[k]
    planar = 1.0 - free.mean()
    rest = n[free]
    spread, upright = 0.0, 1.0
    if len(rest) >= 10:
        # Smallest eigenvalue of the off-plane normals' second moment: ~0 when they all lie in one
        # plane of directions (a cylinder's side), large when they point every way (a sphere);
        # its eigenvector is then the cylinder's axis.
        values, vectors = np.linalg.eigh(rest.T @ rest / len(rest))
        spread, upright = float(values[0]), float(abs(vectors[2, 0]))
    return np.array([ratio, planar, spread, fill, upright])


def footprint_fill(xy: NDArray[np.float64]) -> float:
    """Area of the points' convex hull over their smallest rectangle's."""
    if len(xy) < 4:
        return 1.0
    _, half, _ = min_area_rect(xy)
    try:
        area = ConvexHull(xy).volume  # in 2D, "volume" is the area
    except Exception:  # collinear points: a sliver, as filled as its rectangle
        return 1.0
    return float(area / max(4.0 * half[0] * half[1], 1e-9))


def shape_scores(features: NDArray[np.float64]) -> dict[str, float]:
    """A soft score in [0, 1] for each class of ``core.lexicon.SHAPES``."""
    ratio, planar, spread, fill, upright = (float(x) for x in features)
    flat = _below(ratio, FLAT_RATIO, 0.05)
    solid = 1.0 - flat
    # Faces and a full rectangle: a box. A marker lying down also fills its rectangle, but its
    # normals lie on no few planes.
    box = solid * _above(fill, BOX_FILL, 0.02) * _above(planar, BOX_PLANAR, 0.04)
    round_ = solid * (1.0 - box) * _above(fill, ROUND_FILL, 0.02)
    # A sphere is about as tall as it is wide and its normals point every way; a cylinder's
    # off-face normals all lie across its axis.
    sphere = round_ * _above(spread, SPHERE_SPREAD, 0.01) * _below(ratio, 1.5, 0.1) * _above(ratio, 0.45, 0.05)
    # Lying down, a straight cylinder's footprint is a full rectangle; a curved one is no cylinder.
    straight = max(_above(upright, 0.7, 0.05), _above(fill, LYING_FILL, 0.02))
    cylinder = round_ * _below(spread, SPHERE_SPREAD, 0.01) * straight
    irregular = solid * (1.0 - max(box, sphere, cylinder))
    out = {"box": box, "cylinder": cylinder, "sphere": sphere, "flat": flat, "irregular": irregular}
    assert set(out) == set(SHAPES)
    return out


def best_shape(features: NDArray[np.float64]) -> str:
    s = shape_scores(features)
    return max(s, key=lambda k: s[k])


def shape_agreement(features: NDArray[np.float64], shapes: tuple[str, ...]) -> float:
    """How well a proposal fits any of ``shapes`` (1 when no shape was said)."""
    if not shapes:
        return 1.0
    s = shape_scores(features)
    return max(s.get(c, 0.0) for c in shapes)


def describe_unlisted(obs: Observed) -> str:
    """"the blue round thing": an object with no model, as the robot names it back."""
    share = (obs.name_prob * obs.weights[:, None]).sum(axis=0)
    colour = NAMES[int(np.argmax(share))] if len(obs.weights) else ""
    shape = SHAPE_SAID[best_shape(obs.shape)] if obs.shape is not None else ""
    return " ".join(w for w in ("the", colour, shape, "thing") if w)


def object_like(obs: Observed) -> bool:
    """Whether a proposal no library object explains may still be a thing to pick up: enough pixels
    and size, not a sliver split off something or a patch of shadow."""
    return obs.pixels >= MIN_PIXELS and float(obs.footprint[0]) >= MIN_LENGTH and obs.top >= MIN_HEIGHT


def _above(x: float, at: float, soft: float) -> float:
    return float(1.0 / (1.0 + np.exp(-(x - at) / soft)))


def _below(x: float, at: float, soft: float) -> float:
    return 1.0 - _above(x, at, soft)
