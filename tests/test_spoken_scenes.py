"""The scene-conditioned spoken benchmark's tables (eval/spoken_scenes.py) and its scorer (eval/spoken_runs.py)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from saygrasp.app.results import PipelineResult
from saygrasp.core.command import Command, NounPhrase
from saygrasp.core.spatial import SpeakerFrame
from saygrasp.eval.spoken_runs import (
    Acted,
    TableView,
    chosen_instance,
    command_key,
    judge,
)
from saygrasp.eval.spoken_scenes import (
    Skip,
    SpokenScene,
    build_scene,
    sound_alike,
    spoken_name,
)
from saygrasp.speech.sounds import (
    key_distance_en,
    phonetic_key,
    pinyin,
    sound_distance_zh,
)

RED_APPLE = {"text": "pick up the red apple", "language": "en", "target": "apple", "colours": ["red"]}


def _scenes(entry: dict, library, seeds=range(24)) -> list[SpokenScene]:
    out = [build_scene(entry, 0, library, np.random.default_rng(s)) for s in seeds]
    assert all(isinstance(s, SpokenScene) for s in out), [s for s in out if isinstance(s, Skip)]
    return out


def _by_role(scene: SpokenScene, role: str):
    return [p for p in scene.objects if p.role == role]


def _xy(p) -> np.ndarray:
    return np.array([p.x, p.y, 0.0])


def test_target_present_in_the_said_colour_with_two_to_four_distractors(library):
    for scene in _scenes(RED_APPLE, library):
        target = next(p for p in scene.objects if p.instance == scene.target)
        assert (target.name, target.colour) == ("apple", "red")
        others = _by_role(scene, "distractor") + _by_role(scene, "sound_alike")
        assert 2 <= len(others) <= 4
        assert all(library.get(p.name).variant_of != "apple" and p.name != "apple" for p in others)
        decoys = _by_role(scene, "decoy")  # a same-class decoy only ever in another colour
        assert all(p.name == "apple" and p.colour != "red" for p in decoys)
        scene.scene()  # a valid scene file
    # Half the time the colour decides (a green or yellow apple beside the red one).
    assert 0 < sum(bool(_by_role(s, "decoy")) for s in _scenes(RED_APPLE, library)) < 24


def test_sound_alike_is_the_nearest_name_by_the_phonetic_model(library):
    scenes = _scenes(RED_APPLE, library)
    placed = [s for s in scenes if s.sound_alike is not None]
    assert 0 < len(placed) < len(scenes)  # with probability 0.5
    for s in placed:
        assert [p.name for p in _by_role(s, "sound_alike")] == [s.sound_alike]
    said = phonetic_key(spoken_name(library, "apple", "en"))
    others = [n for n in library.names() if n != "apple" and not library.get(n).variant_of]
    best = min(key_distance_en(said, phonetic_key(spoken_name(library, n, "en"))) for n in others)
    assert key_distance_en(said, phonetic_key(spoken_name(library, placed[0].sound_alike, "en"))) == best
    # "cup" sounds most like "can" (both K-vowel-stop): the model finds it, not a list.
    assert sound_alike(library, "cup", "en") == "can"
    zh = sound_alike(library, "bowl", "zh")
    d = sound_distance_zh(pinyin("碗"), pinyin(spoken_name(library, zh, "zh")))
    assert all(d <= sound_distance_zh(pinyin("碗"), pinyin(spoken_name(library, n, "zh")))
               for n in library.names() if n != "bowl" and not library.get(n).variant_of)


@pytest.mark.parametrize("relation,side", [("left_of mug", "left"), ("right_of mug", "right"),
                                           ("behind bowl", "back"), ("in_front_of can", "front")])
def test_relation_anchor_with_the_target_on_the_said_side(library, relation, side):
    entry = {"text": "t", "language": "en", "target": "apple", "relation": relation}
    speaker = SpeakerFrame()
    measure = speaker.leftness if side in ("left", "right") else speaker.frontness
    sign = 1 if side in ("left", "front") else -1
    for scene in _scenes(entry, library, range(6)):
        (anchor,) = _by_role(scene, "anchor")
        (target,), (decoy,) = _by_role(scene, "target"), _by_role(scene, "decoy")
        assert anchor.name == relation.split()[1] and decoy.name == target.name == "apple"
        assert sign * (measure(_xy(target)) - measure(_xy(anchor))) > 0.05
        assert sign * (measure(_xy(decoy)) - measure(_xy(anchor))) < 0.01  # the decoy not on the said side


def test_near_and_ordinal_tables(library):
    near = {"text": "t", "language": "en", "target": "apple", "relation": "near can"}
    for scene in _scenes(near, library, range(6)):
        (anchor,), (target,), (decoy,) = (_by_role(scene, r) for r in ("anchor", "target", "decoy"))
        assert np.hypot(target.x - anchor.x, target.y - anchor.y) + 0.1 < np.hypot(decoy.x - anchor.x, decoy.y - anchor.y)
    second = {"text": "t", "language": "en", "target": "cup", "selector": "ordinal 2 right"}
    for scene in _scenes(second, library, range(6)):
        row = sorted((p for p in scene.objects if p.name == "cup"), key=lambda p: -p.y)  # right = world +y
        assert len(row) >= 3 and row[1].instance == scene.target


def test_distractors_never_share_a_name_with_the_target(library):
    box = {"text": "pick up the box", "language": "en", "target": "cereal_box|wide_box"}
    cup_zh = {"text": "把杯子给我", "language": "zh", "target": "cup|cup_large"}
    for entry, banned in ((box, {"wide_box", "cereal_box"}), (cup_zh, {"mug", "cup_large"})):  # 杯子 names the mug too
        for scene in _scenes(entry, library):
            assert not banned & {p.name for p in scene.objects if p.role != "target"}


def test_anchor_in_the_said_colour(library):
    entry = {"text": "grab the mug left of the red bowl", "language": "en", "target": "mug", "relation": "left_of bowl"}
    for seed in range(4):
        scene = build_scene(entry, 0, library, np.random.default_rng(seed), anchor_colours=("red",))
        assert [(p.name, p.colour) for p in _by_role(scene, "anchor")] == [("bowl", "red")]


def test_commands_without_one_intended_object_are_skipped(library):
    rng = np.random.default_rng(0)
    for entry in ({"text": "pick up the teapot", "status": "rejected"}, {"text": "pick up the one on the left",
                  "target": "*", "selector": "superlative leftmost"},
                  {"text": "t", "target": "ball", "selector": "superlative biggest"}):
        assert isinstance(build_scene({"language": "en", **entry}, 3, library, rng), Skip)


# -- scoring on hand-made results ------------------------------------------------------------------


@dataclass
class _Chosen:
    mask: np.ndarray


@dataclass
class _Perception:
    target: _Chosen | None


def _view() -> TableView:
    labels = np.zeros((4, 6), np.int16)
    labels[:, 0:2], labels[:, 3:5] = 1, 2
    return TableView(None, np.zeros(7), 0.08, labels, {1: "target_0", 2: "sound_alike_1"},  # type: ignore[arg-type]
                     {"target_0": 8, "sound_alike_1": 8})


def _mask(cols) -> np.ndarray:
    m = np.zeros((4, 6), bool)
    m[:, cols] = True
    return m


def test_judge_right_wrong_asked_refused():
    view = _view()
    result = PipelineResult(status="error", stage="perception")

    def acted(status, cols=None):
        return Acted(status, "grasp", "", "", _Perception(None if cols is None else _Chosen(_mask(cols))),  # type: ignore[arg-type]
                     acts=status in ("chosen", "planned"))

    assert judge(acted("chosen", slice(0, 3)), result, view, "target_0").verdict == "right"  # 8 of 12 px on it
    wrong = judge(acted("planned", slice(3, 5)), result, view, "target_0")
    assert (wrong.verdict, wrong.chosen) == ("wrong", "sound_alike_1")
    nothing = judge(acted("chosen", slice(2, 3)), result, view, "target_0")  # a mask on no object
    assert (nothing.verdict, nothing.chosen) == ("wrong", None)
    assert judge(acted("ambiguous"), result, view, "target_0").verdict == "asked"
    assert judge(acted("rejected"), result, view, "target_0").verdict == "refused"
    assert judge(acted("failed", slice(0, 2)), result, view, "target_0").verdict == "refused"
    assert chosen_instance(None, view) is None


def test_command_key_ignores_the_words_not_the_slots():
    a = Command("pick", NounPhrase("apple", colours=("red",), object_names=("apple",), words="the red apple"),
                text="pick up the red apple")
    b = Command("pick", NounPhrase("apple", colours=("red",), object_names=("apple",), words="red apple"),
                text="Pick up the red apple.")
    c = Command("pick", NounPhrase("apple", colours=("green",), object_names=("apple",)), text="pick up the red apple")
    assert command_key(a) == command_key(b) != command_key(c)


# -- end to end, one recording ----------------------------------------------------------------------


@pytest.mark.slow
def test_one_recording_at_its_table_chooses_the_red_apple(library):
    from pathlib import Path

    from saygrasp.app.config import PipelineConfig
    from saygrasp.app.frame_run import robot_model
    from saygrasp.app.pipeline import Pipeline
    from saygrasp.eval.spoken_runs import PerceptionCache, render_table, run_command
    from saygrasp.speech.audio import load_audio
    from saygrasp.speech.recordings import Recordings

    # A seed whose table has a decoy apple in another colour: only the heard colour picks the right one.
    scene = next(s for s in _scenes(RED_APPLE, library) if _by_role(s, "decoy"))
    view = render_table(scene, library)
    assert view.visible_px[scene.target] > 300
    T = scene.scene().robot.T_world_base
    pipeline = Pipeline(library, robot_model("panda", T), PipelineConfig(execute=False), T_world_base=T)
    cache = PerceptionCache()
    typed = judge(*run_command(pipeline, view, text=scene.text, cache=cache), view, scene.target)
    assert (typed.verdict, typed.chosen) == ("right", scene.target)
    wav = Recordings.load(Path(__file__).parent / "data" / "recordings" / "en-joe").audio_for(scene.text)
    spoken = judge(*run_command(pipeline, view, audio=load_audio(wav), cache=cache), view, scene.target)
    assert spoken.verdict == "right" and "red apple" in (spoken.heard or "").lower()
