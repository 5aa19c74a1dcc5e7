"""The plugin's CMake build (another LAMMPS's route, lammps_drops/engine/src/CMakeLists.txt), here
against the wheel's headers, runs a generated deck as the pip-built plugin does."""
from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

SRC = Path(__file__).resolve().parents[1] / "lammps_drops" / "engine" / "src"


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake is not installed (apt-get install cmake)")
def test_cmake_build_runs_a_deck_like_the_pip_build(tmp_path):
    import lammps

    from lammps_drops import generate, preset
    from lammps_drops.engine.plugin import mpi_library
    from lammps_drops.engine.runner import _in_dir, run_folder
    from lammps_drops.engine.session import open_lammps, run_commands

    headers = Path(lammps.__file__).parent / "include" / "lammps"
    mpi_h = mpi_library().parents[1] / "include"
    build = tmp_path / "build"
    for cmd in (["cmake", "-S", str(SRC), "-B", str(build), f"-DLAMMPS_HEADER_DIR={headers}",
                 f"-DMPI_INCLUDE_DIR={mpi_h}", "-DLAMMPS_VERSION_STRING=22 Jul 2025"],
                ["cmake", "--build", str(build), "-j2"]):
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
        assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    plugin = build / "dropsplugin.so"
    assert plugin.is_file()

    sc = preset("coalescence").with_overrides({"numerics.particles": 3500, "run.end_time_us": 0.02,
                                               "run.dump_digits": 17, "numerics.xsph_eps": 0.5})
    ours, theirs = generate(sc, tmp_path / "pip"), generate(sc, tmp_path / "cmake")
    run_folder(ours, progress=False)
    with _in_dir(theirs):  # the deck as it stands, with the CMake-built plugin loaded by hand
        lmp = open_lammps(log_file="log.lammps", load=False)
        try:
            run_commands(lmp, f"plugin load {plugin}\n" + (theirs / "in.lammps").read_text())
        finally:
            lmp.close()
    a, b = (np.loadtxt(p / "final.dump", skiprows=9) for p in (ours, theirs))
    # the same sources, compiled with setuptools' flags or CMake's: at most the last bits differ
    assert np.max(np.abs(a[:, 2:5] - b[:, 2:5])) < 1e-9
    assert np.max(np.abs(a[:, 8] / b[:, 8] - 1)) < 1e-12
