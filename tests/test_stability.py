"""A resting drop with the paper's EOS stays a smooth drop with the instability control on."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from lammps_drops.engine.datafile import write_data_file
from lammps_drops.engine.session import open_lammps, run_commands
from lammps_drops.errors import LammpsRunError
from lammps_drops.eos import make_eos, write_table
from lammps_drops.geometry import build_particles

from conftest import per_atom, system_commands

STEPS = 20_000
SPACING = 1.0


def _rest(tmp_path, control: str, reinit: str = "shepard"):
    """20,000 steps of a 10 um drop (515 particles) with 0.5 m/s random velocities."""
    rng = np.random.default_rng(0)
    p = build_particles([((0, 0, 0), 10.0)], "sc", SPACING, 1.0, [lambda x: rng.normal(0, 0.5, x.shape)])
    write_table(make_eos("paper"), tmp_path / "paper.table")
    write_data_file(tmp_path / "r.data", p, margin_um=3.0)
    eos = make_eos("paper")
    c_max = float(np.sqrt(eos.sound_speed_sq(np.array([1.02 * eos.rho0]))[0]))
    dt = 0.25 * SPACING / c_max  # the scenario's acoustic limit (CFL 0.25, c at 1.02 rho0)
    lmp = open_lammps()
    try:
        run_commands(lmp, system_commands(str(tmp_path / "r.data")) + f"""
pair_style sph/tabeos {tmp_path}/paper.table kernel cubic artificial 0.1 0 reinit 30 {reinit} {control}
pair_coeff * * {2.6 * SPACING}
fix integrate all sph/drops
timestep {dt}
run {STEPS}
""")
        x = per_atom(lmp, "x")
    finally:
        lmp.close()
    d, _ = cKDTree(x).query(x, k=2)
    return d[:, 1] / SPACING


@pytest.mark.slow
def test_resting_drop_stays_smooth_with_instability_control(tmp_path):
    nn = _rest(tmp_path, f"delta 0.1 astress 0.2 4 {SPACING}")
    # no clumps (pairs closer than 0.9 spacing) and no voids (isolated particles beyond 1.1)
    assert nn.min() > 0.9 and nn.max() < 1.1, (nn.min(), nn.max())


@pytest.mark.slow
def test_resting_drop_without_control_does_not_stay_smooth(tmp_path):
    """Without delta-SPH and artificial stress the drop leaves the EOS table (seen at step 5391)
    or clumps; either way it is not the smooth drop of the test above."""
    try:
        nn = _rest(tmp_path, "")
    except LammpsRunError as exc:
        assert "outside the EOS table range" in str(exc)
    else:
        assert nn.min() < 0.9 or nn.max() > 1.1


@pytest.mark.slow
def test_resting_drop_stays_at_rest_with_the_papers_whole_scheme(tmp_path):
    """The presets' controls plus the paper's XSPH (eps' 0.5) and MLS re-initialisation."""
    nn = _rest(tmp_path, f"delta 0.1 astress 0.2 4 {SPACING} xsph 0.5", reinit="mls")
    # the bound, tighter than the 0.9-1.1 above: XSPH smooths the random start further
    assert nn.min() > 0.95 and nn.max() < 1.05, (nn.min(), nn.max())
