"""The compiled spectrum path and the speed-independent set-up memo of the lobe engine
(issue 12, speed): each checked against an independent computation of the same quantity.

- ``_lobe_kernels.hess_eigvals`` (balancing, Hessenberg form, Francis double-shift QR) against
  LAPACK (``numpy.linalg.eigvals``) on random, badly scaled, companion-like and rank-deficient
  matrices.
- ``_lobe_kernels.sd_spectrum_unit`` / ``sd_spectrum_blocks``: the period maps equal the existing
  kernel's (``sd_transition`` of ``MillingDDE.sd_blocks``) exactly, the log spectral radius
  equals the numpy path's (``FAST_SPECTRUM = False``) to rounding.
- The memo of the speed-independent set-up: a process-damping cut (whose velocity term depends
  on rpm) gives the same blocks and depths with the memo warm from another speed as computed
  fresh; modal models differing in one number never share an entry.
- Helical flutes: the interval averages are exact zeros only where the dropped values were
  rounding noise; the critical depth is unchanged.
- The compiled helical interval averages (``_lobe_kernels.helix_average``) against the numpy
  path (``EngagementIntegrals.Q`` along the flute, ``MillingDDE._helix_engaged``;
  ``milling_dde.FAST_HELIX = False``): the same values and zero steps, the same lobes.
"""

import sys

import numpy as np
import pytest

import stability
import tooling
from stability import _lobe_kernels as kernels
from stability import milling_dde as mdde
from stability.milling_dde import MillingDDE

L = sys.modules["stability.lobes"]
COEF = tooling.CuttingCoefficients(ktc=6e8, krc=2e8)
#: Insperger-Stepan 1-DOF benchmark mode (as in benchmarks/bench_lobe_speed.py)
DYN1 = stability.ModalModel.uncoupled(x=[(922.0, 0.011, 1.34005e6)], y=[])
DYN3 = stability.ModalModel.uncoupled(x=[(922.0, 0.011, 1.34005e6), (1500.0, 0.02, 3e6)],
                                      y=[(1000.0, 0.02, 2e6)])


def _cut(flutes=2, immersion=0.1, helix=0.0, **kw):
    return stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=flutes, helix_deg=helix),
                         coefficients=COEF, radial_immersion=immersion, **kw)


def test_hessenberg_qr_eigenvalues_match_lapack():
    rng = np.random.default_rng(3)
    for trial in range(120):
        n = int(rng.integers(1, 50))
        a = rng.standard_normal((n, n))
        if trial % 4 == 1:                                   # badly scaled rows
            a = a * np.exp(rng.uniform(-8.0, 8.0, (n, 1)))
        elif trial % 4 == 2:                                 # companion-like (a delay shift)
            a = np.diag(np.ones(n - 1), -1)
            a[0] = 0.3 * rng.standard_normal(n)
        elif trial % 4 == 3:                                 # zero columns (never-read history)
            a[:, rng.integers(0, n, n // 3)] = 0.0
        wr, wi = np.empty(n), np.empty(n)
        assert kernels.hess_eigvals(a, wr, wi)
        ref = np.linalg.eigvals(a)
        got = wr + 1j * wi
        scale = max(np.abs(ref).max(), 1e-300)
        assert abs(np.abs(got).max() - np.abs(ref).max()) <= 1e-11 * scale
        # every eigenvalue has a LAPACK partner (multiple eigenvalues: to their sensitivity)
        dist = np.abs(got[:, None] - ref[None, :]).min(axis=1)
        assert np.all(dist <= 1e-6 * scale), trial


@pytest.mark.parametrize("dyn, flutes, immersion, pitch", [
    (DYN1, 2, 0.1, None), (DYN3, 3, 0.5, None), (DYN3, 4, 1.0, [80.0, 100.0, 80.0, 100.0])])
def test_compiled_spectrum_equals_the_numpy_path(dyn, flutes, immersion, pitch):
    tool = tooling.EndMill(diameter=0.02, flutes=flutes, pitch_deg=pitch)
    cut = stability.Cut(tool=tool, coefficients=COEF, radial_immersion=immersion)
    depths = np.geomspace(1e-5, 2e-2, 6)
    prob = L._SpeedProblem(dyn, cut, 11000.0, "sd", 24, "average")
    dde = prob.dde
    ap1, b1, cut1 = dde.sd_unit()
    phi, keep, logs, ok = kernels.sd_spectrum_unit(dde.a_free, ap1, b1, cut1, depths, dde.cd, dde.r,
                                                dde.delta, dde.dt, 10**6)
    a, b, cutting = dde.sd_blocks(depths)
    ref = kernels.sd_transition(np.ascontiguousarray(a), np.ascontiguousarray(b), dde.cd, dde.r,
                                dde.delta, dde.dt, cutting, dde.a_free)
    assert np.array_equal(phi, ref)                          # same arithmetic, same maps
    for i in range(depths.size):
        assert np.array_equal(keep[i], np.any(ref[i] != 0.0, axis=0))
    assert ok.all()
    rho = np.array([np.abs(np.linalg.eigvals(m)).max() for m in ref])
    assert np.allclose(logs[:, 0], np.log(rho), rtol=0.0, atol=1e-12)
    # the whole spectrum method, compiled against numpy (small maps: dense, large: Arnoldi)
    try:
        L.FAST_SPECTRUM = False
        want = prob.spectrum(depths)
    finally:
        L.FAST_SPECTRUM = True
    got = prob.spectrum(depths)
    assert np.allclose(got[0], want[0], rtol=0.0, atol=1e-10)


def test_lobes_compiled_against_numpy_path_and_helix_unchanged():
    rpm = np.linspace(6000.0, 20000.0, 12)
    for cut in (_cut(), _cut(helix=30.0)):
        new = stability.lobes(DYN1, cut, rpm, method="sd").axial_depth
        try:
            L.FAST_SPECTRUM = False
            ref = stability.lobes(DYN1, cut, rpm, method="sd").axial_depth
        finally:
            L.FAST_SPECTRUM = True
        assert np.allclose(new, ref, rtol=1e-8)


def test_helix_zeros_are_rounding_noise_and_keep_the_depth(monkeypatch):
    worst = 0.0
    for flutes, immersion, direction in ((2, 0.1, "down"), (2, 0.05, "up"), (4, 1.0, "down")):
        for helix in (10.0, 45.0):
            cut = _cut(flutes, immersion, helix, direction=direction)
            dde = MillingDDE(DYN1, cut, 7000.0, 48)
            depths = np.geomspace(1e-5, 0.05, 7)
            phi = dde.omega * (np.arange(dde.m + 1) * dde.dt)[:, None] + dde._theta[None, :]
            f = dde._flute_integral(phi, depths)
            w = (f[:, 1:] - f[:, :-1]) / (dde.omega * dde.dt)
            mask = dde._helix_engaged(phi, depths)
            assert (~mask).any()
            worst = max(worst, np.abs(w[~mask]).max() / np.abs(w).max())
    assert worst < 1e-12
    # the critical depth with the noise kept (mask all True) is the same
    cut = _cut(helix=30.0)
    a = stability.critical_depth(DYN1, cut, 12000.0, method="sd")
    monkeypatch.setattr(mdde, "FAST_HELIX", False)          # the numpy path reads the mask
    monkeypatch.setattr(MillingDDE, "_helix_engaged",
                        lambda self, phi, depths: np.ones((len(depths), phi.shape[0] - 1, phi.shape[1]), bool))
    b = stability.critical_depth(DYN1, cut, 12000.0, method="sd")
    assert a == pytest.approx(b, rel=1e-9)


def test_memo_keeps_the_rpm_dependent_process_damping_term():
    cut = _cut(flutes=4, immersion=0.5, process_damping=4e13, wear_land=1e-4)
    dyn = stability.ModalModel.uncoupled(x=[(600.0, 0.02, 2e7)], y=[(650.0, 0.02, 2.5e7)])
    mdde._MEMO.clear()
    warm = MillingDDE(dyn, cut, 1500.0, 32).sd_unit()        # memo warm from another speed
    at_3000 = MillingDDE(dyn, cut, 3000.0, 32).sd_unit()
    mdde._MEMO.clear()
    fresh = MillingDDE(dyn, cut, 3000.0, 32).sd_unit()
    for x, y in zip(at_3000, fresh):
        assert np.allclose(x, y, rtol=1e-13, atol=0.0)
    # the velocity term differs between the speeds (C l^2 / (4 V), V = pi D n / 60)
    assert not np.allclose(warm[0], at_3000[0], rtol=1e-6)
    no_pd = MillingDDE(dyn, _cut(flutes=4, immersion=0.5), 3000.0, 32).sd_unit()
    assert np.allclose(no_pd[1], at_3000[1]) and not np.allclose(no_pd[0], at_3000[0], rtol=1e-6)
    # lobes with the memo warm from other speeds equal those computed with an empty memo
    rpm = [1500.0, 3000.0]
    mdde._MEMO.clear()
    cold = stability.lobes(dyn, cut, rpm, method="sd").axial_depth
    stability.lobes(dyn, cut, [1000.0, 2200.0], method="sd")
    warm_lobes = stability.lobes(dyn, cut, rpm, method="sd").axial_depth
    assert np.allclose(warm_lobes, cold, rtol=1e-9)


def test_memo_is_keyed_on_the_modal_content():
    cut = _cut()
    a = MillingDDE(DYN1, cut, 9000.0, 20)
    other = stability.ModalModel.uncoupled(x=[(922.0, 0.011, 1.34005e6 * (1 + 1e-12))], y=[])
    b = MillingDDE(other, cut, 9000.0, 20)
    assert not np.array_equal(a.a_free, b.a_free)
    assert not np.array_equal(a.sd_unit()[0], b.sd_unit()[0])
    same = stability.ModalModel.uncoupled(x=[(922.0, 0.011, 1.34005e6)], y=[])
    c = MillingDDE(same, cut, 9000.0, 20)
    assert np.array_equal(a.a_free, c.a_free) and np.array_equal(a.sd_unit()[1], c.sd_unit()[1])
    # a different number of steps is a different entry
    d = MillingDDE(DYN1, cut, 9000.0, 21)
    assert d.sd_unit()[0].shape[0] == 21


@pytest.mark.parametrize("flutes, immersion, direction, helix, pitch", [
    (2, 0.1, "down", 30.0, None), (2, 0.05, "up", 45.0, None), (3, 0.5, "up", 10.0, None),
    (4, 1.0, "down", 30.0, [80.0, 100.0, 80.0, 100.0])])
def test_compiled_helix_averages_equal_the_numpy_path(monkeypatch, flutes, immersion, direction,
                                                      helix, pitch):
    tool = tooling.EndMill(diameter=0.02, flutes=flutes, helix_deg=helix, pitch_deg=pitch)
    cut = stability.Cut(tool=tool, coefficients=COEF, radial_immersion=immersion,
                        direction=direction)
    depths = np.geomspace(2e-5, 0.04, 7)           # lags 1e-3 .. 2.3 rad at 30 deg
    for rpm, steps in ((6000.0, 40), (17000.0, 24)):
        dde = MillingDDE(DYN3, cut, rpm, steps)
        got = dde.interval_average(depths)
        monkeypatch.setattr(mdde, "FAST_HELIX", False)
        want = MillingDDE(DYN3, cut, rpm, steps).interval_average(depths)
        monkeypatch.setattr(mdde, "FAST_HELIX", True)
        assert got.shape == want.shape
        assert np.array_equal(got == 0.0, want == 0.0)          # the same free-flight steps
        assert np.abs(got - want).max() <= 1e-13 * np.abs(want).max()


def test_compiled_helix_lobes_equal_the_numpy_path(monkeypatch):
    # Insperger-Stepan 1-DOF mode (DYN1), a_e/D 0.1 down, with a 30 deg helix: the lobes
    # (depth, crossings, error estimates) of both helix paths agree to rounding
    rpm = np.linspace(7000.0, 21000.0, 10)
    cut = _cut(helix=30.0)
    new = stability.lobes(DYN1, cut, rpm, method="sd")
    monkeypatch.setattr(mdde, "FAST_HELIX", False)
    ref = stability.lobes(DYN1, cut, rpm, method="sd")
    assert np.array_equal(np.isfinite(new.axial_depth), np.isfinite(ref.axial_depth))
    assert np.allclose(new.axial_depth, ref.axial_depth, rtol=1e-9)
    assert np.allclose(new.depth_error, ref.depth_error, rtol=1e-6, atol=1e-12)
    assert np.all(new.depth_error <= 0.01 * new.axial_depth + 1e-15)


def test_compiled_helix_blocks_with_process_damping_equal_the_numpy_path(monkeypatch):
    # the damping view (ktc = 0, krc = C l^2 / (4 V); C = 4e13 N/m^3, Wu 1989, as in
    # tests/test_process_damping.py) goes through the same compiled loop
    cut = stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=4, helix_deg=30.0),
                        coefficients=COEF, radial_immersion=0.5, process_damping=4e13)
    depths = np.array([1e-4, 2e-3, 1e-2])
    got = MillingDDE(DYN3, cut, 2500.0, 48).sd_blocks(depths)
    monkeypatch.setattr(mdde, "FAST_HELIX", False)
    want = MillingDDE(DYN3, cut, 2500.0, 48).sd_blocks(depths)
    for g, w in zip(got, want):
        assert g.shape == w.shape
        assert np.allclose(g, w, rtol=0.0, atol=1e-13 * max(np.abs(w).max(), 1.0))
