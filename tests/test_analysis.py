"""Analyses on constructed trajectories with known answers, the results file, figures and the CLI."""
from __future__ import annotations

import json

import numpy as np
import pytest

from lammps_drops.analysis import open_universe
from lammps_drops.analysis.analyses import ContactSections, DropMotion, EnergyBudget, Fragments, VelocityZones
from lammps_drops.analysis.clusters import cluster_labels, shape
from lammps_drops.analysis.pipeline import analyze
from lammps_drops.analysis.regime import classify
from lammps_drops.engine.datafile import write_data_file
from lammps_drops.geometry import ParticleSet
from lammps_drops.geometry.lattice import lattice_points
from lammps_drops.io.dump import DumpWriter
from lammps_drops.scenario import Drop, Numerics, RunControl, Scenario

SP = 0.5  # lattice spacing of the constructed drops (um)
DT = 1e-3  # us per step; a frame every 10 steps


def ball(radius_um, centre=(0.0, 0.0, 0.0)):
    pts = lattice_points("sc", SP, radius_um + SP)
    return pts[np.linalg.norm(pts, axis=1) <= radius_um + 1e-9] + np.asarray(centre, float)


def synthetic_run(path, frames, mol, diameters_um):
    """A run folder whose dump holds ``frames`` [(x, v, esph)], drop ids ``mol`` (from 1).

    The analysis takes only the drops' diameters and the support radius from the scenario;
    its drops are placed apart (a scenario refuses overlapping drops), not where the
    constructed particles are."""
    path.mkdir(parents=True, exist_ok=True)
    x0 = frames[0][0]
    n = len(x0)
    ps = ParticleSet(x_um=x0, v_mps=frames[0][1], drop=mol - 1, mass_pg=SP**3, rho=np.ones(n), e=np.zeros(n),
                     spacing_um=SP)
    write_data_file(path / "particles.data", ps, margin_um=2.0)
    centres = [(100.0 * k, 0.0, 0.0) for k in range(len(diameters_um))]
    sc = Scenario(name="constructed", drops=tuple(Drop(centre_um=tuple(map(float, c)), diameter_um=d)
                                                  for c, d in zip(centres, diameters_um)),
                  numerics=Numerics(spacing_um=SP, support_spacings=2.6), run=RunControl(end_time_us=1.0))
    (path / "scenario.toml").write_text(sc.to_toml())
    (path / "manifest.json").write_text(json.dumps({
        "status": "finished", "engine": "constructed", "spacing_um": SP, "dt_us": DT,
        "particles_per_drop": np.bincount(mol)[1:].tolist(), "steps": {"dump": 10, "total": 10 * len(frames)},
        "scenario_hash": sc.content_hash()}))
    with DumpWriter(path / "traj.lammpstrj", fmt="%.17g") as w:
        for k, (x, v, esph) in enumerate(frames):
            box = np.column_stack([x.min(axis=0) - 2, x.max(axis=0) + 2])
            w.write(10 * k, box, {"id": np.arange(1, n + 1), "mol": mol, "x": x[:, 0], "y": x[:, 1], "z": x[:, 2],
                                  "vx": v[:, 0], "vy": v[:, 1], "vz": v[:, 2], "rho": np.ones(n), "esph": esph,
                                  "e": esph / SP**3, "p": np.zeros(n)})
    return path


def two_spheres_with_contact(R, a):
    """Two spheres of radius R whose centres are 2 sqrt(R^2 - a^2) apart: they meet on a disk of
    radius a in the plane x = 0; each keeps its own side."""
    h = np.sqrt(R * R - a * a)
    A, B = ball(R, (-h, 0, 0)), ball(R, (h, 0, 0))
    A, B = A[A[:, 0] < -1e-9], B[B[:, 0] > -1e-9]  # both lattices have a plane at x = 0; B keeps it
    x = np.concatenate([A, B])
    return x, np.repeat([1, 2], [len(A), len(B)])


# ----------------------------------------------------------------------------- clusters

def test_clusters_split_into_known_pieces(tmp_path):
    pieces = [ball(3.0, (0, 0, 0)), ball(1.0, (6, 0, 0)), ball(0.6, (0, 6, 0)), ball(2.0, (-8, 0, 0))]
    x = np.concatenate(pieces)
    mol = np.concatenate([np.full(len(p), d) for p, d in zip(pieces, (1, 1, 1, 2))])
    vel = np.concatenate([np.tile(v, (len(p), 1)) for p, v in zip(pieces, ([1, 0, 0], [0, 2, 0], [0, 0, 3], [-1, 0, 0]))])
    run = synthetic_run(tmp_path / "r", [(x, vel, np.zeros(len(x)))], mol, (6.0, 4.0))
    u = open_universe(run)
    n2 = int((mol == 2).sum())
    f = Fragments(u, SP, n_drops=2, smallest_drop_particles=n2).run()
    r = f.results
    sizes = sorted(len(p) for p in pieces)[::-1]
    assert r.n_fragments[0] == 4 and r.fragment_particles.tolist() == sizes
    # satellites: fragments below half the smaller drop (n2 particles): the two small balls
    assert r.n_satellites[0] == sum(len(p) < 0.5 * n2 for p in pieces) == 2
    big = np.argmax(r.fragment_particles)
    assert np.allclose(r.fragment_centre_um[big], [0, 0, 0], atol=1e-12)
    assert np.allclose(r.fragment_velocity_mps[big], [1, 0, 0])
    assert np.isclose(r.fragment_mass_pg[big], len(pieces[0]) * SP**3)
    assert r.fragment_mixing.max() == 0.0  # no piece mixes drops
    # a lattice ball: gyration tensor isotropic to the lattice's cubic symmetry
    assert r.fragment_kappa2[big] < 1e-12 and abs(r.fragment_rg_um[big] - np.sqrt(3 / 5) * 3.0) < 0.1


def test_cluster_cutoff_separates_gaps_above_it():
    a = ball(2.0)
    gap = 1.2 * SP  # surface to surface, along x, between lattice planes
    b = a + [a[:, 0].max() - a[:, 0].min() + gap, 0, 0]
    labels = cluster_labels(np.concatenate([a, b]), 1.1 * SP)
    assert labels.max() == 1
    labels = cluster_labels(np.concatenate([a, b - [0.2 * SP, 0, 0]]), 1.1 * SP)
    assert labels.max() == 0


def test_shape_of_a_rod():
    x = np.column_stack([np.linspace(0, 10, 101), np.zeros(101), np.zeros(101)])
    s = shape(x, np.ones(101))
    assert abs(s.kappa2 - 1.0) < 1e-12 and s.asphericity_um2 > 0


# ----------------------------------------------------------------------------- contact

def test_contact_radius_of_two_spheres_meeting_on_a_known_disk(tmp_path):
    R, a = 5.0, 3.0
    x, mol = two_spheres_with_contact(R, a)
    run = synthetic_run(tmp_path / "r", [(x, np.zeros_like(x), np.zeros(len(x)))], mol, (2 * R, 2 * R))
    c = ContactSections(open_universe(run), SP, [R, R]).run()
    # the lattice disk's edge is rough by about a spacing; sqrt(2 <r^2>) + SP/2 of its particles
    assert abs(c.results.radius_um[0, 0] - a) < SP
    assert abs(c.results.neck_radius_um[0, 0] - a) < SP  # the narrowest section is the contact disk
    assert c.results.onset_us[0] == 0.0


def test_contact_onset_and_separation_over_time(tmp_path):
    A, B = ball(2.0), ball(2.0)
    gaps = [3.0, 1.5, 0.3, 0.3, 2.0]  # surface gaps (um): touching at frames 2-3 (0.3 < 1.1 SP = 0.55)
    frames = []
    for g in gaps:
        x = np.concatenate([A - [2.0 + g / 2, 0, 0], B + [2.0 + g / 2, 0, 0]])
        frames.append((x, np.zeros_like(x), np.zeros(len(x))))
    mol = np.repeat([1, 2], [len(A), len(B)])
    run = synthetic_run(tmp_path / "r", frames, mol, (4.0, 4.0))
    u = open_universe(run)
    c = ContactSections(u, SP, [2.0, 2.0]).run()
    assert np.isclose(c.results.onset_us[0], 20 * DT)  # frame 2, step 20
    assert (c.results.contact_particles[:, 0] > 0).tolist() == [False, False, True, True, False]
    s = analyze(run, figures_too=False)
    assert s["regime"] == "bouncing/separation" and s["contact_onset_us"]["1-2"] == pytest.approx(0.02)


# ----------------------------------------------------------------------------- motion, speeds, energy

def test_uniform_translation(tmp_path):
    A, B = ball(2.5, (-4, 0, 0)), ball(2.5, (4, 0, 0))
    x0 = np.concatenate([A, B])
    V = np.array([3.0, 4.0, 0.0])  # |V| = 5 m/s
    frames = [(x0 + V * 10 * DT * k, np.tile(V, (len(x0), 1)), np.full(len(x0), 0.25)) for k in range(3)]
    mol = np.repeat([1, 2], [len(A), len(B)])
    run = synthetic_run(tmp_path / "r", frames, mol, (5.0, 5.0))
    u = open_universe(run)
    d = DropMotion(u, 2).run()
    assert np.allclose(d.results.velocity_mps, V, atol=1e-6)  # float32 velocities in MDAnalysis
    assert np.allclose(d.results.com_um[2] - d.results.com_um[0], V * 20 * DT, atol=1e-5)
    assert np.allclose(d.results.com_um[0, 0], [-4, 0, 0], atol=1e-5)
    vz = VelocityZones(u, SP, 2.6 * SP).run()
    assert np.allclose(vz.results.interior_mean_mps, 5.0, atol=1e-5) and vz.results.interior_particles[0] > 0
    assert np.all(vz.results.contact_particles == 0) and np.all(np.isnan(vz.results.contact_mean_mps))
    e = EnergyBudget(u).run()
    M = len(x0) * SP**3
    assert np.allclose(e.results.kinetic, 0.5 * M * 25.0, rtol=1e-6)
    assert np.allclose(e.results.internal, 0.25 * len(x0)) and np.allclose(e.results.drift_rel, 0.0, atol=1e-6)


def test_velocity_zones_see_faster_contact(tmp_path):
    R, a = 4.0, 2.5
    x, mol = two_spheres_with_contact(R, a)
    v = np.zeros_like(x)
    near = np.abs(x[:, 0]) < 1.0
    v[near] = [0.0, 0.0, 2.0]  # fluid squeezed out at the contact
    v[~near] = [0.0, 0.0, 1.0]
    run = synthetic_run(tmp_path / "r", [(x, v, np.zeros(len(x)))], mol, (2 * R, 2 * R))
    vz = VelocityZones(open_universe(run), SP, 2.6 * SP).run()
    assert vz.results.contact_mean_mps[0] > 1.5 and vz.results.interior_mean_mps[0] == pytest.approx(1.0, abs=1e-6)


# ----------------------------------------------------------------------------- regimes

def _one_frame(tmp_path, x, mol, diameters):
    return synthetic_run(tmp_path, [(x, np.zeros_like(x), np.zeros(len(x)))], mol, diameters)


def test_regimes_of_constructed_outcomes(tmp_path):
    R = 3.0
    A = ball(R)
    far = np.concatenate([A - [5, 0, 0], A + [5, 0, 0]])
    mol = np.repeat([1, 2], len(A))
    assert analyze(_one_frame(tmp_path / "far", far, mol, (6, 6)), figures_too=False)["regime"] == "no contact"

    touching = np.concatenate([A - [R + 0.2, 0, 0], A + [R + 0.2, 0, 0]])  # gap 0.4 < 0.55: touching
    s = analyze(_one_frame(tmp_path / "touch", touching, mol, (6, 6)), figures_too=False)
    assert s["regime"] == "flocculation" and abs(s["final_penetration"]["1-2"]) < 0.1

    merged = ball(R * 2 ** (1 / 3))  # one sphere of both volumes, its halves labelled by drop
    mol_m = np.where(merged[:, 0] < 0, 1, 2)
    s = analyze(_one_frame(tmp_path / "merged", merged, mol_m, (6, 6)), figures_too=False)
    assert s["regime"] == "coalescence" and s["final_penetration"]["1-2"] > 0.45  # 0.53 for a sphere

    pieces = np.concatenate([A - [R + 0.2, 0, 0], A + [R + 0.2, 0, 0], ball(0.6, (0, 8, 0))])
    mol_p = np.concatenate([mol, np.full(len(ball(0.6)), 2)])
    s = analyze(_one_frame(tmp_path / "frag", pieces, mol_p, (6, 6)), figures_too=False)
    assert s["regime"] == "fragmentation" and s["satellites"] == 1 and s["fragments"] == 2


def test_drops_pressed_flat_across_a_film_are_a_floc(tmp_path):
    """The paper's model at 0.5 m/s stops its drops a film of about one spacing apart: two
    flattened drops 2.4 spacings apart (beyond the 1.1-spacing contact cutoff, inside the
    2.6-spacing kernel support) are a floc; the same gap between round drops is not."""
    R = 3.0
    A = ball(R, (-2.6, 0, 0))
    A = A[A[:, 0] < -0.375]  # flat face at x = -0.6
    flat = np.concatenate([A, -A])
    mol = np.repeat([1, 2], len(A))
    s = analyze(_one_frame(tmp_path / "flat", flat, mol, (6, 6)), figures_too=False)
    assert s["final_gap_um"]["1-2"] == pytest.approx(1.2)  # the two faces, exactly on the lattice
    assert s["contact_onset_us"]["1-2"] is None and s["final_penetration"]["1-2"] > 0
    assert s["regime"] == "flocculation" and "film" in s["regime_reason"]
    B = ball(R)
    round_ = np.concatenate([B - [R + 0.35, 0, 0], B + [R + 0.35, 0, 0]])  # faces 0.7 um apart, not flattened
    s = analyze(_one_frame(tmp_path / "round", round_, np.repeat([1, 2], len(B)), (6, 6)), figures_too=False)
    assert s["final_gap_um"]["1-2"] == pytest.approx(0.7) and s["final_penetration"]["1-2"] < 0
    assert s["regime"] == "no contact"


def test_a_stray_particle_does_not_make_drops_touch(tmp_path):
    """A particle of drop 2 that has crossed to drop 1's surface is part of drop 1's piece: the
    drops, 3 um apart, have not touched."""
    R = 2.0
    A, B = ball(R, (-R - 1.5, 0, 0)), ball(R, (R + 1.5, 0, 0))
    stray = np.array([[-1.5 + 0.8 * SP, 0.0, 0.0]])  # 0.8 spacings from drop 1's face
    x = np.concatenate([A, B, stray])
    mol = np.concatenate([np.full(len(A), 1), np.full(len(B), 2), [2]])
    s = analyze(_one_frame(tmp_path / "stray", x, mol, (4, 4)), figures_too=False)
    assert s["contact_onset_us"]["1-2"] is None and s["final_gap_um"]["1-2"] == pytest.approx(3.0)
    assert s["regime"] == "no contact"


def test_classify_prefers_fragmentation_and_names_pairs():
    out = classify(radii_um=[1, 1, 1], final_drop_counts=np.array([[10, 10, 0], [0, 0, 10]]), n_satellites=0,
                   pairs=[(1, 2), (1, 3), (2, 3)], onset_us=[0.1, np.nan, np.nan],
                   final_neck_um=np.array([0.6, 0, 0]), final_penetration=np.array([0.4, -1, -1]))
    assert out.regime == "coalescence" and out.pairs == {"1-2": "coalesced", "1-3": "never touched",
                                                         "2-3": "never touched"}
    out = classify(radii_um=[1, 1], final_drop_counts=np.array([[10, 10], [0, 3]]), n_satellites=1,
                   pairs=[(1, 2)], onset_us=[0.1], final_neck_um=[0.6], final_penetration=np.array([0.4]))
    assert out.regime == "fragmentation"
    # a wide flat contact without moving into one another, and a deep one through a narrow neck
    for neck, pen in ((0.9, 0.05), (0.3, 0.4)):
        out = classify(radii_um=[1, 1], final_drop_counts=np.array([[10, 10]]), n_satellites=0, pairs=[(1, 2)],
                       onset_us=[0.1], final_neck_um=[neck], final_penetration=[pen])
        assert out.regime == "flocculation", (neck, pen)


# ----------------------------------------------------------------------------- files

def test_frame_cache_changes_nothing(tmp_path, monkeypatch):
    """The parsed-frame cache of open_universe serves the figures' and the results file's
    passes: the same summary and the same results.h5 arrays as re-reading the dump."""
    import h5py

    from lammps_drops.analysis import trajectory

    A, B = ball(2.0, (-2.3, 0, 0)), ball(2.0, (2.3, 0, 0))
    x0 = np.concatenate([A, B])
    rng = np.random.default_rng(1)
    frames = [(x0 + 0.05 * k, rng.normal(size=x0.shape), rng.uniform(size=len(x0))) for k in range(4)]
    mol = np.repeat([1, 2], [len(A), len(B)])
    cached = analyze(synthetic_run(tmp_path / "cached", frames, mol, (4.0, 4.0)))
    u = open_universe(tmp_path / "cached")
    for _ in u.trajectory:
        pass
    assert len(u.trajectory._frame_cache) == 4  # every frame parsed once and kept
    monkeypatch.setattr(trajectory, "CACHE_BYTES", 0)
    plain = analyze(synthetic_run(tmp_path / "plain", frames, mol, (4.0, 4.0)))
    assert {k: v for k, v in cached.items() if k != "run_dir"} == {k: v for k, v in plain.items() if k != "run_dir"}
    with h5py.File(tmp_path / "cached" / "results.h5") as f, h5py.File(tmp_path / "plain" / "results.h5") as g:
        for key in ("particles/trajectory/position/value", "particles/trajectory/velocity/value",
                    "observables/p/value", "analysis/contact/gap_um"):
            assert np.array_equal(f[key][()], g[key][()]), key
    assert (tmp_path / "cached" / "figures" / "snapshots.png").read_bytes() == \
        (tmp_path / "plain" / "figures" / "snapshots.png").read_bytes()


def test_results_h5_reads_back_in_mdanalysis(tmp_path):
    import h5py
    import MDAnalysis as mda

    A, B = ball(2.0, (-2.3, 0, 0)), ball(2.0, (2.3, 0, 0))
    x0 = np.concatenate([A, B])
    rng = np.random.default_rng(0)
    frames = [(x0 + 0.01 * k, rng.normal(size=x0.shape), rng.uniform(size=len(x0))) for k in range(3)]
    mol = np.repeat([1, 2], [len(A), len(B)])
    run = synthetic_run(tmp_path / "r", frames, mol, (4.0, 4.0))
    s = analyze(run)
    for key in ("regime", "fragments", "contact_onset_us", "max_speed_contact_mps", "mean_speed_interior_mps",
                "energy_drift_rel", "particles", "t_end_us"):
        assert key in s
    u = open_universe(run)
    h = mda.Universe(str(run / "particles.data"), str(run / "results.h5"), format="H5MD",
                     atom_style="id type rho esph cv x y z", convert_units=False)
    assert h.trajectory.n_frames == 3
    for ts_a, ts_b in zip(u.trajectory, h.trajectory):
        assert np.array_equal(ts_a.positions, ts_b.positions) and np.array_equal(ts_a.velocities, ts_b.velocities)
        assert ts_a.time == pytest.approx(ts_b.time)
    with h5py.File(run / "results.h5") as f:
        assert json.loads(f["particles/trajectory"].attrs["units"])["position"] == "um"
        assert f["analysis/contact/onset_us"].attrs["unit"] == "us"
        assert f["analysis/energy/kinetic"].attrs["unit"].startswith("pg um^2/us^2")
        assert np.allclose(f["observables/rho/value"][1], 1.0) and f["observables/esph/value"].shape == (3, len(x0))
        assert f.attrs["scenario_hash"] == json.loads((run / "manifest.json").read_text())["scenario_hash"]
    for name in ("snapshots", "velocity", "timeseries"):
        assert (run / "figures" / f"{name}.png").stat().st_size > 20_000
    assert json.loads((run / "manifest.json").read_text())["analysis"]["regime"] == s["regime"]


def test_a_failed_results_write_leaves_no_file(tmp_path, monkeypatch):
    A = ball(2.0)
    run = synthetic_run(tmp_path / "r", [(A, np.zeros_like(A), np.zeros(len(A)))], np.ones(len(A), int), (4.0,))
    from lammps_drops.analysis import results

    def boom(*a, **k):
        raise OSError("disk full")

    monkeypatch.setattr(results, "unit_of", boom)
    with pytest.raises(OSError):
        analyze(run, figures_too=False)
    assert not (run / "results.h5").exists() and not list(run.glob(".results.h5*"))
    assert not (run / "summary.json").exists()


def test_cli_run_with_analyze(tmp_path, capsys):
    from lammps_drops.cli import main

    out = tmp_path / "run"
    rc = main(["run", "coalescence", "-o", str(out), "--no-progress", "--analyze", "--set", "numerics.particles=4000",
               "--set", "run.end_time_us=0.01"])
    assert rc == 0
    assert "regime:" in capsys.readouterr().out
    s = json.loads((out / "summary.json").read_text())
    assert s["particles"] == 4015 and s["t_end_us"] == pytest.approx(0.01, rel=0.05)
    assert main(["analyze", str(tmp_path / "nothing")]) == 3


def test_one_pass_gives_what_separate_runs_give(tmp_path):
    from lammps_drops.analysis.analyses import AllAnalyses

    A, B = ball(2.0), ball(2.0)
    frames = []
    rng = np.random.default_rng(3)
    for g in (1.5, 0.3, 0.1):
        x = np.concatenate([A - [2.0 + g / 2, 0, 0], B + [2.0 + g / 2, 0, 0]])
        frames.append((x, rng.normal(size=x.shape), rng.uniform(size=len(x))))
    mol = np.repeat([1, 2], [len(A), len(B)])
    u = open_universe(synthetic_run(tmp_path / "r", frames, mol, (4.0, 4.0)))

    def make():
        return {"f": Fragments(u, SP, 2, len(A)), "c": ContactSections(u, SP, [2.0, 2.0]),
                "v": VelocityZones(u, SP, 2.6 * SP), "e": EnergyBudget(u), "d": DropMotion(u, 2)}

    alone, together = make(), make()
    for a in alone.values():
        a.run()
    AllAnalyses(u, together).run()
    for key in alone:
        ra, rt = alone[key].results, together[key].results
        assert set(ra) == set(rt)
        for name in ra:
            assert np.array_equal(np.asarray(ra[name]), np.asarray(rt[name]), equal_nan=True), (key, name)


def test_views_leave_out_what_was_thrown_off_and_count_it():
    """A lone particle thrown 50 radii off a drop sets no axis limit and is counted as outside the
    view; so do a few satellites of 10 particles each beyond a gap (at most 2 % of the particles at
    each end, VIEW_OUTLIER_FRACTION); a drop itself is never cut (its particles lie closer than the
    gap of 4 pads), nor a second drop of many particles however far it went."""
    from types import SimpleNamespace

    from lammps_drops.analysis.figures import _limits, _outside

    def view(x, pad=0.1):
        return _limits(SimpleNamespace(trajectory=[SimpleNamespace(positions=x)]), [0], pad)

    rng = np.random.default_rng(3)
    drop = rng.uniform(-1.0, 1.0, (4000, 3))
    stray = np.vstack([drop, [[50.0, 0.0, 0.0]]])
    lo, hi = view(stray)
    assert hi[0] < 1.2 and lo[0] > -1.2 and _outside(stray, lo, hi) == 1
    lo, hi = view(drop)     # nothing thrown off: the drop's whole extent, a pad beyond
    assert lo[0] == pytest.approx(drop[:, 0].min() - 0.1) and hi[1] == pytest.approx(drop[:, 1].max() + 0.1)
    satellites = np.vstack([drop] + [c + 0.01 * rng.standard_normal((10, 3)) for c in
                                     ([[-40.0, -20.0, 0.0]], [[-20.0, -30.0, 0.0]], [[-10.0, -8.0, 0.0]])])
    lo, hi = view(satellites)
    assert lo[0] > -1.2 and lo[1] > -1.2 and _outside(satellites, lo, hi) == 30
    # more than 2 % of the particles beyond the gap: a drop, kept in view
    two = np.vstack([drop, drop[:1000] + [30.0, 0.0, 0.0]])
    lo, hi = view(two)
    assert hi[0] > 30.9 and _outside(two, lo, hi) == 0
