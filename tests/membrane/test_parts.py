"""Rigid parts carried by the film (connectors with their hydrophones, the far sealing end):
their mass and displaced water against Newton's second law, and their way in from the tube."""

import dataclasses

import numpy as np
import pytest

from seadeploy.effects import Effect as E
from seadeploy.payload.tube import FilmSpec, TubeSpec
from seadeploy.physics.inflation.base import InflationConditions, InflowConstant
from seadeploy.physics.inflation.membrane.mesh import mesh_octahedron_sphere
from seadeploy.physics.inflation.membrane.runner import RunSetup, part_arrays, run_inflation
from seadeploy.physics.inflation.membrane.spec import InflationMembraneSpec
from seadeploy.physics.inflation.membrane.tier import tube_mesh, tube_parts

G = 9.80665
RHO_W = 1025.0


def _sinking(parts, t_end_s=0.05):
    """A free closed water-filled sphere (1 cm) under gravity and buoyancy only: internal forces
    (film, chamber pressure over a closed surface) sum to zero, so the mass-weighted mean height
    falls as 1/2 a t^2 with a = net weight / total mass."""
    mesh = mesh_octahedron_sphere(0.01, 2)
    lump = np.flatnonzero(mesh.rest_m[:, 2] < -0.009)  # the nodes around the south pole
    mesh = dataclasses.replace(mesh, node_sets={"lump": lump})
    film = FilmSpec()
    cond = InflationConditions(on_seabed=False, water_density_kgpm3=RHO_W, gravity_mps2=G)
    spec = InflationMembraneSpec(element_size_m=0.005, stop_when_deployed=False, dt_s=1e-3,
                                 dt_max_s=1e-3)
    r = run_inflation(mesh, film, cond, InflowConstant(0.0), effects=frozenset({E.GRAVITY, E.BUOYANCY}),
                      spec=spec, t_end_s=t_end_s, setup=RunSetup(parts=parts))
    assert r.failure is None, r.failure
    from seadeploy.physics.inflation.membrane.builder import build_model

    model = build_model(mesh, film)
    pm, pv = part_arrays(mesh, parts)
    m = model.film_mass_kg + pm
    w_net = float(np.sum(m) * G - np.sum(model.film_volume_m3 + pv) * RHO_W * G)
    x = r.diagnostics["final_x_m"]
    dz = float(np.sum(m * (x[:, 2] - mesh.x0_m[:, 2])) / np.sum(m))
    return dz, -0.5 * w_net / float(np.sum(m)) * r.simulated_s ** 2, lump


@pytest.mark.parametrize("parts", [(), (("lump", 2.0e-3, 4.0e-7),), (("lump", 1.0e-3, 2.0e-6),)])
def test_parts_sink_the_film_by_their_net_weight(parts):
    """Film only (PET 1130 kg/m^3 in sea water: 0.09 g down), a heavy part (2 g of 5000
    kg/m^3: ~0.8 g down) and a buoyant one (1 g of 500 kg/m^3: ~1 g up): the mean height moves by
    the closed form within 2 % (the first step is backward Euler)."""
    dz, expect, _lump = _sinking(parts)
    assert abs(dz - expect) < 0.02 * abs(expect), (dz, expect)


def test_tube_parts_sit_on_the_tie_lines_and_the_far_end():
    """A tube's connectors go on every fold-tie line, its far end on the far rim; their masses
    add up to what the tube names; a tube without parts carries none."""
    spec = InflationMembraneSpec(element_size_m=8e-3)
    tube = TubeSpec(connector_mass_kg=0.02, connector_volume_m3=5e-6, end_mass_kg=0.01)
    mesh = tube_mesh(tube, spec)
    parts = tube_parts(tube, mesh)
    assert sorted(p[0] for p in parts) == ["far_end", "tie_1", "tie_2"]
    m, v = part_arrays(mesh, parts)
    assert np.isclose(m.sum(), 2 * 0.02 + 0.01) and np.isclose(v.sum(), 2 * 5e-6)
    assert np.all(m[mesh.node_sets["inlet_end"]] == 0.0)
    assert tube_parts(TubeSpec(), mesh) == ()
    with pytest.raises(ValueError, match="node set 'nowhere'"):
        part_arrays(mesh, (("nowhere", 1.0, 0.0),))
