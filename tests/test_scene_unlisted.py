"""A scene object the robot's library lacks (``library: false``, docs/scene_format.md): the simulator
builds it, the pipeline's object library (perception, grasp, language) does not hold its name; a
command naming it moves nothing."""

from __future__ import annotations

import json
import textwrap
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from saygrasp.app.frame_run import robot_model
from saygrasp.app.pipeline import Pipeline
from saygrasp.app.session import Session
from saygrasp.app.sim_run import run_episode
from saygrasp.cli import main
from saygrasp.core.errors import ObjectLibraryError, SceneError
from saygrasp.eval.bench import run_spec
from saygrasp.eval.episode import GroundTruthJudge
from saygrasp.eval.suites import EpisodeSpec
from saygrasp.eval.worker import Worker
from saygrasp.sim.objects import pipeline_library, unlisted_names
from saygrasp.sim.scene import Scene
from saygrasp.sim.scene_file import check_scene_file, load_scene, parse_scene
from saygrasp.sim.world import World

DEMO = Path(str(resources.files("saygrasp.assets").joinpath("demo_scene.yaml")))
MUG_LINE = "  - {name: mug, instance: mug, colour: white, position: [0.52, 0.0], yaw_deg: 90}\n"


def _write(tmp_path: Path, text: str, name: str = "scene.yaml") -> Path:
    p = tmp_path / name
    p.write_text(textwrap.dedent(text).lstrip("\n"))
    return p


@pytest.fixture
def unlisted_demo(tmp_path) -> Path:
    """The demo scene with its mug kept from the robot's library."""
    text = DEMO.read_text()
    assert MUG_LINE in text
    p = tmp_path / "demo_unlisted.yaml"
    p.write_text(text.replace(MUG_LINE, MUG_LINE.replace("instance: mug,", "instance: mug, library: false,")))
    return p


# --------------------------------------------------------------------------- the field


def test_library_defaults_to_true_and_parses_false():
    scene = parse_scene("objects:\n  - {name: mug, position: [0.5, 0.0]}\n  - {name: apple, library: false}\n")
    assert [o.library for o in scene.objects] == [True, False]
    assert scene.unlisted_names() == {"apple"}
    assert parse_scene("objects:\n  - {name: mug}\n").unlisted_names() == frozenset()


@pytest.mark.parametrize("value", ["0", '"false"', "[false]", "null"])
def test_a_library_value_that_is_not_true_or_false_is_refused_with_its_line(tmp_path, library, value):
    p = _write(tmp_path, f"""
    objects:
      - {{name: apple, position: [0.5, -0.15]}}
      - name: mug
        library: {value}
        position: [0.5, 0.1]
    """)
    scene, issues = check_scene_file(p, library)
    assert scene is None
    (issue,) = issues
    assert issue.line == 4 and issue.field == "objects.1.library", issue
    assert "true or false" in issue.fix
    with pytest.raises(SceneError) as err:
        load_scene(p, library)
    assert f"{p}:4" in err.value.problem


def test_objects_of_one_name_that_disagree_on_library_are_refused_with_the_line(tmp_path, library):
    p = _write(tmp_path, """
    objects:
      - {name: mug, library: false, position: [0.5, -0.2]}
      - {name: apple, position: [0.5, 0.0]}
      - name: Mug
        position: [0.5, 0.2]
    """)
    _, issues = check_scene_file(p, library)
    (issue,) = issues
    assert issue.line == 4 and issue.field == "objects.2.library", issue
    assert "object 0" in issue.message and "library: false" in issue.message and "the default" in issue.message
    with pytest.raises(SceneError) as err:
        load_scene(p, library)
    assert f"{p}:4: objects.2.library" in err.value.problem
    # An inline scene (a suite's, a test's) is not checked against the library: its names still must agree.
    inline = Scene.model_validate({"objects": [{"name": "mug", "library": False, "position": [0.5, -0.2]},
                                               {"name": "mug", "library": True, "position": [0.5, 0.2]}]})
    with pytest.raises(SceneError, match="objects 0 and 1 are both 'mug'"):
        inline.unlisted_names()


def test_objects_of_one_name_that_agree_are_fine(tmp_path, library):
    p = _write(tmp_path, """
    objects:
      - {name: apple, library: false, position: [0.5, -0.2]}
      - {name: apple, library: false, position: [0.5, 0.2]}
      - {name: mug, position: [0.5, 0.0]}
    """)
    scene = load_scene(p, library)
    assert scene.unlisted_names() == {"apple"}


def test_scene_check_names_the_unlisted_objects(unlisted_demo, capsys):
    assert main(["scene", "check", str(unlisted_demo)]) == 0
    assert "unknown to the robot (library: false): mug" in capsys.readouterr().out


# --------------------------------------------------------------------------- the libraries


def test_without_is_a_cached_smaller_library(library):
    smaller = library.without(["mug", "Toy block", "no_such_object"])
    assert "mug" not in smaller and "toy_block" not in smaller and "mug" in library
    assert len(smaller) == len(library) - 2
    assert smaller.names() == [n for n in library.names() if n not in ("mug", "toy_block")]
    assert library.without({"toy_block", "mug"}) is smaller  # one object per name set: caches keyed on it hold
    assert library.without([]) is library and library.without(["no_such_object"]) is library
    assert smaller.get("apple") is library.get("apple")
    assert np.allclose(smaller.mesh("apple").vertices, library.mesh("apple").vertices)
    with pytest.raises(ObjectLibraryError):
        smaller.get("mug")
    with pytest.raises(ObjectLibraryError, match="empty"):
        library.without(library.names())


def test_the_pipeline_library_lacks_the_name_and_the_world_has_the_body(unlisted_demo, library):
    scene = load_scene(unlisted_demo, library)
    known = pipeline_library(scene, library)
    assert "mug" not in known and "mug" in library
    assert pipeline_library(scene, library) is known
    assert pipeline_library(load_scene(DEMO, library), library) is library
    with World.from_scene(scene, library, settle_s=0.0) as world:
        assert "mug" in world.instances and world.instances["mug"].entry.name == "mug"
        assert world.library is library


def test_an_unlisted_mesh_object_takes_its_name_out(tmp_path, library):
    # A mesh object is never added to the pipeline's library; `library: false` also takes its name out.
    mug = library.get("mug")
    p = _write(tmp_path, f"""
    objects:
      - {{mesh: {Path(mug.folder)}, library: false, position: [0.5, 0.0]}}
      - {{name: apple, position: [0.5, 0.2]}}
    """)
    scene = load_scene(p, library)
    assert scene.unlisted_names() == frozenset()
    assert unlisted_names(scene) == {"mug"}
    assert "mug" not in pipeline_library(scene, library)


def test_pipeline_templates_follow_its_library(library):
    small = library.without(library.names()[3:])  # three objects: quick to build templates for
    pipe = Pipeline(small, robot_model("panda", np.eye(4)))
    full = pipe.templates
    assert full.names() == small.names()
    pipe.library = small.without([small.names()[0]])
    assert pipe.templates.names() == small.names()[1:]
    pipe.library = small
    assert pipe.templates is full  # built once per library


# --------------------------------------------------------------------------- runs on such a scene


def test_run_episode_refuses_a_command_naming_the_unlisted_object(unlisted_demo, library):
    judge = GroundTruthJudge("mug")
    result = run_episode(unlisted_demo, say="pick up the mug", library=library, judge=judge, record_frames=False)
    assert result.status == "rejected" and result.stage == "language", result.reason
    assert "mug" in result.reason
    assert result.plan is None and result.outcome is None and result.grasps is None
    assert judge.score is not None and judge.score.lifted_instance is None  # the ground truth knows the mug


def test_a_factory_pipeline_that_knows_the_unlisted_object_is_refused(unlisted_demo, library):
    def knows_everything(world):
        return Pipeline(library, world.robot, T_world_base=world.scene.robot.T_world_base)

    with pytest.raises(ValueError, match="library: false objects \\(mug\\)"):
        run_episode(unlisted_demo, say="pick up the mug", library=library, pipeline_factory=knows_everything,
                    record_frames=False)


def test_saygrasp_run_on_the_scene_does_not_move_the_arm(unlisted_demo, tmp_path, capsys):
    out = tmp_path / "run"
    code = main(["run", "--scene", str(unlisted_demo), "--say", "pick up the mug", "--out", str(out)])
    assert code == 1  # refused
    summary = json.loads((out / "result.json").read_text())
    assert summary["status"] == "rejected", summary["reason"]
    assert summary["motion"]["moved"] is False and summary["motion"]["commands"] == []
    assert "mug" in capsys.readouterr().out


def test_the_bench_worker_gives_each_scene_its_pipeline_library(unlisted_demo):
    worker = Worker()
    with World.from_scene(load_scene(unlisted_demo, worker.library), worker.library, settle_s=0.0) as world:
        pipe = worker.pipeline(world)
        assert "mug" not in pipe.library and "mug" in world.library
    with World.from_scene(load_scene(DEMO, worker.library), worker.library, settle_s=0.0) as world:
        assert worker.pipeline(world) is pipe and pipe.library is worker.library


def test_a_session_on_the_scene_does_not_know_the_object(unlisted_demo, library):
    session = Session(unlisted_demo, library)
    try:
        assert "mug" not in session.library and "mug" not in session.pipeline.library
        assert session.world is not None and "mug" in session.world.instances
        q0 = session.driver.joint_positions().copy()
        turn = session.turn("pick up the mug")
        assert turn.status == "refused" and "mug" in turn.reason, turn
        assert np.allclose(session.driver.joint_positions(), q0, atol=1e-6)
    finally:
        session.close()


def test_saygrasp_perceive_does_not_find_the_unlisted_object(unlisted_demo, tmp_path, capsys):
    out = tmp_path / "perceive"
    assert main(["perceive", str(unlisted_demo), "--say", "pick up the mug", "--out", str(out)]) == 1
    assert json.loads((out / "perception.json").read_text())["status"] == "not_found"
    assert "mug" in capsys.readouterr().out


def test_a_bench_episode_with_an_inline_unlisted_object_is_scored_against_the_whole_world():
    scene = {"robot": {"name": "panda"},
             "objects": [{"name": "mug", "instance": "mug", "library": False, "position": [0.52, 0.0]},
                         {"name": "apple", "instance": "apple", "colour": "red", "position": [0.5, -0.15]}]}
    record = run_spec(EpisodeSpec("unlisted-mug", scene, "pick up the mug", expected="mug"))
    assert record["status"] == "rejected" and record["stage"] == "language", record
    assert record["grasp_success"] is False and record["lifted_instance"] is None
