"""Seeded clutter generators: packed, pile and occluded tabletop layouts.

All randomness comes from the ``numpy.random.Generator`` passed in, so a seed
gives the same layout every time.

- ``packed``: upright objects, random yaw, footprints at least ``gap`` apart, inside a region.
- ``pile``: dropped from above in random orientations into the region's centre, then settled by physics.
- ``occluded``: a target with a taller occluder between it and the camera; the
  target's visible fraction (visible pixels / pixels when rendered alone) is searched into a band
  (default [0.3, 0.8]) and returned for scoring.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import mujoco
import numpy as np
from numpy.typing import NDArray

from saygrasp.core.transforms import make_transform, matrix_to_quat_wxyz, rot_z
from saygrasp.core.errors import SceneError
from saygrasp.objects.entry import ObjectEntry
from saygrasp.core.colours import COLOURS, colour_rgba
from saygrasp.sim.scene import CameraSpec, Footprint, Scene, TableSpec, footprint_overlap, object_footprint

if TYPE_CHECKING:
    from saygrasp.objects.library import ObjectLibrary

log = logging.getLogger(__name__)

Region = tuple[float, float, float, float]  # x_min, y_min, x_max, y_max
# packed: how many free spots to compare before taking the most compact one.
COMPACT_CANDIDATES = 12


@dataclass(frozen=True)
class ClutterItem:
    """An object to place: instance name, library entry, model-frame vertices (N, 3), colour."""

    instance: str
    entry: ObjectEntry
    vertices: NDArray[np.float64]
    rgba: tuple[float, float, float, float] | None = None

    @cached_property
    def hull_xy(self) -> NDArray[np.float64]:
        """Convex outline (M, 2) of the upright model: yaw only rotates it, so compute it once."""
        return object_footprint(self.vertices, np.eye(3), np.zeros(3)).hull_xy

    @cached_property
    def z_range(self) -> tuple[float, float]:
        return float(self.vertices[:, 2].min()), float(self.vertices[:, 2].max())


@dataclass(frozen=True)
class Placement:
    """Where an instance goes: ``T_world_obj`` maps its model frame to the world."""

    instance: str
    entry: ObjectEntry
    T_world_obj: NDArray[np.float64]
    rgba: tuple[float, float, float, float] | None = None

    @property
    def object_name(self) -> str:
        return self.entry.name


@dataclass(frozen=True)
class OccludedLayout:
    """An occluded layout: all placements, the hidden target, its occluder and its visible fraction.

    ``World.from_scene`` replaces ``visible_fraction`` by the value measured in
    the built world (full resolution, robot present, after settling).
    """

    placements: list[Placement]
    target: str
    occluder: str
    visible_fraction: float


# --------------------------------------------------------------------------- helpers


def items_from_names(
    library: "ObjectLibrary", names: Sequence[str], rng: np.random.Generator | None = None,
    colours: Sequence[str | None] | None = None,
) -> list[ClutterItem]:
    """Items for library names, numbered per name (apple_0, apple_1); random listed colours with ``rng``."""
    counts: dict[str, int] = {}
    items = []
    for i, name in enumerate(names):
        entry = library.get(name)
        k = counts.get(entry.name, 0)
        counts[entry.name] = k + 1
        colour = colours[i] if colours is not None else None
        rgba = colour_rgba(colour) if colour else (_random_colour(entry, rng) if rng is not None else None)
        items.append(ClutterItem(f"{entry.name}_{k}", entry, np.asarray(library.mesh(entry.name).vertices), rgba))
    return items


def _random_colour(entry: ObjectEntry, rng: np.random.Generator) -> tuple[float, float, float, float] | None:
    known = [c for c in entry.colours if c in COLOURS]
    return COLOURS[known[int(rng.integers(len(known)))]] if known else None


def _radius(vertices: NDArray[np.float64]) -> float:
    return float(np.linalg.norm(vertices[:, :2], axis=1).max())


def _upright(item: ClutterItem, x: float, y: float, yaw: float, table_height: float) -> NDArray[np.float64]:
    # Model frames stand on z = 0, so z = table height rests the object on the top.
    return make_transform(rot_z(yaw), [x, y, table_height])


def _footprint(item: ClutterItem, T: NDArray[np.float64]) -> Footprint:
    if T[2, 2] > 1.0 - 1e-12:  # upright: rotate the cached outline
        z0, z1 = item.z_range
        return Footprint(item.hull_xy @ T[:2, :2].T + T[:2, 3], z0 + T[2, 3], z1 + T[2, 3])
    return object_footprint(item.vertices, T[:3, :3], T[:3, 3])


def _inside_and_clear(fp: Footprint, lo, hi, others: Sequence[Footprint], gap: float) -> bool:
    return bool(np.all(fp.hull_xy >= lo) and np.all(fp.hull_xy <= hi)) and _clear(fp, others, gap)


def _clear(fp: Footprint, others: Sequence[Footprint], gap: float) -> bool:
    return all(footprint_overlap(fp, o) < -gap for o in others)


# --------------------------------------------------------------------------- packed


def packed(
    items: Sequence[ClutterItem], region: Region, rng: np.random.Generator, table_height: float = 0.0,
    obstacles: Sequence[Footprint] = (), gap: float = 0.01, max_tries: int = 300, restarts: int = 20,
) -> list[Placement]:
    """Upright, random yaw, footprints ``gap`` apart and inside ``region``; largest objects first.

    Rejection sampling, restarted from scratch (same generator, so still
    deterministic) when an object finds no spot in ``max_tries`` draws;
    SceneError after ``restarts`` failed layouts.
    """
    order = sorted(range(len(items)), key=lambda i: -_footprint_area(items[i].vertices))
    failed = items[order[0]] if order else None
    for _ in range(restarts):
        out, failed = _try_packed([items[i] for i in order], region, rng, table_height, obstacles, gap, max_tries)
        if out is not None:
            return [out[it.instance] for it in items]
    assert failed is not None
    raise SceneError(
        f"cannot fit {failed.instance} into the region {list(region)} with the other {len(items) - 1} objects",
        "enlarge placement.region, use fewer or smaller objects, or another seed",
    )


def _footprint_area(vertices: NDArray[np.float64]) -> float:
    from scipy.spatial import ConvexHull

    try:
        return float(ConvexHull(vertices[:, :2]).volume)
    except Exception:
        return 0.0


def _try_packed(
    items: Sequence[ClutterItem], region: Region, rng: np.random.Generator, table_height: float,
    obstacles: Sequence[Footprint], gap: float, max_tries: int,
) -> tuple[dict[str, Placement] | None, ClutterItem | None]:
    lo = np.array(region[:2], dtype=float)
    hi = np.array(region[2:], dtype=float)
    placed: list[Footprint] = list(obstacles)
    # Bounding circles of what is placed: most candidates are cleared (or rejected) by these
    # without the exact separating-axis test.
    centres = [fp.hull_xy.mean(0) for fp in placed]
    radii = [float(np.linalg.norm(fp.hull_xy - c, axis=1).max()) for fp, c in zip(placed, centres)]
    out: dict[str, Placement] = {}
    for item in items:
        # All candidate poses at once: yaw, then x, y (drawn in one block for determinism).
        yaw = rng.uniform(-np.pi, np.pi, size=max_tries)
        xy = rng.uniform(lo, hi, size=(max_tries, 2))
        c, s_ = np.cos(yaw), np.sin(yaw)
        R = np.stack([np.stack([c, -s_], -1), np.stack([s_, c], -1)], -2)  # (K, 2, 2)
        hulls = np.einsum("kij,mj->kmi", R, item.hull_xy) + xy[:, None, :]
        inside = np.all((hulls >= lo) & (hulls <= hi), axis=(1, 2))
        r_i = float(np.linalg.norm(item.hull_xy, axis=1).max())
        if placed:
            dist = np.linalg.norm(xy[:, None, :] - np.array(centres)[None], axis=2)  # (K, P)
            reach = r_i + np.array(radii)[None] + gap
        z0, z1 = item.z_range
        # Among the first few free spots, take the one nearest the objects placed so far
        # (the region's centre for the first): a packed cluster, not a sparse scatter.
        anchor = np.mean(centres[len(obstacles):], axis=0) if len(placed) > len(obstacles) else (lo + hi) / 2
        free: list[int] = []
        for k in np.flatnonzero(inside):
            fp = Footprint(hulls[k], z0 + table_height, z1 + table_height)
            if placed:
                near = np.flatnonzero(dist[k] <= reach[0])
                if not all(footprint_overlap(fp, placed[j]) < -gap for j in near):
                    continue
            free.append(int(k))
            if len(free) >= COMPACT_CANDIDATES:
                break
        if not free:
            return None, item
        k = free[int(np.argmin(np.linalg.norm(xy[free] - anchor, axis=1)))]
        T = _upright(item, xy[k, 0], xy[k, 1], yaw[k], table_height)
        placed.append(Footprint(hulls[k], z0 + table_height, z1 + table_height))
        centres.append(xy[k].copy())
        radii.append(r_i)
        out[item.instance] = Placement(item.instance, item.entry, T, item.rgba)
    return out, None


# --------------------------------------------------------------------------- mini worlds


def _mini_scene(table: TableSpec, cameras: Sequence[CameraSpec] = ()) -> Scene:
    """A scene with only the table (and cameras): the sandbox for dropping and occlusion checks."""
    kwargs = {"cameras": list(cameras)} if cameras else {}
    return Scene(robot=None, table=table, objects=[], placement=None, **kwargs)


def _mini_world(scene: Scene, placements: list[Placement]):
    from saygrasp.sim.world import World, build_spec

    spec, _ = build_spec(scene, placements, None)
    return World(spec, scene, None, placements)


def _free_qpos_adr(world, instance: str) -> int:
    return int(world.model.joint(f"{instance}/free").qposadr[0])


def _body_T(world, instance: str) -> NDArray[np.float64]:
    bid = world.instances[instance].body_id
    return make_transform(world.data.xmat[bid].reshape(3, 3), world.data.xpos[bid])


# --------------------------------------------------------------------------- pile


def pile(
    items: Sequence[ClutterItem], region: Region, rng: np.random.Generator, table: TableSpec | None = None,
    settle_s: float = 1.0, spread: float = 0.06, workspace_margin: float = 0.08,
) -> list[Placement]:
    """Drop the objects one after the other, in random orientations, onto the region's centre.

    Each object falls from just above the pile so far and is settled (up to
    ``settle_s``) before the next one drops: a heap, not a scatter. Objects
    that roll off the table, or out of the region grown by ``workspace_margin``,
    are left out (logged), as GIGA removes objects that leave its workspace.
    """
    from scipy.spatial.transform import Rotation

    table = table or TableSpec()
    centre = np.array([(region[0] + region[2]) / 2, (region[1] + region[3]) / 2])
    half = np.array([region[2] - region[0], region[3] - region[1]]) / 2
    spread_xy = np.minimum(half * 0.6, spread)
    floor_z = table.height - table.thickness - table.leg_height
    # Every object starts parked on the floor far from the table, then is moved in to drop.
    parked = [
        Placement(it.instance, it.entry, make_transform(np.eye(3), [-3.0, -3.0 + 0.5 * k, floor_z + 0.001]), it.rgba)
        for k, it in enumerate(items)
    ]
    world = _mini_world(_mini_scene(table), parked)
    m, d = world.model, world.data
    check = int(0.1 / m.opt.timestep)
    top = table.height
    dropped: list[str] = []
    for item in items:
        R = Rotation.random(random_state=rng).as_matrix()
        r = float(np.linalg.norm(item.vertices, axis=1).max())
        xy = centre + rng.uniform(-spread_xy, spread_xy)
        adr = _free_qpos_adr(world, item.instance)
        dof = int(m.joint(f"{item.instance}/free").dofadr[0])
        # The model origin is at the footprint, not the centre: lift by the full bounding radius.
        d.qpos[adr : adr + 3] = [xy[0], xy[1], top + r + 0.01]
        d.qpos[adr + 3 : adr + 7] = matrix_to_quat_wxyz(R)
        d.qvel[dof : dof + 6] = 0.0
        mujoco.mj_forward(m, d)
        dropped.append(item.instance)
        t0 = world.time
        while world.time - t0 < settle_s:
            world.step(check)
            if world.time - t0 > 0.3 and np.abs(d.qvel).max() < 0.03:
                break
        top = max(top, max(_top_z(world, n, it.vertices) for n, it in zip(dropped, items)))
    out = []
    for p in parked:
        T = _body_T(world, p.instance)
        on_table = T[2, 3] > table.height - 0.02 and bool(table.contains_xy(T[:2, 3]))
        in_workspace = bool(np.all(T[:2, 3] >= np.array(region[:2]) - workspace_margin)
                            and np.all(T[:2, 3] <= np.array(region[2:]) + workspace_margin))
        if on_table and in_workspace:
            out.append(Placement(p.instance, p.entry, T, p.rgba))
        else:
            log.info("pile: %s %s and is left out", p.instance,
                     "fell off the table" if not on_table else "rolled out of the workspace")
    world.close()
    return out


def _top_z(world, instance: str, vertices: NDArray[np.float64]) -> float:
    T = _body_T(world, instance)
    return float((vertices @ T[:3, :3].T + T[:3, 3])[:, 2].max())


# --------------------------------------------------------------------------- occluded


def _separate_along(
    target_fp: Footprint, occluder: ClutterItem, start: NDArray[np.float64], direction: NDArray[np.float64],
    yaw: float, table_height: float, gap: float,
) -> NDArray[np.float64]:
    """Smallest step along ``direction`` (5 mm steps) that frees the occluder from the target."""
    for k in range(200):
        xy = start + direction * (0.005 * k)
        T = _upright(occluder, xy[0], xy[1], yaw, table_height)
        if footprint_overlap(_footprint(occluder, T), target_fp) < -gap:
            return T
    raise SceneError("cannot place the occluder next to the target", "use smaller objects")


def _occluder_score(item: ClutterItem) -> float:
    # How much an object can hide: its height times its width (seen from any side).
    return float(item.vertices[:, 2].max()) * _radius(item.vertices)


def _set_pose(world, instance: str, T: NDArray[np.float64]) -> None:
    adr = _free_qpos_adr(world, instance)
    world.data.qpos[adr : adr + 3] = T[:3, 3]
    world.data.qpos[adr + 3 : adr + 7] = matrix_to_quat_wxyz(T[:3, :3])


def _park(world, instance: str, k: int) -> None:
    # Under the floor: hidden from every camera above it (no physics steps run during the search).
    _set_pose(world, instance, make_transform(np.eye(3), [-3.0, 0.5 * k, -5.0]))


def occluded(
    target: ClutterItem, others: Sequence[ClutterItem], region: Region, rng: np.random.Generator,
    camera: CameraSpec, table: TableSpec | None = None, band: tuple[float, float] = (0.3, 0.8),
    gap: float = 0.01, search_scale: int = 4, max_target_tries: int = 24, obstacles: Sequence[Footprint] = (),
    n_occluders: int = 3,
) -> OccludedLayout:
    """``target`` partly hidden, as seen from ``camera``, behind one of ``others``.

    The occluder (tried among the ``n_occluders`` best hiders: height x width)
    stands between the target and the camera; its sideways offset and yaw are
    searched, rendering segmentation at 1/``search_scale`` resolution, for a
    visible fraction inside ``band`` (else the closest found). The remaining
    objects are packed around. The returned ``visible_fraction`` is measured
    with all objects present.
    """
    from saygrasp.sim import ground_truth

    if not others:
        raise SceneError("an occluded layout needs at least two objects (a target and an occluder)", "add objects or raise placement.count")
    table = table or TableSpec()
    h = table.height
    order = sorted(range(len(others)), key=lambda i: -_occluder_score(others[i]))
    cands = [others[i] for i in order[:n_occluders]]
    small_cam = camera.model_copy(
        update={"width": max(16, camera.width // search_scale), "height": max(16, camera.height // search_scale)}
    )
    lo, hi = np.array(region[:2]), np.array(region[2:])
    cam_xy = np.array(camera.position[:2])
    r_t = _radius(target.vertices)
    floor_z = h - table.thickness - table.leg_height - 5.0
    sandbox = [target, *cands]
    world = _mini_world(
        _mini_scene(table, [small_cam]),
        [Placement(it.instance, it.entry, make_transform(np.eye(3), [-3.0, 0.5 * k, floor_z]), it.rgba) for k, it in enumerate(sandbox)],
    )
    mid = float(np.mean(band))
    best: tuple[float, Placement, Placement, ClutterItem] | None = None
    try:
        for attempt in range(max_target_tries):
            occluder = cands[attempt % len(cands)]
            t_xy = rng.uniform(lo, hi)
            T_t = _upright(target, t_xy[0], t_xy[1], rng.uniform(-np.pi, np.pi), h)
            fp_t = _footprint(target, T_t)
            if not _inside_and_clear(fp_t, lo, hi, obstacles, gap):
                continue
            d = cam_xy - t_xy
            d /= np.linalg.norm(d)
            side = np.array([-d[1], d[0]]) * (1 if rng.random() < 0.5 else -1)
            yaw0 = rng.uniform(-np.pi, np.pi)
            offsets = np.linspace(0.0, 1.2 * (r_t + _radius(occluder.vertices)), 7)
            poses = [
                _separate_along(fp_t, occluder, t_xy + side * s, d, yaw, h, gap)
                for yaw in (yaw0, yaw0 + np.pi / 2) for s in offsets
            ]
            poses = [T for T in poses if _inside_and_clear(_footprint(occluder, T), lo, hi, obstacles, gap)]
            if not poses:
                continue
            for k, it in enumerate(sandbox):
                _park(world, it.instance, k)
            _set_pose(world, target.instance, T_t)
            mujoco.mj_forward(world.model, world.data)
            alone = int(ground_truth.solo_mask(world, small_cam.name, target.instance).sum())
            if alone == 0:
                continue
            fracs = []
            for T in poses:
                _set_pose(world, occluder.instance, T)
                mujoco.mj_forward(world.model, world.data)
                fracs.append(ground_truth.instance_mask(world, small_cam.name, target.instance).sum() / alone)
            fracs_a = np.array(fracs, dtype=float)
            in_band = np.flatnonzero((fracs_a >= band[0]) & (fracs_a <= band[1]))
            k = int(rng.choice(in_band)) if in_band.size else int(np.argmin(np.abs(fracs_a - mid)))
            if best is None or in_band.size or abs(fracs_a[k] - mid) < abs(best[0] - mid):
                best = (
                    float(fracs_a[k]), Placement(target.instance, target.entry, T_t, target.rgba),
                    Placement(occluder.instance, occluder.entry, poses[k], occluder.rgba), occluder,
                )
            if in_band.size:
                break
    finally:
        world.close()
    if best is None:
        raise SceneError(
            f"cannot place {target.instance} and an occluder inside the region {list(region)}",
            "enlarge placement.region or move the camera so that it sees the region",
        )
    _, p_t, p_o, occluder = best
    rest = [o for o in others if o.instance != occluder.instance]
    near = [_footprint(target, p_t.T_world_obj), _footprint(occluder, p_o.T_world_obj)]
    placed_rest = packed(rest, region, rng, h, obstacles=[*obstacles, *near], gap=gap) if rest else []
    placements = [p_t, p_o, *placed_rest]
    # Measure with everything present: other objects may hide the target further.
    world = _mini_world(_mini_scene(table, [small_cam]), placements)
    frac = ground_truth.visible_fraction(world, small_cam.name, target.instance)
    world.close()
    if not band[0] <= frac <= band[1]:
        log.warning("occluded: %s is %.0f%% visible, outside the band %s", target.instance, 100 * frac, band)
    rank = {it.instance: i for i, it in enumerate([target, *others])}
    placements.sort(key=lambda p: rank[p.instance])
    return OccludedLayout(placements, target.instance, occluder.instance, frac)


# --------------------------------------------------------------------------- scenes


def place_scene_objects(
    scene: Scene, library: "ObjectLibrary", seed: int | None = None
) -> tuple[list[Placement], OccludedLayout | None]:
    """Placements for every object of a scene: explicit poses as given, the rest by the placement rule."""
    from saygrasp.sim.objects import resolve_object
    from saygrasp.sim.scene import _object_position

    rule = scene.placement
    rng = np.random.default_rng(seed if seed is not None else (rule.seed if rule else 0))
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
            t = _object_position(obj, R, resolved.vertices, scene.table.height)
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
            ClutterItem(instance_name(entry.name), entry, np.asarray(library.mesh(entry.name).vertices), _random_colour(entry, rng))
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
