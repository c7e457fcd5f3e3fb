"""plan_grasps over the built-in library in several resting poses, checked by an independent
verifier (dense mesh samples and the GripperGeometry boxes directly), plus scene collisions."""

import re

import numpy as np
import pytest
import trimesh

from saygrasp.core.errors import GraspError
from saygrasp.grasp import GraspOptions, plan_grasps
from saygrasp.grasp.antipodal import sample_surface
from saygrasp.grasp.search import looks_reachable
from saygrasp.grasp.synthetic import STANDIN_SHAPES, object_pose, observed_points, resting_poses
from saygrasp.core.gripper import PANDA_HAND, ROBOTIQ_2F85

POSES = ("upright", "rotated", "lying_x", "lying_y")

# Physically ungraspable for a parallel gripper from a table (each gets its own message):
# wide_box is wider than 85 mm every way by design; a book, a plate and a cereal box lying flat
# are wider than any stroke in every horizontal direction and too flat to pinch without a finger
# under them (they need a push to the table edge). (Flat scissors are 8 mm high at the rings:
# graspable there, with the fingertips 3 mm off the table.)
UNGRASPABLE = {
    ("wide_box", p): "at its narrowest" for p in POSES
} | {
    ("book", "upright"): "lies flat", ("book", "rotated"): "lies flat",
    ("plate", "upright"): "lies flat", ("plate", "rotated"): "lies flat",
    ("cereal_box", "lying_x"): "lies flat",
}


def verify(grasp, mesh, T_world_obj, gripper, table_height, obstacles=None, margin=GraspOptions().width_margin,
           rng_seed=7, table_clearance=0.0):
    """Independent check of one grasp: returns a list of problems (empty = fine)."""
    rng = np.random.default_rng(rng_seed)
    p, _ = sample_surface(np.asarray(mesh.vertices), np.asarray(mesh.faces), 12000, rng)
    p = p @ T_world_obj[:3, :3].T + T_world_obj[:3, 3]
    T = grasp.T_world_tcp
    R, t = T[:3, :3], T[:3, 3]
    problems = []
    if abs(np.linalg.det(R) - 1) > 1e-6 or np.abs(R.T @ R - np.eye(3)).max() > 1e-6:
        problems.append("not a rotation")
    local = (p - t) @ R
    boxes = gripper.finger_boxes(grasp.opening) + [gripper.palm_box()]
    shrink = 0.001  # sampling noise
    for centre, half in boxes:
        lo = centre - half + shrink
        hi = centre + half - shrink
        lo[2] -= grasp.pregrasp_distance  # the hand travels in from the pre-grasp pose
        if np.all((local >= lo) & (local <= hi), axis=1).any():
            problems.append("hand hits the object")
        corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
        if (corners @ R.T + t)[:, 2].min() < table_height + table_clearance:
            problems.append("hand below the table top")
        if obstacles is not None and len(obstacles):
            q = (obstacles - t) @ R
            if np.all((q >= lo - shrink) & (q <= hi + shrink), axis=1).any():
                problems.append("hand hits an obstacle")
    hw, z_hi = gripper.finger_width / 2, gripper.pad_depth / 2
    col = (np.abs(local[:, 0]) <= hw) & (local[:, 2] <= z_hi) & (local[:, 2] >= z_hi - gripper.finger_length)
    col &= np.abs(local[:, 1]) <= grasp.opening / 2
    if not col.any():
        problems.append("nothing between the fingers")
        return problems
    width = np.ptp(local[col, 1])
    if width > gripper.max_opening - margin + 0.001:
        problems.append(f"closing width {width * 1000:.1f} mm over the limit")
    pad = col & (np.abs(local[:, 2]) <= gripper.pad_depth / 2)
    y = local[:, 1]
    for side in (1, -1):
        extreme = (side * y[col]).max()
        if not (pad & (side * y >= extreme - 0.003)).any():
            problems.append(f"no pad contact on the {'+' if side > 0 else '-'}y side")
    return problems


def _sweep(library, gripper, names, strategy="full"):
    rng = np.random.default_rng(0)
    results = {}
    for name in names:
        mesh = library.mesh(name)
        for pose_name, T in resting_poses(mesh).items():
            pose = object_pose(name, mesh, T)
            pts = observed_points(mesh, T, rng)
            try:
                plan = plan_grasps(pose, mesh, pts, 0.0, gripper, strategy=strategy, rng=np.random.default_rng(1))
            except GraspError as err:
                results[(name, pose_name)] = err
                continue
            results[(name, pose_name)] = (plan, mesh, T)
    return results


def test_every_library_object_and_pose_gets_a_verified_grasp_panda(library):
    results = _sweep(library, PANDA_HAND, library.names())
    bad, times = [], []
    for key, res in results.items():
        if key in UNGRASPABLE:
            if not isinstance(res, GraspError):
                bad.append(f"{key}: expected 'cannot grasp', got {len(res[0].candidates)} grasps")
            elif not (res.problem.startswith(f"cannot grasp: {key[0]} ") and UNGRASPABLE[key] in res.problem):
                bad.append(f"{key}: unexpected reason {res.problem!r}")
            elif UNGRASPABLE[key] == "lies flat" and "table edge" not in res.fix:
                bad.append(f"{key}: a flat object's fix should say how to make it graspable, got {res.fix!r}")
            continue
        if isinstance(res, GraspError):
            bad.append(f"{key}: {res.problem}")
            continue
        plan, mesh, T = res
        times.append(plan.timings["total"])
        problems = verify(plan.best, mesh, T, PANDA_HAND, 0.0)
        if problems:
            bad.append(f"{key} best ({plan.best.kind}): {problems}")
        # Best first among the grasps whose wrist looks within reach of the base, then the rest.
        near = looks_reachable(np.array([g.T_world_tcp for g in plan.candidates]), GraspOptions())
        assert not (~near[:-1] & near[1:]).any()
        for block in (near, ~near):
            scores = [g.score for g, b in zip(plan.candidates, block) if b]
            assert scores == sorted(scores, reverse=True)
    assert not bad, "\n".join(bad)
    # Selection time: the target is ~50 ms on an idle machine; CI machines are shared, so allow 3x.
    assert np.median(times) < 0.15, f"median {np.median(times) * 1000:.0f} ms"


def test_all_returned_candidates_pass_the_verifier_ur5e_gripper(library):
    names = [n for n in ("mug", "bottle", "pen", "toy_figure", "ball_large", "can") if n in library]
    results = _sweep(library, ROBOTIQ_2F85, names)
    bad = []
    for key, res in results.items():
        if isinstance(res, GraspError):
            # (A mug lying on its side, rim facing sideways, used to be a known gap here: the
            # 2F-85's wider palm found no pinch on it. The rim family pinches its wall at the mouth.)
            bad.append(f"{key}: {res.problem}")
            continue
        plan, mesh, T = res
        for i, g in enumerate(plan.candidates[:8]):
            problems = verify(g, mesh, T, ROBOTIQ_2F85, 0.0)
            if problems:
                bad.append(f"{key} #{i} ({g.kind}): {problems}")
    assert not bad, "\n".join(bad)


def test_full_strategy_grasps_what_the_box_grasp_misses(library):
    """The issue's list: a mug (wider than the gripper across its body,
    held by rim or handle), a thin pen lying down (the box centre puts the fingers into the table)."""
    for name, pose_name, box_failure in (
        ("mug", "upright", "too wide"),
        # (ball_large, 75.8 mm, left the list with the 4 mm width margin: its box grasp now leaves
        # 2.1 mm a side, which the independent verifier accepts; the checks still prefer a chord
        # a little above the equator, outside their sampling margin.)
        ("pen", "upright", "hits_table"),
        ("marker", "lying_x", "hits_table"),
    ):
        mesh = library.mesh(name)
        T = resting_poses(mesh)[pose_name]
        pose = object_pose(name, mesh, T)
        pts = observed_points(mesh, T, np.random.default_rng(2))
        if box_failure == "too wide":
            with pytest.raises(GraspError, match="WSGS box grasp closes"):
                plan_grasps(pose, mesh, pts, 0.0, PANDA_HAND, strategy="wsgs_box")
        else:
            box = plan_grasps(pose, mesh, pts, 0.0, PANDA_HAND, strategy="wsgs_box")
            assert box.box_check == box_failure
            assert verify(box.best, mesh, T, PANDA_HAND, 0.0, table_clearance=0.0025), "the verifier should agree"
        full = plan_grasps(pose, mesh, pts, 0.0, PANDA_HAND)
        assert not verify(full.best, mesh, T, PANDA_HAND, 0.0), name


def test_small_legs_are_not_grasped_the_body_is():
    mesh = STANDIN_SHAPES["toy_figure"]()  # a 'sheep': body on four 8 mm legs
    T = resting_poses(mesh)["upright"]
    plan = plan_grasps(object_pose("toy_figure", mesh, T), mesh, None, 0.0, PANDA_HAND)
    for g in plan.candidates:
        contact_z = g.T_world_tcp[2, 3]
        assert contact_z > 0.028, "a grasp on the legs"  # legs are below 30 mm
        assert not verify(g, mesh, T, PANDA_HAND, 0.0)


def test_scene_points_next_to_the_object_block_grasps_from_that_side():
    mesh = STANDIN_SHAPES["bottle"]()
    T = resting_poses(mesh)["upright"]
    pose = object_pose("bottle", mesh, T)
    rng = np.random.default_rng(4)
    # A wall of observed points 2 cm behind the bottle (toward +x) and on its -y side.
    wall_x = np.column_stack([np.full(3000, 0.5 + 0.034 + 0.02), rng.uniform(-0.15, 0.15, 3000), rng.uniform(0, 0.3, 3000)])
    wall_y = np.column_stack([rng.uniform(0.35, 0.65, 3000), np.full(3000, -0.034 - 0.02), rng.uniform(0, 0.3, 3000)])
    obstacles = np.concatenate([wall_x, wall_y])
    scene = np.concatenate([observed_points(mesh, T, rng), obstacles])
    plan = plan_grasps(pose, mesh, scene, 0.0, PANDA_HAND)
    assert plan.reason_counts.get("hits_scene", 0) > 0
    for g in plan.candidates:
        assert not verify(g, mesh, T, PANDA_HAND, 0.0, obstacles=obstacles), g.kind
    free = plan_grasps(pose, mesh, observed_points(mesh, T, rng), 0.0, PANDA_HAND)
    assert free.reason_counts.get("hits_scene", 0) == 0


def test_boxed_in_object_gets_a_cannot_grasp_reason():
    mesh = STANDIN_SHAPES["can"]()
    T = resting_poses(mesh)["upright"]
    pose = object_pose("can", mesh, T)
    rng = np.random.default_rng(5)
    # Points all around and over the can, 1 cm away: nothing can get in.
    d = rng.normal(size=(20000, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    shell = pose.box.center + d * (np.linalg.norm(pose.box.half_extents) + 0.01)
    shell = shell[shell[:, 2] > 0.0]
    with pytest.raises(GraspError, match=r"cannot grasp: none of \d+ grasps of can works: the \d+ that fit it would hit something next to it"):
        plan_grasps(pose, mesh, shell, 0.0, PANDA_HAND)


def test_seeded_plans_are_reproducible():
    mesh = STANDIN_SHAPES["mug"]()
    T = resting_poses(mesh)["rotated"]
    pose = object_pose("mug", mesh, T)
    a = plan_grasps(pose, mesh, None, 0.0, PANDA_HAND, rng=np.random.default_rng(9))
    b = plan_grasps(pose, mesh, None, 0.0, PANDA_HAND, rng=np.random.default_rng(9))
    assert [g.kind for g in a.candidates] == [g.kind for g in b.candidates]
    np.testing.assert_allclose(a.best.T_world_tcp, b.best.T_world_tcp)
    assert len(a.rejected) == sum(a.reason_counts.values())
    assert all(r in {"no_contact", "one_sided", "too_wide", "slips", "hits_object", "hits_scene", "hits_table",
                     "from_below"} for _, r in a.rejected)


def test_options_margin_is_honoured():
    mesh = STANDIN_SHAPES["ball"]()  # 66 mm
    T = resting_poses(mesh)["upright"]
    pose = object_pose("ball", mesh, T)
    plan = plan_grasps(pose, mesh, None, 0.0, PANDA_HAND)
    assert all(g.object_width <= PANDA_HAND.max_opening - GraspOptions().width_margin for g in plan.candidates)
    # A 30 mm margin leaves 50 mm: the ball's centre chord is then too wide, and chords that
    # narrow are 41 deg off the surface normal, outside the 26.6 deg friction cone: they slip.
    with pytest.raises(GraspError, match="ball is 66 mm at its narrowest"):
        plan_grasps(pose, mesh, None, 0.0, PANDA_HAND, options=GraspOptions(width_margin=0.030))


def test_a_75_mm_apple_is_grasped_near_its_equator_with_room_for_the_pose_error():
    """75 mm in an 80 mm stroke: 2 mm a side is kept for the pose error (the measured p95 is 1.7 mm),
    so chords near the equator (the most stable) pass, and the hand still clears the true surface."""
    mesh = trimesh.creation.icosphere(subdivisions=3, radius=0.0375)
    T = np.eye(4)
    T[:3, 3] = [0.5, 0.0, 0.0375]
    pose = object_pose("apple", mesh, T)
    plan = plan_grasps(pose, mesh, None, 0.0, PANDA_HAND)
    limit = PANDA_HAND.max_opening - GraspOptions().width_margin
    assert all(g.object_width <= limit for g in plan.candidates)
    assert max(g.object_width for g in plan.candidates) > 0.074
    for g in plan.candidates:
        assert verify(g, mesh, T, PANDA_HAND, 0.0) == []
    # 3 mm a side (the old margin) left only chords 15-20 deg above the equator.
    old = plan_grasps(pose, mesh, None, 0.0, PANDA_HAND, options=GraspOptions(width_margin=0.006))
    assert max(g.object_width for g in old.candidates) < 0.072


def test_dense_scene_cloud_is_thinned_but_still_respected():
    """A full-resolution cloud (tens of thousands of points) is voxelised; the clearance grows
    by the voxel error, so no original point ends up inside the hand."""
    mesh = STANDIN_SHAPES["can"]()
    T = resting_poses(mesh)["upright"]
    pose = object_pose("can", mesh, T)
    rng = np.random.default_rng(11)
    boxes = []
    for cx, cy in ((0.57, 0.0), (0.5, 0.075), (0.43, -0.06)):  # three neighbours 2-4 cm away
        boxes.append(rng.uniform([cx - 0.025, cy - 0.025, 0.0], [cx + 0.025, cy + 0.025, 0.12], (15000, 3)))
    obstacles = np.concatenate(boxes)
    scene = np.concatenate([observed_points(mesh, T, rng, count=20000), obstacles])
    plan = plan_grasps(pose, mesh, scene, 0.0, PANDA_HAND)
    assert plan.reason_counts.get("hits_scene", 0) > 0
    for g in plan.candidates:
        assert not verify(g, mesh, T, PANDA_HAND, 0.0, obstacles=obstacles), g.kind
    assert plan.timings["total"] < 1.0


def test_grasps_from_beyond_the_object_rank_after_reachable_ones():
    """The arm stands at the origin: a level approach toward it from beyond an object 0.6 m out puts the
    wrist 0.91 m away at the pre-grasp pose (Panda reach ~0.8 m), a top-down one 0.6 m."""
    def tcp(approach, at):
        a = np.asarray(approach, float) / np.linalg.norm(approach)
        y = np.cross(a, [0.0, 1.0, 0.0]) if abs(a[1]) < 0.9 else np.array([1.0, 0.0, 0.0])
        y /= np.linalg.norm(y)
        T = np.eye(4)
        T[:3, :3] = np.stack([np.cross(y, a), y, a], axis=1)
        T[:3, 3] = at
        return T

    at = [0.6, 0.0, 0.05]
    T = np.stack([tcp([0, 0, -1], at), tcp([-1, 0, 0], at), tcp([1, 0, 0], at)])
    assert looks_reachable(T, GraspOptions()).tolist() == [True, False, True]


def test_hemmed_in_flat_phone_is_refused_for_its_neighbours(library):
    """A phone flat on the table with a neighbour along each long side, 12 mm off its edges (as in
    clutter_pile): the grasps across its 71 mm width fit it, only the neighbours stop them, and
    the refusal says so, although most of its candidates would hit the table (a flat object)."""
    mesh = library.mesh("phone")
    pose = object_pose("phone", mesh, np.eye(4))
    c, h = pose.box.center, pose.box.half_extents  # 71 x 147 x 8 mm, the width along x
    rng = np.random.default_rng(3)
    n = 3000
    walls = [np.column_stack([c[0] + side * (h[0] + 0.012 + rng.uniform(0, 0.01, n)),
                              c[1] + rng.uniform(-h[1], h[1], n), rng.uniform(0.004, 0.04, n)]) for side in (-1, 1)]
    own = observed_points(mesh, np.eye(4), rng)
    free = plan_grasps(pose, mesh, own, 0.0, PANDA_HAND)
    assert all(abs(g.T_world_tcp[0, 1]) > 0.9 for g in free.candidates)  # alone: across its width
    with pytest.raises(GraspError) as err:
        plan_grasps(pose, mesh, np.vstack([own, *walls]), 0.0, PANDA_HAND)
    assert re.search(r"grasps of phone works: the \d+ that fit it would hit something next to it", err.value.problem)
    assert err.value.fix.startswith("clear the objects around it")


def test_the_neighbour_check_runs_last(library):
    """A candidate that would both go below the table and meet a neighbour is refused for the table:
    "hits_scene" is left for grasps that fit the object and clear the table."""
    from saygrasp.grasp.candidates import lift_clear_of_table
    from saygrasp.grasp.collision import check_candidates

    mesh = library.mesh("phone")
    pose = object_pose("phone", mesh, np.eye(4))
    c = pose.box.center
    G = np.eye(4)
    G[:3, :3] = [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]]  # straight down, closing across the width
    G[:3, 3] = c
    above = lift_clear_of_table(G[None], PANDA_HAND, 0.0, 0.003)[0]  # fingertips 3 mm over the table
    below = G.copy()
    below[2, 3] = 0.0
    samples, normals = sample_surface(np.asarray(mesh.vertices), np.asarray(mesh.faces), 2500, np.random.default_rng(0))
    # A neighbour's point where the open finger comes down (40-52 mm from the centre), 2 cm up.
    neighbour = np.array([[c[0] + 0.046, c[1], 0.02]])
    kw = dict(width_margin=0.004, approach_clearance=0.012, table_clearance=0.003, obstacle_clearance=0.002,
              pregrasp=0.10)
    res = check_candidates(np.stack([above, below]), PANDA_HAND, samples, normals, neighbour, 0.0, **kw)
    assert list(res.reason) == ["hits_scene", "hits_table"]
    alone = check_candidates(above[None], PANDA_HAND, samples, normals, np.zeros((0, 3)), 0.0, **kw)
    assert list(alone.reason) == [""]


def test_where_the_view_cannot_tell_the_pose_from_another_the_first_grasp_holds_under_both(library):
    """A mug standing, seen so that its half turn about the vertical explains the view as well (its handle
    could be on either side): the first grasp offered closes on it under either pose, by the independent
    verifier (the points seen are those both poses share)."""
    from dataclasses import replace

    from scipy.spatial import cKDTree

    from saygrasp.core.transforms import turn_about

    mesh = library.mesh("mug")
    T = resting_poses(mesh)["upright"]
    pose = object_pose("mug", mesh, T)
    c = pose.box.center
    T_turned = turn_about([0.0, 0.0, np.pi], c) @ T
    turned = object_pose("mug", mesh, T_turned)
    seen = observed_points(mesh, T, np.random.default_rng(0))
    surface, _ = sample_surface(np.asarray(mesh.vertices), np.asarray(mesh.faces), 20000, np.random.default_rng(3))
    seen = seen[cKDTree(surface @ T_turned[:3, :3].T + T_turned[:3, 3]).query(seen)[0] < 0.003]
    plan = plan_grasps(replace(pose, alternatives=(turned,)), mesh, seen, 0.0, PANDA_HAND, rng=np.random.default_rng(1))
    first = plan.candidates[0]
    assert verify(first, mesh, T, PANDA_HAND, 0.0) == []
    assert verify(first, mesh, T_turned, PANDA_HAND, 0.0) == []
