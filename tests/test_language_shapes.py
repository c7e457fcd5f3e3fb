"""Shape words in commands, English and Mandarin: modifiers like colours and sizes, and shape nouns.

"the round blue thing" is any round blue object; "the cylinder" names no library object, only a
shape (``NounPhrase.unlisted``); a shape word the library knows keeps its library meaning ("the box",
"方块"), and an unknown noun is still refused.
"""

from __future__ import annotations

import json

import pytest

from saygrasp.language import Parser
from saygrasp.language.exclusions_en import content_words
from saygrasp.language.shapes import merge_shapes, shape_adjective

ROUND = ("sphere", "cylinder")


@pytest.fixture(scope="module")
def parser(library):
    return Parser(library)


def _ok(parser, text):
    c = parser.parse(text)
    assert c.status == "ok", (text, c.message)
    return c


# ------------------------------------------------------------------ the merging rule

def test_shape_words_keep_the_classes_common_to_all_else_their_union():
    assert merge_shapes([]) == ()
    assert merge_shapes([ROUND]) == ROUND
    assert merge_shapes([ROUND, ("cylinder",)]) == ("cylinder",)  # "round cylindrical"
    assert merge_shapes([ROUND, ROUND]) == ROUND  # no duplicates
    assert merge_shapes([("flat",), ROUND]) == ("flat", "sphere", "cylinder")  # "flat round": a disc


def test_messages_say_the_shape_unless_the_noun_says_it():
    assert shape_adjective(ROUND, "thing") == "round"
    assert shape_adjective(("box",), "one") == "boxy"
    assert shape_adjective(("cylinder",), "cylinder") == ""
    assert shape_adjective(ROUND, "cylinder") == "round"  # "the cylinder, not the round one"
    assert shape_adjective(("cylinder",), "圆柱") == ""
    assert shape_adjective((), "apple") == ""


# ------------------------------------------------------------------ English

@pytest.mark.parametrize("text,head,colours,sizes,shapes", [
    ("pick up the round blue thing", "thing", ("blue",), (), ROUND),
    ("pick up the blue round thing", "thing", ("blue",), (), ROUND),
    ("pick up the small boxy object", "object", (), ("small",), ("box",)),
    ("pick up the flat one", "one", (), (), ("flat",)),
    ("pick up the box shaped thing", "thing", (), (), ("box",)),
    ("pick up the odd-shaped item", "item", (), (), ("irregular",)),
    ("pick up the round cylindrical thing", "thing", (), (), ("cylinder",)),
    ("pick up the round and flat thing", "thing", (), (), ("sphere", "cylinder", "flat")),
    ("pick up the round", "one", (), (), ROUND),  # an adjective alone, as "the red"
    ("pick up the blue flat", "one", ("blue",), (), ("flat",)),
])
def test_english_shape_words_are_modifiers_of_a_wildcard(parser, text, head, colours, sizes, shapes):
    t = _ok(parser, text).target
    assert (t.head, t.colours, t.sizes, t.shapes) == (head, colours, sizes, shapes)
    assert t.unlisted and len(t.object_names) > 1  # any object, one the library lacks included


def test_english_shape_said_apart_describes_the_noun_before(parser):
    for text in ("pick up the mug, round", "pick up the mug, the round one"):
        t = _ok(parser, text).target
        assert (t.object_name, t.shapes) == ("mug", ROUND), text


def test_english_shape_word_on_a_library_noun(parser):
    t = _ok(parser, "pick up the big red round ball").target
    assert (t.object_name, t.colours, t.sizes, t.shapes) == ("ball", ("red",), ("big",), ROUND)
    assert not t.unlisted
    t = _ok(parser, "grab the square plate").target
    assert (t.object_names, t.shapes) == (("plate",), ("box",))


@pytest.mark.parametrize("text,head,colours,shapes", [
    ("pick up the cylinder", "cylinder", (), ("cylinder",)),
    ("pick up the blue tube", "tube", ("blue",), ("cylinder",)),
    ("pick up the sphere", "sphere", (), ("sphere",)),
    ("grab the round cylinder", "cylinder", (), ("cylinder",)),
    ("give me the disc", "disc", (), ("flat",)),
])
def test_english_shape_noun_names_no_library_object(parser, text, head, colours, shapes):
    c = _ok(parser, text)
    t = c.target
    assert (t.head, t.colours, t.shapes, t.object_names) == (head, colours, shapes, ())
    assert t.unlisted


def test_shape_noun_with_a_relation(parser):
    c = _ok(parser, "pick up the sphere left of the bowl")
    assert (c.target.head, c.target.shapes, c.target.object_names) == ("sphere", ("sphere",), ())
    assert c.relation is not None and c.relation.kind == "left_of" and c.relation.reference.object_name == "bowl"


def test_english_shapes_on_a_relation_reference(parser):
    c = _ok(parser, "pick up the apple next to the round thing")
    assert c.target.object_name == "apple" and c.target.shapes == ()
    ref = c.relation.reference
    assert (c.relation.kind, ref.head, ref.shapes) == ("near", "thing", ROUND)
    c = _ok(parser, "pick up the flat one left of the mug")
    assert (c.target.head, c.target.shapes) == ("one", ("flat",))
    assert c.relation.kind == "left_of" and c.relation.reference.object_name == "mug"
    c = _ok(parser, "pick up the cup between the sphere and the mug")
    assert (c.relation.reference.head, c.relation.reference.shapes, c.relation.reference.object_names) == (
        "sphere", ("sphere",), ())
    assert c.relation.reference2.object_name == "mug"


def test_english_shapes_on_a_destination(parser):
    c = _ok(parser, "put the apple on the flat thing")
    assert c.action == "place" and c.destination.kind == "on"
    assert (c.destination.reference.head, c.destination.reference.shapes) == ("thing", ("flat",))
    c = _ok(parser, "put the cylinder on the plate")
    assert (c.target.head, c.target.object_names, c.target.shapes) == ("cylinder", (), ("cylinder",))
    assert c.destination.reference.object_name == "plate"


def test_english_exclusion_with_a_shape(parser):
    c = _ok(parser, "pick up anything but the round one")
    assert c.target.head == "anything" and c.target.shapes == ()
    assert [(e.shapes, len(e.object_names) > 1) for e in c.exclusions] == [(ROUND, True)]
    c = _ok(parser, "pick up the apple, not the round one")
    assert [(e.object_name, e.shapes) for e in c.exclusions] == [("apple", ROUND)]
    # An elliptic "one" takes a shape noun's shape with its noun.
    c = _ok(parser, "pick up the cylinder, not the blue one")
    assert [(e.head, e.colours, e.shapes, e.object_names) for e in c.exclusions] == [("cylinder", ("blue",), ("cylinder",), ())]
    c = _ok(parser, "pick up the cylinder, not the sphere")
    assert [(e.head, e.shapes) for e in c.exclusions] == [("sphere", ("sphere",))]


def test_an_exclusion_that_covers_a_shape_target_is_asked_about(parser):
    c = parser.parse("pick up the red cylinder, not the cylinder")
    assert c.status == "ambiguous", c.message
    c = parser.parse("pick up the cylinder, not the round one")  # every cylinder is round
    assert c.status == "ambiguous" and "round cylinder" in c.message, c.message


def test_a_library_noun_that_is_a_shape_word_stays_as_today(parser):
    for text, names in (("pick up the box", ("cereal_box", "wide_box")),
                        ("pick up the blue cube", ("toy_block", "toy_block_large")),
                        ("pick up the ball", ("ball", "ball_large"))):
        t = _ok(parser, text).target
        assert t.object_names == names and t.shapes == () and not t.unlisted, text
    c = _ok(parser, "pick up the ball beside the box")
    assert c.relation.reference.object_names == ("cereal_box", "wide_box") and c.relation.reference.shapes == ()


def test_an_unknown_noun_is_still_refused(parser):
    for text in ("pick up the duck", "pick up the round duck", "pick up the metal cylinder"):
        c = parser.parse(text)
        assert c.status == "rejected" and "I don't know" in c.message, (text, c.message)


def test_english_shape_words_are_accounted_for(parser):
    kinds = {w.text: (w.kind, w.value) for w in content_words("the round blue thing".split(), parser.grounder.vocab)}
    assert kinds["round"] == ("shape", "sphere cylinder")
    assert "box" not in {w.text for w in content_words("the box".split(), parser.grounder.vocab) if w.kind == "shape"}
    # A shape word the command does not use is asked back, as an unused colour is.
    c = parser.parse("pick up the apple that is round")  # as "that is big"
    assert c.status == "ambiguous" and "'round'" in c.message, c.message


def test_shapes_are_in_the_command_dict(parser):
    d = _ok(parser, "pick up the round blue thing").to_dict()
    assert tuple(d["target"]["shapes"]) == ROUND
    json.dumps(d)  # the session writes it as JSON


# ------------------------------------------------------------------ Mandarin

@pytest.mark.parametrize("text,head,colours,sizes,shapes", [
    ("拿起蓝色的圆柱形的东西", "东西", ("blue",), (), ("cylinder",)),
    ("拿起圆的东西", "东西", (), (), ROUND),
    ("把扁的东西拿起来", "东西", (), (), ("flat",)),
    ("拿起那个球形的东西", "东西", (), (), ("sphere",)),
    ("拿起方的东西", "东西", (), (), ("box",)),
    ("拿起小的圆的东西", "东西", (), ("small",), ROUND),
    ("拿起圆的", "那个", (), (), ROUND),
])
def test_mandarin_shape_words_are_modifiers(parser, text, head, colours, sizes, shapes):
    t = _ok(parser, text).target
    assert (t.head, t.colours, t.sizes, t.shapes) == (head, colours, sizes, shapes)
    assert t.unlisted


def test_mandarin_shape_word_on_a_library_noun(parser):
    t = _ok(parser, "拿起扁平的书").target
    assert (t.object_name, t.shapes) == ("book", ("flat",))


@pytest.mark.parametrize("text,head,colours,shapes", [
    ("拿起圆柱", "圆柱", (), ("cylinder",)),
    ("拿起蓝色的圆柱", "圆柱", ("blue",), ("cylinder",)),
    ("拿起立方体", "立方体", (), ("box",)),
])
def test_mandarin_shape_noun_names_no_library_object(parser, text, head, colours, shapes):
    t = _ok(parser, text).target
    assert (t.head, t.colours, t.shapes, t.object_names) == (head, colours, shapes, ())
    assert t.unlisted


def test_mandarin_shapes_on_references_and_destinations(parser):
    c = _ok(parser, "拿起马克杯左边的圆的东西")
    assert (c.target.head, c.target.shapes) == ("东西", ROUND)
    assert c.relation.kind == "left_of" and c.relation.reference.object_name == "mug"
    c = _ok(parser, "拿起圆柱左边的苹果")
    assert c.target.object_name == "apple" and c.target.shapes == ()
    assert (c.relation.reference.head, c.relation.reference.shapes, c.relation.reference.object_names) == (
        "圆柱", ("cylinder",), ())
    c = _ok(parser, "把苹果放在扁的东西上")
    assert c.action == "place" and c.destination.reference.shapes == ("flat",)


def test_mandarin_exclusion_with_a_shape(parser):
    c = _ok(parser, "除了圆的东西以外随便拿一个")
    assert c.target.shapes == () and [e.shapes for e in c.exclusions] == [ROUND]
    c = _ok(parser, "不要圆的，拿起方的东西")
    assert c.target.shapes == ("box",) and [e.shapes for e in c.exclusions] == [ROUND]
    c = _ok(parser, "拿起圆柱，不要蓝色的")
    assert [(e.head, e.colours, e.shapes) for e in c.exclusions] == [("圆柱", ("blue",), ("cylinder",))]


def test_mandarin_library_noun_that_is_a_shape_word_stays_as_today(parser):
    for text, names in (("拿起方块", ("toy_block", "toy_block_large")), ("拿起球", ("ball", "ball_large")),
                        ("拿起圆珠笔", ("pen",))):
        t = _ok(parser, text).target
        assert t.object_names == names and t.shapes == () and not t.unlisted, text


def test_mandarin_unknown_noun_is_still_refused(parser):
    c = parser.parse("拿起球形的鸭子")
    assert c.status == "rejected" and "鸭子" in c.message, c.message


def test_mandarin_unused_shape_word_is_asked_back(parser):
    c = parser.parse("拿起圆柱或者球形的东西")
    assert c.status == "ambiguous", c.message


def test_english_and_mandarin_give_the_same_shapes(parser):
    for en, zh in (("pick up the round blue thing", "拿起蓝色的圆的东西"),
                   ("pick up the flat thing", "把扁的东西拿起来"),
                   ("pick up the cylindrical thing left of the mug", "拿起马克杯左边的圆柱形的东西")):
        a, b = _ok(parser, en), _ok(parser, zh)
        assert (a.target.colours, a.target.shapes) == (b.target.colours, b.target.shapes), (en, zh)
        assert (a.relation.kind if a.relation else None) == (b.relation.kind if b.relation else None)


# ------------------------------------------------------------------ carried along by the session

def test_slot_key_tells_shapes_apart(parser):
    from saygrasp.core.command import slot_key

    assert slot_key(parser.parse("pick up the round thing")) != slot_key(parser.parse("pick up the flat thing"))
    assert slot_key(parser.parse("pick up the round thing")) == slot_key(parser.parse("grab the round thing"))
    assert slot_key(parser.parse("anything but the round one")) != slot_key(parser.parse("anything but the flat one"))


def test_follow_ups_and_answers_keep_the_shapes(parser):
    from saygrasp.app.dialogue import merge
    from saygrasp.app.followup import Recent, follow_up

    blue = follow_up(parser.parse("and the blue one"), Recent(parser.parse("pick up the cylinder"), ""))
    assert (blue.target.head, blue.target.colours, blue.target.shapes) == ("cylinder", ("blue",), ("cylinder",))
    assert blue.target.unlisted
    round_ = follow_up(parser.parse("and the round one"), Recent(parser.parse("pick up the red apple"), "apple"))
    assert (round_.target.object_name, round_.target.shapes) == ("apple", ROUND)
    merged = merge(parser.parse("pick up the apple"), parser.parse("the flat one"), "the flat one")
    assert (merged.target.object_name, merged.target.shapes) == ("apple", ("flat",))
