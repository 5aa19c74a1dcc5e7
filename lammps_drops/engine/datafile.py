"""ParticleSet -> LAMMPS data file for ``atom_style sph`` with the drop index as molecule id.

Columns of the Atoms section (atom_style sph): id type rho esph cv x y z, with esph the
internal energy per particle (pg um^2/us^2) = mass * specific energy; the Molecules
section (read through ``fix property/atom mol``) holds drop index + 1.
"""
from __future__ import annotations

import io

import numpy as np

from ..geometry import ParticleSet, box_bounds
from ..io import atomic_write_text


def write_data_file(path, particles: ParticleSet, margin_um: float, title: str = "lammps-drops") -> None:
    n = len(particles)
    box = box_bounds(particles.x_um, margin_um)
    out = io.StringIO()
    out.write(f"{title}\n\n{n} atoms\n1 atom types\n\n")
    for k, ax in enumerate("xyz"):
        out.write(f"{float(box[k, 0])!r} {float(box[k, 1])!r} {ax}lo {ax}hi\n")
    out.write(f"\nMasses\n\n1 {float(particles.mass_pg)!r}\n\nAtoms # sph\n\n")
    ids = np.arange(1, n + 1)
    esph = particles.e * particles.mass_pg
    cv = np.ones(n)
    table = np.column_stack([particles.rho, esph, cv, particles.x_um])
    for i, row in zip(ids, table):
        out.write(f"{i} 1 " + " ".join(repr(float(v)) for v in row) + "\n")
    out.write("\nVelocities\n\n")
    for i, row in zip(ids, particles.v_mps):
        out.write(f"{i} " + " ".join(repr(float(v)) for v in row) + "\n")
    out.write("\nMolecules\n\n")
    for i, m in zip(ids, particles.drop + 1):
        out.write(f"{i} {m}\n")
    atomic_write_text(path, out.getvalue())


def system_commands(datafile, comm_tiled: bool = False) -> str:
    """LAMMPS commands that set up the system of a data file written here (units micro,
    atom_style sph, boundary m m m, newton on, drop index as molecule id): the preamble of
    the cross-validation, benchmark and test decks (the run folder's deck has its own, from
    templates/)."""
    tiled = "comm_style tiled\n" if comm_tiled else ""
    return ("units micro\natom_style sph\natom_modify map array\nboundary m m m\nnewton on\n" + tiled
            + f"fix dropid all property/atom mol ghost yes\nread_data {datafile} fix dropid NULL Molecules\n")
