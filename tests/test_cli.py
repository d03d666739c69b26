"""The ``chatterkit`` command line and its TOML specification."""

import subprocess
import sys
import tomllib

import numpy as np
import pandas as pd
import pytest

from chatterkit import InputError
from chatterkit.app.cli import main
from chatterkit.app.spec import EXAMPLE_SPEC, SpecError, load_spec, parse_spec
from spec_helpers import edit_spec, modal_spec

# A small modal spec (the Insperger & Stepan 2004 benchmark mode in x and y) that runs in seconds.
MODAL_SPEC = modal_spec("benchmark mode, two widths",
                        operation={"radial_immersion": [0.05, 0.1], "feed_per_tooth": 1e-4},
                        limits={"power_w": 3000.0},
                        analysis={"n_rpm": 31, "n_best": 2, "revolutions": 20})


@pytest.fixture
def spec_file(tmp_path):
    p = tmp_path / "cut.toml"
    p.write_text(MODAL_SPEC)
    return p


_edit = edit_spec


def test_example_spec_is_valid_toml_and_accepted(capsys):
    assert main(["example-spec"]) == 0
    text = capsys.readouterr().out
    assert text == EXAMPLE_SPEC
    data = tomllib.loads(text)
    assert data["spindle"]["model"] == "example"
    spec = parse_spec(data, "example.toml", text)
    assert spec.limits().max_rpm == 15000.0 and len(spec.cuts()) == 2
    assert spec.coefficients().ktc == pytest.approx(767.01e6)    # tooling.material_library al7075-t6
    assert load_spec(None).values == spec.values


@pytest.mark.parametrize("section, key, value, pattern", [
    ("tool", "diameter", None, r"cut\.toml: \[tool\] diameter is missing"),
    ("tool", "flutes", '"four"', r"cut\.toml: \[tool\] flutes = 'four' is not valid; expected an integer"),
    ("tool", "flutes", "2.5", r"cut\.toml: \[tool\] flutes = 2\.5 .*integer"),
    ("limits", "power_w", "-5.0", r"cut\.toml: \[limits\] power_w = -5\.0 is not valid; must be > 0"),
    ("limits", "pwer_w", "5.0", r"cut\.toml: \[limits\] pwer_w = 5\.0 .*unknown key"),
    ("operation", "direction", '"sideways"', r"\[operation\] direction = 'sideways'.*'down', 'up'"),
    ("analysis", "rpm_min", "20000", r"\[analysis\] rpm_min = 20000\.0 .*< rpm_max"),
    ("spindle", "x", "[[922.0, 1.5, 1e6]]", r"\[spindle\] x\[0\]\[1\] = 1\.5 .*damping"),
    ("spindle", "x", "[[922.0, 0.01]]", r"\[spindle\] x\[0\] = \[922\.0, 0\.01\]"),
    ("operation", "radial_immersion", "[0.1, 1.5]", r"\[operation\] radial_immersion\[1\] = 1\.5 .*\(0, 1\]"),
    ("material", "ktc", "true", r"\[material\] ktc = True .*number"),
])
def test_spec_errors_name_file_key_and_value(spec_file, section, key, value, pattern, capsys):
    spec_file.write_text(_edit(MODAL_SPEC, section, key, value))
    with pytest.raises(SpecError, match=pattern) as e:
        load_spec(spec_file)
    assert isinstance(e.value, InputError) and str(spec_file) in str(e.value)
    # the command line prints the same single message and exits with status 2
    assert main(["lobes", str(spec_file), "-q"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("chatterkit: error: ") and str(spec_file) in err[0]


def test_spec_syntax_error_and_missing_file(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[tool\ndiameter = 0.02\n")
    with pytest.raises(SpecError, match=r"bad\.toml: \(syntax\).*line 1"):
        load_spec(bad)
    with pytest.raises(SpecError, match=r"nope\.toml: \(file\).*cannot be read"):
        load_spec(tmp_path / "nope.toml")
    unknown = tmp_path / "u.toml"
    unknown.write_text(MODAL_SPEC + "[spindel]\nmodel = 'x'\n")
    with pytest.raises(SpecError, match=r"\[spindel\].*unknown section"):
        load_spec(unknown)


def test_unknown_bearing_name(tmp_path):
    import spindle_dyn

    if getattr(spindle_dyn, "bearing_catalog", None) is None:
        pytest.skip("the bearing catalogue is not available")
    p = tmp_path / "b.toml"
    p.write_text(_edit(EXAMPLE_SPEC, "spindle", "front_bearing", '"XCS99999Z"'))
    with pytest.raises(SpecError, match=r"b\.toml: \[spindle\] front_bearing = 'XCS99999Z' .*unknown bearing"):
        load_spec(p)


def test_help_is_fast_and_imports_nothing_heavy():
    code = ("import sys\nfrom chatterkit.app.cli import main\n"
            "try:\n    main(['--help'])\nexcept SystemExit:\n    pass\n"
            "heavy = [m for m in ('numpy', 'scipy', 'matplotlib', 'numba', 'pandas', 'stability', 'spindle_dyn')"
            " if m in sys.modules]\nprint('HEAVY', heavy)\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert "report" in r.stdout and "example-spec" in r.stdout
    assert "HEAVY []" in r.stdout


def test_report_command_on_a_modal_spec(spec_file, tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["report", str(spec_file), "-o", str(out)]) == 0
    cap = capsys.readouterr()
    assert (out / "report.html").is_file()
    assert str(out / "report.html") in cap.out and "lobe pocket" in cap.out
    # the ranked table for people: whole rpm, depths in mm with two decimals, no exponents
    lines = cap.out.splitlines()
    head = next(i for i, l in enumerate(lines) if l.split()[:2] == ["rank", "rpm"])
    rows = [l.split() for l in lines[head + 1:] if l.strip()]
    assert rows and all(r[1].isdigit() for r in rows)
    assert all(len(r[2].split(".")[-1]) == 2 for r in rows)                # a_p_mm: 0.01 mm
    assert "e+0" not in "\n".join(lines[head:])
    # progress was visible on stderr for every stage
    for stage in ("lobes a_e=1 mm", "lobes a_e=2 mm", "sd check", "time-domain check", "report figures"):
        assert stage in cap.err
    html = (out / "report.html").read_text()
    assert "benchmark mode, two widths" in html and 'radial_immersion = [0.05, 0.1]' in html


def test_unwritable_output_fails_before_reading_the_spec(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    # the spec does not even exist: the output directory is checked first
    assert main(["report", str(tmp_path / "missing.toml"), "-o", str(blocker / "out"), "-q"]) == 2
    err = capsys.readouterr().err
    assert "output directory" in err and "missing.toml" not in err
    assert not (blocker.parent / "out").exists()


def test_lobes_csv_serial_equals_parallel(spec_file, tmp_path):
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    assert main(["lobes", str(spec_file), "-o", str(a), "-q"]) == 0
    assert main(["lobes", str(spec_file), "-o", str(b), "-q", "--jobs", "2"]) == 0
    da, db = pd.read_csv(a), pd.read_csv(b)
    assert list(da["radial_depth"].unique()) == pytest.approx([0.001, 0.002])
    assert len(da) == 2 * 31 and {"rpm", "depth_m", "chatter_freq_hz", "kind"} <= set(da.columns)
    pd.testing.assert_frame_equal(da, db)


def test_frf_csv_matches_the_modal_model(spec_file, tmp_path):
    import stability

    out = tmp_path / "frf.csv"
    assert main(["frf", str(spec_file), "-o", str(out), "-q"]) == 0
    df = pd.read_csv(out)
    m = stability.ModalModel.uncoupled(x=[(922.0, 0.011, 1.34005e6)], y=[(922.0, 0.011, 1.34005e6)])
    h = m.receptance(df["freq_hz"].to_numpy())
    np.testing.assert_allclose(df["xx_real"] + 1j * df["xx_imag"], h[:, 0, 0], rtol=1e-12, atol=1e-18)
    np.testing.assert_allclose(df["yy_real"] + 1j * df["yy_imag"], h[:, 1, 1], rtol=1e-12, atol=1e-18)
    assert np.all(df["xy_real"] == 0.0)


def test_campbell_needs_a_spindle_model(spec_file, capsys):
    assert main(["campbell", str(spec_file), "-q"]) == 2
    assert "[spindle] model" in capsys.readouterr().err


def test_report_on_a_reduced_example_spindle_spec(tmp_path, capsys):
    # the built-in spindle path (seed spindle, speed-dependent FRFs, Campbell, bearing stiffness,
    # schematic, static lobes) with coarse settings; the full example is timed in the notes
    text = EXAMPLE_SPEC
    for section, key, value in (("operation", "radial_depth", "0.005"), ("analysis", "n_rpm", "16"),
                                ("analysis", "rpm_min", "6000.0"), ("analysis", "n_spindle_speeds", "3"),
                                ("analysis", "n_freq", "600"), ("analysis", "n_best", "2"),
                                ("analysis", "revolutions", "15")):
        text = _edit(text, section, key, value)
    spec = tmp_path / "small.toml"
    spec.write_text(text)
    out = tmp_path / "out"
    assert main(["report", str(spec), "-o", str(out), "--pdf"]) == 0
    html = (out / "report.html").read_text()
    for title in ("Spindle", "Bearing stiffness against speed", "Campbell diagram", "Tool-tip FRFs",
                  "Stability lobes", "Recommended speeds", "Time-domain checks"):
        assert f". {title}</h2>" in html
    assert "XCS71914E" in html and "front-1" in html
    assert (out / "report.pdf").read_bytes()[:4] == b"%PDF"
    assert "Campbell, bearings" in capsys.readouterr().err


def test_measured_frf_spec(tmp_path):
    import spindle_dyn as sd
    from chatterkit.app.pipeline import run

    true = sd.ModalModel.uncoupled(x=[(900.0, 0.02, 2e7)], y=[(950.0, 0.02, 2.2e7)])
    f = np.arange(50.0, 2500.0, 2.0)
    h = true.receptance(f)
    sd.write_frf(sd.FRF(f, h[:, 0, 0]), tmp_path / "xx.csv")
    sd.write_frf(sd.FRF(f, h[:, 1, 1]), tmp_path / "yy.csv")
    text = _edit(_edit(_edit(MODAL_SPEC, "spindle", "model", '"frf"'), "spindle", "x", None), "spindle", "y", None)
    # n_modes counts the modes of the tool point (joint fit of xx and yy, shared poles)
    text = _edit(_edit(_edit(text, "spindle", "frf_x", '"xx.csv"'), "spindle", "frf_y", '"yy.csv"'),
                 "spindle", "n_modes", "2")
    (tmp_path / "m.toml").write_text(text)
    res = run(load_spec(tmp_path / "m.toml"))
    np.testing.assert_allclose(np.sort(res.dynamics.freq_hz), [900.0, 950.0], rtol=1e-4)
    assert isinstance(res.dynamics, sd.ComplexModalModel)
    # too few modes: refused, naming the key
    (tmp_path / "few.toml").write_text(_edit(text, "spindle", "n_modes", "1"))
    with pytest.raises(SpecError, match=r"\[spindle\] n_modes = 1.*refused"):
        run(load_spec(tmp_path / "few.toml"))
    assert res.measured is not None and len(res.recommendation) >= 1
    # a missing file is named in the message
    (tmp_path / "bad.toml").write_text(_edit(text, "spindle", "frf_y", '"nope.csv"'))
    with pytest.raises(SpecError, match=r"\[spindle\] frf_y = 'nope.csv'.*file not found"):
        load_spec(tmp_path / "bad.toml")


def test_measured_frf_spec_with_cross_term_and_automatic_count(tmp_path):
    # a coupled tool point (modes with shapes in x and y) measured in xx, yy and xy;
    # n_modes = "auto" (and 0) count the modes from the stabilization diagram
    import spindle_dyn as sd
    from chatterkit.app.pipeline import run

    true = sd.ModalModel([900.0, 1400.0], [0.02, 0.03], [2e7, 3e7], [[1.0, 0.4], [0.5, 1.0]])
    f = np.arange(50.0, 2500.0, 2.0)
    h = true.receptance(f)
    for name, (a, b) in (("xx", (0, 0)), ("yy", (1, 1)), ("xy", (0, 1))):
        sd.write_frf(sd.FRF(f, h[:, a, b]), tmp_path / f"{name}.csv")
    text = _edit(_edit(_edit(MODAL_SPEC, "spindle", "model", '"frf"'), "spindle", "x", None), "spindle", "y", None)
    text = _edit(_edit(text, "spindle", "frf_x", '"xx.csv"'), "spindle", "frf_y", '"yy.csv"')
    text = _edit(_edit(text, "spindle", "frf_xy", '"xy.csv"'), "spindle", "n_modes", '"auto"')
    (tmp_path / "m.toml").write_text(text)
    spec = load_spec(tmp_path / "m.toml")
    assert spec["spindle"]["n_modes"] is None
    res = run(spec)
    np.testing.assert_allclose(res.dynamics.freq_hz, [900.0, 1400.0], rtol=1e-5)
    hf = res.dynamics.receptance(f)
    assert np.abs(hf - h).max() < 1e-5 * np.abs(h).max()          # cross terms included
    assert np.any(res.measured.xy != 0) and np.array_equal(res.measured.xy, res.measured.yx)
    (tmp_path / "z.toml").write_text(_edit(text, "spindle", "n_modes", "0"))
    assert load_spec(tmp_path / "z.toml")["spindle"]["n_modes"] is None
    (tmp_path / "bad.toml").write_text(_edit(text, "spindle", "n_modes", '"many"'))
    with pytest.raises(SpecError, match=r"n_modes.*auto"):
        load_spec(tmp_path / "bad.toml")


def test_campbell_and_frf_csv_of_the_example_spindle(tmp_path):
    camp, frf = tmp_path / "c.csv", tmp_path / "f.csv"
    assert main(["campbell", "-o", str(camp), "--n-speeds", "3", "--modes", "4", "-q"]) == 0
    df = pd.read_csv(camp)
    assert {"rpm", "mode", "freq_hz", "whirl"} <= set(df.columns)
    assert sorted(df["rpm"].unique()) == pytest.approx([0.0, 7500.0, 15000.0]) and df["freq_hz"].min() > 0
    assert main(["frf", "-o", str(frf), "--rpm", "0", "12000", "-q"]) == 0
    d = pd.read_csv(frf)
    assert sorted(d["rpm"].unique()) == [0.0, 12000.0]
    h0 = d[d["rpm"] == 0.0]
    # receptance at the lowest frequency: the static compliance of the tool tip, positive real
    assert h0["yy_real"].iloc[1] > 0 and np.all(np.isfinite(d.filter(like="_imag").to_numpy()))


def _blas_env_after_cli(extra_env):
    """OPENBLAS/OMP/MKL thread variables seen by numpy after ``chatterkit example-spec`` style
    startup, in a clean subprocess (the CLI sets them before the first numpy import)."""
    import os

    env = {k: v for k, v in os.environ.items()
           if k not in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")}
    env.update(extra_env)
    code = ("import os, sys\nfrom chatterkit.app import cli\n"
            "changed = cli._single_thread_blas()\nimport numpy\n"
            "print('BLAS', changed, [os.environ.get(v) for v in cli._BLAS_THREAD_VARS])\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60,
                       env=env)
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_cli_limits_blas_threads_unless_the_user_chose():
    # one BLAS thread per process by default (small dense eigenproblems: threads only spin)
    assert "BLAS True ['1', '1', '1']" in _blas_env_after_cli({})
    # a user's own setting wins and nothing else is touched
    assert "BLAS False ['2', None, None]" in _blas_env_after_cli({"OPENBLAS_NUM_THREADS": "2"})
