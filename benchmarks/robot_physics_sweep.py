"""Physics-check sweep: each robot picks a cube, a can and an apple at random known positions.

    OMP_NUM_THREADS=1 python benchmarks/robot_physics_sweep.py [--n 10]

Positions x 0.35-0.65 m, y +-0.25 m in front of the base, random yaw of the
top-down grasp; success = still >= 10 cm up and between the fingers after the
1 s hold (the test's criterion). Uses the world of tests/test_robot_physics.py.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from test_robot_physics import GRASP_HEIGHT, build_world  # noqa: E402

from saygrasp.core.errors import MotionError  # noqa: E402
from saygrasp.objects.library import ObjectLibrary  # noqa: E402
from saygrasp.robot.scripted_grasp import ScriptedPick, object_in_hand  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=10)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    library = ObjectLibrary.builtin()
    rng = np.random.default_rng(args.seed)
    for robot_name in ("panda", "ur5e"):
        for obj in ("toy_block", "can", "apple"):
            ok, failures, t0 = 0, [], time.perf_counter()
            for _ in range(args.n):
                x, y, yaw = rng.uniform(0.35, 0.65), rng.uniform(-0.25, 0.25), rng.uniform(-np.pi / 2, np.pi / 2)
                model, data, robot = build_world(robot_name, library.get(obj), (x, y))
                body = model.body("target").id
                pick = ScriptedPick(model, data, robot)
                pick.set_home()
                pick.step(0.3)
                z0 = float(data.xpos[body][2])
                try:
                    log = pick.pick((x, y, GRASP_HEIGHT[obj]), body, yaw=yaw)
                except MotionError as err:
                    failures.append(f"({x:.2f}, {y:.2f}, yaw {yaw:.2f}): {err.problem}")
                    continue
                held, why = object_in_hand(model, data, robot, body)
                if held and log.object_z[-1][1] - z0 >= 0.10:
                    ok += 1
                else:
                    failures.append(f"({x:.2f}, {y:.2f}, yaw {yaw:.2f}): {why}")
            wall = (time.perf_counter() - t0) / args.n
            print(f"{robot_name:6s} {obj:10s} held {ok}/{args.n}  ({wall:.2f} s wall per 7.1 s pick)")
            for f in failures:
                print("   ", f)


if __name__ == "__main__":
    main()
