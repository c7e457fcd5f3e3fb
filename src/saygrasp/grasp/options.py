"""The tunables of ``plan_grasps`` (SI units) and the strategies it knows."""

from __future__ import annotations

from dataclasses import dataclass

STRATEGIES = ("full", "candidates", "wsgs_box")
QUALITY = ("analytic", "learned", "both")


@dataclass(frozen=True)
class GraspOptions:
    """Tunables of ``plan_grasps`` (SI units)."""

    # The object must be this much narrower than the full stroke: 2 mm a side for the pose error
    # across the fingers. Measured on clutter_pile (Panda, 100 rounds, 127 grasps opened to within
    # 15 mm of the object's width): the room the estimate promised each finger and the true pose
    # did not give, p50 0.1 / p90 1.1 / p95 1.7 mm. 6 mm (3 a side) refused the 75 mm apple and
    # the orange wherever the curved wall's sampling slack was added.
    width_margin: float = 0.004
    approach_clearance: float = 0.012  # open this much wider than the object on each side
    table_clearance: float = 0.003  # lowest point of the hand above the table top
    obstacle_clearance: float = 0.002  # free space around the hand beyond the obstacle voxels' own error
    target_tolerance: float = 0.010  # observed points this close to the posed mesh are the object
    pregrasp_distance: float = 0.10
    friction: float = 0.5  # for antipodal pairs: cone half-angle atan(0.5) = 26.6 deg
    sample_spacing: float = 0.006  # mesh surface samples about this far apart...
    mesh_samples: tuple[int, int] = (600, 2500)  # ...within these counts
    antipodal_sources: int = 150  # surface points whose normal line is followed to the far side
    antipodal_pairs: int = 60
    rim_max_wall: float = 0.018  # walls up to this thick are pinched at their edge (rims, handles)
    rim_pairs: int = 40
    rim_sources: int = 200
    # Few feasible grasps leave the motion planner little choice (a lying mug in a pile: its
    # mouth pinches are a few of 40 random wall pairs): then the walls are sampled again, denser.
    few_feasible: int = 4
    rim_pairs_dense: int = 80
    rim_sources_dense: int = 400
    voxel: float = 0.004  # downsampling of observed points
    max_observed_target: int = 400
    max_obstacles: int = 3000  # obstacle voxels kept (the voxel grows beyond this, and the clearance with it)
    chunk: int = 96  # candidates checked per batch
    enough: int = 12  # stop checking once this many feasible grasps are found (that look reachable)
    # The arm stands at the world origin (the project's convention, as for the side grasps): a hand
    # whose wrist, at the pre-grasp pose, is farther than this from the base horizontally comes
    # from beyond the object, out of an arm's reach (a lying mug's mouth facing away: all 12 first
    # feasible pinches were). Such grasps are checked and ranked after the others, never dropped.
    base_xy: tuple[float, float] = (0.0, 0.0)
    reach_xy: float = 0.75
    wrist_back: float = 0.21  # TCP to the wrist along -approach (Franka Hand 0.210 m, 2F-85 0.151 + flange)
    max_returned: int = 20
    clearance_cap: float = 0.03
    wrist: tuple[float, float] = (0.06, 0.16)  # half width and length of the arm's wrist behind the palm (table check)
    # How the feasible grasps of an object with no model (a pose with ``observed_mesh``) are
    # ranked: the analytic score (``scoring.py``), the learned lift probability (``learned.py``)
    # or their product. Objects with a model are always ranked by the analytic score. Analytic by
    # default: with a floating hand the product lifted more held-out objects (98.0 % of 645 against
    # 96.9 %; benchmarks/bench_grasp_quality.py), but with the arm (no_mesh_unseen_packed, 14
    # rounds) its grasps of objects with no model succeeded 80.4 % against 90.7 %
    # (benchmarks/bench_grasp_quality_suite.py; docs/no_model.md).
    quality: str = "analytic"
