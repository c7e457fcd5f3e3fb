"""The learned grasp quality for objects with no model (issue 21, section 2): the floating-hand
trial that labels grasps, the features, the shipped model and its pin, and a tiny training run."""

from __future__ import annotations

import importlib.util
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest
import trimesh

from saygrasp.core.errors import GraspError
from saygrasp.core.grasp import Grasp
from saygrasp.core.gripper import PANDA_HAND
from saygrasp.grasp import learned
from saygrasp.grasp.features import CELLS, CHANNELS, N_SCALARS, grasp_features
from saygrasp.sim.grasp_trial import GraspTrial
from saygrasp.sim.layout import Placement
from saygrasp.sim.primitive_objects import KINDS, entry_from_parts, primitive_parts
from saygrasp.sim.scene import Scene

ROOT = Path(__file__).resolve().parents[1]


def _script(name: str):
    spec = importlib.util.spec_from_file_location(name, ROOT / "scripts" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def _top_grasp(x: float, y: float, z: float) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = np.diag([1.0, -1.0, -1.0])  # approach straight down
    T[:3, 3] = [x, y, z]
    return T


@pytest.fixture(scope="module")
def block_trial(tmp_path_factory):
    block = trimesh.creation.box(extents=[0.05, 0.05, 0.05])
    block.apply_translation([0.0, 0.0, 0.025])
    entry = entry_from_parts([block], tmp_path_factory.mktemp("meshes"), "block", mass=0.1)
    T = np.eye(4)
    T[:3, 3] = [0.5, 0.0, 0.0]
    return GraspTrial(Scene(robot=None, objects=[], placement=None), [Placement("block", entry, T)], "block")


def test_a_centred_top_grasp_lifts_a_5cm_block_and_one_beside_it_does_not(block_trial):
    r = block_trial.trial(_top_grasp(0.5, 0.0, 0.03), 0.07)
    assert r.success and r.rise > 0.12 and 0.045 < r.gap < 0.052, r
    again = block_trial.trial(_top_grasp(0.5, 0.0, 0.03), 0.07)
    assert again == r  # the same start every time: trials do not disturb each other
    assert not block_trial.trial(_top_grasp(0.5, 0.05, 0.03), 0.07).success  # 5 cm beside the centre


def test_a_hand_through_the_table_fails_without_physics(block_trial):
    r = block_trial.trial(_top_grasp(0.5, 0.0, 0.005), 0.07)
    assert not r.success and r.why == "hits_table"


@pytest.mark.parametrize("kind", KINDS)
def test_procedural_objects_stand_on_their_footprint_centre(kind):
    parts = primitive_parts(kind, np.random.default_rng(3))
    lo, hi = trimesh.util.concatenate(parts).bounds
    assert lo[2] == pytest.approx(0.0, abs=1e-9)
    assert (lo[:2] + hi[:2]) == pytest.approx([0.0, 0.0], abs=1e-9)
    assert all(p.is_convex for p in parts)


def _scene(rng):
    pts = rng.uniform([-0.03, -0.03, 0.0], [0.03, 0.03, 0.06], (800, 3))
    T = np.array([_top_grasp(0.0, 0.0, 0.03), _top_grasp(0.01, -0.02, 0.04)])
    return pts, T, np.array([0.07, 0.05])


def test_features_have_their_shape_and_do_not_change_when_everything_moves():
    pts, T, opening = _scene(np.random.default_rng(0))
    grid, scalars = grasp_features(T, opening, pts, 0.0)
    assert grid.shape == (2, CHANNELS, CELLS, CELLS) and scalars.shape == (2, N_SCALARS)
    assert grid[:, 0].sum() > 50 and np.all(grid[:, 2] <= 1.0)
    shift = np.array([0.31, -0.27, 0.75])
    T2 = T.copy()
    T2[:, :3, 3] += shift
    grid2, scalars2 = grasp_features(T2, opening, pts + shift, 0.75)
    assert np.allclose(grid, grid2, atol=1e-4) and np.allclose(scalars, scalars2, atol=1e-4)


def test_no_points_give_an_empty_grid():
    grid, scalars = grasp_features(_scene(np.random.default_rng(0))[1], np.array([0.07, 0.05]), np.zeros((0, 3)), 0.0)
    assert grid[:, 0].sum() == 0 and np.all(grid[:, 2] == 1.0) and np.all(scalars[:, 4] == 0)


def test_the_shipped_model_is_small_and_pinned():
    assert learned.WEIGHTS.stat().st_size < 1024 * 1024
    assert learned.file_sha256(learned.WEIGHTS) == __import__("json").loads(learned.CARD.read_text())["sha256"]
    assert learned.load_quality_model() is not None


def test_weights_that_differ_from_the_pin_are_refused(tmp_path):
    w = tmp_path / "quality_weights.pt"
    shutil.copy(learned.WEIGHTS, w)
    shutil.copy(learned.CARD, tmp_path / "quality_weights.json")
    learned.load_quality_model(w)
    with w.open("ab") as f:
        f.write(b"\0")
    with pytest.raises(GraspError, match="not the ones pinned"):
        learned.load_quality_model(w)
    with pytest.raises(GraspError, match="missing"):
        learned.load_quality_model(tmp_path / "none.pt")


def test_rank_gives_probabilities_for_a_batch():
    pts, T, opening = _scene(np.random.default_rng(1))
    grasps = [Grasp(t, float(o), float(o) - 0.02, "top_down", 0.5) for t, o in zip(T, opening)] * 4
    p = learned.rank(grasps, pts, PANDA_HAND, 0.0)
    assert p.shape == (8,) and np.all((p >= 0) & (p <= 1))
    assert np.allclose(p[:2], p[2:4])
    assert learned.rank([], pts, PANDA_HAND).shape == (0,)


def test_a_tiny_training_run_on_generated_data(tmp_path):
    """9-15 s on 2 shared cores: 4 objects simulated, 3 epochs."""
    from saygrasp.objects.library import ObjectLibrary

    data_script, train_script = _script("grasp_data"), _script("train_grasp_quality")
    lib = ObjectLibrary.builtin()
    rows = [r for i in range(4) if not isinstance(r := data_script.object_rows(i, 5, tmp_path, lib), str)]
    assert rows
    data = {k: np.concatenate([r[k] for r in rows]) for k in rows[0]}
    assert 100 < len(data["label"]) and set(np.unique(data["label"])) <= {0, 1}
    model, numbers = train_script.train(data, seed=0, epochs=3, log=False)
    assert 0.0 <= numbers["train_accuracy"] <= 1.0 and numbers["val_grasps"] > 0
    p = learned.predict(model, data["grid"][:10].astype(np.float32), data["scalars"][:10])
    assert p.shape == (10,) and np.all((p >= 0) & (p <= 1))


def test_plan_grasps_ranks_an_object_with_no_model_by_the_learned_quality(tmp_path):
    from saygrasp.eval.grasp_cases import make_case
    from saygrasp.grasp.options import GraspOptions
    from saygrasp.grasp.plan import plan_grasps
    from saygrasp.grasp.search import looks_reachable
    from saygrasp.objects.library import ObjectLibrary

    lib = ObjectLibrary.builtin()
    case = make_case(np.random.default_rng([7, 0]), tmp_path, lib)
    assert case.plan is not None, case.error
    r = case.perception
    plan = plan_grasps(r.pose, lib.shape_of(r.pose), r.scene_points_world, r.table.height, PANDA_HAND,
                       options=GraspOptions(quality="learned"))
    assert "quality" in plan.timings
    p = learned.rank(plan.candidates, r.scene_points_world, PANDA_HAND, r.table.height)
    reach = looks_reachable(np.array([g.T_world_tcp for g in plan.candidates]), GraspOptions())
    assert np.all(np.diff(p[reach]) <= 1e-9)  # best first among those that look reachable
    with pytest.raises(ValueError, match="quality"):
        plan_grasps(r.pose, lib.shape_of(r.pose), r.scene_points_world, r.table.height, PANDA_HAND,
                    options=GraspOptions(quality="oracle"))
