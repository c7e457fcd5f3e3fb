"""The GIGA / VGN clutter-removal protocol: rounds of requests until the table is clear.

Each turn asks for a remaining object by colour and name. As in GIGA, only executed grasps
are attempts: a request the robot declines without moving asks for another object, and the
round ends when every remaining object was declined (GIGA: no grasp found), the table is
clear, or ``max_consecutive_failures`` executed grasps in a row failed.
"""

from __future__ import annotations

import time
import traceback
from typing import Any, Iterable

import mujoco
import numpy as np

from saygrasp.app.clear_way import run_clearing
from saygrasp.app.pipeline import Pipeline
from saygrasp.app.results import PipelineResult
from saygrasp.eval.episode import (
    LIFT_SUCCESS_HEIGHT,
    EpisodeScore,
    Snapshot,
    score_episode,
)
from saygrasp.eval.stats import mean_sd
from saygrasp.eval.suites import Suite, _scene, _words
from saygrasp.eval.unlisted import describe, seen_by_speaker, unlisted_metrics
from saygrasp.eval.unseen import (
    draw_unseen,
    unseen_count,
    unseen_entries,
    unseen_metrics,
)
from saygrasp.eval.worker import worker
from saygrasp.objects.library import ObjectLibrary
from saygrasp.objects.unseen import seed_of
from saygrasp.robot.drivers.sim import SimDriver
from saygrasp.sim import ground_truth as gt
from saygrasp.sim.scene import Scene
from saygrasp.sim.world import World

# From the moment the user stops speaking to a planned grasp: recognition, parsing, seeing, choosing, planning.
TO_GRASP_STAGES = ("speech", "language", "perception", "grasp", "motion")


def arm_moved(result: PipelineResult) -> bool:
    """Whether the turn executed a grasp: the arm went for the object (lifted it or not).

    GIGA / VGN log only executed grasps; a planner that finds no grasp ends the
    round instead of counting a failure. Our request-driven analogue: a request
    the robot declines (not found, ambiguous, cannot grasp, no collision-free
    path) is not a grasp attempt.
    """
    return grasps_executed(result) > 0


def grasps_executed(result: PipelineResult) -> int:
    """How many grasps of the target the arm went for in the turn: a grasp that closed on nothing or slipped
    is tried again another way (app.clear_way), and each one the arm made is an attempt."""
    actions = getattr(result, "actions", None)
    if actions:
        return sum(a.kind == "grasp" and a.status != "refused" for a in actions)
    return int(result.status == "success" or (result.status == "failed" and result.stage == "execution"))


def _park(world: World, instance: str, slot: int) -> None:
    """Take a removed object off the table (as the GIGA protocol does after a grasp)."""
    body = world.instances[instance].body_id
    jnt = int(world.model.body_jntadr[body])
    adr, vadr = int(world.model.jnt_qposadr[jnt]), int(world.model.jnt_dofadr[jnt])
    world.data.qpos[adr:adr + 7] = [3.0 + 0.4 * slot, 3.0, 0.2, 1.0, 0.0, 0.0, 0.0]
    world.data.qvel[vadr:vadr + 6] = 0.0
    mujoco.mj_forward(world.model, world.data)


def _round_objects(suite: Suite, rng: np.random.Generator) -> tuple[list[dict[str, str]], dict[str, tuple[str, str]]]:
    """The round's objects (scene entries) and each instance's (colour, library name); those drawn
    from ``unlisted_pool`` are ``library: false`` (the pipeline's library lacks them), and the generated
    ones (``unseen_seeds``, eval/unseen.py) follow ``unseen_listed``."""
    library = worker().library
    pool, hidden = suite.object_pool, suite.unlisted_pool
    k = min(suite.unlisted_per_round, len(hidden), suite.objects_per_round)
    generated = unseen_count(suite, rng)  # 0, drawing nothing, for a suite without generated objects
    names = [pool[i] for i in rng.choice(len(pool), size=suite.objects_per_round - k - generated, replace=False)]
    names += [hidden[i] for i in rng.choice(len(hidden), size=k, replace=False)] if k else []
    objects, colour_of = [], {}
    for i, name in enumerate(names):
        listed = library.get(name)
        colours = listed.colours or ("grey",)
        pick = int(rng.integers(len(colours)))  # drawn for every object, so other objects' draws do not shift
        colour = str(colours[0 if listed.textured else pick])  # a textured one shows its first-listed colour most
        objects.append({"name": name, "instance": f"obj{i}", "colour": colour,
                        **({"library": False} if name in suite.unlisted_pool else {})})
        colour_of[f"obj{i}"] = (colour, name)
    for entry in unseen_entries(draw_unseen(suite, rng, generated), len(objects), suite.unseen_listed):
        objects.append(entry)
        colour_of[entry["instance"]] = (entry["colour"], entry["name"])
    return objects, colour_of


def _round_library(objects: list[dict[str, Any]]) -> ObjectLibrary:
    """The world's library for the round: the worker's, plus the round's generated objects."""
    seeds = [s for s in (seed_of(o["name"]) for o in objects) if s is not None]
    return worker().library_with(seeds)


def _noun(world: World, name: str) -> str:
    """What a request calls a library object: its words ("cereal box"), a generated one its noun."""
    return world.library.get(name).synonyms_en[0] if seed_of(name) is not None else _words(name)


def _turn(world: World, pipeline: Pipeline, target: str, text: str) -> tuple[dict[str, Any], EpisodeScore]:
    """One request for ``target`` (``text``): the record of the turn and its ground-truth score."""
    cam = world.camera_names[0]
    frame = world.render_rgbd(cam)
    snapshot = Snapshot.take(world, cam)
    later: list[Snapshot] = []

    def look():  # the ground truth of every later frame too: the target may be chosen in any of them
        later.append(Snapshot.take(world, cam))
        return world.render_rgbd(cam)

    # With a camera to look again with: neighbours in the way may be set aside first (app.clear_way).
    result = run_clearing(pipeline, frame, SimDriver(world), look=look, text=text)
    score = score_episode(world, result, snapshot, target, later_looks=later)
    pose = result.perception.pose if result.perception is not None else None
    seen = result.perception
    looks_like = seen.verdicts[seen.target_index].best_object if seen is not None and seen.target_index is not None else None
    turn = {"command": text, "status": result.status, "stage": result.stage, "reason": result.reason,
            "success": score.grasp_success, "executed": arm_moved(result), "grasps": grasps_executed(result),
            "right_instance": score.right_instance, "chosen": score.chosen_instance, "lifted": score.lifted_instance
            if (score.lift_height or 0.0) >= LIFT_SUCCESS_HEIGHT else None, "target": target,
            "pose_fitness": None if pose is None else round(float(pose.fitness), 4),
            "pose_shown": None if pose is None or np.isnan(pose.shown) else round(float(pose.shown), 3),
            "looks_like": looks_like, "timings": dict(result.timings),
            "actions": [a.to_dict() for a in result.actions]}
    return turn, score


def _clear_away(world: World, remaining: list[str], score: EpisodeScore | None, slot: int, record: dict[str, Any]
                ) -> tuple[int, int]:
    """Whatever was lifted clear, and whatever fell off the table (listed in ``record["fell"]``), leaves the
    scene. Returns (objects parked, objects removed by a grasp)."""
    poses = gt.object_poses(world)
    parked = removed = 0
    for n in list(remaining):
        lifted = score is not None and n == score.lifted_instance and (score.lift_height or 0.0) >= LIFT_SUCCESS_HEIGHT
        fell = not lifted and poses[n][2, 3] < world.scene.table.height - 0.05
        if lifted or fell:
            _park(world, n, slot + parked)
            parked += 1
            remaining.remove(n)
            removed += int(lifted)
            if fell:
                record.setdefault("fell", []).append(n)
    return parked, removed


def _play_round(world: World, suite: Suite, colour_of: dict[str, tuple[str, str]], rng: np.random.Generator,
                record: dict[str, Any]) -> int:
    """Ask for remaining objects until the round ends; the turns go into ``record``. Returns the
    number of objects a grasp removed."""
    pipeline = worker().pipeline(world, suite.slide_flat)
    # A pile leaves out objects that rolled out of the workspace (sim.clutter): never ask for those.
    remaining = [n for n in colour_of if n in world.instances]
    record["objects"] = len(remaining)
    failures_in_a_row, removed, slot = 0, 0, 0
    declined: set[str] = set()  # asked for since the scene last changed, and the robot did not try
    while failures_in_a_row < suite.max_consecutive_failures:
        askable = [n for n in remaining if n not in declined]
        if not askable:
            record["ended"] = "declined every remaining object" if remaining else "table clear"
            break
        target = askable[int(rng.integers(len(askable)))]
        colour, name = colour_of[target]
        generated = seed_of(name) is not None
        unlisted = name in suite.unlisted_pool or (generated and not suite.unseen_listed)
        text = describe(target, colour_of, gt.object_poses(world), seen_by_speaker(world, remaining)) if unlisted \
            else f"pick up the {colour} {_noun(world, name)}"
        if text is None:  # its colour and place do not single it out: a person would point
            declined.add(target)
            continue
        turn, score = _turn(world, pipeline, target, text)
        turn["on_table"], turn["unlisted"] = len(remaining), unlisted
        if generated:
            turn["unseen"] = True
        record["turns"].append(turn)
        if not turn["executed"]:
            declined.add(target)  # the target was not tried: ask for another object
            if any(a["kind"] in ("set_aside", "push", "slide") and a["status"] != "refused" for a in turn["actions"]):
                # Others were moved for it (app.clear_way): the arm goes home, as after a grasp, and what the
                # moves pushed off the table leaves the scene.
                world.set_arm_qpos(world.robot.home_qpos)
                world.settle(0.5)
                slot += _clear_away(world, remaining, None, slot, record)[0]
            continue
        declined.clear()  # the arm touched the scene: every object may be worth asking for again
        failures_in_a_row = 0 if score.grasp_success else failures_in_a_row + 1
        parked, lifted = _clear_away(world, remaining, score, slot, record)
        slot, removed = slot + parked, removed + lifted
        world.set_arm_qpos(world.robot.home_qpos)
        world.settle(0.5)
    else:
        record["ended"] = f"{failures_in_a_row} failed grasps in a row"
    return removed


def run_clutter_round(suite_fields: dict[str, Any], robot: str, round_index: int, seed: int) -> dict[str, Any]:
    """One GIGA round (see the module doc); never raises. Returns a flat, JSON-able record."""
    suite = Suite.model_validate(suite_fields)
    rng = np.random.default_rng(seed)
    objects, colour_of = _round_objects(suite, rng)
    record: dict[str, Any] = {"round": round_index, "seed": seed, "objects": len(objects), "turns": []}
    start = time.perf_counter()
    try:
        scene = Scene.model_validate(_scene(robot, objects, {"layout": suite.layout, "seed": seed}, suite.depth_noise,
                                            suite.lighting, seed))
        world = World.from_scene(scene, _round_library(objects), seed=seed)
    except Exception as err:  # a scene that cannot be built is a data point, not the end of the run
        record.update(error=f"{type(err).__name__}: {err}", attempts=0, successes=0, removed=0)
        return record
    try:
        removed = _play_round(world, suite, colour_of, rng, record)
        record.update(attempts=_executed(record["turns"]), requests=len(record["turns"]),
                      successes=sum(t["success"] for t in record["turns"]), removed=removed)
    except Exception as err:
        record.update(error=f"{type(err).__name__}: {err}", traceback=traceback.format_exc(limit=6))
        record.setdefault("attempts", _executed(record["turns"]))
        record.setdefault("requests", len(record["turns"]))
        record.setdefault("successes", sum(t["success"] for t in record["turns"]))
        record.setdefault("removed", 0)
    finally:
        world.close()
    record["wall_time"] = time.perf_counter() - start
    return record


def _executed(turns: Iterable[dict[str, Any]]) -> int:
    # Turns from reports written before "executed" existed counted every request as an attempt; before
    # "grasps" (re-grasps, app.clear_way), a turn made one grasp at most.
    return sum(int(t.get("grasps", bool(t.get("executed", True)))) for t in turns)


def _percent(part: float, whole: float) -> float:
    return 100.0 * part / whole if whole else float("nan")


def clutter_metrics(records: list[dict[str, Any]]) -> list[tuple[str, float]]:
    """GIGA's definitions: success over executed grasps, objects removed over objects placed (pooled)."""
    turns = [t for r in records for t in r.get("turns", [])]
    attempts = _executed(turns)
    successes = sum(bool(t.get("success")) for t in turns)
    placed = sum(r.get("objects", 0) for r in records)
    return [
        ("grasp success rate (%)", _percent(successes, attempts)),
        ("declutter rate (%)", _percent(sum(r.get("removed", 0) for r in records), placed)),
        ("request success rate (%)", _percent(successes, len(turns))),
        ("rounds", float(len(records))),
        ("grasp attempts", float(attempts)),
        ("requests", float(len(turns))),
        ("speech end -> grasp chosen, mean (s)", mean_sd(
            sum(t["timings"].get(k, 0.0) for k in TO_GRASP_STAGES) for t in turns)[0]),
        # app.clear_way: every action a successful request took (set-asides, looks, the grasp); 1 = grasped at once.
        ("actions per successful request, mean", mean_sd(
            len(t.get("actions") or [None]) for t in turns if t.get("success"))[0]),
        ("set-asides tried", float(sum(a["kind"] == "set_aside" for t in turns for a in t.get("actions", ())))),
        ("set-asides done", float(sum(a["kind"] == "set_aside" and a["status"] == "done"
                                      for t in turns for a in t.get("actions", ())))),
        # app.push_aside: an object in the way that could not be picked (a cereal box lying flat) pushed clear.
        ("pushes tried", float(sum(a["kind"] == "push" for t in turns for a in t.get("actions", ())))),
        ("pushes done", float(sum(a["kind"] == "push" and a["status"] == "done"
                                  for t in turns for a in t.get("actions", ())))),
        # app.slide_to_edge: the target, lying flat, slid over a table edge to be taken across its thickness.
        ("slides tried", float(sum(a["kind"] == "slide" for t in turns for a in t.get("actions", ())))),
        ("slides done", float(sum(a["kind"] == "slide" and a["status"] == "done"
                                  for t in turns for a in t.get("actions", ())))),
        # Objects that ended on the floor, not lifted: pushed, slid or knocked off the table.
        ("objects off the table", float(sum(len(r.get("fell", ())) for r in records))),
        *_by_heap_size(turns),
        *unlisted_metrics(turns),
        *unseen_metrics(turns),
    ]


# Heap sizes the actions per successful request are reported by (objects on the table when it was asked),
# for heaps: where some request had more than the first two bins' worth (a 5-object pile has no rows).
HEAP_BINS = ((1, 4), (5, 8), (9, 12), (13, 40))


def _by_heap_size(turns: list[dict[str, Any]]) -> list[tuple[str, float]]:
    """Actions per successful request by how many objects were on the table (rows only for heaps)."""
    sizes = [t["on_table"] for t in turns if "on_table" in t]
    if not sizes or max(sizes) <= HEAP_BINS[1][1]:
        return []
    rows = []
    for lo, hi in HEAP_BINS:
        done = [len(t.get("actions") or [None]) for t in turns if t.get("success") and lo <= t.get("on_table", 0) <= hi]
        if done:
            rows.append((f"actions per successful request, {lo}-{hi} on the table", mean_sd(done)[0]))
    return rows
