"""RCSA of the example spindle (issue 4's seed_spindle) against its full FE model with the tool.

Issue 8 acceptance: the tool-tip FRF of the example spindle from the full FE model with the tool
versus RCSA of the FE spindle-nose receptances with the same tool: peak frequencies within 1 %.

The spindle-nose receptances are computed from the same spindle with only the holder's taper
shank fitted (a 1 mm stub outside the nose), because the full model fuses the taper shank into
the spindle nose: that is the "spindle + holder taper" base of Schmitz & Smith (2009, ch. 7).
The spindle model's x axis points from the nose into the spindle, RCSA's from the spindle into
the tool: the cross receptances L and N change sign.
"""

import warnings

import numpy as np
import pytest
from scipy.signal import find_peaks

import spindle_dyn as sd

F = np.linspace(100.0, 5000.0, 1226)


def _peaks(h):
    i = find_peaks(np.abs(h), prominence=0.05 * np.abs(h).max())[0]
    # parabolic refinement of log|H| around each grid maximum
    y = np.log(np.abs(h))
    d = F[1] - F[0]
    out = []
    for k in i:
        a, b, c = y[k - 1], y[k], y[k + 1]
        out.append(F[k] + 0.5 * d * (a - c) / (a - 2 * b + c))
    return np.array(out)


@pytest.mark.parametrize("rpm, tolerance", [(0.0, 0.01), (12000.0, 0.03)])
def test_seed_spindle_tool_tip_rcsa_vs_full_fe(rpm, tolerance):
    full = sd.examples.seed_spindle(tool=True).with_damping(0.02)
    assembly = sd.examples.seed_tool()
    h_full = full.operating_point(rpm=rpm).frf(F, "tool_tip", direction="y")
    nose = sd.spindle_base_receptances(full, F, rpm, direction="y")
    h_rcsa = sd.tool_tip_frf(assembly, nose).values
    pf, pr = _peaks(h_full), _peaks(h_rcsa)
    assert pf.size >= 5
    rel = np.array([np.min(np.abs(pr - p)) / p for p in pf])
    # at standstill: the 1 % of issue 8 (measured max 0.6 %). At 12,000 rpm RCSA keeps the
    # spindle's speed effects (bearings, gyroscopics of the shaft) through the nose
    # receptances but neglects the gyroscopic terms of holder and tool and the y-z coupling
    # at the nose; measured max 2.5 %, pinned at 3 %.
    assert rel.max() < tolerance, (pf, pr)


def test_base_receptances_planes_agree_at_standstill():
    sp = sd.examples.seed_spindle(tool=True)
    f = np.linspace(200.0, 4000.0, 60)
    y = sd.spindle_base_receptances(sp, f, 0.0, direction="y")
    z = sd.spindle_base_receptances(sp, f, 0.0, direction="z")
    for name in ("h", "l", "n", "p"):
        assert np.allclose(getattr(y, name), getattr(z, name), rtol=1e-6, atol=0), name


def test_cross_receptance_sign_matters():
    # with the spindle's own sign for L and N (x into the spindle) the RCSA peaks move by
    # several per cent: the 1 % agreement above checks the axis convention
    full = sd.examples.seed_spindle(tool=True).with_damping(0.02)
    nose = sd.spindle_base_receptances(full, F, 0.0)
    wrong = sd.ReceptanceSet(F, nose.h, -nose.l, -nose.n, nose.p)
    pf = _peaks(full.operating_point(rpm=0.0).frf(F, "tool_tip", direction="y"))
    pr = _peaks(sd.tool_tip_frf(sd.examples.seed_tool(), wrong).values)
    rel = np.array([np.min(np.abs(pr - p)) / p for p in pf]) if pr.size else np.array([1.0])
    assert rel.max() > 0.03


def test_two_plane_rcsa_with_spinning_tool_vs_full_fe_at_speed():
    # both bending planes, the spindle's 4 x 4 nose set (gyroscopic cross terms) and spinning
    # holder/tool beams: the 12,000 rpm peaks now agree to the standstill accuracy (measured
    # max 0.61 %, against 2.5 % for the per-plane coupling above)
    full = sd.examples.seed_spindle(tool=True).with_damping(0.02)
    sdf = sd.tool_tip_frf(full.tool, sd.spindle_base_receptances(full, F, [0.0, 12000.0], direction="both"))
    assert sdf.values.shape == (2, F.size, 2, 2)
    for i, rpm in enumerate((0.0, 12000.0)):
        ref = full.operating_point(rpm=rpm).linear().receptance_matrix(F, "tool_tip")
        for a in (0, 1):
            pf, pr = _peaks(ref[:, a, a]), _peaks(sdf.values[i, :, a, a])
            rel = np.array([np.min(np.abs(pr - p)) / p for p in pf])
            assert rel.max() < 0.01, (rpm, a, pf, pr)
    # standstill: axisymmetric, no cross receptance; at speed the gyroscopic terms couple y, z
    xx0 = np.abs(sdf.values[0, :, 0, 0]).max()
    assert np.abs(sdf.values[0, :, 0, 1]).max() < 1e-6 * xx0
    assert np.abs(sdf.values[1, :, 0, 1]).max() > 1e-3 * xx0


def test_two_plane_base_is_the_one_plane_base_in_both_planes():
    # the 4 x 4 base (operating_point.linear().receptance) and the one-plane base
    # (operating_point.frf) of the same spindle agree plane by plane (measured 1.1e-12)
    sp = sd.examples.seed_spindle(tool=True)
    f = np.linspace(200.0, 4000.0, 60)
    both = sd.spindle_base_receptances(sp, f, 0.0, direction="both")
    assert both.rpm.tolist() == [0.0] and both.matrix.shape == (1, f.size, 4, 4)
    assert (both.gyroscopic, both.centrifugal) == (sp.switches.shaft_gyroscopic,
                                                   sp.switches.shaft_centrifugal)
    for direction in ("y", "z"):
        one = sd.spindle_base_receptances(sp, f, 0.0, direction=direction)
        assert np.allclose(both.plane(direction).matrix, one.matrix, rtol=1e-9, atol=0), direction


def test_spindle_tool_tip_speed_frf_of_0_1_warns_and_equals_the_two_steps_bit_for_bit():
    full = sd.examples.seed_spindle(tool=True).with_damping(0.02)
    f = np.linspace(200.0, 4000.0, 40)
    rpm = [0.0, 12000.0]
    opts = dict(spindle_joint=sd.Joint(1e9, 1e7), tool_joint=sd.Joint(3e7, 1e4, 5.0, 0.02),
                loss_factor=0.003, max_element_length=0.004)
    asm = sd.examples.seed_tool()
    with pytest.warns(DeprecationWarning, match=r"^spindle_tool_tip_speed_frf is deprecated and will "
                                                r"be removed in chatterkit 0\.3; use tool_tip_frf"):
        old = sd.spindle_tool_tip_speed_frf(full, f, rpm, assembly=asm, preload=700.0, **opts)
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)
        base = sd.spindle_base_receptances(full.with_tool(asm), f, rpm, direction="both", preload=700.0)
        new = sd.tool_tip_frf(asm, base, **opts)
    assert old.values.tobytes() == new.values.tobytes() and old.values.shape == new.values.shape
    # spindle_base_receptances keeps its 0.1 signature; its 0.1 keyword name warns
    with pytest.warns(DeprecationWarning, match=r"spindle_base_receptances\(spindle=\.\.\.\)"):
        old = sd.spindle_base_receptances(spindle=full, freq_hz=f, rpm=3000.0, direction="z")
    new = sd.spindle_base_receptances(full, f, 3000.0, direction="z")
    assert old.matrix.tobytes() == new.matrix.tobytes()
