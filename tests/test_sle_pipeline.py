"""Issue 18 in the spec, the pipeline and the report: SLE and deflection limits, feed directions
(a contour), the SLE map and table, and a flexible workpiece."""

import copy
import tomllib

import numpy as np
import pytest

import stability
from chatterkit.app import pipeline
from chatterkit.app.spec import SpecError, parse_spec
from spindle_dyn import CantileverWorkpiece
from spec_helpers import modal_spec

# A small modal spec: the Insperger & Stepan (2004) benchmark mode in x, a stiffer one in y
# (an asymmetric tool point, so the feed direction matters)
BASE = tomllib.loads(modal_spec("issue 18", spindle={"y": [[1100.0, 0.02, 2.0e6]]},
                                operation={"feed_per_tooth": 1e-4}, limits={"power_w": 3000.0},
                                analysis={"n_rpm": 31, "n_best": 2, "method": "zoa",
                                          "simulate": False, "sle_n_rpm": 12, "sle_n_depth": 6}))


def _spec(**sections):
    d = copy.deepcopy(BASE)
    for name, keys in sections.items():
        d.setdefault(name, {}).update(keys)
    return parse_spec(d, "issue18.toml")


@pytest.mark.parametrize("section, key, value, pattern", [
    ("limits", "max_sle_m", -1e-6, r"\[limits\] max_sle_m = -1e-06 .*> 0"),
    ("limits", "max_deflection_m", "big", r"\[limits\] max_deflection_m = 'big'.*number"),
    ("limits", "max_sle_m", 1.0, r"\[limits\] max_sle_m = 1\.0 .*<= 0\.01"),
    ("operation", "feed_angle_deg", 400.0, r"\[operation\] feed_angle_deg = 400\.0 .*<= 360"),
    ("operation", "feed_angles_deg", [0.0, "x"], r"\[operation\] feed_angles_deg\[1\] = 'x'"),
    ("operation", "feed_angles_deg", [], r"\[operation\] feed_angles_deg = \[\] .*at least one"),
    ("analysis", "sle_n_rpm", 1, r"\[analysis\] sle_n_rpm = 1 .*>= 2"),
    ("analysis", "sle", "yes", r"\[analysis\] sle = 'yes'.*true or false"),
    ("workpiece", "model", "plate", r"\[workpiece\] model = 'plate'.*'none', 'beam', 'modal'"),
    ("workpiece", "colour", 1, r"\[workpiece\] colour = 1 .*unknown key"),
])
def test_bad_values_name_the_field(section, key, value, pattern):
    with pytest.raises(SpecError, match=pattern):
        _spec(**{section: {key: value}})


@pytest.mark.parametrize("keys, pattern", [
    ({"model": "beam", "length": 0.05, "width": 0.1}, r"\[workpiece\] thickness is missing"),
    ({"model": "beam", "length": 0.05, "width": 0.1, "thickness": 0.003, "material": "wood"},
     r"\[workpiece\] material = 'wood'.*aluminium"),
    ({"model": "beam", "length": 0.05, "width": 0.1, "thickness": 0.003, "cut_height": 0.06},
     r"\[workpiece\] cut_height = 0\.06 .*<= \[workpiece\] length"),
    ({"model": "beam", "length": 0.05, "width": 0.1, "thickness": 0.003, "youngs_modulus": 7e10},
     r"\[workpiece\] density is missing"),
    ({"model": "none", "length": 0.05}, r"\[workpiece\] length = 0\.05 .*only used with model = 'beam'"),
    ({"model": "modal"}, r"\[workpiece\] x is missing"),
])
def test_workpiece_cross_checks_name_the_key(keys, pattern):
    with pytest.raises(SpecError, match=pattern):
        _spec(workpiece=keys)


def test_one_feed_angle_or_a_contour_not_both():
    with pytest.raises(SpecError, match=r"feed_angle_deg .*not both"):
        _spec(operation={"feed_angle_deg": 30.0, "feed_angles_deg": [0.0, 90.0]})
    s = _spec(operation={"feed_angles_deg": [30.0, 120.0]}, limits={"max_sle_m": 1e-5, "max_deflection_m": 2e-5})
    assert s.feed_angles() == (30.0, 120.0) and s.cuts()[0].feed_angle_deg == 30.0
    assert (s.limits().max_sle_m, s.limits().max_deflection_m) == (1e-5, 2e-5)
    assert _spec(operation={"feed_angle_deg": 45.0}).cuts()[0].feed_angle_deg == 45.0
    assert _spec().feed_angles() is None and _spec().workpiece() is None


WALL = {"model": "beam", "length": 0.05, "width": 0.1, "thickness": 0.004, "material": "aluminium",
        "normal_angle_deg": 90.0}
ANGLES = [0.0, 60.0, 90.0]


@pytest.fixture(scope="module")
def contour_run(tmp_path_factory):
    """One report of a contour of three feed directions on a thin wall (the costly part: figures)."""
    out = tmp_path_factory.mktemp("report")
    res = pipeline.run(_spec(operation={"feed_angles_deg": ANGLES}, workpiece=WALL), report_dir=out)
    return res, (out / "report.html").read_text()


def test_pipeline_sle_map_and_table_equal_sle_map(contour_run):
    res, html = contour_run
    cut, lob = res.cuts[0], res.lobes[0]
    assert cut.feed_angle_deg == ANGLES[0]                 # the map and lobes: the first direction
    rpm, depth = pipeline.sle_grid(res)
    assert rpm.size == 12 and depth.size == 6
    ref = stability.sle_map(res.dynamics, cut, rpm=rpm, axial_depth=depth, feed_per_tooth=1e-4, lobes=lob)
    np.testing.assert_array_equal(res.sle.sle, ref.sle)
    np.testing.assert_array_equal(res.sle.deflection, ref.deflection)
    np.testing.assert_array_equal(res.sle.stable, ref.stable)
    assert len(res.sle_points) == len(res.recommendation.rows) == 2
    for p, row in zip(res.sle_points, res.recommendation.rows):
        # without an SLE limit: sle_map at the row, the worst over the contour's directions
        ones = [stability.sle_map(res.dynamics, cut.in_direction(a), rpm=row["rpm"],
                                  axial_depth=row["axial_depth"], feed_per_tooth=1e-4) for a in ANGLES]
        worst = max(ones, key=lambda m: abs(m.sle[0, 0]))
        assert p["sle"] == worst.sle[0, 0] and p["feed_angle_deg"] == worst.feed_angle_deg
        assert p["deflection"] == max(m.deflection[0, 0] for m in ones)
        assert p["reason"] == row["reason"]
    assert ". Surface location error</h2>" in html
    assert f"{res.sle_points[0]['sle'] * 1e6:.2f}" in html and "binding limit" in html
    assert "No SLE or deflection limit was set" in html
    assert "relative tool-workpiece dynamics" in html
    assert "SLE map" in res.timings


def test_pipeline_sle_limit_binds_and_is_named():
    free = pipeline.run(_spec(analysis={"sle_n_rpm": 2, "sle_n_depth": 2}))
    limit = 0.5 * abs(free.sle_points[0]["sle"])
    res = pipeline.run(_spec(limits={"max_sle_m": limit}, analysis={"sle_n_rpm": 2, "sle_n_depth": 2}))
    top = res.recommendation.rows[0]
    assert abs(top["surface_location_error"]) <= limit * (1 + 1e-6)
    assert res.sle_points[0]["sle"] == top["surface_location_error"]
    assert top["reason"] == "SLE-limited"
    from stability.report import sle_section_text

    text = sle_section_text(res.recommendation, res.sle_points)
    assert f"|SLE| <= {limit * 1e6:g} um" in text
    assert "The top recommendation is limited by surface location error." in text


def test_worst_direction_is_the_min_over_directions(contour_run):
    res, html = contour_run
    wd = res.worst_direction
    lob, cut = res.lobes[0], res.cuts[0]
    per = np.array([stability.lobes(res.dynamics, cut.in_direction(a), rpm=lob.rpm, method="zoa",
                                    depth_max=lob.depth_max).axial_depth for a in ANGLES])
    i, j = np.unravel_index(np.argmin(per), per.shape)
    assert wd["overall"]["feed_angle_deg"] == ANGLES[i]
    assert wd["overall"]["axial_depth"] == per[i, j] == np.min(per)
    assert wd["overall"]["rpm"] == lob.rpm[j]
    top = res.recommendation.rows[0]
    k = int(np.argmin(np.abs(lob.rpm - top["rpm"])))
    assert wd["at_best"]["axial_depth"] == np.min(per[:, k])
    assert wd["at_best"]["feed_angle_deg"] == ANGLES[int(np.argmin(per[:, k]))]
    # the recommendation is safe in every direction: below the envelope over the contour
    assert top["axial_depth"] <= np.min(per[:, k]) * (1 + 1e-9)
    from stability.report import worst_direction_line

    line = worst_direction_line(wd)
    assert f"worst feed direction: {ANGLES[i]:g} deg, limiting depth" in line
    assert line.replace("'", "&#39;") in html


def test_contour_of_several_radial_depths():
    res = pipeline.run(_spec(operation={"radial_immersion": [0.05, 0.1], "feed_angles_deg": [0.0, 90.0]},
                             analysis={"sle": False}))
    assert res.sle is None and set(res.recommendation.settings["contour_lobes"]) == \
        {c.radial_depth for c in res.cuts}
    for row in res.recommendation.rows:
        rpm, per = res.recommendation.settings["contour_lobes"][row["radial_depth"]]
        k = int(np.argmin(np.abs(rpm - row["rpm"])))
        assert row["axial_depth"] <= np.min(per[:, k]) * (1 + 1e-9)


def test_workpiece_in_the_spec_gives_the_relative_dynamics():
    rigid = pipeline.run(_spec(analysis={"sle": False}))
    res = pipeline.run(_spec(workpiece=WALL, analysis={"sle": False}))
    expected = CantileverWorkpiece(length=0.05, width=0.1, thickness=0.004).modal_model(max_freq_hz=4000.0)
    assert res.workpiece.n_modes == 1 and res.tool_dynamics.n_modes == 2
    f = np.linspace(10.0, 4000.0, 200)
    np.testing.assert_allclose(res.dynamics.receptance(f),
                               rigid.dynamics.receptance(f) + expected.receptance(f), rtol=1e-12)
    assert np.min(res.lobes[0].axial_depth) < np.min(rigid.lobes[0].axial_depth)
    # [workpiece] model = "none" (the default) is the tool alone, bit for bit
    none = pipeline.run(_spec(workpiece={"model": "none"}, analysis={"sle": False}))
    assert none.workpiece is None and none.tool_dynamics is None
    np.testing.assert_array_equal(none.lobes[0].axial_depth, rigid.lobes[0].axial_depth)


def test_simulate_sle_is_first_order_in_the_step_as_documented():
    # stability.simulate's docstring: 37, 19, 9.4 % off sle_map at 64 (default), 128, 256 steps per
    # tooth for 4 flutes at half immersion (benchmarks/study_sle_steps.py); the error halves
    import tooling

    dyn = stability.ModalModel.uncoupled(x=[(922.0, 0.011, 1.34005e6)], y=[(1100.0, 0.02, 2e6)])
    cut = stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=4),
                        coefficients=tooling.CuttingCoefficients(ktc=6e8, krc=2e8, kte=2e4, kre=1e4),
                        radial_immersion=0.5, direction="down")
    ref = stability.sle_map(dyn, cut, rpm=[15000.0], axial_depth=[0.5e-3], feed_per_tooth=1e-4).sle[0, 0]
    err = [(stability.simulate(dyn, cut, 15000.0, 0.5e-3, 1e-4, revolutions=60, steps_per_tooth=s,
                               analysis_revolutions=10).surface_location_error - ref) / abs(ref)
           for s in (None, 128, 256)]
    assert err[0] == pytest.approx(0.373, abs=0.01)
    assert err[0] / err[1] == pytest.approx(2.0, rel=0.05) and err[1] / err[2] == pytest.approx(2.0, rel=0.05)
