"""Lumped inflation tier against closed forms (fill times, tube compliance, Boyle, burst)."""

import math

import pytest

from seadeploy.effects import Effect
from seadeploy.ocean.seawater import Seawater
from seadeploy.payload.tube import TubeSpec
from seadeploy.physics.inflation.base import InflationConditions, InflowConstant
from seadeploy.physics.inflation.inflow import InflowRegulated
from seadeploy.physics.inflation.lumped import InflationLumped, tube_bulk_modulus_Pa

Q = 3.0e-6


def test_seed_tube_tie_release_and_deploy_time():
    """Tie 1 lets go when chamber 1 (A x 5 cm, A = 2.62 cm^2) is full at 3 ml/s; deploy ~ total/Q.

    REFERENCE 1: flat width 28.7 mm -> R = 9.14 mm; chamber 1 = 13.1 cm^3 -> 4.37 s; all three 49.8 cm^3
    -> 16.6 s (seed: ~15-16 s). The pressure rise to the 5 kPa release is C p / (K_eff Q) on top.
    """
    tube = TubeSpec()
    R = 0.0287 / math.pi
    A = math.pi * R**2
    r = InflationLumped().simulate(tube, InflationConditions(), InflowRegulated(Q, tube.working_pressure_Pa),
                                   t_end_s=40.0)
    k = tube_bulk_modulus_Pa(tube)
    t1 = A * 0.05 / Q
    rise = A * 0.05 * tube.tie_release_pressure_Pa / (k * Q)
    assert r.tie_release_times_s[0] == pytest.approx(t1 + rise, rel=2e-3)
    assert r.deploy_time_s == pytest.approx(A * 0.19 / Q, rel=2e-3)
    assert 15.0 * 0.9 <= r.deploy_time_s <= 16.0 * 1.1
    assert r.deployed and r.final_pressure_Pa == pytest.approx(tube.working_pressure_Pa, rel=1e-2)
    # the filled hinged segments lie straight: the far end one tube length out, unfolded at deployment
    assert r.extension_m == pytest.approx(0.19, rel=1e-9) and r.unfolded_time_s == r.deploy_time_s


def test_tube_compliance_closed_form():
    """K_tube = E t / (r (5/2 - 2 nu)) (REFERENCE 3): ~ 4.5 MPa for r = 9.5 mm, 30 um PET."""
    tube = TubeSpec(flat_width_m=math.pi * 0.0095, film={"thickness_m": 30e-6})
    assert tube_bulk_modulus_Pa(tube) == pytest.approx(2e9 * 30e-6 / (0.0095 * (2.5 - 0.74)), rel=1e-12)
    assert tube_bulk_modulus_Pa(tube) == pytest.approx(3.6e6, rel=0.05)  # = 3.59 MPa with nu = 0.37


def test_taut_pressure_rate_matches_series_compliance():
    """Once taut, dp/dt = K_eff Q / C with 1/K_eff = 1/K_water + 1/K_tube (small-strain linear fluid)."""
    tube = TubeSpec(n_segments=1, segment_lengths_m=None, first_segment_m=None)
    cond = InflationConditions(water_bulk_modulus_Pa=2.2e9)
    C = tube.chamber_volumes_m3()[0]
    t_full = C / Q
    r = InflationLumped().simulate(tube, cond, InflowConstant(Q), t_end_s=t_full + 0.1)
    k_eff = 1.0 / (1.0 / 2.2e9 + 1.0 / tube_bulk_modulus_Pa(tube))
    assert r.final_pressure_Pa == pytest.approx(k_eff * Q * 0.1 / C, rel=2e-2)


def test_depth_invariance_of_water_fill():
    """Water-filled tube: deploy times at 0, 1000, 4000 m agree within 2 % (seed Ch. 5)."""
    w = Seawater()
    times = []
    for d in (0.0, 1000.0, 4000.0):
        cond = InflationConditions(depth_m=d, ambient_pressure_Pa=float(w.absolute_pressure_Pa(d)),
                                   water_density_kgpm3=float(w.density_kgpm3(d)),
                                   water_bulk_modulus_Pa=float(w.bulk_modulus_Pa(d)))
        tube = TubeSpec()
        r = InflationLumped().simulate(tube, cond, InflowRegulated(Q, tube.working_pressure_Pa),
                                       effects=frozenset({Effect.HYDROSTATIC}), t_end_s=40.0)
        times.append(r.deploy_time_s)
    assert max(times) / min(times) - 1 < 0.02


def test_gas_chamber_follows_boyle():
    """Air: the moles to fill a chamber scale with absolute ambient pressure (Boyle, isothermal)."""
    w = Seawater()
    tube = TubeSpec(fluid="air", n_segments=1, first_segment_m=None)
    masses = []
    for d in (0.0, 100.0):
        p = float(w.absolute_pressure_Pa(d))
        cond = InflationConditions(depth_m=d, ambient_pressure_Pa=p)
        C = tube.chamber_volumes_m3()[0]
        r = InflationLumped().simulate(tube, cond, InflowConstant(Q, stop_s=0.5 * C / Q),
                                       effects=frozenset({Effect.HYDROSTATIC}), t_end_s=C / Q)
        masses.append((r.fluid_mass_kg, p, r.final_volume_m3))
    (m0, p0, v0), (m1, p1, v1) = masses
    assert v0 == pytest.approx(v1, rel=1e-9)  # half full both times
    assert m1 / m0 == pytest.approx(p1 / p0, rel=1e-9)


def test_pumping_past_burst_fails_with_diagnostic():
    """A pump that never stops bursts the tube at p = sigma_b t / r: a clear failure, no NaN."""
    tube = TubeSpec()
    r = InflationLumped().simulate(tube, InflationConditions(), InflowConstant(Q), t_end_s=60.0)
    assert not r.deployed and r.failure.startswith("burst")
    p_burst = tube.film.burst_stress_Pa * tube.film.thickness_m / tube.radius_m
    assert r.final_pressure_Pa == pytest.approx(p_burst, rel=0.01)
    assert math.isfinite(r.final_volume_m3)
