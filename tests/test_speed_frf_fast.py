"""Issue 17, speed-dependent FRFs: the faster pieces of ``speed_frf`` against their references.

- the modal-sum kernel (conjugate pairs summed as second-order terms) against its numpy twin;
- the Cholesky M-orthonormalisation of ``warm_basis`` against the definition ``X^T G X = I``
  and the eigen-decomposition branch it replaces;
- the quadratic warm start of the statics: exact on a quadratic path, the secant otherwise;
- the bearing contact pressures computed once per state;
- the sweep on the report's spindle (flange-mounted, as ``chatterkit report`` builds it): the
  default path against the direct path (``reuse_basis=False``, every speed solved from
  scratch), FRFs and modal models;
- the reduced basis reused across speeds (frf5): within 1e-4 of the direct path, rebuilt where
  the residual check fails, stale (and wrong) with the check disabled;
- the tool-point modes' contributions and receptance against the plain sum of the terms.
"""

from __future__ import annotations

import numpy as np
import pytest

import spindle_dyn as sd
from spindle_dyn.rotor import modal
from spindle_dyn.rotor._kernels import modal_frf_kernel, modal_frf_numpy
from spindle_dyn.spindle import sweeps


def _poles_and_residues(rng, n_pairs, n_real, with_loose=True):
    """Poles of a real first-order system: conjugate pairs (adjacent, positive imaginary part
    first, as LAPACK returns them) with conjugate residues, real poles, and (``with_loose``)
    one complex pole without partner (a non-real system)."""
    wn = rng.uniform(50.0, 3000.0, n_pairs)
    zeta = 10.0 ** rng.uniform(-4, -1, n_pairs)           # lightly damped down to 1e-4
    lam, res = [], []
    for w, z in zip(wn, zeta):
        p = complex(-z * w, w * np.sqrt(1.0 - z * z))
        r = rng.standard_normal(4) + 1j * rng.standard_normal(4)
        lam += [p, p.conjugate()]
        res += [r, r.conjugate()]
    for _ in range(n_real):
        lam.append(complex(-rng.uniform(1.0, 500.0), 0.0))
        res.append(rng.standard_normal(4) + 0j)
    if with_loose:
        lam.append(complex(-3.0, 700.0))
        res.append(rng.standard_normal(4) + 1j * rng.standard_normal(4))
    return np.array(lam), np.ascontiguousarray(np.array(res))


def test_modal_sum_kernel_with_conjugate_pairs_matches_numpy_twin():
    rng = np.random.default_rng(17)
    lam, res = _poles_and_residues(rng, 20, 3)
    # the grid passes through the resonances (|H| largest there)
    w = np.concatenate([np.linspace(0.0, 3500.0, 997), np.abs(lam.imag[:6])])
    h = modal_frf_kernel(w, lam, res)
    ref = modal_frf_numpy(w, lam, res)
    assert np.max(np.abs(h - ref)) <= 1e-12 * np.max(np.abs(ref))
    # and elementwise, away from the cancellation-free resonances too
    assert np.allclose(h, ref, rtol=1e-9, atol=1e-13 * np.max(np.abs(ref)))
    # a pair whose partner is not the exact conjugate is summed term by term
    lam2 = lam.copy()
    lam2[1] = lam2[1] * (1.0 + 1e-9)
    assert np.max(np.abs(modal_frf_kernel(w, lam2, res) - modal_frf_numpy(w, lam2, res))) \
        <= 1e-12 * np.max(np.abs(ref))


def test_modal_sum_kernel_on_a_spindle_state_eig():
    # the residues the spindle FRF sums (tool tip, 6000 rpm): kernel vs twin
    lin = sd.examples.seed_spindle().operating_point(rpm=6000.0, preload=900.0).linear()
    red = lin.reduced
    lam, X, Xinv = red.state_eig()
    nb = red.n_basis
    d = [lin._dofs("tool_tip", 1), lin._dofs("tool_tip", 2)]
    b = Xinv[:, nb:] @ np.linalg.solve(red.Mr, red.Phi[d].T)
    a = red.Phi[d] @ X[:nb]
    res = np.ascontiguousarray(np.einsum("oj,ji->joi", a, b).reshape(lam.size, -1))
    w = 2.0 * np.pi * np.linspace(0.0, 5000.0, 800)
    ref = modal_frf_numpy(w, lam, res)
    assert np.max(np.abs(modal_frf_kernel(w, lam, res) - ref)) <= 1e-12 * np.max(np.abs(ref))


def test_m_orthonormaliser_cholesky_and_eigen_branches():
    rng = np.random.default_rng(5)
    n = 60
    Mh = rng.standard_normal((n, n))
    M = Mh @ Mh.T + n * np.eye(n)                           # positive definite "mass"
    W = rng.standard_normal((n, 12))
    G = W.T @ M @ W
    X = modal._m_orthonormaliser(G)                         # well conditioned: Cholesky
    assert X.shape == (12, 12)
    assert np.allclose(X.T @ G @ X, np.eye(12), atol=1e-12)
    # same span as the eigen-decomposition branch: projector onto span(W X) equals that of W
    ev, U = np.linalg.eigh(G)
    Xe = U / np.sqrt(ev)
    P1, P2 = W @ X, W @ Xe
    assert np.allclose(P1 @ (P1.T @ M), P2 @ (P2.T @ M), atol=1e-10)
    # two dependent columns: the eigen branch drops them (10 directions left)
    Wd = np.hstack([W[:, :10], W[:, :2] @ np.array([[1.0, 2.0], [3.0, -1.0]])])
    Gd = Wd.T @ M @ Wd
    Xd = modal._m_orthonormaliser(Gd)
    assert Xd.shape == (12, 10)
    assert np.allclose(Xd.T @ Gd @ Xd, np.eye(10), atol=1e-8)


class _Op:
    def __init__(self, model, rpm, q):
        self.model, self.rpm, self.q, self.states = model, rpm, q, ("states", rpm)


def test_quadratic_warm_start_is_exact_on_a_quadratic_path():
    model = object()
    path = lambda r: np.array([1.0 + 2e-4 * r - 3e-8 * r * r, -0.5 + 1e-9 * r * r])  # noqa: E731
    a, b, c = (_Op(model, r, path(r)) for r in (1000.0, 1500.0, 2500.0))
    g = sweeps._predicted_quadratic(a, b, c, 3200.0)
    assert g.q == pytest.approx(path(3200.0), rel=1e-12)
    assert g.states is c.states and g.model is model
    # fewer than three speeds, another model, or a step too long: the secant of the last two
    for args in ((None, b, c), (_Op(object(), 1000.0, path(1000.0)), b, c)):
        s = sweeps._predicted_quadratic(*args, 3200.0)
        ref = sweeps._predicted(b, c, 3200.0)
        assert np.array_equal(s.q, ref.q)
    far = sweeps._predicted_quadratic(a, b, c, 5000.0)      # 2.5 x the last step
    assert np.array_equal(far.q, c.q)                       # the secant's own limit (s > 2)


def test_contact_pressures_once_per_state_and_copies():
    op = sd.examples.seed_spindle().operating_point(rpm=6000.0, preload=900.0)
    st = op.states[0]
    p1 = st.contact_pressures()
    fresh = st._contact_pressures()
    for k in fresh:
        assert np.array_equal(p1[k], fresh[k])
    p1["p_max_inner"][:] = -1.0                             # a caller's change stays its own
    assert np.array_equal(st.contact_pressures()["p_max_inner"], fresh["p_max_inner"])
    assert st.max_contact_pressure == pytest.approx(float(max(fresh["p_max_inner"].max(),
                                                              fresh["p_max_outer"].max())), rel=0)


@pytest.fixture(scope="module")
def report_sweeps():
    from chatterkit.app.pipeline import build_spindle
    from chatterkit.app.spec import load_spec

    spec = load_spec(None)
    sp = build_spindle(spec)
    rpm = np.linspace(0.0, 15000.0, 7)
    f = np.linspace(0.0, 5000.0, 400)
    pre = spec["spindle"]["preload"]
    warm = sp.speed_frf(rpm=rpm, freq_hz=f, preload=pre, point="tool_tip")
    direct = sp.speed_frf(rpm=rpm, freq_hz=f, preload=pre, point="tool_tip", reuse_basis=False)
    return f, warm, direct


def test_report_spindle_sweep_default_path_matches_direct_path(report_sweeps):
    # reference: the direct path, every speed's modes solved from scratch by the sparse
    # shift-invert eigensolver (both paths share the statics); the default path warm-starts
    # the modes by the checked subspace iteration (Cholesky-orthonormalised blocks)
    f, warm, direct = report_sweeps
    peak = np.max(np.abs(direct.values), axis=(1, 2, 3))
    dev = np.max(np.abs(warm.values - direct.values), axis=(1, 2, 3)) / peak
    # (the default path may also reuse a checked basis across speeds: within 1e-4, below)
    assert dev.max() < 1e-4
    for a, b in zip(warm.modal, direct.modal):
        assert a.freq_hz == pytest.approx(b.freq_hz, rel=1e-5)
        assert a.damping_ratio == pytest.approx(b.damping_ratio, rel=1e-3)
        ha, hb = a.receptance(f), b.receptance(f)
        assert np.max(np.abs(ha - hb)) < 1e-4 * np.max(np.abs(hb))


# ------------------------------------------------------------------ reused reduced basis
def _counted_sweep(monkeypatch, sp, rpm, f, pre, tol=None):
    """A default-path sweep (n_modal=1) and the number of basis rebuilds in it."""
    built = []
    orig = sweeps._ReusedBasis.__init__

    def init(self, lin, previous=None):
        built.append(float(lin.op.rpm))
        orig(self, lin, previous)

    monkeypatch.setattr(sweeps._ReusedBasis, "__init__", init)
    if tol is not None:
        monkeypatch.setattr(sweeps, "REUSE_TOL", tol)
    res = sp.speed_frf(rpm=rpm, freq_hz=f, preload=pre, point="tool_tip", n_modal=1)
    monkeypatch.undo()
    return res, built


@pytest.fixture(scope="module")
def report_spindle():
    from chatterkit.app.pipeline import build_spindle
    from chatterkit.app.spec import load_spec

    spec = load_spec(None)
    return build_spindle(spec), float(spec["spindle"]["preload"])


def test_reused_basis_matches_direct_path_and_is_rebuilt_when_stale(report_spindle, monkeypatch):
    # reference: the direct path (reuse_basis=False: every speed's modes from the sparse
    # shift-invert eigensolver and static corrections by a sparse solve); the stated tolerance
    # of the default path is 1e-4 of the peak receptance (REUSE_TOL = 1e-4 on the residuals)
    sp, pre = report_spindle
    rpm = np.linspace(0.0, 15000.0, 31)                     # 500 rpm steps
    f = np.linspace(0.0, 5000.0, 300)
    direct = sp.speed_frf(rpm=rpm, freq_hz=f, preload=pre, point="tool_tip", n_modal=1,
                          reuse_basis=False)
    peak = np.max(np.abs(direct.values))

    reused, built = _counted_sweep(monkeypatch, sp, rpm, f, pre)
    dev = np.max(np.abs(reused.values - direct.values)) / peak
    assert dev < 1e-4
    assert 2 <= len(built) <= rpm.size // 2                # reused at most speeds, rebuilt too
    assert built[0] == 0.0

    # the check disabled: the first speed's basis serves the whole sweep and goes stale
    stale, built_stale = _counted_sweep(monkeypatch, sp, rpm, f, pre, tol=np.inf)
    assert built_stale == [0.0]
    assert np.max(np.abs(stale.values - direct.values)) / peak > 1e-4

    # the check itself: the residual of a basis reused far away is large, nearby small
    ops = [sp.operating_point(rpm=r, preload=pre) for r in (6000.0, 6200.0, 6400.0, 12000.0)]
    rb = sweeps._ReusedBasis(ops[0].linear())
    rb = sweeps._ReusedBasis(ops[1].linear(), rb)
    _, near = rb.at(ops[2], np.inf)
    _, far = rb.at(ops[3], np.inf)
    assert near < 1e-4 < far


def test_point_mode_contributions_and_receptance_match_the_sum_of_terms():
    # reference: each mode's term r/(s - lambda) + conj(r)/(s - conj(lambda)) summed directly
    # on the (f, n, 2, 2) array (the definition in tool_point's docstring)
    from spindle_dyn.spindle.tool_point import PointModes

    rng = np.random.default_rng(17)
    n = 30
    wn = 2 * np.pi * rng.uniform(50.0, 8000.0, n)
    z = 10.0 ** rng.uniform(-4, -1, n)
    lam = -z * wn + 1j * wn * np.sqrt(1 - z * z)
    res = (rng.standard_normal((n, 2, 2)) + 1j * rng.standard_normal((n, 2, 2))) * 1e-6
    pm = PointModes(0.0, lam, res)
    f = np.linspace(0.0, 5000.0, 700)
    s = 2j * np.pi * f[:, None, None, None]
    term = res[None] / (s - lam[None, :, None, None]) + res.conj()[None] / (s - lam.conj()[None, :, None, None])
    ref = np.sqrt((np.abs(term) ** 2).sum(axis=(2, 3))).max(axis=0)
    assert np.max(np.abs(pm.contributions(f) - ref) / ref) < 1e-12
    h = term.sum(axis=1)
    assert np.max(np.abs(pm.receptance(f) - h)) < 1e-13 * np.max(np.abs(h))
    sel = [3, 7, 11]
    assert np.max(np.abs(pm.receptance(f, sel) - term[:, sel].sum(axis=1))) < 1e-13 * np.max(np.abs(h))
