"""The Newtonian viscous stress (docs/equations.md, "Newtonian viscous stress") in both engines:
exact velocity gradients for linear fields, no force for a rigid rotation, momentum and KE + IE
conserved pair by pair, and the heating of a straining flow beside Morris's."""
from __future__ import annotations

import numpy as np
import pytest

from lammps_drops import crossval as cv
from lammps_drops.eos import make_eos
from lammps_drops.errors import ScenarioError
from lammps_drops.geometry import ParticleSet
from lammps_drops.geometry.lattice import lattice_points
from lammps_drops.reference import PairList, PairOptions, make_kernel
from lammps_drops.reference.rates import pair_geometry
from lammps_drops.reference.viscous import newtonian
from lammps_drops.scenario import Drop, Material, Numerics, RunControl, Scenario

H = 3.0  # support (um) at spacing 1 um


@pytest.fixture(scope="module")
def ball():
    """A jittered lattice ball of radius 4 spacings: a third of it within a support of the surface."""
    rng = np.random.default_rng(5)
    x = lattice_points("sc", 1.0, 5.0)
    x = x[np.linalg.norm(x, axis=1) <= 4.0]
    return x + rng.uniform(-0.15, 0.15, x.shape)


def _state(x, v, rng=None):
    n = len(x)
    rho = np.ones(n) if rng is None else 1.0 + rng.uniform(-0.005, 0.005, n)
    return ParticleSet(x_um=x, v_mps=v, drop=np.zeros(n, dtype=int), mass_pg=1.0, rho=rho, e=np.zeros(n), spacing_um=1.0)


def _reference(x, v, rho, kernel="cubic"):
    pairs = PairList(H, 0.0)
    pairs.build(x)
    d, _, r = pair_geometry(x, pairs)
    return newtonian(pairs, d, make_kernel(kernel).f(r, H), v, rho, np.ones(len(x)), 1.0)


@pytest.mark.parametrize("kernel", ["cubic", "wendland", "lucy"])
def test_linear_velocity_gives_its_exact_gradient_at_every_particle(ball, kernel):
    """The first-order consistent gradient L = D B^-1 to round-off, the outer shell included (an
    uncorrected gradient there is off by tens of per cent); 1e-9: B^-1 amplifies round-off."""
    L = np.array([[0.3, -0.2, 0.1], [0.5, -0.1, 0.0], [0.2, 0.4, 0.25]])
    _, _, got = _reference(ball, ball @ L.T, np.ones(len(ball)), kernel)
    assert np.abs(got - L).max() < 1e-9 * np.abs(L).max()


def test_rigid_rotation_feels_no_viscous_force(ball, tmp_path):
    """Rotation has no strain: zero force and heating in both engines, Morris's part and the T part
    cancelling pair by pair at uniform density (Morris's form alone brakes it at the surface: a
    rigidly spinning 10 um drop lost 7.6 % of L_z in 0.5 us)."""
    omega = np.array([0.0, 0.0, 2.0])
    v = np.cross(omega, ball)
    p = _state(ball, v)
    opt = PairOptions(support_um=H, kernel="cubic", mu_newton=1.0, csound_mps=30.0, rho_min=0.5, rho_max=1.5)
    for got in (cv.lammps_state(p, opt, make_eos("paper"), tmp_path), cv.reference_evaluation(p, opt, make_eos("paper"))):
        # the paper's EOS at rho0, e = 0: no pressure; the force is the viscous one, 1e-12 of m |v| / dt scales
        assert np.abs(got["f"]).max() < 1e-11
        assert np.abs(got["desph"]).max() < 1e-11
    morris = cv.reference_evaluation(p, PairOptions(support_um=H, kernel="cubic", mu=1.0, csound_mps=30.0,
                                                    rho_min=0.5, rho_max=1.5), make_eos("paper"))
    assert np.abs(morris["f"]).max() > 1e-3  # the contrast that motivates the stress form


def test_momentum_and_energy_are_conserved_pair_by_pair(ball, tmp_path):
    """The T term alone and the whole Newtonian viscosity (both engines): sum f = 0 and
    sum v.f + sum de = 0 to round-off; the whole heats a random flow."""
    rng = np.random.default_rng(11)
    v = rng.normal(0.0, 1.0, ball.shape)
    rho = 1.0 + rng.uniform(-0.01, 0.01, len(ball))
    f, heat, _ = _reference(ball, v, rho)
    assert np.abs(f.sum(axis=0)).max() < 1e-13 * np.abs(f).sum()
    assert abs(np.einsum("ij,ij->", v, f) + heat.sum()) < 1e-12 * np.abs(heat).sum()
    p = _state(ball, v)
    opt = PairOptions(support_um=H, kernel="wendland", mu_newton=1.0, csound_mps=30.0, rho_min=0.5, rho_max=1.5)
    for got in (cv.lammps_state(p, opt, make_eos("paper"), tmp_path), cv.reference_evaluation(p, opt, make_eos("paper"))):
        assert np.abs(got["f"].sum(axis=0)).max() < 1e-12 * np.abs(got["f"]).sum()
        power = np.einsum("ij,ij->", v, got["f"]) + got["desph"].sum()
        assert abs(power) < 1e-11 * np.abs(got["desph"]).sum()
        assert got["desph"].sum() > 0


def test_straining_flow_heats_at_twice_morris():
    """v = A (-x/2, -y/2, z) in a ball of radius R spacings: 2 mu e:e V = 3 mu A^2 V exactly.  For a
    linear strain the T term heats exactly as much as Morris's (mu |grad v|^2 = mu e:e for this
    flow), so the Newtonian total is twice Morris's, and its deficit is the outer shell's one-sided
    sums, 1.29 spacings / R at a support of 3 spacings (measured 0.326, 0.215, 0.162 at R = 4, 6, 8):
    first order in 1/R."""
    A = 0.1
    for R in (4.0, 8.0):
        rng = np.random.default_rng(5)
        x = lattice_points("sc", 1.0, R + 1.0)
        x = x[np.linalg.norm(x, axis=1) <= R] + 0.0
        x += rng.uniform(-0.15, 0.15, x.shape)
        v = A * x * np.array([-0.5, -0.5, 1.0])
        n = len(x)
        _, t_heat, _ = _reference(x, v, np.ones(n))
        morris = cv.reference_evaluation(_state(x, v), PairOptions(support_um=H, kernel="cubic", mu=1.0, csound_mps=30.0,
                                                                   rho_min=0.5, rho_max=1.5), make_eos("paper"))["desph"].sum()
        assert t_heat.sum() == pytest.approx(morris, rel=1e-12)
        deficit = 1.0 - (t_heat.sum() + morris) / (3.0 * A * A * n)  # V = 1 um^3 per particle
        assert 1.2 < deficit * R < 1.4


def test_both_engines_agree_on_the_newtonian_stress(ball, tmp_path):
    rng = np.random.default_rng(7)
    p = _state(ball, rng.normal(0.0, 2.0, ball.shape), rng)
    opt = PairOptions(support_um=H, kernel="wendland", mu_newton=1.0, tension=72.0, rho_min=0.5, rho_max=1.5)
    eos = make_eos("tait")
    lam, ref = cv.lammps_state(p, opt, eos, tmp_path), cv.reference_evaluation(p, opt, eos)
    # summation order, the EOS table's interpolation and B^-1's conditioning: 1e-9 as cross-validation (a)
    assert cv.rel_error(lam["f"], ref["f"]) < 1e-9
    assert cv.rel_error(lam["desph"], ref["desph"]) < 1e-9


def test_viscosity_form_is_a_checked_scenario_field():
    def sc(**num):
        return Scenario(name="t", drops=(Drop(centre_um=(0.0, 0.0, 0.0), diameter_um=10.0),),
                        material=Material(eos="tait", viscosity_mpas=1.0, sound_speed_mps=60.0),
                        numerics=Numerics(spacing_um=1.0, **num), run=RunControl(end_time_us=0.1))

    assert PairOptions.from_scenario(sc(viscosity_form="newtonian")).mu_newton == 1.0
    assert PairOptions.from_scenario(sc()).mu == 1.0
    assert sc().content_hash() != sc(viscosity_form="newtonian").content_hash()
    with pytest.raises(ScenarioError, match="viscosity_form"):
        sc(viscosity_form="stokes")
