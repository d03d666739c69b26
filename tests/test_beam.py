"""Element-level checks of the Timoshenko beam (spindle_dyn.rotor.beam).

Independent references: the closed-form patterns are compared with Gauss integration of
Nelson's (1980) Timoshenko shape functions; matrix laws (symmetry, skew gyroscopic matrix,
positive-definite mass) are checked with hypothesis over random hollow sections.
"""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import spindle_dyn as sd
from spindle_dyn.rotor.beam import (_XY, _XZ, _plane_patterns, cowper_shear_factor, element_matrices,
                              shape_functions)
from chatterkit.errors import InputError

STEEL = sd.Material(E=211e9, nu=0.3, rho=7810.0)


def _gauss(n=8):
    x, w = np.polynomial.legendre.leggauss(n)
    return (x + 1) / 2, w / 2


@pytest.mark.parametrize("phi", [0.0, 0.05, 0.8])
def test_patterns_equal_integrals_of_timoshenko_shape_functions(phi):
    L = 0.3
    k, mt, mr, kp = _plane_patterns(L, phi)
    xi, w = _gauss()
    w = w * L
    Nv, Nb = shape_functions(xi, L, phi)
    # exact derivatives of the cubic shape functions by a 2-point-stencil-free route:
    # differentiate the polynomials with numpy
    h = 1e-5
    Nvp = (shape_functions(xi + h, L, phi)[0] - shape_functions(xi - h, L, phi)[0]) / (2 * h * L)
    Nbp = (shape_functions(xi + h, L, phi)[1] - shape_functions(xi - h, L, phi)[1]) / (2 * h * L)
    assert np.allclose(np.einsum("g,gi,gj->ij", w, Nv, Nv), mt, rtol=1e-12, atol=1e-14)
    assert np.allclose(np.einsum("g,gi,gj->ij", w, Nb, Nb), mr, rtol=1e-12, atol=1e-12)
    assert np.allclose(np.einsum("g,gi,gj->ij", w, Nvp, Nvp), kp, rtol=1e-8, atol=1e-8)
    if phi > 0:          # EI = 1, k_s G A = 12 / (phi L^2)
        kga = 12.0 / (phi * L * L)
        kn = (np.einsum("g,gi,gj->ij", w, Nbp, Nbp)
              + kga * np.einsum("g,gi,gj->ij", w, Nvp - Nb, Nvp - Nb))
        assert np.allclose(kn, k, rtol=1e-7, atol=1e-6 * np.abs(k).max())


def test_cowper_solid_and_hollow():
    # Cowper (1966): solid circle 6(1+nu)/(7+6nu); thin tube m -> 1: 2(1+nu)/(4+3nu)
    assert cowper_shear_factor(0.1, 0.0, 0.3) == pytest.approx(6 * 1.3 / 8.8, rel=1e-14)
    assert cowper_shear_factor(1.0, 0.999999, 0.3) == pytest.approx(2 * 1.3 / 4.9, rel=1e-5)


def test_element_euler_bernoulli_limits_and_axial():
    e = element_matrices(0.2, 0.05, 0.02, STEEL, shear=False, rotary_inertia=False)
    A = np.pi * (0.05 ** 2 - 0.02 ** 2) / 4
    I = np.pi * (0.05 ** 4 - 0.02 ** 4) / 64
    L = 0.2
    # classic Euler-Bernoulli stiffness of the x-y plane
    kxy = 211e9 * I / L ** 3 * np.array([[12, 6 * L, -12, 6 * L], [6 * L, 4 * L * L, -6 * L, 2 * L * L],
                                          [-12, -6 * L, 12, -6 * L], [6 * L, 2 * L * L, -6 * L, 4 * L * L]])
    assert np.allclose(e.K[np.ix_(_XY, _XY)], kxy, rtol=1e-13)
    T = np.diag([1, -1, 1, -1])
    assert np.allclose(e.K[np.ix_(_XZ, _XZ)], T @ kxy @ T, rtol=1e-13)
    assert e.K[0, 0] == pytest.approx(211e9 * A / L, rel=1e-13)
    assert e.M[0, 5] == pytest.approx(7810 * A * L / 6, rel=1e-13)
    # total translational mass: rigid translation in y picks up rho A L
    r = np.zeros(10)
    r[[1, 6]] = 1.0
    assert r @ e.M @ r == pytest.approx(7810 * A * L, rel=1e-13)
    assert np.allclose(e.MC[np.ix_(_XY, _XY)], e.M[np.ix_(_XY, _XY)])
    assert np.all(e.MC[0] == 0) and np.all(e.MC[:, 5] == 0)


def test_gyroscopic_rigid_tilt_equals_polar_inertia():
    # a rigid element tilting with unit theta_y rate couples into theta_z with its polar inertia
    L, d = 0.1, 0.06
    e = element_matrices(L, d, 0.0, STEEL)
    J = np.pi * d ** 4 / 32
    # rigid-body rotation about z: theta_z = 1 at both nodes, v = x - L/2 (so v1 = -L/2, v2 = L/2)
    qz = np.zeros(10); qz[[4, 9]] = 1.0; qz[1], qz[6] = -L / 2, L / 2
    # rigid rotation about y: theta_y = 1, w = -(x - L/2)
    qy = np.zeros(10); qy[[3, 8]] = 1.0; qy[2], qy[7] = L / 2, -L / 2
    assert qy @ e.G @ qz == pytest.approx(7810 * J * L, rel=1e-12)


sections = st.tuples(st.floats(0.005, 0.5), st.floats(0.01, 0.3), st.floats(0.0, 0.95),
                     st.floats(0.0, 0.45))


@settings(max_examples=30, deadline=None)
@given(sections, st.booleans(), st.booleans())
def test_matrix_laws(sec, shear, rotary):
    length, d_out, ratio, nu = sec
    mat = sd.Material(E=200e9, nu=nu, rho=7800.0)
    e = element_matrices(length, d_out, ratio * d_out, mat, shear=shear, rotary_inertia=rotary)
    for name in ("M", "K", "KP", "MC"):
        A = getattr(e, name)
        assert np.allclose(A, A.T, rtol=0, atol=1e-12 * np.abs(A).max()), name
    assert np.allclose(e.G, -e.G.T, rtol=0, atol=1e-14 * np.abs(e.G).max())
    assert np.linalg.eigvalsh(e.M / np.abs(e.M).max()).min() > 0
    # K is positive semi-definite with exactly the 5 rigid-body modes of a free element
    ev = np.linalg.eigvalsh(e.K / np.abs(e.K).max())
    assert np.sum(ev < 1e-9) == 5 and ev.min() > -1e-9


def test_bad_sections():
    with pytest.raises(InputError, match="d_in"):
        element_matrices(0.1, 0.05, 0.05, STEEL)
    with pytest.raises(InputError, match="length"):
        element_matrices(0.0, 0.05, 0.0, STEEL)
    with pytest.raises(InputError, match="d_out"):
        element_matrices(0.1, float("nan"), 0.0, STEEL)
