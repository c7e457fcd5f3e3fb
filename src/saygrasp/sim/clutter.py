"""A scene's objects placed: explicit poses as given, the rest by the scene's placement rule.

The rules (``placement.layout``):

- ``packed`` (``packed.py``): upright objects, random yaw, footprints at least ``gap`` apart, inside a region.
- ``pile`` (``pile.py``): dropped from above in random orientations into the region's centre, settled by physics.
- ``occluded`` (``occluded.py``): a target with a taller occluder between it and the camera; the
  target's visible fraction is searched into a band and returned for scoring.

All randomness comes from one generator seeded by the rule's seed, so a seed gives the same layout every time.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.errors import SceneError
from saygrasp.core.transforms import make_transform
from saygrasp.objects.library import ObjectLibrary
from saygrasp.sim.footprint import object_footprint
from saygrasp.sim.layout import ClutterItem, OccludedLayout, Placement, random_colour
from saygrasp.sim.objects import resolve_object
from saygrasp.sim.occluded import occluded
from saygrasp.sim.packed import packed
from saygrasp.sim.pile import pile
from saygrasp.sim.scene import Scene


def scene_seed(scene: Scene, seed: int | None = None) -> int:
    """The seed a scene is built with: the caller's, else its placement rule's, else 0 (never entropy,
    so a scene file gives the same world, depth noise included, every time it is opened)."""
    if seed is not None:
        return int(seed)
    return int(scene.placement.seed) if scene.placement else 0


def place_scene_objects(
    scene: Scene, library: ObjectLibrary, seed: int | None = None
) -> tuple[list[Placement], OccludedLayout | None]:
    """Placements for every object of a scene: explicit poses as given, the rest by the placement rule."""
    rule = scene.placement
    rng = np.random.default_rng(scene_seed(scene, seed))
    used: set[str] = {o.instance for o in scene.objects if o.instance}
    counts: dict[str, int] = {}

    def instance_name(base: str) -> str:
        while True:
            k = counts.get(base, 0)
            counts[base] = k + 1
            name = f"{base}_{k}"
            if name not in used:
                used.add(name)
                return name

    posed: list[Placement] = []
    unposed: list[ClutterItem] = []
    verts_of: dict[str, NDArray[np.float64]] = {}
    for obj in scene.objects:
        resolved = resolve_object(scene, obj, library)
        assert resolved is not None
        name = obj.instance or instance_name(resolved.entry.name)
        if obj.posed:
            verts_of[name] = resolved.vertices
            R = obj.rotation()
            t = obj.world_position(R, resolved.vertices, scene.table.height)
            posed.append(Placement(name, resolved.entry, make_transform(R, t), resolved.rgba))
        else:
            unposed.append(ClutterItem(name, resolved.entry, resolved.vertices, resolved.rgba))
    if rule is None:
        if unposed:
            raise SceneError(f"{unposed[0].instance} has no position and the scene has no placement rule", "add `placement: {layout: packed}`")
        return posed, None
    # Random library objects fill up to `count`.
    extra = max(0, (rule.count or 0) - len(unposed))
    names = library.names()
    # Without replacement (while the library lasts): varied scenes, and two 22 cm plates rarely fit anyway.
    picks = np.concatenate([rng.permutation(len(names)) for _ in range(extra // len(names) + 1)])[:extra]
    for i in picks:
        entry = library.get(names[int(i)])
        unposed.append(
            ClutterItem(instance_name(entry.name), entry, np.asarray(library.mesh(entry.name).vertices), random_colour(entry, rng))
        )
    # Posed objects are obstacles for the rule (their vertices were loaded once, above).
    obstacles = [object_footprint(verts_of[p.instance], p.T_world_obj[:3, :3], p.T_world_obj[:3, 3]) for p in posed]
    table = scene.table
    layout = None
    if rule.layout == "packed":
        placed = packed(unposed, rule.region, rng, table.height, obstacles=obstacles)
    elif rule.layout == "pile":
        placed = pile(unposed, rule.region, rng, table)
    else:
        target_i = _target_index(unposed, rule.target)
        target = unposed[target_i]
        others = [u for i, u in enumerate(unposed) if i != target_i]
        layout = occluded(target, others, rule.region, rng, scene.camera(rule.camera), table, obstacles=obstacles)
        placed = layout.placements
    return posed + placed, layout


def _target_index(items: Sequence[ClutterItem], target: str | None) -> int:
    if target is None:
        return 0
    for i, it in enumerate(items):
        if it.instance == target or it.entry.name == target:
            return i
    raise SceneError(f"occlusion target {target!r} is not among the objects without a position", "name one of them in placement.target")
