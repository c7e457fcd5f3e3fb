"""Intel RealSense through ``pyrealsense2`` (``pip install 'saygrasp[realsense]'``): a thin capture adapter.

One aligned colour + depth frame: depth is registered to the colour camera
(``rs.align``), so the colour intrinsics are the frame's ``K``. A few frames are
dropped first so auto-exposure settles. The camera's pose in the world is not
something a camera knows: it comes from the user's hand-eye calibration.
"""

from __future__ import annotations

import logging

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.camera import CameraIntrinsics, RGBDFrame
from saygrasp.core.errors import SaygraspError
from saygrasp.core.extras import require

log = logging.getLogger(__name__)


def capture_realsense(T_world_cam: NDArray[np.float64], width: int = 640, height: int = 480, fps: int = 30,
                      serial: str | None = None, warmup_frames: int = 30) -> RGBDFrame:
    """One depth-to-colour aligned frame from a RealSense camera (the first one found, or ``serial``)."""
    rs = require("pyrealsense2", "realsense", "pyrealsense2", hardware="camera")
    pipeline, config = rs.pipeline(), rs.config()
    if serial:
        config.enable_device(serial)
    config.enable_stream(rs.stream.color, width, height, rs.format.rgb8, fps)
    config.enable_stream(rs.stream.depth, width, height, rs.format.z16, fps)
    try:
        profile = pipeline.start(config)
    except RuntimeError as err:  # no device, busy, or the mode is unsupported
        raise SaygraspError(f"cannot start the RealSense camera: {err}",
                            "check the USB 3 cable, that no other program uses the camera, and --width/--height") from None
    try:
        scale = float(profile.get_device().first_depth_sensor().get_depth_scale())
        align = rs.align(rs.stream.color)
        for _ in range(warmup_frames):
            pipeline.wait_for_frames()
        frames = align.process(pipeline.wait_for_frames())
        depth_frame, colour_frame = frames.get_depth_frame(), frames.get_color_frame()
        intr = colour_frame.profile.as_video_stream_profile().get_intrinsics()
        rgb = np.asanyarray(colour_frame.get_data()).copy()
        depth = np.asanyarray(depth_frame.get_data()).astype(np.float32) * np.float32(scale)
    finally:
        pipeline.stop()
    depth[depth <= 0] = np.nan  # 0 = no reading
    intrinsics = CameraIntrinsics(float(intr.fx), float(intr.fy), float(intr.ppx), float(intr.ppy),
                                  int(intr.width), int(intr.height))
    log.info("captured %dx%d RGB-D, depth scale %.5f m, %.0f%% valid", intr.width, intr.height, scale,
             100 * np.isfinite(depth).mean())
    return RGBDFrame(rgb=rgb, depth=depth, intrinsics=intrinsics, T_world_cam=np.asarray(T_world_cam, dtype=float))
