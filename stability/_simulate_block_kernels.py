"""Hot loop of the time-domain milling simulation on a first-order modal realisation (complex
modes with any 2x2 residue, gyroscopic cross terms included), with its plain-numpy twin.

The cutting side is that of :mod:`stability._simulate_kernels` (the surface reach table, the
chip from the surface left by the last tooth, no force out of the cut) with per-slice heights
and coefficients, those of the generalized end-mill model of Engin & Altintas (2001) for the
ball-end, bull-nose and indexable cutters (:func:`stability.directional.slice_coefficients`:
tangential, inward radial and axial per radial chip ``reach - surface``, whose chip thickness
is ``sin(kappa)`` times it; a flat end mill passes its coefficients repeated on every slice) and the process-damping force of
:func:`stability._simulate_kernels.milling_kernel_pd` (``damping_per_depth = 0`` switches it off).

The structure side: the tool-point dynamics are the blocks of
:meth:`spindle_dyn.frf.complex_modes.ComplexModalModel.state_space`, each a complex modal
coordinate z (state ``s = (Re z, Im z)``) with ``z' = lambda z + b . F`` and displacement
``(x, y) = sum 2 Re(c z)``: a residue ``R = c b^T`` per block, so the force direction ``b`` and the
displacement direction ``c`` differ (R_xy != R_yx). The force sample F_k at t_k is held over
[t_k - dt/2, t_k + dt/2] (midpoint hold, as the real-mode kernel) and each block is propagated
exactly for a constant force: ``s <- A s + B F`` with ``A = exp(Lambda h)`` and
``B = Lambda^-1 (A - I) b`` (2 x 2 per block: state rows, force columns (Fx, Fy)). For real modes
this is the same time stepping as the real-mode kernel (a real mode is one block,
``simulate._real_mode_blocks``), so the two agree to round-off; the general cutters use this
kernel for real modes too.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True, nogil=True)
def milling_kernel_blocks(n_steps, offsets, runout, sin_table, cos_table, active, generating_bin,
                          dz, coefficients, chip_scale, chip_slice, feed_per_step, h_min,
                          a_full, b_full, a_half, b_half, c_out, damping_per_depth, v_out, d_out,
                          state0, surface, displacement, forces, chip, wall):  # pragma: no cover
    """Run the time-stepping loop on first-order blocks, in place.

    Parameters
    ----------
    n_steps, offsets, runout, sin_table, cos_table, active, generating_bin, feed_per_step, h_min
        As for :func:`stability._simulate_kernels.milling_kernel`.
    dz : float64 array (L,)
        Height of each axial slice (m).
    coefficients : float64 array (L, 6)
        Per slice: tangential, radial, axial cutting coefficients (N/m^2) and edge coefficients
        (N/m) of :func:`stability.directional.slice_coefficients`.
    chip_scale : float64 array (L,)
        Chip thickness per radial chip of each slice (sin kappa; 1 for a flat end mill).
    chip_slice : int
        Slice whose chip thickness is reported in ``chip``.
    a_full, b_full, a_half, b_half : float64 arrays (n, 2, 2)
        Exact transition of each block's state and input of the force (Fx, Fy) held constant,
        over a full step and over half a step.
    c_out : float64 array (n, 2, 2)
        Displacement (x, y) per block state: ``(x, y) += c_out[r] @ s_r`` (m).
    damping_per_depth : float
        Process-damping coefficient c' (N s/m^2); 0 switches the velocity term off.
    v_out : float64 array (n, 2, 2)
        Velocity (x', y') per block state (the output of ``Lambda s``).
    d_out : float64 array (2, 2)
        Velocity feedthrough of the force (sum over the blocks of ``c_out b``; 0 for modes with a
        second-order roll-off); the force of the previous step is used (explicit, as in
        :func:`stability._simulate_kernels.milling_kernel_pd`).
    state0 : float64 array (n, 2)
        Block states at t = 0 (Re z, Im z).
    surface, displacement, forces, chip, wall
        As for :func:`stability._simulate_kernels.milling_kernel`.
    """
    n_teeth = offsets.size
    n_slices = sin_table.shape[1]
    n_bins = sin_table.shape[0]
    n_blocks = a_full.shape[0]
    pd = damping_per_depth > 0.0
    s_mid = np.empty((n_blocks, 2))
    s_read = np.empty((n_blocks, 2))
    for r in range(n_blocks):
        s_read[r, 0] = state0[r, 0]
        s_read[r, 1] = state0[r, 1]
    bins = np.empty(n_teeth, dtype=np.int64)
    for j in range(n_teeth):
        bins[j] = offsets[j] % n_bins
    fx_prev = 0.0
    fy_prev = 0.0
    for k in range(n_steps):
        x = 0.0
        y = 0.0
        xd = 0.0
        yd = 0.0
        for r in range(n_blocks):
            x += c_out[r, 0, 0] * s_read[r, 0] + c_out[r, 0, 1] * s_read[r, 1]
            y += c_out[r, 1, 0] * s_read[r, 0] + c_out[r, 1, 1] * s_read[r, 1]
        if pd:
            for r in range(n_blocks):
                xd += v_out[r, 0, 0] * s_read[r, 0] + v_out[r, 0, 1] * s_read[r, 1]
                yd += v_out[r, 1, 0] * s_read[r, 0] + v_out[r, 1, 1] * s_read[r, 1]
            if k > 0:
                xd += d_out[0, 0] * fx_prev + d_out[0, 1] * fy_prev
                yd += d_out[1, 0] * fx_prev + d_out[1, 1] * fy_prev
        c = k * feed_per_step
        fx = 0.0
        fy = 0.0
        fz = 0.0
        for s in range(n_slices):
            wall[k, s] = np.nan
        for j in range(n_teeth):
            b = bins[j]
            chip[k, j] = 0.0
            for s in range(n_slices):
                if active[b, s] == 0:
                    continue
                sn = sin_table[b, s]
                cs = cos_table[b, s]
                reach = (c + x) * sn + y * cs + runout[j]
                h = reach - surface[b, s]
                if h > h_min:
                    surface[b, s] = reach
                    f_t = dz[s] * (coefficients[s, 0] * h + coefficients[s, 3])
                    f_r = dz[s] * (coefficients[s, 1] * h + coefficients[s, 4])
                    fx += -f_t * cs - f_r * sn
                    fy += f_t * sn - f_r * cs
                    if pd:
                        f_d = dz[s] * damping_per_depth * (xd * sn + yd * cs)
                        fx -= f_d * sn
                        fy -= f_d * cs
                    fz += dz[s] * (coefficients[s, 2] * h + coefficients[s, 5])
                    if s == chip_slice:
                        chip[k, j] = h * chip_scale[s]
                if b == generating_bin[s]:
                    wall[k, s] = -(x * sn + y * cs + runout[j])
            b += 1
            if b == n_bins:
                b = 0
            bins[j] = b
        displacement[k, 0] = x
        displacement[k, 1] = y
        forces[k, 0] = fx
        forces[k, 1] = fy
        forces[k, 2] = fz
        fx_prev = fx
        fy_prev = fy
        for r in range(n_blocks):
            if k == 0:
                p0 = a_half[r, 0, 0] * state0[r, 0] + a_half[r, 0, 1] * state0[r, 1] \
                    + b_half[r, 0, 0] * fx + b_half[r, 0, 1] * fy
                p1 = a_half[r, 1, 0] * state0[r, 0] + a_half[r, 1, 1] * state0[r, 1] \
                    + b_half[r, 1, 0] * fx + b_half[r, 1, 1] * fy
            else:
                p0 = a_full[r, 0, 0] * s_mid[r, 0] + a_full[r, 0, 1] * s_mid[r, 1] \
                    + b_full[r, 0, 0] * fx + b_full[r, 0, 1] * fy
                p1 = a_full[r, 1, 0] * s_mid[r, 0] + a_full[r, 1, 1] * s_mid[r, 1] \
                    + b_full[r, 1, 0] * fx + b_full[r, 1, 1] * fy
            s_mid[r, 0] = p0
            s_mid[r, 1] = p1
            s_read[r, 0] = a_half[r, 0, 0] * p0 + a_half[r, 0, 1] * p1 \
                + b_half[r, 0, 0] * fx + b_half[r, 0, 1] * fy
            s_read[r, 1] = a_half[r, 1, 0] * p0 + a_half[r, 1, 1] * p1 \
                + b_half[r, 1, 0] * fx + b_half[r, 1, 1] * fy


def milling_loop_blocks_numpy(n_steps, offsets, runout, sin_table, cos_table, active,
                              generating_bin, dz, coefficients, chip_scale, chip_slice,
                              feed_per_step, h_min, a_full, b_full, a_half, b_half, c_out,
                              damping_per_depth, v_out, d_out, state0, surface, displacement,
                              forces, chip, wall):
    """Plain-numpy twin of :func:`milling_kernel_blocks` (same arguments, same in-place
    outputs; sums in another order, so results agree to rounding)."""
    n_slices = sin_table.shape[1]
    n_bins = sin_table.shape[0]
    ktc, krc, kac, kte, kre, kae = (coefficients[None, :, i] for i in range(6))
    slices = np.arange(n_slices)
    s_read = state0.copy()
    s_mid = state0.copy()
    offsets = np.asarray(offsets, dtype=np.int64)
    act = active.astype(bool)
    f_prev = np.zeros(2)
    for k in range(n_steps):
        x, y = np.einsum("rab,rb->a", c_out, s_read)
        xd, yd = np.einsum("rab,rb->a", v_out, s_read) + (d_out @ f_prev if k > 0 else 0.0)
        c = k * feed_per_step
        b = (k + offsets) % n_bins                               # (N,)
        sn = sin_table[b]                                        # (N, L)
        cs = cos_table[b]
        reach = (c + x) * sn + y * cs + runout[:, None]
        h = reach - surface[b]
        cutting = act[b] & (h > h_min)
        surface[b[:, None], slices[None, :]] = np.where(cutting, reach, surface[b])
        hc = np.where(cutting, h, 0.0)
        f_t = np.where(cutting, dz * (ktc * hc + kte), 0.0)
        f_r = np.where(cutting, dz * (krc * hc + kre), 0.0)
        f_a = np.where(cutting, dz * (kac * hc + kae), 0.0)
        f_d = np.where(cutting, dz * damping_per_depth * (xd * sn + yd * cs), 0.0)
        fx = float(np.sum(-f_t * cs - f_r * sn - f_d * sn))
        fy = float(np.sum(f_t * sn - f_r * cs - f_d * cs))
        fz = float(np.sum(f_a))
        chip[k] = hc[:, chip_slice] * chip_scale[chip_slice]
        at_wall = (b[:, None] == generating_bin[None, :]) & act[b]   # (N, L)
        wall[k] = np.nan
        tooth, sl = np.nonzero(at_wall)
        wall[k, sl] = -(x * sn[tooth, sl] + y * cs[tooth, sl] + runout[tooth])
        displacement[k] = (x, y)
        forces[k] = (fx, fy, fz)
        f = np.array([fx, fy])
        f_prev = f
        if k == 0:
            s_mid = np.einsum("rab,rb->ra", a_half, state0) + b_half @ f
        else:
            s_mid = np.einsum("rab,rb->ra", a_full, s_mid) + b_full @ f
        s_read = np.einsum("rab,rb->ra", a_half, s_mid) + b_half @ f
