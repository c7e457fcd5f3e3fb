"""IK time per solve for both robots (and the physics-check pick's wall time).

    OMP_NUM_THREADS=1 python benchmarks/robot_ik.py

Poses: top-down grasps over the table in front of the robot (what the
pipeline asks for), seeded at the home pose; and random reachable poses
seeded 0.3 rad off the generating angles. Prints the median / 95th
percentile time per solve and the success rate. The machine is shared:
numbers are noisy.
"""

from __future__ import annotations

import time

import mujoco
import numpy as np

from saygrasp.robot.ik import IKSolver
from saygrasp.arms.registry import add_robot
from saygrasp.robot.scripted_grasp import top_down_pose


def poses(robot, ik, rng, n):
    table = []
    for _ in range(n):
        p = [rng.uniform(0.35, 0.65), rng.uniform(-0.25, 0.25), rng.uniform(0.03, 0.25)]
        table.append((top_down_pose(p, rng.uniform(-np.pi / 2, np.pi / 2)), robot.home_qpos))
    rand = []
    span = robot.joint_upper - robot.joint_lower
    for q in rng.uniform(robot.joint_lower + 0.05 * span, robot.joint_upper - 0.05 * span, (n, robot.n_arm)):
        rand.append((ik.fk(q), np.clip(q + rng.normal(0, 0.3, robot.n_arm), robot.joint_lower, robot.joint_upper)))
    return {"tabletop from home": table, "random, seed 0.3 rad off": rand}


def run(name, method, n=200):
    spec = mujoco.MjSpec()
    robot = add_robot(spec, name)
    model = spec.compile()
    ik = IKSolver(model, robot)
    rng = np.random.default_rng(0)
    for label, cases in poses(robot, ik, rng, n).items():
        times, ok, pos = [], 0, []
        for T, seed in cases:
            t0 = time.perf_counter()
            res = ik.solve(T, seed, method=method)
            times.append(time.perf_counter() - t0)
            ok += res.success
            if res.success:
                pos.append(res.position_error)
        t = np.array(times) * 1e3
        print(f"{name:6s} {method:12s} {label:26s} median {np.median(t):6.2f} ms  p95 {np.percentile(t, 95):6.2f} ms  "
              f"success {ok}/{n}  max pos err {max(pos):.1e} m")


if __name__ == "__main__":
    run("panda", "mink")
    run("ur5e", "closed_form")
    run("ur5e", "mink")
