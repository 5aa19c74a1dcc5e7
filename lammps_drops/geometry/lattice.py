"""Simple cubic, fcc and hcp lattices parameterised by the particle spacing.

``spacing_um`` is the cube root of the volume per particle, so a particle of any
lattice carries mass rho0 * spacing^3.  For sc it is the cell edge; for fcc the
cubic cell edge is 4^(1/3) spacing; for hcp the nearest-neighbour distance is
2^(1/6) spacing.
"""
from __future__ import annotations

import numpy as np

LATTICES = ("sc", "fcc", "hcp")


def _basis(kind: str, s: float):
    """(cell vectors as rows, basis points) for particle spacing s (um)."""
    if kind == "sc":
        return np.eye(3) * s, np.zeros((1, 3))
    if kind == "fcc":
        a = 4.0 ** (1.0 / 3.0) * s
        basis = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]]) * a
        return np.eye(3) * a, basis
    if kind == "hcp":
        d = 2.0 ** (1.0 / 6.0) * s  # nearest-neighbour distance
        c = d * np.sqrt(8.0 / 3.0)
        # orthorhombic cell with 4 atoms: a = d, b = sqrt(3) d, c
        cell = np.diag([d, np.sqrt(3.0) * d, c])
        basis = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 5 / 6, 0.5], [0, 1 / 3, 0.5]]) * np.array(
            [d, np.sqrt(3.0) * d, c])
        return cell, basis
    raise ValueError(f"unknown lattice {kind!r}; allowed: {', '.join(LATTICES)}")


def lattice_points(kind: str, spacing_um: float, half_extent_um: float) -> np.ndarray:
    """Lattice points within the cube [-L, L]^3 (L = half_extent_um), one site at the origin."""
    cell, basis = _basis(kind, spacing_um)
    edges = np.diag(cell)
    n = np.ceil(half_extent_um / edges).astype(int) + 1
    ii, jj, kk = np.meshgrid(*(np.arange(-m, m + 1) for m in n), indexing="ij")
    origins = np.stack([ii.ravel(), jj.ravel(), kk.ravel()], axis=1) * edges
    pts = (origins[:, None, :] + basis[None, :, :]).reshape(-1, 3)
    # centre the lattice so that the site nearest the mean sits at the origin
    inside = np.all(np.abs(pts) <= half_extent_um + 1e-12, axis=1)
    return pts[inside]
