"""``saygrasp bench``: run a suite, score every episode against ground truth, report beside the papers.

Episodes run in worker processes (``--workers``); each worker keeps one object
library and one pipeline per robot (``eval.worker``), so models load once per worker.
A failing episode is recorded with its stage and reason and the run goes on. The
clutter protocol's rounds are ``eval.clutter``; the metrics and the table ``eval.metrics``.
"""

from __future__ import annotations

import logging
import os
import tempfile
import time
import traceback
from concurrent.futures import ProcessPoolExecutor, as_completed
from multiprocessing import get_context
from pathlib import Path
from typing import Any, Callable

import numpy as np
from tqdm import tqdm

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
from saygrasp.eval.speech_input import synthesise
from saygrasp.eval.suites import (
    EpisodeSpec,
    _words,
    explicit_episodes,
    load_suite,
    seed2_episodes,
    wsgs_table_episodes,
)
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
            result = run_episode(spec.scene, out_dir=None, library=state.library, record_frames=False,
                                 prepare=prepare, pipeline_factory=state.pipeline, judge=judge)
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


def _run_parallel(fn: Callable[..., dict[str, Any]], jobs: list[tuple], workers: int, desc: str) -> list[dict[str, Any]]:
    results: list[dict[str, Any]] = []
    bar = tqdm(total=len(jobs), desc=desc, unit="ep")
    if workers <= 1:
        for job in jobs:
            results.append(fn(*job))
            bar.update()
    else:
        os.environ.setdefault("MUJOCO_GL", "egl")  # the workers inherit it, before they import mujoco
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
    out_dir: Path | OutputFolder | None = None,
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
