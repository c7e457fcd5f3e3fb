"""One RGB-D view: what any camera, simulated or real, hands to perception."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.errors import PerceptionError

# How far from orthonormal a camera rotation may be (R^T R - I, max entry): float32 round trips stay well inside.
ROTATION_TOLERANCE = 1e-4


@dataclass(frozen=True)
class CameraIntrinsics:
    """Pinhole intrinsics of an image of ``width`` x ``height`` pixels."""

    fx: float
    fy: float
    cx: float
    cy: float
    width: int
    height: int

    @property
    def K(self) -> NDArray[np.float64]:
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    @classmethod
    def from_K(cls, K: NDArray[np.float64], width: int, height: int) -> "CameraIntrinsics":
        K = np.asarray(K, dtype=float)
        return cls(float(K[0, 0]), float(K[1, 1]), float(K[0, 2]), float(K[1, 2]), int(width), int(height))

    @classmethod
    def from_fovy(cls, fovy_rad: float, width: int, height: int) -> "CameraIntrinsics":
        """Square pixels, principal point at the centre (how MuJoCo renders)."""
        f = (height / 2.0) / np.tan(fovy_rad / 2.0)
        return cls(f, f, (width - 1) / 2.0, (height - 1) / 2.0, width, height)


@dataclass(frozen=True)
class RGBDFrame:
    """An RGB-D view in the OpenCV camera convention (x right, y down, z forward).

    ``rgb``: (H, W, 3) uint8. ``depth``: (H, W) float metres along the optical
    axis, NaN or 0 where there is no measurement. ``T_world_cam`` maps camera
    points to the world frame (z up).
    """

    rgb: NDArray[np.uint8]
    depth: NDArray[np.float32]
    intrinsics: CameraIntrinsics
    T_world_cam: NDArray[np.float64]

    def __post_init__(self) -> None:
        # Every frame, simulated, recorded or from a driver, passes here: a wrong shape, dtype or pose is refused
        # where it is made, not found as a NaN grasp three stages later. Structure only (no per-pixel work):
        # NaN depth is "no reading" by contract, and whether enough pixels have one is perception's question.
        problem = frame_problem(self.rgb, self.depth, self.intrinsics, self.T_world_cam)
        if problem is not None:
            raise PerceptionError(*problem)

    @property
    def K(self) -> NDArray[np.float64]:
        return self.intrinsics.K


def rigid_problem(T: object, name: str = "T_world_cam") -> str | None:
    """Why ``T`` is not a finite 4x4 rigid transform (rotation with det +1, last row 0 0 0 1), or None."""
    if not isinstance(T, np.ndarray) or T.dtype.kind not in "fiu" or T.shape != (4, 4):
        shape = getattr(T, "shape", None)
        return f"{name} is not a 4x4 matrix of numbers (got {type(T).__name__} of shape {shape})"
    T = T.astype(float)
    if not np.isfinite(T).all():
        return f"{name} has NaN or infinite entries"
    R = T[:3, :3]
    if np.abs(R.T @ R - np.eye(3)).max() > ROTATION_TOLERANCE or np.linalg.det(R) <= 0:
        return f"{name}'s rotation is not a rotation matrix (not orthonormal, or det(R) != +1)"
    if not np.allclose(T[3], [0.0, 0.0, 0.0, 1.0]):
        return f"{name}'s last row is {T[3].tolist()}, not [0, 0, 0, 1]"
    return None


def frame_problem(rgb: object, depth: object, intr: object, T_world_cam: object) -> tuple[str, str] | None:
    """(problem, fix) for an RGB-D frame whose arrays or camera are structurally unusable, or None."""
    if not isinstance(rgb, np.ndarray) or rgb.dtype != np.uint8 or rgb.ndim != 3 or rgb.shape[2] != 3 or 0 in rgb.shape:
        return (f"RGB image is {_describe(rgb)}, expected (H, W, 3) uint8", "pass an 8-bit RGB image")
    if not isinstance(depth, np.ndarray) or depth.dtype.kind != "f" or depth.ndim != 2:
        return (f"depth image is {_describe(depth)}, expected (H, W) float metres",
                "pass a single-channel depth image in metres (float32)")
    if rgb.shape[:2] != depth.shape:
        return (f"RGB {rgb.shape[1]}x{rgb.shape[0]} and depth {depth.shape[1]}x{depth.shape[0]} differ in size",
                "register the depth image to the colour camera so both have the same resolution")
    if not isinstance(intr, CameraIntrinsics):
        return (f"intrinsics are a {type(intr).__name__}, not CameraIntrinsics", "build them with CameraIntrinsics.from_K")
    h, w = depth.shape
    if (intr.width, intr.height) != (w, h):
        return (f"intrinsics are for {intr.width}x{intr.height} but the images are {w}x{h}",
                "use the intrinsics of the camera mode that produced these images")
    vals = np.array([intr.fx, intr.fy, intr.cx, intr.cy], dtype=float)
    if not np.isfinite(vals).all() or intr.fx <= 0 or intr.fy <= 0 or not (0 <= intr.cx <= w and 0 <= intr.cy <= h):
        return (f"intrinsics K are nonsensical (fx={intr.fx}, fy={intr.fy}, cx={intr.cx}, cy={intr.cy} for {w}x{h})",
                "pass the calibrated K: positive focal lengths and a principal point inside the image")
    problem = rigid_problem(T_world_cam)
    if problem is not None:
        return (problem, "pass the camera's pose in the world as a 4x4 rigid transform (orthonormal R, det +1)")
    return None


def _describe(a: object) -> str:
    if isinstance(a, np.ndarray):
        return f"{a.dtype} of shape {a.shape}"
    return type(a).__name__
