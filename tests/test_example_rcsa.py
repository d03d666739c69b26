"""examples/tool_tip_rcsa.py runs and gives consistent results."""

import runpy
from pathlib import Path

import numpy as np


def test_tool_tip_rcsa_example():
    ns = runpy.run_path(str(Path(__file__).resolve().parents[1] / "examples" / "tool_tip_rcsa.py"))
    dom = ns["dominant_hz"]
    so = ns["STICK_OUTS"]
    # longer stick-out: lower dominant tool mode, larger peak compliance
    assert dom[so[0]] > dom[so[1]] > dom[so[2]]
    peaks = [np.abs(ns["tip_frfs"][s].values).max() for s in so]
    assert peaks[0] < peaks[1] < peaks[2]
    # the CSV round trip is exact and the fitted model finds the dominant mode
    assert np.array_equal(ns["measured"].values, ns["tip_frfs"][0.060].values)
    model = ns["model"]
    assert np.min(np.abs(model.freq_hz - dom[0.060])) / dom[0.060] < 0.01
    assert model.fit.relative_error < 0.1
    # over speed: at standstill the two-plane coupling (spinning-beam model at 0 rpm) gives the
    # one-plane FRF in both directions; at 12,000 rpm the tool mode is lower and it still drops
    # with the stick-out
    f = ns["SPEED_FREQ_HZ"]
    for s in so:
        sdf = ns["speed_frfs"][s]
        assert sdf.values.shape == (2, f.size, 2, 2) and sdf.rpm.tolist() == [0.0, 12000.0]
        for a in (0, 1):
            assert np.allclose(sdf.values[0, :, a, a], ns["tip_frfs"][s].values[::4], rtol=1e-6, atol=0)
    fast = [f[np.argmax(np.abs(ns["speed_frfs"][s].values[1, :, 0, 0]))] for s in so]
    assert fast[0] > fast[1] > fast[2]
    assert all(fast[i] < dom[s] for i, s in enumerate(so))
