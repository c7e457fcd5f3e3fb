"""Depth to points: checks the camera data, back-projects valid pixels to camera and world frames."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.camera import RGBDFrame
from saygrasp.core.errors import PerceptionError

# Depth outside this range is a sensor artefact or background (MuJoCo's far clip).
MIN_DEPTH_M = 0.05
MAX_DEPTH_M = 5.0


@dataclass(frozen=True)
class CloudImage:
    """An organised point cloud: one entry per pixel, ``valid`` where depth was measured."""

    valid: NDArray[np.bool_]  # (H, W)
    points_cam: NDArray[np.float64]  # (H, W, 3), NaN where invalid
    points_world: NDArray[np.float64]  # (H, W, 3), NaN where invalid
    rgb: NDArray[np.uint8]  # (H, W, 3); CIELAB is computed only where needed (``lab``)

    def lab(self, index: object = Ellipsis) -> NDArray[np.float64]:
        """CIELAB of the pixels ``rgb[index]`` (a mask, slices or flat indices into (H*W, 3))."""
        if isinstance(index, np.ndarray) and index.ndim == 1 and index.dtype != bool:
            return srgb_to_lab(self.rgb.reshape(-1, 3)[index])
        return srgb_to_lab(self.rgb[index])


def validate_frame(frame: RGBDFrame) -> None:
    """Raise PerceptionError (problem + fix) for camera data perception cannot use."""
    rgb = np.asarray(frame.rgb)
    depth = np.asarray(frame.depth)
    if rgb.ndim != 3 or rgb.shape[2] != 3:
        raise PerceptionError(f"RGB image has shape {rgb.shape}, expected (H, W, 3)", "pass an RGB uint8 image")
    if depth.ndim != 2:
        raise PerceptionError(f"depth image has shape {depth.shape}, expected (H, W)", "pass a single-channel depth image in metres")
    if rgb.shape[:2] != depth.shape:
        raise PerceptionError(
            f"RGB {rgb.shape[1]}x{rgb.shape[0]} and depth {depth.shape[1]}x{depth.shape[0]} differ in size",
            "register the depth image to the colour camera so both have the same resolution",
        )
    intr = frame.intrinsics
    h, w = depth.shape
    if (intr.width, intr.height) != (w, h):
        raise PerceptionError(
            f"intrinsics are for {intr.width}x{intr.height} but the images are {w}x{h}",
            "use the intrinsics of the camera mode that produced these images",
        )
    vals = np.array([intr.fx, intr.fy, intr.cx, intr.cy], dtype=float)
    if not np.all(np.isfinite(vals)) or intr.fx <= 0 or intr.fy <= 0 or not (0 <= intr.cx <= w) or not (0 <= intr.cy <= h):
        raise PerceptionError(
            f"intrinsics K are nonsensical (fx={intr.fx}, fy={intr.fy}, cx={intr.cx}, cy={intr.cy} for {w}x{h})",
            "pass the calibrated K: positive focal lengths and a principal point inside the image",
        )
    if not 0.1 < intr.fx / intr.fy < 10:
        raise PerceptionError(f"fx/fy = {intr.fx / intr.fy:.3g} is implausible", "check the calibration (fx and fy are in pixels)")
    T = np.asarray(frame.T_world_cam, dtype=float)
    if T.shape != (4, 4) or not np.all(np.isfinite(T)):
        raise PerceptionError("T_world_cam is not a finite 4x4 matrix", "pass the camera's pose in the world frame as a 4x4 transform")
    R = T[:3, :3]
    if np.abs(R.T @ R - np.eye(3)).max() > 1e-4 or np.linalg.det(R) < 0:
        raise PerceptionError("T_world_cam's rotation is not a rotation matrix", "orthonormalise the extrinsics (det(R) = +1)")
    d = depth.astype(float)
    ok = np.isfinite(d) & (d > MIN_DEPTH_M) & (d < MAX_DEPTH_M)
    if ok.mean() < 0.01:
        raise PerceptionError(
            f"only {100 * ok.mean():.2f} % of depth pixels are valid (NaN, zero or out of range)",
            "check that the depth stream is on, in metres, and that the camera sees the table",
        )


_LIN_LUT = np.where(np.arange(256) / 255.0 <= 0.04045, np.arange(256) / 255.0 / 12.92, ((np.arange(256) / 255.0 + 0.055) / 1.055) ** 2.4)


RGB_TO_XYZ = np.array([[0.4124564, 0.3575761, 0.1804375], [0.2126729, 0.7151522, 0.0721750],
                       [0.0193339, 0.1191920, 0.9503041]])  # linear sRGB -> CIE XYZ
D65_WHITE = np.array([0.95047, 1.0, 1.08883])


def srgb_to_lab(rgb: NDArray) -> NDArray[np.float64]:
    """CIELAB (D65) of sRGB values in [0, 1] (any leading shape, last axis 3); uint8 input uses a lookup table."""
    if np.asarray(rgb).dtype == np.uint8:
        lin = _LIN_LUT[np.asarray(rgb)]
    else:
        c = np.asarray(rgb, dtype=float)
        lin = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    xyz = lin @ RGB_TO_XYZ.T / D65_WHITE
    f = np.where(xyz > (6 / 29) ** 3, np.cbrt(xyz), xyz / (3 * (6 / 29) ** 2) + 4 / 29)
    L = 116 * f[..., 1] - 16
    a = 500 * (f[..., 0] - f[..., 1])
    b = 200 * (f[..., 1] - f[..., 2])
    return np.stack([L, a, b], axis=-1)


def lab_to_linear_rgb(lab: NDArray) -> NDArray[np.float64]:
    """Linear RGB (D65) of CIELAB values (last axis 3): ``srgb_to_lab`` undone, before the gamma."""
    L, a, b = np.moveaxis(np.asarray(lab, dtype=float), -1, 0)
    fy = (L + 16.0) / 116.0
    f = np.stack([fy + a / 500.0, fy, fy - b / 200.0], axis=-1)
    d = 6.0 / 29.0
    xyz = np.where(f > d, f**3, 3.0 * d * d * (f - 4.0 / 29.0)) * D65_WHITE
    return xyz @ np.linalg.inv(RGB_TO_XYZ).T


def backproject(frame: RGBDFrame) -> CloudImage:
    """Validate the frame and lift every valid pixel to 3D (camera and world frames)."""
    validate_frame(frame)
    depth = np.asarray(frame.depth, dtype=float)
    h, w = depth.shape
    valid = np.isfinite(depth) & (depth > MIN_DEPTH_M) & (depth < MAX_DEPTH_M)
    z = np.where(valid, depth, np.nan)
    intr = frame.intrinsics
    u = np.arange(w, dtype=float)[None, :]
    v = np.arange(h, dtype=float)[:, None]
    pc = np.empty((h, w, 3))
    pc[..., 0] = (u - intr.cx) / intr.fx * z
    pc[..., 1] = (v - intr.cy) / intr.fy * z
    pc[..., 2] = z
    T = np.asarray(frame.T_world_cam, dtype=float)
    pw = pc @ T[:3, :3].T + T[:3, 3]
    return CloudImage(valid, pc, pw, np.asarray(frame.rgb, dtype=np.uint8))
