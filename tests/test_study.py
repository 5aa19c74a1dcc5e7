"""The studies' run helper (lammps_drops.study): a finished run is reused, an interrupted one continues."""
from __future__ import annotations

import json
import logging
import os

import numpy as np

from lammps_drops.presets import preset
from lammps_drops.rundir import read_manifest, update_manifest
from lammps_drops.study import interrupted_run, run_and_analyze, run_only


def test_an_interrupted_run_continues_from_its_restart_and_ends_where_it_would_have(tmp_path):
    """A study's run cut off while running (status 'running', its process gone) is resumed from
    its last restart file, not started again, and ends at the uninterrupted run's final state
    (exact restarts: round-off of a rebuilt neighbour list's summation order, grown over the
    steps after the restart, far below 1e-10 spacings); a run of another scenario in the folder
    is not taken for it."""
    sc = preset("coalescence").with_overrides({"numerics.particles": 4000, "run.end_time_us": 0.03,
                                               "run.restart_interval_us": 0.01, "run.dump_digits": 17})
    folder = tmp_path / "run"
    m = run_only(sc, folder)
    assert m["status"] == "finished"
    whole = np.loadtxt(folder / "final.dump", skiprows=9)
    (folder / "final.dump").unlink()
    update_manifest(folder, status="running", pid=2**22 + 12345)   # no such process
    assert interrupted_run(sc, folder)
    assert not interrupted_run(sc.with_overrides({"run.end_time_us": 0.04}), folder)
    m = run_only(sc, folder)
    assert m["status"] == "finished" and m["resumed_from_steps"]
    again = np.loadtxt(folder / "final.dump", skiprows=9)
    assert np.max(np.abs(again[:, 2:5] - whole[:, 2:5])) / m["spacing_um"] < 1e-10
    assert read_manifest(folder)["status"] == "finished"


def test_a_longer_run_continues_a_finished_shorter_one(tmp_path, caplog):
    """With ``extend_from`` a finished shorter run of the same scenario, the longer run resumes from
    that run's last restart file (the shorter folder kept); a shorter run of another scenario is
    not continued: the longer run starts at t = 0, saying why."""
    sc = preset("coalescence").with_overrides({"numerics.particles": 4000, "run.end_time_us": 0.02,
                                               "run.restart_interval_us": 0.01, "run.dump_interval_us": 0.005,
                                               "run.thermo_interval_us": 0.0005})
    longer = sc.with_overrides({"run.end_time_us": 0.03, "run.dump_interval_us": 0.005, "run.thermo_interval_us": 0.0005})
    short = tmp_path / "short"
    assert run_only(sc, short)["status"] == "finished"
    m = run_only(longer, tmp_path / "long", extend_from=short)
    assert m["status"] == "finished" and m["extended_from"]["folder"] == str(short.resolve())
    assert m["scenario_hash"] == longer.content_hash() and m["resumed_from_steps"]
    assert read_manifest(short)["status"] == "finished"
    other = longer.with_overrides({"numerics.alpha": sc.numerics.alpha + 0.01})
    m = run_only(other, tmp_path / "other", extend_from=short)
    assert m["status"] == "finished" and "extended_from" not in m and "resumed_from_steps" not in m
    assert "numerics.alpha" in caplog.text and "running from the start" in caplog.text


def test_a_summary_is_made_again_when_the_run_changed_after_it(tmp_path, caplog):
    """A run's summary is reused only while it is the analysis of the run as it stands: one written
    while the run had failed (the run resumed with a raised guard and finished since) or before its
    trajectory was last written is made again from the dumps, and then reused."""
    sc = preset("coalescence").with_overrides({"numerics.particles": 4000, "run.end_time_us": 0.02,
                                               "run.dump_interval_us": 0.01})
    folder = tmp_path / "run"
    first = run_and_analyze(sc, folder, figures_too=False)
    assert first["status"] == "finished"
    path = folder / "summary.json"

    def again():
        caplog.clear()
        with caplog.at_level(logging.INFO, logger="lammps_drops.study"):
            return run_and_analyze(sc, folder, figures_too=False), caplog.text

    s, text = again()
    assert "reusing the finished run" in text and s == first
    path.write_text(json.dumps(dict(first, status="failed", t_end_us=0.01)))
    s, text = again()
    assert "the summary is of the failed run" in text
    assert s["status"] == "finished" and s["t_end_us"] == first["t_end_us"]
    earlier = (folder / "traj.lammpstrj").stat().st_mtime - 5.0    # the summary made before the last dump
    os.utime(path, (earlier, earlier))
    s, text = again()
    assert "its trajectory is newer than the summary" in text and s["t_end_us"] == first["t_end_us"]
    s, text = again()
    assert "reusing the finished run" in text
