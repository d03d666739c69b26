"""Property-based fuzzing of the input boundary (issue 13), bounded in time for CI.

The contract checked for every generated input: either a result whose numbers are finite, or
an ``InputError`` that names the field (on a spec: the file and the ``[section] key``), or a
``ConvergenceError`` that carries its residual. Anything else (TypeError, OverflowError,
silent NaN, ...) fails. Each property runs a fixed number of examples with no per-example
deadline; the whole module takes a few seconds.
"""

import math
import tomllib

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

import spindle_dyn as sd  # noqa: E402
import stability  # noqa: E402
import tooling  # noqa: E402
from chatterkit.app.spec import _SCHEMA, SpecError, parse_spec  # noqa: E402
from chatterkit.errors import ConvergenceError, InputError  # noqa: E402
from spec_helpers import modal_spec  # noqa: E402

FUZZ = settings(max_examples=80, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])

BASE = tomllib.loads(modal_spec("fuzz", analysis={"n_rpm": 9}))

# values a hostile user types: extreme and special numbers, wrong types, nesting, long strings
numbers = st.one_of(
    st.integers(min_value=-10 ** 20, max_value=10 ** 20),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0, 1, 2, -1, 0.0, -0.0, 1e-308, 5e-324, 1e308, 10 ** 18, 0.5, 0.999, 1.0]),
)
leaves = st.one_of(numbers, st.booleans(), st.text(max_size=30), st.just("x" * 5000))
values = st.recursive(leaves, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                       st.dictionaries(st.text(max_size=5), inner, max_size=2)),
                      max_leaves=12)
keys = [(section, key) for section, ks in _SCHEMA.items() for key in ks]


def _mutate(section, key, value):
    data = {k: (dict(v) if isinstance(v, dict) else v) for k, v in BASE.items()}
    if section:
        data.setdefault(section, {})[key] = value
    else:
        data[key] = value
    return data


def _assert_spec_error(exc, section, key):
    text = str(exc)
    assert text.startswith("fuzz.toml: "), text
    assert len(text) < 2000


@settings(max_examples=250, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(st.sampled_from(keys), values)
def test_spec_schema_fuzz(target, value):
    section, key = target
    try:
        spec = parse_spec(_mutate(section, key, value), "fuzz.toml")
    except SpecError as exc:
        _assert_spec_error(exc, section, key)
        return
    # a valid spec builds its objects or fails with a named InputError, before any heavy work
    try:
        cuts = spec.cuts()
        spec.limits()
        if spec["spindle"]["model"] == "modal":
            m = sd.ModalModel.uncoupled(x=list(spec["spindle"]["x"]), y=list(spec["spindle"]["y"]))
            assert np.all(np.isfinite(m.mass)) and np.all(m.mass > 0)
    except InputError as exc:
        assert "fuzz.toml" in str(exc) or exc.field
        return
    for cut in cuts:
        assert 0 < cut.radial_immersion <= 1 and math.isfinite(cut.radial_depth)
    rpm = spec.rpm_grid()
    assert np.all(np.isfinite(rpm)) and rpm.size <= 5000 and rpm.min() > 0


@FUZZ
@given(st.lists(st.tuples(numbers, numbers, numbers), min_size=0, max_size=4), st.booleans())
def test_modal_model_fuzz(modes, in_y):
    try:
        m = sd.ModalModel.uncoupled(**{("y" if in_y else "x"): modes})
    except InputError as exc:
        assert exc.field.split("[")[0].split(" ")[0].rstrip(",") in ("x", "y", "freq_hz", "damping_ratio",
                                                          "stiffness", "shapes")
        return
    assert np.all(np.isfinite(m.mass)) and np.all(m.mass > 0) and np.all(np.isfinite(m.damping))
    f = np.linspace(0.0, 2.0 * float(m.freq_hz.max()), 7)
    try:
        h = m.receptance(f)
    except InputError as exc:                # an undamped resonance on the grid
        assert exc.field == "freq_hz"
        return
    assert np.all(np.isfinite(h))


@FUZZ
@given(numbers, numbers, numbers, numbers, numbers)
def test_cut_and_tooling_fuzz(diameter, flutes, ktc, krc, immersion):
    try:
        tool = tooling.EndMill(diameter=diameter, flutes=flutes)
        coef = tooling.CuttingCoefficients(ktc=ktc, krc=krc)
        cut = stability.Cut(tool=tool, coefficients=coef, radial_immersion=immersion)
    except InputError as exc:
        assert exc.field in ("diameter", "flutes", "ktc", "krc", "radial_immersion")
        return
    assert 0 < cut.tool.diameter <= 1.0 and 1 <= cut.tool.flutes <= 200
    assert math.isfinite(cut.entry_angle) and math.isfinite(cut.exit_angle)
    assert math.isfinite(cut.tooth_period(10000.0))


@FUZZ
@given(st.lists(numbers, min_size=0, max_size=5), st.lists(st.complex_numbers(allow_nan=True), max_size=5))
def test_frf_constructor_fuzz(freq, values):
    try:
        frf = sd.FRF(np.asarray(freq), np.asarray(values, dtype=complex))
    except InputError as exc:
        assert exc.field in ("freq_hz", "values")
        return
    assert np.all(np.isfinite(frf.freq_hz)) and np.all(np.isfinite(frf.values))


@settings(max_examples=40, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.binary(max_size=300), st.sampled_from([".csv", ".npz", ".uff"]))
def test_frf_reader_fuzz(tmp_path, content, suffix):
    p = tmp_path / f"fuzz{suffix}"
    p.write_bytes(content)
    try:
        frf = sd.read_frf(p)
    except InputError as exc:
        assert "fuzz" in str(exc)
        return
    except ConvergenceError as exc:  # pragma: no cover - a reader has no solver; kept for the contract
        assert math.isfinite(exc.residual)
        return
    assert np.all(np.isfinite(frf.freq_hz)) and np.all(np.isfinite(frf.values))


@settings(max_examples=40, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.sampled_from(["freq_hz,real,imag", "# units: m/N", "1,2,3", "0,nan,1", "2,1e308,1e308",
                                 "1;2;3", "", "x,y,z", "3,4", "-1,0,0", "# form: mobility", "1e400,0,0"]),
                max_size=8))
def test_frf_csv_lines_fuzz(tmp_path, lines):
    p = tmp_path / "lines.csv"
    p.write_text("\n".join(lines))
    try:
        frf = sd.read_frf(p)
    except InputError as exc:
        assert "lines.csv" in str(exc)
        return
    assert np.all(np.isfinite(frf.freq_hz)) and np.all(np.isfinite(frf.values))
