"""A user's object name that starts with size or colour words ("tall mug") is that object, said whole."""

from __future__ import annotations

import dataclasses

import pytest

from saygrasp.language import Parser
from saygrasp.objects.library import ObjectLibrary


@pytest.fixture(scope="module")
def parser():
    """The built-ins plus two user objects: a "tall mug" (also a "cup") and a blue "red bull can"."""
    lib = ObjectLibrary.builtin()
    entries = {e.name: e for e in lib}
    meshes = {n: lib.mesh(n) for n in lib.names()}
    entries["tall_mug"] = dataclasses.replace(lib.get("mug"), name="tall_mug", synonyms_en=("tall mug", "cup"))
    entries["energy_can"] = dataclasses.replace(lib.get("can"), name="energy_can", synonyms_en=("red bull can",),
                                                colours=("blue", "silver"))
    meshes["tall_mug"], meshes["energy_can"] = lib.mesh("mug"), lib.mesh("can")
    return Parser(ObjectLibrary(entries, meshes))


def test_a_name_with_a_size_word_is_the_users_object_not_the_tallest_mug(parser):
    t = parser.parse("pick up the tall mug").target
    assert t.object_names == ("tall_mug",) and t.sizes == () and t.head == "tall mug"
    # Not said whole, the size is a size again: "the tall one" of the mugs.
    assert parser.parse("pick up the tallest mug").target.object_names == ("mug",)
    small = parser.parse("pick up the small tall mug").target
    assert small.object_names == ("tall_mug",) and small.sizes == ("small",)


def test_the_name_said_whole_in_every_role(parser):
    c = parser.parse("pick up the mug left of the tall mug")
    assert c.target.object_names == ("mug",) and c.relation.reference.object_names == ("tall_mug",)
    c = parser.parse("don't take the tall mug, take the mug")
    assert c.target.object_names == ("mug",) and c.exclusions[0].object_names == ("tall_mug",)


def test_a_colour_word_of_a_name_stays_a_colour_only_where_the_object_has_that_colour(parser):
    red_bull = parser.parse("pick up the red bull can").target
    assert red_bull.object_names == ("energy_can",) and red_bull.colours == ()
    # The built-in apple's "red apple": still checked for red, so a green apple is no red apple.
    apple = parser.parse("pick up the red apple").target
    assert apple.object_names == ("apple",) and apple.colours == ("red",) and apple.head == "apple"
    assert parser.parse("pick up the blue can").target.colours == ("blue",)


def test_a_built_in_name_with_a_size_word(parser):
    box = parser.parse("pick up the big box").target
    assert box.object_names == ("wide_box",) and box.sizes == ()
    cup = parser.parse("take the large cup").target  # "large cup" names nothing: a size among cups
    assert cup.sizes == ("big",) and "cup_large" in cup.object_names
