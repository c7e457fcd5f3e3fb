"""How far what the physics collides (an object's convex parts) is from what the camera sees (its
visual mesh): per library object, the distance from visual surface samples to the nearest sample of
the parts' outer surface (``grasp.contact_surface``), 95th percentile and maximum, with the CPU.

    python benchmarks/bench_part_surfaces.py [--library DIR ...]
"""

from __future__ import annotations

import argparse

import numpy as np
from scipy.spatial import cKDTree

from saygrasp.eval.machine import cpu_description
from saygrasp.grasp.contact_surface import part_surface_samples
from saygrasp.objects.library import ObjectLibrary


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--library", nargs="*", default=[], help="extra object folders (the built-ins always)")
    args = ap.parse_args()
    library = ObjectLibrary.from_folders(*args.library) if args.library else ObjectLibrary.builtin()
    rng = np.random.default_rng(0)
    print(f"CPU: {cpu_description()}")
    print(f"{'object':22s} parts  visual -> parts (mm): p95   max")
    for entry in library:
        visual = library.mesh(entry.name)
        parts, _ = part_surface_samples(library.collision_meshes(entry.name), 30000, rng)
        d = cKDTree(parts).query(visual.sample(3000))[0]
        print(f"{entry.name:22s} {len(entry.collision_paths):5d}  {1000 * np.percentile(d, 95):20.1f} {1000 * d.max():5.1f}")


if __name__ == "__main__":
    main()
