"""Whether sliding an object over a table edge can end in a grasp at all, judged before the arm moves it.

The object's model is moved to where a slide would leave it (``grasp/slide.py``): turned square to its
nearest seen edge, as the slide turns a rectangular footprint, and overhanging that edge as far as a slide
safely takes it (``safe_overhang``). The grasp planner is then asked for grasps there, as the next view
would (every family, the edge grasps across the overhang among them), with nothing else on the table and
the model's own surface as the points seen. A dome (a bowl upside down) has no grasp there at any overhang:
sliding it only moves it toward the floor. A book, a plate, a phone and a cereal box on its face pass (the
box on the Panda only by a level closing, with an exact pose). Reach is not judged here: the motion stage
does, after the slide.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import trimesh
from numpy.typing import NDArray

from saygrasp.core.errors import GraspError
from saygrasp.core.gripper import GripperGeometry
from saygrasp.core.pose import ObjectPose, OrientedBox
from saygrasp.core.table_edge import TableEdge
from saygrasp.grasp.plan import plan_grasps
from saygrasp.grasp.slide import nearest_edge, safe_overhang, squareness

SURFACE_POINTS = 1500  # samples of the moved model's surface standing in for the view after the slide
# m the virtual edge runs on past the seen stretch's ends each way: the question is whether the object can
# be taken over an edge at all, not whether the seen stretch is long enough (the slide aims beside it)
EDGE_RUN = 1.0


def grasp_after_slide(pose: ObjectPose, mesh: trimesh.Trimesh, table_height: float, gripper: GripperGeometry,
                      edges: tuple[TableEdge, ...], rng: np.random.Generator | None = None) -> GraspError | None:
    """None when some grasp fits the object slid over its nearest seen edge (see the module doc); else the
    grasp planner's refusal there. ``pose`` places the library's model-frame ``mesh``."""
    rng = rng if rng is not None else np.random.default_rng(0)
    T = slid_pose(pose.T_world_obj, np.asarray(mesh.vertices, float), edges, gripper)
    edge = nearest_edge(edges, T[:2, 3])
    long_edge = TableEdge(edge.start - EDGE_RUN * edge.along, edge.end + EDGE_RUN * edge.along, edge.outward,
                          edge.height)
    moved = _moved(pose, T)
    samples, _ = trimesh.sample.sample_surface(mesh, SURFACE_POINTS, seed=int(rng.integers(1 << 31)))
    points = samples @ T[:3, :3].T + T[:3, 3]
    try:
        plan_grasps(moved, mesh, points, table_height, gripper, rng=rng, table_edge=long_edge)
    except GraspError as err:
        return err
    return None


def slid_pose(T_world_obj: NDArray[np.float64], vertices: NDArray[np.float64], edges: tuple[TableEdge, ...],
              gripper: GripperGeometry) -> NDArray[np.float64]:
    """The model's pose once slid: turned about the vertical through its footprint's middle until a side
    faces the nearest seen edge, then moved along that edge's normal until it overhangs by ``safe_overhang``."""
    V = vertices @ T_world_obj[:3, :3].T + T_world_obj[:3, 3]
    xy = V[:, :2]
    centre = 0.5 * (xy.min(axis=0) + xy.max(axis=0))
    edge = nearest_edge(edges, centre)
    angle = squareness(xy, edge)
    c, s = np.cos(angle), np.sin(angle)
    turn = np.eye(4)
    turn[:2, :2] = [[c, -s], [s, c]]
    turn[:2, 3] = centre - turn[:2, :2] @ centre
    turned = (xy - centre) @ turn[:2, :2].T + centre
    across = float(np.ptp(turned @ edge.outward))
    shift = np.eye(4)
    shift[:2, 3] = (safe_overhang(gripper, across) - float(edge.beyond(turned).max())) * edge.outward
    return shift @ turn @ T_world_obj


def _moved(pose: ObjectPose, T: NDArray[np.float64]) -> ObjectPose:
    """``pose`` with its model moved to ``T`` (the bounding box moved with it)."""
    delta = T @ np.linalg.inv(pose.T_world_obj)
    box = OrientedBox(delta[:3, :3] @ pose.box.center + delta[:3, 3], delta[:3, :3] @ pose.box.R,
                      pose.box.half_extents)
    return replace(pose, T_world_obj=T, box=box)
