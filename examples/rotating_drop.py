#!/usr/bin/env python
"""A spinning water drop, given its rotation as a Python velocity field.

    python examples/rotating_drop.py [OUTPUT_DIR]

A 10 um water drop (surface tension 0.072 N/m, 1 mPa s) spinning at 1 rad/us about z; the field
is a callable of the positions relative to the centre (um) returning m/s.  `generate` evaluates
it and stores it in the run folder (velocity_field.0.npy, referred to by scenario.toml with its
SHA-256), so the folder reruns with `lmp -in in.lammps` and resumes like any other.

Prints the drop's angular momentum about z at the start and the end.  A rigid rotation has no
viscous stress, yet it loses about 7.6 % of L_z in 0.5 us here: Morris's viscous term acts
along v_ij, not r_ij, and at the free surface its one-sided sum does not vanish for a rigid
rotation (with the viscosity off, L_z changes by 0.07 %, from the per-particle surface force).
"""
import logging
import sys

import numpy as np

from lammps_drops import Drop, Material, Numerics, RunControl, Scenario, run

logging.basicConfig(level=logging.INFO, format="%(levelname)s %(name)s: %(message)s")
out = sys.argv[1] if len(sys.argv) > 1 else "runs/example-rotating-drop"
OMEGA = 1.0  # rad/us about z


def spin(rel_um):
    return np.cross([0.0, 0.0, OMEGA], rel_um)  # rad/us x um = m/s


scenario = Scenario(
    name="rotating-drop",
    drops=(Drop(centre_um=(0.0, 0.0, 0.0), diameter_um=10.0, velocity_field=spin),),
    material=Material(eos="tait", viscosity_mpas=1.0, surface_tension_npm=0.072, sound_speed_mps=60.0),
    numerics=Numerics(particles=2000, support_spacings=3.0),
    run=RunControl(end_time_us=0.5),
)
r = run(scenario, out, force=True, progress=False)
u = r.universe()
for frame in (0, -1):
    ts = u.trajectory[frame]  # MDAnalysis moves one Timestep: read it before the next seek
    x, v = ts.positions.astype(float), ts.velocities.astype(float)
    lz = float(np.sum(x[:, 0] * v[:, 1] - x[:, 1] * v[:, 0]))  # per unit particle mass (um m/s)
    print(f"t = {ts.time:.3g} us: L_z / m = {lz:.6g} um m/s")
print(f"{r.path}: the field is stored as {r.scenario.drops[0].velocity_field.file}")
