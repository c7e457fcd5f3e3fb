"""Sliding the named object, lying flat where no grasp from above fits it (a book, a plate, a cereal box on
its face, a phone in a pile), over a seen edge of the table, so that the next grasp can close across its
thickness where it overhangs (``grasp/edge.py``). Said before the arm moves; not tried when no grasp would
fit it there either (``grasp/after_slide.py``: a bowl upside down). Where no slide can start from where it
lies, it is first pushed to where one can (``reposition_for_slide``).

Planned from the view the object was refused in (its observed points, the rest of the scene, the table's
seen edges; ``grasp/slide.py`` chooses the push, ``robot/push.py`` plans and runs it). Nothing here reads
the simulator.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from saygrasp.app.actions import Action
from saygrasp.app.pipeline import Pipeline
from saygrasp.app.push_aside import PART_SHARE, run_push, seen_around
from saygrasp.app.set_aside import Announce, Move, words
from saygrasp.core.camera import RGBDFrame
from saygrasp.grasp.after_slide import grasp_after_slide
from saygrasp.grasp.placement import TableExtent
from saygrasp.grasp.slide import overhangs_already, pushes_toward_a_slide, slide_blockers, slide_candidates
from saygrasp.perception.grounding import UNKNOWN
from saygrasp.perception.result import PerceptionResult
from saygrasp.robot.driver import RobotDriver

REASON = "it lies flat"


def slide_blocker(pipeline: Pipeline, perception: PerceptionResult, candidates: list[int],
                  unknown: tuple[int, ...] | list[int] = ()
                  ) -> tuple[Move, NDArray[np.float64]] | None:
    """The neighbour (of the proposals ``candidates``, recognised, and ``unknown``, not recognised well
    enough to pick: its move is of ``UNKNOWN``, only pushed) in the way of the slide the target would get
    with nothing else on the table, and the points of that slide's way (where it must not be put down);
    None when none is in the way, or no slide would be possible anyway."""
    candidates = [*candidates, *unknown]
    table, target = perception.table, perception.target
    if table is None or target is None or not table.edges or not candidates:
        return None
    groups = [perception.proposals[i].points_world for i in candidates]
    order, way = slide_blockers(target.points_world, groups, table.edges, table.height, table.hull_xy,
                                pipeline.robot.gripper, pipeline.T_world_base[:2, 3])
    if not order:
        return None
    index = candidates[order[0]]
    verdict = next(v for v in perception.verdicts if v.proposal_index == index)
    name = UNKNOWN if index in unknown else verdict.best_object
    return Move(index, name, perception.proposals[index].centroid_world,
                f"it is in the way of the {words(perception.target_object)}, which I must slide to the table's edge"), way


def pointless_slide(pipeline: Pipeline, perception: PerceptionResult) -> str:
    """Why sliding the perceived target over its nearest seen edge could not end in a grasp (no grasp of the
    hand fits its model slid there: ``grasp_after_slide``), or "" when one would (or nothing is known to
    judge by: no pose, an object with no model, no edge; the slide itself then says what it can do)."""
    pose, table = perception.pose, perception.table
    if pose is None or pose.observed_mesh is not None or table is None or not table.edges:
        return ""
    err = grasp_after_slide(pose, pipeline.library.shape_of(pose), table.height, pipeline.robot.gripper,
                            table.edges)
    if err is None:
        return ""
    return (f"no grasp of my hand would fit the {words(pose.object_name)} even overhanging the table's edge "
            f"({err.problem.removeprefix('cannot grasp: ')})")


def slide_to_edge(pipeline: Pipeline, driver: RobotDriver, perception: PerceptionResult, frame: RGBDFrame,
                  announce: Announce) -> Action:
    """Slide the perceived target over a seen table edge. The action: done, refused (nothing moved: no edge
    seen, no clear way there, out of reach) or failed (the arm moved and the push did not go through)."""
    assert perception.target is not None
    move = Move(perception.target_index, perception.target_object, perception.target.centroid_world, REASON)
    refuse = lambda why: Action("slide", move.object_name, REASON, "refused", why)  # noqa: E731
    table = perception.table
    if table is None or not table.edges:
        return refuse("I do not see an edge of the table to slide it to")
    points = perception.target.points_world
    # The lower part of its side faces, a few mm outside the top's outline, is its own, not in the way
    # (a cereal box on its face was never slid: its front face, left out of the mask, blocked every slide).
    others = seen_around(perception, points)
    pushes = slide_candidates(points, others, table.edges, table.height, table.hull_xy, pipeline.robot.gripper,
                              pipeline.T_world_base[:2, 3])
    if not pushes:
        if overhangs_already(points, table.edges, pipeline.robot.gripper):
            return refuse(f"the {words(move.object_name)} overhangs the table's edge as far as it safely can, and "
                          "my hand still cannot take it there")
        return refuse(f"there is no clear way to slide the {words(move.object_name)} over the table's edge")
    return run_push(pipeline, driver, perception, frame, move, pushes,
                    lambda side: (f"the {words(move.object_name)} lies flat and my hand cannot take it from above; "
                                  f"I will slide it {side} until it overhangs the table's edge, and take it there"),
                    announce, kind="slide", back=True)  # the next view must see the edge, not the arm


def reposition_for_slide(pipeline: Pipeline, driver: RobotDriver, perception: PerceptionResult, frame: RGBDFrame,
                         announce: Announce) -> Action:
    """Push the perceived target, lying flat where no slide to the edge can start (its way there blocked by
    what cannot be moved, or the push would start or end out of reach), to where one can: a push it can make
    now (``grasp.push.push_candidates``, off its whole place, else half of it) after which a slide would be
    clear of everything seen. The action is a ``slide`` (it counts against the slides' bound); refused when no
    push leads to one."""
    assert perception.target is not None and perception.table is not None
    move = Move(perception.target_index, perception.target_object, perception.target.centroid_world, REASON)
    table, gripper, base = perception.table, pipeline.robot.gripper, pipeline.T_world_base[:2, 3]
    points = perception.target.points_world
    others = seen_around(perception, points)
    leads = pushes_toward_a_slide(points, others, TableExtent.from_plane(table), table.edges, gripper, base,
                                  shares=(1.0, PART_SHARE))
    if not leads:
        return Action("slide", move.object_name, REASON, "refused",
                      f"there is no clear way to slide the {words(move.object_name)} over the table's edge, "
                      "nor to push it where there would be one")
    return run_push(pipeline, driver, perception, frame, move, leads,
                    lambda side: (f"the {words(move.object_name)} lies flat and my hand cannot take it from above, "
                                  f"nor slide it to the table's edge from here; I will push it {side} first"),
                    announce, kind="slide", back=True)
