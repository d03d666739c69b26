"""Best-first (lazy) checking of the shortlist in stability.recommend (issue 17).

``recommend`` checks its shortlisted candidates by an independent critical depth (and the SLE
limit) before ranking them. A check only ever ranks a row lower, so checking the best unchecked
row until the best checked one outranks every unchecked row gives the same ranking with fewer
critical depths. Here the lazy path (``LAZY_VERIFICATION = True``, the default) must return
exactly what the exhaustive one (every shortlisted row checked, then ranked) returns, from the
same state of the sd engine's memo (the lazy checks are a prefix of the exhaustive ones): the same
rows in the same order with the same depths, check depths, margins, reasons and time-domain
results, and the same rejected rows -- on the cases of tests/test_recommend.py (the Insperger &
Stepan 2004 single-degree-of-freedom benchmark, constant and softening with speed), a feed
direction contour, an SLE limit, and the example spindle's 24-state tool-point model.
"""

import importlib
import math

import numpy as np
import pytest

import stability
import tooling
from spindle_dyn.frf.complex_modes import ComplexModalModel
from stability.recommend import MachineLimits

rec_module = importlib.import_module("stability.recommend")
dde_module = importlib.import_module("stability.milling_dde")

# Insperger & Stepan (2004) benchmark, as in tests/test_recommend.py
MODE = (922.0, 0.011, 1.34005e6)


def _cut(ri=0.1, flutes=2):
    return stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=flutes),
                         coefficients=tooling.CuttingCoefficients(ktc=6e8, krc=2e8),
                         radial_immersion=ri, direction="down")


@pytest.fixture(scope="module")
def benchmark():
    dyn = stability.ModalModel.uncoupled(x=[MODE])
    cut = _cut()
    lob = stability.lobes(dyn, cut, rpm=np.linspace(6000.0, 18000.0, 121), method="sd", depth_max=0.02)
    return dyn, cut, lob


def _same(a, b):
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


def _assert_equal_rows(lazy, full):
    assert len(lazy) == len(full)
    for r1, r2 in zip(lazy, full):
        assert set(r1) == set(r2)
        for k in r1:
            assert _same(r1[k], r2[k]), (k, r1[k], r2[k])


def _both(monkeypatch, *args, **kwargs):
    """recommend lazily and exhaustively; the number of critical depths each computed."""
    calls = []
    real = rec_module.critical_depth

    def counted(*a, **k):
        calls.append(k.get("rpm"))
        return real(*a, **k)

    monkeypatch.setattr(rec_module, "critical_depth", counted)
    out = {}
    for lazy in (False, True):
        monkeypatch.setattr(rec_module, "LAZY_VERIFICATION", lazy)
        calls.clear()
        # the same history for both: the sd engine memoizes its unit-depth force averages at the
        # first speed that needs them (other speeds' angle grids differ by rounding, 1e-16), so
        # a critical depth can differ in its last digits with what ran before it in the process
        dde_module._MEMO.clear()
        rec = stability.recommend(*args, **kwargs)
        out[lazy] = (rec, len(calls))
    (full, n_full), (lazy, n_lazy) = out[False], out[True]
    _assert_equal_rows(lazy.rows, full.rows)
    _assert_equal_rows(lazy.rejected, full.rejected)
    assert sorted(lazy.simulations) == sorted(full.simulations)
    for k in full.simulations:
        assert lazy.simulations[k].chatter == full.simulations[k].chatter
    assert n_lazy <= n_full
    assert (lazy.settings["critical_depths"] or 0) == n_lazy
    assert (full.settings["critical_depths"] or 0) == n_full
    return lazy, n_lazy, n_full


def test_lazy_equals_exhaustive_power_and_torque_limited_with_time_domain(benchmark, monkeypatch):
    dyn, cut, lob = benchmark
    lim = MachineLimits(max_rpm=18000, power_w=1.5e3, max_torque_nm=1.5, depth_safety_factor=1.25)
    rec, n_lazy, n_full = _both(monkeypatch, lob, lim, cut, dynamics=dyn, feed_per_tooth=1e-4,
                                n_best=4, revolutions=20)
    assert len(rec) >= 3 and all(r["time_domain"] == "stable" for r in rec.rows)
    assert n_full > 0


def test_lazy_equals_exhaustive_lobe_pockets_saves_checks(benchmark, monkeypatch):
    dyn, cut, lob = benchmark
    for n_best in (1, 3):
        rec, n_lazy, n_full = _both(monkeypatch, lob, MachineLimits(max_rpm=18000), cut, dynamics=dyn,
                                    n_best=n_best, simulate=False)
        assert len(rec) == n_best
        assert all(np.isfinite(r["check_axial_depth"]) for r in rec.rows)
        if n_best == 1:
            assert n_lazy < n_full          # the best row's check outranks the others' lobe keys


def test_lazy_equals_exhaustive_speed_dependent_several_widths(benchmark, monkeypatch):
    rpm_d = np.array([0.0, 10000.0, 20000.0])
    modal = tuple(stability.ModalModel.uncoupled(x=[(f, 0.011, 1.34005e6 * (f / 922.0) ** 2)])
                  for f in (922.0, 901.0, 880.0))
    freq = np.linspace(0.0, 3000.0, 1501)
    sfrf = stability.SpeedDependentFRF(rpm_d, freq, np.stack([m.receptance(freq) for m in modal]), modal)
    cuts = [_cut(0.05), _cut(0.1)]
    rpm = np.linspace(8000.0, 18000.0, 51)
    lobes = [stability.lobes(sfrf, c, rpm=rpm, method="sd", depth_max=0.02) for c in cuts]
    rec, _, _ = _both(monkeypatch, lobes, MachineLimits(max_rpm=18000), cuts, dynamics=sfrf, n_best=3,
                      revolutions=20)
    assert len(rec) == 3


def test_lazy_equals_exhaustive_feed_contour(monkeypatch):
    dyn2 = stability.ModalModel.uncoupled(x=[MODE], y=[(1010.0, 0.015, 1.6e6)])
    cut = _cut()
    lob = stability.lobes(dyn2, cut, rpm=np.linspace(10000.0, 16000.0, 25), method="sd", depth_max=0.02)
    rec, _, _ = _both(monkeypatch, lob, MachineLimits(max_rpm=18000), cut, dynamics=dyn2, n_best=1,
                      simulate=False, feed_angles_deg=[0.0, 90.0])
    assert "worst_feed_angle_deg" in rec.rows[0]


def test_lazy_equals_exhaustive_with_a_deflection_limit(benchmark, monkeypatch):
    dyn, cut, lob = benchmark
    base = stability.recommend(lob, MachineLimits(max_rpm=18000), cut, dynamics=dyn, n_best=3,
                               simulate=False, verify_method=None)
    # a deflection limit that binds on the best row (the SLE / deflection check then lowers its
    # depth); the SLE of this one-direction model is nil in y
    top = base.rows[0]
    defl = stability.sle_map(dyn, cut, rpm=top["rpm"], axial_depth=top["axial_depth"],
                             feed_per_tooth=top["feed_per_tooth"]).deflection[0, 0]
    lim = MachineLimits(max_rpm=18000, max_deflection_m=0.05 * float(defl))
    for verify in ("sd", None):
        rec, _, _ = _both(monkeypatch, lob, lim, cut, dynamics=dyn, n_best=2, simulate=False,
                          verify_method=verify)
        assert rec.settings["sle_checked"]
        # (with the sd check, that check lowers the top row further: 'lobe pocket')
        assert any(r["reason"] == "deflection-limited" for r in rec.rows) or verify is not None
        assert all(r["deflection"] <= lim.max_deflection_m * (1 + 1e-9) for r in rec.rows)


# The example spindle's tool-point model at standstill (12 modes, 24 states), rounded to 6 digits:
# the numbers of tests/test_many_mode_lobes.py (STANDSTILL, from
# chatterkit.app.pipeline on the built-in example spec, tool_point_models at 0 rpm).
# (natural frequency Hz, damping ratio, residue magnitude, sign of the cross residue)
_MODES = ((1084.3, 0.03, 3.53704e-05, 1), (1084.3, 0.03, 3.53704e-05, -1),
          (1267.5, 0.015, 3.47339e-06, 1), (1267.5, 0.015, 3.47339e-06, -1),
          (1892.36, 0.03, 3.59709e-05, -1), (1892.36, 0.03, 3.59709e-05, 1),
          (2692.09, 0.03, 4.15681e-05, -1), (2692.09, 0.03, 4.15681e-05, 1),
          (3401.31, 0.03, 3.3448e-05, -1), (3401.31, 0.03, 3.3448e-05, 1),
          (3681.85, 0.03, 2.43966e-05, -1), (3681.85, 0.03, 2.43966e-05, 1))


def _residue(r, s):
    return ((complex(0.0, -r), complex(s * r, 0.0)), (complex(-s * r, 0.0), complex(0.0, -r)))


def test_lazy_equals_exhaustive_on_the_example_spindle(monkeypatch):
    model = ComplexModalModel.from_poles([m[0] for m in _MODES], [m[1] for m in _MODES],
                                         np.array([_residue(m[2], m[3]) for m in _MODES], dtype=complex))
    # the example spec's cut: 20 mm 4-flute end mill, Al 7075-T6, a_e 5 mm, down milling
    coef = tooling.CuttingCoefficients(ktc=767010000.0, krc=168800000.0, kac=222000000.0)
    cut = stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=4), coefficients=coef,
                        radial_depth=0.005, direction="down")
    # zoa lobes on a reduced grid give the candidates cheaply; the checks are 'auto' (sd), as in
    # the report
    lob = stability.lobes(model, cut, rpm=np.linspace(8000.0, 15000.0, 71), method="zoa", depth_max=0.03)
    rec, n_lazy, n_full = _both(monkeypatch, lob, MachineLimits(max_rpm=15000, power_w=15e3), cut,
                                dynamics=model, n_best=1, speed_tolerance=0.0, simulate=False)
    assert len(rec) == 1
    assert n_lazy < n_full
