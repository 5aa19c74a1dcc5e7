"""EOS formulas, branch continuity, table interpolation error, and refusal of unstable ranges."""
from __future__ import annotations

import numpy as np
import pytest

from lammps_drops.errors import EOSError
from lammps_drops.eos import PolynomialEOS, TableGrid, make_eos, read_table, write_table
from lammps_drops.eos.models import FLOOR_RESIDUAL_SLOPE

A1 = 2.20e6


def test_paper_polynomial_both_branches():
    eos = make_eos("paper")
    mu = np.array([-0.2, -0.05, 0.05, 0.3])
    rho = 1.0 + mu
    expect = np.where(mu > 0, 2.2e6 * mu + 9.54e6 * mu**2 + 1.46e7 * mu**3, 2.2e6 * mu)
    np.testing.assert_allclose(eos.pressure(rho), expect, rtol=1e-14)
    assert eos.c0 == pytest.approx(np.sqrt(A1), rel=1e-12)  # 1483.24 m/s


def test_pressure_and_slope_continuous_at_mu_zero():
    eos = make_eos("paper")
    eps = 1e-9
    lo, hi = eos.pressure(np.array([1 - eps, 1 + eps]))
    # P is continuous: what differs across mu = 0 beyond the common slope A1 = C1 is A2 eps^2
    assert abs(hi - lo - 2 * A1 * eps) < 10 * 9.54e6 * eps**2 + 1e-6
    dlo, dhi = eos.dp_ref(np.array([1 - eps, 1 + eps]))
    # dP/drho: C1/rho0 on the tension side, A1/rho0 + O(mu) on the compression side
    assert dhi - dlo == pytest.approx(2 * 9.54e6 * eps, rel=1e-3, abs=1e-6 * A1)


@pytest.mark.parametrize("name", ["paper", "tait", "shock-mg"])
def test_table_interpolation_error_below_1e10_of_A1(tmp_path, name):
    eos = make_eos(name)
    table = write_table(eos, tmp_path / "t.table")
    assert read_table(tmp_path / "t.table").data.shape == table.data.shape
    rho = np.linspace(0.5, 1.5, 200_001)
    e = np.real(eos.e_ref(rho)) + 0 * rho + 40.0  # off the reference curve: the energy term acts
    p, c2 = table.evaluate(rho, e)
    assert np.max(np.abs(p - eos.pressure(rho, e))) < 1e-10 * A1
    # c^2 uses the interpolant's derivative (one order lower): looser, still tiny
    assert np.max(np.abs(c2 / eos.sound_speed_sq(rho, e) - 1)) < 1e-7


def test_paper_table_is_exact_to_roundoff(tmp_path):
    """Cubic Hermite reproduces each cubic branch when a node sits at rho0."""
    eos = make_eos("paper")
    table = write_table(eos, tmp_path / "t.table", TableGrid(0.5, 1.5, 11))  # coarse: drho = 0.1
    rho = np.linspace(0.5, 1.5, 10_001)
    p, _ = table.evaluate(rho)
    assert np.max(np.abs(p - eos.pressure(rho))) < 1e-14 * 1e7


def test_shock_mg_energy_term():
    eos = make_eos("shock-mg")
    rho = np.array([1.1])
    er = np.real(eos.e_ref(rho))
    dp = eos.pressure(rho, er + 100.0) - eos.pressure(rho, er)
    assert dp == pytest.approx(eos.gamma0 * eos.rho0 * 100.0, rel=1e-12)  # Gamma rho = Gamma0 rho0


def test_refuses_negative_slope(tmp_path):
    eos = PolynomialEOS(A2=-2.0e7)  # dP/drho = A1 + 2 A2 mu + ... < 0 for mu > 0.055
    with pytest.raises(EOSError, match=r"(c\^2 <= 0|dP/drho < 0) for rho in"):
        write_table(eos, tmp_path / "t.table")


def test_refuses_grid_without_node_at_branch_point(tmp_path):
    with pytest.raises(EOSError, match="no node at the branch point"):
        write_table(make_eos("paper"), tmp_path / "t.table", TableGrid(0.5, 1.5, 1000))


def test_unknown_eos_lists_names():
    with pytest.raises(EOSError, match="unknown EOS 'ideal'; allowed: polynomial, paper, tait, shock-mg"):
        make_eos("ideal")


def _plugin_pressures(tmp_path, table, rho, e):
    """Per-atom pressures (kPa) the plugin reports (fix pair) for particles far apart (no pairs) at
    densities ``rho`` and specific energies ``e``, reading the EOS table file ``table``."""
    from lammps_drops.engine.datafile import write_data_file
    from lammps_drops.engine.session import open_lammps, run_commands
    from lammps_drops.geometry import ParticleSet

    from conftest import system_commands

    n = len(rho)
    x = np.column_stack([np.arange(n) * 10.0, np.zeros(n), np.zeros(n)])
    p = ParticleSet(x, np.zeros((n, 3)), np.zeros(n, dtype=np.int64), 1.0, rho, e, 1.0)
    write_data_file(tmp_path / "p.data", p, margin_um=3.0)
    lmp = open_lammps()
    try:
        run_commands(lmp, system_commands(str(tmp_path / "p.data")) + f"""
pair_style sph/tabeos {table}
pair_coeff * * 2.0
fix integrate all sph
fix press all pair 1 sph/tabeos pressure 0
run 0
""")
        ids = np.array(lmp.numpy.extract_atom("id"))
        return np.array(lmp.numpy.extract_fix("press", 1, 1))[np.argsort(ids)]
    finally:
        lmp.close()


def test_plugin_pressure_matches_analytic_eos(tmp_path):
    """Per-atom pressure from the plugin (fix pair) against the formula, both branches."""
    eos = make_eos("shock-mg")
    write_table(eos, tmp_path / "t.table")
    n = 50
    rng = np.random.default_rng(1)
    rho = rng.uniform(0.6, 1.4, n)
    e = rng.uniform(0, 500, n)
    got = _plugin_pressures(tmp_path, tmp_path / "t.table", rho, e)
    np.testing.assert_allclose(got, eos.pressure(rho, e), rtol=0, atol=1e-10 * A1)


# ---------------------------------------------------------------- the tension limit (pressure floor)

def _limited(c0=40.0, floor=-9.6):
    from lammps_drops.eos import TaitEOS, TensionLimitedEOS

    return TensionLimitedEOS(base=TaitEOS(c0_ref=c0), floor_kpa=floor)


def _knee_bound(eos, h):
    """The cubic's miss in the table interval holding the knee, where the curve is C1 but not C2:
    h^2 |P''| / 8 with P'' = c^4 / (P_f/2) on the bent side, c the base's sound speed near rho0."""
    c2 = float(np.max(eos.base.dp_ref(np.array([0.99, 1.0]))))
    return h * h * c2 * c2 / abs(0.5 * eos.floor_kpa) / 8


def test_tension_limit_is_the_base_eos_down_to_half_the_floor_and_levels_off_below():
    eos = _limited()
    rho = np.linspace(0.5, 1.5, 100_001)
    pb = eos.base.pressure(rho)
    p = eos.pressure(rho)
    above = pb >= 0.5 * eos.floor_kpa
    assert above.sum() > 50_000 and (~above).sum() > 40_000
    np.testing.assert_array_equal(p[above], pb[above])  # the same expression: bit for bit
    # below: between the floor (less the residual slope's share) and the knee, falling with rho
    pk = 0.5 * eos.floor_kpa
    lower = eos.floor_kpa + FLOOR_RESIDUAL_SLOPE * (pb[~above] - eos.floor_kpa)
    assert np.all(p[~above] >= lower - 1e-12) and np.all(p[~above] < pk)
    assert np.all(np.diff(p) > 0)
    # at 0.5 rho0 the base pulls at -227 kPa, the limited EOS at the floor less 1e-3 of that
    assert p[0] == pytest.approx(eos.floor_kpa + FLOOR_RESIDUAL_SLOPE * (pb[0] - eos.floor_kpa), rel=1e-9)
    assert np.all(eos.sound_speed_sq(rho) > 0)
    assert eos.c0 == 40.0


def test_tension_limit_continuous_with_its_slope_at_the_knee():
    from scipy.optimize import brentq

    eos = _limited()
    pk = 0.5 * eos.floor_kpa
    knee = brentq(lambda r: float(eos.base.pressure(np.array([r]))[0]) - pk, 0.9, 1.0, xtol=1e-15)
    eps = 1e-7
    lo, hi = eos.pressure(np.array([knee - eps, knee + eps]))
    slo, shi = eos.dp_ref(np.array([knee - eps, knee + eps]))
    # value: the common slope c^2 times 2 eps, to within eps P'' / c^2 = eps c^2 / |P_f/2| = 3e-5
    # (rel 1e-4); slope: it changes by the bent branch's curvature c^4 / (P_f/2) times eps (4x margin)
    c2 = float(eos.base.dp_ref(np.array([knee]))[0])
    assert eps * c2 / abs(pk) < 0.5e-4
    assert hi - lo == pytest.approx(2 * eps * c2, rel=1e-4)
    assert abs(shi - slo) < 4 * eps * c2 * c2 / abs(pk)


def test_tension_limited_table_within_its_interpolation_bound(tmp_path):
    """The table misses the curve by at most the knee's bound (_knee_bound); everywhere else by far less."""
    eos = _limited()
    table = write_table(eos, tmp_path / "t.table", TableGrid.around(1.0))
    rho = np.linspace(0.5, 1.5, 400_001)
    p, c2 = table.evaluate(rho)
    err = np.abs(p - eos.pressure(rho))
    assert err.max() < _knee_bound(eos, table.grid.spacing)
    assert err[np.abs(rho - 1.0) > 0.05].max() < 1e-9 * abs(eos.floor_kpa)  # away from the knee
    assert np.all(c2 > 0)


def test_tension_limit_refuses_what_it_cannot_limit():
    from lammps_drops.eos import TaitEOS, TensionLimitedEOS

    with pytest.raises(EOSError, match="negative pressure"):
        TensionLimitedEOS(base=TaitEOS(), floor_kpa=5.0)
    with pytest.raises(EOSError, match="barotropic"):
        TensionLimitedEOS(base=make_eos("shock-mg"), floor_kpa=-5.0)


def test_plugin_pressure_matches_the_tension_limited_eos(tmp_path):
    """The plugin reads the limited EOS's table like any other: per-atom pressures against the
    analytic curve, within the table's interpolation bound (the test above)."""
    eos = _limited()
    table = write_table(eos, tmp_path / "t.table", TableGrid.around(1.0))
    rho = np.linspace(0.55, 1.2, 60)
    got = _plugin_pressures(tmp_path, tmp_path / "t.table", rho, np.zeros(len(rho)))
    np.testing.assert_allclose(got, eos.pressure(rho), rtol=0, atol=_knee_bound(eos, table.grid.spacing))
    pb = float(eos.base.pressure(np.array([0.55]))[0])
    assert got.min() > eos.floor_kpa + FLOOR_RESIDUAL_SLOPE * (pb - eos.floor_kpa) - 1e-9
