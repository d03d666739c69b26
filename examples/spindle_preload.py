"""Preload studies of the seed-like spindle (after Cao & Altintas 2004, Figs. 9, 10 and 14).

The spindle (``spindle_dyn.spindle.examples.seed_spindle(tool=False)``: the bare spindle the seed tested)
is preloaded hydraulically from 0 to 1500 N on top of the 300 N initial preload the seed
estimated for its spindle ("the initial preload is predicted as 300 N"), at standstill:

- Fig. 9: axial displacement of the spindle nose relative to the housing (measured from the
  state with the initial preload only) and the axial stiffness of the front and rear bearings;
- Fig. 10: contact angles and ball loads of the front and rear bearings (all balls equal under
  a pure preload);
- Fig. 14: the natural frequencies of the free-free spindle (soft supports as in the seed's
  tap test).

Run ``python examples/spindle_preload.py`` to print the table and write
``out/spindle_preload.png``. The results are module-level arrays, checked by
tests/test_examples.py.
"""

import numpy as np

import spindle_dyn as sd

#: the seed's estimated initial preload (N)
INITIAL_PRELOAD = 300.0
hydraulic = np.array([0.0, 150.0, 300.0, 600.0, 900.0, 1200.0, 1500.0])    # N
preload = INITIAL_PRELOAD + hydraulic

spindle = sd.examples.seed_spindle(tool=False)
nose_axial = np.empty(preload.size)          # m, nose relative to the housing
k_axial_front = np.empty(preload.size)       # N/m, bearing front-1
k_axial_rear = np.empty(preload.size)        # N/m, bearing rear-1
k_radial_front = np.empty(preload.size)      # N/m
alpha_front = np.empty(preload.size)         # rad (inner = outer at standstill)
alpha_rear = np.empty(preload.size)
ball_load_front = np.empty(preload.size)     # N
ball_load_rear = np.empty(preload.size)
natural_frequencies = np.empty((preload.size, 4))   # Hz, lateral modes 1-4 (pairs count once)

for i, p in enumerate(preload):
    op = spindle.operating_point(rpm=0.0, preload=float(p))
    b = op.bearings.set_index("bearing")
    nose_axial[i] = op.nose_axial_displacement
    k_axial_front[i] = b.loc["front-1", "k_axial"]
    k_axial_rear[i] = b.loc["rear-1", "k_axial"]
    k_radial_front[i] = b.loc["front-1", "k_radial"]
    alpha_front[i] = b.loc["front-1", "alpha_inner"]
    alpha_rear[i] = b.loc["rear-1", "alpha_inner"]
    ball_load_front[i] = b.loc["front-1", "max_ball_load"]
    ball_load_rear[i] = b.loc["rear-1", "max_ball_load"]
    f = op.modes(n=8, kind="lateral").freq_hz
    natural_frequencies[i] = f[::2][:4]

#: nose displacement relative to the initial-preload state (what the seed's Fig. 9 plots)
nose_axial_change = nose_axial - nose_axial[0]


def table():
    """Results as a pandas DataFrame, one row per preload."""
    import pandas as pd

    df = pd.DataFrame({"hydraulic_N": hydraulic, "preload_N": preload,
                       "nose_axial_um": 1e6 * nose_axial_change,
                       "k_axial_front_N_per_um": k_axial_front / 1e6,
                       "k_axial_rear_N_per_um": k_axial_rear / 1e6,
                       "alpha_front_deg": np.degrees(alpha_front),
                       "alpha_rear_deg": np.degrees(alpha_rear),
                       "ball_load_front_N": ball_load_front, "ball_load_rear_N": ball_load_rear})
    for k in range(4):
        df[f"f{k + 1}_Hz"] = natural_frequencies[:, k]
    return df


def plot(path=None):
    """The three figures in one (Figs. 9, 10, 14 of the seed); returns the matplotlib Figure."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(2, 2, figsize=(10, 7))
    ax[0, 0].plot(hydraulic, 1e6 * nose_axial_change, "o-")
    ax[0, 0].set_ylabel("nose axial displacement (um)")
    ax[0, 1].plot(hydraulic, k_axial_front / 1e6, "o-", label="front (XCS71914E)")
    ax[0, 1].plot(hydraulic, k_axial_rear / 1e6, "s-", label="rear (XCS71911E)")
    ax[0, 1].set_ylabel("bearing axial stiffness (N/um)")
    ax[0, 1].legend()
    ax[1, 0].plot(hydraulic, np.degrees(alpha_front), "o-", label="front angle")
    ax[1, 0].plot(hydraulic, np.degrees(alpha_rear), "s-", label="rear angle")
    ax[1, 0].set_ylabel("contact angle (deg)")
    a2 = ax[1, 0].twinx()
    a2.plot(hydraulic, ball_load_front, "o--", color="C2", label="front ball load")
    a2.plot(hydraulic, ball_load_rear, "s--", color="C3", label="rear ball load")
    a2.set_ylabel("ball load (N)")
    ax[1, 0].legend(loc="upper left")
    for k in range(4):
        ax[1, 1].plot(hydraulic, natural_frequencies[:, k], "o-", label=f"mode {k + 1}")
    ax[1, 1].set_ylabel("natural frequency (Hz)")
    ax[1, 1].legend()
    for a in ax.ravel():
        a.set_xlabel("hydraulic preload (N) (+ 300 N initial)")
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=100)
    return fig


if __name__ == "__main__":
    import os

    import matplotlib

    matplotlib.use("Agg")
    print(table().round(3).to_string(index=False))
    os.makedirs("out", exist_ok=True)
    plot("out/spindle_preload.png")
    print("wrote out/spindle_preload.png")
