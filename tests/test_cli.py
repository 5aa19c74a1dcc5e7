"""The CLI end to end on tiny runs: presets, new, generate, run (1 and 2 ranks), --set, lmp -in."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from lammps_drops.cli import main
from lammps_drops.engine.runner import parse_thermo
from lammps_drops.scenario import Scenario

TINY = ["--set", "numerics.particles=3500", "--set", "run.end_time_us=0.01"]


def test_presets_and_new(capsys):
    assert main(["presets"]) == 0
    out = capsys.readouterr().out
    names = ["flocculation", "coalescence", "fragmentation"]
    assert [line.split()[0] for line in out.splitlines()] == names + [f"water-{n}" for n in names] + ["binary"]
    assert main(["new", "fragmentation"]) == 0
    s = Scenario.from_toml(capsys.readouterr().out)
    assert s.name == "fragmentation"
    # the water family round-trips through TOML with its surface tension and reduced sound speed
    assert main(["new", "water-coalescence"]) == 0
    w = Scenario.from_toml(capsys.readouterr().out)
    # the reduced sound speed: 10 x the drops' largest relative speed (27.5 m/s, two drops closing
    # at 15 m/s each from directions 133 degrees apart), rounded up to 10 m/s
    assert w.material.surface_tension_npm == 0.072 and w.material.sound_speed_mps == 280.0
    assert w.eos().c0 == 280.0


def test_bad_input_exit_code_2(tmp_path, caplog):
    assert main(["generate", "coalescence", "-o", str(tmp_path / "x"), "--set", "drops[1].diameter_um=-3"]) == 2
    assert "drops[1].diameter_um = -3: must be > 0" in caplog.text
    assert not (tmp_path / "x").exists()  # nothing written before the error


def test_generate_then_run_serial_and_rerun_with_lmp(tmp_path):
    out = tmp_path / "run"
    assert main(["generate", "coalescence", "-o", str(out), *TINY]) == 0
    for f in ("in.lammps", "particles.data", "eos.table", "scenario.toml", "manifest.json"):
        assert (out / f).is_file(), f
    s = Scenario.load(out / "scenario.toml")
    assert s.numerics.particles == 3500 and s.run.end_time_us == 0.01
    assert main(["run", str(out), "--no-progress"]) == 0
    m = json.loads((out / "manifest.json").read_text())
    assert m["status"] == "finished" and m["lammps_wall_s"] > 0
    py_thermo = parse_thermo((out / "log.lammps").read_text())
    assert len(py_thermo) == m["steps"]["total"] // m["steps"]["thermo"] + 1
    # the same folder with the wheel's lmp: the same thermo output
    lmp = Path(sys.executable).parent / "lmp"
    env = {k: v for k, v in os.environ.items() if k != "LAMMPS_PLUGIN_PATH"}
    r = subprocess.run([str(lmp), "-in", "in.lammps", "-log", "lmp.log"], cwd=out, capture_output=True, text=True,
                       env=env, timeout=300)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    assert parse_thermo((out / "lmp.log").read_text()) == py_thermo
    # a finished folder is not overwritten without --force
    assert main(["generate", "coalescence", "-o", str(out), *TINY]) == 2
    assert main(["generate", "coalescence", "-o", str(out), *TINY, "--force"]) == 0


@pytest.mark.mpi
def test_run_two_ranks(tmp_path):
    out = tmp_path / "run2"
    assert main(["run", "coalescence", "-o", str(out), "--np", "2", "--no-progress", *TINY]) == 0
    m = json.loads((out / "manifest.json").read_text())
    assert m["status"] == "finished" and m["ranks"] == 2
    deck = (out / "in.lammps").read_text()
    assert "comm_style      tiled" in deck and "balance" in deck
    assert (out / "traj.lammpstrj").stat().st_size > 0
    # the same folder with the mpich wheel's mpirun and the wheel's lmp
    from lammps_drops.engine.plugin import mpi_bin
    from lammps_drops.engine.runner import mpi_env

    env = mpi_env()
    env.pop("LAMMPS_PLUGIN_PATH", None)
    env["PATH"] = str(Path(sys.executable).parent) + os.pathsep + env.get("PATH", "")
    r = subprocess.run([str(mpi_bin("mpirun")), "-np", "2", "lmp", "-in", "in.lammps", "-log", "lmp.log"], cwd=out,
                       capture_output=True, text=True, env=env, timeout=300)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    a, b = parse_thermo((out / "log.lammps").read_text()), parse_thermo((out / "lmp.log").read_text())
    assert len(a) == len(b) > 1
    for ra, rb in zip(a, b):  # thermo prints 10 digits; the runs differ in summation order only
        for k in ra:
            assert rb[k] == pytest.approx(ra[k], rel=1e-9, abs=1e-9), k


def test_lammps_error_is_reported_with_its_text(tmp_path, caplog):
    out = tmp_path / "bad"
    assert main(["generate", "coalescence", "-o", str(out), *TINY]) == 0
    deck = (out / "in.lammps").read_text().replace("kernel cubic", "kernel gauss")
    (out / "in.lammps").write_text(deck)
    assert main(["run", str(out), "--no-progress"]) == 3
    assert "unknown kernel gauss; allowed: cubic, lucy, wendland" in caplog.text
    m = json.loads((out / "manifest.json").read_text())
    assert m["status"] == "failed" and "unknown kernel gauss" in m["reason"]
