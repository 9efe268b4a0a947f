"""Constant-strain-triangle membrane energy: elastic laws, tension-field relaxation,
analytic gradient and PSD-projected Hessian (numba kernels).

Per element, ``F = Ds Dm^-1`` (3x2) maps the rest-frame triangle to the current
one, ``E = (F^T F - I) / 2`` is the Green strain, ``W(E)`` the energy per unit rest
volume, and the element energy is ``A h W``. With ``S = dW/dE`` and
``CC = d2W/dE2``:

    dPi = (F S) : dF,      d2Pi = (dF S) : dF + dE : CC : dE.

The Hessian is made positive semi-definite by clamping, separately, the
eigenvalues of ``S`` (geometric part) and of ``CC`` (material part): both
parts are then PSD and so is their sum; where neither clamp is active this is
the exact Hessian.

Laws (chosen by an integer code, each its own function):

* ``LAW_SVK`` plane-stress St. Venant-Kirchhoff with a (possibly orthotropic)
  3x3 engineering-Voigt matrix ``D`` in the element's material frame; carries
  compression (no wrinkling).
* ``LAW_SVK_TF`` isotropic SVK with tension-field relaxation (seed §2.1). In
  principal Green strains ``e1 >= e2`` the relaxed energy is exactly
  ``W = E/2 s(e1) + Ebar/2 s(e2 + nu e1)``, ``Ebar = E / (1 - nu^2)``,
  ``s(x) = max(0, x)^2`` -- taut (both terms), wrinkled (``e2 < -nu e1``: the
  uniaxial energy ``E e1^2 / 2``), slack (``e1 <= 0``: zero). ``s`` is smoothed
  over ``|x| < delta`` by a cubic whose derivative (the stress) interpolates
  quadratically, as the seed prescribes, so Newton sees a C2 energy. The first term
  is smoothed as ``s((1 + nu) e1) / (1 + nu)^2`` (the same ``E e1^2 / 2`` outside
  the band): then ``W1 = W2`` and ``W11 = W22`` wherever ``e1 = e2``, the condition
  for a function of the principal strains to be C2 in the strain tensor. Smoothed
  in ``e1`` itself, the stress of a nearly isotropic strain in the band would
  depend on the (arbitrary) principal direction -- a jump Newton cannot converge
  through.
* ``LAW_NH`` incompressible neo-Hookean (seed eq. 2.9),
  ``W = mu/2 (c1 + c2 + 1/(c1 c2) - 3)``, ``mu = E/3``, ``c = 1 + 2e``.
* ``LAW_NH_TF`` the same relaxed: wrinkled when ``c2 < c1^-1/2`` (the energetic
  minimum of the compressive stretch, seed eq. 2.11), slack when ``c1 <= 1``.

Isotropic spectral laws use ``dE:CC:dE = sum W_ij de_i de_j + r (sqrt2 dE12~)^2``
with ``r = (W1 - W2)/(e1 - e2)`` (its limit ``W11 - W12`` at ``e1 = e2``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = [
    "LAW_SVK", "LAW_SVK_TF", "LAW_NH", "LAW_NH_TF",
    "element_rest_frames", "membrane_eval", "svk_voigt_matrix",
]

LAW_SVK = 0
LAW_SVK_TF = 1
LAW_NH = 2
LAW_NH_TF = 3
_SQ2 = math.sqrt(2.0)


def svk_voigt_matrix(E_long_Pa: float, E_wrap_Pa: float, nu: float,
                     shear_modulus_Pa: float | None = None) -> np.ndarray:
    """Plane-stress engineering-Voigt matrix (E11, E22, 2 E12) -> (S11, S22, S12).

    Axis 1 is the material's longitudinal direction. ``nu`` is nu12 (strain in 2 from
    stress in 1). Without a shear modulus, Huber's ``sqrt(E1 E2) / (2 (1 + nu))``.
    """
    e1, e2 = E_long_Pa, E_wrap_Pa
    nu21 = nu * e2 / e1
    den = 1.0 - nu * nu21
    g = shear_modulus_Pa if shear_modulus_Pa is not None else math.sqrt(e1 * e2) / (2 * (1 + nu))
    return np.array([[e1 / den, nu * e2 / den, 0.0], [nu * e2 / den, e2 / den, 0.0],
                     [0.0, 0.0, g]])


def element_rest_frames(rest_m: np.ndarray, triangles: np.ndarray, axis: np.ndarray):
    """Per-triangle inverse rest matrix ``Dm^-1`` (m, 2, 2) and rest area (m,).

    The 2-D rest frame has its first axis along the material axis projected into
    the triangle's plane, its second completing a right-handed frame with the normal.
    """
    p1, p2, p3 = (rest_m[triangles[:, k]] for k in range(3))
    d1, d2 = p2 - p1, p3 - p1
    n = np.cross(d1, d2)
    area = 0.5 * np.linalg.norm(n, axis=1)
    if np.any(area <= 0):
        raise ValueError("degenerate triangle in the rest mesh")
    n /= (2 * area)[:, None]
    a = axis - np.sum(axis * n, axis=1)[:, None] * n
    an = np.linalg.norm(a, axis=1)
    bad = an < 1e-8
    a[bad] = d1[bad]
    a /= np.linalg.norm(a, axis=1)[:, None]
    b = np.cross(n, a)
    Dm = np.empty((len(triangles), 2, 2))
    Dm[:, 0, 0] = np.sum(d1 * a, 1)
    Dm[:, 0, 1] = np.sum(d2 * a, 1)
    Dm[:, 1, 0] = np.sum(d1 * b, 1)
    Dm[:, 1, 1] = np.sum(d2 * b, 1)
    return np.linalg.inv(Dm), area


@njit(cache=True)
def _smooth_sq(x, delta):
    """max(0, x)^2 smoothed over |x| < delta: value, first and second derivative."""
    if delta <= 0.0:
        if x <= 0.0:
            return 0.0, 0.0, 0.0
        return x * x, 2.0 * x, 2.0
    if x <= -delta:
        return 0.0, 0.0, 0.0
    if x < delta:
        u = x + delta
        return u * u * u / (6.0 * delta), u * u / (2.0 * delta), u / delta
    return x * x + delta * delta / 3.0, 2.0 * x, 2.0


@njit(cache=True)
def _w_svk_tf(e1, e2, E, nu, delta):
    """Relaxed isotropic SVK in principal Green strains (e1 >= e2); the first term smoothed in
    (1 + nu) e1, so that the smoothed law stays symmetric across e1 = e2 (module docstring)."""
    eb = E / (1.0 - nu * nu)
    a = 1.0 + nu
    s1, ds1, dds1 = _smooth_sq(a * e1, delta)
    s1 /= a * a
    ds1 /= a
    x = e2 + nu * e1
    s2, ds2, dds2 = _smooth_sq(x, delta)
    W = 0.5 * E * s1 + 0.5 * eb * s2
    W1 = 0.5 * E * ds1 + 0.5 * eb * nu * ds2
    W2 = 0.5 * eb * ds2
    W11 = 0.5 * E * dds1 + 0.5 * eb * nu * nu * dds2
    W12 = 0.5 * eb * nu * dds2
    W22 = 0.5 * eb * dds2
    return W, W1, W2, W11, W12, W22


@njit(cache=True)
def _w_nh(e1, e2, mu, relaxed):
    """Incompressible neo-Hookean in principal Green strains, optionally relaxed."""
    c1 = 1.0 + 2.0 * e1
    c2 = 1.0 + 2.0 * e2
    if relaxed:
        if c1 <= 1.0:
            return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        if c2 < 1.0 / math.sqrt(c1):
            W = 0.5 * mu * (c1 + 2.0 / math.sqrt(c1) - 3.0)
            W1 = mu * (1.0 - c1 ** -1.5)
            W11 = 3.0 * mu * c1 ** -2.5
            return W, W1, 0.0, W11, 0.0, 0.0
    W = 0.5 * mu * (c1 + c2 + 1.0 / (c1 * c2) - 3.0)
    W1 = mu * (1.0 - 1.0 / (c1 * c1 * c2))
    W2 = mu * (1.0 - 1.0 / (c1 * c2 * c2))
    W11 = 4.0 * mu / (c1 * c1 * c1 * c2)
    W12 = 2.0 * mu / (c1 * c1 * c2 * c2)
    W22 = 4.0 * mu / (c1 * c2 * c2 * c2)
    return W, W1, W2, W11, W12, W22


@njit(cache=True)
def _clamp2(a, b, c):
    """PSD projection of the symmetric 2x2 [[a, b], [b, c]]."""
    m = 0.5 * (a + c)
    r = math.sqrt(0.25 * (a - c) * (a - c) + b * b)
    l1, l2 = m + r, m - r
    if l2 >= 0.0:
        return a, b, c
    if l1 <= 0.0:
        return 0.0, 0.0, 0.0
    th = 0.5 * math.atan2(2.0 * b, a - c)
    cs, sn = math.cos(th), math.sin(th)
    return l1 * cs * cs, l1 * cs * sn, l1 * sn * sn


@njit(cache=True, inline="always")
def _element(Fm, law, E, nu, delta, D, S, Sp, CC, Q, Ct, hess):
    """Energy density and S (2x2), projected S and CC (3x3 ortho-Voigt) for one element."""
    E11 = 0.5 * (Fm[0, 0] ** 2 + Fm[1, 0] ** 2 + Fm[2, 0] ** 2 - 1.0)
    E22 = 0.5 * (Fm[0, 1] ** 2 + Fm[1, 1] ** 2 + Fm[2, 1] ** 2 - 1.0)
    E12 = 0.5 * (Fm[0, 0] * Fm[0, 1] + Fm[1, 0] * Fm[1, 1] + Fm[2, 0] * Fm[2, 1])
    if law == LAW_SVK:
        g = 2.0 * E12
        s11 = D[0, 0] * E11 + D[0, 1] * E22 + D[0, 2] * g
        s22 = D[1, 0] * E11 + D[1, 1] * E22 + D[1, 2] * g
        s12 = D[2, 0] * E11 + D[2, 1] * E22 + D[2, 2] * g
        W = 0.5 * (s11 * E11 + s22 * E22 + s12 * g)
        S[0, 0] = s11
        S[1, 1] = s22
        S[0, 1] = s12
        S[1, 0] = s12
        if hess:
            a, b, c = _clamp2(s11, s12, s22)
            Sp[0, 0] = a
            Sp[0, 1] = b
            Sp[1, 0] = b
            Sp[1, 1] = c
            t = (1.0, 1.0, _SQ2)
            for i in range(3):
                for j in range(3):
                    CC[i, j] = t[i] * D[i, j] * t[j]
        return W
    m = 0.5 * (E11 + E22)
    r = math.sqrt(0.25 * (E11 - E22) ** 2 + E12 * E12)
    e1, e2 = m + r, m - r
    # principal direction at angle th: only cos^2, sin^2 and cos sin are needed, from the
    # double angle (no trigonometric calls): cos 2th = (E11 - E22) / 2r, sin 2th = E12 / r
    if r > 0.0:
        c2t, s2t = 0.5 * (E11 - E22) / r, E12 / r
    else:
        c2t, s2t = 1.0, 0.0
    cc, ss, csn = 0.5 * (1.0 + c2t), 0.5 * (1.0 - c2t), 0.5 * s2t
    if law == LAW_SVK_TF:
        W, W1, W2, W11, W12, W22 = _w_svk_tf(e1, e2, E, nu, delta)
    elif law == LAW_NH:
        W, W1, W2, W11, W12, W22 = _w_nh(e1, e2, E / 3.0, False)
    else:
        W, W1, W2, W11, W12, W22 = _w_nh(e1, e2, E / 3.0, True)
    S[0, 0] = W1 * cc + W2 * ss
    S[1, 1] = W1 * ss + W2 * cc
    S[0, 1] = (W1 - W2) * csn
    S[1, 0] = S[0, 1]
    if hess:
        p1, p2 = max(W1, 0.0), max(W2, 0.0)
        Sp[0, 0] = p1 * cc + p2 * ss
        Sp[1, 1] = p1 * ss + p2 * cc
        Sp[0, 1] = (p1 - p2) * csn
        Sp[1, 0] = Sp[0, 1]
        if e1 - e2 > 1e-9:
            rr = (W1 - W2) / (e1 - e2)
        else:
            rr = W11 - W12
        rr = max(rr, 0.0)
        a, b, c = _clamp2(W11, W12, W22)
        # Q maps global ortho-Voigt (E11, E22, sqrt2 E12) to the principal frame
        Q[0, 0] = cc
        Q[0, 1] = ss
        Q[0, 2] = _SQ2 * csn
        Q[1, 0] = ss
        Q[1, 1] = cc
        Q[1, 2] = -_SQ2 * csn
        Q[2, 0] = -_SQ2 * csn
        Q[2, 1] = _SQ2 * csn
        Q[2, 2] = c2t
        Ct[:] = 0.0
        Ct[0, 0] = a
        Ct[0, 1] = b
        Ct[1, 0] = b
        Ct[1, 1] = c
        Ct[2, 2] = rr
        for i in range(3):
            for j in range(3):
                acc = 0.0
                for k in range(3):
                    for l in range(3):
                        acc += Q[k, i] * Ct[k, l] * Q[l, j]
                CC[i, j] = acc
    return W


@njit(cache=True)
def membrane_eval(x, tris, Dminv, area, thick, law, E, nu, delta, D, mode,
                  grad, hv, stress1):
    """Total membrane energy; ``mode`` 0 energy, 1 + gradient, 2 + Hessian.

    ``grad`` (n, 3) is accumulated into (caller zeroes it); ``hv`` (m, 9, 9) receives
    each element's PSD-projected Hessian (row a*3+i, column b*3+j);
    ``stress1`` (m,) the largest principal 2nd Piola-Kirchhoff stress (Pa).
    """
    # one inlined copy of the loop per mode, each with its mode a constant: the element law
    # is inlined too and the branches a mode does not take are compiled out (a third of the
    # Hessian pass, half the energy's: the law's scratch arrays no longer cross a call)
    if mode == 2:
        return _membrane_loop(x, tris, Dminv, area, thick, law, E, nu, delta, D, 2, grad, hv,
                              stress1)
    if mode == 1:
        return _membrane_loop(x, tris, Dminv, area, thick, law, E, nu, delta, D, 1, grad, hv,
                              stress1)
    return _membrane_loop(x, tris, Dminv, area, thick, law, E, nu, delta, D, 0, grad, hv, stress1)


@njit(cache=True, inline="always")
def _membrane_loop(x, tris, Dminv, area, thick, law, E, nu, delta, D, mode, grad, hv, stress1):
    """:func:`membrane_eval`'s element loop (inlined there once per mode)."""
    m = tris.shape[0]
    total = 0.0
    Fm = np.empty((3, 2))
    S = np.empty((2, 2))
    Sp = np.empty((2, 2))
    CC = np.empty((3, 3))
    B = np.empty((3, 2))
    G = np.empty((3, 9))
    Q = np.empty((3, 3))
    Ct = np.empty((3, 3))
    CG = np.empty((3, 9))
    for e in range(m):
        i0, i1, i2 = tris[e, 0], tris[e, 1], tris[e, 2]
        Dm = Dminv[e]
        for c in range(2):
            B[1, c] = Dm[0, c]
            B[2, c] = Dm[1, c]
            B[0, c] = -Dm[0, c] - Dm[1, c]
        for i in range(3):
            for c in range(2):
                Fm[i, c] = x[i0, i] * B[0, c] + x[i1, i] * B[1, c] + x[i2, i] * B[2, c]
        w = _element(Fm, law, E, nu, delta, D, S, Sp, CC, Q, Ct, mode == 2)
        vol = area[e] * thick[e]
        total += vol * w
        if mode == 0:
            continue
        s1 = 0.5 * (S[0, 0] + S[1, 1]) + math.sqrt(0.25 * (S[0, 0] - S[1, 1]) ** 2 + S[0, 1] ** 2)
        stress1[e] = s1
        if S[0, 0] == 0.0 and S[0, 1] == 0.0 and S[1, 1] == 0.0:
            # a stress-free element (slack film under a relaxed law: most of a folded tube)
            # adds nothing to the gradient; with no material stiffness either its Hessian is
            # zero (an unstrained St. Venant-Kirchhoff element keeps its stiffness)
            if mode < 2:
                continue
            stiff = False
            for k in range(3):
                for q in range(3):
                    if CC[k, q] != 0.0:
                        stiff = True
            if not stiff:
                hv[e, :, :] = 0.0
                continue
        nodes = (i0, i1, i2)
        for a in range(3):
            na = nodes[a]
            for i in range(3):
                acc = 0.0
                for c in range(2):
                    pic = Fm[i, 0] * S[0, c] + Fm[i, 1] * S[1, c]
                    acc += pic * B[a, c]
                grad[na, i] += vol * acc
        if mode < 2:
            continue
        for a in range(3):
            for i in range(3):
                col = a * 3 + i
                G[0, col] = Fm[i, 0] * B[a, 0]
                G[1, col] = Fm[i, 1] * B[a, 1]
                G[2, col] = (Fm[i, 0] * B[a, 1] + Fm[i, 1] * B[a, 0]) / _SQ2
        # material part G^T CC G through CG = CC G (3 x 9); the 9 x 9 block is symmetric: the
        # upper triangle is computed and mirrored
        for k in range(3):
            for q in range(9):
                CG[k, q] = CC[k, 0] * G[0, q] + CC[k, 1] * G[1, q] + CC[k, 2] * G[2, q]
        H = hv[e]
        for a in range(3):
            for b in range(a, 3):
                geo = vol * (B[a, 0] * (Sp[0, 0] * B[b, 0] + Sp[0, 1] * B[b, 1])
                             + B[a, 1] * (Sp[1, 0] * B[b, 0] + Sp[1, 1] * B[b, 1]))
                for i in range(3):
                    r = a * 3 + i
                    for j in range(3):
                        q = b * 3 + j
                        if q < r:
                            continue
                        acc = vol * (G[0, r] * CG[0, q] + G[1, r] * CG[1, q] + G[2, r] * CG[2, q])
                        if i == j:
                            acc += geo
                        H[r, q] = acc
                        H[q, r] = acc
    return total
