/* lammps-drops: pair style sph/tabeos, density re-initialisation by summation (see pair_sph_tabeos.h, docs/equations.md)
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "pair_sph_tabeos_impl.h"

#include "comm.h"
#include "error.h"
#include "update.h"

#include <mpi.h>

using namespace LAMMPS_NS;
using namespace LAMMPS_NS::TabEOS;

/* ----------------------------------------------------------------------
   density re-initialisation by summation (including j = i):
     sum:     rho_i = sum_j m_j W_ij                                (paper Eq. 5)
     shepard: rho_i = sum_j m_j W_ij / sum_j (m_j/rho_j) W_ij       (zeroth-order MLS)
     mls:     rho_i = sum_j m_j W^MLS_ij, first order               (paper Eq. 6)
------------------------------------------------------------------------- */

void PairSPHTabEOS::reinit_density()
{
  // m_i and m_i/rho_i once per atom (eos_peratom refreshes both after the re-initialisation)
  const int nall = atom->nlocal + atom->nghost;
  for (int i = 0; i < nall; i++) {
    peos[i].m = atom->rmass_flag ? atom->rmass[i] : atom->mass[atom->type[i]];
    peos[i].vol = peos[i].m / atom->rho[i];
  }
  const bool mls = (reinit_mode == REINIT_MLS);
  with_kernel(kernel, [this, mls](auto k) {
    if (mls)
      this->reinit_density_mls<decltype(k)::value>();
    else
      this->reinit_density_k<decltype(k)::value>();
  });
}

template <int KERNEL> void PairSPHTabEOS::reinit_density_k()
{
  double *rho = atom->rho;
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const int newton_pair = force->newton_pair;

  for (int i = 0; i < nall; i++) rho_sum[i] = vol_sum[i] = 0.0;
  const PairEOS *pe = peos.data();
  each_pair<KERNEL>(
      [&](int i, int itype) {
        const double w0 = kernel_w_s<KERNEL>(0.0, inv_cut[itype][itype]);
        rho_sum[i] += pe[i].m * w0;
        vol_sum[i] += pe[i].vol * w0;
        return true;
      },
      [&](int i, int j, int, int, const PairGeom &g) {
        const double w = g.W;
        const bool to_j = g.to_j;
        rho_sum[i] += pe[j].m * w;
        vol_sum[i] += pe[j].vol * w;
        if (to_j) {
          rho_sum[j] += pe[i].m * w;
          vol_sum[j] += pe[i].vol * w;
        }
      });
  comm_mode = REV_DENSITY;
  if (newton_pair) comm->reverse_comm(this, 2);
  if (reinit_mode == REINIT_SHEPARD)
    for (int i = 0; i < nlocal; i++) rho[i] = rho_sum[i] / vol_sum[i];
  else
    for (int i = 0; i < nlocal; i++) rho[i] = rho_sum[i];
  comm_mode = COMM_RHO;
  comm->forward_comm(this, 1);
}

/* ----------------------------------------------------------------------
   first-order moving-least-squares re-initialisation (Dilts 1999; Colagrossi & Landrini
   2003), docs/equations.md "Density re-initialisation":
     W^MLS_ij = (beta_0 + beta_i . r_ij) W_ij,  (beta_0, beta_i) = A_i^-1 e_1,
     A_i = sum_j V_j W_ij [1, r_ij][1, r_ij]^T  (4x4, symmetric; r_ij = x_i - x_j),
   so rho_i = sum_j m_j W^MLS_ij = e_1^T A_i^-1 b_i with b_i = sum_j m_j W_ij [1, r_ij]:
   one pass sums A (10 components) and b (4), one reverse comm, one 4x4 solve per atom.
   An ill-conditioned A (a flat or sparse neighbourhood at the surface) falls back to
   Shepard, b_0 / A_00, from the same sums; the fallbacks are counted.
------------------------------------------------------------------------- */

namespace {
// solve S z = c for a symmetric 4x4 S (packed: 00 01 02 03 11 12 13 22 23 33) by LDL^T;
// false where a pivot falls below MLS_MIN_PIVOT times its diagonal entry
bool solve_ldlt4(const double *Sp, const double *c, double &z0)
{
  double S[4][4];
  int k = 0;
  for (int a = 0; a < 4; a++)
    for (int b = a; b < 4; b++) S[a][b] = S[b][a] = Sp[k++];
  double L[4][4] = {{0}}, D[4];
  for (int j = 0; j < 4; j++) {
    double d = S[j][j];
    for (int m = 0; m < j; m++) d -= L[j][m] * L[j][m] * D[m];
    if (!(d > MLS_MIN_PIVOT * S[j][j])) return false;    // also NaN and S_jj <= 0
    D[j] = d;
    L[j][j] = 1.0;
    for (int i = j + 1; i < 4; i++) {
      double v = S[i][j];
      for (int m = 0; m < j; m++) v -= L[i][m] * L[j][m] * D[m];
      L[i][j] = v / d;
    }
  }
  double y[4], z[4];
  for (int i = 0; i < 4; i++) {
    y[i] = c[i];
    for (int m = 0; m < i; m++) y[i] -= L[i][m] * y[m];
  }
  for (int i = 3; i >= 0; i--) {
    z[i] = y[i] / D[i];
    for (int m = i + 1; m < 4; m++) z[i] -= L[m][i] * z[m];
  }
  z0 = z[0];
  return true;
}
}    // namespace

template <int KERNEL> void PairSPHTabEOS::reinit_density_mls()
{
  double *rho = atom->rho;
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const int *type = atom->type;

  for (int i = 0; i < nall; i++)
    for (int k = 0; k < MLS_NSUM; k++) mls_sum[i][k] = 0.0;
  const PairEOS *pe = peos.data();
  // one neighbour's share: A += V W [1 r][1 r]^T (00 01 02 03 11 12 13 22 23 33), b += m W [1 r]
  auto add = [](double *a, double vw, double mw, double x, double y, double z) {
    a[0] += vw;
    a[1] += vw * x;
    a[2] += vw * y;
    a[3] += vw * z;
    a[4] += vw * x * x;
    a[5] += vw * x * y;
    a[6] += vw * x * z;
    a[7] += vw * y * y;
    a[8] += vw * y * z;
    a[9] += vw * z * z;
    a[10] += mw;
    a[11] += mw * x;
    a[12] += mw * y;
    a[13] += mw * z;
  };
  each_pair<KERNEL>(
      [&](int i, int itype) {
        const double w0 = kernel_w_s<KERNEL>(0.0, inv_cut[itype][itype]);
        add(mls_sum[i], pe[i].vol * w0, pe[i].m * w0, 0.0, 0.0, 0.0);
        return true;
      },
      [&](int i, int j, int, int, const PairGeom &g) {
        const double w = g.W, dx = g.dx, dy = g.dy, dz = g.dz;
        const bool to_j = g.to_j;
        add(mls_sum[i], pe[j].vol * w, pe[j].m * w, dx, dy, dz);
        if (to_j) add(mls_sum[j], pe[i].vol * w, pe[i].m * w, -dx, -dy, -dz);
      });
  comm_mode = REV_MLS;
  if (force->newton_pair) comm->reverse_comm(this, MLS_NSUM);

  bigint fell_back = 0;
  for (int i = 0; i < nlocal; i++) {
    const double *a = mls_sum[i];
    // scaled to O(1) entries, S = D A D with D = diag(1, 1/h, 1/h, 1/h); rho_i = e_1^T S^-1 D b
    const double ih = 1.0 / hsmooth[type[i]][type[i]];
    const double ih2 = ih * ih;
    const double S[10] = {a[0],       a[1] * ih,  a[2] * ih,  a[3] * ih,  a[4] * ih2,
                          a[5] * ih2, a[6] * ih2, a[7] * ih2, a[8] * ih2, a[9] * ih2};
    const double c[4] = {a[10], a[11] * ih, a[12] * ih, a[13] * ih};
    double r;
    if (solve_ldlt4(S, c, r) && r > 0.0) {
      rho[i] = r;
    } else {
      rho[i] = a[10] / a[0];
      fell_back++;
    }
  }
  bigint all = 0;
  MPI_Allreduce(&fell_back, &all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  mls_fallbacks += all;
  pvector[0] = static_cast<double>(mls_fallbacks);
  if (all > 0 && mls_fallbacks >= 2 * mls_warned_at && comm->me == 0) {
    error->warning(FLERR,
                   "sph/tabeos: the MLS re-initialisation used Shepard for {} atoms at step {} (a flat or "
                   "sparse neighbourhood: ill-conditioned moment matrix); {} since the start (reported "
                   "again when that doubles; compute pair sph/tabeos gives the count)",
                   all, update->ntimestep, mls_fallbacks);
  }
  if (all > 0 && mls_fallbacks >= 2 * mls_warned_at) mls_warned_at = mls_fallbacks;
  comm_mode = COMM_RHO;
  comm->forward_comm(this, 1);
}
