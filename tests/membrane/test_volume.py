"""Enclosed-volume functional: exact on closed meshes, gradient/Hessian vs finite differences."""

import math

import numpy as np

from seadeploy.physics.inflation.membrane.mesh import mesh_cylinder_closed, mesh_octahedron_sphere
from seadeploy.physics.inflation.membrane.volume import (
    add_pressure_hessian,
    group_centroids,
    group_volume_grads,
    group_volumes,
)


def _vol(x, tris, origin=None):
    g = np.zeros(len(tris), np.int64)
    o = np.zeros((1, 3)) if origin is None else np.asarray(origin, float).reshape(1, 3)
    v = np.zeros(1)
    group_volumes(x, tris, g, o, v)
    return v[0]


def test_prism_volume_exact():
    """Closed polygonal prism: V = n/2 R^2 sin(2 pi / n) L exactly (to 1e-12 relative)."""
    R, L = 9.5e-3, 0.05
    m = mesh_cylinder_closed(R, L, R / 6)
    n = int(round(2 * math.pi * R / (R / 6)))
    exact = 0.5 * n * R**2 * math.sin(2 * math.pi / n) * L
    c = np.zeros((1, 3))
    group_centroids(m.rest_m, m.triangles, np.zeros(len(m.triangles), np.int64), 1, c)
    assert abs(_vol(m.rest_m, m.triangles, c) / exact - 1) < 1e-12


def test_volume_exact_far_from_origin():
    """4.5 km from the origin, the centroid-based volume equals the exact (rational-arithmetic)
    volume of the same float coordinates to 1e-12 relative; about the origin it does not."""
    from fractions import Fraction

    m = mesh_octahedron_sphere(0.01, 2)
    x = m.rest_m + np.array([1234.0, -777.0, -4500.0])
    X = [[Fraction(float(v)) for v in row] for row in x]
    exact = Fraction(0)
    for a, b, c in m.triangles:
        p, q, r = X[a], X[b], X[c]
        exact += (p[0] * (q[1] * r[2] - q[2] * r[1]) + p[1] * (q[2] * r[0] - q[0] * r[2])
                  + p[2] * (q[0] * r[1] - q[1] * r[0])) / 6
    exact = float(exact)
    c = np.zeros((1, 3))
    group_centroids(x, m.triangles, np.zeros(len(m.triangles), np.int64), 1, c)
    assert abs(_vol(x, m.triangles, c) / exact - 1) < 1e-12
    assert abs(_vol(x, m.triangles) / exact - 1) > 1e-9


def test_volume_gradient_and_hessian_fd():
    """dV/dx and d2V/dx2 match central differences on a perturbed closed mesh."""
    rng = np.random.default_rng(1)
    m = mesh_octahedron_sphere(1.0, 1)
    x = m.rest_m + 0.05 * rng.normal(size=m.rest_m.shape)
    tris = m.triangles
    grp = np.zeros(len(tris), np.int64)
    o = np.zeros((1, 3))
    g = np.zeros_like(x)
    group_volume_grads(x, tris, grp, o, np.ones(1), g)
    hv = np.zeros((len(tris), 9, 9))
    add_pressure_hessian(x, tris, grp, o, np.ones(1), hv)
    n = x.size
    Hd = np.zeros((n, n))
    for e, t in enumerate(tris):
        idx = (3 * t[:, None] + np.arange(3)).ravel()
        Hd[np.ix_(idx, idx)] += hv[e]
    h = 1e-6
    for k in range(n):
        xp, xm = x.copy(), x.copy()
        xp.flat[k] += h
        xm.flat[k] -= h
        assert abs((_vol(xp, tris) - _vol(xm, tris)) / (2 * h) - g.flat[k]) < 1e-9
        gp = np.zeros_like(x)
        gm = np.zeros_like(x)
        group_volume_grads(xp, tris, grp, o, np.ones(1), gp)
        group_volume_grads(xm, tris, grp, o, np.ones(1), gm)
        assert np.abs((gp - gm).ravel() / (2 * h) - Hd[:, k]).max() < 1e-8


def test_each_group_gradient_and_first_moment():
    """Two closed spheres as two groups: ``group_volume_grads_each`` holds each group's own
    gradient; the hydrostatic kernel's energy is ``c V (z_c - o_z)`` (a sphere symmetric about
    its centre z_c) and its gradient matches central differences."""
    from seadeploy.physics.inflation.membrane.effects.fluid_terms import hydrostatic_kernel
    from seadeploy.physics.inflation.membrane.volume import group_volume_grads_each, group_z_moments

    m = mesh_octahedron_sphere(0.5, 2)
    nn = len(m.rest_m)
    x = np.vstack([m.rest_m + [0.0, 0.0, 2.0], m.rest_m + [3.0, 0.0, -1.0]])
    tris = np.vstack([m.triangles, m.triangles + nn])
    grp = np.repeat(np.arange(2, dtype=np.int64), len(m.triangles))
    o = np.array([[0.1, -0.2, 1.7], [3.0, 0.4, -0.5]])
    each = np.zeros((2, 2 * nn, 3))
    group_volume_grads_each(x, tris, grp, o, each)
    for k in range(2):
        gk = np.zeros_like(x)
        group_volume_grads(x, tris, grp, o, np.eye(2)[k], gk)
        assert np.array_equal(each[k], gk)
    v = np.zeros(2)
    group_volumes(x, tris, grp, o, v)
    zm = np.zeros(2)
    group_z_moments(x, tris, grp, o, zm)
    np.testing.assert_allclose(zm, v * np.array([2.0 - 1.7, -1.0 + 0.5]), rtol=1e-12)
    coeff = np.array([9.81e3, -2.0e3])
    g = np.zeros_like(x)
    e = hydrostatic_kernel(x, tris, grp, o, coeff, g)
    assert abs(e - float(coeff @ zm)) < 1e-12 * abs(float(coeff @ zm)) + 1e-15
    rng = np.random.default_rng(3)
    xr = x + 0.02 * rng.normal(size=x.shape)
    g = np.zeros_like(x)
    hydrostatic_kernel(xr, tris, grp, o, coeff, g)
    h = 1e-6
    for k in rng.choice(x.size, 40, replace=False):
        xp, xm = xr.copy(), xr.copy()
        xp.flat[k] += h
        xm.flat[k] -= h
        z = np.zeros_like(x)
        fd = (hydrostatic_kernel(xp, tris, grp, o, coeff, z)
              - hydrostatic_kernel(xm, tris, grp, o, coeff, z)) / (2 * h)
        assert abs(fd - g.flat[k]) < 1e-6 * np.abs(g).max()


def test_hydrostatic_hessian_matches_gradient_differences():
    """The hydrostatic load's tangent (:func:`hydrostatic_hessian`, 9 x 9 blocks per triangle)
    against central differences of its gradient, on a distorted two-group surface away from
    its origins, each group its own coefficient (the tangent the Newton matrix carries when a
    scene names the effect; without it an air-filled tube's Newton steps are not Newton's)."""
    from seadeploy.physics.inflation.membrane.effects.fluid_terms import (
        hydrostatic_hessian,
        hydrostatic_kernel,
    )

    m = mesh_octahedron_sphere(0.5, 1)
    nn = len(m.rest_m)
    rng = np.random.default_rng(11)
    x = np.vstack([m.rest_m + [0.0, 0.0, 2.0], m.rest_m + [3.0, 0.0, -1.0]])
    x = x + 0.05 * rng.normal(size=x.shape)
    tris = np.vstack([m.triangles, m.triangles + nn])
    grp = np.repeat(np.arange(2, dtype=np.int64), len(m.triangles))
    o = np.array([[0.1, -0.2, 1.7], [3.0, 0.4, -0.5]])
    coeff = np.array([9.81e3, -2.0e3])
    hv = np.zeros((len(tris), 9, 9))
    hydrostatic_hessian(x, tris, grp, o, coeff, hv)
    for e in range(len(tris)):
        np.testing.assert_allclose(hv[e], hv[e].T, atol=1e-12 * np.abs(hv).max())
    n = x.size
    H = np.zeros((n, n))
    dof = (3 * tris[:, :, None] + np.arange(3)).reshape(len(tris), 9)
    for e in range(len(tris)):
        H[np.ix_(dof[e], dof[e])] += hv[e]
    h = 1e-6
    for k in range(n):
        xp, xm = x.copy(), x.copy()
        xp.flat[k] += h
        xm.flat[k] -= h
        gp, gm = np.zeros_like(x), np.zeros_like(x)
        hydrostatic_kernel(xp, tris, grp, o, coeff, gp)
        hydrostatic_kernel(xm, tris, grp, o, coeff, gm)
        fd = (gp - gm).ravel() / (2 * h)
        assert np.abs(fd - H[:, k]).max() < 1e-6 * np.abs(H).max()
    # a group with coefficient 0 adds nothing
    hv0 = np.zeros_like(hv)
    hydrostatic_hessian(x, tris, grp, o, np.array([0.0, -2.0e3]), hv0)
    assert not hv0[grp == 0].any() and np.array_equal(hv0[grp == 1], hv[grp == 1])
