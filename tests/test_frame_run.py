"""Frame folders (core/frame_io.py) and ``saygrasp run --frame``: the path a real camera's images take."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from saygrasp.core.camera import CameraIntrinsics, RGBDFrame
from saygrasp.core.frame_io import FrameInfo, read_frame, write_frame
from saygrasp.core.errors import SaygraspError
from saygrasp.app.frame_run import robot_model, start_joints

DEMO_SCENE = Path(__file__).resolve().parents[1] / "src/saygrasp/assets/demo_scene.yaml"


def _frame(width: int = 64, height: int = 48) -> RGBDFrame:
    rng = np.random.default_rng(0)
    rgb = rng.integers(0, 255, (height, width, 3), dtype=np.uint8)
    depth = np.full((height, width), 0.8, np.float32)
    depth[0, 0] = np.nan
    T = np.eye(4)
    T[:3, 3] = [1.0, 0.0, 0.5]
    return RGBDFrame(rgb, depth, CameraIntrinsics.from_fovy(np.deg2rad(45), width, height), T)


def test_a_written_frame_reads_back_identically(tmp_path: Path) -> None:
    frame = _frame()
    write_frame(frame, tmp_path, "front", 45.0, robot="panda", joints=np.arange(7) * 0.1)
    back, info = read_frame(tmp_path)
    assert np.array_equal(back.rgb, frame.rgb)
    assert np.allclose(back.depth, frame.depth, equal_nan=True)
    assert np.allclose(back.K, frame.K) and np.allclose(back.T_world_cam, frame.T_world_cam)
    assert info.robot == "panda" and np.allclose(info.joints, np.arange(7) * 0.1)


def test_16_bit_depth_png_is_scaled_and_zero_means_no_reading(tmp_path: Path) -> None:
    frame = _frame()
    write_frame(frame, tmp_path, "cam")
    (tmp_path / "depth.npy").unlink()
    mm = np.full((48, 64), 750, np.uint16)
    mm[5, 5] = 0
    Image.fromarray(mm).save(tmp_path / "depth.png")
    info = json.loads((tmp_path / "camera.json").read_text())
    info["depth_scale"] = 0.001
    (tmp_path / "camera.json").write_text(json.dumps(info))
    back, _ = read_frame(tmp_path)
    assert back.depth[0, 1] == pytest.approx(0.75)
    assert np.isnan(back.depth[5, 5])


@pytest.mark.parametrize(
    "edit, words",
    [
        (lambda d: d.pop("K"), "no 'K'"),
        (lambda d: d.update(K=[[0, 0, 32], [0, 500, 24], [0, 0, 1]]), "focal lengths"),
        (lambda d: d.update(width=640), "but camera.json says 640x48"),
        (lambda d: d["T_world_cam"][0].__setitem__(0, 2.0), "not a rigid transform"),
        (lambda d: d.update(depth_scale=-1), "depth_scale"),
    ],
)
def test_bad_camera_json_names_the_problem(tmp_path: Path, edit, words: str) -> None:
    write_frame(_frame(), tmp_path, "cam")
    info = json.loads((tmp_path / "camera.json").read_text())
    edit(info)
    (tmp_path / "camera.json").write_text(json.dumps(info))
    with pytest.raises(SaygraspError, match=words.replace("(", r"\(")):
        read_frame(tmp_path)


def test_missing_or_corrupt_files_name_the_file(tmp_path: Path) -> None:
    with pytest.raises(SaygraspError, match="does not exist"):
        read_frame(tmp_path / "nope")
    write_frame(_frame(), tmp_path, "cam")
    (tmp_path / "rgb.png").write_bytes(b"not a png")
    with pytest.raises(SaygraspError, match="rgb.png is not a readable image"):
        read_frame(tmp_path)
    (tmp_path / "camera.json").write_text("{")
    with pytest.raises(SaygraspError, match="not valid JSON"):
        read_frame(tmp_path)


class _ArmAt:
    """The one thing the joint check reads from a real driver."""

    def __init__(self, q: np.ndarray) -> None:
        self.q = q

    def joint_positions(self) -> np.ndarray:
        return self.q


def test_the_arm_must_be_where_the_frame_says_it_was() -> None:
    model = robot_model("panda", np.eye(4))
    recorded = FrameInfo("cam", "panda", model.home_qpos.copy(), np.eye(4))
    assert np.allclose(start_joints(model, recorded, _ArmAt(model.home_qpos + 0.005)), model.home_qpos + 0.005)
    with pytest.raises(SaygraspError, match="the arm has moved 5.7 deg"):
        start_joints(model, recorded, _ArmAt(model.home_qpos + 0.1))
    with pytest.raises(SaygraspError, match="has 6 joints but the"):
        start_joints(model, FrameInfo("cam", "panda", np.zeros(6), np.eye(4)), None)


@pytest.mark.slow  # renders, perceives and plans end to end
def test_dry_run_on_a_rendered_frame_plans_and_logs_the_commands(tmp_path: Path) -> None:
    """scene render -> run --frame: a plan for the left red apple, nothing executed, the commands on disk."""
    env = {"OMP_NUM_THREADS": "1", "PATH": str(Path(sys.executable).parent) + ":/usr/bin:/bin"}
    cli = [sys.executable, "-m", "saygrasp"]
    subprocess.run([*cli, "scene", "render", str(DEMO_SCENE), "--out", str(tmp_path / "frame")],
                   check=True, capture_output=True, env=env)
    run = subprocess.run([*cli, "run", "--frame", str(tmp_path / "frame"), "--say",
                          "pick up the red apple left of the mug", "--out", str(tmp_path / "out")],
                         capture_output=True, text=True, env=env)
    assert run.returncode == 0, run.stdout + run.stderr
    result = json.loads((tmp_path / "out/result.json").read_text())
    assert result["status"] == "planned" and result["driver"] == "dry-run"
    # The demo scene's left red apple (speaker's left = world -y) stands at y = -0.15.
    assert result["target"]["object"] == "apple" and result["pose"]["box_center"][1] < -0.1
    commands = json.loads((tmp_path / "out/commands.json").read_text())
    names = [c["command"] for c in commands]
    # the fingers open first, or start opening as the transit begins where the plan checked that clear
    assert names[0] in ("open_gripper", "start_opening") and "close_gripper" in names and names[-1] == "move_joints"
    # The plan starts where the frame recorded the arm.
    recorded = json.loads((tmp_path / "frame/camera.json").read_text())["joints"]
    assert commands[1]["start"] == pytest.approx(recorded, abs=1e-4)
    bad = subprocess.run([*cli, "run", "--scene", str(DEMO_SCENE), "--say", "pick up the mug", "--host", "1.2.3.4"],
                         capture_output=True, text=True, env=env)
    assert bad.returncode == 2 and "--host only works with --frame" in bad.stdout + bad.stderr
    assert "Traceback" not in bad.stdout + bad.stderr
