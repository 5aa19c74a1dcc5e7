"""The linear theory the oscillating-drop runs are set beside (lammps_drops.drop_theory): its limits."""
import numpy as np
import pytest

from lammps_drops.drop_theory import (InitialValueSolution, lamb_rate, normal_mode, ohnesorge_radius,
                                      rayleigh_omega)


def test_small_viscosity_gives_rayleigh_and_lamb():
    # the first correction to Lamb's rate is of relative order sqrt(oh): 0.5 % at oh = 1e-4
    s = normal_mode(1e-4)
    assert -s.real == pytest.approx(lamb_rate(1e-4), rel=1e-2)
    assert s.imag == pytest.approx(rayleigh_omega(), rel=1e-6)


def test_water_drop_of_10_um_decays_slower_than_lamb():
    oh = ohnesorge_radius(1.0, 5.0, 1.0, 72.0)   # micro units: 1 mPa s, 5 um, 1000 kg/m^3, 72 mN/m
    assert oh == pytest.approx(1e-3 / np.sqrt(1000 * 0.072 * 5e-6))
    s = normal_mode(oh)
    assert 0.8 < -s.real / lamb_rate(oh) < 0.95   # 0.871: the boundary layer at Oh 0.05
    assert s.imag < rayleigh_omega()


def test_very_viscous_limit_is_stokes_relaxation():
    # a creeping l = 2 drop relaxes at 20/19 sigma/(mu R) (Rallison 1984, drop viscosity ratio -> infinity);
    # the next correction is of relative order 1/oh^2
    from lammps_drops.drop_theory import _newton
    oh = 100.0
    s = _newton(oh, 2, complex(-1.0 / oh, 0.0))
    assert s.real == pytest.approx(-20 / 19 / oh, rel=1e-3)


def test_residue_sum_recovers_the_start():
    # zeta(0) = 0 (a sphere) and zeta'(0) = l a0 (the straining flow's radial speed at R): if a pole
    # were missed the sums would be off by its residue (the least viscous one is 3e-3)
    sol = InitialValueSolution(0.053)
    assert abs(sol.zeta(0.0)) < 1e-8
    assert sol.zeta_rate(0.0) == pytest.approx(2.0, rel=1e-5)
    # late on, the oscillating pair alone: the slowest viscous pole (s = -1.5 / t_c, residue 3e-3)
    # has decayed below 1e-10 by t = 12 t_c
    t = np.linspace(12.0, 14.0, 5)
    pair = 2 * (sol.mode_residue * np.exp(sol.mode * t)).real
    assert np.max(np.abs(sol.zeta(t) - pair)) < 1e-10
    assert sol.real_poles.max() == pytest.approx(-1.5, abs=0.05)


def test_out_of_range_viscosity_is_refused():
    with pytest.raises(ValueError, match="oh"):
        normal_mode(0.9)
