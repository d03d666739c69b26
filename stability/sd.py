"""First-order semi-discretization (Insperger & Stepan 2004, Int. J. Numer. Meth. Eng. 61:117).

Over each step [t_i, t_i + dt] of the period the time-periodic coefficients are replaced by their
averages, the delayed term by the straight line through the two nearest samples of the history,
and the resulting ODE is solved exactly. The transition matrix over one period (the product of
the step maps) has the Floquet multipliers of the system as eigenvalues; the system is
asymptotically stable when its spectral radius is below 1.

:func:`dde_transition` is the method for any linear periodic DDE
``x'(t) = A(t) x(t) + sum_j B_j(t) C x(t - tau_j)``; :func:`milling_transition` applies it to
the milling DDE of :mod:`stability.milling_dde`.
"""

from __future__ import annotations

import numpy as np

from chatterkit import validation as val
from chatterkit.errors import InputError
from stability import _lobe_kernels as kernels
from stability.milling_dde import MillingDDE

DEFAULT_STEPS = 60


def dde_transition(a, b, delays, dt, cd=None, use_numba: bool = True) -> np.ndarray:
    """Semi-discretization transition matrix of a linear periodic DDE over one period.

    Parameters
    ----------
    a : array_like, shape (m, d, d)
        Averages of A(t) over the m steps of the period (1/s).
    b : array_like, shape (m, J, d, p)
        Averages of B_j(t) over the steps (1/s).
    delays : array_like, shape (J,)
        Delays tau_j (s), >= dt / 2.
    dt : float
        Step (s); the period is ``m dt``.
    cd : array_like, shape (p, d), optional
        Delayed output y = cd x (default identity, p = d).
    use_numba : bool
        Use the compiled kernel (True) or its pure-numpy twin.

    Returns
    -------
    ndarray, shape (D, D)
        Transition matrix on ``[x_i, y_{i-1}, ..., y_{i-R}]``, R = max round(tau_j / dt).

    Examples
    --------
    The Hayes equation x' = -x - x(t - 1) with dt = 0.1, mapped over one step:

    >>> phi = dde_transition([[[-1.0]]], [[[[-1.0]]]], [1.0], 0.1)
    >>> round(float(max(abs(np.linalg.eigvals(phi)))), 12)
    0.941189374167
    """
    a = val.finite_array("a", a)
    b = val.finite_array("b", b)
    dt = val.positive("dt", dt)
    if a.ndim != 3 or a.shape[1] != a.shape[2]:
        raise InputError("a", f"array of shape {a.shape}", "shape (m, d, d)")
    m, d = a.shape[0], a.shape[1]
    if b.ndim != 4 or b.shape[0] != m or b.shape[2] != d:
        raise InputError("b", f"array of shape {b.shape}", f"shape ({m}, J, {d}, p)")
    delays = val.finite_array("delays", delays, ndim=1, positive=True)
    if delays.size != b.shape[1]:
        raise InputError("delays", f"{delays.size} values", f"{b.shape[1]} values (one per B_j)")
    if np.any(delays < 0.5 * dt):
        raise InputError("delays", float(delays.min()), f">= dt / 2 = {0.5 * dt}")
    p = b.shape[3]
    cd = np.eye(d) if cd is None else val.finite_array("cd", cd)
    if cd.shape != (p, d):
        raise InputError("cd", f"array of shape {cd.shape}", f"shape ({p}, {d})")
    r = np.floor(delays / dt + 0.5).astype(np.int64)
    delta = r * dt - delays
    cutting = np.ones((1, m), dtype=bool)
    fn = kernels.sd_transition if use_numba else kernels.sd_transition_numpy
    return fn(a[None].copy(), b[None].copy(), np.ascontiguousarray(cd), r, delta, dt, cutting,
              np.ascontiguousarray(a[0]))[0]


def milling_transition(dde: MillingDDE, depths, use_numba: bool = True) -> np.ndarray:
    """SD transition matrices of the milling DDE over one period for several axial depths.

    Parameters
    ----------
    dde : MillingDDE
        The milling DDE at one speed.
    depths : array_like
        Axial depths of cut (m), >= 0.
    use_numba : bool
        Compiled kernel or its numpy twin.

    Returns
    -------
    ndarray, shape (n_depth, D, D)
    """
    a, b, cutting = dde.sd_blocks(depths)
    fn = kernels.sd_transition if use_numba else kernels.sd_transition_numpy
    return fn(np.ascontiguousarray(a), np.ascontiguousarray(b), dde.cd, dde.r, dde.delta, dde.dt,
              cutting, dde.a_free)
