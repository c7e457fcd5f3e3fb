"""What perception knows about each library object, computed once from its CAD mesh and names.

For every object: surface samples with normals (for registration), its compact
box, the colours it may have (its listed colour names, else its default rgba),
its stable resting poses on a plane with, for each, the height and
footprint a camera would see (the shape descriptors of the geometric score),
and any spin axis: an upright line about which nearly all of the surface turns
onto itself (a mug's body), so that one small feature (the handle) alone fixes
the yaw and registration has to search the yaw finely about that line.
"""

from __future__ import annotations

import hashlib
import io
import logging
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import trimesh
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from saygrasp.core.colours import COLOURS
from saygrasp.core.errors import PerceptionError
from saygrasp.core.io import atomic_write_bytes, cache_root
from saygrasp.core.pose import OrientedBox
from saygrasp.core.transforms import rotvec_to_matrix
from saygrasp.objects.appearance import seen_weights, texture_colours
from saygrasp.objects.entry import ObjectEntry
from saygrasp.perception.bbox import min_area_rect, model_box
from saygrasp.perception.colour import SIGMA_LAB, canonical, distances
from saygrasp.perception.points import srgb_to_lab

if TYPE_CHECKING:  # for annotations only: building templates needs no run-time import of the library module
    from saygrasp.objects.library import ObjectLibrary

log = logging.getLogger(__name__)

# Shape histogram: how a camera at a given elevation sees the surface's normal tilts.
# Bins are centred on nz = -1, -0.75, ..., 0, ..., 1, so a vertical face (nz = 0) sits mid-bin.
# With a bin edge at nz = 0 a box's sides fell into one bin or its neighbour by the sign of a
# thousandth (a hair of tilt in the box or the fitted table), and the histogram match of a
# white box lying on its side dropped to 0.06 (its shape score to 0.12).
N_TILT_BINS = 9
ELEVATIONS = np.deg2rad(np.arange(0.0, 91.0, 5.0))


def tilt_bins(nz: NDArray[np.float64]) -> NDArray[np.int64]:
    return np.clip(np.rint((np.asarray(nz) + 1.0) * (N_TILT_BINS - 1) / 2.0).astype(int), 0, N_TILT_BINS - 1)


SMOOTH = 0.15  # share of each bin spread into each neighbour


def smooth_tilt_hist(hist: NDArray[np.float64]) -> NDArray[np.float64]:
    """Spread a share ``SMOOTH`` of each bin into each neighbour (along the last axis; mass kept).

    Observed normals scatter by a bin (noise, curvature, a cup's taper), so observed and
    expected histograms are both smoothed before they are compared.
    """
    h = np.asarray(hist, dtype=float)
    out = (1.0 - 2 * SMOOTH) * h
    out[..., 1:] += SMOOTH * h[..., :-1]
    out[..., :-1] += SMOOTH * h[..., 1:]
    out[..., 0] += SMOOTH * h[..., 0]
    out[..., -1] += SMOOTH * h[..., -1]
    return out


def tilt_histograms(normals_rest: NDArray[np.float64]) -> NDArray[np.float64]:
    """Expected pixel share of each normal-tilt bin, seen from each elevation, averaged over yaw.

    A surface element with normal n covers pixels in proportion to max(0, n . v)
    for the view direction v; averaged over the yaw of v this has the closed form
    (a * th + b * sin th) / pi with a = n_z sin(e), b = |n_xy| cos(e), th = arccos(-a / b).
    """
    nz = np.clip(normals_rest[:, 2], -1.0, 1.0)
    nxy = np.sqrt(1.0 - nz**2)
    bins = tilt_bins(nz)
    out = np.zeros((len(ELEVATIONS), N_TILT_BINS))
    for i, e in enumerate(ELEVATIONS):
        a, b = nz * np.sin(e), nxy * np.cos(e)
        with np.errstate(divide="ignore", invalid="ignore"):
            th = np.arccos(np.clip(np.where(b > 1e-9, -a / b, np.sign(-a) * 2), -1.0, 1.0))
        w = (a * th + b * np.sin(th)) / np.pi
        w = np.where(b > 1e-9, w, np.maximum(a, 0.0))
        h = np.bincount(bins, weights=np.maximum(w, 0.0), minlength=N_TILT_BINS)
        out[i] = h / max(h.sum(), 1e-12)
    return smooth_tilt_hist(out)


@dataclass(frozen=True)
class RestingPose:
    """The model standing on a plane: ``T_rest_model`` maps model points to a frame with z up from the plane."""

    T_rest_model: NDArray[np.float64]
    probability: float
    height: float
    footprint: NDArray[np.float64]  # (2,) long and short side of the smallest footprint rectangle, metres
    tilt_hist: NDArray[np.float64]  # (len(ELEVATIONS), N_TILT_BINS): expected pixel share per normal-tilt bin
    # Summed probability of the kept poses with this height and footprint (an upright bowl and an
    # upside-down one): what the height and footprint alone say, for the recognition prior.
    alike_probability: float = 0.0


@dataclass(frozen=True)
class SpinAxis:
    """A line in the model frame about which most of the surface turns onto itself (a mug's body).

    ``feature`` marks the surface samples that do not (a mug's handle): where they sit is
    all that tells the yaw about this axis.
    """

    point: NDArray[np.float64]  # (3,) model frame
    direction: NDArray[np.float64]  # (3,) unit, model frame
    share: float  # least share of the samples that land on the surface again, over the turns tried
    feature: NDArray[np.bool_]  # (N,) over ``ObjectTemplate.points``


# A spin axis needs this share of the surface to turn onto itself at every turn tried
# (measured: the mug's body 0.94; next best a flat book 0.69, boxes and fruit far below).
# Objects whose metadata already calls them round about the axis need no search.
SPIN_SHARE = 0.85
SPIN_TURNS_DEG = (60.0, 120.0, 180.0, 240.0, 300.0)


def _spin_axes(points: NDArray, normals: NDArray, resting: tuple[RestingPose, ...], symmetry: str) -> tuple[SpinAxis, ...]:
    """Spin axes among the resting poses' upright directions: nearly, but not fully, round objects."""
    if symmetry in ("sphere", "cylinder", "cylinder_flip") or len(points) < 50:
        return ()
    tree = cKDTree(points)
    tol = 1.5 * float(np.median(tree.query(points, k=2)[0][:, 1]))  # a sample spacing and a half
    out: list[SpinAxis] = []
    for rest in resting:
        up = rest.T_rest_model[:3, :3].T @ np.array([0.0, 0.0, 1.0])
        if any(abs(float(a.direction @ up)) > 0.99 for a in out):
            continue  # standing on its rim: the same line
        e1 = np.cross(up, [1.0, 0.0, 0.0] if abs(up[0]) < 0.9 else [0.0, 1.0, 0.0])
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(up, e1)
        xy = np.c_[points @ e1, points @ e2]
        # The axis: a circle fitted (Kasa, least squares) to the wall samples, trimmed of
        # samples off it (a handle is a minority of the wall).
        wall = np.abs(normals @ up) < 0.3
        sel = wall.copy()
        centre = xy.mean(axis=0)
        for _ in range(5):
            if sel.sum() < 10:
                break
            A = np.c_[2 * xy[sel], np.ones(int(sel.sum()))]
            sol, *_ = np.linalg.lstsq(A, (xy[sel] ** 2).sum(axis=1), rcond=None)
            centre = sol[:2]
            radius = np.sqrt(max(float(sol[2] + centre @ centre), 0.0))
            res = np.abs(np.linalg.norm(xy - centre, axis=1) - radius)
            sel = wall & (res < max(0.005, 2 * float(np.median(res[sel]))))
        p0 = centre[0] * e1 + centre[1] * e2
        on = np.stack([tree.query((points - p0) @ rotvec_to_matrix(np.radians(a) * up).T + p0)[0] < tol
                       for a in SPIN_TURNS_DEG])
        share = float(on.mean(axis=1).min())
        if SPIN_SHARE <= share < 0.99:
            out.append(SpinAxis(p0, up, share, on.mean(axis=0) < 0.5))
    return tuple(out)


@dataclass(frozen=True)
class ObjectTemplate:
    name: str
    category: str
    symmetry: str
    points: NDArray[np.float64]  # (N, 3) model frame
    normals: NDArray[np.float64]  # (N, 3)
    box: OrientedBox  # model frame
    colour_names: tuple[str, ...]
    colour_rgbs: NDArray[np.float64]  # (K, 3) sRGB in [0, 1]
    resting: tuple[RestingPose, ...]
    volume: float
    extents: NDArray[np.float64]  # (3,) sorted descending, of the compact box
    spin_axes: tuple[SpinAxis, ...] = ()
    # A textured object's look: the seen-area mean similarity of its surface to each named colour
    # (colour.NAMES order), as ``Observed.colour_sim`` is for a view; None for a plain-coloured object.
    colour_shares: NDArray[np.float64] | None = None


def texture_shares(entry: ObjectEntry, points: NDArray[np.float64], normals: NDArray[np.float64]) -> NDArray[np.float64]:
    """(C,) ``ObjectTemplate.colour_shares`` of a textured entry, from its texture at the template's points."""
    rgb = texture_colours(entry.visual_path, entry.texture_path)(points)
    sim = np.exp(-0.5 * (distances(srgb_to_lab(rgb)) / SIGMA_LAB) ** 2)
    seen = seen_weights(normals)
    return (sim * seen[:, None]).sum(axis=0) / max(float(seen.sum()), 1e-12)


# Top profile: the highest surface in each of these rings about the footprint centre (radius
# over the largest), what a camera above sees whatever the yaw. Two poses of the same height and
# footprint are one pose to the camera only if their profiles agree this well (a share of the height):
# an upright bowl (low in the middle, its rim high) and an upside-down one (a dome) differ by ~0.9 of
# it, a box on either of its faces by 0.
N_PROFILE_RINGS = 5
PROFILE_TOL = 0.25


def top_profile(points_rest: NDArray[np.float64]) -> NDArray[np.float64]:
    """(N_PROFILE_RINGS,) highest point per ring about the xy origin, over the pose's height (NaN: empty ring)."""
    r = np.linalg.norm(points_rest[:, :2], axis=1)
    ring = np.minimum((r / max(float(r.max()), 1e-9) * N_PROFILE_RINGS).astype(int), N_PROFILE_RINGS - 1)
    z = points_rest[:, 2] - points_rest[:, 2].min()
    top = np.full(N_PROFILE_RINGS, -np.inf)
    np.maximum.at(top, ring, z)
    top[~np.isfinite(top)] = np.nan
    return top / max(float(z.max()), 1e-9)


def _same_outline(height_a: float, footprint_a: NDArray, height_b: float, footprint_b: NDArray) -> bool:
    """Same height and footprint to within what the camera resolves (the grouping of resting poses)."""
    return abs(height_a - height_b) < 0.006 and bool(np.allclose(footprint_a, footprint_b, atol=0.008))


def _profiles_agree(a: NDArray, b: NDArray) -> bool:
    both = np.isfinite(a) & np.isfinite(b)
    return bool(both.any() and np.abs(a[both] - b[both]).max() < PROFILE_TOL)


def stable_poses(mesh: trimesh.Trimesh) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """trimesh's stable poses of ``mesh`` (4x4 transforms, probabilities), kept in the cache folder
    keyed by the mesh's content and trimesh's version: they depend on nothing else, and computing
    them is most of a library's template build (about 7 of 8 CPU-s for the built-ins, AMD EPYC)."""
    digest = hashlib.sha256(trimesh.__version__.encode())
    digest.update(np.ascontiguousarray(mesh.vertices, dtype=np.float64).tobytes())
    digest.update(np.ascontiguousarray(mesh.faces, dtype=np.int64).tobytes())
    path = cache_root() / "stable_poses" / f"{digest.hexdigest()}.npz"
    try:
        with np.load(path) as cached:
            return np.asarray(cached["Ts"], dtype=float), np.asarray(cached["probs"], dtype=float)
    except (OSError, KeyError, ValueError):  # not cached yet, or a damaged entry: compute it again
        pass
    Ts, probs = trimesh.poses.compute_stable_poses(mesh, n_samples=1, threshold=0.0)
    Ts, probs = np.asarray(Ts, dtype=float).reshape(-1, 4, 4), np.asarray(probs, dtype=float).reshape(-1)
    buffer = io.BytesIO()
    np.savez(buffer, Ts=Ts, probs=probs)
    try:
        atomic_write_bytes(path, buffer.getvalue())
    except OSError as err:  # a read-only home: no cache, the same poses
        log.debug("stable poses not cached at %s: %s", path, err)
    return Ts, probs


def _resting_poses(mesh: trimesh.Trimesh, points: NDArray, normals: NDArray, max_poses: int = 4,
                   min_probability: float = 0.08) -> tuple[RestingPose, ...]:
    """Distinct stable poses (grouped by what a camera above sees of them), most likely first.

    A can lying on its side is dozens of hull facets of the round side, each
    unlikely; grouped by what a camera sees they are one pose with their summed
    probability. What it sees: the height, the footprint and the top profile
    (``top_profile``): an upside-down bowl or cup has the height and footprint of an
    upright one but shows its closed bottom, not its open top, so it is a pose of its
    own (registered with only the upright one, its bottom read as a rim and the grasp
    closed on nothing). The library's own frame (standing on z = 0) is always kept.
    """
    poses: list[tuple[NDArray, float]] = [(np.eye(4), 0.0)]
    try:
        Ts, probs = stable_poses(mesh)
        order = np.argsort(probs)[::-1][:80]
        poses += [(np.asarray(Ts[i], dtype=float), float(probs[i])) for i in order]
    except Exception as err:  # a non-watertight mesh still has its default pose
        log.debug("stable poses failed for a mesh: %s", err)
    groups: list[list] = []  # [T, prob, height, footprint, profile]
    verts = np.asarray(mesh.vertices)
    for T, p in poses:
        v = verts @ T[:3, :3].T + T[:3, 3]
        centre, half, _ = min_area_rect(v[:, :2])
        T = T.copy()
        T[:3, 3] -= np.array([centre[0], centre[1], v[:, 2].min()])  # footprint centred, standing on z = 0
        height = float(v[:, 2].max() - v[:, 2].min())
        fp = np.sort(2 * half)[::-1]
        profile = top_profile(points @ T[:3, :3].T + T[:3, 3])
        for g in groups:
            if _same_outline(g[2], g[3], height, fp) and _profiles_agree(g[4], profile):
                g[1] += p
                break
        else:
            groups.append([T, p, height, fp, profile])
    default, rest = groups[0], sorted(groups[1:], key=lambda g: -g[1])
    keep = [default] + [g for g in rest if g[1] >= min_probability][: max_poses - 1]

    def alike(g: list) -> float:
        return float(sum(k[1] for k in keep if _same_outline(k[2], k[3], g[2], g[3])))

    return tuple(RestingPose(g[0], float(g[1]), g[2], g[3], tilt_histograms(normals @ g[0][:3, :3].T), alike(g))
                 for g in keep)


def build_template(name: str, entry: ObjectEntry, mesh: trimesh.Trimesh, n_points: int, rng: np.random.Generator) -> ObjectTemplate:
    pts, face = trimesh.sample.sample_surface_even(mesh, n_points, seed=int(rng.integers(2**31)))
    if len(pts) < n_points // 2:
        pts, face = trimesh.sample.sample_surface(mesh, n_points, seed=int(rng.integers(2**31)))
    normals = np.asarray(mesh.face_normals)[face]
    names = tuple(c for c in (canonical(x) for x in getattr(entry, "colours", ())) if c)
    rgbs = [COLOURS[c][:3] for c in names] or [tuple(getattr(entry, "rgba", (0.7, 0.7, 0.7, 1.0))[:3])]
    box = model_box(np.asarray(mesh.vertices))
    try:
        volume = float(abs(mesh.volume)) if mesh.is_watertight else float(mesh.convex_hull.volume)
    except Exception:
        volume = float(np.prod(2 * box.half_extents))
    points = np.asarray(pts, dtype=float)
    resting = _resting_poses(mesh, points, normals)
    symmetry = getattr(entry, "symmetry", "none")
    return ObjectTemplate(
        name=name,
        category=getattr(entry, "category", name),
        symmetry=symmetry,
        points=points,
        normals=normals,
        box=box,
        colour_names=names,
        colour_rgbs=np.asarray(rgbs, dtype=float),
        resting=resting,
        volume=volume,
        extents=np.sort(2 * box.half_extents)[::-1],
        spin_axes=_spin_axes(points, normals, resting, symmetry),
        colour_shares=texture_shares(entry, points, normals) if getattr(entry, "textured", False) else None,
    )


class TemplateBank:
    """Templates of every object in a library (build once, reuse for every view)."""

    def __init__(self, templates: dict[str, ObjectTemplate]):
        if not templates:
            raise PerceptionError("the object library is empty", "add at least one object (ObjectLibrary.builtin() has 27)")
        self.templates = templates

    @classmethod
    def from_library(cls, library: ObjectLibrary, n_points: int = 1500, seed: int = 0) -> TemplateBank:
        rng = np.random.default_rng(seed)
        names = list(library.names()) if hasattr(library, "names") else [e.name for e in library]
        if not names:
            raise PerceptionError("the object library is empty", "add at least one object (ObjectLibrary.builtin() has 27)")
        out = {}
        for name in names:
            entry = library.get(name)
            out[name] = build_template(name, entry, library.mesh(name), n_points, rng)
        return cls(out)

    def names(self) -> list[str]:
        return list(self.templates)

    def __getitem__(self, name: str) -> ObjectTemplate:
        return self.templates[name]

    def __len__(self) -> int:
        return len(self.templates)
