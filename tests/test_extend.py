"""Extending a finished run: the same scenario run longer continues from the finished run's last
restart file and ends where a run to the longer end from t = 0 ends."""
from __future__ import annotations

import hashlib
import json
import subprocess
import sys

import numpy as np
import pytest

from lammps_drops.engine.extend import check_extension, prepare_extension
from lammps_drops.errors import ScenarioError
from lammps_drops.io import read_thermo_csv
from lammps_drops.presets import preset
from lammps_drops.rundir import generate

SET = ["--set", "numerics.particles=4000", "--set", "run.restart_interval_us=0.01", "--set", "run.dump_digits=17",
       "--set", "run.thermo_interval_us=0.0003",
       "--set", "run.dump_interval_us=0.005"]


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "lammps_drops.cli", *args], capture_output=True, text=True,
                          timeout=600)


def _digest(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


@pytest.mark.slow
def test_extended_run_ends_where_a_longer_run_ends(tmp_path):
    short, longer, whole = tmp_path / "short", tmp_path / "longer", tmp_path / "whole"
    assert _cli("run", "coalescence", "-o", str(whole), "--no-progress", *SET, "--set", "run.end_time_us=0.06"
                ).returncode == 0
    assert _cli("run", "coalescence", "-o", str(short), "--no-progress", *SET, "--set", "run.end_time_us=0.03"
                ).returncode == 0
    before = {p.name: _digest(p) for p in short.iterdir() if p.is_file()}
    r = _cli("extend", str(short), "--end-time-us", "0.06", "-o", str(longer), "--no-progress")
    assert r.returncode == 0, r.stderr[-2000:]
    assert {p.name: _digest(p) for p in short.iterdir() if p.is_file()} == before  # the finished run is kept

    m = json.loads((longer / "manifest.json").read_text())
    s = json.loads((short / "manifest.json").read_text())
    assert m["status"] == "finished" and m["extended_from"]["scenario_hash"] == s["scenario_hash"]
    assert m["scenario_hash"] == json.loads((whole / "manifest.json").read_text())["scenario_hash"]
    # resumed from the short run's last restart file (step 82 of its 109, restart every 41)
    assert m["resumed_from_steps"] == [max(int(p.name.split(".")[1]) for p in short.glob("restart.*"))]
    a, b = np.loadtxt(whole / "final.dump", skiprows=9), np.loadtxt(longer / "final.dump", skiprows=9)
    # as a resumed run: the rebuilt neighbour list's summation order, round-off (1e-15) grown over
    # the last half of the run, not 1e-10 (tests/test_resume.py)
    assert np.max(np.abs(a[:, 2:5] - b[:, 2:5])) / m["spacing_um"] < 1e-10
    assert np.max(np.abs(a[:, 5:8] - b[:, 5:8])) / np.max(np.abs(a[:, 5:8])) < 1e-10
    assert np.max(np.abs(a[:, 8] / b[:, 8] - 1)) < 1e-10
    # the trajectory and thermo hold the whole run from t = 0, as the uninterrupted longer run's
    ta, tb = read_thermo_csv(whole / "thermo.csv"), read_thermo_csv(longer / "thermo.csv")
    assert [r["Step"] for r in ta] == [r["Step"] for r in tb]
    assert np.allclose([r["v_etot"] for r in ta], [r["v_etot"] for r in tb], rtol=1e-9)
    steps = lambda p: [int(x.split()[0]) for x in p.read_text().split("ITEM: TIMESTEP\n")[1:]]
    assert steps(whole / "traj.lammpstrj") == steps(longer / "traj.lammpstrj")
    # a finished extension is a finished run: extending it again needs a later end still
    r = _cli("extend", str(longer), "--end-time-us", "0.05", "-o", str(tmp_path / "again"))
    assert r.returncode == 2 and "run.end_time_us = 0.05" in r.stderr


def test_check_extension_names_what_differs():
    sc = preset("coalescence")
    m = {"scenario_hash": sc.content_hash()}
    keep = {"run.dump_interval_us": sc.run.dump_interval_us, "run.thermo_interval_us": sc.run.thermo_interval_us}
    longer = sc.with_overrides({"run.end_time_us": 2 * sc.run.end_time_us, "name": "renamed", **keep})
    check_extension(m, sc, longer)  # name and end time may differ
    with pytest.raises(ScenarioError, match=r"\(run.dump_interval_us, run.thermo_interval_us\)"):
        check_extension(m, sc, sc.with_overrides({"run.end_time_us": 2 * sc.run.end_time_us}))  # intervals follow
    with pytest.raises(ScenarioError, match=r"run.end_time_us = .*must end after"):
        check_extension(m, sc, sc)
    other = longer.with_overrides({"numerics.alpha": sc.numerics.alpha + 0.01, "run.dump_interval_us": 0.001})
    with pytest.raises(ScenarioError, match=r"numerics.alpha, run.dump_interval_us\)"):
        check_extension(m, sc, other)
    with pytest.raises(ScenarioError, match="scenario_hash"):
        check_extension({"scenario_hash": "0" * 16}, sc, longer)


def test_prepare_extension_refuses_what_it_cannot_extend(tmp_path):
    sc = preset("coalescence").with_overrides({"numerics.particles": 4000})
    run = generate(sc, tmp_path / "g")
    longer = sc.with_overrides({"run.end_time_us": 2 * sc.run.end_time_us, "run.dump_interval_us": sc.run.dump_interval_us,
                                "run.thermo_interval_us": sc.run.thermo_interval_us})
    with pytest.raises(ScenarioError, match="status 'generated'; only a finished run"):
        prepare_extension(run, longer, tmp_path / "x")
    m = json.loads((run / "manifest.json").read_text())
    (run / "manifest.json").write_text(json.dumps(dict(m, status="finished", engine="lammps")))
    with pytest.raises(ScenarioError, match="a folder of its own"):
        prepare_extension(run, longer, run)
    with pytest.raises(ScenarioError, match="no restart file"):
        prepare_extension(run, longer, tmp_path / "x")
    assert not (tmp_path / "x").exists()  # refused before anything is written
