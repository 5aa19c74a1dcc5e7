/* lammps-drops: pair style sph/tabeos, particle shifting and free-surface detection (see
 * pair_sph_tabeos.h, docs/equations.md "Particle shifting")
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "pair_sph_tabeos_impl.h"

#include "comm.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace LAMMPS_NS::TabEOS;


void PairSPHTabEOS::shift_positions()
{
  with_kernel(kernel, [this](auto k) { this->shift_positions_k<decltype(k)::value>(); });
}

/* ----------------------------------------------------------------------
   after eos_peratom (V_j = m_j / rho_j of this evaluation):
   1. per atom: g_i = sum_j V_j (1 + R (W_ij / W(dp))^4) r_ij F_ij (shifting gradient),
      c_i = sum_j V_j r_ij F_ij (colour gradient, into the liquid), B_i = -sum_j V_j F_ij r_ij r_ij^T
   2. lambda_i = the smallest eigenvalue of B_i (1 inside, about 0.5 at the surface); a candidate
      when lambda_i < threshold; outward normal n_i = -c_i / |c_i|
   3. a candidate is a free-surface particle when no neighbour lies within 50 degrees of n_i
      (the scan of Marrone et al. 2010, its cone form; not 45: on a lattice, neighbours lie
      exactly 45 degrees from an axis-aligned normal, and round-off would decide)
   4. dr_i = -A h U dt g_i less w(lambda_i) times its part along n_i (w: 0 at THRESHOLD, 1 below
      THRESHOLD - SHIFT_RAMP, a smoothstep between), at most 0.1 dp
      sheet: then, of what is left (dr'), also w(lambda_i) f(M) dr', M = Q S(B) Q, Q = 1 - n n^T, S(B) =
      sum_k s(lambda_k) e_k e_k^T over B's eigenpairs, s 1 below SHIFT_SHEET_LO and 0 above SHIFT_SHEET_HI
      (a smoothstep), f(mu) = min(1, mu / SHIFT_SHEET_MU): across a film thinner than the kernel the colour
      gradient has no part across it, B's deficient directions do; M lies normal to n, so the part along
      n stays the plain projection's (a thin rim's outward normal)
------------------------------------------------------------------------- */

template <int KERNEL> void PairSPHTabEOS::shift_positions_k()
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const int *type = atom->type;
  double **x = atom->x;
  const PairEOS *pe = peos.data();
  for (int i = 0; i < nall; i++) {
    for (int k = 0; k < SHIFT_NSUM; k++) shift_sum[i][k] = 0.0;
    surface_flag[i] = 0.0;
  }
  each_pair<KERNEL>([](int, int) { return true; },
            [&](int i, int j, int itype, int jtype, const PairGeom &g) {
              const double F = g.F, dx = g.dx, dy = g.dy, dz = g.dz;
              const bool to_j = g.to_j;
              const double fw = g.W * shift_inv_wdp[itype][jtype];
              const double corr = 1.0 + SHIFT_TENSILE_R * (fw * fw) * (fw * fw);
              const double d[3] = {dx, dy, dz};
              const double b[6] = {-F * dx * dx, -F * dx * dy, -F * dx * dz, -F * dy * dy, -F * dy * dz, -F * dz * dz};
              double *si = shift_sum[i];
              const double vj = pe[j].vol;
              for (int k = 0; k < 3; k++) {
                si[k] += vj * corr * F * d[k];
                si[3 + k] += vj * F * d[k];
              }
              for (int k = 0; k < 6; k++) si[6 + k] += vj * b[k];
              if (to_j) {    // grad_j W_ji = -r_ij F; B is even in r_ij
                double *sj = shift_sum[j];
                const double vi = pe[i].vol;
                for (int k = 0; k < 3; k++) {
                  sj[k] -= vi * corr * F * d[k];
                  sj[3 + k] -= vi * F * d[k];
                }
                for (int k = 0; k < 6; k++) sj[6 + k] += vi * b[k];
              }
            });
  comm_mode = REV_SHIFT;
  if (force->newton_pair) comm->reverse_comm(this, SHIFT_NSUM);

  // 2. candidates and their outward normals, to the ghosts too (the scan needs n_j)
  for (int i = 0; i < nlocal; i++) {
    const double *c = shift_sum[i] + 3;
    const double mag = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    const double lam = smallest_eigenvalue(shift_sum[i] + 6);
    const bool cand = lam < shift_threshold;
    for (int k = 0; k < 3; k++) shift_normal[i][k] = (cand && mag > 0.0) ? -c[k] / mag : 0.0;
    surface_flag[i] = cand ? 1.0 : 0.0;
  }
  comm_mode = COMM_SHIFT;
  comm->forward_comm(this, 4);

  // 3. the scan: a neighbour within 50 degrees of a candidate's outward normal covers it
  for (int i = 0; i < nall; i++) shift_covered[i] = 0.0;
  each_pair<KERNEL>([](int, int) { return true; },
            [&](int i, int j, int, int, const PairGeom &g) {
              const double r = g.r, dx = g.dx, dy = g.dy, dz = g.dz;
              const bool to_j = g.to_j;
              // x_j - x_i = -r_ij seen from i; x_i - x_j = r_ij seen from j
              if (surface_flag[i] > 0.0 &&
                  -(dx * shift_normal[i][0] + dy * shift_normal[i][1] + dz * shift_normal[i][2]) > SCAN_COS * r)
                shift_covered[i] += 1.0;
              if (to_j && surface_flag[j] > 0.0 &&
                  (dx * shift_normal[j][0] + dy * shift_normal[j][1] + dz * shift_normal[j][2]) > SCAN_COS * r)
                shift_covered[j] += 1.0;
            });
  comm_mode = REV_COVER;
  if (force->newton_pair) comm->reverse_comm(this, 1);

  // 4. the shift of each owned atom
  const double dt = update->dt;
  for (int i = 0; i < nlocal; i++) {
    if (surface_flag[i] > 0.0 && shift_covered[i] == 0.0) surface_flag[i] = 2.0;
    const double h = hsmooth[type[i]][type[i]];
    const double a = -shift_coeff * h * shift_uref * dt;
    double dr[3] = {a * shift_sum[i][0], a * shift_sum[i][1], a * shift_sum[i][2]};
    if (surface_flag[i] > 0.0) {
      // near the free surface along it: the normal part removed with weight 0 at THRESHOLD, 1 from
      // THRESHOLD - SHIFT_RAMP down, a smoothstep between, so that the shift is continuous in lambda
      // and no round-off decides it (a step there parted the engines by 1e-5 spacings in 400 steps)
      const double lam = smallest_eigenvalue(shift_sum[i] + 6);
      const double t = std::max(0.0, std::min(1.0, (shift_threshold - lam) / SHIFT_RAMP));
      const double w = t * t * (3.0 - 2.0 * t);
      const double *n = shift_normal[i];
      const double dn = dr[0] * n[0] + dr[1] * n[1] + dr[2] * n[2];
      for (int k = 0; k < 3; k++) dr[k] -= w * dn * n[k];
      if (shift_sheet && lam < SHIFT_SHEET_HI) {  // above it every s(lambda_k) is 0: nothing more to remove
        // then B's deficient directions beyond the normal: f(M) of what is left, M = Q S(B) Q, Q = 1 - n n^T,
        // f(mu) = min(1, mu / SHIFT_SHEET_MU); where S(B) = 0 (a thick body) M = 0 and nothing more is removed
        double ev[3], V[3][3], S[3][3] = {{0.0}}, Q[3][3], M[3][3] = {{0.0}};
        symmetric_eigen3(shift_sum[i] + 6, ev, V);
        bool any = false;
        for (int m = 0; m < 3; m++) {
          const double sm = smoothstep01((SHIFT_SHEET_HI - ev[m]) / (SHIFT_SHEET_HI - SHIFT_SHEET_LO));
          if (sm == 0.0) continue;
          any = true;
          for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) S[a][b] += sm * V[a][m] * V[b][m];
        }
        if (any) {
          for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) Q[a][b] = (a == b ? 1.0 : 0.0) - n[a] * n[b];
          for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++)
              for (int c = 0; c < 3; c++)
                for (int d = 0; d < 3; d++) M[a][b] += Q[a][c] * S[c][d] * Q[d][b];
          const double Mp[6] = {M[0][0], M[0][1], M[0][2], M[1][1], M[1][2], M[2][2]};
          double mu[3], U[3][3];
          symmetric_eigen3(Mp, mu, U);
          double rem[3] = {0.0, 0.0, 0.0};
          for (int m = 0; m < 3; m++) {
            const double f = std::min(1.0, std::max(mu[m], 0.0) / SHIFT_SHEET_MU);
            if (f == 0.0) continue;
            const double proj = U[0][m] * dr[0] + U[1][m] * dr[1] + U[2][m] * dr[2];
            for (int k = 0; k < 3; k++) rem[k] += f * proj * U[k][m];
          }
          for (int k = 0; k < 3; k++) dr[k] -= w * rem[k];
        }
      }
    }
    const double len = std::sqrt(dr[0] * dr[0] + dr[1] * dr[1] + dr[2] * dr[2]);
    const double cap = SHIFT_MAX_FRACTION * shift_dp * cut[type[i]][type[i]] / cut[1][1];  // its own type's spacing
    const double scale = (len > cap) ? cap / len : 1.0;
    for (int k = 0; k < 3; k++) shift_dr[i][k] = scale * dr[k];
  }
  (void) x;
}
