"""Fit the session's confirmation margin (app/confirm.py, ``CONFIRM_MARGIN``) on dev scenes; check it on held-out.

    .venv/bin/python benchmarks/confirm_margin_fit.py --split dev --out out/confirm_dev.jsonl [--limit N]
    .venv/bin/python benchmarks/confirm_margin_fit.py --split heldout --out out/confirm_heldout.jsonl
    .venv/bin/python benchmarks/confirm_margin_fit.py --report out/confirm_dev.jsonl out/confirm_heldout.jsonl \
        [--write src/saygrasp/app/confirm_margin.json]

``--report`` takes comma-joined files per split, for a split collected in parts: the committed
confirm_margin.json came from ``--sources table clutter`` and ``--sources look-alikes`` runs per split
(out/confirm_<split>.jsonl, out/confirm_<split>_look.jsonl), two splits at a time, about 10 minutes each.

One JSON line per typed command, run as a dry run (``PipelineConfig(execute=False)``: it stops once
a plan exists, nothing moves) and scored against the simulator's ground truth as the bench does
(``eval.episode.score_episode``: right object = the chosen mask overlaps the meant instance most,
IoU >= 0.5). ``margin`` = perception's target score minus its runner-up's (null: no runner-up).

- dev: the wsgs_table suite (seed 7, its 40 episodes) and clutter_packed / clutter_pile rounds made
  with seed 101 (every object on the round's first table asked for, the scene left as it is);
- heldout: seed2_table's 20 text scenes (seed 11) and the built-in clutter_packed / clutter_pile rounds
  (seed 3): scenes the dev split never had.

Every command is run twice: as the suite says it ("pick up the red mug") and without the colour. The
``look-alikes`` source draws the clutter rounds from ``LOOK_ALIKES`` instead of the suite's pool
(``--sources`` picks sources; the dev and held-out seeds stay apart as above).

``--report`` fits on the first file by the rule below (stated before the held-out file was read) and
prints the chosen margin's numbers on the others.

Rule: among planned decisions (the ones the session would act on), m = the smallest grid value >= the
default 0.08 that catches (margin < m) every dev wrong decision with a runner-up; if that asks for a
yes on more than 10 % of the dev correct decisions, m = the largest grid value that stays within 10 %.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np

GRID = [round(0.04 + 0.02 * k, 2) for k in range(14)]  # 0.04 .. 0.30
ROOT = Path(__file__).resolve().parents[1]
DEFAULT = 0.08
COST_CAP = 0.10
ASK_BACK = 0.04  # perception/options.py ambiguity_margin: below it perception asks "which one?"
DEV_CLUTTER_SEED = 101
# Each command as the suites say it ("pick up the red mug") and without its colour ("pick up the mug"),
# as people say it to a session: the bare name is where a second candidate stays in the running.
PHRASINGS = ("coloured", "bare")
# The suites' tables hold objects that rarely compete (a second candidate within 0.2 is rare there), so
# clutter rounds are also drawn from objects that look alike in shape or colour: where near ties happen.
LOOK_ALIKES = ("cup", "mug", "can", "soda_bottle", "bottle", "orange", "lemon", "ball", "apple", "marker", "remote", "phone")


def _phrase(text: str, colour: str | None, phrasing: str) -> str:
    return text.replace(f"the {colour} ", "the ", 1) if phrasing == "bare" and colour else text


class DryRuns:
    """One dry-run pipeline per robot (models load once)."""

    def __init__(self) -> None:
        from saygrasp.objects.library import ObjectLibrary

        self.library = ObjectLibrary.builtin()
        self.pipes: dict[str, Any] = {}

    def pipeline(self, world):
        from saygrasp.app.config import PipelineConfig
        from saygrasp.app.pipeline import Pipeline

        name = world.robot.name
        if name not in self.pipes:
            self.pipes[name] = Pipeline(self.library, world.robot, PipelineConfig(execute=False),
                                        T_world_base=world.scene.robot.T_world_base)
        pipe = self.pipes[name]
        pipe.robot, pipe.T_world_base = world.robot, world.scene.robot.T_world_base
        return pipe


def _row(source: str, command: str, result, score, wall: float) -> dict[str, Any]:
    p = result.perception
    chosen = p is not None and p.target is not None
    margin = None
    if chosen and p.runner_up_index is not None:
        margin = round(float(p.target_score - p.runner_up_score), 4)
    return {"source": source, "command": command, "status": result.status, "stage": result.stage,
            "chosen": chosen, "planned": result.status == "planned", "right": score.right_instance,
            "chosen_instance": score.chosen_instance, "expected": score.expected_instance,
            "target_score": None if not chosen else round(float(p.target_score), 4), "margin": margin,
            "wall_s": round(wall, 2)}


def spec_rows(suite_name: str, runs: DryRuns, seed: int | None) -> Iterator[dict[str, Any]]:
    """wsgs_table / seed2_table episodes (text only), as eval.bench.run_spec builds their command."""
    from saygrasp.app.sim_run import Overrides, run_episode
    from saygrasp.eval.episode import GroundTruthJudge
    from saygrasp.eval.suites import (
        _words,
        load_suite,
        seed2_episodes,
        wsgs_table_episodes,
    )

    suite, _ = load_suite(suite_name)
    if seed is not None:
        suite = suite.model_copy(update={"seed": seed})
    robot = suite.robot
    specs = wsgs_table_episodes(suite, robot) if suite.protocol == "wsgs_table" else seed2_episodes(suite, robot)
    for spec in specs:
        if spec.tags.get("input") == "speech":
            continue
        colour = spec.scene["objects"][0].get("colour")  # the target's (eval.suites puts it first)
        for phrasing in PHRASINGS:
            said = {"text": spec.command}

            def prepare(world, spec=spec, said=said, phrasing=phrasing, colour=colour):
                if spec.occluder_command is not None and world.layout is not None:
                    said["text"] = spec.occluder_command.format(occluder=_words(world.instances[world.layout.occluder].entry.name))
                said["text"] = _phrase(said["text"] or "", colour, phrasing)
                return Overrides(say=said["text"])

            judge = GroundTruthJudge(spec.expected)
            start = time.perf_counter()
            result = run_episode(spec.scene, out_dir=None, library=runs.library, record_frames=False, prepare=prepare,
                                 pipeline_factory=runs.pipeline, judge=judge)
            yield _row(f"{suite_name}:{spec.id}:{phrasing}", said["text"], result, judge.score, time.perf_counter() - start)


def clutter_rows(suite_name: str, runs: DryRuns, seed: int | None, rounds: int, pool: tuple[str, ...] = ()
                 ) -> Iterator[dict[str, Any]]:
    """Each round's first table (as eval.clutter builds it), every object on it asked for in turn;
    ``pool``: the round's objects drawn from these instead of the suite's pool."""
    from saygrasp.eval.clutter import _round_objects
    from saygrasp.eval.episode import Snapshot, score_episode
    from saygrasp.eval.suites import _scene, _words, load_suite
    from saygrasp.robot.drivers.sim import SimDriver
    from saygrasp.sim.scene import Scene
    from saygrasp.sim.world import World

    suite, _ = load_suite(suite_name)
    if pool:
        suite = suite.model_copy(update={"object_pool": list(pool)})
    tag = f"{suite_name}{'+look-alikes' if pool else ''}"
    rng = np.random.default_rng(suite.seed if seed is None else seed)
    round_seeds = [int(rng.integers(1 << 30)) for _ in range(rounds)]  # as eval.bench._jobs
    for i, s in enumerate(round_seeds):
        objects, colour_of = _round_objects(suite, np.random.default_rng(s))
        scene = Scene.model_validate(_scene(suite.robot, objects, {"layout": suite.layout, "seed": s}, suite.depth_noise))
        world = World.from_scene(scene, runs.library, seed=s)
        try:
            cam = world.camera_names[0]
            frame, snapshot = world.render_rgbd(cam), Snapshot.take(world, cam)
            pipe = runs.pipeline(world)
            for target in [n for n in colour_of if n in world.instances]:
                colour, name = colour_of[target]
                for phrasing in PHRASINGS:
                    text = _phrase(f"pick up the {colour} {_words(name)}", colour, phrasing)
                    start = time.perf_counter()
                    result = pipe.run(frame, SimDriver(world), text=text)
                    yield _row(f"{tag}:round{i}:{target}:{phrasing}", text, result,
                               score_episode(world, result, snapshot, target), time.perf_counter() - start)
        finally:
            world.close()


def collect(args) -> None:
    runs = DryRuns()
    seed = DEV_CLUTTER_SEED if args.split == "dev" else None
    sources = {
        "table": lambda: spec_rows("wsgs_table" if args.split == "dev" else "seed2_table", runs, None),
        "clutter": lambda: (row for name in ("clutter_packed", "clutter_pile")
                            for row in clutter_rows(name, runs, seed, args.rounds)),
        "look-alikes": lambda: (row for name in ("clutter_packed", "clutter_pile")
                                for row in clutter_rows(name, runs, seed, args.rounds, LOOK_ALIKES)),
    }
    sources = [sources[name] for name in args.sources]
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    with out.open("w", encoding="utf-8") as fh:
        for source in sources:
            for k, row in enumerate(source()):
                if args.limit and k >= args.limit:
                    break
                fh.write(json.dumps(row) + "\n")
                fh.flush()
                print(row["source"], row["status"], row["stage"], row["right"], row["margin"], row["wall_s"], flush=True)


def rates(rows: list[dict[str, Any]], m: float) -> tuple[float, int, int, int, int]:
    """(cost, confirmed correct, correct, caught wrong, wrong) among planned decisions at margin m."""
    planned = [r for r in rows if r["planned"]]
    right = [r for r in planned if r["right"]]
    wrong = [r for r in planned if not r["right"]]
    asks = lambda r: r["margin"] is not None and r["margin"] < m
    cost_n, caught = sum(map(asks, right)), sum(map(asks, wrong))
    return (cost_n / len(right) if right else 0.0), cost_n, len(right), caught, len(wrong)


RULE = ("among planned dry-run decisions: the smallest grid value (0.04..0.30, step 0.02) >= the default 0.08 "
        "that confirms every dev wrong-object decision with a runner-up (margin < m); if that confirms more than "
        "10 % of the dev correct decisions, the largest grid value that confirms at most 10 %")


def fit(rows: list[dict[str, Any]]) -> float:
    wrong = [r["margin"] for r in rows if r["planned"] and not r["right"] and r["margin"] is not None]
    need = max(wrong, default=-math.inf)
    m = next((g for g in GRID if g >= DEFAULT and g > need), GRID[-1])
    if rates(rows, m)[0] > COST_CAP:
        m = max((g for g in GRID if rates(rows, g)[0] <= COST_CAP), default=GRID[0])
    return m


def _table(rows: list[dict[str, Any]], margins: list[float]) -> None:
    print("| m | correct confirmed (cost) | wrong caught |\n| --- | --- | --- |")
    for m in margins:
        cost, c, n, caught, w = rates(rows, m)
        print(f"| {m:.2f} | {c}/{n} ({100 * cost:.1f} %) | {caught}/{w} |")


def _summary(name: str, rows: list[dict[str, Any]]) -> None:
    planned = [r for r in rows if r["planned"]]
    wrong = [r for r in planned if not r["right"]]
    asked = [r for r in rows if r["status"] == "ambiguous"]  # perception asked "which one?"
    print(f"{name}: {len(rows)} commands, {len(asked)} asked back ({sum(not r['right'] for r in asked)} of them "
          f"leaning to the wrong object, margins {sorted(r['margin'] for r in asked if r['margin'] is not None)}), "
          f"{len(planned)} planned "
          f"({len(wrong)} on the wrong object; {sum(r['margin'] is None for r in wrong)} of them with no runner-up); "
          f"wrong margins {sorted(r['margin'] for r in wrong if r['margin'] is not None)}, "
          f"their target scores {sorted(r['target_score'] for r in wrong)}; smallest correct margins "
          f"{sorted(r['margin'] for r in planned if r['right'] and r['margin'] is not None)[:5]}, lowest correct "
          f"target scores {sorted(r['target_score'] for r in planned if r['right'])[:5]}")


def _numbers(rows: list[dict[str, Any]], m: float) -> dict[str, Any]:
    cost, c, n, caught, w = rates(rows, m)
    return {"commands": len(rows), "asked_back": sum(r["status"] == "ambiguous" for r in rows),
            "planned": sum(r["planned"] for r in rows), "correct_confirmed": c, "correct": n,
            "confirmation_cost": round(cost, 4), "wrong_caught": caught, "wrong": w,
            "wrong_without_runner_up": sum(r["planned"] and not r["right"] and r["margin"] is None for r in rows)}


def report(paths: list[str], write: str | None = None) -> None:
    def load(spec: str) -> list[dict[str, Any]]:  # "a.jsonl,b.jsonl": one split's files together
        return [json.loads(x) for f in spec.split(",") for x in Path(f).read_text(encoding="utf-8").splitlines() if x]

    dev = load(paths[0])
    _summary(paths[0], dev)
    _table(dev, GRID)
    m = fit(dev)
    print(f"rule -> m = {m:.2f}")
    record: dict[str, Any] = {"value": m, "rule": RULE, "dev": {"files": paths[0], **_numbers(dev, m)}}
    for p in paths[1:]:
        held = load(p)
        _summary(p, held)
        _table(held, sorted({DEFAULT, m}))
        record["heldout"] = {"files": p, **_numbers(held, m)}
    if write:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, cwd=ROOT, check=False).stdout.strip()
        record.update(command="python benchmarks/confirm_margin_fit.py --report " + " ".join(paths), commit=commit,
                      cpu="AMD EPYC, 2 cores (shared)")
        Path(write).write_text(json.dumps(record, indent=2) + "\n", encoding="utf-8")
        print(f"wrote {write}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--split", choices=("dev", "heldout"), default="dev")
    ap.add_argument("--out", default="out/confirm_dev.jsonl")
    ap.add_argument("--rounds", type=int, default=10, help="clutter rounds per suite")
    ap.add_argument("--limit", type=int, default=None, help="commands per source (timing check)")
    ap.add_argument("--write", metavar="JSON", help="with --report: the fitted value and its numbers (src/saygrasp/app/confirm_margin.json)")
    ap.add_argument("--sources", nargs="+", choices=("table", "clutter", "look-alikes"),
                    default=["table", "clutter", "look-alikes"])
    ap.add_argument("--report", nargs="+", metavar="JSONL", help="fit on the first (a,b: files joined), check on the others")
    args = ap.parse_args()
    if args.report:
        report(args.report, args.write)
    else:
        collect(args)


if __name__ == "__main__":
    main()
