"""Grasps across the thickness of an object that overhangs a seen table edge, and the table test that
lets a hand reach below the table top beyond that edge.

A book, a plate, a cereal box on its face are wider than the hand opens every way across and leave no
room under them; slid until part of it overhangs the table (``grasp/slide.py``), one finger goes under
that part and one over it. ``edge_candidates`` closes roughly vertically on points of the overhang, the
approach pointing back at the table or along the edge (``YAWS_DEG``), level or tilted down
(``TILTS_DEG``); the contact, width and collision checks (``collision.check_candidates``) decide, with
the table as ``clear_of_table`` models it.

The table beyond a seen edge (``core.table_edge``): the space under its top is the quarter-space
{inside the edge's line, below the top}, grown by the clearance; a hand box (each finger, the palm, the
wrist behind it, swept from the pre-grasp) must miss it (separating-axis test against the two faces and
the edge line). Along the edge the table is only known where it was seen: a candidate's TCP must lie
beside the seen stretch, ``END_MARGIN`` from its ends, and every hand box that reaches below the top must
lie beside it, except past an end where another seen edge meets it (a corner: the table ends there too).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.gripper import GripperGeometry
from saygrasp.core.table_edge import TableEdge
from saygrasp.grasp.box_grasp import tcp_rotation
from saygrasp.grasp.envelope import Envelope
from saygrasp.grasp.planner_boxes import hand_boxes

Array = NDArray[np.float64]

YAWS_DEG = (0.0, 30.0, 60.0, 90.0)  # approach from pointing back at the table (0) to along the edge (90), either way
TILTS_DEG = (0.0, 10.0, 20.0, 35.0)  # approach below horizontal
POINTS = 24  # overhang points the candidates are centred on
EDGE_CLEARANCE = 0.015  # m between the edge and the hand's parts below the top, besides the pads' own width
END_MARGIN = 0.05  # m from the seen stretch's ends
NEAR = 0.02  # m: an object farther inside the edge than this does not reach it
UP = np.array([0.0, 0.0, 1.0])


def overhang_needed(gripper: GripperGeometry) -> float:
    """How far (m) an object should overhang for the hand, closing across its thickness, to reach below it
    along the edge: the palm's half-thickness and a finger's half-width past the edge, and a clearance."""
    return gripper.palm_half_extents[0] + gripper.finger_width / 2 + EDGE_CLEARANCE


def level_overhang(gripper: GripperGeometry, wrist_half: float) -> float:
    """How far (m) an object should overhang for a level hand along the edge (the only one that fits a slab
    nearly as thick as the hand opens: tilted, the fingers must span its thickness over the pads' length):
    the wrist behind the palm (``wrist_half``, half its width; ``GraspOptions.wrist``) then hangs below the
    top too, and must be past the edge as the palm is."""
    return max(gripper.palm_half_extents[0], wrist_half) + gripper.finger_width / 2 + EDGE_CLEARANCE


def overhangs_enough(samples: Array, edge: TableEdge, gripper: GripperGeometry) -> bool:
    """Whether the object reaches far enough past the edge for edge grasps: at least ``overhang_needed`` less
    its clearance (less than that, no hand part fits beside the edge under it; the app slides it further)."""
    return overhang(samples, edge) >= overhang_needed(gripper) - EDGE_CLEARANCE


def overhang(samples: Array, edge: TableEdge) -> float:
    """How far (m) the object's surface samples (world) reach past the edge beside its seen stretch."""
    beside = edge.within(samples[:, :2], END_MARGIN)
    return float(edge.beyond(samples[beside, :2]).max()) if beside.any() else 0.0


def edge_candidates(samples: Array, edge: TableEdge, gripper: GripperGeometry, rng: np.random.Generator
                    ) -> tuple[Array, NDArray]:
    """(C, 4, 4) TCP poses closing across the overhang's thickness, kinds "edge"; none when nothing overhangs.
    Centred where a hand along the edge fits: its palm past the edge, its pads on the object (else anywhere
    on the overhang, for the approaches that point back at the table)."""
    beside = edge.within(samples[:, :2], END_MARGIN)
    d = edge.beyond(samples[:, :2])
    far = float(d[beside].max()) if beside.any() else 0.0
    band = (d >= gripper.palm_half_extents[0] + EDGE_CLEARANCE / 2) & (d <= far - gripper.finger_width / 2)
    over = samples[beside & band] if (beside & band).sum() >= POINTS // 2 else samples[beside & (d > 0.0)]
    if len(over) == 0:
        return np.zeros((0, 4, 4)), np.zeros(0, dtype=object)
    # A hand coming in along the edge takes the overhang near its end (deeper, the palm meets the end face):
    # half the centres lie within the fingers' length of either end.
    s = over[:, :2] @ edge.along
    reach = gripper.finger_length - gripper.pad_depth
    near_end = (s - s.min() <= reach) | (s.max() - s <= reach)
    centres = np.concatenate([_column_middles(over[near_end], samples, rng, POINTS // 2),
                              _column_middles(over[~near_end], samples, rng, POINTS // 2)])
    n3 = np.array([*edge.outward, 0.0])
    e3 = np.array([*edge.along, 0.0])
    approaches = []
    for yaw in np.deg2rad(YAWS_DEG):
        for side in ((1.0,) if yaw == 0.0 else (1.0, -1.0)):
            h = -np.cos(yaw) * n3 + side * np.sin(yaw) * e3
            for tilt in np.deg2rad(TILTS_DEG):
                approaches.append(np.cos(tilt) * h - np.sin(tilt) * UP)
    T = []
    for a in approaches:
        closing = UP - (UP @ a) * a
        closing /= np.linalg.norm(closing)
        for flip in (1.0, -1.0):  # both finger orders: the arm may reach one and not the other
            R = tcp_rotation(a, flip * closing)
            M = np.repeat(np.eye(4)[None], len(centres), axis=0)
            M[:, :3, :3] = R
            M[:, :3, 3] = centres
            T.append(M)
    T_all = np.concatenate(T)
    return T_all, np.full(len(T_all), "edge", dtype=object)


def _column_middles(over: Array, samples: Array, rng: np.random.Generator, count: int) -> Array:
    """Up to ``count`` points of the overhang, each at the middle of the object's thickness there."""
    if len(over) == 0:
        return np.zeros((0, 3))
    pick = over[rng.choice(len(over), size=min(count, len(over)), replace=False)]
    d = np.linalg.norm(samples[None, :, :2] - pick[:, None, :2], axis=2)  # (P, S)
    near = d <= 0.01
    z = np.where(near, samples[None, :, 2], np.nan)
    out = pick.copy()
    out[:, 2] = 0.5 * (np.nanmax(z, axis=1) + np.nanmin(z, axis=1))
    return out


def clear_of_table(T_world_tcp: Array, opening: Array, gripper: GripperGeometry, pregrasp: float,
                   wrist: tuple[float, float], edge: TableEdge, clearance: float) -> NDArray[np.bool_]:
    """(C,) whether each candidate's hand (fingers at ``opening``, palm, wrist; swept from the pre-grasp)
    stays ``clearance`` out of the table beyond ``edge``, its TCP beside the seen stretch."""
    C = len(T_world_tcp)
    if C == 0:
        return np.zeros(0, dtype=bool)
    local_c, half = hand_boxes(gripper, np.asarray(opening, float), pregrasp)  # (C, 3, 3) fingers and palm
    back = Envelope.of(gripper, np.asarray(opening, float), pregrasp, wrist).palm_z[0]
    wc = np.zeros((C, 1, 3))
    wc[:, 0, 2] = back - wrist[1] / 2
    wh = np.broadcast_to(np.array([wrist[0], wrist[0], wrist[1] / 2]), (C, 1, 3))
    local_c, half = np.concatenate([local_c, wc], axis=1), np.concatenate([half, wh], axis=1)
    R = T_world_tcp[:, :3, :3]
    centres = np.einsum("cij,cbj->cbi", R, local_c) + T_world_tcp[:, None, :3, 3]  # (C, B, 3)
    n3 = np.array([*edge.outward, 0.0])
    e3 = np.array([*edge.along, 0.0])
    d_edge = float(np.array([*edge.start, 0.0]) @ n3) + clearance  # the grown quarter-space: n.p <= d_edge, z <= h_top
    h_top = edge.height + clearance
    axes = [n3, UP] + [np.cross(e3, R[:, :, k]) for k in range(3)]  # (3,) or (C, 3)
    separated = np.zeros(centres.shape[:2], dtype=bool)
    for u in axes:
        u = np.broadcast_to(u, (C, 3))
        norm = np.linalg.norm(u, axis=1, keepdims=True)
        u = u / np.maximum(norm, 1e-12)
        alpha, beta = u @ n3, u[:, 2]
        # Along u the quarter-space reaches up to alpha d + beta h when alpha, beta >= 0 (down from there
        # when both <= 0: the axis flipped); with mixed signs it spans everything and separates nothing.
        sign = np.where((alpha <= 1e-9) & (beta <= 1e-9), -1.0, 1.0)
        u, alpha, beta = u * sign[:, None], alpha * sign, beta * sign
        usable = (alpha >= -1e-9) & (beta >= -1e-9) & (norm[:, 0] > 1e-6)
        limit = alpha * d_edge + beta * h_top
        s = np.einsum("ck,cbk->cb", u, centres)
        r = np.einsum("cbk,ck->cb", half, np.abs(np.einsum("ck,ckj->cj", u, R)))  # each box's half reach along u
        separated |= usable[:, None] & (s - r > limit[:, None])
    # Past the ends of the seen stretch the table may go on (the planner's boxes there, robot.scene_spec): a
    # box that reaches below the top must lie beside the stretch along the edge, all of it.
    r_up = np.einsum("cbk,ck->cb", half, np.abs(R[:, 2, :]))
    below = centres[:, :, 2] - r_up <= h_top
    s = np.einsum("cbk,k->cb", centres, e3) - float(np.array([*edge.start, 0.0]) @ e3)
    r_e = np.einsum("cbk,ck->cb", half, np.abs(np.einsum("k,ckj->cj", e3, R)))
    # At a corner the table ends past that end too (``core.table_edge.corners``): no bound there.
    inside_ends = ((s - r_e >= clearance) | edge.corner_at_start) & ((s + r_e <= edge.length - clearance) | edge.corner_at_end)
    beside = edge.within(T_world_tcp[:, :2, 3], END_MARGIN)
    return (separated & (~below | inside_ends)).all(axis=1) & beside


def edge_beside(edges: tuple[TableEdge, ...], centre: Array, radius: float) -> TableEdge | None:
    """The seen edge an object (its box ``centre``, world, and circumscribed ``radius``) reaches or comes
    within ``NEAR`` of, beside the edge's seen stretch; the nearest when several; None when none."""
    best, best_gap = None, np.inf
    for edge in edges:
        gap = -float(edge.beyond(centre[:2])[0]) - radius
        if gap <= NEAR and edge.within(centre[:2])[0] and gap < best_gap:
            best, best_gap = edge, gap
    return best
