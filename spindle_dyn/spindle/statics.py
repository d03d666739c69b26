"""Newton-Raphson with load stepping for the nonlinear static equilibrium R(x, lam) = 0.

The spindle's static problem (seed eq. 43 with the time derivatives dropped, MODEL.md sec. 5)
is ``R(x) = K_lin x + f_bearings(x) - F = 0``: strongly nonlinear where a Hertz contact is
lightly loaded. :func:`solve_at` is the Newton solve at one load factor ``lam`` (the
:func:`spindle_dyn.solvers.newton` with the settings of the statics), and :func:`solve_static`
applies the load in increments of ``lam`` from a starting state (``lam = 0``, for example the
axial-only preload solution) to the full load (``lam = 1``) with
:func:`spindle_dyn.solvers.continuation`, halving the increment when a step fails. It raises
:class:`chatterkit.errors.ConvergenceError` naming the load step, the iteration and the residual
when the increment becomes too small.
"""

from __future__ import annotations

from spindle_dyn.solvers import continuation, newton

#: Line-search halvings of the static Newton steps.
MAX_BACKTRACKS = 8
#: Where the line search finds no decrease, a residual within this factor of the tolerance is
#: accepted: the noise floor of the element forces (the ball equilibria are themselves
#: iterative).
NOISE_FLOOR = 10.0


def solve_at(fun, x0, lam, *, scale, tol=1e-10, max_iter=40):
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
        ``max|R| <= tol * scale``, or within ``NOISE_FLOOR * tol`` where the line search
        (``MAX_BACKTRACKS`` halvings) finds no decrease.
    tol : float
        Relative tolerance.
    max_iter : int
        Maximum Newton iterations.

    Returns
    -------
    x : ndarray
        Solution, or the last iterate when the solve failed.
    report : spindle_dyn.solvers.NewtonReport
        Iterations, relative residual, ``converged``.
    """
    return newton(lambda x: fun(x, lam), x0, scale=scale, tol=tol, max_iter=max_iter,
                  max_backtracks=MAX_BACKTRACKS, stall_tol=NOISE_FLOOR * tol)


def _describe_load_step(n, lam_from, lam_to):
    return f"load step {n} (load factor {lam_from:.4g} -> {lam_to:.4g})"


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
    report : spindle_dyn.solvers.ContinuationReport
        Iterations over all load steps (failed ones included), accepted load steps, final
        relative residual, ``(lam, iterations, relative residual)`` per accepted step.

    Raises
    ------
    ConvergenceError
        When the load increment falls below ``min_step``; carries the last Newton iteration
        count and relative residual, and names the load step (``lam``) in ``where``.
    """
    return continuation(lambda x, lam: solve_at(fun, x, lam, scale=scale, tol=tol, max_iter=max_iter),
                        x0, 0.0, 1.0, first_step=first_step, min_step=min_step,
                        message="Newton-Raphson static solution failed", where=where,
                        describe=_describe_load_step)
