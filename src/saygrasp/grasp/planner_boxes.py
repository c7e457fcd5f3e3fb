"""The motion planner's obstacles in the grasp check: a grasp the grasp stage offers is one whose hand,
swept in from the pre-grasp, stays clear of the boxes the planner will check it against.

The planner (``robot/collision.py``) models what the camera saw as axis-aligned boxes: the seen
surfaces, the far side behind their steep parts, the support columns under them
(``robot/occupancy.py``), each grown by a pad. The grasp check's own obstacles are the seen points
alone, so a grasp could pass here and then be refused on its approach (issue 21: the fingers kept
5.5 mm from the seen points, the planner's obstacles were 2 cm columns). Here each candidate's hand
as the planner models it (the two finger boxes and the palm box), swept back by the pre-grasp
distance, is tested against those boxes, grown by the planner's approach clearance, with the
separating-axis test (15 axes per pair of boxes, all pairs at once).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.gripper import GripperGeometry
from saygrasp.grasp.envelope import Envelope


@dataclass(frozen=True)
class PlannerBoxes:
    """Axis-aligned obstacle boxes (world): centres (B, 3), half extents (B, 3), and the clearance (m)
    the planner keeps from them while the hand approaches."""

    centres: NDArray[np.float64]
    halves: NDArray[np.float64]
    clearance: float

    @classmethod
    def of(cls, boxes: list[tuple[NDArray, NDArray]], clearance: float) -> PlannerBoxes:
        if not boxes:
            return cls(np.zeros((0, 3)), np.zeros((0, 3)), clearance)
        return cls(np.array([c for c, _ in boxes], float), np.array([h for _, h in boxes], float), clearance)

    def near(self, centre: NDArray, radius: float) -> PlannerBoxes:
        """The boxes whose nearest point is within ``radius`` of ``centre``."""
        gap = np.maximum(np.abs(self.centres - centre) - self.halves, 0.0)
        keep = np.linalg.norm(gap, axis=1) <= radius
        return PlannerBoxes(self.centres[keep], self.halves[keep], self.clearance)

    def __len__(self) -> int:
        return len(self.centres)


def hand_boxes(gripper: GripperGeometry, opening: NDArray, pregrasp: float) -> tuple[NDArray, NDArray]:
    """(C, 3, 3) centres and half extents, in the TCP frame, of the two fingers at each candidate's
    opening and the palm, each swept back by the pre-grasp distance: the planner's own hand (its finger
    boxes, ``robot.scene_spec.add_planning_fingers``, and the palm box ``arms.gripper_build`` gives the
    robot). The gap between the fingers is the point check's (an obstacle there would be squeezed)."""
    env = Envelope.of(gripper, np.asarray(opening, float), pregrasp)
    C = len(opening)
    y_mid = (env.finger_y_in[:, 0] + env.finger_y_out[:, 0]) / 2
    z_f, z_p = env.finger_z, env.palm_z
    centres = np.zeros((C, 3, 3))
    centres[:, 0, 1], centres[:, 1, 1] = y_mid, -y_mid
    centres[:, :2, 2], centres[:, 2, 2] = (z_f[0] + z_f[1]) / 2, (z_p[0] + z_p[1]) / 2
    halves = np.empty((C, 3, 3))
    halves[:, :2] = [env.half_fw, gripper.finger_thickness / 2, (z_f[1] - z_f[0]) / 2]
    halves[:, 2] = [env.palm_half_xy[0], env.palm_half_xy[1], (z_p[1] - z_p[0]) / 2]
    return centres, halves


def hits_boxes(T_world_tcp: NDArray, opening: NDArray, gripper: GripperGeometry, pregrasp: float,
               boxes: PlannerBoxes) -> NDArray[np.bool_]:
    """(C,) whether each candidate's swept hand comes within ``boxes.clearance`` of any box (the
    boxes grown by it: a little more than the clearance at their corners, never less)."""
    C = len(T_world_tcp)
    if C == 0 or len(boxes) == 0:
        return np.zeros(C, dtype=bool)
    local_c, half_h = hand_boxes(gripper, opening, pregrasp)
    R = T_world_tcp[:, None, :3, :3]  # (C, 1, 3, 3): columns = the hand's axes in the world
    centre_h = np.einsum("cij,chj->chi", T_world_tcp[:, :3, :3], local_c) + T_world_tcp[:, None, :3, 3]
    R = np.broadcast_to(R, (C, 3, 3, 3)).reshape(-1, 3, 3)
    centre_h, half_h = centre_h.reshape(-1, 3), half_h.reshape(-1, 3)
    half_b = boxes.halves + boxes.clearance
    # Only the pairs whose bounding spheres meet can touch (few: a hand is near a handful of boxes).
    d_all = boxes.centres[None, :, :] - centre_h[:, None, :]  # (H, B, 3)
    reach = np.linalg.norm(half_h, axis=1)[:, None] + np.linalg.norm(half_b, axis=1)[None, :]
    h, b = np.nonzero(np.einsum("hbk,hbk->hb", d_all, d_all) <= reach * reach)
    touching = np.zeros(len(R), dtype=bool)
    if len(h):
        touching[h[_overlap(d_all[h, b], R[h], half_h[h], half_b[b])]] = True
    return touching.reshape(C, 3).any(axis=1)


def _overlap(d: NDArray, R: NDArray, half_h: NDArray, half_b: NDArray) -> NDArray[np.bool_]:
    """(P,) whether each oriented hand box (axes the columns of ``R``, half extents ``half_h``) overlaps
    the axis-aligned box ``d`` from its centre (half extents ``half_b``): no separating axis among
    the world's 3, the hand box's 3 and their 9 cross products."""
    cross = np.cross(np.eye(3)[None, :, None, :], np.swapaxes(R, 1, 2)[:, None, :, :])  # (P, 3, 3, 3)
    axes = np.concatenate([np.broadcast_to(np.eye(3), (len(R), 3, 3)), np.swapaxes(R, 1, 2),
                           cross.reshape(len(R), 9, 3)], axis=1)  # (P, 15, 3)
    norm = np.linalg.norm(axes, axis=2, keepdims=True)
    usable = norm[..., 0] > 1e-6  # a cross product of parallel axes separates nothing
    axes = axes / np.maximum(norm, 1e-12)
    r_hand = np.einsum("pak,pk->pa", np.abs(np.einsum("pak,pkj->paj", axes, R)), half_h)
    r_box = np.einsum("pak,pk->pa", np.abs(axes), half_b)
    dist = np.abs(np.einsum("pak,pk->pa", axes, d))
    return ~((dist > r_hand + r_box) & usable).any(axis=1)
