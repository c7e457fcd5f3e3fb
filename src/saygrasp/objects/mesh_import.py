"""Read a user's mesh file for ``saygrasp objects add``: size limits, merged scenes, units, repair.

Every check here turns a mesh a user may bring (a scan in millimetres, a GLB of several parts,
a file with holes, a 10-million-face scan) into a watertight-or-flagged surface in metres, or
refuses it with an ``ObjectLibraryError`` that names the problem and the fix.
"""

from __future__ import annotations

import json
import logging
import struct
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import trimesh
from numpy.typing import NDArray

from saygrasp.core.errors import ObjectLibraryError

log = logging.getLogger(__name__)

ADD_SUFFIXES = (".obj", ".ply", ".stl", ".glb", ".gltf")
MAX_FACES = 5_000_000  # refused outright (before loading when the file tells its size)
KEEP_FACES = 50_000  # used as they are; larger meshes are decimated to this many
UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001}
# Bounding-box diagonals (metres) of objects a table-top arm grasps; a unit that puts the mesh in
# this band is a plausible reading of the file.
LIKELY_DIAGONAL = (0.01, 0.45)
# What is still accepted as metres when no unit reading is likely (a 1 m box; a 6 mm bead).
POSSIBLE_DIAGONAL = (0.004, 2.0)
MIN_THICKNESS = 3e-4  # m: thinner than this the mesh has no volume to grasp or weigh
_CHUNK = 1 << 24
COLOUR_SAMPLES = 200_000  # what the texture bake looks colours up in (objects/appearance.py): ~0.5 mm apart on a mug


@dataclass
class Surface:
    """A user mesh as loaded: triangles in metres plus what was done to it."""

    mesh: trimesh.Trimesh
    colour_samples: NDArray[np.float64] | None  # (N, 3) rgb in [0, 1] at area-uniform samples; None: no colour
    colour_points: NDArray[np.float64] | None = None  # (N, 3) where those samples are, in the mesh's frame
    units: str = "m"
    source_faces: int = 0
    notes: list[str] = field(default_factory=list)  # what was repaired or converted, for the manifest
    watertight: bool = True


def _stream_count(path: Path, pattern: bytes) -> int:
    count, tail = 0, b""
    with path.open("rb") as fh:
        while chunk := fh.read(_CHUNK):
            data = tail + chunk
            count += data.count(pattern)
            tail = data[-(len(pattern) - 1):]
    return count


def _gltf_faces(doc: dict) -> int:
    accessors = doc.get("accessors", [])
    total = 0
    for mesh in doc.get("meshes", []):
        for prim in mesh.get("primitives", []):
            idx = prim.get("indices", prim.get("attributes", {}).get("POSITION"))
            if isinstance(idx, int) and 0 <= idx < len(accessors):
                total += int(accessors[idx].get("count", 0)) // 3
    return total


def declared_faces(path: Path) -> int | None:
    """Triangles the file says it holds, read without loading it (None when the format does not say)."""
    suffix = path.suffix.lower()
    try:
        if suffix == ".stl":
            size = path.stat().st_size
            with path.open("rb") as fh:
                head = fh.read(84)
            if len(head) == 84 and 84 + 50 * struct.unpack("<I", head[80:84])[0] == size:
                return struct.unpack("<I", head[80:84])[0]
            return _stream_count(path, b"endfacet")
        if suffix == ".obj":
            return _stream_count(path, b"\nf ")
        if suffix == ".ply":
            with path.open("rb") as fh:
                header = fh.read(4096).split(b"end_header")[0].decode("ascii", "replace")
            for line in header.splitlines():
                parts = line.split()
                if parts[:2] == ["element", "face"] and len(parts) == 3 and parts[2].isdigit():
                    return int(parts[2])
        if suffix == ".glb":
            with path.open("rb") as fh:
                head = fh.read(20)
                if len(head) == 20 and head[:4] == b"glTF":
                    length = struct.unpack("<I", head[12:16])[0]
                    return _gltf_faces(json.loads(fh.read(min(length, 64 << 20))))
        if suffix == ".gltf":
            return _gltf_faces(json.loads(path.read_text()))
    except (OSError, ValueError, UnicodeDecodeError):
        return None  # unreadable or odd: the loader gives the real error
    return None


def _colour_samples(geom: trimesh.Trimesh, n: int) -> tuple[NDArray[np.float64], NDArray[np.float64] | None]:
    """(points, RGB in [0, 1]) at ``n`` area-uniform surface samples (texture looked up at each sample's UV,
    else vertex or face colours); the RGB is None when the geometry has no colour (and the points NaN:
    nothing is sampled for a mesh without colour, as most STL files are)."""
    visual = geom.visual
    if visual is None or visual.kind is None or n <= 0:
        return np.full((max(n, 1), 3), np.nan), None
    points, faces = trimesh.sample.sample_surface(geom, n, seed=0)
    try:
        if visual.kind == "texture":
            material = visual.material.to_simple() if hasattr(visual.material, "to_simple") else visual.material
            image = getattr(material, "image", None)
            if visual.uv is None or image is None:  # a material colour without a texture image
                rgb = np.tile(np.asarray(material.main_color, dtype=float), (n, 1))
            else:
                bary = trimesh.triangles.points_to_barycentric(geom.triangles[faces], points)
                uv = np.einsum("ij,ijk->ik", bary, np.asarray(visual.uv)[geom.faces[faces]])
                rgb = trimesh.visual.uv_to_color(uv, image)
        elif visual.kind == "vertex":  # interpolated, as a renderer shades them
            bary = trimesh.triangles.points_to_barycentric(geom.triangles[faces], points)
            rgb = np.einsum("ij,ijk->ik", bary, np.asarray(visual.vertex_colors, dtype=float)[geom.faces[faces]])
        else:
            rgb = np.asarray(visual.face_colors)[faces]
    except Exception as err:  # a texture trimesh cannot sample: the shape still works
        log.warning("could not read the colours of the mesh (%s); colours from --colour or grey", err)
        return points, None
    rgb = np.asarray(rgb, dtype=float)
    return points, (rgb[:, :3] / 255.0 if rgb.ndim == 2 and len(rgb) else None)


def _too_many(path: Path, faces: int) -> ObjectLibraryError:
    return ObjectLibraryError(
        f"mesh {path} has {faces:,} faces, more than the {MAX_FACES:,} saygrasp takes",
        f"decimate it to at most {KEEP_FACES:,} faces in your mesh tool (e.g. Blender's Decimate modifier)",
    )


def read_surface(path: Path) -> Surface:
    """Load OBJ/PLY/STL/GLB/GLTF (a scene's geometries merged), refuse empty or non-finite ones."""
    path = Path(path).expanduser()
    if not path.is_file():
        raise ObjectLibraryError(f"mesh file {path} does not exist" if not path.exists() else f"{path} is not a file",
                                 "check the path to the mesh file")
    if path.suffix.lower() not in ADD_SUFFIXES:
        raise ObjectLibraryError(f"{path} is not a mesh file saygrasp reads",
                                 f"export it as one of {', '.join(ADD_SUFFIXES)}")
    declared = declared_faces(path)
    if declared is not None and declared > MAX_FACES:
        raise _too_many(path, declared)
    try:
        loaded = trimesh.load(str(path), process=False)
    except Exception as err:  # trimesh raises many types for broken files
        raise ObjectLibraryError(f"cannot read mesh {path}: {type(err).__name__}: {err}",
                                 "re-export it as OBJ, STL, PLY or GLB from your mesh tool") from None
    geoms = loaded.dump(concatenate=False) if isinstance(loaded, trimesh.Scene) else [loaded]
    geoms = [g for g in geoms if isinstance(g, trimesh.Trimesh) and len(g.faces)]
    if not geoms:
        raise ObjectLibraryError(f"mesh {path} is empty: it holds no triangles",
                                 "export the object's surface (triangles, not points or lines) again")
    areas = np.array([g.area for g in geoms])
    share = areas / areas.sum() if areas.sum() > 0 else np.full(len(geoms), 1 / len(geoms))
    sampled = [_colour_samples(g, int(np.ceil(COLOUR_SAMPLES * a))) for g, a in zip(geoms, share)]
    colour_samples = colour_points = None
    if any(c is not None for _, c in sampled):  # parts without colour count as unknown area
        colour_samples = np.concatenate([c if c is not None else np.full((len(p), 3), np.nan) for p, c in sampled])
        colour_points = np.concatenate([p for p, _ in sampled])
    vertices = np.concatenate([g.vertices for g in geoms])
    offsets = np.cumsum([0] + [len(g.vertices) for g in geoms[:-1]])
    faces = np.concatenate([g.faces + o for g, o in zip(geoms, offsets)])
    if not np.all(np.isfinite(vertices)):
        raise ObjectLibraryError(f"mesh {path} has NaN or infinite vertex coordinates",
                                 "repair the mesh in your mesh tool (remove broken vertices) and export it again")
    if len(faces) > MAX_FACES:
        raise _too_many(path, len(faces))
    mesh = trimesh.Trimesh(vertices, faces, process=False)
    return Surface(mesh=mesh, colour_samples=colour_samples, colour_points=colour_points, source_faces=len(faces))


def choose_units(diagonal: float, units: str | None, path: Path) -> tuple[str, str | None]:
    """(unit, warning) for a mesh whose bounding-box diagonal is ``diagonal`` file units."""
    if units is not None:
        return units, None
    fix = "say the file's unit with --units mm, --units cm or --units m"
    likely = [u for u, s in UNITS.items() if LIKELY_DIAGONAL[0] <= diagonal * s <= LIKELY_DIAGONAL[1]]
    if "m" in likely:
        return "m", None
    if len(likely) == 1:
        size = diagonal * UNITS[likely[0]]
        return likely[0], (f"{path.name} is {diagonal:.4g} units across: read as {_unit_name(likely[0])} "
                           f"({size * 100:.1f} cm); pass --units if that is wrong")
    if len(likely) > 1:
        readings = " or ".join(f"{diagonal * UNITS[u] * 100:.3g} cm ({_unit_name(u)})" for u in likely)
        raise ObjectLibraryError(f"the unit of {path} is unclear: {diagonal:.4g} units across could be {readings}",
                                 fix)
    if POSSIBLE_DIAGONAL[0] <= diagonal <= POSSIBLE_DIAGONAL[1]:
        return "m", None
    raise ObjectLibraryError(
        f"{path} is {diagonal:.4g} units across: in metres, centimetres or millimetres that is no object a "
        f"table-top arm grasps ({diagonal * 1000:.3g} mm to {diagonal:.3g} m)", fix)


def _unit_name(unit: str) -> str:
    return {"m": "metres", "cm": "centimetres", "mm": "millimetres"}[unit]


def to_metres(surface: Surface, units: str | None, path: Path) -> None:
    """Scale ``surface`` to metres (guessing the unit unless given) and check the size it ends at."""
    diagonal = float(np.linalg.norm(surface.mesh.extents))
    unit, warning = choose_units(diagonal, units, path)
    if warning:
        log.warning(warning)
        surface.notes.append(f"read as {_unit_name(unit)}")
    surface.units = unit
    surface.mesh.apply_scale(UNITS[unit])
    if surface.colour_points is not None:
        surface.colour_points = surface.colour_points * UNITS[unit]
    size = diagonal * UNITS[unit]
    if not POSSIBLE_DIAGONAL[0] <= size <= POSSIBLE_DIAGONAL[1]:
        raise ObjectLibraryError(f"{path} in {_unit_name(unit)} is {size:.3g} m across, not an object a table-top "
                                 "arm grasps", "check --units (mm, cm or m)")


def thickness(mesh: trimesh.Trimesh) -> float:
    """Extent along the vertices' least principal direction (0 for a flat sheet)."""
    v = np.asarray(mesh.vertices) - mesh.vertices.mean(axis=0)
    axis = np.linalg.svd(v[:: max(1, len(v) // 20000)], full_matrices=False)[2][-1]
    proj = v @ axis
    return float(proj.max() - proj.min())


def repair(surface: Surface, path: Path) -> None:
    """Merge duplicate vertices, drop degenerate faces, fill small holes, make winding and normals consistent."""
    mesh = surface.mesh
    was_watertight = mesh.is_watertight
    mesh.merge_vertices()
    mesh.update_faces(mesh.nondegenerate_faces())
    mesh.update_faces(mesh.unique_faces())
    mesh.remove_unreferenced_vertices()
    if len(mesh.faces) == 0:
        raise ObjectLibraryError(f"mesh {path} has only degenerate triangles (no area)",
                                 "export the object's surface again")
    if thickness(mesh) < MIN_THICKNESS:
        raise ObjectLibraryError(f"mesh {path} is flat ({thickness(mesh) * 1000:.2g} mm thick): it has no volume",
                                 "give the object its thickness (e.g. Blender's Solidify modifier) and export it again")
    if not mesh.is_watertight:
        trimesh.repair.fill_holes(mesh)
    trimesh.repair.fix_normals(mesh, multibody=True)
    if mesh.is_watertight and mesh.volume < 0:
        mesh.invert()
    surface.watertight = bool(mesh.is_watertight)
    if surface.watertight and not was_watertight:
        surface.notes.append("repaired to a closed surface")
    if not surface.watertight:
        surface.notes.append("open surface: the collision model is its convex hull")
        log.warning("%s is not a closed surface even after repair (%d open edges): its collision model is the "
                    "convex hull (openings filled), the mass from the hull's volume; close the holes in your mesh "
                    "tool to get concave collision parts",
                    path.name, int(len(trimesh.grouping.group_rows(mesh.edges_sorted, require_count=1))))


def decimate(surface: Surface, path: Path, target: int | None = None) -> None:
    """Meshes over ``target`` (KEEP_FACES) faces are decimated to it (fast-simplification), or refused without it."""
    target = KEEP_FACES if target is None else target
    if len(surface.mesh.faces) <= target:
        return
    try:
        import fast_simplification  # noqa: F401  (trimesh's quadric decimation backend)
    except ImportError:
        raise ObjectLibraryError(
            f"mesh {path} has {len(surface.mesh.faces):,} faces, more than {target:,}",
            f"decimate it to {target:,} faces in your mesh tool, or `pip install fast-simplification`") from None
    before = len(surface.mesh.faces)
    log.info("decimating %s from %d to %d faces ...", path.name, before, target)
    surface.mesh = surface.mesh.simplify_quadric_decimation(face_count=target)
    surface.notes.append(f"decimated from {before} to {len(surface.mesh.faces)} faces")
