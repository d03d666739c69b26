"""Hot loops of the rotor domain (numba), each with a pure-numpy twin used by the tests."""

from __future__ import annotations

import numba
import numpy as np

_njit = numba.njit(cache=True)


# --------------------------------------------------------------------------- modal FRF sums
# Receptance by modal superposition (spindle_dyn.rotor.response.frf_modal):
#     H[f, c] = sum_j residues[j, c] / (i omega_f - lam_j)
# omega (n_f,) rad/s, lam (m,) complex poles, residues (m, k) complex (k = n_out * n_in pairs).


@_njit
def modal_frf_kernel(omega, lam, residues):
    """Modal superposition sum (numba); twin: :func:`modal_frf_numpy`."""
    nf = omega.shape[0]
    m, k = residues.shape
    out = np.zeros((nf, k), dtype=np.complex128)
    for f in range(nf):
        iw = 1j * omega[f]
        for j in range(m):
            d = 1.0 / (iw - lam[j])
            for c in range(k):
                out[f, c] += residues[j, c] * d
    return out


def modal_frf_numpy(omega, lam, residues):
    """Pure-numpy twin of :func:`modal_frf_kernel`."""
    return (1.0 / (1j * np.asarray(omega)[:, None] - np.asarray(lam)[None, :])) @ residues
