"""One object of the library, as every other stage sees it."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

# How a model looks the same after rotation, for pose errors and registration.
#  none: no symmetry; box: 180-degree flips about each axis; cylinder: any angle
#  about the model z axis (plus a flip when ``flip`` is true); sphere: any rotation.
Symmetry = Literal["none", "box", "cylinder", "cylinder_flip", "sphere"]


@dataclass(frozen=True)
class ObjectEntry:
    """An object in the library.

    ``mesh_path``: visual mesh in metres, model frame with z up and the origin at
    the mesh's centre of its resting footprint (so the object stands on z = 0).
    ``collision_paths``: convex parts for physics (one per part; the mesh itself
    when it is convex). ``rgba``: the default colour; ``colours``: the colour names
    a speaker would use for it ("red"). ``synonyms_en`` / ``synonyms_zh``: other
    names ("dry erase pen", "白板笔").
    """

    name: str
    folder: Path
    mesh_path: Path
    collision_paths: tuple[Path, ...]
    category: str
    synonyms_en: tuple[str, ...] = ()
    synonyms_zh: tuple[str, ...] = ()
    colours: tuple[str, ...] = ()
    rgba: tuple[float, float, float, float] = (0.7, 0.7, 0.7, 1.0)
    mass: float = 0.1
    friction: float = 0.8
    symmetry: Symmetry = "none"
    extra: dict = field(default_factory=dict)
    # Added by the objects stage (optional): the object this is a size variant of
    # ("cup" for "cup_large"), the model-frame bounding-box size (x, y, z) in metres.
    variant_of: str | None = None
    extents: tuple[float, float, float] | None = None
    # Volume (m^3) of each collision part, in collision_paths order: add_object splits the mass by it.
    collision_volumes: tuple[float, ...] | None = None
    # (quat_wxyz model -> resting frame, probability), most probable first; empty when object.yaml has none.
    resting_poses: tuple[tuple[tuple[float, float, float, float], float], ...] = ()
    # A textured visual (OBJ with texture coordinates, model frame) and its image; None: drawn in ``rgba``.
    visual_path: Path | None = None
    texture_path: Path | None = None

    @property
    def textured(self) -> bool:
        return self.texture_path is not None

    @property
    def chinese_name(self) -> str:
        return self.synonyms_zh[0] if self.synonyms_zh else ""
