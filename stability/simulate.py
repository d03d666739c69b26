"""Time-domain simulation of regenerative milling: forces, vibration, surface location error and
chatter detection, for one cut (:func:`simulate`) or an (rpm, depth) grid (:func:`simulate_grid`).

Physics after Tlusty and Schmitz & Smith (*Machining Dynamics*, 2nd ed., Springer 2019, the
time-domain milling simulation): tooth-angle stepping, a surface table so
that the chip thickness is taken from the surface left by whichever earlier tooth cut last
(several revolutions back when teeth miss), no force when the chip thickness is not positive
(the tool leaves the cut), any number of modes (each propagated exactly over a step), helix by
axial slices, variable pitch, per-tooth radial runout, edge forces. The loop itself is
:func:`stability._simulate_kernels.milling_kernel` for real modes;
complex modes (``ComplexModalModel``, any 2x2 residue: the gyroscopic tool-point modes of a
spindle model at speed with their cross terms) run on the first-order blocks of their
``state_space()``, the realisation the lobes use, in
:func:`stability._simulate_block_kernels.milling_kernel_blocks` (:func:`discretize_state_space`),
and so do the general cutters (per-slice coefficients; real modes as one block each).

Chatter detection (Honeycutt & Schmitz 2016, "A new metric for automated stability
identification in time domain milling simulation", J. Manuf. Sci. Eng. 138(7):074501):
the displacement is sampled once per forcing period -- once per *tooth* period for a uniform
pitch cutter without runout (with an even number of teeth a once-per-revolution sample cannot
see period-doubling chatter, which repeats every revolution), once per revolution otherwise --
over the analysis window (the last half of the revolutions by default). Stable (forced,
periodic) vibration gives identical samples; chatter does not. The metric is

    M = (1 / n) sum_i |s_i - s_{i-1}|     (s_i = (x, y) at the i-th sample, m)

normalised by the larger peak-to-peak displacement in the window, so that it is
dimensionless and does not scale with the cut: ``metric = M / max(ptp x, ptp y)``; ``trend``
is the mean |s_i - s_{i-1}| over the second half of the window over that of the first half
(< 1: a transient dying away). The force spectrum over the same window (an integer number of
forcing periods, so the tooth-passing (or spindle) harmonics fall exactly on FFT bins) with
those harmonics removed gives the dominant chatter frequency and ``spectral_metric``, the share
of the force signal energy (mean force included) outside the harmonics.

Verdict (:func:`chatter_verdict`): chatter when ``metric > 0.01`` (samples do not repeat) and
either ``trend > 0.95`` (the non-periodic motion persists or grows) or ``spectral_metric > 0.1``
with ``trend > 0.3`` (a large non-periodic share that is not dying quickly: chaotic chatter
fluctuates, so its trend scatters around 1). Chosen against semi-discretization, leaving out
points within 10% of the boundary, on the Insperger & Stepan (2004) 1-DOF benchmark (15 speeds x
24 depths, 329 points: all agree at 30, 60 and 100 revolutions and at 64 and 128 steps per
tooth) and on a symmetric 2-DOF slotting case (54 points, all agree). Observed: stable points
spectral <= 0.055 and trend <= 0.93 (30 revolutions; <= 0.84 at 60), chatter points spectral
>= 0.19 or trend >= 1.03. The metric alone misreads stable cuts whose start-up transient has not
decayed (up to 0.2 after 60 revolutions near a lobe), so it is never used alone. Points within
a few percent of the boundary need many more revolutions to be judged; no fixed-length
simulation decides them reliably.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from chatterkit import validation as val
from chatterkit.deprecation import RenamedKeyDict, renamed_fields
from chatterkit.errors import ChatterkitWarning, InputError
from spindle_dyn.frf.complex_modes import ComplexModalModel
from spindle_dyn.frf.modal_model import ModalModel
from spindle_dyn.frf.speed_dependent import SpeedDependentFRF
from stability._simulate_kernels import milling_kernel, milling_loop_numpy
from stability._simulate_kernels import milling_kernel_pd, milling_loop_pd_numpy
from stability import process_damping as _pd
from stability._simulate_block_kernels import milling_kernel_blocks, milling_loop_blocks_numpy
from stability.directional import slice_coefficients, slice_engagement
from stability.cut import Cut
from stability.feed_direction import rotate_dynamics

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Sequence
    from concurrent.futures import Executor
    from matplotlib.artist import Artist
    from matplotlib.axes import Axes
    from numpy.typing import ArrayLike
    import pandas as pd
    from typing import Any

#: Normalised Honeycutt-Schmitz metric above which the once-per-period samples are taken as
#: not repeating (1% of the vibration peak-to-peak).
CHATTER_THRESHOLD = 0.01
#: Non-harmonic share of the force signal energy above which a non-decaying non-periodic motion
#: is taken as chatter.
SPECTRAL_THRESHOLD = 0.1
#: Late-to-early ratio of the periodic-sample differences at or below which the
#: non-periodic motion is read as a decaying start-up transient (a stable cut).
DECAY_LIMIT = 0.3
#: Late-to-early ratio above which non-repeating samples are read as persisting (or growing)
#: chatter whatever their share of the force power.
PERSIST_LIMIT = 0.95
#: Late-to-early ratio above which samples that do not repeat (metric > ``NOISE_FLOOR``) are
#: read as chatter still growing, whatever the metric (exponential growth makes the normalised
#: metric about 1 / n_samples).
GROWTH_LIMIT = 2.0
#: Normalised metric below which the samples repeat to round-off (stable cuts give < 1e-11).
NOISE_FLOOR = 1e-4
#: Chip thickness, relative to the feed per tooth, at or below which a tooth does not cut.
H_MIN_RELATIVE = 1e-8
#: Minimum number of time steps per period of the highest mode.
MIN_STEPS_PER_MODE_PERIOD = 10
#: Default number of steps per tooth period when ``steps_per_tooth`` is not given.
DEFAULT_STEPS_PER_TOOTH = 64
#: Fewest axial slices of a general cutter (ball-end, bull-nose, indexable) by default: the
#: edge geometry (R, kappa, engagement) changes along the depth.
GENERAL_SLICES = 16
#: Largest simulation: time steps times axial slices (memory grows with it; raise it if needed).
MAX_STEPS = 5_000_000
#: Largest number of points of a :func:`simulate_grid`.
MAX_GRID_POINTS = 10_000


# ---------------------------------------------------------------------------------- setup
def reciprocal_part(model: ModalModel) -> ModalModel:
    """Complex modes with non-reciprocal residues (R_xy != R_yx, the gyroscopic modes of a
    spindle model at speed) replaced by their reciprocal part (R + R^T) / 2; any other model
    unchanged.

    :func:`simulate` no longer needs it (complex modes are simulated exactly on their
    first-order realisation, :func:`discretize_state_space`); kept for callers that want the
    symmetric part of a model, e.g. to see what the whirl coupling contributes.

    Parameters
    ----------
    model : ModalModel
        Real or complex modes.

    Returns
    -------
    ModalModel
    """
    res = getattr(model, "residues", None)
    if res is None:
        return model
    skew = np.abs(res - np.swapaxes(res, 1, 2)).max()
    if skew <= 1e-9 * np.abs(res).max():
        return model
    return ComplexModalModel.from_poles(model.freq_hz, model.damping_ratio,
                                  0.5 * (res + np.swapaxes(res, 1, 2)), label=model.label)


def _modal_model(dynamics, rpm: float) -> ModalModel:
    if isinstance(dynamics, ModalModel):
        return dynamics
    if isinstance(dynamics, SpeedDependentFRF):
        if dynamics.modal is None:
            raise InputError("dynamics", "SpeedDependentFRF without modal models",
                             "a ModalModel or a SpeedDependentFRF with modal models per rpm")
        return dynamics.modal_at(rpm)
    raise InputError("dynamics", type(dynamics).__name__,
                     "a ModalModel or a SpeedDependentFRF with modal models per rpm")


def discretize_modes(model: ModalModel, dt: float):
    """Exact constant-force transition of each mode over ``dt`` and ``dt / 2``.

    For mode r with state s = (q, q') and m q'' + c q' + k q = f held constant over a step h,
    the state after h is ``A(h) s + B(h) f`` (the zero-order-hold discretization, the same as
    ``expm([[F, g], [0, 0]] h)`` with F = [[0, 1], [-k/m, -c/m]], g = [0, 1/m]); exact for a
    constant force and stable for every h. Closed form for an underdamped mode, with
    sigma = zeta w, w_d = w sqrt(1 - zeta^2), e = exp(-sigma h)::

        A = e [[cos + sigma/w_d sin,  sin/w_d], [-w^2/w_d sin,  cos - sigma/w_d sin]]
        B = (1/k) [1 - e (cos + sigma/w_d sin),  e w^2/w_d sin]

    Parameters
    ----------
    model : ModalModel
        The modes.
    dt : float
        Full time step (s).

    Returns
    -------
    a_full, b_full, a_half, b_half : ndarray
        Shapes (n, 2, 2), (n, 2), (n, 2, 2), (n, 2).
    """
    w = model.omega
    zeta = model.damping_ratio
    k = model.stiffness
    sigma = zeta * w
    wd = w * np.sqrt(1.0 - zeta ** 2)
    out = []
    for h in (dt, 0.5 * dt):
        e = np.exp(-sigma * h)
        c, s = np.cos(wd * h), np.sin(wd * h)
        a = np.empty((w.size, 2, 2))
        a[:, 0, 0] = e * (c + sigma / wd * s)
        a[:, 0, 1] = e * s / wd
        a[:, 1, 0] = -e * w ** 2 / wd * s
        a[:, 1, 1] = e * (c - sigma / wd * s)
        b = np.empty((w.size, 2))
        b[:, 0] = (1.0 - a[:, 0, 0]) / k
        b[:, 1] = e * w ** 2 / wd * s / k
        out += [a, b]
    return tuple(out)


def discretize_state_space(model: ComplexModalModel, dt: float) -> tuple[np.ndarray, ...]:
    """Exact time-domain form of a complex-mode model on its first-order realisation.

    The blocks of :meth:`~spindle_dyn.frf.complex_modes.ComplexModalModel.state_space` (the
    realisation the lobes use: per pole ``lambda`` and each rank-one term ``c b^T`` of its
    residue, a complex coordinate z with ``z' = lambda z + b . F`` and ``(x, y) = 2 Re(c z)``,
    stored as ``s = (Re z, Im z)``) are propagated exactly for a force held constant over a
    step h: ``s(h) = A s + B F`` with ``A = exp(Lambda h)`` (the real form of ``exp(lambda h)``)
    and ``B = Lambda^-1 (A - I) b`` (the real form of ``(exp(lambda h) - 1) / lambda`` times the
    block's input rows). Exact for a constant force and stable at any step, with separate force
    and displacement directions, so non-reciprocal (gyroscopic) residues are carried whole.

    Parameters
    ----------
    model : ComplexModalModel
        Complex modes (poles and 2x2 residues, m/N).
    dt : float
        Full time step (s).

    Returns
    -------
    a_full, b_full, a_half, b_half : ndarray, shape (n, 2, 2)
        Transition of each block state and input of (Fx, Fy) over ``dt`` and ``dt / 2``.
    c_out : ndarray, shape (n, 2, 2)
        Displacement (x, y) per block state (m).
    v_out : ndarray, shape (n, 2, 2)
        Velocity (x', y') per block state (m/s).
    d_out : ndarray, shape (2, 2)
        Velocity feedthrough of the force (m/(N s)); 0 for a second-order roll-off.
    """
    if not isinstance(model, ComplexModalModel):
        raise InputError("model", type(model).__name__, "a ComplexModalModel")
    dt = val.positive("dt", dt)
    a, b, c = model.state_space()
    n = a.shape[0] // 2
    idx = 2 * np.arange(n)
    lam = a[idx, idx] + 1j * a[idx + 1, idx]                        # block poles
    b_blk = b.reshape(n, 2, 2)                                      # (block, Re/Im row, force)
    c_out = np.ascontiguousarray(c.reshape(2, n, 2).transpose(1, 0, 2))   # (block, out, state)
    lam_blk = a.reshape(n, 2, n, 2)[np.arange(n), :, np.arange(n), :]    # (n, 2, 2)
    v_out = np.ascontiguousarray(np.einsum("rij,rjk->rik", c_out, lam_blk))
    d_out = np.einsum("rij,rjk->ik", c_out, b_blk)
    out = []
    for h in (dt, 0.5 * dt):
        e = np.exp(lam * h)
        g = np.expm1(lam * h) / lam
        a_h = np.empty((n, 2, 2))
        a_h[:, 0, 0], a_h[:, 0, 1], a_h[:, 1, 0], a_h[:, 1, 1] = e.real, -e.imag, e.imag, e.real
        g_m = np.empty((n, 2, 2))
        g_m[:, 0, 0], g_m[:, 0, 1], g_m[:, 1, 0], g_m[:, 1, 1] = g.real, -g.imag, g.imag, g.real
        out += [a_h, np.ascontiguousarray(np.einsum("rij,rjk->rik", g_m, b_blk))]
    return (*out, c_out, v_out, np.ascontiguousarray(d_out))


def _real_mode_blocks(shapes, mats):
    """Real modes as first-order blocks of the block kernel: state s = (q, q'), input
    ``B = b phi^T`` (the force along the mode shape), output ``(x, y) = phi q`` and velocity
    ``phi q'``; the same time stepping as the real-mode kernels (agrees to round-off)."""
    a_full, b_full, a_half, b_half = mats
    phi = np.asarray(shapes, dtype=float)
    c_out = np.zeros((phi.shape[0], 2, 2))
    v_out = np.zeros((phi.shape[0], 2, 2))
    c_out[:, :, 0] = phi
    v_out[:, :, 1] = phi
    return (a_full, np.ascontiguousarray(b_full[:, :, None] * phi[:, None, :]), a_half,
            np.ascontiguousarray(b_half[:, :, None] * phi[:, None, :]), c_out, v_out,
            np.zeros((2, 2)))


def _velocity_readout(model):
    """(vel_row, vel_f) of real modes, s = (q, q'): the velocity ``vel_row . s + vel_f f`` of
    the kernel's mode state is (0, 1) and 0."""
    n = model.freq_hz.size
    row = np.zeros((n, 2))
    row[:, 1] = 1.0
    return row, np.zeros(n)


@dataclass
class _Setup:
    """Everything the kernel needs, plus bookkeeping for the results."""

    model: ModalModel
    rpm: float
    axial_depth: float
    feed_per_tooth: float
    revolutions: int
    steps_per_tooth: int
    steps_per_rev: int
    n_steps: int
    dt: float
    slices: int
    dz: float
    z: np.ndarray
    offsets: np.ndarray
    runout: np.ndarray
    sin_table: np.ndarray
    cos_table: np.ndarray
    active: np.ndarray
    generating_bin: np.ndarray
    coefficients: np.ndarray
    feed_per_step: float
    mats: tuple
    shapes: np.ndarray
    state0: np.ndarray
    surface0: np.ndarray
    period_steps: int
    forcing_period_kind: str
    analysis_revolutions: int
    damping_per_depth: float = 0.0          # process damping c' = C l^2 / (4 V) (N s/m^2)
    vel_row: np.ndarray | None = None       # velocity readout of the mode states (n, 2)
    vel_f: np.ndarray | None = None         # force feedthrough to the velocity (n,)
    general: tuple | None = None      # general cutters: (dz (L,), coefficients (L, 6), sin kappa, chip slice)
    blocks: tuple | None = None       # first-order blocks (complex modes, general cutters)


def _setup(dynamics, cut, rpm, axial_depth, feed_per_tooth, revolutions, steps_per_tooth,
           runout, axial_slices, initial_state, analysis_revolutions, cutting=True) -> _Setup:
    if not isinstance(cut, Cut):
        raise InputError("cut", type(cut).__name__, "a stability.Cut")
    rpm = val.positive("rpm", rpm)
    axial_depth = val.positive("axial_depth", axial_depth)
    feed_per_tooth = val.positive("feed_per_tooth", feed_per_tooth)
    revolutions = val.positive_int("revolutions", revolutions, 1)
    model = rotate_dynamics(_modal_model(dynamics, rpm), cut.feed_angle_deg)   # cut frame
    tool = cut.tool
    n_teeth = tool.flutes
    tooth_period = 60.0 / (rpm * n_teeth)
    needed_f = MIN_STEPS_PER_MODE_PERIOD * float(model.freq_hz.max()) * tooth_period
    if not needed_f * n_teeth * revolutions <= MAX_STEPS:
        raise InputError("rpm", rpm, f"a speed at which {revolutions} revolutions take at most "
                         f"{MAX_STEPS} time steps (MAX_STEPS; {MIN_STEPS_PER_MODE_PERIOD} steps per period "
                         f"of the {float(model.freq_hz.max()):g} Hz mode would need {needed_f * n_teeth * revolutions:.3g})")
    needed = int(math.ceil(needed_f - 1e-9))
    if steps_per_tooth is None:
        steps_per_tooth = max(DEFAULT_STEPS_PER_TOOTH, needed)
    steps_per_tooth = val.positive_int("steps_per_tooth", steps_per_tooth, 1)
    if steps_per_tooth < needed:
        raise InputError("steps_per_tooth", steps_per_tooth,
                         f">= {needed} (at least {MIN_STEPS_PER_MODE_PERIOD} steps per period of the "
                         f"highest mode, {float(model.freq_hz.max()):g} Hz, at {rpm:g} rpm)")
    steps_per_rev = steps_per_tooth * n_teeth
    if steps_per_rev * revolutions > MAX_STEPS:
        raise InputError("revolutions", revolutions,
                         f"revolutions x steps_per_tooth x flutes = {steps_per_rev * revolutions:.3g} "
                         f"time steps at most {MAX_STEPS} (MAX_STEPS)")
    dt = 60.0 / (rpm * steps_per_rev)
    dphi = 2.0 * np.pi / steps_per_rev
    n_steps = revolutions * steps_per_rev

    # teeth: angular positions rounded to the angular step (variable pitch)
    offsets = np.rint(tool.tooth_angles / dphi).astype(np.int64) % steps_per_rev
    if np.unique(offsets).size != n_teeth:
        raise InputError("steps_per_tooth", steps_per_tooth,
                         "a finer step: two teeth fall on the same angular step")
    if runout is None:
        runout = np.zeros(n_teeth)
    else:
        runout = val.finite_array("runout", runout, ndim=1)
        if runout.size != n_teeth:
            raise InputError("runout", f"{runout.size} values", f"{n_teeth} values (one per tooth, m)")
        if np.any(np.abs(runout) >= tool.radius):
            raise InputError("runout", float(np.abs(runout).max()), f"|r| < {tool.radius} m (the radius)")
    uniform = (not tool.variable_pitch) and not np.any(runout != 0.0)
    period_steps = steps_per_tooth if uniform else steps_per_rev

    # axial slices (helix lag psi = 2 z tan(beta) / D, Altintas, Manufacturing Automation ch. 2)
    k_beta = 2.0 * np.tan(np.deg2rad(tool.helix_deg)) / tool.diameter
    if axial_slices is None:
        axial_slices = 1 if k_beta == 0.0 else int(np.clip(math.ceil(k_beta * axial_depth / dphi), 4, 50))
    slices = val.positive_int("axial_slices", axial_slices, 1)
    if slices * n_steps > MAX_STEPS:
        raise InputError("axial_slices", slices, f"axial_slices x time steps ({n_steps}) at most "
                         f"{MAX_STEPS} (MAX_STEPS)")
    dz = axial_depth / slices
    z = (np.arange(slices) + 0.5) * dz
    lag = k_beta * z
    st, ex = cut.entry_angle, cut.exit_angle
    general = None
    if not getattr(tool, "cylindrical", True):
        # general cutter: slices of the edge (R, kappa, lag per slice), their own engagement
        # and coefficients (stability.directional, Engin & Altintas 2001)
        if axial_slices is None:
            slices = max(slices, GENERAL_SLICES)
        edge = tool.edge_slices(axial_depth, slices)
        slices = edge.z.size
        if slices * n_steps > MAX_STEPS:
            raise InputError("axial_slices", slices, f"axial_slices x time steps ({n_steps}) at most "
                             f"{MAX_STEPS} (MAX_STEPS)")
        dz, z, lag = edge.dz, edge.z, edge.lag
        st, ex = slice_engagement(cut, edge)
        kk = slice_coefficients(cut, edge)
        general = (np.ascontiguousarray(dz), np.ascontiguousarray(np.stack(
            [kk[n] for n in ("kt", "kr", "kz", "kte", "kre", "kze")], axis=1)),
            np.ascontiguousarray(edge.sin_kappa), int(np.argmax(edge.z)))
    phi = np.arange(steps_per_rev)[:, None] * dphi - lag[None, :]       # (S, L)
    phi_mod = np.mod(phi, 2.0 * np.pi)
    eps = 1e-9
    active = ((phi_mod >= st - eps) & (phi_mod <= ex + eps)) | ((ex >= 2 * np.pi - eps) & (phi_mod <= eps))
    if not cutting:
        active[:] = False
    sin_table = np.sin(phi)
    cos_table = np.cos(phi)
    g_angle = ex if cut.direction == "down" else st
    dist = np.abs(np.angle(np.exp(1j * (phi - g_angle))))
    dist = np.where(active, dist, np.inf)
    generating_bin = np.argmin(dist, axis=0).astype(np.int64)
    generating_bin[np.min(dist, axis=0) > dphi] = -1

    cc = cut.coefficients
    coefficients = np.array([cc.ktc, cc.krc, cc.kac, cc.kte, cc.kre, cc.kae], dtype=float)
    feed_per_step = feed_per_tooth * n_teeth / steps_per_rev

    # initial surface: left by a rigid tool over the three revolutions before t = 0
    b = np.arange(steps_per_rev)
    surface0 = np.full((steps_per_rev, slices), -np.inf)
    for j in range(n_teeth):
        base = np.mod(b - offsets[j], steps_per_rev)
        for m in (1, 2, 3):
            k_pass = (base - m * steps_per_rev).astype(float)
            surface0 = np.maximum(surface0, k_pass[:, None] * feed_per_step * sin_table + runout[j])

    blocks = None
    if isinstance(model, ComplexModalModel):
        # complex modes (any 2x2 residue, gyroscopic cross terms included): exact on the
        # first-order realisation the lobes use
        blocks = discretize_state_space(model, dt)
        shapes, mats = np.zeros((0, 2)), ()
        n_state = blocks[0].shape[0]
        state_text = "the real and imaginary parts of each block's complex modal coordinate"
    else:
        shapes, mats = model.shapes, discretize_modes(model, dt)
        n_state = shapes.shape[0]
        state_text = "modal displacement (m) and velocity (m/s)"
        if general is not None:          # general cutters: per-slice coefficients, block kernel
            blocks = _real_mode_blocks(shapes, mats)
    if initial_state is None:
        state0 = np.zeros((n_state, 2))
    else:
        state0 = val.finite_array("initial_state", initial_state)
        if state0.shape != (n_state, 2):
            raise InputError("initial_state", f"array of shape {state0.shape}",
                             f"shape ({n_state}, 2): {state_text}")
    if analysis_revolutions is None:
        analysis_revolutions = max(1, revolutions // 2)
    analysis_revolutions = val.positive_int("analysis_revolutions", analysis_revolutions, 1)
    if analysis_revolutions > revolutions:
        raise InputError("analysis_revolutions", analysis_revolutions, f"<= revolutions = {revolutions}")

    damping_per_depth = _pd.damping_per_depth(cut, rpm)       # process damping (issue 19)
    vel_row, vel_f = (_velocity_readout(model) if damping_per_depth > 0.0 and blocks is None
                      else (None, None))

    return _Setup(model=model, rpm=rpm, axial_depth=axial_depth, feed_per_tooth=feed_per_tooth,
                  revolutions=revolutions, steps_per_tooth=steps_per_tooth,
                  steps_per_rev=steps_per_rev, n_steps=n_steps, dt=dt, slices=slices, dz=dz, z=z,
                  offsets=offsets, runout=runout, sin_table=np.ascontiguousarray(sin_table),
                  cos_table=np.ascontiguousarray(cos_table),
                  active=np.ascontiguousarray(active.astype(np.uint8)),
                  generating_bin=generating_bin, coefficients=coefficients,
                  feed_per_step=feed_per_step, mats=mats, shapes=shapes,
                  state0=state0, surface0=surface0, period_steps=period_steps,
                  forcing_period_kind="tooth" if uniform else "revolution",
                  analysis_revolutions=analysis_revolutions,
                  damping_per_depth=damping_per_depth, vel_row=vel_row, vel_f=vel_f, general=general,
                  blocks=blocks)


def _run(setup: _Setup, engine: str = "numba"):
    n, n_teeth, slices = setup.n_steps, setup.offsets.size, setup.slices
    displacement = np.empty((n, 2))
    forces = np.empty((n, 3))
    chip = np.empty((n, n_teeth))
    wall = np.empty((n, slices))
    surface = setup.surface0.copy()
    shapes = setup.shapes
    if setup.blocks is not None:             # complex modes or general cutters: block kernel
        if setup.general is not None:
            dz, coefficients, chip_scale, chip_slice = setup.general
        else:
            dz = np.full(slices, float(setup.dz))
            coefficients = np.ascontiguousarray(np.tile(setup.coefficients, (slices, 1)))
            chip_scale, chip_slice = np.ones(slices), 0
        a_full, b_full, a_half, b_half, c_out, v_out, d_out = setup.blocks
        loop = milling_kernel_blocks if engine == "numba" else milling_loop_blocks_numpy
        loop(n, setup.offsets, setup.runout, setup.sin_table, setup.cos_table, setup.active,
             setup.generating_bin, dz, coefficients, chip_scale, int(chip_slice),
             setup.feed_per_step, H_MIN_RELATIVE * setup.feed_per_tooth,
             a_full, b_full, a_half, b_half, c_out, float(setup.damping_per_depth), v_out, d_out,
             setup.state0, surface, displacement, forces, chip, wall)
        return displacement, forces, chip, wall, surface
    if setup.damping_per_depth > 0.0:        # process damping (issue 19)
        loop = milling_kernel_pd if engine == "numba" else milling_loop_pd_numpy
        loop(n, setup.offsets, setup.runout, setup.sin_table, setup.cos_table, setup.active,
             setup.generating_bin, setup.dz, setup.coefficients, setup.feed_per_step,
             H_MIN_RELATIVE * setup.feed_per_tooth,
             np.ascontiguousarray(shapes[:, 0]), np.ascontiguousarray(shapes[:, 1]), *setup.mats,
             setup.state0, surface, displacement, forces, chip, wall,
             float(setup.damping_per_depth), setup.vel_row, setup.vel_f)
        return displacement, forces, chip, wall, surface
    loop = milling_kernel if engine == "numba" else milling_loop_numpy
    loop(n, setup.offsets, setup.runout, setup.sin_table, setup.cos_table, setup.active,
         setup.generating_bin, setup.dz, setup.coefficients, setup.feed_per_step,
         H_MIN_RELATIVE * setup.feed_per_tooth,
         np.ascontiguousarray(shapes[:, 0]), np.ascontiguousarray(shapes[:, 1]), *setup.mats,
         setup.state0, surface, displacement, forces, chip, wall)
    return displacement, forces, chip, wall, surface


# ---------------------------------------------------------------------------------- detection
def periodic_sampling_metric(displacement, period_steps: int, start: int = 0):
    """Honeycutt & Schmitz (2016) periodic-sampling metric.

    Parameters
    ----------
    displacement : ndarray, shape (n, 2)
        Tool displacement (x, y) (m) at equal time steps.
    period_steps : int
        Steps per sampling period (one tooth period, or one revolution).
    start : int
        First step of the analysis window.

    Returns
    -------
    metric : float
        M / max(ptp x, ptp y) over the window (dimensionless), 0 for no motion.
    raw : float
        M = mean |s_i - s_{i-1}| of the once-per-period samples (m).
    trend : float
        Mean of |s_i - s_{i-1}| over the second half of the window divided by that over the
        first half: < 1 for a decaying transient, about 1 for saturated chatter, > 1 while
        chatter grows.
    samples : ndarray, shape (n_samples, 2)
        The once-per-period samples (m).
    """
    window = displacement[start:]
    samples = window[::period_steps]
    if samples.shape[0] < 3:
        warnings.warn(f"the analysis window holds {samples.shape[0]} forcing period(s); at least 3 "
                      "are needed to judge chatter (metric set to 0, verdict stable): simulate "
                      "more revolutions", ChatterkitWarning, stacklevel=3)
        return 0.0, 0.0, samples, 1.0
    d = np.linalg.norm(np.diff(samples, axis=0), axis=1)
    raw = float(np.mean(d))
    wt = np.ascontiguousarray(window.T)              # reductions along contiguous rows
    # round-off floor: a constant force (4-flute slotting) gives a p-p of 1e-21 m
    scale = max(float(np.max(wt.max(axis=1) - wt.min(axis=1))), 1e-9 * float(np.abs(wt).max()))
    half = d.size // 2
    first, second = float(np.mean(d[:half])) if half else raw, float(np.mean(d[half:]))
    trend = second / first if first > 0.0 else (np.inf if second > 0.0 else 1.0)
    return (raw / scale if scale > 0.0 else 0.0), raw, samples, float(trend)


def chatter_verdict(metric: float, spectral_metric: float, trend: float = 1.0,
                    threshold: float = CHATTER_THRESHOLD,
                    spectral_threshold: float = SPECTRAL_THRESHOLD) -> bool:
    """Chatter verdict from the two detectors and the trend of the samples.

    Parameters
    ----------
    metric : float
        Normalised periodic-sampling metric (dimensionless).
    spectral_metric : float
        Non-harmonic fraction of the force power (dimensionless).
    trend : float
        Late-to-early ratio of the periodic-sample differences (see
        :func:`periodic_sampling_metric`).
    threshold, spectral_threshold : float
        Limits for the two metrics (defaults ``CHATTER_THRESHOLD`` = 0.01,
        ``SPECTRAL_THRESHOLD`` = 0.1).

    Returns
    -------
    bool
        ``metric > threshold and (trend > PERSIST_LIMIT or (spectral_metric >
        spectral_threshold and trend > DECAY_LIMIT))``, or ``trend > GROWTH_LIMIT`` (2) with
        ``metric > NOISE_FLOOR`` (1e-4) for chatter still growing exponentially. See the module docstring for how the
        limits were chosen. Why three numbers: the periodic-sampling metric also flags stable
        cuts whose start-up transient has not died out; the spectral share separates those from
        saturated chatter by size (power is quadratic in the amplitude) but misses chatter that
        is still growing out of a large forced vibration, which the trend catches; and a large,
        quickly decaying transient (a constant-force slot) is excluded by the decay limit.
    """
    if trend > GROWTH_LIMIT and metric > NOISE_FLOOR:
        return True          # growing fast (not yet saturated): the normalised metric is ~1/n
    if not metric > threshold:
        return False
    return bool(trend > PERSIST_LIMIT or (spectral_metric > spectral_threshold
                                          and trend > DECAY_LIMIT))


def force_spectrum(forces, dt: float, period_steps: int):
    """Force power spectrum with the forcing harmonics removed.

    Parameters
    ----------
    forces : ndarray, shape (n, k)
        Force components over a window of an integer number of forcing periods (N).
    dt : float
        Time step (s).
    period_steps : int
        Steps per forcing period (tooth period or revolution).

    Returns
    -------
    freq_hz : ndarray
        FFT frequencies (Hz).
    power : ndarray
        Summed power of the components (N^2, arbitrary FFT scaling).
    harmonic : ndarray of bool
        True at DC and at the forcing harmonics (+-1 bin).
    """
    n = forces.shape[0]
    ft = np.ascontiguousarray(forces.T)
    spec = np.fft.rfft(ft - ft.mean(axis=1)[:, None], axis=1)
    power = np.sum(spec.real ** 2 + spec.imag ** 2, axis=0)
    freq = np.fft.rfftfreq(n, dt)
    periods = n // period_steps                       # harmonics at bin multiples of `periods`
    idx = np.arange(freq.size)
    r = np.mod(idx, periods) if periods > 0 else idx
    harmonic = (r <= 1) | (r >= periods - 1)
    return freq, power, harmonic


# ---------------------------------------------------------------------------------- results
class MillingSummary(RenamedKeyDict):
    """The scalar outcomes of one simulation (:meth:`MillingResult.summary`), a dict.

    Keys ``rpm``, ``axial_depth``, ``chatter``, ``metric``, ``metric_raw``, ``trend``,
    ``spectral_metric``, ``chatter_freq_hz``, ``fx_ptp``, ``fy_ptp``, ``fz_ptp`` (N),
    ``x_ptp``, ``y_ptp`` (m), ``surface_location_error`` (m); ``summary["chatter_frequency"]``
    (release 0.1) still answers, with a DeprecationWarning, until 0.3.

    Parameters
    ----------
    *args, **kwargs
        As for :class:`dict`.
    """

    RENAMED_KEYS = {"chatter_frequency": "chatter_freq_hz"}
    OWNER = "MillingResult.summary()"


@renamed_fields(keywords=False, chatter_frequency="chatter_freq_hz")   # built per simulation
@dataclass(frozen=True)
class MillingResult:
    """Time-domain milling simulation of one cut.

    Attributes
    ----------
    time : ndarray (n,)
        Time (s).
    forces : ndarray (n, 3)
        Cutting force on the tool F_x (feed), F_y, F_z (N).
    displacement : ndarray (n, 2)
        Tool displacement x, y (m).
    chip_thickness : ndarray (n, N)
        Chip thickness of each tooth on the lowest axial slice (m); 0 when out of cut.
    surface : ndarray (n_pass, L)
        Machined-wall deviation from the commanded wall left at each pass of a tooth through
        the wall-generating angle (exit for down milling, entry for up milling), per axial slice
        (m); positive = material left (undercut): -(x sin phi + y cos phi + r_j) at that
        instant (Schmitz & Smith, Machining Dynamics, surface location error).
    surface_x : ndarray (n_pass, L)
        Feed position of each wall pass (m).
    surface_z : ndarray (L,)
        Height of each axial slice above the tool tip (m).
    chatter : bool
        Chatter verdict (see :func:`chatter_verdict`).
    metric : float
        Normalised Honeycutt-Schmitz periodic-sampling metric (dimensionless).
    metric_raw : float
        The metric before normalisation (m).
    trend : float
        Late-to-early ratio of the sample differences (< 1 decaying, ~1 saturated).
    spectral_metric : float
        Non-harmonic fraction of the force power in the analysis window (dimensionless).
    chatter_freq_hz : float
        Dominant non-harmonic force frequency (Hz); meaningful when ``chatter`` is True.
        (``chatter_frequency`` until 0.1, still served with a warning.)
    force_peak_to_peak : ndarray (3,)
        Peak-to-peak F_x, F_y, F_z in the analysis window (N).
    displacement_peak_to_peak : ndarray (2,)
        Peak-to-peak x, y in the analysis window (m).
    surface_location_error : float
        Mean wall deviation over the analysis window and the axial depth (m), positive = undercut.
        First order in the time step: the wall is read at the step nearest to the
        wall-generating angle. At the default 64 steps per tooth it was 0-37 % off the exact
        frequency-domain value of :func:`stability.sle_map` in eight stable cuts (2-4 flutes, up
        and down, immersion 0.05-0.75; 65 % for a 30 deg helix whose SLE is only 1.4 um),
        typically 3-20 %; the error halves with each doubling of ``steps_per_tooth`` (4.7 % at
        512 in the worst straight-flute case). For a planning number use :func:`stability.sle_map`,
        or Richardson-extrapolate two runs: ``2 sle(2 s) - sle(s)`` (``tests/test_sle.py``).
    samples : ndarray (n_samples, 2)
        Once-per-period displacement samples used by the metric (m).
    sample_time : ndarray (n_samples,)
        Times of the samples (s).
    rpm, axial_depth, feed_per_tooth : float
        The cut simulated (rev/min, m, m).
    dt : float
        Time step (s).
    steps_per_tooth : int
        Steps per tooth period.
    period_steps : int
        Steps per sampling period (``steps_per_tooth``, or a revolution).
    analysis_start : int
        First step of the analysis window.
    threshold, spectral_threshold : float
        Thresholds used for the verdict.
    sampling : str
        ``"tooth"`` (once per tooth period) or ``"revolution"`` (variable pitch or runout).
    """

    time: np.ndarray
    forces: np.ndarray
    displacement: np.ndarray
    chip_thickness: np.ndarray
    surface: np.ndarray
    surface_x: np.ndarray
    surface_z: np.ndarray
    chatter: bool
    metric: float
    metric_raw: float
    trend: float
    spectral_metric: float
    chatter_freq_hz: float
    force_peak_to_peak: np.ndarray
    displacement_peak_to_peak: np.ndarray
    surface_location_error: float
    samples: np.ndarray
    sample_time: np.ndarray
    rpm: float
    axial_depth: float
    feed_per_tooth: float
    dt: float
    steps_per_tooth: int
    period_steps: int
    analysis_start: int
    threshold: float = CHATTER_THRESHOLD
    spectral_threshold: float = SPECTRAL_THRESHOLD
    sampling: str = "tooth"

    def to_frame(self) -> pd.DataFrame:
        """Time histories as a pandas DataFrame, one row per time step.

        Returns
        -------
        pandas.DataFrame
            Columns ``time`` (s), ``fx``, ``fy``, ``fz`` (force, N), ``x``, ``y``
            (displacement, m), ``h0`` ... ``h{N-1}`` (chip thickness of each tooth, m).
        """
        import pandas as pd

        data = {"time": self.time, "fx": self.forces[:, 0], "fy": self.forces[:, 1],
                "fz": self.forces[:, 2], "x": self.displacement[:, 0], "y": self.displacement[:, 1]}
        for j in range(self.chip_thickness.shape[1]):
            data[f"h{j}"] = self.chip_thickness[:, j]
        return pd.DataFrame(data)

    def summary(self) -> dict:
        """Scalar outcomes as a dict (SI units).

        Returns
        -------
        MillingSummary
            A dict: ``rpm``, ``axial_depth`` (m), ``chatter``, ``metric``, ``metric_raw``,
            ``trend``, ``spectral_metric``, ``chatter_freq_hz`` (Hz), ``fx_ptp``, ``fy_ptp``,
            ``fz_ptp`` (N), ``x_ptp``, ``y_ptp`` (m), ``surface_location_error`` (m).
        """
        return _summary(self.rpm, self.axial_depth, self.chatter, self.metric, self.metric_raw,
                        self.trend, self.spectral_metric, self.chatter_freq_hz,
                        self.force_peak_to_peak, self.displacement_peak_to_peak,
                        self.surface_location_error)

    def plot(self, ax: Axes | Sequence[Axes] | None = None) -> list[Artist]:
        """Forces, displacements with the once-per-period samples, and the x-y orbit.

        Parameters
        ----------
        ax : sequence of three matplotlib Axes, optional
            Created when omitted.

        Returns
        -------
        list of matplotlib artists
        """
        from stability.plot_timedomain import plot_milling

        return plot_milling(self, ax=ax)


def _summary(rpm, axial_depth, chatter, metric, metric_raw, trend, spectral, freq, fptp, dptp, sle):
    return MillingSummary(
        {"rpm": float(rpm), "axial_depth": float(axial_depth), "chatter": bool(chatter),
         "metric": float(metric), "metric_raw": float(metric_raw), "trend": float(trend),
         "spectral_metric": float(spectral), "chatter_freq_hz": float(freq),
         "fx_ptp": float(fptp[0]), "fy_ptp": float(fptp[1]), "fz_ptp": float(fptp[2]),
         "x_ptp": float(dptp[0]), "y_ptp": float(dptp[1]),
         "surface_location_error": float(sle)})


def _check_finite(setup: _Setup, displacement, forces):
    """A response that left float range is not a result: say where, and why it can happen."""
    bad = ~(np.isfinite(displacement).all(axis=1) & np.isfinite(forces).all(axis=1))
    if bad.any():
        i = int(np.argmax(bad))
        raise InputError("dynamics", f"a response that is not finite from step {i} of {setup.n_steps}",
                         f"modal stiffness, cutting coefficients and depth in a physical range (at "
                         f"{setup.rpm:g} rpm, axial depth {setup.axial_depth:g} m the motion grew "
                         "beyond float range)")


def _analyse(setup: _Setup, displacement, forces, wall, threshold: float,
             spectral_threshold: float):
    start = (setup.revolutions - setup.analysis_revolutions) * setup.steps_per_rev
    metric, raw, samples, trend = periodic_sampling_metric(displacement, setup.period_steps, start)
    freq, power, harmonic = force_spectrum(forces[start:, :2], setup.dt, setup.period_steps)
    fw = np.ascontiguousarray(forces[start:].T)
    dw = np.ascontiguousarray(displacement[start:].T)
    # share of the force signal energy (mean force included, Parseval: the one-sided
    # spectrum counts each k >= 1 twice) in the non-harmonic bins
    n_w = fw.shape[1]
    energy = float(np.sum((n_w * fw[:2].mean(axis=1)) ** 2) + 2.0 * power[1:].sum())
    rest = np.where(harmonic, 0.0, power)
    spectral = float(2.0 * rest.sum() / energy) if energy > 0 else 0.0
    chatter_freq_hz = float(freq[int(np.argmax(rest))]) if rest.max() > 0 else 0.0
    fptp = fw.max(axis=1) - fw.min(axis=1)
    dptp = dw.max(axis=1) - dw.min(axis=1)
    # machined wall: one row per pass through the generating bin, per slice
    valid = ~np.isnan(wall)
    n_pass = int(valid.sum(axis=0).min()) if wall.shape[1] else 0
    surface = np.full((n_pass, wall.shape[1]), np.nan)
    surface_x = np.full((n_pass, wall.shape[1]), np.nan)
    in_window = []
    for s in range(wall.shape[1]):
        k = np.nonzero(valid[:, s])[0][:n_pass]
        surface[:, s] = wall[k, s]
        surface_x[:, s] = k * setup.feed_per_step
        in_window.append(wall[k[k >= start], s])
    win = np.concatenate(in_window) if in_window else np.array([])
    sle = float(win.mean()) if win.size else float("nan")
    return dict(metric=metric, metric_raw=raw, samples=samples, spectral_metric=spectral,
                chatter_freq_hz=chatter_freq_hz, force_peak_to_peak=fptp,
                displacement_peak_to_peak=dptp, surface=surface, surface_x=surface_x,
                surface_location_error=sle, trend=trend, start=start,
                chatter=chatter_verdict(metric, spectral, trend, threshold, spectral_threshold))


def simulate(dynamics: ModalModel | SpeedDependentFRF, cut: Cut, rpm: float, axial_depth: float,
             feed_per_tooth: float, revolutions: int = 60, steps_per_tooth: int | None = None,
             runout: ArrayLike | None = None, *, axial_slices: int | None = None,
             initial_state: ArrayLike | None = None, analysis_revolutions: int | None = None,
             threshold: float = CHATTER_THRESHOLD, spectral_threshold: float = SPECTRAL_THRESHOLD,
             cutting: bool = True, engine: str = "numba") -> MillingResult:
    """Simulate a milling cut in the time domain with regenerative chip thickness.

    Parameters
    ----------
    dynamics : ModalModel or SpeedDependentFRF
        Tool-point modes (any number, coupled x-y shapes allowed). A SpeedDependentFRF must
        carry modal models; the one at ``rpm`` is used.
    cut : stability.Cut
        Tool (flutes, helix, pitch), cutting-force coefficients, radial immersion, direction.
    rpm : float
        Spindle speed (rev/min), > 0.
    axial_depth : float
        Axial depth of cut a (m), > 0.
    feed_per_tooth : float
        Feed per tooth f_t (m), > 0 (mean over the teeth for variable pitch).
    revolutions : int, optional
        Number of spindle revolutions simulated, >= 1 (default 60). The tool starts at rest
        in a surface left by a rigid tool, so the first revolutions carry a transient.
    steps_per_tooth : int, optional
        Time steps per tooth period (angular step 2 pi / (N steps_per_tooth)); default the
        larger of 64 and the minimum (``MIN_STEPS_PER_MODE_PERIOD`` = 10 steps per period of
        the highest mode). Variable pitch angles are rounded to the nearest step.
    runout : array_like (N,), optional
        Radial runout of each tooth (m), added to the tooth radius; |r| < D/2.
    axial_slices : int, optional
        Number of axial slices (default 1 for straight flutes, else enough that the helix lag
        per slice is about one angular step, 4 to 50).
    initial_state : array_like (n_modes, 2), optional
        Modal displacement (m) and velocity (m/s) at t = 0 (default rest). For complex modes
        (a ``ComplexModalModel``) one row per block of :func:`discretize_state_space`: the real
        and imaginary parts of its complex modal coordinate.
    analysis_revolutions : int, optional
        Length of the window at the end used for the chatter metric, spectra, peak-to-peak
        values and surface location error (default half of ``revolutions``, at least 1).
    threshold : float, optional
        Limit on the normalised periodic-sampling metric (default 0.01).
    spectral_threshold : float, optional
        Limit on the non-harmonic force power fraction (default 0.1).
    cutting : bool, optional
        ``False`` switches the cutting forces off (free vibration from ``initial_state``; the
        surface outputs are then empty and the surface location error NaN).
    engine : {'numba', 'numpy'}
        The compiled kernel (default) or its plain-numpy twin (slow; for checks).

    Returns
    -------
    MillingResult

    Raises
    ------
    InputError
        For non-positive speed, depth, feed or revolutions, or a step too coarse for the
        highest mode (the message gives the steps needed).

    Notes
    -----
    With uniform pitch and no runout a stable cut settles to a tooth-periodic vibration, the
    regenerative term vanishes and the verdict agrees with linear lobes (semi-discretization).
    With variable pitch or runout the forced vibration repeats once per revolution, so
    x(t) - x(t - tau_j) stays non-zero and teeth can leave the cut near the exit even in a
    stable cut; the simulated boundary can then lie above the linear one (alternating
    70/110 deg pitch, 4 flutes, half immersion: sd 13.6 mm at 9000 rpm, simulation stable at
    16 mm). This is physics lobes do not contain, not an error of either.

    Limitation: with runout (or variable pitch) the samples are taken once per revolution and
    the spindle harmonics are removed from the spectrum. For an even number of teeth,
    period-doubling (flip) chatter repeats every revolution, exactly like the runout-forced
    vibration, so neither detector can tell them apart: on the Insperger & Stepan benchmark
    with 5 um runout, cuts 20-50 % above the flip-lobe boundary at 10000 and 18000 rpm are
    reported stable. Compare ``displacement_peak_to_peak`` with a run without runout there.

    Surface location error: ``surface_location_error`` is first order in the time step (the
    wall is read at the step nearest to the wall-generating angle, and the engagement window
    is rounded to the grid). Against the exact frequency-domain :func:`stability.sle_map`, at
    the default 64 steps per tooth it was off by 0-37 % in eight stable cuts (2-4 flutes, up
    and down, radial immersion 0.05-0.75, straight flutes; 65 % with a 30 deg helix where the
    SLE is only 1.4 um), typically 3-20 %; the error halves with each doubling of
    ``steps_per_tooth`` (37, 19, 9.4, 4.7 % at 64, 128, 256, 512 for 4 flutes at half
    immersion). Use :func:`stability.sle_map` for planning numbers, or extrapolate two runs,
    ``2 sle(2 s) - sle(s)`` (within 2 % of it in ``tests/test_sle.py``). The report's SLE is
    the frequency-domain one.

    Examples
    --------
    >>> import stability, tooling
    >>> dyn = stability.ModalModel.uncoupled(x=[(922.0, 0.011, 1.34005e6)])
    >>> cut = stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=2),
    ...                     coefficients=tooling.CuttingCoefficients(ktc=6e8, krc=2e8),
    ...                     radial_immersion=0.1, direction="down")
    >>> res = stability.simulate(dyn, cut, rpm=15000.0, axial_depth=3e-3, feed_per_tooth=1e-4,
    ...                          revolutions=60, steps_per_tooth=128)
    >>> bool(res.chatter), bool(stability.simulate(dyn, cut, 15000.0, 5e-3, 1e-4).chatter)
    (False, True)
    """
    if engine not in ("numba", "numpy"):
        raise InputError("engine", engine, "'numba' or 'numpy'")
    threshold = val.positive("threshold", threshold)
    spectral_threshold = val.positive("spectral_threshold", spectral_threshold)
    setup = _setup(dynamics, cut, rpm, axial_depth, feed_per_tooth, revolutions, steps_per_tooth,
                   runout, axial_slices, initial_state, analysis_revolutions, bool(cutting))
    displacement, forces, chip, wall, _ = _run(setup, engine)
    _check_finite(setup, displacement, forces)
    a = _analyse(setup, displacement, forces, wall, threshold, spectral_threshold)
    time = np.arange(setup.n_steps) * setup.dt
    start = a["start"]
    return MillingResult(
        time=time, forces=forces, displacement=displacement, chip_thickness=chip,
        surface=a["surface"], surface_x=a["surface_x"], surface_z=setup.z.copy(),
        chatter=a["chatter"], metric=a["metric"], metric_raw=a["metric_raw"], trend=a["trend"],
        spectral_metric=a["spectral_metric"], chatter_freq_hz=a["chatter_freq_hz"],
        force_peak_to_peak=a["force_peak_to_peak"],
        displacement_peak_to_peak=a["displacement_peak_to_peak"],
        surface_location_error=a["surface_location_error"], samples=a["samples"],
        sample_time=time[start::setup.period_steps], rpm=setup.rpm, axial_depth=setup.axial_depth,
        feed_per_tooth=setup.feed_per_tooth, dt=setup.dt, steps_per_tooth=setup.steps_per_tooth,
        period_steps=setup.period_steps, analysis_start=start, threshold=threshold,
        spectral_threshold=spectral_threshold, sampling=setup.forcing_period_kind)


# ---------------------------------------------------------------------------------- grids
def _grid_row(dynamics, cut, rpm, depths, feed_per_tooth, revolutions, steps_per_tooth, options):
    """One rpm of a grid: every depth, scalar outcomes only (a pure function; picklable)."""
    rows = []
    model = _modal_model(dynamics, rpm)      # the modes of this speed, resolved once
    for depth in depths:
        res = simulate(model, cut, rpm, float(depth), feed_per_tooth, revolutions,
                       steps_per_tooth, **options)
        rows.append(res.summary())
    return rows


@renamed_fields(chatter_frequency="chatter_freq_hz")
@dataclass(frozen=True)
class GridResult:
    """Time-domain stability map over an (rpm, axial depth) grid.

    Attributes
    ----------
    rpm : ndarray (n_rpm,)
        Spindle speeds (rev/min).
    axial_depth : ndarray (n_depth,)
        Axial depths (m).
    chatter : ndarray of bool (n_rpm, n_depth)
        Chatter verdict per grid point.
    metric : ndarray (n_rpm, n_depth)
        Normalised periodic-sampling metric.
    spectral_metric : ndarray (n_rpm, n_depth)
        Non-harmonic force power fraction.
    chatter_freq_hz : ndarray (n_rpm, n_depth)
        Dominant non-harmonic force frequency (Hz). (``chatter_frequency`` until 0.1, still
        served with a warning.)
    force_peak_to_peak : ndarray (n_rpm, n_depth, 3)
        Peak-to-peak forces (N).
    displacement_peak_to_peak : ndarray (n_rpm, n_depth, 2)
        Peak-to-peak displacements (m).
    surface_location_error : ndarray (n_rpm, n_depth)
        Surface location error (m), positive = undercut.
    feed_per_tooth : float
        Feed per tooth (m).
    revolutions : int
        Revolutions simulated per point.
    """

    rpm: np.ndarray
    axial_depth: np.ndarray
    chatter: np.ndarray
    metric: np.ndarray
    spectral_metric: np.ndarray
    chatter_freq_hz: np.ndarray
    force_peak_to_peak: np.ndarray
    displacement_peak_to_peak: np.ndarray
    surface_location_error: np.ndarray
    feed_per_tooth: float
    revolutions: int

    def to_frame(self) -> pd.DataFrame:
        """The grid as a long-format pandas DataFrame, one row per grid point.

        Returns
        -------
        pandas.DataFrame
            Columns ``rpm`` (rev/min), ``axial_depth`` (m), ``chatter`` (bool), ``metric``,
            ``spectral_metric``, ``chatter_freq_hz`` (Hz), ``fx_ptp``, ``fy_ptp`` (N),
            ``x_ptp``, ``y_ptp`` (m), ``surface_location_error`` (m), and
            ``chatter_frequency`` (Hz, equal to ``chatter_freq_hz``; the column of release
            0.1, deprecated, removed in 0.3).
        """
        import pandas as pd

        i, j = np.meshgrid(np.arange(self.rpm.size), np.arange(self.axial_depth.size), indexing="ij")
        i, j = i.ravel(), j.ravel()
        return pd.DataFrame({
            "rpm": self.rpm[i], "axial_depth": self.axial_depth[j],
            "chatter": self.chatter[i, j], "metric": self.metric[i, j],
            "spectral_metric": self.spectral_metric[i, j],
            "chatter_freq_hz": self.chatter_freq_hz[i, j],
            "fx_ptp": self.force_peak_to_peak[i, j, 0], "fy_ptp": self.force_peak_to_peak[i, j, 1],
            "x_ptp": self.displacement_peak_to_peak[i, j, 0],
            "y_ptp": self.displacement_peak_to_peak[i, j, 1],
            "surface_location_error": self.surface_location_error[i, j],
            "chatter_frequency": self.chatter_freq_hz[i, j]})

    def stability_boundary(self) -> np.ndarray:
        """Smallest chattering axial depth at each rpm.

        Returns
        -------
        ndarray, shape (n_rpm,)
            The first grid depth that chatters (m); NaN where no grid depth chatters.
        """
        out = np.full(self.rpm.size, np.nan)
        for i in range(self.rpm.size):
            hit = np.nonzero(self.chatter[i])[0]
            if hit.size:
                out[i] = self.axial_depth[hit[0]]
        return out

    def plot(self, ax: Axes | None = None, depth_unit: str = "mm") -> list[Artist]:
        """Stable (o) and chatter (x) points on rpm-depth axes, to overlay on a lobes plot.

        Parameters
        ----------
        ax : matplotlib Axes, optional
            Created when omitted; pass the axes of a lobes plot to compare.
        depth_unit : {'mm', 'm'}
            Unit of the depth axis (use the lobes plot's unit).

        Returns
        -------
        list of matplotlib artists
        """
        from stability.plot_timedomain import plot_grid

        return plot_grid(self, ax=ax, depth_unit=depth_unit)


def simulate_grid(dynamics: ModalModel | SpeedDependentFRF, cut: Cut, rpm: ArrayLike,
                  axial_depth: ArrayLike, feed_per_tooth: float, revolutions: int = 60,
                  steps_per_tooth: int | None = None, executor: Executor | None = None,
                  **options: Any) -> GridResult:
    """Time-domain stability map: :func:`simulate` at every (rpm, depth) of a grid.

    Parameters
    ----------
    dynamics : ModalModel or SpeedDependentFRF
        Tool-point dynamics (the modes at each rpm are used).
    cut : stability.Cut
        The cut.
    rpm : array_like (n_rpm,)
        Spindle speeds (rev/min), > 0.
    axial_depth : array_like (n_depth,)
        Axial depths (m), > 0.
    feed_per_tooth : float
        Feed per tooth (m), > 0.
    revolutions : int, optional
        Revolutions per simulation (default 60).
    steps_per_tooth : int, optional
        Steps per tooth period (default as in :func:`simulate`, per rpm).
    executor : concurrent.futures.Executor, optional
        Runs one task per rpm (all depths of that speed); ``None`` runs in this process. Any
        Executor works: ``ProcessPoolExecutor``, ``ThreadPoolExecutor`` (the kernel releases
        the GIL), or a Dask ``distributed`` client's ``client.get_executor()`` for a cluster.
        Results do not depend on the executor.
    **options
        Passed to :func:`simulate` (``runout``, ``axial_slices``, ``analysis_revolutions``,
        ``threshold``, ``spectral_threshold``).

    Returns
    -------
    GridResult

    Examples
    --------
    >>> import numpy as np, stability, tooling
    >>> dyn = stability.ModalModel.uncoupled(x=[(922.0, 0.011, 1.34005e6)])
    >>> cut = stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=2),
    ...                     coefficients=tooling.CuttingCoefficients(ktc=6e8, krc=2e8),
    ...                     radial_immersion=0.1, direction="down")
    >>> grid = stability.simulate_grid(dyn, cut, rpm=[10000.0, 15000.0], axial_depth=[1e-3, 6e-3],
    ...                                feed_per_tooth=1e-4, revolutions=40)
    >>> grid.chatter
    array([[False,  True],
           [False,  True]])
    """
    rpms = val.finite_array("rpm", rpm, ndim=1, positive=True)
    depths = val.finite_array("axial_depth", axial_depth, ndim=1, positive=True)
    for name, arr in (("rpm", rpms), ("axial_depth", depths)):
        if arr.size == 0:
            raise InputError(name, "an empty array", "at least one value")
    if rpms.size * depths.size > MAX_GRID_POINTS:
        raise InputError("axial_depth", f"{rpms.size} x {depths.size} grid points",
                         f"at most {MAX_GRID_POINTS} points (MAX_GRID_POINTS)")
    feed_per_tooth = val.positive("feed_per_tooth", feed_per_tooth)
    revolutions = val.positive_int("revolutions", revolutions, 1)
    allowed = {"runout", "axial_slices", "analysis_revolutions", "threshold", "spectral_threshold",
               "engine"}
    for key in options:
        if key not in allowed:
            raise InputError(key, options[key], "one of " + ", ".join(sorted(allowed)))
    # check every rpm up front, so bad input fails here and not inside a worker
    for r in rpms:
        _setup(dynamics, cut, r, depths[0], feed_per_tooth, 1, steps_per_tooth,
               options.get("runout"), options.get("axial_slices"), None, 1)
    if executor is None:
        rows = [_grid_row(dynamics, cut, float(r), depths, feed_per_tooth, revolutions,
                          steps_per_tooth, options) for r in rpms]
    else:
        futures = [executor.submit(_grid_row, dynamics, cut, float(r), depths, feed_per_tooth,
                                   revolutions, steps_per_tooth, options) for r in rpms]
        rows = [f.result() for f in futures]
    n_r, n_d = rpms.size, depths.size
    get = lambda key: np.array([[row[key] for row in rr] for rr in rows])  # noqa: E731
    return GridResult(
        rpm=rpms, axial_depth=depths, chatter=get("chatter").astype(bool).reshape(n_r, n_d),
        metric=get("metric"), spectral_metric=get("spectral_metric"),
        chatter_freq_hz=get("chatter_freq_hz"),
        force_peak_to_peak=np.stack([get("fx_ptp"), get("fy_ptp"), get("fz_ptp")], axis=-1),
        displacement_peak_to_peak=np.stack([get("x_ptp"), get("y_ptp")], axis=-1),
        surface_location_error=get("surface_location_error"),
        feed_per_tooth=feed_per_tooth, revolutions=revolutions)
