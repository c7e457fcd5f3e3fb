"""``object.yaml``: the pydantic model of one object folder's description.

See docs/object_format.md for the format with an example.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, Strict, StringConstraints, ValidationError, field_validator

from saygrasp.core.safe_yaml import YamlInputError, load_yaml, read_text_capped
from saygrasp.core.errors import ObjectLibraryError
from saygrasp.core.colours import ALIASES, COLOURS

MESH_SUFFIXES = (".obj", ".stl", ".ply", ".glb")
# Which way is up in the file; the loader rotates it to +z.
UpAxis = Literal["+z", "-z", "+y", "-y", "+x", "-x"]
# As in scene files: a YAML `true` or "0.5" is not a number, 3.0 is not a count; NaN and infinity are refused for
# every float field by the model's allow_inf_nan=False.
Real = Annotated[float, Strict()]
Int = Annotated[int, Strict()]
Text = Annotated[str, StringConstraints(min_length=1, max_length=200, pattern=r"^[^\x00-\x1f\x7f]+$")]
# object.yaml is a few hundred bytes; the cap only stops a wrong file from being read whole.
MAX_OBJECT_YAML_BYTES = 100_000


class RestingPoseSpec(BaseModel):
    """A way the object rests on a plane: the rotation from the model frame to the resting frame (z up)."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    quat_wxyz: tuple[Real, Real, Real, Real]
    probability: Real = Field(gt=0.0, le=1.0)

    @field_validator("quat_wxyz")
    @classmethod
    def _unit(cls, value):
        if abs(sum(v * v for v in value) - 1.0) > 1e-3:
            raise ValueError("quat_wxyz must be a unit quaternion")
        return value


class ObjectSpec(BaseModel):
    """The fields of object.yaml. Units: kilograms, metres."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    name: str = Field(pattern=r"^[a-z0-9][a-z0-9_\-]*$", max_length=64)
    category: Text
    synonyms_en: list[Text] = Field(default=[], max_length=100)
    synonyms_zh: list[Text] = Field(default=[], max_length=100)
    colours: list[Text] = Field(min_length=1, max_length=20)
    mass: Real = Field(gt=0.0, le=50.0)
    friction: Real = Field(gt=0.0, le=3.0)
    symmetry: Literal["none", "box", "cylinder", "cylinder_flip", "sphere"] = "none"
    rgba: tuple[Real, Real, Real, Real] | None = None
    mesh: Text | None = None
    up_axis: UpAxis = "+z"
    # Pre-computed convex parts (paths relative to the folder); computed and cached when absent.
    collision: list[Text] | None = Field(default=None, max_length=256)
    # How collision parts are made when absent: hull for (nearly) convex meshes, coacd otherwise.
    decomposition: Literal["auto", "hull", "coacd"] = "auto"
    coacd_threshold: Real = Field(default=0.05, gt=0.0, le=1.0)
    max_parts: Int = Field(default=12, ge=1, le=64)
    # Stable resting poses, most probable first (written by `saygrasp objects add`).
    resting_poses: list[RestingPoseSpec] | None = Field(default=None, max_length=32)
    # Size variants ("cup_large") name the object they are a bigger/smaller copy of.
    variant_of: Text | None = None
    # What the simulator draws instead of the plain-coloured mesh (written by `saygrasp objects add` and the
    # generator, objects/appearance.py): an OBJ with texture coordinates in the model frame, and its PNG.
    visual: Text | None = None
    texture: Text | None = None

    @field_validator("colours")
    @classmethod
    def _known_colours(cls, value: list[str]) -> list[str]:
        out = []
        for colour in value:
            key = ALIASES.get(colour.strip().lower(), colour.strip().lower())
            if key not in COLOURS:
                raise ValueError(f"unknown colour {colour!r}; known: {', '.join(COLOURS)}")
            out.append(key)
        return out

    @field_validator("rgba")
    @classmethod
    def _rgba_range(cls, value):
        if value is not None and any(not 0.0 <= v <= 1.0 for v in value):
            raise ValueError("rgba values must lie in [0, 1]")
        return value

    @field_validator("visual", "texture")
    @classmethod
    def _drawn_suffix(cls, value, info):
        wanted = {"visual": (".obj", "an .obj with texture coordinates"), "texture": (".png", "a .png image")}
        suffix, what = wanted[info.field_name]
        if value is not None and Path(value).suffix.lower() != suffix:
            raise ValueError(f"{info.field_name} must be {what}, got {value!r}")
        return value

    @field_validator("mesh")
    @classmethod
    def _mesh_suffix(cls, value):
        if value is not None and Path(value).suffix.lower() not in MESH_SUFFIXES:
            raise ValueError(f"mesh must be one of {', '.join(MESH_SUFFIXES)}, got {value!r}")
        return value


def load_object_yaml(path: Path) -> ObjectSpec:
    """Parse and validate ``path``; ObjectLibraryError names the file, the field and the fix."""
    if not path.exists():
        raise ObjectLibraryError(
            f"{path.parent} has no object.yaml",
            f"add {path} with at least name, category, colours, mass and friction (see docs/object_format.md)",
        )
    try:
        # Folders, unreadable, oversized and non-UTF-8 files, duplicate keys, alias bombs and tags are refused.
        _, data = load_yaml(read_text_capped(path, MAX_OBJECT_YAML_BYTES, what="object.yaml"))
    except YamlInputError as err:
        where = f" (line {err.line})" if err.line else ""
        raise ObjectLibraryError(f"{path}{where}: {err.problem}", err.fix) from None
    if not isinstance(data, dict):
        raise ObjectLibraryError(
            f"{path} does not hold a mapping of fields (got {type(data).__name__})",
            "write it as 'field: value' lines, e.g. 'name: apple'",
        )
    try:
        return ObjectSpec.model_validate(data)
    except ValidationError as err:
        first = err.errors()[0]
        field = ".".join(str(p) for p in first["loc"]) or "(top level)"
        msg = first["msg"]
        if first["type"] not in ("missing", "extra_forbidden"):
            text = repr(first["input"])
            msg = f"{msg}, got {text if len(text) <= 40 else text[:37] + '...'}"
        if first["type"] == "extra_forbidden":
            fix = f"remove field {field!r} or check its spelling; allowed fields: {', '.join(ObjectSpec.model_fields)}"
        elif first["type"] == "missing":
            fix = f"add the field {field!r} (see docs/object_format.md)"
        else:
            fix = f"correct the value of {field!r}"
        more = f" (and {len(err.errors()) - 1} more problems)" if len(err.errors()) > 1 else ""
        raise ObjectLibraryError(
            f"{path}: field {field!r}: {msg}{more}",
            fix,
        ) from None
