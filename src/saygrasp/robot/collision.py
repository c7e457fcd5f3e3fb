"""A planning scene: the robot plus what the camera saw, for checking joint configurations for collisions.

It is a separate MuJoCo model, built only from the observation (never from
the simulator's state, ``scene_spec.py``): the robot (the same ``add_robot``
as the world), the table as a plane at the observed height, the observed
obstacles as axis-aligned boxes (``occupancy.py``), and the target on its own:
its posed mesh when one is given (else its points as columns), so that the
hand may touch it while approaching and closing but the arm may not.

The robot's own finger geoms are switched off and replaced by two boxes of
the shared ``GripperGeometry`` on slide joints of our own: their gap is set
directly per check, so the same finger model serves the grasp planner (which
checks those boxes against points) and this scene, whatever the gripper's
real linkage.

Checking a configuration = set ``qpos``, ``mj_kinematics``, ``mj_collision``
and read the contacts; every obstacle geom carries a margin so contacts show
up within ``clearance`` of touching.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import mujoco
import numpy as np
import trimesh
from numpy.typing import ArrayLike, NDArray

from saygrasp.arms.models import RobotModel
from saygrasp.core.errors import MotionError
from saygrasp.core.table_edge import TableEdge
from saygrasp.core.transforms import matrix_to_quat_wxyz
from saygrasp.robot.ik import IKSolver
from saygrasp.robot.occupancy import SHADOW_DEPTH
from saygrasp.robot.scene_spec import (
    FINGER_PREFIX,
    PARKED,
    RobotBuilder,
    add_planning_fingers,
    add_table_and_obstacles,
    add_target,
    finite_points,
    observed_obstacles,
    robot_builder,
)
from saygrasp.robot.trajectory import segment_is_valid

log = logging.getLogger(__name__)

Array = NDArray[np.float64]

# Geom categories.
NONE, ARM, HAND, TABLE, OBSTACLE, TARGET, HELD = 0, 1, 2, 3, 4, 5, 6
# rad a joint may read past its limit and still count as within it: a joint the physics left resting
# on its limit (after a put-down) reads up to ~5e-5 past it, and the arm could not start from there.
LIMIT_SLACK = 1e-3
CATEGORY_NAMES = {NONE: "none", ARM: "arm", HAND: "hand", TABLE: "table", OBSTACLE: "obstacle", TARGET: "target",
                  HELD: "held"}


@dataclass
class PlanningScene:
    """Collision checking of arm configurations against the observed scene. Build with ``from_observation``."""

    model: mujoco.MjModel
    data: mujoco.MjData
    robot: RobotModel  # the robot inside ``model``
    arm_qpos_adr: NDArray[np.int64]
    finger_qpos_adr: NDArray[np.int64]
    category: NDArray[np.int64]  # per geom
    ignored_pairs: set[tuple[int, int]]
    clearance: float
    table_height: float
    tcp_site_id: int
    n_obstacle_boxes: int = 0
    checks: int = field(default=0)
    ik_solver: IKSolver | None = None  # the planner's cached IK solver for this model
    held_qpos: int = -1  # qpos address of the held-object copy's free joint (-1: no target mesh given)
    T_tcp_held: Array | None = None  # set by ``hold``: the object rides in the hand
    target_is_parts: bool = False  # the target is its convex parts (not one hull)

    # ------------------------------------------------------------------ building
    @classmethod
    def from_observation(
        cls,
        robot: str | RobotBuilder,
        table_height: float,
        scene_points_world: ArrayLike | None = None,
        target_points: ArrayLike | None = None,
        target_mesh: trimesh.Trimesh | None = None,
        T_world_target: ArrayLike | None = None,
        T_world_base: ArrayLike | None = None,
        voxel: float = 0.02,
        clearance: float = 0.01,
        target_exclusion: float = 0.015,
        target_parts: Sequence[trimesh.Trimesh] | None = None,
        camera_position: ArrayLike | None = None,
        shadow_depth: float = SHADOW_DEPTH,
        robot_space: Callable[[Array], NDArray[np.bool_]] | None = None,
        table_edge: TableEdge | None = None,
    ) -> PlanningScene:
        """Build the scene from what perception saw.

        ``robot``: "panda" / "ur5e" or a callable ``spec -> RobotModel`` (it adds
        the robot to the given spec). ``scene_points_world``: every observed
        point above the table (the target's included; points within
        ``target_exclusion`` of the target's points or inside its posed mesh are
        given to the target, not the obstacles). ``target_mesh`` +
        ``T_world_target``: the target's library mesh in its estimated pose.
        ``clearance``: how far (m) the robot must stay from obstacles.
        ``target_parts``: the target's convex parts (model frame, e.g. the library's
        ``collision_meshes``); with them the target is modelled part by part instead
        of by one convex hull, so a finger sweeping through a mug's wall or a
        book's spine is seen (see ``collisions(target_depth=)``).
        ``camera_position``: where the camera that saw the points was (world, from its
        extrinsics). With it, obstacles are ``obstacle_samples``: what the camera saw,
        ``shadow_depth`` of the unknown space behind its steep surfaces along the
        camera's rays (the far side of a can whose front was seen), and the column
        under each seen point except where the camera saw through it. Without it, a
        column from the table up to each seen point (which leaves out the far side of
        everything and fills the space under overhangs).
        ``robot_space``: which of some world points the robot itself fills where it stands now (the
        self-filter's test at its measured joints, ``RobotSelfFilter.robot_points``). The self-filter
        took its pixels out of the view; the samples made from the rest (shadows, columns) must not put
        an obstacle there either, or the arm starts "in collision" with its own outline (after a push,
        the hand above the object it moved).
        ``table_edge``: a seen edge of the table; beyond its seen stretch the space below the top is free
        (an edge grasp of an object that overhangs it).
        """
        T_world_base = np.eye(4) if T_world_base is None else np.asarray(T_world_base, dtype=float)
        if not np.isfinite(table_height):
            raise MotionError("the table height is not a number", "pass the table plane perception found")
        spec = mujoco.MjSpec()
        spec.modelname = "planning_scene"
        spec.option.gravity = [0.0, 0.0, 0.0]
        robot_model = robot_builder(robot, T_world_base)(spec)
        add_planning_fingers(spec, robot_model)  # before the obstacles: it compiles the robot alone

        scene_pts = finite_points(scene_points_world, "scene_points_world")
        tgt_pts = None if target_points is None else finite_points(target_points, "target_points")
        obstacles = observed_obstacles(scene_pts, tgt_pts, target_mesh, T_world_target, table_height, voxel,
                                       target_exclusion, camera_position, shadow_depth, robot_space)
        margin = float(clearance)
        add_table_and_obstacles(spec, table_height, obstacles, margin, table_edge)
        with_parts = add_target(spec, tgt_pts, target_mesh, T_world_target, target_parts, table_height, voxel,
                                margin)
        model = spec.compile()
        scene = cls._from_model(model, robot_model, clearance, table_height, len(obstacles))
        scene.target_is_parts = with_parts
        return scene

    def obstacle_boxes(self) -> list[tuple[Array, Array]]:
        """(centre, half extents) of the observed obstacles' boxes (world, axis-aligned)."""
        m = self.model
        return [(m.geom_pos[g].copy(), m.geom_size[g].copy()) for g in range(m.ngeom)
                if (mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, g) or "").startswith("planning/obstacle_")]

    @classmethod
    def _from_model(cls, model: mujoco.MjModel, robot: RobotModel, clearance: float, table_height: float,
                    n_boxes: int) -> PlanningScene:
        data = mujoco.MjData(model)
        names = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g) or "" for g in range(model.ngeom)]
        finger_names = set(robot.finger_geom_names)
        hand_names = set(robot.hand_geom_names)
        # Bodies of the robot: the base body and everything below it.
        base_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, robot.base_body)
        robot_bodies = {b for b in range(model.nbody) if _is_descendant(model, b, base_id)}
        category = np.zeros(model.ngeom, dtype=np.int64)
        for g, name in enumerate(names):
            body = int(model.geom_bodyid[g])
            is_collision = model.geom_contype[g] != 0 or model.geom_conaffinity[g] != 0
            if name.startswith(FINGER_PREFIX):
                category[g] = HAND
            elif name == "planning/table" or name.startswith("planning/table_"):
                category[g] = TABLE
            elif name.startswith("planning/obstacle_"):
                category[g] = OBSTACLE
            elif name.startswith("planning/target"):
                category[g] = TARGET
            elif name == "planning/held":
                category[g] = HELD
            elif body in robot_bodies and is_collision and name not in finger_names:
                category[g] = HAND if name in hand_names else ARM
        # Everything we check collides with everything; the category decides what counts.
        on = category != NONE
        model.geom_contype[:] = np.where(on, 1, 0)
        model.geom_conaffinity[:] = np.where(on, 1, 0)
        model.geom_margin[:] = np.where(on, max(clearance, 0.0), 0.0)

        arm_adr = np.array([model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, j)]
                            for j in robot.arm_joints], dtype=np.int64)
        finger_adr = np.array([model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, f"{FINGER_PREFIX}{s}")]
                               for s in ("left", "right")], dtype=np.int64)
        tcp = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, robot.tcp_site)
        scene = cls(model, data, robot, arm_adr, finger_adr, category, set(), clearance, table_height, tcp, n_boxes)
        held_joint = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, "planning/held")
        if held_joint >= 0:
            scene.held_qpos = int(model.jnt_qposadr[held_joint])
        # Robot geom pairs already touching at home (links overlapping at their joints, the base on
        # the table) are part of the robot's build, not collisions.
        scene.ignored_pairs = {tuple(sorted(p)) for p in scene._robot_contact_pairs(robot.home_qpos)}
        if scene.ignored_pairs:
            log.debug("planning scene ignores %d robot pairs touching at home", len(scene.ignored_pairs))
        return scene

    def _robot_contact_pairs(self, q: Array) -> list[tuple[int, int]]:
        self._set(q, self.robot.gripper.max_opening)
        pairs = []
        for k in range(self.data.ncon):
            c = self.data.contact[k]
            g1, g2 = int(c.geom1), int(c.geom2)
            c1, c2 = self.category[g1], self.category[g2]
            if c.dist < 0.0 and (c1 in (ARM, HAND) or c2 in (ARM, HAND)) and TARGET not in (c1, c2) \
                    and OBSTACLE not in (c1, c2):
                pairs.append((g1, g2))
        return pairs

    # ------------------------------------------------------------------ checking
    @property
    def n_joints(self) -> int:
        return len(self.arm_qpos_adr)

    def hold(self, T_tcp_obj: ArrayLike | None) -> None:
        """From now on the target rides in the hand at ``T_tcp_obj`` (``None``: put it back).

        While held, the target's old place no longer counts, and the carried
        object must keep clear of obstacles (and of the table unless ``allow_target``).
        """
        if T_tcp_obj is not None and self.held_qpos < 0:
            raise MotionError("the planning scene has no target mesh to carry",
                              "build it with target_mesh and T_world_target")
        self.T_tcp_held = None if T_tcp_obj is None else np.asarray(T_tcp_obj, dtype=float)
        if self.T_tcp_held is None and self.held_qpos >= 0:
            self.data.qpos[self.held_qpos : self.held_qpos + 7] = [*PARKED, 1.0, 0.0, 0.0, 0.0]

    def _set(self, q: ArrayLike, opening: float) -> None:
        self.data.qpos[self.arm_qpos_adr] = q
        self.data.qpos[self.finger_qpos_adr] = 0.5 * float(np.clip(opening, 0.0, self.robot.gripper.max_opening))
        mujoco.mj_kinematics(self.model, self.data)
        if self.T_tcp_held is not None:
            T_tcp = np.eye(4)
            T_tcp[:3, :3] = self.data.site_xmat[self.tcp_site_id].reshape(3, 3)
            T_tcp[:3, 3] = self.data.site_xpos[self.tcp_site_id]
            T = T_tcp @ self.T_tcp_held
            a = self.held_qpos
            self.data.qpos[a : a + 3] = T[:3, 3]
            self.data.qpos[a + 3 : a + 7] = matrix_to_quat_wxyz(T[:3, :3])
            mujoco.mj_kinematics(self.model, self.data)  # moves the carried copy
        mujoco.mj_collision(self.model, self.data)

    def collisions(
        self, q: ArrayLike, opening: float | None = None, allow_target: bool = False, clearance: float | None = None,
        target_depth: float | None = None,
    ) -> list[tuple[str, str, float]]:
        """The offending contacts at ``q``: (geom, geom, distance). Empty = free.

        ``opening``: the finger gap (default: fully open). ``allow_target``: the
        hand may touch the target (approach, closing, lift); the arm never may.
        ``target_depth``: with ``allow_target``, how deep (m) the hand may reach
        into the target's convex parts (the approach: a few mm for pose error);
        ignored when the target is a single hull (a mug's hull fills its opening,
        so no depth means anything there). ``clearance``: distance to keep from
        obstacles (default the scene's); the table and the target need only not be penetrated.
        """
        depth_limited = target_depth is not None and self.target_is_parts
        self.checks += 1
        q = np.asarray(q, dtype=float)
        if np.any(q < self.robot.joint_lower - LIMIT_SLACK) or np.any(q > self.robot.joint_upper + LIMIT_SLACK):
            return [("joint_limits", "", 0.0)]
        self._set(q, self.robot.gripper.max_opening if opening is None else opening)
        ncon = self.data.ncon
        if ncon == 0:
            return []
        clearance = self.clearance if clearance is None else clearance
        geom = self.data.contact.geom[:ncon]
        dist = self.data.contact.dist[:ncon]
        c1, c2 = self.category[geom[:, 0]], self.category[geom[:, 1]]
        bad = []
        holding = self.T_tcp_held is not None
        for k in range(ncon):
            a, b, d = c1[k], c2[k], float(dist[k])
            if holding and (a == TARGET or b == TARGET):
                continue  # the object left its old place
            if a == HELD or b == HELD:
                other = b if a == HELD else a
                if (other == OBSTACLE and d < clearance) or (other == TABLE and d < 0.0 and not allow_target):
                    bad.append((self._name(int(geom[k, 0])), self._name(int(geom[k, 1])), d))
                continue  # the hand holds it: contacts with the robot are the grasp
            robot_a, robot_b = a in (ARM, HAND), b in (ARM, HAND)
            if not (robot_a or robot_b):
                continue
            if robot_a and robot_b:
                if (a == HAND and b == HAND) or d >= 0.0:
                    continue
                if tuple(sorted((int(geom[k, 0]), int(geom[k, 1])))) in self.ignored_pairs:
                    continue
            else:
                other, mine = (b, a) if robot_a else (a, b)
                if other == OBSTACLE:
                    if d >= clearance:
                        continue
                elif other == TARGET:
                    if d >= 0.0 or (allow_target and mine == HAND and (not depth_limited or d >= -target_depth)):
                        continue
                elif other == TABLE:
                    if d >= 0.0 or tuple(sorted((int(geom[k, 0]), int(geom[k, 1])))) in self.ignored_pairs:
                        continue
            bad.append((self._name(int(geom[k, 0])), self._name(int(geom[k, 1])), d))
        return bad

    def is_valid(self, q: ArrayLike, opening: float | None = None, allow_target: bool = False,
                 clearance: float | None = None, target_depth: float | None = None) -> bool:
        return not self.collisions(q, opening, allow_target, clearance, target_depth)

    def finger_sweep(self, gap_a: float, gap_b: float) -> Array:
        """Finger gaps whose checks together cover every gap between ``gap_a`` and ``gap_b``: each
        finger box is ``finger_thickness`` thick and slides by half the change in gap, so at gaps at
        most twice the thickness apart the boxes of neighbouring gaps touch or overlap, and together
        they fill the volume the fingers sweep while opening or closing between the two."""
        g = self.robot.gripper
        lo, hi = sorted(float(np.clip(x, 0.0, g.max_opening)) for x in (gap_a, gap_b))
        steps = max(1, int(np.ceil((hi - lo) / (2.0 * g.finger_thickness))))
        return np.linspace(lo, hi, steps + 1)

    def path_clear_for_gaps(self, path: ArrayLike, gap_a: float, gap_b: float, resolution: float) -> bool:
        """Whether the joint polyline ``path`` is collision-free with the fingers at every gap between
        ``gap_a`` and ``gap_b`` (``finger_sweep``), each edge checked at ``resolution`` (rad) as the
        planner checks its own: so the fingers may open or close anywhere along it."""
        P = np.asarray(path, dtype=float)
        for gap in self.finger_sweep(gap_a, gap_b):
            valid = lambda q, gap=gap: self.is_valid(q, gap)  # noqa: E731
            if not valid(P[0]) or not all(segment_is_valid(a, b, valid, resolution) for a, b in zip(P[:-1], P[1:])):
                return False
        return True

    def sweep_clear(self, path: ArrayLike, gap_now: float, gap_goal: float, resolution: float,
                    reading: float = 0.002) -> tuple[float, float] | None:
        """The gap range (low, high) ``path`` is clear at for fingers going from ``gap_now`` to
        ``gap_goal`` while it runs, widened by ``reading`` (m) each side for a gripper's error in
        reading its own gap; None where some gap in it collides."""
        hi_limit = self.robot.gripper.max_opening
        lo = float(max(0.0, min(gap_now, gap_goal) - reading))
        hi = float(min(hi_limit, max(gap_now, gap_goal) + reading))
        return (lo, hi) if self.path_clear_for_gaps(path, lo, hi, resolution) else None

    def is_arm_geom(self, name: str) -> bool:
        """Whether the geom called ``name`` is part of the arm (links, not the hand or fingers)."""
        g = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_GEOM, name)
        return g >= 0 and self.category[g] == ARM

    def tcp_pose(self, q: ArrayLike) -> Array:
        """``T_world_tcp`` at arm configuration ``q``."""
        self.data.qpos[self.arm_qpos_adr] = q
        mujoco.mj_kinematics(self.model, self.data)
        T = np.eye(4)
        T[:3, :3] = self.data.site_xmat[self.tcp_site_id].reshape(3, 3)
        T[:3, 3] = self.data.site_xpos[self.tcp_site_id]
        return T

    def _name(self, g: int) -> str:
        return mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_GEOM, g) or f"geom{g}"


def _is_descendant(model: mujoco.MjModel, body: int, ancestor: int) -> bool:
    while body > 0:
        if body == ancestor:
            return True
        body = int(model.body_parentid[body])
    return ancestor == 0

