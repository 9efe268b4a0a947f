"""Barrier contact: steps that would carry film through film are stopped short, including the
edge-through-face crossing that node-to-face contact cannot see, and a folded tube filled with
contact on ends with no face inside another part of the film (winding number, independent of
the contact code)."""

import numpy as np
import pytest

from seadeploy.effects import Effect as E
from seadeploy.physics.inflation.membrane.effects.barrier import EffectBarrierContact
from seadeploy.physics.inflation.membrane.penetration import penetrated_faces
from seadeploy.physics.inflation.membrane.spec import InflationMembraneSpec

from .test_dynamics import ES, UNDERWATER, _mesh, _run

# layer 0: a triangle in z = 0; layer 1: a long thin triangle whose lower edge lies 0.1 above it,
# crossing over the triangle with both of its ends outside the triangle's footprint
X = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0],
              [-0.5, 0.3, 0.1], [1.5, 0.3, 0.1], [0.5, 0.3, 0.6]])
TRIS = np.array([[0, 1, 2], [3, 4, 5]])


def _effect():
    return EffectBarrierContact(TRIS, X, kappa_N_per_m=1.0, dhat_m=0.01, exclude_m=0.0,
                                seabed_z_m=None, seabed_stiffness_N_per_m=0.0,
                                node_layer=np.array([0, 0, 0, 1, 1, 1]), tri_layer=np.array([0, 1]))


def test_ccd_stops_an_edge_before_it_cuts_through_a_face():
    """Moving the upper triangle down by 0.4 would carry its lower edge through the triangle below
    at t = 0.25 (no vertex of it ever lies over that triangle). The admitted step ends before it."""
    eff = _effect()
    eff.begin_step(X)
    dx = np.zeros_like(X)
    dx[3:, 2] = -0.4
    t = eff.max_step(X, dx)
    assert 0.85 * 0.25 < t < 0.25
    # the vertices alone never see it: each projects outside the lower triangle or lies far above
    assert not any(0.0 <= X[k, 0] <= 1.0 and X[k, 0] + X[k, 1] <= 1.0 and X[k, 2] - 0.4 < 0.0 for k in (3, 4))
    # a motion along the plane crosses nothing
    side = np.zeros_like(X)
    side[3:, 1] = 0.2
    assert eff.max_step(X, side) == 1.0


def test_barrier_repels_and_is_infinite_at_contact():
    """Within dhat the barrier pushes the upper edge up (and the lower triangle down), with zero net
    force (action = reaction), harder the closer they are."""
    from seadeploy.physics.inflation.membrane.effects.base import EffectContext

    eff = _effect()
    x = X.copy()
    x[3:, 2] -= 0.095  # edge 5 mm above the triangle, inside dhat = 10 mm
    eff.begin_step(x)
    n = len(x)
    ctx = EffectContext(x, np.zeros_like(x), 1.0, np.zeros((n, 3)), np.zeros((n, 3, 3)),
                        np.zeros(n, bool), np.zeros((n, 3)))
    eff.forces(ctx)
    force = -ctx.g
    assert ctx.energy["contact"] > 0.0
    assert force[3:, 2].sum() > 0.0 and force[:3, 2].sum() < 0.0
    assert np.allclose(force.sum(axis=0), 0.0, atol=1e-12)
    # closer, the energy and the push grow without bound (barrier(0) = inf: test_proximity)
    energy, push = [], []
    for gap in (5e-3, 1e-4, 1e-7):
        x[3:5, 2] = gap
        ctx = EffectContext(x, np.zeros_like(x), 1.0, np.zeros((n, 3)), np.zeros((n, 3, 3)),
                            np.zeros(n, bool), np.zeros((n, 3)))
        eff.forces(ctx)
        energy.append(ctx.energy["contact"])
        push.append(-ctx.g[3:, 2].sum())
    assert energy[0] < energy[1] < energy[2] and push[0] < push[1] < push[2]
    assert push[2] > 1e3 * push[0]


def test_folded_tube_filled_with_contact_never_passes_through_itself():
    """Two-segment Z-fold (6 cm) filled with contact through its tie release: no face of the film
    ends up inside another part of it (generalised winding number) and the tube opens out of its
    packed 3 cm. (The penalty contact fails this case: 16 penetrated faces, the layers lock and
    the first chamber bursts at 3.7 s.)"""
    mesh = _mesh(segments=(0.03, 0.03), fold=True)
    r = _run(mesh, effects=UNDERWATER | {E.CONTACT, E.GRAVITY, E.BUOYANCY}, t_end_s=4.0,
             spec=InflationMembraneSpec(element_size_m=ES, stop_when_deployed=False))
    assert r.failure is None
    assert r.penetrated_faces == 0
    assert len(r.tie_release_times_s) == 1 and r.extension_m > 0.75 * 0.06
    # the layers did come into contact (within dhat), and never touched
    assert 0.0 < r.diagnostics["contact_min_gap_m"] < InflationMembraneSpec().contact_thickness_m
    assert r.mass_balance_rel_error < 1e-9
    assert r.effect_cost_s[str(E.CONTACT)] > 0.0
    x = r.diagnostics["final_x_m"]
    assert penetrated_faces(x, mesh.triangles) == 0 and np.all(np.isfinite(x))


def test_contact_model_choice():
    """Implicit runs get the barrier by default, ``contact_model: penalty`` the seed's penalty, and
    the explicit integrator (fixed step: nothing to cut at an impact) always the penalty."""
    from seadeploy.payload.tube import FilmSpec
    from seadeploy.physics.inflation.base import InflationConditions
    from seadeploy.physics.inflation.membrane.builder import build_model
    from seadeploy.physics.inflation.membrane.effects import EffectContact
    from seadeploy.physics.inflation.membrane.runner import RunSetup, build_effects, make_fluid

    mesh = _mesh(segments=(0.03, 0.03), fold=True)
    model = build_model(mesh, FilmSpec(), wrinkling=True, smoothing_strain=1e-5)
    cond = InflationConditions(on_seabed=False)
    kinds = {}
    for label, spec in (("implicit", InflationMembraneSpec(element_size_m=ES)),
                        ("penalty", InflationMembraneSpec(element_size_m=ES, contact_model="penalty")),
                        ("explicit", InflationMembraneSpec(element_size_m=ES, integrator="explicit"))):
        eff = build_effects(frozenset({E.CONTACT}), model, cond, spec, make_fluid("water", spec, cond),
                            RunSetup())
        kinds[label] = type(next(iter(eff))).__name__
    assert kinds == {"implicit": EffectBarrierContact.__name__, "penalty": EffectContact.__name__,
                     "explicit": EffectContact.__name__}


def test_newton_matrix_carries_exactly_the_current_contact_pairs():
    """The assembled Newton matrix is the base matrix plus sum k v v^T over the pairs handed in at
    this iterate (v = w (x) n on the pair's free DOFs), also when a later iterate of the same step
    hands in a different set of pairs of the same count (the pattern maps must follow the pairs,
    not their number)."""
    from seadeploy.payload.tube import FilmSpec
    from seadeploy.physics.inflation.membrane.builder import build_model
    from seadeploy.physics.inflation.membrane.effects.base import EffectSet
    from seadeploy.physics.inflation.membrane.fluid import FluidLaw
    from seadeploy.physics.inflation.membrane.integrators import ImplicitIntegrator, StepControl

    mesh = _mesh(segments=(0.02, 0.02), fold=False)
    model = build_model(mesh, FilmSpec())
    integ = ImplicitIntegrator(model, EffectSet([]), FluidLaw("linear", 1025.0), StepControl(),
                               node_mass_kg=model.film_mass_kg)
    pat = integ.set_topology((True,)).pattern
    rng = np.random.default_rng(3)
    integ.data[:] = rng.normal(size=pat.nnz)
    base = pat.matrix(integ.data).toarray()
    fo = pat.free_of.reshape(-1, 3)
    n = mesh.n_nodes
    for trial in range(3):  # same step, same pair count, different pairs
        nodes = np.array([rng.choice(n, 4, replace=False) for _ in range(5)], np.int64)
        w = rng.normal(size=(5, 4))
        nrm = rng.normal(size=(5, 3))
        k = rng.uniform(1.0, 2.0, 5)
        integ.coupling = [(nodes, w, nrm, k)]
        M = integ._matrix()
        A = M.toarray()
        ref = base.copy()
        for q in range(5):
            v = np.zeros(len(ref))
            for a in range(4):
                for i in range(3):
                    if fo[nodes[q, a], i] >= 0:
                        v[fo[nodes[q, a], i]] += w[q, a] * nrm[q, i]
            ref += k[q] * np.outer(v, v)
        assert np.allclose(A, ref, rtol=0, atol=1e-12 * np.abs(ref).max()), trial
        # its product (the linear solvers' residual check) is the same matrix's
        u = rng.normal(size=len(ref))
        assert np.allclose(M @ u, ref @ u, rtol=0, atol=1e-12 * np.abs(ref @ u).max()), trial


# the same two triangles as one patch of film (their rest positions within exclude_m): the lower
# triangle and, over it, a flap folded up from the same rest place
REF = X * [1.0, 1.0, 0.0]


def _patch_effect(x_init, **kw):
    return EffectBarrierContact(TRIS, REF, kappa_N_per_m=1.0, dhat_m=0.01, exclude_m=2.0,
                                seabed_z_m=None, seabed_stiffness_N_per_m=0.0,
                                node_layer=np.array([0, 0, 0, 1, 1, 1]), tri_layer=np.array([0, 1]),
                                x_init_m=x_init, **kw)


def _push(eff, x):
    from seadeploy.physics.inflation.membrane.effects.base import EffectContext

    eff.begin_step(x)
    n = len(x)
    ctx = EffectContext(x, np.zeros_like(x), 1.0, np.zeros((n, 3)), np.zeros((n, 3, 3)),
                        np.zeros(n, bool), np.zeros((n, 3)))
    eff.forces(ctx)
    return -ctx.g[3:, 2].sum()


def test_one_patch_folded_over_itself_cannot_pass_through_itself():
    """Pairs of one patch skip contact in the rest state's neighbourhood. Where the initial state
    holds them apart (here the flap's edge 0.1 above, beyond 2 dhat) they are guarded as any
    other pair: the step through the triangle is stopped short (without the initial state it is
    not), and the barrier pushes within dhat."""
    dx = np.zeros_like(X)
    dx[3:, 2] = -0.4
    blind = _patch_effect(None)
    blind.begin_step(X)
    assert blind.max_step(X, dx) == 1.0
    eff = _patch_effect(X)
    eff.begin_step(X)
    assert 0.85 * 0.25 < eff.max_step(X, dx) < 0.25
    x = X.copy()
    x[3:, 2] -= 0.095
    assert _push(eff, x) > 0.0 and _push(blind, x) == 0.0


def test_a_thin_chamber_s_sheets_are_guarded_within_half_their_initial_gap():
    """Two sheets of one patch that start 4 mm apart (below 2 dhat = 20 mm): unguarded by default;
    with ``guard_thin`` the pair acts within half its initial gap (2 mm) at kappa dhat / 2 mm, so
    at half that reach it pushes exactly as a full pair does at half of dhat."""
    x_thin = X.copy()
    x_thin[3:, 2] -= 0.096  # the flap's edge 4 mm above the triangle
    x = X.copy()
    x[3:, 2] -= 0.099  # 1 mm: half of the guarded reach
    assert _push(_patch_effect(x_thin), x) == 0.0
    thin = _patch_effect(x_thin, guard_thin=True)
    dx = np.zeros_like(X)
    dx[3:, 2] = -0.4
    thin.begin_step(x_thin)
    assert 0.0 < thin.max_step(x_thin, dx) < 0.01  # stopped within its 4 mm
    x_out = X.copy()
    x_out[3:, 2] -= 0.0975  # 2.5 mm: beyond the guarded reach
    assert _push(thin, x_out) == 0.0
    full = _patch_effect(X)
    x_half = X.copy()
    x_half[3:, 2] -= 0.095  # 5 mm: half of dhat
    assert _push(thin, x) == pytest.approx(_push(full, x_half), rel=1e-9) and _push(thin, x) > 0.0


def test_guarded_sheets_of_the_folded_chambers_do_not_cross():
    """Three-segment Z-fold, 2 s of filling (the first tie releases, the two downstream chambers
    stay folded, their sheets a 20 um film apart). Unguarded, those sheets cross each other
    (faces inside out: what the case exercises); with ``contact_guard_sheets`` none does."""
    mesh = _mesh(segments=(0.03, 0.03, 0.03), fold=True)
    pen = {}
    for guard in (False, True):
        r = _run(mesh, effects=UNDERWATER | {E.CONTACT, E.GRAVITY, E.BUOYANCY}, t_end_s=2.0,
                 spec=InflationMembraneSpec(element_size_m=ES, stop_when_deployed=False,
                                            contact_guard_sheets=guard))
        assert r.failure is None and len(r.tie_release_times_s) == 1
        assert r.mass_balance_rel_error < 1e-9
        pen[guard] = r.penetrated_faces
    assert pen[False] > 0 and pen[True] == 0


def _pressed_sheets():
    """Two wavy disks of film pressed within a few dhat (1e-4 m) of each other."""
    from seadeploy.physics.inflation.membrane.mesh import mesh_disk

    m = mesh_disk(0.01, 0.001)
    nn = len(m.rest_m)
    hi = m.rest_m.copy()
    hi[:, 2] += 2.5e-4 + 1e-4 * np.sin(700 * hi[:, 0])
    x0 = np.vstack([m.rest_m, hi])
    tris = np.vstack([m.triangles, m.triangles + nn])
    eff = EffectBarrierContact(tris, x0, kappa_N_per_m=1.0, dhat_m=1e-4, exclude_m=0.0,
                               seabed_z_m=None, seabed_stiffness_N_per_m=0.0,
                               node_layer=np.repeat([0, 1], nn),
                               tri_layer=np.repeat([0, 1], len(m.triangles)))
    return x0, eff


def test_the_kernel_s_bound_chain_skips_only_pairs_out_of_reach():
    """Over a random walk of iterates (small Newton-like corrections and large jumps) on two
    wavy sheets pressed within a few dhat of each other, the barrier with its chain of distance
    bounds gives the same energy, gradient and tangent as with every pair evaluated afresh at
    each iterate; and it evaluates fewer than half the pairs after the first iterate."""
    from seadeploy.physics.inflation.membrane.effects import barrier as B
    from seadeploy.physics.inflation.membrane.effects.base import EffectContext

    rng = np.random.default_rng(5)
    x0, eff = _pressed_sheets()
    eff.begin_step(x0)
    assert len(eff.nodes) > 100
    n = len(x0)
    x = x0.copy()
    evaluated = []
    for it in range(30):
        step = 2e-5 if it % 7 == 6 else 1e-6
        x = x + step * rng.normal(size=x.shape)
        ctx = EffectContext(x, np.zeros_like(x), 1.0, np.zeros((n, 3)), np.zeros((n, 3, 3)),
                            np.zeros(n, bool), np.zeros((n, 3)))
        move = np.linalg.norm(x - eff.x_lb, axis=1)
        evaluated.append(int(np.count_nonzero(eff.lb - 2 * move[eff.nodes].max(axis=1)
                                              < eff.dhats)))
        eff.forces(ctx)
        g, k = np.zeros((n, 3)), np.zeros(len(eff.nodes))
        e = B.barrier_kernel(x, eff.nodes, eff.kinds, eff.dhats, eff.dhat, eff.kappa, g,
                             np.zeros((len(eff.nodes), 4)), np.zeros((len(eff.nodes), 3)), k,
                             np.full(len(eff.nodes), -1.0), np.zeros(n))[0]
        assert ctx.energy["contact"] == pytest.approx(e, rel=1e-12, abs=0.0)
        np.testing.assert_allclose(ctx.g, g, rtol=0.0, atol=1e-12 * np.abs(g).max())
        np.testing.assert_array_equal(eff.k, k)
    assert e > 0.0  # pairs within reach all along
    # after the first iterate, the small corrections leave most pairs' bounds out of reach
    small = [c for i, c in enumerate(evaluated) if i % 7 not in (0, 6) and i > 0]
    assert max(small) < 0.5 * len(eff.nodes)


def test_the_ccd_kernel_s_bound_chain_gives_the_same_time_of_impact():
    """Over a random walk of iterates, each with a trial motion that closes the sheets (some far
    enough to be cut short), the CCD with its chain of distance bounds admits exactly the step
    that the same kernel without the chain does."""
    from seadeploy.physics.inflation.membrane.effects import barrier as B

    rng = np.random.default_rng(7)
    x0, eff = _pressed_sheets()
    eff.begin_step(x0)
    n = len(x0)
    x = x0.copy()
    limited = 0
    for it in range(30):
        x = x + (1e-5 if it % 5 == 4 else 3e-7) * rng.normal(size=x.shape)
        dx = 2e-6 * rng.normal(size=x.shape)
        c = 6e-5 if it % 3 == 0 else 1e-5  # the sheets toward each other
        dx[n // 2:, 2] -= c
        dx[:n // 2, 2] += c
        t = eff.max_step(x, dx)
        move, step = np.zeros(n), np.zeros(n)
        mm = B.node_moves(x, eff.x_anchor, move)
        sm = B.node_moves(dx, np.zeros_like(dx), step)
        t_ref = B.ccd_kernel(x, dx, eff.ccd_nodes, eff.ccd_kinds, eff.s, 1.0, move, mm, eff.ccd_d,
                             step, sm, np.zeros(len(eff.ccd_d)), np.zeros(n), 0)[0]
        assert t == t_ref
        limited += t < 1.0
    assert 5 <= limited < 30
