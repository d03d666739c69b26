"""Time the main job: ``chatterkit report`` on the built-in example (target: under 60 s on a
2-core machine), step by step, serial and with two worker processes.

Run from the repository root: ``python benchmarks/bench_report.py``. The first run in a fresh
environment includes numba's compilation of every kernel (cached afterwards); this script runs
the job once to warm the caches, then times it.
"""

import os
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from chatterkit.app.pipeline import run  # noqa: E402
from chatterkit.app.spec import load_spec  # noqa: E402


def timed(jobs, out):
    w0, c0 = time.perf_counter(), time.process_time()
    res = run(load_spec(None), jobs=jobs, report_dir=out)
    return time.perf_counter() - w0, time.process_time() - c0, res


def main():
    out = tempfile.mkdtemp(prefix="bench-report-")
    w, c, _ = timed(1, out)
    print(f"warm-up (includes any numba compilation): wall {w:.1f} s, main-process CPU {c:.1f} s")
    w1, c1, res = timed(1, out)
    print(f"chatterkit report, built-in example, --jobs 1: wall {w1:.1f} s (target < 60 s), "
          f"CPU {c1:.1f} s")
    for k, v in res.timings.items():
        print(f"  {k:<22} {v:6.1f} s")
    w2, _, _ = timed(2, out)
    print(f"--jobs 2: wall {w2:.1f} s, speed-up {w1 / w2:.2f}x over --jobs 1")
    print(f"load average during the run: {os.getloadavg()[0]:.1f} (other processes share the cores)")


if __name__ == "__main__":
    main()
