"""The interface every inflation tier implements, and the result they all return.

Tiers (lumped, membrane) are siblings behind one protocol: the capsule
lifecycle (and the ``inflation`` scene) hands a tier the tube spec, the
in-situ conditions, an :class:`InflowSource` and the scene's effects, and gets
an :class:`InflationResult`. The inflow source is how the pump/valve network
couples in: it is asked for the volumetric flow into the inlet chamber given
the time and that chamber's gauge pressure, so the structure's pressure always
comes from the tier that models it.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import ClassVar, Protocol, runtime_checkable

import numpy as np

from seadeploy.effects import Effect

__all__ = [
    "InflationConditions",
    "InflowSource",
    "InflowConstant",
    "InflationResult",
    "InflationTier",
    "ChamberHistory",
    "UNFOLDED_FRACTION",
]


@dataclass(frozen=True)
class InflationConditions:
    """In-situ conditions around the structure (SI).

    ``ambient_pressure_Pa`` is absolute at the structure's reference depth
    ``depth_m``; ``water_density_kgpm3`` and ``water_bulk_modulus_Pa`` are in-situ;
    ``current_mps`` is the (east, north, up) water velocity at the structure.
    ``on_seabed`` says the structure lies on a seabed plane at its lowest point.
    """

    depth_m: float = 0.0
    ambient_pressure_Pa: float = 101_325.0
    water_density_kgpm3: float = 1025.0
    water_bulk_modulus_Pa: float = 2.2e9
    gravity_mps2: float = 9.80665
    temperature_C: float = 2.0
    current_mps: tuple[float, float, float] = (0.0, 0.0, 0.0)
    on_seabed: bool = True


@runtime_checkable
class InflowSource(Protocol):
    """Volumetric inflow (m^3/s of in-situ water, or of gas at chamber conditions)."""

    def flow_m3ps(self, t_s: float, gauge_pressure_Pa: float) -> float: ...


@dataclass(frozen=True)
class InflowConstant:
    """Constant inflow ``flow_m3ps``, optionally only until ``stop_s``."""

    flow: float
    stop_s: float = math.inf

    def flow_m3ps(self, t_s: float, gauge_pressure_Pa: float) -> float:
        return self.flow if t_s < self.stop_s else 0.0


@dataclass
class ChamberHistory:
    """Per-chamber time series: ``pressure_Pa[k, c]`` gauge, ``volume_m3[k, c]``."""

    time_s: np.ndarray
    pressure_Pa: np.ndarray
    volume_m3: np.ndarray


UNFOLDED_FRACTION = 0.9  # far end this fraction of the tube length from the inlet: unfolded


@dataclass
class InflationResult:
    """What every tier returns (``None`` where a quantity does not apply to the tier).

    Pressures are gauge (over ambient). ``sensor_positions_m`` are the rigid
    node sets' (sealing end, fold-tie connectors, far end, in order along the
    tube) final positions in the tube frame: origin at the inlet end, x along
    the tube, y to its left, z up.
    """

    model: str
    deployed: bool
    failure: str | None
    deploy_time_s: float | None
    tie_release_times_s: list[float]
    final_pressure_Pa: float
    final_volume_m3: float
    fluid_mass_kg: float
    simulated_s: float
    wall_s: float
    max_deflection_m: float | None = None
    newton_iterations: int | None = None
    step_cuts: int | None = None
    mass_balance_rel_error: float | None = None
    energy_balance_rel_error: float | None = None
    # the fluid's side: pump work against the chambers' work on the membrane, the jets through
    # released ties, the leak, merges and the fluid's compression energy
    fluid_energy_balance_rel_error: float | None = None
    # implicit membrane: the film's stretch let go at the tie releases, damped within the step
    # after each (a term of the energy balance; the explicit tier resolves the recoil: None)
    tie_release_dissipation_J: float | None = None
    peak_pressure_Pa: float | None = None
    sensor_positions_m: list[list[float]] = field(default_factory=list)
    effect_cost_s: dict[str, float] = field(default_factory=dict)
    # membrane: faces whose outer side ended inside the structure (film passed through film:
    # layers locked into each other); 0 for a clean run, None where not applicable
    penetrated_faces: int | None = None
    # straight-line distance from the inlet end to the far end at the end of the run, and the first
    # time it reached the tier's unfolded fraction of the tube length (None: never, or no shape)
    extension_m: float | None = None
    unfolded_time_s: float | None = None
    history: ChamberHistory | None = None

    def to_dict(self, *, with_history: bool = False) -> dict:
        d = asdict(self)
        hist = d.pop("history")
        if with_history and self.history is not None:
            d["history"] = {k: np.asarray(v).tolist() for k, v in hist.items()}
        return _jsonable(d)


def _jsonable(x):
    if isinstance(x, dict):
        return {k: _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return _jsonable(x.tolist())
    if isinstance(x, (np.floating, float)):
        v = float(x)
        return v if math.isfinite(v) else None
    if isinstance(x, np.integer):
        return int(x)
    return x


class InflationTier(Protocol):
    """An inflation model. Constructed from its fidelity spec; ``simulate`` is pure
    apart from the optional recorder.

    ``supported_effects`` is checked at scenario validation: a scene naming an
    effect outside it is refused before anything runs.
    """

    name: ClassVar[str]
    supported_effects: ClassVar[frozenset[Effect]]

    def simulate(self, tube, conditions: InflationConditions, inflow: InflowSource, *,
                 effects: frozenset[Effect], t_end_s: float, recorder=None,
                 entity: str = "world/inflation", record_interval_s: float | None = None) -> InflationResult:
        """``record_interval_s``: the interval of the frames sent to ``recorder`` (None: the
        tier's own); it changes no result."""
        ...
