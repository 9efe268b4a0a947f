"""Fidelity spec of the membrane / control-volume inflation tier."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, NonNegativeFloat, PositiveFloat, PositiveInt

from seadeploy.physics.inflation.base import UNFOLDED_FRACTION
from seadeploy.specs import FrozenSpec

__all__ = ["InflationMembraneSpec"]


class InflationMembraneSpec(FrozenSpec):
    """Full membrane finite-element model with one control volume per chamber."""

    model: Literal["membrane"] = "membrane"
    element_size_m: PositiveFloat = Field(4.5e-3, description="target triangle edge length (m)")
    max_elements: PositiveInt = Field(
        200_000, description="largest mesh a scene may ask for: a finer element_size_m is refused "
                             "before anything runs (a typo such as 1e-4 for 1e-3 asks for millions "
                             "of elements, and gigabytes; at 102k elements one simulated second "
                             "takes ~11 h, docs/performance.md) (-)")
    integrator: Literal["bdf2", "backward_euler", "explicit"] = Field(
        "bdf2", description="time integrator")
    dt_s: PositiveFloat = Field(1.0e-2, description="initial (implicit) or fixed (explicit) time step (s)")
    dt_min_s: PositiveFloat = Field(1.0e-7, description="smallest implicit step before the run fails (s)")
    dt_max_s: PositiveFloat = Field(5.0e-2, description="largest implicit step (s)")
    newton_max_iter: PositiveInt = Field(20, description="Newton iterations per step before a cut (-)")
    newton_merit_slack: PositiveFloat = Field(
        10.0, description="line search accepts a Newton step whose merit is up to this factor above "
                          "the last (non-monotone: a monotone search stalls on the near-incompressible "
                          "volume constraint's curvature) (-)")
    predictor_fraction: float = Field(
        0.5, ge=0.0, le=1.0, description="Newton starts from x + f dt v (0: the last state) (-)")
    dt_grow_max_iterations: PositiveInt = Field(
        6, description="a step that converged in at most this many Newton iterations grows the next "
                       "step by 1.5 (-)")
    dt_cut_factor: float = Field(4.0, gt=1.0, description="a failed step is retried at dt / this (-)")
    newton_force_rtol: PositiveFloat = Field(
        1.0e-3, description="force residual tolerance relative to (10 kPa x largest node area) (-)")
    newton_pressure_tol_Pa: PositiveFloat = Field(
        1.0, description="control-volume residual tolerance expressed as a pressure (Pa)")
    fluid_law: Literal["linear", "incompressible", "ideal_gas_isothermal", "ideal_gas_adiabatic"] | None = Field(
        None, description="chamber fluid law; default linear (seed eq. 2.15) for water, "
                          "isothermal ideal gas for air")
    fluid_bulk_modulus_Pa: PositiveFloat | None = Field(
        None, description="bulk modulus of the linear fluid (Pa); default the in-situ seawater value")
    gas_gamma: PositiveFloat = Field(1.4, description="ratio of specific heats, adiabatic gas (-)")
    contact_model: Literal["barrier", "penalty"] = Field(
        "barrier", description="layer contact: barrier (point-triangle and edge-edge log barrier "
                               "within contact_thickness_m, steps limited by continuous collision "
                               "detection: film cannot pass through film) or penalty (seed eqs. "
                               "2.16-2.17, node to triangle: crumpled film can pass between nodes; "
                               "the explicit integrator always uses it)")
    contact_barrier_pressure_Pa: PositiveFloat = Field(
        1.0e4, description="barrier stiffness as a pressure: kappa = this x mean node area / "
                           "contact thickness; layers pressed together at this pressure settle at "
                           "about half the contact thickness (Pa)")
    contact_stiffness_factor: PositiveFloat = Field(
        0.1, description="penalty scale f_s in k = f_s K A / max diagonal (seed eq. 2.17; the "
                           "penalty contact and the seabed) (-)")
    contact_thickness_m: PositiveFloat = Field(
        1.0e-4, description="contact thickness: gap below which layers repel (m)")
    contact_guard_sheets: bool = Field(
        False, description="barrier: also keep the two sheets of a chamber from crossing where "
                           "they start closer than two contact thicknesses (the thin folded "
                           "chambers), each pair within half its initial gap. Without it those "
                           "sheets can cross while folded (penetrated_faces counts it) and "
                           "uncross as the chamber fills; with it the folded phase takes ~1.6x "
                           "the Newton iterations (a whole run ~1.4x) and a run ~1.7-2x the "
                           "wall time")
    layer_gap_m: PositiveFloat = Field(1.0e-3, description="Z-fold layer spacing in the packed state (m)")
    lens_m: PositiveFloat = Field(
        2.0e-4, description="initial opening between the two sheets of each chamber (m)")
    seal_length_m: NonNegativeFloat = Field(
        0.0, description="length of the rigid sealing end at the inlet, held fixed (m)")
    drag_coefficient: PositiveFloat = Field(1.0, description="quadratic drag coefficient C_d (-)")
    added_mass_coefficient: PositiveFloat = Field(1.0, description="added-mass coefficient C_a (-)")
    added_mass_length_m: PositiveFloat | None = Field(
        None, description="added-mass length per film area (m); default tube radius / 2")
    leakage_coefficient_m3psPa: NonNegativeFloat = Field(
        1.0e-13, description="laminar leak: volume flow per gauge pressure (m^3/(s Pa))")
    tension_field_smoothing: PositiveFloat = Field(
        1.0e-5, description="half-width of the smoothed tension-field transitions, in e2 + nu e1 "
                            "(wrinkled/taut) and in (1 + nu) e1 (slack/wrinkled), principal Green "
                            "strains (-)")
    mass_scaling: PositiveFloat = Field(
        1.0, description="explicit tier: film mass multiplier (>= 1) to lift the stable step (-)")
    tie_flow: Literal["merge", "orifice"] = Field(
        "merge", description="fluid across a released fold tie: merge (one control volume at once: "
                             "the pressures equalise instantly) or orifice (the two chambers stay "
                             "control volumes of their own, exchanging mass through the opening at "
                             "the orifice law q = C_d A sqrt(2 rho dp), A the area of the opening "
                             "as the sheets part); the explicit integrator merges")
    tie_orifice_discharge_coefficient: PositiveFloat = Field(
        0.61, le=1.0, description="discharge coefficient C_d of a released tie's opening (sharp-edged "
                                  "orifice 0.61) (-)")
    tie_orifice_laminar_Pa: PositiveFloat = Field(
        1.0, description="pressure difference below which the orifice law turns linear "
                         "(regularisation at zero flow) (Pa)")
    tie_release_angle_deg: float | None = Field(
        None, gt=0.0, lt=180.0,
        description="the seed's routing threshold (Ch. 5): a fold tie also releases once the tie "
                    "before it has released and the two segments between them lie within this "
                    "angle of a straight line (the upstream fold has opened, the flow is routed "
                    "on); None: ties release on pressure only (deg)")
    tie_release_hold_s: NonNegativeFloat = Field(
        0.05, description="a fold tie releases once the upstream gauge pressure has stayed at or "
                          "above the tube's tie_release_pressure_Pa for this long (s)")
    deploy_pressure_Pa: PositiveFloat | None = Field(
        None, description="deployed when all ties released and gauge pressure reaches this (Pa); "
                          "default the tube's tie_release_pressure_Pa")
    deploy_volume_fraction: float = Field(
        0.97, gt=0.0, le=1.0,
        description="deployed also needs the volume to reach this fraction of the straight "
                    "(unfolded) tube's static volume at the deploy pressure: a tube that holds the "
                    "pressure while still folded is not deployed (-)")
    unfolded_fraction: float = Field(
        UNFOLDED_FRACTION, gt=0.0, le=1.0,
        description="the tube counts as unfolded (results: unfolded_time_s) once its far end is this "
                    "fraction of the tube's length from the inlet end, in a straight line (-)")
    stop_when_deployed: bool = Field(True, description="end the run at deployment")
    record_interval_s: PositiveFloat = Field(0.1, description="recorder cadence (s of sim time)")
    linear_solver: Literal["block_ldl", "ldl", "superlu", "superlu_colamd", "spsolve"] = Field(
        "block_ldl", description="sparse solver for the Newton systems: block_ldl (LDL^T in 3 x 3 "
                                 "node blocks, ordering and symbolic analysis kept across "
                                 "iterations, SuperLU fallback), ldl (QDLDL, the same in scalars) "
                                 "or SuperLU")
    max_steps: PositiveInt = Field(200_000, description="safety cap on time steps (-)")
