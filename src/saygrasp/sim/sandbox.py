"""A world of only the table (and cameras) and the objects being laid out: the pile drops its
objects in it, the occluded layout renders visibility in it. Poses are read and set on the
objects' free joints."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.transforms import make_transform, matrix_to_quat_wxyz
from saygrasp.sim.build import build_spec
from saygrasp.sim.compiled import CompiledWorld
from saygrasp.sim.layout import Placement
from saygrasp.sim.scene import CameraSpec, Scene, TableSpec


def table_world(table: TableSpec, placements: list[Placement], cameras: Sequence[CameraSpec] = ()) -> CompiledWorld:
    """The table, the cameras given (else the scene default) and ``placements``; no robot, no settling."""
    kwargs = {"cameras": list(cameras)} if cameras else {}
    scene = Scene(robot=None, table=table, objects=[], placement=None, **kwargs)
    spec, _ = build_spec(scene, placements, None)
    return CompiledWorld(spec, scene, None, placements)


def free_qpos_adr(world: CompiledWorld, instance: str) -> int:
    return int(world.model.joint(f"{instance}/free").qposadr[0])


def body_pose(world: CompiledWorld, instance: str) -> NDArray[np.float64]:
    """``T_world_obj`` of an instance now."""
    bid = world.instances[instance].body_id
    return make_transform(world.data.xmat[bid].reshape(3, 3), world.data.xpos[bid])


def set_free_pose(world: CompiledWorld, instance: str, T: NDArray[np.float64]) -> None:
    """Teleport an instance (its free joint) to ``T``; call ``mj_forward`` before reading anything."""
    adr = free_qpos_adr(world, instance)
    world.data.qpos[adr : adr + 3] = T[:3, 3]
    world.data.qpos[adr + 3 : adr + 7] = matrix_to_quat_wxyz(T[:3, :3])
