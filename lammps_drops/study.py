"""Runs for validation studies: run a scenario in a folder, or reuse the folder's finished run.

A study (validation/*/run.py) is many runs; an interrupted study must continue where it
stopped, and a run that failed is a result of the study, not its end.
"""
from __future__ import annotations

import json
import logging
from pathlib import Path

from .analysis.pipeline import ANALYSIS_VERSION, analyze
from .engine.extend import prepare_extension
from .engine.runner import run_folder
from .errors import ScenarioError
from .rundir import generate, read_manifest
from .scenario import Scenario

log = logging.getLogger(__name__)


class NotRun(Exception):
    """``reuse_only`` was asked and this run has not finished."""


def finished_run(sc: Scenario, folder: Path) -> dict | None:
    """The manifest of a finished or failed run of exactly ``sc`` in ``folder``, else None."""
    m = read_manifest(folder)
    if m.get("status") in ("finished", "failed") and m.get("scenario_hash") == sc.content_hash():
        return m
    return None


def interrupted_run(sc: Scenario, folder: Path) -> bool:
    """True where ``folder`` holds a run of exactly ``sc`` that was cut off (status still 'running',
    its process gone) and left a restart file to continue from."""
    from .engine.resume import pid_alive, restart_files

    m = read_manifest(folder)
    return (m.get("status") == "running" and m.get("scenario_hash") == sc.content_hash()
            and m.get("engine", "lammps") == "lammps" and not pid_alive(m.get("pid")) and bool(restart_files(folder)))


def run_only(sc: Scenario, folder: Path, ranks: int = 1, reuse_only: bool = False,
             extend_from: Path | None = None) -> dict:
    """Run ``sc`` in ``folder`` unless a finished run of it is there; returns the manifest.
    A failed run is not repeated; its manifest says why (``reason``).  A run of it that was cut off
    (the process killed, the machine stopped) continues from its last restart file instead of
    starting again: the hours it ran are not lost.  ``extend_from``: a folder that may hold a
    finished, shorter run of the same scenario; where it does, ``sc`` continues it from its last
    restart file (:mod:`lammps_drops.engine.extend`) instead of running from t = 0."""
    m = finished_run(sc, folder)
    if m is not None:
        log.info("%s: reusing the %s run", folder.name, m["status"])
        return m
    if reuse_only:
        raise NotRun(folder.name)
    if interrupted_run(sc, folder):
        log.info("%s: resuming the interrupted run from its last restart file", folder.name)
        try:
            run_folder(folder, ranks=ranks, progress=False, resume=True)
        except Exception as exc:  # noqa: BLE001 - the failure is recorded in the manifest
            log.warning("%s failed: %s", folder.name, exc)
        return read_manifest(folder)
    resume = False
    if extend_from is not None and read_manifest(extend_from).get("status") == "finished":
        try:
            prepare_extension(extend_from, sc.with_overrides({"run.ranks": ranks}), folder, force=True)
            resume = True
            log.info("%s: continuing the finished shorter run %s", folder.name, Path(extend_from).name)
        except ScenarioError as exc:
            log.warning("%s: %s cannot be extended (%s); running from the start", folder.name,
                        Path(extend_from).name, exc)
    if not resume:
        generate(sc.with_overrides({"run.ranks": ranks}), folder, force=True)
    try:
        run_folder(folder, ranks=ranks, progress=False, resume=resume)
    except Exception as exc:  # noqa: BLE001 - the failure is recorded in the manifest
        log.warning("%s failed: %s", folder.name, exc)
    return read_manifest(folder)


def _stale_summary(folder: Path, manifest: dict, summary: dict) -> str | None:
    """Why the folder's summary is not the analysis of its run as it stands (None where it is): an
    older ``ANALYSIS_VERSION``, a status other than the manifest's (a failed run resumed and finished
    since: lammps-drops run --resume), or a trajectory written after the summary was."""
    if summary.get("analysis_version") != ANALYSIS_VERSION:
        return f"analysis version {summary.get('analysis_version', 1)} -> {ANALYSIS_VERSION}"
    if summary.get("status") != manifest.get("status"):
        return f"the summary is of the {summary.get('status')} run"
    traj, made = folder / "traj.lammpstrj", folder / "summary.json"
    if traj.is_file() and traj.stat().st_mtime > made.stat().st_mtime:
        return "its trajectory is newer than the summary"
    return None


def run_and_analyze(sc: Scenario, folder: Path, ranks: int = 1, reuse_only: bool = False,
                    figures_too: bool = True, extend_from: Path | None = None) -> dict:
    """The summary of a finished, analysed run of ``sc`` in ``folder`` (reused where it is the analysis
    of the run as it stands; one that is not, :func:`_stale_summary`, is made again from the run's
    dumps, which are not re-run); a failed run's summary carries ``failed`` (the first line of the reason)."""
    m = finished_run(sc, folder)
    summary = json.loads((folder / "summary.json").read_text()) if (folder / "summary.json").is_file() else {}
    stale = None if m is None else _stale_summary(folder, m, summary)
    if m is not None and stale is None:
        log.info("%s: reusing the %s run", folder.name, m["status"])
    elif m is not None:
        log.info("%s: re-analysing the %s run (%s)", folder.name, m["status"], stale)
        summary = analyze(folder, figures_too=figures_too)
    else:
        m = run_only(sc, folder, ranks, reuse_only, extend_from)
        summary = analyze(folder, figures_too=figures_too)  # a failed run's figures show how it failed
    if m.get("status") == "failed":
        summary["failed"] = (m.get("reason") or "failed").splitlines()[0][:300]
    return summary
