"""The assembled Newton system against the residual it linearises.

Newton solves ``J d = -F`` for the direction ``d`` (positions and chamber pressures). Along
``d`` the residual must then behave as ``F(x + eps d) = (1 - eps) F(x) + O(eps^2)``: the model
error ``|F(x + eps d) - (1 - eps) F(x)| / (eps |F(x)|)`` falls in proportion to ``eps``. A
tangent that leaves out a term of some force, or gets one wrong, shows as an error that stays
as ``eps`` falls. That checks every effect's tangent against its own force through the
whole assembly: the pattern, the scatter, the bordered pressure rows, the fluid law and the
linear solve.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from seadeploy.effects import Effect as E
from seadeploy.payload.tube import FilmSpec
from seadeploy.physics.inflation.base import InflationConditions
from seadeploy.physics.inflation.membrane.builder import build_model
from seadeploy.physics.inflation.membrane.integrators import (
    ImplicitIntegrator,
    MembraneState,
    StepControl,
)
from seadeploy.physics.inflation.membrane.mesh import mesh_bladder
from seadeploy.physics.inflation.membrane.runner import RunSetup, build_effects, make_fluid
from seadeploy.physics.inflation.membrane.spec import InflationMembraneSpec

W = 0.0287  # seed tube flat width (REFERENCE §1)
ES = 0.007
# every effect whose force has a tangent in the Newton matrix; contact is left out: the
# barrier's tangent is its Gauss-Newton part k v v^T (it drops the curvature of the distance,
# ~distance / element size of it), by design
SMOOTH = frozenset({E.WRINKLING, E.GRAVITY, E.BUOYANCY, E.DRAG, E.ADDED_MASS, E.CURRENT,
                    E.HYDROSTATIC, E.LEAKAGE})


def _model_errors(effects, fluid, eps=(1e-3, 1e-4, 1e-5), seed=0):
    """Model errors of the force rows and of the control-volume rows at each ``eps``, at a
    perturbed, moving, pressurised state of a two-chamber bladder (backward Euler, 10 ms)."""
    mesh = mesh_bladder(W, (0.02, 0.02), ES, fold=False, lens_m=2e-3, layer_gap_m=1e-3)
    spec = InflationMembraneSpec(element_size_m=ES)
    cond = InflationConditions(on_seabed=False, current_mps=(0.05, 0.02, 0.0))
    model = build_model(mesh, FilmSpec(), wrinkling=E.WRINKLING in effects,
                        smoothing_strain=spec.tension_field_smoothing)
    fl = make_fluid(fluid, spec, cond)
    eff = build_effects(frozenset(effects), model, cond, spec, fl,
                        RunSetup(added_mass_length_m=W / math.pi / 2))
    node_mass = model.film_mass_kg.copy()
    eff.setup_mass(node_mass)
    integ = ImplicitIntegrator(model, eff, fl, StepControl(), node_mass_kg=node_mass)
    topo = integ.set_topology(tuple(True for _ in mesh.ties))
    pat = topo.pattern
    fo = pat.free_of.reshape(-1, 3)
    fmask = fo >= 0
    rng = np.random.default_rng(seed)
    # the sheets 2 mm apart, stretched here and slack there; moving
    x0 = mesh.x0_m + 3e-4 * rng.normal(size=mesh.x0_m.shape) * fmask
    v0 = 0.01 * rng.normal(size=x0.shape)
    vol = integ.volumes(x0)
    m = vol * fl.rho_kgpm3
    p = np.array([1.5e3, 0.8e3])[:topo.n_groups]
    integ.vented = np.zeros(topo.n_groups, bool)
    dt = 1e-2
    st = MembraneState(0.0, x0, v0, m, p, tuple(True for _ in mesh.ties))
    alpha, x_hat, x_hat_v = integ.begin_step(st, dt, "backward_euler")
    q0, dq = np.zeros(topo.n_groups), np.zeros(topo.n_groups)
    for e in eff:
        if e.effect == E.LEAKAGE:
            e.flow_kgps(np.zeros(topo.n_groups), q0, dq)
    m_pred, dm_dp = m + dt * q0, dt * dq
    x = x0 + 1e-4 * rng.normal(size=x0.shape) * fmask

    def residual(xt, pt, matrix=False):
        rg, _comp, _m = integ._residual(xt, pt, x_hat, x_hat_v, alpha, m_pred, dm_dp, None, dt, {},
                                        matrix)
        return integ.rf.copy(), rg.copy()

    rf, rg = residual(x, p, matrix=True)
    Ps = integ.ctl.pressure_scale_Pa
    sol = integ.solver.solve(integ._matrix(), np.concatenate([-rf, rg * Ps]))
    du, dp = sol[:pat.n_free], sol[pat.n_free:] * Ps
    out = []
    for e_ in eps:
        xe = x.copy()
        xe[fmask] += e_ * du[fo[fmask]]
        rfe, rge = residual(xe, p + e_ * dp)
        out.append((float(np.max(np.abs(rfe - (1 - e_) * rf)) / (e_ * np.max(np.abs(rf)))),
                    float(np.max(np.abs(rge - (1 - e_) * rg)) / (e_ * np.max(np.abs(rg))))))
    return np.array(out)


def _linear_in_eps(err):
    """Model errors at eps 1e-3 / 1e-4 / 1e-5 that fall as eps: within 25 % of 100x from the
    first to the last (a left-out term's share stays, whatever eps)."""
    return bool(np.all(err[2] < 1.25e-2 * err[0]))


@pytest.mark.parametrize("fluid", ["water", "air"])
def test_newton_direction_linearises_the_residual(fluid):
    """Every smooth effect at once (the film's relaxed law, gravity, buoyancy, drag against a
    current, added mass, the hydrostatic load -- a buoyant one for air --, leakage): the model
    error falls as eps in both the force and the volume rows (1.5e-4 / 1.5e-5 / 1.5e-6 in the
    force rows)."""
    err = _model_errors(SMOOTH, fluid)
    assert _linear_in_eps(err) and np.all(err[2] < 1e-5), err


@pytest.mark.parametrize("kernel", ["add_pressure_hessian", "hydrostatic_hessian"])
def test_a_tangent_left_out_shows(monkeypatch, kernel):
    """The check can fail: without the pressure's tangent (``-p d2V/dx2``, the load turning
    with the film) or the hydrostatic load's (an air chamber's buoyancy), their forces kept,
    the force rows' model error no longer falls as eps."""
    import seadeploy.physics.inflation.membrane.effects.fluid_terms as ft
    import seadeploy.physics.inflation.membrane.integrators as it

    monkeypatch.setattr(it if kernel == "add_pressure_hessian" else ft, kernel, lambda *a: None)
    err = _model_errors(SMOOTH, "air")
    assert not _linear_in_eps(err), err


def test_newton_merit_is_the_largest_scaled_residual_and_nan_for_a_nan_residual():
    """The merit Newton's line search compares: the largest force residual over its scale and
    the largest control-volume residual as a pressure, vented groups left out. A NaN residual
    (an iterate with a touching contact pair) must give NaN, so that the iterate is rejected."""
    from seadeploy.physics.inflation.membrane.integrators import merit

    rf = np.array([0.5, -2.0, 1.0])
    rg = np.array([1e-9, -3e-9, 5.0])
    vented = np.array([False, False, True])
    kref = np.array([2.2e9, 2.2e9, 2.2e9])
    vol = np.array([1e-5, 2e-5, 1e-5])
    # forces: 2.0 / 4 = 0.5; pressures: max(1e-9 * 2.2e9 / 1e-5, 3e-9 * 2.2e9 / 2e-5) / 1e4
    expect = max(0.5, max(1e-9 * 2.2e9 / 1e-5, 3e-9 * 2.2e9 / 2e-5) / 1e4)
    assert merit(rf, rg, vented, kref, vol, 4.0, 1e4) == pytest.approx(expect, rel=1e-15)
    assert expect > 0.5  # the pressure residual decides here; the vented group's 5.0 does not
    bad = rf.copy()
    bad[1] = np.nan
    assert np.isnan(merit(bad, rg, vented, kref, vol, 4.0, 1e4))
    bad_g = rg.copy()
    bad_g[0] = np.nan
    assert np.isnan(merit(rf, bad_g, vented, kref, vol, 4.0, 1e4))
    bad_g[:] = [1e-9, -3e-9, np.nan]  # a vented group's NaN is left out with it
    assert merit(rf, bad_g, vented, kref, vol, 4.0, 1e4) == pytest.approx(expect, rel=1e-15)
