"""Parallel-jaw gripper geometry in the tool-centre-point (TCP) frame.

TCP frame, the same for every gripper: origin between the fingertip pads (at
the middle of the pads' depth), z the approach direction (out of the palm
toward the object), y the axis the fingers close along, x = y cross z.

Grasp planning checks these boxes against observed scene points; the robot
models (``arms/``) build their MuJoCo fingers to the same numbers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray


@dataclass(frozen=True)
class GripperGeometry:
    name: str
    max_opening: float  # m, fully open finger gap
    force_limit: float  # N, grip force the actuator can apply
    finger_length: float  # m, along z, pad tip to finger root
    finger_width: float  # m, along x
    finger_thickness: float  # m, along y
    pad_depth: float  # m, along z, the contact pad length
    palm_half_extents: tuple[float, float, float]  # m, the hand body behind the fingers

    def finger_boxes(self, opening: float) -> list[tuple[NDArray[np.float64], NDArray[np.float64]]]:
        """(centre, half_extents) of both fingers in the TCP frame at a finger gap ``opening``."""
        opening = float(np.clip(opening, 0.0, self.max_opening))
        half = np.array([self.finger_width / 2, self.finger_thickness / 2, self.finger_length / 2])
        # Fingertips reach pad_depth/2 past the TCP; the finger extends back from there.
        z = self.pad_depth / 2 - self.finger_length / 2
        y = opening / 2 + self.finger_thickness / 2
        return [(np.array([0.0, y, z]), half), (np.array([0.0, -y, z]), half)]

    def palm_box(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(centre, half_extents) of the palm in the TCP frame."""
        half = np.array(self.palm_half_extents)
        z = self.pad_depth / 2 - self.finger_length - half[2]
        return np.array([0.0, 0.0, z]), half


# Franka Hand: 80 mm stroke, 70 N continuous force, 0.73 kg (Franka datasheet); the
# fingers are mounted 58.4 mm along the hand's z and reach 54 mm further, with
# 18 mm pads; the TCP is 103.4 mm from the flange (Franka's default end effector).
PANDA_HAND = GripperGeometry(
    name="panda_hand",
    max_opening=0.080,
    force_limit=70.0,
    finger_length=0.054,
    finger_width=0.020,
    finger_thickness=0.012,
    pad_depth=0.018,
    palm_half_extents=(0.025, 0.10, 0.03),
)

# Robotiq 2F-85: 85 mm stroke, 20-235 N adjustable grip force, 0.925 kg (Robotiq
# datasheet); we model the force set to 100 N. The body is ~0.1 m tall from the
# coupling to the finger roots and ~0.14 m wide along the closing axis.
ROBOTIQ_2F85 = GripperGeometry(
    name="robotiq_2f85",
    max_opening=0.085,
    force_limit=100.0,
    finger_length=0.060,
    finger_width=0.022,
    finger_thickness=0.010,
    pad_depth=0.022,
    palm_half_extents=(0.036, 0.07, 0.05),
)
