/* lammps-drops: pair style sph/tabeos, the pair loop (see pair_sph_tabeos.h, docs/equations.md)
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "pair_sph_tabeos_impl.h"

#include <array>
#include <utility>

using namespace LAMMPS_NS;
using namespace LAMMPS_NS::TabEOS;

/* ----------------------------------------------------------------------
   which terms the pair loop computes, as FEAT_* bits; FEAT_RUNTIME where the loop
   compiled for that set does not exist (artificial stress with n != 4)
------------------------------------------------------------------------- */

int PairSPHTabEOS::features() const
{
  if (astress_eps != 0.0 && astress_n != 4.0) return FEAT_RUNTIME;
  return ((alpha != 0.0 || beta != 0.0) ? FEAT_AV : 0) | ((astress_eps != 0.0) ? FEAT_ASTRESS4 : 0) |
         ((delta_coeff != 0.0) ? FEAT_DELTA : 0) | ((mu_visc + mu_newton != 0.0) ? FEAT_MORRIS : 0) |
         ((tension_sigma > 0.0) ? FEAT_COLOUR : 0);
}

// the one-type pair loops of one kernel, indexed by their FEAT_* bits
template <int KERNEL, std::size_t... F>
constexpr std::array<void (PairSPHTabEOS::*)(), sizeof...(F)> PairSPHTabEOS::pair_loop_table(std::index_sequence<F...>)
{
  return {&PairSPHTabEOS::pair_loop<KERNEL, true, static_cast<int>(F)>...};
}

template <int KERNEL> void PairSPHTabEOS::run_pair_loop_k(int feat)
{
  static constexpr auto table = pair_loop_table<KERNEL>(std::make_index_sequence<FEAT_ALL + 1>{});
  if (feat == FEAT_RUNTIME)
    pair_loop<KERNEL, false, FEAT_RUNTIME>();
  else
    (this->*table[feat])();
}

/* ----------------------------------------------------------------------
   the pair loop (docs/equations.md, "Rates"), one instance per kernel and, with one
   atom type, per set of terms: a term switched off costs neither a test per pair nor
   the registers its sums would hold (with the switches tested per pair, the presets'
   step at 2 spacings took 13 % longer)
------------------------------------------------------------------------- */

template <int KERNEL, bool ONETYPE, int FEAT> void PairSPHTabEOS::pair_loop()
{
  static_assert(ONETYPE || FEAT == FEAT_RUNTIME, "several atom types: the terms are chosen at run time");
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const int newton_pair = force->newton_pair;
  const int *type = atom->type;

  // what the loop reads of atom j is in two records, both written by eos_peratom: one cache
  // line with what passes 1 and 2 need (position, velocity, rho, c) and half a line with the
  // rest; what it adds to j goes to one 64-byte record: a neighbour costs two or three cache
  // lines, not eleven separate arrays (and no x[j] / vest[j] pointer loads)
  const PairAtom *pa = patom.data();
  const PairEOS *pe = peos.data();
  PairAcc *acc = pacc.data();

  constexpr bool RT = (FEAT == FEAT_RUNTIME);
  const bool do_av = RT ? (alpha != 0.0 || beta != 0.0) : (FEAT & FEAT_AV) != 0;
  const bool do_morris = RT ? (mu_visc + mu_newton != 0.0) : (FEAT & FEAT_MORRIS) != 0;
  const bool do_astress = RT ? (astress_eps != 0.0) : (FEAT & FEAT_ASTRESS4) != 0;
  const bool do_delta = RT ? (delta_coeff != 0.0) : (FEAT & FEAT_DELTA) != 0;
  const bool do_colour = RT ? (tension_sigma > 0.0) : (FEAT & FEAT_COLOUR) != 0;    // CSF colour gradient
  const double two_mu = 2.0 * (mu_visc + mu_newton);    // newtonian: Morris's term is its grad v part
  const bool astress_n4 = RT ? (astress_n == 4.0) : true;
  // with one type the type-pair constants are loop constants (loaded once, not per pair)
  const double inv_wdp1 = inv_wdp[1][1];
  const double delta_pre1 = delta_pre[1][1];
  const double inv_cut1 = inv_cut[1][1];
  const double hsmooth1 = hsmooth[1][1];

  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  // the neighbours of an atom go through three passes, in chunks of at most CHUNK listed
  // neighbours whose slots live on the stack (validation/performance/REPORT.md): gather those
  // inside the cutoff, evaluate the kernel and the artificial viscosity over contiguous slots
  // (vectorised), then the rest of each pair
  Slots sl;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const PairAtom &ai = pa[i];
    const PairEOS &ei = pe[i];
    const int itype = ONETYPE ? 1 : type[i];
    const double *cutsqi = cutsq[itype];
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    double fxi = 0.0, fyi = 0.0, fzi = 0.0, drhoi = 0.0, desphi = 0.0;
    double cgxi = 0.0, cgyi = 0.0, cgzi = 0.0;

    for (int j0 = 0; j0 < jnum; j0 += CHUNK) {
      const int jend = std::min(jnum, j0 + CHUNK);
      // pass 1: every neighbour is written to slot n, which only those inside the cutoff
      // keep: no branch on the cutoff test (a third of the listed pairs fail it, at random)
      int n = 0;
      for (int jj = j0; jj < jend; jj++) {
        const int j = jlist[jj] & NEIGHMASK;
        const PairAtom &aj = pa[j];
        double dx, dy, dz, dvdr;
        const double rsq = separation(ai, aj, dx, dy, dz, dvdr);
        const int jtype = ONETYPE ? 1 : type[j];
        sl.j[n] = j;
        sl.rsq[n] = rsq;
        sl.dvdr[n] = dvdr;
        n += (rsq < cutsqi[jtype]);
      }
      // pass 2: kernel and AV over contiguous slots, vectorised (the AV's c and rho of j
      // gathered for the kept pairs only)
      if (do_av)
        for (int k = 0; k < n; k++) {
          const PairAtom &aj = pa[sl.j[k]];
          sl.csum[k] = ai.c + aj.c;
          sl.rhosum[k] = ai.rho + aj.rho;
        }
      if (ONETYPE) {
        kernel_block<KERNEL>(n, sl.rsq, sl.dvdr, sl.csum, sl.rhosum, inv_cut1, hsmooth1, do_av, alpha, beta,
                             sl.wfd, sl.w, sl.av);
      } else {
        for (int k = 0; k < n; k++) {
          const int jt = type[sl.j[k]];
          kernel_block<KERNEL>(1, sl.rsq + k, sl.dvdr + k, sl.csum + k, sl.rhosum + k, inv_cut[itype][jt],
                               hsmooth[itype][jt], do_av, alpha, beta, sl.wfd + k, sl.w + k, sl.av + k);
        }
      }
      // pass 3: the rest of each pair, given its kernel values and AV term
      for (int k = 0; k < n; k++) {
        const int j = sl.j[k];
        const int jtype = ONETYPE ? 1 : type[j];
        const PairAtom &aj = pa[j];
        const PairEOS &ej = pe[j];
        // r_ij again: the record is in L1 since pass 1, cheaper than three more slots
        const double dx = ai.x - aj.x, dy = ai.y - aj.y, dz = ai.z - aj.z;
        const double dvdr = sl.dvdr[k], wfd = sl.wfd[k], w = sl.w[k];
        double pterm = ei.pr + ej.pr + sl.av[k];

        // Monaghan (2000) artificial stress: (R_i + R_j) (W(r)/W(dp))^n
        if (do_astress) {
          const double Rij = ei.R + ej.R;
          const double fw = w * (ONETYPE ? inv_wdp1 : inv_wdp[itype][jtype]);
          if (astress_n4) {    // the usual n = 4 without pow() and without a branch (R = 0 adds 0)
            const double fw2 = fw * fw;
            pterm += Rij * (fw2 * fw2);
          } else if (Rij != 0.0) {
            pterm += Rij * std::pow(fw, astress_n);
          }
        }

        const double fpair = -ei.m * ej.m * pterm * wfd;
        double deltaE = fpair * dvdr;
        double fx = dx * fpair, fy = dy * fpair, fz = dz * fpair;
        if (do_morris) {
          const double dvx = ai.vx - aj.vx;
          const double dvy = ai.vy - aj.vy;
          const double dvz = ai.vz - aj.vz;
          const double fvisc = two_mu * ei.vol * ej.vol * wfd;    // 2 mu m_i m_j F / (rho_i rho_j)
          fx += dvx * fvisc;
          fy += dvy * fvisc;
          fz += dvz * fvisc;
          deltaE += fvisc * (dvx * dvx + dvy * dvy + dvz * dvz);
        }
        deltaE *= -0.5;

        fxi += fx;
        fyi += fy;
        fzi += fz;
        const double vw = dvdr * wfd;
        drhoi += ej.m * vw;
        desphi += deltaE;

        double ddj = 0.0;
        if (do_delta) {
          // Molteni & Colagrossi (2009): D_i = 2 delta h c0 sum_j (rho_i - rho_j) (m_j/rho_j) wfd
          const double kd = (ONETYPE ? delta_pre1 : delta_pre[itype][jtype]) * wfd * (ai.rho - aj.rho);
          drhoi += kd * ej.vol;
          ddj = -kd * ei.vol;
        }

        if (do_colour) {    // grad_i W_ij = r_ij F, grad_j W_ji = -r_ij F
          const double gi = ej.vol * wfd;
          cgxi += gi * dx;
          cgyi += gi * dy;
          cgzi += gi * dz;
        }

        if (newton_pair || j < nlocal) {
          PairAcc &cj = acc[j];
          cj.fx -= fx;
          cj.fy -= fy;
          cj.fz -= fz;
          cj.drho += ei.m * vw + ddj;
          cj.desph += deltaE;
          if (do_colour) {
            const double gj = ei.vol * wfd;
            cj.cgx -= gj * dx;
            cj.cgy -= gj * dy;
            cj.cgz -= gj * dz;
          }
        }

        if (evflag) ev_tally(i, j, nlocal, newton_pair, 0.0, 0.0, fpair, dx, dy, dz);
      }
    }

    PairAcc &ci = acc[i];
    ci.fx += fxi;
    ci.fy += fyi;
    ci.fz += fzi;
    ci.drho += drhoi;
    ci.desph += desphi;
    ci.cgx += cgxi;
    ci.cgy += cgyi;
    ci.cgz += cgzi;
  }

  // the sums into LAMMPS's arrays, and each accumulator back to zero for the next call
  // (cheaper than clearing them in a pass of their own: the line is in cache here)
  double **f = atom->f;
  double *drho = atom->drho;
  double *desph = atom->desph;
  for (int i = 0; i < nall; i++) {
    PairAcc &a = acc[i];
    f[i][0] += a.fx;
    f[i][1] += a.fy;
    f[i][2] += a.fz;
    drho[i] += a.drho;
    desph[i] += a.desph;
    if (do_colour) {
      cgrad[i][0] = a.cgx;
      cgrad[i][1] = a.cgy;
      cgrad[i][2] = a.cgz;
    }
    a = PairAcc();
  }
}

void PairSPHTabEOS::run_pair_loop(int feat)
{
  with_kernel(kernel, [this, feat](auto k) { this->run_pair_loop_k<decltype(k)::value>(feat); });
}
