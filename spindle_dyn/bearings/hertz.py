"""Hertz point contact between a ball and a raceway groove.

Two solutions of the elliptical Hertz problem:

- ``"brewe-hamrock"`` (default, the seed's choice, Cao & Altintas 2004 eq. 25): the
  Brewe & Hamrock (1977) curve fits for the ellipticity ``k = 1.0339 (Ry/Rx)^0.6360`` and the
  complete elliptic integrals ``E = 1.0003 + 0.5968 Rx/Ry``, ``F = 1.5277 + 0.6023 ln(Ry/Rx)``;
- ``"exact"``: the ellipticity solved from Hertz' transcendental equation
  ``Ry/Rx = (k^2 E(m) - K(m)) / (K(m) - E(m))``, ``m = 1 - 1/k^2``, with the complete elliptic
  integrals of scipy (Hamrock & Dowson, Ball Bearing Lubrication, 1981, ch. 3).

Both give the load-deflection law ``Q = K delta^1.5`` with
``K = pi k E' sqrt(2 E R / (9 F^3))``, ``1/R = 1/Rx + 1/Ry``,
``E' = 2 / ((1 - nu_a^2)/E_a + (1 - nu_b^2)/E_b)``, the semi-axes
``a = (6 k^2 E Q R / (pi E'))^(1/3)`` (transverse, the larger one), ``b = a / k`` (rolling
direction) and the maximum pressure ``p_max = 3 Q / (2 pi a b)``.

For a ball of diameter D in a groove of curvature ratio f on a pitch diameter d_m at contact
angle alpha (gamma = D cos(alpha) / d_m): inner contact ``Rx = D (1 - gamma) / 2``, outer
contact ``Rx = D (1 + gamma) / 2``, ``Ry = f D / (2 f - 1)`` (seed eqs. 26-27).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import special

from chatterkit.errors import InputError

METHODS = ("brewe-hamrock", "exact")


def reduced_modulus(E_a: float, nu_a: float, E_b: float, nu_b: float) -> float:
    """Effective modulus E' = 2 / ((1 - nu_a^2)/E_a + (1 - nu_b^2)/E_b) (Pa).

    Parameters
    ----------
    E_a, nu_a : float
        Young's modulus (Pa) and Poisson's ratio of body a (the ball).
    E_b, nu_b : float
        Young's modulus (Pa) and Poisson's ratio of body b (the ring).
    """
    return 2.0 / ((1.0 - nu_a ** 2) / E_a + (1.0 - nu_b ** 2) / E_b)


def _hertz_ratio(logk):
    """(k^2 E(m) - K(m)) / (K(m) - E(m)) for k = exp(logk), m = 1 - 1/k^2 (increasing in k)."""
    k = np.exp(logk)
    m = 1.0 - 1.0 / (k * k)
    K = special.ellipk(m)
    E = special.ellipe(m)
    return (k * k * E - K) / (K - E)


def _exact_ellipticity(ratio):
    """k = a/b from Hertz' equation for curvature ratios Ry/Rx >= 1 (vectorised bisection)."""
    ratio = np.asarray(ratio, dtype=float)
    r = np.maximum(ratio, 1.0 + 1e-9)
    k0 = 1.0339 * r ** 0.636
    lo = np.log(np.maximum(k0, 1.0 + 1e-12)) - 1.0
    lo = np.maximum(lo, 1e-10)
    hi = np.log(k0) + 1.0
    for _ in range(60):
        bad = _hertz_ratio(hi) < r
        if not np.any(bad):
            break
        hi = np.where(bad, hi + 1.0, hi)
    for _ in range(60):
        bad = (_hertz_ratio(lo) > r) & (lo > 1e-10)
        if not np.any(bad):
            break
        lo = np.where(bad, np.maximum(lo - 1.0, 1e-10), lo)
    for _ in range(64):
        mid = 0.5 * (lo + hi)
        up = _hertz_ratio(mid) < r
        lo = np.where(up, mid, lo)
        hi = np.where(up, hi, mid)
    k = np.exp(0.5 * (lo + hi))
    return np.where(ratio <= 1.0 + 1e-9, 1.0, k)


def ellipse_parameters(Rx, Ry, method: str = "brewe-hamrock"):
    """Ellipticity k = a/b and the complete elliptic integrals of the contact.

    Parameters
    ----------
    Rx, Ry : float or array_like
        Effective radii of curvature in the rolling (x) and transverse (y) directions (m),
        with Ry >= Rx.
    method : {"brewe-hamrock", "exact"}
        Curve fits of Brewe & Hamrock (1977) or the exact elliptic-integral solution.

    Returns
    -------
    k, E_int, F_int : ndarray
        Ellipticity, complete elliptic integral of the second kind E(m) and of the first kind
        K(m) (m = 1 - 1/k^2).
    """
    if method not in METHODS:
        raise InputError("method", method, f"one of {METHODS}")
    Rx = np.asarray(Rx, dtype=float)
    Ry = np.asarray(Ry, dtype=float)
    ratio = Ry / Rx
    if method == "brewe-hamrock":
        k = 1.0339 * ratio ** 0.6360
        E_int = 1.0003 + 0.5968 / ratio
        F_int = 1.5277 + 0.6023 * np.log(ratio)
        return k, E_int, F_int
    k = _exact_ellipticity(ratio)
    m = 1.0 - 1.0 / k ** 2
    return k, special.ellipe(m), special.ellipk(m)


def contact_constant(Rx, Ry, E_eff: float, method: str = "brewe-hamrock"):
    """Hertz load-deflection constant K in Q = K delta^1.5 (N/m^1.5).

    Parameters
    ----------
    Rx, Ry : float or array_like
        Effective radii of curvature, rolling and transverse direction (m).
    E_eff : float
        Effective modulus E' (Pa), see :func:`reduced_modulus`.
    method : {"brewe-hamrock", "exact"}
        Ellipse solution.

    Returns
    -------
    ndarray
        K (N/m^1.5).
    """
    k, E_int, F_int = ellipse_parameters(Rx, Ry, method)
    Rx = np.asarray(Rx, dtype=float)
    Ry = np.asarray(Ry, dtype=float)
    R = Rx * Ry / (Rx + Ry)
    return np.pi * k * E_eff * np.sqrt(2.0 * E_int * R / (9.0 * F_int ** 3))


def contact_dimensions(Q, Rx, Ry, E_eff: float, method: str = "brewe-hamrock"):
    """Semi-axes and maximum pressure of a Hertz elliptical contact.

    Parameters
    ----------
    Q : float or array_like
        Normal contact load (N), >= 0.
    Rx, Ry : float or array_like
        Effective radii of curvature, rolling and transverse direction (m).
    E_eff : float
        Effective modulus E' (Pa).
    method : {"brewe-hamrock", "exact"}
        Ellipse solution.

    Returns
    -------
    a, b, p_max, E_int : ndarray
        Semi-major (transverse) and semi-minor (rolling) axes (m), maximum contact pressure
        (Pa), and the elliptic integral E(m) (used by the raceway-control criterion).
    """
    k, E_int, F_int = ellipse_parameters(Rx, Ry, method)
    Q = np.maximum(np.asarray(Q, dtype=float), 0.0)
    Rx = np.asarray(Rx, dtype=float)
    Ry = np.asarray(Ry, dtype=float)
    R = Rx * Ry / (Rx + Ry)
    a = np.cbrt(6.0 * k ** 2 * E_int * Q * R / (np.pi * E_eff))
    b = a / k
    with np.errstate(invalid="ignore", divide="ignore"):
        p = np.where(Q > 0, 3.0 * Q / (2.0 * np.pi * np.where(Q > 0, a * b, 1.0)), 0.0)
    return a, b, p, E_int


def raceway_radii(ball_diameter: float, pitch_diameter: float, f: float, cos_alpha, inner: bool):
    """Effective radii (Rx, Ry) of a ball-raceway contact (seed eqs. 26-27).

    Parameters
    ----------
    ball_diameter : float
        Ball diameter D (m).
    pitch_diameter : float
        Pitch diameter d_m (m).
    f : float
        Groove curvature ratio r/D (> 0.5).
    cos_alpha : float or array_like
        Cosine of the contact angle.
    inner : bool
        True for the inner raceway (convex), False for the outer (concave).

    Returns
    -------
    Rx, Ry : ndarray
        Effective radii in the rolling and transverse directions (m).
    """
    gamma = ball_diameter * np.asarray(cos_alpha, dtype=float) / pitch_diameter
    Rx = 0.5 * ball_diameter * (1.0 - gamma if inner else 1.0 + gamma)
    Ry = f * ball_diameter / (2.0 * f - 1.0) + 0.0 * Rx
    return Rx, Ry


@dataclass(frozen=True)
class ContactFit:
    """Chebyshev fit of K(cos alpha) for one raceway, used by the numba kernels.

    Parameters
    ----------
    coefficients : ndarray
        Chebyshev coefficients on cos(alpha) in [0, 1] mapped to [-1, 1].
    max_rel_error : float
        Largest relative error of the fit at check points.
    """

    coefficients: np.ndarray
    max_rel_error: float


def chebyshev_contact_fit(ball_diameter, pitch_diameter, f, E_eff, inner, method="exact",
                          degree=14) -> ContactFit:
    """Fit K(cos alpha) for one raceway by a Chebyshev series (for the kernels).

    Parameters
    ----------
    ball_diameter, pitch_diameter : float
        D and d_m (m).
    f : float
        Groove curvature ratio.
    E_eff : float
        Effective modulus E' (Pa).
    inner : bool
        Inner (True) or outer (False) raceway.
    method : {"brewe-hamrock", "exact"}
        Ellipse solution fitted.
    degree : int
        Degree of the Chebyshev series.

    Returns
    -------
    ContactFit
    """
    n = degree + 1
    x = np.cos(np.pi * (np.arange(n) + 0.5) / n)          # Chebyshev nodes in [-1, 1]
    c = 0.5 * (x + 1.0)
    Rx, Ry = raceway_radii(ball_diameter, pitch_diameter, f, c, inner)
    K = contact_constant(Rx, Ry, E_eff, method)
    coef = np.polynomial.chebyshev.chebfit(x, K, degree)
    xc = np.linspace(-1, 1, 37)
    Rx, Ry = raceway_radii(ball_diameter, pitch_diameter, f, 0.5 * (xc + 1), inner)
    Kc = contact_constant(Rx, Ry, E_eff, method)
    err = float(np.max(np.abs(np.polynomial.chebyshev.chebval(xc, coef) / Kc - 1.0)))
    return ContactFit(np.ascontiguousarray(coef, dtype=np.float64), err)
