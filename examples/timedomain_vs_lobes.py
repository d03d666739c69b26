"""Time-domain check of stability lobes: the Insperger & Stepan (2004) 1-DOF benchmark.

Semi-discretization lobes (``stability.lobes``) next to a time-domain map
(``stability.simulate_grid``: regenerative chip thickness, tool leaving the cut), plus one
stable and one chattering cut in detail: forces, vibration, surface location error and the
chatter frequency. Results are exposed at module level (checked by
``tests/test_example_timedomain.py``); run as a script to save the figure:

    python examples/timedomain_vs_lobes.py [figure.png]
"""

from __future__ import annotations

import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

import stability  # noqa: E402
import tooling  # noqa: E402

# Insperger & Stepan (2004): m = 0.03993 kg, f_n = 922 Hz, zeta = 0.011, Kt = 6e8, Kn = 2e8 N/m^2,
# 2 flutes, a_e/D = 0.1, down milling
dyn = stability.ModalModel.uncoupled(x=[(922.0, 0.011, 1.34005e6)])
cut = stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=2),
                    coefficients=tooling.CuttingCoefficients(ktc=6e8, krc=2e8),
                    radial_immersion=0.1, direction="down")

rpm = np.linspace(5000.0, 25000.0, 21)
depth = np.linspace(0.25e-3, 5e-3, 20)
lobes = stability.lobes(dyn, cut, rpm=np.linspace(5000.0, 25000.0, 201), method="sd",
                        depth_max=6e-3)
grid = stability.simulate_grid(dyn, cut, rpm=rpm, axial_depth=depth, feed_per_tooth=1e-4,
                               revolutions=60, steps_per_tooth=64)

# agreement on grid points more than 10 % (in depth) from every sd boundary crossing
_at = stability.lobes(dyn, cut, rpm=rpm, method="sd", depth_max=6e-3)
_agree, _count = 0, 0
for i, crossings in enumerate(_at.crossings):
    for j, a in enumerate(depth):
        if crossings.size and np.min(np.abs(a - crossings) / crossings) <= 0.1:
            continue
        _count += 1
        _agree += bool(grid.chatter[i, j]) == bool(np.searchsorted(crossings, a) % 2 == 1)
agreement = _agree / _count
points_compared = _count

# one stable and one chattering cut at 15000 rpm (critical depth 4.346 mm, flip lobe)
stable_cut = stability.simulate(dyn, cut, 15000.0, 3e-3, 1e-4, revolutions=60,
                                steps_per_tooth=128)
chatter_cut = stability.simulate(dyn, cut, 15000.0, 5e-3, 1e-4, revolutions=60,
                                 steps_per_tooth=128)


def figure(path=None):
    """Lobes with the time-domain map, and the two cuts; saved atomically when ``path`` given."""
    import matplotlib

    if path is not None:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(11, 8))
    ax0 = fig.add_subplot(2, 1, 1)
    lobes.plot(ax=ax0)
    grid.plot(ax=ax0)
    ax0.set_title(f"sd lobes and time-domain verdicts ({100 * agreement:.0f} % agree away "
                  f"from the boundary)")
    axs = [fig.add_subplot(2, 2, 3), fig.add_subplot(2, 2, 4)]
    for ax, res in zip(axs, (stable_cut, chatter_cut)):
        ax.plot(res.time * 1e3, res.displacement[:, 0] * 1e6, lw=0.6)
        ax.plot(res.sample_time * 1e3, res.samples[:, 0] * 1e6, "k.", ms=3)
        ax.set_xlabel("time (ms)")
        ax.set_ylabel("x (um)")
        ax.set_title(f"{res.axial_depth * 1e3:g} mm: {'chatter' if res.chatter else 'stable'}, "
                     f"metric {res.metric:.2g}")
    fig.tight_layout()
    if path is not None:
        tmp = path + ".tmp.png"
        fig.savefig(tmp, dpi=120)
        os.replace(tmp, path)
    return fig


if __name__ == "__main__":
    print(f"time-domain vs sd: {100 * agreement:.1f} % of {points_compared} grid points agree")
    print(f"15000 rpm, 3 mm: chatter={stable_cut.chatter}, SLE={stable_cut.surface_location_error * 1e6:.2f} um, "
          f"Fx p-p={stable_cut.force_peak_to_peak[0]:.1f} N")
    print(f"15000 rpm, 5 mm: chatter={chatter_cut.chatter}, f_c={chatter_cut.chatter_freq_hz:.0f} Hz "
          f"(tooth passing {15000 / 60 * 2:.0f} Hz)")
    if len(sys.argv) > 1:
        figure(sys.argv[1])
