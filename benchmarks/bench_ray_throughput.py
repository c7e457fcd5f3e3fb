"""Bench throughput: serial vs local processes vs a local Ray, in episodes per core-minute.

    python benchmarks/bench_ray_throughput.py                          # wsgs_table, 10 episodes, each way once
    python benchmarks/bench_ray_throughput.py --limit 12 --repeat 2    # the best of two runs of each
    python benchmarks/bench_ray_throughput.py --nodes 10 --cores-per-node 32 --episodes 100000

Each way is a fresh ``saygrasp bench`` process, timed from its start to its exit, as a user
would run it: Python imports, Ray's start, each worker's model loading and the episodes.
Episodes per core-minute = episodes / (wall minutes x cores given to the run). The steady
rate leaves out the start: each worker's first episode (which loads the object library and
models) is dropped, and the rest's episode wall times are summed per worker.

The projection for a cluster multiplies a steady per-core rate by the cluster's cores (one
episode per core, as ``--ray ADDRESS`` schedules them) and adds one start: once with the
1-worker Ray run's rate (a core to itself, as on a cluster node) and once with the 2-worker
run's (two workers sharing this machine's cores with whatever else runs on it). Also printed: the peak memory of the serial run, which each worker on a node needs.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from saygrasp.eval.machine import cpu_description

ROOT = Path(__file__).resolve().parents[1]
CLI = "from saygrasp.cli import main; raise SystemExit(main())"
# (label, extra flags, cores the run is given)
WAYS = [
    ("serial (--workers 1)", ["--workers", "1"], 1),
    ("Ray local, 1 worker (--ray --workers 1)", ["--ray", "--workers", "1"], 1),
    ("processes, 2 workers (--workers 2)", ["--workers", "2"], 2),
    ("Ray local, 2 workers (--ray --workers 2)", ["--ray", "--workers", "2"], 2),
]




def _commit() -> str:
    done = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True)
    return done.stdout.strip() or "?"


def run_once(suite: str, limit: int, flags: list[str], workers: int) -> dict:
    with tempfile.TemporaryDirectory(prefix="saygrasp-thru-") as tmp:
        cmd = [sys.executable, "-c", CLI, "bench", "--suite", suite, "--limit", str(limit), "--out", tmp, *flags]
        start = time.perf_counter()
        done = subprocess.run(cmd, capture_output=True, text=True, env={**os.environ, "TQDM_DISABLE": "1"})
        wall = time.perf_counter() - start
        if done.returncode != 0:
            raise SystemExit(f"{' '.join(cmd)} failed:\n{done.stderr[-2000:]}")
        report = json.loads((Path(tmp) / "report.json").read_text())
    for r in report["records"]:
        if r.get("worker_failed"):
            print(f"    failed: {r['id']}: {r['reason']}", file=sys.stderr)
    walls = sorted(r["wall_time"] for r in report["records"] if "wall_time" in r)
    steady = walls[:-workers] if len(walls) > workers else walls  # each worker's first (loading) episode is the slowest
    per_worker_s = sum(steady) / workers
    return {"wall": wall, "episodes": len(report["records"]), "failed": len(report.get("failed_episodes", [])),
            "steady_episodes": len(steady), "steady_s": per_worker_s,
            "rss_gb": resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1e6}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--suite", default="wsgs_table")
    ap.add_argument("--limit", type=int, default=10, help="episodes per run")
    ap.add_argument("--repeat", type=int, default=1, help="runs of each way; the fastest is kept (a shared CPU)")
    ap.add_argument("--nodes", type=int, default=10)
    ap.add_argument("--cores-per-node", type=int, default=32)
    ap.add_argument("--episodes", type=int, default=100_000)
    args = ap.parse_args(argv)
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    os.environ.setdefault("MUJOCO_GL", "egl")
    rows = []
    for label, flags, cores in WAYS:
        runs = [run_once(args.suite, args.limit, flags, cores) for _ in range(args.repeat)]
        best = min(runs, key=lambda r: r["wall"])
        best["label"], best["cores"], best["all_walls"] = label, cores, [round(r["wall"], 1) for r in runs]
        rows.append(best)
        print(f"  {label}: {best['wall']:.1f} s wall ({best['all_walls']})", file=sys.stderr, flush=True)
    serial = rows[0]
    base = serial["episodes"] / (serial["wall"] / 60)
    print(f"suite {args.suite}, {args.limit} episodes; commit {_commit()}; CPU {cpu_description()}; load average "
          f"{os.getloadavg()[0]:.1f} at the end; best of {args.repeat}")
    print("| way | cores | wall (s) | episodes / core-minute | vs serial | steady episodes / core-minute | failed |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for r in rows:
        rate = r["episodes"] / (r["wall"] / 60) / r["cores"]
        steady = r["steady_episodes"] / r["cores"] / (r["steady_s"] / 60) if r["steady_s"] else float("nan")
        r["steady_rate"] = steady
        print(f"| {r['label']} | {r['cores']} | {r['wall']:.1f} | {rate:.1f} | {rate / base:.2f}x | {steady:.1f} | {r['failed']} |")
    cores = args.nodes * args.cores_per_node
    print(f"\nprojection: {args.episodes} episodes on {args.nodes} nodes x {args.cores_per_node} cores = {cores} "
          f"Ray workers (one episode per core); each worker needs about {serial['rss_gb']:.1f} GB (the serial "
          f"run's peak memory), {args.cores_per_node * serial['rss_gb']:.0f} GB a node")
    for r in (rows[1], rows[3]):  # a core to itself (1 worker) / two workers sharing this machine's cores
        start_s = r["wall"] - r["steady_s"]  # imports, Ray's start, each worker's first (loading) episode
        hours = (args.episodes / (r["steady_rate"] * cores) * 60 + start_s) / 3600
        print(f"- at the steady rate of '{r['label']}', {r['steady_rate']:.1f} episodes / core-minute, "
              f"plus {start_s:.0f} s start: {hours:.2f} h")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
