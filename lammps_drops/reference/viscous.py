"""The Newtonian viscous stress (``newtonian MU``; docs/equations.md, "Newtonian viscous stress").

The stress mu (grad v + grad v^T - 2/3 div v I) is Morris's pair term (the mu grad v part, in
:mod:`.rates` with mu_newton added to mu) plus the rest, T = mu (L^T - 2/3 tr L I), here.  With
V_j = m_j/rho_j, r_ij = x_i - x_j, F_ij the kernel gradient factor and v the evaluation's
velocities (vest):

    B_i   = -sum_j V_j F_ij r_ij r_ij^T              first moment of the neighbours
    D_i   =  sum_j V_j F_ij (v_j - v_i) r_ij^T
    L_i   =  D_i B_i^-1                              velocity gradient, exact for a linear field
                                                     (D_i 3/tr(B_i) where det B_i <= 1e-3 tr(B_i)^3)
    T_i   =  mu (L_i^T - 2/3 tr(L_i) I)
    f_i  +=  sum_j m_i m_j (T_i/rho_i^2 + T_j/rho_j^2) r_ij F_ij
    de_i +=  -1/2 sum_j m_i m_j (v_i - v_j) . (T_i/rho_i^2 + T_j/rho_j^2) r_ij F_ij

KE + IE is conserved pair by pair; with Morris's term the heating is 2 mu e:e V per particle in
the continuum, twice what Morris's term alone gives for an irrotational flow.
"""
from __future__ import annotations

import numpy as np

from .moments import pack_outer, unpack_symmetric

#: det(B)/tr(B)^3 below this (1/27 for an isotropic neighbourhood): the uncorrected gradient
VISC_MIN_DET = 1e-3


def newtonian(pairs, d, F, vest, rho, mass, mu: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(force (n,3) pg um/us^2, heating (n,) pg um^2/us^3, L (n,3,3) 1/us) of the T term of
    viscosity ``mu`` (pg/(um us) = mPa s) from the pair geometry: d = x_i - x_j and F_ij per pair."""
    i, j = pairs.i, pairs.j
    n = len(rho)
    V = mass / rho
    dv = vest[j] - vest[i]
    buf, on_i, on_j = pairs.buffer(15)
    pack_outer(on_i, F, d)
    for a in range(3):
        for c in range(3):
            on_i[:, 6 + 3 * a + c] = F * dv[:, a] * d[:, c]
    on_j[:] = on_i * V[i][:, None]  # the other end sees the same r r^T and (v_j - v_i) r_ij^T
    on_i *= V[j][:, None]
    sums = pairs.scatter(buf)
    B = unpack_symmetric(sums[:, :6])
    D = sums[:, 6:].reshape(n, 3, 3)
    tr = np.einsum("kii->k", B)
    ok = np.abs(np.linalg.det(B)) > VISC_MIN_DET * tr**3
    L = np.empty((n, 3, 3))
    L[ok] = D[ok] @ np.linalg.inv(B[ok])
    scale = np.divide(3.0, tr, out=np.zeros(n), where=tr > 0)
    L[~ok] = D[~ok] * scale[~ok, None, None]
    div = np.einsum("kii->k", L)
    T = mu * (np.transpose(L, (0, 2, 1)) - (2.0 / 3.0) * div[:, None, None] * np.eye(3))
    t = T / (rho * rho)[:, None, None]
    S = t[i] + t[j]
    fp = (mass[i] * mass[j] * F)[:, None] * np.einsum("kab,kb->ka", S, d)
    dE = -0.5 * np.einsum("ka,ka->k", vest[i] - vest[j], fp)
    buf, on_i, on_j = pairs.buffer(4)
    on_i[:, :3] = fp
    on_j[:, :3] = -fp
    on_i[:, 3] = dE
    on_j[:, 3] = dE
    out = pairs.scatter(buf)
    return out[:, :3], out[:, 3], L
