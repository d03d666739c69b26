"""The tool-point model behind the spindle-model lobes: complex modes with their cross terms,
chosen by accuracy (``speed_frf(n_modal="auto")``, :mod:`spindle_dyn.spindle.tool_point`).

Reference numbers: the second method is the project's full reduced receptance of the same
linearised spindle (``LinearSpindle.receptance_matrix``, a modal superposition over every
state of the reduced model, itself checked against a direct solve in tests/test_spindle*.py),
and the zero-order limit on it (``stability.zoa_lobes``, Altintas & Budak 1995). The numbers
quoted for the old 1-pair real model (zero-order limit 31.6 mm against 12.3 mm on the full
receptance at 15,000 rpm, a_e = 5 mm, the report's example spindle) are the ones of the
tool-point model check of the previous session (tests/test_model_check.py).
"""

from __future__ import annotations

import tomllib
import warnings

import numpy as np
import pytest

import stability
import tooling
from chatterkit.app.pipeline import build_spindle
from chatterkit.app.spec import EXAMPLE_SPEC, load_spec, parse_spec
from chatterkit.errors import ChatterkitWarning, InputError
from spindle_dyn.frf.complex_modes import ComplexModalModel
from spindle_dyn.frf.speed_dependent import SpeedDependentFRF
from spindle_dyn.frf.types import FRFMatrix
from spindle_dyn.spindle import tool_point as tp
from spindle_dyn.spindle.sweeps import speed_point_modes
from stability.simulate import reciprocal_part
from stability.zoa import zoa_lobes

SPEEDS = [0.0, 7500.0, 15000.0]


@pytest.fixture(scope="module")
def example():
    """The report's example spindle and cut (a_e = 5 mm), the FRFs and exact modes at SPEEDS."""
    spec = load_spec(None)
    sp = build_spindle(spec)
    f = spec.freq_grid()
    cut = next(c for c in spec.cuts() if abs(c.radial_depth - 0.005) < 1e-12)
    frf, modes = speed_point_modes(sp, SPEEDS, f, preload=spec["spindle"]["preload"])
    models, acc = tp.tool_point_models(modes, f, frf.values)
    return {"spec": spec, "spindle": sp, "f": f, "cut": cut, "frf": frf, "modes": modes,
            "models": models, "acc": acc}


def test_every_mode_together_is_the_full_receptance(example):
    # the residues are exact: all modes of the reduced model reproduce its receptance
    f, frf = example["f"], example["frf"]
    for i, m in enumerate(example["modes"]):
        h = m.receptance(f)
        assert np.abs(h - frf.values[i]).max() <= 1e-9 * np.abs(frf.values[i]).max()


def test_kept_modes_match_the_full_receptance_within_the_stated_tolerance(example):
    f, frf, acc = example["f"], example["frf"], example["acc"]
    assert acc.met.all()
    # a compact model: the in-band modes that matter, far fewer than the reduced model's
    assert 4 <= acc.n_modes <= 16 and acc.freq_hz.max() <= f[-1]
    for i, rpm in enumerate(SPEEDS):
        h = example["models"][i].receptance(f)
        hf = frf.values[i]
        eo, er, ep = tp.receptance_error(h, hf)
        assert eo <= tp.RTOL_REAL and ep <= tp.RTOL_PEAK
        # independently: the Frobenius error at every frequency within 10 % of the band's peak
        err = np.sqrt((np.abs(h - hf) ** 2).sum(axis=(1, 2)))
        assert err.max() <= 0.10 * np.sqrt((np.abs(hf) ** 2).sum(axis=(1, 2))).max()
        # the most negative real part of the direct terms: never less negative (optimistic),
        # and the modes left out above the band make it at most 10 % more negative
        for a in (0, 1):
            lo_m, lo_f = h[:, a, a].real.min(), hf[:, a, a].real.min()
            assert 1.10 * lo_f <= lo_m <= lo_f - 0.02 * lo_f


def test_cross_terms_at_speed_and_none_at_standstill(example):
    f, frf, models = example["f"], example["frf"], example["models"]
    for i, rpm in enumerate(SPEEDS):
        h = models[i].receptance(f)
        ratio = np.abs(h[:, 0, 1]).max() / np.abs(h[:, 0, 0]).max()
        ratio_full = np.abs(frf.values[i][:, 0, 1]).max() / np.abs(frf.values[i][:, 0, 0]).max()
        if rpm == 0.0:
            # axisymmetric at standstill: no cross terms, x and y alike (reciprocity)
            assert ratio < 1e-9 and ratio_full < 1e-9
            assert np.abs(h[:, 0, 0] - h[:, 1, 1]).max() <= 1e-9 * np.abs(h).max()
        else:
            # the gyroscopic coupling: |H_xy| is 13 % (7,500 rpm) and 31 % (15,000 rpm) of
            # |H_xx| on the full receptance; the model carries it within 3 %
            assert ratio_full > (0.1 if rpm < 1e4 else 0.3)
            assert ratio == pytest.approx(ratio_full, rel=0.03)
            # skew (gyroscopic), not reciprocal: H_xy = -H_yx
            assert np.abs(h[:, 0, 1] + h[:, 1, 0]).max() <= 0.05 * np.abs(h[:, 0, 1]).max()
    assert all(isinstance(m, ComplexModalModel) for m in models)


def test_zero_order_limits_of_the_model_and_the_full_receptance(example):
    f, frf, models, cut = example["f"], example["frf"], example["models"], example["cut"]
    full = SpeedDependentFRF(frf.rpm, f, frf.values)
    model = SpeedDependentFRF(frf.rpm, f, np.stack([m.receptance(f) for m in models]))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ChatterkitWarning)
        a_full = zoa_lobes(full, cut, [7500.0, 15000.0]).axial_depth
        a_model = zoa_lobes(model, cut, [7500.0, 15000.0]).axial_depth
        # the report's case (15,000 rpm, a_e 5 mm): 12.3 mm on the full receptance, the old
        # 1-pair model gave 31.6 mm (2.6 x optimistic); the new model within 2 %
        assert a_full[1] == pytest.approx(12.3e-3, abs=0.05e-3)
        assert a_model[1] == pytest.approx(a_full[1], rel=0.02)
        assert a_model[0] == pytest.approx(a_full[0], rel=0.05)
        # the whole lobe diagram of each speed's dynamics, 3,000-15,000 rpm: within 2.5 %
        # optimistic and 8 % conservative wherever the limit is below 20 mm
        rpm = np.linspace(3000.0, 15000.0, 61)
        for i in range(len(SPEEDS)):
            zf = zoa_lobes(FRFMatrix.from_array(f, frf.values[i]), cut, rpm).axial_depth
            zm = zoa_lobes(FRFMatrix.from_array(f, models[i].receptance(f)), cut, rpm).axial_depth
            ok = np.isfinite(zf) & (zf < 0.02)
            assert ok.sum() > 20
            r = zm[ok] / zf[ok]
            assert r.max() <= 1.025 and r.min() >= 0.92


def test_sd_on_the_model_against_zoa_on_the_full_receptance(example):
    # at 15,000 rpm (lobe number 0, the chatter frequency above the dominant pair) the
    # zero-order and the semi-discretization limits of the same dynamics agree closely (the
    # zero-order method drops the time variation of the directional factors, which matters
    # little at 25 % immersion on the first lobe); measured: sd 11.9 mm, ZOA 12.3 mm
    f, frf, models, cut = example["f"], example["frf"], example["models"], example["cut"]
    dyn = SpeedDependentFRF(frf.rpm, f, frf.values, models)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ChatterkitWarning)
        a_sd = float(stability.lobes(dyn, cut, [15000.0], method="sd", depth_max=0.05).axial_depth[0])
        a_zoa = float(zoa_lobes(SpeedDependentFRF(frf.rpm, f, frf.values), cut, [15000.0]).axial_depth[0])
    assert a_sd == pytest.approx(a_zoa, rel=0.06)
    # the recommendation's time-domain check on the same dynamics (simulate on the complex modes,
    # cross terms included) brackets the sd limit within +-15 %: 0.85 x stable, 1.15 x chatter;
    # the reciprocal part (R + R^T)/2 it ran on before called 1.15 x stable (optimistic)
    m = models[2]
    below = stability.simulate(m, cut, 15000.0, 0.85 * a_sd, 1e-4, revolutions=40)
    above = stability.simulate(m, cut, 15000.0, 1.15 * a_sd, 1e-4, revolutions=40)
    old = stability.simulate(reciprocal_part(m), cut, 15000.0, 1.15 * a_sd, 1e-4, revolutions=40)
    assert not below.chatter and above.chatter and not old.chatter


def test_modes_are_tracked_and_interpolate_smoothly(example):
    models = example["models"]
    assert len({m.n_modes for m in models}) == 1
    # the same mode at each speed: frequencies move by less than 20 % from 0 to 15,000 rpm
    # (the first pair softens most, 1084 Hz -> 913 / 931 Hz, backward / forward whirl, with the
    # bearings' centrifugal softening), and the two whirl modes of a standstill pair stay a pair
    f0, f1 = models[0].freq_hz, models[-1].freq_hz
    assert np.all(np.abs(f1 / f0 - 1.0) < 0.2)
    assert f0[0] == pytest.approx(f0[1], rel=1e-7) and f1[0] != pytest.approx(f1[1], rel=1e-3)
    dyn = SpeedDependentFRF(example["frf"].rpm, example["f"], example["frf"].values, models)
    mid = dyn.modal_at(11250.0)
    assert isinstance(mid, ComplexModalModel)
    np.testing.assert_allclose(mid.residues, 0.5 * (models[1].residues + models[2].residues), rtol=1e-12)
    # interpolated between 7,500 and 15,000 rpm, the receptance lies between the two speeds'
    peak = [np.abs(m.receptance(example["f"])[:, 0, 0]).max() for m in (models[1], mid, models[2])]
    assert min(peak[0], peak[2]) * 0.95 <= peak[1] <= max(peak[0], peak[2]) * 1.05


def test_speed_frf_auto_and_the_int_form_unchanged(example):
    sp, f = example["spindle"], example["f"]
    auto = sp.speed_frf(rpm=[15000.0], freq_hz=f, preload=900.0, n_modal="auto")
    assert isinstance(auto.modal[0], ComplexModalModel)
    # the same speed solved alone (not warm-started along the sweep): equal to the statics'
    # tolerance
    v = example["frf"].values[2:]
    assert np.abs(auto.values - v).max() <= 1e-4 * np.abs(v).max()
    old = sp.speed_frf(rpm=[15000.0], freq_hz=f, preload=900.0, n_modal=1)
    assert not isinstance(old.modal[0], ComplexModalModel) and old.modal[0].n_modes == 4
    with pytest.raises(InputError, match="n_modal"):
        sp.speed_frf(rpm=[0.0], freq_hz=f, preload=900.0, n_modal="many")


def test_spec_n_mode_pairs_defaults_to_auto():
    assert load_spec(None)["analysis"]["n_mode_pairs"] == "auto"
    base = tomllib.loads(EXAMPLE_SPEC)
    del base["analysis"]["n_mode_pairs"]
    assert parse_spec(base)["analysis"]["n_mode_pairs"] == "auto"
    base["analysis"]["n_mode_pairs"] = 2
    assert parse_spec(base)["analysis"]["n_mode_pairs"] == 2


def test_reciprocal_part_and_the_exact_time_domain(example):
    m = example["models"][2]
    rp = reciprocal_part(m)
    f = example["f"]
    h, hr = m.receptance(f), rp.receptance(f)
    # the direct terms are exact, the cross terms are the symmetric part
    np.testing.assert_allclose(hr[:, 0, 0], h[:, 0, 0], rtol=1e-10, atol=1e-12 * np.abs(h).max())
    np.testing.assert_allclose(hr[:, 0, 1], 0.5 * (h[:, 0, 1] + h[:, 1, 0]), atol=1e-10 * np.abs(h).max())
    rp.scalar_modes()                          # real directions
    # simulate carries the full residues (first-order blocks, tests/test_simulate_complex.py),
    # with no approximation warning
    cut = stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=2),
                        coefficients=tooling.CuttingCoefficients(ktc=6e8, krc=2e8),
                        radial_immersion=0.25, direction="down")
    with warnings.catch_warnings():
        warnings.simplefilter("error", ChatterkitWarning)
        res = stability.simulate(m, cut, 15000.0, 5e-3, 1e-4, revolutions=8)
    assert np.isfinite(res.displacement).all()


def test_parallel_chunks_choose_the_modes_once_over_the_whole_path(example):
    # chatterkit report --jobs N: each chunk returns its FRFs and exact modes; the modes are
    # chosen once over all speeds, so the result equals the serial one exactly
    from chatterkit.app.pipeline import _speed_dynamics

    frf, modes = example["frf"], example["modes"]
    parts = [(SpeedDependentFRF(frf.rpm[k], frf.freq_hz, frf.values[k], point=frf.point), list(modes[k]))
             for k in (slice(2, 3), slice(0, 2))]          # out of order, as futures may finish
    merged = _speed_dynamics(parts)
    serial = _speed_dynamics([(SpeedDependentFRF(frf.rpm, frf.freq_hz, frf.values, point=frf.point), modes)])
    assert merged.rpm.tolist() == SPEEDS
    for a, b, c in zip(merged.modal, serial.modal, example["models"]):
        np.testing.assert_array_equal(a.residues, b.residues)
        np.testing.assert_array_equal(a.residues, c.residues)


def test_a_mode_silent_at_one_speed_keeps_a_finite_equivalent_stiffness():
    # a kept mode (another speed needs it) with zero direct residues at this speed: the model
    # keeps it with direct residues of RESIDUE_FLOOR of the largest, so ModalModel's stiffness
    # range holds (it was 6.6e35 N/m on the hybrid spindle file) and the receptance moves by at
    # most that fraction of the peak
    f = np.linspace(100.0, 3000.0, 600)
    poles = np.array([-0.02 * 2 * np.pi * 800 + 2j * np.pi * 800, -0.03 * 2 * np.pi * 1500 + 2j * np.pi * 1500])
    res = np.zeros((2, 2, 2), dtype=complex)
    res[0] = -1j * np.array([[1.0, 0.2], [0.2, 0.8]]) * 1e-4
    modes = [tp.PointModes(0.0, poles, res.copy()), tp.PointModes(1000.0, poles, res.copy())]
    full = np.stack([m.receptance(f) for m in modes])
    models, _ = tp.tool_point_models(modes, f, full, rtol_peak=1e-6, rtol_real=1e-6)
    for m, h in zip(models, full):
        assert np.all(np.isfinite(m.stiffness)) and m.stiffness.max() <= 1e22
        assert np.abs(m.receptance(f) - h).max() <= 2 * tp.RESIDUE_FLOOR * np.abs(h).max()


def test_suspension_modes_of_a_soft_supported_spindle_are_not_tool_point_modes():
    # the seed spindle file (free-free on soft supports) with hybrid bearings at 600 N, the spindle
    # of test_spindle_cli's report test: at 15,000 rpm its suspension modes diverge (a fixed-frame
    # artefact, see LinearSpindle.modes); they are left out, so every kept pole is an underdamped
    # elastic mode above the suspension band (a pole with damping ratio -0.99999 stopped the report)
    from spindle_dyn.spindle.spindle_file import parse_spindle, seed_file_path

    text = seed_file_path().read_text().replace('type = "XCS71914E"', 'type = "HCB71914E"')
    sp = parse_spindle(text.replace("force = 900.0 ", "force = 600.0 "))
    lin = sp.operating_point(rpm=15000.0, preload=600.0).linear()
    pm = tp.point_modes(lin, point="nose")
    zeta = -pm.poles.real / np.abs(pm.poles)
    assert pm.poles.size >= 4 and np.all((zeta >= 0.0) & (zeta < 1.0))
    assert lin.suspension.any()
    cut = 1.5 * np.sqrt(np.max(np.abs(lin.omega2[lin.suspension]))) / (2 * np.pi)
    assert np.abs(pm.poles).min() / (2 * np.pi) > cut > 100.0
