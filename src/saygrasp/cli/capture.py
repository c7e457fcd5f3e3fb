"""``saygrasp capture --out DIR --calibration FILE``: one frame from a real camera into a frame folder."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from saygrasp.app.frame_run import connect_arm
from saygrasp.app.outputs import OutputFolder
from saygrasp.cli import argtypes as cli_types
from saygrasp.cli.commands import help_of
from saygrasp.core.errors import SaygraspError
from saygrasp.core.frame_io import check_rigid, matrix_field, write_frame
from saygrasp.sensors.realsense import capture_realsense


def register(subparsers: argparse._SubParsersAction) -> None:
    cap = subparsers.add_parser("capture", help=help_of("capture"))
    cap.add_argument("--out", type=Path, required=True, help="frame folder to write (docs/frame_format.md)")
    cap.add_argument("--calibration", type=Path, required=True,
                     help="JSON with T_world_cam (4x4, your hand-eye calibration) and optionally T_world_base")
    cap.add_argument("--serial", help="camera serial number (default: the first camera found)")
    cap.add_argument("--width", type=cli_types.bounded_int(16, 4096), default=640)
    cap.add_argument("--height", type=cli_types.bounded_int(16, 4096), default=480)
    cap.add_argument("--robot", choices=("panda", "ur5e"), help="record this arm's joints (needs --host)")
    cap.add_argument("--host", help="the arm's address, to record its joint angles with the frame")
    cap.set_defaults(func=_capture)


def _calibration(path: Path) -> tuple[np.ndarray, np.ndarray]:
    try:
        info = json.loads(path.read_text())
    except FileNotFoundError:
        raise SaygraspError(f"no calibration file {path}", "write a JSON file with T_world_cam (4x4)") from None
    except json.JSONDecodeError as err:
        raise SaygraspError(f"{path} is not valid JSON ({err})", "fix the file") from None
    T_world_cam = matrix_field(info, "T_world_cam", (4, 4), path)
    check_rigid(T_world_cam, "T_world_cam", path)
    T_world_base = matrix_field(info, "T_world_base", (4, 4), path) if "T_world_base" in info else np.eye(4)
    check_rigid(T_world_base, "T_world_base", path)
    return T_world_cam, T_world_base


def _capture(args: argparse.Namespace) -> int:
    if (args.robot is None) != (args.host is None):
        raise SaygraspError("--robot and --host go together", "give both to record the arm's joints, or neither")
    T_world_cam, T_world_base = _calibration(args.calibration)
    joints = None
    if args.host:
        joints = connect_arm(args.robot, args.host).joint_positions()
    frame = capture_realsense(T_world_cam, args.width, args.height, serial=args.serial)
    out = OutputFolder.open(args.out, "frame")  # after the capture: a missing camera leaves nothing behind
    if out.redirected:
        print(f"note: {out.note()}", file=sys.stderr)
    out.clear_previous()
    for p in write_frame(frame, out.claim_all(), "realsense", robot=args.robot, joints=joints, T_world_base=T_world_base):
        print(p)
    return 0
