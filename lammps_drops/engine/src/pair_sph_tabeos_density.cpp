/* lammps-drops: pair style sph/tabeos, density re-initialisation by summation (see pair_sph_tabeos.h, docs/equations.md)
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "pair_sph_tabeos_impl.h"

#include "comm.h"

using namespace LAMMPS_NS;
using namespace LAMMPS_NS::TabEOS;

/* ----------------------------------------------------------------------
   density re-initialisation by summation (including j = i):
     sum:     rho_i = sum_j m_j W_ij                                (paper Eq. 5)
     shepard: rho_i = sum_j m_j W_ij / sum_j (m_j/rho_j) W_ij       (zeroth-order MLS)
------------------------------------------------------------------------- */

void PairSPHTabEOS::reinit_density()
{
  switch (kernel) {
    case KERNEL_LUCY:
      reinit_density_k<KERNEL_LUCY>();
      break;
    case KERNEL_WENDLAND:
      reinit_density_k<KERNEL_WENDLAND>();
      break;
    default:
      reinit_density_k<KERNEL_CUBIC>();
  }
}

template <int KERNEL> void PairSPHTabEOS::reinit_density_k()
{
  double *rho = atom->rho;
  const double *mass = atom->mass;
  const double *rmass = atom->rmass;
  const int use_rmass = atom->rmass_flag;
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const int newton_pair = force->newton_pair;
  const int *type = atom->type;

  // m_i and m_i/rho_i once per atom (eos_peratom refreshes both after the re-initialisation)
  for (int i = 0; i < nall; i++) {
    peos[i].m = use_rmass ? rmass[i] : mass[type[i]];
    peos[i].vol = peos[i].m / rho[i];
    rho_sum[i] = vol_sum[i] = 0.0;
  }
  const PairEOS *pe = peos.data();
  each_pair(
      [&](int i, int itype) {
        const double w0 = kernel_w_s<KERNEL>(0.0, inv_cut[itype][itype]);
        rho_sum[i] += pe[i].m * w0;
        vol_sum[i] += pe[i].vol * w0;
        return true;
      },
      [&](int i, int j, int itype, int jtype, double, double, double, double rsq, bool to_j) {
        const double iH = inv_cut[itype][jtype];
        const double w = kernel_w_s<KERNEL>(std::sqrt(rsq) * iH, iH);
        rho_sum[i] += pe[j].m * w;
        vol_sum[i] += pe[j].vol * w;
        if (to_j) {
          rho_sum[j] += pe[i].m * w;
          vol_sum[j] += pe[i].vol * w;
        }
      });
  comm_mode = REV_DENSITY;
  if (newton_pair) comm->reverse_comm(this, 2);
  if (reinit_shepard)
    for (int i = 0; i < nlocal; i++) rho[i] = rho_sum[i] / vol_sum[i];
  else
    for (int i = 0; i < nlocal; i++) rho[i] = rho_sum[i];
  comm_mode = COMM_RHO;
  comm->forward_comm(this, 1);
}
