"""The analytic grasp score against the learned grasp quality, on the same scenes.

Held-out procedural objects (``eval.grasp_cases``; seeds ``default_rng([--seed, i])``, disjoint
from the training data's seed 1), each seen by the camera and posed with no model; the grasps are
planned once per ranking (``GraspOptions.quality``: analytic, learned, both) and each ranking's
first grasp is tried with the floating hand (``sim.grasp_trial``). Also: the share of cases where
any of the plan's candidates lifts (the ceiling of any ranking). Prints the success rates, per
object kind and alone / with a neighbour, and the CPU.

    python benchmarks/bench_grasp_quality.py --objects 80 --seed 1000
"""

from __future__ import annotations

import argparse
import platform
import subprocess
import tempfile
import time
from collections import defaultdict

import numpy as np

from saygrasp.core.errors import SaygraspError
from saygrasp.core.gripper import PANDA_HAND
from saygrasp.eval.grasp_cases import make_case
from saygrasp.grasp.options import QUALITY, GraspOptions
from saygrasp.grasp.plan import plan_grasps
from saygrasp.objects.entry import ObjectEntry
from saygrasp.objects.library import ObjectLibrary


def cpu_name() -> str:
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True, check=False).stdout
        for line in out.splitlines():
            if line.startswith("Model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def run_case(i: int, seed: int, folder: str, library: ObjectLibrary, ceiling: bool,
             target: ObjectEntry | None = None) -> dict | str:
    case = make_case(np.random.default_rng([seed, i]), folder, library, GraspOptions(quality="analytic"), target)
    if case.plan is None:
        return case.error
    r = case.perception
    row: dict = {"kind": case.kind, "neighbour": len(case.placements) > 1}
    for q in QUALITY:
        try:
            plan = case.plan if q == "analytic" else plan_grasps(
                r.pose, library.shape_of(r.pose), r.scene_points_world, r.table.height, PANDA_HAND,
                options=GraspOptions(quality=q))
        except SaygraspError as err:
            return f"grasp: {err}"
        g = plan.best
        row[q] = case.trial.trial(g.T_world_tcp, g.opening).success
    if ceiling:
        row["any"] = any(case.trial.trial(g.T_world_tcp, g.opening).success for g in case.plan.candidates)
    return row


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--objects", type=int, default=80)
    ap.add_argument("--seed", type=int, default=1000)
    ap.add_argument("--no-ceiling", action="store_true", help="skip trying every candidate")
    ap.add_argument("--unseen", metavar="A:B", help="generated objects (objects.unseen, these seeds) instead of "
                    "the procedural ones: shapes the model never saw")
    args = ap.parse_args()
    library = ObjectLibrary.builtin()
    targets: list[ObjectEntry | None] = [None] * args.objects
    if args.unseen:
        from saygrasp.objects.unseen import parse_seeds, unseen_folders

        seeds = parse_seeds(args.unseen)
        generated = ObjectLibrary.from_folders(*unseen_folders(seeds), include_builtin=False)
        targets = [generated.get(f"unseen_{s}") for s in seeds]
    rows, skipped = [], defaultdict(int)
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        for i, target in enumerate(targets):
            got = run_case(i, args.seed, tmp, library, not args.no_ceiling, target)
            if isinstance(got, str):
                skipped[got.split(":")[0]] += 1
            else:
                rows.append(got)
    wall = time.perf_counter() - t0
    keys = [*QUALITY] + ([] if args.no_ceiling else ["any"])
    what = f"generated objects {args.unseen}" if args.unseen else "procedural objects"
    print(f"grasp quality, {len(rows)} held-out {what} with no model (seed {args.seed}; skipped: {dict(skipped)}), "
          f"Panda hand, floating-hand trials; {wall:.0f} s on {cpu_name()}")

    def line(label: str, sel: list[dict]) -> str:
        if not sel:
            return f"{label:<22} -"
        return f"{label:<22} n={len(sel):<4}" + "".join(f" {k} {np.mean([r[k] for r in sel]):6.1%}" for k in keys)

    print(line("all", rows))
    for kind in sorted({r["kind"] for r in rows}):
        print(line(kind, [r for r in rows if r["kind"] == kind]))
    print(line("alone", [r for r in rows if not r["neighbour"]]))
    print(line("with a neighbour", [r for r in rows if r["neighbour"]]))
    a, learned = np.mean([r["analytic"] for r in rows]), np.mean([r["learned"] for r in rows])
    print(f"learned / analytic success: {learned / max(a, 1e-9):.3f}")
    for q in QUALITY[1:]:  # paired: the cases where one ranking's first grasp lifts and the other's does not
        won = sum(r[q] and not r["analytic"] for r in rows)
        lost = sum(r["analytic"] and not r[q] for r in rows)
        print(f"{q} lifts where analytic does not: {won}; analytic lifts where {q} does not: {lost}")


if __name__ == "__main__":
    main()
