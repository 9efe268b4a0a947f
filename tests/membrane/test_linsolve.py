"""The LDL^T solver against a dense solve: formats, duplicates, pattern reuse and change."""

import numpy as np
import pytest
import scipy.sparse as sp

from seadeploy.physics.inflation.membrane.linsolve import make_linear_solver


def _system(rng, n=60, density=0.08, border=2):
    """A symmetric indefinite bordered matrix like the membrane's: SPD block, pressure border."""
    R = sp.random(n, n, density=density, random_state=rng)
    K = (R @ R.T + sp.eye(n) * n).tocsr()
    B = sp.random(n, border, density=0.5, random_state=rng)
    C = -sp.eye(border)
    return sp.bmat([[K, B], [B.T, C]]).tocsr()


@pytest.mark.parametrize("fmt", ["csr", "csc", "coo"])
def test_ldl_matches_a_dense_solve(fmt):
    rng = np.random.default_rng(1)
    A = _system(rng)
    b = rng.normal(size=A.shape[0])
    s = make_linear_solver("ldl")
    x = s.solve(A.asformat(fmt), b)
    assert np.allclose(x, np.linalg.solve(A.toarray(), b), rtol=1e-9, atol=1e-12)
    assert s.n_fallback == 0


def test_ldl_reuses_the_analysis_and_reanalyses_a_new_pattern():
    rng = np.random.default_rng(2)
    A = _system(rng)
    s = make_linear_solver("ldl")
    b = rng.normal(size=A.shape[0])
    s.solve(A, b)
    # same pattern, new values: refactor only
    A2 = A.copy()
    A2.data = A2.data * (1.0 + 0.1 * rng.random(A2.nnz))
    A2 = (A2 + A2.T) * 0.5
    x2 = s.solve(A2.tocsr(), b)
    assert np.allclose(x2, np.linalg.solve(A2.toarray(), b), rtol=1e-9)
    # a sub-pattern (entries dropped) fits the analysis
    A3 = A2.tolil()
    A3[0, 1] = 0.0
    A3[1, 0] = 0.0
    A3 = A3.tocsr()
    A3.eliminate_zeros()
    x3 = s.solve(A3, b)
    assert np.allclose(x3, np.linalg.solve(A3.toarray(), b), rtol=1e-9)
    assert s.n_analyse == 1
    # a new coupling outside the pattern: analysed afresh, still right
    A4 = A2.tolil()
    A4[0, A.shape[0] - 3] = A4[A.shape[0] - 3, 0] = 0.5
    A4 = A4.tocsr()
    x4 = s.solve(A4, b)
    assert np.allclose(x4, np.linalg.solve(A4.toarray(), b), rtol=1e-9)
    assert s.n_analyse == 2 and s.n_fallback == 0


def test_ldl_sums_duplicate_entries():
    rng = np.random.default_rng(3)
    A = _system(rng, n=30).tocsc()
    A.sort_indices()
    # every stored entry twice, half the value each: a non-canonical CSC as an assembler may give
    counts = np.diff(A.indptr)
    cols = np.repeat(np.arange(A.shape[1]), counts)
    order = np.argsort(np.r_[cols, cols], kind="stable")
    idx = np.r_[A.indices, A.indices][order]
    dat = np.r_[0.5 * A.data, 0.5 * A.data][order]
    D = sp.csc_matrix((dat, idx, np.r_[0, np.cumsum(2 * counts)]), shape=A.shape)
    assert not D.has_canonical_format and D.nnz == 2 * A.nnz
    b = rng.normal(size=A.shape[0])
    s = make_linear_solver("ldl")
    x = s.solve(D, b)
    assert np.allclose(x, np.linalg.solve(A.toarray(), b), rtol=1e-9)
    assert s.n_fallback == 0


def test_union_pattern_is_the_set_union_and_places_every_entry():
    """The contact couplings' pattern merge against a plain set union: sorted columns, every
    old and every given entry (repeats and entries already present included) at its place."""
    from seadeploy.physics.inflation.membrane.assembly import union_pattern

    rng = np.random.default_rng(7)
    n = 40
    base = sp.random(n, n, density=0.1, random_state=rng, format="csc")
    base.sort_indices()
    old = set(zip(base.indices.tolist(), np.repeat(np.arange(n), np.diff(base.indptr)).tolist()))
    rows = rng.integers(0, n, 300)
    cols = rng.integers(0, n, 300)
    rows[:20], cols[:20] = base.indices[:20], np.repeat(np.arange(n), np.diff(base.indptr))[:20]
    indptr, indices, pos_old, pos_new = union_pattern(base.indptr, base.indices, rows, cols)
    col_of = np.repeat(np.arange(n), np.diff(indptr))
    got = set(zip(indices.tolist(), col_of.tolist()))
    assert got == old | set(zip(rows.tolist(), cols.tolist()))
    assert len(got) == len(indices)  # no duplicates
    assert all(np.all(np.diff(indices[indptr[j]:indptr[j + 1]]) > 0) for j in range(n))
    base_col = np.repeat(np.arange(n), np.diff(base.indptr))
    assert np.array_equal(indices[pos_old], base.indices) and np.array_equal(col_of[pos_old], base_col)
    assert np.array_equal(indices[pos_new], rows) and np.array_equal(col_of[pos_new], cols)


@pytest.mark.parametrize("fmt", ["csc", "csr", "coo"])
def test_a_wrong_solution_is_caught_and_solved_again(fmt):
    """The solvers' check computes ``A x - b`` itself (a kernel for CSC matrices): a finite but
    wrong solution is caught and solved again with the fallback, a right one is kept."""
    from seadeploy.physics.inflation.membrane.linsolve import checked_or_fallback

    rng = np.random.default_rng(12)
    n = 30
    R = sp.random(n, n, density=0.2, random_state=3)
    A = ((R + R.T) + n * sp.eye(n)).asformat(fmt)
    b = rng.normal(size=n)
    x = np.linalg.solve(A.toarray(), b)

    class Solver:
        rtol = 1e-9
        n_fallback = 0
        time_s = 0.0
        fallback = make_linear_solver("superlu")

    s = Solver()
    assert checked_or_fallback(s, A, b, x, 0.0) is x and s.n_fallback == 0
    wrong = x.copy()
    wrong[7] += 1e-6 * np.abs(x).max()
    fixed = checked_or_fallback(s, A, b, wrong, 0.0)
    assert s.n_fallback == 1 and np.allclose(fixed, x, rtol=1e-10, atol=1e-12)
