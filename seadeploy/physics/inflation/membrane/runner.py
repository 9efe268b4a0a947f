"""Driver of a membrane inflation run: effects from names, adaptive implicit stepping,
fold-tie release, deployment and failure detection, recording, the result.

:func:`run_inflation` works on any :class:`MembraneMesh` (the tier calls it with
the Z-folded bladder; tests and studies with pillows and tubes).
"""

from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass

import numpy as np

from seadeploy.effects import Effect
from seadeploy.payload.tube import FilmSpec
from seadeploy.physics.inflation.base import ChamberHistory, InflationConditions, InflationResult
from seadeploy.physics.inflation.membrane.builder import build_model
from seadeploy.physics.inflation.membrane.effects import (
    EffectAddedMass,
    EffectBarrierContact,
    EffectBuoyancy,
    EffectContact,
    EffectCurrent,
    EffectDrag,
    EffectGravity,
    EffectHydrostatic,
    EffectLeakage,
    EffectSet,
)
from seadeploy.physics.inflation.membrane.fluid import FluidLaw, air_density_kgpm3
from seadeploy.physics.inflation.membrane.hold import SustainedCondition, deploy_state
from seadeploy.physics.inflation.membrane.integrators import (
    ImplicitIntegrator,
    MembraneState,
    StepControl,
)
from seadeploy.physics.inflation.membrane.linsolve import blas_pinned
from seadeploy.physics.inflation.membrane.mesh import MembraneMesh
from seadeploy.physics.inflation.membrane.penetration import penetrated_faces
from seadeploy.physics.inflation.membrane.recording import record_frame
from seadeploy.physics.inflation.membrane.spec import InflationMembraneSpec
from seadeploy.physics.inflation.membrane.volume import chamber_volumes

__all__ = ["run_inflation", "build_effects", "make_fluid", "SUPPORTED_EFFECTS", "RunSetup"]

_TRACE = bool(os.environ.get("SEADEPLOY_MEMBRANE_TRACE"))

SUPPORTED_EFFECTS = frozenset(Effect)


@dataclass(frozen=True)
class RunSetup:
    """What a run needs beyond the mesh: tie release, deployment target, inlet, and the
    seabed plane's distance below the initial lowest point (the tier uses the tube radius:
    the inlet end sits at the inflated tube's mid-height)."""

    tie_release_Pa: float = 5.0e3
    deploy_pressure_Pa: float | None = None
    deploy_volume_m3: float | None = None
    inlet_chamber: int = 0
    added_mass_length_m: float = 5.0e-3
    initial_fluid_mass_kg: tuple | None = None
    seabed_depth_below_m: float = 0.0
    # rigid parts carried by node sets: (set name, mass kg, displaced volume m^3), each spread
    # evenly over its set's nodes (inertia, weight and buoyancy; connectors, hydrophones, ends)
    parts: tuple = ()


def part_arrays(mesh, parts) -> tuple[np.ndarray, np.ndarray]:
    """Per-node mass (kg) and displaced volume (m^3) of the rigid parts on the mesh's node sets."""
    m = np.zeros(mesh.n_nodes)
    v = np.zeros(mesh.n_nodes)
    for name, mass_kg, vol_m3 in parts:
        if name not in mesh.node_sets:
            raise ValueError(f"a part sits on node set '{name}', which the mesh does not have "
                             f"(it has: {', '.join(mesh.node_sets) or 'none'})")
        nodes = mesh.node_sets[name]
        np.add.at(m, nodes, mass_kg / len(nodes))
        np.add.at(v, nodes, vol_m3 / len(nodes))
    return m, v


def make_fluid(fluid: str, spec: InflationMembraneSpec, cond: InflationConditions) -> FluidLaw:
    """Fluid law of the chambers at the in-situ conditions."""
    if fluid == "water":
        law = spec.fluid_law or "linear"
        rho = cond.water_density_kgpm3
    else:
        law = spec.fluid_law or "ideal_gas_isothermal"
        rho = air_density_kgpm3(cond.ambient_pressure_Pa, cond.temperature_C)
    return FluidLaw(law, rho, spec.fluid_bulk_modulus_Pa or cond.water_bulk_modulus_Pa,
                    cond.ambient_pressure_Pa, spec.gas_gamma)


def build_effects(names: frozenset, model, cond: InflationConditions, spec: InflationMembraneSpec,
                  fluid: FluidLaw, setup: RunSetup) -> EffectSet:
    """One object per named effect (the current before the drag it feeds)."""
    unknown = set(names) - SUPPORTED_EFFECTS
    if unknown:
        raise ValueError(f"membrane tier does not support {sorted(map(str, unknown))}")
    mesh = model.mesh
    rho_w = cond.water_density_kgpm3
    g0 = cond.gravity_mps2
    out = []
    if Effect.CURRENT in names:
        out.append(EffectCurrent(cond.current_mps))
    if Effect.DRAG in names:
        out.append(EffectDrag(model.node_area_m2, rho_w, spec.drag_coefficient))
    part_m, part_v = part_arrays(mesh, setup.parts)
    if Effect.GRAVITY in names:
        out.append(EffectGravity(model.film_mass_kg + part_m, g0))
    if Effect.BUOYANCY in names:
        out.append(EffectBuoyancy(model.film_volume_m3 + part_v, rho_w, g0))
    if Effect.ADDED_MASS in names:
        out.append(EffectAddedMass(model.node_area_m2, rho_w, setup.added_mass_length_m,
                                   spec.added_mass_coefficient))
    if Effect.CONTACT in names:
        film_K = model.E_Pa / (3.0 * (1.0 - 2.0 * min(model.nu, 0.49)))
        diag = math.sqrt(2.0) * mesh.element_size_m
        k = spec.contact_stiffness_factor * film_K * float(np.mean(model.area)) / diag  # seed eq. 2.17
        z_bed = (float(np.min(mesh.x0_m[:, 2])) - setup.seabed_depth_below_m
                 - 0.5 * spec.contact_thickness_m) if cond.on_seabed else None
        # the barrier needs Newton steps it can cut short (CCD); the explicit tier, whose step is
        # fixed, keeps the penalty
        if spec.contact_model == "barrier" and spec.integrator != "explicit":
            kappa = (spec.contact_barrier_pressure_Pa * float(np.mean(model.node_area_m2))
                     / spec.contact_thickness_m)
            # every part of the film contacts every other (a chamber's own sheets included); pairs
            # closer than 1.5 elements in the flat rest state (one patch, or the two sheets over
            # one rest point) only where they start apart (see the effect)
            out.append(EffectBarrierContact(mesh.triangles, mesh.rest_m, kappa_N_per_m=kappa,
                                            dhat_m=spec.contact_thickness_m,
                                            exclude_m=1.5 * mesh.element_size_m, seabed_z_m=z_bed,
                                            seabed_stiffness_N_per_m=k, x_init_m=mesh.x0_m,
                                            guard_thin=spec.contact_guard_sheets))
        else:
            ref = mesh.contact_ref_m if mesh.contact_ref_m is not None else mesh.rest_m
            out.append(EffectContact(mesh.triangles, ref, stiffness_N_per_m=k,
                                     thickness_m=spec.contact_thickness_m,
                                     exclude_m=1.5 * mesh.element_size_m, seabed_z_m=z_bed,
                                     node_layer=mesh.node_layer, tri_layer=mesh.tri_layer))
    if Effect.HYDROSTATIC in names:
        out.append(EffectHydrostatic(fluid.rho_kgpm3 - rho_w, g0))
    if Effect.LEAKAGE in names:
        out.append(EffectLeakage(fluid.rho_kgpm3, spec.leakage_coefficient_m3psPa))
    return EffectSet(out)


def run_inflation(mesh: MembraneMesh, film: FilmSpec, cond: InflationConditions, inflow, *,
                  effects: frozenset, spec: InflationMembraneSpec, t_end_s: float, fluid: str = "water",
                  setup: RunSetup = RunSetup(), recorder=None, entity: str = "world/inflation",
                  model=None) -> InflationResult:
    """Simulate inflation of ``mesh`` from its initial state, pumping ``inflow`` into
    ``setup.inlet_chamber``. Returns an :class:`InflationResult` (model ``membrane``)."""
    with blas_pinned(1):
        return _run(mesh, film, cond, inflow, effects=effects, spec=spec, t_end_s=t_end_s,
                    fluid=fluid, setup=setup, recorder=recorder, entity=entity, model=model)


def _run(mesh, film, cond, inflow, *, effects, spec, t_end_s, fluid, setup, recorder, entity,
         model):
    wall0 = time.perf_counter()
    effects = frozenset(effects)
    model = model or build_model(mesh, film, wrinkling=Effect.WRINKLING in effects,
                                 smoothing_strain=spec.tension_field_smoothing)
    fl = make_fluid(fluid, spec, cond)
    eff = build_effects(effects, model, cond, spec, fl, setup)
    node_mass = model.film_mass_kg + part_arrays(mesh, setup.parts)[0]
    eff.setup_mass(node_mass)
    if spec.integrator == "explicit":
        from seadeploy.physics.inflation.membrane.explicit import run_explicit

        return run_explicit(model, eff, fl, cond, inflow, spec=spec, t_end_s=t_end_s, setup=setup,
                            node_mass=node_mass, recorder=recorder, entity=entity, wall0=wall0)
    ctl = StepControl(scheme=spec.integrator, newton_max_iter=spec.newton_max_iter,
                      force_rtol=spec.newton_force_rtol, pressure_tol_Pa=spec.newton_pressure_tol_Pa,
                      linear_solver=spec.linear_solver, merit_slack=spec.newton_merit_slack,
                      predictor_fraction=spec.predictor_fraction)
    integ = ImplicitIntegrator(model, eff, fl, ctl, node_mass_kg=node_mass, tie_flow=spec.tie_flow,
                               orifice_cd=spec.tie_orifice_discharge_coefficient,
                               orifice_dp0_Pa=spec.tie_orifice_laminar_Pa)
    held = tuple(True for _ in mesh.ties)
    topo = integ.set_topology(held)
    x0 = mesh.x0_m.astype(float).copy()
    v0_ch = _chamber_volumes(integ, x0)
    if setup.initial_fluid_mass_kg is not None:
        m0 = np.asarray(setup.initial_fluid_mass_kg, float)
    else:
        m0 = v0_ch * fl.rho_kgpm3  # chambers hold their initial volume at ambient pressure
    mass_g = np.zeros(topo.n_groups)
    np.add.at(mass_g, topo.chamber_group, m0)
    p_g = np.array([fl.pressure(mass_g[k], v) for k, v in enumerate(integ.volumes(x0))])
    integ.vented = mass_g <= 0.0
    vented_kg = 0.0
    st = MembraneState(0.0, x0, np.zeros_like(x0), mass_g, p_g, held)
    leak_members = [e for e in eff if e.effect == Effect.LEAKAGE]

    def leak_flow(p, out, dout):
        for e in leak_members:
            eff._timed(e, e.flow_kgps, p, out, dout)

    deploy_p = setup.deploy_pressure_Pa or spec.deploy_pressure_Pa or setup.tie_release_Pa
    m_initial = float(np.sum(mass_g))
    pumped = 0.0
    leaked = 0.0
    dt = spec.dt_s
    cuts = 0
    steps = 0
    tie_times: list[float] = []
    failure = None
    deployed = False
    deploy_t = None
    hist_t, hist_p, hist_v = [0.0], [p_g[topo.chamber_group].copy()], [v0_ch.copy()]
    e_strain0 = integ.strain_energy(x0)
    work_p = 0.0
    diss = 0.0
    ke = 0.0
    jump_ke = 0.0
    orifice_J = 0.0
    pump_J = 0.0
    leak_J = 0.0
    merge_J = 0.0  # stored fluid energy lost when a released tie joins two chambers at once
    stored0 = float(np.sum(fl.stored_energy_J(st.mass_kg, st.pressure_Pa)))
    pot0 = None
    pot = 0.0
    # a released tie lets the film's stretch at the tie pressure go at once: the film recoils in a
    # fraction of a millisecond (its in-plane waves, loaded by the added mass of the water),
    # which the implicit step (milliseconds) damps within that step, as the water would within a
    # few periods. That step's energy deficit is booked here, apart from the rest of the balance.
    release_J = 0.0
    strain_at_release_J = e_released = 0.0
    peak_p = float(np.max(p_g)) if p_g.size else 0.0
    next_rec = 0.0
    vol_prev = integ.volumes(x0)
    cooldown = False
    ties_hold = SustainedCondition(spec.tie_release_hold_s)  # per tie: its release load
    deploy_hold = SustainedCondition(spec.tie_release_hold_s)  # the whole tube's deploy state
    _record(recorder, entity, st, integ, mesh)
    next_rec += spec.record_interval_s
    length_m = mesh.length_m
    unfolded_t = None
    while st.t_s < t_end_s - 1e-12 and steps < spec.max_steps:
        h = min(dt, t_end_s - st.t_s)
        inlet_g = topo.chamber_group[setup.inlet_chamber]
        q = float(inflow.flow_m3ps(st.t_s + h, float(st.pressure_Pa[inlet_g])))
        m_in = np.zeros(topo.n_groups)
        m_in[inlet_g] = q * h * fl.rho_kgpm3
        scheme = spec.integrator if steps > 0 else "backward_euler"
        ok, new, en = integ.step(st, h, m_in, leak_flow, scheme)
        if _TRACE:
            print(f"t {st.t_s:9.5f} h {h:.2e} {'ok ' if ok else 'CUT'} it "
                  f"{integ.stats.extra.get('last_iters', 0):2d} p "
                  f"{np.round(new.pressure_Pa if ok else st.pressure_Pa, 1).tolist()} "
                  f"wall {time.perf_counter() - wall0:7.2f} {'' if ok else integ.stats.message}",
                  flush=True)
        if not ok:
            cuts += 1
            dt = h / spec.dt_cut_factor
            if dt < spec.dt_min_s:
                failure = (f"time step fell below dt_min_s = {spec.dt_min_s:g} s at t = {st.t_s:.6g} s: "
                           f"{integ.stats.message}")
                break
            continue
        steps += 1
        if cooldown:  # the first step from a merged state (after its cuts): st is as released
            ke_before, pot_before = ke, pot
        pumped += float(np.sum(m_in))
        leaked -= en.get("_leak_kg", 0.0) - 0.0
        vol_new = integ.volumes(new.x)
        d_work = float(np.sum(0.5 * (st.pressure_Pa + new.pressure_Pa) * (vol_new - vol_prev)))
        work_p += d_work
        diss += h * en.get("_power", 0.0)
        orifice_J += en.get("_orifice_J", 0.0)
        # the fluid's side: the pump brings its mass in at the inlet chamber's pressure (its
        # gauge work, a gas compressed first; trapezoidal over the step like the membrane's)
        p_in = 0.5 * float(st.pressure_Pa[inlet_g] + new.pressure_Pa[inlet_g])
        pump_J += float(fl.delivery_work_J(m_in[inlet_g], p_in))
        leak_J += en.get("_leak_J", 0.0)
        pot = sum(v for k, v in en.items() if not k.startswith("_"))
        if pot0 is None:
            pot0 = pot
        ke = 0.5 * float(np.sum(node_mass[:, None] * new.v**2))
        jump_ke += 0.5 * float(np.sum(node_mass[:, None] * (new.v - st.v) ** 2))
        if cooldown:
            release_J += d_work - ((integ.strain_energy(new.x) - e_released) + (ke - ke_before)
                                   + h * en.get("_power", 0.0) + (pot - pot_before))
        st = new
        vol_prev = vol_new
        peak_p = max(peak_p, float(np.max(st.pressure_Pa)))
        if integ.stats.newton_iterations and integ.stats.extra.get("last_iters", 0) <= spec.dt_grow_max_iterations:
            dt = min(h * 1.5, spec.dt_max_s)
        # burst check on the film bulk
        if en.get("_burst_stress", 0.0) > model.burst_stress_Pa:
            failure = (f"burst at t = {st.t_s:.4g} s: film stress (90th percentile of elements) "
                       f"{en['_burst_stress'] / 1e6:.1f} MPa "
                       f"exceeds burst_stress_Pa = {model.burst_stress_Pa / 1e6:.1f} MPa "
                       f"(gauge pressure {float(np.max(st.pressure_Pa)) / 1e3:.1f} kPa)")
            break
        if not np.all(np.isfinite(st.x)) or not np.all(np.isfinite(st.pressure_Pa)):
            failure = f"non-finite state at t = {st.t_s:.4g} s"
            break
        # fold ties
        released = False
        new_held = list(st.held)
        # a group just merged carries the upstream pressure until the opened chamber has
        # taken fluid: no further release (nor deployment) is judged in that same step
        routed = mesh.ties_routed(st.x, st.held, spec.tie_release_angle_deg)
        for k, (a, _b) in enumerate(mesh.tie_chambers):
            if new_held[k] and not cooldown:
                ga = topo.chamber_group[a]
                # upstream gauge (TubeSpec), or the upstream fold opened (angle routing); the
                # clip yields to a sustained load, not to a transient spike
                loaded = bool(st.pressure_Pa[ga] >= setup.tie_release_Pa or routed[k])
                if ties_hold.update(k, loaded, st.t_s, h):
                    new_held[k] = False
                    released = True
                    tie_times.append(st.t_s)
        if released:
            old_cg = topo.chamber_group.copy()
            old_mass = st.mass_kg.copy()
            # a vented (never-filled) chamber joins holding the ambient water it enclosed
            v_old = integ.volumes(st.x)
            e_released = integ.strain_energy(st.x)
            strain_at_release_J += e_released
            for g_old in np.flatnonzero(integ.vented):
                add = fl.rho_kgpm3 * max(float(v_old[g_old]), 0.0)
                old_mass[g_old] += add
                vented_kg += add
            topo = integ.set_topology(tuple(new_held))
            mass_g = np.zeros(topo.n_groups)
            for g_old in range(len(old_mass)):
                ch = int(np.flatnonzero(old_cg == g_old)[0])
                mass_g[topo.chamber_group[ch]] += old_mass[g_old]
            vol_prev = integ.volumes(st.x)
            p_g = np.array([fl.pressure(mass_g[k], v) for k, v in enumerate(vol_prev)])
            integ.vented = mass_g <= 0.0
            merge_J += float(np.sum(fl.stored_energy_J(old_mass, st.pressure_Pa))
                             - np.sum(fl.stored_energy_J(mass_g, p_g)))
            st = MembraneState(st.t_s, st.x, st.v, mass_g, p_g, tuple(new_held), st.x_prev, st.v_prev,
                               st.dt_prev)
        cooldown = released
        inlet_g = topo.chamber_group[setup.inlet_chamber]
        # deployed once the whole tube holds the pressure (sustained, as for the ties)
        if deploy_hold.update("deploy", not deployed and not released and deploy_state(
                st.held, st.pressure_Pa, vol_prev, deploy_p, setup.deploy_volume_m3), st.t_s, h):
            deployed = True
            deploy_t = st.t_s
        if length_m is not None and unfolded_t is None and mesh.extension_m(st.x) >= spec.unfolded_fraction * length_m:
            unfolded_t = st.t_s
        ch_v = _chamber_volumes(integ, st.x)
        hist_t.append(st.t_s)
        hist_p.append(st.pressure_Pa[topo.chamber_group].copy())
        hist_v.append(ch_v)
        if recorder is not None and st.t_s >= next_rec - 1e-12:
            _record(recorder, entity, st, integ, mesh)
            next_rec += spec.record_interval_s
        if deployed and spec.stop_when_deployed:
            break
    if failure is None and not deployed and mesh.ties and st.t_s >= t_end_s - 1e-12:
        failure = None  # ran to the end without deploying: not a failure, just not deployed
    if failure is not None:
        deployed = False  # a burst or a solver failure ends the deployment
    m_final = float(np.sum(st.mass_kg))
    mass_err = abs(m_final - (m_initial + pumped + vented_kg - leaked)) / max(m_final, 1e-300)
    e_strain = integ.strain_energy(st.x)
    lhs = work_p
    rhs = (e_strain - e_strain0) + ke + diss + (pot - (pot0 or 0.0)) + release_J
    energy_err = abs(lhs - rhs) / max(abs(lhs), abs(rhs), 1e-300)
    # the fluid's side: pump work = work on the membrane + jets + leak + merges + compression
    stored = float(np.sum(fl.stored_energy_J(st.mass_kg, st.pressure_Pa))) - stored0
    fluid_out = work_p + orifice_J + leak_J + merge_J + stored
    fluid_err = abs(pump_J - fluid_out) / max(abs(pump_J), abs(fluid_out), 1e-300)
    disp = np.linalg.norm(st.x - mesh.x0_m, axis=1)
    sensors = mesh.set_positions(st.x)
    hp = np.asarray(hist_p)
    result = InflationResult(
        model="membrane", deployed=deployed, failure=failure, deploy_time_s=deploy_t,
        tie_release_times_s=tie_times,
        final_pressure_Pa=float(st.pressure_Pa[topo.chamber_group[setup.inlet_chamber]]),
        final_volume_m3=float(np.sum(integ.volumes(st.x))), fluid_mass_kg=m_final,
        simulated_s=st.t_s, wall_s=time.perf_counter() - wall0,
        max_deflection_m=float(np.max(disp)), newton_iterations=integ.stats.newton_iterations,
        step_cuts=cuts, mass_balance_rel_error=mass_err, energy_balance_rel_error=energy_err,
        fluid_energy_balance_rel_error=fluid_err, tie_release_dissipation_J=release_J,
        peak_pressure_Pa=peak_p, sensor_positions_m=sensors,
        history=ChamberHistory(np.asarray(hist_t), hp, np.asarray(hist_v)),
        effect_cost_s=dict(eff.cost_s), penetrated_faces=penetrated_faces(st.x, mesh.triangles),
        extension_m=mesh.extension_m(st.x), unfolded_time_s=unfolded_t)
    analyses = getattr(integ.solver, "n_analyse", integ.solver.n_factor)
    result.diagnostics = {"steps": steps, "linear_solves": integ.stats.linear_solves,
                          "linear_solve_s": integ.solver.time_s,
                          "linear_analyses": analyses,
                          # fresh fill-reducing orderings (the block solver keeps one across
                          # patterns while the fill stays close; the others order every analysis)
                          "linear_orderings": getattr(integ.solver, "n_order", analyses),
                          "contact_patterns": integ.n_patterns,
                          "linear_fallbacks": getattr(integ.solver, "n_fallback", 0), "pumped_kg": pumped,
                          "leaked_kg": leaked, "initial_mass_kg": m_initial,
                          "vented_in_kg": vented_kg,
                          "pressure_work_J": work_p, "strain_energy_J": e_strain - e_strain0,
                          "kinetic_energy_J": ke, "dissipated_J": diss,
                          "potential_J": pot - (pot0 or 0.0), "velocity_jump_J": jump_ke,
                          "tie_release_dissipation_J": release_J,
                          "strain_energy_at_releases_J": strain_at_release_J,
                          "orifice_dissipation_J": orifice_J, "pump_work_J": pump_J,
                          "leak_work_J": leak_J, "merge_dissipation_J": merge_J,
                          "fluid_stored_energy_J": stored,
                          "n_elements": len(mesh.triangles),
                          "final_x_m": st.x}
    for e in eff:
        if isinstance(e, EffectBarrierContact):  # closest approach of any two parts of the film
            result.diagnostics["contact_min_gap_m"] = e.min_distance_m
            result.diagnostics["contact_ccd_limited_steps"] = e.n_ccd_limited
    if recorder is not None:
        _record(recorder, entity, st, integ, mesh)
    return result


def _chamber_volumes(integ: ImplicitIntegrator, x: np.ndarray) -> np.ndarray:
    """Volume of each chamber: its control volume's where each chamber is one (tie flow
    ``orifice``: exact, released ties capped), else its own triangles' about their centroid
    (exact while its ties hold; an approximation of the share of a merged group after release)."""
    topo = integ.topo
    if integ.tie_flow == "orifice" and topo.n_groups == len(topo.chamber_group):
        return integ.volumes(x)[topo.chamber_group]
    return chamber_volumes(integ.model.mesh, x)


def _record(recorder, entity, st, integ, mesh):
    if recorder is not None:
        record_frame(recorder, entity, st.t_s, st.x, mesh.triangles, st.pressure_Pa,
                     integ.volumes(st.x))
