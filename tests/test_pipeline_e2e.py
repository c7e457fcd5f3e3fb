"""End to end in simulation: the demo scene, text commands, the arm grasps (or refuses, and does not move)."""

from __future__ import annotations

import json
from importlib import resources
from pathlib import Path

import pytest

from saygrasp.app.pipeline import Pipeline
from saygrasp.app.sim_run import run_episode
from saygrasp.cli import main
from saygrasp.eval.episode import GroundTruthJudge

DEMO_SCENE = Path(str(resources.files("saygrasp.assets").joinpath("demo_scene.yaml")))


@pytest.fixture(scope="module")
def pipelines(library):
    """One pipeline per robot for the whole module: templates and models build once."""
    cache: dict[str, Pipeline] = {}

    def factory(world):
        if world.robot.name not in cache:
            cache[world.robot.name] = Pipeline(library, world.robot, T_world_base=world.scene.robot.T_world_base)
        pipe = cache[world.robot.name]
        pipe.robot = world.robot
        return pipe

    return factory


def _run(library, pipelines, say, tmp_path=None, expected=None, **kw):
    judge = GroundTruthJudge(expected)
    result = run_episode(DEMO_SCENE, out_dir=tmp_path, say=say, library=library, pipeline_factory=pipelines,
                         record_frames=tmp_path is not None, judge=judge, **kw)
    return result, judge.score


def test_demo_command_grasps_the_apple_left_of_the_mug(library, pipelines, tmp_path):
    out = tmp_path / "run"
    result, score = _run(library, pipelines, "pick up the red apple left of the mug", out, expected="red_apple_left")
    assert result.ok, result.reason
    assert score.right_instance and score.mask_iou > 0.8
    assert score.lifted_instance == "red_apple_left" and score.lift_height >= 0.10
    assert score.centre_error_cm < 1.0
    # The report is complete: JSON with every stage's timing, pictures, an animation.
    summary = json.loads((out / "result.json").read_text())
    assert summary["status"] == "success"
    assert {"language", "perception", "grasp", "motion", "execution"} <= set(summary["timings"])
    assert summary["ground_truth"]["grasp_success"] is True
    for name in ("report.html", "report.md", "annotated.png", "motion.gif"):
        assert (out / name).stat().st_size > 0


def test_relation_picks_the_other_apple(library, pipelines):
    result, score = _run(library, pipelines, "pick up the red apple to the right of the mug", expected="red_apple_right")
    assert result.ok, result.reason
    assert score.lifted_instance == "red_apple_right"


@pytest.mark.slow  # a second full episode; the demo test covers the Panda
@pytest.mark.parametrize("robot", ["ur5e"])
def test_other_robot_grasps_the_can(library, pipelines, robot):
    result, score = _run(library, pipelines, "grab the blue can", expected="can", robot=robot)
    assert result.ok, result.reason
    assert score.lifted_instance == "can"


def test_ambiguous_command_asks_and_does_not_move(library, pipelines):
    result, score = _run(library, pipelines, "pick up the red apple", expected=None)
    assert result.status == "ambiguous" and result.stage == "perception"
    assert result.question
    assert result.outcome is None and result.plan is None  # nothing was sent to the arm


def test_unknown_object_is_rejected_before_perception(library, pipelines):
    result, score = _run(library, pipelines, "pick up the teapot")
    assert result.status == "rejected" and result.stage == "language"
    assert "teapot" in result.reason
    assert result.perception is None and result.outcome is None


def test_object_not_in_view_fails_at_perception_without_moving(library, pipelines):
    result, score = _run(library, pipelines, "pick up the scissors")
    assert (result.status, result.stage) == ("failed", "perception"), result.reason
    assert result.reason
    assert result.outcome is None


def test_run_cli_exit_codes(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("robot: {name: kuka}\n")
    assert main(["run", "--scene", str(bad), "--say", "pick up the apple", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") <= 3 and "Traceback" not in err and "bad.yaml" in err
    assert not (tmp_path / "o").exists()  # nothing half-written
    assert main(["run", "--scene", str(DEMO_SCENE), "--audio", str(tmp_path / "missing.wav"), "--out", str(tmp_path / "o")]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_place_in_front_of_me(library, pipelines):
    result, score = _run(library, pipelines, "put the blue can in front of me", expected="can")
    assert result.ok, result.reason
    assert result.place_outcome is not None and result.place_outcome.success
    assert score.extra["placed"] is True


def test_place_on_a_missing_destination_does_not_move(library, pipelines):
    result, score = _run(library, pipelines, "put the blue can on the plate", expected="can")
    assert result.status == "failed" and result.stage == "motion"
    assert "plate" in result.reason
    assert result.outcome is None  # the arm never moved


def test_give_backs_off_straight_up_when_the_approach_line_is_blocked_by_a_joint_limit(library, pipelines):
    """seed2_table scene 10 (Panda): backing out along the approach axis from the spot in front of the
    speaker runs into a joint limit (off by 4.9 mm); straight up works, so the give succeeds."""
    scene = {"robot": {"name": "panda"},
             "cameras": [{"name": "front", "position": [1.2, 0.0, 0.75], "look_at": [0.5, 0.0, 0.0]}],
             "objects": [{"name": "apple", "instance": "target", "colour": "red"}, {"name": "phone"},
                         {"name": "cup"}, {"name": "mug"}],
             "placement": {"layout": "packed", "seed": 493616274}}
    judge = GroundTruthJudge("target")
    result = run_episode(scene, say="give me the red apple", library=library, pipeline_factory=pipelines,
                         judge=judge, record_frames=False)
    assert result.ok, result.reason
    assert judge.score is not None and judge.score.extra["placed"] is True


def test_a_mandarin_speaker_is_asked_back_in_mandarin(library, pipelines):
    result, score = _run(library, pipelines, "把红色的苹果给我")
    assert result.status == "ambiguous" and result.outcome is None
    assert "红色的苹果" in result.question and "哪一个" in result.question
    assert "more than one" in result.reason  # the English detail, with its numbers, stays in the reason
    english, _ = _run(library, pipelines, "give me the red apple")
    assert english.status == "ambiguous" and english.question == english.reason


def test_a_pose_that_explains_too_little_is_not_grasped(library, pipelines):
    # The demo's can registers well; asking for more than any pose can give shows the gate: the
    # result names the object and the shortfall, and nothing is sent to the arm.
    from dataclasses import replace

    used = []

    def strict(world):
        pipe = pipelines(world)
        used.append((pipe, pipe.config))
        pipe.config = replace(pipe.config, min_pose_fitness=1.01)
        return pipe

    try:
        result = run_episode(DEMO_SCENE, out_dir=None, say="grab the blue can", library=library,
                             pipeline_factory=strict, judge=GroundTruthJudge("can"), record_frames=False)
    finally:
        for pipe, config in used:  # the module's shared pipeline keeps its own settings
            pipe.config = config
    assert result.status == "failed" and result.stage == "perception", result.reason
    assert "can" in result.reason and "cannot make out how it lies" in result.reason
    assert result.grasps is None and result.plan is None and result.outcome is None
