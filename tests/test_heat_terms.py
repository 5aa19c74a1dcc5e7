"""The heating split by term (fix pair ... sph/tabeos heat 1; run.heat_by_term): its four columns
(pressure work, artificial viscosity, viscous stress, artificial stress) sum to desph, each is the
desph its term adds, and through the deck the dumped averages close the internal energy's budget
step by step, on 1 and 2 ranks alike."""
from __future__ import annotations

import dataclasses

import h5py
import numpy as np
import pytest

from lammps_drops import crossval as cv
from lammps_drops.engine.runner import run_folder
from lammps_drops.errors import ScenarioError
from lammps_drops.eos import make_eos
from lammps_drops.geometry import ParticleSet
from lammps_drops.geometry.lattice import lattice_points
from lammps_drops.analysis.pipeline import analyze
from lammps_drops.analysis.trajectory import frames as read_frames
from lammps_drops.reference import PairOptions
from lammps_drops.rundir import generate
from lammps_drops.scenario import Drop, Material, Numerics, RunControl, Scenario

H = 3.5  # support (um) at spacing 1 um, the water scheme's 3.5 spacings

#: every term that heats: artificial viscosity, Newtonian viscous stress (Morris's part and the
#: rest), artificial stress (negative pressures below rho0), delta-SPH and surface tension beside them
ALL_TERMS = PairOptions(support_um=H, kernel="wendland", alpha=0.1, beta=0.2, mu_newton=1.0, csound_mps=30.0,
                        astress_eps=0.2, astress_n=4.0, astress_dp_um=1.0, delta=0.1, tension=72.0,
                        tension_model="layer", tension_conserve=2, rho_min=0.5, rho_max=1.5)


@pytest.fixture(scope="module")
def state():
    """A jittered ball of radius 5 spacings, random velocities and densities either side of rho0."""
    rng = np.random.default_rng(3)
    x = lattice_points("sc", 1.0, 6.0)
    x = x[np.linalg.norm(x, axis=1) <= 5.0]
    x = x + rng.uniform(-0.15, 0.15, x.shape)
    n = len(x)
    return ParticleSet(x_um=x, v_mps=rng.normal(0.0, 2.0, (n, 3)), drop=np.zeros(n, dtype=int), mass_pg=1.0,
                       rho=1.0 + rng.uniform(-0.01, 0.01, n), e=np.zeros(n), spacing_um=1.0)


def test_the_columns_sum_to_desph_and_the_artificial_viscosity_only_heats(state, tmp_path):
    """Per particle, to round-off (summation order: 1e-12 of the largest |desph|)."""
    got = cv.lammps_state(state, ALL_TERMS, make_eos("tait", c0_ref=30.0), tmp_path, heat=True)
    q = got["heat"]
    assert q.shape == (len(state), 4)
    scale = np.abs(got["desph"]).max()
    assert np.abs(q.sum(axis=1) - got["desph"]).max() < 1e-12 * scale
    for k in range(4):  # every term is on, and each one heats somewhere
        assert np.abs(q[:, k]).max() > 1e-6 * scale, k
    # Monaghan's viscosity acts on approaching pairs only, and each such pair heats both its ends
    assert q[:, 1].min() >= 0.0


@pytest.mark.parametrize("term, off", [(1, {"alpha": 0.0, "beta": 0.0}), (2, {"mu_newton": 0.0}),
                                       (3, {"astress_eps": 0.0})], ids=["av", "viscous", "astress"])
def test_each_column_is_what_its_term_adds_to_desph(state, tmp_path, term, off):
    """The column against the difference of two evaluations of the same state, with the term and
    without it: the same sums in another order, so 1e-11 of the largest |desph| (the Newtonian
    remainder's B^-1 amplifies round-off, as in test_viscous)."""
    eos = make_eos("tait", c0_ref=30.0)
    on = cv.lammps_state(state, ALL_TERMS, eos, tmp_path / "on", heat=True)
    without = cv.lammps_state(state, dataclasses.replace(ALL_TERMS, **off), eos, tmp_path / "off", heat=True)
    scale = np.abs(on["desph"]).max()
    assert np.abs(on["heat"][:, term] - (on["desph"] - without["desph"])).max() < 1e-11 * scale
    assert np.abs(without["heat"][:, term]).max() == 0.0


def _headon(tmp_dir_name: str, heat: bool, steps: int = 24) -> Scenario:
    dt = 1e-3
    return Scenario(name=tmp_dir_name,
                    drops=(Drop(centre_um=(-5.6, 0.0, 0.0), diameter_um=10.0, velocity_mps=(5.0, 0, 0)),
                           Drop(centre_um=(5.6, 0.0, 0.0), diameter_um=10.0, velocity_mps=(-5.0, 0, 0))),
                    material=Material(eos="tait", viscosity_mpas=1.0, surface_tension_npm=0.072, sound_speed_mps=100.0),
                    numerics=Numerics(spacing_um=1.0, dt_us=dt, kernel="wendland", support_spacings=3.5, alpha=0.1,
                                      viscosity_form="newtonian", shifting=2.0),
                    run=RunControl(end_time_us=steps * dt * (1 - 1e-9), dump_interval_us=dt * (1 - 1e-9),
                                   dump_digits=17, heat_by_term=heat))


@pytest.mark.mpi
def test_the_deck_dumps_a_budget_that_closes_step_by_step_on_one_and_two_ranks(tmp_path):
    """Dumped every step, each frame's columns are that step's rates, and fix sph/drops integrates
    esph by the trapezoid of two steps' desph: sum_i e_i(k) - e_i(k-1) = dt/2 (Q(k-1) + Q(k)), Q the
    sum of every particle's four columns, to round-off (17-digit dumps; 1e-10 of the step's change).
    The trajectory is the one without the split (it only reads), and 2 ranks give 1 rank's columns
    (summation order: 1e-9 of the largest)."""
    sc = _headon("heat", True)
    assert sc.content_hash() == _headon("heat", False).content_hash()  # an output, not physics
    folders = {}
    for ranks in (1, 2):
        folders[ranks] = generate(sc, tmp_path / f"np{ranks}")
        run_folder(folders[ranks], ranks=ranks, progress=False)
    plain = generate(_headon("plain", False), tmp_path / "plain")
    run_folder(plain, ranks=1, progress=False)
    frames = {r: list(read_frames(folders[r])) for r in folders}
    last_plain = list(read_frames(plain))[-1]
    assert last_plain.heat is None
    np.testing.assert_array_equal(frames[1][-1].x, last_plain.x)
    dt = sc.timestep().dt_us
    e = np.array([f.esph.sum() for f in frames[1]])
    Q = np.array([f.heat.sum() for f in frames[1]])
    de = np.diff(e)[1:]  # from frame 1 on: frame 0's averages are not a step's yet
    assert np.abs(de - 0.5 * dt * (Q[1:-1] + Q[2:])).max() < 1e-10 * np.abs(de).max()
    assert np.all(np.array([f.heat[:, 1].sum() for f in frames[1][1:]]) > 0)
    assert np.array([f.heat[:, 2].sum() for f in frames[1][1:]]).min() > 0
    for a, b in zip(frames[1][1:], frames[2][1:]):
        scale = np.abs(a.heat).max(axis=0)
        assert np.all(np.abs(a.heat - b.heat).max(axis=0) <= 1e-9 * scale)
    # the analysis adds the frames up: its four sums follow the internal energy but for the
    # trapezoid's two ends, half a step's heating each (one step's at most: 1.01 x dt max|Q|)
    summary = analyze(folders[1], figures_too=False)
    heat = summary["heat_by_term"]
    assert set(heat) == {"pressure", "av", "viscous", "astress"} and heat["av"] > 0
    assert abs(sum(heat.values()) - (e[-1] - e[0])) <= 1.01 * dt * np.abs(Q).max()
    with h5py.File(folders[1] / "results.h5") as f:
        assert f["analysis/energy/viscous_heat"].attrs["unit"].startswith("pg um^2/us^2")
        assert f["analysis/energy/viscous_heat"][-1] == pytest.approx(heat["viscous"], rel=1e-12)


def test_heat_by_term_needs_the_plugin_pair_style():
    with pytest.raises(ScenarioError, match="run.heat_by_term"):
        Scenario(name="x", drops=(Drop(centre_um=(0.0, 0.0, 0.0), diameter_um=10.0),),
                 material=Material(eos="tait"), numerics=Numerics(pair_style="sph/taitwater", kernel="lucy", spacing_um=1.0),
                 run=RunControl(heat_by_term=True))
    with pytest.raises(ScenarioError, match="run.heat_by_term"):
        Scenario(name="x", drops=(Drop(centre_um=(0.0, 0.0, 0.0), diameter_um=10.0),),
                 numerics=Numerics(spacing_um=1.0), run=RunControl(heat_by_term="yes"))
