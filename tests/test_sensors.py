"""``saygrasp capture``: the RealSense adapter's real library, on a machine with no camera attached."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from saygrasp.cli import main


def _calibration(tmp_path: Path, T: np.ndarray) -> Path:
    path = tmp_path / "calibration.json"
    path.write_text(json.dumps({"T_world_cam": T.tolist()}))
    return path


@pytest.mark.slow  # librealsense waits for a camera before it gives up (~10 s)
def test_no_camera_attached_is_one_clear_line_and_writes_nothing(tmp_path: Path, capsys) -> None:
    pytest.importorskip("pyrealsense2")  # installed with the dev extra
    out = tmp_path / "frame"
    assert main(["capture", "--out", str(out), "--calibration", str(_calibration(tmp_path, np.eye(4)))]) == 2
    err = capsys.readouterr().err
    assert "cannot start the RealSense camera" in err and "Fix:" in err
    assert not out.exists()


def test_bad_calibration_and_flags_are_refused_before_touching_the_camera(tmp_path: Path, capsys) -> None:
    skewed = np.eye(4)
    skewed[0, 1] = 0.5
    assert main(["capture", "--out", str(tmp_path / "f"), "--calibration", str(_calibration(tmp_path, skewed))]) == 2
    assert "not a rigid transform" in capsys.readouterr().err
    assert main(["capture", "--out", str(tmp_path / "f"), "--calibration", str(tmp_path / "none.json")]) == 2
    assert "no calibration file" in capsys.readouterr().err
    good = _calibration(tmp_path, np.eye(4))
    assert main(["capture", "--out", str(tmp_path / "f"), "--calibration", str(good), "--robot", "panda"]) == 2
    assert "--robot and --host go together" in capsys.readouterr().err
