"""The damped Newton solver and the continuation helper of spindle_dyn's nonlinear problems.

Two functions, used by the spindle statics (:mod:`spindle_dyn.spindle.statics`: load stepping;
:mod:`spindle_dyn.spindle.sweeps`: the speed path) and by the inverse problem of the
angular-contact bearing (:meth:`spindle_dyn.bearings.AngularContactBearing.solve`):

- :func:`newton` solves ``r(x) = 0`` by Newton-Raphson with a backtracking (Armijo) line
  search on a residual norm, with a dense or ``scipy.sparse`` Jacobian. It does not raise when
  it fails: it returns the last accepted iterate and a :class:`NewtonReport` saying why it
  stopped, so that a caller can cut a continuation step instead.
- :func:`continuation` marches a parameter ``p`` (a load factor, a speed) from ``start`` to
  ``stop``, solving at each step from the previous solution, halving a step that fails and
  growing the step after a success; it raises :class:`chatterkit.errors.ConvergenceError`
  when the step falls below its minimum.

The ball equilibrium of the bearing kernel (:mod:`spindle_dyn.bearings._kernels`) has its own
Newton inside numba and does not use this module. The module imports only the ``chatterkit``
base, numpy and scipy, so every domain of ``spindle_dyn`` may use it.

References: Dennis & Schnabel (1996), *Numerical Methods for Unconstrained Optimization and
Nonlinear Equations*, SIAM, sec. 6.3 (backtracking line search, the sufficient-decrease
condition) and ch. 5 (local quadratic convergence of Newton's method); Allgower & Georg (2003),
*Introduction to Numerical Continuation Methods*, SIAM, ch. 1 (embedding a hard problem in a
parameter path).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from chatterkit.deprecation import renamed_attribute
from chatterkit.errors import ConvergenceError, InputError
from chatterkit.validation import finite, in_range, non_negative, positive, positive_int

__all__ = ["NewtonReport", "ContinuationReport", "newton", "continuation"]

#: Sufficient-decrease constant c of the line search: a trial step ``t dx`` is accepted when
#: ``norm(r(x + t dx)) < (1 - c t) norm(r(x))`` (Dennis & Schnabel 1996, sec. 6.3, with the
#: residual norm in place of the merit function).
SUFFICIENT_DECREASE = 1e-4


@dataclass(frozen=True)
class NewtonReport:
    """What one :func:`newton` solve did.

    Attributes
    ----------
    iterations : int
        Newton iterations: the steps taken, plus the iteration in which the solve stopped
        without taking its step (no decrease along the direction, a singular tangent, a
        non-finite residual) or accepted its iterate at the noise floor.
    steps : int
        Newton steps taken (accepted updates of ``x``): ``iterations`` without the iteration
        that stopped without a step.
    residual : float
        Residual norm at the returned iterate divided by ``scale`` (dimensionless when
        ``scale`` is the force scale of the problem).
    converged : bool
        True when ``residual <= tol``, or ``residual <= stall_tol`` where the line search found
        no decrease.
    backtracks : int
        Step halvings in the line searches, summed over the iterations.
    reason : str
        ``"converged"``, ``"noise floor"`` (accepted within ``stall_tol``), ``"max iterations"``,
        ``"no decrease"`` (line search exhausted), ``"singular"`` (singular tangent or
        non-finite step) or ``"non-finite residual"``.
    """

    iterations: int
    steps: int
    residual: float
    converged: bool
    backtracks: int = 0
    reason: str = ""


@dataclass(frozen=True)
class ContinuationReport:
    """What a :func:`continuation` (or a solve made of several Newton solves) did.

    Attributes
    ----------
    iterations : int
        Newton iterations over all attempted steps, the rejected ones included.
    steps : int
        Accepted steps.
    residual : float
        Residual (as in :attr:`NewtonReport.residual`) of the last accepted step; NaN when no
        step was taken.
    history : tuple of tuple
        ``(parameter, iterations, residual)`` per accepted step, in order.
    rejected : int
        Steps that failed and were halved.
    """

    iterations: int = 0
    steps: int = 0
    residual: float = float("nan")
    history: tuple = ()
    rejected: int = 0


# release 0.1: OperatingPoint.report was a NewtonReport of the statics with ``load_steps``
ContinuationReport.load_steps = renamed_attribute("steps", "load_steps", "ContinuationReport")


def _solve_linear(J, r):
    """``J^-1 r`` for a dense or sparse ``J``; NaN where ``J`` is exactly singular."""
    if sp.issparse(J):
        try:
            return spla.spsolve(J.tocsc(), r)
        except RuntimeError:       # exactly singular factor
            return np.full_like(r, np.nan)
    try:
        return np.linalg.solve(J, r)
    except np.linalg.LinAlgError:
        return np.full_like(r, np.nan)


def _max_norm(r):
    return float(np.max(np.abs(r)))


def newton(fun, x0, *, scale=1.0, tol=1e-10, max_iter=40, max_backtracks=8, norm=None,
           stall_tol=None, limit_step=None, on_accept=None, f0=None):
    """Damped Newton-Raphson for ``r(x) = 0`` with a backtracking line search.

    Each iteration solves ``J dx = -r`` (dense ``numpy.linalg.solve`` or sparse
    ``scipy.sparse.linalg.spsolve``), optionally limits ``dx``, and tries ``x + t dx`` for
    ``t = 1, 1/2, 1/4, ...`` until ``norm(r) / scale`` decreases by the factor
    ``1 - 1e-4 t`` (``SUFFICIENT_DECREASE``). A trial at which ``fun`` raises
    :class:`~chatterkit.errors.ConvergenceError` (an inner iterative solve that failed) counts
    as no decrease.

    Parameters
    ----------
    fun : callable
        ``fun(x) -> (r, J)``: residual (ndarray, units of the equations, e.g. N and N m) and
        its Jacobian ``dr/dx`` (ndarray or scipy.sparse matrix).
    x0 : array_like
        Starting point (units of the unknowns, e.g. m and rad).
    scale : float
        Residual scale, > 0 (same units as ``r``): the solve measures ``norm(r) / scale``.
    tol : float
        Tolerance on ``norm(r) / scale``, > 0: converged when ``norm(r) / scale <= tol``.
    max_iter : int
        Maximum Newton iterations, >= 1.
    max_backtracks : int
        Maximum halvings of the step in one line search, >= 0 (``max_backtracks + 1`` trials).
    norm : callable, optional
        ``norm(r) -> float``; default the largest absolute entry ``max|r_i|``.
    stall_tol : float, optional
        When the line search finds no decrease at a residual ``<= stall_tol`` (scaled), accept
        the current iterate as converged (``reason="noise floor"``): for residuals whose
        evaluation is itself iterative and noisy near the solution. Default: never.
    limit_step : callable, optional
        ``limit_step(x, dx) -> dx``: shortens the Newton step before the line search (a trust
        limit in the units of ``x``).
    on_accept : callable, optional
        ``on_accept(x)``, called when ``x`` becomes the current iterate: after the evaluation at
        ``x0`` and after each accepted step (the last evaluation of ``fun`` was at ``x``). A
        residual with internal state, such as warm starts of inner solves, commits it here.
    f0 : tuple, optional
        ``(r, J)`` at ``x0`` when already known; ``fun`` is then not evaluated at ``x0``.

    Returns
    -------
    x : ndarray
        The solution, or the last accepted iterate when the solve failed.
    report : NewtonReport
        Iterations, scaled residual, whether it converged, backtracks and why it stopped.

    Raises
    ------
    InputError
        Bad ``scale``, ``tol``, ``max_iter`` or ``max_backtracks``.
    ConvergenceError
        Only when ``fun`` raises it at ``x0``; failures of the iteration itself are reported
        in ``report`` (``converged=False``), so that a caller can decide what to do.

    Examples
    --------
    >>> import numpy as np
    >>> x, rep = newton(lambda x: (x ** 2 - 2.0, np.diag(2.0 * x)), [1.0], tol=1e-14)
    >>> bool(rep.converged), round(float(x[0]), 12), rep.iterations
    (True, 1.414213562373, 5)
    """
    scale = positive("scale", scale)
    tol = positive("tol", tol)
    max_iter = positive_int("max_iter", max_iter)
    max_backtracks = positive_int("max_backtracks", max_backtracks, minimum=0)
    if stall_tol is not None:
        stall_tol = non_negative("stall_tol", stall_tol)
    norm = _max_norm if norm is None else norm
    x = np.array(x0, dtype=float)
    r, J = fun(x) if f0 is None else f0
    if on_accept is not None:
        on_accept(x)
    res = norm(r) / scale
    backtracks = 0
    for it in range(1, max_iter + 1):
        if not np.isfinite(res):
            return x, NewtonReport(it, it - 1, res, False, backtracks, "non-finite residual")
        if res <= tol:
            return x, NewtonReport(it - 1, it - 1, res, True, backtracks, "converged")
        dx = -_solve_linear(J, r)
        if not np.all(np.isfinite(dx)):
            return x, NewtonReport(it, it - 1, res, False, backtracks, "singular")
        if limit_step is not None:
            dx = limit_step(x, dx)
        t = 1.0
        for _ in range(max_backtracks + 1):
            xt = x + t * dx
            try:
                rt, Jt = fun(xt)
            except ConvergenceError:
                rt, Jt = None, None
            rest = norm(rt) / scale if rt is not None else np.inf
            if np.isfinite(rest) and rest < (1.0 - SUFFICIENT_DECREASE * t) * res:
                break
            t *= 0.5
            backtracks += 1
        else:
            if stall_tol is not None and res <= stall_tol:
                return x, NewtonReport(it, it - 1, res, True, backtracks, "noise floor")
            return x, NewtonReport(it, it - 1, res, False, backtracks, "no decrease")
        x, r, J, res = xt, rt, Jt, rest
        if on_accept is not None:
            on_accept(x)
    if res <= tol:
        return x, NewtonReport(max_iter, max_iter, res, True, backtracks, "converged")
    return x, NewtonReport(max_iter, max_iter, res, False, backtracks, "max iterations")


def _describe_step(n, p_from, p_to):
    return f"step {n} (parameter {p_from:.6g} -> {p_to:.6g})"


def continuation(solve, x0, start, stop, *, first_step=1.0, min_step=1.0 / 256, max_step=1.0,
                 grow=2.0, shrink=0.5, message="continuation failed", where="", describe=None):
    """March a parameter from ``start`` to ``stop``, solving at each step from the last solution.

    Natural-parameter continuation with adaptive steps: the next parameter value is
    ``p + step * (stop - start)`` (clipped at ``stop``); a step whose solve converges is
    accepted and the step grows to ``min(grow * step, max_step)``; a step that fails is
    retried with ``shrink * step``, until the step falls below ``min_step``.

    Parameters
    ----------
    solve : callable
        ``solve(x, p) -> (x_new, report)``: the solution at parameter ``p`` started from ``x``
        (the last accepted solution), with a :class:`NewtonReport` (typically a call of
        :func:`newton`). The step is accepted when ``report.converged``; a solve that keeps
        state (warm starts) commits it when it converges.
    x0 : array_like
        Solution at ``start``.
    start, stop : float
        Parameter path (units of the parameter: a load factor, rev/min, ...); ``stop`` may be
        below ``start``.
    first_step : float
        First step as a fraction of ``|stop - start|``, in (0, 1].
    min_step : float
        Smallest step (fraction), > 0: a failure that would cut the step below it raises.
        ``min_step = first_step`` with ``grow = 1`` gives fixed steps and no retries.
    max_step : float
        Largest step (fraction), in (0, 1].
    grow : float
        Step growth factor after an accepted step, >= 1.
    shrink : float
        Step reduction factor after a failed step, in (0, 1).
    message : str
        Message of the :class:`~chatterkit.errors.ConvergenceError`.
    where : str
        Where the path is (start of the error's ``where``).
    describe : callable, optional
        ``describe(n, p_from, p_to) -> str``: names the failing step in the error's ``where``
        (default ``"step n (parameter p_from -> p_to)"``).

    Returns
    -------
    x : ndarray
        Solution at ``stop``.
    report : ContinuationReport
        Iterations (rejected steps included), accepted steps, last residual and the history.

    Raises
    ------
    ConvergenceError
        When a step fails and the halved step would be below ``min_step``: ``message``, the
        failing solve's iterations and residual, and ``where`` naming the step (``describe``)
        and the iteration.
    InputError
        Bad step controls.

    Examples
    --------
    Follow the root of ``x^3 + x = p`` from ``p = 0`` to ``p = 10``:

    >>> import numpy as np
    >>> def solve(x, p):
    ...     return newton(lambda y: (y ** 3 + y - p, np.diag(3 * y ** 2 + 1)), x, tol=1e-12)
    >>> x, rep = continuation(solve, [0.0], 0.0, 10.0, first_step=0.25)
    >>> round(float(x[0]), 10), rep.steps
    (2.0, 3)
    """
    start = finite("start", start)
    stop = finite("stop", stop)
    first_step = in_range("first_step", first_step, 0.0, 1.0, low_open=True)
    min_step = positive("min_step", min_step)
    max_step = in_range("max_step", max_step, 0.0, 1.0, low_open=True)
    grow = finite("grow", grow)
    if grow < 1.0:
        raise InputError("grow", grow, ">= 1")
    shrink = in_range("shrink", shrink, 0.0, 1.0, low_open=True, high_open=True)
    describe = _describe_step if describe is None else describe
    span = stop - start
    ahead = (lambda p: p < stop) if span > 0 else (lambda p: p > stop)
    x = np.array(x0, dtype=float)
    p, step = start, first_step
    iterations, rejected, history = 0, 0, []
    while ahead(p):
        target = p + step * span
        target = min(target, stop) if span > 0 else max(target, stop)
        xn, rep = solve(x, target)
        iterations += rep.iterations
        if not rep.converged:
            rejected += 1
            step *= shrink
            if step < min_step:
                text = describe(len(history) + 1, p, target) + f", iteration {rep.iterations}"
                raise ConvergenceError(message, rep.iterations, rep.residual,
                                       where=f"{where}, {text}" if where else text)
            continue
        x, p = xn, target
        history.append((p, rep.iterations, rep.residual))
        step = min(grow * step, max_step)
    residual = history[-1][2] if history else float("nan")
    return x, ContinuationReport(iterations=iterations, steps=len(history), residual=residual,
                                 history=tuple(history), rejected=rejected)
