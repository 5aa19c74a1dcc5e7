"""The paper's three cases (Acevedo-Malave 2013) as ready scenarios.

Three water drops of 10, 16 and 30 um diameter, 26,656 SPH particles in all, each
moving towards the origin at V_col.  The paper does not give the initial
arrangement; ours (see :func:`lammps_drops.geometry.three_drop_layout`): the centres
lie in the plane z = 0 on the corners of the triangle that the mutually touching
drops would form, the origin at its incentre (equidistant from the three contact
points), each drop moved outward along its line to the origin so that the closest
pair of surfaces is ``GAP_UM`` apart.  Moving at one speed towards the origin, the
three pairs then touch at the same instant, as the paper's figures suggest.
GAP_UM = 1.0 um is about one particle spacing (0.858 um): less than the kernel
support, so kernels of neighbouring drops overlap slightly at t = 0, but no two
particles of different drops are closer than a spacing.
"""
from __future__ import annotations

import math

from .eos import make_eos
from .errors import ScenarioError
from .geometry import three_drop_layout
from .scenario import (Collision, Drop, Material, Numerics, RunControl, Scenario, capillary_time_us,
                       reduced_sound_speed_mps)

DIAMETERS_UM = (10.0, 16.0, 30.0)
PAPER_PARTICLES = 26_656
GAP_UM = 1.0

#: name -> (V_col in m/s, end time in us (paper's last reported time), one line)
PAPER_CASES = {
    "flocculation": (0.5, 3.2, "V_col = 0.5 m/s: flat contact at 2.0e-3 ms, a floc by 3.2e-3 ms (paper Figs. 5-6)"),
    "coalescence": (15.0, 0.27, "V_col = 15 m/s: flat contact 1.3e-4 ms, bridge 1.8e-4 ms, permanent coalescence (Figs. 1-2)"),
    "fragmentation": (30.0, 0.26, "V_col = 30 m/s: ligaments and satellite droplets, stopped at 2.6e-4 ms (Figs. 3-4)"),
}


#: physical water at 20 C: viscosity 1.0 mPa s, surface tension 0.072 N/m
WATER_VISCOSITY_MPAS = 1.0
WATER_SURFACE_TENSION_NPM = 0.072
#: the water family runs this long (us): capillary times of these drops are 1-7 us
WATER_END_TIME_US = 4.0
#: the water scheme's numerics (validation/capillary/REPORT.md): the Wendland C2 kernel (the cubic
#: spline pairs particles up at the 113 neighbours of a 3-spacing support: nearest neighbours down to
#: 0.005 spacing in an oscillating drop; Wendland kernels are free of that instability, Dehnen & Aly
#: 2012), its support 3.5 spacings (the CSF curvature needs a wide support: at 3.0 the l = 2 frequency
#: was 6.6 % above Rayleigh's, at 3.5 3.1 %, 16 per diameter), and the Newtonian viscous stress
#: (Morris's form damps an oscillating drop at half Lamb's rate); particle shifting A = 2 (without
#: it, continuity-density SPH pairs particles up at an impact whatever the other terms: head on at
#: We 40, 16 per diameter, 255 of 4218 particles had a neighbour within 0.3 spacings 0.9 us after
#: contact, with or without surface tension, delta-SPH, artificial stress or re-initialisation;
#: none with shifting) and relaxed drop packings (no lattice rows meeting nose to nose on the
#: axis of a head-on collision, no lattice planes to tear along); each curvature source's curvature
#: referred to the surface (numerics.tension_curvature "surface": Laplace +4.3/+2.8/+2.8 % at 10/16/30
#: um and 32 per diameter against +10.0/+8.3/+8.3 % with the level sets' curvature; the l = 2 mode
#: at -1.6 % of Rayleigh's frequency and the exact theory's damping, against +4.1 % and -6.1 %)
WATER_KERNEL = "wendland"
WATER_SUPPORT_SPACINGS = 3.5
WATER_VISCOSITY_FORM = "newtonian"
WATER_SHIFTING = 2.0
WATER_PACKING = "relaxed"
WATER_TENSION_CURVATURE = "surface"
#: a sheet's two faces each their own curvature, a gap's shared (numerics.tension_sheet_faces): across a
#: sheet thinner than the kernel support the faces' opposed normals made a curvature of about 2 /
#: thickness that squeezed the sheet and drained the spreading disc of a head-on collision.  With it
#: the capillary sweep's head-on 10 um drops at 32 per diameter run to the end at We 5, 10, 20 and 60
#: (40 not yet run with it; without it We 60 stopped at the Mach limit), the neck bridges as without
#: it, a resting drop is unchanged; and the collisions study's 300 um drops separate reflexively head on (We 46.7, 16 across), which
#: without it they did not up to We 117 (validation/capillary/REPORT.md, validation/collisions/REPORT.md)
WATER_TENSION_SHEET_FACES = True
WATER_NUMERICS = {"kernel": WATER_KERNEL, "support_spacings": WATER_SUPPORT_SPACINGS, "viscosity_form": WATER_VISCOSITY_FORM,
                  "shifting": WATER_SHIFTING, "packing": WATER_PACKING, "tension_curvature": WATER_TENSION_CURVATURE,
                  "tension_sheet_faces": WATER_TENSION_SHEET_FACES}


def paper_case(name: str, speed_mps: float, end_time_us: float, description: str = "",
               particles: int = PAPER_PARTICLES, gap_um: float = GAP_UM, water: bool = False) -> Scenario:
    """One of the paper's cases: the paper's model, or (``water``) physical water, Tait with a
    reduced sound speed, 1 mPa s and 0.072 N/m (:func:`water_material`)."""
    centres = three_drop_layout(DIAMETERS_UM, gap_um)
    drops = tuple(Drop(centre_um=tuple(float(v) for v in c), diameter_um=d,
                       towards_um=(0.0, 0.0, 0.0), speed_mps=speed_mps)
                  for c, d in zip(centres, DIAMETERS_UM))
    if water:
        return Scenario(name=name, description=description, drops=drops, material=water_material(drops),
                        numerics=Numerics(particles=particles, **WATER_NUMERICS),
                        run=RunControl(end_time_us=end_time_us))
    return Scenario(name=name, description=description, drops=drops, material=Material(eos="paper"),
                    numerics=Numerics(particles=particles), run=RunControl(end_time_us=end_time_us))


def water_sound_speed_mps(drops, sigma_npm: float = WATER_SURFACE_TENSION_NPM) -> float:
    """The reduced sound speed (m/s): MACH_FACTOR times the largest speed the drops will see (their
    relative speeds, the impact, and the capillary speed of the smallest drop), up to 10 m/s."""
    probe = Material(eos="tait", surface_tension_npm=sigma_npm)
    resolved = [d._validate(f"drops[{i}]") for i, d in enumerate(drops)]  # velocities from towards_um
    return reduced_sound_speed_mps(Scenario._largest_speed(resolved, probe)[0])


def water_material(drops) -> Material:
    return Material(eos="tait", viscosity_mpas=WATER_VISCOSITY_MPAS, surface_tension_npm=WATER_SURFACE_TENSION_NPM,
                    sound_speed_mps=water_sound_speed_mps(drops))


#: the binary family (issue 18): water drops of Ashgriz & Poo's (1990) sizes (a few hundred um to
#: 1 mm), 32 particles across the smaller drop, 3 capillary times sqrt(rho d_l^3 / sigma) of the
#: larger drop, whose liquid makes most of the merged drop (at Delta 0.5 eight ninths): three of the
#: smaller drop's are about one of the merged drop's there, which is when a head-on run at We 86.8
#: was pinching off (one main drop at 650 us on 1 rank, two from 643 us on 2 ranks,
#: validation/collisions/REPORT.md): an outcome read then is a coin toss
BINARY_DIAMETER_UM = 300.0
BINARY_PARTICLES_ACROSS = 32
BINARY_CAPILLARY_TIMES = 3.0
BINARY_ALPHA = 0.02
#: the liquid's tension limited to the impact's dynamic pressure rho0 U^2 (numerics.pressure_floor_kpa,
#: eos.TensionLimitedEOS): without it a grazing collision's ligament, stretched thinner than the
#: particles resolve, pulled back at 20 rho0 U^2 and snapped (validation/collisions/REPORT.md)
BINARY_PRESSURE_FLOOR = "auto"


def binary(we: float = 40.0, b: float = 0.0, ratio: float = 1.0, diameter_large_um: float = BINARY_DIAMETER_UM,
           particles_across: float = BINARY_PARTICLES_ACROSS, name: str = "binary") -> Scenario:
    """Two water drops colliding (``collision``: We, B, ratio; centre of mass at rest), the reduced
    sound speed 'auto' (follows We), the water numerics (WATER_NUMERICS: particle shifting 2 and relaxed
    packings among them), artificial viscosity 0.02 (see BINARY_ALPHA), the tension limited to the impact's dynamic
    pressure (BINARY_PRESSURE_FLOOR); the spacing is d_s / ``particles_across``,
    fixed here: after --set collision.ratio, set numerics.spacing_um too to keep it (and
    run.end_time_us, BINARY_CAPILLARY_TIMES capillary times of the larger drop, if that changes)."""
    ds = ratio * diameter_large_um
    t_cap = capillary_time_us(WATER_SURFACE_TENSION_NPM, make_eos("tait").rho0, diameter_large_um)
    return Scenario(
        name=name,
        description=(f"two water drops ({diameter_large_um:g} um, ratio {ratio:g}) at We = {we:g}, B = {b:g}; "
                     f"{particles_across:g} particles across the smaller drop; {BINARY_CAPILLARY_TIMES:g} capillary times"
                     # (equal drops: either's, in words their runs' scenario hashes have always had)
                     + (" of the larger drop" if ratio != 1 else "")),
        collision=Collision(diameter_large_um=diameter_large_um, ratio=ratio, we=we, b=b),
        material=Material(eos="tait", viscosity_mpas=WATER_VISCOSITY_MPAS, surface_tension_npm=WATER_SURFACE_TENSION_NPM,
                          sound_speed_mps="auto"),
        # at 300 um Monaghan's viscosity at alpha 0.1 would be 5.6 mPa s (32 across), 5.6 x water's: alpha 0.02
        # (1.1 mPa s) with particle shifting against the tearing (validation/capillary, issue 17)
        numerics=Numerics(spacing_um=ds / particles_across, alpha=BINARY_ALPHA, pressure_floor_kpa=BINARY_PRESSURE_FLOOR,
                          **WATER_NUMERICS),
        run=RunControl(end_time_us=BINARY_CAPILLARY_TIMES * t_cap))


def preset(name: str) -> Scenario:
    """A preset scenario by name; ScenarioError lists the names if unknown.

    The paper's model: "coalescence", "fragmentation", "flocculation".  The same drops and
    speeds as physical water: "water-coalescence", "water-fragmentation", "water-flocculation".
    A binary water-drop collision by We, B and the size ratio: "binary" (:func:`binary`)."""
    if name == "binary":
        return binary()
    water = name.startswith("water-")
    try:
        speed, end, text = PAPER_CASES[name.removeprefix("water-")]
    except KeyError:
        raise ScenarioError(f"unknown preset {name!r}; allowed: {', '.join(preset_names())}") from None
    if water:
        text = (f"physical water ({WATER_VISCOSITY_MPAS:g} mPa s, {WATER_SURFACE_TENSION_NPM:g} N/m, reduced sound "
                f"speed), V_col = {speed:g} m/s, the paper's drops; to {WATER_END_TIME_US:g} us")
        return paper_case(name, speed, WATER_END_TIME_US, text, water=True)
    return paper_case(name, speed, end, text)


def preset_names() -> tuple[str, ...]:
    return tuple(PAPER_CASES) + tuple(f"water-{n}" for n in PAPER_CASES) + ("binary",)
