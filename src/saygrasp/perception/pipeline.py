"""perceive(): one RGB-D view + a Command + the object library -> the target instance and its 6D pose.

The steps: points and the table plane (``points``, ``table``, ``denoise``), instance proposals
(``proposals``), their description and the split / join of proposals no object explains
(``observed``, ``split``), the decision (``decide``: matching, verification by registration,
the answer), and, when the named object is not seen, a second look at the proposals of its colour.
"""

from __future__ import annotations

import time
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.camera import RGBDFrame
from saygrasp.core.command import Command
from saygrasp.core.errors import PerceptionError
from saygrasp.core.spatial import SpeakerFrame
from saygrasp.perception.decide import View, colour_ok, decide, empty
from saygrasp.perception.denoise import NOISY_AT_1M, smooth_depth
from saygrasp.perception.observed import Observed, describe
from saygrasp.perception.options import PerceptionOptions
from saygrasp.perception.points import CloudImage, backproject
from saygrasp.perception.proposals import (
    GeometricSegmenter,
    SegmentationHints,
    build_proposals,
)
from saygrasp.perception.recognition import shape_tables
from saygrasp.perception.result import PerceptionResult, Proposal, TablePlane
from saygrasp.perception.split import join_appendages, split_unexplained
from saygrasp.perception.table import fit_table, object_mask
from saygrasp.perception.templates import ObjectTemplate, TemplateBank

if TYPE_CHECKING:  # for annotations only: perception needs no run-time import of the library module
    from saygrasp.objects.library import ObjectLibrary


def _library_key(library: ObjectLibrary) -> tuple:
    names = list(library.names())
    return tuple((n, str(getattr(library.get(n), "mesh_path", "")), getattr(library.get(n), "colours", ())) for n in names)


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


def perceive(
    frame: RGBDFrame,
    command: Command,
    library: ObjectLibrary | None,
    speaker: SpeakerFrame | None = None,
    options: PerceptionOptions | None = None,
    templates: TemplateBank | None = None,
) -> PerceptionResult:
    """Find the instance ``command`` means in ``frame`` and estimate its pose.

    Raises PerceptionError for unusable camera data or an empty library;
    returns status "not_found" / "ambiguous" (with the reason) when the view
    does not answer the command with confidence.
    """
    opt = options or PerceptionOptions()
    speaker = speaker or SpeakerFrame()
    rng = np.random.default_rng(opt.seed)
    timings: dict[str, float] = {}
    t0 = time.perf_counter()
    bank = templates or templates_for(library)
    timings["templates"] = time.perf_counter() - t0

    t = time.perf_counter()
    frame, cloud, table, on_table, heights, tall = _table_and_objects(frame, bank, rng, opt)
    scene_points = cloud.points_world[on_table]
    timings["points_table"] = time.perf_counter() - t

    t = time.perf_counter()
    proposals = _proposals(frame, cloud, on_table, heights, tall, command, opt)
    timings["proposals"] = time.perf_counter() - t
    if not proposals:
        return empty("not_found", "nothing stands on the table in this view", table, scene_points=scene_points, timings=timings)

    view = View(frame, cloud.points_cam[..., 2], table, scene_points, bank, command, speaker, rng, frame.T_world_cam[:3, 3],
                opt, timings, t0)
    t = time.perf_counter()
    # Shape tables once: the splitter needs them and matching reuses them.
    tpls = [bank[n] for n in bank.names()]
    proposals, observed, geo, colp = _split_and_join(view, proposals, tpls, cloud, heights)
    timings["describe_split"] = time.perf_counter() - t

    first = decide(view, proposals, allow_merge=True, tables=(observed, (geo, colp)))
    missing = first.status == "not_found" or bool(first.seen_colours)  # not seen as said
    if not missing or not opt.split_merged or not first.verdicts or not command.target.object_names:
        return first
    return _look_again(view, first, proposals, observed, geo, colp, tpls, cloud, heights)


def _table_and_objects(frame: RGBDFrame, bank: TemplateBank, rng: np.random.Generator, opt: PerceptionOptions
                       ) -> tuple[RGBDFrame, CloudImage, TablePlane, NDArray[np.bool_], NDArray[np.float64], NDArray[np.bool_]]:
    """The table plane and which pixels stand on it: (frame, its points, the table, on-table mask,
    heights above the table, pixels too tall for any library object). A noisy camera's frame
    comes back with its depth smoothed."""
    cloud = backproject(frame)
    table, inliers = fit_table(cloud, rng)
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


def _proposals(frame: RGBDFrame, cloud: CloudImage, on_table: NDArray[np.bool_], heights: NDArray[np.float64],
               tall: NDArray[np.bool_], command: Command, opt: PerceptionOptions) -> list[Proposal]:
    """Instance proposals, less anything at the robot's own base."""
    seg = opt.segmenter or GeometricSegmenter()
    hints = SegmentationHints(colours=command.target.colours)
    proposals = build_proposals(frame, cloud, on_table, heights, tall, seg, hints)
    if opt.robot_base_xy is not None:
        # The robot's own base stands on the table at its mounting point: nothing there is a target.
        base = np.asarray(opt.robot_base_xy, dtype=float)
        proposals = [p for p in proposals if np.linalg.norm(p.centroid_world[:2] - base) > opt.robot_base_radius_m]
    return proposals


def _split_and_join(v: View, proposals: list[Proposal], tpls: list[ObjectTemplate], cloud: CloudImage,
                    heights: NDArray[np.float64]) -> tuple[list[Proposal], list[Observed], NDArray[np.float64], NDArray[np.float64]]:
    """Describe the proposals, cut those no object explains along creases, join cut-off pieces."""
    opt, cam, normal = v.opt, v.camera_world, v.table.normal
    observed = [describe(p, v.rng, opt.match.max_pixels, cam, normal) for p in proposals]
    geo, colp = shape_tables(proposals, observed, tpls)
    if opt.split_merged:
        proposals, observed, geo, colp, _ = split_unexplained(
            proposals, observed, geo, colp, tpls, v.frame, cloud, heights, v.rng, normal, opt.match.max_pixels, opt.split)
    if opt.join_pieces:
        proposals, observed, geo, colp, _ = join_appendages(
            proposals, observed, geo, colp, tpls, v.rng, cam, normal, opt.match.max_pixels, opt.join)
    return proposals, observed, geo, colp


def _look_again(v: View, first: PerceptionResult, proposals: list[Proposal], observed: list[Observed],
                geo: NDArray[np.float64], colp: NDArray[np.float64], tpls: list[ObjectTemplate], cloud: CloudImage,
                heights: NDArray[np.float64]) -> PerceptionResult:
    """"I don't see the yellow sponge": it may touch something of its colour, the two making one
    region that passes for a third object, which the general split leaves alone. Look again at
    the proposals of the said colour, with the split rule for this question (split.TARGET_SPLIT);
    the answer stands only if the target is then found."""
    opt = v.opt
    t = time.perf_counter()
    again = split_unexplained(proposals, observed, geo, colp, tpls, v.frame, cloud, heights, v.rng, v.table.normal,
                              opt.match.max_pixels, opt.target_split,
                              consider=[colour_ok(x, v.command, opt.min_colour) for x in first.verdicts])
    v.timings["target_split"] = time.perf_counter() - t
    if again[4] == 0:
        return first
    second = decide(v, again[0], allow_merge=True, tables=(again[1], (again[2], again[3])))
    return first if second.status == "not_found" or second.seen_colours else second
