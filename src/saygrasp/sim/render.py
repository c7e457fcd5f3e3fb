"""Headless rendering: RGB, metric depth and segmentation from one MuJoCo model.

Fast settings (GUIDE.md section 4): no shadows (lights are built with
``castshadow = False``), no multisampling (``vis.quality.offsamples = 0``),
and one renderer per image size, reused. ``render_rgbd`` reads colour and
depth from the *same* draw call instead of rendering twice.
"""

from __future__ import annotations

import logging
import os
import sys

import mujoco
import numpy as np
from numpy.typing import NDArray

from saygrasp.core.errors import SaygraspError

log = logging.getLogger(__name__)

# Clip planes in metres (MuJoCo stores them relative to the model extent).
NEAR_M = 0.02
FAR_M = 10.0


class RenderError(SaygraspError):
    """Headless OpenGL is not available or a render failed."""


def configure_visual(model: mujoco.MjModel) -> None:
    """Clip planes in metres and no multisampling, on a compiled model."""
    extent = float(model.stat.extent)
    model.vis.map.znear = NEAR_M / extent
    model.vis.map.zfar = FAR_M / extent
    model.vis.quality.offsamples = 0


def _release_egl_context() -> None:
    """Leave no EGL context current in this thread. An EGL context is current in one thread at a
    time; released after every draw, a world built in one thread can be rendered in another (a
    session's engine thread, a test's), one at a time. OSMesa and GLFW need no release."""
    egl = sys.modules.get("mujoco.egl")
    if egl is not None and getattr(egl, "EGL_DISPLAY", None) is not None:
        egl.EGL.eglMakeCurrent(egl.EGL_DISPLAY, egl.EGL.EGL_NO_SURFACE, egl.EGL.EGL_NO_SURFACE, egl.EGL.EGL_NO_CONTEXT)


class SimRenderer(mujoco.Renderer):
    """``mujoco.Renderer`` plus one-pass RGB-D and depth linearisation that exposes the far plane."""

    def __init__(self, model: mujoco.MjModel, height: int, width: int) -> None:
        super().__init__(model, height=height, width=width)
        _release_egl_context()

    def render(self, *, out: NDArray[np.uint8] | None = None) -> NDArray[np.uint8]:
        try:
            return super().render(out=out)
        finally:
            _release_egl_context()

    def render_rgbd(self) -> tuple[NDArray[np.uint8], NDArray[np.float32]]:
        """(rgb (H, W, 3) uint8, depth (H, W) float32 metres along the optical axis, NaN = nothing)."""
        if self._gl_context:
            self._gl_context.make_current()
        rgb = np.empty((self.height, self.width, 3), dtype=np.uint8)
        raw = np.empty((self.height, self.width), dtype=np.float32)
        try:
            mujoco.mjr_render(self._rect, self._scene, self._mjr_context)
            mujoco.mjr_readPixels(rgb, raw, self._rect, self._mjr_context)
        finally:
            _release_egl_context()
        return np.flipud(rgb).copy(), self._linearise(np.flipud(raw))

    def render_depth(self) -> NDArray[np.float32]:
        """Depth only (no lighting pass): metres along the optical axis, NaN where nothing is hit."""
        flags = self._scene.flags.copy()
        try:
            self._scene.flags[mujoco.mjtRndFlag.mjRND_SEGMENT] = True
            self._scene.flags[mujoco.mjtRndFlag.mjRND_IDCOLOR] = True
            if self._gl_context:
                self._gl_context.make_current()
            raw = np.empty((self.height, self.width), dtype=np.float32)
            mujoco.mjr_render(self._rect, self._scene, self._mjr_context)
            mujoco.mjr_readPixels(None, raw, self._rect, self._mjr_context)
        finally:
            np.copyto(self._scene.flags, flags)
            _release_egl_context()
        return self._linearise(np.flipud(raw))

    def _linearise(self, raw: NDArray[np.float32]) -> NDArray[np.float32]:
        # Same maths as mujoco.Renderer (readDepthMap = ZEROFAR), then mask the far plane.
        extent = self._model.stat.extent
        near = np.float32(self._model.vis.map.znear * extent)
        far = np.float32(self._model.vis.map.zfar * extent)
        c = np.float32(-0.5) * (-(far + near) / (far - near)) - np.float32(0.5)
        d = np.float32(-0.5) * (-(np.float32(2) * far * near) / (far - near))
        depth = (d / (raw.astype(np.float64) + c)).astype(np.float32)
        depth[~np.isfinite(depth) | (depth >= far * 0.999) | (depth <= 0)] = np.nan
        return depth


def make_renderer(model: mujoco.MjModel, width: int, height: int) -> SimRenderer:
    """A renderer, or RenderError with the fix when headless GL does not work."""
    buf_w, buf_h = int(model.vis.global_.offwidth), int(model.vis.global_.offheight)
    if width > buf_w or height > buf_h:
        raise RenderError(
            f"image {width}x{height} is larger than the model's offscreen buffer {buf_w}x{buf_h}",
            "declare the camera with that width and height in the scene file (the buffer is sized to the cameras)",
        )
    try:
        return SimRenderer(model, height=height, width=width)
    except Exception as err:  # GL failures come as several exception types
        backend = os.environ.get("MUJOCO_GL", "unset")
        raise RenderError(
            f"cannot create a {width}x{height} offscreen renderer with MUJOCO_GL={backend} ({err})",
            "run with MUJOCO_GL=egl (needs libEGL) or MUJOCO_GL=osmesa (needs the libosmesa6 package), set before starting Python",
        ) from None
