"""Continuing a finished run past its end: the same scenario, run longer.

A run of a scenario to t1 and a run of the same scenario to t2 > t1 are the same run up to t1:
the time step, the dump and thermo intervals and every physical setting are the same, only the
deck's ``run`` length differs.  So the longer run need not start again.  ``prepare_extension``
writes the longer run's folder (its own deck, particles, EOS table and manifest, as ``generate``
writes them), copies in the finished run's trajectory, logs and restart files, and marks the
folder ``extending`` with where it came from (manifest ``extended_from``); the run then resumes
from the newest restart file to the new end (:mod:`lammps_drops.engine.resume`), so the dumps
and thermo.csv hold the whole run from t = 0.

As any resumed run, the longer run continues as an uninterrupted one would up to round-off: the
neighbour list rebuilt at the restart sums in another order (tests/test_resume.py measures it).
The finished run's folder is left as it was.
"""
from __future__ import annotations

import logging
import shutil
from pathlib import Path

from ..errors import ScenarioError
from ..rundir import generate, read_manifest, update_manifest
from ..scenario import Scenario
from .resume import EXTENDING, restart_files

log = logging.getLogger(__name__)

#: what of the finished run's folder the longer run carries on from
CARRIED = ("traj.lammpstrj", "log.lammps")
CARRIED_PATTERNS = ("restart.*", "log.segment-*.lammps")


def _physics(sc: Scenario) -> dict:
    """The scenario as its content hash sees it, less its name and end time."""
    d = sc.to_dict_for_hash()
    d.pop("name", None)
    d["run"].pop("end_time_us", None)
    return d


def _flat(d: dict, prefix: str = "") -> dict:
    """Nested dicts as one dict of dotted keys (lists compared whole)."""
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(_flat(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out


def check_extension(source_manifest: dict, short: Scenario, long: Scenario) -> None:
    """Refuse (ScenarioError naming what differs) where ``long`` is not ``short`` run longer."""
    if long.run.end_time_us <= short.run.end_time_us:
        raise ScenarioError(f"run.end_time_us = {long.run.end_time_us:g}: an extension must end after the finished "
                            f"run's end, {short.run.end_time_us:g} us")
    a, b = _flat(_physics(short)), _flat(_physics(long))
    differ = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
    if differ:
        raise ScenarioError(f"the scenario differs from the finished run's in more than run.end_time_us and name "
                            f"({', '.join(differ)}); only a longer run of the same scenario can extend it")
    if source_manifest.get("scenario_hash") != short.content_hash():
        raise ScenarioError("the finished run's manifest and scenario.toml disagree (scenario_hash); "
                            "it cannot be extended")


def prepare_extension(source: str | Path, scenario: Scenario, out_dir: str | Path, force: bool = False) -> Path:
    """Write ``out_dir`` as the run of ``scenario`` that continues the finished LAMMPS run in
    ``source`` (the same scenario up to its end time, which ``scenario``'s passes); returns the
    folder, status ``extending``, for ``run_folder(..., resume=True)``."""
    source, out = Path(source).resolve(), Path(out_dir).resolve()
    m = read_manifest(source)
    if m.get("status") != "finished":
        raise ScenarioError(f"{source}: status {m.get('status')!r}; only a finished run can be extended "
                            "(an interrupted one resumes: run --resume)")
    if m.get("engine", "lammps") != "lammps":
        raise ScenarioError(f"{source} was run by the {m.get('engine')} engine; extending is for LAMMPS runs")
    if out == source:
        raise ScenarioError(f"{out}: the extension needs a folder of its own; the finished run is kept as it is")
    if not restart_files(source):
        raise ScenarioError(f"{source} has no restart file to continue from")
    short = Scenario.load(source / "scenario.toml")
    check_extension(m, short, scenario)
    # the same scenario but its end (check_extension): the same time step, particles and dump and thermo steps
    generate(scenario, out, force=force)
    for name in CARRIED:
        if (source / name).is_file():
            shutil.copy2(source / name, out / name)
    for pattern in CARRIED_PATTERNS:
        for p in source.glob(pattern):
            shutil.copy2(p, out / p.name)
    update_manifest(out, status=EXTENDING, pid=None, segments=list(m.get("segments", [])),
                    resumed_from_steps=list(m.get("resumed_from_steps", [])),
                    extended_from={"folder": str(source), "scenario_hash": m["scenario_hash"],
                                   "end_time_us": short.run.end_time_us, "steps_total": m["steps"]["total"],
                                   "lammps_wall_s": m.get("lammps_wall_s")})
    log.info("%s: continues %s from t = %.4g us to %.4g us", out, source.name, short.run.end_time_us,
             scenario.run.end_time_us)
    return out


def extend_run(source: str | Path, scenario: Scenario, out_dir: str | Path, ranks: int | None = None,
               progress: bool = True, force: bool = False):
    """Run ``scenario`` in ``out_dir`` as the continuation of the finished run in ``source``
    (:func:`prepare_extension`); returns run_folder's record."""
    from .runner import run_folder

    folder = prepare_extension(source, scenario, out_dir, force=force)
    return run_folder(folder, ranks=ranks, progress=progress, resume=True)
