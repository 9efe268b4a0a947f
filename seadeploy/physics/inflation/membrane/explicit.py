"""Explicit central-difference tier (comparison for the implicit default).

``v(n+1/2) = v(n-1/2) + dt M^-1 f(x(n), v(n-1/2))``, ``x(n+1) = x(n) + dt v(n+1/2)``,
with each chamber's pressure taken explicitly from its fluid law at the current
volume (``p = K ln(V'/V)``, seed eq. 2.15, or the gas laws). The film mass may
be scaled (``mass_scaling``) to lift the stable step ``dt <= L_e / c``,
``c = sqrt(E / (rho (1 - nu^2)))`` (REFERENCE §3); the fluid's own stiffness
``K |dV/dx|^2 / V`` is checked too. A step beyond the estimate is refused
before anything runs. Tied node pairs move as one; ties release, and the tube counts as
deployed, as in the implicit runner (:mod:`.hold`), and its history and recorder frames are
the implicit runner's. No Newton, no linear solves: cheap steps, many of them.
"""

from __future__ import annotations

import math
import time

import numpy as np

from seadeploy.physics.inflation.base import ChamberHistory, InflationResult
from seadeploy.physics.inflation.membrane.builder import build_topology
from seadeploy.physics.inflation.membrane.effects.base import EffectContext
from seadeploy.physics.inflation.membrane.energy import membrane_eval
from seadeploy.physics.inflation.membrane.hold import SustainedCondition, deploy_state
from seadeploy.physics.inflation.membrane.penetration import penetrated_faces
from seadeploy.physics.inflation.membrane.recording import record_frame
from seadeploy.physics.inflation.membrane.volume import (
    chamber_volumes,
    group_centroids,
    group_volume_grads,
    group_volumes,
)

__all__ = ["run_explicit", "stable_dt_s"]


def stable_dt_s(model, node_mass_kg: np.ndarray, fluid, volumes_m3: np.ndarray,
                grad_norm2: np.ndarray, pressure_Pa: float = 0.0) -> float:
    """Critical step: min of the membrane wave estimate and the fluid-stiffness mode, the fluid's
    modulus ``-V dp/dV`` taken at gauge ``pressure_Pa`` (a gas stiffens as it is compressed)."""
    rho_eff = float(np.min(node_mass_kg / np.maximum(model.film_volume_m3, 1e-300)))
    c = math.sqrt(model.E_Pa / (rho_eff * (1.0 - model.nu**2)))
    le = math.sqrt(2.0 * float(np.min(model.area)))
    dt = le / c
    if fluid.law != "incompressible" and len(volumes_m3):
        k_f = fluid.tangent_modulus_Pa(pressure_Pa) * grad_norm2 / np.maximum(volumes_m3, 1e-300)
        m_min = float(np.min(node_mass_kg))
        dt = min(dt, float(np.min(2.0 / np.sqrt(k_f / m_min))))
    return dt


def run_explicit(model, eff, fl, cond, inflow, *, spec, t_end_s, setup, node_mass, recorder,
                 entity, wall0):
    """Explicit inflation run; same result type as the implicit runner."""
    if fl.law == "incompressible":
        raise ValueError("the explicit tier needs a compressible fluid law (linear or gas): an "
                         "incompressible chamber has no explicit pressure")
    mesh = model.mesh
    tris = model.triangles
    n = mesh.n_nodes
    mass = node_mass * spec.mass_scaling
    held = tuple(True for _ in mesh.ties)
    topo = build_topology(model, held, bordered=False)
    x = mesh.x0_m.astype(float).copy()
    v = np.zeros_like(x)
    fixed = mesh.fixed
    g = np.zeros((n, 3))
    hv = np.zeros((1, 9, 9))
    s1 = np.zeros(len(tris))
    blocks = np.zeros((n, 3, 3))
    active = np.zeros(n, np.bool_)
    wu = np.zeros((n, 3))

    def vols(xx, tg, ng):
        o = np.zeros((ng, 3))
        group_centroids(xx, tris, tg, ng, o)
        vv = np.zeros(ng)
        group_volumes(xx, tris, tg, o, vv)
        return vv, o

    def pressures(m, vv):
        return np.array([fl.pressure(m[k], vv[k]) for k in range(len(vv))])

    vol, origin = vols(x, topo.tri_group, topo.n_groups)
    gtmp = np.zeros((n, 3))
    gn2 = np.zeros(topo.n_groups)
    for k in range(topo.n_groups):
        gtmp[:] = 0.0
        sc = np.zeros(topo.n_groups)
        sc[k] = 1.0
        group_volume_grads(x, tris, topo.tri_group, origin, sc, gtmp)
        gn2[k] = float(np.sum(gtmp**2))
    # a gas is taken as compressed to the tie pressure at least (its stiffness grows with it)
    dt_crit = stable_dt_s(model, mass, fl, vol, gn2, max(setup.tie_release_Pa or 0.0, 0.0))
    dt = spec.dt_s
    if dt > dt_crit:
        raise ValueError(f"explicit step dt_s = {dt:.3g} s exceeds the stable estimate {dt_crit:.3g} s; "
                         f"lower dt_s or raise mass_scaling (x{(dt / dt_crit) ** 2:.3g} would do)")
    if setup.initial_fluid_mass_kg is not None:  # per chamber, as in the implicit runner
        mass_g = np.zeros(topo.n_groups)
        np.add.at(mass_g, topo.chamber_group, np.asarray(setup.initial_fluid_mass_kg, float))
        if np.any(mass_g <= 0.0):
            raise ValueError("the explicit tier needs fluid in every chamber (initial_fluid_mass_kg "
                             "> 0): an empty chamber has no explicit pressure")
    else:
        mass_g = vol * fl.rho_kgpm3  # chambers hold their initial volume at ambient pressure
    m_initial = float(np.sum(mass_g))
    pumped = 0.0
    leaked = 0.0
    leak = [e for e in eff if e.effect.value == "leakage"]
    tie_times = []
    # ties and deployment judged as in the implicit runner: the clip yields to a sustained load
    # (the explicit pressure rings in the fluid's own mode, microseconds), not to a spike
    ties_hold = SustainedCondition(spec.tie_release_hold_s)
    deploy_hold = SustainedCondition(spec.tie_release_hold_s)
    t = 0.0
    steps = 0
    node_dof = topo.node_dof
    hist_t, hist_p, hist_v = [], [], []
    next_rec = 0.0
    length_m = mesh.length_m
    unfolded_t = None

    def frame(tt, xx, pp, vv):
        """History (per chamber) and recorder frame (per group) of the state at ``tt``."""
        hist_t.append(tt)
        hist_p.append(pp[topo.chamber_group].copy())
        hist_v.append(chamber_volumes(mesh, xx))
        record_frame(recorder, entity, tt, xx, tris, pp, vv)
    failure = None
    deployed = False
    deploy_t = None
    deploy_p = setup.deploy_pressure_Pa or spec.deploy_pressure_Pa or setup.tie_release_Pa
    m_dof = np.bincount(node_dof, weights=mass, minlength=node_dof.max() + 1)
    p = np.zeros(topo.n_groups)
    peak = 0.0
    # energy balance, the membrane's side: pressure work (trapezoid over each step, chamber by
    # chamber) = strain + kinetic (of the scaled masses) + drag dissipation + potential energy
    # (gravity, buoyancy, contact, hydrostatic). Central difference conserves energy to O(dt^2):
    # it resolves the recoil at a tie release (which the implicit steps damp within one step)
    work_p = diss = 0.0
    e_strain = e_strain0 = pot = pot0 = None
    p_prev = vol_prev = None
    # and the fluid's: pump work = work on the membrane + leak + merges + stored compression
    pump_J = leak_J = merge_J = 0.0
    stored = stored0 = None
    dm_in, p_in_prev = 0.0, 0.0  # the mass pumped over the last step, the inlet's pressure before
    while t < t_end_s - 1e-15 and steps < spec.max_steps:
        vol, origin = vols(x, topo.tri_group, topo.n_groups)
        p = pressures(mass_g, vol)
        if t >= next_rec - 1e-12:
            frame(t, x, p, vol)
            next_rec += spec.record_interval_s
        if length_m is not None and unfolded_t is None and (
                mesh.extension_m(x) >= spec.unfolded_fraction * length_m):
            unfolded_t = t
        if p_prev is not None:
            work_p += float(np.sum(0.5 * (p_prev + p) * (vol - vol_prev)))
        stored = float(np.sum(fl.stored_energy_J(mass_g, p)))
        if stored0 is None:
            stored0 = stored
        inlet = topo.chamber_group[setup.inlet_chamber]
        if dm_in:  # trapezoidal over the step, as the membrane's pressure work
            pump_J += float(fl.delivery_work_J(dm_in, 0.5 * (p_in_prev + float(p[inlet]))))
        g[:] = 0.0
        e_strain = membrane_eval(x, tris, model.Dminv, model.area, model.thick, model.law, model.E_Pa,
                                 model.nu, model.delta, model.D, 1, g, hv, s1)
        group_volume_grads(x, tris, topo.tri_group, origin, -p, g)
        wu[:] = 0.0
        ctx = EffectContext(x, v, 0.0, g, blocks, active, wu)
        eff.forces(ctx)
        pot = sum(ctx.energy.values())
        if e_strain0 is None:
            e_strain0, pot0 = e_strain, pot
        diss += dt * sum(ctx.power.values())
        f = -g
        fd = np.zeros((node_dof.max() + 1, 3))
        np.add.at(fd, node_dof, f)
        a = fd[node_dof] / m_dof[node_dof][:, None]
        v_half = v.copy()
        v += dt * a
        v[fixed] = 0.0
        # kinetic energy at x(n): v(n-1/2) . M v(n+1/2) / 2, the form central difference conserves
        # with the potential (|v(n+1/2)|^2 alone is off by O(omega dt)^2 in the stiff modes)
        ke = 0.5 * float(np.sum(mass[:, None] * v_half * v))
        x += dt * v
        t += dt
        steps += 1
        inlet = topo.chamber_group[setup.inlet_chamber]
        q = float(inflow.flow_m3ps(t, float(p[inlet])))
        mass_g[inlet] += q * dt * fl.rho_kgpm3
        pumped += q * dt * fl.rho_kgpm3
        dm_in, p_in_prev = q * dt * fl.rho_kgpm3, float(p[inlet])
        if leak:
            out = np.zeros(topo.n_groups)
            d = np.zeros(topo.n_groups)
            for e in leak:
                e.flow_kgps(p, out, d)
            mass_g += dt * out
            leaked -= dt * float(np.sum(out))
            leak_J -= float(np.sum(fl.delivery_work_J(dt * out, p)))
        peak = max(peak, float(np.max(p)))
        if float(np.max(s1)) > model.burst_stress_Pa:
            failure = f"burst at t = {t:.4g} s (explicit tier)"
            break
        if not np.all(np.isfinite(x)):
            failure = f"explicit integration diverged at t = {t:.4g} s (step above the stable limit?)"
            break
        new_held = list(topo.held)
        rel = False
        routed = mesh.ties_routed(x, topo.held, spec.tie_release_angle_deg)
        for k, (ca, _cb) in enumerate(mesh.tie_chambers):
            if new_held[k] and ties_hold.update(
                    k, bool(p[topo.chamber_group[ca]] >= setup.tie_release_Pa or routed[k]), t, dt):
                new_held[k] = False
                rel = True
                tie_times.append(t)
        p_prev, vol_prev = p, vol
        if rel:
            # this step's work on the chambers as they were; the merged ones start afresh at x
            old_cg = topo.chamber_group.copy()
            v_old, _ = vols(x, topo.tri_group, topo.n_groups)
            p_old = pressures(mass_g, v_old)
            work_p += float(np.sum(0.5 * (p + p_old) * (v_old - vol)))
            merge_J += float(np.sum(fl.stored_energy_J(mass_g, p_old)))
            topo = build_topology(model, tuple(new_held), bordered=False)
            node_dof = topo.node_dof
            m_dof = np.bincount(node_dof, weights=mass, minlength=node_dof.max() + 1)
            mg = np.zeros(topo.n_groups)
            for go in range(len(mass_g)):
                ch = int(np.flatnonzero(old_cg == go)[0])
                mg[topo.chamber_group[ch]] += mass_g[go]
            mass_g = mg
            v_new, _ = vols(x, topo.tri_group, topo.n_groups)
            p_new = pressures(mass_g, v_new)
            merge_J -= float(np.sum(fl.stored_energy_J(mass_g, p_new)))
            p_prev, vol_prev = p_new, v_new
        if deploy_hold.update("deploy", not deployed and not rel and deploy_state(
                topo.held, p, vol, deploy_p, setup.deploy_volume_m3), t, dt):
            deployed = True
            deploy_t = t
            if spec.stop_when_deployed:
                break
    if failure is not None:
        deployed = False
    vol, _ = vols(x, topo.tri_group, topo.n_groups)
    if np.all(np.isfinite(x)) and (not hist_t or hist_t[-1] < t):
        frame(t, x, pressures(mass_g, vol), vol)
    # the balance at the last state whose forces were evaluated (x(n), its kinetic energy above;
    # the drag of its last step left out with it)
    if steps:
        diss -= dt * sum(ctx.power.values())
        gained = (e_strain - e_strain0) + ke + diss + (pot - pot0)
        energy_err = abs(work_p - gained) / max(abs(work_p), abs(gained), 1e-300)
        fluid_out = work_p + leak_J + merge_J + (stored - stored0)
        fluid_err = abs(pump_J - fluid_out) / max(abs(pump_J), abs(fluid_out), 1e-300)
    else:
        energy_err, fluid_err, gained, ke = None, None, 0.0, 0.0
    m_final = float(np.sum(mass_g))
    res = InflationResult(
        model="membrane", deployed=deployed, failure=failure, deploy_time_s=deploy_t,
        tie_release_times_s=tie_times, final_pressure_Pa=float(p[topo.chamber_group[setup.inlet_chamber]]),
        final_volume_m3=float(np.sum(vol)), fluid_mass_kg=m_final, simulated_s=t,
        wall_s=time.perf_counter() - wall0,
        max_deflection_m=float(np.max(np.linalg.norm(x - mesh.x0_m, axis=1))), newton_iterations=0,
        step_cuts=0, mass_balance_rel_error=abs(m_final - (m_initial + pumped - leaked)) / max(m_final, 1e-300),
        energy_balance_rel_error=energy_err, fluid_energy_balance_rel_error=fluid_err,
        peak_pressure_Pa=peak,
        sensor_positions_m=mesh.set_positions(x),
        history=ChamberHistory(np.asarray(hist_t), np.asarray(hist_p), np.asarray(hist_v)),
        effect_cost_s=dict(eff.cost_s), penetrated_faces=penetrated_faces(x, mesh.triangles),
        extension_m=mesh.extension_m(x), unfolded_time_s=unfolded_t)
    res.diagnostics = {"steps": steps, "dt_s": dt, "dt_crit_s": dt_crit, "final_x_m": x,
                       "n_elements": len(tris), "pressure_work_J": work_p,
                       "strain_energy_J": (e_strain - e_strain0) if steps else 0.0,
                       "kinetic_energy_J": ke, "dissipated_J": diss,
                       "potential_J": (pot - pot0) if steps else 0.0,
                       "pump_work_J": pump_J, "leak_work_J": leak_J, "merge_dissipation_J": merge_J,
                       "fluid_stored_energy_J": (stored - stored0) if steps else 0.0}
    return res
