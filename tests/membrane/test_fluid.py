"""Fluid laws: the tangent modulus the explicit tier's stable step is taken from."""

import math

import pytest

from seadeploy.physics.inflation.membrane.fluid import FluidLaw


@pytest.mark.parametrize("law", ["linear", "ideal_gas_isothermal", "ideal_gas_adiabatic"])
@pytest.mark.parametrize("v_over_v0", [1.0, 0.9, 0.5])
def test_tangent_modulus_is_minus_v_dp_dv_of_the_law(law, v_over_v0):
    """-V dp/dV by central differences of the law's own pressure(m, V), the mass held: K for the
    linear fluid, p_abs (isothermal) and gamma p_abs (adiabatic) for the gas."""
    rho = 1000.0 if law == "linear" else 1.2
    fl = FluidLaw(law, rho, bulk_modulus_Pa=2.2e9, ambient_abs_Pa=2e5, gamma=1.4)
    m = 1e-3
    v = m / rho * v_over_v0
    p = fl.pressure(m, v)
    h = 1e-7 * v
    fd = -v * (fl.pressure(m, v + h) - fl.pressure(m, v - h)) / (2 * h)
    assert fl.tangent_modulus_Pa(p) == pytest.approx(fd, rel=1e-6)
    # the closed forms: K; p_abs = p_a V0 / V (Boyle); gamma p_abs, p_abs = p_a (V0 / V)^gamma
    closed = {"linear": 2.2e9, "ideal_gas_isothermal": 2e5 / v_over_v0,
              "ideal_gas_adiabatic": 1.4 * 2e5 / v_over_v0 ** 1.4}[law]
    assert fl.tangent_modulus_Pa(p) == pytest.approx(closed, rel=1e-9)


def test_incompressible_modulus_is_infinite():
    assert math.isinf(FluidLaw("incompressible", 1000.0).tangent_modulus_Pa(1e4))
