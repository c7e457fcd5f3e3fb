"""The pose and shape of an object the library has no model of, from its observed points alone.

The camera sees the front of a thing; the grasp and motion stages need all of it. The shape is
completed the way a person would guess it: mirrored front to back about its silhouette's rim (the
outermost points seen left and right lie where the object is widest across the view, so the back
is as deep behind that line as the front is in front of it; an elongated thing is mirrored across
its own long axis, its ends being the rim), and extended straight down to what it stands on. The model is the convex hull of that, a closed solid that errs on the side of more
object so the planner keeps its distance from the hidden side; or, where that hull would hold far
more than the space under the seen surface (a spoon), a few convex pieces, split by where they
lie on the table.

The model frame follows the library's convention: z along the table normal, x along the longer
side of the footprint, the origin at the footprint's centre on the surface it stands on.
"""

from __future__ import annotations

import numpy as np
import trimesh
from numpy.typing import NDArray
from scipy.cluster.vq import kmeans2

from saygrasp.core.pose import ObjectPose
from saygrasp.perception.bbox import min_area_rect, model_box, posed_box
from saygrasp.perception.grounding import UNKNOWN
from saygrasp.perception.pose import PoseEstimate
from saygrasp.perception.result import Proposal, TablePlane

RIM_SHARE = 0.03  # the outermost 3 % of the extent across the view, on each side, are the rim
CELL = 0.005  # m: the grid the space under the points is measured on
HULL_SLACK = 0.3  # a hull this much bigger than the space under the points is split into pieces
MAX_PIECES = 4
ON_TABLE = 0.03  # lowest seen point within 3 cm of the table: the object stands on it
ELONGATED = 1.5  # footprint long / short side above this: mirrored across its long axis


def complete_points(points: NDArray[np.float64], normal: NDArray[np.float64], offset: float) -> NDArray[np.float64]:
    """The seen points plus the mirror image of those in front of the vertical plane
    ``p @ normal == offset`` behind it (world frame; ``normal`` horizontal, pointing away from the camera)."""
    d = np.asarray(normal, dtype=float)
    s = points @ d
    front = s < offset
    return np.vstack([points, points[front] + np.outer(2.0 * (offset - s[front]), d)])


def mirror_plane(points: NDArray[np.float64], up: NDArray[np.float64], view: NDArray[np.float64]) -> tuple[NDArray[np.float64], float]:
    """Where the hidden back is mirrored from: a vertical plane (its normal, pointing away from the
    camera, and offset).

    An elongated footprint (long / short side above ``ELONGATED``) is mirrored about its own long
    axis, the centre line of its smallest rectangle: a banana lying at an angle to the view. Else the
    plane faces the camera and passes through the rim, the points outermost across the view (a can's
    axis, a ball's middle): the outermost ``RIM_SHARE`` on each side, whose depths' median it takes.
    """
    view = view - (view @ up) * up
    view = view / max(np.linalg.norm(view), 1e-9)
    x0 = np.cross([0.0, 1.0, 0.0], up) if abs(up[0]) < 0.9 else np.cross([1.0, 0.0, 0.0], up)
    x0 /= np.linalg.norm(x0)
    y0 = np.cross(up, x0)
    centre, half, ang = min_area_rect(np.column_stack([points @ x0, points @ y0]))
    if max(half) >= ELONGATED * max(min(half), 1e-6):
        if half[0] > half[1]:
            ang += np.pi / 2  # across the long side
        d = np.cos(ang) * x0 + np.sin(ang) * y0
        d = d if d @ view >= 0 else -d
        return d, float((centre[0] * x0 + centre[1] * y0) @ d)
    u = np.cross(up, view)  # across the view
    s, lat = points @ view, points @ u
    lo, hi = np.percentile(lat, [0.5, 99.5])
    width = max(hi - lo, 1e-6)
    rim = (lat <= lo + RIM_SHARE * width) | (lat >= hi - RIM_SHARE * width)
    return view, float(np.median(s[rim])) if rim.any() else float(np.max(s))


def column_volume(local: NDArray[np.float64]) -> float:
    """The volume under the points' top surface (model frame, z up from 0), on a ``CELL`` grid."""
    ij = np.floor(local[:, :2] / CELL).astype(np.int64)
    ij -= ij.min(axis=0)
    key = ij[:, 0] * (ij[:, 1].max() + 1) + ij[:, 1]
    top = np.zeros(int(key.max()) + 1)
    np.maximum.at(top, key, local[:, 2])
    return float(top.sum() * CELL**2)


def n_pieces(local: NDArray[np.float64]) -> int:
    """How many convex pieces the shape needs: one while its hull holds at most ``HULL_SLACK`` more
    than the space under its points (a can, a box), more for a spoon whose hull spans the gap
    between its bowl and the end of its handle; at most ``MAX_PIECES``."""
    under = column_volume(local)
    for k in range(1, MAX_PIECES + 1):
        if convex_pieces(local, k).volume <= (1.0 + HULL_SLACK) * under:
            return k
    return MAX_PIECES


def convex_pieces(local: NDArray[np.float64], k: int) -> trimesh.Trimesh:
    """The points split into ``k`` pieces by their place on the table (k-means, seeded: the same
    view gives the same shape), each piece's convex hull, as one mesh (one body per piece)."""
    if k <= 1 or len(local) < 4 * k:
        return trimesh.convex.convex_hull(local)
    _, label = kmeans2(local[:, :2], k, seed=np.random.default_rng(0), minit="++")
    hulls = [trimesh.convex.convex_hull(local[label == j]) for j in range(k) if (label == j).sum() >= 4]
    return trimesh.util.concatenate(hulls)


def observed_pose(proposal: Proposal, table: TablePlane, camera_world: NDArray[np.float64]) -> PoseEstimate:
    """The pose (name ``perception.grounding.UNKNOWN``) and completed shape of one proposal."""
    pts = np.asarray(proposal.points_world, dtype=float)
    n = np.asarray(table.normal, dtype=float)
    h = table.signed_height(pts)
    full = complete_points(pts, *mirror_plane(pts, n, proposal.centroid_world - camera_world))
    h_full = table.signed_height(full)
    # Standing on the table: down to it (its lowest part is hidden from the camera); resting on
    # something else (a pile): down to its lowest seen point.
    base = 0.0 if np.percentile(h, 2) < ON_TABLE else float(np.percentile(h, 2))
    dropped = full - np.outer(h_full - base, n)
    solid = np.vstack([full, dropped])
    # The model frame: z = table normal, x = the footprint's long side.
    z = n / np.linalg.norm(n)
    x0 = np.cross([0.0, 1.0, 0.0], z) if abs(z[0]) < 0.9 else np.cross([1.0, 0.0, 0.0], z)
    x0 /= np.linalg.norm(x0)
    y0 = np.cross(z, x0)
    flat = np.column_stack([solid @ x0, solid @ y0])
    centre, half, ang = min_area_rect(flat)
    if half[1] > half[0]:
        ang += np.pi / 2
    c, s_ = np.cos(ang), np.sin(ang)
    x = c * x0 + s_ * y0
    y = np.cross(z, x)
    origin = centre[0] * x0 + centre[1] * y0
    origin = origin - (origin @ z + table.offset - base) * z  # on the support surface
    T = np.eye(4)
    T[:3, :3] = np.column_stack([x, y, z])
    T[:3, 3] = origin
    local = (solid - origin) @ T[:3, :3]
    local[:, 2] = np.maximum(local[:, 2], 0.0)
    mesh = convex_pieces(local, n_pieces(local))
    box = posed_box(model_box(np.asarray(mesh.vertices)), T)
    pose = ObjectPose(UNKNOWN, T, box, fitness=1.0, rmse=0.0, observed_mesh=mesh)
    return PoseEstimate(pose, free_space_violation=0.0, score=1.0)
