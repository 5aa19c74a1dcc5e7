"""Drops carved from lattices, and the paper's three-drop layout.

A drop of diameter D centred at c holds the lattice sites (lattice anchored at
c) with |x - c| <= D/2; every particle has mass rho0 * spacing^3 (pg) and
density rho0, so the drop's mass is within the lattice's surface roughness of
rho0 pi D^3 / 6.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from .lattice import lattice_points
from .packing import relax_ball

#: how a drop's particles are placed: on its lattice, or relaxed from it (packing.relax_ball)
PACKINGS = ("lattice", "relaxed")


@dataclass(frozen=True)
class ParticleSet:
    """Particles of a scenario (micro units).

    x_um (n,3), v_mps (n,3), drop (n,) drop index from 0, mass_pg per particle,
    rho (n,) in pg/um^3, e (n,) specific internal energy in um^2/us^2.
    """

    x_um: np.ndarray
    v_mps: np.ndarray
    drop: np.ndarray
    mass_pg: float
    rho: np.ndarray
    e: np.ndarray
    spacing_um: float

    def __len__(self) -> int:
        return len(self.x_um)

    def counts(self) -> np.ndarray:
        return np.bincount(self.drop)


def box_bounds(x_um: np.ndarray, margin_um: float) -> np.ndarray:
    """(3, 2) box enclosing the particles with a margin (um); boundary m m m grows it if needed."""
    lo = x_um.min(axis=0) - margin_um
    hi = x_um.max(axis=0) + margin_um
    return np.column_stack([lo, hi])


def carve_drop(lattice: str, spacing_um: float, centre_um, diameter_um: float) -> np.ndarray:
    r = 0.5 * diameter_um
    pts = lattice_points(lattice, spacing_um, r + spacing_um)
    keep = np.einsum("ij,ij->i", pts, pts) <= r * r * (1 + 1e-12)
    return pts[keep] + np.asarray(centre_um, dtype=float)


def count_for_spacing(lattice: str, spacing_um: float, diameters_um) -> int:
    return sum(len(carve_drop(lattice, spacing_um, (0, 0, 0), d)) for d in diameters_um)


@functools.lru_cache(maxsize=64)
def _spacing_for_count(lattice: str, diameters_um: tuple, target: int, tol: float) -> float:
    """Spacing (um) whose carved drops hold ``target`` particles in all, within ``tol``.

    Scans spacings around the volume estimate (the count is a step function of the
    spacing, not invertible by bisection) and returns the one with the closest count.
    """
    vol = sum(np.pi / 6 * d**3 for d in diameters_um)
    s0 = (vol / target) ** (1 / 3)
    best = (np.inf, s0)
    # the count is a step function of the spacing with jumps of a lattice shell:
    # scan around the volume estimate, then refine around the best point
    for width, steps in ((0.03, 61), (0.001, 41)):
        centre = best[1]
        for s in np.linspace(centre * (1 - width), centre * (1 + width), steps):
            err = abs(count_for_spacing(lattice, s, diameters_um) - target) / target
            if err < best[0]:
                best = (err, float(s))
        if best[0] <= tol / 4:
            break
    return best[1]


def spacing_for_count(lattice: str, diameters_um, target: int, tol: float = 0.005) -> float:
    return _spacing_for_count(lattice, tuple(float(d) for d in diameters_um), int(target), float(tol))


def three_drop_layout(diameters_um, gap_um: float):
    """Centres (um) of drops that all touch at one instant when they move to the origin at one speed.

    The centres lie in the plane z = 0 at the corners of the triangle with sides
    R_i + R_j (the drops mutually touching); the origin is the triangle's incentre,
    which is equidistant from the three contact points.  Each drop is then moved
    outward along the line from the origin through its centre by the same distance,
    chosen so that the closest pair of surfaces is ``gap_um`` apart.  Drops moving
    to the origin at one speed then touch pairwise at the same instant.
    """
    R = 0.5 * np.asarray(diameters_um, dtype=float)
    if len(R) != 3:
        raise ValueError("three_drop_layout needs three diameters")
    a, b, c = R[1] + R[2], R[0] + R[2], R[0] + R[1]  # side opposite each corner
    p0 = np.array([0.0, 0.0])
    p1 = np.array([c, 0.0])
    # corner 2 at distance b from p0 and a from p1
    x2 = (b * b - a * a + c * c) / (2 * c)
    p2 = np.array([x2, np.sqrt(max(b * b - x2 * x2, 0.0))])
    corners = np.array([p0, p1, p2])
    incentre = (a * p0 + b * p1 + c * p2) / (a + b + c)
    corners -= incentre
    unit = corners / np.linalg.norm(corners, axis=1)[:, None]

    def min_gap(delta):
        cc = corners + delta * unit
        gaps = [np.linalg.norm(cc[i] - cc[j]) - R[i] - R[j] for i, j in ((0, 1), (0, 2), (1, 2))]
        return min(gaps)

    lo, hi = 0.0, 1.0
    while min_gap(hi) < gap_um:
        hi *= 2
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if min_gap(mid) < gap_um:
            lo = mid
        else:
            hi = mid
    cc = corners + hi * unit
    return np.column_stack([cc, np.zeros(3)])


def build_particles(drops, lattice: str, spacing_um: float, rho0: float, velocities,
                    packing: str = "lattice") -> ParticleSet:
    """Particles of all drops; ``drops`` yields (centre_um, diameter_um), ``velocities`` is a
    list with one callable per drop mapping positions (n,3) to velocities (n,3) in m/s.
    ``packing`` "relaxed": each drop's lattice particles relaxed in its ball (packing.relax_ball,
    seeded by the drop's index, so that two equal drops are not mirror images of each other)."""
    if packing not in PACKINGS:
        raise ValueError(f"packing = {packing!r}; allowed: {', '.join(PACKINGS)}")
    xs, vs, ids = [], [], []
    for k, ((centre, diameter), vel) in enumerate(zip(drops, velocities)):
        x = carve_drop(lattice, spacing_um, centre, diameter)
        if packing == "relaxed":
            x = relax_ball(x, centre, spacing_um, seed=k)
        xs.append(x)
        vs.append(np.asarray(vel(x), dtype=float).reshape(len(x), 3))
        ids.append(np.full(len(x), k, dtype=np.int64))
    x = np.concatenate(xs)
    n = len(x)
    return ParticleSet(x_um=x, v_mps=np.concatenate(vs), drop=np.concatenate(ids),
                       mass_pg=rho0 * spacing_um**3, rho=np.full(n, float(rho0)),
                       e=np.zeros(n), spacing_um=spacing_um)
