"""Robot self-filter: take the arm's own pixels out of the camera's view.

The camera sees the arm (its base at least). Left in, those points become a
"proposal" to perception and an obstacle to the planner, which then finds every
pre-grasp "in collision" with the robot itself. Like a real robot's self-filter,
this poses the robot's own kinematic model at its *measured* joint angles (what
the driver reports; no simulator state) and blanks the depth of every pixel
whose 3D point lies within ``margin`` of one of the robot's geoms.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import mujoco
import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.ndimage import binary_dilation

from saygrasp.arms.registry import add_robot
from saygrasp.core.camera import RGBDFrame
from saygrasp.core.transforms import apply
from saygrasp.robot.driver import RobotDriver


def _inside_primitive(points_local: NDArray[np.float64], gtype: int, size: NDArray[np.float64], margin: float) -> NDArray[np.bool_]:
    """Points (in the geom's frame) within ``margin`` of a primitive geom."""
    p = points_local
    if gtype == mujoco.mjtGeom.mjGEOM_SPHERE:
        return np.linalg.norm(p, axis=1) <= size[0] + margin
    if gtype == mujoco.mjtGeom.mjGEOM_CAPSULE:
        z = np.clip(p[:, 2], -size[1], size[1])
        return np.linalg.norm(p - np.stack([np.zeros_like(z), np.zeros_like(z), z], axis=1), axis=1) <= size[0] + margin
    if gtype == mujoco.mjtGeom.mjGEOM_CYLINDER:
        return (np.hypot(p[:, 0], p[:, 1]) <= size[0] + margin) & (np.abs(p[:, 2]) <= size[1] + margin)
    if gtype == mujoco.mjtGeom.mjGEOM_ELLIPSOID:
        return np.sum((p / (size + margin)) ** 2, axis=1) <= 1.0
    # Boxes, and anything else by its half extents (mesh geoms carry their box in geom_size).
    return np.all(np.abs(p) <= size + margin, axis=1)


class RobotSelfFilter:
    """The robot's own geometry, posed from joint angles, for masking camera points.

    ``robot_name`` and ``T_world_base`` describe the arm as mounted (calibration);
    ``margin`` (m) covers the difference between the model and the real links.
    """

    def __init__(self, robot_name: str, T_world_base: ArrayLike | None = None, margin: float = 0.02) -> None:
        spec = mujoco.MjSpec()
        T = np.eye(4) if T_world_base is None else np.asarray(T_world_base, dtype=float)
        self.robot = add_robot(spec, robot_name, T_world_base=T)
        self.model = spec.compile()
        self.data = mujoco.MjData(self.model)
        self.margin = margin
        m = self.model
        self._qadr = np.array([m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, j)] for j in self.robot.arm_joints])
        self._finger_adr = [m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, j)]
                            for j in self.robot.finger_joints if j]
        # Every geom of the robot that a camera could see (visual and collision alike).
        self._geoms = np.arange(m.ngeom)

    def robot_points(self, points_world: NDArray[np.float64], q_arm: ArrayLike, gripper_opening: float | None = None) -> NDArray[np.bool_]:
        """Which of the (N, 3) world points lie on (or within ``margin`` of) the robot at ``q_arm``."""
        m, d = self.model, self.data
        d.qpos[:] = 0.0
        d.qpos[self._qadr] = np.asarray(q_arm, dtype=float)
        if gripper_opening is not None:
            for adr in self._finger_adr:
                d.qpos[adr] = gripper_opening / 2.0
        mujoco.mj_kinematics(m, d)
        P_all = np.asarray(points_world, dtype=float)
        # Only points inside the box around the whole posed robot can be on it.
        reach = m.geom_rbound[self._geoms, None] + self.margin
        lo = (d.geom_xpos[self._geoms] - reach).min(axis=0)
        hi = (d.geom_xpos[self._geoms] + reach).max(axis=0)
        candidates = np.flatnonzero(np.all((P_all >= lo) & (P_all <= hi), axis=1))
        P = P_all[candidates]
        hit = np.zeros(len(P), dtype=bool)
        for g in self._geoms:
            size = m.geom_size[g]
            centre, R = d.geom_xpos[g], d.geom_xmat[g].reshape(3, 3)
            # Cheap bounding-sphere cut first: most points are far from any one link.
            radius = float(m.geom_rbound[g]) + self.margin
            near = np.einsum("ij,ij->i", P - centre, P - centre) <= radius * radius
            near &= ~hit
            if not near.any():
                continue
            local = (P[near] - centre) @ R
            idx = np.flatnonzero(near)
            hit[idx[_inside_primitive(local, int(m.geom_type[g]), size, self.margin)]] = True
        out = np.zeros(len(P_all), dtype=bool)
        out[candidates[hit]] = True
        return out

    def space_at(self, driver: RobotDriver) -> Callable[[NDArray[np.float64]], NDArray[np.bool_]]:
        """``robot_points`` at where the driver says the arm is now (read once, here)."""
        joints, opening = driver.joint_positions(), driver.gripper_opening()
        return lambda points: self.robot_points(points, joints, opening)

    def filter_frame(self, frame: RGBDFrame, q_arm: ArrayLike, gripper_opening: float | None = None,
                     stride: int = 2) -> RGBDFrame:
        """The frame with the robot's pixels set to no depth (NaN).

        Points are tested on every ``stride``-th pixel; each hit blanks its
        ``stride`` x ``stride`` block and the blocks around it (4x less work; the
        growth catches silhouette pixels whose block sample missed the robot).
        """
        depth = np.asarray(frame.depth, dtype=np.float32)
        sub = depth[::stride, ::stride]
        valid = np.isfinite(sub) & (sub > 0)
        vs, us = np.nonzero(valid)
        v, u = vs * stride, us * stride
        z = sub[vs, us].astype(float)
        K = frame.intrinsics
        pts_cam = np.stack([(u - K.cx) * z / K.fx, (v - K.cy) * z / K.fy, z], axis=1)
        on_robot = self.robot_points(apply(frame.T_world_cam, pts_cam), q_arm, gripper_opening)
        hit = np.zeros(sub.shape, dtype=bool)
        hit[vs[on_robot], us[on_robot]] = True
        # Grow by one block: silhouette pixels whose block sample fell on the background.
        hit = binary_dilation(hit, iterations=1)
        mask = np.kron(hit, np.ones((stride, stride), dtype=bool))[: depth.shape[0], : depth.shape[1]]
        filtered = depth.copy()
        filtered[mask] = np.nan
        return replace(frame, depth=filtered)
