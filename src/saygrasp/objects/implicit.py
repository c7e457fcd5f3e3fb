"""Closed surfaces from implicit functions: signed distances of convex primitives, their union, and
a marching-tetrahedra mesher (numpy only).

The generated objects (``unseen_shapes.py``) join primitives and roughen surfaces in this form:
a union of overlapping solids is one closed surface only after a boolean union, which trimesh does
not do without an extra engine, and marching tetrahedra on the union's distance field gives that
surface directly. Tetrahedra (six per grid cube, all cut along the cube's main diagonal, so that
neighbouring cubes agree on their shared faces) have no ambiguous cases: every edge of the output
is shared by exactly two triangles, so the mesh is watertight by construction.

A field is a function ``f(points (N, 3)) -> (N,)``, negative inside, in metres.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import fast_simplification
import numpy as np
import trimesh
from numpy.typing import NDArray

Field = Callable[[NDArray[np.float64]], NDArray[np.float64]]

# The cube's corners as (dx, dy, dz) and the six tetrahedra around its main diagonal (0 -> 7).
_CORNERS = np.array([[(c >> 0) & 1, (c >> 1) & 1, (c >> 2) & 1] for c in range(8)])
_TETS = np.array([[0, 1, 3, 7], [0, 1, 5, 7], [0, 2, 3, 7], [0, 2, 6, 7], [0, 4, 5, 7], [0, 4, 6, 7]])
# Where an edge's crossing may sit: never on a grid point, so no triangle collapses to a line.
_T_CLAMP = 0.02


@dataclass(frozen=True)
class Primitive:
    """A convex solid: ``kind`` box | cylinder | sphere | capsule | ellipsoid, posed by ``T`` (4x4,
    primitive frame -> object frame). ``size``: box half-extents; cylinder / capsule (radius, radius,
    half-length of the axis, z); sphere (r, r, r); ellipsoid its semi-axes."""

    kind: str
    size: tuple[float, float, float]
    T: NDArray[np.float64]

    def local(self, points: NDArray[np.float64]) -> NDArray[np.float64]:
        R, t = self.T[:3, :3], self.T[:3, 3]
        return (points - t) @ R

    def distance(self, points: NDArray[np.float64]) -> NDArray[np.float64]:
        """Signed distance (exact for all but the ellipsoid, whose zero set is exact)."""
        p = self.local(points)
        a, b, c = self.size
        if self.kind == "box":
            q = np.abs(p) - np.array(self.size)
            return np.linalg.norm(np.maximum(q, 0.0), axis=1) + np.minimum(q.max(axis=1), 0.0)
        if self.kind == "cylinder":
            d = np.c_[np.linalg.norm(p[:, :2], axis=1) - a, np.abs(p[:, 2]) - c]
            return np.minimum(d.max(axis=1), 0.0) + np.linalg.norm(np.maximum(d, 0.0), axis=1)
        if self.kind == "capsule":
            z = np.clip(p[:, 2], -c, c)
            return np.linalg.norm(p - np.c_[np.zeros_like(z), np.zeros_like(z), z], axis=1) - a
        if self.kind == "sphere":
            return np.linalg.norm(p, axis=1) - a
        if self.kind == "ellipsoid":
            return (np.linalg.norm(p / np.array(self.size), axis=1) - 1.0) * min(self.size)
        raise ValueError(f"unknown primitive {self.kind!r}")

    def mesh(self) -> trimesh.Trimesh:
        """The exact convex solid as a closed mesh (the collision part)."""
        a, b, c = self.size
        if self.kind == "box":
            m = trimesh.creation.box(extents=[2 * a, 2 * b, 2 * c])
        elif self.kind == "cylinder":
            m = trimesh.creation.cylinder(radius=a, height=2 * c, sections=32)
        elif self.kind == "capsule":
            m = trimesh.creation.capsule(height=2 * c, radius=a, count=[16, 16])
        else:
            m = trimesh.creation.icosphere(subdivisions=3, radius=1.0)
            m.apply_scale([a, b, c] if self.kind == "ellipsoid" else a)
        m.apply_transform(self.T)
        return m

    def half_extent(self, axis: NDArray[np.float64]) -> float:
        """Half the solid's width along the unit vector ``axis`` (object frame)."""
        u = self.T[:3, :3].T @ axis
        a, b, c = self.size
        if self.kind == "box":
            return float(np.abs(u) @ np.array(self.size))
        if self.kind in ("cylinder", "capsule"):
            radial = a * float(np.linalg.norm(u[:2]))
            return radial + c * abs(float(u[2])) + (a * abs(float(u[2])) if self.kind == "capsule" else 0.0)
        return float(np.linalg.norm(u * np.array(self.size)))


def union(primitives: Sequence[Primitive], blend: float = 0.0) -> Field:
    """The union's field: the smallest of the distances, with a fillet of about ``blend`` m where two
    surfaces meet (a polynomial smooth minimum; at most blend / 4 of material added in a crease). Parts
    that touch along a line would otherwise meet inside one grid cell."""
    def f(points: NDArray[np.float64]) -> NDArray[np.float64]:
        d = [p.distance(points) for p in primitives]
        out = d[0]
        for other in d[1:]:
            if blend > 0:
                h = np.maximum(blend - np.abs(out - other), 0.0) / blend
                out = np.minimum(out, other) - h * h * blend / 4
            else:
                out = np.minimum(out, other)
        return out
    return f


def _sample(f: Field, lo, hi, step: float, offset: float = 0.0):
    """The field on a grid over [lo, hi] grown by two steps (shifted by ``offset`` steps), with the grid's
    rim forced outside so that every surface closes inside it: (points (N, 3), values (nx, ny, nz))."""
    lo = np.asarray(lo, dtype=float) - (2 - offset) * step
    n = np.ceil((np.asarray(hi, dtype=float) + 2 * step - lo) / step).astype(int) + 1
    axes = [lo[i] + step * np.arange(n[i]) for i in range(3)]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    values = f(grid)
    values = np.where(values == 0.0, 1e-12, values).reshape(n)  # no value exactly on the surface
    values[[0, -1], :, :] = values[:, [0, -1], :] = values[:, :, [0, -1]] = 1.0
    return grid, values


def _crossings(grid, flat, a, b):
    """Where the surface crosses the grid edges a-b (linear in the field, never on a grid point)."""
    t = np.clip(flat[a] / (flat[a] - flat[b]), _T_CLAMP, 1 - _T_CLAMP)
    return grid[a] + t[:, None] * (grid[b] - grid[a])


def _surface_cells(inside: NDArray[np.bool_]) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """The grid cells with corners on both sides of the surface (only they hold surface): their (i, j, k)
    and their eight corners' flat grid indices."""
    n = np.array(inside.shape)
    cube = np.stack([inside[dx:n[0] - 1 + dx, dy:n[1] - 1 + dy, dz:n[2] - 1 + dz] for dx, dy, dz in _CORNERS], -1)
    active = np.argwhere(cube.any(-1) & ~cube.all(-1))
    if not len(active):
        raise ValueError("the field has no surface inside the grid")
    return active, np.ravel_multi_index(tuple((active[:, None, :] + _CORNERS[None]).T), n).T


def mesh_field(f: Field, lo, hi, step: float) -> trimesh.Trimesh:
    """The closed surface f = 0 over [lo, hi]: surface nets (few triangles), on a shifted grid when a
    cell joined two sheets, else marching tetrahedra (always closed, five times the triangles)."""
    for offset in (0.0, 0.37):
        mesh = surface_nets(f, lo, hi, step, offset)
        if closed(mesh):
            return mesh
    return polygonize(f, lo, hi, step)


def _oriented(vertices, faces, outward) -> trimesh.Trimesh:
    """Triangles turned so that each normal points along its ``outward`` vector."""
    tri = vertices[faces]
    flip = np.einsum("ij,ij->i", np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), outward) < 0
    faces = faces.copy()
    faces[flip] = faces[flip][:, ::-1]
    return trimesh.Trimesh(vertices, faces, process=False)


def surface_nets(f: Field, lo, hi, step: float, offset: float = 0.0) -> trimesh.Trimesh:
    """The surface f = 0 as naive surface nets: one vertex per grid cell the surface passes (the mean of
    its edge crossings), two triangles per grid edge it crosses. About a fifth of the triangles of
    ``polygonize``; a cell where two sheets meet can join four triangles at one edge (check ``closed``)."""
    grid, values = _sample(f, lo, hi, step, offset)
    n, flat, inside = np.array(values.shape), values.reshape(-1), values < 0
    active, corner_ids = _surface_cells(inside)
    cell_index = np.full(n - 1, -1, dtype=np.int64)
    cell_index[tuple(active.T)] = np.arange(len(active))
    edges = np.array([(c, c | (1 << ax)) for c in range(8) for ax in range(3) if not c & (1 << ax)])  # the 12
    a, b = corner_ids[:, edges[:, 0]], corner_ids[:, edges[:, 1]]
    cut = (flat[a] < 0) != (flat[b] < 0)
    total = np.zeros((len(active), 3))
    np.add.at(total, np.nonzero(cut)[0], _crossings(grid, flat, a[cut], b[cut]))
    points = total / cut.sum(axis=1, keepdims=True)
    faces = []
    for ax in range(3):
        # Grid edges along ax whose ends differ, with the four cells around them.
        u, w = [d for d in range(3) if d != ax]
        lo_idx = [slice(0, n[d] - 1) if d == ax else slice(1, n[d] - 1) for d in range(3)]
        sa = inside[tuple(lo_idx)]
        hi_idx = [slice(1, n[d]) if d == ax else slice(1, n[d] - 1) for d in range(3)]
        sb = inside[tuple(hi_idx)]
        idx = np.argwhere(sa != sb)
        idx[:, u] += 1
        idx[:, w] += 1
        ring = []
        for du, dw in ((1, 1), (0, 1), (0, 0), (1, 0)):
            c = idx.copy()
            c[:, u] -= du
            c[:, w] -= dw
            ring.append(cell_index[tuple(c.T)])
        q = np.stack(ring, axis=1)
        # The ring runs counter-clockwise in the (u, w) plane, so it faces u x w (+x, -y, +z); it must face
        # from the edge's inside end to its outside one. Turned as a whole quad, never triangle by triangle.
        facing = -1.0 if ax == 1 else 1.0
        turn = np.where(inside[tuple(idx.T)], 1.0, -1.0) * facing < 0
        q[turn] = q[turn][:, ::-1]
        faces += [q[:, [0, 1, 2]], q[:, [0, 2, 3]]]
    return trimesh.Trimesh(points, np.concatenate(faces), process=False)


def polygonize(f: Field, lo: NDArray[np.float64], hi: NDArray[np.float64], step: float) -> trimesh.Trimesh:
    """The closed surface f = 0 inside the box [lo, hi] (grown by two steps) by marching tetrahedra,
    sampled every ``step`` m: always watertight, about 9 triangles per step squared of surface."""
    grid, values = _sample(f, lo, hi, step)
    _, corner_ids = _surface_cells(values < 0)
    tets = corner_ids[:, _TETS].reshape(-1, 4)
    flat = values.reshape(-1)
    tin = flat[tets] < 0
    count = tin.sum(axis=1)
    keep = (count > 0) & (count < 4)
    tets, tin, count = tets[keep], tin[keep], count[keep]
    # Each tet's corners inside-first: one or three inside gives a triangle, two a quad.
    order = np.argsort(~tin, axis=1, kind="stable")
    v, tin = np.take_along_axis(tets, order, axis=1), np.take_along_axis(tin, order, axis=1)
    one, three, two = count == 1, count == 3, count == 2
    e_tri = np.concatenate([
        np.stack([v[one][:, [0, 1]], v[one][:, [0, 2]], v[one][:, [0, 3]]], 1),
        np.stack([v[three][:, [0, 3]], v[three][:, [1, 3]], v[three][:, [2, 3]]], 1),
        np.stack([v[two][:, [0, 2]], v[two][:, [0, 3]], v[two][:, [1, 3]]], 1),
        np.stack([v[two][:, [0, 2]], v[two][:, [1, 3]], v[two][:, [1, 2]]], 1),
    ])  # (triangles, 3 edges, 2 grid points)
    tets_of = np.concatenate([v[one], v[three], v[two], v[two]])
    ins = np.concatenate([tin[one], tin[three], tin[two], tin[two]])
    key = np.sort(e_tri, axis=2)
    key = key[..., 0].astype(np.int64) * flat.size + key[..., 1]
    uniq, index = np.unique(key.reshape(-1), return_inverse=True)
    vertices = _crossings(grid, flat, uniq // flat.size, uniq % flat.size)
    corners = grid[tets_of]  # out: from the tet's inside corners to its outside ones
    out = (corners * (~ins)[..., None]).sum(1) / (~ins).sum(1, keepdims=True) \
        - (corners * ins[..., None]).sum(1) / ins.sum(1, keepdims=True)
    return _oriented(vertices, index.reshape(-1, 3), out)


def project(mesh: trimesh.Trimesh, f: Field, iterations: int = 2, h: float = 1e-4) -> trimesh.Trimesh:
    """Newton steps that move each vertex onto f = 0 (flat faces come out flat, edges sharper)."""
    v = np.asarray(mesh.vertices, dtype=float).copy()
    for _ in range(iterations):
        value = f(v)
        grad = np.stack([(f(v + h * e) - f(v - h * e)) / (2 * h) for e in np.eye(3)], axis=1)
        norm2 = np.maximum((grad ** 2).sum(axis=1), 1e-12)
        step = (value / norm2)[:, None] * grad
        v -= np.clip(step, -h * 20, h * 20)  # never further than 2 mm: a vertex stays near its cell
    return trimesh.Trimesh(v, np.asarray(mesh.faces), process=False)


def decimate(mesh: trimesh.Trimesh, faces: int) -> trimesh.Trimesh:
    """Quadric decimation to about ``faces`` faces, or 1.6 or 2.5 times that where fewer would open the
    mesh (a collapse can join two sheets); the mesh as it was where all would."""
    for target in (faces, int(1.6 * faces), int(2.5 * faces)):
        if len(mesh.faces) <= target:
            return mesh
        v, f = fast_simplification.simplify(np.asarray(mesh.vertices, dtype=np.float32), np.asarray(mesh.faces),
                                            target_reduction=1.0 - target / len(mesh.faces))
        out = trimesh.Trimesh(np.asarray(v, dtype=float), f, process=False)
        out.remove_unreferenced_vertices()
        if closed(out):
            return out
    return mesh


def closed(mesh: trimesh.Trimesh) -> bool:
    """Watertight, consistently wound, of positive volume."""
    return bool(mesh.is_watertight and mesh.is_winding_consistent and mesh.volume > 0)
