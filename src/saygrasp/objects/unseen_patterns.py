"""How a generated object is painted: one colour, or its colour with an accent in a pattern.

A pattern is a function from surface points (model frame) to colour, baked into a texture by
``objects/appearance.py``, as a user's textured mesh is. The object's colour stays the one a speaker
names: the accent covers at most ``MAX_ACCENT_SHARE`` of the surface as a person or a camera sees it
from above the table (``seen_weights``: area as seen from 50 degrees up, all round), so "the red gizmo"
still looks mostly red. Kinds: ``band`` (a ring around it at some height), ``stripes`` (parallel bands along a
random direction), ``spots`` (discs where spheres cut the surface), ``cap`` (its top in the accent).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh
from numpy.typing import NDArray

from saygrasp.core.colours import COLOURS
from saygrasp.objects.appearance import ColourAt, seen_weights
from saygrasp.objects.mesh_traits import MIN_COLOUR_SHARE

KINDS = ("plain", "band", "stripes", "spots", "cap")
KIND_WEIGHTS = (0.4, 0.15, 0.15, 0.15, 0.15)  # 60 % of generated objects are multi-coloured
MAX_ACCENT_SHARE = 0.35  # of the surface area as seen (seen_weights)
MIN_ACCENT_SHARE = 0.08  # less is hardly seen: the object is drawn plain instead
TRIES = 6  # a pattern covering too much or too little is drawn again, thinner or thicker
SHARE_SAMPLES = 4000


@dataclass(frozen=True)
class Paint:
    """The colour names an object's surface shows, by area (main first), and its pattern (None: plain)."""

    colours: tuple[str, ...]
    kind: str
    colour_at: ColourAt | None
    accent_share: float = 0.0


def pattern_kind(seed: int, main: str) -> tuple[str, str | None]:
    """(kind, accent colour) of a seed, from its own random stream (no mesh needed)."""
    rng = np.random.default_rng([seed, 3])
    kind = str(rng.choice(KINDS, p=KIND_WEIGHTS))
    others = [c for c in COLOURS if c != main]
    accent = others[int(rng.integers(len(others)))]
    return kind, (None if kind == "plain" else accent)


def _accent_mask(kind: str, points: NDArray[np.float64], lo: NDArray, hi: NDArray, scale: float,
                 params: dict) -> NDArray[np.bool_]:
    size = hi - lo
    if kind == "band":
        z = (points[:, 2] - lo[2]) / max(size[2], 1e-9)
        return np.abs(z - params["centre"]) < 0.5 * params["width"] * scale
    if kind == "stripes":
        phase = (points @ params["direction"]) / params["period"]
        return (phase - np.floor(phase)) < params["duty"] * scale
    if kind == "spots":
        d = np.linalg.norm(points[:, None, :] - params["centres"][None], axis=2)
        return (d < params["radius"] * np.sqrt(scale)).any(axis=1)
    if kind == "cap":
        return points[:, 2] > hi[2] - params["depth"] * scale * size[2]
    raise ValueError(f"unknown pattern {kind!r}")


def _parameters(kind: str, rng: np.random.Generator, mesh: trimesh.Trimesh) -> dict:
    size = mesh.extents
    if kind == "band":
        return {"centre": rng.uniform(0.3, 0.7), "width": rng.uniform(0.15, 0.35)}
    if kind == "stripes":
        direction = rng.normal(size=3)
        return {"direction": direction / np.linalg.norm(direction), "period": rng.uniform(0.2, 0.45) * size.max(),
                "duty": rng.uniform(0.25, 0.4)}
    if kind == "spots":
        centres, _ = trimesh.sample.sample_surface(mesh, int(rng.integers(3, 7)), seed=int(rng.integers(2**31)))
        return {"centres": np.asarray(centres), "radius": rng.uniform(0.12, 0.2) * size.min()}
    return {"depth": rng.uniform(0.15, 0.3)}  # cap


def paint(seed: int, main: str, mesh: trimesh.Trimesh) -> Paint:
    """The seed's paint on its final mesh: the pattern scaled until its accent covers between
    ``MIN_ACCENT_SHARE`` and ``MAX_ACCENT_SHARE`` of the surface (plain when no scale does)."""
    kind, accent = pattern_kind(seed, main)
    if accent is None:
        return Paint((main,), "plain", None)
    rng = np.random.default_rng([seed, 4])
    params = _parameters(kind, rng, mesh)
    lo, hi = mesh.bounds
    samples, face = trimesh.sample.sample_surface(mesh, SHARE_SAMPLES, seed=seed % (2**31))
    seen = seen_weights(np.asarray(mesh.face_normals)[face])
    scale = 1.0
    for _ in range(TRIES):
        share = float((_accent_mask(kind, samples, lo, hi, scale, params) * seen).sum() / seen.sum())
        if MIN_ACCENT_SHARE <= share <= MAX_ACCENT_SHARE:
            break
        scale *= 0.6 if share > MAX_ACCENT_SHARE else 1.6
    else:
        return Paint((main,), "plain", None)
    main_rgb, accent_rgb = np.asarray(COLOURS[main][:3]), np.asarray(COLOURS[accent][:3])

    def colour_at(points: NDArray[np.float64]) -> NDArray[np.float64]:
        mask = _accent_mask(kind, np.asarray(points, dtype=float), lo, hi, scale, params)
        return np.where(mask[:, None], accent_rgb[None], main_rgb[None])

    # The accent is one of its colours where a user mesh's would be listed too (objects add).
    return Paint((main, accent) if share >= MIN_COLOUR_SHARE else (main,), kind, colour_at, share)
