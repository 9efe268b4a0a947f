"""Self-penetration of a membrane surface: how many faces have their outside inside the body.

A film that has passed through itself (a layer pushed through another, a fold entangled) can
hold a folded shape that no free, pressurised tube would: the layers lock into each other. For
the closed, outward-oriented surface of a structure, the generalised winding number of a point
(Jacobson et al. 2013, the solid angle of every triangle summed, over 4 pi) is 1 inside and 0
outside. Each face is probed a small distance off its outer side, where the winding number
must be 0. Above 1/2 the probe lies inside the body (the face has gone through another part
of the film: two layers overlap there, w = 2 between them); below -1/2 it lies in a region
turned inside out (a sheet pushed through its partner sheet: w = -1 between them). Either
way that face has gone through film.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["penetrated_faces", "MAX_TRIANGLES"]

MAX_TRIANGLES = 5_000  # O(m^2) solid angles (~0.5 s at this size, once per run); larger: not probed


@njit(cache=True)
def _winding_numbers(x, tris, probes):
    out = np.zeros(probes.shape[0])
    for p in range(probes.shape[0]):
        s = 0.0
        for e in range(tris.shape[0]):
            a0 = x[tris[e, 0], 0] - probes[p, 0]
            a1 = x[tris[e, 0], 1] - probes[p, 1]
            a2 = x[tris[e, 0], 2] - probes[p, 2]
            b0 = x[tris[e, 1], 0] - probes[p, 0]
            b1 = x[tris[e, 1], 1] - probes[p, 1]
            b2 = x[tris[e, 1], 2] - probes[p, 2]
            c0 = x[tris[e, 2], 0] - probes[p, 0]
            c1 = x[tris[e, 2], 1] - probes[p, 1]
            c2 = x[tris[e, 2], 2] - probes[p, 2]
            la = math.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
            lb = math.sqrt(b0 * b0 + b1 * b1 + b2 * b2)
            lc = math.sqrt(c0 * c0 + c1 * c1 + c2 * c2)
            det = a0 * (b1 * c2 - b2 * c1) + a1 * (b2 * c0 - b0 * c2) + a2 * (b0 * c1 - b1 * c0)
            den = (la * lb * lc + (a0 * b0 + a1 * b1 + a2 * b2) * lc
                   + (b0 * c0 + b1 * c1 + b2 * c2) * la + (c0 * a0 + c1 * a1 + c2 * a2) * lb)
            s += 2.0 * math.atan2(det, den)
        out[p] = s / (4.0 * math.pi)
    return out


def penetrated_faces(x: np.ndarray, tris: np.ndarray, *, offset_m: float | None = None) -> int | None:
    """Number of faces of the closed, outward-oriented surface ``(x, tris)`` whose outer side
    lies inside the body or inside out (winding number off 0 by more than 1/2, probed
    ``offset_m`` off each centroid, default 1e-3 of the mean edge); None when the mesh has more
    than :data:`MAX_TRIANGLES` faces."""
    tris = np.asarray(tris, np.int64)
    if len(tris) > MAX_TRIANGLES:
        return None
    x = np.asarray(x, float)
    e1 = x[tris[:, 1]] - x[tris[:, 0]]
    e2 = x[tris[:, 2]] - x[tris[:, 0]]
    nrm = np.cross(e1, e2)
    ln = np.linalg.norm(nrm, axis=1)
    ok = ln > 0.0
    nrm[ok] /= ln[ok, None]
    if offset_m is None:
        offset_m = 1e-3 * float(np.mean(np.linalg.norm(e1, axis=1)))
    probes = x[tris].mean(axis=1) + offset_m * nrm
    w = _winding_numbers(x, tris, probes[ok])
    return int(np.count_nonzero(np.abs(w) > 0.5))
