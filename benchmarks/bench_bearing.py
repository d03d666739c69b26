"""Timing of the Jones bearing element (issue 3 speed targets). Prints its figures.

Targets: one warm-started state with tangent stiffness of a 32-ball bearing at 15,000 rpm under
combined load < 100 us; a cold start from the axial guess < 1 ms; a 200-speed sweep of set
stiffness < 0.2 s. Baseline in the same process: the pure-numpy twin of the kernel.

Run from the repository root: ``python benchmarks/bench_bearing.py``.
"""

import time

import numpy as np

import spindle_dyn as sd
from spindle_dyn.bearings import _kernels as kernels


CPU = {}


def best_of(fn, n, repeat=5):
    """Best mean wall time per call over ``repeat`` runs of ``n`` calls (s).

    The best mean CPU time of this process is kept in ``CPU[fn]`` (less sensitive to other
    processes competing for the cores).
    """
    best = np.inf
    best_cpu = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        c = time.process_time()
        for _ in range(n):
            fn()
        best = min(best, (time.perf_counter() - t) / n)
        best_cpu = min(best_cpu, (time.process_time() - c) / n)
    CPU[fn] = best_cpu
    return best


def main():
    t0 = time.perf_counter()
    b = sd.bearing_catalog["XCS71914E"]
    d = np.array([8e-6, 3e-6, -1.5e-6, 2e-5, -1e-5])      # preload + radial + tilt
    rpm = 15000.0
    st = b.state(d, rpm)
    print(f"first call (import + numba compile or cache load): {time.perf_counter() - t0:.2f} s")
    d_near = d * (1 + 1e-3)

    f_warm = lambda: b.state(d_near, rpm, warm_start=st)   # noqa: E731
    f_cold = lambda: b.state(d, rpm)                        # noqa: E731
    warm = best_of(f_warm, 2000)
    cold = best_of(f_cold, 1000)
    print(f"state + stiffness, 32 balls, 15000 rpm, combined load, warm start: {warm * 1e6:8.1f} us wall, "
          f"{CPU[f_warm] * 1e6:6.1f} us CPU (target < 100 us)")
    print(f"state + stiffness, 32 balls, 15000 rpm, combined load, cold start: {cold * 1e6:8.1f} us wall, "
          f"{CPU[f_cold] * 1e6:6.1f} us CPU (target < 1000 us)")

    geo, (cfi, cfo), (cp, sp) = b._geo(rpm, True, True, "auto", "seed")
    twin = best_of(lambda: kernels.bearing_state_numpy(d, cp, sp, geo, cfi, cfo, st._ctrl), 20, 3)
    print(f"numpy twin (baseline), same state:                                 {twin * 1e6:8.1f} us "
          f"(kernel cold start is {twin / cold:.0f}x faster)")

    s_opt = b.solve(loads=(300.0, 200.0, -100.0, 1.0, -0.5), rpm=rpm)
    solve_t = best_of(lambda: b.solve(loads=(300.0, 200.0, -100.0, 1.0, -0.5), rpm=rpm), 20, 3)
    print(f"solve (inverse problem), combined loads, 15000 rpm:                {solve_t * 1e3:8.2f} ms "
          f"(residual {np.max(np.abs(s_opt.loads - (300, 200, -100, 1, -0.5))):.1e} N)")

    rpms = np.linspace(0.0, 20000.0, 200)
    for kind in ("rigid", "spring"):
        s = sd.BearingSet(b, "DB", preload=300.0, preload_type=kind)
        s.sweep(rpms[:3])
        t = best_of(lambda: s.sweep(rpms), 1, 3)
        print(f"200-speed set stiffness sweep, DB pair, {kind:6s} preload:            {t:8.3f} s (target < 0.2 s)")
    s = sd.BearingSet(sd.bearing_catalog["XCS71911E"], "TBT", preload=300.0, preload_type="rigid")
    s.sweep(rpms[:3])
    t = best_of(lambda: s.sweep(rpms), 1, 3)
    print(f"200-speed set stiffness sweep, TBT triple, rigid preload:          {t:8.3f} s (target < 0.2 s)")


if __name__ == "__main__":
    main()
