"""Benchmark of the coupled spindle-bearing model (issue 4).

Spindle: ``spindle_dyn.spindle.examples.seed_spindle()`` (after Cao & Altintas 2004) with its CAT40
shrink-fit holder and 20 mm end mill, 900 N hydraulic preload.

Figures printed:
1. 100 speeds from 0 to 15,000 rpm, each with its nonlinear static solution (warm-started
   from the previous speed), its modes and a 2,000-point tool-tip FRF (xx, xy, yx, yy), through
   ``Spindle.speed_frf``; target < 10 s. Also the same sweep with cold starts at every speed
   (the baseline the warm start is compared with), on 10 speeds, per speed.
2. A 20 ms nonlinear impact time history at 5 us steps (4,000 Newmark steps with Newton
   iterations on the full bearing forces); target < 10 s.

0. (issue 17; target < 2 s CPU on a quiet machine) the same 100 x 2,000 sweep with the warm-started
   modes (the default) and with every speed solved anew (``reuse_basis=False``, the direct
   path), their largest FRF difference, and with ``--old DIR`` (a checkout of the previous
   engine) the previous engine's sweep in the same run; and the first call (a fresh
   interpreter, empty numba cache: import, model, one operating point and FRF).

Also the report's spindle (``chatterkit.app.pipeline.build_spindle`` of the built-in spec:
flange-mounted, the spec's bearings, tool and preload), the same 100 x 2,000 sweep, with the
default ``n_modal=4``, with ``n_modal="auto"`` (what the report asks for: the accurate
tool-point models) and with ``n_modal=1``.

Run: ``python benchmarks/bench_spindle.py [--old DIR] [--rounds N] [--sweeps-only]``. Not part of the test suite. BLAS is limited to one
thread (small dense problems are slower with several threads on a loaded 2-core machine).
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import inspect  # noqa: E402
import json  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

import spindle_dyn as sd  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import _side_by_side as sbs  # noqa: E402

SPEEDS = np.linspace(0.0, 15000.0, 100)
FREQ_HZ = np.linspace(0.0, 5000.0, 2000)
PRELOAD = 900.0


FIRST_CALL = """
import time
import numpy as np
import spindle_dyn as sd
sp = sd.examples.seed_spindle()
op = sp.operating_point(rpm=6000.0, preload=900.0)
op.frf(np.linspace(0.0, 5000.0, 500))
print(time.process_time())
"""


def _sweep(sp, **kw):
    t, c = time.perf_counter(), time.process_time()
    res = sp.speed_frf(rpm=SPEEDS, freq_hz=FREQ_HZ, preload=PRELOAD, point="tool_tip", **kw)
    return time.perf_counter() - t, time.process_time() - c, res


def report_spindle():
    """The spindle and preload ``chatterkit report`` builds from the built-in example spec
    (flange-mounted seed spindle with the spec's bearings and tool)."""
    from chatterkit.app.pipeline import build_spindle
    from chatterkit.app.spec import load_spec

    spec = load_spec(None)
    return build_spindle(spec), float(spec["spindle"]["preload"])


def _sweep_of(sp, preload, **kw):
    t, c = time.perf_counter(), time.process_time()
    res = sp.speed_frf(rpm=SPEEDS, freq_hz=FREQ_HZ, preload=preload, point="tool_tip", **kw)
    return time.perf_counter() - t, time.process_time() - c, res


def measure():
    """The 100 x 2,000 sweep (default path) of this engine on the seed spindle (free-free, as
    the seed's tap tests) and on the report's spindle; also run on the previous one."""
    sp = sd.examples.seed_spindle()
    sp.operating_point(rpm=0.0, preload=PRELOAD).linear().tool_modal_model("tool_tip", 4)
    w, c, _ = _sweep(sp)
    rsp, rpre = report_spindle()
    rsp.operating_point(rpm=0.0, preload=rpre).linear().tool_modal_model("tool_tip", 4)
    rw, rc, _ = _sweep_of(rsp, rpre)
    out = {"sweep_wall": w, "sweep_cpu": c, "report_wall": rw, "report_cpu": rc}
    # the report's own call (n_modal="auto": the accurate tool-point models) and the bare
    # sweep (n_modal=1: the least modal-model work)
    for key, nm in (("report_auto", "auto"), ("report_n1", 1)):
        kw, kc, _ = _sweep_of(rsp, rpre, n_modal=nm)
        out[key + "_wall"], out[key + "_cpu"] = kw, kc
    return out


def _deviation(a, b):
    """Largest |a - b| over the largest |b|: all frequencies, and at >= 50 Hz (above the
    free-free suspension modes, whose 0 Hz response two exact eigensolvers reproduce only to
    about 1e-7)."""
    band = FREQ_HZ >= 50.0
    return (np.max(np.abs(a - b)) / np.max(np.abs(b)),
            np.max(np.abs(a - b)[:, band]) / np.max(np.abs(b)[:, band]))


def side_by_side(old):
    rounds = int(sys.argv[sys.argv.index("--rounds") + 1]) if "--rounds" in sys.argv else 1
    new, prev = sbs.compare(os.path.abspath(__file__), measure, old, rounds=rounds)
    print(sbs.ratio_line(f"speed_frf {SPEEDS.size} speeds x {FREQ_HZ.size} frequencies with statics, "
                         f"seed spindle (target < 2 s CPU)", new, prev, "sweep_wall", "sweep_cpu"))
    if "report_cpu" in new:
        print(sbs.ratio_line("  the same on the report's spindle (flange-mounted, spec bearings and tool)",
                             new, prev, "report_wall", "report_cpu"))
    for key, label in (("report_auto", "n_modal=\"auto\" (the report's default)"),
                       ("report_n1", "n_modal=1")):
        if key + "_cpu" in new:
            print(sbs.ratio_line(f"  the same on the report's spindle with {label}", new, prev,
                                 key + "_wall", key + "_cpu"))
    from spindle_dyn.spindle import sweeps

    if "reuse_basis" in inspect.signature(sweeps.speed_frf).parameters:
        for label, (sp, pre) in (("seed", (sd.examples.seed_spindle(), PRELOAD)),
                                 ("report", report_spindle())):
            wd, cd, direct = _sweep_of(sp, pre, reuse_basis=False)
            ww, cw, warm = _sweep_of(sp, pre)
            dev, dev50 = _deviation(warm.values, direct.values)
            print(f"  {label}: default path {ww:.2f} s wall, {cw:.2f} s CPU; every speed solved anew "
                  f"{wd:.2f} s wall, {cd:.2f} s CPU (direct/default {cd / cw:.2f}x CPU); largest FRF "
                  f"difference {dev:.1e} of the peak ({dev50:.1e} at >= 50 Hz)")
    w, c = sbs.first_call(FIRST_CALL)
    line = f"first call (fresh interpreter, empty numba cache): {w:.2f} s wall, {c:.2f} s CPU"
    if old:
        wo, co = sbs.first_call(FIRST_CALL, old)
        line += f"; previous engine {wo:.2f} s wall, {co:.2f} s CPU"
    print(line)


def main():
    if "--measure-only" in sys.argv:
        print(json.dumps(measure()))
        return
    side_by_side(sbs.parse_old(sys.argv))
    if "--sweeps-only" in sys.argv:
        return
    sp = sd.examples.seed_spindle()
    t0 = time.perf_counter()
    op = sp.operating_point(rpm=0.0, preload=PRELOAD)       # JIT warm-up and model build
    op.modes(6)
    t_setup = time.perf_counter() - t0
    print(f"model: {sp.model().n_dof} DOFs, {len(sp.model().bearings)} nonlinear bearings; "
          f"build + first operating point (incl. numba warm-up): {t_setup:.2f} s")

    # cold-start baseline: every speed from the axial preload guess
    t0 = time.perf_counter()
    for r in SPEEDS[::10]:
        o = sp.operating_point(rpm=float(r), preload=PRELOAD)
        o.modes(6)
        o.linear().receptance_matrix(FREQ_HZ)
    t_cold = (time.perf_counter() - t0) / SPEEDS[::10].size

    t0, c0 = time.perf_counter(), time.process_time()
    sfrf = sp.speed_frf(rpm=SPEEDS, freq_hz=FREQ_HZ, preload=PRELOAD, point="tool_tip")
    t_sweep, c_sweep = time.perf_counter() - t0, time.process_time() - c0
    print(f"speed sweep: {SPEEDS.size} speeds x (statics + modes + {FREQ_HZ.size}-point tool-tip "
          f"FRF matrix): {t_sweep:.2f} s wall, {c_sweep:.2f} s CPU (target < 10 s), "
          f"{1e3 * t_sweep / SPEEDS.size:.1f} ms per speed; cold start per speed "
          f"{1e3 * t_cold:.1f} ms (warm/cold {t_sweep / SPEEDS.size / t_cold:.2f})")
    yy = np.abs(sfrf.frf("yy"))
    band = FREQ_HZ > 300.0
    peaks = FREQ_HZ[band][np.argmax(yy[:, band], axis=1)]
    print(f"  dominant tool-tip peak: {peaks[0]:.0f} Hz at 0 rpm -> {peaks[-1]:.0f} Hz at 15000 rpm; "
          f"modal models of {sfrf.modal[0].n_modes} modes per speed")

    # phases of one warm-started speed
    o1 = sp.operating_point(rpm=7500.0, preload=PRELOAD)
    t0 = time.perf_counter()
    o2 = sp.operating_point(rpm=7650.0, preload=PRELOAD, guess=o1)
    t1 = time.perf_counter()
    lin = o2.linear()
    t2 = time.perf_counter()
    lin.modes(6)
    t3 = time.perf_counter()
    lin.receptance_matrix(FREQ_HZ)
    t4 = time.perf_counter()
    lin.tool_modal_model("tool_tip", 4)
    t5 = time.perf_counter()
    print(f"  one speed: statics {1e3 * (t1 - t0):.1f} ms ({o2.report.iterations} Newton "
          f"iterations), basis + reduction {1e3 * (t2 - t1):.1f} ms, modes {1e3 * (t3 - t2):.1f} ms, "
          f"FRF {1e3 * (t4 - t3):.1f} ms, modal model {1e3 * (t5 - t4):.1f} ms")

    bare = sd.examples.seed_spindle(tool=False)
    op_b = bare.operating_point(rpm=0.0, preload=PRELOAD)
    op_b.linear()
    t0, c0 = time.perf_counter(), time.process_time()
    th = sd.time_history(bare, sd.ImpactForce(peak=300.0, duration=2e-4), duration=0.02, dt=5e-6,
                         op=op_b, outputs=("nose",))
    t_th, c_th = time.perf_counter() - t0, time.process_time() - c0
    print(f"impact time history: {th.t.size - 1} steps of 5 us (20 ms), "
          f"{th.iterations[1:].mean():.2f} Newton iterations per step: {t_th:.2f} s wall, "
          f"{c_th:.2f} s CPU (target < 10 s)")
    a = th.response("nose", "y")
    print(f"  peak nose acceleration {np.max(np.abs(a)):.1f} m/s^2 for a 300 N, 0.2 ms impact")


if __name__ == "__main__":
    main()
