"""Example spindles.

:func:`seed_spindle` is modelled on the spindle of Cao & Altintas (2004), Fig. 1-2: CAT40
interface, 15 kW belt drive, 15,000 rev/min, two FAG XCS71914E in tandem at the front and three
XCS71911E in tandem at the rear whose outer rings sit in a sleeve that slides axially in the
housing under a hydraulic preload, pulley as a rigid disk, hung free-free on elastic strings for
the tap tests.

The paper gives no dimensions. Every dimension below is OUR CHOICE for a realistic spindle of
that class (bearing seats from the bearing bores and outer diameters of the FAG catalogue:
XCS71914E 70 x 100 x 16 mm, XCS71911E 55 x 80 x 13 mm; a CAT40 nose; a 160 mm cartridge
housing), not the seed's:

=====================  ============================================================
shaft (x from nose)    0-25 mm: nose flange d 110 mm; 25-100 mm: front bearing seat
                       d 70 mm; 100-360 mm: body d 78 mm; 360-440 mm: rear bearing seat
                       d 55 mm; 440-590 mm: pulley journal d 45 mm; drawbar bore 28 mm
                       (the first 68.25 mm carry the CAT40 7/24 taper bore)
front bearings         XCS71914E at x = 40 and 56 mm, tandem, carrying thrust into the
                       spindle (+x)
rear bearings          XCS71911E at x = 372.5, 385.5, 398.5 mm, tandem, opposed to the
                       front set, outer rings in the sleeve
sleeve                 x = 358-412 mm, d 108/80 mm, guided radially at both ends
                       (1e9 N/m each), axially free: hydraulic preload
housing                x = 26-460 mm, d 160 mm; bores 100 mm (front seat), 120 mm
                       (middle), 110 mm (sleeve bore)
pulley                 steel annulus d 100/45 mm x 35 mm at x = 550 mm (1.7 kg;
                       rim speed 79 m/s at 15,000 rev/min)
drawbar parts          collet 0.35 kg at x = 85 mm, disk-spring pack 0.9 kg at x = 230 mm,
                       rod end 0.35 kg at x = 520 mm (rigid disks; the drawbar rod is
                       not a load path)
mounting               free-free on soft supports (2e4 N/m) at the housing ends
tool                   CAT40 shrink-fit chuck for 20 mm shanks (tooling.shrink_fit_holder),
                       20 mm 4-flute carbide end mill, 104 mm long, 38 mm flutes,
                       60 mm stick-out
damping                the seed's modal damping: 6 % mode 1, 1.5 % mode 4, 3 % others
mesh                   Timoshenko elements of at most 15 mm (500 DOFs with the tool; the
                       first ten lateral frequencies change by < 0.02 % at 12 or 20 mm)
=====================  ============================================================
"""

from __future__ import annotations

import tooling
from spindle_dyn.bearings.catalog import bearing_catalog
from spindle_dyn.rotor.disk import Disk
from spindle_dyn.rotor.material import Material
from spindle_dyn.spindle.description import (SEED_DAMPING, MountedSet, Sleeve, SoftSupports, Spindle,
                                             SpringPreload)

__all__ = ["seed_spindle", "seed_tool"]


def _seed_bearings():
    """XCS71914E and XCS71911E from the bearing catalogue (issue 3)."""
    return bearing_catalog["XCS71914E"], bearing_catalog["XCS71911E"]


def seed_tool(stick_out: float = 0.060, diameter: float = 0.020):
    """The example tool: a CAT40 shrink-fit chuck with a 4-flute carbide end mill.

    Parameters
    ----------
    stick_out : float
        Tool length out of the holder (m).
    diameter : float
        End-mill diameter (m), a shank size of the shrink-fit table (20 mm default).

    Returns
    -------
    tooling.ToolAssembly
    """

    holder = tooling.shrink_fit_holder("CAT40", diameter)
    cutter = tooling.EndMill(diameter=diameter, flutes=4, helix_deg=30.0,
                             flute_length=1.9 * diameter, name=f"{diameter * 1e3:g} mm end mill")
    tool = tooling.Tool(cutter=cutter, overall_length=5.2 * diameter)
    return tooling.ToolAssembly(holder=holder, tool=tool, stick_out=stick_out)


def seed_spindle(*, tool: bool = True, preload_stiffness: float = 0.0, mounting=None,
                 bearings=None, damping=None) -> Spindle:
    """A spindle modelled on Cao & Altintas (2004): see the module docstring for dimensions.

    Parameters
    ----------
    tool : bool
        Fit the example holder and end mill (:func:`seed_tool`); False for the bare spindle
        (the seed's tap tests were on the spindle nose without a tool).
    preload_stiffness : float
        Axial rate of the preload spring (N/m); 0 (default) is the seed's hydraulic preload.
    mounting : SoftSupports or FlangeMount, optional
        Default: free-free on soft supports, as in the seed's tests.
    bearings : tuple of two AngularContactBearing, optional
        (front, rear); default ``bearing_catalog["XCS71914E"]``, ``["XCS71911E"]``.
    damping : float or dict, optional
        Modal damping; default the seed's {1: 0.06, 4: 0.015, "other": 0.03}.

    Returns
    -------
    Spindle

    Examples
    --------
    >>> import spindle_dyn as sd
    >>> sp = sd.examples.seed_spindle()
    >>> round(sp.tip_x, 4)
    -0.1362
    """

    if bearings is None:
        front, rear = _seed_bearings()
    else:
        front, rear = bearings
    steel = Material(E=211e9, nu=0.3, rho=7810.0, name="steel")
    bore = 0.028
    shaft = ((0.025, 0.110, bore), (0.075, 0.070, bore), (0.260, 0.078, bore),
             (0.080, 0.055, bore), (0.150, 0.045, bore))
    housing = ((0.074, 0.160, 0.100), (0.250, 0.160, 0.120), (0.110, 0.160, 0.110))
    sleeve = Sleeve(x_start=0.358, sections=((0.054, 0.108, 0.080),), links=(0.360, 0.410),
                    radial_stiffness=1e9, material=steel)
    sets = (MountedSet(front, positions=(0.040, 0.056), direction=+1, outer="housing",
                       width=0.016, name="front"),
            MountedSet(rear, positions=(0.3725, 0.3855, 0.3985), direction=-1, outer="sleeve",
                       width=0.013, name="rear"))
    disks = (Disk.from_geometry(x=0.550, d_out=0.100, d_in=0.045, thickness=0.035,
                                   material=steel, name="pulley"),
             Disk(x=0.085, mass=0.35, Id=2.0e-4, Ip=4.0e-5, name="drawbar collet"),
             Disk(x=0.230, mass=0.90, Id=8.0e-4, Ip=2.0e-4, name="disk-spring pack"),
             Disk(x=0.520, mass=0.35, Id=2.0e-4, Ip=4.0e-5, name="drawbar rod end"))
    return Spindle(
        shaft=shaft, housing=housing, bearing_sets=sets, housing_start=0.026, sleeve=sleeve,
        preload=SpringPreload(stiffness=preload_stiffness),
        mounting=mounting if mounting is not None else SoftSupports(),
        disks=disks, interface="CAT40", tool=seed_tool() if tool else None,
        shaft_material=steel, housing_material=steel, max_rpm=15000.0, max_element_length=0.015,
        damping=dict(SEED_DAMPING) if damping is None else damping,
        points={"pulley": ("shaft", 0.550)},
        name="seed-like CAT40 spindle (after Cao & Altintas 2004)",
        description=__doc__)
