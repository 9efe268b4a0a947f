"""Scenario sections shared by every scene kind (platform, path, ocean, payload, plan, ...).

Every field is SI with the unit in its name and its description, so the
exported JSON Schema (``seadeploy schema``) documents it.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import (
    Field,
    NonNegativeFloat,
    NonNegativeInt,
    PositiveFloat,
    PositiveInt,
    field_validator,
    model_validator,
)

from seadeploy.effects import Effect, parse_effect
from seadeploy.ocean.bathymetry import Bathymetry, BathymetryFlat
from seadeploy.ocean.current import CurrentProfile, CurrentUniform
from seadeploy.ocean.seawater import Seawater
from seadeploy.ocean.soil import SoilSpec
from seadeploy.payload.capsule import CapsuleSpec
from seadeploy.physics.anchor.tiers import AnchoringFidelity, AnchoringPumpNetworkSpec
from seadeploy.physics.descent.terminal import DescentTerminalSpec
from seadeploy.physics.descent.tiers import DescentFidelity
from seadeploy.physics.inflation.fidelity import InflationFidelity
from seadeploy.physics.inflation.membrane.spec import InflationMembraneSpec
from seadeploy.platforms.catalog import CATALOG
from seadeploy.sensing.layout import UicsaLayoutSpec
from seadeploy.sensing.network import LinkBudgetSpec
from seadeploy.sensing.summary import SourceScenarioSpec
from seadeploy.specs import FrozenSpec

__all__ = ["PlatformSection", "PathSection", "WaterSection", "OceanSection", "PayloadSection",
           "PlanUDSN", "PlanTargets", "PlanUICSA", "Plan", "SensingSection", "NetworkSensingSpec", "FidelitySection", "RecordingSection", "EffectList",
           "PlatformOverrides", "Origin", "SeabedSection"]


Coordinate = Annotated[float, Field(ge=-1.0e7, le=1.0e7, allow_inf_nan=False)]


class PlatformOverrides(FrozenSpec):
    """Overrides of catalog values (e.g. a vehicle with an extra battery section)."""

    payload_kg: PositiveFloat | None = Field(None, description="payload limit (kg)")
    energy_J: PositiveFloat | None = Field(None, description="usable battery energy (J)")
    depth_rating_m: PositiveFloat | None = Field(None, description="depth rating (m)")


class PlatformSection(FrozenSpec):
    """The carrier: a catalog entry (``seadeploy catalog``) plus how it flies."""

    name: str = Field(..., description=f"catalog name, one of: {', '.join(CATALOG)}")
    speed_mps: PositiveFloat | None = Field(None, description="through-water speed (m/s); default cruise")
    altitude_m: PositiveFloat | None = Field(
        None, description="flight altitude above the seabed (m); AUV default 50 m, glider dive bottoms")
    depth_m: PositiveFloat | None = Field(None, description="fixed flight depth (m); AUVs only, instead of altitude_m")
    navigation_drift_fraction: NonNegativeFloat | None = Field(
        None, description="navigation drift as a fraction of distance travelled (CEP50); default catalog")
    overrides: PlatformOverrides = PlatformOverrides()

    @field_validator("name")
    @classmethod
    def _known(cls, v):
        if v not in CATALOG:
            import difflib

            close = difflib.get_close_matches(v, list(CATALOG), n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise ValueError(f"unknown platform '{v}'{hint}; allowed: {', '.join(CATALOG)}")
        return v

    @model_validator(mode="after")
    def _vertical(self):
        if self.altitude_m is not None and self.depth_m is not None:
            raise ValueError("give altitude_m or depth_m, not both")
        if CATALOG[self.name].kind == "glider" and self.depth_m is not None:
            raise ValueError("a glider flies a sawtooth: set altitude_m (dive bottom above the seabed), not depth_m")
        return self


class Origin(FrozenSpec):
    """Geographic origin of the local metric frame."""

    lat_deg: float = Field(..., ge=-90, le=90, description="latitude of the frame origin (deg)")
    lon_deg: float = Field(..., ge=-180, le=180, description="longitude of the frame origin (deg)")


class PathSection(FrozenSpec):
    """The path, as waypoints (x east, y north) in a local metric frame (m)."""

    waypoints_m: tuple[tuple[Coordinate, Coordinate], ...] = Field(
        ..., min_length=2, max_length=10_000, description="waypoints (m), within +-10,000 km of the origin")
    origin: Origin | None = Field(
        None, description="geographic origin of the frame (WGS84): results then give every position's "
                          "latitude and longitude (results.geo; the frame is the tangent plane there)")

    @model_validator(mode="after")
    def _distinct(self):
        for i, (a, b) in enumerate(zip(self.waypoints_m, self.waypoints_m[1:])):
            if a == b:
                raise ValueError(f"waypoints {i} and {i + 1} coincide")
        return self


class WaterSection(FrozenSpec):
    """The water column (TEOS-10): absolute salinity and conservative temperature profiles."""

    profile_depth_m: tuple[Annotated[float, Field(ge=0.0, le=11_000.0)], ...] = Field(
        (0.0,), min_length=1, description="profile depths (m), increasing")
    absolute_salinity_gpkg: tuple[Annotated[float, Field(ge=0.0, le=42.0)], ...] = Field(
        (35.16504,), min_length=1, description="SA (g/kg), TEOS-10 range 0-42")
    conservative_temperature_C: tuple[Annotated[float, Field(ge=-2.5, le=40.0)], ...] = Field(
        (2.0,), min_length=1, description="CT (deg C), TEOS-10 oceanic range -2.5-40")
    latitude_deg: float = Field(30.0, ge=-90, le=90, description="latitude for gravity and for pressure "
                                "from depth (deg); a mission with path.origin defaults to its lat_deg")

    @model_validator(mode="after")
    def _lengths(self):
        n = len(self.profile_depth_m)
        if len(self.absolute_salinity_gpkg) != n or len(self.conservative_temperature_C) != n:
            raise ValueError("profile_depth_m, absolute_salinity_gpkg and conservative_temperature_C "
                             "must have the same length")
        if any(b <= a for a, b in zip(self.profile_depth_m, self.profile_depth_m[1:])):
            raise ValueError("profile_depth_m must be strictly increasing")
        return self

    def seawater(self) -> Seawater:
        return Seawater(self.profile_depth_m, self.absolute_salinity_gpkg, self.conservative_temperature_C,
                        self.latitude_deg)


class SeabedSection(FrozenSpec):
    """The seabed's soil (one soil over the area)."""

    soil: SoilSpec = SoilSpec()


class OceanSection(FrozenSpec):
    """Water, bathymetry, seabed and current."""

    water: WaterSection = WaterSection()
    bathymetry: Bathymetry = BathymetryFlat()
    seabed: SeabedSection = SeabedSection()
    current: CurrentProfile = CurrentUniform()


class PayloadSection(FrozenSpec):
    """The capsules the carrier takes (all alike)."""

    capsule: CapsuleSpec = CapsuleSpec()
    count: PositiveInt = Field(10, le=10_000, description="number of capsules carried")


class PlanUDSN(FrozenSpec):
    """UDSN: nodes ``spacing_m`` apart along the path, the first ``start_offset_m`` from its start."""

    kind: Literal["udsn"] = "udsn"
    spacing_m: PositiveFloat = Field(100.0, description="node spacing along the path (m)")
    start_offset_m: NonNegativeFloat | None = Field(None, description="first node along the path (m); default one spacing")
    count: PositiveInt | None = Field(None, description="nodes to place; default all capsules carried")
    compensate_drift: bool = Field(True, description="release early/late to cancel the forecast drift")
    track: Literal["path", "through_releases"] = Field(
        "path", description="path: the carrier stays on its path (cross-track drift remains); through_releases: "
                            "it flies through the release points that cancel the whole forecast drift")


class PlanTargets(FrozenSpec):
    """Explicit landing targets (x east, y north) in m; released where the path passes closest."""

    kind: Literal["targets"] = "targets"
    targets_m: tuple[tuple[Coordinate, Coordinate], ...] = Field(..., min_length=1, max_length=10_000,
                                                                  description="targets (m)")
    compensate_drift: bool = Field(True, description="release early/late to cancel the forecast drift")
    track: Literal["path", "through_releases"] = Field(
        "path", description="path: the carrier stays on its path (cross-track drift remains); through_releases: "
                            "it flies through the release points that cancel the whole forecast drift")


class PlanUICSA(FrozenSpec):
    """UICSA: a co-prime array of two sub-array tubes (seed section 4.3). The planner turns the
    layout into tube lengths, hydrophone (connector) positions, landing targets and headings."""

    kind: Literal["uicsa"] = "uicsa"
    layout: UicsaLayoutSpec = UicsaLayoutSpec()
    compensate_drift: bool = Field(True, description="release early/late to cancel the forecast drift")
    track: Literal["path", "through_releases"] = Field(
        "path", description="path: the carrier stays on its path (cross-track drift remains); through_releases: "
                            "it flies through the release points that cancel the whole forecast drift")


Plan = Annotated[PlanUDSN | PlanTargets | PlanUICSA, Field(discriminator="kind")]


class NetworkSensingSpec(FrozenSpec):
    """How a UDSN is judged: sensing disk, acoustic links, sink."""

    sensing_radius_m: PositiveFloat = Field(60.0, description="sensing radius of a node (m)")
    link_range_m: PositiveFloat | None = Field(
        None, description="modem range (m); when absent the link budget (sonar equation) decides")
    link_budget: LinkBudgetSpec = LinkBudgetSpec()
    sink_index: int | None = Field(0, ge=0, description="gateway node index (None: no sink)")


class SensingSection(FrozenSpec):
    """What the deployed geometry is judged by."""

    network: NetworkSensingSpec = NetworkSensingSpec()
    source: SourceScenarioSpec = SourceScenarioSpec()


class InflationOverride(FrozenSpec):
    """A different inflation tier for some capsules (e.g. one capsule on the membrane tier)."""

    capsules: tuple[NonNegativeInt, ...] = Field(..., min_length=1, description="capsule indices (0-based)")
    inflation: InflationFidelity


class FidelitySection(FrozenSpec):
    """Fidelity tier per model; ``inflation_overrides`` mixes tiers across capsules."""

    descent: DescentFidelity = DescentTerminalSpec()
    # every capsule runs the full membrane / control-volume inflation unless the scene chooses
    # the lumped tier: 8 mm elements keep a capsule to ~40 s
    inflation: InflationFidelity = InflationMembraneSpec(element_size_m=8.0e-3)
    anchoring: AnchoringFidelity = AnchoringPumpNetworkSpec()
    inflation_overrides: tuple[InflationOverride, ...] = Field(
        (), description="per-capsule inflation tiers (later entries win)")

    def inflation_for(self, index: int):
        spec = self.inflation
        for o in self.inflation_overrides:
            if index in o.capsules:
                spec = o.inflation
        return spec


class RecordingSection(FrozenSpec):
    """What the recording holds and how often."""

    cadence_s: PositiveFloat = Field(10.0, description="platform/energy sample interval (s of sim time)")
    inflation_cadence_s: PositiveFloat | None = Field(
        None, description="interval of a recorded inflation's frames (s of sim time); default the "
                          "tier's own: fidelity.inflation.record_interval_s (membrane, 0.1 s) or "
                          "record_every_s (lumped, 0.25 s)")
    inflation_capsules: Literal["all", "first", "none"] = Field(
        "first", description="which capsules record their inflation frames")


def _effects(v):
    if v is None:
        return v
    if isinstance(v, str) or not isinstance(v, (list, tuple)):
        raise ValueError("effects must be a list of effect names")
    out = []
    for name in v:
        if not isinstance(name, str):
            raise ValueError(f"effect names are strings, got {name!r}")
        e = parse_effect(name)
        if e in out:
            raise ValueError(f"effect '{name}' is listed twice")
        out.append(e)
    return tuple(out)


EffectList = Annotated[tuple[Effect, ...], Field(description="effects the scene simulates; closed set: "
                                                  + ", ".join(e.value for e in Effect))]
