"""Stability: dynamics inputs (speed-dependent, FRFs), cutter geometry (variable pitch, helix),
force model, orthogonal cutting, bad input and the FRF band warning."""

import numpy as np
import pytest

import stability
import tooling
from chatterkit import ChatterkitWarning, InputError
from stability import directional, sd
from stability.milling_dde import MillingDDE
from stability.orthogonal import orthogonal_lobes, orthogonal_minimum_depth

K_X = (922.0, 0.011, 1.34005e6)     # Insperger & Stepan (2004) 1-DOF tool (f_n Hz, zeta, k N/m)


def _cut(immersion=0.1, flutes=2, helix=0.0, pitch=None, direction="down"):
    tool = tooling.EndMill(diameter=0.02, flutes=flutes, helix_deg=helix, pitch_deg=pitch)
    return stability.Cut(tool=tool, coefficients=tooling.CuttingCoefficients(ktc=6e8, krc=2e8),
                         radial_immersion=immersion, direction=direction)


# ----------------------------------------------------------------------------- speed-dependent
def test_constant_speed_dependent_input_gives_exactly_constant_lobes():
    dyn = stability.ModalModel.uncoupled(x=[K_X])
    cut = _cut()
    rpm = np.linspace(9000.0, 13000.0, 12)
    const = stability.SpeedDependentFRF.constant(dyn, [0.0, 8000.0, 16000.0, 30000.0],
                                                 freq_hz=np.linspace(1.0, 3000.0, 3000))
    for method in ("sd", "fd"):
        a = stability.lobes(dyn, cut, rpm, method=method, depth_max=6e-3)
        b = stability.lobes(const, cut, rpm, method=method, depth_max=6e-3)
        assert np.array_equal(a.axial_depth, b.axial_depth) and list(a.kind) == list(b.kind)
    frf = dyn.frf(np.linspace(1.0, 3000.0, 6000))
    za = stability.lobes(frf, cut, rpm, method="zoa")
    zb = stability.lobes(stability.SpeedDependentFRF.constant(frf, [0.0, 30000.0]), cut, rpm, method="zoa")
    assert np.array_equal(za.axial_depth, zb.axial_depth)


def test_speed_dependent_uses_the_dynamics_of_each_rpm():
    # modes soften with speed: the lobes at each rpm equal the constant lobes of that rpm's modes
    slow = stability.ModalModel.uncoupled(x=[K_X])
    fast = stability.ModalModel.uncoupled(x=[(800.0, 0.015, 1.0e6)])
    sdf = stability.SpeedDependentFRF([0.0, 20000.0], np.linspace(1.0, 3000.0, 500),
                                      np.stack([slow.receptance(np.linspace(1.0, 3000.0, 500)),
                                                fast.receptance(np.linspace(1.0, 3000.0, 500))]),
                                      modal=(slow, fast))
    cut = _cut()
    lob = stability.lobes(sdf, cut, [5000.0, 15000.0], method="sd", depth_max=6e-3)
    for r, a in zip(lob.rpm, lob.axial_depth):
        ref = stability.critical_depth(sdf.modal_at(r), cut, rpm=r, method="sd", depth_max=6e-3)
        assert a == pytest.approx(ref, rel=2e-4)
    with pytest.raises(InputError, match="modal"):
        stability.lobes(stability.SpeedDependentFRF([0.0, 1.0], sdf.freq_hz, sdf.values), cut,
                        [5000.0], method="sd")


# ----------------------------------------------------------------------------- geometry
def test_variable_pitch_path_is_continuous_with_uniform_pitch():
    # tooth-dependent delays, period of one revolution: a tiny pitch variation must give the
    # uniform-pitch result, and sd and fd must agree for a real variable-pitch cutter
    dyn = stability.ModalModel.uncoupled(x=[K_X], y=[K_X])
    uni = stability.critical_depth(dyn, _cut(0.5, flutes=2), rpm=12000.0, depth_max=0.02)
    near = _cut(0.5, flutes=2, pitch=(179.999, 180.001))
    assert near.tool.variable_pitch
    assert stability.critical_depth(dyn, near, rpm=12000.0, depth_max=0.02) == pytest.approx(uni, rel=1e-3)
    var = _cut(0.5, flutes=4, pitch=(70.0, 110.0, 70.0, 110.0))
    a_sd = stability.critical_depth(dyn, var, rpm=9000.0, method="sd", depth_max=0.02)
    a_fd = stability.critical_depth(dyn, var, rpm=9000.0, method="fd", depth_max=0.02)
    assert a_sd == pytest.approx(a_fd, rel=0.01)
    with pytest.raises(InputError, match="method"):
        stability.lobes(dyn, var, [9000.0], method="zoa")


def test_helix_flute_integral_matches_axial_slices():
    dyn = stability.ModalModel.uncoupled(x=[K_X], y=[K_X])
    cut = _cut(0.3, flutes=3, helix=30.0)
    dde = MillingDDE(dyn, cut, 11000.0, 40)
    depth = 4e-3
    w = dde.interval_average([depth])[0]                 # exact along the flute
    n_sl = 4000
    z = (np.arange(n_sl) + 0.5) * depth / n_sl           # midpoint axial slices
    t = np.arange(dde.m + 1) * dde.dt
    acc = np.zeros_like(w)
    eng = directional.EngagementIntegrals(cut.entry_angle, cut.exit_angle, 6e8, 2e8)
    for j, theta in enumerate(cut.tool.tooth_angles):
        phi = dde.omega * t[:, None] + theta - dde.kappa * z[None, :]
        g = eng.G(phi)                                   # (m+1, n_sl, 2, 2)
        acc[:, 0] += ((g[1:] - g[:-1]).sum(axis=1) * depth / n_sl) / (dde.omega * dde.dt)
    assert np.allclose(w, acc, rtol=1e-5, atol=1e-6 * abs(w).max())
    a_sd = stability.critical_depth(dyn, cut, rpm=11000.0, method="sd", depth_max=0.02)
    a_fd = stability.critical_depth(dyn, cut, rpm=11000.0, method="fd", depth_max=0.02)
    assert a_sd == pytest.approx(a_fd, rel=0.01)


def test_directional_coefficients_altintas_budak():
    # Altintas & Budak (1995) eq. (9), closed form of the average directional coefficients
    def closed(p0, p1, kr):
        f = lambda p: 0.5 * np.array([  # noqa: E731
            [np.cos(2 * p) - 2 * kr * p + kr * np.sin(2 * p), -np.sin(2 * p) - 2 * p + kr * np.cos(2 * p)],
            [-np.sin(2 * p) + 2 * p + kr * np.cos(2 * p), -np.cos(2 * p) - 2 * kr * p - kr * np.sin(2 * p)]])
        return f(p1) - f(p0)
    for cut in (_cut(0.1), _cut(0.5, direction="up"), _cut(1.0)):
        got = directional.alpha_matrix(cut.entry_angle, cut.exit_angle, 0.3)
        assert np.allclose(got, closed(cut.entry_angle, cut.exit_angle, 0.3), atol=1e-13)


def test_mean_milling_forces_match_closed_form():
    # Altintas, Manufacturing Automation (2nd ed. 2012), sec. 2.4: average forces per tooth period of a
    # straight-fluted cutter with the linear edge-force model
    k = tooling.CuttingCoefficients(ktc=796e6, krc=168.8e6, kte=27.7e3, kre=43.2e3)
    tool = tooling.EndMill(diameter=0.02, flutes=3)
    cut = stability.Cut(tool=tool, coefficients=k, radial_immersion=0.4, direction="up")
    c, a, n = 1e-4, 2e-3, 3
    forces = directional.cutting_forces(cut, c, a, phi=np.linspace(0, 2 * np.pi, 200000, endpoint=False))
    p0, p1 = cut.entry_angle, cut.exit_angle
    fx = lambda p: (n * a * c / (8 * np.pi)) * (k.ktc * np.cos(2 * p) - k.krc * (2 * p - np.sin(2 * p))) \
        + (n * a / (2 * np.pi)) * (-k.kte * np.sin(p) + k.kre * np.cos(p))  # noqa: E731
    fy = lambda p: (n * a * c / (8 * np.pi)) * (k.ktc * (2 * p - np.sin(2 * p)) + k.krc * np.cos(2 * p)) \
        - (n * a / (2 * np.pi)) * (k.kte * np.cos(p) + k.kre * np.sin(p))  # noqa: E731
    assert forces["fx"].mean() == pytest.approx(fx(p1) - fx(p0), rel=1e-4)
    assert forces["fy"].mean() == pytest.approx(fy(p1) - fy(p0), rel=1e-4)


# ----------------------------------------------------------------------------- orthogonal
def test_orthogonal_cutting_minimum_depth_and_sd_of_the_delay_equation():
    dyn = stability.ModalModel.uncoupled(x=[K_X])
    kf = 6e8
    f_n, zeta, k = K_X
    # single mode: min Re G = -1 / (4 k zeta (1 + zeta)), so a_min = 2 k zeta (1 + zeta) / kf
    assert orthogonal_minimum_depth(dyn, kf) == pytest.approx(2 * k * zeta * (1 + zeta) / kf, rel=1e-4)
    rpm = np.linspace(10000.0, 60000.0, 3000)
    lob = orthogonal_lobes(dyn, kf, rpm)
    assert lob.axial_depth.min() == pytest.approx(orthogonal_minimum_depth(dyn, kf), rel=2e-3)
    # the autonomous DDE m x'' + c x' + k x = -kf a (x - x(t - T)) by semi-discretization
    mass, damp = dyn.mass[0], dyn.damping[0]
    for r in (12000.0, 30000.0):
        a_an = orthogonal_lobes(dyn, kf, [r]).axial_depth[0]
        period, steps = 60.0 / r, 400

        def rho(a):
            big_a = np.array([[0.0, 1.0], [-(k + kf * a) / mass, -damp / mass]])
            big_b = np.array([[0.0], [kf * a / mass]])
            phi = sd.dde_transition(np.repeat(big_a[None], steps, 0), np.repeat(big_b[None, None], steps, 0),
                                    [period], period / steps, cd=[[1.0, 0.0]])
            return max(abs(np.linalg.eigvals(phi)))
        assert rho(0.99 * a_an) < 1.0 < rho(1.01 * a_an)


# ----------------------------------------------------------------------------- bad input
def test_bad_input_names_the_field():
    dyn = stability.ModalModel.uncoupled(x=[K_X])
    cut = _cut()
    tool = cut.tool
    coef = cut.coefficients
    cases = [
        (lambda: stability.Cut(tool=tool, coefficients=coef, radial_depth=0.03), "radial_depth"),
        (lambda: tooling.EndMill(diameter=0.02, flutes=0), "flutes"),
        (lambda: tooling.CuttingCoefficients(ktc=6e8, krc=-2e8), "krc"),
        (lambda: stability.FRFMatrix([1.0, 3.0, 2.0], xx=[1, 1, 1]), "freq_hz"),
        (lambda: stability.FRFMatrix([1.0, np.inf], xx=[1, 1]), "freq_hz"),
        (lambda: stability.critical_depth(dyn, cut, rpm=0.0), "rpm"),
        (lambda: stability.lobes(dyn, cut, [1000.0, -5.0]), "rpm"),
        (lambda: stability.lobes(dyn, cut, [1000.0], depth_max=0.0), "depth_max"),
        (lambda: stability.critical_depth(dyn, cut, rpm=1e4, depth_max=-1e-3), "depth_max"),
        (lambda: stability.lobes(dyn, cut, [1000.0], method="xyz"), "method"),
        (lambda: stability.stability_map(dyn, cut, [1e4], [0.0, 1e-3]), "depth"),
        (lambda: stability.lobes(dyn.frf(np.linspace(1, 2000, 100)), cut, [1e4], method="sd"), "dyn"),
    ]
    for fn, field in cases:
        with pytest.raises(InputError) as err:
            fn()
        assert err.value.field == field


def test_frf_band_warning_and_error():
    dyn = stability.ModalModel.uncoupled(x=[K_X])
    cut = _cut(1.0, flutes=4)
    # an FRF that stops just above the resonance misses the chatter band above it
    short = dyn.frf(np.linspace(10.0, 935.0, 2000))
    with pytest.warns(ChatterkitWarning, match=r"missing band > 935 Hz"):
        stability.lobes(short, cut, np.linspace(5000, 20000, 50), method="zoa")
    # below resonance only: the oriented FRF never allows chatter, nothing usable remains
    low = dyn.frf(np.linspace(10.0, 600.0, 500))
    with pytest.raises(InputError) as err:
        stability.lobes(low, cut, np.linspace(5000, 20000, 50), method="zoa")
    assert err.value.field == "freq_hz"
    # a wide FRF gives no warning
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error", ChatterkitWarning)
        stability.lobes(dyn.frf(np.linspace(1.0, 3000.0, 4000)), cut, np.linspace(5000, 20000, 50),
                        method="zoa")


# ----------------------------------------------------------------------------- results
def test_results_frames_and_plots():
    import matplotlib
    matplotlib.use("Agg")
    dyn = stability.ModalModel.uncoupled(x=[K_X])
    cut = _cut()
    lob = stability.lobes(dyn, cut, np.linspace(9000, 11000, 6), method="sd", depth_max=4e-3)
    assert len(lob.crossings_frame()) == sum(c.size for c in lob.crossings)
    assert lob.plot()
    smap = stability.stability_map(dyn, cut, [9000.0, 10000.0, 11000.0], np.linspace(1e-4, 4e-3, 5))
    assert smap.to_frame().shape == (15, 4)
    assert np.array_equal(smap.stable, smap.spectral_radius < 1)
    assert smap.plot()
    with pytest.raises(InputError):
        lob.is_stable(20000.0, 1e-3)


def test_material_library_entries_carry_sources():
    lib = tooling.material_library
    # Chinese J. Mech. Eng. 34 (2021), Table 5: Al7075-T6 Ktc 767.01 N/mm^2, Krc 168.8 N/mm^2,
    # Kte 27.7 N/mm; Altintas & Budak (1995): Kt = 796 MPa, Kr = 0.212
    m = tooling.workpiece_material("AL7075-T6")
    assert m.coefficients.ktc == pytest.approx(767.01e6) and m.coefficients.krc == pytest.approx(168.8e6)
    assert m.coefficients.kte == pytest.approx(27.7e3)
    ab = lib["al7075-t6 (altintas-budak 1995)"].coefficients
    assert ab.kr_ratio == pytest.approx(0.212)
    for entry in lib.values():
        assert entry.source and entry.coefficients.ktc > 0
    with pytest.raises(InputError):
        tooling.workpiece_material("unobtainium")
    # a library entry drives the stability methods directly
    cut = stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=2),
                        coefficients=lib["insperger-stepan benchmark"].coefficients, radial_immersion=0.1)
    dyn = stability.ModalModel.uncoupled(x=[K_X])
    assert stability.critical_depth(dyn, cut, rpm=15000.0) == pytest.approx(4.346e-3, rel=0.01)
