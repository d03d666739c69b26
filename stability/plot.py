"""Plotting for stability results. matplotlib is imported lazily, only here; never plt.show()."""

from __future__ import annotations

import numpy as np

from chatterkit.plotting import axes as _ax




def plot_lobes(lobes, ax=None, label=None, show_kind=True, **kwargs):
    """Stability lobes: limiting axial depth (mm) against spindle speed (rpm).

    Parameters
    ----------
    lobes : stability.Lobes
        The lobes (``rpm``, ``axial_depth``, ``kind``, ``crossings``).
    ax : matplotlib Axes, optional
        Created when omitted.
    label : str, optional
        Legend label (default the method name).
    show_kind : bool
        Mark flip (period-doubling) boundary points with a different marker, and draw every
        further crossing (unstable islands) as points.
    **kwargs
        Passed to ``Axes.plot`` for the lobe line.

    Returns
    -------
    list of matplotlib artists
    """
    ax = _ax(ax)
    depth_mm = np.where(np.isfinite(lobes.axial_depth), lobes.axial_depth * 1e3, np.nan)
    artists = ax.plot(lobes.rpm, depth_mm, label=label or lobes.method, **kwargs)
    if show_kind:
        flip = lobes.kind == "flip"
        if np.any(flip):
            artists += ax.plot(lobes.rpm[flip], depth_mm[flip], "v", ms=3, color=artists[0].get_color(),
                               label="flip boundary")
        rr = [r for r, c in zip(lobes.rpm, lobes.crossings) for _ in c[1:]]
        dd = [d * 1e3 for c in lobes.crossings for d in c[1:]]
        if rr:
            artists += ax.plot(rr, dd, ".", ms=2, color=artists[0].get_color(), label="further crossings")
    ax.set_xlabel("spindle speed (rpm)")
    ax.set_ylabel("axial depth (mm)")
    return artists


def plot_map(smap, ax=None, levels=20, **kwargs):
    """Filled contours of the spectral radius with the rho = 1 stability boundary.

    Parameters
    ----------
    smap : stability.StabilityMap
        The map (``rpm``, ``axial_depth``, ``spectral_radius``).
    ax : matplotlib Axes, optional
        Created when omitted.
    levels : int
        Number of filled contour levels.
    **kwargs
        Passed to ``Axes.contourf``.

    Returns
    -------
    list of matplotlib artists
    """
    ax = _ax(ax)
    r, a = np.meshgrid(smap.rpm, smap.axial_depth * 1e3, indexing="ij")
    rho = np.clip(smap.spectral_radius, 0.0, 2.0)
    cf = ax.contourf(r, a, rho, levels=levels, **kwargs)
    cs = ax.contour(r, a, smap.spectral_radius, levels=[1.0], colors="k")
    ax.set_xlabel("spindle speed (rpm)")
    ax.set_ylabel("axial depth (mm)")
    return [cf, cs]
