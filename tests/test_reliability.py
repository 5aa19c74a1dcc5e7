"""Blow-ups stop with what, where and what to change; LAMMPS warnings become log records;
more bad inputs are refused before any LAMMPS work."""
from __future__ import annotations

import json
import logging

import numpy as np
import pytest

from lammps_drops.cli import main
from lammps_drops.errors import LammpsRunError, ScenarioError
from lammps_drops.presets import preset

from conftest import random_cloud, system_commands, tait_table

TINY = ["--set", "numerics.particles=4000"]


@pytest.mark.parametrize("path,value,message", [
    ("numerics.courant_limit", 0.2, r"numerics\.courant_limit = 0\.2: must be > 0\.25"),
    ("run.dump_digits", 20, r"run\.dump_digits = 20: must be <= 17"),
    ("run.restart_interval_us", -1.0, r"run\.restart_interval_us = -1\.0: must be > 0"),
    ("numerics.table_rho_max", 1.1, r"numerics\.table_\*: .*no node at the branch point rho = 1\.0"),
    ("numerics.particles", 10**9, r"numerics\.particles = 1000000000: must be <= "),
    ("drops[2].diameter_um", "30 um", r"drops\[2\]\.diameter_um = '30 um': must be a number"),
    ("material.eos_params", {"A2": -1e8}, r"material \(eos 'paper', eos_params \{'A2': -100000000\.0\}\).*c\^2 <= 0 for rho in \[1\.01"),
])
def test_more_bad_fields_are_refused(path, value, message):
    with pytest.raises(ScenarioError, match=message):
        preset("coalescence").with_overrides({path: value})


def test_a_blow_up_stops_with_atom_time_and_advice(tmp_path, caplog):
    out = tmp_path / "blow"
    fast = [f"--set=drops[{k}].speed_mps=300" for k in range(3)]
    rc = main(["run", "coalescence", "-o", str(out), "--no-progress", *TINY, "--set", "numerics.table_rho_max=1.1",
               "--set", "numerics.table_n=2401", "--set", "run.end_time_us=0.05", *fast])
    assert rc == 3
    m = json.loads((out / "manifest.json").read_text())
    assert m["status"] == "failed"
    assert "outside the EOS table range [0.5, 1.1]" in m["reason"] and "at step" in m["reason"]
    assert "widen numerics.table_rho_min/table_rho_max" in m["reason"] and "atom " in m["reason"]
    assert "outside the EOS table range" in caplog.text
    from lammps_drops.analysis import frames

    fr = list(frames(out))  # what was written before the stop stays readable
    assert fr[0].step == 0 and len(fr[0].x) == m["particles"]
    from lammps_drops.io import read_thermo_csv

    rows = read_thermo_csv(out / "thermo.csv")  # and so are the thermo rows it printed
    stopped_at = int(m["reason"].split("at step ")[1].split()[0].rstrip(":,"))
    assert rows[0]["Step"] == 0 and 0 < rows[-1]["Step"] <= stopped_at


def test_courant_check_names_the_atom(tmp_path, lmp):
    from lammps_drops.engine.datafile import write_data_file
    from lammps_drops.engine.session import run_commands

    cloud = random_cloud(300, vel=5.0)
    write_data_file(tmp_path / "c.data", cloud, margin_um=3.0)
    tait_table(tmp_path / "t.table")
    fastest = int(np.argmax(np.linalg.norm(cloud.v_mps, axis=1))) + 1
    with pytest.raises(LammpsRunError, match=rf"Courant number .* > 0\.5 at atom {fastest} .*lower numerics\.cfl"):
        # csound constant: the fastest particle has the largest c + |v|
        run_commands(lmp, system_commands(str(tmp_path / "c.data")) +
                     f"pair_style sph/tabeos {tmp_path}/t.table kernel lucy csound 1000 courant 0.5 1.0\n"
                     "pair_coeff * * 2.4\nfix integrate all sph\ntimestep 5e-4\nrun 1\n")


def test_lammps_warnings_become_log_records(tmp_path, caplog):
    from lammps_drops.engine.runner import _log_lammps_warnings

    (tmp_path / "log.lammps").write_text("Step Time\nWARNING: Proc sub-domain size < neighbor skin (src/domain.cpp:1)\n"
                                         "WARNING: Proc sub-domain size < neighbor skin (src/domain.cpp:1)\n")
    with caplog.at_level(logging.WARNING):
        _log_lammps_warnings(tmp_path)
    assert caplog.text.count("Proc sub-domain size < neighbor skin") == 1
