"""Proximity kernels of the barrier contact against brute force and closed forms: exact
point-triangle and segment-segment distances, the envelope-theorem gradient, the log barrier's
derivatives, ACCD's conservative time of impact, and the broad phase against all pairs."""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from seadeploy.physics.inflation.membrane.effects.barrier import barrier
from seadeploy.physics.inflation.membrane.proximity import (
    EE,
    PT,
    accd_pair,
    box_pairs,
    mesh_edges,
    pair_geometry,
)

coord = st.floats(-1.0, 1.0, allow_nan=False)
pts = st.lists(st.tuples(coord, coord, coord), min_size=4, max_size=4)


def _proper(X, kind):
    """Mesh primitives are never degenerate: triangles with area, edges with length."""
    if kind == PT:
        return np.linalg.norm(np.cross(X[2] - X[1], X[3] - X[1])) > 1e-3
    return min(np.linalg.norm(X[1] - X[0]), np.linalg.norm(X[3] - X[2])) > 1e-3


def _geometry(P, kind):
    """A proper pair's positions, distance, weights and unit separation."""
    X = np.asarray(P, float)
    assume(_proper(X, kind))
    w, nrm = np.empty(4), np.empty(3)
    return X, pair_geometry(X, np.arange(4), kind, w, nrm, np.empty((4, 3))), w, nrm


def _brute(X, kind, n=121):
    """Smallest distance over a fine grid of the two primitives' parameters."""
    u = np.linspace(0.0, 1.0, n)
    if kind == PT:
        a, b = np.meshgrid(u, u, indexing="ij")
        keep = a + b <= 1.0
        a, b = a[keep], b[keep]
        q = X[1] + a[:, None] * (X[2] - X[1]) + b[:, None] * (X[3] - X[1])
        return float(np.min(np.linalg.norm(q - X[0], axis=1)))
    s, t = np.meshgrid(u, u, indexing="ij")
    p = X[0] + s.ravel()[:, None] * (X[1] - X[0])
    q = X[2] + t.ravel()[:, None] * (X[3] - X[2])
    return float(np.min(np.linalg.norm(p - q, axis=1)))


@settings(max_examples=60, deadline=None)
@given(pts, st.sampled_from([PT, EE]))
def test_distance_is_the_minimum_over_the_primitives(P, kind):
    X, d, w, nrm = _geometry(P, kind)
    brute = _brute(X, kind)
    # exact minimum: never above the grid's, and within the grid's resolution of it
    assert d <= brute + 1e-12
    span = max(np.ptp(X, axis=0).max(), 1e-9)
    assert brute - d <= 0.03 * span
    r = w @ X
    assert math.isclose(np.linalg.norm(r), d, rel_tol=1e-12, abs_tol=1e-15)
    assert abs(np.sum(w)) < 1e-12  # a difference of two points on the primitives


def test_point_over_a_triangle_and_skew_edges_closed_forms():
    X = np.array([[0.2, 0.3, 0.7], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    w, nrm = np.empty(4), np.empty(3)
    assert pair_geometry(X, np.arange(4), PT, w, nrm, np.empty((4, 3))) == pytest.approx(0.7, rel=1e-14)
    assert np.allclose(w, [1.0, -0.5, -0.2, -0.3]) and np.allclose(nrm, [0, 0, 1])
    X = np.array([[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, -1.0, 0.25], [0.5, 1.0, 0.25]])
    assert pair_geometry(X, np.arange(4), EE, w, nrm, np.empty((4, 3))) == pytest.approx(0.25, rel=1e-14)
    assert np.allclose(w, [0.25, 0.75, -0.5, -0.5]) and np.allclose(nrm, [0, 0, -1])


@settings(max_examples=40, deadline=None)
@given(pts, st.sampled_from([PT, EE]))
def test_distance_gradient_is_the_weighted_normal(P, kind):
    """d|r|/dx_a = w_a n (closest points fixed: envelope theorem) against central differences."""
    X, d, w, nrm = _geometry(P, kind)
    if d < 1e-3:
        return
    eps = 1e-7
    grad = np.outer(w, nrm)
    fd = np.zeros((4, 3))
    for a in range(4):
        for i in range(3):
            Xp, Xm = X.copy(), X.copy()
            Xp[a, i] += eps
            Xm[a, i] -= eps
            fd[a, i] = (pair_geometry(Xp, np.arange(4), kind, w, nrm, np.empty((4, 3)))
                        - pair_geometry(Xm, np.arange(4), kind, w, nrm, np.empty((4, 3)))) / (2 * eps)
    # kinks where the closest feature switches are measure-zero; allow the odd example
    assert np.max(np.abs(fd - grad)) < 1e-5 or np.linalg.matrix_rank(np.diff(X, axis=0)) < 3


def test_barrier_derivatives_and_limits():
    dhat, kappa = 1e-4, 3.0
    for d in (1e-6, 2e-5, 5e-5, 9.9e-5):
        e, de, d2e = barrier(d, dhat, kappa)
        h = 1e-10
        assert de == pytest.approx((barrier(d + h, dhat, kappa)[0] - barrier(d - h, dhat, kappa)[0])
                                   / (2 * h), rel=1e-5)
        assert d2e == pytest.approx((barrier(d + h, dhat, kappa)[1] - barrier(d - h, dhat, kappa)[1])
                                    / (2 * h), rel=1e-5)
        assert e > 0 and de < 0 and d2e > 0
    assert barrier(dhat, dhat, kappa) == (0.0, 0.0, 0.0)
    assert barrier(0.0, dhat, kappa)[0] == math.inf
    # C1 at dhat: the force vanishes there
    assert abs(barrier(dhat * (1 - 1e-9), dhat, kappa)[1]) < 1e-12


def test_accd_is_conservative_for_a_point_falling_on_a_triangle():
    """Point 1 m above a triangle moving 2 m down: true impact at t = 0.5. ACCD stops before it,
    with the point still above the plane, and no further than it must (s = 0.1)."""
    X = np.array([[0.2, 0.2, 1.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    D = np.zeros((4, 3))
    D[0, 2] = -2.0
    t = accd_pair(X, D, PT, 0.1, 1.0)
    assert 0.5 * 0.85 < t < 0.5
    # a motion that misses returns the bound
    D2 = np.zeros((4, 3))
    D2[0, 2] = 0.4
    assert accd_pair(X, D2, PT, 0.1, 1.0) == 1.0
    # two crossing edges: impact when the upper edge reaches z = 0 at t = 0.25
    E = np.array([[-1.0, 0.0, 0.5], [1.0, 0.0, 0.5], [0.0, -1.0, 0.0], [0.0, 1.0, 0.0]])
    DE = np.zeros((4, 3))
    DE[:2, 2] = -2.0
    t = accd_pair(E, DE, EE, 0.1, 1.0)
    assert 0.25 * 0.85 < t < 0.25


def test_broad_phase_finds_every_overlapping_pair():
    rng = np.random.default_rng(3)
    lo = rng.uniform(0, 1, (300, 3))
    hi = lo + rng.uniform(0.0, 0.08, (300, 3))
    out = np.zeros((20000, 2), np.int64)
    n = box_pairs(lo, hi, lo, hi, True, out)
    got = {tuple(p) for p in out[:n]}
    ov = np.all((lo[:, None] <= hi[None]) & (lo[None] <= hi[:, None]), axis=2)
    want = {(a, b) for a, b in zip(*np.nonzero(np.triu(ov, 1)))}
    assert got == want
    # capacity overflow is counted, not stored
    assert box_pairs(lo, hi, lo, hi, True, np.zeros((1, 2), np.int64)) == n


def test_mesh_edges_of_two_triangles():
    edges, lay = mesh_edges(np.array([[0, 1, 2], [2, 1, 3]]), np.array([0, 1]))
    assert len(edges) == 5
    shared = np.flatnonzero((edges[:, 0] == 1) & (edges[:, 1] == 2))[0]
    assert sorted(lay[shared]) == [0, 1]
