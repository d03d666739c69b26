"""Receptance coupling (spindle_dyn.frf.rcsa) against finite elements and closed forms.

The entry points are ``spindle_base_receptances``, ``tool_tip_frf``, ``couple`` and
``inverse_rcsa``; the other RCSA names of release 0.1 are deprecated wrappers, checked at the
end of this file (they warn and give the new entry points' results bit for bit).
"""

import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.optimize import brentq

import spindle_dyn as sd
import tooling as tl
from spindle_dyn.frf.rcsa import BeamModel, couple

STEEL_SD = sd.Material(E=210e9, nu=0.29, rho=7850.0)
STEEL = tl.ElasticMaterial(210e9, 0.29, 7850.0)
# a stepped free-free beam, split at x = 0.14 m (lengths multiples of the 10 mm element)
SECTIONS = [(0.10, 0.05, 0.02), (0.04, 0.03, 0.0), (0.06, 0.03, 0.0), (0.05, 0.016, 0.0)]
F = np.linspace(10.0, 20000.0, 200)
ETA = 0.01


def _fe_whole_beam():
    """Direct solve on issue 2's Rotor assembly of the whole beam (no bearings: free-free)."""
    shaft = sd.Shaft(sections=SECTIONS, material=STEEL_SD, max_element_length=0.01)
    rotor = sd.Rotor(shaft, gyroscopic=False)
    S = rotor.matrices(0.0)
    # the x-y bending plane (v, theta_z) decouples from w, theta_y and u at standstill
    plane = np.nonzero(np.isin(S.node_dof, (1, 4)))[0]
    K, M = S.K.toarray()[np.ix_(plane, plane)], S.M.toarray()[np.ix_(plane, plane)]
    full = [rotor.dof(0.0, "y"), rotor.dof(0.0, "theta_z"), rotor.dof(0.25, "y"),
            rotor.dof(0.25, "theta_z")]
    dofs = [int(np.nonzero(plane == d)[0][0]) for d in full]
    E = np.zeros((K.shape[0], 4))
    E[dofs, range(4)] = 1.0
    Z = K[None] * (1 + 1j * ETA) - (2 * np.pi * F)[:, None, None] ** 2 * M[None]
    return np.linalg.solve(Z, np.broadcast_to(E, (F.size,) + E.shape))[:, dofs, :]


def test_two_free_free_halves_coupled_rigidly_equal_whole_beam_fe():
    # issue 8 acceptance: RCSA of two free-free halves reproduces the FE FRF of the whole beam
    # to 1e-6 (Schmitz & Smith 2009, sec. 6.2: rigid coupling of two free-free beams)
    ref = _fe_whole_beam()
    a = BeamModel([tl.BeamSection(*s, material=STEEL) for s in SECTIONS[:2]], [0.0, 0.14],
                  max_element_length=0.01, loss_factor=ETA)
    b = BeamModel([tl.BeamSection(*s, material=STEEL) for s in SECTIONS[2:]], [0.0, 0.11],
                  max_element_length=0.01, loss_factor=ETA)
    Yc = couple([a.receptances(F), b.receptances(F)], [(0, 1, 1, 0, None)])
    idx = [0, 1, 6, 7]          # free end of a (v, theta), free end of b (v, theta)
    got = Yc[:, idx][:, :, idx]
    rel = np.abs(got - ref) / np.abs(ref)
    assert rel.max() < 1e-6, rel.max()
    # H, L, N, P at the tip are all checked; reciprocity L = N holds for the coupled result
    assert np.allclose(got[:, 2, 3], got[:, 3, 2], rtol=1e-9, atol=0)


def test_modal_and_direct_beam_receptances_agree():
    beam = BeamModel([tl.BeamSection(0.1, 0.04, 0.01), tl.BeamSection(0.05, 0.02)], [0.0, 0.07, 0.15],
                     max_element_length=0.005, loss_factor=0.02)
    f = np.linspace(20.0, 30000.0, 50)
    # both are exact for this model; they differ by rounding, largest at low frequency where
    # K - omega^2 M is nearly singular (condition ~ omega_max^2 / omega^2)
    assert np.allclose(beam.receptances(f), beam.receptances_direct(f), rtol=1e-6, atol=0)
    area = math.pi / 4 * ((0.04 ** 2 - 0.01 ** 2) * 0.1 + 0.02 ** 2 * 0.05)
    assert beam.mass == pytest.approx(7850.0 * area, rel=1e-12)


def test_clamping_by_coupling_to_ground_gives_cantilever_frequencies():
    # Euler-Bernoulli cantilever, f_r = (beta_r L)^2 / (2 pi L^2) sqrt(E I / (rho A)),
    # beta_r L = 1.87510, 4.69409, 7.85476 (Blevins, Formulas for Natural Frequency and Mode
    # Shape, 1979, Table 8-1). Rigid coupling to a zero receptance (ground) clamps the beam;
    # with light hysteretic damping the peaks of |H_tip| sit at the natural frequencies.
    from scipy.optimize import minimize_scalar

    L, d = 0.3, 0.02
    beam = BeamModel([tl.BeamSection(L, d, 0.0, STEEL)], [0.0, L], max_element_length=0.005,
                     shear=False, rotary_inertia=False, loss_factor=1e-5)

    def tip(f):
        f = np.atleast_1d(f)
        Y = couple([np.zeros((f.size, 2, 2), complex), beam.receptances(f)], [(0, 0, 1, 0, None)])
        return np.abs(Y[:, 4, 4])

    EI = STEEL.E * math.pi * d ** 4 / 64
    rhoA = STEEL.rho * math.pi * d ** 2 / 4
    exact = [(bl ** 2) / (2 * math.pi * L ** 2) * math.sqrt(EI / rhoA)
             for bl in (1.87510407, 4.69409113, 7.85475744)]
    for fe in exact:
        grid = np.linspace(0.97 * fe, 1.03 * fe, 601)
        g = grid[np.argmax(tip(grid))]
        step = grid[1] - grid[0]
        r = minimize_scalar(lambda x: -tip(x)[0], bounds=(g - step, g + step), method="bounded",
                            options={"xatol": 1e-6 * fe})
        assert r.x == pytest.approx(fe, rel=1e-3)


def test_flexible_joint_to_ground_equals_springs_in_the_fe_model():
    kt, kr, ct, cr = 5e7, 2e4, 300.0, 0.5
    beam = BeamModel([tl.BeamSection(0.2, 0.03, 0.0, STEEL)], [0.0, 0.2], max_element_length=0.01)
    f = np.linspace(20.0, 8000.0, 60)
    w = 2 * np.pi * f
    joint = sd.Joint(k_t=kt, k_r=kr, c_t=ct, c_r=cr)
    Y = couple([np.zeros((f.size, 2, 2), complex), beam.receptances(f)], [(0, 0, 1, 0, joint)], w)
    got = Y[:, 4, 4]
    n = beam.K.shape[0]
    ref = []
    for wi in w:
        Z = beam.K - wi ** 2 * beam.M + 0j
        Z[0, 0] += kt + 1j * wi * ct
        Z[1, 1] += kr + 1j * wi * cr
        e = np.zeros(n)
        e[n - 2] = 1.0
        ref.append(np.linalg.solve(Z, e)[n - 2])
    assert np.allclose(got, ref, rtol=1e-8, atol=0)


def _spindle_nose(f):
    """A spindle-like base: a 0.4 m hollow shaft on two bearing joints to ground, nose at 0.4 m."""
    shaft = BeamModel([tl.BeamSection(0.4, 0.07, 0.035, STEEL)], [0.05, 0.30, 0.4],
                      max_element_length=0.01, loss_factor=0.02)
    brg = sd.Joint(k_t=2e8, k_r=1e5, c_t=2e3)
    zero = np.zeros((f.size, 2, 2), dtype=complex)
    Y = couple([shaft.receptances(f), zero, zero], [(0, 0, 1, 0, brg), (0, 1, 2, 0, brg)],
               2 * np.pi * f)
    return sd.ReceptanceSet.from_matrix(f, Y[:, 4:6, 4:6], label="nose")


def test_inverse_rcsa_recovers_base_receptances():
    f = np.linspace(50.0, 5000.0, 120)
    nose = _spindle_nose(f)
    blank = [tl.BeamSection(0.10, 0.04, 0.0, STEEL)]
    # "measure" the blank on the base: direct at the free end (x1), direct and cross at x2
    m = BeamModel(blank, [0.0, 0.10, 0.04], max_element_length=0.005)
    Yc = couple([nose.matrix, m.receptances(f)], [(0, 0, 1, 0, None)])
    h11, h12, h22 = Yc[:, 4, 4], Yc[:, 4, 6], Yc[:, 6, 6]
    est = sd.inverse_rcsa(blank, 0.10, 0.04, sd.FRF(f, h11), sd.FRF(f, h12), sd.FRF(f, h22))
    for name in ("h", "l", "n", "p"):
        ref = getattr(nose, name)
        assert np.allclose(getattr(est, name), ref, rtol=1e-6, atol=1e-9 * np.abs(ref).max()), name


def _assembly(stick_out=0.045):
    holder = tl.shrink_fit_holder("HSK-A63", 0.012)
    tool = tl.Tool(tl.EndMill(0.012, 4, flute_length=0.026), overall_length=0.083)
    return tl.ToolAssembly(holder, tool, stick_out)


def test_tool_tip_frf_of_holder_and_tool():
    f = np.linspace(50.0, 6000.0, 300)
    nose = _spindle_nose(f)
    asm = _assembly()
    tip = sd.tool_tip_frf(asm, nose, loss_factor=0.002, output="receptances")
    # same result from one beam assembled by hand (holder sections + tool) coupled to the nose
    beam = BeamModel(asm.sections(), [0.0, asm.tip_x], loss_factor=0.002)
    Yc = couple([nose.matrix, beam.receptances(f)], [(0, 0, 1, 0, None)])
    assert np.allclose(tip.h, Yc[:, 4, 4], rtol=1e-12, atol=0)
    # a very stiff holder-tool joint converges to the rigid result
    stiff = sd.tool_tip_frf(asm, nose, loss_factor=0.002, tool_joint=sd.Joint(1e15, 1e13))
    assert np.allclose(stiff.values, tip.h, rtol=1e-4, atol=0)
    # a longer stick-out is more flexible at the tip (static compliance at the lowest freq.)
    longer = sd.tool_tip_frf(_assembly(0.060), nose, loss_factor=0.002)
    assert abs(longer.values[0]) > abs(tip.h[0])
    # a soft joint lowers the dominant tool mode
    soft = sd.tool_tip_frf(asm, nose, loss_factor=0.002, tool_joint=sd.Joint(2e7, 5e3))
    assert f[np.argmax(np.abs(soft.values))] < f[np.argmax(np.abs(tip.h))]


def test_tool_tip_per_rpm_matches_single_speed_coupling():
    f = np.linspace(100.0, 6000.0, 150)
    base = _spindle_nose(f)
    # a speed-dependent nose: the bearing softening is mimicked by scaling receptances
    sets = [sd.ReceptanceSet.from_matrix(f, base.matrix * s, label=f"{r} rpm")
            for s, r in zip((1.0, 1.1, 1.25), (0, 10000, 20000))]
    asm = _assembly()
    sdf = sd.tool_tip_frf(asm, sets, rpm=[0.0, 10000.0, 20000.0], loss_factor=0.002)
    assert sdf.values.shape == (3, f.size, 2, 2)
    for i, s in enumerate(sets):
        one = sd.tool_tip_frf(asm, s, loss_factor=0.002).values
        assert np.allclose(sdf.values[i, :, 0, 0], one, rtol=1e-10, atol=0)
        assert np.allclose(sdf.values[i, :, 1, 1], one, rtol=1e-10, atol=0)
    assert np.all(sdf.values[:, :, 0, 1] == 0)


def test_bad_input():
    f = np.linspace(10.0, 100.0, 5)
    with pytest.raises(sd.InputError, match="p"):
        sd.ReceptanceSet(f, np.ones(5), np.ones(5))
    with pytest.raises(sd.InputError, match="k_t"):
        sd.Joint(k_t=-1.0)
    with pytest.raises(sd.InputError, match="points"):
        BeamModel([tl.BeamSection(0.1, 0.02)], [0.0, 0.2])
    with pytest.raises(sd.InputError, match="freq_hz"):
        sd.ReceptanceSet(np.array([0.0, 1.0]), np.ones(2), np.ones(2), None, np.ones(2))
    with pytest.raises(sd.InputError, match="spindle_x"):
        _old(sd.tool_tip_speed_frf, _assembly(), [0.0, 1000.0], [_spindle_nose(f)])
    with pytest.raises(sd.InputError, match="omega"):
        couple([np.zeros((5, 2, 2), complex), np.eye(2)[None].repeat(5, 0) + 0j],
               [(0, 0, 1, 0, sd.Joint(1e6, 1e3, c_t=5.0))])
    with pytest.raises(sd.InputError, match="x2"):
        sd.inverse_rcsa([tl.BeamSection(0.1, 0.02)], 0.1, 0.1, sd.FRF(f, np.ones(5)),
                        sd.FRF(f, np.ones(5)), sd.FRF(f, np.ones(5)))


def test_spindle_nose_receptances_from_rotor_match_rcsa_of_the_same_shaft():
    # issue 2's Rotor (shaft on two translational bearings) vs RCSA of the free-free shaft
    # coupled to ground through translational joints (k_r = 0: rotation free); both planes
    # must give the same set (checks the theta = dv/dx sign convention in x-z)
    k = 3e8
    shaft = sd.Shaft(sections=[(0.4, 0.07, 0.035)], material=STEEL_SD, max_element_length=0.02)
    rotor = sd.Rotor(shaft, bearings=[sd.LinearBearing(x=0.06, kyy=k, kzz=k),
                                      sd.LinearBearing(x=0.30, kyy=k, kzz=k)],
                     gyroscopic=False, modal_damping=0.0, outputs=[0.06, 0.30])
    f = np.linspace(50.0, 6000.0, 80)
    beam = BeamModel([tl.BeamSection(0.4, 0.07, 0.035, STEEL)], [0.06, 0.30, 0.4],
                     max_element_length=0.02)
    zero = np.zeros((f.size, 2, 2), dtype=complex)
    brg = sd.Joint(k_t=k, k_r=0.0)
    Y = couple([beam.receptances(f), zero, zero], [(0, 0, 1, 0, brg), (0, 1, 2, 0, brg)])
    ref = Y[:, 4:6, 4:6]
    for direction in ("y", "z"):
        nose = sd.spindle_base_receptances(rotor, f, 0.0, x=0.4, direction=direction, method="direct")
        assert np.allclose(nose.matrix, ref, rtol=1e-6, atol=0), direction


def test_tool_tip_per_rpm_with_fitted_modal_models():
    from scipy.signal import find_peaks

    f = np.linspace(100.0, 6000.0, 300)
    base = _spindle_nose(f)
    sets = [sd.ReceptanceSet.from_matrix(f, base.matrix * s) for s in (1.0, 1.2)]
    sdf = sd.tool_tip_frf(_assembly(), sets, rpm=[0.0, 10000.0], loss_factor=0.002, n_modes=5)
    for i in range(2):
        h = sdf.values[i, :, 0, 0]
        peaks = f[find_peaks(np.abs(h))[0]]
        m = sdf.modal[i]
        assert m.n_modes == 10 and np.allclose(m.shapes[:5], [[1, 0]] * 5)
        assert np.allclose(np.sort(m.freq_hz[:5]), peaks, rtol=0.03)
        # modal model (no residual terms) reproduces the coupled FRF to ~6 %
        H = m.receptance(f)[:, 0, 0]
        assert np.linalg.norm(H - h) / np.linalg.norm(h) < 0.1



@settings(max_examples=20, deadline=None)
@given(st.lists(st.tuples(st.floats(0.02, 0.12), st.floats(0.015, 0.06), st.floats(0.0, 0.6)),
                min_size=2, max_size=4),
       st.floats(1e6, 1e9), st.floats(1e3, 1e6), st.floats(0.0, 0.05))
def test_coupled_receptances_are_reciprocal(spec, k_t, k_r, eta):
    # reciprocity (Maxwell-Betti): the coupled receptance matrix is symmetric at standstill
    secs = [tl.BeamSection(L, d, d * r, STEEL) for L, d, r in spec]
    half = len(secs) // 2
    a = BeamModel(secs[:half], [0.0, sum(s.length for s in secs[:half])], max_element_length=0.02,
                  loss_factor=eta)
    b = BeamModel(secs[half:], [0.0, sum(s.length for s in secs[half:])], max_element_length=0.02,
                  loss_factor=eta)
    f = np.array([80.0, 700.0, 3000.0])
    Y = couple([a.receptances(f), b.receptances(f)], [(0, 1, 1, 0, sd.Joint(k_t, k_r, 10.0, 0.1))],
               2 * np.pi * f)
    assert np.allclose(Y, np.swapaxes(Y, 1, 2), rtol=1e-7, atol=1e-12 * np.abs(Y).max())


def test_two_plane_beam_matches_one_plane_and_reverses_with_spin():
    secs = [tl.BeamSection(0.1, 0.04, 0.01, STEEL), tl.BeamSection(0.05, 0.02, 0.0, STEEL)]
    f = np.linspace(20.0, 30000.0, 40)
    one = BeamModel(secs, [0.0, 0.07, 0.15], loss_factor=0.02).receptances(f)
    two = BeamModel(secs, [0.0, 0.07, 0.15], loss_factor=0.02, planes=2)
    still = two.receptances(f)
    xy = np.ravel([[4 * p, 4 * p + 3] for p in range(3)])       # (v, theta_z)
    xz = np.ravel([[4 * p + 1, 4 * p + 2] for p in range(3)])   # (w, theta_y), theta_y = -dw/dx
    S = np.diag([1.0, -1.0] * 3)
    assert np.allclose(still[:, xy][:, :, xy], one, rtol=1e-7, atol=0)
    assert np.allclose(S @ still[:, xz][:, :, xz] @ S, one, rtol=1e-7, atol=0)
    # gyroscopic reciprocity: H(Omega)^T = H(-Omega) (G is skew)
    fwd = two.receptances(f, 20000.0)
    back = two.receptances(f, -20000.0)
    assert np.allclose(np.swapaxes(fwd, 1, 2), back, rtol=1e-8, atol=1e-12 * np.abs(fwd).max())
    assert not np.allclose(fwd, still, rtol=1e-3)


def test_two_plane_coupling_at_standstill_equals_per_plane_coupling():
    f = np.linspace(100.0, 6000.0, 120)
    s = _spindle_nose(f)
    Y = np.zeros((1, f.size, 4, 4), dtype=complex)        # RCSA axes (v, w, theta_y, theta_z)
    Y[0, :, 0, 0], Y[0, :, 0, 3], Y[0, :, 3, 0], Y[0, :, 3, 3] = s.h, s.l, s.n, s.p
    Y[0, :, 1, 1], Y[0, :, 1, 2], Y[0, :, 2, 1], Y[0, :, 2, 2] = s.h, -s.l, -s.n, s.p
    asm = _assembly()
    two = sd.tool_tip_frf(asm, sd.TwoPlaneReceptances([0.0], f, Y, axes="rcsa"), loss_factor=0.002)
    one = sd.tool_tip_frf(asm, s, loss_factor=0.002).values
    assert np.allclose(two.values[0, :, 0, 0], one, rtol=1e-7, atol=0)
    assert np.allclose(two.values[0, :, 1, 1], one, rtol=1e-7, atol=0)
    assert np.abs(two.values[0, :, 0, 1]).max() < 1e-9 * np.abs(one).max()
    # the same nose in the spindle's axes (x into the spindle) gives the same tip
    T = np.diag([1.0, -1.0, 1.0, -1.0])
    again = sd.tool_tip_frf(asm, sd.TwoPlaneReceptances([0.0], f, T @ Y @ T, axes="spindle"),
                            loss_factor=0.002)
    assert np.allclose(again.values, two.values, rtol=1e-12, atol=0)
    with pytest.raises(sd.InputError, match="nose"):
        _old(sd.tool_tip_speed_frf_planes, asm, [0.0, 100.0], f, Y)


# ---------------------------------------------------------------------------- entry points
def _old(fn, *args, **kwargs):
    """Call an RCSA name of release 0.1: it must warn that it goes in 0.3 and name its successor."""
    with pytest.warns(DeprecationWarning, match=rf"^{fn.__name__} is deprecated and will be "
                                                r"removed in chatterkit 0\.3; use "):
        return fn(*args, **kwargs)


def _same_bits(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


def _two_plane_nose(f, scales=(1.0,)):
    """An axisymmetric 4 x 4 nose in RCSA axes from the one-plane base, with a small y-z term."""
    s = _spindle_nose(f)
    Y = np.zeros((len(scales), f.size, 4, 4), dtype=complex)
    for i, c in enumerate(scales):
        Y[i, :, 0, 0], Y[i, :, 0, 3], Y[i, :, 3, 0], Y[i, :, 3, 3] = c * s.h, c * s.l, c * s.n, c * s.p
        Y[i, :, 1, 1], Y[i, :, 1, 2], Y[i, :, 2, 1], Y[i, :, 2, 2] = c * s.h, -c * s.l, -c * s.n, c * s.p
        Y[i, :, 0, 1] = Y[i, :, 1, 0] = 0.01 * (c - 1.0) * s.h
    return Y


def test_tool_tip_frf_result_follows_the_base():
    f = np.linspace(100.0, 6000.0, 120)
    nx = _spindle_nose(f)
    ny = sd.ReceptanceSet.from_matrix(f, nx.matrix * 1.1)
    asm = _assembly()
    one = sd.tool_tip_frf(asm, nx, loss_factor=0.002)
    assert isinstance(one, sd.FRF) and one.form == "receptance"
    tip = sd.tool_tip_frf(asm, nx, loss_factor=0.002, output="receptances")
    assert isinstance(tip, sd.ReceptanceSet) and _same_bits(tip.frf().values, one.values)
    both = sd.tool_tip_frf(asm, nx, base_y=ny, loss_factor=0.002)
    assert isinstance(both, sd.FRFMatrix)
    assert _same_bits(both.xx, one.values)
    assert _same_bits(both.yy, sd.tool_tip_frf(asm, ny, loss_factor=0.002).values)
    assert not np.any(both.xy) and not np.any(both.yx)
    speeds = sd.tool_tip_frf(asm, [nx, ny], base_y=[ny, nx], rpm=[0.0, 5000.0], loss_factor=0.002)
    assert isinstance(speeds, sd.SpeedDependentFRF) and speeds.point == "tool_tip"
    assert np.allclose(speeds.values[1, :, 0, 0], both.yy, rtol=1e-10, atol=0)
    assert np.allclose(speeds.values[1, :, 1, 1], both.xx, rtol=1e-10, atol=0)
    two = sd.tool_tip_frf(asm, sd.TwoPlaneReceptances([0.0, 5000.0], f, _two_plane_nose(f, (1.0, 1.1))),
                          loss_factor=0.002)
    assert isinstance(two, sd.SpeedDependentFRF) and two.values.shape == (2, f.size, 2, 2)
    assert np.abs(two.values[1, :, 0, 1]).max() > 1e-4 * np.abs(two.values[1, :, 0, 0]).max()
    # the new entry points are the same objects from spindle_dyn, spindle_dyn.frf and the module
    import spindle_dyn.frf as frf
    import spindle_dyn.frf.rcsa as rcsa

    for name in ("spindle_base_receptances", "tool_tip_frf", "couple", "inverse_rcsa",
                 "ReceptanceSet", "TwoPlaneReceptances", "Joint", "BeamModel"):
        assert getattr(sd, name) is getattr(frf, name) is getattr(rcsa, name), name


def test_two_plane_receptances_planes_frame_and_plot():
    f = np.linspace(100.0, 6000.0, 30)
    s = _spindle_nose(f)
    base = sd.TwoPlaneReceptances([0.0, 8000.0], f, _two_plane_nose(f, (1.0, 1.2)), label="nose")
    for direction in ("y", "z"):
        p = base.plane(direction, 0)
        for name in ("h", "l", "n", "p"):
            assert _same_bits(getattr(p, name), getattr(s, name)), (direction, name)
    assert np.allclose(base.plane("y", 1).matrix, 1.2 * s.matrix, rtol=1e-15, atol=0)
    T = np.diag([1.0, -1.0, 1.0, -1.0])
    again = sd.TwoPlaneReceptances(base.rpm, f, T @ base.matrix @ T, axes="spindle")
    assert np.array_equal(again.matrix, base.matrix)
    assert not base.matrix.flags.writeable and np.allclose(base.omega, 2 * np.pi * f)
    frame = base.to_frame()
    assert frame.shape == (2 * f.size, 2 + 32)
    assert np.array_equal(frame["v_theta_z_real"].to_numpy()[f.size:], base.matrix[1, :, 0, 3].real)
    artists = base.plot()
    assert len(artists) == 4 and artists[0].axes is artists[2].axes


def test_new_entry_points_reject_bad_input_naming_the_field():
    f = np.linspace(100.0, 6000.0, 20)
    nose = _spindle_nose(f)
    other = sd.ReceptanceSet.from_matrix(f[:-1], nose.matrix[:-1])
    two = sd.TwoPlaneReceptances([0.0], f, _two_plane_nose(f))
    asm = _assembly()
    k = 3e8
    rotor = sd.Rotor(sd.Shaft(sections=[(0.4, 0.07, 0.035)], material=STEEL_SD, max_element_length=0.02),
                     bearings=[sd.LinearBearing(x=0.06, kyy=k, kzz=k)], gyroscopic=False)
    spindle = sd.examples.seed_spindle(tool=True)
    cases = [
        ("output", lambda: sd.tool_tip_frf(asm, nose, output="matrix")),
        ("output", lambda: sd.tool_tip_frf(asm, nose, base_y=nose, output="receptances")),
        ("base", lambda: sd.tool_tip_frf(asm, nose.matrix)),
        ("base", lambda: sd.tool_tip_frf(asm, spindle)),
        ("base", lambda: sd.tool_tip_frf(asm, [nose, nose.matrix], rpm=[0.0, 1.0])),
        ("base", lambda: sd.tool_tip_frf(asm, [nose], rpm=[0.0, 1.0])),
        ("rpm", lambda: sd.tool_tip_frf(asm, [nose, nose])),
        ("rpm", lambda: sd.tool_tip_frf(asm, nose, rpm=[0.0])),
        ("rpm", lambda: sd.tool_tip_frf(asm, [nose, nose], rpm=[1000.0, 0.0])),
        ("rpm", lambda: sd.tool_tip_frf(asm, two, rpm=[0.0])),
        ("base_y", lambda: sd.tool_tip_frf(asm, two, base_y=nose)),
        ("base_y", lambda: sd.tool_tip_frf(asm, nose, base_y=[nose])),
        ("base_y", lambda: sd.tool_tip_frf(asm, [nose], base_y=nose, rpm=[0.0])),
        ("base_y.freq_hz", lambda: sd.tool_tip_frf(asm, nose, base_y=other)),
        ("base.freq_hz", lambda: sd.tool_tip_frf(asm, [nose, other], rpm=[0.0, 1.0])),
        ("n_modes", lambda: sd.tool_tip_frf(asm, nose, n_modes=3)),
        ("n_modes", lambda: sd.tool_tip_frf(asm, [nose], rpm=[0.0], n_modes=0)),
        ("spindle_joint", lambda: sd.tool_tip_frf(asm, nose, spindle_joint=(1e8, 1e5))),
        ("tool_joint", lambda: sd.tool_tip_frf(asm, two, tool_joint=1e8)),
        ("loss_factor", lambda: sd.tool_tip_frf(asm, nose, loss_factor=-0.01)),
        ("max_element_length", lambda: sd.tool_tip_frf(asm, [nose], rpm=[0.0], max_element_length=0.0)),
        ("assembly", lambda: sd.tool_tip_frf(None, nose)),
        ("assembly", lambda: sd.tool_tip_frf("tool", two)),
        ("direction", lambda: sd.spindle_base_receptances(spindle, f, direction="x")),
        ("freq_hz", lambda: sd.spindle_base_receptances(spindle, [100.0, 50.0])),
        ("rpm", lambda: sd.spindle_base_receptances(spindle, f, rpm=[0.0, 1000.0], direction="y")),
        ("rpm", lambda: sd.spindle_base_receptances(spindle, f, rpm=[1000.0, 0.0], direction="both")),
        ("x", lambda: sd.spindle_base_receptances(spindle, f, x=0.1)),
        ("beam", lambda: sd.spindle_base_receptances(spindle, f, beam="shaft")),
        ("method", lambda: sd.spindle_base_receptances(spindle, f, method="direct")),
        ("preload", lambda: sd.spindle_base_receptances(spindle, f, preload=np.nan)),
        ("x", lambda: sd.spindle_base_receptances(rotor, f)),
        ("x", lambda: sd.spindle_base_receptances(rotor, f, x=np.inf)),
        ("rpm", lambda: sd.spindle_base_receptances(rotor, f, rpm=np.nan, x=0.4)),
        ("preload", lambda: sd.spindle_base_receptances(rotor, f, x=0.4, preload=900.0)),
        ("direction", lambda: sd.spindle_base_receptances(rotor, f, x=0.4, direction="both")),
        ("source", lambda: sd.spindle_base_receptances(nose, f)),
        ("matrix", lambda: sd.TwoPlaneReceptances([0.0, 1.0], f, _two_plane_nose(f))),
        ("rpm", lambda: sd.TwoPlaneReceptances([-1.0], f, _two_plane_nose(f))),
        ("freq_hz", lambda: sd.TwoPlaneReceptances([0.0], f[::-1], _two_plane_nose(f))),
        ("axes", lambda: sd.TwoPlaneReceptances([0.0], f, _two_plane_nose(f), axes="tool")),
        ("gyroscopic", lambda: sd.TwoPlaneReceptances([0.0], f, _two_plane_nose(f), gyroscopic="yes")),
        ("direction", lambda: two.plane("x")),
        ("index", lambda: two.plane("y", 1)),
    ]
    for field, call in cases:
        with pytest.raises(sd.InputError) as info:
            call()
        assert info.value.field == field, (field, str(info.value))
        assert str(info.value).startswith(f"{field} = ") and "allowed: " in str(info.value)


def test_names_of_release_0_1_warn_and_equal_the_new_entry_points_bit_for_bit():
    import spindle_dyn.frf.rcsa as rcsa

    f = np.linspace(100.0, 6000.0, 120)
    nose = _spindle_nose(f)
    asm = _assembly()
    joints = dict(spindle_joint=sd.Joint(5e8, 2e6, 10.0, 0.1), tool_joint=sd.Joint(2e7, 5e3, 3.0, 0.01))
    # importable from the package and from the module, the same object
    for name in ("tool_tip_receptances", "tool_tip_speed_frf", "tool_tip_speed_frf_planes",
                 "spindle_tool_tip_speed_frf", "spindle_nose_receptances"):
        assert getattr(sd, name) is getattr(rcsa, name), name
    # tool_tip_receptances -> tool_tip_frf(..., output="receptances")
    old = _old(sd.tool_tip_receptances, asm, nose, loss_factor=0.002, **joints)
    new = sd.tool_tip_frf(asm, nose, loss_factor=0.002, output="receptances", **joints)
    assert _same_bits(old.matrix, new.matrix) and old.label == new.label
    # tool_tip_speed_frf -> tool_tip_frf(base, rpm=..., base_y=...)
    rpm = [0.0, 10000.0]
    sx = [sd.ReceptanceSet.from_matrix(f, nose.matrix * c) for c in (1.0, 1.2)]
    sy = [sd.ReceptanceSet.from_matrix(f, nose.matrix * c) for c in (1.1, 1.3)]
    old = _old(sd.tool_tip_speed_frf, asm, rpm, sx, sy, loss_factor=0.002, **joints)
    new = sd.tool_tip_frf(asm, sx, base_y=sy, rpm=rpm, loss_factor=0.002, **joints)
    assert _same_bits(old.values, new.values) and _same_bits(old.rpm, new.rpm)
    old = _old(rcsa.tool_tip_speed_frf, asm, rpm, sx, loss_factor=0.002, n_modes=5)
    new = sd.tool_tip_frf(asm, sx, rpm=rpm, loss_factor=0.002, n_modes=5)
    assert _same_bits(old.values, new.values)
    for a, b in zip(old.modal, new.modal):
        assert _same_bits(a.freq_hz, b.freq_hz) and _same_bits(a.receptance(f), b.receptance(f))
    # tool_tip_speed_frf_planes -> tool_tip_frf(TwoPlaneReceptances(...))
    Y = _two_plane_nose(f, (1.0, 1.1))
    T = np.diag([1.0, -1.0, 1.0, -1.0])
    for axes, nose4 in (("rcsa", Y), ("spindle", T @ Y @ T)):
        old = _old(sd.tool_tip_speed_frf_planes, asm, rpm, f, nose4, axes=axes, loss_factor=0.002,
                   centrifugal=True, **joints)
        new = sd.tool_tip_frf(asm, sd.TwoPlaneReceptances(rpm, f, nose4, axes=axes, centrifugal=True),
                              loss_factor=0.002, **joints)
        assert _same_bits(old.values, new.values), axes
    # spindle_nose_receptances -> spindle_base_receptances(rotor, ..., x=...)
    k = 3e8
    rotor = sd.Rotor(sd.Shaft(sections=[(0.4, 0.07, 0.035)], material=STEEL_SD, max_element_length=0.02),
                     bearings=[sd.LinearBearing(x=0.06, kyy=k, kzz=k), sd.LinearBearing(x=0.30, kyy=k, kzz=k)],
                     modal_damping=0.01, outputs=[0.06, 0.30])
    for direction in ("y", "z"):
        old = _old(sd.spindle_nose_receptances, rotor, 0.4, f, 9000.0, direction=direction)
        new = sd.spindle_base_receptances(rotor, f, 9000.0, x=0.4, direction=direction)
        assert _same_bits(old.matrix, new.matrix) and old.label == new.label, direction
    # the 0.1 keyword name of the base still works, with a warning
    with pytest.warns(DeprecationWarning, match=r"tool_tip_frf\(spindle=\.\.\.\) is deprecated .* "
                                                r"use tool_tip_frf\(base=\.\.\.\)"):
        old = sd.tool_tip_frf(assembly=asm, spindle=nose)
    assert _same_bits(old.values, sd.tool_tip_frf(asm, nose).values)
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)      # the new names never warn
        sd.tool_tip_frf(asm, nose)
        sd.spindle_base_receptances(rotor, f, x=0.4)
