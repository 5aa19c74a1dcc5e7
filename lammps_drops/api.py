"""The Python API: a scenario to a run folder, a run, and its analysis, in a few calls.

    from lammps_drops import preset, run
    sc = preset("coalescence").with_overrides({"numerics.particles": 4000})
    r = run(sc, "runs/my-coalescence")      # writes the run folder, runs LAMMPS: a Run
    summary = r.analyze()                    # results.h5, figures/, summary.json
    u = r.universe()                         # the trajectory as an MDAnalysis Universe (um, us, m/s)

:class:`Run` wraps any run folder, one made here, by the command line or by ``generate``.
"""
from __future__ import annotations

import json
import logging
from pathlib import Path

import numpy as np

from .errors import ScenarioError, TrajectoryError
from .scenario import Scenario

log = logging.getLogger(__name__)

ENGINES = ("lammps", "reference")


class Run:
    """A run folder: its manifest (status, versions, wall times), scenario, thermo table, trajectory
    and analysis summary, each read from the folder when asked for (nothing is cached: a run in
    progress shows its latest state)."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        if not (self.path / "scenario.toml").is_file():
            raise ScenarioError(f"{self.path} is not a run folder (no scenario.toml); generate it first")

    def __repr__(self) -> str:
        return f"Run({str(self.path)!r}, status={self.status!r})"

    @property
    def manifest(self) -> dict:
        from .rundir import read_manifest

        return read_manifest(self.path)

    @property
    def status(self) -> str | None:
        """generated, running, finished or failed (manifest.json)."""
        return self.manifest.get("status")

    @property
    def scenario(self) -> Scenario:
        return Scenario.load(self.path / "scenario.toml")

    @property
    def thermo(self) -> dict[str, np.ndarray]:
        """thermo.csv as columns (Step, Time (us), KinEng, c_ie, PotEng, v_etot (pg um^2/us^2), c_rhomin,
        c_rhomax (pg/um^3)); TrajectoryError before the run has written it."""
        from .io import read_thermo_csv

        p = self.path / "thermo.csv"
        if not p.is_file():
            raise TrajectoryError(f"{self.path}: no thermo.csv yet (status {self.status})")
        rows = read_thermo_csv(p)
        return {k: np.array([r[k] for r in rows]) for k in (rows[0] if rows else {})}

    @property
    def summary(self) -> dict | None:
        """summary.json of the last analysis, or None before ``analyze``."""
        p = self.path / "summary.json"
        return json.loads(p.read_text()) if p.is_file() else None

    def universe(self, exact: bool = True):
        """The trajectory (traj.lammpstrj, topology from particles.data) as an MDAnalysis Universe;
        ``ts.time`` in us, positions in um, velocities in m/s (see analysis.trajectory.open_universe)."""
        from .analysis.trajectory import open_universe

        return open_universe(self.path, exact=exact)

    def analyze(self, figures: bool = True, movie: bool = False) -> dict:
        return analyze(self, figures=figures, movie=movie)


def _as_path(run_or_path) -> Path:
    return run_or_path.path if isinstance(run_or_path, Run) else Path(run_or_path)


def run(scenario: Scenario | str | Path | Run, output_dir: str | Path | None = None, *, ranks: int | None = None,
        engine: str = "lammps", progress: bool = True, force: bool = False, resume: bool = False,
        analyze: bool = False) -> Run:
    """Run a scenario (written to ``output_dir``, default its ``run.output_dir``) or an existing run
    folder; ``ranks`` MPI ranks (LAMMPS only), ``engine`` "lammps" or "reference", ``resume`` an
    interrupted LAMMPS run folder from its last restart file, ``analyze`` it afterwards."""
    from .rundir import generate

    if engine not in ENGINES:
        raise ScenarioError(f"engine = {engine!r}: allowed: {', '.join(ENGINES)}")
    if engine == "reference" and ranks not in (None, 1):
        raise ScenarioError(f"ranks = {ranks}: the reference engine runs on one process")
    if isinstance(scenario, Scenario):
        if resume:
            raise ScenarioError("resume = True continues a run folder; pass the folder, not a Scenario")
        if ranks is not None:
            scenario = scenario.with_overrides({"run.ranks": ranks})
        folder = generate(scenario, output_dir, force=force)
    else:
        folder = _as_path(scenario)
        if output_dir is not None:
            raise ScenarioError("output_dir applies to a Scenario; a run folder runs where it is")
        Run(folder)  # refuses what is not a run folder
    if engine == "reference":
        from .reference.run import run_reference

        run_reference(folder, progress=progress)
    else:
        from .engine.runner import run_folder

        run_folder(folder, ranks=ranks, progress=progress, resume=resume)
    r = Run(folder)
    if analyze:
        r.analyze()
    return r


def extend(run_or_path: Run | str | Path, end_time_us: float, output_dir: str | Path, *, ranks: int | None = None,
           progress: bool = True, force: bool = False, analyze: bool = False) -> Run:
    """Continue a finished LAMMPS run folder to ``end_time_us`` (us, after its own end) in a new
    folder ``output_dir``: the same scenario run longer, resumed from the finished run's last restart
    file instead of run again from t = 0 (:mod:`lammps_drops.engine.extend`); the finished run's
    folder is kept as it was.  ``analyze`` the longer run afterwards."""
    from .engine.extend import extend_run

    source = _as_path(run_or_path)
    Run(source)  # refuses what is not a run folder
    try:
        end = float(end_time_us)
    except (TypeError, ValueError):
        raise ScenarioError(f"end_time_us = {end_time_us!r}: a time in us, after the finished run's end") from None
    sc = Scenario.load(source / "scenario.toml")
    longer = sc.with_overrides({"run.end_time_us": end, "run.dump_interval_us": sc.run.dump_interval_us,
                                "run.thermo_interval_us": sc.run.thermo_interval_us})
    extend_run(source, longer, output_dir, ranks=ranks, progress=progress, force=force)
    r = Run(output_dir)
    if analyze:
        r.analyze()
    return r


def analyze(run_or_path: Run | str | Path, figures: bool = True, movie: bool = False) -> dict:
    """Analyse a finished (or failed) run folder: results.h5, figures/*.png (and, with ``movie``,
    figures/collision.mp4 or .gif), summary.json; returns the summary."""
    from .analysis.pipeline import analyze as _analyze

    return _analyze(_as_path(run_or_path), figures_too=figures, movie=movie)
