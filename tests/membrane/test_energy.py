"""Membrane energy kernels: gradients and Hessians against finite differences,
tension-field regimes against their closed forms (seed §2.1)."""

import numpy as np
import pytest

from seadeploy.physics.inflation.membrane import energy as en

REST = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.2, 0.9, 0.0]]) * 1e-2
TRIS = np.array([[0, 1, 2]])
E_PA, NU, H_M = 2e9, 0.37, 1e-5


def _setup(axis=(1.0, 0.0, 0.0)):
    Dminv, area = en.element_rest_frames(REST, TRIS, np.array([axis]))
    return Dminv, area


def _eval(x, law, mode, D=None, delta=1e-6):
    Dminv, area = _setup()
    D = en.svk_voigt_matrix(E_PA, E_PA, NU) if D is None else D
    g = np.zeros_like(x)
    hv = np.full((1, 9, 9), np.nan)  # every entry is written (callers do not zero it)
    s1 = np.zeros(1)
    W = en.membrane_eval(x, TRIS, Dminv, area, np.array([H_M]), law, E_PA, NU, delta, D, mode, g,
                         hv, s1)
    return W, g.ravel(), hv[0]


def _stretch(l1, l2, theta=0.3, z=0.0):
    c, s = np.cos(theta), np.sin(theta)
    R = np.array([[c, -s], [s, c]])
    x = REST.copy()
    xy = REST[:, :2] @ (R @ np.diag([l1, l2]) @ R.T).T
    x[:, :2] = xy
    x[:, 2] = z * np.array([0.0, 1.0, -0.5])
    return x


CASES = {  # (l1, l2): taut, wrinkled, slack-ish states
    "taut": (1.01, 1.004),
    "wrinkled": (1.01, 0.99),
    "compressed": (0.995, 0.99),
}


@pytest.mark.parametrize("law", [en.LAW_SVK, en.LAW_SVK_TF, en.LAW_NH, en.LAW_NH_TF])
@pytest.mark.parametrize("case", list(CASES))
def test_gradient_and_hessian_match_finite_differences(law, case):
    """Analytic gradient and Hessian equal central differences (h = 1e-9 m, rel. 1e-5)."""
    x = _stretch(*CASES[case], z=3e-4)
    W, g, H = _eval(x, law, 2)
    h = 1e-9
    gfd = np.zeros(9)
    Hfd = np.zeros((9, 9))
    for k in range(9):
        xp, xm = x.copy(), x.copy()
        xp.flat[k] += h
        xm.flat[k] -= h
        gfd[k] = (_eval(xp, law, 0)[0] - _eval(xm, law, 0)[0]) / (2 * h)
        Hfd[:, k] = (_eval(xp, law, 1)[1] - _eval(xm, law, 1)[1]) / (2 * h)
    scale = max(np.abs(g).max(), 1e-30)
    if law in (en.LAW_SVK_TF, en.LAW_NH_TF) and case == "compressed":
        # slack: zero energy, zero force, zero stiffness
        assert W == 0.0 and np.abs(g).max() == 0.0 and np.abs(H).max() == 0.0
        return
    assert np.abs(gfd - g).max() < 1e-5 * scale
    sym = 0.5 * (Hfd + Hfd.T)
    if np.linalg.eigvalsh(sym).min() >= -1e-6 * np.abs(sym).max():
        # exact Hessian is PSD here, so the projection must leave it unchanged
        assert np.abs(Hfd - H).max() < 1e-4 * np.abs(H).max()
    assert np.linalg.eigvalsh(H).min() >= -1e-10 * np.abs(H).max()


@pytest.mark.parametrize("e", [0.0, 4e-7, -4e-7, 9e-7])
def test_relaxed_stress_is_continuous_through_isotropic_strain_in_the_smoothing_band(e):
    """An isotropic function of the principal strains is differentiable in the strain tensor
    only if W1 = W2 where e1 = e2 (the principal directions are arbitrary there). In the
    smoothing band (|e| < delta = 1e-6) the relaxed law meets this, so the force and the tangent
    of a nearly isotropic stretch do not depend on the direction it is taken in. (The band's
    first term smoothed in e1 instead of (1 + nu) e1 breaks it: W1 - W2 is then E delta nu /
    (4 (1 + nu)) at e = 0, the force jumps by up to half its size here, and Newton stalls at
    that level instead of converging.)"""
    lam = np.sqrt(1.0 + 2.0 * e)
    out = [_eval(_stretch(lam, lam * (1.0 + 1e-10), theta=th), en.LAW_SVK_TF, 2, delta=1e-6)
           for th in (0.0, 0.7, 1.3)]
    g0, H0 = out[0][1], out[0][2]
    for _, g, H in out[1:]:
        assert np.abs(g - g0).max() < 1e-3 * np.abs(g0).max()
        assert np.abs(H - H0).max() < 1e-3 * np.abs(H0).max()


def test_projected_hessian_is_psd_under_compression():
    """Compression carried by plain SVK: the exact Hessian is indefinite, the projected one PSD."""
    x = _stretch(0.99, 0.985, z=1e-3)
    _, _, H = _eval(x, en.LAW_SVK, 2)
    assert np.linalg.eigvalsh(H).min() >= -1e-10 * np.abs(H).max()


def test_wrinkled_energy_is_uniaxial():
    """Wrinkled SVK state: relaxed energy = E e1^2 / 2 per volume (tension-field closed form)."""
    l1 = 1.02
    x = _stretch(l1, 0.97)
    W, _, _ = _eval(x, en.LAW_SVK_TF, 0, delta=0.0)
    _, area = _setup()
    e1 = 0.5 * (l1**2 - 1)
    assert W == pytest.approx(0.5 * E_PA * e1**2 * area[0] * H_M, rel=1e-12)


def test_taut_relaxed_equals_full_svk():
    """Taut state: relaxed and full SVK energies coincide (up to the delta^2/3 offset)."""
    x = _stretch(1.01, 1.008)
    Wr, gr, _ = _eval(x, en.LAW_SVK_TF, 1, delta=0.0)
    Wf, gf, _ = _eval(x, en.LAW_SVK, 1)
    assert Wr == pytest.approx(Wf, rel=1e-12)
    assert np.allclose(gr, gf, rtol=1e-10, atol=1e-12 * np.abs(gf).max())


def test_neo_hookean_wrinkled_stretch_minimises():
    """NH wrinkled energy equals the minimum over the compressive stretch (lambda2* = lambda1^-1/2)."""
    l1 = 1.05
    W, _, _ = _eval(_stretch(l1, 0.9), en.LAW_NH_TF, 0)
    l2s = np.linspace(0.8, 1.0, 20001)
    mu = E_PA / 3
    dens = 0.5 * mu * (l1**2 + l2s**2 + 1 / (l1**2 * l2s**2) - 3)
    _, area = _setup()
    assert W == pytest.approx(dens.min() * area[0] * H_M, rel=1e-7)


def test_orthotropic_stiffness_along_axis():
    """Orthotropic SVK: uniaxial strain along the material axis stores D11 e^2 / 2."""
    D = en.svk_voigt_matrix(1.8835e9, 6.7353e9, 0.37)  # seed Table 2.4 wet, 0.01 mm
    x = REST.copy()
    x[:, 0] *= 1.001
    W, _, _ = _eval(x, en.LAW_SVK, 0, D=D)
    _, area = _setup()
    e = 0.5 * (1.001**2 - 1)
    assert W == pytest.approx(0.5 * D[0, 0] * e**2 * area[0] * H_M, rel=1e-12)


def test_a_stress_free_element_keeps_its_stiffness():
    """An element at its exact rest shape carries no stress. Under the plane-stress law it still
    has its full material stiffness, D (as central differences of the gradient show). Under a
    relaxed law, compressed below the smoothing band, it is slack: no force and no stiffness.
    The kernel skips the work of such stress-free elements, but only where the stiffness
    vanishes too."""
    rest = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]) * 1e-2  # F = I exactly
    Dminv, area = en.element_rest_frames(rest, TRIS, np.array([(1.0, 0.0, 0.0)]))
    D = en.svk_voigt_matrix(E_PA, E_PA, NU)

    def ev(x, law, mode):
        g = np.zeros_like(x)
        hv = np.full((1, 9, 9), np.nan)
        s1 = np.zeros(1)
        W = en.membrane_eval(x, TRIS, Dminv, area, np.array([H_M]), law, E_PA, NU, 1e-6, D, mode,
                             g, hv, s1)
        return W, g.ravel(), hv[0]

    W, g, H = ev(rest.copy(), en.LAW_SVK, 2)
    assert W == 0.0 and np.abs(g).max() == 0.0
    h = 1e-9
    Hfd = np.zeros((9, 9))
    for k in range(9):
        xp, xm = rest.copy(), rest.copy()
        xp.flat[k] += h
        xm.flat[k] -= h
        Hfd[:, k] = (ev(xp, en.LAW_SVK, 1)[1] - ev(xm, en.LAW_SVK, 1)[1]) / (2 * h)
    # in-plane stiffness of the order E t (2e4 N/m here), and the analytic one equals it
    assert np.abs(Hfd).max() > 1e3
    assert np.abs(Hfd - H).max() < 1e-4 * np.abs(Hfd).max()
    slack = rest * [0.99, 0.995, 1.0]
    W, g, H = ev(slack, en.LAW_SVK_TF, 2)
    assert W == 0.0 and np.abs(g).max() == 0.0 and np.abs(H).max() == 0.0
