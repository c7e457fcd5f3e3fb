"""The built-in object library: names, sizes, masses, model frame, convex parts."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import trimesh

from saygrasp.core.errors import ObjectLibraryError
from saygrasp.objects.library import BUILTIN_DIR, ObjectLibrary

CONTRACT_NAMES = {
    "apple", "banana", "orange", "lemon", "mug", "cup", "bowl", "plate", "bottle", "can", "marker", "pen",
    "cereal_box", "toy_block", "sponge", "ball", "book", "phone", "remote", "spoon", "scissors", "toy_figure",
    "soda_bottle", "wide_box", "cup_large", "ball_large", "toy_block_large",
}
CONTRACT_ZH = {
    "apple": "苹果", "banana": "香蕉", "orange": "橙子", "lemon": "柠檬", "mug": "马克杯", "cup": "杯子",
    "bowl": "碗", "plate": "盘子", "bottle": "瓶子", "can": "易拉罐", "marker": "白板笔", "pen": "笔",
    "cereal_box": "麦片盒", "toy_block": "积木", "sponge": "海绵", "ball": "球", "book": "书", "phone": "手机",
    "remote": "遥控器", "spoon": "勺子", "scissors": "剪刀", "toy_figure": "玩偶", "soda_bottle": "汽水瓶",
    "wide_box": "大盒子",
}


@pytest.fixture(scope="module")
def lib() -> ObjectLibrary:
    return ObjectLibrary.builtin()


def test_all_contract_names_with_mandarin(lib):
    assert set(lib.names()) == CONTRACT_NAMES
    assert len(lib) == 27
    for name, zh in CONTRACT_ZH.items():
        assert zh in lib.get(name).synonyms_zh, name
    for entry in lib:
        assert entry.synonyms_en and entry.synonyms_zh and entry.colours
        assert entry.chinese_name == entry.synonyms_zh[0]


def test_size_variants_share_category_and_names(lib):
    for variant, base in (("cup_large", "cup"), ("ball_large", "ball"), ("toy_block_large", "toy_block")):
        v, b = lib.get(variant), lib.get(base)
        assert v.variant_of == base and v.category == b.category and v.synonyms_en == b.synonyms_en
        assert np.prod(v.extents) > 1.2 * np.prod(b.extents)


@pytest.mark.parametrize(
    "name, size_mm, mass_kg",
    [
        ("apple", (75, 75, 68), 0.18),
        ("can", (66, 66, 122), 0.35),
        ("marker", (120, 20, 20), None),
        ("cereal_box", (190, 70, 270), None),
        ("toy_block", (50, 50, 50), None),
        ("ball", (65, 65, 65), None),
        ("wide_box", (110, 100, 95), None),
    ],
)
def test_realistic_dimensions(lib, name, size_mm, mass_kg):
    entry = lib.get(name)
    assert np.allclose(np.asarray(entry.extents) * 1000, size_mm, atol=2.0), entry.extents
    if mass_kg is not None:
        assert entry.mass == pytest.approx(mass_kg)


def test_wide_box_is_wider_than_both_grippers(lib):
    assert min(lib.get("wide_box").extents) > 0.085


def test_meshes_are_in_the_model_frame(lib):
    for entry in lib:
        mesh = lib.mesh(entry.name)
        v = mesh.vertices
        assert v[:, 2].min() == pytest.approx(0.0, abs=1e-4), entry.name
        foot = v[v[:, 2] < 0.002, :2]
        centre = 0.5 * (foot.min(axis=0) + foot.max(axis=0))
        assert np.abs(centre).max() < 1e-3, (entry.name, centre)
        assert 40 <= len(mesh.faces) <= 3500, (entry.name, len(mesh.faces))


def test_mesh_returns_a_copy(lib):
    m = lib.mesh("apple")
    m.apply_translation([1, 0, 0])
    assert lib.mesh("apple").bounds[0, 0] < 0


def test_collision_parts_convex_few_and_hollow(lib):
    def inside(parts, p):
        return any(np.all(np.einsum("ij,ij->i", h.face_normals, p - h.triangles[:, 0]) <= 0) for h in parts)

    for entry in lib:
        parts = lib.collision_meshes(entry.name)
        assert 1 <= len(parts) <= 12, entry.name
        for part in parts:
            # Convex: closed, and its volume is its hull's (OBJ rounding to 10 um aside).
            assert part.is_watertight, entry.name
            assert part.volume == pytest.approx(part.convex_hull.volume, rel=2e-3), entry.name
    # Containers keep their openings: points in the cavity are in no part.
    for name, point in (("bowl", (0, 0, 0.035)), ("mug", (0, 0, 0.05)), ("cup", (0, 0, 0.06)),
                        ("cup_large", (0, 0, 0.07)), ("plate", (0, 0, 0.015))):
        assert not inside(lib.collision_meshes(name), np.array(point)), name
    # ... and solid objects are solid.
    assert inside(lib.collision_meshes("apple"), np.array([0, 0, 0.03]))
    # The mug handle's hole stays open (the handle is 3 parts, not filled in).
    assert not inside(lib.collision_meshes("mug"), np.array([0.05, 0, 0.05]))


def test_concave_objects_have_several_parts(lib):
    for name in ("mug", "bowl", "plate", "banana", "spoon", "scissors", "toy_figure", "cup"):
        assert len(lib.get(name).collision_paths) >= 3, name


def test_builtin_files_are_small():
    total = sum(p.stat().st_size for p in Path(BUILTIN_DIR).rglob("*") if p.is_file())
    assert total < 4e6, total


def test_get_suggests_close_names(lib):
    with pytest.raises(ObjectLibraryError) as err:
        lib.get("appel")
    assert "apple" in err.value.fix
    with pytest.raises(ObjectLibraryError) as err:
        lib.get("coffe mug")
    assert "mug" in err.value.fix
    assert lib.get("Toy Block").name == "toy_block"
    assert "apple" in lib and "pear" not in lib and 3 not in lib


def test_builtin_meshes_load_with_trimesh(lib):
    for entry in lib:
        assert trimesh.load(str(entry.mesh_path), force="mesh").is_watertight, entry.name


def test_lookup_by_synonym(lib):
    assert [e.name for e in lib.lookup("苹果")] == ["apple"]
    assert {e.name for e in lib.lookup("Cup")} == {"cup", "cup_large"}
    assert {e.name for e in lib.lookup("杯子")} == {"cup", "cup_large", "mug"}
    assert [e.name for e in lib.lookup("whiteboard marker")] == ["marker"]
    assert lib.lookup("toy block")[0].name == "toy_block"
    assert lib.lookup("pear") == []
