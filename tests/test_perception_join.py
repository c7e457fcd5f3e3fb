"""A lying mug whose handle the segmenter cuts off: ``split.join_appendages`` must put it back.

The mug lies on its side, mouth toward the camera, handle to the side on the table.
At the depth jump where the handle meets the body's silhouette the segmenter cuts
it off; the body alone then is a lying cup to the shape score (the mug was "not
found" in the clutter_pile benchmark). A white cup standing nearby must stay a cup.
"""

from __future__ import annotations

import pytest

from saygrasp.eval.perception_metrics import mask_iou
from saygrasp.core.command import Command, NounPhrase
from saygrasp.perception import PerceptionOptions, perceive, templates_for

# The pose of a white mug in clutter_pile round 14 (Panda), where it was not found.
SCENE = """
robot: {name: panda}
objects:
  - {name: mug, instance: mug, colour: white, position: [0.5395, 0.0391, 0.0389], quat_wxyz: [0.5767, -0.2981, 0.6413, -0.4091]}
  - {name: cup, instance: cup, colour: white, position: [0.46, -0.14]}
"""


@pytest.fixture(scope="module")
def view(scene_view):
    return scene_view(SCENE)


def _command(name: str) -> Command:
    return Command("pick", NounPhrase(name, colours=("white",), object_names=(name,), grounding_scores=(1.0,)))


def _mug_pieces(r, masks):
    return [i for i, p in enumerate(r.proposals) if (p.mask & masks["mug"]).sum() > 0.9 * p.mask.sum()]


def test_segmenter_alone_cuts_the_handle_off(view, library):
    # The precondition: without the join the mug's pixels are two proposals, and recognition
    # reads the body as a cup.
    frame, masks = view
    r = perceive(frame, _command("mug"), library, options=PerceptionOptions(join_pieces=False), templates=templates_for(library))
    pieces = _mug_pieces(r, masks)
    assert len(pieces) == 2
    body = max(pieces, key=lambda i: r.proposals[i].n_pixels)
    assert r.verdicts[body].best_object == "cup"


def test_joined_mug_is_found_with_its_handle(view, library):
    frame, masks = view
    r = perceive(frame, _command("mug"), library, templates=templates_for(library))
    assert r.status == "ok", r.reason
    assert r.target_object == "mug"
    assert len(_mug_pieces(r, masks)) == 1
    assert r.verdicts[r.target_index].best_object == "mug"  # recognised as a mug, not only grounded as one
    assert mask_iou(r.target.mask, masks["mug"]) > 0.9
    # One proposal holds the whole mug (body and handle), and nothing of the cup.
    assert (r.target.mask & masks["cup"]).sum() == 0


def test_the_cup_beside_it_stays_a_cup(view, library):
    frame, masks = view
    r = perceive(frame, _command("cup"), library, templates=templates_for(library))
    assert r.status == "ok", r.reason
    assert mask_iou(r.target.mask, masks["cup"]) > 0.9


# A white phone lying on a blue sponge that it mostly hides (clutter_pile round 2, Panda): the phone does not
# reach the table and touches only the sponge, which does; the two together looked like an upside-down bowl.
STACK = """
robot: {name: panda}
objects:
  - {name: sponge, instance: sponge, colour: blue, position: [0.55, -0.03, 0.0]}
  - {name: phone, instance: phone, colour: white, position: [0.57, -0.03, 0.031], quat_wxyz: [0.9848078, 0, 0, 0.1736482]}
  - {name: mug, instance: mug, colour: yellow, position: [0.45, 0.15]}
"""


def test_an_object_lying_on_another_is_not_joined_to_it_when_it_is_a_library_object_on_its_own(scene_view, library):
    from saygrasp.language import parse

    frame, masks = scene_view(STACK)
    r = perceive(frame, parse("pick up the white phone", library), library, templates=templates_for(library))
    assert r.status == "ok" and r.target_object == "phone"
    assert mask_iou(r.proposals[r.target_index].mask, masks["phone"]) > 0.9
    assert not any(v.best_object == "bowl" for v in r.verdicts)
