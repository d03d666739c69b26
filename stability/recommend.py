"""Chatter-free speed selection: from stability lobes and machine limits to a ranked table of
spindle speeds and depths of cut.

The process planner's question is "which rpm and which depths give the highest metal removal
rate without chatter, within what the machine and the tool allow?". The answer here:

1. The allowed axial depth at each speed of the lobe grid is the smallest of

   - the stability limit (the lowest critical depth within +-``speed_tolerance`` of that speed,
     so that a small speed error or model error does not push the cut over a steep lobe flank)
     divided by ``MachineLimits.depth_safety_factor``;
   - the depth the spindle's power can drive, and the depth its torque can drive;
   - the largest axial depth allowed (tool flute length, fixture ...).

   The cutting power comes from the mechanistic average tangential force (Altintas,
   Manufacturing Automation, 2nd ed., sec. 2.4 and eq. 2.74 for the average forces): with N teeth
   of radius R, feed per tooth c, axial depth a and immersion angles phi_st..phi_ex, the average
   spindle torque is::

       T = N R a / (2 pi) * [K_tc c (cos phi_st - cos phi_ex) + K_te (phi_ex - phi_st)]

   and the cutting power is P = T Omega (Omega in rad/s). Variable pitch does not change the
   average (the pitch angles sum to 2 pi), nor does the helix.

2. The speed range is split into lobe pockets at the local minima of the allowed stable depth;
   each pocket gives one candidate, its speed of highest removal rate (on a power-limited plateau,
   the speed with the most stability margin). Each candidate is labelled with the limit that
   binds: ``'lobe pocket'``, ``'power-limited'``, ``'torque-limited'``, ``'depth-limited'`` or,
   on a lobe flank at the top speed, ``'speed-limited'``.

3. Each candidate is verified: by the semi-discretization critical depth at its own speed (and at
   the ends of its speed window) when the dynamics are given (the depth is lowered if the check
   asks for it, so the stated margin always holds), and by a time-domain simulation of the cut
   (:func:`stability.simulate`); a candidate that chatters in the simulation is rejected.

4. Candidates are ranked by metal removal rate, then by depth margin.
"""

from __future__ import annotations

import heapq
import math
import warnings
from dataclasses import dataclass, field, replace

import numpy as np

from chatterkit import validation as val
from chatterkit.deprecation import RenamedKeyDict
from chatterkit.errors import ChatterkitWarning, ConvergenceError, InputError
from spindle_dyn.frf.modal_model import ModalModel
from spindle_dyn.frf.speed_dependent import SpeedDependentFRF
from stability.cut import Cut
from stability.directional import mean_torque, removed_area
from stability import process_damping_check as _pd_check
from stability.lobes import critical_depth
from stability.lobes import lobes as _lobes
from stability.results import lobes_axial_depth
from stability.robust import RobustLobes, Uncertainty, robust_lobes
from stability.simulate import simulate as _simulate_cut
from stability.sle import sle_map

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Callable
    from collections.abc import Sequence
    from concurrent.futures import Executor
    from matplotlib.artist import Artist
    from matplotlib.axes import Axes
    from numpy.typing import ArrayLike
    import pandas as pd
    from stability.results import Lobes

REASONS = ("lobe pocket", "power-limited", "torque-limited", "depth-limited", "speed-limited",
           "SLE-limited", "deflection-limited")


def _range(name, value, default):
    if value is None:
        return default
    try:
        lo, hi = value
    except (TypeError, ValueError):
        raise InputError(name, value, "a (min, max) pair in m") from None
    lo = val.non_negative(f"{name}[0]", lo)
    hi = float(hi)
    if math.isnan(hi) or hi <= 0.0:
        raise InputError(f"{name}[1]", value[1], "> 0 (may be inf)")
    if lo > hi:
        raise InputError(name, value, "min <= max")
    return (lo, hi)


@dataclass(frozen=True)
class MachineLimits:
    """What the machine, the spindle and the tool allow.

    Parameters
    ----------
    max_rpm : float
        Highest spindle speed (rev/min), > 0.
    power_w : float, optional
        Rated spindle motor power (W), > 0; ``inf`` for no power limit.
    max_torque_nm : float, optional
        Highest spindle motor torque (N m), > 0 (the constant-torque region of the motor);
        ``inf`` for no torque limit. Ignored when ``torque_curve`` is given.
    torque_curve : sequence of (rpm, torque_nm), optional
        Motor torque available against speed, interpolated linearly (constant beyond the end
        points); speeds strictly increasing, torques > 0.
    min_rpm : float, optional
        Lowest speed to consider (rev/min), >= 0.
    max_cutting_speed : float, optional
        Highest cutting speed at the cutter periphery pi D n / 60 (m/s), > 0 (tool and
        workpiece material limit); ``inf`` for none.
    max_chip_load : float, optional
        Highest feed per tooth (m/tooth), > 0; ``inf`` for none.
    axial_depth_range : (float, float), optional
        Allowed axial depths of cut (m): (min, max). Default (0, inf).
    radial_depth_range : (float, float), optional
        Allowed radial depths of cut (m): (min, max). Default (0, inf).
    depth_safety_factor : float, optional
        The recommended axial depth is at most the stability limit divided by this factor,
        >= 1 (default 1.25, i.e. the stable limit is 25% above the recommended depth).
    spindle_efficiency : float, optional
        Fraction of the motor power and torque that reaches the cut, in (0, 1] (default 0.9).
    max_sle_m : float, optional
        Largest |surface location error| allowed (m), > 0 (finishing tolerance); None for no
        limit. Needs the dynamics in :func:`recommend` (frequency-domain SLE,
        :func:`stability.sle_map`).
    max_deflection_m : float, optional
        Largest tool-point deflection |(x, y)| over the tooth period allowed (m), > 0; None for
        no limit.
    """

    max_rpm: float
    power_w: float = math.inf
    max_torque_nm: float = math.inf
    torque_curve: tuple | None = None
    min_rpm: float = 0.0
    max_cutting_speed: float = math.inf
    max_chip_load: float = math.inf
    axial_depth_range: tuple | None = None
    radial_depth_range: tuple | None = None
    depth_safety_factor: float = 1.25
    spindle_efficiency: float = 0.9
    max_sle_m: float | None = None
    max_deflection_m: float | None = None

    def __post_init__(self):
        s = lambda k, v: object.__setattr__(self, k, v)  # noqa: E731
        s("max_rpm", val.positive("max_rpm", self.max_rpm))
        for name in ("power_w", "max_torque_nm", "max_cutting_speed", "max_chip_load"):
            v = getattr(self, name)
            try:
                fv = float(v)
            except (TypeError, ValueError):
                raise InputError(name, v, "> 0 (inf for no limit)") from None
            if math.isnan(fv) or fv <= 0.0:
                raise InputError(name, v, "> 0 (inf for no limit)")
            s(name, fv)
        s("min_rpm", val.non_negative("min_rpm", self.min_rpm))
        if self.min_rpm >= self.max_rpm:
            raise InputError("min_rpm", self.min_rpm, f"< max_rpm = {self.max_rpm}")
        if self.torque_curve is not None:
            tc = val.finite_array("torque_curve", self.torque_curve, ndim=2)
            if tc.shape[1] != 2 or tc.shape[0] < 1:
                raise InputError("torque_curve", f"array of shape {tc.shape}", "rows of (rpm, torque_nm)")
            val.finite_array("torque_curve rpm", tc[:, 0], ndim=1, non_negative=True, increasing=True)
            val.finite_array("torque_curve torque_nm", tc[:, 1], ndim=1, positive=True)
            s("torque_curve", tuple((float(a), float(b)) for a, b in tc))
        s("axial_depth_range", _range("axial_depth_range", self.axial_depth_range, (0.0, math.inf)))
        s("radial_depth_range", _range("radial_depth_range", self.radial_depth_range, (0.0, math.inf)))
        sf = val.finite("depth_safety_factor", self.depth_safety_factor)
        if sf < 1.0:
            raise InputError("depth_safety_factor", self.depth_safety_factor, ">= 1")
        s("depth_safety_factor", sf)
        s("spindle_efficiency", val.in_range("spindle_efficiency", self.spindle_efficiency, 0.0, 1.0,
                                             low_open=True))
        for name in ("max_sle_m", "max_deflection_m"):
            if getattr(self, name) is not None:
                s(name, val.positive(name, getattr(self, name)))

    # ------------------------------------------------------------------ motor curves
    def motor_torque(self, rpm: ArrayLike) -> np.ndarray:
        """Motor torque available at ``rpm`` (N m): the torque curve (or the constant maximum
        torque) capped by the rated power, T = P / Omega."""
        n = np.asarray(rpm, dtype=float)
        if self.torque_curve is not None:
            tc = np.asarray(self.torque_curve)
            t = np.interp(n, tc[:, 0], tc[:, 1])
        else:
            t = np.full_like(n, self.max_torque_nm)
        omega = 2.0 * np.pi * n / 60.0
        with np.errstate(divide="ignore"):
            t_power = np.where(omega > 0, self.power_w / np.maximum(omega, 1e-300), np.inf)
        return np.minimum(t, t_power)

    def cutting_torque(self, rpm: ArrayLike) -> np.ndarray:
        """Torque available at the cut (N m): efficiency times :meth:`motor_torque`."""
        return self.spindle_efficiency * self.motor_torque(rpm)

    def cutting_power(self, rpm: ArrayLike) -> np.ndarray:
        """Power available at the cut (W): cutting torque times Omega."""
        n = np.asarray(rpm, dtype=float)
        return self.cutting_torque(n) * 2.0 * np.pi * n / 60.0

    def torque_bound(self, rpm: ArrayLike) -> np.ndarray:
        """True where the torque curve, not the rated power, limits the motor."""
        n = np.asarray(rpm, dtype=float)
        if self.torque_curve is not None:
            tc = np.asarray(self.torque_curve)
            t = np.interp(n, tc[:, 0], tc[:, 1])
        else:
            t = np.full_like(n, self.max_torque_nm)
        omega = 2.0 * np.pi * n / 60.0
        return t * omega < self.power_w

    def rpm_cap(self, diameter: float) -> float:
        """Highest usable speed (rev/min) for a cutter of ``diameter`` (m): the smaller of
        ``max_rpm`` and the speed of ``max_cutting_speed`` at the periphery."""
        d = val.positive("diameter", diameter)
        return float(min(self.max_rpm, self.max_cutting_speed * 60.0 / (np.pi * d)))


# ---------------------------------------------------------------------- mechanistic power
def torque_per_depth(cut, feed_per_tooth: float) -> float:
    """Average spindle torque per unit axial depth (N m / m) for a cut.

    Parameters
    ----------
    cut : stability.Cut
        Tool, coefficients and immersion.
    feed_per_tooth : float
        Feed per tooth c (m), > 0.

    Returns
    -------
    float
        T / a = N R / (2 pi) [K_tc c (cos phi_st - cos phi_ex) + K_te (phi_ex - phi_st)]
        (Altintas, Manufacturing Automation, sec. 2.4), in N m per m of axial depth.
    """
    c = val.positive("feed_per_tooth", feed_per_tooth)
    tool, k = cut.tool, cut.coefficients
    st, ex = cut.entry_angle, cut.exit_angle
    return (tool.flutes * tool.radius / (2.0 * np.pi)
            * (k.ktc * c * (np.cos(st) - np.cos(ex)) + k.kte * (ex - st)))


def cutting_power(cut, rpm, axial_depth, feed_per_tooth: float):
    """Average cutting power (W) and spindle torque (N m) of a cut.

    Parameters
    ----------
    cut : stability.Cut
        Tool, coefficients and immersion.
    rpm : float or array_like
        Spindle speed (rev/min), > 0.
    axial_depth : float or array_like
        Axial depth of cut (m), >= 0.
    feed_per_tooth : float
        Feed per tooth (m), > 0.

    Returns
    -------
    power_w, torque_nm : float or ndarray
    """
    if not getattr(cut.tool, "cylindrical", True):
        t = mean_torque(cut, feed_per_tooth, np.maximum(np.asarray(axial_depth, dtype=float), 0.0))
        return t * 2.0 * np.pi * np.asarray(rpm, dtype=float) / 60.0, t
    t = torque_per_depth(cut, feed_per_tooth) * np.asarray(axial_depth, dtype=float)
    return t * 2.0 * np.pi * np.asarray(rpm, dtype=float) / 60.0, t


#: Depth grid of the torque inversion of the general cutters: points per decade, and the range
#: relative to the cutter diameter.
TORQUE_GRID_PER_DECADE = 24
TORQUE_GRID_RANGE = (1e-4, 10.0)


def _depth_for_torque(cut, feed_per_tooth, torque, t_per_a):
    """Axial depth (m) at which the average cutting torque equals ``torque`` (N m).

    A flat end mill: ``torque / t_per_a`` (the torque is proportional to the depth). A general
    cutter (ball-end, bull-nose, indexable): the torque grows faster than linearly on the arc
    of the profile; :func:`stability.directional.mean_torque` on a geometric depth grid
    (``TORQUE_GRID_PER_DECADE`` points per decade between ``TORQUE_GRID_RANGE`` times D) is
    inverted by linear interpolation (the torque increases with the depth); above the grid the
    last slope is extended linearly.
    """
    if getattr(cut.tool, "cylindrical", True):
        return torque / t_per_a
    d = cut.tool.diameter
    lo, hi = TORQUE_GRID_RANGE
    n = int(np.ceil(np.log10(hi / lo) * TORQUE_GRID_PER_DECADE)) + 1
    depths = d * np.geomspace(lo, hi, n)
    if getattr(cut.tool, "max_axial_depth", None) is not None:
        depths = depths[depths <= cut.tool.max_axial_depth]
        depths = np.append(depths, cut.tool.max_axial_depth)
    t = np.concatenate(([0.0], np.atleast_1d(mean_torque(cut, feed_per_tooth, depths))))
    a = np.concatenate(([0.0], depths))
    tq = np.asarray(torque, dtype=float)
    slope = (t[-1] - t[-2]) / (a[-1] - a[-2])
    out = np.where(tq <= t[-1], np.interp(tq, t, a), a[-1] + (tq - t[-1]) / slope)
    return float(out) if out.ndim == 0 else out


def removal_rate_cm3_min(cut, rpm, axial_depth, feed_per_tooth: float):
    """Metal removal rate a_p a_e f_z N n (cm^3/min) for depths in m and speed in rev/min
    (for a general cutter the area of the cut, :func:`stability.directional.removed_area`,
    replaces a_p a_e)."""
    if not getattr(cut.tool, "cylindrical", True):
        # the cross-section of the cut of a ball, corner radius or lead angle is not a_p a_e
        area = removed_area(cut, np.maximum(np.asarray(axial_depth, dtype=float), 0.0))
        return area * feed_per_tooth * cut.tool.flutes * np.asarray(rpm, dtype=float) * 1e6
    return (np.asarray(axial_depth, dtype=float) * cut.radial_depth * feed_per_tooth
            * cut.tool.flutes * np.asarray(rpm, dtype=float)) * 1e6


# ---------------------------------------------------------------------- result
_COLUMNS = ["rank", "rpm", "axial_depth", "radial_depth", "radial_immersion", "feed_per_tooth",
            "feed_mm_min", "mrr_cm3_min", "power_w", "torque_nm", "power_fraction",
            "torque_fraction", "lobe_axial_depth", "depth_margin", "speed_margin_rpm", "reason",
            "cutting_speed_m_min", "check_axial_depth", "time_domain", "chatter_metric"]
#: Columns added when ``max_sle_m`` or ``max_deflection_m`` is set: frequency-domain SLE and
#: deflection at the recommended depth (m).
_SLE_COLUMNS = ("surface_location_error", "deflection")
#: Frame columns of release 0.1 kept after the others until 0.3: old name -> the column it copies.
_OLD_COLUMNS = {"lobe_depth": "lobe_axial_depth", "sd_critical_depth": "check_axial_depth"}


class RecommendationRow(RenamedKeyDict):
    """One operating point of a :class:`Recommendation` (or a rejected candidate), a dict.

    Keys as the columns of :meth:`Recommendation.to_frame`. The keys of release 0.1,
    ``row["lobe_depth"]`` and ``row["sd_critical_depth"]``, still answer, with a
    DeprecationWarning, until 0.3.

    Parameters
    ----------
    *args, **kwargs
        As for :class:`dict`.
    """

    RENAMED_KEYS = {"lobe_depth": "lobe_axial_depth", "sd_critical_depth": "check_axial_depth"}
    OWNER = "Recommendation row"


class RecommendationCurve(RenamedKeyDict):
    """The curves of one radial depth of a :class:`Recommendation`, a dict of arrays.

    Keys ``rpm`` (rev/min), ``lobe_axial_depth`` (critical depth of the lobes, m),
    ``robust_axial_depth`` (the lowest within the speed window, m), ``allowed_axial_depth``
    (after every limit, m; NaN outside the usable speeds), ``mrr_cm3_min`` and ``radial_depth``
    (m). The keys of release 0.1 (``lobe_depth``, ``robust_depth``, ``allowed_depth``) still
    answer, with a DeprecationWarning, until 0.3.

    Parameters
    ----------
    *args, **kwargs
        As for :class:`dict`.
    """

    RENAMED_KEYS = {"lobe_depth": "lobe_axial_depth", "robust_depth": "robust_axial_depth",
                    "allowed_depth": "allowed_axial_depth"}
    OWNER = "Recommendation curve"


def _frame(rows, columns):
    import pandas as pd

    data = {c: [r.get(c, np.nan) for r in rows] for c in columns}
    for old, new in _OLD_COLUMNS.items():
        data[old] = data[new]
    return pd.DataFrame(data, columns=list(columns) + list(_OLD_COLUMNS))


@dataclass(frozen=True)
class Recommendation:
    """Ranked chatter-free operating points.

    Attributes
    ----------
    rows : list of RecommendationRow
        One dict per recommended operating point, best first, keyed as the columns of
        :meth:`to_frame`.
    rejected : list of RecommendationRow
        Candidates dropped, with ``rejected_because`` saying why (for example chatter in the
        time-domain check).
    limits : MachineLimits
        The limits used.
    cuts : list of stability.Cut
        The cut of each radial depth considered.
    simulations : dict
        ``{rank: MillingResult}`` of the time-domain checks of the recommended rows.
    curves : list of RecommendationCurve
        Per radial depth: ``rpm``, ``lobe_axial_depth`` (critical depth, m),
        ``robust_axial_depth`` (the lowest within the speed window, m), ``allowed_axial_depth``
        (all limits, m), ``mrr_cm3_min`` and ``radial_depth`` on the lobe grid, for plotting.
    settings : dict
        The settings used (safety factor, speed tolerance, feed per tooth, methods).
    """

    rows: list
    rejected: list
    limits: MachineLimits
    cuts: list
    simulations: dict = field(default_factory=dict)
    curves: list = field(default_factory=list)
    settings: dict = field(default_factory=dict)

    def __len__(self):
        return len(self.rows)

    @property
    def best(self) -> dict:
        """The top-ranked row."""
        if not self.rows:
            raise InputError("recommendation", "empty", "at least one feasible operating point")
        return self.rows[0]

    @property
    def rpm(self) -> np.ndarray:
        """Recommended speeds (rev/min), best first."""
        return np.array([r["rpm"] for r in self.rows])

    @property
    def axial_depth(self) -> np.ndarray:
        """Recommended axial depths (m), best first."""
        return np.array([r["axial_depth"] for r in self.rows])

    @property
    def radial_depth(self) -> np.ndarray:
        """Recommended radial depths (m), best first."""
        return np.array([r["radial_depth"] for r in self.rows])

    def to_frame(self) -> pd.DataFrame:
        """Ranked table (pandas DataFrame), one row per recommendation.

        Returns
        -------
        pandas.DataFrame
            Columns ``rank``, ``rpm``, ``axial_depth`` (m), ``radial_depth`` (m),
            ``radial_immersion``, ``feed_per_tooth`` (m), ``feed_mm_min``, ``mrr_cm3_min``,
            ``power_w``, ``torque_nm``, ``power_fraction`` and ``torque_fraction`` (of what the
            spindle can give at that speed), ``lobe_axial_depth`` (critical depth of the lobes
            at that speed, m), ``depth_margin`` (smaller of the lobe and check depths over the
            recommended depth), ``speed_margin_rpm`` (how far the speed may drift before the
            recommended depth meets the lobe), ``reason``, ``cutting_speed_m_min``,
            ``check_axial_depth`` (m, the critical depth of the independent check by
            ``settings["verify_method"]``; NaN when not run), ``time_domain`` ('stable' or
            why not run), ``chatter_metric``; with lobes of a cut with process damping
            ``process_damping_gain`` (the largest damped-over-undamped depth ratio in the row's
            speed window) and ``process_damping_flag`` (:mod:`stability.process_damping_check`:
            ``"unbounded"``, ``"gain"``, ``"wavelength"``; a flagged row is ranked as usual but
            named in a ChatterkitWarning); then the columns of release 0.1, deprecated and
            removed in 0.3: ``lobe_depth`` (= ``lobe_axial_depth``) and ``sd_critical_depth``
            (= ``check_axial_depth``).
        """
        return _frame(self.rows, _COLUMNS + self._sle_columns())

    def rejected_frame(self) -> pd.DataFrame:
        """Dropped candidates as a pandas DataFrame.

        Returns
        -------
        pandas.DataFrame
            The columns of :meth:`to_frame` (NaN where a candidate was dropped before they
            were computed) with ``rejected_because`` before the deprecated ones.
        """
        return _frame(self.rejected, _COLUMNS + self._sle_columns() + ["rejected_because"])

    def _sle_columns(self):
        """The SLE and deflection columns (when a limit on them was applied) and the worst feed
        direction (when a contour was given)."""
        extra = list(_SLE_COLUMNS) if self.settings.get("sle_checked") else []
        if self.settings.get("feed_angles_deg") is not None:
            extra.append("worst_feed_angle_deg")
        if self.settings.get("min_probability") is not None:       # recommend(uncertainty=...)
            extra += ["probability_stable", "probability_low"]
        if self.settings.get("process_damping_checked"):           # lobes with process damping
            extra += ["process_damping_gain", "process_damping_flag"]
        return extra

    def plot(self, ax: Axes | None = None) -> list[Artist]:
        """Allowed axial depth against speed with the recommendations marked.

        See :func:`stability.report_plots.plot_recommendation`.

        Parameters
        ----------
        ax : matplotlib Axes, optional
            Created when omitted; pass a lobes plot's axes to overlay.

        Returns
        -------
        list of matplotlib artists
        """
        from stability.report_plots import plot_recommendation

        return plot_recommendation(self, ax=ax)


# ---------------------------------------------------------------------- algorithm
def _lobe_arrays(lobes, depth_cap):
    try:
        rpm = val.finite_array("lobes.rpm", lobes.rpm, ndim=1, positive=True, increasing=True)
        depth, field = lobes_axial_depth(lobes, "lobes", stacklevel=3)   # recommend's caller
    except AttributeError:
        raise InputError("lobes", type(lobes).__name__,
                         "a stability.Lobes result (rpm, axial_depth)") from None
    if depth.ndim != 1 or depth.size != rpm.size:
        raise InputError(field, f"array of shape {depth.shape}", f"shape ({rpm.size},)")
    if np.any(np.isnan(depth)):
        raise InputError(field, "NaN", "finite depths or inf (no instability found)")
    if np.any(depth <= 0):
        raise InputError(field, float(depth.min()), "> 0")
    # no instability found up to the lobe's depth_max: cap at what the lobe says it checked
    dmax = getattr(lobes, "depth_max", None)
    cap = float(dmax) if dmax is not None and np.isfinite(dmax) else depth_cap
    return rpm, np.where(np.isfinite(depth), depth, cap), cap


def _window_min(rpm, depth, tol):
    """Lowest depth within [n (1 - tol), n (1 + tol)] for every n of the grid."""
    if tol == 0.0:
        return depth.copy()
    lo = np.searchsorted(rpm, rpm * (1.0 - tol), side="left")
    hi = np.searchsorted(rpm, rpm * (1.0 + tol), side="right")
    out = np.empty_like(depth)
    for i in range(rpm.size):
        out[i] = depth[lo[i]:max(hi[i], lo[i] + 1)].min()
    return out


def _speed_margin(rpm, depth, i, a):
    """Distance (rev/min) from rpm[i] to the nearest grid speed whose lobe depth is below a."""
    below = np.nonzero(depth < a)[0]
    if below.size == 0:
        return math.inf
    return float(np.min(np.abs(rpm[below] - rpm[i])))


def _pockets(y):
    """Split 0..len(y)-1 at the local minima of y: one (start, end) index range per lobe pocket."""
    n = y.size
    cuts = [0]
    for i in range(1, n - 1):
        if y[i] < y[i - 1] and y[i] <= y[i + 1]:
            cuts.append(i)
    cuts.append(n - 1)
    return [(a, b) for a, b in zip(cuts[:-1], cuts[1:])] if n > 1 else [(0, 0)]


def _dynamics_at(dynamics, rpm):
    """A ModalModel at ``rpm`` from a ModalModel or a SpeedDependentFRF with modal models."""
    if isinstance(dynamics, ModalModel):
        return dynamics
    if isinstance(dynamics, SpeedDependentFRF) and dynamics.modal is not None:
        return dynamics.modal_at(rpm)
    return None


def recommend(lobes: Lobes | Sequence[Lobes], limits: MachineLimits,
              cut: Cut | Sequence[Cut] | None = None, *,
              dynamics: ModalModel | SpeedDependentFRF | None = None,
              feed_per_tooth: float | None = None, n_best: int = 5, speed_tolerance: float = 0.01,
              verify_method: str | None = "auto", simulate: bool = True, revolutions: int = 40,
              steps_per_tooth: int | None = None, executor: Executor | None = None,
              progress: Callable | None = None, feed_angles_deg: Sequence[float] | None = None,
              min_probability: float = 0.95,
              uncertainty: Uncertainty | RobustLobes | Sequence[RobustLobes] | None = None,
              robust_options: dict | None = None) -> Recommendation:
    """Rank chatter-free spindle speeds and depths of cut.

    Parameters
    ----------
    lobes : stability.Lobes or sequence of Lobes
        Stability lobes (``rpm`` in rev/min, ``axial_depth`` the critical axial depth in m;
        ``inf`` where no instability was found up to the lobe's ``depth_max``); any object with
        these two arrays will do (one with ``depth`` instead of ``axial_depth``, as in release
        0.1, is read with a DeprecationWarning). A sequence gives lobes for several radial
        depths, one per entry of ``cut``.
    limits : MachineLimits
        Machine, spindle and tool limits.
    cut : stability.Cut or sequence of Cut
        The cut the lobes were computed for (tool, coefficients, radial depth, direction).
    dynamics : ModalModel or SpeedDependentFRF, optional
        Tool-point dynamics the lobes came from. When given (a modal model, or speed-dependent
        FRFs with modal models), each candidate is checked by the ``verify_method`` critical
        depth and, with ``simulate=True``, by a time-domain simulation.
    feed_per_tooth : float, optional
        Feed per tooth (m); default the smaller of 0.1 mm and ``limits.max_chip_load``. Capped at
        ``limits.max_chip_load``.
    n_best : int, optional
        Number of rows to return, >= 1.
    speed_tolerance : float, optional
        Relative speed window (default 0.01, i.e. +-1%) over which the lobe depth must hold,
        in [0, 0.2].
    verify_method : {'auto', 'sd', 'fd', 'zoa', None}
        Method of the independent critical-depth check at each candidate's speed (default
        'auto', accuracy-controlled: see :func:`stability.lobes`).
    simulate : bool, optional
        Check each candidate by :func:`stability.simulate` (default True; needs modal dynamics).
    revolutions : int, optional
        Revolutions of each time-domain check (default 40).
    steps_per_tooth : int, optional
        Time steps per tooth period of the check (default: :func:`stability.simulate` chooses).
    executor : concurrent.futures.Executor, optional
        Runs the time-domain checks in parallel.
    progress : callable, optional
        ``progress(done, total, label)`` called during the checks.
    feed_angles_deg : sequence of float, optional
        Feed directions of a contour (deg, as ``Cut.feed_angle_deg``); needs ``dynamics``
        (with several cuts, the contour applies to each). The lobes are recomputed in every direction (by the method of the lobes
        given, on their speeds and ``depth_max``) and their lower envelope is used; the SLE and
        deflection limits and the critical-depth check hold in every direction, the
        time-domain check runs in the worst one (column ``worst_feed_angle_deg``: the
        direction of the lowest critical depth at the row's speed).
    min_probability : float, optional
        With ``uncertainty``: the probability of a chatter-free cut every recommended depth
        must reach, in [0.5, 1) (default 0.95). It replaces ``limits.depth_safety_factor``
        (set to 1): the stability depth at each speed is the depth stable with at least this
        probability (the lower 95 % confidence bound of the (1 - p) quantile of the sampled
        critical depth, so the sampling error does not make it optimistic).
    uncertainty : stability.Uncertainty or RobustLobes or sequence of RobustLobes, optional
        The uncertain inputs (then :func:`stability.robust_lobes` runs on the lobes' speeds
        with ``dynamics``), or robust lobes already computed (one per cut). Each row gets
        ``probability_stable`` (at its speed and depth) and ``probability_low`` (the lower end
        of its 95 % sampling interval).
    robust_options : dict, optional
        Keywords of :func:`stability.robust_lobes` when ``uncertainty`` is an Uncertainty
        (default ``method='mc'``, ``n_samples=200``, ``seed=0``, the lobes' method).

    Returns
    -------
    Recommendation
        Ranked rows (``.to_frame()``), rejected candidates, and the curves behind them.

    Examples
    --------
    >>> import numpy as np, stability, tooling
    >>> cut = stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=2),
    ...                     coefficients=tooling.CuttingCoefficients(ktc=6e8, krc=2e8),
    ...                     radial_immersion=0.1)
    >>> class L:  # any object with rpm and axial_depth arrays
    ...     rpm = np.linspace(5000.0, 15000.0, 101); axial_depth = 1e-3 * (2 + np.sin(rpm / 500.0))
    >>> rec = recommend(L(), stability.MachineLimits(max_rpm=12000, power_w=5e3), cut,
    ...                 simulate=False, verify_method=None)
    >>> bool(rec.rpm.max() <= 12000)
    True
    """
    if not isinstance(limits, MachineLimits):
        raise InputError("limits", type(limits).__name__, "a stability.MachineLimits")
    if uncertainty is not None:
        return _recommend_by_probability(
            lobes, limits, cut, min_probability, uncertainty, robust_options,
            dict(dynamics=dynamics, feed_per_tooth=feed_per_tooth, n_best=n_best,
                 speed_tolerance=speed_tolerance, verify_method=verify_method, simulate=simulate,
                 revolutions=revolutions, steps_per_tooth=steps_per_tooth, executor=executor,
                 progress=progress, feed_angles_deg=feed_angles_deg))
    many = isinstance(lobes, (list, tuple))
    lobes_list = list(lobes) if many else [lobes]
    if cut is None:
        raise InputError("cut", None, "the stability.Cut the lobes were computed for")
    cuts = list(cut) if isinstance(cut, (list, tuple)) else [cut]
    if len(cuts) != len(lobes_list):
        raise InputError("cut", f"{len(cuts)} cuts", f"{len(lobes_list)} (one per lobes entry)")
    for i, c in enumerate(cuts):
        if not isinstance(c, Cut):
            raise InputError(f"cut[{i}]", type(c).__name__, "a stability.Cut")
    n_best = val.positive_int("n_best", n_best, 1)
    tol = val.in_range("speed_tolerance", speed_tolerance, 0.0, 0.2)
    if verify_method not in (None, "auto", "sd", "fd", "zoa"):
        raise InputError("verify_method", verify_method, "'auto', 'sd', 'fd', 'zoa' or None")
    revolutions = val.positive_int("revolutions", revolutions, 1)
    if steps_per_tooth is not None:
        steps_per_tooth = val.positive_int("steps_per_tooth", steps_per_tooth, 4)
    if feed_per_tooth is None:
        fz = min(1e-4, limits.max_chip_load)
    else:
        fz = min(val.positive("feed_per_tooth", feed_per_tooth), limits.max_chip_load)
    sf = limits.depth_safety_factor
    a_min, a_max = limits.axial_depth_range
    r_min, r_max = limits.radial_depth_range
    sle_checked = limits.max_sle_m is not None or limits.max_deflection_m is not None
    if sle_checked and dynamics is None:
        raise InputError("dynamics", None, "the tool-point dynamics (a ModalModel or a "
                         "SpeedDependentFRF with modes) when max_sle_m or max_deflection_m is set")

    directions = {c.radial_depth: [c] for c in cuts}
    if feed_angles_deg is not None:
        lobes_list, directions = _contour(lobes_list, cuts, dynamics, feed_angles_deg)

    candidates, rejected, curves = [], [], []
    for lob, c in zip(lobes_list, cuts):
        ae = c.radial_depth
        cap_rpm = limits.rpm_cap(c.tool.diameter)
        depth_cap = a_max * sf if np.isfinite(a_max) else 10.0 * c.tool.diameter
        rpm, depth, cap_depth = _lobe_arrays(lob, depth_cap)
        robust = _window_min(rpm, depth, tol)
        ok = (rpm >= limits.min_rpm) & (rpm <= cap_rpm * (1 + 1e-12))
        t_per_a = torque_per_depth(c, fz)
        a_stab = robust / sf
        a_torque = _depth_for_torque(c, fz, limits.cutting_torque(rpm), t_per_a)
        a_allowed = np.minimum.reduce([a_stab, a_torque, np.full_like(rpm, a_max)])
        a_sle = a_defl = np.full_like(rpm, np.inf)
        if sle_checked:
            pairs = [_sle_depth_limits(dynamics, dc, rpm, ok, a_allowed, fz, limits)
                     for dc in directions[ae]]
            a_sle = np.minimum.reduce([p[0] for p in pairs])
            a_defl = np.minimum.reduce([p[1] for p in pairs])
            a_allowed = np.minimum.reduce([a_allowed, a_sle, a_defl])
        mrr = removal_rate_cm3_min(c, rpm, a_allowed, fz)
        curves.append(RecommendationCurve(
            {"rpm": rpm, "lobe_axial_depth": depth, "robust_axial_depth": robust,
             "allowed_axial_depth": np.where(ok, a_allowed, np.nan),
             "mrr_cm3_min": np.where(ok, mrr, np.nan), "radial_depth": ae}))
        if not (r_min <= ae <= r_max * (1 + 1e-12)):
            rejected.append(RecommendationRow(
                {"rpm": np.nan, "radial_depth": ae,
                 "rejected_because": f"radial depth {ae:g} m outside {limits.radial_depth_range}"}))
            continue
        if not np.any(ok):
            rejected.append(RecommendationRow(
                {"rpm": np.nan, "radial_depth": ae,
                 "rejected_because": f"no lobe speed in [{limits.min_rpm:g}, {cap_rpm:g}] rpm"}))
            continue
        idx_ok = np.nonzero(ok)[0]
        sub = a_stab[idx_ok]
        for lo, hi in _pockets(sub):
            seg = idx_ok[lo:hi + 1]
            m_seg = mrr[seg]
            best = seg[m_seg >= m_seg.max() * (1 - 1e-3)]      # plateau: most stability margin
            best = best[robust[best] >= robust[best].max() * (1 - 1e-9)]
            i = int(best[np.argmax(mrr[best])])
            on_top_flank = (i == int(idx_ok[-1]) and i > 0 and a_stab[i] > a_stab[i - 1] * (1 + 1e-9))
            candidates.append(_evaluate(c, limits, rpm, depth, robust, i, fz, t_per_a,
                                        speed_limited=on_top_flank, depth_cap=cap_depth,
                                        a_sle=float(a_sle[i]), a_defl=float(a_defl[i])))
            if getattr(lob, "process_damping_flag", None) is not None:     # issue 19
                candidates[-1]["process_damping_gain"], candidates[-1]["process_damping_flag"] = \
                    _pd_check.row_flag(lob, float(rpm[i]), tol)

    feasible = []
    for row in candidates:
        if row["axial_depth"] < max(a_min, 1e-9):
            row["rejected_because"] = (f"allowed axial depth {row['axial_depth']:.3g} m below the "
                                       f"minimum {a_min:g} m")
            rejected.append(row)
        else:
            feasible.append(row)
    # de-duplicate near-identical speeds of the same width
    feasible.sort(key=_rank_key)
    unique = []
    for row in feasible:
        if any(abs(row["rpm"] - u["rpm"]) <= 1e-6 * row["rpm"] and row["radial_depth"] == u["radial_depth"]
               for u in unique):
            continue
        unique.append(row)

    cut_of = {c.radial_depth: c for c in cuts}
    # verification by an independent critical depth (lowers the depth if needed)
    shortlist = unique[: max(3 * n_best, n_best + 4)]
    if feed_angles_deg is not None:
        env_of = {c.radial_depth: e for c, e in zip(cuts, lobes_list)}
        for row in shortlist:
            env = env_of[row["radial_depth"]]
            i = int(np.argmin(np.abs(env.rpm - row["rpm"])))
            row["worst_feed_angle_deg"] = float(env.worst_angle[i])
    verifying = dynamics is not None and verify_method is not None
    label = f"{_CHECK_LABEL.get(verify_method, verify_method)} check"
    # critical depths already computed in this call, by (cut, speed): rows of one width whose
    # windows end at the same speed (the top speed) share that check
    verified = {}
    n_checked = [0]

    def check_depth(row):
        """The critical-depth check of one shortlisted row, in every feed direction."""
        if progress:
            progress(n_checked[0], len(shortlist), label)
        n_checked[0] += 1
        checks = []
        for dc in directions[row["radial_depth"]]:
            _verify_depth(row, dynamics, dc, verify_method, sf, tol, limits, fz, verified)
            checks.append(row["check_axial_depth"])
        if len(checks) > 1:
            row["check_axial_depth"] = min(checks)
            row["depth_margin"] = min(row["lobe_axial_depth"], min(checks)) / row["axial_depth"]
            row["worst_feed_angle_deg"] = directions[row["radial_depth"]][
                int(np.argmin(checks))].feed_angle_deg

    def check(row):
        """The critical-depth check (all directions) and the SLE check of one shortlisted row."""
        if verifying:
            check_depth(row)
        k1 = _rank_key(row)
        if sle_checked:
            _check_sle(row, dynamics, directions[row["radial_depth"]], fz, limits)
        return k1, _rank_key(row)

    if LAZY_VERIFICATION:
        order = _CheckedOrder(shortlist, check, sle_checked)
    else:                                   # every shortlisted row checked, then ranked
        if verifying:
            for row in shortlist:
                check_depth(row)
            if progress:
                progress(len(shortlist), len(shortlist), label)
            shortlist.sort(key=_rank_key)
        if sle_checked:
            for row in shortlist:
                _check_sle(row, dynamics, directions[row["radial_depth"]], fz, limits)
            shortlist.sort(key=_rank_key)
        order = shortlist

    rows, sims = [], {}
    if dynamics is not None and simulate:
        def todo():
            for row in order:
                dyn_n = _dynamics_at(dynamics, row["rpm"])
                if dyn_n is None:
                    row["time_domain"] = "not run (no modal model)"
                yield row, dyn_n

        pairs = todo()
        seen, results = _simulate_rows(pairs, cut_of, fz, revolutions, steps_per_tooth, executor,
                                       progress, n_best, len(shortlist))
        for (row, dyn_n), res in _chain_pairs(seen, results, pairs, lambda: len(rows) < n_best):
            if res is None:
                if dyn_n is None:
                    rows.append(row)
                continue
            if bool(res.chatter):
                row["time_domain"] = "chatter"
                row["rejected_because"] = "chatter in the time-domain check"
                rejected.append(row)
                continue
            row["time_domain"] = "stable"
            row["chatter_metric"] = float(getattr(res, "metric", np.nan))
            sims[len(rows) + 1] = res
            rows.append(row)
    else:
        for row in _chain_pairs((), (), order, lambda: len(rows) < n_best):
            row = row[0]
            row["time_domain"] = "not run"
            rows.append(row)
    if verifying and progress and LAZY_VERIFICATION:
        progress(n_checked[0], n_checked[0], label)      # the rows the ranking needed
    for k, row in enumerate(rows):
        row["rank"] = k + 1
    pd_checked = any(getattr(lob, "process_damping_flag", None) is not None for lob in lobes_list)
    _warn_process_damping(rows)
    return Recommendation(rows=rows, rejected=rejected, limits=limits, cuts=cuts, simulations=sims,
                          curves=curves,
                          settings={"feed_per_tooth": fz, "speed_tolerance": tol,
                                    "depth_safety_factor": sf, "verify_method": verify_method,
                                    "simulate": bool(simulate and dynamics is not None),
                                    "revolutions": revolutions, "steps_per_tooth": steps_per_tooth,
                                    "sle_checked": sle_checked,
                                    # shortlisted rows checked (critical depth, SLE) and the
                                    # critical depths computed for them (issue 17)
                                    "rows_checked": n_checked[0] if verifying else None,
                                    "critical_depths": len(verified) if verifying else None,
                                    "process_damping_checked": pd_checked,
                                    "feed_angles_deg": None if feed_angles_deg is None else
                                    [dc.feed_angle_deg for dc in directions[cuts[0].radial_depth]],
                                    # the lobes of every direction, per radial depth (issue 18):
                                    # {radial_depth: (rpm, critical depth (n_directions, n_rpm))}
                                    "contour_lobes": None if feed_angles_deg is None else
                                    {c.radial_depth: (e.rpm, e.per_direction)
                                     for c, e in zip(cuts, lobes_list)}})


def _warn_process_damping(rows):
    """ChatterkitWarning naming the ranked rows whose lobe depth rests on process damping."""
    flagged = [r for r in rows if r.get("process_damping_flag")]
    if flagged:
        text = "; ".join(f"rank {r['rank']} at {r['rpm']:.6g} rpm ({r['process_damping_flag']}, "
                         f"gain {r['process_damping_gain']:.3g})" for r in flagged)
        warnings.warn("recommendation rows whose stability depth rests on the linear process-"
                      f"damping model (confirm by a cutting test before planning on them): {text}",
                      ChatterkitWarning, stacklevel=3)


def _rank_key(row):
    """Removal rate first (to 4 significant digits, so equal power-limited rates tie), then margin."""
    return (-float(f"{row['mrr_cm3_min']:.4g}"), -row["depth_margin"])


def _evaluate(c, limits, rpm, depth, robust, i, fz, t_per_a, speed_limited, depth_cap,
              a_sle=math.inf, a_defl=math.inf):
    n = float(rpm[i])
    a_stab = robust[i] / limits.depth_safety_factor
    a_torque = float(_depth_for_torque(c, fz, limits.cutting_torque(n), t_per_a))
    a_max = limits.axial_depth_range[1]
    options = {"stability": a_stab, "torque": a_torque, "depth": a_max, "sle": a_sle,
               "deflection": a_defl}
    bind = min(options, key=options.get)
    a = float(options[bind])
    if bind in _SLE_REASON:
        reason = _SLE_REASON[bind]
    elif bind == "torque":
        reason = "torque-limited" if bool(limits.torque_bound(n)) else "power-limited"
    elif bind == "depth":
        reason = "depth-limited"
    elif not np.isfinite(depth[i]) or depth[i] >= depth_cap * (1 - 1e-12):
        reason = "depth-limited"          # no instability found up to the lobes' depth_max
    else:
        reason = "speed-limited" if speed_limited else "lobe pocket"
    return _row(c, limits, n, a, fz, float(depth[i]), reason, _speed_margin(rpm, depth, i, a))


def _row(c, limits, n, a, fz, lobe_axial_depth, reason, speed_margin):
    p, t = cutting_power(c, n, a, fz)
    p_av = float(limits.cutting_power(n))
    t_av = float(limits.cutting_torque(n))
    return RecommendationRow({
            "rank": 0, "rpm": n, "axial_depth": a, "radial_depth": c.radial_depth,
            "radial_immersion": c.radial_immersion, "feed_per_tooth": fz,
            "feed_mm_min": fz * c.tool.flutes * n * 1e3,
            "mrr_cm3_min": float(removal_rate_cm3_min(c, n, a, fz)),
            "power_w": float(p), "torque_nm": float(t),
            "power_fraction": float(p) / p_av if np.isfinite(p_av) and p_av > 0 else 0.0,
            "torque_fraction": float(t) / t_av if np.isfinite(t_av) and t_av > 0 else 0.0,
            "lobe_axial_depth": lobe_axial_depth, "depth_margin": lobe_axial_depth / a,
            "speed_margin_rpm": speed_margin,
            "reason": reason, "cutting_speed_m_min": np.pi * c.tool.diameter * n,
            "check_axial_depth": np.nan, "time_domain": "not run", "chatter_metric": np.nan})


#: Reason of a row whose depth the SLE or the deflection limit sets.
_SLE_REASON = {"sle": "SLE-limited", "deflection": "deflection-limited"}
#: Depths per speed at which the SLE and deflection are computed for their depth limit.
SLE_DEPTH_POINTS = 32


def _limit_depth(values, grid, limit):
    """Largest depth with |values| <= limit per row, linear between grid depths (0 at 0).

    ``values`` (n, D) on depths ``grid`` (D,) increasing; inf when the limit holds on the grid.
    """
    v = np.abs(values)
    over = v > limit
    out = np.full(v.shape[0], np.inf)
    for i in np.nonzero(over.any(axis=1))[0]:
        j = int(np.argmax(over[i]))
        a0, v0 = (0.0, 0.0) if j == 0 else (grid[j - 1], v[i, j - 1])
        out[i] = a0 + (grid[j] - a0) * (limit - v0) / (v[i, j] - v0)
    return out


def _sle_depth_limits(dynamics, c, rpm, ok, a_allowed, fz, limits):
    """Depth limits (m) of the SLE and deflection limits at each lobe speed (inf where none)."""
    a_sle = np.full(rpm.shape, np.inf)
    a_defl = np.full(rpm.shape, np.inf)
    idx = np.nonzero(ok & np.isfinite(a_allowed) & (a_allowed > 0))[0]
    if idx.size == 0:
        return a_sle, a_defl
    top = float(np.max(a_allowed[idx]))
    grid = top * np.arange(1, SLE_DEPTH_POINTS + 1) / SLE_DEPTH_POINTS
    m = sle_map(dynamics, c, rpm=rpm[idx], axial_depth=grid, feed_per_tooth=fz)
    if limits.max_sle_m is not None:
        a_sle[idx] = _limit_depth(m.sle, grid, limits.max_sle_m)
    if limits.max_deflection_m is not None:
        a_defl[idx] = _limit_depth(m.deflection, grid, limits.max_deflection_m)
    return a_sle, a_defl


def _check_sle(row, dynamics, dir_cuts, fz, limits, n_iter=8):
    """SLE and deflection at the row's depth (the worst of the directions); the depth lowered
    until both limits hold."""
    c = dir_cuts[0]
    for _ in range(n_iter):
        maps = [sle_map(dynamics, dc, rpm=row["rpm"], axial_depth=row["axial_depth"],
                        feed_per_tooth=fz) for dc in dir_cuts]
        sle = max((float(m.sle[0, 0]) for m in maps), key=abs)
        defl = max(float(m.deflection[0, 0]) for m in maps)
        row["surface_location_error"], row["deflection"] = sle, defl
        ratios = {"SLE-limited": abs(sle) / limits.max_sle_m if limits.max_sle_m else 0.0,
                  "deflection-limited": defl / limits.max_deflection_m if limits.max_deflection_m else 0.0}
        reason = max(ratios, key=ratios.get)
        if ratios[reason] <= 1.0 + 1e-9:
            return
        new = _row(c, limits, row["rpm"], row["axial_depth"] / ratios[reason] * (1 - 1e-6), fz,
                   row["lobe_axial_depth"], reason, row["speed_margin_rpm"])
        for key in ("check_axial_depth",):
            new[key] = row[key]
        row.update(new)
        if np.isfinite(row["check_axial_depth"]):
            row["depth_margin"] = min(row["lobe_axial_depth"], row["check_axial_depth"]) / row["axial_depth"]
    raise ConvergenceError("the SLE / deflection limit was not met by lowering the depth", n_iter,
                           ratios[reason] - 1.0, f"recommend at {row['rpm']:g} rpm")


#: Check the shortlisted rows best first, only as far as the ranking needs (issue 17). False:
#: check every shortlisted row, then rank (the same rows; kept for the equality tests).
LAZY_VERIFICATION = True

#: Progress label of the critical-depth check ('auto' is sd for modal dynamics).
_CHECK_LABEL = {"auto": "sd"}


def _verify_depth(row, dynamics, c, method, sf, tol, limits, fz, memo=None):
    """Independent critical depth at the candidate's speed and the ends of its window.

    ``memo`` (a dict kept by the caller for one ``recommend`` call) holds the critical depths
    already computed, keyed by the cut's identity and the speed: the same check is not run twice.
    """
    n = row["rpm"]
    speeds = [n] if tol == 0.0 else [n * (1 - tol), n, min(n * (1 + tol), _top_rpm(dynamics, n * (1 + tol)))]
    memo = {} if memo is None else memo
    crit = []
    for s in speeds:
        key = (id(c), float(s), method)
        if key not in memo:
            dyn_s = _dynamics_at(dynamics, s)
            d = dyn_s if dyn_s is not None else dynamics
            memo[key] = (c, float(critical_depth(d, c, rpm=s, method=method)))   # c kept: id stays valid
        crit.append(memo[key][1])
    a_crit = min(crit)
    row["check_axial_depth"] = a_crit
    if row["axial_depth"] * sf > a_crit:
        row["axial_depth"] = a_crit / sf
        row["reason"] = "speed-limited" if row["reason"] == "speed-limited" else "lobe pocket"
        new = _row(c, limits, n, row["axial_depth"], fz, row["lobe_axial_depth"], row["reason"],
                   row["speed_margin_rpm"])
        new["check_axial_depth"] = a_crit
        row.update(new)
    row["depth_margin"] = min(row["lobe_axial_depth"], a_crit) / row["axial_depth"]


def _direction_cut(row, cut_of):
    """The cut of a row, turned to its worst feed direction when a contour was given."""
    c = cut_of[row["radial_depth"]]
    if "worst_feed_angle_deg" in row:
        c = c.in_direction(row["worst_feed_angle_deg"])
    return c


def _contour(lobes_list, cuts, dynamics, feed_angles_deg):
    """Lower envelope of the lobes over the feed directions, and the cut of each direction."""
    if dynamics is None:
        raise InputError("dynamics", None, "the tool-point dynamics when feed_angles_deg is given "
                         "(the lobes are recomputed in every direction)")
    angles = val.finite_array("feed_angles_deg", np.atleast_1d(np.asarray(feed_angles_deg, dtype=float)),
                              ndim=1)
    if angles.size == 0:
        raise InputError("feed_angles_deg", "an empty sequence", "at least one direction (deg)")
    envelopes, directions = [], {}
    for lob, c in zip(lobes_list, cuts):            # one envelope per radial depth
        rpm, depth, _ = _lobe_arrays(lob, 10.0 * c.tool.diameter)
        method = getattr(lob, "method", "zoa")
        method = method if method in ("sd", "fd", "zoa") else "zoa"
        depth_max = getattr(lob, "depth_max", None)
        dir_cuts = [c.in_direction(float(a)) for a in angles]
        per = [_lobes(dynamics, dc, rpm=rpm, method=method, depth_max=depth_max).axial_depth
               for dc in dir_cuts]
        envelopes.append(_Envelope(rpm=rpm, axial_depth=np.minimum.reduce(per), depth_max=depth_max,
                                   method=method, worst_angle=angles[np.argmin(np.array(per), axis=0)],
                                   per_direction=np.array(per, dtype=float)))
        directions[c.radial_depth] = dir_cuts
    return envelopes, directions


@dataclass(frozen=True)
class _Envelope:
    """Lower envelope of the lobes of several feed directions (what recommend reads of lobes)."""

    rpm: np.ndarray
    axial_depth: np.ndarray
    depth_max: float | None
    method: str
    worst_angle: np.ndarray
    #: critical depth (m) of each direction, shape (n_directions, n_rpm)
    per_direction: np.ndarray | None = None


def _top_rpm(dynamics, n):
    r = getattr(dynamics, "rpm", None)
    if r is None:
        return n
    return float(np.max(r))


def _simulate_one(dyn, cut, rpm, depth, fz, revolutions, steps_per_tooth):
    return _simulate_cut(dyn, cut, rpm=rpm, axial_depth=depth, feed_per_tooth=fz,
                              revolutions=revolutions, steps_per_tooth=steps_per_tooth)


def _simulate_rows(todo, cut_of, fz, revolutions, steps_per_tooth, executor, progress, n_best,
                   n_total=None):
    """Time-domain checks of the candidates, best first, stopping once n_best are stable.

    ``todo`` is an iterable of (row, modal model or None) in rank order, consumed only as far as
    the checks need. Returns the pairs consumed and the result of each (None: not simulated).
    """
    it = iter(todo)
    seen, jobs = [], []

    def pull(k):                     # consume until k simulable rows are known (or none left)
        while len(jobs) < k:
            try:
                row, dyn = next(it)
            except StopIteration:
                return
            seen.append((row, dyn))
            if dyn is not None:
                jobs.append((len(seen) - 1, row, dyn))

    if n_total is None:
        pull(math.inf)
        n_total = len(jobs)
    total = min(n_total, n_best)
    done = stable = 0
    batch = max(1, n_best)
    pos = 0
    out = {}
    pull(batch)
    while pos < len(jobs) and stable < n_best:
        chunk = jobs[pos:pos + batch]
        pos += batch
        args = [(dyn, _direction_cut(row, cut_of), row["rpm"], row["axial_depth"], fz, revolutions,
                 steps_per_tooth) for _, row, dyn in chunk]
        if executor is None:
            res = []
            for a in args:
                res.append(_simulate_one(*a))
                done += 1
                if progress:
                    progress(done, max(total, done), "time-domain check")
        else:
            futs = [executor.submit(_simulate_one, *a) for a in args]
            res = []
            for f in futs:
                res.append(f.result())
                done += 1
                if progress:
                    progress(done, max(total, done), "time-domain check")
        for (k, _, _), r in zip(chunk, res):
            out[k] = r
            if not bool(r.chatter):
                stable += 1
        batch = max(1, n_best - stable)
        if stable < n_best:
            pull(pos + batch)
    return seen, [out.get(k) for k in range(len(seen))]


def _chain_pairs(seen, results, rest, wanted):
    """The simulated pairs with their results, then the rest of the rank order (not simulated),
    while ``wanted()``: nothing more of the rank order is asked for (checked) once it is False."""
    for item in zip(seen, results):
        if not wanted():
            return
        yield item
    it = iter(rest)
    while wanted():
        try:
            pair = next(it)
        except StopIteration:
            return
        yield pair, None


class _CheckedOrder:
    """The shortlist in its checked rank order, each row checked only when the order needs it.

    The rows come sorted by their unchecked rank key (:func:`_rank_key`, removal rate then depth
    margin). A check (the critical depth, which may lower the depth; then the SLE check) never
    ranks a row higher: the depth only goes down, so the removal rate (to 4 digits) does too,
    and at an equal rate the margin min(lobe depth, check depth) / depth does not grow with
    the critical-depth check. The SLE check can grow the margin at an equal 4-digit rate, so with
    it only the removal rate bounds an unchecked row. The exhaustive order is the stable sort by
    the key after the critical-depth check, then by the key after the SLE check, i.e. by (final
    key, key after the critical-depth check, shortlist position). The best checked row is final
    once it ranks before the bound of the first unchecked row (which bounds all the others,
    being first in the unchecked order); otherwise that row is checked next.

    Parameters
    ----------
    rows : list of RecommendationRow
        The shortlist, sorted by the unchecked rank key.
    check : callable
        ``check(row) -> (key after the critical-depth check, final key)``; updates the row.
    sle_checked : bool
        Whether ``check`` includes the SLE check (then only the removal rate bounds).
    """

    def __init__(self, rows, check, sle_checked):
        self._rows = list(rows)
        self._check = check
        self._sle = sle_checked
        self._next = 0               # first unchecked row
        self._heap = []              # (final key, key after the depth check, position)
        self._out = []

    def __len__(self):
        return len(self._rows)

    def _bound(self, pos):
        k0 = _rank_key(self._rows[pos])
        if self._sle:
            b = (k0[0], -math.inf)
            return (b, b, pos)
        return (k0, k0, pos)

    def _emit(self):
        """Append the next row of the checked order to ``_out``; False when none is left."""
        while True:
            if self._heap and (self._next >= len(self._rows) or self._heap[0] < self._bound(self._next)):
                self._out.append(self._rows[heapq.heappop(self._heap)[2]])
                return True
            if self._next >= len(self._rows):
                return False
            k1, k2 = self._check(self._rows[self._next])
            heapq.heappush(self._heap, (k2, k1, self._next))
            self._next += 1

    def __iter__(self):
        k = 0
        while k < len(self._out) or self._emit():
            yield self._out[k]
            k += 1


# =============================================================================== by probability (issue 20)
@dataclass(frozen=True)
class _ProbabilityLobes:
    """The depth stable with a given probability, in the shape :func:`recommend` reads."""

    rpm: np.ndarray
    axial_depth: np.ndarray


def _recommend_by_probability(lobes, limits, cut, min_probability, uncertainty, robust_options, kwargs):
    """:func:`recommend` on the depths stable with ``min_probability`` instead of the lobes
    divided by the blanket safety factor; every row annotated with its probability."""
    p_min = val.in_range("min_probability", min_probability, 0.5, 1.0, high_open=True)
    if kwargs["feed_angles_deg"] is not None:
        raise InputError("feed_angles_deg", kwargs["feed_angles_deg"],
                         "None with uncertainty (robust lobes are computed in the cut's own direction)")
    lobes_list = list(lobes) if isinstance(lobes, (list, tuple)) else [lobes]
    cuts = list(cut) if isinstance(cut, (list, tuple)) else [cut]
    if cut is None or len(cuts) != len(lobes_list):
        raise InputError("cut", None if cut is None else f"{len(cuts)} cuts",
                         f"{len(lobes_list)} stability.Cut (one per lobes entry)")
    if isinstance(uncertainty, Uncertainty):
        if kwargs["dynamics"] is None:
            raise InputError("dynamics", None, "the tool-point dynamics, to propagate the uncertainty")
        opts = {"method": "mc", "n_samples": 200, "seed": 0}
        opts.update(robust_options or {})
        robust = []
        for lob, c in zip(lobes_list, cuts):
            o = dict(opts)
            o.setdefault("lobe_method", getattr(lob, "method", "auto") if getattr(lob, "method", "auto")
                         in ("sd", "fd", "zoa") else "auto")
            o.setdefault("depth_max", getattr(lob, "depth_max", None))
            o.setdefault("executor", kwargs["executor"])
            o.setdefault("progress", kwargs["progress"])
            robust.append(robust_lobes(kwargs["dynamics"], c, rpm=np.asarray(lob.rpm, dtype=float),
                                       uncertainty=uncertainty, **o))
    else:
        robust = list(uncertainty) if isinstance(uncertainty, (list, tuple)) else [uncertainty]
        if not all(isinstance(r, RobustLobes) for r in robust) or len(robust) != len(lobes_list):
            raise InputError("uncertainty", type(uncertainty).__name__,
                             f"a stability.Uncertainty, or {len(lobes_list)} RobustLobes (one per cut)")
    prob_lobes = [_ProbabilityLobes(r.rpm, np.minimum(r.depth_at_probability(p_min), r.nominal_axial_depth))
                  for r in robust]
    limits1 = replace(limits, depth_safety_factor=1.0)
    rec = recommend(prob_lobes if len(prob_lobes) > 1 else prob_lobes[0], limits1,
                    cuts if len(cuts) > 1 else cuts[0], **kwargs)
    by_ae = {c.radial_depth: r for c, r in zip(cuts, robust)}
    for row in list(rec.rows) + list(rec.rejected):
        r = by_ae.get(row.get("radial_depth"))
        a, n = row.get("axial_depth"), row.get("rpm")
        if r is None or a is None or n is None or not (np.isfinite(a) and np.isfinite(n)) or a <= 0:
            continue
        if r.rpm[0] <= n <= r.rpm[-1]:
            row["probability_stable"] = r.probability_stable(n, a)
            row["probability_low"] = r.probability_interval(n, a)[0]
    rec.settings.update({"min_probability": p_min, "uncertainty_method": robust[0].method,
                         "uncertainty_samples": robust[0].n_samples,
                         "uncertain_parameters": list(robust[0].parameter_names),
                         "depth_safety_factor": 1.0})
    return rec
