"""Sparse LDL^T in 3 x 3 blocks: one block per node (its three displacement components), the
control volumes' pressures packed three to a block and ordered last.

The Newton matrix of the membrane is a node-level pattern of dense 3 x 3 blocks (elements,
lumped masses, contact pairs couple whole nodes), bordered by one row and column per control
volume. A scalar factorisation (QDLDL) pays an index lookup for every multiply-add; here the
elimination runs on the node graph -- a fill-reducing ordering of the nodes (AMD, from QDLDL's
analysis of the node graph), its elimination tree, then an up-looking numeric factorisation
whose every update is a 3 x 3 block product -- and does the same arithmetic with a ninth of the
index work. ``D`` is block diagonal; each 3 x 3 pivot block is kept as its own LDL^T (applied
by substitution, not as an explicit inverse, which loses digits on the film's blocks: in-plane
stiffness against out-of-plane inertia). The pressure blocks come last: their pivots are
the Schur complement of the displacements, the quasi-definite structure's negative part.
Components that carry no unknown (a fixed component of a free node, the padding of the last
pressure block) get a unit diagonal and decouple.

:class:`LinearSolverBlockLDL` keeps the ordering and the symbolic factorisation while the block
pattern stays inside the one analysed (each Newton iteration is a numeric factorisation only);
a solve whose residual is not at round-off is redone with SuperLU, as the scalar LDL does.
A :class:`~.assembly.CoupledMatrix` (the base matrix and the contact couplings apart) is read
in its parts: the base's entries are mapped to their blocks once per topology, a new contact
pattern is a merge of its node pairs into the base's block pattern, and each iteration adds
the base and then the couplings into the block array, as the scalar sum adds them.
"""

from __future__ import annotations

import time

import numpy as np
import scipy.sparse as sp
from numba import njit

from seadeploy.physics.inflation.membrane.assembly import (
    lower_bound,
    scatter_coupling_blocks,
    union_pattern,
)
from seadeploy.physics.inflation.membrane.linsolve import (
    LinearSolverLDL,
    LinearSolverSuperLU,
    checked_or_fallback,
)

__all__ = ["LinearSolverBlockLDL", "dof_blocks", "give_blocks", "REORDER_FILL"]

_UNSET = object()  # no pair pattern mapped yet (None is a matrix without contact pairs)
REORDER_FILL = 1.1  # a kept ordering may factor a new pattern with this much more fill per entry


def dof_blocks(free_of: np.ndarray, n_free: int, n_border: int):
    """Block and component of every unknown of a bordered membrane system, and the number of
    node blocks: a free DOF's block is its node's (tied nodes share their DOFs, so one block),
    a pressure ``g`` is component ``g % 3`` of pressure block ``g // 3`` after the node
    blocks."""
    block = np.full(n_free + n_border, -1, np.int64)
    comp = np.zeros(n_free + n_border, np.int64)
    fo = free_of.reshape(-1, 3)
    node, c = np.nonzero(fo >= 0)  # in node order
    d = fo[node, c]
    # a DOF's owner is the first node that carries it
    dofs, at = np.unique(d, return_index=True)
    first = np.full(n_free, -1, np.int64)
    first[dofs] = node[at]
    comp[dofs] = c[at]
    owners, blk = np.unique(first, return_inverse=True)
    block[:n_free] = blk
    nb = len(owners)
    g = np.arange(n_border)
    block[n_free:] = nb + g // 3
    comp[n_free:] = g % 3
    return block, comp, nb


def give_blocks(solver, pat) -> None:
    """Hand a block solver the node blocks of the unknowns of pattern ``pat`` (a scalar solver
    needs none)."""
    if hasattr(solver, "set_blocks"):
        solver.set_blocks(*dof_blocks(pat.free_of, pat.n_free, pat.n_border))


@njit(cache=True)
def _etree(n, Ap, Ai):
    """Elimination tree and the number of blocks in each column of L, from the upper block
    pattern (column j holds rows i <= j)."""
    parent = np.full(n, -1, np.int64)
    flag = np.full(n, -1, np.int64)
    Lnz = np.zeros(n, np.int64)
    for j in range(n):
        flag[j] = j
        for p in range(Ap[j], Ap[j + 1]):
            i = Ai[p]
            while i < j and flag[i] != j:
                if parent[i] == -1:
                    parent[i] = j
                Lnz[i] += 1
                flag[i] = j
                i = parent[i]
    return parent, Lnz


@njit(cache=True)
def _block_solve(F, b0, b1, b2, out):
    """``out = P^-1 b`` for a 3 x 3 pivot block kept as its LDL^T factors ``F`` (1/d on the
    diagonal, l below)."""
    z1 = b1 - F[1, 0] * b0
    z2 = b2 - F[2, 0] * b0 - F[2, 1] * z1
    w0, w1, w2 = b0 * F[0, 0], z1 * F[1, 1], z2 * F[2, 2]
    w1 -= F[2, 1] * w2
    w0 -= F[1, 0] * w1 + F[2, 0] * w2
    out[0] = w0
    out[1] = w1
    out[2] = w2


@njit(cache=True)
def _factor(n, Ap, Ai, Ax, parent, Lp, Li, Lx, D, Dinv, y, flag, stack, pattern, nxt):
    """Up-looking block LDL^T: row k of L from the sparse triangular solve along the
    elimination tree, ``y_i = L_ki D_i``; every update a 3 x 3 product. False on a singular
    pivot block."""
    for i in range(n):
        nxt[i] = Lp[i]
        flag[i] = -1
    for k in range(n):
        top = n
        flag[k] = k
        Dk = D[k]
        for a in range(3):
            for b in range(3):
                Dk[a, b] = 0.0
        for p in range(Ap[k], Ap[k + 1]):
            i = Ai[p]
            if i == k:
                for a in range(3):
                    for b in range(3):
                        Dk[a, b] = Ax[p, a, b]
                continue
            for a in range(3):
                for b in range(3):
                    y[i, a, b] = Ax[p, b, a]
            ln = 0
            j = i
            while flag[j] != k:
                stack[ln] = j
                ln += 1
                flag[j] = k
                j = parent[j]
            while ln > 0:
                top -= 1
                ln -= 1
                pattern[top] = stack[ln]
        for t in range(top, n):
            i = pattern[t]
            yi = y[i]
            # y_r -= y_i L_q^T over column i's blocks so far: y_i's nine entries held in
            # registers, each update written out (a 3 x 3 loop nest over array views took 1.34x
            # as long at 10k elements, the same sums in the same order)
            a00, a01, a02 = yi[0, 0], yi[0, 1], yi[0, 2]
            a10, a11, a12 = yi[1, 0], yi[1, 1], yi[1, 2]
            a20, a21, a22 = yi[2, 0], yi[2, 1], yi[2, 2]
            for q in range(Lp[i], nxt[i]):
                r = Li[q]
                l00, l01, l02 = Lx[q, 0, 0], Lx[q, 0, 1], Lx[q, 0, 2]
                l10, l11, l12 = Lx[q, 1, 0], Lx[q, 1, 1], Lx[q, 1, 2]
                l20, l21, l22 = Lx[q, 2, 0], Lx[q, 2, 1], Lx[q, 2, 2]
                y[r, 0, 0] -= a00 * l00 + a01 * l01 + a02 * l02
                y[r, 0, 1] -= a00 * l10 + a01 * l11 + a02 * l12
                y[r, 0, 2] -= a00 * l20 + a01 * l21 + a02 * l22
                y[r, 1, 0] -= a10 * l00 + a11 * l01 + a12 * l02
                y[r, 1, 1] -= a10 * l10 + a11 * l11 + a12 * l12
                y[r, 1, 2] -= a10 * l20 + a11 * l21 + a12 * l22
                y[r, 2, 0] -= a20 * l00 + a21 * l01 + a22 * l02
                y[r, 2, 1] -= a20 * l10 + a21 * l11 + a22 * l12
                y[r, 2, 2] -= a20 * l20 + a21 * l21 + a22 * l22
            q = nxt[i]
            nxt[i] += 1
            Li[q] = k
            Lk = Lx[q]
            for a in range(3):
                _block_solve(Dinv[i], yi[a, 0], yi[a, 1], yi[a, 2], Lk[a])
            for a in range(3):
                y0, y1, y2 = yi[a, 0], yi[a, 1], yi[a, 2]
                for b in range(3):
                    Dk[a, b] -= y0 * Lk[b, 0] + y1 * Lk[b, 1] + y2 * Lk[b, 2]
            for a in range(3):
                for b in range(3):
                    yi[a, b] = 0.0
        # the pivot block's own LDL^T (unit lower l, diagonal d), kept as 1/d and l
        d0 = Dk[0, 0]
        if not (d0 != 0.0 and np.isfinite(d0)):
            return False
        l10 = Dk[1, 0] / d0
        l20 = Dk[2, 0] / d0
        d1 = Dk[1, 1] - l10 * Dk[1, 0]
        if not (d1 != 0.0 and np.isfinite(d1)):
            return False
        l21 = (Dk[2, 1] - l20 * Dk[1, 0]) / d1
        d2 = Dk[2, 2] - l20 * Dk[2, 0] - l21 * l21 * d1
        if not (d2 != 0.0 and np.isfinite(d2)):
            return False
        Dv = Dinv[k]
        Dv[0, 0] = 1.0 / d0
        Dv[1, 1] = 1.0 / d1
        Dv[2, 2] = 1.0 / d2
        Dv[1, 0] = l10
        Dv[2, 0] = l20
        Dv[2, 1] = l21
    return True


@njit(cache=True)
def _solve(n, Lp, Li, Lx, Dinv, x):
    """``x <- (L D L^T)^-1 x`` in place (x: (n, 3), permuted block order)."""
    for i in range(n):
        x0, x1, x2 = x[i, 0], x[i, 1], x[i, 2]
        for q in range(Lp[i], Lp[i + 1]):
            r = Li[q]
            L = Lx[q]
            for a in range(3):
                x[r, a] -= L[a, 0] * x0 + L[a, 1] * x1 + L[a, 2] * x2
    for i in range(n):
        _block_solve(Dinv[i], x[i, 0], x[i, 1], x[i, 2], x[i])
    for i in range(n - 1, -1, -1):
        s0, s1, s2 = 0.0, 0.0, 0.0
        for q in range(Lp[i], Lp[i + 1]):
            r = Li[q]
            L = Lx[q]
            s0 += L[0, 0] * x[r, 0] + L[1, 0] * x[r, 1] + L[2, 0] * x[r, 2]
            s1 += L[0, 1] * x[r, 0] + L[1, 1] * x[r, 1] + L[2, 1] * x[r, 2]
            s2 += L[0, 2] * x[r, 0] + L[1, 2] * x[r, 1] + L[2, 2] * x[r, 2]
        x[i, 0] -= s0
        x[i, 1] -= s1
        x[i, 2] -= s2


@njit(cache=True)
def _block_pattern(indptr, indices, block, nbt, col_ptr, cols):
    """Block pattern of a (structurally symmetric) CSC matrix: per block column, its sorted
    block rows, the diagonal included. ``cols[col_ptr[b]:col_ptr[b + 1]]`` are block b's
    columns."""
    mark = np.full(nbt, -1, np.int64)
    ptr = np.zeros(nbt + 1, np.int64)
    out = np.empty(indices.shape[0] + nbt, np.int64)
    q = 0
    for bc in range(nbt):
        s0 = q
        mark[bc] = bc
        out[q] = bc
        q += 1
        for t in range(col_ptr[bc], col_ptr[bc + 1]):
            c = cols[t]
            for p in range(indptr[c], indptr[c + 1]):
                br = block[indices[p]]
                if mark[br] != bc:
                    mark[br] = bc
                    out[q] = br
                    q += 1
        out[s0:q] = np.sort(out[s0:q])
        ptr[bc + 1] = q
    return ptr, out[:q]


@njit(cache=True)
def _within(ptr, idx, ptr0, idx0):
    """Whether every entry of block pattern (ptr, idx) is in (ptr0, idx0) (sorted columns)."""
    for j in range(ptr.shape[0] - 1):
        a, a1 = ptr0[j], ptr0[j + 1]
        for p in range(ptr[j], ptr[j + 1]):
            v = idx[p]
            while a < a1 and idx0[a] < v:
                a += 1
            if a == a1 or idx0[a] != v:
                return False
    return True


@njit(cache=True)
def _entry_blocks(indptr, indices, block, comp, ptr0, idx0, csr):
    """For each stored entry of a CSC (or, ``csr``, CSR) matrix whose block pattern is
    ``(ptr0, idx0)``: the index of its block in that pattern and its two components."""
    n = indptr.shape[0] - 1
    m = indices.shape[0]
    eq = np.empty(m, np.int64)
    ca = np.empty(m, np.int64)
    cb = np.empty(m, np.int64)
    for j in range(n):
        for p in range(indptr[j], indptr[j + 1]):
            r, c = (j, indices[p]) if csr else (indices[p], j)
            bc = block[c]
            eq[p] = lower_bound(idx0, ptr0[bc], ptr0[bc + 1] - 1, block[r])
            ca[p] = comp[r]
            cb[p] = comp[c]
    return eq, ca, cb


@njit(cache=True)
def _entry_slots(ptr0, idx0, eq, iperm, Ap, Ai):
    """Slot in the permuted upper pattern ``(Ap, Ai)`` of each entry whose block is ``eq`` in
    ``(ptr0, idx0)``; -1 in the lower one of an off-diagonal pair (its transpose carries it)."""
    qslot = np.full(idx0.shape[0], -1, np.int64)
    for bc in range(ptr0.shape[0] - 1):
        pc = iperm[bc]
        for q in range(ptr0[bc], ptr0[bc + 1]):
            pr = iperm[idx0[q]]
            if pr <= pc:
                qslot[q] = lower_bound(Ai, Ap[pc], Ap[pc + 1] - 1, pr)
    out = np.empty(eq.shape[0], np.int64)
    for e in range(eq.shape[0]):
        out[e] = qslot[eq[e]]
    return out


@njit(cache=True)
def _pair_slots(keys, n_nodes, free_of, block, comp, iperm, Ap, Ai):
    """Position in the flat block array of entry (ca, cb) of each node pair's block (keys
    ``a * n_nodes + b``): ``slot * 9 + 3 comp_a + comp_b``, -1 at a fixed DOF or in the lower
    triangle."""
    out = np.full((keys.shape[0], 3, 3), -1, np.int64)
    for u in range(keys.shape[0]):
        a, b = keys[u] // n_nodes, keys[u] % n_nodes
        for ca in range(3):
            fa = free_of[3 * a + ca]
            if fa < 0:
                continue
            pr = iperm[block[fa]]
            for cb in range(3):
                fb = free_of[3 * b + cb]
                if fb < 0:
                    continue
                pc = iperm[block[fb]]
                if pr > pc:
                    continue
                slot = lower_bound(Ai, Ap[pc], Ap[pc + 1] - 1, pr)
                out[u, ca, cb] = slot * 9 + 3 * comp[fa] + comp[fb]
    return out


@njit(cache=True)
def _scatter(Ax, data, slot, ca, cb, pad_slot, pad_c):
    """The stored entries into the upper block array at their slots (-1: skipped; duplicates
    add up), and a unit diagonal where no unknown is (contact couplings are added after)."""
    Ax[:] = 0.0
    for e in range(data.shape[0]):
        s = slot[e]
        if s >= 0:
            Ax[s, ca[e], cb[e]] += data[e]
    for k in range(pad_slot.shape[0]):
        Ax[pad_slot[k], pad_c[k], pad_c[k]] = 1.0


def _amd(n_nodes: int, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    """Fill-reducing order of a node graph given by the upper triangle of its symmetric
    pattern in CSC order (``rows <= cols``, by column, rows ascending in each, diagonal
    included): QDLDL's AMD, read from its factorisation of a diagonally dominant matrix on that
    graph."""
    import qdldl

    ptr = np.zeros(n_nodes + 1, np.int64)
    np.cumsum(np.bincount(cols, minlength=n_nodes), out=ptr[1:])
    vals = np.where(rows == cols, float(n_nodes + 1), 1.0)
    G = sp.csc_matrix((vals, rows, ptr), shape=(n_nodes, n_nodes))
    return np.asarray(qdldl.Solver(G, upper=True).factors()[2], np.int64)


class LinearSolverBlockLDL:
    """Block LDL^T of bordered membrane systems (see the module docstring). Needs the unknowns'
    blocks (:meth:`set_blocks`); without them it solves with the scalar LDL."""

    name = "block_ldl"

    def __init__(self, residual_rtol: float = 1e-9):
        self.rtol = residual_rtol
        self.fallback = LinearSolverSuperLU("MMD_AT_PLUS_A")
        self._scalar = LinearSolverLDL(residual_rtol)
        self.n_factor = 0
        self.n_analyse = 0
        self.n_fallback = 0
        self.time_s = 0.0
        self._block = None
        self._analysed = False
        self._iperm = None
        self.n_order = 0
        self._base_src = None
        self._pairs_src = _UNSET
        self._slots_gen = -1
        self._nb_src = None

    def set_blocks(self, block: np.ndarray, comp: np.ndarray, n_node_blocks: int) -> None:
        """Block and component (0-2) of every unknown; the blocks from ``n_node_blocks`` on
        (pressures) are ordered last."""
        self._block = np.asarray(block, np.int64)
        self._comp = np.asarray(comp, np.int64)
        self._nbt = int(self._block.max()) + 1 if len(self._block) else 0
        if len(np.unique(self._block * 3 + self._comp)) != len(self._block):
            raise ValueError("two unknowns given the same block and component")
        self._n_node = int(n_node_blocks)
        order = np.argsort(self._block, kind="stable")
        self._cols = order.astype(np.int64)
        self._col_ptr = np.zeros(self._nbt + 1, np.int64)
        np.cumsum(np.bincount(self._block, minlength=self._nbt), out=self._col_ptr[1:])
        self._analysed = False
        self._iperm = None
        self._base_src = None
        self._pairs_src = _UNSET
        self._slots_gen = -1
        self._nb_src = None

    # analysis ---------------------------------------------------------------------------
    @staticmethod
    def _symbolic(iperm, ptr, idx, bc):
        """Upper block pattern under the ordering, elimination tree and L's column pointers."""
        nbt = len(iperm)
        pi, pj = iperm[idx], iperm[bc]
        up = pi <= pj
        ukeys = np.sort(pj[up] * nbt + pi[up])
        Ai = ukeys % nbt
        Ap = np.zeros(nbt + 1, np.int64)
        np.cumsum(np.bincount(ukeys // nbt, minlength=nbt), out=Ap[1:])
        parent, Lnz = _etree(nbt, Ap, Ai)
        Lp = np.zeros(nbt + 1, np.int64)
        np.cumsum(Lnz, out=Lp[1:])
        return ukeys, Ai, Ap, parent, Lp

    def _analyse(self, ptr: np.ndarray, idx: np.ndarray) -> None:
        """Ordering and symbolic factorisation of the block pattern (both triangles). The last
        ordering is kept while it factors the new pattern with little more fill per entry than
        it had when computed (contact pairs come and go a few at a time); otherwise AMD anew."""
        nbt, n_node = self._nbt, self._n_node
        bc = np.repeat(np.arange(nbt, dtype=np.int64), np.diff(ptr))
        sym = None
        if self._iperm is not None:
            sym = self._symbolic(self._iperm, ptr, idx, bc)
            if sym[4][-1] / len(sym[0]) > REORDER_FILL * self._fill:
                sym = None
        if sym is None:
            up = (bc < n_node) & (idx <= bc)  # the node blocks' upper triangle
            perm = _amd(n_node, idx[up], bc[up]) if n_node else np.zeros(0, np.int64)
            perm = np.r_[perm, np.arange(n_node, nbt)]  # pressure blocks last
            self._iperm = np.empty(nbt, np.int64)
            self._iperm[perm] = np.arange(nbt)
            sym = self._symbolic(self._iperm, ptr, idx, bc)
            self._fill = sym[4][-1] / len(sym[0])
            self.n_order += 1
        iperm = self._iperm
        Ai, Ap, parent, Lp = sym[1:]
        ukeys = sym[0]
        self._bpat = (ptr, idx)
        self._Ap, self._Ai, self._parent, self._Lp = Ap, Ai, parent, Lp
        self._Ax = np.zeros((len(Ai), 3, 3))
        self._Li = np.zeros(Lp[-1], np.int64)
        self._Lx = np.zeros((Lp[-1], 3, 3))
        self._D = np.zeros((nbt, 3, 3))
        self._Dinv = np.zeros((nbt, 3, 3))
        self._work = (np.zeros((nbt, 3, 3)), np.zeros(nbt, np.int64), np.zeros(nbt, np.int64),
                      np.zeros(nbt, np.int64), np.zeros(nbt, np.int64))
        # components without an unknown: a unit diagonal
        have = np.zeros((nbt, 3), bool)
        have[self._block, self._comp] = True
        pb, pc = np.nonzero(~have)
        diag = np.searchsorted(ukeys, iperm[pb] * nbt + iperm[pb])
        self._pad = (diag.astype(np.int64), pc.astype(np.int64))
        self._pos = iperm[self._block]
        self.n_analyse += 1

    def _map(self, base, pairs, free_of):
        """The maps of a matrix given as ``base`` (CSC or CSR) and the contact node ``pairs``
        (a :class:`~.assembly.PairPattern`, or None): the base's entries to their blocks (once
        per base pattern), the pairs merged into the base's block pattern (once per pair
        pattern; a new analysis only when the merged pattern leaves the analysed one), and
        both into the analysis's slots (once per analysis)."""
        c = self._base_src
        src = (base.format, base.indptr, base.indices)
        if c is None or c[0] != src[0] or not ((c[1] is src[1] and c[2] is src[2]) or (
                len(c[1]) == len(src[1]) and len(c[2]) == len(src[2])
                and np.array_equal(c[1], src[1]) and np.array_equal(c[2], src[2]))):
            # a CSR matrix's arrays read as CSC are its transpose: the same block pattern here
            ptr0, idx0 = _block_pattern(base.indptr, base.indices, self._block, self._nbt,
                                        self._col_ptr, self._cols)
            self._base_bpat = (ptr0, idx0)
            self._base_eq = _entry_blocks(base.indptr, base.indices, self._block, self._comp,
                                          ptr0, idx0, base.format == "csr")
            self._base_src = src
            self._pairs_src = _UNSET
            self._slots_gen = -1
        if pairs is not self._pairs_src:
            if pairs is None:
                ptr, idx = self._base_bpat
            else:
                nb = self._node_blocks(free_of)
                keys, N = pairs.keys, pairs.n_nodes
                ba, bb = nb[keys // N], nb[keys % N]
                ok = (ba >= 0) & (bb >= 0)
                ptr, idx, _, _ = union_pattern(*self._base_bpat, ba[ok], bb[ok])
            if not self._analysed or not _within(ptr, idx, *self._bpat):
                self._analyse(ptr, idx)
                self._analysed = True
            self._pairs_src = pairs
            self._pair_pos = None
        if self._slots_gen != self.n_analyse:
            self._base_slot = _entry_slots(*self._base_bpat, self._base_eq[0], self._iperm,
                                           self._Ap, self._Ai)
            self._slots_gen = self.n_analyse
        if pairs is not None and self._pair_pos is None:
            self._pair_pos = _pair_slots(pairs.keys, pairs.n_nodes, free_of, self._block,
                                         self._comp, self._iperm, self._Ap, self._Ai)

    def _node_blocks(self, free_of):
        """Block of each node's DOFs (-1 for a node without one), from the DOF map."""
        if self._nb_src is not free_of:
            fo = free_of.reshape(-1, 3)
            free = fo >= 0
            nb = np.full(len(fo), -1, np.int64)
            has = np.flatnonzero(free.any(axis=1))
            nb[has] = self._block[fo[has, np.argmax(free[has], axis=1)]]
            self._nb, self._nb_src = nb, free_of
        return self._nb

    # solve ------------------------------------------------------------------------------
    def solve(self, A, b: np.ndarray) -> np.ndarray:
        if self._block is None or len(self._block) != A.shape[0]:
            return self._scalar.solve(A, b)
        t0 = time.perf_counter()
        if A.format not in ("csc", "csr", "coupled"):
            A = A.tocsc()
        coupled = A.format == "coupled"
        base = A.base if coupled else A
        self._map(base, A.pairs if coupled else None, A.pattern.free_of if coupled else None)
        # the base through its blocks' slots, then each coupling's pairs in turn: the same
        # additions in the same order as the scalar sum (CoupledMatrix.tocsc)
        _scatter(self._Ax, base.data, self._base_slot, *self._base_eq[1:], *self._pad)
        if coupled:
            flat = self._Ax.reshape(-1)
            for _nodes, block_of, w, nrm, k in A.couplings:
                scatter_coupling_blocks(flat, block_of, self._pair_pos, w, nrm, k)
        nbt = self._nbt
        y, flag, stack, pattern, nxt = self._work
        ok = _factor(nbt, self._Ap, self._Ai, self._Ax, self._parent, self._Lp, self._Li, self._Lx,
                     self._D, self._Dinv, y, flag, stack, pattern, nxt)
        x = None
        if ok:
            xb = np.zeros((nbt, 3))
            xb[self._pos, self._comp] = b
            _solve(nbt, self._Lp, self._Li, self._Lx, self._Dinv, xb)
            x = xb[self._pos, self._comp]
            self.n_factor += 1
        return checked_or_fallback(self, A, b, x, t0)
