"""Depth errors of real RGB-D cameras, so that simulated frames are not cleaner than the field.

MuJoCo's depth is exact. A stereo or time-of-flight camera's is not, and the
errors have structure that matters for segmentation and registration:

- axial noise that grows with the square of the distance (stereo: sigma_z =
  z^2 * sigma_disparity / (f * baseline); Intel's D435 figure of ~0.08 px
  subpixel RMS at 848x480 gives ~4 mm at 1 m);
- missing readings along depth discontinuities (occlusion shadows, flying
  pixels removed by the driver) and a few random holes;
- quantisation to the sensor's depth unit (1 mm for a 16-bit PNG in millimetres).

The noise is spatially correlated a little (stereo matching works on patches),
made here by averaging white noise over 2x2 blocks. Presets are rough fits to
published figures, not calibrations.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray


@dataclass(frozen=True)
class DepthNoise:
    """One camera's depth error model (distances in metres)."""

    sigma_at_1m: float = 0.004  # axial std at 1 m; scales with z^2
    edge_jump_m: float = 0.02  # a neighbour this much farther or nearer marks an edge
    edge_dropout: float = 0.6  # chance an edge pixel has no reading
    hole_rate: float = 0.002  # chance any pixel has no reading
    quantum_m: float = 0.001  # depth unit

    def apply(self, depth: NDArray[np.floating], rng: np.random.Generator) -> NDArray[np.float32]:
        """A noisy copy of ``depth`` (NaN = no reading, kept)."""
        z = np.asarray(depth, dtype=np.float64)
        valid = np.isfinite(z) & (z > 0)
        h, w = z.shape
        white = rng.standard_normal(((h + 1) // 2 + 1, (w + 1) // 2 + 1))
        # 2x2-block correlation: each pixel's noise is its block's, mixed with a fresh share.
        block = np.repeat(np.repeat(white, 2, axis=0), 2, axis=1)[:h, :w]
        noise = (0.8 * block + 0.6 * rng.standard_normal((h, w)))  # unit variance: 0.64 + 0.36
        noisy = z + self.sigma_at_1m * np.square(np.where(valid, z, 0.0)) * noise
        if self.quantum_m > 0:
            noisy = np.round(noisy / self.quantum_m) * self.quantum_m
        filled = np.where(valid, z, 1e3)  # the border of a hole counts as an edge too
        jump = np.zeros((h, w), dtype=bool)
        dz_y = np.abs(np.diff(filled, axis=0)) > self.edge_jump_m
        dz_x = np.abs(np.diff(filled, axis=1)) > self.edge_jump_m
        jump[1:] |= dz_y
        jump[:-1] |= dz_y
        jump[:, 1:] |= dz_x
        jump[:, :-1] |= dz_x
        lost = (jump & (rng.random((h, w)) < self.edge_dropout)) | (rng.random((h, w)) < self.hole_rate)
        return np.where(valid & ~lost, noisy, np.nan).astype(np.float32)


# Rough fits to published figures (see the module docstring), for scene files' ``depth_noise``.
PRESETS: dict[str, DepthNoise] = {
    "d435": DepthNoise(sigma_at_1m=0.004),
    "azure_kinect": DepthNoise(sigma_at_1m=0.0015, edge_dropout=0.4, hole_rate=0.001),
}
