"""Robust stability lobes: the probability that a spindle speed and depth are chatter-free.

Every input of a lobe is uncertain: cutting coefficients scatter by 10-30 %, fitted modal
parameters carry standard errors, the preload drifts, the spindle speed is not exactly the
commanded one. :class:`Uncertainty` describes these as distributions of *multiplicative
factors* on the nominal values; :func:`robust_lobes` propagates them to the critical depth at
every speed and returns a :class:`RobustLobes` (depth quantiles, ``probability_stable``, a
P(stable) map).

Two engines check each other:

* **sampling** (``method='mc'`` or ``'qmc'``): Monte Carlo or scrambled-Sobol quasi-Monte Carlo
  samples of the factors, the lobes of every sample computed by the ordinary lobe engine
  (:func:`stability.lobes`, or :func:`stability.orthogonal_lobes` for an
  :class:`OrthogonalCut`), in chunks on any :class:`concurrent.futures.Executor` (a Dask
  ``distributed.Client`` is accepted as such). All samples are drawn in the calling process
  from ``seed`` before any work is sent, and each sample's lobes depend on that sample only,
  so the result is the same whatever the executor, the number of workers or ``chunk_size``.
  A chunk whose worker dies is resubmitted (``retries``), then computed in the calling process;
  only if that fails too is the chunk lost: it is named in a :class:`ChatterkitWarning` and in
  ``RobustLobes.lost_samples``, and the statistics use the other samples.
* **first order** (``method='first_order'``): the derivative of the log critical depth with
  respect to each (latent, standard-normal) input at the nominal point. For the
  discretization methods (sd, fd) it is the implicit derivative of the multiplier condition
  ``log rho(a, p) = 0`` (rho the spectral radius of the period map, at the resolution the
  nominal depth was found at)::

      d log a / d log p = - (d log rho / d log p) / (d log rho / d log a)

  with both partial derivatives of log rho by central differences (step :data:`FD_STEP` in
  log input and log depth) at the nominal critical depth (no root finding, so no
  root-tolerance noise). For the explicit lobes (zoa and the orthogonal closed form) there is
  no multiplier: the slope is the secant of the explicit log depth over +-1 standard
  deviation of each latent input (the zoa depth is piecewise linear on its frequency grid,
  so a point derivative would be grid noise; for a log-linear depth the secant is exact).
  The log depth is then normal with variance ``g^T R g`` (R the latent correlation), which is
  exact when log a is linear in the latent inputs: the 1-DOF orthogonal closed form
  ``a_min = 2 k zeta (1 + zeta) / K_f`` with a log-normal K_f.

First order is local: where the lowest lobe changes under the perturbation (near the cusps
between lobes) or for large scatter it is only approximate; the sampling engine is the
reference there.

Distributions (``Uncertainty(distribution=...)`` or per input in ``distributions``), each
given by its relative standard deviation r about the nominal value x0 (the factor f = x / x0):

* ``'lognormal'`` (default): ``f = exp(s u)`` with ``s = sqrt(log(1 + r^2))``; the nominal is the
  median and ``std(x) / mean(x) = r``;
* ``'normal'``: ``f = 1 + r u`` (r <= 0.25, so a non-positive value is a > 4 sigma event; a
  sample that is not positive raises InputError);
* ``'uniform'``: ``f`` uniform on ``1 +- sqrt(3) r`` (r < 1/sqrt(3));
* ``'samples'``: ``Distribution('samples', samples=factors)``, the empirical distribution of
  given factors (measured values divided by the nominal), through its quantile function.

u is standard normal; correlated inputs are correlated in u (a Gaussian copula).
"""

from __future__ import annotations

import copy
import math
import warnings
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.special import ndtr, ndtri

from chatterkit import validation as val
from chatterkit.errors import ChatterkitWarning, ConvergenceError, InputError
from spindle_dyn.frf.complex_modes import ComplexModalModel
from spindle_dyn.frf.modal_model import ModalModel
from spindle_dyn.frf.speed_dependent import SpeedDependentFRF
from stability.cut import Cut
from stability.feed_direction import rotate_dynamics
from stability.lobes import _SpeedProblem, lobes, modal_at, physics_steps
from stability.orthogonal import orthogonal_lobes

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Callable
    from collections.abc import Sequence
    from concurrent.futures import Executor
    from matplotlib.artist import Artist
    from matplotlib.axes import Axes
    from numpy.typing import ArrayLike
    import pandas as pd
    from spindle_dyn.frf.modal_fit import FittedModalModel
    from spindle_dyn.spindle.calibrate import Calibration
    from typing import Any

__all__ = ["Distribution", "Uncertainty", "OrthogonalCut", "RobustLobes", "robust_lobes",
           "DISTRIBUTIONS", "ENGINES", "DEFAULT_QUANTILES"]

DISTRIBUTIONS = ("lognormal", "normal", "uniform", "samples")
#: the values of ``robust_lobes(method=...)``
ENGINES = ("mc", "qmc", "first_order")
#: quantiles every result carries (more with ``quantiles=``)
DEFAULT_QUANTILES = (0.05, 0.5, 0.95)
#: inputs :class:`Uncertainty` knows (the ``distributions`` and ``correlation`` keys)
INPUTS = ("ktc", "krc", "kf", "freq", "damping", "stiffness", "preload", "rpm")
_MAX_REL = {"normal": 0.25, "uniform": 1.0 / math.sqrt(3.0) * (1 - 1e-9), "lognormal": 1.0}
#: step of the central differences in log input / log depth of the first-order engine
FD_STEP = 1e-4
_Z95 = 1.959963984540054


# =============================================================================== distributions
@dataclass(frozen=True)
class Distribution:
    """Distribution of a multiplicative factor f = x / x_nominal.

    Parameters
    ----------
    kind : {'lognormal', 'normal', 'uniform', 'samples'}
        See the module docstring.
    rel_std : float
        Relative standard deviation r (dimensionless), >= 0 (not used by ``'samples'``).
    samples : array_like, optional
        Factors (dimensionless, > 0), at least 10, for ``kind='samples'``.
    """

    kind: str = "lognormal"
    rel_std: float = 0.0
    samples: np.ndarray | None = field(default=None, compare=False)

    def __post_init__(self):
        if self.kind not in DISTRIBUTIONS:
            raise InputError("kind", self.kind, "one of " + ", ".join(DISTRIBUTIONS))
        if self.kind == "samples":
            s = val.finite_array("samples", self.samples, ndim=1, positive=True)
            if s.size < 10:
                raise InputError("samples", f"{s.size} values", "at least 10 factors")
            s = np.sort(s)
            s.setflags(write=False)
            object.__setattr__(self, "samples", s)
            object.__setattr__(self, "rel_std", float(np.std(s) / np.median(s)))
            return
        r = val.non_negative("rel_std", self.rel_std)
        top = _MAX_REL[self.kind]
        if r > top:
            raise InputError("rel_std", r, f"[0, {top:.4g}] for a {self.kind} distribution")
        object.__setattr__(self, "rel_std", r)

    @property
    def active(self) -> bool:
        """True when the factor is not exactly 1."""
        return self.kind == "samples" or self.rel_std > 0.0

    def factor(self, u: ArrayLike) -> np.ndarray:
        """Factor for standard-normal latent values ``u`` (array)."""
        u = np.asarray(u, dtype=float)
        r = self.rel_std
        if self.kind == "lognormal":
            return np.exp(math.sqrt(math.log1p(r * r)) * u)
        if self.kind == "normal":
            return 1.0 + r * u
        if self.kind == "uniform":
            return 1.0 + math.sqrt(3.0) * r * (2.0 * ndtr(u) - 1.0)
        p = ndtr(u)
        return np.quantile(self.samples, np.clip(p, 0.0, 1.0))

    def log_slope(self) -> float:
        """d log f / du at u = 0 (the first-order engine; for 'samples' the normal approximation
        std / median)."""
        r = self.rel_std
        if self.kind == "lognormal":
            return math.sqrt(math.log1p(r * r))
        if self.kind == "normal":
            return r
        if self.kind == "uniform":
            return math.sqrt(3.0) * r * 2.0 / math.sqrt(2.0 * math.pi)
        return float(np.std(self.samples) / np.median(self.samples))

    def center(self) -> float:
        """The factor at u = 0 (1, or the median of the samples)."""
        return 1.0 if self.kind != "samples" else float(np.median(self.samples))


def _as_distribution(name, value, default_kind):
    if isinstance(value, Distribution):
        return value
    if isinstance(value, str):
        raise InputError(f"distributions[{name!r}]", value,
                         "a stability.robust.Distribution (a kind alone has no width)")
    return Distribution(default_kind, val.non_negative(f"{name}_rel_std", value))


# =============================================================================== uncertainty
@dataclass(frozen=True, eq=False)
class Uncertainty:
    """Uncertain inputs of the lobes, as relative standard deviations of factors.

    Parameters
    ----------
    ktc_rel_std, krc_rel_std : float
        Tangential and radial cutting coefficients of a :class:`stability.Cut` (dimensionless).
    kf_rel_std : float
        Force coefficient of an :class:`OrthogonalCut`.
    freq_rel_std, damping_rel_std, stiffness_rel_std : float or array_like
        Natural frequencies, damping ratios and modal stiffnesses; a scalar for every mode, or
        one value per mode. Every mode has its own (independent unless ``correlation`` says
        otherwise) factor; the same factor applies at every speed of a SpeedDependentFRF.
    preload_rel_std : float
        Preload of a spindle model, for ``dyn`` given as a preload family
        ``{preload_n: dynamics}`` (N), interpolated linearly in preload; needs ``preload``.
    rpm_rel_std : float
        Spindle speed: the real speed is the commanded one times the factor.
    distribution : {'lognormal', 'normal', 'uniform'}
        Distribution of every input given by a ``*_rel_std`` (default log-normal: positive,
        median at the nominal value).
    distributions : dict, optional
        Per input (keys of :data:`INPUTS`): a :class:`Distribution` replacing the
        ``*_rel_std`` one (e.g. ``{'ktc': Distribution('samples', samples=k / k0)}``).
    correlation : dict, optional
        ``{(a, b): rho}`` correlations of the latent normal variables, a and b input names,
        with a mode index for modal inputs (``'freq[0]'``, ``'damping[1]'``); rho in [-1, 1].
    preload : float, optional
        Nominal preload (N) of a preload family.

    Examples
    --------
    >>> unc = Uncertainty(ktc_rel_std=0.15, krc_rel_std=0.15)
    >>> [p[0] for p in unc.parameters(n_modes=1)]
    ['ktc', 'krc']
    """

    ktc_rel_std: float = 0.0
    krc_rel_std: float = 0.0
    kf_rel_std: float = 0.0
    freq_rel_std: object = 0.0
    damping_rel_std: object = 0.0
    stiffness_rel_std: object = 0.0
    preload_rel_std: float = 0.0
    rpm_rel_std: float = 0.0
    distribution: str = "lognormal"
    distributions: dict = field(default_factory=dict)
    correlation: dict = field(default_factory=dict)
    preload: float | None = None

    def __post_init__(self):
        if self.distribution not in ("lognormal", "normal", "uniform"):
            raise InputError("distribution", self.distribution, "'lognormal', 'normal' or 'uniform'")
        for name in ("ktc", "krc", "kf", "preload", "rpm"):
            _as_distribution(name, val.non_negative(f"{name}_rel_std", getattr(self, f"{name}_rel_std")),
                             self.distribution)
        for name in ("freq", "damping", "stiffness"):
            arr = val.finite_array(f"{name}_rel_std", getattr(self, f"{name}_rel_std"), non_negative=True)
            if arr.ndim > 1:
                raise InputError(f"{name}_rel_std", f"array of shape {arr.shape}", "a scalar or one value per mode")
            for r in np.atleast_1d(arr):
                _as_distribution(name, float(r), self.distribution)
        if not isinstance(self.distributions, dict):
            raise InputError("distributions", type(self.distributions).__name__, "a dict")
        for k, v in self.distributions.items():
            if k not in INPUTS:
                raise InputError("distributions", k, "keys among " + ", ".join(INPUTS))
            _as_distribution(k, v, self.distribution)
        if not isinstance(self.correlation, dict):
            raise InputError("correlation", type(self.correlation).__name__, "a dict {(a, b): rho}")
        for key, rho in self.correlation.items():
            if not (isinstance(key, tuple) and len(key) == 2):
                raise InputError("correlation", key, "keys (a, b), two input names")
            val.in_range(f"correlation[{key!r}]", rho, -1.0, 1.0)
        if self.preload is not None:
            object.__setattr__(self, "preload", val.positive("preload", self.preload))
        if self.preload_rel_std > 0 and self.preload is None:
            raise InputError("preload", None, "the nominal preload (N) when preload_rel_std > 0")

    # ------------------------------------------------------------------ constructors
    @classmethod
    def from_fit(cls, model: FittedModalModel, **kwargs: Any) -> "Uncertainty":
        """Modal uncertainty from the standard errors of a fitted modal model.

        Parameters
        ----------
        model : FittedModalModel
            From :func:`spindle_dyn.fit_modal` (its ``fit.freq_std_hz`` (Hz) and
            ``fit.damping_ratio_std`` become ``freq_rel_std`` and ``damping_rel_std`` per mode).
        **kwargs
            Further :class:`Uncertainty` fields (cutting coefficients, stiffness, ...).

        Returns
        -------
        Uncertainty
        """
        fit = getattr(model, "fit", None)
        if fit is None or not hasattr(fit, "freq_std_hz"):
            raise InputError("model", type(model).__name__, "a fitted modal model (from fit_modal) with .fit")
        f = np.asarray(model.freq_hz, dtype=float)
        z = np.asarray(model.damping_ratio, dtype=float)
        fs = np.asarray(fit.freq_std_hz, dtype=float)
        zs = np.asarray(fit.damping_ratio_std, dtype=float)
        if not (np.all(np.isfinite(fs)) and np.all(np.isfinite(zs))):
            raise InputError("model.fit", "non-finite standard errors", "finite standard errors")
        return cls(freq_rel_std=fs / f, damping_rel_std=zs / np.maximum(z, 1e-12), **kwargs)

    @classmethod
    def from_calibration(cls, calibration: Calibration, **kwargs: Any) -> "Uncertainty":
        """Preload uncertainty from a spindle :class:`~spindle_dyn.spindle.calibrate.Calibration`.

        Parameters
        ----------
        calibration : Calibration
            A calibration whose ``parameters`` include ``'preload'`` (its standard error is
            already relative: the calibration fits log preload). The calibrated preload becomes
            the nominal ``preload``.
        **kwargs
            Further :class:`Uncertainty` fields.

        Returns
        -------
        Uncertainty
        """
        params = tuple(getattr(calibration, "parameters", ()))
        if "preload" not in params:
            raise InputError("calibration.parameters", params, "a calibration that fitted 'preload'")
        return cls(preload_rel_std=float(calibration.standard_errors["preload"]),
                   preload=float(calibration.values["preload"]), **kwargs)

    # ------------------------------------------------------------------ latent parameters
    def _dist(self, name, rel):
        if name in self.distributions:
            return _as_distribution(name, self.distributions[name], self.distribution)
        return Distribution(self.distribution, float(rel))

    def parameters(self, n_modes: int, orthogonal: bool = False, family: bool = False) -> list[tuple]:
        """The active uncertain inputs, as ``(name, input, mode, Distribution)`` tuples.

        Parameters
        ----------
        n_modes : int
            Modes of the dynamics.
        orthogonal : bool
            True for an :class:`OrthogonalCut` (``kf``), else a :class:`Cut` (``ktc``, ``krc``).
        family : bool
            True when the dynamics are a preload family.

        Returns
        -------
        list of tuple
        """
        out = []
        for name in (("kf",) if orthogonal else ("ktc", "krc")):
            d = self._dist(name, getattr(self, f"{name}_rel_std"))
            if d.active:
                out.append((name, name, -1, d))
        wrong = ("ktc", "krc") if orthogonal else ("kf",)
        for name in wrong:
            if getattr(self, f"{name}_rel_std") > 0 or name in self.distributions:
                raise InputError(f"{name}_rel_std", getattr(self, f"{name}_rel_std"),
                                 "0 for " + ("an OrthogonalCut (use kf_rel_std)" if orthogonal
                                             else "a milling Cut (kf is the OrthogonalCut coefficient)"))
        for name in ("freq", "damping", "stiffness"):
            rel = np.atleast_1d(np.asarray(getattr(self, f"{name}_rel_std"), dtype=float))
            if rel.size not in (1, n_modes):
                raise InputError(f"{name}_rel_std", f"{rel.size} values", f"1 or {n_modes} (one per mode)")
            rel = np.broadcast_to(rel, (n_modes,))
            for m in range(n_modes):
                d = self._dist(name, rel[m])
                if d.active:
                    out.append((f"{name}[{m}]", name, m, d))
        d = self._dist("preload", self.preload_rel_std)
        if d.active:
            if not family:
                raise InputError("preload_rel_std", self.preload_rel_std,
                                 "0 unless dyn is a preload family {preload_n: dynamics}")
            out.append(("preload", "preload", -1, d))
        d = self._dist("rpm", self.rpm_rel_std)
        if d.active:
            out.append(("rpm", "rpm", -1, d))
        return out

    def correlation_matrix(self, names: Sequence[str]) -> np.ndarray:
        """Correlation of the latent normals of ``names`` (from ``correlation``), checked
        positive definite."""
        n = len(names)
        r = np.eye(n)
        index = {nm: i for i, nm in enumerate(names)}
        for (a, b), rho in self.correlation.items():
            ia = [index[k] for k in index if k == a or k.startswith(f"{a}[")]
            ib = [index[k] for k in index if k == b or k.startswith(f"{b}[")]
            if not ia or not ib:
                raise InputError("correlation", (a, b), "names of active inputs: " + ", ".join(names))
            for i in ia:
                for j in ib:
                    if i != j:
                        r[i, j] = r[j, i] = float(rho)
        try:
            np.linalg.cholesky(r)
        except np.linalg.LinAlgError:
            raise InputError("correlation", self.correlation, "a positive definite correlation matrix") from None
        return r


# =============================================================================== orthogonal cut
@dataclass(frozen=True)
class OrthogonalCut:
    """One-degree-of-freedom orthogonal cutting (turning, plunging), for the closed-form lobes
    of :func:`stability.orthogonal_lobes`.

    Parameters
    ----------
    kf : float
        Force coefficient along the mode's direction (N/m^2), > 0.
    teeth : int
        Cuts per revolution (1 for turning).
    component : {'xx', 'yy', 'xy', 'yx'}
        Receptance component in the direction of the chip-thickness modulation.
    freq_hz : array_like, optional
        Frequencies (Hz) at which the modal model is evaluated (default
        :func:`stability.zoa.modal_frequency_grid` of each sample's modes); a short grid
        around the modes makes each sample cheaper.
    """

    kf: float
    teeth: int = 1
    component: str = "xx"
    freq_hz: np.ndarray | None = field(default=None, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "kf", val.positive("kf", self.kf))
        object.__setattr__(self, "teeth", val.positive_int("teeth", self.teeth, 1))
        if self.component not in ("xx", "xy", "yx", "yy"):
            raise InputError("component", self.component, "'xx', 'xy', 'yx' or 'yy'")
        if self.freq_hz is not None:
            f = val.finite_array("freq_hz", self.freq_hz, ndim=1, positive=True, increasing=True)
            f.setflags(write=False)
            object.__setattr__(self, "freq_hz", f)


# =============================================================================== applying factors
def _is_family(dyn):
    return isinstance(dyn, dict)


def _n_modes(dyn):
    if _is_family(dyn):
        dyn = next(iter(dyn.values()))
    if isinstance(dyn, ModalModel):
        return dyn.n_modes
    if isinstance(dyn, SpeedDependentFRF):
        if dyn.modal is None:
            raise InputError("dyn", "SpeedDependentFRF without modal models",
                             "modal models per rpm (the uncertain modal parameters act on them)")
        return dyn.modal[0].n_modes
    raise InputError("dyn", type(dyn).__name__,
                     "a ModalModel, a SpeedDependentFRF with modal models, or {preload_n: one of these}")


def _scale_modal(m: ModalModel, ff, fz, fk) -> ModalModel:
    if np.all(ff == 1.0) and np.all(fz == 1.0) and np.all(fk == 1.0):
        return m
    z = m.damping_ratio * fz
    if np.any(z >= 1.0):
        raise InputError("damping_ratio (sampled)", float(z.max()), "[0, 1): lower damping_rel_std")
    if isinstance(m, ComplexModalModel):
        return ComplexModalModel.from_poles(m.freq_hz * ff, z, m.residues / fk[:, None, None], label=m.label)
    return ModalModel(m.freq_hz * ff, z, m.stiffness * fk, m.shapes, label=m.label)


def _mix_modal(a: ModalModel, b: ModalModel, t: float) -> ModalModel:
    if t == 0.0:
        return a
    if t == 1.0:
        return b
    sign = np.sign(np.sum(a.shapes * b.shapes, axis=1))
    sign[sign == 0] = 1.0
    mix = lambda p, q: (1 - t) * p + t * q  # noqa: E731
    return ModalModel(mix(a.freq_hz, b.freq_hz), mix(a.damping_ratio, b.damping_ratio),
                      mix(a.stiffness, b.stiffness), mix(a.shapes, b.shapes * sign[:, None]), label=a.label)


def _at_preload(family: dict, preload: float):
    keys = np.array(sorted(family), dtype=float)
    if preload < keys[0] * (1 - 1e-12) or preload > keys[-1] * (1 + 1e-12):
        raise InputError("preload (sampled)", preload,
                         f"[{keys[0]:g}, {keys[-1]:g}] N (the preloads of the family; widen it "
                         "or lower preload_rel_std)")
    j = int(np.clip(np.searchsorted(keys, preload) - 1, 0, max(keys.size - 2, 0)))
    if keys.size == 1:
        return family[keys[0]] if keys[0] in family else family[next(iter(family))]
    lo, hi = keys[j], keys[j + 1]
    t = float(np.clip((preload - lo) / (hi - lo), 0.0, 1.0))
    a, b = _family_get(family, lo), _family_get(family, hi)
    if isinstance(a, ModalModel):
        return _mix_modal(a, b, t)
    if not np.array_equal(a.rpm, b.rpm):
        raise InputError("dyn", "preload family with different rpm grids", "the same rpm at every preload")
    modal = tuple(_mix_modal(x, y, t) for x, y in zip(a.modal, b.modal))
    return SpeedDependentFRF(a.rpm, a.freq_hz, (1 - t) * a.values + t * b.values, modal, a.point)


def _family_get(family, key):
    for k, v in family.items():
        if float(k) == key:
            return v
    raise KeyError(key)


def _apply(dyn, cut, params, factors, preload):
    """The dynamics, cut and speed factor of one sample (``factors`` one per parameter)."""
    n_modes = _n_modes(dyn)
    ff, fz, fk = np.ones(n_modes), np.ones(n_modes), np.ones(n_modes)
    coef = {}
    f_rpm = 1.0
    f_pre = 1.0
    for (name, inp, mode, _), f in zip(params, factors):
        if inp in ("ktc", "krc", "kf"):
            coef[inp] = f
        elif inp == "freq":
            ff[mode] = f
        elif inp == "damping":
            fz[mode] = f
        elif inp == "stiffness":
            fk[mode] = f
        elif inp == "preload":
            f_pre = f
        elif inp == "rpm":
            f_rpm = f
    if _is_family(dyn):
        dyn = _at_preload(dyn, preload * f_pre)
    if isinstance(dyn, ModalModel):
        dyn = _scale_modal(dyn, ff, fz, fk)
    else:
        modal = tuple(_scale_modal(m, ff, fz, fk) for m in dyn.modal)
        if any(m is not m0 for m, m0 in zip(modal, dyn.modal)):
            values = np.stack([m.receptance(dyn.freq_hz) for m in modal])
            dyn = SpeedDependentFRF(dyn.rpm, dyn.freq_hz, values, modal, dyn.point)
    if isinstance(cut, OrthogonalCut):
        if "kf" in coef:
            cut = replace(cut, kf=cut.kf * coef["kf"])
    elif coef:
        c = cut.coefficients
        new = replace(c, ktc=c.ktc * coef.get("ktc", 1.0), krc=c.krc * coef.get("krc", 1.0))
        cut = copy.copy(cut)
        object.__setattr__(cut, "coefficients", new)
    return dyn, cut, f_rpm


def _depths(dyn, cut, rpm, lobe_method, depth_max, lobe_options):
    """Critical depth (m) at each rpm, the lowest crossing (``inf``: stable up to depth_max)."""
    if isinstance(cut, OrthogonalCut):
        return orthogonal_lobes(dyn, cut.kf, rpm, teeth=cut.teeth, component=cut.component,
                                freq_hz=cut.freq_hz).axial_depth
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ChatterkitWarning)
        lob = lobes(dyn, cut, rpm, method=lobe_method, depth_max=depth_max, **lobe_options)
    return np.asarray(lob.axial_depth, dtype=float)


def _chunk_depths(dyn, cut, rpm, params, factors, preload, lobe_method, depth_max, lobe_options):
    """Worker task: the critical depths (n_chunk, n_rpm) of a block of samples."""
    out = np.empty((factors.shape[0], rpm.size))
    for s in range(factors.shape[0]):
        d, c, f_rpm = _apply(dyn, cut, params, factors[s], preload)
        out[s] = _depths(d, c, rpm * f_rpm, lobe_method, depth_max, lobe_options)
    return out


# =============================================================================== result
def _quantile(x, q, axis=0):
    """np.quantile that keeps inf (stable up to depth_max) instead of producing NaN."""
    big = np.where(np.isfinite(x), x, np.finfo(float).max / 4)
    out = np.quantile(big, q, axis=axis)
    return np.where(out >= np.finfo(float).max / 8, np.inf, out)


@dataclass(frozen=True, eq=False)
class RobustLobes:
    """Critical-depth distribution over spindle speed.

    Attributes
    ----------
    rpm : ndarray
        Commanded spindle speeds (rev/min).
    quantiles : dict of float to ndarray
        Quantile q -> critical axial depth (m) at each rpm: the depth below which the cut is
        stable with probability 1 - q (``inf``: stable up to ``depth_max``).
    nominal_axial_depth : ndarray
        Critical depth of the nominal inputs (m).
    method : str
        'mc', 'qmc' or 'first_order'.
    lobe_method : str
        The lobe engine ('sd', 'fd', 'zoa' or 'orthogonal').
    n_samples : int
        Samples used (after lost chunks); 0 for first order.
    seed : int or None
    parameter_names : tuple of str
        The uncertain inputs (``'ktc'``, ``'freq[0]'``, ...).
    samples_axial_depth : ndarray or None
        Sampling engines: critical depth of every sample (n_samples, n_rpm) (m).
    sample_factors : ndarray or None
        Sampling engines: the factors of every sample (n_samples, n_parameters).
    log_std : ndarray or None
        First order: standard deviation of log critical depth at each rpm.
    sensitivity : ndarray or None
        First order: d log a / d log x (n_parameters, n_rpm), x each input.
    lost_samples : tuple of int
        Indices of samples lost with their chunk.
    """

    rpm: np.ndarray
    quantiles: dict
    nominal_axial_depth: np.ndarray
    method: str
    lobe_method: str
    n_samples: int
    seed: int | None
    parameter_names: tuple
    samples_axial_depth: np.ndarray | None = None
    sample_factors: np.ndarray | None = None
    log_std: np.ndarray | None = None
    sensitivity: np.ndarray | None = None
    lost_samples: tuple = ()

    # ------------------------------------------------------------------ probabilities
    def _depths_at(self, rpm):
        rpm = val.positive("rpm", rpm)
        lo, hi = float(self.rpm[0]), float(self.rpm[-1])
        if rpm < lo * (1 - 1e-12) or rpm > hi * (1 + 1e-12):
            raise InputError("rpm", rpm, f"[{lo:g}, {hi:g}] (the speeds of the robust lobes)")
        j = int(np.clip(np.searchsorted(self.rpm, rpm) - 1, 0, max(self.rpm.size - 2, 0)))
        if self.rpm.size == 1:
            return j, j, 0.0
        t = float(np.clip((rpm - self.rpm[j]) / (self.rpm[j + 1] - self.rpm[j]), 0.0, 1.0))
        return j, j + 1, t

    @staticmethod
    def _mix(x, i, j, t):
        # linear in rpm; inf stays inf (no inf - inf)
        a, b = x[..., i], x[..., j]
        if t == 0.0:
            return a
        if t == 1.0:
            return b
        return np.where(np.isfinite(a) & np.isfinite(b), (1 - t) * np.where(np.isfinite(a), a, 0)
                        + t * np.where(np.isfinite(b), b, 0), np.minimum(a, b))

    def probability_stable(self, rpm: float, depth: float) -> float:
        """Probability that the cut at ``rpm`` and axial ``depth`` is chatter-free.

        Parameters
        ----------
        rpm : float
            Commanded spindle speed (rev/min), within the computed speeds (linear
            interpolation of each sample's critical depth between them).
        depth : float
            Axial depth of cut (m), > 0.

        Returns
        -------
        float
            In [0, 1]; sampling engines: the share of samples whose critical depth exceeds
            ``depth``; first order: Phi((log a0 - log depth) / sigma).
        """
        depth = val.positive("depth", depth)
        i, j, t = self._depths_at(rpm)
        if self.samples_axial_depth is not None:
            a = self._mix(self.samples_axial_depth, i, j, t)
            return float(np.mean(a > depth))
        a0 = float(self._mix(self.nominal_axial_depth, i, j, t))
        s = float((1 - t) * self.log_std[i] + t * self.log_std[j])
        if not np.isfinite(a0):
            return 1.0
        if s == 0.0:
            return float(a0 > depth)
        return float(ndtr((math.log(a0) - math.log(depth)) / s))

    def probability_interval(self, rpm: float, depth: float, confidence: float = 0.95) -> tuple[float, float]:
        """Confidence interval of :meth:`probability_stable` from the sampling error (Wilson
        score interval; first order: the point value twice).

        Parameters
        ----------
        rpm : float
            Spindle speed (rev/min).
        depth : float
            Axial depth (m).
        confidence : float
            In (0, 1).

        Returns
        -------
        (float, float)
        """
        confidence = val.in_range("confidence", confidence, 0.0, 1.0, low_open=True, high_open=True)
        p = self.probability_stable(rpm, depth)
        if self.samples_axial_depth is None:
            return p, p
        n = self.n_samples
        z = float(ndtri(0.5 + confidence / 2))
        c = (p + z * z / (2 * n)) / (1 + z * z / n)
        h = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
        return max(0.0, c - h), min(1.0, c + h)

    def probability_map(self, depth: ArrayLike) -> np.ndarray:
        """P(stable) on the grid of :attr:`rpm` x ``depth``.

        Parameters
        ----------
        depth : array_like
            Axial depths (m), > 0.

        Returns
        -------
        ndarray, shape (n_rpm, n_depth)
        """
        depth = val.finite_array("depth", depth, ndim=1, positive=True)
        if self.samples_axial_depth is not None:
            return np.mean(self.samples_axial_depth[:, :, None] > depth[None, None, :], axis=0)
        a0 = self.nominal_axial_depth[:, None]
        s = self.log_std[:, None]
        with np.errstate(divide="ignore", invalid="ignore"):
            x = np.where(s > 0, (np.log(a0) - np.log(depth[None, :])) / np.where(s > 0, s, 1.0),
                         np.where(a0 > depth[None, :], np.inf, -np.inf))
        return ndtr(x)

    def depth_at_probability(self, probability: float, conservative: bool = True) -> np.ndarray:
        """Largest axial depth stable with at least ``probability`` at each rpm (m).

        Parameters
        ----------
        probability : float
            In (0, 1), e.g. 0.95.
        conservative : bool
            Sampling engines: the lower end of the 95 % confidence interval of the
            (1 - probability) quantile (order statistics), so the sampling error does not
            make the depth optimistic; False: the point estimate.

        Returns
        -------
        ndarray
        """
        p = val.in_range("probability", probability, 0.0, 1.0, low_open=True, high_open=True)
        q = 1.0 - p
        if self.samples_axial_depth is None:
            return self.nominal_axial_depth * np.exp(self.log_std * float(ndtri(q)))
        if not conservative:
            return _quantile(self.samples_axial_depth, q)
        return self.quantile_bounds(q)[0]

    def quantile_bounds(self, q: float, confidence: float = 0.95) -> tuple[np.ndarray, np.ndarray]:
        """Distribution-free confidence interval of the q-quantile at each rpm (order statistics
        of the samples; first order: the quantile twice).

        Parameters
        ----------
        q : float
            In (0, 1).
        confidence : float
            In (0, 1).

        Returns
        -------
        (ndarray, ndarray)
            Lower and upper bounds (m).
        """
        q = val.in_range("q", q, 0.0, 1.0, low_open=True, high_open=True)
        if self.samples_axial_depth is None:
            d = self.nominal_axial_depth * np.exp(self.log_std * float(ndtri(q)))
            return d, d
        x = np.sort(self.samples_axial_depth, axis=0)
        n = x.shape[0]
        z = float(ndtri(0.5 + confidence / 2))
        half = z * math.sqrt(n * q * (1 - q))
        lo = int(max(0, math.floor(n * q - half) - 1))
        hi = int(min(n - 1, math.ceil(n * q + half)))
        return x[lo], x[hi]

    # ------------------------------------------------------------------ output
    def to_frame(self) -> pd.DataFrame:
        """One row per rpm: nominal depth, the quantiles (``q05_axial_depth``, ...), first-order
        ``log_std``.

        Returns
        -------
        pandas.DataFrame
        """
        import pandas as pd

        cols = {"rpm": self.rpm, "nominal_axial_depth": self.nominal_axial_depth}
        for q in sorted(self.quantiles):
            cols[_qname(q)] = self.quantiles[q]
        if self.log_std is not None:
            cols["log_std"] = self.log_std
        return pd.DataFrame(cols)

    def summary(self) -> dict:
        """Engine, samples, inputs and lost samples, as a dict."""
        return {"method": self.method, "lobe_method": self.lobe_method, "n_samples": self.n_samples,
                "seed": self.seed, "parameters": list(self.parameter_names),
                "lost_samples": len(self.lost_samples)}

    def plot(self, ax: Axes | None = None, depth: ArrayLike | None = None,
             levels: Sequence[float] = (0.5, 0.9, 0.95)) -> list[Artist]:
        """Band of the outer quantiles, the median, the nominal lobes and P(stable) contours;
        see :func:`stability.plot_robust.plot_robust_lobes`.

        Parameters
        ----------
        ax : matplotlib Axes, optional
        depth : array_like, optional
            Depth grid of the contours (m).
        levels : sequence of float
            P(stable) contour levels.

        Returns
        -------
        list of matplotlib artists
        """
        from stability.plot_robust import plot_robust_lobes

        return plot_robust_lobes(self, ax=ax, depth=depth, levels=levels)


def _qname(q):
    return f"q{100 * q:g}_axial_depth".replace(".", "_")


# =============================================================================== engines
def _check_executor(executor):
    if executor is None:
        return None
    if type(executor).__module__.split(".")[0] == "distributed" and hasattr(executor, "get_executor"):
        return executor.get_executor()          # a dask distributed Client
    if not hasattr(executor, "submit"):
        raise InputError("executor", type(executor).__name__,
                         "a concurrent.futures.Executor or a dask distributed Client")
    return executor


def _latent(method, n, p, corr, seed):
    rng = np.random.default_rng(seed)
    if method == "mc":
        z = rng.standard_normal((n, p))
    else:
        from scipy.stats import qmc

        m = max(int(math.ceil(math.log2(max(n, 2)))), 1)
        pts = qmc.Sobol(d=p, scramble=True, seed=rng).random_base2(m)[:n]
        z = ndtri(np.clip(pts, 1e-12, 1 - 1e-12))
    return z @ np.linalg.cholesky(corr).T


_FATAL = (InputError, ConvergenceError)


def _sampling(dyn, cut, rpm, params, factors, preload, lobe_method, depth_max, lobe_options,
              executor, chunk_size, retries, progress):
    n = factors.shape[0]
    chunks = [(lo, min(lo + chunk_size, n)) for lo in range(0, n, chunk_size)]
    args = lambda lo, hi: (dyn, cut, rpm, params, factors[lo:hi], preload, lobe_method,  # noqa: E731
                           depth_max, lobe_options)
    out = np.full((n, rpm.size), np.nan)
    lost = []
    label = "robust lobes"
    progress(0, len(chunks), label)
    futures = []
    if executor is not None:
        for lo, hi in chunks:
            try:
                futures.append(executor.submit(_chunk_depths, *args(lo, hi)))
            except _FATAL:
                raise
            except Exception as exc:             # noqa: BLE001 - a broken pool: run it here
                futures.append(exc)
    for k, (lo, hi) in enumerate(chunks):
        if executor is None:
            out[lo:hi] = _chunk_depths(*args(lo, hi))
        else:
            res, err = None, None
            fut = futures[k]
            for attempt in range(retries + 2):
                try:
                    if isinstance(fut, BaseException):
                        raise fut
                    res = fut.result()
                    break
                except _FATAL:
                    raise
                except Exception as exc:         # noqa: BLE001 - a lost worker, a cancelled task
                    err = exc
                    if attempt < retries:
                        try:
                            fut = executor.submit(_chunk_depths, *args(lo, hi))
                        except Exception as exc2:   # noqa: BLE001
                            fut = exc2
                    elif attempt == retries:
                        try:                      # last resort: in this process
                            res = _chunk_depths(*args(lo, hi))
                            break
                        except _FATAL:
                            raise
                        except Exception as exc3:  # noqa: BLE001
                            err = exc3
                            break
            if res is None:
                warnings.warn(f"robust_lobes: chunk {k} (samples {lo}-{hi - 1}) lost after "
                              f"{retries} retries ({type(err).__name__}: {err}); the statistics "
                              f"use the other {n - (hi - lo) - sum(b - a for a, b in lost)} samples",
                              ChatterkitWarning, stacklevel=3)
                lost.append((lo, hi))
            else:
                out[lo:hi] = res
        progress(k + 1, len(chunks), label)
    lost_idx = tuple(i for lo, hi in lost for i in range(lo, hi))
    keep = np.setdiff1d(np.arange(n), np.array(lost_idx, dtype=int))
    if keep.size < 2:
        raise ConvergenceError(f"robust_lobes: {len(lost_idx)} of {n} samples lost", iterations=retries,
                               residual=float(len(lost_idx)))
    return out[keep], factors[keep], lost_idx


def _log_rho(prob, depths):
    return np.asarray(prob.spectrum(np.asarray(depths, dtype=float))[0], dtype=float)


def _first_order(dyn, cut, rpm, params, preload, lobe_method, depth_max, lobe_options, a0, progress):
    """d log a / d log x for every parameter at every speed (n_params, n_rpm)."""
    h = FD_STEP
    n_p = len(params)
    sens = np.zeros((n_p, rpm.size))
    ones = np.array([d.center() for *_, d in params])
    label = "robust lobes (first order)"
    if isinstance(cut, OrthogonalCut) or lobe_method == "zoa":
        progress(0, n_p, label)
        for i in range(n_p):
            # secant over +-1 standard deviation of the latent input: the zoa depth is piecewise
            # linear on its frequency grid, so a derivative at a point would be grid noise
            ld = []
            dist = params[i][3]
            for sgn in (1.0, -1.0):
                f = ones.copy()
                f[i] = float(dist.factor(np.array([sgn]))[0])
                d, c, f_rpm = _apply(dyn, cut, params, f, preload)
                ld.append(np.log(_depths(d, c, rpm * f_rpm, lobe_method, depth_max, lobe_options)))
            with np.errstate(invalid="ignore"):
                g = (ld[0] - ld[1]) / (2 * dist.log_slope())
            sens[i] = np.where(np.isfinite(a0) & np.isfinite(g), g, 0.0)
            progress(i + 1, n_p, label)
        return sens
    # sd / fd: implicit differentiation of log rho(a, x) = 0 at the nominal critical depth
    sampling = lobe_options.get("sampling", "average")
    steps_opt = lobe_options.get("steps")
    d0, c0, _ = _apply(dyn, cut, params, ones, preload)
    d0 = rotate_dynamics(d0, c0.feed_angle_deg)
    pert = []
    for i in range(n_p):
        pair = []
        for sgn in (1.0, -1.0):
            f = ones.copy()
            f[i] *= math.exp(sgn * h)
            d, c, f_rpm = _apply(dyn, cut, params, f, preload)
            pair.append((rotate_dynamics(d, c.feed_angle_deg), c, f_rpm))
        pert.append(pair)
    progress(0, rpm.size, label)
    for k, r in enumerate(rpm):
        a = float(a0[k])
        if not np.isfinite(a):
            progress(k + 1, rpm.size, label)
            continue
        r = float(r)
        m0 = modal_at(d0, r)
        # one evaluation at a fixed resolution (no ladder refines it): the highest mode resolved
        steps = steps_opt if steps_opt is not None else physics_steps(m0, c0, r, lead_mode=False)
        p0 = _SpeedProblem(m0, c0, r, lobe_method, steps, sampling)
        la = _log_rho(p0, [a * math.exp(h), a * math.exp(-h)])
        ga = (la[0] - la[1]) / (2 * h)
        if not (np.isfinite(ga) and ga > 0):
            raise ConvergenceError(f"robust_lobes first order: log rho does not increase through the "
                                   f"critical depth {a:g} m at {r:g} rpm (d log rho / d log a = {ga:g})",
                                   iterations=1, residual=float(ga))
        for i in range(n_p):
            lr = []
            for d, c, f_rpm in pert[i]:
                rr = r * f_rpm
                prob = _SpeedProblem(modal_at(d, rr), c, rr, lobe_method, steps, sampling)
                lr.append(_log_rho(prob, [a])[0])
            sens[i, k] = -((lr[0] - lr[1]) / (2 * h)) / ga
        progress(k + 1, rpm.size, label)
    return sens


def robust_lobes(dyn: ModalModel | SpeedDependentFRF | dict, cut: Cut | OrthogonalCut,
                 rpm: ArrayLike | None = None, uncertainty: Uncertainty | None = None,
                 n_samples: int = 256, seed: int | None = 0, executor: Executor | Any | None = None,
                 method: str = "mc", *, lobe_method: str = "auto", depth_max: float | None = None,
                 quantiles: Sequence[float] = DEFAULT_QUANTILES, chunk_size: int | None = None,
                 retries: int = 1, progress: Callable | None = None,
                 **lobe_options: Any) -> RobustLobes:
    """Stability lobes with uncertain inputs: depth quantiles and P(stable) at every speed.

    Parameters
    ----------
    dyn : ModalModel, SpeedDependentFRF or dict
        Tool-point dynamics with modes; a dict ``{preload_n: dynamics}`` (N) is a preload
        family for ``Uncertainty(preload_rel_std=..., preload=...)``.
    cut : Cut or OrthogonalCut
        The milling cut, or 1-DOF orthogonal cutting (closed-form lobes).
    rpm : array_like
        Commanded spindle speeds (rev/min), > 0 (default 200 speeds from 5,000 to 25,000).
    uncertainty : Uncertainty
        The uncertain inputs.
    n_samples : int
        Samples of the sampling engines, >= 10.
    seed : int or None
        Seed of the samples (the same result for the same seed, whatever the executor).
    executor : concurrent.futures.Executor or distributed.Client, optional
        Runs the chunks of samples in parallel (a Dask client: ``Client("tcp://host:8786")``).
    method : {'mc', 'qmc', 'first_order', 'sd', 'fd', 'zoa', 'auto'}
        Monte Carlo, scrambled-Sobol quasi-Monte Carlo, or the first-order (implicit
        differentiation) engine. A lobe method name ('sd', 'fd', 'zoa', 'auto'), as the other
        lobe functions take it, means Monte Carlo with that lobe engine (``lobe_method``).
    lobe_method : {'auto', 'sd', 'fd', 'zoa'}
        Lobe engine of each sample (see :func:`stability.lobes`; ignored for an OrthogonalCut).
    depth_max : float, optional
        Deepest depth examined (m), see :func:`stability.lobes`.
    quantiles : sequence of float
        Quantiles in (0, 1) to report (0.05, 0.5 and 0.95 are always included).
    chunk_size : int, optional
        Samples per task (default: about 8 chunks per worker-equivalent, at most 64 samples).
    retries : int
        Resubmissions of a failed chunk before it is computed in this process, >= 0.
    progress : callable, optional
        ``progress(done, total, label)`` after every chunk (first order: every speed).
    **lobe_options
        Passed on to :func:`stability.lobes` (``rtol_depth``, ``steps``, ``scan_every``, ...).

    Returns
    -------
    RobustLobes

    Examples
    --------
    >>> import tooling
    >>> dyn = ModalModel.uncoupled(x=[(922.0, 0.011, 1.34005e6)])
    >>> rl = robust_lobes(dyn, OrthogonalCut(kf=6e8), rpm=[3000.0, 3100.0],
    ...                   uncertainty=Uncertainty(kf_rel_std=0.1), method="first_order")
    >>> round(rl.probability_stable(3000.0, float(rl.quantiles[0.05][0])), 3)
    0.95
    """
    if not isinstance(cut, (Cut, OrthogonalCut)):
        raise InputError("cut", type(cut).__name__, "a stability.Cut or stability.robust.OrthogonalCut")
    if uncertainty is None:
        uncertainty = Uncertainty()
    if not isinstance(uncertainty, Uncertainty):
        raise InputError("uncertainty", type(uncertainty).__name__, "a stability.Uncertainty")
    if method in ("sd", "fd", "zoa", "auto"):          # a lobe method, as lobes(method=) takes it
        method, lobe_method = "mc", method
    if method not in ENGINES:
        raise InputError("method", method, "one of " + ", ".join(ENGINES) +
                         ", or a lobe method 'sd', 'fd', 'zoa', 'auto' (Monte Carlo with it)")
    if lobe_method not in ("auto", "sd", "fd", "zoa"):
        raise InputError("lobe_method", lobe_method, "'auto', 'sd', 'fd' or 'zoa'")
    if isinstance(cut, OrthogonalCut):
        lobe_method = "orthogonal"
    elif lobe_method == "auto":
        lobe_method = "sd"
    rpm = val.finite_array("rpm", np.linspace(5000.0, 25000.0, 200) if rpm is None else rpm,
                           ndim=1, positive=True, increasing=True)
    n_samples = val.positive_int("n_samples", n_samples, 10)
    if seed is not None:
        seed = val.positive_int("seed", seed, 0)
    retries = val.positive_int("retries", retries, 0)
    qs = sorted({*DEFAULT_QUANTILES, *(val.in_range("quantiles", q, 0.0, 1.0, low_open=True,
                                                       high_open=True) for q in quantiles)})
    if depth_max is not None:
        depth_max = val.positive("depth_max", depth_max)
    family = _is_family(dyn)
    if family:
        if not dyn:
            raise InputError("dyn", "empty dict", "{preload_n: dynamics} with at least one preload")
        if uncertainty.preload is None:
            raise InputError("uncertainty.preload", None, "the nominal preload (N) of the preload family")
        for k in dyn:
            val.positive("dyn preload", k)
    n_modes = _n_modes(dyn)
    params = uncertainty.parameters(n_modes, orthogonal=isinstance(cut, OrthogonalCut), family=family)
    names = tuple(p[0] for p in params)
    preload = uncertainty.preload
    progress = progress if progress is not None else (lambda *a: None)
    ones = np.array([d.center() for *_, d in params])
    d_nom, c_nom, f_nom = _apply(dyn, cut, params, ones, preload)
    a0 = _depths(d_nom, c_nom, rpm * f_nom, lobe_method, depth_max, lobe_options)
    if not params:
        return RobustLobes(rpm, {q: a0.copy() for q in qs}, a0, method, lobe_method, 0, seed, (),
                           log_std=np.zeros(rpm.size), sensitivity=np.zeros((0, rpm.size)))
    corr = uncertainty.correlation_matrix(names)

    if method == "first_order":
        sens = _first_order(dyn, cut, rpm, params, preload, lobe_method, depth_max, lobe_options, a0,
                            progress)
        slope = np.array([d.log_slope() for *_, d in params])
        g = sens * slope[:, None]                      # d log a / d u
        s = np.sqrt(np.maximum(np.einsum("ik,ij,jk->k", g, corr, g), 0.0))
        quant = {q: a0 * np.exp(s * float(ndtri(q))) for q in qs}
        return RobustLobes(rpm, quant, a0, method, lobe_method, 0, seed, names, log_std=s,
                           sensitivity=sens)

    z = _latent(method, n_samples, len(params), corr, seed)
    factors = np.empty_like(z)
    for i, (name, inp, _, d) in enumerate(params):
        factors[:, i] = d.factor(z[:, i])
        bad = np.nonzero(~(factors[:, i] > 0.0))[0]
        if bad.size:
            raise InputError(f"{name} (sample {int(bad[0])})", float(factors[bad[0], i]),
                             "> 0: a normal distribution this wide reaches zero; use 'lognormal'")
    if family:
        pre = preload * factors[:, [i for i, p in enumerate(params) if p[1] == "preload"]]
        keys = np.array(sorted(float(k) for k in dyn))
        if pre.size and (pre.min() < keys[0] * (1 - 1e-12) or pre.max() > keys[-1] * (1 + 1e-12)):
            raise InputError("preload (sampled)", (float(pre.min()), float(pre.max())),
                             f"[{keys[0]:g}, {keys[-1]:g}] N (the preloads of the family; widen it "
                             "or lower preload_rel_std)")
    executor = _check_executor(executor)
    if chunk_size is None:
        chunk_size = int(min(64, max(1, math.ceil(n_samples / 16))))
    chunk_size = val.positive_int("chunk_size", chunk_size, 1)
    samples, factors, lost = _sampling(dyn, cut, rpm, params, factors, preload, lobe_method, depth_max,
                                       lobe_options, executor, chunk_size, retries, progress)
    quant = {q: _quantile(samples, q) for q in qs}
    return RobustLobes(rpm, quant, a0, method, lobe_method, samples.shape[0], seed, names,
                       samples_axial_depth=samples, sample_factors=factors, lost_samples=lost)
