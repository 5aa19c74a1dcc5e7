"""Nothing lost: kill -9 in the middle of a run, resume from the last restart file, and end where
an uninterrupted run ends."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from lammps_drops.engine.resume import readable_restart, restart_files, truncate_dump
from lammps_drops.errors import ScenarioError
from lammps_drops.io import read_thermo_csv

SET = ["--set", "numerics.particles=4000", "--set", "run.end_time_us=0.06", "--set", "run.restart_interval_us=0.01",
       "--set", "run.dump_digits=17", "--set", "run.dump_interval_us=0.005"]


def _cli(*args, **kw):
    return subprocess.run([sys.executable, "-m", "lammps_drops.cli", *args], capture_output=True, text=True,
                          timeout=600, **kw)


def _final(run_dir):
    # the run's own full-precision write_dump (id mol x y z vx vy vz rho esph), sorted by id
    return np.loadtxt(run_dir / "final.dump", skiprows=9)


@pytest.mark.slow
@pytest.mark.parametrize("scheme", ["ours", "paper"])
def test_kill_and_resume_ends_where_an_uninterrupted_run_ends(tmp_path, scheme):
    """With the paper's scheme too: the XSPH correction of the first step after the restart is
    recomputed from the stored state, so nothing of it needs to be in the restart file."""
    whole, cut = tmp_path / "whole", tmp_path / "cut"
    sets = [*SET, "--scheme", scheme]
    assert _cli("run", "coalescence", "-o", str(whole), "--no-progress", *sets).returncode == 0
    assert _cli("generate", "coalescence", "-o", str(cut), *sets).returncode == 0
    proc = subprocess.Popen([sys.executable, "-m", "lammps_drops.cli", "run", str(cut), "--no-progress"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 300
    while not (cut / "restart.123").exists() and proc.poll() is None and time.time() < deadline:
        time.sleep(0.05)
    os.kill(proc.pid, signal.SIGKILL)  # between restart files 123 and 164 (or later; then resume later)
    proc.wait()
    m = json.loads((cut / "manifest.json").read_text())
    if m["status"] == "finished":
        pytest.skip("the run finished before it could be killed")
    assert m["status"] == "running" and not (cut / "final.dump").exists()
    # the kill can land while restart.123 is being written: then the resume must skip it for the
    # one before (82); either way it takes the newest file LAMMPS can read
    newest = max(step for step, path in restart_files(cut) if readable_restart(path))
    assert newest >= 82
    r = _cli("run", str(cut), "--resume", "--no-progress")
    assert r.returncode == 0, r.stderr[-2000:]
    m = json.loads((cut / "manifest.json").read_text())
    assert m["status"] == "finished" and m["resumed_from_steps"] == [newest]

    a, b = _final(whole), _final(cut)
    spacing = m["spacing_um"]
    # the resumed run evaluates the state the killed one saw; only the rebuilt neighbour list's
    # summation order differs: round-off (1e-15) grown over the remaining 100 steps, not 1e-10
    assert np.max(np.abs(a[:, 2:5] - b[:, 2:5])) / spacing < 1e-10
    assert np.max(np.abs(a[:, 8] / b[:, 8] - 1)) < 1e-10
    assert np.max(np.abs(a[:, 5:8] - b[:, 5:8])) / np.max(np.abs(a[:, 5:8])) < 1e-10
    # the trajectory and thermo are whole: the same frames and rows as the uninterrupted run
    ta, tb = read_thermo_csv(whole / "thermo.csv"), read_thermo_csv(cut / "thermo.csv")
    assert [r["Step"] for r in ta] == [r["Step"] for r in tb]
    assert np.allclose([r["v_etot"] for r in ta], [r["v_etot"] for r in tb], rtol=1e-9)
    steps = lambda p: [int(x) for x in p.read_text().split("ITEM: TIMESTEP\n")[1:] for x in [x.split()[0]]]
    assert steps(whole / "traj.lammpstrj") == steps(cut / "traj.lammpstrj")
    # a second resume of a finished run is refused
    r = _cli("run", str(cut), "--resume")
    assert r.returncode == 2 and "nothing to resume" in r.stderr


def test_truncate_dump_drops_later_and_partial_frames(tmp_path):
    from lammps_drops.io.dump import format_frame

    cols = {"id": np.arange(1, 4), "mol": np.ones(3, int), **{k: np.zeros(3) for k in
            ("x", "y", "z", "vx", "vy", "vz", "rho", "esph", "e", "p")}}
    text = "".join(format_frame(s, np.zeros((3, 2)), cols) for s in (0, 10, 20, 30))
    p = tmp_path / "traj.lammpstrj"
    p.write_text(text + format_frame(40, np.zeros((3, 2)), cols)[:-30])  # a frame cut short by a kill
    assert truncate_dump(p, 20) == 2
    assert p.read_text() == "".join(format_frame(s, np.zeros((3, 2)), cols) for s in (0, 10))
    p.write_text(text + format_frame(40, np.zeros((3, 2)), cols)[:-30])
    assert truncate_dump(p, 1000) == 4  # the partial frame goes


def test_resume_refuses_what_it_cannot_resume(tmp_path):
    from lammps_drops.engine.runner import run_folder
    from lammps_drops.presets import preset
    from lammps_drops.rundir import generate

    run = generate(preset("coalescence").with_overrides({"numerics.particles": 4000}), tmp_path / "g")
    with pytest.raises(ScenarioError, match="status 'generated'"):
        run_folder(run, resume=True)
    m = json.loads((run / "manifest.json").read_text())
    m.update(status="running", pid=os.getpid() + 10**6)  # a dead process
    (run / "manifest.json").write_text(json.dumps(m))
    with pytest.raises(ScenarioError, match="no restart file yet"):
        run_folder(run, resume=True)


def test_two_runs_in_different_folders_do_not_interfere(tmp_path):
    short = SET[:2] + ["--set", "run.end_time_us=0.01"]
    procs = [subprocess.Popen([sys.executable, "-m", "lammps_drops.cli", "run", "coalescence", "-o",
                               str(tmp_path / name), "--no-progress", *short],
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE) for name in ("a", "b")]
    for p in procs:
        assert p.wait(timeout=300) == 0
    a, b = read_thermo_csv(tmp_path / "a" / "thermo.csv"), read_thermo_csv(tmp_path / "b" / "thermo.csv")
    assert a == b and len(a) > 2  # the same scenario, run at the same time: the same numbers
    for name in ("a", "b"):
        assert json.loads((tmp_path / name / "manifest.json").read_text())["status"] == "finished"
