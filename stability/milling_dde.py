"""The delay-differential equation of regenerative milling in modal coordinates.

With modal coordinates q (``ModalModel.matrices()``: M, C, K diagonal, tool displacement
r = Phi q) and the regenerative force of :mod:`stability.directional`, tooth j (delay tau_j)
gives::

    M q'' + C q' + K q = -Phi^T sum_j W_j(t) (r(t) - r(t - tau_j))
    W_j(t) = int_0^a g_j H(phi_j(t) - kappa z) dz,   phi_j(t) = Omega t + theta_j

kappa = tan(helix) / R is the lag of a helical flute per unit height, so a helical cutter is
integrated exactly along the flute (the limit of infinitely many axial slices); theta_j are
``EndMill.tooth_angles`` and tau_j = (pitch angle j) / Omega, the time since tooth j + 1 cut the
same point. With the state x = (q, q' / omega_s) (balanced) this is ``x' = A(t) x + sum_j B_j(t) y(t - tau_j)``,
``y = U^T r`` (U an orthonormal basis of the range of Phi, so the stored history has 1 or 2
components whatever the number of modes). Uniform pitch: one delay, period tau; variable pitch:
one delay per tooth, period one revolution (Insperger & Stepan 2004, sec. 5; Sims et al. 2008).
"""

from __future__ import annotations

import copy
import functools
from dataclasses import dataclass

import numpy as np

from chatterkit import validation as val
from chatterkit.errors import InputError
from stability import _lobe_kernels as _kernels
from stability import process_damping as _pd
from stability.directional import CutterEngagement, EngagementIntegrals, specific_force_matrix


#: Attributes set by :meth:`MillingDDE._second_order_setup` (shared through the memo).
_SETUP_FIELDS = ("n_modes", "_minv", "_phi", "_u", "d", "p", "omega_s", "a_free", "cd")
#: Memo of the speed-independent set-up (modal state matrices, unit-depth force averages),
#: keyed on the content of its inputs; bounded, cleared when full.
_MEMO: dict = {}
_MEMO_MAX = 64
#: Helical flutes: the interval averages of a batch of depths from the compiled loop
#: :func:`stability._lobe_kernels.helix_average` (False: the numpy steps, the reference).
FAST_HELIX = True


def _modal_key(modal) -> tuple | None:
    """Content key of a real-mode ModalModel (None for other models: no memo)."""
    if type(modal).__name__ != "ModalModel" or hasattr(modal, "state_space"):
        return None
    arrs = (modal.freq_hz, modal.damping_ratio, modal.stiffness, modal.shapes)
    return ("modal",) + tuple((a.shape, np.asarray(a, float).tobytes()) for a in arrs)


@functools.lru_cache(maxsize=64)
def _engagement_integrals(entry: float, exit: float, ktc: float, krc: float) -> EngagementIntegrals:
    """:class:`EngagementIntegrals` of these four numbers (memoized: a pure function of them;
    the lobe engine builds one MillingDDE per speed and resolution)."""
    return EngagementIntegrals(float(entry), float(exit), float(ktc), float(krc))


def _memo_get(key):
    return None if key is None else _MEMO.get(key)


def _memo_put(key, value) -> None:
    if key is None:
        return
    if len(_MEMO) >= _MEMO_MAX:
        _MEMO.clear()
    # (the shared arrays are not flagged read-only: numba compiles read-only arrays as a
    # separate type; nothing in the package writes into them in place)
    _MEMO[key] = value


@dataclass
class MillingDDE:
    """Milling DDE at one spindle speed, discretized with ``steps`` steps per tooth period.

    Parameters
    ----------
    modal : ModalModel
        Tool-point modes.
    cut : stability.Cut
        The cut.
    rpm : float
        Spindle speed (rev/min), > 0.
    steps : int
        Steps per (mean) tooth period, >= 4.
    """

    modal: object
    cut: object
    rpm: float
    steps: int

    def __post_init__(self):
        self.rpm = val.positive("rpm", self.rpm)
        self.steps = val.positive_int("steps", self.steps, 4)
        tool = self.cut.tool
        n_teeth = tool.flutes
        self.omega = 2.0 * np.pi * self.rpm / 60.0
        if hasattr(self.modal, "state_space"):
            self._first_order_setup()        # issue 14 hook: complex-mode (state-space) models
        else:
            self._second_order_setup()
        pitch = tool.pitch_angles
        if tool.variable_pitch:
            self.period = 2.0 * np.pi / self.omega
            self.m = self.steps * n_teeth
            self.delays = pitch / self.omega
            self.groups = [[j] for j in range(n_teeth)]
        else:
            self.period = 2.0 * np.pi / (n_teeth * self.omega)
            self.m = self.steps
            self.delays = np.array([self.period])
            self.groups = [list(range(n_teeth))]
        self.dt = self.period / self.m
        self.r = np.maximum(np.floor(self.delays / self.dt + 0.5).astype(np.int64), 1)
        self.delta = self.r * self.dt - self.delays
        k = self.cut.coefficients
        self._eng = _engagement_integrals(self.cut.entry_angle, self.cut.exit_angle, k.ktc, k.krc)
        self.kappa = np.tan(np.deg2rad(tool.helix_deg)) / tool.radius
        self._theta = tool.tooth_angles
        # process damping (issue 19): c_eq / a = C l^2 / (4 V) (N s/m^2), 0 when off; its
        # windowed u u^T is H(phi) with ktc = 0, krc = 1 (stability.process_damping)
        self.pd_per_depth = _pd.damping_per_depth(self.cut, self.rpm)
        if self.pd_per_depth > 0.0:
            self._eng_pd = _engagement_integrals(self.cut.entry_angle, self.cut.exit_angle, 0.0,
                                                 self.pd_per_depth)
        # general cutters (ball, bull-nose, indexable): slice-wise flute integrals with the
        # rotated force directions (stability.directional.CutterEngagement), one per depth
        self._general = None if getattr(tool, "cylindrical", True) else {}

    def _second_order_setup(self):
        """State x = (q, q' / omega_s) of the diagonal modal matrices (real modes).

        Memoized on the content of the modal model (:func:`_modal_key`): the lobe engine
        builds one MillingDDE per speed and resolution, mostly of the same modes."""
        key = _modal_key(self.modal)
        hit = _memo_get(key)
        if hit is not None:
            self.__dict__.update(hit)
            return
        self._second_order_setup_fresh()
        _memo_put(key, {name: getattr(self, name) for name in _SETUP_FIELDS})

    def _second_order_setup_fresh(self):
        """:meth:`_second_order_setup` without the memo."""
        mass, damp, stiff, phi = self.modal.matrices()
        n = mass.shape[0]
        self.n_modes = n
        minv = 1.0 / np.diag(mass)
        self._minv = minv
        self._phi = phi                                          # (2, n)
        u, s, _ = np.linalg.svd(phi, full_matrices=False)
        rank = int(np.sum(s > 1e-12 * s.max()))
        self._u = u[:, :rank]                                    # (2, p)
        p = rank
        d = 2 * n
        self.d, self.p = d, p
        a_free = np.zeros((d, d))
        # balanced state x = (q, q' / omega_s): entries of A of the order of the natural
        # frequencies, so ||A dt|| ~ omega dt (fewer squarings in the step exponentials); the
        # Floquet multipliers do not depend on this similarity transformation
        self.omega_s = float(np.max(self.modal.omega))
        ws = self.omega_s
        a_free[:n, n:] = ws * np.eye(n)
        a_free[n:, :n] = -minv[:, None] * stiff / ws
        a_free[n:, n:] = -minv[:, None] * damp
        self.a_free = a_free
        self.cd = np.zeros((p, d))
        self.cd[:, :n] = self._u.T @ phi

    # ------------------------------------------------- issue 14 hook (first-order models)
    def _first_order_setup(self):
        """State of a first-order tool-point model ``x' = A x + B F, r = C x``.

        ``self.modal.state_space()`` (for example a
        :class:`spindle_dyn.frf.complex_modes.ComplexModalModel`) gives A, B, C; the cutting
        force enters as ``F = -W (r(t) - r(t - tau))`` so the periodic part of A is
        ``-B W C`` and B_j = ``B W_j U`` (see :meth:`state_blocks`).
        """
        a, b, c = (np.asarray(m, dtype=float) for m in self.modal.state_space())
        self._bu, self._cy = b, c                              # (d, 2), (2, d)
        u, s, _ = np.linalg.svd(c, full_matrices=False)
        rank = int(np.sum(s > 1e-12 * s.max()))
        self._u = u[:, :rank]
        self.d, self.p = a.shape[0], rank
        self.n_modes = a.shape[0] // 2
        self.omega_s = float(np.max(np.abs(np.linalg.eigvals(a)))) if a.size else 1.0
        self.a_free = a
        self.cd = self._u.T @ c

    # ---------------------------------------------------------------- coefficients
    def _engagement(self, depth) -> CutterEngagement:
        """Flute integrals of a general cutter at one depth (cached per depth)."""
        key = float(depth)
        eng = self._general.get(key)
        if eng is None:
            if len(self._general) > 64:
                self._general.clear()
            eng = self._general[key] = CutterEngagement(self.cut, key)
        return eng

    def _general_first(self, phi, depths):
        """The first flute integral F(phi) of a general cutter, shape (n_depth,) + phi.shape + (2, 2)."""
        return np.stack([self._engagement(a).F(phi) if a > 0 else np.zeros(phi.shape + (2, 2))
                         for a in depths])

    def _flute_integral(self, phi, depth, q_phi=None):
        """int_0^depth G(phi - kappa z) dz for each depth, shape (n_depth,) + phi.shape + (2, 2)
        (``q_phi``: ``self._eng.Q(phi)`` if already known)."""
        depth = np.atleast_1d(np.asarray(depth, float))
        lag = self.kappa * depth
        out = np.empty(depth.shape + phi.shape + (2, 2))
        straight = lag < 1e-7
        if np.any(straight):
            out[straight] = depth[straight].reshape((-1,) + (1,) * (phi.ndim + 2)) * self._eng.G(phi)[None]
        if not np.all(straight):
            # all depths in one call: (Q(phi) - Q(phi - kappa a)) / kappa (EngagementIntegrals)
            shifted = phi[None] - lag[~straight].reshape((-1,) + (1,) * phi.ndim)
            q_phi = self._eng.Q(phi) if q_phi is None else q_phi
            out[~straight] = (q_phi[None] - self._eng.Q(shifted)) / self.kappa
        return out

    def interval_average(self, depths) -> np.ndarray:
        """Interval-averaged W_j over each step (N/m), shape (n_depth, m, J, 2, 2)."""
        depths = np.atleast_1d(np.asarray(depths, float))
        t = np.arange(self.m + 1) * self.dt
        phi = self.omega * t[:, None] + self._theta[None, :]     # (m+1, N)
        scale = 1.0 / (self.omega * self.dt)
        if self._general is not None:
            f = self._general_first(phi, depths)
            return self._group((f[:, 1:] - f[:, :-1]) * scale)
        if self.kappa * depths.max() < 1e-7:
            g = self._eng.G(phi)                                 # (m+1, N, 2, 2)
            w1 = (g[1:] - g[:-1]) * scale                        # per unit depth
            w = depths[:, None, None, None, None] * w1[None]
        else:
            # the depth-independent half Q(phi) of this grid, kept with the engagement it
            # belongs to (the process-damping view shares this instance's dict, not its _eng)
            grid = getattr(self, "_q_grid", None)
            if grid is None or grid[0] is not self._eng:
                grid = self._q_grid = (self._eng, self._eng.Q(phi))
            lags = self.kappa * depths
            if FAST_HELIX and np.all(lags >= 1e-7):
                # the same integrals, masks and differences in one compiled loop
                e = self._eng
                w = _kernels.helix_average(
                    np.ascontiguousarray(phi), np.ascontiguousarray(grid[1]), lags,
                    float(self.kappa), float(scale), e.entry, e.exit, e.ktc, e.krc,
                    np.ascontiguousarray(e._p_en), np.ascontiguousarray(e._pp_en),
                    np.ascontiguousarray(e.full), np.ascontiguousarray(e.q_rev))
                return self._group(w)
            f = self._flute_integral(phi, depths, grid[1])
            w = (f[:, 1:] - f[:, :-1]) * scale
            # the differences of the cumulative integrals leave rounding noise (1e-16 of the
            # accumulated value) on steps no part of the flute cuts: exact zeros there, so
            # those steps are free flight and the history they would read is deflated away
            w = w * self._helix_engaged(phi, depths)[..., None, None]
        return self._group(w)

    def _helix_engaged(self, phi, depths) -> np.ndarray:
        """(n_depth, m, N) bool: some point of the helical flute (lagging ``kappa z``,
        0 <= z <= depth) lies inside [entry, exit] during the step (angles ``phi`` (m+1, N)).
        Errs on the engaged side by 1e-9 rad at the window ends."""
        lag = self.kappa * np.asarray(depths, float)[:, None, None]
        lo = phi[None, :-1] - lag                                 # (n_depth, m, N)
        hi = np.broadcast_to(phi[None, 1:], lo.shape)
        two_pi = 2.0 * np.pi
        v_lo = np.mod(lo, two_pi)
        v_hi = v_lo + (hi - lo)
        entry, exit_ = self._eng.entry - 1e-9, self._eng.exit + 1e-9
        hit = (hi - lo >= two_pi) | ((v_lo <= exit_) & (v_hi >= entry))
        return hit | ((v_lo <= exit_ + two_pi) & (v_hi >= entry + two_pi))

    def nodal(self, depths, sampling: str = "nodal") -> np.ndarray:
        """W_j at the nodes t_0 .. t_m (N/m), shape (n_depth, m + 1, J, 2, 2).

        ``sampling='nodal'`` evaluates W_j(t_k) (Ding et al. 2010); ``'average'`` uses the mean
        over [t_k - dt/2, t_k + dt/2], which stays second-order accurate when a tooth enters or
        leaves the cut inside a step.
        """
        depths = np.atleast_1d(np.asarray(depths, float))
        t = np.arange(self.m + 1) * self.dt
        phi = self.omega * t[:, None] + self._theta[None, :]
        if self._general is not None and sampling in ("average", "nodal"):
            if sampling == "average":
                half = 0.5 * self.omega * self.dt
                w = ((self._general_first(phi + half, depths) - self._general_first(phi - half, depths))
                     / (self.omega * self.dt))
            else:
                w = np.stack([self._engagement(a).W(phi) if a > 0 else np.zeros(phi.shape + (2, 2))
                              for a in depths])
            return self._group(w)
        if sampling == "average":
            half = 0.5 * self.omega * self.dt
            scale = 1.0 / (self.omega * self.dt)
            if self.kappa * depths.max() < 1e-7:
                w1 = (self._eng.G(phi + half) - self._eng.G(phi - half)) * scale
                w = depths[:, None, None, None, None] * w1[None]
            else:
                w = (self._flute_integral(phi + half, depths)
                     - self._flute_integral(phi - half, depths)) * scale
        elif sampling == "nodal":
            if self.kappa * depths.max() < 1e-7:
                v = np.mod(phi, 2.0 * np.pi)
                g = (v >= self.cut.entry_angle) & (v <= self.cut.exit_angle)
                w1 = specific_force_matrix(phi, self._eng.ktc, self._eng.krc) * g[..., None, None]
                w = depths[:, None, None, None, None] * w1[None]
            else:
                w = np.stack([(self._eng.G(phi) - self._eng.G(phi - self.kappa * a)) / self.kappa
                              if self.kappa * a >= 1e-7 else a * self._nodal_straight(phi)
                              for a in depths])
        else:
            raise InputError("sampling", sampling, "'nodal' or 'average'")
        return self._group(w)

    def _nodal_straight(self, phi):
        v = np.mod(phi, 2.0 * np.pi)
        g = (v >= self.cut.entry_angle) & (v <= self.cut.exit_angle)
        return specific_force_matrix(phi, self._eng.ktc, self._eng.krc) * g[..., None, None]

    def _group(self, w):
        """Sum teeth sharing a delay: (nb, m, N, 2, 2) -> (nb, m, J, 2, 2)."""
        return np.stack([w[:, :, g, :, :].sum(axis=2) for g in self.groups], axis=2)

    # ---------------------------------------------------------------- per-depth blocks
    @property
    def straight(self) -> bool:
        """True for a straight-fluted cutter (coefficients then scale linearly with depth);
        never for a general cutter (its edge geometry changes with the depth)."""
        return self.kappa == 0.0 and self._general is None

    def sd_blocks(self, depths):
        """Semi-discretization inputs for several depths: a (nb, m, d, d), b (nb, m, J, d, p),
        cutting (nb, m)."""
        depths = np.atleast_1d(np.asarray(depths, float))
        if self.straight:
            ap1, b1, cut1 = self.sd_unit()
            a = self.a_free + depths[:, None, None, None] * ap1[None]
            b = depths[:, None, None, None, None] * b1[None]
            cutting = np.broadcast_to(cut1 & True, (depths.size,) + cut1.shape) & (depths[:, None] != 0)
            return a, b, np.ascontiguousarray(cutting)
        w = self.interval_average(depths)
        ap, b = self.state_blocks(w)
        if self.pd_per_depth > 0.0:                      # process damping (issue 19)
            ap = ap + self.damping_blocks(self.damping_average(depths))
        return self.a_free[None, None] + ap, b, np.any(w != 0.0, axis=(2, 3, 4))

    def sd_unit(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Unit-depth semi-discretization blocks of a straight-fluted cutter.

        Returns
        -------
        ap1 : ndarray, shape (m, d, d)
            Periodic part of A per unit depth (1/(s m)), process damping included.
        b1 : ndarray, shape (m, J, d, p)
            B_j per unit depth (1/(s m)).
        cut1 : ndarray of bool, shape (m,)
            Steps in which a tooth cuts.

        Notes
        -----
        The unit-depth interval averages of the cutting force depend on the cut and the
        steps, not on the speed (the angle grid is ``2 pi k / (N m)``): they are memoized
        on those inputs (:meth:`_unit_key`) and shared by the MillingDDEs of all speeds
        (computed at the first speed; another speed's angle grid differs by rounding only,
        1e-16 relative). The process-damping term (issue 19) scales with 1/V, so it is
        rpm-dependent: it is computed per instance and never taken from the memo.
        """
        if not hasattr(self, "_sd_unit"):
            ukey = self._unit_key()
            mkey = _modal_key(self.modal)
            hit = _memo_get(("sd_unit", mkey, ukey)) if mkey is not None else None
            if hit is not None and self.pd_per_depth <= 0.0:
                self._sd_unit = hit
            else:
                w1 = _memo_get(("w1", ukey))
                if w1 is None:
                    w1 = self.interval_average([1.0])[0]
                    _memo_put(("w1", ukey), w1)
                ap1, b1 = self.state_blocks(w1)
                cut1 = np.any(w1 != 0.0, axis=(1, 2, 3))
                if self.pd_per_depth > 0.0:              # process damping (issue 19): per rpm
                    ap1 = ap1 + self.damping_blocks(self.damping_average([1.0])[0])
                self._sd_unit = (ap1, b1, cut1)
                if mkey is not None and self.pd_per_depth <= 0.0:
                    _memo_put(("sd_unit", mkey, ukey), self._sd_unit)
        return self._sd_unit

    def _unit_key(self) -> tuple:
        """Everything the unit-depth force averages of a straight cutter depend on: the
        steps and tooth groups, the tooth angles, the engagement and the cutting
        coefficients (not the speed, which only scales the time axis)."""
        e = self._eng
        return ("straight", int(self.m), self._theta.tobytes(), tuple(tuple(g) for g in self.groups),
                float(f"{self.omega * self.dt:.12e}"), e.entry, e.exit, e.ktc, e.krc)

    def fd_blocks(self, depths, sampling="average"):
        """Full-discretization inputs: ap (nb, m+1, d, d), b (nb, m+1, J, d, p), active (nb, m)."""
        depths = np.atleast_1d(np.asarray(depths, float))
        if self.straight:
            cache = getattr(self, "_fd_unit", {})
            if sampling not in cache:
                w1 = self.nodal([1.0], sampling)[0]
                ap1, b1 = self.state_blocks(w1)
                if self.pd_per_depth > 0.0:              # process damping (issue 19)
                    ap1 = ap1 + self.damping_blocks(self.damping_nodal([1.0], sampling)[0])
                nz = np.any(w1 != 0.0, axis=(1, 2, 3))
                cache[sampling] = (ap1, b1, nz[:-1] | nz[1:])
                self._fd_unit = cache
            ap1, b1, act1 = cache[sampling]
            ap = depths[:, None, None, None] * ap1[None]
            b = depths[:, None, None, None, None] * b1[None]
            active = np.broadcast_to(act1, (depths.size,) + act1.shape) & (depths[:, None] != 0)
            return ap, b, np.ascontiguousarray(active)
        w = self.nodal(depths, sampling)
        ap, b = self.state_blocks(w)
        if self.pd_per_depth > 0.0:                      # process damping (issue 19)
            ap = ap + self.damping_blocks(self.damping_nodal(depths, sampling))
        nz = np.any(w != 0.0, axis=(2, 3, 4))
        return ap, b, nz[:, :-1] | nz[:, 1:]

    # ---------------------------------------------------------------- state-space blocks
    def state_blocks(self, w):
        """A-part and B_j blocks from physical W_j (..., J, 2, 2).

        Returns
        -------
        ap : (..., d, d)
            Periodic part of A: lower-left block ``-M^-1 Phi^T (sum_j W_j) Phi``.
        b : (..., J, d, p)
            Lower block ``M^-1 Phi^T W_j U``.
        """
        if hasattr(self, "_bu"):                               # issue 14 hook
            wsum = w.sum(axis=-3)
            return -(self._bu @ wsum @ self._cy), self._bu @ w @ self._u
        n = self.n_modes
        phi, u, minv = self._phi, self._u, self._minv
        wsum = w.sum(axis=-3)
        lead = w.shape[:-3]
        ap = np.zeros(lead + (self.d, self.d))
        ap[..., n:, :n] = -minv[:, None] * (phi.T @ wsum @ phi) / self.omega_s
        b = np.zeros(lead + (w.shape[-3], self.d, self.p))
        b[..., n:, :] = minv[:, None] * (phi.T @ w @ u) / self.omega_s
        return ap, b

    # ---------------------------------------------------------------- process damping (issue 19)
    def _damping_view(self) -> "MillingDDE":
        """A shallow copy whose engagement integrals are those of the process damping
        (``ktc = 0``, ``krc = C l^2 / (4 V)``): its :meth:`interval_average` and :meth:`nodal`
        then give the windowed damping matrices ``W_d = int_0^a c' g u u^T dz`` (N s/m)."""
        view = copy.copy(self)
        view._eng = self._eng_pd
        return view

    def damping_average(self, depths) -> np.ndarray:
        """Interval-averaged process-damping matrices W_d (N s/m), shape (n_depth, m, J, 2, 2);
        zeros when the cut has no process damping."""
        if self.pd_per_depth <= 0.0:
            return np.zeros_like(self.interval_average(depths))
        return self._damping_view().interval_average(depths)

    def damping_nodal(self, depths, sampling: str = "nodal") -> np.ndarray:
        """Process-damping matrices W_d at the nodes (N s/m), shape (n_depth, m + 1, J, 2, 2)
        (``sampling`` as in :meth:`nodal`)."""
        if self.pd_per_depth <= 0.0:
            return np.zeros_like(self.nodal(depths, sampling))
        return self._damping_view().nodal(depths, sampling)

    def damping_blocks(self, wd) -> np.ndarray:
        """Periodic velocity part of A from the process-damping matrices W_d (..., J, 2, 2).

        The damping force on the tool is ``F_d = -(sum_j W_d,j) r'``. Real modes (state
        ``(q, q' / omega_s)``): lower-right block ``-M^-1 Phi^T W_d Phi`` (the scaling by
        omega_s cancels). First-order models ``x' = A x + B F, r = C x``: ``r' = C A x + C B F``
        with ``C B = 0`` for a receptance falling as 1/omega^2 (no force feedthrough to the
        velocity), so the block is ``-B W_d C A``.

        Returns
        -------
        ndarray, shape (..., d, d)
        """
        wsum = wd.sum(axis=-3)
        if hasattr(self, "_bu"):                               # issue 14 hook
            return -(self._bu @ wsum @ (self._cy @ self.a_free))
        n = self.n_modes
        phi, minv = self._phi, self._minv
        out = np.zeros(wsum.shape[:-2] + (self.d, self.d))
        out[..., n:, n:] = -minv[:, None] * (phi.T @ wsum @ phi)
        return out
