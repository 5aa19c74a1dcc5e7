/* lammps-drops: pair style sph/tabeos, the XSPH velocity correction (see pair_sph_tabeos.h,
 * docs/equations.md "XSPH")
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "pair_sph_tabeos_impl.h"

#include "comm.h"

using namespace LAMMPS_NS;
using namespace LAMMPS_NS::TabEOS;

/* ----------------------------------------------------------------------
   the paper's Eq. 7, summed over the state this evaluation saw (vest, rho):
     dv_i = (eps'/2) sum_j m_j / rho_ij (v_j - v_i) W_ij,  rho_ij = (rho_i + rho_j)/2
   i.e. eps' sum_j m_j (v_j - v_i) W_ij / (rho_i + rho_j).  fix sph/drops moves the atoms
   with v + dv; the momentum equation keeps v.  sum_i m_i dv_i = 0 pair by pair.
   After eos_peratom: the packed records hold x, vest, rho and m of owned and ghost atoms.
------------------------------------------------------------------------- */

void PairSPHTabEOS::xsph_velocity()
{
  with_kernel(kernel, [this](auto k) { this->xsph_velocity_k<decltype(k)::value>(); });
}

template <int KERNEL> void PairSPHTabEOS::xsph_velocity_k()
{
  const int nall = atom->nlocal + atom->nghost;
  for (int i = 0; i < nall; i++) xsph_dv[i][0] = xsph_dv[i][1] = xsph_dv[i][2] = 0.0;
  const PairAtom *pa = patom.data();
  const PairEOS *pe = peos.data();
  const double eps = xsph_eps;
  each_pair<KERNEL>([](int, int) { return true; },
            [&](int i, int j, int, int, const PairGeom &g) {
              const bool to_j = g.to_j;
              const double k = eps * g.W / (pa[i].rho + pa[j].rho);
              const double dvx = pa[j].vx - pa[i].vx;
              const double dvy = pa[j].vy - pa[i].vy;
              const double dvz = pa[j].vz - pa[i].vz;
              const double ki = k * pe[j].m;
              xsph_dv[i][0] += ki * dvx;
              xsph_dv[i][1] += ki * dvy;
              xsph_dv[i][2] += ki * dvz;
              if (to_j) {
                const double kj = k * pe[i].m;
                xsph_dv[j][0] -= kj * dvx;
                xsph_dv[j][1] -= kj * dvy;
                xsph_dv[j][2] -= kj * dvz;
              }
            });
  comm_mode = REV_XSPH;
  if (force->newton_pair) comm->reverse_comm(this, 3);
}
