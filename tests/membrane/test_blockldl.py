"""The 3 x 3 block LDL^T against dense solves: node blocks with missing components, the pressure
blocks last and padded, pattern reuse and growth, the SuperLU fallback, and a whole inflation run
against the scalar LDL."""

import math

import numpy as np
import pytest
import scipy.sparse as sp

from seadeploy.physics.inflation.membrane.blockldl import LinearSolverBlockLDL, dof_blocks
from seadeploy.physics.inflation.membrane.linsolve import make_linear_solver


def _block_system(rng, n_nodes=40, n_border=2, missing=5, couplings=60):
    """A bordered system as the membrane's: SPD node blocks (a few nodes with a fixed component,
    so fewer than three unknowns), node-to-node 3 x 3 couplings, one border row/column per
    pressure with a negative compliance on the diagonal."""
    comps = [[0, 1, 2] for _ in range(n_nodes)]
    for a in rng.choice(n_nodes, missing, replace=False):
        comps[a] = sorted(rng.choice(3, int(rng.integers(1, 3)), replace=False).tolist())
    block = np.concatenate([[a] * len(c) for a, c in enumerate(comps)]).astype(np.int64)
    comp = np.concatenate(comps).astype(np.int64)
    nf = len(block)
    pairs = {(a, a) for a in range(n_nodes)}
    for _ in range(couplings):
        a, b = rng.choice(n_nodes, 2, replace=False)
        pairs |= {(a, b), (b, a)}
    R = np.zeros((nf, nf))
    for a, b in pairs:
        ia, ib = np.flatnonzero(block == a), np.flatnonzero(block == b)
        R[np.ix_(ia, ib)] = rng.normal(size=(len(ia), len(ib)))
    K = R @ R.T + nf * np.eye(nf)
    K = np.where(np.abs(K) > 0, K, 0.0)
    B = np.zeros((nf, n_border))
    for g in range(n_border):
        B[rng.choice(nf, nf // 2, replace=False), g] = rng.normal(size=nf // 2)
    C = -np.diag(rng.uniform(0.1, 1.0, n_border))
    A = np.block([[K, B], [B.T, C]])
    g = np.arange(n_border)
    blk = np.r_[block, n_nodes + g // 3]
    cmp = np.r_[comp, g % 3]
    return sp.csc_matrix(A), blk, cmp, n_nodes


@pytest.mark.parametrize("n_border", [0, 1, 2, 4])
@pytest.mark.parametrize("fmt", ["csc", "csr"])
def test_block_ldl_matches_a_dense_solve(n_border, fmt):
    rng = np.random.default_rng(10 + n_border)
    A, blk, cmp, nb = _block_system(rng, n_border=n_border)
    s = LinearSolverBlockLDL()
    s.set_blocks(blk, cmp, nb)
    b = rng.normal(size=A.shape[0])
    x = s.solve(A.asformat(fmt), b)
    assert np.allclose(x, np.linalg.solve(A.toarray(), b), rtol=1e-10, atol=1e-13)
    assert s.n_fallback == 0 and s.n_analyse == 1
    # residual at round-off, as the scalar LDL (each pivot block by substitution)
    assert np.linalg.norm(A @ x - b) < 1e-13 * np.linalg.norm(b) * np.abs(A).max()


def test_block_ldl_reuses_the_analysis_and_reanalyses_a_new_pattern():
    rng = np.random.default_rng(4)
    A, blk, cmp, nb = _block_system(rng)
    s = LinearSolverBlockLDL()
    s.set_blocks(blk, cmp, nb)
    b = rng.normal(size=A.shape[0])
    s.solve(A, b)
    A2 = A.copy()
    A2.data = A2.data * (1.0 + 0.05 * rng.random(A2.nnz))
    A2 = ((A2 + A2.T) * 0.5).tocsc()
    x2 = s.solve(A2, b)
    assert np.allclose(x2, np.linalg.solve(A2.toarray(), b), rtol=1e-10)
    assert s.n_analyse == 1  # same pattern: numeric factorisation only
    # a new coupling between two nodes not coupled before (a contact pair): analysed afresh
    dense = A2.toarray()
    own = np.flatnonzero(blk == 0)
    far = next(a for a in range(1, nb) if not np.any(dense[np.ix_(own, np.flatnonzero(blk == a))]))
    i, j = int(own[0]), int(np.flatnonzero(blk == far)[0])
    dense[i, j] = dense[j, i] = 0.3
    A3 = sp.csc_matrix(dense)
    x3 = s.solve(A3, b)
    assert np.allclose(x3, np.linalg.solve(dense, b), rtol=1e-10)
    assert s.n_analyse == 2 and s.n_fallback == 0


def test_block_ldl_falls_back_on_a_vanishing_pivot():
    """A node block that is regular but has a zero leading entry (no pivoting inside the block):
    the factorisation stops and SuperLU solves it."""
    A = sp.csc_matrix(np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 2.0]]))
    s = LinearSolverBlockLDL()
    s.set_blocks(np.zeros(3, np.int64), np.arange(3), 1)
    b = np.array([1.0, 2.0, 3.0])
    x = s.solve(A, b)
    assert np.allclose(x, [2.0, 1.0, 1.5]) and s.n_fallback == 1


def test_without_blocks_it_is_the_scalar_ldl():
    rng = np.random.default_rng(5)
    A, _blk, _cmp, _nb = _block_system(rng)
    b = rng.normal(size=A.shape[0])
    s = make_linear_solver("block_ldl")
    assert np.allclose(s.solve(A, b), np.linalg.solve(A.toarray(), b), rtol=1e-10)


def test_dof_blocks_of_a_tied_and_clamped_mesh():
    # nodes 0..3; node 0 clamped, node 3 tied to node 1 (shares its DOFs), node 2 with z fixed
    free_of = np.array([-1, -1, -1, 0, 1, 2, 3, 4, -1, 0, 1, 2])
    block, comp, nb = dof_blocks(free_of, 5, 2)
    assert nb == 2
    assert block.tolist() == [0, 0, 0, 1, 1, 2, 2] and comp.tolist() == [0, 1, 2, 0, 1, 0, 1]


def test_an_inflation_run_is_the_same_with_either_ldl():
    """A water fill through a tie release, one run per solver: the Newton paths agree (the
    solutions differ by round-off, which may tip one convergence test) and so do the results."""
    from seadeploy.physics.inflation.membrane.spec import InflationMembraneSpec
    from tests.membrane.test_dynamics import _mesh, _run

    runs = {}
    for name in ("ldl", "block_ldl"):
        spec = InflationMembraneSpec(element_size_m=0.007, linear_solver=name)
        runs[name] = _run(_mesh(), spec=spec, t_end_s=1.5)
    a, b = runs["ldl"], runs["block_ldl"]
    assert abs(a.diagnostics["steps"] - b.diagnostics["steps"]) <= 2
    assert abs(a.newton_iterations - b.newton_iterations) <= 0.02 * a.newton_iterations
    assert len(a.tie_release_times_s) == len(b.tie_release_times_s) == 1
    assert a.tie_release_times_s == pytest.approx(b.tie_release_times_s, abs=1e-3)
    assert math.isclose(a.final_volume_m3, b.final_volume_m3, rel_tol=1e-5)
    # ~1 Pa of gauge pressure here, each converged by Newton to within its 1 Pa tolerance of the
    # step's solution: they agree to twice that (where no convergence test tips, far inside it)
    assert abs(a.final_pressure_Pa - b.final_pressure_Pa) < 2.0 * spec.newton_pressure_tol_Pa
    assert b.diagnostics["linear_fallbacks"] == 0
    # QDLDL orders at every analysis; the block solver keeps its ordering across some
    assert a.diagnostics["linear_orderings"] == a.diagnostics["linear_analyses"]
    assert 1 <= b.diagnostics["linear_orderings"] <= b.diagnostics["linear_analyses"]


def test_block_ldl_sums_duplicate_entries():
    rng = np.random.default_rng(6)
    A, blk, cmp, nb = _block_system(rng, n_nodes=15)
    A.sort_indices()
    counts = np.diff(A.indptr)
    cols = np.repeat(np.arange(A.shape[1]), counts)
    order = np.argsort(np.r_[cols, cols], kind="stable")
    D = sp.csc_matrix((np.r_[0.5 * A.data, 0.5 * A.data][order], np.r_[A.indices, A.indices][order],
                       np.r_[0, np.cumsum(2 * counts)]), shape=A.shape)
    assert not D.has_canonical_format
    s = LinearSolverBlockLDL()
    s.set_blocks(blk, cmp, nb)
    b = rng.normal(size=A.shape[0])
    assert np.allclose(s.solve(D, b), np.linalg.solve(A.toarray(), b), rtol=1e-10)
    assert s.n_fallback == 0


def test_block_ldl_refuses_two_unknowns_in_one_slot():
    with pytest.raises(ValueError, match="same block and component"):
        LinearSolverBlockLDL().set_blocks(np.array([0, 0]), np.array([1, 1]), 1)


def _coupled_integrator(rng):
    """An integrator on a small bladder whose base matrix is symmetric quasi-definite (diagonally
    dominant displacements, negative pressure diagonal), as the Newton matrix."""
    from seadeploy.payload.tube import FilmSpec
    from seadeploy.physics.inflation.membrane.builder import build_model
    from seadeploy.physics.inflation.membrane.effects.base import EffectSet
    from seadeploy.physics.inflation.membrane.fluid import FluidLaw
    from seadeploy.physics.inflation.membrane.integrators import ImplicitIntegrator, StepControl
    from tests.membrane.test_dynamics import _mesh

    mesh = _mesh(segments=(0.02, 0.02), fold=False)
    model = build_model(mesh, FilmSpec())
    integ = ImplicitIntegrator(model, EffectSet([]), FluidLaw("linear", 1025.0), StepControl(),
                               node_mass_kg=model.film_mass_kg)
    pat = integ.set_topology((True,)).pattern
    n = pat.n
    col = np.repeat(np.arange(n), np.diff(pat.indptr))
    S = rng.normal(size=(n, n))
    S = S + S.T
    integ.data[:] = 0.1 * S[pat.indices, col]
    integ.data[pat.diag_pos] = float(n)
    integ.data[pat.border_diag] = -float(n)
    return integ, mesh.n_nodes


def test_block_ldl_solves_the_coupled_matrix_as_its_scalar_sum():
    """The integrator hands the block solver the base matrix and the contact couplings apart
    (:class:`CoupledMatrix`). Its solution is bit for bit the one of the scalar sum (the same
    additions in the same order); it agrees with a dense solve while the pairs change, a new
    pattern is analysed, and plain base matrices come in between (whose maps a new analysis must
    not leave stale)."""
    rng = np.random.default_rng(8)
    integ, n_nodes = _coupled_integrator(rng)
    pat = integ.topo.pattern
    blocks = dof_blocks(pat.free_of, pat.n_free, pat.n_border)
    s = LinearSolverBlockLDL()
    s.set_blocks(*blocks)
    b = rng.normal(size=pat.n)
    analyses = []
    for trial in range(4):
        integ._step_token += 1  # each trial a new step: its own pairs
        nodes = np.array([rng.choice(n_nodes, 4, replace=False) for _ in range(6)], np.int64)
        integ.coupling = [(nodes, rng.normal(size=(6, 4)), rng.normal(size=(6, 3)),
                           rng.uniform(1.0, 2.0, 6))]
        A = integ._matrix()
        assert A.format == "coupled"
        x = s.solve(A, b)
        dense = A.toarray()
        assert np.allclose(x, np.linalg.solve(dense, b), rtol=1e-9, atol=1e-12), trial
        assert np.array_equal(_with_blocks(blocks).solve(A.tocsc(), b),
                              _with_blocks(blocks).solve(A, b)), trial
        analyses.append(s.n_analyse)
        integ.coupling = []
        base = integ._matrix()
        assert base.format == "csc"
        assert np.allclose(s.solve(base, b), np.linalg.solve(base.toarray(), b), rtol=1e-9,
                           atol=1e-12), trial
    assert analyses[-1] > analyses[0]  # the pairs left the analysed pattern
    assert s.n_fallback == 0


def _with_blocks(blocks):
    s = LinearSolverBlockLDL()
    s.set_blocks(*blocks)
    return s
