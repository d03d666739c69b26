"""Analyses of a :class:`spindle_dyn.Spindle`: nonlinear statics at an operating point, and
the sweeps built on it (speed-dependent tool-point FRFs, Campbell diagram, stiffness maps).

The static solution follows MODEL.md sec. 5: start from the axial-only preload solution
(each bearing's axial deflection under its share of the preload, from the bearing's own inverse
solution), converge the preload state by Newton-Raphson, then add the external (cutting) loads
with load stepping. A previous operating point (the previous speed of a sweep) is a warm start.
"""

from __future__ import annotations

import warnings

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from chatterkit import validation as val
from chatterkit.errors import ChatterkitWarning, ConvergenceError, InputError
from spindle_dyn.frf.speed_dependent import SpeedDependentFRF
from spindle_dyn.rotor.campbell import CampbellResult, track
from spindle_dyn.rotor.modal import BASIS_SHIFT, _m_orthonormaliser, undamped_basis, warm_basis
from spindle_dyn.solvers import ContinuationReport, continuation
from spindle_dyn.spindle.description import SpringPreload
from spindle_dyn.spindle.operating_point import LinearSpindle, OperatingPoint
from spindle_dyn.spindle.statics import solve_at, solve_static
from spindle_dyn.spindle.tool_point import PointModes, point_modes, tool_point_models

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from numpy.typing import ArrayLike
    from spindle_dyn.spindle.description import Spindle

__all__ = ["operating_point", "speed_frf", "campbell", "campbell_at", "stiffness_map",
           "speed_point_modes"]


def _loads_vector(model, loads):
    F = np.zeros(model.n_dof)
    clean = {}
    if loads is None:
        return F, clean
    if not isinstance(loads, dict):
        raise InputError("loads", loads, "a dict point name -> (Fx, Fy, Fz[, My, Mz]) in N, N m")
    for name, value in loads.items():
        dofs = model.point_dofs(name)
        v = val.finite_array(f"loads[{name!r}]", value, ndim=1)
        if v.size not in (3, 5):
            raise InputError(f"loads[{name!r}]", tuple(v), "(Fx, Fy, Fz) N or (Fx, Fy, Fz, My, Mz)")
        F[dofs[:v.size]] += v
        clean[name] = tuple(float(a) for a in v)
    return F, clean


def _preload_vector(model, force, offset_force=None):
    """Constant forces of the preload mechanism (N)."""
    F = np.zeros(model.n_dof)
    i_s, i_h = model.preload_dofs
    f = model.preload_sign * force if offset_force is None else offset_force
    F[i_s] += f
    F[i_h] -= f
    return F


def _axial_guess(model, preload, rpm, switches):
    """Displacements that carry the preload axially, bearing by bearing (housing at rest)."""
    q = np.zeros(model.n_dof)
    sp_ = model.spindle
    per_set = {}
    for s in sp_.bearing_sets:
        b = s.bearing
        share = preload / s.n_bearings
        st = b.axial_displacement(share, rpm if switches.bearing_speed else 0.0,
                                  gyroscopic=bool(switches.bearing_gyroscopic),
                                  centrifugal=bool(switches.bearing_centrifugal))
        dx = float(np.asarray(st.displacement)[0])
        per_set[s.name] = (s, dx)
    # shaft axial motion from the housing sets, sleeve from the shaft
    shaft_u = 0.0
    housing_sets = [v for v in per_set.values() if v[0].outer == "housing"]
    if housing_sets:
        s, dx = housing_sets[0]
        shaft_u = s.direction * dx
    asm = model.assembly
    shaft_nodes = asm.meshes[0].nodes
    q[5 * shaft_nodes] = shaft_u
    for s, dx in per_set.values():
        if s.outer == "sleeve":
            sl_nodes = asm.meshes[asm.beam_index("sleeve")].nodes
            q[5 * sl_nodes] = shaft_u - s.direction * dx
    return q


class _Problem:
    """The static problem at one speed, preload and load set: fun(q, lam) for the solver.

    The tangent ``K0 + K_bearings`` is assembled into a fixed sparsity pattern (the union of
    the linear part's and the bearing blocks'), built at the first evaluation: only the
    bearings' 10 x 10 blocks change between evaluations. The last evaluation is kept, so that
    the state at the solution (where the Newton iteration stopped) is not evaluated again.
    """

    def __init__(self, model, rpm, preload, F_ext, switches, rigid_offset=None):
        self.model = model
        self.rpm = rpm
        self.switches = switches
        self.K0 = model.linear_stiffness(rpm, switches)
        self.F_pre = _preload_vector(model, preload, rigid_offset)
        self.F_ext = F_ext
        self.guesses = None
        self.states = None
        self.good_tol = None           # residual (N) below which an evaluation is recorded
        self.good = None               # (lam, states) of the last such evaluation
        self.last = None               # (q, lam, R, K) of the last evaluation
        self._pattern = None

    def _tangent(self, states):
        """``K0 + K_bearings`` (CSR) in the fixed pattern; same values as the sparse sum."""
        m = self.model
        vals = np.concatenate([np.asarray(st.stiffness_full, dtype=float).ravel()
                               for st in states])
        if self._pattern is None:
            K0 = self.K0.tocsr()
            K0.sum_duplicates()
            n = m.n_dof
            r0 = np.repeat(np.arange(n), np.diff(K0.indptr))
            keys0 = r0.astype(np.int64) * n + K0.indices
            keysb = m._brg_rows.astype(np.int64) * n + m._brg_cols
            keys = np.union1d(keys0, keysb)                  # sorted: CSR order
            rows, cols = keys // n, keys % n
            indptr = np.concatenate(([0], np.cumsum(np.bincount(rows, minlength=n))))
            base = np.zeros(keys.size)
            base[np.searchsorted(keys, keys0)] = K0.data
            self._pattern = (indptr, cols.astype(np.int32), base,
                             np.searchsorted(keys, keysb), keys.size)
        indptr, indices, base, posb, nnz = self._pattern
        data = base + np.bincount(posb, weights=vals, minlength=nnz)
        return sp.csr_matrix((data, indices, indptr), shape=self.K0.shape)

    def __call__(self, q, lam):
        F = self.F_pre + lam * self.F_ext
        R, _, states = self.model.residual(q, self.K0, F, self.rpm, self.switches,
                                           guesses=self.guesses, tangent=False)
        K = self._tangent(states)
        self.states = states
        self.guesses = states          # warm-start the ball equilibria of the next evaluation
        self.last = (np.array(q, dtype=float), lam, R, K)
        if self.good_tol is not None and float(np.max(np.abs(R))) <= self.good_tol:
            self.good = (lam, states)  # the last (nearly) converged state, for error messages
        return R, K

    def settle(self, q, lam):
        """Ball states (``self.states``) and tangent at the solution ``q``: the last evaluation
        when it was at ``q`` (a Newton solve that converged stops there), else a new one."""
        last = self.last
        if last is None or last[1] != lam or not np.array_equal(last[0], q):
            self(q, lam)
        return self.last[3]


def _solve(model, rpm, preload, F_ext, switches, q0, tol, rigid_offset=None, cold=True,
           guess_states=None):
    """Static solution; falls back to a continuation in speed when the load path folds.

    At high speed and low preload the equilibrium path of the load stepping (preload state
    first, then the external loads scaled by ``lam`` at the target speed) can reach a limit
    point: the smallest eigenvalue of the tangent goes through zero at some ``lam < 1`` (the
    centrifugal softening of the balls and of the shaft, seed eq. 20, almost cancels the
    bearing stiffness), and no load increment however small can pass it. The equilibrium
    at the full load then lies on another branch, which is reached from standstill: full
    loads at 0 rev/min (stiff bearings, no spin softening), then the speed raised step by step
    with warm starts (:func:`_speed_path`).
    """
    try:
        out = _solve_at_speed(model, rpm, preload, F_ext, switches, q0, tol, rigid_offset,
                              cold, guess_states)
    except ConvergenceError as first:
        if rpm <= 0.0 or not np.any(F_ext):
            raise _name_separated(first, model, rpm, preload) from None
        try:
            return _speed_path(model, rpm, preload, F_ext, switches, tol, rigid_offset)
        except ConvergenceError as second:
            err = ConvergenceError(
                "Newton-Raphson static solution failed along the load path and along the "
                "speed path", second.iterations, second.residual,
                where=f"{first.where}; speed path: {second.where}")
            err.states = getattr(second, "states", None) or getattr(first, "states", None)
            raise _name_separated(err, model, rpm, preload) from None
    if rpm > 0.0 and np.any(F_ext) and _bearing_problems(model, out[1].states):
        # the load path landed on a separated state (a bearing unloaded, or balls leaning on
        # the separation band): the speed path may reach the loaded branch
        try:
            alt = _speed_path(model, rpm, preload, F_ext, switches, tol, rigid_offset)
        except ConvergenceError:
            return out
        if not _bearing_problems(model, alt[1].states):
            return alt
    return out


def _bearing_problems(model, states):
    """``(label, what)`` of the bearings whose state is separated or leans on the separation band.

    A bearing is *separated* when no ball carries load at its inner contact
    (``BearingState.separated``: the preload is lost, the bearing has no stiffness); balls
    loaded at negative contact angles lie in the regularisation band of the separation model
    (``BearingState.reverse_thrust``): an equilibrium that needs them is not physical.
    """
    out = []
    for b, st in zip(model.bearings, states):
        bad = st.reverse_thrust_balls
        if bad.size:
            ai = np.degrees(st.alpha_inner[bad].min())
            ao = np.degrees(st.alpha_outer[bad].min())
            out.append((b.label, f"{bad.size} balls pulled past the groove bottom (reverse thrust; "
                                 f"most negative alpha_inner = {ai:.2f} deg, alpha_outer = "
                                 f"{ao:.2f} deg)"))
        elif st.separated:
            out.append((b.label, "separated (no ball in contact with the inner ring)"))
    return out


_REMEDY = ("raise the preload, reduce the pulling axial load or the speed (the centrifugal "
           "force unloads the inner contacts)")


def _name_separated(err, model, rpm, preload):
    """``err``, or a ConvergenceError naming the bearings that separate where the path ends.

    ``err.states`` are the ball states of the last (nearly) converged evaluation; a bearing
    is named when it is separated or leans on the separation band there, or when its axial
    load in its own direction has fallen below 1 % of the preload (the path ends where it
    separates: past it no equilibrium exists).
    """
    states = getattr(err, "states", None)
    if not states:
        return err
    problems = _bearing_problems(model, states)
    if not problems:
        for b, st in zip(model.bearings, states):
            axial = float(b.direction * st.loads[0])
            if axial < 0.01 * preload:
                problems.append((b.label, f"unloads (axial load {axial:.3g} N in its own "
                                          f"direction)"))
    if not problems:
        return err
    names = ", ".join(f"'{label}' {what}" for label, what in problems)
    lam = getattr(err, "load_factor", None)
    at = f" at load factor {lam:.4g}" if lam is not None else ""
    base = str(err).split(" (iterations=")[0]
    new = ConvergenceError(f"{base}: no physical equilibrium, the rings separate{at}: bearing "
                           f"{names}; {_REMEDY}", err.iterations, err.residual,
                           where=f"{err.where}, bearing '{problems[0][0]}'")
    new.states = states
    return new


def _describe_speed_step(n, rpm_from, rpm_to):
    return f"speed step {n} ({rpm_from:.6g} -> {rpm_to:.6g} rev/min)"


def _speed_path(model, rpm, preload, F_ext, switches, tol, rigid_offset, min_step=1.0 / 256):
    """Full loads at standstill, then the speed raised to ``rpm`` with warm starts.

    Each speed increment is a Newton solve of the full problem from the previous speed's
    equilibrium and ball states; a failed increment is halved (down to ``min_step`` of
    ``rpm``), a successful one doubled (:func:`spindle_dyn.solvers.continuation`, first
    increment ``rpm / 4``).
    """

    q, prob, rep = _solve_at_speed(model, 0.0, preload, F_ext, switches,
                                   _axial_guess(model, preload, 0.0, switches), tol,
                                   rigid_offset, True, None)
    scale = max(preload, float(np.max(np.abs(F_ext))), 1.0)
    solved = [prob]          # the problem at the last accepted speed, with its ball states

    def at_speed(q, speed):
        nxt = _Problem(model, speed, preload, F_ext, switches, rigid_offset)
        nxt.guesses = list(solved[0].states)
        qn, step = solve_at(nxt, q, 1.0, scale=scale, tol=tol, max_iter=40)
        if step.converged:
            nxt.settle(qn, 1.0)     # ball states at the solution
            solved[0] = nxt
        return qn, step

    q, path = continuation(at_speed, q, 0.0, rpm, first_step=0.25, min_step=min_step,
                           message="Newton-Raphson static solution failed",
                           where=f"spindle operating point at {rpm:g} rev/min, preload {preload:g} N",
                           describe=_describe_speed_step)
    # the history records the load factor of each accepted step: 1 along the speed path
    report = ContinuationReport(iterations=rep.iterations + path.iterations,
                                steps=rep.steps + path.steps, residual=path.residual,
                                history=rep.history + tuple((1.0, its, res) for _, its, res in path.history),
                                rejected=rep.rejected + path.rejected)
    return q, solved[0], report


def _one_step(lam, step):
    """The report of a static solution that took one Newton solve at load factor ``lam``."""
    return ContinuationReport(iterations=step.iterations, steps=1, residual=step.residual,
                              history=((lam, step.iterations, step.residual),))


def _solve_at_speed(model, rpm, preload, F_ext, switches, q0, tol, rigid_offset=None,
                    cold=True, guess_states=None):
    holder = []
    try:
        return _solve_at_speed_inner(model, rpm, preload, F_ext, switches, q0, tol, rigid_offset,
                                     cold, guess_states, holder)
    except ConvergenceError as err:
        # the ball states of the last iterate, to name a separated bearing in the message
        if holder and holder[-1].good is not None and not getattr(err, "states", None):
            err.load_factor, err.states = holder[-1].good
        raise


def _solve_at_speed_inner(model, rpm, preload, F_ext, switches, q0, tol, rigid_offset, cold,
                          guess_states, holder):
    scale = max(preload, float(np.max(np.abs(F_ext))) if F_ext.size else 0.0, 1.0)
    prob = _Problem(model, rpm, preload, F_ext, switches, rigid_offset)
    prob.good_tol = 1e3 * tol * scale
    holder.append(prob)
    if guess_states is not None:
        prob.guesses = list(guess_states)
    where = f"spindle operating point at {rpm:g} rev/min, preload {preload:g} N"
    if cold:
        # converge the preload state first (lam = 0), then step the external loads
        q0, step = solve_at(prob, q0, 0.0, scale=scale, tol=tol, max_iter=60)
        if not step.converged:
            raise ConvergenceError("Newton-Raphson preload solution failed", step.iterations,
                                   step.residual, where=where + ", load step 0 (preload only), "
                                   f"iteration {step.iterations}")
        if not np.any(F_ext):
            prob.settle(q0, 0.0)        # states at the solution
            return q0, prob, _one_step(0.0, step)
        q, report = solve_static(prob, q0, scale=scale, tol=tol, first_step=1.0, where=where)
    else:
        # warm start: the full problem at once, stepping only if needed
        q, step = solve_at(prob, q0, 1.0, scale=scale, tol=tol, max_iter=40)
        if not step.converged:
            return _solve_at_speed_inner(model, rpm, preload, F_ext, switches,
                                         _axial_guess(model, preload, rpm, switches), tol,
                                         rigid_offset, True, None, holder)
        report = _one_step(1.0, step)
    prob.settle(q, 1.0)         # states at the solution
    return q, prob, report


def operating_point(spindle, rpm=0.0, preload=900.0, loads=None, guess=None, tol=1e-9, *,
                    thermal=False, ambient_c=20.0, thermal_settings=None,
                    thermal_interference=0.0):
    """Nonlinear static equilibrium of a spindle at a speed, preload and load set.

    Parameters
    ----------
    spindle : Spindle
        The spindle description.
    rpm : float
        Spindle speed (rev/min), >= 0.
    preload : float
        Preload force (N), > 0: the constant spring or hydraulic force on the sleeve, or for
        a rigid preload the force it gives at standstill without external load.
    loads : dict, optional
        ``{"tool_tip": (Fx, Fy, Fz)}`` (N) or ``(Fx, Fy, Fz, My, Mz)`` at named points.
    guess : OperatingPoint, optional
        Warm start (for example the previous speed of a sweep).
    tol : float
        Relative residual tolerance (residual / max(preload, load)).
    thermal : bool
        True: the warm steady state at this speed (:func:`spindle_dyn.spindle.thermal.thermal_state`):
        the bearings' friction heat, the temperatures, and the preload the thermal expansion
        gives (rising for a rigid preload, unchanged for a constant-force spring). The result's
        ``.thermal`` holds the :class:`~spindle_dyn.spindle.thermal.ThermalState`.
    ambient_c : float
        Ambient temperature (C), with ``thermal=True``.
    thermal_settings : ThermalSettings, optional
        Parameters of the thermal model, with ``thermal=True``.
    thermal_interference : float
        Closure of the preloaded bearing loop by thermal expansion (m, > 0 tightens): shifts
        the free length of the preload mechanism (rigid lock or spring) by this much. The
        thermal model sets it; 0 is the cold spindle.

    Returns
    -------
    OperatingPoint

    Raises
    ------
    ConvergenceError
        With the load step, iteration and residual, when Newton-Raphson fails; also when
        the converged state has a separated angular-contact bearing (no ball loaded at the
        inner contact, ``BearingState.separated``, or balls pulled past the groove bottom,
        ``BearingState.reverse_thrust``) on both the load path and the speed path: no
        physical equilibrium (e.g. the shaft pulled out harder than the preload holds it).
        The message names the bearing and what to change.

    Warns
    -----
    ChatterkitWarning
        When a contact ellipse is truncated by a land (``min_truncation_margin < 0`` in
        :attr:`OperatingPoint.bearings`) or the largest contact pressure exceeds the bearing's
        ``contact_pressure_limit`` (4.2 GPa by default).

    Notes
    -----
    Path: preload state at ``rpm``, then the loads stepped. At high speed and low preload that
    load path can fold (a limit point: the smallest tangent eigenvalue goes through zero) before
    the full load; the solution is then taken along the speed path instead (full loads at
    standstill, speed raised with warm starts). Where the model has two stable equilibria for
    the same speed and loads (below such a fold), the load path's one is returned; a warm
    ``guess`` follows the guess's branch.
    """

    if thermal:
        from spindle_dyn.spindle.thermal import thermal_operating_point

        return thermal_operating_point(spindle, rpm, preload, loads=loads, ambient_c=ambient_c,
                                       settings=thermal_settings, guess=guess)
    rpm = spindle.check_rpm(rpm)
    preload = val.positive("preload", preload)
    tol = val.positive("tol", tol)
    thermal_interference = val.finite("thermal_interference", thermal_interference)
    model = spindle.model()
    F_ext, clean = _loads_vector(model, loads)
    sw = spindle.switches
    rigid_offset = None
    if model.rigid:
        rigid_offset = _rigid_offset_force(spindle, model, preload)
    if thermal_interference != 0.0:
        # the closure shifts the free length of the lock or spring by thermal_interference
        k_ax = spindle.preload.lock_stiffness if model.rigid else spindle.preload.stiffness
        base = rigid_offset if rigid_offset is not None else model.preload_sign * preload
        rigid_offset = base + model.preload_sign * k_ax * thermal_interference
    if guess is not None and getattr(guess, "model", None) is model:
        q0, cold, gs = guess.q.copy(), False, guess.states
    else:
        q0, cold, gs = _axial_guess(model, preload, rpm, sw), True, None
    q, prob, report = _solve(model, rpm, preload, F_ext, sw, q0, tol, rigid_offset, cold, gs)
    _check_reverse_thrust(model, prob.states, report, rpm, preload)
    op = OperatingPoint(spindle=spindle, model=model, rpm=rpm, preload=preload, loads=clean,
                        q=q, states=list(prob.states), K0=prob.K0,
                        F=prob.F_pre + prob.F_ext, report=report)
    # the tangent at the solution, from the evaluation that gave the states (op.tangent would
    # evaluate it again)
    op._cache["tangent"] = prob.settle(q, prob.last[1] if prob.last is not None else 1.0)
    return op


def _check_reverse_thrust(model, states, report, rpm, preload):
    """ConvergenceError when a converged state has a separated bearing; warnings at the limits.

    Raises when a bearing is separated (no ball loaded at its inner contact: the preload is
    lost) or leans on the separation band (balls loaded past the groove bottom, which a real
    angular-contact bearing cannot do): no physical equilibrium for the planner to use, for
    example the shaft pulled out harder than the preload holds it. Warns
    (:class:`chatterkit.errors.ChatterkitWarning`) when a contact ellipse is truncated by a
    land (``BearingState.min_truncation_margin < 0``) or the largest contact pressure exceeds
    the bearing's ``contact_pressure_limit``. Applied to the final result of whichever
    solution path converged.
    """
    problems = _bearing_problems(model, states)
    if problems:
        label, what = problems[0]
        raise ConvergenceError(
            f"no physical equilibrium: bearing '{label}' {what}; {_REMEDY}",
            report.iterations, report.residual,
            where=f"spindle operating point at {rpm:g} rev/min, preload {preload:g} N, "
                  f"bearing '{label}' (separation model: no reverse thrust past the groove "
                  f"bottom of a one-sided raceway)")
    for b, st in zip(model.bearings, states):
        margin = st.min_truncation_margin
        if margin < 0.0:
            est = " (estimated lands)" if any(st.bearing.lands_estimated) else ""
            warnings.warn(
                f"bearing '{b.label}' at {rpm:g} rev/min, preload {preload:g} N: contact ellipse "
                f"truncated by the land{est}, margin {margin * 1e6:.1f} um (edge loading); reduce "
                f"the preload or the axial load, or use a bearing with higher shoulders",
                ChatterkitWarning, stacklevel=3)
        p = st.max_contact_pressure
        limit = st.bearing.contact_pressure_limit
        if p > limit:
            warnings.warn(
                f"bearing '{b.label}' at {rpm:g} rev/min, preload {preload:g} N: largest contact "
                f"pressure {p / 1e9:.2f} GPa exceeds the limit {limit / 1e9:.2f} GPa "
                f"(contact_pressure_limit; ISO 76 static rating stress 4.2 GPa); reduce the "
                f"preload or the loads", ChatterkitWarning, stacklevel=3)


def _rigid_offset_force(spindle, model, preload):
    """Constant lock force k_lock u0 that gives ``preload`` at standstill (rigid preload)."""
    cache = model.__dict__.setdefault("_rigid_cache", {})
    if preload in cache:
        return cache[preload]
    from dataclasses import replace


    k_lock = spindle.preload.lock_stiffness
    hyd = replace(spindle, preload=SpringPreload(0.0))
    op = operating_point(hyd, rpm=0.0, preload=preload)
    i_s, i_h = model.preload_dofs
    d0 = op.q[i_s] - op.q[i_h]
    # lock force on the sleeve k (u0 - d) must equal the hydraulic force at d = d0
    f0 = k_lock * d0 + model.preload_sign * preload
    cache[preload] = f0
    return f0


# ---------------------------------------------------------------------------- sweeps
def _check_rpms(spindle, rpm):
    r = val.finite_array("rpm", rpm, ndim=1, non_negative=True, increasing=True)
    if r.size == 0:
        raise InputError("rpm", "empty", "at least one speed (rev/min)")
    for v in r:
        spindle.check_rpm(v)
    return r


class _Guess:
    """A warm start for :func:`operating_point`: displacements and ball states."""

    def __init__(self, model, q, states):
        self.model, self.q, self.states = model, q, states


def _predicted(older, last, rpm):
    """Warm start at ``rpm`` from the last two solved speeds of a sweep.

    The displacements are extrapolated linearly in speed (secant predictor), the ball states
    are the last speed's; with fewer than two speeds, or under thermal states, the last
    operating point itself. Saves about one Newton evaluation in five along a sweep; the
    solution is the same (within the statics' tolerance), the Newton solve falls back to a
    cold start as before when a warm start fails.
    """
    if last is None or older is None or older.model is not last.model or \
            getattr(last, "thermal", None) is not None or last.rpm <= older.rpm:
        return last
    s = (rpm - last.rpm) / (last.rpm - older.rpm)
    if not 0.0 < s <= 2.0:
        return last
    return _Guess(last.model, last.q + s * (last.q - older.q), last.states)


def _predicted_quadratic(oldest, older, last, rpm):
    """Warm start at ``rpm`` from the last three solved speeds of a sweep (issue 17).

    The displacements are extrapolated by the quadratic through the last three speeds
    (Lagrange), the ball states are the last speed's. With fewer than three speeds, unequal
    models or thermal states, or speeds out of order, :func:`_predicted` (the secant). Along the
    example spindle's 100-speed sweep this saves about a quarter of the Newton evaluations
    (207 instead of 270); the solution is the same within the statics' tolerance, and a warm
    start that fails falls back to a cold start as before.
    """
    if oldest is None or older is None or last is None or oldest.model is not last.model or \
            older.model is not last.model or getattr(last, "thermal", None) is not None or \
            not oldest.rpm < older.rpm < last.rpm < rpm or rpm - last.rpm > 2.0 * (last.rpm - older.rpm):
        return _predicted(older, last, rpm)
    x0, x1, x2 = float(oldest.rpm), float(older.rpm), float(last.rpm)
    l0 = (rpm - x1) * (rpm - x2) / ((x0 - x1) * (x0 - x2))
    l1 = (rpm - x0) * (rpm - x2) / ((x1 - x0) * (x1 - x2))
    l2 = (rpm - x0) * (rpm - x1) / ((x2 - x0) * (x2 - x1))
    return _Guess(last.model, l0 * oldest.q + l1 * older.q + l2 * last.q, last.states)


#: Guard modes carried along a speed sweep on top of the reduction basis (they speed up the
#: convergence of the warm-started subspace iteration for the highest basis modes).
GUARD_MODES = 12


def _linear_along(op, block):
    """The linearised dynamics at ``op`` and the warm-start block for the next speed.

    ``block`` holds the undamped modes (basis plus ``GUARD_MODES`` guards) of the preceding
    speed of a sweep, or None. They start a subspace iteration on the new tangent
    (:func:`spindle_dyn.rotor.modal.warm_basis`), accepted only when every basis mode passes
    the residual check; otherwise, and at the first speed, the modes are solved from scratch
    (the same modes as ``op.linear()``, to the eigensolver's tolerance).
    """
    m = op.model
    nb = min(LinearSpindle.N_BASIS, m.n_dof - 10)
    nblock = min(nb + GUARD_MODES, m.n_dof - 10)
    found = None
    if block is not None and block.shape == (m.n_dof, nblock):
        found = warm_basis(m.M, op.dynamic_stiffness, block, nb)
    if found is None:
        K = op.dynamic_stiffness
        found = undamped_basis(m.M, 0.5 * (K + K.T), nblock)
    w, V = found[0], found[1]
    return LinearSpindle(op, modes=(w[:nb], V[:, :nb])), V


#: Acceptance of a reduced basis reused from an earlier speed of a sweep (issue 17): the largest
#: residual ``||A^-1 (K phi_j - omega_j^2 M phi_j)||_M`` of the ``N_BASIS`` lowest Ritz pairs of
#: the reused basis in the new tangent ``K`` (M-normalised shapes; ``A = K_b + s M`` factored
#: at the speed the basis was built), and the same residual of the basis's static solution at
#: the named points relative to that solution. Above it the basis is rebuilt (warm-started
#: subspace iteration, as without reuse).
REUSE_TOL = 1e-4


class _ReusedBasis:
    """A speed sweep's reduced basis, reused at later speeds while it passes the check.

    The span is that of the Ritz bases (modes and static corrections, M-orthonormal) built at
    the last two rebuild speeds (``Q``, M-orthonormal, near-dependent directions dropped): it
    holds the modes and static corrections of the speeds around them to second order in the
    speed step (linear interpolation of the basis along the path). At a new speed a
    Rayleigh-Ritz on that span gives the ``nb`` lowest modes and the Galerkin static solution
    at the named points (the static corrections of :class:`LinearSpindle`), and a second
    Rayleigh-Ritz on those the reduced basis, as ``LinearSpindle`` builds it from exact modes.
    ``lu`` holds the factors of ``K + s M`` at the last rebuild (the norm of the check),
    ``F`` the unit loads at the named points.
    """

    def __init__(self, lin, previous=None):
        m = lin.op.model
        self.nb = lin.Phi.shape[1] - lin.n_static
        K = lin.system.K
        Ks = (0.5 * (K + K.T)).tocsc()
        self.lu = splu((Ks + BASIS_SHIFT * m.M).tocsc())
        cols = []
        for name, dofs in m.points.items():
            for k in ((1, 2, 0) if name in ("nose", "tool_tip") else (1, 2)):
                cols.append(dofs[k])
        self.F = np.zeros((m.n_dof, len(cols)))
        self.F[cols, np.arange(len(cols))] = 1.0
        self.built = lin.Phi
        B = lin.Phi
        if previous is not None and previous.built.shape == B.shape:
            B = np.hstack([previous.built, B])
            X = _m_orthonormaliser(B.T @ (m.M @ B))
            B = B @ X
        self.Q = B
        self.MQ = m.M @ B
        self.QF = B.T @ self.F
        self.M = m.M

    def at(self, op, tol):
        """The Ritz basis ``(omega2, Phi)`` at ``op`` from the kept span, or None when a residual
        exceeds ``tol``; and the largest residual."""
        m = op.model
        if self.Q.shape[0] != m.n_dof or (m.M is not self.M and (m.M != self.M).nnz):
            return None, np.inf             # another mass matrix: the span is not M-orthonormal
        K = op.dynamic_stiffness
        Ks = 0.5 * (K + K.T)
        Q = self.Q
        KQ = Ks @ Q
        Kq = Q.T @ KQ
        Kq = 0.5 * (Kq + Kq.T)
        nb = self.nb
        w, Y = np.linalg.eigh(Kq)
        if w.size < nb + 1:
            return None, np.inf
        Y = Y[:, :nb]
        # Galerkin static solution at the named points, M-orthogonal to the modes, normalised
        Zs = np.linalg.solve(Kq, self.QF)
        Z = Zs
        for _ in range(2):
            Z = Z - Y @ (Y.T @ Z)
        Z = Z / np.maximum(np.linalg.norm(Z, axis=0), 1e-300)
        C = np.hstack([Y, Z])
        C = C @ _m_orthonormaliser(C.T @ C)
        w2, U = np.linalg.eigh(C.T @ Kq @ C)
        Cu = C @ U
        # residual check of the nb lowest pairs and of the static solution, in the full model
        # (one solve for both: the nb mode residuals and the static residuals)
        xs = Q @ Zs
        R = np.hstack([KQ @ Cu[:, :nb] - self.MQ @ (Cu[:, :nb] * w2[:nb]), self.F - Ks @ xs])
        E = self.lu.solve(R)
        num = np.einsum("ij,ij->j", E, m.M @ E)
        num[nb:] /= np.maximum(np.einsum("ij,ij->j", xs, m.M @ xs), 1e-300)
        worst = float(np.sqrt(np.max(num)))
        if not worst <= tol:
            return None, worst
        return (w2, Q @ Cu), worst


def _linear_reused(op, block, reused, tol=None):
    """:func:`_linear_along` with the reduced basis reused from an earlier speed when it passes
    the check (:data:`REUSE_TOL`); returns the linear model, the warm-start block and the
    reused basis (rebuilt at this speed when the check failed)."""
    tol = REUSE_TOL if tol is None else tol
    if reused is not None:
        ritz, _ = reused.at(op, tol)
        if ritz is not None:
            lin = LinearSpindle(op, ritz=ritz)
            nblock = block.shape[1] if block is not None else lin.Phi.shape[1]
            return lin, lin.Phi[:, :nblock] if lin.Phi.shape[1] >= nblock else block, reused
    lin, block = _linear_along(op, block)
    return lin, block, _ReusedBasis(lin, reused)


def speed_frf(spindle, rpm, freq_hz, preload=900.0, point="tool_tip", *, loads=None,
              n_modal=4, thermal=False, ambient_c=20.0, thermal_settings=None, reuse_basis=True):
    """Tool-point receptance matrices at a list of speeds, with bearings updated per speed.

    Parameters
    ----------
    spindle : Spindle
        The spindle (with a tool for ``point="tool_tip"``).
    rpm : array_like
        Speeds (rev/min), >= 0, strictly increasing. Each speed's static solution is
        warm-started from the previous one.
    freq_hz : array_like
        Frequencies (Hz), >= 0, strictly increasing.
    preload : float
        Preload (N), > 0.
    point : str
        Named point (``"tool_tip"`` or ``"nose"`` ...).
    loads : dict, optional
        External static loads at every speed (see :func:`operating_point`).
    n_modal : int or "auto"
        ``"auto"``: complex modes with the full 2 x 2 residues (cross terms included) taken
        exactly from each speed's eigen-decomposition, as many as the band ``freq_hz`` needs
        for the model to match the full receptance within
        :data:`spindle_dyn.spindle.tool_point.RTOL_REAL` /
        :data:`~spindle_dyn.spindle.tool_point.RTOL_PEAK`, the same tracked modes at every
        speed (:func:`spindle_dyn.spindle.tool_point.tool_point_models`); ``modal`` then holds
        :class:`~spindle_dyn.frf.complex_modes.ComplexModalModel` objects.
        An int: the number of dominant lateral mode pairs in the real modal model per speed
        (chosen at the
        first speed among the pairs below ``max(freq_hz)`` by their peak receptance at
        ``point``, then the same pairs at every speed); each pair gives four real modes
        (backward and forward whirl, each in x and in y), so every ``ModalModel`` has
        ``4 * n_modal`` modes (fewer if fewer pairs lie in the band); direct terms only.
    thermal : bool
        True: each speed at its warm steady state (see :func:`operating_point`).
    ambient_c : float
        Ambient temperature (C), with ``thermal=True``.
    thermal_settings : ThermalSettings, optional
        With ``thermal=True``.
    reuse_basis : bool
        Reuse the reduced basis of the last two speeds where it was built (their joint span)
        at the following speeds while it passes a residual check in the full model
        (:data:`REUSE_TOL` on every basis mode and on the static solution at the named points);
        where it fails, rebuild it, warm-starting the undamped modes from the previous speed's
        by subspace iteration, with a residual check on every mode
        (:func:`spindle_dyn.rotor.modal.warm_basis`; a speed that fails that check is solved
        from scratch). False: solve every speed from scratch (the direct path). The two agree
        within 1e-4 of the peak receptance on the FRFs (measured: 2e-5 on the report's
        spindle, 5e-6 on the seed's over 100 speeds x 2,000 frequencies), about 1e-5 relative
        on the natural frequencies.

    Returns
    -------
    spindle_dyn.SpeedDependentFRF
        ``values[i, :, a, b]`` with a, b = 0 for the stability x (feed) = spindle y and
        1 for the stability y = spindle z; ``modal`` holds one ModalModel per speed.
    """

    r = _check_rpms(spindle, rpm)
    f = val.finite_array("freq_hz", freq_hz, ndim=1, non_negative=True, increasing=True)
    auto = isinstance(n_modal, str) and n_modal in ("auto", _EXACT)
    if not auto:
        if isinstance(n_modal, str):
            raise InputError("n_modal", n_modal, "\"auto\" or a positive int (mode pairs)")
        n_modal = val.positive_int("n_modal", n_modal)
    spindle.model().point_dofs(point)
    exact = []
    values = np.empty((r.size, f.size, 2, 2), dtype=complex)
    modal = []
    op = None
    block = None
    selection = None
    older = None
    oldest = None
    reused = None
    for i, rr in enumerate(r):
        guess = op if thermal else _predicted_quadratic(oldest, older, op, float(rr))
        oldest, older = older, op
        op = operating_point(spindle, rpm=float(rr), preload=preload, loads=loads, guess=guess,
                             thermal=thermal, ambient_c=ambient_c,
                             thermal_settings=thermal_settings)
        if reuse_basis:
            lin, block, reused = _linear_reused(op, block, reused)
        else:
            lin = op.linear()
        lin.reduced.state_eig()     # one eigen-decomposition for the FRF and the modal model
        values[i] = lin.receptance_matrix(f, point)
        if auto:
            exact.append(point_modes(lin, point))
            continue
        mm, selection = lin.tool_modal_model(point, n_pairs=n_modal, selection=selection,
                                             max_freq_hz=float(f[-1]) if f[-1] > 0 else None)
        modal.append(mm)
    if n_modal == _EXACT:
        return SpeedDependentFRF(rpm=r, freq_hz=f, values=values, point=point), exact
    if auto:
        modal, _ = tool_point_models(exact, f, values, point=point)
    return SpeedDependentFRF(rpm=r, freq_hz=f, values=values, modal=tuple(modal), point=point)


#: ``speed_frf(n_modal=_EXACT)``: the FRFs and every speed's exact modes, no selection
_EXACT = "exact modes"


def speed_point_modes(spindle: Spindle, rpm: ArrayLike, freq_hz: ArrayLike, preload: float = 900.0,
                      point: str = "tool_tip", **kw) -> tuple[SpeedDependentFRF, list[PointModes]]:
    """The tool-point FRFs of :func:`speed_frf` and every speed's exact modes at the point.

    The raw material of ``speed_frf(n_modal="auto")``: a sweep split into chunks (processes)
    returns these, and :func:`spindle_dyn.spindle.tool_point.tool_point_models` chooses the
    modes once over the whole speed path (so every chunk keeps the same modes).

    Parameters
    ----------
    spindle, rpm, freq_hz, preload, point
        As for :func:`speed_frf` (rev/min, Hz, N).
    **kw
        Other keywords of :func:`speed_frf` (``loads``, ``thermal``, ...; not ``n_modal``).

    Returns
    -------
    frf : spindle_dyn.SpeedDependentFRF
        Without modal models.
    modes : list of spindle_dyn.spindle.tool_point.PointModes
        One per speed.
    """
    if "n_modal" in kw:
        raise InputError("n_modal", kw["n_modal"], "not given (speed_point_modes keeps every mode)")
    return speed_frf(spindle, rpm, freq_hz, preload=preload, point=point, n_modal=_EXACT, **kw)


def campbell(spindle, rpm, preload=900.0, n=8, *, loads=None, kind="all", n_extra=4):
    """Campbell diagram with the bearing stiffness updated at every speed.

    Parameters
    ----------
    spindle : Spindle
    rpm : array_like
        Speeds (rev/min), strictly increasing; each static solution is warm-started from the
        previous speed.
    preload : float
        Preload (N).
    n : int
        Number of tracked branches (the lowest elastic modes at the first speed).
    loads : dict, optional
        External static loads.
    kind : {'all', 'lateral', 'axial'}
        Which modes to track.
    n_extra : int
        Extra candidate modes per speed for the matching.

    Returns
    -------
    spindle_dyn.rotor.campbell.CampbellResult
        Branches tracked by the mass-weighted MAC of the complex shapes with an optimal
        assignment (the rotor core's :func:`spindle_dyn.rotor.campbell.track`).
    """

    r = _check_rpms(spindle, rpm)
    n = val.positive_int("n", n)
    n_extra = val.positive_int("n_extra", n_extra, minimum=0)
    ops, op = [], None
    for rr in r:
        op = operating_point(spindle, rpm=float(rr), preload=preload, loads=loads,
                             guess=_predicted(ops[-2] if len(ops) > 1 else None, op, float(rr)))
        ops.append(op)
    return campbell_at(ops, n=n, kind=kind, n_extra=n_extra)


def campbell_at(operating_points, n=8, *, kind="all", n_extra=4):
    """Campbell diagram of solved operating points (the modes of :func:`campbell`).

    For a caller that also needs the static states at the Campbell speeds (bearing
    stiffnesses, loads): solve them once, pass them here. Same result as :func:`campbell`
    on the same speeds, preload and loads.

    Parameters
    ----------
    operating_points : sequence of OperatingPoint
        One per speed, of the same spindle, at strictly increasing speeds (rev/min).
    n : int
        Number of tracked branches (the lowest elastic modes at the first speed).
    kind : {'all', 'lateral', 'axial'}
        Which modes to track.
    n_extra : int
        Extra candidate modes per speed for the matching.

    Returns
    -------
    spindle_dyn.rotor.campbell.CampbellResult
    """
    ops = list(operating_points)
    if not ops or not all(isinstance(o, OperatingPoint) for o in ops):
        raise InputError("operating_points", type(operating_points).__name__,
                         "a non-empty sequence of OperatingPoint")
    r = np.array([float(o.rpm) for o in ops])
    if r.size > 1 and np.any(np.diff(r) <= 0.0):
        raise InputError("operating_points", r.tolist(), "strictly increasing speeds (rev/min)")
    n = val.positive_int("n", n)
    n_extra = val.positive_int("n_extra", n_extra, minimum=0)
    ns = r.size
    freq = np.empty((ns, n))
    zeta = np.empty((ns, n))
    whirl = np.empty((ns, n), dtype=object)
    mac = np.ones((ns, n))
    shapes = None
    M = ops[0].model.M
    block = None
    for i, op in enumerate(ops):
        lin, block = _linear_along(op, block)      # modes warm-started along the speeds, checked
        m = lin.modes(n=min(n + n_extra, lin.n_available(kind)), kind=kind)
        if m.n_modes < n:
            raise InputError("n", n, f"<= {m.n_modes} ({kind} modes available)")
        if shapes is None:
            shapes = np.empty((ns, n, m.shapes.shape[1]), dtype=complex)
            idx = np.arange(n)
        else:
            idx, mac[i] = track(shapes[i - 1], freq[i - 1], m.shapes, m.freq_hz, M)
        freq[i], zeta[i], whirl[i], shapes[i] = (m.freq_hz[idx], m.damping_ratio[idx],
                                                 m.whirl[idx], m.shapes[idx])
    return CampbellResult(rpm=r, freq_hz=freq, damping_ratio=zeta, whirl=whirl, mac=mac,
                          shapes=shapes)


def _stiffness_column(args):
    """One preload's speed sweep for :func:`stiffness_map` (a pure function of its args)."""
    import pandas as pd

    spindle, pv, r, bearing = args
    frames = []
    op = None
    for rr in r:
        op = operating_point(spindle, rpm=float(rr), preload=float(pv), guess=op)
        df = op.bearings.copy()
        if bearing is not None:
            df = df[df["bearing"] == bearing]
        df.insert(0, "rpm", float(rr))
        df.insert(0, "preload", float(pv))
        frames.append(df)
    return pd.concat(frames, ignore_index=True)


def stiffness_map(spindle, preload, rpm, *, bearing=None, executor=None):
    """Bearing stiffness over a grid of preloads x speeds (each speed warm-started).

    Parameters
    ----------
    spindle : Spindle
    preload : array_like
        Preloads (N), > 0.
    rpm : array_like
        Speeds (rev/min), strictly increasing.
    bearing : str, optional
        Row label of one bearing (``"front-1"``); default all bearings.
    executor : concurrent.futures.Executor, optional
        Runs the preloads in parallel (``executor.map``); each preload's speeds stay
        sequential (warm starts). Same results as without.

    Returns
    -------
    pandas.DataFrame
        One row per (preload, rpm, bearing): k_axial, k_radial (N/m), k_tilt (N m/rad),
        alpha_inner, alpha_outer (rad), axial_load (N), max_ball_load (N), ...
    """
    import pandas as pd

    p = val.finite_array("preload", preload, ndim=1, positive=True)
    r = _check_rpms(spindle, rpm)
    if bearing is not None:
        labels = [b.label for b in spindle.model().bearings]
        if bearing not in labels:
            raise InputError("bearing", bearing, "one of " + ", ".join(labels))
    tasks = [(spindle, float(pv), r, bearing) for pv in p]
    cols = list(executor.map(_stiffness_column, tasks)) if executor is not None else \
        [_stiffness_column(t) for t in tasks]
    return pd.concat(cols, ignore_index=True)
