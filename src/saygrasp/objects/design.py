"""What an object design function returns: its mesh in metres, resting pose (z up, standing on
z = 0), its collision parts when known, and its object.yaml fields."""

from __future__ import annotations

from dataclasses import dataclass

import trimesh


@dataclass
class Built:
    """What an object function returns: mesh (+ parts when known) and its object.yaml fields."""

    mesh: trimesh.Trimesh
    info: dict
    parts: list[trimesh.Trimesh] | None = None  # None: hull or CoACD, per ``decomposition``
    decomposition: str = "hull"
    threshold: float = 0.05
    max_parts: int = 12


def info(category: str, en: list[str], zh: list[str], colours: list[str], rgba: tuple[float, float, float, float],
         mass: float, friction: float, symmetry: str, variant_of: str | None = None) -> dict:
    """object.yaml fields (docs/object_format.md); ``en``/``zh`` are the English and Chinese synonyms."""
    info = dict(category=category, synonyms_en=en, synonyms_zh=zh, colours=colours,
                rgba=[round(float(v), 3) for v in rgba], mass=mass, friction=friction, symmetry=symmetry)
    if variant_of:
        info["variant_of"] = variant_of
    return info
