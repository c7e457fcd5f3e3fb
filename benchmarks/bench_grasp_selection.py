"""Grasp selection over the built-in library: the plain WSGS box grasp vs the full planner.

For every library object in four resting poses (upright, turned 40 deg, lying on its side two
ways), alone and with neighbours packed around it, and for both grippers (Panda hand, 2F-85):

* ``wsgs_box``: the paper's grasp (eq. 12-15 + width limit), counted feasible only when the
  collision / contact checks of the full planner also pass it;
* ``candidates``: box-derived candidate families, checked;
* ``full``: plus antipodal pairs on the posed mesh.

Poses are given (this stage in isolation), observed points are posed-mesh samples facing a
camera with 1 mm noise. Prints one line per object and pose, then a summary with the
selection-time median and 90th percentile.

With ``--pose-noise MM,DEG`` the planner gets a pose perturbed by that much (the observed
points stay true) and the best grasp is re-checked, as is (no re-centring, its own opening),
against the true pose: the share still feasible measures sensitivity to pose error.

    python benchmarks/bench_grasp_selection.py [--grippers panda,2f85] [--clutter] [--pose-noise 3,3] [--quiet]
"""

from __future__ import annotations

import argparse
import logging
import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from tqdm import tqdm  # noqa: E402

from saygrasp.core.transforms import make_transform, rot_z  # noqa: E402
from saygrasp.core.errors import GraspError  # noqa: E402
from saygrasp.grasp import plan_grasps  # noqa: E402
from saygrasp.grasp.antipodal import sample_surface  # noqa: E402
from saygrasp.grasp.collision import check_candidates  # noqa: E402
from saygrasp.grasp.synthetic import object_pose, observed_points, resting_poses  # noqa: E402
from saygrasp.objects.library import ObjectLibrary  # noqa: E402
from saygrasp.core.gripper import PANDA_HAND, ROBOTIQ_2F85  # noqa: E402

GRIPPERS = {"panda": PANDA_HAND, "2f85": ROBOTIQ_2F85}
STRATEGIES = ("wsgs_box", "candidates", "full")


def neighbours(library, target_mesh, T_target, rng, count=4):
    """Observed points of ``count`` random library objects packed around the target (1.5-3 cm gaps)."""
    names = [n for n in library.names() if n not in ("plate", "book", "cereal_box", "wide_box")]
    r_t = float(np.linalg.norm(target_mesh.bounds[1, :2] - target_mesh.bounds[0, :2]) / 2)
    pts = []
    for k in range(count):
        m = library.mesh(str(rng.choice(names)))
        r = float(np.linalg.norm(m.bounds[1, :2] - m.bounds[0, :2]) / 2)
        ang = 2 * np.pi * k / count + rng.uniform(-0.3, 0.3)
        d = r_t + r + rng.uniform(0.015, 0.03)
        c = T_target[:3, 3] + d * np.array([np.cos(ang), np.sin(ang), 0.0])
        T = make_transform(rot_z(rng.uniform(0, 2 * np.pi)), [c[0], c[1], 0.0])
        pts.append(observed_points(m, T, rng))
    return np.concatenate(pts)


def perturb(T, rng, noise_m, noise_rad):
    """T with a random translation of ``noise_m`` and rotation of ``noise_rad`` (fixed sizes, random directions)."""
    from scipy.spatial.transform import Rotation

    d = rng.normal(size=3)
    axis = rng.normal(size=3)
    dT = make_transform(Rotation.from_rotvec(axis / np.linalg.norm(axis) * noise_rad).as_matrix(),
                        d / np.linalg.norm(d) * noise_m)
    out = T.copy()
    out[:3, :3] = dT[:3, :3] @ T[:3, :3]
    out[:3, 3] = T[:3, 3] + dT[:3, 3]
    return out


def still_feasible(grasp, mesh, T_true, scene_obstacles, gripper, rng):
    """Re-check one grasp, unchanged, against the true pose."""
    p, n = sample_surface(np.asarray(mesh.vertices), np.asarray(mesh.faces), 2500, rng)
    p, n = p @ T_true[:3, :3].T + T_true[:3, 3], n @ T_true[:3, :3].T
    c = check_candidates(grasp.T_world_tcp[None], gripper, p, n, scene_obstacles, 0.0, width_margin=0.0,
                         approach_clearance=(grasp.opening - grasp.object_width) / 2, table_clearance=0.0,
                         obstacle_clearance=0.0, pregrasp=grasp.pregrasp_distance, recentre=False,
                         min_pad_points=1, wrist=(0.0, 0.0))
    return str(c.reason[0])


def run(gripper_names, clutter, quiet, pose_noise=None):
    library = ObjectLibrary.builtin()
    rng = np.random.default_rng(0)
    rows = []
    cases = [(g, n, p, c) for g in gripper_names for n in library.names() for p in ("upright", "rotated", "lying_x",
             "lying_y") for c in ((False, True) if clutter else (False,))]
    for gname, name, pose_name, cluttered in tqdm(cases, desc="grasp selection", disable=quiet):
        gripper = GRIPPERS[gname]
        mesh = library.mesh(name)
        T = resting_poses(mesh)[pose_name]
        pose = object_pose(name, mesh, T)
        scene = observed_points(mesh, T, rng)
        if cluttered:
            scene = np.concatenate([scene, neighbours(library, mesh, T, rng)])
        row = dict(gripper=gname, name=name, pose=pose_name, clutter=cluttered)
        if pose_noise is not None:
            neighbours_only = scene[len(observed_points(mesh, T, np.random.default_rng(0))):] if cluttered else np.zeros((0, 3))
            noisy = object_pose(name, mesh, perturb(T, rng, *pose_noise))
            try:
                best = plan_grasps(noisy, mesh, scene, 0.0, gripper, rng=np.random.default_rng(1)).best
                row["noise"] = still_feasible(best, mesh, T, neighbours_only, gripper, rng)
            except GraspError:
                row["noise"] = "refused"
        for strategy in STRATEGIES:
            t0, c0 = time.perf_counter(), time.process_time()
            try:
                plan = plan_grasps(pose, mesh, scene, 0.0, gripper, strategy=strategy, rng=np.random.default_rng(1))
                ok = plan.box_check == "" if strategy == "wsgs_box" else True
                n = (1 if ok else 0) if strategy == "wsgs_box" else len(plan.candidates)
                why = plan.box_check if strategy == "wsgs_box" and not ok else ""
            except GraspError as err:
                n, why = 0, err.problem.removeprefix("cannot grasp: ")
            row[strategy] = (n, time.perf_counter() - t0, why)
            row[strategy + "_cpu"] = time.process_time() - c0
        rows.append(row)
        if not quiet:
            cells = " | ".join(f"{s}: {row[s][0]:2d} {1000 * row[s][1]:5.1f} ms{' (' + row[s][2][:60] + ')' if row[s][2] else ''}"
                               for s in STRATEGIES)
            tqdm.write(f"{gname:5s} {name:15s} {pose_name:8s} {'clutter' if cluttered else 'alone  '} {cells}")
    return rows


def summary(rows):
    print("\n## summary (objects x poses with at least one feasible grasp; selection time over all cases)")
    for gname in sorted({r["gripper"] for r in rows}):
        for cl in sorted({r["clutter"] for r in rows}):
            sub = [r for r in rows if r["gripper"] == gname and r["clutter"] == cl]
            cells = []
            for s in STRATEGIES:
                ok = sum(r[s][0] > 0 for r in sub)
                t = np.array([r[s][1] for r in sub]) * 1000
                c = np.array([r[s + "_cpu"] for r in sub]) * 1000
                cells.append(f"{s} {ok}/{len(sub)} feasible, wall median {np.median(t):.1f} ms p90 "
                             f"{np.percentile(t, 90):.1f} ms (CPU median {np.median(c):.1f} ms)")
            print(f"{gname:5s} {'clutter' if cl else 'alone  '}: " + "; ".join(cells))
    if "noise" in rows[0]:
        planned = [r for r in rows if r["noise"] != "refused"]
        ok = sum(r["noise"] == "" for r in planned)
        why = {}
        for r in planned:
            if r["noise"]:
                why[r["noise"]] = why.get(r["noise"], 0) + 1
        print(f"pose noise: best grasp from the noisy pose still feasible on the true pose in {ok}/{len(planned)} "
              f"planned cases ({', '.join(f'{k} {v}' for k, v in sorted(why.items(), key=lambda kv: -kv[1]))})")
    fails = sorted({(r["name"], r["pose"]) for r in rows if r["full"][0] == 0})
    print("full planner finds nothing for: " + ", ".join(f"{n}/{p}" for n, p in fails))
    box_only = sorted({r["name"] for r in rows if r["full"][0] > 0 and r["wsgs_box"][0] == 0})
    print("the box grasp alone fails but the full planner succeeds on (some pose of): " + ", ".join(box_only))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--grippers", default="panda,2f85")
    ap.add_argument("--clutter", action="store_true", help="also run each case with packed neighbours")
    ap.add_argument("--quiet", action="store_true")
    ap.add_argument("--pose-noise", default=None, help="MM,DEG: plan from a pose off by this much")
    args = ap.parse_args()
    logging.basicConfig(level=logging.WARNING)
    noise = None
    if args.pose_noise:
        mm, deg = (float(v) for v in args.pose_noise.split(","))
        noise = (mm / 1000.0, np.deg2rad(deg))
    rows = run(args.grippers.split(","), args.clutter, args.quiet, noise)
    summary(rows)


if __name__ == "__main__":
    main()
