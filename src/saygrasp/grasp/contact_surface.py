"""The surface the physics collides: samples of the outer surface of an object's convex parts.

The simulator collides an object as its convex parts (a convex decomposition), not its visual mesh;
the two differ by millimetres where a part spans a concave stretch (a bowl's curved wall, a ring's
tube; ``docs/grasping.md``). Contacts, widths and friction judged on these samples are judged on what
the fingers will meet. Faces shared between parts (inside the object) are left out: a sample on or
inside another part is not on the outer surface.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import trimesh
from numpy.typing import NDArray

from saygrasp.grasp.antipodal import sample_surface

INSIDE = 0.0005  # m: a sample this close to (or inside) another part is on a shared face


def part_surface_samples(parts: Sequence[trimesh.Trimesh], count: int,
                         rng: np.random.Generator) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """About ``count`` area-weighted points on the outer surface of the convex ``parts`` (model
    frame) and their outward face normals."""
    parts = [p for p in parts if len(p.faces)]
    areas = np.array([p.area for p in parts])
    # Shared faces take a share of the area; draw more so that about ``count`` remain.
    drawn = [max(8, int(round(1.5 * count * a / areas.sum()))) for a in areas]
    points, normals = [], []
    planes = [(p.face_normals, np.einsum("ij,ij->i", p.face_normals, p.triangles[:, 0])) for p in parts]
    for k, (part, n) in enumerate(zip(parts, drawn)):
        P, N = sample_surface(np.asarray(part.vertices), np.asarray(part.faces), n, rng)
        outer = np.ones(len(P), dtype=bool)
        for j, (normal, offset) in enumerate(planes):
            if j != k:
                outer &= (P @ normal.T - offset).max(axis=1) > INSIDE
        points.append(P[outer])
        normals.append(N[outer])
    P, N = np.concatenate(points), np.concatenate(normals)
    if len(P) > count:
        keep = rng.choice(len(P), size=count, replace=False)
        P, N = P[keep], N[keep]
    return P, N
