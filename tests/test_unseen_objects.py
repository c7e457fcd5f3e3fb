"""Generated objects (objects/unseen.py): deterministic, closed, gripper-sized, every family, names of their
own, a cache that never touches what it did not write, and the suites that put them on the table."""

from __future__ import annotations

import dataclasses
import hashlib
import json

import mujoco
import numpy as np
import pytest
from PIL import Image
from scipy.spatial.transform import Rotation

from saygrasp.core.colours import COLOURS
from saygrasp.core.errors import ObjectLibraryError
from saygrasp.core.lexicon import (COLOURS_EN, COLOURS_ZH, SHAPE_WORDS_EN, SHAPE_WORDS_ZH, SIZES_EN,
                                   WILDCARD_HEADS_EN, WILDCARD_HEADS_ZH)
from saygrasp.eval.bench import _jobs, run_suite
from saygrasp.eval.clutter import _round_objects
from saygrasp.eval.suites import Suite, SuiteError, load_suite
from saygrasp.language import parse
from saygrasp.objects.implicit import closed
from saygrasp.objects.library import ObjectLibrary, load_object_folder
from saygrasp.objects.meshio import is_model_frame
from saygrasp.objects.mjcf import add_object
from saygrasp.objects.physics import configure_physics
from saygrasp.objects.unseen import (DEV_SEEDS, NOUNS, SIZE_LIMITS, TEST_SEEDS, look_of, object_name, seed_of, sizes,
                                     unseen_folders, unseen_library, unseen_object)
from saygrasp.objects.unseen_cache import MANIFEST, generator_key, write_unseen
from saygrasp.objects.unseen_design import MASS
from saygrasp.objects.unseen import main as unseen_main
from saygrasp.objects.unseen_preview import write_grid

SEEDS = range(0, 40)  # development seeds


@pytest.fixture(scope="module")
def generated():
    return {s: unseen_object(s) for s in SEEDS}


def test_the_same_seed_gives_the_same_object(generated):
    again = unseen_object(7)
    first = generated[7]
    assert np.array_equal(again.built.mesh.vertices, first.built.mesh.vertices)
    assert np.array_equal(again.built.mesh.faces, first.built.mesh.faces)
    assert all(np.array_equal(a.vertices, b.vertices) for a, b in zip(again.built.parts, first.built.parts))
    assert again.built.info == first.built.info and again.look == first.look
    assert not np.array_equal(generated[8].built.mesh.vertices[:10], first.built.mesh.vertices[:10])


def test_dev_seeds_give_closed_gripper_sized_objects_in_the_model_frame(generated):
    for seed, obj in generated.items():
        mesh, info = obj.built.mesh, obj.built.info
        assert obj.name == object_name(seed) and seed_of(obj.name) == seed
        assert closed(mesh), seed
        assert mesh.volume > 0 and is_model_frame(mesh), seed
        got = sizes(mesh)
        for key, (lo, hi) in SIZE_LIMITS.items():
            assert lo - 1e-4 <= got[key] <= hi + 1e-4, (seed, key, got[key])
        assert MASS[0] <= info["mass"] <= MASS[1]
        assert info["colours"][0] == obj.look.colour and obj.look.colour in COLOURS  # then an accent's
        assert (obj.baked is None) == (obj.painted == "plain")  # a patterned one is drawn with its texture
        assert info["synonyms_en"] == [obj.look.noun] and info["synonyms_zh"] == [obj.look.noun_zh]
        assert 1 <= len(obj.built.parts) <= 3
        for part in obj.built.parts:  # convex, and never much outside the surface
            assert closed(part) and part.volume <= part.convex_hull.volume * 1.0001
            assert np.all(part.bounds[0] >= mesh.bounds[0] - 0.004) and np.all(part.bounds[1] <= mesh.bounds[1] + 0.004)
        assert info["resting_poses"] and abs(sum(p["probability"] for p in info["resting_poses"])) <= 1.0001


def test_every_family_and_many_nouns_and_colours_occur(generated):
    looks = [o.look for o in generated.values()]
    assert {lk.family for lk in looks} == {"superquadric", "compound", "scan"}
    assert len({lk.noun for lk in looks}) >= 10 and len({lk.colour for lk in looks}) >= 8
    assert {o.detail.split()[0] for o in generated.values() if o.look.family == "scan"} == {"noisy"}
    kinds = {k for o in generated.values() if o.look.family == "compound" for k in o.detail.split("+")}
    assert kinds == {"box", "cylinder", "sphere", "capsule", "ellipsoid"}


def test_the_look_is_the_objects_and_cheap(generated):
    assert all(look_of(s) == o.look for s, o in generated.items())


def test_nouns_are_no_builtin_name_synonym_category_or_word_the_parsers_read(library):
    taken_en = {w for e in library for p in (e.name.replace("_", " "), e.category, *e.synonyms_en) for w in p.split()}
    taken_zh = {s for e in library for s in e.synonyms_zh}
    parser_words = set(COLOURS_EN) | set(SHAPE_WORDS_EN) | set(SIZES_EN) | WILDCARD_HEADS_EN
    for noun, zh in NOUNS:
        assert noun not in taken_en | parser_words, noun
        assert zh not in taken_zh and not any(w in zh for w in WILDCARD_HEADS_ZH | set(COLOURS_ZH) | set(SHAPE_WORDS_ZH)), zh
    assert len({n for n, _ in NOUNS}) == len(NOUNS) == len({z for _, z in NOUNS})


def test_each_noun_is_understood_in_english_and_mandarin(generated, library, tmp_path):
    template = next(iter(generated.values()))
    folder = unseen_folders([template.seed], cache_dir=tmp_path)[0]
    entry, mesh = load_object_folder(folder)
    entries = {e.name: e for e in library}
    meshes = {e.name: library.mesh(e.name) for e in library}
    for i, (noun, zh) in enumerate(NOUNS):
        name = f"unseen_{900 + i}"
        entries[name] = dataclasses.replace(entry, name=name, synonyms_en=(noun,), synonyms_zh=(zh,), colours=("red",))
        meshes[name] = mesh
    lib = ObjectLibrary(entries, meshes)
    for i, (noun, zh) in enumerate(NOUNS):
        for text in (f"pick up the red {noun}", f"拿起红色的{zh}"):
            command = parse(text, lib)
            assert command.status == "ok", (text, command.message)
            assert command.target.object_names == (f"unseen_{900 + i}",), (text, command.target)
            assert command.target.colours == ("red",), text


def test_test_seeds_generate_and_differ_from_each_other_and_from_dev_seeds(generated):
    """The one look at TEST_SEEDS: that they work. Nothing else in the repository uses them."""
    a, b = unseen_object(TEST_SEEDS.start), unseen_object(TEST_SEEDS.start + 1)
    assert closed(a.built.mesh) and closed(b.built.mesh)
    digest = {hashlib.sha256(o.built.mesh.vertices.tobytes()).hexdigest() for o in (a, b, *generated.values())}
    assert len(digest) == 2 + len(generated)
    assert set(DEV_SEEDS).isdisjoint(TEST_SEEDS)


def test_the_library_is_the_builtins_plus_the_generated_objects_read_from_the_cache(tmp_path, library):
    lib = unseen_library([3, 4], cache_dir=tmp_path, base=library)
    assert len(lib) == len(library) + 2 and {"unseen_3", "unseen_4", "apple"} <= set(lib.names())
    folder = tmp_path / generator_key() / "unseen_3"
    assert lib.get("unseen_3").folder == folder and (folder / MANIFEST).is_file()
    before = {p: p.stat().st_mtime_ns for p in folder.rglob("*")}
    again = unseen_library([3], cache_dir=tmp_path, base=library)  # read, not written again
    assert {p: p.stat().st_mtime_ns for p in folder.rglob("*")} == before
    assert np.allclose(again.mesh("unseen_3").vertices, lib.mesh("unseen_3").vertices)
    assert lib.get("apple") is library.get("apple")  # the built-ins are shared, not read again


def test_the_cache_never_replaces_or_deletes_a_folder_it_did_not_write(tmp_path):
    key = generator_key()
    foreign = tmp_path / key / "unseen_5"
    foreign.mkdir(parents=True)
    (foreign / "notes.txt").write_text("mine")
    with pytest.raises(ObjectLibraryError, match="did not write it"):
        unseen_folders([5], cache_dir=tmp_path)
    assert (foreign / "notes.txt").read_text() == "mine" and sorted(p.name for p in foreign.iterdir()) == ["notes.txt"]
    # Ours, but a file was added: no longer ours to replace.
    (folder,) = unseen_folders([6], cache_dir=tmp_path)
    (folder / "extra.txt").write_text("a user's")
    (folder / "mesh.obj").write_text("broken")
    with pytest.raises(ObjectLibraryError, match="did not write it"):
        unseen_folders([6], cache_dir=tmp_path)
    assert (folder / "extra.txt").read_text() == "a user's"
    # Ours and damaged, nothing added: written again.
    (folder / "extra.txt").unlink()
    unseen_folders([6], cache_dir=tmp_path)
    assert (folder / "mesh.obj").read_text() != "broken"
    # A file where the folder would go is refused as well; nothing is left behind beside it.
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "unseen_7").write_text("a file")
    with pytest.raises(ObjectLibraryError):
        write_unseen(unseen_object(7), tmp_path / "out")
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["unseen_7"]


def test_the_preview_picture_is_written_and_only_ours_replaced(tmp_path):
    folders = unseen_folders([0, 1], cache_dir=tmp_path / "cache")
    out = write_grid(folders, tmp_path / "grid.png")
    with Image.open(out) as img:
        assert img.size[0] > 0 and img.info.get("Software", "").startswith("saygrasp")
    write_grid(folders, out)  # ours: replaced
    Image.new("RGB", (4, 4)).save(tmp_path / "theirs.png")
    with pytest.raises(ObjectLibraryError):
        write_grid(folders, tmp_path / "theirs.png")


def test_generated_objects_dropped_on_the_table_settle(tmp_path, library):
    """As tests/test_objects_stability.py for the built-ins, on a dozen generated objects."""
    seeds = list(range(12))
    lib = unseen_library(seeds, cache_dir=tmp_path, base=library)
    spec = configure_physics(mujoco.MjSpec())
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[3, 3, 0.02], pos=[0, 0, 0.73],
                            friction=[0.8, 0.02, 0.002])
    for i, s in enumerate(seeds):
        add_object(spec, lib.get(object_name(s)), object_name(s), pos=(0.4 * (i % 6), 0.4 * (i // 6), 0.755),
                   quat_wxyz=(np.cos(0.15 * i), 0, 0, np.sin(0.15 * i)))
    model = spec.compile()
    data = mujoco.MjData(model)
    steps, keep_from = int(round(4.0 / model.opt.timestep)), int(round(2.0 / model.opt.timestep))
    qpos = np.empty((steps - keep_from, model.nq))
    for k in range(steps):
        mujoco.mj_step(model, data)
        if k >= keep_from:
            qpos[k - keep_from] = data.qpos
    for i, s in enumerate(seeds):
        q = qpos[:, 7 * i:7 * i + 7]
        rot = Rotation.from_quat(q[:, [4, 5, 6, 3]])
        assert 1000 * np.linalg.norm(q[:, :3] - q[0, :3], axis=1).max() < 2.0, s
        assert np.degrees((rot * rot[0].inv()).magnitude()).max() < 4.0, s
        assert q[-1, 2] > 0.75 - 0.0015, s  # on the table, not through it


# ---------------------------------------------------------------- suites

# The first three rounds of every clutter suite from before generated objects existed: objects, colours
# and the next random draw (so that nothing extra was drawn), hashed.
ROUNDS_BEFORE = {"clutter_heap": "369f1d8ca1867e9d", "clutter_packed": "03d2ffd0b82ab55d",
                 "clutter_pile": "03d2ffd0b82ab55d", "no_mesh_packed": "6619aab616bb2a1a",
                 "no_mesh_pile": "1c81e1d592157678"}


def _first_rounds(name: str) -> tuple[Suite, list]:
    suite, path = load_suite(name)
    _, jobs, _, _ = _jobs(suite, path, suite.robot, 3, None)
    out = []
    for job in jobs:
        seed = job.args[3]
        rng = np.random.default_rng(seed)
        objects, _ = _round_objects(suite, rng)
        out.append([seed, objects, int(rng.integers(1 << 30))])
    return suite, out


@pytest.mark.parametrize("name", sorted(ROUNDS_BEFORE))
def test_suites_without_generated_objects_draw_the_rounds_they_always_did(name):
    _, rounds = _first_rounds(name)
    assert hashlib.sha256(json.dumps(rounds, sort_keys=True).encode()).hexdigest()[:16] == ROUNDS_BEFORE[name]


@pytest.mark.parametrize("name,listed", [("unseen_mesh_packed", True), ("unseen_mesh_pile", True),
                                         ("no_mesh_unseen_packed", False), ("no_mesh_unseen_pile", False)])
def test_unseen_suites_put_two_or_three_dev_objects_in_each_round(name, listed):
    suite, rounds = _first_rounds(name)
    assert suite.depth_noise == "d435" and suite.robot == "panda" and suite.objects_per_round == 5
    for _, objects, _ in rounds:
        generated = [o for o in objects if seed_of(o["name"]) is not None]
        assert 2 <= len(generated) <= 3 and len(objects) == 5
        assert all(seed_of(o["name"]) in DEV_SEEDS for o in generated)
        assert all(("library" not in o) == listed for o in generated)
        pairs = [(look_of(seed_of(o["name"])).noun, o["colour"]) for o in generated]
        assert len(set(pairs)) == len(pairs)


def test_the_held_out_check_draws_only_test_seeds_in_the_same_layouts():
    from saygrasp.core.errors import SaygraspError
    from saygrasp.eval.unseen import held_out_suite

    suite, dev_rounds = _first_rounds("unseen_mesh_pile")
    held = held_out_suite(suite)
    for (seed, dev_objects, _), (other_seed, objects) in zip(dev_rounds, (
            (s, _round_objects(held, np.random.default_rng(s))[0]) for s, _, _ in dev_rounds)):
        generated = [seed_of(o["name"]) for o in objects if seed_of(o["name"]) is not None]
        assert seed == other_seed and len(objects) == len(dev_objects)
        assert generated and all(g in TEST_SEEDS for g in generated)
    with pytest.raises(SaygraspError, match="no generated objects"):
        held_out_suite(load_suite("clutter_pile")[0])


def test_unseen_suite_fields_are_checked():
    base = {"name": "x", "protocol": "clutter", "object_pool": ["apple"]}
    with pytest.raises(ValueError, match="needs unseen_seeds"):
        Suite.model_validate({**base, "unseen_per_round": 2})
    with pytest.raises(ValueError, match="fewer than 3 seeds"):
        Suite.model_validate({**base, "unseen_seeds": [5, 7], "unseen_per_round": [2, 3]})
    with pytest.raises(ValueError, match="exceed objects_per_round"):
        Suite.model_validate({**base, "unseen_seeds": [0, 99], "unseen_per_round": 6})
    with pytest.raises(ValueError):
        Suite.model_validate({**base, "unseen_seeds": [0, 99], "unseen_per_round": [3, 2]})
    ok = Suite.model_validate({**base, "unseen_seeds": [0, 99], "unseen_per_round": [2, 3], "unseen_listed": False})
    assert ok.unseen_per_round == (2, 3)
    with pytest.raises(SuiteError):
        load_suite("no_such_unseen_suite")


def test_one_round_of_unseen_mesh_packed_asks_for_generated_objects_by_noun(tmp_path, monkeypatch):
    monkeypatch.setenv("SAYGRASP_CACHE", str(tmp_path / "cache"))  # generated here, not in the user's cache
    report = run_suite("unseen_mesh_packed", rounds=1, out_dir=tmp_path / "out")
    (record,) = report.records
    assert "error" not in record, record.get("error")
    asked = [t for t in record["turns"] if t.get("unseen")]
    assert asked and record["attempts"] >= 1
    nouns = {n for n, _ in NOUNS}
    assert all(t["command"].split()[-1] in nouns and not t["unlisted"] for t in asked)
    metrics = {name: ours for name, ours, _ in report.metrics}
    assert metrics["requests for generated objects"] == len(asked)
    assert list((tmp_path / "cache" / "unseen" / generator_key()).iterdir())


def test_the_command_line_writes_the_folders(tmp_path, capsys):
    assert unseen_main(["--seeds", "2,3", "--out", str(tmp_path), "--no-preview"]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["unseen_2", "unseen_3"]
    assert ObjectLibrary.from_folders(tmp_path, include_builtin=False).names() == ["unseen_2", "unseen_3"]
    with pytest.raises(SystemExit):
        unseen_main(["--seeds", "a:b", "--out", str(tmp_path)])


def test_bench_held_out_on_a_suite_without_generated_objects_is_a_usage_error_that_writes_nothing(tmp_path, capsys):
    from saygrasp.cli import main

    assert main(["bench", "--suite", "clutter_pile", "--held-out", "--rounds", "1", "--out", str(tmp_path / "b")]) == 2
    assert "no generated objects" in capsys.readouterr().err and not (tmp_path / "b").exists()
