"""Receptance coupling substructure analysis (RCSA) of spindles, holders and tools.

After Schmitz & Smith, *Machining Dynamics* (Springer 2009, ch. 6-7) and Park, Altintas &
Movahhedy (2003), "Receptance coupling for end mills", Int. J. Mach. Tools Manuf.
43:889-896. Substructures are coupled in one bending plane through coordinates that carry a
displacement and a rotation; the receptances between two coordinates form the 2 x 2 set::

    R_ij = [[H_ij, L_ij],      H: displacement / force (m/N),   L: displacement / moment (1/N)
            [N_ij, P_ij]]      N: rotation / force (rad/N),      P: rotation / moment (rad/(N m))

Sign convention: x runs along the spindle axis from the spindle into the tool (gauge line at
x = 0, tool tip at the largest x); the displacement v is along the FRF direction and the
rotation theta = dv/dx (the beam element's (v, theta_z) plane). Spindle-nose receptances
must use the same axes (a spindle model gives them with the spindle's x axis pointing at the
tool).

Coupling
--------
Substructures are joined by the dual (Lagrange-multiplier) frequency-based substructuring
formula (de Klerk, Rixen & Voormeeren 2008, AIAA J. 46:1169-1181), which for two
substructures is the RCSA formula of Schmitz & Smith (eq. 6.x):
``Y = Y_u - Y_u B^T (B Y_u B^T + Y_J)^-1 B Y_u``, ``Y_u`` the uncoupled block-diagonal receptance,
``B`` the signed Boolean compatibility matrix and ``Y_J`` the joint flexibility
(0 for a rigid joint; ``diag(1/(k_t + i omega c_t), 1/(k_r + i omega c_r))`` for a flexible one).

Beams
-----
Holders and tools are free-free Timoshenko beams built from
:func:`spindle_dyn.rotor.beam.element_matrices` (one bending plane), with hysteretic (structural)
damping ``K (1 + i eta)``; their receptances come from the complete undamped modal basis
(exact for this damping model), with the two rigid-body modes at zero frequency.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

import tooling as tl
from chatterkit import validation as val
from chatterkit.errors import ConvergenceError, InputError
from spindle_dyn.frf.modal_fit import fit_modal
from spindle_dyn.frf.modal_model import ModalModel
from spindle_dyn.frf.speed_dependent import SpeedDependentFRF
from spindle_dyn.frf.types import FRF
from spindle_dyn.rotor.beam import element_matrices
from spindle_dyn.rotor.material import Material

__all__ = ["ReceptanceSet", "Joint", "BeamModel", "couple", "tool_tip_receptances",
           "tool_tip_frf", "tool_tip_speed_frf", "inverse_rcsa", "spindle_nose_receptances",
           "spindle_base_receptances", "spindle_tool_tip_speed_frf", "tool_tip_speed_frf_planes"]

_PLANE = np.array([1, 4, 6, 9])      # v1, theta_z1, v2, theta_z2 inside the 10 x 10 element
_LATERAL = np.array([1, 2, 3, 4, 6, 7, 8, 9])     # v, w, theta_y, theta_z of both nodes


# ---------------------------------------------------------------------------- data types
@dataclass(frozen=True)
class ReceptanceSet:
    """Receptances between two coordinates (or at one) in one bending plane.

    Parameters
    ----------
    freq_hz : array_like, shape (n,)
        Frequencies (Hz), > 0, strictly increasing.
    h : array_like, complex, shape (n,)
        Displacement per force (m/N).
    l : array_like, complex, shape (n,), optional
        Displacement per moment (1/N); default ``n`` (reciprocity).
    n : array_like, complex, shape (n,), optional
        Rotation per force (rad/N); default ``l``.
    p : array_like, complex, shape (n,)
        Rotation per moment (rad/(N m)).
    label : str, optional
        Free text (for example ``"spindle nose, 12000 rpm"``).
    """

    freq_hz: np.ndarray
    h: np.ndarray
    l: np.ndarray | None = None
    n: np.ndarray | None = None
    p: np.ndarray | None = None
    label: str = ""

    def __post_init__(self):
        f = val.finite_array("freq_hz", self.freq_hz, ndim=1, positive=True, increasing=True)
        if self.l is None and self.n is None:
            raise InputError("l, n", None, "the cross receptances L (m/(N m)) and/or N (rad/N)")
        if self.p is None:
            raise InputError("p", None, "the rotational receptance P (rad/(N m))")
        vals = {}
        for name in ("h", "l", "n", "p"):
            v = getattr(self, name)
            if v is None:
                continue
            if isinstance(v, FRF):
                v = v.receptance
            v = val.finite_array(name, v, ndim=1, dtype=np.complex128)
            if v.size != f.size:
                raise InputError(name, f"{v.size} values", f"{f.size} values (one per frequency)")
            vals[name] = v
        vals.setdefault("l", vals.get("n"))
        vals.setdefault("n", vals.get("l"))
        for name, arr in [("freq_hz", f)] + list(vals.items()):
            arr = np.array(arr)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @classmethod
    def from_matrix(cls, freq_hz, R, label: str = "") -> "ReceptanceSet":
        """From an array of shape (n_freq, 2, 2): [[H, L], [N, P]]."""
        R = np.asarray(R)
        return cls(freq_hz, R[:, 0, 0], R[:, 0, 1], R[:, 1, 0], R[:, 1, 1], label)

    @property
    def matrix(self) -> np.ndarray:
        """[[H, L], [N, P]] as an array of shape (n_freq, 2, 2)."""
        out = np.empty((self.freq_hz.size, 2, 2), dtype=complex)
        out[:, 0, 0], out[:, 0, 1], out[:, 1, 0], out[:, 1, 1] = self.h, self.l, self.n, self.p
        return out

    @property
    def omega(self) -> np.ndarray:
        """Circular frequencies (rad/s)."""
        return 2.0 * np.pi * self.freq_hz

    def frf(self) -> FRF:
        """The displacement/force receptance H as an :class:`FRF` (m/N)."""
        return FRF(self.freq_hz, self.h, "receptance", self.label)

    def to_frame(self):
        """pandas DataFrame: freq_hz and real/imag of h, l, n, p."""
        import pandas as pd

        data = {"freq_hz": self.freq_hz}
        for name in ("h", "l", "n", "p"):
            v = getattr(self, name)
            data[f"{name}_real"], data[f"{name}_imag"] = v.real, v.imag
        return pd.DataFrame(data)

    def plot(self, ax=None):
        """Magnitude and phase of H; see :func:`spindle_dyn.rotor.plot.plot_frf`."""
        return self.frf().plot(ax=ax)


@dataclass(frozen=True)
class Joint:
    """A joint between two coordinates: translational and rotational springs and dampers.

    Parameters
    ----------
    k_t : float, optional
        Translational stiffness (N/m), >= 0; ``inf`` (default) for rigid, 0 for released
        (no connection in that direction).
    k_r : float, optional
        Rotational stiffness (N m/rad), >= 0; ``inf`` (default) for rigid, 0 for a pin
        (rotation free), as for a bearing without tilt stiffness.
    c_t : float, optional
        Translational viscous damping (N s/m), >= 0.
    c_r : float, optional
        Rotational viscous damping (N m s/rad), >= 0.
    """

    k_t: float = math.inf
    k_r: float = math.inf
    c_t: float = 0.0
    c_r: float = 0.0

    def __post_init__(self):
        for name in ("k_t", "k_r"):
            v = getattr(self, name)
            try:
                v = float(v)
            except (TypeError, ValueError):
                raise InputError(name, v, ">= 0 (0 released) or inf (rigid)") from None
            if not (v >= 0) or math.isnan(v):
                raise InputError(name, v, ">= 0 (0 released) or inf (rigid)")
            object.__setattr__(self, name, v)
        for name in ("c_t", "c_r"):
            object.__setattr__(self, name, val.non_negative(name, getattr(self, name)))

    @property
    def rigid(self) -> bool:
        """True when both directions are rigid."""
        return math.isinf(self.k_t) and math.isinf(self.k_r)

    @property
    def connected(self) -> tuple[bool, bool]:
        """Whether the translation and the rotation are connected (stiffness > 0)."""
        return (self.k_t > 0.0 or self.c_t > 0.0, self.k_r > 0.0 or self.c_r > 0.0)

    def flexibility(self, omega) -> np.ndarray:
        """Joint flexibility diag(1/(k_t + i omega c_t), 1/(k_r + i omega c_r)), (n, 2, 2)."""
        omega = np.asarray(omega, dtype=float)
        out = np.zeros((omega.size, 2, 2), dtype=complex)
        for i, (k, c) in enumerate(((self.k_t, self.c_t), (self.k_r, self.c_r))):
            if not math.isinf(k) and (k > 0.0 or c > 0.0):
                out[:, i, i] = 1.0 / (k + 1j * omega * c)
        return out


def _material(m) -> Material:
    if isinstance(m, Material):
        return m
    if all(hasattr(m, a) for a in ("E", "nu", "rho")):
        return Material(E=m.E, nu=m.nu, rho=m.rho, name=getattr(m, "name", ""))
    raise InputError("material", m, "a Material (E, nu, rho)")


def _layers(section):
    """(length, [(d_out, d_in, Material), ...]) of a BeamSection-like object or tuple."""
    if hasattr(section, "layers"):
        return float(section.length), [(do, di, _material(m)) for do, di, m in section.layers()]
    raise InputError("sections", section, "tooling.BeamSection objects")


# ---------------------------------------------------------------------------- beams
class BeamModel:
    """Free-free Timoshenko beam made of sections, for RCSA.

    Parameters
    ----------
    sections : sequence of tooling.BeamSection
        Sections from x = 0 outwards (m); a section with a core adds the core as a parallel
        beam on the same nodes.
    points : sequence of float
        Coordinates (x, m) where receptances are wanted; nodes are placed there.
    max_element_length : float, optional
        Largest element length (m), default 5 mm.
    loss_factor : float, optional
        Structural damping eta of the hysteretic model K (1 + i eta), >= 0 (default 0).
    shear, rotary_inertia : bool, optional
        Timoshenko shear and rotary inertia (default on).
    planes : {1, 2}, optional
        1 (default): the x-y plane, coordinates (v, theta_z = dv/dx), receptances from the
        modal basis. 2: both planes, coordinates (v, w, theta_y, theta_z) in the beam
        element's convention, with the gyroscopic and centrifugal matrices for a spinning
        beam (receptances by a direct solve).
    """

    def __init__(self, sections, points, *, max_element_length: float = 0.005,
                 loss_factor: float = 0.0, shear: bool = True, rotary_inertia: bool = True,
                 planes: int = 1):
        secs = [_layers(s) for s in sections]
        if not secs:
            raise InputError("sections", "empty", "at least one section")
        if planes not in (1, 2):
            raise InputError("planes", planes, "1 or 2")
        self.planes = int(planes)
        h = val.positive("max_element_length", max_element_length)
        self.loss_factor = val.non_negative("loss_factor", loss_factor)
        edges = np.concatenate(([0.0], np.cumsum([L for L, _ in secs])))
        self.length = float(edges[-1])
        pts = val.finite_array("points", points, ndim=1)
        if np.any(pts < -1e-12) or np.any(pts > self.length + 1e-12):
            raise InputError("points", pts.tolist(), f"positions in [0, {self.length:.6g}] m")
        self.points = np.clip(pts, 0.0, self.length)
        # node positions: section edges, points, subdivided to max_element_length
        key = np.unique(np.round(np.concatenate((edges, self.points)), 12))
        nodes = [key[0]]
        for a, b in zip(key[:-1], key[1:]):
            if b - a < 1e-12:
                continue
            n = max(1, int(math.ceil((b - a) / h - 1e-9)))
            nodes.extend(a + (b - a) * np.arange(1, n + 1) / n)
        self.node_x = np.array(nodes)
        n_node = self.node_x.size
        nd = 2 * self.planes                 # DOFs per node
        sel = _PLANE if self.planes == 1 else _LATERAL
        K = np.zeros((nd * n_node, nd * n_node))
        M = np.zeros_like(K)
        G = np.zeros_like(K)
        MC = np.zeros_like(K)
        sec_index = np.searchsorted(edges, 0.5 * (self.node_x[:-1] + self.node_x[1:])) - 1
        for e, (xa, xb) in enumerate(zip(self.node_x[:-1], self.node_x[1:])):
            L = xb - xa
            dofs = np.arange(nd * e, nd * e + 2 * nd)
            ix = np.ix_(dofs, dofs)
            for d_out, d_in, mat in secs[int(sec_index[e])][1]:
                em = element_matrices(L, d_out, d_in, mat, shear=shear, rotary_inertia=rotary_inertia)
                K[ix] += em.K[np.ix_(sel, sel)]
                M[ix] += em.M[np.ix_(sel, sel)]
                G[ix] += em.G[np.ix_(sel, sel)]
                MC[ix] += em.MC[np.ix_(sel, sel)]
        self.K, self.M, self.G, self.MC = K, M, G, MC
        self.point_nodes = np.array([int(np.argmin(np.abs(self.node_x - x))) for x in self.points])
        if self.planes == 1:
            # complete undamped modal basis; two rigid-body modes of the free-free plane beam
            from scipy.linalg import eigh

            lam, phi = eigh(K, M)
            lam[:2] = 0.0
            self.eigenvalues = lam              # omega_r^2 (rad/s)^2
            self._phi = phi                     # mass-normalised

    @property
    def mass(self) -> float:
        """Total mass (kg)."""
        ones = np.zeros(self.K.shape[0])
        ones[0::2 * self.planes] = 1.0
        return float(ones @ self.M @ ones)

    def point_dofs(self) -> np.ndarray:
        """DOF indices of each point's coordinate, flattened (2 or 4 per point)."""
        nd = 2 * self.planes
        return np.ravel([np.arange(nd * n, nd * n + nd) for n in self.point_nodes])

    def receptances(self, freq_hz, rpm: float = 0.0, *, gyroscopic: bool = True,
                    centrifugal: bool = False) -> np.ndarray:
        """Receptances between all points, (n_freq, c P, c P), c = 2 or 4 DOFs per point.

        Parameters
        ----------
        freq_hz : array_like
            Frequencies (Hz), > 0.
        rpm : float, optional
            Spin speed (rev/min) about +x (negative spins the other way); two planes only.
        gyroscopic, centrifugal : bool, optional
            Include Omega G and the seed's spin softening -Omega^2 MC (two planes only).
        """
        f = val.finite_array("freq_hz", freq_hz, ndim=1, positive=True)
        rpm = val.finite("rpm", rpm)
        if self.planes == 1:
            if rpm != 0.0:
                raise InputError("rpm", rpm, "0 for a one-plane beam (use planes=2 when spinning)")
            w2 = (2.0 * np.pi * f) ** 2
            ph = self._phi[self.point_dofs(), :]                   # (2P, n_modes)
            den = self.eigenvalues[None, :] * (1.0 + 1j * self.loss_factor) - w2[:, None]
            return np.einsum("pm,fm,qm->fpq", ph, 1.0 / den, ph, optimize=True)
        return self._solve(f, rpm, gyroscopic, centrifugal)

    def _solve(self, f, rpm, gyroscopic, centrifugal):
        """Direct solve of the banded dynamic stiffness at each frequency."""
        from scipy.linalg import solve_banded

        spin = 2.0 * np.pi * rpm / 60.0
        d = self.point_dofs()
        n = self.K.shape[0]
        bw = 4 * self.planes - 1                       # couplings reach the next node only
        E = np.zeros((n, d.size), dtype=complex)
        E[d, np.arange(d.size)] = 1.0
        Z0 = self.K * (1.0 + 1j * self.loss_factor)
        if centrifugal:
            Z0 = Z0 - spin ** 2 * self.MC
        Gs = spin * self.G if gyroscopic else np.zeros_like(self.G)

        def band(A):
            ab = np.zeros((2 * bw + 1, n), dtype=complex)
            for k in range(-bw, bw + 1):
                diag = np.diagonal(A, k)
                if k >= 0:
                    ab[bw - k, k:] = diag
                else:
                    ab[bw - k, :n + k] = diag
            return ab

        b0, bM, bG = band(Z0), band(self.M), band(Gs)
        out = np.empty((f.size, d.size, d.size), dtype=complex)
        for i, fi in enumerate(f):
            w = 2.0 * np.pi * fi
            x = solve_banded((bw, bw), b0 - w * w * bM + 1j * w * bG, E, check_finite=False)
            out[i] = x[d]
        return out

    def receptances_direct(self, freq_hz) -> np.ndarray:
        """Same as :meth:`receptances` at standstill by a direct solve (for checks).

        Parameters
        ----------
        freq_hz : array_like
            Frequencies (Hz), > 0.
        """
        f = val.finite_array("freq_hz", freq_hz, ndim=1, positive=True)
        return self._solve(f, 0.0, False, False)


# ---------------------------------------------------------------------------- coupling
def couple(receptances, connections, omega=None, *, dofs: int = 2) -> np.ndarray:
    """Couple substructures through coordinate pairs (dual / LM-FBS assembly).

    Parameters
    ----------
    receptances : sequence of ndarray, each (n_freq, 2 c_i, 2 c_i)
        Receptances of each substructure at its c_i coordinates (v, theta per coordinate).
    connections : sequence of (a, i, b, j, joint)
        Coordinate i of substructure a joined to coordinate j of substructure b through
        ``joint`` (a :class:`Joint`; None for rigid).
    omega : array_like, optional
        Circular frequencies (rad/s), needed for joints with damping.
    dofs : {2, 4}, optional
        DOFs per coordinate: 2 = (v, theta) in one plane (default); 4 = (v, w, theta_y,
        theta_z), both planes (joints act on v, w with k_t and on theta_y, theta_z with k_r).

    Returns
    -------
    ndarray, (n_freq, N, N)
        Coupled receptances of all coordinates, substructures in order (N = sum dofs c_i).
    """
    if dofs not in (2, 4):
        raise InputError("dofs", dofs, "2 or 4 DOFs per coordinate")
    kind = (0, 1) if dofs == 2 else (0, 0, 1, 1)       # translation or rotation
    Ys = [np.asarray(Y, dtype=complex) for Y in receptances]
    n_f = Ys[0].shape[0]
    sizes = [Y.shape[1] for Y in Ys]
    offsets = np.concatenate(([0], np.cumsum(sizes)))
    N = int(offsets[-1])
    Y = np.zeros((n_f, N, N), dtype=complex)
    for s, Ys_ in enumerate(Ys):
        if Ys_.shape != (n_f, sizes[s], sizes[s]):
            raise InputError(f"receptances[{s}]", f"shape {Ys_.shape}", f"({n_f}, {sizes[s]}, {sizes[s]})")
        Y[:, offsets[s]:offsets[s + 1], offsets[s]:offsets[s + 1]] = Ys_
    if not connections:
        return Y
    rows = []                      # (DOF of a, DOF of b, connection, 0 or 1)
    for c, (a, i, b, j, joint) in enumerate(connections):
        keep = (True, True) if joint is None else joint.connected
        for k in range(dofs):
            if keep[kind[k]]:
                rows.append((offsets[a] + dofs * i + k, offsets[b] + dofs * j + k, c, kind[k]))
    m = len(rows)
    if m == 0:
        return Y
    B = np.zeros((m, N))
    YJ = np.zeros((n_f, m, m), dtype=complex)
    if omega is None:
        if any(c[4] is not None and (c[4].c_t > 0 or c[4].c_r > 0) for c in connections):
            raise InputError("omega", None, "circular frequencies (rad/s) for damped joints")
        w = np.zeros(n_f)
    else:
        w = val.finite_array("omega", omega, ndim=1)
        if w.size != n_f:
            raise InputError("omega", f"{w.size} values", f"{n_f} values (one per frequency)")
    for r, (da, db, c, k) in enumerate(rows):
        B[r, da], B[r, db] = 1.0, -1.0
        joint = connections[c][4]
        if joint is not None and not joint.rigid:
            YJ[:, r, r] = joint.flexibility(w)[:, k, k]
    YB = Y @ B.T                                           # (n_f, N, m)
    S = B @ YB + YJ                                        # (n_f, m, m)
    return Y - YB @ np.linalg.solve(S, B @ Y)


# ---------------------------------------------------------------------------- tool tip
def _assembly_models(assembly, tool_joint, max_element_length, loss_factor):
    """Beam models of a tooling.ToolAssembly: one beam (rigid tool joint) or holder + tool."""
    if not all(hasattr(assembly, a) for a in ("holder_sections", "tool_sections", "tip_x")):
        raise InputError("assembly", type(assembly).__name__, "a tooling.ToolAssembly")
    kw = dict(max_element_length=max_element_length, loss_factor=loss_factor)
    if tool_joint is None or tool_joint.rigid:
        beam = BeamModel(assembly.sections(), [0.0, assembly.tip_x], **kw)
        return [beam], []
    holder = BeamModel(assembly.holder_sections(), [0.0, assembly.holder_face_x], **kw)
    tool = BeamModel(assembly.tool_sections(), [0.0, assembly.stick_out], **kw)
    return [holder, tool], [(1, 1, 2, 0, tool_joint)]


def _check_spindle(spindle, freq_hz=None):
    if not isinstance(spindle, ReceptanceSet):
        raise InputError("spindle", type(spindle).__name__, "a ReceptanceSet (H, L, N, P at the nose)")
    if freq_hz is not None and not np.array_equal(spindle.freq_hz, freq_hz):
        raise InputError("spindle.freq_hz", "different frequencies", "the same frequencies for every set")
    return spindle


def _tip_from_models(models, tool_connections, spindle_matrix, omega, spindle_joint):
    f_hz = omega / (2 * np.pi)
    Ys = [spindle_matrix] + [m.receptances(f_hz) for m in models]
    conns = [(0, 0, 1, 0, spindle_joint)] + list(tool_connections)
    Yc = couple(Ys, conns, omega)
    start = 2 + sum(Y.shape[1] for Y in Ys[1:-1])        # last substructure, its 2nd point
    tip = start + 2
    return Yc[:, tip:tip + 2, tip:tip + 2]


def tool_tip_receptances(assembly, spindle: ReceptanceSet, *, spindle_joint: Joint | None = None,
                         tool_joint: Joint | None = None, loss_factor: float = 0.0,
                         max_element_length: float = 0.005) -> ReceptanceSet:
    """Tool-tip receptances by coupling holder and tool to the spindle nose.

    Parameters
    ----------
    assembly : tooling.ToolAssembly
        Holder, tool and stick-out; x = 0 at the gauge line (coupled to the spindle nose).
    spindle : ReceptanceSet
        Spindle-nose receptances H11, L11, N11, P11 at the gauge line (measured, from
        :func:`inverse_rcsa` or from a spindle model).
    spindle_joint : Joint, optional
        Spindle-holder (taper) joint; default rigid.
    tool_joint : Joint, optional
        Holder-tool joint at the holder face; default rigid (tool and holder one beam).
    loss_factor : float, optional
        Structural damping of holder and tool, eta in K (1 + i eta) (default 0).
    max_element_length : float, optional
        Largest beam element (m), default 5 mm.

    Returns
    -------
    ReceptanceSet
        H, L, N, P at the tool tip.
    """
    _check_spindle(spindle)
    models, conns = _assembly_models(assembly, tool_joint, max_element_length, loss_factor)
    tip = _tip_from_models(models, conns, spindle.matrix, spindle.omega, spindle_joint)
    return ReceptanceSet.from_matrix(spindle.freq_hz, tip, label="tool tip")


def tool_tip_frf(assembly, spindle: ReceptanceSet, **options) -> FRF:
    """Tool-tip direct receptance H (m/N) by RCSA; options as :func:`tool_tip_receptances`.

    Parameters
    ----------
    assembly : tooling.ToolAssembly
        Holder, tool and stick-out.
    spindle : ReceptanceSet
        Spindle-nose receptances at the gauge line.
    **options
        ``spindle_joint``, ``tool_joint``, ``loss_factor``, ``max_element_length``.
    """
    return tool_tip_receptances(assembly, spindle, **options).frf()


def tool_tip_speed_frf(assembly, rpm, spindle_x, spindle_y=None, *,
                       spindle_joint: Joint | None = None, tool_joint: Joint | None = None,
                       loss_factor: float = 0.0, max_element_length: float = 0.005,
                       n_modes: int | None = None):
    """Tool-tip FRFs at each spindle speed, from spindle-nose receptances per rpm.

    Holder and tool are non-rotating free-free beams (their gyroscopic terms are neglected),
    so their receptances are computed once; only the coupling is repeated per speed.
    Directions are coupled separately (cross receptances xy, yx are zero).

    Parameters
    ----------
    assembly : tooling.ToolAssembly
        Holder, tool and stick-out.
    rpm : array_like, shape (n_rpm,)
        Spindle speeds (rev/min), increasing.
    spindle_x : sequence of ReceptanceSet
        Spindle-nose receptances in the x (feed) direction, one per rpm, same frequencies.
    spindle_y : sequence of ReceptanceSet, optional
        The same in y; default ``spindle_x`` (axisymmetric spindle).
    spindle_joint, tool_joint, loss_factor, max_element_length : optional
        As for :func:`tool_tip_receptances`.
    n_modes : int, optional
        When given, fit this many modes per direction at every rpm
        (:func:`spindle_dyn.fit_modal`) and attach the modal models (for the time-domain and
        discretization methods).

    Returns
    -------
    SpeedDependentFRF
        Tool-tip receptance matrices (n_rpm, n_freq, 2, 2), m/N.
    """

    r = val.finite_array("rpm", rpm, ndim=1, non_negative=True, increasing=True)
    sx = list(spindle_x)
    sy = sx if spindle_y is None else list(spindle_y)
    for name, s in (("spindle_x", sx), ("spindle_y", sy)):
        if len(s) != r.size:
            raise InputError(name, f"{len(s)} sets", f"{r.size} ReceptanceSets (one per rpm)")
    f = _check_spindle(sx[0]).freq_hz
    for s in sx + sy:
        _check_spindle(s, f)
    models, conns = _assembly_models(assembly, tool_joint, max_element_length, loss_factor)
    omega = 2 * np.pi * f
    # beam receptances once, then one batched coupling over (rpm x frequency)
    Ybeams = [m.receptances(f) for m in models]

    def tips(sets):
        S = np.concatenate([s.matrix for s in sets])             # (n_rpm * n_f, 2, 2)
        Ys = [S] + [np.tile(Y, (len(sets), 1, 1)) for Y in Ybeams]
        Yc = couple(Ys, [(0, 0, 1, 0, spindle_joint)] + conns, np.tile(omega, len(sets)))
        start = 2 + sum(Y.shape[1] for Y in Ybeams[:-1]) + 2
        return Yc[:, start, start].reshape(len(sets), f.size)

    hx = tips(sx)
    hy = hx if spindle_y is None else tips(sy)
    values = np.zeros((r.size, f.size, 2, 2), dtype=complex)
    values[:, :, 0, 0], values[:, :, 1, 1] = hx, hy
    modal = None
    if n_modes is not None:

        modal = []
        for i, rpm_i in enumerate(r):
            try:
                mx = fit_modal(FRF(f, hx[i]), n_modes, direction="x")
                my = mx.in_direction("y") if spindle_y is None else \
                    fit_modal(FRF(f, hy[i]), n_modes, direction="y")
            except ConvergenceError as exc:
                raise ConvergenceError(f"modal fit of the tool-tip FRF failed: {exc}",
                                       exc.iterations, exc.residual,
                                       where=f"{rpm_i:g} rpm") from exc
            modal.append(ModalModel.combine(mx, my, label=f"tool tip {rpm_i:g} rpm"))
    return SpeedDependentFRF(r, f, values, modal=modal, point="tool_tip")


# ---------------------------------------------------------------------------- inverse RCSA
def inverse_rcsa(blank_sections, x1: float, x2: float, h11, h12, h22, *,
                 loss_factor: float = 0.0, max_element_length: float = 0.005) -> ReceptanceSet:
    """Receptances of an unknown base (spindle nose, or spindle + holder) from tap tests on a
    known blank clamped to it (inverse RCSA; Schmitz & Smith 2009 sec. 7.3 "spindle-holder
    base subassembly", Park, Altintas & Movahhedy 2003).

    The blank (a beam from x = 0 at the base to its free end) is joined rigidly to the base at
    x = 0. With three translational measurements on the assembly, the direct FRFs H11 at x1,
    H22 at x2 and the cross FRF H12, the coupling equation
    ``G_ab = R_ab - r_a^T X r_b`` (R: free-free blank, r_a its receptances between point a and
    the base coordinate, X = (R_bb + R_base)^-1, symmetric) is linear in the three entries of
    X at each frequency, which gives R_base = X^-1 - R_bb, rotations included.

    Parameters
    ----------
    blank_sections : sequence of tooling.BeamSection
        The known blank from the base outwards (m).
    x1, x2 : float
        Measurement positions on the blank (m from the base), distinct.
    h11, h12, h22 : FRF or array_like, complex
        Measured receptances of the assembly (m/N): direct at x1, cross, direct at x2.
    loss_factor : float, optional
        Structural damping of the blank model.
    max_element_length : float, optional
        Largest element (m).

    Returns
    -------
    ReceptanceSet
        H, L, N, P of the base at the coupling point.
    """
    freq = None
    vals = []
    for name, v in (("h11", h11), ("h12", h12), ("h22", h22)):
        if isinstance(v, FRF):
            freq = v.freq_hz if freq is None else freq
            v = v.receptance
        vals.append(val.finite_array(name, v, ndim=1, dtype=np.complex128))
    if freq is None:
        raise InputError("h11", "arrays without frequencies", "FRF objects (with freq_hz)")
    if any(v.size != freq.size for v in vals):
        raise InputError("h12", "different lengths", "three FRFs at the same frequencies")
    x1, x2 = val.finite("x1", x1), val.finite("x2", x2)
    if abs(x1 - x2) < 1e-9:
        raise InputError("x2", x2, f"a position different from x1 = {x1}")
    blank = BeamModel(blank_sections, [0.0, x1, x2], max_element_length=max_element_length,
                      loss_factor=loss_factor)
    R = blank.receptances(freq)                                   # coords: base, 1, 2
    a1, a2 = R[:, 2, 0:2], R[:, 4, 0:2]                            # r_a = R[a_v, base (v, th)]

    def row(a, b):
        return np.stack([a[:, 0] * b[:, 0], a[:, 0] * b[:, 1] + a[:, 1] * b[:, 0],
                         a[:, 1] * b[:, 1]], axis=1)

    A = np.stack([row(a1, a1), row(a1, a2), row(a2, a2)], axis=1)   # (n_f, 3, 3)
    rhs = np.stack([R[:, 2, 2] - vals[0], R[:, 2, 4] - vals[1], R[:, 4, 4] - vals[2]], axis=1)
    x = np.linalg.solve(A, rhs[..., None])[..., 0]
    X = np.empty((freq.size, 2, 2), dtype=complex)
    X[:, 0, 0], X[:, 0, 1], X[:, 1, 0], X[:, 1, 1] = x[:, 0], x[:, 1], x[:, 1], x[:, 2]
    base = np.linalg.inv(X) - R[:, 0:2, 0:2]
    return ReceptanceSet.from_matrix(freq, base, label="base (inverse RCSA)")


# ---------------------------------------------------------------------------- from a model
def spindle_nose_receptances(rotor, x: float, freq_hz, rpm: float = 0.0, *, beam=None,
                             direction: str = "y", **frf_options) -> ReceptanceSet:
    """Spindle-nose receptances H, L, N, P of a :class:`spindle_dyn.Rotor` at position x.

    Uses ``rotor.frf`` with the translational DOF ``direction`` ('y' or 'z') and the matching
    rotation (theta_z for y, -theta_y for z, so that theta = dv/dx in both planes).

    Parameters
    ----------
    rotor : spindle_dyn.Rotor
        The spindle model (without the holder and tool), its x axis pointing at the tool.
    x : float
        Nose position (m) on ``beam``.
    freq_hz : array_like
        Frequencies (Hz), > 0.
    rpm : float, optional
        Spindle speed (rev/min).
    beam : str, optional
        Beam name (default the first beam).
    direction : {'y', 'z'}, optional
        Bending plane.
    **frf_options
        Passed to ``rotor.frf`` (``method``, ``modal_damping``, ``n_basis``).

    Returns
    -------
    ReceptanceSet
    """
    if direction not in ("y", "z"):
        raise InputError("direction", direction, "'y' or 'z'")
    if not hasattr(rotor, "frf"):
        raise InputError("rotor", type(rotor).__name__, "a spindle_dyn.Rotor with .frf")
    rot, sign = ("theta_z", 1.0) if direction == "y" else ("theta_y", -1.0)
    f = val.finite_array("freq_hz", freq_hz, ndim=1, positive=True, increasing=True)

    def pt(d):
        return (x, d) if beam is None else (beam, x, d)

    h = rotor.frf(rpm, f, pt(direction), pt(direction), **frf_options)
    l_ = sign * rotor.frf(rpm, f, pt(direction), pt(rot), **frf_options)
    n_ = sign * rotor.frf(rpm, f, pt(rot), pt(direction), **frf_options)
    p = rotor.frf(rpm, f, pt(rot), pt(rot), **frf_options)
    return ReceptanceSet(f, np.asarray(h), np.asarray(l_), np.asarray(n_), np.asarray(p),
                         label=f"nose x={x:g} m, {rpm:g} rpm")


def _taper_stub(spindle):
    """The holder's taper shank alone (1 mm stub of 0.5 g outside the nose) for ``spindle``."""

    if spindle.tool is not None:
        taper = spindle.tool.holder.taper_sections
    else:
        taper = tl.TAPERS[spindle.interface].taper_sections()
    L = 1e-3
    holder = tl.ToolHolder("taper stub", sections=[tl.BeamSection(L, 0.011, 0.010)],
                           taper=spindle.interface, clamping="other", bore_diameter=0.010,
                           bore_depth=L, taper_sections=taper)
    tool = tl.Tool(tl.EndMill(0.010, 2, flute_length=L), overall_length=3 * L)
    return tl.ToolAssembly(holder, tool, 2 * L)


def spindle_base_receptances(spindle, freq_hz, rpm: float = 0.0, *, direction: str = "y",
                             preload: float = 900.0) -> ReceptanceSet:
    """Spindle-nose receptances of a :class:`spindle_dyn.Spindle` with the holder taper fitted.

    The spindle model fuses the holder's taper shank into the spindle nose; the matching RCSA
    base is the spindle with that taper shank and nothing outside the nose (the "spindle +
    holder taper" base of Schmitz & Smith 2009, ch. 7). This builds that variant (a 1 mm,
    0.5 g stub stands in for the outside part), solves the operating point at ``rpm`` and
    returns H, L, N, P at the nose in RCSA axes: the spindle's x points into the spindle, so
    the cross terms of the y plane change sign (theta = dv/dx with x towards the tool).

    Parameters
    ----------
    spindle : spindle_dyn.Spindle
        The spindle; its tool (if any) supplies the taper shank, else its interface does.
    freq_hz : array_like
        Frequencies (Hz), > 0, increasing.
    rpm : float, optional
        Spindle speed (rev/min).
    direction : {'y', 'z'}, optional
        Spindle direction (the stability frame's x is the spindle's y, its y the spindle's z).
    preload : float, optional
        Preload (N), as for ``Spindle.operating_point``.

    Returns
    -------
    ReceptanceSet
    """
    if direction not in ("y", "z"):
        raise InputError("direction", direction, "'y' or 'z'")
    f = val.finite_array("freq_hz", freq_hz, ndim=1, positive=True, increasing=True)
    op = spindle.with_tool(_taper_stub(spindle)).operating_point(rpm=rpm, preload=preload)
    rot, sign = ("theta_z", -1.0) if direction == "y" else ("theta_y", 1.0)
    H = op.frf(f, "nose", direction=direction)
    L = sign * op.frf(f, "nose", direction=(direction, rot))
    N = sign * op.frf(f, "nose", direction=(rot, direction))
    P = op.frf(f, "nose", direction=rot)
    return ReceptanceSet(f, H, L, N, P, label=f"{spindle.name} nose, {float(rpm):g} rpm")


# RCSA axes from the spindle model's axes: x' = -x, y' = y, z' = -z (a half turn about y), so
# (v, w, theta_y, theta_z)' = T (v, w, theta_y, theta_z) and the spin about x' is -Omega.
_T4 = np.diag([1.0, -1.0, 1.0, -1.0])


def _base_matrix4(spindle, f, rpm, preload):
    """4 x 4 nose receptances (v, w, theta_y, theta_z) of the taper-fitted spindle, RCSA axes."""
    op = spindle.with_tool(_taper_stub(spindle)).operating_point(rpm=rpm, preload=preload)
    d = [int(i) for i in op.model.point_dofs("nose")[1:5]]
    Y = op.linear().receptance(f, d, d)
    return _T4 @ Y @ _T4


def tool_tip_speed_frf_planes(assembly, rpm, freq_hz, nose, *, axes: str = "spindle",
                              spindle_joint: Joint | None = None,
                              tool_joint: Joint | None = None, loss_factor: float = 0.0,
                              max_element_length: float = 0.005, gyroscopic: bool = True,
                              centrifugal: bool = False):
    """Tool-tip FRFs per rpm by RCSA in both bending planes, from 4 x 4 nose receptances.

    Holder and tool are spinning free-free beams (:class:`BeamModel` with ``planes=2``); the
    nose receptances carry the spindle's own speed effects and y-z cross terms.

    Parameters
    ----------
    assembly : tooling.ToolAssembly
        Holder, tool and stick-out.
    rpm : array_like, shape (n_rpm,)
        Spindle speeds (rev/min), increasing.
    freq_hz : array_like, shape (n_freq,)
        Frequencies (Hz), > 0.
    nose : array_like, complex, shape (n_rpm, n_freq, 4, 4)
        Nose receptances between (v, w, theta_y, theta_z) (m/N, 1/N, rad/(N m)).
    axes : {'spindle', 'rcsa'}, optional
        Axes of ``nose``: ``'spindle'`` (default) the spindle model's (x from the nose into
        the spindle, theta_z = dv/dx, theta_y = -dw/dx, spin +rpm about +x); ``'rcsa'`` x from
        the spindle into the tool (the holder/tool beam's axes, spin -rpm about +x).
    spindle_joint, tool_joint, loss_factor, max_element_length : optional
        As for :func:`tool_tip_receptances`.
    gyroscopic, centrifugal : bool, optional
        Gyroscopic and spin-softening matrices of the holder and tool beams.

    Returns
    -------
    SpeedDependentFRF
        Tool-tip receptances (n_rpm, n_freq, 2, 2) in the spindle's y, z (the stability
        frame's x, y), cross terms included (m/N).
    """

    if axes not in ("spindle", "rcsa"):
        raise InputError("axes", axes, "'spindle' or 'rcsa'")
    f = val.finite_array("freq_hz", freq_hz, ndim=1, positive=True, increasing=True)
    r = val.finite_array("rpm", rpm, ndim=1, non_negative=True, increasing=True)
    Y = val.finite_array("nose", nose, dtype=np.complex128)
    if Y.shape != (r.size, f.size, 4, 4):
        raise InputError("nose", f"array of shape {Y.shape}", f"shape ({r.size}, {f.size}, 4, 4)")
    if axes == "spindle":
        Y = _T4 @ Y @ _T4
    kw = dict(max_element_length=max_element_length, loss_factor=loss_factor, planes=2)
    if tool_joint is None or tool_joint.rigid:
        models = [BeamModel(assembly.sections(), [0.0, assembly.tip_x], **kw)]
        conns = []
    else:
        models = [BeamModel(assembly.holder_sections(), [0.0, assembly.holder_face_x], **kw),
                  BeamModel(assembly.tool_sections(), [0.0, assembly.stick_out], **kw)]
        conns = [(1, 1, 2, 0, tool_joint)]
    omega = 2 * np.pi * f
    values = np.empty((r.size, f.size, 2, 2), dtype=complex)
    for i, rpm_i in enumerate(r):
        beams = [m.receptances(f, -float(rpm_i), gyroscopic=gyroscopic, centrifugal=centrifugal)
                 for m in models]
        Yc = couple([Y[i]] + beams, [(0, 0, 1, 0, spindle_joint)] + conns, omega, dofs=4)
        tip = 4 + sum(B.shape[1] for B in beams[:-1]) + 4
        H = Yc[:, tip:tip + 2, tip:tip + 2]                 # (v', w') at the tip
        values[i] = _T4[:2, :2] @ H @ _T4[:2, :2]           # back to spindle y, z
    return SpeedDependentFRF(r, f, values, point="tool_tip")


def spindle_tool_tip_speed_frf(spindle, freq_hz, rpm, *, assembly=None, preload: float = 900.0,
                               spindle_joint: Joint | None = None,
                               tool_joint: Joint | None = None, loss_factor: float = 0.0,
                               max_element_length: float = 0.005):
    """Tool-tip FRFs of a :class:`spindle_dyn.Spindle` with any holder and tool, by RCSA in
    both bending planes at every speed.

    The base is the spindle with the holder taper fitted (see
    :func:`spindle_base_receptances`), 4 x 4 at the nose (v, w, theta_y, theta_z) including its
    gyroscopic cross terms; holder and tool are spinning free-free beams with their own
    gyroscopic (and, when the spindle's switches include it, centrifugal) matrices
    (:func:`tool_tip_speed_frf_planes`). So a new tool or stick-out needs one spindle solve
    per speed, not a new spindle model.

    Parameters
    ----------
    spindle : spindle_dyn.Spindle
        The spindle (its tool, if any, is replaced by ``assembly``).
    freq_hz : array_like
        Frequencies (Hz), > 0, increasing.
    rpm : array_like
        Spindle speeds (rev/min), increasing.
    assembly : tooling.ToolAssembly, optional
        Holder, tool and stick-out; default ``spindle.tool``.
    preload : float, optional
        Preload (N) for the operating points.
    spindle_joint, tool_joint : Joint, optional
        Taper joint and holder-tool joint (default rigid).
    loss_factor : float, optional
        Structural damping of holder and tool.
    max_element_length : float, optional
        Largest beam element of holder and tool (m).

    Returns
    -------
    SpeedDependentFRF
        Tool-tip receptances (n_rpm, n_freq, 2, 2) in the stability frame (x = spindle y,
        y = spindle z), cross terms included (m/N).
    """
    asm = spindle.tool if assembly is None else assembly
    if asm is None:
        raise InputError("assembly", None, "a tooling.ToolAssembly (the spindle has no tool)")
    f = val.finite_array("freq_hz", freq_hz, ndim=1, positive=True, increasing=True)
    r = val.finite_array("rpm", rpm, ndim=1, non_negative=True, increasing=True)
    base = spindle if assembly is None else spindle.with_tool(asm)
    nose = np.stack([_base_matrix4(base, f, float(x), preload) for x in r])
    sw = spindle.switches
    return tool_tip_speed_frf_planes(asm, r, f, nose, axes="rcsa", spindle_joint=spindle_joint,
                                     tool_joint=tool_joint, loss_factor=loss_factor,
                                     max_element_length=max_element_length,
                                     gyroscopic=sw.shaft_gyroscopic,
                                     centrifugal=sw.shaft_centrifugal)
