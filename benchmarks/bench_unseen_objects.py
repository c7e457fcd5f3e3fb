"""Time to generate one object of ``objects.unseen`` (no CoACD: the parts are known or hulls), per family.

    python benchmarks/bench_unseen_objects.py                 # dev seeds 0-59
    python benchmarks/bench_unseen_objects.py --seeds 0:200   # more (TEST_SEEDS are refused: kept for the final check)

Prints each object's seconds (generation, then writing its folder), faces and parts, then per family the
mean, the slowest and the shapes drawn per object (one outside the size limits is drawn again); and the time to read the written
folders into a library (what a bench worker pays per round once the cache holds them). Target: < 2 s
an object.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from collections import defaultdict
from pathlib import Path

import numpy as np

from saygrasp.eval.machine import cpu_model
from saygrasp.objects.library import ObjectLibrary
from saygrasp.objects.unseen import TEST_SEEDS, parse_seeds, unseen_object
from saygrasp.objects.unseen_cache import generator_key, write_unseen

TARGET_S = 2.0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", default="0:60", help="start:end (end excluded) or a comma list; default 0:60")
    args = parser.parse_args()
    seeds = parse_seeds(args.seeds)
    if any(s in TEST_SEEDS for s in seeds):
        parser.error("TEST_SEEDS are reserved for the final check; time dev seeds")
    print(f"CPU: {cpu_model()}; generator {generator_key()}")
    by_family: dict[str, list[float]] = defaultdict(list)
    draws: dict[str, list[int]] = defaultdict(list)
    with tempfile.TemporaryDirectory() as tmp:
        folders = []
        print(f"{'object':<13} {'family':<12} {'gen s':>6} {'write s':>7} {'faces':>6} {'parts':>5}  detail")
        for seed in seeds:
            obj = unseen_object(seed)
            start = time.perf_counter()
            folders.append(write_unseen(obj, Path(tmp)))
            write_s = time.perf_counter() - start
            by_family[obj.look.family].append(obj.seconds)
            draws[obj.look.family].append(obj.attempts)
            print(f"{obj.name:<13} {obj.look.family:<12} {obj.seconds:6.2f} {write_s:7.2f} {len(obj.built.mesh.faces):6d} "
                  f"{len(obj.built.parts):5d}  {obj.detail}")
        start = time.perf_counter()
        ObjectLibrary.from_folders(*folders, include_builtin=False)
        read_s = time.perf_counter() - start
    print(f"\n{'family':<12} {'objects':>7} {'mean s':>7} {'max s':>6} {'draws':>6}")
    every = [s for v in by_family.values() for s in v]
    draws["all"] = [d for v in draws.values() for d in v]
    for family, secs in sorted(by_family.items()) + [("all", every)]:
        print(f"{family:<12} {len(secs):7d} {np.mean(secs):7.2f} {np.max(secs):6.2f} {np.mean(draws[family]):6.2f}")
    print(f"\nreading {len(seeds)} written folders into a library: {read_s:.2f} s ({read_s / len(seeds):.3f} s each)")
    print(f"slowest {max(every):.2f} s = {max(every) / TARGET_S:.2f} x the {TARGET_S:g} s target")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
