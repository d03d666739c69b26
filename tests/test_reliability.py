"""Reliability (issue 13): one regression test per class of failure found by the hostile-user
campaign. Bad input gets an ``InputError`` naming the field (on the command line: exit 2 and a
message naming the spec file and key, no traceback), results are finite or say why, and a
write never destroys a file that is not a regular file.

The numbers here are limits of the project (bounds stated in the messages), not physics; the
physics of the models is checked in the other test modules.
"""

import errno
import os
import signal
import stat
import subprocess
import sys
import time
import warnings

import numpy as np
import pandas as pd
import pytest

import spindle_dyn as sd
import stability
import tooling
from chatterkit import fileio
from chatterkit.app import cli, pipeline
from chatterkit.app.cli import main
from chatterkit.app.spec import EXAMPLE_SPEC, SpecError, load_spec
from chatterkit.errors import ChatterkitWarning, ConvergenceError, InputError, short_repr
from spec_helpers import edit_spec, modal_spec

# the Insperger & Stepan (2004) benchmark mode (922 Hz, zeta 0.011, k = 1.34005e6 N/m) in x and y
SPEC = modal_spec("reliability", analysis={"n_rpm": 9, "method": "zoa", "simulate": False})


edit = edit_spec


def run_cli(argv, capsys):
    rc = main(argv)
    cap = capsys.readouterr()
    assert "Traceback" not in cap.err
    return rc, cap


def _modes(n):
    return "[" + ",".join(["[922.0, 0.011, 1.34e6]"] * n) + "]"


# ------------------------------------------------------------------ specs: bad values, exit 2
BAD_SPECS = [
    # (id, section, key, value, the key named in the message)
    ("inf-positive", "tool", "diameter", "inf", "[tool] diameter"),
    ("diameter-absurd", "tool", "diameter", "1e308", "[tool] diameter"),
    ("flutes-huge", "tool", "flutes", str(10 ** 18), "[tool] flutes"),
    ("n_rpm-huge", "analysis", "n_rpm", str(10 ** 18), "[analysis] n_rpm"),
    ("revolutions-huge", "analysis", "revolutions", str(10 ** 12), "[analysis] revolutions"),
    ("depth_max-inf", "analysis", "depth_max", "inf", "[analysis] depth_max"),
    ("depth_max-1e18", "analysis", "depth_max", "1e18", "[analysis] depth_max"),
    ("rpm_min-tiny", "analysis", "rpm_min", "1e-308", "[analysis] rpm_min"),
    ("freq_max-low", "analysis", "freq_max_hz", "10", "[analysis] freq_max_hz"),
    ("zero-damping", "spindle", "x", "[[922.0, 0.0, 1.34e6]]", "[spindle] x[0][1]"),
    ("stiffness-1e308", "spindle", "x", "[[922.0, 0.01, 1e308]]", "[spindle] x[0][2]"),
    ("stiffness-1e-300", "spindle", "x", "[[922.0, 0.01, 1e-300]]", "[spindle] x[0][2]"),
    ("mode-50kHz", "spindle", "x", "[[5e5, 0.01, 1e7]]", "[spindle] x[0][0]"),
    ("modes-100", "spindle", "x", _modes(100), "[spindle] x"),
    ("ktc-1e308", "material", "ktc", "1e308", "[material] ktc"),
    ("radial-1000", "operation", "radial_immersion", "[" + ",".join(["0.1"] * 1000) + "]",
     "[operation] radial_immersion"),
    ("title-100kB", "", "title", '"' + "x" * 100_000 + '"', "title"),
]


@pytest.mark.parametrize("case", BAD_SPECS, ids=[c[0] for c in BAD_SPECS])
def test_bad_spec_values_exit_2_naming_file_and_key(case, tmp_path, capsys):
    _, section, key, value, named = case
    if section:
        text = edit(SPEC, section, key, value)
    else:
        text = SPEC.replace('title = "reliability"', f"title = {value}")
    p = tmp_path / f"bad-{case[0]}.toml"
    p.write_text(text)
    t0 = time.perf_counter()
    rc, cap = run_cli(["lobes", str(p), "-o", str(tmp_path / "out.csv"), "-q"], capsys)
    assert rc == 2
    assert time.perf_counter() - t0 < 30.0
    assert p.name in cap.err and named in cap.err
    assert len(cap.err) < 1000                       # a 100 kB value is not echoed
    assert not (tmp_path / "out.csv").exists()


def test_missing_model_with_modes_does_not_run_the_example(tmp_path, capsys):
    p = tmp_path / "nomodel.toml"
    p.write_text(edit(SPEC, "spindle", "model", None))
    rc, cap = run_cli(["lobes", str(p), "-q"], capsys)
    assert rc == 2 and "nomodel.toml" in cap.err and "[spindle] model" in cap.err


def test_example_spindle_speed_bound(tmp_path, capsys):
    # the built-in spindle failed late (negative damping ratio) at 60,000 rpm
    p = tmp_path / "fast.toml"
    p.write_text(edit(EXAMPLE_SPEC, "analysis", "rpm_max", "60000.0"))
    rc, cap = run_cli(["lobes", str(p), "-q"], capsys)
    assert rc == 2 and "fast.toml" in cap.err and "[analysis] rpm_max" in cap.err


def test_toml_recursion_syntax_and_encoding(tmp_path, capsys):
    deep = tmp_path / "deep.toml"
    deep.write_text("title = " + "[" * 5000 + "]" * 5000 + "\n" + SPEC.split("\n", 1)[1])
    syntax = tmp_path / "syntax.toml"
    syntax.write_text(SPEC.replace("flutes = 2", "flutes = = 2 # SECRET-CONTENT"))
    latin = tmp_path / "latin.toml"
    latin.write_bytes(SPEC.replace("reliability", "r\xe9sum\xe9").encode("latin-1"))
    for p in (deep, syntax, latin):
        rc, cap = run_cli(["lobes", str(p), "-q"], capsys)
        assert rc == 2 and p.name in cap.err
    rc, cap = run_cli(["lobes", str(syntax), "-q"], capsys)
    assert "line 8" in cap.err and "SECRET-CONTENT" not in cap.err


# ------------------------------------------------------------------ FRF files named by a spec
def _frf_spec(tmp_path, name):
    text = edit(edit(edit(SPEC, "spindle", "model", '"frf"'), "spindle", "x", None), "spindle", "y", None)
    p = tmp_path / "frf.toml"
    p.write_text(edit(text, "spindle", "frf_x", f'"{name}"'))
    return p


@pytest.mark.parametrize("name, content", [
    ("latin.csv", b"# units: m/N\nfreq_hz,real,imag\n1,\xe9,2\n"),
    ("binary.csv", bytes(range(256)) * 4),
    ("garbage.npz", b"PK\x03\x04 this is not a zip archive" * 10),
    ("garbage.uff", b"    -1\n    58\nnot a dataset\n" * 5),
    ("two.csv", b"# units: m/N\nfreq_hz,real,imag\n100,1e-7,-1e-7\n200,1e-7,-2e-7\n"),
    ("wrong.dat", b"freq_hz,real,imag\n"),
    ("x" * 5000 + ".csv", None),
])
def test_frf_file_errors_name_the_spec_key_and_the_file(tmp_path, capsys, name, content):
    if content is not None:
        (tmp_path / name).write_bytes(content)
    p = _frf_spec(tmp_path, name)
    rc, cap = run_cli(["lobes", str(p), "-q"], capsys)
    assert rc == 2 and "frf.toml" in cap.err and "[spindle] frf_x" in cap.err
    assert len(cap.err) < 1500
    if content is not None:
        assert name in cap.err


@pytest.mark.parametrize("arg", [None, 3, "x" * 5000 + ".csv", "nope.xyz"])
def test_read_frf_bad_names(arg):
    with pytest.raises(InputError, match="path"):
        sd.read_frf(arg)


def test_read_frf_garbage_content(tmp_path):
    for name, content in (("b.csv", b"\x00\x01\x02"), ("l.csv", b"freq_hz,real,imag\n1,\xff,2\n"),
                          ("g.npz", os.urandom(64)), ("g.uff", os.urandom(64)), ("e.npz", b"")):
        p = tmp_path / name
        p.write_bytes(content)
        with pytest.raises(sd.FRFFileError) as e:
            sd.read_frf(p)
        assert name in str(e.value)
    # a parse error shows line and column, and at most a short echo of the cell
    p = tmp_path / "cell.csv"
    p.write_text("# units: m/N\nfreq_hz,real,imag\n1," + "Q" * 10_000 + ",2\n")
    with pytest.raises(sd.FRFFileError, match=r"line 3, column 'real'") as e:
        sd.read_frf(p)
    assert len(str(e.value)) < 300


# ------------------------------------------------------------------ success: finite, warned
def test_success_has_finite_non_negative_depths(tmp_path, capsys):
    p = tmp_path / "ok.toml"
    p.write_text(SPEC)
    out = tmp_path / "lobes.csv"
    rc, cap = run_cli(["lobes", str(p), "-o", str(out), "-q"], capsys)
    assert rc == 0
    d = pd.read_csv(out)["axial_depth"].to_numpy()
    assert not np.any(np.isnan(d)) and np.all(d >= 0) and np.isfinite(d).any()
    assert stat.S_IMODE(os.stat(out).st_mode) == 0o644 & ~_umask()


def test_all_inf_result_warns_on_stderr(tmp_path, capsys):
    stiff = "[[922.0, 0.05, 1e11]]"
    p = tmp_path / "stiff.toml"
    p.write_text(edit(edit(SPEC, "spindle", "x", stiff), "spindle", "y", stiff))
    rc, cap = run_cli(["lobes", str(p), "-o", str(tmp_path / "o.csv"), "-q"], capsys)
    assert rc == 0 and "warning" in cap.err and "inf" in cap.err and "stiff.toml" in cap.err


def test_nan_or_negative_depths_are_refused():
    frame = pd.DataFrame({"rpm": [1000.0, 2000.0], "axial_depth": [1e-3, np.nan]})
    with pytest.raises(ConvergenceError, match="2000 rpm"):
        pipeline.check_lobes(frame, 0.02, "s.toml")
    frame["axial_depth"] = [1e-3, -1e-3]
    with pytest.raises(ConvergenceError, match="-0.001"):
        pipeline.check_lobes(frame, 0.02, "s.toml")


# ------------------------------------------------------------------ writes
def _umask():
    m = os.umask(0)
    os.umask(m)
    return m


def test_output_onto_symlink_writes_through(tmp_path, capsys):
    spec = tmp_path / "ok.toml"
    spec.write_text(SPEC)
    target = tmp_path / "real.csv"
    target.write_text("old")
    link = tmp_path / "link.csv"
    link.symlink_to(target)
    rc, _ = run_cli(["lobes", str(spec), "-o", str(link), "-q"], capsys)
    assert rc == 0 and link.is_symlink() and "axial_depth" in target.read_text()
    dangling = tmp_path / "dangling.csv"
    dangling.symlink_to(tmp_path / "missing" / "x.csv")
    rc, cap = run_cli(["lobes", str(spec), "-o", str(dangling), "-q"], capsys)
    assert rc == 2 and dangling.is_symlink() and "symlink" in cap.err


def test_output_onto_fifo_or_device_is_refused(tmp_path, capsys):
    spec = tmp_path / "ok.toml"
    spec.write_text(SPEC)
    fifo = tmp_path / "pipe.csv"
    os.mkfifo(fifo)
    for target in (fifo, "/dev/null"):
        rc, cap = run_cli(["lobes", str(spec), "-o", str(target), "-q"], capsys)
        assert rc == 2 and "regular file" in cap.err
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)
    link = tmp_path / "to-fifo.csv"
    link.symlink_to(fifo)
    with pytest.raises(InputError, match="regular file"):
        fileio.atomic_write_text(link, "x")
    assert link.is_symlink()


@pytest.mark.parametrize("code", [errno.ENOSPC, errno.EFBIG])
def test_failed_write_is_a_clean_error_and_leaves_nothing(tmp_path, monkeypatch, capsys, code):
    spec = tmp_path / "ok.toml"
    spec.write_text(SPEC)
    out = tmp_path / "out.csv"
    out.write_text("previous")

    def fail(fd):
        raise OSError(code, os.strerror(code))

    monkeypatch.setattr(fileio.os, "fsync", fail)
    rc, cap = run_cli(["lobes", str(spec), "-o", str(out), "-q"], capsys)
    assert rc == 2 and "out.csv" in cap.err and "nothing was changed" in cap.err
    assert out.read_text() == "previous"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ok.toml", "out.csv"]


def test_file_size_limit_and_dev_full_in_a_subprocess(tmp_path):
    resource = pytest.importorskip("resource")
    spec = tmp_path / "ok.toml"
    spec.write_text(SPEC)
    env = dict(os.environ, MPLBACKEND="Agg")

    def limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (100, 100))

    r = subprocess.run([sys.executable, "-m", "chatterkit", "lobes", str(spec), "-o", str(tmp_path / "o.csv"),
                        "-q"], capture_output=True, text=True, preexec_fn=limit, env=env, timeout=120)
    assert r.returncode == 2 and "Traceback" not in r.stderr and "too large" in r.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ok.toml"]
    if os.path.exists("/dev/full"):
        with open("/dev/full", "w") as full:
            r = subprocess.run([sys.executable, "-m", "chatterkit", "lobes", str(spec), "-q"], stdout=full,
                               stderr=subprocess.PIPE, text=True, env=env, timeout=120)
        assert r.returncode == 2 and "Traceback" not in r.stderr and "standard output" in r.stderr


def test_sigterm_during_a_write_cleans_up_and_exits_143(tmp_path, monkeypatch, capsys):
    spec = tmp_path / "ok.toml"
    spec.write_text(SPEC)
    real_fsync = os.fsync

    def term(fd):
        real_fsync(fd)
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(1.0)                      # the handler runs before this returns

    monkeypatch.setattr(fileio.os, "fsync", term)
    before = signal.getsignal(signal.SIGTERM)
    rc, cap = run_cli(["lobes", str(spec), "-o", str(tmp_path / "o.csv"), "-q"], capsys)
    assert rc == 143 and "SIGTERM" in cap.err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ok.toml"]
    assert signal.getsignal(signal.SIGTERM) is before


def test_broken_process_pool_is_a_clean_error(tmp_path, monkeypatch, capsys):
    from concurrent.futures.process import BrokenProcessPool

    spec = tmp_path / "ok.toml"
    spec.write_text(SPEC)

    def broken(*a, **k):
        raise BrokenProcessPool("A process in the process pool was terminated abruptly")

    monkeypatch.setattr(pipeline, "compute_lobes", broken)
    rc, cap = run_cli(["lobes", str(spec), "-o", str(tmp_path / "o.csv"), "-q", "--jobs", "2"], capsys)
    assert rc == 1 and "worker process died" in cap.err and "ok.toml" in cap.err


def test_a_lost_lobe_chunk_is_computed_again_once():
    from concurrent.futures import Future
    from concurrent.futures.process import BrokenProcessPool

    class OneDies:
        """An executor whose third task dies as if its worker process had been killed."""

        def __init__(self):
            self.n = 0

        def submit(self, fn, *args):
            fut = Future()
            self.n += 1
            if self.n == 3:
                fut.set_exception(BrokenProcessPool("A process in the process pool was terminated abruptly"))
            else:
                fut.set_result(fn(*args))
            return fut

    spec = load_spec_text(SPEC)
    dyn, cut, rpm = pipeline._modal_from_spec(spec), spec.cuts()[0], np.linspace(9000.0, 18000.0, 16)
    with pytest.warns(ChatterkitWarning, match="worker process died"):
        again = pipeline.compute_lobes(dyn, cut, rpm, "sd", 0.02, executor=OneDies())
    ref = pipeline.compute_lobes(dyn, cut, rpm, "sd", 0.02)
    np.testing.assert_array_equal(again.axial_depth, ref.axial_depth)     # same chunks, same result


def load_spec_text(text):
    import tomllib

    from chatterkit.app.spec import parse_spec

    return parse_spec(tomllib.loads(text), "mem.toml", text)


def test_frf_write_mode_is_0644(tmp_path):
    f = np.linspace(10.0, 100.0, 8)
    frf = sd.FRF(f, 1e-7 / (1 - (f / 50) ** 2 + 0.1j * f / 50))
    for name in ("a.csv", "a.npz", "a.uff"):
        sd.write_frf(frf, tmp_path / name)
        assert stat.S_IMODE(os.stat(tmp_path / name).st_mode) == 0o644 & ~_umask()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


# ------------------------------------------------------------------ API: non-finite results
def test_simulate_non_finite_response_is_refused():
    import importlib

    sim = importlib.import_module("stability.simulate")

    class Setup:
        n_steps, rpm, axial_depth = 10, 1000.0, 1e-3

    disp = np.zeros((10, 2))
    disp[4, 0] = np.nan
    with pytest.raises(InputError, match="not finite from step 4"):
        sim._check_finite(Setup, disp, np.zeros((10, 3)))


def test_receptance_at_an_undamped_resonance_and_finite_mass():
    m = sd.ModalModel.uncoupled(x=[(922.0, 0.0, 1.34e6)])
    with pytest.raises(InputError, match="freq_hz.*undamped"):
        m.receptance([100.0, 922.0])
    assert np.all(np.isfinite(m.receptance([100.0, 921.0])))
    with pytest.raises(InputError, match="freq_hz"):
        sd.ModalModel([1e-200], [0.01], [1.0])                   # mass k / omega^2 would be inf
    with pytest.raises(InputError, match="stiffness"):
        sd.ModalModel([922.0], [0.01], [1e308])
    with pytest.raises(InputError, match="shapes"):
        sd.ModalModel([922.0], [0.01], [1e6], [[1e200, 0.0]])


def test_frf_refuses_a_complex_frequency_array():
    with pytest.raises(InputError, match="freq_hz.*imaginary"):
        sd.FRF(np.array([1.0, 2.0 + 1j]), [1e-7, 1e-7])


# ------------------------------------------------------------------ API: type confusion, bounds
@pytest.mark.parametrize("x", [["abc"], None, [5], "abc", [(922.0, 0.01)], [("a", "b", "c")],
                               [(922.0, 0.01, 1.34e6)] * 100, 5])
def test_uncoupled_malformed_mode_lists(x):
    with pytest.raises(InputError, match=r"^x"):
        stability.ModalModel.uncoupled(x=x)


def test_combine_and_grid_and_whirl_type_confusion():
    m = sd.ModalModel.uncoupled(x=[(922.0, 0.011, 1.34e6)])
    with pytest.raises(InputError, match=r"models\[1\]"):
        sd.ModalModel.combine(m, 5)
    cut = stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=2),
                        coefficients=tooling.CuttingCoefficients(ktc=6e8, krc=2e8), radial_immersion=0.1)
    with pytest.raises(InputError, match="axial_depth"):
        stability.simulate_grid(m, cut, rpm=[10000.0], axial_depth=[], feed_per_tooth=1e-4)
    with pytest.raises(InputError, match="axial_depth"):
        stability.simulate_grid(m, cut, rpm=np.linspace(5e3, 1e4, 200), axial_depth=np.linspace(1e-4, 1e-3, 100),
                                feed_per_tooth=1e-4)
    with pytest.raises(InputError, match="revolutions"):
        stability.simulate(m, cut, 10000.0, 1e-3, 1e-4, revolutions=10 ** 12)
    with pytest.raises(InputError, match="rpm"):
        stability.simulate(m, cut, 1e-308, 1e-3, 1e-4)
    steel = sd.Material(E=211e9, nu=0.3, rho=7810.0)
    shaft = sd.Shaft(sections=[(1.0, 0.05, 0.0)], material=steel, max_element_length=0.25)
    rotor = sd.Rotor(shaft, bearings=[sd.LinearBearing(x=0.0, kyy=1e7, kzz=1e7),
                                      sd.LinearBearing(x=1.0, kyy=1e7, kzz=1e7)])
    with pytest.raises(InputError, match="whirl.*sideways"):
        rotor.critical_speeds(np.linspace(0.0, 1e4, 3), whirl="sideways")
    with pytest.raises(InputError, match="max_element_length"):
        sd.Shaft(sections=[(1.0, 0.05, 0.0)], material=steel, max_element_length=1e-9)


def test_tooling_bounds():
    with pytest.raises(InputError, match="diameter"):
        tooling.EndMill(diameter=1e308, flutes=2)
    with pytest.raises(InputError, match="flutes"):
        tooling.EndMill(diameter=0.02, flutes=10 ** 18)
    with pytest.raises(InputError, match="ktc"):
        tooling.CuttingCoefficients(ktc=1e308, krc=1e8)
    with pytest.raises(InputError, match="kte"):
        tooling.CuttingCoefficients(ktc=1e9, krc=1e8, kte=1e300)


def test_messages_cap_echoed_values():
    big = "v" * 100_000
    assert len(short_repr(big)) <= 200
    e = InputError("field", big, "short")
    assert len(str(e)) < 300 and "100002 characters" in str(e)
    assert len(cli._cap("x" * 10 ** 6)) < 2 * cli.MAX_MESSAGE


def test_numba_cache_falls_back_without_a_writable_location(monkeypatch):
    from numba import njit
    from numba.core import caching, config

    from chatterkit import numba_cache

    numba_cache.install()
    monkeypatch.setitem(numba_cache._STATE, "fallback", None)
    monkeypatch.setattr(config, "CACHE_DIR", config.CACHE_DIR)
    monkeypatch.setattr(caching.CacheImpl, "_locator_classes", [])     # nowhere to write

    def plus_one(x):
        return x + 1

    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        f = njit(cache=True)(plus_one)
    assert f(1) == 2
    assert any(issubclass(x.category, ChatterkitWarning) and "cache" in str(x.message) for x in w)
