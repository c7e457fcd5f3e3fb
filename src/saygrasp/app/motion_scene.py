"""The motion planner's scene for a turn, from one view: the table, what was seen, the posed target
(its convex parts, so a finger sweeping through the object is caught), the unseen space behind seen
surfaces, and nothing where the arm stands now."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.camera import RGBDFrame
from saygrasp.core.table_edge import TableEdge
from saygrasp.grasp.edge import edge_beside
from saygrasp.objects.library import ObjectLibrary
from saygrasp.perception.result import PerceptionResult
from saygrasp.robot.collision import PlanningScene


def observed_scene(robot_name: str, library: ObjectLibrary, perception: PerceptionResult, frame: RGBDFrame,
                   T_world_base: NDArray[np.float64], shadows: bool,
                   robot_space: Callable[[NDArray[np.float64]], NDArray[np.bool_]],
                   table_edge: TableEdge | None = None) -> PlanningScene:
    """``shadows``: what lies in the shadow of a seen surface is not known to be free (needs where the
    camera was); ``robot_space``: the self-filter's test at the arm's measured joints; ``table_edge``: the
    seen table edge the target reaches (``target_edge``), beyond which the hand may go below the top."""
    pose, table, target = perception.pose, perception.table, perception.target
    assert pose is not None and table is not None and target is not None
    return PlanningScene.from_observation(
        robot_name, table_height=table.height, scene_points_world=perception.scene_points_world,
        target_points=target.points_world, target_mesh=library.shape_of(pose), T_world_target=pose.T_world_obj,
        T_world_base=T_world_base, target_parts=library.parts_of(pose),
        camera_position=frame.T_world_cam[:3, 3] if shadows else None, robot_space=robot_space,
        table_edge=table_edge)


def target_edge(perception: PerceptionResult) -> TableEdge | None:
    """The seen table edge the posed target reaches (``grasp.edge.edge_beside``), if any."""
    pose, table = perception.pose, perception.table
    if pose is None or table is None or not table.edges:
        return None
    return edge_beside(table.edges, pose.box.center, float(np.linalg.norm(pose.box.half_extents)))
