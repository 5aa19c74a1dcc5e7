"""The NumPy reference solver: its independence, its kernels, and agreement with the LAMMPS path."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from lammps_drops import crossval as cv
from lammps_drops.errors import ReferenceRunError
from lammps_drops.eos import make_eos, read_table
from lammps_drops.reference import KERNELS, PairList, PairOptions, Solver, State, make_kernel

ROOT = Path(__file__).resolve().parents[1]


def test_reference_imports_neither_lammps_nor_the_lammps_path():
    code = r"""
import sys, importlib.abc
class Block(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path, target=None):
        if name == "lammps" or name.startswith("lammps.") or name.startswith("lammps_drops.engine"):
            raise ImportError(f"blocked: {name}")
sys.meta_path.insert(0, Block())
from lammps_drops.presets import preset
from lammps_drops.reference.run import make_solver
s = make_solver(preset("coalescence").with_overrides({"numerics.particles": 4000}))
s.run(2)
bad = [m for m in sys.modules if m == "lammps" or m.startswith("lammps_drops.engine") or m.startswith("lammps_drops.crossval")]
assert not bad, bad
print("ok", len(s.state))
"""
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("ok")


# ----------------------------------------------------------------------------- kernels

@pytest.mark.parametrize("name", KERNELS)
def test_kernel_normalised_and_gradient_consistent(name):
    k, H = make_kernel(name), 2.0
    r = np.linspace(0.0, H, 200_001)
    integral = np.trapezoid(4 * np.pi * r**2 * k.w(r, H), r)
    # trapezoid rule on 2e5 intervals: error ~ (H/2e5)^2, far below 1e-8
    assert abs(integral - 1.0) < 1e-8
    rr = np.linspace(0.05, 0.95 * H, 50)
    eps = 1e-6
    dwdr = (k.w(rr + eps, H) - k.w(rr - eps, H)) / (2 * eps)
    # central difference: O(eps^2) truncation plus 1e-16/eps round-off, relative to |dW/dr|
    assert np.allclose(k.f(rr, H) * rr, dwdr, rtol=1e-7, atol=1e-9)
    assert np.all(k.w(np.array([H, 1.5 * H]), H) == 0) and np.all(k.f(np.array([H, 1.5 * H]), H) == 0)
    assert np.isfinite(k.f(np.array([0.0]), H)).all()


# ----------------------------------------------------------------------------- one evaluation

@pytest.fixture(scope="module")
def drops_state():
    return cv.perturbed_drops(600, seed=11)


@pytest.mark.parametrize("case", cv.evaluation_cases(), ids=lambda c: f"{c.kernel}-{c.viscosity}-{c.eos}")
def test_one_evaluation_matches_lammps(tmp_path, drops_state, case):
    err = cv.compare_one_evaluation(case, drops_state, tmp_path)
    # table interpolation (<= 4e-13 of A1) and summation order are the only differences
    for key in ("f", "drho", "desph"):
        assert err[key] < 1e-9, (key, err)
    # the surface energy sigma A: a sum over particles of |n_i|, so round-off only
    assert err["pe"] < 1e-11 if case.viscosity != "artificial" else err["pe"] == 0.0, err
    assert err["rms_f"] > 0 and 0.2 < err["tension_fraction"] < 0.8  # forces are not zero; both branches


def test_one_evaluation_with_the_tension_limit_matches_lammps(tmp_path):
    """The tension-limited EOS (numerics.pressure_floor_kpa): the plugin reads its table, the reference
    the formula; with every option on and the densities in tension deep below the knee (0.80-0.95
    rho0, where the table is exact to 1e-9 of the floor, tests/test_eos.py) or in compression, they
    agree as any other EOS does: table interpolation and summation order only."""
    from dataclasses import replace as dc_replace

    from lammps_drops.eos import TensionLimitedEOS

    eos = TensionLimitedEOS(base=make_eos("tait", c0_ref=40.0), floor_kpa=-9.6)
    p = cv.perturbed_drops(600, seed=12)
    rng = np.random.default_rng(5)
    tension = rng.uniform(size=len(p.rho)) < 0.5
    rho = np.where(tension, rng.uniform(0.80, 0.95, len(p.rho)), rng.uniform(1.0, 1.02, len(p.rho)))
    p = dc_replace(p, rho=rho)
    opt = cv.EvalCase("wendland", "newtonian", "tait").options(p.spacing_um)
    lam = cv.lammps_state(p, opt, eos, tmp_path)
    ref = cv.reference_evaluation(p, opt, eos)
    for key in ("f", "drho", "desph"):
        assert cv.rel_error(lam[key], ref[key]) < 1e-9, key
    pressure = eos.pressure(rho)
    assert np.all(pressure[tension] < 0.99 * eos.floor_kpa)  # at the floor, not the base EOS's -70 to -180 kPa


def test_cavitation_keeps_a_stretched_liquids_density_and_both_engines_agree(tmp_path):
    """A ball of liquid expanding (v = k x) at the tension limit: the continuity equation lowers every
    density, and with the cavitation density (the tension limit's) fix sph/drops and the reference
    stop it there, step for step alike (round-off); without it the densities fall below."""
    from dataclasses import replace as dc_replace

    from lammps_drops.eos import TensionLimitedEOS
    from lammps_drops.geometry import ParticleSet, lattice_points

    eos = TensionLimitedEOS(base=make_eos("tait", c0_ref=40.0), floor_kpa=-9.6)
    rcav = eos.cavitation_density()
    assert 0.98 < rcav < 0.99   # Tait at c0 40 m/s: P_b = -19.2 kPa at 0.9875 rho0
    x = lattice_points("sc", 1.0, 4.0)
    x = x[np.linalg.norm(x, axis=1) <= 4.0]
    n = len(x)
    p = ParticleSet(x_um=x, v_mps=0.2 * x, drop=np.zeros(n, dtype=np.int64), mass_pg=1.0,
                    rho=np.full(n, 0.99), e=np.zeros(n), spacing_um=1.0)   # div v = 0.6 per us
    opt = PairOptions(support_um=2.6, kernel="wendland", alpha=0.02, delta=0.1, rho_min=0.5, rho_max=1.5,
                      cavitation_rho=rcav)
    steps, dt = 40, 1e-3   # continuity alone would take the interior to 0.99 exp(-0.6 x 0.04) = 0.9665
    lam = cv.lammps_state(p, opt, eos, tmp_path / "lammps", steps=steps, dt_us=dt)
    # these densities lie at the limit's knee, where the plugin's table and the formula differ by up
    # to 1e-4 of the floor (tests/test_eos.py): the reference evaluates the same table here
    table = read_table(tmp_path / "lammps" / "eos.table")

    class TableEOS:
        rho0, c0 = eos.rho0, eos.c0

        @staticmethod
        def pressure(rho, e=None):
            return table.evaluate(rho, e)[0]

        @staticmethod
        def sound_speed_sq(rho, e=None):
            return table.evaluate(rho, e)[1]

    ref = cv.reference_steps(p, opt, TableEOS, steps, dt_us=dt)
    for key in ("x", "v", "rho", "esph"):
        assert cv.rel_error(lam[key], ref[key]) < 1e-12, key   # summation order only
    assert lam["rho"].min() >= rcav and np.count_nonzero(lam["rho"] == rcav) > n // 2
    free = cv.reference_steps(p, dc_replace(opt, cavitation_rho=0.0), TableEOS, steps, dt_us=dt)
    assert free["rho"].min() < rcav - 0.01


def test_reference_matches_builtin_sph_taitwater(tmp_path, drops_state):
    """Against LAMMPS's own style, not ours: Lucy kernel, Tait EOS, constant c0, alpha only."""
    from lammps_drops.engine.datafile import system_commands, write_data_file
    from lammps_drops.engine.session import open_lammps, run_commands

    c0, alpha, H = 1483.2, 0.3, 2.6
    eos = make_eos("tait", c0_ref=c0)
    opt = PairOptions(support_um=H, kernel="lucy", alpha=alpha, csound_mps=c0)
    ref = cv.reference_evaluation(drops_state, opt, eos)
    write_data_file(tmp_path / "p.data", drops_state, margin_um=2 * H)
    lmp = open_lammps()
    try:
        run_commands(lmp, system_commands(tmp_path / "p.data") + f"pair_style sph/taitwater\npair_coeff 1 1 1.0 {c0} {alpha} {H}\n"
                     "fix integrate all sph\nrun 0\n")
        lam = {k: cv._sorted(lmp, k) for k in ("f", "drho", "desph")}
    finally:
        lmp.close()
    for key in ("f", "drho", "desph"):
        assert cv.rel_error(lam[key], ref[key]) < 1e-9, key  # summation order only (exact Tait on both sides)


# ----------------------------------------------------------------------------- trajectories

def test_head_on_collision_matches_lammps(tmp_path):
    sc = cv.head_on_scenario(600, steps=90, dump_every=30, reinit_every=20)
    lam, ref = cv.run_both(sc, tmp_path)
    rows = cv.compare_dumps(lam, ref)
    assert [r["step"] for r in rows] == [0, 30, 60, 90]
    for r in rows:
        # the bounds for 500 steps; 90 steps with 4 re-initialisations stay at round-off
        assert r["dx_spacing"] < 1e-7 and r["drho_rel"] < 1e-8, r
    assert rows[-1]["moved_spacing"] > 0.1  # the drops did move (0.24 spacings)
    assert json.loads((ref / "manifest.json").read_text())["engine"] == "reference"


@pytest.mark.parametrize("mode", ["shepard", "sum"])
def test_density_reinitialisation_matches_lammps(tmp_path, mode):
    # re-initialised every step; the plain sum (Eq. 5) lowers surface densities (docs/equations.md),
    # so a wider table, and few steps: at this resolution it collapses the surface within 40 steps
    # in both engines
    # the collapse flings surface particles at Mach 0.5 by step 3 (the Mach guard's 0.3 would stop
    # it); the comparison is of the two engines, so the guard is lifted knowingly
    sc = cv.head_on_scenario(600, steps=6, dump_every=3, reinit_every=1, reinit_mode=mode, table_rho_min=0.25,
                             mach_limit=1.0)
    lam, ref = cv.run_both(sc, tmp_path)
    rows = cv.compare_dumps(lam, ref)
    for r in rows:
        assert r["dx_spacing"] < 1e-10 and r["drho_rel"] < 1e-10, r  # 6 steps: round-off, with margin
    from lammps_drops.analysis import frames

    rho = list(frames(ref))[-1].rho
    # the two modes did act, differently: the plain sum lacks the kernel's outer part at the surface
    if mode == "sum":
        assert rho.min() < 0.9
    else:
        assert np.max(np.abs(rho - 1.0)) < 0.01  # compression at the contact only (2e-3)


def _small_solver(**opt):
    s = cv.perturbed_drops(300, seed=5, speed_mps=3.0, e_scale=0.0)
    state = State.from_particles(s)
    options = PairOptions(support_um=2.6, kernel="cubic", rho_min=0.5, rho_max=1.5, **opt)
    return Solver(state, options, make_eos("paper"), dt_us=2e-5, skin_um=0.3)


def test_reference_conserves_momentum_and_energy():
    solver = _small_solver(alpha=0.1, beta=0.1, mu=1.0, astress_eps=0.2, astress_dp_um=1.0)
    s = solver.state
    p0 = (s.mass[:, None] * s.v).sum(axis=0)
    e0 = s.kinetic_energy() + s.internal_energy()
    solver.run(200)
    p1 = (s.mass[:, None] * s.v).sum(axis=0)
    scale = np.sum(s.mass * np.linalg.norm(s.v, axis=1))
    assert np.max(np.abs(p1 - p0)) / scale < 1e-12  # pairwise antisymmetric forces: round-off
    # fix sph's energy error is O(dt^3) per unit time (docs/equations.md); at dt 2e-5 us about 1e-7
    assert abs(s.kinetic_energy() + s.internal_energy() - e0) / e0 < 1e-5
    assert solver.pairs.builds >= 1


def test_reference_stops_when_density_leaves_the_range():
    solver = _small_solver()
    solver.state.rho[7] = 1.7
    with pytest.raises(ReferenceRunError, match="atom 8 has density 1.7"):
        solver.setup()


def test_pair_list_rebuilds_only_beyond_half_the_skin():
    x = np.random.default_rng(0).uniform(0, 5, (200, 3))
    pl = PairList(1.0, 0.4)
    assert pl.update(x) and pl.builds == 1
    assert not pl.update(x + 0.11)  # everyone moved 0.11 sqrt(3) = 0.19 < skin/2 = 0.2: list still valid
    y = x.copy()
    y[3, 0] += 0.21  # one particle beyond skin/2
    assert pl.update(y) is True and pl.builds == 2


# ----------------------------------------------------------------------------- the CLI

def test_cli_runs_the_reference_engine(tmp_path):
    from lammps_drops.analysis import frames
    from lammps_drops.cli import main

    out = tmp_path / "run"
    rc = main(["run", "coalescence", "--engine", "reference", "-o", str(out), "--no-progress",
               "--set", "numerics.particles=4000", "--set", "run.end_time_us=0.005"])
    assert rc == 0
    m = json.loads((out / "manifest.json").read_text())
    assert m["status"] == "finished" and m["engine"] == "reference"
    fr = list(frames(out))
    assert fr[0].step == 0 and fr[-1].step == m["steps"]["total"] - m["steps"]["total"] % m["steps"]["dump"]
    assert np.all(fr[-1].rho > 0.9) and (out / "final.dump").is_file() and (out / "thermo.csv").is_file()
    assert main(["run", "coalescence", "--engine", "reference", "--np", "2", "-o", str(tmp_path / "x")]) == 2


@pytest.mark.slow
def test_cross_validation_study_tiny(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "validation" / "cross_validation" / "run.py"), "--tiny",
                        "--out", str(tmp_path)], capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr[-3000:]
    text = (tmp_path / "RESULTS.md").read_text()
    assert "**NO**" not in text and "(d) The same collision, LAMMPS on 2 MPI ranks" in text
    assert (tmp_path / "collision.png").stat().st_size > 10_000
