"""Scenario validation, presets, lattices, TOML round trip and overrides."""
from __future__ import annotations

import math

import numpy as np
import pytest

from lammps_drops.errors import ScenarioError
from lammps_drops.geometry import LATTICES, carve_drop, three_drop_layout
from lammps_drops.presets import PAPER_PARTICLES, preset
from lammps_drops.rundir import make_particles
from lammps_drops.scenario import Drop, Numerics, Scenario


def small(**kw):
    base = dict(name="t", drops=(Drop(centre_um=(-6, 0, 0), diameter_um=10, velocity_mps=(5, 0, 0)),
                                 Drop(centre_um=(6, 0, 0), diameter_um=10, velocity_mps=(-5, 0, 0))),
                numerics=Numerics(spacing_um=1.0))
    base.update(kw)
    return Scenario(**base)


def as_dict():
    return small().to_dict()


@pytest.mark.parametrize("path,value,message", [
    ("drops[1].diameter_um", -3, r"drops\[1\]\.diameter_um = -3: must be > 0"),
    ("drops[0].centre_um", [0, 0], r"drops\[0\]\.centre_um = \[0, 0\]: must be a list of 3 numbers"),
    ("drops[0].speed_mps", "fast", r"towards_um and speed_mps must be given together"),
    ("numerics.kernel", "gauss", r"numerics\.kernel = 'gauss': must be one of cubic, lucy, wendland"),
    ("numerics.lattice", "bcc", r"numerics\.lattice = 'bcc': must be one of sc, fcc, hcp"),
    ("numerics.pair_style", "sph/lj", r"numerics\.pair_style = 'sph/lj': must be one of tabeos"),
    ("numerics.cfl", 2.0, r"numerics\.cfl = 2\.0: must be <= 1\.0"),
    ("numerics.spacing_um", 3.0, r"about 19 particles .* need >= 100 per drop"),
    # positive but so small that (D/s)^3 overflows a float (found by the property test)
    ("numerics.spacing_um", 3e-162, r"about inf particles; must be <= 5000000"),
    ("numerics.dt_us", 1.0, r"numerics\.dt_us = 1\.0: must be <= the stability limit"),
    ("material.eos", "ideal", r"material\.eos = 'ideal': must be one of polynomial, paper, tait, shock-mg"),
    ("material.viscosity_mpas", -1, r"material\.viscosity_mpas = -1: must be >= 0"),
    ("run.end_time_us", 0, r"run\.end_time_us = 0: must be > 0"),
    ("numerics.reinit_every", 2.5, r"numerics\.reinit_every = 2\.5: must be an integer"),
    ("numerics.shift_sheet_normal", True, r"numerics\.shift_sheet_normal = True: true needs numerics\.shifting > 0"),
])
def test_bad_fields_name_field_value_and_rule(path, value, message):
    with pytest.raises(ScenarioError, match=message):
        small().with_overrides({path: value})


def test_overlapping_drops():
    d = as_dict()
    d["drops"][1]["centre_um"] = [3.0, 0, 0]
    with pytest.raises(ScenarioError, match=r"drops\[0\] and drops\[1\] overlap: centres 9 um apart, radii sum 10 um"):
        Scenario.from_dict(d)


def test_unknown_keys_and_malformed_toml():
    with pytest.raises(ScenarioError, match=r"unknown key\(s\) numerics\.kernal"):
        Scenario.from_toml(small().to_toml().replace("kernel =", "kernal ="))
    with pytest.raises(ScenarioError, match="malformed TOML"):
        Scenario.from_toml("name = ")
    with pytest.raises(ScenarioError, match="unknown preset 'splash'"):
        preset("splash")


def test_builtin_styles_need_tait_and_lucy():
    with pytest.raises(ScenarioError, match="must be lucy with pair_style sph/taitwater"):
        small().with_overrides({"numerics.pair_style": "sph/taitwater"})
    with pytest.raises(ScenarioError, match="material.eos = 'paper': must be tait"):
        small().with_overrides({"numerics.pair_style": "sph/taitwater", "numerics.kernel": "lucy"})


def test_toml_round_trip_and_stable_hash():
    s = preset("coalescence")
    t = Scenario.from_toml(s.to_toml())
    assert t == s
    assert t.content_hash() == s.content_hash()
    assert s.with_overrides({"run.output_dir": "elsewhere"}).content_hash() == s.content_hash()
    assert s.with_overrides({"numerics.alpha": 0.2}).content_hash() != s.content_hash()


def test_towards_a_point_resolves_velocity():
    d = Drop(centre_um=(3, 4, 0), diameter_um=5, towards_um=(0, 0, 0), speed_mps=10)._validate("d")
    np.testing.assert_allclose(d.velocity_mps, (-6, -8, 0), rtol=1e-15)


def test_rotation_and_velocity_field():
    field = lambda rel: np.tile([0.0, 0.0, 1.0], (len(rel), 1))  # noqa: E731
    s = small(drops=(Drop(centre_um=(0, 0, 0), diameter_um=10, angular_velocity_rad_per_us=(0, 0, 2.0),
                          velocity_field=field),))
    p = make_particles(s)
    rel = p.x_um
    expect = np.cross([0, 0, 2.0], rel) + [0, 0, 1.0]
    np.testing.assert_allclose(p.v_mps, expect, atol=1e-12)
    with pytest.raises(ScenarioError, match="velocity_field is a Python object"):
        s.to_toml()


@pytest.mark.parametrize("name", ["flocculation", "coalescence", "fragmentation"])
def test_presets_match_the_paper(name):
    s = preset(name)
    p = make_particles(s)
    assert abs(len(p) - PAPER_PARTICLES) <= 0.005 * PAPER_PARTICLES
    assert sorted(d.diameter_um for d in s.drops) == [10.0, 16.0, 30.0]
    speed = {"flocculation": 0.5, "coalescence": 15.0, "fragmentation": 30.0}[name]
    for d in s.drops:
        centre, v = d.centre_um, np.asarray(d.velocity_mps)
        assert np.linalg.norm(v) == pytest.approx(speed, rel=1e-12)
        assert np.dot(v, centre) < 0 and np.allclose(np.cross(v, centre), 0, atol=1e-9)  # towards the origin
    # end times at least the paper's (ms -> us: x 1000)
    assert s.run.end_time_us >= {"flocculation": 3.2, "coalescence": 0.27, "fragmentation": 0.26}[name] - 1e-12
    # each particle carries its drop index; mass = rho0 spacing^3, so drop masses follow the volumes
    counts = p.counts()
    half_diag = math.sqrt(3) / 2 * p.spacing_um  # every lattice cell of a kept site lies within R + this
    for k, d in enumerate(s.drops):
        R = d.radius_um
        lo, hi = (4 / 3 * math.pi * (R + sgn * half_diag) ** 3 for sgn in (-1, 1))
        assert lo < counts[k] * p.mass_pg / 1.0 < hi


def test_preset_layout_touches_all_pairs_at_once():
    c = three_drop_layout([10, 16, 30], gap_um=1.0)
    R = np.array([5, 8, 15])
    speed = 1.0
    # move each drop towards the origin by delta: all pair gaps close together
    unit = c / np.linalg.norm(c, axis=1)[:, None]
    gaps0 = [np.linalg.norm(c[i] - c[j]) - R[i] - R[j] for i, j in ((0, 1), (0, 2), (1, 2))]
    assert min(gaps0) == pytest.approx(1.0, abs=1e-9)
    lo, hi = 0.0, 10.0
    for _ in range(100):  # the distance at which the first pair touches
        mid = (lo + hi) / 2
        cc = c - mid * unit * speed
        g = min(np.linalg.norm(cc[i] - cc[j]) - R[i] - R[j] for i, j in ((0, 1), (0, 2), (1, 2)))
        lo, hi = (mid, hi) if g > 0 else (lo, mid)
    cc = c - lo * unit
    gaps = [np.linalg.norm(cc[i] - cc[j]) - R[i] - R[j] for i, j in ((0, 1), (0, 2), (1, 2))]
    np.testing.assert_allclose(gaps, 0, atol=1e-6)


@pytest.mark.parametrize("lattice", LATTICES)
def test_lattice_filling(lattice):
    """A drop carved from each lattice holds pi D^3/6 / s^3 particles to its surface roughness."""
    s, D = 0.5, 12.0
    n = len(carve_drop(lattice, s, (0, 0, 0), D))
    expect = math.pi / 6 * D**3 / s**3
    assert abs(n - expect) / expect < 0.03
    pts = carve_drop(lattice, s, (0, 0, 0), D)
    from scipy.spatial import cKDTree

    d, _ = cKDTree(pts).query(pts, k=2)
    nn = {"sc": 1.0, "fcc": 2 ** (-1 / 2) * 4 ** (1 / 3), "hcp": 2 ** (1 / 6)}[lattice] * s
    np.testing.assert_allclose(d[:, 1], nn, rtol=1e-9)


def test_timestep_is_explained():
    ts = small().timestep()
    assert "acoustic" in ts.reason
    assert ts.dt_us == pytest.approx(0.25 * 1.0 / (ts.c_max_mps + 5.0), rel=1e-12)
    visc = small().with_overrides({"material.viscosity_mpas": 1e4})
    assert "viscous" in visc.timestep().reason
