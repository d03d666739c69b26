"""examples/timedomain_vs_lobes.py (issue 6) runs and its time-domain map agrees with the sd lobes
of the Insperger & Stepan (2004) 1-DOF benchmark."""

import importlib.util
import pathlib

import pytest

EXAMPLE = pathlib.Path(__file__).resolve().parents[1] / "examples" / "timedomain_vs_lobes.py"


@pytest.fixture(scope="module")
def example():
    spec = importlib.util.spec_from_file_location("timedomain_vs_lobes", EXAMPLE)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_time_domain_map_agrees_with_sd_lobes(example):
    # issue 6: >= 98 % of the points more than 10 % from the sd boundary agree
    assert example.points_compared > 250
    assert example.agreement >= 0.98
    assert example.grid.chatter.shape == (21, 20)


def test_stable_and_chattering_cuts(example):
    s, c = example.stable_cut, example.chatter_cut
    assert not s.chatter and c.chatter
    # 15000 rpm lies on a flip lobe: chatter at odd multiples of half the tooth frequency
    f_tooth = 15000.0 / 60 * 2
    assert (c.chatter_freq_hz / f_tooth) % 1.0 == pytest.approx(0.5, abs=0.01)
    # down milling, 1-DOF in x: the wall (generated at phi = pi) moves with y only, which is 0
    assert abs(s.surface_location_error) < 1e-12


def test_figure_is_written_atomically(example, tmp_path):
    import matplotlib.pyplot as plt

    path = tmp_path / "timedomain.png"
    fig = example.figure(str(path))
    assert path.stat().st_size > 10000 and not (tmp_path / "timedomain.png.tmp.png").exists()
    plt.close(fig)
