"""Preload design study: how the bearing preload of the example spindle moves its lobes and
its best chatter-free operating point.

The spindle is ``spindle_dyn.spindle.examples.seed_spindle()`` (after Cao & Altintas 2004: two
XCS71914E at the front, three XCS71911E at the rear on a sliding sleeve, CAT40 shrink-fit holder
with a 20 mm 4-flute end mill at 60 mm stick-out), mounted in the machine head. For each preload
the tool-tip FRFs are computed at a few speeds up to 15,000 rpm (bearings updated at each speed:
light preloads soften much more with speed), semi-discretization lobes follow for a quarter-
immersion down-milling cut in Al 7075-T6, and :func:`stability.recommend` picks the best
operating point up to 15,000 rpm (sd and time-domain checked).

Higher preload stiffens the bearings (the seed's Fig. 9) and raises the spindle modes (Fig. 14),
but costs heat and bearing life; this study shows what it buys in removal rate.

Module-level results: ``PRELOADS`` (N), ``MODE_HZ`` (dominant tool-tip mode at 0 rpm and at the
top speed, Hz, shape (n_preload, 2)), ``MIN_DEPTH`` (smallest lobe depth over the speed range, m),
``BEST`` (best recommended row per preload, dicts), ``LOBES`` (one per preload), ``SECONDS``.

Set ``CHATTERKIT_EXAMPLES_FAST=1`` for a quick, coarser run (the tests do).
"""

import os
import time

import numpy as np

import spindle_dyn as sd
import stability
import tooling

FAST = os.environ.get("CHATTERKIT_EXAMPLES_FAST") == "1"
_t0 = time.perf_counter()

PRELOADS = np.array([300.0, 900.0, 1500.0] if FAST else [300.0, 600.0, 900.0, 1200.0, 1500.0])
spindle = sd.examples.seed_spindle(mounting=sd.FlangeMount(positions=(0.03, 0.45)))
computed_rpm = np.linspace(0.0, 15000.0, 4 if FAST else 7)
freq_hz = np.linspace(0.0, 4000.0, 800 if FAST else 1500)
rpm = np.linspace(6000.0, 15000.0, 24 if FAST else 60)
material = tooling.workpiece_material("al7075-t6")
cut = stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=4), coefficients=material.coefficients,
                    radial_depth=0.005, direction="down")
# no power limit here, to isolate what the dynamics allow (a 15 kW spindle would cap the removal
# rate at about 600 cm^3/min in this cut whatever the preload)
limits = stability.MachineLimits(max_rpm=15000.0, axial_depth_range=(0.0, 0.04))

MODE_HZ, MIN_DEPTH, BEST, LOBES = [], [], [], []
for preload in PRELOADS:
    frfs = spindle.speed_frf(rpm=computed_rpm, freq_hz=freq_hz, preload=float(preload), n_modal=1)
    MODE_HZ.append([m.freq_hz[np.argmin(m.stiffness)] for m in (frfs.modal[0], frfs.modal[-1])])
    lob = stability.lobes(frfs, cut, rpm=rpm, method="sd", depth_max=0.04)
    LOBES.append(lob)
    MIN_DEPTH.append(float(np.min(lob.axial_depth)))
    rec = stability.recommend(lob, limits, cut, dynamics=frfs, n_best=1, revolutions=20 if FAST else 30)
    BEST.append(rec.best)
MODE_HZ = np.array(MODE_HZ)
MIN_DEPTH = np.array(MIN_DEPTH)
SECONDS = time.perf_counter() - _t0

if __name__ == "__main__":
    print(" preload  mode 0 rpm  mode 15k rpm  min lobe depth   best rpm   a_p (mm)  MRR (cm3/min)  reason")
    for p, f, d, b in zip(PRELOADS, MODE_HZ, MIN_DEPTH, BEST):
        print(f"{p:8.0f} {f[0]:10.0f} {f[1]:12.0f} {d * 1e3:12.2f} mm {b['rpm']:10.0f} {b['axial_depth'] * 1e3:9.2f}"
              f" {b['mrr_cm3_min']:13.1f}  {b['reason']}")
    print(f"{SECONDS:.1f} s")
