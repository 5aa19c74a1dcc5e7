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

from .errors import ScenarioError
from .geometry import three_drop_layout
from .scenario import Drop, Material, Numerics, RunControl, Scenario

DIAMETERS_UM = (10.0, 16.0, 30.0)
PAPER_PARTICLES = 26_656
GAP_UM = 1.0

#: name -> (V_col in m/s, end time in us (paper's last reported time), one line)
PAPER_CASES = {
    "flocculation": (0.5, 3.2, "V_col = 0.5 m/s: flat contact at 2.0e-3 ms, a floc by 3.2e-3 ms (paper Figs. 5-6)"),
    "coalescence": (15.0, 0.27, "V_col = 15 m/s: flat contact 1.3e-4 ms, bridge 1.8e-4 ms, permanent coalescence (Figs. 1-2)"),
    "fragmentation": (30.0, 0.26, "V_col = 30 m/s: ligaments and satellite droplets, stopped at 2.6e-4 ms (Figs. 3-4)"),
}


def paper_case(name: str, speed_mps: float, end_time_us: float, description: str = "",
               particles: int = PAPER_PARTICLES, gap_um: float = GAP_UM) -> Scenario:
    centres = three_drop_layout(DIAMETERS_UM, gap_um)
    drops = tuple(Drop(centre_um=tuple(float(v) for v in c), diameter_um=d,
                       towards_um=(0.0, 0.0, 0.0), speed_mps=speed_mps)
                  for c, d in zip(centres, DIAMETERS_UM))
    return Scenario(name=name, description=description, drops=drops, material=Material(eos="paper"),
                    numerics=Numerics(particles=particles), run=RunControl(end_time_us=end_time_us))


def preset(name: str) -> Scenario:
    """A preset scenario by name; ScenarioError lists the names if unknown."""
    try:
        speed, end, text = PAPER_CASES[name]
    except KeyError:
        raise ScenarioError(f"unknown preset {name!r}; allowed: {', '.join(PAPER_CASES)}") from None
    return paper_case(name, speed, end, text)


def preset_names() -> tuple[str, ...]:
    return tuple(PAPER_CASES)
