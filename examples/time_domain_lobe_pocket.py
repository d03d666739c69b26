"""Time-domain verification of a lobe pocket.

Lobes are linear theory; a planner who runs a cut deep inside a pocket wants to see it hold in a
simulation of the actual (nonlinear, tool-leaves-the-cut) milling process. This example takes
the Insperger & Stepan (2004) single-degree-of-freedom benchmark (f_n = 922 Hz, zeta = 0.011,
k = 1.34005e6 N/m, 2 flutes, Kt = 6e8 N/m^2, Kn = 2e8 N/m^2, a_e/D = 0.1, down milling), finds
its deepest pocket between 8,000 and 18,000 rpm by semi-discretization, and simulates
(:func:`stability.simulate`):

- inside the pocket at 80% of the limiting depth (expected stable),
- inside the pocket at 120% of the limiting depth (expected chatter),
- the same 80% depth at the speed of the lowest lobe next to the pocket (expected chatter),
- the planner's recommendation at that pocket (:func:`stability.recommend`, expected stable).

Module-level results: ``LOBES``, ``POCKET_RPM``, ``POCKET_DEPTH`` (m), ``CASES`` (list of dicts:
name, rpm, depth, sd_stable, chatter, metric, chatter_frequency), ``AGREE`` (every simulation
verdict equals the sd verdict), ``SECONDS``.

Set ``CHATTERKIT_EXAMPLES_FAST=1`` for a quick, coarser run (the tests do).
"""

import os
import time

import numpy as np

import stability
import tooling

FAST = os.environ.get("CHATTERKIT_EXAMPLES_FAST") == "1"
_t0 = time.perf_counter()

dyn = stability.ModalModel.uncoupled(x=[(922.0, 0.011, 1.34005e6)], label="Insperger & Stepan 2004")
cut = stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=2),
                    coefficients=tooling.CuttingCoefficients(ktc=6e8, krc=2e8),
                    radial_immersion=0.1, direction="down")
LOBES = stability.lobes(dyn, cut, rpm=np.linspace(8000.0, 18000.0, 51 if FAST else 201), method="sd",
                        depth_max=0.02)
i_peak = int(np.argmax(np.where(np.isfinite(LOBES.axial_depth), LOBES.axial_depth, 0.0)))
POCKET_RPM = float(LOBES.rpm[i_peak])
POCKET_DEPTH = float(stability.critical_depth(dyn, cut, rpm=POCKET_RPM, method="sd"))
# the lowest lobe depth within 25% below the pocket speed: the flank a speed error falls onto
near = (LOBES.rpm < POCKET_RPM) & (LOBES.rpm > 0.75 * POCKET_RPM)
i_low = int(np.flatnonzero(near)[np.argmin(LOBES.axial_depth[near])])
LOW_RPM = float(LOBES.rpm[i_low])

rec = stability.recommend(LOBES, stability.MachineLimits(max_rpm=18000.0), cut, dynamics=dyn, n_best=1,
                          simulate=False)
cases = [("pocket, 80% of the limit", POCKET_RPM, 0.8 * POCKET_DEPTH),
         ("pocket, 120% of the limit", POCKET_RPM, 1.2 * POCKET_DEPTH),
         ("next lobe, same depth", LOW_RPM, 0.8 * POCKET_DEPTH),
         ("recommendation", rec.best["rpm"], rec.best["axial_depth"])]
revolutions = 60 if FAST else 120
CASES = []
for name, n, a in cases:
    a_crit = stability.critical_depth(dyn, cut, rpm=n, method="sd")
    res = stability.simulate(dyn, cut, rpm=n, axial_depth=a, feed_per_tooth=1e-4, revolutions=revolutions)
    CASES.append({"name": name, "rpm": n, "depth": a, "sd_stable": bool(a < a_crit),
                  "chatter": bool(res.chatter), "metric": float(res.metric),
                  "chatter_frequency": float(res.chatter_freq_hz)})
AGREE = all(c["sd_stable"] != c["chatter"] for c in CASES)
SECONDS = time.perf_counter() - _t0

if __name__ == "__main__":
    print(f"pocket at {POCKET_RPM:.0f} rpm, limiting depth {POCKET_DEPTH * 1e3:.3f} mm")
    for c in CASES:
        print(f"  {c['name']:<28} {c['rpm']:7.0f} rpm {c['depth'] * 1e3:6.3f} mm  sd stable: {c['sd_stable']!s:5}"
              f"  simulated chatter: {c['chatter']!s:5}  metric {c['metric']:.3g}")
    print("simulation agrees with sd:", AGREE, f"({SECONDS:.1f} s)")
