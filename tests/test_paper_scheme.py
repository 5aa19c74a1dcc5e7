"""The paper's whole scheme: XSPH (Eq. 7) in fix sph/drops and MLS density re-initialisation (Eq. 6)."""
from __future__ import annotations

import numpy as np
import pytest

from lammps_drops.engine.datafile import write_data_file
from lammps_drops.engine.session import open_lammps, run_commands
from lammps_drops.eos import TableGrid, make_eos, write_table
from lammps_drops.geometry import ParticleSet
from lammps_drops.geometry.lattice import lattice_points
from lammps_drops.reference import PairList, PairOptions, Rates
from lammps_drops.reference.kernels import make_kernel
from lammps_drops.reference.rates import mls_density

from conftest import per_atom, random_cloud, system_commands

SPACING = 1.0
H = 2.6 * SPACING
GRADIENT = 0.01  # d(rho)/dx (pg/um^4): 5 % across a 10 um ball


def _linear_ball():
    """A lattice ball of 10 um (515 particles), uniform mass, density 1 + GRADIENT x."""
    x = lattice_points("sc", SPACING, 6.0)
    x = x[np.linalg.norm(x, axis=1) <= 5.0]
    n = len(x)
    return ParticleSet(x_um=x, v_mps=np.zeros((n, 3)), drop=np.zeros(n, dtype=np.int64), mass_pg=SPACING**3,
                       rho=1.0 + GRADIENT * x[:, 0], e=np.zeros(n), spacing_um=SPACING)


def _lammps_reinit(tmp_path, p, mode):
    """rho after one step that re-initialises (dt 1e-10 us: the particles move by 1e-15 um)."""
    write_table(make_eos("paper"), tmp_path / "t.table", TableGrid(0.25, 1.5, 2001))
    write_data_file(tmp_path / "p.data", p, margin_um=3.0)
    lmp = open_lammps()
    try:
        run_commands(lmp, system_commands(str(tmp_path / "p.data")) + f"""
pair_style sph/tabeos {tmp_path}/t.table kernel cubic reinit 1 {mode}
pair_coeff * * {H}
fix integrate all sph/drops
timestep 1e-10
run 1
""")
        return per_atom(lmp, "rho")
    finally:
        lmp.close()


def test_mls_reproduces_a_linear_density_up_to_the_surface(tmp_path):
    """First-order MLS is exact for a linear field with any quadrature weights V_j = m_j/rho_j, so
    rho_i = 1 + g x_i at every particle, the outer shell included; Shepard (zeroth order) is not."""
    p = _linear_ball()
    exact = 1.0 + GRADIENT * p.x_um[:, 0]
    pairs = PairList(H, 0.3)
    pairs.build(p.x_um)
    ref, fell_back = mls_density(p.x_um, p.rho, np.full(len(p), p.mass_pg), pairs, make_kernel("cubic"), H, 0.5 * H)
    assert fell_back == 0
    # round-off of a 4x4 solve on O(1) entries: 1e-12
    assert np.max(np.abs(ref - exact)) < 1e-12
    lam = _lammps_reinit(tmp_path, p, "mls")
    # and the displacement of the one step (1e-15 um x the gradient): 1e-12
    assert np.max(np.abs(lam - exact)) < 1e-12
    shepard = _lammps_reinit(tmp_path, p, "shepard")
    # Shepard misses the gradient at the surface by about g h (1e-2 x 1.3 um): the test can tell them apart
    assert np.max(np.abs(shepard - exact)) > 1e-3


def test_mls_falls_back_to_shepard_on_a_flat_sheet():
    """A one-layer sheet has no moments normal to it: the MLS matrix is singular there, and those
    particles take Shepard's value (1 for a uniform density) and are counted."""
    g = lattice_points("sc", SPACING, 4.0)
    sheet = g[np.abs(g[:, 2]) < 1e-9]
    n = len(sheet)
    pairs = PairList(H, 0.3)
    pairs.build(sheet)
    rho, fell_back = mls_density(sheet, np.ones(n), np.ones(n), pairs, make_kernel("cubic"), H, 0.5 * H)
    assert fell_back == n
    np.testing.assert_allclose(rho, 1.0, rtol=1e-14)


def test_xsph_correction_conserves_momentum_and_ignores_a_uniform_velocity():
    cloud = random_cloud(500, vel=2.0, seed=5)
    opt = PairOptions(support_um=H, xsph_eps=0.5)
    rates = Rates(opt, make_eos("paper"))
    pairs = PairList(H, 0.3)
    pairs.build(cloud.x_um)
    m = np.full(len(cloud), cloud.mass_pg)
    dv = rates.xsph_correction(cloud.x_um, cloud.v_mps, cloud.rho, m, pairs)
    # sum_i m_i dv_i cancels pair by pair: round-off of the sums (1e-16 x 1e3 pairs per atom)
    assert np.linalg.norm(m @ dv) < 1e-12 * np.sum(m * np.linalg.norm(dv, axis=1))
    shifted = rates.xsph_correction(cloud.x_um, cloud.v_mps + np.array([30.0, -7.0, 2.0]), cloud.rho, m, pairs)
    # Galilean invariant: only velocity differences enter (round-off of |v| = 30)
    assert np.max(np.abs(shifted - dv)) < 1e-12 * 30.0
    assert np.max(np.abs(dv)) > 0.1  # a random field is smoothed: the test is not of zeros


def test_fix_moves_particles_with_the_xsph_velocity(tmp_path):
    """One step of fix sph/drops: x1 = x0 + dt (v0 + dt/2 f0/m + dv_xsph0), dv from the pair (fix pair)."""
    from lammps import LMP_STYLE_ATOM, LMP_TYPE_ARRAY

    cloud = random_cloud(500, vel=2.0, seed=6)
    write_table(make_eos("paper"), tmp_path / "t.table")
    write_data_file(tmp_path / "c.data", cloud, margin_um=3.0)
    dt = 1e-4
    lmp = open_lammps()
    try:
        run_commands(lmp, system_commands(str(tmp_path / "c.data")) + f"""
pair_style sph/tabeos {tmp_path}/t.table kernel cubic artificial 0.1 0 xsph 0.5
pair_coeff * * {H}
fix integrate all sph/drops
fix xsph all pair 1 sph/tabeos xsph 0
timestep {dt}
run 0
""")
        ids = np.array(lmp.numpy.extract_atom("id"), dtype=np.int64)
        order = np.argsort(ids)
        dv = np.array(lmp.numpy.extract_fix("xsph", LMP_STYLE_ATOM, LMP_TYPE_ARRAY), dtype=float)[order]
        x0, v0, f0 = (per_atom(lmp, k) for k in ("x", "v", "f"))
        run_commands(lmp, "run 1\n")
        x1 = per_atom(lmp, "x")
    finally:
        lmp.close()
    expected = x0 + dt * (v0 + 0.5 * dt * f0 / cloud.mass_pg + dv)
    step = np.max(np.abs(x1 - x0))
    # the same arithmetic up to association: round-off of x (1e-16 x 7 um) against a 2e-4 um step
    assert np.max(np.abs(x1 - expected)) < 1e-11 * step
    # and the XSPH part is far above that round-off
    assert np.max(np.abs(dt * dv)) > 1e-2 * step
