"""Could either arm take a flat object by an edge that overhangs the table?

    OMP_NUM_THREADS=1 python benchmarks/edge_grasp_reach.py [--edge-y 0.35]

Why this exists: the objects the grasp stage refuses as "lies flat" (book,
plate, cereal box on its face, bowl upside down) are wider than either
gripper's stroke in every horizontal direction and leave no room under them.
The usual way out is non-prehensile: slide the object until part of it
overhangs the table edge, then close the fingers across its thickness, one
finger above the overhang and one below it. That needs the hand outside the
table, level with the table top, its approach pointing back at the table or
along the edge.

This checks only the necessary part, inverse kinematics: the tool-centre
point just beyond a side edge of the default table (the two side edges are
the nearest edges; the far one is farther still), approach toward the table
or turned toward along the edge (yaw 30-90 deg), tilted down by 0-50 deg, fingers closing across the
object's thickness (both finger orders), 1 + 6 random IK seeds each. ``--edge-y``: a side edge at that y instead (a narrower
table: the default one is 1.2 m wide, its side edges at y = +-0.6 m). Collisions of the arm with the
table are not checked, so every count is an upper bound. Printed: for each
robot and tilt, how many of the poses at each x along the edge have an IK
solution, and the half-angle of the pads' friction cone: the overhang's faces
are horizontal, so a closing axis tilted that far from vertical cannot hold.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse  # noqa: E402

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from saygrasp.arms.panda import HAND_BUILD  # noqa: E402
from saygrasp.arms.registry import add_robot  # noqa: E402
from saygrasp.arms.ur5e import GRIPPER_BUILD  # noqa: E402
from saygrasp.robot.ik import IKSolver  # noqa: E402
from saygrasp.sim.scene import TableSpec  # noqa: E402

XS = (-0.1, 0.0, 0.1, 0.2, 0.3, 0.4, 0.5)  # along the side edge, m (the robot base is at x = 0)
TILTS_DEG = (0, 20, 35, 50)  # approach below horizontal
YAWS_DEG = (0, 30, 60, 90)  # approach turned from pointing back at the table (0) to along the edge (90)
OVERHANG = (0.02, 0.04, 0.06)  # grasp point beyond the edge, m
HEIGHTS = (0.015, 0.035)  # grasp point above the table top: a book's and a cereal box's mid-thickness
RANDOM_SEEDS = 6


def edge_pose(x: float, y_edge: float, beyond: float, z: float, tilt_deg: float, flip: bool,
              yaw_deg: float = 0.0) -> np.ndarray:
    """TCP pose (z approach, y closing) beyond the +y edge, pointing back at the table (-y) turned ``yaw_deg``
    toward +x (90: along the edge), tilted down."""
    t, a = np.deg2rad(tilt_deg), np.deg2rad(yaw_deg)
    horizontal = np.array([np.sin(a), -np.cos(a), 0.0])
    approach = np.cos(t) * horizontal + np.array([0.0, 0.0, -np.sin(t)])
    up = np.array([0.0, 0.0, 1.0])
    closing = up - (up @ approach) * approach  # across the object's thickness, perpendicular to approach
    closing /= np.linalg.norm(closing)
    if flip:
        closing = -closing
    T = np.eye(4)
    T[:3, :3] = np.column_stack([np.cross(closing, approach), closing, approach])
    T[:3, 3] = [x, y_edge + beyond, z]
    return T


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--edge-y", type=float, help="the side edge's y (m); default: the default table's")
    args = parser.parse_args()
    table = TableSpec()
    y_edge = args.edge_y if args.edge_y is not None else table.center[1] + table.size[1] / 2
    rng = np.random.default_rng(0)
    what = "a table" if args.edge_y is not None else f"default table: {table.size[0]:.2f} x {table.size[1]:.2f} m"
    print(f"{what}, side edge at y = {y_edge:.2f} m; "
          f"poses per cell: {len(OVERHANG) * len(HEIGHTS) * 2}, IK seeds per pose: {1 + RANDOM_SEEDS}")
    for name in ("panda", "ur5e"):
        spec = mujoco.MjSpec()
        robot = add_robot(spec, name)
        ik = IKSolver(spec.compile(), robot)
        seeds = [robot.home_qpos] + [rng.uniform(robot.joint_lower, robot.joint_upper) for _ in range(RANDOM_SEEDS)]
        mu = (HAND_BUILD if name == "panda" else GRIPPER_BUILD).pad_friction[0]
        print(f"\n{name} (pad friction {mu}: friction cone half-angle {np.degrees(np.arctan(mu)):.0f} deg)")
        for yaw in YAWS_DEG:
            for tilt in TILTS_DEG:
                cells = []
                for x in XS:
                    ok = 0
                    for beyond in OVERHANG:
                        for z in HEIGHTS:
                            for flip in (False, True):
                                T = edge_pose(x, y_edge, beyond, z, tilt, flip, yaw)
                                ok += any(ik.solve(T, q0).success for q0 in seeds)
                    cells.append(f"x={x:+.1f}: {ok:2d}/{len(OVERHANG) * len(HEIGHTS) * 2}")
                print(f"  yaw {yaw:2d} tilt {tilt:2d} deg  " + "  ".join(cells))


if __name__ == "__main__":
    main()
