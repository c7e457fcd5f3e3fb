"""``saygrasp objects add``: bad meshes refused with their reason, units, repair, the written entry."""

from __future__ import annotations

import json
import logging
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import trimesh
from PIL import Image

from saygrasp.core.errors import ObjectLibraryError
from saygrasp.objects import mesh_import
from saygrasp.objects.add import MANIFEST, AddRequest, add_mesh
from saygrasp.objects.library import ObjectLibrary

ROOT = Path(__file__).resolve().parents[1]


def cup_mm() -> trimesh.Trimesh:
    """A 60 mm x 90 mm open cup (3 mm wall, 4 mm floor) in millimetres, closed surface."""
    return trimesh.creation.revolve(np.array([[0, 0], [30, 0], [30, 90], [27, 90], [27, 4], [0, 4]]), sections=48)


def add(tmp_path: Path, mesh_file: Path, name: str = "thing", **kw) -> object:
    return add_mesh(AddRequest(mesh_file=mesh_file, name=name, dest=tmp_path / "lib", preview=kw.pop("preview", False),
                               **kw))


def refused(tmp_path, mesh_file, match, **kw):
    with pytest.raises(ObjectLibraryError, match=match) as err:
        add(tmp_path, mesh_file, **kw)
    assert err.value.fix  # every refusal says what to do
    assert not (tmp_path / "lib" / kw.get("name", "thing")).exists()
    return err.value


def test_path_to_nothing_is_refused(tmp_path):
    refused(tmp_path, tmp_path / "nope.obj", "does not exist")


def test_empty_mesh_is_refused(tmp_path):
    f = tmp_path / "empty.obj"
    f.write_text("# nothing\nv 0 0 0\nv 1 0 0\n")
    refused(tmp_path, f, "empty")


def test_nan_vertices_are_refused(tmp_path):
    f = tmp_path / "nan.obj"
    f.write_text("v 0 0 0\nv 0.05 0 0\nv 0 0.05 0\nv nan 0 0.05\nf 1 2 3\nf 1 2 4\nf 2 3 4\nf 1 3 4\n")
    refused(tmp_path, f, "NaN or infinite")


def test_flat_mesh_has_no_volume(tmp_path):
    f = tmp_path / "sheet.stl"
    trimesh.Trimesh([[0, 0, 0], [0.1, 0, 0], [0.1, 0.1, 0], [0, 0.1, 0]], [[0, 1, 2], [0, 2, 3]]).export(f)
    refused(tmp_path, f, "flat")


def test_too_many_faces_refused_from_the_file_header(tmp_path, monkeypatch):
    # A binary STL says its triangle count in its header: refused before trimesh reads it.
    f = tmp_path / "big.stl"
    trimesh.creation.icosphere(subdivisions=3, radius=0.05).export(f)
    monkeypatch.setattr(mesh_import, "MAX_FACES", 1000)
    monkeypatch.setattr(mesh_import.trimesh, "load", lambda *a, **k: pytest.fail("loaded a mesh over the limit"))
    err = refused(tmp_path, f, "1,280 faces, more than the 1,000")
    assert "decimate" in err.fix


@pytest.mark.parametrize("suffix", [".obj", ".ply", ".glb"])
def test_declared_faces_read_without_loading(tmp_path, suffix):
    f = tmp_path / f"m{suffix}"
    trimesh.creation.icosphere(subdivisions=2).export(f)
    assert mesh_import.declared_faces(f) == 320


def test_mesh_over_the_kept_faces_is_decimated(tmp_path, monkeypatch):
    f = tmp_path / "ball.ply"
    trimesh.creation.icosphere(subdivisions=4, radius=0.04).export(f)  # 5120 faces
    monkeypatch.setattr(mesh_import, "KEEP_FACES", 1500)
    result = add(tmp_path, f)
    assert len(trimesh.load(result.entry.mesh_path).faces) <= 1500
    assert any("decimated from 5120" in n for n in result.notes)


def test_mesh_over_the_kept_faces_refused_without_a_decimator(tmp_path, monkeypatch):
    f = tmp_path / "ball.ply"
    trimesh.creation.icosphere(subdivisions=4, radius=0.04).export(f)
    monkeypatch.setattr(mesh_import, "KEEP_FACES", 1500)
    monkeypatch.setitem(sys.modules, "fast_simplification", None)  # import fails as if not installed
    err = refused(tmp_path, f, "5,120 faces, more than 1,500")
    assert "fast-simplification" in err.fix


def test_millimetres_converted_with_a_warning(tmp_path, caplog):
    f = tmp_path / "cup.obj"
    cup_mm().export(f)
    with caplog.at_level(logging.WARNING):
        result = add(tmp_path, f, name="beaker")
    assert "read as millimetres" in caplog.text
    assert np.allclose(result.entry.extents, (0.06, 0.06, 0.09), atol=1e-3)
    assert result.entry.symmetry == "cylinder"  # open top: not the same upside down
    assert len(result.entry.collision_paths) > 1  # the opening is kept by several convex parts


def test_ambiguous_units_refused_and_units_flag_decides(tmp_path):
    f = tmp_path / "block.stl"
    trimesh.creation.box((12.0, 8.0, 20.0)).export(f)  # 25 units: 25 cm or 2.5 cm
    err = refused(tmp_path, f, "unit of .* is unclear")
    assert "--units" in err.fix
    assert np.allclose(add(tmp_path, f, units="mm").entry.extents, (0.012, 0.008, 0.02), atol=1e-4)


def test_size_that_fits_no_unit_is_refused(tmp_path):
    f = tmp_path / "speck.stl"
    trimesh.creation.box((0.0001, 0.0001, 0.0001)).export(f)
    refused(tmp_path, f, "no object a table-top arm grasps")


def test_small_hole_is_repaired(tmp_path):
    box = trimesh.creation.box((0.05, 0.04, 0.03))
    f = tmp_path / "holed.obj"
    trimesh.Trimesh(box.vertices, box.faces[1:], process=False).export(f)  # one triangle missing
    result = add(tmp_path, f)
    assert "repaired to a closed surface" in result.notes
    assert trimesh.load(result.entry.mesh_path).is_watertight
    assert result.entry.symmetry == "box" and result.decomposition == "hull"


def test_open_surface_accepted_with_its_hull_as_collision_model(tmp_path, caplog):
    tube = trimesh.creation.annulus(0.02, 0.03, 0.08)  # closed: then remove its top ring of faces
    top = tube.triangles_center[:, 2] > 0.0399
    f = tmp_path / "open.obj"
    trimesh.Trimesh(tube.vertices, tube.faces[~top]).export(f)
    with caplog.at_level(logging.WARNING):
        result = add(tmp_path, f)
    assert "not a closed surface" in caplog.text
    assert any("open surface" in n for n in result.notes)
    assert result.decomposition == "hull_open_surface" and len(result.entry.collision_paths) == 1
    assert trimesh.load(result.entry.collision_paths[0]).is_watertight
    assert result.entry.mass > 0


def test_textured_glb_gives_its_colours_and_the_entry_loads(tmp_path):
    box = trimesh.creation.box((0.06, 0.04, 0.03))
    # Texture: left half yellow, right half blue; the UVs put 3/4 of the faces on yellow.
    tex = Image.new("RGB", (32, 32), (240, 215, 30))
    tex.paste((30, 70, 215), (24, 0, 32, 32))
    uv = np.where(np.arange(len(box.vertices))[:, None] % 4 == 0, [[0.9, 0.5]], [[0.2, 0.5]])
    box.visual = trimesh.visual.TextureVisuals(uv=uv, image=tex)
    f = tmp_path / "duck.glb"
    box.export(f)
    result = add(tmp_path, f, name="duck", synonyms_en=("rubber duck",), synonyms_zh=("鸭子",), preview=True)
    lib = ObjectLibrary.from_folders(tmp_path / "lib")
    entry = lib.get("duck")
    assert entry.colours[0] == "yellow"
    assert entry.rgba[0] > 0.7 and entry.rgba[2] < 0.4
    assert entry.chinese_name == "鸭子" and "rubber duck" in entry.synonyms_en
    assert entry.collision_paths and all(p.is_file() for p in entry.collision_paths)
    assert entry.resting_poses and abs(sum(p for _, p in entry.resting_poses) - 1) < 0.5
    assert entry.symmetry == "box"
    assert Image.open(result.folder / "preview.png").size[0] > 600
    assert lib.mesh("duck").extents.max() == pytest.approx(0.06, abs=1e-3)


def test_symmetry_is_found_for_a_sphere_and_none_for_a_mug_shape(tmp_path):
    f = tmp_path / "ball.stl"
    trimesh.creation.icosphere(subdivisions=3, radius=0.035).export(f)
    assert add(tmp_path, f, name="ball").entry.symmetry == "sphere"
    mug = trimesh.util.concatenate([trimesh.creation.cylinder(0.04, 0.09, sections=48),
                                    trimesh.creation.box((0.03, 0.01, 0.05), trimesh.transformations.translation_matrix(
                                        [0.05, 0, 0]))])
    g = tmp_path / "mug.obj"
    mug.export(g)
    assert add(tmp_path, g, name="mugish").entry.symmetry == "none"


def test_existing_folders_are_never_overwritten(tmp_path):
    f = tmp_path / "cube.stl"
    trimesh.creation.box((0.04, 0.04, 0.04)).export(f)
    theirs = tmp_path / "lib" / "thing"
    theirs.mkdir(parents=True)
    (theirs / "notes.txt").write_text("mine")
    refused_err = pytest.raises(ObjectLibraryError, match="already exists")
    with refused_err:
        add(tmp_path, f, force=True)
    assert (theirs / "notes.txt").read_text() == "mine"
    (theirs / "notes.txt").unlink()
    theirs.rmdir()
    first = add(tmp_path, f)
    with pytest.raises(ObjectLibraryError, match="already exists"):
        add(tmp_path, f)  # without --force
    manifest = json.loads((first.folder / MANIFEST).read_text())
    assert manifest["written_by"] == "saygrasp objects add" and "object.yaml" in manifest["files"]
    assert add(tmp_path, f, force=True).folder == first.folder  # ours: replaced
    (first.folder / "my_photo.jpg").write_bytes(b"x")  # a file the user put there: no longer ours to replace
    with pytest.raises(ObjectLibraryError, match="saygrasp did not write it"):
        add(tmp_path, f, force=True)
    assert (first.folder / "my_photo.jpg").exists()


def _cli(*args, env_extra=None):
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src"), "OMP_NUM_THREADS": "1", **(env_extra or {})}
    return subprocess.run([sys.executable, "-m", "saygrasp", *args], capture_output=True, text=True, env=env,
                          timeout=600)


def test_cli_refusal_is_one_line_exit_2(tmp_path):
    done = _cli("objects", "add", str(tmp_path / "missing.glb"), "--name", "x", "--to", str(tmp_path))
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert "does not exist" in done.stderr and "fix:" in done.stderr.lower()


@pytest.mark.slow  # objects add + a whole simulated run (~1-2 min on 2 cores)
def test_added_mesh_is_picked_up_end_to_end(tmp_path):
    f = tmp_path / "beaker.obj"
    cup_mm().export(f)
    lib = tmp_path / "lib"
    done = _cli("objects", "add", str(f), "--name", "beaker", "--colour", "blue", "--to", str(lib))
    assert done.returncode == 0, done.stderr
    assert "read as millimetres" in done.stderr and (lib / "beaker" / "preview.png").is_file()
    scene = tmp_path / "scene.yaml"
    scene.write_text("objects:\n  - {name: beaker, position: [0.5, 0.05]}\n"
                     "  - {name: apple, colour: red, position: [0.5, -0.15]}\n")
    out = tmp_path / "run"
    done = _cli("run", "--scene", str(scene), "--library", str(lib), "--say", "pick up the beaker", "--out", str(out),
                env_extra={"MUJOCO_GL": "egl", "HF_HUB_OFFLINE": "1", "TRANSFORMERS_OFFLINE": "1"})
    assert done.returncode == 0, done.stderr[-3000:]
    result = json.loads((out / "result.json").read_text())
    assert result["status"] == "success", json.dumps(result)[:2000]
