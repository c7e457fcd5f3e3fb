"""perceive(): one RGB-D view + a Command + the object library -> the target instance and its 6D pose.

The steps: the command-free look (``look``: points and the table plane, instance proposals, their
description and the split / join of proposals no object explains, per colour hint), which may have
been made while the command was still being said; the decision (``decide``: matching, verification
by registration, the answer), and, when the named object is not seen, a second look at the
proposals of its colour.
"""

from __future__ import annotations

import time
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.camera import RGBDFrame
from saygrasp.core.command import Command
from saygrasp.core.spatial import SpeakerFrame
from saygrasp.perception.decide import View, colour_ok, decide, empty
from saygrasp.perception.look import SceneLook, colour_key, look
from saygrasp.perception.observed import Observed
from saygrasp.perception.options import PerceptionOptions
from saygrasp.perception.points import CloudImage
from saygrasp.perception.result import PerceptionResult, Proposal
from saygrasp.perception.split import split_unexplained
from saygrasp.perception.templates import ObjectTemplate, TemplateBank

if TYPE_CHECKING:  # for annotations only: perception needs no run-time import of the library module
    from saygrasp.objects.library import ObjectLibrary


def perceive(
    frame: RGBDFrame,
    command: Command,
    library: ObjectLibrary | None,
    speaker: SpeakerFrame | None = None,
    options: PerceptionOptions | None = None,
    templates: TemplateBank | None = None,
    scene: SceneLook | None = None,
) -> PerceptionResult:
    """Find the instance ``command`` means in ``frame`` and estimate its pose.

    ``scene``: the view's ``look`` made ahead (while the command was being said); its segmentation for
    the command's colours is made now if it was not, and the answer is the same as without it.
    Raises PerceptionError for unusable camera data or an empty library;
    returns status "not_found" / "ambiguous" (with the reason) when the view
    does not answer the command with confidence.
    """
    opt = options or (scene.opt if scene is not None else PerceptionOptions())
    speaker = speaker or SpeakerFrame()
    t0 = time.perf_counter()
    if scene is None:
        scene = look(frame, library, opt, templates)
        timings = dict(scene.timings)
    else:
        timings = {"templates": 0.0, "points_table": 0.0, "looked_ahead": 1.0}
    key = colour_key(command.target.colours)
    t = time.perf_counter()
    made = scene.ready(key)
    seg = scene.segmentation(key)
    # Time spent here (0 when the look made it ahead); the segmentation's own cost is kept beside it.
    timings["proposals"] = 0.0 if made else time.perf_counter() - t
    timings["segmentation_cost"] = seg.seconds
    if not seg.proposals:
        return empty("not_found", "nothing stands on the table in this view", scene.table,
                     scene_points=scene.scene_points, timings=timings)

    view = View(scene.frame, scene.cloud.points_cam[..., 2], scene.table, scene.scene_points, scene.bank, command,
                speaker, seg.draws.generator(), scene.camera_world, opt, timings, t0)
    proposals, observed, geo, colp = list(seg.proposals), list(seg.observed), seg.geo, seg.colp
    first = decide(view, proposals, allow_merge=True, tables=(observed, (geo, colp)))
    missing = first.status == "not_found" or bool(first.seen_colours)  # not seen as said
    if not missing or not opt.split_merged or not first.verdicts or not command.target.object_names:
        return first
    return _look_again(view, first, proposals, observed, geo, colp, scene.templates, scene.cloud, scene.heights)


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
