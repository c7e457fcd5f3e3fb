"""The occluded layout: a target partly hidden, as seen from a camera, behind a taller occluder.

The target's visible fraction (visible pixels / pixels when rendered alone) is searched into a
band (default [0.3, 0.8]) by rendering segmentation in a table-only sandbox at reduced
resolution; the remaining objects are packed around, and the fraction is measured again with
everything present.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import NDArray

from saygrasp.core.errors import SceneError
from saygrasp.core.transforms import make_transform
from saygrasp.sim.compiled import CompiledWorld
from saygrasp.sim.footprint import Footprint, footprint_overlap
from saygrasp.sim.ground_truth import instance_mask, solo_mask, visible_fraction
from saygrasp.sim.layout import (ClutterItem, OccludedLayout, Placement, Region, bounding_radius, inside_and_clear, item_footprint,
                                 upright_pose)
from saygrasp.sim.packed import packed
from saygrasp.sim.sandbox import set_free_pose, table_world
from saygrasp.sim.scene import CameraSpec, TableSpec

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class _Found:
    """The best target / occluder pair found so far and the target's visible fraction there."""

    fraction: float
    target: Placement
    occluder: Placement
    occluder_item: ClutterItem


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
    if not others:
        raise SceneError("an occluded layout needs at least two objects (a target and an occluder)", "add objects or raise placement.count")
    table = table or TableSpec()
    order = sorted(range(len(others)), key=lambda i: -_occluder_score(others[i]))
    candidates = [others[i] for i in order[:n_occluders]]
    small_cam = camera.model_copy(
        update={"width": max(16, camera.width // search_scale), "height": max(16, camera.height // search_scale)}
    )
    best = _search(target, candidates, region, rng, small_cam, table, band, gap, max_target_tries, obstacles)
    if best is None:
        raise SceneError(
            f"cannot place {target.instance} and an occluder inside the region {list(region)}",
            "enlarge placement.region or move the camera so that it sees the region",
        )
    rest = [o for o in others if o.instance != best.occluder_item.instance]
    near = [item_footprint(target, best.target.T_world_obj), item_footprint(best.occluder_item, best.occluder.T_world_obj)]
    placed_rest = packed(rest, region, rng, table.height, obstacles=[*obstacles, *near], gap=gap) if rest else []
    placements = [best.target, best.occluder, *placed_rest]
    # Measure with everything present: other objects may hide the target further.
    world = table_world(table, placements, [small_cam])
    frac = visible_fraction(world, small_cam.name, target.instance)
    world.close()
    if not band[0] <= frac <= band[1]:
        log.warning("occluded: %s is %.0f%% visible, outside the band %s", target.instance, 100 * frac, band)
    rank = {it.instance: i for i, it in enumerate([target, *others])}
    placements.sort(key=lambda p: rank[p.instance])
    return OccludedLayout(placements, target.instance, best.occluder_item.instance, frac)


def _occluder_score(item: ClutterItem) -> float:
    # How much an object can hide: its height times its width (seen from any side).
    return float(item.vertices[:, 2].max()) * bounding_radius(item.vertices)


def _search(
    target: ClutterItem, candidates: list[ClutterItem], region: Region, rng: np.random.Generator, camera: CameraSpec,
    table: TableSpec, band: tuple[float, float], gap: float, max_target_tries: int, obstacles: Sequence[Footprint],
) -> _Found | None:
    """Target spots and occluder poses, rendered in a sandbox, until the fraction lands in ``band``."""
    h = table.height
    lo, hi = np.array(region[:2]), np.array(region[2:])
    cam_xy = np.array(camera.position[:2])
    floor_z = h - table.thickness - table.leg_height - 5.0
    sandbox = [target, *candidates]
    world = table_world(
        table,
        [Placement(it.instance, it.entry, make_transform(np.eye(3), [-3.0, 0.5 * k, floor_z]), it.rgba) for k, it in enumerate(sandbox)],
        [camera],
    )
    mid = float(np.mean(band))
    best: _Found | None = None
    try:
        for attempt in range(max_target_tries):
            occluder = candidates[attempt % len(candidates)]
            t_xy = rng.uniform(lo, hi)
            T_t = upright_pose(t_xy[0], t_xy[1], rng.uniform(-np.pi, np.pi), h)
            fp_t = item_footprint(target, T_t)
            if not inside_and_clear(fp_t, lo, hi, obstacles, gap):
                continue
            poses = _occluder_poses(fp_t, occluder, t_xy, cam_xy, bounding_radius(target.vertices), rng, h, gap)
            poses = [T for T in poses if inside_and_clear(item_footprint(occluder, T), lo, hi, obstacles, gap)]
            if not poses:
                continue
            fracs = _visible_fractions(world, camera.name, sandbox, target, T_t, occluder, poses)
            if fracs is None:
                continue
            in_band = np.flatnonzero((fracs >= band[0]) & (fracs <= band[1]))
            k = int(rng.choice(in_band)) if in_band.size else int(np.argmin(np.abs(fracs - mid)))
            if best is None or in_band.size or abs(fracs[k] - mid) < abs(best.fraction - mid):
                best = _Found(
                    float(fracs[k]), Placement(target.instance, target.entry, T_t, target.rgba),
                    Placement(occluder.instance, occluder.entry, poses[k], occluder.rgba), occluder,
                )
            if in_band.size:
                break
    finally:
        world.close()
    return best


def _occluder_poses(
    target_fp: Footprint, occluder: ClutterItem, t_xy: NDArray[np.float64], cam_xy: NDArray[np.float64],
    target_radius: float, rng: np.random.Generator, table_height: float, gap: float,
) -> list[NDArray[np.float64]]:
    """Occluder poses between the target and the camera: two yaws, seven sideways offsets."""
    d = cam_xy - t_xy
    d /= np.linalg.norm(d)
    side = np.array([-d[1], d[0]]) * (1 if rng.random() < 0.5 else -1)
    yaw0 = rng.uniform(-np.pi, np.pi)
    offsets = np.linspace(0.0, 1.2 * (target_radius + bounding_radius(occluder.vertices)), 7)
    return [
        _separate_along(target_fp, occluder, t_xy + side * s, d, yaw, table_height, gap)
        for yaw in (yaw0, yaw0 + np.pi / 2) for s in offsets
    ]


def _separate_along(
    target_fp: Footprint, occluder: ClutterItem, start: NDArray[np.float64], direction: NDArray[np.float64],
    yaw: float, table_height: float, gap: float,
) -> NDArray[np.float64]:
    """Smallest step along ``direction`` (5 mm steps) that frees the occluder from the target."""
    for k in range(200):
        xy = start + direction * (0.005 * k)
        T = upright_pose(xy[0], xy[1], yaw, table_height)
        if footprint_overlap(item_footprint(occluder, T), target_fp) < -gap:
            return T
    raise SceneError("cannot place the occluder next to the target", "use smaller objects")


def _visible_fractions(
    world: CompiledWorld, camera: str, sandbox: list[ClutterItem], target: ClutterItem, T_target: NDArray[np.float64],
    occluder: ClutterItem, poses: list[NDArray[np.float64]],
) -> NDArray[np.float64] | None:
    """The target's visible fraction with the occluder at each pose (None: the target is out of view)."""
    for k, it in enumerate(sandbox):
        _park(world, it.instance, k)
    set_free_pose(world, target.instance, T_target)
    mujoco.mj_forward(world.model, world.data)
    alone = int(solo_mask(world, camera, target.instance).sum())
    if alone == 0:
        return None
    fracs = []
    for T in poses:
        set_free_pose(world, occluder.instance, T)
        mujoco.mj_forward(world.model, world.data)
        fracs.append(instance_mask(world, camera, target.instance).sum() / alone)
    return np.array(fracs, dtype=float)


def _park(world: CompiledWorld, instance: str, k: int) -> None:
    # Under the floor: hidden from every camera above it (no physics steps run during the search).
    set_free_pose(world, instance, make_transform(np.eye(3), [-3.0, 0.5 * k, -5.0]))
