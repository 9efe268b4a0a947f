"""Enclosed volume of each control volume, its gradient and Hessian (numba kernels).

For a closed, outward-oriented triangulated surface the enclosed volume is
exactly ``V = 1/6 sum (x1 x x2) . x3`` (seed eqs. 2.1-2.6 via the divergence
theorem; for flat triangles no quadrature error). Coordinates are taken about
the chamber centroid ``o`` (constant for differentiation: ``V`` does not depend
on it for a closed surface) so that large absolute positions do not cost
digits -- with K = 2.2 GPa a relative volume error of 1e-6 is 2.2 kPa.

``dV/dx1 = (x2 x x3) / 6`` (cyclic); ``d2V/dxa dxb = -[xc]x / 6`` for (a, b, c)
cyclic, zero diagonal blocks. The first moment ``int z dV`` (for the net
hydrostatic load) sums tetrahedron volumes times their centroid height.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["chamber_volumes", "group_centroids", "group_volumes", "group_volume_grads",
           "group_volume_grads_each", "add_pressure_hessian",
           "group_z_moments"]


@njit(cache=True)
def group_centroids(x, tris, tri_group, n_groups, out):
    """Mean of triangle centroids per group into ``out`` (n_groups, 3)."""
    cnt = np.zeros(n_groups)
    out[:] = 0.0
    for e in range(tris.shape[0]):
        g = tri_group[e]
        if g < 0:
            continue
        cnt[g] += 1.0
        for k in range(3):
            for i in range(3):
                out[g, i] += x[tris[e, k], i] / 3.0
    for g in range(n_groups):
        if cnt[g] > 0:
            for i in range(3):
                out[g, i] /= cnt[g]


@njit(cache=True)
def _tet_volume(a0, a1, a2, b0, b1, b2, c0, c1, c2):
    """Signed volume of the tetrahedron (origin, a, b, c): (a . (b x c)) / 6."""
    return (a0 * (b1 * c2 - b2 * c1) + a1 * (b2 * c0 - b0 * c2) + a2 * (b0 * c1 - b1 * c0)) / 6.0


@njit(cache=True)
def _corners(x, tris, e, o):
    """The three corners of triangle e about the point o, as nine scalars (no temporaries:
    an array per corner costs more than the arithmetic)."""
    i, j, k = tris[e, 0], tris[e, 1], tris[e, 2]
    return (x[i, 0] - o[0], x[i, 1] - o[1], x[i, 2] - o[2],
            x[j, 0] - o[0], x[j, 1] - o[1], x[j, 2] - o[2],
            x[k, 0] - o[0], x[k, 1] - o[1], x[k, 2] - o[2])


@njit(cache=True)
def group_volumes(x, tris, tri_group, origin, out):
    """Enclosed volume of each group (about ``origin[g]``) into ``out``."""
    out[:] = 0.0
    for e in range(tris.shape[0]):
        g = tri_group[e]
        if g < 0:
            continue
        a0, a1, a2, b0, b1, b2, c0, c1, c2 = _corners(x, tris, e, origin[g])
        out[g] += _tet_volume(a0, a1, a2, b0, b1, b2, c0, c1, c2)


@njit(cache=True)
def _add_cross(out, n, a0, a1, a2, b0, b1, b2, s):
    """``out[n] += s (a x b)``."""
    out[n, 0] += s * (a1 * b2 - a2 * b1)
    out[n, 1] += s * (a2 * b0 - a0 * b2)
    out[n, 2] += s * (a0 * b1 - a1 * b0)


@njit(cache=True)
def group_volume_grads(x, tris, tri_group, origin, scale, gnode):
    """Accumulate ``scale[g] * dV_g/dx`` into node array ``gnode`` (n, 3)."""
    for e in range(tris.shape[0]):
        g = tri_group[e]
        if g < 0 or scale[g] == 0.0:
            continue
        s = scale[g] / 6.0
        a0, a1, a2, b0, b1, b2, c0, c1, c2 = _corners(x, tris, e, origin[g])
        _add_cross(gnode, tris[e, 0], b0, b1, b2, c0, c1, c2, s)
        _add_cross(gnode, tris[e, 1], c0, c1, c2, a0, a1, a2, s)
        _add_cross(gnode, tris[e, 2], a0, a1, a2, b0, b1, b2, s)


@njit(cache=True)
def group_volume_grads_each(x, tris, tri_group, origin, out):
    """``dV_g/dx`` of every group at once into ``out`` (n_groups, n, 3; zeroed here), for the
    bordering rows and columns of the Newton matrix."""
    out[:] = 0.0
    s = 1.0 / 6.0
    for e in range(tris.shape[0]):
        g = tri_group[e]
        if g < 0:
            continue
        a0, a1, a2, b0, b1, b2, c0, c1, c2 = _corners(x, tris, e, origin[g])
        og = out[g]
        _add_cross(og, tris[e, 0], b0, b1, b2, c0, c1, c2, s)
        _add_cross(og, tris[e, 1], c0, c1, c2, a0, a1, a2, s)
        _add_cross(og, tris[e, 2], a0, a1, a2, b0, b1, b2, s)


@njit(cache=True, inline="always")
def _add_volume_hessian(H, x, tris, e, o, s):
    """Add ``6 s`` times the Hessian of the volume of the tetrahedron (o, triangle e) to the
    9 x 9 block ``H`` (callers pass their scale over 6)."""
    for a in range(3):
        b = (a + 1) % 3
        nc = tris[e, (a + 2) % 3]
        # block (a, b) = -s [xc]x ; block (b, a) = +s [xc]x
        # [v]x = [[0, -v2, v1], [v2, 0, -v0], [-v1, v0, 0]]
        m01, m02, m12 = -(x[nc, 2] - o[2]), x[nc, 1] - o[1], -(x[nc, 0] - o[0])
        ra, rb = 3 * a, 3 * b
        H[ra + 0, rb + 1] += -s * m01
        H[ra + 0, rb + 2] += -s * m02
        H[ra + 1, rb + 2] += -s * m12
        H[ra + 1, rb + 0] += s * m01
        H[ra + 2, rb + 0] += s * m02
        H[ra + 2, rb + 1] += s * m12
        H[rb + 1, ra + 0] += -s * m01
        H[rb + 2, ra + 0] += -s * m02
        H[rb + 2, ra + 1] += -s * m12
        H[rb + 0, ra + 1] += s * m01
        H[rb + 0, ra + 2] += s * m02
        H[rb + 1, ra + 2] += s * m12


@njit(cache=True)
def add_pressure_hessian(x, tris, tri_group, origin, scale, hv):
    """Add ``scale[g] * d2V_g/dx2`` to each element block ``hv[e]`` (9x9)."""
    for e in range(tris.shape[0]):
        g = tri_group[e]
        if g < 0 or scale[g] == 0.0:
            continue
        _add_volume_hessian(hv[e], x, tris, e, origin[g], scale[g] / 6.0)


@njit(cache=True)
def group_z_moments(x, tris, tri_group, origin, out):
    """First moment ``int (z - o_z) dV`` of each group (tetrahedra about the origin)."""
    out[:] = 0.0
    for e in range(tris.shape[0]):
        g = tri_group[e]
        if g < 0:
            continue
        a0, a1, a2, b0, b1, b2, c0, c1, c2 = _corners(x, tris, e, origin[g])
        v = _tet_volume(a0, a1, a2, b0, b1, b2, c0, c1, c2)
        out[g] += v * (a2 + b2 + c2) / 4.0


def chamber_volumes(mesh, x: np.ndarray) -> np.ndarray:
    """Volume of each chamber of ``mesh`` at ``x``: its own triangles' about their centroid
    (exact while its ties hold; an approximation of a chamber's share of a merged group after
    its tie released)."""
    nch = max(mesh.n_chambers, 1)
    o = np.zeros((nch, 3))
    tri_ch = np.maximum(mesh.chamber, 0).astype(np.int64)
    group_centroids(x, mesh.triangles, tri_ch, nch, o)
    v = np.zeros(nch)
    group_volumes(x, mesh.triangles, tri_ch, o, v)
    return v
