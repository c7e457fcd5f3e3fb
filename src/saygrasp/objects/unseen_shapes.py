"""The shape families of the generated objects (``unseen.py``), each drawn from a numpy Generator.

- ``superquadric``: a superellipsoid, |x/a|^(2/e2) + |y/b|^(2/e2))^(e2/e1) + |z/c|^(2/e1) <= 1 with both
  exponents in (0.2, 2] (convex: from box-like through round to diamond-like) and random semi-axes. The
  mesh is the hull of a dense parametric sampling, and its own collision part.
- ``compound``: 2-3 convex primitives (box, cylinder, sphere, capsule, ellipsoid), each one attached to
  the surface of one before it along an axis, overlapping it: a box with a handle, a ball on a peg, an L.
  The surface is the union's (meshed from its distance field); the collision parts are the primitives.
- ``scan``: a scanned-looking solid: a lumpy blob, a superellipsoid, a bent one or a compound, with
  bumps and dents of 1.5-5 mm, meshed, then every vertex moved along its normal by up to 1-2 mm.
  Collision: the hull, the hulls of the primitives' regions (compound) or of slabs along a bent shape.

Sizes here are only rough: ``unseen.py`` turns each shape onto its most stable side and scales it
into the limits a parallel gripper takes.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import trimesh
from numpy.typing import NDArray

from saygrasp.objects.implicit import Field, Primitive, closed, decimate, mesh_field, project, union

FAMILIES = ("superquadric", "compound", "scan")
KINDS = ("box", "cylinder", "sphere", "capsule", "ellipsoid")
MAX_FACES = 6000  # visual surface after decimation: a few thousand faces, like the built-ins
AXES = np.vstack([np.eye(3), -np.eye(3)])
BLEND = 0.003  # m: the fillet where parts meet (moulded parts have one; at most 0.75 mm of added material)


@dataclass
class Shape:
    """A closed surface in an arbitrary frame and what its collision parts are: ``parts`` (convex
    meshes, transformed with the surface) and ``groups`` (vertex indices of the surface: each part is
    the hull of those vertices where they end up)."""

    mesh: trimesh.Trimesh
    family: str
    detail: str
    parts: list[trimesh.Trimesh] = field(default_factory=list)
    groups: list[NDArray[np.int64]] = field(default_factory=list)


def _step(lo: NDArray[np.float64], hi: NDArray[np.float64]) -> float:
    """Grid spacing of the mesher: about 60 samples across, 1.5-3 mm."""
    return float(np.clip(np.max(hi - lo) / 60.0, 0.0015, 0.003))


# ---------------------------------------------------------------- superquadrics


def _signed_power(x: NDArray[np.float64], e: float) -> NDArray[np.float64]:
    return np.sign(x) * np.abs(x) ** e


def superellipsoid_points(semi: NDArray[np.float64], e1: float, e2: float, rings: int = 40) -> NDArray[np.float64]:
    """Points of the superellipsoid's surface on a (latitude, longitude) grid."""
    eta = np.linspace(-np.pi / 2, np.pi / 2, rings + 1)
    omega = np.linspace(-np.pi, np.pi, 2 * rings, endpoint=False)
    E, W = np.meshgrid(eta, omega, indexing="ij")
    ce, se = _signed_power(np.cos(E), e1), _signed_power(np.sin(E), e1)
    x = semi[0] * ce * _signed_power(np.cos(W), e2)
    y = semi[1] * ce * _signed_power(np.sin(W), e2)
    return np.c_[x.ravel(), y.ravel(), semi[2] * se.ravel()]


def superellipsoid_field(semi: NDArray[np.float64], e1: float, e2: float) -> Field:
    """Distance along the ray from the centre to the surface (signed, exact on the surface)."""
    def f(p: NDArray[np.float64]) -> NDArray[np.float64]:
        q = np.abs(p) / semi
        inner = (q[:, 0] ** (2 / e2) + q[:, 1] ** (2 / e2)) ** (e2 / e1) + q[:, 2] ** (2 / e1)
        r = np.linalg.norm(p, axis=1)
        return r * (1.0 - np.maximum(inner, 1e-12) ** (-e1 / 2))
    return f


def _exponents(rng: np.random.Generator) -> tuple[float, float]:
    # (0.2, 2]: 0.2 is box-like with slightly rounded edges, 1 round, 2 a diamond; all convex.
    return float(2.0 - rng.uniform(0.0, 1.8)), float(2.0 - rng.uniform(0.0, 1.8))


def _semi_axes(rng: np.random.Generator) -> NDArray[np.float64]:
    # One long, one narrow, one in between, in a random order (the resting side is found later).
    semi = np.array([rng.uniform(0.015, 0.085), rng.uniform(0.012, 0.035), rng.uniform(0.012, 0.07)])
    return rng.permutation(semi)


def superquadric(rng: np.random.Generator) -> Shape:
    e1, e2 = _exponents(rng)
    # Its shortest semi-axis vertical: where it rests when its poles are flat (e1 < 1), its symmetry axes
    # then along the model frame's. A pointed one (e1 > 1) is turned onto a side by unseen_design.
    semi = _semi_axes(rng)
    semi = np.r_[np.sort(semi)[:0:-1][rng.permutation(2)], semi.min()]
    # Rounded to a micrometre: the poles' repeated points otherwise leave qhull's hull open.
    mesh = trimesh.convex.convex_hull(np.unique(superellipsoid_points(semi, e1, e2).round(6), axis=0))
    detail = f"superellipsoid e1 {e1:.2f} e2 {e2:.2f}"
    return Shape(mesh, "superquadric", detail, parts=[mesh.copy()])


# ---------------------------------------------------------------- compounds


def _primitive(rng: np.random.Generator, kind: str, axis: NDArray[np.float64], centre: NDArray[np.float64]) -> Primitive:
    """A primitive of ``kind`` with random size, its own z axis (the cylinder's, capsule's) along ``axis``."""
    if kind == "box":
        size = tuple(rng.uniform(0.01, 0.045, 3))
    elif kind == "cylinder":
        r = rng.uniform(0.008, 0.032)
        size = (r, r, rng.uniform(0.012, 0.07))
    elif kind == "capsule":
        r = rng.uniform(0.006, 0.022)
        size = (r, r, rng.uniform(0.01, 0.05))
    elif kind == "sphere":
        size = (rng.uniform(0.012, 0.034),) * 3
    else:
        size = tuple(rng.uniform(0.012, 0.045, 3))
    T = np.eye(4)
    T[:3, :3] = trimesh.geometry.align_vectors([0, 0, 1], axis)[:3, :3]
    T[:3, 3] = centre
    return Primitive(kind, tuple(float(s) for s in size), T)


def _surface_point(prim: Primitive, start: NDArray[np.float64], d: NDArray[np.float64]) -> NDArray[np.float64]:
    """Where the ray from ``start`` (inside ``prim``) along ``d`` leaves it (bisection)."""
    lo, hi = 0.0, 2.0 * prim.half_extent(d) + 0.2
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if prim.distance((start + mid * d)[None])[0] < 0:
            lo = mid
        else:
            hi = mid
    return start + lo * d


def compound_primitives(rng: np.random.Generator) -> list[Primitive]:
    """2-3 primitives; each after the first sticks out of one before it along an axis, overlapping it."""
    count = int(rng.choice([2, 3]))
    prims = [_primitive(rng, str(rng.choice(KINDS)), AXES[int(rng.integers(3))], np.zeros(3))]
    for _ in range(count - 1):
        parent = prims[int(rng.integers(len(prims)))]
        d = AXES[int(rng.integers(6))]
        # Start off the parent's centre across d (up to half its width), so parts join off-centre too.
        across = [a for a in AXES[:3] if abs(a @ d) < 0.5]
        start = parent.T[:3, 3].copy()
        for a in across:
            start += a * rng.uniform(-0.5, 0.5) * parent.half_extent(a) * 0.9
        if parent.distance(start[None])[0] >= 0:
            start = parent.T[:3, 3].copy()
        hit = _surface_point(parent, start, d)
        kind = str(rng.choice(KINDS))
        axis = d if rng.random() < 0.6 else across[int(rng.integers(2))]
        child = _primitive(rng, kind, axis, np.zeros(3))
        half = child.half_extent(d)
        sink = rng.uniform(0.25, 0.5) * min(half, parent.half_extent(d))
        T = child.T.copy()
        T[:3, 3] = hit + (half - sink) * d
        prims.append(Primitive(child.kind, child.size, T))
    return prims


def _bounds(prims: list[Primitive]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    meshes = [p.mesh() for p in prims]
    return np.min([m.bounds[0] for m in meshes], axis=0), np.max([m.bounds[1] for m in meshes], axis=0)


def compound(rng: np.random.Generator) -> Shape:
    prims = compound_primitives(rng)
    f = union(prims, BLEND)
    lo, hi = _bounds(prims)
    mesh = mesh_field(f, lo, hi, _step(lo, hi))
    # On the union's surface exactly (flat faces flat), then fewer faces; the mesh stays closed or is kept.
    mesh = decimate(project(mesh, f), MAX_FACES)
    return Shape(mesh, "compound", "+".join(p.kind for p in prims), parts=[p.mesh() for p in prims])


# ---------------------------------------------------------------- scan-like


def blob_field(rng: np.random.Generator, semi: NDArray[np.float64]) -> Field:
    """A lumpy ellipsoid: its radius along each direction varies by a few low-frequency waves."""
    k = int(rng.integers(3, 6))
    dirs = rng.normal(size=(k, 3))
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    amp, freq, phase = rng.uniform(0.03, 0.12, k), rng.uniform(1.5, 4.0, k), rng.uniform(0, 2 * np.pi, k)

    def f(p: NDArray[np.float64]) -> NDArray[np.float64]:
        q = p / semi
        r = np.linalg.norm(q, axis=1)
        u = q / np.maximum(r, 1e-12)[:, None]
        radius = 1.0 + (amp * np.cos(freq * (u @ dirs.T) + phase)).sum(axis=1)
        return (r - radius) * float(semi.min())
    return f


def _bent(f: Field, curvature: float) -> Field:
    """``f`` bent in the xy plane: the x axis becomes the parabola y = curvature x^2."""
    def g(p: NDArray[np.float64]) -> NDArray[np.float64]:
        return f(np.c_[p[:, 0], p[:, 1] - curvature * p[:, 0] ** 2, p[:, 2]])
    return g


def _bumps(rng: np.random.Generator, f: Field, surface: trimesh.Trimesh) -> Field:
    """``f`` with 2-6 round bumps and dents, 1.5-5 mm high and 5-12 mm wide, centred on its surface."""
    k = int(rng.integers(2, 7))
    centres = surface.vertices[rng.choice(len(surface.vertices), size=k, replace=False)]
    height = rng.uniform(0.0015, 0.005, k) * rng.choice([-1.0, 1.0], k)
    width = rng.uniform(0.005, 0.012, k)

    def g(p: NDArray[np.float64]) -> NDArray[np.float64]:
        d2 = ((p[:, None, :] - centres[None]) ** 2).sum(axis=2)
        return f(p) - (height * np.exp(-d2 / (2 * width ** 2))).sum(axis=1)
    return g


def _scan_base(rng: np.random.Generator) -> tuple[Field, NDArray[np.float64], NDArray[np.float64], str, list[Primitive]]:
    """The solid under the noise: (field, bounds lo, hi, name, primitives when a compound)."""
    base = str(rng.choice(["blob", "superellipsoid", "bent", "compound"]))
    if base == "compound":
        prims = compound_primitives(rng)
        lo, hi = _bounds(prims)
        return union(prims, BLEND), lo, hi, "+".join(p.kind for p in prims), prims
    semi = _semi_axes(rng)
    if base == "bent":
        semi = np.array([rng.uniform(0.04, 0.085), rng.uniform(0.012, 0.03), rng.uniform(0.012, 0.03)])
    if base == "superellipsoid" or (base == "bent" and rng.random() < 0.5):
        e1, e2 = _exponents(rng)
        f, reach = superellipsoid_field(semi, e1, e2), semi * 1.05
    else:
        f, reach = blob_field(rng, semi), semi * 1.5
    if base == "bent":
        curvature = rng.uniform(2.0, 6.0) * rng.choice([-1.0, 1.0])  # 1/m: 3-50 mm off straight at the ends
        f = _bent(f, curvature)
        bow = abs(curvature) * reach[0] ** 2
        return f, -reach - [0, bow, 0], reach + [0, bow, 0], "bent", []
    return f, -reach, reach, base, []


def _slabs(vertices: NDArray[np.float64], pieces: int, overlap: float = 0.002) -> list[NDArray[np.int64]]:
    """Vertex groups of ``pieces`` overlapping slabs along x (a bent shape's convex pieces)."""
    x = vertices[:, 0]
    cuts = np.linspace(x.min(), x.max(), pieces + 1)
    return [np.flatnonzero((x >= a - overlap) & (x <= b + overlap)) for a, b in zip(cuts[:-1], cuts[1:])]


def scan(rng: np.random.Generator) -> Shape:
    f, lo, hi, name, prims = _scan_base(rng)
    coarse = mesh_field(f, lo, hi, 0.004)
    f = _bumps(rng, f, coarse)
    mesh = decimate(mesh_field(f, lo - 0.006, hi + 0.006, _step(lo, hi)), MAX_FACES)
    v = np.asarray(mesh.vertices)
    if prims:
        owner = np.argmin([p.distance(v) for p in prims], axis=0)
        groups = [np.flatnonzero(owner == i) for i in range(len(prims))]
    elif name == "bent":
        groups = _slabs(v, int(rng.integers(3, 5)))
    else:
        groups = [np.arange(len(v))]
    groups = [g for g in groups if len(g) >= 8]
    return Shape(mesh, "scan", f"noisy {name}", groups=groups)


def add_noise(mesh: trimesh.Trimesh, rng: np.random.Generator, amplitude: float) -> trimesh.Trimesh:
    """Every vertex moved along its normal, by up to ``amplitude``: uniform noise averaged once over each
    vertex's neighbours (a scanner's error is not independent from one vertex to the next; unaveraged it
    looks like fur), scaled so the largest move is ``amplitude``. Only vertices move, so the mesh stays
    closed; where it would fold inside out it is left smooth."""
    shift = rng.uniform(-1.0, 1.0, len(mesh.vertices))
    edges = mesh.edges_unique
    total, count = shift.copy(), np.ones(len(shift))
    np.add.at(total, edges[:, 0], shift[edges[:, 1]])
    np.add.at(total, edges[:, 1], shift[edges[:, 0]])
    np.add.at(count, edges.ravel(), 1.0)
    smooth = total / count
    smooth *= amplitude / max(float(np.abs(smooth).max()), 1e-12)
    noisy = trimesh.Trimesh(mesh.vertices + smooth[:, None] * mesh.vertex_normals, mesh.faces, process=False)
    return noisy if closed(noisy) else mesh


BUILDERS = {"superquadric": superquadric, "compound": compound, "scan": scan}
