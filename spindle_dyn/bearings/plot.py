"""Plotting for the bearings domain of spindle_dyn. matplotlib is imported lazily, only here."""

from __future__ import annotations

import numpy as np

from chatterkit.plotting import axes as _axes


def plot_bearing_state(state, ax=None):
    """Ball loads and contact angles of a bearing state versus azimuth.

    Parameters
    ----------
    state : spindle_dyn.bearings.angular_contact.BearingState
        The state to draw.
    ax : sequence of two matplotlib Axes, optional
        Axes for loads and angles; created when omitted.

    Returns
    -------
    list of matplotlib artists
    """
    axes = _axes(ax, 2)
    psi = np.degrees(state.bearing.azimuths)
    arts = []
    arts += axes[0].plot(psi, state.Q_inner, "o-", label="Q inner")
    arts += axes[0].plot(psi, state.Q_outer, "s-", label="Q outer")
    axes[0].set_ylabel("ball load (N)")
    axes[0].legend()
    arts += axes[1].plot(psi, np.degrees(state.alpha_inner), "o-", label="alpha inner")
    arts += axes[1].plot(psi, np.degrees(state.alpha_outer), "s-", label="alpha outer")
    axes[1].set_ylabel("contact angle (deg)")
    axes[1].set_xlabel("azimuth (deg)")
    axes[1].legend()
    return arts


def plot_set_sweep(sweep, ax=None):
    """Axial and radial stiffness of a bearing set versus speed (or preload).

    Parameters
    ----------
    sweep : spindle_dyn.bearings.sets.SetSweep
        The sweep to draw.
    ax : sequence of two matplotlib Axes, optional
        Axes for axial and radial stiffness; created when omitted.

    Returns
    -------
    list of matplotlib artists
    """
    axes = _axes(ax, 2)
    by_speed = np.ptp(sweep.rpm) > 0
    x = sweep.rpm if by_speed else sweep.preload
    arts = []
    arts += axes[0].plot(x, sweep.axial_stiffness / 1e6)
    axes[0].set_ylabel("axial stiffness (N/um)")
    arts += axes[1].plot(x, sweep.radial_stiffness / 1e6)
    axes[1].set_ylabel("radial stiffness (N/um)")
    axes[1].set_xlabel("speed (rpm)" if by_speed else "preload (N)")
    return arts
