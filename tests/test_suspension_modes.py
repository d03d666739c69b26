"""Suspension modes of a soft-supported spindle at speed (``LinearSpindle.modes``,
``n_available``, ``tool_point.point_modes``: ``operating_point.elastic_mode_mask``).

The seed spindle stands on soft supports (mounting "free"): suspension modes of 4-6 Hz at
standstill, which diverge at speed (real eigenvalue pairs, omega^2 < 0 in the Ritz basis, the
fixed-frame centrifugal term). The elastic modes are the same set at every speed (they move,
none appears or vanishes), so their count is the independent check; a cut on sqrt(max omega^2)
of the suspension modes would be NaN when all of them have diverged, and one on
sqrt(max |omega^2|) grows with the speed (418 Hz at 24,000 rpm) and drops the lowest elastic
mode (272 Hz there).
"""

import warnings

import numpy as np
import pytest

import spindle_dyn as sd
from chatterkit.errors import ChatterkitWarning
from spindle_dyn.spindle import tool_point as tp
from spindle_dyn.spindle.operating_point import elastic_mode_mask


@pytest.fixture(scope="module")
def linear():
    # 24,000 rpm is above the seed's max_rpm (15,000; warned, silenced here): the speed at which
    # the |omega^2| cut reaches the lowest elastic mode of this spindle; a lighter rotor or
    # softer supports reach it inside their range
    sp = sd.examples.seed_spindle()
    out = {}
    for rpm in (0.0, 15000.0, 24000.0):
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", "rpm = 24000", ChatterkitWarning)
            out[rpm] = sp.operating_point(rpm=rpm).linear()
    return out


def test_elastic_modes_are_the_same_set_at_every_speed(linear):
    counts = {rpm: lin.n_available() for rpm, lin in linear.items()}
    assert len(set(counts.values())) == 1, counts
    for rpm, lin in linear.items():
        allm = lin._all_modes("all")
        # the suspension modes are there, diverged at speed (|zeta| = 1) or a few Hz
        assert np.count_nonzero(allm.freq_hz < 20.0) >= 4
        m = lin.modes(counts[rpm])
        assert np.all(np.abs(m.damping_ratio) < 0.2) and m.freq_hz.min() > 200.0
        # every oscillatory mode above 100 Hz is an elastic mode
        elastic = (allm.freq_hz > 100.0) & (np.abs(allm.damping_ratio) < 0.5)
        assert np.count_nonzero(elastic) == counts[rpm]
    # at 24,000 rpm the lowest elastic mode has dropped to 272 Hz (backward whirl) and is kept
    assert 250.0 < linear[24000.0].modes(1).freq_hz[0] < 300.0
    lin = linear[24000.0]
    o2 = lin.omega2[lin.suspension]
    assert o2.min() < 0.0                                       # diverged suspension modes
    assert 1.5 * np.sqrt(np.abs(o2).max()) / (2 * np.pi) > 400.0   # the |omega^2| cut


def test_tool_point_modes_keep_the_low_elastic_mode_at_speed(linear):
    lin = linear[24000.0]
    pm = tp.point_modes(lin, "tool_tip")
    f = np.abs(pm.poles) / (2 * np.pi)
    assert f.min() > 250.0 and np.any(f < 300.0)
    assert np.all(pm.poles.imag > np.abs(pm.poles.real))


def test_elastic_mode_mask_rules():
    lam = np.array([-742.0 + 4.2j, 742.0 + 4.2j, -0.8 + 27.2j, -50.0 + 1700.0j])
    omega2 = np.array([-1e6, -5e5, 738.0, 3e6])
    susp = np.array([True, True, True, False])
    np.testing.assert_array_equal(elastic_mode_mask(lam, omega2, susp), [False, False, False, True])
    # all suspension modes diverged: no frequency cut, the oscillation test alone
    np.testing.assert_array_equal(elastic_mode_mask(lam, np.array([-1e6, -5e5, -1.0, 3e6]), susp),
                                  [False, False, True, True])
    assert elastic_mode_mask(lam, omega2, np.zeros(4, bool)).all()
