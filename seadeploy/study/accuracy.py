"""What accuracy costs: one scene across the fidelity ladder, error against the finest, wall time.

A *rung* is one inflation fidelity spec (lumped at a time step; membrane at an
element size, time step and integrator). Each rung runs the scene's tube
under the scene's conditions and inflow; a short first run (``WARMUP_S`` of
simulated time) takes the numba compile / cache load and is timed separately,
then ``repeats`` whole runs give the median wall time (``repeats = 0``: one
run, compile included).
The finest rung (the last one listed; by default the finest membrane rung when
the membrane tier is available) is the reference. Errors are reported for the
quantities users care about:

- ``deploy_time_s`` (relative error),
- ``tie_release_times_s`` (largest absolute error over the ties, s),
- ``sensor_positions_m`` (largest distance between corresponding rigid node
  sets: sealing ends and connectors, m),
- ``peak_pressure_Pa`` (relative error).

Rungs are *families* varying one control (``dt_s`` or ``element_size_m``);
the observed convergence order of each family is fitted (log error vs log h,
against the family's own finest rung, least squares). The Pareto front marks
rungs no other rung beats in both wall time and deploy-time error.
:func:`recommend` picks the cheapest rung meeting an error budget.
"""

from __future__ import annotations

import math
import statistics
import time
from dataclasses import asdict, dataclass, field

import numpy as np

from seadeploy.physics.inflation.fidelity import INFLATION_TIERS, inflation_tier

__all__ = ["Rung", "RungResult", "StudyResult", "default_ladder", "run_study", "recommend", "QUANTITIES",
           "fit_order", "study_inputs"]

QUANTITIES = ("deploy_time_s", "tie_release_times_s", "sensor_positions_m", "peak_pressure_Pa")


@dataclass(frozen=True)
class Rung:
    """One fidelity setting. ``family`` groups rungs that vary one control ``h_name``."""

    label: str
    spec: dict
    family: str
    h_name: str
    h: float


@dataclass
class RungResult:
    label: str
    family: str
    model: str
    h_name: str
    h: float
    compile_s: float
    wall_s: float
    walls_s: list[float]
    deploy_time_s: float | None
    tie_release_times_s: list[float]
    peak_pressure_Pa: float | None
    sensor_positions_m: list[list[float]]
    newton_iterations: int | None
    step_cuts: int | None
    deployed: bool
    failure: str | None
    errors: dict[str, float | None] = field(default_factory=dict)
    pareto: bool = False
    penetrated_faces: int | None = None  # membrane: film through film at the end of the run
    extension_m: float | None = None  # inlet to far end at the end of the run
    unfolded_time_s: float | None = None  # far end first 0.9 of the tube length out


@dataclass
class StudyResult:
    scene: str
    reference: str
    rungs: list[RungResult]
    orders: dict[str, dict[str, float | None]]
    set: dict = field(default_factory=dict)  # scenario fields the command line set (--set)

    def to_dict(self) -> dict:
        out = {"scene": self.scene, "reference": self.reference, "orders": self.orders,
               "rungs": [asdict(r) for r in self.rungs]}
        if self.set:
            out["set"] = self.set
        return out


def default_ladder(*, quick: bool = False, tiers=("lumped",)) -> list[Rung]:
    """Lumped at four time steps, then (when ``"membrane"`` is in ``tiers`` and the tier is available) the
    membrane tier at several element sizes and time steps, backward Euler beside BDF2 and Newton's
    tolerances 10x looser beside the defaults; the last rung is the
    reference. The membrane rungs are opt-in: on the full seed tube each takes ~1-4 minutes of wall time
    (the quick ladder, reference 6 mm, a few minutes in all; the full one, to 4.5 mm, longer)."""
    rungs = [Rung(f"lumped dt={dt:g}s", {"model": "lumped", "dt_s": dt}, "lumped dt", "dt_s", dt)
             for dt in ((4e-3, 2e-3, 1e-3) if quick else (8e-3, 4e-3, 2e-3, 1e-3))]
    if "lumped" not in tiers:
        rungs = []
    if "membrane" not in INFLATION_TIERS or "membrane" not in tiers:
        return rungs
    # quick: a few minutes on the seed tube (reference 6 mm); full: down to the seed's 4.5 mm
    sizes = (8e-3, 7e-3) if quick else (9e-3, 6.5e-3, 4.5e-3)
    dts = (2e-2,) if quick else (4e-2, 2e-2, 1e-2)
    fine_h, fine_dt = (6e-3, 1e-2) if quick else (4.5e-3, 1e-2)
    for dt in dts:
        rungs.append(Rung(f"membrane bdf2 h={sizes[0] * 1e3:g}mm dt={dt:g}s",
                          {"model": "membrane", "integrator": "bdf2", "element_size_m": sizes[0], "dt_s": dt,
                           "dt_max_s": dt}, "membrane bdf2 dt", "dt_s", dt))
    rungs.append(Rung(f"membrane backward_euler h={sizes[0] * 1e3:g}mm dt={dts[-1]:g}s",
                      {"model": "membrane", "integrator": "backward_euler", "element_size_m": sizes[0],
                       "dt_s": dts[-1], "dt_max_s": dts[-1]}, "membrane be dt", "dt_s", dts[-1]))
    # Newton's tolerances 10x looser than the defaults, beside the same rung at the defaults: what
    # converging each step further buys
    from seadeploy.physics.inflation.membrane.spec import InflationMembraneSpec

    tol = {k: 10.0 * InflationMembraneSpec.model_fields[k].default
           for k in ("newton_force_rtol", "newton_pressure_tol_Pa")}
    rungs.append(Rung(f"membrane bdf2 h={sizes[0] * 1e3:g}mm dt={dts[-1]:g}s Newton tol x10",
                      {"model": "membrane", "integrator": "bdf2", "element_size_m": sizes[0],
                       "dt_s": dts[-1], "dt_max_s": dts[-1], **tol}, "membrane bdf2 tol",
                      "newton_force_rtol", tol["newton_force_rtol"]))
    for h in sizes[1:] + (fine_h,):
        rungs.append(Rung(f"membrane bdf2 h={h * 1e3:g}mm dt={fine_dt:g}s",
                          {"model": "membrane", "integrator": "bdf2", "element_size_m": h, "dt_s": fine_dt,
                           "dt_max_s": fine_dt}, "membrane bdf2 h", "element_size_m", h))
    return rungs


def study_inputs(scene):
    """(tube, conditions, inflow, effects, t_end_s) the study inflates: an inflation scene's own, or a
    mission's first capsule's (tube, landing conditions and pump)."""
    from seadeploy.physics.inflation.base import InflowConstant
    from seadeploy.physics.inflation.inflow import InflowRegulated

    if scene.scene == "inflation":
        from seadeploy.runner import inflation_scene_conditions

        f = scene.inflow
        inflow = (InflowRegulated(f.flow_m3ps, scene.tube.working_pressure_Pa) if f.hold_working_pressure
                  else InflowConstant(f.flow_m3ps, f.stop_s if f.stop_s is not None else math.inf))
        return scene.tube, inflation_scene_conditions(scene), inflow, frozenset(scene.effects), scene.duration_s
    if scene.scene == "mission":
        from seadeploy.capsule.lifecycle import inflation_conditions
        from seadeploy.mission.plan import plan_drops
        from seadeploy.mission.world import build_world

        world = build_world(scene)
        plan = plan_drops(world)[0]
        cap = plan.capsule
        xy = np.asarray(plan.target_xy_m)
        cond = inflation_conditions(world, xy, float(world.bathymetry.depth_at(xy)))
        inflow = InflowRegulated(cap.pump.flow_m3ps, cap.tube.working_pressure_Pa)
        t_end = 3.0 * sum(cap.tube.chamber_volumes_m3()) / cap.pump.flow_m3ps + 30.0
        return cap.tube, cond, inflow, frozenset(scene.effects), t_end
    raise ValueError(f"the accuracy study runs inflation and mission scenes, not '{scene.scene}'")


WARMUP_S = 0.05  # simulated seconds of the compile / cache-load run before the timed runs


def _run_rung(rung: Rung, inputs, repeats: int) -> RungResult:
    from pydantic import TypeAdapter

    from seadeploy.physics.inflation.fidelity import InflationFidelity

    spec = TypeAdapter(InflationFidelity).validate_python(rung.spec)
    tier = inflation_tier(spec)
    tube, cond, inflow, effects, t_end = inputs
    eff = effects & tier.supported_effects
    compile_s = 0.0
    if repeats:
        # compile / cache-load on a short run, then time whole runs (repeats x the full run, not 1 + repeats)
        t0 = time.perf_counter()
        tier.simulate(tube, cond, inflow, effects=eff, t_end_s=min(t_end, WARMUP_S))
        compile_s = time.perf_counter() - t0
    walls = []
    res = None
    for _ in range(max(repeats, 1)):
        t0 = time.perf_counter()
        res = tier.simulate(tube, cond, inflow, effects=eff, t_end_s=t_end)
        walls.append(time.perf_counter() - t0)
    wall = statistics.median(walls)
    return RungResult(
        label=rung.label, family=rung.family, model=spec.model, h_name=rung.h_name, h=rung.h,
        compile_s=compile_s, wall_s=wall, walls_s=walls, deploy_time_s=res.deploy_time_s,
        tie_release_times_s=list(res.tie_release_times_s), peak_pressure_Pa=res.peak_pressure_Pa,
        sensor_positions_m=[list(map(float, p)) for p in res.sensor_positions_m],
        newton_iterations=res.newton_iterations, step_cuts=res.step_cuts, deployed=res.deployed,
        failure=res.failure, penetrated_faces=res.penetrated_faces, extension_m=res.extension_m,
        unfolded_time_s=res.unfolded_time_s)


def _errors(r: RungResult, ref: RungResult) -> dict[str, float | None]:
    def rel(a, b):
        return None if a is None or b is None or b == 0 else abs(a - b) / abs(b)

    e: dict[str, float | None] = {"deploy_time_s": rel(r.deploy_time_s, ref.deploy_time_s),
                                  "peak_pressure_Pa": rel(r.peak_pressure_Pa, ref.peak_pressure_Pa)}
    a, b = r.tie_release_times_s, ref.tie_release_times_s
    e["tie_release_times_s"] = (max(abs(x - y) for x, y in zip(a, b)) if a and len(a) == len(b) else None)
    pa, pb = np.asarray(r.sensor_positions_m), np.asarray(ref.sensor_positions_m)
    e["sensor_positions_m"] = (float(np.max(np.linalg.norm(pa - pb, axis=1)))
                               if pa.size and pa.shape == pb.shape else None)
    return e


def fit_order(h, err) -> float | None:
    """Least-squares slope of log(err) against log(h) (None with fewer than two usable points)."""
    # errors at round-off level say "exact", not a rate
    pts = [(math.log(a), math.log(b)) for a, b in zip(h, err) if a > 0 and b is not None and b > 1e-12]
    if len(pts) < 2:
        return None
    x, y = np.array(pts).T
    return float(np.polyfit(x, y, 1)[0])


def _orders(results: list[RungResult]) -> dict[str, dict[str, float | None]]:
    out = {}
    fams: dict[str, list[RungResult]] = {}
    for r in results:
        fams.setdefault(r.family, []).append(r)
    for fam, rs in fams.items():
        if len(rs) < 3:
            continue
        rs = sorted(rs, key=lambda r: r.h)
        finest, rest = rs[0], rs[1:]
        out[fam] = {q: fit_order([r.h for r in rest], [_errors(r, finest)[q] for r in rest])
                    for q in ("deploy_time_s", "tie_release_times_s")}
    return out


def _pareto(results: list[RungResult], q: str = "deploy_time_s") -> None:
    pts = [(r.wall_s, r.errors.get(q)) for r in results]
    for i, r in enumerate(results):
        wi, ei = pts[i]
        if ei is None:
            continue
        r.pareto = not any(wj <= wi and ej is not None and ej <= ei and (wj < wi or ej < ei)
                           for j, (wj, ej) in enumerate(pts) if j != i)


def run_study(scene, *, rungs: list[Rung] | None = None, repeats: int = 2, progress=None) -> StudyResult:
    """Run every rung on the scene; the last rung is the reference."""
    rungs = rungs or default_ladder()
    inputs = study_inputs(scene)
    results = []
    for i, rung in enumerate(rungs):
        results.append(_run_rung(rung, inputs, repeats))
        if progress is not None:
            progress(i + 1, len(rungs), rung.label)
    ref = results[-1]
    for r in results:
        r.errors = _errors(r, ref)
    _pareto(results)
    return StudyResult(scene=scene.name, reference=ref.label, rungs=results, orders=_orders(results))


def recommend(study: StudyResult, budget: dict[str, float]) -> RungResult | None:
    """The cheapest rung (median wall) whose error meets every ``budget[q]`` (same units as errors)."""
    ok = [r for r in study.rungs
          if all(r.errors.get(q) is not None and r.errors[q] <= tol for q, tol in budget.items())]
    return min(ok, key=lambda r: r.wall_s) if ok else None
