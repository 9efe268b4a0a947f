"""Seed tube 1 (REFERENCE §1) Z-folded in 3 segments, water-filled at 3 ml/s under water, on
the full membrane tier.

Marked ``perf``: the two runs take ~2 and ~4 minutes; run with
``pytest -m perf tests/membrane/test_seed_tube.py``. The default suite checks the 6 mm run
through the shipped scene (``tests/pipeline/test_cli_outputs.py``, scenarios/seed_tube_membrane.yaml);
tools/bench_membrane.py reports the 4.5 mm run's timing.

The expected times come from outside the dynamic run: an independent *static* solve of the
first chamber alone (its volume at the tie-release pressure, the "volume of the first
chamber") divided by the flow, and the seed's 15-16 s deployment (REFERENCE §1, +-10%).
The first chamber holds less than the round-cylinder figure pi R^2 x 5 cm = 13.1 cm^3: its
seamed, clamped ends pinch flat over ~1 cm (static solve: 9.5-10.2 cm^3 at 6-3 mm elements).
"""


import pytest

from seadeploy.payload.tube import TubeSpec
from seadeploy.physics.inflation.membrane.builder import build_model
from seadeploy.physics.inflation.membrane.mesh import mesh_bladder
from seadeploy.physics.inflation.membrane.scenes import simulate_tube
from seadeploy.physics.inflation.membrane.spec import InflationMembraneSpec
from seadeploy.physics.inflation.membrane.statics import solve_static

pytestmark = pytest.mark.perf

Q = 3e-6


@pytest.mark.parametrize("element_size_m", [6e-3, 4.5e-3])
def test_seed_tube_deploys_like_the_seed(element_size_m):
    tube = TubeSpec()
    spec = InflationMembraneSpec(element_size_m=element_size_m)
    r = simulate_tube(tube=tube, spec=spec, t_end_s=20.0)
    assert r.failure is None, r.failure
    first = mesh_bladder(tube.flat_width_m, tube.segments_m()[:1], element_size_m, fold=False,
                         lens_m=0.1 * tube.flat_width_m)
    st = solve_static(build_model(first, tube.film, wrinkling=True,
                                  smoothing_strain=spec.tension_field_smoothing),
                      [tube.tie_release_pressure_Pa])
    assert st.converged
    t1 = st.volumes_m3[0] / Q
    assert len(r.tie_release_times_s) == 2
    assert abs(r.tie_release_times_s[0] / t1 - 1) < 0.10
    assert r.deployed and 13.5 <= r.deploy_time_s <= 17.6
    assert r.mass_balance_rel_error < 1e-9
    assert r.energy_balance_rel_error < 0.02  # with the tie releases' loss booked (0.3 % at 8 mm)
