"""Pluggable sparse linear solvers for the (bordered) Newton systems.

The default, ``block_ldl`` (:mod:`.blockldl`), is an LDL^T in 3 x 3 node blocks: on the seed
tube's recorded systems (1506 unknowns) it solves in 2.4 ms against QDLDL's 5.2 ms
(``tools/bench_membrane.py solvers``, 2026-12-18).
``LinearSolverLDL`` is QDLDL's scalar sparse LDL^T (the factorisation inside OSQP): the
bordered matrix is symmetric and quasi-definite (positive inertia block, non-positive pressure
block), so it factors without pivoting, and the AMD ordering and symbolic analysis are kept
while the sparsity pattern stays inside the one analysed -- each Newton iteration is then a
numeric update only (measured 0.35 ms against SuperLU's 2.8 ms on a 930-unknown tube system).
A solve whose residual is not at round-off (a zero or tiny pivot where the pressure stiffness
makes the block indefinite) is redone with SuperLU. ``LinearSolverSuperLU`` factorises with
SuperLU and the ``MMD_AT_PLUS_A`` column ordering (fastest of SuperLU's orderings for membrane
patterns); ``LinearSolverSpsolve`` is scipy's one-shot ``spsolve`` for comparison. BLAS threads
are pinned for the whole run (:func:`blas_pinned`, threadpoolctl) so that solver work does not
oversubscribe the cores shared with other processes.
"""
from __future__ import annotations

import time

import numpy as np
import scipy.sparse.linalg as spla
from threadpoolctl import threadpool_limits

from seadeploy.physics.inflation.membrane.assembly import csc_residual

__all__ = ["LinearSolverLDL", "LinearSolverSuperLU", "LinearSolverSpsolve", "make_linear_solver",
           "blas_pinned", "checked_or_fallback"]


def blas_pinned(threads: int = 1):
    """Context pinning BLAS/OpenMP threads for a whole run (entering threadpoolctl per
    solve costs ~1 ms of library discovery, more than a small factorisation)."""
    return threadpool_limits(limits=threads)


class LinearSolverSuperLU:
    """SuperLU with a chosen column permutation; keeps timing counters."""

    name = "superlu"

    def __init__(self, permc_spec: str = "MMD_AT_PLUS_A", blas_threads: int = 1,
                 diag_pivot_thresh: float = 0.01):
        self.permc_spec = permc_spec
        # symmetric mode + a small diagonal-pivot threshold keeps the fill-reducing
        # A^T + A ordering (with threshold 1.0 SuperLU's row pivoting wrecks it: 50x fill)
        self.options = ({"SymmetricMode": True, "DiagPivotThresh": diag_pivot_thresh}
                        if permc_spec == "MMD_AT_PLUS_A" else {})
        self.blas_threads = blas_threads
        self.n_factor = 0
        self.time_s = 0.0

    def solve(self, A, b: np.ndarray) -> np.ndarray:
        t0 = time.perf_counter()
        lu = spla.splu(_csc(A), permc_spec=self.permc_spec, options=self.options)
        x = lu.solve(b)
        self.n_factor += 1
        self.time_s += time.perf_counter() - t0
        return x


class LinearSolverSpsolve:
    """scipy ``spsolve`` (SuperLU with COLAMD), for comparison."""

    name = "spsolve"

    def __init__(self, blas_threads: int = 1):
        self.blas_threads = blas_threads
        self.n_factor = 0
        self.time_s = 0.0

    def solve(self, A, b):
        t0 = time.perf_counter()
        x = spla.spsolve(_csc(A), b)
        self.n_factor += 1
        self.time_s += time.perf_counter() - t0
        return x


def _csc(A):
    """``A`` as a CSC matrix (SuperLU's own format); a :class:`~.assembly.CoupledMatrix` (base
    and contact couplings) as its scalar sum."""
    return A if A.format == "csc" else A.tocsc()


def _residual(A, x, b):
    """``A x - b``: a CSC matrix's and a coupled one's in one pass of a kernel each."""
    if A.format == "coupled":
        return A.residual(x, b)
    if A.format == "csc":
        return csc_residual(A.indptr, A.indices, A.data, x, b)
    return A @ x - b


def checked_or_fallback(solver, A, b, x, t0):
    """``x`` when it solves ``A x = b`` to ``solver.rtol`` (finite, residual at round-off), else
    ``solver.fallback``'s solve (counted in ``n_fallback``); adds the time since ``t0``."""
    if x is None or not np.all(np.isfinite(x)) or (
            np.linalg.norm(_residual(A, x, b)) > solver.rtol * max(np.linalg.norm(b), 1e-300)):
        solver.n_fallback += 1
        solver.time_s += time.perf_counter() - t0
        return solver.fallback.solve(A, b)
    solver.time_s += time.perf_counter() - t0
    return x


class LinearSolverLDL:
    """QDLDL LDL^T of the upper triangle, analysed once per sparsity pattern.

    A matrix whose upper-triangle entries all lie in the analysed pattern is scattered into it
    (zeros elsewhere) and refactored numerically; one with new entries (contact candidates
    changing, a tie releasing) is analysed afresh on its own pattern (a pattern that only
    grew would accumulate every contact pair ever seen, and its fill with them).
    """

    name = "ldl"

    def __init__(self, residual_rtol: float = 1e-9):
        import qdldl  # noqa: F401  (fail here, not mid-run, when it is missing)

        self.rtol = residual_rtol
        self.fallback = LinearSolverSuperLU("MMD_AT_PLUS_A")
        self.n_factor = 0
        self.n_analyse = 0
        self.n_fallback = 0
        self.time_s = 0.0
        self._keys = None
        self._solver = None
        self._n = -1
        self._src = None
        self._src_map = None
        self._U = None

    def _map(self, A):
        """Where each stored upper-triangle entry of ``A`` goes in the analysed pattern (a new
        analysis when it does not fit), cached on ``A``'s index arrays: within a step the
        assembler hands over the same pattern arrays every iteration, so this runs once."""
        src = (A.format, A.indptr, A.indices)
        c = self._src
        if c is not None and c[0] == src[0] and (
                (c[1] is src[1] and c[2] is src[2])
                or (len(c[1]) == len(src[1]) and len(c[2]) == len(src[2])
                    and np.array_equal(c[1], src[1]) and np.array_equal(c[2], src[2]))):
            return self._src_map
        # stored entries as (column, row) of a CSC matrix; a CSR matrix's arrays read as CSC are
        # its transpose, the same matrix for the symmetric systems solved here (the residual
        # check below uses A itself)
        n = A.shape[0]
        major = np.repeat(np.arange(n, dtype=np.int64), np.diff(A.indptr))
        minor = A.indices.astype(np.int64)
        up = np.flatnonzero(minor <= major)
        keys = major[up] * n + minor[up]
        canonical = bool(np.all(keys[1:] > keys[:-1]))  # sorted, no duplicates (the assembler's)
        pos = None
        if self._keys is not None and n == self._n:
            pos = np.searchsorted(self._keys, keys)
            pos_c = np.minimum(pos, len(self._keys) - 1)
            if not np.array_equal(self._keys[pos_c], keys):
                pos = None
        if pos is None:
            canon = keys if canonical else np.unique(keys)
            pos = np.arange(len(keys)) if canonical else np.searchsorted(canon, keys)
            self._keys, self._n = canon, n
            self._indices = (canon % n).astype(np.int32)
            self._indptr = np.zeros(n + 1, np.int32)
            np.cumsum(np.bincount(canon // n, minlength=n), out=self._indptr[1:])
            self._U = None
            self._solver = None
        self._src = src
        self._src_map = (up, pos, not canonical)
        return self._src_map

    def solve(self, A, b: np.ndarray) -> np.ndarray:
        import qdldl
        import scipy.sparse as sp

        t0 = time.perf_counter()
        if A.format not in ("csc", "csr"):
            A = A.tocsc()
        up, pos, dup = self._map(A)
        if self._U is None:
            self._U = sp.csc_matrix((np.zeros(len(self._keys)), self._indices, self._indptr),
                                    shape=(self._n, self._n))
        data = self._U.data
        if dup:  # duplicate entries (a non-canonical input) add up
            data[:] = np.bincount(pos, weights=A.data[up], minlength=len(self._keys))
        else:
            data[:] = 0.0
            data[pos] = A.data[up]
        x = None
        try:
            if self._solver is None:
                self._solver = qdldl.Solver(self._U, upper=True)
                self.n_analyse += 1
            else:
                self._solver.update(self._U, upper=True)
            x = self._solver.solve(b)
            self.n_factor += 1
        except (ValueError, RuntimeError):
            self._solver = None
        return checked_or_fallback(self, A, b, x, t0)


def make_linear_solver(name: str):
    """Solver by name: ``block_ldl`` (3 x 3 block LDL^T, SuperLU fallback), ``ldl`` (QDLDL,
    SuperLU fallback), ``superlu`` (MMD_AT_PLUS_A),
    ``superlu_colamd``, ``spsolve``."""
    if name == "block_ldl":
        from seadeploy.physics.inflation.membrane.blockldl import LinearSolverBlockLDL

        return LinearSolverBlockLDL()
    if name == "ldl":
        return LinearSolverLDL()
    if name == "superlu":
        return LinearSolverSuperLU("MMD_AT_PLUS_A")
    if name == "superlu_colamd":
        return LinearSolverSuperLU("COLAMD")
    if name == "spsolve":
        return LinearSolverSpsolve()
    raise ValueError(f"unknown linear solver '{name}'; known: block_ldl, ldl, superlu, "
                     "superlu_colamd, spsolve")
