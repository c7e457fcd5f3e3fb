"""The engine's numpy products as JSON the page can draw: images as data URLs, points as base64 float32.

The session's events carry arrays (an RGB image, depth in metres, a boolean mask, world points); a
websocket carries text. Images become PNG or JPEG data URLs (``<img src=...>`` shows them as they
are), depth becomes a colour map (near = yellow, far = dark blue, no reading = black), the mask an
RGBA overlay (red where the target is, transparent elsewhere), and point clouds a base64 string of
little-endian float32 xyz triples (at most ``MAX_POINTS``, evenly subsampled) that three.js reads
into a ``Float32Array`` without parsing a number per point.
"""

from __future__ import annotations

import base64
import io

import numpy as np
from numpy.typing import NDArray
from PIL import Image

MAX_POINTS = 30_000  # a 640x480 view has ~300k points; the browser draws 30k smoothly
JPEG_QUALITY = 85

# A perceptually ordered map (viridis's ends and middle): depth reads as brightness.
_STOPS = np.array([0.0, 0.25, 0.5, 0.75, 1.0])
_COLOURS = np.array([[253, 231, 37], [94, 201, 98], [33, 145, 140], [59, 82, 139], [68, 1, 84]], dtype=float)


def _data_url(image: Image.Image, fmt: str) -> str:
    buf = io.BytesIO()
    if fmt == "JPEG":
        image.save(buf, format="JPEG", quality=JPEG_QUALITY)
        mime = "image/jpeg"
    else:
        image.save(buf, format="PNG", optimize=False)
        mime = "image/png"
    return f"data:{mime};base64," + base64.b64encode(buf.getvalue()).decode("ascii")


def rgb_url(rgb: NDArray[np.uint8]) -> str:
    """An HxWx3 uint8 image as a JPEG data URL."""
    return _data_url(Image.fromarray(np.ascontiguousarray(rgb, dtype=np.uint8), "RGB"), "JPEG")


def depth_colours(depth: NDArray[np.floating]) -> NDArray[np.uint8]:
    """Depth (m; 0 or NaN = no reading) as HxWx3 colours, scaled between the view's 2nd and 98th
    percentile so the table and the objects on it use the whole map."""
    d = np.asarray(depth, dtype=np.float32)
    valid = np.isfinite(d) & (d > 0)
    out = np.zeros(d.shape + (3,), dtype=np.uint8)
    if not valid.any():
        return out
    near, far = np.percentile(d[valid], [2, 98])
    t = np.clip((d[valid] - near) / max(far - near, 1e-6), 0.0, 1.0)
    out[valid] = np.stack([np.interp(t, _STOPS, _COLOURS[:, c]) for c in range(3)], axis=-1).astype(np.uint8)
    return out


def depth_url(depth: NDArray[np.floating]) -> str:
    return _data_url(Image.fromarray(depth_colours(depth), "RGB"), "PNG")


def mask_url(mask: NDArray[np.bool_], colour: tuple[int, int, int] = (255, 40, 40), alpha: int = 140) -> str:
    """A boolean HxW mask as a PNG overlay: ``colour`` at ``alpha`` where True, clear elsewhere."""
    m = np.asarray(mask, dtype=bool)
    rgba = np.zeros(m.shape + (4,), dtype=np.uint8)
    rgba[m] = (*colour, alpha)
    return _data_url(Image.fromarray(rgba, "RGBA"), "PNG")


def points_b64(points: NDArray[np.floating] | None, limit: int = MAX_POINTS) -> tuple[str, int]:
    """(base64 of float32 xyz, count): finite points only, evenly subsampled to at most ``limit``."""
    if points is None:
        return "", 0
    p = np.asarray(points, dtype=np.float32).reshape(-1, 3)
    p = p[np.isfinite(p).all(axis=1)]
    if len(p) > limit:
        p = p[np.linspace(0, len(p) - 1, limit).astype(np.int64)]
    return base64.b64encode(p.astype("<f4").tobytes()).decode("ascii"), len(p)


def matrix(T: NDArray[np.floating]) -> list[list[float]]:
    """A 4x4 transform as nested lists (row-major, rounded to 0.1 mm / 1e-5)."""
    return np.round(np.asarray(T, dtype=float).reshape(4, 4), 5).tolist()


def view_message(view: dict) -> dict:
    """A "view" event (rgb, depth, sim_time) as the page's message."""
    msg = {"type": "view", "rgb": rgb_url(view["rgb"]), "depth": depth_url(view["depth"])}
    if "sim_time" in view:
        msg["sim_time"] = round(float(view["sim_time"]), 3)
    return msg


def perception_message(data: dict) -> dict:
    """A "perception" event as the page's message: mask overlay, clouds, the pose box, the grasp."""
    scene, n_scene = points_b64(data.get("scene_points"))
    target, n_target = points_b64(data.get("target_points"))
    msg: dict = {"type": "perception", "scene_points": scene, "n_scene": n_scene,
                 "target_points": target, "n_target": n_target, "mask": None, "box": None, "grasp": None}
    if data.get("mask") is not None:
        msg["mask"] = mask_url(data["mask"])
    box = data.get("box")
    if box is not None:
        # the model's box in its own frame (centre and full extents), placed by T_world_obj
        msg["box"] = {"T_world_obj": matrix(box["T_world_obj"]),
                      "center": np.round(np.asarray(box.get("center", np.zeros(3)), dtype=float), 5).tolist(),
                      "extents": np.round(np.asarray(box["extents"], dtype=float), 5).tolist()}
    grasp = data.get("grasp")
    if grasp is not None:
        msg["grasp"] = {"T_world_tcp": matrix(grasp["T_world_tcp"]), "opening": round(float(grasp["opening"]), 5)}
    return msg
