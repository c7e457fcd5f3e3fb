"""``saygrasp bench``: run a suite, score every episode against ground truth, report beside the papers.

Episodes run in worker processes (``--workers``); each worker keeps one object
library and one pipeline per robot, so models load once per worker. A failing
episode is recorded with its stage and reason and the run goes on.
"""

from __future__ import annotations

import logging
import os
import tempfile
import time
import traceback
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from multiprocessing import get_context
from pathlib import Path
from typing import Any, Callable, Iterable

import numpy as np
from tqdm import tqdm

from saygrasp.app.outputs import OutputFolder
from saygrasp.core.io import atomic_write_json, atomic_write_text
from saygrasp.core.errors import SaygraspError
from saygrasp.eval.stats import mean_sd, median, rate
from saygrasp.eval.suites import (
    EpisodeSpec,
    Suite,
    explicit_episodes,
    load_suite,
    seed2_episodes,
    wsgs_table_episodes,
    _words,
)

log = logging.getLogger(__name__)

SPEECH_NOISE_SNRS: list[float | None] = [None, 20.0, 10.0, 0.0]
# From the moment the user stops speaking to a planned grasp: recognition, parsing, seeing, choosing, planning.
TO_GRASP_STAGES = ("speech", "language", "perception", "grasp", "motion")


# --------------------------------------------------------------------------- workers


class _Worker:
    """Per-process state: the library and a pipeline per robot (models load once)."""

    def __init__(self) -> None:
        from saygrasp.objects.library import ObjectLibrary

        self.library = ObjectLibrary.builtin()
        self.pipelines: dict[str, Any] = {}

    def pipeline(self, world: Any) -> Any:
        from saygrasp.app.pipeline import Pipeline

        name = world.robot.name
        if name not in self.pipelines:
            self.pipelines[name] = Pipeline(self.library, world.robot, T_world_base=world.scene.robot.T_world_base)
        pipe = self.pipelines[name]
        pipe.robot = world.robot
        pipe.T_world_base = world.scene.robot.T_world_base
        return pipe


_WORKER: _Worker | None = None


def _worker() -> _Worker:
    global _WORKER  # one per process, by design: models load once per worker
    if _WORKER is None:
        os.environ.setdefault("MUJOCO_GL", "egl")
        _WORKER = _Worker()
    return _WORKER


def _synthesise(text: str, speech: dict[str, Any], seed: int, folder: Path) -> Path:
    """The command as speech (espeak-ng, or a recordings folder's recording of it), then noise at the
    requested SNR."""
    import soundfile as sf

    from saygrasp.speech import noise, tts
    from saygrasp.speech.audio import read_mono
    from saygrasp.speech.recordings import Recordings, is_recordings_folder

    voice = str(speech.get("voice", "en-us"))
    if is_recordings_folder(voice):
        samples, rate_hz = read_mono(Recordings.load(voice).audio_for(text))
    else:
        samples, rate_hz = tts.synthesize(text, voice=voice, speed=int(speech.get("speed", 160)))
    snr = speech.get("snr_db")
    if snr is not None:
        rng = np.random.default_rng(seed)
        pad = np.zeros(int(0.3 * rate_hz), dtype=np.float32)
        samples = np.concatenate([pad, samples, pad])
        if speech.get("noise") == "babble":
            others = [tts.synthesize(t, voice="en-us", speed=170)[0] for t in
                      ("the weather is nice today", "where did you put the keys", "let us meet at noon")]
            n = noise.babble_noise(len(samples), others, rng)
        else:
            n = noise.white_noise(len(samples), rng)
        samples = noise.mix_at_snr(samples, n, float(snr), rate_hz)
    path = folder / "command.wav"
    sf.write(str(path), samples, rate_hz)
    return path


def run_spec(spec: EpisodeSpec) -> dict[str, Any]:
    """Run one episode; never raises. Returns a flat, JSON-able record."""
    from saygrasp.app.sim_run import run_episode

    worker = _worker()
    record: dict[str, Any] = {"id": spec.id, "tags": dict(spec.tags), "command": spec.command}
    start = time.perf_counter()
    try:
        with tempfile.TemporaryDirectory(prefix="saygrasp-ep-") as tmp:

            def prepare(world: Any) -> dict[str, Any]:
                text = spec.command
                if spec.occluder_command is not None and world.layout is not None:
                    occluder = world.instances[world.layout.occluder].entry.name
                    text = spec.occluder_command.format(occluder=_words(occluder))
                    record["command"] = text
                    record["tags"]["visible_fraction"] = float(world.layout.visible_fraction)
                if spec.speech is not None:
                    seed = sum(map(ord, spec.id))
                    return {"audio": _synthesise(text or "", spec.speech, seed, Path(tmp)), "say": None}
                if spec.audio is not None:
                    return {"audio": spec.audio, "say": None}
                return {"say": text, "audio": None}

            result = run_episode(spec.scene, out_dir=None, library=worker.library, record_frames=False,
                                 expected_instance=spec.expected, prepare=prepare,
                                 pipeline_factory=worker.pipeline)
        score = result.score
        record.update(
            status=result.status, stage=result.stage, reason=result.reason,
            transcript=getattr(result.transcript, "text", None),
            right_instance=score.right_instance, mask_iou=score.mask_iou,
            centre_error_cm=score.centre_error_cm, rotation_error_deg=score.rotation_error_deg,
            grasp_success=score.grasp_success, robot_said_success=score.robot_said_success,
            lifted_instance=score.lifted_instance, timings=dict(result.timings),
        )
    except Exception as err:  # a broken episode is a data point, not the end of the run
        log.debug("episode %s crashed", spec.id, exc_info=True)
        record.update(status="error", stage="episode", reason=f"{type(err).__name__}: {err}",
                      traceback=traceback.format_exc(limit=6), grasp_success=False, right_instance=False)
    record["wall_time"] = time.perf_counter() - start
    return record


# --------------------------------------------------------------------------- clutter removal


def _park(world: Any, instance: str, slot: int) -> None:
    """Take a removed object off the table (as the GIGA protocol does after a grasp)."""
    import mujoco

    body = world.instances[instance].body_id
    jnt = int(world.model.body_jntadr[body])
    adr, vadr = int(world.model.jnt_qposadr[jnt]), int(world.model.jnt_dofadr[jnt])
    world.data.qpos[adr:adr + 7] = [3.0 + 0.4 * slot, 3.0, 0.2, 1.0, 0.0, 0.0, 0.0]
    world.data.qvel[vadr:vadr + 6] = 0.0
    mujoco.mj_forward(world.model, world.data)


def arm_moved(result: Any) -> bool:
    """Whether the turn executed a grasp: the arm went for the object (lifted it or not).

    GIGA / VGN log only executed grasps; a planner that finds no grasp ends the
    round instead of counting a failure. Our request-driven analogue: a request
    the robot declines (not found, ambiguous, cannot grasp, no collision-free
    path) is not a grasp attempt.
    """
    return result.status == "success" or (result.status == "failed" and result.stage == "execution")


def run_clutter_round(suite_fields: dict[str, Any], robot: str, round_index: int, seed: int) -> dict[str, Any]:
    """One GIGA round: ask for a remaining object each turn until the table is clear, 2 executed grasps
    in a row failed, or the robot declined every remaining object (GIGA's "no grasp found")."""
    from saygrasp.app.sim_run import Snapshot, score_episode
    from saygrasp.robot.drivers.sim import SimDriver
    from saygrasp.sim import ground_truth as gt
    from saygrasp.sim.scene import Scene
    from saygrasp.sim.world import World
    from saygrasp.eval.suites import _scene

    suite = Suite.model_validate(suite_fields)
    worker = _worker()
    rng = np.random.default_rng(seed)
    pool = suite.object_pool
    names = [pool[i] for i in rng.choice(len(pool), size=suite.objects_per_round, replace=False)]
    objects, colour_of = [], {}
    for i, name in enumerate(names):
        colours = worker.library.get(name).colours or ("grey",)
        colour = str(colours[int(rng.integers(len(colours)))])
        objects.append({"name": name, "instance": f"obj{i}", "colour": colour})
        colour_of[f"obj{i}"] = (colour, name)
    record: dict[str, Any] = {"round": round_index, "seed": seed, "objects": len(names), "turns": []}
    start = time.perf_counter()
    try:
        scene = Scene.model_validate(_scene(robot, objects, {"layout": suite.layout, "seed": seed}, suite.depth_noise))
        world = World.from_scene(scene, worker.library, seed=seed)
    except Exception as err:
        record.update(error=f"{type(err).__name__}: {err}", attempts=0, successes=0, removed=0)
        return record
    try:
        pipeline = worker.pipeline(world)
        cam = world.camera_names[0]
        # A pile leaves out objects that rolled out of the workspace (sim.clutter): never ask for those.
        remaining = [f"obj{i}" for i in range(len(names)) if f"obj{i}" in world.instances]
        record["objects"] = len(remaining)
        failures_in_a_row, removed, slot = 0, 0, 0
        declined: set[str] = set()  # asked for since the scene last changed, and the robot did not try
        while failures_in_a_row < suite.max_consecutive_failures:
            askable = [n for n in remaining if n not in declined]
            if not askable:
                record["ended"] = "declined every remaining object" if remaining else "table clear"
                break
            target = askable[int(rng.integers(len(askable)))]
            colour, name = colour_of[target]
            text = f"pick up the {colour} {_words(name)}"
            frame = world.render_rgbd(cam)
            snapshot = Snapshot.take(world, cam)
            result = pipeline.run(frame, SimDriver(world), text=text)
            score = score_episode(world, result, snapshot, target)
            pose = result.perception.pose if result.perception is not None else None
            record["turns"].append({"command": text, "status": result.status, "stage": result.stage,
                                    "reason": result.reason, "success": score.grasp_success,
                                    "executed": arm_moved(result),
                                    "right_instance": score.right_instance,
                                    "pose_fitness": None if pose is None else round(float(pose.fitness), 4),
                                    "timings": dict(result.timings)})
            if not record["turns"][-1]["executed"]:
                declined.add(target)  # nothing moved: ask for another object
                continue
            declined.clear()  # the arm touched the scene: every object may be worth asking for again
            failures_in_a_row = 0 if score.grasp_success else failures_in_a_row + 1
            # Whatever was lifted clear, and whatever fell off the table, leaves the scene.
            poses = gt.object_poses(world)
            for n in list(remaining):
                lifted = n == score.lifted_instance and (score.lift_height or 0.0) >= 0.10
                fell = poses[n][2, 3] < world.scene.table.height - 0.05
                if lifted or fell:
                    _park(world, n, slot)
                    slot += 1
                    remaining.remove(n)
                    removed += int(lifted)
            world.set_arm_qpos(world.robot.home_qpos)
            world.settle(0.5)
        else:
            record["ended"] = f"{failures_in_a_row} failed grasps in a row"
        record.update(attempts=_executed(record["turns"]), requests=len(record["turns"]),
                      successes=sum(t["success"] for t in record["turns"]), removed=removed)
    except Exception as err:
        record.update(error=f"{type(err).__name__}: {err}", traceback=traceback.format_exc(limit=6))
        record.setdefault("attempts", _executed(record["turns"]))
        record.setdefault("requests", len(record["turns"]))
        record.setdefault("successes", sum(t["success"] for t in record["turns"]))
        record.setdefault("removed", 0)
    finally:
        world.close()
    record["wall_time"] = time.perf_counter() - start
    return record


# --------------------------------------------------------------------------- metrics


@dataclass
class BenchReport:
    suite: str
    robot: str
    metrics: list[tuple[str, float, float | None]]  # (name, ours, anchor)
    records: list[dict[str, Any]]
    markdown: str = ""
    extra: dict[str, Any] = field(default_factory=dict)


def _times(records: Iterable[dict[str, Any]]) -> tuple[list[float], list[float]]:
    """Operation times (every stage, speech to lift; not the once-per-session setup nor the
    simulator's scene building), and end of speech -> chosen grasp (recognition .. motion planning)."""
    total, to_grasp = [], []
    for r in records:
        t = r.get("timings") or {}
        if t:
            total.append(sum(v for k, v in t.items() if k != "setup"))
            to_grasp.append(sum(t.get(k, 0.0) for k in TO_GRASP_STAGES))
    return total, to_grasp


def wsgs_metrics(records: list[dict[str, Any]]) -> list[tuple[str, float]]:
    occl = [r for r in records if r["tags"].get("occluded")]
    free = [r for r in records if not r["tags"].get("occluded")]
    right = [r for r in records if r.get("right_instance")]
    total, to_grasp = _times(records)
    return [
        ("S-AOI (%)", rate(r.get("right_instance") for r in records)),
        ("S-AOI occluded (%)", rate(r.get("right_instance") for r in occl)),
        ("E-CPE (cm)", mean_sd(r.get("centre_error_cm") for r in right)[0]),
        ("E-CPE median (cm)", median(r.get("centre_error_cm") for r in right)),
        ("RE (deg)", mean_sd(r.get("rotation_error_deg") for r in right)[0]),
        ("RE median (deg)", median(r.get("rotation_error_deg") for r in right)),
        ("U-GSR (%)", rate(r.get("grasp_success") for r in free)),
        ("O-GSR (%)", rate(r.get("grasp_success") for r in occl)),
        ("operation time mean (s)", mean_sd(total)[0]),
        ("speech end -> grasp chosen, mean (s)", mean_sd(to_grasp)[0]),
    ]


def seed2_metrics(records: list[dict[str, Any]]) -> list[tuple[str, float]]:
    text = [r for r in records if r["tags"].get("input") == "text"]
    speech = [r for r in records if r["tags"].get("input") == "speech"]
    right = [r for r in records if r.get("right_instance")]
    total, to_grasp = _times(records)
    t_mean, t_sd = mean_sd(total)
    return [
        ("total SR (%)", rate(r.get("grasp_success") for r in records)),
        ("training SR: text input (%)", rate(r.get("grasp_success") for r in text)),
        ("testing SR: speech input (%)", rate(r.get("grasp_success") for r in speech)),
        ("tp&spec SR: pose and grasp only (%)", rate(r.get("grasp_success") for r in right)),
        ("others SR: recognition only (%)", rate(r.get("right_instance") for r in records)),
        ("operation time mean (s)", t_mean),
        ("operation time SD (s)", t_sd),
        ("speech end -> grasp chosen, mean (s)", mean_sd(to_grasp)[0]),
    ]


def speech_noise_metrics(records: list[dict[str, Any]]) -> list[tuple[str, float]]:
    out = []
    for snr in SPEECH_NOISE_SNRS:
        rows = [r for r in records if r["tags"].get("snr_db") == snr]
        label = "clean" if snr is None else f"{snr:g} dB SNR"
        out.append((f"testing SR, {label} (%)", rate(r.get("grasp_success") for r in rows)))
        out.append((f"right object, {label} (%)", rate(r.get("right_instance") for r in rows)))
    return out


def _executed(turns: Iterable[dict[str, Any]]) -> int:
    # Turns from reports written before "executed" existed counted every request as an attempt.
    return sum(bool(t.get("executed", True)) for t in turns)


def _percent(part: float, whole: float) -> float:
    return 100.0 * part / whole if whole else float("nan")


def clutter_metrics(records: list[dict[str, Any]]) -> list[tuple[str, float]]:
    """GIGA's definitions: success over executed grasps, objects removed over objects placed (pooled)."""
    turns = [t for r in records for t in r.get("turns", [])]
    attempts = _executed(turns)
    successes = sum(bool(t.get("success")) for t in turns)
    placed = sum(r.get("objects", 0) for r in records)
    return [
        ("grasp success rate (%)", _percent(successes, attempts)),
        ("declutter rate (%)", _percent(sum(r.get("removed", 0) for r in records), placed)),
        ("request success rate (%)", _percent(successes, len(turns))),
        ("rounds", float(len(records))),
        ("grasp attempts", float(attempts)),
        ("requests", float(len(turns))),
        ("speech end -> grasp chosen, mean (s)", mean_sd(
            sum(t["timings"].get(k, 0.0) for k in TO_GRASP_STAGES) for t in turns)[0]),
    ]


def episodes_metrics(records: list[dict[str, Any]]) -> list[tuple[str, float]]:
    total, to_grasp = _times(records)
    return [
        ("success (%)", rate(r.get("grasp_success") for r in records)),
        ("right object (%)", rate(r.get("right_instance") for r in records)),
        ("operation time mean (s)", mean_sd(total)[0]),
        ("speech end -> grasp chosen, mean (s)", mean_sd(to_grasp)[0]),
    ]


def _fmt(value: float | None) -> str:
    if value is None or not np.isfinite(value):
        return "–"
    return f"{value:.1f}" if abs(value) >= 10 else f"{value:.2f}"


def render_markdown(report: BenchReport, suite: Suite) -> str:
    noise = f", depth noise {suite.depth_noise}" if suite.depth_noise else ""
    lines = [f"## {suite.name} ({report.robot}{noise})", "", suite.description.strip(), ""]
    if suite.protocol in ("seed2_table", "speech_noise"):
        lines += [f"Speech voices: {', '.join(suite.speech.voices)}.", ""]
    lines += ["| metric | saygrasp | paper |", "| --- | --- | --- |"]
    for name, ours, anchor in report.metrics:
        lines.append(f"| {name} | {_fmt(ours)} | {_fmt(anchor)} |")
    failures: dict[str, int] = {}
    for r in report.records:
        for row in r.get("turns", [r]):
            ok = row.get("grasp_success", row.get("success"))
            if not ok:
                key = f"{row.get('stage', '?')}: {str(row.get('reason', ''))[:90]}"
                failures[key] = failures.get(key, 0) + 1
    if failures:
        lines += ["", "Failures by stage and reason:", ""]
        lines += [f"- {n}× {k}" for k, n in sorted(failures.items(), key=lambda kv: -kv[1])[:12]]
    return "\n".join(lines) + "\n"


# --------------------------------------------------------------------------- runner


def _run_parallel(fn: Callable, jobs: list[tuple], workers: int, desc: str) -> list[dict[str, Any]]:
    results: list[dict[str, Any]] = []
    bar = tqdm(total=len(jobs), desc=desc, unit="ep")
    if workers <= 1:
        for job in jobs:
            results.append(fn(*job))
            bar.update()
    else:
        ctx = get_context("spawn")  # a fresh GL context and model cache per worker
        with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
            futures = [pool.submit(fn, *job) for job in jobs]
            for fut in as_completed(futures):
                results.append(fut.result())
                bar.update()
    bar.close()
    return results


def _check_recorded(specs: list[EpisodeSpec]) -> None:
    """Fail before the first episode, not in each, when a recordings folder lacks a command."""
    from saygrasp.speech.recordings import Recordings, is_recordings_folder

    folders: dict[str, Recordings] = {}
    for spec in specs:
        voice = str((spec.speech or {}).get("voice", ""))
        if voice and is_recordings_folder(voice):
            folders.setdefault(voice, Recordings.load(voice)).audio_for(spec.command or "")


def run_suite(
    suite_name_or_path: str | Path,
    robot: str | None = None,
    workers: int = 1,
    rounds: int | None = None,
    limit: int | None = None,
    out_dir: Path | None = None,
    depth_noise: str | None = None,
    voices: list[str] | None = None,
) -> BenchReport:
    """``voices``: speech episodes' voices instead of the suite's (espeak-ng voice names or
    recordings folders, ``speech/recordings.py``). ``out_dir``: a folder path or an
    ``app.outputs.OutputFolder`` (never a folder of someone else's files)."""
    for name, value, low in (("workers", workers, 1), ("rounds", rounds, 1), ("limit", limit, 1)):
        if value is not None and (isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low):
            raise SaygraspError(f"{name} must be a whole number, {low} or more (got {value!r})",
                                f"give --{name} {low} or more")
    suite, path = load_suite(suite_name_or_path)
    if voices:
        suite = suite.model_copy(update={"speech": suite.speech.model_copy(update={"voices": list(voices)})})
    if depth_noise is not None:
        suite = suite.model_copy(update={"depth_noise": None if depth_noise == "none" else depth_noise})
    robot = robot or suite.robot
    if suite.protocol == "clutter":
        n = rounds or suite.rounds
        rng = np.random.default_rng(suite.seed)
        jobs = [(suite.model_dump(), robot, i, int(rng.integers(1 << 30))) for i in range(n)]
        records = _run_parallel(run_clutter_round, jobs[:limit] if limit else jobs, workers, suite.name)
        metrics = clutter_metrics(records)
    else:
        if suite.protocol == "wsgs_table":
            specs, metric_fn = wsgs_table_episodes(suite, robot), wsgs_metrics
        elif suite.protocol == "seed2_table":
            specs, metric_fn = seed2_episodes(suite, robot), seed2_metrics
        elif suite.protocol == "speech_noise":
            specs, metric_fn = seed2_episodes(suite, robot, snrs=SPEECH_NOISE_SNRS), speech_noise_metrics
        else:
            specs, metric_fn = explicit_episodes(suite, path.parent), episodes_metrics
        if limit:
            specs = specs[:limit]
        _check_recorded(specs)
        records = _run_parallel(run_spec, [(s,) for s in specs], workers, suite.name)
        records.sort(key=lambda r: r["id"])
        metrics = metric_fn(records)
    report = BenchReport(suite.name, robot, [(n, v, suite.anchors.get(n)) for n, v in metrics], records)
    report.markdown = render_markdown(report, suite)
    if out_dir is not None:
        out = out_dir if isinstance(out_dir, OutputFolder) else OutputFolder.open(out_dir, "bench")
        atomic_write_text(out.file("report.md"), report.markdown)
        atomic_write_json(out.file("report.json"), {"suite": suite.name, "robot": robot,
                                                    "metrics": report.metrics, "records": records})
    return report
