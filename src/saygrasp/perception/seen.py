"""What is on the table, before any command: for each object in view, which library objects it may be
and which colours it has. The speech interpreter asks it whether a reading names something here
("the ball" or "the bowl": which one is on the table?).

Made from a ``SceneLook``'s unhinted segmentation with the same recognition the matching score uses
(``recognition``: P(o | m) from shape and colour, with a reject slot) and eq. 5's colour share, so
"seen" means what perception would find, not a second opinion.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from saygrasp.perception.colour import NAMES, canonical
from saygrasp.perception.look import SceneLook
from saygrasp.perception.matching import MatchOptions
from saygrasp.perception.options import PerceptionOptions
from saygrasp.perception.recognition import commanded_colour_score, likelihood, recognise


@dataclass(frozen=True)
class SeenObjects:
    """The objects in view: ``names`` (library order), ``p_object`` (objects in view x names: P(o | m),
    the reject slot dropped), ``colour_share`` (objects in view x ``colour.NAMES``: eq. 5's share of
    each colour) and ``centroids`` (world, m)."""

    names: tuple[str, ...]
    p_object: NDArray[np.float64]
    colour_share: NDArray[np.float64]
    centroids: NDArray[np.float64]
    min_colour: float

    def __len__(self) -> int:
        return len(self.p_object)

    def presence(self, object_names: tuple[str, ...], colours: tuple[str, ...] = ()) -> NDArray[np.float64]:
        """For each object in view: the chance it is one of ``object_names`` in the said colours
        (P(o | m) summed over the names, times 1 when it has a said colour's share, else its share
        over the threshold, so a slightly-off colour is doubt, not a veto)."""
        if not len(self) or not object_names:
            return np.zeros(len(self))
        cols = [self.names.index(n) for n in object_names if n in self.names]
        p = self.p_object[:, cols].sum(axis=1) if cols else np.zeros(len(self))
        said = [NAMES.index(c) for c in (canonical(x) for x in colours) if c]
        if said:
            share = self.colour_share[:, said].sum(axis=1)
            p = p * np.minimum(1.0, share / self.min_colour)
        return np.clip(p, 0.0, 1.0)

    def best(self, object_names: tuple[str, ...], colours: tuple[str, ...] = ()) -> tuple[int | None, float]:
        """The object in view likeliest to be the one named, and that likelihood (None, 0 when none)."""
        p = self.presence(object_names, colours)
        if not len(p) or p.max() <= 0.0:
            return None, 0.0
        i = int(np.argmax(p))
        return i, float(p[i])


def seen_objects(scene: SceneLook, options: PerceptionOptions | None = None) -> SeenObjects:
    """What ``scene`` holds, from its unhinted segmentation (made now if it was not)."""
    opt = options or scene.opt
    match: MatchOptions = opt.match
    seg = scene.segmentation(())
    names = tuple(scene.bank.names())
    if not seg.proposals:
        return SeenObjects(names, np.zeros((0, len(names))), np.zeros((0, len(NAMES))), np.zeros((0, 3)),
                           opt.min_colour)
    p = recognise(likelihood(seg.geo, seg.colp), match.reject_likelihood, match.recognition_temperature)[:, :-1]
    shares = np.array([[commanded_colour_score(ob, (c,)) for c in NAMES] for ob in seg.observed])
    centroids = np.array([pr.centroid_world for pr in seg.proposals])
    return SeenObjects(names, p, shares, centroids, opt.min_colour)
