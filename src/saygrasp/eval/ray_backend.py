"""Jobs as Ray tasks: a local Ray started here, or a running cluster at an address.

The ``eval.runner.Backend`` for ``saygrasp bench --ray [ADDRESS]``. Ray keeps its worker
processes between tasks, so ``eval.worker`` loads the object library and models once per
worker process, as the local process pool does. Ray is an optional extra
(``pip install 'saygrasp[ray]'``); it is imported only when this backend is made.

Nothing here reaches the internet: no dashboard (``include_dashboard=False``) and no usage
statistics (``RAY_USAGE_STATS_ENABLED=0``, unless the caller set it). An address is probed
with a plain TCP connection first, because ``ray.init`` waits minutes on an address that
does not answer.
"""

from __future__ import annotations

import logging
import os
import socket
from typing import Any

from saygrasp.core.errors import SaygraspError
from saygrasp.eval.runner import EpisodeFn, Job, Record, WorkerDied

log = logging.getLogger(__name__)

PROBE_TIMEOUT_S = 5.0
# What the episodes need in a worker's environment before they import mujoco and torch: a
# cluster's workers do not inherit this shell's, so they travel in the job's runtime_env.
WORKER_ENV = ("MUJOCO_GL", "OMP_NUM_THREADS", "HF_HUB_OFFLINE", "TRANSFORMERS_OFFLINE")
HINT = ("start the cluster with `ray start --head` on its head node (port 6379 unless --port says "
        "otherwise) and `ray start --address HEAD:6379` on the others, check the address and the "
        "firewall, or give --ray without an address to run on a local Ray")


def _import_ray() -> Any:
    try:
        import ray  # optional: only --ray needs it
    except ImportError:
        raise SaygraspError("--ray needs Ray, which is not installed",
                            "pip install 'saygrasp[ray]' (ray==2.61.0), or run without --ray") from None
    return ray


def probe(address: str, timeout: float = PROBE_TIMEOUT_S) -> None:
    """Fail fast, with the address named, when nothing answers at ``HOST:PORT`` (or ``ray://HOST:PORT``)."""
    if address in ("auto", "local"):
        return  # Ray finds (or fails to find) the machine's own cluster at once
    host, sep, port = address.removeprefix("ray://").rpartition(":")
    if not sep or not host or not port.isdigit():
        raise SaygraspError(f"--ray {address}: not a Ray address", "give HOST:PORT, e.g. --ray 10.0.0.5:6379")
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=timeout).close()
    except OSError as err:
        raise SaygraspError(f"cannot reach the Ray cluster at {address} ({err.strerror or err})", HINT) from None


class RayBackend:
    """Each job one Ray task of one CPU. ``address`` None: the Ray this process already joined,
    or a local one of ``num_cpus`` CPUs (default: this machine's)."""

    def __init__(self, address: str | None = None, num_cpus: int | None = None) -> None:
        ray = _import_ray()
        self._ray = ray
        self._started = not ray.is_initialized()
        if self._started:
            _init(ray, address, num_cpus)
        cpus = int(ray.cluster_resources().get("CPU", 0))
        if cpus < 1:
            self.close()
            raise SaygraspError(f"the Ray cluster{' at ' + address if address else ''} has no CPUs for the episodes",
                                "start its nodes with CPUs (ray start --num-cpus N)")
        self.capacity = 2 * cpus  # a few queued per CPU, not the whole run: the log keeps up
        self._remote: dict[EpisodeFn, Any] = {}
        self._pending: dict[Any, Job] = {}

    def submit(self, fn: EpisodeFn, job: Job) -> None:
        if fn not in self._remote:
            # Our own retry (eval.runner) counts the tries, so Ray's is off.
            self._remote[fn] = self._ray.remote(num_cpus=1, max_retries=0)(fn)
        self._pending[self._remote[fn].remote(*job.args)] = job

    def next_done(self) -> tuple[Job, Record | WorkerDied]:
        (ref,), _ = self._ray.wait(list(self._pending), num_returns=1)
        job = self._pending.pop(ref)
        try:
            return job, self._ray.get(ref)
        except self._ray.exceptions.RayError as err:  # the worker or its node died, or the task raised
            return job, WorkerDied(f"{type(err).__name__}: {str(err).strip().splitlines()[-1][:300]}")

    def close(self) -> None:
        for ref in self._pending:  # an interrupted run leaves no tasks behind on a cluster
            try:
                self._ray.cancel(ref)
            except Exception:  # already finished, or the cluster is gone: nothing to cancel
                log.debug("cancel failed", exc_info=True)
        self._pending.clear()
        if self._started and self._ray.is_initialized():
            self._ray.shutdown()


def _init(ray: Any, address: str | None, num_cpus: int | None) -> None:
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")  # no usage reports sent anywhere
    os.environ.setdefault("MUJOCO_GL", "egl")  # a local Ray's workers inherit it
    options: dict[str, Any] = dict(include_dashboard=False, log_to_driver=False, logging_level=logging.WARNING)
    if address is None:
        # "local": always a new Ray for this run; a bare ray.init() would join whatever cluster
        # `ray start` last left on this machine (/tmp/ray/ray_current_cluster), even a dead one.
        options["num_cpus"] = num_cpus or os.cpu_count() or 1
    else:
        probe(address)
        options["runtime_env"] = {"env_vars": {k: os.environ[k] for k in WORKER_ENV if k in os.environ}}
    try:
        ray.init(address=address or "local", **options)
    except (ConnectionError, RuntimeError, ValueError, TimeoutError) as err:
        where = f"the Ray cluster at {address}" if address else "a local Ray"
        raise SaygraspError(f"cannot start or join {where}: {str(err).strip().splitlines()[0][:200]}", HINT) from None
