/* lammps-drops: pair style sph/tabeos, what its source files share: constants, the kernels
 * and the pairs of the passes besides the pair loop, gathered once per evaluation (see docs/equations.md)
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef LAMMPS_DROPS_PAIR_SPH_TABEOS_IMPL_H
#define LAMMPS_DROPS_PAIR_SPH_TABEOS_IMPL_H

#include "pair_sph_tabeos.h"

#include "atom.h"
#include "force.h"
#include "neigh_list.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace LAMMPS_NS {
namespace TabEOS {
// forward: SETUP (rho, esph, vest), RHO, NHAT (unit normals); reverse: DENSITY (the two
// re-initialisation sums), NORMAL (colour gradient), CURV (B and G of the curvature)
// REV_MLS (moment matrix and mass moments of the MLS re-initialisation), REV_XSPH (its correction),
// COMM_CURV (curvature and its flag) and REV_KBAR (the sums of its Shepard average), surface model layer,
// REV_VISC (the velocity-gradient sums) and COMM_VISC (T/rho^2) of the newtonian viscous stress,
// COMM_CGRAD (colour gradient) and REV_NSMOOTH (its same-side Shepard sum) of smoothnormals,
// REV_HEAT (the heating by term, when fix pair asks for it)
enum { COMM_SETUP = 0, COMM_RHO = 1, COMM_NHAT = 2, REV_DENSITY = 3, REV_NORMAL = 4, REV_CURV = 5,
       REV_MLS = 6, REV_XSPH = 7, REV_SHIFT = 8, COMM_SHIFT = 9, REV_COVER = 10,
       COMM_CURV = 11, REV_KBAR = 12, REV_VISC = 13, COMM_VISC = 14, REV_BFULL = 15,
       COMM_CGRAD = 16, REV_NSMOOTH = 17, REV_HEAT = 18 };
constexpr int HEAT_NCOL = 4;                // heating by term: pressure, artificial viscosity, viscous stress, artificial stress
constexpr int VISC_NSUM = 15;               // newtonian: B (6) and the velocity-difference moment D (9)
constexpr double VISC_MIN_DET = 1e-3;        // det(B) / tr(B)^3 below this: the uncorrected gradient
constexpr int SHIFT_NSUM = 12;               // shifting gradient (3), colour gradient (3), B (6)
constexpr double SHIFT_TENSILE_R = 0.2;      // 1 + R (W/W(dp))^4: the shift's tensile correction
constexpr double SHIFT_MAX_FRACTION = 0.1;   // no particle moves more than this x dp in a step
constexpr double SHIFT_RAMP = 0.1;           // the normal part goes from all to none over this much of lambda
constexpr double SHIFT_SHEET_LO = 0.15;      // shift ... sheet: B's eigenvalues below this count as across the
constexpr double SHIFT_SHEET_HI = 0.35;      // liquid in full, above this not at all (a thick body's surface: 0.5)
constexpr double SHIFT_SHEET_MU = 0.1;       // Q S(B) Q's eigenvalues at or above this remove their direction in full
constexpr double SCAN_COS = 0.64278760968653925;    // cos(50 deg): the free-surface scan's cone
constexpr int MLS_NSUM = 14;                 // 10 moment-matrix components + 4 mass moments
constexpr double MLS_MIN_PIVOT = 1e-3;       // an LDL^T pivot below this x its diagonal: Shepard instead
constexpr double NORMAL_EPS = 0.1;           // normals with |n| h below this are not used
constexpr double LAYER_SURFACE_LAMBDA = 0.65; // layer model: curvature sources where lambda_min(B) is at most this (a free surface),
constexpr double LAYER_SURFACE_RAMP = 0.1;    // none above it + this, a smoothstep between (no round-off decides it)
constexpr double FREE_SURFACE_FACTOR = 2.0;  // lambda: the liquid holds half the smoothed interface
constexpr int DEPTH_TABLE_NODES = 1000;      // tension surface: the half-space colour table, 1/1000 of the support a step
constexpr double CURV_MIN_DET = 1e-3;        // det(B) / tr(B)^3 below this: no curvature
constexpr double PI = 3.14159265358979323846;
constexpr int NCOEF = 12;    // 3 functions x 4 cubic coefficients per table interval
// the adjugate (cofactors c_ab), determinant and trace of a symmetric 3x3 matrix (packed xx xy xz yy yz zz):
// B^-1 = adj(B) / det where det is not small against tr^3
struct SymAdjugate {
  double c00, c01, c02, c11, c12, c22, det, tr;
};
inline SymAdjugate sym_adjugate(const double *B)
{
  SymAdjugate a;
  a.c00 = B[3] * B[5] - B[4] * B[4];
  a.c01 = B[2] * B[4] - B[1] * B[5];
  a.c02 = B[1] * B[4] - B[2] * B[3];
  a.c11 = B[0] * B[5] - B[2] * B[2];
  a.c12 = B[1] * B[2] - B[0] * B[4];
  a.c22 = B[0] * B[3] - B[1] * B[1];
  a.det = B[0] * a.c00 + B[1] * a.c01 + B[2] * a.c02;
  a.tr = B[0] + B[3] + B[5];
  return a;
}

// the smallest eigenvalue of a symmetric 3x3 matrix (packed xx xy xz yy yz zz), closed form
inline double smallest_eigenvalue(const double *B)
{
  const double p1 = B[1] * B[1] + B[2] * B[2] + B[4] * B[4];
  const double q = (B[0] + B[3] + B[5]) / 3.0;
  if (p1 == 0.0) return std::min(B[0], std::min(B[3], B[5]));
  const double a = B[0] - q, d = B[3] - q, f = B[5] - q;
  const double p = std::sqrt((a * a + d * d + f * f + 2.0 * p1) / 6.0);
  if (!(p > 0.0)) return q;
  // r = det((B - q I) / p) / 2, in [-1, 1] up to round-off
  const double det = a * (d * f - B[4] * B[4]) - B[1] * (B[1] * f - B[4] * B[2]) + B[2] * (B[1] * B[4] - d * B[2]);
  const double r = std::max(-1.0, std::min(1.0, det / (2.0 * p * p * p)));
  const double phi = std::acos(r) / 3.0;
  return q + 2.0 * p * std::cos(phi + 2.0 * PI / 3.0);
}

// the smoothstep on [0, 1]: 0 below, 1 above, 3t^2 - 2t^3 between
inline double smoothstep01(double t)
{
  t = std::max(0.0, std::min(1.0, t));
  return t * t * (3.0 - 2.0 * t);
}

// eigenvalues lam and eigenvectors (the columns of V) of a symmetric 3x3 matrix (packed xx xy xz yy
// yz zz) by cyclic Jacobi rotations, to round-off (a 3x3 converges in a few sweeps)
inline void symmetric_eigen3(const double *B, double lam[3], double V[3][3])
{
  double A[3][3] = {{B[0], B[1], B[2]}, {B[1], B[3], B[4]}, {B[2], B[4], B[5]}};
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) V[a][b] = (a == b) ? 1.0 : 0.0;
  for (int sweep = 0; sweep < 50; sweep++) {
    const double off = A[0][1] * A[0][1] + A[0][2] * A[0][2] + A[1][2] * A[1][2];
    const double diag = A[0][0] * A[0][0] + A[1][1] * A[1][1] + A[2][2] * A[2][2];
    if (off <= 1e-32 * diag || off == 0.0) break;
    for (int p = 0; p < 2; p++)
      for (int q = p + 1; q < 3; q++) {
        if (A[p][q] == 0.0) continue;
        const double theta = (A[q][q] - A[p][p]) / (2.0 * A[p][q]);
        const double t = (theta >= 0.0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0), sn = t * c;
        for (int k = 0; k < 3; k++) {  // A <- A J (columns p, q)
          const double akp = A[k][p], akq = A[k][q];
          A[k][p] = c * akp - sn * akq;
          A[k][q] = sn * akp + c * akq;
        }
        for (int k = 0; k < 3; k++) {  // A <- J^T A (rows p, q)
          const double apk = A[p][k], aqk = A[q][k];
          A[p][k] = c * apk - sn * aqk;
          A[q][k] = sn * apk + c * aqk;
        }
        for (int k = 0; k < 3; k++) {  // V <- V J
          const double vkp = V[k][p], vkq = V[k][q];
          V[k][p] = c * vkp - sn * vkq;
          V[k][q] = sn * vkp + c * vkq;
        }
      }
  }
  for (int k = 0; k < 3; k++) lam[k] = A[k][k];
}

/* ----------------------------------------------------------------------
   kernel W and F = (1/r) dW/dr together, for a kernel known at compile time;
   iH = 1/H, s = r/H < 1 (the caller checked r < H)
------------------------------------------------------------------------- */

template <int KERNEL> struct Kernel;

template <> struct Kernel<PairSPHTabEOS::KERNEL_LUCY> {
  static inline void fw(double s, double iH, double &f, double &w)
  {
    const double t = 1.0 - s;
    const double iH3 = iH * iH * iH;
    const double t2 = t * t;
    f = -315.0 / (4.0 * PI) * iH3 * iH * iH * t2;
    w = 105.0 / (16.0 * PI) * iH3 * (1.0 + 3.0 * s) * t2 * t;
  }
};

template <> struct Kernel<PairSPHTabEOS::KERNEL_WENDLAND> {
  static inline void fw(double s, double iH, double &f, double &w)
  {
    const double t = 1.0 - s;
    const double iH3 = iH * iH * iH;
    const double t3 = t * t * t;
    f = -210.0 / PI * iH3 * iH * iH * t3;
    w = 21.0 / (2.0 * PI) * iH3 * t3 * t * (1.0 + 4.0 * s);
  }
};

template <> struct Kernel<PairSPHTabEOS::KERNEL_CUBIC> {
  // q = 2s; sigma = 8/(pi H^3); F = sigma 4/H^2 (-3 + 2.25 q) (q < 1), -sigma 3/H^2 (2 - q)^2 / q
  static inline void fw(double s, double iH, double &f, double &w)
  {
    // both pieces, then a select: no branch, so the caller's loop vectorises
    const double q = 2.0 * s;
    const double sigma = 8.0 / PI * iH * iH * iH;
    const double c = sigma * iH * iH;
    const double u = 2.0 - q;
    const double f_in = c * 4.0 * (-3.0 + 2.25 * q);
    const double w_in = sigma * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
    const double f_out = -c * 3.0 * u * u / q;
    const double w_out = sigma * 0.25 * u * u * u;
    const bool inner = q < 1.0;
    f = inner ? f_in : f_out;
    w = inner ? w_in : w_out;
  }
};

// W alone, from the one formula of each kernel (F is optimised away): the self terms W(0)
template <int KERNEL> inline double kernel_w_s(double s, double iH)
{
  double f, w;
  Kernel<KERNEL>::fw(s, iH, f, w);
  return w;
}

// Monaghan's (1992) Pi_ij of one pair, eps = 0.01 h^2: mu_ij = 0 for dv.dr >= 0, which adds exactly 0
// (the pair loop's pass 2 and the heating by term form it alike)
inline __attribute__((always_inline)) double monaghan_pi(double dvdr, double rsq, double hs, double eps, double csum,
                                                         double rhosum, double alpha, double beta)
{
  const double muij = hs * std::min(dvdr, 0.0) / (rsq + eps);
  return (-alpha * csum * muij + 2.0 * beta * muij * muij) / rhosum;
}

// pass 2 of the pair loop over n neighbour slots of one atom: F = (dW/dr)/r and W, and
// with av the Monaghan (1992) artificial viscosity term of approaching pairs (mu_ij = 0
// for dv.dr >= 0, which adds exactly 0).  Plain arrays and no branches: it vectorises.
// Always inlined: with 32 loop instances per kernel GCC stopped inlining it, and the call
// (its arguments re-read per chunk, the switches no longer constants) cost 5 % at 2 spacings.
template <int KERNEL>
inline __attribute__((always_inline)) void
kernel_block(int n, const double *__restrict rsq, const double *__restrict dvdr, const double *__restrict csum,
             const double *__restrict rhosum, double iH, double hs, bool av, double alpha, double beta,
             double *__restrict wfd, double *__restrict w, double *__restrict avterm)
{
  for (int k = 0; k < n; k++) Kernel<KERNEL>::fw(std::sqrt(rsq[k]) * iH, iH, wfd[k], w[k]);
  if (!av) {
    for (int k = 0; k < n; k++) avterm[k] = 0.0;
    return;
  }
  const double eps = 0.01 * hs * hs;
  for (int k = 0; k < n; k++) avterm[k] = monaghan_pi(dvdr[k], rsq[k], hs, eps, csum[k], rhosum[k], alpha, beta);
}
// call f(std::integral_constant<int, KERNEL>{}) for the run-time kernel: one switch for every
// pass compiled per kernel
template <typename Fn> inline void with_kernel(int kernel, Fn &&fn)
{
  switch (kernel) {
    case PairSPHTabEOS::KERNEL_LUCY:
      fn(std::integral_constant<int, PairSPHTabEOS::KERNEL_LUCY>{});
      break;
    case PairSPHTabEOS::KERNEL_WENDLAND:
      fn(std::integral_constant<int, PairSPHTabEOS::KERNEL_WENDLAND>{});
      break;
    default:
      fn(std::integral_constant<int, PairSPHTabEOS::KERNEL_CUBIC>{});
  }
}

// ownside: unit normals more than 90 degrees apart (a thin sheet's two faces, or two drops' facing
// surfaces); an unreliable normal is 0 and never opposed.  sheetfaces: opposed normals that also
// point at each other, d . (nh_j - nh_i) > 0 with d = x_i - x_j (the normals point into the liquid,
// so there is liquid between i and j: a sheet's faces; across a gap between two drops they point
// apart).  Both tests are symmetric in i and j.
inline bool opposed_normals(double **nhat, int i, int j)
{
  return nhat[i][0] * nhat[j][0] + nhat[i][1] * nhat[j][1] + nhat[i][2] * nhat[j][2] < 0.0;
}

inline bool facing_across_liquid(double **nhat, int i, int j, double dx, double dy, double dz)
{
  return dx * (nhat[j][0] - nhat[i][0]) + dy * (nhat[j][1] - nhat[i][1]) + dz * (nhat[j][2] - nhat[i][2]) > 0.0;
}

}    // namespace TabEOS

// a pair left out of the curvature and its Shepard average (tension_own_side: 0 none, 1 ownside, 2 sheetfaces);
// inline: it is called for every pair of two passes
inline bool PairSPHTabEOS::other_side(int i, int j, double dx, double dy, double dz) const
{
  if (tension_own_side == 0 || !TabEOS::opposed_normals(nhat, i, j)) return false;
  return tension_own_side == 1 || TabEOS::facing_across_liquid(nhat, i, j, dx, dy, dz);
}

/* ----------------------------------------------------------------------
   the pairs of the passes besides the pair loop (density re-initialisation, viscous stress, surface
   tension, XSPH, shifting), gathered once per evaluation: the positions do not change between the
   passes, so each pair's separation, distance and kernel values are computed once, not once a
   pass, and the passes walk a packed array with no cutoff test (a third of the listed neighbours
   fail it, at random).  The values are those each pass computed itself before (the same
   expressions, in the same neighbour-list order), so no result changes.
------------------------------------------------------------------------- */

// the two halves of a pair record, written once here for the kept records and the fallback alike
// (both must give the same bits): r_ij = x_i - x_j, returning |r_ij|^2; then |r_ij|, F and W
inline double PairSPHTabEOS::PairGeom::set_separation(const double *xi, const double *xj)
{
  dx = xi[0] - xj[0];
  dy = xi[1] - xj[1];
  dz = xi[2] - xj[2];
  return dx * dx + dy * dy + dz * dz;
}
template <int KERNEL> inline void PairSPHTabEOS::PairGeom::set_kernel(double rsq, double iH)
{
  r = std::sqrt(rsq);
  TabEOS::Kernel<KERNEL>::fw(r * iH, iH, F, W);
}

template <int KERNEL> void PairSPHTabEOS::build_pair_geometry()
{
  double **x = atom->x;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  std::size_t listed = 0;
  for (int ii = 0; ii < inum; ii++) listed += numneigh[ilist[ii]];
  if (pgeom.size() < listed + 1) pgeom.resize(listed + 1);
  pgeom_first.resize(inum + 1);
  PairGeom *pg = pgeom.data();
  std::size_t n = 0;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const double *cutsqi = cutsq[type[i]];
    const double *xi = x[i];
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    pgeom_first[ii] = static_cast<int>(n);
    for (int jj = 0; jj < jnum; jj++) {
      // every neighbour is written to slot n, which only those inside the cutoff keep (no branch)
      const int j = jlist[jj] & NEIGHMASK;
      PairGeom &g = pg[n];
      const double rsq = g.set_separation(xi, x[j]);
      g.r = rsq;    // |r|^2 until the kernel pass below
      g.j = j;
      g.to_j = (newton_pair || j < nlocal) ? 1 : 0;
      n += (rsq < cutsqi[type[j]]);
    }
  }
  pgeom_first[inum] = static_cast<int>(n);
  for (int ii = 0; ii < inum; ii++) {
    const double *inv_cuti = inv_cut[type[ilist[ii]]];
    for (int k = pgeom_first[ii]; k < pgeom_first[ii + 1]; k++) {
      PairGeom &g = pg[k];
      g.set_kernel<KERNEL>(g.r, inv_cuti[type[g.j]]);
    }
  }
  pgeom_valid = true;
}

// on_atom(i, itype) for each listed atom, false skips its pairs; on_pair(i, j, itype, jtype, g) for
// each of its pairs within the cutoff (g.to_j: j's share is accumulated here)
template <int KERNEL, typename PerAtom, typename PerPair> void PairSPHTabEOS::each_pair(PerAtom &&on_atom, PerPair &&on_pair)
{
  const int *type = atom->type;
  const int inum = list->inum;
  const int *ilist = list->ilist;
  if (!keeps_pair_records()) {
    // fewer than two passes a step (keeps_pair_records): each pair computed where it is used, nothing
    // kept, through the same set_separation and set_kernel as build_pair_geometry
    double **x = atom->x;
    const int nlocal = atom->nlocal;
    const int newton_pair = force->newton_pair;
    const int *numneigh = list->numneigh;
    int **firstneigh = list->firstneigh;
    for (int ii = 0; ii < inum; ii++) {
      const int i = ilist[ii];
      const int itype = type[i];
      if (!on_atom(i, itype)) continue;
      const int *jlist = firstneigh[i];
      for (int jj = 0; jj < numneigh[i]; jj++) {
        const int j = jlist[jj] & NEIGHMASK;
        const int jtype = type[j];
        PairGeom g;
        const double rsq = g.set_separation(x[i], x[j]);
        if (rsq >= cutsq[itype][jtype]) continue;
        g.set_kernel<KERNEL>(rsq, inv_cut[itype][jtype]);
        g.j = j;
        g.to_j = (newton_pair || j < nlocal) ? 1 : 0;
        on_pair(i, j, itype, jtype, g);
      }
    }
    return;
  }
  if (!pgeom_valid) build_pair_geometry<KERNEL>();
  const PairGeom *pg = pgeom.data();
  const int *first = pgeom_first.data();
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    if (!on_atom(i, itype)) continue;
    for (int k = first[ii]; k < first[ii + 1]; k++) {
      const PairGeom &g = pg[k];
      on_pair(i, g.j, itype, type[g.j], g);
    }
  }
}

}    // namespace LAMMPS_NS

#endif
