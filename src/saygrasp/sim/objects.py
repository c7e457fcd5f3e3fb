"""Turn a scene's object entries into library entries: library names and user meshes.

A user mesh is either a folder in the object library's format (with an
``object.yaml``) or a bare mesh file (OBJ/STL/PLY/GLB, metres, z up), which
goes through ``saygrasp.objects.library.entry_from_mesh``: the library's mesh
checks, its model frame and its cached convex parts. ``pipeline_library`` is the library a
pipeline on the scene gets: the world's, less the ``library: false`` objects' names.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh
from numpy.typing import NDArray

from saygrasp.core.colours import colour_rgba
from saygrasp.core.errors import ObjectLibraryError, SceneError
from saygrasp.objects.entry import ObjectEntry
from saygrasp.objects.library import ObjectLibrary, entry_from_mesh
from saygrasp.sim.scene import ObjectSpec, Scene, resolve_mesh_path

log = logging.getLogger(__name__)

MESH_SUFFIXES = (".obj", ".stl", ".ply", ".glb")


@dataclass(frozen=True)
class ResolvedObject:
    """A scene object tied to its library entry; ``vertices`` in the model frame (N, 3)."""

    entry: ObjectEntry
    vertices: NDArray[np.float64]
    rgba: tuple[float, float, float, float] | None


def _load_trimesh(path: Path) -> trimesh.Trimesh:
    try:
        mesh = trimesh.load(path, force="mesh", process=True)
    except Exception as err:  # trimesh raises many types for broken files
        raise ObjectLibraryError(f"mesh {path} cannot be read ({type(err).__name__}: {err})", "export it again as OBJ, STL, PLY or GLB") from None
    if not hasattr(mesh, "faces") or len(mesh.faces) == 0 or len(mesh.vertices) < 4:
        raise ObjectLibraryError(f"mesh {path} has no triangles", "export the mesh with its faces (not a point cloud)")
    if not np.all(np.isfinite(mesh.vertices)):
        raise ObjectLibraryError(f"mesh {path} has NaN or infinite vertices", "repair the mesh in a mesh editor")
    return mesh


def entry_from_mesh_file(path: Path) -> ObjectEntry:
    """An ObjectEntry for a bare mesh file: the object library's checks, model frame and convex parts."""
    if not path.is_file():
        raise ObjectLibraryError(f"mesh file {path} does not exist", "check the path; relative paths start at the scene file's folder")
    return entry_from_mesh(path)


def entry_from_user_path(path: Path) -> ObjectEntry:
    """An ObjectEntry for a user mesh: an object folder (object.yaml) or a mesh file."""
    if path.is_dir():
        if (path / "object.yaml").is_file():
            lib = ObjectLibrary.from_folders(path, include_builtin=False)
            entries = list(lib)
            match = [e for e in entries if Path(e.folder).resolve() == path.resolve()]
            if match or len(entries) == 1:
                return (match or entries)[0]
            raise ObjectLibraryError(f"folder {path} holds {len(entries)} objects", "point mesh at one object's folder")
        meshes = sorted(p for p in path.iterdir() if p.suffix.lower() in MESH_SUFFIXES)
        if not meshes:
            raise ObjectLibraryError(f"folder {path} has no object.yaml and no mesh file", "add an object.yaml (docs/objects.md) or a mesh file")
        return entry_from_mesh_file(meshes[0])
    return entry_from_mesh_file(path)


def library_entry(library: ObjectLibrary, name: str) -> ObjectEntry:
    """The entry for a library name; SceneError naming the closest names otherwise."""
    try:
        return library.get(name)
    except ObjectLibraryError as err:
        raise SceneError(f"unknown object name {name!r}", err.fix or "`saygrasp objects list` shows all names, or give mesh: PATH") from None


def entry_vertices(library: ObjectLibrary | None, entry: ObjectEntry) -> NDArray[np.float64]:
    if library is not None and entry.name in library and Path(library.get(entry.name).mesh_path) == Path(entry.mesh_path):
        return np.asarray(library.mesh(entry.name).vertices, dtype=float)
    return np.asarray(_load_trimesh(Path(entry.mesh_path)).vertices, dtype=float)


def resolve_object(scene: Scene, obj: ObjectSpec, library: ObjectLibrary | None) -> ResolvedObject | None:
    """The entry, model vertices and colour of a scene object; None when no library is there to ask."""
    rgba = colour_rgba(obj.colour) if obj.colour is not None else None
    if obj.mesh is not None:
        entry = entry_from_user_path(resolve_mesh_path(scene, obj.mesh))
        return ResolvedObject(entry, entry_vertices(None, entry), rgba)
    if library is None:
        return None
    assert obj.name is not None
    entry = library_entry(library, obj.name)
    return ResolvedObject(entry, entry_vertices(library, entry), rgba)


def unlisted_names(scene: Scene) -> frozenset[str]:
    """The names of a scene's ``library: false`` objects: ``Scene.unlisted_names`` and the names its
    ``library: false`` mesh objects get (read from their files; a mesh object the library has no object
    of the same name for is unknown to the pipeline anyway)."""
    meshes = {entry_from_user_path(resolve_mesh_path(scene, o.mesh)).name
              for o in scene.objects if o.mesh is not None and not o.library}
    return scene.unlisted_names() | meshes


def pipeline_library(scene: Scene, library: ObjectLibrary) -> ObjectLibrary:
    """The object library a pipeline running on ``scene`` gets: ``library`` (the world's, which keeps
    every object) less the scene's ``library: false`` names. The same names give the same library
    object (``ObjectLibrary.without``), so what is cached per library is built once."""
    return library.without(unlisted_names(scene))
