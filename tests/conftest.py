"""Shared fixtures: small particle systems and a LAMMPS instance with the plugin loaded."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from lammps_drops.eos import TableGrid, make_eos, write_table
from lammps_drops.geometry import ParticleSet
from lammps_drops.geometry.lattice import lattice_points


@pytest.fixture
def lmp():
    from lammps_drops.engine.session import open_lammps

    inst = open_lammps()
    yield inst
    inst.close()


def random_cloud(n_target=500, spacing=1.0, seed=1, jitter=0.1, vel=1.0, drho=1e-3, rho0=1.0):
    """A perturbed-lattice ball of about n_target particles with random velocities and densities."""
    rng = np.random.default_rng(seed)
    r = spacing * (3 * n_target / (4 * np.pi)) ** (1 / 3)
    pts = lattice_points("sc", spacing, r + spacing)
    pts = pts[np.linalg.norm(pts, axis=1) <= r]
    pts = pts + rng.uniform(-jitter, jitter, pts.shape) * spacing
    n = len(pts)
    return ParticleSet(x_um=pts, v_mps=rng.normal(0, vel, (n, 3)), drop=np.zeros(n, dtype=np.int64),
                       mass_pg=rho0 * spacing**3, rho=rho0 * (1 + rng.uniform(-drho, drho, n)),
                       e=rng.uniform(0, 10.0, n), spacing_um=spacing)


def system_commands(datafile: str, extra: str = "") -> str:
    from lammps_drops.engine.datafile import system_commands as preamble

    return preamble(datafile) + extra + "\n"


def tait_table(path, c0=1483.2, rho0=1.0):
    return write_table(make_eos("tait", c0_ref=c0, rho0=rho0), path, TableGrid.around(rho0))


def per_atom(lmp, name):
    """A per-atom array sorted by atom id (serial runs)."""
    ids = np.array(lmp.numpy.extract_atom("id"), dtype=np.int64)
    arr = np.array(lmp.numpy.extract_atom(name), dtype=float)
    order = np.argsort(ids)
    return arr[order]


def run_study_tiny(study: str, tmp_path) -> tuple[str, dict]:
    """Run validation/<study>/run.py --tiny into tmp_path; its REPORT.md text and results.json."""
    script = Path(__file__).resolve().parents[1] / "validation" / study / "run.py"
    r = subprocess.run([sys.executable, str(script), "--tiny", "--work", str(tmp_path / "work"),
                        "--out", str(tmp_path / "out")], capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr[-3000:]
    return (tmp_path / "out" / "REPORT.md").read_text(), json.loads((tmp_path / "out" / "results.json").read_text())


def load_study(study: str, script: str = "run"):
    """validation/<study>/<script>.py as a module (the studies are scripts, not part of the package)."""
    import importlib.util

    path = Path(__file__).resolve().parents[1] / "validation" / study / f"{script}.py"
    spec = importlib.util.spec_from_file_location(f"{study}_{script}", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod
