"""Virtual cutting on the spindle (issue 22): stability.simulate_spindle and the spindle stepper.

Checks against independent references:
- small loads: the nonlinear spindle equals the linearised spindle (same basis and integrator,
  bearings replaced by their tangent at the operating point) to 1e-3;
- the linear integrator equals the exact (matrix-exponential, first-order-hold) solution of the
  same reduced model under a prescribed force;
- constant force: the quasi-static Newmark step gives the bearing loads of the full nonlinear
  statics, ``operating_point(loads=...)``;
- equilibrium and energy balance per step at a tight Newton tolerance;
- chatter verdicts at 0.5x and 2x the depth of the speed-dependent lobes of the same spindle
  (the tool-point modal model of the same operating point, semi-discretization).
"""

import dataclasses
import warnings

import numpy as np
import pytest
import scipy.linalg as sla

import stability
import tooling
from chatterkit.errors import ChatterkitWarning, InputError
from spindle_dyn.spindle.description import FlangeMount
from spindle_dyn.spindle.examples import seed_spindle
from spindle_dyn.spindle.forced_response import SpindleStepper
from stability._cut_force_kernels import cut_force, cut_force_numpy
from stability.simulate import _setup
from spec_helpers import modal_spec

RPM = 12000.0
#: steps per tooth: 10 per period of the highest tool-point mode (2690 Hz at 12000 rpm)
STEPS = 34


@pytest.fixture(scope="module")
def spindle():
    return seed_spindle()


@pytest.fixture(scope="module")
def op12(spindle):
    return spindle.operating_point(rpm=RPM, preload=900.0)


@pytest.fixture(scope="module")
def cut():
    return stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=4),
                         coefficients=tooling.CuttingCoefficients(ktc=6e8, krc=2e8),
                         radial_immersion=0.5, direction="down")


def _quiet(fun, *args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ChatterkitWarning)
        return fun(*args, **kwargs)


def test_small_loads_equal_the_linearised_spindle(op12, cut):
    kw = dict(revolutions=2, steps_per_tooth=STEPS)
    nl = _quiet(stability.simulate_spindle, op12, cut, RPM, 5e-4, 2e-6, **kw)
    li = _quiet(stability.simulate_spindle, op12, cut, RPM, 5e-4, 2e-6, bearings="linear", **kw)
    x_nl, x_li = nl.tool_tip_displacement, li.tool_tip_displacement
    assert x_nl.shape == (2 * 4 * STEPS, 2)
    scale = np.abs(x_li).max()
    assert scale > 1e-9                       # the cut does move the tool
    assert np.abs(x_nl - x_li).max() <= 1e-3 * scale
    assert np.abs(nl.forces - li.forces).max() <= 1e-3 * np.abs(li.forces).max()
    # ring loads: the linearised ones are the static loads plus tangent x ring displacement
    dr = np.abs(nl.ring_loads - li.ring_loads).max()
    assert dr <= 1e-3 * np.abs(li.ring_loads - li.ring_loads[0]).max() + 1e-9 * np.abs(li.ring_loads).max()
    # contract of the result
    peaks = nl.bearing_peaks
    assert list(peaks["bearing"]) == ["front-1", "front-2", "rear-1", "rear-2", "rear-3"]
    assert (peaks["max_ball_load_n"] >= peaks["static_max_ball_load_n"] - 1e-9).all()
    assert (peaks["max_contact_pressure_pa"] >= peaks["static_contact_pressure_pa"] * (1 - 1e-9)).all()
    assert not nl.chatter and nl.lift_off.empty
    frame = nl.to_frame()
    assert {"time", "fx", "x", "y", "front-1_axial", "rear-3_q_max"} <= set(frame.columns)
    assert len(frame) == x_nl.shape[0]
    import matplotlib.pyplot as plt

    assert len(nl.plot()) >= 10 and len(li.plot()) >= 10
    plt.close("all")
    s = nl.summary()
    assert s["critical_bearing"] in peaks["bearing"].tolist() and 0 < s["pressure_ratio"] < 1


def test_linear_integrator_matches_the_exact_solution(op12):
    """Newmark average acceleration vs the first-order-hold exponential integrator of the same
    reduced model (an independent integration), for a smooth 2-ms force pulse at the tool tip."""
    dt = 2e-6
    st = _quiet(SpindleStepper, op12, dt, linear=True)
    n = 2000
    t = np.arange(n) * dt
    pulse = lambda time: 100.0 * np.sin(np.pi * np.clip(time / 2e-3, 0, 1)) ** 2  # noqa: E731
    f = np.zeros((n, 3))
    f[:, 1] = pulse(t)
    f[:, 2] = 0.5 * pulse(t)
    st.start(f[0])
    u = np.zeros((n, 3))
    for k in range(1, n):
        u[k] = st.step(lambda _u, fk=f[k]: (fk, np.zeros((3, 3))))
    # exact: x' = A x + B f(t) with f linear between samples (first-order hold)
    m = st.n
    Minv = np.linalg.inv(st.Mr)
    A = np.zeros((2 * m, 2 * m))
    A[:m, m:] = np.eye(m)
    A[m:, :m] = -Minv @ (st.Kr_lin + st.KB0)
    A[m:, m:] = -Minv @ st.Dr
    B = np.zeros((2 * m, 3))
    B[m:] = Minv @ st.P.T
    big = np.zeros((2 * m + 6, 2 * m + 6))
    big[:2 * m, :2 * m] = A * dt
    big[:2 * m, 2 * m:2 * m + 3] = B * dt
    big[2 * m:2 * m + 3, 2 * m + 3:] = np.eye(3)
    E = sla.expm(big)
    Phi, G1, G2 = E[:2 * m, :2 * m], E[:2 * m, 2 * m:2 * m + 3], E[:2 * m, 2 * m + 3:]
    x = np.zeros(2 * m)
    ref = np.zeros((n, 3))
    for k in range(1, n):
        x = Phi @ x + G1 @ f[k - 1] + G2 @ (f[k] - f[k - 1])
        ref[k] = st.P @ x[:m]
    scale = np.abs(ref[:, 1:]).max()
    assert scale > 1e-7
    assert np.abs(u[:, 1:] - ref[:, 1:]).max() <= 1e-3 * scale


@pytest.mark.parametrize("rpm", [0.0, RPM])
def test_constant_force_static_limit_equals_operating_point(spindle, rpm):
    """A constant tool-tip force, one Newmark step of 100 s from rest (inertia and damping
    vanish): the ring loads of every bearing equal the full nonlinear statics with that load.
    The spindle is flange-mounted, as in the machine (on the tap-test rig's soft supports a
    400 N load swings the whole spindle by 40 mm, a state no cut sees)."""
    mounted = dataclasses.replace(spindle, mounting=FlangeMount(
        positions=(0.03, 0.40), radial_stiffness=5e8, axial_stiffness=5e8, tilt_stiffness=1e6))
    force = np.array([-150.0, 400.0, -250.0])         # N, spindle axes (x axial)
    op0 = mounted.operating_point(rpm=rpm, preload=900.0)
    loaded = mounted.operating_point(rpm=rpm, preload=900.0, loads={"tool_tip": tuple(force)})
    st = SpindleStepper(op0, 100.0)
    st.start(np.zeros(3))
    u = st.step(lambda _u: (force, np.zeros((3, 3))))
    ref = np.array([s.loads for s in loaded.states])
    got = np.array([r[:5] for r in st.ring_forces])
    assert np.abs(got - ref).max() <= 1e-4 * np.abs(ref).max()
    tip = loaded.model.point_dofs("tool_tip")[:3]
    d_ref = loaded.q[tip] - op0.q[tip]
    assert np.abs(u - d_ref).max() <= 1e-4 * np.abs(d_ref).max()
    # the static solve on the same basis agrees too
    st2 = SpindleStepper(op0, 1e-5)
    st2.static(force)
    got2 = np.array([r[:5] for r in st2.ring_forces])
    assert np.abs(got2 - ref).max() <= 1e-4 * np.abs(ref).max()


def test_equilibrium_and_energy_per_step(op12, cut):
    res = _quiet(stability.simulate_spindle, op12, cut, RPM, 3e-3, 1e-4, revolutions=1,
                 steps_per_tooth=STEPS, tol=1e-10)
    assert res.residual[1:].max() <= 1e-6
    assert res.energy_error[1:].max() <= 1e-6
    assert res.iterations[1:].min() >= 1
    # the ball loads grow with the cut and stay consistent with the ring loads' sign
    assert (res.bearing_peaks["max_ball_load_n"] > res.static_max_ball_load).all()


def test_chatter_verdicts_agree_with_the_lobes_away_from_the_boundary(op12, cut):
    modal, _ = op12.linear().tool_modal_model("tool_tip", n_pairs=3)
    a_lim = stability.critical_depth(modal, cut, RPM)
    # semi-discretization on the same operating point's tool-point modes: 8.3 mm (this repo,
    # not a published number; the verdicts below are judged at half and twice it)
    assert 5e-3 < a_lim < 12e-3
    # a light feed keeps the bearings near their static tangent, the state the lobes linearise
    # about (at 0.1 mm per tooth and twice the depth the ball loads reach 1.5 kN and the
    # stiffened bearings move the boundary)
    kw = dict(revolutions=10, steps_per_tooth=STEPS)
    low = _quiet(stability.simulate_spindle, op12, cut, RPM, 0.5 * a_lim, 2e-5, **kw)
    high = _quiet(stability.simulate_spindle, op12, cut, RPM, 2.0 * a_lim, 2e-5, **kw)
    assert not low.chatter
    assert high.chatter
    assert high.displacement_peak_to_peak.max() > 3 * low.displacement_peak_to_peak.max()
    # heavy chatter loads the bearings far beyond the stable cut
    assert high.max_ball_load.max() > low.max_ball_load.max()


def test_cut_force_kernel_matches_numpy_twin_and_finite_differences(cut):
    model = stability.ModalModel.uncoupled(x=[(900.0, 0.02, 2e7)], y=[(1100.0, 0.03, 3e7)])
    s = _setup(model, cut, 12000.0, 3e-3, 1e-4, 2, 32, np.array([5e-6, 0, -3e-6, 0]), 6, None,
               None)
    surface = s.surface0.copy()
    args = (s.offsets, s.runout, s.sin_table, s.cos_table, s.active, s.dz, s.coefficients,
            s.feed_per_step, 1e-12)
    for k in (0, 5, 17, 40):
        j1, j2 = np.zeros((3, 2)), np.zeros((3, 2))
        f1 = cut_force(k, 2e-6, -1e-6, *args, surface, j1)
        f2 = cut_force_numpy(k, 2e-6, -1e-6, *args, surface, j2)
        np.testing.assert_allclose(f1, f2, rtol=1e-12, atol=1e-9)
        np.testing.assert_allclose(j1, j2, rtol=1e-12, atol=1e-3)
        h = 1e-9
        for c in range(2):
            dx = (h, 0.0) if c == 0 else (0.0, h)
            fp = cut_force_numpy(k, 2e-6 + dx[0], -1e-6 + dx[1], *args, surface, np.zeros((3, 2)))
            fm = cut_force_numpy(k, 2e-6 - dx[0], -1e-6 - dx[1], *args, surface, np.zeros((3, 2)))
            fd = (np.array(fp) - np.array(fm)) / (2 * h)
            np.testing.assert_allclose(j1[:, c], fd, rtol=1e-5, atol=1e-3 * np.abs(j1).max() + 1e-9)


def test_bad_input_names_the_field(op12, cut):
    with pytest.raises(InputError, match="bearings"):
        stability.simulate_spindle(op12, cut, RPM, 1e-3, 1e-4, bearings="rigid")
    with pytest.raises(InputError, match="rpm"):
        stability.simulate_spindle(op12, cut, 9000.0, 1e-3, 1e-4)
    with pytest.raises(InputError, match="spindle"):
        stability.simulate_spindle("spindle", cut, RPM, 1e-3, 1e-4)
    with pytest.raises(InputError, match="axial_depth"):
        stability.simulate_spindle(op12, cut, RPM, -1e-3, 1e-4)


MODAL_SPEC = modal_spec()


def test_report_spec_keys_and_modal_model_refused():
    import tomllib

    from chatterkit.app.pipeline import run
    from chatterkit.app.spec import SpecError, parse_spec

    spec = parse_spec(tomllib.loads(MODAL_SPEC))
    assert spec["report"] == {"bearing_loads": False, "bearing_load_count": 3,
                              "bearing_load_revolutions": 10}
    on = parse_spec(tomllib.loads(MODAL_SPEC + "[report]\nbearing_loads = true\n"))
    with pytest.raises(SpecError, match="bearing_loads"):
        run(on)
    with pytest.raises(SpecError, match="bearing_load_count"):
        parse_spec(tomllib.loads(MODAL_SPEC + "[report]\nbearing_load_count = 0\n"))


def test_bearing_loads_in_cut_and_report_section(op12, cut, tmp_path):
    """The pipeline's step on a stand-in analysis (one recommendation at the operating point's
    speed), and the report section it feeds, with a bearing over its limit flagged."""
    from types import SimpleNamespace

    from chatterkit.app.pipeline import bearing_loads_in_cut

    c = cut
    rec = SimpleNamespace(rows=[{"rpm": RPM, "axial_depth": 2e-3, "radial_depth": c.radial_depth}])
    spec = {"report": {"bearing_loads": True, "bearing_load_count": 3, "bearing_load_revolutions": 1},
            "operation": {"feed_per_tooth": 1e-4}, "spindle": {"preload": 900.0}}
    analysis = SimpleNamespace(recommendation=rec, spec=spec, cuts=[c], spindle=op12)
    df = bearing_loads_in_cut(analysis)
    assert len(df) == 5 and set(df["rank"]) == {1}
    assert (df["max_ball_load_n"] > df["static_max_ball_load_n"]).all()
    assert (df["pressure_ratio"] < 1.0).all()
    over = df.copy()
    over.loc[0, "max_contact_pressure_pa"] = 5.0e9
    over.loc[0, "pressure_ratio"] = 5.0e9 / over.loc[0, "contact_pressure_limit_pa"]
    files = stability.report(tmp_path / "r.html", bearing_loads=over)
    html = (tmp_path / "r.html").read_text()
    assert "Bearing loads in the cut</h2>" in html
    assert html.count("OVER THE LIMIT") == 1 and "1 bearing row(s) exceed the limit" in html
    assert "Bearing loads in the cut" in files.sections
