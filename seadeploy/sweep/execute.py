"""Run a sweep's samples: in-process, on a Dask ``LocalCluster``, a process pool, or a remote scheduler.

Schedulers (``--scheduler``):

- ``inprocess`` — a plain loop in this process; needs nothing extra.
- ``local`` — a ``dask.distributed.LocalCluster`` on this machine (one
  single-threaded worker process per core); the default when the optional
  extra ``distributed`` is installed.
- ``processes`` — a standard-library process pool (``spawn`` start method);
  parallel without Dask.
- ``tcp://HOST:PORT`` (any ``scheme://`` address) — an existing Dask
  scheduler; its workers need seadeploy installed.

Workers never oversubscribe cores: each worker process runs one sample at a
time with one numba / BLAS / OpenMP thread (``WORKER_ENV`` is put in spawned
workers' environment before they import numpy or numba, and
:func:`limit_worker_threads` enforces the same at run time, which also covers
remote workers started by hand). Worker processes are started with ``spawn``,
never ``fork``: forking a process that already holds numba/OpenMP/BLAS thread
pools or a Dask event loop is not safe.

Every sample is rebuilt on the worker from ``(spec, index)`` (see
:mod:`seadeploy.sweep.spec`), so where it runs cannot change its result. A
sample that raises records its error and the sweep goes on.
"""

from __future__ import annotations

import math
import os
import time
import traceback
import uuid
from collections.abc import Iterator

from seadeploy.scenario.errors import ScenarioError

__all__ = ["SCHEDULERS", "WORKER_ENV", "default_scheduler", "check_scheduler", "probe_scheduler", "run_sample", "run_chunk",
           "limit_worker_threads", "iter_results", "cpu_count", "start_local_cluster", "close_pool", "pool_worker_init"]

SCHEDULERS = ("inprocess", "local", "processes")

WORKER_ENV = {
    "NUMBA_NUM_THREADS": "1",
    "NUMBA_THREADING_LAYER": "workqueue",  # no OpenMP/TBB runtime: fork-safe, nothing to oversubscribe
    "OMP_NUM_THREADS": "1",
    "OPENBLAS_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
    "SEADEPLOY_WORKERS": "1",  # a worker never starts its own pool (seadeploy.mission.prefetch)
}

_limited = False


def cpu_count() -> int:
    """Cores this process may use (affinity-aware)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def have_distributed() -> bool:
    try:
        import distributed  # noqa: F401
    except ImportError:
        return False
    return True


def default_scheduler() -> str:
    """``local`` when dask.distributed is installed, else ``inprocess``."""
    return "local" if have_distributed() else "inprocess"


def check_scheduler(name: str | None) -> str:
    """Validate ``--scheduler``; raises :class:`ScenarioError` (nothing runs)."""
    name = default_scheduler() if name is None else name
    if "://" in name:
        if not have_distributed():
            raise ScenarioError(f"--scheduler {name} needs dask.distributed: pip install 'seadeploy[distributed]'",
                                field="--scheduler")
        return name
    if name not in SCHEDULERS:
        raise ScenarioError(f"unknown scheduler '{name}'; allowed: {', '.join(SCHEDULERS)} or tcp://HOST:PORT",
                            field="--scheduler")
    if name == "local" and not have_distributed():
        raise ScenarioError("--scheduler local needs dask.distributed: pip install 'seadeploy[distributed]' "
                            "(or use --scheduler inprocess / processes)", field="--scheduler")
    return name


def probe_scheduler(address: str, *, timeout_s: float = 5.0) -> None:
    """Fail fast (before anything is written) when nothing listens at a ``tcp://HOST:PORT`` address."""
    import socket
    from urllib.parse import urlsplit

    u = urlsplit(address)
    if u.scheme != "tcp" or u.hostname is None:
        return  # tls://, ucx://, ...: leave it to the Dask client
    try:
        port = u.port or 8786
        with socket.create_connection((u.hostname, port), timeout=timeout_s):
            pass
    except (OSError, ValueError) as e:
        raise ScenarioError(f"cannot reach the Dask scheduler at {address}: {e}", field="--scheduler") from None


def limit_worker_threads() -> None:
    """One numba and one BLAS/OpenMP thread in this (worker) process.

    Order matters: the simulator's modules are imported first (so the BLAS
    libraries they load are present), numba's threading layer is launched as
    ``workqueue`` with one thread (no OpenMP runtime gets loaded), and only
    then are the BLAS/OpenMP pools limited. Cheap to repeat (about 1 ms):
    :func:`run_chunk` calls it per task, catching libraries loaded later.
    """
    global _limited
    if not _limited:
        for k, v in WORKER_ENV.items():
            os.environ.setdefault(k, v)
        import seadeploy.runner  # noqa: F401 - load the BLAS users before limiting them

        try:
            import numba

            if os.environ.get("NUMBA_THREADING_LAYER") == WORKER_ENV["NUMBA_THREADING_LAYER"]:
                numba.config.THREADING_LAYER = WORKER_ENV["NUMBA_THREADING_LAYER"]
            numba.set_num_threads(1)
        except Exception:  # pragma: no cover - numba missing or its threading layer refused
            pass
        _limited = True
    try:
        from threadpoolctl import threadpool_limits

        threadpool_limits(limits=1)
    except ImportError:  # pragma: no cover - threadpoolctl is a dependency
        pass


def pool_worker_init(parent_pid: int | None = None) -> None:
    """Initializer of this package's process-pool workers (``initargs=(os.getpid(),)``): a
    watchdog thread that ends the worker once its parent ``parent_pid`` is gone, then
    :func:`limit_worker_threads`. A worker of a parent killed outright (SIGKILL, a crash) would
    otherwise finish its task and then block for ever writing the result to a pipe that nobody
    reads. The watchdog starts first and is given the parent's PID: a parent killed while the
    worker still imports the simulator is seen too. (Not for Dask workers: a worker started by
    hand is meant to outlive the shell that started it; Dask's nanny looks after its own.)"""
    import threading

    parent = os.getppid() if parent_pid is None else parent_pid

    def watch():
        while os.getppid() == parent:
            time.sleep(0.5)
        os._exit(1)

    threading.Thread(target=watch, name="seadeploy-parent-watch", daemon=True).start()
    limit_worker_threads()


def _error_text(exc: BaseException) -> str:
    text = f"{type(exc).__name__}: {exc}".replace("\n", " ")
    return text if len(text) <= 500 else text[:497] + "..."


def run_sample(spec, index: int) -> dict:
    """One sample's row: its design values, seed, status, error and quantities (never raises)."""
    s = spec.sample(index)
    row = {"index": s.index, "grid_point": s.grid_point, "replicate": s.replicate, "seed": s.seed}
    row.update(s.values)
    t0 = time.perf_counter()
    try:
        from seadeploy.runner import run_scene

        results = run_scene(spec.scene_for(s), seed=s.seed)
        row["status"], row["error"] = "ok", None
        for q in spec.quantities:
            row[q.name] = q.extract(results)
    except Exception as exc:  # a failed sample records its error; the sweep goes on
        row["status"], row["error"] = "error", _error_text(exc)
        if os.environ.get("SEADEPLOY_SWEEP_TRACEBACK"):
            row["error"] += " | " + traceback.format_exc(limit=4).replace("\n", " | ")
        for q in spec.quantities:
            row[q.name] = math.nan
    row["wall_s"] = time.perf_counter() - t0
    return row


def run_chunk(spec, indices) -> list[dict]:
    """Worker task: a few samples in one go (amortises scheduling overhead)."""
    limit_worker_threads()
    return [run_sample(spec, i) for i in indices]


def _chunks(indices: list[int], size: int) -> list[list[int]]:
    return [indices[k:k + size] for k in range(0, len(indices), size)]


def auto_chunk(n: int, workers: int) -> int:
    """About 8 tasks per worker, at most 16 samples per task."""
    return max(1, min(16, math.ceil(n / (8 * max(workers, 1)))))


def iter_results(spec, indices, *, scheduler: str, workers: int | None = None, chunk: int | None = None,
                 on_lost=None, _task=None) -> Iterator[list[dict]]:
    """Yield lists of finished rows as they complete (in completion order).

    A task whose *worker* dies (crash, out of memory, lost connection) is not a
    sample failure: its samples are passed to ``on_lost(indices, exc)`` and not
    written, so ``--resume`` runs them again; without ``on_lost`` the error
    propagates. Closing the generator early (an exception in the consumer,
    Ctrl-C) cancels what is still queued and shuts down any cluster it started.
    """
    indices = list(indices)
    if not indices:
        return
    scheduler = check_scheduler(scheduler)
    task = _task or run_chunk
    if scheduler == "inprocess":
        for i in indices:
            yield [run_sample(spec, i)]
        return
    if scheduler == "processes":
        yield from _iter_pool(spec, indices, workers or cpu_count(), chunk, task, on_lost)
        return
    yield from _iter_dask(spec, indices, scheduler, workers, chunk, task, on_lost)


def _lost(on_lost, chunk, exc):
    if on_lost is None:
        raise exc
    on_lost(list(chunk), exc)


def close_pool(pool, *, abandon: bool) -> None:
    """Shut a ``ProcessPoolExecutor`` down. Normally (``abandon`` false) its queued work is
    cancelled and its workers are joined. When ``abandon`` (an interrupt or an error left its
    work unwanted) the workers are terminated instead: a pool shut down with ``wait`` lets each
    worker finish its running task and the one already queued behind it (a membrane run or a
    sweep chunk: minutes), so Ctrl-C would take that long to act."""
    if not abandon:
        pool.shutdown(wait=True, cancel_futures=True)
        return
    # (Python 3.14's ``terminate_workers`` does the same, without the joins.) The pool's manager
    # thread joins the workers too: it is joined last, so that no worker is reported alive
    # after the thread reaped it but before it recorded the exit code.
    procs = list((getattr(pool, "_processes", None) or {}).values())
    manager = getattr(pool, "_executor_manager_thread", None)
    pool.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        if p.is_alive():
            p.terminate()
    for p in procs:
        p.join(timeout=10.0)
    if manager is not None:
        manager.join(timeout=10.0)


def _iter_pool(spec, indices, workers, chunk, task, on_lost):
    import multiprocessing as mp
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

    size = chunk or auto_chunk(len(indices), workers)
    with _environ(WORKER_ENV):  # inherited by the spawned workers before they import anything
        pool = ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn"),
                                   initializer=pool_worker_init, initargs=(os.getpid(),))
        pending = {pool.submit(task, spec, c): c for c in _chunks(indices, size)}
    try:
        while pending:
            done, _ = wait(pending, return_when=FIRST_COMPLETED)
            for f in done:
                c = pending.pop(f)
                try:
                    rows = f.result()
                except Exception as exc:  # BrokenProcessPool: a worker died
                    _lost(on_lost, c, exc)
                    continue
                yield rows
    except BaseException:  # an interrupt, an error, or the consumer closing this generator early
        close_pool(pool, abandon=True)
        raise
    close_pool(pool, abandon=False)


def start_local_cluster(n_workers: int, **kwargs):
    """A ``LocalCluster`` of ``n_workers`` spawned, single-threaded worker processes with
    :data:`WORKER_ENV` in their environment (close it when done)."""
    import logging

    import dask
    from distributed import LocalCluster

    opts = dict(n_workers=n_workers, threads_per_worker=1, processes=True, env=dict(WORKER_ENV),
                dashboard_address=None, silence_logs=logging.WARNING) | kwargs
    with dask.config.set({"distributed.worker.multiprocessing-method": "spawn"}):
        return LocalCluster(**opts)


def _iter_dask(spec, indices, scheduler, workers, chunk, task, on_lost):
    from distributed import Client, as_completed

    cluster = None
    if scheduler == "local":
        n = workers or cpu_count()
        cluster = start_local_cluster(n)
        client = Client(cluster)
    else:
        try:
            client = Client(scheduler, timeout="10s")
        except OSError as e:
            raise ScenarioError(f"cannot reach the Dask scheduler at {scheduler}: {e}",
                                field="--scheduler") from None
        n = max(1, sum(w.get("nthreads", 1) for w in client.scheduler_info()["workers"].values()))
    futures = []
    try:
        spec_f = client.scatter(spec, broadcast=True)
        size = chunk or auto_chunk(len(indices), n)
        tag = uuid.uuid4().hex[:8]
        futures = {client.submit(task, spec_f, c, pure=False, key=f"seadeploy-sweep-{tag}-{c[0]}"): c
                   for c in _chunks(indices, size)}
        for f in as_completed(futures):
            try:
                rows = f.result()
            except Exception as exc:  # KilledWorker, CommClosedError: the worker, not the sample, failed
                _lost(on_lost, futures[f], exc)
                continue
            yield rows
    finally:
        if futures:
            client.cancel(list(futures))
        client.close()
        if cluster is not None:
            cluster.close()


class _environ:
    """Temporarily set environment variables (restored afterwards)."""

    def __init__(self, env: dict):
        self.env = env
        self.saved: dict = {}

    def __enter__(self):
        self.saved = {k: os.environ.get(k) for k in self.env}
        os.environ.update(self.env)
        return self

    def __exit__(self, *exc):
        for k, v in self.saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
        return False
