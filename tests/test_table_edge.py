"""Seen table edges (perception/table_edges.py), the table beyond them (grasp/edge.py), grasps across the
thickness of an object that overhangs one, and slides toward one (grasp/slide.py)."""

from __future__ import annotations

import numpy as np
import pytest

from saygrasp.core.gripper import PANDA_HAND
from saygrasp.core.table_edge import TableEdge, corners, remembered
from saygrasp.grasp.edge import END_MARGIN, clear_of_table
from saygrasp.grasp.planner_boxes import hand_boxes
from saygrasp.grasp.slide import (
    COM_MARGIN,
    MAX_AIM_DEG,
    MAX_SHARE,
    MAX_STEP,
    aimed_overhang,
    overhangs_already,
    safe_overhang,
    slide_blockers,
    slide_candidates,
)
from saygrasp.grasp.push import hand_in_the_way, runs_into
from saygrasp.perception.points import backproject
from saygrasp.perception.table import fit_table, object_mask
from saygrasp.perception.table_edges import seen_edges
from saygrasp.sim import ground_truth
from saygrasp.sim.scene_file import parse_scene
from saygrasp.sim.world import World

# The default table: x in [-0.2, 0.9], y in [-0.6, 0.6]; its side edges' lines.
SIDES = {(0.0, 1.0): 0.6, (0.0, -1.0): 0.6, (-1.0, 0.0): 0.2, (1.0, 0.0): 0.9}
EDGE = TableEdge(np.array([-0.18, 0.6]), np.array([0.36, 0.6]), np.array([0.0, 1.0]), 0.0)
HULL = np.array([[-0.2, -0.6], [0.9, -0.6], [0.9, 0.6], [-0.2, 0.6]])
WRIST = (0.06, 0.16)


def _view(library, objects: str, move=None):
    """(frame, cloud, table, inliers, true object points) of the default camera, ``move(world)`` first."""
    with World.from_scene(parse_scene(f"robot: {{name: panda}}\nobjects: [{objects}]\n"), library, settle_s=0.3) as w:
        if move is not None:
            move(w)
        frame = w.render_rgbd()
        ids, names = ground_truth.segmentation(w)
    cloud = backproject(frame)
    table, inliers = fit_table(cloud, np.random.default_rng(0))
    target = [k for k, n in names.items() if n == "target"]
    true = cloud.points_world[ids == target[0]] if target else np.zeros((0, 3))
    return frame, cloud, table, inliers, true


def _on_true_side(edge: TableEdge) -> bool:
    for (nx, ny), offset in SIDES.items():
        n = np.array([nx, ny])
        if edge.outward @ n > 0.999:
            return bool(np.all(np.abs(np.array([edge.start @ n, edge.end @ n]) - offset) < 0.005))
    return False


def test_the_seen_edges_are_the_tables_own_and_the_image_border_is_none(library):
    frame, cloud, table, inliers, _ = _view(library, "{name: apple, colour: red, position: [0.5, 0.0]}")
    edges = seen_edges(table, inliers, cloud, frame)
    # The outline also ends where the image does (its far corners): no edge there.
    assert edges and all(_on_true_side(e) for e in edges), [(e.start, e.end) for e in edges]
    sides = {tuple(np.round(e.outward).astype(int)) for e in edges if e.length > 0.4}
    assert {(0, 1), (0, -1)} <= sides
    # The side edges meet the near edge (x = -0.2) at corners; their far ends are where the view ends.
    for e in edges:
        if abs(e.outward[1]) > 0.99 and e.length > 0.4:
            near_first = e.start[0] < e.end[0]
            assert (e.corner_at_start, e.corner_at_end) == (near_first, not near_first)
            assert abs(min(e.start[0], e.end[0]) + 0.2) < 0.005


def _overhang(world, beyond: float = 0.06, side: float = 1.0) -> None:
    """Slide the target along y until it reaches ``beyond`` past the +y edge (``side`` 1) or the -y one (-1)."""
    inst = world.instances["target"]
    adr = world.model.jnt_qposadr[world.model.body_jntadr[inst.body_id]]
    ids, names = ground_truth.segmentation(world)
    label = [k for k, n in names.items() if n == "target"][0]
    far = (side * backproject(world.render_rgbd()).points_world[ids == label][:, 1]).max()
    world.data.qpos[adr + 1] += side * (0.6 + beyond - far)
    world.settle(0.5)


BOOK = "{name: book, colour: red, instance: target, position: [0.15, 0.3]}"


def test_an_edge_hidden_by_an_overhanging_object_is_still_seen_and_the_overhang_is_the_object(library):
    frame, cloud, table, inliers, true = _view(library, BOOK, _overhang)
    assert true[:, 1].max() > 0.63  # the book reaches past the edge
    edges = seen_edges(table, inliers, cloud, frame)
    plus_y = [e for e in edges if e.outward[1] > 0.99]
    assert plus_y and _on_true_side(plus_y[0]) and plus_y[0].within(np.array([[0.15, 0.6]]))[0]
    from dataclasses import replace
    mask, _ = object_mask(cloud, replace(table, edges=edges), inliers, frame.rgb)
    seen = cloud.points_world[mask]
    past = true[:, 1] > 0.61
    assert (seen[:, 1] > 0.61).sum() >= 0.9 * past.sum() > 50  # the book's part past the edge is kept


def test_an_edge_runs_on_beside_the_object_that_hides_it_to_where_the_table_is_seen_reaching_it(library):
    """A book over the -y edge hides the view past it, and the outline stops being straight there: the
    stretch seen past ends before the book. The table is seen reaching the line beyond the book, so the
    edge goes on beside it (a slide or an edge grasp of the book may use it), and no further than the table."""
    frame, cloud, table, inliers, true = _view(library, "{name: book, colour: red, instance: target, position: [0.3, -0.45]}",
                                               lambda world: _overhang(world, 0.03, -1.0))
    assert true[:, 1].min() < -0.62  # over the edge
    minus_y = [e for e in seen_edges(table, inliers, cloud, frame) if e.outward[1] < -0.99]
    assert minus_y and _on_true_side(minus_y[0])
    edge = minus_y[0]
    middle = np.array([[0.5 * (true[:, 0].min() + true[:, 0].max()), -0.6]])
    assert edge.within(middle, END_MARGIN)[0]
    assert max(edge.start[0], edge.end[0]) < 0.9  # the table's own end


def _hand_pose(xyz, approach, closing) -> np.ndarray:
    z = np.asarray(approach, float) / np.linalg.norm(approach)
    y = np.asarray(closing, float) - (np.asarray(closing, float) @ z) * z
    y /= np.linalg.norm(y)
    T = np.eye(4)
    T[:3, :3] = np.column_stack([np.cross(y, z), y, z])
    T[:3, 3] = xyz
    return T


def test_a_hand_below_the_top_is_clear_only_past_the_seen_edge():
    along_edge = _hand_pose([0.25, 0.6 + 0.07, 0.015], [1.0, 0.0, -0.3], [0.0, 0.0, 1.0])  # closing vertically
    over_table = _hand_pose([0.25, 0.6 - 0.05, 0.015], [1.0, 0.0, -0.3], [0.0, 0.0, 1.0])
    past_the_end = _hand_pose([0.36 + END_MARGIN / 2, 0.65, 0.015], [1.0, 0.0, -0.3], [0.0, 0.0, 1.0])
    T = np.stack([along_edge, over_table, past_the_end])
    clear = clear_of_table(T, np.full(3, 0.04), PANDA_HAND, 0.05, WRIST, EDGE, 0.003)
    assert clear.tolist() == [True, False, False]


def test_the_table_test_never_misses_a_hand_part_in_the_table():
    # Random hands about the edge; a dense sampling of each hand box finds a point inside the table's
    # quarter-space (grown by the clearance) -> the test must say "not clear" (it may be stricter at corners).
    rng = np.random.default_rng(3)
    clearance, n = 0.003, 300
    T = np.empty((n, 4, 4))
    for k in range(n):
        a = rng.normal(size=3)
        a[2] = -abs(a[2])
        T[k] = _hand_pose([rng.uniform(0.0, 0.3), 0.6 + rng.uniform(-0.03, 0.12), rng.uniform(-0.02, 0.05)], a,
                          rng.normal(size=3))
    opening = np.full(n, 0.04)
    clear = clear_of_table(T, opening, PANDA_HAND, 0.05, WRIST, EDGE, clearance)
    centres, halves = hand_boxes(PANDA_HAND, opening, 0.05)
    g = np.linspace(-1.0, 1.0, 7)
    grid = np.stack(np.meshgrid(g, g, g, indexing="ij"), axis=-1).reshape(-1, 3)
    missed = 0
    for k in np.flatnonzero(clear):
        for b in range(3):
            local = centres[k, b] + grid * halves[k, b]
            world = local @ T[k, :3, :3].T + T[k, :3, 3]
            inside = (world[:, 1] <= 0.6 + clearance) & (world[:, 2] <= clearance)
            missed += int(inside.any())
    assert clear.sum() > 20 and missed == 0


def _footprint(cx, cy, sx=0.15, sy=0.22, h=0.03, step=0.005):
    xs, ys = np.arange(-sx / 2, sx / 2 + 1e-9, step), np.arange(-sy / 2, sy / 2 + 1e-9, step)
    X, Y = np.meshgrid(xs, ys)
    return np.column_stack([X.ravel() + cx, Y.ravel() + cy, np.full(X.size, h)])


def test_a_slide_goes_toward_the_nearest_seen_edge_in_steps_and_not_through_others():
    book = _footprint(0.15, 0.3)
    pushes = slide_candidates(book, np.zeros((0, 3)), (EDGE,), 0.0, HULL, PANDA_HAND)
    assert pushes
    p = pushes[0]
    assert p.direction[1] > np.cos(np.deg2rad(MAX_AIM_DEG))  # toward the +y edge
    assert p.travel <= MAX_STEP + PANDA_HAND.palm_half_extents[0] + 0.03  # one step at most
    # A can standing between the book and the edge: no slide.
    can = np.array([[0.15 + dx, 0.5 + dy, z] for dx in (-0.02, 0.0, 0.02) for dy in (-0.02, 0.0, 0.02) for z in (0.02, 0.08)])
    assert slide_candidates(book, can, (EDGE,), 0.0, HULL, PANDA_HAND) == []


def test_a_slide_stops_short_of_tipping_the_object_over():
    # Near the edge already: the last push leaves at most MAX_SHARE of its width past the edge, and its
    # middle COM_MARGIN inside it.
    book = _footprint(0.15, 0.6 - 0.075 + 0.01, sx=0.22, sy=0.15)
    pushes = slide_candidates(book, np.zeros((0, 3)), (EDGE,), 0.0, HULL, PANDA_HAND)
    assert pushes
    p = pushes[0]
    front_after = (book[:, :2] @ p.direction).max() + (p.end_centre[:2] - (book[:, :2].min(0) + book[:, :2].max(0)) / 2) @ p.direction
    assert front_after - 0.6 <= min(aimed_overhang(PANDA_HAND), MAX_SHARE * 0.15) + 1e-6
    assert front_after - 0.6 <= safe_overhang(PANDA_HAND, 0.15) + 1e-6 and p.end_centre[1] <= 0.6 - COM_MARGIN + 1e-6


SIDE = TableEdge(np.array([-0.185, 0.597]), np.array([0.36, 0.6]), np.array([0.0, 1.0]), 0.0)
NEAR = TableEdge(np.array([-0.2, 0.59]), np.array([-0.2, -0.59]), np.array([-1.0, 0.0]), 0.0)
FAR_SIDE = TableEdge(np.array([0.36, -0.6]), np.array([-0.1, -0.6]), np.array([0.0, -1.0]), 0.0)  # seen to 10 cm short


def test_two_seen_edges_that_meet_end_at_their_corner():
    side, near, far = corners((SIDE, NEAR, FAR_SIDE))
    assert (side.corner_at_start, side.corner_at_end) == (True, False)
    assert (near.corner_at_start, near.corner_at_end) == (True, False)  # its other end: 10 cm from FAR_SIDE's
    assert not (far.corner_at_start or far.corner_at_end)
    assert np.allclose(side.start, [-0.2, 0.597], atol=1e-3) and np.allclose(near.start, side.start, atol=1e-3)
    assert np.allclose(side.end, SIDE.end) and side.outward @ SIDE.outward == 1.0


def test_an_edge_an_object_now_hides_is_remembered_from_an_earlier_view():
    # This view sees the side edge only up to x = 0.12 (a book slid over it hides the rest from the camera);
    # an earlier one saw it to 0.36, and saw an edge this view does not see at all.
    now = (TableEdge(np.array([-0.2, 0.6]), np.array([0.12, 0.601]), np.array([0.0, 1.0]), 0.0), NEAR)
    back = TableEdge(np.array([0.9, -0.6]), np.array([0.9, 0.6]), np.array([1.0, 0.0]), 0.0)
    edges = remembered(now, (SIDE, back, FAR_SIDE))
    side = next(e for e in edges if e.outward[1] > 0.99)
    xs = sorted([side.start[0], side.end[0]])
    assert abs(xs[0] + 0.2) < 1e-3 and abs(xs[1] - 0.36) < 2e-3 and side.corner_at_start != side.corner_at_end
    assert any(np.allclose(e.start, back.start) for e in edges) and len(edges) == 4
    # An edge 3 cm off the line is another edge, not more of this one.
    other = TableEdge(np.array([0.0, 0.63]), np.array([0.3, 0.63]), np.array([0.0, 1.0]), 0.0)
    assert len(remembered(now, (other,))) == 3


def _in_boxes(point, boxes) -> bool:
    for centre, half, yaw in boxes:
        c, s = np.cos(yaw), np.sin(yaw)
        d = np.asarray(point, float) - centre
        local = np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1], d[2]])
        if np.all(np.abs(local) <= half):
            return True
    return False


def test_past_a_corner_the_hand_may_go_below_the_top():
    # A level hand along the +y edge toward +x, its wrist reaching back past the stretch's start at the corner.
    level = _hand_pose([0.12, 0.675, 0.035], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0])[None]
    side, _, _ = corners((SIDE, NEAR, FAR_SIDE))
    assert not clear_of_table(level, np.full(1, 0.08), PANDA_HAND, 0.1, WRIST, SIDE, 0.003)[0]  # the table may go on
    assert clear_of_table(level, np.full(1, 0.08), PANDA_HAND, 0.1, WRIST, side, 0.003)[0]
    # The planner's table: past the corner (beyond both lines) is free only when the corner is known.
    from saygrasp.robot.scene_spec import table_boxes

    past_corner = [-0.25, 0.65, -0.05]
    assert _in_boxes(past_corner, table_boxes(SIDE)) and not _in_boxes(past_corner, table_boxes(side))
    for inside in ([0.1, 0.5, -0.05], [-0.19, 0.59, -0.01]):  # the table itself, up to the corner
        assert _in_boxes(inside, table_boxes(side))
    assert not _in_boxes([0.1, 0.62, -0.05], table_boxes(side))  # past the edge


@pytest.mark.slow
def test_a_book_overhanging_a_seen_edge_is_lifted_across_its_thickness(library):
    from saygrasp.app.sim_run import Overrides, run_episode

    def prepare(world):
        _overhang(world)
        return Overrides(say="pick up the red book")

    scene = {"robot": {"name": "panda"}, "objects": [{"name": "book", "colour": "red", "instance": "target",
                                                      "position": [0.15, 0.3]}]}
    result = run_episode(scene, prepare=prepare, library=library)
    assert result.status == "success", result.reason
    assert result.plan is not None and result.plan.grasp.kind == "edge"


def test_a_flat_book_in_the_middle_is_refused_as_lying_flat_when_it_may_not_be_slid(library):
    from saygrasp.app.sim_run import run_episode

    scene = {"robot": {"name": "panda"}, "objects": [{"name": "book", "colour": "red", "position": [0.5, 0.0]}]}
    result = run_episode(scene, say="pick up the red book", library=library, slide_flat=False)
    assert result.status == "failed" and result.lies_flat and "lies flat" in result.reason
    assert [a.kind for a in result.actions] == ["grasp"]  # nothing moved


def test_what_stands_in_the_way_of_a_slide_is_named_and_its_way_kept_free():
    book = _footprint(0.15, 0.3)
    can = np.array([[0.15 + dx, 0.5 + dy, z] for dx in (-0.02, 0.0, 0.02) for dy in (-0.02, 0.0, 0.02)
                    for z in (0.02, 0.08)])
    apple = can + np.array([0.0, -0.6, 0.0])  # on the other side: not in the way
    order, way = slide_blockers(book, [apple, can], (EDGE,), 0.0, HULL, PANDA_HAND)
    assert order == [1]
    # The way reaches from the book to the edge, through where the can stands.
    assert way[:, 1].max() > 0.6 - 0.01 and np.min(np.linalg.norm(way[:, :2] - [0.15, 0.5], axis=1)) < 0.01


def test_a_neighbour_where_the_hand_comes_down_for_the_slide_stops_it_and_is_named_and_its_place_kept_free():
    # The book slides toward +y; the hand comes down behind it (-y side), where a can stands, clear of the
    # book's own way to the edge: the planner would refuse the slide (UR5e, flat_objects, plate among others).
    book = _footprint(0.15, 0.3)
    free = slide_candidates(book, np.zeros((0, 3)), (EDGE,), 0.0, HULL, PANDA_HAND)
    assert free
    start = free[0].start
    can = np.array([[start[0] + dx, start[1] - 0.03 + dy, z] for dx in (-0.02, 0.0, 0.02) for dy in (-0.02, 0.0, 0.02)
                    for z in (0.02, 0.08)])
    assert not runs_into(book[:, :2], can[:, :2], free[0].direction, MAX_STEP, np.zeros(len(can), bool))
    assert hand_in_the_way(free[0], can, PANDA_HAND).any()
    assert slide_candidates(book, can, (EDGE,), 0.0, HULL, PANDA_HAND) == []
    # Lower than the palm's underside and beside the fingers, a flat thing there is no obstacle.
    coaster = can[can[:, 2] < 0.05] + np.array([0.06, 0.0, 0.0])
    assert slide_candidates(book, coaster, (EDGE,), 0.0, HULL, PANDA_HAND)
    order, way = slide_blockers(book, [can], (EDGE,), 0.0, HULL, PANDA_HAND)
    assert order == [0]
    # Nothing is to be put down where the hand comes down either.
    assert np.min(np.linalg.norm(way[:, :2] - can[:, :2].mean(axis=0), axis=1)) < 0.01


def test_the_way_kept_free_for_a_slide_covers_the_later_pushes_hands_and_widens_as_the_object_strays():
    # A book far from the edge needs several pushes, each re-aimed from where the last left it, off its
    # middle to turn it: what is set aside just beside the first push's line can block a later one (the
    # third push ran into the apple set aside 0.14 m off the line: flat_objects, book among others).
    book = _footprint(0.15, -0.1)
    free = slide_candidates(book, np.zeros((0, 3)), (EDGE,), 0.0, HULL, PANDA_HAND)
    order, way = slide_blockers(book, [], (EDGE,), 0.0, HULL, PANDA_HAND)
    assert order == [] and free
    d, start = free[0].direction, free[0].start[:2]
    lateral = np.array([-d[1], d[0]])
    rel = way[:, :2] - start
    along, across = rel @ d, np.abs(rel @ lateral)
    palm = PANDA_HAND.palm_half_extents[1]
    near, far = along < 0.05, along > 0.5
    assert near.any() and far.any()
    # Wider than one palm from the start (the later hands start off the middle), and wider still far on.
    assert across[near].max() > palm + 0.03
    assert across[far].max() > across[near].max() + 0.5 * np.tan(np.radians(5.0))
    # but not without bound: beyond the palm, the turning band and the drift, nothing is kept
    assert across.max() < palm + 0.05 + 0.9 * np.tan(np.radians(15.0))


@pytest.mark.slow
def test_a_book_lying_flat_in_the_middle_is_slid_to_the_edge_and_lifted(library):
    from saygrasp.app.config import PipelineConfig
    from saygrasp.app.pipeline import Pipeline
    from saygrasp.app.sim_run import run_episode

    def pipeline(world):
        return Pipeline(library, world.robot, PipelineConfig(slide_flat=True), T_world_base=world.scene.robot.T_world_base)

    from saygrasp.eval.episode import GroundTruthJudge

    scene = {"robot": {"name": "panda"}, "objects": [{"name": "book", "colour": "red", "instance": "target",
                                                      "position": [0.5, 0.0], "yaw_deg": 20}]}
    judge = GroundTruthJudge("target")
    result = run_episode(scene, say="pick up the red book", library=library, pipeline_factory=pipeline, judge=judge)
    slides = [a for a in result.actions if a.kind == "slide"]
    assert result.status == "success", (result.reason, [a.sentence() for a in result.actions])
    assert slides and all(a.status == "done" for a in slides) and result.plan.grasp.kind == "edge"
    # Scored by ground truth: lifted, and the right object, though it was slid away from where it was first seen.
    assert judge.score.grasp_success and judge.score.right_instance


def test_a_flat_object_no_slide_can_start_from_is_first_pushed_to_where_one_can():
    # Beside the +y edge but well past the end of its seen stretch (to x = 0.36): a slide from here would be
    # aimed more than MAX_AIM_DEG off the edge's normal, or start out of reach.
    from saygrasp.grasp.placement import TableExtent
    from saygrasp.grasp.slide import pushes_toward_a_slide

    book = _footprint(0.5, 0.38)
    table = TableExtent(0.0, (-0.2, 0.9), (-0.6, 0.6), HULL)
    assert slide_candidates(book, np.zeros((0, 3)), (EDGE,), 0.0, HULL, PANDA_HAND) == []
    leads = pushes_toward_a_slide(book, np.zeros((0, 3)), table, (EDGE,), PANDA_HAND)
    assert leads and leads[0].direction[0] < -0.9  # toward the robot, beside the edge's seen stretch
    centre = 0.5 * (book[:, :2].min(axis=0) + book[:, :2].max(axis=0))
    for push in leads:
        moved = book + np.append(push.end_centre[:2] - centre, 0.0)
        assert slide_candidates(moved, np.zeros((0, 3)), (EDGE,), 0.0, HULL, PANDA_HAND)
    # A wall 3.5 cm behind it: no push toward the robot, and whatever leads elsewhere slides clear of the wall.
    wall = np.array([[x, y, z] for x in (0.38, 0.39) for y in np.arange(0.1, 0.6, 0.01) for z in (0.02, 0.08)])
    for push in pushes_toward_a_slide(book, wall, table, (EDGE,), PANDA_HAND):
        assert push.direction[0] > -0.5
        moved = book + np.append(push.end_centre[:2] - centre, 0.0)
        assert slide_candidates(moved, wall, (EDGE,), 0.0, HULL, PANDA_HAND)
    enclosed = np.vstack([wall, wall + [0.24, 0.0, 0.0],
                          [[x, y, z] for x in np.arange(0.38, 0.64, 0.01) for y in (0.23, 0.24, 0.53, 0.54) for z in (0.02, 0.08)]])
    assert pushes_toward_a_slide(book, enclosed, table, (EDGE,), PANDA_HAND) == []


AMONG_OTHERS = [{"name": "apple", "colour": "green", "position": [0.40, -0.22]},
                {"name": "can", "colour": "red", "position": [0.62, 0.22]},
                {"name": "mug", "colour": "white", "position": [0.36, 0.20], "yaw_deg": 90}]


@pytest.mark.slow
@pytest.mark.parametrize("robot, target, say", [
    ("panda", {"name": "book", "colour": "red", "position": [0.5, 0.0], "yaw_deg": 20}, "pick up the red book"),
    ("ur5e", {"name": "cereal_box", "colour": "yellow", "position": [0.5, 0.0], "quat_wxyz": [0.7071068, 0.7071068, 0, 0]},
     "pick up the yellow cereal box")])
def test_a_flat_target_among_others_is_slid_past_what_is_moved_out_of_its_way_and_lifted(library, robot, target, say):
    # flat_objects: the book's slide to the side edge takes four pushes, past three objects set aside
    # beside its way (the first ones were put down where a later push's hand went); the cereal box's
    # slide is blocked by the apple half hidden against it, which recognition does not know.
    from saygrasp.app.config import PipelineConfig
    from saygrasp.app.pipeline import Pipeline
    from saygrasp.app.sim_run import run_episode
    from saygrasp.eval.episode import GroundTruthJudge

    def pipeline(world):
        return Pipeline(library, world.robot, PipelineConfig(slide_flat=True), T_world_base=world.scene.robot.T_world_base)

    scene = {"robot": {"name": robot}, "objects": [{**target, "instance": "target"}, *AMONG_OTHERS]}
    judge = GroundTruthJudge("target")
    result = run_episode(scene, say=say, library=library, pipeline_factory=pipeline, judge=judge)
    done = [a.kind for a in result.actions if a.status == "done" and a.kind != "look"]
    assert result.status == "success", (result.reason, [a.sentence() for a in result.actions])
    assert done.count("slide") >= 2 and done.count("set_aside") + done.count("push") >= 1, done
    assert judge.score.grasp_success and judge.score.right_instance


@pytest.mark.slow
def test_a_book_slid_to_where_it_hides_the_edge_from_the_camera_is_still_taken_there(library):
    # Square to the edge from the start, the book is slid to x = 0.17-0.32 m, and from there it hides the
    # side edge beyond x = 0.12 from the camera: only the earlier views saw the edge beside it.
    from saygrasp.app.sim_run import run_episode
    from saygrasp.eval.episode import GroundTruthJudge

    scene = {"robot": {"name": "panda"}, "objects": [{"name": "book", "colour": "red", "instance": "target",
                                                      "position": [0.5, 0.0]}]}
    judge = GroundTruthJudge("target")
    result = run_episode(scene, say="pick up the red book", library=library, judge=judge)
    assert result.status == "success", (result.reason, [a.sentence() for a in result.actions])
    assert any(a.kind == "slide" for a in result.actions) and result.plan.grasp.kind == "edge"
    assert judge.score.grasp_success and judge.score.right_instance


def test_an_object_overhanging_as_far_as_is_safe_is_not_slid_further():
    width = 0.15
    safe = safe_overhang(PANDA_HAND, width)  # less than the Panda's aimed_overhang for a 15 cm book
    at_limit = _footprint(0.15, 0.6 + safe - width / 2, sx=0.22, sy=width)
    assert overhangs_already(at_limit, (EDGE,), PANDA_HAND)
    assert slide_candidates(at_limit, np.zeros((0, 3)), (EDGE,), 0.0, HULL, PANDA_HAND) == []
    short = _footprint(0.15, 0.6 + 0.01 - width / 2, sx=0.22, sy=width)
    assert not overhangs_already(short, (EDGE,), PANDA_HAND)
    assert slide_candidates(short, np.zeros((0, 3)), (EDGE,), 0.0, HULL, PANDA_HAND)


@pytest.mark.parametrize("size_mm, counts, slid", [
    ((71, 147, 8), {"hits_table": 3100, "too_wide": 90}, True),  # a phone: narrower than the stroke, no top grasp
    ((156, 230, 30), {"hits_table": 2000, "too_wide": 600}, True),  # a book: wider than the stroke every way
    ((66, 66, 120), {"hits_table": 10, "too_wide": 50}, False),  # standing: its sides are in reach, not an edge's
    ((150, 150, 90), {"hits_table": 100, "too_wide": 900}, False),  # thicker than the hand opens
])
def test_what_no_grasp_from_above_fits_is_slid_when_it_lies_flat_and_its_thickness_fits(size_mm, counts, slid):
    from types import SimpleNamespace

    from saygrasp.core.pose import OrientedBox
    from saygrasp.grasp.blockers import LiesFlat
    from saygrasp.grasp.options import GraspOptions
    from saygrasp.grasp.plan import _refusal

    half = np.array(size_mm, dtype=float) / 2000.0
    box = OrientedBox(np.array([0.5, 0.0, half[2]]), np.eye(3), half)
    scene = SimpleNamespace(box=box, gripper=PANDA_HAND, options=GraspOptions(), table_height=0.0)
    err = _refusal("thing", scene, counts, [])
    assert isinstance(err, LiesFlat) is slid, err


def test_a_bowl_upside_down_is_not_slid_no_grasp_would_fit_it_over_the_edge(library):
    # A dome has no grasp across an overhang: sliding it would only carry it toward the floor.
    from saygrasp.app.sim_run import run_episode

    scene = {"robot": {"name": "panda"}, "objects": [{"name": "bowl", "colour": "blue", "instance": "target",
                                                      "position": [0.5, 0.0], "quat_wxyz": [0, 1, 0, 0]}]}
    result = run_episode(scene, say="pick up the blue bowl", library=library)
    assert result.status == "failed" and result.lies_flat
    slides = [a for a in result.actions if a.kind == "slide"]
    assert [a.status for a in slides] == ["refused"] and "even overhanging the table's edge" in slides[0].detail
    assert {a.kind for a in result.actions} == {"grasp", "slide"}  # nothing set aside to make way either


@pytest.mark.parametrize("name, upside_down, fits", [("book", False, True), ("plate", False, True),
                                                     ("phone", False, True), ("bowl", True, False)])
def test_the_model_slid_over_the_edge_is_asked_for_a_grasp_before_the_arm_slides_it(library, name, upside_down, fits):
    from saygrasp.core.pose import ObjectPose, OrientedBox
    from saygrasp.grasp.after_slide import grasp_after_slide, slid_pose
    from saygrasp.grasp.slide import safe_overhang

    mesh = library.mesh(name)
    T = np.eye(4)
    T[:3, :3] = np.diag([1.0, -1.0, -1.0]) if upside_down else np.eye(3)
    V = mesh.vertices @ T[:3, :3].T
    T[:3, 3] = [0.25, 0.3, -V[:, 2].min()]
    lo, hi = V.min(axis=0) + T[:3, 3], V.max(axis=0) + T[:3, 3]
    pose = ObjectPose(name, T, OrientedBox(0.5 * (lo + hi), np.eye(3), 0.5 * (hi - lo)), 1.0, 0.001)
    moved = slid_pose(T, np.asarray(mesh.vertices), (EDGE,), PANDA_HAND)
    past = EDGE.beyond((mesh.vertices @ moved[:3, :3].T + moved[:3, 3])[:, :2])
    across = float(np.ptp((mesh.vertices @ moved[:3, :3].T)[:, 1]))
    assert past.max() == pytest.approx(safe_overhang(PANDA_HAND, across), abs=1e-6)  # as far as a slide takes it
    assert (grasp_after_slide(pose, mesh, 0.0, PANDA_HAND, (EDGE,)) is None) is fits


def test_the_lower_part_of_its_own_side_face_does_not_stop_a_slide():
    # The mask holds a box's top; the camera also sees its front face (toward the edge) 3 mm outside the
    # top's outline, lower down. That face is the box's own column, not a neighbour in the slide's way.
    from saygrasp.app.push_aside import own_column, without

    top = _footprint(0.15, 0.35, sx=0.19, sy=0.19, h=0.07)
    xs = np.arange(0.06, 0.24, 0.005)
    face = np.array([[x, 0.35 + 0.095 + 0.003, z] for x in xs for z in (0.02, 0.035, 0.05)])
    scene = np.vstack([top, face])
    assert slide_candidates(top, without(scene, top), (EDGE,), 0.0, HULL, PANDA_HAND) == []  # the face alone stops it
    assert slide_candidates(top, without(scene, own_column(top, scene)), (EDGE,), 0.0, HULL, PANDA_HAND)
    # A can standing 5 cm in front of the box is still in the way.
    can = np.array([[0.15 + dx, 0.5 + dy, z] for dx in (-0.02, 0.0, 0.02) for dy in (-0.02, 0.0, 0.02) for z in (0.02, 0.08)])
    scene = np.vstack([scene, can])
    assert slide_candidates(top, without(scene, own_column(top, scene)), (EDGE,), 0.0, HULL, PANDA_HAND) == []
