"""Scene files: a YAML description of a tabletop world, validated with pydantic.

The format is documented in ``docs/scene_format.md``. ``load_scene`` parses a
file, checks its structure (types, unknown fields) and then its meaning
(library names, mesh paths, objects inside each other or off the table,
cameras that do not see the table). Every problem is reported as
``FILE:LINE: field.path: message. Fix: ...``: pydantic locations are mapped
back to YAML lines through the node marks of ``yaml.compose``.
"""

from __future__ import annotations

import difflib
import logging
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal

import numpy as np
import yaml
from pydantic import (AfterValidator, BaseModel, ConfigDict, Field, PrivateAttr, StrictBool, StringConstraints,
                      ValidationError, field_validator, model_validator)
from pydantic import Strict as _StrictType

from saygrasp.core.limits import MAX_SEED
from saygrasp.core.safe_yaml import MAX_YAML_BYTES, YamlInputError, load_yaml, read_text_capped
from saygrasp.core.transforms import look_at, make_transform, quat_wxyz_to_matrix, rot_z
from saygrasp.core.errors import SaygraspError, SceneError
from saygrasp.core.colours import colour_rgba

if TYPE_CHECKING:
    from saygrasp.objects.library import ObjectLibrary

log = logging.getLogger(__name__)

# Validators put their fix after this marker; the error reporter splits it off.
_FIX_SEP = " |fix| "


def _colour(v: Any) -> Any:
    """A colour name or 3-4 numbers in [0, 1]: one check, so a bad colour gives one message, not one per type tried."""
    if isinstance(v, str) or (isinstance(v, list) and all(isinstance(c, (int, float)) and not isinstance(c, bool) for c in v)):
        try:
            colour_rgba(v)  # also refuses NaN and infinity: they are not in [0, 1]
        except SceneError as err:
            raise ValueError(f"{err.problem}{_FIX_SEP}{err.fix}") from None
        return v if isinstance(v, str) else [float(c) for c in v]
    raise ValueError(f"colour must be a colour name or a list of 3-4 numbers in [0, 1], not {_short(v)}"
                     f"{_FIX_SEP}write e.g. colour: red or colour: [0.8, 0.1, 0.1, 1]")


def _short(v: Any) -> str:
    text = repr(v)
    return text if len(text) <= 40 else text[:37] + "..."


# Every number in a scene file goes through one of these types. Finiteness needs no type: the base model's
# ``allow_inf_nan=False`` refuses NaN and infinity in every float field, present and future. ``Strict`` refuses
# YAML's `true`/`yes` and quoted strings where a number belongs (pydantic would read them as 1.0 and 0.5), and
# floats where a whole number belongs. The bounds keep every later computation finite: nothing on a tabletop is
# 100 m away, and 1e300 would overflow footprints and projections into NaN.
Real = Annotated[float, _StrictType()]
Metres = Annotated[float, _StrictType(), Field(ge=-100.0, le=100.0)]
Degrees = Annotated[float, _StrictType(), Field(ge=-360.0, le=360.0)]
Component = Annotated[float, _StrictType(), Field(ge=-1000.0, le=1000.0)]  # quaternion / direction entries
Int = Annotated[int, _StrictType()]
Vec3 = tuple[Metres, Metres, Metres]
Colour = Annotated[Any, AfterValidator(_colour)]
# Names end up in MuJoCo models, file names and messages: one line of printable text.
Name = Annotated[str, StringConstraints(min_length=1, max_length=100, pattern=r"^[^\x00-\x1f\x7f]+$")]
# Instance names become MuJoCo body names beside the world's own, which are "world", "table" and "/"-namespaced
# ("table/top", "robot/link0"): a user name without "/" that is not one of the two can never collide with them.
_RESERVED_NAMES = {"world", "table"}


def _instance_name(v: str) -> str:
    if "/" in v or v.strip().lower() in _RESERVED_NAMES:
        raise ValueError(f"instance name {v!r} is taken by the world or contains '/'"
                         f"{_FIX_SEP}choose another name, without '/' and other than {', '.join(sorted(_RESERVED_NAMES))}")
    return v


InstanceName = Annotated[Name, AfterValidator(_instance_name)]
MeshPath = Annotated[str, StringConstraints(min_length=1, max_length=4096, pattern=r"^[^\x00-\x1f\x7f]+$")]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


def _check_quat(v: list[float] | None) -> list[float] | None:
    if v is not None:
        if len(v) != 4 or np.linalg.norm(v) < 1e-9:
            raise ValueError("quat_wxyz must be 4 numbers (w, x, y, z), not all zero")
    return v


class RobotSpec(_Strict):
    """The arm. Its base stands on the table top at ``position`` (default: world origin, facing +x)."""

    name: Literal["panda", "ur5e"] = "panda"
    position: Vec3 = (0.0, 0.0, 0.0)
    yaw_deg: Degrees = 0.0

    @property
    def T_world_base(self) -> np.ndarray:
        return make_transform(rot_z(np.deg2rad(self.yaw_deg)), self.position)


class TableSpec(_Strict):
    """A box table. ``height`` is the z of the top surface; ``size`` its x and y extent in metres."""

    size: tuple[Real, Real] = (1.1, 1.2)
    center: tuple[Metres, Metres] = (0.35, 0.0)
    height: Metres = 0.0
    thickness: Real = Field(default=0.04, gt=0.0, le=1.0)
    leg_height: Real = Field(default=0.72, ge=0.0, le=3.0)
    colour: Colour = Field(default_factory=lambda: [0.62, 0.50, 0.38, 1.0])

    @field_validator("size")
    @classmethod
    def _positive(cls, v: tuple[float, float]) -> tuple[float, float]:
        if min(v) <= 0.05 or max(v) > 20.0:
            raise ValueError("table size must be two lengths in metres, each larger than 0.05 and at most 20")
        return v

    def contains_xy(self, xy: np.ndarray, margin: float = 0.0) -> np.ndarray:
        """Which (N, 2) points lie on the top, at least ``margin`` from its edge."""
        half = np.array(self.size) / 2.0 - margin
        return np.all(np.abs(np.asarray(xy) - np.array(self.center)) <= half, axis=-1)


class CameraSpec(_Strict):
    """A pinhole camera: position and either ``look_at`` or ``quat_wxyz``.

    ``quat_wxyz`` is the rotation of the OpenCV camera frame (x right, y down,
    z forward) in the world. ``fovy_deg`` is the vertical field of view.
    """

    name: Name = "front"
    position: Vec3 = (1.2, 0.0, 0.75)
    look_at: Vec3 | None = None
    quat_wxyz: list[Component] | None = None
    fovy_deg: Real = Field(default=45.0, gt=5.0, lt=170.0)
    width: Int = Field(default=640, ge=16, le=4096)
    height: Int = Field(default=480, ge=16, le=4096)
    # A real camera's depth errors (sim/depth_noise.py); None = MuJoCo's exact depth.
    depth_noise: Literal["d435", "azure_kinect"] | None = None

    _q = field_validator("quat_wxyz")(_check_quat)

    @model_validator(mode="after")
    def _one_orientation(self) -> "CameraSpec":
        if self.look_at is not None and self.quat_wxyz is not None:
            raise ValueError("give either look_at or quat_wxyz, not both")
        if self.look_at is not None and np.linalg.norm(np.subtract(self.look_at, self.position)) < 1e-6:
            raise ValueError("look_at is the camera position itself")
        return self

    @property
    def T_world_cam(self) -> np.ndarray:
        """OpenCV camera pose in the world (default: looking at (0.5, 0, 0))."""
        if self.quat_wxyz is not None:
            return make_transform(quat_wxyz_to_matrix(self.quat_wxyz), self.position)
        target = self.look_at if self.look_at is not None else (0.5, 0.0, 0.0)
        return look_at(self.position, target)


class LightSpec(_Strict):
    """A light; directional lights shine along ``direction`` from infinitely far away."""

    position: Vec3 = (0.6, 0.0, 2.0)
    direction: tuple[Component, Component, Component] = (0.0, 0.0, -1.0)
    directional: StrictBool = True
    diffuse: Real = Field(default=0.6, ge=0.0, le=2.0)
    specular: Real = Field(default=0.1, ge=0.0, le=2.0)
    ambient: Real = Field(default=0.0, ge=0.0, le=2.0)

    @field_validator("direction")
    @classmethod
    def _nonzero(cls, v: tuple[float, float, float]) -> tuple[float, float, float]:
        if np.linalg.norm(v) < 1e-9:
            raise ValueError("a light's direction must not be (0, 0, 0)")
        return v


class ObjectSpec(_Strict):
    """One object: a library ``name`` or a user ``mesh`` path, optionally posed.

    With no ``position`` the scene's placement rule puts it on the table.
    ``position`` may be (x, y): the object then rests on the table top.
    """

    name: Name | None = None
    mesh: MeshPath | None = None
    instance: InstanceName | None = None
    colour: Colour | None = None
    position: list[Metres] | None = None
    yaw_deg: Degrees | None = None
    quat_wxyz: list[Component] | None = None

    _q = field_validator("quat_wxyz")(_check_quat)

    @field_validator("position")
    @classmethod
    def _xy_or_xyz(cls, v: list[float] | None) -> list[float] | None:
        if v is not None and len(v) not in (2, 3):
            raise ValueError("position must be [x, y] (resting on the table) or [x, y, z] in metres")
        return v

    @model_validator(mode="after")
    def _consistent(self) -> "ObjectSpec":
        if (self.name is None) == (self.mesh is None):
            raise ValueError("give exactly one of name (a library object) or mesh (a path to a mesh file or folder)")
        if self.yaw_deg is not None and self.quat_wxyz is not None:
            raise ValueError("give either yaw_deg or quat_wxyz, not both")
        if self.position is None and (self.yaw_deg is not None or self.quat_wxyz is not None):
            raise ValueError("an orientation without a position: add position, or drop the orientation")
        return self

    @property
    def posed(self) -> bool:
        return self.position is not None

    def rotation(self) -> np.ndarray:
        if self.quat_wxyz is not None:
            return quat_wxyz_to_matrix(self.quat_wxyz)
        return rot_z(np.deg2rad(self.yaw_deg or 0.0))


class PlacementSpec(_Strict):
    """A seeded placement rule for the objects that have no position.

    ``count`` larger than the listed unposed objects adds random library
    objects. ``region`` is [x_min, y_min, x_max, y_max] on the table top.
    ``target`` (occluded only) names the object to hide: an instance or library name.
    """

    layout: Literal["packed", "pile", "occluded"] = "packed"
    # numpy's Generator takes any non-negative int, but seeds are shown, stored and passed on as 32-bit values.
    seed: Int = Field(default=0, ge=0, le=MAX_SEED)
    count: Int | None = Field(default=None, ge=1, le=40)
    region: tuple[Metres, Metres, Metres, Metres] = (0.3, -0.35, 0.7, 0.35)
    target: Name | None = None
    camera: Name | None = None

    @field_validator("region")
    @classmethod
    def _region(cls, v: tuple[float, float, float, float]) -> tuple[float, float, float, float]:
        if v[2] - v[0] < 0.05 or v[3] - v[1] < 0.05:
            raise ValueError("region must be [x_min, y_min, x_max, y_max] with x_max > x_min and y_max > y_min")
        return v


class Scene(_Strict):
    """A whole scene file. ``robot: null`` builds a world without an arm."""

    robot: RobotSpec | None = Field(default_factory=RobotSpec)
    table: TableSpec = Field(default_factory=TableSpec)
    cameras: list[CameraSpec] = Field(default_factory=lambda: [CameraSpec(look_at=(0.5, 0.0, 0.0))], max_length=16)
    lights: list[LightSpec] = Field(
        default_factory=lambda: [
            # Key light from the speaker's side (lights the faces the camera sees), fill light from above.
            LightSpec(position=(1.8, -0.5, 1.6), direction=(-0.7, 0.25, -0.65), diffuse=0.45),
            LightSpec(position=(0.5, 0.3, 2.0), direction=(0.0, -0.1, -1.0), diffuse=0.25),
        ],
        max_length=8,
    )
    # More than a table holds; the overlap check is quadratic in it.
    objects: list[ObjectSpec] = Field(default_factory=list, max_length=100)
    placement: PlacementSpec | None = None

    # Where the file came from, for relative mesh paths and error lines.
    _path: Path | None = PrivateAttr(default=None)
    _root: Any = PrivateAttr(default=None)

    @field_validator("cameras")
    @classmethod
    def _unique_cameras(cls, v: list[CameraSpec]) -> list[CameraSpec]:
        if not v:
            raise ValueError("at least one camera is needed")
        names = [c.name for c in v]
        dup = {n for n in names if names.count(n) > 1}
        if dup:
            raise ValueError(f"camera names must be unique; repeated: {', '.join(sorted(dup))}")
        return v

    @property
    def path(self) -> Path | None:
        return self._path

    @property
    def base_dir(self) -> Path:
        return self._path.parent if self._path else Path.cwd()

    def camera(self, name: str | None = None) -> CameraSpec:
        if name is None:
            return self.cameras[0]
        for c in self.cameras:
            if c.name == name:
                return c
        raise SceneError(f"no camera named {name!r} in the scene", f"use one of {', '.join(c.name for c in self.cameras)}")

    def line_of(self, loc: tuple[Any, ...]) -> int | None:
        return _line_of(self._root, loc)


@dataclass(frozen=True)
class SceneIssue:
    """One problem in a scene file."""

    file: str
    line: int | None
    field: str
    message: str
    fix: str

    def __str__(self) -> str:
        where = f"{self.file}:{self.line}" if self.line else self.file
        fld = f" {self.field}:" if self.field else ""
        return f"{where}:{fld} {self.message}. Fix: {self.fix}"


def _issues_error(issues: list[SceneIssue]) -> SceneError:
    first = issues[0]
    more = f" (and {len(issues) - 1} more problem(s), listed below)" if len(issues) > 1 else ""
    where = f"{first.file}:{first.line}" if first.line else first.file
    err = SceneError(f"{where}: {first.field}: {first.message}{more}", first.fix)
    err.issues = issues  # type: ignore[attr-defined]
    # The CLI prints notes under the error: every command that loads a scene shows every problem, not the first.
    for issue in issues[1:]:
        err.add_note(str(issue))
    return err


# --------------------------------------------------------------------------- yaml lines


def _line_of(node: Any, loc: tuple[Any, ...]) -> int | None:
    """1-based line of the YAML node at pydantic location ``loc`` (deepest node found)."""
    if node is None:
        return None
    line = node.start_mark.line + 1
    for key in loc:
        if isinstance(node, yaml.MappingNode):
            for k, v in node.value:
                if k.value == key:
                    # An unknown key points at the key itself; values at their value.
                    node, line = v, v.start_mark.line + 1
                    break
            else:
                return line
        elif isinstance(node, yaml.SequenceNode) and isinstance(key, int) and key < len(node.value):
            node = node.value[key]
            line = node.start_mark.line + 1
        else:
            return line
    return line


def _key_line(node: Any, loc: tuple[Any, ...]) -> int | None:
    """Line of the key (not the value) for the last element of ``loc``."""
    parent = loc[:-1]
    n = node
    for key in parent:
        if isinstance(n, yaml.MappingNode):
            n = next((v for k, v in n.value if k.value == key), None)
        elif isinstance(n, yaml.SequenceNode) and isinstance(key, int) and key < len(n.value):
            n = n.value[key]
        else:
            n = None
        if n is None:
            return _line_of(node, loc)
    if isinstance(n, yaml.MappingNode):
        for k, _ in n.value:
            if k.value == loc[-1]:
                return k.start_mark.line + 1
    return _line_of(node, loc)


_FIXES = {
    "extra_forbidden": "remove it or check its spelling against docs/scene_format.md",
    "missing": "add this field",
    "literal_error": "use one of the allowed values",
    "finite_number": "write a finite number (not .nan or .inf)",
    "float_type": "write a plain number (no quotes, not true/false)",
    "int_type": "write a whole number without a decimal point (no quotes, not true/false)",
    "bool_type": "write true or false",
    "string_type": "write text (a name), not a number or list",
    "string_pattern_mismatch": "use one line of printable text",
    "greater_than": "use a larger value (see docs/scene_format.md for the range)",
    "greater_than_equal": "use a larger value (see docs/scene_format.md for the range)",
    "less_than": "use a smaller value (see docs/scene_format.md for the range)",
    "less_than_equal": "use a smaller value (see docs/scene_format.md for the range)",
    "too_long": "use fewer entries",
    "too_short": "add the missing entries",
    "tuple_type": "write a list like [0.5, 0.0, 0.1]",
    "list_type": "write a list like [0.5, 0.0, 0.1]",
    "model_type": "write a mapping (key: value lines)",
    "dict_type": "write a mapping (key: value lines)",
}
# Types whose message is clearer with the value that was given.
_ECHO_INPUT = {"finite_number", "float_type", "int_type", "bool_type", "string_type", "greater_than", "greater_than_equal",
               "less_than", "less_than_equal", "float_parsing", "int_parsing", "int_from_float"}


def _pydantic_issues(err: ValidationError, root: Any, file: str) -> list[SceneIssue]:
    issues = []
    for e in err.errors():
        loc = tuple(p for p in e["loc"] if not (isinstance(p, str) and p.startswith(("function-", "tagged-"))))
        # Union branches (e.g. "str" / "list[float]") add type names to loc; drop them.
        clean = tuple(p for i, p in enumerate(loc) if isinstance(p, int) or p in _known_fields() or (i == len(loc) - 1 and e["type"] == "extra_forbidden"))
        line = _key_line(root, clean) if e["type"] == "extra_forbidden" else _line_of(root, clean)
        msg = e["msg"].removeprefix("Value error, ")
        if e["type"] in _ECHO_INPUT:
            msg = f"{msg}, got {_short(e['input'])}"
        own_fix = None
        if _FIX_SEP in msg:
            msg, own_fix = msg.split(_FIX_SEP, 1)
        if e["type"] == "extra_forbidden":
            msg = f"unknown field {clean[-1]!r}" if clean else "unknown field"
            close = difflib.get_close_matches(str(clean[-1]), sorted(_known_fields()), n=1) if clean else []
            fix = f"did you mean {close[0]!r}? Otherwise remove it" if close else _FIXES["extra_forbidden"]
        else:
            fix = own_fix or _FIXES.get(e["type"], "see docs/scene_format.md for the field's type and range")
        issues.append(SceneIssue(file, line, ".".join(str(p) for p in clean), msg, fix))
    return issues


def _known_fields() -> set[str]:
    names: set[str] = set()
    for m in (Scene, RobotSpec, TableSpec, CameraSpec, LightSpec, ObjectSpec, PlacementSpec):
        names.update(m.model_fields)
    return names


# --------------------------------------------------------------------------- loading


def parse_scene(text: str, file: str = "<scene>", path: Path | None = None) -> Scene:
    """Parse and structurally validate scene YAML (no library checks)."""
    if len(text) > MAX_YAML_BYTES:
        raise _issues_error([SceneIssue(file, None, "", f"scene text is longer than {MAX_YAML_BYTES // 1000} kB",
                                        "a scene file is a short text file; check that this is the right file")])
    try:
        # Duplicate keys, alias bombs, deep nesting and tags are refused here, with their line.
        root, data = load_yaml(text)
    except YamlInputError as err:
        raise _issues_error([SceneIssue(file, err.line, "", err.problem, err.fix)]) from None
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise _issues_error([SceneIssue(file, 1, "", "a scene file must be a mapping (key: value lines)", "see docs/scene_format.md for an example")])
    try:
        scene = Scene.model_validate(data)
    except ValidationError as err:
        raise _issues_error(_pydantic_issues(err, root, file)) from None
    scene._path = path
    scene._root = root
    return scene


def load_scene(path: str | Path, library: "ObjectLibrary | None" = None, check: bool = True) -> Scene:
    """Read a scene file; with ``check`` also validate it against the library and geometry.

    Raises ``SceneError`` naming the first problem (``err.issues`` holds all).
    ``library`` defaults to the built-in object library.
    """
    path = Path(path)
    scene, issues = check_scene_file(path, library) if check else (_read(path), [])
    if issues:
        raise _issues_error(issues)
    assert scene is not None
    return scene


BUILTIN_SCENES_DIR = Path(__file__).parent / "scenes"


def builtin_scenes() -> list[str]:
    """Names of the scenes shipped with saygrasp (``tabletop_packed``, ...)."""
    return sorted(p.stem for p in BUILTIN_SCENES_DIR.glob("*.yaml"))


def resolve_scene_path(path: str | Path) -> Path:
    """A file path, or the name of a built-in scene (``tabletop_packed``)."""
    path = Path(path)
    if not path.exists() and path.suffix == "" and (BUILTIN_SCENES_DIR / f"{path.name}.yaml").is_file():
        return BUILTIN_SCENES_DIR / f"{path.name}.yaml"
    return path


def _read(path: Path) -> Scene:
    path = resolve_scene_path(path)
    if not path.exists() and not path.is_symlink():
        raise SceneError(
            f"scene file {path} does not exist",
            f"check the path (relative paths start from the current folder) or use a built-in scene: {', '.join(builtin_scenes())}",
        )
    try:
        # Folders, special files, unreadable, non-UTF-8 and oversized files (capped at 1 MB read) are refused.
        text = read_text_capped(path, what="scene file")
    except YamlInputError as err:
        raise SceneError(err.problem, err.fix) from None
    return parse_scene(text, str(path), path.resolve())


def check_scene_file(path: str | Path, library: "ObjectLibrary | None" = None) -> tuple[Scene | None, list[SceneIssue]]:
    """All problems of a scene file (empty list = ok). Never raises for bad content."""
    path = Path(path)
    try:
        scene = _read(path)
    except SceneError as err:
        issues = getattr(err, "issues", None)
        return None, issues or [SceneIssue(str(path), None, "", err.problem, err.fix)]
    if library is None:
        library = default_library()
    issues = semantic_issues(scene, library)
    if not issues and library is not None and scene.placement is not None and scene.placement.layout == "packed":
        # Packing is cheap (~0.1 s): try it, so that "does not fit" shows up here and not at build time.
        from saygrasp.sim.clutter import place_scene_objects

        try:
            place_scene_objects(scene, library)
        except SceneError as err:
            issues.append(SceneIssue(str(path), scene.line_of(("placement",)), "placement", err.problem, err.fix))
    return scene, issues


def default_library() -> "ObjectLibrary | None":
    """The built-in object library, or None (with a warning) where it is not installed yet."""
    try:
        from saygrasp.objects.library import ObjectLibrary
    except ImportError:
        log.warning("saygrasp.objects.library is not available; object names are not checked")
        return None
    return ObjectLibrary.builtin()


# --------------------------------------------------------------------------- meaning


@dataclass(frozen=True)
class Footprint:
    """An object's extent in the world: convex xy outline (M, 2) and z range."""

    hull_xy: np.ndarray
    z_min: float
    z_max: float


def object_footprint(vertices: np.ndarray, R: np.ndarray, t: np.ndarray) -> Footprint:
    """Footprint of model-frame ``vertices`` posed by rotation ``R`` and translation ``t``."""
    from scipy.spatial import ConvexHull

    P = np.asarray(vertices, dtype=float) @ R.T + t
    xy = P[:, :2]
    try:
        hull = xy[ConvexHull(xy).vertices]
    except Exception:  # degenerate (flat in xy): fall back to the xy bounding box
        lo, hi = xy.min(0), xy.max(0)
        hull = np.array([[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]])
    return Footprint(hull, float(P[:, 2].min()), float(P[:, 2].max()))


def footprint_overlap(a: Footprint, b: Footprint) -> float:
    """Penetration depth in metres of two footprints (<= 0: apart). Separating axes in xy, interval in z."""
    dz = min(a.z_max, b.z_max) - max(a.z_min, b.z_min)
    if dz <= 0:
        return dz
    depth = dz
    for hull in (a.hull_xy, b.hull_xy):
        edges = np.roll(hull, -1, axis=0) - hull
        normals = np.column_stack([-edges[:, 1], edges[:, 0]])
        norms = np.linalg.norm(normals, axis=1)
        normals = normals[norms > 1e-12] / norms[norms > 1e-12, None]
        if len(normals) == 0:  # a hull shrunk to a point: no axis separates it, the z overlap stands
            continue
        pa, pb = a.hull_xy @ normals.T, b.hull_xy @ normals.T
        overlap = np.minimum(pa.max(0), pb.max(0)) - np.maximum(pa.min(0), pb.min(0))
        depth = min(depth, float(overlap.min()))
        if depth <= 0:
            return depth
    return depth


def resolve_mesh_path(scene: Scene, mesh: str) -> Path:
    p = Path(mesh).expanduser()
    return p if p.is_absolute() else (scene.base_dir / p)


def semantic_issues(scene: Scene, library: "ObjectLibrary | None") -> list[SceneIssue]:
    """Problems a well-typed scene can still have: names, meshes, overlaps, off-table, camera aim."""
    from saygrasp.sim.objects import resolve_object

    file = str(scene.path) if scene.path else "<scene>"
    issues: list[SceneIssue] = []
    footprints: list[tuple[int, Footprint]] = []
    table = scene.table
    for i, obj in enumerate(scene.objects):
        field_name = "name" if obj.name is not None else "mesh"
        loc = ("objects", i, field_name)
        try:
            resolved = resolve_object(scene, obj, library)
        except SaygraspError as err:
            issues.append(SceneIssue(file, scene.line_of(loc), f"objects.{i}.{field_name}", err.problem, err.fix))
            continue
        if resolved is None or not obj.posed:
            continue
        R = obj.rotation()
        t = _object_position(obj, R, resolved.vertices, table.height)
        fp = object_footprint(resolved.vertices, R, t)
        ploc = ("objects", i, "position")
        if not np.all(table.contains_xy(fp.hull_xy, margin=-0.005)):
            inside = bool(table.contains_xy(t[:2]))
            what = "hangs over the table edge" if inside else "is off the table"
            lo = np.array(table.center) - np.array(table.size) / 2
            hi = np.array(table.center) + np.array(table.size) / 2
            issues.append(
                SceneIssue(
                    file, scene.line_of(ploc), f"objects.{i}.position",
                    f"{_label(obj, i)} at ({t[0]:.3f}, {t[1]:.3f}) {what}",
                    f"move it inside the table top x in [{lo[0]:.2f}, {hi[0]:.2f}], y in [{lo[1]:.2f}, {hi[1]:.2f}] (minus the object's size)",
                )
            )
        if fp.z_min < table.height - 0.005 and table.contains_xy(t[:2]):
            issues.append(
                SceneIssue(
                    file, scene.line_of(ploc), f"objects.{i}.position",
                    f"{_label(obj, i)} reaches {1000 * (table.height - fp.z_min):.0f} mm into the table top",
                    f"raise z to at least the table height {table.height} (or give only [x, y] to rest it on the table)",
                )
            )
        for j, other in footprints:
            depth = footprint_overlap(fp, other)
            if depth > 0.002:
                issues.append(
                    SceneIssue(
                        file, scene.line_of(ploc), f"objects.{i}.position",
                        f"{_label(obj, i)} is inside {_label(scene.objects[j], j)} (overlap {1000 * depth:.0f} mm)",
                        "move one of them apart, or drop both positions and use a placement rule",
                    )
                )
        footprints.append((i, fp))
    seen: dict[str, int] = {}
    for i, obj in enumerate(scene.objects):
        if obj.instance is None:
            continue
        if obj.instance in seen:
            issues.append(
                SceneIssue(
                    file, scene.line_of(("objects", i, "instance")), f"objects.{i}.instance",
                    f"instance name {obj.instance!r} is already used by object {seen[obj.instance]}",
                    "give every instance a unique name, or leave instance out for automatic names",
                )
            )
        seen.setdefault(obj.instance, i)
    issues += _camera_issues(scene, file)
    issues += _placement_issues(scene, file)
    return issues


def _label(obj: ObjectSpec, i: int) -> str:
    return f"object {i} ({obj.instance or obj.name or Path(obj.mesh or '').name})"


def _object_position(obj: ObjectSpec, R: np.ndarray, vertices: np.ndarray, table_height: float) -> np.ndarray:
    """World position; an [x, y] position rests the object's lowest point on the table."""
    assert obj.position is not None
    if len(obj.position) == 3:
        return np.array(obj.position, dtype=float)
    z = table_height - float((vertices @ R.T)[:, 2].min())
    return np.array([obj.position[0], obj.position[1], z])


def _camera_issues(scene: Scene, file: str) -> list[SceneIssue]:
    from saygrasp.sim.camera import project_points

    issues = []
    centre = np.array([*scene.table.center, scene.table.height])
    for i, cam in enumerate(scene.cameras):
        uv, z = project_points(cam.T_world_cam, cam.fovy_deg, cam.width, cam.height, centre[None])
        inside = z[0] > 0 and 0 <= uv[0, 0] < cam.width and 0 <= uv[0, 1] < cam.height
        if not inside:
            key = "look_at" if cam.look_at is not None else ("quat_wxyz" if cam.quat_wxyz is not None else "position")
            issues.append(
                SceneIssue(
                    file, scene.line_of(("cameras", i, key)), f"cameras.{i}.{key}",
                    f"camera {cam.name!r} does not see the table (its centre {tuple(np.round(centre, 3))} is outside the view)",
                    f"point it at the table, e.g. look_at: [{centre[0]:.2f}, {centre[1]:.2f}, {centre[2]:.2f}]",
                )
            )
    return issues


def _placement_issues(scene: Scene, file: str) -> list[SceneIssue]:
    issues = []
    p = scene.placement
    unposed = [o for o in scene.objects if not o.posed]
    if p is None:
        if unposed:
            i = scene.objects.index(unposed[0])
            issues.append(
                SceneIssue(
                    file, scene.line_of(("objects", i)), f"objects.{i}",
                    f"{_label(unposed[0], i)} has no position and the scene has no placement rule",
                    "give it a position, or add `placement: {layout: packed, seed: 0}`",
                )
            )
        return issues
    lo = np.array(scene.table.center) - np.array(scene.table.size) / 2
    hi = np.array(scene.table.center) + np.array(scene.table.size) / 2
    r = np.array(p.region)
    if np.any(r[:2] < lo - 1e-9) or np.any(r[2:] > hi + 1e-9):
        issues.append(
            SceneIssue(
                file, scene.line_of(("placement", "region")), "placement.region",
                f"region {list(p.region)} is not inside the table top [{lo[0]:.2f}, {lo[1]:.2f}, {hi[0]:.2f}, {hi[1]:.2f}]",
                "shrink the region to lie on the table",
            )
        )
    if p.layout == "occluded":
        names = {o.instance for o in scene.objects} | {o.name for o in scene.objects}
        if p.target is not None and p.target not in names and not unposed:
            issues.append(
                SceneIssue(
                    file, scene.line_of(("placement", "target")), "placement.target",
                    f"occlusion target {p.target!r} is not one of the scene's objects",
                    "name one of the listed objects (instance or library name)",
                )
            )
        if p.camera is not None and p.camera not in [c.name for c in scene.cameras]:
            issues.append(
                SceneIssue(
                    file, scene.line_of(("placement", "camera")), "placement.camera",
                    f"no camera named {p.camera!r}", f"use one of {', '.join(c.name for c in scene.cameras)}",
                )
            )
    return issues
