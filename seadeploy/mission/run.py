"""Run a mission: plan drops, fly the path, release capsules, take each through its lifecycle.

Produces a :class:`MissionResult` (results dict = results.json, events
timeline) and, when given a recorder, logs the scene for replay.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from seadeploy.capsule.lifecycle import CapsuleOutcome, CapsuleState, InflationCache, run_capsule
from seadeploy.mission.plan import plan_drops
from seadeploy.mission.prefetch import prefetch_inflations
from seadeploy.mission.world import World, build_world
from seadeploy.platforms.kinematics import Trajectory, fly_auv, fly_glider
from seadeploy.sweep.execute import close_pool

__all__ = ["MissionResult", "run_mission", "fly"]


@dataclass
class MissionResult:
    world: World
    trajectory: Trajectory
    capsules: list[CapsuleOutcome]
    results: dict
    events: list = field(default_factory=list)


def fly(world: World, release_s=()) -> Trajectory:
    """Fly the path (true current), sampling exactly at the release arcs."""
    common = dict(speed_mps=world.speed_mps, bathymetry=world.bathymetry, current=world.truth,
                  nav_unit=world.nav_unit, nav_fraction=world.nav_fraction)
    if world.is_glider:
        return fly_glider(world.entry, world.path, altitude_m=world.altitude_m, required_s=release_s,
                          water=world.water, **common)
    return fly_auv(world.entry, world.path, altitude_m=world.altitude_m, depth_m=world.depth_m,
                   extra_s=release_s, **common)


def run_mission(scene, *, seed: int | None = None, recorder=None, progress=None,
                truth_offset_mps=None, workers: int | None = None) -> MissionResult:
    """Simulate the whole mission. ``progress(i, n)`` is called after each capsule; ``workers``
    processes run the distinct membrane inflations (default ``SEADEPLOY_WORKERS`` or the machine's
    cores; 1: all in this process, see :mod:`seadeploy.mission.prefetch`)."""
    wall0 = time.perf_counter()
    world = build_world(scene, seed=seed, truth_offset_mps=truth_offset_mps)
    with world.timed("planning"):
        plans = plan_drops(world)
    with world.timed("platform"):
        traj = fly(world, [p.release_s_m for p in plans])
    cache = InflationCache()
    rec_mode = scene.recording.inflation_capsules
    releases = [traj.at_s(plan.release_s_m) for plan in plans]
    recorded = {i for i in range(len(plans))
                if recorder is not None and (rec_mode == "all" or (rec_mode == "first" and i == 0))}
    # distinct membrane inflations start on worker processes now; each capsule below waits for its own
    pool = prefetch_inflations(world, plans, releases, cache, recorded, workers)
    outcomes = []
    try:
        for i, (plan, release) in enumerate(zip(plans, releases)):
            outcomes.append(run_capsule(world, plan, release, cache=cache, recorder=recorder,
                                        record_inflation=i in recorded, heading_rng=world.rng_capsules))
            if progress is not None:
                progress(i + 1, len(plans))
    except BaseException:  # Ctrl-C or an error: the workers' runs are not waited for
        if pool is not None:
            close_pool(pool, abandon=True)
        raise
    if pool is not None:
        close_pool(pool, abandon=False)
    events = sorted((e for o in outcomes for e in o.events), key=lambda e: (e.t_s, e.capsule))
    from seadeploy.mission.results import mission_results
    from seadeploy.mission.sensing import analyse_deployment

    with world.timed("sensing"):
        sensing = analyse_deployment(world, plans, outcomes)
    results = mission_results(world, traj, outcomes, cache=cache, wall_s=time.perf_counter() - wall0)
    results.update(sensing.results)
    results["timing"]["wall_s"] = time.perf_counter() - wall0
    results["cost"] = model_costs(world, outcomes, results["timing"]["wall_s"])
    results["cost"]["inflation_workers"] = pool._max_workers if pool is not None else 1
    results["cost"]["inflation_reruns_after_lost_worker"] = cache.rerun_here
    results["cost"]["lost_worker_error"] = cache.lost_worker_error
    if recorder is not None:
        from seadeploy.mission.recording import record_mission

        record_mission(recorder, world, traj, outcomes, events)
        sensing.record(recorder)
    return MissionResult(world, traj, outcomes, results, events)


def model_costs(world, outcomes, wall_s: float) -> dict:
    """Which effects each model ran and what each model cost (wall time, share of the run); the
    membrane tier also reports the time of each effect's kernel. A model's wall time is summed
    over the processes that ran it: with inflations on worker processes its share can pass 1."""
    fid = world.scene.fidelity
    eff = world.effects
    tiers = {"descent": world.descent, "inflation": world.inflation}
    models = {}
    for key in ("planning", "platform", "descent", "inflation", "anchoring", "sensing"):
        t = world.costs_s.get(key, 0.0)
        entry = {"wall_s": t, "share": t / wall_s if wall_s > 0 else 0.0}
        if key in tiers:
            entry["tier"] = tiers[key].name
            entry["effects"] = sorted(e.value for e in eff & tiers[key].supported_effects)
        if key == "anchoring":
            entry["tier"] = fid.anchoring.model
        models[key] = entry
    per_effect: dict[str, float] = {}
    seen = set()
    for o in outcomes:
        if o.inflation is not None and id(o.inflation) not in seen:
            seen.add(id(o.inflation))
            for k, v in (o.inflation.effect_cost_s or {}).items():
                per_effect[k] = per_effect.get(k, 0.0) + v
    return {"models": models, "inflation_effects_s": per_effect}


def deployed_fraction(outcomes) -> float:
    return float(np.mean([o.state == CapsuleState.DEPLOYED for o in outcomes])) if outcomes else 0.0
