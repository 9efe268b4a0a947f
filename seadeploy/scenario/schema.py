"""The scenario format: one scene kind per top-level ``scene`` value (a discriminated union).

- ``mission``: a carrier flies a path and drops capsules; each sinks, lands,
  anchors and inflates; the deployed geometry is analysed.
- ``inflation``: one tube inflated alone (a model study / verification scene).
- ``anchor``: one landed capsule's pump, valves and suction caisson alone.
- ``verification``: a canonical membrane shape against its closed form.

``seadeploy schema`` prints the JSON Schema of :data:`SCENARIO`.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import (
    Field,
    NonNegativeFloat,
    PositiveFloat,
    TypeAdapter,
    field_validator,
    model_validator,
)

from seadeploy.effects import Effect
from seadeploy.ocean.soil import SoilSpec
from seadeploy.payload.capsule import CapsuleSpec
from seadeploy.payload.tube import TubeSpec
from seadeploy.physics.anchor.tiers import AnchoringPumpNetworkSpec
from seadeploy.physics.inflation.fidelity import InflationFidelity
from seadeploy.physics.inflation.lumped import InflationLumpedSpec
from seadeploy.scenario.sections import (
    EffectList,
    FidelitySection,
    OceanSection,
    PathSection,
    PayloadSection,
    Plan,
    PlanUDSN,
    PlatformSection,
    RecordingSection,
    SensingSection,
    WaterSection,
    _effects,
)
from seadeploy.specs import FrozenSpec
from seadeploy.verification import VerificationSpec

__all__ = ["MissionScene", "InflationScene", "AnchorScene", "VerificationScene", "InflowSpec", "Scene", "SCENARIO", "DEFAULT_MISSION_EFFECTS"]

DEFAULT_MISSION_EFFECTS = (Effect.GRAVITY, Effect.BUOYANCY, Effect.DRAG, Effect.CURRENT, Effect.HYDROSTATIC)


class _SceneBase(FrozenSpec):
    name: str = Field("scenario", min_length=1, description="scenario name (used in outputs)")
    description: str = Field("", description="free text")
    seed: int = Field(0, ge=0, description="random seed (current error, navigation drift, ...)")

    @field_validator("effects", mode="before", check_fields=False)
    @classmethod
    def _parse_effects(cls, v):
        return _effects(v)


class MissionScene(_SceneBase):
    """A deployment mission."""

    scene: Literal["mission"] = "mission"
    platform: PlatformSection
    path: PathSection
    ocean: OceanSection = OceanSection()
    payload: PayloadSection = PayloadSection()
    plan: Plan = PlanUDSN()
    effects: EffectList = DEFAULT_MISSION_EFFECTS
    fidelity: FidelitySection = FidelitySection()
    sensing: SensingSection = SensingSection()
    recording: RecordingSection = RecordingSection()

    @model_validator(mode="before")
    @classmethod
    def _water_latitude_from_origin(cls, data):
        """With ``path.origin`` given, the water column's latitude (gravity, pressure from depth)
        defaults to the origin's, not to the section's 30 deg."""
        if not isinstance(data, dict):
            return data
        path, ocean = data.get("path"), data.get("ocean", {})
        origin = path.get("origin") if isinstance(path, dict) else None
        if not (isinstance(origin, dict) and "lat_deg" in origin and isinstance(ocean, dict)):
            return data
        water = ocean.get("water", {})
        if not isinstance(water, dict) or "latitude_deg" in water:
            return data
        return {**data, "ocean": {**ocean, "water": {**water, "latitude_deg": origin["lat_deg"]}}}


class InflowSpec(FrozenSpec):
    """Inflow into the inlet chamber of an inflation scene."""

    flow_m3ps: PositiveFloat = Field(3.0e-6, description="volumetric inflow (m^3/s); seed: 3 ml/s")
    stop_s: PositiveFloat | None = Field(None, description="stop the inflow at this time (s)")
    hold_working_pressure: bool = Field(
        True, description="switch the inflow off once the tube reaches its working pressure")


class InflationFidelitySection(FrozenSpec):
    inflation: InflationFidelity = InflationLumpedSpec()


class InflationScene(_SceneBase):
    """One tube inflated alone at a depth."""

    scene: Literal["inflation"] = "inflation"
    tube: TubeSpec = TubeSpec()
    depth_m: NonNegativeFloat = Field(0.0, description="depth of the structure (m); 0 = at the surface")
    in_air: bool = Field(False, description="inflate in air instead of under water")
    water: WaterSection = WaterSection()
    inflow: InflowSpec = InflowSpec()
    duration_s: PositiveFloat = Field(30.0, description="simulated time (s)")
    effects: EffectList = (Effect.HYDROSTATIC,)
    fidelity: InflationFidelitySection = InflationFidelitySection()
    recording: RecordingSection = RecordingSection()


class AnchorFidelitySection(FrozenSpec):
    anchoring: AnchoringPumpNetworkSpec = AnchoringPumpNetworkSpec()


class AnchorScene(_SceneBase):
    """One landed capsule alone: the pump installs its suction caisson and fills the tube (seed 4.3)."""

    scene: Literal["anchor"] = "anchor"
    capsule: CapsuleSpec = CapsuleSpec()
    soil: SoilSpec = SoilSpec()
    depth_m: NonNegativeFloat = Field(100.0, le=11_000.0, description="seabed depth (m)")
    water: WaterSection = WaterSection()
    duration_s: PositiveFloat | None = Field(None, description="simulated time after landing (s); default "
                                                               "until deployed + hold")
    effects: EffectList = (Effect.LEAKAGE,)
    fidelity: AnchorFidelitySection = AnchorFidelitySection()
    recording: RecordingSection = RecordingSection()


class VerificationScene(_SceneBase):
    """A canonical shape (clamped disk, closed cylinder, square airbag) solved by the membrane tier and
    compared with its closed form."""

    scene: Literal["verification"] = "verification"
    verification: VerificationSpec = VerificationSpec()


Scene = Annotated[MissionScene | InflationScene | AnchorScene | VerificationScene, Field(discriminator="scene")]
SCENARIO: TypeAdapter = TypeAdapter(Scene)
