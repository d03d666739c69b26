"""Low-speed lobes from the characteristic function of the semi-discretization map (issue 12).

For uniform pitch the delay equals the period, ``tau = T = m dt`` exactly (``r = m``), so a
Floquet solution of the sd map of :mod:`stability._lobe_kernels` with multiplier mu obeys
``y_{i-m} = mu^-1 y_i``. The step map ``x_{i+1} = P_i x_i + Q0_i y_{i-m} + Q1_i y_{i-m+1}``
(``y = C x``; Q0, Q1 the weights of the two history samples of the linear delay interpolation,
for any offset ``delta = r dt - tau``) then closes over one period on the d-dimensional state
alone. With ``z = 1 / mu``::

    (I - z Q1_i C) x_{i+1} = (P_i + z Q0_i C) x_i,     x_m = mu x_0,

and the period map Phi (size d + m p) satisfies exactly

    det(I - z Phi) = h(z) = det(I - z M(z)) prod_i det(I_p - z C Q1_i),
    M(z) = prod_i (I - z Q1_i C)^-1 (P_i + z Q0_i C)

(:mod:`stability._floquet_kernels`). h is a polynomial whose zeros are the reciprocals of the
non-zero multipliers; one evaluation costs ``O(m d^3)``, independent of the history length.
The multipliers outside the unit circle are the zeros of h inside it: their number is the
winding number of h along ``|z| = 1`` (argument principle), so the count at a depth needs no
eigenvalue solver. This module finds the boundary of the same discrete map as ``method='sd'``
at equal steps (same roots up to the root tolerance):

1. **count** (:meth:`_DetSpeed.count`): the phase of h on the upper half circle (h is real on
   the real axis and ``h(conj z) = conj h(z)``) sampled adaptively: every interval must have
   its sampled phase increment equal (within 0.5 rad) to the trapezoidal integral of the
   exact phase derivative ``Re(z h'/h)``; an interval that fails is halved. A zero within
   the sample spacing of the circle makes the two disagree, so the grid closes in on it and
   the winding number is not miscounted;
2. **scan** in depth on a geometric grid (counts), with the zeros of h nearest the circle
   (Newton from the local minima of ``|h|`` on the circle) giving the leading near-circle
   multiplier at each grid depth; a local maximum of its modulus within ``island_margin``
   of 1 between stable grid depths is refined (islands), as in the dense engine;
3. **crossing**: a 2-D root search in (theta, depth): at each depth Newton on h in the
   complex z plane (the critical multiplier, tracked from the previous depth), and regula
   falsi (Illinois) on ``log |mu(depth)|`` in log depth between a stable and an unstable
   depth. The kind follows from mu at the root: complex (``'hopf'``), ``-1`` (``'flip'``,
   theta = pi) or ``+1`` (``'fold'``, theta = 0);
4. **accuracy**: the ladder of :func:`stability.lobes` (m, 2m, 4m, ...: each crossing polished
   from the coarser level, Richardson error with the observed order clipped to [1, 2], the
   conservative value of the pair, a rescan when a crossing appears or vanishes), so
   ``depth_error`` means what it means for 'sd'. Between full scans (every ``scan_every``-th
   speed) a speed starts from its neighbour's crossings; its first crossing is certified by
   a count (zero multipliers outside) just below it and at check depths below it, else the
   speed is scanned in full.

Covered: uniform pitch (one delay equal to the tooth period), any helix, general cutters,
process damping and first-order (complex-mode) models (they change P, Q0, Q1, not the
structure). Not covered: variable pitch (several delays, none equal to the period):
:func:`covers` says so, and ``lobes(method='auto')`` keeps the dense engine there.
"""

from __future__ import annotations

import numpy as np

from chatterkit.errors import ChatterkitWarning, ConvergenceError, InputError
from stability import _floquet_kernels as _fk
from stability import _lobe_kernels as _kernels
from stability.milling_dde import MillingDDE
from stability.results import Lobes

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

#: Initial samples of the upper half circle in the winding count (refined adaptively).
THETA_SAMPLES = 33
#: Largest difference between the sampled phase increment of an interval and the integral of
#: the phase derivative before the interval is halved (rad).
PHASE_TOL = 0.5
#: Refinement limit of the count (samples on the half circle).
MAX_THETA_SAMPLES = 256
#: Halving rounds of the count before it gives up.
MAX_THETA_ROUNDS = 12
#: Relative distance from a crossing of the certificate counts on either side of it.
CERTIFY_GAP = 2e-3
#: Count of a depth where the winding number could not be resolved (treated as unstable).
UNRESOLVED = -1
#: Largest change of the angle of the critical multiplier between two resolutions (rad) for
#: a polished crossing to count as the same one.
ANGLE_JUMP = 0.5
#: Newton iterations on h for one zero.
NEWTON_ITER = 40


def covers(cut) -> bool:
    """True when the determinant method is used for ``cut``: uniform pitch (one delay, equal
    to the tooth period), and only what its tests cover: a straight-flute cylindrical end
    mill without process damping. A helix, a ball/bull-nose/indexable cutter or process
    damping only change the step matrices and would be structurally covered, but they are not
    tested against the dense engine, so ``method="auto"`` keeps the dense engine for them.

    Parameters
    ----------
    cut : stability.Cut

    Returns
    -------
    bool
    """
    tool = cut.tool
    return (not bool(tool.variable_pitch) and bool(getattr(tool, "cylindrical", False))
            and float(getattr(tool, "helix_deg", 0.0)) == 0.0
            and not getattr(cut, "process_damping", None))


# =============================================================================== one speed
class _DetSpeed:
    """The characteristic function h(z; depth) of the sd map at one speed and resolution."""

    def __init__(self, modal, cut, rpm, steps):
        dde = MillingDDE(modal, cut, rpm, steps)
        if dde.r.size != 1 or int(dde.r[0]) != dde.m:
            raise InputError("cut", "variable pitch", "uniform pitch for the determinant method")
        self.dde = dde
        self.steps = int(steps)
        self.free = _kernels.sd_phis(np.ascontiguousarray(dde.a_free), dde.dt)[0]
        self._cache = {}
        self.evaluations = 0

    def maps(self, depth):
        """Folded cutting-step recursion at ``depth`` (cached for the last few depths)."""
        key = float(depth)
        hit = self._cache.get(key)
        if hit is not None:
            return hit
        dde = self.dde
        a, b, cutting = dde.sd_blocks([key])
        phi0, c0, c1 = _kernels.sd_step_maps(np.ascontiguousarray(a), np.ascontiguousarray(b),
                                             dde.delta, dde.dt, np.ascontiguousarray(cutting))
        raw = (phi0[0], np.ascontiguousarray(c0[0, :, 0]), np.ascontiguousarray(c1[0, :, 0]),
               np.ascontiguousarray(cutting[0]))
        folded = _fk.fold_free_steps(raw[0], raw[1], raw[2], raw[3], self.free, dde.cd)
        if len(self._cache) > 8:
            self._cache.clear()
        self._cache[key] = hit = (folded, raw)
        return hit

    def h(self, depth, z):
        """log|h|, h/|h| and h'/h at the points z (complex array)."""
        (pp, q0, cg, q1, g0), _ = self.maps(depth)
        z = np.ascontiguousarray(np.atleast_1d(np.asarray(z, dtype=complex)))
        self.evaluations += z.size
        return _fk.char_log(pp, q0, cg, q1, self.dde.cd, g0, z)

    # ------------------------------------------------------------ counting
    def count(self, depth):
        """Number of multipliers outside the unit circle at ``depth`` and the local minima of
        ``|h|`` on the upper half circle (start points of the zero search), or ``(None, ...)``
        when a zero sits on the circle within the refinement limit."""
        phi = np.linspace(0.0, np.pi, THETA_SAMPLES)
        la, ph, dl = self.h(depth, np.exp(1j * phi))
        rounds = 0
        while True:
            rounds += 1
            z = np.exp(1j * phi)
            rate = (z * dl).real                       # d arg h / d phi
            inc = np.angle(ph[1:] / ph[:-1])
            trap = 0.5 * np.diff(phi) * (rate[1:] + rate[:-1])
            bad = np.nonzero(np.abs(inc - trap) > PHASE_TOL)[0]
            if bad.size == 0:
                break
            if phi.size + bad.size > MAX_THETA_SAMPLES or rounds > MAX_THETA_ROUNDS:
                return None, phi[np.argsort(la)[:4]]
            mid = 0.5 * (phi[bad] + phi[bad + 1])
            lm, pm, dm = self.h(depth, np.exp(1j * mid))
            phi = np.concatenate([phi, mid])
            order = np.argsort(phi)
            phi = phi[order]
            la = np.concatenate([la, lm])[order]
            ph = np.concatenate([ph, pm])[order]
            dl = np.concatenate([dl, dm])[order]
        wind = inc.sum() / np.pi
        n_out = int(round(wind))
        if abs(wind - n_out) > 0.25:                  # pragma: no cover - h real on the axis
            raise ConvergenceError(f"winding number {wind} not an integer", iterations=phi.size,
                                   residual=abs(wind - n_out))
        interior = np.nonzero((la[1:-1] <= la[:-2]) & (la[1:-1] <= la[2:]))[0] + 1
        ends = [i for i in (0, phi.size - 1) if la[i] <= la[1 if i == 0 else i - 1]]
        dips = np.concatenate([interior, np.array(ends, dtype=int)])
        dips = dips[np.argsort(la[dips])]
        return n_out, phi[dips]

    # ------------------------------------------------------------ zeros of h
    def zero(self, depth, z0):
        """Zero of h(., depth) by Newton from ``z0`` (complex), or None."""
        z = complex(z0)
        for _ in range(NEWTON_ITER):
            _, _, dl = self.h(depth, [z])
            g = dl[0]
            if not np.isfinite(g) or g == 0.0:
                return None
            step = 1.0 / g
            if abs(step) > 0.5 * max(abs(z), 1e-3):
                step *= 0.5 * max(abs(z), 1e-3) / abs(step)
            z = z - step
            if abs(z.imag) < 1e-13 * abs(z):
                z = complex(z.real, 0.0)
            if abs(step) <= 1e-13 * abs(z):
                return z
        return None

    def near_zeros(self, depth, dips, n_max=2):
        """Zeros of h from the deepest local minima of |h| on the circle (upper half plane)."""
        out = []
        for phi in dips[:n_max]:
            z = self.zero(depth, np.exp(1j * phi))
            if z is None:
                continue
            if z.imag < 0.0:
                z = z.conjugate()
            if all(abs(z - w) > 1e-8 * abs(z) for w in out):
                out.append(z)
        return out

    # ------------------------------------------------------------ classification
    def chatter_frequency(self, depth, z):
        """Chatter frequency (Hz) of the Floquet solution with multiplier 1/z: the dominant
        harmonic of its history, as :meth:`stability.lobes._SpeedProblem._chatter_frequency`."""
        dde = self.dde
        _, (phi0, c0, c1, cutting) = self.maps(depth)
        d = dde.d
        m = dde.m
        cols = np.stack([_fk.orbit(phi0, c0, c1, cutting, self.free, dde.cd, complex(z),
                                   np.eye(d)[j].astype(complex))[-1] for j in range(d)], axis=1)
        _, _, vh = np.linalg.svd(np.eye(d) - z * cols)
        x0 = vh[-1].conj()
        xs = _fk.orbit(phi0, c0, c1, cutting, self.free, dde.cd, complex(z), x0)
        y = xs @ dde.cd.T                                     # (m + 1, p): y_0 .. y_m
        mu = 1.0 / z
        # history y_{-k} = z y_{m-k}, k = 0..m (y_0 itself for k = 0)
        hist = np.concatenate([y[:1], z * y[m - 1::-1][:m]])
        theta = np.angle(mu)
        ks = np.arange(m + 1)
        growth = np.abs(mu) ** (ks / m)
        hist = hist * (growth * np.exp(1j * theta * ks / m))[:, None]
        n_max = m // 2
        n = np.arange(-n_max, n_max + 1)
        omega = (theta + 2.0 * np.pi * n) / dde.period
        g = hist * np.exp(1j * theta * ks / m)[:, None]
        folded = g[:m].copy()
        folded[0] += g[m]
        spec = np.fft.ifft(folded, axis=0) * m
        amp = np.abs(spec[np.mod(n, m)]).sum(axis=1)
        return float(abs(omega[int(np.argmax(amp))]) / (2.0 * np.pi))


def _kind(z):
    if abs(z.imag) > 1e-9 * abs(z):
        return "hopf"
    return "flip" if z.real < 0.0 else "fold"


# =============================================================================== crossings
class _Tracker:
    """log |mu(u)| of the critical multiplier along log depth u, tracked by Newton."""

    def __init__(self, prob, zs):
        self.prob = prob
        self.zs = list(zs)

    def __call__(self, u):
        """max_k log |mu_k(e^u)| over the tracked zeros (None when one is lost)."""
        depth = float(np.exp(u))
        new = []
        for z in self.zs:
            w = self.prob.zero(depth, z)
            if w is None:
                return None
            new.append(w)
        self.zs = new
        vals = [-np.log(abs(w)) for w in new]
        k = int(np.argmax(vals))
        self.lead = new[k]
        return float(vals[k])


def _regula_falsi(track, u0, u1, f0, f1, xtol, n_iter=60):
    """Root of the tracked log|mu| between u0 and u1 (Illinois); None when tracking fails."""
    side = 0
    u_prev = None
    for _ in range(n_iter):
        if abs(u1 - u0) <= xtol:
            break
        u = u1 - f1 * (u1 - u0) / (f1 - f0)
        span = u1 - u0
        lo, hi = min(u0, u1), max(u0, u1)
        u = min(max(u, lo + 1e-3 * abs(span)), hi - 1e-3 * abs(span))
        if u_prev is not None and abs(u - u_prev) <= 0.01 * xtol:
            break
        u_prev = u
        f = track(u)
        if f is None:
            return None
        if f == 0.0:
            return u, track.lead
        if (f < 0.0) == (f0 < 0.0):
            u0, f0 = u, f
            if side == -1:
                f1 *= 0.5
            side = -1
        else:
            u1, f1 = u, f
            if side == 1:
                f0 *= 0.5
            side = 1
    u = u1 - f1 * (u1 - u0) / (f1 - f0) if f1 != f0 else 0.5 * (u0 + u1)
    track(u)
    return float(u), track.lead


#: Log-depth width down to which a crossing is bracketed by counts before the zero tracking.
BRACKET = 0.02


def _verified(prob, depth, s_to_u):
    """Counts on either side of a crossing: zero on the stable side, non-zero on the other."""
    lo, hi = depth * (1.0 - CERTIFY_GAP), depth * (1.0 + CERTIFY_GAP)
    n_s, _ = prob.count(lo if s_to_u > 0 else hi)
    n_u, _ = prob.count(hi if s_to_u > 0 else lo)
    return n_s == 0 and n_u != 0                         # None (unresolved) counts as unstable


def _crossing(prob, u_s, u_u, xtol):
    """Crossing between a stable log depth u_s and an unstable u_u: (depth, z) or None.

    The bracket is first narrowed by counts (bisection) to ``BRACKET``; then the zeros of h
    near the circle at both ends are tracked (Newton) and the root of the largest log|mu| is
    found by regula falsi; the result is verified by the counts either side of it."""
    s_to_u = 1.0 if u_u > u_s else -1.0
    while abs(u_u - u_s) > BRACKET:
        u = 0.5 * (u_s + u_u)
        n, _ = prob.count(float(np.exp(u)))
        if n == 0:
            u_s = u
        else:
            u_u = u
    zs = []
    for u, outside in ((u_u, True), (u_s, False)):
        depth = float(np.exp(u))
        n, dips = prob.count(depth)
        zs += [z for z in prob.near_zeros(depth, dips, n_max=4) if (abs(z) < 1.0) == outside]
    if zs:
        track = _Tracker(prob, zs)
        f_u = track(u_u)
        if f_u is not None and f_u > 0.0:
            z_u = list(track.zs)
            f_s = track(u_s)
            if f_s is not None and f_s < 0.0:
                track.zs = z_u
                track(u_u)
                res = _regula_falsi(track, u_s, u_u, f_s, f_u, xtol)
                if res is not None and _verified(prob, float(np.exp(res[0])), s_to_u):
                    return float(np.exp(res[0])), res[1]
    return _bisect_counts(prob, u_s, u_u, xtol)


def _scan(prob, depth_lo, depth_max, n_scan, island_margin, xtol, hints=()):
    """All crossings in (0, depth_max] at one resolution: list of (depth, z)."""
    grid = np.geomspace(depth_lo, depth_max, n_scan)
    if len(hints):
        grid = np.unique(np.concatenate([grid, np.clip(hints, depth_lo, depth_max)]))
    pts = []                                 # (u, count, zeros near the circle, lead log|mu|)

    def visit(u):
        depth = float(np.exp(u))
        n, dips = prob.count(depth)
        k = 0
        while n is None and k < 3:           # a zero on the circle: step off it
            u = u + 2.0 * xtol
            depth = float(np.exp(u))
            n, dips = prob.count(depth)
            k += 1
        if n is None:
            # the winding could not be resolved: deep in the unstable range the period product
            # loses the small directions to roundoff. Counted as unstable (the safe side: a
            # stable gap there is reported unstable); crossings below stay certified by counts
            n = UNRESOLVED
        zs = prob.near_zeros(depth, dips)
        lead = max((-np.log(abs(z)) for z in zs), default=-np.inf)
        return (u, n, zs, lead)

    for u in np.log(grid):
        pts.append(visit(u))
    # unstable at depth_lo: walk down
    if pts[0][1] != 0:
        lo = pts[0][0]
        for _ in range(40):
            lo = lo - np.log(10.0)
            v = visit(lo)
            pts.insert(0, v)
            if v[1] == 0:
                break
        else:
            raise InputError("depth", float(np.exp(lo)), "a depth range where the undisturbed "
                             "cut is stable (the structure looks undamped or unstable without cutting)")
    # where the kind of the leading near-circle multiplier changes between neighbours of the
    # same sign (stable, or unstable with at most two multipliers outside), a stable gap or an
    # unstable island may hide: subdivide
    def kind_of(t):
        return _kind(max(t[2], key=lambda z: -np.log(abs(z)))) if t[2] else ""

    for _ in range(4):
        new = []
        for a, b in zip(pts[:-1], pts[1:]):
            if (a[1] != 0) != (b[1] != 0) or b[0] - a[0] <= 20.0 * xtol:
                continue
            if UNRESOLVED in (a[1], b[1]) or min(a[1], b[1]) > 2:
                continue                     # deep in the unstable range: a gap there is safe
            if kind_of(a) != kind_of(b):
                new += list(np.linspace(a[0], b[0], 5)[1:-1])
        if not new:
            break
        pts += [visit(u) for u in new]
        pts.sort(key=lambda t: t[0])
    # islands: an interior local maximum of the leading near-circle modulus just below 1
    extra = []
    for i in range(1, len(pts) - 1):
        a, b, c = pts[i - 1], pts[i], pts[i + 1]
        if a[1] or b[1] or c[1]:
            continue
        if b[3] >= a[3] and b[3] >= c[3] and -island_margin < b[3] < 0.0:
            best = _island_max(prob, a[0], c[0], b, xtol)
            if best is not None:
                extra.append(best)
    for u in extra:
        pts.append(visit(u))
    pts.sort(key=lambda t: t[0])
    for _ in range(6):
        out, new = [], []
        for a, b in zip(pts[:-1], pts[1:]):
            if (a[1] != 0) == (b[1] != 0):
                continue
            s, uu = (a, b) if a[1] == 0 else (b, a)
            res = _crossing(prob, s[0], uu[0], xtol)
            out.append(res)
            # more than one crossing inside (e.g. a flip island ending below a Hopf onset):
            # just past the root the count must be that of the unstable end
            u_r = np.log(res[0])
            if abs(uu[0] - u_r) > 20.0 * xtol:
                u_c = u_r + np.sign(uu[0] - u_r) * max(np.log1p(CERTIFY_GAP), 4.0 * xtol)
                n_c, _ = prob.count(float(np.exp(u_c)))
                if n_c is not None and uu[1] != UNRESOLVED and n_c != uu[1]:
                    new += [u_c] + list(np.linspace(u_c, uu[0], 5)[1:-1])
        if not new:
            break
        pts += [visit(u) for u in new]
        pts.sort(key=lambda t: t[0])
    return sorted(out, key=lambda t: t[0])


def _island_max(prob, u0, u1, mid, xtol):
    """Log depth in (u0, u1) where the tracked near-circle multiplier of ``mid`` is largest,
    if it reaches the unit circle there (an unstable island between stable grid depths)."""
    from scipy.optimize import minimize_scalar

    z_lead = max(mid[2], key=lambda z: -np.log(abs(z)))
    track = _Tracker(prob, [z_lead])

    def neg(u):
        track.zs = [z_lead]
        v = track(u)
        return np.inf if v is None else -v

    res = minimize_scalar(neg, bounds=(u0, u1), method="bounded", options={"xatol": xtol})
    return float(res.x) if np.isfinite(res.fun) and -res.fun > 0.0 else None


def _bisect_counts(prob, u_s, u_u, xtol):
    """Crossing by bisection on the count (tracking lost): (depth, z of the unstable end)."""
    n_u, dips_u = prob.count(float(np.exp(u_u)))
    while abs(u_u - u_s) > xtol:
        u = 0.5 * (u_s + u_u)
        n, dips = prob.count(float(np.exp(u)))
        if n is None or n > 0:
            u_u, dips_u = u, dips
        else:
            u_s = u
    zs = prob.near_zeros(float(np.exp(u_u)), dips_u)
    z = min(zs, key=lambda w: abs(abs(w) - 1.0)) if zs else 1.0 + 0.0j
    return float(np.exp(0.5 * (u_s + u_u))), z


def _polish(prob, coarse, depth_lo, depth_max, xtol, shift=0.0):
    """Crossings of ``prob`` near the (depth, z) pairs of a coarser resolution, or None."""
    out = []
    n = len(coarse)
    lo_all, hi_all = np.log(depth_lo), np.log(depth_max)
    g = [np.log(c[0]) for c in coarse]
    for k, (a, z) in enumerate(coarse):
        lo_u = lo_all if k == 0 else 0.5 * (g[k - 1] + g[k])
        hi_u = hi_all if k == n - 1 else 0.5 * (g[k] + g[k + 1])
        s = 1.0 if k % 2 == 0 else -1.0                   # log|mu| goes from -s to +s
        track = _Tracker(prob, [z])
        u = min(max(g[k] + shift, lo_u + 1e-3), hi_u - 1e-3)
        f = track(u)
        if f is None:
            return None
        w = max(4.0 * xtol, 0.02)
        ua, fa = u, f
        for _ in range(8):
            ub = ua - s * np.sign(fa) * w
            ub = min(max(ub, lo_u), hi_u)
            fb = track(ub)
            if fb is None:
                return None
            if (fb < 0.0) != (fa < 0.0):
                break
            if ub in (lo_u, hi_u):
                return None
            ua, fa = ub, fb
            w *= 2.5
        else:
            return None
        res = _regula_falsi(track, ua, ub, fa, fb, xtol)
        if res is None:
            return None
        if _kind(res[1]) != _kind(z) or abs(np.angle(res[1] / z)) > ANGLE_JUMP:
            return None                 # not the coarse level's multiplier: the caller scans
        out.append((float(np.exp(res[0])), res[1]))
    # the critical depth certified by counts below it: at a finer resolution another
    # multiplier (another lobe) can cross first; then the caller scans
    if not _certify(prob, out, depth_lo):
        return None
    return out


#: Log-depth distance below the first crossing of the third certificate count (the dense
#: engine's continuation checks the same point, ``lobes._continue_roots``).
CERTIFY_BELOW = 0.15


def _certify(prob, crossings, depth_lo):
    """Counts that must hold below the first crossing: zero multipliers outside the unit
    circle just below it, ``CERTIFY_BELOW`` lower in log depth, and half-way down in log
    depth. The middle one catches a lobe ending just below the crossing (case 2 of issue 12,
    3000 rpm, 40 steps, continued from 2990 rpm: a flip lobe 9.33-11.03 mm under the tracked
    Hopf onset at 11.72 mm)."""
    if not crossings:
        return True
    a1 = crossings[0][0]
    for depth in (a1 * (1.0 - CERTIFY_GAP), a1 * float(np.exp(-CERTIFY_BELOW)),
                  float(np.sqrt(max(depth_lo, 1e-12) * a1))):
        if depth < depth_lo:
            continue
        n, _ = prob.count(depth)
        if n is None or n != 0:
            return False
    return True


# =============================================================================== lobes
def det_lobes(models: list, cut, rpm: ArrayLike, steps_at: ArrayLike, depth_max: float,
              depth_cap: float | None = None, n_scan: int = 16, island_margin: float = 0.15,
              xtol: float = 1e-5, rtol_depth: float | None = 0.01, max_steps: int = 4096,
              order: float = 2.0, scan_every: int = 8, growth: float = 8.0) -> Lobes:
    """Stability lobes of a uniform-pitch cut by the determinant method.

    Parameters
    ----------
    models : list of ModalModel
        Tool-point modes at each speed.
    cut : stability.Cut
        Uniform pitch (:func:`covers`).
    rpm : array_like
        Spindle speeds (rev/min).
    steps_at : array_like of int
        First resolution at each speed (steps per tooth period).
    depth_max : float
        Largest depth scanned first (m).
    depth_cap : float, optional
        With an automatic range: grow ``depth_max`` by ``growth`` up to this depth (m) at a
        speed without crossings.
    n_scan : int
        Grid depths of a full scan.
    island_margin : float
        Local maxima of log |mu| within this distance below 0 are refined (islands).
    xtol : float
        Root tolerance in log depth at each resolution.
    rtol_depth : float or None
        Tolerance of the critical depth against the converged value (None: one resolution).
    max_steps : int
        Work limit of the refinement (steps per tooth period).
    order : float
        Nominal order of the sd critical depth in the step (Richardson).
    scan_every : int
        Full depth scan at every ``scan_every``-th speed; the others start from their
        neighbour's crossings (certified by counts, else scanned).
    growth : float
        Growth factor of the automatic depth range.

    Returns
    -------
    Lobes
        ``method='sd'`` (the same discrete map), with ``depth_error``, ``searched_depth_max``
        and ``steps``.
    """
    import warnings

    rpm = np.asarray(rpm, float)
    n_speed = rpm.size
    steps_at = np.asarray(steps_at, dtype=int).copy()
    depth_lo = depth_max / 200.0
    crossings = [None] * n_speed          # lists of (depth, z) at the finest level
    kinds, freqs = [None] * n_speed, [None] * n_speed
    searched = np.full(n_speed, depth_max)
    error = np.zeros(n_speed)
    failed = []
    prev_first = None                     # (depth, chatter freq) of the previous speed's first crossing
    for i in range(n_speed):
        m = int(steps_at[i])
        prob = _DetSpeed(models[i], cut, float(rpm[i]), m)
        found = None
        if i % max(scan_every, 1) != 0 and prev_first is not None and i != n_speed - 1:
            found = _continue(prob, prev_first, depth_lo, depth_max, xtol)
        if found is None:
            hints = [] if prev_first is None else [prev_first[0] * f for f in (0.98, 1.02)]
            found = _scan(prob, depth_lo, depth_max, n_scan, island_margin, xtol, hints)
            top = depth_max
            while depth_cap is not None and not found and top < depth_cap:
                low, top = top, min(top * growth, depth_cap)
                found = _scan(prob, low, top, max(n_scan // 2, 4), island_margin, xtol)
            searched[i] = top
        ok, err, found, raw, prob = _ladder(prob, found, models[i], cut, float(rpm[i]),
                                            depth_lo, searched[i], n_scan, island_margin, xtol,
                                            rtol_depth, max_steps, order)
        steps_at[i] = prob.steps
        error[i] = err
        if not ok:
            failed.append(float(rpm[i]))
        crossings[i] = found
        kinds[i] = tuple(_kind(z) for _, z in raw)
        freqs[i] = np.array([prob.chatter_frequency(a, z) for a, z in raw])
        prev_first = (raw[0][0], freqs[i][0], raw[0][1]) if len(raw) == 1 else None
    if failed and rtol_depth is not None:
        shown = ", ".join(f"{r:.6g}" for r in failed[:12]) + (" ..." if len(failed) > 12 else "")
        warnings.warn(
            f"lobes (sd, determinant method): the critical depth did not reach rtol_depth = "
            f"{rtol_depth:g} within max_steps = {max_steps} steps per tooth period at "
            f"{len(failed)} of {n_speed} speeds (rpm: {shown}); the reported depth there is the "
            f"conservative value of the finest pair and depth_error its estimated error",
            ChatterkitWarning, stacklevel=4)
    depth = np.array([c[0][0] if c else np.inf for c in crossings])
    kind = np.array([k[0] if k else "" for k in kinds])
    fq = np.array([f[0] if f.size else np.nan for f in freqs])
    cr = tuple(np.array([a for a, _ in c]) for c in crossings)
    return Lobes(rpm, depth, fq, kind, cr, tuple(kinds), tuple(freqs), float(searched.max()),
                 "sd", depth_error=error, searched_depth_max=searched, steps=steps_at)


def _continue(prob, prev, depth_lo, depth_max, xtol):
    """The first crossing from the neighbouring speed's (depth, chatter frequency, z): the
    critical multiplier predicted at ``exp(-i 2 pi f T)`` with the neighbour's modulus, Newton
    on h, a bracket in depth, and the count certificate below it. Only speeds whose neighbour
    had a single crossing continue; None: the caller scans."""
    a_prev, f_prev, z_prev = prev
    if not np.isfinite(f_prev):
        return None
    period = prob.dde.period
    zs = [abs(z_prev) * np.exp(-1j * 2.0 * np.pi * f_prev * period)]
    if z_prev.imag == 0.0:
        zs = [complex(z_prev)]
    track = _Tracker(prob, zs)
    u = np.log(a_prev)
    f = track(u)
    if f is None:
        return None
    w = max(4.0 * xtol, 0.02)
    ua, fa = u, f
    for _ in range(8):
        ub = ua - np.sign(fa) * w
        fb = track(ub)
        if fb is None:
            return None
        if (fb < 0.0) != (fa < 0.0):
            break
        ua, fa = ub, fb
        w *= 2.5
    else:
        return None
    if min(ua, ub) < np.log(depth_lo) or max(ua, ub) > np.log(depth_max):
        return None
    res = _regula_falsi(track, ua, ub, fa, fb, xtol)
    if res is None:
        return None
    found = [(float(np.exp(res[0])), res[1])]
    # the certificate: no multiplier outside just below the crossing and half-way down (the
    # tracked one is outside above it by construction)
    if not _certify(prob, found, depth_lo):
        return None
    return found


def _ladder(prob, coarse, modal, cut, rpm, depth_lo, top, n_scan, island_margin, xtol,
            rtol_depth, max_steps, order):
    """Refine one speed until its critical depth meets ``rtol_depth`` (as the dense engine's
    ladder). Returns (met, error, crossings, finest problem)."""
    if rtol_depth is None:
        return True, 0.0, coarse, coarse, prob
    m = prob.steps
    history = [coarse]
    shift = 0.0
    last = prob
    while True:
        m2 = 2 * m
        if m2 > max_steps:
            break
        fine_prob = _DetSpeed(modal, cut, rpm, m2)
        if not coarse:
            n, _ = fine_prob.count(top)
            if n == 0:
                n2, _ = fine_prob.count(float(np.sqrt(depth_lo * top)))
                if n2 == 0:
                    return True, 0.0, coarse, coarse, fine_prob
            fine = _scan(fine_prob, depth_lo, top, n_scan, island_margin, xtol)
        else:
            fine = _polish(fine_prob, coarse, depth_lo, top, xtol, shift)
            if fine is None:
                hints = [c[0] * f for c in coarse for f in (0.98, 1.02)]
                fine = _scan(fine_prob, depth_lo, top, n_scan, island_margin, xtol, hints)
        last = fine_prob
        if fine and coarse:
            shift = float(np.log(fine[0][0] / coarse[0][0]))
        if len(fine) != len(coarse):
            coarse, m, history = fine, m2, [fine]
            continue
        if not fine:
            return True, 0.0, fine, fine, fine_prob
        f_arr = np.array([a for a, _ in fine])
        c_arr = np.array([a for a, _ in coarse])
        p = order
        if len(history) >= 2 and len(history[-2]) == len(fine):
            d1 = c_arr[0] - history[-2][0][0]
            d2 = f_arr[0] - c_arr[0]
            if d1 != 0.0 and d2 != 0.0 and np.sign(d1) == np.sign(d2):
                p = float(np.clip(np.log2(abs(d1 / d2)), 1.0, order))
        corr = (f_arr - c_arr) / (2.0 ** p - 1.0)
        extrap, err = f_arr + corr, np.abs(corr)
        even = np.arange(f_arr.size) % 2 == 0
        cons = np.where(even, np.minimum(f_arr, extrap), np.maximum(f_arr, extrap))
        result = [(float(a), z) for a, (_, z) in zip(cons, fine)]
        history.append(fine)
        if err[0] <= rtol_depth * cons[0]:
            return True, float(err[0]), result, fine, fine_prob
        coarse, m = fine, m2
        coarse_result = result
    if len(history) >= 2:
        return False, float(err[0]), coarse_result, coarse, last
    if not coarse:
        return False, 0.0, coarse, coarse, last
    return False, float(coarse[0][0]), coarse, coarse, last


def merge_lobes(rpm: np.ndarray, first: np.ndarray, a: Lobes, b: Lobes) -> Lobes:
    """Lobes over ``rpm`` from ``a`` (the speeds where ``first``) and ``b`` (the others).

    Parameters
    ----------
    rpm : ndarray
        All speeds (rev/min).
    first : ndarray of bool
        The speeds of ``a``.
    a, b : Lobes

    Returns
    -------
    Lobes
    """
    n = rpm.size
    ia, ib = np.nonzero(first)[0], np.nonzero(~first)[0]
    order = np.empty(n, dtype=int)
    order[ia] = np.arange(ia.size)
    order[ib] = ia.size + np.arange(ib.size)

    def cat(x, y):
        return np.concatenate([np.asarray(x), np.asarray(y)])[order]

    both = list(a.crossings) + list(b.crossings)
    kinds = list(a.crossing_kinds) + list(b.crossing_kinds)
    fq = list(a.crossing_freq_hz) + list(b.crossing_freq_hz)
    return Lobes(np.asarray(rpm, float), cat(a.axial_depth, b.axial_depth),
                 cat(a.chatter_freq_hz, b.chatter_freq_hz), cat(a.kind, b.kind),
                 tuple(both[k] for k in order), tuple(kinds[k] for k in order),
                 tuple(fq[k] for k in order), float(max(a.depth_max, b.depth_max)), "sd",
                 depth_error=cat(a.depth_error, b.depth_error),
                 searched_depth_max=cat(a.searched_depth_max, b.searched_depth_max),
                 steps=cat(a.steps, b.steps))
