"""Lobes on a many-mode tool-point model (issues 12 and 17): the resolution rule of
:mod:`stability._resolution` (first level from the cut's lead mode, the ladder resolving the
chatter mode of each crossing) against converged depths, and cheaper than the old rule.

The models are the report example's tool-point model (``chatterkit report`` without a spec:
``speed_frf(n_modal="auto")`` of the built-in spindle, 12 complex modes = 24 states, highest
mode 3.68 kHz), at standstill (the report's static lobes) and at 15,000 rpm (gyroscopic
cross terms), rounded to 6 digits: the models of this test are these rounded numbers.

Reference depths ("converged"): this engine on the same models with the old resolution rule
(``LEAD_MODE_STEPS = False``: ladder from 8 steps per period of the highest mode) and
``rtol_depth = 1e-3`` (Richardson-certified to 0.1 %, estimates printed beside each value),
computed by ``benchmarks/study_many_mode_convergence.py`` on 2026-12-18.
"""

import importlib

import numpy as np
import pytest

import stability
import tooling
from stability import _resolution as res
from stability.lobes import physics_steps
from spindle_dyn.frf.complex_modes import ComplexModalModel

lobes_module = importlib.import_module("stability.lobes")

STANDSTILL = (
    (1084.3, 0.03, ((complex(0.0, -3.53704e-05), complex(3.53704e-05, 0.0)), (complex(-3.53704e-05, 0.0), complex(0.0, -3.53704e-05)))),
    (1084.3, 0.03, ((complex(0.0, -3.53704e-05), complex(-3.53704e-05, 0.0)), (complex(3.53704e-05, 0.0), complex(0.0, -3.53704e-05)))),
    (1267.5, 0.015, ((complex(0.0, -3.47339e-06), complex(3.47339e-06, 0.0)), (complex(-3.47339e-06, 0.0), complex(0.0, -3.47339e-06)))),
    (1267.5, 0.015, ((complex(0.0, -3.47339e-06), complex(-3.47339e-06, 0.0)), (complex(3.47339e-06, 0.0), complex(0.0, -3.47339e-06)))),
    (1892.36, 0.03, ((complex(0.0, -3.59709e-05), complex(-3.59709e-05, 0.0)), (complex(3.59709e-05, 0.0), complex(0.0, -3.59709e-05)))),
    (1892.36, 0.03, ((complex(0.0, -3.59709e-05), complex(3.59709e-05, 0.0)), (complex(-3.59709e-05, 0.0), complex(0.0, -3.59709e-05)))),
    (2692.09, 0.03, ((complex(0.0, -4.15681e-05), complex(-4.15681e-05, 0.0)), (complex(4.15681e-05, 0.0), complex(0.0, -4.15681e-05)))),
    (2692.09, 0.03, ((complex(0.0, -4.15681e-05), complex(4.15681e-05, 0.0)), (complex(-4.15681e-05, 0.0), complex(0.0, -4.15681e-05)))),
    (3401.31, 0.03, ((complex(0.0, -3.3448e-05), complex(-3.3448e-05, 0.0)), (complex(3.3448e-05, 0.0), complex(0.0, -3.3448e-05)))),
    (3401.31, 0.03, ((complex(0.0, -3.3448e-05), complex(3.3448e-05, 0.0)), (complex(-3.3448e-05, 0.0), complex(0.0, -3.3448e-05)))),
    (3681.85, 0.03, ((complex(0.0, -2.43966e-05), complex(-2.43966e-05, 0.0)), (complex(2.43966e-05, 0.0), complex(0.0, -2.43966e-05)))),
    (3681.85, 0.03, ((complex(0.0, -2.43966e-05), complex(2.43966e-05, 0.0)), (complex(-2.43966e-05, 0.0), complex(0.0, -2.43966e-05)))),
)

AT_15000 = (
    (930.926, 0.0299981, ((complex(-1.13289e-08, -4.06616e-05), complex(4.06616e-05, -1.13289e-08)), (complex(-4.06616e-05, 1.13289e-08), complex(-1.13289e-08, -4.06616e-05)))),
    (913.183, 0.0299981, ((complex(1.1055e-08, -4.07906e-05), complex(-4.07906e-05, -1.1055e-08)), (complex(4.07906e-05, 1.1055e-08), complex(1.1055e-08, -4.07906e-05)))),
    (1159.14, 0.0150014, ((complex(1.36696e-09, -3.14732e-07), complex(3.14732e-07, 1.36696e-09)), (complex(-3.14732e-07, -1.36696e-09), complex(1.36696e-09, -3.14732e-07)))),
    (1156.1, 0.0150018, ((complex(-1.62453e-09, -3.85402e-07), complex(-3.85402e-07, 1.62453e-09)), (complex(3.85402e-07, -1.62453e-09), complex(-1.62453e-09, -3.85402e-07)))),
    (1781.03, 0.0299888, ((complex(4.97403e-09, -2.46704e-05), complex(-2.46704e-05, -4.97403e-09)), (complex(2.46704e-05, 4.97403e-09), complex(4.97403e-09, -2.46704e-05)))),
    (1825.81, 0.0299924, ((complex(-5.19418e-09, -2.53789e-05), complex(2.53789e-05, -5.19418e-09)), (complex(-2.53789e-05, 5.19418e-09), complex(-5.19418e-09, -2.53789e-05)))),
    (2578.36, 0.0299826, ((complex(3.54541e-09, -4.81546e-05), complex(-4.81546e-05, -3.54541e-09)), (complex(4.81546e-05, 3.54541e-09), complex(3.54541e-09, -4.81546e-05)))),
    (2691.17, 0.0299822, ((complex(-4.87109e-09, -5.12778e-05), complex(5.12778e-05, -4.87109e-09)), (complex(-5.12778e-05, 4.87109e-09), complex(-4.87109e-09, -5.12778e-05)))),
    (3345.35, 0.0299926, ((complex(4.96761e-09, -3.9137e-05), complex(-3.9137e-05, -4.96761e-09)), (complex(3.9137e-05, 4.96761e-09), complex(4.96761e-09, -3.9137e-05)))),
    (3417.59, 0.0299909, ((complex(6.51087e-09, -2.41505e-05), complex(2.41505e-05, 6.51087e-09)), (complex(-2.41505e-05, -6.51087e-09), complex(6.51087e-09, -2.41505e-05)))),
    (3567.28, 0.0299993, ((complex(-1.36488e-09, -2.16203e-05), complex(-2.16203e-05, 1.36488e-09)), (complex(2.16203e-05, -1.36488e-09), complex(-1.36488e-09, -2.16203e-05)))),
    (3586.07, 0.0299978, ((complex(-4.32479e-09, -2.93692e-05), complex(2.93692e-05, -4.32479e-09)), (complex(-2.93692e-05, 4.32479e-09), complex(-4.32479e-09, -2.93692e-05)))),
)


def _model(rows):
    f = [r[0] for r in rows]
    z = [r[1] for r in rows]
    resid = np.array([r[2] for r in rows], dtype=complex)
    return ComplexModalModel.from_poles(f, z, resid)


def _cut(a_e):
    # the example spec's cuts: 20 mm 4-flute end mill, Al 7075-T6 coefficients, down milling
    coef = tooling.CuttingCoefficients(ktc=767010000.0, krc=168800000.0, kac=222000000.0)
    return stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=4), coefficients=coef,
                         radial_depth=a_e, direction="down")


# (model, a_e (m), depth_max (m) or None, rpm, converged depth (m), its Richardson estimate (m))
# from refs_test.py (see the module docstring): old rule, rtol_depth = 1e-3
CONVERGED = {
    "standstill a_e 5 mm": (STANDSTILL, 0.005, 0.02, [3000.0, 6130.0, 10304.0],
                            [0.0139409, 0.0108894, 0.015226], [8.78e-06, 7.43e-06, 2.26e-06]),
    "15,000 rpm a_e 5 mm": (AT_15000, 0.005, 0.02, [11347.0, 14478.0, 15000.0],
                            [0.0198779, 0.0132211, 0.0118895], [1.51e-05, 5.95e-06, 4.76e-06]),
    "15,000 rpm a_e 2 mm": (AT_15000, 0.002, None, [6000.0, 15000.0],
                            [0.0249507, 0.0191438], [9.61e-06, 7.44e-06]),
}


@pytest.mark.parametrize("case", sorted(CONVERGED))
def test_many_mode_depths_are_within_tolerance_and_their_error_estimate_is_honest(case):
    rows, a_e, depth_max, rpm, ref, ref_err = CONVERGED[case]
    model, cut = _model(rows), _cut(a_e)
    lob = stability.lobes(model, cut, rpm, method="sd", depth_max=depth_max, rtol_depth=0.01)
    d, err = np.asarray(lob.axial_depth), np.asarray(lob.depth_error)
    ref, ref_err = np.array(ref), np.array(ref_err)
    # within the stated tolerance of the converged depth (measured: within 0.04 %)
    np.testing.assert_allclose(d, ref, rtol=0.01)
    # the estimate is honest: the actual error is below the estimated one (plus the reference's
    # own uncertainty); measured estimates 0.02-0.7 %, actual errors 0.00-0.07 %
    assert np.all(np.abs(d - ref) <= err + ref_err)
    assert np.all(err <= 0.01 * d)
    # the accepted pair's coarse level (steps / 2) resolves the chatter mode with 8 steps a period
    for i, r in enumerate(rpm):
        f_mode = res.nearest_mode(model, float(lob.chatter_freq_hz[i]))
        need = res.cycle_steps(f_mode, cut, r, lobes_module.STEPS_PER_CYCLE)
        assert lob.steps[i] / 2 >= need - 1e-9, (r, lob.steps[i], need)


def test_the_first_level_follows_the_lead_mode_not_the_highest(monkeypatch):
    model, cut = _model(STANDSTILL), _cut(0.005)
    # the zero-order floor of the 5 mm cut sits at the 1,084 Hz pair (the report's lobes chatter
    # there: 1,081-1,105 Hz in the cases above)
    assert res.lead_frequency(model, cut) == pytest.approx(1084.3)
    # 3,000 rpm, 4 flutes: tooth period 5 ms; 8 steps a period of 1,084.3 Hz = 43.4 steps (2 a
    # period of the 3,681.8 Hz top mode: 36.8), against 8 a period of the top mode: 147.3
    assert physics_steps(model, cut, 3000.0) == 44
    monkeypatch.setattr(lobes_module, "LEAD_MODE_STEPS", False)
    assert physics_steps(model, cut, 3000.0) == 148


def test_one_mode_keeps_the_old_rule():
    # Insperger & Stepan (2004) 1-DOF benchmark: 8 steps per period of the only mode at 5,000 rpm
    cut = stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=2),
                        coefficients=tooling.CuttingCoefficients(ktc=6e8, krc=2e8),
                        radial_immersion=0.1, direction="down")
    dyn = stability.ModalModel.uncoupled(x=[(922.0, 0.011, 1.34005e6)], y=[])
    assert res.lead_frequency(dyn, cut) == pytest.approx(922.0)
    assert physics_steps(dyn, cut, 5000.0) == int(np.ceil(8.0 * 0.006 * 922.0))


def test_nearest_mode_and_cycle_steps():
    model = _model(AT_15000)
    assert res.nearest_mode(model, 2700.0) == pytest.approx(2691.17, abs=0.01)
    assert res.nearest_mode(model, np.nan) == pytest.approx(model.freq_hz.max())
    # 2 flutes at 6,000 rpm: tooth period 5 ms, 1 kHz: 5 periods, 8 steps each
    cut = stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=2),
                        coefficients=tooling.CuttingCoefficients(ktc=6e8, krc=2e8), radial_immersion=0.5)
    assert res.cycle_steps(1000.0, cut, 6000.0, 8.0) == pytest.approx(40.0)
