"""Hot loops of the rotor domain (numba), each with a pure-numpy twin used by the tests."""

from __future__ import annotations

import numba
import numpy as np

# no_cfunc_wrapper: called from Python only (numba would also build a C-callback wrapper for
# every jitted function, a fixed cost of the first, cold compile)
_njit = numba.njit(cache=True, no_cfunc_wrapper=True)


# --------------------------------------------------------------------------- modal FRF sums
# Receptance by modal superposition (spindle_dyn.rotor.response.frf_modal):
#     H[f, c] = sum_j residues[j, c] / (i omega_f - lam_j)
# omega (n_f,) rad/s, lam (m,) complex poles, residues (m, k) complex (k = n_out * n_in pairs).


@_njit
def modal_frf_kernel(omega, lam, residues):
    """Modal superposition sum (numba); twin: :func:`modal_frf_numpy`.

    Real arithmetic with the frequency loop innermost (vectorised). A conjugate pair of poles
    (``lam[j + 1] == conj(lam[j])`` with ``Im lam[j] > 0``, as LAPACK returns the eigenvalues of
    a real matrix) is summed as one second-order term, ``(i w (r1 + r2) - (r1 conj(l) + r2 l))
    / ((|l|^2 - w^2) - 2 i w Re l)``: one division per pair and frequency instead of two. The
    same sum up to round-off (tested against the twin); any other pole is summed alone.
    """
    nf = omega.shape[0]
    m, k = residues.shape
    outr = np.zeros((k, nf))
    outi = np.zeros((k, nf))
    dr = np.empty(nf)
    di = np.empty(nf)
    j = 0
    while j < m:
        lj = lam[j]
        if j + 1 < m and lj.imag > 0.0 and lam[j + 1] == lj.conjugate():
            a2 = lj.real * lj.real + lj.imag * lj.imag
            lr = lj.real
            for f in range(nf):
                w = omega[f]
                p = a2 - w * w
                q = -2.0 * w * lr
                s = 1.0 / (p * p + q * q)
                dr[f] = p * s
                di[f] = -q * s
            for c in range(k):
                r1 = residues[j, c]
                r2 = residues[j + 1, c]
                sr = r1 + r2
                cst = -(r1 * lj.conjugate() + r2 * lj)
                orr = outr[c]
                oi = outi[c]
                for f in range(nf):
                    w = omega[f]
                    nr = cst.real - w * sr.imag
                    ni = cst.imag + w * sr.real
                    orr[f] += nr * dr[f] - ni * di[f]
                    oi[f] += nr * di[f] + ni * dr[f]
            j += 2
        else:
            x = -lj.real
            li = lj.imag
            for f in range(nf):
                y = omega[f] - li
                s = 1.0 / (x * x + y * y)
                dr[f] = x * s
                di[f] = -y * s
            for c in range(k):
                rr = residues[j, c].real
                ri = residues[j, c].imag
                orr = outr[c]
                oi = outi[c]
                for f in range(nf):
                    orr[f] += rr * dr[f] - ri * di[f]
                    oi[f] += rr * di[f] + ri * dr[f]
            j += 1
    out = np.empty((nf, k), dtype=np.complex128)
    for f in range(nf):
        for c in range(k):
            out[f, c] = complex(outr[c, f], outi[c, f])
    return out


def modal_frf_numpy(omega, lam, residues):
    """Pure-numpy twin of :func:`modal_frf_kernel`."""
    return (1.0 / (1j * np.asarray(omega)[:, None] - np.asarray(lam)[None, :])) @ residues
