"""Complex modes of a tool point: poles and complex residues, general (non-proportional) damping.

Mode r has the pole lambda_r = -zeta_r omega_r + i omega_r sqrt(1 - zeta_r^2) and a complex
2x2 residue matrix R_r (x, y); the receptance is::

    H(i w) = sum_r  R_r / (i w - lambda_r) + conj(R_r) / (i w - conj(lambda_r))

(Ewins, *Modal Testing*, 2000, sec. 2.7; Altintas, *Manufacturing Automation*, 2000, sec. 3.5).
A real normal mode of modal mass m_r and shape phi_r is the special case
R_r = phi_r phi_r^T / (2 i m_r omega_d,r) (:meth:`ComplexModalModel.from_modal`).

:class:`ComplexModalModel` is a :class:`ModalModel`: ``freq_hz`` and ``damping_ratio`` are those
of the poles, ``stiffness`` and ``shapes`` the *equivalent* real mode (the real mode with the
same peak compliance |R_aa| / (zeta omega) in each direction), which is what tables and the
zero-order depth estimates read. The dynamics themselves (:meth:`receptance`,
:meth:`state_space`) use the complex residues. Second-order modal matrices do not exist for a
general complex-mode model, so :meth:`matrices` refuses; the delay-equation builder and the
time-domain simulation use :meth:`state_space` and :meth:`scalar_modes` instead.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from chatterkit import validation as val
from chatterkit.errors import InputError
from spindle_dyn.frf.modal_model import ModalModel

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from numpy.typing import ArrayLike
    import pandas as pd
    from typing import NoReturn

__all__ = ["ComplexModalModel", "poles_from", "equivalent_real_modes"]

_DIRS = ("x", "y")


def poles_from(freq_hz, damping_ratio) -> np.ndarray:
    """Poles lambda_r = omega_r (-zeta_r + i sqrt(1 - zeta_r^2)) (rad/s)."""
    w = 2.0 * np.pi * np.asarray(freq_hz, float)
    z = np.asarray(damping_ratio, float)
    return w * (-z + 1j * np.sqrt(1.0 - z ** 2))


def equivalent_real_modes(freq_hz, damping_ratio, residues):
    """Equivalent real-mode stiffness (N/m) and unit-max shapes of complex residues.

    The real mode with shape phi (max |phi_a| = 1) and modal mass m has
    |R_aa| = phi_a^2 / (2 m omega_d); so phi_a = sqrt(|R_aa| / max_b |R_bb|) and
    k = omega^2 / (2 omega_d max_a |R_aa|).
    """
    w = 2.0 * np.pi * np.asarray(freq_hz, float)
    z = np.asarray(damping_ratio, float)
    wd = w * np.sqrt(1.0 - z ** 2)
    d = np.abs(np.stack([residues[:, 0, 0], residues[:, 1, 1]], axis=1))     # (n, 2)
    dmax = d.max(axis=1)
    if np.any(dmax <= 0.0):
        r = int(np.argmax(dmax <= 0.0))
        raise InputError(f"residues[{r}]", "zero direct residues R_xx = R_yy = 0",
                         "a non-zero direct (driving-point) residue for every mode")
    shapes = np.sqrt(d / dmax[:, None])
    # sign of the shape: follow the sign of -Im(R_xy) (a real mode has R_xy = -i phi_x phi_y / (2 m w_d))
    sign = np.where(-residues[:, 0, 1].imag < 0.0, -1.0, 1.0)
    shapes[:, 1] *= np.where(shapes[:, 0] > 0, sign, 1.0)
    stiffness = w ** 2 / (2.0 * wd * dmax)
    return stiffness, shapes


@dataclass(frozen=True)
class ComplexModalModel(ModalModel):
    """Complex modes of a tool point (poles and complex 2x2 residues).

    Build with :meth:`from_poles`, :meth:`from_modal` or :meth:`ModalModel.from_fits`.

    Parameters
    ----------
    freq_hz, damping_ratio : array_like, shape (n,)
        Undamped natural frequencies |lambda_r| / (2 pi) (Hz) and damping ratios
        -Re(lambda_r) / |lambda_r| of the poles.
    stiffness, shapes : array_like
        Equivalent real modes (N/m, dimensionless), see :func:`equivalent_real_modes`.
    label : str
        Free text.
    residues : array_like, complex, shape (n, 2, 2)
        R_r[a, b] (m/(N s)), a, b = 0 for x and 1 for y.

    Examples
    --------
    >>> real = ModalModel.uncoupled(x=[(922.0, 0.011, 1.34005e6)])
    >>> cm = ComplexModalModel.from_modal(real)
    >>> f = np.array([500.0, 922.0])
    >>> bool(np.allclose(cm.receptance(f), real.receptance(f), rtol=1e-12))
    True
    """

    residues: np.ndarray | None = field(default=None, compare=False)

    def __post_init__(self):
        super().__post_init__()
        if self.residues is None:
            raise InputError("residues", None, "complex array of shape (n, 2, 2)")
        r = np.asarray(self.residues, dtype=complex)
        n = self.freq_hz.size
        if r.shape != (n, 2, 2):
            raise InputError("residues", f"array of shape {r.shape}", f"shape ({n}, 2, 2)")
        if not np.all(np.isfinite(r)):
            raise InputError("residues", "non-finite values", "finite complex numbers")
        r = r.copy()
        r.setflags(write=False)
        object.__setattr__(self, "residues", r)

    # ------------------------------------------------------------------ constructors
    @classmethod
    def from_poles(cls, freq_hz: ArrayLike, damping_ratio: ArrayLike, residues: ArrayLike,
                   label: str = "") -> "ComplexModalModel":
        """From natural frequencies (Hz), damping ratios and complex residues (n, 2, 2) (m/(N s))."""
        f = val.finite_array("freq_hz", freq_hz, ndim=1, positive=True)
        z = val.finite_array("damping_ratio", damping_ratio, ndim=1, non_negative=True)
        if z.size != f.size:
            raise InputError("damping_ratio", f"{z.size} values", f"{f.size} values (one per mode)")
        if np.any(z >= 1.0):
            raise InputError("damping_ratio", float(z.max()), "[0, 1) (underdamped modes)")
        r = np.asarray(residues, dtype=complex)
        if r.shape != (f.size, 2, 2):
            raise InputError("residues", f"array of shape {r.shape}", f"shape ({f.size}, 2, 2)")
        k, s = equivalent_real_modes(f, z, r)
        return cls(f, z, k, s, label=label, residues=r)

    @classmethod
    def from_direction(cls, direction: str, freq_hz: ArrayLike, damping_ratio: ArrayLike, residues: ArrayLike,
                       label: str = "") -> "ComplexModalModel":
        """Modes acting in one direction ('x' or 'y') with complex scalar residues (m/(N s))."""
        if direction not in _DIRS:
            raise InputError("direction", direction, "'x' or 'y'")
        r = np.asarray(residues, dtype=complex).ravel()
        full = np.zeros((r.size, 2, 2), dtype=complex)
        a = _DIRS.index(direction)
        full[:, a, a] = r
        return cls.from_poles(freq_hz, damping_ratio, full, label=label)

    @classmethod
    def from_modal(cls, model: ModalModel, label: str | None = None) -> "ComplexModalModel":
        """The complex-mode form of real normal modes: R_r = phi phi^T / (2 i m_r omega_d,r)."""
        if isinstance(model, ComplexModalModel):
            return model
        if not isinstance(model, ModalModel):
            raise InputError("model", type(model).__name__, "a ModalModel")
        wd = model.omega * np.sqrt(1.0 - model.damping_ratio ** 2)
        r = np.einsum("ra,rb->rab", model.shapes, model.shapes) / (2j * model.mass * wd)[:, None, None]
        return cls(model.freq_hz, model.damping_ratio, model.stiffness, model.shapes,
                   label=model.label if label is None else label, residues=r)

    @classmethod
    def combine(cls, *models: ComplexModalModel, label: str = "") -> "ComplexModalModel":
        """Concatenate the modes of several (real or complex) models into a ComplexModalModel."""
        if not models:
            raise InputError("models", "none", "at least one ModalModel")
        cms = [ComplexModalModel.from_modal(m) for m in models]
        return ComplexModalModel(np.concatenate([m.freq_hz for m in cms]),
                   np.concatenate([m.damping_ratio for m in cms]),
                   np.concatenate([m.stiffness for m in cms]),
                   np.concatenate([m.shapes for m in cms]), label=label,
                   residues=np.concatenate([m.residues for m in cms]))

    # ------------------------------------------------------------------ properties
    @property
    def poles(self) -> np.ndarray:
        """Poles lambda_r (rad/s), Im > 0."""
        return poles_from(self.freq_hz, self.damping_ratio)

    @property
    def is_real(self) -> bool:
        """True when every residue is that of a real normal mode (purely imaginary, rank one)."""
        re = np.abs(self.residues.real).max()
        return bool(re <= 1e-9 * np.abs(self.residues).max())

    def in_direction(self, direction: str) -> "ComplexModalModel":
        """Copy with every mode acting along ``direction`` only (its direct residue kept)."""
        if direction not in _DIRS:
            raise InputError("direction", direction, "'x' or 'y'")
        a = _DIRS.index(direction)
        dom = np.where(np.abs(self.residues[:, 0, 0]) >= np.abs(self.residues[:, 1, 1]),
                       self.residues[:, 0, 0], self.residues[:, 1, 1])
        r = np.zeros_like(self.residues)
        r[:, a, a] = dom
        return ComplexModalModel.from_poles(self.freq_hz, self.damping_ratio, r, label=self.label)

    def matrices(self) -> NoReturn:
        """Refused: a complex-mode model has no diagonal second-order modal matrices.

        Raises
        ------
        InputError
            Always; use :meth:`state_space` (first-order form) or :meth:`scalar_modes`.
        """
        raise InputError("dynamics", "ComplexModalModel",
                         "a real-mode ModalModel for M, C, K matrices; a complex-mode model "
                         "gives its first-order form through state_space()")

    def state_space(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Real first-order realisation ``x' = A x + B F``, ``r = C x`` of the tool point.

        Each pole pair with residue R_r = U S V^H (rank k_r) gives k_r complex states
        z' = lambda z + sqrt(s) v^H F, r += sqrt(s) u z + c.c., written in the real block form
        p = Re z, q = Im z: ``[[Re l, -Im l], [Im l, Re l]]``.

        Returns
        -------
        A : ndarray, shape (d, d)
            State matrix (1/s).
        B : ndarray, shape (d, 2)
            Input of the forces (Fx, Fy) (units so that C B has m/(N s)).
        C : ndarray, shape (2, d)
            Output of the tool displacement (x, y).
        """
        blocks_a, blocks_b, blocks_c = [], [], []
        for lam, res in zip(self.poles, self.residues):
            u, s, vh = np.linalg.svd(res)
            keep = s > 1e-12 * max(s.max(), 1e-300)
            for j in np.flatnonzero(keep):
                b = np.sqrt(s[j]) * vh[j]                 # (2,) complex row
                c = np.sqrt(s[j]) * u[:, j]               # (2,) complex column
                blocks_a.append(np.array([[lam.real, -lam.imag], [lam.imag, lam.real]]))
                blocks_b.append(np.vstack([b.real, b.imag]))
                blocks_c.append(np.column_stack([2.0 * c.real, -2.0 * c.imag]))
        d = 2 * len(blocks_a)
        a = np.zeros((d, d))
        for i, blk in enumerate(blocks_a):
            a[2 * i:2 * i + 2, 2 * i:2 * i + 2] = blk
        return a, np.vstack(blocks_b), np.hstack(blocks_c)

    def scalar_modes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The model as modes with a real direction, for the time-domain kernel.

        A mode whose residue is ``r0 v v^T`` with a real unit vector v (every real normal mode,
        and any mode fitted in one direction) is one mode with shape v and scalar residue r0;
        a mode with direct residues only (R_xy = R_yx = 0) gives one mode per non-zero
        direct residue; any other symmetric (reciprocal) residue [[a, b], [b, d]] gives three,
        (a - b) along x, (d - b) along y and 2 b along (1, 1) / sqrt(2) (exact). A residue with
        R_xy != R_yx cannot be split this way.

        Returns
        -------
        freq_hz, damping_ratio : ndarray, shape (n',)
        shapes : ndarray, shape (n', 2)
            Real unit directions.
        residue : ndarray, complex, shape (n',)

        Raises
        ------
        InputError
            For a mode with R_xy != R_yx that is not of the form ``r0 v v^T``.
        """
        f, z, shapes, res = [], [], [], []
        for r in range(self.n_modes):
            rr = self.residues[r]
            scale = np.abs(rr).max()
            if max(abs(rr[0, 1]), abs(rr[1, 0])) <= 1e-9 * scale:
                for a in (0, 1):
                    if rr[a, a] != 0:
                        f.append(self.freq_hz[r])
                        z.append(self.damping_ratio[r])
                        shapes.append((1.0, 0.0) if a == 0 else (0.0, 1.0))
                        res.append(rr[a, a])
                continue
            a = 0 if abs(rr[0, 0]) >= abs(rr[1, 1]) else 1
            r0 = rr[a, a]
            v = np.zeros(2)
            v[a] = 1.0
            v[1 - a] = (rr[1 - a, a] / r0).real
            r0 = r0 / (v @ v)
            v = v / np.linalg.norm(v)
            r0 = rr[a, a] / v[a] ** 2
            if np.abs(rr - r0 * np.outer(v, v)).max() > 1e-9 * scale and \
                    abs(rr[0, 1] - rr[1, 0]) <= 1e-9 * scale:
                # a symmetric (reciprocal) residue [[a, b], [b, d]] is exactly
                # (a - b) e_x e_x^T + (d - b) e_y e_y^T + 2 b u u^T with u = (1, 1) / sqrt(2):
                # three terms with real directions and the same pole
                b = rr[0, 1]
                for v3, r3 in (((1.0, 0.0), rr[0, 0] - b), ((0.0, 1.0), rr[1, 1] - b),
                               ((2 ** -0.5, 2 ** -0.5), 2.0 * b)):
                    if r3 != 0:
                        f.append(self.freq_hz[r])
                        z.append(self.damping_ratio[r])
                        shapes.append(v3)
                        res.append(r3)
                continue
            if np.abs(rr - r0 * np.outer(v, v)).max() > 1e-9 * scale:
                raise InputError(f"residues[{r}]", "a residue that is not r0 v v^T with a real v",
                                 "modes with a real direction (real normal modes, or one fit per "
                                 "direction as from_fits gives) for the time-domain simulation")
            f.append(self.freq_hz[r])
            z.append(self.damping_ratio[r])
            shapes.append(tuple(v))
            res.append(r0)
        return np.array(f), np.array(z), np.array(shapes, float), np.array(res, dtype=complex)

    # ------------------------------------------------------------------ response
    def receptance(self, freq_hz: ArrayLike) -> np.ndarray:
        """Receptance matrix at the tool point from the poles and residues.

        Parameters
        ----------
        freq_hz : array_like
            Frequencies (Hz), finite and >= 0.

        Returns
        -------
        ndarray, complex, shape (n_freq, 2, 2)
            H[:, a, b] (m/N).
        """
        f = val.finite_array("freq_hz", freq_hz, ndim=1, non_negative=True)
        s = 2j * np.pi * f[:, None]
        lam = self.poles[None, :]
        g1 = 1.0 / (s - lam)
        g2 = 1.0 / (s - lam.conj())
        r = self.residues.reshape(-1, 4)
        # (n_freq, n) @ (n, 4) products (BLAS): the same sum as over the residues' einsum
        return (g1 @ r + g2 @ r.conj()).reshape(-1, 2, 2)

    def to_frame(self) -> pd.DataFrame:
        """The modes as a table, one row per mode.

        Returns
        -------
        pandas.DataFrame
            ``freq_hz`` (Hz), ``damping_ratio``, equivalent ``stiffness`` (N/m), ``mass`` (kg),
            ``phi_x``, ``phi_y`` and the residues ``R_xx``, ``R_xy``, ``R_yx``, ``R_yy``
            (complex, m/(N s)).
        """
        df = super().to_frame()
        for a, na in enumerate(_DIRS):
            for b, nb in enumerate(_DIRS):
                df[f"R_{na}{nb}"] = self.residues[:, a, b]
        return df
