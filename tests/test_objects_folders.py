"""User object folders: validation errors that name file, field and fix; normalisation; the convex cache."""

from __future__ import annotations

import json
import os
import time
from pathlib import Path

import numpy as np
import pytest
import trimesh

from saygrasp.core.errors import ObjectLibraryError
from saygrasp.objects.library import ObjectLibrary
from saygrasp.objects.meshio import check_mesh

GOOD_YAML = """\
name: {name}
category: test
synonyms_en: [widget]
synonyms_zh: [小部件]
colours: [red, blue]
mass: 0.1
friction: 0.8
symmetry: box
"""


def make_folder(root: Path, name: str = "widget", yaml_text: str | None = None,
                mesh: trimesh.Trimesh | None = None, mesh_name: str = "widget.stl") -> Path:
    folder = root / name
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "object.yaml").write_text(GOOD_YAML.format(name=name) if yaml_text is None else yaml_text)
    if mesh is not None:
        mesh.export(folder / mesh_name)
    return folder


def box(size=(0.04, 0.03, 0.02), offset=(0.0, 0.0, 0.0)) -> trimesh.Trimesh:
    m = trimesh.creation.box(size)
    m.apply_translation(offset)
    return m


@pytest.fixture(autouse=True)
def private_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("SAYGRASP_CACHE", str(tmp_path / "cache"))


def load_error(path: Path) -> ObjectLibraryError:
    with pytest.raises(ObjectLibraryError) as err:
        ObjectLibrary.from_folders(path, include_builtin=False)
    return err.value


def test_user_folder_added_by_path_and_normalised(tmp_path):
    # A box in the air, off-centre: the library moves it into the model frame.
    make_folder(tmp_path / "mine", mesh=box(offset=(0.3, -0.2, 0.5)))
    lib = ObjectLibrary.from_folders(tmp_path / "mine")
    assert "widget" in lib and "apple" in lib and len(lib) == 28
    entry = lib.get("widget")
    assert entry.synonyms_zh == ("小部件",) and entry.colours == ("red", "blue")
    assert entry.rgba[0] > 0.8  # default colour: the first colour name
    b = lib.mesh("widget").bounds
    assert np.allclose(b, [[-0.02, -0.015, 0.0], [0.02, 0.015, 0.02]], atol=1e-6)
    assert np.allclose(entry.extents, (0.04, 0.03, 0.02))
    assert len(entry.collision_paths) == 1  # a box is convex: its hull
    only = ObjectLibrary.from_folders(tmp_path / "mine" / "widget", include_builtin=False)
    assert only.names() == ["widget"]


def test_y_up_glb_is_turned_z_up(tmp_path):
    tall_in_y = box(size=(0.02, 0.10, 0.03))
    folder = make_folder(tmp_path, mesh=tall_in_y, mesh_name="widget.glb")
    (folder / "object.yaml").write_text(GOOD_YAML.format(name="widget") + "up_axis: '+y'\n")
    lib = ObjectLibrary.from_folders(folder, include_builtin=False)
    assert np.allclose(lib.get("widget").extents, (0.02, 0.03, 0.10), atol=1e-6)


def test_user_object_replaces_builtin_of_same_name(tmp_path):
    make_folder(tmp_path, name="apple", mesh=box())
    lib = ObjectLibrary.from_folders(tmp_path)
    assert lib.get("apple").category == "test" and len(lib) == 27


def test_broken_yaml_names_the_line(tmp_path):
    folder = make_folder(tmp_path, yaml_text="name: widget\ncolours: [red\nmass: 0.1\n", mesh=box())
    err = load_error(folder)
    assert "object.yaml" in err.problem and "line" in err.problem and "YAML" in err.problem
    assert err.fix


def test_bad_field_is_named(tmp_path):
    folder = make_folder(tmp_path, yaml_text=GOOD_YAML.format(name="widget").replace("mass: 0.1", "mass: -2"),
                         mesh=box())
    err = load_error(folder)
    assert "'mass'" in err.problem and "greater than 0" in err.problem and "mass" in err.fix


def test_unknown_field_and_colour_and_missing_field(tmp_path):
    folder = make_folder(tmp_path, yaml_text=GOOD_YAML.format(name="widget") + "weight: 3\n", mesh=box())
    err = load_error(folder)
    assert "'weight'" in err.problem and "allowed fields" in err.fix
    (folder / "object.yaml").write_text(GOOD_YAML.format(name="widget").replace("[red, blue]", "[reddish]"))
    assert "reddish" in load_error(folder).problem
    (folder / "object.yaml").write_text(GOOD_YAML.format(name="widget").replace("friction: 0.8\n", ""))
    err = load_error(folder)
    assert "'friction'" in err.problem and "add the field" in err.fix


def test_missing_yaml_and_missing_mesh(tmp_path):
    (tmp_path / "empty").mkdir()
    assert "no object folders" in load_error(tmp_path / "empty").problem
    folder = make_folder(tmp_path, mesh=None)
    err = load_error(folder)
    assert "no mesh file" in err.problem and "mesh" in err.fix
    (folder / "object.yaml").write_text(GOOD_YAML.format(name="widget") + "mesh: gone.obj\n")
    err = load_error(folder)
    assert "gone.obj" in err.problem and "does not exist" in err.problem
    assert "does not exist" in load_error(tmp_path / "nowhere").problem


def test_broken_and_empty_meshes(tmp_path):
    folder = make_folder(tmp_path)
    (folder / "widget.stl").write_bytes(b"solid nothing\nendsolid nothing\n")
    err = load_error(folder)
    assert "widget.stl" in err.problem and ("empty" in err.problem or "cannot read" in err.problem)
    (folder / "widget.stl").write_bytes(b"\x00\x01garbage" * 7)
    err = load_error(folder)
    assert "widget.stl" in err.problem and err.fix


def test_millimetre_mesh_is_refused_with_the_unit_hint(tmp_path):
    folder = make_folder(tmp_path, mesh=box(size=(120.0, 80.0, 60.0)))
    err = load_error(folder)
    assert "120 m across" in err.problem and "millimetres" in err.problem
    assert "scale it to metres" in err.fix and "1000" in err.fix


def test_non_finite_and_tiny_meshes():
    bad = box()
    bad.vertices[0, 0] = np.nan
    with pytest.raises(ObjectLibraryError, match="NaN"):
        check_mesh(bad, "nan.stl")
    with pytest.raises(ObjectLibraryError, match="mm across"):
        check_mesh(box(size=(0.001, 0.001, 0.001)), "tiny.stl")


def test_duplicate_names_in_one_folder(tmp_path):
    make_folder(tmp_path, name="a", yaml_text=GOOD_YAML.format(name="widget"), mesh=box())
    make_folder(tmp_path, name="b", yaml_text=GOOD_YAML.format(name="widget"), mesh=box())
    assert "two objects are called 'widget'" in load_error(tmp_path).problem


@pytest.mark.slow  # a convex decomposition (CoACD)
def test_concave_user_mesh_decomposed_once_then_cached(tmp_path):
    # A small open cup: CoACD must keep its cavity; the parts land in $SAYGRASP_CACHE/convex/<sha256>/.
    from saygrasp.objects import shapes

    cup = shapes.revolve([(0, 0), (0.03, 0), (0.03, 0.05), (0.025, 0.05), (0.025, 0.005), (0, 0.005)], 12)
    folder = make_folder(tmp_path / "lib", name="pot", yaml_text=GOOD_YAML.format(name="pot")
                         + "coacd_threshold: 0.2\nmax_parts: 4\n", mesh=cup, mesh_name="pot.obj")
    t0 = time.perf_counter()
    lib = ObjectLibrary.from_folders(folder, include_builtin=False)
    first = time.perf_counter() - t0
    parts = lib.get("pot").collision_paths
    assert 2 <= len(parts) <= 4
    cache = Path(os.environ["SAYGRASP_CACHE"]) / "convex"
    (key,) = [p.name for p in cache.iterdir()]
    import hashlib

    assert key == hashlib.sha256((folder / "pot.obj").read_bytes()).hexdigest()
    meta = json.loads((cache / key / "meta.json").read_text())
    assert meta["settings"]["max_parts"] == 4 and meta["decomposition"]["method"] == "coacd"
    hulls = lib.collision_meshes("pot")
    centre = np.array([0.0, 0.0, 0.03])
    assert not any(np.all(np.einsum("ij,ij->i", h.face_normals, centre - h.triangles[:, 0]) <= 0) for h in hulls)
    mtimes = [p.stat().st_mtime_ns for p in parts]
    t0 = time.perf_counter()
    again = ObjectLibrary.from_folders(folder, include_builtin=False)
    second = time.perf_counter() - t0
    assert again.get("pot").collision_paths == parts
    assert [p.stat().st_mtime_ns for p in parts] == mtimes  # reused, not rewritten
    assert second < first / 5


def test_a_hand_written_folder_decomposes_within_the_time_limit(tmp_path, monkeypatch, caplog):
    # The library's own decomposition of a folder without parts is bounded like `objects add`'s:
    # out of time, the convex hull, said in a warning (ten scanned meshes once took 17 min here).
    from saygrasp.objects import convex, shapes

    monkeypatch.setattr(convex, "DECOMPOSITION_TIME_LIMIT", 1e-3)
    cup = shapes.revolve([(0, 0), (0.03, 0), (0.03, 0.05), (0.025, 0.05), (0.025, 0.005), (0, 0.005)], 12)
    folder = make_folder(tmp_path / "lib", name="pot", yaml_text=GOOD_YAML.format(name="pot")
                         + "decomposition: coacd\n", mesh=cup, mesh_name="pot.obj")
    with caplog.at_level("WARNING"):
        lib = ObjectLibrary.from_folders(folder, include_builtin=False)
    assert len(lib.get("pot").collision_paths) == 1
    assert "within" in caplog.text and "convex hull" in caplog.text
    meta = json.loads((lib.get("pot").collision_paths[0].parent / "meta.json").read_text())
    assert meta["decomposition"]["method"] == "hull_after_timeout"


def test_bare_mesh_file_entry(tmp_path):
    from saygrasp.objects.library import entry_from_mesh

    path = tmp_path / "Brick.stl"
    box(size=(0.06, 0.04, 0.03), offset=(1.0, 2.0, 3.0)).export(path)
    entry = entry_from_mesh(path, mass=0.3)
    assert entry.name == "brick" and entry.mass == 0.3 and len(entry.collision_paths) == 1
    model = trimesh.load(str(entry.mesh_path), force="mesh")
    assert np.allclose(model.bounds, [[-0.03, -0.02, 0.0], [0.03, 0.02, 0.03]], atol=1e-5)
    with pytest.raises(ObjectLibraryError, match="not a mesh file"):
        entry_from_mesh(tmp_path / "brick.txt")
