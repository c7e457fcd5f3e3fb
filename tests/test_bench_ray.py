"""``saygrasp bench --ray``: Ray tasks give the serial run's results for the same seeds, a killed
run resumes from its episodes.jsonl, a worker that dies is retried once and then recorded as
failed, and an unreachable cluster is a clear error. The Ray tests share one local Ray of 2 CPUs."""

from __future__ import annotations

import json
import logging
import os
import socket
import sys
from pathlib import Path

import pytest
import ray

from saygrasp.cli.main import main
from saygrasp.core.errors import SaygraspError
from saygrasp.eval import bench
from saygrasp.eval.bench import run_suite
from saygrasp.eval.ray_backend import RayBackend
from saygrasp.eval.runner import Job, ResultsLog, SerialBackend, map_jobs

TIMING = ("timings", "wall_time")


def _same_fields(records: list[dict]) -> list[dict]:
    """What the seeds decide: everything but how long it took."""
    return [{k: v for k, v in r.items() if k not in TIMING} for r in records]


def _seeded_metrics(report) -> list:
    return [(name, ours) for name, ours, _ in report.metrics if not name.endswith("(s)")]  # not the times


@pytest.fixture(scope="module")
def local_ray():
    os.environ.setdefault("MUJOCO_GL", "egl")
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    ray.init(address="local", num_cpus=2, include_dashboard=False, log_to_driver=False, logging_level=logging.WARNING)
    # The episode functions below live in this test file, which Ray's workers cannot import: send them by value.
    ray.cloudpickle.register_pickle_by_value(sys.modules[__name__])
    yield
    ray.shutdown()


@pytest.fixture(scope="module")
def serial_smoke(tmp_path_factory):
    out = tmp_path_factory.mktemp("serial")
    return run_suite("smoke", out_dir=out), out


# ----------------------------------------------------------------- the runner, without Ray (fast)


def _square(key: str, calls: list | None = None) -> dict:
    if calls is not None:
        calls.append(key)
    return {"key": key, "value": int(key[1:]) ** 2}


def _on_failure(job: Job, reason: str) -> dict:
    return {"key": job.key, "failed": reason}


def test_a_killed_run_resumes_with_only_the_missing_jobs(tmp_path):
    jobs = [Job(f"j{i}", (f"j{i}",)) for i in range(5)]
    path = tmp_path / "episodes.jsonl"
    full = map_jobs(_square, jobs, SerialBackend(), _on_failure, ResultsLog.open(path, {"run": 1}, resume=False))
    # Killed after two records, halfway through writing the third.
    lines = path.read_text().splitlines()
    path.write_text("\n".join(lines[:3]) + "\n" + lines[3][: len(lines[3]) // 2])
    calls: list[str] = []
    resumed = map_jobs(_square, [Job(j.key, (j.key, calls)) for j in jobs], SerialBackend(), _on_failure,
                       ResultsLog.open(path, {"run": 1}, resume=True))
    assert calls == ["j2", "j3", "j4"]
    assert resumed.records == full.records and resumed.resumed == 2
    entries = [json.loads(line) for line in path.read_text().splitlines()]
    assert entries[0]["saygrasp"] == "saygrasp-episodes" and [e["key"] for e in entries[1:]] == [j.key for j in jobs]


def test_resuming_refuses_a_file_saygrasp_did_not_write_or_another_runs_log(tmp_path):
    foreign = tmp_path / "notes.jsonl"
    foreign.write_text('{"my": "data"}\n')
    with pytest.raises(SaygraspError, match="not a saygrasp results log"):
        ResultsLog.open(foreign, {"run": 1}, resume=True)
    assert foreign.read_text() == '{"my": "data"}\n'
    ours = tmp_path / "episodes.jsonl"
    ResultsLog.open(ours, {"suite": "smoke", "robot": "panda"}, resume=False)
    with pytest.raises(SaygraspError, match="another run"):
        ResultsLog.open(ours, {"suite": "smoke", "robot": "ur5e"}, resume=True)


def _raises_for(key: str, bad: set[str], tries: list[str]) -> dict:
    tries.append(key)
    if key in bad:
        if key.endswith("once"):
            bad.discard(key)
        raise RuntimeError(f"{key} broke")
    return {"key": key}


def test_a_job_that_fails_is_retried_once_then_recorded_failed(tmp_path):
    tries: list[str] = []
    bad = {"flaky-once", "broken"}
    jobs = [Job(k, (k, bad, tries)) for k in ("ok", "flaky-once", "broken")]
    log = ResultsLog.open(tmp_path / "episodes.jsonl", {"run": 1}, resume=False)
    outcome = map_jobs(_raises_for, jobs, SerialBackend(), _on_failure, log)
    assert sorted(tries) == ["broken", "broken", "flaky-once", "flaky-once", "ok"]
    assert outcome.failed == ["broken"]
    assert outcome.records[1] == {"key": "flaky-once"}
    assert outcome.records[2]["failed"].startswith("worker died 2 times: RuntimeError: broken broke")
    # A resumed run tries the failed job again, and only it.
    tries.clear()
    again = map_jobs(_raises_for, jobs, SerialBackend(), _on_failure,
                     ResultsLog.open(tmp_path / "episodes.jsonl", {"run": 1}, resume=True))
    assert tries == ["broken", "broken"] and again.failed == ["broken"]


# ----------------------------------------------------------------- the command line


def _closed_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_an_unreachable_cluster_is_a_clear_error(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(ray, "is_initialized", lambda: False)  # as in a fresh `saygrasp bench` process
    address = f"127.0.0.1:{_closed_port()}"
    code = main(["bench", "--suite", "smoke", "--ray", address, "--out", str(tmp_path / "b")])
    err = capsys.readouterr().err
    assert code == 2
    assert f"cannot reach the Ray cluster at {address}" in err and "ray start --head" in err
    assert "Traceback" not in err
    assert not list((tmp_path / "b").glob("report.*"))


def test_workers_with_a_cluster_address_is_refused(tmp_path, capsys):
    code = main(["bench", "--suite", "smoke", "--ray", "10.0.0.5:6379", "--workers", "2", "--out", str(tmp_path)])
    assert code == 2 and "--workers" in capsys.readouterr().err


def test_resume_without_an_earlier_run_is_refused_and_makes_nothing(tmp_path, capsys):
    (tmp_path / "notes.txt").write_text("mine")
    code = main(["bench", "--suite", "smoke", "--resume", "--out", str(tmp_path)])
    assert code == 2 and "holds no episodes.jsonl" in capsys.readouterr().err
    assert [p.name for p in tmp_path.iterdir()] == ["notes.txt"]


# ----------------------------------------------------------------- on a local Ray (slow: real episodes)


@pytest.mark.slow
def test_ray_gives_the_serial_results_for_the_same_seeds(local_ray, serial_smoke, tmp_path):
    serial, _ = serial_smoke
    on_ray = run_suite("smoke", ray="local", out_dir=tmp_path)
    assert _same_fields(on_ray.records) == _same_fields(serial.records)
    assert _seeded_metrics(on_ray) == _seeded_metrics(serial)
    assert on_ray.extra["failed_episodes"] == []
    lines = (tmp_path / "episodes.jsonl").read_text().splitlines()
    assert json.loads(lines[0])["run"]["suite"] == "smoke" and len(lines) == 3


@pytest.mark.slow
def test_a_killed_bench_resumes_to_the_same_report(serial_smoke, tmp_path, monkeypatch):
    serial, folder = serial_smoke
    out = tmp_path / "out"
    out.mkdir()
    for name in ("episodes.jsonl", ".saygrasp-outputs.json"):
        (out / name).write_bytes((folder / name).read_bytes())
    lines = (out / "episodes.jsonl").read_text().splitlines()
    (out / "episodes.jsonl").write_text(lines[0] + "\n" + lines[1] + "\n" + lines[2][:40])  # killed mid-line
    ran: list[str] = []
    real = bench.run_spec

    def spy(spec):
        ran.append(spec.id)
        return real(spec)

    monkeypatch.setattr(bench, "run_spec", spy)
    resumed = run_suite("smoke", out_dir=out, resume=True)
    assert ran == [json.loads(lines[2])["key"]]  # the torn one; the whole one is read back
    assert _same_fields(resumed.records) == _same_fields(serial.records)
    assert _seeded_metrics(resumed) == _seeded_metrics(serial) and resumed.extra["resumed_episodes"] == 1


def _exits_once(key: str, marker_dir: str) -> dict:
    marker = Path(marker_dir) / key
    if key.startswith("always") or not marker.exists():
        marker.touch()
        os._exit(3)  # the worker process dies, as on a segfault or the OOM killer
    return {"key": key, "pid": os.getpid()}


@pytest.mark.slow
def test_a_dead_ray_worker_is_retried_once_then_recorded_failed(local_ray, tmp_path):
    jobs = [Job(k, (k, str(tmp_path))) for k in ("dies-once", "always-dies")]
    log = ResultsLog.open(tmp_path / "episodes.jsonl", {"run": 1}, resume=False)
    outcome = map_jobs(_exits_once, jobs, RayBackend(), _on_failure, log)
    assert outcome.records[0]["key"] == "dies-once" and outcome.records[0]["pid"] != os.getpid()
    assert outcome.failed == ["always-dies"]
    assert "worker died 2 times" in outcome.records[1]["failed"]
    entries = [json.loads(line) for line in (tmp_path / "episodes.jsonl").read_text().splitlines()[1:]]
    # The log is in the order the jobs ended (the two retries race), so it is compared as a set.
    assert sorted((e["key"], e["failed"]) for e in entries) == [("always-dies", True), ("dies-once", False)]
    assert ray.is_initialized()  # the backend leaves a Ray it did not start running


@pytest.mark.slow
def test_the_bench_report_names_episodes_whose_worker_died(local_ray, tmp_path, monkeypatch):
    real = bench.run_spec

    def dies_on_the_can(spec):
        if spec.id == "blue-can":
            os._exit(3)
        return real(spec)

    monkeypatch.setattr(bench, "run_spec", dies_on_the_can)
    report = run_suite("smoke", ray="local", out_dir=tmp_path)
    assert report.extra["failed_episodes"] == ["blue-can"]
    assert "Failed episodes (the worker died twice; counted as failures above): 1 of 2: blue-can." in report.markdown
    can = next(r for r in report.records if r["id"] == "blue-can")
    assert can["stage"] == "worker" and can["grasp_success"] is False
    assert dict((n, v) for n, v, _ in report.metrics)["success (%)"] == 50.0
    assert json.loads((tmp_path / "report.json").read_text())["failed_episodes"] == ["blue-can"]
