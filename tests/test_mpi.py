"""1 and 2 MPI ranks (mpich wheel's mpirun, Python module on each rank) give the same trajectory."""
from __future__ import annotations

import numpy as np
import pytest

from lammps_drops.engine.runner import run_folder
from lammps_drops.rundir import generate
from lammps_drops.scenario import Drop, Numerics, RunControl, Scenario


def read_dump(path):
    lines = path.read_text().splitlines()
    start = lines.index(next(line for line in lines if line.startswith("ITEM: ATOMS")))
    cols = lines[start].split()[2:]
    data = np.array([[float(v) for v in line.split()] for line in lines[start + 1:]])
    return {c: data[:, i] for i, c in enumerate(cols)}


def two_drop_headon(spacing=1.0, steps=200, speed=15.0, name="headon", **numerics):
    dt = 1.2e-4
    return Scenario(name=name, drops=(Drop(centre_um=(-6.0, 0.0, 0.0), diameter_um=10.0, velocity_mps=(speed, 0, 0)),
                                      Drop(centre_um=(6.0, 0.0, 0.0), diameter_um=10.0, velocity_mps=(-speed, 0, 0))),
                    numerics=Numerics(spacing_um=spacing, dt_us=dt, **numerics),
                    run=RunControl(end_time_us=steps * dt * (1 - 1e-9), dump_interval_us=steps * dt / 4))


@pytest.mark.mpi
@pytest.mark.parametrize("scheme", [{}, {"xsph_eps": 0.5, "reinit_mode": "mls"}], ids=["ours", "paper"])
def test_one_and_two_ranks_agree(tmp_path, scheme):
    """Also with the paper's whole scheme: XSPH's correction and the MLS moments sum over ghosts too."""
    sc = two_drop_headon(**scheme)
    assert sc.steps()["total"] == 200
    a = generate(sc, tmp_path / "np1")
    b = generate(sc, tmp_path / "np2")
    run_folder(a, ranks=1, progress=False)
    run_folder(b, ranks=2, progress=False)
    da, db = read_dump(a / "final.dump"), read_dump(b / "final.dump")
    np.testing.assert_array_equal(da["id"], db["id"])
    # summation order differs between 1 and 2 ranks; nothing else does (the ghost vest/rho
    # refresh at setup removes the SPH package's rank dependence): 1e-10
    for k in ("x", "y", "z"):
        assert np.max(np.abs(da[k] - db[k])) / sc.numerics.spacing_um < 1e-10, k
    vmax = max(np.abs(da[k]).max() for k in ("vx", "vy", "vz"))
    for k in ("vx", "vy", "vz"):
        assert np.max(np.abs(da[k] - db[k])) / vmax < 1e-10, k
    assert np.max(np.abs(da["rho"] / db["rho"] - 1)) < 1e-10
    assert np.max(np.abs(da["esph"] - db["esph"])) / np.abs(da["esph"]).max() < 1e-10
    # the drops collided: densities rose above rho0 at the contact
    assert da["rho"].max() > 1.001
