"""One result style in spindle_dyn (issue 11): FRF-returning methods return FRF objects that
still act as the arrays they returned before, one Campbell result type, the speed-dependent
FRF's table and plot, frozen result dataclasses, and deprecated old names that warn and give
the same object.
"""

from __future__ import annotations

import dataclasses
import doctest
import pickle
import warnings

import numpy as np
import pandas as pd
import pytest

import spindle_dyn as sd
from spindle_dyn.frf import types as frf_types
from spindle_dyn.rotor import response
from spindle_dyn.rotor.campbell import CampbellResult, campbell as campbell_function

STEEL = sd.Material.from_moduli(E=211e9, G=81.2e9, rho=7810.0)


def _rotor(**kw):
    shaft = sd.Shaft(sections=[(1.5, 0.05, 0.0)], material=STEEL, max_element_length=0.25)
    disks = [sd.Disk(x=0.5, mass=32.58973, Id=0.178089, Ip=0.329564),
             sd.Disk(x=1.0, mass=51.52526, Id=0.423581, Ip=0.805082)]
    bearings = [sd.LinearBearing(x=0.0, kyy=1e6, kzz=1.3e6, cyy=80.0, czz=60.0),
                sd.LinearBearing(x=1.5, kyy=1e6, kzz=1e6, cyy=40.0, czz=40.0)]
    return sd.Rotor(shaft, disks=disks, bearings=bearings, modal_damping=0.02, **kw)


F = np.linspace(0.5, 120.0, 240)


# ---------------------------------------------------------------------------- Rotor.frf
@pytest.mark.parametrize("method", ["modal", "direct"])
def test_rotor_frf_is_the_old_array_bit_for_bit(method):
    rotor = _rotor()
    h = rotor.frf(3000.0, F, (1.5, "y"), (0.5, "z"), method=method)
    assert isinstance(h, sd.FRF) and h.form == "receptance"
    assert h.label == "(1.5, 'y') / (0.5, 'z') at 3000 rpm"
    # what Rotor.frf returned until 0.2: the rotor core's function on the same DOFs
    fn = response.frf_modal if method == "modal" else response.frf_direct
    old = fn(rotor.matrices(3000.0), F, rotor.dof(1.5, "y"), rotor.dof(0.5, "z"),
             modal_damping=rotor.modal_damping, n_basis=rotor.n_basis)
    assert old.dtype == h.values.dtype and np.array_equal(h.values, old)
    assert np.array_equal(h.freq_hz, F)


def test_rotor_frf_needs_increasing_frequencies():
    with pytest.raises(sd.InputError) as info:
        _rotor().frf(0.0, [10.0, 5.0], (1.5, "y"), (1.5, "y"))
    assert info.value.field == "freq_hz"


def test_operating_point_frf_is_the_old_array_bit_for_bit():
    op = sd.examples.seed_spindle(tool=False).operating_point(rpm=0.0, preload=900.0)
    f = np.linspace(100.0, 3000.0, 59)
    lin = op.linear()
    for direction, (ko, ki) in (("y", (1, 1)), ("yz", (1, 2)), (("theta_z", "y"), (4, 1))):
        h = op.frf(f, "nose", direction=direction)
        assert isinstance(h, sd.FRF) and h.form == "receptance"
        d = op.model.point_dofs("nose")
        old = lin.receptance(f, [int(d[ko])], [int(d[ki])])[:, 0, 0]     # the 0.2 result
        assert np.array_equal(h.values, old)
        assert np.array_equal(lin.frf(f, "nose", "nose", direction).values, old)
    assert op.frf(f, "nose", direction=("theta_z", "y")).label == "nose / nose theta_z/y at 0 rpm"
    with pytest.raises(dataclasses.FrozenInstanceError):
        op.rpm = 100.0


# ---------------------------------------------------------------------------- array protocol
@pytest.fixture(scope="module")
def pair():
    rotor = _rotor()
    return rotor.frf(1000.0, F, (1.5, "y"), (1.5, "y")), rotor.frf(1000.0, F, (0.5, "y"), (0.5, "y"))


def test_frf_acts_as_its_values_in_numpy(pair):
    h, g = pair
    v, w = h.values, g.values
    assert np.array_equal(np.abs(h), np.abs(v)) and type(np.abs(h)) is np.ndarray
    assert h[3] == v[3] and np.array_equal(h[2:9], v[2:9]) and np.array_equal(h[np.abs(v) > 1e-6],
                                                                               v[np.abs(v) > 1e-6])
    assert np.array_equal(h.real, v.real) and np.array_equal(h.imag, v.imag)
    for got, want in ((h - g, v - w), (g - h, w - v), (2.0 * h, 2.0 * v), (h * 2.0, v * 2.0),
                      (h / g, v / w), (-h, -v), (abs(h), np.abs(v)), (h ** 2, v ** 2), (2.0 ** h, 2.0 ** v),
                      (h ** g, v ** w), (h ** 0.5, v ** 0.5),
                      (h + w, v + w), (w + h, w + v)):
        assert type(got) is np.ndarray and np.array_equal(got, want)
    np.testing.assert_allclose(h, v, rtol=0, atol=0)
    np.testing.assert_allclose(v, h, rtol=0, atol=0)
    assert h == pytest.approx(v)
    assert len(h) == F.size and h.shape == (F.size,) and h.ndim == 1 and h.size == F.size
    assert h.dtype == np.complex128 and np.iscomplexobj(h)
    assert h.argmax() == v.argmax() and np.abs(h).argmax() == np.abs(v).argmax()
    assert np.argmax(np.abs(h)) == np.argmax(np.abs(v)) and np.max(h) == np.max(v)
    assert np.array_equal(h.conj(), v.conj()) and np.array_equal(np.angle(h), np.angle(v))
    assert list(h) == list(v) and h.tolist() == v.tolist()
    assert np.array_equal(np.stack([h, g]), np.stack([v, w]))
    assert np.array_equal(np.concatenate([h, g]), np.concatenate([v, w]))
    assert np.array_equal(h == g, v == w) and bool(np.all(h == h))
    assert np.all(np.isfinite(h))


def test_frf_array_conversion_copy_and_dtype(pair):
    h, _ = pair
    a = np.asarray(h)
    assert a is h.values and not a.flags.writeable          # no copy: the read-only values
    b = np.array(h)
    assert b is not h.values and b.flags.writeable and np.array_equal(b, h.values)
    c = h.__array__(copy=True)
    assert c is not h.values and c.flags.writeable
    assert np.asarray(h, dtype=np.complex64).dtype == np.complex64
    with pytest.raises(ValueError):
        h.__array__(np.complex64, copy=False)
    m = h.copy()
    m[0] = 0.0                                               # a copy is an ordinary array
    assert h.values[0] != 0.0 or m is not h.values


def test_frf_inplace_operators_rebind_to_an_ndarray(pair):
    h, _ = pair
    x = h
    x *= 2.0
    assert type(x) is np.ndarray and np.array_equal(x, 2.0 * h.values)
    y = h
    y -= h
    assert type(y) is np.ndarray and not np.any(y)
    assert isinstance(h, sd.FRF)                             # the FRF itself is unchanged
    with pytest.raises(TypeError):
        np.multiply(h.values, 2.0, out=h)                   # values are read-only


def test_frf_equality_hash_truth_and_pickling(pair):
    h, g = pair
    with pytest.raises(TypeError):
        hash(h)
    assert bool(h) and isinstance(h == g, np.ndarray)
    back = pickle.loads(pickle.dumps(h))
    assert isinstance(back, sd.FRF) and np.array_equal(back.values, h.values) and back.label == h.label
    with pytest.raises(AttributeError):
        h.no_such_attribute
    with pytest.raises(dataclasses.FrozenInstanceError):
        h.label = "x"


def test_frf_docstring_example_runs():
    finder = doctest.DocTestFinder()
    runner = doctest.DocTestRunner()
    for test in finder.find(frf_types.FRF, "FRF", globs={"FRF": sd.FRF}):
        runner.run(test)
    assert runner.failures == 0 and runner.tries > 0


# ---------------------------------------------------------------------------- Campbell
RPM = np.linspace(0.0, 6000.0, 4)


def test_campbell_methods_return_one_type_whose_frame_is_the_old_frame():
    rotor = _rotor()
    res = rotor.campbell(RPM, 4)
    assert isinstance(res, CampbellResult)
    # Rotor.campbell returned this DataFrame until 0.2
    old = campbell_function(rotor.matrices, RPM, 4, modal_damping=rotor.modal_damping,
                            n_basis=rotor.n_basis).to_frame()
    pd.testing.assert_frame_equal(res.to_frame(), old, check_exact=True)
    assert list(res.to_frame().columns) == ["rpm", "mode", "freq_hz", "whirl", "damping_ratio", "mac"]
    with pytest.warns(DeprecationWarning, match="campbell_diagram"):
        other = rotor.campbell_diagram(RPM, 4)
    assert isinstance(other, CampbellResult)
    pd.testing.assert_frame_equal(other.to_frame(), old, check_exact=True)


def test_campbell_result_keeps_deprecated_dataframe_access():
    res = _rotor().campbell(RPM, 4)
    df = res.to_frame()
    with pytest.warns(DeprecationWarning):
        col = res["freq_hz"]
    pd.testing.assert_series_equal(col, df["freq_hz"])
    with pytest.warns(DeprecationWarning):
        sel = res[df["mode"] == 1]
    pd.testing.assert_frame_equal(sel, df[df["mode"] == 1])
    with pytest.warns(DeprecationWarning):
        at = res.loc[df["rpm"] == 2000.0, "freq_hz"]
    pd.testing.assert_series_equal(at, df.loc[df["rpm"] == 2000.0, "freq_hz"])
    with pytest.warns(DeprecationWarning):
        assert list(res.columns) == list(df.columns)
    with pytest.warns(DeprecationWarning):
        assert len(res) == len(df) == RPM.size * 4
    with pytest.warns(DeprecationWarning):
        assert "whirl" in res
    with pytest.warns(DeprecationWarning):
        assert list(res) == list(df)
    with pytest.warns(DeprecationWarning):
        assert sorted(k for k, _ in res.groupby("mode")) == [1, 2, 3, 4]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert bool(res) and res.freq_hz.shape == (RPM.size, 4)   # the fields stay the fields
        with pytest.raises(AttributeError):
            res.no_such_attribute
        back = pickle.loads(pickle.dumps(res))
    assert np.array_equal(back.freq_hz, res.freq_hz)


# ---------------------------------------------------------------------------- SpeedDependentFRF
@pytest.fixture(scope="module")
def sfrf():
    slow = sd.ModalModel([900.0, 1000.0], [0.02, 0.03], [2e6, 3e6], [[1.0, 0.3], [0.2, 1.0]])
    fast = sd.ModalModel([850.0, 990.0], [0.025, 0.03], [1.8e6, 3e6], [[1.0, 0.3], [0.2, 1.0]])
    f = np.linspace(0.0, 2000.0, 81)
    return sd.SpeedDependentFRF([0.0, 10000.0], f, np.stack([slow.receptance(f), fast.receptance(f)]),
                                modal=(slow, fast), point="tool_tip")


def test_speed_dependent_frf_frame_round_trips(sfrf):
    df = sfrf.to_frame()
    assert list(df.columns) == ["rpm", "freq_hz", "xx_real", "xx_imag", "xy_real", "xy_imag",
                                "yx_real", "yx_imag", "yy_real", "yy_imag"]
    n_rpm, n_freq = sfrf.rpm.size, sfrf.freq_hz.size
    assert len(df) == n_rpm * n_freq
    assert np.array_equal(df["rpm"].to_numpy().reshape(n_rpm, n_freq)[:, 0], sfrf.rpm)
    assert np.array_equal(df["freq_hz"].to_numpy().reshape(n_rpm, n_freq)[0], sfrf.freq_hz)
    values = np.empty_like(sfrf.values)
    for c in ("xx", "xy", "yx", "yy"):
        a, b = "xy".index(c[0]), "xy".index(c[1])
        values[:, :, a, b] = (df[f"{c}_real"] + 1j * df[f"{c}_imag"]).to_numpy().reshape(n_rpm, n_freq)
    assert np.array_equal(values, sfrf.values)
    back = sd.SpeedDependentFRF(sfrf.rpm, sfrf.freq_hz, values)
    assert np.array_equal(back.frf("xy"), sfrf.frf("xy"))


def test_plots_return_artists_and_do_not_show(sfrf, monkeypatch):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    def no_show(*args, **kwargs):
        raise AssertionError("plot() must not call plt.show()")

    monkeypatch.setattr(plt, "show", no_show)
    lines = sfrf.plot()
    assert len(lines) == sfrf.rpm.size and all(isinstance(a, matplotlib.lines.Line2D) for a in lines)
    np.testing.assert_array_equal(lines[1].get_ydata(), np.abs(sfrf.frf("yy")[1]))
    _, ax = plt.subplots()
    mesh = sfrf.plot(ax=ax, component="xy", kind="map")
    assert len(mesh) == 1 and isinstance(mesh[0], matplotlib.collections.QuadMesh) and mesh[0].axes is ax
    assert len(sfrf.plot(component="xx", rpm=[9000.0])) == 1
    with pytest.raises(sd.InputError):
        sfrf.plot(kind="surface")
    with pytest.raises(sd.InputError):
        sfrf.plot(component="zz")
    assert len(sfrf.at(0.0).plot()) == 4                    # FRFMatrix: xx and yy, |H| and phase
    assert len(sfrf.modal[0].plot(components=("yy",))) == 2  # ModalModel
    h = _rotor().frf(0.0, F, (1.5, "y"), (1.5, "y"))
    assert len(h.plot()) == 2
    plt.close("all")


# ---------------------------------------------------------------------------- style sweep
@pytest.mark.parametrize("cls", [sd.FRF, sd.FRFMatrix, sd.SpeedDependentFRF, sd.ModalModel, CampbellResult,
                                 sd.BearingState, sd.SetSweep, sd.OperatingPoint, sd.TimeHistory,
                                 sd.FitResult], ids=lambda c: c.__name__)
def test_result_types_are_frozen_dataclasses_with_frame_and_plot(cls):
    assert dataclasses.is_dataclass(cls) and cls.__dataclass_params__.frozen
    assert callable(getattr(cls, "to_frame")) and callable(getattr(cls, "plot"))


def test_bearing_results_are_frozen():
    b = sd.bearing_catalog["XCS71914E"]
    st = b.state(displacement=(8e-6, 3e-6, 0, 2e-5, 0), rpm=15000.0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        st.rpm = 0.0
    sweep = sd.BearingSet(b, "DB", preload=214.0).sweep([0.0, 5000.0])
    with pytest.raises(dataclasses.FrozenInstanceError):
        sweep.rpm = np.zeros(2)


def test_deprecated_aliases_warn_and_give_the_same_object():
    rotor = _rotor()
    with pytest.warns(DeprecationWarning, match="Rotor.receptance"):
        alias = rotor.receptance
    assert alias == rotor.frf                                # the same bound method
    with pytest.warns(DeprecationWarning):
        h = rotor.receptance(1000.0, F, (1.5, "y"), (1.5, "y"))
    new = rotor.frf(1000.0, F, (1.5, "y"), (1.5, "y"))
    assert isinstance(h, sd.FRF) and np.array_equal(h.values, new.values) and h.label == new.label
    with pytest.warns(DeprecationWarning, match="Rotor.campbell_diagram"):
        assert rotor.campbell_diagram == rotor.campbell
    true = sd.ModalModel([500.0, 900.0], [0.02, 0.03], [2e6, 5e6])
    f = np.linspace(300.0, 1100.0, 400)
    fit = sd.fit_modal(sd.FRF(f, true.receptance(f)[:, 0, 0]), n_modes=2).fit
    with pytest.warns(DeprecationWarning, match="FitResult.damping_std"):
        old = fit.damping_std
    assert old is fit.damping_ratio_std
    with pytest.raises(AttributeError):
        fit.damping_std = old                                # read-only
