"""Run a run folder through the LAMMPS Python module, serial in-process or on N MPI ranks.

The deck runs exactly as ``lmp -in in.lammps`` would run it, with one addition
around its ``run`` command: a ``fix external`` whose callback adds zero force and
reports progress (simulated time, steps/s, ETA) every thermo interval.  On N > 1
ranks the same code runs under the mpich wheel's ``mpirun`` in a worker process
per rank (``python -m lammps_drops.engine.worker``); rank 0 reports progress on
its standard output and the parent draws the bar.
"""
from __future__ import annotations

import contextlib
import logging
import os
import re
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from ..errors import LammpsRunError, ScenarioError
from ..io import write_thermo_csv
from ..progress import progress_bar
from ..rundir import read_manifest, update_manifest
from .plugin import mpi_bin, mpi_library

log = logging.getLogger(__name__)

PROGRESS_TAG = "@@lammps-drops-progress"
_RUN_LINE = re.compile(r"^\s*run\s+(\d+)", re.IGNORECASE)


@dataclass(frozen=True)
class RunRecord:
    run_dir: Path
    steps: int
    wall_s: float
    ranks: int
    thermo: list  # rows of dicts (lammps_drops.io.THERMO_COLUMNS)


@contextlib.contextmanager
def _in_dir(path: Path):
    old = Path.cwd()
    os.chdir(path)
    try:
        yield
    finally:
        os.chdir(old)


def split_deck(text: str) -> tuple[str, str, str, int]:
    """(commands before the run, the run line, commands after it, steps) of a deck."""
    lines = text.splitlines()
    idx = [i for i, line in enumerate(lines) if _RUN_LINE.match(line)]
    if len(idx) != 1:
        raise LammpsRunError(f"the deck must have exactly one run command, found {len(idx)}")
    i = idx[0]
    steps = int(_RUN_LINE.match(lines[i]).group(1))
    return "\n".join(lines[:i]) + "\n", lines[i], "\n".join(lines[i + 1:]) + "\n", steps


def parse_thermo(log_text: str) -> list[dict]:
    """Thermo rows of the (last) run in a LAMMPS log as dicts of floats."""
    rows, header = [], None
    for line in log_text.splitlines():
        words = line.split()
        if words[:1] == ["Step"]:
            header, rows = words, []
            continue
        if header is None:
            continue
        if line.startswith("Loop time"):
            header = None if rows else header
            continue
        if len(words) == len(header):
            try:
                rows.append({h: float(w) for h, w in zip(header, words)})
            except ValueError:
                continue
    return rows


class _Progress:
    """fix external callback: adds no force, reports the step every thermo interval."""

    def __init__(self, sink):
        self.sink = sink
        self.t0 = time.perf_counter()

    def __call__(self, caller, ntimestep, nlocal, tag, x, fext):
        fext[:] = 0.0
        self.sink(int(ntimestep), time.perf_counter() - self.t0)


def run_in_process(run_dir: Path, on_progress=None, deck_name: str = "in.lammps") -> tuple[int, float]:
    """Run a deck of ``run_dir`` in this process (serial, or one rank of an mpirun job)."""
    from .session import open_lammps, run_commands

    deck = (run_dir / deck_name).read_text()
    before, run_line, after, steps = split_deck(deck)
    every = max(1, read_manifest(run_dir).get("steps", {}).get("thermo", max(1, steps // 100)))
    t0 = time.perf_counter()
    with _in_dir(run_dir):
        lmp = open_lammps(log_file="log.lammps")
        try:
            run_commands(lmp, before)
            if on_progress is not None:
                run_commands(lmp, f"fix lammps_drops_progress all external pf/callback {every} {every}")
                lmp.set_fix_external_callback("lammps_drops_progress", _Progress(on_progress), None)
            run_commands(lmp, run_line)
            if on_progress is not None:
                run_commands(lmp, "unfix lammps_drops_progress")
            run_commands(lmp, after)
        finally:
            lmp.close()
    return steps, time.perf_counter() - t0


def run_folder(run_dir: str | Path, ranks: int | None = None, progress: bool = True,
               resume: bool = False) -> RunRecord:
    """Run the LAMMPS deck of a generated run folder; the manifest records status and wall time.

    With ``resume``, continue an interrupted run from its last readable restart file
    (:mod:`lammps_drops.engine.resume`)."""
    from .resume import prepare_resume

    run_dir = Path(run_dir).resolve()
    if not (run_dir / "in.lammps").is_file():
        raise ScenarioError(f"{run_dir} is not a run folder (no in.lammps); generate it first")
    manifest = read_manifest(run_dir)
    ranks = int(ranks or manifest.get("ranks") or 1)
    dt_us = float(manifest.get("dt_us", 0.0))
    steps = int(manifest.get("steps", {}).get("total", 0)) or split_deck((run_dir / "in.lammps").read_text())[3]
    deck_name, first = "in.lammps", 0
    if resume:
        first, deck_name = prepare_resume(run_dir)
    update_manifest(run_dir, status="running", engine="lammps", ranks=ranks, pid=os.getpid(), reason=None,
                    started=time.strftime("%Y-%m-%dT%H:%M:%S%z"))
    bar, update = progress_bar(steps, run_dir.name, dt_us, progress)
    update(first, 0.0)
    t0 = time.perf_counter()
    try:
        if ranks == 1:
            run_in_process(run_dir, on_progress=update, deck_name=deck_name)
        else:
            _run_mpi(run_dir, ranks, update, deck_name)
    except BaseException as exc:
        bar.close()
        _log_lammps_warnings(run_dir)
        reason = str(exc) or type(exc).__name__
        try:  # what the run printed before it stopped is kept (the analysis and the studies read it)
            _write_thermo(run_dir, manifest, resume, first)
        except Exception as parse_exc:  # never hide the run's own failure behind this one
            log.warning("%s: no thermo.csv from the failed run's log: %s", run_dir, parse_exc)
        update_manifest(run_dir, status="failed", reason=reason, lammps_wall_s=round(time.perf_counter() - t0, 3))
        if isinstance(exc, LammpsRunError):
            raise
        if isinstance(exc, KeyboardInterrupt):
            raise
        raise LammpsRunError(reason) from exc
    bar.close()
    wall = time.perf_counter() - t0
    _log_lammps_warnings(run_dir)
    rows = _write_thermo(run_dir, manifest, resume, first)
    update_manifest(run_dir, status="finished", lammps_wall_s=round(wall, 3), reason=None,
                    finished=time.strftime("%Y-%m-%dT%H:%M:%S%z"))
    log.info("%s: %d steps on %d rank(s) in %.1f s", run_dir, steps - first, ranks, wall)
    return RunRecord(run_dir, steps, wall, ranks, rows)


def _write_thermo(run_dir: Path, manifest: dict, resume: bool, first: int) -> list[dict]:
    """thermo.csv from log.lammps (and, resumed, the earlier segments' logs); returns the rows."""
    from .resume import thermo_of_segments

    rows = parse_thermo((run_dir / "log.lammps").read_text(errors="replace"))
    if resume:
        # LAMMPS prints thermo at the first step of every run; an uninterrupted run has no row
        # there unless it falls on the thermo interval
        every = int(manifest.get("steps", {}).get("thermo", 1))
        rows = thermo_of_segments(run_dir, parse_thermo) + [
            r for r in rows if r["Step"] != first or first % every == 0]
    write_thermo_csv(run_dir / "thermo.csv", rows)
    return rows


def _log_lammps_warnings(run_dir: Path) -> None:
    """LAMMPS's warnings in log.lammps, as log records (each distinct text once)."""
    p = run_dir / "log.lammps"
    if not p.is_file():
        return
    seen = set()
    for line in p.read_text(errors="replace").splitlines():
        if line.startswith("WARNING") and line not in seen:
            seen.add(line)
            log.warning("LAMMPS (%s): %s", run_dir.name, line)


def mpi_env() -> dict:
    """Environment for mpirun: the mpich wheel's lib folder on LD_LIBRARY_PATH."""
    env = dict(os.environ)
    lib = str(mpi_library().parent)
    env["LD_LIBRARY_PATH"] = lib + (":" + env["LD_LIBRARY_PATH"] if env.get("LD_LIBRARY_PATH") else "")
    env.setdefault("OMP_NUM_THREADS", "1")
    return env


def _run_mpi(run_dir: Path, ranks: int, update, deck_name: str = "in.lammps") -> None:
    cmd = [str(mpi_bin("mpirun")), "-np", str(ranks), sys.executable, "-m", "lammps_drops.engine.worker", str(run_dir),
           deck_name]
    log.debug("running %s", " ".join(cmd))
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=mpi_env())
    tail: list[str] = []
    assert proc.stdout is not None
    for line in proc.stdout:
        if line.startswith(PROGRESS_TAG):
            _, step, wall = line.split()
            update(int(step), float(wall))
        else:
            tail = (tail + [line.rstrip()])[-40:]
            log.debug("mpirun: %s", line.rstrip())
    rc = proc.wait()
    if rc != 0:
        msg = "\n".join(t for t in tail if t.strip())
        errors = [t for t in tail if "ERROR" in t or "Error" in t]
        raise LammpsRunError((errors[-1] if errors else f"mpirun exited with {rc}") + f"\n--- last output ---\n{msg}")


def worker_progress_printer(rank: int):
    def sink(step: int, wall: float):
        if rank == 0:
            print(f"{PROGRESS_TAG} {step} {wall:.3f}", flush=True)

    return sink


def main_worker(argv=None) -> int:
    """Entry of one MPI rank: python -m lammps_drops.engine.worker RUN_DIR [DECK]."""
    argv = sys.argv[1:] if argv is None else argv
    run_dir = Path(argv[0])
    deck_name = argv[1] if len(argv) > 1 else "in.lammps"
    rank = int(os.environ.get("PMI_RANK", os.environ.get("OMPI_COMM_WORLD_RANK", "0")))
    try:
        run_in_process(run_dir, on_progress=worker_progress_printer(rank), deck_name=deck_name)
    except LammpsRunError as exc:
        print(f"ERROR: {exc}", flush=True)
        return 1
    return 0
