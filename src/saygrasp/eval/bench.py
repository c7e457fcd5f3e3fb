"""``saygrasp bench``: run a suite, score every episode against ground truth, report beside the papers.

Episodes run through ``eval.runner.map_jobs``: here, in local worker processes
(``--workers``) or as Ray tasks (``--ray [ADDRESS]``, ``eval.ray_backend``); each worker keeps
one object library and one pipeline per robot (``eval.worker``), so models load once per
worker. Every record is appended to ``episodes.jsonl`` as it finishes (``--resume`` goes on
from it), and an episode whose worker dies twice is recorded as failed and named in the
report. A failing episode is recorded with its stage and reason and the run goes on. The
clutter protocol's rounds are ``eval.clutter``; the metrics and the table ``eval.metrics``.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import tempfile
import time
import traceback
from dataclasses import replace
from pathlib import Path
from typing import Any, Callable

import numpy as np

from saygrasp.app.outputs import OutputFolder
from saygrasp.app.sim_run import Overrides, run_episode
from saygrasp.core.errors import SaygraspError
from saygrasp.core.io import atomic_write_json, atomic_write_text
from saygrasp.eval.clutter import clutter_metrics, run_clutter_round
from saygrasp.eval.episode import GroundTruthJudge
from saygrasp.eval.metrics import (
    SPEECH_NOISE_SNRS,
    BenchReport,
    episodes_metrics,
    render_markdown,
    seed2_metrics,
    speech_noise_metrics,
    wsgs_metrics,
)
from saygrasp.eval.ray_backend import RayBackend
from saygrasp.eval.runner import (
    Backend,
    Job,
    PoolBackend,
    ResultsLog,
    RunOutcome,
    SerialBackend,
    map_jobs,
)
from saygrasp.eval.speech_input import synthesise
from saygrasp.eval.suites import (
    EpisodeSpec,
    Suite,
    _words,
    explicit_episodes,
    load_suite,
    seed2_episodes,
    wsgs_table_episodes,
)
from saygrasp.eval.unseen import held_out_suite
from saygrasp.eval.worker import worker
from saygrasp.sim.world import World
from saygrasp.speech.recordings import Recordings, is_recordings_folder

log = logging.getLogger(__name__)


def run_spec(spec: EpisodeSpec) -> dict[str, Any]:
    """Run one episode; never raises. Returns a flat, JSON-able record."""
    state = worker()
    record: dict[str, Any] = {"id": spec.id, "tags": dict(spec.tags), "command": spec.command}
    start = time.perf_counter()
    try:
        with tempfile.TemporaryDirectory(prefix="saygrasp-ep-") as tmp:

            def prepare(world: World) -> Overrides:
                text = spec.command
                if spec.occluder_command is not None and world.layout is not None:
                    occluder = world.instances[world.layout.occluder].entry.name
                    text = spec.occluder_command.format(occluder=_words(occluder))
                    record["command"] = text
                    record["tags"]["visible_fraction"] = float(world.layout.visible_fraction)
                if spec.speech is not None:
                    seed = sum(map(ord, spec.id))
                    return Overrides(audio=synthesise(text or "", spec.speech, seed, Path(tmp)))
                if spec.audio is not None:
                    return Overrides(audio=spec.audio)
                return Overrides(say=text)

            judge = GroundTruthJudge(spec.expected)
            result = run_episode(spec.scene, out_dir=None, library=state.library, record_frames=False, robot=spec.robot,
                                 prepare=prepare, pipeline_factory=lambda world: state.pipeline(world, spec.slide_flat),
                                 judge=judge)
        score = judge.score
        assert score is not None  # the judge scores every run that returns
        record.update(
            status=result.status, stage=result.stage, reason=result.reason,
            transcript=getattr(result.transcript, "text", None),
            right_instance=score.right_instance, mask_iou=score.mask_iou,
            centre_error_cm=score.centre_error_cm, rotation_error_deg=score.rotation_error_deg,
            grasp_success=score.grasp_success, robot_said_success=score.robot_said_success,
            lifted_instance=score.lifted_instance, timings=dict(result.timings),
            robot_time=result.robot_times(),
        )
    except Exception as err:  # a broken episode is a data point, not the end of the run
        log.debug("episode %s crashed", spec.id, exc_info=True)
        record.update(status="error", stage="episode", reason=f"{type(err).__name__}: {err}",
                      traceback=traceback.format_exc(limit=6), grasp_success=False, right_instance=False)
    record["wall_time"] = time.perf_counter() - start
    return record


def _backend(workers: int | None, ray: str | None) -> Backend:
    """``ray``: None (no Ray), "local" (a local Ray of ``workers`` CPUs, default all) or a cluster's address."""
    if ray is not None:
        return RayBackend(None if ray == "local" else ray, num_cpus=workers)
    if (workers or 1) > 1:
        os.environ.setdefault("MUJOCO_GL", "egl")  # the workers inherit it, before they import mujoco
        return PoolBackend(workers or 1)
    return SerialBackend()


def _spec_failed(job: Job, reason: str) -> dict[str, Any]:
    """The record of an episode whose worker died twice: a failed episode, as a crash in it is."""
    (spec,) = job.args
    return {"id": spec.id, "tags": dict(spec.tags), "command": spec.command, "status": "error", "stage": "worker",
            "reason": reason, "grasp_success": False, "right_instance": False, "worker_failed": True}


def _round_failed(job: Job, reason: str) -> dict[str, Any]:
    suite_fields, _, round_index, seed = job.args
    return {"round": round_index, "seed": seed, "objects": suite_fields["objects_per_round"], "turns": [],
            "error": reason, "attempts": 0, "requests": 0, "successes": 0, "removed": 0, "worker_failed": True}


def _check_recorded(specs: list[EpisodeSpec]) -> None:
    """Fail before the first episode, not in each, when a recordings folder lacks a command."""
    folders: dict[str, Recordings] = {}
    for spec in specs:
        voice = str((spec.speech or {}).get("voice", ""))
        if voice and is_recordings_folder(voice):
            folders.setdefault(voice, Recordings.load(voice)).audio_for(spec.command or "")


RESULTS = "episodes.jsonl"  # per-episode records as they finish, in the bench's output folder


def _jobs(suite: Suite, path: Path, robot: str, rounds: int | None, limit: int | None, chosen: str | None = None
          ) -> tuple[Callable[..., dict[str, Any]], list[Job], Callable[[list[dict[str, Any]]], Any], Callable]:
    """The episode function, its jobs, the metrics over their records, and a dead worker's record.
    ``chosen``: the arm asked for (``--robot``): listed episodes run with it, whatever their scenes name."""
    if suite.protocol == "clutter":
        n = rounds or suite.rounds
        rng = np.random.default_rng(suite.seed)  # round i's seed does not depend on how many rounds run
        jobs = [Job(f"round-{i:04d}", (suite.model_dump(), robot, i, int(rng.integers(1 << 30)))) for i in range(n)]
        return run_clutter_round, jobs[:limit] if limit else jobs, clutter_metrics, _round_failed
    if suite.protocol == "wsgs_table":
        specs, metric_fn = wsgs_table_episodes(suite, robot), wsgs_metrics
    elif suite.protocol == "seed2_table":
        specs, metric_fn = seed2_episodes(suite, robot), seed2_metrics
    elif suite.protocol == "speech_noise":
        specs, metric_fn = seed2_episodes(suite, robot, snrs=SPEECH_NOISE_SNRS), speech_noise_metrics
    else:
        specs, metric_fn = explicit_episodes(suite, path.parent, chosen), episodes_metrics
    if limit:
        specs = specs[:limit]
    specs = [replace(s, slide_flat=suite.slide_flat) for s in specs]
    _check_recorded(specs)
    return run_spec, [Job(s.id, (s,)) for s in specs], metric_fn, _spec_failed


def _run_header(suite: Suite, robot: str) -> dict[str, Any]:
    """What a results log must say to be resumed by this run: the suite with every option applied."""
    fields = json.dumps(suite.model_dump(mode="json"), sort_keys=True, ensure_ascii=False)
    return {"suite": suite.name, "robot": robot, "protocol": suite.protocol,
            "settings": hashlib.sha256(fields.encode()).hexdigest()[:16]}


def _open_results(out: OutputFolder, suite: Suite, robot: str, resume: bool) -> ResultsLog:
    if resume and out.redirected:
        raise SaygraspError(f"--resume: {out.requested} holds files saygrasp did not write, so no run of ours is there",
                            "give --out the folder the interrupted run reported into (its report: line)")
    results = ResultsLog.open(out.file(RESULTS), _run_header(suite, robot), resume)
    if resume:
        log.info("resuming: %d finished episodes in %s", len(results.done), results.path)
    return results


def _failed_note(outcome: RunOutcome) -> str:
    if not outcome.failed:
        return ""
    shown = ", ".join(outcome.failed[:20]) + (", ..." if len(outcome.failed) > 20 else "")
    return (f"\nFailed episodes (the worker died twice; counted as failures above): {len(outcome.failed)} "
            f"of {len(outcome.records)}: {shown}.\n")


def run_suite(
    suite_name_or_path: str | Path,
    robot: str | None = None,
    workers: int | None = None,
    rounds: int | None = None,
    limit: int | None = None,
    out_dir: Path | OutputFolder | None = None,
    depth_noise: str | None = None,
    lighting: str | None = None,
    voices: list[str] | None = None,
    ray: str | None = None,
    resume: bool = False,
    slide_flat: bool | None = None,
    held_out: bool = False,
) -> BenchReport:
    """``voices``: speech episodes' voices instead of the suite's (espeak-ng voice names or
    recordings folders, ``speech/recordings.py``). ``out_dir``: a folder path or an
    ``app.outputs.OutputFolder`` (never a folder of someone else's files); each episode's
    record is appended to its ``episodes.jsonl`` as it finishes, and ``resume`` runs only the
    episodes not in it. ``workers``: local processes (default 1), or with ``ray="local"`` the
    local Ray's CPUs (default all); ``ray``: a cluster's address, or "local" (``eval.ray_backend``).
    ``slide_flat``: targets lying flat are slid over a table edge, or not (None: the suite's ``slide_flat``).
    ``held_out``: a generated-object suite draws its objects from ``TEST_SEEDS``, the reserved range."""
    for name, value, low in (("workers", workers, 1), ("rounds", rounds, 1), ("limit", limit, 1)):
        if value is not None and (isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low):
            raise SaygraspError(f"{name} must be a whole number, {low} or more (got {value!r})",
                                f"give --{name} {low} or more")
    if ray not in (None, "local") and workers is not None:
        raise SaygraspError("--workers sizes a local run; a Ray cluster runs one episode per CPU of its nodes",
                            "drop --workers, or drop the address to run on a local Ray")
    if resume and out_dir is None:
        raise SaygraspError("resume needs the output folder of the run to resume", "give --out")
    suite, path = load_suite(suite_name_or_path)
    if voices:
        suite = suite.model_copy(update={"speech": suite.speech.model_copy(update={"voices": list(voices)})})
    if depth_noise is not None:
        suite = suite.model_copy(update={"depth_noise": None if depth_noise == "none" else depth_noise})
    if lighting is not None:
        suite = suite.model_copy(update={"lighting": lighting})
    if slide_flat is not None:
        suite = suite.model_copy(update={"slide_flat": slide_flat})
    if held_out:
        suite = held_out_suite(suite)
    chosen, robot = robot, robot or suite.robot
    fn, jobs, metric_fn, on_failure = _jobs(suite, path, robot, rounds, limit, chosen)
    out = None if out_dir is None else out_dir if isinstance(out_dir, OutputFolder) else OutputFolder.open(out_dir, "bench")
    results = None if out is None else _open_results(out, suite, robot, resume)
    outcome = map_jobs(fn, jobs, _backend(workers, ray), on_failure, results, desc=suite.name)
    records = outcome.records
    if fn is run_spec:
        records.sort(key=lambda r: r["id"])
    metrics = metric_fn(records)
    report = BenchReport(suite.name, robot, [(n, v, suite.anchors.get(n)) for n, v in metrics], records,
                         extra={"failed_episodes": outcome.failed, "resumed_episodes": outcome.resumed})
    report.markdown = render_markdown(report, suite) + _failed_note(outcome)
    if out is not None:
        atomic_write_text(out.file("report.md"), report.markdown)
        atomic_write_json(out.file("report.json"), {"suite": suite.name, "robot": robot, "metrics": report.metrics,
                                                    "failed_episodes": outcome.failed, "records": records})
    return report
