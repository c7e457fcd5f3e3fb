"""Clearing the way (app.clear_way): which neighbour blocks the grasps, setting it aside in a seeded pile,
the flag that forbids it, the search for a hidden target, and the actions each request reports."""

from __future__ import annotations

import numpy as np
import pytest

from saygrasp.app.actions import Action, moved_others
from saygrasp.app.clear_way import run_clearing
from saygrasp.app.config import PipelineConfig
from saygrasp.app.pipeline import Pipeline
from saygrasp.app.results import PipelineResult
from saygrasp.app.set_aside import sides
from saygrasp.core.gripper import PANDA_HAND
from saygrasp.core.spatial import SpeakerFrame
from saygrasp.eval.clutter import _clear_away, _round_objects
from saygrasp.eval.episode import Snapshot, score_episode
from saygrasp.eval.suites import _scene, load_suite
from saygrasp.grasp.blockers import BlockedGrasps, blocking_counts
from saygrasp.objects.library import ObjectLibrary
from saygrasp.robot.drivers.sim import SimDriver
from saygrasp.sim import ground_truth as gt
from saygrasp.sim.scene import Scene
from saygrasp.sim.world import World


def _grasps(*xs: float, opening: float = 0.05) -> BlockedGrasps:
    """Top-down grasps (TCP z pointing down) at (x, 0, 0.1)."""
    T = np.tile(np.eye(4), (len(xs), 1, 1))
    T[:, :3, :3] = np.diag([1.0, -1.0, -1.0])
    T[:, 0, 3], T[:, 2, 3] = xs, 0.1
    return BlockedGrasps(T, np.full(len(xs), opening), pregrasp=0.1, clearance=0.003)


def test_blocking_counts_tells_the_neighbour_in_the_way_alone_from_one_among_others():
    blocked = _grasps(0.0, 1.0)
    # Beside the first grasp's right finger (closing axis y), at finger height.
    finger = np.array([[0.0, 0.025 + PANDA_HAND.finger_thickness / 2, 0.1]])
    # Above the second grasp's palm, on the way the hand comes in: two groups there.
    over_second = np.array([[1.0, 0.0, 0.1 + 0.12]])
    far = np.array([[5.0, 5.0, 5.0]])
    alone, total = blocking_counts(blocked, PANDA_HAND, [finger, over_second, over_second + 0.001, far,
                                                        np.zeros((0, 3))])
    assert total.tolist() == [1, 1, 1, 0, 0]
    assert alone.tolist() == [1, 0, 0, 0, 0]  # moving one of the two over the second grasp frees nothing


def test_blocking_counts_counts_the_gap_between_the_fingers():
    # An object between the open fingers would be squeezed with the target: it is in the way.
    alone, total = blocking_counts(_grasps(0.0), PANDA_HAND, [np.array([[0.0, 0.0, 0.1]])])
    assert total.tolist() == [1] and alone.tolist() == [1]


def test_sides_put_the_side_the_object_lies_on_first_in_the_speakers_words():
    speaker = SpeakerFrame()  # left = world -y, toward the speaker = +x
    assert sides(speaker, np.array([0.5, 0.1, 0.0]), np.array([0.5, 0.0, 0.0]))[0] == "right_of"
    assert sides(speaker, np.array([0.5, -0.1, 0.0]), np.array([0.5, 0.0, 0.0]))[0] == "left_of"
    assert sides(speaker, np.array([0.6, 0.0, 0.0]), np.array([0.5, 0.0, 0.0]))[0] == "in_front_of"


def test_actions_say_what_was_done_and_count_what_was_moved():
    actions = [Action("set_aside", "soda_bottle", "it is in the way of the mug", "done", "put down to the right"),
               Action("look", "mug", "the scene changed"),
               Action("set_aside", "cereal_box", "it is in the way of the mug", "refused", "lies flat"),
               Action("grasp", "mug", "asked for", "done")]
    assert moved_others(actions) == 1
    assert actions[0].sentence() == "set aside soda bottle (it is in the way of the mug): done"
    assert actions[2].sentence().endswith("refused (lies flat)")
    assert actions[0].to_dict()["kind"] == "set_aside"


# -- in a seeded pile (the clutter_pile suite's rounds), simulated ---------------------------------------

@pytest.fixture(scope="module")
def library() -> ObjectLibrary:
    return ObjectLibrary.builtin()


def _pile(seed: int, library: ObjectLibrary) -> tuple[World, dict[str, tuple[str, str]]]:
    """The clutter_pile round with this seed (its objects and their colours), as the benchmark builds it."""
    suite, _ = load_suite("clutter_pile")
    objects, colour_of = _round_objects(suite, np.random.default_rng(seed))
    scene = Scene.model_validate(_scene("panda", objects, {"layout": suite.layout, "seed": seed}, suite.depth_noise))
    return World.from_scene(scene, library, seed=seed), colour_of


def _ask(world: World, library: ObjectLibrary, colour_of: dict, name: str, move_others: bool = True):
    """"pick up the <colour> <name>" with fresh views after each move; (result, score, what was said)."""
    instance = next(k for k, (_, n) in colour_of.items() if n == name)
    cam = world.camera_names[0]
    pipeline = Pipeline(library, world.robot, PipelineConfig(move_others=move_others),
                        T_world_base=world.scene.robot.T_world_base)
    said: list[str] = []
    snapshot = Snapshot.take(world, cam)
    result = run_clearing(pipeline, world.render_rgbd(cam), SimDriver(world), look=lambda: world.render_rgbd(cam),
                          announce=said.append, text=f"pick up the {colour_of[instance][0]} {name.replace('_', ' ')}")
    return result, score_episode(world, result, snapshot, instance), said


@pytest.mark.slow
def test_a_hemmed_in_target_is_lifted_after_its_neighbour_is_set_aside(library):
    # Seed 314306510: the red mug's grasps that fit (rim, handle) all hit the lemon beside it.
    world, colour_of = _pile(314306510, library)
    try:
        before = gt.object_poses(world)
        result, score, said = _ask(world, library, colour_of, "mug")
        assert score.grasp_success, result.reason
        kinds = [(a.kind, a.object, a.status) for a in result.actions]
        assert kinds[-1] == ("grasp", "mug", "done")
        moved = [a for a in result.actions if a.kind == "set_aside" and a.status == "done"]
        assert moved and moved[0].reason.endswith("in the way of the mug")
        assert ("look", "mug", "done") in kinds
        # Said before it moved, in the speaker's words; and the object set aside is down on the table, elsewhere.
        assert said and said[0].startswith(f"the {moved[0].object.replace('_', ' ')} is in the way of the mug; "
                                           "I will move it ")
        name = next(k for k, (_, n) in colour_of.items() if n == moved[0].object)
        now = gt.object_poses(world)[name]
        assert abs(now[2, 3] - before[name][2, 3]) < 0.03
        assert np.linalg.norm(now[:2, 3] - before[name][:2, 3]) > 0.05
    finally:
        world.close()


@pytest.mark.slow
def test_with_moving_others_forbidden_it_refuses_and_nothing_moves(library):
    world, colour_of = _pile(314306510, library)
    try:
        before = gt.object_poses(world)
        result, score, said = _ask(world, library, colour_of, "mug", move_others=False)
        assert result.status == "failed" and result.stage == "grasp" and "would hit something" in result.reason
        assert not score.grasp_success and not said
        assert [(a.kind, a.status) for a in result.actions] == [("grasp", "refused")]
        after = gt.object_poses(world)
        assert max(np.linalg.norm(after[n][:3, 3] - T[:3, 3]) for n, T in before.items()) < 0.005
    finally:
        world.close()


@pytest.mark.slow
def test_a_hidden_target_is_found_after_the_object_that_hid_it_is_set_aside(library):
    # Seed 254273345: once the sponge is gone, the yellow toy figure is out of sight behind the cereal box.
    world, colour_of = _pile(254273345, library)
    try:
        first, score, _ = _ask(world, library, colour_of, "sponge")
        assert score.grasp_success, first.reason
        remaining = [n for n in colour_of if n in world.instances]
        _clear_away(world, remaining, score, 0, {})
        world.set_arm_qpos(world.robot.home_qpos)
        world.settle(0.5)
        result, score, said = _ask(world, library, colour_of, "toy_figure")
        assert score.grasp_success, result.reason
        searched = [a for a in result.actions if a.kind == "set_aside"]
        assert searched and searched[0].reason == "it may hide the toy figure" and searched[-1].status == "done"
        assert said and "may hide the toy figure; I will move it" in said[0]
    finally:
        world.close()


@pytest.mark.slow
def test_the_session_says_what_it_will_move_before_it_moves_it(library):
    from saygrasp.app.session import Session

    suite, _ = load_suite("clutter_pile")
    seed = 314306510
    objects, colour_of = _round_objects(suite, np.random.default_rng(seed))
    session = Session(_scene("panda", objects, {"layout": suite.layout, "seed": seed}, suite.depth_noise), library,
                      confirm_uncertain=False)
    try:
        events: list[tuple[str, dict]] = []
        mug = next(c for c, n in colour_of.values() if n == "mug")
        turn = session.turn(f"pick up the {mug} mug", on_event=lambda kind, data: events.append((kind, data)))
        assert turn.status == "success", turn.reason
        said = [i for i, (kind, _) in enumerate(events) if kind == "say"]
        assert said and "is in the way of the mug; I will move it" in events[said[0]][1]["text"]
        # Said before the arm moved: the simulated clock had not run yet (views carry it), and it runs after.
        views = [(i, data["sim_time"]) for i, (kind, data) in enumerate(events) if kind == "view"]
        assert all(t == views[0][1] for i, t in views if i < said[0])
        assert any(t > views[0][1] for i, t in views if i > said[0])
        kinds = [a["kind"] for a in turn.actions]
        assert kinds[0] == "set_aside" and kinds[-1] == "grasp" and turn.to_dict()["actions"] == turn.actions
    finally:
        session.close()


def test_a_search_for_an_object_with_no_model_calls_it_as_it_was_said(library):
    """"may hide the white thing", not the first library object the wildcard noun grounds to."""
    from saygrasp.app.clear_way import _target_name
    from saygrasp.language import parse

    assert _target_name(parse("pick up the white thing", library), None) == "white thing"
    assert _target_name(parse("pick up the red apple", library), None) == "apple"


def test_an_object_just_set_aside_is_not_taken_for_a_thing_with_no_model(library):
    """"pick up the leftmost orange thing": an orange (the fruit) set aside out of the way, then seen as
    the leftmost orange thing, is not what was asked for (a UR5e pile run lifted it)."""
    from types import SimpleNamespace

    from saygrasp.app.clear_way import MOVED_IT, _not_moved
    from saygrasp.language import parse

    moved = Action("set_aside", "orange", "it is in the way of the thing", "done", "", where=(0.44, -0.03, 0.02))
    there = SimpleNamespace(centroid_world=np.array([0.45, -0.03, 0.03]))
    seen_there = SimpleNamespace(target=there, target_index=0, proposals=[there], target_object="orange")
    check = _not_moved([moved], None)
    thing = SimpleNamespace(command=parse("pick up the leftmost orange thing", library), perception=seen_there)
    assert check(thing).startswith(MOVED_IT)
    fruit = SimpleNamespace(command=parse("pick up the orange", library), perception=seen_there)
    assert check(fruit) == ""  # the named kind: the target itself, moved into room


def test_a_target_uncovered_beside_the_object_just_set_aside_is_not_taken_for_it(library):
    """The lemon set aside to free the sponge is put down 5 cm from it; the next view sees both. The
    sponge chosen is not the lemon: the lemon is what lies nearest the place it was put down (a pile
    run refused the sponge as "the lemon I set aside")."""
    from types import SimpleNamespace

    from saygrasp.app.clear_way import MOVED_IT, _not_moved
    from saygrasp.language import parse

    moved = Action("set_aside", "lemon", "it is in the way of the sponge", "done", "", where=(0.44, -0.03, 0.02))
    lemon = SimpleNamespace(centroid_world=np.array([0.445, -0.03, 0.03]))
    sponge = SimpleNamespace(centroid_world=np.array([0.44, 0.015, 0.02]))
    check = _not_moved([moved], None)
    command = parse("pick up the yellow sponge", library)
    beside = SimpleNamespace(target=sponge, target_index=1, proposals=[lemon, sponge], target_object="sponge")
    assert check(SimpleNamespace(command=command, perception=beside)) == ""
    taken = SimpleNamespace(target=lemon, target_index=0, proposals=[lemon, sponge], target_object="sponge")
    assert check(SimpleNamespace(command=command, perception=taken)).startswith(MOVED_IT)


def test_a_target_chosen_after_a_set_aside_is_judged_in_the_view_it_was_chosen_in():
    # First view: the cup covers the left block. It is set aside to the right; the next view sees the
    # target where the cup stood, and the chosen mask covers it. Judged in the first view it was "the cup".
    from types import SimpleNamespace

    def view(**where):
        labels = np.zeros((20, 30), np.int32)
        for label, (name, cols) in enumerate(where.items(), start=1):
            labels[5:15, cols] = label
        return Snapshot(labels, {i: n for i, n in enumerate(where, start=1)}, {n: np.eye(4) for n in where})

    first = view(cup=slice(0, 10), doohickey=slice(8, 12))
    after = view(doohickey=slice(0, 10), cup=slice(20, 30))
    mask = np.zeros((20, 30), bool)
    mask[5:15, 0:10] = True
    result = SimpleNamespace(ok=False, perception=SimpleNamespace(target=SimpleNamespace(mask=mask), pose=None),
                             place_outcome=None, outcome=None)
    assert score_episode(None, result, first, "doohickey").chosen_instance == "cup"
    judged = score_episode(None, result, first, "doohickey", later_looks=[after])
    assert judged.chosen_instance == "doohickey" and judged.right_instance


@pytest.mark.parametrize("hand_clear, goes_on", [(True, True), (False, False)])
def test_a_failed_set_aside_looks_again_only_when_the_hand_came_away_clear(monkeypatch, hand_clear, goes_on):
    """A set-aside whose grasp closed on nothing (or whose object slipped out) leaves the hand clear and empty:
    the request looks again and goes on. Any other failure after the arm moved (stopped on the approach,
    stopped while setting it down) ends the request."""
    from types import SimpleNamespace

    import saygrasp.app.clear_way as cw
    from saygrasp.app.set_aside import Move

    move = Move(3, "soda_bottle", np.array([0.5, 0.1, 0.05]), "it is in the way of the mug")
    failed = Action("set_aside", "soda_bottle", move.reason, "failed",
                    "the fingers closed fully (0.4 mm): nothing between them", where=(0.6, 0.2, 0.05),
                    hand_clear=hand_clear)
    monkeypatch.setattr(cw, "next_move", lambda *args: move)
    monkeypatch.setattr(cw, "set_aside", lambda *args, **kw: failed)
    monkeypatch.setattr(cw, "_away_points", lambda *args: np.zeros((0, 3)))
    config = PipelineConfig()
    pipeline = SimpleNamespace(config=config, library=None)
    result = SimpleNamespace(lies_flat=False, status="failed", stage="grasp", perception=None)
    actions, tried, counts = [], [], {"moved": 0, "refused": 0}
    why = cw._clear_once(pipeline, None, result, None, lambda: None, lambda m: None, actions, tried, counts)
    assert bool(why) == goes_on and counts["moved"] == 1 and actions == [failed]
    assert any(t[1] == "soda_bottle" and not t[2] for t in tried)  # not offered again where it still lies


def test_a_neighbour_hemmed_in_itself_has_what_hems_it_moved_first_never_the_target(library):
    """The sponge is in the way of the phone, but its own pick was refused: a can stands beside its grasps.
    The can is moved next, said as in the way of the sponge, which is in the way of the phone. A piece
    that looks like the phone, in the same place, is never chosen."""
    from types import SimpleNamespace

    from saygrasp.app.next_move import hemming
    from saygrasp.core.command import Command, NounPhrase

    def seen(points, name):
        points = np.atleast_2d(np.asarray(points, float))
        return SimpleNamespace(points_world=points, centroid_world=points.mean(axis=0), n_pixels=len(points))

    def verdict(i, name):
        return SimpleNamespace(proposal_index=i, best_object=name, best_object_probability=0.9)

    def command(name):
        return Command("pick", NounPhrase(name, object_names=(name,), grounding_scores=(1.0,)))

    phone = seen([[0.5, 0.0, 0.01]], "phone")
    request = PipelineResult("failed", "grasp", "hemmed in", command=command("phone"),
                             perception=SimpleNamespace(target=phone, target_object="phone", target_index=0))
    sponge = seen([[0.6, 0.0, 0.05]], "sponge")
    beside_finger = [0.6, 0.025 + PANDA_HAND.finger_thickness / 2, 0.1]
    pipeline = SimpleNamespace(library=library, robot=SimpleNamespace(gripper=PANDA_HAND))

    def refused(second: str):
        perception = SimpleNamespace(target=sponge, target_object="sponge", target_index=0,
                                     proposals=[sponge, seen([beside_finger], second)],
                                     verdicts=[verdict(0, "sponge"), verdict(1, second)])
        return PipelineResult("failed", "grasp", "hemmed in", command=command("sponge"), perception=perception,
                              blocked=_grasps(0.6))

    move = hemming(pipeline, refused("can"), request, [])
    assert move is not None and move.object_name == "can"
    assert move.reason == "it is in the way of the sponge, which is in the way of the phone"
    assert "phone" in move.keep_off
    assert hemming(pipeline, refused("phone"), request, []) is None


def test_a_search_from_a_glimpse_of_what_may_be_the_target_moves_what_lies_against_it_first(library):
    """Not found for sure: what may be the phone shows too little of it (``PerceptionResult.glimpses``). The
    rest of it may lie under what lies against that glimpse, so that is moved first, though a larger object
    elsewhere takes more of the view; without a glimpse the larger one is."""
    from types import SimpleNamespace

    from saygrasp.app.next_move import next_move
    from saygrasp.core.command import Command, NounPhrase

    def block(x0, x1, y0, y1, top, step=0.01):
        xs, ys = np.meshgrid(np.arange(x0, x1, step), np.arange(y0, y1, step))
        points = np.c_[xs.ravel(), ys.ravel(), np.full(xs.size, top)]
        return SimpleNamespace(points_world=points, centroid_world=points.mean(axis=0), n_pixels=len(points))

    glimpse = block(0.50, 0.52, 0.00, 0.02, 0.01)  # the end of something black
    box = block(0.515, 0.70, -0.05, 0.10, 0.07)  # lying against it, 6 cm higher
    far = block(0.30, 0.50, 0.25, 0.45, 0.08)  # larger, elsewhere
    names = ["marker", "cereal_box", "book"]
    command = Command("pick", NounPhrase("phone", colours=("black",), object_names=("phone",), grounding_scores=(1.0,)))

    def result(glimpses):
        perception = SimpleNamespace(
            status="not_found", target=None, target_index=None, target_object=None, glimpses=glimpses,
            proposals=[glimpse, box, far], table=SimpleNamespace(height=0.0),
            verdicts=[SimpleNamespace(proposal_index=i, best_object=n, best_object_probability=0.9)
                      for i, n in enumerate(names)])
        return PipelineResult("failed", "perception", "not found for sure", command=command, perception=perception)

    pipeline = SimpleNamespace(library=library, robot=SimpleNamespace(gripper=PANDA_HAND))
    move = next_move(result((0,)), library, pipeline, [])
    assert move is not None and move.object_name == "cereal_box" and move.reason == "it may lie on the phone"
    move = next_move(result(()), library, pipeline, [])
    assert move is not None and move.object_name == "book" and move.reason == "it may hide the phone"


def test_a_search_with_nothing_recognised_that_may_hide_the_target_pushes_what_is_not_recognised(library):
    """No recognised object is large enough to hide the bottle, but a large one recognition does not know is
    (a cereal box seen edge-on past a pile): it is offered as a move of UNKNOWN, which is pushed, never picked,
    and said as "the object"."""
    from types import SimpleNamespace

    from saygrasp.app.next_move import next_move
    from saygrasp.app.set_aside import words
    from saygrasp.core.command import Command, NounPhrase
    from saygrasp.perception.grounding import UNKNOWN

    def block(x0, x1, y0, y1, top, step=0.01):
        xs, ys = np.meshgrid(np.arange(x0, x1, step), np.arange(y0, y1, step))
        points = np.c_[xs.ravel(), ys.ravel(), np.full(xs.size, top)]
        return SimpleNamespace(points_world=points, centroid_world=points.mean(axis=0), n_pixels=len(points))

    ball = block(0.30, 0.33, 0.20, 0.23, 0.03)  # recognised, too small to hide a bottle
    big = block(0.50, 0.70, -0.05, 0.02, 0.20)  # large, unknown
    command = Command("pick", NounPhrase("bottle", colours=("white",), object_names=("bottle",), grounding_scores=(1.0,)))

    def result(big_as, probability):
        perception = SimpleNamespace(
            status="not_found", target=None, target_index=None, target_object=None, glimpses=(),
            proposals=[ball, big], table=SimpleNamespace(height=0.0),
            verdicts=[SimpleNamespace(proposal_index=0, best_object="ball", best_object_probability=0.9),
                      SimpleNamespace(proposal_index=1, best_object=big_as, best_object_probability=probability)])
        return PipelineResult("failed", "perception", "not found", command=command, perception=perception)

    pipeline = SimpleNamespace(library=library, robot=SimpleNamespace(gripper=PANDA_HAND))
    for big_as, probability in ((UNKNOWN, 0.1), ("cereal_box", 0.2)):
        move = next_move(result(big_as, probability), library, pipeline, [])
        assert move is not None and move.proposal_index == 1 and move.object_name == UNKNOWN
    assert words(UNKNOWN) == "object"
    move = next_move(result("cereal_box", 0.9), library, pipeline, [])  # recognised: set aside as itself
    assert move is not None and move.object_name == "cereal_box"
    # With nothing recognised at all on the table, the one recognition does not know is offered all the same.
    alone = result(UNKNOWN, 0.1)
    alone.perception.proposals = [big]
    alone.perception.verdicts = [SimpleNamespace(proposal_index=0, best_object=UNKNOWN, best_object_probability=0.1)]
    move = next_move(alone, library, pipeline, [])
    assert move is not None and move.proposal_index == 0 and move.object_name == UNKNOWN


def test_an_object_recognition_does_not_know_is_pushed_never_picked(monkeypatch):
    from types import SimpleNamespace

    import saygrasp.app.clear_way as cw
    from saygrasp.app.set_aside import Move
    from saygrasp.perception.grounding import UNKNOWN

    move = Move(1, UNKNOWN, np.array([0.6, 0.0, 0.1]), "it may hide the bottle")
    pushed = Action("push", UNKNOWN, move.reason, "done", "pushed to the left", where=(0.6, 0.15, 0.1))

    def no_pick(*args, **kw):
        raise AssertionError("an object recognition does not know was picked")

    monkeypatch.setattr(cw, "next_move", lambda *args: move)
    monkeypatch.setattr(cw, "set_aside", no_pick)
    monkeypatch.setattr(cw, "push_aside", lambda *args: pushed)
    monkeypatch.setattr(cw, "_away_points", lambda *args: np.zeros((0, 3)))
    pipeline = SimpleNamespace(config=PipelineConfig(), library=None)
    result = SimpleNamespace(lies_flat=False, status="failed", stage="perception", perception=SimpleNamespace())
    actions, counts = [], {"moved": 0, "refused": 0}
    why = cw._clear_once(pipeline, None, result, None, lambda: None, lambda m: None, actions, [], counts)
    assert why == "the scene changed" and actions == [pushed] and counts["moved"] == 1
    assert pushed.sentence() == "push object (it may hide the bottle): done"
