"""A phrase pinned to where the robot saw an object (``NounPhrase.at``): the robot refers to a neighbour it
chose to set aside by where it is, not by a name a fresh view may not give it again, and two look-alikes
are then no question. Scored against the simulator's ground truth (tests may read it)."""

from __future__ import annotations

import numpy as np
import pytest

from saygrasp.app.results import PipelineResult
from saygrasp.app.set_aside import Move, pinned_command, set_aside
from saygrasp.core.command import Command, NounPhrase
from saygrasp.eval.perception_metrics import mask_iou
from saygrasp.perception import perceive

# Two red apples alike: "the apple" is a question.
SCENE = """
robot: {name: panda}
objects:
  - {name: apple, instance: left_apple, colour: red, position: [0.50, -0.15]}
  - {name: apple, instance: right_apple, colour: red, position: [0.50, 0.15]}
  - {name: can, instance: can, colour: blue, position: [0.58, 0.0], yaw_deg: 30}
"""


# Where the scene puts them (x, y on the table; the pin reads only those).
PLACES = {"left_apple": (0.50, -0.15, 0.0), "right_apple": (0.50, 0.15, 0.0), "can": (0.58, 0.0, 0.0)}


@pytest.fixture(scope="module")
def view(scene_view):
    return scene_view(SCENE)  # frame, {instance: true mask}


def _at(instance: str, dx: float = 0.0) -> tuple[float, float, float]:
    x, y, z = PLACES[instance]
    return (x + dx, y, z)


def _apple(at=None, names=("apple",), not_at=()) -> Command:
    return Command("pick", NounPhrase("apple", object_names=names, grounding_scores=(1.0,) * len(names), at=at,
                                      not_at=not_at))


def _is(view, result, instance: str) -> None:
    assert result.status == "ok", result.reason
    assert mask_iou(result.target.mask, view[1][instance]) > 0.8


def test_two_look_alikes_are_a_question_until_one_is_pinned_by_where_it_is(view, library):
    assert perceive(view[0], _apple(), library).status == "ambiguous"
    for instance in ("left_apple", "right_apple"):
        # 3 cm off the centre still means that apple; the other is 30 cm away.
        _is(view, perceive(view[0], _apple(at=_at(instance, dx=0.03)), library), instance)


def test_a_pinned_phrase_takes_the_object_for_what_this_view_sees_it_as(view, library):
    # Named "apple" when chosen, the object at the can's place is taken for what it looks like now.
    names = ("apple", *library.names())
    result = perceive(view[0], _apple(at=_at("can"), names=tuple(dict.fromkeys(names))), library)
    _is(view, result, "can")
    assert result.target_object == "can" and result.pose is not None


def test_nothing_where_it_was_seen_is_said_so(view, library):
    result = perceive(view[0], _apple(at=(0.35, 0.0, 0.0)), library)  # 15 cm from anything
    assert result.status == "not_found" and "no longer see the apple where I saw it" in result.reason


def test_a_neighbour_that_now_looks_like_the_kind_asked_for_is_not_set_aside(view, library):
    # The request asked for an apple; the neighbour chosen (a "can") is pinned where an apple stands.
    move = Move(0, "can", np.array(_at("left_apple")), "it is in the way of the apple", keep_off=("apple",))
    command = pinned_command(move, library.names())
    assert command.target.object_names[0] == "can" and set(command.target.object_names) == set(library.names())
    result = perceive(view[0], command, library)
    assert result.status == "ok" and result.target_object == "apple"

    class Pipeline:  # runs perception only: the set-aside must refuse before any grasp or motion
        def __init__(self):
            self.library = library

        def run(self, frame, driver, text, command, confirm):
            return PipelineResult(status="planned", stage="motion", perception=perceive(frame, command, library))

    action = set_aside(Pipeline(), None, view[0], move, np.zeros((0, 3)), announce=lambda message: None)
    assert action.status == "refused" and "looks like the apple asked for" in action.detail


def test_what_the_robot_put_down_is_not_taken_for_the_object_asked_for(view, library):
    # The robot set one apple aside (it is where the robot put it down, 2 cm off its centre): "the apple" is
    # the other one, and no question; with both put down, no apple is left to take.
    _is(view, perceive(view[0], _apple(not_at=(("apple", _at("left_apple", dx=0.02)),)), library), "right_apple")
    _is(view, perceive(view[0], _apple(not_at=(("apple", _at("right_apple")),)), library), "left_apple")
    both = perceive(view[0], _apple(not_at=(("apple", _at("left_apple")), ("apple", _at("right_apple")))), library)
    assert both.status == "not_found" and "besides what I moved (I see: can)" in both.reason


def test_what_is_seen_where_the_robot_put_something_down_as_another_thing_is_not_left_out(view, library):
    # A can put down where the left apple is seen: what is seen there is an apple (the can may have been
    # pushed with the apple against it), so it is not left out: the request is as it would be without it.
    plain = perceive(view[0], _apple(), library)
    after = perceive(view[0], _apple(not_at=(("can", _at("left_apple")),)), library)
    assert (after.status, after.target_index, after.reason) == (plain.status, plain.target_index, plain.reason)


def test_the_next_look_after_a_set_aside_is_for_none_of_what_was_put_down(library):
    from saygrasp.app.actions import Action
    from saygrasp.app.retry import not_where_put
    from saygrasp.language import parse

    actions = [Action("set_aside", "sponge", "it may hide the toy block", "done", "", where=(0.62, 0.1, 0.02)),
               Action("look", "toy_block", "the scene changed"),
               Action("set_aside", "can", "it may hide the toy block", "refused", "no room"),
               Action("push", "toy_block", "it is hemmed in", "done", "", where=(0.5, -0.1, 0.02))]
    command = not_where_put(parse("pick up the toy block", library), actions, "toy_block")
    assert command.target.not_at == (("sponge", (0.62, 0.1, 0.02)),)  # not the refused move, nor the block pushed
    thing = not_where_put(parse("pick up the yellow thing", library), actions, "yellow thing")
    assert len(thing.target.not_at) == 2  # a thing of no kind may be any object moved
