"""Grasp-quality cases: one procedural object (``sim.primitive_objects``), sometimes with a
neighbour, at a random pose on the table; the camera's view; perception on a generic command
("pick up the red thing": the library has no model of it, so the pose and shape come from the
view); the grasp plan on that pose; and a floating-hand physics trial (``sim.grasp_trial``) to
test any grasp of it. For ``scripts/grasp_data.py`` (training data) and
``benchmarks/bench_grasp_quality.py`` (the analytic and the learned ranking compared)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from saygrasp.core.errors import SaygraspError
from saygrasp.core.gripper import PANDA_HAND
from saygrasp.core.transforms import make_transform, rot_z
from saygrasp.grasp.options import GraspOptions
from saygrasp.grasp.plan import GraspPlan, plan_grasps
from saygrasp.language import parse
from saygrasp.objects.entry import ObjectEntry
from saygrasp.objects.library import ObjectLibrary
from saygrasp.perception import perceive
from saygrasp.perception.result import PerceptionResult
from saygrasp.sim.grasp_trial import GraspTrial
from saygrasp.sim.layout import Placement
from saygrasp.sim.primitive_objects import random_object
from saygrasp.sim.sandbox import body_pose, table_world
from saygrasp.sim.scene import Scene

TARGET = "thing"
AREA = ((0.40, 0.62), (-0.18, 0.18))  # x, y on the table (m)
NEIGHBOUR_P = 0.4


@dataclass
class Case:
    kind: str
    colour: str
    placements: list[Placement]
    perception: PerceptionResult | None = None
    plan: GraspPlan | None = None
    trial: GraspTrial | None = None
    error: str = ""
    timings: dict[str, float] = field(default_factory=dict)


def _footprint_radius(extents: tuple[float, float, float] | None) -> float:
    e = np.asarray(extents if extents is not None else (0.1, 0.1, 0.1))
    return float(np.hypot(e[0], e[1]) / 2)


def _layout(rng: np.random.Generator, folder: Path, target: ObjectEntry | None) -> tuple[list[Placement], str, str]:
    if target is None:
        entry, _, colour = random_object(rng, folder, TARGET)
    else:
        entry, colour = target, target.colours[0]
    x, y = rng.uniform(*AREA[0]), rng.uniform(*AREA[1])
    placements = [Placement(TARGET, entry, make_transform(rot_z(rng.uniform(0, 2 * np.pi))[:3, :3], [x, y, 0.0]))]
    if rng.random() < NEIGHBOUR_P:
        other = entry
        for _ in range(10):  # a neighbour of another colour
            other, _, c2 = random_object(rng, folder, "neighbour")
            if c2 != colour:
                break
        if other is not entry and other.colours != entry.colours:
            a = rng.uniform(0, 2 * np.pi)
            d = _footprint_radius(entry.extents) + _footprint_radius(other.extents) + rng.uniform(0.01, 0.05)
            T = make_transform(rot_z(rng.uniform(0, 2 * np.pi))[:3, :3], [x + d * np.cos(a), y + d * np.sin(a), 0.0])
            placements.append(Placement("neighbour", other, T))
    return placements, entry.category, colour


def make_case(rng: np.random.Generator, folder: str | Path, library: ObjectLibrary,
              options: GraspOptions | None = None, target: ObjectEntry | None = None) -> Case:
    """A case drawn from ``rng`` (see the module doc); ``Case.error`` says why it has no plan.
    ``target``: this object (not in ``library``: a generated one, ``objects.unseen``) instead of a
    procedural one."""
    import time

    placements, kind, colour = _layout(rng, Path(folder), target)
    scene = Scene(robot=None, objects=[], placement=None)
    t0 = time.perf_counter()
    world = table_world(scene.table, placements, scene.cameras)
    try:
        world.settle(0.3)
        settled = [Placement(p.instance, p.entry, body_pose(world, p.instance)) for p in placements]
        frame = world.render_rgbd()
    finally:
        world.close()
    case = Case(kind, colour, settled)
    case.timings["render"] = time.perf_counter() - t0
    if settled[0].T_world_obj[2, 3] < scene.table.height - 0.01:
        case.error = "fell off the table"
        return case
    t0 = time.perf_counter()
    command = parse(f"pick up the {colour} thing", library)
    r = perceive(frame, command, library)
    case.perception = r
    case.timings["perceive"] = time.perf_counter() - t0
    if r.status != "ok" or r.pose is None or r.pose.observed_mesh is None or r.table is None:
        case.error = f"perception: {r.status} {r.target_object} {r.reason}"
        return case
    t0 = time.perf_counter()
    try:
        case.plan = plan_grasps(r.pose, library.shape_of(r.pose), r.scene_points_world, r.table.height, PANDA_HAND,
                                options=options)
    except SaygraspError as err:
        case.error = f"grasp: {err}"
    case.timings["plan"] = time.perf_counter() - t0
    case.trial = GraspTrial(scene, settled, TARGET, settle_s=0.05)
    return case
