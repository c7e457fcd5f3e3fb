"""Touching objects of the same colour: the concave-crease splitter must make them two proposals.

A blue toy block stands against the side of a blue book lying flat: no depth
step and no colour edge between them, so the segmenter's connected components
make one region (it even passes for a lying cereal box). The fold where the
book's top meets the block's side is concave; the splitter cuts there.
"""

from __future__ import annotations

import numpy as np
import pytest

from saygrasp.eval.perception_metrics import mask_iou
from saygrasp.core.command import Command, NounPhrase
from saygrasp.perception import PerceptionOptions, perceive, templates_for
from saygrasp.perception.points import backproject
from saygrasp.perception.split import crease_split

# Book 150 x 220 mm centred at y = 0 (its +y side at y = 0.110); the 70 mm block's -y face at 0.1115.
SCENE = """
robot: {name: panda}
objects:
  - {name: book, instance: book, colour: blue, position: [0.50, 0.0], yaw_deg: 0}
  - {name: toy_block_large, instance: block, colour: blue, position: [0.50, 0.1465], yaw_deg: 0}
  - {name: apple, instance: apple, colour: red, position: [0.45, -0.20]}
"""


@pytest.fixture(scope="module")
def view(scene_view):
    return scene_view(SCENE)


def _command(name: str, colour: str) -> Command:
    return Command("pick", NounPhrase(name, colours=(colour,), object_names=(name,), grounding_scores=(1.0,)))


def _covering(result, mask):
    """Proposals holding more than half of ``mask``'s pixels."""
    return [p for p in result.proposals if (p.mask & mask).sum() > 0.5 * mask.sum()]


def test_segmenter_alone_merges_them(view, library):
    # The precondition that makes the next test mean something: without the splitter one
    # proposal holds most of both objects.
    frame, masks = view
    r = perceive(frame, _command("book", "blue"), library, options=PerceptionOptions(split_merged=False), templates=templates_for(library))
    both = [p for p in _covering(r, masks["book"]) if (p.mask & masks["block"]).sum() > 0.5 * masks["block"].sum()]
    assert len(both) == 1


@pytest.mark.parametrize("name,instance", [("toy_block_large", "block"), ("book", "book")])
def test_split_makes_two_proposals_and_finds_each(view, library, name, instance):
    frame, masks = view
    r = perceive(frame, _command(name, "blue"), library, templates=templates_for(library))
    book, block = _covering(r, masks["book"]), _covering(r, masks["block"])
    assert len(book) == 1 and len(block) == 1 and book[0] is not block[0]
    assert mask_iou(book[0].mask, masks["book"]) > 0.9
    assert mask_iou(block[0].mask, masks["block"]) > 0.85
    assert r.status == "ok", r.reason
    assert r.target_object == name
    assert mask_iou(r.target.mask, masks[instance]) > 0.85


def test_crease_split_leaves_a_single_object_whole(view):
    # The apple is one convex surface: no concave fold, no parts.
    frame, masks = view
    cloud = backproject(frame)
    assert crease_split(masks["apple"] & cloud.valid, cloud.points_world, frame.T_world_cam[:3, 3]) == []
    parts = crease_split((masks["book"] | masks["block"]) & cloud.valid, cloud.points_world, frame.T_world_cam[:3, 3])
    assert len(parts) == 2
    # The parts tile the region and each is mostly one object.
    assert not (parts[0] & parts[1]).any()
    for part in parts:
        share = max((part & masks[k]).sum() for k in ("book", "block")) / part.sum()
        assert share > 0.95
    assert np.all((parts[0] | parts[1]) == ((masks["book"] | masks["block"]) & cloud.valid))


def test_parts_explained_no_worse_and_clearly_better_together_replace_the_whole():
    from saygrasp.perception.split import SplitOptions, parts_explain_better

    o = SplitOptions()
    # A green apple against a green banana (clutter_pile): the whole just above `poor`.
    assert parts_explain_better(0.354, np.array([0.461, 0.788]), np.array([1536.0, 1837.0]), o)
    # A mug cut at its handle: the body alone reads as a cup, the handle as nothing.
    assert not parts_explain_better(0.38, np.array([0.73, 0.20]), np.array([2600.0, 300.0]), o)
    # A bottle cut at its shoulder: no better.
    assert not parts_explain_better(0.35, np.array([0.36, 0.34]), np.array([1500.0, 600.0]), o)
    # A yellow sponge against a yellow lemon read as a cup (0.61): the parts are no better.
    assert not parts_explain_better(0.609, np.array([0.537, 0.538]), np.array([1435.0, 696.0]), o)


# From a pile round (clutter_pile seed 337139902): a yellow sponge on its side with a yellow lemon
# against it. The pair is one region that passes for a cup (0.61), too well for the general split
# to try it, so both were "not found" turn after turn. The second look, at proposals of the said
# colour when the named object is missing (split.TARGET_SPLIT), cuts it.
LEMON_SPONGE = """
robot: {name: panda}
objects:
  - {name: lemon, instance: lemon, colour: yellow, position: [0.5012, -0.0125, 0.0068], quat_wxyz: [0.8881, 0.2347, 0.2769, 0.2821]}
  - {name: sponge, instance: sponge, colour: yellow, position: [0.4800, 0.0217, 0.0517], quat_wxyz: [0.3159, 0.4152, 0.8387, -0.1562]}
  - {name: banana, instance: banana, colour: green, position: [0.5758, -0.1218, 0.0383], quat_wxyz: [0.1412, 0.7486, -0.6268, -0.1637]}
"""


@pytest.fixture(scope="module")
def lemon_sponge(scene_view):
    return scene_view(LEMON_SPONGE)


@pytest.mark.parametrize("name", ["sponge", "lemon"])
def test_second_look_splits_a_pair_that_passes_for_another_object(lemon_sponge, library, name):
    from dataclasses import replace

    frame, masks = lemon_sponge
    no_second_look = PerceptionOptions(target_split=replace(PerceptionOptions().target_split, try_below=0.0))
    r = perceive(frame, _command(name, "yellow"), library, options=no_second_look, templates=templates_for(library))
    assert r.status == "not_found"  # the precondition: the general split leaves the pair whole
    r = perceive(frame, _command(name, "yellow"), library, templates=templates_for(library))
    assert r.status == "ok", r.reason
    assert r.target_object == name
    assert mask_iou(r.target.mask, masks[name]) > 0.85
