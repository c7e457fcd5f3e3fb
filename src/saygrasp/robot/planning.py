"""Collision-free arm motion for a pick: joint-space planning with OMPL and straight Cartesian moves.

``plan_joint_path`` plans between two joint configurations with OMPL's
RRT-Connect, checking states with the caller's validity test (a
``PlanningScene``), then shortcuts and smooths the path. ``plan_pick`` turns
ranked grasp candidates into a complete pick: for each candidate in order, IK
for the pre-grasp, a straight approach to the grasp and a straight lift (both
by Cartesian interpolation, tracked with damped least squares from the
pre-grasp solution), a collision-free transit from the current configuration
to the pre-grasp, and the reverse of the approach as the retreat. The first
candidate for which all of this exists wins; if none does, ``MotionError``
says why for each, and nothing has moved. ``plan_place`` does the same for
setting a held object down at a spot the grasp stage found.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from types import SimpleNamespace

import mujoco
import numpy as np
from numpy.typing import ArrayLike, NDArray

from saygrasp.core.transforms import rotation_angle, rotvec_to_matrix
from saygrasp.core.errors import MotionError
from saygrasp.core.grasp import Grasp
from saygrasp.robot.collision import PlanningScene
from saygrasp.robot.trajectory import Trajectory, segment_is_valid, shortcut, smooth_corners, time_parameterise

log = logging.getLogger(__name__)

Array = NDArray[np.float64]


def _quiet_ompl() -> None:
    """OMPL logs every solve to stdout at INFO; keep its warnings and errors only."""
    import ompl.util as ou

    ou.setLogLevel(ou.LogLevel.LOG_WARN)


def plan_joint_path(
    is_valid: Callable[[Array], bool],
    q_start: ArrayLike,
    q_goal: ArrayLike,
    lower: ArrayLike,
    upper: ArrayLike,
    time_limit: float = 1.0,
    resolution: float = 0.03,
    rng: np.random.Generator | None = None,
    simplify: bool = True,
) -> Array:
    """A collision-free joint path (K, n) from ``q_start`` to ``q_goal`` (straight if that is free).

    Raises ``MotionError`` when the start or goal is in collision or RRT-Connect
    finds no path within ``time_limit`` seconds. ``resolution``: the largest
    joint step (rad) between checked states along every edge.
    """
    q_start, q_goal = np.asarray(q_start, float), np.asarray(q_goal, float)
    lower, upper = np.asarray(lower, float), np.asarray(upper, float)
    rng = rng or np.random.default_rng(0)
    if not is_valid(q_start):
        raise MotionError("the arm's start configuration is in collision",
                          "move the arm clear of the table and objects first")
    if not is_valid(q_goal):
        raise MotionError("the goal configuration is in collision", "choose another grasp or goal")
    if segment_is_valid(q_start, q_goal, is_valid, resolution):
        return np.stack([q_start, q_goal])

    import ompl.base as ob
    import ompl.geometric as og

    _quiet_ompl()
    n = q_start.size
    space = ob.RealVectorStateSpace(n)
    bounds = ob.RealVectorBounds(n)
    for i in range(n):
        bounds.setLow(i, float(lower[i]))
        bounds.setHigh(i, float(upper[i]))
    space.setBounds(bounds)
    setup = og.SimpleSetup(space)

    def check(state) -> bool:
        return bool(is_valid(np.fromiter((state[i] for i in range(n)), float, n)))

    setup.setStateValidityChecker(check)
    info = setup.getSpaceInformation()
    # OMPL's resolution is a fraction of the space's extent; ours is a joint step.
    info.setStateValidityCheckingResolution(min(0.5, resolution / space.getMaximumExtent()))
    start, goal = space.allocState(), space.allocState()
    for i in range(n):
        start[i], goal[i] = float(q_start[i]), float(q_goal[i])
    setup.setStartAndGoalStates(start, goal)
    setup.setPlanner(og.RRTConnect(info))
    solved = setup.solve(float(time_limit))
    if not solved or not setup.haveExactSolutionPath():
        raise MotionError(f"the planner found no collision-free path within {time_limit:.1f} s",
                          "clear the way or give the planner more time (time_limit)")
    path_geo = setup.getSolutionPath()
    raw = np.array([[path_geo.getState(k)[i] for i in range(n)] for k in range(path_geo.getStateCount())])
    raw[0], raw[-1] = q_start, q_goal
    path = raw
    if simplify:
        path = shortcut(raw, is_valid, rng, resolution=resolution)
        path = smooth_corners(path, is_valid, resolution=resolution)
    # Edges were checked every `resolution` rad; a joint step that size can move the hand
    # centimetres, so a corner may clip an obstacle between checks. Verify the result
    # three times finer, and if it fails, simplify again at that resolution.
    fine = resolution / 3.0
    if not _path_is_valid(path, is_valid, fine):
        if not _path_is_valid(raw, is_valid, fine):
            if resolution <= 0.005:
                raise MotionError("the planner's path grazes an obstacle between its checks",
                                  "clear the way or plan with a finer resolution")
            return plan_joint_path(is_valid, q_start, q_goal, lower, upper, time_limit, fine, rng, simplify)
        path = raw
        if simplify:
            path = shortcut(raw, is_valid, rng, resolution=fine)
            path = smooth_corners(path, is_valid, resolution=fine)
    return path


def _path_is_valid(path: Array, is_valid: Callable[[Array], bool], resolution: float) -> bool:
    return all(segment_is_valid(a, b, is_valid, resolution) for a, b in zip(path[:-1], path[1:]))


# ---------------------------------------------------------------------- Cartesian moves
def _pose_error(T_now: Array, T_goal: Array) -> Array:
    """6-vector (position, rotation-vector) taking T_now to T_goal, in the world frame."""
    err = np.zeros(6)
    err[:3] = T_goal[:3, 3] - T_now[:3, 3]
    R_err = T_goal[:3, :3] @ T_now[:3, :3].T
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, R_err.ravel())
    mujoco.mju_quat2Vel(err[3:], quat, 1.0)
    return err


def _rot_only(R: Array) -> Array:
    T = np.eye(4)
    T[:3, :3] = R
    return T


def track_pose(scene: PlanningScene, q_seed: Array, T_goal: Array, iterations: int = 30,
               damping: float = 1e-4, fixed: int | None = None) -> tuple[Array, float, float]:
    """Damped-least-squares IK from a nearby seed: (q, position error m, rotation error rad).

    ``fixed``: index of an arm joint held at its seed value (the others solve the pose).
    """
    robot, model, data = scene.robot, scene.model, scene.data
    q = np.asarray(q_seed, float).copy()
    dofs = np.array([model.jnt_dofadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, j)] for j in robot.arm_joints])
    free = np.ones(len(dofs), dtype=bool)
    if fixed is not None:
        free[fixed] = False
    jp, jr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
    for _ in range(iterations):
        T = scene.tcp_pose(q)
        err = _pose_error(T, T_goal)
        if np.linalg.norm(err[:3]) < 2e-4 and np.linalg.norm(err[3:]) < 2e-3:
            break
        mujoco.mj_comPos(model, data)  # the Jacobian needs the dof axes mj_kinematics leaves out
        mujoco.mj_jacSite(model, data, jp, jr, scene.tcp_site_id)
        J = np.vstack([jp[:, dofs[free]], jr[:, dofs[free]]])
        dq = J.T @ np.linalg.solve(J @ J.T + damping * np.eye(6), err)
        q[free] += dq
        q = np.clip(q, robot.joint_lower, robot.joint_upper)
    T = scene.tcp_pose(q)
    return q, float(np.linalg.norm(T_goal[:3, 3] - T[:3, 3])), rotation_angle(T[:3, :3], T_goal[:3, :3])


def cartesian_path(
    scene: PlanningScene,
    q_start: Array,
    T_goal: Array,
    step: float = 0.01,
    max_joint_step: float = 0.15,
    position_tol: float = 0.002,
    rotation_tol: float = np.deg2rad(1.5),
    check: Callable[[Array], list] | None = None,
    what: str = "straight move",
) -> Array:
    """Joint waypoints that move the TCP in a straight line (and slerped rotation) to ``T_goal``.

    Raises ``MotionError`` if a waypoint cannot be reached, the arm would jump
    (a joint moving more than ``max_joint_step`` between 1 cm steps: a
    singularity or a branch flip), or ``check(q)`` (a list of collisions)
    reports one: the search stops at the first bad waypoint.
    """
    T0 = scene.tcp_pose(q_start)
    dist = float(np.linalg.norm(T_goal[:3, 3] - T0[:3, 3]))
    n = max(2, int(np.ceil(dist / step)) + 1)
    # Rotation by the constant-rate geodesic (slerp): R(s) = R0 exp(s [w]x), w the rotation vector of R0^T R1.
    w = _pose_error(np.eye(4), _rot_only(T0[:3, :3].T @ T_goal[:3, :3]))[3:]
    path = [np.asarray(q_start, float)]
    q = path[0]
    for s in np.linspace(0.0, 1.0, n)[1:]:
        T = np.eye(4)
        T[:3, :3] = T0[:3, :3] @ rotvec_to_matrix(s * w)
        T[:3, 3] = (1 - s) * T0[:3, 3] + s * T_goal[:3, 3]
        q_new, pe, re = track_pose(scene, q, T)
        if pe > position_tol or re > rotation_tol:
            raise MotionError(f"the {what} cannot be followed (off by {pe * 1000:.1f} mm, "
                              f"{np.rad2deg(re):.1f} deg)", "choose a grasp closer to the robot")
        if np.max(np.abs(q_new - q)) > max_joint_step:
            raise MotionError(f"the {what} passes a singularity", "choose another grasp")
        if check is not None:
            bad = check(q_new)
            if bad:
                raise MotionError(f"{what} in collision ({bad[0][0]} with {bad[0][1]})", "choose another grasp")
        path.append(q_new)
        q = q_new
    return np.array(path)


def self_motion(scene: PlanningScene, q: Array, T_goal: Array, step: float = 0.25,
                max_turn: float = 2.5) -> list[Array]:
    """Other configurations of a redundant arm that put the TCP at ``T_goal``: its self-motion.

    The Panda has seven joints for a six-dimensional pose; its last joint
    parametrises the rest (as in Franka's analytical IK): turning it swings
    link 6, which stands 8.8 cm off the flange axis, around the hand, and
    joints 1-6 follow to keep the hand where it is. Walked outward in
    ``step`` rad increments from ``q`` in both directions (each solution seeds
    the next, so the walk stays on one branch) until a joint limit or an
    unreachable pose; returned nearest first, alternating sides.
    A six-joint arm has no self-motion: the answer is empty.
    """
    n = scene.n_joints
    if n <= 6:
        return []
    j = n - 1
    lo, hi = scene.robot.joint_lower, scene.robot.joint_upper
    sides: list[list[Array]] = []
    for sign in (1.0, -1.0):
        found, q_cur = [], np.asarray(q, float)
        for k in range(1, int(max_turn / step) + 1):
            value = q[j] + sign * k * step
            if not lo[j] <= value <= hi[j]:
                break
            seed = q_cur.copy()
            seed[j] = value
            q_new, pe, re = track_pose(scene, seed, T_goal, iterations=40, fixed=j)
            if pe > 1e-3 or re > np.deg2rad(0.5):
                break
            found.append(q_new)
            q_cur = q_new
        sides.append(found)
    out = []
    for k in range(max(len(s) for s in sides)):
        out += [s[k] for s in sides if k < len(s)]
    return out


def _robot_alternatives(scene: PlanningScene, T_world_tcp: Array, q: Array) -> list[Array]:
    """Other joint solutions for the same TCP pose: the self-motion of a redundant arm, else
    the other closed-form branches of a six-joint arm (UR5e: elbow up / down, wrist flipped)."""
    if scene.n_joints > 6:
        return self_motion(scene, q, T_world_tcp)
    if getattr(scene.robot, "name", "") != "ur5e":  # only the UR5e has a closed form listing its branches
        return []
    if scene.ik_solver is None:
        from saygrasp.robot.ik import IKSolver

        scene.ik_solver = IKSolver(scene.model, scene.robot)
    return [np.asarray(r.q, float) for r in scene.ik_solver.solve_all(T_world_tcp, q)
            if np.max(np.abs(np.asarray(r.q) - q)) > 1e-3]


# ---------------------------------------------------------------------- the pick plan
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
    speed_scale: float = 0.5  # of the robot's velocity/acceleration limits, transit
    cartesian_speed_scale: float = 0.15  # approach and lift: slow, near the object
    dt: float = 0.002  # s, controller rate of the sampled trajectories
    resolution: float = 0.03  # rad, edge checking step
    contact_clearance: float = 0.003  # m to neighbouring obstacles while approaching / lifting
    approach_target_depth: float = 0.004  # m the fingers may reach into the target's parts on the way in
    ik_position_tol: float = 0.003
    ik_rotation_tol: float = np.deg2rad(2.0)
    seed: int = 0


def flipped(grasp: Grasp) -> Grasp:
    """The same grasp with the hand turned 180 degrees about its approach axis (fingers swapped)."""
    T = grasp.T_world_tcp.copy()
    T[:3, :2] *= -1.0
    return replace(grasp, T_world_tcp=T)


def _robot_ik(scene: PlanningScene, T_world_tcp: Array, q_seed: Array):
    if scene.ik_solver is None:
        from saygrasp.robot.ik import IKSolver

        scene.ik_solver = IKSolver(scene.model, scene.robot)
    return scene.ik_solver.solve(T_world_tcp, q_seed)


def _default_ik(scene: PlanningScene, T_world_tcp: Array, q_seed: Array):
    """Damped least squares from the seed first (about a millisecond; the pre-grasp is usually near the
    seed's branch), else the robot stage's IK (mink for the Panda, the closed form for the UR5e)."""
    q, pe, re = track_pose(scene, q_seed, T_world_tcp, iterations=60)
    if pe < 1e-3 and re < np.deg2rad(0.5):
        return SimpleNamespace(q=q, success=True, position_error=pe, rotation_error=re, message="")
    return _robot_ik(scene, T_world_tcp, q_seed)


def plan_pick(
    robot,
    scene: PlanningScene,
    grasps: Sequence[Grasp],
    q_start: ArrayLike,
    options: MotionOptions | None = None,
    ik: Callable | None = None,
) -> PickPlan:
    """Plan a pick for the first candidate (best first) that is reachable and collision-free.

    ``robot``: the RobotModel (only its limits and gripper are read; names come
    from ``scene.robot``). ``ik(scene, T_world_tcp, q_seed) -> IKResult`` may
    replace the robot stage's ``solve_ik``. Raises ``MotionError`` naming each
    candidate's failure when none works; the arm has not moved.
    """
    opts = options or MotionOptions()
    ik = ik or _default_ik
    robot = robot or scene.robot
    q_start = np.asarray(q_start, float)
    if not grasps:
        raise MotionError("no grasp candidates to plan for", "run grasp planning first")
    if q_start.shape != (scene.n_joints,):
        raise MotionError(f"start configuration has {q_start.size} joints, the robot {scene.n_joints}",
                          "pass the arm's joint positions")
    rng = np.random.default_rng(opts.seed)
    t0 = time.perf_counter()
    rejected: list[tuple[int, str]] = []
    vel, acc = np.asarray(robot.velocity_limits, float), np.asarray(robot.acceleration_limits, float)

    def timed(path: Array, scale: float, stop: bool) -> Trajectory:
        return time_parameterise(path, vel, acc, opts.dt, speed_scale=scale, stop_at_waypoints=stop)

    def approach_and_lift(grasp: Grasp, q_pre: Array, opening: float, hits: list) -> tuple[Array, Array]:
        """Straight approach from ``q_pre`` and straight lift; the offending contacts go to ``hits``."""

        def check(q: Array, gap: float, depth: float | None) -> list:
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

    def attempt(grasp: Grasp, other_arms: bool = False) -> tuple[Array, Array, Array]:
        """(transit, approach, lift) joint paths for one grasp, or MotionError saying why not.

        ``other_arms``: instead of the IK solution itself, the other arm configurations that hold
        the hand at the same pre-grasp (the Panda's self-motion, the UR5e's other IK branches).
        """
        opening = float(min(grasp.opening, robot.gripper.max_opening))
        T_pre = grasp.pregrasp()
        # Pre-grasp by IK; approach and lift are tracked from it so all three stay on one branch.
        res = ik(scene, T_pre, q_start)
        if not res.success:
            raise MotionError(f"no IK solution for the pre-grasp ({res.message})", "")
        q_pre = np.asarray(res.q, float)
        hits: list = []
        if not other_arms:
            if ik is _default_ik and not scene.is_valid(q_pre, opening):
                # The quick solution collides: the robot's solver from home may not.
                alt = _robot_ik(scene, T_pre, robot.home_qpos)
                if alt.success and scene.is_valid(alt.q, opening):
                    q_pre = np.asarray(alt.q, float)
            try:
                approach, lift = approach_and_lift(grasp, q_pre, opening, hits)
            except MotionError:
                arm_blocked[id(grasp)] = any(scene.is_arm_geom(a) or scene.is_arm_geom(b) for a, b, _ in hits)
                raise
        else:
            for q_alt in _robot_alternatives(scene, T_pre, q_pre):
                try:
                    approach, lift = approach_and_lift(grasp, q_alt, opening, hits)
                    q_pre = q_alt
                    break
                except MotionError:
                    continue
            else:
                raise MotionError("no other arm configuration clears it either", "")
        remaining = max(0.05, min(opts.time_limit, opts.total_time_limit - (time.perf_counter() - t0)))
        transit = plan_joint_path(lambda q: scene.is_valid(q, opening), q_start, q_pre, robot.joint_lower,
                                  robot.joint_upper, time_limit=remaining, resolution=opts.resolution, rng=rng)
        return transit, approach, lift

    def first_that_works(candidate: Grasp, other_arms: bool) -> tuple | None:
        """A parallel-jaw grasp turned half a turn about its approach axis is the same grasp; the wrist
        sits differently, which often clears a joint limit or the table. Try both."""
        nonlocal why
        for grasp in twins[id(candidate)]:
            if other_arms and not arm_blocked.get(id(grasp), False):
                continue
            try:
                return (grasp, *attempt(grasp, other_arms))
            except MotionError as err:
                if grasp is candidate and not other_arms:
                    why = err.problem
        return None

    arm_blocked: dict[int, bool] = {}  # per grasp tried: did an arm link (not the hand) block it?
    twins: dict[int, tuple[Grasp, Grasp]] = {}
    why = ""
    found, idx = None, -1
    candidates = list(grasps[: opts.max_candidates])
    for idx, candidate in enumerate(candidates):
        if time.perf_counter() - t0 > opts.total_time_limit:
            rejected.append((idx, "planning time used up"))
            break
        twins[id(candidate)] = (candidate, flipped(candidate))
        found = first_that_works(candidate, other_arms=False)
        if found is not None:
            break
        rejected.append((idx, why))
        log.debug("grasp %d (%s) rejected: %s", idx, candidate.kind, why)
    if found is None:
        # Only then the arm's other configurations (each costs a walk or more IK, and a transit that
        # may not exist), best grasp first: where an arm link, not the hand, was what collided.
        for idx, candidate in enumerate(candidates):
            if time.perf_counter() - t0 > opts.total_time_limit:
                break
            if id(candidate) in twins:
                found = first_that_works(candidate, other_arms=True)
                if found is not None:
                    break
    if found is not None:
        grasp, transit, approach, lift = found
        plan = PickPlan(
            grasp=grasp,
            grasp_index=idx,
            transit=timed(transit, opts.speed_scale, stop=True),
            approach=timed(approach, opts.cartesian_speed_scale, stop=False),
            lift=timed(lift, opts.cartesian_speed_scale, stop=False),
            retreat=timed(approach[::-1], opts.cartesian_speed_scale, stop=False),
            close_force=float(robot.gripper.force_limit),
            lift_height=opts.lift_height,
            planning_time=time.perf_counter() - t0,
            rejected=tuple(rejected),
        )
        log.info("pick planned with grasp %d (%s) in %.0f ms", idx, grasp.kind, plan.planning_time * 1000)
        return plan
    summary = "; ".join(f"#{i}: {why}" for i, why in rejected[:5])
    raise MotionError(
        f"none of the {len(rejected)} grasp candidates is reachable without collision ({summary})",
        "move the object closer to the robot or clear the space around it",
    )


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
    robot,
    scene: PlanningScene,
    pick: PickPlan,
    T_world_obj: ArrayLike,
    T_world_obj_place: ArrayLike,
    q_start: ArrayLike | None = None,
    options: MotionOptions | None = None,
    ik: Callable | None = None,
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
    vel, acc = np.asarray(robot.velocity_limits, float), np.asarray(robot.acceleration_limits, float)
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
                                  robot.joint_upper, time_limit=opts.time_limit, resolution=opts.resolution,
                                  rng=np.random.default_rng(opts.seed))
    finally:
        scene.hold(None)
    retreat = _retreat_from(scene, lower[-1], T_release, pick.grasp.pregrasp_distance, opts)

    def timed(path: Array, scale: float, stop: bool) -> Trajectory:
        return time_parameterise(path, vel, acc, opts.dt, speed_scale=scale, stop_at_waypoints=stop)

    return PlacePlan(
        T_world_obj_place=T_place,
        transit=timed(transit, opts.speed_scale, True),
        lower=timed(lower, 0.5 * opts.cartesian_speed_scale, False),  # set it down gently
        retreat=timed(retreat, opts.cartesian_speed_scale, False),
        release_opening=opening,
        held_width=held,
        planning_time=time.perf_counter() - t0,
    )
