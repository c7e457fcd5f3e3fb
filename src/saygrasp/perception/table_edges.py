"""Where the table is seen to end: the stretches of its outline with free space beyond them.

The table plane's outline (``fit_table``'s hull of its points) stops where the table ends and where the
image ends; only the first lets a hand reach below the table top beyond it (an edge grasp of an object
slid until it overhangs, ``grasp/edge.py``). A side of the outline is an edge when the camera looks past
it: at ``BEYOND`` outside it, at the table's height, the pixel sees something at least ``DROP`` lower
(the floor), or something standing there or nothing (an object over the edge, or the arm, hides what is under it; the edge is
taken to go on straight under it when the edge is seen past at both ends of the stretch). Consecutive such sides along one straight line (within ``LINE_TOL``) are one edge; stretches shorter
than ``MIN_LENGTH`` are not used. Each edge's line is then placed where the table's own pixels end, and
where two edges meet, each runs to the corner (``core.table_edge.corners``). Past an end that is no corner,
an edge runs on along its line to where the table's own pixels are last seen reaching it (``_through_hidden``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.ndimage import minimum_filter
from scipy.spatial import ConvexHull, QhullError

from saygrasp.core.camera import RGBDFrame
from saygrasp.core.table_edge import TableEdge, corners
from saygrasp.perception.points import CloudImage
from saygrasp.perception.result import TablePlane

BEYOND = 0.02  # m outside the outline where the view is tested
DROP = 0.05  # m below the table top that the view beyond must see
STEP = 0.01  # m between tested points along a side
MAX_TABLE_SHARE = 0.1  # of a side's tested points that may see the table past it
MAX_UNKNOWN_SHARE = 0.2  # ... or nothing
MIN_PAST_SHARE = 0.25  # of the tested points between an edge's first and last seen past
LINE_TOL = 0.004  # m a vertex may lie off its edge's line
MIN_LENGTH = 0.15  # m
ERODE_PX = 2
EDGE_POINTS = 60000  # table pixels sampled to place the edges' lines
BAND = 0.015  # m either side of an edge's line
EDGE_QUANTILE = 0.95
BORDER_PX = 2  # a tested point this close to the image border is not seen past
MAX_HIDDEN = 0.4  # m an edge may be run on past its seen stretch, across what hides it
REACH_BAND = 0.02  # m inside the line that the table's own pixels must reach there


def seen_edges(table: TablePlane, inliers: NDArray[np.bool_], cloud: CloudImage, frame: RGBDFrame
               ) -> tuple[TableEdge, ...]:
    """The table's edges seen in ``frame`` (its points ``cloud``, the table's pixels ``inliers``), longest first."""
    # The outline of the table's pixels less ERODE_PX at their border: the bottom millimetres of an object's
    # face are as near the plane as the table, and a face beyond the edge would bend the outline out there.
    core = minimum_filter(inliers, size=2 * ERODE_PX + 1, mode="constant", cval=False)
    flat = cloud.points_world.reshape(-1, 3)
    border = core & ~minimum_filter(core, size=3, mode="constant", cval=False)  # the outline is theirs alone
    xy = flat[np.flatnonzero(border.ravel()), :2]
    if len(xy) < 3:
        return ()
    try:
        hull = xy[ConvexHull(xy).vertices]  # counter-clockwise: a side's outward normal is its direction turned right
    except QhullError:
        return ()
    sides = np.roll(hull, -1, axis=0) - hull
    lengths = np.linalg.norm(sides, axis=1)
    views = [_view_past(hull[i], sides[i], lengths[i], table, core, cloud, frame) for i in range(len(hull))]
    ok = np.array([_side_ok(labels) for labels, _ in views])
    idx = np.flatnonzero(inliers.ravel())
    table_xy = flat[idx[:: max(1, len(idx) // EDGE_POINTS)], :2]
    edges = [_edge(hull, sides, run, table.height, table_xy, views) for run in _runs(ok, hull, sides)]
    edges = [_through_hidden(e, table, core, cloud, frame, table_xy) for e in edges if e is not None]
    return corners(tuple(sorted((e for e in edges if e.length >= MIN_LENGTH), key=lambda e: -e.length)))


def _through_hidden(edge: TableEdge, table: TablePlane, core: NDArray[np.bool_], cloud: CloudImage,
                    frame: RGBDFrame, table_xy: NDArray[np.float64]) -> TableEdge:
    """``edge`` run on along its line past either end, up to the last place within ``MAX_HIDDEN`` where the
    table's own pixels reach within ``REACH_BAND`` of the line (the table goes on to the line there), unless
    the camera sees the table past the line before it. The stretch seen past stops where an object lying
    over the edge hides the view past it, or where the image's border cuts the line; the object beside that
    stretch is then the one that would be slid there (``grasp.slide``), and the table seen reaching the line
    beyond it shows that the edge goes on."""
    ends = []
    d = edge.beyond(table_xy)
    near = (d <= 0.0) & (d >= -REACH_BAND)  # the table's pixels just inside the line
    for end, way in ((edge.start, -1.0), (edge.end, 1.0)):
        # Tested every STEP along the line beyond this end, at distances (k + 0.5) STEP, k = 0, 1, ...
        first = end if way > 0 else end - MAX_HIDDEN * edge.along
        labels, _ = _view_past(first, MAX_HIDDEN * edge.along, MAX_HIDDEN, table, core, cloud, frame)
        labels = labels if way > 0 else labels[::-1]
        # Up to where the camera sees the table past the line (it does not end there): seen past, hidden by
        # something on it, or out of the image.
        hidden = np.cumprod(labels != TABLE).astype(bool)
        beyond = way * ((table_xy - end) @ edge.along)
        reach = 0.0
        for k in np.flatnonzero(hidden)[::-1]:
            if np.any(near & (np.abs(beyond - (k + 0.5) * STEP) <= STEP / 2)):
                reach = (k + 0.5) * STEP
                break
        ends.append(end + way * reach * edge.along)
    if np.allclose(ends[0], edge.start) and np.allclose(ends[1], edge.end):
        return edge
    return TableEdge(start=ends[0], end=ends[1], outward=edge.outward, height=edge.height)


def _outward(side: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.array([side[1], -side[0]]) / max(float(np.linalg.norm(side)), 1e-12)


PAST, BLOCKED, TABLE, UNKNOWN = 0, 1, 2, 3


def _view_past(a: NDArray[np.float64], side: NDArray[np.float64], length: float, table: TablePlane,
               core: NDArray[np.bool_], cloud: CloudImage, frame: RGBDFrame
               ) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
    """What the camera sees ``BEYOND`` outside a side, every ``STEP`` along it: lower than the table by
    ``DROP`` (PAST), the table itself (TABLE), something on or above it or no depth (BLOCKED: an object or
    the arm in front of or over the edge), or nothing (UNKNOWN: out of the image). Returns the labels and
    the tested points on the side (N, 2)."""
    n = max(int(length / STEP), 1)
    on_side = a + ((np.arange(n) + 0.5) / n)[:, None] * side
    xy = on_side + BEYOND * _outward(side)
    world = np.column_stack([xy, -(xy @ table.normal[:2] + table.offset) / table.normal[2]])  # on the plane
    T_cam_world = np.linalg.inv(frame.T_world_cam)
    cam = world @ T_cam_world[:3, :3].T + T_cam_world[:3, 3]
    K = frame.K
    H, W = cloud.valid.shape
    with np.errstate(divide="ignore", invalid="ignore"):
        u = np.round(K[0, 0] * cam[:, 0] / cam[:, 2] + K[0, 2])
        v = np.round(K[1, 1] * cam[:, 1] / cam[:, 2] + K[1, 2])
    inside = (cam[:, 2] > 0) & (u >= BORDER_PX) & (u < W - BORDER_PX) & (v >= BORDER_PX) & (v < H - BORDER_PX)
    label = np.full(n, UNKNOWN)
    ui, vi = u[inside].astype(int), v[inside].astype(int)
    valid = cloud.valid[vi, ui]
    low = table.signed_height(cloud.points_world[vi, ui]) < -DROP
    # No depth there (the arm's pixels, taken out by the self-filter; a dark or shiny surface) hides the
    # edge as an object in front of it would.
    label[np.flatnonzero(inside)] = np.where(~valid, BLOCKED, np.where(core[vi, ui], TABLE, np.where(low, PAST, BLOCKED)))
    return label, on_side


def _side_ok(label: NDArray[np.int64]) -> bool:
    """A side the table may end at: seen past it or blocked, hardly ever the table or nothing."""
    return bool(np.mean(label == TABLE) <= MAX_TABLE_SHARE and np.mean(label == UNKNOWN) <= MAX_UNKNOWN_SHARE)


def _runs(seen: NDArray[np.bool_], hull: NDArray[np.float64], sides: NDArray[np.float64]) -> list[list[int]]:
    """Consecutive seen sides (cyclically) whose vertices all lie within ``LINE_TOL`` of the straight line
    from the run's first vertex to its last (a noisy outline is many short sides along one edge)."""
    n = len(seen)
    if not seen.any():
        return []
    start = 0 if seen.all() else int(np.flatnonzero(~seen)[0])  # after an unseen side: no run wraps around
    runs: list[list[int]] = []
    for k in range(n):
        i = (start + k) % n
        if not seen[i]:
            continue
        if runs and runs[-1][-1] == (i - 1) % n and _straight(hull, sides, runs[-1] + [i]):
            runs[-1].append(i)
        else:
            runs.append([i])
    return runs


def _straight(hull: NDArray[np.float64], sides: NDArray[np.float64], run: list[int]) -> bool:
    a, b = hull[run[0]], hull[run[-1]] + sides[run[-1]]
    pts = np.vstack([hull[i] for i in run[1:]])
    return bool(np.all(np.abs((pts - a) @ _outward(b - a)) <= LINE_TOL))


def _edge(hull: NDArray[np.float64], sides: NDArray[np.float64], run: list[int], height: float,
          table_xy: NDArray[np.float64], views: list[tuple[NDArray[np.int64], NDArray[np.float64]]]
          ) -> TableEdge | None:
    """The run's straight line, from its first tested point seen past to its last (a stretch blocked from
    view between them, an object over the edge, is taken to go on straight), moved out to where the table's
    own pixels end along it (``EDGE_QUANTILE`` of those within ``BAND`` of the line: the eroded outline
    lies inside the edge, and a few stray pixels of an object's face lie past it). None when too little
    of the stretch was seen past (``MIN_PAST_SHARE``)."""
    a = hull[run[0]]
    b = hull[run[-1]] + sides[run[-1]]
    line = TableEdge(start=a, end=b, outward=_outward(b - a), height=height)
    labels = np.concatenate([views[i][0] for i in run])
    s = (np.concatenate([views[i][1] for i in run]) - a) @ line.along
    past = np.flatnonzero(labels == PAST)
    if len(past) == 0:
        return None
    first, last = past[0], past[-1]
    if float(np.mean(labels[first:last + 1] == PAST)) < MIN_PAST_SHARE:
        return None
    lo, hi = float(s[first]) - STEP / 2, float(s[last]) + STEP / 2
    d = line.beyond(table_xy)
    band = line.within(table_xy) & (np.abs(d) <= BAND)
    shift = float(np.quantile(d[band], EDGE_QUANTILE)) if band.sum() >= 10 else 0.0
    return TableEdge(start=a + lo * line.along + shift * line.outward, end=a + hi * line.along + shift * line.outward,
                     outward=line.outward, height=height)
