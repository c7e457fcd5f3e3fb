"""After a failed grasp, a phrase that depends on the rest of the scene goes for the object tried."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from saygrasp.app.retry import where_it_was
from saygrasp.language import parse


def test_a_scene_dependent_phrase_is_pinned_to_where_the_tried_object_was(library):
    seen = SimpleNamespace(target=SimpleNamespace(centroid_world=np.array([0.5, -0.1, 0.03])))
    for text in ("pick up the leftmost grey thing", "pick up the cup left of the bowl", "pick up the big apple",
                 "pick up the grey thing"):
        again = where_it_was(parse(text, library), seen)
        assert again.target.at == (0.5, -0.1, 0.03), text
        assert again.target.colours == parse(text, library).target.colours  # still the words said
    # A kind and a colour name the same object wherever the grasp pushed it.
    assert where_it_was(parse("pick up the red cup", library), seen).target.at is None
    assert where_it_was(parse("pick up the leftmost apple", library), SimpleNamespace(target=None)).target.at is None


def test_the_refusals_say_the_phrase_once_with_one_article():
    from saygrasp.perception.decide import _with_the

    assert _with_the("the leftmost grey thing") == "the leftmost grey thing"  # was "the the leftmost ..."
    assert _with_the("marker") == "the marker" and _with_the("a red apple") == "a red apple"
