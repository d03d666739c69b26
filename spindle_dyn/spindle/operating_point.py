"""Results at a spindle operating point: the nonlinear static state and its linearisation.

:class:`OperatingPoint` holds the converged static state (bearing loads, contact angles, ball
loads, deflection along the beams) and gives the linearised dynamics about it
(:meth:`OperatingPoint.linear`, :meth:`OperatingPoint.modes`, :meth:`OperatingPoint.frf`):

    M q'' + (C_s + C_links + Omega G_rot) q' + K_T q = f(t)

with ``K_T`` the exact tangent of the static residual (beams, links, bearings' 10 x 10
tangents, minus Omega^2 M_C of the rotating parts) plus the geometric stiffness of the
preload path and ``C_s``
modal damping (MODEL.md sec. 6). The model is projected on a Ritz basis: the lowest undamped
modes of ``(K_T, M)`` plus the static deflection shapes under unit loads at the named points
(so that the reduced model is exact at 0 Hz at those points), through the rotor core's
:func:`spindle_dyn.rotor.modal.reduce`.

Modal damping: the basis modes are numbered as the seed numbers them, lateral modes only, a
y/z pair counting once (1 = first bending pair); mode ``n`` gets ``damping[n]`` (seed: 6 % for 1,
1.5 % for 4, 3 % for the others). Axial modes, the static-correction vectors and the
rigid-body-like modes on soft supports get ``damping["other"]``.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field, replace

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from chatterkit import validation as val
from chatterkit.errors import ChatterkitWarning, InputError
from spindle_dyn.frf.modal_model import ModalModel
from spindle_dyn.frf.types import FRF
from spindle_dyn.rotor import modal
from spindle_dyn.rotor.assembly import SystemMatrices, rpm_to_omega
from spindle_dyn.rotor.modal import undamped_basis
from spindle_dyn.rotor.response import frf_direct, frf_modal
from spindle_dyn.spindle.description import damping_for_mode

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Sequence
    from control import StateSpace
    from matplotlib.artist import Artist
    from matplotlib.axes import Axes
    from numpy.typing import ArrayLike
    import pandas as pd
    from spindle_dyn.rotor.modal import Modes
    from spindle_dyn.spindle.description import Spindle

__all__ = ["OperatingPoint", "LinearSpindle"]

_DIRS = {"x": 0, "y": 1, "z": 2, "theta_y": 3, "theta_z": 4}


def _direction_label(direction) -> str:
    """'y' -> 'y'; ('theta_z', 'y') -> 'theta_z/y' (out/in)."""
    return direction if isinstance(direction, str) else "/".join(direction)


def _direction_pair(direction):
    """('y') -> (1, 1); ('yz') -> (1, 2): (out, in) node-local DOF indices."""
    if isinstance(direction, str) and direction in _DIRS:
        return _DIRS[direction], _DIRS[direction]
    if isinstance(direction, str) and len(direction) == 2 and all(c in "xyz" for c in direction):
        return _DIRS[direction[0]], _DIRS[direction[1]]
    if isinstance(direction, (tuple, list)) and len(direction) == 2 and all(d in _DIRS for d in direction):
        return _DIRS[direction[0]], _DIRS[direction[1]]
    raise InputError("direction", direction, "'x', 'y', 'z', 'theta_y', 'theta_z', a pair such as "
                                             "'yz' (out y, in z) or ('theta_z', 'y')")


@dataclass(frozen=True)
class OperatingPoint:
    """Nonlinear static state of a spindle at one speed, preload and load set.

    Attributes
    ----------
    spindle : Spindle
    model : SpindleModel
    rpm : float
        Spindle speed (rev/min).
    preload : float
        Preload (N).
    loads : dict
        External loads at named points (N, N m).
    q : ndarray
        Global displacements (m, rad) from the state where the bearings just touch.
    states : list of BearingState
        One per bearing (order of ``model.bearings``).
    K0 : sparse matrix
        Linear part of the static stiffness at this speed (beams, links, centrifugal).
    F : ndarray
        Constant load vector: preload mechanism plus external loads (N, N m).
    report : spindle_dyn.solvers.ContinuationReport
        Newton iterations, accepted load (or speed) steps (``steps``; ``load_steps`` in 0.1) and
        final relative residual of the static solution.
    thermal : ThermalState or None
        The warm steady state behind this operating point (``operating_point(...,
        thermal=True)``), else None (a cold spindle).
    """

    spindle: object
    model: object
    rpm: float
    preload: float
    loads: dict
    q: np.ndarray
    states: list
    K0: object = field(repr=False, default=None)
    F: np.ndarray = field(repr=False, default=None)
    report: object = None
    _cache: dict = field(default_factory=dict, repr=False)
    thermal: object = field(default=None, repr=False)

    # ------------------------------------------------------------------ statics
    @property
    def bearings(self) -> pd.DataFrame:
        """One row per bearing (pandas DataFrame).

        Columns: ``bearing`` (label), ``set``, ``x`` (m), ``axial_load`` (N, positive when the
        bearing is loaded in its own direction), ``radial_load`` (N), ``k_axial``,
        ``k_radial`` (N/m; radial = mean of k_yy and k_zz), ``k_yy``, ``k_zz`` (N/m),
        ``k_tilt`` (N m/rad), ``alpha_inner``, ``alpha_outer`` (rad, at the most heavily
        loaded ball), ``max_ball_load`` (N, largest inner or outer contact load),
        ``controlling`` (raceway of that ball), ``max_contact_pressure`` (Pa) and the
        bearing's ``contact_pressure_limit`` (Pa, 4.2 GPa by default, ISO 76),
        ``min_truncation_margin`` (m: the smallest distance from a contact-ellipse edge to a
        land edge over all balls and both rings; negative means the ellipse is cut by the
        land, see ``BearingState.truncation_margins``), ``lands_estimated`` (True when a land
        diameter is estimated, not given), ``loaded_balls`` (number of balls in contact).
        """
        import pandas as pd

        if "bearings" in self._cache:
            return self._cache["bearings"].copy()
        rows = []
        for b, st in zip(self.model.bearings, self.states):
            K = np.asarray(st.stiffness)
            Qi, Qo = st.Q_inner, st.Q_outer
            k = int(np.argmax(np.maximum(Qi, Qo)))
            ctrl = np.asarray(st._ctrl)
            rows.append({
                "bearing": b.label, "set": b.set_name, "x": b.x,
                "axial_load": float(b.direction * st.loads[0]),
                "radial_load": float(np.hypot(st.loads[1], st.loads[2])),
                "k_axial": float(K[0, 0]), "k_radial": float(0.5 * (K[1, 1] + K[2, 2])),
                "k_yy": float(K[1, 1]), "k_zz": float(K[2, 2]),
                "k_tilt": float(0.5 * (K[3, 3] + K[4, 4])),
                "alpha_inner": float(st.alpha_inner[k]), "alpha_outer": float(st.alpha_outer[k]),
                "max_ball_load": float(max(Qi.max(), Qo.max())),
                "Q_inner_max": float(Qi.max()), "Q_outer_max": float(Qo.max()),
                "controlling": "outer" if ctrl[k] == 0 else "inner",
                "max_contact_pressure": float(st.max_contact_pressure),
                "contact_pressure_limit": float(st.bearing.contact_pressure_limit),
                "min_truncation_margin": float(st.min_truncation_margin),
                "lands_estimated": bool(any(st.bearing.lands_estimated)),
                "loaded_balls": int(np.count_nonzero(Qi > 0.0)),
            })
        df = pd.DataFrame(rows)
        self._cache["bearings"] = df
        return df.copy()

    @property
    def sets(self) -> pd.DataFrame:
        """One row per bearing set: axial_load (N, per set), k_axial, k_radial (N/m, sums)."""
        df = self.bearings
        g = df.groupby("set", sort=False)
        out = g[["k_axial", "k_radial", "k_tilt"]].sum()
        out["axial_load"] = g["axial_load"].sum()
        out["radial_load"] = g["radial_load"].sum()
        return out.reset_index()

    def balls(self, bearing: str) -> pd.DataFrame:
        """Per-ball table of one bearing (label such as ``"front-1"``): see BearingState.balls."""
        labels = [b.label for b in self.model.bearings]
        if bearing not in labels:
            raise InputError("bearing", bearing, "one of " + ", ".join(labels))
        return self.states[labels.index(bearing)].balls

    def displacement(self, point: str) -> np.ndarray:
        """(u, v, w, theta_y, theta_z) of a named point (m, rad)."""
        return self.q[self.model.point_dofs(point)].copy()

    @property
    def nose_axial_displacement(self) -> float:
        """Axial displacement of the spindle nose relative to the housing front (m).

        Measured from the state where the bearings just touch (the seed's Fig. 9 measures
        it relative to the housing).
        """
        return float(self.displacement("nose")[0] - self.displacement("housing_nose")[0])

    def static_stiffness(self, point: str = "tool_tip", direction: str = "y") -> float:
        """Static stiffness at a named point for a small extra load (N/m, or N m/rad).

        The inverse of the static compliance ``(dR/dq)^-1`` at the point in ``direction``
        ('x', 'y', 'z', 'theta_y', 'theta_z'), with the bearings linearised at this operating
        point. On soft supports it is dominated by the rigid-body motion of the spindle; use
        a :class:`spindle_dyn.FlangeMount` for the stiffness a machine sees.
        """
        k, _ = _direction_pair(direction)
        dof = int(self.model.point_dofs(point)[k])
        e = np.zeros(self.model.n_dof)
        e[dof] = 1.0
        K = self.tangent
        seats = self.seat_correction
        if seats is not None:
            K = K + seats
        c = spla.spsolve(K.tocsc(), e)[dof]
        return float(1.0 / c)

    def deflection(self, beam: str = "shaft") -> pd.DataFrame:
        """Nodal displacements along a beam (DataFrame: x, u, v, w, theta_y, theta_z; m, rad)."""
        import pandas as pd

        asm = self.model.assembly
        bm = asm.meshes[asm.beam_index(beam)]
        d = self.q.reshape(-1, 5)[bm.nodes]
        return pd.DataFrame({"x": bm.mesh.x, "u": d[:, 0], "v": d[:, 1], "w": d[:, 2],
                             "theta_y": d[:, 3], "theta_z": d[:, 4]})

    def to_frame(self) -> pd.DataFrame:
        """The bearing table (same as :attr:`bearings`).

        Returns
        -------
        pandas.DataFrame
            One row per bearing (columns: see :attr:`bearings`).
        """
        return self.bearings

    def plot(self, ax: Axes | None = None, beam: str = "shaft") -> list[Artist]:
        """Static deflection (v, w) along a beam.

        Parameters
        ----------
        ax : matplotlib Axes, optional
            Created when omitted.
        beam : str
            'shaft', 'housing' or 'sleeve'.

        Returns
        -------
        list of matplotlib artists
        """
        from spindle_dyn.spindle.plot import plot_deflection

        return plot_deflection(self.deflection(beam), ax=ax)

    # ------------------------------------------------------------------ checks
    def residual(self) -> np.ndarray:
        """Static residual R(q) at the solution (N, N m)."""
        R, _, _ = self.model.residual(self.q, self.K0, self.F, self.rpm, self.spindle.switches,
                                      guesses=self.states, tangent=False)
        return R

    @property
    def tangent(self) -> sp.csr_matrix:
        """Static tangent stiffness dR/dq at the solution (sparse, N/m, N/rad, N m/rad)."""
        if "tangent" not in self._cache:
            _, K, _ = self.model.residual(self.q, self.K0, self.F, self.rpm, self.spindle.switches,
                                          guesses=self.states)
            self._cache["tangent"] = K
        return self._cache["tangent"]

    @property
    def axial_forces(self) -> np.ndarray:
        """Tensile axial force in every beam element (N), from the static solution."""
        return self.model.axial_forces(self.q)

    @property
    def dynamic_stiffness(self) -> sp.csr_matrix:
        """K_T of the linearised dynamics: the static tangent plus the geometric stiffness
        of the element axial forces (the preload path), seed eq. 44 (sparse); with elastic
        bearing seats (``Spindle.seat_stiffness``) the bearings' tangents are in series with
        them (:attr:`seat_correction`)."""
        if "dynamic_stiffness" not in self._cache:
            KP = self.model.geometric_stiffness(self.axial_forces)
            K = self.tangent + KP
            seats = self.seat_correction
            if seats is not None:
                K = K + seats
            self._cache["dynamic_stiffness"] = K.tocsr()
        return self._cache["dynamic_stiffness"]

    @property
    def seat_correction(self) -> sp.csr_matrix | None:
        """Change of the bearings' tangent from elastic outer-ring seats (sparse), or None for
        rigid seats: :meth:`spindle_dyn.spindle.model.SpindleModel.seat_correction`."""
        if "seat_correction" not in self._cache:
            self._cache["seat_correction"] = self.model.seat_correction(self.states)
        return self._cache["seat_correction"]

    def equilibrium(self) -> dict:
        """Global force and moment balance of the whole assembly.

        External loads + preload (self-balanced) + the shaft's centrifugal body force
        (Omega^2 M_C q, the seed's spin-softening term) = support reactions + the balls'
        inertial loads (the bearings' inner + outer ring forces, zero at standstill).

        Returns
        -------
        dict
            ``force`` (3,), ``moment`` (2,) imbalance (N, N m); ``relative`` = max imbalance /
            max(preload, largest load); ``axial_front``, ``axial_rear`` (N): axial loads
            carried by each set.
        """
        m = self.model
        asm = m.assembly
        node_x = np.concatenate([bm.mesh.x for bm in asm.meshes])
        reac = m.K_support @ self.q          # support spring forces on the housing
        ball = np.zeros(m.n_dof)
        for b, st in zip(m.bearings, self.states):
            ball[b.inner_dofs] += st.loads
            ball[b.outer_dofs] += st.outer_loads
        net = self.F - reac - ball
        sw = self.spindle.switches
        omega = rpm_to_omega(self.rpm)
        if sw.shaft_centrifugal and omega != 0.0:
            net = net + omega ** 2 * (m.MC_rot @ self.q)      # the seed's centrifugal body force
        v = net.reshape(-1, 5)
        force = v[:, :3].sum(axis=0)
        # moments about the origin (x = 0): M_y = sum(My) - sum(x Fz), M_z = sum(Mz) + sum(x Fy)
        my = v[:, 3].sum() - np.sum(node_x * v[:, 2])
        mz = v[:, 4].sum() + np.sum(node_x * v[:, 1])
        scale = max(self.preload, max((max(abs(c) for c in l) for l in self.loads.values()),
                                      default=0.0))
        sets = self.sets.set_index("set")["axial_load"].to_dict()
        return {"force": force, "moment": np.array([my, mz]),
                "relative": float(max(np.max(np.abs(force)), np.max(np.abs([my, mz]))) / scale),
                "axial_sets": sets}

    # ------------------------------------------------------------------ dynamics
    def linear(self, n_basis: int | None = None) -> "LinearSpindle":
        """The linearised dynamics at this operating point (cached per basis size).

        Parameters
        ----------
        n_basis : int, optional
            Undamped modes in the reduction basis (default ``LinearSpindle.N_BASIS``).
        """
        key = ("linear", n_basis)
        if key not in self._cache:
            self._cache[key] = LinearSpindle(self, n_basis=n_basis)
        return self._cache[key]

    def modes(self, n: int = 6, *, kind: str = "all") -> Modes:
        """Elastic modes at this operating point (rigid-body-like suspension modes excluded).

        Parameters
        ----------
        n : int
            Number of modes (lowest damped natural frequency first).
        kind : {'all', 'lateral', 'axial'}
            Which modes to count.

        Returns
        -------
        spindle_dyn.rotor.modal.Modes
            ``freq_hz`` (Hz, ascending), ``damping_ratio``, ``whirl``, ``shapes``.
        """
        return self.linear().modes(n, kind=kind)

    def frf(self, freq_hz: ArrayLike, out: str = "tool_tip", inp: str | None = None,
            direction: str | tuple[str, str] = "y") -> FRF:
        """Receptance between two named points (m/N, or rad/N m for rotations).

        Parameters
        ----------
        freq_hz : array_like
            Frequencies (Hz), >= 0.
        out, inp : str
            Named points (``"tool_tip"``, ``"nose"``, ...); ``inp`` defaults to ``out``.
        direction : str or pair
            ``'y'``, ``'z'``, ``'x'`` (axial), ``'theta_y'``, ``'theta_z'``, or a pair such as
            ``'yz'`` (response in y to a force in z).

        Returns
        -------
        spindle_dyn.frf.types.FRF
            Receptance (form ``'receptance'``), labelled ``"{out} / {inp} {direction} at
            {rpm} rpm"``. It behaves as its complex values, shape (n_freq,), in numpy
            (``np.abs(h)``, ``h[k]``, ``2 * h``): the bare array this method returned until
            release 0.2 is ``h.values``.
        """
        return self.linear().frf(freq_hz, out, out if inp is None else inp, direction)

    def to_statespace(self, inputs: Sequence[str] = ("tool_tip:y",),
                      outputs: Sequence[str] = ("tool_tip:y",)) -> StateSpace:
        """The linearised spindle at this operating point as a python-control ``StateSpace``.

        The reduced model of :meth:`linear` in first-order form, ``x = [q, q']`` on the Ritz
        basis ``Phi``: ``A = [[0, I], [-Mr^-1 Kr, -Mr^-1 Dr]]``, ``B = [0; Mr^-1 Phi_in^T]``,
        ``C = [Phi_out, 0]``, ``D = 0``; inputs are forces (N) or moments (N m), outputs
        displacements (m) or rotations (rad). Its frequency response is the receptance of
        :meth:`frf` (the same reduced model), for example for a controller design or active
        damping on the spindle.

        Parameters
        ----------
        inputs, outputs : sequence of str
            Channels as ``"point:direction"``, point a named point (``"tool_tip"``,
            ``"nose"``, ...) and direction one of ``x`` (axial), ``y``, ``z``, ``theta_y``,
            ``theta_z``; for example ``["tool_tip:y", "tool_tip:z"]``.

        Returns
        -------
        control.StateSpace
            Continuous time, with named inputs and outputs.

        Examples
        --------
        >>> import numpy as np, spindle_dyn as sd
        >>> op = sd.examples.seed_spindle().operating_point(rpm=0.0, preload=900.0)
        >>> ss = op.to_statespace(inputs=["tool_tip:y"], outputs=["tool_tip:y"])
        >>> f = np.array([500.0, 1000.0])
        >>> h = op.frf(f, out="tool_tip", direction="y")
        >>> bool(np.allclose(np.ravel(ss(2j * np.pi * f)), h.values, rtol=1e-9, atol=0.0))
        True
        """
        import control  # imported here: python-control loads slowly and is needed only here

        A, B, C, D = self.linear().state_space(inputs, outputs)
        return control.ss(A, B, C, D, inputs=[str(c) for c in inputs],
                          outputs=[str(c) for c in outputs])


class LinearSpindle:
    """Linearised dynamics at an operating point, on a reduced Ritz basis.

    Parameters
    ----------
    op : OperatingPoint
        The static state to linearise about.
    n_basis : int, optional
        Number of undamped modes in the basis (default ``N_BASIS``); static corrections at
        the named points are added to it.
    modes : (omega2, Phi), optional
        The ``n_basis`` lowest undamped modes of ``(K_T, M)`` when already known (a speed
        sweep's warm-started :func:`spindle_dyn.rotor.modal.warm_basis`); default computed.
    ritz : (omega2, Phi), optional
        The complete Ritz basis (modes and static corrections, ``Phi.T M Phi = I``, ``Phi.T
        K_T Phi = diag(omega2)``) when already known: a speed sweep's basis reused from a
        nearby speed and checked there (:func:`spindle_dyn.spindle.sweeps.speed_frf`); its
        ``n_basis`` lowest vectors count as the modes. Default built from ``modes``.

    Attributes
    ----------
    system : spindle_dyn.rotor.assembly.SystemMatrices
        Full matrices M, C (links), G (rotating parts), K = K_T.
    reduced : spindle_dyn.rotor.modal.ReducedModel
    lateral_number : ndarray of int
        Seed-style lateral mode number of each basis vector (0 for axial, suspension and
        static-correction vectors).
    suspension : ndarray of bool
        Basis modes that are rigid-body motions on the soft supports.
    """

    #: default number of undamped modes in the basis (plus static corrections)
    N_BASIS = 36

    def __init__(self, op: OperatingPoint, n_basis: int | None = None,
                 modes: tuple[np.ndarray, np.ndarray] | None = None, *,
                 ritz: tuple[np.ndarray, np.ndarray] | None = None):

        self.op = op
        m = op.model
        sp_ = op.spindle
        omega = rpm_to_omega(op.rpm)
        K = op.dynamic_stiffness
        if op.rpm == 0.0 or not sp_.switches.bearing_speed:
            # at standstill the bearings are conservative (Hertz potential): their tangent
            # is symmetric up to the round-off of the ball equilibria; symmetrise it
            K = (0.5 * (K + K.T)).tocsr()
            if sp_.linear_bearings:
                # but the cross-coupled terms of the spindle's own linear bearings (kyz != kzy)
                # are meant: keep their skew part
                Ku = m.user_link_stiffness(op.rpm)
                K = (K + 0.5 * (Ku - Ku.T)).tocsr()
        G = m.G_rot if sp_.switches.shaft_gyroscopic else sp.csr_matrix(K.shape)
        C = m.link_damping(op.rpm)
        C_joints = getattr(m, "C_joints", None)
        if C_joints is not None and C_joints.nnz:
            C = (C + C_joints).tocsr()
        self.system = SystemMatrices(M=m.M, C=C, G=G, K=K, omega=omega,
                                     node_dof=m.assembly.node_dof, assembly=m.assembly)
        nb = self.N_BASIS if n_basis is None else val.positive_int("n_basis", n_basis)
        nb = min(nb, m.n_dof - 10)
        if ritz is not None and np.shape(ritz[1]) == (m.n_dof, np.size(ritz[0])) and \
                np.size(ritz[0]) > nb:
            omega2, Phi = np.asarray(ritz[0], float), np.asarray(ritz[1], float)
            self.undamped = (omega2[:nb], Phi[:, :nb])
            self.n_static = int(omega2.size) - nb
        else:
            omega2, Phi = self._ritz_basis(nb, modes)
        self.lateral_number, self.suspension, self.axial = self._classify(omega2, Phi, nb)
        zeta = np.array([_zeta(sp_.damping, k) for k in self.lateral_number])
        rigid = omega2 < modal.rigid_threshold(self.system)
        self.reduced = modal.reduce(self.system, modal_damping=zeta[~rigid] if (~rigid).any() else 0.0,
                                    basis=(omega2, Phi))
        self.omega2, self.Phi = omega2, Phi

    def with_damping(self, spindle: Spindle) -> "LinearSpindle":
        """The same linearisation for a spindle that differs only in damping.

        ``spindle`` may change the modal damping (``damping``) and the joints' dashpots
        (``InterfaceJoint.damping``, ``rotational_damping``), nothing that changes the
        statics, the stiffness or the mass: the operating point, the Ritz basis and the mode
        numbering are reused and only the reduced damping matrix is rebuilt (a projection of
        the new ``C`` plus the new modal ratios). Equal to ``LinearSpindle`` of the new
        spindle's operating point up to the eigensolver's tolerance (the basis is the same).

        Parameters
        ----------
        spindle : Spindle

        Returns
        -------
        LinearSpindle
        """
        m = self.op.model.variant(spindle)
        if (m.K_joints != self.op.model.K_joints).nnz or \
                spindle.seat_stiffness != self.op.spindle.seat_stiffness:
            raise InputError("spindle", spindle.name or "spindle",
                             "a spindle that differs from this one in damping only (the joints' "
                             "stiffness and the seats are the same)")
        out = copy.copy(self)
        out.__dict__.pop("_modes_cache", None)
        kept = {k: v for k, v in self.op._cache.items()
                if k in ("tangent", "dynamic_stiffness", "seat_correction")}
        out.op = replace(self.op, spindle=spindle, model=m, _cache=kept)
        C = m.C_links
        if m.C_joints.nnz:
            C = (C + m.C_joints).tocsr()
        out.system = replace(self.system, C=C)
        zeta = np.array([_zeta(spindle.damping, k) for k in self.lateral_number])
        rigid = self.omega2 < modal.rigid_threshold(out.system)
        out.reduced = modal.reduce(out.system, modal_damping=zeta[~rigid] if (~rigid).any() else 0.0,
                                   basis=(self.omega2, self.Phi))
        return out

    # ------------------------------------------------------------------ basis
    def _ritz_basis(self, nb, modes=None):

        m = self.op.model
        Ks = 0.5 * (self.system.K + self.system.K.T)
        if modes is not None and np.shape(modes[1]) == (m.n_dof, nb):
            w, V = modes[0], modes[1]
        else:
            w, V = undamped_basis(m.M, Ks, nb)
        self.undamped = (w, V)
        # static corrections at the named points (y, z; and x at the nose and the tool tip), so
        # that the reduced model is exact statically there
        cols = []
        for name, dofs in m.points.items():
            for k in ((1, 2, 0) if name in ("nose", "tool_tip") else (1, 2)):
                cols.append(dofs[k])
        Fu = np.zeros((m.n_dof, len(cols)))
        Fu[cols, np.arange(len(cols))] = 1.0
        lu = spla.splu(Ks.tocsc())
        S = lu.solve(Fu)
        # M-orthogonalise against the modes (twice, for round-off), then normalise
        for _ in range(2):
            S = S - V @ (V.T @ (m.M @ S))
        S = S / np.sqrt(np.maximum(np.einsum("ij,ij->j", S, m.M @ S), 1e-300))
        B = np.hstack([V, S])
        # M-orthonormalise and Rayleigh-Ritz
        Mr = B.T @ (m.M @ B)
        Kr = B.T @ (Ks @ B)
        Mr = 0.5 * (Mr + Mr.T)
        Kr = 0.5 * (Kr + Kr.T)
        # drop near-dependent vectors
        ev, U = np.linalg.eigh(Mr)
        keep = ev > 1e-12 * ev.max()
        T = U[:, keep] / np.sqrt(ev[keep])
        import scipy.linalg as sla

        w2, Y = sla.eigh(T.T @ Kr @ T)
        Phi = B @ (T @ Y)
        self.n_static = int(keep.sum()) - nb
        return w2, Phi

    def _classify(self, omega2, Phi, nb):
        m = self.op.model
        M = m.M
        nd = m.assembly.node_dof
        ax_mask = nd == 0
        MPhi = M @ Phi
        ke_axial = np.einsum("ij,ij->j", Phi[ax_mask], MPhi[ax_mask])
        ke_total = np.einsum("ij,ij->j", Phi, MPhi)
        axial = ke_axial > 0.5 * ke_total
        susp = np.zeros(Phi.shape[1], dtype=bool)
        if m.soft_supports:
            se_sup = np.einsum("ij,ij->j", Phi, m.K_support @ Phi)
            se_tot = np.maximum(omega2, 1e-300)
            susp = se_sup > 0.5 * se_tot
        number = np.zeros(Phi.shape[1], dtype=int)
        lateral = np.flatnonzero(~axial & ~susp)
        # only the nb lowest Ritz vectors are modes (their span holds the exact lowest nb
        # modes); the static-correction vectors above them are not counted
        lateral = lateral[lateral < nb]
        number[lateral] = np.arange(lateral.size) // 2 + 1
        return number, susp, axial

    # ------------------------------------------------------------------ modes
    def _all_modes(self, kind):
        """All oscillatory modes of the reduced model (cached per kind)."""

        cache = self.__dict__.setdefault("_modes_cache", {})
        if kind not in cache:
            import warnings


            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                cache[kind] = modal.modes_from_reduced(self.reduced, None, kind)
            lam = self.reduced.eigenvalues()
            n_div = int(np.count_nonzero((np.abs(lam.imag) <= 1e-9 * np.abs(lam)) & (lam.real > 0)))
            # On soft supports the seed's centrifugal term -Omega^2 M_C also acts on the
            # rigid-body motion of the shaft, so the free-free suspension modes diverge at any
            # speed: a known artefact of the fixed-frame term (MODEL.md sec. 2), not reported.
            spurious = self.op.model.soft_supports and n_div <= 2 * int(self.suspension.sum())
            for w in caught:
                if spurious and issubclass(w.category, ChatterkitWarning) and \
                        "divergence instability" in str(w.message):
                    continue
                warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
        return cache[kind]

    def modes(self, n: int = 6, *, kind: str = "all") -> Modes:
        """Elastic modes (suspension modes excluded): see :meth:`OperatingPoint.modes`."""

        n = val.positive_int("n", n)
        allm = self._all_modes(kind)
        idx = np.flatnonzero(elastic_mode_mask(allm.eigenvalues, self.omega2, self.suspension))
        if n > idx.size:
            raise InputError("n", n, f"<= {idx.size} (elastic modes in the reduced model)")
        idx = idx[:n]
        return replace(allm, eigenvalues=allm.eigenvalues[idx], freq_hz=allm.freq_hz[idx],
                       damping_ratio=allm.damping_ratio[idx], whirl=allm.whirl[idx],
                       shapes=allm.shapes[idx], forward_fraction=allm.forward_fraction[idx])

    # ------------------------------------------------------------------ FRFs
    def _dofs(self, point, k):
        return int(self.op.model.point_dofs(point)[k])

    def receptance(self, freq_hz: ArrayLike, out_dofs: Sequence[int], in_dofs: Sequence[int]) -> np.ndarray:
        """Receptance matrix between global DOFs by modal superposition of the reduced model
        (the rotor core's :func:`spindle_dyn.rotor.response.frf_modal`).

        Parameters
        ----------
        freq_hz : array_like
            Frequencies (Hz), >= 0.
        out_dofs, in_dofs : sequence of int
            Global DOF indices.

        Returns
        -------
        ndarray, complex, shape (n_freq, n_out, n_in)
        """

        return frf_modal(None, freq_hz, np.atleast_1d(out_dofs), np.atleast_1d(in_dofs),
                         reduced=self.reduced, residual=False)

    def receptance_direct(self, freq_hz: ArrayLike, out_dofs: Sequence[int], in_dofs: Sequence[int],
                          full: bool = False) -> np.ndarray:
        """The same receptance by a direct solve: of the reduced model, or (``full=True``) of
        the full sparse model with the same modal damping ``C_m = M Phi diag(2 zeta omega)
        Phi^T M`` (the rotor core's :func:`spindle_dyn.rotor.response.frf_direct`).

        Parameters
        ----------
        freq_hz : array_like
            Frequencies (Hz), >= 0.
        out_dofs, in_dofs : sequence of int
            Global DOF indices.
        full : bool
            Solve the full model instead of the reduced one.

        Returns
        -------
        ndarray, complex, shape (n_freq, n_out, n_in)
        """
        f = val.finite_array("freq_hz", freq_hz, ndim=1, non_negative=True)
        out_dofs, in_dofs = np.atleast_1d(out_dofs), np.atleast_1d(in_dofs)
        if full:

            return frf_direct(None, f, out_dofs, in_dofs, reduced=self.reduced)
        red = self.reduced
        res = np.empty((f.size, out_dofs.size, in_dofs.size), dtype=complex)
        Po, Pi = red.Phi[out_dofs], red.Phi[in_dofs]
        for i, fi in enumerate(f):
            w = 2 * np.pi * fi
            A = red.Kr - w * w * red.Mr + 1j * w * red.Dr
            res[i] = Po @ np.linalg.solve(A, Pi.T)
        return res

    def frf(self, freq_hz: ArrayLike, out: str, inp: str, direction: str | tuple[str, str] = "y") -> FRF:
        """Receptance between named points as an FRF (see :meth:`OperatingPoint.frf`).

        Parameters
        ----------
        freq_hz : array_like
            Frequencies (Hz), >= 0, strictly increasing.
        out, inp : str
            Named points.
        direction : str or pair
            As for :meth:`OperatingPoint.frf`.

        Returns
        -------
        spindle_dyn.frf.types.FRF
        """
        ko, ki = _direction_pair(direction)
        h = self.receptance(freq_hz, [self._dofs(out, ko)], [self._dofs(inp, ki)])
        label = f"{out} / {inp} {_direction_label(direction)} at {float(self.op.rpm):g} rpm"
        return FRF(freq_hz, h[:, 0, 0], "receptance", label=label)

    def _channel_dofs(self, name, channels):
        if isinstance(channels, str):
            channels = [channels]
        try:
            channels = list(channels)
        except TypeError:
            raise InputError(name, channels, "a sequence of 'point:direction' strings") from None
        if not channels:
            raise InputError(name, channels, "at least one 'point:direction' channel")
        dofs = []
        for c in channels:
            if not isinstance(c, str) or c.count(":") != 1:
                raise InputError(name, c, "'point:direction', for example 'tool_tip:y'")
            point, direction = c.split(":")
            if direction not in _DIRS:
                raise InputError(name, c, "a direction of " + ", ".join(_DIRS))
            if point not in self.op.model.points:
                raise InputError(name, c, "a named point of " + ", ".join(self.op.model.points))
            dofs.append(self._dofs(point, _DIRS[direction]))
        return np.array(dofs, dtype=int)

    def state_space(self, inputs: Sequence[str], outputs: Sequence[str]) -> tuple[np.ndarray, ...]:
        """First-order matrices (A, B, C, D) of the reduced model between channels.

        Parameters
        ----------
        inputs, outputs : sequence of str
            ``"point:direction"`` channels (see :meth:`OperatingPoint.to_statespace`).

        Returns
        -------
        tuple of ndarray
            ``A`` (2 n_basis square, 1/s), ``B`` (2 n_basis x n_in), ``C`` (n_out x 2 n_basis),
            ``D`` (zeros, n_out x n_in), so that ``C (s I - A)^-1 B`` is the receptance (m/N).
        """
        di = self._channel_dofs("inputs", inputs)
        do = self._channel_dofs("outputs", outputs)
        red = self.reduced
        nb = red.n_basis
        A = red.state_matrix()
        B = np.zeros((2 * nb, di.size))
        B[nb:] = np.linalg.solve(red.Mr, red.Phi[di].T)
        C = np.zeros((do.size, 2 * nb))
        C[:, :nb] = red.Phi[do]
        return A, B, C, np.zeros((do.size, di.size))

    def receptance_matrix(self, freq_hz: ArrayLike, point: str = "tool_tip") -> np.ndarray:
        """2 x 2 receptance at a point in the stability frame (x = spindle y, y = spindle z).

        Returns
        -------
        ndarray, complex, shape (n_freq, 2, 2)
        """
        d = [self._dofs(point, 1), self._dofs(point, 2)]
        return self.receptance(freq_hz, d, d)

    def tool_modal_model(self, point: str = "tool_tip", n_pairs: int = 3,
                         selection: np.ndarray | None = None, freq_hz: ArrayLike | None = None,
                         max_freq_hz: float | None = None) -> tuple[ModalModel, np.ndarray]:
        """Real modal model of the dominant lateral modes at a point (for the stability methods).

        The complex modes of the gyroscopic system come in lateral pairs (backward and
        forward whirl; y and z at standstill). Each selected pair gives four real modes: both
        whirl modes, each once in x (= spindle y) and once in y (= spindle z), with the
        mode's natural frequency |lambda| and damping ratio -Re(lambda)/|lambda|. Their modal
        stiffnesses are fitted (non-negative least squares on the complex receptance) so that
        the model reproduces the direct receptances H_yy and H_zz of the full linearised model
        over the band of the selected modes. Cross terms (the skew gyroscopic coupling) are
        not represented.

        Parameters
        ----------
        point : str
            Named point.
        n_pairs : int
            Number of lateral pairs kept.
        selection : ndarray of int, optional
            Which lateral pairs (0-based, ascending frequency) to keep; default the
            ``n_pairs`` with the largest peak receptance at the point. Pass the selection of
            the first speed to keep the same modes at every speed.
        freq_hz : array_like, optional
            Frequencies (Hz) for the fit; default 400 points from 0.6 x the lowest to 1.25 x
            the highest selected natural frequency.
        max_freq_hz : float, optional
            Only pairs whose lower natural frequency is below this (Hz) are candidates for the
            automatic selection (the band the caller cares about).

        Returns
        -------
        model : spindle_dyn.ModalModel
            ``4 n_pairs`` modes.
        selection : ndarray of int
        """
        from scipy.optimize import nnls


        red = self.reduced
        lam, X, Xinv = red.state_eig()
        nb = red.n_basis
        d = [self._dofs(point, 1), self._dofs(point, 2)]
        Po = red.Phi[d] @ X[:nb]                                   # (2, 2nb)
        Pi = Xinv[:, nb:] @ np.linalg.inv(red.Mr) @ red.Phi[d].T   # (2nb, 2)
        A = np.stack([Po[0] * Pi[:, 0], Po[1] * Pi[:, 1]])          # residues yy, zz
        lam_l = self.modes(n=self._n_lateral_available(), kind="lateral").eigenvalues
        pos = np.flatnonzero(lam.imag > 0)
        idx = np.array([pos[np.argmin(np.abs(lam[pos] - l))] for l in lam_l])
        n_lat_pairs = idx.size // 2
        idx = idx[:2 * n_lat_pairs].reshape(n_lat_pairs, 2)
        pair_res = np.abs(A[:, idx].sum(axis=2)).sum(axis=0)       # (n_pairs,)
        pair_peak = pair_res / np.maximum(-lam[idx].real.mean(axis=1), 1e-12)
        if selection is None:
            cand = np.arange(n_lat_pairs)
            if max_freq_hz is not None:
                fl = np.abs(lam[idx[:, 0]]) / (2 * np.pi)
                inside = cand[fl <= val.positive("max_freq_hz", max_freq_hz)]
                cand = inside if inside.size else cand[:1]
            n_pairs = min(val.positive_int("n_pairs", n_pairs), cand.size)
            selection = np.sort(cand[np.argsort(pair_peak[cand])[::-1][:n_pairs]])
        selection = np.asarray(selection, dtype=int)
        if selection.size == 0 or selection.min() < 0 or selection.max() >= n_lat_pairs:
            raise InputError("selection", selection.tolist(), f"pairs in [0, {n_lat_pairs - 1}]")
        sel = idx[selection].ravel()                               # state indices
        wn = np.abs(lam[sel])
        zeta = -lam[sel].real / wn
        if freq_hz is None:
            f = np.linspace(0.6 * wn.min(), 1.25 * wn.max(), 400) / (2 * np.pi)
        else:
            f = val.finite_array("freq_hz", freq_hz, ndim=1, non_negative=True)
        H = self.receptance(f, d, d)                               # exact (reduced) model
        r = (2 * np.pi * f)[:, None] / wn[None, :]
        unit = 1.0 / (1.0 - r ** 2 + 2j * zeta[None, :] * r)        # (n_f, n_sel) per unit flexibility
        flex = np.zeros((2, sel.size))
        for c in (0, 1):
            Amat = np.vstack([unit.real, unit.imag])
            b = np.concatenate([H[:, c, c].real, H[:, c, c].imag])
            scale = np.max(np.abs(b)) or 1.0
            g, _ = nnls(Amat / scale, b / scale)
            flex[c] = g
        # a mode the fit switches off keeps a tiny flexibility (ModalModel needs k > 0)
        floor = 1e-9 * max(flex.max(), 1e-300)
        freq, zr, k, shapes = [], [], [], []
        for jj in range(sel.size):
            for c, shape in ((0, (1.0, 0.0)), (1, (0.0, 1.0))):
                freq.append(wn[jj] / (2 * np.pi))
                zr.append(zeta[jj])
                k.append(1.0 / max(flex[c, jj], floor))
                shapes.append(shape)
        mm = ModalModel(np.array(freq), np.array(zr), np.array(k), np.array(shapes),
                        label=f"{point} {self.op.rpm:g} rpm")
        return mm, selection

    def _n_lateral_available(self):
        return self.n_available("lateral")

    def n_available(self, kind: str = "all") -> int:
        """Number of elastic modes of ``kind`` in the reduced model (suspension modes excluded)."""

        allm = self._all_modes(kind)
        return int(np.count_nonzero(elastic_mode_mask(allm.eigenvalues, self.omega2, self.suspension)))


def _zeta(damping, number):

    if number <= 0:
        return damping["other"] if isinstance(damping, dict) else float(damping)
    return damping_for_mode(damping, int(number))


def elastic_mode_mask(eigenvalues: np.ndarray, omega2: np.ndarray,
                      suspension: np.ndarray) -> np.ndarray:
    """Which modes of a spindle model are elastic: the suspension modes of soft supports left out.

    On soft supports the rigid-body-like suspension modes (a few Hz at standstill) are not
    machine modes; at speed the fixed-frame centrifugal term makes them diverge (real eigenvalue
    pairs, omega^2 < 0 in the Ritz basis, MODEL.md sec. 2). A mode is elastic when it is
    oscillatory (``|Im lambda| > |Re lambda|``, damping ratio below 1/sqrt 2: the diverged pairs
    are not) and its natural frequency ``|lambda|`` is above 1.5 times the highest *oscillating*
    suspension frequency ``sqrt(max omega^2 > 0)``. (A cut on ``sqrt(max omega^2)`` of all
    suspension modes falls to a few Hz or NaN at speed; one on ``sqrt(max |omega^2|)`` grows with
    the speed and cuts genuine elastic modes: 418 Hz at 24,000 rpm on the seed spindle, whose
    lowest elastic mode there is at 272 Hz.) Without suspension modes every mode is elastic.

    Parameters
    ----------
    eigenvalues : ndarray, complex
        Eigenvalues of the modes (1/s).
    omega2 : ndarray
        Squared frequencies of the Ritz basis vectors ((rad/s)^2).
    suspension : ndarray of bool
        Which basis vectors are suspension modes.

    Returns
    -------
    ndarray of bool
        One per eigenvalue.
    """
    lam = np.asarray(eigenvalues)
    susp = np.asarray(suspension, dtype=bool)
    if not susp.any():
        return np.ones(lam.shape, dtype=bool)
    o2 = np.asarray(omega2)[susp]
    o2 = o2[o2 > 0.0]
    cut = 1.5 * np.sqrt(o2.max()) if o2.size else 0.0
    return (np.abs(lam.imag) > np.abs(lam.real)) & (np.abs(lam) > cut)
