"""The static solver's stopping rule at the force's round-off floor.

Coordinates carry ~eps |x| of round-off, which moves a node's force by up to K_ii eps |x|:
for the seed film the residual stalls at ~2e-12 N whatever the element size. A tolerance
below that floor (the default one at sub-2-mm elements, 1e-9 of a node's pressure force)
must not spin to ``max_iter`` and report a failure: the solve stops at the floor, converged.
"""

from __future__ import annotations

import numpy as np

from seadeploy.payload.tube import TubeSpec
from seadeploy.physics.inflation.membrane.builder import build_model
from seadeploy.physics.inflation.membrane.mesh import mesh_bladder
from seadeploy.physics.inflation.membrane.statics import solve_static


def _straight_tube(element_size_m: float):
    tube = TubeSpec()
    mesh = mesh_bladder(tube.flat_width_m, (tube.length_m,), element_size_m, fold=False,
                        lens_m=0.1 * tube.flat_width_m)
    return build_model(mesh, tube.film, wrinkling=True), tube.tie_release_pressure_Pa


def test_unreachable_tolerance_stops_at_the_round_off_floor():
    """1e-30 N, a tolerance no arithmetic reaches: the solve stops where the default one does
    (within a few iterations), converged, at the same volume to round-off; the residual it
    reports is below the default tolerance and below eps |x| K_ii's bound (with K_ii <= 1e5
    N/m for this film: 10 eps 0.2 m 1e5 N/m = 4.4e-11 N)."""
    model, p = _straight_tube(8e-3)
    ref = solve_static(model, [p])
    tight = solve_static(model, [p], force_tol_N=1e-30, max_iter=100)
    default_tol = 1e-9 * p * float(np.max(model.node_area_m2))
    assert ref.converged and ref.residual_N < default_tol
    assert tight.converged, f"stopped after {tight.iterations} iterations, residual {tight.residual_N:.3g} N"
    assert tight.iterations <= ref.iterations + 5
    assert tight.residual_N < min(default_tol, 10 * np.finfo(float).eps * 0.2 * 1e5)
    assert abs(tight.volumes_m3[0] / ref.volumes_m3[0] - 1.0) < 1e-12
