"""FRFs and unbalance response: modal superposition against the direct sparse solve, against a
static closed form, reciprocity at standstill, and unbalance against the FRFs."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import spindle_dyn as sd
from spindle_dyn.rotor import response
from chatterkit.errors import InputError

from test_rotor_modes import FRISWELL_STEEL, friswell_rotor


def damped_friswell(**kw):
    shaft = sd.Shaft(sections=[(1.5, 0.05, 0.0)], material=FRISWELL_STEEL, max_element_length=0.25)
    disks = [sd.Disk(x=0.5, mass=32.58973, Id=0.178089, Ip=0.329564),
             sd.Disk(x=1.0, mass=51.52526, Id=0.423581, Ip=0.805082)]
    bearings = [sd.LinearBearing(x=0.0, kyy=1e6, kzz=1.3e6, kyz=2e5, kzy=-1e5, cyy=80.0, czz=60.0, kxx=1e7),
                sd.LinearBearing(x=1.5, kyy=1e6, kzz=1e6, cyy=40.0, czz=40.0)]
    return sd.Rotor(shaft, disks=disks, bearings=bearings, **kw)


@pytest.mark.parametrize("rpm", [0.0, 4000.0])
@pytest.mark.parametrize("out,inp", [((1.5, "y"), (0.5, "y")), ((1.0, "z"), (0.5, "y")),
                                     ((0.5, "theta_y"), (1.0, "z")), ((1.0, "theta_z"), (1.0, "theta_z")),
                                     ((0.0, "x"), (1.5, "x"))])
def test_modal_superposition_equals_direct_solve(rpm, out, inp):
    rotor = damped_friswell(modal_damping=[0.02, 0.02, 0.01, 0.01, 0.03])
    f = np.linspace(0.0, 150.0, 301)
    hm = rotor.frf(rpm, f, out, inp)
    hd = rotor.frf(rpm, f, out, inp, method="direct")
    assert np.max(np.abs(hm - hd) / np.abs(hd)) < 1e-6


def test_reduced_basis_frf_close_to_direct():
    rotor = friswell_rotor(24, modal_damping=0.02)
    f = np.linspace(1.0, 150.0, 60)
    hd = rotor.frf(4000.0, f, (1.5, "y"), (0.5, "y"), method="direct", n_basis=60)
    hm = rotor.frf(4000.0, f, (1.5, "y"), (0.5, "y"), n_basis=60)
    assert np.max(np.abs(hm - hd) / np.abs(hd)) < 1e-4


def test_static_receptance_closed_form():
    """Simply supported on springs k, central load: v = P L^3/(48 E I) + P L/(4 k_s G A) + P/(2 k)
    (Timoshenko 1921 shear deflection; Nelson's element is exact in statics)."""
    d, length, k = 0.04, 0.8, 5e7
    steel = sd.Material(E=210e9, nu=0.3, rho=7800.0)
    shaft = sd.Shaft([(length, d, 0.0)], steel, max_element_length=0.1)
    rotor = sd.Rotor(shaft, bearings=[sd.LinearBearing(x=0.0, kyy=k, kzz=k, kxx=k),
                                      sd.LinearBearing(x=length, kyy=k, kzz=k)])
    A, I = np.pi * d ** 2 / 4, np.pi * d ** 4 / 64
    ks = 6 * 1.3 / (7 + 1.8)
    ref = length ** 3 / (48 * 210e9 * I) + length / (4 * ks * steel.shear_modulus * A) + 1 / (2 * k)
    h0 = rotor.frf(0.0, [0.0], (0.4, "y"), (0.4, "y"))
    assert h0[0].real == pytest.approx(ref, rel=1e-9)
    assert rotor.frf(0.0, [0.0], (0.4, "y"), (0.4, "y"), method="direct")[0].real == pytest.approx(ref, rel=1e-9)


@settings(max_examples=12, deadline=None)
@given(st.floats(0.0, 3e5), st.floats(0.0, 200.0), st.floats(0.0, 0.05), st.floats(1.0, 120.0))
def test_reciprocity_at_standstill(kyz, cyy, zeta, f):
    """Symmetric (cross terms kyz = kzy) bearings at standstill: H = H^T (Maxwell-Betti)."""
    shaft = sd.Shaft(sections=[(1.5, 0.05, 0.0)], material=FRISWELL_STEEL, max_element_length=0.25)
    disks = [sd.Disk(x=0.5, mass=32.58973, Id=0.178089, Ip=0.329564)]
    bearings = [sd.LinearBearing(x=0.0, kyy=1e6, kzz=1.3e6, kyz=kyz, kzy=kyz, cyy=cyy, kxx=1e7),
                sd.LinearBearing(x=1.5, kyy=1e6, kzz=1e6, czz=cyy)]
    rotor = sd.Rotor(shaft, disks=disks, bearings=bearings, modal_damping=zeta)
    dofs = [rotor.dof(x, d) for x, d in [(0.0, "y"), (0.5, "z"), (1.0, "theta_y"), (1.5, "theta_z"),
                                          (0.25, "y"), (1.25, "x")]]
    h = response.frf_modal(rotor.matrices(0.0), [f], dofs, dofs)[0]
    assert np.allclose(h, h.T, rtol=0, atol=1e-9 * np.abs(h).max())
    # gyroscopic coupling breaks it at speed
    hs = response.frf_modal(rotor.matrices(8000.0), [f], dofs, dofs)[0]
    assert np.abs(hs - hs.T).max() > 1e-6 * np.abs(hs).max()


def test_unbalance_response_matches_frf_superposition():
    rotor = damped_friswell(modal_damping=0.02)
    rpm = np.array([500.0, 2000.0, 5000.0])
    amount, phase = 2e-4, 0.7
    u = rotor.unbalance_response(rpm, [(1.0, amount, phase)], out=[0.5, 1.5])
    for i, r in enumerate(rpm):
        w = r * np.pi / 30
        fy = amount * w ** 2 * np.exp(1j * phase)
        fz = -1j * fy
        f = [r / 60]
        for j, x in enumerate([0.5, 1.5]):
            y = rotor.frf(r, f, (x, "y"), (1.0, "y"))[0] * fy + rotor.frf(r, f, (x, "y"), (1.0, "z"))[0] * fz
            z = rotor.frf(r, f, (x, "z"), (1.0, "y"))[0] * fy + rotor.frf(r, f, (x, "z"), (1.0, "z"))[0] * fz
            assert u.y[i, j] == pytest.approx(y, rel=1e-6)
            assert u.z[i, j] == pytest.approx(z, rel=1e-6)
    df = u.to_frame()
    assert list(df.columns[:3]) == ["rpm", "beam", "x"] and len(df) == 6
    assert np.all(u.major_axis >= np.abs(u.y) - 1e-18)


def test_unbalance_far_above_critical_tends_to_eccentricity():
    """A heavy disk on a flexible massless-ish shaft well above its critical speed whirls about its
    centre of mass: orbit radius -> e (Jeffcott rotor; Friswell et al. 2010, section 3.x)."""
    steel = sd.Material(E=211e9, nu=0.3, rho=1.0)          # nearly massless shaft
    shaft = sd.Shaft([(1.0, 0.02, 0.0)], steel, max_element_length=0.25)
    k = 1e12
    rotor = sd.Rotor(shaft, disks=[sd.Disk(x=0.5, mass=20.0, Id=0.0, Ip=0.0)],
                     bearings=[sd.LinearBearing(x=0.0, kyy=k, kzz=k, kxx=k), sd.LinearBearing(x=1.0, kyy=k, kzz=k)],
                     gyroscopic=False)
    e = 1e-4
    crit = rotor.modes(0.0, 1, kind="lateral").freq_hz[0] * 60
    u = rotor.unbalance_response([30 * crit], [(0.5, 20.0 * e, 0.0)], out=[0.5])
    assert u.major_axis[0, 0] == pytest.approx(e, rel=2e-3)
    assert u.forward[0, 0] == pytest.approx(u.major_axis[0, 0], rel=1e-9)     # circular, forward


def test_receptance_object_and_bad_frequencies():
    rotor = damped_friswell()
    h = rotor.frf(1000.0, np.linspace(1, 100, 50), (1.5, "y"), (1.5, "y"))
    assert isinstance(h, sd.FRF) and h.values.shape == (50,)
    with pytest.raises(InputError) as info:
        rotor.frf(1000.0, [-1.0, 2.0], (1.5, "y"), (1.5, "y"))
    assert info.value.field == "freq_hz"
    with pytest.raises(InputError):
        rotor.frf(1000.0, [np.nan], (1.5, "y"), (1.5, "y"))
    with pytest.raises(InputError):
        rotor.frf(1000.0, [np.inf], (1.5, "y"), (1.5, "y"))
    with pytest.raises(InputError):
        rotor.frf(1000.0, [1.0], (1.5, "q"), (1.5, "y"))
    with pytest.raises(InputError) as info:
        rotor.frf(1000.0, [1.0], (1.6, "y"), (1.5, "y"))
    assert "1.6" in str(info.value)
    with pytest.raises(InputError):
        rotor.frf(1000.0, [1.0], (0.3, "y"), (1.5, "y"))       # not a node
    with pytest.raises(InputError):
        response.frf_modal(rotor.matrices(0.0), [1.0], 10 ** 6, 0)


def test_modal_frf_kernel_matches_numpy_twin():
    from spindle_dyn.rotor._kernels import modal_frf_kernel, modal_frf_numpy

    rng = np.random.default_rng(3)
    lam = -rng.uniform(1, 10, 12) + 1j * rng.uniform(-500, 500, 12)
    res = rng.standard_normal((12, 3)) + 1j * rng.standard_normal((12, 3))
    w = np.linspace(0.0, 600.0, 101)
    assert np.allclose(modal_frf_kernel(w, lam, res), modal_frf_numpy(w, lam, res), rtol=1e-13, atol=0)
