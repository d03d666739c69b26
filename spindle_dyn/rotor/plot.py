"""Plotting for the rotor domain of spindle_dyn. matplotlib is imported lazily, only here."""

from __future__ import annotations

import numpy as np

from chatterkit.plotting import axes as _axes


def plot_campbell(result, ax=None, orders=(1.0,)):
    """Campbell diagram: branch frequencies (Hz) against speed (rpm), with engine-order lines.

    Parameters
    ----------
    result : CampbellResult or pandas.DataFrame
        From :meth:`spindle_dyn.Rotor.campbell` or :meth:`spindle_dyn.Spindle.campbell` (or its
        ``to_frame()``).
    ax : matplotlib Axes, optional
        Created when omitted.
    orders : sequence of float
        Engine orders drawn as lines f = order * rpm / 60.

    Returns
    -------
    list of matplotlib artists
    """
    ax = _axes(ax)
    if hasattr(result, "to_frame"):
        df = result.to_frame()
    else:
        df = result
    styles = {"forward": "-", "backward": "--", "planar": "-", "axial": ":"}
    artists = []
    for mode, g in df.groupby("mode"):
        g = g.sort_values("rpm")
        wh = g["whirl"].iloc[len(g) // 2]
        artists += ax.plot(g["rpm"], g["freq_hz"], styles.get(wh, "-"), label=f"mode {mode} ({wh})")
    rmax = float(df["rpm"].max()) if len(df) else 1.0
    for k in orders:
        artists += ax.plot([0, rmax], [0, k * rmax / 60.0], "k:", lw=0.8)
    ax.set_xlabel("speed (rpm)")
    ax.set_ylabel("frequency (Hz)")
    ax.legend(fontsize="small")
    return artists


def plot_mode_shapes(modes, ax=None, indices=None, beam=None, dof="y"):
    """Real part of mode shapes along a beam.

    Parameters
    ----------
    modes : spindle_dyn.rotor.modal.Modes
        Modes with an assembly attached.
    ax : matplotlib Axes, optional
        Created when omitted.
    indices : sequence of int, optional
        0-based mode indices; default all.
    beam : str or int, optional
        Beam.
    dof : str
        Component ('y', 'z', 'x', 'theta_y', 'theta_z').

    Returns
    -------
    list of matplotlib artists
    """
    ax = _axes(ax)
    idx = range(modes.n_modes) if indices is None else indices
    artists = []
    for i in idx:
        x, v = modes.shape(i, beam=beam, dof=dof)
        artists += ax.plot(x, v.real, label=f"{modes.freq_hz[i]:.1f} Hz {modes.whirl[i]}")
    ax.set_xlabel("x (m)")
    ax.set_ylabel(f"mode shape {dof}")
    ax.legend(fontsize="small")
    return artists


def plot_unbalance(response, ax=None):
    """Unbalance response: orbit semi-major axis (m) against speed (rpm) at every output point.

    Parameters
    ----------
    response : spindle_dyn.rotor.response.UnbalanceResponse
        Result of :meth:`spindle_dyn.Rotor.unbalance_response`.
    ax : matplotlib Axes, optional
        Created when omitted.

    Returns
    -------
    list of matplotlib artists
    """
    ax = _axes(ax)
    artists = []
    for j in range(response.x.size):
        artists += ax.semilogy(response.rpm, response.major_axis[:, j], label=f"{response.beams[j]} x={response.x[j]:g} m")
    ax.set_xlabel("speed (rpm)")
    ax.set_ylabel("orbit semi-major axis (m)")
    ax.legend(fontsize="small")
    return artists
