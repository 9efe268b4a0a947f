"""Implicit membrane/control-volume dynamics on small tubes: conservation, tie release,
effect gating, step control, hard cases (issue 3 "Done when")."""

import math
import os

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from seadeploy.effects import Effect as E
from seadeploy.ocean.seawater import Seawater
from seadeploy.payload.tube import FilmSpec
from seadeploy.physics.inflation.base import InflationConditions, InflowConstant
from seadeploy.physics.inflation.membrane.fluid import air_density_kgpm3
from seadeploy.physics.inflation.membrane.mesh import mesh_bladder
from seadeploy.physics.inflation.membrane.runner import RunSetup, run_inflation
from seadeploy.physics.inflation.membrane.spec import InflationMembraneSpec
from seadeploy.physics.inflation.membrane.volume import group_centroids, group_volumes
from seadeploy.record.memory import RecorderMemory

W = 0.0287  # seed tube flat width (REFERENCE §1)
Q = 3e-6  # 3 ml/s (REFERENCE §1)
ES = 0.007
UNDERWATER = frozenset({E.WRINKLING, E.DRAG, E.ADDED_MASS})


def _mesh(segments=(0.02, 0.02), fold=False, lens_m=2e-4):
    return mesh_bladder(W, segments, ES, fold=fold, lens_m=lens_m, layer_gap_m=1e-3)


def _volume(mesh, x):
    grp = np.zeros(len(mesh.triangles), np.int64)
    o = np.zeros((1, 3))
    group_centroids(x, mesh.triangles, grp, 1, o)
    v = np.zeros(1)
    group_volumes(x, mesh.triangles, grp, o, v)
    return v[0]


def _run(mesh=None, *, effects=UNDERWATER, t_end_s=1.0, cond=None, spec=None, inflow=Q, fluid="water",
         setup=None, film=None, recorder=None):
    mesh = mesh or _mesh()
    cond = cond or InflationConditions(on_seabed=False)
    spec = spec or InflationMembraneSpec(element_size_m=ES)
    setup = setup or RunSetup(added_mass_length_m=W / math.pi / 2)
    return run_inflation(mesh, film or FilmSpec(), cond, InflowConstant(inflow), effects=effects,
                         spec=spec, t_end_s=t_end_s, fluid=fluid, setup=setup, recorder=recorder)


def _conditions(depth_m):
    sw = Seawater()
    return InflationConditions(depth_m=depth_m, ambient_pressure_Pa=float(sw.absolute_pressure_Pa(depth_m)),
                               water_density_kgpm3=float(sw.density_kgpm3(depth_m)),
                               water_bulk_modulus_Pa=float(sw.bulk_modulus_Pa(depth_m)), on_seabed=False)


def test_fill_conserves_mass_and_releases_tie_when_chamber_full():
    """Pumped mass = rho q t exactly (1e-9); the tie releases when the pumped volume reaches
    chamber 1's static volume at the release pressure (independent static solve of the same
    chamber, flat ends and all) plus the release hold, within 5%."""
    from seadeploy.physics.inflation.membrane.builder import build_model
    from seadeploy.physics.inflation.membrane.statics import solve_static

    spec = InflationMembraneSpec(element_size_m=ES)
    mesh = _mesh()
    r = _run(mesh, t_end_s=1.0, spec=spec)
    assert r.failure is None
    rho = InflationConditions().water_density_kgpm3
    m0 = rho * _volume(mesh, mesh.x0_m)
    expected = m0 + rho * Q * r.simulated_s
    assert abs(r.fluid_mass_kg - expected) / expected < 1e-9
    assert r.mass_balance_rel_error < 1e-9
    one = _mesh(segments=(0.02,))
    st = solve_static(build_model(one, FilmSpec(), wrinkling=True,
                                  smoothing_strain=spec.tension_field_smoothing),
                      [RunSetup().tie_release_Pa])
    assert st.converged
    t_pred = (st.volumes_m3[0] - _volume(one, one.x0_m)) / Q + spec.tie_release_hold_s
    assert len(r.tie_release_times_s) == 1
    assert abs(r.tie_release_times_s[0] / t_pred - 1) < 0.05
    assert r.newton_iterations > 0 and r.step_cuts is not None


KERNELS = [
    ("seadeploy.physics.inflation.membrane.effects.drag", "drag_kernel", E.DRAG),
    ("seadeploy.physics.inflation.membrane.effects.drag", "current_kernel", E.CURRENT),
    ("seadeploy.physics.inflation.membrane.effects.barrier", "barrier_kernel", E.CONTACT),
    ("seadeploy.physics.inflation.membrane.effects.body", "added_mass_kernel", E.ADDED_MASS),
    ("seadeploy.physics.inflation.membrane.effects.fluid_terms", "hydrostatic_kernel", E.HYDROSTATIC),
    ("seadeploy.physics.inflation.membrane.effects.fluid_terms", "hydrostatic_hessian", E.HYDROSTATIC),
    ("seadeploy.physics.inflation.membrane.effects.fluid_terms", "leakage_kernel", E.LEAKAGE),
]


@pytest.mark.parametrize("module,name,effect", KERNELS)
def test_omitted_effect_kernel_is_never_called(monkeypatch, module, name, effect):
    """An effect left out of the scene never runs its kernel; named, it does (the test can fail)."""
    import importlib

    mod = importlib.import_module(module)

    def boom(*a, **k):
        raise RuntimeError(f"{name} called")

    monkeypatch.setattr(mod, name, boom)
    everything = frozenset(E) - {E.WRINKLING}
    omit = {effect} | ({E.CURRENT} if effect == E.DRAG else set())  # the current needs drag
    _run(effects=everything - omit, t_end_s=0.02)
    with pytest.raises(RuntimeError, match=name):
        _run(effects=everything | ({E.DRAG} if effect == E.CURRENT else set()), t_end_s=0.02)


def test_time_step_100x_too_large_is_cut_and_converges():
    """dt = 1 s (100x the default): the solver cuts, converges, and the chamber's volume is the
    fluid's (V = (m/rho) exp(-p/K), seed eq. 2.15) to 1e-9."""
    spec = InflationMembraneSpec(element_size_m=ES, dt_s=1.0, dt_max_s=1.0)
    mesh = _mesh()
    r = _run(mesh, spec=spec, t_end_s=0.5)
    assert r.failure is None and r.step_cuts >= 1
    c = InflationConditions()
    vf = r.fluid_mass_kg / c.water_density_kgpm3 * math.exp(-r.final_pressure_Pa / c.water_bulk_modulus_Pa)
    assert abs(r.final_volume_m3 / vf - 1) < 1e-9


def test_impossible_case_stops_with_burst_diagnostic():
    """Pumping on into a closed full chamber: the run stops with a burst diagnostic (hoop stress
    p R / h beyond the film's burst stress), finite numbers, never NaN."""
    mesh = _mesh(segments=(0.015,))
    r = _run(mesh, t_end_s=3.0,
             spec=InflationMembraneSpec(element_size_m=ES, stop_when_deployed=False))
    assert r.failure is not None and "burst" in r.failure
    assert not r.deployed
    assert math.isfinite(r.final_pressure_Pa) and math.isfinite(r.final_volume_m3)
    R = W / math.pi
    # the film must have reached its burst stress, i.e. p R / h ~ 150 MPa within a factor 2
    assert r.peak_pressure_Pa > 0.5 * FilmSpec().burst_stress_Pa * FilmSpec().thickness_m / R
    assert r.mass_balance_rel_error < 1e-9


def test_gas_chamber_follows_boyle_with_depth():
    """A sealed, slack air chamber at 0, 5 and 10 m: V p_abs = m R T (Boyle), so its volume
    scales as 1 / p_ambient (within 2%: the slack film's gauge pressure is ~0)."""
    mesh = _mesh(segments=(0.03,), lens_m=1e-3)
    v_lens = _volume(mesh, mesh.x0_m)
    c0 = _conditions(0.0)
    m_gas = 1.5 * v_lens * air_density_kgpm3(c0.ambient_pressure_Pa, c0.temperature_C)
    vols = []
    for depth in (0.0, 5.0, 10.0):
        c = _conditions(depth)
        r = _run(mesh, cond=c, inflow=0.0, fluid="air", t_end_s=0.5,
                 setup=RunSetup(added_mass_length_m=W / math.pi / 2, initial_fluid_mass_kg=(m_gas,)))
        assert r.failure is None
        boyle = m_gas / air_density_kgpm3(c.ambient_pressure_Pa, c.temperature_C)
        assert abs(r.final_volume_m3 / boyle - 1) < 0.02
        vols.append(r.final_volume_m3 * c.ambient_pressure_Pa)
    assert max(vols) / min(vols) - 1 < 0.02


@pytest.mark.parametrize("tie_flow", ["merge", "orifice"])
def test_depth_invariance_of_water_fill(tie_flow):
    """Water pumped from the sea at 0, 1000 and 4000 m: tie release and deployment times agree
    within 2% (seed Ch. 5: in-situ water, only gauge pressure loads the film), whether the
    released tie merges the chambers or passes the water through its opening."""
    times = []
    for depth in (0.0, 1000.0, 4000.0):
        # steps of at most 20 ms: at the default 50 ms the deploy time moves by up to 2 % with
        # the sequence of steps the controller happens to take (round-off in the linear solver
        # is enough to change it), as large as the effect tested
        r = _run(cond=_conditions(depth), t_end_s=4.0,
                 spec=InflationMembraneSpec(element_size_m=ES, tie_flow=tie_flow, dt_max_s=0.02))
        assert r.failure is None and r.deployed
        times.append((r.tie_release_times_s[0], r.deploy_time_s))
        assert r.mass_balance_rel_error < 1e-9
    t = np.array(times)
    assert np.all(t.max(axis=0) / t.min(axis=0) - 1 < 0.02)


HARD = {
    "bulk_2p2GPa_0p01mm_film": dict(spec=InflationMembraneSpec(element_size_m=ES, fluid_bulk_modulus_Pa=2.2e9)),
    "flat_fold": dict(mesh=dict(lens_m=1e-6)),
    "layers_in_contact": dict(mesh=dict(segments=(0.02, 0.02), fold=True),
                              effects=UNDERWATER | {E.CONTACT, E.GRAVITY, E.BUOYANCY}),
    "layers_in_contact_penalty": dict(mesh=dict(segments=(0.02, 0.02), fold=True),
                                      effects=UNDERWATER | {E.CONTACT, E.GRAVITY, E.BUOYANCY},
                                      spec=InflationMembraneSpec(element_size_m=ES, contact_model="penalty")),
    "ambient_4500m": dict(depth=4500.0),
    "incompressible": dict(spec=InflationMembraneSpec(element_size_m=ES, fluid_law="incompressible")),
}


@pytest.mark.parametrize("case", list(HARD))
def test_hard_cases_stay_stable(case):
    """Hard case runs without failure, finite, fluid mass conserved to 1e-9 relative, and the
    chamber volume equals the fluid law's volume of its mass (1e-9)."""
    kw = HARD[case]
    mesh = _mesh(**kw.get("mesh", {}))
    cond = _conditions(kw["depth"]) if "depth" in kw else None
    spec = kw.get("spec", InflationMembraneSpec(element_size_m=ES))
    r = _run(mesh, effects=kw.get("effects", UNDERWATER), cond=cond, spec=spec, t_end_s=0.3)
    assert r.failure is None
    assert np.all(np.isfinite(r.diagnostics["final_x_m"]))
    assert r.mass_balance_rel_error < 1e-9
    c = cond or InflationConditions(on_seabed=False)
    rho = c.water_density_kgpm3
    K = spec.fluid_bulk_modulus_Pa or c.water_bulk_modulus_Pa
    law_v = r.fluid_mass_kg / rho * (1.0 if spec.fluid_law == "incompressible"
                                     else math.exp(-r.final_pressure_Pa / K))
    # held ties: chamber volumes add up to the groups' volumes; pumped chamber + sealed ones
    assert r.final_volume_m3 == pytest.approx(law_v, rel=1e-9, abs=0.0)  # (approx's default abs 1e-12 m^3 is 3e-5 here)


_FREE = (E.WRINKLING, E.DRAG, E.ADDED_MASS, E.CONTACT, E.GRAVITY, E.BUOYANCY)


@settings(max_examples=int(os.environ.get("SEADEPLOY_FUZZ_EXAMPLES", "12")), deadline=None,
          derandomize=True)
@given(fold=st.booleans(), effects=st.sets(st.sampled_from(_FREE)),
       law=st.sampled_from([None, "linear", "incompressible", "ideal_gas_isothermal", "ideal_gas_adiabatic"]),
       bulk_Pa=st.one_of(st.none(), st.floats(1e6, 3e9)),
       integrator=st.sampled_from(["bdf2", "backward_euler"]), dt_s=st.floats(3e-4, 5e-2),
       contact_model=st.sampled_from(["barrier", "penalty"]),
       depth_m=st.sampled_from([0.0, 10.0, 1000.0, 4500.0, 6000.0]),
       thickness_m=st.floats(5e-6, 2e-4), E_Pa=st.floats(1e8, 1e10), inflow_m3ps=st.floats(1e-7, 1e-4),
       lens_m=st.sampled_from([1e-6, 2e-4, 1e-3]))
def test_random_scenes_stay_stable_or_stop_with_a_diagnostic(fold, effects, law, bulk_Pa, integrator, dt_s,
                                                             contact_model, depth_m, thickness_m, E_Pa,
                                                             inflow_m3ps, lens_m):
    """Any film, fluid, depth, flow, step and set of effects in wide ranges: the run ends with a
    finite state, the fluid mass conserved to 1e-9 and (liquids) each chamber's volume the fluid
    law's volume of its mass to within Newton's pressure tolerance; or it stops with a burst
    diagnostic whose stress exceeds the film's burst stress. Never an exception or a NaN."""
    import re

    if E.BUOYANCY in effects:
        effects = effects | {E.GRAVITY}
    gas = law is not None and "gas" in law
    spec = InflationMembraneSpec(element_size_m=ES, integrator=integrator, dt_s=dt_s, fluid_law=law,
                                 contact_model=contact_model,
                                 **({"fluid_bulk_modulus_Pa": bulk_Pa} if bulk_Pa and law in (None, "linear")
                                    else {}))
    cond = _conditions(depth_m) if depth_m else InflationConditions(on_seabed=False)
    film = FilmSpec(thickness_m=thickness_m, youngs_modulus_Pa=E_Pa)
    r = _run(_mesh(segments=(0.02, 0.02), fold=fold, lens_m=lens_m), effects=frozenset(effects), cond=cond,
             spec=spec, film=film, inflow=inflow_m3ps, fluid="air" if gas else "water", t_end_s=0.3)
    assert r.mass_balance_rel_error < 1e-9
    for v in (r.final_pressure_Pa, r.final_volume_m3, r.fluid_mass_kg):
        assert v is None or math.isfinite(v)
    if r.failure is not None:
        m = re.match(r"burst at t = \S+ s: film stress \(90th percentile of elements\) ([0-9.]+) MPa", r.failure)
        assert m, r.failure
        assert float(m.group(1)) * 1e6 > film.burst_stress_Pa
        return
    assert np.all(np.isfinite(r.diagnostics["final_x_m"]))
    if not gas:
        K = spec.fluid_bulk_modulus_Pa or cond.water_bulk_modulus_Pa
        incompressible = law == "incompressible"
        law_v = r.fluid_mass_kg / cond.water_density_kgpm3 * (
            1.0 if incompressible else math.exp(-r.final_pressure_Pa / K))
        tol = 1e-9 if incompressible else max(1e-9, 2.0 * spec.newton_pressure_tol_Pa / K)
        assert r.final_volume_m3 == pytest.approx(law_v, rel=tol, abs=0.0)  # approx's abs 1e-12 m^3 is 3e-5 here


def test_newton_converges_far_below_its_default_tolerance_on_the_folded_slack_film():
    """The folded, slack, wrinkling film in contact under water: Newton takes the first steps to
    1e-9 of the force scale and 1e-4 Pa, no cut (Newton near its solution is quadratic, so a
    tolerance is a cost, not a wall). A residual that jumps -- the relaxed law's stress at nearly
    isotropic strain in its smoothing band depending on the principal direction did -- stalls
    Newton at ~4e-5 here, whatever the iterations."""
    spec = InflationMembraneSpec(element_size_m=ES, newton_force_rtol=1e-9,
                                 newton_pressure_tol_Pa=1e-4, newton_max_iter=40, dt_min_s=2e-3,
                                 stop_when_deployed=False)
    r = _run(_mesh(segments=(0.02, 0.02), fold=True), spec=spec, t_end_s=0.05,
             effects=UNDERWATER | {E.CONTACT})
    assert r.failure is None and r.step_cuts == 0
    assert r.mass_balance_rel_error < 1e-9


def test_recorder_gets_mesh_frames_and_chamber_series():
    """The recorder receives membrane mesh frames and per-group pressure and volume series."""
    rec = RecorderMemory()
    _run(t_end_s=0.3, recorder=rec)
    meshes = rec.entries["world/inflation/membrane"]
    assert len(meshes) >= 3 and meshes[0][1] == "mesh"
    t, p = rec.scalars("plots/inflation/pressure_pa/group_0")
    assert len(t) >= 3 and np.all(np.diff(t) >= 0)
    _, v = rec.scalars("plots/inflation/volume_m3/group_0")
    assert v[-1] > v[0]


def test_explicit_tier_agrees_with_implicit_and_refuses_unstable_step():
    """Explicit central difference (dt below L_e/c and the fluid mode) reproduces the implicit
    chamber volume to 1e-4 (the volume is set by the pumped mass: V = m/rho e^{-p/K}); a step
    above the stability estimate is refused before running."""
    mesh = _mesh(segments=(0.015,))
    imp = _run(mesh, t_end_s=0.005, spec=InflationMembraneSpec(element_size_m=ES, stop_when_deployed=False))
    exp = _run(mesh, t_end_s=0.005, spec=InflationMembraneSpec(
        element_size_m=ES, stop_when_deployed=False, integrator="explicit", dt_s=5e-7))
    assert exp.failure is None
    assert abs(exp.final_volume_m3 / imp.final_volume_m3 - 1) < 1e-4
    assert exp.mass_balance_rel_error < 1e-9
    with pytest.raises(ValueError, match="stable estimate"):
        _run(mesh, t_end_s=0.005, spec=InflationMembraneSpec(element_size_m=ES, integrator="explicit",
                                                             dt_s=1e-4))


def test_explicit_ties_wait_out_the_pump_start_spike_and_release_with_the_implicit_tier():
    """Two air-filled chambers, pumped at 30 ml/s (air: a soft fluid mode, so the explicit tier
    runs unscaled at 25 us). At the pump's abrupt start the explicit pressure spikes past the
    5 kPa tie pressure within 0.1 ms -- it rings in the fluid-film mode, which the implicit steps
    damp -- so with no hold the explicit tie lets go on that spike. With the 5 ms hold (the rule
    both tiers share) it lets go once the first chamber is full, within 3 % of the implicit
    tier's release. A step above the gas mode's limit (~3e-5 s here; 1e-4 s bursts within 2 ms)
    is refused before running: the estimate takes the gas's modulus, its absolute pressure."""
    mesh = _mesh(segments=(0.015, 0.015))
    q = 3e-5

    def run(integrator, hold, dt=2.5e-5):
        extra = {"integrator": "explicit", "dt_s": dt} if integrator == "explicit" else {}
        return _run(mesh, t_end_s=0.1, inflow=q, fluid="air", spec=InflationMembraneSpec(
            element_size_m=ES, stop_when_deployed=False, tie_release_hold_s=hold, **extra))

    imp = run("implicit", 5e-3)
    held, spike = run("explicit", 5e-3), run("explicit", 0.0)
    assert imp.failure is None and held.failure is None and spike.failure is None
    assert len(imp.tie_release_times_s) == len(held.tie_release_times_s) == 1
    assert spike.tie_release_times_s[0] < 1e-3
    assert held.tie_release_times_s[0] == pytest.approx(imp.tie_release_times_s[0], rel=0.03)
    assert held.mass_balance_rel_error < 1e-9
    with pytest.raises(ValueError, match="stable estimate"):
        run("explicit", 5e-3, dt=1e-4)


def test_explicit_tier_records_the_chamber_series_of_the_states_it_integrates():
    """The explicit tier's history and recorder frames are the implicit runner's: per chamber,
    pressure and volume at the same state and time. Each sample obeys the fluid law with the
    mass pumped by its time, V = (m0 + rho Q t) / rho e^{-p/K} (seed eq. 2.15), and its volume is
    the chamber's own, from the recorded mesh."""
    mesh = _mesh(segments=(0.015,))
    rec = RecorderMemory()
    spec = InflationMembraneSpec(element_size_m=ES, stop_when_deployed=False, integrator="explicit",
                                 dt_s=5e-7, record_interval_s=1e-3)
    r = _run(mesh, t_end_s=0.005, spec=spec, recorder=rec)
    assert r.failure is None
    h = r.history
    assert h.pressure_Pa.shape == h.volume_m3.shape == (len(h.time_s), 1)
    assert len(h.time_s) == 6 and h.time_s[0] == 0.0 and h.time_s[-1] == pytest.approx(0.005)
    c = InflationConditions(on_seabed=False)
    rho, K = c.water_density_kgpm3, c.water_bulk_modulus_Pa
    m0 = _volume(mesh, mesh.x0_m) * rho
    law_v = (m0 + rho * Q * h.time_s) / rho * np.exp(-h.pressure_Pa[:, 0] / K)
    assert np.allclose(h.volume_m3[:, 0], law_v, rtol=1e-9)
    assert h.volume_m3[-1, 0] == pytest.approx(r.final_volume_m3, rel=1e-12)
    frames = rec.entries["world/inflation/membrane"]
    assert len(frames) == len(h.time_s)
    x_last = frames[-1][2][0]  # the last frame's vertices
    assert _volume(mesh, x_last) == pytest.approx(h.volume_m3[-1, 0], rel=1e-12)
    t, p = rec.scalars("plots/inflation/pressure_pa/group_0")
    assert np.allclose(t, h.time_s) and np.allclose(p, h.pressure_Pa[:, 0])
    ends = [np.mean(x_last[mesh.node_sets[k]], axis=0) for k in ("inlet_end", "far_end")]
    assert r.extension_m == pytest.approx(float(np.linalg.norm(ends[1] - ends[0])), rel=1e-12)


def test_energy_balance_when_pressurising_a_closed_chamber():
    """Pressure work int p dV (trapezoid) = strain + kinetic energy + drag dissipation: the
    residual (quadrature + BDF2 numerical dissipation) falls as the step is refined and is
    under 2% at dt_max = 10 ms (measured 0.8%; 2.2% at 50 ms)."""
    mesh = _mesh(segments=(0.015,))
    errs = {}
    for dt_max in (0.05, 0.01):
        spec = InflationMembraneSpec(element_size_m=ES, stop_when_deployed=False, dt_max_s=dt_max)
        r = _run(mesh, spec=spec, t_end_s=0.45)
        assert r.failure is None and r.peak_pressure_Pa > 1e5
        errs[dt_max] = r.energy_balance_rel_error
    assert errs[0.01] < 0.02
    assert errs[0.01] < errs[0.05]


def test_explicit_tier_closes_its_energy_balances():
    """Central difference conserves energy to O(omega dt)^2 with the kinetic energy in its own
    form (v(n-1/2) . M v(n+1/2) / 2): pressure work = strain + kinetic + drag on one chamber
    pressurised with the film mass scaled x100 (measured 1e-4 at 4 us, 4e-6 at 1 us; the unscaled
    film at 0.25 us 6e-4, at 0.5 us, 0.83 of the stable step, 5 %). The fluid's side, pump work =
    work on the membrane + stored compression, closes as the step resolves the fluid's own
    oscillation (the explicit pressure rings at ~1 MPa here): 2.5 % at 4 us, 0.11 % at 1 us."""
    mesh = _mesh(segments=(0.015,))
    fluid = {}
    for dt in (4e-6, 1e-6):
        r = _run(mesh, t_end_s=0.01, spec=InflationMembraneSpec(
            element_size_m=ES, stop_when_deployed=False, integrator="explicit", dt_s=dt,
            mass_scaling=100))
        assert r.failure is None and r.diagnostics["pressure_work_J"] > 0.0
        assert r.energy_balance_rel_error < 1e-3
        fluid[dt] = r.fluid_energy_balance_rel_error
    assert fluid[1e-6] < 0.005 and fluid[1e-6] < fluid[4e-6]


def test_energy_balance_through_a_tie_release():
    """Two chambers, the first filled until its tie lets go. At the release the film's stretch at the
    tie pressure goes at once: the film recoils in its in-plane waves (a fraction of a millisecond
    under the water's added mass), which the implicit step damps within it. That loss is booked
    apart (``tie_release_dissipation_J``); it is the elastic energy the film held at the release,
    since the merged chambers end slack, and with it the balance closes and falls with the step
    (measured 4.5 % at 20 ms, 0.05 % at 5 ms; 95 % without the term)."""
    mesh = _mesh(segments=(0.03, 0.03))
    errs = {}
    for dt_max in (0.02, 0.005):
        spec = InflationMembraneSpec(element_size_m=ES, stop_when_deployed=False, dt_max_s=dt_max)
        r = _run(mesh, spec=spec, t_end_s=2.0)
        assert r.failure is None and len(r.tie_release_times_s) == 1
        d = r.diagnostics
        held = d["strain_energy_at_releases_J"]
        assert held > 0.5 * d["pressure_work_J"]  # most of the work went into the stretch
        assert d["tie_release_dissipation_J"] == pytest.approx(held, rel=0.15)
        assert abs(d["strain_energy_J"]) < 1e-3 * held  # slack after the merge
        errs[dt_max] = r.energy_balance_rel_error
    assert errs[0.005] < 0.01 and errs[0.005] < errs[0.02]


def test_results_carry_per_effect_cost():
    """The run reports the wall time spent in each effect it named, and only in those."""
    r = _run(effects=UNDERWATER | {E.CONTACT}, t_end_s=0.05)
    assert set(r.effect_cost_s) == {str(e) for e in UNDERWATER | {E.CONTACT}} - {str(E.WRINKLING)}
    assert all(v >= 0.0 for v in r.effect_cost_s.values()) and r.effect_cost_s[str(E.CONTACT)] > 0.0
    assert sum(r.effect_cost_s.values()) < r.wall_s
