"""Grasp + motion benchmark: given ground-truth poses, can the arm pick every library object up?

    python benchmarks/bench_grasp_motion.py                 # both robots, every object in 3 resting poses, 4 packed scenes
    python benchmarks/bench_grasp_motion.py --quick         # 1 pose per object, 1 packed scene
    python benchmarks/bench_grasp_motion.py --render out/   # also save frames of the first trial (and a contact sheet)

This stage is measured in isolation (issue 5): the benchmark hands
``plan_grasps`` the *true* object pose and the scene points sampled from the
true posed meshes (what a perfect camera and perception would give), then
the motion stage plans from those observations only (``PlanningScene``) and
executes on the simulator through ``SimDriver``. Ground truth is used again
only to score:

- **lift success**: the target rose >= 10 cm and is still up after holding 1 s;
- **contact before closing**: any contact of an arm or hand geom with anything
  but the target (table included) while the gripper had not started closing;
- **agreement**: how often the robot's own verdict (``Outcome.success``, from
  finger gap and contact) equals the ground-truth score.

Timing: grasp selection (``plan_grasps``) + planning scene + ``plan_pick``, wall time per trial.
Objects that are ungraspable by design (``wide_box``) are reported on their
own: the right answer there is a refusal with a reason, not a lift.
Strategies: ``full`` (all candidates) and ``wsgs_box`` (the plain WSGS box grasp).
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import sys
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import trimesh  # noqa: E402
from tqdm import tqdm  # noqa: E402

from saygrasp.core.pose import ObjectPose  # noqa: E402
from saygrasp.core.transforms import apply, rot_z  # noqa: E402
from saygrasp.core.errors import SaygraspError  # noqa: E402
from saygrasp.objects.library import ObjectLibrary  # noqa: E402
from saygrasp.robot.collision import PlanningScene  # noqa: E402
from saygrasp.robot.drivers.sim import SimDriver  # noqa: E402
from saygrasp.robot.execution import execute_pick  # noqa: E402
from saygrasp.robot.planning import plan_pick  # noqa: E402
from saygrasp.sim import ground_truth as gt  # noqa: E402
from saygrasp.sim.scene import CameraSpec, ObjectSpec, PlacementSpec, Scene  # noqa: E402
from saygrasp.sim.world import World  # noqa: E402

log = logging.getLogger("bench_grasp_motion")

UNGRASPABLE = {"wide_box"}  # wider than both grippers along every axis, by design
LIFT_SCORE = 0.10  # m the object must rise (and stay up)
REGION = (0.40, -0.18, 0.60, 0.18)  # x_min, y_min, x_max, y_max for single objects
CLUTTER_REGION = (0.36, -0.24, 0.66, 0.24)
# Only for the rendered frames: from the robot's right, level with the lift.
SIDE_CAMERA = CameraSpec(name="side", position=(0.5, -1.15, 0.12), look_at=(0.5, 0.0, 0.16))
CAMERAS = [CameraSpec(look_at=(0.5, 0.0, 0.0)), SIDE_CAMERA]


@dataclass
class Trial:
    robot: str
    strategy: str
    setting: str  # "single" or "packed"
    scene: str
    target: str
    object_name: str
    planned: bool = False
    refused_reason: str = ""
    robot_success: bool = False
    robot_reason: str = ""
    lifted: bool = False  # ground truth score
    rise: float = 0.0
    contact_before_close: list[str] = field(default_factory=list)
    plan_ms: float = float("nan")  # wall: grasp selection + planning scene + plan_pick
    plan_cpu_ms: float = float("nan")  # the same in this process's CPU time (the machine is shared)
    grasp_ms: float = float("nan")
    grasp_index: int = -1
    grasp_kind: str = ""


def sample_points(mesh: trimesh.Trimesh, T: np.ndarray, n: int, seed: int) -> np.ndarray:
    pts, _ = trimesh.sample.sample_surface(mesh, n, seed=seed)
    return apply(T, pts)


def gt_object_pose(library: ObjectLibrary, name: str, T: np.ndarray) -> ObjectPose:
    from saygrasp.perception.bbox import model_box, posed_box

    mesh = library.mesh(name)
    return ObjectPose(name, T, posed_box(model_box(np.asarray(mesh.vertices)), T), fitness=1.0, rmse=0.0)


class ContactWatch:
    """Monitor for SimDriver: records arm/hand contacts with anything but the target before closing."""

    def __init__(self, world: World, target_body: int, frames_every: float = 0.0, camera: str | None = None):
        m = world.model
        base = m.body(world.robot.base_body).id
        self.robot_body = np.zeros(m.nbody, dtype=bool)
        for b in range(m.nbody):
            a = b
            while a > 0 and a != base:
                a = int(m.body_parentid[a])
            self.robot_body[b] = a == base
        self.target_body = target_body
        self.world = world
        self.hits: set[str] = set()
        self.frames: list[np.ndarray] = []
        self.frames_every = frames_every
        self.camera = camera
        self._next_frame = 0.0

    def __call__(self, driver: SimDriver) -> None:
        d, m = driver.data, driver.model
        if self.frames_every and driver.sim_time >= self._next_frame:
            self.frames.append(self.world.render_rgb(self.camera).copy())
            self._next_frame = driver.sim_time + self.frames_every
        if driver.closed_once or d.ncon == 0:
            return
        geom = d.contact.geom[: d.ncon]
        body = m.geom_bodyid[geom]
        rob = self.robot_body[body]
        for k in np.nonzero(rob[:, 0] ^ rob[:, 1])[0]:
            other = body[k, 1] if rob[k, 0] else body[k, 0]
            if other == self.target_body:
                continue
            if d.contact.dist[k] < 0.0:
                self.hits.add(f"{m.geom(int(geom[k, 0])).name}|{m.geom(int(geom[k, 1])).name}")


def run_trial(world: World, library: ObjectLibrary, target: str, strategy: str, setting: str, scene_name: str,
              seed: int, frames_every: float = 0.0, keep=None, grasp_options=None) -> tuple[Trial, list[np.ndarray]]:
    """One pick. ``keep(grasp, T_world_obj) -> bool``, if given, passes only some grasps on to the
    motion planner (tests of one grasp family: the rim, the handle; ``grasp_options`` can ask
    ``plan_grasps`` for more than the default dozen feasible grasps to pick from)."""
    from saygrasp.grasp import plan_grasps

    robot = world.robot
    poses = gt.object_poses(world)
    name = gt.library_name(world, target)
    trial = Trial(robot.name, strategy, setting, scene_name, target, name)
    table_h = float(world.scene.table.height)
    # What a perfect observation would hold: surface samples of every posed object.
    points = {inst: sample_points(library.mesh(gt.library_name(world, inst)), T, 600, seed + i)
              for i, (inst, T) in enumerate(sorted(poses.items()))}
    scene_pts = np.vstack(list(points.values()))
    scene_pts = scene_pts[scene_pts[:, 2] > table_h + 0.002]
    mesh = library.mesh(name)
    parts = library.collision_meshes(name)  # library data, loaded before the clock starts like the mesh
    T_obj = poses[target]
    pose = gt_object_pose(library, name, T_obj)
    target_body = world.instances[target].body_id
    z0 = float(world.data.xpos[target_body][2])
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        gplan = plan_grasps(pose, mesh, scene_pts, table_h, robot.gripper, strategy=strategy,
                            rng=np.random.default_rng(seed), options=grasp_options)
        trial.grasp_ms = (time.perf_counter() - t0) * 1000
        pscene = PlanningScene.from_observation(robot.name, table_h, scene_pts, target_points=points[target],
                                                target_mesh=mesh, T_world_target=T_obj,
                                                T_world_base=robot.T_world_base,
                                                target_parts=parts)
        candidates = [g for g in gplan.candidates if keep is None or keep(g, T_obj)]
        plan = plan_pick(robot, pscene, candidates, world.arm_qpos())
    except SaygraspError as err:
        trial.plan_ms = (time.perf_counter() - t0) * 1000
        trial.plan_cpu_ms = (time.process_time() - c0) * 1000
        trial.refused_reason = err.problem
        return trial, []
    trial.plan_ms = (time.perf_counter() - t0) * 1000
    trial.plan_cpu_ms = (time.process_time() - c0) * 1000
    trial.planned = True
    trial.grasp_index, trial.grasp_kind = plan.grasp_index, plan.grasp.kind
    watch = ContactWatch(world, target_body, frames_every, world.scene.cameras[-1].name)
    driver = SimDriver(world, monitor=watch)
    outcome = execute_pick(driver, plan)
    # Hold a second (the driver keeps its last targets), then score with ground truth.
    driver._run(1.0)
    rise = float(world.data.xpos[target_body][2]) - z0
    trial.rise = rise
    trial.lifted = rise >= LIFT_SCORE
    trial.robot_success, trial.robot_reason = outcome.success, outcome.reason
    trial.contact_before_close = sorted(watch.hits)
    return trial, watch.frames


def resting_rotations(mesh: trimesh.Trimesh, k: int) -> list[np.ndarray]:
    """Up to ``k`` resting orientations: the model's own (upright, as designed), then trimesh's
    stable poses by probability (>= 2 %) whose up direction differs by over 20 degrees from those
    already taken. Round shapes have one (they rest the same on every side)."""
    rots = [np.eye(3)]
    if k > 1:
        Ts, probs = trimesh.poses.compute_stable_poses(mesh, n_samples=1, threshold=0.0)
        for T, p in zip(Ts, probs):
            if len(rots) >= k or p < 0.02:
                break
            up = T[:3, :3].T @ [0.0, 0.0, 1.0]  # the model axis that points up in this pose
            if all(np.dot(up, R.T @ [0.0, 0.0, 1.0]) < np.cos(np.deg2rad(20)) for R in rots):
                rots.append(T[:3, :3])
    return rots


def single_scenes(library: ObjectLibrary, robot: str, poses: int, seed: int, names=None):
    from saygrasp.core.transforms import matrix_to_quat_wxyz

    rng = np.random.default_rng(seed)
    for name in names or library.names():
        for k, R in enumerate(resting_rotations(library.mesh(name), poses)):
            R = rot_z(rng.uniform(-np.pi, np.pi)) @ R  # random yaw on the table
            x, y = rng.uniform(REGION[:2], REGION[2:])
            obj = ObjectSpec(name=name, position=[float(x), float(y)],
                             quat_wxyz=[float(v) for v in matrix_to_quat_wxyz(R)])
            yield f"{name}/pose{k}", Scene(robot={"name": robot}, objects=[obj], cameras=CAMERAS), None


def packed_scenes(library: ObjectLibrary, robot: str, scenes: int, count: int, seed: int):
    """``scenes`` packed layouts of ``count`` random library objects (seeds whose objects do not fit are skipped)."""
    from saygrasp.core.errors import SceneError
    from saygrasp.sim.clutter import place_scene_objects

    made, s = 0, seed
    while made < scenes and s < seed + 50 * scenes:
        sc = Scene(robot={"name": robot}, cameras=CAMERAS,
                   placement=PlacementSpec(layout="packed", seed=s, count=count, region=CLUTTER_REGION))
        s += 1
        try:
            place_scene_objects(sc, library, seed=s - 1)
        except SceneError:
            continue
        yield f"packed{made}", sc, s - 1
        made += 1


def build_world(sc: Scene, library: ObjectLibrary, seed: int | None, tries: int = 5) -> World:
    """World.from_scene, retried a few times: in a shared checkout the built-in assets may be
    being regenerated at the moment a mesh file is opened."""
    from saygrasp.core.errors import SceneError

    for k in range(tries):
        try:
            return World.from_scene(sc, library, seed=seed)
        except (SceneError, ValueError, FileNotFoundError) as err:
            if k == tries - 1:
                raise
            log.warning("world build failed (%s); retrying", err)
            time.sleep(3.0)
    raise AssertionError("unreachable")


def summarise(trials: list[Trial]) -> dict:
    graspable = [t for t in trials if t.object_name not in UNGRASPABLE]
    wide = [t for t in trials if t.object_name in UNGRASPABLE]
    n = len(graspable)
    times = [t.plan_ms for t in graspable if np.isfinite(t.plan_ms)]
    executed = [t for t in graspable if t.planned]
    # Poses no parallel-jaw grasp can take from the table (the grasp stage says the object lies flat,
    # wider than the stroke every way across, too thin to get under): reported, and also left out once.
    flat = [t for t in graspable if "lies flat" in t.refused_reason]
    rest = [t for t in graspable if t not in flat]
    return {
        "trials": n,
        "lift_success": sum(t.lifted for t in graspable) / n if n else float("nan"),
        "lying_flat_refused": len(flat),
        "lift_success_without_flat": sum(t.lifted for t in rest) / len(rest) if rest else float("nan"),
        "lift_success_of_planned": (sum(t.lifted for t in executed) / len(executed)) if executed else float("nan"),
        "planned": len(executed),
        "robot_says_success": sum(t.robot_success for t in graspable),
        "agreement": (sum(t.robot_success == t.lifted for t in executed) / len(executed)) if executed else float("nan"),
        "contact_before_close_trials": sum(bool(t.contact_before_close) for t in executed),
        "plan_ms_median": float(np.median(times)) if times else float("nan"),
        "plan_ms_p90": float(np.percentile(times, 90)) if times else float("nan"),
        "plan_cpu_ms_median": float(np.median([t.plan_cpu_ms for t in graspable])) if graspable else float("nan"),
        "refused": sum(not t.planned for t in graspable),
        "ungraspable_refused": f"{sum(not t.planned for t in wide)}/{len(wide)}",
        "failures": [f"{t.scene}:{t.target}: {t.refused_reason or t.robot_reason}" for t in graspable if not t.lifted][:12],
    }


def run(robots, strategies, poses: int, clutter_scenes: int, clutter_count: int, seed: int, names=None,
        render: Path | None = None, progress: bool = True, render_setting: str = "single") -> tuple[dict, list[Trial]]:
    library = ObjectLibrary.builtin()
    from saygrasp.arms.registry import add_robot

    for robot in robots:  # import every robot module now, not halfway through a long run
        add_robot(mujoco.MjSpec(), robot)
    trials: list[Trial] = []
    rendered = False
    jobs = []
    for robot in robots:
        for scene_name, sc, sseed in list(single_scenes(library, robot, poses, seed, names)):
            jobs.append((robot, "single", scene_name, sc, sseed))
        for scene_name, sc, sseed in packed_scenes(library, robot, clutter_scenes, clutter_count, seed):
            jobs.append((robot, "packed", scene_name, sc, sseed))
    bar = tqdm(total=len(jobs) * len(strategies), disable=not progress, desc="grasp+motion")
    for robot, setting, scene_name, sc, sseed in jobs:
        probe = build_world(sc, library, sseed)
        targets = probe.instance_names
        for strategy in strategies:
            for target in targets:
                world = build_world(sc, library, sseed)  # fresh: each trial starts from the same layout
                film = 0.12 if (render is not None and not rendered and setting == render_setting) else 0.0
                trial, frames = run_trial(world, library, target, strategy, setting, scene_name, seed, film)
                trials.append(trial)
                if frames:
                    save_frames(frames, render, f"{robot}_{scene_name.replace('/', '_')}_{target}")
                    rendered = True
                world.close()
            bar.update(1)
        probe.close()
    bar.close()
    summary: dict = {}
    for robot in robots:
        for strategy in strategies:
            for setting in ("single", "packed"):
                sel = [t for t in trials if t.robot == robot and t.strategy == strategy and t.setting == setting]
                if sel:
                    summary[f"{robot}/{strategy}/{setting}"] = summarise(sel)
    return summary, trials


def save_frames(frames: list[np.ndarray], out: Path, stem: str) -> None:
    from PIL import Image

    out.mkdir(parents=True, exist_ok=True)
    for i, f in enumerate(frames):
        Image.fromarray(f).save(out / f"{stem}_{i:03d}.png")
    # A contact sheet of 12 evenly spaced frames, to look at the whole motion at once.
    pick = np.linspace(0, len(frames) - 1, min(12, len(frames))).round().astype(int)
    h, w = frames[0].shape[:2]
    cols = 4
    rows = int(np.ceil(len(pick) / cols))
    sheet = np.zeros((rows * h // 2, cols * w // 2, 3), np.uint8)
    for j, i in enumerate(pick):
        small = np.asarray(Image.fromarray(frames[i]).resize((w // 2, h // 2)))
        r, c = divmod(j, cols)
        sheet[r * h // 2:(r + 1) * h // 2, c * w // 2:(c + 1) * w // 2] = small
    Image.fromarray(sheet).save(out / f"{stem}_sheet.png")


def print_summary(summary: dict) -> None:
    hdr = (f"{'robot/strategy/setting':32s} {'n':>4s} {'lift':>7s} {'flat':>4s} {'-flat':>7s} {'of plan':>7s} "
           f"{'agree':>6s} {'contact':>7s} {'med ms':>7s} "
           f"{'p90 ms':>7s} {'cpu ms':>7s} {'refused':>7s} {'wide':>5s}")
    print(hdr)
    for key, s in summary.items():
        print(f"{key:32s} {s['trials']:4d} {100 * s['lift_success']:6.1f}% {s['lying_flat_refused']:4d} "
              f"{100 * s['lift_success_without_flat']:6.1f}% {100 * s['lift_success_of_planned']:6.1f}% "
              f"{100 * s['agreement']:5.1f}% "
              f"{s['contact_before_close_trials']:7d} {s['plan_ms_median']:7.1f} {s['plan_ms_p90']:7.1f} "
              f"{s['plan_cpu_ms_median']:7.1f} "
              f"{s['refused']:7d} {s['ungraspable_refused']:>5s}")
    for key, s in summary.items():
        for f in s["failures"]:
            print(f"  {key}: {f}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="1 resting pose per object, 1 packed scene")
    ap.add_argument("--robots", nargs="+", default=["panda", "ur5e"])
    ap.add_argument("--strategies", nargs="+", default=["full", "wsgs_box"])
    ap.add_argument("--poses", type=int, default=3)
    ap.add_argument("--clutter-scenes", type=int, default=4)
    ap.add_argument("--clutter-count", type=int, default=6)
    ap.add_argument("--objects", nargs="*", default=None, help="only these library objects (single setting)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--render", type=Path, default=None, help="save frames of the first trial here")
    ap.add_argument("--render-setting", choices=["single", "packed"], default="single",
                    help="film the first trial of this setting")
    ap.add_argument("--json", type=Path, default=None, help="write the summary and every trial here")
    args = ap.parse_args(argv)
    logging.basicConfig(level=logging.WARNING)
    if args.quick:
        args.poses, args.clutter_scenes = 1, 1
    t0 = time.perf_counter()
    summary, trials = run(args.robots, args.strategies, args.poses, args.clutter_scenes, args.clutter_count,
                          args.seed, args.objects, args.render, render_setting=args.render_setting)
    print_summary(summary)
    print(f"total {time.perf_counter() - t0:.0f} s")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps({"summary": summary, "trials": [asdict(t) for t in trials]}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
