"""The pile layout: objects dropped from above in random orientations onto the region's centre,
one after the other, each settled by physics before the next falls."""

from __future__ import annotations

import logging
from collections.abc import Sequence

import mujoco
import numpy as np
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

from saygrasp.core.transforms import make_transform, matrix_to_quat_wxyz
from saygrasp.sim.compiled import CompiledWorld
from saygrasp.sim.layout import ClutterItem, Placement, Region
from saygrasp.sim.sandbox import body_pose, free_qpos_adr, table_world
from saygrasp.sim.scene import TableSpec

log = logging.getLogger(__name__)


def pile(
    items: Sequence[ClutterItem], region: Region, rng: np.random.Generator, table: TableSpec | None = None,
    settle_s: float = 1.0, spread: float = 0.06, workspace_margin: float = 0.08,
) -> list[Placement]:
    """Drop the objects one after the other, in random orientations, onto the region's centre.

    Each object falls from just above the pile so far and is settled (up to
    ``settle_s``) before the next one drops: a heap, not a scatter. Objects
    that roll off the table, or out of the region grown by ``workspace_margin``,
    are left out (logged), as GIGA removes objects that leave its workspace.
    """
    table = table or TableSpec()
    centre = np.array([(region[0] + region[2]) / 2, (region[1] + region[3]) / 2])
    half = np.array([region[2] - region[0], region[3] - region[1]]) / 2
    spread_xy = np.minimum(half * 0.6, spread)
    floor_z = table.height - table.thickness - table.leg_height
    # Every object starts parked on the floor far from the table, then is moved in to drop.
    parked = [
        Placement(it.instance, it.entry, make_transform(np.eye(3), [-3.0, -3.0 + 0.5 * k, floor_z + 0.001]), it.rgba)
        for k, it in enumerate(items)
    ]
    world = table_world(table, parked)
    m, d = world.model, world.data
    check = int(0.1 / m.opt.timestep)
    top = table.height
    dropped: list[str] = []
    for item in items:
        R = Rotation.random(random_state=rng).as_matrix()
        r = float(np.linalg.norm(item.vertices, axis=1).max())
        xy = centre + rng.uniform(-spread_xy, spread_xy)
        adr = free_qpos_adr(world, item.instance)
        dof = int(m.joint(f"{item.instance}/free").dofadr[0])
        # The model origin is at the footprint, not the centre: lift by the full bounding radius.
        d.qpos[adr : adr + 3] = [xy[0], xy[1], top + r + 0.01]
        d.qpos[adr + 3 : adr + 7] = matrix_to_quat_wxyz(R)
        d.qvel[dof : dof + 6] = 0.0
        mujoco.mj_forward(m, d)
        dropped.append(item.instance)
        t0 = world.time
        while world.time - t0 < settle_s:
            world.step(check)
            if world.time - t0 > 0.3 and np.abs(d.qvel).max() < 0.03:
                break
        top = max(top, max(_top_z(world, n, it.vertices) for n, it in zip(dropped, items)))
    out = []
    for p in parked:
        T = body_pose(world, p.instance)
        on_table = T[2, 3] > table.height - 0.02 and bool(table.contains_xy(T[:2, 3]))
        in_workspace = bool(np.all(T[:2, 3] >= np.array(region[:2]) - workspace_margin)
                            and np.all(T[:2, 3] <= np.array(region[2:]) + workspace_margin))
        if on_table and in_workspace:
            out.append(Placement(p.instance, p.entry, T, p.rgba))
        else:
            log.info("pile: %s %s and is left out", p.instance,
                     "fell off the table" if not on_table else "rolled out of the workspace")
    world.close()
    return out


def _top_z(world: CompiledWorld, instance: str, vertices: NDArray[np.float64]) -> float:
    T = body_pose(world, instance)
    return float((vertices @ T[:3, :3].T + T[:3, 3])[:, 2].max())
