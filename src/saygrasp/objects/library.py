"""``ObjectLibrary``: the objects the robot knows, by name, from built-in and user folders."""

from __future__ import annotations

import difflib
import logging
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import Protocol

import numpy as np
import trimesh

from saygrasp.core.errors import ObjectLibraryError
from saygrasp.objects.convex import cached_model
from saygrasp.objects.entry import ObjectEntry
from saygrasp.objects.meshio import closed_mesh_volume, is_model_frame, load_mesh
from saygrasp.objects.schema import MESH_SUFFIXES, ObjectSpec, load_object_yaml
from saygrasp.core.colours import COLOURS

log = logging.getLogger(__name__)


class Seen(Protocol):
    """An object perception posed: by library name, with the observed shape where it has no model."""

    object_name: str

BUILTIN_DIR = Path(__file__).parent / "builtin"


def _find_mesh_file(folder: Path, spec: ObjectSpec, yaml_path: Path) -> Path:
    if spec.mesh:
        return folder / spec.mesh
    found = sorted(p for p in _listing(folder) if p.is_file() and p.suffix.lower() in MESH_SUFFIXES)
    if not found:
        raise ObjectLibraryError(
            f"{folder} has no mesh file ({', '.join(MESH_SUFFIXES)})",
            f"put the object's mesh in {folder} or name it in {yaml_path.name} as 'mesh: FILE'",
        )
    if len(found) > 1:
        raise ObjectLibraryError(
            f"{folder} has several meshes ({', '.join(p.name for p in found)})",
            f"say which one is the object in {yaml_path.name}: 'mesh: {found[0].name}'",
        )
    return found[0]


def _appearance(folder: Path, spec: ObjectSpec, yaml_path: Path) -> tuple[Path | None, Path | None]:
    """(visual mesh, texture image) named in object.yaml, checked; (None, None) without them."""
    if spec.visual is None and spec.texture is None:
        return None, None
    if spec.visual is None or spec.texture is None:
        raise ObjectLibraryError(f"{yaml_path}: 'visual' and 'texture' go together (one is missing)",
                                 "name both the textured OBJ and its PNG, or neither")
    if spec.collision is None:
        raise ObjectLibraryError(f"{yaml_path}: a 'visual' mesh needs the mesh in the model frame with its "
                                 "'collision' parts listed (the visual is not moved when saygrasp normalises)",
                                 "write the folder with 'saygrasp objects add', or remove 'visual' and 'texture'")
    visual, texture = folder / spec.visual, folder / spec.texture
    for path, what in ((visual, "visual mesh"), (texture, "texture")):
        if not path.is_file():
            raise ObjectLibraryError(f"{yaml_path}: {what} {path} does not exist",
                                     f"fix the path in '{'visual' if path == visual else 'texture'}' or remove it")
    with visual.open("rb") as fh:
        if b"\nvt " not in fh.read(1 << 26):
            raise ObjectLibraryError(f"{visual} has no texture coordinates ('vt' lines)",
                                     "export it with UVs, or remove 'visual' and 'texture' to draw it in 'rgba'")
    return visual, texture


def load_object_folder(folder: Path) -> tuple[ObjectEntry, trimesh.Trimesh]:
    """One object folder -> (entry, model-frame mesh). ObjectLibraryError names what is wrong."""
    folder = Path(folder)
    yaml_path = folder / "object.yaml"
    spec = load_object_yaml(yaml_path)
    mesh_file = _find_mesh_file(folder, spec, yaml_path)
    mesh = load_mesh(mesh_file)
    if spec.collision is not None:
        # Pre-computed parts are in the file's frame: the mesh must already be normalised.
        if spec.up_axis != "+z" or not is_model_frame(mesh):
            raise ObjectLibraryError(
                f"{mesh_file} is not in the model frame (z up, resting footprint centred at the origin "
                "on z = 0) but object.yaml lists pre-computed 'collision' parts",
                "remove the 'collision' field so saygrasp normalises the mesh and computes parts, "
                "or move the mesh into the model frame",
            )
        parts = tuple(folder / p for p in spec.collision)
        for part in parts:
            if not part.is_file():
                raise ObjectLibraryError(
                    f"{yaml_path}: collision part {part} does not exist",
                    "fix the path in 'collision' or remove the field to compute parts automatically",
                )
        mesh_path, model = mesh_file, mesh
    else:
        mesh_path, parts = cached_model(
            mesh_file, mesh, spec.up_axis, spec.decomposition, spec.coacd_threshold, spec.max_parts
        )
        model = trimesh.load(str(mesh_path), force="mesh", process=False)
    rgba = spec.rgba if spec.rgba is not None else COLOURS[spec.colours[0]]
    visual, texture = _appearance(folder, spec, yaml_path)
    entry = ObjectEntry(
        name=spec.name,
        folder=folder,
        mesh_path=mesh_path,
        collision_paths=parts,
        category=spec.category,
        synonyms_en=tuple(spec.synonyms_en),
        synonyms_zh=tuple(spec.synonyms_zh),
        colours=tuple(spec.colours),
        rgba=tuple(float(v) for v in rgba),
        mass=spec.mass,
        friction=spec.friction,
        symmetry=spec.symmetry,
        variant_of=spec.variant_of,
        extents=tuple(float(v) for v in np.asarray(model.extents)),
        collision_volumes=tuple(closed_mesh_volume(p) for p in parts),
        resting_poses=tuple((tuple(float(q) for q in p.quat_wxyz), float(p.probability))
                            for p in spec.resting_poses or ()),
        visual_path=visual,
        texture_path=texture,
    )
    return entry, model


def entry_from_mesh(
    mesh_file: str | Path,
    name: str | None = None,
    mass: float = 0.1,
    friction: float = 0.8,
    up_axis: str = "+z",
    category: str | None = None,
) -> ObjectEntry:
    """An entry for a bare mesh file (no object.yaml): checked, normalised, convex parts cached.

    For scene files that name a mesh directly; the name defaults to the file's stem.
    """
    mesh_file = Path(mesh_file).expanduser()
    if mesh_file.suffix.lower() not in MESH_SUFFIXES:
        raise ObjectLibraryError(
            f"{mesh_file} is not a mesh file saygrasp reads", f"use one of {', '.join(MESH_SUFFIXES)}"
        )
    stem = name or mesh_file.stem.lower().replace(" ", "_")
    spec = ObjectSpec(name=stem, category=category or stem, colours=["grey"], mass=mass, friction=friction,
                      up_axis=up_axis, synonyms_en=[stem.replace("_", " ")])
    mesh = load_mesh(mesh_file)
    mesh_path, parts = cached_model(mesh_file, mesh, spec.up_axis, spec.decomposition, spec.coacd_threshold,
                                    spec.max_parts)
    model = trimesh.load(str(mesh_path), force="mesh", process=False)
    return ObjectEntry(
        name=spec.name, folder=mesh_file.parent, mesh_path=mesh_path, collision_paths=parts,
        category=spec.category, synonyms_en=tuple(spec.synonyms_en), colours=("grey",),
        rgba=COLOURS["grey"], mass=mass, friction=friction, symmetry="none",
        extents=tuple(float(v) for v in np.asarray(model.extents)),
        collision_volumes=tuple(closed_mesh_volume(p) for p in parts),
    )


def _listing(folder: Path) -> list[Path]:
    """A folder's entries; an unreadable folder is the user's to fix, not a traceback."""
    try:
        return list(folder.iterdir())
    except OSError as err:
        raise ObjectLibraryError(f"cannot list {folder}: {err.strerror or err}", "check the folder's permissions") from None


def _object_folders(path: Path) -> list[Path]:
    """``path`` itself when it is an object folder, else its sub-folders that hold object.yaml."""
    if not path.exists():
        raise ObjectLibraryError(f"object library folder {path} does not exist", "check the path")
    if not path.is_dir():
        raise ObjectLibraryError(
            f"{path} is not a folder",
            "give a folder with object.yaml and a mesh, or a folder of such folders",
        )
    if (path / "object.yaml").exists():
        return [path]
    folders = sorted(p for p in _listing(path) if p.is_dir() and (p / "object.yaml").exists())
    if not folders:
        raise ObjectLibraryError(
            f"{path} holds no object folders (no object.yaml in it or in its sub-folders)",
            "make one folder per object with object.yaml and a mesh (see docs/object_format.md)",
        )
    return folders


class ObjectLibrary:
    """Objects by name. Iterating yields ``ObjectEntry`` in name order."""

    def __init__(self, entries: dict[str, ObjectEntry], meshes: dict[str, trimesh.Trimesh]) -> None:
        self._entries = dict(sorted(entries.items()))
        self._meshes = meshes
        self._without: dict[frozenset[str], ObjectLibrary] = {}

    @classmethod
    def builtin(cls) -> ObjectLibrary:
        return cls.from_folders(include_builtin=True)

    @classmethod
    def from_folders(cls, *paths: str | Path, include_builtin: bool = True) -> ObjectLibrary:
        """Built-in objects (unless ``include_builtin`` is false) plus the objects under ``paths``.

        A user object with a built-in's name replaces the built-in.
        """
        entries: dict[str, ObjectEntry] = {}
        meshes: dict[str, trimesh.Trimesh] = {}
        sources = ([BUILTIN_DIR] if include_builtin else []) + [Path(p).expanduser() for p in paths]
        for source in sources:
            seen_here: dict[str, Path] = {}
            for folder in _object_folders(source):
                entry, mesh = load_object_folder(folder)
                if entry.name in seen_here:
                    raise ObjectLibraryError(
                        f"two objects are called {entry.name!r}: {seen_here[entry.name]} and {folder}",
                        "give each object.yaml a unique 'name'",
                    )
                seen_here[entry.name] = folder
                if entry.name in entries:
                    log.info("object %r from %s replaces the one from %s", entry.name, folder,
                             entries[entry.name].folder)
                entries[entry.name] = entry
                meshes[entry.name] = mesh
        if not entries:
            raise ObjectLibraryError("the object library is empty", "add object folders or include the built-ins")
        return cls(entries, meshes)

    def names(self) -> list[str]:
        return list(self._entries)

    def plus(self, other: ObjectLibrary) -> ObjectLibrary:
        """This library and ``other``'s objects (an object of ``other`` replaces one of the same name):
        generated objects added to the built-ins without reading the built-ins again. Entries and meshes
        are shared, not copied."""
        return ObjectLibrary({**self._entries, **other._entries}, {**self._meshes, **other._meshes})

    def without(self, names: Iterable[str]) -> ObjectLibrary:
        """This library less the objects ``names`` (each looked up as ``get`` does; a name it lacks is
        ignored): what a scene's ``library: false`` objects leave the pipeline (``sim.objects.pipeline_library``).

        Entries and meshes are shared, not copied. Parsers, templates and vocabularies are cached per
        library object, so the same names give the same library object every time, and no name to take
        out gives this library itself. ObjectLibraryError when no object would be left.
        """
        drop = frozenset(key for key in map(self._name_of, names) if key is not None)
        if not drop:
            return self
        reduced = self._without.get(drop)
        if reduced is None:
            kept = {n: e for n, e in self._entries.items() if n not in drop}
            if not kept:
                raise ObjectLibraryError(
                    f"taking {', '.join(sorted(drop))} out of the object library leaves it empty",
                    "keep at least one object the robot knows (`library: false` on fewer objects)")
            reduced = ObjectLibrary(kept, {n: m for n, m in self._meshes.items() if n in kept})
            self._without[drop] = reduced
        return reduced

    def _name_of(self, name: str) -> str | None:
        """The library name ``name`` means (as ``get`` reads it), None when the library lacks it."""
        if name in self._entries:
            return name
        key = name.strip().lower().replace(" ", "_").replace("-", "_")
        return key if key in self._entries else None

    def get(self, name: str) -> ObjectEntry:
        key = self._name_of(name)
        if key is not None:
            return self._entries[key]
        raise ObjectLibraryError(f"unknown object {name!r}", self._suggestion(name))

    def _suggestion(self, name: str) -> str:
        # Match against names and synonyms, report the library names they belong to.
        labels: dict[str, str] = {}
        for entry in self._entries.values():
            for label in (entry.name, entry.name.replace("_", " "), *entry.synonyms_en, *entry.synonyms_zh):
                labels.setdefault(label.lower(), entry.name)
        close = difflib.get_close_matches(name.strip().lower(), list(labels), n=6, cutoff=0.5)
        names = list(dict.fromkeys(labels[c] for c in close))[:3]
        if names:
            return f"did you mean {' or '.join(repr(n) for n in names)}? (`saygrasp objects list` shows all)"
        return f"use one of: {', '.join(self._entries)}"

    def lookup(self, word: str) -> list[ObjectEntry]:
        """Entries whose name or an English/Chinese synonym is ``word`` (case-insensitive).

        "cup" gives cup and cup_large; "杯子" also the mug; "苹果" gives apple. Empty when
        nothing matches.
        """
        key = word.strip().lower()
        return [
            e for e in self._entries.values()
            if key in (e.name, e.name.replace("_", " "))
            or key in (s.lower() for s in e.synonyms_en) or key in e.synonyms_zh
        ]

    def mesh(self, name: str) -> trimesh.Trimesh:
        """The visual mesh in the model frame (a copy: callers may transform it)."""
        return self._meshes[self.get(name).name].copy()

    def collision_meshes(self, name: str) -> list[trimesh.Trimesh]:
        """The convex parts the physics uses, in the model frame."""
        return [trimesh.load(str(p), force="mesh", process=False) for p in self.get(name).collision_paths]

    def shape_of(self, seen: Seen) -> trimesh.Trimesh:
        """The mesh of an object as posed by perception (``core.pose.ObjectPose`` or what holds its
        ``object_name`` and ``observed_mesh``): the shape seen when the library has no model of it."""
        observed = getattr(seen, "observed_mesh", None)
        return observed.copy() if observed is not None else self.mesh(seen.object_name)

    def parts_of(self, seen: Seen) -> list[trimesh.Trimesh]:
        """Its convex parts: the observed shape's pieces are its bodies."""
        observed = getattr(seen, "observed_mesh", None)
        if observed is None:
            return self.collision_meshes(seen.object_name)
        return list(observed.split(only_watertight=False)) or [observed.copy()]

    def __iter__(self) -> Iterator[ObjectEntry]:
        return iter(self._entries.values())

    def __len__(self) -> int:
        return len(self._entries)

    def __contains__(self, name: object) -> bool:
        return isinstance(name, str) and name in self._entries

    def __repr__(self) -> str:
        return f"ObjectLibrary({len(self)} objects: {', '.join(self._entries)})"
