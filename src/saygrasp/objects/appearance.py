"""An object's appearance baked onto its own mesh: a texture atlas that MuJoCo renders.

MuJoCo draws a mesh in one colour unless it has texture coordinates and a texture image; it has no
vertex colours. Every coloured source (a user's textured OBJ/GLB, a scan with vertex colours, a
generated pattern) is therefore reduced to one thing: a function from surface points to colour. It
is baked onto the model mesh (after unit conversion, decimation and repair, so the visual is the
shape the library uses), each triangle getting one texel of an atlas (the mesh is first split
into triangles no longer than ``DETAIL``).

The visual mesh repeats each triangle's corners (a vertex has one texture coordinate in MuJoCo), and
carries the model mesh's smooth vertex normals, so shading is what the untextured mesh shows. Two
differences remain, both from MuJoCo multiplying the texture by the light: where light sums above 1
it is clamped (a textured surface is then dimmer than a plain one; the worlds' lights sum to about 1
at most, sim/build.py), and highlights take the texture's colour instead of white.
Written by hand because no installed library bakes an atlas for a mesh without UVs (xatlas would
unwrap, but it is not a dependency, and a texel-per-triangle atlas is 20 lines).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh
from numpy.typing import NDArray
from PIL import Image
from scipy.spatial import cKDTree

ColourAt = Callable[[NDArray[np.float64]], NDArray[np.float64]]  # (N, 3) points -> (N, 3) rgb in [0, 1]

DETAIL = 0.006  # m: the visual's longest triangle edge: colour changes ~4 camera pixels apart at 0.7 m are drawn
MAX_VISUAL_FACES = 60_000  # a larger surface gets coarser triangles instead (a 50 k-face user mesh stays as it is)
# Where in a triangle its colour is looked up (barycentric weights), averaged: the centre and three around it.
BAKE_POINTS = ((1 / 3, 1 / 3, 1 / 3), (2 / 3, 1 / 6, 1 / 6), (1 / 6, 2 / 3, 1 / 6), (1 / 6, 1 / 6, 2 / 3))
CREASE_DEG = 40.0  # triangles bending more than this from each other meet at a sharp edge in the shading
UNIFORM_STD = 0.02  # rgb spread below which a surface is one flat colour: no texture is written
VIEW_ELEVATION = np.radians(50.0)  # how high a person's eyes or the cameras look down on the table from


@dataclass(frozen=True)
class Baked:
    """A visual mesh (triangle corners repeated), its texture coordinates and normals, and the atlas image."""

    vertices: NDArray[np.float64]  # (3F, 3)
    normals: NDArray[np.float64]  # (3F, 3)
    uv: NDArray[np.float64]  # (3F, 2), OBJ convention: v = 0 at the image's bottom row
    image: NDArray[np.uint8]  # (H, W, 3)


def visual_mesh(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    """The model mesh with no edge longer than ``DETAIL`` (coarser where that would pass
    ``MAX_VISUAL_FACES``): one colour per triangle then draws the surface's colours at that detail."""
    edge = max(DETAIL, float(np.sqrt(4.0 * mesh.area / (np.sqrt(3.0) * MAX_VISUAL_FACES))))
    longest = float(mesh.edges_unique_length.max()) if len(mesh.edges_unique) else 0.0
    if longest <= edge:
        return mesh
    vertices, faces = trimesh.remesh.subdivide_to_size(mesh.vertices, mesh.faces, max_edge=edge, max_iter=12)
    return trimesh.Trimesh(vertices, faces, process=False)


def bake(mesh: trimesh.Trimesh, colour_at: ColourAt) -> Baked:
    """One texel per triangle of ``visual_mesh(mesh)``: the mean of ``colour_at`` at four points inside it.

    All three corners of a triangle sit on its texel's centre, so the texture does not change across a
    triangle: the renderer never reads a coarser mipmap level (a sliver seen edge-on would, and mix in
    other triangles' texels) and the bilinear lookup at a texel's centre is that texel alone."""
    fine = visual_mesh(mesh)
    tri = np.asarray(fine.triangles, dtype=float)  # (F, 3, 3)
    faces = len(tri)
    points = np.einsum("kj,fjd->fkd", np.asarray(BAKE_POINTS), tri).reshape(-1, 3)
    rgb = np.clip(np.asarray(colour_at(points), dtype=float).reshape(faces, len(BAKE_POINTS), 3), 0.0, 1.0)
    width = int(np.ceil(np.sqrt(faces)))
    height = int(np.ceil(faces / width))
    image = np.empty((height * width, 3), dtype=np.uint8)
    image[:] = np.round(rgb.mean(axis=(0, 1)) * 255).astype(np.uint8)  # texels no triangle uses
    image[:faces] = np.round(rgb.mean(axis=1) * 255).astype(np.uint8)
    row, col = np.divmod(np.arange(faces), width)
    uv = np.stack([(col + 0.5) / width, 1.0 - (row + 0.5) / height], axis=1)  # texel centres, v up
    return Baked(tri.reshape(-1, 3), corner_normals(fine).reshape(-1, 3), np.repeat(uv, 3, axis=0),
                 image.reshape(height, width, 3))


def corner_normals(mesh: trimesh.Trimesh, crease_deg: float = CREASE_DEG) -> NDArray[np.float64]:
    """(F, 3, 3) normal at each triangle corner: the area-weighted mean of the normals of the triangles
    around that vertex that bend less than ``crease_deg`` from this one. Curved surfaces shade smoothly,
    a box's edges stay sharp (MuJoCo's own normals for a mesh without them do the same)."""
    faces = np.asarray(mesh.faces)
    around = np.asarray(mesh.vertex_faces)[faces]  # (F, 3, D), -1 padded
    fn = np.asarray(mesh.face_normals, dtype=float)
    area = np.asarray(mesh.area_faces, dtype=float)
    valid = around >= 0
    nb = fn[np.where(valid, around, 0)]  # (F, 3, D, 3)
    keep = valid & (np.einsum("fkdj,fj->fkd", nb, fn) >= np.cos(np.radians(crease_deg)))
    summed = np.einsum("fkd,fkdj->fkj", keep * area[np.where(valid, around, 0)], nb)
    norm = np.linalg.norm(summed, axis=-1, keepdims=True)
    return np.where(norm > 1e-12, summed / np.maximum(norm, 1e-12), fn[:, None, :])


def seen_weights(normals: NDArray[np.float64], views: int = 8) -> NDArray[np.float64]:
    """How much of each surface element (by its normal, model frame, z up) a viewer sees from
    ``VIEW_ELEVATION`` up, averaged round the object: tops count most, the underside not at all."""
    az = np.linspace(0.0, 2 * np.pi, views, endpoint=False)
    to_eye = np.stack([np.cos(az) * np.cos(VIEW_ELEVATION), np.sin(az) * np.cos(VIEW_ELEVATION),
                       np.full(views, np.sin(VIEW_ELEVATION))], axis=1)
    return np.maximum(np.asarray(normals, dtype=float) @ to_eye.T, 0.0).mean(axis=1)


def texture_colours(visual_path: Path, texture_path: Path) -> ColourAt:
    """``colour_at`` of a visual written by ``write_visual`` (or any OBJ whose triangles each read one
    texel): the texel of the nearest triangle centre. What perception expects a textured object to show."""
    mesh = trimesh.load(str(visual_path), force="mesh", process=False)
    image = np.asarray(Image.open(texture_path).convert("RGB"), dtype=float) / 255.0
    uv = np.asarray(mesh.visual.uv, dtype=float)[np.asarray(mesh.faces)].mean(axis=1)
    h, w = image.shape[:2]
    rows = np.clip(((1.0 - uv[:, 1]) * h).astype(int), 0, h - 1)
    cols = np.clip((uv[:, 0] * w).astype(int), 0, w - 1)
    return nearest_colour(np.asarray(mesh.triangles_center), image[rows, cols])


def nearest_colour(points: NDArray[np.float64], rgb: NDArray[np.float64]) -> ColourAt:
    """``colour_at`` of the nearest of coloured surface samples (a user mesh's texture or vertex colours)."""
    tree = cKDTree(np.asarray(points, dtype=float))
    colours = np.asarray(rgb, dtype=float)

    def colour_at(query: NDArray[np.float64]) -> NDArray[np.float64]:
        _, idx = tree.query(np.asarray(query, dtype=float), k=1)
        return colours[idx]

    return colour_at


def is_uniform(rgb: NDArray[np.float64] | None) -> bool:
    """Whether colour samples are one flat colour (then the rgba says it all and no texture is written)."""
    return rgb is None or len(rgb) == 0 or float(np.asarray(rgb, dtype=float).std(axis=0).max()) < UNIFORM_STD


def write_visual(baked: Baked, mesh_path: Path, texture_path: Path) -> None:
    """``visual.obj`` and its ``texture.png``. Corners at one place share a ``v`` line and corners with one
    normal a ``vn`` line; each triangle has one ``vt`` (its texel): a third of the repeated-corner file."""
    v, v_idx = np.unique(np.round(baked.vertices, 5), axis=0, return_inverse=True)
    n, n_idx = np.unique(np.round(baked.normals, 3), axis=0, return_inverse=True)
    uv = baked.uv[::3]
    corners = np.stack([v_idx.ravel() + 1, np.repeat(np.arange(1, len(uv) + 1), 3), n_idx.ravel() + 1], axis=1)
    lines = [f"# saygrasp visual mesh: texture {texture_path.name}, one texel per triangle\n"]
    lines += [f"v {x:.5f} {y:.5f} {z:.5f}\n" for x, y, z in v]
    lines += [f"vt {a:.6f} {b:.6f}\n" for a, b in uv]
    lines += [f"vn {x:.3f} {y:.3f} {z:.3f}\n" for x, y, z in n]
    lines += ["f {} {} {}\n".format(*("/".join(map(str, c)) for c in tri)) for tri in corners.reshape(-1, 3, 3)]
    mesh_path.write_text("".join(lines))
    Image.fromarray(baked.image).save(texture_path, optimize=True)
