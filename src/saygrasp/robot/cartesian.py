"""Straight Cartesian moves and the arm's other configurations for one hand pose, on a planning scene.

All IK here is the robot stage's one solver (``robot/ik.py``): ``track_pose`` is
its local differential IK (mink) from a nearby seed, which keeps a straight
line or a self-motion walk on one branch; ``arm_alternatives`` lists the
Panda's self-motion or the UR5e's other closed-form branches.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial.transform import Rotation

from saygrasp.core.errors import MotionError
from saygrasp.robot.collision import PlanningScene
from saygrasp.robot.ik import IKSolver

Array = NDArray[np.float64]
Contact = tuple[str, str, float]  # (geom, geom, distance), as PlanningScene.collisions reports them


def scene_ik(scene: PlanningScene) -> IKSolver:
    """The robot stage's IK solver for the scene's model, built once and kept on the scene."""
    if scene.ik_solver is None:
        scene.ik_solver = IKSolver(scene.model, scene.robot)
    return scene.ik_solver


def track_pose(scene: PlanningScene, q_seed: ArrayLike, T_goal: Array, iterations: int = 30,
               fixed: int | None = None) -> tuple[Array, float, float]:
    """Local IK from a nearby seed: (q, position error m, rotation error rad).

    ``fixed``: index of an arm joint held at its seed value (the others solve the pose).
    """
    return scene_ik(scene).track(T_goal, q_seed, iterations=iterations, fixed=fixed)


def cartesian_path(
    scene: PlanningScene,
    q_start: Array,
    T_goal: Array,
    step: float = 0.01,
    max_joint_step: float = 0.15,
    position_tol: float = 0.002,
    rotation_tol: float = np.deg2rad(1.5),
    check: Callable[[Array], list[Contact]] | None = None,
    what: str = "straight move",
) -> Array:
    """Joint waypoints that move the TCP in a straight line (and slerped rotation) to ``T_goal``.

    Raises ``MotionError`` if a waypoint cannot be reached, the arm would jump
    (a joint moving more than ``max_joint_step`` between 1 cm steps: a
    singularity or a branch flip), or ``check(q)`` (a list of collisions)
    reports one: the search stops at the first bad waypoint.
    """
    T0 = scene.tcp_pose(q_start)
    dist = float(np.linalg.norm(T_goal[:3, 3] - T0[:3, 3]))
    n = max(2, int(np.ceil(dist / step)) + 1)
    # Rotation by the constant-rate geodesic (slerp): R(s) = R0 exp(s [w]x), w the rotation vector of R0^T R1.
    w = Rotation.from_matrix(T0[:3, :3].T @ T_goal[:3, :3]).as_rotvec()
    path = [np.asarray(q_start, float)]
    q = path[0]
    for s in np.linspace(0.0, 1.0, n)[1:]:
        T = np.eye(4)
        T[:3, :3] = T0[:3, :3] @ Rotation.from_rotvec(s * w).as_matrix()
        T[:3, 3] = (1 - s) * T0[:3, 3] + s * T_goal[:3, 3]
        q_new, pe, re = track_pose(scene, q, T)
        if pe > position_tol or re > rotation_tol:
            raise MotionError(f"the {what} cannot be followed (off by {pe * 1000:.1f} mm, "
                              f"{np.rad2deg(re):.1f} deg)", "choose a grasp closer to the robot")
        if np.max(np.abs(q_new - q)) > max_joint_step:
            raise MotionError(f"the {what} passes a singularity", "choose another grasp")
        if check is not None:
            bad = check(q_new)
            if bad:
                raise MotionError(f"{what} in collision ({bad[0][0]} with {bad[0][1]})", "choose another grasp")
        path.append(q_new)
        q = q_new
    return np.array(path)


def self_motion(scene: PlanningScene, q: Array, T_goal: Array, step: float = 0.25,
                max_turn: float = 2.5) -> list[Array]:
    """Other configurations of a redundant arm that put the TCP at ``T_goal``: its self-motion.

    The Panda has seven joints for a six-dimensional pose; its last joint
    parametrises the rest (as in Franka's analytical IK): turning it swings
    link 6, which stands 8.8 cm off the flange axis, around the hand, and
    joints 1-6 follow to keep the hand where it is. Walked outward in
    ``step`` rad increments from ``q`` in both directions (each solution seeds
    the next, so the walk stays on one branch) until a joint limit or an
    unreachable pose; returned nearest first, alternating sides.
    A six-joint arm has no self-motion: the answer is empty.
    """
    n = scene.n_joints
    if n <= 6:
        return []
    j = n - 1
    lo, hi = scene.robot.joint_lower, scene.robot.joint_upper
    sides: list[list[Array]] = []
    for sign in (1.0, -1.0):
        found, q_cur = [], np.asarray(q, float)
        for k in range(1, int(max_turn / step) + 1):
            value = q[j] + sign * k * step
            if not lo[j] <= value <= hi[j]:
                break
            seed = q_cur.copy()
            seed[j] = value
            q_new, pe, re = track_pose(scene, seed, T_goal, iterations=40, fixed=j)
            if pe > 1e-3 or re > np.deg2rad(0.5):
                break
            found.append(q_new)
            q_cur = q_new
        sides.append(found)
    out = []
    for k in range(max(len(s) for s in sides)):
        out += [s[k] for s in sides if k < len(s)]
    return out


def arm_alternatives(scene: PlanningScene, T_world_tcp: Array, q: Array) -> list[Array]:
    """Other joint solutions for the same TCP pose: the self-motion of a redundant arm, else
    the other closed-form branches of a six-joint arm (UR5e: elbow up / down, wrist flipped)."""
    if scene.n_joints > 6:
        return self_motion(scene, q, T_world_tcp)
    if scene.robot.name != "ur5e":  # only the UR5e has a closed form listing its branches
        return []
    return [np.asarray(r.q, float) for r in scene_ik(scene).solve_all(T_world_tcp, q)
            if np.max(np.abs(np.asarray(r.q) - q)) > 1e-3]
