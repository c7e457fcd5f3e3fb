"""Where to put an object down: a free spot on the table that matches the destination.

"on the plate", "in front of me", "next to the mug", "left of the bowl", "behind
the can", "between the cup and the bowl". Directions are the speaker's
(``core/spatial.py``). The table is searched on a grid of spots (``grid`` apart)
inside the table's extent and the arm's reach; a spot is free when no observed
point above the support surface lies within the object's footprint radius plus
a clearance. Among the free spots that satisfy the relation the one nearest to
the ideal spot is taken (for speaker-relative places: the one furthest that way).
Nothing fits -> ``PlacementError`` saying where it looked.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
import trimesh
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import cKDTree

from saygrasp.core.spatial import SpeakerFrame
from saygrasp.core.transforms import make_transform, rot_z
from saygrasp.core.errors import SaygraspError
from saygrasp.core.command import Destination


class PlacementError(SaygraspError):
    """No free spot matches the destination (or the destination is not understood)."""


class ObservedTable(Protocol):
    """What perception reports of the table (its ``TablePlane``): top height and outline."""

    @property
    def height(self) -> float: ...

    @property
    def hull_xy(self) -> ArrayLike: ...


@dataclass(frozen=True)
class TableExtent:
    """The table top: its height and its extent in world x and y (m); ``hull_xy`` (K, 2), when
    given, is the observed table outline (convex, counter-clockwise or not) spots must lie in."""

    height: float
    x_range: tuple[float, float] = (0.25, 0.85)
    y_range: tuple[float, float] = (-0.45, 0.45)
    hull_xy: NDArray[np.float64] | None = None

    @classmethod
    def from_plane(cls, plane: ObservedTable) -> TableExtent:
        """From perception's ``TablePlane`` (``height``, ``hull_xy``)."""
        hull = np.asarray(plane.hull_xy, dtype=float).reshape(-1, 2)
        if len(hull) < 3:
            raise PlacementError("the table outline has fewer than 3 corners", "re-run perception with the table in view")
        lo, hi = hull.min(axis=0), hull.max(axis=0)
        return cls(float(plane.height), (float(lo[0]), float(hi[0])), (float(lo[1]), float(hi[1])), hull)


@dataclass(frozen=True)
class Footprint:
    """The held object as it will stand: circumscribed footprint radius and height (m).

    ``R`` is the orientation it will be put down in (world from model); ``offset`` the
    model origin's position relative to the footprint centre at the support (so the
    object is set down in the orientation it was picked in, and the hand need not turn
    it over). The defaults describe a library model standing upright.
    """

    radius: float
    height: float
    R: NDArray[np.float64] = field(default_factory=lambda: np.eye(3))
    offset: NDArray[np.float64] = field(default_factory=lambda: np.zeros(3))

    @classmethod
    def from_mesh(cls, mesh: trimesh.Trimesh, R_world_obj: NDArray | None = None) -> Footprint:
        """From a library mesh (model frame), in orientation ``R_world_obj`` (default: upright).

        Pass the picked pose's rotation (``pose.R``) to put the object down as it was lying.
        """
        R = np.eye(3) if R_world_obj is None else np.asarray(R_world_obj, dtype=float)
        v = np.asarray(mesh.vertices, dtype=float) @ R.T
        lo, hi = v.min(axis=0), v.max(axis=0)
        centre = np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, lo[2]])
        radius = float(np.linalg.norm(v[:, :2] - centre[:2], axis=1).max())
        return cls(radius=radius, height=float(hi[2] - lo[2]), R=R, offset=-centre)

    def pose_at(self, x: float, y: float, support: float, yaw: float) -> NDArray[np.float64]:
        """``T_world_obj`` with the footprint centred on (x, y) and the lowest point at ``support``."""
        Rz = rot_z(yaw)
        return make_transform(Rz @ self.R, np.array([x, y, support]) + Rz @ self.offset)


@dataclass(frozen=True)
class PlaceReference:
    """An object the destination refers to, as observed: centre, footprint radius, top height (world)."""

    name: str
    center: NDArray[np.float64]
    radius: float
    top: float

    @classmethod
    def from_points(cls, name: str, points_world: NDArray) -> "PlaceReference":
        """From the reference object's observed points (perception's proposal points)."""
        P = np.asarray(points_world, dtype=float).reshape(-1, 3)
        P = P[np.all(np.isfinite(P), axis=1)]
        if len(P) == 0:
            raise PlacementError(f"no points of the {name} were observed", "make sure it is in view")
        lo, hi = P.min(axis=0), P.max(axis=0)
        c = (lo + hi) / 2
        return cls(name, c, float(np.linalg.norm(P[:, :2] - c[:2], axis=1).max()), float(hi[2]))


# The speaker's direction each relation points in (None: not a direction).
_DIRECTION = {"left_of": "left", "right_of": "right", "in_front_of": "front", "behind": "back"}


def _direction(speaker: SpeakerFrame, word: str) -> NDArray[np.float64]:
    d = {
        "left": speaker.left,
        "right": -speaker.left,
        "front": speaker.toward_speaker,
        "back": -speaker.toward_speaker,
    }[word]
    d = np.array([d[0], d[1], 0.0])
    return d / np.linalg.norm(d)


def _spots(table: TableExtent, margin: float, reach: tuple[float, float], grid: float) -> NDArray[np.float64]:
    """(K, 2) grid spots on the table, ``margin`` inside its edges and within the arm's reach of the base."""
    xs = np.arange(table.x_range[0] + margin, table.x_range[1] - margin + 1e-9, grid)
    ys = np.arange(table.y_range[0] + margin, table.y_range[1] - margin + 1e-9, grid)
    if len(xs) == 0 or len(ys) == 0:
        return np.zeros((0, 2))
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    S = np.stack([X.ravel(), Y.ravel()], axis=1)
    r = np.linalg.norm(S, axis=1)
    S = S[(r >= reach[0]) & (r <= reach[1])]
    if table.hull_xy is not None and len(S):
        S = S[inside_convex(S, np.asarray(table.hull_xy, float), margin)]
    return S


def inside_convex(points: NDArray, hull: NDArray, margin: float) -> NDArray[np.bool_]:
    """Whether each point lies inside the convex polygon ``hull``, at least ``margin`` from its edges."""
    centre = hull.mean(axis=0)
    order = np.argsort(np.arctan2(hull[:, 1] - centre[1], hull[:, 0] - centre[0]))
    h = hull[order]  # counter-clockwise
    e = np.roll(h, -1, axis=0) - h
    n = np.stack([e[:, 1], -e[:, 0]], axis=1)  # outward normals of a counter-clockwise polygon
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)
    d = np.einsum("pkj,kj->pk", points[:, None, :] - h[None], n)  # signed distance outside each edge
    return np.all(d <= -margin, axis=1)


def _free(spots: NDArray, obstacles_xy: NDArray, radius: float) -> NDArray[np.bool_]:
    if len(obstacles_xy) == 0 or len(spots) == 0:
        return np.ones(len(spots), dtype=bool)
    d, _ = cKDTree(obstacles_xy).query(spots, k=1)
    return d >= radius


def find_place_pose(
    destination: Destination,
    footprint: Footprint,
    scene_points_world: NDArray | None,
    table: TableExtent,
    references: Sequence[PlaceReference] = (),
    speaker: SpeakerFrame = SpeakerFrame(),
    *,
    yaw: float = 0.0,
    reach: tuple[float, float] = (0.30, 0.78),
    clearance: float = 0.015,
    gap: float = 0.03,
    drop: float = 0.005,
    grid: float = 0.01,
) -> NDArray[np.float64]:
    """``T_world_obj`` to set the object down at: ``footprint``'s orientation turned ``yaw``
    about vertical, its footprint centred on the spot, its lowest point ``drop`` above the support.

    ``references`` are the observed objects the destination names (two for
    "between"); ``scene_points_world`` everything observed above the table (leave
    out the held object's own points, or its old spot counts as taken).
    """
    _check_request(destination, footprint)
    P = _finite_points(scene_points_world)
    kind = destination.kind
    needs = _references_needed(destination, references)
    free_radius = footprint.radius + clearance

    if kind == "on" and needs:
        return _on_top_of(references[0], footprint, P, free_radius, yaw, drop, grid)

    spots = _spots(table, footprint.radius + 0.01, reach, grid)
    above = P[P[:, 2] > table.height + 0.01][:, :2]
    free = _free(spots, above, free_radius)
    where = destination.words or kind.replace("_", " ")
    if needs == 0:
        cost = _toward_speaker(spots, table, speaker, kind)
    elif kind == "between":
        ok, cost = _between(spots, references, footprint)
        free &= ok
    else:
        ok, cost = _beside(spots, references[0], footprint, speaker, kind, gap)
        free &= ok
    if not free.any():
        raise PlacementError(
            f"no free spot {where} for a {2000 * footprint.radius:.0f} mm wide object "
            f"({len(spots)} spots on the table searched, every matching one is taken or out of reach)",
            "clear some space there, or choose another place",
        )
    best = np.nonzero(free)[0][np.argmin(cost[free])]
    x, y = spots[best]
    return footprint.pose_at(x, y, table.height + drop, yaw)


def _finite_points(scene_points_world: NDArray | None) -> NDArray[np.float64]:
    P = np.zeros((0, 3)) if scene_points_world is None else np.asarray(scene_points_world, dtype=float).reshape(-1, 3)
    return P[np.all(np.isfinite(P), axis=1)]


def _check_request(destination: Destination, footprint: Footprint) -> None:
    if not isinstance(destination, Destination):
        raise PlacementError("no destination to place at", "say where, e.g. 'on the plate' or 'in front of me'")
    if not (footprint.radius > 0 and footprint.height > 0 and np.isfinite([footprint.radius, footprint.height]).all()):
        raise PlacementError(f"the object's footprint {footprint} is not a positive size", "pass Footprint.from_mesh(mesh)")


def _references_needed(destination: Destination, references: Sequence[PlaceReference]) -> int:
    """How many reference objects the destination names (0, 1 or 2); PlacementError when fewer were observed."""
    kind = destination.kind
    needs = 2 if kind == "between" else (1 if destination.reference is not None else 0)
    if len(references) < needs:
        what = destination.words or kind
        raise PlacementError(f"'{what}' names {needs} reference object(s), {len(references)} were found",
                             "make sure the reference object is in view")
    return needs


def _toward_speaker(spots: NDArray, table: TableExtent, speaker: SpeakerFrame, kind: str) -> NDArray[np.float64]:
    """Relative to the speaker: as far that way as the table and the reach allow (lower cost)."""
    word = _DIRECTION.get(kind, "front")  # "near me", "on the table", "给我": toward the speaker
    d = _direction(speaker, word)[:2]
    lateral = np.array([-d[1], d[0]])
    centre = np.array([np.mean(table.x_range), np.mean(table.y_range)])
    return -((spots - centre) @ d) + 0.3 * np.abs((spots - centre) @ lateral)  # and not off to one side


def _between(spots: NDArray, references: Sequence[PlaceReference],
             footprint: Footprint) -> tuple[NDArray[np.bool_], NDArray[np.float64]]:
    """(allowed, cost): on the segment between the two references, with room for the object, nearest its middle."""
    a, b = (np.asarray(r.center, float)[:2] for r in references[:2])
    ab = b - a
    s = ((spots - a) @ ab) / max(ab @ ab, 1e-9)
    foot = a + s[:, None] * ab
    lateral = np.linalg.norm(spots - foot, axis=1)
    room = min(np.linalg.norm(ab) / 2 - r.radius for r in references[:2])
    ok = (s > 0.0) & (s < 1.0) & (lateral < 0.05) & (room >= footprint.radius)
    return ok, np.linalg.norm(spots - (a + b) / 2, axis=1)


def _beside(spots: NDArray, ref: PlaceReference, footprint: Footprint, speaker: SpeakerFrame, kind: str,
            gap: float) -> tuple[NDArray[np.bool_], NDArray[np.float64]]:
    """(allowed, cost) for a spot on one side of the reference (left of, behind, ...) or near it."""
    c = np.asarray(ref.center, float)[:2]
    rel = spots - c
    dist = np.linalg.norm(rel, axis=1)
    ideal_r = ref.radius + footprint.radius + gap
    if kind in _DIRECTION:
        d = _direction(speaker, _DIRECTION[kind])[:2]
        ideal = c + d * ideal_r
        along = rel @ d
        # On that side: in front of the reference's edge and within 45 deg of the direction.
        ok = (along >= ref.radius + footprint.radius) & (along >= np.abs(rel @ np.array([-d[1], d[0]])))
        return ok, np.linalg.norm(spots - ideal, axis=1)
    # "near" / "next to"
    return (dist >= ref.radius + footprint.radius) & (dist <= ideal_r + 0.10), np.abs(dist - ideal_r)


def _on_top_of(ref: PlaceReference, footprint: Footprint, P: NDArray, free_radius: float, yaw: float, drop: float,
               grid: float) -> NDArray[np.float64]:
    """A spot on the reference's top surface (a plate, a book), inside its rim and clear of what is on it."""
    c = np.asarray(ref.center, float)[:2]
    room = ref.radius - 0.6 * footprint.radius  # the object may overhang a plate a little, not fall off it
    if room < 0:
        raise PlacementError(
            f"a {2000 * footprint.radius:.0f} mm wide object does not fit on the {ref.name} "
            f"({2000 * ref.radius:.0f} mm)", "put it next to it instead")
    r = np.arange(-room, room + 1e-9, grid)
    X, Y = np.meshgrid(r, r, indexing="ij")
    offsets = np.stack([X.ravel(), Y.ravel()], axis=1)
    offsets = offsets[np.linalg.norm(offsets, axis=1) <= room]
    spots = c + offsets
    on_it = P[(P[:, 2] > ref.top + 0.01) & (np.linalg.norm(P[:, :2] - c, axis=1) <= ref.radius + free_radius)]
    free = _free(spots, on_it[:, :2], free_radius)
    if not free.any():
        raise PlacementError(f"the {ref.name} has no free space left for the object", "clear it first, or put it next to it")
    best = np.nonzero(free)[0][np.argmin(np.linalg.norm(offsets[free], axis=1))]
    x, y = spots[best]
    return footprint.pose_at(x, y, ref.top + drop, yaw)
