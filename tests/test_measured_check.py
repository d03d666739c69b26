"""Measured vs predicted (issue 16): a tap test against the model, in the spindle report and
in the lobe report (``chatterkit.app.measured_check``).

Independent checks:

- single-mode receptance ``G = 1 / (k (1 - r^2 + 2 i zeta r))``: its most negative real part
  is ``-1 / (4 k zeta (1 + zeta))`` at ``r = sqrt(1 + 2 zeta)`` (Schmitz & Smith, Machining
  Dynamics, 2nd ed., sec. 2.3: the real part of the receptance of a single degree of freedom)
  and its peak ``|G|`` is ``1 / (2 k zeta sqrt(1 - zeta^2))`` at ``r = sqrt(1 - 2 zeta^2)``;
- zero-order lobes scale with the stiffness: for modes of the same frequencies and damping,
  ``G / s`` gives ``s`` times the depth at every speed (the Altintas-Budak limit is
  ``-1 / (2 K_t N ... Re G)``-linear in ``1 / G``), so the section's depth ratio must be the
  stiffness ratio;
- a synthetic tap test from the spindle model itself (a softer taper than the model's) must be
  flagged optimistic, and the model's own FRF must not be.
"""

from __future__ import annotations

import warnings

import numpy as np
import pandas as pd
import pytest

import spindle_dyn as sd
import stability
import tooling
from chatterkit.app import measured_check as mc
from chatterkit.app.cli import main
from chatterkit.app.spindle_report import spindle_report
from chatterkit.errors import ChatterkitWarning
from stability.zoa import zoa_lobes
from spec_helpers import modal_spec

F = np.linspace(400.0, 1500.0, 2001)
K, ZETA, FN = 1.34005e6, 0.011, 922.0          # Insperger & Stepan (2004) benchmark mode


def sdof(k=K, zeta=ZETA, fn=FN, f=F):
    r = f / fn
    return sd.FRF(f, 1.0 / (k * (1 - r ** 2 + 2j * zeta * r)))


CUT = stability.Cut(tooling.EndMill(diameter=0.02, flutes=2), tooling.CuttingCoefficients(6e8, 2e8),
                    radial_immersion=0.1, direction="down")
RPM = np.linspace(5000.0, 18000.0, 200)


def test_numbers_against_the_single_mode_formulas():
    meas = {"xx": sdof(), "yy": sdof()}
    model = {"xx": sdof(k=1.3 * K), "yy": sdof(k=1.3 * K)}       # 30 % too stiff: optimistic
    with pytest.warns(mc.MeasuredModelWarning, match="OPTIMISTIC"):
        c = mc.compare_to_measured(meas, model, cut=CUT, lobe_rpm=RPM, tolerance=0.1)
    ch = c.channels[0]
    # most negative real part: -1 / (4 k zeta (1 + zeta)) at fn sqrt(1 + 2 zeta)
    # (the 0.55 Hz grid resolves the 10 Hz wide extremum to a few 1e-4)
    assert ch.min_real_measured == pytest.approx(-1 / (4 * K * ZETA * (1 + ZETA)), rel=1e-3)
    assert ch.min_real_freq_hz_measured == pytest.approx(FN * np.sqrt(1 + 2 * ZETA), abs=0.3)
    assert ch.min_real_model == pytest.approx(-1 / (4 * 1.3 * K * ZETA * (1 + ZETA)), rel=1e-3)
    assert ch.depth_factor == pytest.approx(1.3, rel=1e-4)
    # peak: 1 / (2 k zeta sqrt(1 - zeta^2)) at fn sqrt(1 - 2 zeta^2); same frequency on both
    p = ch.peaks.iloc[0]
    assert len(ch.peaks) == 1
    assert p["freq_hz_measured"] == pytest.approx(FN * np.sqrt(1 - 2 * ZETA ** 2), abs=0.3)
    assert p["compliance_measured"] == pytest.approx(1 / (2 * K * ZETA * np.sqrt(1 - ZETA ** 2)), rel=1e-3)
    assert p["freq_error"] == pytest.approx(0.0, abs=1e-12)
    assert p["compliance_error"] == pytest.approx(1 / 1.3 - 1, rel=1e-6)
    # depth consequence: the zero-order depths scale with the stiffness (ratio 1.3 at every speed)
    assert np.allclose(c.lobe_depth_model / c.lobe_depth_measured, 1.3, rtol=1e-9)
    direct = zoa_lobes(sd.FRFMatrix(F, xx=sdof().values, yy=sdof().values), CUT, RPM).axial_depth
    assert c.depth_measured == pytest.approx(float(np.min(direct)), rel=1e-12)
    assert c.depth_ratio == pytest.approx(1.3, rel=1e-9)
    assert c.optimistic and c.verdict == "OPTIMISTIC"
    assert "OPTIMISTIC" in c.headline
    frame = c.to_frame()
    row = frame[frame["quantity"] == "smallest zero-order stable depth"].iloc[0]
    assert row["error"] == pytest.approx(0.3, rel=1e-8)
    sec = mc.measured_section(c)
    assert sec["bullets"][0].startswith("WARNING") and len(sec["figures"]) == 2
    assert any(r["check"] == "OPTIMISTIC" for r in sec["table"]["rows"])


def test_accurate_and_conservative_models_are_not_flagged():
    meas = {"xx": sdof()}
    with warnings.catch_warnings():
        warnings.simplefilter("error", mc.MeasuredModelWarning)
        ok = mc.compare_to_measured(meas, {"xx": sdof(k=1.05 * K)}, cut=CUT, lobe_rpm=RPM)
        soft = mc.compare_to_measured(meas, {"xx": sdof(k=0.8 * K)}, cut=CUT, lobe_rpm=RPM)
    assert ok.depth_ratio == pytest.approx(1.05, rel=1e-9) and ok.verdict == "within tolerance"
    assert not ok.optimistic and "WARNING" not in ok.headline
    assert soft.depth_ratio == pytest.approx(0.8, rel=1e-9)
    assert soft.verdict == "conservative beyond tolerance" and not soft.optimistic


def test_bad_input():
    with pytest.raises(sd.InputError, match="measured"):
        mc.compare_to_measured({"zz": sdof()}, {"zz": sdof()})
    with pytest.raises(sd.InputError, match="tolerance"):
        mc.compare_to_measured({"xx": sdof()}, {"xx": sdof()}, tolerance=1.5)


@pytest.fixture(scope="module")
def seed_taps(tmp_path_factory):
    """A synthetic tap test of the seed spindle whose taper is softer (2e8 N/m) than the
    model's (rigid): the model is optimistic against it."""
    d = tmp_path_factory.mktemp("taps")
    sp = sd.examples.seed_spindle()
    f = np.linspace(200.0, 5000.0, 900)
    op = sp.with_parameters(taper_stiffness=2e8).operating_point(rpm=0.0)
    hx, hy = op.frf(f, "tool_tip", direction="z"), op.frf(f, "tool_tip", direction="y")
    sd.write_frf(hx, d / "tap_xx.uff")
    sd.write_frf(hy, d / "tap_yy.uff")
    sp.to_toml(d / "sp.toml")
    return d, sp, {"xx": hx, "yy": hy}


def test_spindle_model_own_tap_test_is_within_tolerance(seed_taps):
    _, sp, taps = seed_taps
    own = mc.model_frfs(sp, taps)              # the model's FRF as "measurement"
    with warnings.catch_warnings():
        warnings.simplefilter("error", mc.MeasuredModelWarning)
        c = mc.measured_comparison_of_spindle(sp, own, lobe_rpm=np.linspace(2000, 15000, 60))
    assert c.depth_ratio == pytest.approx(1.0, abs=1e-12) and c.verdict == "within tolerance"
    assert c.identified[0].startswith("Nothing identified")


def test_spindle_report_flags_an_optimistic_model(seed_taps, capsys):
    d, sp, taps = seed_taps
    out = d / "report"
    # the tap tests as chatterkit spindle --frf/--frf-y reads them (one preload: a short report)
    from chatterkit.app.cli import _parser

    args = _parser().parse_args(
        ["spindle", str(d / "sp.toml"), "-o", str(out), "--frf", str(d / "tap_xx.uff"),
         "--frf-y", str(d / "tap_yy.uff"), "--tolerance", "0.1"])
    from chatterkit.app.commands import _tap_tests

    read = _tap_tests(args)
    assert sorted(read) == ["xx", "yy"]
    with pytest.warns(mc.MeasuredModelWarning, match="OPTIMISTIC"):
        spindle_report(sp, out, measured=read, n_speeds=2, preload_factors=(1.0,),
                       source_text=(d / "sp.toml").read_text(), tolerance=args.tolerance)
    html = (out / "spindle.html").read_text()
    assert "Measured vs predicted (tap test)" in html
    summary = html.split("Measured vs predicted")[0]
    assert "WARNING: the model is OPTIMISTIC" in summary         # at the top, before the sections
    table = pd.read_csv(out / "spindle_measured.csv")
    depth = table[table["quantity"] == "smallest zero-order stable depth"].iloc[0]
    # the same numbers as a direct computation on the same FRFs and reference cut
    with pytest.warns(mc.MeasuredModelWarning):
        c = mc.compare_to_measured(taps, mc.model_frfs(sp, taps), cut=mc.reference_cut(sp),
                                   lobe_rpm=np.linspace(0.05 * sp.max_rpm, sp.max_rpm,
                                                        mc.N_LOBE_SPEEDS))
    assert depth["measured"] == pytest.approx(c.depth_measured, rel=1e-9)
    assert depth["model"] == pytest.approx(c.depth_model, rel=1e-9)
    assert depth["model"] > 1.2 * depth["measured"]             # the rigid taper promises more
    rc = main(["spindle", str(d / "sp.toml"), "-o", str(d / "r2"), "--frf-y", str(d / "tap_yy.uff"), "-q"])
    assert rc == 2


MODAL_SPEC = modal_spec("benchmark mode with a tap test",
                        operation={"feed_per_tooth": 1e-4}, limits={"power_w": 3000.0},
                        analysis={"n_rpm": 16, "n_best": 1, "method": "zoa", "simulate": False,
                                  "sle": False},
                        measured={"frf_xx": "tap_xx.uff", "tolerance": 0.1})


@pytest.mark.parametrize("k_tap, flagged", [(K / 1.3, True), (K, False)])
def test_lobe_report_section(tmp_path, capsys, k_tap, flagged):
    sd.write_frf(sdof(k=k_tap), tmp_path / "tap_xx.uff")
    (tmp_path / "cut.toml").write_text(MODAL_SPEC)
    rc = main(["report", str(tmp_path / "cut.toml"), "-o", str(tmp_path / "out"), "-q"])
    assert rc == 0
    html = (tmp_path / "out" / "report.html").read_text()
    assert "Measured vs predicted (tap test)" in html
    assert ("WARNING: the model is OPTIMISTIC" in html.split("Measured vs predicted")[0]) is flagged
    assert ("OPTIMISTIC" in capsys.readouterr().err) is flagged
    assert ("model / measured = 1.3" in html) is flagged


def test_spec_measured_section_errors(tmp_path):
    from chatterkit.app.spec import SpecError, load_spec

    (tmp_path / "cut.toml").write_text(MODAL_SPEC)
    with pytest.raises(SpecError, match=r"\[measured\] frf_xx"):
        load_spec(tmp_path / "cut.toml")                          # file not found
    sd.write_frf(sdof(), tmp_path / "tap_xx.uff")
    assert load_spec(tmp_path / "cut.toml")["measured"]["tolerance"] == 0.1
    (tmp_path / "c2.toml").write_text(MODAL_SPEC.replace('frf_xx = "tap_xx.uff"\n', ""))
    with pytest.raises(SpecError, match="frf_xx and/or frf_yy"):
        load_spec(tmp_path / "c2.toml")


def test_lobe_report_with_the_spindle_model(seed_taps):
    """``chatterkit report`` with the spindle model: the check runs on the spindle's tool-tip
    receptance at the tap-test speed and the spec's cut and lobe speeds (the lobes themselves
    are not needed, so this calls the pipeline step alone)."""
    import tomllib

    from chatterkit.app import pipeline
    from chatterkit.app.spec import EXAMPLE_SPEC, parse_spec

    d, sp, taps = seed_taps
    data = tomllib.loads(EXAMPLE_SPEC)
    data["measured"] = {"frf_xx": str(d / "tap_xx.uff"), "frf_yy": str(d / "tap_yy.uff")}
    spec = parse_spec(data, str(d / "spec.toml"))
    result = pipeline.Analysis(spec=spec, cuts=spec.cuts(), spindle=pipeline.build_spindle(spec))
    with pytest.warns(ChatterkitWarning, match="OPTIMISTIC"):
        comp = pipeline.measured_check_of(result)
        direct = mc.compare_to_measured(taps, mc.model_frfs(result.spindle, taps,
                                                            preload=spec["spindle"]["preload"]),
                                        cut=spec.cuts()[0], lobe_rpm=spec.rpm_grid())
    result.measured_check = comp
    assert comp.depth_model == pytest.approx(direct.depth_model, rel=1e-9)
    assert comp.depth_measured == pytest.approx(direct.depth_measured, rel=1e-9)
    assert comp.optimistic                   # the tap test's taper is softer than the model's
    sec = pipeline.measured_report_section(result)
    assert sec["title"] == "Measured vs predicted (tap test)" and sec["bullets"][0].startswith("WARNING")
