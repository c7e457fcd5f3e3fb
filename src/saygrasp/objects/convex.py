"""Convex collision parts: the hull for convex meshes, CoACD parts for concave ones, cached.

MuJoCo collides every mesh geom as its convex hull, so a mug or a bowl needs
several convex parts to keep its opening. User meshes get their parts computed
once and stored under ``<cache>/convex/<sha256 of the mesh file's bytes>/``
(``<cache>`` = ``$SAYGRASP_CACHE`` or ``~/.cache/saygrasp``); the folder also
holds the mesh in the model frame (``model.obj``) and ``meta.json`` with the
settings it was made with, so changed settings recompute it.
"""

from __future__ import annotations

import json
import logging
import multiprocessing as mp
import queue as queue_mod
import time
from pathlib import Path

import coacd
import numpy as np
import trimesh
import trimesh.exchange.obj

from saygrasp.core.io import atomic_directory, cache_root
from saygrasp.objects.meshio import file_sha256, normalising_transform

log = logging.getLogger(__name__)

CACHE_VERSION = 2  # 2: bounded decomposition
# A mesh whose volume is this close to its hull's is treated as convex.
CONVEX_VOLUME_RATIO = 0.97
MAX_HULL_VERTICES = 64  # per CoACD part
MAX_SIMPLE_HULL_VERTICES = 160  # for a whole-object hull


def write_obj(mesh: trimesh.Trimesh, path: Path) -> None:
    """Plain OBJ (no normals, colours or materials), 10-micrometre precision: small files."""
    text = trimesh.exchange.obj.export_obj(
        mesh, include_normals=False, include_color=False, include_texture=False, digits=5, header=None
    )
    Path(path).write_text(text)


def is_convex_enough(mesh: trimesh.Trimesh) -> bool:
    if not mesh.is_watertight:
        return False
    hull = mesh.convex_hull.volume
    return hull > 0 and mesh.volume / hull >= CONVEX_VOLUME_RATIO


def simplify_hull(hull: trimesh.Trimesh, max_vertices: int = MAX_SIMPLE_HULL_VERTICES) -> trimesh.Trimesh:
    """A hull of at most ~max_vertices vertices: farthest-point samples plus the resting face.

    Collisions and mass properties barely change (< 0.5 mm for a 7.5 cm apple at 160
    vertices), but collision checks and file sizes shrink. The vertices within 0.5 mm of the
    bottom are always kept, so an object keeps the flat face it rests on.
    """
    v = np.asarray(hull.vertices)
    if len(v) <= max_vertices:
        return hull
    bottom = np.flatnonzero(v[:, 2] < v[:, 2].min() + 5e-4)
    if len(bottom) > max_vertices // 2:
        # A finely sampled flat base (a box-like superquadric's) would take every place and leave a flat
        # hull: its outline by farthest points instead, half the budget.
        bottom = bottom[farthest_points(v[bottom], max_vertices // 2)]
    keep = list(bottom)
    dist = np.full(len(v), np.inf)
    for i in keep or [int(np.argmin(v[:, 2]))]:
        dist = np.minimum(dist, np.linalg.norm(v - v[i], axis=1))
    while len(keep) < max_vertices:
        i = int(np.argmax(dist))
        keep.append(i)
        dist = np.minimum(dist, np.linalg.norm(v - v[i], axis=1))
    return trimesh.convex.convex_hull(v[keep])


def farthest_points(points: np.ndarray, n: int) -> np.ndarray:
    """Indices of ``n`` farthest-point samples of ``points``, from the first one."""
    keep = [0]
    dist = np.linalg.norm(points - points[0], axis=1)
    while len(keep) < n:
        keep.append(int(np.argmax(dist)))
        dist = np.minimum(dist, np.linalg.norm(points - points[keep[-1]], axis=1))
    return np.asarray(keep)


def convex_parts(
    mesh: trimesh.Trimesh, method: str = "auto", threshold: float = 0.05, max_parts: int = 12
) -> list[trimesh.Trimesh]:
    """Convex pieces covering ``mesh``: [hull] when convex (or method == "hull"), else CoACD's."""
    if method == "hull" or (method == "auto" and is_convex_enough(mesh)):
        return [simplify_hull(mesh.convex_hull)]
    coacd.set_log_level("error")
    start = time.perf_counter()
    log.info("convex decomposition (CoACD, threshold %.3g, <= %d parts) of %d faces ...",
             threshold, max_parts, len(mesh.faces))
    raw = coacd.run_coacd(
        coacd.Mesh(np.asarray(mesh.vertices, dtype=float), np.asarray(mesh.faces, dtype=int)),
        threshold=threshold,
        max_convex_hull=max_parts,
        max_ch_vertex=MAX_HULL_VERTICES,
        seed=0,
    )
    parts = [trimesh.Trimesh(v, f).convex_hull for v, f in raw]
    log.info("  %d parts in %.1f s", len(parts), time.perf_counter() - start)
    return parts


def cached_model(
    mesh_file: Path,
    mesh: trimesh.Trimesh,
    up_axis: str,
    method: str,
    threshold: float,
    max_parts: int,
    root: Path | None = None,
    time_limit: float | None = None,
) -> tuple[Path, tuple[Path, ...]]:
    """(model-frame mesh path, convex part paths) for a user mesh, computed once and cached.

    The decomposition is bounded (``bounded_convex_parts``: at most ``time_limit`` seconds, default
    ``DECOMPOSITION_TIME_LIMIT``, then the convex hull with a warning).
    """
    settings = {
        "version": CACHE_VERSION,
        "up_axis": up_axis,
        "method": method,
        "threshold": threshold,
        "max_parts": max_parts,
    }
    folder = (root or cache_root()) / "convex" / file_sha256(mesh_file)
    meta_path = folder / "meta.json"
    if meta_path.is_file():
        try:
            meta = json.loads(meta_path.read_text())
        except ValueError:
            meta = {}
        parts = tuple(folder / p for p in meta.get("parts", []))
        if meta.get("settings") == settings and parts and all(p.is_file() for p in parts):
            log.debug("convex parts of %s from cache %s", mesh_file, folder)
            return folder / "model.obj", parts
    model = mesh.copy()
    model.apply_transform(normalising_transform(mesh, up_axis))
    if method == "hull" or (method == "auto" and is_convex_enough(model)):
        pieces, how = [simplify_hull(model.convex_hull)], {"method": "hull"}
    else:
        # Bounded, as `objects add`: a hand-written folder of ten scanned meshes spent 17 min in CoACD.
        pieces, how = bounded_convex_parts(model, threshold, max_parts, time_limit or DECOMPOSITION_TIME_LIMIT)
    with atomic_directory(folder) as tmp:
        write_obj(model, tmp / "model.obj")
        names = []
        for i, piece in enumerate(pieces):
            names.append(f"part_{i:02d}.obj")
            write_obj(piece, tmp / names[-1])
        (tmp / "meta.json").write_text(
            json.dumps({"source": str(mesh_file), "settings": settings, "parts": names, "decomposition": how},
                       indent=2)
        )
    log.info("cached model and %d convex parts of %s in %s", len(pieces), mesh_file, folder)
    return folder / "model.obj", tuple(folder / n for n in names)


# CoACD's search, cut down so that a 50 k-face mesh decomposes in ~10 s on 2 EPYC cores instead
# of ~50 s (a 4 k-face noisy torus) or minutes: fewer tree-search iterations, a shallower search,
# a coarser sampling of the cut quality and of the manifold pre-processing.
BOUNDED_COACD = dict(mcts_iterations=60, mcts_max_depth=2, mcts_nodes=15, resolution=1000,
                     preprocess_resolution=30)
DECOMPOSITION_TIME_LIMIT = 40.0  # s; beyond it the convex hull is used (with a warning)


def _coacd_child(vertices, faces, threshold, max_parts, queue) -> None:
    coacd.set_log_level("error")
    raw = coacd.run_coacd(coacd.Mesh(vertices, faces), threshold=threshold, max_convex_hull=max_parts,
                          max_ch_vertex=MAX_HULL_VERTICES, seed=0, **BOUNDED_COACD)
    queue.put([(np.asarray(v), np.asarray(f)) for v, f in raw])


def bounded_convex_parts(mesh: trimesh.Trimesh, threshold: float = 0.05, max_parts: int = 12,
                         time_limit: float = DECOMPOSITION_TIME_LIMIT) -> tuple[list[trimesh.Trimesh], dict]:
    """Convex parts within ``time_limit`` seconds: the hull for convex meshes, else bounded CoACD
    in a child process (progress logged every 5 s), else the hull when CoACD runs out of time.

    Returns (parts, {"method": "hull" | "coacd" | "hull_after_timeout", "seconds": ...}).
    """
    start = time.perf_counter()
    if mesh.is_watertight and is_convex_enough(mesh):
        return [simplify_hull(mesh.convex_hull)], {"method": "hull", "seconds": time.perf_counter() - start}
    # fork: the child needs only numpy and coacd, and `python -m saygrasp` has no __main__ guard for spawn.
    ctx = mp.get_context("fork")
    results = ctx.Queue()
    child = ctx.Process(target=_coacd_child, daemon=True, args=(
        np.asarray(mesh.vertices, dtype=float), np.asarray(mesh.faces, dtype=int), threshold, max_parts, results))
    child.start()
    log.info("convex decomposition (CoACD, <= %d parts, at most %.0f s) of %d faces ...",
             max_parts, time_limit, len(mesh.faces))
    raw = None
    while raw is None and time.perf_counter() - start < time_limit:
        try:
            raw = results.get(timeout=min(5.0, max(0.1, time_limit - (time.perf_counter() - start))))
        except queue_mod.Empty:
            if not child.is_alive():
                break
            log.info("  decomposing ... %.0f s", time.perf_counter() - start)
    if child.is_alive():
        child.terminate()
    child.join(timeout=5)
    if not raw:
        log.warning("convex decomposition gave no parts within %.0f s: the collision model is the convex hull "
                    "(concave features such as a cup's opening are filled)", time_limit)
        return [simplify_hull(mesh.convex_hull)], {"method": "hull_after_timeout",
                                                   "seconds": time.perf_counter() - start}
    parts = [trimesh.Trimesh(v, f).convex_hull for v, f in raw]
    seconds = time.perf_counter() - start
    log.info("  %d parts in %.1f s", len(parts), seconds)
    return parts, {"method": "coacd", "seconds": seconds}
