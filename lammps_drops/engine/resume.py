"""Resuming an interrupted run from its last good restart file.

The deck writes ``restart.STEP`` every ``run.restart_interval_us``.  To resume:

1. pick the newest restart file that LAMMPS can read (one cut short by a kill is skipped);
2. cut the trajectory back to the frames before that step (the resumed run writes
   the frame of its first step again), and keep the old log as ``log.segment-K.lammps``
   (the manifest's ``segments`` list says from which step each began);
3. write ``in.resume.lammps``: ``read_restart``, the same pair style with ``resume`` (its
   first evaluation uses the vest, rho and esph the interrupted run evaluated at that
   step, kept in the restart file, so that the run continues as if never stopped),
   ``dump_modify append yes`` and ``run N upto``.
"""
from __future__ import annotations

import logging
import os
import re
from pathlib import Path

from ..errors import LammpsRunError, ScenarioError
from ..io import atomic_write_text
from ..rundir import make_particles, read_manifest, update_manifest
from ..scenario import Scenario

log = logging.getLogger(__name__)

RESUME_DECK = "in.resume.lammps"
#: the status of a folder that continues a finished run past its end, not yet run (engine.extend)
EXTENDING = "extending"
_RESTART = re.compile(r"^restart\.(\d+)$")


def restart_files(run_dir: Path) -> list[tuple[int, Path]]:
    """(step, path) of the run folder's restart.STEP files, oldest first."""
    out = []
    for p in Path(run_dir).iterdir():
        m = _RESTART.match(p.name)
        if m:
            out.append((int(m.group(1)), p))
    return sorted(out)


def readable_restart(path: Path) -> bool:
    """True if LAMMPS reads the restart file (a file cut short by a kill is not)."""
    from .session import open_lammps, run_commands

    lmp = open_lammps()
    try:
        run_commands(lmp, f"read_restart {path}")
        return True
    except LammpsRunError as exc:
        log.warning("restart file %s is unreadable (%s); trying an older one", path.name, exc)
        return False
    finally:
        lmp.close()


def pid_alive(pid) -> bool:
    """Whether a process of that id is running here (False for no id)."""
    try:
        os.kill(int(pid), 0)
    except (OSError, TypeError, ValueError):
        return False
    return True


def check_resumable(run_dir: Path) -> dict:
    m = read_manifest(run_dir)
    status = m.get("status")
    if status == "finished":
        raise ScenarioError(f"{run_dir} has finished; nothing to resume")
    if status == "running" and pid_alive(m.get("pid")) and int(m.get("pid")) != os.getpid():
        raise ScenarioError(f"{run_dir} is being run by process {m['pid']}; wait for it or stop it first")
    if status not in ("running", "failed", EXTENDING):
        raise ScenarioError(f"{run_dir} has status {status!r}; only an interrupted or failed run, or one written "
                            "to extend a finished run, can be resumed")
    if m.get("engine", "lammps") != "lammps":
        raise ScenarioError(f"{run_dir} was run by the {m.get('engine')} engine; --resume is for LAMMPS runs")
    return m


def truncate_dump(path: Path, before_step: int) -> int:
    """Keep the dump's frames with a step < before_step (and nothing of a frame cut short); returns
    the number of frames kept."""
    if not path.is_file():
        return 0
    lines = path.read_text().splitlines(keepends=True)
    starts = [i for i, line in enumerate(lines) if line.startswith("ITEM: TIMESTEP")]
    keep_to, kept = 0, 0
    for k, i in enumerate(starts):
        end = starts[k + 1] if k + 1 < len(starts) else len(lines)
        try:
            step = int(lines[i + 1])
            n = int(lines[i + 3])
        except (IndexError, ValueError):
            break
        complete = end - i == 9 + n
        if step >= before_step or not complete:
            break
        keep_to, kept = end, kept + 1
    atomic_write_text(path, "".join(lines[:keep_to]))
    return kept


def prepare_resume(run_dir: Path) -> tuple[int, str]:
    """Choose the restart file, cut the dump back, write the resume deck; returns (step, deck name)."""
    from .deck import render_deck

    check_resumable(run_dir)
    candidates = restart_files(run_dir)
    if not candidates:
        raise ScenarioError(f"{run_dir} has no restart file yet; run it again from the start with --force")
    for step, path in reversed(candidates):
        if readable_restart(path):
            break
    else:
        raise ScenarioError(f"{run_dir}: none of its restart files is readable; run it again with --force")
    scenario = Scenario.load(run_dir / "scenario.toml")
    if scenario.numerics.pair_style != "tabeos":
        log.warning("%s: pair style %s does not keep its evaluated state; the resumed run continues "
                    "close to, not exactly as, an uninterrupted one", run_dir, scenario.numerics.pair_style)
    kept = truncate_dump(run_dir / "traj.lammpstrj", step)
    manifest = read_manifest(run_dir)
    segments = list(manifest.get("segments", []))
    log_file = run_dir / "log.lammps"
    if log_file.is_file():
        first = int(manifest.get("resumed_from_steps", [0])[-1]) if manifest.get("resumed_from_steps") else 0
        name = f"log.segment-{len(segments)}.lammps"
        os.replace(log_file, run_dir / name)
        segments.append({"log": name, "first_step": first})
    update_manifest(run_dir, segments=segments,
                    resumed_from_steps=list(manifest.get("resumed_from_steps", [])) + [step])
    deck = render_deck(scenario, make_particles(scenario), resume_from=path.name, resume_step=step)
    atomic_write_text(run_dir / RESUME_DECK, deck)
    log.info("%s: resuming from %s (step %d); %d dump frames kept", run_dir, path.name, step, kept)
    return step, RESUME_DECK


def thermo_of_segments(run_dir: Path, parse) -> list[dict]:
    """Thermo rows of the interrupted segments, each from its first step up to where the next
    segment took over (``parse``: the log parser)."""
    m = read_manifest(run_dir)
    segments = m.get("segments", [])
    starts = [int(s["first_step"]) for s in segments] + [int(m["resumed_from_steps"][-1])]
    rows = []
    for k, seg in enumerate(segments):
        path = Path(run_dir) / seg["log"]
        if path.is_file():
            rows += [r for r in parse(path.read_text()) if starts[k] <= r["Step"] < starts[k + 1]]
    return rows
