"""Surface tension at a free surface: the continuum surface force (CSF) of Brackbill, Kothe &
Zemach (1992) in Morris's (2000) SPH form, as docs/equations.md ("Surface tension") writes it.

With V_j = m_j / rho_j, F_ij the kernel gradient factor (grad_i W_ij = r_ij F_ij), h the
smoothing length:

    n_i     = sum_j V_j r_ij F_ij                  colour gradient (points into the liquid)
    N_i     = 1 if |n_i| h > 0.1, else 0           reliable normals only (Morris's threshold idea)
    nh_i    = n_i / |n_i| where N_i = 1, else 0
    B_i     = -sum_{j: N_j=1} V_j F_ij r_ij r_ij^T       first moment of the reliable neighbours
    G_i     = sum_{j: N_j=1} V_j F_ij r_ij (nh_j - nh_i)^T
    kappa_i = -tr(B_i^-1 G_i)                      curvature, first-order consistent even where
                                                   the neighbours lie on one side (2/R on a sphere)
    f_i     = lambda sigma V_i kappa_i n_i         the force, lambda = 2 at a free surface

(kappa_i = 0 where N_i = 0 or det B_i <= 1e-3 tr(B_i)^3, and |kappa_i| <= 2/h.)  With ``own_side``
(numerics.tension_own_side), the pairs whose unit normals point more than 90 degrees apart,
nh_i . nh_j < 0, are left out of B_i and G_i and of the layer model's Shepard average below: in a
sheet thinner than the kernel support the two faces' normals are opposite, and the divergence
across the sheet (about 2 / thickness) is not the curvature of either face; with it each face
gets its own (0 on a flat sheet), and a rim still its own around it.  Two drops' facing surfaces
across a gap have opposed normals too; ``sheet_faces`` (numerics.tension_sheet_faces) leaves out
only the opposed pairs whose normals point at each other, r_ij . (nh_j - nh_i) > 0, which have
liquid between them (a sheet), and keeps those across a gap (which pull the drops together).  With
``smooth_normals`` (numerics.tension_smooth_normals) the unit normals that enter B_i, G_i and the
sheet rule are those of the Shepard-smoothed colour gradient, m_i = sum_{j: nh_i . nh_j > 0} V_j W_ij
n_j (j = i included; same-side neighbours only, so that a sheet's two faces are not averaged
away), nh_i = m_i / |m_i| where N_i = 1: the raw nh_i of a disordered surface layer carry noise
whose mean shrinks with depth, and the divergence of that shrinking mean is a positive
curvature bias of order (noise)^2 / h, larger at finer resolution for the same disorder in
spacings (a ball of 16 spacings' radius jittered by 0.1 spacings: +20-23 % with the raw normals,
+1.5-2 % smoothed).  The force keeps the raw n_i.

With ``layer`` (the model "layer", docs/equations.md), the curvature is carried to every particle
as a Shepard average over the particles that have one, each weighted by how much it is at a free
surface:
K_i = S((0.75 - lambda_min_i) / 0.1) where kappa_i was computed, else 0, S the smoothstep on [0, 1]
and lambda_min_i that of the full moment matrix -sum_j V_j F_ij r_ij r_ij^T (about 1 in the liquid,
0.5 at a free surface; a disordered interior has colour gradients too, but no free surface):

    kbar_i  = sum_j V_j W_ij K_j kappa_j / sum_j V_j W_ij K_j     (0 where no neighbour has one)
    f_i     = lambda sigma V_i kbar_i n_i                          for every particle, N_i or not

so that the force fades with |n_i| into the liquid instead of switching off at the threshold.
lambda = 2: particles fill only the
liquid side of the smoothed interface, on which the colour falls from 1 to 1/2, so |n|
integrates across it to 1/2, not 1; with the symmetric SPH pressure gradient, which at a free
surface gives 2 P n_i, a resting drop then balances where P = sigma kappa.  The surface energy
sigma A, the area A = lambda sum_i V_i |n_i|, is reported as the pair energy (LAMMPS's pe).

The force is a body force, not a sum of pair forces: sum_i V_i n_i = 0 exactly, but sum_i V_i
kappa_i n_i only where kappa is uniform (a sphere).  With ``conserve`` (numerics.tension_net_force
"remove") the net force F = sum_i f_i is taken off again, f_i -= V_i |n_i| F / sum_k V_k |n_k|,
so that momentum is conserved to round-off; with ``conserve`` 2 ("remove_torque") also its torque T
about the share-weighted centroid c, f_i -= V_i |n_i| w x (x_i - c) with I w = T and I the shares'
moment of inertia about c, so that angular momentum is too.  Only the totals: the net force and
torque of each of several separate bodies are not removed body by body.
"""
from __future__ import annotations

import numpy as np

from .kernels import depth_from_colour, half_space_colour_table
from .moments import first_moment, pack_outer, unpack_symmetric

#: normals with |n| h below this are not used (Morris 2000 used 0.01; 0.1 keeps the noisy
#: normals of interior particles out of the curvature)
NORMAL_EPS = 0.1
#: the free-surface factor lambda
FREE_SURFACE_FACTOR = 2.0
#: det(B)/tr(B)^3 below this (1/27 for an isotropic neighbourhood, ~1e-2 at a flat surface): no curvature
CURV_MIN_DET = 1e-3
#: layer model: curvature sources have weight 1 where lambda_min of the full moment matrix is at
#: most this, 0 from this + LAYER_SURFACE_RAMP up, a smoothstep between
LAYER_SURFACE_LAMBDA = 0.65
LAYER_SURFACE_RAMP = 0.1




def csf_at(x, rho, mass, pairs, kernel, H: float, sigma: float, model: str = "layer",
           conserve: int = 0, surface_curvature: bool = False, own_side: bool = False,
           sheet_faces: bool = False, smooth_normals: bool = False) -> tuple[np.ndarray, float, dict]:
    """:func:`csf` for positions x (computes the pair geometry itself; for diagnostics and tests)."""
    d = x[pairs.i] - x[pairs.j]
    r = np.sqrt(np.einsum("ij,ij->i", d, d))
    table = half_space_colour_table(kernel) if surface_curvature else None
    return csf(pairs, d, kernel.f(r, H), mass / rho, kernel.smoothing_length(H), sigma, model=model,
               W=kernel.w(r, H), w0=float(kernel.w(0.0, H)), conserve=conserve, x=x, depth_table=table, H=H, own_side=own_side,
               sheet_faces=sheet_faces, smooth_normals=smooth_normals)


def surface_referred(kappa, J, nh, depth):
    """The curvature of the surface a depth ``depth`` (um) beyond each particle, from the curvature
    kappa of the particle's own level set and the gradient J = B^-1 G of its unit normal (J_ab ~
    d_a nh_b, nh into the liquid): the level set's curvature tensor S = -sym(J) projected on the
    tangent plane, T = P S P with P = 1 - nh nh^T, has the principal curvatures k_1, k_2, and a
    parallel surface d further out has k / (1 + k d) each, so
    kappa_s = (kappa + 2 K d) / (1 + kappa d + K d^2),  K = k_1 k_2 = ((tr T)^2 - tr T^2) / 2
    (a sphere: 2 / (r + d); a cylinder: 1 / (r + d)).  The denominator is held at 0.5 or more."""
    S = -0.5 * (J + np.swapaxes(J, 1, 2))
    P = np.eye(3)[None, :, :] - nh[:, :, None] * nh[:, None, :]
    T = P @ S @ P
    tr = np.einsum("kii->k", T)
    K = 0.5 * (tr * tr - np.einsum("kab,kba->k", T, T))
    return (kappa + 2.0 * K * depth) / np.maximum(0.5, 1.0 + kappa * depth + K * depth * depth)


def csf(pairs, d, F, V, h: float, sigma: float, model: str = "layer", W=None, w0: float = 0.0,
        conserve: int = 0, x=None, depth_table=None, H: float | None = None,
        own_side: bool = False, sheet_faces: bool = False,
        smooth_normals: bool = False) -> tuple[np.ndarray, float, dict]:
    """(force (n,3) pg um/us^2, surface energy sigma A pg um^2/us^2, diagnostics) from the pair
    geometry the rates already have: d = x_i - x_j, F_ij and (model "layer") W_ij for each pair,
    W(0) = w0 (um^-3), V = m/rho (um^3), h (um).  ``conserve`` 1: the net force is taken off again,
    from each particle in proportion to V_i |n_i|; 2: also the net torque, which needs the
    positions ``x`` (um).  ``depth_table`` (layer model; the kernel's
    :func:`~lammps_drops.reference.kernels.half_space_colour_table`, with the support ``H`` um):
    each source's curvature is referred to the surface (:func:`surface_referred`), its depth from
    its colour sum_j V_j W_ij (j = i included).  ``own_side``: pairs with opposed unit normals
    (nh_i . nh_j < 0) left out of the curvature and its Shepard average (a sheet's two faces);
    ``sheet_faces``: only those of them that also point at each other, d . (nh_j - nh_i) > 0 (the
    normals point into the liquid: liquid lies between i and j, not a gap).  ``smooth_normals``:
    the unit normals from the same-side Shepard sum of n (needs ``W`` and ``w0``)."""
    i, j = pairs.i, pairs.j
    n = len(V)
    # colour gradient: grad_j W_ji = -r_ij F_ij
    buf, on_i, on_j = pairs.buffer(3)
    np.multiply(d, (V[j] * F)[:, None], out=on_i)
    np.multiply(d, (-V[i] * F)[:, None], out=on_j)
    cn = pairs.scatter(buf).copy()
    mag = np.sqrt(np.einsum("ij,ij->i", cn, cn))
    flag = mag > NORMAL_EPS / h
    if model == "layer":  # at a free surface only: the smallest eigenvalue of the full moment matrix
        Bf = first_moment(pairs, d, F, V)
        t = np.clip((LAYER_SURFACE_LAMBDA + LAYER_SURFACE_RAMP - np.linalg.eigvalsh(Bf)[:, 0]) / LAYER_SURFACE_RAMP, 0.0, 1.0)
        source = t * t * (3.0 - 2.0 * t)
    nh = np.zeros_like(cn)
    nh[flag] = cn[flag] / mag[flag, None]
    if smooth_normals:
        if W is None:
            raise ValueError("smooth_normals needs the kernel values W")
        # same side: both normals reliable and less than 90 degrees apart (an unreliable nh is 0)
        ws = W * (np.einsum("ij,ij->i", nh[i], nh[j]) > 0.0)
        buf, on_i, on_j = pairs.buffer(3)
        np.multiply(cn[j], (V[j] * ws)[:, None], out=on_i)
        np.multiply(cn[i], (V[i] * ws)[:, None], out=on_j)
        m = pairs.scatter(buf) + (V * w0)[:, None] * cn
        mm = np.sqrt(np.einsum("ij,ij->i", m, m))
        nh = np.zeros_like(cn)
        nh[flag] = m[flag] / np.where(mm[flag] > 0.0, mm[flag], 1.0)[:, None]
    # divergence of the unit normal, first-order consistent over the reliable neighbours:
    # div_i = tr(B_i^-1 G_i), B_i = -sum_j V_j F_ij r_ij r_ij^T, G_i = sum_j V_j F_ij r_ij (nh_j - nh_i)^T;
    # both ends of a pair get the same outer products, weighted by the other's volume
    both = flag[i] & flag[j]
    dn = nh[j] - nh[i]
    # own_side: a pair of opposed normals (the two faces of a thin sheet) is not one surface;
    # sheet_faces: only where the normals point at each other (liquid between, not a gap)
    same = None
    if own_side or sheet_faces:
        other = np.einsum("ij,ij->i", nh[i], nh[j]) < 0.0
        if sheet_faces:
            other &= np.einsum("ij,ij->i", d, dn) > 0.0
        same = ~other
        both &= same
    both = both.astype(float)
    Fb = F * both
    buf, on_i, on_j = pairs.buffer(15)
    pack_outer(on_i, Fb, d)
    for a in range(3):
        for c in range(3):
            on_i[:, 6 + 3 * a + c] = Fb * d[:, a] * dn[:, c]
    on_j[:] = on_i * V[i][:, None]
    on_i *= V[j][:, None]
    sums = pairs.scatter(buf)
    B = unpack_symmetric(sums[:, :6])
    G = sums[:, 6:].reshape(n, 3, 3)
    kappa = np.zeros(n)
    trace = np.einsum("kii->k", B)
    ok = flag & (np.abs(np.linalg.det(B)) > CURV_MIN_DET * trace**3)
    kmax = 2.0 / h  # no curvature sharper than a sphere of radius h
    J = np.linalg.solve(B[ok], G[ok])
    kappa_ok = -np.einsum("kii->k", J)
    if depth_table is not None:
        if model != "layer":
            raise ValueError("the surface-referred curvature is for the layer model")
        buf, on_i, on_j = pairs.buffer(1)
        np.multiply(V[j], W, out=on_i[:, 0])
        np.multiply(V[i], W, out=on_j[:, 0])
        colour = pairs.scatter(buf)[:, 0] + V * w0
        kappa_ok = surface_referred(kappa_ok, J, nh[ok], depth_from_colour(depth_table, colour[ok], H))
    kappa[ok] = np.clip(kappa_ok, -kmax, kmax)
    if model == "layer":
        # Shepard average of the computed curvatures, carried to every particle
        has = ok * source
        if same is not None:
            W = W * same
        buf, on_i, on_j = pairs.buffer(2)
        np.multiply(V[j] * W * has[j], kappa[j], out=on_i[:, 0])
        np.multiply(V[j] * W, has[j], out=on_i[:, 1])
        np.multiply(V[i] * W * has[i], kappa[i], out=on_j[:, 0])
        np.multiply(V[i] * W, has[i], out=on_j[:, 1])
        sums = pairs.scatter(buf)
        num = sums[:, 0] + V * w0 * has * kappa
        den = sums[:, 1] + V * w0 * has
        kappa = np.divide(num, den, out=np.zeros(n), where=den > 0.0)
    elif model != "reliable":
        raise ValueError(f"model = {model!r}: allowed: layer, reliable")
    force = (FREE_SURFACE_FACTOR * sigma * V * kappa)[:, None] * cn
    share = V * mag
    total = share.sum()
    if conserve and total > 0.0:
        # sum_i V_i kappa_i n_i vanishes only for a uniform kappa (sum_i V_i n_i = 0 exactly):
        # what is left is a force on the whole liquid that no pair balances
        force -= share[:, None] * (force.sum(axis=0) / total)
        if conserve == 2:
            # the torque about the share-weighted centroid c, off again as s_i w x (x_i - c), I w = T
            c = share @ x / total
            r = x - c
            T = np.cross(r, force).sum(axis=0)
            I = np.einsum("i,ij,ik->jk", share, r, r)
            I = np.trace(I) * np.eye(3) - I
            omega = np.linalg.solve(I, T) if abs(np.linalg.det(I)) > 1e-12 * np.trace(I) ** 3 else np.zeros(3)
            force -= share[:, None] * np.cross(omega, r)
    energy = float(sigma * FREE_SURFACE_FACTOR * total)
    return force, energy, {"normal": cn, "curvature": kappa, "reliable": flag,
                           "source": source if model == "layer" else ok.astype(float)}
