"""Stability lobes: critical axial depth against spindle speed, with every boundary crossing.

``critical_depth`` (one speed), ``lobes`` (many speeds) and ``stability_map`` (spectral radius on
an (rpm, depth) grid) share one engine. For the discretization methods (``'sd'``, ``'fd'``) the
critical depths are roots of ``log rho(a) = 0``, rho the spectral radius of the period map:

1. at each speed the depth axis is scanned on a geometric grid (all depths in one batch),
   completed with points just around the crossings found at the neighbouring speed (warm
   brackets);
2. every sign change is refined with Brent's method in log depth;
3. every interior local maximum of rho below 1 (minimum above 1) that comes within
   ``island_margin`` of 1 is refined by a bounded search, so narrow unstable islands (stable
   gaps) between grid points are not missed.

Only every ``SCAN_EVERY``-th speed gets this full scan; the speeds in between follow the
crossings of the neighbouring speed (prediction, a bracketing pair of depths ``2 rtol`` apart,
Newton steps on log rho, sign checks below and between the crossings) and fall back to the full
scan when a bracket fails or a crossing changes kind; a full scan that finds a different number
of crossings than the continuation predicted re-scans the continued speeds before it until one
agrees. The leading multipliers come from a few Arnoldi steps on the period map
(``KRYLOV_DIM``; dense eigenvalues when a Ritz value near the top has not converged).

The kind of each crossing is read off the critical Floquet multiplier mu: real and negative is a
period-doubling ('flip') boundary, complex a secondary Hopf ('hopf') one. The chatter frequency
is the dominant harmonic (theta + 2 pi k) / T of the critical eigenvector's history.
"""

from __future__ import annotations

import warnings

import numpy as np
from scipy.optimize import minimize_scalar

from chatterkit import validation as val
from chatterkit.errors import ChatterkitWarning, InputError
from spindle_dyn.frf.modal_model import ModalModel
from spindle_dyn.frf.speed_dependent import SpeedDependentFRF
from spindle_dyn.frf.types import FRFMatrix
from stability import _lobe_kernels as _kernels
from stability import _resolution as _res
from stability import fd as _fd
from stability import floquet_det as _floquet
from stability import process_damping_check as _pd_check
from stability import sd as _sd
from stability.cut import Cut
from stability.feed_direction import rotate_dynamics
from stability.milling_dde import MillingDDE
from stability.results import Lobes, StabilityMap
from stability.results import rpm_array as _rpm_array
from stability.zoa import absolute_minimum_depth, zoa_lobes

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from numpy.typing import ArrayLike
    from typing import Any

METHODS = ("auto", "sd", "fd", "zoa")


# =============================================================================== inputs
def _check_cut(cut):
    if not isinstance(cut, Cut):
        raise InputError("cut", type(cut).__name__, "a stability.Cut")
    return cut


def _check_method(method):
    if method not in METHODS:
        raise InputError("method", method, "one of " + ", ".join(METHODS))
    return method


def _same_modal(a: ModalModel, b: ModalModel) -> bool:
    return (np.array_equal(a.freq_hz, b.freq_hz) and np.array_equal(a.damping_ratio, b.damping_ratio)
            and np.array_equal(a.stiffness, b.stiffness) and np.array_equal(a.shapes, b.shapes))


def modal_at(dyn, rpm: float) -> ModalModel:
    """The modal model to use at ``rpm``: ``dyn`` itself, or interpolated from a SpeedDependentFRF.

    Neighbouring computed speeds with identical modes give exactly those modes (no rounding
    from the interpolation weights), so constant speed-dependent input reproduces constant lobes.
    """
    if isinstance(dyn, ModalModel):
        return dyn
    if isinstance(dyn, SpeedDependentFRF):
        if dyn.modal is None:
            raise InputError("dyn", "SpeedDependentFRF without modal models",
                             "modal models per rpm for methods 'sd' and 'fd' (or use method='zoa')")
        i, j, t = dyn._bracket(rpm)
        if t == 0.0 or _same_modal(dyn.modal[i], dyn.modal[j]):
            return dyn.modal[i] if t < 1.0 or i == j else dyn.modal[j]
        return dyn.modal_at(rpm)
    if isinstance(dyn, FRFMatrix):
        raise InputError("dyn", "FRFMatrix", "a ModalModel or SpeedDependentFRF with modal models for "
                         "methods 'sd' and 'fd' (fit modes first, or use method='zoa')")
    raise InputError("dyn", type(dyn).__name__, "ModalModel, FRFMatrix or SpeedDependentFRF")


def _default_steps(method):
    """The fixed resolution of release 0.1 (used by :func:`stability_map` when ``steps`` is
    omitted; the lobe search chooses its resolution per speed)."""
    return _sd.DEFAULT_STEPS if method == "sd" else _fd.DEFAULT_STEPS


# =============================================================================== engine
#: Krylov dimension of the Arnoldi eigensolver used for the leading Floquet multipliers
#: (0: dense ``numpy.linalg.eigvals`` of the whole period map, the reference path).
KRYLOV_DIM = 20
#: sd with straight flutes: blocks, period maps, deflation and the eigenvalues of small maps
#: in one compiled call (:mod:`stability._lobe_kernels`); False: the numpy steps (reference).
FAST_SPECTRUM = True
#: Ritz values within this factor of the largest must have converged (else dense fallback).
_RITZ_SPAN = 0.5
_RITZ_RTOL = 1e-10


def _arnoldi_ritz(phi, k, vectors=False):
    """Ritz values of ``k`` Arnoldi steps on each matrix of the batch ``phi`` (nb, n, n).

    :func:`stability._lobe_kernels.arnoldi` (classical Gram-Schmidt with one re-orthogonalization)
    from a fixed pseudo-random start vector. Returns the Ritz values (nb, k) and their residual
    norms ``|h_{k+1,k}| |e_k^T y|`` (nb, k) (y the unit eigenvectors of the Hessenberg matrix);
    with ``vectors`` also the basis (nb, k, n) and y.
    """
    n = phi.shape[-1]
    v0 = np.random.default_rng(12345).standard_normal(n)
    q, h, breakdown = _kernels.arnoldi(np.ascontiguousarray(phi), v0, k)
    theta, y = np.linalg.eig(h[:, :k, :k])
    res = np.abs(h[:, k, k - 1])[:, None] * np.abs(y[:, k - 1, :])
    res[breakdown] = np.inf
    if vectors:
        return theta, res, q[:, :k], y
    return theta, res


def _leading_eigvals(mats):
    """Eigenvalues of the period maps ``mats`` (nb, n, n) that decide stability.

    Returns ``(ev, ok)``: ``ev`` (nb, q) holds the eigenvalues, ``ok`` marks those that may enter
    the branch maxima. For large maps (``n > 2 KRYLOV_DIM + 8``) Arnoldi gives the leading
    multipliers (the multipliers of a milling DDE decay fast below the few structural ones);
    a map is accepted when every Ritz value within ``_RITZ_SPAN`` of the largest has a relative
    residual below ``_RITZ_RTOL``, and the converged Ritz values are used; otherwise (and for
    small maps) all eigenvalues come from ``numpy.linalg.eigvals``.
    """
    nb, n = mats.shape[0], mats.shape[-1]
    k = KRYLOV_DIM
    if k <= 0 or n <= 2 * k + 8:
        ev = np.linalg.eigvals(mats)
        return ev, np.ones(ev.shape, dtype=bool)
    theta, res = _arnoldi_ritz(mats, k)
    mod = np.abs(theta)
    top = mod.max(axis=1, keepdims=True)
    conv = res <= _RITZ_RTOL * top
    need = mod >= _RITZ_SPAN * top
    good = np.all(conv | ~need, axis=1) & (top[:, 0] > 0.0)
    if np.all(good):
        return theta, conv
    ev = np.zeros((nb, max(k, n)), dtype=complex)
    ok = np.zeros(ev.shape, dtype=bool)
    ev[good, :k] = theta[good]
    ok[good, :k] = conv[good]
    bad = np.nonzero(~good)[0]
    k2 = min(3 * k, (n - 8) // 2)
    if bad.size and k2 > k:
        # a wider Krylov space before the dense fallback (mid-size maps, low speeds: the
        # dense eigenvalues cost n^3, the Arnoldi steps k n^2)
        t2, r2 = _arnoldi_ritz(mats[bad], k2)
        m2 = np.abs(t2)
        top2 = m2.max(axis=1, keepdims=True)
        conv2 = r2 <= _RITZ_RTOL * top2
        good2 = np.all(conv2 | (m2 < _RITZ_SPAN * top2), axis=1) & (top2[:, 0] > 0.0)
        if np.any(good2):
            ev = np.concatenate([ev, np.zeros((nb, max(0, k2 - ev.shape[1])), complex)], axis=1)
            ok = np.concatenate([ok, np.zeros((nb, ev.shape[1] - ok.shape[1]), bool)], axis=1)
            idx = bad[good2]
            ev[idx, :k2] = t2[good2]
            ok[idx, :k2] = conv2[good2]
            bad = bad[~good2]
    if bad.size:
        ev[bad, :n] = np.linalg.eigvals(mats[bad])
        ok[bad, :n] = True
    return ev, ok

#: Period maps of more than this many rows are not formed: their leading multipliers come from
#: ARPACK (implicitly restarted Arnoldi, :func:`scipy.sparse.linalg.eigs`) on the product of the
#: step maps applied to vectors (:func:`stability._lobe_kernels.period_apply`), whose cost grows
#: linearly with the steps per period instead of with their square (forming) and cube (dense
#: eigenvalues). Low speeds (many vibration cycles per tooth period) need such maps.
MATRIX_FREE_MIN = 200
#: Relative residual ARPACK stops at: the multipliers to about this accuracy, so log rho to
#: ~1e-8, far inside the root tolerance in log depth (>= 5e-5 with the default rtol_depth).
ARPACK_TOL = 1e-8
#: Multipliers asked of ARPACK (the leading ones; the flip/Hopf branches are read from them).
_ARPACK_NEV = 6


class _SpeedProblem:
    """Spectral radius of the period map at one speed, as a function of depth."""

    def __init__(self, modal, cut, rpm, method, steps, sampling):
        self.dde = MillingDDE(modal, cut, rpm, steps)
        self.method = method
        self.sampling = sampling
        self.evaluations = 0
        dde = self.dde
        self.full_size = int(dde.d + int(dde.r.max()) * dde.p)
        self.matrix_free = self.full_size > MATRIX_FREE_MIN

    @property
    def steps(self) -> int:
        return self.dde.steps

    def transition(self, depths):
        if self.method == "sd":
            return _sd.milling_transition(self.dde, depths)
        return _fd.milling_transition(self.dde, depths, self.sampling)

    # ------------------------------------------------------------ matrix-free period map
    def step_maps(self, depths):
        """Step maps for each depth: a list of argument tuples of ``period_apply``."""
        dde = self.dde
        depths = np.atleast_1d(np.asarray(depths, float))
        if self.method == "sd":
            a, b, cutting = dde.sd_blocks(depths)
            phi0, c0, c1 = _kernels.sd_step_maps(np.ascontiguousarray(a), np.ascontiguousarray(b),
                                                 dde.delta, dde.dt, np.ascontiguousarray(cutting))
            if not hasattr(self, "_free_sd"):
                self._free_sd = _kernels.sd_phis(np.ascontiguousarray(dde.a_free), dde.dt)[0]
            inv = np.zeros((1, dde.d, dde.d))
            return [(phi0[i], c0[i], c1[i], inv, dde.cd, dde.r, cutting[i].copy(), False,
                     self._free_sd) for i in range(depths.size)]
        ap, b, active = dde.fd_blocks(depths, self.sampling)
        phi0, c0, c1, inv, e0 = _kernels.fd_step_maps(dde.a_free, np.ascontiguousarray(ap),
                                                      np.ascontiguousarray(b), dde.delta, dde.dt,
                                                      np.ascontiguousarray(active))
        return [(phi0[i], c0[i], c1[i], inv[i], dde.cd, dde.r, active[i].copy(), True, e0)
                for i in range(depths.size)]

    def _operator(self, maps):
        from scipy.sparse.linalg import LinearOperator

        n = self.full_size

        def matmat(z):
            return _kernels.period_apply(*maps, np.ascontiguousarray(np.asarray(z, float).reshape(n, -1)))

        return LinearOperator((n, n), matvec=lambda v: matmat(v)[:, 0], matmat=matmat, dtype=float)

    def _arpack(self, maps, vectors=False):
        """Leading multipliers (and eigenvectors) of one matrix-free period map."""
        from scipy.sparse.linalg import ArpackNoConvergence, eigs

        n = self.full_size
        op = self._operator(maps)
        v0 = np.random.default_rng(12345).standard_normal(n)
        nev = _ARPACK_NEV
        for ncv in (24, 48, 96):
            try:
                res = eigs(op, k=nev, which="LM", ncv=min(ncv, n - 1), tol=ARPACK_TOL, v0=v0,
                           maxiter=50 * n, return_eigenvectors=vectors)
                w, u = res if vectors else (res, None)
                break
            except ArpackNoConvergence as exc:
                if exc.eigenvalues.size >= 2 and ncv == 96:
                    w, u = exc.eigenvalues, exc.eigenvectors
                    break
        else:                                               # pragma: no cover - dense fallback
            phi = op.matmat(np.eye(n))
            w, u = np.linalg.eig(phi)
        return (w, u) if vectors else w

    @staticmethod
    def _deflate(phi):
        """Columns of the period map that are not identically zero (history samples the cut
        never reads); the non-zero Floquet multipliers are the eigenvalues of that block."""
        return np.any(phi != 0.0, axis=tuple(range(phi.ndim - 1)))

    def spectrum(self, depths):
        """log of the spectral radius, of the largest real negative (flip) multiplier and of
        the largest complex (Hopf) multiplier, each shape (n_depth,)."""
        depths = np.atleast_1d(np.asarray(depths, float))
        self.evaluations += depths.size
        if self.matrix_free:
            self.map_size = self.full_size
            evs = [self._arpack(mp) for mp in self.step_maps(depths)]
            q = max(e.size for e in evs)
            ev = np.zeros((depths.size, q), dtype=complex)
            ok = np.zeros(ev.shape, dtype=bool)
            for i, e in enumerate(evs):
                ev[i, :e.size] = e
                ok[i, :e.size] = True
        else:
            fast = self._fast_spectrum(depths)
            if fast is not None:
                return fast
            phi = self.transition(depths)
            keep = self._deflate(phi)
            self.map_size = int(keep.sum())
            ev, ok = _leading_eigvals(phi if keep.all() else phi[:, keep][:, :, keep])
        mod = np.abs(ev)
        real = np.abs(ev.imag) <= 1e-9 * mod
        tiny = 1e-300
        flip = np.where(ok & real & (ev.real < 0), mod, tiny).max(axis=-1)
        hopf = np.where(ok & ~real, mod, tiny).max(axis=-1)
        return np.log(np.maximum(np.where(ok, mod, 0.0).max(axis=-1), tiny)), np.log(flip), np.log(hopf)

    def _fast_maps(self, depths, n_dense):
        """The compiled sd maps of ``depths``: (phi, keep, logs, ok) of
        :func:`stability._lobe_kernels.sd_spectrum_unit` (straight flutes, from the unit-depth
        blocks, whose contiguous arguments are kept per problem) or ``sd_spectrum_blocks``."""
        dde = self.dde
        depths = np.ascontiguousarray(depths, dtype=float)
        if dde.straight:
            args = getattr(self, "_unit_args", None)
            if args is None:
                ap1, b1, cut1 = dde.sd_unit()
                args = self._unit_args = (
                    np.ascontiguousarray(dde.a_free), np.ascontiguousarray(ap1),
                    np.ascontiguousarray(b1), np.ascontiguousarray(cut1))
            return _kernels.sd_spectrum_unit(*args, depths, dde.cd, dde.r, dde.delta, float(dde.dt),
                                          int(n_dense))
        a, b, cutting = dde.sd_blocks(depths)
        return _kernels.sd_spectrum_blocks(
            np.ascontiguousarray(a), np.ascontiguousarray(b), np.ascontiguousarray(cutting),
            dde.cd, dde.r, dde.delta, float(dde.dt), np.ascontiguousarray(dde.a_free),
            int(n_dense))

    def _fast_spectrum(self, depths):
        """:meth:`spectrum` of sd in one compiled call (:mod:`stability._lobe_kernels`: the period
        maps, the deflation of each and the eigenvalues of the small deflated maps; for a
        straight-fluted cutter also the blocks, from the unit-depth blocks), or None where it
        does not apply (fd, :data:`FAST_SPECTRUM` off). Maps too large for the dense
        eigenvalues, and any map whose QR iteration did not converge, go through
        :func:`_leading_eigvals` as before (each deflated on its own columns)."""
        if not FAST_SPECTRUM or self.method != "sd":
            return None
        n_dense = 2 * KRYLOV_DIM + 8 if KRYLOV_DIM > 0 else -1
        phi, keep, logs, ok = self._fast_maps(depths, n_dense)
        self.map_size = int(keep.any(axis=0).sum())     # the batch's deflation, as before
        if ok.all():
            return logs[:, 0].copy(), logs[:, 1].copy(), logs[:, 2].copy()
        tiny = 1e-300
        groups = {}                                      # maps of the same deflation: one batch
        for i in np.nonzero(~ok)[0]:
            groups.setdefault(keep[i].tobytes(), []).append(i)
        for idx in groups.values():
            kp = keep[idx[0]]
            sub = phi[idx] if kp.all() else phi[idx][:, kp][:, :, kp]
            ev, okv = _leading_eigvals(sub)
            mod = np.abs(ev)
            real = np.abs(ev.imag) <= 1e-9 * mod
            logs[idx, 1] = np.log(np.where(okv & real & (ev.real < 0), mod, tiny).max(axis=-1))
            logs[idx, 2] = np.log(np.where(okv & ~real, mod, tiny).max(axis=-1))
            logs[idx, 0] = np.log(np.maximum(np.where(okv, mod, 0.0).max(axis=-1), tiny))
        return logs[:, 0].copy(), logs[:, 1].copy(), logs[:, 2].copy()

    def rho(self, depths):
        return np.exp(self.spectrum(depths)[0])

    def log_rho(self, depth):
        return float(np.log(self.rho([depth])[0]))

    def classify(self, depth):
        """Kind and chatter frequency (Hz) of the critical multiplier just above ``depth``."""
        if self.matrix_free:
            w, u = self._arpack(self.step_maps([depth * (1.0 + 1e-7)])[0], vectors=True)
            k = int(np.argmax(np.abs(w)))
            mu, vec = w[k], u[:, k]
            return self._kind(mu), self._chatter_frequency(mu, vec)
        if FAST_SPECTRUM and self.method == "sd":
            # the same map as transition() (same arithmetic), without the numpy blocks
            phi = self._fast_maps([depth * (1.0 + 1e-7)], -1)[0][0]
        else:
            phi = self.transition([depth * (1.0 + 1e-7)])[0]
        keep = self._deflate(phi)
        sub = phi if keep.all() else phi[np.ix_(keep, keep)]
        mu, uk = None, None
        kd = KRYLOV_DIM
        if kd > 0 and sub.shape[0] > 2 * kd + 8:
            theta, res, q, y = _arnoldi_ritz(sub[None], kd, vectors=True)
            mod = np.abs(theta[0])
            k = int(np.argmax(mod))
            need = mod >= _RITZ_SPAN * mod[k]
            if np.all(res[0][need] <= _RITZ_RTOL * mod[k]):
                mu, uk = theta[0, k], q[0].T @ y[0, :, k]
        if mu is None:
            w, u = np.linalg.eig(sub)
            k = int(np.argmax(np.abs(w)))
            mu, uk = w[k], u[:, k]
        vec = np.zeros(phi.shape[0], dtype=complex)
        vec[keep] = uk
        vec[~keep] = phi[np.ix_(~keep, keep)] @ uk / mu
        return self._kind(mu), self._chatter_frequency(mu, vec)

    @staticmethod
    def _kind(mu):
        flip = abs(mu.imag) <= 1e-9 * abs(mu) and mu.real < 0
        return "flip" if flip else ("hopf" if abs(mu.imag) > 1e-9 * abs(mu) else "fold")

    def _chatter_frequency(self, mu, vec):
        dde = self.dde
        d, p = dde.d, dde.p
        big_r = int(dde.r.max())
        # history samples y(t_{-k}), k = 0..R (y_0 from x), Floquet growth removed
        hist = np.concatenate([(dde.cd @ vec[:d])[None], vec[d:d + big_r * p].reshape(big_r, p)])  # (R+1, p)
        theta = np.angle(mu)
        ks = np.arange(big_r + 1)
        growth = np.abs(mu) ** (ks * dde.dt / dde.period)
        hist = hist * (growth * np.exp(1j * theta * ks * dde.dt / dde.period))[:, None]
        # candidate frequencies (theta + 2 pi n) / T below the Nyquist limit of the grid; the
        # amplitude of harmonic n is |sum_k e^{i (theta + 2 pi n) k / m} hist_k| (dt = T / m):
        # an inverse DFT of length m of e^{i theta k / m} hist_k (k = m folds onto k = 0)
        m = dde.m
        n_max = m // 2
        n = np.arange(-n_max, n_max + 1)
        omega = (theta + 2.0 * np.pi * n) / dde.period
        g = hist * np.exp(1j * theta * ks / m)[:, None]
        if g.shape[0] <= m + 1:                 # R <= m (the delays are at most one period)
            folded = g[:m].copy()
            if g.shape[0] == m + 1:
                folded[0] += g[m]
            elif g.shape[0] < m:
                folded = np.concatenate([folded, np.zeros((m - g.shape[0], g.shape[1]), complex)])
        else:
            folded = np.zeros((m, g.shape[1]), dtype=complex)
            np.add.at(folded, ks % m, g)
        spec = np.fft.ifft(folded, axis=0) * m
        amp = np.abs(spec[np.mod(n, m)]).sum(axis=1)
        # a real signal has the conjugate pair -omega: merge by |omega|
        best = int(np.argmax(amp))
        return float(abs(omega[best]) / (2.0 * np.pi))


def _refine(prob, u0, u1, f0, f1, xtol, n_inner=5, n_pair=8):
    """Root of log rho in log depth between u0 and u1 (f0, f1 of opposite signs).

    Bracketed interpolation: each pass evaluates, in one batch, a pair of points around the
    linear interpolant of the bracket, ``w = max(2 xtol, bracket / 10)`` either side, and keeps
    the sub-bracket with the sign change (log rho is smooth in log depth away from a change of
    the dominant multiplier, so the pair usually brackets and the bracket shrinks tenfold per
    pass, 2 evaluations each). Once the bracket is narrower than ``10 xtol`` the root is
    interpolated linearly (the error is then far below xtol). After ``n_pair`` passes (a kink
    where two multiplier branches cross) it finishes by batched subdivision into ``n_inner``
    interior points per pass.
    """
    for _ in range(n_pair):
        h = u1 - u0
        if h <= 10.0 * xtol:
            break
        us = u0 + h * f0 / (f0 - f1)
        w = max(2.0 * xtol, 0.1 * h)
        pts = np.clip([us - w, us + w], u0 + 0.02 * h, u1 - 0.02 * h)
        fp = np.log(prob.rho(np.exp(pts)))
        uu = np.array([u0, pts[0], pts[1], u1])
        ff = np.array([f0, fp[0], fp[1], f1])
        i = int(np.nonzero((ff[:-1] < 0.0) != (ff[1:] < 0.0))[0][0])
        u0, u1, f0, f1 = uu[i], uu[i + 1], ff[i], ff[i + 1]
    while u1 - u0 > 10.0 * xtol:
        pts = np.linspace(u0, u1, n_inner + 2)
        fp = np.log(prob.rho(np.exp(pts[1:-1])))
        ff = np.concatenate([[f0], fp, [f1]])
        i = int(np.nonzero((ff[:-1] < 0.0) != (ff[1:] < 0.0))[0][0])
        u0, u1, f0, f1 = pts[i], pts[i + 1], ff[i], ff[i + 1]
    return float(np.exp(u0 + (u1 - u0) * f0 / (f0 - f1)))


def _roots(prob: _SpeedProblem, depth_lo, depth_max, n_scan, hints, island_margin, xtol):
    """All crossings of log rho = 0 in (0, depth_max] at one speed."""
    grid = np.geomspace(depth_lo, depth_max, n_scan)
    if hints:
        grid = np.unique(np.concatenate([grid, np.clip(hints, depth_lo, depth_max)]))
    u = np.log(grid)
    f, ff, fh = prob.spectrum(grid)
    roots = []
    if f[0] > 0.0:
        # unstable already at depth_lo: walk down (rho -> e^{-zeta w T} < 1 as depth -> 0)
        hi, fhi = grid[0], f[0]
        lo = hi
        for _ in range(40):
            lo = lo / 10.0
            flo = prob.log_rho(lo)
            if flo < 0.0:
                break
            hi, fhi = lo, flo
        else:
            raise InputError("depth", lo, "a depth range where the undisturbed cut is stable "
                             "(the structure looks undamped or unstable without cutting)")
        roots.append(_refine(prob, np.log(lo), np.log(hi), flo, fhi, xtol))

    def add(points):
        nonlocal u, f, ff, fh
        points = np.asarray(points, float)
        g, gf, gh = prob.spectrum(np.exp(points))
        u = np.concatenate([u, points])
        f, ff, fh = np.concatenate([f, g]), np.concatenate([ff, gf]), np.concatenate([fh, gh])
        o = np.argsort(u)
        u, f, ff, fh = u[o], f[o], ff[o], fh[o]

    # 1. where the dominant multiplier changes kind between samples of the same sign, a stable
    #    gap or an unstable island may hide: subdivide until the samples resolve it
    #    Where it changes kind across a sign change, the branch dominant at the stable end
    #    may cross 1 and come back before the other crosses (three crossings in one interval,
    #    of which the refinement would find one: case 2 of issue 12 at 3,000 rpm, 40 steps, a
    #    flip lobe 9.33-11.03 mm under the Hopf onset at 11.72 mm): subdivide those too, with
    #    3 interior points (each part is then either a same-sign interval, handled above, or
    #    again a kind-changing crossing)
    for _ in range(4):
        kind = ff > fh
        same = (f[:-1] < 0.0) == (f[1:] < 0.0)
        wide = (kind[:-1] != kind[1:]) & (np.diff(u) > 20.0 * xtol)
        sel = np.nonzero(wide & same)[0]
        cross = np.nonzero(wide & ~same)[0]
        if sel.size == 0 and cross.size == 0:
            break
        add(np.concatenate([np.linspace(u[i], u[i + 1], 9)[1:-1] for i in sel]
                           + [np.linspace(u[i], u[i + 1], 5)[1:-1] for i in cross]))
    # 2. a local maximum of either branch just below 1 (or a local minimum of rho just above 1)
    #    between samples: bounded search for the extremum
    extra = []
    for branch, sgn in ((ff, -1.0), (fh, -1.0), (f, 1.0)):
        for i in range(1, u.size - 1):
            b = branch[i]
            if sgn < 0:
                hit = b >= branch[i - 1] and b >= branch[i + 1] and -island_margin < b < 0.0
                hit = hit and f[i - 1] < 0.0 and f[i + 1] < 0.0
            else:
                hit = b <= branch[i - 1] and b <= branch[i + 1] and 0.0 < b < island_margin
            if not hit:
                continue
            k = {id(ff): 1, id(fh): 2, id(f): 0}[id(branch)]
            res = minimize_scalar(lambda x: sgn * prob.spectrum([np.exp(x)])[k][0],
                                  bounds=(u[i - 1], u[i + 1]), method="bounded",
                                  options={"xatol": xtol})
            if (sgn < 0 and -res.fun > 0.0) or (sgn > 0 and res.fun < 0.0):
                extra.append(res.x)
    if extra:
        add(extra)
    # 3. every sign change between consecutive samples is a crossing
    for i in range(u.size - 1):
        if (f[i] < 0.0) != (f[i + 1] < 0.0):
            roots.append(_refine(prob, u[i], u[i + 1], f[i], f[i + 1], xtol))
    return np.array(sorted(roots))


def _auto_depth_max(modal: ModalModel, cut: Cut) -> float:
    """Ten times the smallest zero-order limiting depth over all speeds (m): the first scan
    range. The zero-order limit is set by the most negative real part of the oriented transfer
    function; a speed where no crossing is found below it is scanned further up (by factors of
    ``DEPTH_MAX_GROWTH`` up to ``DEPTH_MAX_CAP`` times the same limit), so low damping (flip
    lobes far above the zero-order floor) is still bracketed."""
    return 10.0 * absolute_minimum_depth(modal, cut)


#: Growth factor of the automatic depth range at a speed where no crossing was found.
DEPTH_MAX_GROWTH = 8.0
#: The automatic depth range stops growing at this many zero-order minimum depths.
DEPTH_MAX_CAP = 1.0e4


# =============================================================================== accuracy
#: Default relative tolerance of every sd/fd critical depth (``rtol_depth``).
RTOL_DEPTH = 0.01
#: Resolution from the physics (first level of the ladder at each speed): at least this many
#: steps per period of the highest retained natural frequency ...
STEPS_PER_CYCLE = 8.0
#: ... at least this many steps while a tooth is in the cut ...
CUT_STEPS = 6.0
#: ... and never fewer than this per tooth period.
MIN_STEPS = 16
#: Work limit: no speed is refined past this many steps per tooth period (a ChatterkitWarning
#: names the speeds where the tolerance is not met below it).
MAX_STEPS = 4096
#: Nominal order of convergence of the critical depth in the step dt, used for the Richardson
#: estimate from two resolutions (measured by ``benchmarks/study_lobe_convergence.py``: sd and
#: fd both converge at second order once dt resolves the vibration; with three resolutions
#: the observed order replaces it, clipped to ``[1, ORDER]``, so a slower observed rate gives
#: a larger, not a smaller, error estimate).
ORDER = {"sd": 2.0, "fd": 2.0}
#: Several modes: the first resolution from the lead mode of the cut, the chatter mode of each
#: crossing resolved by the ladder before its error is certified (:mod:`stability._resolution`).
#: False: ``STEPS_PER_CYCLE`` steps per period of the highest mode (the rule of release 0.3).
LEAD_MODE_STEPS = True


def physics_steps(modal: ModalModel, cut: Cut, rpm: float) -> int:
    """Steps per tooth period needed to resolve the cut at ``rpm`` (the first resolution).

    The largest of: ``STEPS_PER_CYCLE`` steps per period of the highest natural frequency of
    ``modal`` (the tooth period over the shortest retained natural period; with several modes
    and ``LEAD_MODE_STEPS``, of the lead mode of the cut and ``HIGH_STEPS_PER_CYCLE`` per period
    of the highest one, the chatter mode being resolved by the ladder, see
    :mod:`stability._resolution`), ``CUT_STEPS``
    steps in the time a tooth spends in the cut (low radial immersion) and ``MIN_STEPS``. A
    helical flute needs no extra axial slices: the engagement is integrated exactly along the
    flute (:mod:`stability.milling_dde`).

    Parameters
    ----------
    modal : ModalModel
    cut : Cut
    rpm : float
        Spindle speed (rev/min).

    Returns
    -------
    int
    """
    tooth_period = 60.0 / (cut.tool.flutes * float(rpm))
    f_max = float(np.max(modal.freq_hz))
    vib = STEPS_PER_CYCLE * tooth_period * f_max
    if LEAD_MODE_STEPS and np.asarray(modal.freq_hz).size > 1:
        # several modes: resolve the lead mode (zero-order floor) and, coarser, the highest
        # one; the ladder resolves the chatter mode of each crossing (stability._resolution)
        vib = max(_res.cycle_steps(_res.lead_frequency(modal, cut), cut, rpm, STEPS_PER_CYCLE),
                  _res.cycle_steps(f_max, cut, rpm, _res.HIGH_STEPS_PER_CYCLE))
    frac = min(1.0, (cut.exit_angle - cut.entry_angle) / (2.0 * np.pi / cut.tool.flutes))
    in_cut = CUT_STEPS / max(frac, 1e-6)
    return int(min(MAX_STEPS, np.ceil(max(MIN_STEPS, vib, in_cut))))


def _bracket_one(prob, u, s, lo_u, hi_u, w0=0.05, n_try=6):
    """Bracket of the crossing near log depth u (f goes from -s to +s), inside (lo_u, hi_u)."""
    w = w0
    for _ in range(n_try):
        a, b = max(u - w, lo_u), min(u + w, hi_u)
        f = np.log(prob.rho(np.exp([a, b])))
        if s * f[0] < 0.0 < s * f[1]:
            return a, b, f[0], f[1]
        if (a <= lo_u and s * f[0] >= 0.0) or (b >= hi_u and s * f[1] <= 0.0):
            return None
        w *= 2.5
    return None


def _polish(prob, guesses, depth_lo, depth_max, xtol, shift=0.0, w0=0.05, n_try=6, w_rest=None):
    """Crossings of ``prob`` near ``guesses`` (crossings at a coarser resolution), or None.

    Each crossing is bracketed inside the interval halfway to its neighbours (brackets of
    half-width ``w0`` in log depth, widening by 2.5, around the guess moved by ``shift``, the
    log change of the first crossing between the same two resolutions at the neighbouring
    speed) and refined as in :func:`_roots`. None when a bracket fails (a crossing moved
    further than halfway to a neighbour, or vanished): the caller scans.
    """
    g = np.log(np.asarray(guesses, float))
    n = g.size
    out = []
    for k in range(n):
        lo_u = np.log(depth_lo) if k == 0 else 0.5 * (g[k - 1] + g[k])
        hi_u = np.log(depth_max) if k == n - 1 else 0.5 * (g[k] + g[k + 1])
        s = 1.0 if k % 2 == 0 else -1.0
        u = min(max(g[k] + shift, lo_u + 0.5 * w0), hi_u - 0.5 * w0)
        w = w0 if k == 0 or w_rest is None else w_rest     # w_rest: the further crossings
        br = _bracket_one(prob, u, s, lo_u, hi_u, w0=w, n_try=n_try)
        if br is None:
            return None
        out.append(_refine(prob, *br, xtol))
    return np.array(out)


def _extrapolate(fine, coarse, order):
    """Richardson value and error estimate of crossings at two resolutions (ratio 2)."""
    corr = (fine - coarse) / (2.0 ** order - 1.0)
    return fine + corr, np.abs(corr)


def _conservative(fine, extrap):
    """Crossing by crossing, the value on the safe side: the smaller of the pair for the onset
    of chatter (even crossings), the larger for the end of an unstable band (odd ones)."""
    even = np.arange(fine.size) % 2 == 0
    return np.where(even, np.minimum(fine, extrap), np.maximum(fine, extrap))


#: Default of ``scan_every`` for large period maps (those solved by Arnoldi): full depth scan
#: (the island-safe search of :func:`_roots`) at every ``SCAN_EVERY``-th speed, the speeds in
#: between follow the crossings of their neighbour (see :func:`_continue_roots`). Small maps
#: (cheap eigenvalues) get the full scan at every speed. 1: full scan everywhere (reference).
SCAN_EVERY = 8


def _continue_roots(prob, prev, prev2, depth_lo, depth_max, xtol, n_iter=4, kinds_out=None):
    """Crossings at one speed by continuation from the neighbouring speed's crossings.

    Each crossing is predicted (extrapolated in log depth from the two previous speeds), then
    bracketed by a pair of depths ``exp(+-2 xtol)`` around the prediction; a pair that does
    not bracket gives a Newton step on log rho (slope from the pair) and a new pair, at most
    ``n_iter`` times. Check points below the first crossing and between crossings must keep
    the sign they had at the neighbouring speed. Returns None when any of this fails (the
    caller then runs the full scan). With ``kinds_out`` (a list), the kind of the dominant
    multiplier at the unstable point of each final bracket ('flip', 'hopf' or 'fold', read off
    the spectrum branches there) is appended for every crossing.
    """
    n = len(prev)
    if n == 0:
        return None
    up = np.log(np.asarray(prev, float))
    if prev2 is not None and len(prev2) == n:
        step = np.clip(up - np.log(np.asarray(prev2, float)), -0.1, 0.1)
        u = up + step
    else:
        u = up.copy()
    sgn = np.where(np.arange(n) % 2 == 0, 1.0, -1.0)     # f goes from -sgn to +sgn
    w = 2.0 * xtol
    lo_u, hi_u = np.log(depth_lo), np.log(depth_max)
    # check points: below the first crossing (stable), between crossings (sign of that band)
    checks, check_sign = [], []
    if up[0] - lo_u > 0.3:
        pts = np.linspace(lo_u, up[0] - 0.15, 3)[:-1] if up[0] - lo_u > 0.6 else [0.5 * (lo_u + up[0])]
        checks += list(pts)
        check_sign += [-1.0] * len(pts)
    for k in range(n - 1):
        if up[k + 1] - up[k] > 0.3:
            checks.append(0.5 * (up[k] + up[k + 1]))
            check_sign.append(sgn[k])
    if hi_u - up[-1] > 0.3:                              # above the last crossing
        checks.append(0.5 * (up[-1] + hi_u))
        check_sign.append(sgn[-1])
    roots = np.full(n, np.nan)
    kind_at = [""] * n
    todo = np.arange(n)
    first = True
    for _ in range(n_iter):
        if np.any(u[todo] - w <= lo_u) or np.any(u[todo] + w >= hi_u):
            return None
        pts = np.concatenate([u[todo] - w, u[todo] + w])
        if first:
            pts = np.concatenate([pts, checks])
        vals, vflip, vhopf = prob.spectrum(np.exp(pts))
        if first:
            cv = vals[2 * todo.size:]
            if np.any(cv * np.asarray(check_sign) <= 0.0):
                return None
            first = False
        f0, f1 = vals[:todo.size], vals[todo.size:2 * todo.size]
        left = []
        for i, k in enumerate(todo):
            a, b = f0[i] * sgn[k], f1[i] * sgn[k]
            if a < 0.0 and b > 0.0:
                u0 = u[k] - w
                roots[k] = np.exp(u0 + 2.0 * w * f0[i] / (f0[i] - f1[i]))
                j = i + todo.size if sgn[k] > 0 else i          # the unstable point of the pair
                kind_at[k] = ("flip" if vflip[j] >= vals[j] else
                              ("hopf" if vhopf[j] >= vals[j] else "fold"))
                continue
            slope = (f1[i] - f0[i]) / (2.0 * w)
            if slope * sgn[k] <= 0.0:
                return None
            u_new = u[k] - 0.5 * (f0[i] + f1[i]) / slope
            if abs(u_new - up[k]) > 0.3:
                return None
            u[k] = u_new
            left.append(k)
        todo = np.array(left, dtype=int)
        if todo.size == 0:
            break
    else:
        return None
    if np.any(np.diff(roots) <= 0.0):
        return None
    if kinds_out is not None:
        kinds_out.extend(kind_at)
    return roots


def _discrete_lobes(dyn, cut, rpm, method, depth_max, steps, n_scan, island_margin, rtol, sampling,
                    scan_every=None, rtol_depth=RTOL_DEPTH, max_steps=None):
    rpm = _rpm_array(rpm)
    if steps is not None:
        steps = val.positive_int("steps", steps, 4)
    n_scan = val.positive_int("n_scan", n_scan, 3)
    rtol = val.in_range("rtol", rtol, 1e-10, 0.1)
    if rtol_depth is not None:
        rtol_depth = val.in_range("rtol_depth", rtol_depth, 1e-6, 0.5)
        rtol = min(rtol, 0.05 * rtol_depth)       # each level's root far inside the tolerance
    max_steps = MAX_STEPS if max_steps is None else val.positive_int("max_steps", max_steps, 4)
    xtol = np.log1p(rtol)
    models = [modal_at(dyn, float(r)) for r in rpm]
    auto_max = depth_max is None
    if auto_max:
        floor = max(absolute_minimum_depth(m, cut) for m in (models[0], models[-1]))
        depth_max = 10.0 * floor
        depth_cap = DEPTH_MAX_CAP * floor
    depth_max = val.positive("depth_max", depth_max)
    depth_lo = depth_max / 200.0
    if scan_every is not None:
        scan_every = val.positive_int("scan_every", scan_every, 1)
    every = 1
    n_speed = rpm.size
    steps_at = np.array([steps if steps is not None else physics_steps(models[i], cut, rpm[i])
                         for i in range(n_speed)], dtype=int)
    crossings = [None] * n_speed
    kinds = [None] * n_speed
    freqs = [None] * n_speed
    searched = np.full(n_speed, depth_max)
    problems = {}

    def problem(i):
        if i not in problems:
            problems.clear()
            problems[i] = _SpeedProblem(models[i], cut, float(rpm[i]), method, int(steps_at[i]),
                                        sampling)
        return problems[i]

    def full(i, prev):
        prob = problem(i)
        hints = [c * f for c in prev for f in (0.98, 0.995, 1.005, 1.02)]
        roots = _roots(prob, depth_lo, depth_max, n_scan, hints, island_margin, xtol)
        top = depth_max
        while auto_max and roots.size == 0 and top < depth_cap:
            # stable over the whole range: the range comes from the zero-order floor, which
            # can sit far below flip lobes of a lightly damped mode; look further up
            low, top = top, min(top * DEPTH_MAX_GROWTH, depth_cap)
            roots = _roots(prob, low, top, max(n_scan // 2, 4), [], island_margin, xtol)
        searched[i] = top
        store(i, roots, [prob.classify(a) for a in roots])

    def store(i, roots, ck):
        crossings[i] = np.asarray(roots, float)
        kinds[i] = tuple(k for k, _ in ck)
        freqs[i] = np.array([f for _, f in ck])

    def continued(i):
        """Crossings and classes at speed i by continuation from i - 1, or None."""
        prob = problem(i)
        prev2 = None if i < 2 else crossings[i - 2]
        kind_at = []
        roots = _continue_roots(prob, crossings[i - 1], prev2, depth_lo, depth_max, xtol,
                                kinds_out=kind_at)
        if roots is None:
            return None
        if rtol_depth is not None and 2 * int(steps_at[i]) <= max_steps:
            # the ladder recomputes the first crossing's chatter frequency at its finest level:
            # here its kind is read off the spectrum branches at the unstable end of its final
            # bracket (2 xtol away), the frequency left for the ladder
            first = [(kind_at[0], np.nan)]
            ck = first + [prob.classify(a) for a in roots[1:]]
        else:
            ck = [prob.classify(a) for a in roots]
        if tuple(k for k, _ in ck) != kinds[i - 1]:
            return None                  # the critical multiplier changed kind: full scan
        return roots, ck

    last_full = -1                       # index of the last speed with a full scan
    for i in range(n_speed):
        if i == 1:
            big = KRYLOV_DIM > 0 and getattr(problems.get(0), "map_size", 0) > 2 * KRYLOV_DIM + 8
            cont_default = big or rtol_depth is not None
            every = scan_every if scan_every is not None else (
                max(int(SCAN_EVERY), 1) if cont_default else 1)
        anchor = i == 0 or i % every == 0 or i == n_speed - 1
        cont = None if i == 0 or every == 1 else continued(i)
        if cont is not None and not anchor:
            store(i, *cont)
            continue
        full(i, [] if i == 0 else list(crossings[i - 1]))
        if i > 0 and last_full < i - 1:
            agree = cont is not None and crossings[i].size == cont[0].size and kinds[i] == tuple(
                k for k, _ in cont[1])
            if cont is None:
                agree = crossings[i].size == crossings[i - 1].size
            # the full scan found crossings the continuation did not follow: walk back with full
            # scans until a continued speed is confirmed
            j = i - 1
            while not agree and j > last_full:
                old_n, old_k = crossings[j].size, kinds[j]
                full(j, list(crossings[j - 1]))
                agree = crossings[j].size == old_n and kinds[j] == old_k
                j -= 1
        last_full = i
    problems.clear()
    error = np.zeros(n_speed)
    if rtol_depth is not None:
        failed = []
        shifts = {}                       # log change of the first crossing per level pair
        for i in range(n_speed):
            ok, error[i] = _accuracy(i, models[i], cut, rpm[i], method, sampling, steps_at,
                                     crossings, kinds, freqs, searched[i], depth_lo, n_scan,
                                     island_margin, xtol, rtol_depth, max_steps, ORDER[method],
                                     shifts)
            if not ok:
                failed.append(float(rpm[i]))
        for i in range(n_speed):
            if freqs[i].size and np.isnan(freqs[i][0]):      # not reclassified by the ladder
                prob = _SpeedProblem(models[i], cut, float(rpm[i]), method, int(steps_at[i]), sampling)
                freqs[i] = np.array([prob.classify(crossings[i][0])[1]] + list(freqs[i][1:]))
        if failed:
            shown = ", ".join(f"{r:.6g}" for r in failed[:12]) + (" ..." if len(failed) > 12 else "")
            warnings.warn(
                f"lobes ({method}): the critical depth did not reach rtol_depth = {rtol_depth:g} "
                f"within max_steps = {max_steps} steps per tooth period at {len(failed)} of "
                f"{n_speed} speeds (rpm: {shown}); the reported depth there is the conservative "
                f"value of the finest pair and depth_error its estimated error",
                ChatterkitWarning, stacklevel=3)
    depth = np.array([c[0] if c.size else np.inf for c in crossings])
    kind = np.array([k[0] if k else "" for k in kinds])
    fq = np.array([f[0] if f.size else np.nan for f in freqs])
    return Lobes(rpm, depth, fq, kind, tuple(crossings), tuple(kinds), tuple(freqs),
                 float(searched.max()), method, depth_error=error, searched_depth_max=searched,
                 steps=steps_at)


def _reclassify_first(prob, fine, freqs, kinds, i):
    """Chatter frequency of the first crossing from the finest resolution (kinds kept)."""
    if fine.size and kinds[i] and len(kinds[i]) == fine.size:
        freqs[i] = np.array([prob.classify(fine[0])[1]] + list(freqs[i][1:]))


def _accuracy(i, modal, cut, rpm, method, sampling, steps_at, crossings, kinds, freqs, top,
              depth_lo, n_scan, island_margin, xtol, rtol_depth, max_steps, order, shifts=None):
    """Refine speed ``i`` until its critical depth meets ``rtol_depth`` (or ``max_steps``).

    Resolutions m, 2m, 4m, ...: the crossings at each level are polished from the previous
    level's (a full scan when that fails or at a speed without crossings where the deepest
    examined depth turns unstable). With two levels of the same crossing count the Richardson
    estimate (``order``; the observed order once three levels agree, clipped to [1, order])
    gives the error of the finer one; the stored crossings are the conservative value of the
    pair (fine and extrapolated, :func:`_conservative`). Updates ``crossings``, ``kinds``,
    ``freqs`` and ``steps_at`` in place; returns (met, error of the first crossing).
    """
    coarse = crossings[i]
    m = int(steps_at[i])
    history = [coarse]
    shifts = {} if shifts is None else shifts
    level = 0
    while True:
        level += 1
        m2 = 2 * m
        if m2 > max_steps:
            break
        prob = _SpeedProblem(modal, cut, float(rpm), method, m2, sampling)
        if coarse.size == 0:
            chk, m_chk = _stable_check_problem(prob, modal, cut, rpm, method, sampling, m2)
            if np.all(chk.spectrum([top, np.sqrt(depth_lo * top)])[0] < 0.0):   # one batch
                steps_at[i] = m_chk
                return True, 0.0
            prob, m2 = chk, m_chk           # unstable at the top: scan where it was seen
            fine = _roots(prob, depth_lo, top, n_scan, [], island_margin, xtol)
        else:
            shift = shifts.get(level)
            if shift is None:
                fine = _polish(prob, coarse, depth_lo, top, xtol)
            else:
                # bracket half-width from how well the neighbour's shift predicted the last one
                # (the shift varies slowly along rpm): usually one batch of two depths brackets
                # the root inside 10 xtol, so no refinement pass is needed; a miss widens it
                w_old = max(2.5 * xtol, 0.1 * abs(shift))
                w0 = w_old
                prev = shifts.get(("prev", level))
                if prev is not None:
                    w0 = max(2.5 * xtol, min(w_old, 2.0 * abs(shift - prev)))
                fine = _polish(prob, coarse, depth_lo, top, xtol, shift=shift, w0=w0, n_try=9,
                               w_rest=w_old)
            if fine is None:
                hints = [c * f for c in coarse for f in (0.98, 1.02)]
                fine = _roots(prob, depth_lo, top, n_scan, hints, island_margin, xtol)
        steps_at[i] = m2
        if fine.size and coarse.size:
            if level in shifts:
                shifts[("prev", level)] = shifts[level]
            shifts[level] = float(np.log(fine[0] / coarse[0]))
        if fine.size != coarse.size:
            # a crossing appeared or vanished (an island resolved): classify anew, go finer
            crossings[i] = fine
            ck = [prob.classify(a) for a in fine]
            kinds[i] = tuple(k for k, _ in ck)
            freqs[i] = np.array([f for _, f in ck])
            coarse, m, history = fine, m2, [fine]
            continue
        p = order
        if len(history) >= 2 and history[-2].size == fine.size and fine.size:
            d1, d2 = coarse[0] - history[-2][0], fine[0] - coarse[0]
            if d1 != 0.0 and d2 != 0.0 and np.sign(d1) == np.sign(d2):
                p = float(np.clip(np.log2(abs(d1 / d2)), 1.0, order))
        if fine.size == 0:
            crossings[i] = fine
            return True, 0.0
        extrap, err = _extrapolate(fine, coarse, p)
        crossings[i] = _conservative(fine, extrap)
        history.append(fine)
        if err[0] <= rtol_depth * crossings[i][0]:
            if not _chatter_mode_resolved(prob, modal, cut, rpm, m, fine, freqs, kinds, i):
                coarse, m, last = fine, m2, prob      # chatters on a mode the pair under-resolves
                continue
            _reclassify_first(prob, fine, freqs, kinds, i)
            return True, float(err[0])
        coarse, m, last = fine, m2, prob
    # work limit: keep the finest level's conservative value; error from the last pair if any
    if len(history) >= 2:
        _reclassify_first(last, history[-1], freqs, kinds, i)
        extrap, err = _extrapolate(history[-1], history[-2], order)
        return False, float(err[0]) if err.size else 0.0
    if coarse.size == 0:
        return False, 0.0
    return False, float(coarse[0])        # no pair at all: the error is the depth itself


# =============================================================================== public API
def _resolve_method(dyn, method):
    """The method ``'auto'`` stands for: 'sd' when the dynamics carry modes, else 'zoa'.

    sd and fd both converge at second order in the critical depth (see
    ``benchmarks/study_lobe_convergence.py``); at equal steps sd has the smaller error
    constant on the cases measured and its step maps are cheaper, so it meets a tolerance
    first. Dynamics without modes (an ``FRFMatrix``) leave only the zero-order method, whose
    averaging error is not controlled: a ChatterkitWarning says so.
    """
    if method != "auto":
        return method
    if isinstance(dyn, ModalModel) or (isinstance(dyn, SpeedDependentFRF) and dyn.modal is not None):
        return "sd"
    warnings.warn("method='auto' with dynamics without modal models: zero-order lobes (zoa), "
                  "whose error against the delay equation is not estimated (fit modes for sd)",
                  ChatterkitWarning, stacklevel=3)
    return "zoa"


def lobes(dyn: ModalModel | FRFMatrix | SpeedDependentFRF, cut: Cut, rpm: ArrayLike | None = None,
          method: str = "auto", depth_max: float | None = None, steps: int | None = None,
          n_scan: int = 16, island_margin: float = 0.15, rtol: float = 1e-4,
          sampling: str = "average", scan_every: int | None = None,
          rtol_depth: float | None = RTOL_DEPTH, max_steps: int | None = None) -> Lobes:
    """Stability lobes of a milling cut.

    Parameters
    ----------
    dyn : ModalModel, FRFMatrix or SpeedDependentFRF
        Tool-point dynamics. ``'sd'``/``'fd'`` need modes (a ModalModel, or a SpeedDependentFRF
        with modal models, interpolated at each rpm); ``'zoa'`` takes any of the three.
    cut : Cut
        The milling operation.
    rpm : array_like
        Spindle speeds (rev/min), > 0. Default 400 speeds from 5,000 to 25,000.
    method : {'auto', 'sd', 'fd', 'zoa'}
        ``'auto'`` (default): the method that meets ``rtol_depth`` fastest ('sd' with the
        resolution ladder below; 'zoa', with a warning, for dynamics without modes);
        semi-discretization, full-discretization or zero-order (Altintas & Budak 1995).
    depth_max : float, optional
        Largest axial depth examined (m), > 0. Default: ten times the smallest zero-order
        limit, grown (by ``DEPTH_MAX_GROWTH`` up to ``DEPTH_MAX_CAP`` zero-order limits) at a
        speed where no crossing lies below it; ``Lobes.searched_depth_max`` holds the depth
        examined at each speed.
    steps : int, optional
        Steps per tooth period of the first resolution (default from the physics at each
        speed, :func:`physics_steps`).
    n_scan : int
        Depth-scan points per speed (sd/fd).
    island_margin : float
        Local extrema of log rho within this distance of 0 are refined (sd/fd).
    rtol : float
        Relative tolerance of each root at one resolution (tightened to ``rtol_depth / 20``).
    sampling : {'average', 'nodal'}
        Sampling of the periodic coefficient in fd.
    scan_every : int, optional
        sd/fd: full island-safe depth scan at every ``scan_every``-th speed (and the last); the
        speeds in between follow the neighbouring speed's crossings (falling back to the full
        scan when that fails or a crossing changes kind, and re-scanning back when a full scan
        disagrees). Islands or gaps that open and close between two full scans without touching
        the check depths can be missed there (the critical depth itself is followed; a missed
        gap is reported unstable, the safe side). 1: full scan at every speed. Default:
        ``SCAN_EVERY`` (8) with the accuracy ladder (``rtol_depth`` set) or for large period
        maps (e.g. several modes at high immersion); 1 for small maps at one fixed resolution.
    rtol_depth : float or None
        sd/fd: relative tolerance of every critical depth against the converged value
        (default 0.01). None: one resolution (``steps``), no refinement (``depth_error`` 0).
    max_steps : int, optional
        Work limit of the refinement, steps per tooth period (default ``MAX_STEPS``).

    Returns
    -------
    Lobes
        With ``depth_error`` (m) and ``searched_depth_max`` (m) at each speed.

    Warns
    -----
    ChatterkitWarning
        Naming the speeds where ``rtol_depth`` is not met within ``max_steps``.
        With ``Cut(process_damping=C)``: naming the speeds where the depth rests on the linear
        indentation model (gain over the undamped depth above 2, no limit at all, or a cutting
        speed below the model's range; :mod:`stability.process_damping_check`, which also
        fills ``Lobes.process_damping_gain`` / ``process_damping_flag`` from a second run
        without process damping).

    Notes
    -----
    **Accuracy** (sd, fd). At each speed the lobes are first found at the resolution from the
    physics (:func:`physics_steps`), then every crossing is recomputed at twice the steps,
    four times, ... The critical depth is *converged* when the Richardson estimate of its
    error, ``|a_2m - a_m| / (2^p - 1)`` (p the order of the method, 2 for both, or the order
    observed over three resolutions, never taken above 2), is at most ``rtol_depth`` times
    the depth. The depth reported is the smaller of ``a_2m`` and its Richardson extrapolation
    (for the end of an unstable band, the larger), so it does not lie on the unsafe side of
    the finest computed value; ``depth_error`` is the estimate. The tolerance is checked on
    that critical depth; the further crossings (islands) are recomputed at the same
    resolutions and extrapolated the same way, without a check of their own.
    Large period maps (low speeds: many vibration cycles per tooth period) are never formed:
    ARPACK finds their leading multipliers from the step maps (``MATRIX_FREE_MIN``).
    """
    _check_cut(cut)
    given = dyn
    dyn = rotate_dynamics(dyn, cut.feed_angle_deg)     # into the cut frame (issue 18)
    _check_method(method)
    requested = method
    method = _resolve_method(dyn, method)
    if rpm is None:
        rpm = np.linspace(5000.0, 25000.0, 400)
    if method == "zoa":
        return zoa_lobes(dyn, cut, rpm, depth_max=depth_max)
    if requested == "auto" and steps is None and _floquet.covers(cut):
        # low speeds of a uniform-pitch cut: the determinant method (stability.floquet_det)
        result = _floquet_auto(dyn, cut, rpm, depth_max, n_scan, island_margin, rtol, sampling,
                               scan_every, rtol_depth, max_steps)
    else:
        result = _discrete_lobes(dyn, cut, rpm, method, depth_max, steps, n_scan, island_margin, rtol,
                                 sampling, scan_every, rtol_depth, max_steps)
    # with process damping: the same lobes without it, the gain and the flags (issue 19 checks)
    return _pd_check.check_lobes(
        result, cut, lambda c, r, m: lobes(given, c, r, m, depth_max, steps, n_scan, island_margin, rtol,
                                           sampling, scan_every, rtol_depth, max_steps))


def critical_depth(dyn: ModalModel | FRFMatrix | SpeedDependentFRF, cut: Cut, rpm: float = 15000.0,
                   method: str = "auto", depth_max: float | None = None, steps: int | None = None,
                   rtol: float = 1e-5, **kwargs: Any) -> float:
    """Smallest unstable axial depth at one spindle speed (m).

    Parameters
    ----------
    dyn : ModalModel, FRFMatrix or SpeedDependentFRF
        Tool-point dynamics (see :func:`lobes`).
    cut : Cut
        The milling operation.
    rpm : float
        Spindle speed (rev/min), > 0.
    method : {'auto', 'sd', 'fd', 'zoa'}
        See :func:`lobes` (default 'auto').
    depth_max : float, optional
        Largest depth examined (m); ``inf`` is returned when the cut is stable up to it.
        Default from the physics (see :func:`lobes`).
    steps : int, optional
        Steps per tooth period of the first resolution (sd/fd).
    rtol : float
        Relative tolerance of the root at one resolution.
    **kwargs
        Passed on to :func:`lobes` (``rtol_depth``: tolerance against the converged depth,
        default 0.01).

    Returns
    -------
    float
        Critical depth (m), or ``inf``.

    Examples
    --------
    >>> import tooling
    >>> cut = Cut(tool=tooling.EndMill(diameter=0.02, flutes=2),
    ...           coefficients=tooling.CuttingCoefficients(ktc=6e8, krc=2e8), radial_immersion=0.1)
    >>> dyn = ModalModel.uncoupled(x=[(922.0, 0.011, 1.34005e6)])
    >>> round(critical_depth(dyn, cut, rpm=15000.0) * 1e3, 1)  # converged value: 4.346 mm
    4.3
    """
    rpm = val.positive("rpm", rpm)
    lob = lobes(dyn, cut, [rpm], method=method, depth_max=depth_max, steps=steps, rtol=rtol, **kwargs)
    return float(lob.axial_depth[0])


def stability_map(dyn: ModalModel | SpeedDependentFRF, cut: Cut, rpm: ArrayLike, depth: ArrayLike,
                  method: str = "sd", steps: int | str | None = None,
                  sampling: str = "average") -> StabilityMap:
    """Spectral radius of the period map over an (rpm, depth) grid.

    Parameters
    ----------
    dyn : ModalModel or SpeedDependentFRF (with modal models)
    cut : Cut
    rpm : array_like
        Spindle speeds (rev/min), > 0.
    depth : array_like
        Axial depths (m), > 0 (stored as :attr:`StabilityMap.axial_depth`; the argument keeps
        its 0.1 name, which error messages use).
    method : {'sd', 'fd'}
    steps : int or 'auto', optional
        Steps per tooth period. Default: the fixed 60 of release 0.1, whose error is not
        estimated (at low speeds or low immersion the rho = 1 contour can then lie far on the
        unsafe side: compare :func:`lobes`). ``'auto'``: at each speed the resolution at which
        :func:`lobes` (same method, depths up to ``max(depth)``, ``rtol_depth`` 1 %) met its
        tolerance, so the contour agrees with the accuracy-controlled lobes; costs one lobe
        computation more. The resolution used is kept in :attr:`StabilityMap.steps`.
    sampling : {'average', 'nodal'}
        fd only.

    Returns
    -------
    StabilityMap
    """
    _check_cut(cut)
    dyn0 = dyn
    dyn = rotate_dynamics(dyn, cut.feed_angle_deg)     # into the cut frame (issue 18)
    if method not in ("sd", "fd"):
        raise InputError("method", method, "'sd' or 'fd' (the spectral radius needs a period map)")
    rpm = _rpm_array(rpm)
    depth = val.finite_array("depth", depth, ndim=1, positive=True)
    if isinstance(steps, str) and steps == "auto":
        # (lobes warns, naming the speeds, where the tolerance was not met within MAX_STEPS)
        steps_at = lobes(dyn0, cut, rpm, method=method, depth_max=float(depth.max()),
                         sampling=sampling).steps
        steps_at = np.asarray(steps_at, dtype=int)
    else:
        steps = _default_steps(method) if steps is None else val.positive_int("steps", steps, 4)
        steps_at = np.full(rpm.size, steps, dtype=int)
    rho = np.empty((rpm.size, depth.size))
    for i, r in enumerate(rpm):
        rho[i] = _SpeedProblem(modal_at(dyn, float(r)), cut, float(r), method, int(steps_at[i]),
                               sampling).rho(depth)
    return StabilityMap(rpm, depth, rho, method, steps=steps_at)


# =============================================================================== low speeds
#: ``method='auto'`` uses the determinant method (:mod:`stability.floquet_det`) for a
#: uniform-pitch cut at the speeds with at least this many periods of the highest natural
#: frequency in a tooth period.
LOW_SPEED_CYCLES = 4.0
#: ... and at most this many states (2: one mode). Its cost per evaluation grows as d^3 against
#: d^2 for the dense engine's matrix-free products: measured (bench_lobe_speed, 200 speeds
#: 500-5,000 rpm) 1.33x faster than the dense engine on issue 12 case 1 (d = 2) but 2.3x
#: slower on case 2 (d = 4), which therefore keeps the dense engine.
LOW_SPEED_MAX_STATES = 2


def _floquet_auto(dyn, cut, rpm, depth_max, n_scan, island_margin, rtol, sampling, scan_every,
                  rtol_depth, max_steps):
    """``method='auto'`` for a uniform-pitch cut: the low speeds (``LOW_SPEED_CYCLES``) of a
    one-mode model (``LOW_SPEED_MAX_STATES``)
    go to the determinant method of :mod:`stability.floquet_det` (the same sd map, cost
    independent of the history length), the others to :func:`_discrete_lobes`."""
    rpm = _rpm_array(rpm)
    models = [modal_at(dyn, float(r)) for r in rpm]
    steps_at = np.array([physics_steps(m, cut, r) for m, r in zip(models, rpm)], dtype=int)
    # low speed: at least LOW_SPEED_CYCLES periods of the highest mode in a tooth period
    # (period maps of hundreds of rows once the ladder resolves them)
    cycles = np.array([60.0 / (cut.tool.flutes * r) * float(np.max(m.freq_hz))
                       for m, r in zip(models, rpm)])
    states = np.array([2 * m.freq_hz.size for m in models])
    low = (cycles >= LOW_SPEED_CYCLES) & (states <= LOW_SPEED_MAX_STATES)
    if not low.any():
        return _discrete_lobes(dyn, cut, rpm, "sd", depth_max, None, n_scan, island_margin, rtol,
                               sampling, scan_every, rtol_depth, max_steps)
    rtol = val.in_range("rtol", rtol, 1e-10, 0.1)
    if rtol_depth is not None:
        rtol_depth = val.in_range("rtol_depth", rtol_depth, 1e-6, 0.5)
        rtol = min(rtol, 0.05 * rtol_depth)
    max_steps = MAX_STEPS if max_steps is None else val.positive_int("max_steps", max_steps, 4)
    cap = None
    if depth_max is None:
        floor = max(absolute_minimum_depth(m, cut) for m in (models[0], models[-1]))
        depth_max, cap = 10.0 * floor, DEPTH_MAX_CAP * floor
    depth_max = val.positive("depth_max", depth_max)
    idx = np.nonzero(low)[0]
    det = _floquet.det_lobes([models[i] for i in idx], cut, rpm[idx], steps_at[idx], depth_max,
                             depth_cap=cap, n_scan=val.positive_int("n_scan", n_scan, 3),
                             island_margin=island_margin, xtol=float(np.log1p(rtol)),
                             rtol_depth=rtol_depth, max_steps=max_steps, order=ORDER["sd"],
                             scan_every=SCAN_EVERY if scan_every is None else int(scan_every),
                             growth=DEPTH_MAX_GROWTH)
    if low.all():
        return det
    dense = _discrete_lobes(dyn, cut, rpm[~low], "sd", None if cap is not None else depth_max,
                            None, n_scan, island_margin, rtol, sampling, scan_every, rtol_depth,
                            max_steps)
    return _floquet.merge_lobes(rpm, low, det, dense)


# =============================================================================== many-mode ladder
def _chatter_mode_resolved(prob, modal, cut, rpm, m, fine, freqs, kinds, i):
    """True when the coarse level ``m`` of an accepted Richardson pair has ``STEPS_PER_CYCLE``
    steps per period of the chatter mode of the first crossing (the mode nearest its chatter
    frequency, :mod:`stability._resolution`); always True for one mode or without
    ``LEAD_MODE_STEPS`` (the first level already resolves the highest mode). The chatter
    frequency of ``fine[0]`` at the fine level is stored in ``freqs`` (as
    :func:`_reclassify_first` would)."""
    if not LEAD_MODE_STEPS or np.asarray(modal.freq_hz).size <= 1 or not fine.size:
        return True
    need = _res.cycle_steps(_res.nearest_mode(modal, np.nan), cut, rpm, STEPS_PER_CYCLE)
    if m >= need:                       # resolves even the highest mode: nothing to check
        return True
    _reclassify_first(prob, fine, freqs, kinds, i)
    f_c = float(freqs[i][0]) if freqs[i].size else np.nan
    need = _res.cycle_steps(_res.nearest_mode(modal, f_c), cut, rpm, STEPS_PER_CYCLE)
    return m >= need


def _stable_check_problem(prob, modal, cut, rpm, method, sampling, m2):
    """The problem (and its steps) on which a speed without crossings is confirmed stable up
    to the deepest examined depth: ``prob`` itself, or with ``LEAD_MODE_STEPS`` at least
    twice ``STEPS_PER_CYCLE`` steps per period of the highest mode (no chatter frequency tells
    which mode would chatter first, so the check is the old rule's: its first level doubled)."""
    if not LEAD_MODE_STEPS or np.asarray(modal.freq_hz).size <= 1:
        return prob, m2
    full = int(min(MAX_STEPS, 2 * np.ceil(_res.cycle_steps(float(np.max(modal.freq_hz)), cut, rpm,
                                                           STEPS_PER_CYCLE))))
    if m2 >= full:
        return prob, m2
    return _SpeedProblem(modal, cut, float(rpm), method, full, sampling), full
