"""Static (quasi-static) equilibrium under prescribed chamber pressures.

Minimises ``Pi(x) = W(x) - sum_g p_g V_g(x)`` over the free DOFs with a damped
Newton (Levenberg-Marquardt) method: ``(K + mu d) du = -grad``, with ``K`` the
PSD-projected membrane Hessian plus the (indefinite, exact) pressure stiffness
and ``d`` the diagonal of ``K``'s mean. ``mu`` shrinks after a step that lowers
``Pi`` and grows after one that does not, so the slack or flat start (zero
out-of-plane stiffness) and wrinkled states are handled without a singular solve.
Pressures may be ramped over ``load_steps``.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from seadeploy.physics.inflation.membrane.assembly import (
    gather_free,
    scatter_diag,
    scatter_elements,
)
from seadeploy.physics.inflation.membrane.blockldl import give_blocks
from seadeploy.physics.inflation.membrane.builder import MembraneModel, Topology, build_topology
from seadeploy.physics.inflation.membrane.energy import membrane_eval
from seadeploy.physics.inflation.membrane.linsolve import blas_pinned, make_linear_solver
from seadeploy.physics.inflation.membrane.volume import (
    add_pressure_hessian,
    group_centroids,
    group_volume_grads,
    group_volumes,
)

__all__ = ["StaticResult", "solve_static", "potential"]

_FLOOR = 10.0  # margin of the round-off floor over eps |x| max K_ii (floors measured: ~0.1 of it)


@dataclass
class StaticResult:
    """Converged positions and solver statistics."""

    x_m: np.ndarray
    converged: bool
    iterations: int
    residual_N: float
    volumes_m3: np.ndarray
    max_stress_Pa: float
    wall_s: float


class _Work:
    def __init__(self, model: MembraneModel, topo: Topology):
        m = len(model.triangles)
        self.g = np.zeros((model.n_nodes, 3))
        self.hv = np.zeros((m, 9, 9))
        self.s1 = np.zeros(m)
        self.gf = np.zeros(topo.pattern.n_free)
        self.data = np.zeros(topo.pattern.nnz)
        self.vol = np.zeros(topo.n_groups)


def potential(model: MembraneModel, topo: Topology, x, p_group, origin, work: _Work, mode: int):
    """``Pi`` and (mode >= 1) its free-DOF gradient in ``work.gf``, (mode 2) Hessian data."""
    tris = model.triangles
    work.g[:] = 0.0
    if mode == 2:
        work.hv[:] = 0.0
    W = membrane_eval(x, tris, model.Dminv, model.area, model.thick, model.law, model.E_Pa,
                      model.nu, model.delta, model.D, mode, work.g, work.hv, work.s1)
    group_volumes(x, tris, topo.tri_group, origin, work.vol)
    Pi = W - float(np.dot(p_group, work.vol))
    if mode >= 1:
        group_volume_grads(x, tris, topo.tri_group, origin, -p_group, work.g)
        gather_free(work.g, topo.pattern.free_of, work.gf)
    if mode == 2:
        add_pressure_hessian(x, tris, topo.tri_group, origin, -p_group, work.hv)
        work.data[:] = 0.0
        scatter_elements(work.data, topo.pattern.elem_pos, work.hv)
    return Pi


def solve_static(model: MembraneModel, pressures_Pa, *, x0_m=None, topology: Topology | None = None,
                 load_steps: int = 1, force_tol_N: float | None = None, max_iter: int = 400,
                 linear_solver: str = "block_ldl") -> StaticResult:
    """Equilibrium under gauge pressure ``pressures_Pa[g]`` in each chamber group.

    Converged when the largest free-DOF force residual is below ``force_tol_N``
    (default 1e-9 of the largest pressure force on one node) and the last Newton
    step is below 1e-9 of the element size. A tolerance below the force's round-off floor
    (10 eps max|x| max K_ii: ~3e-11 N for the seed tube, whatever the element size; its
    default tolerance at 5 kPa falls below that at ~2 mm elements) is raised to the floor.
    """
    with blas_pinned(1):
        return _solve(model, pressures_Pa, x0_m, topology, load_steps, force_tol_N, max_iter,
                      linear_solver)


def _solve(model, pressures_Pa, x0_m, topology, load_steps, force_tol_N, max_iter, linear_solver):
    t0 = time.perf_counter()
    topo = topology or build_topology(model, tuple(True for _ in model.mesh.ties), bordered=False)
    pat = topo.pattern
    x = (model.mesh.x0_m if x0_m is None else x0_m).astype(float).copy()
    p_final = np.asarray(pressures_Pa, float).reshape(-1)
    if p_final.size == 1 and topo.n_groups > 1:
        p_final = np.full(topo.n_groups, p_final[0])
    origin = np.zeros((topo.n_groups, 3))
    group_centroids(x, model.triangles, topo.tri_group, topo.n_groups, origin)
    wk = _Work(model, topo)
    solver = make_linear_solver(linear_solver)
    give_blocks(solver, pat)
    f_scale = max(float(np.max(np.abs(p_final))) * float(np.max(model.node_area_m2)), 1e-30)
    ftol = force_tol_N if force_tol_N is not None else 1e-9 * f_scale
    xtol = 1e-9 * model.mesh.element_size_m
    free_of = pat.free_of.reshape(-1, 3)
    it_total = 0
    converged = False
    res = np.inf
    mu = 1e-3
    for step in range(1, load_steps + 1):
        p = p_final * step / load_steps
        converged = False
        for _ in range(max_iter):
            it_total += 1
            Pi = potential(model, topo, x, p, origin, wk, 2)
            res = float(np.max(np.abs(wk.gf))) if wk.gf.size else 0.0
            diag = wk.data[pat.diag_pos]
            dscale = max(float(np.mean(np.abs(diag))), 1e-30)
            # the force's round-off floor: a coordinate known to eps |x| moves its node's force
            # by up to K_ii eps |x| (the seed tube's residuals stall at ~2e-12 N, whatever the
            # element size); below it no step lowers the residual, and a tighter tolerance
            # would spin to max_iter (the seed tube at 0.47 mm: 400 iterations, then a failure)
            tol = max(ftol, _FLOOR * np.finfo(float).eps * float(np.max(np.abs(x)))
                      * float(np.max(np.abs(diag), initial=0.0)))
            grad = wk.gf.copy()
            base = wk.data.copy()
            accepted = False
            for _ls in range(30):
                wk.data[:] = base
                scatter_diag(wk.data, pat.diag_pos, np.full(pat.n_free, mu * dscale))
                du = solver.solve(pat.matrix(wk.data), -grad)
                if not np.all(np.isfinite(du)):
                    mu *= 10.0
                    continue
                xt = x.copy()
                m = free_of >= 0
                xt[m] += du[free_of[m]]
                Pt = potential(model, topo, xt, p, origin, wk, 0)
                if Pt <= Pi + 1e-12 * abs(Pi) + 1e-300:
                    accepted = True
                    x = xt
                    mu = max(mu / 4.0, 1e-12)
                    break
                mu *= 8.0
            step_norm = float(np.max(np.abs(du))) if du.size else 0.0
            if not accepted:
                break
            if res < tol and step_norm < xtol:
                converged = True
                break
            if step_norm < 1e-3 * xtol and res < 1e3 * tol:
                converged = True
                break
    potential(model, topo, x, p_final, origin, wk, 1)
    res = float(np.max(np.abs(wk.gf))) if wk.gf.size else 0.0
    return StaticResult(x, converged, it_total, res, wk.vol.copy(), float(np.max(wk.s1)),
                        time.perf_counter() - t0)
