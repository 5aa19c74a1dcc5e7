"""Surface tension: the continuum surface force (docs/equations.md, "Surface tension") in both
engines and by hand, and the scenario fields that switch it on (physical water, a reduced sound speed)."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from lammps_drops import crossval as cv
from lammps_drops.eos import make_eos
from lammps_drops.errors import ScenarioError
from lammps_drops.geometry import ParticleSet
from lammps_drops.io import read_thermo_csv
from lammps_drops.presets import preset
from lammps_drops.reference import PairList, PairOptions, make_kernel, tension
from lammps_drops.scenario import Drop, Material, Numerics, RunControl, Scenario


def _at_rest(x, spacing_um=1.0):
    """Particles of spacing^3 pg at rest at rho0 = 1 with e = 0: the paper's EOS gives P = 0,
    so the surface force is the only force."""
    n = len(x)
    return ParticleSet(x_um=np.asarray(x, float), v_mps=np.zeros((n, 3)), drop=np.zeros(n, dtype=int),
                       mass_pg=spacing_um**3, rho=np.ones(n), e=np.zeros(n), spacing_um=spacing_um)


def _by_hand(x, V, H, sigma, model="layer", conserve=False):
    """The equations of docs/equations.md ("Surface tension") with plain loops over all pairs."""
    k = make_kernel("cubic")
    n = len(x)
    h = H / 2
    cn = np.zeros((n, 3))
    for i in range(n):
        for j in range(n):
            if i != j:
                d = x[i] - x[j]
                cn[i] += V[j] * d * float(k.f(np.array([np.linalg.norm(d)]), H)[0])
    mag = np.linalg.norm(cn, axis=1)
    reliable = mag * h > 0.1
    source = np.ones(n)
    if model == "layer":  # the weight as a curvature source: 1 at lambda_min <= 0.65, 0 from 0.75, smoothstep
        for i in range(n):
            B = np.zeros((3, 3))
            for j in range(n):
                if j != i:
                    d = x[i] - x[j]
                    B -= V[j] * float(k.f(np.array([np.linalg.norm(d)]), H)[0]) * np.outer(d, d)
            t = min(max((0.75 - np.linalg.eigvalsh(B)[0]) / 0.1, 0.0), 1.0)
            source[i] = t * t * (3 - 2 * t)
    nh = np.where(reliable[:, None], cn / np.where(mag > 0, mag, 1)[:, None], 0.0)
    kappa, has = np.zeros(n), np.zeros(n)
    energy = 0.0
    for i in range(n):
        energy += 2 * sigma * V[i] * mag[i]
        if not reliable[i]:
            continue
        B, G = np.zeros((3, 3)), np.zeros((3, 3))
        for j in range(n):
            if j == i or not reliable[j]:
                continue
            d = x[i] - x[j]
            F = float(k.f(np.array([np.linalg.norm(d)]), H)[0])
            B += V[j] * (-F) * np.outer(d, d)
            G += V[j] * F * np.outer(d, nh[j] - nh[i])
        if abs(np.linalg.det(B)) <= 1e-3 * np.trace(B) ** 3:
            continue  # the neighbours do not span 3-D: no curvature
        kappa[i] = min(max(-np.trace(np.linalg.solve(B, G)), -2 / h), 2 / h)
        has[i] = source[i]
    if model == "layer":  # the Shepard average of the curvatures there are, at every particle
        kbar = np.zeros(n)
        for i in range(n):
            w = np.array([float(k.w(np.array([np.linalg.norm(x[i] - x[j])]), H)[0]) for j in range(n)])
            num, den = np.sum(V * w * has * kappa), np.sum(V * w * has)
            kbar[i] = num / den if den > 0 else 0.0
        kappa = kbar
    force = 2 * sigma * (V * kappa)[:, None] * cn
    if conserve:  # the net force off again, in proportion to each particle's V |n|
        share = V * mag
        force = force - np.outer(share, force.sum(axis=0)) / share.sum()
    if conserve == 2:  # and the torque about the share-weighted centroid, as a rigid rotation field
        c = sum(share[i] * x[i] for i in range(n)) / share.sum()
        T, I = np.zeros(3), np.zeros((3, 3))
        for i in range(n):
            r = x[i] - c
            T += np.cross(r, force[i])
            I += share[i] * (np.dot(r, r) * np.eye(3) - np.outer(r, r))
        w = np.linalg.solve(I, T)
        force = np.array([force[i] - share[i] * np.cross(w, x[i] - c) for i in range(n)])
    return force, energy


@pytest.fixture(scope="module")
def cap():
    """A half-ball cap of 60-odd jittered lattice particles: curved surfaces, every particle near one."""
    from lammps_drops.geometry.lattice import lattice_points

    rng = np.random.default_rng(3)
    x = lattice_points("sc", 1.0, 4.0)
    x = x[(np.linalg.norm(x, axis=1) <= 3.0) & (x[:, 2] >= 0)]
    return x + rng.uniform(-0.1, 0.1, x.shape)


@pytest.mark.parametrize("model,conserve", [("layer", 0), ("reliable", 0), ("layer", 1), ("reliable", 1), ("layer", 2)])
def test_csf_force_by_hand_in_both_engines(tmp_path, cap, model, conserve):
    H, sigma = 2.6, 72.0
    p = _at_rest(cap)
    opt = PairOptions(support_um=H, kernel="cubic", tension=sigma, tension_model=model, tension_conserve=conserve,
                      rho_min=0.5, rho_max=1.5)
    force, energy = _by_hand(cap, np.ones(len(cap)), H, sigma, model, conserve)
    assert np.abs(force).max() > 10.0 and energy > 0  # a real force on a curved cap
    net = np.linalg.norm(force.sum(axis=0)) / np.abs(force).sum()
    if conserve:
        assert net < 1e-14  # round-off of the sums
    else:  # the plain CSF does not conserve momentum on a cap: its curvature is not uniform
        assert net > 1e-2
    if model == "layer":  # it acts on particles the reliable model leaves alone
        reliable_force = _by_hand(cap, np.ones(len(cap)), H, sigma, "reliable")[0]
        assert np.count_nonzero(np.linalg.norm(force, axis=1)) > np.count_nonzero(np.linalg.norm(reliable_force, axis=1))
    lam = cv.lammps_state(p, opt, make_eos("paper"), tmp_path)
    ref = cv.reference_evaluation(p, opt, make_eos("paper"))
    scale = np.abs(force).max()
    for got in (lam, ref):
        # summation order only: 1e-12 of the largest force
        assert np.abs(got["f"] - force).max() < 1e-12 * scale
        assert got["pe"] == pytest.approx(energy, rel=1e-12)
        assert np.all(got["desph"] == 0.0) and np.all(got["drho"] == 0.0)  # at rest
        if conserve:
            assert np.linalg.norm(got["f"].sum(axis=0)) < 1e-12 * np.abs(force).sum()
        torque = np.linalg.norm(np.cross(cap, got["f"]).sum(axis=0))
        arm = np.abs(cap).max() * np.abs(force).sum()
        if conserve == 2:  # round-off of the sums (arm: the largest torque the forces could have)
            assert torque < 1e-12 * arm
        elif not conserve:  # the plain CSF has a torque on a jittered cap
            assert torque > 1e-4 * arm


def test_csf_on_a_lattice_sphere_gives_its_area_and_curvature():
    """Consistency at 24 particles per diameter: the area lambda sum V |n| within 7 % of 4 pi R^2 and the
    |n|-weighted curvature within 25 % of 2/R (the one-sided band's first-order bias, which the
    capillary study measures against resolution)."""
    from lammps_drops.geometry.lattice import lattice_points

    R, dx = 5.0, 10.0 / 24
    x = lattice_points("sc", dx, R + dx)
    x = x[np.linalg.norm(x, axis=1) <= R]
    pairs = PairList(2.6 * dx, 0.0)
    pairs.build(x)
    V = np.full(len(x), dx**3)
    # the reliable model: each particle's own curvature (the layer model's |n|-weighted average of
    # kbar is +28 % here, measured: its sources are the outer shell only)
    force, energy, diag = tension.csf_at(x, np.ones(len(x)), V, pairs, make_kernel("cubic"), 2.6 * dx, 1.0, model="reliable")
    assert energy == pytest.approx(4 * math.pi * R**2, rel=0.07)
    w = V * np.linalg.norm(diag["normal"], axis=1)
    assert np.sum(w * diag["curvature"]) / np.sum(w) == pytest.approx(2 / R, rel=0.25)
    # inward everywhere it acts, and momentum nearly balanced by symmetry
    radial = np.einsum("ij,ij->i", force, x)
    assert np.all(radial[np.abs(radial) > 1e-9] < 0)
    assert np.linalg.norm(force.sum(axis=0)) < 1e-9 * np.abs(force).sum()


def _rounded_disc(spacing_um, radius_um, half_thickness_um, seed):
    """hcp points, jittered by 0.05 spacings, within half_thickness of a flat disc of radius_um (z = 0):
    two flat faces joined by a half-torus rim."""
    from lammps_drops.geometry.lattice import lattice_points

    x = lattice_points("hcp", spacing_um, radius_um + half_thickness_um + 2 * spacing_um)
    x = x + np.random.default_rng(seed).normal(scale=0.05 * spacing_um, size=x.shape)
    out = np.hypot(np.maximum(np.hypot(x[:, 0], x[:, 1]) - radius_um, 0.0), x[:, 2])
    return x[out <= half_thickness_um]


@pytest.mark.parametrize("seed", [1, 2])
def test_the_water_csf_does_the_work_a_spreading_discs_area_takes(seed):
    """Virtual work: under the incompressible extension v = a (x, y, -2z) a rounded disc's area grows at
    a (4 pi R^2 + pi^2 t R) (surface divergence of v over its faces and rim, R to the rim, t the half
    thickness), so a consistent surface force's power -sum f . v is sigma times that.  The disc is
    6.8 spacings thick (2 supports), as the 300 um collisions' disc at 32 across.  The water scheme's
    CSF (layer model, surface-referred curvature, sheet faces, net force and torque removed) gives
    1.004-1.012 over three jitters, 1.008 at 1.5 times the resolution: 5 %, the Laplace test's bar.  The
    level sets' curvature gives 1.25-1.27 (1.16 at 1.5 times): it does a quarter more work than the area
    stores, which this test would catch.  The colour area sigma A_CSF (thermo pe) grows at only 0.85 of
    the exact rate here, so it is not the energy this force conserves."""
    dx, R, t = 4.6875, 48.0, 16.0
    x = _rounded_disc(dx, R, t, seed)
    v = np.column_stack([x[:, 0], x[:, 1], -2.0 * x[:, 2]])  # a = 1/us
    H = 3.5 * dx
    pairs = PairList(H, 0.0)
    pairs.build(x)
    rho, mass, kernel = np.ones(len(x)), np.full(len(x), dx**3), make_kernel("wendland")
    exact = 4 * math.pi * R**2 + math.pi**2 * t * R   # um^2/us, sigma = 1
    ratios = {}
    for surface in (True, False):
        force, _, _ = tension.csf_at(x, rho, mass, pairs, kernel, H, 1.0, model="layer", conserve=2,
                                     surface_curvature=surface, sheet_faces=True)
        ratios[surface] = -float(np.einsum("ij,ij->", force, v)) / exact
    assert ratios[True] == pytest.approx(1.0, abs=0.05)
    assert ratios[False] > 1.15


def _jittered_ball():
    """sc points of spacing 1 um within 3.6 um of the origin, each moved by up to 0.15 um per axis (seed 3)."""
    from lammps_drops.geometry.lattice import lattice_points

    x = lattice_points("sc", 1.0, 5.0)
    x = x[np.linalg.norm(x, axis=1) <= 3.6]
    return x + np.random.default_rng(3).uniform(-0.15, 0.15, x.shape)


def _jittered_sphere_curvature(radius, jitter, smooth):
    """The |n|-weighted mean curvature (1/um) over the particles that get one, on an hcp ball of spacing
    1 um (Wendland at 3.5), each point moved by a normal deviate of ``jitter`` um per axis (seed 1)."""
    from lammps_drops.geometry.lattice import lattice_points

    x = lattice_points("hcp", 1.0, radius + 2.0)
    x = x[np.linalg.norm(x, axis=1) <= radius]
    x = x + np.random.default_rng(1).normal(scale=jitter, size=x.shape)
    pairs = PairList(3.5, 0.0)
    pairs.build(x)
    _, _, diag = tension.csf_at(x, np.ones(len(x)), np.ones(len(x)), pairs, make_kernel("wendland"), 3.5, 1.0,
                                model="layer", conserve=2, surface_curvature=True, sheet_faces=True,
                                smooth_normals=smooth)
    w = np.linalg.norm(diag["normal"], axis=1) * (diag["curvature"] != 0.0)
    return float(np.average(diag["curvature"], weights=w))


def test_smoothed_normals_take_the_disorder_bias_out_of_the_curvature():
    """Disorder of 0.1 spacings raises the curvature of a ball of 16 spacings' radius (a 300 um drop at
    32 across) by 20-23 % with the raw normals, and of a ball of 8 (16 across) by 6-7 %: the bias grows
    as h shrinks against the radius, so a finer resolution puts more force on the same surface (two
    seeds, measured).  With the same-side smoothed normals both are within 2 % of the lattice's own
    value (measured 1.002-1.020; bound 5 %, the Laplace test's bar, which the raw normals miss by 4x
    at 16 spacings)."""
    ratio = {(R, smooth): _jittered_sphere_curvature(R, 0.1, smooth) / _jittered_sphere_curvature(R, 0.0, smooth)
             for R in (8.0, 16.0) for smooth in (False, True)}
    assert ratio[16.0, False] > 1.12
    assert ratio[16.0, False] - 1.0 > 2.0 * (ratio[8.0, False] - 1.0)
    for R in (8.0, 16.0):
        assert ratio[R, True] == pytest.approx(1.0, abs=0.05)


def test_smooth_normals_in_both_engines(tmp_path):
    """LAMMPS (keyword smoothnormals) and the reference agree to round-off on a jittered ball
    (Wendland at 3.5 spacings, the water scheme's curvature and sheet rule), where smoothing the
    normals changes the force by 5.2 % of its largest value (measured; bound 1 %)."""
    p = _at_rest(_jittered_ball())
    opt = PairOptions(support_um=3.5, kernel="wendland", tension=72.0, tension_model="layer", tension_conserve=2,
                      tension_surface=True, tension_sheet_faces=True, tension_smooth_normals=True,
                      rho_min=0.5, rho_max=1.5)
    lam = cv.lammps_state(p, opt, make_eos("paper"), tmp_path)
    ref = cv.reference_evaluation(p, opt, make_eos("paper"))
    assert np.abs(lam["f"] - ref["f"]).max() < 1e-12 * np.abs(ref["f"]).max()   # summation order only
    raw = cv.reference_evaluation(p, dataclasses.replace(opt, tension_smooth_normals=False), make_eos("paper"))
    assert np.abs(raw["f"] - ref["f"]).max() > 0.01 * np.abs(ref["f"]).max()


@pytest.mark.parametrize("name", ["cubic", "lucy", "wendland"])
def test_half_space_colour_table(name):
    """phi(0) = 1/2 at the surface (the kernel's normalisation), increasing; its slope at the surface is
    the kernel's planar mass w1(0) = 2 pi int_0^1 w(s) s ds; and phi(u) at interior nodes is the
    integral of the planar profile, int_-1^u w1(z) dz with w1(z) = 2 pi int_|z|^1 w(s) s ds (the
    other order of integration than the table's shells).  The references by trapezoidal rules of
    2e5 steps (measured 1e-11, bound 1e-8); the slope by a central difference over the table's
    1/1000 steps (O(1e-6), bound 1e-5)."""
    from scipy.integrate import cumulative_trapezoid

    from lammps_drops.reference.kernels import half_space_colour_table

    k = make_kernel(name)
    t = half_space_colour_table(k)
    n = (len(t) - 1) // 2
    assert t[n] == pytest.approx(0.5, abs=1e-14)
    assert np.all(np.diff(t) >= 0.0)
    s = np.linspace(0.0, 1.0, 200001)
    w1 = 2 * math.pi * np.trapezoid(k.w(s, 1.0) * s, s)
    assert (t[n + 1] - t[n - 1]) * n / 2 == pytest.approx(w1, rel=1e-5)
    shell = cumulative_trapezoid(k.w(s, 1.0) * s, s, initial=0.0)      # int_0^s w s' ds'
    z = np.linspace(-1.0, 1.0, 400001)
    planar = 2 * math.pi * (shell[-1] - np.interp(np.abs(z), s, shell))
    phi = cumulative_trapezoid(planar, z, initial=0.0)
    for u in (-0.6, -0.2, 0.3, 0.7):
        assert t[int(round((u + 1) * n))] == pytest.approx(np.interp(u, z, phi), abs=1e-8)


def test_depth_from_colour_finds_a_flat_surface_half_a_spacing_out():
    """A slab of simple cubic particles: the colour of its outer layer says it lies half a spacing
    inside the surface (the volume's edge), within 0.1 spacing (the continuum profile against a lattice)."""
    from lammps_drops.geometry.lattice import lattice_points
    from lammps_drops.reference.kernels import depth_from_colour, half_space_colour_table

    dx, H = 1.0, 3.5
    x = lattice_points("sc", dx, 12.0)
    x = x[(np.abs(x[:, 0]) < 8) & (np.abs(x[:, 1]) < 8) & (x[:, 2] <= 0.0)]   # top layer at z = 0
    k = make_kernel("wendland")
    pairs = PairList(H, 0.0)
    pairs.build(x)
    d = x[pairs.i] - x[pairs.j]
    W = k.w(np.sqrt(np.einsum("ij,ij->i", d, d)), H)
    colour = np.full(len(x), k.w(0.0, H))
    np.add.at(colour, pairs.i, W)
    np.add.at(colour, pairs.j, W)
    middle = (np.abs(x[:, 0]) < 3) & (np.abs(x[:, 1]) < 3)
    depth = depth_from_colour(half_space_colour_table(k), colour, H)
    top = middle & (x[:, 2] == 0.0)
    second = middle & (x[:, 2] == -1.0)
    assert np.all(np.abs(depth[top] - 0.5) < 0.1)
    assert np.all(np.abs(depth[second] - 1.5) < 0.1)


@pytest.mark.parametrize("shape", ["sphere", "cylinder"])
def test_surface_referred_curvature_of_parallel_surfaces(shape):
    """A level set of radius r inside a sphere (cylinder) of radius r + d: the exact curvature gradient
    J = grad nh (nh = -r_hat into the liquid) gives 2/(r + d) (1/(r + d)) for the surface."""
    rng = np.random.default_rng(5)
    r_hat = rng.normal(size=(20, 3))
    if shape == "cylinder":
        r_hat[:, 2] = 0.0
    r_hat /= np.linalg.norm(r_hat, axis=1)[:, None]
    r, d = rng.uniform(2.0, 5.0, 20), rng.uniform(-0.5, 1.0, 20)
    tangent = np.eye(3)[None] - r_hat[:, :, None] * r_hat[:, None, :]
    if shape == "cylinder":
        tangent = tangent - np.array([0.0, 0.0, 1.0])[None, :, None] * np.array([0.0, 0.0, 1.0])[None, None, :]
    J = -tangent / r[:, None, None]            # d_a nh_b of nh = -r_hat
    kappa = -np.einsum("kii->k", J)
    got = tension.surface_referred(kappa, J, -r_hat, d)
    assert got == pytest.approx((2.0 if shape == "sphere" else 1.0) / (r + d), rel=1e-12)


def test_surface_referred_curvature_in_both_engines_and_on_a_relaxed_drop(tmp_path):
    """LAMMPS and the reference agree to round-off with the curvature referred to the surface (a
    jittered ball, Wendland at 3.5 spacings), and on a freshly relaxed 10 um drop at 24 per diameter
    the V n.r-weighted curvature, which sets the interior pressure, comes nearer 2/R_V: measured 1.184
    (level) and 1.099 (surface) x 2/R_V (on the settled drops of the capillary study 1.119 and 1.043);
    the bound halfway between."""
    from lammps_drops.geometry.drops import carve_drop
    from lammps_drops.geometry.packing import relax_ball

    p = _at_rest(_jittered_ball())
    opt = PairOptions(support_um=3.5, kernel="wendland", tension=72.0, tension_model="layer", tension_conserve=2,
                      tension_surface=True, rho_min=0.5, rho_max=1.5)
    lam = cv.lammps_state(p, opt, make_eos("paper"), tmp_path)
    ref = cv.reference_evaluation(p, opt, make_eos("paper"))
    assert np.abs(lam["f"] - ref["f"]).max() < 1e-12 * np.abs(ref["f"]).max()   # summation order only
    plain = cv.reference_evaluation(p, dataclasses.replace(opt, tension_surface=False), make_eos("paper"))
    assert not np.allclose(plain["f"], ref["f"])

    dx, R = 10.0 / 24, 5.0
    y = relax_ball(carve_drop("sc", dx, (0.0, 0.0, 0.0), 2 * R), np.zeros(3), dx, seed=0)
    V = np.full(len(y), dx**3)
    pairs = PairList(3.5 * dx, 0.0)
    pairs.build(y)
    r_v = (3 * V.sum() / (4 * math.pi)) ** (1 / 3)
    out = {}
    for surface in (False, True):
        _, _, diag = tension.csf_at(y, np.ones(len(y)), V, pairs, make_kernel("wendland"), 3.5 * dx, 72.0,
                                    model="layer", conserve=2, surface_curvature=surface)
        w = V * np.einsum("ij,ij->i", diag["normal"], -y / np.linalg.norm(y, axis=1)[:, None])
        out[surface] = np.sum(w * diag["curvature"]) / np.sum(w) * r_v / 2
    assert out[False] > 1.14 > out[True]


def _sheet(layers: int, half_width: int = 12, seed: int = 1):
    """A flat sheet of ``layers`` simple cubic layers (spacing 1 um), (2 half_width + 1)^2 across,
    jittered by up to 0.1 spacing; the sheet's normal is z."""
    rng = np.random.default_rng(seed)
    g = np.arange(-half_width, half_width + 1, 1.0)
    X, Y, Z = np.meshgrid(g, g, np.arange(layers) - (layers - 1) / 2, indexing="ij")
    x = np.c_[X.ravel(), Y.ravel(), Z.ravel()]
    return x + rng.uniform(-0.1, 0.1, x.shape)


def test_own_side_curvature_flattens_a_thin_sheet_and_keeps_a_filament_and_a_drop():
    """Wendland at 3.5 spacings, the curvature referred to the surface.  A sheet 3 layers thick
    (thinner than the support): its faces are flat, but both faces' normals enter each divergence
    and it reads as a rounded edge, mean curvature 0.65/um in the middle (measured); with
    own_side 0.001 (measured; bound 0.05, the jitter's noise).  A filament of radius 1.6 spacings
    keeps its curvature (1.860 and 1.846 x 1/R_V, measured: its normals are never opposed within
    the support; bound 2 %), and a relaxed 10 um drop at 24 per diameter has no pair of opposed
    normals: its force is the same to the last bit."""
    from lammps_drops.geometry.drops import carve_drop
    from lammps_drops.geometry.lattice import lattice_points
    from lammps_drops.geometry.packing import relax_ball

    k, S = make_kernel("wendland"), 3.5

    def curvature(x, own, V=None, support=S):
        V = np.ones(len(x)) if V is None else V
        pairs = PairList(support, 0.0)
        pairs.build(x)
        return tension.csf_at(x, np.ones(len(x)), V, pairs, k, support, 72.0, model="layer", conserve=2,
                              surface_curvature=True, own_side=own)

    x = _sheet(3)
    mid = (np.abs(x[:, 0]) < 5) & (np.abs(x[:, 1]) < 5)
    assert curvature(x, False)[2]["curvature"][mid].mean() > 0.5
    assert np.abs(curvature(x, True)[2]["curvature"][mid]).max() < 0.05

    x = lattice_points("sc", 1.0, 12.0)
    x = x[(np.hypot(x[:, 0], x[:, 1]) <= 1.6) & (np.abs(x[:, 2]) <= 10)]
    mid = np.abs(x[:, 2]) < 3
    radial = np.c_[x[:, 0], x[:, 1], np.zeros(len(x))] / np.maximum(np.hypot(x[:, 0], x[:, 1]), 1e-9)[:, None]

    def mean_curvature(diag):
        w = -np.einsum("ij,ij->i", diag["normal"], radial) * mid
        return np.sum(w * diag["curvature"]) / np.sum(w)

    both, own = mean_curvature(curvature(x, False)[2]), mean_curvature(curvature(x, True)[2])
    assert own == pytest.approx(both, rel=0.02) and own > 0

    dx = 10.0 / 24
    y = relax_ball(carve_drop("sc", dx, (0.0, 0.0, 0.0), 10.0), np.zeros(3), dx, seed=0)
    V = np.full(len(y), dx**3)
    f_both, e_both, _ = curvature(y, False, V, S * dx)
    f_own, e_own, _ = curvature(y, True, V, S * dx)
    assert np.array_equal(f_both, f_own) and e_both == e_own


def test_sheet_faces_leave_out_a_sheets_faces_but_not_a_gap():
    """numerics.tension_sheet_faces leaves out only the opposed pairs with liquid between them: on
    a 3-layer sheet (every opposed pair faces across it) the force is that of own_side to the last
    bit; on two relaxed 10 um drops at 24 per diameter one spacing apart (every opposed pair faces
    across the gap) that of the scheme without either, where own_side changes it by 65 % of its
    largest value (measured; bound 30 %)."""
    from lammps_drops.geometry.drops import carve_drop
    from lammps_drops.geometry.packing import relax_ball

    k = make_kernel("wendland")

    def force(x, V, support, **kw):
        pairs = PairList(support, 0.0)
        pairs.build(x)
        return tension.csf_at(x, np.ones(len(x)), V, pairs, k, support, 72.0, model="layer", conserve=2,
                              surface_curvature=True, **kw)[0]

    x = _sheet(3)
    V = np.ones(len(x))
    assert np.array_equal(force(x, V, 3.5, sheet_faces=True), force(x, V, 3.5, own_side=True))

    dx = 10.0 / 24
    y = relax_ball(carve_drop("sc", dx, (0.0, 0.0, 0.0), 10.0), np.zeros(3), dx, seed=0)
    two = np.r_[y - [5.0 + dx / 2, 0.0, 0.0], y + [5.0 + dx / 2, 0.0, 0.0]]
    V = np.full(len(two), dx**3)
    shared = force(two, V, 3.5 * dx)
    assert np.array_equal(force(two, V, 3.5 * dx, sheet_faces=True), shared)
    assert np.abs(force(two, V, 3.5 * dx, own_side=True) - shared).max() > 0.3 * np.abs(shared).max()


def _two_sheets():
    """Two 3-layer sheets (15 x 15 spacings of 1 um) with a gap of 2 um between their facing
    layers: opposed normals across each sheet and across the gap, all within a support of 3.5."""
    return np.r_[_sheet(3, half_width=7) - [0.0, 0.0, 2.0], _sheet(3, half_width=7, seed=2) + [0.0, 0.0, 2.0]]


@pytest.mark.parametrize("keyword", ["ownside", "sheetfaces"])
def test_own_side_curvature_in_both_engines(tmp_path, keyword):
    """LAMMPS (keyword ownside or sheetfaces) and the reference agree to round-off on two 3-layer
    sheets a gap apart, where leaving out the opposed pairs (ownside) or those across each sheet
    only (sheetfaces) changes the force by 72 % or 115 % of its largest value, and the two rules'
    forces differ by 124 % (measured; bound 50 %): the plugin's side test has the reference's sign."""
    p = _at_rest(_two_sheets())
    opt = PairOptions(support_um=3.5, kernel="wendland", tension=72.0, tension_model="layer", tension_conserve=2,
                      tension_surface=True, tension_own_side=keyword == "ownside",
                      tension_sheet_faces=keyword == "sheetfaces", rho_min=0.5, rho_max=1.5)
    lam = cv.lammps_state(p, opt, make_eos("paper"), tmp_path)
    ref = cv.reference_evaluation(p, opt, make_eos("paper"))
    assert np.abs(lam["f"] - ref["f"]).max() < 1e-12 * np.abs(ref["f"]).max()   # summation order only
    for other in ({"tension_own_side": False, "tension_sheet_faces": False},
                  {"tension_own_side": not opt.tension_own_side, "tension_sheet_faces": not opt.tension_sheet_faces}):
        f = cv.reference_evaluation(p, dataclasses.replace(opt, **other), make_eos("paper"))["f"]
        assert np.abs(f - ref["f"]).max() > 0.5 * np.abs(ref["f"]).max()


def test_a_collision_of_relaxed_drops_keeps_its_momentum_only_with_the_net_force_removed(tmp_path):
    """Two relaxed 4 um drops head on with the water numerics (1030 particles), 0.3 us through
    contact: with the net force removed the total momentum stays at round-off of sum m|v|
    (measured 7e-16; bound 1e-10, far above the round-off of 17-digit dumps summed over 1030
    particles); left in ('keep'), it drifts (measured 1.4e-2)."""
    from lammps_drops.analysis import frames
    from lammps_drops.engine.runner import run_folder
    from lammps_drops.presets import WATER_NUMERICS
    from lammps_drops.rundir import generate

    drops = (Drop(centre_um=(-2.3, 0.0, 0.0), diameter_um=4.0, velocity_mps=(5.0, 0.0, 0.0)),
             Drop(centre_um=(2.3, 0.0, 0.0), diameter_um=4.0, velocity_mps=(-5.0, 0.0, 0.0)))
    drift = {}
    for net in ("remove", "keep"):
        sc = Scenario(name=f"p-{net}", drops=drops,
                      material=Material(eos="tait", viscosity_mpas=1.0, surface_tension_npm=0.072, sound_speed_mps=100.0),
                      numerics=Numerics(spacing_um=0.4, alpha=0.02, tension_net_force=net, **WATER_NUMERICS),
                      run=RunControl(end_time_us=0.3, dump_digits=17))
        folder = generate(sc, tmp_path / net)
        run_folder(folder, ranks=1, progress=False)
        fr = list(frames(folder))
        scale = np.abs(fr[0].v).sum()
        drift[net] = max(np.linalg.norm(f.v.sum(axis=0)) for f in fr) / scale  # equal masses
    assert drift["remove"] < 1e-10
    assert drift["keep"] > 1e-3  # the drift the removal prevents (measured 1.4e-2)


@pytest.mark.mpi
@pytest.mark.parametrize("curvature,sides", [("level", None), ("surface", None), ("surface", "tension_own_side"),
                                             ("surface", "tension_sheet_faces"), ("surface", "tension_smooth_normals")])
def test_one_and_two_ranks_agree_with_surface_tension(tmp_path, curvature, sides):
    """The colour gradients and curvature matrices (and with 'surface' the colours) cross rank
    boundaries (reverse comm) and the unit normals go to the ghosts (forward comm; own_side and
    sheet_faces compare them with the owners' across the gap between the drops; smooth_normals sends
    the colour gradients forward and sums their Shepard average back): 1 and 2 ranks differ by
    summation order only."""
    from lammps_drops.analysis import frames
    from lammps_drops.engine.runner import run_folder
    from lammps_drops.rundir import generate

    drops = (Drop(centre_um=(-3.6, 0.0, 0.0), diameter_um=6.0, velocity_mps=(3.0, 0.0, 0.0)),
             Drop(centre_um=(3.6, 0.0, 0.0), diameter_um=6.0, velocity_mps=(-3.0, 0.0, 0.0)))
    sc = Scenario(name="csf-mpi", drops=drops,
                  material=Material(eos="tait", viscosity_mpas=1.0, surface_tension_npm=0.072, sound_speed_mps=80.0),
                  numerics=Numerics(spacing_um=0.5, alpha=0.05, tension_curvature=curvature, **({sides: True} if sides else {})),
                  run=RunControl(end_time_us=0.2, dump_digits=17))
    a, b = generate(sc, tmp_path / "np1"), generate(sc, tmp_path / "np2")
    run_folder(a, ranks=1, progress=False)
    run_folder(b, ranks=2, progress=False)
    fa, fb = list(frames(a))[-1], list(frames(b))[-1]  # the last dumps, 17 digits, sorted by id
    assert fa.step == fb.step > 0
    assert np.max(np.abs(fa.x - fb.x)) / sc.numerics.spacing_um < 1e-10
    assert np.max(np.abs(fa.rho / fb.rho - 1.0)) < 1e-10
    # the surface energy sigma A, the same on both; against 2 x 4 pi (3 um)^2 x 72 pg/us^2 it is
    # 0.91 at t = 0 (the area estimate at 12 particles per diameter converges from below, as the
    # lattice-sphere test shows) and 0.88 at the end, the drops having touched: between 0.8 and 0.95
    ta, tb = read_thermo_csv(a / "thermo.csv"), read_thermo_csv(b / "thermo.csv")
    assert tb[-1]["PotEng"] == pytest.approx(ta[-1]["PotEng"], rel=1e-9)
    assert 0.8 < ta[-1]["PotEng"] / (2 * 4 * math.pi * 9.0 * 72.0) < 0.95


# ----------------------------------------------------------------------------- scenario fields

def _one_drop(**material):
    return Scenario(name="t", drops=(Drop(centre_um=(0.0, 0.0, 0.0), diameter_um=10.0),),
                    material=Material(**material), numerics=Numerics(spacing_um=1.0), run=RunControl(end_time_us=0.1))


def test_reduced_sound_speed_is_checked_against_the_largest_speed():
    sc = _one_drop(eos="tait", surface_tension_npm=0.072, viscosity_mpas=1.0, sound_speed_mps=60.0)
    assert sc.eos().c0 == pytest.approx(60.0)
    with pytest.raises(ScenarioError, match="sound_speed_mps.*capillary speed"):
        _one_drop(eos="tait", surface_tension_npm=0.072, sound_speed_mps=40.0)  # 10 x 5.4 m/s needed
    with pytest.raises(ScenarioError, match="sound_speed_mps.*'tait' only"):
        _one_drop(eos="paper", sound_speed_mps=100.0)
    with pytest.raises(ScenarioError, match="c0_ref"):
        _one_drop(eos="tait", eos_params={"c0_ref": 100.0}, sound_speed_mps=100.0)
    with pytest.raises(ScenarioError, match="surface_tension_npm"):
        _one_drop(surface_tension_npm=-0.1)


def test_surface_referred_curvature_needs_the_layer_model():
    def make(**num):
        return Scenario(name="t", drops=(Drop(centre_um=(0.0, 0.0, 0.0), diameter_um=10.0),),
                        material=Material(eos="tait", surface_tension_npm=0.072, sound_speed_mps=100.0),
                        numerics=Numerics(spacing_um=1.0, **num), run=RunControl(end_time_us=0.1))

    with pytest.raises(ScenarioError, match="tension_curvature.*layer"):
        make(tension_model="reliable", tension_curvature="surface")
    with pytest.raises(ScenarioError, match="tension_curvature"):
        make(tension_curvature="exact")
    assert "surface" in make(tension_curvature="surface").to_dict_for_hash()["numerics"]["tension_curvature"]
    sc = make()
    assert "tension_curvature" not in sc.to_dict_for_hash()["numerics"]   # 'level', absent before it existed


def test_surface_tension_sets_a_capillary_time_step_limit():
    sc = _one_drop(eos="tait", surface_tension_npm=0.072, sound_speed_mps=100.0)
    ts = sc.timestep()
    # 0.25 sqrt(rho0 dx^3 / (2 pi sigma)), sigma = 72 pg/us^2
    assert ts.capillary_us == pytest.approx(0.25 * math.sqrt(1.0 / (2 * math.pi * 72.0)))
    assert ts.dt_us <= ts.capillary_us
    assert _one_drop().timestep().capillary_us == math.inf


def test_builtin_styles_refuse_surface_tension():
    with pytest.raises(ScenarioError, match="surface_tension_npm.*only tabeos"):
        Scenario(name="t", drops=(Drop(centre_um=(0.0, 0.0, 0.0), diameter_um=10.0),),
                 material=Material(eos="tait", surface_tension_npm=0.072),
                 numerics=Numerics(spacing_um=1.0, pair_style="sph/taitwater", kernel="lucy"))


def test_paper_model_hash_is_unchanged_by_the_new_field():
    """surface_tension_npm = 0 is left out of the hash, so runs made before it existed are reused."""
    sc = preset("coalescence")
    assert "surface_tension_npm" not in sc.to_dict_for_hash()["material"]
    assert sc.content_hash() != _one_drop(surface_tension_npm=0.01).content_hash()


@pytest.mark.parametrize("field", ["tension_own_side", "tension_sheet_faces", "tension_smooth_normals"])
def test_own_side_is_hashed_only_when_on_and_must_be_a_bool(field):
    # both off (the water presets have the sheet rule on): the runs made before the fields are reused
    sc = preset("water-coalescence").with_overrides({"numerics.tension_sheet_faces": False})
    assert field not in sc.to_dict_for_hash()["numerics"]
    assert sc.with_overrides({f"numerics.{field}": True}).content_hash() != sc.content_hash()
    with pytest.raises(ScenarioError, match=f"numerics.{field}"):
        sc.with_overrides({f"numerics.{field}": 1})


def test_smooth_normals_need_the_layer_model():
    sc = _one_drop(eos="tait", surface_tension_npm=0.072, sound_speed_mps=100.0)
    with pytest.raises(ScenarioError, match="numerics.tension_smooth_normals.*layer"):
        sc.with_overrides({"numerics.tension_model": "reliable", "numerics.tension_smooth_normals": True})
    line = sc.with_overrides({"numerics.tension_smooth_normals": True}).to_dict_for_hash()["numerics"]
    assert line["tension_smooth_normals"] is True


def test_own_side_and_sheet_faces_are_not_both_on():
    sc = preset("water-coalescence")
    with pytest.raises(ScenarioError, match="numerics.tension_sheet_faces.*tension_own_side"):
        sc.with_overrides({"numerics.tension_own_side": True, "numerics.tension_sheet_faces": True})


# ----------------------------------------------------------------------------- a tiny Laplace case

def _resting_drop_pressure(tmp_path, sigma_npm: float) -> tuple[float, float]:
    """(mean pressure within R/2 over the second half of 2 us, 2 sigma/R) of a 10 um drop at 12
    particles per diameter; the capillary study's Laplace case at its coarsest."""
    from lammps_drops.analysis import frames
    from lammps_drops.engine.runner import run_folder
    from lammps_drops.rundir import generate

    sc = Scenario(name="laplace", drops=(Drop(centre_um=(0.0, 0.0, 0.0), diameter_um=10.0),),
                  material=Material(eos="tait", viscosity_mpas=10.0, surface_tension_npm=sigma_npm, sound_speed_mps=60.0),
                  numerics=Numerics(spacing_um=10.0 / 12, support_spacings=3.0, alpha=0.1),
                  run=RunControl(end_time_us=2.0, dump_interval_us=0.1))
    folder = generate(sc, tmp_path / f"sigma{sigma_npm}")
    run_folder(folder, progress=False)
    fr = list(frames(folder))
    p = [f.p[np.linalg.norm(f.x - f.x.mean(axis=0), axis=1) < 2.5].mean() for f in fr[len(fr) // 2:]]
    return float(np.mean(p)), 2 * sigma_npm * 1e3 / 5.0


def test_tiny_laplace_drop(tmp_path):
    """The pressure inside a resting water drop is 2 sigma/R.  At 12 particles per diameter the
    curvature of the one-sided surface band is biased high by about 16 % (first order in H/R; the
    capillary study's table shows it falling to 5 % at 32); the bounds catch a sign error, a
    missing free-surface factor (0.5x) or a curvature off by 2."""
    dp, laplace = _resting_drop_pressure(tmp_path, 0.072)
    assert 1.0 < dp / laplace < 1.3, (dp, laplace)
    # without surface tension nothing pushes: the drop stays at P = 0 to round-off
    dp0, _ = _resting_drop_pressure(tmp_path, 0.0)
    assert abs(dp0) < 1e-6 * laplace


def test_a_run_past_the_mach_limit_stops_naming_the_atom(tmp_path):
    """numerics.mach_limit: |v| / c_ref above it stops the run (atom, step, Mach), as the Courant check."""
    from lammps_drops.engine.runner import run_folder
    from lammps_drops.errors import LammpsRunError
    from lammps_drops.rundir import generate

    sc = _one_drop(eos="tait", surface_tension_npm=0.072, viscosity_mpas=1.0, sound_speed_mps=60.0)
    sc = sc.with_overrides({"drops[0].velocity_mps": [6.0, 0.0, 0.0], "numerics.mach_limit": 0.05,
                            "run.end_time_us": 0.01})  # Mach 0.1 from the start
    out = generate(sc, tmp_path / "m")
    with pytest.raises(LammpsRunError, match=r"Mach number 0\.1 > 0\.05 at atom \d+ .* at step 0"):
        run_folder(out, progress=False)


def test_effective_viscosity_and_ohnesorge_count_the_artificial_viscosity():
    """mu_art = rho0 alpha h c0 / 10 (Monaghan's term in 3-D), h = H/2 for the cubic kernel; Oh of the
    smallest drop with sigma in pg/us^2: here by hand, 10 um drop, c0 60 m/s, H = 3 x 0.5 um."""
    sc = Scenario(name="t", drops=(Drop(centre_um=(0.0, 0.0, 0.0), diameter_um=10.0),),
                  material=Material(eos="tait", viscosity_mpas=1.0, surface_tension_npm=0.072, sound_speed_mps=60.0),
                  numerics=Numerics(spacing_um=0.5, support_spacings=3.0, alpha=0.1), run=RunControl(end_time_us=0.1))
    mu = sc.viscosities_mpas()
    assert mu["artificial"] == pytest.approx(0.1 * 0.75 * 60.0 / 10.0, rel=1e-12)  # 0.45 mPa s
    assert mu["effective"] == pytest.approx(1.45, rel=1e-12)
    oh = sc.ohnesorge()
    assert oh["physical"] == pytest.approx(1.0 / (1.0 * 72.0 * 10.0) ** 0.5, rel=1e-12)  # 0.0373
    assert oh["effective"] == pytest.approx(1.45 / (720.0) ** 0.5, rel=1e-12)
    assert Scenario(name="p", drops=sc.drops, numerics=sc.numerics, run=sc.run).ohnesorge() is None  # no sigma


@pytest.mark.parametrize("kernel,support", [("wendland", 3.5), ("cubic", 3.0)])
def test_layer_model_takes_curvature_from_the_free_surface_only(kernel, support):
    """A lattice ball of radius 7 spacings jittered by up to 0.3 spacing: the disorder gives deep
    particles colour gradients above the threshold (the reliable model marks 174-217 particles more
    than 2.5 spacings deep, measured), but the layer model's free-surface weight is 0 deeper than 2
    spacings and 1 on the outer shell."""
    from lammps_drops.geometry.lattice import lattice_points

    rng = np.random.default_rng(4)
    R = 7.0
    x = lattice_points("sc", 1.0, R + 1.0)
    x = x[np.linalg.norm(x, axis=1) <= R]
    x = x + rng.uniform(-0.3, 0.3, x.shape)
    r = np.linalg.norm(x, axis=1)
    pairs = PairList(support, 0.0)
    pairs.build(x)
    diag = tension.csf_at(x, np.ones(len(x)), np.ones(len(x)), pairs, make_kernel(kernel), support, 1.0, model="layer")[2]
    assert np.count_nonzero(diag["reliable"] & (r < R - 2.5)) > 100
    assert np.all(diag["source"][r < R - 2.0] == 0.0)
    assert np.all(diag["source"][r > R - 0.8] == 1.0) and np.all(diag["reliable"][r > R - 0.8])
