"""Implicit dynamics of the membrane + control volumes (backward Euler, BDF2).

Unknowns per step: the free node positions ``x`` and one gauge pressure ``p_g``
per control-volume group. Residuals

    R_x = M a(x) + dW/dx - sum_g p_g dV_g/dx + (effects)        = 0
    R_g = V_g(x) - V_f(m_g(p_g), p_g)                            = 0

with ``a = alpha^2 (x - x_hat)`` (BE: ``alpha = 1/dt``; BDF2: ``alpha = 3/(2 dt)`` at equal
steps, its variable-step form after a cut or a growth).
The Newton matrix is *bordered* (one row/column per group, pressure scaled by
``P_s``), symmetric and regular whenever the inertia is, however slack the film
-- unlike Sherman-Morrison, which needs an invertible membrane block (DESIGN
trap 1) -- and it contains the incompressible limit (zero compliance). The
rank-one pressure couplings never densify the membrane block.

Fluid mass per group is a state, integrated with the same step (backward
Euler): pumped in (inflow evaluated at the step's start pressure), lost by
leakage (implicit in ``p``), summed exactly when a fold tie releases and two
groups merge -- or, with tie flow ``orifice``, passed between the two chambers of a
released tie through its opening (implicit in both pressures: the orifice couples
them in the pressure block). Newton uses a backtracking line search on a scaled residual
merit; a step that fails is cut (x 1/4) and retried, easy steps grow (x 1.5).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

import numpy as np
from numba import njit

from seadeploy.physics.inflation.membrane.assembly import (
    CoupledMatrix,
    PairPattern,
    gather_free,
    pair_keys,
    scatter_diag,
    scatter_elements,
    scatter_node_blocks,
)
from seadeploy.physics.inflation.membrane.blockldl import give_blocks
from seadeploy.physics.inflation.membrane.builder import MembraneModel, Topology, build_topology
from seadeploy.physics.inflation.membrane.effects.base import EffectContext, EffectSet
from seadeploy.physics.inflation.membrane.energy import membrane_eval
from seadeploy.physics.inflation.membrane.fluid import FluidLaw, orifice_flow
from seadeploy.physics.inflation.membrane.linsolve import make_linear_solver
from seadeploy.physics.inflation.membrane.volume import (
    add_pressure_hessian,
    group_centroids,
    group_volume_grads,
    group_volume_grads_each,
    group_volumes,
)

__all__ = ["MembraneState", "StepControl", "ImplicitIntegrator"]

_DEBUG = bool(os.environ.get("SEADEPLOY_MEMBRANE_DEBUG"))


@njit(cache=True)
def merit(rf, rg, vented, kref, vol, fscale, pressure_scale_Pa):
    """Newton's merit: the largest force residual over ``fscale`` and the largest control-volume
    residual (as a pressure, ``rg K / V``) over ``pressure_scale_Pa``, vented groups left out;
    NaN if any residual is NaN (the iterate is then rejected)."""
    a = 0.0
    for i in range(rf.shape[0]):
        v = abs(rf[i])
        if math.isnan(v):
            return math.nan
        a = max(a, v)
    b = 0.0
    for g in range(rg.shape[0]):
        if vented[g]:
            continue
        v = abs(rg[g] * kref[g] / max(vol[g], 1e-30))
        if math.isnan(v):
            return math.nan
        b = max(b, v)
    return max(a / fscale, b / pressure_scale_Pa)


@dataclass
class MembraneState:
    """Dynamic state: positions, velocities (and one step of history for BDF2),
    fluid mass and gauge pressure per group, tie state, time."""

    t_s: float
    x: np.ndarray
    v: np.ndarray
    mass_kg: np.ndarray
    pressure_Pa: np.ndarray
    held: tuple
    x_prev: np.ndarray | None = None
    v_prev: np.ndarray | None = None
    dt_prev: float | None = None


@dataclass
class StepControl:
    """Newton and step-size controls."""

    scheme: str = "bdf2"
    newton_max_iter: int = 12
    force_rtol: float = 1e-6
    pressure_tol_Pa: float = 1.0
    pressure_scale_Pa: float = 1.0e4
    line_search_max: int = 6
    linear_solver: str = "block_ldl"
    merit_slack: float = 1.0
    predictor_fraction: float = 0.0


@dataclass
class StepStats:
    newton_iterations: int = 0
    linear_solves: int = 0
    last_residual: float = math.nan
    last_pressure_residual_Pa: float = math.nan
    message: str = ""
    extra: dict = field(default_factory=dict)


class ImplicitIntegrator:
    """One implicit step ``step(state, dt, mass_in_kg)`` on a model + effects + fluid."""

    def __init__(self, model: MembraneModel, effects: EffectSet, fluid: FluidLaw,
                 control: StepControl, *, node_mass_kg: np.ndarray, tie_flow: str = "merge",
                 orifice_cd: float = 0.61, orifice_dp0_Pa: float = 1.0):
        self.model = model
        self.tie_flow = tie_flow
        self.orifice_cd = orifice_cd
        self.orifice_dp0 = orifice_dp0_Pa
        self._orifice_c = np.zeros(0)
        self._orifice_rho = np.zeros(0)
        self.effects = effects
        self.fluid = fluid
        self.ctl = control
        self.M = node_mass_kg
        self.solver = make_linear_solver(control.linear_solver)
        n = model.n_nodes
        m = len(model.triangles)
        self.gnode = np.zeros((n, 3))
        self.hv = np.zeros((m, 9, 9))
        self.s1 = np.zeros(m)
        self.blocks = np.zeros((n, 3, 3))
        self.active = np.zeros(n, np.bool_)
        self.water_u = np.zeros((n, 3))
        self.gtmp = np.zeros((0, n, 3))
        self.topo: Topology | None = None
        self.coupling: list = []
        self.vented = np.zeros(0, np.bool_)
        self.stats = StepStats()
        self._step_token = 0
        self._union_token = -1
        self._block_of: list = []  # per coupling: its pairs' node-pair blocks (P, 16)
        self._coupled: list = []  # per coupling: the node quadruples the block maps are for
        self._pairs: PairPattern | None = None
        self.n_patterns = 0  # contact pair patterns made (each a new analysis of the factor)
        self.hydro = next((e for e in effects if hasattr(e, "bind")), None)

    # topology ---------------------------------------------------------------------
    def set_topology(self, held: tuple) -> Topology:
        self.topo = build_topology(self.model, held, bordered=True, tie_flow=self.tie_flow)
        pat = self.topo.pattern
        give_blocks(self.solver, pat)
        self.hv = np.zeros((len(self.topo.vol_tris), 9, 9))
        self._orifice_ga = np.array([o[0] for o in self.topo.orifices], np.int64)
        self._orifice_gb = np.array([o[1] for o in self.topo.orifices], np.int64)
        self.data = np.zeros(pat.nnz)
        self._base_mat = pat.matrix(self.data)  # its data is self.data, assembled in place
        assert np.shares_memory(self._base_mat.data, self.data), "the base matrix must share data"
        self.rf = np.zeros(pat.n_free)
        self.origin = np.zeros((self.topo.n_groups, 3))
        self.vol = np.zeros(self.topo.n_groups)
        self.Mfree = np.zeros(pat.n_free)
        gather_free(np.repeat(self.M[:, None], 3, axis=1), pat.free_of, self.Mfree)
        # the unions merge into the base pattern column by column: it must be sorted CSC
        bcol = np.repeat(np.arange(pat.n, dtype=np.int64), np.diff(pat.indptr))
        assert np.all(np.diff(bcol * pat.n + pat.indices) > 0), "base pattern must be sorted CSC"
        self._pairs = None
        return self.topo

    def volumes(self, x: np.ndarray) -> np.ndarray:
        """Group volumes about the group centroids of ``x``."""
        topo = self.topo
        o = np.zeros((topo.n_groups, 3))
        group_centroids(x, topo.vol_tris, topo.vol_group, topo.n_groups, o)
        v = np.zeros(topo.n_groups)
        group_volumes(x, topo.vol_tris, topo.vol_group, o, v)
        return v

    def orifice_conductances(self, x: np.ndarray, mass_kg: np.ndarray):
        """``(C_d A sqrt(2 rho), rho)`` of each released tie's opening at ``x``: ``A`` the norm of
        its cap's vector area (the opening seen along the flow), ``rho`` the two chambers' mean
        fluid density."""
        topo = self.topo
        if not topo.orifices:
            return np.zeros(0), np.zeros(0)
        vol = self.volumes(x)
        ga, gb = self._orifice_ga, self._orifice_gb
        rho = (mass_kg[ga] + mass_kg[gb]) / np.maximum(vol[ga] + vol[gb], 1e-300)
        area = np.zeros(len(topo.orifices))
        for k, (_ga, _gb, rows) in enumerate(topo.orifices):
            t = topo.vol_tris[rows]
            a = x[t[:, 0]]
            area[k] = 0.5 * np.linalg.norm(np.cross(x[t[:, 1]] - a, x[t[:, 2]] - a).sum(axis=0))
        return self.orifice_cd * area * np.sqrt(2.0 * np.maximum(rho, 0.0)), rho

    def orifice_flows(self, p: np.ndarray):
        """Net mass inflow of each group through the orifices at pressures ``p`` (kg/s), the
        diagonal of its derivative, and each orifice's flow derivative (toward its group a:
        d q_a / d p_b = d q_b / d p_a)."""
        topo = self.topo
        net = np.zeros(topo.n_groups)
        dnet = np.zeros(topo.n_groups)
        if not topo.orifices:
            return net, dnet, np.zeros(0), np.zeros(0)
        ga, gb = self._orifice_ga, self._orifice_gb
        q, dq = orifice_flow(p[gb] - p[ga], self._orifice_c, self.orifice_dp0)  # b -> a
        np.add.at(net, ga, q)
        np.add.at(net, gb, -q)
        np.add.at(dnet, ga, -dq)
        np.add.at(dnet, gb, -dq)
        return net, dnet, q, dq

    def strain_energy(self, x: np.ndarray) -> float:
        mdl = self.model
        return membrane_eval(x, mdl.triangles, mdl.Dminv, mdl.area, mdl.thick, mdl.law, mdl.E_Pa,
                             mdl.nu, mdl.delta, mdl.D, 0, self.gnode, self.hv, self.s1)

    # residual ---------------------------------------------------------------------
    def _residual(self, x, p, x_hat, x_hat_v, alpha, m_pred, dm_dp, flow_dp, dt, ctx_energy,
                  want_matrix):
        mdl, topo = self.model, self.topo
        pat = topo.pattern
        tris, vgrp = topo.vol_tris, topo.vol_group
        g = self.gnode
        g[:] = 0.0
        # membrane_eval writes every entry of the film's element Hessians; the rows after them
        # (the caps over released ties, tie flow ``orifice``) carry only the pressure's: zeroed
        if want_matrix and len(self.hv) > len(mdl.triangles):
            self.hv[len(mdl.triangles):] = 0.0
        membrane_eval(x, mdl.triangles, mdl.Dminv, mdl.area, mdl.thick, mdl.law, mdl.E_Pa, mdl.nu,
                      mdl.delta, mdl.D, 2 if want_matrix else 1, g, self.hv, self.s1)
        group_volume_grads(x, tris, vgrp, self.origin, -p, g)
        g += (alpha * alpha) * self.M[:, None] * (x - x_hat)
        v = alpha * (x - x_hat_v)
        self.blocks[:] = 0.0
        self.active[:] = False
        self.water_u[:] = 0.0
        ctx = EffectContext(x, v, alpha, g, self.blocks, self.active, self.water_u,
                            element_hessians=self.hv if want_matrix else None)
        self.effects.forces(ctx)
        self.coupling = ctx.coupling
        ctx_energy.clear()
        ctx_energy.update(ctx.energy)
        ctx_energy["_power"] = sum(ctx.power.values())
        gather_free(g, pat.free_of, self.rf)
        group_volumes(x, tris, vgrp, self.origin, self.vol)
        # fluid mass (backward Euler): pumped + leaked (linear in p) + through the orifices
        net, dnet, _q, dq = self.orifice_flows(p)
        m = m_pred + dm_dp * p + dt * net
        vf, dvf_dp, dvf_dm = self.fluid.volume(m, p)
        rg = self.vol - vf
        comp = -(dvf_dp + dvf_dm * (dm_dp + dt * dnet))  # >= 0
        # a vented (never-filled) chamber is open to ambient: its equation is p = 0
        rg = np.where(self.vented, -p / self.ctl.pressure_scale_Pa ** 2, rg)
        if want_matrix:
            self.data[:] = 0.0
            add_pressure_hessian(x, tris, vgrp, self.origin, -p, self.hv)
            scatter_elements(self.data, pat.elem_pos, self.hv)
            scatter_diag(self.data, pat.diag_pos, (alpha * alpha) * self.Mfree)
            scatter_node_blocks(self.data, pat.node_pos, self.blocks, self.active)
            Ps = self.ctl.pressure_scale_Pa
            if self.gtmp.shape[0] != topo.n_groups:
                self.gtmp = np.zeros((topo.n_groups, mdl.n_nodes, 3))
            group_volume_grads_each(x, tris, vgrp, self.origin, self.gtmp)
            gf = np.zeros(pat.n_free)
            for k in range(topo.n_groups):
                gather_free(self.gtmp[k], pat.free_of, gf)
                d = pat.border_dofs[k]
                self.data[pat.border_col[k]] = -gf[d] * Ps
                if self.vented[k]:
                    self.data[pat.border_row[k]] = 0.0
                    self.data[pat.border_diag[k]] = 1.0
                else:
                    self.data[pat.border_row[k]] = -gf[d] * Ps
                    self.data[pat.border_diag[k]] = -comp[k] * Ps * Ps
            # orifice k couples its two pressures: -Ps^2 dt dVf/dm dq/d(dp) [[1, -1], [-1, 1]]
            # on the pressure block (symmetrised: the two sides' dVf/dm differ by dp / K)
            for k, (ga, gb, _rows) in enumerate(topo.orifices):
                w = 0.5 * (dvf_dm[ga] + dvf_dm[gb]) * dt * dq[k] * Ps * Ps
                self.data[pat.border_pair_pos[k]] = 0.0 if (self.vented[ga] or self.vented[gb]) else w
        return rg, comp, m

    def _matrix(self):
        """The bordered matrix: the base pattern's CSC matrix, and with contact couplings a
        :class:`CoupledMatrix` of it and the couplings. The couplings' node sets are frozen over a
        step (lagged contact pairs), so the pairs' block maps are found once per step (a new
        :class:`PairPattern` only when they leave the last one: :meth:`_build_union`) and each
        iteration only hands over values (explicit zeros kept: the pattern, and a direct
        solver's analysis of it, stay fixed)."""
        if not self.coupling:
            return self._base_mat
        # the couplings carry only the pairs within reach at this iterate: the block maps hold
        # while the very same pairs come back (an equal count is not enough)
        if self._union_token != self._step_token or len(self.coupling) != len(self._coupled) or any(
                c[0] is not q and not np.array_equal(c[0], q)
                for c, q in zip(self.coupling, self._coupled)):
            self._build_union()
        parts = []
        for (nodes, w, nrm, k), block_of in zip(self.coupling, self._block_of):
            parts.append((np.ascontiguousarray(nodes, dtype=np.int64), block_of,
                          np.ascontiguousarray(w, dtype=float),
                          np.ascontiguousarray(nrm, dtype=float),
                          np.ascontiguousarray(np.broadcast_to(np.asarray(k, float),
                                                               (len(nodes),)))))
        return CoupledMatrix(self._base_mat, self.topo.pattern, self._pairs, parts)

    def _build_union(self):
        """The couplings' node pairs (16 per pair, few distinct) as a :class:`PairPattern` and
        each pair's blocks in it. When a step's node pairs all lie in the last pattern, it is
        kept (and a direct solver's analysis with it); otherwise a new one is made: within a
        step from the last one and the current pairs, at a step's first from the current pairs
        only (so the fill never accumulates every pair ever seen)."""
        N = self.model.n_nodes
        nodes = np.ascontiguousarray(np.concatenate([c[0] for c in self.coupling]), np.int64)
        P = len(nodes)
        # every node pair already in the pattern: its blocks stand. Otherwise a new pattern:
        # within a step it only grows (pairs switch on and off across iterations: each new
        # pattern is a new analysis of the factor); a new step starts from its pairs
        keys = self._pairs.keys if self._pairs is not None else np.zeros(0, np.int64)
        new, uk, pos = pair_keys(nodes, N, keys, self._union_token == self._step_token)
        if new:
            self.n_patterns += 1
            self._pairs = PairPattern(uk, N)
        # pair p's node pair (a, b) is key block_of[p, 4 a + b] of the pattern
        block_of = pos.reshape(P, 16)
        self._block_of = []
        o = 0
        for c in self.coupling:
            self._block_of.append(np.ascontiguousarray(block_of[o:o + len(c[0])]))
            o += len(c[0])
        self._coupled = [c[0] for c in self.coupling]
        self._union_token = self._step_token

    def _merit(self, rf, rg, fscale, kref):
        return merit(rf, rg, self.vented, kref, self.vol, fscale, self.ctl.pressure_scale_Pa)

    # step -------------------------------------------------------------------------
    def begin_step(self, st: MembraneState, dt: float, scheme: str):
        """A step's fixed data from ``st``: the scheme's weights, ``x' = alpha (x - x_hat_v)``
        and the inertia target ``x_hat``; each group's origin (the hydrostatic effect bound to
        it); the orifices' conductances; the effects' step start (contact pairs). Returns
        ``(alpha, x_hat, x_hat_v)``."""
        topo = self.topo
        if scheme == "bdf2" and st.x_prev is not None:
            # variable-step BDF2 (w = dt / dt_prev): x' = alpha (x - x_hat_v) with
            # alpha = (1 + 2w) / ((1 + w) dt), x_hat_v = ((1 + w)^2 x_n - w^2 x_n-1) / (1 + 2w);
            # w = 1 is the constant-step 3/(2 dt), (4 x_n - x_n-1) / 3. (The constant-step formula
            # after a cut reads the older state as one short step back: a velocity of
            # (x_n-1 - x_n) / (2 dt) that no cut can make small.) Stable for w < 1 + sqrt(2).
            w = dt / st.dt_prev if st.dt_prev else 1.0
            c0, c1 = (1.0 + w) ** 2 / (1.0 + 2.0 * w), w * w / (1.0 + 2.0 * w)
            alpha = (1.0 + 2.0 * w) / ((1.0 + w) * dt)
            x_hat_v = c0 * st.x - c1 * st.x_prev
            v_hat = c0 * st.v - c1 * st.v_prev
        else:
            alpha = 1.0 / dt
            x_hat_v = st.x
            v_hat = st.v
        x_hat = x_hat_v + v_hat / alpha
        group_centroids(st.x, topo.vol_tris, topo.vol_group, topo.n_groups, self.origin)
        if self.hydro is not None:
            self.hydro.bind(topo.vol_tris, topo.vol_group, self.origin, topo.n_groups)
        # the openings' areas and the fluid's density are taken at the step's start
        self._orifice_c, self._orifice_rho = self.orifice_conductances(st.x, st.mass_kg)
        self.effects.begin_step(st.x)
        self._step_token += 1
        return alpha, x_hat, x_hat_v

    def step(self, st: MembraneState, dt: float, mass_in_kg: np.ndarray, leak_flow,
             scheme: str) -> tuple[bool, MembraneState | None, dict]:
        """Attempt one step of ``dt``; ``mass_in_kg[g]`` pumped in over it, ``leak_flow(p)``
        returns (kg/s, d/dp). Returns (converged, new state, energy terms)."""
        mdl, topo, ctl = self.model, self.topo, self.ctl
        pat = topo.pattern
        alpha, x_hat, x_hat_v = self.begin_step(st, dt, scheme)
        # start Newton from a damped velocity extrapolation (a full one after a snap-through of
        # slack film can land outside the convergence basin; the step is then cut, which shrinks
        # the extrapolation with it)
        x = st.x.copy()
        if ctl.predictor_fraction > 0.0:
            dx = (ctl.predictor_fraction * dt) * st.v
            x = x + min(1.0, self.effects.max_step(st.x, dx)) * dx
        p = st.pressure_Pa.copy()
        fo = pat.free_of.reshape(-1, 3)
        fmask = fo >= 0
        m_base = st.mass_kg + mass_in_kg
        # leakage linearised about p: m(p) = m_base + dt q(p_k) + dt q'(p - p_k) -> exact for linear q
        q0 = np.zeros(topo.n_groups)
        dq = np.zeros(topo.n_groups)
        leak_flow(np.zeros(topo.n_groups), q0, dq)
        m_pred = m_base + dt * q0
        dm_dp = dt * dq
        kref = np.full(topo.n_groups, self.fluid.bulk_modulus_Pa if self.fluid.law == "linear"
                       else (self.fluid.ambient_abs_Pa if "gas" in self.fluid.law else 2.2e9))
        fscale = max(ctl.pressure_scale_Pa, float(np.max(np.abs(p))) if p.size else 0.0) * float(
            np.max(mdl.node_area_m2))
        Ps = ctl.pressure_scale_Pa
        en: dict = {}
        stats = self.stats
        stats.message = ""
        rg, comp, m = self._residual(x, p, x_hat, x_hat_v, alpha, m_pred, dm_dp, None, dt, en, True)
        phi = self._merit(self.rf, rg, fscale, kref)
        ok = False
        for it in range(ctl.newton_max_iter):
            stats.newton_iterations += 1
            rhs = np.concatenate([-self.rf, rg * Ps])
            base_diag = self.data[pat.diag_pos].copy()
            dmean = None  # the damping's scale, needed only if the undamped step fails
            accepted = False
            # the full Newton step's trial also assembles the matrix (it is accepted most of the
            # time, and then the next iteration needs no second evaluation at the same point);
            # ``mat_at_x`` says whether the assembled matrix is still the one at x
            mat_at_x = True
            trial_matrix = False
            # Newton step; if its line search fails, Levenberg-Marquardt damped retries
            for mu in (0.0, 1e-3, 1e-2, 1e-1, 1.0):
                if not mat_at_x:  # a rejected full-step trial overwrote it: back to x
                    self._residual(x, p, x_hat, x_hat_v, alpha, m_pred, dm_dp, None, dt, en, True)
                    base_diag = self.data[pat.diag_pos].copy()
                    mat_at_x = True
                if mu > 0.0 and dmean is None:
                    dmean = float(np.mean(np.abs(base_diag))) if base_diag.size else 1.0
                self.data[pat.diag_pos] = base_diag + mu * dmean if mu > 0.0 else base_diag
                sol = self.solver.solve(self._matrix(), rhs)
                stats.linear_solves += 1
                if not np.all(np.isfinite(sol)):
                    continue
                du = sol[:pat.n_free]
                dp = sol[pat.n_free:] * Ps
                dx_full = np.zeros_like(x)
                dx_full[fmask] = du[fo[fmask]]
                # never past a contact (barrier contact: the step's conservative time of impact)
                lam = min(1.0, self.effects.max_step(x, dx_full))
                if lam <= 1e-12:
                    continue
                for ls in range(ctl.line_search_max):
                    xt = x.copy()
                    xt[fmask] += lam * du[fo[fmask]]
                    pt = p + lam * dp
                    trial_matrix = ls == 0 and mu == 0.0
                    rg_t, comp_t, m_t = self._residual(xt, pt, x_hat, x_hat_v, alpha, m_pred,
                                                       dm_dp, None, dt, en, trial_matrix)
                    mat_at_x = mat_at_x and not trial_matrix
                    phi_t = self._merit(self.rf, rg_t, fscale, kref)
                    if np.isfinite(phi_t) and (phi_t < phi * ctl.merit_slack or phi_t < 1e-3):
                        accepted = True
                        break
                    lam *= 0.5
                if accepted:
                    break
            if mat_at_x:
                self.data[pat.diag_pos] = base_diag
            if not accepted:
                stats.message = f"line search failed (merit {phi:.3g}), also with damping"
                return False, None, en
            x, p = xt, pt
            step_small = (float(np.max(np.abs(lam * du))) if du.size else 0.0) < 1e-10 * mdl.mesh.element_size_m
            res_f = float(np.max(np.abs(self.rf))) if self.rf.size else 0.0
            res_p = float(np.max(np.abs(np.where(self.vented, 0.0, rg_t) * kref
                                        / np.maximum(self.vol, 1e-30)), initial=0.0))
            stats.last_residual = res_f / fscale
            stats.last_pressure_residual_Pa = res_p
            stats.extra["last_iters"] = it + 1
            if _DEBUG:
                print(f"  it {it} lam {lam:.3g} res_f {res_f / fscale:.3e} res_p {res_p:.3e} "
                      f"|du| {float(np.max(np.abs(du))):.3e} dp {dp}")
            if (res_f < ctl.force_rtol * fscale and res_p < ctl.pressure_tol_Pa) or (
                    step_small and float(np.max(np.abs(lam * dp), initial=0.0)) < 1e-6 * Ps):
                ok = True
                m = m_t
                break
            if trial_matrix:  # the accepted full step assembled everything at the new x
                rg, comp, m = rg_t, comp_t, m_t
            else:
                rg, comp, m = self._residual(x, p, x_hat, x_hat_v, alpha, m_pred, dm_dp, None, dt,
                                             en, True)
            phi = self._merit(self.rf, rg, fscale, kref)
        if not ok:
            stats.message = (f"Newton did not converge in {ctl.newton_max_iter} iterations "
                             f"(force residual {stats.last_residual:.3g} of scale, pressure residual "
                             f"{stats.last_pressure_residual_Pa:.3g} Pa)")
            return False, None, en
        if not self.effects.accept(x):
            stats.message = "a contact pair closed within one step without being tracked"
            return False, None, en
        # final energies at the converged state (residual call refreshed ctx energies)
        v_new = alpha * (x - x_hat_v)
        new = MembraneState(st.t_s + dt, x, v_new, m.copy(), p.copy(), st.held, st.x.copy(),
                            st.v.copy(), dt)
        en["_max_stress"] = float(np.max(self.s1)) if self.s1.size else 0.0
        # burst is judged on the film's bulk (90th percentile), not on one distorted element
        en["_burst_stress"] = float(np.percentile(self.s1, 90.0)) if self.s1.size else 0.0
        en["_leak_kg"] = float(np.sum(m - m_base))
        # the gauge work the leaked mass carries out (its own share of m - m_base, without the
        # orifice flows), at the step's mean pressure (trapezoidal, as the pump's and the
        # membrane's work)
        leak_kg = m_pred + dm_dp * p - m_base
        p_m = 0.5 * (p + st.pressure_Pa)
        en["_leak_J"] = -float(np.sum(self.fluid.delivery_work_J(leak_kg, p_m)))
        if topo.orifices:
            # energy the jets dissipate: the gauge work the passing mass loses between the two
            # chambers ((p_b - p_a) / rho for a liquid), at the step's mean pressures
            _net, _dnet, q, _dq = self.orifice_flows(p)
            h_a = self.fluid.delivery_work_J(1.0, p_m[self._orifice_ga])
            h_b = self.fluid.delivery_work_J(1.0, p_m[self._orifice_gb])
            en["_orifice_J"] = dt * float(np.sum(q * (h_b - h_a)))
        return True, new, en
