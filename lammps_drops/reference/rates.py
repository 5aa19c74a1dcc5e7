"""The rates of docs/equations.md: forces, density rate and energy rate, over a pair list.

Every pair is visited once (i < j) and its contribution added to both particles
with Newton's third law, as in the plugin; the only difference from the plugin is
the order of the floating-point sums.  The EOS is evaluated from its formula
(:mod:`lammps_drops.eos.models`), not from the table file.
"""
from __future__ import annotations

from dataclasses import dataclass

import logging

import numpy as np

from ..errors import ReferenceRunError
from .tension import csf
from .viscous import newtonian
from .kernels import half_space_colour_table, make_kernel
from .neighbours import PairList
from .options import PairOptions

log = logging.getLogger(__name__)

#: an LDL^T pivot of the scaled MLS moment matrix below this times its diagonal: Shepard instead
MLS_MIN_PIVOT = 1e-3


def pair_geometry(x, pairs: PairList):
    """(d, rsq, r) of the pair list: r_ij = x_i - x_j, |r_ij|^2, |r_ij|; computed once per state and
    shared by the rates, the XSPH correction and the shift (the reference solver's step)."""
    d = x[pairs.i] - x[pairs.j]
    rsq = np.einsum("ij,ij->i", d, d)
    return d, rsq, np.sqrt(rsq)


@dataclass
class PerAtomEOS:
    """P (kPa), c (m/s), P/rho^2 and the artificial-stress factor R of every atom."""

    pressure: np.ndarray
    csound: np.ndarray
    p_over_rho2: np.ndarray
    astress: np.ndarray


class Rates:
    """Evaluates f (pg um/us^2), drho (pg/um^3/us) and desph (pg um^2/us^3) for one state."""

    def __init__(self, options: PairOptions, eos):
        self.opt = options
        self.eos = eos
        self.kernel = make_kernel(options.kernel)
        H = options.support_um
        self.H = H
        self.h = self.kernel.smoothing_length(H)
        self.inv_wdp = 1.0 / float(self.kernel.w(options.astress_dp_um, H)) if options.astress_eps > 0 else 0.0
        self.w0 = float(self.kernel.w(0.0, H))
        #: the surface-referred curvature's depth table (tension_surface), None without it
        self.depth_table = half_space_colour_table(self.kernel) if options.tension_surface else None
        # delta-SPH's reference sound speed: c at rho0 on the reference curve, or the constant
        self.c_ref = options.csound_mps if options.csound_mps is not None else eos.c0
        #: the surface energy sigma A at the last evaluation (pg um^2/us^2; LAMMPS's pe)
        self.pair_energy = 0.0
        #: atoms the MLS re-initialisation left to Shepard since the start (LAMMPS: compute pair)
        self.mls_fallbacks = 0

    def shift(self, x, rho, mass, pairs: PairList, dt_us: float, geom=None):
        """(dr (um), flags): the particle shift of this state (reference/shifting.py); ``geom``
        the state's pair_geometry, if already computed."""
        from .shifting import shift

        o = self.opt
        return shift(x, rho, mass, pairs, self.kernel, self.H, self.h, o.shift_coeff, o.shift_uref_mps, dt_us,
                     o.shift_threshold, o.shift_dp_um, geom=geom, sheet_normal=o.shift_sheet_normal)

    def xsph_correction(self, x, vest, rho, mass, pairs: PairList, geom=None) -> np.ndarray:
        """The paper's Eq. 7 (um/us): dv_i = (eps'/2) sum_j m_j/rho_ij (v_j - v_i) W_ij with
        rho_ij = (rho_i + rho_j)/2, over the velocities the evaluation saw."""
        i, j = pairs.i, pairs.j
        _, _, r = pair_geometry(x, pairs) if geom is None else geom
        w = self.kernel.w(r, self.H)
        k = self.opt.xsph_eps * w / (rho[i] + rho[j])
        dv = vest[j] - vest[i]
        buf, on_i, on_j = pairs.buffer(3)
        np.multiply(dv, (k * mass[j])[:, None], out=on_i)
        np.multiply(dv, (-k * mass[i])[:, None], out=on_j)
        return pairs.scatter(buf)

    # ------------------------------------------------------------------ per atom
    def per_atom_eos(self, rho, esph, mass, ids=None) -> PerAtomEOS:
        opt = self.opt
        outside = ~((rho >= opt.rho_min) & (rho <= opt.rho_max))
        if outside.any():
            k = int(np.flatnonzero(outside)[0])
            raise ReferenceRunError(
                f"reference: atom {self._id(ids, k)} has density {float(rho[k])!r} (pg/um^3) outside the EOS range "
                f"[{opt.rho_min}, {opt.rho_max}]; the run is unstable or the range too narrow")
        e = esph / mass
        p = self.eos.pressure(rho, e)
        c2 = self.eos.sound_speed_sq(rho, e)
        if not np.all(c2 > 0):
            k = int(np.flatnonzero(~(c2 > 0))[0])
            raise ReferenceRunError(f"reference: atom {self._id(ids, k)} has c^2 = {float(c2[k])!r} <= 0 "
                                    f"(rho = {float(rho[k])!r} pg/um^3, e = {float(e[k])!r} um^2/us^2)")
        pr = p / (rho * rho)
        c = np.sqrt(c2) if opt.csound_mps is None else np.full_like(rho, opt.csound_mps)
        R = np.where(p < 0.0, -opt.astress_eps * pr, 0.0)
        return PerAtomEOS(p, c, pr, R)

    @staticmethod
    def _id(ids, k):
        return int(ids[k]) if ids is not None else k + 1

    # ------------------------------------------------------------------ density summation
    def summed_density(self, x, rho, mass, pairs: PairList) -> np.ndarray:
        """rho_i by summation over the kernel including j = i: plain (Eq. 5), Shepard-normalised,
        or first-order MLS (Eq. 6, :func:`mls_density`)."""
        if self.opt.reinit_mode == "mls":
            rho_new, fell_back = mls_density(x, rho, mass, pairs, self.kernel, self.H, self.h)
            self.mls_fallbacks += fell_back
            if fell_back:
                log.debug("MLS re-initialisation: Shepard for %d atoms (ill-conditioned moments)", fell_back)
            return rho_new
        i, j = pairs.i, pairs.j
        d = x[i] - x[j]
        w = self.kernel.w(np.sqrt(np.einsum("ij,ij->i", d, d)), self.H)
        vol = mass / rho
        buf, on_i, on_j = pairs.buffer(2)
        np.multiply(mass[j], w, out=on_i[:, 0])
        np.multiply(vol[j], w, out=on_i[:, 1])
        np.multiply(mass[i], w, out=on_j[:, 0])
        np.multiply(vol[i], w, out=on_j[:, 1])
        sums = pairs.scatter(buf)
        rho_sum = sums[:, 0] + mass * self.w0
        if self.opt.reinit_mode == "sum":
            return rho_sum
        return rho_sum / (sums[:, 1] + vol * self.w0)

    # ------------------------------------------------------------------ the rates
    def evaluate(self, x, vest, rho, esph, mass, pairs: PairList, ids=None, geom=None):
        """(f (n,3), drho (n,), desph (n,), PerAtomEOS) for positions x, velocity estimates vest;
        ``geom`` the state's pair_geometry, if already computed."""
        opt = self.opt
        at = self.per_atom_eos(rho, esph, mass, ids)
        i, j = pairs.i, pairs.j
        d, rsq, r = pair_geometry(x, pairs) if geom is None else geom
        F = self.kernel.f(r, self.H)
        mi, mj = mass[i], mass[j]
        rhoi, rhoj = rho[i], rho[j]
        dv = vest[i] - vest[j]
        dvdr = np.einsum("ij,ij->i", d, dv)

        pterm = at.p_over_rho2[i] + at.p_over_rho2[j]
        if opt.alpha or opt.beta:
            # approaching pairs only: mu_ij = 0 where v_ij . r_ij >= 0
            muij = self.h * np.minimum(dvdr, 0.0) / (rsq + 0.01 * self.h * self.h)
            cbar = 0.5 * (at.csound[i] + at.csound[j])
            rhobar = 0.5 * (rhoi + rhoj)
            pterm += (-opt.alpha * cbar * muij + opt.beta * muij * muij) / rhobar
        if opt.astress_eps:
            fw = self.kernel.w(r, self.H) * self.inv_wdp
            fwn = (fw * fw) ** 2 if opt.astress_n == 4.0 else fw**opt.astress_n
            pterm += (at.astress[i] + at.astress[j]) * fwn

        # columns of the scatter buffer: f (3), drho, desph; the j half gets -f (Newton's third law)
        buf, on_i, on_j = pairs.buffer(5)
        fvec, dE = on_i[:, :3], on_i[:, 4]
        fpair = -mi * mj * pterm * F
        np.multiply(d, fpair[:, None], out=fvec)
        np.multiply(fpair, dvdr, out=dE)
        if opt.mu or opt.mu_newton:
            # Newtonian: Morris's term is its mu grad v part (the rest below)
            fvisc = 2.0 * (opt.mu + opt.mu_newton) * mi * mj * F / (rhoi * rhoj)
            fvec += dv * fvisc[:, None]
            dE += fvisc * np.einsum("ij,ij->i", dv, dv)
        dE *= -0.5
        np.negative(fvec, out=on_j[:, :3])
        on_j[:, 4] = dE

        vF = dvdr * F
        np.multiply(mj, vF, out=on_i[:, 3])
        np.multiply(mi, vF, out=on_j[:, 3])
        if opt.delta:
            k = 2.0 * opt.delta * self.h * self.c_ref * F * (rhoi - rhoj)
            on_i[:, 3] += k * mj / rhoj
            on_j[:, 3] -= k * mi / rhoi

        sums = pairs.scatter(buf)
        f = sums[:, :3]
        desph = sums[:, 4]
        if opt.mu_newton:
            fn, en, _ = newtonian(pairs, d, F, vest, rho, mass, opt.mu_newton)
            f = f + fn
            desph = desph + en
        if opt.tension:
            # CSF acts on each particle, not on pairs: added after the pair sums, as in the plugin
            W = self.kernel.w(r, self.H) if opt.tension_model == "layer" else None
            fs, self.pair_energy, _ = csf(pairs, d, F, mass / rho, self.h, opt.tension, model=opt.tension_model,
                                          W=W, w0=self.w0, conserve=opt.tension_conserve, x=x,
                                          depth_table=self.depth_table, H=self.H, own_side=opt.tension_own_side,
                                          sheet_faces=opt.tension_sheet_faces,
                                          smooth_normals=opt.tension_smooth_normals)
            f = f + fs
        return f, sums[:, 3], desph, at


def mls_density(x, rho, mass, pairs: PairList, kernel, H: float, h: float) -> tuple[np.ndarray, int]:
    """First-order MLS density (the paper's Eq. 6; Dilts 1999): rho_i = e_1^T A_i^-1 b_i with
    A_i = sum_j V_j W_ij [1, r_ij][1, r_ij]^T and b_i = sum_j m_j W_ij [1, r_ij] (j = i included,
    r_ij = x_i - x_j), solved on the scaled S = D A D, D = diag(1, 1/h, 1/h, 1/h), by LDL^T.
    Where a pivot falls below MLS_MIN_PIVOT times its diagonal, or rho <= 0: Shepard, b_0 / A_00.
    Returns (rho, number of atoms that fell back)."""
    i, j = pairs.i, pairs.j
    d = x[i] - x[j]
    w = kernel.w(np.sqrt(np.einsum("ij,ij->i", d, d)), H)
    vol = mass / rho
    # columns: A (00 01 02 03 11 12 13 22 23 33), b (0 1 2 3); the j half sees r_ji = -r_ij
    upper = [(a, b) for a in range(3) for b in range(a, 3)]
    buf, on_i, on_j = pairs.buffer(14)
    for half, other, sign in ((on_i, j, 1.0), (on_j, i, -1.0)):
        vw, mw = vol[other] * w, mass[other] * w
        half[:, 0] = vw
        half[:, 1:4] = sign * vw[:, None] * d
        for c, (a, b) in enumerate(upper):
            half[:, 4 + c] = vw * d[:, a] * d[:, b]
        half[:, 10] = mw
        half[:, 11:14] = sign * mw[:, None] * d
    sums = pairs.scatter(buf)
    w0 = float(kernel.w(0.0, H))
    sums[:, 0] += vol * w0
    sums[:, 10] += mass * w0
    n = len(x)
    scale = np.array([1.0, 1.0 / h, 1.0 / h, 1.0 / h])
    S = np.empty((n, 4, 4))
    k = 0
    for a in range(4):
        for b in range(a, 4):
            S[:, a, b] = S[:, b, a] = sums[:, k] * scale[a] * scale[b]
            k += 1
    c = sums[:, 10:14] * scale
    # LDL^T, vectorised over atoms, in the plugin's order of operations
    L = np.zeros((n, 4, 4))
    D = np.empty((n, 4))
    ok = np.ones(n, dtype=bool)
    for jj in range(4):
        dj = S[:, jj, jj] - sum(L[:, jj, m] ** 2 * D[:, m] for m in range(jj)) if jj else S[:, jj, jj].copy()
        ok &= dj > MLS_MIN_PIVOT * S[:, jj, jj]
        dj = np.where(ok, dj, 1.0)  # finish the solve harmlessly where it will not be used
        D[:, jj] = dj
        L[:, jj, jj] = 1.0
        for ii in range(jj + 1, 4):
            v = S[:, ii, jj] - sum(L[:, ii, m] * L[:, jj, m] * D[:, m] for m in range(jj)) if jj else S[:, ii, jj].copy()
            L[:, ii, jj] = v / dj
    y = np.empty((n, 4))
    for ii in range(4):
        y[:, ii] = c[:, ii] - sum(L[:, ii, m] * y[:, m] for m in range(ii)) if ii else c[:, ii]
    z = np.empty((n, 4))
    for ii in range(3, -1, -1):
        z[:, ii] = y[:, ii] / D[:, ii] - sum(L[:, m, ii] * z[:, m] for m in range(ii + 1, 4)) if ii < 3 else y[:, ii] / D[:, ii]
    ok &= z[:, 0] > 0.0
    out = np.where(ok, z[:, 0], sums[:, 10] / sums[:, 0])
    return out, int(np.count_nonzero(~ok))
