"""Plotting for the frf domain of spindle_dyn. matplotlib is imported lazily, only here."""

from __future__ import annotations

import numpy as np

from chatterkit.plotting import axes as _axes


def plot_frf(freq_hz, values, ax=None, label="", units="m/N"):
    """Magnitude and phase of an FRF.

    Parameters
    ----------
    freq_hz : array_like
        Frequencies (Hz).
    values : array_like, complex
        FRF values.
    ax : sequence of two matplotlib Axes, optional
        Axes for magnitude and phase; created when omitted.
    label : str
        Legend label.
    units : str
        Units of the magnitude axis.

    Returns
    -------
    list of matplotlib artists
    """
    axes = _axes(ax, 2)
    values = np.asarray(values)
    a = axes[0].semilogy(freq_hz, np.abs(values), label=label or None)
    b = axes[1].plot(freq_hz, np.degrees(np.angle(values)))
    axes[0].set_ylabel(f"|H| ({units})")
    axes[1].set_ylabel("phase (deg)")
    axes[1].set_xlabel("frequency (Hz)")
    return a + b


def plot_fit(freq_hz, measured, fitted, ax=None):
    """Measured FRF and its modal fit: magnitude and phase.

    Parameters
    ----------
    freq_hz : array_like
        Frequencies (Hz).
    measured, fitted : array_like, complex
        Measured and fitted receptance (m/N).
    ax : sequence of two matplotlib Axes, optional
        Axes for magnitude and phase; created when omitted.

    Returns
    -------
    list of matplotlib artists
    """
    axes = _axes(ax, 2)
    measured, fitted = np.asarray(measured), np.asarray(fitted)
    out = axes[0].semilogy(freq_hz, np.abs(measured), ".", ms=2, label="measured")
    out += axes[0].semilogy(freq_hz, np.abs(fitted), "-", label="fit")
    out += axes[1].plot(freq_hz, np.degrees(np.angle(measured)), ".", ms=2)
    out += axes[1].plot(freq_hz, np.degrees(np.angle(fitted)), "-")
    axes[0].set_ylabel("|H| (m/N)")
    axes[0].legend()
    axes[1].set_ylabel("phase (deg)")
    axes[1].set_xlabel("frequency (Hz)")
    return out
