"""Fluid laws of the control volumes: the volume a chamber's fluid occupies at a
gauge pressure, and its compliance.

Written as ``V_f(m, p)`` (volume of mass ``m`` at gauge pressure ``p``) so that
the incompressible limit is regular in the bordered Newton system
``V(x) - V_f(m, p) = 0`` (pressure as the multiplier):

* ``linear``: ``p = K ln(V'/V)``, ``V' = m / rho`` (seed eq. 2.15, LS-DYNA
  AIRBAG_LINEAR_FLUID) -> ``V_f = (m/rho) exp(-p/K)``;
* ``incompressible``: ``V_f = m / rho``;
* ``ideal_gas_isothermal``: ``V_f = (m/rho_a) p_a / (p_a + p)`` (Boyle);
* ``ideal_gas_adiabatic``: ``V_f = (m/rho_a) (p_a / (p_a + p))^(1/gamma)``.

``rho`` is the fluid density at ambient (absolute ``p_a``): in-situ seawater
for water pumped from the sea, ``p_a M / (R T)`` for air.

Between two chambers joined by a released fold tie the fluid passes an orifice
(:func:`orifice_flow`): the sharp-edged orifice law ``q = C_d A sqrt(2 rho |dp|)``
(mass flow, toward the lower pressure), regularised below ``dp0`` into a laminar
branch so that its derivative stays finite at ``dp = 0``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["FluidLaw", "FLUID_LAWS", "air_density_kgpm3", "orifice_flow"]

FLUID_LAWS = ("linear", "incompressible", "ideal_gas_isothermal", "ideal_gas_adiabatic")
_R_AIR = 287.05  # J/(kg K), specific gas constant of dry air


def air_density_kgpm3(pressure_abs_Pa: float, temperature_C: float) -> float:
    """Ideal-gas density of dry air."""
    return pressure_abs_Pa / (_R_AIR * (temperature_C + 273.15))


def orifice_flow(dp_Pa, conductance, dp0_Pa: float):
    """Mass flow (kg/s) driven by ``dp`` through an orifice, and its derivative in ``dp``.

    ``conductance = C_d A sqrt(2 rho)`` (kg^(1/2) m^(1/2)); the flow is
    ``conductance dp / (dp^2 + dp0^2)^(1/4)``: ``conductance sqrt(|dp|) sign(dp)`` for
    ``|dp| >> dp0`` (the orifice law), linear in ``dp`` below (laminar)."""
    dp = np.asarray(dp_Pa, float)
    r = dp * dp + dp0_Pa * dp0_Pa
    q = conductance * dp * r ** -0.25
    dq = conductance * (0.5 * dp * dp + dp0_Pa * dp0_Pa) * r ** -1.25
    return q, dq


@dataclass(frozen=True)
class FluidLaw:
    """One fluid law with its constants (SI)."""

    law: str
    rho_kgpm3: float
    bulk_modulus_Pa: float = 2.2e9
    ambient_abs_Pa: float = 101_325.0
    gamma: float = 1.4

    def __post_init__(self):
        if self.law not in FLUID_LAWS:
            raise ValueError(f"unknown fluid law '{self.law}'; known: {', '.join(FLUID_LAWS)}")

    def volume(self, m_kg: np.ndarray, p_Pa: np.ndarray):
        """``(V_f, dV_f/dp, dV_f/dm)`` arrays."""
        m = np.asarray(m_kg, float)
        p = np.asarray(p_Pa, float)
        v0 = m / self.rho_kgpm3
        if self.law == "linear":
            f = np.exp(-p / self.bulk_modulus_Pa)
            return v0 * f, -v0 * f / self.bulk_modulus_Pa, f / self.rho_kgpm3
        if self.law == "incompressible":
            return v0, np.zeros_like(v0), np.full_like(v0, 1.0 / self.rho_kgpm3)
        pa = self.ambient_abs_Pa
        pabs = np.maximum(pa + p, 1e-3 * pa)
        if self.law == "ideal_gas_isothermal":
            f = pa / pabs
            return v0 * f, -v0 * f / pabs, f / self.rho_kgpm3
        f = (pa / pabs) ** (1.0 / self.gamma)
        return v0 * f, -v0 * f / (self.gamma * pabs), f / self.rho_kgpm3

    def stored_energy_J(self, m_kg: np.ndarray, p_Pa: np.ndarray) -> np.ndarray:
        """Work done on mass ``m`` by the gauge pressure in compressing it from the ambient state
        to gauge pressure ``p``, ``int p (-dV)`` at fixed mass (J): linear
        ``v0 K (1 - e^-x (1 + x))``, ``x = p / K``; incompressible 0; isothermal gas
        ``p_a v0 (ln r - 1 + 1 / r)``, ``r = p_abs / p_a``; adiabatic gas
        ``p_a v0 (r^((g-1)/g) - 1) / (g - 1) - p_a (v0 - V)`` (``v0`` the volume at ambient)."""
        m = np.asarray(m_kg, float)
        p = np.asarray(p_Pa, float)
        v0 = m / self.rho_kgpm3
        if self.law == "linear":
            x = p / self.bulk_modulus_Pa
            return v0 * self.bulk_modulus_Pa * (-np.expm1(-x) - x * np.exp(-x))
        if self.law == "incompressible":
            return np.zeros_like(v0)
        pa = self.ambient_abs_Pa
        r = np.maximum(pa + p, 1e-3 * pa) / pa
        if self.law == "ideal_gas_isothermal":
            return pa * v0 * (np.log(r) - 1.0 + 1.0 / r)
        g = self.gamma
        return pa * v0 * (r ** ((g - 1.0) / g) - 1.0) / (g - 1.0) - pa * v0 * (1.0 - r ** (-1.0 / g))

    def delivery_work_J(self, m_kg, p_Pa) -> np.ndarray:
        """Gauge work that brings mass ``m`` from the ambient state into a chamber at gauge
        pressure ``p``: compressing it there (:meth:`stored_energy_J`) and pushing it in
        (``p V_f``) (J). What a pump delivers with the mass it pumps, what a leak or a jet
        carries away with the mass it passes."""
        return p_Pa * self.volume(m_kg, p_Pa)[0] + self.stored_energy_J(m_kg, p_Pa)

    def tangent_modulus_Pa(self, p_Pa: float) -> float:
        """``-V dp/dV`` at gauge pressure ``p_Pa``, the mass held: ``K`` (linear), the absolute
        pressure (isothermal gas), ``gamma`` times it (adiabatic), infinite (incompressible)."""
        if self.law == "linear":
            return self.bulk_modulus_Pa
        if self.law == "incompressible":
            return math.inf
        pabs = self.ambient_abs_Pa + p_Pa
        return pabs if self.law == "ideal_gas_isothermal" else self.gamma * pabs

    def pressure(self, m_kg: float, V_m3: float) -> float:
        """Gauge pressure of mass ``m`` in volume ``V`` (inverse of :meth:`volume`)."""
        v0 = m_kg / self.rho_kgpm3
        if v0 <= 0.0 and V_m3 <= 1e-18:
            return 0.0  # an empty, flat chamber: ambient inside
        if self.law == "linear":
            return self.bulk_modulus_Pa * math.log(v0 / V_m3)
        if self.law == "incompressible":
            return 0.0
        r = v0 / V_m3
        if self.law == "ideal_gas_isothermal":
            return self.ambient_abs_Pa * (r - 1.0)
        return self.ambient_abs_Pa * (r**self.gamma - 1.0)
