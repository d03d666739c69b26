"""Speed studies of the seed-like spindle (after Cao & Altintas 2004, Figs. 15, 16 and 17).

``spindle_dyn.spindle.examples.seed_spindle(tool=False)``, hydraulic (constant-force) preload, speeds
0-15,000 rpm, every speed's static solution warm-started from the previous one:

- Fig. 15: stiffness and contact angles of the front bearing #1 in the assembly at several
  preloads, with and without the ball gyroscopic moments;
- Fig. 16: the shaft's own speed effects with the bearings frozen at their standstill
  stiffness under 900 N (the seed: "constant bearing stiffness at preload 900 N"):
  centrifugal only, gyroscopic only, both;
- Fig. 17: the shaft and the bearings' speed effects together (bearings updated per speed),
  and the bearings' alone.

Run ``python examples/spindle_speed.py`` to print the tables and write
``out/spindle_speed.png``. Results are module-level arrays, checked by tests/test_examples.py.
"""

import numpy as np

import spindle_dyn as sd

speeds = np.linspace(0.0, 15000.0, 7)                 # rpm
preloads = np.array([300.0, 900.0, 1500.0])           # N
N_MODES = 4                                           # lateral modes (branches) tracked

spindle = sd.examples.seed_spindle(tool=False)

# --- Fig. 15: front bearing #1 in the assembly
k_radial = {}        # case -> (n_preloads, n_speeds) N/m
k_axial = {}
alpha_inner = {}     # rad
alpha_outer = {}
for case, sp in (("full", spindle), ("no ball gyroscopic", spindle.with_switches(bearing_gyroscopic=False))):
    shape = (preloads.size, speeds.size)
    kr, ka, ai, ao = (np.zeros(shape) for _ in range(4))
    for i, p in enumerate(preloads):
        df = sp.stiffness_map(preload=[p], rpm=speeds, bearing="front-1")
        kr[i], ka[i] = df["k_radial"], df["k_axial"]
        ai[i], ao[i] = df["alpha_inner"], df["alpha_outer"]
    k_radial[case], k_axial[case], alpha_inner[case], alpha_outer[case] = kr, ka, ai, ao


# --- Figs. 16-17: lateral natural frequencies versus speed (Campbell, MAC-tracked branches)
def _branches(sp):
    c = sp.campbell(rpm=speeds, preload=900.0, n=2 * N_MODES, kind="lateral")
    return c.freq_hz                                  # (n_speeds, 2 N_MODES)


frozen = dict(bearing_speed=False)
frequencies = {
    "none": _branches(spindle.with_switches(gyroscopic=False, centrifugal=False, **frozen)),
    "shaft centrifugal": _branches(spindle.with_switches(gyroscopic=False, centrifugal=False,
                                                         shaft_centrifugal=True, **frozen)),
    "shaft gyroscopic": _branches(spindle.with_switches(gyroscopic=False, centrifugal=False,
                                                        shaft_gyroscopic=True, **frozen)),
    "shaft both": _branches(spindle.with_switches(shaft_gyroscopic=True, shaft_centrifugal=True,
                                                  **frozen)),
    "bearings only": _branches(spindle.with_switches(shaft_gyroscopic=False,
                                                     shaft_centrifugal=False)),
    "shaft and bearings": _branches(spindle),
}


def first_mode_drop(case: str) -> float:
    """Relative drop of the lowest natural frequency from 0 to 15,000 rpm."""
    f = frequencies[case]
    return float(1.0 - f[-1].min() / f[0].min())


def table():
    """Fig. 15 (front bearing) and Figs. 16-17 (first two branches) as DataFrames."""
    import pandas as pd

    rows = []
    for i, p in enumerate(preloads):
        for j, n in enumerate(speeds):
            rows.append(dict(preload=p, rpm=n, k_radial_N_per_um=k_radial["full"][i, j] / 1e6,
                             k_axial_N_per_um=k_axial["full"][i, j] / 1e6,
                             k_radial_no_gyro=k_radial["no ball gyroscopic"][i, j] / 1e6,
                             alpha_inner_deg=np.degrees(alpha_inner["full"][i, j]),
                             alpha_outer_deg=np.degrees(alpha_outer["full"][i, j])))
    fig15 = pd.DataFrame(rows)
    fig1617 = pd.DataFrame({"rpm": speeds})
    for case, f in frequencies.items():
        fig1617[f"{case}: f_low"] = f[:, :2].min(axis=1)
        fig1617[f"{case}: f3"] = f[:, 2]
    return fig15, fig1617


def plot(path=None):
    """Figs. 15-17 in one figure; returns the matplotlib Figure."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(2, 2, figsize=(11, 8))
    for i, p in enumerate(preloads):
        ax[0, 0].plot(speeds, k_radial["full"][i] / 1e6, "o-", color=f"C{i}", label=f"{p:g} N")
        ax[0, 0].plot(speeds, k_radial["no ball gyroscopic"][i] / 1e6, "x:", color=f"C{i}")
        ax[0, 1].plot(speeds, np.degrees(alpha_inner["full"][i]), "o-", color=f"C{i}",
                      label=f"inner {p:g} N")
        ax[0, 1].plot(speeds, np.degrees(alpha_outer["full"][i]), "s--", color=f"C{i}",
                      label=f"outer {p:g} N")
    ax[0, 0].set_ylabel("front bearing radial stiffness (N/um)\n(x: no ball gyroscopic moment)")
    ax[0, 0].legend()
    ax[0, 1].set_ylabel("contact angle (deg)")
    ax[0, 1].legend(fontsize="small")
    for k, case in enumerate(("none", "shaft centrifugal", "shaft gyroscopic", "shaft both")):
        ax[1, 0].plot(speeds, frequencies[case][:, :4], ["-", "--", ":", "-."][k], color=f"C{k}")
        ax[1, 0].plot([], [], ["-", "--", ":", "-."][k], color=f"C{k}", label=case)
    ax[1, 0].set_ylabel("natural frequency (Hz), bearings frozen")
    ax[1, 0].legend(fontsize="small")
    for k, case in enumerate(("none", "bearings only", "shaft and bearings")):
        ax[1, 1].plot(speeds, frequencies[case][:, :6], ["-", "--", ":"][k], color=f"C{k}")
        ax[1, 1].plot([], [], ["-", "--", ":"][k], color=f"C{k}", label=case)
    ax[1, 1].set_ylabel("natural frequency (Hz)")
    ax[1, 1].legend(fontsize="small")
    for a in ax.ravel():
        a.set_xlabel("speed (rpm)")
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=100)
    return fig


if __name__ == "__main__":
    import os

    import matplotlib

    matplotlib.use("Agg")
    f15, f1617 = table()
    print(f15.round(2).to_string(index=False))
    print(f1617.round(1).to_string(index=False))
    for case in ("shaft centrifugal", "shaft gyroscopic", "bearings only", "shaft and bearings"):
        print(f"first natural frequency drop at 15000 rpm, {case}: {100 * first_mode_drop(case):.2f} %")
    os.makedirs("out", exist_ok=True)
    plot("out/spindle_speed.png")
    print("wrote out/spindle_speed.png")
