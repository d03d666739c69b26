"""Converged references of tests/test_many_mode_lobes.py: sd lobes on the example's 24-state
tool-point models (standstill and 15,000 rpm, as written in that test), old resolution rule
(``stability.lobes.LEAD_MODE_STEPS = False``) at ``rtol_depth = 1e-3``, then the default rule at
``rtol_depth = 0.01``: depth (m), depth_error (m), final steps per tooth period, chatter
frequency (Hz) and CPU seconds of each.

Run from the repository root: ``python benchmarks/study_many_mode_convergence.py [s5|m5|m2 ...]``
(default all three cases).
"""

import importlib
import os
import sys
import time
import warnings

for _k in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_k, "1")
_root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, _root)
sys.path.insert(0, os.path.join(_root, "tests"))

import numpy as np  # noqa: E402

import stability  # noqa: E402
import test_many_mode_lobes as T  # noqa: E402

CASES = {"s5": (T.STANDSTILL, 0.005, 0.02, [3000.0, 6130.0, 10304.0, 15000.0]),
         "m5": (T.AT_15000, 0.005, 0.02, [11347.0, 14478.0, 15000.0]),
         "m2": (T.AT_15000, 0.002, None, [6000.0, 15000.0])}


def main():
    mod = importlib.import_module("stability.lobes")
    warnings.simplefilter("ignore")
    for which in sys.argv[1:] or sorted(CASES):
        rows, a_e, depth_max, rpm = CASES[which]
        model, cut = T._model(rows), T._cut(a_e)
        for lead, rt in ((False, 1e-3), (True, 0.01)):
            mod.LEAD_MODE_STEPS = lead
            t = time.process_time()
            lob = stability.lobes(model, cut, rpm, method="sd", depth_max=depth_max, rtol_depth=rt)
            print(which, "new rule" if lead else "old rule (reference)", f"rtol {rt:g}",
                  f"{time.process_time() - t:.1f} s CPU", "depth", [float(f"{x:.6g}") for x in lob.depth],
                  "err", [float(f"{x:.3g}") for x in lob.depth_error], "steps", lob.steps.tolist(),
                  "chatter Hz", np.round(lob.chatter_freq_hz).tolist(), flush=True)
    mod.LEAD_MODE_STEPS = True


if __name__ == "__main__":
    main()
