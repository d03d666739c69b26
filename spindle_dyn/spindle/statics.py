"""Newton-Raphson with load stepping for the nonlinear static equilibrium R(x, lam) = 0.

The spindle's static problem (seed eq. 43 with the time derivatives dropped, MODEL.md sec. 5)
is ``R(x) = K_lin x + f_bearings(x) - F = 0``: strongly nonlinear where a Hertz contact is
lightly loaded. :func:`solve_static` applies the load in increments of a load factor
``lam`` from a starting state (``lam = 0``, for example the axial-only preload solution)
to the full load (``lam = 1``), with a backtracking line search inside each Newton solve, and
halves the increment when a step fails. It raises :class:`chatterkit.errors.ConvergenceError`
naming the load step, the iteration and the residual when the increment becomes too small.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from chatterkit.errors import ConvergenceError


@dataclass
class NewtonReport:
    """What a static solve did.

    Attributes
    ----------
    iterations : int
        Newton iterations over all load steps.
    load_steps : int
        Accepted load increments.
    residual : float
        Final residual norm relative to the load scale (dimensionless).
    history : list of tuple
        ``(lam, iterations, relative residual)`` per accepted load step.
    """

    iterations: int = 0
    load_steps: int = 0
    residual: float = float("nan")
    history: list = None


class _StepFailed(Exception):
    def __init__(self, iteration, residual):
        self.iteration = iteration
        self.residual = residual


def _solve_linear(K, r):
    if sp.issparse(K):
        try:
            return spla.spsolve(K.tocsc(), r)
        except RuntimeError:       # exactly singular factor
            return np.full_like(r, np.nan)
    try:
        return np.linalg.solve(K, r)
    except np.linalg.LinAlgError:
        return np.full_like(r, np.nan)


def newton(fun, x0, lam, *, scale, tol=1e-10, max_iter=40, max_backtracks=8):
    """Newton-Raphson for ``R(x, lam) = 0`` at a fixed load factor.

    Parameters
    ----------
    fun : callable
        ``fun(x, lam) -> (R, K)``: residual (N, N m) and tangent dR/dx (dense or sparse).
    x0 : ndarray
        Starting point (m, rad).
    lam : float
        Load factor in [0, 1].
    scale : float
        Force scale (N) the residual is compared with: converged when
        ``max|R| <= tol * scale``.
    tol : float
        Relative tolerance.
    max_iter : int
        Maximum Newton iterations.
    max_backtracks : int
        Maximum halvings of the Newton step in the line search.

    Returns
    -------
    x : ndarray
    iterations : int
    residual : float
        Relative residual at the solution.

    Raises
    ------
    _StepFailed
        Internal: the caller decides whether to cut the load step.
    """
    x = np.array(x0, dtype=float)
    r, K = fun(x, lam)
    norm = float(np.max(np.abs(r))) / scale
    for it in range(1, max_iter + 1):
        if not np.isfinite(norm):
            raise _StepFailed(it, norm)
        if norm <= tol:
            return x, it - 1, norm
        dx = -_solve_linear(K, r)
        if not np.all(np.isfinite(dx)):
            raise _StepFailed(it, norm)
        t = 1.0
        for _ in range(max_backtracks + 1):
            xt = x + t * dx
            try:
                rt, Kt = fun(xt, lam)
            except ConvergenceError:
                rt, Kt = None, None
            nt = float(np.max(np.abs(rt))) / scale if rt is not None else np.inf
            if np.isfinite(nt) and nt < (1.0 - 1e-4 * t) * norm:
                break
            t *= 0.5
        else:
            # no decrease along the Newton direction: at the noise floor of the element
            # forces (the ball equilibria are themselves iterative) accept a residual within
            # 10 x tol, else fail
            if norm <= 10.0 * tol:
                return x, it, norm
            raise _StepFailed(it, norm)
        x, r, K, norm = xt, rt, Kt, nt
    if norm <= tol:
        return x, max_iter, norm
    raise _StepFailed(max_iter, norm)


def solve_static(fun, x0, *, scale, tol=1e-10, max_iter=40, first_step=1.0, min_step=1.0 / 256,
                 where="static equilibrium"):
    """Load-stepped Newton-Raphson from ``lam = 0`` (state ``x0``) to ``lam = 1``.

    Parameters
    ----------
    fun : callable
        ``fun(x, lam) -> (R, K)``.
    x0 : ndarray
        State that is (close to) equilibrium at ``lam = 0`` (m, rad).
    scale : float
        Force scale (N) for the relative residual, > 0.
    tol : float
        Relative residual tolerance.
    max_iter : int
        Newton iterations per load step.
    first_step : float
        First load increment, in (0, 1]; 1 tries the whole load at once (warm starts).
    min_step : float
        Smallest load increment before giving up.
    where : str
        Text for the error message.

    Returns
    -------
    x : ndarray
        Equilibrium at ``lam = 1``.
    report : NewtonReport

    Raises
    ------
    ConvergenceError
        When the load increment falls below ``min_step``; carries the last Newton iteration
        count and relative residual, and names the load step (``lam``) in ``where``.
    """
    x = np.array(x0, dtype=float)
    lam, step = 0.0, float(first_step)
    report = NewtonReport(history=[])
    n_step = 0
    while lam < 1.0:
        target = min(1.0, lam + step)
        try:
            xn, its, res = newton(fun, x, target, scale=scale, tol=tol, max_iter=max_iter)
        except _StepFailed as fail:
            report.iterations += fail.iteration
            step *= 0.5
            if step < min_step:
                raise ConvergenceError(
                    "Newton-Raphson static solution failed", fail.iteration, fail.residual,
                    where=f"{where}, load step {n_step + 1} (load factor {lam:.4g} -> "
                          f"{target:.4g}), iteration {fail.iteration}") from None
            continue
        n_step += 1
        x, lam = xn, target
        report.iterations += its
        report.history.append((lam, its, res))
        report.residual = res
        step = min(2.0 * step, 1.0)
    report.load_steps = n_step
    return x, report
