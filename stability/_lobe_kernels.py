"""Hot loops of the stability package (numba), each with a pure-numpy twin for the tests.

- :func:`expm_small` / :func:`expm_small_numpy`: matrix exponential of a small dense matrix
  (scaling and squaring with a diagonal (6, 6) Pade approximant; the truncation error is below
  1e-16 once ``||X||_1 <= 0.5``).
- :func:`vanloan` / :func:`vanloan_numpy`: the integrals ``Phi_k = int_0^dt e^{A (dt - s)} s^k ds``
  (k = 0 .. order) from one exponential of a block-bidiagonal matrix (Van Loan 1978).
- :func:`sd_transition` / :func:`sd_transition_numpy`: first-order semi-discretization
  transition matrix over one period of ``x' = A(t) x + sum_j B_j(t) y(t - tau_j)``,
  ``y = Cd x`` (Insperger & Stepan 2004).
- :func:`fd_transition` / :func:`fd_transition_numpy`: first-order full-discretization
  transition matrix of ``x' = (A0 + Ap(t)) x + sum_j B_j(t) y(t - tau_j)`` (Ding et al. 2010).
- :func:`sd_spectrum_unit` / :func:`sd_spectrum_blocks`: the lobe engine's sd spectrum of a
  batch of depths in one call (period maps, per-map deflation, :func:`hess_eigvals` of the
  small deflated maps); checked against :func:`sd_transition` and ``numpy.linalg.eigvals``.

State of the discrete map (both methods): ``z_i = [x_i, y_{i-1}, ..., y_{i-R}]`` with
``R = max_j r_j``; the delayed value over step i is the straight line through ``y_{i-r_j}`` and
``y_{i-r_j+1}`` evaluated at ``t - tau_j`` (``delta_j = r_j dt - tau_j`` in [-dt/2, dt/2)).
"""

from __future__ import annotations

import math

import numba
import numpy as np

_PADE6 = np.array([1.0, 0.5, 5.0 / 44.0, 1.0 / 66.0, 1.0 / 792.0, 1.0 / 15840.0, 1.0 / 665280.0])


# --------------------------------------------------------------------------- exponential
@numba.njit(cache=True)
def expm_small(x):
    """exp(x) of a small square float64 matrix (scaling and squaring, Pade (6, 6))."""
    n = x.shape[0]
    norm = 0.0
    for j in range(n):
        s = 0.0
        for i in range(n):
            s += abs(x[i, j])
        if s > norm:
            norm = s
    sq = 0
    if norm > 0.5:
        sq = int(math.ceil(math.log2(norm / 0.5)))
    xs = x / (2.0 ** sq)
    ident = np.eye(n)
    num = ident * _PADE6[0]
    den = ident * _PADE6[0]
    p = ident.copy()
    sign = 1.0
    for k in range(1, 7):
        p = p @ xs
        sign = -sign
        num = num + _PADE6[k] * p
        den = den + (sign * _PADE6[k]) * p
    e = np.linalg.solve(den, num)
    for _ in range(sq):
        e = e @ e
    return e


def expm_small_numpy(x):
    """Pure-numpy twin of :func:`expm_small`."""
    x = np.asarray(x, dtype=float)
    n = x.shape[0]
    norm = np.abs(x).sum(axis=0).max()
    sq = int(np.ceil(np.log2(norm / 0.5))) if norm > 0.5 else 0
    xs = x / 2.0 ** sq
    num = np.eye(n) * _PADE6[0]
    den = np.eye(n) * _PADE6[0]
    p = np.eye(n)
    for k in range(1, 7):
        p = p @ xs
        num = num + _PADE6[k] * p
        den = den + (-1) ** k * _PADE6[k] * p
    e = np.linalg.solve(den, num)
    for _ in range(sq):
        e = e @ e
    return e


@numba.njit(cache=True)
def vanloan(a, dt, order):
    """Phi_k = int_0^dt e^{a (dt - s)} s^k ds for k = 0..order, plus e^{a dt}.

    Returns
    -------
    ndarray, shape (order + 2, d, d)
        [e^{a dt}, Phi_0, Phi_1, ..., Phi_order].
    """
    d = a.shape[0]
    nb = order + 2
    big = np.zeros((nb * d, nb * d))
    for i in range(d):
        for j in range(d):
            big[i, j] = a[i, j] * dt
    for b in range(nb - 1):
        for i in range(d):
            big[b * d + i, (b + 1) * d + i] = dt
    e = expm_small(big)
    out = np.empty((nb, d, d))
    fact = 1.0
    for b in range(nb):
        if b >= 2:
            fact *= (b - 1)
        for i in range(d):
            for j in range(d):
                out[b, i, j] = e[i, b * d + j] * fact
    return out


def vanloan_numpy(a, dt, order):
    """Pure-numpy twin of :func:`vanloan` (uses scipy's expm)."""
    from scipy.linalg import expm

    a = np.asarray(a, dtype=float)
    d = a.shape[0]
    nb = order + 2
    big = np.zeros((nb * d, nb * d))
    big[:d, :d] = a
    for b in range(nb - 1):
        big[b * d:(b + 1) * d, (b + 1) * d:(b + 2) * d] = np.eye(d)
    e = expm(big * dt)
    out = np.empty((nb, d, d))
    for b in range(nb):
        out[b] = e[:d, b * d:(b + 1) * d] * math.factorial(max(b - 1, 0))
    return out


@numba.njit(cache=True)
def sd_phis(a, dt):
    """e^{a dt}, int_0^dt e^{a (dt-s)} ds and int_0^dt e^{a (dt-s)} s ds (d x d each).

    Taylor series at a scaled step h = dt / 2^s with ||a h||_1 <= 1/4 (summed until a term
    falls below 1e-18 in norm, at most 24 terms), then the doubling formulas ``E(2h) = E^2``, ``F1(2h) = E F1 + F1``,
    ``F2(2h) = E F2 + h F1 + F2``. Same result as :func:`vanloan` with order 1, with d x d
    products only.
    """
    d = a.shape[0]
    norm = 0.0
    for j in range(d):
        s = 0.0
        for i in range(d):
            s += abs(a[i, j])
        if s > norm:
            norm = s
    sq = 0
    if norm * dt > 0.25:
        sq = int(math.ceil(math.log2(norm * dt / 0.25)))
    h = dt / (2.0 ** sq)
    # element loops instead of array expressions and array-to-array slice assignments: each of
    # those costs numba seconds of compilation on a fresh install (cold cache), no speed here
    x = np.empty((d, d))
    e = np.zeros((d, d))
    s1 = np.zeros((d, d))
    s2 = np.zeros((d, d))
    term = np.zeros((d, d))
    for i in range(d):
        for j in range(d):
            x[i, j] = a[i, j] * h
        e[i, i] = 1.0
        s1[i, i] = 1.0
        s2[i, i] = 0.5
        term[i, i] = 1.0
    tmp = np.empty((d, d))
    for n in range(1, 25):
        # term <- term @ x / n
        for i in range(d):
            for j in range(d):
                acc = 0.0
                for k in range(d):
                    acc += term[i, k] * x[k, j]
                tmp[i, j] = acc / n
        tnorm = 0.0
        for i in range(d):
            for j in range(d):
                term[i, j] = tmp[i, j]
                tnorm += abs(tmp[i, j])
        c1 = 1.0 / (n + 1)
        c2 = c1 / (n + 2)
        for i in range(d):
            for j in range(d):
                e[i, j] += term[i, j]
                s1[i, j] += term[i, j] * c1
                s2[i, j] += term[i, j] * c2
        if tnorm < 1e-18:
            break
    f1 = np.empty((d, d))
    f2 = np.empty((d, d))
    for i in range(d):
        for j in range(d):
            f1[i, j] = s1[i, j] * h
            f2[i, j] = s2[i, j] * (h * h)
    t1 = np.empty((d, d))
    t2 = np.empty((d, d))
    t3 = np.empty((d, d))
    for _ in range(sq):
        for i in range(d):
            for j in range(d):
                a1 = 0.0
                a2 = 0.0
                a3 = 0.0
                for k in range(d):
                    eik = e[i, k]
                    a1 += eik * f1[k, j]
                    a2 += eik * f2[k, j]
                    a3 += eik * e[k, j]
                t1[i, j] = a1
                t2[i, j] = a2
                t3[i, j] = a3
        for i in range(d):
            for j in range(d):
                f2[i, j] = t2[i, j] + h * f1[i, j] + f2[i, j]
                f1[i, j] = t1[i, j] + f1[i, j]
                e[i, j] = t3[i, j]
        h = 2.0 * h
    return e, f1, f2


# --------------------------------------------------------------------------- helpers
@numba.njit(cache=True)
def _mm(a, b):
    """a @ b for small dense blocks (explicit loops; BLAS dispatch costs more at this size)."""
    n, q = a.shape
    ncol = b.shape[1]
    out = np.zeros((n, ncol))
    for i in range(n):
        for k in range(q):
            c = a[i, k]
            if c != 0.0:
                for j in range(ncol):
                    out[i, j] += c * b[k, j]
    return out


@numba.njit(cache=True)
def _inv_small(a):
    """Inverse of a small dense matrix by Gauss-Jordan elimination with partial pivoting."""
    n = a.shape[0]
    w = a.copy()
    inv = np.eye(n)
    for c in range(n):
        piv = c
        best = abs(w[c, c])
        for i in range(c + 1, n):
            if abs(w[i, c]) > best:
                best = abs(w[i, c])
                piv = i
        if piv != c:
            for j in range(n):
                tmp = w[c, j]
                w[c, j] = w[piv, j]
                w[piv, j] = tmp
                tmp = inv[c, j]
                inv[c, j] = inv[piv, j]
                inv[piv, j] = tmp
        pv = w[c, c]
        for j in range(n):
            w[c, j] /= pv
            inv[c, j] /= pv
        for i in range(n):
            if i != c:
                f = w[i, c]
                if f != 0.0:
                    for j in range(n):
                        w[i, j] -= f * w[c, j]
                        inv[i, j] -= f * inv[c, j]
    return inv


@numba.njit(cache=True)
def _mul_acc(out, coef, src):
    """out += coef @ src for small dense blocks (explicit loops)."""
    n_out, n_in = coef.shape
    ncol = src.shape[1]
    for i in range(n_out):
        for k in range(n_in):
            c = coef[i, k]
            if c != 0.0:
                for col in range(ncol):
                    out[i, col] += c * src[k, col]


@numba.njit(cache=True)
def _mul_acc_cols(out, coef, src, d, lo, hi):
    """out += coef @ src on the columns [0, d) and [lo, hi) only (the others of src are zero)."""
    n_out, n_in = coef.shape
    # unsigned column indices: no negative-index wraparound in the loops, so they vectorize
    u_d, u_lo, u_hi = numba.uint64(d), numba.uint64(lo), numba.uint64(hi)
    for i in range(n_out):
        for k in range(n_in):
            c = coef[i, k]
            if c != 0.0:
                for col in range(u_d):
                    out[i, col] += c * src[k, col]
                for col in range(u_lo, u_hi):
                    out[i, col] += c * src[k, col]


@numba.njit(cache=True)
def _march(phi0_steps, c0_steps, c1_steps, inv_steps, cd, r, active, use_inv, d, p, big_r, m,
           phi0_free, out):
    """Product of the m step maps, kept as the history of the state rows, written to ``out``
    (dim, dim).

    ``Y[R + k]`` holds the rows of y_k = cd x_k (as linear functions of the initial state
    z_0 = [x_0, y_{-1}, ..., y_{-R}]); ``Y[R - j]`` are the unit rows of y_{-j}. The rows are
    non-zero only on the columns of x_0 and of the initial history samples read so far (a
    cutting step reads y_{k - r_j} and y_{k - r_j + 1}): the products run over that support
    [0, d) + [lo, hi) only (the same sums as over all columns, without the exact zeros; a cut
    that spends a fraction of the period in the material touches that fraction of the history).
    """
    dim = d + big_r * p
    nj = r.shape[0]
    x = np.zeros((d, dim))
    for i in range(d):
        x[i, i] = 1.0
    hist = np.zeros((m + big_r + 1, p, dim))
    for j in range(1, big_r + 1):
        for i in range(p):
            hist[big_r - j, i, d + (j - 1) * p + i] = 1.0
    _mul_acc(hist[big_r], cd, x)
    new_x = np.zeros((d, dim))
    tmp = np.zeros((d, dim))
    lo = dim                  # support of the history columns touched so far: [lo, hi)
    hi = d
    for k in range(m):
        if active[k]:
            for j in range(nj):
                for idx in (big_r + k - r[j], big_r + k - r[j] + 1):
                    if idx < big_r:
                        c_lo = d + (big_r - idx - 1) * p
                        if c_lo < lo:
                            lo = c_lo
                        if c_lo + p > hi:
                            hi = c_lo + p
        lo_c = lo if lo > d else d
        for i in range(d):
            for col in range(d):
                new_x[i, col] = 0.0
            for col in range(lo_c, hi):
                new_x[i, col] = 0.0
        if active[k]:
            _mul_acc_cols(new_x, phi0_steps[k], x, d, lo_c, hi)
            for j in range(nj):
                _mul_acc_cols(new_x, c0_steps[k, j], hist[big_r + k - r[j]], d, lo_c, hi)
                _mul_acc_cols(new_x, c1_steps[k, j], hist[big_r + k - r[j] + 1], d, lo_c, hi)
            if use_inv:
                for i in range(d):
                    for col in range(d):
                        tmp[i, col] = 0.0
                    for col in range(lo_c, hi):
                        tmp[i, col] = 0.0
                _mul_acc_cols(tmp, inv_steps[k], new_x, d, lo_c, hi)
                for i in range(d):
                    for col in range(d):
                        new_x[i, col] = tmp[i, col]
                    for col in range(lo_c, hi):
                        new_x[i, col] = tmp[i, col]
        else:
            _mul_acc_cols(new_x, phi0_free, x, d, lo_c, hi)
        # element copies, not slice assignments (those cost seconds of cold compilation)
        for i in range(d):
            for col in range(d):
                x[i, col] = new_x[i, col]
            for col in range(lo_c, hi):
                x[i, col] = new_x[i, col]
        _mul_acc_cols(hist[big_r + k + 1], cd, x, d, lo_c, hi)
    for i in range(d):
        for col in range(dim):
            out[i, col] = x[i, col]
    for j in range(1, big_r + 1):
        src = hist[big_r + m - j]
        for i in range(p):
            for col in range(dim):
                out[d + (j - 1) * p + i, col] = src[i, col]


# --------------------------------------------------------------------------- semi-discretization
@numba.njit(cache=True)
def sd_transition(a, b, cd, r, delta, dt, cutting, a_free):
    """First-order SD transition matrices over one period, for a batch of parameter sets.

    Parameters
    ----------
    a : (nb, m, d, d) float64
        Interval-averaged A_i (only used where ``cutting``).
    b : (nb, m, J, d, p) float64
        Interval-averaged B_ij of each delay (only used where ``cutting``).
    cd : (p, d) float64
        Delayed output y = cd x.
    r : (J,) int64
        r_j = round(tau_j / dt) >= 1.
    delta : (J,) float64
        r_j dt - tau_j (s).
    dt : float
        Step (s).
    cutting : (nb, m) bool
        False where A_i = a_free and B_i = 0 (free vibration).
    a_free : (d, d) float64

    Returns
    -------
    (nb, D, D) float64 with D = d + max(r) p.
    """
    nb, d = a.shape[0], a.shape[2]
    p = b.shape[4]
    dim = d + _max_delay(r) * p
    out = np.empty((nb, dim, dim))
    _sd_maps_into(a, b, cd, r, delta, dt, cutting, a_free, out)
    return out


@numba.njit(cache=True)
def _max_delay(r):
    """max_j r_j (a loop: a literal 0 start would compile :func:`_march` twice)."""
    big_r = r[0]
    for j in range(1, r.shape[0]):
        if r[j] > big_r:
            big_r = r[j]
    return big_r


@numba.njit(cache=True)
def _sd_maps_into(a, b, cd, r, delta, dt, cutting, a_free, out):
    """The body shared by :func:`sd_transition` and :func:`sd_spectrum_blocks`: the period map
    of each parameter set of the batch, written to ``out`` (nb, D, D)."""
    nb, m, d = a.shape[0], a.shape[1], a.shape[2]
    nj, p = b.shape[2], b.shape[4]
    big_r = _max_delay(r)
    phi0_free, _, _ = sd_phis(np.ascontiguousarray(a_free), dt)
    phi0 = np.zeros((m, d, d))
    c0 = np.zeros((m, nj, d, p))
    c1 = np.zeros((m, nj, d, p))
    inv = np.zeros((1, d, d))
    for ib in range(nb):
        _sd_step_maps_one(a[ib], b[ib], delta, dt, cutting[ib], phi0, c0, c1)
        _march(phi0, c0, c1, inv, cd, r, cutting[ib], False, d, p, big_r, m, phi0_free, out[ib])


@numba.njit(cache=True)
def _sd_step_maps_one(a, b, delta, dt, cutting, phi0, c0, c1):
    """SD step maps of one parameter set, written into phi0 (m, d, d), c0 and c1 (m, J, d, p)."""
    m, d = a.shape[0], a.shape[1]
    nj, p = b.shape[1], b.shape[3]
    for i in range(m):
        if cutting[i]:
            e, f1, f2 = sd_phis(a[i].copy(), dt)
            for ii in range(d):
                for jj in range(d):
                    phi0[i, ii, jj] = e[ii, jj]
            for j in range(nj):
                s0 = 1.0 - delta[j] / dt
                s1 = delta[j] / dt
                for ii in range(d):
                    for jj in range(p):
                        acc0 = 0.0
                        acc1 = 0.0
                        for kk in range(d):
                            bkj = b[i, j, kk, jj]
                            acc0 += (f1[ii, kk] * s0 - f2[ii, kk] / dt) * bkj
                            acc1 += (f1[ii, kk] * s1 + f2[ii, kk] / dt) * bkj
                        c0[i, j, ii, jj] = acc0
                        c1[i, j, ii, jj] = acc1


@numba.njit(cache=True)
def sd_step_maps(a, b, delta, dt, cutting):
    """SD step maps of a batch: phi0 (nb, m, d, d), c0 and c1 (nb, m, J, d, p).

    Step i maps ``x_{i+1} = phi0_i x_i + sum_j (c0_ij y_{i-r_j} + c1_ij y_{i-r_j+1})`` (only
    where ``cutting``; elsewhere the free exponential applies). Inputs as in
    :func:`sd_transition`. Used by :func:`period_apply` (the period map applied to vectors
    without forming it).
    """
    nb, m, d = a.shape[0], a.shape[1], a.shape[2]
    nj, p = b.shape[2], b.shape[4]
    phi0 = np.zeros((nb, m, d, d))
    c0 = np.zeros((nb, m, nj, d, p))
    c1 = np.zeros((nb, m, nj, d, p))
    for ib in range(nb):
        _sd_step_maps_one(a[ib], b[ib], delta, dt, cutting[ib], phi0[ib], c0[ib], c1[ib])
    return phi0, c0, c1


@numba.njit(cache=True)
def period_apply(phi0, c0, c1, inv, cd, r, active, use_inv, phi0_free, z):
    """The period map applied to the columns of ``z`` (D, ncol), without forming it.

    Same recursion as the dense transition (:func:`sd_transition`, :func:`fd_transition`) on a
    block of vectors: cost ``O(m d (d + 2 J p) ncol)`` instead of ``O(m d D)`` per column
    for the dense map plus its eigen-solve. ``phi0`` (m, d, d), ``c0``/``c1`` (m, J, d, p) and
    ``inv`` (m, d, d; used with ``use_inv``, the implicit FD step) from :func:`sd_step_maps` or
    :func:`fd_step_maps`; ``active`` (m,) marks the cutting steps.
    """
    m, d = phi0.shape[0], phi0.shape[1]
    nj, p = c0.shape[1], c0.shape[3]
    big_r = r[0]
    for j in range(1, nj):
        if r[j] > big_r:
            big_r = r[j]
    ncol = z.shape[1]
    x = np.zeros((d, ncol))
    for i in range(d):
        for col in range(ncol):
            x[i, col] = z[i, col]
    hist = np.zeros((m + big_r + 1, p, ncol))
    for j in range(1, big_r + 1):
        for i in range(p):
            for col in range(ncol):
                hist[big_r - j, i, col] = z[d + (j - 1) * p + i, col]
    _mul_acc(hist[big_r], cd, x)
    new_x = np.zeros((d, ncol))
    tmp = np.zeros((d, ncol))
    for k in range(m):
        new_x[:, :] = 0.0
        if active[k]:
            _mul_acc(new_x, phi0[k], x)
            for j in range(nj):
                _mul_acc(new_x, c0[k, j], hist[big_r + k - r[j]])
                _mul_acc(new_x, c1[k, j], hist[big_r + k - r[j] + 1])
            if use_inv:
                tmp[:, :] = 0.0
                _mul_acc(tmp, inv[k], new_x)
                for i in range(d):
                    for col in range(ncol):
                        new_x[i, col] = tmp[i, col]
        else:
            _mul_acc(new_x, phi0_free, x)
        for i in range(d):
            for col in range(ncol):
                x[i, col] = new_x[i, col]
        _mul_acc(hist[big_r + k + 1], cd, x)
    out = np.empty((d + big_r * p, ncol))
    for i in range(d):
        for col in range(ncol):
            out[i, col] = x[i, col]
    for j in range(1, big_r + 1):
        src = hist[big_r + m - j]
        for i in range(p):
            for col in range(ncol):
                out[d + (j - 1) * p + i, col] = src[i, col]
    return out


def _step_matrix(dim, d, p, big_r, x_map, delay_maps, cd):
    """Dense step matrix G for the numpy twins: x_{i+1} = x_map x_i + sum delay terms."""
    g = np.zeros((dim, dim))
    g[:d, :d] = x_map
    for (k, coef) in delay_maps:      # coefficient on y_{i-k}
        if k == 0:
            g[:d, :d] += coef @ cd
        else:
            g[:d, d + (k - 1) * p: d + k * p] += coef
    g[d:d + p, :d] = cd
    for k in range(2, big_r + 1):
        g[d + (k - 1) * p: d + k * p, d + (k - 2) * p: d + (k - 1) * p] = np.eye(p)
    return g


def sd_transition_numpy(a, b, cd, r, delta, dt, cutting, a_free):
    """Pure-numpy twin of :func:`sd_transition` (dense step matrices, scipy expm)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    nb, m, d = a.shape[:3]
    nj, p = b.shape[2], b.shape[4]
    big_r = int(np.max(r))
    dim = d + big_r * p
    out = np.empty((nb, dim, dim))
    for ib in range(nb):
        prod = np.eye(dim)
        for i in range(m):
            ai = a[ib, i] if cutting[ib, i] else a_free
            ph = vanloan_numpy(ai, dt, 1)
            maps = []
            if cutting[ib, i]:
                for j in range(nj):
                    w0 = ph[1] * (1.0 - delta[j] / dt) - ph[2] / dt
                    w1 = ph[1] * (delta[j] / dt) + ph[2] / dt
                    maps += [(int(r[j]), w0 @ b[ib, i, j]), (int(r[j]) - 1, w1 @ b[ib, i, j])]
            prod = _step_matrix(dim, d, p, big_r, ph[0], maps, cd) @ prod
        out[ib] = prod
    return out


# --------------------------------------------------------------------------- full-discretization
@numba.njit(cache=True)
def fd_transition(a0, ap, b, cd, r, delta, dt, active):
    """First-order FD transition matrices over one period (Ding et al. 2010), batched.

    Parameters
    ----------
    a0 : (d, d) float64
        Constant part of A(t).
    ap : (nb, m + 1, d, d) float64
        Periodic part of A(t) at the nodes t_0 .. t_m (node m = node 0 of the next period).
    b : (nb, m + 1, J, d, p) float64
        B_j(t) at the nodes.
    cd, r, delta, dt
        As in :func:`sd_transition`.
    active : (nb, m) bool
        False where ap and b vanish at both ends of step k (free vibration).

    Returns
    -------
    (nb, D, D) float64.
    """
    nb, m1, d = ap.shape[0], ap.shape[1], ap.shape[2]
    m = m1 - 1
    nj, p = b.shape[2], b.shape[4]
    big_r = r[0]
    for j in range(1, nj):
        if r[j] > big_r:
            big_r = r[j]
    dim = d + big_r * p
    out = np.empty((nb, dim, dim))
    ph = vanloan(np.ascontiguousarray(a0), dt, 2)
    e0 = ph[0].copy()
    phi0 = np.zeros((m, d, d))
    c0 = np.zeros((m, nj, d, p))
    c1 = np.zeros((m, nj, d, p))
    inv = np.zeros((m, d, d))
    for ib in range(nb):
        _fd_step_maps_one(ph, ap[ib], b[ib], delta, dt, active[ib], phi0, c0, c1, inv)
        _march(phi0, c0, c1, inv, cd, r, active[ib], True, d, p, big_r, m, e0, out[ib])
    return out


@numba.njit(cache=True)
def _fd_step_maps_one(ph, ap, b, delta, dt, active, phi0, c0, c1, inv):
    """FD step maps of one parameter set (``ph`` = :func:`vanloan` of A0 with order 2)."""
    m, d = ap.shape[0] - 1, ap.shape[1]
    nj = b.shape[1]
    e0, f1, f2, f3 = ph[0].copy(), ph[1].copy(), ph[2].copy(), ph[3].copy()
    h = dt
    ident = np.eye(d)
    for k in range(m):
        if active[k]:
            ak = ap[k].copy()
            da = ap[k + 1] - ak
            f2a = _mm(f2, ak)
            f3d = _mm(f3, da)
            f2d = _mm(f2, da)
            fnext = f2a / h + f3d / (h * h)
            fcur = _mm(f1, ak) - f2a / h + f2d / h - f3d / (h * h)
            phi0[k] = e0 + fcur
            for j in range(nj):
                bk = b[k, j].copy()
                db = b[k + 1, j] - bk
                s = delta[j] / h
                f1b = _mm(f1, bk)
                f2b = _mm(f2, bk)
                f2db = _mm(f2, db)
                f3db = _mm(f3, db)
                c1[k, j] = f1b * s + f2b / h + f2db * (s / h) + f3db / (h * h)
                c0[k, j] = f1b * (1.0 - s) + f2db * ((1.0 - s) / h) - f2b / h - f3db / (h * h)
            inv[k] = _inv_small(ident - fnext)


@numba.njit(cache=True)
def fd_step_maps(a0, ap, b, delta, dt, active):
    """FD step maps of a batch: phi0 (nb, m, d, d), c0, c1 (nb, m, J, d, p), inv (nb, m, d, d)
    and the free step e^{A0 dt} (d, d); inputs as in :func:`fd_transition`."""
    nb, m1, d = ap.shape[0], ap.shape[1], ap.shape[2]
    m = m1 - 1
    nj, p = b.shape[2], b.shape[4]
    ph = vanloan(np.ascontiguousarray(a0), dt, 2)
    phi0 = np.zeros((nb, m, d, d))
    c0 = np.zeros((nb, m, nj, d, p))
    c1 = np.zeros((nb, m, nj, d, p))
    inv = np.zeros((nb, m, d, d))
    for ib in range(nb):
        _fd_step_maps_one(ph, ap[ib], b[ib], delta, dt, active[ib], phi0[ib], c0[ib], c1[ib], inv[ib])
    return phi0, c0, c1, inv, ph[0].copy()


def fd_transition_numpy(a0, ap, b, cd, r, delta, dt, active):
    """Pure-numpy twin of :func:`fd_transition`."""
    ap, b = np.asarray(ap, float), np.asarray(b, float)
    nb, m1, d = ap.shape[:3]
    m = m1 - 1
    nj, p = b.shape[2], b.shape[4]
    big_r = int(np.max(r))
    dim = d + big_r * p
    e0, f1, f2, f3 = vanloan_numpy(a0, dt, 2)
    h = dt
    out = np.empty((nb, dim, dim))
    for ib in range(nb):
        prod = np.eye(dim)
        for k in range(m):
            ak, da = ap[ib, k], ap[ib, k + 1] - ap[ib, k]
            fnext = f2 @ ak / h + f3 @ da / h ** 2
            fcur = f1 @ ak - f2 @ ak / h + f2 @ da / h - f3 @ da / h ** 2
            maps = []
            for j in range(nj):
                bk, db = b[ib, k, j], b[ib, k + 1, j] - b[ib, k, j]
                s = delta[j] / h
                c1 = f1 @ bk * s + f2 @ (bk / h + db * s / h) + f3 @ db / h ** 2
                c0 = f1 @ bk * (1 - s) + f2 @ (db * (1 - s) / h - bk / h) - f3 @ db / h ** 2
                maps += [(int(r[j]), c0), (int(r[j]) - 1, c1)]
            g = _step_matrix(dim, d, p, big_r, e0 + fcur, maps, cd)
            inv = np.linalg.inv(np.eye(d) - fnext)
            g[:d, :] = inv @ g[:d, :]
            prod = g @ prod
        out[ib] = prod
    return out


# --------------------------------------------------------------------------- Arnoldi
@numba.njit(cache=True)
def arnoldi(phi, v0, k):
    """k Arnoldi steps on each matrix of a batch (classical Gram-Schmidt, re-orthogonalized once).

    Parameters
    ----------
    phi : (nb, n, n) float64
    v0 : (n,) float64
        Start vector (normalized here).
    k : int
        Krylov dimension, <= n.

    Returns
    -------
    q : (nb, k + 1, n) float64
        Orthonormal Krylov basis (rows).
    h : (nb, k + 1, k) float64
        Hessenberg matrices, ``phi q[:k].T = q.T h``.
    breakdown : (nb,) bool
        True where a Krylov vector vanished (``h[j + 1, j] <= 1e-200``).
    """
    nb, n = phi.shape[0], phi.shape[1]
    q = np.zeros((nb, k + 1, n))
    h = np.zeros((nb, k + 1, k))
    breakdown = np.zeros(nb, dtype=np.bool_)
    nrm0 = math.sqrt(np.sum(v0 * v0))
    w = np.empty(n)
    c = np.empty(k)
    for ib in range(nb):
        for i in range(n):
            q[ib, 0, i] = v0[i] / nrm0
        for j in range(k):
            for i in range(n):
                acc = 0.0
                for l in range(n):
                    acc += phi[ib, i, l] * q[ib, j, l]
                w[i] = acc
            for _ in range(2):
                for t in range(j + 1):
                    acc = 0.0
                    for i in range(n):
                        acc += q[ib, t, i] * w[i]
                    c[t] = acc
                for t in range(j + 1):
                    ct = c[t]
                    for i in range(n):
                        w[i] -= ct * q[ib, t, i]
                    h[ib, t, j] += ct
            nrm = math.sqrt(np.sum(w * w))
            h[ib, j + 1, j] = nrm
            if nrm <= 1e-200:
                breakdown[ib] = True
                nrm = 1.0
            for i in range(n):
                q[ib, j + 1, i] = w[i] / nrm
    return q, h, breakdown


def arnoldi_numpy(phi, v0, k):
    """Pure-numpy twin of :func:`arnoldi` (batched matmuls)."""
    phi = np.asarray(phi, float)
    nb, n, _ = phi.shape
    q = np.zeros((nb, k + 1, n))
    h = np.zeros((nb, k + 1, k))
    q[:, 0] = v0 / np.linalg.norm(v0)
    breakdown = np.zeros(nb, dtype=bool)
    for j in range(k):
        w = np.matmul(phi, q[:, j, :, None])[..., 0]
        for _ in range(2):
            c = np.matmul(q[:, :j + 1], w[:, :, None])[..., 0]
            w = w - np.matmul(c[:, None, :], q[:, :j + 1])[:, 0]
            h[:, :j + 1, j] += c
        nrm = np.linalg.norm(w, axis=1)
        h[:, j + 1, j] = nrm
        small = nrm <= 1e-200
        breakdown |= small
        q[:, j + 1] = w / np.where(small, 1.0, nrm)[:, None]
    return q, h, breakdown


# --------------------------------------------------------------------------- compiled spectrum
# (issue 12, speed) One call per batch of depths of the lobe engine's sd spectrum: the blocks
# (straight flutes: from the unit-depth blocks), the period maps (``_sd_step_maps_one`` and
# ``_march`` above, the same arithmetic as :func:`sd_transition`), the deflation of each map to
# the history columns the cut reads and, for small deflated maps, the eigenvalues and the three
# branch maxima. They live in this file, next to ``_march``, on purpose: numba's on-disk cache of
# a function is invalidated only by edits to its own source file, so a kernel in another module
# calling ``_march`` would keep a stale compiled copy of it after ``_march`` changes.
#
# The eigenvalues come from :func:`hess_eigvals`: balancing, reduction to Hessenberg form by
# stabilized elementary similarity transformations and the Francis double-shift QR iteration
# (the EISPACK ``balanc``/``elmhes``/``hqr`` sequence, Wilkinson & Reinsch 1971; as in Press et
# al., Numerical Recipes, 2nd ed., sec. 11.5-11.6). At the 10-50 rows of these maps LAPACK
# through numpy costs more in call overhead than in arithmetic; the routine reports failure
# (more than 60 iterations for one eigenvalue) instead of returning a wrong value, and the
# caller then falls back to ``numpy.linalg.eigvals``.


@numba.njit(cache=True)
def hess_eigvals(a_in, wr, wi):
    """Eigenvalues of the square float64 matrix ``a_in`` into ``wr`` (real parts) and ``wi``
    (imaginary parts); ``a_in`` is not modified. Returns False when the QR iteration did not
    converge (the values are then not to be used)."""
    n = a_in.shape[0]
    # 1-based work copy (the algorithm's indices as published)
    a = np.zeros((n + 1, n + 1))
    for i in range(n):
        for j in range(n):
            a[i + 1, j + 1] = a_in[i, j]
    # ---- balance (radix 2, exact in binary floating point)
    radix = 2.0
    sqrdx = radix * radix
    done = False
    sweeps = 0
    while not done and sweeps < 100:
        sweeps += 1
        done = True
        for i in range(1, n + 1):
            r = 0.0
            c = 0.0
            for j in range(1, n + 1):
                if j != i:
                    c += abs(a[j, i])
                    r += abs(a[i, j])
            if c != 0.0 and r != 0.0:
                g = r / radix
                f = 1.0
                s = c + r
                while c < g:
                    f *= radix
                    c *= sqrdx
                g = r * radix
                while c > g:
                    f /= radix
                    c /= sqrdx
                if (c + r) / f < 0.95 * s:
                    done = False
                    g = 1.0 / f
                    for j in range(1, n + 1):
                        a[i, j] *= g
                    for j in range(1, n + 1):
                        a[j, i] *= f
    # ---- Hessenberg form by elimination with pivoting
    for m in range(2, n):
        x = 0.0
        i = m
        for j in range(m, n + 1):
            if abs(a[j, m - 1]) > abs(x):
                x = a[j, m - 1]
                i = j
        if i != m:
            for j in range(m - 1, n + 1):
                t = a[i, j]
                a[i, j] = a[m, j]
                a[m, j] = t
            for j in range(1, n + 1):
                t = a[j, i]
                a[j, i] = a[j, m]
                a[j, m] = t
        if x != 0.0:
            for i2 in range(m + 1, n + 1):
                y = a[i2, m - 1]
                if y != 0.0:
                    y /= x
                    a[i2, m - 1] = y
                    for j in range(m, n + 1):
                        a[i2, j] -= y * a[m, j]
                    for j in range(1, n + 1):
                        a[j, m] += y * a[j, i2]
    for i in range(3, n + 1):
        for j in range(1, i - 1):
            a[i, j] = 0.0
    # ---- Francis double-shift QR on the Hessenberg matrix
    anorm = 0.0
    for i in range(1, n + 1):
        for j in range(max(i - 1, 1), n + 1):
            anorm += abs(a[i, j])
    nn = n
    t = 0.0
    p = q = r = s = w = x = y = z = 0.0
    while nn >= 1:
        its = 0
        while True:
            l = 1
            for ll in range(nn, 1, -1):
                s = abs(a[ll - 1, ll - 1]) + abs(a[ll, ll])
                if s == 0.0:
                    s = anorm
                if abs(a[ll, ll - 1]) + s == s:
                    a[ll, ll - 1] = 0.0
                    l = ll
                    break
            x = a[nn, nn]
            if l == nn:
                wr[nn - 1] = x + t
                wi[nn - 1] = 0.0
                nn -= 1
            else:
                y = a[nn - 1, nn - 1]
                w = a[nn, nn - 1] * a[nn - 1, nn]
                if l == nn - 1:
                    p = 0.5 * (y - x)
                    q = p * p + w
                    z = math.sqrt(abs(q))
                    x += t
                    if q >= 0.0:
                        z = p + (z if p >= 0.0 else -z)
                        wr[nn - 2] = x + z
                        wr[nn - 1] = x + z
                        if z != 0.0:
                            wr[nn - 1] = x - w / z
                        wi[nn - 2] = 0.0
                        wi[nn - 1] = 0.0
                    else:
                        wr[nn - 2] = x + p
                        wr[nn - 1] = x + p
                        wi[nn - 2] = -z
                        wi[nn - 1] = z
                    nn -= 2
                else:
                    if its == 60:
                        return False
                    if its == 10 or its == 20 or its == 40:      # exceptional shifts
                        t += x
                        for i in range(1, nn + 1):
                            a[i, i] -= x
                        s = abs(a[nn, nn - 1]) + abs(a[nn - 1, nn - 2])
                        x = 0.75 * s
                        y = x
                        w = -0.4375 * s * s
                    its += 1
                    m = nn - 2
                    while m >= l:
                        z = a[m, m]
                        r = x - z
                        s = y - z
                        p = (r * s - w) / a[m + 1, m] + a[m, m + 1]
                        q = a[m + 1, m + 1] - z - r - s
                        r = a[m + 2, m + 1]
                        s = abs(p) + abs(q) + abs(r)
                        p /= s
                        q /= s
                        r /= s
                        if m == l:
                            break
                        u = abs(a[m, m - 1]) * (abs(q) + abs(r))
                        v = abs(p) * (abs(a[m - 1, m - 1]) + abs(z) + abs(a[m + 1, m + 1]))
                        if u + v == v:
                            break
                        m -= 1
                    for i in range(m + 2, nn + 1):
                        a[i, i - 2] = 0.0
                        if i != m + 2:
                            a[i, i - 3] = 0.0
                    for k in range(m, nn):
                        if k != m:
                            p = a[k, k - 1]
                            q = a[k + 1, k - 1]
                            r = 0.0
                            if k != nn - 1:
                                r = a[k + 2, k - 1]
                            x = abs(p) + abs(q) + abs(r)
                            if x != 0.0:
                                p /= x
                                q /= x
                                r /= x
                        s = math.sqrt(p * p + q * q + r * r)
                        if p < 0.0:
                            s = -s
                        if s != 0.0:
                            if k == m:
                                if l != m:
                                    a[k, k - 1] = -a[k, k - 1]
                            else:
                                a[k, k - 1] = -s * x
                            p += s
                            x = p / s
                            y = q / s
                            z = r / s
                            q /= p
                            r /= p
                            for j in range(k, nn + 1):
                                p = a[k, j] + q * a[k + 1, j]
                                if k != nn - 1:
                                    p += r * a[k + 2, j]
                                    a[k + 2, j] -= p * z
                                a[k + 1, j] -= p * y
                                a[k, j] -= p * x
                            mmin = nn if nn < k + 3 else k + 3
                            for i in range(l, mmin + 1):
                                p = x * a[i, k] + y * a[i, k + 1]
                                if k != nn - 1:
                                    p += z * a[i, k + 2]
                                    a[i, k + 2] -= p * r
                                a[i, k + 1] -= p * q
                                a[i, k] -= p
            if nn < 1 or l >= nn - 1:
                break
    return True


@numba.njit(cache=True)
def branch_logs(wr, wi, n, out):
    """log of the spectral radius, of the largest real negative multiplier and of the largest
    complex one (``1e-300`` floors) from ``n`` eigenvalues, into ``out`` (3,); the same
    reductions as :meth:`stability.lobes._SpeedProblem.spectrum`."""
    tiny = 1e-300
    top = 0.0
    flip = tiny
    hopf = tiny
    for i in range(n):
        mod = math.hypot(wr[i], wi[i])
        if mod > top:
            top = mod
        if abs(wi[i]) <= 1e-9 * mod:
            if wr[i] < 0.0 and mod > flip:
                flip = mod
        elif mod > hopf:
            hopf = mod
    out[0] = math.log(max(top, tiny))
    out[1] = math.log(flip)
    out[2] = math.log(hopf)


@numba.njit(cache=True)
def _deflated_logs(phi, n_dense, keep, logs, ok):
    """Per map of the batch ``phi`` (nb, D, D): the columns not identically zero (``keep``
    (nb, D)) and, where at most ``n_dense`` of them, the branch logs of the eigenvalues of that
    block (the non-zero Floquet multipliers; ``ok`` marks them)."""
    nb, dim = phi.shape[0], phi.shape[1]
    wr = np.empty(dim)
    wi = np.empty(dim)
    idx = np.empty(dim, dtype=np.int64)
    for ib in range(nb):
        n_keep = 0
        for col in range(dim):
            nz = False
            for i in range(dim):
                if phi[ib, i, col] != 0.0:
                    nz = True
                    break
            keep[ib, col] = nz
            if nz:
                idx[n_keep] = col
                n_keep += 1
        if n_keep > n_dense:
            continue
        sub = np.empty((n_keep, n_keep))
        for i in range(n_keep):
            for jj in range(n_keep):
                sub[i, jj] = phi[ib, idx[i], idx[jj]]
        if hess_eigvals(sub, wr[:n_keep], wi[:n_keep]):
            branch_logs(wr, wi, n_keep, logs[ib])
            ok[ib] = True


@numba.njit(cache=True)
def sd_spectrum_blocks(a, b, cutting, cd, r, delta, dt, a_free, n_dense):
    """Period maps, per-map deflation and (for small deflated maps) the branch logs.

    Parameters
    ----------
    a, b, cutting, cd, r, delta, dt, a_free
        As in :func:`stability._lobe_kernels.sd_transition` (the blocks of each depth).
    n_dense : int
        Largest deflated map whose eigenvalues are computed here.

    Returns
    -------
    phi : (nb, D, D) float64
        Period maps (those of :func:`stability._lobe_kernels.sd_transition`).
    keep : (nb, D) bool
        Columns of each map that are not identically zero (its deflation).
    logs : (nb, 3) float64
        log rho, log flip, log hopf where ``ok``.
    ok : (nb,) bool
        True where the logs were computed (deflated size <= n_dense and QR converged).
    """
    nb, d = a.shape[0], a.shape[2]
    p = b.shape[4]
    dim = d + _max_delay(r) * p
    phi = np.empty((nb, dim, dim))
    _sd_maps_into(a, b, cd, r, delta, dt, cutting, a_free, phi)
    keep = np.zeros((nb, dim), dtype=np.bool_)
    logs = np.zeros((nb, 3))
    ok = np.zeros(nb, dtype=np.bool_)
    _deflated_logs(phi, n_dense, keep, logs, ok)
    return phi, keep, logs, ok


def sd_spectrum_unit(a_free, ap1, b1, cut1, depths, cd, r, delta, dt, n_dense):
    """:func:`sd_spectrum_blocks` of a straight-fluted cutter from its unit-depth blocks.

    A plain function: the blocks come from the small kernel :func:`sd_unit_blocks`, the rest
    from :func:`sd_spectrum_blocks` (one compiled copy of the period-map march serves both
    cutter kinds; a compiled wrapper would compile it again into itself on a cold cache).

    Parameters
    ----------
    a_free : (d, d) float64
        State matrix without cutting.
    ap1 : (m, d, d) float64
        Interval-averaged periodic part of A per unit depth.
    b1 : (m, J, d, p) float64
        Interval-averaged B_j per unit depth.
    cut1 : (m,) bool
        Cutting steps.
    depths : (nb,) float64
        Axial depths (m): ``A = a_free + depth ap1``, ``B = depth b1`` (the arithmetic of
        :meth:`stability.milling_dde.MillingDDE.sd_blocks`).
    cd, r, delta, dt, n_dense
        As in :func:`sd_spectrum_blocks`.

    Returns
    -------
    phi, keep, logs, ok
        As in :func:`sd_spectrum_blocks`.
    """
    a, b, cutting = sd_unit_blocks(a_free, ap1, b1, cut1, depths)
    return sd_spectrum_blocks(a, b, cutting, cd, r, delta, dt, a_free, n_dense)


@numba.njit(cache=True)
def sd_unit_blocks(a_free, ap1, b1, cut1, depths):
    """The sd blocks ``a`` (nb, m, d, d), ``b`` (nb, m, J, d, p) and ``cutting`` (nb, m) of a
    straight-fluted cutter at ``depths`` from its unit-depth blocks (see
    :func:`sd_spectrum_unit`)."""
    nb = depths.shape[0]
    m, d = ap1.shape[0], ap1.shape[1]
    nj, p = b1.shape[1], b1.shape[3]
    a = np.empty((nb, m, d, d))
    b = np.empty((nb, m, nj, d, p))
    cutting = np.empty((nb, m), dtype=np.bool_)
    for ib in range(nb):
        dep = depths[ib]
        for k in range(m):
            cutting[ib, k] = cut1[k] and dep != 0.0
            for i in range(d):
                for jj in range(d):
                    a[ib, k, i, jj] = a_free[i, jj] + dep * ap1[k, i, jj]
            for j in range(nj):
                for i in range(d):
                    for jj in range(p):
                        b[ib, k, j, i, jj] = dep * b1[k, j, i, jj]
    return a, b, cutting


# --------------------------------------------------------------------------- helical flutes
# (issue 12, helix cost) The interval averages of a helical straight-edged flute at a batch of
# depths in one compiled loop instead of ~40 numpy passes over (n_depth, m + 1, N, 2, 2) arrays
# per depth batch: the closed form of :meth:`stability.directional.EngagementIntegrals.Q` (the
# same formulas, checked against it in tests/test_lobe_fast.py) at the lagged angles, the
# differences over each step and the engaged-step mask of
# :meth:`stability.milling_dde.MillingDDE._helix_engaged`.


@numba.njit(cache=True)
def _q_closed(u, entry, exit_, ktc, krc, p_en, pp_en, full, q_rev, out):
    """:meth:`stability.directional.EngagementIntegrals.Q` at one angle ``u`` into ``out`` (2, 2)."""
    two_pi = 2.0 * math.pi
    k = math.floor(u / two_pi)
    v = u - two_pi * k
    vc = min(max(v, entry), exit_)
    s2, c2 = math.sin(2.0 * vc), math.cos(2.0 * vc)
    j_sc = -0.125 * s2
    j_ss = 0.25 * vc * vc + 0.125 * c2
    j_cc = 0.25 * vc * vc - 0.125 * c2
    over = max(v - exit_, 0.0)
    dv = vc - entry
    p2 = ((ktc * j_sc + krc * j_ss, ktc * j_cc + krc * j_sc),
          (-ktc * j_ss + krc * j_sc, -ktc * j_sc + krc * j_cc))
    for i in range(2):
        for j in range(2):
            q1 = p2[i][j] - pp_en[i, j] - p_en[i, j] * dv + full[i, j] * over
            out[i, j] = (math.pi * full[i, j] * k * (k - 1.0) + k * q_rev[i, j]
                         + k * full[i, j] * v + q1)


@numba.njit(cache=True)
def helix_average(phi, q_phi, lags, kappa, scale, entry, exit_, ktc, krc, p_en, pp_en, full,
                  q_rev):
    """Interval-averaged force matrices of one helical flute per tooth at several depths.

    Parameters
    ----------
    phi : (m + 1, N) float64
        Tooth angles at the step ends (rad).
    q_phi : (m + 1, N, 2, 2) float64
        ``Q(phi)`` (the depth-independent half).
    lags : (nb,) float64
        ``kappa * depth`` (rad), each >= 1e-7.
    kappa : float
        Helix lag per unit height (rad/m).
    scale : float
        ``1 / (omega dt)``.
    entry, exit_, ktc, krc, p_en, pp_en, full, q_rev
        The engagement (:class:`stability.directional.EngagementIntegrals` and its
        precomputed primitives ``_p_en``, ``_pp_en``, ``full``, ``q_rev``).

    Returns
    -------
    (nb, m, N, 2, 2) float64
        ``(F(phi_{k+1}) - F(phi_k)) scale`` with ``F = (Q(phi) - Q(phi - lag)) / kappa``, exact
        zeros on steps where no point of the flute is inside ``[entry, exit]``
        (the mask of :meth:`stability.milling_dde.MillingDDE._helix_engaged`).
    """
    m1, nt = phi.shape[0], phi.shape[1]
    m = m1 - 1
    nb = lags.shape[0]
    two_pi = 2.0 * math.pi
    en, ex = entry - 1e-9, exit_ + 1e-9
    out = np.zeros((nb, m, nt, 2, 2))
    f = np.empty((m1, 2, 2))
    q = np.empty((2, 2))
    for ib in range(nb):
        lag = lags[ib]
        for t in range(nt):
            for k in range(m1):
                _q_closed(phi[k, t] - lag, entry, exit_, ktc, krc, p_en, pp_en, full, q_rev, q)
                for i in range(2):
                    for j in range(2):
                        f[k, i, j] = (q_phi[k, t, i, j] - q[i, j]) / kappa
            for k in range(m):
                lo = phi[k, t] - lag
                hi = phi[k + 1, t]
                v_lo = lo - two_pi * math.floor(lo / two_pi)
                v_hi = v_lo + (hi - lo)
                hit = (hi - lo >= two_pi) or (v_lo <= ex and v_hi >= en) or (
                    v_lo <= ex + two_pi and v_hi >= en + two_pi)
                if hit:
                    for i in range(2):
                        for j in range(2):
                            out[ib, k, t, i, j] = (f[k + 1, i, j] - f[k, i, j]) * scale
    return out
