"""Natural frequencies of rotors against published and closed-form references."""

import numpy as np
import pytest

import spindle_dyn as sd
from chatterkit.errors import InputError

# Friswell, Penny, Garvey & Lees (2010), Dynamics of Rotating Machines, Example 5.9.1:
# solid steel shaft 1.5 m x 50 mm, E = 211 GPa, G = 81.2 GPa, rho = 7810 kg/m^3, 6 equal
# Timoshenko elements, disks at 0.5 m and 1.0 m, bearings 1 MN/m at both ends.
FRISWELL_STEEL = sd.Material.from_moduli(E=211e9, G=81.2e9, rho=7810.0)
FRISWELL_0RPM = [86.66, 86.66, 274.31, 274.31, 716.78, 716.78]          # rad/s
FRISWELL_4000RPM = [85.39, 87.80, 251.78, 294.71, 600.18, 827.08]       # rad/s


def friswell_rotor(n_elements=6, **kw):
    shaft = sd.Shaft(sections=[(1.5, 0.05, 0.0)], material=FRISWELL_STEEL,
                     max_element_length=1.5 / n_elements)
    disks = [sd.Disk(x=0.5, mass=32.58973, Id=0.178089, Ip=0.329564),
             sd.Disk(x=1.0, mass=51.52526, Id=0.423581, Ip=0.805082)]
    bearings = [sd.LinearBearing(x=0.0, kyy=1e6, kzz=1e6), sd.LinearBearing(x=1.5, kyy=1e6, kzz=1e6)]
    kw = {"gyroscopic": True, "centrifugal": False, **kw}
    return sd.Rotor(shaft, disks=disks, bearings=bearings, **kw)


def test_friswell_example_5_9_1():
    rotor = friswell_rotor()
    assert rotor.assembly.meshes[0].mesh.n_elements == 6
    m0 = rotor.modes(rpm=0.0, n=6, kind="lateral")
    m4 = rotor.modes(rpm=4000.0, n=6, kind="lateral")
    assert m0.omega == pytest.approx(FRISWELL_0RPM, rel=5e-4)
    assert m4.omega == pytest.approx(FRISWELL_4000RPM, rel=5e-4)
    assert list(m0.whirl) == ["planar"] * 6
    assert list(m4.whirl) == ["backward", "forward"] * 3
    assert np.all(np.diff(m4.freq_hz) > 0)
    assert m0.n_rigid == 1          # free axial translation (no axial bearing stiffness)


def test_regression_pin_friswell_48_elements():
    # our own numbers (regression pin, rtol 1e-8) with a 40-mode basis, and the default basis
    # against the converged complete-basis values (85.38937095, ..., 826.65895295 rad/s)
    rotor = friswell_rotor(48)
    red = rotor.modes(rpm=4000.0, n=8, n_basis=40)
    assert red.omega == pytest.approx([85.389371, 87.79575762, 251.78053839, 294.70586942,
                                       600.08177844, 826.65898321, 1038.40745157, 1087.37477788], rel=1e-8)
    default = rotor.modes(rpm=4000.0, n=6)
    assert default.omega == pytest.approx([85.38937095, 87.79575757, 251.78053731, 294.70586813,
                                           600.08175841, 826.65895295], rel=2e-7)


def test_reduced_basis_matches_complete_basis():
    rotor = friswell_rotor(24)
    full = rotor.modes(rpm=4000.0, n=8, n_basis=rotor.n_dof)
    red = rotor.modes(rpm=4000.0, n=8, n_basis=40)
    assert red.freq_hz == pytest.approx(full.freq_hz, rel=1e-6)


def test_whirl_trends_with_speed():
    rotor = friswell_rotor()
    lo = rotor.modes(rpm=1000.0, n=6, kind="lateral")
    hi = rotor.modes(rpm=8000.0, n=6, kind="lateral")
    for k in range(0, 6, 2):
        assert lo.whirl[k] == hi.whirl[k] == "backward"
        assert lo.whirl[k + 1] == hi.whirl[k + 1] == "forward"
        assert hi.freq_hz[k] < lo.freq_hz[k]
        assert hi.freq_hz[k + 1] > lo.freq_hz[k + 1]


def test_free_free_shaft_has_five_rigid_body_modes():
    shaft = sd.Shaft(sections=[(0.6, 0.06, 0.02)], material=FRISWELL_STEEL, max_element_length=0.05)
    rotor = sd.Rotor(shaft)
    m = rotor.modes(rpm=0.0, n=4)
    assert m.n_rigid == 5
    # every other eigenvalue is elastic: n_dof - 5 modes available, and no more
    rotor.modes(rpm=0.0, n=rotor.n_dof - 5, n_basis=rotor.n_dof)
    with pytest.raises(InputError) as info:
        rotor.modes(rpm=0.0, n=rotor.n_dof - 4, n_basis=rotor.n_dof)
    assert info.value.field == "n"


def test_two_beams_match_grounded_bearings():
    """Shaft on bearings to a very stiff grounded housing equals bearings to ground."""
    steel = sd.Material(E=211e9, nu=0.3, rho=7810.0)
    shaft = sd.Shaft([(0.4, 0.06, 0.03)], steel, max_element_length=0.05)
    housing = sd.Shaft([(0.3, 0.2, 0.12)], steel, max_element_length=0.1, x0=0.05, name="housing")
    k = 2e8
    grounded = sd.Rotor(shaft, bearings=[sd.LinearBearing(x=0.05, kyy=k, kzz=k, kxx=k),
                                         sd.LinearBearing(x=0.35, kyy=k, kzz=k)])
    two = sd.Rotor([shaft, housing], bearings=[
        sd.LinearBearing(x=0.05, kyy=k, kzz=k, kxx=k, to_beam="housing"),
        sd.LinearBearing(x=0.35, kyy=k, kzz=k, to_beam="housing"),
        sd.LinearBearing(x=0.05, kyy=1e16, kzz=1e16, kxx=1e16, k_tilt=1e14, beam="housing"),
        sd.LinearBearing(x=0.35, kyy=1e16, kzz=1e16, kxx=1e16, k_tilt=1e14, beam="housing")])
    a = grounded.modes(rpm=12000.0, n=6, kind="lateral")
    b = two.modes(rpm=12000.0, n=6, kind="lateral")
    assert b.freq_hz == pytest.approx(a.freq_hz, rel=1e-5)
    assert list(a.whirl) == list(b.whirl)
    # DOF lookup by (beam, x)
    asm = two.assembly
    assert asm.locate(asm.dof("housing", 0.35, "theta_z")) == ("housing", 0.35, "theta_z")
    assert asm.node_x("housing")[0] == pytest.approx(0.05)


def test_scatter_coupling_equals_bearing():
    """A 10 x 10 coupling added to the SystemMatrices acts like a beam-to-beam bearing."""
    steel = sd.Material(E=211e9, nu=0.3, rho=7810.0)
    shaft = sd.Shaft([(0.4, 0.05, 0.0)], steel, max_element_length=0.1)
    sleeve = sd.Shaft([(0.1, 0.12, 0.06)], steel, x0=0.3, name="sleeve")
    ground = [sd.LinearBearing(x=0.0, kyy=1e8, kzz=1e8, kxx=1e8),
              sd.LinearBearing(x=0.3, kyy=1e9, kzz=1e9, kxx=1e9, beam="sleeve")]
    Kb = np.diag([3e7, 2e8, 1.5e8, 1e4, 1e4])
    Kb[1, 2], Kb[2, 1] = 1e7, -1e7
    link = sd.LinearBearing(x=0.4, kxx=3e7, kyy=2e8, kzz=1.5e8, kyz=1e7, kzy=-1e7, k_tilt=1e4,
                            to_beam="sleeve", to_x=0.4)
    with_link = sd.Rotor([shaft, sleeve], bearings=ground + [link])
    without = sd.Rotor([shaft, sleeve], bearings=ground)
    asm = without.assembly
    extra = asm.scatter(asm.node(0, 0.4), asm.node("sleeve", 0.4), np.block([[Kb, -Kb], [-Kb, Kb]]))
    s1 = with_link.matrices(6000.0)
    s2 = without.matrices(6000.0).add(K=extra)
    assert abs(s1.K - s2.K).max() == 0.0
    from spindle_dyn.rotor.modal import modes
    assert modes(s2, 6).freq_hz == pytest.approx(with_link.modes(6000.0, 6).freq_hz, rel=1e-12)


def test_stiff_penalty_supports_keep_low_modes_accurate():
    """A clamp of 1e15 N/m on a light one-element model: the dense basis uses a spectral
    transformation, so the low modes keep relative accuracy (plain eigh errs by eps * the largest
    eigenvalue ~ 1e18 here, ~1e-4 on the first mode). Reference: the 1e12 clamp (flexibility ~1e-6)."""
    steel = sd.Material(E=211e9, nu=0.3, rho=7810.0)
    shaft = sd.Shaft([(0.5, 0.03, 0.0)], steel)
    res = []
    for k in (1e12, 1e15):
        clamp = sd.LinearBearing(x=0.0, kyy=k, kzz=k, kxx=k, k_tilt=k)
        res.append(sd.Rotor(shaft, bearings=[clamp], gyroscopic=False).modes(0.0, 4, kind="lateral").omega)
    assert res[1] == pytest.approx(res[0], rel=1e-5)


@pytest.mark.parametrize("k", [1e15, 1e17, 1e18])
def test_very_stiff_clamp_keeps_elastic_modes_and_counts_rigid_ones(k):
    """Rigid-body detection is insensitive to penalty springs (QA gap, notes/qa.md): a 1e17-1e18
    N/m clamp on a light one-element model used to lift the threshold (1e-10 max|diag K| / trace M)
    above the first elastic pair. Reference: the same model with a 1e12 clamp. A pin of stiffness
    k (lateral springs only) leaves exactly 3 rigid-body motions: axial translation and the two
    tilts about the pin."""
    steel = sd.Material(E=211e9, nu=0.3, rho=7810.0)
    shaft = sd.Shaft([(0.5, 0.03, 0.0)], steel, max_element_length=0.1)

    def clamped(kc):
        clamp = sd.LinearBearing(x=0.0, kyy=kc, kzz=kc, kxx=kc, k_tilt=kc)
        return sd.Rotor(shaft, bearings=[clamp], gyroscopic=False).modes(0.0, 4, kind="lateral")

    ref, m = clamped(1e12), clamped(k)
    assert m.n_rigid == 0
    assert m.omega == pytest.approx(ref.omega, rel=1e-5)
    pins = sd.Rotor(shaft, bearings=[sd.LinearBearing(x=0.0, kyy=k, kzz=k)], gyroscopic=False)
    pin_ref = sd.Rotor(shaft, bearings=[sd.LinearBearing(x=0.0, kyy=1e12, kzz=1e12)], gyroscopic=False)
    mp, mr = pins.modes(0.0, 4, kind="lateral"), pin_ref.modes(0.0, 4, kind="lateral")
    assert mp.n_rigid == 3 and mr.n_rigid == 3
    assert mp.omega == pytest.approx(mr.omega, rel=1e-4)
