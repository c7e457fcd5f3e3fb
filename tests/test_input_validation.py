"""Each reported bad input, and its class: NaN/inf numbers, arrays of the wrong rank, integers out of range, odd files.

Scene files and object.yaml (sim/scene.py, objects/schema.py, core/safe_yaml.py), frame folders
(core/frame_io.py) and the RGBDFrame constructor (core/camera.py). Every case is the project's own error with
a problem and a fix, never a traceback. docs/input_validation.md lists what is checked where.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from saygrasp.cli import main
from saygrasp.core.camera import CameraIntrinsics, RGBDFrame
from saygrasp.core.frame_io import read_frame, write_frame
from saygrasp.core.errors import ObjectLibraryError, PerceptionError, SaygraspError, SceneError
from saygrasp.objects.schema import load_object_yaml
from saygrasp.sim.scene_file import BUILTIN_SCENES_DIR, check_scene_file, load_scene, parse_scene

EXPLICIT = (BUILTIN_SCENES_DIR / "tabletop_explicit.yaml").read_text()
NAN_POSE = EXPLICIT.replace("position: [0.5, -0.15]", "position: [0.5, .nan]")


def _write(tmp_path: Path, text: str, name: str = "scene.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


# --------------------------------------------------------------------------- the reported cases, through the CLI


def test_scene_check_on_a_nan_pose_exits_2_naming_the_line_and_field(tmp_path: Path, capsys) -> None:
    path = _write(tmp_path, NAN_POSE.replace("yaw_deg: 90", "yaw_deg: .inf"))
    assert main(["scene", "check", str(path)]) == 2
    out = capsys.readouterr()
    text = out.out + out.err
    assert "Traceback" not in text
    assert f"{path}:6: objects.0.position.1: Input should be a finite number, got nan" in text
    assert f"{path}:7: objects.1.yaw_deg: Input should be a finite number, got inf" in text  # every problem
    assert "Fix: write a finite number" in text


def test_scene_render_on_a_nan_pose_exits_2_and_lists_every_problem(tmp_path: Path, capsys) -> None:
    path = _write(tmp_path, NAN_POSE.replace("yaw_deg: 90", "yaw_deg: .inf"))
    assert main(["scene", "render", str(path), "--out", str(tmp_path / "frame")]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and "objects.0.position.1" in err and "objects.1.yaw_deg" in err
    assert not (tmp_path / "frame" / "rgb.png").exists()


def test_run_frame_with_a_3_channel_depth_exits_2(tmp_path: Path, capsys) -> None:
    write_frame(_frame(), tmp_path / "frame", "cam")
    np.save(tmp_path / "frame" / "depth.npy", np.ones((H, W, 3), np.float32))
    code = main(["run", "--frame", str(tmp_path / "frame"), "--say", "pick up the mug", "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert code == 2, err
    assert "Traceback" not in err and "depth.npy has shape (48, 64, 3), expected (H, W)" in err


# --------------------------------------------------------------------------- scene files: every number


@pytest.mark.parametrize(
    "old, new, field, words",
    [
        ("position: [0.5, -0.15]", "position: [0.5, -0.15, .inf]", "objects.0.position.2", "finite"),
        ("position: [0.5, -0.15]", "position: [0.5, 1.0e+300]", "objects.0.position.1", "less than or equal to 100"),
        ("yaw_deg: 90", "yaw_deg: -.inf", "objects.1.yaw_deg", "finite"),
        ("yaw_deg: 90", "yaw_deg: '90'", "objects.1.yaw_deg", "valid number"),
        ("yaw_deg: 90", "yaw_deg: true", "objects.1.yaw_deg", "valid number"),
        ("yaw_deg: 90", "quat_wxyz: [.nan, 0, 0, 1]", "objects.1.quat_wxyz.0", "finite"),
        ("yaw_deg: 90", "quat_wxyz: [0, 0, 0, 0]", "objects.1.quat_wxyz", "not all zero"),
        ("colour: red", "colour: [.nan, 0, 0]", "objects.0.colour", "values in [0, 1]"),
        ("colour: red", "colour: [true, 0, 0]", "objects.0.colour", "colour name or a list"),
        ("look_at: [0.5, 0.0, 0.0]", "look_at: [0.5, .inf, 0.0]", "cameras.0.look_at.1", "finite"),
        ("position: [1.2, 0.0, 0.75]", "position: [1.2, 0.0, .nan]", "cameras.0.position.2", "finite"),
        ("{name: front,", "{fovy_deg: .nan, name: front,", "cameras.0.fovy_deg", "finite"),
        ("{name: front,", "{width: true, name: front,", "cameras.0.width", "valid integer"),
        ("{name: front,", "{width: 640.0, name: front,", "cameras.0.width", "valid integer"),
        ("{name: front,", "{height: 100000, name: front,", "cameras.0.height", "less than or equal to 4096"),
        ("robot: {name: panda}", "robot: {name: panda, position: [0, .nan, 0]}", "robot.position.1", "finite"),
        ("robot: {name: panda}", "robot: {name: panda, yaw_deg: .inf}", "robot.yaw_deg", "finite"),
        ("robot: {name: panda}", "robot: {name: panda}\ntable: {size: [.nan, 1]}", "table.size.0", "finite"),
        ("robot: {name: panda}", "robot: {name: panda}\ntable: {height: .inf}", "table.height", "finite"),
        ("robot: {name: panda}", "robot: {name: panda}\ntable: {thickness: -0.04}", "table.thickness", "greater than 0"),
        ("robot: {name: panda}", "robot: {name: panda}\nlights: [{diffuse: .nan}]", "lights.0.diffuse", "finite"),
        ("robot: {name: panda}", "robot: {name: panda}\nlights: [{direction: [0, 0, 0]}]", "lights.0.direction", "(0, 0, 0)"),
        ("robot: {name: panda}", "robot: {name: panda}\nlights: [{directional: 1}]", "lights.0.directional", "valid boolean"),
        ("robot: {name: panda}", "robot: {name: panda}\nplacement: {region: [.nan, 0, 1, 1]}", "placement.region.0", "finite"),
        ("robot: {name: panda}", "robot: {name: panda}\nplacement: {seed: -1}", "placement.seed", "greater than or equal to 0"),
        ("robot: {name: panda}", "robot: {name: panda}\nplacement: {seed: 4294967296}", "placement.seed", "less than or equal to 4294967295"),
        ("robot: {name: panda}", "robot: {name: panda}\nplacement: {seed: 1.5}", "placement.seed", "valid integer"),
        ("robot: {name: panda}", "robot: {name: panda}\nplacement: {seed: true}", "placement.seed", "valid integer"),
        ("robot: {name: panda}", "robot: {name: panda}\nplacement: {count: 0}", "placement.count", "greater than or equal to 1"),
        ("robot: {name: panda}", "robot: {name: panda}\nplacement: {count: 100000}", "placement.count", "less than or equal to 40"),
        ("{name: apple, colour: red", "{name: \"apple\\x00\", colour: red", "objects.0.name", "should match pattern"),
        ("{name: apple, colour: red", "{name: apple, instance: table, colour: red", "objects.0.instance", "taken by the world"),
        ("{name: apple, colour: red", "{name: apple, instance: a/b, colour: red", "objects.0.instance", "contains '/'"),
    ],
)
def test_every_scene_number_is_checked(tmp_path: Path, old: str, new: str, field: str, words: str) -> None:
    assert old in EXPLICIT
    path = _write(tmp_path, EXPLICIT.replace(old, new, 1))
    scene, issues = check_scene_file(path)
    assert scene is None and issues
    hit = [i for i in issues if i.field == field]
    assert hit, [str(i) for i in issues]
    assert words in hit[0].message and hit[0].fix and hit[0].line is not None
    with pytest.raises(SceneError):
        load_scene(path)


def test_a_huge_object_list_is_refused(tmp_path: Path) -> None:
    objects = "".join(f"  - {{name: apple, position: [0.5, {i * 1e-3}]}}\n" for i in range(101))
    with pytest.raises(SceneError, match="at most 100 items"):
        parse_scene(f"objects:\n{objects}")


# --------------------------------------------------------------------------- scene files: the file itself


@pytest.mark.parametrize(
    "text, words",
    [
        ("- robot: null\n", "must be a mapping"),
        ("just words\n", "must be a mapping"),
        ("robot: null\nrobot: {name: ur5e}\n", "key 'robot' appears twice in one mapping (first at line 1)"),
        ("objects:\n  - {name: apple, name: mug, position: [0.5, 0]}\n", "key 'name' appears twice"),
        ("a: &a [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
            f"{chr(98 + i)}: &{chr(98 + i)} [{', '.join([f'*{chr(97 + i)}'] * 10)}]\n" for i in range(6)), "expands to more than"),
        ("a: &a [*a]\n", "refers to itself"),
        ("x: " + "[" * 100 + "]" * 100 + "\n", "nested too deeply"),
        ("robot: !!python/object/apply:os.system [ls]\n", "could not determine a constructor"),
        ("robot: [\n", "malformed YAML"),
    ],
)
def test_odd_yaml_documents_are_scene_errors(text: str, words: str) -> None:
    with pytest.raises(SceneError, match=words.replace("(", r"\(").replace(")", r"\)")):
        parse_scene(text)


def test_duplicate_key_names_its_line(tmp_path: Path) -> None:
    path = _write(tmp_path, "robot: null\ncameras:\n  - {name: a, look_at: [0.5, 0, 0]}\nrobot: {name: panda}\n")
    _, issues = check_scene_file(path)
    assert issues[0].line == 4 and "appears twice" in issues[0].message


@pytest.mark.parametrize(
    "make, words",
    [
        (lambda p: p.mkdir(), "is a folder, not a scene file"),
        (lambda p: p.write_bytes(b"robot: null\n# \xff\xfe\n"), "is not UTF-8 text"),
        (lambda p: p.write_bytes(b"# " + b"x" * 1_100_000 + b"\n"), "larger than 1000 kB"),
        (lambda p: None, "does not exist"),
    ],
)
def test_scene_paths_that_are_not_readable_scene_files(tmp_path: Path, make, words: str, capsys) -> None:
    path = tmp_path / "scene.yaml"
    make(path)
    _, issues = check_scene_file(path)
    assert issues and words in issues[0].message
    assert main(["scene", "check", str(path)]) == 2
    assert "Traceback" not in capsys.readouterr().err


def test_an_unreadable_scene_file_is_a_scene_error(tmp_path: Path) -> None:
    import os

    path = _write(tmp_path, EXPLICIT)
    path.chmod(0)
    try:
        if os.access(path, os.R_OK):  # root reads anything
            pytest.skip("running as root")
        with pytest.raises(SceneError, match="cannot read"):
            load_scene(path)
    finally:
        path.chmod(0o644)


# --------------------------------------------------------------------------- object.yaml


@pytest.mark.parametrize(
    "extra, words",
    [
        ("mass: .nan\n", "finite number"),
        ("mass: true\n", "valid number"),
        ("mass: '0.2'\n", "valid number"),
        ("mass: 0.2\nmax_parts: 3.0\n", "valid integer"),
        ("mass: 0.2\nrgba: [.inf, 0, 0, 1]\n", "finite number"),
        ("mass: 0.2\nmass: 0.3\n", "appears twice"),
    ],
)
def test_object_yaml_numbers_are_checked(tmp_path: Path, extra: str, words: str) -> None:
    path = tmp_path / "object.yaml"
    path.write_text("name: thing\ncategory: thing\ncolours: [red]\nfriction: 0.8\n" + extra)
    with pytest.raises(ObjectLibraryError, match=words):
        load_object_yaml(path)


# --------------------------------------------------------------------------- frame folders

W, H = 64, 48


def _frame() -> RGBDFrame:
    rgb = np.random.default_rng(0).integers(0, 255, (H, W, 3), dtype=np.uint8)
    depth = np.full((H, W), 0.8, np.float32)
    T = np.eye(4)
    T[:3, 3] = [1.0, 0.0, 0.5]
    return RGBDFrame(rgb, depth, CameraIntrinsics.from_fovy(np.deg2rad(45), W, H), T)


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    write_frame(_frame(), tmp_path, "cam", robot="panda", joints=np.zeros(7))
    return tmp_path


@pytest.mark.parametrize(
    "array, words",
    [
        (np.ones((H, W, 3), np.float32), "has shape (48, 64, 3), expected (H, W)"),
        (np.float32(0.8), "has shape (), expected (H, W)"),
        (np.ones(W * H, np.float32), "has shape (3072,)"),
        (np.ones((1, H, W, 1), np.float32), "has shape (1, 48, 64, 1)"),
        (np.ones((H, W), np.complex64), "holds complex64 values"),
        (np.ones((H, W), bool), "holds bool values"),
        (np.full((H, W), "1", "U1"), "holds <U1 values"),
        (np.full((H, W), 800, np.uint16), "integer depth has unknown units"),
        (np.zeros((0, 0), np.float32), "is 0x0 but camera.json says 64x48"),
        (np.ones((H, W + 1), np.float32), "is 65x48 but camera.json says 64x48"),
        (np.full((H, W), np.nan, np.float32), "has no depth reading"),
        (np.full((H, W), np.inf, np.float32), "has no depth reading"),
        (np.full((H, W), -0.8, np.float32), "3072 of 3072 depth values are negative"),
    ],
)
def test_depth_npy_of_the_wrong_kind_is_refused(folder: Path, array: np.ndarray, words: str) -> None:
    np.save(folder / "depth.npy", array)
    with pytest.raises(PerceptionError, match=words.replace("(", r"\(").replace(")", r"\)")):
        read_frame(folder)


def test_object_and_pickled_depth_is_refused_without_unpickling(folder: Path) -> None:
    np.save(folder / "depth.npy", np.array([[object()]] * 2, dtype=object), allow_pickle=True)
    with pytest.raises(PerceptionError, match="not a readable array"):
        read_frame(folder)
    (folder / "depth.npy").write_bytes(b"")
    with pytest.raises(PerceptionError, match="not a readable array"):
        read_frame(folder)
    np.savez(folder / "depth.npz", depth=np.ones((H, W)))
    (folder / "depth.npz").rename(folder / "depth.npy")
    with pytest.raises(PerceptionError, match="npz archive"):
        read_frame(folder)


def test_depth_values_without_a_reading_become_nan(folder: Path) -> None:
    """NaN, 0, +-inf are no reading (REP 117); a few negative values too; (H, W, 1) and float64 are accepted."""
    depth = np.full((H, W, 1), 0.8)
    depth[0, 0], depth[0, 1], depth[0, 2], depth[0, 3], depth[0, 4] = np.nan, 0.0, np.inf, -np.inf, -0.01
    np.save(folder / "depth.npy", depth)
    frame, _ = read_frame(folder)
    assert frame.depth.shape == (H, W) and frame.depth.dtype == np.float32
    assert np.isnan(frame.depth[0, :5]).all() and np.all(frame.depth[1:] == np.float32(0.8))


@pytest.mark.parametrize(
    "mode, size, words",
    [
        ("L", (W, H), "is a L image (one channel, no colour)"),
        ("I;16", (W, H), "is a I;16 image"),
        ("RGB", (W + 1, H), "rgb.png is 65x48 but camera.json says 64x48"),
    ],
)
def test_rgb_png_without_colour_or_of_another_size_is_refused(folder: Path, mode: str, size, words: str) -> None:
    Image.new(mode, size).save(folder / "rgb.png")
    with pytest.raises(PerceptionError, match=words.replace("(", r"\(").replace(")", r"\)")):
        read_frame(folder)


@pytest.mark.parametrize("mode", ["RGBA", "P"])
def test_rgba_and_palette_pngs_are_read_as_rgb(folder: Path, mode: str) -> None:
    Image.new(mode, (W, H), color=3).save(folder / "rgb.png")
    frame, _ = read_frame(folder)
    assert frame.rgb.shape == (H, W, 3) and frame.rgb.dtype == np.uint8


def test_8_bit_depth_png_is_refused(folder: Path) -> None:
    (folder / "depth.npy").unlink()
    Image.new("L", (W, H), color=100).save(folder / "depth.png")
    with pytest.raises(PerceptionError, match="not 16-bit depth"):
        read_frame(folder)
    (folder / "depth.png").write_bytes(b"\x89PNG broken")
    with pytest.raises(PerceptionError, match="not a readable image"):
        read_frame(folder)


def _rot_x(deg: float) -> list[list[float]]:
    c, s = np.cos(np.deg2rad(deg)), np.sin(np.deg2rad(deg))
    return [[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]]


@pytest.mark.parametrize(
    "edit, words",
    [
        (lambda d: d["K"][0].__setitem__(0, float("nan")), "'K' has NaN, infinite or overflowing entries"),
        (lambda d: d["K"][0].__setitem__(0, 1e400), "'K' has NaN, infinite"),  # json writes Infinity
        (lambda d: d["K"][0].__setitem__(0, "500"), "'K' holds entries that are not numbers"),
        (lambda d: d["K"][0].__setitem__(0, True), "'K' holds entries that are not numbers"),
        (lambda d: d.update(K=[[500, 0, 32], [0, 500, 24]]), "'K' has shape (2, 3)"),
        (lambda d: d["K"][0].__setitem__(1, 5.0), "without skew"),
        (lambda d: d["K"][2].__setitem__(2, 2.0), "without skew"),
        (lambda d: d["K"][0].__setitem__(2, 64.0), "principal point"),
        (lambda d: d["K"][1].__setitem__(1, -1.0), "focal lengths"),
        (lambda d: d.update(T_world_cam=np.diag([1.0, 1.0, -1.0, 1.0]).tolist()), "not a rigid transform"),
        (lambda d: d.update(T_world_cam=[[*r[:3], r[3]] for r in _rot_x(30)[:3]] + [[0, 0, 1, 1]]), "not a rigid"),
        (lambda d: d.update(T_world_cam=[[0] * 4] * 4), "not a rigid transform"),
        (lambda d: d.update(T_world_base="identity"), "'T_world_base' has a str"),
        (lambda d: d.update(width=True), "'width' must be a whole number from 1 to 8192, got True"),
        (lambda d: d.update(width=64.0), "'width' must be a whole number"),
        (lambda d: d.update(height=-48), "'height' must be a whole number"),
        (lambda d: d.update(height=10**30), "'height' must be a whole number"),
        (lambda d: d.pop("height"), "'height' must be a whole number from 1 to 8192, got None"),
        (lambda d: d.update(depth_scale="0.001"), "depth_scale '0.001'"),
        (lambda d: d.update(depth_scale=float("inf")), "depth_scale inf"),
        (lambda d: d.update(joints=["a"] * 7), "'joints' holds entries that are not numbers"),
        (lambda d: d.update(joints=[[0.0] * 7]), "'joints' has shape (1, 7)"),
        (lambda d: d.update(robot=5), "'robot' must be text"),
    ],
)
def test_camera_json_values_are_checked(folder: Path, edit, words: str) -> None:
    info = json.loads((folder / "camera.json").read_text())
    edit(info)
    (folder / "camera.json").write_text(json.dumps(info))
    with pytest.raises(PerceptionError, match=words.replace("(", r"\(").replace(")", r"\)")):
        read_frame(folder)


def test_a_rounded_rotation_is_accepted_and_made_orthonormal(folder: Path) -> None:
    info = json.loads((folder / "camera.json").read_text())
    info["T_world_cam"] = np.round(np.array(_rot_x(33)), 4).tolist()
    (folder / "camera.json").write_text(json.dumps(info))
    frame, _ = read_frame(folder)
    R = frame.T_world_cam[:3, :3]
    assert np.allclose(R.T @ R, np.eye(3), atol=1e-12) and np.allclose(R, np.array(_rot_x(33))[:3, :3], atol=1e-3)


@pytest.mark.parametrize(
    "text, words",
    [("[1, 2]", "is not a JSON object"), ("{", "not valid JSON"), ("[" * 100_000, "not valid JSON"), ("", "not valid JSON")],
)
def test_camera_json_that_is_not_an_object(folder: Path, text: str, words: str) -> None:
    (folder / "camera.json").write_text(text)
    with pytest.raises(PerceptionError, match=words):
        read_frame(folder)


def test_frame_paths_of_the_wrong_kind(folder: Path) -> None:
    with pytest.raises(PerceptionError, match="is a file, not a folder"):
        read_frame(folder / "rgb.png")
    (folder / "camera.json").unlink()
    (folder / "camera.json").mkdir()
    with pytest.raises(PerceptionError, match="is a folder"):
        read_frame(folder)


# --------------------------------------------------------------------------- the RGBDFrame constructor


@pytest.mark.parametrize(
    "change, words",
    [
        (dict(depth=np.ones((H, W, 3), np.float32)), "depth image is float32 of shape (48, 64, 3)"),
        (dict(depth=np.ones((H, W), np.uint16)), "depth image is uint16"),
        (dict(rgb=np.ones((H, W, 3), np.float32)), "RGB image is float32"),
        (dict(rgb=np.ones((H, W), np.uint8)), "RGB image is uint8 of shape (48, 64)"),
        (dict(T_world_cam=np.full((4, 4), np.nan)), "T_world_cam has NaN"),
        (dict(T_world_cam=np.eye(3)), "not a 4x4 matrix"),
        (dict(intrinsics=CameraIntrinsics(np.inf, 50.0, 31.5, 23.5, W, H)), "intrinsics K are nonsensical"),
    ],
)
def test_the_frame_constructor_refuses_unusable_arrays(change: dict, words: str) -> None:
    from dataclasses import replace

    with pytest.raises(PerceptionError, match=words.replace("(", r"\(").replace(")", r"\)")):
        replace(_frame(), **change)


def test_every_error_here_is_a_saygrasp_error() -> None:
    assert issubclass(PerceptionError, SaygraspError) and issubclass(SceneError, SaygraspError)
