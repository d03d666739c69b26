"""Campbell diagram: mode tracking by shape correlation, engine-order crossings, plotting."""

from concurrent.futures import ThreadPoolExecutor

import matplotlib
import numpy as np
import pytest

import spindle_dyn as sd
from chatterkit.errors import InputError

from test_rotor_modes import friswell_rotor

matplotlib.use("Agg")
STEEL = sd.Material(E=211e9, nu=0.3, rho=7810.0)


def overhung_rotor():
    """Overhung thin disk: its forward conical branch rises through the next modes."""
    shaft = sd.Shaft([(0.6, 0.04, 0.0)], STEEL, max_element_length=0.05)
    disk = sd.Disk.from_geometry(x=0.6, d_out=0.3, d_in=0.04, thickness=0.02, material=STEEL)
    return sd.Rotor(shaft, disks=[disk], bearings=[sd.LinearBearing(x=0.0, kyy=1e8, kzz=1e8, kxx=1e8),
                                                   sd.LinearBearing(x=0.4, kyy=1e8, kzz=1e8)])


def test_tracking_follows_shapes_through_crossings():
    rotor = overhung_rotor()
    res = rotor.campbell(np.linspace(0.0, 30000.0, 31), 6, kind="lateral")
    f = res.freq_hz
    # branch 4 (forward conical) rises from ~402 Hz through branches 5 and 6 (~543 Hz)
    assert f[0, 3] < f[0, 4] and f[-1, 3] > f[-1, 5]
    assert np.all(np.diff(f[:, 3]) > 0)                  # continuous, not re-sorted
    assert np.all(res.whirl[1:, 3] == "forward")
    assert np.all(res.whirl[1:, 0] == "backward") and np.all(res.whirl[1:, 1] == "forward")
    assert np.all(res.whirl[0] == "planar")
    assert res.mac[1:, 3].min() > 0.8
    # each speed's branch frequencies are exactly modes computed there (same set)
    m = rotor.modes(rpm=30000.0, n=8, kind="lateral")
    for k in range(6):
        assert np.min(np.abs(m.freq_hz - f[-1, k])) < 1e-6 * f[-1, k]


def test_dataframe_contract_and_executor():
    rotor = friswell_rotor()
    rpm = np.linspace(0.0, 8000.0, 9)
    df = rotor.campbell(rpm=rpm, n=6).to_frame()
    assert list(df.columns[:5]) == ["rpm", "mode", "freq_hz", "whirl", "damping_ratio"]
    assert len(df) == 9 * 6 and set(df["mode"]) == set(range(1, 7))
    at4000 = df[df.rpm == 4000.0].sort_values("freq_hz")
    assert (2 * np.pi * at4000.freq_hz.values) == pytest.approx([85.39, 87.80, 251.78, 294.71, 600.18, 827.08], rel=5e-4)
    with ThreadPoolExecutor(2) as ex:
        par = rotor.campbell(rpm=rpm, n=6, executor=ex).to_frame()
    assert np.allclose(par.freq_hz.values, df.freq_hz.values, rtol=1e-12)
    # at standstill the degenerate pairs are numbered by their order at the next speed
    assert list(df[df.rpm == 1000.0].whirl) == ["backward", "forward"] * 3


def test_critical_speeds_interpolated_and_refined():
    rotor = friswell_rotor()
    grid = np.linspace(0.0, 12000.0, 13)
    res = rotor.campbell(grid, 6)
    coarse = res.critical_speeds(order=1.0, whirl="forward")
    fine = rotor.critical_speeds(grid, n=6, whirl="forward")
    assert len(coarse) == len(fine) >= 2
    assert np.allclose(coarse.rpm, fine.rpm, rtol=2e-3)
    # refined: the branch frequency at that speed equals the engine order exactly
    for _, row in fine.iterrows():
        m = rotor.modes(row.rpm, 6)
        assert np.min(np.abs(m.freq_hz - row.rpm / 60)) < 1e-6 * row.freq_hz
    # twice the engine order crosses earlier
    two = res.critical_speeds(order=2.0, whirl="forward")
    assert two.rpm.iloc[0] < coarse.rpm.iloc[0]
    with pytest.raises(InputError):
        res.critical_speeds(order=0.0)


def test_plots_return_artists():
    import matplotlib.pyplot as plt

    rotor = friswell_rotor(modal_damping=0.02)
    res = rotor.campbell(np.linspace(0, 6000, 4), 4)
    assert len(res.plot()) >= 5
    m = rotor.modes(3000.0, 4)
    assert len(m.plot()) == 4
    x, v = m.shape(0, dof="y")
    assert x[0] == 0.0 and x[-1] == pytest.approx(1.5) and np.max(np.abs(v)) == pytest.approx(1.0, rel=0.05)
    u = rotor.unbalance_response([1000.0, 2000.0], [(0.5, 1e-4, 0.0)], out=[0.5])
    assert len(u.plot()) == 1
    assert len(rotor.frf(1000.0, np.linspace(1, 50, 20), (1.5, "y"), (1.5, "y")).plot()) == 2
    plt.close("all")
