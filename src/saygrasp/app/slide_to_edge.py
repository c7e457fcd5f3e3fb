"""Sliding the named object, lying flat and wider than the hand opens every way across (a book, a plate, a
cereal box on its face), over a seen edge of the table, so that the next grasp can close across its
thickness where it overhangs (``grasp/edge.py``). Said before the arm moves.

Planned from the view the object was refused in (its observed points, the rest of the scene, the table's
seen edges; ``grasp/slide.py`` chooses the push, ``robot/push.py`` plans and runs it). Nothing here reads
the simulator.
"""

from __future__ import annotations

import numpy as np

from saygrasp.app.actions import Action
from saygrasp.app.pipeline import Pipeline
from saygrasp.app.push_aside import OWN, run_push, without
from saygrasp.app.set_aside import Announce, Move, words
from saygrasp.core.camera import RGBDFrame
from saygrasp.grasp.slide import slide_candidates
from saygrasp.perception.result import PerceptionResult
from saygrasp.robot.driver import RobotDriver

REASON = "it lies flat"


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
    others = without(np.asarray(perception.scene_points_world, float).reshape(-1, 3), points, OWN)
    pushes = slide_candidates(points, others, table.edges, table.height, table.hull_xy, pipeline.robot.gripper,
                              pipeline.T_world_base[:2, 3])
    if not pushes:
        return refuse(f"there is no clear way to slide the {words(move.object_name)} over the table's edge")
    return run_push(pipeline, driver, perception, frame, move, pushes,
                    lambda side: (f"the {words(move.object_name)} lies flat, too wide for my hand; I will slide it "
                                  f"{side} until it overhangs the table's edge, and take it there"),
                    announce, kind="slide", back=True)  # the next view must see the edge, not the arm
