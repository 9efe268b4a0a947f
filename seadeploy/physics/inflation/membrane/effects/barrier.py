"""Barrier contact between layers that film cannot pass through (IPC-style: Li et al.,
"Incremental Potential Contact", SIGGRAPH 2020), with the seabed plane as a penalty.

Every point-triangle and edge-edge pair of primitives (sharing no node, not in one
layer when layers are given, and farther apart than ``exclude_m`` in the reference
state: the tier passes the flat rest state, so a chamber's own two sheets contact
each other too, except where they are one patch) whose distance ``d`` is below
``dhat`` carries the barrier

    b(d) = -kappa (d - dhat)^2 ln(d / dhat)        (0 < d < dhat; zero beyond)

which is C2 at ``dhat`` and grows without bound as ``d -> 0``. Its gradient uses
the exact closest points (:mod:`..proximity`); its tangent is the Gauss-Newton
part ``b''(d) v v^T`` (``v = w (x) n``), positive semi-definite (the dropped term
``b'(d)/d w w^T (x) (I - n n^T)`` is negative: what a projection to PSD removes).
Newton may therefore never step across a surface: :meth:`max_step` limits each
step (the predictor and every line search) to the conservative time of impact of
all pairs that the step's swept boxes bring together (additive CCD). With the
steps kept apart and the barrier infinite at contact, no film crosses film -- the
property the penalty contact, whose node-to-face pairs cannot see an edge passing
through a face, does not have.

Pairs of one patch are guarded too where the initial state holds them apart (given
``x_init_m``): those at least ``2 dhat`` apart (a sheet's neighbours, the layers on
either side of a fold: else a crumple can fold film through its own patch) within
dhat, and on request (``guard_thin``) those closer (the two sheets of a thin chamber)
each within half its initial distance ``d0``, at ``kappa dhat / (d0 / 2)`` (the same
push at the same share of its reach).

Pairs are tracked over a step as in the penalty contact: candidates within
``dhat + margin`` at the step's start (so the tangent's pattern stays fixed),
evaluated exactly at every iterate that a lower bound of their distance (carried from
their last evaluation by the nodes' moves since) does not keep beyond reach; a step
ending with an untracked pair within ``dhat`` is rejected (the driver cuts it).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from seadeploy.effects import Effect
from seadeploy.physics.inflation.membrane.assembly import lower_bound
from seadeploy.physics.inflation.membrane.effects.base import EffectContext, MembraneEffect
from seadeploy.physics.inflation.membrane.effects.contact import seabed_kernel
from seadeploy.physics.inflation.membrane.proximity import (
    EE,
    PT,
    _local_distance,
    accd_scratch,
    box_pairs,
    mesh_edges,
    pair_geometry,
)

__all__ = ["EffectBarrierContact", "barrier", "barrier_kernel"]

PATCH = 2  # _admissible: a pair of one patch in the reference state
PATCH_FRACTION = 0.5  # a guarded patch pair acts within this share of its initial distance
THIN_FLOOR = 1e-3  # thin guard: pairs at least this share of dhat apart at the start


@njit(cache=True)
def barrier(d, dhat, kappa):
    """IPC log barrier of distance ``d``: energy, d/dd and d2/dd2 (zero at and beyond dhat)."""
    if d >= dhat:
        return 0.0, 0.0, 0.0
    if d <= 0.0:
        return math.inf, -math.inf, math.inf
    a = d - dhat
    lg = math.log(d / dhat)
    e = -kappa * a * a * lg
    de = -kappa * (2.0 * a * lg + a * a / d)
    d2e = -kappa * (2.0 * lg + 4.0 * a / d - a * a / (d * d))
    return e, de, d2e


@njit(cache=True)
def _boxes(x, elems, dx, pad, lo, hi):
    """Bounding boxes of the elements (rows of node indices) swept from x to x + dx."""
    for e in range(elems.shape[0]):
        for i in range(3):
            mn = math.inf
            mx = -math.inf
            for a in range(elems.shape[1]):
                v = x[elems[e, a], i]
                mn = min(mn, v, v + dx[elems[e, a], i])
                mx = max(mx, v, v + dx[elems[e, a], i])
            lo[e, i] = mn - pad
            hi[e, i] = mx + pad


@njit(cache=True, inline="always")
def _admissible(kind, a, b, tris, edges, node_layer, tri_layer, edge_layer, ref, ex2, nodes):
    """Whether primitive a (node or edge) and b (triangle or edge) may touch (fills nodes):
    0 never (a shared node, one layer), 1 yes, :data:`PATCH` only if guarded (closer than
    ``sqrt(ex2)`` in the reference state: one patch of film, or the two sheets of a chamber at
    one rest point)."""
    if kind == PT:
        t0, t1, t2 = tris[b, 0], tris[b, 1], tris[b, 2]
        if a == t0 or a == t1 or a == t2 or node_layer[a] == tri_layer[b]:
            return 0
        r = 0.0
        for i in range(3):
            r += (ref[a, i] - (ref[t0, i] + ref[t1, i] + ref[t2, i]) / 3.0) ** 2
        nodes[0] = a
        nodes[1] = t0
        nodes[2] = t1
        nodes[3] = t2
    else:
        a0, a1, b0, b1 = edges[a, 0], edges[a, 1], edges[b, 0], edges[b, 1]
        if a0 == b0 or a0 == b1 or a1 == b0 or a1 == b1:
            return 0
        la0, la1, lb0, lb1 = edge_layer[a, 0], edge_layer[a, 1], edge_layer[b, 0], edge_layer[b, 1]
        if la0 == lb0 or la0 == lb1 or la1 == lb0 or la1 == lb1:
            return 0
        r = 0.0
        for i in range(3):
            r += (0.5 * (ref[a0, i] + ref[a1, i]) - 0.5 * (ref[b0, i] + ref[b1, i])) ** 2
        nodes[0] = a0
        nodes[1] = a1
        nodes[2] = b0
        nodes[3] = b1
    return 1 if r >= ex2 else PATCH


@njit(cache=True)
def _pair_key(kind, a, b, n_tri, n_edge, n_nodes):
    return a * n_tri + b if kind == PT else n_nodes * n_tri + a * n_edge + b


@njit(cache=True)
def _select(raw, n_raw, kind, x, tris, edges, node_layer, tri_layer, edge_layer, ref, ex2, reach,
            patch_keys, patches_only, out_nodes, out_kind, out_key, out_d, n0, n_tri, n_edge, n_nodes):
    """Admissible raw broad-phase pairs within ``reach`` (no distance test if reach < 0), those
    of one patch only if their key is in ``patch_keys`` (sorted), appended from row ``n0``
    (counted beyond capacity), with their distances at x. ``patches_only``: every pair of one
    patch instead, and no other. Returns the new count."""
    nodes = np.empty(4, np.int64)
    w = np.empty(4)
    nrm = np.empty(3)
    X = np.empty((4, 3))
    n = n0
    cap = out_nodes.shape[0]
    n_patch = patch_keys.shape[0]
    for q in range(n_raw):
        a, b = raw[q, 0], raw[q, 1]
        code = _admissible(kind, a, b, tris, edges, node_layer, tri_layer, edge_layer, ref, ex2,
                           nodes)
        if code == 0:
            continue
        key = _pair_key(kind, a, b, n_tri, n_edge, n_nodes)
        if patches_only:
            if code != PATCH:
                continue
        elif code == PATCH:
            # (np.searchsorted in this loop's body made the whole loop ~7x slower, taken or not)
            i = lower_bound(patch_keys, 0, n_patch, key)
            if i >= n_patch or patch_keys[i] != key:
                continue
        d = pair_geometry(x, nodes, kind, w, nrm, X) if reach >= 0.0 or patches_only else 0.0
        if d >= reach >= 0.0:
            continue
        if n < cap:
            out_d[n] = d
            out_nodes[n] = nodes
            out_kind[n] = kind
            out_key[n] = key
        n += 1
    return n


@njit(cache=True)
def node_moves(x, x_ref, out):
    """Distance of every node from its reference position; returns the largest."""
    mx = 0.0
    for a in range(x.shape[0]):
        r = math.sqrt((x[a, 0] - x_ref[a, 0]) ** 2 + (x[a, 1] - x_ref[a, 1]) ** 2
                      + (x[a, 2] - x_ref[a, 2]) ** 2)
        out[a] = r
        mx = max(mx, r)
    return mx


@njit(cache=True)
def _distance_bound(move, d_ref, nodes):
    """Lower bound of a pair's distance from its distance ``d_ref`` at a reference state, the
    nodes having moved ``move`` from there: every point of a primitive moved at most as far as
    its farthest node, so the distance fell by at most twice the pair's largest node move
    (negative ``d_ref``: no bound)."""
    if d_ref < 0.0:
        return -1.0
    return d_ref - 2.0 * max(move[nodes[0]], move[nodes[1]], move[nodes[2]], move[nodes[3]])


@njit(cache=True)
def barrier_kernel(x, nodes, kinds, dhats, dhat, kappa, g, w_out, n_out, k_out, lb, move_lb):
    """Barrier of every pair, pair q acting within ``dhats[q]`` (<= ``dhat``) at the stiffness
    ``kappa dhat / dhats[q]`` (the same push at the same fraction of its reach): adds its
    gradient to ``g``, writes weights, unit separation and the Gauss-Newton stiffness ``b''``
    (zero beyond its reach). Returns (energy, smallest distance evaluated); the energy is
    infinite if a pair touches.

    ``lb[q]`` is a lower bound of pair q's distance at the last evaluation's positions, from
    which the nodes moved ``move_lb``: a pair whose bound (:func:`_distance_bound`) keeps it
    beyond its reach carries nothing and is not evaluated (``k_out`` 0); ``lb`` is updated to
    the bound at x (the distance, where evaluated). The chain starts from the distances at the
    step's start; between Newton iterates the nodes move little, so most pairs are not
    evaluated again (with bounds from the step's start alone, every pair of two layers pressed
    together was evaluated at every iterate once their nodes had moved the gap's worth)."""
    energy = 0.0
    dmin = math.inf
    w = np.empty(4)
    nrm = np.empty(3)
    X = np.empty((4, 3))
    n = nodes.shape[0]
    for q in range(n):
        dh = dhats[q]
        b = _distance_bound(move_lb, lb[q], nodes[q])
        if b >= dh:
            lb[q] = b
            k_out[q] = 0.0
            continue
        d = pair_geometry(x, nodes[q], kinds[q], w, nrm, X)
        lb[q] = d
        dmin = min(dmin, d)
        e, de, d2e = barrier(d, dh, kappa * (dhat / dh))
        for a in range(4):
            w_out[q, a] = w[a]
        for i in range(3):
            n_out[q, i] = nrm[i]
        k_out[q] = d2e if d < dh else 0.0
        if d >= dh:
            continue
        energy += e
        for a in range(4):
            na = nodes[q, a]
            for i in range(3):
                g[na, i] += de * w[a] * nrm[i]
    return energy, dmin


@njit(cache=True)
def ccd_kernel(x, dx, nodes, kinds, s, t_max, move, move_max, d_ref, step, step_max, lb, move_lb,
               n_lb):
    """Smallest conservative time of impact of the pairs over the motion x -> x + t dx, and the
    number of pairs whose bound ``lb`` holds at x.

    A pair that was ``d_ref`` apart at a reference state (negative: unknown; nodes moved
    ``move`` from there, at most ``move_max``) -- or, for the first ``n_lb`` pairs, at least
    ``lb`` apart at the last call's positions (nodes moved ``move_lb`` since) -- and cannot
    close by (1 - s) of its distance bound at x (:func:`_distance_bound`) within the motion (4 x
    its nodes' largest step ``step``, at most ``step_max``, bounds ACCD's relative motion) is
    skipped; the others get their distance (``lb``, then ACCD where the motion can close it).
    The pairs come in ascending ``d_ref``: past the first that the largest moves cannot bring
    together, none can (their ``lb`` is not updated: the count returned stops there)."""
    t = t_max
    X = np.empty((4, 3))
    D = np.empty((4, 3))
    Xt = np.empty((4, 3))
    w = np.empty(4)
    reach = 4.0 * step_max * t_max
    n = nodes.shape[0]
    for q in range(n):
        if d_ref[q] >= 0.0 and (1.0 - s) * (d_ref[q] - 2.0 * move_max) >= reach:
            return t, q
        d_lo = _distance_bound(move, d_ref[q], nodes[q])
        if q < n_lb:
            d_lo = max(d_lo, _distance_bound(move_lb, lb[q], nodes[q]))
        nq = nodes[q]
        m = max(step[nq[0]], step[nq[1]], step[nq[2]], step[nq[3]])
        if d_lo > 0.0 and (1.0 - s) * d_lo >= 4.0 * m * t_max:
            lb[q] = d_lo
            continue
        for a in range(4):
            for i in range(3):
                X[a, i] = x[nodes[q, a], i]
                D[a, i] = dx[nodes[q, a], i]
        d = _local_distance(X, kinds[q], w)[0]
        lb[q] = d
        if (1.0 - s) * d >= 4.0 * m * t_max:
            continue
        t = min(t, accd_scratch(X, D, kinds[q], s, t, Xt, w))
    return t, n


@njit(cache=True)
def _distances(x, nodes, kinds, reach, move, d_ref, out):
    """Distance at x of every pair that can be closer than ``reach`` (``d_ref`` its distance at
    a reference state, the nodes moved ``move`` since: :func:`_distance_bound`); the others get
    their bound (at least ``reach``) without an evaluation."""
    w = np.empty(4)
    nrm = np.empty(3)
    X = np.empty((4, 3))
    for q in range(nodes.shape[0]):
        b = _distance_bound(move, d_ref[q], nodes[q])
        out[q] = b if b >= reach else pair_geometry(x, nodes[q], kinds[q], w, nrm, X)


@njit(cache=True)
def _within(x, nodes, kinds, reach, move, move_max, d_ref, out):
    """Flags the pairs closer than ``reach`` at x (``d_ref`` ascending distances at a reference
    state from which the nodes moved ``move``, at most ``move_max``: a pair whose bound keeps it
    at ``reach`` or more is not evaluated)."""
    w = np.empty(4)
    nrm = np.empty(3)
    X = np.empty((4, 3))
    n = nodes.shape[0]
    for q in range(n):
        out[q] = False
    for q in range(n):
        if d_ref[q] - 2.0 * move_max >= reach:
            break
        if _distance_bound(move, d_ref[q], nodes[q]) >= reach:
            continue
        out[q] = pair_geometry(x, nodes[q], kinds[q], w, nrm, X) < reach


@njit(cache=True)
def _active(k, nodes, w, nrm):
    """The pairs with a tangent (``k != 0``): their nodes, weights, separations and stiffness."""
    n = 0
    for q in range(k.shape[0]):
        if k[q] != 0.0:
            n += 1
    on_nodes = np.empty((n, 4), np.int64)
    on_w = np.empty((n, 4))
    on_nrm = np.empty((n, 3))
    on_k = np.empty(n)
    j = 0
    for q in range(k.shape[0]):
        if k[q] != 0.0:
            on_nodes[j] = nodes[q]
            on_w[j] = w[q]
            on_nrm[j] = nrm[q]
            on_k[j] = k[q]
            j += 1
    return on_nodes, on_w, on_nrm, on_k


@njit(cache=True)
def _max_path(x0, x, dx):
    """Largest distance from x0 any node reaches along x -> x + dx (bound)."""
    m = 0.0
    for a in range(x.shape[0]):
        r = math.sqrt((x[a, 0] - x0[a, 0]) ** 2 + (x[a, 1] - x0[a, 1]) ** 2 + (x[a, 2] - x0[a, 2]) ** 2)
        r += math.sqrt(dx[a, 0] ** 2 + dx[a, 1] ** 2 + dx[a, 2] ** 2)
        m = max(m, r)
    return m


class EffectBarrierContact(MembraneEffect):
    """Layer-to-layer barrier contact (see the module docstring) and film-to-seabed penalty.

    ``kappa_N_per_m`` barrier stiffness, ``dhat_m`` the distance it acts within,
    ``exclude_m`` rest distance below which pairs are one patch (skipped, or guarded from
    their distance at the initial state ``x_init_m``; with ``guard_thin`` the thin ones too),
    ``margin_m`` how far beyond ``dhat`` pairs are tracked over a step, ``ccd_fraction`` the
    share of its distance a pair may close within one Newton step (ACCD's s)."""

    effect = Effect.CONTACT

    def __init__(self, triangles, ref_m, *, kappa_N_per_m: float, dhat_m: float, exclude_m: float,
                 seabed_z_m: float | None, seabed_stiffness_N_per_m: float, node_layer=None,
                 tri_layer=None, margin_m: float | None = None, ccd_fraction: float = 0.1,
                 x_init_m=None, guard_thin: bool = False):
        self.tris = np.ascontiguousarray(triangles, np.int64)
        self.ref = np.ascontiguousarray(ref_m, float)
        n, m = len(ref_m), len(triangles)
        self.node_layer = (np.arange(n, dtype=np.int64) if node_layer is None
                           else np.asarray(node_layer, np.int64))
        self.tri_layer = (np.arange(n, n + m, dtype=np.int64) if tri_layer is None
                          else np.asarray(tri_layer, np.int64))
        self.edges, self.edge_layer = mesh_edges(self.tris, self.tri_layer)
        self.node_idx = np.arange(n, dtype=np.int64)[:, None]
        self.kappa = kappa_N_per_m
        self.dhat = dhat_m
        self.margin = 4.0 * dhat_m if margin_m is None else margin_m
        # the CCD set reaches 3x as far as the tracked pairs: its anchor holds while no node has
        # moved (ccd_reach - tracked reach) / 2 from it. On the seed tube at 4.5 mm, 2x searched
        # the whole mesh 1.7x as often (1764 searches against 1024) and 4x made each search and
        # the CCD set dearer than the searches it saved (wall 129 / 118 / 131 s, two at a time)
        self.ccd_reach = 3.0 * (dhat_m + self.margin)
        self.ccd_nodes, self.ccd_kinds = np.zeros((0, 4), np.int64), np.zeros(0, np.int64)
        self.ccd_keys = np.zeros(0, np.int64)
        self.ccd_d = np.zeros(0)
        self.ex2 = exclude_m * exclude_m
        self.s = ccd_fraction
        self.z_bed = seabed_z_m
        self.k_bed = seabed_stiffness_N_per_m
        self.lagged = False
        self.min_distance_m = math.inf
        self.n_ccd_limited = 0
        self._raw = np.zeros((4096, 2), np.int64)
        self._pairs_found = 0
        self.lb, self.x_lb = np.zeros(0), np.zeros((n, 3))
        self._move, self._step, self._zero = np.zeros(n), np.zeros(n), np.zeros((n, 3))
        self._move_lb = np.zeros(n)
        self.ccd_lb, self.ccd_n_lb, self.x_ccd_lb = np.zeros(0), 0, np.zeros((n, 3))
        self.patch_keys, self.patch_dhat = np.zeros(0, np.int64), np.zeros(0)
        self._set(np.zeros((0, 4), np.int64), np.zeros(0, np.int64), np.zeros(0, np.int64),
                  np.zeros(0), np.zeros(0, np.int64))
        if x_init_m is not None and exclude_m > 0.0:
            self._guard_patches(np.ascontiguousarray(x_init_m, float), exclude_m, guard_thin)

    def _guard_patches(self, x0, exclude_m, thin):
        """Pairs of one patch in the reference state (closer than ``exclude_m``) that are at
        least dhat / PATCH_FRACTION apart at the initial state ``x0`` (a sheet's neighbours, the
        layers on either side of a fold) are guarded too, within dhat: film cannot crumple or
        fold through itself. With ``thin``, so are those closer at ``x0`` (the two sheets of a
        thin chamber over one rest point), each within PATCH_FRACTION of its initial distance:
        it starts inactive and stops the sheets from crossing each other; pairs closer than
        THIN_FLOOR dhat (the sheets at a seam, a tie, the sealing end) stay unguarded."""
        # the pairs' boxes in the reference state, their distances at x0
        _, _, keys, dist = self._pairs(x0, np.zeros_like(x0), exclude_m, -1.0, box_x=self.ref,
                                       patches_only=True)
        keep = dist >= (THIN_FLOOR if thin else 1.0 / PATCH_FRACTION) * self.dhat
        order = np.argsort(keys[keep])
        self.patch_keys = np.ascontiguousarray(keys[keep][order])
        self.patch_dhat = np.minimum(self.dhat, PATCH_FRACTION * dist[keep][order])

    def _set(self, nodes, kinds, keys, dhats, keys_sorted):
        self.nodes, self.kinds, self.keys, self.dhats = nodes, kinds, keys, dhats
        self._keys_sorted = keys_sorted
        nc = len(nodes)
        self.w = np.zeros((nc, 4))
        self.nrm = np.zeros((nc, 3))
        self.k = np.zeros(nc)

    def _raw_pairs(self, alo, ahi, blo, bhi, same):
        """Overlapping boxes into ``self._raw`` (grown to fit); returns their count."""
        while True:
            n_raw = box_pairs(alo, ahi, blo, bhi, same, self._raw)
            if n_raw <= len(self._raw):
                return n_raw
            self._raw = np.zeros((2 * n_raw, 2), np.int64)

    def _pairs(self, x, dx, pad, reach, *, box_x=None, patches_only=False):
        """Admissible pairs whose boxes (at ``box_x``, default x; swept by dx, padded) overlap,
        within reach (if >= 0) at x; ``patches_only``: every pair of one patch (:func:`_select`)."""
        n = len(x)
        bx = x if box_x is None else box_x
        lo_n, hi_n = np.empty((n, 3)), np.empty((n, 3))
        lo_t, hi_t = np.empty((len(self.tris), 3)), np.empty((len(self.tris), 3))
        lo_e, hi_e = np.empty((len(self.edges), 3)), np.empty((len(self.edges), 3))
        _boxes(bx, self.node_idx, dx, pad, lo_n, hi_n)
        _boxes(bx, self.tris, dx, 0.0, lo_t, hi_t)
        _boxes(bx, self.edges, dx, 0.5 * pad, lo_e, hi_e)
        # sized from the last search's count: a search that overflows is run again in full
        cap = max(256, len(self.nodes), self._pairs_found + self._pairs_found // 4)
        while True:
            out_nodes = np.empty((cap, 4), np.int64)
            out_kind = np.empty(cap, np.int64)
            out_key = np.empty(cap, np.int64)
            out_d = np.empty(cap)
            cnt = 0
            for kind, (alo, ahi, blo, bhi, same) in ((PT, (lo_n, hi_n, lo_t, hi_t, False)),
                                                      (EE, (lo_e, hi_e, lo_e, hi_e, True))):
                n_raw = self._raw_pairs(alo, ahi, blo, bhi, same)
                cnt = _select(self._raw, n_raw, kind, x, self.tris, self.edges, self.node_layer,
                              self.tri_layer, self.edge_layer, self.ref, self.ex2, reach,
                              self.patch_keys, patches_only, out_nodes,
                              out_kind, out_key, out_d, cnt, len(self.tris), len(self.edges), n)
            if cnt <= cap:
                if not patches_only:
                    self._pairs_found = cnt
                return out_nodes[:cnt], out_kind[:cnt], out_key[:cnt], out_d[:cnt]
            cap = 2 * cnt

    def _anchor(self, x, nodes, kinds, keys, d):
        """The CCD set: pairs within ``ccd_reach`` of x, in ascending distance."""
        order = np.argsort(d, kind="stable")
        self.ccd_nodes, self.ccd_kinds, self.ccd_keys, self.ccd_d = (
            nodes[order], kinds[order], keys[order], d[order])
        # the set's keys in ascending order, and each pair's reach (dhat, or a guarded patch
        # pair's own: patch_keys sorted): a step's tracked pairs take both from here
        self.ccd_by_key = np.argsort(self.ccd_keys, kind="stable")
        self.ccd_keys_sorted = self.ccd_keys[self.ccd_by_key]
        self.ccd_dhats = np.full(len(nodes), self.dhat)
        if len(self.patch_keys) and len(nodes):
            pk = self.patch_keys
            pos = np.minimum(np.searchsorted(pk, self.ccd_keys_sorted), len(pk) - 1)
            hit = pk[pos] == self.ccd_keys_sorted
            self.ccd_dhats[self.ccd_by_key[hit]] = self.patch_dhat[pos[hit]]
        self.x_anchor = x.copy()
        # the CCD kernel's chain of distance bounds (as the barrier kernel's), none yet
        self.ccd_lb, self.ccd_n_lb = np.zeros(len(nodes)), 0
        self.x_ccd_lb = x.copy()

    def begin_step(self, x: np.ndarray) -> None:
        """Track the pairs within ``dhat + margin``. The CCD set holds every pair within
        ``ccd_reach`` of its anchor; while no node is farther than half the difference from the
        anchor, the tracked pairs are among them and only their distances are needed."""
        reach = self.dhat + self.margin
        if self.lagged and _max_path(self.x_anchor, x, self._zero) < 0.5 * (self.ccd_reach - reach):
            d = np.empty(len(self.ccd_nodes))
            node_moves(x, self.x_anchor, self._move)
            _distances(x, self.ccd_nodes, self.ccd_kinds, reach, self._move, self.ccd_d, d)
        else:
            self._anchor(x, *self._pairs(x, self._zero, self.ccd_reach, self.ccd_reach))
            d = self.ccd_d  # exact, ascending
        # the pairs within reach in ascending distance (the order the barrier kernel sums them
        # in; a stable sort: from the anchor's ascending distances, ties keep the search's order)
        near = d < reach
        sel = np.flatnonzero(near)
        sel = sel[np.argsort(d[sel], kind="stable")]
        nodes, kinds, keys, d = self.ccd_nodes[sel], self.ccd_kinds[sel], self.ccd_keys[sel], d[sel]
        dhats = self.ccd_dhats[sel]
        keys_sorted = self.ccd_keys_sorted[near[self.ccd_by_key]]
        self._set(nodes, kinds, keys, dhats, keys_sorted)
        self.x_start = x.copy()
        # the barrier kernel's chain of distance lower bounds starts from the distances here
        self.lb = d
        self.x_lb = x.copy()
        self.lagged = True

    def accept(self, x: np.ndarray) -> bool:
        # a pair untracked over the step started at least dhat + margin apart: it cannot have come
        # within dhat unless some node moved half the margin
        if _max_path(self.x_start, x, self._zero) < 0.5 * self.margin:
            return True
        move_max = node_moves(x, self.x_anchor, self._move)
        if move_max < 0.5 * (self.ccd_reach - self.dhat):
            # every pair within dhat at x is in the CCD set: those outside it were at least
            # ccd_reach apart at its anchor, and no node has moved half the difference since
            near = np.empty(len(self.ccd_nodes), np.bool_)
            _within(x, self.ccd_nodes, self.ccd_kinds, self.dhat, self._move, move_max, self.ccd_d,
                    near)
            keys = self.ccd_keys[near]
        else:
            keys = self._pairs(x, self._zero, self.dhat, self.dhat)[2]
        if not len(keys):
            return True
        ks = self._keys_sorted
        if not len(ks):
            return False
        pos = np.minimum(np.searchsorted(ks, keys), len(ks) - 1)
        return bool(np.all(ks[pos] == keys))

    def max_step(self, x: np.ndarray, dx: np.ndarray) -> float:
        """Largest fraction (<= 1) of the motion ``dx`` that no pair can cross (ACCD).

        Every admissible pair outside the step's candidates was at least ``dhat + margin``
        apart at the step's start; while no node has moved half that far from there (along
        the whole motion), none of them can touch and the pairs within ``ccd_reach`` at the
        step's start are all that need checking. Beyond, the swept boxes of the whole mesh
        are searched."""
        R = 0.45 * self.ccd_reach
        if not self.lagged or _max_path(x, x, dx) >= R:
            nodes, kinds = self._pairs(x, dx, 1e-9, -1.0)[:2]
            x_ref, d_ref = x, np.full(len(nodes), -1.0)
            lb, n_lb = np.zeros(len(nodes)), 0
        else:
            if _max_path(self.x_anchor, x, dx) >= R:  # re-anchor the set at x
                self._anchor(x, *self._pairs(x, self._zero, self.ccd_reach, self.ccd_reach))
            nodes, kinds = self.ccd_nodes, self.ccd_kinds
            x_ref, d_ref = self.x_anchor, self.ccd_d
            lb, n_lb = self.ccd_lb, self.ccd_n_lb
        if not len(nodes):
            return 1.0
        move, step, move_lb = self._move, self._step, self._move_lb
        move_max = node_moves(x, x_ref, move)
        step_max = node_moves(dx, self._zero, step)
        node_moves(x, self.x_ccd_lb, move_lb)
        t, n_lb = ccd_kernel(x, dx, nodes, kinds, self.s, 1.0, move, move_max, d_ref, step,
                             step_max, lb, move_lb, n_lb)
        if lb is self.ccd_lb:  # the anchored set's bounds now hold at x (the first n_lb)
            self.ccd_n_lb = n_lb
            self.x_ccd_lb[:] = x
        t = float(t)
        self.n_ccd_limited += t < 1.0
        return t

    def forces(self, ctx: EffectContext) -> None:
        if not self.lagged:  # explicit use: detect at every evaluation
            self.begin_step(ctx.x)
            self.lagged = False
        node_moves(ctx.x, self.x_lb, self._move)
        e, dmin = barrier_kernel(ctx.x, self.nodes, self.kinds, self.dhats, self.dhat, self.kappa,
                                 ctx.g, self.w, self.nrm, self.k, self.lb, self._move)
        self.x_lb[:] = ctx.x
        self.min_distance_m = min(self.min_distance_m, dmin)
        if not math.isfinite(e):
            ctx.g[0, 0] = math.nan  # a touching pair: this iterate is rejected
        # only pairs within dhat carry a tangent: the tracked ones beyond it (most of them) would
        # fill the factor with explicit zeros (4x the base pattern's entries, 10x its factor time)
        on = _active(self.k, self.nodes, self.w, self.nrm)
        if len(on[0]):
            ctx.coupling.append(on)
        if self.z_bed is not None:
            e += seabed_kernel(ctx.x, self.z_bed, self.k_bed, ctx.g, ctx.blocks, ctx.block_active)
        ctx.energy["contact"] = e
