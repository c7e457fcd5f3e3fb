"""The scene format: a tabletop world described as typed, validated fields (pydantic).

The format is documented in ``docs/scene_format.md``. These models check a
scene's structure (types, ranges, unknown fields); ``scene_file.py`` reads a
file into them and maps every problem back to its YAML line, ``scene_checks.py``
checks what a well-typed scene can still get wrong (names, meshes, overlaps,
cameras). Every problem is a ``SceneIssue``, reported as
``FILE:LINE: field.path: message. Fix: ...``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
import yaml
from numpy.typing import NDArray
from pydantic import (AfterValidator, BaseModel, BeforeValidator, ConfigDict, Field, PrivateAttr, StrictBool,
                      StringConstraints, field_validator, model_validator)
from pydantic import Strict as _StrictType

from saygrasp.core.limits import MAX_SEED
from saygrasp.core.transforms import look_at, make_transform, quat_wxyz_to_matrix, rot_z
from saygrasp.core.errors import SceneError
from saygrasp.core.colours import colour_rgba
from saygrasp.sim.yaml_lines import Location, value_line

# Validators put their fix after this marker; the error reporter splits it off.
FIX_SEP = " |fix| "


def _colour(v: object) -> str | list[float]:
    """A colour name or 3-4 numbers in [0, 1]: one check, so a bad colour gives one message, not one per type tried."""
    if isinstance(v, str) or (isinstance(v, list) and all(isinstance(c, (int, float)) and not isinstance(c, bool) for c in v)):
        try:
            colour_rgba(v)  # also refuses NaN and infinity: they are not in [0, 1]
        except SceneError as err:
            raise ValueError(f"{err.problem}{FIX_SEP}{err.fix}") from None
        return v if isinstance(v, str) else [float(c) for c in v]
    raise ValueError(f"colour must be a colour name or a list of 3-4 numbers in [0, 1], not {short_repr(v)}"
                     f"{FIX_SEP}write e.g. colour: red or colour: [0.8, 0.1, 0.1, 1]")


def short_repr(v: object) -> str:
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
# Checked by _colour before pydantic's own union check, so a bad colour gets one message, not one per branch.
Colour = Annotated[str | list[float], BeforeValidator(_colour)]
# Names end up in MuJoCo models, file names and messages: one line of printable text.
Name = Annotated[str, StringConstraints(min_length=1, max_length=100, pattern=r"^[^\x00-\x1f\x7f]+$")]
# Instance names become MuJoCo body names beside the world's own, which are "world", "table" and "/"-namespaced
# ("table/top", "robot/link0"): a user name without "/" that is not one of the two can never collide with them.
_RESERVED_NAMES = {"world", "table"}


def _instance_name(v: str) -> str:
    if "/" in v or v.strip().lower() in _RESERVED_NAMES:
        raise ValueError(f"instance name {v!r} is taken by the world or contains '/'"
                         f"{FIX_SEP}choose another name, without '/' and other than {', '.join(sorted(_RESERVED_NAMES))}")
    return v


InstanceName = Annotated[Name, AfterValidator(_instance_name)]
MeshPath = Annotated[str, StringConstraints(min_length=1, max_length=4096, pattern=r"^[^\x00-\x1f\x7f]+$")]
LIBRARY_CONFLICT_FIX = ("a name is either known to the robot or not: give every object of that name the same"
                        " `library` value")


def _name_key(name: str) -> str:
    """A library name as ``ObjectLibrary.get`` reads it ("Toy block" -> "toy_block")."""
    return name.strip().lower().replace(" ", "_").replace("-", "_")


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
    ``library: false``: the simulator builds the object as ever, but the pipeline's object library
    (what perception, grasping and language know) lacks its name (``sim.objects.pipeline_library``).
    """

    name: Name | None = None
    mesh: MeshPath | None = None
    library: StrictBool = True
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

    def rotation(self) -> NDArray[np.float64]:
        if self.quat_wxyz is not None:
            return quat_wxyz_to_matrix(self.quat_wxyz)
        return rot_z(np.deg2rad(self.yaw_deg or 0.0))

    def world_position(self, R: NDArray[np.float64], vertices: NDArray[np.float64], table_height: float) -> NDArray[np.float64]:
        """World position of the posed object (rotation ``R``, model-frame ``vertices``); an [x, y]
        position rests its lowest point on the table."""
        assert self.position is not None
        if len(self.position) == 3:
            return np.array(self.position, dtype=float)
        z = table_height - float((vertices @ R.T)[:, 2].min())
        return np.array([self.position[0], self.position[1], z])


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
    _root: yaml.Node | None = PrivateAttr(default=None)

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

    def attach_source(self, path: Path | None, root: yaml.Node | None) -> None:
        """Remember the file and its YAML nodes: relative mesh paths and error lines come from them."""
        self._path = path
        self._root = root

    def line_of(self, loc: Location) -> int | None:
        return value_line(self._root, loc)

    def unlisted_names(self) -> frozenset[str]:
        """The names of the ``library: false`` objects given by ``name`` (``sim.objects.pipeline_library``
        adds those of ``mesh`` objects). SceneError when an object of the same name says otherwise."""
        conflict = next(iter(self.library_conflicts()), None)
        if conflict is not None:
            i, j = conflict
            raise SceneError(f"objects {j} and {i} are both {self.objects[j].name!r}, but only one of them says"
                             " library: false", LIBRARY_CONFLICT_FIX)
        return frozenset(o.name for o in self.objects if o.name is not None and not o.library)

    def library_conflicts(self, names: Sequence[str | None] | None = None) -> list[tuple[int, int]]:
        """(i, j) for each object ``i`` whose ``library`` value differs from that of the first object ``j`` of
        its name. ``names``: each object's library name (None: left out), as ``scene_checks`` resolves them;
        by default the ``name`` fields as ``ObjectLibrary.get`` reads them, ``mesh`` objects left out."""
        if names is None:
            names = [_name_key(o.name) if o.name is not None else None for o in self.objects]
        first: dict[str, int] = {}
        conflicts = []
        for i, (obj, name) in enumerate(zip(self.objects, names, strict=True)):
            if name is None:
                continue
            j = first.setdefault(name, i)
            if self.objects[j].library != obj.library:
                conflicts.append((i, j))
        return conflicts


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


def issues_error(issues: list[SceneIssue]) -> SceneError:
    first = issues[0]
    more = f" (and {len(issues) - 1} more problem(s), listed below)" if len(issues) > 1 else ""
    where = f"{first.file}:{first.line}" if first.line else first.file
    err = SceneError(f"{where}: {first.field}: {first.message}{more}", first.fix)
    err.issues = issues  # type: ignore[attr-defined]
    # The CLI prints notes under the error: every command that loads a scene shows every problem, not the first.
    for issue in issues[1:]:
        err.add_note(str(issue))
    return err


def resolve_mesh_path(scene: Scene, mesh: str) -> Path:
    p = Path(mesh).expanduser()
    return p if p.is_absolute() else (scene.base_dir / p)
