"""Frequency response function types.

- :class:`FRF`: one input-output pair (for example a tap test in y), with its form
  (receptance m/N, mobility m/(s N), accelerance m/(s^2 N)) and conversions.
- :class:`FRFMatrix`: the 2 x 2 receptance matrix of a tool point in x (feed) and y,
  ``xx, xy, yx, yy``, the input of the zero-order stability method.

Forms follow SDyPy SEP 2: receptance H, mobility Y = i omega H, accelerance A = -omega^2 H.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from chatterkit.errors import InputError
from chatterkit import validation as val

FORMS = ("receptance", "mobility", "accelerance")
_UNITS = {"receptance": "m/N", "mobility": "m/(s N)", "accelerance": "m/(s^2 N)"}
COMPONENTS = ("xx", "xy", "yx", "yy")


def _check_form(form: str) -> str:
    if form not in FORMS:
        raise InputError("form", form, "one of " + ", ".join(FORMS))
    return form


@dataclass(frozen=True)
class FRF:
    """A single frequency response function.

    Parameters
    ----------
    freq_hz : array_like, shape (n,)
        Frequencies (Hz), finite, >= 0 and strictly increasing.
    values : array_like, complex, shape (n,)
        Response per unit force in the units of ``form``.
    form : {'receptance', 'mobility', 'accelerance'}
        Receptance (m/N, default), mobility (m/(s N)) or accelerance (m/(s^2 N)).
    label : str, optional
        Free text (point, direction, test id).
    """

    freq_hz: np.ndarray
    values: np.ndarray
    form: str = "receptance"
    label: str = ""

    def __post_init__(self):
        f = val.finite_array("freq_hz", self.freq_hz, ndim=1, non_negative=True, increasing=True)
        h = val.finite_array("values", self.values, ndim=1, dtype=np.complex128)
        if h.size != f.size:
            raise InputError("values", f"{h.size} values", f"{f.size} values (one per frequency)")
        _check_form(self.form)
        for name, arr in (("freq_hz", f), ("values", h)):
            arr = arr.copy()
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @property
    def omega(self) -> np.ndarray:
        """Circular frequencies (rad/s)."""
        return 2.0 * np.pi * self.freq_hz

    @property
    def units(self) -> str:
        """Units of ``values``."""
        return _UNITS[self.form]

    def to(self, form: str) -> "FRF":
        """Convert to another form (receptance, mobility or accelerance).

        Converting to receptance from mobility or accelerance divides by i omega or
        -omega^2, so a point at 0 Hz raises :class:`InputError`.
        """
        _check_form(form)
        if form == self.form:
            return self
        order = {"receptance": 0, "mobility": 1, "accelerance": 2}
        p = order[form] - order[self.form]
        iw = 1j * self.omega
        if p < 0 and np.any(self.freq_hz == 0.0):
            raise InputError("freq_hz", 0.0, f"> 0 everywhere to convert {self.form} to {form}")
        return FRF(self.freq_hz, self.values * iw ** p, form, self.label)

    @property
    def receptance(self) -> np.ndarray:
        """Values as receptance (m/N)."""
        return self.to("receptance").values

    def write(self, path, **options) -> None:
        """Write to .csv, .uff/.unv (dataset 58) or .npz, atomically.

        See :func:`spindle_dyn.frf.io.write_frf` for the options; :func:`spindle_dyn.read_frf`
        reads the file back exactly.
        """
        from spindle_dyn.frf.io import write_frf

        write_frf(self, path, **options)

    def to_frame(self):
        """pandas DataFrame with freq_hz, real, imag, magnitude and phase (rad)."""
        import pandas as pd

        return pd.DataFrame({"freq_hz": self.freq_hz, "real": self.values.real,
                             "imag": self.values.imag, "magnitude": np.abs(self.values),
                             "phase": np.angle(self.values)})

    def plot(self, ax=None):
        """Plot magnitude and phase; see :func:`spindle_dyn.rotor.plot.plot_frf`."""
        from spindle_dyn.frf.plot import plot_frf

        return plot_frf(self.freq_hz, self.values, ax=ax, label=self.label, units=self.units)


@dataclass(frozen=True)
class FRFMatrix:
    """2 x 2 receptance matrix at a tool point (x = feed, y = normal), in m/N.

    Parameters
    ----------
    freq_hz : array_like, shape (n,)
        Frequencies (Hz), finite, >= 0, strictly increasing.
    xx, xy, yx, yy : array_like, complex, shape (n,), optional
        Receptances H_ab = response in a per unit force in b (m/N). Missing cross terms
        are zero; a missing direct term is an error only when ``xx`` and ``yy`` are both
        missing (a single-direction FRF has the other direct term zero, i.e. rigid).
    label : str, optional
        Free text.
    """

    freq_hz: np.ndarray
    xx: np.ndarray | None = None
    xy: np.ndarray | None = None
    yx: np.ndarray | None = None
    yy: np.ndarray | None = None
    label: str = ""

    def __post_init__(self):
        f = val.finite_array("freq_hz", self.freq_hz, ndim=1, non_negative=True, increasing=True)
        object.__setattr__(self, "freq_hz", f)
        if self.xx is None and self.yy is None:
            raise InputError("xx, yy", None, "at least one direct receptance")
        for name in COMPONENTS:
            v = getattr(self, name)
            if v is None:
                v = np.zeros(f.size, dtype=complex)
            else:
                if isinstance(v, FRF):
                    v = v.receptance
                v = val.finite_array(name, v, ndim=1, dtype=np.complex128)
                if v.size != f.size:
                    raise InputError(name, f"{v.size} values", f"{f.size} values (one per frequency)")
            v = np.array(v, dtype=complex)
            v.setflags(write=False)
            object.__setattr__(self, name, v)

    @classmethod
    def from_array(cls, freq_hz, h, label: str = "") -> "FRFMatrix":
        """From an array of shape (n_freq, 2, 2) (m/N)."""
        h = np.asarray(h)
        return cls(freq_hz, h[:, 0, 0], h[:, 0, 1], h[:, 1, 0], h[:, 1, 1], label=label)

    @property
    def matrix(self) -> np.ndarray:
        """Receptances as an array of shape (n_freq, 2, 2) (m/N)."""
        out = np.empty((self.freq_hz.size, 2, 2), dtype=complex)
        out[:, 0, 0], out[:, 0, 1], out[:, 1, 0], out[:, 1, 1] = self.xx, self.xy, self.yx, self.yy
        return out

    def component(self, name: str) -> FRF:
        """One component ('xx', 'xy', 'yx' or 'yy') as an :class:`FRF`."""
        if name not in COMPONENTS:
            raise InputError("component", name, "one of " + ", ".join(COMPONENTS))
        return FRF(self.freq_hz, getattr(self, name), "receptance", label=f"{self.label} {name}".strip())

    def to_frame(self):
        """pandas DataFrame: freq_hz and real/imag columns of each component."""
        import pandas as pd

        data = {"freq_hz": self.freq_hz}
        for name in COMPONENTS:
            v = getattr(self, name)
            data[f"{name}_real"] = v.real
            data[f"{name}_imag"] = v.imag
        return pd.DataFrame(data)
