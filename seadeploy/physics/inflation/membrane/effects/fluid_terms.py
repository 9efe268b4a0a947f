"""Hydrostatic difference across the structure's height, and leakage.

Hydrostatic: a chamber's gauge pressure ``p_g`` is taken at its centroid; the
net load of the inner fluid column against the outer one is the gradient of
``U = (rho_in - rho_out) g int (z - z_c) dV`` -- only the density *difference*
enters, so water pumped in at the in-situ density feels none and a gas chamber
feels its full buoyancy. Leakage: laminar seam leak ``dm/dt = -rho C p_g``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from seadeploy.effects import Effect
from seadeploy.physics.inflation.membrane.effects.base import MembraneEffect
from seadeploy.physics.inflation.membrane.volume import (
    _add_cross,
    _add_volume_hessian,
    _corners,
    _tet_volume,
)

__all__ = ["EffectHydrostatic", "EffectLeakage", "hydrostatic_hessian", "hydrostatic_kernel",
           "leakage_kernel"]


@njit(cache=True)
def hydrostatic_kernel(x, tris, tri_group, origin, coeff, g):
    """Gradient of ``sum_g coeff[g] int (z - o_z) dV_g`` into ``g``; returns the energy."""
    energy = 0.0
    for e in range(tris.shape[0]):
        grp = tri_group[e]
        if grp < 0 or coeff[grp] == 0.0:
            continue
        c = coeff[grp]
        a0, a1, a2, b0, b1, b2, d0, d1, d2 = _corners(x, tris, e, origin[grp])
        v = _tet_volume(a0, a1, a2, b0, b1, b2, d0, d1, d2)
        zb = (a2 + b2 + d2) / 4.0
        energy += c * v * zb
        # d(v zb)/dx_k = zb dv/dx_k + v/4 e_z, dv/dx_k = (p x q) / 6 for (k, p, q) cyclic
        _add_cross(g, tris[e, 0], b0, b1, b2, d0, d1, d2, c * zb / 6.0)
        _add_cross(g, tris[e, 1], d0, d1, d2, a0, a1, a2, c * zb / 6.0)
        _add_cross(g, tris[e, 2], a0, a1, a2, b0, b1, b2, c * zb / 6.0)
        for k in range(3):
            g[tris[e, k], 2] += c * v / 4.0
    return energy


@njit(cache=True)
def hydrostatic_hessian(x, tris, tri_group, origin, coeff, hv):
    """Add the Hessian of :func:`hydrostatic_kernel`'s energy to each element block ``hv[e]``
    (9x9, row ``3 a + i``): per tetrahedron ``c d2(v zb) = c (zb d2v + dv (x) dzb + dzb (x) dv)``
    with ``dzb/dx_k = e_z / 4`` at each corner."""
    gv = np.empty((3, 3))  # dv/dx_k * 6, corner k's row
    for e in range(tris.shape[0]):
        grp = tri_group[e]
        if grp < 0 or coeff[grp] == 0.0:
            continue
        c = coeff[grp]
        a0, a1, a2, b0, b1, b2, d0, d1, d2 = _corners(x, tris, e, origin[grp])
        zb = (a2 + b2 + d2) / 4.0
        H = hv[e]
        _add_volume_hessian(H, x, tris, e, origin[grp], c * zb / 6.0)
        # dv/dx_k = (p x q) / 6 for (k, p, q) cyclic
        gv[0, 0], gv[0, 1], gv[0, 2] = b1 * d2 - b2 * d1, b2 * d0 - b0 * d2, b0 * d1 - b1 * d0
        gv[1, 0], gv[1, 1], gv[1, 2] = d1 * a2 - d2 * a1, d2 * a0 - d0 * a2, d0 * a1 - d1 * a0
        gv[2, 0], gv[2, 1], gv[2, 2] = a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0
        s = c / 24.0
        for k in range(3):
            for i in range(3):
                w = s * gv[k, i]
                for m in range(3):
                    H[3 * k + i, 3 * m + 2] += w
                    H[3 * m + 2, 3 * k + i] += w


@njit(cache=True)
def leakage_kernel(pressure_Pa, rho, coeff, out, dout):
    """``dm/dt = -rho C p`` per group (laminar seam leak, REFERENCE §8)."""
    for i in range(pressure_Pa.shape[0]):
        out[i] -= rho * coeff * pressure_Pa[i]
        dout[i] -= rho * coeff


class EffectHydrostatic(MembraneEffect):
    """Net hydrostatic load ``(rho_in - rho_out) g (z_c - z)`` on each chamber wall."""

    effect = Effect.HYDROSTATIC

    def __init__(self, delta_rho_kgpm3: float, gravity_mps2: float):
        self.c0 = delta_rho_kgpm3 * gravity_mps2
        self.tris = None

    def bind(self, tris, tri_group, origin, n_groups):
        """Attach the current topology (called by the integrator after tie releases)."""
        self.tris = tris
        self.tri_group = tri_group
        self.origin = origin
        self.coeff = np.full(n_groups, self.c0)

    def forces(self, ctx) -> None:
        ctx.energy["hydrostatic"] = hydrostatic_kernel(ctx.x, self.tris, self.tri_group,
                                                       self.origin, self.coeff, ctx.g)
        if ctx.element_hessians is not None:
            hydrostatic_hessian(ctx.x, self.tris, self.tri_group, self.origin, self.coeff,
                                ctx.element_hessians)


class EffectLeakage(MembraneEffect):
    """Laminar leakage through the seams: ``C`` in m^3/(s Pa)."""

    effect = Effect.LEAKAGE

    def __init__(self, rho_fluid: float, coeff_m3psPa: float):
        self.rho = rho_fluid
        self.c = coeff_m3psPa

    def flow_kgps(self, pressure_Pa, out, dout_dp):
        leakage_kernel(pressure_Pa, self.rho, self.c, out, dout_dp)
