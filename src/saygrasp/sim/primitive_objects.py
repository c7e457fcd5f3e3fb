"""Procedurally varied objects for learning grasp quality: boxes, standing and lying cylinders,
ellipsoids and two-box compounds, drawn from a seeded generator, in the library's model frame
(z up, the origin at the footprint's centre on the surface it stands on), their convex parts
written as mesh files for the physics.

They are not library objects: perception sees them as things it has no model of.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import trimesh

from saygrasp.core.colours import COLOURS
from saygrasp.objects.entry import ObjectEntry

KINDS = ("box", "cylinder", "lying_cylinder", "ellipsoid", "compound")
COLOUR_NAMES = ("red", "green", "blue", "yellow", "orange", "purple")
DENSITY = (300.0, 900.0)  # kg/m^3
MASS = (0.02, 0.5)  # kg


def _box(rng: np.random.Generator) -> list[trimesh.Trimesh]:
    ext = rng.uniform([0.02, 0.02, 0.02], [0.10, 0.07, 0.12])
    rng.shuffle(ext[:2])
    return [trimesh.creation.box(extents=ext)]


def _cylinder(rng: np.random.Generator) -> list[trimesh.Trimesh]:
    return [trimesh.creation.cylinder(radius=rng.uniform(0.012, 0.045), height=rng.uniform(0.03, 0.15), sections=32)]


def _lying_cylinder(rng: np.random.Generator) -> list[trimesh.Trimesh]:
    m = trimesh.creation.cylinder(radius=rng.uniform(0.012, 0.035), height=rng.uniform(0.05, 0.18), sections=32)
    m.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0, 1, 0]))
    return [m]


def _ellipsoid(rng: np.random.Generator) -> list[trimesh.Trimesh]:
    m = trimesh.creation.icosphere(subdivisions=3, radius=1.0)
    m.apply_scale(rng.uniform([0.015, 0.015, 0.015], [0.06, 0.045, 0.05]))
    return [m]


def _compound(rng: np.random.Generator) -> list[trimesh.Trimesh]:
    """A base box and a second box on it or beside it (an L, a T, a step)."""
    a = rng.uniform([0.03, 0.02, 0.02], [0.12, 0.06, 0.06])
    b = rng.uniform([0.02, 0.02, 0.02], [0.06, 0.06, 0.08])
    base = trimesh.creation.box(extents=a)
    top = trimesh.creation.box(extents=b)
    if rng.random() < 0.5:  # on top, somewhere along the base
        dx = rng.uniform(-0.5, 0.5) * max(a[0] - b[0], 0.0)
        top.apply_translation([dx, 0.0, (a[2] + b[2]) / 2])
    else:  # beside it, standing on the table
        top.apply_translation([(a[0] + b[0]) / 2, rng.uniform(-0.5, 0.5) * a[1], (b[2] - a[2]) / 2])
    return [base, top]


_MAKERS = {"box": _box, "cylinder": _cylinder, "lying_cylinder": _lying_cylinder, "ellipsoid": _ellipsoid,
           "compound": _compound}


def primitive_parts(kind: str, rng: np.random.Generator) -> list[trimesh.Trimesh]:
    """The convex parts of one object of ``kind``, standing on z = 0, centred on its footprint."""
    parts = _MAKERS[kind](rng)
    whole = trimesh.util.concatenate(parts)
    lo, hi = whole.bounds
    shift = -np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, lo[2]])
    for p in parts:
        p.apply_translation(shift)
    return parts


def entry_from_parts(parts: list[trimesh.Trimesh], folder: str | Path, name: str, colour: str = "red",
                     mass: float = 0.1, friction: float = 0.8, kind: str = "primitive") -> ObjectEntry:
    """An entry for model-frame convex ``parts``; the mesh files are written under ``folder``."""
    whole = trimesh.util.concatenate(parts)
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    tag = hashlib.sha1(whole.vertices.tobytes()).hexdigest()[:12]
    mesh_path = folder / f"{tag}.stl"
    whole.export(mesh_path)
    part_paths = []
    for i, p in enumerate(parts):
        path = folder / f"{tag}_part{i}.stl"
        p.export(path)
        part_paths.append(path)
    return ObjectEntry(
        name=f"{name}_{tag}", folder=folder, mesh_path=mesh_path, collision_paths=tuple(part_paths),
        category=kind, colours=(colour,), rgba=COLOURS[colour], mass=mass, friction=friction,
        extents=tuple(float(v) for v in whole.extents), collision_volumes=tuple(float(p.volume) for p in parts),
    )


def random_object(rng: np.random.Generator, folder: str | Path, name: str = "thing") -> tuple[ObjectEntry, trimesh.Trimesh, str]:
    """(entry, model-frame mesh, colour name) of a random object; its mesh files go under ``folder``."""
    kind = KINDS[int(rng.integers(len(KINDS)))]
    parts = primitive_parts(kind, rng)
    colour = COLOUR_NAMES[int(rng.integers(len(COLOUR_NAMES)))]
    volume = sum(float(p.volume) for p in parts)
    mass = float(np.clip(volume * rng.uniform(*DENSITY), *MASS))
    friction = float(rng.uniform(0.5, 1.0))
    entry = entry_from_parts(parts, folder, name, colour, mass, friction, kind)
    return entry, trimesh.util.concatenate(parts), colour
