"""Sparse pattern built once per topology: COO slots -> CSC data positions.

The Newton matrix is the free-DOF block of the per-triangle 9x9 blocks
(membrane + pressure stiffness), lumped diagonals (mass, damping) and, for
each control volume ``g``, one bordering row and column (its pressure unknown:
``dV_g/dx`` and the fluid compliance). The pattern and the index maps are
computed here once; per Newton iteration a numba kernel scatters values into a
preallocated ``data`` array. Patterns change only when a fold tie releases.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numba import njit

__all__ = ["Pattern", "build_pattern", "scatter_elements", "scatter_diag", "gather_free",
           "scatter_node_blocks", "scatter_coupling_blocks", "union_pattern", "lower_bound",
           "PairPattern", "CoupledMatrix", "apply_couplings", "pair_keys", "csc_residual"]


@dataclass
class Pattern:
    """CSC structure of the bordered Newton matrix and its maps.

    ``n_free`` displacement unknowns, then ``n_border`` pressure unknowns.
    ``free_of`` (n_nodes * 3,) free index of node DOF (-1: fixed).
    ``elem_pos`` (m, 81) data position of each element-block slot (-1: fixed DOF).
    ``diag_pos`` (n_free,) data position of the diagonal. ``node_pos`` (n_nodes, 9)
    data position of each node's own 3x3 block (-1 where fixed).
    ``border_dofs[g]``, ``border_col[g]``, ``border_row[g]``: free DOFs touched by
    group g and the positions of (dof, N+g) and (N+g, dof); ``border_diag[g]``;
    ``border_pair_pos[k]`` the positions of (N+a, N+b) and (N+b, N+a) of coupled pair k.
    """

    n_free: int
    n_border: int
    indptr: np.ndarray
    indices: np.ndarray
    free_of: np.ndarray
    elem_pos: np.ndarray
    diag_pos: np.ndarray
    node_pos: np.ndarray
    border_dofs: list
    border_col: list
    border_row: list
    border_diag: np.ndarray
    border_pair_pos: np.ndarray = None

    @property
    def n(self) -> int:
        return self.n_free + self.n_border

    @property
    def nnz(self) -> int:
        return len(self.indices)

    def matrix(self, data: np.ndarray) -> sp.csc_matrix:
        return sp.csc_matrix((data, self.indices, self.indptr), shape=(self.n, self.n))


def build_pattern(tris: np.ndarray, node_dof: np.ndarray, fixed_dofnode: np.ndarray,
                  tri_group: np.ndarray, n_border: int, border_pairs=()) -> Pattern:
    """Build the pattern. ``node_dof`` maps node -> DOF node (ties share one);
    ``fixed_dofnode`` (n_dofnodes, 3) marks fixed DOFs; ``tri_group`` the bordering
    group of each triangle (-1 none); ``n_border`` the number of pressure unknowns;
    ``border_pairs`` pairs of groups whose pressures couple (orifices): entries (a, b)
    and (b, a) of the pressure block, positions in ``border_pair_pos``."""
    nd = fixed_dofnode.shape[0]
    free_d = -np.ones(nd * 3, np.int64)
    fm = ~fixed_dofnode.ravel()
    n_free = int(fm.sum())
    free_d[fm] = np.arange(n_free)
    free_of = free_d.reshape(nd, 3)[node_dof].ravel()  # per node
    N = n_free + n_border
    edofs = free_of.reshape(-1, 3)[tris].reshape(len(tris), 9)  # (m, 9)
    r = np.repeat(edofs, 9, axis=1)
    c = np.tile(edofs, (1, 9))
    ok = (r >= 0) & (c >= 0)
    keys = [(c[ok].astype(np.int64) * N + r[ok])]
    diag = np.arange(n_free, dtype=np.int64)
    keys.append(diag * N + diag)
    bd = []
    for g in range(n_border):
        d = np.unique(edofs[tri_group == g])
        d = d[d >= 0]
        bd.append(d)
        gi = n_free + g
        keys += [gi * N + d, d * N + gi, np.array([gi * N + gi])]
    for a, b in border_pairs:
        ia, ib = n_free + a, n_free + b
        keys.append(np.array([ia * N + ib, ib * N + ia], np.int64))
    allk = np.unique(np.concatenate(keys))
    cols = allk // N
    rows = allk % N
    indptr = np.zeros(N + 1, np.int64)
    np.add.at(indptr, cols + 1, 1)
    indptr = np.cumsum(indptr)

    def pos(rr, cc):
        k = cc.astype(np.int64) * N + rr
        p = np.searchsorted(allk, k)
        return p

    ep = -np.ones((len(tris), 81), np.int64)
    ep[ok] = pos(r[ok], c[ok])
    nodes = free_of.reshape(-1, 3)
    nr = np.repeat(nodes, 3, axis=1)
    nc = np.tile(nodes, (1, 3))
    nok = (nr >= 0) & (nc >= 0)
    npos = -np.ones(nr.shape, np.int64)
    npos[nok] = pos(nr[nok], nc[nok])
    bcol, brow = [], []
    bdiag = np.zeros(n_border, np.int64)
    for g in range(n_border):
        gi = n_free + g
        d = bd[g]
        bcol.append(pos(d, np.full(len(d), gi)))
        brow.append(pos(np.full(len(d), gi), d))
        bdiag[g] = pos(np.array([gi]), np.array([gi]))[0]
    bpair = np.zeros((len(border_pairs), 2), np.int64)
    for k, (a, b) in enumerate(border_pairs):
        ia, ib = n_free + a, n_free + b
        bpair[k] = pos(np.array([ia, ib]), np.array([ib, ia]))
    return Pattern(n_free, n_border, indptr, rows.astype(np.int32), free_of, ep, pos(diag, diag),
                   npos, bd, bcol, brow, bdiag, bpair)


@njit(cache=True)
def scatter_elements(data, elem_pos, hv):
    """``data[elem_pos[e, k]] += hv[e].flat[k]`` for non-fixed slots."""
    m = elem_pos.shape[0]
    for e in range(m):
        for k in range(81):
            p = elem_pos[e, k]
            if p >= 0:
                data[p] += hv[e, k // 9, k % 9]


@njit(cache=True)
def scatter_diag(data, diag_pos, values):
    for i in range(diag_pos.shape[0]):
        data[diag_pos[i]] += values[i]


@njit(cache=True)
def scatter_node_blocks(data, node_pos, blocks, active):
    """Add each active node's 3x3 block (n, 3, 3) at its diagonal block."""
    for a in range(node_pos.shape[0]):
        if not active[a]:
            continue
        for k in range(9):
            p = node_pos[a, k]
            if p >= 0:
                data[p] += blocks[a, k // 3, k % 3]


@njit(cache=True)
def scatter_coupling_blocks(data, block_of, blockpos, w, nrm, k):
    """Add pair couplings ``k (v v^T)`` with ``v[3a + c] = w[p, a] nrm[p, c]`` (four nodes per
    pair, 12 DOFs). Pair p's node pair (a, b) is block ``block_of[p, 4 a + b]``, whose entry
    (ca, cb) sits at ``data[blockpos[block, ca, cb]]`` (negative: a fixed DOF, dropped)."""
    vv = np.empty(12)
    for p in range(w.shape[0]):
        kp = k[p]
        if kp == 0.0:
            continue
        for a in range(4):
            for c in range(3):
                vv[3 * a + c] = w[p, a] * nrm[p, c]
        for a in range(4):
            for b in range(4):
                blk = block_of[p, 4 * a + b]
                for ca in range(3):
                    vi = kp * vv[3 * a + ca]
                    for cb in range(3):
                        q = blockpos[blk, ca, cb]
                        if q >= 0:
                            data[q] += vi * vv[3 * b + cb]


@njit(cache=True)
def apply_couplings(y, x, free_of, nodes, w, nrm, k):
    """``y += sum_p k_p v_p (v_p . x)`` over the pairs of one coupling (``v_p`` as in
    :func:`scatter_coupling_blocks`; fixed DOFs dropped)."""
    for p in range(w.shape[0]):
        kp = k[p]
        if kp == 0.0:
            continue
        s = 0.0
        for a in range(4):
            for c in range(3):
                f = free_of[3 * nodes[p, a] + c]
                if f >= 0:
                    s += w[p, a] * nrm[p, c] * x[f]
        s *= kp
        for a in range(4):
            for c in range(3):
                f = free_of[3 * nodes[p, a] + c]
                if f >= 0:
                    y[f] += s * w[p, a] * nrm[p, c]


@njit(cache=True)
def csc_residual(indptr, indices, data, x, b):
    """``A x - b`` of the CSC matrix ``(data, indices, indptr)``."""
    y = -b
    for j in range(indptr.shape[0] - 1):
        xj = x[j]
        for p in range(indptr[j], indptr[j + 1]):
            y[indices[p]] += data[p] * xj
    return y


@njit(cache=True)
def pair_keys(nodes, n_nodes, keys, merge):
    """Node-pair keys ``a * n_nodes + b`` of the quadruples ``nodes`` (P, 4), 16 per pair. With
    every key in the sorted ``keys`` (none when it is empty): ``(False, keys, pos)``, ``pos``
    (P * 16) their positions; otherwise ``(True, new, pos)`` with ``new`` the sorted distinct
    keys (merged with ``keys`` if ``merge``)."""
    P = nodes.shape[0]
    nk = np.empty(16 * P, np.int64)
    for p in range(P):
        for a in range(4):
            for b in range(4):
                nk[16 * p + 4 * a + b] = nodes[p, a] * n_nodes + nodes[p, b]
    pos = np.empty(16 * P, np.int64)
    if keys.shape[0] > 0:
        hi = keys.shape[0] - 1
        found = True
        for e in range(16 * P):
            i = lower_bound(keys, 0, hi, nk[e])
            if keys[i] != nk[e]:
                found = False
                break
            pos[e] = i
        if found:
            return False, keys, pos
    srt = np.sort(nk)
    m = keys.shape[0] if merge else 0
    new = np.empty(srt.shape[0] + m, np.int64)
    q, i, j = 0, 0, 0
    while i < srt.shape[0] or j < m:
        if j >= m or (i < srt.shape[0] and srt[i] <= keys[j]):
            v = srt[i]
            i += 1
        else:
            v = keys[j]
            j += 1
        if q == 0 or new[q - 1] != v:
            new[q] = v
            q += 1
    new = new[:q]
    for e in range(16 * P):
        pos[e] = lower_bound(new, 0, q - 1, nk[e])
    return True, new, pos


@njit(cache=True)
def gather_free(gnode, free_of, out):
    """Sum node vectors (n, 3) into the free-DOF vector ``out`` (zeroed here)."""
    out[:] = 0.0
    n = gnode.shape[0]
    for a in range(n):
        for i in range(3):
            f = free_of[a * 3 + i]
            if f >= 0:
                out[f] += gnode[a, i]


@njit(cache=True)
def lower_bound(a, lo, hi, v):
    """First position p in ``lo..hi`` of the sorted ``a`` with ``a[p] >= v``, ``a[hi]`` taken to
    be (it is never read): ``hi`` when every value before it is below ``v``. Callers that look
    up a value known to be present pass the last position; ``hi = len(a)`` is a plain search
    (``np.searchsorted``'s left side)."""
    while lo < hi:
        mid = (lo + hi) // 2
        if a[mid] < v:
            lo = mid + 1
        else:
            hi = mid
    return lo


@njit(cache=True)
def union_pattern(indptr, indices, rows, cols):
    """CSC union of a sorted pattern ``(indptr, indices)`` and the entries ``(rows, cols)``
    (any order, repeats allowed). Returns the union's ``indptr`` and ``indices`` (each
    column sorted), each old entry's position in it and each given entry's position."""
    n = indptr.shape[0] - 1
    E = rows.shape[0]
    start = np.zeros(n + 1, np.int64)
    for e in range(E):
        start[cols[e] + 1] += 1
    for j in range(n):
        start[j + 1] += start[j]
    bucket = np.empty(E, np.int64)
    fill = start[:n].copy()
    for e in range(E):
        c = cols[e]
        bucket[fill[c]] = rows[e]
        fill[c] += 1
    out_ptr = np.zeros(n + 1, np.int64)
    out_idx = np.empty(indices.shape[0] + E, np.int64)
    pos_old = np.empty(indices.shape[0], np.int64)
    q = 0
    for j in range(n):
        s0, s1 = start[j], start[j + 1]
        # the column's new rows, sorted in place (few: insertion sort, no temporary array)
        for t in range(s0 + 1, s1):
            v = bucket[t]
            u = t - 1
            while u >= s0 and bucket[u] > v:
                bucket[u + 1] = bucket[u]
                u -= 1
            bucket[u + 1] = v
        a, a1 = indptr[j], indptr[j + 1]
        k, m = s0, s1
        while a < a1 or k < m:
            if k < m and (a >= a1 or bucket[k] < indices[a]):
                v = bucket[k]
            else:
                v = indices[a]
                pos_old[a] = q
                a += 1
            out_idx[q] = v
            q += 1
            while k < m and bucket[k] == v:
                k += 1
        out_ptr[j + 1] = q
    pos_new = np.empty(E, np.int64)
    for e in range(E):
        pos_new[e] = lower_bound(out_idx, out_ptr[cols[e]], out_ptr[cols[e] + 1] - 1, rows[e])
    return out_ptr, out_idx[:q], pos_old, pos_new


class PairPattern:
    """The node pairs whose 3 x 3 blocks the contact couplings fill (sorted keys
    ``a * n_nodes + b``), fixed while the same pairs stay. The scalar union of these blocks with
    the base pattern is built only when a consumer asks for a CSC matrix (:meth:`union`); the
    block solver merges the node pairs into its block pattern directly."""

    def __init__(self, keys: np.ndarray, n_nodes: int):
        self.keys = keys
        self.n_nodes = n_nodes
        self._union = None

    def union(self, pat: Pattern):
        """``(indptr, indices, pos_base, blockpos)``: the CSC union of ``pat`` and the pairs'
        blocks, the base entries' positions in it and each pair's block positions
        ``blockpos[key, ca, cb]`` (-1 at a fixed DOF). Built once."""
        if self._union is None:
            uk, N, fo = self.keys, self.n_nodes, pat.free_of
            comp = np.arange(3)
            r = fo[3 * (uk // N)[:, None, None] + comp[None, :, None]]
            c = fo[3 * (uk % N)[:, None, None] + comp[None, None, :]]
            r, c = np.broadcast_arrays(r, c)
            valid = (r >= 0) & (c >= 0)
            indptr, indices, pos_base, pos = union_pattern(pat.indptr, pat.indices, r[valid],
                                                           c[valid])
            blockpos = np.full(r.shape, -1, np.int64)
            blockpos[valid] = pos
            self._union = (indptr.astype(np.int32), indices.astype(np.int32), pos_base, blockpos)
        return self._union


class CoupledMatrix:
    """The bordered Newton matrix as the base pattern's CSC matrix (``base``: elements, masses,
    pressures; its pattern fixed per topology) plus the contact couplings ``k v v^T`` of node
    quadruples, whose blocks are the node pairs of ``pairs``. ``couplings`` holds, per coupling,
    ``(nodes (P, 4), block_of (P, 16) -- pair p's node pair (a, b) is key block_of[p, 4 a + b]
    of pairs.keys, w (P, 4), nrm (P, 3), k (P,))``.

    The block solver reads the parts (a new contact pattern is then a merge of a few node
    pairs into its block pattern, not a new scalar union); anything else gets the scalar sum
    from :meth:`tocsc`, built in the same order of additions (base, then the pairs in turn),
    so both see the same numbers."""

    format = "coupled"

    def __init__(self, base: sp.csc_matrix, pattern: Pattern, pairs: PairPattern, couplings):
        self.base = base
        self.pattern = pattern
        self.pairs = pairs
        self.couplings = couplings
        self.shape = base.shape
        self.dtype = base.dtype

    def tocsc(self) -> sp.csc_matrix:
        indptr, indices, pos_base, blockpos = self.pairs.union(self.pattern)
        data = np.zeros(len(indices))
        data[pos_base] = self.base.data
        for _nodes, block_of, w, nrm, k in self.couplings:
            scatter_coupling_blocks(data, block_of, blockpos, w, nrm, k)
        return sp.csc_matrix((data, indices, indptr), shape=self.shape)

    def toarray(self) -> np.ndarray:
        return self.tocsc().toarray()

    def __matmul__(self, x: np.ndarray) -> np.ndarray:
        return self.residual(x, np.zeros(self.shape[0]))

    def residual(self, x: np.ndarray, b: np.ndarray) -> np.ndarray:
        """``A x - b`` (the linear solvers' check), without forming the sum."""
        base = self.base
        y = csc_residual(base.indptr, base.indices, base.data, x, b)
        fo = self.pattern.free_of
        for nodes, _block_of, w, nrm, k in self.couplings:
            apply_couplings(y, x, fo, nodes, w, nrm, k)
        return y

    def copy(self) -> CoupledMatrix:
        """A copy that later iterations' assembly leaves alone."""
        return CoupledMatrix(self.base.copy(), self.pattern, self.pairs,
                             [tuple(np.array(a) for a in c) for c in self.couplings])
