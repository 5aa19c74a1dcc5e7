"""A relaxed packing of a drop: its lattice particles, jittered and relaxed as soft spheres in the ball.

A drop carved from a lattice keeps the lattice's planes and symmetries: two simple cubic drops
meeting head on put rows of particles nose to nose on the axis, and a lattice tears along its
planes.  :func:`relax_ball` moves the N particles of a carved drop (mass and count unchanged, so
the drop's mass and volume N m / rho0 are kept exactly) to a disordered packing of nearly uniform
density in the ball of the drop's volume:

1. a uniform random jitter of +-``JITTER`` spacings (seeded: the same drop gives the same packing);
2. ``iterations`` steps of gradient descent on the soft-sphere energy sum (1 - r/d)^2 over pairs
   closer than d = ``DIAMETER`` spacings, each particle moving at most ``MAX_STEP`` spacings a step;
3. after each step, a particle outside the ball of radius R_c = R_V - s/2 (R_V the radius of the
   drop's volume N s^3, s the spacing: a particle's centre lies half a spacing inside the surface)
   is put back on its surface.

Lengths in um.  Pure NumPy and SciPy's k-d tree; no SPH.
"""
from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

#: soft-sphere diameter in spacings: above random close packing's 1.07 (volume fraction 0.64 at
#: one particle per s^3), so that every particle is held by its neighbours
DIAMETER = 1.1
#: the initial jitter, +- spacings (0.25 left a trace of the lattice: bonds 2 % more aligned with
#: its axes than isotropic ones, measured at 16 per diameter; 0.5 none)
JITTER = 0.5
#: the largest move of one descent step, spacings
MAX_STEP = 0.05
#: descent steps (measured at 16 per diameter: the nearest-neighbour distance's spread falls from
#: 0.035 spacings after 25 steps to 0.029 after 100 and 0.027 after 150 and 300)
ITERATIONS = 150


def contained_radius_um(n: int, spacing_um: float) -> float:
    """The radius (um) that holds the centres of ``n`` particles of volume spacing^3 in a ball."""
    return (3.0 * n / (4.0 * np.pi)) ** (1.0 / 3.0) * spacing_um - 0.5 * spacing_um


def relax_ball(x_um: np.ndarray, centre_um, spacing_um: float, seed: int, iterations: int = ITERATIONS) -> np.ndarray:
    """The particles ``x_um`` (n,3) of one drop centred at ``centre_um``, relaxed (module docstring)."""
    c = np.asarray(centre_um, dtype=float)
    y = np.asarray(x_um, dtype=float) - c
    n = len(y)
    if n < 2:
        return y + c
    rng = np.random.default_rng(seed)
    y = y + rng.uniform(-JITTER, JITTER, y.shape) * spacing_um
    rc = contained_radius_um(n, spacing_um)
    d0 = DIAMETER * spacing_um
    smax = MAX_STEP * spacing_um
    for _ in range(iterations):
        _confine(y, rc)
        pairs = cKDTree(y).query_pairs(d0, output_type="ndarray")
        if len(pairs) == 0:
            break
        i, j = pairs[:, 0], pairs[:, 1]
        dv = y[i] - y[j]
        r = np.sqrt(np.einsum("ij,ij->i", dv, dv))
        r = np.maximum(r, 1e-9 * spacing_um)
        # -dE/dx_i for E = sum (1 - r/d)^2: 2 (1 - r/d) / d along r_ij; the factor is taken into the step
        push = ((1.0 - r / d0) / r)[:, None] * dv
        f = np.zeros_like(y)
        np.add.at(f, i, push)
        np.add.at(f, j, -push)
        mag = np.sqrt(np.einsum("ij,ij->i", f, f))
        scale = np.where(mag > 0, np.minimum(1.0, smax / np.maximum(mag * spacing_um, 1e-300)), 0.0)
        y += f * (scale * spacing_um)[:, None]
    _confine(y, rc)
    return y + c


def _confine(y: np.ndarray, radius: float) -> None:
    r = np.sqrt(np.einsum("ij,ij->i", y, y))
    out = r > radius
    y[out] *= (radius / r[out])[:, None]
