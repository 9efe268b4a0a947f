"""Fluid through a released fold tie (tie flow ``orifice``): the orifice law against its closed
form, the capped chamber volumes against the exact volume between the sheets, and a two-chamber
fill through the release that conserves mass, keeps the two pressures apart while fluid passes
and dissipates energy in the jet only."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from seadeploy.payload.tube import FilmSpec
from seadeploy.physics.inflation.membrane.builder import build_model, build_topology
from seadeploy.physics.inflation.membrane.fluid import orifice_flow
from seadeploy.physics.inflation.membrane.spec import InflationMembraneSpec
from seadeploy.physics.inflation.membrane.volume import group_centroids, group_volumes

from .test_dynamics import ES, _mesh, _run


def test_orifice_law_closed_form_and_derivative():
    """Beyond the laminar branch the flow is the sharp-edged orifice's C_d A sqrt(2 rho dp)
    (toward the lower pressure); its derivative matches central differences everywhere."""
    cd, area, rho = 0.61, 3.0e-5, 1025.0
    c = cd * area * math.sqrt(2 * rho)
    for dp in (50.0, 1e3, 5e3):
        q, _ = orifice_flow(np.array([dp, -dp]), c, 1.0)
        exact = rho * cd * area * math.sqrt(2 * dp / rho)  # rho x velocity x vena contracta
        assert abs(q[0] / exact - 1) < 1e-3 * (50.0 / dp) + 1e-12
        assert q[1] == -q[0]
    for dp in (-30.0, -1.0, -0.2, 0.0, 0.3, 2.0, 400.0):
        h = 1e-6 * max(1.0, abs(dp))
        qp, _ = orifice_flow(np.array([dp + h]), c, 1.0)
        qm, _ = orifice_flow(np.array([dp - h]), c, 1.0)
        _, dq = orifice_flow(np.array([dp]), c, 1.0)
        assert abs(dq[0] - (qp[0] - qm[0]) / (2 * h)) < 1e-6 * dq[0]
        assert dq[0] > 0.0


@settings(max_examples=20, deadline=None)
@given(h_top=st.floats(1e-4, 3e-3), h_bot=st.floats(1e-4, 3e-3), tilt=st.floats(-0.5, 0.5))
def test_capped_chambers_hold_exactly_the_volume_between_the_sheets(h_top, h_bot, tilt):
    """A two-chamber bladder with its tie released and its sheets lifted apart (interior nodes
    of the top sheet by h_top (1 + tilt y / W), of the bottom one by -h_bot): each chamber's
    volume, closed by the cap over the opened tie (planar here, at the tie's s), is the
    volume between its sheets -- sum over its triangles of area x mean vertex height (exact for
    piecewise-linear sheets) -- to 1e-12; the two add up to the merged group's volume."""
    mesh = _mesh(segments=(0.02, 0.03), fold=False, lens_m=0.0)
    model = build_model(mesh, FilmSpec())
    x = mesh.rest_m.copy()
    W = float(np.ptp(mesh.rest_m[:, 1]))
    seam = np.isin(np.arange(mesh.n_nodes), np.concatenate([mesh.node_sets["inlet_end"],
                                                            mesh.node_sets["far_end"]]))
    y = mesh.rest_m[:, 1]
    seam |= (y < 1e-12) | (y > W - 1e-12)
    # the bottom sheet's own nodes are those of no top-sheet triangle (the first half)
    is_bot = ~np.isin(np.arange(mesh.n_nodes), mesh.triangles[:len(mesh.triangles) // 2])
    tie_top, tie_bot = mesh.ties[0][:, 0], mesh.ties[0][:, 1]
    assert np.all(is_bot[tie_bot]) and not np.any(is_bot[tie_top])
    lift = np.where(is_bot, -h_bot, h_top * (1 + tilt * y / W))
    x[~seam, 2] = lift[~seam]
    tris = mesh.triangles
    z = x[tris, 2]
    a = 0.5 * np.abs(np.cross(x[tris[:, 1]] - x[tris[:, 0]], x[tris[:, 2]] - x[tris[:, 0]])[:, 2])
    between = a * np.abs(z).mean(axis=1)  # top sheet above z = 0, bottom below
    exact = np.array([between[mesh.chamber == k].sum() for k in range(2)])

    def vols(topo):
        o = np.zeros((topo.n_groups, 3))
        group_centroids(x, topo.vol_tris, topo.vol_group, topo.n_groups, o)
        v = np.zeros(topo.n_groups)
        group_volumes(x, topo.vol_tris, topo.vol_group, o, v)
        return v

    v_or = vols(build_topology(model, (False,), bordered=True, tie_flow="orifice"))
    v_mg = vols(build_topology(model, (False,), bordered=True, tie_flow="merge"))
    assert np.allclose(v_or, exact, rtol=1e-12, atol=0)
    assert abs(v_or.sum() / v_mg[0] - 1) < 1e-12


def test_two_chambers_fill_through_the_opened_tie():
    """Two chambers (2 + 2 cm), the first pumped at 3 ml/s past its tie release (at 5 kPa, no
    hold): the chambers stay two control volumes; on average over the 0.2 s after the release
    the upstream pressure is above the downstream one (fluid passes toward it, and the
    downstream chamber fills); fluid mass is conserved to 1e-9; the jets dissipate energy, more
    through a narrower opening (C_d 0.1: the same fluid passes at a larger pressure drop)."""
    mesh = _mesh(segments=(0.02, 0.02), fold=False)
    diss = {}
    for cd in (0.61, 0.1):
        spec = InflationMembraneSpec(element_size_m=ES, stop_when_deployed=False, tie_flow="orifice",
                                     tie_orifice_discharge_coefficient=cd, tie_release_hold_s=0.0)
        r = _run(mesh, t_end_s=1.2, spec=spec)
        assert r.failure is None, r.failure
        assert len(r.tie_release_times_s) == 1
        assert r.mass_balance_rel_error < 1e-9
        t, p, v = r.history.time_s, r.history.pressure_Pa, r.history.volume_m3
        assert p.shape[1] == 2 and v.shape[1] == 2
        t0 = r.tie_release_times_s[0]
        w = (t >= t0) & (t <= t0 + 0.2)
        assert np.trapezoid(p[w, 0] - p[w, 1], t[w]) > 0.0
        i0 = int(np.searchsorted(t, t0))
        assert v[-1, 1] > 10 * v[i0, 1] > 0.0
        diss[cd] = r.diagnostics["orifice_dissipation_J"]
        assert diss[cd] > 0.0
    assert diss[0.1] > diss[0.61]


@pytest.mark.parametrize("tie_flow", ["orifice", "merge"])
def test_fluid_energy_balance_closes_with_the_jet_and_the_leak(tie_flow):
    """Energy conservation on the fluid's side of a water fill through a released tie: the pump's
    work (gauge pressure x pumped volume) equals the work the chambers do on the membrane
    (sum p dV of the membrane's own volumes) plus what the jet through the opening dissipates
    (orifice law: flow x pressure drop / rho), what the leak carries away and the fluid's
    compression energy -- each term from its own quantities -- to 1e-5 of the pump's work. The
    jet (a narrow opening, C_d 0.02) and the leak (1e-11 m^3/(s Pa)) each hold far more than
    that, so the balance sees them."""
    from seadeploy.effects import Effect as E

    from .test_dynamics import UNDERWATER

    mesh = _mesh(segments=(0.02, 0.02), fold=False)
    spec = InflationMembraneSpec(element_size_m=ES, stop_when_deployed=False, tie_flow=tie_flow,
                                 tie_orifice_discharge_coefficient=0.02, tie_release_hold_s=0.0,
                                 leakage_coefficient_m3psPa=1e-11)
    r = _run(mesh, t_end_s=1.2, spec=spec, effects=UNDERWATER | {E.LEAKAGE})
    assert r.failure is None and len(r.tie_release_times_s) == 1
    d = r.diagnostics
    pump = d["pump_work_J"]
    out = (d["pressure_work_J"] + d["orifice_dissipation_J"] + d["leak_work_J"]
           + d["merge_dissipation_J"] + d["fluid_stored_energy_J"])
    assert pump > 0.0
    assert abs(pump - out) < 1e-5 * pump
    assert r.fluid_energy_balance_rel_error < 1e-5
    assert d["leak_work_J"] > 1e-2 * pump
    if tie_flow == "orifice":
        assert d["orifice_dissipation_J"] > 1e-3 * pump
    else:
        assert d["orifice_dissipation_J"] == 0.0


def test_merge_keeps_one_group():
    """``tie_flow: merge`` (the default, and the explicit tier's way) joins the two chambers into
    one control volume at the release."""
    mesh = _mesh(segments=(0.02, 0.02), fold=False)
    spec = InflationMembraneSpec(element_size_m=ES, stop_when_deployed=False, tie_flow="merge")
    r = _run(mesh, t_end_s=1.6, spec=spec)
    assert r.failure is None and len(r.tie_release_times_s) == 1
    after = r.history.time_s > r.tie_release_times_s[0]
    p = r.history.pressure_Pa
    assert np.allclose(p[after, 0], p[after, 1])
    assert r.diagnostics["orifice_dissipation_J"] == 0.0
    assert r.mass_balance_rel_error < 1e-9


def test_orifice_needs_tie_loops():
    from seadeploy.physics.inflation.membrane.mesh import MembraneMesh

    mesh = _mesh(segments=(0.02, 0.02))
    bare = MembraneMesh(**{**mesh.__dict__, "tie_loops": ()})
    with pytest.raises(ValueError, match="tie loops"):
        build_topology(build_model(bare, FilmSpec()), (False,), bordered=True, tie_flow="orifice")


@pytest.mark.parametrize("law", ["linear", "incompressible", "ideal_gas_isothermal",
                                 "ideal_gas_adiabatic"])
def test_stored_and_delivery_energy_of_each_fluid_law(law):
    """A fluid's stored energy is the work ``int p (-dV)`` of compressing a fixed mass from the
    ambient state (quadrature of the law's own volume, 4000 panels); the delivery work adds
    ``p V``, and its derivative in p per mass is ``p`` times the volume's derivative in m
    (``d/dp [p v + e] = v``: pushing in at a higher pressure costs the volume that enters)."""
    from seadeploy.physics.inflation.membrane.fluid import FluidLaw

    fl = FluidLaw(law, rho_kgpm3=1025.0 if law in ("linear", "incompressible") else 1.2,
                  bulk_modulus_Pa=2.2e6, ambient_abs_Pa=101_325.0)
    m = 1e-3
    for p in (5e3, 4e4):
        ps = np.linspace(0.0, p, 4001)
        v = fl.volume(np.full_like(ps, m), ps)[0]
        quad = float(np.sum(0.5 * (ps[1:] + ps[:-1]) * -(v[1:] - v[:-1])))
        e = float(fl.stored_energy_J(m, p))
        assert abs(e - quad) <= 1e-6 * max(abs(quad), 1e-300) + 1e-18
        h = 1e-3 * p
        dw = float(fl.delivery_work_J(m, p + h) - fl.delivery_work_J(m, p - h)) / (2 * h)
        assert abs(dw - float(fl.volume(m, p)[0])) < 1e-6 * float(fl.volume(m, p)[0])


def test_a_step_through_an_opened_tie_is_a_function_of_its_state_alone():
    """Two chambers at 300 and 100 Pa behind a released tie (tie flow ``orifice``: each side's
    volume closed by a cap whose pressure Hessian has its own element rows): the same step taken
    twice from the same state gives bit for bit the same end state -- nothing assembled in one
    step leaks into the next (the caps' Hessian rows are cleared per assembly)."""
    from seadeploy.physics.inflation.membrane.effects.base import EffectSet
    from seadeploy.physics.inflation.membrane.fluid import FluidLaw
    from seadeploy.physics.inflation.membrane.integrators import (
        ImplicitIntegrator,
        MembraneState,
        StepControl,
    )

    mesh = _mesh(segments=(0.02, 0.02), fold=False, lens_m=2e-3)
    model = build_model(mesh, FilmSpec())
    fluid = FluidLaw("linear", 1025.0, bulk_modulus_Pa=2.2e9)
    integ = ImplicitIntegrator(model, EffectSet([]), fluid, StepControl(scheme="bdf2"),
                               node_mass_kg=model.film_mass_kg + 1e-4, tie_flow="orifice")
    integ.set_topology((False,))
    assert len(integ.topo.orifices) == 1
    integ.vented = np.zeros(2, bool)
    x0 = mesh.x0_m.copy()
    p = np.array([300.0, 100.0])
    mass = fluid.rho_kgpm3 * integ.volumes(x0) * np.exp(p / fluid.bulk_modulus_Pa)
    st = MembraneState(0.0, x0, np.zeros_like(x0), mass, p, (False,), x0.copy(), np.zeros_like(x0),
                       1e-3)
    runs = []
    for _ in range(2):
        ok, new, _ = integ.step(st, 1e-5, np.zeros(2), lambda q, out, dout: None, "bdf2")
        assert ok, integ.stats.message
        runs.append(new)
    assert np.array_equal(runs[0].x, runs[1].x)
    assert np.array_equal(runs[0].pressure_Pa, runs[1].pressure_Pa)
