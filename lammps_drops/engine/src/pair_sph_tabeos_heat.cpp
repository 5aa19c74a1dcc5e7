/* lammps-drops: pair style sph/tabeos, the heating split by term (see pair_sph_tabeos.h, docs/equations.md)
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "pair_sph_tabeos_impl.h"

#include "comm.h"

using namespace LAMMPS_NS;
using namespace LAMMPS_NS::TabEOS;

/* ----------------------------------------------------------------------
   a diagnostic, run only on the steps fix pair collects "heat": the pair loop's share of each
   atom's desph again, term by term, as the loop forms it (docs/equations.md "Rates"):
     column 0, pressure work   -1/2 m_i m_j (P_i/rho_i^2 + P_j/rho_j^2) F_ij (v_ij . r_ij)
     column 1, artificial viscosity, the same with Pi_ij in place of the pressures
     column 2, viscous stress, Morris's term -1/2 (2 mu) V_i V_j F_ij |v_ij|^2 (viscous_stress adds
               the newtonian remainder to this column)
     column 3, artificial stress, the same with (R_i + R_j) (W_ij/W(dp))^n
   so that the four columns sum to desph.  A pass of its own, not a branch in the pair loop:
   the loop's speed is untouched when nobody asks.
------------------------------------------------------------------------- */

void PairSPHTabEOS::heat_by_term()
{
  with_kernel(kernel, [this](auto k) { this->heat_terms<decltype(k)::value>(); });
  comm_mode = REV_HEAT;
  if (force->newton_pair) comm->reverse_comm(this, HEAT_NCOL);
}

template <int KERNEL> void PairSPHTabEOS::heat_terms()
{
  const PairAtom *pa = patom.data();
  const PairEOS *pe = peos.data();
  const bool do_av = (alpha != 0.0 || beta != 0.0);
  const bool do_astress = (astress_eps != 0.0);
  const double two_mu = 2.0 * (mu_visc + mu_newton);
  each_pair<KERNEL>([](int, int) { return true; },
            [&](int i, int j, int itype, int jtype, const PairGeom &g) {
              const PairAtom &ai = pa[i], &aj = pa[j];
              const double dvx = ai.vx - aj.vx, dvy = ai.vy - aj.vy, dvz = ai.vz - aj.vz;
              const double dvdr = g.dx * dvx + g.dy * dvy + g.dz * dvz;
              const double mmF = pe[i].m * pe[j].m * g.F;
              // deltaE = -1/2 fpair dvdr with fpair = -m_i m_j (term) F
              const double e_per_term = 0.5 * mmF * dvdr;
              double q[HEAT_NCOL] = {e_per_term * (pe[i].pr + pe[j].pr), 0.0, 0.0, 0.0};
              if (do_av) {
                const double hs = hsmooth[itype][jtype];
                const double rsq = g.dx * g.dx + g.dy * g.dy + g.dz * g.dz;
                q[1] = e_per_term * monaghan_pi(dvdr, rsq, hs, 0.01 * hs * hs, ai.c + aj.c, ai.rho + aj.rho, alpha, beta);
              }
              if (two_mu != 0.0)
                q[2] = -0.5 * two_mu * pe[i].vol * pe[j].vol * g.F * (dvx * dvx + dvy * dvy + dvz * dvz);
              if (do_astress) {
                const double fw = g.W * inv_wdp[itype][jtype];
                const double fw2 = fw * fw;
                q[3] = e_per_term * (pe[i].R + pe[j].R) * ((astress_n == 4.0) ? fw2 * fw2 : std::pow(fw, astress_n));
              }
              for (int k = 0; k < HEAT_NCOL; k++) heat[i][k] += q[k];
              if (g.to_j)
                for (int k = 0; k < HEAT_NCOL; k++) heat[j][k] += q[k];
            });
}
