"""Inflatable tube spec: a flat PET bladder Z-folded into segments (seed Ch. 2)."""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field, NonNegativeFloat, PositiveFloat, model_validator

from seadeploy.specs import FrozenSpec

__all__ = ["TubeSpec", "FilmSpec"]


class FilmSpec(FrozenSpec):
    """Membrane film. Defaults: seed Table 2.1 tube 1 (PET, 0.01 mm, E = 2 GPa, nu = 0.37).

    Orthotropic moduli (seed Table 2.4, wet values under water) may be given as
    ``youngs_modulus_long_Pa`` (along the tube) and ``youngs_modulus_wrap_Pa``
    (around it); when absent the isotropic ``youngs_modulus_Pa`` is used.
    """

    thickness_m: PositiveFloat = Field(1.0e-5, description="film thickness (m)")
    density_kgpm3: PositiveFloat = Field(1130.0, description="film density (kg/m^3); seed tables use 1130")
    youngs_modulus_Pa: PositiveFloat = Field(2.0e9, description="isotropic Young's modulus (Pa)")
    poisson_ratio: float = Field(0.37, ge=0.0, lt=0.5, description="Poisson's ratio (-)")
    youngs_modulus_long_Pa: PositiveFloat | None = Field(
        None, description="longitudinal modulus (Pa), orthotropic film; seed Table 2.4")
    youngs_modulus_wrap_Pa: PositiveFloat | None = Field(
        None, description="wrap (hoop) modulus (Pa), orthotropic film; seed Table 2.4")
    law: Literal["svk", "neo_hookean"] = Field(
        "svk", description="elastic law: plane-stress St. Venant-Kirchhoff or incompressible neo-Hookean")
    burst_stress_Pa: PositiveFloat = Field(
        1.5e8, description="hoop stress at which the film bursts (Pa); PET ~ 150 MPa")


class TubeSpec(FrozenSpec):
    """A tube made from a flat bladder (two sheets seamed along their edges).

    The flat width is half the inflated circumference. The bladder is Z-folded
    into ``n_segments`` segments; fold ties between segments split it into
    chambers and release at ``tie_release_pressure_Pa`` (gauge).
    Defaults: seed tube 1 (28.7 mm x 190 mm, 3 segments, first 5 cm).
    """

    flat_width_m: PositiveFloat = Field(0.0287, description="flat (lay-flat) width (m) = half circumference")
    length_m: PositiveFloat = Field(0.19, description="tube length (m)")
    film: FilmSpec = FilmSpec()
    n_segments: int = Field(3, ge=1, le=64, description="number of Z-fold segments (chambers)")
    segment_lengths_m: tuple[PositiveFloat, ...] | None = Field(
        None, description="segment lengths (m), summing to length_m; default: first_segment_m then equal")
    first_segment_m: PositiveFloat | None = Field(0.05, description="length of the first (inlet) segment (m)")
    tie_release_pressure_Pa: PositiveFloat = Field(
        5.0e3, description="gauge pressure at which a fold tie releases (Pa)")
    working_pressure_Pa: PositiveFloat = Field(
        150.0e3, description="working gauge pressure of the deployed tube (Pa); seed Ch. 3")
    fluid: Literal["water", "air"] = Field("water", description="inflation fluid")
    connector_mass_kg: NonNegativeFloat = Field(
        0.0, description="mass of each fold-tie connector with what is attached to it (hydrophone, "
                         "cable), carried by its tie line in the membrane tier; the seed gives no "
                         "value (kg)")
    connector_volume_m3: NonNegativeFloat = Field(
        0.0, description="water each connector displaces (buoyancy) (m^3)")
    end_mass_kg: NonNegativeFloat = Field(
        0.0, description="mass of the far sealing end, carried by its rim in the membrane tier (kg)")
    end_volume_m3: NonNegativeFloat = Field(
        0.0, description="water the far sealing end displaces (buoyancy) (m^3)")

    @model_validator(mode="after")
    def _segments(self):
        if self.segment_lengths_m is not None:
            if len(self.segment_lengths_m) != self.n_segments:
                raise ValueError(
                    f"segment_lengths_m has {len(self.segment_lengths_m)} entries but n_segments is "
                    f"{self.n_segments}")
            if abs(sum(self.segment_lengths_m) - self.length_m) > 1e-9 * self.length_m + 1e-12:
                raise ValueError("segment_lengths_m must sum to length_m")
        elif self.first_segment_m is not None and self.n_segments > 1:
            if self.first_segment_m >= self.length_m:
                raise ValueError("first_segment_m must be shorter than length_m")
        return self

    @property
    def radius_m(self) -> float:
        """Inflated radius: circumference = 2 x flat width."""
        return 2.0 * self.flat_width_m / (2.0 * math.pi)

    @property
    def cross_section_m2(self) -> float:
        return math.pi * self.radius_m**2

    def segments_m(self) -> tuple[float, ...]:
        """Segment lengths (m), inlet first."""
        if self.segment_lengths_m is not None:
            return tuple(self.segment_lengths_m)
        n = self.n_segments
        if n == 1:
            return (self.length_m,)
        if self.first_segment_m is None:
            return (self.length_m / n,) * n
        rest = (self.length_m - self.first_segment_m) / (n - 1)
        return (self.first_segment_m,) + (rest,) * (n - 1)

    def chamber_volumes_m3(self) -> tuple[float, ...]:
        """Fully inflated (round, unstretched) volume of each chamber (m^3)."""
        a = self.cross_section_m2
        return tuple(a * s for s in self.segments_m())
