"""Benchmark of the membrane inflation engine (not a test).

Reports, each section selectable:

* ``assembly``: CST force + PSD tangent throughput (elements/s), one SuperLU factorisation
  of the bordered Newton matrix, and the default block LDL^T's analysis (once per contact
  pattern) and numeric factorisation + solve (once per Newton iteration), on the seed tube's
  flat bladder refined to ~1k, 10k, 100k elements;
* ``seed``: the seed tube (REFERENCE §1) filled at 3 ml/s at ~1.1k elements: wall time
  over simulated time (target < 0.3), Newton iterations, step cuts, tie releases;
* ``explicit``: explicit central difference vs implicit BDF2 on a short pressurisation
  of one closed chamber (same final volume), and through a tie release of two air-filled
  chambers (the release time against a fine implicit reference), wall times, also as the
  mesh is refined (7 to 1.8 mm, 64 to 1024 elements);
* ``scaling``: how a whole run's cost grows with the element count (the seed tube's first
  1.5 s at 8 to 1.45 mm elements, ~380 to ~10 000 elements): Newton iterations per simulated
  second, wall time per iteration, wall over simulated time, and their log-log slopes;
* ``solvers``: the Newton systems of the seed tube's folded phase (contact pairs coming and
  going), recorded once, then solved in sequence by each linear solver: time per solve and
  the ratio to QDLDL's, measured in one run.

Usage: ``python tools/bench_membrane.py [assembly] [seed] [explicit] [scaling] [solvers]
[--t-end 16] [--sizes-mm 8,4.5] [--window 1.5] [--set FIELD=VALUE ...]`` (``--set``: a
membrane spec field for the seed and scaling runs; ``--sizes-mm`` and ``--window``: the
scaling run's element sizes and simulated time).
Numba compilation is timed separately (first call) from the steady state.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np


def bench_assembly(sizes=(1_000, 10_000, 100_000)):
    from seadeploy.payload.tube import FilmSpec
    from seadeploy.physics.inflation.membrane.assembly import scatter_elements
    from seadeploy.physics.inflation.membrane.blockldl import dof_blocks
    from seadeploy.physics.inflation.membrane.builder import build_model, build_topology
    from seadeploy.physics.inflation.membrane.energy import membrane_eval
    from seadeploy.physics.inflation.membrane.linsolve import blas_pinned, make_linear_solver
    from seadeploy.physics.inflation.membrane.mesh import mesh_bladder

    # the seed tube's flat bladder (28.7 mm flat width, 0.19 m), refined: a finer mesh of the
    # same structure, as a user would run it (a strip lengthened at a fixed element size
    # instead keeps the factor's bandwidth, and its cost per element, fixed)
    W, L = 0.0287, 0.19
    print("# assembly and factorisation scaling (the seed tube's bladder refined, SVK tension field)")
    print(f"{'elements':>9} {'element':>8} {'dofs':>8} {'assembly_s':>11} {'elem_per_s':>11} "
          f"{'superlu_s':>9} {'bldl_an_s':>9} {'bldl_fs_s':>9} {'nnz':>9} {'pattern_s':>9}")
    for target in sizes:
        es = math.sqrt(2 * W * L * 2 / target)
        mesh = mesh_bladder(W, (L,), es, fold=False)
        model = build_model(mesh, FilmSpec(), wrinkling=True)
        t0 = time.perf_counter()
        topo = build_topology(model, (), bordered=True)
        t_pat = time.perf_counter() - t0
        x = mesh.x0_m.copy()
        x[:, 2] += 1e-4 * np.sin(x[:, 0] * 300)
        m = len(mesh.triangles)
        g = np.zeros_like(x)
        hv = np.zeros((m, 9, 9))
        s1 = np.zeros(m)
        args = (x, mesh.triangles, model.Dminv, model.area, model.thick, model.law, model.E_Pa,
                model.nu, model.delta, model.D, 2, g, hv, s1)
        membrane_eval(*args)  # compile / cache load
        reps = max(1, int(2e5 // m))
        t0 = time.perf_counter()
        for _ in range(reps):
            g[:] = 0.0
            membrane_eval(*args)
        t_asm = (time.perf_counter() - t0) / reps
        data = np.zeros(topo.pattern.nnz)
        scatter_elements(data, topo.pattern.elem_pos, hv)
        data[topo.pattern.diag_pos] += 1.0  # inertia-like regularisation
        # a unit compliance in the pressure's row: a well-posed system that each solver solves
        # to round-off (at -1e-12 the pressure is all but free, the solution ~1e9, and the block
        # solver's residual check sends it to SuperLU at 1k elements); the timings depend on
        # the pattern, not on the values
        data[topo.pattern.border_diag] = -1.0
        bc = topo.pattern.border_col[0]
        data[bc] = -1e-6
        data[topo.pattern.border_row[0]] = -1e-6
        A = topo.pattern.matrix(data)
        b = np.ones(A.shape[0])
        solver = make_linear_solver("superlu")
        with blas_pinned(1):
            solver.solve(A, b)
            # the default solver: its analysis (ordering, symbolic) once per contact pattern,
            # then a numeric factorisation and solve per Newton iteration (best of 3)
            pat = topo.pattern
            blocks = dof_blocks(pat.free_of, pat.n_free, pat.n_border)
            # at the first size a first solver loads the kernels; the next one is timed
            for _ in range(2 if target == sizes[0] else 1):
                bl = make_linear_solver("block_ldl")
                bl.set_blocks(*blocks)
                t0 = time.perf_counter()
                bl.solve(A, b)
                t_first = time.perf_counter() - t0
            t_num = math.inf
            for _ in range(3):
                t0 = time.perf_counter()
                bl.solve(A, b)
                t_num = min(t_num, time.perf_counter() - t0)
            if bl.n_fallback:
                print(f"  (block LDL fell back to SuperLU {bl.n_fallback} times)")
        print(f"{m:9d} {es * 1e3:6.2f}mm {topo.pattern.n:8d} {t_asm:11.4g} {m / t_asm:11.3g} {solver.time_s:9.4g} "
              f"{t_first - t_num:9.3g} {t_num:9.3g} {topo.pattern.nnz:9d} {t_pat:9.3g}")


SEED_EFFECTS = ("wrinkling", "gravity", "buoyancy", "drag", "added_mass", "contact")


def _seed_run(t_end_s: float, element_size_m: float, linear_solver: str | None = None,
              overrides: dict | None = None, without: frozenset = frozenset()):
    """The seed tube filled at 3 ml/s under water with the seed scene's effects, less those
    named in ``without`` (to see what each costs); (effects, spec, result)."""
    from seadeploy.effects import Effect as E
    from seadeploy.payload.tube import TubeSpec
    from seadeploy.physics.inflation.base import InflationConditions, InflowConstant
    from seadeploy.physics.inflation.membrane.spec import InflationMembraneSpec
    from seadeploy.physics.inflation.membrane.tier import InflationMembrane

    effects = frozenset(E(name) for name in SEED_EFFECTS if name not in without)
    spec = InflationMembraneSpec(element_size_m=element_size_m,
                                 **({"linear_solver": linear_solver} if linear_solver else {}),
                                 **(overrides or {}))
    r = InflationMembrane(spec).simulate(TubeSpec(), InflationConditions(), InflowConstant(3e-6),
                                         effects=effects, t_end_s=t_end_s)
    return effects, spec, r


def bench_seed(t_end_s: float, element_size_m: float, linear_solver: str | None = None,
               overrides: dict | None = None, without: frozenset = frozenset()):
    effects, spec, r = _seed_run(t_end_s, element_size_m, linear_solver, overrides, without)
    print(f"# seed tube 1, 3 ml/s, effects {sorted(map(str, effects))}, element {element_size_m} m, "
          f"linear solver {spec.linear_solver}" + (f", {overrides}" if overrides else ""))
    d = r.diagnostics
    print(f"elements {d['n_elements']}, simulated {r.simulated_s:.3f} s, wall {r.wall_s:.2f} s, "
          f"ratio {r.wall_s / max(r.simulated_s, 1e-9):.2f} (target < 0.3)")
    print(f"deployed {r.deployed} at {r.deploy_time_s}, ties {r.tie_release_times_s}, "
          f"failure {r.failure}")
    print(f"steps {d['steps']}, Newton {r.newton_iterations}, cuts {r.step_cuts}, "
          f"linear solve {d['linear_solve_s']:.2f} s ({d['linear_analyses']} analyses, "
          f"{d['linear_orderings']} orderings, {d['contact_patterns']} contact patterns), mass err {r.mass_balance_rel_error:.2e}, "
          f"energy err {r.energy_balance_rel_error:.3g}")
    print(f"far end {r.extension_m:.4f} m from the inlet, unfolded at {r.unfolded_time_s}, "
          f"penetrated faces {r.penetrated_faces}")


SCALING_SIZES_M = (8e-3, 6e-3, 4.5e-3, 3.2e-3, 2.3e-3, 1.45e-3)


def bench_scaling(t_end_s: float = 1.5, sizes_m=SCALING_SIZES_M, overrides: dict | None = None,
                  without: frozenset = frozenset()):
    """How a whole run's cost grows with the element count: the seed tube's first ``t_end_s``
    (the folded phase and the first chamber's fill) at each element size, one after another in
    one run; the growth as log-log slopes against the element count (Newton iterations per
    simulated second, wall time per iteration, wall over simulated time)."""
    _seed_run(0.05, sizes_m[0], overrides=overrides, without=without)  # compile outside the timings
    rows = []
    print(f"# whole-run scaling: seed tube, first {t_end_s:g} s at each element size")
    print(f"{'element':>8} {'elements':>8} {'steps':>6} {'Newton':>7} {'Newton/s':>9} "
          f"{'ms/Newton':>9} {'linear':>7} {'wall/sim':>8}")
    for h in sizes_m:
        _e, _s, r = _seed_run(t_end_s, h, overrides=overrides, without=without)
        d = r.diagnostics
        n_el, nit, sim = d["n_elements"], r.newton_iterations, max(r.simulated_s, 1e-9)
        rows.append((n_el, nit / sim, 1e3 * r.wall_s / max(nit, 1), r.wall_s / sim))
        _n, per_s, ms_it, ratio = rows[-1]
        print(f"{h * 1e3:6.1f}mm {n_el:8d} {d['steps']:6d} {nit:7d} {per_s:9.0f} {ms_it:9.2f} "
              f"{d['linear_solve_s'] / max(r.wall_s, 1e-9):6.0%} {ratio:8.2f}"
              + (f"  failure: {r.failure}" if r.failure else ""))
    a = np.log(np.array(rows))
    slope = [float(np.polyfit(a[:, 0], a[:, k], 1)[0]) for k in (1, 2, 3)]
    print(f"growth with the element count n (log-log slope): Newton per simulated s ~ "
          f"n^{slope[0]:.2f}, wall per iteration ~ n^{slope[1]:.2f}, wall over simulated "
          f"~ n^{slope[2]:.2f}")
    return rows, slope


def bench_solvers(element_size_m: float = 4.5e-3, t_from_s: float = 2.0, n_systems: int = 200):
    """Record the Newton systems of the seed tube from ``t_from_s`` on, then time each solver
    on the same sequence (its analyses included, as in a run)."""
    from seadeploy.effects import Effect as E
    from seadeploy.payload.tube import TubeSpec
    from seadeploy.physics.inflation.base import InflationConditions, InflowConstant
    from seadeploy.physics.inflation.membrane import integrators
    from seadeploy.physics.inflation.membrane.blockldl import dof_blocks
    from seadeploy.physics.inflation.membrane.linsolve import blas_pinned, make_linear_solver
    from seadeploy.physics.inflation.membrane.spec import InflationMembraneSpec
    from seadeploy.physics.inflation.membrane.tier import InflationMembrane

    systems, blocks, now = [], [], [0.0]

    class _Stop(Exception):
        pass

    step, matrix = integrators.ImplicitIntegrator.step, integrators.ImplicitIntegrator._matrix

    def rec_step(self, st, *a):
        now[0] = st.t_s
        if len(systems) >= n_systems:
            raise _Stop
        return step(self, st, *a)

    def rec_matrix(self):
        A = matrix(self)
        if now[0] >= t_from_s and len(systems) < n_systems:
            pat = self.topo.pattern
            systems.append(A.copy())
            blocks.append(dof_blocks(pat.free_of, pat.n_free, pat.n_border))
        return A

    integrators.ImplicitIntegrator.step, integrators.ImplicitIntegrator._matrix = rec_step, rec_matrix
    try:
        effects = frozenset(E(name) for name in SEED_EFFECTS)
        InflationMembrane(InflationMembraneSpec(element_size_m=element_size_m)).simulate(
            TubeSpec(), InflationConditions(), InflowConstant(3e-6), effects=effects,
            t_end_s=t_from_s + 5.0)
    except _Stop:
        pass
    finally:
        integrators.ImplicitIntegrator.step, integrators.ImplicitIntegrator._matrix = step, matrix
    # contact systems come as the base matrix and the couplings (CoupledMatrix): as the
    # integrator hands them over, so each solver sees what it sees in a run
    scalar = [A.tocsc() if A.format == "coupled" else A for A in systems]
    patterns = len({(A.nnz, A.indices.tobytes()) for A in scalar})
    print(f"# linear solvers on {len(systems)} Newton systems of the seed tube from t = {t_from_s} s "
          f"({systems[0].shape[0]} unknowns, {patterns} patterns), element {element_size_m} m")
    rng = np.random.default_rng(0)
    rhs = [rng.normal(size=A.shape[0]) for A in systems]
    rows = []
    with blas_pinned(1):
        for name in ("ldl", "block_ldl", "superlu"):
            for _ in range(2):  # the first pass compiles / loads the kernels
                solver = make_linear_solver(name)
                t0 = time.perf_counter()
                n_set = -1
                for A, b, blk in zip(systems, rhs, blocks):
                    if hasattr(solver, "set_blocks") and n_set != A.shape[0]:  # a new topology
                        solver.set_blocks(*blk)
                        n_set = A.shape[0]
                    x = solver.solve(A, b)
                wall = time.perf_counter() - t0
            res = float(np.linalg.norm(systems[-1] @ x - rhs[-1]) / np.linalg.norm(rhs[-1]))
            rows.append((name, wall, solver))
            print(f"{name:10s} {wall / len(systems) * 1e3:7.3f} ms per solve, analyses "
                  f"{getattr(solver, 'n_analyse', len(systems)):4d}, fallbacks "
                  f"{getattr(solver, 'n_fallback', 0)}, last residual {res:.1e}")
    ref = rows[0][1]
    print("ratio to ldl: " + ", ".join(f"{n} {w / ref:.2f}" for n, w, _ in rows))


_W = 0.0287  # the seed tube's flat width (m)


def _bladder_runs(segments_m, flow_m3ps, fluid, t_end_s, runs, element_size_m=0.007):
    """Each ``(name, spec fields)`` of ``runs`` on an unfolded bladder (7 mm elements unless
    said) under water (wrinkling, drag, added mass), after a short compile run: (elements,
    [(name, result)])."""
    from seadeploy.effects import Effect as E
    from seadeploy.payload.tube import FilmSpec
    from seadeploy.physics.inflation.base import InflationConditions, InflowConstant
    from seadeploy.physics.inflation.membrane.mesh import mesh_bladder
    from seadeploy.physics.inflation.membrane.runner import RunSetup, run_inflation
    from seadeploy.physics.inflation.membrane.spec import InflationMembraneSpec

    mesh = mesh_bladder(_W, segments_m, element_size_m, fold=False)
    eff = frozenset({E.WRINKLING, E.DRAG, E.ADDED_MASS})
    cond = InflationConditions(on_seabed=False)
    setup = RunSetup(added_mass_length_m=_W / math.pi / 2)
    rows = []
    for name, kw in runs:
        spec = InflationMembraneSpec(element_size_m=element_size_m, stop_when_deployed=False, **kw)
        for t in (min(t_end_s, 1e-3), t_end_s):  # compile, then the timed run
            r = run_inflation(mesh, FilmSpec(), cond, InflowConstant(flow_m3ps), effects=eff,
                              spec=spec, t_end_s=t, fluid=fluid, setup=setup)
        rows.append((name, r))
    return len(mesh.triangles), rows


def bench_explicit(t_end_s: float = 0.02):
    n, rows = _bladder_runs((0.015,), 3e-6, "water", t_end_s, [
        ("bdf2", {}),
        ("explicit dt=5e-7", {"integrator": "explicit", "dt_s": 5e-7}),
        ("explicit x100 mass, dt=4e-6", {"integrator": "explicit", "dt_s": 4e-6,
                                         "mass_scaling": 100})])
    print(f"# explicit vs implicit: one closed chamber ({n} elements), 3 ml/s for {t_end_s} s")
    ref = rows[0][1].final_volume_m3
    for name, r in rows:
        print(f"{name:28s} wall {r.wall_s:7.3f} s  volume err vs bdf2 {abs(r.final_volume_m3 / ref - 1):.2e}"
              f"  final p {r.final_pressure_Pa:10.1f} Pa  steps {r.diagnostics['steps']}"
              f"  energy err {r.energy_balance_rel_error:.1e}")
    bench_explicit_tie()


def bench_explicit_tie(t_end_s: float = 0.1):
    """A tie release both tiers can run: two air-filled chambers (a soft fluid mode, so the
    explicit tier runs unscaled) at 30 ml/s; the release time against the implicit tier's at
    0.125 ms steps (0.25 ms gives the same)."""
    hold = {"tie_release_hold_s": 5e-3}
    n, rows = _bladder_runs((0.015, 0.015), 3e-5, "air", t_end_s, [
        ("bdf2 dt=0.125 ms (reference)", {"dt_s": 1.25e-4, "dt_max_s": 1.25e-4, **hold}),
        ("bdf2 dt=0.25 ms", {"dt_s": 2.5e-4, "dt_max_s": 2.5e-4, **hold}),
        ("bdf2 (default steps)", hold),
        ("explicit dt=25 us", {"integrator": "explicit", "dt_s": 2.5e-5, **hold}),
        ("explicit dt=10 us", {"integrator": "explicit", "dt_s": 1e-5, **hold})])
    print(f"# explicit vs implicit through a tie release: two air-filled chambers ({n} elements), "
          f"30 ml/s, hold {hold['tie_release_hold_s'] * 1e3:g} ms")
    t_ref = rows[0][1].tie_release_times_s[0] if rows[0][1].tie_release_times_s else math.nan
    for name, r in rows:
        t = r.tie_release_times_s[0] if r.tie_release_times_s else math.nan
        print(f"{name:32s} wall {r.wall_s:7.3f} s  tie release {t:.5f} s  "
              f"(err {abs(t / t_ref - 1):.2e})  steps {r.diagnostics['steps']}  "
              f"failure {r.failure}")


def bench_explicit_refinement(sizes_m=(7e-3, 3.5e-3, 2.5e-3, 1.8e-3), t_end_s: float = 0.1):
    """The tie release of :func:`bench_explicit_tie` as the mesh is refined: the implicit tier
    at fixed 0.25 ms steps against the explicit tier at the step its stability allows (25 us at
    7 mm, in proportion to the element size), each release time against implicit 0.125 ms steps
    on the same mesh. The wall-time ratio as the element count grows: the explicit step shrinks
    with the element, the implicit one does not."""
    hold = {"tie_release_hold_s": 5e-3}
    print("# explicit vs implicit under refinement: the two-chamber air tie release, 30 ml/s")
    print(f"{'element':>8} {'elements':>8} {'implicit 0.25 ms':>17} {'err':>8} "
          f"{'explicit':>9} {'dt':>7} {'err':>8} {'explicit / implicit':>20}")
    for h in sizes_m:
        dt_x = 2.5e-5 * h / 7e-3
        n, rows = _bladder_runs((0.015, 0.015), 3e-5, "air", t_end_s, [
            ("ref", {"dt_s": 1.25e-4, "dt_max_s": 1.25e-4, **hold}),
            ("implicit", {"dt_s": 2.5e-4, "dt_max_s": 2.5e-4, **hold}),
            ("explicit", {"integrator": "explicit", "dt_s": dt_x, **hold})], element_size_m=h)
        r = dict(rows)
        t = {k: (v.tie_release_times_s[0] if v.tie_release_times_s else math.nan)
             for k, v in r.items()}
        print(f"{h * 1e3:6.1f}mm {n:8d} {r['implicit'].wall_s:15.2f} s {abs(t['implicit'] / t['ref'] - 1):8.1e} "
              f"{r['explicit'].wall_s:7.2f} s {dt_x * 1e6:5.1f}us {abs(t['explicit'] / t['ref'] - 1):8.1e} "
              f"{r['explicit'].wall_s / r['implicit'].wall_s:20.2f}"
              + (f"  failure: {r['explicit'].failure}" if r["explicit"].failure else ""))


def _value(text: str):
    """A --set value: int, float, true/false, or the string itself (the spec validates it)."""
    for conv in (int, float):
        try:
            return conv(text)
        except ValueError:
            pass
    return {"true": True, "false": False}.get(text.lower(), text)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("sections", nargs="*", default=["assembly", "seed", "explicit"])
    ap.add_argument("--t-end", type=float, default=16.0)
    ap.add_argument("--element-size", type=float, default=4.5e-3)
    ap.add_argument("--max-elements", type=int, default=100_000)
    ap.add_argument("--sizes-mm", default=None,
                    help="the scaling run's element sizes, comma-separated (default "
                         "8,6,4.5,3.2,2.3,1.45: ~380 to ~10 000 elements)")
    ap.add_argument("--window", type=float, default=1.5,
                    help="the scaling run's simulated time per size (s)")
    ap.add_argument("--linear-solver", default=None,
                    help="the seed run's Newton solver (default: the spec's)")
    ap.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                    help="a membrane spec field for the seed run (repeatable), e.g. "
                         "--set newton_force_rtol=1e-2")
    ap.add_argument("--without", action="append", default=[], choices=SEED_EFFECTS,
                    metavar="EFFECT",
                    help="drop one of the seed run's effects (repeatable), to see what it costs: "
                         + ", ".join(SEED_EFFECTS))
    a = ap.parse_args()
    without = frozenset(a.without)
    overrides = {}
    for item in a.set:
        key, sep, value = item.partition("=")
        if not sep:
            ap.error(f"--set {item!r}: expected FIELD=VALUE")
        overrides[key] = _value(value)
    if "assembly" in a.sections:
        bench_assembly(tuple(s for s in (1_000, 10_000, 100_000) if s <= a.max_elements))
    if "explicit" in a.sections:
        bench_explicit()
        bench_explicit_refinement()
    if "seed" in a.sections:
        bench_seed(a.t_end, a.element_size, a.linear_solver, overrides, without)
    if "scaling" in a.sections:
        sizes = SCALING_SIZES_M
        if a.sizes_mm:
            try:
                sizes = tuple(float(v) * 1e-3 for v in a.sizes_mm.split(","))
            except ValueError:
                ap.error(f"--sizes-mm {a.sizes_mm!r}: expected element sizes in mm, "
                         "comma-separated, e.g. 8,4.5")
            if min(sizes) <= 0.0:
                ap.error(f"--sizes-mm {a.sizes_mm!r}: element sizes must be positive")
        bench_scaling(a.window, sizes, overrides=overrides, without=without)
    if "solvers" in a.sections:
        bench_solvers(a.element_size)


if __name__ == "__main__":
    main()
