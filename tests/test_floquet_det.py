"""The determinant method for low-speed lobes (stability.floquet_det, issue 12).

Second method inside the project: at equal steps it must give the boundary of the dense sd
engine (same discrete map), and its characteristic function must be det(I - z Phi) of the
dense period map."""

import numpy as np
import pytest

import stability
import tooling
from stability import _floquet_kernels as fk
from stability import _lobe_kernels as kernels
from stability import floquet_det as fd
from stability.milling_dde import MillingDDE
from stability.sd import milling_transition as sd_transition
from stability.lobes import physics_steps
from stability.zoa import absolute_minimum_depth

# Issue 12, case 1: 1-DOF slot, 2 flutes, one 700 Hz mode (k = 3e6 N/m, zeta = 0.015),
# ktc = 7e8, krc = 2.1e8 N/m^2; at 800 rpm the converged critical depth is 0.985 mm (issue 12
# text, checked there against Insperger's SD and Ding's FD codes; perf3 measured 0.9852 mm).
CASE1_CONVERGED = 0.985e-3
# Case 2: 2-DOF, x 600 Hz / 0.03 / 5e6 N/m, y 800 Hz / 0.02 / 8e6 N/m, 1 flute, a_e/D 0.5 down,
# 800 rpm: converged "about 5.0 mm" (issue 12 text).
CASE2_CONVERGED = 5.0e-3


def _coef():
    return tooling.CuttingCoefficients(ktc=7e8, krc=2.1e8)


CASE1 = (stability.ModalModel.uncoupled(x=[(700.0, 0.015, 3e6)], y=[]),
         stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=2), coefficients=_coef(),
                       radial_immersion=1.0, direction="down"))
CASE2 = (stability.ModalModel.uncoupled(x=[(600.0, 0.03, 5e6)], y=[(800.0, 0.02, 8e6)]),
         stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=1), coefficients=_coef(),
                       radial_immersion=0.5, direction="down"))
# 2 flutes, a_e/D 0.1 down: the Insperger & Stepan (2004) 1-DOF benchmark cut
LOW_IMM = (stability.ModalModel.uncoupled(x=[(922.0, 0.011, 1.34005e6)], y=[]),
           stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=2),
                         coefficients=tooling.CuttingCoefficients(ktc=6e8, krc=2e8),
                         radial_immersion=0.1, direction="down"))


def _maps(dyn, cut, rpm, m, depth):
    dde = MillingDDE(dyn, cut, rpm, m)
    a, b, cutting = dde.sd_blocks([depth])
    phi0, c0, c1 = kernels.sd_step_maps(a, b, dde.delta, dde.dt, cutting)
    free = kernels.sd_phis(dde.a_free, dde.dt)[0]
    raw = (phi0[0], np.ascontiguousarray(c0[0, :, 0]), np.ascontiguousarray(c1[0, :, 0]),
           cutting[0].copy(), free, dde.cd)
    return dde, raw


@pytest.mark.parametrize("case,rpm,m,depth", [(CASE2, 2000.0, 40, 3e-3), (CASE1, 900.0, 50, 1e-3),
                                              (LOW_IMM, 6000.0, 40, 2e-3)])
def test_characteristic_function_is_det_of_dense_map(case, rpm, m, depth):
    """h(z) = det(I - z Phi) of the engine's sd period map, h'/h by the exact derivative;
    numba kernels equal their numpy twins."""
    dde, raw = _maps(*case, rpm, m, depth)
    phi = sd_transition(dde, [depth])[0]
    ev = np.linalg.eigvals(phi)
    folded = fk.fold_free_steps(*raw)
    twin = fk.fold_free_steps_numpy(*raw)
    for x, y in zip(folded, twin):
        np.testing.assert_allclose(x, y, rtol=1e-12, atol=1e-14)
    z = np.array([0.3 + 0.2j, -0.7 + 0.1j, 1.1j, np.exp(0.4j), -1.0])
    la, ph, dl = fk.char_log(*folded[:4], dde.cd, folded[4], z)
    la2, ph2, dl2 = fk.char_log_numpy(*folded[:4], dde.cd, folded[4], z)
    ref = np.array([np.prod(1.0 - zz * ev) for zz in z])
    np.testing.assert_allclose(np.exp(la) * ph, ref, rtol=1e-9)
    np.testing.assert_allclose(np.exp(la2) * ph2, ref, rtol=1e-9)
    dref = np.array([np.sum(-ev / (1.0 - zz * ev)) for zz in z])
    np.testing.assert_allclose(dl, dref, rtol=1e-8)
    np.testing.assert_allclose(dl2, dref, rtol=1e-8)
    # the leading multiplier is a zero of h
    mu = ev[np.argmax(np.abs(ev))]
    assert abs(np.exp(fk.char_log(*folded[:4], dde.cd, folded[4], np.array([1.0 / mu]))[0][0])) < 1e-10


def test_orbit_is_floquet_solution():
    """The orbit kernel at a zero of h closes: x_m = mu x_0."""
    dyn, cut = CASE1
    prob = fd._DetSpeed(dyn, cut, 900.0, 50)
    depth = 1.5e-3
    n, dips = prob.count(depth)
    z = prob.near_zeros(depth, dips)[0]
    _, (phi0, c0, c1, cutting) = prob.maps(depth)
    d = prob.dde.d
    cols = np.stack([fk.orbit(phi0, c0, c1, cutting, prob.free, prob.dde.cd, complex(z),
                              np.eye(d)[j].astype(complex))[-1] for j in range(d)], axis=1)
    _, s, vh = np.linalg.svd(np.eye(d) - z * cols)
    x0 = vh[-1].conj()
    xs = fk.orbit(phi0, c0, c1, cutting, prob.free, prob.dde.cd, complex(z), x0)
    assert s[-1] < 1e-9 * s[0]
    np.testing.assert_allclose(xs[-1], x0 / z, rtol=1e-8, atol=1e-12)


@pytest.mark.parametrize("case,rpm,m", [(CASE2, 2000.0, 40), (CASE1, 800.0, 120)])
def test_count_is_number_of_dense_multipliers_outside(case, rpm, m):
    """The winding number equals the count of dense eigenvalues with |mu| > 1 at every depth
    (stable, just unstable, deep in the unstable range)."""
    dyn, cut = case
    dde = MillingDDE(dyn, cut, rpm, m)
    prob = fd._DetSpeed(dyn, cut, rpm, m)
    top = 10.0 * absolute_minimum_depth(dyn, cut)
    for depth in np.geomspace(top / 100.0, top, 9):
        ev = np.linalg.eigvals(sd_transition(dde, [depth])[0])
        n, _ = prob.count(depth)
        if n is None:           # unresolved deep in the unstable range: never for a stable map
            assert np.sum(np.abs(ev) > 1.0) > 0
            continue
        assert n == int(np.sum(np.abs(ev) > 1.0)), depth


@pytest.mark.parametrize("case,rpm,m", [(CASE1, 800.0, 60), (CASE1, 3000.0, 40), (CASE2, 2000.0, 40),
                                        (LOW_IMM, 6000.0, 40)])
def test_equal_steps_equal_boundary(case, rpm, m):
    """At equal steps the critical depth is the dense sd engine's to 1e-6 (same map), with the
    same kind and chatter frequency."""
    dyn, cut = case
    top = 10.0 * absolute_minimum_depth(dyn, cut)
    det = fd.det_lobes([dyn], cut, [rpm], [m], top, rtol_depth=None, xtol=1e-10)
    ref = stability.lobes(dyn, cut, [rpm], method="sd", steps=m, rtol_depth=None, rtol=1e-10,
                          depth_max=top)
    assert det.axial_depth[0] == pytest.approx(ref.axial_depth[0], rel=1e-6)
    assert det.kind[0] == ref.kind[0]
    assert det.chatter_freq_hz[0] == pytest.approx(ref.chatter_freq_hz[0], rel=1e-6)


def test_flip_island_below_hopf_is_found():
    """Case 2 at 3000 rpm, 40 steps: a flip lobe (mu = -1) from 9.33 mm to 11.03 mm lies below
    the Hopf onset at 11.72 mm. The determinant method returns all three crossings, checked
    against the dense eigenvalues of the same map on either side of each (the dense engine's
    16-point depth scan at equal steps steps over the flip island)."""
    dyn, cut = CASE2
    top = 10.0 * absolute_minimum_depth(dyn, cut)
    det = fd.det_lobes([dyn], cut, [3000.0], [40], top, rtol_depth=None, xtol=1e-9)
    cr = det.crossings[0]
    assert cr.size == 3
    assert det.crossing_kinds[0] == ("flip", "flip", "hopf")
    assert cr[0] == pytest.approx(9.3296e-3, rel=1e-4)
    dde = MillingDDE(dyn, cut, 3000.0, 40)
    for k, a in enumerate(cr):
        below, above = (np.max(np.abs(np.linalg.eigvals(sd_transition(dde, [a * f])[0])))
                        for f in (1.0 - 1e-5, 1.0 + 1e-5))
        if k % 2 == 0:
            assert below < 1.0 < above
        else:
            assert above < 1.0 < below
    # the flip chatter frequency is an odd multiple of half the tooth passing frequency
    f_tooth = 3000.0 / 60.0
    assert (det.crossing_freq_hz[0][0] / (0.5 * f_tooth)) % 2.0 == pytest.approx(1.0, abs=1e-9)


def test_converged_case1_800rpm():
    """Issue 12 case 1 at 800 rpm through method='auto' (the determinant method): 0.985 mm
    within 1 %, with depth_error within the 1 % tolerance."""
    dyn, cut = CASE1
    lob = stability.lobes(dyn, cut, [800.0])
    assert lob.axial_depth[0] == pytest.approx(CASE1_CONVERGED, rel=0.01)
    assert 0.0 < lob.depth_error[0] <= 0.01 * lob.axial_depth[0]
    assert lob.kind[0] == "hopf" and lob.method == "sd"


def test_converged_case2_800rpm():
    """Issue 12 case 2 at 800 rpm by the determinant method with the sd ladder: about 5.0 mm
    (the old default reported stable to 48 mm). (``method='auto'`` keeps the dense engine for
    this two-mode model: see ``lobes.LOW_SPEED_MAX_STATES``.)"""
    dyn, cut = CASE2
    top = 10.0 * absolute_minimum_depth(dyn, cut)
    lob = fd.det_lobes([dyn], cut, [800.0], [physics_steps(dyn, cut, 800.0)], top,
                       xtol=float(np.log1p(5e-4)))
    assert lob.axial_depth[0] == pytest.approx(CASE2_CONVERGED, rel=0.015)
    assert 0.0 < lob.depth_error[0] <= 0.01 * lob.axial_depth[0]


def test_auto_dispatch(monkeypatch):
    """method='auto' takes the determinant method for the one-mode low-speed case only; the
    explicit 'sd' and variable pitch keep the dense engine."""
    calls = []
    real = fd.det_lobes

    def spy(models, *args, **kwargs):
        calls.append(len(models))
        return real(models, *args, **kwargs)

    monkeypatch.setattr(fd, "det_lobes", spy)
    lob = stability.lobes(*CASE1, [800.0, 10000.0], rtol_depth=None)
    assert calls == [1]                         # 800 rpm only (10,000 rpm: 2.1 cycles)
    ref = stability.lobes(*CASE1, [800.0], method="sd", rtol_depth=None)   # 210 steps both
    assert lob.axial_depth[0] == pytest.approx(ref.axial_depth[0], rel=2e-4)
    stability.lobes(*CASE2, [800.0], rtol_depth=None)
    assert calls == [1]
    assert not fd.covers(stability.Cut(
        tool=tooling.EndMill(diameter=0.02, flutes=2, pitch_deg=[170.0, 190.0]),
        coefficients=_coef(), radial_immersion=0.5))


def test_covers_and_merge():
    """Variable pitch is not covered (auto keeps the dense engine); merge keeps the order."""
    vp = stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=4, pitch_deg=[80, 100, 80, 100]),
                       coefficients=_coef(), radial_immersion=0.5)
    assert not fd.covers(vp)
    assert fd.covers(CASE1[1])
    # only what the tests above check against the dense engine: no helix, no process damping,
    # no ball/bull-nose/indexable cutter (auto keeps the dense engine for them)
    coef = _coef()
    assert not fd.covers(stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=2, helix_deg=30.0),
                                       coefficients=coef, radial_immersion=0.5))
    assert not fd.covers(stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=2), coefficients=coef,
                                       radial_immersion=0.5, process_damping=4e13))
    assert not fd.covers(stability.Cut(tool=tooling.BallEndMill(diameter=0.02, flutes=2), coefficients=coef,
                                       radial_immersion=0.5))
    dyn, cut = CASE1
    top = 10.0 * absolute_minimum_depth(dyn, cut)
    a = fd.det_lobes([dyn, dyn], cut, [900.0, 1100.0], [50, 50], top, rtol_depth=None)
    b = fd.det_lobes([dyn], cut, [1000.0], [50], top, rtol_depth=None)
    m = fd.merge_lobes(np.array([900.0, 1000.0, 1100.0]), np.array([True, False, True]), a, b)
    np.testing.assert_array_equal(m.axial_depth, [a.axial_depth[0], b.axial_depth[0], a.axial_depth[1]])
    assert m.crossings[1][0] == b.crossings[0][0]


def test_finer_level_lobe_switch():
    """Case 1 at 3530.15 rpm: at the first resolution (48 steps) the critical crossing is one
    lobe (5.48 mm), at 96 steps another lobe crosses lower (4.38 mm). The ladder must certify
    the polished crossing by counts below it and rescan: 3.8046 mm, the dense engine's
    converged value at this speed (cde6696, bench_lobe_speed case1, 200 speeds)."""
    dyn, cut = CASE1
    rpm = np.linspace(500.0, 5000.0, 200)[134]
    lob = stability.lobes(dyn, cut, [rpm])
    assert lob.axial_depth[0] == pytest.approx(3.8045676e-3, rel=2e-3)


def test_dense_fixed_steps_scan_finds_flip_island():
    """Case 2 at 3000 rpm, fixed 40 steps: the dense engine's 16-depth scan has the flip
    branch dominant at 8.29 mm (stable) and the Hopf branch at 11.80 mm (unstable); in between
    lie three crossings (flip 9.33 mm up, flip 11.03 mm down, Hopf 11.72 mm up). The scan
    subdivides a sign change where the dominant kind changes, so the fixed-steps lobe is the
    flip onset (it reported the Hopf onset 11.72 mm before, 26 % optimistic). Reference: the
    determinant method on the same discrete map (xtol 1e-9) and the dense eigenvalues on
    either side of each crossing (test_flip_island_below_hopf_is_found)."""
    dyn, cut = CASE2
    top = 10.0 * absolute_minimum_depth(dyn, cut)
    det = fd.det_lobes([dyn], cut, [3000.0], [40], top, rtol_depth=None, xtol=1e-9)
    lob = stability.lobes(dyn, cut, [3000.0], steps=40, rtol_depth=None, rtol=1e-9, depth_max=top)
    np.testing.assert_allclose(lob.crossings[0], det.crossings[0], rtol=1e-6)
    assert lob.kind[0] == "flip"
    assert lob.axial_depth[0] == pytest.approx(9.3296e-3, rel=1e-4)
    # through the rpm continuation of a fixed-steps sweep too (3000 rpm between scanned speeds)
    sweep = stability.lobes(dyn, cut, [2990.0, 3000.0, 3010.0], steps=40, rtol_depth=None,
                            depth_max=top)
    assert sweep.axial_depth[1] == pytest.approx(9.3296e-3, rel=1e-3)
    assert sweep.kind[1] == "flip"


def test_det_continuation_certifies_below_tracked_crossing():
    """The same flip lobe through the determinant method's rpm continuation: 3000 rpm is
    continued from 2990 rpm (one Hopf crossing, 11.17 mm), whose tracked Hopf onset at 3000 rpm
    is 11.72 mm; the count certificate below it (lobes._continue_roots checks the same point)
    finds the flip lobe and the speed is scanned: 9.3296 mm flip, as the single-speed scan
    (test_flip_island_below_hopf_is_found)."""
    dyn, cut = CASE2
    top = 10.0 * absolute_minimum_depth(dyn, cut)
    det = fd.det_lobes([dyn] * 3, cut, [2990.0, 3000.0, 3010.0], [40] * 3, top, rtol_depth=None,
                       xtol=1e-9)
    assert det.axial_depth[1] == pytest.approx(9.3296e-3, rel=1e-4)
    assert det.kind[1] == "flip"


# Converged references at more speeds: the dense sd engine at fixed 512, 1024 and 2048 steps
# per tooth period (lobes(method='sd', steps=m, rtol_depth=None, rtol=1e-7), this branch),
# observed order log2 of the ratio of successive differences 2.00-2.05, and Richardson
# extrapolation with order 2 from 1024 and 2048 steps, a2048 + (a2048 - a1024) / 3. The
# 1024/2048-step depths (mm): case 1 800 rpm 0.987861/0.985869, 2000 rpm 1.020524/1.020180,
# 4000 rpm 2.872018/2.871478; case 2 800 rpm 5.075171/5.032783, 2000 rpm 4.331870/4.326986,
# 3000 rpm 5.612350/5.608948.
CONVERGED = [(CASE1, 800.0, 0.985205e-3), (CASE1, 2000.0, 1.020065e-3), (CASE1, 4000.0, 2.871298e-3),
             (CASE2, 800.0, 5.01865e-3), (CASE2, 2000.0, 4.325357e-3), (CASE2, 3000.0, 5.607813e-3)]


@pytest.mark.parametrize("case,rpm,ref", CONVERGED[1:3] + CONVERGED[4:])
def test_auto_within_tolerance_of_converged(case, rpm, ref):
    """method='auto' (the determinant method for case 1, the dense engine for case 2) within
    rtol_depth = 1 % of the converged depth, and its depth_error covers the actual error (the
    Richardson estimate of the ladder, 1.5x margin for the conservative value)."""
    lob = stability.lobes(*case, [rpm])
    assert lob.axial_depth[0] == pytest.approx(ref, rel=0.01)
    assert abs(lob.axial_depth[0] - ref) <= 1.5 * lob.depth_error[0] + 1e-4 * ref
