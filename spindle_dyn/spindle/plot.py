"""Plotting for the spindle domain of spindle_dyn. matplotlib is imported lazily, only here."""

from __future__ import annotations

import numpy as np



def plot_deflection(frame, ax=None):
    """Static deflection v, w (m) along a beam from an OperatingPoint.deflection frame.

    Parameters
    ----------
    frame : pandas.DataFrame
        Columns x, v, w (m).
    ax : matplotlib Axes, optional
        Created when omitted.

    Returns
    -------
    list of matplotlib artists
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots()
    out = ax.plot(frame["x"], frame["v"] * 1e6, label="v (y)")
    out += ax.plot(frame["x"], frame["w"] * 1e6, label="w (z)")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("deflection (um)")
    ax.legend()
    return out


def plot_time_history(t, values, ax=None, label="", ylabel=""):
    """One signal against time.

    Parameters
    ----------
    t : array_like
        Times (s).
    values : array_like
        Signal.
    ax : matplotlib Axes, optional
        Created when omitted.
    label, ylabel : str
        Legend label and y-axis label.

    Returns
    -------
    list of matplotlib artists
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots()
    out = ax.plot(np.asarray(t) * 1e3, values, label=label or None)
    ax.set_xlabel("time (ms)")
    ax.set_ylabel(ylabel)
    return out
