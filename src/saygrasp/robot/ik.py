"""Inverse kinematics for the robots of ``arms/``.

``solve_ik(model, robot, T_world_tcp, q_seed)`` returns an ``IKResult``; an
unreachable pose is a result with ``success=False`` and a message, never an
exception. ``MotionError`` is raised only for API misuse (a malformed pose,
a seed of the wrong length, an unknown method).

- Panda (7 joints, redundant): differential IK with ``mink`` — a ``FrameTask``
  on the TCP site, a light ``PostureTask`` toward the seed (it picks the
  redundant elbow), ``ConfigurationLimit`` (joint limits hold at every step),
  every non-arm degree of freedom frozen, QP solved by ``daqp``. Full Newton
  steps converge in a handful of iterations from a nearby seed; from a poor
  seed it restarts from the home pose and a few seeded random ones.
- UR5e: the closed form of ``ur5e_ik.py`` (all 8 branches, each wrapped into
  the +-2 pi limits, the one nearest the seed); ``method="mink"`` runs the
  numerical solver instead (used by the tests to cross-check the two).

Both verify the answer with MuJoCo's forward kinematics of the model itself.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field

import mink
import mujoco
import numpy as np
from numpy.typing import ArrayLike, NDArray

from saygrasp.arms.models import RobotModel
from saygrasp.arms.panda import FLANGE_D, TCP_Z
from saygrasp.arms.ur5e import T_BASE_DH, T_FLANGE_TCP, TCP_OFFSET
from saygrasp.arms.ur5e_dh import A2, A3, D1, D4, D5, D6
from saygrasp.core.errors import MotionError
from saygrasp.core.transforms import invert, rotation_angle
from saygrasp.robot.ur5e_ik import ik_all, nearest_solution, wrap_to_limits

log = logging.getLogger(__name__)

POSITION_TOL = 1e-3  # m: success threshold
ROTATION_TOL = np.deg2rad(0.5)  # rad
# The numerical solver iterates until far tighter than the success thresholds.
_CONVERGED_POS = 1e-6
_CONVERGED_ROT = 1e-5
# ``track`` (1 cm steps along a line) stops at 0.2 mm / 0.11 deg, well inside the planner's 2-3 mm and
# 1.5-2 deg tolerances; its damping keeps the steps short near a singularity.
_TRACK_POS = 2e-4
_TRACK_ROT = 2e-3
_TRACK_DAMPING = 1e-4


@dataclass(frozen=True, eq=False)
class IKResult:
    """Joint angles for a TCP pose. ``q`` is the seed when ``success`` is False."""

    q: NDArray[np.float64]
    success: bool
    position_error: float  # m
    rotation_error: float  # rad
    message: str
    iterations: int = 0
    seconds: float = 0.0


class IKSolver:
    """Reusable IK for one robot in one compiled model (keeps its scratch data and tasks).

    Callers that solve many poses (the motion planner) should keep one of these;
    ``solve_ik`` builds a fresh one per call.
    """

    def __init__(self, model: mujoco.MjModel, robot: RobotModel, max_iterations: int = 40, restarts: int = 4,
                 seed: int = 0) -> None:
        self.model = model
        self.robot = robot
        self.max_iterations = max_iterations
        self.restarts = restarts
        self._rng_seed = seed
        try:
            self._site_id = model.site(robot.tcp_site).id
        except KeyError:
            raise MotionError(f"the model has no site {robot.tcp_site!r}",
                              "solve IK on the model the robot was added to") from None
        self._qadr = robot.arm_qpos_adr(model)
        self._dadr = robot.arm_dof_adr(model)
        self._data = mujoco.MjData(model)
        self._mink: _MinkParts | None = None
        base_id = model.body(robot.base_body).id
        mujoco.mj_kinematics(model, self._data)
        self.T_world_base = _body_pose(self._data, base_id)

    # -- public ---------------------------------------------------------------
    def solve(self, T_world_tcp: ArrayLike, q_seed: ArrayLike | None = None, method: str = "auto") -> IKResult:
        t0 = time.perf_counter()
        T = _check_pose(T_world_tcp)
        seed = self._check_seed(q_seed)
        if method not in ("auto", "closed_form", "mink"):
            raise MotionError(f"unknown IK method {method!r}", "use 'auto', 'closed_form' or 'mink'")
        if method == "closed_form" and self.robot.name != "ur5e":
            raise MotionError(f"no closed-form IK for {self.robot.name}", "use method='mink'")
        reach = self._reach_message(T)
        if reach:
            return IKResult(seed, False, np.inf, np.inf, reach, 0, time.perf_counter() - t0)
        if self.robot.name == "ur5e" and method in ("auto", "closed_form"):
            res = self._solve_ur5e(T, seed)
        else:
            res = self._solve_mink(T, seed)
        if not res.success:
            log.debug("IK failed for %s: %s", self.robot.name, res.message)
        return IKResult(res.q, res.success, res.position_error, res.rotation_error, res.message, res.iterations,
                        time.perf_counter() - t0)

    def solve_all(self, T_world_tcp: ArrayLike, q_seed: ArrayLike | None = None) -> list[IKResult]:
        """Every distinct valid solution, nearest the seed first (for a planner whose first choice collides).

        UR5e: each closed-form branch wrapped into the limits nearest the seed.
        Panda (redundant, no finite set): the one ``solve`` answer, or none.
        """
        T = _check_pose(T_world_tcp)
        seed = self._check_seed(q_seed)
        if self.robot.name != "ur5e":
            res = self.solve(T, seed)
            return [res] if res.success else []
        T_dh_flange = invert(self.T_world_base @ T_BASE_DH) @ T @ invert(T_FLANGE_TCP)
        out = []
        for q in ik_all(T_dh_flange, q6_when_singular=float(seed[5])):
            w = wrap_to_limits(q, seed, self.robot.joint_lower, self.robot.joint_upper)
            if w is None:
                continue
            pos_err, rot_err = self._errors(w, T)
            if pos_err < POSITION_TOL and rot_err < ROTATION_TOL:
                out.append(IKResult(w, True, pos_err, rot_err, "closed-form branch", 1))
        return sorted(out, key=lambda r: float(np.sum((r.q - seed) ** 2)))

    def track(self, T_world_tcp: ArrayLike, q_seed: ArrayLike, iterations: int = 30,
              fixed: int | None = None) -> tuple[NDArray[np.float64], float, float]:
        """Differential IK from a nearby seed, without restarts or posture pull: (q, position error m,
        rotation error rad). For following a Cartesian line and walking a redundant arm's self-motion;
        the answer stays on the seed's branch. ``fixed``: index of an arm joint held at its seed value.
        """
        T = np.asarray(T_world_tcp, dtype=float)
        parts = self._mink_parts()
        q_full = parts.q0.copy()
        q_full[self._qadr] = np.clip(np.asarray(q_seed, dtype=float), self.robot.joint_lower, self.robot.joint_upper)
        parts.config.update(q_full)
        parts.frame.set_target(mink.SE3.from_matrix(T))
        constraints = parts.constraints if fixed is None else self._held_joint(parts, fixed)
        for _ in range(iterations):
            err = parts.frame.compute_error(parts.config)
            if np.linalg.norm(err[:3]) < _TRACK_POS and np.linalg.norm(err[3:]) < _TRACK_ROT:
                break
            v = mink.solve_ik(parts.config, [parts.frame], 1.0, "daqp", damping=_TRACK_DAMPING, limits=parts.limits,
                              constraints=constraints)
            parts.config.integrate_inplace(v, 1.0)
        q = np.clip(parts.config.q[self._qadr], self.robot.joint_lower, self.robot.joint_upper)
        pos_err, rot_err = self._errors(q, T)
        return q, pos_err, rot_err

    def _held_joint(self, parts: _MinkParts, j: int) -> list[mink.Task]:
        if j not in parts.holding:
            held = set(self._dadr.tolist()) - {int(self._dadr[j])}
            frozen = [i for i in range(self.model.nv) if i not in held]
            parts.holding[j] = [mink.DofFreezingTask(self.model, dof_indices=frozen)]
        return parts.holding[j]

    def fk(self, q: ArrayLike) -> NDArray[np.float64]:
        """``T_world_tcp`` for arm angles ``q`` (MuJoCo forward kinematics of this model)."""
        self._data.qpos[self._qadr] = np.asarray(q, dtype=float)
        mujoco.mj_kinematics(self.model, self._data)
        return _site_pose(self._data, self._site_id)

    # -- helpers --------------------------------------------------------------
    def _check_seed(self, q_seed: ArrayLike | None) -> NDArray[np.float64]:
        if q_seed is None:
            return self.robot.home_qpos.copy()
        q = np.asarray(q_seed, dtype=float).reshape(-1)
        if q.shape != (self.robot.n_arm,) or not np.all(np.isfinite(q)):
            raise MotionError(f"q_seed must be {self.robot.n_arm} finite joint angles, got shape {q.shape}",
                              "pass the arm's current joint angles")
        # A seed outside the limits (e.g. a measured state a hair past a stop) is clipped, not refused.
        return np.clip(q, self.robot.joint_lower, self.robot.joint_upper)

    def _errors(self, q: NDArray[np.float64], T: NDArray[np.float64]) -> tuple[float, float]:
        T_now = self.fk(q)
        return float(np.linalg.norm(T_now[:3, 3] - T[:3, 3])), rotation_angle(T_now[:3, :3], T[:3, :3])

    def _reach_message(self, T: NDArray[np.float64]) -> str:
        """A quick necessary test: the wrist must be within the arm's reach of the shoulder."""
        p_base = (invert(self.T_world_base) @ T)[:3, 3]
        R_base = (invert(self.T_world_base) @ T)[:3, :3]
        if self.robot.name == "panda":
            wrist = p_base - R_base[:, 2] * (TCP_Z + FLANGE_D)  # flange-centre, 0.088 from the wrist axis
            shoulder = np.array([0.0, 0.0, 0.333])
            reach = np.hypot(0.316, 0.0825) + np.hypot(0.384, 0.0825) + 0.088 + 1e-3
        else:
            wrist = p_base - R_base[:, 2] * (TCP_OFFSET + D6)
            shoulder = np.array([0.0, 0.0, D1])
            reach = -A2 - A3 + D5 + D4 + 1e-3
        dist = float(np.linalg.norm(wrist - shoulder))
        if dist > reach:
            return (f"pose out of reach: the wrist would be {dist:.3f} m from the {self.robot.name} shoulder, "
                    f"its reach is {reach:.3f} m")
        return ""

    def _solve_ur5e(self, T: NDArray[np.float64], seed: NDArray[np.float64]) -> IKResult:
        T_dh_flange = invert(self.T_world_base @ T_BASE_DH) @ T @ invert(T_FLANGE_TCP)
        q, n_valid = nearest_solution(T_dh_flange, seed, self.robot.joint_lower, self.robot.joint_upper)
        if q is None:
            n_all = len(ik_all(T_dh_flange))
            msg = ("pose out of reach of the UR5e" if n_all == 0
                   else f"all {n_all} IK branches violate the joint limits")
            return IKResult(seed, False, np.inf, np.inf, msg)
        pos_err, rot_err = self._errors(q, T)
        ok = pos_err < POSITION_TOL and rot_err < ROTATION_TOL
        msg = f"closed form: {n_valid} valid branches, nearest to the seed" if ok else "closed form disagrees with FK"
        return IKResult(q if ok else seed, ok, pos_err, rot_err, msg, 1)

    def _solve_mink(self, T: NDArray[np.float64], seed: NDArray[np.float64]) -> IKResult:
        parts = self._mink_parts()
        rng = np.random.default_rng(self._rng_seed)
        seeds = [seed, self.robot.home_qpos]
        seeds += [rng.uniform(self.robot.joint_lower, self.robot.joint_upper) for _ in range(self.restarts)]
        best: IKResult | None = None
        total_iters = 0
        for k, s in enumerate(seeds):
            q, it = self._mink_run(parts, T, s, posture=seed)
            total_iters += it
            pos_err, rot_err = self._errors(q, T)
            ok = pos_err < POSITION_TOL and rot_err < ROTATION_TOL and self.robot.within_limits(q, 1e-6)
            cand = IKResult(q, ok, pos_err, rot_err, "", total_iters)
            if ok:
                where = "from the seed" if k == 0 else ("from home" if k == 1 else f"after {k - 1} random restarts")
                return IKResult(q, True, pos_err, rot_err, f"mink converged {where}", total_iters)
            if best is None or pos_err + 0.1 * rot_err < best.position_error + 0.1 * best.rotation_error:
                best = cand
        assert best is not None
        return IKResult(seed, False, best.position_error, best.rotation_error,
                        f"no joint configuration within limits reaches the pose (best: {best.position_error * 1e3:.1f} mm, "
                        f"{np.rad2deg(best.rotation_error):.1f} deg off)", total_iters)

    def _mink_parts(self) -> _MinkParts:
        if self._mink is None:
            self._mink = _MinkParts.build(self.model, self.robot, self._dadr)
        return self._mink

    def _mink_run(self, parts: _MinkParts, T: NDArray[np.float64], start: NDArray[np.float64],
                  posture: NDArray[np.float64]) -> tuple[NDArray[np.float64], int]:
        q_full = parts.q0.copy()
        q_full[self._qadr] = start
        parts.config.update(q_full)
        posture_full = parts.q0.copy()
        posture_full[self._qadr] = posture
        parts.posture.set_target(posture_full)
        parts.frame.set_target(mink.SE3.from_matrix(T))
        it = 0
        tasks = parts.tasks
        for it in range(1, self.max_iterations + 1):
            err = parts.frame.compute_error(parts.config)
            pos, rot = np.linalg.norm(err[:3]), np.linalg.norm(err[3:])
            if pos < _CONVERGED_POS and rot < _CONVERGED_ROT:
                break
            if (pos < 1e-2 and rot < 5e-2) or it > self.max_iterations // 2:
                # Close (or stalled against the posture pull): drop the posture task,
                # which would otherwise bias the exact answer by a millimetre or so.
                tasks = [parts.frame]
            v = mink.solve_ik(parts.config, tasks, 1.0, "daqp", damping=1e-9, limits=parts.limits,
                              constraints=parts.constraints)
            parts.config.integrate_inplace(v, 1.0)
        q = parts.config.q[self._qadr].copy()
        # ConfigurationLimit keeps every step inside the limits; clip the last rounding.
        return np.clip(q, self.robot.joint_lower, self.robot.joint_upper), it


@dataclass
class _MinkParts:
    config: mink.Configuration
    frame: mink.FrameTask
    posture: mink.PostureTask
    tasks: list[mink.Task]
    limits: list[mink.Limit]
    constraints: list[mink.Task]
    q0: NDArray[np.float64]
    holding: dict[int, list[mink.Task]] = field(default_factory=dict)  # constraints holding one arm joint too

    @classmethod
    def build(cls, model: mujoco.MjModel, robot: RobotModel, arm_dofs: NDArray[np.int64]) -> _MinkParts:
        config = mink.Configuration(model)
        # LM damping on the frame task keeps far-away first steps short.
        frame = mink.FrameTask(robot.tcp_site, "site", position_cost=1.0, orientation_cost=0.3, lm_damping=1e-3)
        cost = np.zeros(model.nv)
        cost[arm_dofs] = 1e-2  # small: only picks among the exact solutions (the Panda's elbow)
        posture = mink.PostureTask(model, cost=cost)
        frozen = [i for i in range(model.nv) if i not in set(arm_dofs.tolist())]
        constraints = [mink.DofFreezingTask(model, dof_indices=frozen)] if frozen else []
        return cls(config, frame, posture, [frame, posture], [mink.ConfigurationLimit(model)], constraints,
                   model.qpos0.copy())


def solve_ik(
    model: mujoco.MjModel,
    robot: RobotModel,
    T_world_tcp: ArrayLike,
    q_seed: ArrayLike | None = None,
    method: str = "auto",
) -> IKResult:
    """Joint angles that put the TCP at ``T_world_tcp`` (see the module doc)."""
    return IKSolver(model, robot).solve(T_world_tcp, q_seed, method)


def _check_pose(T_world_tcp: ArrayLike) -> NDArray[np.float64]:
    T = np.asarray(T_world_tcp, dtype=float)
    if T.shape != (4, 4) or not np.all(np.isfinite(T)):
        raise MotionError(f"T_world_tcp must be a finite 4x4 transform, got shape {T.shape}",
                          "pass a homogeneous transform (numpy 4x4)")
    R = T[:3, :3]
    if np.abs(R.T @ R - np.eye(3)).max() > 1e-5 or np.linalg.det(R) < 0:
        raise MotionError("T_world_tcp's rotation is not orthonormal", "orthonormalise the rotation part")
    return T


def _site_pose(data: mujoco.MjData, site_id: int) -> NDArray[np.float64]:
    T = np.eye(4)
    T[:3, :3] = data.site_xmat[site_id].reshape(3, 3)
    T[:3, 3] = data.site_xpos[site_id]
    return T


def _body_pose(data: mujoco.MjData, body_id: int) -> NDArray[np.float64]:
    T = np.eye(4)
    T[:3, :3] = data.xmat[body_id].reshape(3, 3)
    T[:3, 3] = data.xpos[body_id]
    return T
