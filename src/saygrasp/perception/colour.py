"""Colour words judged in CIELAB, tolerant of shading.

A surface of reflectance ``c`` appears as about ``s * c`` under a light of
unknown strength ``s`` (plus highlights). So a pixel is compared with each
named colour at several brightness scales in linear RGB, and the distance is
measured in CIELAB with lightness counted at half weight (shading moves
lightness more than hue). The colour names are the project's one table
(``saygrasp.core.colours``): the same "red" in scene files, commands and here.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.colours import ALIASES, COLOURS
from saygrasp.perception.points import lab_to_linear_rgb, srgb_to_lab

SCALES = np.array([0.45, 0.55, 0.65, 0.75, 0.85, 1.0, 1.15, 1.3])
L_WEIGHT = 0.5
SIGMA_LAB = 14.0
# Brightness ratios between two lit sides of one surface (a bowl's inside against its outside):
# symmetric about 1, so either region may be the brighter one.
SHADING_RATIOS = np.geomspace(0.4, 2.5, 21)


def canonical(name: str) -> str | None:
    key = ALIASES.get(name.strip().lower(), name.strip().lower())
    return key if key in COLOURS else None


def _srgb_to_linear(c: NDArray) -> NDArray:
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def _linear_to_srgb(c: NDArray) -> NDArray:
    c = np.clip(c, 0.0, 1.0)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055)


def shading_distance(lab_a: NDArray, lab_b: NDArray) -> float:
    """Weighted Lab distance between two region colours after the best brightness ratio.

    Two pieces of one surface lit differently (a bowl's bright inside, its shaded
    outside) differ by a brightness scale in linear RGB, which moves lightness *and*
    chroma: (52.8, 75.1, 56.0) against (40.1, 60.9, 44.9) is 19 apart in plain
    weighted Lab and 0.5 here. Different hues stay apart (red against orange ~30).
    """
    lin = lab_to_linear_rgb(lab_a)
    scaled = srgb_to_lab(_linear_to_srgb(SHADING_RATIOS[:, None] * lin[None, :]))
    d = scaled - np.asarray(lab_b, dtype=float)
    d[:, 0] *= L_WEIGHT
    return float(np.sqrt((d * d).sum(axis=1)).min())


def prototype_lab(rgb: NDArray) -> NDArray[np.float64]:
    """(S, 3) CIELAB of one sRGB colour at every brightness scale."""
    lin = _srgb_to_linear(np.asarray(rgb, dtype=float)[:3])
    return srgb_to_lab(_linear_to_srgb(SCALES[:, None] * lin[None, :]))


NAMES: tuple[str, ...] = tuple(COLOURS)
_TABLE = np.stack([prototype_lab(np.array(COLOURS[n][:3])) for n in NAMES])  # (C, S, 3)


def _distance(lab: NDArray, protos: NDArray) -> NDArray[np.float64]:
    """(N,) smallest weighted Lab distance of (N, 3) pixels to (S, 3) scaled prototypes."""
    d = lab[:, None, :] - protos[None, :, :]
    d[..., 0] *= L_WEIGHT
    return np.sqrt((d * d).sum(axis=-1)).min(axis=1)


_FLAT = (_TABLE * np.array([L_WEIGHT, 1.0, 1.0])).reshape(-1, 3)  # (C * S, 3), lightness pre-weighted


def distances(lab: NDArray) -> NDArray[np.float64]:
    """(N, C) distance of each pixel to each named colour (columns in ``NAMES`` order)."""
    x = np.asarray(lab, dtype=float).reshape(-1, 3) * np.array([L_WEIGHT, 1.0, 1.0])
    # All colours and scales at once: |x - p|^2 = |x|^2 + |p|^2 - 2 x.p
    d2 = (x * x).sum(1)[:, None] + (_FLAT * _FLAT).sum(1)[None, :] - 2.0 * x @ _FLAT.T
    d2 = d2.reshape(len(x), len(NAMES), len(SCALES)).min(axis=2)
    return np.sqrt(np.maximum(d2, 0.0))


def classify(lab: NDArray) -> NDArray[np.int64]:
    """Index into ``NAMES`` of each pixel's nearest colour name."""
    return np.argmin(distances(lab), axis=1)


def classify_rgb8(rgb8: NDArray[np.uint8]) -> NDArray[np.int64]:
    """``classify`` of (N, 3) uint8 sRGB pixels, computed once per distinct colour (shaded surfaces repeat a lot)."""
    px = np.asarray(rgb8, dtype=np.uint8).reshape(-1, 3)
    key = (px[:, 0].astype(np.int32) << 16) | (px[:, 1].astype(np.int32) << 8) | px[:, 2]
    uniq, inverse = np.unique(key, return_inverse=True)
    u8 = np.stack([(uniq >> 16) & 255, (uniq >> 8) & 255, uniq & 255], axis=1).astype(np.uint8)
    return classify(srgb_to_lab(u8))[inverse.ravel()]


def similarity_to_rgb(lab: NDArray, rgb: NDArray) -> NDArray[np.float64]:
    """(N,) similarity in [0, 1] of pixels to a reflectance colour given as sRGB."""
    d = _distance(np.asarray(lab, dtype=float).reshape(-1, 3), prototype_lab(rgb))
    return np.exp(-0.5 * (d / SIGMA_LAB) ** 2)


def name_probabilities(lab: NDArray) -> NDArray[np.float64]:
    """(N, C) soft assignment of pixels to colour names (rows sum to 1)."""
    d = distances(lab)
    logits = -0.5 * (d / SIGMA_LAB) ** 2
    logits -= logits.max(axis=1, keepdims=True)
    p = np.exp(logits)
    return p / p.sum(axis=1, keepdims=True)
