"""Perception of multi-coloured objects: one object is one proposal whatever its colours, and its
look (all its colours) is what recognition compares a region with."""

from __future__ import annotations

import numpy as np
import pytest

from saygrasp.core.command import Command, NounPhrase
from saygrasp.objects.add import AddRequest, add_mesh
from saygrasp.objects.library import ObjectLibrary
from saygrasp.perception import perceive, templates_for
from saygrasp.perception.recognition import look_overlap
from saygrasp.sim import ground_truth
from saygrasp.sim.scene_file import parse_scene
from saygrasp.sim.world import World
from test_textures import two_colour_can

# The tin: yellow, its top 30 mm blue (a texture). Two plain cans touch each other on the right.
SCENE = """
robot: {name: panda}
objects:
  - {name: tin, instance: tin, position: [0.50, 0.0]}
  - {name: can, instance: red_can, colour: red, position: [0.47, 0.17]}
  - {name: can, instance: blue_can, colour: blue, position: [0.47, 0.2365]}
"""


@pytest.fixture(scope="module")
def textured(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("textured")
    add_mesh(AddRequest(two_colour_can(tmp), "tin", tmp / "lib", up_axis="+z", preview=False))
    library = ObjectLibrary.builtin().plus(ObjectLibrary.from_folders(tmp / "lib", include_builtin=False))
    with World.from_scene(parse_scene(SCENE), library, settle_s=0.3) as world:
        frame = world.render_rgbd()
        ids, names = ground_truth.segmentation(world)
    return library, frame, {name: ids == label for label, name in names.items()}


def _pick(name: str, colours: tuple[str, ...] = ()) -> Command:
    return Command("pick", NounPhrase(name, colours=colours, object_names=(name,), grounding_scores=(1.0,)))


def _covering(result, mask):
    return [p for p in result.proposals if (p.mask & mask).sum() > 0.5 * mask.sum()]


@pytest.mark.parametrize("colours", [(), ("yellow",), ("blue",)])
def test_a_two_coloured_object_is_one_proposal_even_when_a_colour_is_named(textured, colours):
    library, frame, masks = textured
    r = perceive(frame, _pick("tin", colours), library, templates=templates_for(library))
    tin = _covering(r, masks["tin"])
    assert len(tin) == 1 and (tin[0].mask & masks["tin"]).sum() > 0.9 * masks["tin"].sum()
    assert not any((p.mask & masks["tin"]).sum() > 30 for p in r.proposals if p is not tin[0])  # no fragment


def test_touching_objects_of_two_colours_stay_apart(textured):
    library, frame, masks = textured
    r = perceive(frame, _pick("can", ("red",)), library, templates=templates_for(library))
    red, blue = _covering(r, masks["red_can"]), _covering(r, masks["blue_can"])
    assert len(red) == 1 and len(blue) == 1 and red[0] is not blue[0]


def test_the_textured_object_is_found_by_name_and_by_its_colour(textured):
    library, frame, masks = textured
    for command in (_pick("tin"), _pick("tin", ("yellow",))):
        r = perceive(frame, command, library, templates=templates_for(library))
        assert r.status == "ok" and r.target_object == "tin"
        assert (r.proposals[r.target_index].mask & masks["tin"]).sum() > 0.8 * masks["tin"].sum()


def test_a_multi_coloured_look_is_not_explained_by_one_of_its_colours():
    red_white = np.zeros(11)
    red_white[[0, 7]] = 0.5  # half red, half white
    all_red = np.zeros(11)
    all_red[0] = 1.0
    assert look_overlap(red_white, red_white) == pytest.approx(1.0)
    assert look_overlap(all_red, red_white) == pytest.approx(0.5)  # a red region shows half of its look


def test_a_two_coloured_thing_with_no_model_is_one_proposal_held_up_by_its_body(textured):
    """The library lacks the tin: no model explains its pieces, but its blue top does not reach the
    table and touches only its yellow body, which does (the support rule)."""
    library, frame, masks = textured
    from saygrasp.language import parse

    builtin = ObjectLibrary.builtin()
    r = perceive(frame, parse("pick up the yellow thing", builtin), builtin, templates=templates_for(builtin))
    tin = _covering(r, masks["tin"])
    assert len(tin) == 1 and (tin[0].mask & masks["tin"]).sum() > 0.9 * masks["tin"].sum()
    assert r.status == "ok" and (r.proposals[r.target_index].mask & masks["tin"]).sum() > 0.8 * masks["tin"].sum()
