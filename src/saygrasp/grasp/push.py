"""Where to push an object along the table: straight pushes with the closed fingers that move it clear of
where it was, without driving it into anything else seen, and leave it on the table within reach.

An object the hand cannot pick (a cereal box lying flat is wider than the hand opens) can still be slid
out of the way of another, or off what it may hide. ``push_candidates`` works from observed points only:
the object's, and everything else seen. Each candidate pushes along one of ``DIRECTIONS`` directions, through
the object's middle (or a quarter of its width to either side), by the object's own length along it plus
``PAST`` (so that it ends off the place it took), and starts ``STANDOFF`` behind it. It is kept when the object, slid along the whole way, keeps
``CLEARANCE`` from every other point seen, and ends on the seen table top within reach. Best first: most
room around where it ends (up to ``ROOMY``), then the shortest push, then through the middle. Whether the arm can make the push is
the motion planner's question (``robot/push.py``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import ConvexHull, QhullError, cKDTree

from saygrasp.core.gripper import GripperGeometry
from saygrasp.core.push import Push
from saygrasp.grasp.collision import voxel_downsample
from saygrasp.grasp.placement import TableExtent, inside_convex

Array = NDArray[np.float64]

DIRECTIONS = 16
PAST = 0.03  # m the object is pushed beyond its own length along the push
STANDOFF = 0.025  # m between the object and the hand's front (the palm's, which reaches past the fingers) at the start
CLEARANCE = 0.02  # m the sliding object keeps from everything else seen
STEP = 0.01  # m between the slide's checked positions
ROOMY = 0.08  # m of room around the end beyond which more does not rank a push higher
REACH = (0.30, 0.72)  # m from the robot's base: where the object ends (where it can be picked later)
START_REACH = 0.78  # m from the base at most, where the hand starts the push (low over the table)
# The object must stand this much higher than the fingertips at the push height (m): a phone lying flat
# (8 mm) cannot be pushed by a hand whose fingertips must stay off the table.
MIN_CONTACT = 0.005
TABLE_CLEARANCE = 0.005  # m between the fingertips and the table while pushing
MAX_PUSH_HEIGHT = 0.04  # m above the table: pushed low, the object slides rather than tips
MIN_OFFSET = 0.02  # m: an object narrower than 8 cm across the push is pushed through its middle only
# m the hand keeps from other objects' seen points on its way down and along the stroke: the planner's
# obstacles reach this far past the points they are made from (half a 2 cm column, its pad, its clearance)
HAND_CLEARANCE = 0.016
MAX_CLEAR_PUSH = 0.3  # m an object may be pushed to end clear of a way kept free (the arm moves it no further)


def push_height(points: Array, table_height: float, gripper: GripperGeometry) -> float | None:
    """The TCP height (world z) to push the object at: about half its height, the fingertips (``pad_depth``/2
    below the TCP) clear of the table and below its top; None when it is too flat for that."""
    top = float(points[:, 2].max())
    tip = gripper.pad_depth / 2
    z = table_height + float(np.clip(0.5 * (top - table_height), tip + TABLE_CLEARANCE, MAX_PUSH_HEIGHT))
    return z if z - tip <= top - MIN_CONTACT else None


def push_candidates(points: ArrayLike, others: ArrayLike, table: TableExtent, gripper: GripperGeometry,
                    base_xy: ArrayLike = (0.0, 0.0), keep_free: ArrayLike | None = None, share: float = 1.0
                    ) -> list[Push]:
    """The pushes that slide the object (its observed ``points``, world) clear of its place without hitting
    ``others`` (every other point seen, world), best first; empty when none does (or it is too flat).
    ``keep_free``: table points (world) it must also end clear of (the way another object will slide),
    pushed on up to ``MAX_CLEAR_PUSH`` for that. ``share``: of its own length it is pushed (less than 1:
    off part of its place only)."""
    P = np.asarray(points, float).reshape(-1, 3)
    P = P[np.isfinite(P).all(axis=1)]
    if len(P) == 0:
        return []
    z = push_height(P, table.height, gripper)
    if z is None:
        return []
    Q = np.asarray(others, float).reshape(-1, 3)
    Q = Q[np.isfinite(Q).all(axis=1) & (Q[:, 2] > table.height + TABLE_CLEARANCE)][:, :2]
    xy, base = voxel_downsample(P, 0.005)[:, :2], np.asarray(base_xy, float)
    # Points over or under the footprint (its outline grown by the clearance) lie on it, under it or against it.
    touching = inside_convex(Q, footprint_outline(xy), -CLEARANCE) if len(Q) else np.zeros(0, bool)
    centre = 0.5 * (xy.min(axis=0) + xy.max(axis=0))
    behind = gripper.palm_half_extents[0] + STANDOFF  # from the TCP to the object's back at the start
    kept = np.zeros((0, 3)) if keep_free is None else np.asarray(keep_free, float).reshape(-1, 3)
    kept_tree = cKDTree(kept[:, :2]) if len(kept) else None
    found = []
    for angle in np.linspace(0.0, 2 * np.pi, DIRECTIONS, endpoint=False):
        d = np.array([np.cos(angle), np.sin(angle)])
        lateral = np.array([-d[1], d[0]])
        along = (xy - centre) @ d
        slide = share * float(np.ptp(along)) + PAST
        if kept_tree is not None:
            slide = _clear_of(xy, d, slide, kept_tree)
            if slide is None:
                continue
        across = (xy - centre) @ lateral
        if len(Q) and runs_into(xy, Q, d, slide, touching):
            continue
        room = float(cKDTree(Q).query(xy + slide * d)[0].min()) if len(Q) else np.inf
        end_xy = centre + slide * d
        if not REACH[0] <= float(np.linalg.norm(end_xy - base)) <= REACH[1]:
            continue
        if table.hull_xy is not None and not inside_convex(xy + slide * d, np.asarray(table.hull_xy, float),
                                                           CLEARANCE).all():
            continue
        # Through its middle first (it turns least), then a quarter of its width to either side: in a pile the
        # place behind the middle is often taken. The hand starts behind its backmost point.
        middle = 0.5 * float(across.min() + across.max())
        quarter = 0.25 * float(np.ptp(across))
        for offset in (middle, middle + quarter, middle - quarter) if quarter >= MIN_OFFSET else (middle,):
            start_xy = centre + lateral * offset + d * (float(along.min()) - behind)
            if float(np.linalg.norm(start_xy - base)) > START_REACH:
                continue
            # The fingers' front (``finger_width``/2 ahead of the TCP) meets the object, then slides it ``slide``.
            found.append((abs(offset - middle), Push(
                np.array([start_xy[0], start_xy[1], z]), d, slide + behind - gripper.finger_width / 2,
                np.array([end_xy[0], end_xy[1], float(np.median(P[:, 2]))]), room, float(P[:, 2].max()))))
    found.sort(key=lambda f: (-min(f[1].room, ROOMY), f[1].travel, f[0]))
    return [push for _, push in found]


def _clear_of(xy: Array, d: Array, shortest: float, kept: cKDTree) -> float | None:
    """The shortest push (m, from ``shortest`` on, up to ``MAX_CLEAR_PUSH``) along ``d`` after which the
    footprint ``xy`` keeps ``CLEARANCE`` from the points of ``kept``; None when none does."""
    lengths = np.arange(shortest, max(shortest, MAX_CLEAR_PUSH) + 1e-9, STEP)
    moved = xy[None] + lengths[:, None, None] * d
    gaps = kept.query(moved.reshape(-1, 2), distance_upper_bound=CLEARANCE)[0].reshape(len(lengths), -1)
    clear = ~np.isfinite(gaps).any(axis=1)
    return float(lengths[np.argmax(clear)]) if clear.any() else None


def hand_in_the_way(push: Push, others: Array, gripper: GripperGeometry) -> NDArray[np.bool_]:
    """(N,) which of ``others`` (world points of other objects) stand where the closed hand goes for
    ``push``: pointing down, its x along the push (``robot.push.push_poses``), it comes down onto the
    start and moves ``travel`` along. A point is in the way when it lies within ``HAND_CLEARANCE`` of the
    closed fingers' footprint there, above the fingertips, or of the palm's, above the palm's underside.
    The motion planner would refuse that push; the object standing there can be moved first."""
    Q = np.asarray(others, float).reshape(-1, 3)
    if len(Q) == 0:
        return np.zeros(0, dtype=bool)
    d = np.asarray(push.direction, float)
    lateral = np.array([-d[1], d[0]])
    rel = Q[:, :2] - push.start[:2]
    along, across = rel @ d, np.abs(rel @ lateral)
    height = Q[:, 2] - push.start[2]  # above the TCP
    m = HAND_CLEARANCE
    fingers = ((along >= -gripper.finger_width / 2 - m) & (along <= push.travel + gripper.finger_width / 2 + m)
               & (across <= gripper.finger_thickness + m) & (height >= -gripper.pad_depth / 2 - m))
    px, py = gripper.palm_half_extents[:2]
    palm = ((along >= -px - m) & (along <= push.travel + px + m) & (across <= py + m)
            & (height >= gripper.finger_length - gripper.pad_depth / 2 - m))
    return fingers | palm


def hand_way(push: Push, gripper: GripperGeometry) -> Array:
    """(K, 2) table points, ``STEP`` apart, under the palm (grown by ``HAND_CLEARANCE``) as it comes down
    for ``push`` and moves along it: where nothing may be put down before the push."""
    d = np.asarray(push.direction, float)
    lateral = np.array([-d[1], d[0]])
    px, py = np.asarray(gripper.palm_half_extents[:2]) + HAND_CLEARANCE
    a, c = np.meshgrid(np.arange(-px, push.travel + px + 1e-9, STEP), np.arange(-py, py + 1e-9, STEP))
    return push.start[:2] + a.reshape(-1, 1) * d + c.reshape(-1, 1) * lateral


def runs_into(xy: Array, others: Array, d: Array, slide: float, touching: NDArray[np.bool_]) -> bool:
    """Whether the footprint ``xy``, slid ``slide`` along ``d``, comes within ``CLEARANCE`` of ``others``.

    Points over or under the footprint (``touching``) are what it lies on, under or against: in a pile the
    object touches its neighbours, so those count only ahead of its front, where it would shove them.
    """
    front = float((xy @ d).max())
    ahead = (others @ d) > front - STEP
    Q = others[~touching | ahead]
    if len(Q) == 0:
        return False
    steps = np.arange(0.0, slide + 1e-9, STEP)
    swept = (xy[None] + steps[:, None, None] * d).reshape(-1, 2)
    return bool(cKDTree(swept).query(Q, distance_upper_bound=CLEARANCE)[0].min() < CLEARANCE)


def footprint_outline(xy: Array) -> Array:
    """The footprint's convex outline (K, 2); a degenerate one (a line of points) as its corner points."""
    try:
        return xy[ConvexHull(xy).vertices]
    except (QhullError, ValueError):
        lo, hi = xy.min(axis=0) - 1e-3, xy.max(axis=0) + 1e-3
        return np.array([lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]])
