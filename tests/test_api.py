"""The public Python API, the README's Python example, velocity fields that run, progress in a log,
the movie, and the examples/ scripts."""
from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_public_names_import_without_loading_lammps():
    code = ("import sys; from lammps_drops import Scenario, Drop, Material, Numerics, RunControl, preset, generate, "
            "run, analyze, Run; assert 'lammps' not in sys.modules and 'mpi4py' not in sys.modules, sorted(sys.modules)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr


def test_readme_python_example_runs_as_written(tmp_path, monkeypatch):
    text = (ROOT / "README.md").read_text()
    block = re.search(r"## Python\n.*?```python\n(.*?)```", text, re.S).group(1)
    monkeypatch.chdir(tmp_path)
    exec(compile(block, "README.md", "exec"), {})
    from lammps_drops import Run

    r = Run(tmp_path / "runs" / "two-drops")
    assert r.status == "finished" and r.summary["regime"] in ("coalescence", "bouncing/separation", "flocculation")


def test_run_refuses_what_is_not_a_run_folder(tmp_path):
    from lammps_drops import Run, run
    from lammps_drops.errors import ScenarioError

    with pytest.raises(ScenarioError, match="not a run folder"):
        Run(tmp_path)
    with pytest.raises(ScenarioError, match="engine"):
        run(tmp_path, engine="gpu")


# ----------------------------------------------------------------------------- velocity fields

OMEGA = 2.0  # rad/us


def _spin(rel):
    return np.cross([0.0, 0.0, OMEGA], rel)


def _spinning_scenario(end_us=0.06):
    from lammps_drops import Drop, Numerics, RunControl, Scenario

    return Scenario(name="spin", drops=(Drop(centre_um=(0.0, 0.0, 0.0), diameter_um=10.0, velocity_field=_spin),),
                    numerics=Numerics(particles=2000),
                    run=RunControl(end_time_us=end_us, restart_interval_us=end_us / 6, dump_digits=17))


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "lammps_drops.cli", *args], capture_output=True, text=True, timeout=600)


@pytest.mark.slow
def test_velocity_field_generates_runs_resumes_and_reruns_with_lmp(tmp_path):
    from lammps_drops import Run, Scenario, generate
    from lammps_drops.engine.plugin import mpi_library
    from lammps_drops.engine.resume import readable_restart, restart_files

    sc = _spinning_scenario()
    whole, cut = generate(sc, tmp_path / "whole"), generate(sc, tmp_path / "cut")
    # the field is in the folder, and the folder's scenario reads back to the same hash
    assert (whole / "velocity_field.0.npy").is_file()
    back = Scenario.load(whole / "scenario.toml")
    assert back.content_hash() == json.loads((whole / "manifest.json").read_text())["scenario_hash"]
    # the particles start with the rigid rotation (particles.data velocities, m/s)
    data = (whole / "particles.data").read_text()

    def section(name, cols):  # rows of an Atoms / Velocities section, sorted by atom id
        body = data.split(f"\n{name}")[1].split("\n\n", 2)[1]
        rows = np.array([[float(w) for w in line.split()] for line in body.strip().splitlines()])
        return rows[np.argsort(rows[:, 0])][:, cols]

    x, v = section("Atoms", slice(5, 8)), section("Velocities", slice(1, 4))  # id type rho esph cv x y z
    np.testing.assert_allclose(v, _spin(x), atol=1e-12 * OMEGA * 5)
    assert _cli("run", str(whole), "--no-progress").returncode == 0
    # kill -9 after a restart file, resume, and end where the uninterrupted run ended
    proc = subprocess.Popen([sys.executable, "-m", "lammps_drops.cli", "run", str(cut), "--no-progress"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 300
    while len(restart_files(cut)) < 2 and proc.poll() is None and time.time() < deadline:
        time.sleep(0.02)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    if Run(cut).status == "finished":
        pytest.skip("the run finished before it could be killed")
    assert any(readable_restart(p) for _, p in restart_files(cut))
    r = _cli("run", str(cut), "--resume", "--no-progress")
    assert r.returncode == 0, r.stderr[-2000:]
    a, b = (np.loadtxt(p / "final.dump", skiprows=9) for p in (whole, cut))
    # as tests/test_resume.py: round-off of the rebuilt neighbour list's order, not 1e-10
    assert np.max(np.abs(a[:, 2:5] - b[:, 2:5])) < 1e-10 * 10.0
    # and the folder runs with the wheel's lmp as it stands
    env = dict(os.environ, LD_LIBRARY_PATH=str(mpi_library().parent))
    lmp = Path(sys.executable).with_name("lmp")
    r = subprocess.run([str(lmp), "-in", "in.lammps", "-log", "lmp.log", "-screen", "none"], cwd=whole,
                       capture_output=True, text=True, timeout=600, env=env)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    c = np.loadtxt(whole / "final.dump", skiprows=9)
    assert np.max(np.abs(a[:, 2:5] - c[:, 2:5])) < 1e-10 * 10.0


def test_with_overrides_keeps_a_python_field():
    sc = _spinning_scenario().with_overrides({"run.end_time_us": 0.01})
    assert sc.drops[0].velocity_field is _spin


# ----------------------------------------------------------------------------- progress and movie

def test_a_redirected_run_logs_a_dozen_progress_lines(tmp_path):
    log = tmp_path / "err.log"
    with open(log, "w") as err:
        r = subprocess.run([sys.executable, "-m", "lammps_drops.cli", "run", "coalescence", "-o", str(tmp_path / "r"),
                            "--set", "numerics.particles=3500", "--set", "run.end_time_us=0.05"],
                           stdout=subprocess.DEVNULL, stderr=err, timeout=600)
    assert r.returncode == 0
    text = log.read_text()
    lines = [ln for ln in text.splitlines() if "lammps_drops.progress" in ln]
    # one line per tenth of the run, the first and the last included: 11, never a redraw per update
    assert 2 <= len(lines) <= 12, lines
    assert "\r" not in text and "100 %" in lines[-1] and "steps/s" in lines[-1]


@pytest.mark.slow
def test_movie_of_the_coalescence_preset(tmp_path):
    from PIL import Image

    from lammps_drops import analyze, preset, run

    r = run(preset("coalescence").with_overrides({"numerics.particles": 4000}), tmp_path / "c", progress=False)
    summary = analyze(r, figures=False, movie=True)
    movie = Path(summary["movie"])
    assert movie.parent == r.path / "figures" and movie.suffix in (".mp4", ".gif")
    if movie.suffix == ".gif":
        im = Image.open(movie)
        assert im.n_frames == summary["frames"]
        im.seek(0)
        first = np.asarray(im.convert("RGB"), dtype=float)
        im.seek(im.n_frames - 1)
        last = np.asarray(im.convert("RGB"), dtype=float)
        assert np.mean(np.abs(first - last)) > 1.0  # the drops moved between the first and the last frame


@pytest.mark.slow
@pytest.mark.parametrize("script, args", [("two_drop_collision.py", []), ("rotating_drop.py", []),
                                          ("resolution_sweep.py", ["3500", "5000"])])
def test_examples_run(tmp_path, script, args):
    r = subprocess.run([sys.executable, str(ROOT / "examples" / script), str(tmp_path / "out"), *args],
                       capture_output=True, text=True, timeout=900, cwd=tmp_path)
    assert r.returncode == 0, r.stderr[-3000:]
    assert r.stdout.strip()
