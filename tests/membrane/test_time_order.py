"""Temporal convergence order of the implicit integrators: backward Euler first order, BDF2
second order (their truncation errors, a property of the schemes, not of this code).

The case is smooth on purpose: a taut square pillow holding a fixed mass of isothermal gas,
started from its static shape at 2 kPa with the gas of 3 kPa, oscillates (gas spring, film +
added-mass inertia, period ~8 ms). Fixed steps (dt_max = dt), tight Newton tolerances; the error
is the RMS over [0, T] of the chamber pressure history against a 8x finer run of the same scheme.
"""

import dataclasses
import math

import numpy as np
import pytest

from seadeploy.effects import Effect as E
from seadeploy.payload.tube import FilmSpec
from seadeploy.physics.inflation.base import InflationConditions, InflowConstant
from seadeploy.physics.inflation.membrane.builder import build_model
from seadeploy.physics.inflation.membrane.mesh import mesh_pillow
from seadeploy.physics.inflation.membrane.runner import RunSetup, make_fluid, run_inflation
from seadeploy.physics.inflation.membrane.spec import InflationMembraneSpec
from seadeploy.physics.inflation.membrane.statics import solve_static

T = 0.01


@pytest.fixture(scope="module")
def pillow():
    film = FilmSpec(thickness_m=5e-5)
    mesh = mesh_pillow(0.05, 6, bulge_m=0.004)
    model = build_model(mesh, film, wrinkling=False)
    st = solve_static(model, [2e3])
    assert st.converged
    cond = InflationConditions(on_seabed=False)
    fl = make_fluid("air", InflationMembraneSpec(), cond)
    m0 = fl.rho_kgpm3 * st.volumes_m3[0] * (cond.ambient_pressure_Pa + 3e3) / cond.ambient_pressure_Pa
    return film, dataclasses.replace(mesh, x0_m=st.x_m), model, cond, m0


def _history(pillow, scheme, dt):
    film, mesh, model, cond, m0 = pillow
    spec = InflationMembraneSpec(integrator=scheme, dt_s=dt, dt_max_s=dt, stop_when_deployed=False,
                                 newton_force_rtol=1e-9, newton_pressure_tol_Pa=1e-6, newton_max_iter=30)
    r = run_inflation(mesh, film, cond, InflowConstant(0.0), effects=frozenset({E.ADDED_MASS}), spec=spec,
                      t_end_s=T, fluid="air", model=model,
                      setup=RunSetup(initial_fluid_mass_kg=(m0,), tie_release_Pa=1e9, added_mass_length_m=0.05))
    assert r.failure is None and r.step_cuts == 0
    return r.history.time_s, r.history.pressure_Pa[:, 0]


@pytest.mark.parametrize("scheme,order,tol", [("backward_euler", 1.0, 0.2), ("bdf2", 2.0, 0.25)])
def test_fitted_temporal_order(pillow, scheme, order, tol):
    t_ref, p_ref = _history(pillow, scheme, T / 2560)
    assert np.ptp(p_ref) > 1e3  # it does oscillate (3 kPa -> ~1.2 kPa -> 3 kPa)
    ks = (80, 160, 320)
    errs = []
    for k in ks:
        t, p = _history(pillow, scheme, T / k)
        errs.append(float(np.sqrt(np.mean((p - np.interp(t, t_ref, p_ref)) ** 2))))
    fitted = float(np.polyfit(np.log([T / k for k in ks]), np.log(errs), 1)[0])
    assert abs(fitted - order) < tol, (errs, fitted)
    assert all(math.isfinite(e) and e > 0 for e in errs)


@pytest.mark.parametrize("ratio", [1.0, 1.5, 0.25, 1e-4])
def test_bdf2_variable_step_is_exact_for_uniform_motion(ratio):
    """A free, unstressed closed chamber gliding at a uniform velocity (no force on it): BDF2 is
    exact for linear motion at any step ratio, so a step of ``ratio`` x the last one -- after a
    growth (1.5) or a cut (1/4, and the 1e-4 of repeated cuts) -- moves it by dt v and keeps v.
    The constant-step formula read the older state as one short step back and gave
    v (3 dt - dt_prev) / (2 dt) instead: -5000 v at 1e-4."""
    from seadeploy.physics.inflation.membrane.effects.base import EffectSet
    from seadeploy.physics.inflation.membrane.fluid import FluidLaw
    from seadeploy.physics.inflation.membrane.integrators import (
        ImplicitIntegrator,
        MembraneState,
        StepControl,
    )
    from seadeploy.physics.inflation.membrane.mesh import mesh_octahedron_sphere

    mesh = mesh_octahedron_sphere(0.01, 2)
    model = build_model(mesh, FilmSpec())
    fluid = FluidLaw("linear", 1025.0)
    integ = ImplicitIntegrator(model, EffectSet([]), fluid,
                               StepControl(scheme="bdf2", force_rtol=1e-3),  # the tier's default
                               node_mass_kg=model.film_mass_kg)
    integ.set_topology(())
    integ.vented = np.zeros(1, bool)
    x0 = mesh.rest_m.copy()
    v0 = np.tile([0.02, -0.01, 0.005], (mesh.n_nodes, 1))
    dt_prev = 1e-2
    mass = integ.volumes(x0) * fluid.rho_kgpm3
    st = MembraneState(1.0, x0, v0.copy(), mass, np.zeros(1), (), x0 - dt_prev * v0, v0.copy(),
                       dt_prev)
    dt = ratio * dt_prev
    ok, new, _ = integ.step(st, dt, np.zeros(1), lambda p, out, dout: None, "bdf2")
    assert ok, integ.stats.message
    assert np.allclose(new.x, x0 + dt * v0, rtol=0, atol=1e-2 * dt * 0.02)  # Newton tolerance
    assert np.max(np.abs(new.v - v0)) < 0.05 * np.max(np.abs(v0))  # v = alpha dx: ~1/dt x the x error
