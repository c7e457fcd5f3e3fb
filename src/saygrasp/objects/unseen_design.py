"""Objects nobody designed: ``unseen_object(seed)`` draws one from the seed (docs/unseen_objects.md).
``unseen.py`` is the public face (the library of them, the command line); this is the generator.

Three shape families (``unseen_shapes.py``: superquadrics, compounds of convex primitives, noisy
scan-like solids), each turned onto a side it rests on, scaled into what a parallel gripper takes
(``SIZE_LIMITS``), given a colour name (most are painted with an accent colour too, ``unseen_patterns.py``,
and drawn with a texture), a density, a friction and a made-up noun ("the red gizmo").
Everything follows from the seed alone: the same seed gives the same mesh on every machine with the
pinned packages.

Seed ranges: ``DEV_SEEDS`` are for development, tuning and the dev suites. ``TEST_SEEDS`` are reserved
for a final check of the project on objects it was never tuned on: development never looks at them
(no suite, benchmark or picture uses them; one test only checks that they generate).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import trimesh
from numpy.typing import NDArray

from saygrasp.core.colours import COLOURS
from saygrasp.objects.appearance import Baked, bake
from saygrasp.objects.convex import simplify_hull
from saygrasp.objects.design import Built, info
from saygrasp.objects.implicit import closed
from saygrasp.objects.mesh_traits import detect_symmetry, inside_hull, resting_poses
from saygrasp.objects.meshio import check_mesh, normalising_transform
from saygrasp.objects.unseen_patterns import paint, pattern_kind
from saygrasp.objects.unseen_shapes import BUILDERS, FAMILIES, Shape, add_noise

DEV_SEEDS = range(0, 10_000)
# Reserved for the final check; development never looks at them (no suite, benchmark or picture uses them).
TEST_SEEDS = range(100_000, 110_000)

# (min, max) in metres, in the resting pose: the narrowest width across (what the fingers close on;
# the Panda opens 80 mm, the 2F-85 85 mm), the longest width across, the height.
SIZE_LIMITS = {"narrowest": (0.02, 0.07), "longest": (0.02, 0.18), "height": (0.02, 0.15)}
# Sizes are scaled to inside these, so that a scan's noise (< 2 mm a side) keeps them inside the limits.
_FIT = {"narrowest": (0.0225, 0.066), "longest": (0.0, 0.175), "height": (0.0225, 0.146)}
DENSITY = (200.0, 1000.0)  # kg/m^3, log-uniform: hollow plastic through wood to solid plastic
MASS = (0.01, 1.0)  # kg: a larger solid is taken to be hollow
FRICTION = (0.5, 1.0)
NOISE = (0.001, 0.002)  # m: the largest vertex move of a scan
# English nouns for things with no name of their own, none of them a built-in's name or synonym, a shape
# word or a word the parsers read otherwise; each with a Mandarin one. Nouns do not depend on the shape.
NOUNS = (("gizmo", "小玩意"), ("widget", "小部件"), ("gadget", "小装置"), ("doohickey", "小机件"),
         ("doodad", "小物件"), ("trinket", "小饰品"), ("bauble", "小摆件"), ("whatsit", "玩意儿"),
         ("thingamajig", "小零件"), ("contraption", "装置"), ("knickknack", "摆件"), ("gewgaw", "饰物"),
         ("curio", "小古玩"), ("oddment", "零碎"), ("whatchamacallit", "小器件"), ("thingummy", "小配件"))
MAX_FACES_KEPT = 16_000  # a surface decimation could not thin to this (two sheets met) is drawn again
RESTING_SHARE = 0.3  # of the most probable side's probability: the sides an object is put on
ATTEMPTS = 8  # shapes drawn before giving up on a seed (a shape outside the limits after scaling is redrawn)


@dataclass(frozen=True)
class Look:
    """What a seed's object is called and looks like, drawn apart from its shape (cheap: no mesh)."""

    noun: str
    noun_zh: str
    colour: str
    family: str
    pattern: str = "plain"  # unseen_patterns.KINDS drawn for it (the mesh may leave it plain: UnseenObject.painted)


@dataclass
class UnseenObject:
    """A generated object: its library name, its family and the design ``write_unseen`` writes out."""

    name: str
    seed: int
    look: Look
    detail: str
    built: Built
    seconds: float
    attempts: int = 1  # shapes drawn: one outside the size limits, or whose surface opened, is drawn again
    baked: Baked | None = None  # its texture, for a patterned one
    painted: str = "plain"  # the pattern it has: look.pattern, or plain where no scale of it fitted


def object_name(seed: int) -> str:
    return f"unseen_{seed}"


def seed_of(name: str) -> int | None:
    """The seed of a generated object's library name (``object_name``'s inverse), None for other names."""
    head, _, tail = name.partition("_")
    return int(tail) if head == "unseen" and tail.isdigit() and object_name(int(tail)) == name else None


def look_of(seed: int) -> Look:
    """The seed's noun, colour and family (its own random stream, so a shape change keeps them)."""
    rng = np.random.default_rng([seed, 1])
    noun, zh = NOUNS[int(rng.integers(len(NOUNS)))]
    colours = list(COLOURS)
    colour = colours[int(rng.integers(len(colours)))]
    family = FAMILIES[int(rng.integers(len(FAMILIES)))]
    return Look(noun, zh, colour, family, pattern_kind(seed, colour)[0])


def footprint_widths(vertices: NDArray[np.float64], angles: int = 180) -> tuple[float, float, float]:
    """(narrowest width, angle of it, longest width) of the points' xy projection, over ``angles`` directions."""
    a = np.linspace(0.0, np.pi, angles, endpoint=False)
    w = np.ptp(vertices[:, :2] @ np.stack([np.cos(a), np.sin(a)]), axis=0)
    k = int(np.argmin(w))
    return float(w[k]), float(a[k]), float(w.max())


def sizes(mesh: trimesh.Trimesh) -> dict[str, float]:
    """The object's narrowest and longest width across and height, as ``SIZE_LIMITS`` names them."""
    narrow, _, longest = footprint_widths(np.asarray(mesh.convex_hull.vertices))
    return {"narrowest": narrow, "longest": longest, "height": float(mesh.extents[2])}


def _transform(shape: Shape, T: NDArray[np.float64]) -> None:
    shape.mesh.apply_transform(T)
    for p in shape.parts:
        p.apply_transform(T)


def _collision(shape: Shape) -> list[trimesh.Trimesh]:
    """The collision parts as written: each part's hull and each vertex group's, at most 160 vertices."""
    v = np.asarray(shape.mesh.vertices)
    return [simplify_hull(p.convex_hull) for p in shape.parts] + \
        [simplify_hull(trimesh.convex.convex_hull(v[g])) for g in shape.groups]


def _freeze(shape: Shape) -> None:
    """The vertex groups' hulls become parts, so that from here on they move with the surface exactly."""
    shape.parts, shape.groups = _collision(shape), []


def _rest(shape: Shape, nearest: bool = False) -> None:
    """Turn the shape onto a side it rests on as the physics sees it (the layouts stand objects in the
    model frame): the hull of its collision parts about their centre of mass, each part weighing in
    proportion to its volume as in ``mjcf.add_object``. The most probable side, or with ``nearest`` the
    side among the likely ones that turns it least (a small correction after the surface changed)."""
    parts = _collision(shape)
    hull = trimesh.convex.convex_hull(np.vstack([p.vertices for p in parts]))
    volume = np.array([p.volume for p in parts])
    com = (volume[:, None] * np.array([p.center_mass for p in parts])).sum(axis=0) / volume.sum()
    if not inside_hull(hull, com):
        com = hull.centroid  # trimesh would redraw a centre of mass outside the hull for ever
    transforms, probs = trimesh.poses.compute_stable_poses(hull, center_mass=com, threshold=0.0)
    # Sides with a small basin are stable only in theory: a nudge (or MuJoCo's soft contact) tips them.
    likely = np.asarray(transforms)[np.asarray(probs) >= RESTING_SHARE * float(np.max(probs))]
    pick = int(np.argmax(likely[:, 2, 2])) if nearest else 0  # [2, 2]: how much of up stays up
    _transform(shape, likely[pick])


def _fit(shape: Shape, rng: np.random.Generator) -> None:
    """Turn about z so the narrowest width lies along y, then scale into ``_FIT``: all axes together
    (a shape too wide across gets a width drawn from the allowed range, keeping its proportions), then
    x alone where it is too long, z alone where it is too tall or flat. A scale along the resting frame's axes keeps the resting side
    stable: the centre of mass stays over it."""
    _, angle, _ = footprint_widths(np.asarray(shape.mesh.convex_hull.vertices))
    _transform(shape, trimesh.transformations.rotation_matrix(np.pi / 2 - angle, [0, 0, 1]))
    ext = shape.mesh.extents
    lo, hi = _FIT["narrowest"]
    s = 1.0 if lo <= ext[1] <= hi else (lo / ext[1] if ext[1] < lo else rng.uniform(lo + 0.25 * (hi - lo), hi) / ext[1])
    sx = s * min(1.0, _FIT["longest"][1] / (ext[0] * s))
    sz = np.clip(ext[2] * s, *_FIT["height"]) / ext[2]  # with x and y unless that leaves the height range
    _transform(shape, np.diag([sx, s, sz, 1.0]))


def _to_model_frame(shape: Shape) -> None:
    """Footprint centre to the origin, on the 10-micrometre grid the OBJ files keep (write_obj): the
    written mesh must be in the model frame too, and a vertex rounded across the footprint band's edge
    would move the footprint's centre."""
    grid = 1e-5
    shape.mesh.vertices = np.round(shape.mesh.vertices / grid) * grid
    T = normalising_transform(shape.mesh)
    T[:3, 3] = np.round(T[:3, 3] / grid) * grid
    _transform(shape, T)
    shape.mesh.vertices = np.round(shape.mesh.vertices / grid) * grid


def _within_limits(mesh: trimesh.Trimesh) -> bool:
    got = sizes(mesh)
    return all(lo - 1e-4 <= got[k] <= hi + 1e-4 for k, (lo, hi) in SIZE_LIMITS.items())


def _draw(rng: np.random.Generator, family: str) -> tuple[trimesh.Trimesh, list[trimesh.Trimesh], str] | None:
    """One shape of ``family`` on its resting side, within the size limits, with its collision parts;
    None when it cannot be made so."""
    shape = BUILDERS[family](rng)
    if not closed(shape.mesh) or len(shape.mesh.faces) > MAX_FACES_KEPT:
        return None  # a shape whose surface could not be thinned (two sheets met): drawn again
    shape.parts = [simplify_hull(p.convex_hull) for p in shape.parts]  # as written, moved as a whole from here
    _rest(shape)
    _fit(shape, rng)
    if family == "scan":
        shape.mesh = add_noise(shape.mesh, rng, rng.uniform(*NOISE))
    _freeze(shape)
    _rest(shape, nearest=True)
    _to_model_frame(shape)
    if not (closed(shape.mesh) and _within_limits(shape.mesh)):
        return None
    return shape.mesh, shape.parts, shape.detail


def unseen_object(seed: int) -> UnseenObject:
    """The object of ``seed`` (any int >= 0; see ``DEV_SEEDS`` / ``TEST_SEEDS``): deterministic."""
    if seed < 0:
        raise ValueError(f"seed must be >= 0, got {seed}")
    start = time.perf_counter()
    look = look_of(seed)
    rng = np.random.default_rng([seed, 0])
    for attempt in range(1, ATTEMPTS + 1):
        drawn = _draw(rng, look.family)
        if drawn is not None:
            break
    else:
        raise RuntimeError(f"seed {seed}: no {look.family} within the size limits in {ATTEMPTS} draws")
    mesh, parts, detail = drawn
    check_mesh(mesh, object_name(seed))
    symmetry = detect_symmetry(mesh)
    props = np.random.default_rng([seed, 2])
    density = float(np.exp(props.uniform(*np.log(DENSITY))))
    mass = round(float(np.clip(density * mesh.volume, *MASS)), 4)
    friction = round(float(props.uniform(*FRICTION)), 3)
    painted = paint(seed, look.colour, mesh)
    fields = info("generated", [look.noun], [look.noun_zh], list(painted.colours), COLOURS[look.colour], mass,
                  friction, symmetry)
    fields["resting_poses"] = resting_poses(mesh, symmetry)
    built = Built(mesh, fields, parts=parts)
    baked = bake(mesh, painted.colour_at) if painted.colour_at is not None else None
    return UnseenObject(object_name(seed), seed, look, detail, built, time.perf_counter() - start, attempt, baked,
                        painted.kind)
