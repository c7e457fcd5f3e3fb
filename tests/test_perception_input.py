"""Perception on bad input: clear PerceptionErrors or a reasoned not_found, never a traceback or a confident guess."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from saygrasp.core.camera import CameraIntrinsics, RGBDFrame
from saygrasp.core.errors import PerceptionError
from saygrasp.core.command import Command, NounPhrase
from saygrasp.perception import perceive
from saygrasp.sim.scene_file import parse_scene
from saygrasp.sim.world import World


@pytest.fixture(scope="module")
def frame(library) -> RGBDFrame:
    scene = parse_scene(
        """
robot: null
objects:
  - {name: apple, instance: apple, colour: red, position: [0.5, 0.05]}
  - {name: can, instance: can, colour: blue, position: [0.45, -0.12]}
"""
    )
    with World.from_scene(scene, library, settle_s=0.2) as world:
        return world.render_rgbd()


def _cmd(name: str, colours: tuple[str, ...] = ()) -> Command:
    return Command("pick", NounPhrase(name, colours=colours, object_names=(name,) if name else (), grounding_scores=(1.0,) if name else ()))


def test_all_nan_depth_is_an_error(frame, library):
    bad = replace(frame, depth=np.full_like(frame.depth, np.nan))
    with pytest.raises(PerceptionError, match="depth"):
        perceive(bad, _cmd("apple"), library)


def test_all_zero_depth_is_an_error(frame, library):
    with pytest.raises(PerceptionError, match="valid"):
        perceive(replace(frame, depth=np.zeros_like(frame.depth)), _cmd("apple"), library)


def test_rgb_depth_size_mismatch(frame, library):
    with pytest.raises(PerceptionError, match="differ in size"):
        perceive(replace(frame, rgb=frame.rgb[:-10]), _cmd("apple"), library)


@pytest.mark.parametrize(
    "intr",
    [
        CameraIntrinsics(-500.0, 500.0, 319.5, 239.5, 640, 480),
        CameraIntrinsics(500.0, 500.0, 9000.0, 239.5, 640, 480),
        CameraIntrinsics(float("nan"), 500.0, 319.5, 239.5, 640, 480),
        CameraIntrinsics(500.0, 500.0, 319.5, 239.5, 320, 240),
    ],
)
def test_nonsensical_intrinsics(frame, library, intr):
    with pytest.raises(PerceptionError):
        perceive(replace(frame, intrinsics=intr), _cmd("apple"), library)


def test_extrinsics_must_be_a_rotation(frame, library):
    T = frame.T_world_cam.copy()
    T[:3, :3] *= 2.0
    with pytest.raises(PerceptionError, match="rotation"):
        perceive(replace(frame, T_world_cam=T), _cmd("apple"), library)


def test_empty_library(frame):
    class Empty:
        def names(self):
            return []

    with pytest.raises(PerceptionError, match="empty"):
        perceive(frame, _cmd("apple"), Empty())


def test_object_not_in_view_is_not_found_with_reason(frame, library):
    r = perceive(frame, _cmd("banana"), library)
    assert r.status == "not_found" and r.pose is None and r.target_index is None
    assert "banana" in r.reason


def test_object_seen_only_in_another_colour_is_asked_back(frame, library):
    """'the blue apple' with only a red one in view: likelier a misheard colour than an absent
    apple, so ask (status ambiguous, nothing chosen), naming the colour seen."""
    r = perceive(frame, _cmd("apple", ("blue",)), library)
    assert r.status == "ambiguous", r.reason
    assert r.seen_colours == ("red",)
    assert r.target_index is None and r.pose is None
    assert "I see no blue apple, but there is a red apple: do you mean the red apple?" == r.reason


def test_colour_asked_back_in_mandarin():
    from saygrasp.app.questions import ask_back_question

    command = Command("pick", NounPhrase("苹果", colours=("blue",), words="蓝色的苹果"), language="zh")
    assert ask_back_question(command, "perception", "...", ("red",)) == "我没看到蓝色的苹果，但是有红色的苹果，你要的是它吗？"


def test_doubted_speech_asked_back_in_mandarin():
    from saygrasp.app.questions import ask_back_question

    command = Command("pick", NounPhrase("水瓶"), language="zh")
    english = "I am not sure I understood you: I heard '刷瓶。' ..."
    assert ask_back_question(command, "language", english, heard="刷瓶。") == "我不太确定听懂了：我听到的是“刷瓶”。请再说一遍。"
    assert ask_back_question(Command("pick", NounPhrase("bottle")), "language", english, heard="x") == english


def test_unknown_object_word(frame, library):
    r = perceive(frame, Command("pick", NounPhrase("teapot")), library)
    assert r.status == "not_found" and "teapot" in r.reason


def test_empty_table_is_not_found(library):
    scene = parse_scene("robot: null\nobjects: []\n")
    with World.from_scene(scene, library, settle_s=0.0) as world:
        r = perceive(world.render_rgbd(), _cmd("apple"), library)
    assert r.status == "not_found" and "nothing" in r.reason


def test_two_identical_candidates_are_ambiguous(library):
    scene = parse_scene(
        """
robot: null
objects:
  - {name: apple, instance: a, colour: red, position: [0.5, 0.10]}
  - {name: apple, instance: b, colour: red, position: [0.5, -0.10]}
"""
    )
    with World.from_scene(scene, library, settle_s=0.2) as world:
        r = perceive(world.render_rgbd(), _cmd("apple", ("red",)), library)
    assert r.status == "ambiguous" and r.ambiguous and r.runner_up_index is not None
