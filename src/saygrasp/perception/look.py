"""look(): the part of perception that needs no command, so it can run while the person still speaks.

One RGB-D view gives the table plane, the points standing on it and the instance proposals with
their descriptions (``Segmentation``). The segmentation depends on the command only through the
colours it names (``SegmentationHints``: a region of a named colour is cut from a touching one of
another colour), so a ``SceneLook`` keeps one segmentation per colour hint, made on first use and
kept; ``look(..., colours="seen")`` makes the unhinted one and one for each colour that covers
enough of the table's objects before any command exists.

One seeded generator runs through the table fit, a segmentation and the decision on it, as when
perception was one function: each segmentation starts from the generator's state after the table
fit, and the decision from the state its segmentation left (``Draws``). So a decision comes out the
same whether the look was made ahead, for several hints, or inside ``perceive``.
Thread-safe: a look made on a worker thread may be read by another (one lock per scene).
"""

from __future__ import annotations

import copy
import threading
import time
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Literal

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.camera import RGBDFrame
from saygrasp.core.errors import PerceptionError
from saygrasp.core.table_edge import TableEdge, remembered
from saygrasp.perception.colour import NAMES, canonical, classify_rgb8
from saygrasp.perception.denoise import NOISY_AT_1M, smooth_depth
from saygrasp.perception.join_colours import join_colour_cuts
from saygrasp.perception.observed import Observed, describe
from saygrasp.perception.options import PerceptionOptions
from saygrasp.perception.points import CloudImage, backproject
from saygrasp.perception.proposals import (
    GeometricSegmenter,
    SegmentationHints,
    build_proposals,
)
from saygrasp.perception.recognition import shape_tables
from saygrasp.perception.result import Proposal, TablePlane
from saygrasp.perception.split import join_appendages, split_unexplained
from saygrasp.perception.table import fit_table, object_mask
from saygrasp.perception.table_edges import seen_edges
from saygrasp.perception.templates import ObjectTemplate, TemplateBank

if TYPE_CHECKING:
    from saygrasp.objects.library import ObjectLibrary

# A colour is segmented for ahead of the command when at least this share of the on-table pixels has it.
SEEN_COLOUR_SHARE = 0.02

ColourKey = tuple[str, ...]  # canonical colour names, sorted: the segmentation's hints


@dataclass(frozen=True)
class Draws:
    """Where the seeded generator stood at one point of perception (a state to go on from)."""

    state: dict

    @staticmethod
    def of(rng: np.random.Generator) -> Draws:
        return Draws(copy.deepcopy(rng.bit_generator.state))

    def generator(self) -> np.random.Generator:
        """A generator that goes on from here (each caller gets its own)."""
        rng = np.random.default_rng()
        rng.bit_generator.state = copy.deepcopy(self.state)
        return rng


def colour_key(colours: tuple[str, ...] | list[str]) -> ColourKey:
    """The hints a segmentation for these said colours uses (unknown names dropped)."""
    return tuple(sorted({c for c in (canonical(x) for x in colours) if c}))


@dataclass(frozen=True)
class Segmentation:
    """The proposals of one view under one colour hint, described, split and joined; the shape tables."""

    proposals: list[Proposal]
    observed: list[Observed]
    geo: NDArray[np.float64]
    colp: NDArray[np.float64]
    seconds: float
    draws: Draws  # the generator after this segmentation: the decision on it goes on from here


@dataclass
class SceneLook:
    """One view made ready for any command: the table, the points on it, and segmentations by hint."""

    frame: RGBDFrame  # depth smoothed where the camera is noisy
    cloud: CloudImage
    table: TablePlane
    on_table: NDArray[np.bool_]
    heights: NDArray[np.float64]
    tall: NDArray[np.bool_]
    bank: TemplateBank
    opt: PerceptionOptions
    timings: dict[str, float]
    draws: Draws  # the generator after the table fit: every segmentation starts here
    _segmentations: dict[ColourKey, Segmentation] = field(default_factory=dict)
    _lock: threading.Lock = field(default_factory=threading.Lock)

    @property
    def scene_points(self) -> NDArray[np.float64]:
        return self.cloud.points_world[self.on_table]

    @property
    def camera_world(self) -> NDArray[np.float64]:
        return self.frame.T_world_cam[:3, 3]

    @property
    def templates(self) -> list[ObjectTemplate]:
        return [self.bank[n] for n in self.bank.names()]

    def segmentation(self, colours: ColourKey = ()) -> Segmentation:
        """The segmentation under these colour hints: made now unless made already."""
        with self._lock:
            found = self._segmentations.get(colours)
            if found is None:
                found = self._segmentations[colours] = self._segment(colours)
            return found

    def ready(self, colours: ColourKey) -> bool:
        with self._lock:
            return colours in self._segmentations

    def seen_colours(self) -> list[ColourKey]:
        """Single-colour hints worth segmenting for ahead: colours with a share of the on-table pixels."""
        if not self.on_table.any():
            return []
        cls = classify_rgb8(self.frame.rgb[self.on_table])
        share = np.bincount(cls, minlength=len(NAMES)) / len(cls)
        return [(NAMES[i],) for i in np.argsort(-share) if share[i] >= SEEN_COLOUR_SHARE]

    def _segment(self, colours: ColourKey) -> Segmentation:
        t = time.perf_counter()
        opt = self.opt
        seg = opt.segmenter or GeometricSegmenter()
        proposals = build_proposals(self.frame, self.cloud, self.on_table, self.heights, self.tall, seg,
                                    SegmentationHints(colours=colours))
        if opt.robot_base_xy is not None:
            # The robot's own base stands on the table at its mounting point: nothing there is a target.
            base = np.asarray(opt.robot_base_xy, dtype=float)
            proposals = [p for p in proposals if np.linalg.norm(p.centroid_world[:2] - base) > opt.robot_base_radius_m]
        rng = self.draws.generator()
        if not proposals:
            return Segmentation([], [], np.zeros((0, 0)), np.zeros((0, 0)), time.perf_counter() - t, Draws.of(rng))
        cam, normal, tpls = self.camera_world, self.table.normal, self.templates
        observed = [describe(p, rng, opt.match.max_pixels, cam, normal) for p in proposals]
        geo, colp = shape_tables(proposals, observed, tpls)
        if opt.join_colours:  # before the split: a joined object may still be two touching ones
            proposals, observed, geo, colp, _ = join_colour_cuts(
                proposals, observed, geo, colp, tpls, self.frame, self.cloud, self.heights, rng, normal,
                opt.match.max_pixels, opt.colour_join)
        if opt.split_merged:
            proposals, observed, geo, colp, _ = split_unexplained(
                proposals, observed, geo, colp, tpls, self.frame, self.cloud, self.heights, rng, normal,
                opt.match.max_pixels, opt.split)
        if opt.join_pieces:
            proposals, observed, geo, colp, _ = join_appendages(
                proposals, observed, geo, colp, tpls, rng, cam, normal, opt.match.max_pixels, opt.join)
        return Segmentation(proposals, observed, geo, colp, time.perf_counter() - t, Draws.of(rng))


def _library_key(library: ObjectLibrary) -> tuple:
    names = list(library.names())
    return tuple((n, str(getattr(library.get(n), "mesh_path", "")), getattr(library.get(n), "colours", ()),
                  str(getattr(library.get(n), "texture_path", ""))) for n in names)  # a new texture: a new look


# Templates depend only on the library's meshes and names; build them once per library content.
_BANKS: dict[tuple, TemplateBank] = {}


def templates_for(library: ObjectLibrary | None) -> TemplateBank:
    """The (cached) templates of a library; PerceptionError if it is empty."""
    if library is None or len(list(library.names())) == 0:
        raise PerceptionError("the object library is empty", "pass ObjectLibrary.builtin() or a folder of objects")
    key = _library_key(library)
    if key not in _BANKS:
        if len(_BANKS) > 8:
            _BANKS.clear()
        _BANKS[key] = TemplateBank.from_library(library)
    return _BANKS[key]


def look(frame: RGBDFrame, library: ObjectLibrary | None = None, options: PerceptionOptions | None = None,
         templates: TemplateBank | None = None, colours: Literal["none", "seen"] | list[ColourKey] = "none",
         known_edges: tuple[TableEdge, ...] = ()) -> SceneLook:
    """The command-free part of perception on one view.

    ``colours``: the segmentations to make now besides none made ("none"), the unhinted one and one
    per colour seen on the table ("seen": for a look made while the person speaks), or these hints.
    ``known_edges``: the table's edges seen in earlier views of it (``core.table_edge.remembered``).
    Raises PerceptionError for unusable camera data or an empty library."""
    opt = options or PerceptionOptions()
    t0 = time.perf_counter()
    bank = templates or templates_for(library)
    timings = {"templates": time.perf_counter() - t0}
    t = time.perf_counter()
    rng = np.random.default_rng(opt.seed)
    frame, cloud, table, on_table, heights, tall = _table_and_objects(frame, bank, rng, opt, known_edges)
    timings["points_table"] = time.perf_counter() - t
    scene = SceneLook(frame, cloud, table, on_table, heights, tall, bank, opt, timings, Draws.of(rng))
    wanted = [] if colours == "none" else ([(), *scene.seen_colours()] if colours == "seen" else list(colours))
    for key in wanted:
        scene.segmentation(key)
    return scene


def _table_and_objects(frame: RGBDFrame, bank: TemplateBank, rng: np.random.Generator, opt: PerceptionOptions,
                       known_edges: tuple[TableEdge, ...] = ()
                       ) -> tuple[RGBDFrame, CloudImage, TablePlane, NDArray[np.bool_], NDArray[np.float64], NDArray[np.bool_]]:
    """The table plane and which pixels stand on it: (frame, its points, the table, on-table mask,
    heights above the table, pixels too tall for any library object). A noisy camera's frame
    comes back with its depth smoothed."""
    cloud = backproject(frame)
    table, inliers = fit_table(cloud, rng)
    edges = seen_edges(table, inliers, cloud, frame)
    table = replace(table, edges=remembered(edges, known_edges) if known_edges else edges)
    if table.noise_at_1m > NOISY_AT_1M:
        # A real camera's depth: smooth it (edges kept). The table and its noise stay as measured on
        # the raw depth: smoothing lifts table pixels beside an object by up to the raw noise, so the
        # object floor must stay at the raw noise's 3 sigma.
        frame = replace(frame, depth=smooth_depth(frame.depth, table.noise_at_1m))
        cloud = backproject(frame)
    # Nothing in the library is taller than its tallest model: higher points are the arm or people.
    max_h = min(opt.max_object_height_m, 1.3 * max(max(r.height for r in t.resting) for t in bank.templates.values()) + 0.02)
    on_table, heights = object_mask(cloud, table, inliers, frame.rgb, min_height=opt.min_object_height_m, max_height=max_h)
    tall = cloud.valid & (np.nan_to_num(heights, nan=-1) >= max_h)
    return frame, cloud, table, on_table, heights, tall
