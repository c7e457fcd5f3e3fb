"""``saygrasp objects add`` time per mesh, on meshes generated here (nothing is downloaded).

    python benchmarks/bench_objects_add.py              # the six meshes below, plus the unbounded baseline on the cup
    python benchmarks/bench_objects_add.py --no-baseline

Meshes: a box (convex: hull), a 60 x 90 mm open cup in millimetres (OBJ), a 50 k-face noisy torus
(PLY), a 50 k-face noisy sphere (STL), a boolean-free compound (a mug-like cylinder + handle
box + knob, concatenated, GLB) and a textured GLB box with a small PIL texture. For each: total
seconds, the decomposition's seconds and share, parts, symmetry, colours. Target: <= 60 s per
mesh of up to 50 k faces. Baseline: the library's unbounded CoACD (``convex.convex_parts``, CoACD's
default search) on the cup, the same mesh in the same run.
"""

from __future__ import annotations

import argparse
import logging
import os
import tempfile
import time
from pathlib import Path

import numpy as np
import trimesh
from PIL import Image

from saygrasp.objects.add import AddRequest, add_mesh
from saygrasp.objects.convex import convex_parts
from saygrasp.objects.meshio import normalising_transform
from saygrasp.eval.machine import cpu_model

TARGET_S = 60.0


def noisy(mesh: trimesh.Trimesh, sigma: float, seed: int) -> trimesh.Trimesh:
    out = mesh.copy()
    out.vertices += np.random.default_rng(seed).normal(0.0, sigma, out.vertices.shape)
    return out


def make_meshes(folder: Path) -> list[tuple[str, Path]]:
    cup = trimesh.creation.revolve(np.array([[0, 0], [30, 0], [30, 90], [27, 90], [27, 4], [0, 4]]), sections=64)
    torus = noisy(trimesh.creation.torus(0.05, 0.015, major_sections=250, minor_sections=100), 4e-4, 0)
    sphere = noisy(trimesh.creation.uv_sphere(0.04, count=[112, 112]), 3e-4, 1)
    compound = trimesh.util.concatenate([
        trimesh.creation.cylinder(0.04, 0.1, sections=64, transform=trimesh.transformations.translation_matrix(
            [0, 0, 0.05])),
        trimesh.creation.box((0.03, 0.012, 0.06), trimesh.transformations.translation_matrix([0.05, 0, 0.05])),
        trimesh.creation.icosphere(2, 0.012, transform=trimesh.transformations.translation_matrix([0, 0, 0.105]))])
    textured = trimesh.creation.box((0.06, 0.04, 0.03))
    tex = Image.new("RGB", (32, 32), (240, 215, 30))
    tex.paste((30, 70, 215), (24, 0, 32, 32))
    uv = np.where(np.arange(len(textured.vertices))[:, None] % 4 == 0, [[0.9, 0.5]], [[0.2, 0.5]])
    textured.visual = trimesh.visual.TextureVisuals(uv=uv, image=tex)
    items = [("box", "box.stl", trimesh.creation.box((0.05, 0.07, 0.1))), ("cup_mm", "cup_mm.obj", cup),
             ("torus_50k", "torus.ply", torus), ("sphere_50k", "sphere.stl", sphere),
             ("compound", "compound.glb", compound), ("textured", "textured.glb", textured)]
    out = []
    for name, file, mesh in items:
        mesh.export(folder / file)
        out.append((name, folder / file))
    return out




def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-baseline", action="store_true", help="skip the unbounded CoACD run on the cup")
    args = parser.parse_args()
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    print(f"CPU: {cpu_model()}, {os.cpu_count()} cores; target <= {TARGET_S:.0f} s per mesh")
    print(f"{'mesh':<12} {'faces':>7} {'total s':>8} {'decomp s':>9} {'share':>6} {'parts':>6}  method  "
          "symmetry  colours")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        worst, decomp = 0.0, {}
        for name, path in make_meshes(folder):
            faces = len(trimesh.load(path, force="mesh").faces)
            r = add_mesh(AddRequest(mesh_file=path, name=name.replace("_", "-"), dest=folder / "lib",
                                    up_axis="+z"))
            total, dec = r.seconds["total"], r.seconds["decomposition"]
            worst, decomp[name] = max(worst, total), dec
            print(f"{name:<12} {faces:>7} {total:>8.1f} {dec:>9.1f} {dec / total:>6.0%} "
                  f"{len(r.entry.collision_paths):>6}  {r.decomposition:<7} {r.entry.symmetry:<9} "
                  f"{','.join(r.entry.colours)}")
        print(f"slowest {worst:.1f} s = {worst / TARGET_S:.2f} x the {TARGET_S:.0f} s target")
        if not args.no_baseline:
            cup = trimesh.load(folder / "cup_mm.obj", force="mesh")
            cup.apply_scale(0.001)
            cup.apply_transform(normalising_transform(cup))
            start = time.perf_counter()
            parts = convex_parts(cup, "coacd")
            base = time.perf_counter() - start
            print(f"baseline: unbounded CoACD on cup_mm {base:.1f} s, {len(parts)} parts; bounded "
                  f"{decomp['cup_mm']:.1f} s = {decomp['cup_mm'] / base:.2f} x the baseline")


if __name__ == "__main__":
    main()
