"""The hand as the checks see it, in the TCP frame (``core/gripper.py``): both fingers at an
opening and the palm, each swept back along -z by the pre-grasp distance (the hand travels in
from there), plus the arm's wrist behind the palm for the table test.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.gripper import GripperGeometry


def _interval_gap(v: NDArray, lo: NDArray | float, hi: NDArray | float) -> NDArray:
    """How far values lie outside [lo, hi] (0 inside); lo / hi broadcast per row."""
    return np.maximum(np.maximum(lo - v, v - hi), 0.0)



@dataclass(frozen=True)
class Envelope:
    """The hand in the TCP frame, per candidate: both fingers (symmetric in y, so described on
    |y|) and the palm, each swept back along -z by the pre-grasp distance."""

    half_fw: float
    finger_y_in: NDArray  # (C, 1) inner face |y| of the fingers = opening / 2
    finger_y_out: NDArray  # (C, 1) outer face
    finger_z: tuple[float, float]
    palm_half_xy: tuple[float, float]
    palm_z: tuple[float, float]
    wrist: tuple[float, float] = (0.0, 0.0)  # (half width, length) of the arm's wrist behind the palm

    @classmethod
    def of(cls, gripper: GripperGeometry, opening: NDArray, pregrasp: float,
           wrist: tuple[float, float] = (0.0, 0.0)) -> Envelope:
        z_hi = gripper.pad_depth / 2.0
        z_lo = z_hi - gripper.finger_length
        (pc, ph) = gripper.palm_box()
        return cls(
            half_fw=gripper.finger_width / 2.0,
            finger_y_in=(opening / 2.0)[:, None],
            finger_y_out=(opening / 2.0 + gripper.finger_thickness)[:, None],
            finger_z=(z_lo - pregrasp, z_hi),
            palm_half_xy=(float(ph[0]), float(ph[1])),
            palm_z=(float(pc[2] - ph[2]) - pregrasp, float(pc[2] + ph[2])),
            wrist=wrist,
        )

    def contains(self, X: NDArray, Y: NDArray, Z: NDArray, margin: float = 0.0) -> NDArray[np.bool_]:
        """(C, N): inside a finger or the palm grown by ``margin`` (for sparse samples)."""
        aX, aY = np.abs(X), np.abs(Y)
        finger = (aX <= self.half_fw + margin) & (Z >= self.finger_z[0] - margin) & (Z <= self.finger_z[1] + margin)
        finger &= (aY >= self.finger_y_in - margin) & (aY <= self.finger_y_out + margin)
        palm = (aX <= self.palm_half_xy[0] + margin) & (aY <= self.palm_half_xy[1] + margin)
        palm &= (Z >= self.palm_z[0] - margin) & (Z <= self.palm_z[1] + margin)
        return finger | palm

    def distance(self, X: NDArray, Y: NDArray, Z: NDArray) -> NDArray:
        """(C, N): distance to the hand, where the gap between the fingers counts as hand
        (an obstacle there would be squeezed)."""
        aX, aY = np.abs(X), np.abs(Y)
        dz = _interval_gap(Z, *self.finger_z)
        d_f = np.sqrt(_interval_gap(aX, 0.0, self.half_fw) ** 2 + _interval_gap(aY, 0.0, self.finger_y_out) ** 2 + dz**2)
        dz = _interval_gap(Z, *self.palm_z)
        d_p = np.sqrt(
            _interval_gap(aX, 0.0, self.palm_half_xy[0]) ** 2 + _interval_gap(aY, 0.0, self.palm_half_xy[1]) ** 2 + dz**2
        )
        return np.minimum(d_f, d_p)

    def lowest_point(self, T: NDArray) -> NDArray:
        """(C,) lowest world z over the corners of the swept fingers and palm."""
        C = len(T)
        lowest = np.full(C, np.inf)
        boxes = [
            (np.zeros(C) + self.half_fw, self.finger_y_out[:, 0], self.finger_z),
            (np.zeros(C) + self.palm_half_xy[0], np.zeros(C) + self.palm_half_xy[1], self.palm_z),
        ]
        if self.wrist[1] > 0:
            # The wrist behind the palm: a low side grasp puts it into the table before the hand.
            back = self.palm_z[0]
            boxes.append((np.zeros(C) + self.wrist[0], np.zeros(C) + self.wrist[0], (back - self.wrist[1], back)))
        for hx, hy, (z0, z1) in boxes:
            # The lowest corner of a box: each half extent times |world z of that TCP axis|.
            centre_z = T[:, 2, 2] * (z0 + z1) / 2 + T[:, 2, 3]
            spread = np.abs(T[:, 2, 0]) * hx + np.abs(T[:, 2, 1]) * hy + np.abs(T[:, 2, 2]) * (z1 - z0) / 2
            lowest = np.minimum(lowest, centre_z - spread)
        return lowest


def surely_hits_table(T_world_tcp: NDArray, gripper: GripperGeometry, table_height: float, table_clearance: float,
                      pregrasp: float, min_opening: float, wrist: tuple[float, float] = (0.06, 0.16)) -> NDArray[np.bool_]:
    """(C,) candidates whose hand goes below the table even at the narrowest opening the checks
    could choose (``min_opening``): the same test as the last stage of ``check_candidates``, without
    the points, so families with many such candidates (pinches of a plate's rim) can drop them first."""
    opening = np.full(len(T_world_tcp), float(min_opening))
    above = Envelope.of(gripper, opening, pregrasp, wrist).lowest_point(T_world_tcp) - table_height
    return above < table_clearance

