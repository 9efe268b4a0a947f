"""Proximity queries between mesh primitives: exact point-triangle and edge-edge
distances, a hash-grid broad phase over boxes, and additive continuous collision
detection (ACCD: Li, Kaufman, Kavan, Sifakis, Panozzo, "Codimensional Incremental
Potential Contact", SIGGRAPH 2021, Algorithm 1).

A *pair* is four nodes and four weights: its separation vector is
``r = sum_a w_a x_a`` (point-triangle: nodes (p, t0, t1, t2), weights
(1, -b0, -b1, -b2) with b the barycentric coordinates of the point of the triangle
closest to p; edge-edge: nodes (a0, a1, b0, b1), weights (1-s, s, -(1-t), -t) with
s, t the closest points' parameters). Its distance is ``|r|`` and, the closest
point being a minimiser, ``d|r|/dx_a = w_a r/|r|`` (envelope theorem): the
gradient needs no derivative of the closest-point parameters.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["closest_point_triangle", "closest_segment_segment", "pair_geometry", "box_pairs",
           "mesh_edges", "accd_pair", "accd_scratch", "cell_key", "hash_cells", "PT", "EE"]

PT = 0
EE = 1
_P1, _P2, _P3 = 73856093, 19349663, 83492791


@njit(cache=True)
def _dot(X, i, j, k, l):
    """(X[i] - X[j]) . (X[k] - X[l]) without temporaries."""
    return ((X[i, 0] - X[j, 0]) * (X[k, 0] - X[l, 0]) + (X[i, 1] - X[j, 1]) * (X[k, 1] - X[l, 1])
            + (X[i, 2] - X[j, 2]) * (X[k, 2] - X[l, 2]))


@njit(cache=True)
def closest_point_triangle(X):
    """Barycentric coordinates (u, v, w) of the point of triangle X[1] X[2] X[3] closest to
    X[0] (Ericson, Real-Time Collision Detection, 5.1.5: Voronoi regions, exact on edges and
    vertices)."""
    # a = X1, b = X2, c = X3, p = X0
    d1 = _dot(X, 2, 1, 0, 1)
    d2 = _dot(X, 3, 1, 0, 1)
    if d1 <= 0.0 and d2 <= 0.0:
        return 1.0, 0.0, 0.0
    d3 = _dot(X, 2, 1, 0, 2)
    d4 = _dot(X, 3, 1, 0, 2)
    if d3 >= 0.0 and d4 <= d3:
        return 0.0, 1.0, 0.0
    vc = d1 * d4 - d3 * d2
    if vc <= 0.0 and d1 >= 0.0 and d3 <= 0.0:
        v = d1 / (d1 - d3) if d1 > d3 else 0.0
        return 1.0 - v, v, 0.0
    d5 = _dot(X, 2, 1, 0, 3)
    d6 = _dot(X, 3, 1, 0, 3)
    if d6 >= 0.0 and d5 <= d6:
        return 0.0, 0.0, 1.0
    vb = d5 * d2 - d1 * d6
    if vb <= 0.0 and d2 >= 0.0 and d6 <= 0.0:
        w = d2 / (d2 - d6) if d2 > d6 else 0.0
        return 1.0 - w, 0.0, w
    va = d3 * d6 - d5 * d4
    if va <= 0.0 and (d4 - d3) >= 0.0 and (d5 - d6) >= 0.0:
        s = (d4 - d3) + (d5 - d6)
        w = (d4 - d3) / s if s > 0.0 else 0.0
        return 0.0, 1.0 - w, w
    tot = va + vb + vc
    if tot <= 0.0:  # degenerate (zero-area) triangle: its first vertex
        return 1.0, 0.0, 0.0
    den = 1.0 / tot
    v = vb * den
    w = vc * den
    return 1.0 - v - w, v, w


@njit(cache=True)
def _clamp01(a):
    return 0.0 if a < 0.0 else (1.0 if a > 1.0 else a)


@njit(cache=True)
def closest_segment_segment(X):
    """Parameters (s, t) of the closest points X0 + s (X1 - X0), X2 + t (X3 - X2) of two
    segments (Ericson 5.1.9; parallel segments get one of their closest pairs)."""
    a = _dot(X, 1, 0, 1, 0)
    e = _dot(X, 3, 2, 3, 2)
    f = _dot(X, 3, 2, 0, 2)
    tiny = 1e-30
    if a <= tiny and e <= tiny:
        return 0.0, 0.0
    if a <= tiny:
        return 0.0, _clamp01(f / e)
    c = _dot(X, 1, 0, 0, 2)
    if e <= tiny:
        return _clamp01(-c / a), 0.0
    b = _dot(X, 1, 0, 3, 2)
    den = a * e - b * b
    s = _clamp01((b * f - c * e) / den) if den > 1e-14 * a * e else 0.0
    t = (b * s + f) / e
    if t < 0.0:
        t = 0.0
        s = _clamp01(-c / a)
    elif t > 1.0:
        t = 1.0
        s = _clamp01((b - c) / a)
    return s, t


@njit(cache=True, inline="always")
def _pair_weights(X, kind, w):
    """Closest-point weights of the pair at local positions X (4, 3) into w (4,)."""
    if kind == PT:
        u, v, ww = closest_point_triangle(X)
        w[0] = 1.0
        w[1] = -u
        w[2] = -v
        w[3] = -ww
    else:
        s, t = closest_segment_segment(X)
        w[0] = 1.0 - s
        w[1] = s
        w[2] = t - 1.0
        w[3] = -t


@njit(cache=True, inline="always")
def _local_distance(X, kind, w):
    _pair_weights(X, kind, w)
    r0 = w[0] * X[0, 0] + w[1] * X[1, 0] + w[2] * X[2, 0] + w[3] * X[3, 0]
    r1 = w[0] * X[0, 1] + w[1] * X[1, 1] + w[2] * X[2, 1] + w[3] * X[3, 1]
    r2 = w[0] * X[0, 2] + w[1] * X[1, 2] + w[2] * X[2, 2] + w[3] * X[3, 2]
    return math.sqrt(r0 * r0 + r1 * r1 + r2 * r2), r0, r1, r2


# pair_geometry and the two above are inlined into the barrier's and CCD's loops: a call that
# takes the scratch arrays cost ~45 ns more per pair than the same code inlined (122 against
# 77 ns on the seed tube's pairs); the closest-point functions stay calls (no gain inlined,
# and each inlined copy adds to numba's compile)
@njit(cache=True, inline="always")
def pair_geometry(x, nodes, kind, w, nrm, X):
    """Distance of one pair at positions ``x``; writes its weights ``w`` (4,) and the unit
    separation ``nrm`` (3,) (from the second primitive towards the first; zero if touching).
    ``X`` (4, 3) is scratch."""
    for a in range(4):
        for i in range(3):
            X[a, i] = x[nodes[a], i]
    d, r0, r1, r2 = _local_distance(X, kind, w)
    if d > 0.0:
        nrm[0] = r0 / d
        nrm[1] = r1 / d
        nrm[2] = r2 / d
    else:
        nrm[0] = nrm[1] = nrm[2] = 0.0
    return d


@njit(cache=True)
def accd_pair(X, D, kind, s, t_max):
    """Additive CCD of one pair moving linearly from ``X`` (4, 3) by ``D`` (4, 3) over
    t in [0, t_max]: a conservative time of impact (the pair's distance stays above
    ``s`` times its starting distance up to it), or ``t_max`` when it does not close."""
    return accd_scratch(X, D.copy(), kind, s, t_max, np.empty((4, 3)), np.empty(4))


@njit(cache=True)
def accd_scratch(X, D, kind, s, t_max, Xt, w):
    """:func:`accd_pair` with scratch ``Xt`` (4, 3), ``w`` (4,); overwrites ``D``."""
    for i in range(3):
        mean = 0.25 * (D[0, i] + D[1, i] + D[2, i] + D[3, i])
        for a in range(4):
            D[a, i] -= mean
    l0 = math.sqrt(D[0, 0] ** 2 + D[0, 1] ** 2 + D[0, 2] ** 2)
    l1 = math.sqrt(D[1, 0] ** 2 + D[1, 1] ** 2 + D[1, 2] ** 2)
    l2 = math.sqrt(D[2, 0] ** 2 + D[2, 1] ** 2 + D[2, 2] ** 2)
    l3 = math.sqrt(D[3, 0] ** 2 + D[3, 1] ** 2 + D[3, 2] ** 2)
    lp = l0 + max(l1, l2, l3) if kind == PT else max(l0, l1) + max(l2, l3)
    if lp <= 0.0:
        return t_max
    d = _local_distance(X, kind, w)[0]
    if d <= 0.0:
        return 0.0
    if (1.0 - s) * d >= lp * t_max:  # cannot close by (1 - s) d within t_max
        return t_max
    g = s * d
    t = 0.0
    tl = (1.0 - s) * d / lp
    for _ in range(10_000):
        for a in range(4):
            for i in range(3):
                Xt[a, i] = X[a, i] + (t + tl) * D[a, i]
        d = _local_distance(Xt, kind, w)[0]
        if t > 0.0 and d < g:
            return t
        t += tl
        if t > t_max:
            return t_max
        tl = 0.9 * d / lp
    return t


@njit(cache=True)
def cell_key(i, j, k, size):
    """Slot of grid cell (i, j, k) in a hash table of ``size`` slots."""
    return ((i * _P1) ^ (j * _P2) ^ (k * _P3)) % size


@njit(cache=True)
def hash_cells(lo, hi, size):
    """Hash grid of boxes given as integer cell ranges ``lo``..``hi`` (m, 3): the boxes in the
    cells of slot c are ``items[counts[c]:counts[c + 1]]`` (ascending box index)."""
    m = lo.shape[0]
    counts = np.zeros(size + 1, np.int64)
    for e in range(m):
        for i in range(lo[e, 0], hi[e, 0] + 1):
            for j in range(lo[e, 1], hi[e, 1] + 1):
                for k in range(lo[e, 2], hi[e, 2] + 1):
                    counts[cell_key(i, j, k, size) + 1] += 1
    for c in range(size):
        counts[c + 1] += counts[c]
    fill = counts[:-1].copy()
    items = np.empty(counts[size], np.int64)
    for e in range(m):
        for i in range(lo[e, 0], hi[e, 0] + 1):
            for j in range(lo[e, 1], hi[e, 1] + 1):
                for k in range(lo[e, 2], hi[e, 2] + 1):
                    c = cell_key(i, j, k, size)
                    items[fill[c]] = e
                    fill[c] += 1
    return counts, items


@njit(cache=True)
def box_pairs(alo, ahi, blo, bhi, same, out):
    """Pairs (a, b) of overlapping boxes, set A against set B (``same``: one set, a < b),
    through a hash grid of B's boxes with cells as large as the largest box (each box in at
    most 2 x 2 x 2 cells: O(n) for boxes of comparable size). Pairs beyond ``out``'s
    capacity are counted, not stored. Returns the number of pairs."""
    na = alo.shape[0]
    nb = blo.shape[0]
    if na == 0 or nb == 0:
        return 0
    h = 0.0
    for b in range(nb):
        for i in range(3):
            h = max(h, bhi[b, i] - blo[b, i])
    for a in range(na):
        for i in range(3):
            h = max(h, ahi[a, i] - alo[a, i])
    h = max(h, 1e-12)
    size = 4 * nb + 1
    lo = np.empty((nb, 3), np.int64)
    hi = np.empty((nb, 3), np.int64)
    for b in range(nb):
        for i in range(3):
            lo[b, i] = int(math.floor(blo[b, i] / h))
            hi[b, i] = int(math.floor(bhi[b, i] / h))
    counts, items = hash_cells(lo, hi, size)
    seen = np.full(nb, -1, np.int64)
    cap = out.shape[0]
    n = 0
    for a in range(na):
        i0 = int(math.floor(alo[a, 0] / h))
        i1 = int(math.floor(ahi[a, 0] / h))
        j0 = int(math.floor(alo[a, 1] / h))
        j1 = int(math.floor(ahi[a, 1] / h))
        k0 = int(math.floor(alo[a, 2] / h))
        k1 = int(math.floor(ahi[a, 2] / h))
        for i in range(i0, i1 + 1):
            for j in range(j0, j1 + 1):
                for k in range(k0, k1 + 1):
                    c = cell_key(i, j, k, size)
                    for q in range(counts[c], counts[c + 1]):
                        b = items[q]
                        if seen[b] == a or (same and b <= a):
                            continue
                        seen[b] = a
                        if (alo[a, 0] > bhi[b, 0] or blo[b, 0] > ahi[a, 0] or alo[a, 1] > bhi[b, 1]
                                or blo[b, 1] > ahi[a, 1] or alo[a, 2] > bhi[b, 2]
                                or blo[b, 2] > ahi[a, 2]):
                            continue
                        if n < cap:
                            out[n, 0] = a
                            out[n, 1] = b
                        n += 1
    return n


def mesh_edges(triangles: np.ndarray, tri_layer: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unique edges (m, 2) of a triangle mesh and the layers of the (one or two) triangles on
    each side (m, 2; equal for an edge inside one layer)."""
    tris = np.asarray(triangles, np.int64)
    e = np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]])
    lay = np.tile(np.asarray(tri_layer, np.int64), 3)
    e = np.sort(e, axis=1)
    order = np.lexsort((e[:, 1], e[:, 0]))
    e, lay = e[order], lay[order]
    first = np.r_[True, np.any(e[1:] != e[:-1], axis=1)]
    start = np.flatnonzero(first)
    edges = e[start]
    la = lay[start]
    end = np.r_[start[1:], len(e)] - 1
    lb = lay[end]
    return edges, np.c_[la, lb]
