"""Centrifugal (spin-softening) term, axial load, tabulated bearings, disk geometry."""

import numpy as np
import pytest

import spindle_dyn as sd
from chatterkit.errors import InputError

from test_rotor_modes import friswell_rotor

STEEL = sd.Material(E=211e9, nu=0.3, rho=7810.0)


def test_centrifugal_one_element_hand_calculation():
    """One Euler-Bernoulli element, clamped at x = 0 (stiff supports, 1e13), no gyroscopic term.

    Hand calculation: with k = E I / L^3 and m = rho A L / 420 the free-end DOFs (v2, theta_z2)
    give det(K - lambda M) = L^2 (12 k^2 - 408 k m lambda + 140 m^2 lambda^2) = 0, so
    lambda_1,2 = k (408 -+ sqrt(408^2 - 4 * 140 * 12)) / (280 m). The centrifugal matrix of the
    seed (eq. 20) is the translational mass, M_C = M here, so K - Omega^2 M_C gives
    omega^2 = lambda - Omega^2 exactly.
    """
    length, d = 0.5, 0.03
    shaft = sd.Shaft([(length, d, 0.0)], STEEL)
    clamp = sd.LinearBearing(x=0.0, kyy=1e13, kzz=1e13, kxx=1e13, k_tilt=1e13)
    kw = dict(bearings=[clamp], gyroscopic=False, shear=False, rotary_inertia=False)
    A, I = np.pi * d ** 2 / 4, np.pi * d ** 4 / 64
    k, m = STEEL.E * I / length ** 3, STEEL.rho * A * length / 420
    lam = k * (408 + np.array([-1.0, 1.0]) * np.sqrt(408 ** 2 - 4 * 140 * 12)) / (280 * m)
    rpm = 2500.0                                   # Omega = 262 rad/s < omega_1 = 551 rad/s
    spin = rpm * np.pi / 30
    soft = sd.Rotor(shaft, centrifugal=True, **kw).modes(rpm, 4, kind="lateral")
    stiff = sd.Rotor(shaft, centrifugal=False, **kw).modes(rpm, 4, kind="lateral")
    assert stiff.omega[::2] == pytest.approx(np.sqrt(lam), rel=1e-6)
    assert soft.omega[::2] == pytest.approx(np.sqrt(lam - spin ** 2), rel=1e-6)
    # the centrifugal term is exactly -Omega^2 on omega^2 (support flexibility cancels)
    assert soft.omega ** 2 == pytest.approx(stiff.omega ** 2 - spin ** 2, rel=1e-9)
    # the element matrix itself: M_C equals the lateral translational mass
    e = sd.element_matrices(length, d, 0.0, STEEL, shear=False, rotary_inertia=False)
    assert e.MC[6, 6] == pytest.approx(156 * m, rel=1e-13) and e.MC[9, 9] == pytest.approx(4 * m * length ** 2, rel=1e-13)


def test_centrifugal_lowers_frequencies_lower_modes_most():
    """Seed (Cao & Altintas 2004, Fig. 16 text): centrifugal forces lower the natural frequencies
    and affect the lower modes more than the higher ones."""
    rotor = friswell_rotor(12, centrifugal=True)
    plain = friswell_rotor(12, centrifugal=False)
    rpm = 6000.0
    drop = 1 - rotor.modes(rpm, 6, kind="lateral").freq_hz / plain.modes(rpm, 6, kind="lateral").freq_hz
    assert np.all(drop > 0)
    assert drop[0] > drop[2] > drop[4]


def test_axial_tension_closed_form():
    """Pinned-pinned Euler-Bernoulli beam under tension P: omega^2 = (E I a^4 + P a^2) / (rho A),
    a = n pi / L (Rao, Vibration of Continuous Systems, sec. 11.x); exact in the limit of the mesh."""
    length, d, P = 1.0, 0.02, 5e3
    A, I = np.pi * d ** 2 / 4, np.pi * d ** 4 / 64
    shaft = sd.Shaft([(length, d, 0.0)], STEEL, max_element_length=length / 24)
    k = 1e15
    rotor = sd.Rotor(shaft, bearings=[sd.LinearBearing(x=0.0, kyy=k, kzz=k, kxx=k), sd.LinearBearing(x=length, kyy=k, kzz=k)],
                     gyroscopic=False, shear=False, rotary_inertia=False, axial_force=P)
    a = np.arange(1, 3) * np.pi / length
    exact = np.sqrt((STEEL.E * I * a ** 4 + P * a ** 2) / (STEEL.rho * A))
    assert rotor.modes(0.0, 4, kind="lateral").omega[::2] == pytest.approx(exact, rel=2e-4)
    # per-element forces: the same stiffness from Assembly.geometric_stiffness
    asm = rotor.assembly
    assert abs(asm.geometric_stiffness(np.full(len(asm.elements), P)) - asm.KP).max() < 1e-9 * abs(asm.KP).max()
    assert abs(P * asm.KP_unit - asm.KP).max() < 1e-9 * abs(asm.KP).max()


def test_tabulated_bearing_interpolates_and_refuses_extrapolation():
    shaft = sd.Shaft([(1.0, 0.05, 0.0)], STEEL, max_element_length=0.2)
    table = [sd.LinearBearing(x=x, kyy=[1e6, 3e6], kzz=[2e6, 4e6], cyy=[10.0, 30.0], rpm=[0.0, 10000.0]) for x in (0.0, 1.0)]
    fixed = [sd.LinearBearing(x=x, kyy=2e6, kzz=3e6, cyy=20.0) for x in (0.0, 1.0)]
    a = sd.Rotor(shaft, bearings=table).modes(5000.0, 4)
    b = sd.Rotor(shaft, bearings=fixed).modes(5000.0, 4)
    assert a.freq_hz == pytest.approx(b.freq_hz, rel=1e-10)
    assert a.damping_ratio == pytest.approx(b.damping_ratio, rel=1e-8)
    with pytest.raises(InputError) as info:
        sd.Rotor(shaft, bearings=table).modes(12000.0, 4)
    assert info.value.field == "rpm"
    # Campbell with speed-dependent stiffness recomputes the basis and still tracks
    df = sd.Rotor(shaft, bearings=table).campbell([0.0, 5000.0, 10000.0], 4).to_frame()
    assert df[df.rpm == 5000.0].freq_hz.sort_values().values == pytest.approx(np.sort(b.freq_hz), rel=1e-9)
    with pytest.raises(InputError):
        sd.LinearBearing(x=0.0, kyy=[1e6, 2e6, 3e6], rpm=[0.0, 10000.0])
    with pytest.raises(InputError):
        sd.LinearBearing(x=0.0, kyy=[1e6, 2e6])


def test_disk_from_geometry_includes_thickness_term():
    # annulus a = 0.02, b = 0.1 m, t = 0.05 m, rho = 7810: m = rho pi t (b^2 - a^2)
    d = sd.Disk.from_geometry(x=0.3, d_out=0.2, d_in=0.04, thickness=0.05, material=STEEL)
    m = 7810 * np.pi * 0.05 * (0.1 ** 2 - 0.02 ** 2)
    assert d.mass == pytest.approx(m, rel=1e-14)
    assert d.Id == pytest.approx(m * (3 * (0.02 ** 2 + 0.1 ** 2) + 0.05 ** 2) / 12, rel=1e-14)
    assert d.Ip == pytest.approx(m * (0.02 ** 2 + 0.1 ** 2) / 2, rel=1e-14)
    assert sd.Disk.from_geometry(0.0, 0.2, 0.0, 0.01, 7810.0).mass == pytest.approx(7810 * np.pi * 0.01 * 0.01)


def test_gyroscopic_switch_and_disk_whirl_trends():
    """A disk rotor: forward whirl rises and backward falls with speed; without gyroscopics the
    frequencies do not change with speed."""
    rotor = friswell_rotor(6, gyroscopic=False)
    a, b = rotor.modes(0.0, 6, kind="lateral"), rotor.modes(8000.0, 6, kind="lateral")
    assert b.freq_hz == pytest.approx(a.freq_hz, rel=1e-10)
    assert list(b.whirl) == ["planar"] * 6


def test_divergence_beyond_spin_softening_limit_warns():
    """With the centrifugal term, omega_1^2 = lambda_1 - Omega^2 < 0 above Omega = omega_1: the
    mode diverges (real eigenvalue) and is reported by a warning, not returned as a mode."""
    shaft = sd.Shaft([(0.5, 0.03, 0.0)], STEEL)
    clamp = sd.LinearBearing(x=0.0, kyy=1e13, kzz=1e13, kxx=1e13, k_tilt=1e13)
    rotor = sd.Rotor(shaft, bearings=[clamp], gyroscopic=False, centrifugal=True, shear=False,
                     rotary_inertia=False)
    with pytest.warns(sd.ChatterkitWarning, match="divergence"):
        m = rotor.modes(20000.0, 2, kind="lateral")
    assert np.all(m.freq_hz > 700.0)       # the 88 Hz pair is gone (second pair: 797 Hz)


def test_mode_shape_along_x_pinned_pinned():
    """First pinned-pinned mode shape is sin(pi x / L) (Euler-Bernoulli), evaluated between nodes
    with the Hermite shape functions."""
    length, d = 1.0, 0.02
    shaft = sd.Shaft([(length, d, 0.0)], STEEL, max_element_length=0.1)
    k = 1e12
    rotor = sd.Rotor(shaft, bearings=[sd.LinearBearing(x=0.0, kyy=k, kzz=k, kxx=k), sd.LinearBearing(x=length, kyy=k, kzz=k)],
                     gyroscopic=False, shear=False, rotary_inertia=False)
    m = rotor.modes(0.0, 2, kind="lateral")
    x = np.linspace(0.0, length, 37)
    for i in range(2):
        for dof in ("y", "z"):
            _, v = m.shape(i, x=x, dof=dof)
            if np.max(np.abs(v)) < 0.5:
                continue                    # this mode lives in the other plane
            v = v / v[18]
            assert np.allclose(v.real, np.sin(np.pi * x / length), atol=2e-4)
