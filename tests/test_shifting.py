"""Particle shifting and free-surface detection (docs/equations.md, "Particle shifting"), in the
plugin (fix pair reads its per-atom shift and flags) and the reference solver."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from lammps_drops.engine.datafile import write_data_file
from lammps_drops.engine.session import open_lammps, run_commands
from lammps_drops.eos import make_eos, write_table
from lammps_drops.geometry import ParticleSet
from lammps_drops.geometry.lattice import lattice_points
from lammps_drops.reference import PairList, PairOptions, Rates

from conftest import per_atom, system_commands

SPACING = 1.0
H = 2.6 * SPACING
R = 8.0


def _ball(jitter=0.0, seed=0, radius=R):
    x = lattice_points("sc", SPACING, radius + 1)
    x = x[np.linalg.norm(x, axis=1) <= radius]
    x = x + np.random.default_rng(seed).uniform(-jitter, jitter, x.shape) * SPACING
    n = len(x)
    return ParticleSet(x_um=x, v_mps=np.zeros((n, 3)), drop=np.zeros(n, dtype=np.int64), mass_pg=SPACING**3,
                       rho=np.ones(n), e=np.zeros(n), spacing_um=SPACING)


def _lammps(tmp_path, p, shift="shift 2.0 30.0 0.95 1.0", steps=0, dt=1e-4, extra=""):
    """Run ``steps`` steps; the shift and the flags of the last evaluation (None without shifting)."""
    write_table(make_eos("paper"), tmp_path / "t.table")
    write_data_file(tmp_path / "p.data", p, margin_um=4.0)
    lmp = open_lammps()
    try:
        run_commands(lmp, system_commands(str(tmp_path / "p.data")) + f"""
pair_style sph/tabeos {tmp_path}/t.table kernel cubic artificial 0.1 0 delta 0.1 {shift} {extra}
pair_coeff * * {H}
fix integrate all sph/drops
{"fix shift all pair 1 sph/tabeos shift 0 surface 0" if shift else ""}
timestep {dt}
run {steps}
""")
        from lammps import LMP_STYLE_ATOM, LMP_TYPE_ARRAY

        out = {"x": per_atom(lmp, "x"), "v": per_atom(lmp, "v")}
        if shift:
            ids = np.array(lmp.numpy.extract_atom("id"), dtype=np.int64)
            sh = np.array(lmp.numpy.extract_fix("shift", LMP_STYLE_ATOM, LMP_TYPE_ARRAY), dtype=float)[np.argsort(ids)]
            out.update(shift=sh[:, :3], surface=sh[:, 3])
        return out
    finally:
        lmp.close()


def _reference(p, dt=1e-4, sheet=False):
    opt = PairOptions(support_um=H, shift_coeff=2.0, shift_uref_mps=30.0, shift_threshold=0.95, shift_dp_um=1.0,
                      shift_sheet_normal=sheet)
    pairs = PairList(H, 0.3)
    pairs.build(p.x_um)
    return Rates(opt, make_eos("paper")).shift(p.x_um, p.rho, np.full(len(p), p.mass_pg), pairs, dt)


def test_surface_detector_marks_the_outer_shell_of_a_sphere_and_nothing_inside(tmp_path):
    p = _ball()
    depth = R - np.linalg.norm(p.x_um, axis=1)
    lam = _lammps(tmp_path, p)
    _, flags = _reference(p)
    np.testing.assert_array_equal(lam["surface"], flags)  # both engines flag the same particles
    at = flags == 2
    # every particle of the outermost layer, and nothing deeper than 1.5 spacings (the stepped
    # surface of a lattice sphere leaves some second-layer particles open to the outside: 1.07 deep)
    assert at[depth < 0.5].all()
    assert not at[depth > 1.5].any()
    assert (flags[depth > H + 0.5] == 0).all()  # the deep interior is not even near the surface


def test_a_uniform_lattice_does_not_shift_inside(tmp_path):
    p = _ball()
    depth = R - np.linalg.norm(p.x_um, axis=1)
    lam = _lammps(tmp_path, p)
    inside = depth > H + 0.5  # whole neighbourhoods: the gradient cancels by symmetry
    assert np.max(np.abs(lam["shift"][inside])) < 1e-12 * SPACING
    dr, _ = _reference(p)
    assert np.max(np.abs(dr[inside])) < 1e-12 * SPACING


def test_the_shift_is_along_the_surface_where_the_surface_is_near(tmp_path):
    p = _ball(jitter=0.1, seed=3)
    lam = _lammps(tmp_path, p)
    near = lam["surface"] > 0
    c = -p.x_um[near] / np.linalg.norm(p.x_um[near], axis=1)[:, None]  # inward radial, ~ the normal
    radial = np.abs(np.einsum("ij,ij->i", lam["shift"][near], c))
    # the normal is the colour gradient's direction, close to radial: the radial part is small.
    # Measured: median radial fraction 0.138-0.146 (seeds 3-5); without the projection the same
    # particles' shift is 0.964 radial.  0.3 lies between, with room both ways
    assert np.median(radial / np.maximum(np.linalg.norm(lam["shift"][near], axis=1), 1e-300)) < 0.3
    assert np.max(np.abs(lam["shift"][~near])) > 0  # inside a jittered drop something shifts


def test_shifting_keeps_momentum_and_regularises_a_disordered_drop(tmp_path):
    """Positions only: the momentum is what the pairwise forces leave (zero here, to round-off); and
    a drop jittered by 0.25 spacings at rest becomes more regular than without shifting."""
    p = _ball(jitter=0.25, seed=1, radius=6.0)
    p = ParticleSet(x_um=p.x_um, v_mps=np.random.default_rng(2).normal(0, 0.5, p.x_um.shape), drop=p.drop,
                    mass_pg=p.mass_pg, rho=p.rho, e=p.e, spacing_um=SPACING)
    p.v_mps[:] -= p.v_mps.mean(axis=0)
    out = {}
    for label, shift in (("on", "shift 4.0 30.0 0.95 1.0"), ("off", "")):
        (tmp_path / label).mkdir()
        out[label] = _lammps(tmp_path / label, p, shift=shift, steps=2000, dt=1.4e-4)
    v = out["on"]["v"]
    assert np.linalg.norm(v.sum(axis=0)) < 1e-12 * np.sum(np.linalg.norm(v, axis=1))

    def spread(x):
        d, _ = cKDTree(x).query(x, k=2)
        return float(np.std(d[:, 1]))

    assert spread(out["on"]["x"]) < 0.7 * spread(out["off"]["x"]), (spread(out["on"]["x"]), spread(out["off"]["x"]))
    # and the drop keeps its size: no particle pushed out of the surface
    r_on, r0 = np.linalg.norm(out["on"]["x"], axis=1).max(), np.linalg.norm(p.x_um, axis=1).max()
    assert r_on < r0 + 0.5 * SPACING


def _film(layers, jitter=0.1, seed=4, radius=8.0):
    """A flat disc ``layers`` square-lattice layers thick across z, jittered in all three directions."""
    g = np.arange(-radius, radius + 0.5) * SPACING
    gx, gy = np.meshgrid(g, g, indexing="ij")
    keep = np.hypot(gx, gy) <= radius
    x = np.vstack([np.c_[gx[keep], gy[keep], np.full(keep.sum(), (k - (layers - 1) / 2) * SPACING)]
                   for k in range(layers)])
    x = x + np.random.default_rng(seed).uniform(-jitter, jitter, x.shape) * SPACING
    n = len(x)
    return ParticleSet(x_um=x, v_mps=np.zeros((n, 3)), drop=np.zeros(n, dtype=np.int64), mass_pg=SPACING**3,
                       rho=np.ones(n), e=np.zeros(n), spacing_um=SPACING)


def test_the_sheet_normal_keeps_a_films_shift_in_its_plane(tmp_path):
    """shift ... sheet: across a film one particle thick the colour gradient has no part across the
    film (by symmetry), so the default projection removes an in-plane remnant and leaves a part of the
    shift across the film; with B's deficient direction the shift stays in the plane.  Both engines
    agree to round-off."""
    p = _film(1)
    inner = np.hypot(p.x_um[:, 0], p.x_um[:, 1]) < 8.0 - H - 1.0  # whole in-plane neighbourhoods
    out = {}
    for label, sheet in (("plain", False), ("sheet", True)):
        (tmp_path / label).mkdir()
        lam = _lammps(tmp_path / label, p, shift="shift 2.0 30.0 0.95 1.0" + (" sheet" if sheet else ""))
        dr, flags = _reference(p, sheet=sheet)
        np.testing.assert_allclose(lam["shift"], dr, rtol=0, atol=1e-13 * np.max(np.abs(dr)))
        np.testing.assert_array_equal(lam["surface"], flags)
        length = np.linalg.norm(dr[inner], axis=1)
        out[label] = np.median(np.abs(dr[inner, 2]) / np.maximum(length, 1e-300))
    # the share of each inner particle's shift that is across the film (z), median.  Measured, seeds
    # 4-6: plain 0.23-0.34, sheet 0.015-0.022 (B's eigenvector tilts with the jitter of 0.1 spacings, and
    # a deficient direction within 18 degrees of the normal is removed only in part; lambda_min
    # 0.003-0.013 there); bounds with room both ways
    assert out["plain"] > 0.15, out
    assert out["sheet"] < 0.05, out


@pytest.mark.parametrize("body", ["film", "ball"])
def test_the_sheet_normal_never_changes_the_shift_along_the_normal(body):
    """shift ... sheet removes B's deficient directions only beyond the colour gradient's normal, so
    the shift's part along that normal is the plain projection's (to round-off): at a thin rim, whose
    normal points out of it while B's deficient direction is across the disc, the shift does not push
    particles out of the liquid (a first form that replaced the normal by B's directions did: a
    32-across collision shed 3.6 % of its particles as spray by 184 us, against 0.2 %).  On the ball 7 of
    its 2109 particles have lambda_min below 0.35, where the sheet step changes the shift (by up to 1.7 %
    of the largest): those are what its case tests."""
    from lammps_drops.reference.kernels import make_kernel
    from lammps_drops.reference.shifting import free_surface

    p = _film(1) if body == "film" else _ball(jitter=0.1, seed=3)
    pairs = PairList(H, 0.0)
    pairs.build(p.x_um)
    n = free_surface(p.x_um, np.full(len(p), p.mass_pg) / p.rho, pairs, make_kernel("cubic"), H, 0.95, 1.0)[1]
    plain, _ = _reference(p)
    sheet, _ = _reference(p, sheet=True)
    along = np.einsum("ij,ij->i", sheet - plain, n)
    assert np.max(np.abs(along)) < 1e-12 * np.max(np.abs(plain))


def test_the_sheet_normal_leaves_a_thick_bodys_shift_as_it_was(tmp_path):
    """Where every eigenvalue of B is above SHEET_LAMBDA_HI (a drop's surface: about 0.5 and up) the
    sheet projection is the colour gradient's, to the last bit."""
    from lammps_drops.reference.shifting import SHEET_LAMBDA_HI, free_surface
    from lammps_drops.reference.kernels import make_kernel

    p = _ball(jitter=0.1, seed=3)
    pairs = PairList(H, 0.0)
    pairs.build(p.x_um)
    lam = free_surface(p.x_um, np.full(len(p), p.mass_pg) / p.rho, pairs, make_kernel("cubic"), H, 0.95, 1.0)[3]
    thick = lam > SHEET_LAMBDA_HI
    plain, _ = _reference(p)
    sheet, _ = _reference(p, sheet=True)
    assert thick.mean() > 0.9  # most of the ball; its sharpest corners may fall below
    np.testing.assert_array_equal(plain[thick], sheet[thick])
