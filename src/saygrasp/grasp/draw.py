"""Draw a grasp on a camera image: the gripper's finger and palm boxes, projected."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from PIL import Image, ImageDraw

from saygrasp.core.camera import RGBDFrame
from saygrasp.core.transforms import apply, invert
from saygrasp.core.grasp import Grasp
from saygrasp.core.gripper import GripperGeometry

_EDGES = [(0, 1), (0, 2), (1, 3), (2, 3), (4, 5), (4, 6), (5, 7), (6, 7), (0, 4), (1, 5), (2, 6), (3, 7)]


def _box_corners(centre: NDArray[np.float64], half: NDArray[np.float64]) -> NDArray[np.float64]:
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
    return centre + signs * half


def draw_grasp(image: NDArray[np.uint8], frame: RGBDFrame, grasp: Grasp, gripper: GripperGeometry,
               colour: tuple[int, int, int] = (0, 160, 255)) -> NDArray[np.uint8]:
    """``image`` (the camera's view) with the open gripper drawn at the grasp pose and its approach arrow."""
    img = Image.fromarray(np.asarray(image, dtype=np.uint8).copy())
    draw = ImageDraw.Draw(img)
    T_cam_world = invert(frame.T_world_cam)
    K = frame.K

    def project(points_tcp: NDArray[np.float64]) -> NDArray[np.float64] | None:
        pts_cam = apply(T_cam_world @ grasp.T_world_tcp, points_tcp)
        if np.any(pts_cam[:, 2] <= 0.01):
            return None
        uv = pts_cam @ K.T
        return uv[:, :2] / uv[:, 2:3]

    boxes = gripper.finger_boxes(grasp.opening) + [gripper.palm_box()]
    for centre, half in boxes:
        uv = project(_box_corners(centre, half))
        if uv is None:
            continue
        for a, b in _EDGES:
            draw.line([tuple(uv[a]), tuple(uv[b])], fill=colour, width=2)
    arrow = project(np.array([[0.0, 0.0, -grasp.pregrasp_distance], [0.0, 0.0, 0.0]]))
    if arrow is not None:
        draw.line([tuple(arrow[0]), tuple(arrow[1])], fill=(255, 255, 255), width=2)
        draw.ellipse([arrow[1][0] - 3, arrow[1][1] - 3, arrow[1][0] + 3, arrow[1][1] + 3], fill=colour)
    draw.text((6, img.height - 16), f"grasp: {grasp.kind}, opening {grasp.opening * 1000:.0f} mm", fill=colour)
    return np.asarray(img)
