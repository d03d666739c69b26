"""Which natural frequencies the sd/fd resolution has to resolve (many-mode models).

The semi-discretization integrates the free motion exactly (matrix exponential of the state
matrix over a step); its error comes from the delayed state, interpolated between grid points,
and from the time-varying cutting coefficient. Near a critical depth the motion is the chatter
vibration: every state oscillates at the chatter frequency and its tooth-passing harmonics, so
the step has to resolve the *chatter* frequency. A high mode that is not the chatter mode
responds at that frequency too (quasi-statically): its own natural period needs no steps.

Hence the rule of :func:`stability.lobes.physics_steps` for a model with several modes:

- the first resolution of the ladder: ``STEPS_PER_CYCLE`` steps per period of the *lead mode*
  (the mode nearest the frequency of the zero-order floor of the cut, the frequency where the
  oriented transfer function gives the smallest limiting depth) and ``HIGH_STEPS_PER_CYCLE``
  steps per period of the highest mode;
- the ladder (:func:`stability.lobes._accuracy`) accepts a Richardson pair only once its coarse
  level has ``STEPS_PER_CYCLE`` steps per period of the *chatter mode* of the critical crossing
  (the mode nearest its chatter frequency) as well, so a crossing that chatters on a higher
  mode is refined up to the old resolution of that mode before its error is certified.

For a one-mode model the lead mode and the chatter mode are the mode itself: the rule is the
old one (``STEPS_PER_CYCLE`` steps per period of the highest natural frequency).
"""

from __future__ import annotations

import numpy as np

from spindle_dyn.frf.modal_model import ModalModel
from stability.cut import Cut
from stability.zoa import _branch_data, modal_frequency_grid

#: Steps per period of the highest natural frequency in the first resolution (the modes above
#: the lead mode; the chatter mode's own resolution is enforced by the ladder).
HIGH_STEPS_PER_CYCLE = 2.0


def lead_frequency(modal: ModalModel, cut: Cut) -> float:
    """Natural frequency (Hz) of the mode nearest the zero-order floor of ``cut`` on ``modal``.

    The floor is the frequency where the oriented transfer function (average directional
    coefficients of the cut) gives the smallest zero-order limiting depth. With no chatter band
    (no negative real part) or a single mode, the highest natural frequency.

    Parameters
    ----------
    modal : ModalModel
        Tool-point modes (real or complex).
    cut : Cut
        The milling operation.

    Returns
    -------
    float
        Natural frequency (Hz).
    """
    f_nat = np.asarray(modal.freq_hz, float)
    if f_nat.size <= 1:
        return float(f_nat.max())
    f = modal_frequency_grid(modal)
    depth, _, valid = _branch_data(f, modal.receptance(f), cut)
    if not np.any(valid):
        return float(f_nat.max())
    d = np.where(valid, depth, np.inf).min(axis=0)
    f_floor = float(f[int(np.argmin(d))])
    return nearest_mode(modal, f_floor)


def nearest_mode(modal: ModalModel, freq_hz: float) -> float:
    """Natural frequency (Hz) of the mode of ``modal`` nearest ``freq_hz`` (Hz).

    Parameters
    ----------
    modal : ModalModel
        Modes.
    freq_hz : float
        A frequency (Hz), e.g. a chatter frequency; NaN gives the highest natural frequency.

    Returns
    -------
    float
        Natural frequency (Hz).
    """
    f_nat = np.asarray(modal.freq_hz, float)
    if not np.isfinite(freq_hz):
        return float(f_nat.max())
    return float(f_nat[int(np.argmin(np.abs(f_nat - freq_hz)))])


def cycle_steps(freq_hz: float, cut: Cut, rpm: float, per_cycle: float) -> float:
    """``per_cycle`` steps per period of ``freq_hz`` (Hz), counted per tooth period at ``rpm``.

    Parameters
    ----------
    freq_hz : float
        Frequency (Hz).
    cut : Cut
        The milling operation (its flute count sets the tooth period).
    rpm : float
        Spindle speed (rev/min).
    per_cycle : float
        Steps per period of ``freq_hz``.

    Returns
    -------
    float
        Steps per tooth period (not rounded).
    """
    return per_cycle * 60.0 / (cut.tool.flutes * float(rpm)) * float(freq_hz)
