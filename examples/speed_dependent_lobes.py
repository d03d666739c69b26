"""Stability lobes of the example spindle with its standstill FRF and with its speed-dependent
FRFs (issue 5; spindle model of issue 4, after Cao & Altintas 2004 / 2007).

The tool-tip receptance of ``spindle_dyn.spindle.examples.seed_spindle()`` (CAT40 shrink-fit holder,
20 mm 4-flute end mill, 900 N preload, housing flange-mounted) is computed at speeds 0-15,000 rpm with the bearings
updated at each speed (softening from centrifugal and gyroscopic ball loads). Half-immersion
down milling of Al 7075-T6 (``tooling.workpiece_material("al7075-t6")``):

- ``lobes_static``: zero-order lobes with the 0 rpm FRF at every speed (the usual practice of
  a tap test on the idle spindle);
- ``lobes_speed``: zero-order lobes with the FRF of each speed (linearly interpolated between
  the nine computed speeds).

Run ``python examples/speed_dependent_lobes.py`` to print the comparison and write
``out/speed_dependent_lobes.png``. Results are module-level, checked by tests/test_examples.py.
"""

import numpy as np

import spindle_dyn as sd
import stability
import tooling

# mounted in the machine's spindle head (flange springs at both housing ends), not hung
# free-free as in the seed's tap tests: the soft strings would add rigid-body chatter bands
spindle = sd.examples.seed_spindle(mounting=sd.FlangeMount(positions=(0.03, 0.45)))
computed_rpm = np.linspace(0.0, 15000.0, 9)
freq_hz = np.linspace(20.0, 5000.0, 2500)
frfs = spindle.speed_frf(rpm=computed_rpm, freq_hz=freq_hz, preload=900.0, n_modal=1)

material = tooling.workpiece_material("al7075-t6")
cutter = tooling.EndMill(diameter=0.020, flutes=4, helix_deg=30.0)
cut = stability.Cut(tool=cutter, coefficients=material.coefficients, radial_immersion=0.5,
                    direction="down")

rpm = np.linspace(2000.0, 15000.0, 400)
frf_standstill = sd.FRFMatrix.from_array(freq_hz, frfs.values[0], label="tool tip, 0 rpm")
lobes_static = stability.lobes(frf_standstill, cut, rpm, method="zoa")
lobes_speed = stability.lobes(frfs, cut, rpm, method="zoa")

depth_static = lobes_static.axial_depth    # m
depth_speed = lobes_speed.axial_depth      # m
chatter_static_hz = lobes_static.chatter_freq_hz
chatter_speed_hz = lobes_speed.chatter_freq_hz


def _best_pocket(depth, low=8000.0):
    """Speed (rpm) and depth (m) of the highest stable pocket above ``low`` rpm."""
    sel = rpm >= low
    i = int(np.argmax(np.where(sel, depth, -np.inf)))
    return float(rpm[i]), float(depth[i])


best_rpm_static, best_depth_static = _best_pocket(depth_static)
best_rpm_speed, best_depth_speed = _best_pocket(depth_speed)
# the dominant tool-tip mode at standstill and at the top speed (Hz)
mode_hz = np.array([frfs.modal[0].freq_hz[np.argmin(frfs.modal[0].stiffness)],
                    frfs.modal[-1].freq_hz[np.argmin(frfs.modal[-1].stiffness)]])

if __name__ == "__main__":
    from pathlib import Path

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    print(f"dominant tool-tip mode: {mode_hz[0]:.0f} Hz at 0 rpm, {mode_hz[1]:.0f} Hz at 15,000 rpm")
    print(f"best pocket above 8,000 rpm, 0 rpm FRF:       {best_rpm_static:7.0f} rpm, "
          f"{1e3 * best_depth_static:.2f} mm")
    print(f"best pocket above 8,000 rpm, speed-dependent: {best_rpm_speed:7.0f} rpm, "
          f"{1e3 * best_depth_speed:.2f} mm")
    fig, ax = plt.subplots(figsize=(8, 4))
    lobes_static.plot(ax=ax, label="0 rpm FRF")
    lobes_speed.plot(ax=ax, label="speed-dependent FRFs")
    ax.legend()
    Path("out").mkdir(exist_ok=True)
    fig.savefig("out/speed_dependent_lobes.png", dpi=150)
