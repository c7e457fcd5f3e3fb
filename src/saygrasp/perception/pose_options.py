"""Settings of 6D registration, shared by the hypothesis search, the refinement and the symmetry steps."""

from __future__ import annotations

from dataclasses import dataclass, replace


@dataclass(frozen=True)
class PoseOptions:
    n_yaw: int = 6
    n_obs: int = 100  # observed points in the soft-assignment rounds
    n_model: int = 160
    rounds: int = 5
    sigma_start: float = 0.02
    sigma_end: float = 0.004
    feature_sigma: float = 0.25
    tau: float = 1.0  # temperature of eq. 9 (logits are already scaled by the sigmas)
    alpha: float = 1.0  # eq. 11: geometric weight
    beta: float = 1.0  # eq. 11: semantic (colour) weight
    n_refine: int = 2
    icp_iters: int = 10
    inlier_m: float = 0.005
    free_space_tol_m: float = 0.012
    n_icp_points: int = 400
    quarter_turn_viol: float = 0.15  # a pose this much in front of what was seen also tries quarter turns
    quarter_turn_fitness: float = 0.9  # ... and so does one that explains fewer of the seen points
    quarter_turn_step_m: float = 0.01  # grid step of the slides tried with them (5 x 5)
    spin_steps: int = 36  # yaws tried about a spin axis (a mug's body): every 10 deg
    spin_free_space_tol_m: float = 0.006  # a feature (handle) this far in front of what was seen is seen through
    spin_seen_tol_m: float = 0.004  # ... and this close to it is seen there
    spin_seen_floor: float = 0.15  # ... by at least this share of the feature's samples
    spin_margin: float = 0.03  # yaws whose feature evidence is this close to the best are equally possible
    occupied_tol_m: float = 0.01  # model surface this far under another object's seen surface is inside it
    occupied_doubt: float = 0.03  # a pose with this share of its surface inside another object tries quarter turns
    occupied_top_m: float = 0.40  # how high other objects' tops may be (the table mask's ceiling)
    occupied_r_vis: float = 0.95  # proposals with less of their outline in view are partly hidden
    # Scores this close are one pose as far as the data go (the tightness term moves by 0.05-0.08
    # between poses the view cannot tell apart): then the one less inside other objects wins.
    occupied_tie: float = 0.08
    rmse_ok_m: float = 0.002  # inlier residual a right model leaves on this (noise-free) depth; raise for real sensors
    # A last full 6-DoF ICP from each refined hypothesis (objects leaning in a pile), kept only where
    # it scores better. Quick checks too: verification of a tilted object by the planar fit alone
    # scored 0.0-0.3 (a can, a sponge, a bowl lying against others in clutter_pile: "not found").
    # 12 steps: 4 left a bowl tilted by 43 deg at 0.49, 12 reach it (0.79).
    refine_6d: bool = True
    icp_6d_iters: int = 12
    # The pose turned end to end is refined too (pose_symmetry.half_turn): the better of the two is the
    # pose, the other an alternative the view cannot rule out when within ``occupied_tie`` of it.
    half_turn: bool = True
    # ... when it puts this share of the surface this far from where the pose has it (a lying mug's base
    # where the other has its mouth: about a tenth; a can or a box turned onto itself: none).
    alternative_away_m: float = 0.01
    alternative_share: float = 0.05

    def quick(self) -> PoseOptions:
        """Cheaper settings for verifying candidates (the chosen one is registered again in full)."""
        return replace(self, n_yaw=6, rounds=4, n_refine=1, icp_iters=6, n_icp_points=250, half_turn=False)
