"""Hot loops of the bearing domain (numba), each with a pure-numpy twin used by the tests.

Ball equilibrium of the Jones angular-contact bearing (Cao & Altintas 2004 eqs. 24-42, Harris,
Rolling Bearing Analysis, 4th ed., ch. 25). All balls of one bearing are solved in one call by
a safeguarded Newton method, warm-started from a previous state, and the ring loads and the
tangent stiffness follow by implicit differentiation through the ball equilibrium.

Per ball k at azimuth psi_k, the unknowns are the ball-centre position (U, V) (axial, radial)
measured from the outer-groove curvature centre. The inner-groove curvature centre is at
(U_i, V_i) with (seed eqs. 31-33)

    U_i = A0 sin(alpha0) + dx + r_ic (thy sin psi - thz cos psi)
    V_i = A0 cos(alpha0) + dy cos psi + dz sin psi.

The contact deflections follow exactly from the compatibility equations (seed eq. 34):
L_o = |(U, V)|, delta_o = L_o - (f_o - 1/2) D, L_i = |(U_i - U, V_i - V)|,
delta_i = L_i - (f_i - 1/2) D, so only the two ball-equilibrium equations (seed eq. 35) are
solved (the seed's four-unknown form with two compatibility equations eliminated exactly).
Forces on the ball (axial r1, radial r2), with friction forces lambda M_g / D that resist the
gyroscopic moment:

    r1 = -Q_o sin a_o + Q_i sin a_i - lam_o (M_g/D) cos a_o + lam_i (M_g/D) cos a_i
    r2 = -Q_o cos a_o + Q_i cos a_i + lam_o (M_g/D) sin a_o - lam_i (M_g/D) sin a_i + F_c

(lam_o = lam_i = 1: the seed's equal split; raceway control: lam = 2 on the controlling
raceway, 0 on the other, after Harris). Derivatives are carried by forward-mode dual numbers
(5-tuples: value and the derivatives with respect to p = (U, V, U_i - U, V_i - V)); the numpy
twin uses the complex-step derivative instead, an independent differentiation.

Separation (one-sided raceways). An angular-contact ring has a high shoulder on the loaded side
of the groove and a low shoulder (or counterbore) on the other. The raceway of each ring runs
from the low-side edge at contact angle ``-alpha_low`` (``GEO_LOWI``, ``GEO_LOWO``; 0 puts it at
the groove bottom) up to the high land edge; a ball pulled past the low-side edge leaves the
raceway. The contact force is ``Q = w(alpha) K delta^1.5`` with the C1 ramp

    w = 1                          for alpha >= -alpha_low
    w = 3 t^2 - 2 t^3,  t = (alpha + alpha_low + W) / W   in between
    w = 0                          for alpha <= -alpha_low - W

of width ``W = GEO_SEP`` (rad): exactly the Jones force wherever the contact angle is on the
raceway, no force from the far side of the groove, and a tangent that stays continuous so the
Newton iterations converge. ``GEO_SEP = 0`` keeps the full-circle groove (0-degree bearings).

The geometry/options vector ``geo`` is built by :mod:`spindle_dyn.bearings.angular_contact` (see ``GEO_*``).
"""

from __future__ import annotations

import math

import numba
import numpy as np

# indices into the geometry / option vector
GEO_D, GEO_DM, GEO_FI, GEO_FO, GEO_RIC, GEO_LI0, GEO_LO0, GEO_AS, GEO_AC = range(9)
GEO_EI, GEO_EO, GEO_MASS, GEO_J, GEO_OMEGA, GEO_CENTRIFUGAL, GEO_GYRO = range(9, 16)
GEO_SPLIT, GEO_CONTROL, GEO_HERTZ, GEO_RYI, GEO_RYO, GEO_TOL, GEO_MAXIT, GEO_ATOL = range(16, 24)
# separation: regularisation width (rad) of the contact-force ramp below the low-side raceway
# edge (0: full-circle groove, no separation model), and the low-side edge angles (rad, >= 0)
GEO_SEP, GEO_LOWI, GEO_LOWO = range(24, 27)
GEO_SIZE = 27

# columns of the per-ball output table
B_QI, B_QO, B_AI, B_AO, B_DI, B_DO, B_FC, B_MG, B_WM, B_WB, B_BETA, B_ITER = range(12)
B_SIZE = 12

# error_model="numpy": a division by zero in a wild iterate gives inf/nan, which the ball
# Newton rejects (non-finite determinant or residual: a ConvergenceError naming the ball),
# instead of a ZeroDivisionError out of the kernel.
# The helpers are compiled without the CPython and C-callback wrappers numba otherwise builds
# for every jitted function (they are only called from jitted code; the wrappers were about a
# quarter of the cold compile of this module, measured with an empty NUMBA_CACHE_DIR): they
# cannot be called from Python (a segmentation fault). Only ``bearing_state_kernel`` is an entry.
_njit = numba.njit(cache=True, error_model="numpy", no_cpython_wrapper=True, no_cfunc_wrapper=True)
_njit_entry = numba.njit(cache=True, error_model="numpy", no_cfunc_wrapper=True)


# --------------------------------------------------------------------------- dual numbers
@_njit
def _dc(v):
    return (v, 0.0, 0.0, 0.0, 0.0)


@_njit
def _dadd(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3], a[4] + b[4])


@_njit
def _dsub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3], a[4] - b[4])


@_njit
def _dmul(a, b):
    return (a[0] * b[0], a[1] * b[0] + a[0] * b[1], a[2] * b[0] + a[0] * b[2],
            a[3] * b[0] + a[0] * b[3], a[4] * b[0] + a[0] * b[4])


@_njit
def _ddiv(a, b):
    q = a[0] / b[0]
    ib = 1.0 / b[0]
    return (q, (a[1] - q * b[1]) * ib, (a[2] - q * b[2]) * ib, (a[3] - q * b[3]) * ib,
            (a[4] - q * b[4]) * ib)


@_njit
def _dscl(a, s):
    return (a[0] * s, a[1] * s, a[2] * s, a[3] * s, a[4] * s)


@_njit
def _dshift(a, s):
    return (a[0] + s, a[1], a[2], a[3], a[4])


@_njit
def _dfun(a, f, fp):
    """Apply a scalar function with value f and derivative fp at a[0]."""
    return (f, fp * a[1], fp * a[2], fp * a[3], fp * a[4])


@_njit
def _dsqrt(a):
    s = math.sqrt(a[0])
    return _dfun(a, s, 0.5 / s)


@_njit
def _dpow(a, p):
    v = a[0] ** p
    return _dfun(a, v, p * v / a[0])


@_njit
def _dpow15(a):
    """a^1.5 as a sqrt(a)."""
    r = math.sqrt(a[0])
    return _dfun(a, a[0] * r, 1.5 * r)


@_njit
def _dlog(a):
    return _dfun(a, math.log(a[0]), 1.0 / a[0])


@_njit
def _dangle(s, c):
    """Dual angle atan2(s, c) of a unit vector (s, c): d alpha = c ds - s dc."""
    return (math.atan2(s[0], c[0]), c[0] * s[1] - s[0] * c[1], c[0] * s[2] - s[0] * c[2],
            c[0] * s[3] - s[0] * c[3], c[0] * s[4] - s[0] * c[4])


@_njit
def _ramp(s, c, low, width):
    """Dual raceway weight w(alpha) of the separation model (see the module docstring)."""
    al = _dangle(s, c)
    t = (al[0] + low + width) / width
    if t >= 1.0:
        return _dc(1.0)
    if t <= 0.0:
        return _dc(0.0)
    return _dfun(al, t * t * (3.0 - 2.0 * t), 6.0 * t * (1.0 - t) / width)


# --------------------------------------------------------------------------- Hertz constant
@_njit
def _contact_k(c, inner, geo, coef):
    """Dual K(cos alpha) of one raceway (Brewe-Hamrock formula or Chebyshev fit).

    ``inner`` is a float flag (1.0 inner, 0.0 outer raceway): a bool constant would be typed as
    a literal and compile this function (and :func:`_ellipse_a_e`) once per value.
    """
    if geo[GEO_HERTZ] > 0.5:
        x = _dshift(_dscl(c, 2.0), -1.0)
        n = coef.shape[0]
        b1 = _dc(0.0)
        b2 = _dc(0.0)
        x2 = _dscl(x, 2.0)
        for j in range(n - 1, 0, -1):
            b0 = _dshift(_dsub(_dmul(x2, b1), b2), coef[j])
            b2 = b1
            b1 = b0
        return _dshift(_dsub(_dmul(x, b1), b2), coef[0])
    D = geo[GEO_D]
    gp = D / geo[GEO_DM]
    if inner:
        Rx = _dscl(_dshift(_dscl(c, -gp), 1.0), 0.5 * D)
        Ry = geo[GEO_RYI]
        Ee = geo[GEO_EI]
    else:
        Rx = _dscl(_dshift(_dscl(c, gp), 1.0), 0.5 * D)
        Ry = geo[GEO_RYO]
        Ee = geo[GEO_EO]
    ratio = _ddiv(_dc(Ry), Rx)
    lr = _dlog(ratio)
    e = math.exp(0.6360 * lr[0])
    k = _dscl(_dfun(lr, e, 0.6360 * e), 1.0339)
    Eint = _dshift(_ddiv(_dc(0.5968), ratio), 1.0003)
    Fint = _dshift(_dscl(lr, 0.6023), 1.5277)
    R = _ddiv(_dscl(Rx, Ry), _dshift(Rx, Ry))
    inside = _ddiv(_dscl(_dmul(Eint, R), 2.0), _dscl(_dmul(Fint, _dmul(Fint, Fint)), 9.0))
    return _dscl(_dmul(k, _dsqrt(inside)), math.pi * Ee)


@_njit
def _ellipse_a_e(Q, c, inner, geo):
    """Semi-major axis a and E(k) (Brewe-Hamrock) for the raceway-control criterion."""
    D = geo[GEO_D]
    gp = D / geo[GEO_DM]
    if inner:
        Rx = 0.5 * D * (1.0 - gp * c)
        Ry = geo[GEO_RYI]
        Ee = geo[GEO_EI]
    else:
        Rx = 0.5 * D * (1.0 + gp * c)
        Ry = geo[GEO_RYO]
        Ee = geo[GEO_EO]
    ratio = Ry / Rx
    k = 1.0339 * math.exp(0.6360 * math.log(ratio))
    Eint = 1.0003 + 0.5968 / ratio
    R = Rx * Ry / (Rx + Ry)
    x = 6.0 * k * k * Eint * Q * R / (math.pi * Ee)
    a = math.exp(math.log(x) / 3.0) if x > 0.0 else 0.0
    return a, Eint


# --------------------------------------------------------------------------- one ball
@_njit
def _ball_eval(U, V, Ui, Vi, geo, cfi, cfo, ctrl):
    """Residual and outputs of one ball, as duals in p = (U, V, Ui - U, Vi - V).

    Returns (r1, r2, a, b, cpl, Fc, g, extras) where a, b are the axial and radial force the
    inner contact puts on the ball (spring-sign ring load), cpl the friction couple on the
    inner ring (f_i lam_i M_g), Fc the centrifugal force, g = x_b Fc - M_g (outer-ring moment
    term) and extras = (Qi, Qo, sin ai, cos ai, sin ao, cos ao, Fc, Mg, wm, wB, tan beta,
    delta_i, delta_o).
    """
    D = geo[GEO_D]
    gp = D / geo[GEO_DM]
    pU = (U, 1.0, 0.0, 0.0, 0.0)
    pV = (V, 0.0, 1.0, 0.0, 0.0)
    pdU = (Ui - U, 0.0, 0.0, 1.0, 0.0)
    pdV = (Vi - V, 0.0, 0.0, 0.0, 1.0)
    Lo = _dsqrt(_dadd(_dmul(pU, pU), _dmul(pV, pV)))
    so = _ddiv(pU, Lo)
    co = _ddiv(pV, Lo)
    dlo = _dshift(Lo, -geo[GEO_LO0])
    Li = _dsqrt(_dadd(_dmul(pdU, pdU), _dmul(pdV, pdV)))
    si = _ddiv(pdU, Li)
    ci = _ddiv(pdV, Li)
    dli = _dshift(Li, -geo[GEO_LI0])
    if dlo[0] > 0.0:
        Qo = _dmul(_contact_k(co, 0.0, geo, cfo), _dpow15(dlo))
    else:
        Qo = _dc(0.0)
    if dli[0] > 0.0:
        Qi = _dmul(_contact_k(ci, 1.0, geo, cfi), _dpow15(dli))
    else:
        Qi = _dc(0.0)
    width = geo[GEO_SEP]
    if width > 0.0:
        # w = 1 at alpha >= 0 (the low-side edges are at -alpha_low <= 0): the ramp is
        # evaluated only for a contact below the groove bottom
        if Qo[0] > 0.0 and so[0] < 0.0:
            Qo = _dmul(Qo, _ramp(so, co, geo[GEO_LOWO], width))
        if Qi[0] > 0.0 and si[0] < 0.0:
            Qi = _dmul(Qi, _ramp(si, ci, geo[GEO_LOWI], width))
    omega = geo[GEO_OMEGA]
    Fc = _dc(0.0)
    Mg = _dc(0.0)
    wm = _dc(0.0)
    wB = _dc(0.0)
    tbeta = 0.0
    if omega > 0.0:
        if ctrl == 0:
            tb = _ddiv(so, _dshift(co, gp))
        else:
            tb = _ddiv(si, _dshift(ci, -gp))
        cot = _dadd(co, _dmul(tb, so))
        cit = _dadd(ci, _dmul(tb, si))
        deno = _dshift(_dscl(co, gp), 1.0)
        deni = _dshift(_dscl(ci, -gp), 1.0)
        num = _dmul(deni, cot)
        wm = _ddiv(num, _dadd(_dmul(deno, cit), num))
        cb = _ddiv(_dc(1.0), _dsqrt(_dshift(_dmul(tb, tb), 1.0)))
        sb = _dmul(tb, cb)
        wB = _ddiv(_dc(1.0), _dscl(_dmul(cb, _dadd(_ddiv(cot, deno), _ddiv(cit, deni))), gp))
        tbeta = tb[0]
        if geo[GEO_CENTRIFUGAL] > 0.5:
            Fc = _dscl(_dmul(wm, wm), 0.5 * geo[GEO_MASS] * geo[GEO_DM] * omega * omega)
        if geo[GEO_GYRO] > 0.5 and Qo[0] > 0.0 and Qi[0] > 0.0:
            Mg = _dscl(_dmul(_dmul(wB, wm), sb), geo[GEO_J] * omega * omega)
    if geo[GEO_SPLIT] > 0.5:
        if ctrl == 0:
            lo, li = 2.0, 0.0
        else:
            lo, li = 0.0, 2.0
    else:
        lo, li = 1.0, 1.0
    Mo = _dscl(Mg, 1.0 / D)
    r1 = _dadd(_dsub(_dmul(Qi, si), _dmul(Qo, so)),
               _dsub(_dscl(_dmul(Mo, ci), li), _dscl(_dmul(Mo, co), lo)))
    r2 = _dadd(_dadd(_dsub(_dmul(Qi, ci), _dmul(Qo, co)),
                     _dsub(_dscl(_dmul(Mo, so), lo), _dscl(_dmul(Mo, si), li))), Fc)
    a = _dadd(_dmul(Qi, si), _dscl(_dmul(Mo, ci), li))
    b = _dsub(_dmul(Qi, ci), _dscl(_dmul(Mo, si), li))
    cpl = _dscl(Mg, geo[GEO_FI] * li)
    g = _dsub(_dscl(_dmul(pdU, Fc), -1.0), Mg)
    extras = (Qi[0], Qo[0], si[0], ci[0], so[0], co[0], Fc[0], Mg[0], wm[0], wB[0], tbeta,
              dli[0], dlo[0])
    return r1, r2, a, b, cpl, Fc, g, extras


@_njit
def _initial_guess(Ui, Vi, geo, cfi, cfo):
    """Zero-speed ball position: on the line of the groove centres, Q_i = Q_o (exact at rest)."""
    L = math.sqrt(Ui * Ui + Vi * Vi)
    eu = Ui / L
    ev = Vi / L
    dn = L - geo[GEO_LI0] - geo[GEO_LO0]
    if dn > 0.0:
        c = _dc(ev)
        Ki = _contact_k(c, 1.0, geo, cfi)[0]
        Ko = _contact_k(c, 0.0, geo, cfo)[0]
        do = dn / (1.0 + (Ko / Ki) ** (2.0 / 3.0))
    else:
        do = 0.5 * dn
    r = geo[GEO_LO0] + do
    return r * eu, r * ev


@_njit
def _solve_ball(Ui, Vi, U, V, ctrl, geo, cfi, cfo):
    """Safeguarded Newton for one ball.

    Returns (status, U, V, iterations, residual, evaluation at (U, V)) where the evaluation is
    the tuple returned by ``_ball_eval``.
    """
    tol = geo[GEO_TOL]
    atol = geo[GEO_ATOL]
    maxit = int(geo[GEO_MAXIT])
    D = geo[GEO_D]
    r1, r2, a, b, cpl, Fc, g, ex = _ball_eval(U, V, Ui, Vi, geo, cfi, cfo, ctrl)
    res = max(abs(r1[0]), abs(r2[0]))
    for it in range(maxit):
        scale = ex[0] + ex[1] + ex[6]
        if res <= tol * scale + atol:
            return 0, U, V, it, res, (r1, r2, a, b, cpl, Fc, g, ex)
        j00 = r1[1] - r1[3]
        j01 = r1[2] - r1[4]
        j10 = r2[1] - r2[3]
        j11 = r2[2] - r2[4]
        det = j00 * j11 - j01 * j10
        # a ball without contact force (also one pulled off the raceway by the separation
        # model, where the centrifugal force alone leaves a tiny Jacobian) is free
        if det == 0.0 or not math.isfinite(det) or (ex[0] == 0.0 and ex[1] == 0.0):
            if ex[0] == 0.0 and ex[1] == 0.0:
                if ex[6] == 0.0:
                    return 0, U, V, it, res, (r1, r2, a, b, cpl, Fc, g, ex)  # free ball
                # spinning ball touching nothing: put it against the outer raceway
                Ko = _contact_k(_dc(1.0), 0.0, geo, cfo)[0]
                U = 0.0
                V = geo[GEO_LO0] + (ex[6] / Ko) ** (2.0 / 3.0)
                r1, r2, a, b, cpl, Fc, g, ex = _ball_eval(U, V, Ui, Vi, geo, cfi, cfo, ctrl)
                res = max(abs(r1[0]), abs(r2[0]))
                continue
            return 1, U, V, it, res, (r1, r2, a, b, cpl, Fc, g, ex)
        sU = -(j11 * r1[0] - j01 * r2[0]) / det
        sV = -(-j10 * r1[0] + j00 * r2[0]) / det
        # limit the step to a few contact deflections of the current loads (Hertz scale,
        # floor 1e-4 D) and to a tenth of the ball diameter
        Kref = _contact_k(_dc(0.5 * (ex[3] + ex[5])), 0.0, geo, cfo)[0]
        lim = min(0.1 * D, 4.0 * ((ex[0] + ex[1] + ex[6]) / Kref) ** (2.0 / 3.0) + 1e-4 * D)
        snorm = math.sqrt(sU * sU + sV * sV)
        if snorm > lim:
            sU *= lim / snorm
            sV *= lim / snorm
            snorm = lim
        # backtracking line search on the squared residual (Newton direction)
        f0 = r1[0] * r1[0] + r2[0] * r2[0]
        t = 1.0
        accepted = False
        for _ls in range(14):
            Un = U + t * sU
            Vn = V + t * sV
            n1, n2, na, nb, nc, nF, ng, nex = _ball_eval(Un, Vn, Ui, Vi, geo, cfi, cfo, ctrl)
            if n1[0] * n1[0] + n2[0] * n2[0] <= (1.0 - 1e-4 * t) * f0:
                accepted = True
                break
            t *= 0.5
        if not accepted:
            # Levenberg-Marquardt steps, from Gauss-Newton towards steepest descent
            a00 = j00 * j00 + j10 * j10
            a01 = j00 * j01 + j10 * j11
            a11 = j01 * j01 + j11 * j11
            g0 = j00 * r1[0] + j10 * r2[0]
            g1 = j01 * r1[0] + j11 * r2[0]
            mu = 1e-8 * (a00 + a11)
            for _lm in range(40):
                m00 = a00 + mu
                m11 = a11 + mu
                dt = m00 * m11 - a01 * a01
                if dt == 0.0 or not math.isfinite(dt):
                    break
                sU = -(m11 * g0 - a01 * g1) / dt
                sV = -(-a01 * g0 + m00 * g1) / dt
                snorm = math.sqrt(sU * sU + sV * sV)
                if snorm > lim:
                    sU *= lim / snorm
                    sV *= lim / snorm
                Un = U + sU
                Vn = V + sV
                n1, n2, na, nb, nc, nF, ng, nex = _ball_eval(Un, Vn, Ui, Vi, geo, cfi, cfo, ctrl)
                if n1[0] * n1[0] + n2[0] * n2[0] < f0:
                    accepted = True
                    break
                mu *= 10.0
        if not accepted:
            scale = ex[0] + ex[1] + ex[6]
            if res <= 1e-8 * scale + atol:
                return 0, U, V, it, res, (r1, r2, a, b, cpl, Fc, g, ex)
            return 1, U, V, it + 1, res, (r1, r2, a, b, cpl, Fc, g, ex)
        U = Un
        V = Vn
        r1, r2, a, b, cpl, Fc, g, ex = n1, n2, na, nb, nc, nF, ng, nex
        res = max(abs(r1[0]), abs(r2[0]))
    scale = ex[0] + ex[1] + ex[6]
    if res <= tol * scale + atol:
        return 0, U, V, maxit, res, (r1, r2, a, b, cpl, Fc, g, ex)
    return 1, U, V, maxit, res, (r1, r2, a, b, cpl, Fc, g, ex)


@_njit
def _speed_continuation(Ui, Vi, ctrl, geo, cfi, cfo):
    """Solve one ball by ramping the speed (F_c ~ omega^2) from the zero-speed position."""
    g = geo.copy()
    omega = geo[GEO_OMEGA]
    total = 0
    status, U, V, it, res, ev = 1, 0.0, 0.0, 0, 0.0, _ball_eval(0.0, 1e-3 * geo[GEO_D], Ui, Vi, geo, cfi, cfo, ctrl)
    for n in (4, 16, 64):
        U, V = _initial_guess(Ui, Vi, geo, cfi, cfo)
        ok = True
        for j in range(1, n + 1):
            g[GEO_OMEGA] = omega * math.sqrt(j / n)
            status, U, V, it, res, ev = _solve_ball(Ui, Vi, U, V, ctrl, g, cfi, cfo)
            total += it
            if status != 0:
                ok = False
                break
        if ok:
            return 0, U, V, total, res, ev
    return 1, U, V, total, res, ev


@_njit
def _fill_row(balls, k, ex, iterations):
    """Per-ball table row from the extras of ``_ball_eval``."""
    balls[k, B_QI] = ex[0]
    balls[k, B_QO] = ex[1]
    balls[k, B_AI] = math.atan2(ex[2], ex[3])
    balls[k, B_AO] = math.atan2(ex[4], ex[5])
    balls[k, B_DI] = ex[11]
    balls[k, B_DO] = ex[12]
    balls[k, B_FC] = ex[6]
    balls[k, B_MG] = ex[7]
    balls[k, B_WM] = ex[8]
    balls[k, B_WB] = ex[9]
    balls[k, B_BETA] = math.atan(ex[10])
    balls[k, B_ITER] = iterations


@_njit
def _control_of(ex, geo):
    """Seed Table 2: outer-raceway control (0) if Q_o a_o E_o cos(a_i - a_o) > Q_i a_i E_i."""
    Qi, Qo, si, ci, so, co = ex[0], ex[1], ex[2], ex[3], ex[4], ex[5]
    a_i, e_i = _ellipse_a_e(Qi, ci, 1.0, geo)
    a_o, e_o = _ellipse_a_e(Qo, co, 0.0, geo)
    if Qo * a_o * e_o * (ci * co + si * so) > Qi * a_i * e_i:
        return 0
    return 1


@_njit_entry
def bearing_state_kernel(delta, cospsi, sinpsi, geo, cfi, cfo, X, ctrl, warm, S):
    """Solve all balls for a relative ring displacement; loads and tangent stiffness.

    Parameters
    ----------
    delta : (5,) float64
        Inner-minus-outer ring displacement (dx, dy, dz, thy, thz) (m, rad).
    cospsi, sinpsi : (Z,) float64
        Cosine and sine of the ball azimuths.
    geo : (GEO_SIZE,) float64
        Geometry and options (see module constants).
    cfi, cfo : float64 arrays
        Chebyshev coefficients of K(cos alpha) for the inner / outer raceway (exact Hertz).
    X : (Z, 2) float64
        In: warm-start ball positions (U, V) when ``warm``; out: solved positions.
    ctrl : (Z,) int64
        In: warm-start raceway control (0 outer, 1 inner); out: control used.
    warm : bool
        Start from ``X`` and ``ctrl``.
    S : (Z, 6) float64
        Sensitivities for the warm-start predictor: in (when ``warm``) and out, per ball
        ``(Ui, Vi, dU/dUi, dU/dVi, dV/dUi, dV/dVi)`` at the solved state. The warm start is
        the first-order prediction ``X + dX/dY (Y_new - Y_old)``.

    Returns
    -------
    status, fail_ball, iterations, residual, balls (Z, B_SIZE), F (5,), K (5, 5), Fo (5,), Ko (5, 5)
        ``F`` is the load on the inner ring (spring sign), ``Fo`` the internal force of the outer
        ring (the balls' action on it, reversed), ``K = dF/d delta``, ``Ko = dFo/d delta``.
    """
    Z = cospsi.shape[0]
    ric = geo[GEO_RIC]
    balls = np.zeros((Z, B_SIZE))
    F = np.zeros(5)
    K = np.zeros((5, 5))
    Fo = np.zeros(5)
    Ko = np.zeros((5, 5))
    mode = int(geo[GEO_CONTROL])
    ju = np.zeros(5)
    jv = np.zeros(5)
    # pure axial displacement: every ball is in the same state, solve ball 0 only
    axisym = delta[1] == 0.0 and delta[2] == 0.0 and delta[3] == 0.0 and delta[4] == 0.0
    s_r1 = _dc(0.0)
    s_r2 = _dc(0.0)
    s_a = _dc(0.0)
    s_b = _dc(0.0)
    s_cpl = _dc(0.0)
    s_Fc = _dc(0.0)
    s_g = _dc(0.0)
    s_ex = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    s_U = 0.0
    s_V = 0.0
    s_c = 0
    s_it = 0
    for k in range(Z):
        cp = cospsi[k]
        sp = sinpsi[k]
        if axisym and k > 0:
            X[k, 0] = s_U
            X[k, 1] = s_V
            ctrl[k] = s_c
            r1, r2, a, b, cpl, Fc, g, ex = s_r1, s_r2, s_a, s_b, s_cpl, s_Fc, s_g, s_ex
            _fill_row(balls, k, ex, float(s_it))
        else:
            Ui = geo[GEO_AS] + delta[0] + ric * (delta[3] * sp - delta[4] * cp)
            Vi = geo[GEO_AC] + delta[1] * cp + delta[2] * sp
            if warm:
                dUi = Ui - S[k, 0]
                dVi = Vi - S[k, 1]
                U = X[k, 0] + S[k, 2] * dUi + S[k, 3] * dVi
                V = X[k, 1] + S[k, 4] * dUi + S[k, 5] * dVi
                c = ctrl[k]
            else:
                U, V = _initial_guess(Ui, Vi, geo, cfi, cfo)
                c = 0
            if mode == 1:
                c = 0
            elif mode == 2:
                c = 1
            total_it = 0
            status = 0
            for _switch in range(4):
                status, Un, Vn, it, res, ev = _solve_ball(Ui, Vi, U, V, c, geo, cfi, cfo)
                total_it += it
                # retries while the ball has not converged: from the zero-speed guess (after a
                # poor warm start); from the outer groove bottom (a ball pulled off the inner
                # raceway in the separation band: its equilibrium may lie there, away from the
                # zero-speed position); by continuation in speed from the zero-speed position
                for retry in range(1, 4):
                    if status == 0:
                        break
                    if retry == 3:
                        if geo[GEO_OMEGA] > 0.0:
                            status, Un, Vn, it, res, ev = _speed_continuation(Ui, Vi, c, geo, cfi, cfo)
                            total_it += it
                        break
                    if retry == 1:
                        if not warm:
                            continue
                        U0, V0 = _initial_guess(Ui, Vi, geo, cfi, cfo)
                    else:
                        if not (geo[GEO_OMEGA] > 0.0 and geo[GEO_SEP] > 0.0):
                            continue
                        Kb = _contact_k(_dc(1.0), 0.0, geo, cfo)[0]
                        Fc0 = 0.125 * geo[GEO_MASS] * geo[GEO_DM] * geo[GEO_OMEGA] ** 2
                        U0 = 0.0
                        V0 = geo[GEO_LO0] + (Fc0 / Kb) ** (2.0 / 3.0)
                    status, Un, Vn, it, res, ev = _solve_ball(Ui, Vi, U0, V0, c, geo, cfi, cfo)
                    total_it += it
                if status != 0:
                    return 1, k, total_it, res, balls, F, K, Fo, Ko
                U = Un
                V = Vn
                r1, r2, a, b, cpl, Fc, g, ex = ev
                if mode != 0 or geo[GEO_OMEGA] <= 0.0:
                    break
                cn = _control_of(ex, geo)
                if cn == c:
                    break
                c = cn
            X[k, 0] = U
            X[k, 1] = V
            ctrl[k] = c
            _fill_row(balls, k, ex, float(total_it))
            if axisym:
                s_r1, s_r2, s_a, s_b, s_cpl, s_Fc, s_g, s_ex = r1, r2, a, b, cpl, Fc, g, ex
                s_U = U
                s_V = V
                s_c = c
                s_it = total_it
        # implicit differentiation: dX/dY = -Jx^-1 Jy
        j00 = r1[1] - r1[3]
        j01 = r1[2] - r1[4]
        j10 = r2[1] - r2[3]
        j11 = r2[2] - r2[4]
        det = j00 * j11 - j01 * j10
        if det != 0.0 and math.isfinite(det):
            y00 = r1[3]
            y01 = r1[4]
            y10 = r2[3]
            y11 = r2[4]
            m00 = -(j11 * y00 - j01 * y10) / det
            m01 = -(j11 * y01 - j01 * y11) / det
            m10 = -(-j10 * y00 + j00 * y10) / det
            m11 = -(-j10 * y01 + j00 * y11) / det
        else:
            m00 = 0.0
            m01 = 0.0
            m10 = 0.0
            m11 = 0.0
        S[k, 0] = geo[GEO_AS] + delta[0] + ric * (delta[3] * sp - delta[4] * cp)
        S[k, 1] = geo[GEO_AC] + delta[1] * cp + delta[2] * sp
        S[k, 2] = m00
        S[k, 3] = m01
        S[k, 4] = m10
        S[k, 5] = m11
        ju[0] = 1.0
        ju[3] = ric * sp
        ju[4] = -ric * cp
        jv[1] = cp
        jv[2] = sp
        h = ric * a[0] - cpl[0]
        F[0] += a[0]
        F[1] += b[0] * cp
        F[2] += b[0] * sp
        F[3] += h * sp
        F[4] -= h * cp
        Fo[0] -= a[0]
        Fo[1] -= (b[0] + Fc[0]) * cp
        Fo[2] -= (b[0] + Fc[0]) * sp
        Fo[3] += (g[0] - h) * sp
        Fo[4] += (h - g[0]) * cp
        # total derivatives with respect to (Ui, Vi) of a, b, cpl, Fc, g
        da_u = a[3] + (a[1] - a[3]) * m00 + (a[2] - a[4]) * m10
        da_v = a[4] + (a[1] - a[3]) * m01 + (a[2] - a[4]) * m11
        db_u = b[3] + (b[1] - b[3]) * m00 + (b[2] - b[4]) * m10
        db_v = b[4] + (b[1] - b[3]) * m01 + (b[2] - b[4]) * m11
        dc_u = cpl[3] + (cpl[1] - cpl[3]) * m00 + (cpl[2] - cpl[4]) * m10
        dc_v = cpl[4] + (cpl[1] - cpl[3]) * m01 + (cpl[2] - cpl[4]) * m11
        df_u = Fc[3] + (Fc[1] - Fc[3]) * m00 + (Fc[2] - Fc[4]) * m10
        df_v = Fc[4] + (Fc[1] - Fc[3]) * m01 + (Fc[2] - Fc[4]) * m11
        dg_u = g[3] + (g[1] - g[3]) * m00 + (g[2] - g[4]) * m10
        dg_v = g[4] + (g[1] - g[3]) * m01 + (g[2] - g[4]) * m11
        for j in range(5):
            da = da_u * ju[j] + da_v * jv[j]
            db = db_u * ju[j] + db_v * jv[j]
            dcp = dc_u * ju[j] + dc_v * jv[j]
            dfc = df_u * ju[j] + df_v * jv[j]
            dg = dg_u * ju[j] + dg_v * jv[j]
            dh = ric * da - dcp
            K[0, j] += da
            K[1, j] += db * cp
            K[2, j] += db * sp
            K[3, j] += dh * sp
            K[4, j] -= dh * cp
            Ko[0, j] -= da
            Ko[1, j] -= (db + dfc) * cp
            Ko[2, j] -= (db + dfc) * sp
            Ko[3, j] += (dg - dh) * sp
            Ko[4, j] += (dh - dg) * cp
    return 0, -1, 0, 0.0, balls, F, K, Fo, Ko


# --------------------------------------------------------------------------- numpy twin
def _contact_k_numpy(c, inner, geo, coef):
    if geo[GEO_HERTZ] > 0.5:
        return np.polynomial.chebyshev.chebval(2.0 * c - 1.0, coef)
    D = geo[GEO_D]
    gp = D / geo[GEO_DM]
    Rx = 0.5 * D * (1.0 - gp * c) if inner else 0.5 * D * (1.0 + gp * c)
    Ry = geo[GEO_RYI] if inner else geo[GEO_RYO]
    Ee = geo[GEO_EI] if inner else geo[GEO_EO]
    ratio = Ry / Rx
    k = 1.0339 * ratio ** 0.6360
    Eint = 1.0003 + 0.5968 / ratio
    Fint = 1.5277 + 0.6023 * np.log(ratio)
    R = Rx * Ry / (Rx + Ry)
    return np.pi * k * Ee * np.sqrt(2.0 * Eint * R / (9.0 * Fint ** 3))


def _ramp_numpy(s, c, low, width):
    """Twin of ``_ramp`` (complex-step safe: the angle as arctan(s / c), c > 0 on a raceway)."""
    t = (np.arctan(s / c) + low + width) / width
    return np.where(t.real >= 1.0, 1.0, np.where(t.real <= 0.0, 0.0, t * t * (3.0 - 2.0 * t)))


def _ball_eval_numpy(U, V, Ui, Vi, geo, cfi, cfo, ctrl):
    """Vectorised (over balls), complex-step-safe twin of ``_ball_eval`` (values only)."""
    D = geo[GEO_D]
    gp = D / geo[GEO_DM]
    dU = Ui - U
    dV = Vi - V
    Lo = np.sqrt(U * U + V * V)
    so, co = U / Lo, V / Lo
    dlo = Lo - geo[GEO_LO0]
    Li = np.sqrt(dU * dU + dV * dV)
    si, ci = dU / Li, dV / Li
    dli = Li - geo[GEO_LI0]
    on_o = dlo.real > 0
    on_i = dli.real > 0
    Qo = np.where(on_o, _contact_k_numpy(co, False, geo, cfo) * np.where(on_o, dlo, 1.0) ** 1.5, 0.0)
    Qi = np.where(on_i, _contact_k_numpy(ci, True, geo, cfi) * np.where(on_i, dli, 1.0) ** 1.5, 0.0)
    if geo[GEO_SEP] > 0:
        Qo = Qo * _ramp_numpy(so, co, geo[GEO_LOWO], geo[GEO_SEP])
        Qi = Qi * _ramp_numpy(si, ci, geo[GEO_LOWI], geo[GEO_SEP])
    omega = geo[GEO_OMEGA]
    zero = 0.0 * U
    Fc, Mg = zero, zero
    if omega > 0:
        tb = np.where(ctrl == 0, so / (co + gp), si / (ci - gp))
        cot = co + tb * so
        cit = ci + tb * si
        deno = 1.0 + gp * co
        deni = 1.0 - gp * ci
        wm = deni * cot / (deno * cit + deni * cot)
        cb = 1.0 / np.sqrt(1.0 + tb * tb)
        sb = tb * cb
        wB = 1.0 / (gp * cb * (cot / deno + cit / deni))
        if geo[GEO_CENTRIFUGAL] > 0.5:
            Fc = 0.5 * geo[GEO_MASS] * geo[GEO_DM] * omega ** 2 * wm * wm
        if geo[GEO_GYRO] > 0.5:
            Mg = np.where(on_o & on_i & (Qo.real > 0) & (Qi.real > 0),
                          geo[GEO_J] * omega ** 2 * wB * wm * sb, 0.0)
    if geo[GEO_SPLIT] > 0.5:
        lo = np.where(ctrl == 0, 2.0, 0.0)
        li = 2.0 - lo
    else:
        lo = li = 1.0
    Mo = Mg / D
    r1 = -Qo * so + Qi * si - lo * Mo * co + li * Mo * ci
    r2 = -Qo * co + Qi * ci + lo * Mo * so - li * Mo * si + Fc
    a = Qi * si + li * Mo * ci
    b = Qi * ci - li * Mo * si
    cpl = geo[GEO_FI] * li * Mg
    g = -dU * Fc - Mg
    return r1, r2, a, b, cpl, Fc, g, (Qi, Qo, si, ci, so, co, dli, dlo, Mg)


def bearing_state_numpy(delta, cospsi, sinpsi, geo, cfi, cfo, ctrl, maxit=100):
    """Pure-numpy twin of :func:`bearing_state_kernel` (cold start, forced control array).

    Plain Newton for all balls at once with complex-step Jacobians (independent of the
    kernel's dual numbers). Returns ``(X, F, K, Fo, Ko, Qi, Qo)``.
    """
    delta = np.asarray(delta, dtype=float)
    ric = geo[GEO_RIC]
    ctrl = np.asarray(ctrl)
    Ui = geo[GEO_AS] + delta[0] + ric * (delta[3] * sinpsi - delta[4] * cospsi)
    Vi = geo[GEO_AC] + delta[1] * cospsi + delta[2] * sinpsi
    L = np.hypot(Ui, Vi)
    dn = L - geo[GEO_LI0] - geo[GEO_LO0]
    Ki = _contact_k_numpy(Vi / L, True, geo, cfi)
    Ko = _contact_k_numpy(Vi / L, False, geo, cfo)
    do = np.where(dn > 0, dn / (1.0 + (Ko / Ki) ** (2.0 / 3.0)), 0.5 * dn)
    U = (geo[GEO_LO0] + do) * Ui / L
    V = (geo[GEO_LO0] + do) * Vi / L
    h = 1e-30

    def jac(U, V, Ui, Vi):
        outs = []
        for dU_, dV_, dUi, dVi in ((1, 0, 0, 0), (0, 1, 0, 0), (0, 0, 1, 0), (0, 0, 0, 1)):
            o = _ball_eval_numpy(U + 1j * h * dU_, V + 1j * h * dV_, Ui + 1j * h * dUi,
                                 Vi + 1j * h * dVi, geo, cfi, cfo, ctrl)
            outs.append([np.imag(v) / h for v in o[:7]])
        return np.array(outs)            # (4 directions, 7 outputs, Z)

    free = np.zeros(U.shape, dtype=bool)
    for _ in range(maxit):
        ev = _ball_eval_numpy(U, V, Ui, Vi, geo, cfi, cfo, ctrl)
        r1, r2 = ev[:2]
        lost = (ev[7][0] == 0) & (ev[7][1] == 0) & (ev[5] > 0)
        if np.any(lost):
            # as the kernel: a spinning ball touching nothing goes onto the outer groove bottom
            Kb = _contact_k_numpy(1.0, False, geo, cfo)
            U = np.where(lost, 0.0, U)
            V = np.where(lost, geo[GEO_LO0] + (ev[5] / Kb) ** (2.0 / 3.0), V)
            continue
        d = jac(U, V, Ui, Vi)
        J = np.stack([np.stack([d[0, 0], d[1, 0]], -1), np.stack([d[0, 1], d[1, 1]], -1)], -2)
        free = np.abs(np.linalg.det(J)) == 0
        J[free] = np.eye(2)
        step = -np.linalg.solve(J, np.stack([r1, r2], -1)[..., None])[..., 0]
        step[free] = 0.0
        # step limit of the kernel (a few Hertz deflections of the current loads): a full
        # Newton step could throw a ball past the raceway edge, where the separation model
        # leaves it without force
        Qi_, Qo_ = _ball_eval_numpy(U, V, Ui, Vi, geo, cfi, cfo, ctrl)[7][:2]
        load = Qi_ + Qo_ + (0.5 * geo[GEO_MASS] * geo[GEO_DM] * geo[GEO_OMEGA] ** 2)
        lim = np.minimum(0.1 * geo[GEO_D], 4.0 * (load / Ko) ** (2.0 / 3.0) + 1e-4 * geo[GEO_D])
        snorm = np.hypot(step[:, 0], step[:, 1])
        step *= np.minimum(1.0, lim / np.maximum(snorm, 1e-300))[:, None]
        U = U + step[:, 0]
        V = V + step[:, 1]
        if np.max(np.abs(step)) < 1e-16 * geo[GEO_D]:
            break
    out = _ball_eval_numpy(U, V, Ui, Vi, geo, cfi, cfo, ctrl)
    d = jac(U, V, Ui, Vi)
    Jx = np.stack([np.stack([d[0, 0], d[1, 0]], -1), np.stack([d[0, 1], d[1, 1]], -1)], -2)
    Jy = np.stack([np.stack([d[2, 0], d[3, 0]], -1), np.stack([d[2, 1], d[3, 1]], -1)], -2)
    free = np.abs(np.linalg.det(Jx)) == 0
    Jx[free] = np.eye(2)
    M = -np.linalg.solve(Jx, Jy)
    M[free] = 0.0
    a, b, cpl, Fc, g = out[2:7]
    hh = ric * a - cpl
    cp, sp = cospsi, sinpsi
    F = np.array([a.sum(), (b * cp).sum(), (b * sp).sum(), (hh * sp).sum(), -(hh * cp).sum()])
    Fo = np.array([-a.sum(), -((b + Fc) * cp).sum(), -((b + Fc) * sp).sum(),
                   ((g - hh) * sp).sum(), ((hh - g) * cp).sum()])
    Z = cp.size
    JY = np.zeros((Z, 2, 5))
    JY[:, 0, 0] = 1.0
    JY[:, 0, 3] = ric * sp
    JY[:, 0, 4] = -ric * cp
    JY[:, 1, 1] = cp
    JY[:, 1, 2] = sp

    def total(idx):
        dX = np.stack([d[0, idx], d[1, idx]], -1)          # (Z, 2) partials wrt (U, V)
        dY = np.stack([d[2, idx], d[3, idx]], -1)
        dtot = dY + np.einsum("zi,zij->zj", dX, M)
        return np.einsum("zj,zjk->zk", dtot, JY)            # (Z, 5)

    da, db, dcp, dfc, dg = (total(i) for i in range(2, 7))
    dh = ric * da - dcp
    K = np.stack([da.sum(0), (db * cp[:, None]).sum(0), (db * sp[:, None]).sum(0),
                  (dh * sp[:, None]).sum(0), -(dh * cp[:, None]).sum(0)])
    Kout = np.stack([-da.sum(0), -((db + dfc) * cp[:, None]).sum(0),
                     -((db + dfc) * sp[:, None]).sum(0), ((dg - dh) * sp[:, None]).sum(0),
                     ((dh - dg) * cp[:, None]).sum(0)])
    Qi, Qo = out[7][0], out[7][1]
    return np.stack([U, V], -1), F, K, Fo, Kout, Qi, Qo
