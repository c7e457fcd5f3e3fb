"""The benchmark runner: suite files, generated episodes, and short seeded runs with asserted results."""

from __future__ import annotations

import json
from types import SimpleNamespace

import pytest

from saygrasp.eval.bench import run_suite
from saygrasp.eval.clutter import arm_moved, clutter_metrics
from saygrasp.eval.suites import (
    SuiteError,
    builtin_suites,
    load_suite,
    seed2_episodes,
    wsgs_table_episodes,
)


def test_builtin_suites_are_all_valid():
    names = builtin_suites()
    assert {"wsgs_table", "seed2_table", "speech_noise", "clutter_packed", "clutter_pile", "clutter_heap",
            "flat_objects", "smoke", "no_mesh_packed", "no_mesh_pile", "unseen_mesh_packed", "unseen_mesh_pile",
            "no_mesh_unseen_packed", "no_mesh_unseen_pile"} <= set(names)
    for name in names:
        suite, _ = load_suite(name)
        assert suite.name == name


def test_wsgs_table_is_40_instances_at_5_positions_two_occluded():
    suite, _ = load_suite("wsgs_table")
    episodes = wsgs_table_episodes(suite, "panda")
    assert len(episodes) == 40
    assert sum(e.tags["occluded"] for e in episodes) == 16
    assert all(e.expected == "target" for e in episodes)
    occluded = [e for e in episodes if e.tags["occluded"]]
    assert all("behind the {occluder}" in e.occluder_command for e in occluded)
    # Seeded: the same suite gives the same scenes.
    assert [e.scene for e in wsgs_table_episodes(suite, "panda")] == [e.scene for e in episodes]


def test_seed2_runs_each_scene_as_text_and_as_speech():
    suite, _ = load_suite("seed2_table")
    episodes = seed2_episodes(suite, "ur5e")
    assert len(episodes) == 2 * suite.scenes
    assert sum(e.speech is not None for e in episodes) == suite.scenes


@pytest.mark.slow  # runs episodes through Whisper
def test_seed2_speech_plays_a_recorded_voice(tmp_path, library):
    """--voices with a recordings folder: the speech episode hears the recording, not espeak."""
    from pathlib import Path

    from saygrasp.language import parse

    voice = str(Path(__file__).parent / "data" / "recordings" / "en-joe")
    report = run_suite("seed2_table", robot="panda", limit=2, out_dir=tmp_path, voices=[voice])
    speech = [r for r in report.records if r["tags"]["input"] == "speech"]
    assert len(speech) == 1
    record = speech[0]
    assert record["grasp_success"], record
    heard, said = parse(record["transcript"], library), parse(record["command"], library)
    assert (heard.target.object_names, heard.target.colours) == (said.target.object_names, said.target.colours)
    assert f"Speech voices: {voice}." in report.markdown


def test_bad_suite_files_name_the_problem(tmp_path):
    with pytest.raises(SuiteError, match="built-in suites"):
        load_suite("no_such_suite")
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nprotocol: juggling\n")
    with pytest.raises(SuiteError, match="protocol"):
        load_suite(bad)
    bad.write_text("name: x\nepisodes:\n  - scene: s.yaml\n")  # neither say nor audio
    from saygrasp.eval.suites import explicit_episodes

    suite, path = load_suite(bad)
    with pytest.raises(SuiteError, match="say or audio"):
        explicit_episodes(suite, path.parent)


@pytest.mark.slow  # whole episodes; the clutter round below keeps the harness in the fast subset
def test_smoke_suite_succeeds(tmp_path):
    report = run_suite("smoke", out_dir=tmp_path)
    metrics = {name: ours for name, ours, _ in report.metrics}
    assert metrics["success (%)"] == 100.0
    assert metrics["right object (%)"] == 100.0
    saved = json.loads((tmp_path / "report.json").read_text())
    assert len(saved["records"]) == 2
    assert "| success (%) | 100.0 |" in (tmp_path / "report.md").read_text()


def test_one_clutter_round_follows_the_protocol(tmp_path):
    report = run_suite("clutter_packed", rounds=1, out_dir=tmp_path)
    (record,) = report.records
    assert "error" not in record, record.get("error")
    assert 1 <= record["attempts"] <= record["requests"]
    assert record["attempts"] == sum(t["executed"] for t in record["turns"])
    assert record["ended"] in ("table clear", "declined every remaining object", "2 failed grasps in a row")
    metrics = {name: ours for name, ours, _ in report.metrics}
    # Packed, seeded round: at least 4 of 5 objects cleared and most grasps succeed.
    assert metrics["declutter rate (%)"] >= 80.0
    assert metrics["grasp success rate (%)"] >= 70.0


def _turn(executed: bool, success: bool = False) -> dict:
    return {"executed": executed, "success": success, "timings": {}}


def test_clutter_metrics_use_giga_definitions():
    # GIGA logs only executed grasps (a planner with no grasp ends the round), and pools the
    # declutter rate over all objects placed. Declined requests count only in the request rate.
    records = [
        {"objects": 5, "removed": 3, "turns": [_turn(True, True), _turn(False), _turn(True, True),
                                                _turn(True, False), _turn(True, True)]},
        {"objects": 3, "removed": 1, "turns": [_turn(False), _turn(False), _turn(True, True)]},
    ]
    metrics = dict(clutter_metrics(records))
    assert metrics["grasp success rate (%)"] == pytest.approx(100 * 4 / 5)
    assert metrics["request success rate (%)"] == pytest.approx(100 * 4 / 8)
    assert metrics["declutter rate (%)"] == pytest.approx(100 * 4 / 8)
    assert metrics["grasp attempts"] == 5 and metrics["requests"] == 8


def test_reports_without_executed_flags_count_every_request_as_an_attempt():
    records = [{"objects": 2, "removed": 1, "turns": [{"success": True, "timings": {}}, {"success": False, "timings": {}}]}]
    assert dict(clutter_metrics(records))["grasp success rate (%)"] == pytest.approx(50.0)


def test_each_grasp_the_arm_made_is_an_attempt_and_heaps_report_actions_by_size():
    grasp = {"kind": "grasp", "status": "failed"}
    again = [grasp, {"kind": "look", "status": "done"}, dict(grasp, status="done")]
    turns = [{"success": True, "grasps": 2, "executed": True, "on_table": 11, "actions": again, "timings": {}},
             {"success": True, "grasps": 1, "executed": True, "on_table": 3, "actions": [again[-1]], "timings": {}},
             {"success": False, "grasps": 0, "executed": False, "on_table": 6, "actions": [], "timings": {}}]
    metrics = dict(clutter_metrics([{"objects": 12, "removed": 2, "turns": turns}]))
    assert metrics["grasp attempts"] == 3 and metrics["grasp success rate (%)"] == pytest.approx(100 * 2 / 3)
    assert metrics["actions per successful request, 9-12 on the table"] == 3
    assert metrics["actions per successful request, 1-4 on the table"] == 1
    assert "actions per successful request, 5-8 on the table" not in metrics  # no success there
    small = [dict(t, on_table=min(t["on_table"], 5)) for t in turns]  # a 5-object pile: no rows by size
    assert not any("on the table" in name for name, _ in clutter_metrics([{"objects": 4, "turns": small}]))
    # What ended on the floor is counted over the rounds (two rounds: one each).
    fell = [{"objects": 5, "turns": turns, "fell": ["book"]}, {"objects": 5, "turns": turns, "fell": ["cup"]}]
    assert dict(clutter_metrics(fell))["objects off the table"] == 2 and metrics["objects off the table"] == 0


@pytest.mark.parametrize("status, stage, moved", [
    ("success", "done", True), ("failed", "execution", True),
    ("failed", "grasp", False), ("failed", "motion", False), ("failed", "perception", False),
    ("ambiguous", "perception", False), ("planned", "execution", False), ("rejected", "speech", False),
])
def test_only_turns_where_the_arm_went_for_the_object_are_grasp_attempts(status, stage, moved):
    assert arm_moved(SimpleNamespace(status=status, stage=stage)) is moved


def test_the_robot_asked_for_runs_listed_episodes_whatever_their_scenes_name():
    # flat_objects' scenes name the Panda; `bench --robot ur5e` must not run them on it anyway.
    from saygrasp.eval.bench import _jobs

    suite, path = load_suite("flat_objects")
    _, jobs, _, _ = _jobs(suite, path, "ur5e", None, None, "ur5e")
    assert all(job.args[0].robot == "ur5e" for job in jobs)
    _, jobs, _, _ = _jobs(suite, path, suite.robot, None, None)
    assert all(job.args[0].robot is None for job in jobs)  # no --robot: each scene's own arm
