"""The grasp ranking for objects with no model, measured with the arm: clutter-suite rounds
(``eval.clutter``, the whole pipeline and motion planning) with the pipeline's ``plan_grasps``
given ``GraspOptions(quality=Q)``. Run it once per ranking on the same rounds and compare the
"no model" rows.

    python benchmarks/bench_grasp_quality_suite.py --quality analytic --rounds 16
    python benchmarks/bench_grasp_quality_suite.py --quality learned --rounds 16
"""

from __future__ import annotations

import argparse
import functools
import time

import saygrasp.app.pipeline as pipeline
from saygrasp.eval.clutter import clutter_metrics, run_clutter_round
from saygrasp.eval.suites import load_suite
from saygrasp.grasp.options import QUALITY, GraspOptions
from saygrasp.grasp.plan import plan_grasps


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quality", choices=QUALITY, required=True)
    ap.add_argument("--suite", default="no_mesh_packed")
    ap.add_argument("--robot", default="panda")
    ap.add_argument("--rounds", type=int, default=16)
    ap.add_argument("--seed", type=int, default=7, help="round k is seeded seed + k")
    args = ap.parse_args()
    pipeline.plan_grasps = functools.partial(plan_grasps, options=GraspOptions(quality=args.quality))
    suite, _ = load_suite(args.suite)
    t0 = time.perf_counter()
    records = [run_clutter_round(suite.model_dump(), args.robot, k, args.seed + k) for k in range(args.rounds)]
    asked = [t for r in records for t in r.get("turns", []) if t.get("unlisted")]
    print(f"{args.suite}, {args.robot}, quality {args.quality}: {args.rounds} rounds (seeds {args.seed}-"
          f"{args.seed + args.rounds - 1}), {sum('error' in r for r in records)} errors, "
          f"{time.perf_counter() - t0:.0f} s; no-model requests {len(asked)}, done {sum(bool(t.get('success')) for t in asked)}")
    for key, value in clutter_metrics(records):
        print(f"  {key}: {value:.1f}" if isinstance(value, float) else f"  {key}: {value}")


if __name__ == "__main__":
    main()
