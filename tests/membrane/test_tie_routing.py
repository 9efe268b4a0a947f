"""The seed's angle-threshold routing (Ch. 5): a fold tie also releases once the fold before it
has opened, i.e. once the two segments between the ties lie within the threshold of a straight
line, whatever the pressure behind it."""

import numpy as np
import pytest

from seadeploy.physics.inflation.membrane.spec import InflationMembraneSpec

from .test_dynamics import ES, _mesh, _run


def test_fold_angles_of_the_flat_and_the_z_folded_tube():
    """Straight (the flat rest state): 0 deg at every tie; the packed Z-fold: folded back (the
    chords between the rigid sets make 180 deg less the layer gap's small tilt)."""
    flat = _mesh(segments=(0.02, 0.02, 0.02), fold=False)
    assert np.allclose(flat.fold_angles_deg(flat.rest_m), 0.0, atol=1e-6)
    folded = _mesh(segments=(0.02, 0.02, 0.02), fold=True)
    assert np.all(folded.fold_angles_deg(folded.x0_m) > 170.0)
    # a right angle at the first tie: everything beyond it carried from +s onto +y (the chords
    # between the rigid sets' centroids then run along s, y, y)
    x = flat.rest_m.copy()
    t = float(np.mean(x[flat.node_sets["tie_1"], 0]))
    beyond = x[:, 0] > t + 1e-12
    x[beyond, 1] += x[beyond, 0] - t
    x[beyond, 0] = t
    ang = flat.fold_angles_deg(x)
    assert abs(ang[0] - 90.0) < 1.0 and abs(ang[1]) < 1e-6


def test_angle_threshold_releases_the_next_tie_once_the_fold_before_it_is_open():
    """A straight three-chamber tube: with a 20 deg threshold the second tie lets go one hold time
    after the first (the fold between them is open from the start), without it only once the
    second chamber has filled to the release pressure."""
    mesh = _mesh(segments=(0.02, 0.02, 0.02), fold=False)
    times = {}
    for ang in (None, 20.0):
        spec = InflationMembraneSpec(element_size_m=ES, tie_release_angle_deg=ang,
                                     stop_when_deployed=False)
        r = _run(mesh, t_end_s=2.5, spec=spec)
        assert r.failure is None, r.failure
        assert len(r.tie_release_times_s) == 2 and r.mass_balance_rel_error < 1e-9
        times[ang] = r.tie_release_times_s
    assert times[None][0] == pytest.approx(times[20.0][0])  # the first tie: pressure only
    hold = InflationMembraneSpec().tie_release_hold_s
    assert times[20.0][1] - times[20.0][0] < hold + 0.05
    assert times[None][1] - times[None][0] > 10 * hold


def test_angle_threshold_is_validated():
    with pytest.raises(ValueError, match="tie_release_angle_deg"):
        InflationMembraneSpec(tie_release_angle_deg=200.0)
