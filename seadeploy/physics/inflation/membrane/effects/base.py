"""Effect objects: one physical term, one numba kernel, assembled only when named.

An effect contributes to the Newton residual (node array ``ctx.g``, the
*negative* force), its diagonal 3x3 node blocks (``ctx.blocks``, flagged in
``ctx.block_active``), the lumped inertia (``ctx.mass``, once at set-up) or the
chamber mass balance (``flow``). Effects never see the scenario, rerun or
each other; :class:`EffectSet` builds them from the scene's names only and
checks their requirements. An absent effect is absent (never a zero kernel).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from seadeploy.effects import Effect

__all__ = ["EffectContext", "MembraneEffect", "EffectSet"]


@dataclass
class EffectContext:
    """Per-Newton-iteration arrays shared by the effects (SI).

    ``x``, ``v`` trial positions and velocities (n, 3); ``alpha`` = dv/dx of the
    integrator (1/s); ``g`` residual accumulator (n, 3); ``blocks`` (n, 3, 3) node
    diagonal blocks and ``block_active`` (n,) flags; ``water_velocity`` (n, 3) the
    ambient water velocity at each node (set by the current effect, zero otherwise);
    ``energy`` potential energies by effect name; ``power`` dissipated power (W);
    ``coupling`` rank-one tangents ``k v v^T`` over node quadruples (contact pairs), which
    change from iteration to iteration and are added as a separate sparse term;
    ``element_hessians`` (m, 9, 9) the volume triangles' Hessian blocks, when the integrator
    assembles its matrix at this iterate (None otherwise): an effect whose tangent couples the
    corners of a triangle adds its block there.
    """

    x: np.ndarray
    v: np.ndarray
    alpha: float
    g: np.ndarray
    blocks: np.ndarray
    block_active: np.ndarray
    water_velocity: np.ndarray
    energy: dict = field(default_factory=dict)
    power: dict = field(default_factory=dict)
    coupling: list = field(default_factory=list)
    element_hessians: np.ndarray | None = None


class MembraneEffect:
    """Base class: ``effect`` (its :class:`Effect`), ``requires`` (effects it needs)."""

    effect: Effect
    requires: frozenset = frozenset()

    def setup_mass(self, mass: np.ndarray) -> None:
        """Add lumped inertia (only the added-mass effect)."""

    def begin_step(self, x: np.ndarray) -> None:
        """Freeze per-step state (contact pairs) at the step's start positions."""

    def accept(self, x: np.ndarray) -> bool:
        """Whether a converged step's end state is consistent with the frozen state."""
        return True

    def max_step(self, x: np.ndarray, dx: np.ndarray) -> float:
        """Largest fraction (<= 1) of the motion ``dx`` from ``x`` the effect admits (a contact
        that must not be crossed); 1 for every other effect."""
        return 1.0

    def forces(self, ctx: EffectContext) -> None:
        """Add residual and tangent terms (force effects)."""

    def flow_kgps(self, pressure_Pa: np.ndarray, out: np.ndarray, dout_dp: np.ndarray) -> None:
        """Add chamber mass flow (kg/s, positive in) and its pressure derivative."""


class EffectSet:
    """The effects a scene names, built once; unknown or unmet requirements raise."""

    def __init__(self, members: list[MembraneEffect]):
        names = {m.effect for m in members}
        for m in members:
            missing = set(m.requires) - names
            if missing:
                raise ValueError(f"effect '{m.effect}' requires {sorted(str(e) for e in missing)}; "
                                 "add it to the scene's effects")
        self.members = members
        self.cost_s: dict[str, float] = {str(m.effect): 0.0 for m in members}

    def _timed(self, m, fn, *args):
        t0 = time.perf_counter()
        out = fn(*args)
        self.cost_s[str(m.effect)] += time.perf_counter() - t0
        return out

    def __iter__(self):
        return iter(self.members)

    @property
    def names(self) -> frozenset:
        return frozenset(m.effect for m in self.members)

    def setup_mass(self, mass):
        for m in self.members:
            m.setup_mass(mass)

    def begin_step(self, x):
        for m in self.members:
            self._timed(m, m.begin_step, x)

    def accept(self, x) -> bool:
        return all(self._timed(m, m.accept, x) for m in self.members)

    def max_step(self, x, dx) -> float:
        return min((self._timed(m, m.max_step, x, dx) for m in self.members), default=1.0)

    def forces(self, ctx):
        for m in self.members:
            self._timed(m, m.forces, ctx)

    def flow(self, pressure_Pa, out, dout_dp):
        for m in self.members:
            self._timed(m, m.flow_kgps, pressure_Pa, out, dout_dp)
