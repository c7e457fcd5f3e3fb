"""``saygrasp objects add MESH --name NAME``: a user's mesh file -> one library object folder.

The folder (docs/object_format.md, "Adding your own mesh") holds ``object.yaml``, the mesh in
the model frame (``mesh.obj``), its convex collision parts (``collision/part_NN.obj``, so the
library never decomposes it again), ``preview.png`` and ``.saygrasp-object.json``: the manifest
that marks the folder as written by saygrasp, the only kind ``--force`` replaces.
"""

from __future__ import annotations

import json
import logging
import os
import re
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import trimesh
import yaml

from saygrasp.core.colours import ALIASES, COLOURS
from saygrasp.core.errors import ObjectLibraryError
from saygrasp.core.io import atomic_directory
from saygrasp.objects.appearance import Baked, bake, is_uniform, nearest_colour, write_visual
from saygrasp.objects.convex import DECOMPOSITION_TIME_LIMIT, bounded_convex_parts, simplify_hull, write_obj
from saygrasp.objects.entry import ObjectEntry
from saygrasp.objects.library import load_object_folder
from saygrasp.objects.mesh_import import decimate, read_surface, repair, to_metres
from saygrasp.objects.mesh_traits import detect_symmetry, dominant_colours, resting_poses
from saygrasp.objects.meshio import file_sha256, normalising_transform
from saygrasp.objects.preview import compose, render_views

log = logging.getLogger(__name__)

MANIFEST = ".saygrasp-object.json"
WRITTEN_BY = "saygrasp objects add"
# kg/m^3 of the closed volume: between hollow packaging (100-300) and solid plastic (~1000-1200).
DEFAULT_DENSITY = 500.0
DEFAULT_FRICTION = 0.8
MAX_MASS = 50.0  # kg, as object.yaml allows
NAME_PATTERN = re.compile(r"^[a-z0-9][a-z0-9_\-]{0,63}$")


@dataclass(frozen=True)
class AddRequest:
    """What the user asked for; every field but the first two has the CLI's default."""

    mesh_file: Path
    name: str
    dest: Path
    synonyms_en: tuple[str, ...] = ()
    synonyms_zh: tuple[str, ...] = ()
    colour: str | None = None
    units: str | None = None  # m | cm | mm; None: guessed from the size
    up_axis: str | None = None  # None: +y for glTF (the format's convention), +z otherwise
    density: float = DEFAULT_DENSITY
    mass: float | None = None
    friction: float = DEFAULT_FRICTION
    category: str | None = None
    force: bool = False
    preview: bool = True
    time_limit: float = DECOMPOSITION_TIME_LIMIT


@dataclass
class AddResult:
    folder: Path
    entry: ObjectEntry
    seconds: dict[str, float] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    decomposition: str = ""


def user_library_dir() -> Path:
    """Where ``objects add`` writes without ``--to``: $SAYGRASP_OBJECTS, else $XDG_DATA_HOME/saygrasp/objects
    (default ~/.local/share/saygrasp/objects)."""
    if os.environ.get("SAYGRASP_OBJECTS"):
        return Path(os.environ["SAYGRASP_OBJECTS"]).expanduser()
    data = os.environ.get("XDG_DATA_HOME") or Path.home() / ".local" / "share"
    return Path(data) / "saygrasp" / "objects"


def is_ours(folder: Path) -> bool:
    """Whether ``folder`` was written by ``objects add`` and holds nothing else (so --force may replace it)."""
    try:
        manifest = json.loads((folder / MANIFEST).read_text())
        listed = set(manifest["files"]) | {MANIFEST}
        present = {p.relative_to(folder).as_posix() for p in folder.rglob("*") if not p.is_dir()}
    except (OSError, ValueError, KeyError, TypeError):
        return False
    return manifest.get("written_by") == WRITTEN_BY and present <= listed


def claim_folder(dest: Path, name: str, force: bool) -> Path:
    folder = Path(dest).expanduser() / name
    if folder.exists() or folder.is_symlink():
        if not force:
            raise ObjectLibraryError(f"{folder} already exists",
                                     "choose another --name or --to; --force replaces a folder objects add wrote")
        if folder.is_symlink() or not folder.is_dir() or not is_ours(folder):
            raise ObjectLibraryError(f"{folder} already exists and saygrasp did not write it (or files were added "
                                     "to it), so it is never replaced", "choose another --name or --to")
    if Path(dest).exists() and not Path(dest).is_dir():
        raise ObjectLibraryError(f"--to {dest} is not a folder", "give a folder for the object library")
    return folder


def _colour_names(colour: str | None, found) -> tuple[list[str], tuple[float, ...]]:
    if colour:
        key = ALIASES.get(colour.strip().lower(), colour.strip().lower())
        if key not in COLOURS:
            raise ObjectLibraryError(f"unknown colour {colour!r}", f"use one of {', '.join(COLOURS)}")
        return [key], COLOURS[key]
    if found is None:
        log.info("the mesh has no colours or texture: listed as grey (set one with --colour)")
        return ["grey"], COLOURS["grey"]
    return found[0], found[1]


def _check_request(req: AddRequest) -> None:
    if not NAME_PATTERN.match(req.name):
        raise ObjectLibraryError(f"object name {req.name!r} is not allowed",
                                 "use lower-case letters, digits, _ or - (e.g. 'coffee_tin'), at most 64")
    if req.mass is not None and not 0 < req.mass <= MAX_MASS:
        raise ObjectLibraryError(f"--mass {req.mass} is out of range", f"give a mass in kg in (0, {MAX_MASS:g}]")
    if not 1.0 <= req.density <= 25_000.0:
        raise ObjectLibraryError(f"--density {req.density} is out of range", "give kg/m^3, e.g. 500 or 1000")


def _object_yaml(req: AddRequest, colours: list[str], rgba, mass: float, symmetry: str, poses: list[dict]) -> dict:
    spoken = req.name.replace("_", " ").replace("-", " ")
    synonyms = list(dict.fromkeys([spoken, *(s.strip() for s in req.synonyms_en if s.strip())]))
    return {
        "name": req.name, "category": req.category or spoken, "synonyms_en": synonyms,
        "synonyms_zh": [s.strip() for s in req.synonyms_zh if s.strip()], "colours": colours,
        "rgba": [round(float(v), 3) for v in rgba], "mass": round(float(mass), 4), "friction": req.friction,
        "symmetry": symmetry, "mesh": "mesh.obj", "collision": [], "resting_poses": poses,
    }


def add_mesh(req: AddRequest) -> AddResult:
    """Check, convert, repair, decompose and describe ``req.mesh_file``; write the object folder."""
    _check_request(req)
    path = Path(req.mesh_file).expanduser()
    folder = claim_folder(req.dest, req.name, req.force)
    clock = {"start": time.perf_counter()}
    surface = read_surface(path)
    found = dominant_colours(_thinned(surface.colour_samples))
    to_metres(surface, req.units, path)
    decimate(surface, path)
    repair(surface, path)
    clock["loaded"] = time.perf_counter()
    up = req.up_axis or ("+y" if path.suffix.lower() in (".glb", ".gltf") else "+z")
    model = surface.mesh.copy()
    to_model = normalising_transform(model, up)
    model.apply_transform(to_model)
    if surface.watertight:
        parts, info = bounded_convex_parts(model, time_limit=req.time_limit)
    else:  # CoACD's manifold pass on an open scan ran past 40 s (an open tube): the hull, at once
        parts, info = [simplify_hull(model.convex_hull)], {"method": "hull_open_surface", "seconds": 0.0}
    clock["decomposed"] = time.perf_counter()
    volume = float(model.volume) if surface.watertight else float(sum(p.volume for p in parts))
    mass = req.mass if req.mass is not None else req.density * volume
    if not 0 < mass <= MAX_MASS:
        raise ObjectLibraryError(f"{path.name}: {volume * 1e6:.4g} cm^3 at {req.density:g} kg/m^3 is {mass:.3g} kg",
                                 f"set the mass with --mass KG (at most {MAX_MASS:g}) or the density with --density")
    colours, rgba = _colour_names(req.colour, found)
    symmetry = detect_symmetry(model)
    spec = _object_yaml(req, colours, rgba, mass, symmetry, resting_poses(model, symmetry))
    baked = _bake(model, surface, to_model)
    clock["described"] = time.perf_counter()
    result = _write_folder(folder, path, model, parts, spec, req, surface, info, baked)
    clock["written"] = time.perf_counter()
    steps = list(clock)
    result.seconds = {b: clock[b] - clock[a] for a, b in zip(steps, steps[1:])}
    result.seconds["total"] = clock["written"] - clock["start"]
    result.seconds["decomposition"] = float(info["seconds"])
    return result


def _thinned(samples, keep: int = 20_000):
    """Every k-th colour sample (they are in random order): enough to name the colours by area share."""
    return samples if samples is None else samples[:: max(1, len(samples) // keep)]


def _bake(model: trimesh.Trimesh, surface, to_model) -> Baked | None:
    """The texture atlas of a mesh with more than one colour (None for one flat colour or none)."""
    rgb, points = surface.colour_samples, surface.colour_points
    if rgb is None or points is None:
        return None
    known = np.all(np.isfinite(rgb), axis=1)
    if is_uniform(rgb[known]):
        return None
    points = trimesh.transform_points(points[known], to_model)
    return bake(model, nearest_colour(points, rgb[known]))


def _write_folder(folder: Path, source: Path, model: trimesh.Trimesh, parts: list[trimesh.Trimesh], spec: dict,
                  req: AddRequest, surface, info: dict, baked: Baked | None = None) -> AddResult:
    with atomic_directory(folder) as tmp:
        write_obj(model, tmp / "mesh.obj")
        (tmp / "collision").mkdir()
        spec["collision"] = [f"collision/part_{i:02d}.obj" for i in range(len(parts))]
        for rel, part in zip(spec["collision"], parts):
            write_obj(part, tmp / rel)
        if baked is not None:  # drawn with its texture; the colour names still come from the area shares
            write_visual(baked, tmp / "visual.obj", tmp / "texture.png")
            spec["visual"], spec["texture"] = "visual.obj", "texture.png"
        (tmp / "object.yaml").write_text(
            f"# written by {WRITTEN_BY} from {source.name}; see docs/object_format.md\n"
            + yaml.safe_dump(spec, sort_keys=False, allow_unicode=True, default_flow_style=None, width=110))
        entry, _ = load_object_folder(tmp)  # the library's own checks, before the folder is in place
        files = ["object.yaml", "mesh.obj", *spec["collision"], *([spec["visual"], spec["texture"]] if baked else [])]
        if req.preview and _write_preview(entry, tmp / "preview.png"):
            files.append("preview.png")
        manifest = {"written_by": WRITTEN_BY, "format": 1, "source": str(source.resolve()),
                    "source_sha256": file_sha256(source), "units": surface.units, "closed": surface.watertight,
                    "source_faces": surface.source_faces, "faces": len(model.faces), "notes": surface.notes,
                    "decomposition": {k: (round(v, 2) if isinstance(v, float) else v) for k, v in info.items()},
                    "density": req.density, "files": files}
        (tmp / MANIFEST).write_text(json.dumps(manifest, indent=2, ensure_ascii=False) + "\n")
    entry, _ = load_object_folder(folder)
    return AddResult(folder=folder, entry=entry, notes=list(surface.notes), decomposition=str(info["method"]))


def _write_preview(entry: ObjectEntry, out: Path) -> bool:
    """The three-view picture of ``objects show``; without an OpenGL context the object still works."""
    try:
        compose(entry, render_views(entry)).save(out)
    except Exception as err:  # no EGL/OSMesa on this machine: the picture is optional
        log.warning("no preview picture (%s: %s); `saygrasp objects show` renders one later", type(err).__name__, err)
        return False
    return True
