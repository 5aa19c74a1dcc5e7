/* lammps-drops: pair style sph/tabeos, the Newtonian viscous stress (see pair_sph_tabeos.h, docs/equations.md)
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "pair_sph_tabeos_impl.h"

#include "comm.h"

using namespace LAMMPS_NS;
using namespace LAMMPS_NS::TabEOS;

/* ----------------------------------------------------------------------
   newtonian MU: the stress mu (L + L^T - 2/3 tr(L) I) as Morris's pair term (the pair loop, for
   the mu grad v part: pairwise, it damps every relative motion) plus the rest,
   T_i = mu (L_i^T - 2/3 tr(L_i) I), from the first-order consistent velocity gradient
   L_i = D_i B_i^-1, D_i = sum_j V_j F_ij (v_j - v_i) r_ij^T, B_i = -sum_j V_j F_ij r_ij r_ij^T
   (exact for a linear velocity field, at a free surface too); T's force and heating in the
   symmetric pair form of the pressure term,
   f_i += sum_j m_i m_j (T_i/rho_i^2 + T_j/rho_j^2) r_ij F_ij, and
   desph_i += -1/2 sum_j m_i m_j (v_i - v_j) . (T_i/rho_i^2 + T_j/rho_j^2) r_ij F_ij,
   so that KE + IE is conserved pair by pair.  Two passes: the gradient sums (reverse comm),
   T/rho^2 (forward comm, 9 components: T is not symmetric), the force.  Velocities are vest.
------------------------------------------------------------------------- */

void PairSPHTabEOS::viscous_stress()
{
  with_kernel(kernel, [this](auto k) { this->viscous_stress_k<decltype(k)::value>(); });
}

template <int KERNEL> void PairSPHTabEOS::viscous_stress_k()
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const int newton_pair = force->newton_pair;
  const PairAtom *pa = patom.data();
  const PairEOS *pe = peos.data();

  for (int i = 0; i < nall; i++)
    for (int k = 0; k < VISC_NSUM; k++) visc_sum[i][k] = 0.0;
  each_pair<KERNEL>([&](int, int) { return true; },
            [&](int i, int j, int, int, const PairGeom &g) {
              const double F = g.F;
              const bool to_j = g.to_j;
              const double d[3] = {g.dx, g.dy, g.dz};
              const double dv[3] = {pa[j].vx - pa[i].vx, pa[j].vy - pa[i].vy, pa[j].vz - pa[i].vz};
              // the same for both ends: -F r r^T and F (v_j - v_i) r_ij^T (r_ji and v_i - v_j both flip)
              double s[VISC_NSUM] = {-F * d[0] * d[0], -F * d[0] * d[1], -F * d[0] * d[2],
                                     -F * d[1] * d[1], -F * d[1] * d[2], -F * d[2] * d[2]};
              for (int a = 0; a < 3; a++)
                for (int c = 0; c < 3; c++) s[6 + 3 * a + c] = F * dv[a] * d[c];
              const double vj = pe[j].vol;
              for (int k = 0; k < VISC_NSUM; k++) visc_sum[i][k] += vj * s[k];
              if (to_j) {
                const double vi = pe[i].vol;
                for (int k = 0; k < VISC_NSUM; k++) visc_sum[j][k] += vi * s[k];
              }
            });
  comm_mode = REV_VISC;
  if (newton_pair) comm->reverse_comm(this, VISC_NSUM);

  for (int i = 0; i < nlocal; i++) {
    const double *B = visc_sum[i];    // xx xy xz yy yz zz
    const double *D = visc_sum[i] + 6;
    const SymAdjugate a = sym_adjugate(B);
    const double tr = a.tr;
    double Binv[9];
    if (std::fabs(a.det) > VISC_MIN_DET * tr * tr * tr) {
      const double id = 1.0 / a.det;
      const double adj[9] = {a.c00, a.c01, a.c02, a.c01, a.c11, a.c12, a.c02, a.c12, a.c22};
      for (int k = 0; k < 9; k++) Binv[k] = adj[k] * id;
    } else {
      // neighbours that do not span 3-D (a sheet, a filament): the uncorrected gradient, 3/tr(B) I
      const double s = (tr > 0.0) ? 3.0 / tr : 0.0;
      for (int k = 0; k < 9; k++) Binv[k] = (k % 4 == 0) ? s : 0.0;
    }
    double L[9];
    for (int a = 0; a < 3; a++)
      for (int c = 0; c < 3; c++) L[3 * a + c] = D[3 * a] * Binv[c] + D[3 * a + 1] * Binv[3 + c] + D[3 * a + 2] * Binv[6 + c];
    const double div = L[0] + L[4] + L[8];
    const double k = mu_newton / (pa[i].rho * pa[i].rho);
    for (int a = 0; a < 3; a++)
      for (int c = 0; c < 3; c++) visc_tau[i][3 * a + c] = k * (L[3 * c + a] - ((a == c) ? 2.0 / 3.0 * div : 0.0));
  }
  comm_mode = COMM_VISC;
  comm->forward_comm(this, 9);

  double **f = atom->f;
  double *desph = atom->desph;
  const bool heat_split = heat_flag != 0;    // the viscous-stress column of the heating by term
  each_pair<KERNEL>([&](int, int) { return true; },
            [&](int i, int j, int, int, const PairGeom &g) {
              const double F = g.F, dx = g.dx, dy = g.dy, dz = g.dz;
              const bool to_j = g.to_j;
              const double *ti = visc_tau[i], *tj = visc_tau[j];
              double S[9];
              for (int k = 0; k < 9; k++) S[k] = ti[k] + tj[k];
              const double mm = pe[i].m * pe[j].m * F;
              const double fx = mm * (S[0] * dx + S[1] * dy + S[2] * dz);
              const double fy = mm * (S[3] * dx + S[4] * dy + S[5] * dz);
              const double fz = mm * (S[6] * dx + S[7] * dy + S[8] * dz);
              const double dE = -0.5 * ((pa[i].vx - pa[j].vx) * fx + (pa[i].vy - pa[j].vy) * fy + (pa[i].vz - pa[j].vz) * fz);
              f[i][0] += fx;
              f[i][1] += fy;
              f[i][2] += fz;
              desph[i] += dE;
              if (heat_split) heat[i][2] += dE;
              if (to_j) {
                f[j][0] -= fx;
                f[j][1] -= fy;
                f[j][2] -= fz;
                desph[j] += dE;
                if (heat_split) heat[j][2] += dE;
              }
            });
}
