"""The look made ahead (perception/look.py): a command's answer on it is the answer perceive gives alone."""

from __future__ import annotations

import threading

import numpy as np
import pytest

from saygrasp.core.command import Command, NounPhrase
from saygrasp.perception import perceive, templates_for
from saygrasp.perception.look import colour_key, look
from saygrasp.sim.scene_file import parse_scene
from saygrasp.sim.world import World

SCENE = """
robot: {name: panda}
objects:
  - {name: apple, instance: red_apple, colour: red, position: [0.50, -0.15]}
  - {name: apple, instance: green_apple, colour: green, position: [0.45, 0.12]}
  - {name: can, instance: can, colour: blue, position: [0.55, 0.0], yaw_deg: 30}
  - {name: toy_block, instance: small_block, colour: red, position: [0.42, 0.02], yaw_deg: 40}
"""


@pytest.fixture(scope="module")
def frame(library):
    with World.from_scene(parse_scene(SCENE), library, settle_s=0.3) as world:
        return world.render_rgbd()


def _cmd(name, colours=()):
    return Command("pick", NounPhrase(name, colours=colours, object_names=(name,), grounding_scores=(1.0,)))


@pytest.mark.parametrize("command", [_cmd("apple", ("red",)), _cmd("can"), _cmd("apple", ("green",)), _cmd("banana")],
                         ids=["red apple", "can", "green apple", "absent banana"])
def test_a_command_decided_on_a_look_made_ahead_gets_perceives_answer(frame, library, command):
    templates = templates_for(library)
    alone = perceive(frame, command, library, templates=templates)
    ahead = look(frame, library, templates=templates, colours="seen")
    assert ahead.ready(colour_key(command.target.colours)) or command.target.colours
    decided = perceive(frame, command, library, templates=templates, scene=ahead)
    assert decided.status == alone.status and decided.target_index == alone.target_index
    assert decided.reason == alone.reason
    if alone.pose is not None:
        np.testing.assert_allclose(decided.pose.T_world_obj, alone.pose.T_world_obj, atol=1e-9)
    assert decided.timings["points_table"] == 0.0  # nothing of the look was made again


def test_seen_colours_are_segmented_ahead_and_a_look_serves_two_threads(frame, library):
    ahead = look(frame, library, colours="seen")
    keys = ahead.seen_colours()
    assert ("red",) in keys and ("blue",) in keys and ("green",) in keys  # the scene's object colours
    assert all(ahead.ready(k) for k in [(), *keys])
    fresh = look(frame, library)  # nothing segmented yet: two threads ask for the same hint at once
    out = []
    threads = [threading.Thread(target=lambda: out.append(fresh.segmentation(("red",)))) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert out[0] is out[1] and len(out[0].proposals) == len(ahead.segmentation(("red",)).proposals)


def test_what_is_seen_before_any_command(frame, library):
    """seen_objects: the apple is here in red and in green, the can in blue; no banana, no bowl."""
    from saygrasp.perception.seen import seen_objects

    seen = seen_objects(look(frame, library))
    assert len(seen) == 4
    red_apple, p_red = seen.best(("apple",), ("red",))
    green_apple, p_green = seen.best(("apple",), ("green",))
    assert p_red > 0.5 and p_green > 0.5 and red_apple != green_apple
    assert seen.centroids[red_apple][1] < seen.centroids[green_apple][1]  # red on the speaker's left (-y)
    assert seen.best(("can",), ("blue",))[1] > 0.5
    assert seen.best(("can",), ("red",))[1] < 0.2  # the can is here, but not red
    assert seen.best(("banana",))[1] < 0.1 and seen.best(("bowl",))[1] < 0.1
