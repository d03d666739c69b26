"""Result types of the stability analyses: :class:`Lobes` and :class:`StabilityMap`.

The lobe methods (:mod:`stability.zoa`, :mod:`stability.sd`, :mod:`stability.fd`, the analytic
:mod:`stability.orthogonal`) and the dispatcher (:mod:`stability.lobes`) all return these, and
import them from here rather than from each other.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from chatterkit import validation as val
from chatterkit.errors import InputError


@dataclass(frozen=True)
class Lobes:
    """Stability lobes.

    Attributes
    ----------
    rpm : ndarray, shape (n,)
        Spindle speeds (rev/min).
    depth : ndarray, shape (n,)
        Limiting (smallest unstable) axial depth at each speed (m); ``inf`` where the cut is
        stable up to ``depth_max``.
    chatter_freq_hz : ndarray, shape (n,)
        Chatter frequency at the limiting depth (Hz); NaN where there is no boundary.
    kind : ndarray of str, shape (n,)
        'hopf' or 'flip' at the limiting depth ('' where there is no boundary).
    crossings : tuple of ndarray
        Every boundary crossing up to ``depth_max`` at each speed (m), increasing; the cut is
        stable below the first, unstable between the first and second, and so on.
    crossing_kinds : tuple of tuple of str
        Kind of each crossing.
    crossing_freq_hz : tuple of ndarray
        Chatter frequency at each crossing (Hz).
    depth_max : float
        Largest depth examined (m).
    method : str
        'sd', 'fd', 'zoa' or 'orthogonal'.
    """

    rpm: np.ndarray
    depth: np.ndarray
    chatter_freq_hz: np.ndarray
    kind: np.ndarray
    crossings: tuple
    crossing_kinds: tuple
    crossing_freq_hz: tuple
    depth_max: float
    method: str

    def is_stable(self, rpm, depth):
        """Whether (rpm, depth) is stable, from the crossings at the nearest computed speed.

        Parameters
        ----------
        rpm : float or array_like
            Spindle speed(s) (rev/min), inside the computed range.
        depth : float or array_like
            Axial depth(s) of cut (m), in [0, depth_max].

        Returns
        -------
        bool or ndarray of bool
        """
        r = np.asarray(rpm, dtype=float)
        a = np.asarray(depth, dtype=float)
        r, a = np.broadcast_arrays(r, a)
        if not np.all(np.isfinite(r)) or np.any(r <= 0):
            raise InputError("rpm", rpm, "> 0")
        lo, hi = self.rpm.min(), self.rpm.max()
        if np.any(r < lo - 1e-9 * hi) or np.any(r > hi * (1 + 1e-9)):
            raise InputError("rpm", rpm, f"[{lo}, {hi}] (the computed speeds)")
        if not np.all(np.isfinite(a)) or np.any(a < 0) or np.any(a > self.depth_max):
            raise InputError("depth", depth, f"[0, {self.depth_max}] m (the examined depths)")
        idx = np.abs(self.rpm[None, :] - r.ravel()[:, None]).argmin(axis=1)
        out = np.array([np.searchsorted(self.crossings[i], x, side="right") % 2 == 0
                        for i, x in zip(idx, a.ravel())], dtype=bool).reshape(r.shape)
        return bool(out) if out.ndim == 0 else out

    def to_frame(self):
        """pandas DataFrame: rpm, depth_m, chatter_freq_hz, kind, n_crossings."""
        import pandas as pd

        return pd.DataFrame({"rpm": self.rpm, "depth_m": self.depth,
                             "chatter_freq_hz": self.chatter_freq_hz, "kind": self.kind,
                             "n_crossings": [c.size for c in self.crossings]})

    def crossings_frame(self):
        """pandas DataFrame with one row per crossing: rpm, depth_m, kind, chatter_freq_hz."""
        import pandas as pd

        rows = [(r, d, k, f) for r, ds, ks, fs in zip(self.rpm, self.crossings, self.crossing_kinds,
                                                     self.crossing_freq_hz)
                for d, k, f in zip(ds, ks, fs)]
        return pd.DataFrame(rows, columns=["rpm", "depth_m", "kind", "chatter_freq_hz"])

    def plot(self, ax=None, **kwargs):
        """Plot the lobes (depth in mm against rpm); see :func:`stability.plot.plot_lobes`."""
        from stability.plot import plot_lobes

        return plot_lobes(self, ax=ax, **kwargs)


@dataclass(frozen=True)
class StabilityMap:
    """Spectral radius of the period map on an (rpm, depth) grid.

    Attributes
    ----------
    rpm : ndarray, shape (n_rpm,)
    depth : ndarray, shape (n_depth,)
        Axial depths (m).
    spectral_radius : ndarray, shape (n_rpm, n_depth)
        rho (dimensionless); < 1 is stable.
    method : str
    """

    rpm: np.ndarray
    depth: np.ndarray
    spectral_radius: np.ndarray
    method: str

    @property
    def stable(self) -> np.ndarray:
        """Boolean grid, True where rho < 1."""
        return self.spectral_radius < 1.0

    def to_frame(self):
        """Long-format pandas DataFrame: rpm, depth_m, spectral_radius, stable."""
        import pandas as pd

        r, a = np.meshgrid(self.rpm, self.depth, indexing="ij")
        return pd.DataFrame({"rpm": r.ravel(), "depth_m": a.ravel(),
                             "spectral_radius": self.spectral_radius.ravel(),
                             "stable": self.stable.ravel()})

    def plot(self, ax=None, **kwargs):
        """Contour plot of rho with the rho = 1 boundary; see :func:`stability.plot.plot_map`."""
        from stability.plot import plot_map

        return plot_map(self, ax=ax, **kwargs)



def rpm_array(rpm):
    """Spindle speeds as a 1-D float array (rev/min), all finite and > 0; InputError otherwise."""
    r = val.finite_array("rpm", rpm, ndim=1)
    if r.size == 0:
        raise InputError("rpm", "empty", "at least one speed")
    if np.any(r <= 0):
        raise InputError("rpm", float(r.min()), "> 0 everywhere")
    return r
