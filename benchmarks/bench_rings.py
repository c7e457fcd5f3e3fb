"""Rings and tubes lying flat (issue 21, section 3): grasps planned on the ring's mesh, seen from the
benchmark camera, and each hand's first three tried with that hand floating (``sim.grasp_trial``)
against the ring as 16 convex pieces (as a convex decomposition gives it to the simulator).
Prints, per ring and hand, the observations with a grasp and how many of the grasps tried lift it,
with the CPU;
``--baseline`` also plans as before (no level copies, no tight opening near the table), in the
same process.

    python benchmarks/bench_rings.py --seeds 5
"""

from __future__ import annotations

import argparse
import tempfile
from unittest import mock

import numpy as np

from saygrasp.core.errors import GraspError
from saygrasp.arms.registry import gripper_of
from saygrasp.eval.machine import cpu_description
from saygrasp.grasp import antipodal, collision
from saygrasp.grasp.plan import plan_grasps
from saygrasp.grasp.synthetic import object_pose, observed_points, ring_pieces, standin_ring
from saygrasp.sim.grasp_trial import GraspTrial
from saygrasp.sim.layout import Placement
from saygrasp.sim.primitive_objects import entry_from_parts
from saygrasp.sim.scene import Scene

# (major radius, tube radius) in m: bangles, rope rings, a quoit, the ring (tube 30 mm).
RINGS = [(0.035, 0.010), (0.038, 0.012), (0.040, 0.0125), (0.045, 0.015), (0.050, 0.020), (0.030, 0.008)]


def plan(mesh, gripper, seed):
    T = np.eye(4)
    T[:3, 3] = [0.5, 0.0, 0.0]
    pose = object_pose("ring", mesh, T)
    seen = observed_points(mesh, T, np.random.default_rng(seed), count=3000)
    try:
        return plan_grasps(pose, mesh, seen, 0.0, gripper, rng=np.random.default_rng(seed)).candidates
    except GraspError:
        return []


def baseline():
    """The grasp stage as it was: no level copies of tilted pairs, the tight opening only against the object."""
    no_copies = mock.patch.object(antipodal, "level_copies", lambda y, c, t: (y[:0], c[:0]))
    wide_table = mock.patch.object(collision, "_table_gap", lambda out, T, opening, tight, *a: _old_gap(T, opening, *a))
    return no_copies, wide_table


def _old_gap(T, opening, gripper, pregrasp, wrist, table_height, table_clearance):
    return collision.Envelope.of(gripper, opening, pregrasp, wrist).lowest_point(T) - table_height


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=3, help="observations (and sampler seeds) per ring")
    ap.add_argument("--baseline", action="store_true", help="also plan as before (same process)")
    args = ap.parse_args()
    print(f"CPU: {cpu_description()}; {args.seeds} seeds per ring; lifted = of each hand's first 3 grasps, in physics")
    variants = [("now", [])] + ([("before", baseline())] if args.baseline else [])
    hands = {"Panda": gripper_of("panda"), "Robotiq": gripper_of("ur5e")}
    with tempfile.TemporaryDirectory() as tmp:
        for major, tube in RINGS:
            mesh = standin_ring(major, tube)
            entry = entry_from_parts(ring_pieces(mesh), tmp, "ring", mass=0.1)
            T = np.eye(4)
            T[:3, 3] = [0.5, 0.0, 0.0]
            trials = {hand: GraspTrial(Scene(robot=None, objects=[], placement=None), [Placement("ring", entry, T)],
                                       "ring", gripper=g, build=b) for hand, (g, b) in hands.items()}
            for name, patches in variants:
                for p in patches:
                    p.start()
                try:
                    row = []
                    for hand, (gripper, _) in hands.items():
                        plans = [plan(mesh, gripper, s)[:3] for s in range(args.seeds)]
                        lifted = sum(trials[hand].trial(g.T_world_tcp, g.opening).success for c in plans for g in c)
                        row.append(f"{hand} found {sum(bool(c) for c in plans)}/{args.seeds}, "
                                   f"lifted {lifted}/{sum(len(c) for c in plans)}")
                finally:
                    for p in patches:
                        p.stop()
                print(f"ring {2000 * (major + tube):.0f} mm, tube {2000 * tube:.0f} mm [{name:6s}]: " + "; ".join(row))

if __name__ == "__main__":
    main()
