"""Robust lobes (issue 20): the sampling and first-order engines against the 1-DOF orthogonal
closed form, against each other, against finite differences of the lobe engine; convergence
with n, reproducibility across executors and chunkings, lost chunks, bad input.

Reference: the minimum limiting depth of 1-DOF orthogonal cutting,
``a_min = 2 k zeta (1 + zeta) / K_f`` (Tlusty & Polacek 1963; Altintas, *Manufacturing
Automation*, 2nd ed., sec. 3.4, eq. 3.25 with min Re G = -1 / (2 k zeta (1 + zeta))). K_f only
scales the depth, so with a log-normal K_f (median K0, log std s) the critical depth at every
speed is log-normal with median a0(K0) and log std s: its q-quantile is a0 exp(s z_q) exactly.
"""

from __future__ import annotations

import math
import warnings
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from scipy.special import ndtr, ndtri

import stability
import tooling
from chatterkit.errors import ChatterkitWarning, InputError
from stability import ModalModel
from stability import robust as rb
from stability.robust import Distribution, OrthogonalCut, Uncertainty, robust_lobes
from spec_helpers import modal_spec

K, ZETA, FN, KF = 2e7, 0.02, 500.0, 1e9          # N/m, -, Hz, N/m^2 (made-up 1-DOF tool)
DYN1 = ModalModel.uncoupled(x=[(FN, ZETA, K)])
FREQ = np.linspace(420.0, 580.0, 321)            # around the mode: cheap samples
OC = OrthogonalCut(KF, freq_hz=FREQ)
RPM1 = np.array([3000.0, 3600.0])
REL = 0.2
S = math.sqrt(math.log1p(REL ** 2))              # log std of the log-normal K_f


@pytest.fixture(scope="module")
def mc_kf():
    return robust_lobes(DYN1, OC, rpm=RPM1, uncertainty=Uncertainty(kf_rel_std=REL), n_samples=512,
                        seed=0, method="mc")


def test_first_order_is_exact_for_lognormal_kf_in_the_closed_form():
    rpm = np.linspace(2000.0, 8000.0, 300)
    fo = robust_lobes(DYN1, OrthogonalCut(KF), rpm=rpm, uncertainty=Uncertainty(kf_rel_std=REL),
                      method="first_order")
    # the lowest nominal depth is the closed form (the lobes are sampled on a speed grid)
    assert fo.nominal_axial_depth.min() == pytest.approx(2 * K * ZETA * (1 + ZETA) / KF, rel=2e-3)
    np.testing.assert_allclose(fo.sensitivity, -1.0, rtol=1e-7)     # d log a / d log K_f
    np.testing.assert_allclose(fo.log_std, S, rtol=1e-7)
    for q in (0.05, 0.5, 0.95):
        np.testing.assert_allclose(fo.quantiles[q] / fo.nominal_axial_depth,
                                   math.exp(S * ndtri(q)), rtol=1e-7)
    # the quantiles of the minimum depth over speed
    assert fo.quantiles[0.05].min() == pytest.approx(
        2 * K * ZETA * (1 + ZETA) / KF * math.exp(S * ndtri(0.05)), rel=2e-3)
    assert fo.probability_stable(5000.0, float(np.interp(5000.0, rpm, fo.quantiles[0.05]))) == \
        pytest.approx(0.95, abs=2e-3)


def test_mc_quantiles_of_lognormal_kf_within_their_sampling_error(mc_kf):
    a0 = mc_kf.nominal_axial_depth
    n = mc_kf.n_samples
    for q in (0.05, 0.5, 0.95):
        exact = a0 * math.exp(S * ndtri(q))
        # asymptotic standard error of a sample quantile of log a (normal, std S)
        se = S * math.sqrt(q * (1 - q) / n) / (math.exp(-0.5 * ndtri(q) ** 2) / math.sqrt(2 * math.pi))
        err = np.abs(np.log(mc_kf.quantiles[q] / exact))
        assert np.all(err < 3.5 * se), (q, err, se)
        lo, hi = mc_kf.quantile_bounds(q, confidence=0.99)
        assert np.all(lo <= exact * (1 + 1e-12)) and np.all(exact <= hi * (1 + 1e-12))


def test_mc_converges_like_one_over_sqrt_n(mc_kf):
    # P(stable) at the exact median depth is 1/2; the error of the estimate from independent
    # blocks of n samples of one run has RMS sqrt(1/4 / n)
    a_med = mc_kf.nominal_axial_depth[0]
    stable = mc_kf.samples_axial_depth[:, 0] > a_med
    rms = {}
    for n in (8, 32, 128):
        est = stable.reshape(-1, n).mean(axis=1)
        rms[n] = math.sqrt(np.mean((est - 0.5) ** 2))
        assert 0.3 < rms[n] / math.sqrt(0.25 / n) < 1.8, (n, rms[n])
    slope = np.polyfit(np.log([8, 32, 128]), np.log([rms[8], rms[32], rms[128]]), 1)[0]
    assert -0.8 < slope < -0.25
    # quasi-Monte Carlo: far below the MC error at the same n
    qmc = robust_lobes(DYN1, OC, rpm=RPM1[:1], uncertainty=Uncertainty(kf_rel_std=REL), n_samples=256,
                       seed=3, method="qmc")
    assert abs(qmc.probability_stable(RPM1[0], a_med) - 0.5) < 0.25 * math.sqrt(0.25 / 256)


def test_probability_stable_is_monotone_in_depth_and_matches_the_quantiles(mc_kf):
    depths = mc_kf.nominal_axial_depth[0] * np.linspace(0.4, 2.0, 60)
    p = [mc_kf.probability_stable(3300.0, d) for d in depths]
    assert np.all(np.diff(p) <= 0.0) and p[0] == 1.0 and p[-1] == 0.0
    pmap = mc_kf.probability_map(depths)
    assert pmap.shape == (2, 60) and np.all(np.diff(pmap, axis=1) <= 0)
    assert mc_kf.probability_stable(RPM1[0], mc_kf.quantiles[0.05][0] * 0.999) == pytest.approx(0.95, abs=2e-3)
    lo, hi = mc_kf.probability_interval(RPM1[0], mc_kf.nominal_axial_depth[0])
    assert lo < 0.5 < hi
    # the conservative depth at 95 % lies below the point estimate
    assert np.all(mc_kf.depth_at_probability(0.95) <= mc_kf.depth_at_probability(0.95, conservative=False))


def test_first_order_against_mc_for_small_uncertainty():
    # damping and stiffness enter the 1-DOF depth nonlinearly: first order is an approximation
    # that must meet MC as the scatter shrinks
    unc = Uncertainty(kf_rel_std=0.02, damping_rel_std=0.03, stiffness_rel_std=0.02)
    rpm = np.array([3300.0])
    fo = robust_lobes(DYN1, OC, rpm=rpm, uncertainty=unc, method="first_order")
    mc = robust_lobes(DYN1, OC, rpm=rpm, uncertainty=unc, n_samples=256, seed=1, method="qmc")
    for q in (0.05, 0.5, 0.95):
        assert mc.quantiles[q][0] == pytest.approx(fo.quantiles[q][0], rel=4e-3), q
    assert fo.log_std[0] == pytest.approx(np.std(np.log(mc.samples_axial_depth[:, 0])), rel=0.05)


CUT = stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=2),
                    coefficients=tooling.CuttingCoefficients(ktc=6e8, krc=2e8), radial_immersion=0.5)
DYN2 = ModalModel.uncoupled(x=[(922.0, 0.011, 1.34e6)], y=[(1050.0, 0.015, 1.8e6)])


def test_sd_implicit_derivative_against_finite_differences_of_the_lobe_engine():
    rpm, steps = 11000.0, 30
    unc = Uncertainty(ktc_rel_std=0.05, freq_rel_std=[0.01, 0.0])
    fo = robust_lobes(DYN2, CUT, rpm=[rpm], uncertainty=unc, method="first_order", lobe_method="sd",
                      steps=steps, rtol_depth=None, rtol=1e-10)
    assert fo.parameter_names == ("ktc", "freq[0]")
    h = 1e-4                                           # the depth is curved: d log a / d log f ~ 50
    opts = dict(method="sd", steps=steps, rtol_depth=None, rtol=1e-10)
    coef = CUT.coefficients

    def depth(fk=1.0, ff=1.0):
        c = stability.Cut(tool=CUT.tool, coefficients=tooling.CuttingCoefficients(ktc=coef.ktc * fk, krc=coef.krc),
                          radial_immersion=0.5)
        d = ModalModel(DYN2.freq_hz * np.array([ff, 1.0]), DYN2.damping_ratio, DYN2.stiffness, DYN2.shapes)
        return stability.critical_depth(d, c, rpm, **opts)

    for i, kw in enumerate(({"fk": 1.0}, {"ff": 1.0})):
        key = next(iter(kw))
        up, dn = depth(**{key: math.exp(h)}), depth(**{key: math.exp(-h)})
        fd = (math.log(up) - math.log(dn)) / (2 * h)
        assert fo.sensitivity[i, 0] == pytest.approx(fd, rel=2e-3, abs=1e-3), (key, fo.sensitivity[i, 0], fd)


def test_zoa_first_order_against_qmc_on_two_dof_milling():
    unc = Uncertainty(ktc_rel_std=0.01, krc_rel_std=0.01, damping_rel_std=0.02)
    rpm = np.array([10000.0, 11000.0])
    fo = robust_lobes(DYN2, CUT, rpm=rpm, uncertainty=unc, method="first_order", lobe_method="zoa")
    mc = robust_lobes(DYN2, CUT, rpm=rpm, uncertainty=unc, n_samples=64, seed=2, method="qmc",
                      lobe_method="zoa")
    for q in (0.05, 0.95):      # zoa's depth has grid-scale kinks: 1 % between the engines
        np.testing.assert_allclose(mc.quantiles[q], fo.quantiles[q], rtol=1e-2)


def test_a_lobe_method_name_as_method_means_monte_carlo_with_that_lobe_engine():
    """``method="zoa"`` (the lobe functions' keyword) is Monte Carlo with zoa lobes, sample for sample."""
    unc = Uncertainty(ktc_rel_std=0.1, krc_rel_std=0.1)
    rpm = np.array([10000.0, 11000.0])
    a = robust_lobes(DYN2, CUT, rpm=rpm, uncertainty=unc, n_samples=12, seed=4, method="zoa")
    b = robust_lobes(DYN2, CUT, rpm=rpm, uncertainty=unc, n_samples=12, seed=4, method="mc",
                     lobe_method="zoa")
    np.testing.assert_array_equal(a.samples_axial_depth, b.samples_axial_depth)
    with pytest.raises(InputError, match="method"):
        robust_lobes(DYN2, CUT, rpm=rpm, uncertainty=unc, n_samples=12, method="bogus")


def _run(executor=None, chunk_size=None, method="mc"):
    return robust_lobes(DYN1, OC, rpm=RPM1, uncertainty=Uncertainty(kf_rel_std=0.1, damping_rel_std=0.1),
                        n_samples=24, seed=11, method=method, executor=executor, chunk_size=chunk_size)


def test_same_result_for_the_same_seed_whatever_the_executor_and_chunks():
    ref = _run()
    with ThreadPoolExecutor(2) as ex:
        thr = _run(ex, chunk_size=5)
    np.testing.assert_array_equal(ref.samples_axial_depth, thr.samples_axial_depth)
    np.testing.assert_array_equal(ref.sample_factors, thr.sample_factors)
    assert _run(chunk_size=24).quantiles[0.05].tolist() == ref.quantiles[0.05].tolist()
    other = robust_lobes(DYN1, OC, rpm=RPM1, uncertainty=Uncertainty(kf_rel_std=0.1, damping_rel_std=0.1),
                         n_samples=24, seed=12)
    assert not np.array_equal(other.sample_factors, ref.sample_factors)


def test_dask_client_is_an_executor():
    distributed = pytest.importorskip("distributed")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with distributed.Client(processes=False, n_workers=1, threads_per_worker=2,
                                dashboard_address=None) as client:
            res = _run(client, chunk_size=6)
    np.testing.assert_array_equal(res.samples_axial_depth, _run().samples_axial_depth)


class _Flaky:
    """An executor whose futures for one chunk fail (a worker that dies) the first ``fails`` times."""

    def __init__(self, fails):
        self.fails, self.calls = fails, 0
        self.pool = ThreadPoolExecutor(2)

    def submit(self, fn, *args):
        first = args[4][0, 0]
        if first == self.target and self.calls < self.fails:
            self.calls += 1
            fut = self.pool.submit(_raise)
            return fut
        return self.pool.submit(fn, *args)


def _raise():
    raise RuntimeError("worker lost")


def test_a_failed_chunk_is_retried_and_a_lost_one_reported(monkeypatch):
    ref = _run(chunk_size=6)
    flaky = _Flaky(fails=5)
    flaky.target = ref.sample_factors[6, 0]            # the second chunk
    res = _run(flaky, chunk_size=6)                     # retried, then computed here: nothing lost
    assert flaky.calls == 2                             # the first try and one retry failed
    np.testing.assert_array_equal(res.samples_axial_depth, ref.samples_axial_depth)
    assert res.lost_samples == ()
    real = rb._chunk_depths

    def broken(*args):
        if args[4][0, 0] == ref.sample_factors[12, 0]:
            raise RuntimeError("disk full")
        return real(*args)

    monkeypatch.setattr(rb, "_chunk_depths", broken)
    with ThreadPoolExecutor(2) as ex, pytest.warns(ChatterkitWarning, match=r"samples 12-17\) lost"):
        lost = _run(ex, chunk_size=6)
    assert lost.lost_samples == tuple(range(12, 18)) and lost.n_samples == 18
    np.testing.assert_array_equal(lost.samples_axial_depth[:12], ref.samples_axial_depth[:12])


def test_preload_family_and_speed_uncertainty():
    fam = {1000.0: ModalModel.uncoupled(x=[(480.0, 0.02, 1.8e7)]),
           3000.0: ModalModel.uncoupled(x=[(520.0, 0.02, 2.2e7)])}
    unc = Uncertainty(preload_rel_std=0.05, preload=2000.0, rpm_rel_std=0.002)
    fo = robust_lobes(fam, OC, rpm=[3300.0], uncertainty=unc, method="first_order")
    mc = robust_lobes(fam, OC, rpm=[3300.0], uncertainty=unc, n_samples=128, seed=0, method="qmc")
    assert fo.parameter_names == ("preload", "rpm")
    np.testing.assert_allclose(fo.nominal_axial_depth, mc.nominal_axial_depth)
    assert mc.quantiles[0.5][0] == pytest.approx(fo.quantiles[0.5][0], rel=0.01)
    with pytest.raises(InputError, match="preload"):
        robust_lobes(fam, OC, rpm=[3300.0], uncertainty=Uncertainty(preload_rel_std=0.4, preload=2000.0),
                     n_samples=64)


def test_distributions_have_the_stated_spread():
    u = np.random.default_rng(0).standard_normal(200_000)
    for kind in ("lognormal", "normal", "uniform"):
        f = Distribution(kind, 0.1).factor(u)
        assert np.std(f) / np.mean(f) == pytest.approx(0.1, rel=0.02), kind
    d = Distribution("samples", samples=np.linspace(0.9, 1.1, 101))
    assert d.factor(np.array([0.0]))[0] == pytest.approx(1.0)
    assert Distribution("lognormal", 0.1).factor(np.array([0.0]))[0] == 1.0


def test_bad_input_names_the_field():
    with pytest.raises(InputError, match="ktc_rel_std"):
        Uncertainty(ktc_rel_std=-0.1)
    with pytest.raises(InputError, match="rel_std"):
        Uncertainty(ktc_rel_std=0.5, distribution="normal")
    with pytest.raises(InputError, match="distribution"):
        Uncertainty(distribution="cauchy")
    with pytest.raises(InputError, match="method"):
        robust_lobes(DYN1, OC, rpm=RPM1, uncertainty=Uncertainty(kf_rel_std=0.1), method="bogus")
    with pytest.raises(InputError, match="kf"):
        robust_lobes(DYN2, CUT, rpm=[1e4], uncertainty=Uncertainty(kf_rel_std=0.1), n_samples=10)
    with pytest.raises(InputError, match="correlation"):
        robust_lobes(DYN1, OC, rpm=RPM1, uncertainty=Uncertainty(kf_rel_std=0.1, correlation={("kf", "x"): 0.5}))
    with pytest.raises(InputError, match="freq_rel_std"):
        robust_lobes(DYN1, OC, rpm=RPM1, uncertainty=Uncertainty(freq_rel_std=[0.1, 0.1, 0.1]))
    res = _run()
    with pytest.raises(InputError, match="rpm"):
        res.probability_stable(100.0, 1e-3)


def test_frame_and_plot():
    res = _run()
    df = res.to_frame()
    assert list(df.columns[:5]) == ["rpm", "nominal_axial_depth", "q5_axial_depth", "q50_axial_depth",
                                    "q95_axial_depth"]
    import matplotlib
    matplotlib.use("Agg")
    artists = res.plot()
    assert len(artists) >= 3


def test_recommend_by_probability_instead_of_the_blanket_factor():
    rpm = np.linspace(9000.0, 15000.0, 13)
    lob = stability.lobes(DYN2, CUT, rpm, method="zoa")
    limits = stability.MachineLimits(max_rpm=15000, power_w=15e3)
    rl = robust_lobes(DYN2, CUT, rpm=rpm, uncertainty=Uncertainty(ktc_rel_std=0.15, krc_rel_std=0.15),
                      n_samples=40, seed=0, lobe_method="zoa")
    rec = stability.recommend(lob, limits, CUT, simulate=False, verify_method=None, uncertainty=rl,
                              min_probability=0.9)
    assert rec.settings["depth_safety_factor"] == 1.0 and rec.settings["min_probability"] == 0.9
    allowed = rl.depth_at_probability(0.9)
    for row in rec.rows:
        i = int(np.argmin(np.abs(rpm - row["rpm"])))
        assert row["axial_depth"] <= allowed[i] * (1 + 1e-9)
        assert row["probability_stable"] >= 0.9
        assert row["probability_stable"] == rl.probability_stable(row["rpm"], row["axial_depth"])
    assert {"probability_stable", "probability_low"} <= set(rec.to_frame().columns)
    # an Uncertainty is propagated on the lobes' speeds with the given options
    rec2 = stability.recommend(lob, limits, CUT, dynamics=DYN2, simulate=False, verify_method=None,
                               uncertainty=Uncertainty(ktc_rel_std=0.15, krc_rel_std=0.15),
                               min_probability=0.9, robust_options={"n_samples": 40, "lobe_method": "zoa"})
    assert [r["rpm"] for r in rec2.rows] == [r["rpm"] for r in rec.rows]
    with pytest.raises(InputError, match="min_probability"):
        stability.recommend(lob, limits, CUT, uncertainty=rl, min_probability=0.3, simulate=False)


def test_report_shows_the_band_and_each_recommendation_probability(tmp_path):
    rpm = np.linspace(9000.0, 15000.0, 13)
    lob = stability.lobes(DYN2, CUT, rpm, method="zoa")
    rl = robust_lobes(DYN2, CUT, rpm=rpm, uncertainty=Uncertainty(ktc_rel_std=0.15), n_samples=20,
                      seed=0, lobe_method="zoa")
    rec = stability.recommend(lob, stability.MachineLimits(max_rpm=15000, power_w=15e3), CUT,
                              simulate=False, verify_method=None, uncertainty=rl, n_best=2)
    files = stability.report(tmp_path, recommendation=rec, lobes=lob, robust=rl)
    html = files.html.read_text()
    assert "Robust lobes: probability of a chatter-free cut" in files.sections
    assert "P(stable)" in html and "chosen by probability" in html
    assert f"{rec.rows[0]['probability_stable']:.4g}" in html


SPEC = modal_spec("robust, modal", spindle={"y": [[1050.0, 0.015, 1.8e6]]},
                  operation={"radial_immersion": 0.5}, limits={"max_rpm": 15000, "power_w": 15000.0},
                  analysis={"rpm_max": 15000, "n_rpm": 9, "n_best": 2, "method": "zoa",
                            "simulate": False},
                  uncertainty={"ktc_rel_std": 0.15, "krc_rel_std": 0.15, "n_samples": 16,
                               "min_probability": 0.9})


def test_spec_uncertainty_section_runs_through_the_pipeline(tmp_path):
    import tomllib

    from chatterkit.app import pipeline
    from chatterkit.app.spec import SpecError, parse_spec, spec_uncertainty

    spec = parse_spec(tomllib.loads(SPEC), "robust.toml", SPEC)
    unc = spec_uncertainty(spec)
    assert unc.ktc_rel_std == 0.15 and unc.distribution == "lognormal"
    assert spec_uncertainty(parse_spec(tomllib.loads(SPEC.split("[uncertainty]")[0]), "x.toml")) is None
    res = pipeline.run(spec, report_dir=tmp_path)
    assert res.robust[0].n_samples == 16 and res.robust[0].lobe_method == "zoa"
    assert res.recommendation.settings["min_probability"] == 0.9
    assert all(r["probability_stable"] >= 0.9 for r in res.recommendation.rows)
    assert "Robust lobes" in (tmp_path / "report.html").read_text()
    for bad, pattern in (("min_probability = 0.2", "min_probability"), ("n_samples = 3", "n_samples"),
                         ("method = 'bayes'", "method")):
        key = bad.split(" = ")[0]
        head, tail = SPEC.split("[uncertainty]\n")
        tail = "".join(ln + "\n" for ln in tail.splitlines() if not ln.startswith(key + " ="))
        text = head + "[uncertainty]\n" + tail + bad + "\n"
        with pytest.raises(SpecError, match=pattern):
            parse_spec(tomllib.loads(text), "robust.toml", text)
    with pytest.raises(SpecError, match="uncertainty"):
        text = SPEC.replace("ktc_rel_std = 0.15", "").replace("krc_rel_std = 0.15", "")
        parse_spec(tomllib.loads(text), "robust.toml", text)
