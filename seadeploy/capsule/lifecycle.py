"""The per-capsule state machine: carried -> falling -> landed -> anchoring -> inflating ->
deployed | failed (with a reason).

Each transition is an event on the mission timeline. With the
``pump_network`` anchoring model (default), one pump installs the suction
caisson and fills the tube (seed section 4.3): anchoring and inflating start
together when the pump starts; "anchored", "valve_open" and "tube_inflated"
are events; deployed = tube inflated, caisson installed and the structure at
working pressure. With the ``placeholder`` model anchoring is a labelled
fixed-duration state (no anchor result is reported) and inflation runs
against a pressure-switched pump; identical inputs are simulated once and
shared (the models are deterministic).
"""

from __future__ import annotations

import math
import time
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from enum import StrEnum

import numpy as np

from seadeploy.effects import Effect
from seadeploy.geometry import points_at_arclength
from seadeploy.physics.inflation.base import InflationConditions, InflationResult
from seadeploy.physics.inflation.inflow import InflowRegulated

__all__ = ["CapsuleState", "CapsuleEvent", "CapsuleOutcome", "run_capsule", "InflationCache",
           "inflation_conditions", "place_sensors", "inflation_job", "pump_job", "placeholder_job"]


class CapsuleState(StrEnum):
    CARRIED = "carried"
    FALLING = "falling"
    LANDED = "landed"
    ANCHORING = "anchoring"
    INFLATING = "inflating"
    DEPLOYED = "deployed"
    FAILED = "failed"


_NEXT = {
    CapsuleState.CARRIED: {CapsuleState.FALLING},
    CapsuleState.FALLING: {CapsuleState.LANDED, CapsuleState.FAILED},
    CapsuleState.LANDED: {CapsuleState.ANCHORING, CapsuleState.FAILED},
    CapsuleState.ANCHORING: {CapsuleState.INFLATING, CapsuleState.FAILED},
    CapsuleState.INFLATING: {CapsuleState.DEPLOYED, CapsuleState.FAILED},
}


@dataclass(frozen=True)
class CapsuleEvent:
    t_s: float
    capsule: int
    kind: str  # the state entered
    detail: str = ""


@dataclass
class CapsuleOutcome:
    id: int
    state: CapsuleState = CapsuleState.CARRIED
    failure: str | None = None
    events: list[CapsuleEvent] = field(default_factory=list)
    release_time_s: float | None = None
    release_position_m: list[float] | None = None
    target_position_m: list[float] | None = None
    landing_position_m: list[float] | None = None
    placement_error_m: float | None = None
    planned_error_m: float | None = None
    fall_time_s: float | None = None
    impact_speed_mps: float | None = None
    heading_deg: float = 0.0
    inflation: InflationResult | None = None
    anchor: object | None = None  # AnchorPumpResult when the pump network ran
    sensor_positions_m: list[list[float]] = field(default_factory=list)
    fall_track_m: np.ndarray | None = None
    fall_track_t_s: np.ndarray | None = None

    def enter(self, state: CapsuleState, t_s: float, detail: str = "") -> None:
        if state not in _NEXT.get(self.state, set()):
            raise RuntimeError(f"capsule {self.id}: no transition {self.state} -> {state}")
        self.state = state
        self.events.append(CapsuleEvent(float(t_s), self.id, state.value, detail))

    def note(self, t_s: float, kind: str, detail: str = "") -> None:
        """An event that is not a state change (anchored, valve open, tube inflated)."""
        self.events.append(CapsuleEvent(float(t_s), self.id, kind, detail))

    def fail(self, t_s: float, reason: str) -> None:
        self.failure = reason
        self.enter(CapsuleState.FAILED, t_s, reason)


def inflation_conditions(world, xy, depth_m: float) -> InflationConditions:
    w = world.water
    sa, ct = w._sa_ct(depth_m)
    cur = world.truth.velocity_at(np.array([depth_m]), depth_m)[0] if Effect.CURRENT in world.effects \
        else np.zeros(2)
    return InflationConditions(
        depth_m=float(depth_m), ambient_pressure_Pa=float(w.absolute_pressure_Pa(depth_m)),
        water_density_kgpm3=float(w.density_kgpm3(depth_m)), water_bulk_modulus_Pa=float(w.bulk_modulus_Pa(depth_m)),
        gravity_mps2=float(w.gravity_mps2(depth_m)), temperature_C=float(ct),
        current_mps=(float(cur[0]), float(cur[1]), 0.0), on_seabed=True)


class InflationCache:
    """Shares inflation results between capsules whose inputs are identical."""

    def __init__(self):
        self._store: dict = {}
        self._pending: dict = {}
        self.runs = 0
        self.lookups = 0
        self.rerun_here = 0  # pending runs whose worker process died, run again in this process
        self.lost_worker_error: str | None = None

    def put_pending(self, key, future, on_done) -> None:
        """A run of ``key`` going on elsewhere (a worker process): ``future.result()`` is
        ``(value, costs)``; the first :meth:`get` of ``key`` waits for it and calls
        ``on_done(costs)``."""
        self._pending[key] = (future, on_done)

    def get(self, key, compute, *, fresh: bool = False):
        """The result for ``key``; ``fresh`` runs ``compute`` even when it is stored (a recorded
        capsule writes its frames while it runs) and stores it for the capsules after it."""
        self.lookups += 1
        if not fresh and key not in self._store and key in self._pending:
            future, on_done = self._pending.pop(key)
            try:
                value, costs = future.result()
            except BrokenProcessPool as e:
                # The worker died (killed: out of memory, a signal), not the run: the run is a
                # deterministic function of its inputs, so it is done here instead, with the same
                # result. (An exception of the run itself is raised above, as it would be here.)
                self.rerun_here += 1
                self.lost_worker_error = self.lost_worker_error or f"{type(e).__name__}: {e}"
            else:
                on_done(costs)
                self.runs += 1
                self._store[key] = value
        if fresh or key not in self._store:
            self.runs += 1
            self._store[key] = compute()
        return self._store[key]


def run_capsule(world, plan, release: dict, *, cache: InflationCache, recorder=None,
                record_inflation: bool = False, heading_rng=None) -> CapsuleOutcome:
    """Take one capsule through its lifecycle. ``release`` is the carrier's true state at release."""
    scene = world.scene
    cap = plan.capsule
    out = CapsuleOutcome(id=plan.index, heading_deg=plan.heading_deg, planned_error_m=plan.planned_error_m,
                         target_position_m=[plan.target_xy_m[0], plan.target_xy_m[1],
                                            -float(world.bathymetry.depth_at(np.asarray(plan.target_xy_m)))])
    t_r = float(release["t_s"])
    xy_r = np.asarray(release["xy_true_m"], dtype=float)
    depth_r = float(release["depth_m"])
    out.release_time_s = t_r
    out.release_position_m = [float(xy_r[0]), float(xy_r[1]), -depth_r]
    out.enter(CapsuleState.FALLING, t_r, f"released at {depth_r:.0f} m depth")

    with world.timed("descent"):
        fall = _fall(world, cap, release)
    t_l = t_r + fall.fall_time_s
    out.fall_time_s = fall.fall_time_s
    out.impact_speed_mps = fall.impact_speed_mps
    out.fall_track_m = fall.track_xyz_m
    out.fall_track_t_s = fall.track_t_s + t_r
    land = fall.landing_xy_m
    out.landing_position_m = [float(land[0]), float(land[1]), -fall.landing_depth_m]
    out.placement_error_m = float(np.hypot(*(land - np.asarray(plan.target_xy_m))))
    out.enter(CapsuleState.LANDED, t_l, f"impact {fall.impact_speed_mps:.2f} m/s")

    slope = float(world.bathymetry.slope_deg_at(land))
    if slope > cap.max_landing_slope_deg:
        out.fail(t_l, f"seabed slope {slope:.1f} deg exceeds the capsule's {cap.max_landing_slope_deg:.1f} deg")
        return out

    anch = scene.fidelity.anchoring
    cond = inflation_conditions(world, land, fall.landing_depth_m)
    tier = world.inflation_for(plan.index)
    eff = frozenset(world.effects) & tier.supported_effects
    entity = f"world/capsules/c{plan.index:03d}/inflation"
    if anch.model == "placeholder":
        res, t_deployed = _inflate_placeholder(tier, out, cap, cond, eff, t_l, anch, cache, recorder,
                                               record_inflation, entity, world)
    else:
        res, t_deployed = _anchor_and_inflate(world, tier, out, cap, cond, eff, t_l, anch, cache, recorder,
                                              record_inflation, entity)
    if res is None:
        return out
    heading = plan.heading_deg + (float(heading_rng.normal(0.0, cap.heading_error_deg))
                                  if cap.heading_error_deg > 0 else 0.0)
    out.heading_deg = heading
    out.sensor_positions_m = place_sensors(cap, res.sensor_positions_m, out.landing_position_m, heading)
    out.enter(CapsuleState.DEPLOYED, t_deployed, f"deployed at {res.final_pressure_Pa / 1e3:.0f} kPa")
    return out


def _fall(world, cap, release: dict):
    return world.descent.fall(cap, np.asarray(release["xy_true_m"], dtype=float), float(release["depth_m"]),
                              water=world.water, bathymetry=world.bathymetry, current=world.truth,
                              effects=world.effects, initial_velocity_mps=release["ground_velocity_mps"])


def inflation_job(world, plan, release: dict):
    """``(key, spec, function, args)`` of the inflation run capsule ``plan`` will need after
    ``release`` (its cache key, its tier's spec, and a module-level function with picklable
    arguments whose ``function(spec, *args)`` returns ``(value, costs)``), or None when it will not
    run one (a landing slope refusal, a circuit that fails at landing). Lets a mission run its
    distinct landings in parallel."""
    cap = plan.capsule
    fall = _fall(world, cap, release)
    if float(world.bathymetry.slope_deg_at(fall.landing_xy_m)) > cap.max_landing_slope_deg:
        return None
    cond = inflation_conditions(world, fall.landing_xy_m, fall.landing_depth_m)
    tier = world.inflation_for(plan.index)
    eff = frozenset(world.effects) & tier.supported_effects
    anch = world.scene.fidelity.anchoring
    if anch.model == "placeholder":
        key, args = _placeholder_inputs(tier, cap, cond, eff)
        return key, tier.spec, placeholder_job, args
    if _refused_at_landing(world, cap, cond):
        return None
    key, args = _pump_inputs(world, tier, cap, cond, eff, anch)
    return key, tier.spec, pump_job, args


def _refused_at_landing(world, cap, cond) -> bool:
    """The pump circuit fails as the capsule lands (a caisson on rock, a pump that never starts):
    nothing will be pumped, so no inflation is run."""
    from seadeploy.physics.anchor.network import PumpNetwork

    return PumpNetwork(cap, world.scene.ocean.seabed.soil, cond).state.failure is not None


_TIERS: dict = {}


def _tier(tier_or_spec):
    """The tier itself, or (in a worker process) one built once per spec."""
    if hasattr(tier_or_spec, "simulate"):
        return tier_or_spec
    if tier_or_spec not in _TIERS:
        from seadeploy.physics.inflation.fidelity import inflation_tier

        _TIERS[tier_or_spec] = inflation_tier(tier_or_spec)
    return _TIERS[tier_or_spec]


def _placeholder_inputs(tier, cap, cond, eff):
    tube = cap.tube
    inflow = InflowRegulated(cap.pump.flow_m3ps, tube.working_pressure_Pa)
    t_end = 3.0 * sum(tube.chamber_volumes_m3()) / cap.pump.flow_m3ps + 30.0
    return (tier.spec, tube, cond, inflow, eff, t_end), (tube, cond, inflow, eff, t_end)


def placeholder_job(tier, tube, cond, inflow, eff, t_end, recorder=None, entity="", record_interval_s=None):
    """The tier against a pressure-switched pump. Returns (result, {model: wall s})."""
    t0 = time.perf_counter()
    res = _tier(tier).simulate(tube, cond, inflow, effects=eff, t_end_s=t_end, recorder=recorder,
                               entity=entity, record_interval_s=record_interval_s)
    return res, {"inflation": time.perf_counter() - t0}


def _pump_inputs(world, tier, cap, cond, eff, anch):
    soil = world.scene.ocean.seabed.soil
    # the structure's seam leak is the effect 'leakage': the circuit carries it unless the scene omits it
    # or the inflation tier models it itself (then the circuit must not count it twice)
    circuit_leaks = Effect.LEAKAGE in world.effects and Effect.LEAKAGE not in eff
    key = ("pump_network", cap, soil, cond, eff, anch, tier.spec, circuit_leaks)
    return key, (cap, soil, cond, eff, anch, circuit_leaks)


def pump_job(tier, cap, soil, cond, eff, anch, circuit_leaks, recorder=None, entity="",
             anchor_entity="", record_interval_s=None):
    """Seed section 4.3 for one landing: the pump network fills the tube (the tier's inflow until the
    working pressure), then runs on to install the caisson. Returns ((pump start s, inflation
    result, anchor result), {model: wall s}); the inflation result is None when the circuit fails
    at landing (a caisson on rock, a pump that never starts): nothing is pumped, and the tube is
    not simulated lying folded."""
    from seadeploy.physics.anchor.network import PumpNetwork, simulate_anchor

    tube = cap.tube
    net = PumpNetwork(cap, soil, cond, leakage_in_tier=not circuit_leaks)
    t_pump = net.start_time_s if math.isfinite(net.start_time_s) else 0.0
    if net.state.failure is not None:
        t0 = time.perf_counter()
        ares = simulate_anchor(cap, soil, cond, network=net, dt_s=anch.dt_s, hold_s=anch.hold_s,
                               recorder=recorder, entity=anchor_entity)
        return (t_pump, None, ares), {"anchoring": time.perf_counter() - t0}
    t_fill = t_pump + 1.5 * sum(tube.chamber_volumes_m3()) / cap.pump.flow_m3ps + 5.0
    t0 = time.perf_counter()
    res = _tier(tier).simulate(tube, cond, _UntilWorking(net, tube.working_pressure_Pa), effects=eff,
                               t_end_s=t_fill, recorder=recorder, entity=entity,
                               record_interval_s=record_interval_s)
    t1 = time.perf_counter()
    ares = simulate_anchor(cap, soil, cond, network=net, initial_pressure_Pa=res.final_pressure_Pa,
                           dt_s=anch.dt_s, hold_s=anch.hold_s, recorder=recorder, entity=anchor_entity)
    return (t_pump, res, ares), {"inflation": t1 - t0, "anchoring": time.perf_counter() - t1}


def _add_costs(world, costs: dict) -> None:
    for k, v in costs.items():
        world.costs_s[k] = world.costs_s.get(k, 0.0) + v


def place_sensors(cap, set_positions_m, base_m, heading_deg: float) -> list[list[float]]:
    """World positions of the capsule's sensors. ``set_positions_m`` are the tier's rigid sets in the
    tube frame (origin at the inlet end, x along the tube, y to its left, z up); the tube is laid
    from ``base_m`` along ``heading_deg`` (clockwise from north). A sensor ``along_tube_m`` from the
    inlet sits between the sets by their rest arc length (inlet, ties, far end: a bent tube's
    sensors stay on its film), or by arc length along the sets when they are not those."""
    h = math.radians(heading_deg)
    ex = np.array([math.sin(h), math.cos(h), 0.0])
    ey = np.array([-math.cos(h), math.sin(h), 0.0])
    ez = np.array([0.0, 0.0, 1.0])
    base = np.asarray(base_m, dtype=float)
    nodes = np.asarray(set_positions_m, dtype=float).reshape(-1, 3)
    s_rest = np.cumsum((0.0,) + tuple(cap.tube.segments_m()))
    out = []
    for sens in cap.sensors:
        if len(nodes) == len(s_rest):
            p = np.array([np.interp(sens.along_tube_m, s_rest, nodes[:, k]) for k in range(3)])
        elif len(nodes) >= 2:
            p = points_at_arclength(nodes, sens.along_tube_m)[0]
        else:
            p = np.zeros(3)
        out.append([float(v) for v in base + p[0] * ex + p[1] * ey + p[2] * ez])
    return out


def _inflate_placeholder(tier, out, cap, cond, eff, t_l, anch, cache, recorder, record_inflation, entity,
                         world):
    """Anchoring as a labelled fixed-duration state, then the tier against a pressure-switched pump."""
    out.enter(CapsuleState.ANCHORING, t_l, "placeholder: anchoring not modelled, fixed duration")
    t_a = t_l + anch.duration_s
    out.enter(CapsuleState.INFLATING, t_a, f"pump {cap.pump.flow_m3ps * 1e6:.1f} ml/s")
    key, args = _placeholder_inputs(tier, cap, cond, eff)

    def compute():
        res, costs = placeholder_job(tier, *args, recorder=recorder if record_inflation else None,
                                     entity=entity, record_interval_s=world.scene.recording.inflation_cadence_s)
        _add_costs(world, costs)
        return res

    res = cache.get(key, compute, fresh=record_inflation)
    out.inflation = res
    if not res.deployed:
        out.fail(t_a + (res.simulated_s or 0.0), f"inflation: {res.failure or 'did not deploy'}")
        return None, None
    return res, t_a + res.deploy_time_s


class _UntilWorking:
    """The pump network as the tier's inflow until the tube reaches its working pressure; from then
    on the network (holding that pressure) is continued by :func:`simulate_anchor` alone."""

    def __init__(self, net, working_Pa: float):
        self.net, self.working_Pa = net, working_Pa

    def flow_m3ps(self, t_s: float, gauge_pressure_Pa: float) -> float:
        if gauge_pressure_Pa >= self.working_Pa * (1 - 1e-9):
            return 0.0
        return self.net.flow_m3ps(t_s, gauge_pressure_Pa)


def _anchor_and_inflate(world, tier, out, cap, cond, eff, t_l, anch, cache, recorder, record_inflation, entity):
    """Seed section 4.3: one pump installs the suction caisson and inflates the tube.

    From landing the pump network is the inflation tier's inflow (caisson water first, the sea
    intake once the valve opens) until the tube is inflated; the same network then runs on to
    finish installing the caisson and hold the working pressure. Times are from landing.
    """
    soil = world.scene.ocean.seabed.soil
    key, args = _pump_inputs(world, tier, cap, cond, eff, anch)

    def compute():
        value, costs = pump_job(tier, *args, recorder=recorder if record_inflation else None, entity=entity,
                                anchor_entity=f"capsules/c{out.id:03d}/anchor",
                                record_interval_s=world.scene.recording.inflation_cadence_s)
        _add_costs(world, costs)
        return value

    if _refused_at_landing(world, cap, cond):  # no inflation to share: the circuit alone
        t_pump, res, ares = compute()
    else:
        t_pump, res, ares = cache.get(key, compute, fresh=record_inflation)
    out.anchor = ares
    t_fail = ares.failure_time_s if ares.failure_time_s is not None else ares.simulated_s
    if res is None:  # the circuit failed at landing: the pump never fills the tube
        out.fail(t_l + t_fail, f"{ares.failure}: {ares.failure_detail}".strip())
        return None, None
    out.enter(CapsuleState.ANCHORING, t_l + t_pump, f"pump on; caisson into {soil.kind}")
    out.enter(CapsuleState.INFLATING, t_l + t_pump, "caisson outflow fills the tube")
    out.inflation = res
    a, pmp = ares.anchor, ares.pump
    if a.get("install_time_s") is not None:
        out.note(t_l + a["install_time_s"], "anchored", f"penetration {a['penetration_m']:.3f} m")
    if pmp.get("valve_switch_time_s") is not None:
        out.note(t_l + pmp["valve_switch_time_s"], "valve_open", "sea intake opens")
    if ares.failure is not None:  # the circuit's reason comes first: it is why the tube got no water
        out.fail(t_l + t_fail, f"{ares.failure}: {ares.failure_detail}".strip())
        return None, None
    if res.failure is not None or not res.deployed:
        out.fail(t_l + (res.simulated_s or 0.0), f"inflation: {res.failure or 'did not deploy'}")
        return None, None
    out.note(t_l + res.deploy_time_s, "tube_inflated", f"{len(res.tie_release_times_s)} fold ties released")
    t_dep = max(res.deploy_time_s, a.get("install_time_s") or 0.0, ares.deploy_time_s or 0.0)
    return res, t_l + t_dep
