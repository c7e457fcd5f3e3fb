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
confident grasp at the wrong place. Depth values: NaN, 0 and +-inf are "no reading"
(0 is what most drivers write, +-inf what ROS REP 117 writes for too far / too close);
a few negative values are no reading too, but depth that is mostly negative is refused
(an OpenGL-style z that points backwards, not distance along the optical axis). The
checks, file by file, are listed in docs/input_validation.md.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.camera import CameraIntrinsics, RGBDFrame, rigid_problem
from saygrasp.core.io import atomic_write_bytes
from saygrasp.core.safe_yaml import YamlInputError, read_text_capped
from saygrasp.core.errors import PerceptionError

DEPTH_FILE_NOTE = "metres along the optical axis, NaN where nothing was hit (depth.npy, float32)"
# camera.json is a few kB; the cap only stops a wrong file from being read whole.
MAX_CAMERA_JSON_BYTES = 1_000_000
# Image sides: larger than any RGB-D camera, small enough that a frame fits in memory (8192^2 x 7 bytes).
MAX_IMAGE_SIDE = 8192
MAX_JOINTS = 16
# Rotations in camera.json may be rounded (4 decimals gives ~2e-4); they are re-orthonormalised after this check.
RIGID_TOLERANCE = 1e-3


@dataclass(frozen=True)
class FrameInfo:
    """What ``camera.json`` says besides the camera itself."""

    camera: str
    robot: str | None
    joints: NDArray[np.float64] | None
    T_world_base: NDArray[np.float64]


def _is_number(x: Any) -> bool:
    # JSON true/false are not numbers here (numpy would read them as 1.0 and 0.0), nor are strings ("1.5").
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def number_array(value: Any, key: str, shape: tuple[int, ...] | None, path: Path, what: str) -> NDArray[np.float64]:
    """``value`` as a finite float array of ``shape`` (None: any 1-D); PerceptionError naming ``key`` otherwise."""
    fix = f"write '{key}' as {what} of finite numbers"
    try:
        arr = np.array(value, dtype=object)
    except (ValueError, TypeError):
        raise PerceptionError(f"{path}: '{key}' is not {what}", fix) from None
    ok_shape = arr.shape == shape if shape is not None else (arr.ndim == 1 and 1 <= arr.size <= MAX_JOINTS)
    if not ok_shape:
        got = f"a {type(value).__name__}" if arr.ndim == 0 else f"shape {arr.shape}"
        raise PerceptionError(f"{path}: '{key}' has {got}, expected {what}", fix)
    if not all(_is_number(x) for x in arr.flat):
        raise PerceptionError(f"{path}: '{key}' holds entries that are not numbers (text, true/false, null or lists)", fix)
    try:
        out = arr.astype(float)
    except OverflowError:
        out = np.full(arr.shape, np.inf)
    if not np.isfinite(out).all():
        raise PerceptionError(f"{path}: '{key}' has NaN, infinite or overflowing entries", fix)
    return out


def matrix_field(info: Any, key: str, shape: tuple[int, int], path: Path) -> NDArray[np.float64]:
    if not isinstance(info, dict):
        raise PerceptionError(f"{path} is not a JSON object", f"write it as {{\"{key}\": ...}}")
    if key not in info:
        raise PerceptionError(f"{path}: no '{key}'", f"add '{key}' as a {shape[0]}x{shape[1]} list of rows")
    return number_array(info[key], key, shape, path, f"a {shape[0]}x{shape[1]} list of rows")


def check_rigid(T: NDArray[np.float64], key: str, path: Path) -> NDArray[np.float64]:
    """Raise unless ``T`` is rigid within RIGID_TOLERANCE; return it with its rotation re-orthonormalised."""
    R = T[:3, :3]
    if (np.abs(R @ R.T - np.eye(3)).max() > RIGID_TOLERANCE or np.linalg.det(R) <= 0
            or not np.allclose(T[3], [0, 0, 0, 1])):
        raise PerceptionError(f"{path}: '{key}' is not a rigid transform (rotation not orthonormal with det +1, "
                              "or last row not 0 0 0 1)",
                              f"give '{key}' as a 4x4 homogeneous transform with a proper rotation")
    U, _, Vt = np.linalg.svd(R)  # the nearest rotation: rounding in the file must not fail stricter checks later
    out = T.copy()
    out[:3, :3] = U @ Vt
    assert rigid_problem(out) is None
    return out


def _int_field(info: dict, key: str, path: Path, lo: int, hi: int) -> int:
    value = info.get(key)
    if not isinstance(value, int) or isinstance(value, bool) or not lo <= value <= hi:
        raise PerceptionError(f"{path}: '{key}' must be a whole number from {lo} to {hi}, got {_short(value)}",
                              f"write the image {key} in pixels, e.g. \"{key}\": 640")
    return value


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def read_camera_json(path: Path) -> tuple[CameraIntrinsics, NDArray[np.float64], float, FrameInfo]:
    if not path.exists() and not path.is_symlink():
        raise PerceptionError(f"no {path}", "a frame folder needs camera.json with K, width, height and T_world_cam")
    try:
        text = read_text_capped(path, MAX_CAMERA_JSON_BYTES, what="camera.json")
    except YamlInputError as err:  # the capped reader is shared with the YAML files
        raise PerceptionError(err.problem, err.fix) from None
    try:
        info = json.loads(text)
    except (json.JSONDecodeError, RecursionError) as err:
        raise PerceptionError(f"{path} is not valid JSON ({str(err)[:80]})", "fix the file (saygrasp scene render writes an example)") from None
    if not isinstance(info, dict):
        raise PerceptionError(f"{path} is not a JSON object", "write camera.json as {\"K\": ..., \"T_world_cam\": ...}")
    K = matrix_field(info, "K", (3, 3), path)
    T_world_cam = check_rigid(matrix_field(info, "T_world_cam", (4, 4), path), "T_world_cam", path)
    T_world_base = (check_rigid(matrix_field(info, "T_world_base", (4, 4), path), "T_world_base", path)
                    if info.get("T_world_base") is not None else np.eye(4))
    width = _int_field(info, "width", path, 1, MAX_IMAGE_SIDE)
    height = _int_field(info, "height", path, 1, MAX_IMAGE_SIDE)
    if K[0, 0] <= 0 or K[1, 1] <= 0 or not (0 < K[0, 2] < width and 0 < K[1, 2] < height):
        raise PerceptionError(f"{path}: K has focal lengths {K[0, 0]:g}, {K[1, 1]:g} and principal point "
                              f"({K[0, 2]:g}, {K[1, 2]:g}) for a {width}x{height} image",
                              "give K in pixels: positive fx, fy and the principal point inside the image")
    # The pinhole model here has no skew and a last row 0 0 1; a K with either would be silently misread.
    if not np.allclose(K[2], [0, 0, 1]) or K[1, 0] != 0 or K[2, 0] != 0 or abs(K[0, 1]) > 1e-6 * K[0, 0]:
        raise PerceptionError(f"{path}: K is not [[fx, 0, cx], [0, fy, cy], [0, 0, 1]] (got {K.tolist()})",
                              "give the 3x3 pinhole matrix without skew, in pixels")
    if not 0.1 < K[0, 0] / K[1, 1] < 10:
        raise PerceptionError(f"{path}: fx/fy = {K[0, 0] / K[1, 1]:.3g} is implausible", "check the calibration (fx and fy are in pixels)")
    scale = info.get("depth_scale", 0.001)
    if not _is_number(scale) or not np.isfinite(float(scale)) or not 0 < float(scale) <= 1:
        raise PerceptionError(f"{path}: depth_scale {_short(scale)} must be a positive number of metres per unit, at most 1",
                              "use 0.001 for depth PNGs in millimetres")
    joints = (number_array(info["joints"], "joints", None, path, f"a list of 1 to {MAX_JOINTS} joint angles in radians")
              if info.get("joints") is not None else None)
    for key in ("camera", "robot"):
        if info.get(key) is not None and not isinstance(info[key], str):
            raise PerceptionError(f"{path}: '{key}' must be text, got {_short(info[key])}", f"write '{key}' as a name, e.g. \"panda\"")
    frame_info = FrameInfo(camera=str(info.get("camera") or "camera"), robot=info.get("robot"), joints=joints,
                           T_world_base=T_world_base)
    return CameraIntrinsics.from_K(K, width, height), T_world_cam, float(scale), frame_info


_IMAGE_ERRORS: tuple[type[BaseException], ...] = (OSError, SyntaxError, ValueError, EOFError)


def _open_image(path: Path, what: str, fix: str):
    """A lazily decoded PIL image; every way Pillow fails on a file is a PerceptionError naming it."""
    from PIL import Image

    if path.is_dir():
        raise PerceptionError(f"{path} is a folder, not {what}", fix)
    try:
        return Image.open(path)
    except FileNotFoundError:
        raise PerceptionError(f"no {path}", fix) from None
    except (*_IMAGE_ERRORS, Image.DecompressionBombError) as err:
        raise PerceptionError(f"{path} is not a readable image ({type(err).__name__}: {str(err)[:80]})", fix) from None


def _check_size(path: Path, size: tuple[int, int], intrinsics: CameraIntrinsics) -> None:
    """Before decoding: an image of another size than camera.json says is refused without reading its pixels."""
    if tuple(size) != (intrinsics.width, intrinsics.height):
        raise PerceptionError(f"{path} is {size[0]}x{size[1]} but camera.json says {intrinsics.width}x{intrinsics.height}",
                              "register depth to the colour image and give the colour camera's K and size")


# Colour is what commands name, so single-channel images are refused rather than guessed into grey RGB.
_RGB_MODES = {"RGB", "RGBA", "RGBX", "P", "PA", "CMYK", "YCbCr", "LAB", "HSV"}


def _read_rgb(path: Path, intrinsics: CameraIntrinsics) -> NDArray[np.uint8]:
    fix = "save the colour image as an 8-bit RGB PNG named rgb.png"
    with _open_image(path, "an image", fix) as im:
        if im.mode not in _RGB_MODES:
            raise PerceptionError(f"{path} is a {im.mode} image (one channel, no colour)", fix)
        _check_size(path, im.size, intrinsics)
        try:
            rgb = np.asarray(im.convert("RGB"))  # alpha dropped, palette expanded
        except _IMAGE_ERRORS as err:
            raise PerceptionError(f"{path} is not a readable image ({type(err).__name__}: {str(err)[:80]})", fix) from None
    return rgb


def _read_depth_npy(path: Path, intrinsics: CameraIntrinsics) -> NDArray[np.float32]:
    fix = "save depth with numpy.save as a float32 (H, W) array of metres"
    if path.is_dir():
        raise PerceptionError(f"{path} is a folder, not an array file", fix)
    try:
        # Memory-mapped: the header (shape, dtype) is checked before the pixels are read into memory.
        arr = np.load(path, mmap_mode="r", allow_pickle=False)
    except (ValueError, OSError, EOFError) as err:
        raise PerceptionError(f"{path} is not a readable array ({type(err).__name__}: {str(err)[:80]})", fix) from None
    if not isinstance(arr, np.ndarray):  # a .npz archive saved under the .npy name
        getattr(arr, "close", lambda: None)()
        raise PerceptionError(f"{path} is an .npz archive, not one array", fix)
    if arr.ndim == 3 and arr.shape[2] == 1:
        arr = arr[:, :, 0]  # (H, W, 1), as some drivers save it
    if arr.ndim != 2:
        raise PerceptionError(f"{path} has shape {arr.shape}, expected (H, W) (one depth value per pixel)", fix)
    if arr.dtype.kind != "f":
        units = " (integer depth has unknown units: save millimetres as a 16-bit depth.png)" if arr.dtype.kind in "ui" else ""
        raise PerceptionError(f"{path} holds {arr.dtype} values, not floating-point metres{units}", fix)
    _check_size(path, (arr.shape[1], arr.shape[0]), intrinsics)
    with np.errstate(over="ignore"):  # float64 beyond float32's range becomes inf: no reading
        return np.array(arr, dtype=np.float32)


def _read_depth_png(path: Path, intrinsics: CameraIntrinsics, scale: float) -> NDArray[np.float32]:
    fix = "save depth as a single-channel 16-bit PNG (or as depth.npy in metres)"
    with _open_image(path, "an image", fix) as im:
        if not (im.mode.startswith("I;16") or im.mode == "I"):
            raise PerceptionError(f"{path} is a {im.mode} image, not 16-bit depth", fix)
        _check_size(path, im.size, intrinsics)
        try:
            raw = np.asarray(im)
        except _IMAGE_ERRORS as err:
            raise PerceptionError(f"{path} is not a readable image ({type(err).__name__}: {str(err)[:80]})", fix) from None
    if raw.ndim != 2 or raw.dtype.kind not in "ui" or raw.dtype.itemsize < 2:
        raise PerceptionError(f"{path} is a {raw.dtype} image of shape {raw.shape}, not 16-bit depth", fix)
    return raw.astype(np.float32) * np.float32(scale)


def clean_depth(depth: NDArray[np.floating], path: Path) -> NDArray[np.float32]:
    """NaN for every pixel without a reading (NaN, 0, +-inf, negative); refuse depth with no reading or mostly negative."""
    finite = np.isfinite(depth)
    positive = finite & (depth > 0)
    negative = int(np.count_nonzero(finite & (depth < 0)))
    if negative > np.count_nonzero(positive):
        raise PerceptionError(f"{path}: {negative} of {depth.size} depth values are negative",
                              "depth must be the distance along the optical axis (OpenCV z forward), in metres; "
                              "an OpenGL depth buffer points backwards: negate it")
    if not positive.any():
        raise PerceptionError(f"{path} has no depth reading (every value is NaN, zero or infinite)",
                              "check that the depth stream was on when the frame was saved")
    return np.where(positive, depth, np.nan).astype(np.float32)


def read_frame(folder: str | Path) -> tuple[RGBDFrame, FrameInfo]:
    """Load a frame folder (see the module docstring); every problem is a ``PerceptionError`` naming the file."""
    folder = Path(folder)
    if not folder.is_dir():
        what = "is a file, not a folder" if folder.exists() else "does not exist"
        raise PerceptionError(f"frame folder {folder} {what}",
                              "give a folder with rgb.png, depth.npy (or depth.png) and camera.json")
    intrinsics, T_world_cam, scale, info = read_camera_json(folder / "camera.json")
    rgb = _read_rgb(folder / "rgb.png", intrinsics)
    if (folder / "depth.npy").exists():
        depth_path = folder / "depth.npy"
        depth = _read_depth_npy(depth_path, intrinsics)
    elif (folder / "depth.png").exists():
        depth_path = folder / "depth.png"
        depth = _read_depth_png(depth_path, intrinsics, scale)
    else:
        raise PerceptionError(f"{folder} has no depth.npy or depth.png", "save the depth image next to rgb.png")
    depth = clean_depth(depth, depth_path)
    # The constructor checks the whole frame once more (shapes, K, rigid T): one path for every frame.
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
