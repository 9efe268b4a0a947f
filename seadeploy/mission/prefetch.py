"""Distinct membrane inflations of a mission, run in parallel worker processes.

Each capsule's inflation (with its pump / caisson run) depends only on its landing, which a
deterministic descent fixes before any capsule's lifecycle starts. The mission therefore
lands every capsule first (:func:`seadeploy.capsule.lifecycle.inflation_job`), submits the
distinct membrane-tier runs to a pool of ``spawn``-ed single-threaded workers (the sweep's
worker set-up: numba ``workqueue`` layer, one BLAS thread) and takes the capsules through
their lifecycles in order, each waiting for its own run. A run on a worker is the same
deterministic function of the same inputs, so where it ran does not change the result.
Lumped-tier runs (milliseconds) and recorded capsules (their frames go to the parent's
recorder) stay in the parent.

Workers: ``SEADEPLOY_WORKERS`` (default: the machine's cores); 1 turns the pool off.
"""

from __future__ import annotations

import multiprocessing as mp
import os
from concurrent.futures import ProcessPoolExecutor

from seadeploy.capsule.lifecycle import InflationCache, _add_costs, inflation_job

__all__ = ["prefetch_inflations", "default_workers"]


def default_workers() -> int:
    env = os.environ.get("SEADEPLOY_WORKERS")
    if env:
        return max(1, int(env))
    from seadeploy.sweep.execute import cpu_count

    return cpu_count()


def prefetch_inflations(world, plans, releases, cache: InflationCache, recorded: set[int],
                        workers: int | None = None) -> ProcessPoolExecutor | None:
    """Start the distinct membrane inflations of ``plans`` (released as ``releases``; capsule
    indices in ``recorded`` excluded) on a process pool, registered in ``cache`` as pending.
    Returns the pool (the caller shuts it down) or None when fewer than two runs would go to it."""
    workers = default_workers() if workers is None else workers
    if workers <= 1 or not any(world.inflation_for(p.index).spec.model == "membrane" for p in plans):
        return None  # (landing every capsule here would only repeat the lifecycle's descents)
    jobs, skip = {}, set()
    for i, (plan, rel) in enumerate(zip(plans, releases)):
        job = inflation_job(world, plan, rel)
        if job is None:
            continue
        key, spec, fn, args = job
        if i in recorded:
            skip.add(key)
        elif spec.model == "membrane":
            jobs.setdefault(key, (fn, spec, args))
    jobs = {k: v for k, v in jobs.items() if k not in skip}
    if len(jobs) < 2:
        return None
    from seadeploy.sweep.execute import WORKER_ENV, _environ, pool_worker_init

    with _environ(WORKER_ENV):  # inherited by the spawned workers before they import anything
        pool = ProcessPoolExecutor(max_workers=min(workers, len(jobs)), mp_context=mp.get_context("spawn"),
                                   initializer=pool_worker_init, initargs=(os.getpid(),))
        for key, (fn, spec, args) in jobs.items():
            cache.put_pending(key, pool.submit(fn, spec, *args), lambda costs: _add_costs(world, costs))
    return pool
