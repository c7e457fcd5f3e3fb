"""World benchmarks: render times at 640x480, RGB-D frame time, 10-object scene build, physics steps/s.

    python benchmarks/bench_world.py [--robot panda|ur5e|none] [--repeats 20]

Targets (issue 2): a 640x480 RGB-D frame in < 150 ms, a 10-object scene built in < 2 s.
The RGB-D frame is read from one draw call; the baseline two-pass frame
(RGB render + depth render) is timed in the same process for the ratio.
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from saygrasp.sim import ground_truth  # noqa: E402  (benchmarks may use ground truth)
from saygrasp.sim.scene_file import parse_scene  # noqa: E402
from saygrasp.sim.world import World  # noqa: E402


def _times(fn, repeats: int) -> np.ndarray:
    fn()  # warm-up: the first call creates the GL context and uploads meshes
    out = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t)
    return np.array(out)


def _fmt(t: np.ndarray) -> str:
    return f"median {1000 * np.median(t):6.1f} ms  p90 {1000 * np.percentile(t, 90):6.1f} ms"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robot", default="panda", choices=["panda", "ur5e", "none"])
    ap.add_argument("--repeats", type=int, default=20)
    ap.add_argument("--objects", type=int, default=10)
    args = ap.parse_args()

    t = time.perf_counter()
    from saygrasp.objects.library import ObjectLibrary

    library = ObjectLibrary.builtin()
    t_lib = time.perf_counter() - t
    robot = "null" if args.robot == "none" else f"{{name: {args.robot}}}"
    scene = parse_scene(f"robot: {robot}\nplacement: {{layout: packed, seed: 0, count: {args.objects}}}\n")

    builds = []
    for seed in range(3):
        t = time.perf_counter()
        world = World.from_scene(scene, library, seed=seed)
        builds.append(time.perf_counter() - t)
        if seed < 2:
            world.close()
    builds_a = np.array(builds)

    rgb = _times(lambda: world.render_rgb(), args.repeats)
    depth = _times(lambda: world.render_depth(), args.repeats)
    seg = _times(lambda: ground_truth.segmentation(world), args.repeats)
    rgbd = _times(lambda: world.render_rgbd(), args.repeats)
    two_pass = _times(lambda: (world.render_rgb(), world.render_depth()), args.repeats)

    n = 2000
    t = time.perf_counter()
    world.step(n)
    steps_s = n / (time.perf_counter() - t)
    sim_rt = steps_s * world.model.opt.timestep

    print(f"machine: {os.cpu_count()} cpus, MUJOCO_GL={os.environ.get('MUJOCO_GL')}, robot={args.robot}, {len(world.instances)} objects")
    print(f"library load (27 built-ins):        {t_lib:6.2f} s")
    print(f"scene build ({args.objects} objects, incl. 0.5 s settle): median {np.median(builds_a):.2f} s  (max {builds_a.max():.2f} s; target < 2 s)")
    print(f"RGB 640x480:                         {_fmt(rgb)}")
    print(f"depth 640x480:                       {_fmt(depth)}")
    print(f"segmentation 640x480:                {_fmt(seg)}")
    print(f"RGB-D frame (one pass):              {_fmt(rgbd)}  (target < 150 ms)")
    print(f"RGB-D frame (two passes, baseline):  {_fmt(two_pass)}  ratio one/two = {np.median(rgbd) / np.median(two_pass):.2f}")
    print(f"physics: {steps_s:,.0f} steps/s ({sim_rt:.1f}x real time at dt = {world.model.opt.timestep} s)")
    world.close()


if __name__ == "__main__":
    main()
