"""``add_robot``: the one entry point that builds an arm by name (above ``panda.py`` and ``ur5e.py``,
which import the shared building blocks, never this module)."""

from __future__ import annotations

from collections.abc import Callable

import mujoco
import numpy as np
from numpy.typing import ArrayLike, NDArray

from saygrasp.arms import panda, ur5e
from saygrasp.arms.gripper_build import GripperBuild
from saygrasp.arms.models import RobotModel
from saygrasp.arms.panda import build_panda
from saygrasp.arms.ur5e import build_ur5e
from saygrasp.core.errors import MotionError
from saygrasp.core.gripper import PANDA_HAND, ROBOTIQ_2F85, GripperGeometry

_BUILDERS: dict[str, Callable[[mujoco.MjSpec, NDArray[np.float64], str], RobotModel]] = {
    "panda": build_panda,
    "ur5e": build_ur5e,
}
ROBOT_NAMES: tuple[str, ...] = tuple(_BUILDERS)
_GRIPPERS: dict[str, tuple[GripperGeometry, GripperBuild]] = {
    "panda": (PANDA_HAND, panda.HAND_BUILD),
    "ur5e": (ROBOTIQ_2F85, ur5e.GRIPPER_BUILD),
}


def gripper_of(name: str) -> tuple[GripperGeometry, GripperBuild]:
    """The robot ``name``'s gripper: its geometry and how the simulator builds it (for a floating hand)."""
    if name not in _GRIPPERS:
        raise MotionError(f"unknown robot {name!r}", f"use one of {', '.join(ROBOT_NAMES)}")
    return _GRIPPERS[name]


def add_robot(
    spec: mujoco.MjSpec,
    name: str,
    T_world_base: ArrayLike = np.eye(4),
    prefix: str = "robot/",
) -> RobotModel:
    """Add the robot ``name`` ("panda" or "ur5e") to ``spec`` with its base at ``T_world_base``.

    Returns the ``RobotModel``: the names, limits and gripper numbers other
    stages need, without the simulator. Sets ``spec.compiler.degree = False``
    (all angles here are radians). Raises ``MotionError`` for an unknown robot
    name (API misuse).
    """
    T = np.asarray(T_world_base, dtype=float)
    if T.shape != (4, 4):
        raise MotionError(f"T_world_base has shape {T.shape}", "pass a 4x4 homogeneous transform")
    spec.compiler.degree = False
    if name not in _BUILDERS:
        raise MotionError(f"unknown robot {name!r}", f"use one of {', '.join(ROBOT_NAMES)}")
    return _BUILDERS[name](spec, T, prefix)
