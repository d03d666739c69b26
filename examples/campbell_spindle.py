"""Campbell diagram of a spindle-like rotor.

A hollow stepped steel shaft (nose, front bearing seats, body, rear bearing seat, pulley end),
a pulley modelled as a rigid disk from its geometry, a tool-holder mass at the nose, stiff
linear bearings (two front, one rear). Prints the Campbell table and the critical speeds, and
saves a plot (PNG) and the table (CSV) at the chosen output path.

Run::

    python examples/campbell_spindle.py [output.png]     # default out/campbell.png

Results are exposed at module level (``rotor``, ``campbell``, ``table``, ``critical_speeds``)
so that ``tests/test_examples.py`` can check them.
"""

from __future__ import annotations

import os
import sys
import tempfile

import numpy as np

import spindle_dyn as sd

steel = sd.Material(E=210e9, nu=0.3, rho=7850.0, name="steel")

# sections from the nose (x = 0) to the pulley end: (length, d_out, d_in) in m
shaft = sd.Shaft(sections=[(0.070, 0.085, 0.040),     # nose with the holder taper region
                           (0.080, 0.070, 0.040),     # front bearing seats
                           (0.230, 0.065, 0.035),     # body (motor rotor region)
                           (0.050, 0.055, 0.030),     # rear bearing seat
                           (0.090, 0.045, 0.030)],    # pulley end
                 material=steel, max_element_length=0.02)
pulley = sd.Disk.from_geometry(x=0.49, d_out=0.13, d_in=0.045, thickness=0.045, material=steel, name="pulley")
holder = sd.Disk(x=0.0, mass=1.2, Id=1.5e-3, Ip=1.2e-3, name="tool holder")
bearings = [sd.LinearBearing(x=0.085, kyy=2.5e8, kzz=2.5e8, kxx=1.0e8, cyy=600.0, czz=600.0, name="front 1"),
            sd.LinearBearing(x=0.135, kyy=2.5e8, kzz=2.5e8, cyy=600.0, czz=600.0, name="front 2"),
            sd.LinearBearing(x=0.405, kyy=1.2e8, kzz=1.2e8, cyy=300.0, czz=300.0, name="rear")]

rotor = sd.Rotor(shaft, disks=[holder, pulley], bearings=bearings, gyroscopic=True,
                 centrifugal=False, modal_damping=0.02)

speeds_rpm = np.linspace(0.0, 30000.0, 31)
campbell = rotor.campbell(speeds_rpm, n=6, kind="lateral")
table = campbell.to_frame()
critical_speeds = rotor.critical_speeds(speeds_rpm, n=6, whirl="forward", kind="lateral")


def _atomic_write(path: str, write) -> None:
    """Write through a temporary file in the same directory, then rename over ``path``."""
    directory = os.path.dirname(os.path.abspath(path))
    os.makedirs(directory, exist_ok=True)
    suffix = os.path.splitext(path)[1]
    fd, tmp = tempfile.mkstemp(dir=directory, suffix=suffix, prefix=".tmp-")
    os.close(fd)
    try:
        write(tmp)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)          # mkstemp creates 0600; give the usual mode
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


def main(output: str = os.path.join("out", "campbell.png")) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    pivot = table.pivot(index="rpm", columns="mode", values="freq_hz")
    print("Campbell diagram, damped natural frequencies (Hz) of the lateral branches:")
    print(pivot.iloc[::3].round(1).to_string())
    print()
    print("whirl at the top speed:", ", ".join(campbell.whirl[-1]))
    print("critical speeds (forward whirl, 1x):")
    print(critical_speeds.round(1).to_string(index=False))

    fig, ax = plt.subplots(figsize=(7, 5))
    campbell.plot(ax=ax, orders=(1.0, 2.0))
    ax.set_title("Spindle-like rotor: Campbell diagram")
    _atomic_write(output, lambda p: fig.savefig(p, dpi=120, format="png"))
    plt.close(fig)
    csv = os.path.splitext(output)[0] + ".csv"
    _atomic_write(csv, lambda p: table.to_csv(p, index=False))
    print(f"\nwrote {output} and {csv}")


if __name__ == "__main__":
    main(*sys.argv[1:2])
