"""The fast paths of issue 17 against independent references.

- Modes and Campbell diagrams on incomplete bases (models above ``DENSE_DOF_LIMIT``) against a
  complete solve of the full first-order problem, assembled here with dense numpy (independent
  of the reduction code), on a slender rotor with discrete bearing dampers: the case where the
  former default basis (undamped modes only) was 2e-5 off in damping ratio.
- The warm-started undamped modes of a speed sweep against a fresh eigen-solve, and the
  speed-dependent FRFs of the warm path against the direct path (every speed solved anew).
"""

import numpy as np
import pytest
import scipy.linalg as sla

import spindle_dyn as sd
from spindle_dyn.rotor import modal

STEEL = sd.Material(E=211e9, nu=0.3, rho=7810.0)


def slender_rotor():
    """1.5 m x 30 mm shaft, 30 elements (155 DOFs), two disks, orthotropic bearings with dampers."""
    shaft = sd.Shaft(sections=[(1.5, 0.03, 0.0)], material=STEEL, max_element_length=1.5 / 30)
    disks = [sd.Disk(x=0.5, mass=8.0, Id=0.02, Ip=0.04), sd.Disk(x=1.0, mass=12.0, Id=0.05, Ip=0.1)]
    bearings = [sd.LinearBearing(x=0.0, kyy=5e6, kzz=7e6, cyy=800.0, czz=900.0, kxx=1e7),
                sd.LinearBearing(x=1.5, kyy=5e6, kzz=7e6, cyy=800.0, czz=900.0)]
    return sd.Rotor(shaft, disks=disks, bearings=bearings)


def complete_modes(system, n):
    """Lowest n oscillatory roots of the full first-order problem (dense, no reduction)."""
    M, K = system.M.toarray(), system.K.toarray()
    D = (system.C + system.omega * system.G).toarray()
    N = M.shape[0]
    A = np.zeros((2 * N, 2 * N))
    A[:N, N:] = np.eye(N)
    A[N:, :N] = -np.linalg.solve(M, K)
    A[N:, N:] = -np.linalg.solve(M, D)
    lam = sla.eigvals(A)
    lam = lam[(lam.imag > 1e-6 * np.abs(lam)) & (np.abs(lam) > 1.0)]
    lam = lam[np.argsort(lam.imag)][:n]
    return lam.imag / (2 * np.pi), -lam.real / np.abs(lam)


@pytest.fixture(scope="module")
def rotor():
    return slender_rotor()


def test_default_modes_match_complete_solve(rotor):
    assert rotor.n_dof == 155 > modal.DENSE_DOF_LIMIT
    f_ref, z_ref = complete_modes(rotor.matrices(3000.0), 8)
    m = rotor.modes(rpm=3000.0, n=8)
    assert np.max(np.abs(m.freq_hz / f_ref - 1.0)) < 1e-6          # issue 17: within 1e-6
    assert np.max(np.abs(m.damping_ratio - z_ref)) < 1e-6
    # the plain truncated basis of release 0.2 misses the damper coupling: the check must matter
    old = rotor.modes(rpm=3000.0, n=8, n_basis=modal.default_basis_size(rotor.n_dof, 8))
    assert np.max(np.abs(old.damping_ratio - z_ref)) > 1e-6


def test_campbell_matches_complete_basis(rotor):
    rpm = np.linspace(0.0, 3000.0, 7)
    fast = rotor.campbell(rpm, 8)
    full = rotor.campbell(rpm, 8, n_basis=rotor.n_dof)
    assert np.max(np.abs(fast.freq_hz / full.freq_hz - 1.0)) < 1e-6
    assert np.max(np.abs(fast.damping_ratio - full.damping_ratio)) < 1e-6
    f_ref, z_ref = complete_modes(rotor.matrices(3000.0), 8)
    assert np.sort(fast.freq_hz[-1]) == pytest.approx(f_ref, rel=1e-6)


def test_modes_basis_residual_check_and_corrections(rotor):
    s = rotor.matrices(3000.0)
    basis = modal.modes_basis(s, 8)
    assert basis[1].shape[1] < rotor.n_dof                    # still a reduction
    red = modal.reduce(s, basis=basis)
    m = modal.modes_from_reduced(red, 8)
    checker = modal._ModeCheck(s, basis[0], basis[1])
    rho, _ = checker.corrections(s, red, m.eigenvalues, m.shapes)
    assert rho.max() <= modal.MODES_RESIDUAL_TOL
    # a plain undamped basis (the former default's kind) fails the same check
    start = modal.undamped_basis(s.M, s.K, 32) + (32,)
    red0 = modal.reduce(s, basis=start)
    m0 = modal.modes_from_reduced(red0, 8)
    rho0, _ = modal._ModeCheck(s, start[0], start[1]).corrections(s, red0, m0.eigenvalues, m0.shapes)
    assert rho0.max() > modal.MODES_RESIDUAL_TOL


def test_warm_basis_follows_a_stiffness_change_and_rejects_a_bad_start(rotor):
    s = rotor.matrices(0.0)
    w0, V0 = modal.undamped_basis(s.M, s.K, 28)
    # bearings 2 % stiffer: the modes of the old stiffness (16 checked + 12 guard modes, as a
    # spindle sweep carries them) start the new solve
    K1 = s.K.copy().tolil()
    for d in (rotor.dof(0.0, "y"), rotor.dof(1.5, "y"), rotor.dof(0.0, "z"), rotor.dof(1.5, "z")):
        K1[d, d] = K1[d, d] + 0.02 * 6e6
    K1 = K1.tocsr()
    w_ref, _ = modal.undamped_basis(s.M, K1, 20)
    found = modal.warm_basis(s.M, K1, V0, 16)
    assert found is not None
    w, V, res = found
    assert res <= modal.WARM_BASIS_TOL
    assert w[:16] == pytest.approx(w_ref[:16], rel=1e-9)
    assert np.allclose(V.T @ (s.M @ V), np.eye(V.shape[1]), atol=1e-10)
    bad = np.random.default_rng(1).standard_normal(V0.shape)
    bad /= np.sqrt(np.einsum("ij,ij->j", bad, s.M @ bad))
    assert modal.warm_basis(s.M, K1, bad, 16, max_steps=1) is None


def test_speed_frf_warm_path_matches_direct_path():
    sp = sd.examples.seed_spindle()
    rpm = np.linspace(0.0, 15000.0, 6)
    f = np.linspace(0.0, 5000.0, 300)
    warm = sp.speed_frf(rpm=rpm, freq_hz=f, preload=900.0, point="tool_tip")
    direct = sp.speed_frf(rpm=rpm, freq_hz=f, preload=900.0, point="tool_tip", reuse_basis=False)
    peak = np.max(np.abs(direct.values))
    # the default path reuses a checked reduced basis across speeds (issue 17, frf5): its
    # stated tolerance against the direct path is 1e-4 of the peak receptance (REUSE_TOL on the
    # residuals in the full model); natural frequencies then agree to about 1e-7 here
    assert np.max(np.abs(warm.values - direct.values)) < 1e-4 * peak
    for a, b in zip(warm.modal, direct.modal):
        assert a.freq_hz == pytest.approx(b.freq_hz, rel=1e-5)
        assert a.damping_ratio == pytest.approx(b.damping_ratio, rel=1e-3)
            # the fit may share the flexibility of a degenerate pair differently: compare the models
        ha, hb = a.receptance(f), b.receptance(f)
        assert np.max(np.abs(ha - hb)) < 1e-4 * np.max(np.abs(hb))


def test_static_tangent_kept_from_the_solve_matches_reassembly_and_finite_differences():
    # the operating point keeps the tangent of the evaluation at the solution, assembled in a
    # fixed sparsity pattern; references: the model's own sparse sum K0 + K_bearings at the
    # same state, and central differences of the residual (independent of any tangent code)
    sp = sd.examples.seed_spindle()
    op = sp.operating_point(rpm=9000.0, preload=900.0, loads={"tool_tip": (150.0, -80.0, 40.0)})
    m = op.model
    _, K_ref, _ = m.residual(op.q, op.K0, op.F, op.rpm, sp.switches, guesses=op.states)
    K = op.tangent
    assert abs(K - K_ref).max() <= 1e-10 * abs(K_ref).max()
    b = m.bearings[0]
    for j in (int(b.inner_dofs[0]), int(b.inner_dofs[1]), int(b.inner_dofs[3])):
        h = 1e-9 if m.assembly.node_dof[j] < 3 else 1e-8      # m, rad
        e = np.zeros(m.n_dof)
        e[j] = h
        rp = m.residual(op.q + e, op.K0, op.F, op.rpm, sp.switches, guesses=op.states, tangent=False)[0]
        rm = m.residual(op.q - e, op.K0, op.F, op.rpm, sp.switches, guesses=op.states, tangent=False)[0]
        fd = (rp - rm) / (2 * h)
        col = K[:, j].toarray().ravel()
        assert np.max(np.abs(col - fd)) < 1e-5 * np.max(np.abs(col))


def test_campbell_at_solved_points_equals_campbell():
    # the report solves the statics at the Campbell speeds once and passes them on
    from spindle_dyn.spindle.sweeps import campbell_at

    sp = sd.examples.seed_spindle()
    rpm = np.array([0.0, 7500.0, 15000.0])
    ref = sp.campbell(rpm=rpm, preload=900.0, n=6, kind="lateral")
    ops, op = [], None
    for r in rpm:
        op = sp.operating_point(rpm=float(r), preload=900.0, guess=op)
        ops.append(op)
    got = campbell_at(ops, n=6, kind="lateral")
    np.testing.assert_allclose(got.freq_hz, ref.freq_hz, rtol=1e-10)
    np.testing.assert_allclose(got.damping_ratio, ref.damping_ratio, rtol=1e-8, atol=1e-12)
    assert (got.whirl == ref.whirl).all()
    with pytest.raises(sd.InputError, match="operating_points"):
        campbell_at(ops[::-1], n=6)


def test_sweep_predictor_gives_the_cold_solution_with_fewer_iterations():
    # the speed sweeps start each speed's Newton solve from the displacements extrapolated
    # from the two previous speeds; reference: the same speed solved cold (axial preload guess)
    from spindle_dyn.spindle import sweeps

    sp = sd.examples.seed_spindle()
    loads = {"tool_tip": (120.0, 60.0, -30.0)}
    o1 = sp.operating_point(rpm=6000.0, preload=900.0, loads=loads)
    o2 = sp.operating_point(rpm=6500.0, preload=900.0, loads=loads, guess=o1)
    pred = sweeps._predicted(o1, o2, 7000.0)
    assert isinstance(pred, sweeps._Guess)
    warm = sp.operating_point(rpm=7000.0, preload=900.0, loads=loads, guess=o2)
    fast = sp.operating_point(rpm=7000.0, preload=900.0, loads=loads, guess=pred)
    cold = sp.operating_point(rpm=7000.0, preload=900.0, loads=loads)
    scale = np.max(np.abs(cold.q))
    assert np.max(np.abs(fast.q - cold.q)) < 1e-7 * scale
    assert np.max(np.abs(fast.q - warm.q)) < 1e-7 * scale
    assert fast.report.iterations <= warm.report.iterations
    k_fast = fast.bearings["k_radial"].to_numpy()
    np.testing.assert_allclose(k_fast, cold.bearings["k_radial"].to_numpy(), rtol=1e-6)
    # no extrapolation backwards, across models or from a single speed
    assert sweeps._predicted(None, o2, 7000.0) is o2
    assert sweeps._predicted(o2, o1, 7000.0) is o1
