"""Lumped inflation tier: chamber-by-chamber fill with analytic volumes and a hinge model.

Chambers (Z-fold segments) open in order. The open chambers hold the fluid;
while the fluid volume is below their round capacity ``C`` the film is slack
and the gauge pressure is zero. Once taut, the container grows with pressure
like a thin closed cylinder, ``V = C (1 + p / K_tube)`` with
``K_tube = E t / (r (5/2 - 2 nu))`` (REFERENCE section 3), and the fluid obeys

- water: the linear fluid law ``p = K ln(V'/V)`` (seed eq. 2.15), ``V'`` the
  fluid's volume at ambient, ``K`` the in-situ bulk modulus;
- air: the ideal gas ``p_abs V = n R T`` (isothermal), so depth (the
  ``hydrostatic`` effect) sets how much gas a volume takes (Boyle).

When the pressure reaches the tie release pressure the next fold tie lets go:
the next chamber opens slack and the pressure drops. Each closed segment is
folded back on its neighbour; it unfolds (hinge angle 180 deg -> 0) as its
chamber fills. Deployed = every chamber filled to its round volume.
A film hoop stress ``p r / t`` beyond the burst stress fails the tube.
"""

from __future__ import annotations

import math
import time
from typing import ClassVar, Literal

import numpy as np
from pydantic import Field, PositiveFloat

from seadeploy.effects import Effect
from seadeploy.geometry import points_at_arclength
from seadeploy.physics.inflation.base import (
    UNFOLDED_FRACTION,
    ChamberHistory,
    InflationConditions,
    InflationResult,
)
from seadeploy.specs import FrozenSpec

__all__ = ["InflationLumpedSpec", "InflationLumped", "tube_bulk_modulus_Pa", "hinge_polyline"]

R_GAS = 8.314462618
M_AIR = 0.0289647


class InflationLumpedSpec(FrozenSpec):
    """Chamber-by-chamber fill (analytic volumes, hinge unfolding). Microseconds to milliseconds."""

    model: Literal["lumped"] = "lumped"
    dt_s: PositiveFloat = Field(1.0e-3, description="time step while a chamber is taut (s)")
    max_dt_s: PositiveFloat = Field(0.05, description="largest time step while slack (s)")
    record_every_s: PositiveFloat = Field(0.25, description="recording cadence (s)")


def hydrostatic_ambient_Pa(conditions) -> float:
    """Ambient (absolute) pressure at the structure's depth (effect ``hydrostatic``); without the
    effect the tier works at one atmosphere, as if at the surface."""
    return conditions.ambient_pressure_Pa


def tube_bulk_modulus_Pa(tube) -> float:
    """Closed thin cylinder as a control volume: ``K_tube = E t / (r (5/2 - 2 nu))``."""
    f = tube.film
    e = f.youngs_modulus_wrap_Pa or f.youngs_modulus_Pa
    return e * f.thickness_m / (tube.radius_m * (2.5 - 2.0 * f.poisson_ratio))


def hinge_polyline(segments_m, fill_fractions) -> np.ndarray:
    """Vertices (n+1, 3) of the Z-folded tube in its frame (x along the tube, z up): segment ``j``
    turns by ``+-pi (1 - f_j)`` (alternating) from segment ``j-1``; the inlet segment is fixed."""
    pts = [np.zeros(3)]
    ang = 0.0
    for j, (L, f) in enumerate(zip(segments_m, fill_fractions)):
        if j > 0:
            ang += (1 if j % 2 else -1) * math.pi * (1.0 - min(max(f, 0.0), 1.0))
        pts.append(pts[-1] + L * np.array([math.cos(ang), 0.0, math.sin(ang)]))
    return np.array(pts)


class InflationLumped:
    name: ClassVar[str] = "lumped"
    supported_effects: ClassVar[frozenset[Effect]] = frozenset({Effect.HYDROSTATIC})

    def __init__(self, spec: InflationLumpedSpec | None = None):
        self.spec = spec or InflationLumpedSpec()

    # --- pressure of the open chambers given the fluid state ------------------------------
    def _pressure(self, fluid: float, cap: float, K_tube: float, cond, T_K: float, p_amb: float, gas: bool):
        """Gauge pressure of ``fluid`` (water: ambient volume m^3; air: mol) in capacity ``cap``."""
        if gas:
            v_amb = fluid * R_GAS * T_K / p_amb
            if v_amb <= cap:
                return 0.0
            # p_abs C (1 + p/K_tube) = n R T, solve the quadratic in p (gauge)
            nrt = fluid * R_GAS * T_K
            a = cap / K_tube
            b = cap + cap * p_amb / K_tube
            c = cap * p_amb - nrt
            return (-b + math.sqrt(b * b - 4 * a * c)) / (2 * a)
        if fluid <= cap:
            return 0.0
        K = cond.water_bulk_modulus_Pa
        p = 1.0 / (1.0 / K + 1.0 / K_tube) * (fluid / cap - 1.0)
        for _ in range(30):  # Newton on r(p) = p - K ln(V'/(C(1 + p/K_tube)))
            r = p - K * math.log(fluid / (cap * (1.0 + p / K_tube)))
            dr = 1.0 + K / (K_tube + p)
            dp = r / dr
            p -= dp
            if abs(dp) < 1e-12 * max(p, 1.0):
                break
        return p

    def simulate(self, tube, conditions: InflationConditions, inflow, *, effects=frozenset(),
                 t_end_s: float = 60.0, recorder=None, entity: str = "world/inflation",
                 record_interval_s: float | None = None) -> InflationResult:
        wall0 = time.perf_counter()
        spec = self.spec
        gas = tube.fluid == "air"
        p_amb = hydrostatic_ambient_Pa(conditions) if Effect.HYDROSTATIC in effects else 101_325.0
        T_K = conditions.temperature_C + 273.15
        K_tube = tube_bulk_modulus_Pa(tube)
        caps = np.array(tube.chamber_volumes_m3())
        segs = tube.segments_m()
        n = len(caps)
        open_n = 1
        fluid = 0.0           # water: m^3 at ambient; air: mol
        supplied = 0.0        # same units, integral of the inflow
        t = 0.0
        p = 0.0
        peak = 0.0
        ties: list[float] = []
        deploy_t = None
        failure = None
        p_burst = tube.film.burst_stress_Pa * tube.film.thickness_m / tube.radius_m
        times, pres, vols = [], [], []
        next_rec = 0.0  # the history's next sample
        frame_dt = spec.record_every_s if record_interval_s is None else float(record_interval_s)
        next_frame = 0.0  # the recorder's next frame

        def unit_rate(q_m3ps, p_g):
            # inflow in state units per second
            return q_m3ps * (p_amb + p_g) / (R_GAS * T_K) if gas else q_m3ps

        def fills(fl, p_g):
            """Per-chamber fluid-volume fill fractions (closed chambers empty)."""
            vol = fl * R_GAS * T_K / (p_amb + p_g) if gas else fl
            f = np.zeros(n)
            rem = vol
            for j in range(open_n):
                take = min(rem, caps[j]) if j < open_n - 1 else rem
                f[j] = take / caps[j]
                rem -= take
            return f

        def log(force=False):
            nonlocal next_rec, next_frame
            if recorder is not None and (force or t + 1e-12 >= next_frame):
                next_frame = t + frame_dt
                recorder.set_time(t)
                recorder.line_strips(f"{entity}/tube", [hinge_polyline(segs, np.minimum(fills(fluid, p), 1.0))])
            if t + 1e-12 < next_rec and not force:
                return
            next_rec = t + spec.record_every_s
            f = fills(fluid, p)
            times.append(t)
            pres.append([p if j < open_n else 0.0 for j in range(n)])
            vols.append(list(np.minimum(f, 1.0) * caps * np.where(f > 1, 1 + p / K_tube, 1.0)))

        log(True)
        while t < t_end_s - 1e-12:
            cap = float(caps[:open_n].sum())
            q = inflow.flow_m3ps(t, p)
            rate = unit_rate(q, p)
            if p == 0.0 and rate > 0.0:
                # slack: step to the moment the open chambers are full (exact for constant inflow)
                vol_now = fluid * R_GAS * T_K / p_amb if gas else fluid
                to_full = (cap - vol_now) / q if q > 0 else math.inf
                dt = min(spec.max_dt_s, max(to_full, 0.0) + 1e-9, t_end_s - t)
            else:
                dt = min(spec.dt_s, t_end_s - t)
            fluid += rate * dt
            supplied += rate * dt
            t += dt
            p = self._pressure(fluid, cap, K_tube, conditions, T_K, p_amb, gas)
            peak = max(peak, p)
            if p >= tube.tie_release_pressure_Pa and open_n < n:
                open_n += 1
                ties.append(t)
                p = self._pressure(fluid, float(caps[:open_n].sum()), K_tube, conditions, T_K, p_amb, gas)
            if deploy_t is None and open_n == n and p > 0.0:
                deploy_t = t
            if p > p_burst:
                failure = (f"burst: film hoop stress p r / t = {p * tube.radius_m / tube.film.thickness_m / 1e6:.0f}"
                           f" MPa exceeds {tube.film.burst_stress_Pa / 1e6:.0f} MPa at {p / 1e3:.1f} kPa")
                log(True)
                break
            if rate == 0.0 and deploy_t is not None and p >= tube.working_pressure_Pa * (1 - 1e-9):
                log(True)
                break  # held at working pressure with nothing flowing: steady
            log()
        log(True)
        cap = float(caps[:open_n].sum())
        final_volume = cap * (1.0 + p / K_tube) if p > 0 else (fluid * R_GAS * T_K / p_amb if gas else fluid)
        if gas:
            mass = fluid * M_AIR
            supplied_mass = supplied * M_AIR
        else:
            rho = conditions.water_density_kgpm3
            mass, supplied_mass = fluid * rho, supplied * rho
        f_final = fills(fluid, p)
        poly = hinge_polyline(segs, np.minimum(f_final, 1.0))
        sensors = points_at_arclength(poly, np.cumsum((0.0,) + tuple(segs))).tolist()
        reach = float(np.linalg.norm(np.subtract(sensors[-1], sensors[0])))
        hist = ChamberHistory(np.array(times), np.array(pres), np.array(vols))
        if recorder is not None:
            for j in range(n):
                recorder.series(f"{entity.replace('world/', 'plots/', 1)}/pressure_chamber_{j}_pa", hist.time_s,
                                hist.pressure_Pa[:, j])
        return InflationResult(
            model=self.name,
            deployed=deploy_t is not None and failure is None,
            failure=failure,
            deploy_time_s=deploy_t,
            tie_release_times_s=ties,
            final_pressure_Pa=p,
            final_volume_m3=final_volume,
            fluid_mass_kg=mass,
            simulated_s=t,
            wall_s=time.perf_counter() - wall0,
            max_deflection_m=None,
            newton_iterations=None,
            step_cuts=None,
            mass_balance_rel_error=abs(mass - supplied_mass) / supplied_mass if supplied_mass > 0 else 0.0,
            energy_balance_rel_error=None,
            peak_pressure_Pa=peak,
            sensor_positions_m=sensors,
            history=hist,
            # the hinged segments lie straight once filled: unfolded when deployed, if straight by then
            extension_m=reach,
            unfolded_time_s=(deploy_t if deploy_t is not None and failure is None
                             and reach >= UNFOLDED_FRACTION * sum(segs) else None),
        )
