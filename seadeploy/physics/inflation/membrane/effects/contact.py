"""Penalty contact between layers (node to triangle, spatial hashing) and with the
seabed plane (seed eqs. 2.16-2.17: ``F = k dL``, ``k = f_s K A / max diagonal``).

Implicit steps need a contact term that Newton can converge on. Pairs are
therefore *lagged*: once per step, :func:`contact_candidates` finds every
node-triangle pair within reach (contact thickness + a margin) through a hash
grid of triangle bounding boxes (O(n), never O(n^2)) and freezes each pair's
normal, side and barycentric point. Within the step the gap of a pair,
``d = n0 . (x_p - sum_i b_i x_i)``, is then linear in the positions, the penalty
of the penetration ``d0 - d`` (:func:`contact_kernel`: cubic onset, then the seed's
linear force) is C2 and its tangent ``k(d) v v^T`` exact. Tangential sliding stays free (the
gap only measures the normal separation from the frozen plane). After a step
converges, :meth:`EffectContact.accept` re-detects at the new positions and
rejects the step (the driver cuts it) if a pair came within ``d0`` that was not
a candidate -- a layer that crossed the margin inside one step.
Pairs whose rest positions are closer than ``exclude_m`` (the same patch of
film, the seams, the folds) and pairs within one layer are skipped.
"""

from __future__ import annotations

import math
import os

import numpy as np
from numba import njit

from seadeploy.effects import Effect
from seadeploy.physics.inflation.membrane.effects.base import EffectContext, MembraneEffect
from seadeploy.physics.inflation.membrane.proximity import cell_key, hash_cells

__all__ = ["EffectContact", "contact_candidates", "contact_kernel", "seabed_kernel"]

_DEBUG = bool(os.environ.get("SEADEPLOY_MEMBRANE_DEBUG"))


@njit(cache=True)
def contact_candidates(x, tris, rest, node_layer, tri_layer, exclude_m, reach, outside_tol, slot,
                       pair_nodes, pair_w, pair_n, pair_tri):
    """Node-triangle pairs with the node within ``reach`` of the triangle's plane and its
    projection inside the triangle, or outside it by at most ``outside_tol`` in barycentric
    coordinates (a node over the crease between two triangles projects into neither). One
    pair per node and layer: the triangle the projection lies deepest in (``slot``, one
    entry per layer, all -1, is scratch). Each pair is written as ``pair_nodes`` (node, t0, t1, t2),
    ``pair_w`` (1, -b0, -b1, -b2), ``pair_n`` the unit normal turned towards the node's side
    and ``pair_tri`` the triangle; pairs beyond the arrays' capacity are counted, not stored
    (the caller grows the arrays and calls again). Returns the number of pairs."""
    m = tris.shape[0]
    n = x.shape[0]
    h = 0.0
    for e in range(m):
        for a in range(3):
            ia, ib = tris[e, a], tris[e, (a + 1) % 3]
            d2 = ((x[ia, 0] - x[ib, 0]) ** 2 + (x[ia, 1] - x[ib, 1]) ** 2
                  + (x[ia, 2] - x[ib, 2]) ** 2)
            h = max(h, math.sqrt(d2))
    h = max(h, 2.0 * reach)
    size = 4 * m + 1
    lo = np.empty((m, 3), np.int64)
    hi = np.empty((m, 3), np.int64)
    for e in range(m):
        for i in range(3):
            mn = min(x[tris[e, 0], i], x[tris[e, 1], i], x[tris[e, 2], i]) - reach
            mx = max(x[tris[e, 0], i], x[tris[e, 1], i], x[tris[e, 2], i]) + reach
            lo[e, i] = int(math.floor(mn / h))
            hi[e, i] = int(math.floor(mx / h))
    counts, items = hash_cells(lo, hi, size)
    n_pairs = 0
    ex2 = exclude_m * exclude_m
    cap = pair_nodes.shape[0]
    depth = np.empty(max(cap, 1))
    touched = np.empty(slot.shape[0], np.int64)
    for p in range(n):
        n_touched = 0
        ci = int(math.floor(x[p, 0] / h))
        cj = int(math.floor(x[p, 1] / h))
        ck = int(math.floor(x[p, 2] / h))
        c = cell_key(ci, cj, ck, size)
        for q in range(counts[c], counts[c + 1]):
            e = items[q]
            t0, t1, t2 = tris[e, 0], tris[e, 1], tris[e, 2]
            if p == t0 or p == t1 or p == t2 or node_layer[p] == tri_layer[e]:
                continue
            r = 0.0
            for i in range(3):
                r += (rest[p, i] - (rest[t0, i] + rest[t1, i] + rest[t2, i]) / 3.0) ** 2
            if r < ex2:
                continue
            e10 = x[t1, 0] - x[t0, 0]
            e11 = x[t1, 1] - x[t0, 1]
            e12 = x[t1, 2] - x[t0, 2]
            e20 = x[t2, 0] - x[t0, 0]
            e21 = x[t2, 1] - x[t0, 1]
            e22 = x[t2, 2] - x[t0, 2]
            nx = e11 * e22 - e12 * e21
            ny = e12 * e20 - e10 * e22
            nz = e10 * e21 - e11 * e20
            nn = math.sqrt(nx * nx + ny * ny + nz * nz)
            if nn == 0.0:
                continue
            nx /= nn
            ny /= nn
            nz /= nn
            w0 = x[p, 0] - x[t0, 0]
            w1_ = x[p, 1] - x[t0, 1]
            w2_ = x[p, 2] - x[t0, 2]
            d = w0 * nx + w1_ * ny + w2_ * nz
            if abs(d) >= reach:
                continue
            d11 = e10 * e10 + e11 * e11 + e12 * e12
            d12 = e10 * e20 + e11 * e21 + e12 * e22
            d22 = e20 * e20 + e21 * e21 + e22 * e22
            w1 = w0 * e10 + w1_ * e11 + w2_ * e12
            w2 = w0 * e20 + w1_ * e21 + w2_ * e22
            den = d11 * d22 - d12 * d12
            b1 = (d22 * w1 - d12 * w2) / den
            b2 = (d11 * w2 - d12 * w1) / den
            b0 = 1.0 - b1 - b2
            inside = min(b0, b1, b2)
            if inside < -outside_tol:
                continue
            sgn = 1.0 if d >= 0.0 else -1.0
            ly = tri_layer[e]
            if slot[ly] >= 0:
                q = slot[ly]
                if q >= cap or inside <= depth[q]:
                    continue
            else:
                n_pairs += 1
                q = n_pairs - 1
                slot[ly] = q
                touched[n_touched] = ly
                n_touched += 1
            if q < cap:
                depth[q] = inside
                pair_nodes[q, 0] = p
                pair_nodes[q, 1] = t0
                pair_nodes[q, 2] = t1
                pair_nodes[q, 3] = t2
                pair_w[q, 0] = 1.0
                pair_w[q, 1] = -b0
                pair_w[q, 2] = -b1
                pair_w[q, 3] = -b2
                pair_n[q, 0] = sgn * nx
                pair_n[q, 1] = sgn * ny
                pair_n[q, 2] = sgn * nz
                pair_tri[q] = e
        for i in range(n_touched):
            slot[touched[i]] = -1
    return n_pairs


@njit(cache=True)
def _penalty(pen, k, eps):
    """C2 penalty of penetration ``pen``: ``k pen^3 / (6 eps)`` up to ``eps``, then
    ``k/2 (pen^2 - eps pen + eps^2/3)`` (force ``k (pen - eps/2)``, seed eq. 2.16 with a
    smooth onset). Returns energy, force, stiffness."""
    if pen <= 0.0:
        return 0.0, 0.0, 0.0
    if pen < eps:
        return k * pen ** 3 / (6.0 * eps), 0.5 * k * pen * pen / eps, k * pen / eps
    return 0.5 * k * (pen * pen - eps * pen + eps * eps / 3.0), k * (pen - 0.5 * eps), k


@njit(cache=True)
def contact_kernel(x, pair_nodes, pair_w, pair_n, d0, eps, k, g, active, stiff):
    """Penalty of the frozen pairs with gap ``d < d0`` (``d = n . sum_a w_a x_a``,
    penetration ``d0 - d``, :func:`_penalty`). Flags the active pairs and writes their
    tangent stiffness; returns the energy."""
    energy = 0.0
    for q in range(pair_nodes.shape[0]):
        d = 0.0
        for a in range(4):
            na = pair_nodes[q, a]
            d += pair_w[q, a] * (pair_n[q, 0] * x[na, 0] + pair_n[q, 1] * x[na, 1]
                                 + pair_n[q, 2] * x[na, 2])
        if d >= d0:
            active[q] = False
            stiff[q] = 0.0
            continue
        active[q] = True
        e, f, kk = _penalty(d0 - d, k, eps)
        energy += e
        stiff[q] = kk
        for a in range(4):
            na = pair_nodes[q, a]
            fa = f * pair_w[q, a]
            for i in range(3):
                g[na, i] -= fa * pair_n[q, i]
    return energy


@njit(cache=True)
def seabed_kernel(x, z_bed, k, g, blocks, active):
    """Penalty ``E = 1/2 k (z_bed - z)^2`` for nodes below the seabed plane."""
    energy = 0.0
    for a in range(x.shape[0]):
        pen = z_bed - x[a, 2]
        if pen > 0.0:
            energy += 0.5 * k * pen * pen
            g[a, 2] -= k * pen
            blocks[a, 2, 2] += k
            active[a] = True
    return energy


class EffectContact(MembraneEffect):
    """Layer-to-layer and (when on the seabed) film-to-seabed penalty contact, with pairs
    lagged over a step (see the module docstring); ``margin_m`` is how far beyond the contact
    thickness a pair is tracked within one step, ``onset_m`` the penetration over which the
    penalty stiffness ramps up from zero (default a quarter of the thickness: contact forces
    in a slack fold are far below ``k d0``, so without the ramp every pair would sit on the
    penalty's kink and Newton would chatter)."""

    effect = Effect.CONTACT

    def __init__(self, triangles, rest_m, *, stiffness_N_per_m: float, thickness_m: float,
                 exclude_m: float, seabed_z_m: float | None, node_layer=None, tri_layer=None,
                 margin_m: float | None = None, onset_m: float | None = None):
        self.tris = triangles
        self.rest = rest_m
        n, m = len(rest_m), len(triangles)
        self.node_layer = (np.arange(n, dtype=np.int64) if node_layer is None
                           else np.asarray(node_layer, np.int64))
        self.tri_layer = (np.arange(n, n + m, dtype=np.int64) if tri_layer is None
                          else np.asarray(tri_layer, np.int64))
        self.k = stiffness_N_per_m
        self.d0 = thickness_m
        self.eps = onset_m if onset_m is not None else 0.25 * thickness_m
        self.margin = 4.0 * thickness_m if margin_m is None else margin_m
        self.exclude = exclude_m
        self.z_bed = seabed_z_m
        self.last_pairs = 0
        self.n_cand = 0
        self.lagged = False
        self.n_layers = int(self.tri_layer.max()) + 1 if m else 1
        self.slot = np.full(self.n_layers, -1, np.int64)
        self.outside_tol = 0.1
        self._alloc(256)
        self.pair_active = np.zeros(0, np.bool_)
        self.pair_k = np.zeros(0)

    def _alloc(self, cap):
        self.pair_nodes = np.zeros((cap, 4), np.int64)
        self.pair_w = np.zeros((cap, 4))
        self.pair_n = np.zeros((cap, 3))
        self.pair_tri = np.zeros(cap, np.int64)

    def _detect(self, x, reach, tol):
        while True:
            n = contact_candidates(x, self.tris, self.rest, self.node_layer, self.tri_layer,
                                   self.exclude, reach, tol, self.slot, self.pair_nodes, self.pair_w,
                                   self.pair_n, self.pair_tri)
            if n <= len(self.pair_nodes):
                return n
            self._alloc(2 * n)

    def _key(self, node, tri):
        """(node, layer of the triangle): a node that slides onto the neighbouring triangle
        of a layer it was tracked against is still tracked (its frozen plane continues)."""
        return node * self.n_layers + self.tri_layer[tri]

    def begin_step(self, x: np.ndarray) -> None:
        """Freeze the candidate pairs for the coming step."""
        self.n_cand = self._detect(x, self.d0 + self.margin, self.outside_tol)
        self.cand_key = np.sort(self._key(self.pair_nodes[:self.n_cand, 0],
                                          self.pair_tri[:self.n_cand]))
        self.pair_active = np.zeros(self.n_cand, np.bool_)
        self.pair_k = np.zeros(self.n_cand)
        self.lagged = True

    def accept(self, x: np.ndarray) -> bool:
        """False when, at the step's end, a node lies within the contact thickness of a layer it
        was not tracked against through the step (the step must be cut)."""
        keep = (self.pair_nodes, self.pair_w, self.pair_n, self.pair_tri)
        self._alloc(max(256, self.n_cand))
        n = self._detect(x, self.d0, 0.0)
        key = self._key(self.pair_nodes[:n, 0], self.pair_tri[:n])
        self.pair_nodes, self.pair_w, self.pair_n, self.pair_tri = keep
        if n == 0:
            return True
        pos = np.searchsorted(self.cand_key, key)
        pos = np.minimum(pos, max(len(self.cand_key) - 1, 0))
        ok = bool(len(self.cand_key) and np.all(self.cand_key[pos] == key))
        if not ok and _DEBUG:
            bad = key[self.cand_key[pos] != key] if len(self.cand_key) else key
            print("contact: untracked", [(int(b // self.n_layers), int(b % self.n_layers)) for b in bad])
        return ok

    def forces(self, ctx: EffectContext) -> None:
        if not self.lagged:  # explicit use: detect at every evaluation
            self.begin_step(ctx.x)
            self.lagged = False
        nc = self.n_cand
        e = contact_kernel(ctx.x, self.pair_nodes[:nc], self.pair_w[:nc], self.pair_n[:nc], self.d0,
                           self.eps, self.k, ctx.g, self.pair_active, self.pair_k)
        self.last_pairs = int(np.count_nonzero(self.pair_active))
        if nc:
            # every candidate of the step, inactive ones with zero stiffness: the tangent's
            # sparsity pattern then stays fixed through the step (one symbolic analysis)
            ctx.coupling.append((self.pair_nodes[:nc], self.pair_w[:nc], self.pair_n[:nc],
                                 self.pair_k[:nc]))
        if self.z_bed is not None:
            e += seabed_kernel(ctx.x, self.z_bed, self.k, ctx.g, ctx.blocks, ctx.block_active)
        ctx.energy["contact"] = e
