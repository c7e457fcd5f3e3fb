"""Robot time on the clock: the hand-written trapezoid timing against TOPP-RA, on real picks (issue 22).

    python benchmarks/bench_trajectory_timing.py            # the demo scene + 5 wsgs_table episodes, Panda
    python benchmarks/bench_trajectory_timing.py --cases 3  # the demo + 2

For each pick (a typed command; the pipeline plans it as in the product, dry run) the same
collision-checked geometric paths are timed twice: by the timing the project used before
TOPP-RA (``old_time_parameterise``, a copy of it kept here only, as the baseline) and by
today's ``time_parameterise``. Each plan then runs on a fresh copy of the same simulated
world (``SimDriver``, the simulation clock). Printed per pick and timing: the trajectories'
durations, the peak joint speed, acceleration and jerk (finite differences of the control
samples) as a fraction of the arm's limits, the motion on the sim clock until the target is
10 cm up (ground truth, the papers' criterion), the compute (end of speech -> grasp planned,
wall), the total, and the new/old ratio. "lower bound" is compute plus the time-optimal
trajectories alone (transit + approach + the lift's first 10 cm), at the plan's speed fractions:
no gripper closing, no settling.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

import saygrasp.robot.planning as planning  # noqa: E402
from saygrasp.app.config import PipelineConfig  # noqa: E402
from saygrasp.app.pipeline import Pipeline  # noqa: E402
from saygrasp.app.sim_run import load_world_scene  # noqa: E402
from saygrasp.eval.suites import load_suite, wsgs_table_episodes  # noqa: E402
from saygrasp.objects.library import ObjectLibrary  # noqa: E402
from saygrasp.robot.drivers.sim import SimDriver  # noqa: E402
from saygrasp.robot.execution import execute_pick  # noqa: E402
from saygrasp.robot.planning import MotionOptions  # noqa: E402
from saygrasp.robot.trajectory import Trajectory, remove_duplicates, turn_angles  # noqa: E402
from saygrasp.sim import ground_truth as gt  # noqa: E402
from saygrasp.sim.world import World  # noqa: E402
from saygrasp.speech.tts import speak  # noqa: E402

ASSETS = Path(__file__).resolve().parents[1] / "src" / "saygrasp" / "assets"
LIFTED = 0.10  # m: "object 10 cm up"
STAGES = ("transit", "approach", "lift")
OVERLAP = "new, open in transit"
NEAR = "new, open in transit, faster lift"  # the product now: MotionOptions.lift_speed_scale
# The fractions of the limits the old timing ran at (MotionOptions before TOPP-RA): transit, near the object.
OLD_FRACTIONS = {"transit": 0.5, "approach": 0.15, "lift": 0.15, "retreat": 0.15}


# ----------------------------------------------------------- the old timing (baseline only)
def _profile(length: float, v: float, a: float) -> tuple[float, float, float]:
    if length <= 0.0:
        return 0.0, 0.0, 0.0
    t_acc = v / a
    if a * t_acc * t_acc >= length:
        t_acc = float(np.sqrt(length / a))
        return t_acc, 0.0, a * t_acc
    return t_acc, (length - a * t_acc * t_acc) / v, v


def _sample_profile(t, t_acc, t_cruise, v, a):
    t_end = 2 * t_acc + t_cruise
    t = np.clip(t, 0.0, t_end)
    s = np.where(t < t_acc, 0.5 * a * t * t, np.where(
        t < t_acc + t_cruise, 0.5 * a * t_acc * t_acc + v * (t - t_acc),
        0.5 * a * t_acc * t_acc + v * t_cruise + v * (t - t_acc - t_cruise) - 0.5 * a * (t - t_acc - t_cruise) ** 2))
    sd = np.where(t < t_acc, a * t, np.where(t < t_acc + t_cruise, v, v - a * (t - t_acc - t_cruise)))
    return s, np.maximum(sd, 0.0)


def _polyline_profile(P, vmax, amax, dt):
    seg = np.diff(P, axis=0)
    seg_len = np.linalg.norm(seg, axis=1)
    cum = np.concatenate([[0.0], np.cumsum(seg_len)])
    dirs = seg / seg_len[:, None]
    ad = np.maximum(np.abs(dirs), 1e-12)
    sv, sa = float(np.min(vmax / ad)), float(np.min(amax / ad))
    t_acc, t_cr, v = _profile(float(cum[-1]), sv, sa)
    T = 2 * t_acc + t_cr
    n = max(1, int(np.ceil(T / dt)))
    tt = np.append(np.arange(n) * dt, n * dt)
    s, sd = _sample_profile(np.minimum(tt, T), t_acc, t_cr, v, sa)
    k = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(seg) - 1)
    pos = P[k] + (s - cum[k])[:, None] * dirs[k]
    pos[-1] = P[-1]
    vel = sd[:, None] * dirs[k]
    vel[-1] = 0.0
    return tt, pos, vel


def old_time_parameterise(path, velocity_limits, acceleration_limits, dt, speed_scale=1.0,
                          stop_at_waypoints=True, corner_angle=np.deg2rad(12.0)) -> Trajectory:
    """The timing before TOPP-RA (git show 93b8366:src/saygrasp/robot/trajectory.py): one synchronised
    trapezoid per run between sharp corners, at the speed the most demanding segment allows."""
    P = remove_duplicates(path)
    vmax = np.asarray(velocity_limits, float) * speed_scale
    amax = np.asarray(acceleration_limits, float) * speed_scale
    if len(P) == 1:
        return Trajectory.hold(P[0], 0.0, dt)
    limit = corner_angle if stop_at_waypoints else np.pi
    cuts = [0] + [k + 1 for k, a in enumerate(turn_angles(P)) if a > limit] + [len(P) - 1]
    times, pos, vel, t0 = [], [], [], 0.0
    for a, b in zip(cuts[:-1], cuts[1:]):
        tt, p, v = _polyline_profile(P[a: b + 1], vmax, amax, dt)
        times.append(t0 + tt[:-1])
        pos.append(p[:-1])
        vel.append(v[:-1])
        t0 += tt[-1]
    times.append(np.array([t0]))
    pos.append(P[-1][None])
    vel.append(np.zeros((1, P.shape[1])))
    return Trajectory(np.concatenate(times), np.vstack(pos), np.vstack(vel), dt)


# ----------------------------------------------------------- the picks
@dataclass
class Case:
    name: str
    scene: Any
    command: str
    target: str  # instance name in the world


def cases(n: int) -> list[Case]:
    out = [Case("demo", str(ASSETS / "demo_scene.yaml"), "pick up the red apple left of the mug", "red_apple_left")]
    suite, _ = load_suite("wsgs_table")
    for spec in wsgs_table_episodes(suite, "panda"):
        if spec.command is not None and len(out) < n:
            out.append(Case(spec.id, spec.scene, spec.command, "target"))
    return out


class Recorder:
    """Wraps ``planning.time_parameterise``: remembers each trajectory's geometric path and arguments."""

    def __init__(self) -> None:
        self.calls: dict[int, tuple[tuple, dict]] = {}
        self.original = planning.time_parameterise
        self.seconds = 0.0  # wall time in time_parameterise (part of the compute)

    def __call__(self, *args, **kwargs) -> Trajectory:
        t = time.perf_counter()
        tr = self.original(*args, **kwargs)
        self.seconds += time.perf_counter() - t
        self.calls[id(tr)] = (args, kwargs)
        return tr

    def full(self, tr: Trajectory, robot) -> Trajectory:
        """``tr``'s path timed by TOPP-RA at the arm's full limits (no fraction)."""
        (path, _, _, dt), kwargs = self.calls[id(tr)][0][:4], self.calls[id(tr)][1]
        return self.original(path, robot.velocity_limits, robot.acceleration_limits, dt, **kwargs)

    def at(self, tr: Trajectory, robot, scale: float) -> Trajectory:
        """``tr``'s path timed by TOPP-RA at ``scale`` of the arm's velocity and acceleration limits."""
        (path, _, _, dt), kwargs = self.calls[id(tr)][0][:4], self.calls[id(tr)][1]
        return self.original(path, scale * robot.velocity_limits, scale * robot.acceleration_limits, dt, **kwargs)

    def old(self, tr: Trajectory, robot, scale: float | None = None) -> Trajectory:
        """``tr``'s path timed the old way: at the old fraction ``scale`` of the arm's limits (both), or
        (None) within the same scaled limits the new timing had."""
        (path, vmax, amax, dt), kwargs = self.calls[id(tr)][0][:4], self.calls[id(tr)][1]
        if scale is not None:
            vmax, amax = scale * robot.velocity_limits, scale * robot.acceleration_limits
        return old_time_parameterise(path, vmax, amax, dt, stop_at_waypoints=kwargs["stop_at_waypoints"])


def peaks(tr: Trajectory, robot) -> tuple[float, float, float]:
    """Peak |qd|, |qdd|, |qddd| over the control samples, each as a fraction of the joint's limit (max over joints)."""
    qd = np.diff(tr.positions, axis=0) / tr.dt
    qdd = np.diff(qd, axis=0) / tr.dt
    qddd = np.diff(qdd, axis=0) / tr.dt
    frac = lambda x, lim: float(np.max(np.abs(x) / lim)) if len(x) and len(lim) else float("nan")  # noqa: E731
    return (frac(qd, robot.velocity_limits), frac(qdd, robot.acceleration_limits),
            frac(qddd, getattr(robot, "jerk_limits", np.zeros(0))))


def tcp_positions(world: World, tr: Trajectory) -> np.ndarray:
    """Where the TCP is (world, m) at each sample of ``tr``: forward kinematics only, (T, 3)."""
    m, d = world.model, mujoco.MjData(world.model)
    adr, site = world.robot.arm_qpos_adr(m), m.site(world.robot.tcp_site).id
    p = []
    for q in tr.positions:
        d.qpos[adr] = q
        mujoco.mj_kinematics(m, d)
        p.append(d.site_xpos[site].copy())
    return np.asarray(p).reshape(-1, 3)


def tcp_peaks(world: World, tr: Trajectory) -> tuple[float, float]:
    """Peak TCP speed (m/s) and acceleration (m/s^2) along ``tr`` (kinematics, finite differences)."""
    v = np.diff(tcp_positions(world, tr), axis=0) / tr.dt
    a = np.diff(v, axis=0) / tr.dt
    return float(np.max(np.linalg.norm(v, axis=1), initial=0.0)), float(np.max(np.linalg.norm(a, axis=1), initial=0.0))


def time_to_height(world: World, tr: Trajectory, rise: float) -> float:
    """When the TCP along ``tr`` (the lift) is first ``rise`` above where it started (s; kinematics only)."""
    z = tcp_positions(world, tr)[:, 2]
    k = int(np.argmax(z - z[0] >= rise)) if np.any(z - z[0] >= rise) else len(z) - 1
    return float(tr.times[k])


class Tracking:
    """The TCP's tracking error (m) while the arm follows each move: where the hand is against where the
    commanded sample puts it, per move (transit, approach, lift in order), max over its samples."""

    def __init__(self, world: World, driver: SimDriver, checked: dict[str, Any] | None = None) -> None:
        m = world.model
        self.m, self.d = m, mujoco.MjData(m)
        self.adr, self.site = world.robot.arm_qpos_adr(m), m.site(world.robot.tcp_site).id
        self.moves: list[float] = []
        # The TCP along each move's collision-checked joint path (transit, approach, lift): how far the
        # hand strays from what was checked, the quantity the contact clearance must hold.
        self.checked = [np.array([self._tcp(q) for q in checked[k]]) if checked and k in checked else None
                        for k in STAGES]
        self.off_path: list[float] = []
        self.samples: Any = None
        self.k = 0
        move = driver.move_joints

        def tracked(trajectory: Trajectory) -> bool:
            self.samples, self.k = trajectory.positions, 0
            self.moves.append(0.0)
            self.off_path.append(0.0)
            try:
                return move(trajectory)
            finally:
                self.samples = None

        driver.move_joints = tracked  # type: ignore[method-assign]

    def _tcp(self, q) -> Any:
        self.d.qpos[self.adr] = q
        mujoco.mj_kinematics(self.m, self.d)
        return self.d.site_xpos[self.site].copy()

    def __call__(self, driver: SimDriver) -> None:
        if self.samples is None or self.k >= len(self.samples):
            return
        now = self._tcp(driver.joint_positions())
        err = float(np.linalg.norm(now - self._tcp(self.samples[self.k])))
        self.moves[-1] = max(self.moves[-1], err)
        self.k += 1
        n = len(self.moves) - 1
        if n < len(self.checked) and self.checked[n] is not None:
            self.off_path[-1] = max(self.off_path[-1], _to_polyline(now, self.checked[n]))


def _to_polyline(p, P) -> float:
    """Distance (m) from point ``p`` to the polyline ``P`` (k, 3)."""
    a, ab = P[:-1], np.diff(P, axis=0)
    t = np.clip(np.einsum("ij,ij->i", p - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-18), 0.0, 1.0)
    return float(np.min(np.linalg.norm(a + t[:, None] * ab - p, axis=1))) if len(a) else float(np.linalg.norm(p - P[0]))


def execute(case: Case, plan, library: ObjectLibrary, seed: int | None,
            checked: dict[str, Any] | None = None) -> dict[str, Any]:
    """Run ``plan`` on a fresh world: sim-clock time until the target is 10 cm up, and in all; the TCP's
    tracking error per move; the finger gap's change during the lift (slip)."""
    world = World.from_scene(load_world_scene(case.scene, library), library, seed=seed)
    z0 = gt.object_pose(world, case.target)[2, 3]
    when = {"up": float("nan")}
    tracking: list[Tracking] = []

    def watch(driver: SimDriver) -> None:
        tracking[0](driver)
        if np.isnan(when["up"]) and gt.object_pose(world, case.target)[2, 3] - z0 >= LIFTED:
            when["up"] = driver.sim_time

    try:
        driver = SimDriver(world, monitor=watch)
        tracking.append(Tracking(world, driver, checked))
        outcome = execute_pick(driver, plan)
        errors = dict(zip(STAGES, tracking[0].moves))
        return {"up": when["up"], "sim": driver.sim_time, "ok": float(outcome.success and not np.isnan(when["up"])),
                "stages": dict(outcome.timings), "tracking": errors, "gap": outcome.finger_opening,
                "off_path": dict(zip(STAGES, tracking[0].off_path))}
    finally:
        world.close()


def _pipeline(world: World, library: ObjectLibrary, pipelines: dict[str, Pipeline], speech: bool) -> Pipeline:
    pipe = pipelines.setdefault(world.robot.name, Pipeline(library, world.robot, PipelineConfig(execute=False),
                                                           T_world_base=world.scene.robot.T_world_base))
    pipe.robot, pipe.T_world_base = world.robot, world.scene.robot.T_world_base
    pipe.preload(speech=speech)  # models loaded outside the timing, as a session does before the first command
    return pipe


def spoken_pick(case: Case, audio: Path, library: ObjectLibrary, pipelines: dict[str, Pipeline]) -> dict[str, Any]:
    """The same pick from a recording: recognition + the rest of the thinking (wall), then the plan run on
    a fresh world as the product runs it (fingers opening in the transit where checked)."""
    world = World.from_scene(load_world_scene(case.scene, library), library, seed=None)
    try:
        pipe = _pipeline(world, library, pipelines, speech=True)
        result = pipe.run(world.render_rgbd(world.camera_names[0]), SimDriver(world), audio=str(audio))
    finally:
        world.close()
    heard = result.transcript.text if result.transcript is not None else ""
    thinking = {k: v for k, v in result.timings.items() if k != "setup"}
    row = {"case": case.name, "audio": audio.name, "heard": heard, "thinking": thinking,
           "compute": sum(thinking.values()), "status": result.status}
    if result.plan is None:
        row["status"] = f"{result.status}: {result.reason}"
        return row
    row["status"] = "ok"
    row["exec"] = execute(case, result.plan, library, None)
    return row


def run_case(case: Case, library: ObjectLibrary, pipelines: dict[str, Pipeline]) -> dict[str, Any]:
    world = World.from_scene(load_world_scene(case.scene, library), library, seed=None)
    try:
        pipe = _pipeline(world, library, pipelines, speech=False)
        frame = world.render_rgbd(world.camera_names[0])
        rec = Recorder()
        planning.time_parameterise = rec
        try:
            result = pipe.run(frame, SimDriver(world), text=case.command)
        finally:
            planning.time_parameterise = rec.original
        robot = world.robot
        if result.plan is not None:
            lift_10 = time_to_height(world, result.plan.lift, LIFTED)
            lift_tcp = tcp_peaks(world, result.plan.lift)
            full = {k: rec.full(getattr(result.plan, k), robot) for k in STAGES}
            full_10 = full["transit"].duration + full["approach"].duration + time_to_height(world, full["lift"], LIFTED)
    finally:
        world.close()
    if result.plan is None:
        return {"case": case.name, "status": f"{result.status}: {result.reason}"}
    compute = sum(v for k, v in result.timings.items() if k != "setup")
    new = result.plan
    moves = ("transit", "approach", "lift", "retreat")
    old = replace(new, **{k: rec.old(getattr(new, k), robot, OLD_FRACTIONS[k]) for k in moves})
    old_same = replace(new, **{k: rec.old(getattr(new, k), robot) for k in moves})
    row: dict[str, Any] = {"case": case.name, "status": "ok", "compute": compute, "robot": robot,
                           "timing_compute": rec.seconds,
                           "thinking": {k: v for k, v in result.timings.items() if k != "setup"}}
    # "new" opens the fingers before the transit (as before); "new, open in transit" as the product now
    # does where the transit was checked at every finger gap on the way (plan.transit_gaps).
    row["open_in_transit"] = new.transit_gaps is not None
    # The approach and lift's collision-checked joint paths (dense Cartesian lines; the transit's sparse
    # joint waypoints are no Cartesian path to measure against).
    checked = {k: rec.calls[id(getattr(new, k))][0][0] for k in ("approach", "lift")}
    # The plan as the product makes it now (fingers opening in the transit where checked, the lift at
    # MotionOptions.lift_speed_scale) and as before: opening first, the lift at the approach's fraction.
    slow_lift = rec.at(new.lift, robot, MotionOptions().cartesian_speed_scale)
    first = replace(new, transit_gaps=None, lift=slow_lift)
    overlap = replace(new, lift=slow_lift)
    for label, plan in (("old", replace(old, transit_gaps=None)), ("old timing, new fractions",
                        replace(old_same, transit_gaps=None)), ("new", first), (OVERLAP, overlap), (NEAR, new)):
        row[label] = {
            "durations": {k: getattr(plan, k).duration for k in STAGES},
            "peaks": {k: peaks(getattr(plan, k), robot) for k in STAGES},
            "exec": execute(case, plan, library, None, checked),
        }
    row["lift_tcp"] = lift_tcp
    row["lower"] = compute + new.transit.duration + new.approach.duration + lift_10
    row["lower_full"] = compute + full_10
    return row


def print_report(rows: list[dict[str, Any]]) -> None:
    print("old: the hand-written trapezoid timing at its fractions of the limits (transit 0.5, near the object "
          "0.15); old timing, new fractions: the same timing within the new scaled limits; new: TOPP-RA at "
          "the fractions before this change (transit velocity 0.8, acceleration 0.5; near the object 0.25), the "
          "fingers opening before the transit; new, open in transit: the same, the fingers opening during the "
          "transit where the plan checked it at every gap (PickPlan.transit_gaps); new, open in transit, faster "
          "lift: what the product runs now (also the lift at MotionOptions.lift_speed_scale = 0.5).\n")
    print("| pick | timing | transit / approach / lift (s) | peak v, a, j / limit (transit; approach+lift) "
          "| motion to 10 cm up, sim clock (s) | compute (s) | total (s) | new/old |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    totals: dict[str, list[float]] = {"old": [], "new": [], "lower": [], "compute": []}
    for row in rows:
        if row["status"] != "ok":
            print(f"| {row['case']} | – | {row['status'][:60]} | | | | | |")
            continue
        for label in ("old", "old timing, new fractions", "new", OVERLAP, NEAR):
            r = row[label]
            d, p, ex = r["durations"], r["peaks"], r["exec"]
            pk_t = p["transit"]
            pk_c = tuple(max(p["approach"][i], p["lift"][i]) for i in range(3))
            total = row["compute"] + ex["up"]
            totals.setdefault(label, []).append(total)
            ratio = "" if label == "old" else f"{total / (row['compute'] + row['old']['exec']['up']):.2f}"
            lifted = "" if ex["ok"] else " (not lifted)"
            if label == OVERLAP and not row["open_in_transit"]:
                lifted += " (opened first: the transit is not clear at every gap)"
            print(f"| {row['case']} | {label} | {d['transit']:.2f} / {d['approach']:.2f} / {d['lift']:.2f} "
                  f"| {pk_t[0]:.2f}, {pk_t[1]:.2f}, {pk_t[2]:.2f}; {pk_c[0]:.2f}, {pk_c[1]:.2f}, {pk_c[2]:.2f} "
                  f"| {ex['up']:.2f}{lifted} | {row['compute']:.2f} | {total:.2f} | {ratio} |")
        for label in (OVERLAP, NEAR):
            ex = row[label]["exec"]
            track = " / ".join(f"{v * 1000:.2f}" for v in ex["tracking"].values())
            off = " / ".join(f"{ex['off_path'][k] * 1000:.2f}" for k in ("approach", "lift"))
            print(f"| {row['case']} | {label}: TCP max (mm) | behind the commanded sample, transit / approach / "
                  f"lift {track}; off the checked path, approach / lift {off}; "
                  f"finger gap after the lift {ex['gap'] * 1000:.1f} mm | | | | | |")
        stages = ", ".join(f"{k} {v:.2f}" for k, v in row[NEAR]["exec"]["stages"].items())
        thinking = ", ".join(f"{k} {v * 1000:.0f}" for k, v in row["thinking"].items())
        print(f"| {row['case']} | {NEAR}, per stage | sim clock (s): {stages}; lift TCP peak "
              f"{row['lift_tcp'][0]:.2f} m/s, {row['lift_tcp'][1]:.1f} m/s^2; compute (ms): {thinking}, of which "
              f"time_parameterise {row['timing_compute'] * 1000:.0f} | | | | | |")
        totals["lower"].append(row["lower"])
        totals["compute"].append(row["compute"])
        print(f"| {row['case']} | lower bound | time-optimal trajectories alone + compute (at 100 % of the "
              f"limits: {row['lower_full']:.2f} s) | | | {row['compute']:.2f} | {row['lower']:.2f} | |")
    if totals["new"]:
        mo, mn, mv, mf = (float(np.mean(totals[k])) for k in ("old", "new", OVERLAP, NEAR))
        print(f"\nmean total, typed command -> 10 cm up: old {mo:.2f} s, new {mn:.2f} s (new/old {mn / mo:.2f}), "
              f"{OVERLAP} {mv:.2f} s (/new {mv / mn:.2f}), {NEAR} {mf:.2f} s (/new {mf / mn:.2f}); "
              f"lower bound {np.mean(totals['lower']):.2f} s; "
              f"compute {np.mean(totals['compute']):.2f} s; target <= 5 s: "
              f"{'met' if max(totals[NEAR]) <= 5.0 else 'not met'} (worst {max(totals[NEAR]):.2f} s)")


def print_spoken(spoken: list[dict[str, Any]], rows: list[dict[str, Any]]) -> None:
    """End of speech -> 10 cm up for the recordings: recognition, the rest of the thinking, the motion."""
    lower = {r["case"]: r["lower"] - r["compute"] for r in rows if r["status"] == "ok"}
    print("\nSpoken: end of speech -> object 10 cm up = speech recognition + the rest of the thinking (wall) "
          f"+ the motion on the sim clock ({NEAR}). Lower bound: recognition + thinking + the time-optimal "
          "trajectories alone.\n")
    print("| pick | recording | heard | speech recognition (s) | rest of compute (s) | motion to 10 cm up, "
          "sim clock (s) | total (s) | lower bound (s) |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    totals, lowers, speech = [], [], []
    for r in spoken:
        sp = r["thinking"].get("speech", float("nan"))
        if r["status"] != "ok":
            print(f"| {r['case']} | {r['audio']} | {r['heard']} | {sp:.2f} | | {r['status'][:60]} | | |")
            continue
        ex = r["exec"]
        total = r["compute"] + ex["up"]
        low = r["compute"] + lower.get(r["case"], float("nan"))
        totals.append(total)
        lowers.append(low)
        speech.append(sp)
        lifted = "" if ex["ok"] else " (not lifted)"
        print(f"| {r['case']} | {r['audio']} | {r['heard']} | {sp:.2f} | {r['compute'] - sp:.2f} | "
              f"{ex['up']:.2f}{lifted} | {total:.2f} | {low:.2f} |")
    if totals:
        print(f"\nmean total, end of speech -> 10 cm up: {np.mean(totals):.2f} s (worst {max(totals):.2f} s); "
              f"speech recognition {np.mean(speech):.2f} s mean (worst {max(speech):.2f} s); lower bound "
              f"{np.mean(lowers):.2f} s; target <= 5 s: {'met' if max(totals) <= 5.0 else 'not met'} "
              f"for {len(totals)} of {len(spoken)} recordings lifted")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cases", type=int, default=6, help="picks: the demo and then wsgs_table episodes")
    ap.add_argument("--no-speech", action="store_true", help="typed picks only")
    args = ap.parse_args()
    print(f"load average at the start: {os.getloadavg()[0]:.1f} (2 cores)\n")
    library = ObjectLibrary.builtin()
    pipelines: dict[str, Pipeline] = {}
    t0 = time.perf_counter()
    picks = cases(args.cases)
    rows = [run_case(c, library, pipelines) for c in picks]
    print_report(rows)
    if not args.no_speech:
        with tempfile.TemporaryDirectory(prefix="saygrasp-bench-speech-") as tmp:
            # The bundled recording says the demo's command; espeak-ng says every command, the demo's too.
            recordings = [(picks[0], ASSETS / "demo_command.wav")] + [
                (c, speak(c.command, Path(tmp) / f"{c.name.replace('@', '_')}.wav")) for c in picks]
            spoken = [spoken_pick(c, wav, library, pipelines) for c, wav in recordings]
        print_spoken(spoken, rows)
    print(f"\n({len(rows)} picks, {time.perf_counter() - t0:.0f} s wall; load average at the end "
          f"{os.getloadavg()[0]:.1f})")


if __name__ == "__main__":
    main()
