"""The relaxed packing (geometry/packing.py): the drop keeps its particles, leaves its lattice, and
is about as uniform as the lattice in the bulk."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from lammps_drops.geometry import build_particles, carve_drop
from lammps_drops.geometry.packing import contained_radius_um, relax_ball
from lammps_drops.reference import make_kernel
from lammps_drops.rundir import make_particles
from lammps_drops.scenario import Drop, Numerics, Scenario

D, PPD = 10.0, 16
S = D / PPD


@pytest.fixture(scope="module")
def drops():
    x = carve_drop("sc", S, (1.0, 2.0, 3.0), D)
    return x, relax_ball(x, (1.0, 2.0, 3.0), S, seed=0)


def test_same_particles_inside_the_ball_of_the_drop_volume(drops):
    x, y = drops
    assert y.shape == x.shape and np.all(np.isfinite(y))
    r = np.linalg.norm(y - (1.0, 2.0, 3.0), axis=1)
    # the centres within R_V - s/2 (R_V holds the drop's N s^3), to round-off of the projection
    assert r.max() <= contained_radius_um(len(x), S) * (1 + 1e-12)
    assert np.linalg.norm(y.mean(axis=0) - (1.0, 2.0, 3.0)) < 0.05 * S  # no drift of the drop


def test_no_lattice_left_and_no_pairs_collapsed(drops):
    x, y = drops
    dist, _ = cKDTree(y).query(y, 2)
    nn = dist[:, 1] / S
    assert nn.min() > 0.8  # soft spheres of 1.1 spacings: nobody sits on anybody (measured 0.86-0.89)
    # no particle within 0.1 spacings of a lattice site, and bond directions isotropic: the mean
    # largest |cosine| of a bond with the three axes is 1 on the lattice, 0.831 for random
    # directions; measured 0.832 (0.01 is 3 standard errors of ~10,000 bonds, spread 0.1)
    lattice_dist, _ = cKDTree(x).query(y)
    assert np.mean(lattice_dist < 0.1 * S) < 0.05
    pairs = cKDTree(y).query_pairs(1.25 * S, output_type="ndarray")
    b = y[pairs[:, 0]] - y[pairs[:, 1]]
    b /= np.linalg.norm(b, axis=1)[:, None]
    assert np.abs(b).max(axis=1).mean() == pytest.approx(0.831, abs=0.01)


def test_bulk_kernel_density_is_nearly_uniform(drops):
    """Kernel number density (Wendland, support 3.5 spacings) at the particles deeper than one
    support: on average within 3 % of 1/s^3 (measured +2.4 %: the soft spheres held at the ball's
    surface press the bulk), its spread below 2.5 % (measured 1.7 %)."""
    _, y = drops
    k, H = make_kernel("wendland"), 3.5 * S
    tree = cKDTree(y)
    pairs = tree.query_pairs(H, output_type="ndarray")
    r = np.linalg.norm(y[pairs[:, 0]] - y[pairs[:, 1]], axis=1)
    w = k.w(r, H)
    n = np.full(len(y), float(k.w(0.0, H)))
    np.add.at(n, pairs[:, 0], w)
    np.add.at(n, pairs[:, 1], w)
    deep = np.linalg.norm(y - (1.0, 2.0, 3.0), axis=1) < D / 2 - H
    n_deep = n[deep] * S**3
    assert abs(n_deep.mean() - 1.0) < 0.03
    assert n_deep.std() < 0.025


def test_the_same_seed_gives_the_same_packing_and_two_drops_differ():
    p = build_particles([((-6.0, 0, 0), 5.0), ((6.0, 0, 0), 5.0)], "sc", 0.5, 1.0,
                        [lambda x: np.zeros_like(x)] * 2, packing="relaxed")
    q = build_particles([((-6.0, 0, 0), 5.0), ((6.0, 0, 0), 5.0)], "sc", 0.5, 1.0,
                        [lambda x: np.zeros_like(x)] * 2, packing="relaxed")
    assert np.array_equal(p.x_um, q.x_um)
    a, b = p.x_um[p.drop == 0], p.x_um[p.drop == 1]
    assert len(a) == len(b)
    mirror = b * (-1, 1, 1)  # drop 1 mirrored onto drop 0: not the same set
    dist, _ = cKDTree(a).query(mirror)
    assert np.median(dist) > 0.1 * 0.5


def test_scenario_field_keeps_mass_and_velocities():
    drops = (Drop(centre_um=(0.0, 0.0, 0.0), diameter_um=5.0, velocity_mps=(2.0, 0.0, 0.0)),)
    lat = Scenario(name="p", drops=drops, numerics=Numerics(spacing_um=0.5))
    rel = Scenario(name="p", drops=drops, numerics=Numerics(spacing_um=0.5, packing="relaxed"))
    a, b = make_particles(lat), make_particles(rel)
    assert len(a) == len(b) and a.mass_pg == b.mass_pg  # mass and volume N m / rho0 exactly kept
    assert np.all(b.v_mps == (2.0, 0.0, 0.0))
    assert lat.content_hash() != rel.content_hash()
    # the default is not hashed: runs made before the field existed keep their hashes
    assert "packing" not in lat.to_dict_for_hash()["numerics"]
