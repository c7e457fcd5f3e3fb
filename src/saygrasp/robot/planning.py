"""A complete pick (and place) from ranked grasp candidates: IK, straight approach and lift, a
collision-free transit, time parameterisation.

``plan_pick`` turns ranked grasp candidates into a complete pick: for each
candidate in order, IK for the pre-grasp, a straight approach to the grasp and
a straight lift (both by Cartesian interpolation, tracked from the pre-grasp
solution, ``cartesian.py``), a collision-free transit from the current
configuration to the pre-grasp (``joint_path.py``), and the reverse of the
approach as the retreat. The first candidate for which all of this exists
wins; if none does, ``MotionError`` says why for each, and nothing has moved.
``plan_place`` does the same for setting a held object down at a spot the
grasp stage found.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from saygrasp.arms.models import RobotModel
from saygrasp.core.errors import MotionError
from saygrasp.core.grasp import Grasp
from saygrasp.robot.cartesian import Contact, arm_alternatives, cartesian_path, scene_ik, track_pose
from saygrasp.robot.collision import PlanningScene
from saygrasp.robot.ik import IKResult
from saygrasp.robot.joint_path import plan_joint_path
from saygrasp.robot.trajectory import Trajectory, time_parameterise

log = logging.getLogger(__name__)

Array = NDArray[np.float64]
# ``ik(scene, T_world_tcp, q_seed)``: what plan_pick / plan_place call for the pre-grasp and the spot above.
IKFunction = Callable[[PlanningScene, Array, Array], IKResult]


@dataclass(frozen=True)
class PickPlan:
    """Everything execution needs for one pick, in order: transit, approach, close, lift; retreat on failure."""

    grasp: Grasp
    grasp_index: int
    transit: Trajectory  # current configuration -> pre-grasp (fingers open to grasp.opening)
    approach: Trajectory  # pre-grasp -> grasp, straight along the approach axis
    lift: Trajectory  # grasp -> lifted, straight up
    retreat: Trajectory  # grasp -> pre-grasp, straight back (used when the grasp fails)
    close_force: float  # N, the gripper's force limit
    lift_height: float
    planning_time: float  # s, wall time for this plan
    rejected: tuple[tuple[int, str], ...] = ()  # (candidate index, why) for candidates tried before
    # The finger gaps (m, low, high) the transit is also collision-free at, every gap between them
    # (``PlanningScene.sweep_clear``): where the gap before the pick lies in it, the fingers may
    # go to ``grasp.opening`` while the arm moves. None: checked at ``grasp.opening`` only.
    transit_gaps: tuple[float, float] | None = None

    @property
    def q_grasp(self) -> Array:
        return self.approach.end

    @property
    def q_lift(self) -> Array:
        return self.lift.end


@dataclass(frozen=True)
class MotionOptions:
    lift_height: float = 0.15  # m, straight up after closing
    time_limit: float = 1.0  # s, RRT-Connect per candidate
    total_time_limit: float = 4.0  # s, over all candidates
    max_candidates: int = 12
    # Fractions of the arm's datasheet limits (``RobotModel.velocity_limits`` / ``acceleration_limits``,
    # stated in arms/panda.py and arms/ur5e.py) that trajectories are timed to (TOPP-RA, robot/trajectory.py).
    # Transit velocity: a margin for the servo's tracking overshoot (a real arm stops itself when the
    # *measured* speed passes the limit). Transit acceleration: TOPP-RA's profile steps the acceleration
    # between two control samples; Franka's jerk limit is 500 x its acceleration limit on every joint, so
    # a step of half the acceleration limit within one cycle of its 1 kHz loop is the most that stays
    # within it. Near the object (approach, retreat): slower, so the hand's tracking error stays
    # well inside the 3 mm contact clearance those moves are checked with, and a held object is not shaken.
    speed_scale: float = 0.8  # transit, of the velocity limits
    acceleration_scale: float = 0.5  # transit, of the acceleration limits
    cartesian_speed_scale: float = 0.25  # approach and retreat, of both limits (the put-down: half that)
    # The lift, of both limits (acceleration as the transit's, for the same jerk reason): the object is held
    # by the force-limited grasp and rises straight up; its peak acceleration, 1.1-2.8 m/s^2 at the TCP on the
    # benchmark's picks, adds under 30 % to the weight the grip's friction carries. In simulation the hand stays
    # within 0.3 mm of the checked path (3 mm clearance) and the finger gap does not change (no slip;
    # bench_trajectory_timing.py). The approach stays slower: it closes in on an estimated pose.
    lift_speed_scale: float = 0.5
    dt: float = 0.002  # s, controller rate of the sampled trajectories
    resolution: float = 0.03  # rad, edge checking step
    contact_clearance: float = 0.003  # m to neighbouring obstacles while approaching / lifting
    approach_target_depth: float = 0.004  # m the fingers may reach into the target's parts on the way in
    ik_position_tol: float = 0.003
    ik_rotation_tol: float = np.deg2rad(2.0)


def flipped(grasp: Grasp) -> Grasp:
    """The same grasp with the hand turned 180 degrees about its approach axis (fingers swapped)."""
    T = grasp.T_world_tcp.copy()
    T[:3, :2] *= -1.0
    return replace(grasp, T_world_tcp=T)


def robot_ik(scene: PlanningScene, T_world_tcp: Array, q_seed: Array) -> IKResult:
    return scene_ik(scene).solve(T_world_tcp, q_seed)


def _default_ik(scene: PlanningScene, T_world_tcp: Array, q_seed: Array) -> IKResult:
    """Local IK from the seed first (about a millisecond; the pre-grasp is usually near the seed's
    branch), else the robot stage's full IK (mink with restarts for the Panda, the closed form for the UR5e)."""
    q, pe, re = track_pose(scene, q_seed, T_world_tcp, iterations=60)
    if pe < 1e-3 and re < np.deg2rad(0.5):
        return IKResult(q=q, success=True, position_error=pe, rotation_error=re, message="")
    return robot_ik(scene, T_world_tcp, q_seed)


def timed(robot: RobotModel, opts: MotionOptions, path: Array, scale: float, stop: bool,
          acceleration_scale: float | None = None) -> Trajectory:
    """``path`` timed within ``scale`` of the arm's velocity limits and ``acceleration_scale`` (default: the
    same) of its acceleration limits."""
    a_scale = scale if acceleration_scale is None else acceleration_scale
    return time_parameterise(path, scale * np.asarray(robot.velocity_limits, float),
                             a_scale * np.asarray(robot.acceleration_limits, float), opts.dt, stop_at_waypoints=stop)


class _PickSearch:
    """The candidate search of ``plan_pick``: each grasp and its half-turn twin, first with the IK
    solution, then (only if none works) with the arm's other configurations for the same hand pose."""

    def __init__(self, robot: RobotModel, scene: PlanningScene, opts: MotionOptions, ik: IKFunction,
                 q_start: Array) -> None:
        self.robot, self.scene, self.opts, self.ik, self.q_start = robot, scene, opts, ik, q_start
        self.t0 = time.perf_counter()
        self.rejected: list[tuple[int, str]] = []
        self.arm_blocked: dict[int, bool] = {}  # per grasp tried: did an arm link (not the hand) block it?
        self.twins: dict[int, tuple[Grasp, Grasp]] = {}
        self.why = ""

    def elapsed(self) -> float:
        return time.perf_counter() - self.t0

    def approach_and_lift(self, grasp: Grasp, q_pre: Array, opening: float,
                          hits: list[Contact]) -> tuple[Array, Array]:
        """Straight approach from ``q_pre`` and straight lift; the offending contacts go to ``hits``."""
        scene, opts = self.scene, self.opts

        def check(q: Array, gap: float, depth: float | None) -> list[Contact]:
            bad = scene.collisions(q, gap, allow_target=True, clearance=opts.contact_clearance, target_depth=depth)
            hits[:] = bad
            return bad

        bad = scene.collisions(q_pre, opening)
        hits[:] = bad
        if bad:
            raise MotionError(f"pre-grasp in collision ({bad[0][0]} with {bad[0][1]})", "")
        approach = cartesian_path(scene, q_pre, grasp.T_world_tcp, position_tol=opts.ik_position_tol,
                                  rotation_tol=opts.ik_rotation_tol, what="approach",
                                  check=lambda q: check(q, opening, opts.approach_target_depth))
        T_lift = grasp.T_world_tcp.copy()
        T_lift[2, 3] += opts.lift_height
        # While lifting the fingers hold the object: their gap is its width.
        closed = float(np.clip(grasp.object_width, 0.0, opening))
        lift = cartesian_path(scene, approach[-1], T_lift, position_tol=opts.ik_position_tol,
                              rotation_tol=opts.ik_rotation_tol, what="lift",
                              check=lambda q: check(q, closed, None))
        return approach, lift

    def attempt(self, grasp: Grasp, other_arms: bool = False) -> tuple[Array, Array, Array]:
        """(transit, approach, lift) joint paths for one grasp, or MotionError saying why not.

        ``other_arms``: instead of the IK solution itself, the other arm configurations that hold
        the hand at the same pre-grasp (the Panda's self-motion, the UR5e's other IK branches).
        """
        robot, scene, opts = self.robot, self.scene, self.opts
        opening = float(min(grasp.opening, robot.gripper.max_opening))
        T_pre = grasp.pregrasp()
        # Pre-grasp by IK; approach and lift are tracked from it so all three stay on one branch.
        res = self.ik(scene, T_pre, self.q_start)
        if not res.success:
            raise MotionError(f"no IK solution for the pre-grasp ({res.message})", "")
        q_pre = np.asarray(res.q, float)
        hits: list[Contact] = []
        if not other_arms:
            if self.ik is _default_ik and not scene.is_valid(q_pre, opening):
                # The quick solution collides: the robot's solver from home may not.
                alt = robot_ik(scene, T_pre, robot.home_qpos)
                if alt.success and scene.is_valid(alt.q, opening):
                    q_pre = np.asarray(alt.q, float)
            try:
                approach, lift = self.approach_and_lift(grasp, q_pre, opening, hits)
            except MotionError:
                self.arm_blocked[id(grasp)] = any(scene.is_arm_geom(a) or scene.is_arm_geom(b) for a, b, _ in hits)
                raise
        else:
            for q_alt in arm_alternatives(scene, T_pre, q_pre):
                try:
                    approach, lift = self.approach_and_lift(grasp, q_alt, opening, hits)
                    q_pre = q_alt
                    break
                except MotionError:
                    continue
            else:
                raise MotionError("no other arm configuration clears it either", "")
        remaining = max(0.05, min(opts.time_limit, opts.total_time_limit - self.elapsed()))
        transit = plan_joint_path(lambda q: scene.is_valid(q, opening), self.q_start, q_pre, robot.joint_lower,
                                  robot.joint_upper, time_limit=remaining, resolution=opts.resolution)
        return transit, approach, lift

    def first_that_works(self, candidate: Grasp, other_arms: bool) -> tuple[Grasp, Array, Array, Array] | None:
        """A parallel-jaw grasp turned half a turn about its approach axis is the same grasp; the wrist
        sits differently, which often clears a joint limit or the table. Try both."""
        for grasp in self.twins[id(candidate)]:
            if other_arms and not self.arm_blocked.get(id(grasp), False):
                continue
            try:
                return (grasp, *self.attempt(grasp, other_arms))
            except MotionError as err:
                if grasp is candidate and not other_arms:
                    self.why = err.problem
        return None

    def run(self, candidates: list[Grasp]) -> tuple[tuple[Grasp, Array, Array, Array] | None, int]:
        """The first plan found and its candidate's index (None, last index tried when none works)."""
        found, idx = None, -1
        for idx, candidate in enumerate(candidates):
            if self.elapsed() > self.opts.total_time_limit:
                self.rejected.append((idx, "planning time used up"))
                break
            self.twins[id(candidate)] = (candidate, flipped(candidate))
            found = self.first_that_works(candidate, other_arms=False)
            if found is not None:
                return found, idx
            self.rejected.append((idx, self.why))
            log.debug("grasp %d (%s) rejected: %s", idx, candidate.kind, self.why)
        # Only then the arm's other configurations (each costs a walk or more IK, and a transit that
        # may not exist), best grasp first: where an arm link, not the hand, was what collided.
        for idx, candidate in enumerate(candidates):
            if self.elapsed() > self.opts.total_time_limit:
                break
            if id(candidate) in self.twins:
                found = self.first_that_works(candidate, other_arms=True)
                if found is not None:
                    return found, idx
        return None, idx


def plan_pick(
    robot: RobotModel | None,
    scene: PlanningScene,
    grasps: Sequence[Grasp],
    q_start: ArrayLike,
    options: MotionOptions | None = None,
    ik: IKFunction | None = None,
    start_gap: float | None = None,
) -> PickPlan:
    """Plan a pick for the first candidate (best first) that is reachable and collision-free.

    ``robot``: the RobotModel (only its limits and gripper are read; names come
    from ``scene.robot``; None: ``scene.robot``). ``ik(scene, T_world_tcp, q_seed) -> IKResult`` may
    replace the robot stage's ``solve_ik``. ``start_gap``: the finger gap now (m); with it the transit
    is checked at every gap between it and the grasp's opening too (``PickPlan.transit_gaps``).
    Raises ``MotionError`` naming each
    candidate's failure when none works; the arm has not moved.
    """
    opts = options or MotionOptions()
    robot = robot or scene.robot
    q_start = np.asarray(q_start, float)
    if not grasps:
        raise MotionError("no grasp candidates to plan for", "run grasp planning first")
    if q_start.shape != (scene.n_joints,):
        raise MotionError(f"start configuration has {q_start.size} joints, the robot {scene.n_joints}",
                          "pass the arm's joint positions")
    search = _PickSearch(robot, scene, opts, ik or _default_ik, q_start)
    found, idx = search.run(list(grasps[: opts.max_candidates]))
    if found is None:
        summary = "; ".join(f"#{i}: {why}" for i, why in search.rejected[:5])
        raise MotionError(
            f"none of the {len(search.rejected)} grasp candidates is reachable without collision ({summary})",
            "move the object closer to the robot or clear the space around it",
        )
    grasp, transit, approach, lift = found
    plan = PickPlan(
        transit_gaps=None if start_gap is None else scene.sweep_clear(
            transit, start_gap, min(grasp.opening, robot.gripper.max_opening), opts.resolution),
        grasp=grasp,
        grasp_index=idx,
        transit=timed(robot, opts, transit, opts.speed_scale, True, opts.acceleration_scale),
        approach=timed(robot, opts, approach, opts.cartesian_speed_scale, stop=False),
        lift=timed(robot, opts, lift, opts.lift_speed_scale, stop=False),
        retreat=timed(robot, opts, approach[::-1], opts.cartesian_speed_scale, stop=False),
        close_force=float(robot.gripper.force_limit),
        lift_height=opts.lift_height,
        planning_time=search.elapsed(),
        rejected=tuple(search.rejected),
    )
    log.info("pick planned with grasp %d (%s) in %.0f ms", idx, grasp.kind, plan.planning_time * 1000)
    return plan


# ---------------------------------------------------------------------- the place plan
@dataclass(frozen=True)
class PlacePlan:
    """Put a held object down: transit above the spot, straight down, open gently, back off."""

    T_world_obj_place: Array  # where the object should end up (estimated-model frame)
    transit: Trajectory  # from the lifted configuration to above the spot (object carried)
    lower: Trajectory  # straight down to the release pose
    retreat: Trajectory  # after opening: straight back along the approach axis
    release_opening: float  # m, finger gap to open to at the spot
    held_width: float  # m, the finger gap while holding (from the grasp)
    planning_time: float


def _retreat_from(scene: PlanningScene, q_release: Array, T_release: Array, distance: float,
                  opts: MotionOptions) -> Array:
    """Back the open hand away from a put-down object: along the approach axis, else straight up.

    Near a joint limit the approach-axis line can be impossible to follow while
    straight up (or a shorter way back) is fine; the object stays where it is either way.
    """
    up = np.array([0.0, 0.0, 1.0])
    errors = []
    for direction, length in ((-T_release[:3, 2], distance), (up, distance), (up, 0.5 * distance)):
        T_back = np.asarray(T_release, float).copy()
        T_back[:3, 3] += length * direction
        try:
            return cartesian_path(scene, q_release, T_back, position_tol=opts.ik_position_tol,
                                  rotation_tol=opts.ik_rotation_tol, what="retreat from the place spot")
        except MotionError as err:
            errors.append(err)
    raise errors[0]


def plan_place(
    robot: RobotModel | None,
    scene: PlanningScene,
    pick: PickPlan,
    T_world_obj: ArrayLike,
    T_world_obj_place: ArrayLike,
    q_start: ArrayLike | None = None,
    options: MotionOptions | None = None,
    ik: IKFunction | None = None,
) -> PlacePlan:
    """Plan putting down the object that ``pick`` grasped at its estimated pose ``T_world_obj``.

    ``T_world_obj_place`` comes from the grasp stage's ``find_place_pose`` (a
    free spot matching the destination, a few mm above its support). The
    object rides in the hand at the grasp's relative pose; transit and descent
    are checked with it (it must clear the observed obstacles; it may touch
    the table only at the very end). Raises ``MotionError`` when the spot
    cannot be reached or no collision-free way there exists; nothing has moved.
    """
    opts = options or MotionOptions()
    ik = ik or _default_ik
    robot = robot or scene.robot
    t0 = time.perf_counter()
    q_start = np.asarray(pick.q_lift if q_start is None else q_start, float)
    T_tcp_obj = np.linalg.inv(pick.grasp.T_world_tcp) @ np.asarray(T_world_obj, float)
    T_place = np.asarray(T_world_obj_place, float)
    T_release = T_place @ np.linalg.inv(T_tcp_obj)
    T_above = T_release.copy()
    T_above[2, 3] += opts.lift_height
    held = float(np.clip(pick.grasp.object_width, 0.0, pick.grasp.opening))
    opening = float(min(pick.grasp.opening, robot.gripper.max_opening))
    scene.hold(T_tcp_obj)
    try:
        res = ik(scene, T_above, q_start)
        if not res.success:
            raise MotionError(f"the place spot is out of reach ({res.message})",
                              "choose a destination closer to the robot")
        q_above = np.asarray(res.q, float)
        bad = scene.collisions(q_above, held)
        if bad:
            raise MotionError(f"above the place spot the arm or the object would collide ({bad[0][0]} with "
                              f"{bad[0][1]})", "choose another destination")
        lower = cartesian_path(scene, q_above, T_release, position_tol=opts.ik_position_tol,
                               rotation_tol=opts.ik_rotation_tol, what="descent to the place spot",
                               check=lambda q: scene.collisions(q, held, allow_target=True,
                                                                clearance=opts.contact_clearance))
        transit = plan_joint_path(lambda q: scene.is_valid(q, held), q_start, q_above, robot.joint_lower,
                                  robot.joint_upper, time_limit=opts.time_limit, resolution=opts.resolution)
    finally:
        scene.hold(None)
    retreat = _retreat_from(scene, lower[-1], T_release, pick.grasp.pregrasp_distance, opts)
    return PlacePlan(
        T_world_obj_place=T_place,
        transit=timed(robot, opts, transit, opts.speed_scale, True, opts.acceleration_scale),
        lower=timed(robot, opts, lower, 0.5 * opts.cartesian_speed_scale, False),  # set it down gently
        retreat=timed(robot, opts, retreat, opts.cartesian_speed_scale, False),
        release_opening=opening,
        held_width=held,
        planning_time=time.perf_counter() - t0,
    )
