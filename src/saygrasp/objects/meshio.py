"""Load, check and normalise object meshes.

Model frame (what every stage assumes): metres, z up, origin at the centre of
the resting footprint, so the object stands on z = 0. The footprint is the set
of vertices within ``FOOTPRINT_BAND`` of the lowest point; its centre is the
centre of their xy bounding box (for a mug: the middle of its base, not of the
whole mug including the handle).
"""

from __future__ import annotations

import hashlib
import logging
from pathlib import Path

import numpy as np
import trimesh

from saygrasp.core.errors import ObjectLibraryError

log = logging.getLogger(__name__)

FOOTPRINT_BAND = 0.002  # m
# Everyday graspable objects are between a few millimetres and a metre or so.
MAX_EXTENT = 2.0  # m
MIN_EXTENT = 0.003  # m
# A mesh already in the model frame within this distance is used unchanged.
FRAME_TOLERANCE = 5e-4  # m

_UP_ROTATIONS = {
    "+z": np.eye(3),
    "-z": np.diag([1.0, -1.0, -1.0]),
    "+y": np.array([[1.0, 0, 0], [0, 0, -1.0], [0, 1.0, 0]]),  # y -> z
    "-y": np.array([[1.0, 0, 0], [0, 0, 1.0], [0, -1.0, 0]]),
    "+x": np.array([[0, 0, -1.0], [0, 1.0, 0], [1.0, 0, 0]]),  # x -> z
    "-x": np.array([[0, 0, 1.0], [0, 1.0, 0], [-1.0, 0, 0]]),
}


def file_sha256(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def load_mesh(path: Path) -> trimesh.Trimesh:
    """Read a mesh file (OBJ/STL/PLY/GLB) and check it; ObjectLibraryError when unusable."""
    path = Path(path)
    if not path.is_file():
        raise ObjectLibraryError(
            f"mesh file {path} does not exist",
            "put the mesh next to object.yaml or correct the 'mesh' field",
        )
    try:
        mesh = trimesh.load(str(path), force="mesh", process=True)
    except Exception as err:  # trimesh raises many types for broken files
        raise ObjectLibraryError(
            f"cannot read mesh {path}: {type(err).__name__}: {err}",
            "re-export it as OBJ, STL, PLY or GLB from your CAD tool",
        ) from None
    if not isinstance(mesh, trimesh.Trimesh):
        raise ObjectLibraryError(
            f"mesh {path} holds no triangle mesh (got {type(mesh).__name__})",
            "export the object's surface as triangles (not points or lines)",
        )
    check_mesh(mesh, path)
    return mesh


def check_mesh(mesh: trimesh.Trimesh, path: Path | str) -> None:
    """Refuse empty, non-finite and absurdly sized meshes, with the likely unit mistake."""
    if len(mesh.faces) == 0 or len(mesh.vertices) < 4:
        raise ObjectLibraryError(
            f"mesh {path} is empty ({len(mesh.vertices)} vertices, {len(mesh.faces)} faces)",
            "export the object's surface again; the file has no triangles",
        )
    if not np.all(np.isfinite(mesh.vertices)):
        raise ObjectLibraryError(
            f"mesh {path} has NaN or infinite vertex coordinates",
            "repair the mesh in your CAD tool (remove degenerate vertices) and export it again",
        )
    size = float(np.max(mesh.extents))
    if size > MAX_EXTENT:
        unit = "millimetres" if size > 50 else "centimetres"
        factor = 1000 if unit == "millimetres" else 100
        raise ObjectLibraryError(
            f"mesh {path} is {size:.3g} m across (is it in {unit}?)",
            f"scale it to metres (divide coordinates by {factor}); object meshes must be in metres",
        )
    if size < MIN_EXTENT:
        raise ObjectLibraryError(
            f"mesh {path} is only {size * 1000:.3g} mm across (is it in the wrong unit?)",
            "scale it to metres (an apple is about 0.075 m across)",
        )


def footprint_centre(vertices: np.ndarray) -> np.ndarray:
    """(x, y) centre of the vertices within FOOTPRINT_BAND of the lowest point."""
    z0 = vertices[:, 2].min()
    foot = vertices[vertices[:, 2] < z0 + FOOTPRINT_BAND, :2]
    return 0.5 * (foot.min(axis=0) + foot.max(axis=0))


def normalising_transform(mesh: trimesh.Trimesh, up_axis: str = "+z") -> np.ndarray:
    """4x4 ``T_model_file``: rotate ``up_axis`` to +z, then put the footprint centre at the origin."""
    T = np.eye(4)
    T[:3, :3] = _UP_ROTATIONS[up_axis]
    v = mesh.vertices @ T[:3, :3].T
    cxy = footprint_centre(v)
    T[:3, 3] = [-cxy[0], -cxy[1], -v[:, 2].min()]
    return T


def is_model_frame(mesh: trimesh.Trimesh) -> bool:
    T = normalising_transform(mesh)
    return bool(np.all(np.abs(T[:3, 3]) < FRAME_TOLERANCE))


def closed_mesh_volume(path: Path) -> float:
    """Volume of a closed mesh file (m^3); a fast path for the plain OBJ files saygrasp writes."""
    path = Path(path)
    if path.suffix.lower() == ".obj":
        verts, faces = [], []
        for line in path.read_text().splitlines():
            if line.startswith("v "):
                verts.append([float(x) for x in line.split()[1:4]])
            elif line.startswith("f "):
                idx = [int(tok.split("/")[0]) - 1 for tok in line.split()[1:]]
                faces += [[idx[0], idx[k], idx[k + 1]] for k in range(1, len(idx) - 1)]
        if verts and faces:
            tri = np.asarray(verts)[np.asarray(faces)]
            return abs(float(np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum()) / 6.0)
    mesh = trimesh.load(str(path), force="mesh", process=False)
    return float(abs(mesh.convex_hull.volume))
