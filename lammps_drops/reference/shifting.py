"""Particle shifting with free-surface detection, as ``shift A U THRESHOLD DP`` of sph/tabeos
(docs/equations.md, "Particle shifting"), vectorised over the pair list.

    g_i = sum_j V_j (1 + R (W_ij / W(dp))^4) r_ij F_ij      shifting gradient (R = 0.2)
    c_i = sum_j V_j r_ij F_ij                               colour gradient (into the liquid)
    B_i = -sum_j V_j F_ij r_ij r_ij^T                       (the identity inside the liquid)
    candidate: lambda_min(B_i) < THRESHOLD; outward normal n_i = -c_i / |c_i|
    free surface: a candidate with no neighbour within 50 degrees of n_i (not 45: on a lattice,
    neighbours lie exactly 45 degrees from an axis-aligned normal, and round-off would decide)
    dr_i = -A h U dt g_i less w(lambda_i) times its part along n_i, w = smoothstep from 0 at THRESHOLD
    to 1 at THRESHOLD - RAMP (continuous in lambda: no round-off decides a shift); |dr_i| <= 0.1 dp
    ``sheet``: then, of what is left, dr'_i, also w(lambda_i) f(M_i) dr'_i, M_i = Q_i S(B_i) Q_i, Q_i = 1 -
    n_i n_i^T, S(B_i) = sum_k s(lambda_k) e_k e_k^T over B_i's eigenpairs, s = smoothstep from 0 at
    SHEET_LAMBDA_HI to 1 at SHEET_LAMBDA_LO, f(mu) = min(1, mu / SHEET_MU_FULL) on M's eigenvalues: where the
    liquid is thinner than the kernel in one direction (or two) B's deficient directions are across the
    surface whatever the colour gradient says (across a one-layer film it has no part across it), and
    they are removed beyond the normal, in full where they stand 18 degrees or more from it.  M lies
    in the plane normal to n_i, so the part along n_i stays the plain projection's (at a thin rim n_i
    points out of it, B's deficient direction across the disc: the shift keeps to the rim's length).
    Both are matrix functions (continuous where eigenvalues meet) with eigenvalues in [0, 1]
"""
from __future__ import annotations

import numpy as np

from .neighbours import PairList

TENSILE_R = 0.2
MAX_FRACTION = 0.1
RAMP = 0.1
SCAN_COS = float(np.cos(np.radians(50.0)))
#: ``sheet``: B's eigenvalues below LO count as directions across the liquid in full, above HI not at
#: all (a thick body's surface: about 0.5; a flat film: 0.27 two particles thick, 0 one thick)
SHEET_LAMBDA_LO = 0.15
SHEET_LAMBDA_HI = 0.35
#: ``sheet``: an eigenvalue of Q S(B) Q at or above this removes its direction in full, below it in proportion
#: (0.1: a deficient direction more than 18 degrees from the normal already removed counts in full)
SHEET_MU_FULL = 0.1


def _smoothstep(t):
    t = np.clip(t, 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def sheet_projector(B):
    """S(B) = sum_k s(lambda_k) e_k e_k^T for each of a stack of symmetric 3x3 matrices ``B``, s the
    sheet weight (1 below SHEET_LAMBDA_LO, 0 above SHEET_LAMBDA_HI, a smoothstep between)."""
    lam, vec = np.linalg.eigh(B)
    s = _smoothstep((SHEET_LAMBDA_HI - lam) / (SHEET_LAMBDA_HI - SHEET_LAMBDA_LO))
    return np.einsum("nak,nk,nbk->nab", vec, s, vec)


def free_surface(x, vol, pairs: PairList, kernel, H: float, threshold: float, dp: float, geom=None):
    """(g, n, flags, lam, B): the shifting gradient, outward normals (0 off the candidates), flags
    (0 inside, 1 near the surface, 2 at it), the smallest eigenvalue of B and B, per atom."""
    from .rates import pair_geometry

    i, j = pairs.i, pairs.j
    d, _, r = pair_geometry(x, pairs) if geom is None else geom  # geom: the state's, if computed
    F, W = kernel.f(r, H), kernel.w(r, H)
    fw = W / float(kernel.w(dp, H))
    corr = 1.0 + TENSILE_R * (fw * fw) ** 2
    buf, on_i, on_j = pairs.buffer(12)
    upper = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)]
    for half, other, sign in ((on_i, j, 1.0), (on_j, i, -1.0)):
        v = vol[other]
        half[:, 0:3] = sign * (v * corr * F)[:, None] * d
        half[:, 3:6] = sign * (v * F)[:, None] * d
        for k, (a, b) in enumerate(upper):
            half[:, 6 + k] = -v * F * d[:, a] * d[:, b]
    sums = pairs.scatter(buf)
    g, c = sums[:, 0:3], sums[:, 3:6]
    B = np.empty((len(x), 3, 3))
    for k, (a, b) in enumerate(upper):
        B[:, a, b] = B[:, b, a] = sums[:, 6 + k]
    lam = np.linalg.eigvalsh(B)[:, 0]
    cand = lam < threshold
    mag = np.linalg.norm(c, axis=1)
    n = np.where((cand & (mag > 0))[:, None], -c / np.where(mag > 0, mag, 1.0)[:, None], 0.0)
    # the scan: x_j - x_i within 50 degrees of n_i covers i
    covered = np.zeros(len(x))
    for a, b, sign in ((i, j, -1.0), (j, i, 1.0)):  # x_b - x_a = sign * r_ij
        hit = cand[a] & (sign * np.einsum("ij,ij->i", d, n[a]) > SCAN_COS * r) & (r < H)
        np.add.at(covered, a[hit], 1.0)
    flags = np.where(cand, np.where(covered == 0, 2.0, 1.0), 0.0)
    return g, n, flags, lam, B


def shift(x, rho, mass, pairs: PairList, kernel, H: float, h: float, coeff: float, u_ref: float, dt: float,
          threshold: float, dp: float, geom=None, sheet_normal: bool = False):
    """(dr (um), flags) of one evaluation; ``sheet_normal``: the ``sheet`` projection (module docstring)."""
    g, n, flags, lam, B = free_surface(x, mass / rho, pairs, kernel, H, threshold, dp, geom)
    dr = -coeff * h * u_ref * dt * g
    w = _smoothstep((threshold - lam) / RAMP)
    dr -= (w * np.einsum("ij,ij->i", dr, n))[:, None] * n  # n = 0 off the candidates; w = 0 there too
    if sheet_normal:
        # then f(M) of what is left, M = Q S(B) Q: it lies normal to n, so the part along n stays; where
        # S(B) = 0 (a thick body) M = 0 and this subtracts exact zeros (the plain projection to the bit)
        q = np.eye(3)[None] - n[:, :, None] * n[:, None, :]
        mu, vec = np.linalg.eigh(q @ sheet_projector(B) @ q)
        f = np.minimum(1.0, np.maximum(mu, 0.0) / SHEET_MU_FULL)
        dr -= w[:, None] * np.einsum("nak,nk,nbk,nb->na", vec, f, vec, dr)
    length = np.linalg.norm(dr, axis=1)
    cap = MAX_FRACTION * dp
    scale = np.where(length > cap, cap / np.where(length > 0, length, 1.0), 1.0)
    return dr * scale[:, None], flags
