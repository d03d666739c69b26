"""The report's recommendation stage: best-first (lazy) against exhaustive checking, one process.

``chatterkit report``'s analysis (``chatterkit.app.pipeline.run`` on the built-in example spec,
no report files) runs up to its recommendation stage; there ``stability.recommend`` is called
with the pipeline's own arguments (``verify_method="auto"``, ``simulate=True``, the example's
two radial depths and the spindle's speed-dependent 24-state tool-point model) twice or more,
alternating:

- ``exhaustive``: ``stability.recommend.LAZY_VERIFICATION = False`` -- every shortlisted row
  (up to max(3 n_best, n_best + 4)) checked by the critical depth at 3 speeds, then ranked;
- ``lazy``: ``LAZY_VERIFICATION = True`` (the default) -- the best unchecked row checked until
  the best checked row outranks every unchecked one.

Printed per run: CPU and wall seconds, the critical depths computed (calls of
``critical_depth``), the rows checked, the time-domain checks run; then whether every returned
and rejected row (rank, rpm, depths, check depth, margins, reason, time-domain result and
metric) is identical between the two. With ``--profile`` the lazy run's cProfile top entries
are printed too. With ``--finish`` the analysis then runs to its end on the lazy result.

Run from the repository root: ``python benchmarks/bench_recommend.py [--rounds N] [--profile]``.
The machine may be shared: the load average is printed; CPU seconds are the steadier figure.
"""

import argparse
import importlib
import math
import os
import time
import warnings

import stability
from chatterkit.app import pipeline
from chatterkit.app.spec import load_spec

rec_module = importlib.import_module("stability.recommend")
dde_module = importlib.import_module("stability.milling_dde")
real_recommend = stability.recommend
real_critical_depth = rec_module.critical_depth
real_simulate = rec_module._simulate_one


class _Done(Exception):
    pass


def _same(a, b):
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


def _rows_equal(r1, r2):
    if len(r1) != len(r2):
        print(f"  {len(r1)} rows against {len(r2)}")
        return False
    for i, (a, b) in enumerate(zip(r1, r2)):
        for k in set(a) | set(b):
            if k not in a or k not in b or not _same(a[k], b[k]):
                print(f"  row {i}: {k}: {a.get(k)!r} against {b.get(k)!r}")
                return False
    return True


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=1, help="pairs of runs (order alternating)")
    ap.add_argument("--profile", action="store_true", help="cProfile the (last) lazy run")
    ap.add_argument("--finish", action="store_true", help="run the analysis to its end")
    opts = ap.parse_args()
    counts = {"critical_depth": 0, "simulate": 0}

    def counted_cd(*a, **k):
        counts["critical_depth"] += 1
        return real_critical_depth(*a, **k)

    def counted_sim(*a, **k):
        counts["simulate"] += 1
        return real_simulate(*a, **k)

    rec_module.critical_depth = counted_cd
    rec_module._simulate_one = counted_sim
    runs = []

    def bench(*args, **kwargs):
        kwargs["progress"] = None
        order = []
        for r in range(opts.rounds):
            order += [False, True] if r % 2 == 0 else [True, False]
        for lazy in order:
            rec_module.LAZY_VERIFICATION = lazy
            counts.update(critical_depth=0, simulate=0)
            # the same start for every run: the sd engine memoizes its unit-depth force averages
            # at the first speed needing them (1e-16 rounding between speeds' angle grids), so a
            # critical depth's last digits depend on what ran before it in the process
            dde_module._MEMO.clear()
            prof = None
            if opts.profile and lazy:
                import cProfile
                prof = cProfile.Profile()
                prof.enable()
            t0, c0 = time.perf_counter(), time.process_time()
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                rec = real_recommend(*args, **kwargs)
            wall, cpu = time.perf_counter() - t0, time.process_time() - c0
            if prof is not None:
                prof.disable()
                runs_prof[0] = prof
            runs.append({"lazy": lazy, "rec": rec, "cpu": cpu, "wall": wall, **counts,
                         "load": os.getloadavg()[0]})
        rec_module.LAZY_VERIFICATION = True
        if not opts.finish:
            raise _Done
        return runs[-1]["rec"] if runs[-1]["lazy"] else runs[-2]["rec"]

    runs_prof = [None]
    stability.recommend = bench
    t0 = time.perf_counter()
    try:
        pipeline.run(load_spec(None), jobs=1)
    except _Done:
        pass
    finally:
        stability.recommend = real_recommend
    print(f"analysis up to the recommendation: {time.perf_counter() - t0:.1f} s wall in all")
    print(f"{'run':>10} {'CPU s':>7} {'wall s':>7} {'crit. depths':>12} {'rows checked':>12} "
          f"{'time-domain':>11} {'load':>5}")
    for r in runs:
        s = r["rec"].settings
        print(f"{'lazy' if r['lazy'] else 'exhaustive':>10} {r['cpu']:7.1f} {r['wall']:7.1f} "
              f"{r['critical_depth']:12d} {s.get('rows_checked')!s:>12} {r['simulate']:11d} {r['load']:5.1f}")
    full = [r for r in runs if not r["lazy"]]
    lazy = [r for r in runs if r["lazy"]]
    cpu_f = sum(r["cpu"] for r in full) / len(full)
    cpu_l = sum(r["cpu"] for r in lazy) / len(lazy)
    wall_f = sum(r["wall"] for r in full) / len(full)
    wall_l = sum(r["wall"] for r in lazy) / len(lazy)
    print(f"exhaustive / lazy: CPU {cpu_f / cpu_l:.2f}x, wall {wall_f / wall_l:.2f}x")
    ref = full[0]["rec"]
    for r in runs:
        same = (_rows_equal(r["rec"].rows, ref.rows) and _rows_equal(r["rec"].rejected, ref.rejected)
                and sorted(r["rec"].simulations) == sorted(ref.simulations))
        print(f"{'lazy' if r['lazy'] else 'exhaustive'}: rows, rejected rows and simulations "
              f"identical to the first exhaustive run: {same}")
    for row in ref.rows:
        print(f"  rank {row['rank']}: {row['rpm']:.0f} rpm, a_p {row['axial_depth'] * 1e3:.3f} mm, "
              f"a_e {row['radial_depth'] * 1e3:.1f} mm, {row['reason']}, check "
              f"{row['check_axial_depth'] * 1e3:.3f} mm, margin {row['depth_margin']:.3f}, "
              f"{row['time_domain']}")
    for row in ref.rejected:
        print(f"  rejected: {row.get('rpm', float('nan')):.0f} rpm: {row.get('rejected_because')}")
    if runs_prof[0] is not None:
        import pstats

        pstats.Stats(runs_prof[0]).sort_stats("cumulative").print_stats(25)


if __name__ == "__main__":
    main()
