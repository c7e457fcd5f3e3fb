"""Where to slide an object lying flat so that part of it overhangs a seen table edge (then
``grasp/edge.py`` closes the fingers across its thickness there).

Straight pushes with the closed fingers (``core.push.Push``, planned and run by ``robot/push.py`` like any
push), toward the seen stretch of an edge: along the edge's outward normal, or aimed at the nearest
point of the stretch (less a margin at its ends) when the object lies beside its end. The push stops when the object reaches past
the edge by the overhang a level hand needs (``aimed_overhang``: its wrist's half-width and the finger's
half-width beyond the edge, and a clearance) and ``AIM_PAST`` more, but never by more than ``MAX_SHARE`` of the object's own
length across the edge and never with its middle less than ``COM_MARGIN`` inside the edge, so that its
centre of mass stays on the table (``safe_overhang``). A rectangular object is pushed off its middle so that it turns until a side faces the edge
(``TURN_GAIN``; a corner overhanging leaves no room for the hand). One push slides it ``MAX_STEP`` at
most: a long push turns the object off the fingers' line, so the app looks again and pushes on
(``app/clear_way.py``, ``MAX_SLIDES``). The sliding footprint must keep
clear of every other object seen (``grasp.push``'s test), the hand must start within reach, and where it
comes down and sweeps along must be clear of the others too (``grasp.push.hand_in_the_way``: else the planner
refuses the slide, and the one standing there is set aside first, ``slide_blockers``).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from saygrasp.core.gripper import GripperGeometry
from saygrasp.core.push import Push
from saygrasp.core.table_edge import TableEdge
from saygrasp.grasp.collision import voxel_downsample
from saygrasp.grasp.edge import END_MARGIN, level_overhang
from saygrasp.grasp.options import GraspOptions
from saygrasp.grasp.placement import TableExtent, inside_convex
from saygrasp.grasp.push import (
    CLEARANCE,
    REACH,
    STANDOFF,
    START_REACH,
    STEP,
    TABLE_CLEARANCE,
    footprint_outline,
    hand_in_the_way,
    hand_way,
    push_candidates,
    push_height,
    runs_into,
)

Array = NDArray[np.float64]

MAX_SHARE = 0.42  # of the object's length across the edge that may overhang
# m the footprint's middle stays inside the edge at least: the last push of a slide can carry the object on
# past where it aims (a bowl upside down, 150 mm across, aimed with its middle 9 mm inside, fell off the
# table: flat_objects, UR5e, bowl among others)
COM_MARGIN = 0.02
MAX_AIM_DEG = 50.0  # a push aimed at the stretch's end may turn this far from the edge's normal
MAX_STEP = 0.2  # m one push slides the object at most (the app looks again and pushes on)
# m past the overhang the hand needs that a slide aims for: pushes leave a flat object 1-2.5 cm short of where
# they aim (the fingers slip along its side as it turns; book, Panda, flat_objects)
AIM_PAST = 0.015
# A footprint whose principal second moments differ by less than this factor is round: any side faces the
# edge. Otherwise a push is made off its middle by a quarter of its width per TURN_GAIN rad it is turned
# from square to the edge (a corner overhanging leaves no room for the hand: flat_objects, book).
ROUND = 1.3
TURN_GAIN = 3.0
# deg: a pushed object's path strays from the pushes' line the further it goes (it turns, the fingers slip
# along its side, each push is re-aimed from where it got to), so the way kept free for a slide widens by
# this angle each side of it (a book's third push, 0.4 m on, ran into the apple set aside 0.14 m off the line)
DRIFT_DEG = 10.0


def slide_candidates(points: ArrayLike, others: ArrayLike, edges: tuple[TableEdge, ...], table_height: float,
                     table_hull: ArrayLike, gripper: GripperGeometry, base_xy: ArrayLike = (0.0, 0.0)) -> list[Push]:
    """The pushes that slide the object (its observed ``points``, world) toward the nearest seen edge
    (``table_hull``: the seen table's outline) until it overhangs, shortest first; empty when none is clear
    or within reach, or the object is too flat to push."""
    P = np.asarray(points, float).reshape(-1, 3)
    P = P[np.isfinite(P).all(axis=1)]
    if len(P) == 0 or not edges:
        return []
    z = push_height(P, table_height, gripper)
    if z is None:
        return []
    Q3 = np.asarray(others, float).reshape(-1, 3)
    Q3 = Q3[np.isfinite(Q3).all(axis=1) & (Q3[:, 2] > table_height + TABLE_CLEARANCE)]
    Q = Q3[:, :2]
    xy, base = voxel_downsample(P, 0.005)[:, :2], np.asarray(base_xy, float)
    touching = inside_convex(Q, footprint_outline(xy), -CLEARANCE) if len(Q) else np.zeros(0, bool)
    centre = 0.5 * (xy.min(axis=0) + xy.max(axis=0))
    hull = np.asarray(table_hull, float).reshape(-1, 2)
    behind = gripper.palm_half_extents[0] + STANDOFF
    found = []
    # The nearest edge only: pushes that brought it close to one must not take it over to another.
    for edge in (nearest_edge(edges, centre),):
        across = float(np.ptp(xy @ edge.outward))
        reach_past = safe_overhang(gripper, across)
        for end_centre in _ends(edge, xy, centre, reach_past):
            d = end_centre - centre
            slide = float(np.linalg.norm(d))
            if slide < 1e-3 or d @ edge.outward <= 0.0:
                continue  # it overhangs already
            d = d / slide
            slide = min(slide, MAX_STEP)  # a long push turns the object off the fingers: look again between steps
            if not REACH[0] <= float(np.linalg.norm(end_centre - base)) <= REACH[1]:
                continue  # it would end where the arm cannot take it
            if len(Q) and runs_into(xy, Q, d, slide, touching):
                continue
            lateral = np.array([-d[1], d[0]])
            along = (xy - centre) @ d
            across_d = (xy - centre) @ lateral
            middle = 0.5 * float(across_d.min() + across_d.max())
            # Off the middle by up to a quarter of its width, to turn it square to the edge on the way (a push
            # to the left of its middle turns it clockwise); the next view corrects what this one misjudged.
            turn = float(np.clip(TURN_GAIN * squareness(xy, edge), -1.0, 1.0))
            offset = middle - turn * 0.25 * float(np.ptp(across_d))
            start_xy = centre + lateral * offset + d * (float(along.min()) - behind)
            if float(np.linalg.norm(start_xy - base)) > START_REACH or not inside_convex(start_xy[None], hull, 0.0)[0]:
                continue  # the hand starts beside the object, on the table, within reach
            room = float(np.min(np.linalg.norm(Q - end_centre, axis=1))) if len(Q) else np.inf
            push = Push(np.array([start_xy[0], start_xy[1], z]), d, slide + behind - gripper.finger_width / 2,
                        np.array([end_centre[0], end_centre[1], float(np.median(P[:, 2]))]), room, float(P[:, 2].max()))
            if len(Q3) and hand_in_the_way(push, Q3, gripper).any():
                continue  # the hand cannot come down there, or its palm would sweep into something
            found.append(push)
    found.sort(key=lambda p: p.travel)
    return found


def pushes_toward_a_slide(points: ArrayLike, others: ArrayLike, table: TableExtent, edges: tuple[TableEdge, ...],
                          gripper: GripperGeometry, base_xy: ArrayLike = (0.0, 0.0), shares: tuple[float, ...] = (1.0,)
                          ) -> list[Push]:
    """The pushes of the object (``grasp.push.push_candidates``, of each share of its length in turn until
    some qualify) after which a slide toward the nearest seen edge would be clear of ``others``: for an
    object no slide can start from where it lies (too far along the edge's seen stretch, its way there
    blocked), best first."""
    P = np.asarray(points, float).reshape(-1, 3)
    P = P[np.isfinite(P).all(axis=1)]
    if len(P) == 0 or not edges or table.hull_xy is None:
        return []
    centre = 0.5 * (P[:, :2].min(axis=0) + P[:, :2].max(axis=0))
    for share in shares:
        leads = [push for push in push_candidates(P, others, table, gripper, base_xy, share=share)
                 if slide_candidates(P + np.append(push.end_centre[:2] - centre, 0.0), others, edges, table.height,
                                     table.hull_xy, gripper, base_xy)]
        if leads:
            return leads
    return []


def aimed_overhang(gripper: GripperGeometry) -> float:
    """How far past the edge (m) a slide aims to take the object: as far as a level hand along the edge
    needs (``grasp.edge.level_overhang``, with the default wrist) and ``AIM_PAST`` more. Thinner objects
    are taken tilted with less, but more does them no harm."""
    return level_overhang(gripper, GraspOptions().wrist[0]) + AIM_PAST


def safe_overhang(gripper: GripperGeometry, across: float) -> float:
    """How far past the edge (m) a slide takes an object ``across`` m long across the edge: as far as the hand
    needs (``aimed_overhang``), at most ``MAX_SHARE`` of its length, its middle ``COM_MARGIN`` inside."""
    return min(aimed_overhang(gripper), MAX_SHARE * across, across / 2 - COM_MARGIN)


def nearest_edge(edges: tuple[TableEdge, ...], centre: Array) -> TableEdge:
    """The seen edge whose stretch passes nearest ``centre`` (x, y)."""
    return min(edges, key=lambda e: float(np.linalg.norm(e.nearest(centre) - centre)))


def overhangs_already(points: ArrayLike, edges: tuple[TableEdge, ...], gripper: GripperGeometry) -> bool:
    """Whether the object (observed points) overhangs its nearest seen edge as far as a slide would take
    it (within ``STEP``): a further slide could not help."""
    P = np.asarray(points, float).reshape(-1, 3)
    P = P[np.isfinite(P).all(axis=1)]
    if len(P) == 0 or not edges:
        return False
    xy = P[:, :2]
    centre = 0.5 * (xy.min(axis=0) + xy.max(axis=0))
    edge = nearest_edge(edges, centre)
    reach_past = safe_overhang(gripper, float(np.ptp(xy @ edge.outward)))
    return float(edge.beyond(xy).max()) >= reach_past - STEP


def squareness(xy: Array, edge: TableEdge) -> float:
    """The angle (rad, counter-clockwise positive) the footprint should turn for one of its sides to face the
    edge: from its nearest principal axis to the edge's normal; 0 for a round footprint (a plate)."""
    X = xy - xy.mean(axis=0)
    values, vectors = np.linalg.eigh(X.T @ X)
    if values[1] < ROUND * values[0]:
        return 0.0
    n = edge.outward
    best = 0.0
    for k in range(2):
        a = vectors[:, k]
        angle = float(np.arctan2(a[0] * n[1] - a[1] * n[0], a @ n))  # from a to n
        angle = (angle + np.pi / 2) % np.pi - np.pi / 2  # the nearest of a and -a
        if k == 0 or abs(angle) < abs(best):
            best = angle
    return best


def _ends(edge: TableEdge, xy: Array, centre: Array, reach_past: float) -> list[Array]:
    """Where the footprint's centre should end: overhanging by ``reach_past`` beside the seen stretch (at
    least ``END_MARGIN`` from its ends), straight out from where it is, or at the nearest such place when
    that is not straight out (a push aimed within ``MAX_AIM_DEG`` of the edge's normal)."""
    # The whole footprint beside the stretch, so that the hand finds room there, when the stretch is long enough.
    half_along = 0.5 * float(np.ptp(xy @ edge.along))
    lo, hi = END_MARGIN + half_along, edge.length - END_MARGIN - half_along
    if lo > hi:
        lo = hi = 0.5 * edge.length
    front = float(((xy - centre) @ edge.outward).max())  # the centre to the footprint's front, across the edge
    depth = reach_past - front  # where the centre ends, past the edge's line (negative: on the table)
    s_now = float((centre - edge.start) @ edge.along)
    s = float(np.clip(s_now, lo, hi))
    end = edge.start + s * edge.along + depth * edge.outward
    aim = end - centre
    if np.linalg.norm(aim) < 1e-6:
        return []
    cos = float(aim @ edge.outward) / float(np.linalg.norm(aim))
    return [end] if np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))) <= MAX_AIM_DEG else []


def slide_blockers(points: ArrayLike, groups: list[Array], edges: tuple[TableEdge, ...], table_height: float,
                   table_hull: ArrayLike, gripper: GripperGeometry, base_xy: ArrayLike = (0.0, 0.0)
                   ) -> tuple[list[int], Array]:
    """Which of ``groups`` (other objects' observed points) lie in the way of the slide this object would
    get with nothing else on the table (the object's or the hand's), nearest the object first, and the
    table points (world) that slide sweeps, the object and the hand's palm (to keep free); empty when no
    slide would be possible."""
    free = slide_candidates(points, np.zeros((0, 3)), edges, table_height, table_hull, gripper, base_xy)
    if not free:
        return [], np.zeros((0, 3))
    P = np.asarray(points, float).reshape(-1, 3)
    xy = voxel_downsample(P[np.isfinite(P).all(axis=1)], 0.005)[:, :2]
    push = free[0]
    centre = 0.5 * (xy.min(axis=0) + xy.max(axis=0))
    whole = float(np.linalg.norm(push.end_centre[:2] - centre))  # the whole way to the edge, not only this push
    # The hand's way for the whole slide: it comes down where this push starts and follows the object.
    hand = replace(push, travel=push.travel + whole - min(whole, MAX_STEP))
    hits = []
    for k, Q in enumerate(groups):
        Q = np.asarray(Q, float).reshape(-1, 3)
        Q = Q[np.isfinite(Q).all(axis=1) & (Q[:, 2] > table_height + TABLE_CLEARANCE)]
        if len(Q) and (runs_into(xy, Q[:, :2], push.direction, whole, np.zeros(len(Q), bool))
                       or hand_in_the_way(hand, Q, gripper).any()):
            hits.append((float(np.min(np.linalg.norm(Q[:, :2] - centre, axis=1))), k))
    steps = np.arange(0.0, whole + STEP, STEP)
    # The later pushes start off the object's middle by up to a quarter of its width, to turn it square to the
    # edge (``slide_candidates``): the hand may come down anywhere in that band (a mug set aside just beside
    # the first push's way blocked the third: flat_objects, book among others).
    lateral = np.array([-push.direction[1], push.direction[0]])
    band = 0.25 * float(np.ptp(xy @ lateral))
    hands = [hand_way(replace(hand, start=hand.start + np.append(k * band * lateral, 0.0)), gripper) for k in (-1, 0, 1)]
    swept = _drifting(np.concatenate([(xy[None] + steps[:, None, None] * push.direction).reshape(-1, 2), *hands]),
                      hand.start[:2], push.direction)
    swept = np.unique(np.round(swept / STEP), axis=0) * STEP
    return [k for _, k in sorted(hits)], np.column_stack([swept, np.full(len(swept), table_height + 0.02)])


def _drifting(way: Array, start: Array, direction: Array) -> Array:
    """The table points ``way`` (K, 2) widened sideways by ``DRIFT_DEG`` each side of ``direction`` from
    ``start`` on: where the slide's object and hand may go as it strays."""
    lateral = np.array([-direction[1], direction[0]])
    progress = np.clip((way - start) @ direction, 0.0, None)
    reach = progress * np.tan(np.radians(DRIFT_DEG))
    half = np.arange(0.0, float(reach.max()) + STEP, STEP)
    shifts = np.concatenate([-half[:0:-1], half])  # 0 among them: the way itself is kept
    keep = np.abs(shifts)[None, :] <= reach[:, None] + 1e-9
    moved = way[:, None, :] + shifts[None, :, None] * lateral
    return moved[keep]
