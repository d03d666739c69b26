"""The tool-point model behind the spindle-model lobes: complex modes with their cross terms.

The reduced linearised spindle at one speed (:class:`LinearSpindle`, state matrix ``A`` of
``M q'' + (C + Omega G) q' + K q = f`` on the Ritz basis) has the eigen-decomposition
``A = X diag(lambda) X^-1``; its 2 x 2 receptance at a point is, exactly,

    H(i w) = sum_j  R_j / (i w - lambda_j),   R_j = (Phi_d X_j) (X^-1_j M_r^-1 Phi_d^T)

(Ewins, *Modal Testing*, 2000, sec. 2.7; the state-space form of the rotor core's
:func:`spindle_dyn.rotor.response.frf_modal`). The residues ``R_j`` of the oscillatory poles are
the complex 2 x 2 residues of :class:`spindle_dyn.frf.complex_modes.ComplexModalModel`, with the
skew (gyroscopic) cross terms that the real-mode model of
:meth:`LinearSpindle.tool_modal_model` leaves out. No fit: the kept modes are exact.

Which modes to keep is decided by accuracy, not by count (:func:`tool_point_models`): modes are
added (among the modes inside the band) in the order of their largest contribution to the
receptance in the band, until the model's receptance matches the full reduced receptance over
the band within ``rtol_real`` on the optimistic side of the real parts (the most negative real
part of an oriented FRF sets the zero-order stability limit) and ``rtol_peak`` at every
frequency relative to the band's peak (:func:`receptance_error`). The modes above the band are
left out: their quasi-static flexibility makes the real parts of the model more negative
than the full ones (conservative, reported as ``real_error``), and the lobe methods' cost
grows with the highest natural frequency; the delay-equation methods carry no static
feedthrough term to put it back. Along a speed path the modes are
tracked from speed to speed (poles and residue shapes, an assignment problem) and the union of
the modes each speed needs is kept at every speed, so the model has the same modes everywhere
and interpolates smoothly between the computed speeds (no jump where one speed would need a
mode its neighbour does not).

At standstill the lateral pairs of an axisymmetric rotor are degenerate (two equal poles): the
split of their residue between the two poles is then arbitrary; it is made the limit of the
rotating case (the eigenvectors of the gyroscopic perturbation inside the degenerate space, the
circular whirl modes), so that the modes continue smoothly to the first speed above zero.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from chatterkit import validation as val
from chatterkit.errors import InputError
from spindle_dyn.frf.complex_modes import ComplexModalModel
from spindle_dyn.spindle.operating_point import elastic_mode_mask

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Sequence
    from numpy.typing import ArrayLike
    import pandas as pd

__all__ = ["PointModes", "ToolPointAccuracy", "point_modes", "receptance_error", "track_modes",
           "tool_point_models", "RTOL_REAL", "RTOL_PEAK"]

#: Default tolerance on the optimistic side of the real parts over the band (the most negative
#: real part of the direct terms, both extremes of the cross terms), relative to the most
#: negative real part of the direct terms (the zero-order limit is inversely proportional to it).
RTOL_REAL = 0.02
#: Default tolerance on the Frobenius norm of the receptance error at every frequency of the
#: band, relative to the largest norm of the full receptance in the band.
RTOL_PEAK = 0.10
#: Poles closer than this (relative) are one degenerate cluster (standstill pairs).
_DEGENERATE = 1e-7


@dataclass(frozen=True)
class PointModes:
    """All oscillatory modes of a reduced spindle model at a point (one speed), exact.

    Parameters
    ----------
    rpm : float
        Spindle speed (rev/min).
    poles : ndarray, complex, shape (n,)
        Poles lambda_j (rad/s) with Im > 0, ascending Im.
    residues : ndarray, complex, shape (n, 2, 2)
        Residues R_j (m/(N s)) in the stability frame (x = spindle y, y = spindle z); the
        conjugate poles carry conj(R_j).
    """

    rpm: float
    poles: np.ndarray
    residues: np.ndarray

    def receptance(self, freq_hz: ArrayLike, modes: ArrayLike | None = None) -> np.ndarray:
        """Receptance (m/N) of the modes ``modes`` (indices; default all), shape (n_freq, 2, 2).

        Parameters
        ----------
        freq_hz : array_like
            Frequencies (Hz).
        modes : array_like of int, optional
            Which modes.

        Returns
        -------
        ndarray, complex, shape (n_freq, 2, 2)
        """
        idx = np.arange(self.poles.size) if modes is None else np.asarray(modes, dtype=int)
        s = 2j * np.pi * np.asarray(freq_hz, float)[:, None]
        lam = self.poles[idx][None, :]
        r = self.residues[idx].reshape(-1, 4)
        # (n_freq, n) @ (n, 4) products (BLAS) instead of einsum: the same sum (issue 17)
        h = (1.0 / (s - lam)) @ r + (1.0 / (s - lam.conj())) @ r.conj()
        return h.reshape(-1, 2, 2)

    def contributions(self, freq_hz: ArrayLike) -> np.ndarray:
        """Largest Frobenius norm (m/N) of each mode's term (pole and conjugate) over ``freq_hz``.

        Parameters
        ----------
        freq_hz : array_like
            Frequencies (Hz).

        Returns
        -------
        ndarray, shape (n,)
        """
        # |r a + conj(r) b|_F^2 = (|a|^2 + |b|^2) sum|r_ab|^2 + 2 Re(a conj(b) sum r_ab^2) with
        # a = 1/(s - lambda), b = 1/(s - conj(lambda)): the same norm as summing the (f, n, 2, 2)
        # terms, on (f, n) arrays only (issue 17: a twentieth of the time)
        # (s = i w: |a|^2 = 1/(sigma^2 + (w - w_d)^2), |b|^2 = 1/(sigma^2 + (w + w_d)^2) and
        # a conj(b) = 1/(w^2 + lambda^2) for lambda = sigma + i w_d), in real arithmetic
        # (frequencies in chunks that stay in cache)
        w_all = 2.0 * np.pi * np.asarray(freq_hz, float)
        sg, wd = self.poles.real[None, :], self.poles.imag[None, :]
        r = self.residues.reshape(-1, 4)
        nr = (np.abs(r) ** 2).sum(axis=1)
        q = (r * r).sum(axis=1)
        s2 = sg * sg
        c0 = s2 - wd * wd                           # w^2 + lambda^2 = (w^2 + c0) + i ci
        ci = 2.0 * sg * wd
        ci2 = ci * ci
        qci = q.imag * ci
        top = np.zeros(self.poles.size)
        for k in range(0, w_all.size, 256):
            w = w_all[k:k + 256, None]
            cr = w * w + c0
            sq = (1.0 / (s2 + (w - wd) ** 2) + 1.0 / (s2 + (w + wd) ** 2)) * nr + \
                2.0 * (q.real * cr + qci) / (cr * cr + ci2)
            np.maximum(top, sq.max(axis=0), out=top)
        return np.sqrt(top)


def point_modes(lin, point: str = "tool_tip") -> PointModes:
    """The exact oscillatory modes of ``lin`` (a :class:`LinearSpindle`) at ``point``.

    Parameters
    ----------
    lin : LinearSpindle
        Linearised spindle (its reduced model's ``state_eig()`` is used and cached).
    point : str
        Named point.

    Returns
    -------
    PointModes
    """
    red = lin.reduced
    lam, X, Xinv = red.state_eig()
    nb = red.n_basis
    d = [lin._dofs(point, 1), lin._dofs(point, 2)]
    Po = red.Phi[d] @ X[:nb]                                           # (2, 2nb)
    Pi = Xinv[:, nb:] @ np.linalg.solve(red.Mr, red.Phi[d].T)          # (2nb, 2)
    keep = lam.imag > 1e-9 * np.abs(lam)
    susp = getattr(lin, "suspension", None)
    if susp is not None and np.any(susp):
        # the rigid-body-like suspension modes of a spindle on soft supports are not tool-point
        # modes (and diverge at speed, an artefact of the fixed-frame centrifugal term; see
        # LinearSpindle.modes, which leaves them out the same way)
        # (elastic_mode_mask: oscillatory, above the oscillating suspension modes)
        keep &= elastic_mode_mask(lam, lin.omega2, susp)
    pos = np.flatnonzero(keep)
    pos = pos[np.argsort(lam[pos].imag)]
    Po, Pi = Po[:, pos].copy(), Pi[pos].copy()
    lp = lam[pos]
    # degenerate clusters (standstill pairs): split by the gyroscopic perturbation
    i = 0
    while i < lp.size:
        j = i + 1
        while j < lp.size and abs(lp[j] - lp[i]) <= _DEGENERATE * abs(lp[i]):
            j += 1
        if j - i > 1:
            W = _degenerate_split(red, X[:, pos[i:j]], Xinv[pos[i:j]], Po[:, i:j])
            if W is not None:
                Winv = np.linalg.inv(W)
                Po[:, i:j] = Po[:, i:j] @ W
                Pi[i:j] = Winv @ Pi[i:j]
        i = j
    residues = np.einsum("aj,jb->jab", Po, Pi)
    return PointModes(float(lin.op.rpm), lp, residues)


def _degenerate_split(red, Xj, Xinvj, Poj):
    """Basis change W of a degenerate eigenspace: the limit of the rotating system (the
    eigenvectors of the gyroscopic term projected on the space), or, without a gyroscopic
    term, the one that puts the modes along x and y at the point."""
    nb = red.n_basis
    G = red.system.G
    if G is not None and G.nnz:
        Gr = red.Phi.T @ (G @ red.Phi)
        Ag = np.zeros((2 * nb, 2 * nb))
        Ag[nb:, nb:] = -np.linalg.solve(red.Mr, Gr)
        Y = Xinvj @ Ag @ Xj
        if np.abs(Y).max() > 0:
            ev, W = np.linalg.eig(Y)
            if np.min(np.abs(np.subtract.outer(ev, ev)) + np.eye(ev.size) * 1e300) > \
                    1e-9 * np.abs(ev).max():
                return W
    if Poj.shape == (2, 2) and abs(np.linalg.det(Poj)) > 1e-12 * np.abs(Poj).max() ** 2:
        return np.linalg.inv(Poj)
    return None


def receptance_error(h_model: np.ndarray, h_full: np.ndarray) -> tuple[float, float, float]:
    """Accuracy of a model's 2 x 2 receptance against the full one over a band.

    All three are relative to ``S``, the magnitude of the most negative real part of the full
    direct terms in the band (the zero-order depth is inversely proportional to the most
    negative real part of the oriented FRF), except the peak error.

    Parameters
    ----------
    h_model, h_full : ndarray, complex, shape (n_freq, 2, 2)
        Receptances (m/N) at the same frequencies.

    Returns
    -------
    optimistic_error : float
        The optimistic side: how much less negative the model's most negative real part of a
        direct term is than the full one's (0 if it is more negative), and the difference of
        the most negative and most positive real parts of the cross terms (they enter an
        oriented FRF with either sign), over S.
    real_error : float
        The same both ways: largest |difference| of the most negative real parts of the four
        components and of the most positive real parts of the cross terms, over S.
    peak_error : float
        Largest Frobenius norm of ``h_model - h_full`` at any frequency, relative to the
        largest Frobenius norm of ``h_full`` in the band.
    """
    hm, hf = np.asarray(h_model), np.asarray(h_full)
    scale = max(-min(hf[:, 0, 0].real.min(), hf[:, 1, 1].real.min()), 1e-300)
    rm, rf = hm.real.reshape(-1, 4), hf.real.reshape(-1, 4)
    low = rm.min(axis=0) - rf.min(axis=0)                     # xx, xy, yx, yy
    high = (rm.max(axis=0) - rf.max(axis=0))[[1, 2]]          # the cross terms take either sign
    e_opt = max(0.0, low[0], low[3], np.abs(low[[1, 2]]).max(), np.abs(high).max())
    e_re = max(np.abs(low).max(), np.abs(high).max())
    peak = max(np.sqrt((np.abs(hf) ** 2).sum(axis=(1, 2))).max(), 1e-300)
    e_pk = np.sqrt((np.abs(hm - hf) ** 2).sum(axis=(1, 2))).max()
    return float(e_opt / scale), float(e_re / scale), float(e_pk / peak)


def track_modes(modes: Sequence[PointModes]) -> np.ndarray:
    """Follow the modes along a speed path.

    Consecutive speeds are matched by an assignment problem on the distance of the poles
    (relative to the pole) plus the distance of the unit-norm residues (which tells the
    backward from the forward whirl of a pair).

    Parameters
    ----------
    modes : sequence of PointModes
        One per speed, in speed order.

    Returns
    -------
    ndarray of int, shape (n_speeds, n_tracks)
        ``tracks[i, t]``: index of track t's mode at speed i.
    """
    n = min(m.poles.size for m in modes)
    tracks = np.empty((len(modes), n), dtype=int)
    tracks[0] = np.arange(n)
    for i in range(1, len(modes)):
        a, b = modes[i - 1], modes[i]
        la, lb = a.poles[tracks[i - 1]], b.poles
        ra = a.residues[tracks[i - 1]]
        ra = ra / np.maximum(np.linalg.norm(ra, axis=(1, 2)), 1e-300)[:, None, None]
        rb = b.residues / np.maximum(np.linalg.norm(b.residues, axis=(1, 2)), 1e-300)[:, None, None]
        dl = np.abs(la[:, None] - lb[None, :]) / np.abs(la)[:, None]
        dr = np.linalg.norm(ra[:, None] - rb[None, :], axis=(2, 3))
        cost = dl / 0.02 + dr
        row, col = linear_sum_assignment(cost)
        tracks[i, row] = col
    return tracks


@dataclass(frozen=True)
class ToolPointAccuracy:
    """How well the kept modes reproduce the full receptance, per speed.

    Parameters
    ----------
    rpm : ndarray
        Speeds (rev/min).
    optimistic_error, real_error, peak_error : ndarray
        :func:`receptance_error` of the model at each speed (dimensionless).
    n_modes : int
        Complex modes kept (each a pole pair: two real states).
    freq_hz : ndarray
        Natural frequencies (Hz) of the kept modes at the first speed.
    rtol_real, rtol_peak : float
        The tolerances of the selection.
    met : ndarray of bool
        Whether the model met both tolerances at each speed (it cannot when the modes
        outside the band matter more than ``rtol_peak``).
    """

    rpm: np.ndarray
    optimistic_error: np.ndarray
    real_error: np.ndarray
    peak_error: np.ndarray
    n_modes: int
    freq_hz: np.ndarray
    rtol_real: float
    rtol_peak: float
    met: np.ndarray

    def to_frame(self) -> pd.DataFrame:
        """One row per speed: ``rpm``, ``optimistic_error``, ``real_error``, ``peak_error``, ``met``.

        Returns
        -------
        pandas.DataFrame
        """
        import pandas as pd

        return pd.DataFrame({"rpm": self.rpm, "optimistic_error": self.optimistic_error,
                             "real_error": self.real_error, "peak_error": self.peak_error,
                             "met": self.met})


def tool_point_models(modes: Sequence[PointModes], freq_hz: ArrayLike, full: ArrayLike, *,
                      rtol_real: float = RTOL_REAL, rtol_peak: float = RTOL_PEAK,
                      point: str = "tool_tip") -> tuple[tuple[ComplexModalModel, ...], ToolPointAccuracy]:
    """Complex-mode tool-point models along a speed path, the modes chosen by accuracy.

    The candidates are the modes with a natural frequency inside the band (up to
    ``max(freq_hz)``: modes above it would only add quasi-static flexibility, which makes the
    most negative real part of the model more negative, i.e. the lobes conservative, while
    they would raise the time resolution the lobe methods need). At each speed they are added
    in the order of their largest contribution in the band until the model is within
    ``rtol_real`` on the optimistic side of the real parts and ``rtol_peak`` on the peak error
    (:func:`receptance_error`); the union over the speeds is kept at every speed.

    Parameters
    ----------
    modes : sequence of PointModes
        The exact modes at each speed (:func:`point_modes`), in speed order.
    freq_hz : array_like
        The band (Hz) over which the model must match (the FRF grid of the sweep).
    full : array_like, complex, shape (n_speeds, n_freq, 2, 2)
        The full reduced receptance at each speed on ``freq_hz`` (m/N).
    rtol_real, rtol_peak : float
        Tolerances (defaults :data:`RTOL_REAL`, :data:`RTOL_PEAK`).
    point : str
        Point name for the labels.

    Returns
    -------
    models : tuple of ComplexModalModel
        One per speed, the same tracked modes at every speed, in ascending frequency at the
        first speed.
    accuracy : ToolPointAccuracy
    """
    f = val.finite_array("freq_hz", freq_hz, ndim=1, non_negative=True)
    rtol_real = val.positive("rtol_real", rtol_real)
    rtol_peak = val.positive("rtol_peak", rtol_peak)
    full = np.asarray(full)
    if len(modes) == 0:
        raise InputError("modes", "none", "the modes of at least one speed")
    if full.shape != (len(modes), f.size, 2, 2):
        raise InputError("full", f"array of shape {full.shape}", f"shape ({len(modes)}, {f.size}, 2, 2)")
    tracks = track_modes(modes)
    f_top = float(f.max())
    kept: set[int] = set()
    for i, m in enumerate(modes):
        contrib = m.contributions(f)[tracks[i]]
        inside = np.abs(m.poles[tracks[i]]) / (2 * np.pi) <= f_top
        order = [int(t) for t in np.argsort(contrib)[::-1] if inside[t] and contrib[t] > 0]
        if not order:               # nothing in the band: the most flexible mode
            order = [int(np.argmax(contrib))]
        # start from the union so far (a mode another speed needed counts here too)
        have = set(kept)
        for t in order:
            if have:
                eo, _, ep = receptance_error(m.receptance(f, tracks[i, sorted(have)]), full[i])
                if eo <= rtol_real and ep <= rtol_peak:
                    break
            have.add(t)
        kept |= have
    sel = np.array(sorted(kept), dtype=int)
    sel = sel[np.argsort(modes[0].poles[tracks[0, sel]].imag, kind="stable")]
    out, errs = [], []
    for i, m in enumerate(modes):
        idx = tracks[i, sel]
        lam = m.poles[idx]
        wn = np.abs(lam)
        res = _floored(m.residues[idx])
        model = ComplexModalModel.from_poles(wn / (2 * np.pi), -lam.real / wn, res,
                                             label=f"{point} {m.rpm:g} rpm")
        out.append(model)
        errs.append(receptance_error(model.receptance(f), full[i]))
    e = np.array(errs)
    acc = ToolPointAccuracy(np.array([m.rpm for m in modes]), e[:, 0], e[:, 1], e[:, 2],
                            int(sel.size), out[0].freq_hz.copy(), rtol_real, rtol_peak,
                            (e[:, 0] <= rtol_real) & (e[:, 2] <= rtol_peak))
    return tuple(out), acc


#: A kept mode whose direct residues at a speed are below this fraction of the largest direct
#: residue of the model (a mode another speed needs, nearly silent at the point here) gets
#: direct residues of that size, so that its equivalent real-mode stiffness stays finite
#: (ModalModel's range): a change of at most this fraction of the peak receptance.
RESIDUE_FLOOR = 1e-9


def _floored(residues):
    """Residues with every mode's direct terms at least ``RESIDUE_FLOOR`` of the largest."""
    r = np.array(residues, dtype=complex)
    d = np.abs(np.stack([r[:, 0, 0], r[:, 1, 1]], axis=1))
    top = float(d.max()) if d.size else 0.0
    if top <= 0.0:
        return r
    floor = RESIDUE_FLOOR * top
    for a in (0, 1):
        low = d[:, a] < floor
        # the residue of a real mode is -i phi^2 / (2 m omega_d): add it with that phase
        r[low, a, a] = r[low, a, a] - 1j * (floor - d[low, a])
    return r
