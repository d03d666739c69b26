"""Time-domain milling on complex modes (``stability.simulate`` with a ``ComplexModalModel``):
the first-order blocks of ``state_space()`` (the realisation the lobes use), gyroscopic cross
terms carried exactly.

Checks, each against something independent of the new kernel:
- a model with real, symmetric residues: the same cut as on the real-mode path (the old kernels)
  to round-off, for straight flutes, a helix with process damping and a ball-end mill;
- the free vibration of a block against the analytic ``2 Re(c exp(lambda t) z0)``;
- the steady state under a periodic force against the receptance of the model (frequency
  domain), where the reciprocal part (R + R^T)/2 (the old approximation) is off by far more;
- the stability boundary at one speed against the semi-discretization lobes of the same model.
"""

import warnings

import numpy as np
import pytest

import stability
import tooling
from chatterkit.errors import InputError
from spindle_dyn.frf.complex_modes import ComplexModalModel
from stability.simulate import _run, _setup, discretize_state_space, reciprocal_part


def whirl_model(skew=0.5):
    """Two whirl modes of a rotating spindle (H_xx = H_yy, H_xy = -H_yx: non-reciprocal) and
    one real mode along (0.8, 0.6); ``skew`` scales the cross terms of the whirl modes, which
    cancel at high frequency (sum of Re R = 0: a displacement output, no velocity feedthrough).
    With skew < 1 the whirl residues have rank 2 (two blocks each)."""
    f = np.array([640.0, 720.0, 1100.0])
    z = np.array([0.03, 0.025, 0.04])
    k = np.array([3e7, 3.5e7, 6e7])
    w = 2 * np.pi * f
    rho = 1.0 / (2j * (k / w ** 2) * w * np.sqrt(1 - z ** 2))
    res = np.empty((3, 2, 2), complex)
    res[0] = rho[0] * np.array([[1, -1j * skew], [1j * skew, 1]]) / 2
    res[1] = np.array([[rho[1], 1j * skew * rho[0]], [-1j * skew * rho[0], rho[1]]]) / 2
    res[2] = rho[2] * np.outer([0.8, 0.6], [0.8, 0.6])
    return ComplexModalModel.from_poles(f, z, res)


REAL = stability.ModalModel(freq_hz=[600.0, 650.0, 1400.0], damping_ratio=[0.02, 0.03, 0.05],
                            stiffness=[2e7, 2.5e7, 8e7], shapes=[[1, 0], [0, 1], [0.6, 0.8]])
COEF = tooling.CuttingCoefficients(ktc=6e8, krc=2e8, kte=2e4, kre=1e4)


def _cut(tool=None, **kw):
    tool = tool or tooling.EndMill(diameter=0.02, flutes=2)
    return stability.Cut(tool=tool, coefficients=COEF, radial_immersion=0.5, direction="down", **kw)


@pytest.mark.parametrize("case", ["straight", "helix_process_damping", "ball_end"])
def test_symmetric_residues_agree_with_the_real_mode_path(case):
    # the same dynamics as real modes (the real-mode kernels milling_kernel, milling_kernel_pd;
    # a general cutter runs real modes as blocks of (q, q'), simulate._real_mode_blocks: agreed
    # with the former milling_kernel_slices to 6e-15) and as complex modes (first-order blocks
    # of state_space(), another realisation): a real mode is one block, so the histories agree
    # to round-off
    cm = ComplexModalModel.from_modal(REAL)
    kw = dict(rpm=9000.0, axial_depth=2e-3, feed_per_tooth=1e-4, revolutions=10)
    if case == "straight":
        cut = _cut()
    elif case == "helix_process_damping":
        cut = _cut(tooling.EndMill(diameter=0.02, flutes=4, helix_deg=30.0),
                   process_damping=4e13, wear_land=1e-4)
        kw["rpm"] = 2000.0
    else:
        cut = _cut(tooling.BallEndMill(diameter=0.02, flutes=2))
    real = stability.simulate(REAL, cut, **kw)
    comp = stability.simulate(cm, cut, **kw)
    scale = np.abs(real.displacement).max()
    assert scale > 1e-7
    assert np.abs(comp.displacement - real.displacement).max() < 1e-9 * scale
    assert np.abs(comp.forces - real.forces).max() < 1e-9 * np.abs(real.forces).max()
    np.testing.assert_allclose(comp.chip_thickness, real.chip_thickness, rtol=0,
                               atol=1e-9 * real.chip_thickness.max())
    assert comp.chatter == real.chatter


def test_numpy_twin_agrees_with_the_kernel_on_gyroscopic_modes():
    m = whirl_model()
    cut = _cut(tooling.EndMill(diameter=0.02, flutes=3, helix_deg=30.0), process_damping=4e13,
               wear_land=1e-4)
    kw = dict(rpm=3000.0, axial_depth=3e-3, feed_per_tooth=1e-4, revolutions=3)
    fast = stability.simulate(m, cut, **kw)
    slow = stability.simulate(m, cut, engine="numpy", **kw)
    scale = np.abs(fast.displacement).max()
    assert np.abs(fast.displacement - slow.displacement).max() < 1e-10 * scale
    assert np.abs(fast.forces - slow.forces).max() < 1e-10 * np.abs(fast.forces).max()


def test_free_vibration_of_the_blocks_is_the_analytic_one():
    # cutting off, a state z0 per block: (x, y)(t) = sum 2 Re(c_r exp(lambda_r t) z0_r) exactly
    m = whirl_model()
    rng = np.random.default_rng(5)
    a, _, c = m.state_space()
    z0 = rng.standard_normal((a.shape[0] // 2, 2)) * 1e-6
    res = stability.simulate(m, _cut(), 6000.0, 1e-3, 1e-4, revolutions=6, initial_state=z0,
                             cutting=False)
    lam = np.diag(a)[::2] + 1j * np.diag(a, -1)[::2]
    cz = c[:, 0::2] - 1j * c[:, 1::2]                       # 2 Re(c z) = C (Re z, Im z)
    zt = (z0[:, 0] + 1j * z0[:, 1])[None, :] * np.exp(lam[None, :] * res.time[:, None])
    ref = (zt @ cz.T).real
    assert np.abs(res.displacement - ref).max() < 1e-12 * np.abs(ref).max()
    with pytest.raises(InputError, match="initial_state"):
        stability.simulate(m, _cut(), 6000.0, 1e-3, 1e-4, revolutions=3, initial_state=np.zeros((2, 2)))


def _periodic_response_error(m, steps_per_tooth, model_for_prediction=None):
    """Largest error of the steady tooth-passing harmonics 1-5 of the displacement against the
    receptance prediction, relative to the largest harmonic."""
    coef = tooling.CuttingCoefficients(ktc=1.0, krc=1.0, kte=3e4, kre=2e4)
    cut = stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=2), coefficients=coef,
                        radial_immersion=0.5, direction="down")
    rpm, spt = 9000.0, steps_per_tooth
    with warnings.catch_warnings():
        warnings.simplefilter("error")                      # no approximation warning any more
        res = stability.simulate(m, cut, rpm, 5e-3, 1e-4, revolutions=60, steps_per_tooth=spt)
    n_win = 20 * 2 * spt                                    # the last 20 revolutions
    x = np.fft.rfft(res.displacement[-n_win:], axis=0) / n_win
    f = np.fft.rfft(res.forces[-n_win:, :2], axis=0) / n_win
    harm = np.arange(1, 6)
    bins = harm * 40                                        # 40 tooth periods in the window
    fh = harm * rpm / 60.0 * 2
    pred = np.zeros((harm.size, 2), complex)
    model = model_for_prediction or m
    for k in range(-3, 4):
        fk = fh + k / res.dt                                # aliases of the sampled force
        h = model.receptance(np.abs(fk))
        h = h if k >= 0 else np.conj(h)                     # H(-w) = conj H(w)
        pred += np.einsum("nij,nj->ni", h, f[bins]) * np.sinc(fk * res.dt)[:, None]
    return np.abs(x[bins] - pred).max() / np.abs(x[bins]).max()


def test_periodic_steady_state_matches_the_receptance():
    # edge forces only (ktc, krc ~ 0: no regeneration), so the force is a tooth-periodic
    # sequence of samples, each held over one step around its time (the staircase's spectrum is
    # the samples' times sinc(f dt), with the aliases f + m / dt): the steady displacement at
    # each tooth-passing harmonic must be the receptance of the model (cross terms included)
    # times that force, within the integration error of the kernel: the read-out at t_k+1
    # holds F_k over the last half step, an error B(dt/2) (F_k+1 - F_k) = O(dt^2) O(dt), third
    # order
    m = whirl_model()
    e64 = _periodic_response_error(m, 64)
    e128 = _periodic_response_error(m, 128)
    assert e64 < 1e-3 and 6.0 < e64 / e128 < 10.0          # measured 3.9e-4 and 7.9
    # the old reciprocal-part model (R + R^T)/2 misses the cross terms by far more
    assert _periodic_response_error(m, 64, reciprocal_part(m)) > 0.1


def test_stability_boundary_agrees_with_the_lobes():
    # at 13,000 rpm the sd limit of the model (9.76 mm; 14.5 mm for its reciprocal part, the
    # approximation simulate used before) is bracketed within +-15 %: 0.85 x stable (decaying),
    # 1.15 x chatter; the reciprocal part would call 1.15 x stable
    m = whirl_model()
    cut = stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=2),
                        coefficients=tooling.CuttingCoefficients(ktc=6e8, krc=2e8),
                        radial_immersion=0.5, direction="down")
    rpm = 13000.0
    a_sd = float(stability.lobes(m, cut, [rpm], method="sd", steps=60).axial_depth[0])
    a_rp = float(stability.lobes(reciprocal_part(m), cut, [rpm], method="sd", steps=60).axial_depth[0])
    assert 9.5e-3 < a_sd < 10.5e-3 and a_rp > 1.35 * a_sd
    below = stability.simulate(m, cut, rpm, 0.85 * a_sd, 1e-4, revolutions=60)
    above = stability.simulate(m, cut, rpm, 1.15 * a_sd, 1e-4, revolutions=60)
    old = stability.simulate(reciprocal_part(m), cut, rpm, 1.15 * a_sd, 1e-4, revolutions=60)
    assert not below.chatter and below.trend < 0.6
    assert above.chatter and above.trend > 0.95
    assert not old.chatter


def test_blocks_of_the_state_space():
    # discretize_state_space: the half step twice is the full step; the steady state of a
    # constant force is the static receptance
    m = whirl_model()
    dt = 2e-5
    a_f, b_f, a_h, b_h, c_out, v_out, d_out = discretize_state_space(m, dt)
    np.testing.assert_allclose(np.einsum("rij,rjk->rik", a_h, a_h), a_f, atol=1e-14)
    np.testing.assert_allclose(np.einsum("rij,rjk->rik", a_h, b_h) + b_h, b_f, rtol=1e-12,
                               atol=1e-14 * np.abs(b_f).max())
    eye = np.eye(2)
    s_inf = np.linalg.solve(eye[None] - a_f, b_f)           # fixed point of s <- A s + B F
    static = np.einsum("rij,rjk->ik", c_out, s_inf)
    np.testing.assert_allclose(static, m.receptance([0.0])[0].real, rtol=1e-9)
    # the cross terms cancel at high frequency: no velocity feedthrough of the force
    _, b, c = m.state_space()
    assert np.abs(d_out).max() < 1e-12 * np.abs(c).max() * np.abs(b).max()
    # the velocity readout is the derivative of the displacement readout (central difference
    # of the free motion over +-h, h = 1e-8 s: error ~ (lambda h)^2 ~ 5e-9)
    h = 1e-8
    a_p = discretize_state_space(m, 2 * h)[2]
    s0 = np.random.default_rng(1).standard_normal((a_p.shape[0], 2))
    dx = np.einsum("rij,rjk,rk->i", c_out, a_p - np.linalg.inv(a_p), s0) / (2 * h)
    np.testing.assert_allclose(dx, np.einsum("rij,rj->i", v_out, s0), rtol=1e-6)
    setup = _setup(m, _cut(), 6000.0, 1e-3, 1e-4, 2, None, None, None, None, None)
    assert setup.blocks is not None and setup.state0.shape == (c.shape[1] // 2, 2) == (5, 2)
    _run(setup)


@pytest.mark.parametrize("dt", [0.0, -1e-5, float("nan"), float("inf")])
def test_discretize_state_space_refuses_a_bad_step(dt):
    # a zero, negative or non-finite step gave silent identity/NaN blocks before
    with pytest.raises(InputError, match="dt"):
        discretize_state_space(whirl_model(), dt)


def test_discretize_state_space_refuses_real_modes():
    real = stability.ModalModel.uncoupled(x=[(922.0, 0.011, 1.34005e6)], y=[])
    with pytest.raises(InputError, match="ComplexModalModel"):
        discretize_state_space(real, 1e-5)
