"""The report's lobe stages on the example's many-mode tool-point model: old and new resolution
rule, in one process.

``chatterkit report``'s analysis (``chatterkit.app.pipeline.run`` on the built-in example, no
report files) runs twice in this process, the order alternating with ``--rounds``:

- ``old``: ``stability.lobes.LEAD_MODE_STEPS = False`` -- the first resolution of the sd ladder
  is 8 steps per period of the *highest* retained mode (3.7 kHz on the example's 12-mode,
  24-state model);
- ``new``: ``LEAD_MODE_STEPS = True`` (the default) -- 8 steps per period of the cut's lead mode
  and 2 per period of the highest one; the ladder certifies a depth only once its coarse level
  resolves the chatter mode of that crossing with 8 steps per period
  (:mod:`stability._resolution`).

Printed per run: CPU and wall seconds of each stage (``Analysis.cpu_timings`` / ``timings``);
then the recommendations (rpm, depth, width, reason, check depth) and the tool-point model
check ratios of both, and the largest relative difference of the lobe depths old against new
(both are within their own ``depth_error``; see tests/test_many_mode_lobes.py for the check
against converged depths).

Run from the repository root: ``python benchmarks/bench_many_mode_lobes.py [--rounds N]
[--jobs J]``. The machine may be shared: the load average is printed; CPU seconds are the
steadier figure.
"""

import argparse
import os
import sys
import time
import warnings

for _k in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_k, "1")

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import importlib  # noqa: E402

import numpy as np  # noqa: E402

STAGES = ("spindle FRFs", "lobes", "recommendation", "static lobes")


def _run(lead, jobs):
    from chatterkit.app.pipeline import run
    from chatterkit.app.spec import load_spec
    mod = importlib.import_module("stability.lobes")
    mod.LEAD_MODE_STEPS = lead
    w0, c0 = time.perf_counter(), time.process_time()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = run(load_spec(None), jobs=jobs)
    return res, time.perf_counter() - w0, time.process_time() - c0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=1)
    a = ap.parse_args()
    import stability
    from chatterkit.app.pipeline import build_spindle  # noqa: F401  (imports, numba cache)
    # warm the sd kernels on a small many-mode problem (the cache on disk is usually warm)
    dyn = stability.ModalModel.uncoupled(x=[(900.0, 0.03, 2e7), (2500.0, 0.03, 6e7)],
                                         y=[(950.0, 0.03, 2e7)])
    import tooling
    cut = stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=4),
                        coefficients=tooling.CuttingCoefficients(ktc=7e8, krc=2.1e8),
                        radial_immersion=0.25)
    stability.lobes(dyn, cut, [9000.0, 9100.0])
    results = {}
    for r in range(a.rounds):
        order = (False, True) if r % 2 == 0 else (True, False)
        for lead in order:
            res, w, c = _run(lead, a.jobs)
            name = "new" if lead else "old"
            print(f"round {r + 1} {name}: total {c:.1f} s CPU ({w:.1f} s wall, jobs={a.jobs}); "
                  + "; ".join(f"{s} {res.cpu_timings.get(s, np.nan):.1f} s CPU "
                              f"({res.timings.get(s, np.nan):.1f} s wall)" for s in STAGES),
                  flush=True)
            if name not in results or c < results[name][2]:
                results[name] = (res, w, c)
    old, new = results["old"][0], results["new"][0]
    print(f"\nCPU old / new: {results['old'][2] / results['new'][2]:.2f}x (whole analysis); per stage: "
          + "; ".join(f"{s} {old.cpu_timings[s] / new.cpu_timings[s]:.2f}x" for s in STAGES
                      if s in old.cpu_timings and s in new.cpu_timings))
    for name, res in (("old", old), ("new", new)):
        print(f"\nrecommendations ({name}):")
        for row in res.recommendation.rows:
            print(f"  {row['rank']}: {row['rpm']:.0f} rpm, a_p {row['axial_depth'] * 1e3:.2f} mm x a_e "
                  f"{row['radial_depth'] * 1e3:.0f} mm, {row['reason']}, lobe "
                  f"{row['lobe_axial_depth'] * 1e3:.2f} mm, check {row['check_axial_depth'] * 1e3:.2f} mm, "
                  f"time domain {row.get('time_domain', '')}")
        print(f"model check ({name}): " + ", ".join(
            f"{r['optimism']:.3f}{' FLAGGED' if r['flagged'] else ''}" for r in (res.model_check or [])))
    for k, (lo, ln) in enumerate(zip(old.lobes, new.lobes)):
        d0, d1 = np.asarray(lo.axial_depth), np.asarray(ln.axial_depth)
        both = np.isfinite(d0) & np.isfinite(d1)
        rel = (d1[both] - d0[both]) / d0[both]
        print(f"lobes width {k}: {both.sum()} finite in both, {int((np.isfinite(d0) != np.isfinite(d1)).sum())} "
              f"finite in one only; new/old - 1 in [{rel.min() * 100:+.2f}, {rel.max() * 100:+.2f}] %; "
              f"depth_error/depth max old {np.nanmax(lo.depth_error[both] / d0[both]) * 100:.2f} %, new "
              f"{np.nanmax(ln.depth_error[both] / d1[both]) * 100:.2f} %; mean steps old "
              f"{np.mean(lo.steps):.0f}, new {np.mean(ln.steps):.0f}")
    print(f"load average: {os.getloadavg()[0]:.1f} (other processes share the cores)")


if __name__ == "__main__":
    main()
