"""The ``membrane`` inflation tier: the seed's tube as a Z-folded flat bladder, a
CST membrane with one control volume per chamber, integrated implicitly.

Importing this module is cheap: numba kernels compile (or load from cache) on
first call.
"""

from __future__ import annotations

from typing import ClassVar

from seadeploy.effects import Effect
from seadeploy.physics.inflation.base import InflationConditions, InflationResult, InflowSource
from seadeploy.physics.inflation.membrane.spec import InflationMembraneSpec

__all__ = ["InflationMembrane", "tube_mesh", "straight_tube_volume_m3"]

_STRAIGHT: dict = {}


def tube_mesh(tube, spec: InflationMembraneSpec):
    """The tube's Z-folded flat bladder at the spec's resolution."""
    from seadeploy.physics.inflation.membrane.mesh import mesh_bladder

    return mesh_bladder(tube.flat_width_m, tube.segments_m(), spec.element_size_m, fold=True,
                        layer_gap_m=spec.layer_gap_m, lens_m=spec.lens_m,
                        seal_m=spec.seal_length_m)


def straight_tube_volume_m3(tube, spec: InflationMembraneSpec, pressure_Pa: float) -> float:
    """Static volume of the tube laid out straight (no fold, ties released) under gauge
    ``pressure_Pa``, at the spec's resolution and film law: what "fully deployed" holds.
    Cached per (tube, resolution, smoothing, pressure)."""
    from seadeploy.physics.inflation.membrane.builder import build_model
    from seadeploy.physics.inflation.membrane.mesh import mesh_bladder
    from seadeploy.physics.inflation.membrane.statics import solve_static

    key = (tube.model_dump_json(), spec.element_size_m, spec.tension_field_smoothing, pressure_Pa)
    if key not in _STRAIGHT:
        mesh = mesh_bladder(tube.flat_width_m, (tube.length_m,), spec.element_size_m, fold=False,
                            lens_m=0.1 * tube.flat_width_m, seal_m=spec.seal_length_m)
        model = build_model(mesh, tube.film, wrinkling=True,
                            smoothing_strain=spec.tension_field_smoothing)
        r = solve_static(model, [pressure_Pa])
        if not r.converged:
            raise RuntimeError("static solve of the straight tube did not converge")
        _STRAIGHT[key] = float(r.volumes_m3[0])
    return _STRAIGHT[key]


def tube_parts(tube, mesh) -> tuple:
    """The tube's rigid parts on the mesh's node sets: a connector on every fold-tie line, the
    far sealing end on its rim (the inlet end is held: its mass does not move)."""
    parts = []
    if tube.connector_mass_kg or tube.connector_volume_m3:
        parts += [(name, tube.connector_mass_kg, tube.connector_volume_m3)
                  for name in mesh.node_sets if name.startswith("tie_")]
    if (tube.end_mass_kg or tube.end_volume_m3) and "far_end" in mesh.node_sets:
        parts.append(("far_end", tube.end_mass_kg, tube.end_volume_m3))
    return tuple(parts)


class InflationMembrane:
    """Membrane / control-volume inflation tier (implements ``InflationTier``)."""

    name: ClassVar[str] = "membrane"
    supported_effects: ClassVar[frozenset[Effect]] = frozenset({
        Effect.GRAVITY, Effect.BUOYANCY, Effect.DRAG, Effect.ADDED_MASS, Effect.CONTACT,
        Effect.CURRENT, Effect.HYDROSTATIC, Effect.WRINKLING, Effect.LEAKAGE})

    def __init__(self, spec: InflationMembraneSpec | None = None):
        self.spec = spec or InflationMembraneSpec()

    def simulate(self, tube, conditions: InflationConditions, inflow: InflowSource, *,
                 effects: frozenset[Effect], t_end_s: float, recorder=None,
                 entity: str = "world/inflation", record_interval_s: float | None = None) -> InflationResult:
        """Inflate ``tube`` (a :class:`~seadeploy.payload.tube.TubeSpec`) from its Z-fold; frames
        to ``recorder`` every ``record_interval_s`` (default the spec's ``record_interval_s``)."""
        from seadeploy.physics.inflation.membrane.runner import RunSetup, run_inflation

        bad = set(effects) - self.supported_effects
        if bad:
            raise ValueError(f"membrane tier does not support effects {sorted(map(str, bad))}")
        mesh = tube_mesh(tube, self.spec)
        deploy_p = self.spec.deploy_pressure_Pa or tube.tie_release_pressure_Pa
        v_deploy = (self.spec.deploy_volume_fraction * straight_tube_volume_m3(tube, self.spec, deploy_p)
                    if mesh.ties else None)
        setup = RunSetup(tie_release_Pa=tube.tie_release_pressure_Pa,
                         deploy_pressure_Pa=self.spec.deploy_pressure_Pa, deploy_volume_m3=v_deploy,
                         added_mass_length_m=self.spec.added_mass_length_m or 0.5 * tube.radius_m,
                         seabed_depth_below_m=tube.radius_m, parts=tube_parts(tube, mesh))
        spec = self.spec
        if record_interval_s is not None and recorder is not None:
            spec = spec.model_copy(update={"record_interval_s": float(record_interval_s)})
        return run_inflation(mesh, tube.film, conditions, inflow, effects=frozenset(effects),
                             spec=spec, t_end_s=t_end_s, fluid=tube.fluid, setup=setup,
                             recorder=recorder, entity=entity)
