"""The sph/tabeos pair style against sph/taitwater, hand computation, conservation laws and errors."""
from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from lammps_drops.engine.datafile import write_data_file
from lammps_drops.engine.session import open_lammps, run_commands
from lammps_drops.errors import LammpsRunError
from lammps_drops.eos import make_eos, write_table
from lammps_drops.geometry import ParticleSet

from conftest import per_atom, random_cloud, system_commands, tait_table

C0 = 1483.2


def _evaluate(tmp_path, particles, pair_lines, steps=0, dt=1e-4, name="a"):
    """Run `steps` steps (0: one force evaluation) and return f, drho, desph, x, v, rho sorted by id."""
    data = tmp_path / f"{name}.data"
    write_data_file(data, particles, margin_um=3.0)
    lmp = open_lammps()
    try:
        run_commands(lmp, system_commands(str(data)) + pair_lines + f"""
fix integrate all sph
timestep {dt!r}
run {steps}
""")
        out = {k: per_atom(lmp, k) for k in ("f", "drho", "desph", "x", "v", "rho", "esph")}
    finally:
        lmp.close()
    return out


def _rel(a, b):
    """max |a - b| over the RMS of b: the error measure of per-atom fields."""
    return float(np.max(np.abs(a - b)) / np.sqrt(np.mean(b**2)))


@pytest.fixture(scope="module")
def cloud():
    return random_cloud(500, spacing=1.0, seed=3, jitter=0.1, vel=2.0, drho=2e-3)


def test_plugin_matches_sph_taitwater_one_evaluation(tmp_path, cloud):
    tait_table(tmp_path / "tait.table", c0=C0)
    H, alpha = 2.4, 0.3
    ours = _evaluate(tmp_path, cloud, f"pair_style sph/tabeos {tmp_path}/tait.table kernel lucy artificial {alpha} 0 "
                     f"csound {C0}\npair_coeff * * {H}\n")
    ref = _evaluate(tmp_path, cloud, f"pair_style sph/taitwater\npair_coeff * * 1.0 {C0} {alpha} {H}\n", name="b")
    # the table's interpolation error (about 1e-14 of A1 at 2001 nodes) and summation
    # order are the only differences: 1e-10 leaves four orders of margin
    for key in ("f", "drho", "desph"):
        assert _rel(ours[key], ref[key]) < 1e-10, key
    assert np.sqrt(np.mean(ref["f"] ** 2)) > 0  # the comparison is not of zeros


def test_plugin_matches_sph_taitwater_trajectory(tmp_path, cloud):
    tait_table(tmp_path / "tait.table", c0=C0)
    H, alpha = 2.4, 0.3
    kw = dict(steps=200, dt=2e-4)
    ours = _evaluate(tmp_path, cloud, f"pair_style sph/tabeos {tmp_path}/tait.table kernel lucy artificial {alpha} 0 "
                     f"csound {C0}\npair_coeff * * {H}\n", **kw)
    ref = _evaluate(tmp_path, cloud, f"pair_style sph/taitwater\npair_coeff * * 1.0 {C0} {alpha} {H}\n", name="b", **kw)
    # 200 steps let round-off differences grow, but far less than 1e-8 at this small Mach number
    assert np.max(np.abs(ours["x"] - ref["x"])) / cloud.spacing_um < 1e-8
    assert np.max(np.abs(ours["rho"] / ref["rho"] - 1)) < 1e-8
    assert _rel(ours["v"], ref["v"]) < 1e-8
    assert np.max(np.abs(ours["x"] - cloud.x_um)) > 1e-3 * cloud.spacing_um  # particles did move


# ----------------------------------------------------------------------------- hand computation

def _cubic(r, H):
    """Cubic B-spline with support H = 2h: W and (dW/dr)/r, written from Monaghan (1985)."""
    h = H / 2
    q = r / h
    sig = 1 / (math.pi * h**3)
    if q < 1:
        W = sig * (1 - 1.5 * q**2 + 0.75 * q**3)
        dW = sig / h * (-3 * q + 2.25 * q**2)
    elif q < 2:
        W = sig * 0.25 * (2 - q) ** 3
        dW = sig / h * (-0.75 * (2 - q) ** 2)
    else:
        W = dW = 0.0
    return W, dW / r


def test_two_particles_by_hand(tmp_path):
    """Two particles, paper EOS, artificial + Morris viscosity: forces from the written equations."""
    m, H = 0.8, 2.6
    xi, xj = np.array([0.0, 0.0, 0.0]), np.array([0.9, 0.3, -0.2])
    vi, vj = np.array([1.0, -0.5, 0.2]), np.array([-2.0, 0.4, 0.1])
    rhoi, rhoj = 1.002, 0.997
    ei, ej = 3.0, 5.0
    alpha, beta, mu = 0.2, 0.4, 1.3
    eos = make_eos("paper")
    write_table(eos, tmp_path / "paper.table")
    p = ParticleSet(x_um=np.array([xi, xj]), v_mps=np.array([vi, vj]), drop=np.array([0, 0]), mass_pg=m,
                    rho=np.array([rhoi, rhoj]), e=np.array([ei, ej]), spacing_um=1.0)
    out = _evaluate(tmp_path, p, f"pair_style sph/tabeos {tmp_path}/paper.table kernel cubic artificial {alpha} {beta} "
                    f"morris {mu}\npair_coeff * * {H}\n")

    dx = xi - xj
    r = np.linalg.norm(dx)
    _, wfd = _cubic(r, H)
    dv = vi - vj
    dvdr = dx @ dv
    Pi = eos.pressure(rhoi)
    Pj = eos.pressure(rhoj)
    ci, cj = math.sqrt(eos.sound_speed_sq(rhoi)), math.sqrt(eos.sound_speed_sq(rhoj))
    h = H / 2
    assert dvdr < 0  # approaching: the artificial viscosity acts
    muij = h * dvdr / (r * r + 0.01 * h * h)
    PI = (-alpha * 0.5 * (ci + cj) * muij + beta * muij**2) / (0.5 * (rhoi + rhoj))
    fpair = -m * m * (Pi / rhoi**2 + Pj / rhoj**2 + PI) * wfd
    fvisc = 2 * mu * m * m * wfd / (rhoi * rhoj)
    f_i = fpair * dx + fvisc * dv
    drho_i = m * dvdr * wfd
    de_i = -0.5 * (fpair * dvdr + fvisc * dv @ dv)
    # the table reproduces the paper's EOS to round-off; sums of two terms: 1e-12 relative
    np.testing.assert_allclose(out["f"][0], f_i, rtol=1e-12, atol=1e-12 * np.abs(f_i).max())
    np.testing.assert_allclose(out["f"][1], -f_i, rtol=1e-12, atol=1e-12 * np.abs(f_i).max())
    np.testing.assert_allclose(out["drho"], [drho_i, drho_i], rtol=1e-12)
    np.testing.assert_allclose(out["desph"], [de_i, de_i], rtol=1e-12)


# ----------------------------------------------------------------------------- conservation

@pytest.mark.parametrize("visc", ["none", "artificial", "morris", "both"])
def test_momentum_and_energy_conservation(tmp_path, visc):
    cloud = random_cloud(400, spacing=1.0, seed=5, jitter=0.05, vel=1.0, drho=0.0)
    write_table(make_eos("paper"), tmp_path / "paper.table")
    opts = {"none": "", "artificial": "artificial 0.5 1.0", "morris": "morris 2.0",
            "both": "artificial 0.5 1.0 morris 2.0"}[visc]
    data = tmp_path / "c.data"
    write_data_file(data, cloud, margin_um=3.0)
    lmp = open_lammps()
    try:
        run_commands(lmp, system_commands(str(data)) + f"""
pair_style sph/tabeos {tmp_path}/paper.table kernel cubic {opts}
pair_coeff * * 2.6
fix integrate all sph
compute esph all sph/e/atom
compute ie all reduce sum c_esph
thermo_style custom step ke c_ie
timestep 1e-5
run 0
""")
        m = cloud.mass_pg
        p0 = m * per_atom(lmp, "v").sum(axis=0)
        scale = m * np.linalg.norm(per_atom(lmp, "v"), axis=1).sum()
        e0 = lmp.get_thermo("ke") + lmp.extract_compute("ie", 0, 0)
        run_commands(lmp, "run 500")
        p1 = m * per_atom(lmp, "v").sum(axis=0)
        e1 = lmp.get_thermo("ke") + lmp.extract_compute("ie", 0, 0)
        moved = np.max(np.abs(per_atom(lmp, "x") - cloud.x_um))
    finally:
        lmp.close()
    # pairwise antisymmetric forces: momentum is conserved to round-off
    assert np.max(np.abs(p1 - p0)) < 1e-12 * scale
    # fix sph's energy error: over these 500 steps it fell as dt^3.3 (3.2e-5 at dt = 4e-5 us,
    # 3.2e-6 at 2e-5, the same with sph/taitwater); at dt = 1e-5 us it is a few 1e-7
    assert abs(e1 - e0) / e0 < 1e-6
    assert moved > 0.004  # the particles moved (um)


# ----------------------------------------------------------------------------- errors

def test_density_outside_table_is_an_error_naming_the_atom(tmp_path):
    cloud = random_cloud(100, seed=2)
    rho = cloud.rho.copy()
    rho[6] = 1.6  # table is 0.5..1.5
    bad = ParticleSet(cloud.x_um, cloud.v_mps, cloud.drop, cloud.mass_pg, rho, cloud.e, cloud.spacing_um)
    write_table(make_eos("paper"), tmp_path / "paper.table")
    with pytest.raises(LammpsRunError, match=r"atom 7 has density 1\.6 .* outside the EOS table range \[0\.5, 1\.5\]"):
        _evaluate(tmp_path, bad, f"pair_style sph/tabeos {tmp_path}/paper.table\npair_coeff * * 2.6\n")


def test_bad_keyword_lists_the_allowed_ones(tmp_path):
    write_table(make_eos("paper"), tmp_path / "paper.table")
    with pytest.raises(LammpsRunError, match="unknown keyword visc; allowed: kernel"):
        _evaluate(tmp_path, random_cloud(100), f"pair_style sph/tabeos {tmp_path}/paper.table visc 1\npair_coeff * * 2.6\n")


def test_wheel_lmp_finds_the_plugin_through_the_entry_point(tmp_path):
    write_table(make_eos("paper"), tmp_path / "paper.table")
    write_data_file(tmp_path / "c.data", random_cloud(100), margin_um=3.0)
    (tmp_path / "in.test").write_text(system_commands("c.data") + """
pair_style sph/tabeos paper.table
pair_coeff * * 2.6
fix integrate all sph
timestep 1e-4
run 5
""")
    lmp_exe = Path(sys.executable).parent / "lmp"
    env = {k: v for k, v in os.environ.items() if k not in ("LAMMPS_PLUGIN_PATH", "LD_LIBRARY_PATH")}
    r = subprocess.run([str(lmp_exe), "-in", "in.test"], cwd=tmp_path, capture_output=True, text=True, env=env,
                       timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "Loaded 1 plugins from" in r.stdout
    assert "Loop time" in r.stdout


@pytest.mark.parametrize("support, options", [
    (2.0, "kernel cubic artificial 0.1 0.05 astress 0.2 4 1.0 delta 0.1"),  # the presets' terms
    (3.0, "kernel cubic artificial 0.1 0.05 astress 0.2 4 1.0 delta 0.1"),  # 41 of 485 lists > one chunk (64)
    (2.6, "kernel wendland artificial 0.1 0 morris 1.0 tension 72"),  # the water presets' terms
    (2.6, "kernel lucy"),  # no optional term at all
])
def test_two_atom_types_give_what_one_gives(tmp_path, cloud, support, options):
    """The loops compiled for one atom type and one set of terms (constants hoisted, switched-off
    terms compiled out) and the general loop, which tests each switch at run time, do the same
    arithmetic: half the atoms of type 2, every pair coefficient equal."""
    write_table(make_eos("paper"), tmp_path / "paper.table")
    style = f"pair_style sph/tabeos {tmp_path}/paper.table {options}\n"
    one = _evaluate(tmp_path, cloud, style + f"pair_coeff * * {support}\n", name="one")
    data = tmp_path / "two.data"
    write_data_file(data, cloud, margin_um=3.0)
    text = data.read_text()
    assert "\n1 atom types\n" in text
    mass = float(cloud.mass_pg)
    data.write_text(text.replace("\n1 atom types\n", "\n2 atom types\n").replace("Masses\n\n", f"Masses\n\n2 {mass!r}\n", 1))
    lmp = open_lammps()
    try:
        run_commands(lmp, system_commands(str(data)) + f"set atom 1*{len(cloud) // 2} type 2\n" + style
                     + f"pair_coeff * * {support}\nfix integrate all sph\ntimestep 1e-4\nrun 0\n")
        assert lmp.extract_global("ntypes") == 2
        two = {k: per_atom(lmp, k) for k in ("f", "drho", "desph")}
    finally:
        lmp.close()
    for key in ("f", "drho", "desph"):
        # the same operations in the same order: on the portable build equal to the last bit (0.0);
        # built with LAMMPS_DROPS_CXXFLAGS=-march=native the compiler fuses multiply-adds differently
        # in the two instances (measured 8.8e-16): 1e-14 is some ten round-offs, a dropped term is O(1)
        assert _rel(two[key], one[key]) < 1e-14, key


def test_a_second_particle_size_keeps_its_spacing_constants(tmp_path, cloud):
    """astress and shift take DP, type 1's spacing; a type pair with another support uses DP scaled by its
    support over type 1's, so that W(dp) is the same share of W(0) for each.  A cloud of type-2 particles
    (support 2.6, below DP; type 1 left empty with support 7.8 and DP 3.0) then runs as the one-type deck
    with support 2.6 and DP 1.0: 20 steps with both terms (and the cap of the shift).  Unscaled, the type-2
    pairs would use W(3.0) of a 2.6 support, 0 (beyond it), and pair_coeff 2 2 2.6 was refused (DP >= H)."""
    write_table(make_eos("paper"), tmp_path / "paper.table")
    terms = "kernel wendland artificial 0.1 0 astress 0.2 4 {dp} delta 0.1 reinit 5 shepard shift 2.0 2.0 0.95 {dp}"
    data = tmp_path / "cloud.data"
    write_data_file(data, cloud, margin_um=3.0)
    text = data.read_text()
    assert "\n1 atom types\n" in text
    two_data = tmp_path / "two.data"
    two_data.write_text(text.replace("\n1 atom types\n", "\n2 atom types\n")
                        .replace("Masses\n\n", f"Masses\n\n2 {float(cloud.mass_pg)!r}\n", 1))
    decks = {"one": (data, "", terms.format(dp=1.0), "pair_coeff 1 1 2.6\n"),
             # the same deck at another DP: what the comparison below would see of a DP gone wrong
             "one_dp": (data, "", terms.format(dp=1.5), "pair_coeff 1 1 2.6\n"),
             "two": (two_data, "set type 1 type 2\n", terms.format(dp=3.0),
                     "pair_coeff 1 1 7.8\npair_coeff 2 2 2.6\npair_coeff 1 2 5.2\n")}
    out = {}
    for name, (path, retype, words, coeffs) in decks.items():
        lmp = open_lammps()
        try:
            run_commands(lmp, system_commands(str(path)) + retype + f"pair_style sph/tabeos {tmp_path}/paper.table {words}\n"
                         + coeffs + "fix integrate all sph/drops\ntimestep 1e-4\nrun 20\n")
            assert lmp.extract_global("ntypes") == (2 if name == "two" else 1)
            x, v, rho = (per_atom(lmp, k) for k in ("x", "v", "rho"))
            out[name] = {"x": x - cloud.x_um, "v": v, "rho": rho}  # x: the displacements
        finally:
            lmp.close()
    one = out["one"]
    assert np.sqrt(np.mean(one["x"] ** 2)) > 1e-4  # the steps moved the particles (velocity and shift)
    for key in ("x", "v", "rho"):
        # the one-type loop and the general one round differently (the test above: up to 8.8e-16 an
        # evaluation), and 20 steps grow it to 4.6e-13 in x, 3.7e-13 in v, 1.4e-15 in rho (measured;
        # relative to the RMS of the displacements, which are small): 1e-10 leaves a factor 200 for another
        # compiler, while DP 1.5 instead of 1.0 moves them by 145, 590 and 0.27 (asserted above 1e-6, so
        # that the comparison can tell a wrong DP)
        assert _rel(out["two"][key], one[key]) < 1e-10, key
        assert _rel(out["one_dp"][key], one[key]) > 1e-6, key
