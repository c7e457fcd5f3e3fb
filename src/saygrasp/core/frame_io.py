"""The frame folder: one RGB-D view on disk, as ``saygrasp scene render`` writes it and ``saygrasp run --frame`` reads it.

A frame folder holds

- ``rgb.png``: the colour image (8-bit RGB);
- ``depth.npy`` (float metres along the optical axis, NaN or 0 = no reading), or
  ``depth.png`` as 16-bit integers times ``depth_scale`` metres (what RealSense and
  most RGB-D drivers save; 0 = no reading);
- ``camera.json``: ``K`` (3x3), ``width``, ``height``, ``T_world_cam`` (4x4, OpenCV
  camera axes, world z up) and optionally ``depth_scale`` (default 0.001),
  ``T_world_base`` (where the arm is mounted, default identity), ``robot`` and
  ``joints`` (the arm's joint angles when the frame was taken, so its own pixels
  can be masked).

Every check names the file and the fix: a wrong frame would otherwise turn into a
confident grasp at the wrong place.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.camera import CameraIntrinsics, RGBDFrame
from saygrasp.core.io import atomic_write_bytes
from saygrasp.errors import SaygraspError

DEPTH_FILE_NOTE = "metres along the optical axis, NaN where nothing was hit (depth.npy, float32)"


@dataclass(frozen=True)
class FrameInfo:
    """What ``camera.json`` says besides the camera itself."""

    camera: str
    robot: str | None
    joints: NDArray[np.float64] | None
    T_world_base: NDArray[np.float64]


def matrix_field(info: dict, key: str, shape: tuple[int, int], path: Path) -> NDArray[np.float64]:
    try:
        value = np.asarray(info[key], dtype=float)
    except KeyError:
        raise SaygraspError(f"{path}: no '{key}'", f"add '{key}' as a {shape[0]}x{shape[1]} list of rows") from None
    except (TypeError, ValueError):
        raise SaygraspError(f"{path}: '{key}' is not a matrix of numbers",
                            f"write '{key}' as a {shape[0]}x{shape[1]} list of rows") from None
    if value.shape != shape or not np.isfinite(value).all():
        raise SaygraspError(f"{path}: '{key}' has shape {value.shape} or non-finite entries",
                            f"write '{key}' as a finite {shape[0]}x{shape[1]} list of rows")
    return value


def check_rigid(T: NDArray[np.float64], key: str, path: Path) -> None:
    R = T[:3, :3]
    if not np.allclose(R @ R.T, np.eye(3), atol=1e-3) or np.linalg.det(R) < 0 or not np.allclose(T[3], [0, 0, 0, 1]):
        raise SaygraspError(f"{path}: '{key}' is not a rigid transform (rotation not orthonormal or last row not 0 0 0 1)",
                            f"give '{key}' as a 4x4 homogeneous transform with a proper rotation")


def read_camera_json(path: Path) -> tuple[CameraIntrinsics, NDArray[np.float64], float, FrameInfo]:
    try:
        info = json.loads(path.read_text())
    except FileNotFoundError:
        raise SaygraspError(f"no {path}", "a frame folder needs camera.json with K, width, height and T_world_cam") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise SaygraspError(f"{path} is not valid JSON ({err})", "fix the file (saygrasp scene render writes an example)") from None
    if not isinstance(info, dict):
        raise SaygraspError(f"{path} is not a JSON object", "write camera.json as {\"K\": ..., \"T_world_cam\": ...}")
    K = matrix_field(info, "K", (3, 3), path)
    T_world_cam = matrix_field(info, "T_world_cam", (4, 4), path)
    check_rigid(T_world_cam, "T_world_cam", path)
    T_world_base = matrix_field(info, "T_world_base", (4, 4), path) if "T_world_base" in info else np.eye(4)
    check_rigid(T_world_base, "T_world_base", path)
    try:
        width, height = int(info["width"]), int(info["height"])
    except (KeyError, TypeError, ValueError):
        raise SaygraspError(f"{path}: 'width' and 'height' must be integers", "add the image size in pixels") from None
    if K[0, 0] <= 0 or K[1, 1] <= 0 or not (0 < K[0, 2] < width and 0 < K[1, 2] < height):
        raise SaygraspError(f"{path}: K has focal lengths {K[0, 0]:g}, {K[1, 1]:g} and principal point "
                            f"({K[0, 2]:g}, {K[1, 2]:g}) for a {width}x{height} image",
                            "give K in pixels: positive fx, fy and the principal point inside the image")
    scale = float(info.get("depth_scale", 0.001))
    if not np.isfinite(scale) or scale <= 0:
        raise SaygraspError(f"{path}: depth_scale {scale} must be a positive number of metres per unit",
                            "use 0.001 for depth PNGs in millimetres")
    joints = np.asarray(info["joints"], dtype=float) if info.get("joints") is not None else None
    frame_info = FrameInfo(camera=str(info.get("camera", "camera")), robot=info.get("robot"), joints=joints,
                           T_world_base=T_world_base)
    return CameraIntrinsics.from_K(K, width, height), T_world_cam, scale, frame_info


def read_frame(folder: str | Path) -> tuple[RGBDFrame, FrameInfo]:
    """Load a frame folder (see the module docstring); every problem is a ``SaygraspError``."""
    from PIL import Image, UnidentifiedImageError

    folder = Path(folder)
    if not folder.is_dir():
        raise SaygraspError(f"frame folder {folder} does not exist",
                            "give a folder with rgb.png, depth.npy (or depth.png) and camera.json")
    intrinsics, T_world_cam, scale, info = read_camera_json(folder / "camera.json")
    try:
        rgb = np.asarray(Image.open(folder / "rgb.png").convert("RGB"))
    except FileNotFoundError:
        raise SaygraspError(f"no {folder / 'rgb.png'}", "save the colour image as rgb.png") from None
    except (UnidentifiedImageError, OSError) as err:
        raise SaygraspError(f"{folder / 'rgb.png'} is not a readable image ({err})", "save it as an 8-bit RGB PNG") from None
    if (folder / "depth.npy").exists():
        try:
            depth = np.load(folder / "depth.npy", allow_pickle=False).astype(np.float32)
        except (ValueError, OSError) as err:
            raise SaygraspError(f"{folder / 'depth.npy'} is not a readable array ({err})",
                                "save depth with numpy.save as float32 metres") from None
    elif (folder / "depth.png").exists():
        raw = np.asarray(Image.open(folder / "depth.png"))
        if raw.ndim != 2 or raw.dtype.kind not in "ui" or raw.dtype.itemsize < 2:
            raise SaygraspError(f"{folder / 'depth.png'} is a {raw.dtype} image of shape {raw.shape}, not 16-bit depth",
                                "save depth as a single-channel 16-bit PNG (or as depth.npy in metres)")
        depth = raw.astype(np.float32) * np.float32(scale)
    else:
        raise SaygraspError(f"{folder} has no depth.npy or depth.png", "save the depth image next to rgb.png")
    depth = np.where(depth > 0, depth, np.nan).astype(np.float32)  # 0 = no reading on most sensors
    for name, shape in (("rgb.png", rgb.shape[:2]), ("depth", depth.shape[:2])):
        if shape != (intrinsics.height, intrinsics.width):
            raise SaygraspError(f"{folder / name} is {shape[1]}x{shape[0]} but camera.json says "
                                f"{intrinsics.width}x{intrinsics.height}",
                                "register depth to the colour image and give the colour camera's K and size")
    return RGBDFrame(rgb=rgb, depth=depth, intrinsics=intrinsics, T_world_cam=T_world_cam), info


def write_frame(frame: RGBDFrame, out: Path, camera_name: str, fovy_deg: float | None = None,
                robot: str | None = None, joints: NDArray[np.float64] | None = None,
                T_world_base: NDArray[np.float64] | None = None,
                depth_preview: NDArray[np.uint8] | None = None) -> list[Path]:
    """Write ``rgb.png``, ``depth.npy``, ``camera.json`` (and ``depth.png`` when a colour preview is given)."""
    from PIL import Image

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / "rgb.png", out / "depth.npy"]
    Image.fromarray(frame.rgb).save(paths[0])
    np.save(paths[1], frame.depth)
    if depth_preview is not None:
        # A picture for people, not 16-bit depth: read_frame prefers depth.npy when both exist.
        paths.append(out / "depth_preview.png")
        Image.fromarray(depth_preview).save(paths[-1])
    info = {
        "camera": camera_name,
        "convention": "opencv (x right, y down, z forward); T_world_cam maps camera points to the world (z up)",
        "width": frame.intrinsics.width,
        "height": frame.intrinsics.height,
        "fovy_deg": fovy_deg,
        "K": frame.K.tolist(),
        "T_world_cam": np.asarray(frame.T_world_cam).tolist(),
        "depth": DEPTH_FILE_NOTE,
        "robot": robot,
        "joints": None if joints is None else np.asarray(joints, dtype=float).tolist(),
        "T_world_base": (np.eye(4) if T_world_base is None else np.asarray(T_world_base, dtype=float)).tolist(),
    }
    paths.append(out / "camera.json")
    atomic_write_bytes(paths[-1], json.dumps(info, indent=2).encode())
    return paths
