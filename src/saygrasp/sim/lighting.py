"""Lighting drawn per episode, for benchmarks that should not see one light setting only.

The default scene lights (``sim.scene.Scene.lights``): a key light from the speaker's side and a fill
light from above. ``varied_lights(rng)`` keeps that arrangement and draws each light's strength and
direction around it, and a little ambient light, within what a room with windows and ceiling lamps
gives: the key light's azimuth within 60 degrees of the default, its elevation 25-65 degrees, the
strengths so that the lit side of an object is never over-exposed (the lights sum to at most about 1,
as textures need, objects/appearance.py).
"""

from __future__ import annotations

import numpy as np

KEY_DIFFUSE = (0.3, 0.55)  # default 0.45
FILL_DIFFUSE = (0.1, 0.3)  # default 0.25
AMBIENT = (0.0, 0.08)  # default 0
KEY_AZIMUTH_DEG = (-60.0, 60.0)  # about the default key light's, which shines from +x (the speaker's side)
KEY_ELEVATION_DEG = (25.0, 65.0)  # default about 40
FILL_TILT_DEG = 25.0  # the fill light leans at most this far from straight down
DEFAULT_KEY_AZIMUTH = np.degrees(np.arctan2(-0.25, 0.7))  # of the default key light's direction, reversed


def _direction(azimuth_deg: float, elevation_deg: float) -> list[float]:
    """Unit vector the light shines along, from a source at that azimuth and elevation."""
    az, el = np.radians(azimuth_deg), np.radians(elevation_deg)
    towards_source = np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
    return [round(float(v), 4) for v in -towards_source]


def varied_lights(rng: np.random.Generator) -> list[dict]:
    """Scene ``lights`` entries: a key light and a fill light drawn around the defaults."""
    key_az = DEFAULT_KEY_AZIMUTH + rng.uniform(*KEY_AZIMUTH_DEG)
    key_el = rng.uniform(*KEY_ELEVATION_DEG)
    fill_az, fill_tilt = rng.uniform(0.0, 360.0), rng.uniform(0.0, FILL_TILT_DEG)
    ambient = round(float(rng.uniform(*AMBIENT)), 3)
    key = {"position": [0.5 + 1.3 * float(np.cos(np.radians(key_az))), 1.3 * float(np.sin(np.radians(key_az))), 1.6],
           "direction": _direction(key_az, key_el), "diffuse": round(float(rng.uniform(*KEY_DIFFUSE)), 3),
           "ambient": ambient}
    fill = {"position": [0.5, 0.0, 2.0], "direction": _direction(fill_az, 90.0 - fill_tilt),
            "diffuse": round(float(rng.uniform(*FILL_DIFFUSE)), 3)}
    return [key, fill]
