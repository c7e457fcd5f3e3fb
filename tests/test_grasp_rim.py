"""Rim / wall pinches (grasp/rim.py): geometry of the candidates, and real lifts in MuJoCo.

The physics tests run the benchmark's own trial (ground-truth pose -> plan_grasps ->
PlanningScene -> plan_pick -> SimDriver, scored by ground truth) with only the rim
grasps handed to the motion planner, so a pass means a rim pinch itself held the object.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

from saygrasp.grasp import GraspOptions, plan_grasps
from saygrasp.grasp.antipodal import sample_surface
from saygrasp.grasp.rim import rim_candidates
from saygrasp.grasp.synthetic import object_pose, observed_points, resting_poses
from saygrasp.core.gripper import PANDA_HAND

BENCH = Path(__file__).resolve().parents[1] / "benchmarks" / "bench_grasp_motion.py"
MUG_HEIGHT, MUG_OUTER_R, MUG_INNER_R = 0.095, 0.039, 0.035  # objects/generate.py


def _bench():
    if "bench_grasp_motion" in sys.modules:
        return sys.modules["bench_grasp_motion"]
    spec = importlib.util.spec_from_file_location("bench_grasp_motion", BENCH)
    mod = importlib.util.module_from_spec(spec)
    sys.modules["bench_grasp_motion"] = mod
    spec.loader.exec_module(mod)
    return mod


def test_rim_candidates_sit_on_the_wall_just_below_the_edge(library):
    """Upright mug, top-down rim pinches: the TCP between the wall's faces (35-39 mm from the
    axis), the pads just under the rim (not deep in the mug where the pair was found)."""
    mesh = library.mesh("mug")
    pts, nrm = sample_surface(np.asarray(mesh.vertices), np.asarray(mesh.faces), 2000, np.random.default_rng(0))
    T, kinds = rim_candidates(pts, nrm, PANDA_HAND, 0.5, np.random.default_rng(1))
    assert len(T) > 50 and set(kinds) == {"rim"}
    assert np.allclose(np.einsum("cij,cik->cjk", T[:, :3, :3], T[:, :3, :3]), np.eye(3), atol=1e-6)
    assert (T[:, 2, 2] <= 0.25 + 1e-9).all()  # never from below
    down = T[:, 2, 2] < -0.95
    r = np.hypot(T[down, 0, 3], T[down, 1, 3])
    on_wall = (r > MUG_INNER_R - 0.002) & (r < MUG_OUTER_R + 0.002)  # body wall, not the handle
    assert on_wall.sum() >= 5
    depth = MUG_HEIGHT - T[down, 2, 3][on_wall]
    # Half a pad (9 mm) + 2 mm inset below the rim, within the sampling error of the wall's edge.
    assert np.all((depth > 0.006) & (depth < 0.02)), np.round(depth, 3)


def test_mug_on_its_side_gets_a_rim_pinch_that_fits_the_panda_hand(library):
    """Lying on its side the mug is 78 mm across, the Franka Hand opens 80 mm (74 with the margin):
    before the rim family this pose was refused with 'cannot grasp: mug is 78 mm at its narrowest'."""
    mesh = library.mesh("mug")
    T = resting_poses(mesh)["lying_x"]
    pose = object_pose("mug", mesh, T)
    plan = plan_grasps(pose, mesh, observed_points(mesh, T, np.random.default_rng(0)), 0.0, PANDA_HAND,
                       rng=np.random.default_rng(1))
    rims = [g for g in plan.candidates if g.kind == "rim"]
    assert rims
    assert all(g.object_width < 0.015 for g in rims)  # across the 4 mm wall, not the body


def test_few_feasible_grasps_draw_the_wall_pinches_again_denser(library):
    """A first draw of only 4 wall pairs finds at most a couple of pinches on a lying mug; the
    denser second draw (``GraspOptions.few_feasible``) gives the motion planner a choice."""
    mesh = library.mesh("mug")
    T = resting_poses(mesh)["lying_x"]
    pose = object_pose("mug", mesh, T)
    pts = observed_points(mesh, T, np.random.default_rng(0))
    sparse = plan_grasps(pose, mesh, pts, 0.0, PANDA_HAND, rng=np.random.default_rng(0),
                         options=GraspOptions(rim_pairs=4, few_feasible=0))
    dense = plan_grasps(pose, mesh, pts, 0.0, PANDA_HAND, rng=np.random.default_rng(0),
                        options=GraspOptions(rim_pairs=4))
    assert len(sparse.candidates) < 4
    rims = [g for g in dense.candidates if g.kind == "rim"]
    assert len(rims) >= 4
    assert all(g.object_width < 0.015 for g in rims)


def test_boxed_in_lying_mug_says_its_rim_pinches_are_blocked(library):
    """Observed points all around a mug on its side, 12 mm off it: the reason names both the width
    and the neighbours (the fix is to clear them, not a wider gripper)."""
    from saygrasp.core.errors import GraspError

    mesh = library.mesh("mug")
    T = resting_poses(mesh)["lying_x"]
    pose = object_pose("mug", mesh, T)
    lo, hi = pose.box.center - pose.box.half_extents.max() - 0.012, pose.box.center + pose.box.half_extents.max() + 0.012
    g = np.mgrid[lo[0]:hi[0]:0.004, lo[1]:hi[1]:0.004, 0.004:0.12:0.004].reshape(3, -1).T
    shell = g[(np.abs(g[:, :2] - pose.box.center[:2]).max(axis=1) > pose.box.half_extents.max() + 0.010)]
    pts = np.vstack([observed_points(mesh, T, np.random.default_rng(0)), shell])
    with pytest.raises(GraspError) as err:
        plan_grasps(pose, mesh, pts, 0.0, PANDA_HAND, rng=np.random.default_rng(1))
    assert err.value.problem.startswith("cannot grasp: mug is 78 mm at its narrowest")
    assert "would hit something next to it" in err.value.problem
    assert err.value.fix.startswith("clear the objects around it")


@pytest.mark.parametrize(
    "pose, yaw, xy",
    [
        ("upright", 0.0, (0.50, 0.05)),
        # On its side, mouth toward the robot's left, handle down-sideways: the benchmark's Panda
        # refusal (seed 0, mug/pose2) before rim pinches existed.
        ("side", 0.7, (0.50, 0.05)),
    ],
)
def test_panda_lifts_a_mug_by_its_rim_in_the_simulator(library, pose, yaw, xy):
    from saygrasp.core.transforms import matrix_to_quat_wxyz, rot_z
    from saygrasp.sim.scene import ObjectSpec, Scene

    bench = _bench()
    R = bench.resting_rotations(library.mesh("mug"), 3)[0 if pose == "upright" else 2]
    R = rot_z(yaw) @ R
    obj = ObjectSpec(name="mug", position=list(xy), quat_wxyz=[float(v) for v in matrix_to_quat_wxyz(R)])
    world = bench.build_world(Scene(robot={"name": "panda"}, objects=[obj], cameras=bench.CAMERAS), library, None)
    try:
        trial, _ = bench.run_trial(world, library, world.instance_names[0], "full", "single", f"mug/{pose}", 0,
                                   keep=lambda g, T: g.kind == "rim")
    finally:
        world.close()
    assert trial.planned, trial.refused_reason
    assert trial.grasp_kind == "rim"
    assert not trial.contact_before_close
    assert trial.lifted and trial.rise >= bench.LIFT_SCORE, (trial.rise, trial.robot_reason)
    assert trial.robot_success  # the robot's own verdict (finger gap + contact) agrees


def _on_handle(grasp, T_world_obj) -> bool:
    """The TCP beyond the body's outer wall on the handle's side (model +x; the handle reaches 66 mm)."""
    x = (np.linalg.inv(T_world_obj) @ np.r_[grasp.T_world_tcp[:3, 3], 1.0])[0]
    return x > MUG_OUTER_R + 0.006


@pytest.mark.parametrize("robot", ["panda", "ur5e"])
def test_robot_lifts_an_upright_mug_by_its_handle_in_the_simulator(library, robot):
    """Handle pinches (11 x 17 mm cross-section) come from the rim and antipodal families; with
    only those allowed the mug still rises 10 cm and stays (330 g held ~55 mm off its axis)."""
    from saygrasp.core.transforms import matrix_to_quat_wxyz, rot_z
    from saygrasp.sim.scene import ObjectSpec, Scene

    bench = _bench()
    obj = ObjectSpec(name="mug", position=[0.5, 0.0], quat_wxyz=[float(v) for v in matrix_to_quat_wxyz(rot_z(1.5))])
    world = bench.build_world(Scene(robot={"name": robot}, objects=[obj], cameras=bench.CAMERAS), library, None)
    try:
        # The handle ranks below rim and body grasps: ask for every feasible grasp, keep the handle's.
        trial, _ = bench.run_trial(world, library, world.instance_names[0], "full", "single", "mug/handle", 0,
                                   keep=_on_handle, grasp_options=GraspOptions(enough=400, max_returned=400))
    finally:
        world.close()
    assert trial.planned, trial.refused_reason
    assert not trial.contact_before_close
    assert trial.lifted and trial.robot_success, (trial.rise, trial.robot_reason)
