"""Exclusions and unexplained words: the arm does what was said, or nothing.

Parses in English and Mandarin, then end to end through perception on rendered
scenes: an excluded object is never chosen, and what is left decides or asks.
"""

from __future__ import annotations

import numpy as np
import pytest

from saygrasp.language import Parser


@pytest.fixture(scope="module")
def parser(library):
    return Parser(library)


def _ex(c):
    return [(e.object_name, e.colours) for e in c.exclusions]


@pytest.mark.parametrize("text,target,target_colours,excluded", [
    ("pick up the apple, not the red one", "apple", (), [("apple", ("red",))]),
    ("pick up the apple but not the red one", "apple", (), [("apple", ("red",))]),
    ("pick up any apple but not the red one", "apple", (), [("apple", ("red",))]),
    ("take the apple except the red one", "apple", (), [("apple", ("red",))]),
    ("take the apple except for the green one", "apple", (), [("apple", ("green",))]),
    ("grab the mug other than the blue one", "mug", (), [("mug", ("blue",))]),
    ("grab the mug apart from the white one", "mug", (), [("mug", ("white",))]),
    ("get me the apple excluding the yellow one", "apple", (), [("apple", ("yellow",))]),
    ("pick up the apple that is not red", "apple", (), [("apple", ("red",))]),
    ("don't pick the red apple, pick the green one", "apple", ("green",), [("apple", ("red",))]),
    ("do not take the banana but the lemon", "lemon", (), [("banana", ())]),
    ("pick up the lemon instead of the banana", "lemon", (), [("banana", ())]),
])
def test_english_exclusion_is_never_the_target(parser, text, target, target_colours, excluded):
    c = parser.parse(text)
    assert c.status == "ok", (text, c.message)
    assert c.target.object_name == target and c.target.colours == target_colours, (text, c.target)
    assert _ex(c) == excluded, (text, c.exclusions)


@pytest.mark.parametrize("text,excluded", [
    ("pick up anything but the block", ["toy_block"]),
    ("pick up anything except the block", ["toy_block"]),
    ("give me something other than the mug", ["mug"]),
    ("grab everything except the ball and the mug", ["ball", "mug"]),
])
def test_anything_but_is_any_object_less_the_exclusions(parser, library, text, excluded):
    c = parser.parse(text)
    assert c.status == "ok", (text, c.message)
    assert set(c.target.object_names) == set(library.names())  # any known object
    assert [e.object_name for e in c.exclusions] == excluded


@pytest.mark.parametrize("text", ["not the red one", "except the mug", "anything but", "not the block please"])
def test_exclusion_alone_is_asked_what_to_pick(parser, text):
    c = parser.parse(text)
    assert c.status != "ok", text
    if c.exclusions:
        assert c.status == "ambiguous" and "pick up" in c.message


def test_negated_command_alone_is_refused(parser):
    c = parser.parse("don't pick up the apple")
    assert c.status == "rejected" and "positive" in c.message and _ex(c) == [("apple", ())]


@pytest.mark.parametrize("text", ["pick up the apple, not the apple", "pick up the red apple except the apples"])
def test_excluding_the_whole_target_is_asked(parser, text):
    assert parser.parse(text).status == "ambiguous"


def test_unknown_excluded_object_is_refused(parser):
    # "anything but the teapot": the unknown word may be a misheard object in view; never ignore it.
    c = parser.parse("pick up anything but the teapot")
    assert c.status == "rejected" and "teapot" in c.message


def test_exclusion_by_place_or_rank_is_asked(parser):
    c = parser.parse("pick up the apple, not the one left of the mug")
    assert c.status == "ambiguous" and "leave out" in c.message


@pytest.mark.parametrize("text,words", [
    ("the left one on the right", ("'left'", "'right'")),
    ("pick up the big small cup", ("'big'", "'small'")),
    ("pick up the red green apple", ("'red'", "'green'")),
    ("pick up the leftmost cup on the right", ("'leftmost'", "'right'")),
    ("pick up the apple that is not on the plate", ("'not on the plate'",)),
    ("pick up the biggest red ball on the left", ("'left'",)),
])
def test_contradictory_or_unused_words_are_asked_back(parser, text, words):
    c = parser.parse(text)
    assert c.status == "ambiguous", (text, c)
    for w in words:
        assert w in c.message, (text, c.message)


@pytest.mark.parametrize("text", ["pick up the red and green ball", "pick the last apple on the right",
                                  "I want a red apple to quench my thirst", "can I have the orange"])
def test_words_the_parse_uses_are_not_asked_about(parser, text):
    assert parser.parse(text).status == "ok", text


# ---------------------------------------------------------------- Mandarin

@pytest.mark.parametrize("text,target,target_colours,excluded", [
    ("拿苹果，不要红色的", "apple", (), [("apple", ("red",))]),
    ("拿起苹果，不是红色的那个", "apple", (), [("apple", ("red",))]),
    ("别拿红色的苹果，拿绿色的", "apple", ("green",), [("apple", ("red",))]),
    ("除了红色的苹果以外，给我一个苹果", "apple", (), [("apple", ("red",))]),
])
def test_mandarin_exclusion_is_never_the_target(parser, text, target, target_colours, excluded):
    c = parser.parse(text)
    assert c.status == "ok", (text, c.message)
    assert c.target.object_name == target and c.target.colours == target_colours, (text, c.target)
    assert _ex(c) == excluded, (text, c.exclusions)


@pytest.mark.parametrize("text,excluded", [
    ("除了积木以外，随便拿一个", ["toy_block"]),
    ("拿起除了积木之外的任何东西", ["toy_block"]),
])
def test_mandarin_anything_but(parser, library, text, excluded):
    c = parser.parse(text)
    assert c.status == "ok", (text, c.message)
    assert set(c.target.object_names) == set(library.names())
    assert [e.object_name for e in c.exclusions] == excluded


@pytest.mark.parametrize("text", ["不要红色的苹果", "除了苹果以外"])
def test_mandarin_exclusion_alone_is_not_run(parser, text):
    assert parser.parse(text).status != "ok"


def test_mandarin_negated_command_stays_refused(parser):
    assert parser.parse("不要拿苹果").status == "rejected"


# ---------------------------------------------------------------- end to end through perception

_CAMERA = """
robot: {name: panda}
table: {height: 0.0}
cameras:
  - {name: front, position: [1.2, 0.0, 0.75], look_at: [0.5, 0.0, 0.0], fovy_deg: 45, width: 640, height: 480}
objects:
"""


def _chosen(result, masks) -> str | None:
    """The true instance under the chosen proposal (most overlapping pixels)."""
    if result.target is None:
        return None
    overlap = {name: int(np.logical_and(m, result.target.mask).sum()) for name, m in masks.items()}
    return max(overlap, key=overlap.get)


def _perceive(scene_view, library, parser, objects: str, text: str):
    from saygrasp.perception import perceive

    frame, masks = scene_view(_CAMERA + objects)
    command = parser.parse(text)
    assert command.status == "ok", command.message
    return perceive(frame, command, library), masks


_TABLETOP = """
  - {name: apple, instance: red_apple, colour: red, position: [0.50, -0.15]}
  - {name: mug, instance: mug, colour: white, position: [0.52, 0.05], yaw_deg: 90}
  - {name: apple, instance: green_apple, colour: green, position: [0.60, 0.20]}
  - {name: toy_block, instance: block, colour: blue, position: [0.40, -0.02], yaw_deg: 20}
"""


@pytest.mark.slow
def test_the_apple_not_the_red_one_takes_the_green_apple(scene_view, library, parser):
    result, masks = _perceive(scene_view, library, parser, _TABLETOP, "pick up the apple, not the red one")
    assert result.status == "ok", result.reason
    assert _chosen(result, masks) == "green_apple"
    red = {i for i, p in enumerate(result.proposals) if np.logical_and(p.mask, masks["red_apple"]).sum() > 0.5 * p.n_pixels}
    assert red and red <= set(result.excluded)


@pytest.mark.slow
def test_anything_but_the_block_takes_the_only_other_object(scene_view, library, parser):
    objects = """
  - {name: toy_block, instance: block, colour: blue, position: [0.45, -0.10], yaw_deg: 20}
  - {name: mug, instance: mug, colour: white, position: [0.55, 0.12], yaw_deg: 90}
"""
    result, masks = _perceive(scene_view, library, parser, objects, "pick up anything but the block")
    assert result.status == "ok", result.reason
    assert _chosen(result, masks) == "mug"


@pytest.mark.slow
def test_anything_but_the_block_among_three_others_asks(scene_view, library, parser):
    result, _ = _perceive(scene_view, library, parser, _TABLETOP, "pick up anything but the block")
    assert result.status == "ambiguous", result.reason
    assert len(result.options) >= 2 and all("block" not in o for o in result.options)
    assert "which one" in result.reason


@pytest.mark.slow
def test_nothing_left_after_the_exclusion_is_refused(scene_view, library, parser):
    objects = """
  - {name: apple, instance: red_apple, colour: red, position: [0.50, -0.10]}
  - {name: mug, instance: mug, colour: white, position: [0.55, 0.12], yaw_deg: 90}
"""
    result, _ = _perceive(scene_view, library, parser, objects, "pick up the apple, not the red one")
    assert result.status == "not_found" and result.target is None, result.reason
    assert "nothing is left" in result.reason


@pytest.mark.parametrize("text", [
    "Pick up the apple, out of the red one.",  # Whisper's readings of espeak "..., not the X one"
    "Pick up the pen, heart of yellow one.",
    "Give me the book, a top of a black one.",
    "Pick up the yellow sponge, heart, pink, one.",
    "Give me the plate, put out the green one.",
    "grab the cup. Above the small one.",
    "Pick up the cup, the left of it, elephant.",  # Whisper's reading of "the cup left of the elephant"
])
def test_a_set_aside_fragment_that_describes_an_object_is_asked_back(parser, text):
    command = parser.parse(text)
    assert command.status == "ambiguous" and "could not use" in command.message


@pytest.mark.parametrize("text", [
    "right, now pick up the smallest ball",
    "It has been a long day and I am tired, but could you pass me the blue mug",
    "pick up the cup, I left it there",  # "left" as a verb places nothing
])
def test_rambling_that_describes_no_object_is_still_set_aside(parser, text):
    assert parser.parse(text).status == "ok"


def test_a_motion_preposition_on_what_to_pick_is_asked_back(parser):
    """'to' says where something goes: on a pick it locates nothing (Whisper's '..., to the yellow one' for
    '..., not the yellow one'); moving, giving and the speaker keep their meaning."""
    asked = parser.parse("Pick up the apple to the yellow one.")
    assert asked.status == "ambiguous" and "to the yellow one" in asked.message
    for text in ("bring the cup to the plate", "take the banana to the bowl", "grab the apple, to me",
                 "grab the cup to the left of the mug", "pick the apple closest to me"):
        assert parser.parse(text).status == "ok", text
