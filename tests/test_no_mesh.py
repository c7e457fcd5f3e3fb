"""Objects the library has no model of: found by colour, shape and place, posed and shaped from the
view alone, grasped (issue: objects it has never seen, section 2)."""

from __future__ import annotations

import numpy as np
import pytest

from saygrasp.core.command import NounPhrase
from saygrasp.eval.unlisted import describe
from saygrasp.language import parse
from saygrasp.objects.library import ObjectLibrary
from saygrasp.perception import perceive
from saygrasp.perception.grounding import UNKNOWN
from saygrasp.perception.pose_observed import complete_points, mirror_plane
from saygrasp.sim import ground_truth as gt
from saygrasp.sim.world import World

DEMO = "src/saygrasp/assets/demo_scene.yaml"
HIDDEN = ("banana", "toy_block", "can")


@pytest.fixture(scope="module")
def demo():
    """The demo table, with the banana, the yellow block and the blue can unknown to the pipeline."""
    full = ObjectLibrary.builtin()
    world = World.from_file(DEMO, full)
    frame = world.render_rgbd()
    poses = gt.object_poses(world)
    world.close()
    return full.without(HIDDEN), frame, poses, full


def _perceive(demo, text):
    lib, frame, _, _ = demo
    command = parse(text, lib)
    assert command.status == "ok", command.message
    return perceive(frame, command, lib)


def test_a_generic_phrase_may_mean_an_object_with_no_model():
    assert NounPhrase("thing").unlisted and NounPhrase("东西").unlisted
    assert not NounPhrase("apple", object_names=("apple",)).unlisted
    assert NounPhrase("cylinder", shapes=("cylinder",)).unlisted


def test_the_blue_thing_is_the_can_the_library_lacks_posed_and_shaped_from_the_view(demo):
    r = _perceive(demo, "pick up the blue thing")
    assert r.status == "ok" and r.target_object == UNKNOWN
    T_can = demo[2]["can"]
    assert np.linalg.norm(r.pose.t[:2] - T_can[:2, 3]) < 0.015
    assert abs(r.pose.t[2] - T_can[2, 3]) < 0.01  # standing on the table
    ext = np.sort(r.pose.observed_mesh.extents)
    true = np.sort(demo[3].mesh("can").extents)
    assert np.all(np.abs(ext - true) < 0.015), (ext, true)
    assert r.pose.observed_mesh.is_watertight


def test_two_yellow_things_are_asked_back_by_what_is_seen(demo):
    r = _perceive(demo, "pick up the yellow thing")
    assert r.status == "ambiguous"
    assert len(r.options) == 2 and all("yellow" in o for o in r.options), r.options


@pytest.mark.parametrize("text,instance", [("pick up the leftmost yellow thing", "block"),
                                           ("pick up the yellow thing right of the mug", "banana")])
def test_place_and_relations_single_out_an_object_with_no_model(demo, text, instance):
    r = _perceive(demo, text)
    assert r.status == "ok" and r.target_object == UNKNOWN
    assert np.linalg.norm(r.target.centroid_world[:2] - demo[2][instance][:2, 3]) < 0.05


def test_an_elongated_thing_is_completed_across_its_own_long_axis(demo):
    """The banana lies at 30 degrees to the view: mirrored about the view's rim it came out 14 cm wide."""
    r = _perceive(demo, "pick up the yellow thing right of the mug")
    ext = np.sort(r.pose.observed_mesh.extents)[::-1]
    true = np.sort(demo[3].mesh("banana").extents)[::-1]
    assert np.all(np.abs(ext - true) < 0.02), (ext, true)


def test_a_named_object_the_library_lacks_is_still_refused(demo):
    assert parse("pick up the banana", demo[0]).status == "rejected"


def test_a_library_object_keeps_its_model_for_a_generic_phrase(demo):
    r = _perceive(demo, "pick up the white thing")
    assert r.status == "ok" and r.target_object == "mug" and r.pose.observed_mesh is None


def _seen_from(points, normals, camera):
    return points[np.einsum("ij,ij->i", normals, camera - points) > 0]


def test_what_a_camera_30_degrees_up_sees_of_a_ball_and_a_can_is_completed_to_the_whole():
    camera, up = np.array([-1.0, 0.0, 0.6]), np.array([0.0, 0.0, 1.0])
    k = np.arange(4000) + 0.5  # a 3.5 cm ball: the half facing the camera
    phi, theta = np.arccos(1 - 2 * k / 4000), np.pi * (1 + 5**0.5) * k
    n = np.column_stack([np.cos(theta) * np.sin(phi), np.sin(theta) * np.sin(phi), np.cos(phi)])
    ball = _seen_from(0.035 * n + [0.0, 0.0, 0.035], n, camera)
    plane = mirror_plane(ball, up, ball.mean(axis=0) - camera)
    assert np.allclose(plane[0], [1.0, 0.0, 0.0], atol=1e-3)
    assert np.ptp(complete_points(ball, *plane), axis=0) == pytest.approx([0.07, 0.07, 0.07], abs=0.012)
    a, z = np.linspace(0, 2 * np.pi, 200, endpoint=False), np.linspace(0.0, 0.1, 30)  # a 6 cm can, 10 cm tall
    side = np.array([[0.03 * np.cos(t), 0.03 * np.sin(t), h] for t in a for h in z])
    normals = np.array([[np.cos(t), np.sin(t), 0.0] for t in a for h in z])
    top = np.array([[r * np.cos(t), r * np.sin(t), 0.1] for t in a for r in np.sqrt(np.linspace(0, 1, 30)) * 0.03])
    can = np.vstack([_seen_from(side, normals, camera), top])
    full = complete_points(can, *mirror_plane(can, up, can.mean(axis=0) - camera))
    assert np.ptp(full, axis=0) == pytest.approx([0.06, 0.06, 0.1], abs=0.004)


def test_an_elongated_footprint_is_mirrored_about_its_own_long_axis():
    up = np.array([0.0, 0.0, 1.0])
    line = np.column_stack([np.linspace(0.0, 0.2, 50), np.linspace(0.0, 0.2, 50), np.zeros(50)])  # 45 degrees to the view
    pts = np.vstack([line, line + [0.02, -0.02, 0.0]])
    d, _ = mirror_plane(pts, up, np.array([1.0, 0.0, -0.5]))
    assert np.allclose(np.abs(d), [2**-0.5, 2**-0.5, 0.0], atol=1e-6) and d[0] > 0  # across it, away from the camera


def test_requests_for_unlisted_objects_say_colour_then_place():
    colour_of = {"a": ("yellow", "banana"), "b": ("yellow", "toy_block"), "c": ("red", "apple")}
    poses = {k: np.eye(4) for k in colour_of}
    poses["a"][:3, 3] = [0.5, -0.2, 0.0]  # the speaker's left is world -y
    poses["b"][:3, 3] = [0.5, 0.1, 0.0]
    assert describe("c", colour_of, poses, ["a", "b", "c"]) == "pick up the red thing"
    assert describe("a", colour_of, poses, ["a", "b", "c"]) == "pick up the leftmost yellow thing"
    assert describe("b", colour_of, poses, ["a", "b", "c"]) == "pick up the rightmost yellow thing"
    poses["b"][:3, 3] = [0.5, -0.19, 0.0]  # side by side: no fair request
    assert describe("a", colour_of, poses, ["a", "b"]) is None


@pytest.mark.slow
def test_a_no_mesh_round_asks_for_the_unlisted_objects_by_what_is_seen_and_scores_them():
    from saygrasp.eval.clutter import clutter_metrics, run_clutter_round
    from saygrasp.eval.suites import load_suite

    suite, _ = load_suite("no_mesh_packed")
    record = run_clutter_round(suite.model_dump(), "panda", 0, 7)
    assert "error" not in record, record.get("error")
    asked = [t for t in record["turns"] if t["unlisted"]]
    assert asked and all(t["command"].endswith(" thing") for t in asked)
    assert all(t["target"] and "chosen" in t and "lifted" in t for t in record["turns"])
    rows = dict(clutter_metrics([record]))
    assert rows["requests for objects with no model"] == len(asked)
    assert 0.0 <= rows["no model: wrong object moved (%)"] <= 100.0


@pytest.mark.parametrize("text,instance", [("拿起蓝色的东西", "can"), ("拿起最左边的黄色的东西", "block"),
                                           ("拿起圆柱形的东西", "can")])
def test_mandarin_names_an_object_with_no_model_by_colour_place_and_shape(demo, text, instance):
    r = _perceive(demo, text)
    assert r.status == "ok" and r.target_object == UNKNOWN
    assert np.linalg.norm(r.target.centroid_world[:2] - demo[2][instance][:2, 3]) < 0.05


def test_the_answer_to_which_yellow_thing_picks_one(demo):
    from saygrasp.app.dialogue import merge

    lib, frame = demo[0], demo[1]
    pending = parse("pick up the yellow thing", lib)
    assert perceive(frame, pending, lib).status == "ambiguous"
    answered = merge(pending, parse("the left one", lib), "the left one")
    r = perceive(frame, answered, lib)
    assert r.status == "ok" and np.linalg.norm(r.target.centroid_world[:2] - demo[2]["block"][:2, 3]) < 0.05


def test_put_it_down_when_it_has_no_model_parses_as_the_thing(demo):
    from saygrasp.app.followup import name_it, said_name

    lib = demo[0]
    assert said_name(UNKNOWN) == "thing" and said_name("toy_block") == "toy block"
    command = parse(name_it("put it left of the mug", UNKNOWN, lib), lib)
    assert command.status == "ok" and command.action == "place" and command.destination.reference.head == "mug"
    assert parse(name_it("把它放在杯子左边", UNKNOWN, lib), lib).status == "ok"


def test_session_and_serve_take_a_built_in_scene_name():
    from saygrasp.cli.argtypes import scene_file

    assert scene_file("tabletop_no_model").name == "tabletop_no_model.yaml"


def test_a_wrong_move_is_another_object_lifted_or_gone_for():
    from saygrasp.eval.unlisted import went_for_another

    assert went_for_another({"target": "a", "lifted": "b", "chosen": "a"})
    assert not went_for_another({"target": "a", "lifted": "a", "chosen": "b"})  # one proposal over two, the right one lifted
    assert went_for_another({"target": "a", "lifted": None, "chosen": "b"})
    # "chosen" is judged in the look it was chosen in, so a set-aside first excuses nothing.
    cleared = [{"kind": "set_aside", "status": "done"}]
    assert went_for_another({"target": "a", "lifted": None, "chosen": "b", "actions": cleared})
