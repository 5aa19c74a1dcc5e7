#!/usr/bin/env python
"""A custom head-on collision of two unequal drops of the paper's model, run and analysed.

    python examples/two_drop_collision.py [OUTPUT_DIR]

Two drops of 12 and 8 um, their surfaces 1 um apart, closing at 20 m/s with the centre of mass
at rest; about 4,000 particles; 0.3 us.  Prints the regime and writes the run folder.
"""
import logging
import sys

from lammps_drops import Drop, Numerics, RunControl, Scenario, run

logging.basicConfig(level=logging.INFO, format="%(levelname)s %(name)s: %(message)s")
out = sys.argv[1] if len(sys.argv) > 1 else "runs/example-two-drops"

d_big, d_small, gap_um, closing_mps = 12.0, 8.0, 1.0, 20.0
# velocities inversely proportional to the masses: the centre of mass stays at rest
m_big, m_small = d_big**3, d_small**3
v_big = closing_mps * m_small / (m_big + m_small)
x_big = -(d_big / 2 + gap_um / 2)
x_small = d_small / 2 + gap_um / 2
scenario = Scenario(
    name="two-drops",
    drops=(Drop(centre_um=(x_big, 0.0, 0.0), diameter_um=d_big, velocity_mps=(v_big, 0.0, 0.0)),
           Drop(centre_um=(x_small, 0.0, 0.0), diameter_um=d_small, velocity_mps=(v_big - closing_mps, 0.0, 0.0))),
    numerics=Numerics(particles=4000),
    run=RunControl(end_time_us=0.3),
)
r = run(scenario, out, force=True, progress=False)
summary = r.analyze(figures=True)
print(f"{r.path}: {summary['regime']} ({summary['regime_reason']}); fragments {summary['fragments']}")
