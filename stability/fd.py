"""First-order full-discretization (Ding, Zhu, Zhang & Ding 2010, Int. J. Mach. Tools Manuf.
50:502-509).

The milling DDE is written ``x' = A0 x + Ap(t) x + sum_j B_j(t) y(t - tau_j)``. Over each step
the constant part A0 is integrated exactly while the state, the delayed state and the periodic
coefficients are interpolated linearly between the nodes, which gives the implicit map
``(I - F_{k+1}) x_{k+1} = (e^{A0 dt} + F_k) x_k + D_0 y_{k-r} + D_1 y_{k-r+1}`` (Ding et al.
eqs. 11-17; the inverse is taken exactly). The exponential integrals depend only on A0 and dt,
so they are computed once per speed.

The periodic coefficient is sampled at the nodes (``sampling='nodal'``, as published) or, by
default, averaged over the half steps around each node (``'average'``): with low radial
immersion the tooth enters inside a step and nodal sampling converges only to first order.
"""

from __future__ import annotations

import numpy as np

from chatterkit.errors import InputError
from stability import _lobe_kernels as kernels
from stability.milling_dde import MillingDDE

DEFAULT_STEPS = 60
SAMPLINGS = ("average", "nodal")


def milling_transition(dde: MillingDDE, depths, sampling: str = "average",
                       use_numba: bool = True) -> np.ndarray:
    """FD transition matrices of the milling DDE over one period for several axial depths.

    Parameters
    ----------
    dde : MillingDDE
        The milling DDE at one speed.
    depths : array_like
        Axial depths of cut (m), >= 0.
    sampling : {'average', 'nodal'}
        How the periodic coefficient is sampled at the nodes.
    use_numba : bool
        Compiled kernel or its numpy twin.

    Returns
    -------
    ndarray, shape (n_depth, D, D)
    """
    if sampling not in SAMPLINGS:
        raise InputError("sampling", sampling, "'average' or 'nodal'")
    ap, b, active = dde.fd_blocks(depths, sampling)
    fn = kernels.fd_transition if use_numba else kernels.fd_transition_numpy
    return fn(dde.a_free, np.ascontiguousarray(ap), np.ascontiguousarray(b), dde.cd, dde.r,
              dde.delta, dde.dt, active)
