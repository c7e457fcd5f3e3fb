"""`saygrasp scene check` / `saygrasp scene render`, and the headless GL backend choice."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from saygrasp.cli import main
from saygrasp.sim.gl import probe_backend

SCENES = Path(__file__).resolve().parents[1] / "src" / "saygrasp" / "sim" / "scenes"


def _write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "scene.yaml"
    p.write_text(textwrap.dedent(text).lstrip("\n"))
    return p


def test_check_ok(tmp_path, capsys):
    p = _write(tmp_path, """
    robot: null
    objects:
      - {name: apple, colour: red, position: [0.5, 0.0]}
      - {name: can, colour: blue}
    placement: {layout: packed, seed: 0}
    """)
    assert main(["scene", "check", str(p)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("ok: 2 objects, no robot")


def test_check_errors_exit_2_with_lines(tmp_path, capsys):
    p = _write(tmp_path, """
    robot: {name: panda}
    objects:
      - {name: aple, position: [0.5, 0.0]}
      - {name: can, position: [0.5, 0.02]}
    """)
    assert main(["scene", "check", str(p)]) == 2
    err = capsys.readouterr().err
    assert f"{p}:3: objects.0.name: unknown object name 'aple'" in err
    assert "'apple'" in err
    assert "Traceback" not in err
    # Structure is checked first: a wrong field stops before the library checks.
    p.write_text(p.read_text().replace("position: [0.5, 0.02]", "position: [0.5, 0.02], size: 3"))
    assert main(["scene", "check", str(p)]) == 2
    assert f"{p}:4: objects.1.size: unknown field 'size'" in capsys.readouterr().err


def test_check_missing_file(tmp_path, capsys):
    assert main(["scene", "check", str(tmp_path / "nope.yaml")]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_render_writes_files(tmp_path, capsys):
    p = _write(tmp_path, """
    robot: null
    cameras:
      - {name: front, position: [1.2, 0, 0.75], look_at: [0.5, 0, 0], width: 320, height: 240}
    objects:
      - {name: toy_block_large, colour: red, position: [0.5, 0.0]}
    """)
    out = tmp_path / "out"
    assert main(["scene", "render", str(p), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    for name in ("rgb.png", "depth.npy", "depth_preview.png", "camera.json"):
        assert (out / name).is_file() and str(out / name) in printed
    rgb = np.asarray(Image.open(out / "rgb.png"))
    depth = np.load(out / "depth.npy")
    cam = json.loads((out / "camera.json").read_text())
    assert rgb.shape == (240, 320, 3) and depth.shape == (240, 320) and depth.dtype == np.float32
    assert np.asarray(Image.open(out / "depth_preview.png")).shape == (240, 320, 3)
    assert (cam["width"], cam["height"]) == (320, 240)
    K, T = np.array(cam["K"]), np.array(cam["T_world_cam"])
    # The block's top centre projects into the image near where the red block is drawn.
    top = np.array([0.5, 0.0, 0.07])
    pc = np.linalg.inv(T) @ np.append(top, 1.0)
    u, v = (K @ pc[:3])[:2] / pc[2]
    r, g, b = rgb[int(round(v)), int(round(u))].astype(int)
    assert r > 100 and r > 2 * g and r > 2 * b


def test_render_bad_camera_name(tmp_path, capsys):
    p = _write(tmp_path, "robot: null\n")
    assert main(["scene", "render", str(p), "--out", str(tmp_path / "o"), "--camera", "top"]) == 2
    assert "no camera named 'top'" in capsys.readouterr().err


@pytest.mark.parametrize("scene", sorted(p.name for p in SCENES.glob("*.yaml")))
def test_builtin_scenes_check(scene, capsys):
    assert main(["scene", "check", str(SCENES / scene)]) == 0, capsys.readouterr().err


def test_egl_probe_and_osmesa_fallback_render():
    assert probe_backend("egl") or probe_backend("osmesa")
    # The fallback must really render, not just import: a tiny world under OSMesa in a fresh process.
    code = (
        "from saygrasp.sim.scene_file import parse_scene\n"
        "from saygrasp.sim.world import World\n"
        "from saygrasp.sim.build import build_spec\n"
        "s = parse_scene('robot: null\\ncameras: [{name: c, position: [1.2, 0, 0.75], look_at: [0.5, 0, 0], width: 64, height: 48}]')\n"
        "spec, _ = build_spec(s, [], None)\n"
        "f = World(spec, s, None, []).render_rgbd()\n"
        "import numpy as np; assert np.isfinite(f.depth).all() and f.rgb.std() > 1\n"
        "import os; print(os.environ['MUJOCO_GL'])\n"
    )
    env = dict(os.environ, MUJOCO_GL="osmesa", PYOPENGL_PLATFORM="osmesa")
    res = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr[-2000:]
    assert res.stdout.strip() == "osmesa"


def test_backend_chosen_automatically_when_unset():
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM")}
    code = "import saygrasp.sim, os; print(os.environ['MUJOCO_GL'])"
    res = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0 and res.stdout.strip() in ("egl", "osmesa")


@pytest.mark.slow  # a subprocess that renders; the unset case above stays fast
def test_backend_chosen_even_when_mujoco_was_imported_first():
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM")}
    code = (
        "import mujoco\n"  # e.g. through the object library's physics module
        "from saygrasp.sim.scene_file import parse_scene\n"
        "from saygrasp.sim.world import World\n"
        "from saygrasp.sim.build import build_spec\n"
        "s = parse_scene('robot: null\\ncameras: [{name: c, position: [1.2, 0, 0.75], look_at: [0.5, 0, 0], width: 64, height: 48}]')\n"
        "spec, _ = build_spec(s, [], None)\n"
        "f = World(spec, s, None, []).render_rgbd()\n"
        "assert f.rgb.std() > 1\n"
    )
    res = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr[-2000:]


def test_builtin_scene_by_name(tmp_path, capsys):
    assert main(["scene", "list"]) == 0
    assert "tabletop_packed" in capsys.readouterr().out
    assert main(["scene", "check", "tabletop_explicit"]) == 0
    assert capsys.readouterr().out.startswith("ok: 4 objects, robot panda")
