"""Map an episode function over jobs, with a progress bar, resumable results and retries.

``map_jobs(fn, jobs, backend)`` is the one loop every bulk run shares (``saygrasp bench``
today; bulk grasp-data generation can reuse it as is): ``fn(*job.args)`` returns a
JSON-able record, and the backend decides where it runs (``SerialBackend`` here,
``PoolBackend`` in local processes, ``eval.ray_backend.RayBackend`` as Ray tasks).

- Each record is appended to a ``ResultsLog`` (JSON lines) the moment it arrives, so a
  run that dies loses only the episodes in flight; ``ResultsLog.open(..., resume=True)``
  hands back what is already there and ``map_jobs`` runs only the rest.
- A job whose worker dies (the process exits, the node goes away, ``fn`` raises) is run
  once more; a second failure is recorded through ``on_failure`` (a record the metrics
  count as a failed episode) and listed in ``RunOutcome.failed``.
- Every record goes through JSON before it is used, so a fresh record and one read back
  from the log are the same data and a resumed run reports what an unbroken one would.
"""

from __future__ import annotations

import json
from collections import deque
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from multiprocessing import get_context
from pathlib import Path
from typing import Any, Callable, Protocol

from tqdm import tqdm

from saygrasp.core.errors import SaygraspError
from saygrasp.core.io import atomic_write_text, to_jsonable

Record = dict[str, Any]
EpisodeFn = Callable[..., Record]
RETRIES = 1  # a job whose worker died is run once more before it is recorded as failed
LOG_KIND = "saygrasp-episodes"  # the first line of every results log we write says so
LOG_FORMAT = 1


@dataclass(frozen=True)
class Job:
    """One call of the episode function: ``key`` names it in the log (unique in a run)."""

    key: str
    args: tuple


@dataclass(frozen=True)
class WorkerDied:
    """A job that returned no record: its worker process or node died, or ``fn`` raised."""

    reason: str


class Backend(Protocol):
    """Where jobs run. ``submit`` starts one; ``next_done`` blocks until one finishes."""

    capacity: int  # jobs kept in flight at once

    def submit(self, fn: EpisodeFn, job: Job) -> None: ...

    def next_done(self) -> tuple[Job, Record | WorkerDied]: ...

    def close(self) -> None: ...


@dataclass
class RunOutcome:
    records: list[Record]  # in job order
    failed: list[str] = field(default_factory=list)  # keys whose worker died twice
    resumed: int = 0  # records read back from the log instead of run


def _plain(record: Record) -> Record:
    return json.loads(json.dumps(to_jsonable(record), ensure_ascii=False))


class ResultsLog:
    """Per-job records as JSON lines after a header line naming the run (``run``: any JSON dict,
    e.g. suite, robot and a digest of the settings). Resuming checks the header is ours and the
    same run's; a torn last line (the run was killed mid-write) is dropped."""

    def __init__(self, path: Path, done: dict[str, Record]) -> None:
        self.path = path
        self.done = done  # key -> record, from the log (jobs whose worker died twice are not done)

    @classmethod
    def open(cls, path: Path, run: dict[str, Any], resume: bool) -> "ResultsLog":
        header = {"saygrasp": LOG_KIND, "format": LOG_FORMAT, "run": _plain(run)}
        lines: list[str] = []
        done: dict[str, Record] = {}
        if resume and path.exists():
            lines, done = _read_log(path, header)
        # Rewritten (ours: checked above, or listed in the output folder's manifest), so the next
        # append never lands on the end of a torn line.
        atomic_write_text(path, "".join(line + "\n" for line in [json.dumps(header, ensure_ascii=False), *lines]))
        return cls(path, done)

    def append(self, key: str, record: Record, failed: bool = False) -> None:
        line = json.dumps({"key": key, "failed": failed, "record": record}, ensure_ascii=False)
        with self.path.open("a", encoding="utf-8") as f:
            f.write(line + "\n")
            f.flush()


def _read_log(path: Path, header: dict[str, Any]) -> tuple[list[str], dict[str, Record]]:
    text = path.read_text(encoding="utf-8", errors="replace").splitlines()
    try:
        first = json.loads(text[0]) if text else None
    except json.JSONDecodeError:
        first = None
    if not isinstance(first, dict) or first.get("saygrasp") != LOG_KIND:
        raise SaygraspError(f"{path} is not a saygrasp results log; it was left alone",
                            "give another --out folder, or drop --resume")
    if first.get("format") != LOG_FORMAT or first.get("run") != header["run"]:
        raise SaygraspError(f"{path} holds another run's episodes ({first.get('run')})",
                            "resume with the same suite and options, or drop --resume to start afresh")
    kept, done = [], {}
    for line in text[1:]:
        try:
            entry = json.loads(line)
            key, record, failed = entry["key"], entry["record"], bool(entry.get("failed"))
        except (json.JSONDecodeError, KeyError, TypeError):
            continue  # a line torn by a killed run: that job runs again
        kept.append(line)
        if failed:
            done.pop(key, None)  # its worker died twice: a resumed run tries it again
        else:
            done[key] = record
    return kept, done


class SerialBackend:
    """In this process, one job at a time (the models load once, in this process)."""

    capacity = 1

    def __init__(self) -> None:
        self._queue: list[tuple[EpisodeFn, Job]] = []

    def submit(self, fn: EpisodeFn, job: Job) -> None:
        self._queue.append((fn, job))

    def next_done(self) -> tuple[Job, Record | WorkerDied]:
        fn, job = self._queue.pop(0)
        try:
            return job, fn(*job.args)
        except Exception as err:  # the episode functions never raise; a bug in one is a failed job
            return job, WorkerDied(f"{type(err).__name__}: {err}")

    def close(self) -> None:
        self._queue.clear()


class PoolBackend:
    """``workers`` local processes (spawned: a fresh GL context and model cache each). A process
    that dies breaks the pool: the run stops with a clear error, and ``--resume`` goes on."""

    def __init__(self, workers: int) -> None:
        self.capacity = 2 * workers
        self._pool = ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn"))
        self._pending: dict[Future, Job] = {}

    def submit(self, fn: EpisodeFn, job: Job) -> None:
        self._pending[self._pool.submit(fn, *job.args)] = job

    def next_done(self) -> tuple[Job, Record | WorkerDied]:
        done, _ = wait(self._pending, return_when=FIRST_COMPLETED)
        fut = next(iter(done))
        job = self._pending.pop(fut)
        try:
            return job, fut.result()
        except BrokenProcessPool:
            raise SaygraspError("a worker process died, and with it the process pool",
                                "run again with --resume to go on from the finished episodes, "
                                "or use --ray, which retries a dead worker's episode") from None
        except Exception as err:
            return job, WorkerDied(f"{type(err).__name__}: {err}")

    def close(self) -> None:
        self._pool.shutdown(wait=True, cancel_futures=True)


def map_jobs(
    fn: EpisodeFn,
    jobs: list[Job],
    backend: Backend,
    on_failure: Callable[[Job, str], Record],
    log: ResultsLog | None = None,
    desc: str = "episodes",
) -> RunOutcome:
    """Run ``fn`` over ``jobs`` on ``backend`` (see the module doc); the backend is closed after."""
    keys = [job.key for job in jobs]
    if len(set(keys)) != len(keys):
        raise ValueError("job keys must be unique: the results log and resuming go by key")
    wanted = set(keys)
    got: dict[str, Record] = {k: _plain(r) for k, r in (log.done if log else {}).items() if k in wanted}
    resumed = len(got)
    todo = deque(job for job in jobs if job.key not in got)
    tries: dict[str, int] = {}
    failed: list[str] = []
    bar = tqdm(total=len(jobs), initial=len(got), desc=desc, unit="ep")
    try:
        in_flight = 0
        while todo or in_flight:
            while todo and in_flight < backend.capacity:
                backend.submit(fn, todo.popleft())
                in_flight += 1
            job, result = backend.next_done()
            in_flight -= 1
            if isinstance(result, WorkerDied):
                tries[job.key] = tries.get(job.key, 0) + 1
                if tries[job.key] <= RETRIES:
                    todo.appendleft(job)  # again, next
                    continue
                failed.append(job.key)
                result = on_failure(job, f"worker died {tries[job.key]} times: {result.reason}")
            got[job.key] = _plain(result)
            if log is not None:
                log.append(job.key, got[job.key], failed=job.key in failed)
            bar.update()
    finally:
        bar.close()
        backend.close()
    return RunOutcome([got[k] for k in keys], sorted(failed), resumed=resumed)
