"""The tube frame of InflationResult.sensor_positions_m: rigid sets in order along the tube, origin
at the inlet end, x along the tube, y to its left, z up; and their placement in the world."""

import math

import numpy as np
import pytest

from seadeploy.capsule.lifecycle import place_sensors
from seadeploy.payload.capsule import CapsuleSpec
from seadeploy.physics.inflation.membrane.mesh import mesh_bladder


def test_flat_bladder_sets_sit_at_the_inlet_ties_and_far_end():
    segs = (0.05, 0.07, 0.07)
    mesh = mesh_bladder(0.0287, segs, 6e-3, fold=False)
    assert list(mesh.node_sets) == ["inlet_end", "tie_1", "tie_2", "far_end"]
    # unfolded rest state: the sets' centroids lie on the centre line at the rest arc lengths
    pos = np.array(mesh.set_positions(mesh.rest_m))
    expect = np.c_[np.cumsum((0.0,) + segs), np.zeros(4), np.zeros(4)]
    assert np.allclose(pos, expect, atol=1e-12)


def test_folded_bladder_sets_follow_the_z_fold():
    """In the packed Z-fold the far end of 3 segments lies back above the inlet chamber's far half."""
    segs = (0.05, 0.07, 0.07)
    mesh = mesh_bladder(0.0287, segs, 6e-3, fold=True, layer_gap_m=1e-3)
    pos = np.array(mesh.set_positions(mesh.x0_m))
    assert np.allclose(pos[0], 0.0)
    # segment 2 runs back (-x) from the first tie, segment 3 forward again: far end at 0.05 - 0.07 + 0.07
    assert pos[3][0] == pytest.approx(0.05, abs=2e-3)
    assert 0.0 < pos[1][2] < pos[2][2] < pos[3][2] + 1e-12  # stacked upward
    assert np.allclose(pos[:, 1], 0.0, atol=1e-12)


def test_place_sensors_maps_the_tube_frame_to_the_world():
    cap = CapsuleSpec(sensors=[{"kind": "hydrophone", "along_tube_m": a} for a in (0.0, 0.03, 0.05, 0.09, 0.15, 0.19)])
    assert len(cap.sensors) == 6
    segs = cap.tube.segments_m()
    s = np.cumsum((0.0,) + segs)
    # a tube bent to its left by 90 degrees after the first tie, lifted 1 cm at its end
    sets = [[0.0, 0.0, 0.0], [s[1], 0.0, 0.0], [s[1], s[2] - s[1], 0.0], [s[1], s[3] - s[1], 0.01]]
    base = [100.0, 200.0, -1000.0]
    out = np.array(place_sensors(cap, sets, base, 90.0))  # heading east: the tube's left is north
    for sens, p in zip(cap.sensors, out):
        a = sens.along_tube_m
        if a <= s[1]:
            local = (a, 0.0, 0.0)
        else:  # on the bent part, by rest arc length
            f = np.interp(a, s, [0.0, 0.0, s[2] - s[1], s[3] - s[1]])
            z = np.interp(a, s, [0.0, 0.0, 0.0, 0.01])
            local = (s[1], f, z)
        expect = [base[0] + local[0], base[1] + local[1], base[2] + local[2]]
        assert np.allclose(p, expect, atol=1e-12), (a, p, expect)
    # heading north: x along north, the left is west
    out_n = np.array(place_sensors(cap, sets, base, 0.0))
    assert np.allclose(out_n[:, 0] - base[0], -(out[:, 1] - base[1]), atol=1e-12)
    assert np.allclose(out_n[:, 1] - base[1], out[:, 0] - base[0], atol=1e-12)
    assert math.isfinite(out.sum())
