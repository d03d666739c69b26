"""The damped Newton solver and the continuation helper (spindle_dyn.solvers).

Sources of reference numbers:
- Analytic roots: x^2 + y^2 = 4, x y = 1 has the root x = (sqrt 6 + sqrt 2)/2,
  y = (sqrt 6 - sqrt 2)/2 (x^2 = 2 + sqrt 3, y^2 = 2 - sqrt 3); x^3 + x = 100 has one real root,
  Cardano's formula cbrt(50 + q) + cbrt(50 - q), q = sqrt(2500 + 1/27).
- Newton's method converges quadratically near a simple root (Dennis & Schnabel 1996, *Numerical
  Methods for Unconstrained Optimization and Nonlinear Equations*, SIAM, Thm. 5.2.1); for
  f(x) = x^2 - 2 the error obeys exactly e_{k+1} = e_k^2 / (2 x_k) (algebra of the update).
- Plain Newton on arctan(x) diverges from |x0| > x_c, where 2 x_c = (1 + x_c^2) arctan(x_c),
  x_c = 1.39174520027 (solved here by brentq); the example that opens ch. 8 (global convergence,
  the Armijo rule) of Kelley (1995), *Iterative Methods for Linear and Nonlinear Equations*, SIAM.
- 1-D Bratu problem u'' + e^u = 0, u(0) = u(1) = 0: exact solution
  u = -2 ln(cosh((x - 1/2) theta/2) / cosh(theta/4)) with theta = sqrt(2) cosh(theta/4)
  (lower branch, theta = 1.5171646); e.g. Boyd (2011), Appl. Math. Comput. 217:5553. Its
  three-point finite differences are second-order accurate.
- scipy.optimize.root (MINPACK hybrd) as an independent solver.
- Iteration counts marked "our own numbers" are regression pins.
"""

import dataclasses
import doctest
import re

import numpy as np
import pytest
import scipy.sparse as sp
from scipy import optimize

import spindle_dyn.solvers as solvers
from chatterkit.errors import ConvergenceError, InputError
from spindle_dyn.solvers import ContinuationReport, NewtonReport, continuation, newton
from spindle_dyn.spindle.statics import solve_at, solve_static

ROOT_2X2 = np.array([(np.sqrt(6.0) + np.sqrt(2.0)) / 2, (np.sqrt(6.0) - np.sqrt(2.0)) / 2])
CARDANO = (np.cbrt(50.0 + np.sqrt(2500.0 + 1.0 / 27.0)) + np.cbrt(50.0 - np.sqrt(2500.0 + 1.0 / 27.0)))


def circle_hyperbola(v):
    x, y = v
    return np.array([x * x + y * y - 4.0, x * y - 1.0]), np.array([[2 * x, 2 * y], [y, x]])


def arctan_x(v):
    return np.arctan(v), np.diag(1.0 / (1.0 + v * v))


def cubic(p):
    """x^3 + x = 100 p."""
    return lambda v: (v ** 3 + v - 100.0 * p, np.diag(3 * v ** 2 + 1))


def bratu(n, sparse=True):
    """Grid and residual of u'' + e^u = 0 by three-point differences on n interior points."""
    h = 1.0 / (n + 1)
    L = sp.diags([np.ones(n - 1), -2 * np.ones(n), np.ones(n - 1)], [-1, 0, 1], format="csr") / h ** 2

    def fun(u):
        J = L + sp.diags(np.exp(u))
        return L @ u + np.exp(u), (J.tocsr() if sparse else J.toarray())
    return np.arange(1, n + 1) * h, fun


def test_module_doctests():
    failures, tried = doctest.testmod(solvers, verbose=False)
    assert tried >= 5 and failures == 0


# ---------------------------------------------------------------------------- newton
def test_two_by_two_system_reaches_the_analytic_root_quadratically():
    iterates = []
    x, rep = newton(circle_hyperbola, [1.9, 0.55], tol=1e-15, on_accept=lambda v: iterates.append(v.copy()))
    assert rep.converged and rep.reason == "converged"
    assert np.allclose(x, ROOT_2X2, rtol=0, atol=4e-16)
    assert rep.residual <= 1e-15
    assert rep.iterations == rep.steps == 4 and rep.backtracks == 0      # our own numbers
    # observed order log(e_{k+1}/e_k) / log(e_k/e_{k-1}) = 2 while above round-off
    e = [np.max(np.abs(v - ROOT_2X2)) for v in iterates]
    orders = [np.log(e[k + 1] / e[k]) / np.log(e[k] / e[k - 1]) for k in range(1, len(e) - 1)
              if e[k + 1] > 1e-13]
    assert len(orders) >= 2
    assert orders == pytest.approx([2.0] * len(orders), abs=0.02)
    # independent solver
    ref = optimize.root(lambda v: circle_hyperbola(v)[0], [1.9, 0.55],
                        jac=lambda v: circle_hyperbola(v)[1], method="hybr")
    assert ref.success and np.allclose(x, ref.x, rtol=0, atol=1e-12)     # hybrd's default xtol


def test_error_constant_of_newton_on_x_squared_minus_two():
    iterates = []
    x, rep = newton(lambda v: (v ** 2 - 2.0, np.diag(2 * v)), [1.0], tol=1e-15,
                    on_accept=lambda v: iterates.append(float(v[0])))
    assert x[0] == pytest.approx(np.sqrt(2.0), rel=1e-15)
    assert rep.iterations == 5                                        # our own number
    e = [v - np.sqrt(2.0) for v in iterates]
    # e_{k+1} = e_k^2 / (2 x_k) exactly; checked while e_{k+1} is far above round-off
    ratios = [e[k + 1] * 2 * iterates[k] / e[k] ** 2 for k in range(len(e) - 1) if abs(e[k]) > 1e-3]
    assert len(ratios) >= 3
    assert ratios == pytest.approx([1.0] * len(ratios), rel=1e-8)


@pytest.mark.parametrize("n", [39, 79])
def test_sparse_jacobian_bratu_matches_dense_scipy_and_the_exact_solution(n):
    theta = optimize.brentq(lambda t: t - np.sqrt(2.0) * np.cosh(t / 4), 0.1, 3.0)
    assert theta == pytest.approx(1.5171646, abs=1e-7)          # lower branch (Boyd 2011)
    xg, fun = bratu(n)
    h = 1.0 / (n + 1)
    # residual scale: the stencil's 1/h^2 (the round-off floor of the residual grows with it)
    u, rep = newton(fun, np.zeros(n), scale=1 / h ** 2, tol=1e-14)
    assert rep.converged and rep.residual <= 1e-14
    assert rep.iterations == 3                                        # our own number
    u_dense, rep_dense = newton(bratu(n, sparse=False)[1], np.zeros(n), scale=1 / h ** 2, tol=1e-14)
    assert rep_dense.iterations == rep.iterations
    assert np.allclose(u, u_dense, rtol=0, atol=1e-14)
    ref = optimize.root(lambda v: fun(v)[0], np.zeros(n), jac=lambda v: fun(v)[1].toarray(), method="hybr")
    assert ref.success and np.allclose(u, ref.x, rtol=0, atol=1e-12)     # hybrd's default xtol
    exact = -2 * np.log(np.cosh((xg - 0.5) * theta / 2) / np.cosh(theta / 4))
    # second-order differences: |error| <= ||(-L - e^u)^-1|| max|tau| with the truncation error
    # tau = h^2 u''''/12, max|u''''| = 1.33 (differentiating the exact u), and the inverse bounded
    # by (1/8) / (1 - e^{max u}/8), max u = 0.1405: 0.0162 h^2
    assert np.max(np.abs(u - exact)) < 0.0162 * h ** 2


def test_bratu_discretisation_error_falls_as_h_squared():
    theta = optimize.brentq(lambda t: t - np.sqrt(2.0) * np.cosh(t / 4), 0.1, 3.0)
    errors = []
    for n in (39, 79, 159):
        xg, fun = bratu(n)
        u, rep = newton(fun, np.zeros(n), scale=(n + 1) ** 2, tol=1e-14)
        assert rep.converged
        errors.append(np.max(np.abs(u + 2 * np.log(np.cosh((xg - 0.5) * theta / 2) / np.cosh(theta / 4)))))
    assert errors[0] / errors[1] == pytest.approx(4.0, rel=0.02)
    assert errors[1] / errors[2] == pytest.approx(4.0, rel=0.02)


def test_line_search_rescues_newton_on_arctan_from_far():
    x_c = optimize.brentq(lambda x: 2 * x - (1 + x * x) * np.arctan(x), 1.0, 2.0)
    assert x_c == pytest.approx(1.3917452002707, rel=1e-12)
    # plain Newton from 10 > x_c overshoots further every step
    x = 10.0
    for _ in range(3):
        x_next = x - (1 + x * x) * np.arctan(x)
        assert abs(x_next) > 10 * abs(x)
        x = x_next
    # without backtracking the full step brings no decrease: reported, not raised
    x_plain, plain = newton(arctan_x, [10.0], tol=1e-12, max_backtracks=0)
    assert not plain.converged and plain.reason == "no decrease"
    assert plain.iterations == 1 and plain.steps == 0 and x_plain[0] == 10.0
    assert plain.residual == pytest.approx(np.arctan(10.0), rel=1e-15)
    # with the line search it converges to the root 0
    x_ls, rep = newton(arctan_x, [10.0], tol=1e-12)
    assert rep.converged and abs(x_ls[0]) <= 1e-12
    assert rep.backtracks >= 1
    assert (rep.iterations, rep.backtracks) == (12, 10)                # our own numbers


def test_problem_without_root_is_reported_with_its_residual():
    # x^2 + 1 >= 1 for every real x: the scaled residual can never fall below 1
    x, rep = newton(lambda v: (v ** 2 + 1.0, np.diag(2 * v)), [0.5], tol=1e-12, max_iter=40)
    assert not rep.converged and rep.reason in ("no decrease", "max iterations", "singular")
    assert rep.residual >= 1.0 and rep.residual == pytest.approx(x[0] ** 2 + 1.0, rel=1e-15)
    assert rep.iterations >= 1


def test_singular_and_non_finite_and_inner_failures():
    x, rep = newton(lambda v: (np.array([1.0]), np.zeros((1, 1))), [0.0])
    assert (rep.converged, rep.reason, rep.iterations, rep.steps) == (False, "singular", 1, 0)
    assert rep.residual == 1.0
    with pytest.warns(sp.linalg.MatrixRankWarning):
        x, rep = newton(lambda v: (np.array([1.0, 0.0]), sp.csr_matrix((2, 2))), [0.0, 0.0])
    assert (rep.converged, rep.reason) == (False, "singular")
    x, rep = newton(lambda v: (np.array([np.nan]), np.eye(1)), [0.0])
    assert (rep.converged, rep.reason, rep.iterations) == (False, "non-finite residual", 1)

    # an inner solve that raises at a trial point counts as no decrease (the step is halved):
    # arctan from 10 whose evaluation fails beyond |x| = 50 (the first two trials, at -138.6 and
    # -64.3) takes exactly the path of the plain arctan (those trials increase |arctan| anyway)
    def guarded(v):
        if abs(v[0]) > 50.0:
            raise ConvergenceError("inner solve failed", 3, 1.0)
        return arctan_x(v)
    assert newton(guarded, [10.0], tol=1e-12)[1] == newton(arctan_x, [10.0], tol=1e-12)[1]
    x, rep = newton(guarded, [10.0], tol=1e-12)
    assert rep.converged and abs(x[0]) <= 1e-12 and rep.backtracks == 10
    # ... but one raised at the starting point propagates
    with pytest.raises(ConvergenceError, match="inner solve failed"):
        newton(guarded, [60.0])


def test_noise_floor_acceptance():
    # residual with a jump of 5e-12 at the root: no step can bring it below 5e-12
    def jump(v):
        return v - 0.3 + 5e-12 * np.sign(v - 0.3 + 1e-300), np.eye(1)
    x, rep = newton(jump, [0.0], tol=1e-12)
    assert not rep.converged and rep.reason == "no decrease"
    x, rep = newton(jump, [0.0], tol=1e-12, stall_tol=1e-11)
    assert rep.converged and rep.reason == "noise floor"
    assert rep.residual == pytest.approx(5e-12, rel=1e-3) and x[0] == pytest.approx(0.3, abs=1e-11)
    assert rep.iterations == rep.steps + 1


def test_scale_norm_limit_step_f0_hooks():
    calls = []

    def counted(v):
        calls.append(v.copy())
        return circle_hyperbola(v)
    f0 = circle_hyperbola(np.array([1.9, 0.55]))
    x, rep = newton(counted, [1.9, 0.55], tol=1e-15, f0=f0)
    assert rep.converged and np.allclose(x, ROOT_2X2, rtol=0, atol=4e-16)
    assert len(calls) == rep.iterations                        # no evaluation at x0
    # scale: the residual is measured relative to it
    x, rep = newton(lambda v: (1e6 * (v - 2.0), 1e6 * np.eye(1)), [0.0], scale=1e6, tol=1e-14)
    assert rep.converged and rep.residual <= 1e-14 and x[0] == pytest.approx(2.0, abs=1e-14)
    # a 2-norm instead of the max-norm
    x, rep = newton(circle_hyperbola, [1.9, 0.55], tol=1e-15, norm=np.linalg.norm)
    assert rep.residual == pytest.approx(np.linalg.norm(circle_hyperbola(x)[0]), rel=1e-15, abs=1e-300)
    # a trust limit of 0.1 per step: 100 limited steps from 0 to 10 (up to the round-off of the sum)
    steps = []
    x, rep = newton(lambda v: (v - 10.0, np.eye(1)), [0.0], tol=1e-12, max_iter=200,
                    limit_step=lambda v, dx: np.clip(dx, -0.1, 0.1),
                    on_accept=lambda v: steps.append(float(v[0])))
    assert rep.converged and x[0] == pytest.approx(10.0, abs=1e-12)
    assert np.max(np.abs(np.diff(steps))) <= 0.1 + 1e-15
    assert rep.iterations == 100 and steps[0] == 0.0           # on_accept also sees x0


def test_report_is_frozen_and_bad_input_raises():
    _, rep = newton(lambda v: (v, np.eye(1)), [1.0])
    assert isinstance(rep, NewtonReport)
    with pytest.raises(dataclasses.FrozenInstanceError):
        rep.iterations = 3
    for kw in (dict(scale=0.0), dict(tol=-1.0), dict(max_iter=0), dict(max_backtracks=-1),
               dict(stall_tol=-1e-3)):
        with pytest.raises(InputError):
            newton(lambda v: (v, np.eye(1)), [1.0], **kw)
    for kw in (dict(first_step=0.0), dict(first_step=1.5), dict(min_step=0.0), dict(grow=0.5),
               dict(shrink=1.0), dict(max_step=2.0)):
        with pytest.raises(InputError):
            continuation(lambda x, p: newton(lambda v: (v - p, np.eye(1)), x), [0.0], 0.0, 1.0, **kw)


# ---------------------------------------------------------------------------- continuation
def test_continuation_gets_through_where_the_direct_solve_runs_out_of_iterations():
    # x^3 + x = 100 from x = 0 with 5 Newton iterations per solve
    x, direct = newton(cubic(1.0), [0.0], scale=100.0, tol=1e-12, max_iter=5)
    assert not direct.converged and direct.reason == "max iterations"
    x, rep = continuation(lambda x, p: newton(cubic(p), x, scale=100.0, tol=1e-12, max_iter=5),
                          [0.0], 0.0, 1.0)
    assert isinstance(rep, ContinuationReport)
    assert x[0] == pytest.approx(CARDANO, rel=1e-14)
    assert x[0] == pytest.approx(4.5697801629, rel=1e-10)
    # one rejected full step, then 1/2 and the (doubled) rest: our own numbers
    assert (rep.steps, rep.rejected, rep.iterations) == (2, 1, 15)
    assert [h[0] for h in rep.history] == [0.5, 1.0]
    assert rep.residual == rep.history[-1][2] <= 1e-12


def test_continuation_passes_the_basin_limit_of_plain_newton():
    # arctan(x - 10 p) = 0 has the root x = 10 p; plain Newton (no backtracking) from the last
    # root converges only for a shift 10 dp < x_c = 1.39175, so p must be stepped
    x_c = optimize.brentq(lambda x: 2 * x - (1 + x * x) * np.arctan(x), 1.0, 2.0)

    def solve(x, p):
        return newton(lambda v: arctan_x(v - 10.0 * p), x, tol=1e-13, max_backtracks=0)
    _, direct = solve(np.zeros(1), 1.0)
    assert not direct.converged
    x, rep = continuation(solve, [0.0], 0.0, 1.0, min_step=1.0 / 1024)
    assert x[0] == pytest.approx(10.0, abs=1e-12)
    shifts = 10.0 * np.diff([0.0] + [h[0] for h in rep.history])
    assert np.all(shifts < x_c)
    assert rep.rejected >= 1 and rep.history[-1][0] == 1.0


def test_continuation_raises_at_a_fold_with_iterations_and_residual():
    # x^2 + p = 0: the real roots +-sqrt(-p) end at p = 0; marched from p = -1 (x = 1) to 1
    seen = []

    def describe(n, p_from, p_to):
        seen.append((n, p_from, p_to))
        return f"path step {n} ({p_from:g} -> {p_to:g})"
    with pytest.raises(ConvergenceError) as info:
        continuation(lambda x, p: newton(lambda v: (v ** 2 + p, np.diag(2 * v)), x, tol=1e-12),
                     [1.0], -1.0, 1.0, first_step=0.25, message="no root", where="fold test",
                     describe=describe)
    e = info.value
    (n, p_from, p_to), = seen
    assert -1e-12 <= p_from <= 0.0 < p_to <= p_from + 2.0 / 256      # stopped at the fold
    assert e.residual >= p_to > 0.0                                   # |x^2 + p| >= p
    assert e.iterations >= 1
    assert e.where == f"fold test, path step {n} ({p_from:g} -> {p_to:g}), iteration {e.iterations}"
    assert str(e).startswith("no root (iterations=")


def test_continuation_downwards_and_default_description():
    x, rep = continuation(lambda x, p: newton(cubic(p), x, scale=100.0, tol=1e-13), [CARDANO], 1.0, 0.0,
                          first_step=0.5)
    assert x[0] == pytest.approx(0.0, abs=1e-13)
    assert [h[0] for h in rep.history] == [0.5, 0.0]
    with pytest.raises(ConvergenceError) as info:
        continuation(lambda x, p: newton(lambda v: (v ** 2 + p, np.diag(2 * v)), x, tol=1e-12),
                     [1.0], -1.0, 1.0)
    assert re.search(r"continuation failed .*at step \d+ \(parameter [-\d.e]+ -> [-\d.e]+\), iteration \d+",
                     str(info.value))


# ---------------------------------------------------------------------------- statics
def test_static_load_stepping_on_a_hardening_spring():
    # R(x, lam) = x^3 + x - 100 lam (N), force scale 100 N, 5 iterations per load step
    def fun(x, lam):
        return x ** 3 + x - 100.0 * lam, np.diag(3 * x ** 2 + 1)
    x, rep = solve_static(fun, np.zeros(1), scale=100.0, tol=1e-12, max_iter=5)
    assert x[0] == pytest.approx(CARDANO, rel=1e-14)
    assert [h[0] for h in rep.history] == [0.5, 1.0] and rep.steps == 2 and rep.rejected == 1
    x1, one = solve_at(fun, np.zeros(1), 1.0, scale=100.0, tol=1e-12, max_iter=40)
    assert one.converged and x1[0] == pytest.approx(CARDANO, rel=1e-14)
    with pytest.raises(ConvergenceError) as info:
        solve_static(fun, np.zeros(1), scale=100.0, tol=1e-12, max_iter=1, where="spring")
    assert info.value.where.startswith("spring, load step 1 (load factor 0 -> 0.003906), iteration 1")


def test_operating_point_report_keeps_its_0_1_name_load_steps():
    # release 0.1: OperatingPoint.report was the statics' NewtonReport with ``load_steps``
    rep = ContinuationReport(iterations=7, steps=3, residual=1e-12, history=((1.0, 7, 1e-12),))
    with pytest.warns(DeprecationWarning, match="load_steps"):
        assert rep.load_steps == 3
