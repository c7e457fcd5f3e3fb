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
from saygrasp.perception.pose_observed import complete_points, mirror_normal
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


def test_half_a_cylinder_seen_is_completed_to_the_whole():
    theta = np.linspace(-np.pi / 2, np.pi / 2, 60)  # the front half of a 3 cm radius cylinder, seen along +x
    z = np.linspace(0.0, 0.1, 10)
    pts = np.array([[-0.03 * np.cos(t), 0.03 * np.sin(t), h] for t in theta for h in z])
    d = mirror_normal(pts, np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, -0.5]))
    assert np.allclose(d, [1.0, 0.0, 0.0])
    full = complete_points(pts, d)
    assert np.ptp(full[:, 0]) == pytest.approx(0.06, abs=0.004)
    assert np.ptp(full[:, 1]) == pytest.approx(0.06, abs=0.001)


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
