"""A run folder: everything LAMMPS needs, written before anything runs.

    in.lammps       the deck (runs unchanged with lmp -in in.lammps, or under mpirun)
    velocity_field.{i}.npy  drop i's velocity field (m/s at its particles), when it has one
    particles.data  the particles (atom_style sph, drop index as molecule id)
    eos.table       the EOS table read by pair style sph/tabeos
    scenario.toml   the resolved scenario it all came from
    manifest.json   status (generated, running, finished, failed), versions, hash, wall times
"""
from __future__ import annotations

import json
import logging
import platform
import time
from pathlib import Path

from . import __version__
from .eos import TableGrid, write_table
from .errors import ScenarioError
from .geometry import ParticleSet, build_particles
from .io import atomic_write_text
from .scenario import Scenario

log = logging.getLogger(__name__)

FILES = ("in.lammps", "particles.data", "eos.table", "scenario.toml", "manifest.json")


def make_particles(scenario: Scenario) -> ParticleSet:
    num = scenario.numerics
    drops = [(d.centre_um, d.diameter_um) for d in scenario.drops]
    return build_particles(drops, num.lattice, num.spacing_um, scenario.eos().rho0,
                           [d.velocities for d in scenario.drops], packing=num.packing)


def read_manifest(run_dir: str | Path) -> dict:
    p = Path(run_dir) / "manifest.json"
    return json.loads(p.read_text()) if p.is_file() else {}


def update_manifest(run_dir: str | Path, **fields) -> dict:
    m = read_manifest(run_dir)
    m.update(fields)
    atomic_write_text(Path(run_dir) / "manifest.json", json.dumps(m, indent=2, sort_keys=True) + "\n")
    return m


#: bytes a particle takes in a dump line (12 columns of run.dump_digits digits, sign, exponent,
#: separator) beyond the digits, and in a restart file (about 25 doubles an atom)
DUMP_BYTES_PER_COLUMN = 8
DUMP_COLUMNS = 12
RESTART_BYTES_PER_PARTICLE = 200


def disk_estimate(scenario: Scenario, particles: int) -> dict:
    """Bytes the run will write: the dump (frames x particles x line) and the restart files."""
    steps = scenario.steps()
    frames = steps["total"] // steps["dump"] + 1
    line = DUMP_COLUMNS * (scenario.run.dump_digits + DUMP_BYTES_PER_COLUMN)
    restarts = steps["total"] // steps["restart"] + 1
    return {"dump": frames * particles * line, "restart": restarts * particles * RESTART_BYTES_PER_PARTICLE,
            "frames": frames, "restarts": restarts}


def check_disk(scenario: Scenario, particles: int, out: Path) -> None:
    """ScenarioError naming run.dump_interval_us when the run's files would not fit the free space."""
    import shutil

    need = disk_estimate(scenario, particles)
    where = out
    while not where.exists() and where != where.parent:
        where = where.parent
    free = shutil.disk_usage(where).free
    total = need["dump"] + need["restart"]
    if total > free:
        raise ScenarioError(
            f"run.dump_interval_us = {scenario.run.dump_interval_us:.4g}: the run would write about {total / 1e9:.3g} GB "
            f"({need['frames']} dump frames of {particles} particles, {need['restarts']} restart files) and "
            f"{where} has {free / 1e9:.3g} GB free; dump less often (run.dump_interval_us, run.restart_interval_us), "
            "fewer digits (run.dump_digits) or fewer particles")


def generate(scenario: Scenario, out_dir: str | Path | None = None, force: bool = False) -> Path:
    """Write the run folder for ``scenario``; refuses to overwrite a finished run unless ``force``,
    and a run whose dump and restart files would not fit the free disk space, before writing anything."""
    from .engine.datafile import write_data_file
    from .engine.deck import render_deck

    t0 = time.perf_counter()
    out = Path(out_dir if out_dir is not None else scenario.run.output_dir)
    old = read_manifest(out)
    if old.get("status") in ("finished", "running") and not force:
        raise ScenarioError(f"{out} holds a {old['status']} run; choose another folder or pass --force")
    particles = make_particles(scenario)
    check_disk(scenario, len(particles), out)
    out.mkdir(parents=True, exist_ok=True)
    # a Python velocity field goes into the folder as velocity_field.{i}.npy, referred to by scenario.toml
    scenario = scenario.with_stored_fields(particles, out)
    digest = scenario.content_hash()
    eos = scenario.eos()
    num = scenario.numerics
    write_table(eos, out / "eos.table", TableGrid(num.table_rho_min * eos.rho0, num.table_rho_max * eos.rho0, num.table_n))
    write_data_file(out / "particles.data", particles, margin_um=2 * num.support_um,
                    title=f"lammps-drops {scenario.name} {digest}")
    atomic_write_text(out / "in.lammps", render_deck(scenario, particles))
    atomic_write_text(out / "scenario.toml", scenario.to_toml())
    for stale in ("traj.lammpstrj", "log.lammps", "thermo.csv", "final.restart", "final.dump", "in.resume.lammps",
                  "results.h5", "summary.json"):
        (out / stale).unlink(missing_ok=True)
    for pattern in ("restart.*", "log.segment-*.lammps", "traj.lammpstrj.tmp"):
        for stale in out.glob(pattern):
            stale.unlink()
    ts = scenario.timestep()
    manifest = {
        "status": "generated",
        "scenario": scenario.name,
        "scenario_hash": digest,
        "particles": len(particles),
        "particles_per_drop": particles.counts().tolist(),
        "mass_pg": particles.mass_pg,
        "spacing_um": num.spacing_um,
        "dt_us": ts.dt_us,
        "dt_reason": ts.reason,
        "steps": scenario.steps(),
        "versions": _versions(),
        "generate_wall_s": round(time.perf_counter() - t0, 3),
    }
    atomic_write_text(out / "manifest.json", json.dumps(manifest, indent=2, sort_keys=True) + "\n")
    log.info("wrote %s: %d particles, %d steps of %.4g us", out, len(particles), manifest["steps"]["total"], ts.dt_us)
    return out


def _versions() -> dict:
    import importlib.metadata as md

    v = {"lammps_drops": __version__, "python": platform.python_version()}
    for pkg in ("lammps", "numpy", "MDAnalysis", "h5py"):
        try:
            v[pkg] = md.version(pkg)
        except md.PackageNotFoundError:
            v[pkg] = None
    v["git_commit"] = _git_commit()
    v["git_dirty"] = _git_dirty()  # the commit alone does not name the code when the tree was changed
    return v


def _git(*args: str) -> str | None:
    """stdout of a git command in the checkout lammps_drops runs from, or None (no git, not a checkout)."""
    import subprocess

    try:
        r = subprocess.run(["git", *args], capture_output=True, text=True, timeout=5,
                           cwd=Path(__file__).resolve().parent)
    except (OSError, subprocess.SubprocessError):
        return None
    return r.stdout if r.returncode == 0 else None


def _git_commit() -> str | None:
    out = _git("rev-parse", "HEAD")
    return out.strip() or None if out is not None else None


def _git_dirty() -> bool | None:
    """Whether that checkout has uncommitted changes to tracked files."""
    out = _git("status", "--porcelain", "--untracked-files=no")
    return None if out is None else bool(out.strip())
