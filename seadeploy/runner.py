"""Run any scene kind and return its results dictionary (what results.json holds)."""

from __future__ import annotations

import time

from seadeploy.ocean.seawater import ATMOSPHERE_PA
from seadeploy.physics.inflation.base import InflationConditions, InflowConstant
from seadeploy.physics.inflation.fidelity import inflation_tier
from seadeploy.physics.inflation.inflow import InflowRegulated

__all__ = ["run_scene", "run_inflation_scene", "run_anchor_scene", "inflation_scene_conditions"]


def inflation_scene_conditions(scene) -> InflationConditions:
    w = scene.water.seawater()
    d = scene.depth_m
    if scene.in_air:
        return InflationConditions(depth_m=0.0, ambient_pressure_Pa=ATMOSPHERE_PA, water_density_kgpm3=1.204,
                                   water_bulk_modulus_Pa=1.42e5, gravity_mps2=float(w.gravity_mps2(0.0)),
                                   temperature_C=20.0, on_seabed=True)
    _, ct = w._sa_ct(d)
    return InflationConditions(depth_m=d, ambient_pressure_Pa=float(w.absolute_pressure_Pa(d)),
                               water_density_kgpm3=float(w.density_kgpm3(d)),
                               water_bulk_modulus_Pa=float(w.bulk_modulus_Pa(d)),
                               gravity_mps2=float(w.gravity_mps2(d)), temperature_C=float(ct), on_seabed=True)


def run_inflation_scene(scene, *, recorder=None) -> dict:
    wall0 = time.perf_counter()
    tier = inflation_tier(scene.fidelity.inflation)
    cond = inflation_scene_conditions(scene)
    f = scene.inflow
    if f.hold_working_pressure:
        inflow = InflowRegulated(f.flow_m3ps, scene.tube.working_pressure_Pa)
    else:
        inflow = InflowConstant(f.flow_m3ps, f.stop_s if f.stop_s is not None else float("inf"))
    res = tier.simulate(scene.tube, cond, inflow, effects=frozenset(scene.effects) & tier.supported_effects,
                        t_end_s=scene.duration_s, recorder=recorder, entity="world/inflation",
                        record_interval_s=scene.recording.inflation_cadence_s)
    return {
        "scenario": {"name": scene.name, "scene": scene.scene, "seed": scene.seed},
        "effects": sorted(e.value for e in scene.effects),
        "conditions": {"depth_m": cond.depth_m, "ambient_pressure_Pa": cond.ambient_pressure_Pa,
                       "water_density_kgpm3": cond.water_density_kgpm3},
        "inflation": res.to_dict(),
        "timing": {"wall_s": time.perf_counter() - wall0},
    }


def run_anchor_scene(scene, *, recorder=None) -> dict:
    """The anchor scene: simulate_anchor against the lumped structure; anchor/pump keys at top level."""
    from seadeploy.physics.anchor.network import simulate_anchor

    wall0 = time.perf_counter()
    w = scene.water.seawater()
    d = scene.depth_m
    _, ct = w._sa_ct(d)
    cond = InflationConditions(depth_m=d, ambient_pressure_Pa=float(w.absolute_pressure_Pa(d)),
                               water_density_kgpm3=float(w.density_kgpm3(d)),
                               water_bulk_modulus_Pa=float(w.bulk_modulus_Pa(d)),
                               gravity_mps2=float(w.gravity_mps2(d)), temperature_C=float(ct))
    from seadeploy.effects import Effect
    from seadeploy.physics.anchor.network import PumpNetwork

    a = scene.fidelity.anchoring
    net = PumpNetwork(scene.capsule, scene.soil, cond, leakage_in_tier=Effect.LEAKAGE not in scene.effects)
    res = simulate_anchor(scene.capsule, scene.soil, cond, t_end_s=scene.duration_s, dt_s=a.dt_s, hold_s=a.hold_s,
                          network=net, recorder=recorder, entity="anchor")
    out = res.to_dict(with_history=True)  # penetration, suction, valve lift, flow split, power, energy
    return {"scenario": {"name": scene.name, "scene": scene.scene, "seed": scene.seed},
            "effects": sorted(e.value for e in scene.effects), **out,
            "timing": {"wall_s": time.perf_counter() - wall0}}


def run_scene(scene, *, seed: int | None = None, recorder=None, progress=None) -> dict:
    if scene.scene == "mission":
        from seadeploy.mission.run import run_mission

        return run_mission(scene, seed=seed, recorder=recorder, progress=progress).results
    if scene.scene == "inflation":
        return run_inflation_scene(scene, recorder=recorder)
    if scene.scene == "anchor":
        return run_anchor_scene(scene, recorder=recorder)
    if scene.scene == "verification":
        from seadeploy.verification import run_verification

        t0 = time.perf_counter()
        v = run_verification(scene.verification)
        return {"scenario": {"name": scene.name, "scene": scene.scene, "seed": scene.seed}, "verification": v,
                "timing": {"wall_s": time.perf_counter() - t0}}
    raise ValueError(f"unknown scene kind {scene.scene!r}")  # pragma: no cover - schema forbids it
