/* lammps-drops: pair style sph/tabeos, surface tension (CSF) (see pair_sph_tabeos.h, docs/equations.md)
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "pair_sph_tabeos_impl.h"

#include "comm.h"

using namespace LAMMPS_NS;
using namespace LAMMPS_NS::TabEOS;

/* ----------------------------------------------------------------------
   surface tension: the continuum surface force (Brackbill et al. 1992; Morris 2000)
   at a free surface, docs/equations.md "Surface tension"; three steps:
   normals (colour gradient, summed in the pair loop; reverse comm; unit normals, forward comm), curvature
   (first-order consistent divergence of the unit normals, reverse comm; with the layer model its
   Shepard average over the particles that have one, forward and reverse comm), force.
------------------------------------------------------------------------- */

void PairSPHTabEOS::surface_terms()
{
  with_kernel(kernel, [this](auto k) {
    if (tension_surface && depth_table.empty()) this->build_depth_table<decltype(k)::value>();
    if (tension_layer) this->surface_moments<decltype(k)::value>();
    this->surface_normals();
    if (tension_smooth) this->surface_smooth_normals<decltype(k)::value>();
    this->surface_curvature<decltype(k)::value>();
    if (tension_layer) this->surface_curvature_layer<decltype(k)::value>();
  });
  surface_force();
}

// the layer model's free-surface test: B_i = -sum_j V_j F_ij r_ij r_ij^T over all neighbours (into
// bmat, which the curvature then reuses), lambda_min(B_i) about 1 inside, about 0.5 at a free surface
template <int KERNEL> void PairSPHTabEOS::surface_moments()
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const PairEOS *pe = peos.data();
  for (int i = 0; i < nall; i++)
    for (int k = 0; k < 6; k++) bmat[i][k] = 0.0;
  if (tension_surface)
    for (int i = 0; i < nall; i++) colour[i] = 0.0;
  each_pair<KERNEL>([](int, int) { return true; },
            [&](int i, int j, int, int, const PairGeom &g) {
              const double F = g.F, W = g.W, dx = g.dx, dy = g.dy, dz = g.dz;
              const bool to_j = g.to_j;
              const double b[6] = {-F * dx * dx, -F * dx * dy, -F * dx * dz, -F * dy * dy, -F * dy * dz, -F * dz * dz};
              const double vj = pe[j].vol;
              for (int k = 0; k < 6; k++) bmat[i][k] += vj * b[k];
              if (tension_surface) colour[i] += vj * W;
              if (to_j) {
                const double vi = pe[i].vol;
                for (int k = 0; k < 6; k++) bmat[j][k] += vi * b[k];
                if (tension_surface) colour[j] += vi * W;
              }
            });
  comm_mode = REV_BFULL;
  if (force->newton_pair) comm->reverse_comm(this, tension_surface ? 7 : 6);
  if (tension_surface) {
    const int *type = atom->type;
    for (int i = 0; i < nlocal; i++) colour[i] += pe[i].vol * kernel_w_s<KERNEL>(0.0, inv_cut[type[i]][type[i]]);
  }
}

// phi(u), u = d/H = -1 .. 1 in 2 n + 1 steps of 1/n: the colour a point at depth d below a flat
// free surface has in the continuum, phi(u) = 1 - 2 pi int_u^1 w(s) s (s - u) ds for u >= 0 (w(s) =
// H^3 W(s H)), phi(-u) = 1 - phi(u); 6-point Gauss-Legendre over each kernel piece (exact), as the
// reference solver's half_space_colour_table
template <int KERNEL> void PairSPHTabEOS::build_depth_table()
{
  static const double gx[6] = {-0.9324695142031521, -0.6612093864662645, -0.2386191860831909,
                               0.2386191860831909,  0.6612093864662645,  0.9324695142031521};
  static const double gw[6] = {0.1713244923791704, 0.3607615730481386, 0.4679139345726910,
                               0.4679139345726910, 0.3607615730481386, 0.1713244923791704};
  const int n = DEPTH_TABLE_NODES;
  std::vector<double> half(n + 1);
  for (int k = 0; k <= n; k++) {
    const double u = k / static_cast<double>(n);
    double edges[3] = {u, 1.0, 1.0};
    int nedge = 2;
    if (KERNEL == KERNEL_CUBIC && u < 0.5) {    // the cubic spline's pieces meet at s = 1/2
      edges[1] = 0.5;
      nedge = 3;
    }
    double total = 0.0;
    for (int e = 0; e + 1 < nedge; e++) {
      const double a = edges[e], b = edges[e + 1];
      for (int q = 0; q < 6; q++) {
        const double s = 0.5 * (a + b) + 0.5 * (b - a) * gx[q];
        total += 0.5 * (b - a) * gw[q] * kernel_w_s<KERNEL>(s, 1.0) * s * (s - u);
      }
    }
    half[k] = 1.0 - 2.0 * PI * total;
  }
  depth_table.assign(2 * n + 1, 0.0);
  for (int k = 0; k < n; k++) depth_table[k] = 1.0 - half[n - k];
  for (int k = 0; k <= n; k++) depth_table[n + k] = half[k];
}

// d (um) with phi(d/H) = c: the first table node above c, then the line to the one below; +-H beyond
double PairSPHTabEOS::depth_from_colour(double c, double H) const
{
  const int last = static_cast<int>(depth_table.size()) - 1;
  const int n = last / 2;
  if (c <= depth_table[0]) return -H;
  if (c >= depth_table[last]) return H;
  int k = static_cast<int>(std::upper_bound(depth_table.begin(), depth_table.end(), c) - depth_table.begin());
  k = std::max(1, std::min(last, k));
  const double lo = depth_table[k - 1], hi = depth_table[k];
  const double t = std::max(0.0, std::min(1.0, (c - lo) / (hi > lo ? hi - lo : 1.0)));
  const double ulo = (k - 1 - n) / static_cast<double>(n), uhi = (k - n) / static_cast<double>(n);
  return (ulo + t * (uhi - ulo)) * H;
}

// the colour gradient n_i = sum_j V_j r_ij F_ij was summed by the pair loop (into cgrad,
// ghosts' shares included): gather it to the owners, unit normals where reliable (|n| h > 0.1),
// to the ghosts; with the layer model, each atom's weight as a curvature source (into curv_has):
// 1 where lambda_min(B_i) <= LAYER_SURFACE_LAMBDA (a free surface), 0 from LAYER_SURFACE_LAMBDA +
// LAYER_SURFACE_RAMP up (a disordered interior, whose colour gradient is noise)
void PairSPHTabEOS::surface_normals()
{
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  comm_mode = REV_NORMAL;
  if (force->newton_pair) comm->reverse_comm(this, 3);
  for (int i = 0; i < nlocal; i++) {
    const double mag = std::sqrt(cgrad[i][0] * cgrad[i][0] + cgrad[i][1] * cgrad[i][1] + cgrad[i][2] * cgrad[i][2]);
    const double h = hsmooth[type[i]][type[i]];
    const double inv = (mag * h > NORMAL_EPS) ? 1.0 / mag : 0.0;
    for (int k = 0; k < 3; k++) nhat[i][k] = cgrad[i][k] * inv;
    if (tension_layer) {
      // the weight of i as a curvature source: 1 at a free surface, 0 inside, continuous between
      const double t = std::max(0.0, std::min(1.0, (LAYER_SURFACE_LAMBDA + LAYER_SURFACE_RAMP - smallest_eigenvalue(bmat[i])) /
                                                        LAYER_SURFACE_RAMP));
      curv_has[i] = t * t * (3.0 - 2.0 * t);
    }
  }
  comm_mode = COMM_NHAT;
  comm->forward_comm(this, 3);
}

// smoothnormals: nh_i = m_i / |m_i| where i's own normal is reliable, m_i = sum_j V_j W_ij n_j over
// j = i and the neighbours whose unit normal is reliable and less than 90 degrees from nh_i (a
// sheet's other face is not averaged in); the raw normals of a disordered surface layer carry noise
// whose mean shrinks with depth, which biases the curvature upward (docs/equations.md).  The sums
// go into gmat's first three columns, which surface_curvature zeroes before its own use; the force
// keeps the raw colour gradient cgrad
template <int KERNEL> void PairSPHTabEOS::surface_smooth_normals()
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const PairEOS *pe = peos.data();
  comm_mode = COMM_CGRAD;
  comm->forward_comm(this, 3);
  for (int i = 0; i < nall; i++)
    for (int k = 0; k < 3; k++) gmat[i][k] = 0.0;
  each_pair<KERNEL>([](int, int) { return true; },
            [&](int i, int j, int, int, const PairGeom &g) {
              // same side: both reliable (an unreliable nhat is 0) and less than 90 degrees apart
              if (!(nhat[i][0] * nhat[j][0] + nhat[i][1] * nhat[j][1] + nhat[i][2] * nhat[j][2] > 0.0)) return;
              const double w = g.W;
              const double wj = pe[j].vol * w;
              for (int k = 0; k < 3; k++) gmat[i][k] += wj * cgrad[j][k];
              if (g.to_j) {
                const double wi = pe[i].vol * w;
                for (int k = 0; k < 3; k++) gmat[j][k] += wi * cgrad[i][k];
              }
            });
  comm_mode = REV_NSMOOTH;
  if (force->newton_pair) comm->reverse_comm(this, 3);
  const int *type = atom->type;
  for (int i = 0; i < nlocal; i++) {
    if (nhat[i][0] == 0.0 && nhat[i][1] == 0.0 && nhat[i][2] == 0.0) continue;    // not reliable: stays 0
    const int t = type[i];
    const double w0 = pe[i].vol * kernel_w_s<KERNEL>(0.0, inv_cut[t][t]);
    double m[3];
    for (int k = 0; k < 3; k++) m[k] = gmat[i][k] + w0 * cgrad[i][k];
    const double mag = std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
    if (mag > 0.0)
      for (int k = 0; k < 3; k++) nhat[i][k] = m[k] / mag;
  }
  comm_mode = COMM_NHAT;
  comm->forward_comm(this, 3);
}

template <int KERNEL> void PairSPHTabEOS::surface_curvature()
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const int newton_pair = force->newton_pair;
  const PairEOS *pe = peos.data();
  auto reliable = [&](int k) { return !(nhat[k][0] == 0.0 && nhat[k][1] == 0.0 && nhat[k][2] == 0.0); };

  for (int i = 0; i < nall; i++) {
    for (int k = 0; k < 6; k++) bmat[i][k] = 0.0;
    for (int k = 0; k < 9; k++) gmat[i][k] = 0.0;
  }
  each_pair<KERNEL>([&](int i, int) { return reliable(i); },
            [&](int i, int j, int, int, const PairGeom &pg) {
              if (!reliable(j)) return;
              if (other_side(i, j, pg.dx, pg.dy, pg.dz)) return;
              const double d[3] = {pg.dx, pg.dy, pg.dz};
              const double F = pg.F;
              const bool to_j = pg.to_j;
              const double dn[3] = {nhat[j][0] - nhat[i][0], nhat[j][1] - nhat[i][1], nhat[j][2] - nhat[i][2]};
              // both ends: B += V_other (-F) r r^T, G += V_other F r (nh_j - nh_i)^T
              const double b[6] = {-F * d[0] * d[0], -F * d[0] * d[1], -F * d[0] * d[2],
                                   -F * d[1] * d[1], -F * d[1] * d[2], -F * d[2] * d[2]};
              double g[9];
              for (int a = 0; a < 3; a++)
                for (int c = 0; c < 3; c++) g[3 * a + c] = F * d[a] * dn[c];
              const double vj = pe[j].vol;
              for (int k = 0; k < 6; k++) bmat[i][k] += vj * b[k];
              for (int k = 0; k < 9; k++) gmat[i][k] += vj * g[k];
              if (to_j) {
                const double vi = pe[i].vol;
                for (int k = 0; k < 6; k++) bmat[j][k] += vi * b[k];
                for (int k = 0; k < 9; k++) gmat[j][k] += vi * g[k];
              }
            });
  comm_mode = REV_CURV;
  if (newton_pair) comm->reverse_comm(this, 15);
  const int *type = atom->type;
  for (int i = 0; i < nlocal; i++) {
    curv[i] = 0.0;
    const double source = tension_layer ? curv_has[i] : 1.0;    // the free-surface weight (surface_normals)
    curv_has[i] = 0.0;
    if (!reliable(i)) continue;
    const SymAdjugate a = sym_adjugate(bmat[i]);    // B: xx xy xz yy yz zz
    const double c00 = a.c00, c01 = a.c01, c02 = a.c02, c11 = a.c11, c12 = a.c12, c22 = a.c22;
    const double det = a.det, tr = a.tr;
    // neighbours that do not span 3-D well (a sheet, a filament, a lone particle) give no
    // curvature: det/tr^3 is 1/27 for an isotropic neighbourhood, about 1e-2 at a flat surface
    if (!(std::fabs(det) > CURV_MIN_DET * tr * tr * tr)) continue;
    // div = tr(B^-1 G) = sum_ab Binv_ab G_ba, Binv = adj(B) / det (symmetric)
    const double *G = gmat[i];
    const double div = (c00 * G[0] + c11 * G[4] + c22 * G[8] + c01 * (G[1] + G[3]) +
                        c02 * (G[2] + G[6]) + c12 * (G[5] + G[7])) / det;
    double kappa = -div;
    if (tension_surface) {
      // referred to the surface a depth d further out (docs/equations.md): J = B^-1 G ~ grad nh,
      // S = -sym(J), T = P S P on the tangent plane (P = 1 - nh nh^T): K = ((tr T)^2 - tr T^2) / 2,
      // kappa_s = (kappa + 2 K d) / max(0.5, 1 + kappa d + K d^2)
      const double Bi[3][3] = {{c00, c01, c02}, {c01, c11, c12}, {c02, c12, c22}};
      double J[3][3];
      for (int p = 0; p < 3; p++)
        for (int q = 0; q < 3; q++)
          J[p][q] = (Bi[p][0] * G[q] + Bi[p][1] * G[3 + q] + Bi[p][2] * G[6 + q]) / det;
      const double *nh = nhat[i];
      double S[3][3], P[3][3], PS[3][3], T[3][3];
      for (int p = 0; p < 3; p++)
        for (int q = 0; q < 3; q++) {
          S[p][q] = -0.5 * (J[p][q] + J[q][p]);
          P[p][q] = (p == q ? 1.0 : 0.0) - nh[p] * nh[q];
        }
      for (int p = 0; p < 3; p++)
        for (int q = 0; q < 3; q++) PS[p][q] = P[p][0] * S[0][q] + P[p][1] * S[1][q] + P[p][2] * S[2][q];
      for (int p = 0; p < 3; p++)
        for (int q = 0; q < 3; q++) T[p][q] = PS[p][0] * P[0][q] + PS[p][1] * P[1][q] + PS[p][2] * P[2][q];
      const double trT = T[0][0] + T[1][1] + T[2][2];
      double trT2 = 0.0;
      for (int p = 0; p < 3; p++)
        for (int q = 0; q < 3; q++) trT2 += T[p][q] * T[q][p];
      const double K = 0.5 * (trT * trT - trT2);
      const double d = depth_from_colour(colour[i], cut[type[i]][type[i]]);
      kappa = (kappa + 2.0 * K * d) / std::max(0.5, 1.0 + kappa * d + K * d * d);
    }
    // no curvature sharper than a sphere of radius h: what the kernel cannot resolve is noise
    const double kmax = 2.0 / hsmooth[type[i]][type[i]];
    curv[i] = std::max(-kmax, std::min(kmax, kappa));
    curv_has[i] = source;
  }
}

// the layer model: kbar_i = sum_j V_j W_ij K_j kappa_j / sum_j V_j W_ij K_j over j = i and its
// neighbours, K_j = curv_has (the free-surface weight where kappa_j was computed, else 0; kbar_i = 0
// where all are 0); then curv = kbar
template <int KERNEL> void PairSPHTabEOS::surface_curvature_layer()
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const PairEOS *pe = peos.data();
  comm_mode = COMM_CURV;
  comm->forward_comm(this, 2);
  for (int i = 0; i < nall; i++) kbar_sum[i][0] = kbar_sum[i][1] = 0.0;
  each_pair<KERNEL>([&](int, int) { return true; },
            [&](int i, int j, int, int, const PairGeom &g) {
              // ownside, sheetfaces: a thin sheet's two faces do not share their curvature
              if (other_side(i, j, g.dx, g.dy, g.dz)) return;
              const double w = g.W;
              const bool to_j = g.to_j;
              const double wj = pe[j].vol * w * curv_has[j];
              kbar_sum[i][0] += wj * curv[j];
              kbar_sum[i][1] += wj;
              if (to_j) {
                const double wi = pe[i].vol * w * curv_has[i];
                kbar_sum[j][0] += wi * curv[i];
                kbar_sum[j][1] += wi;
              }
            });
  comm_mode = REV_KBAR;
  if (force->newton_pair) comm->reverse_comm(this, 2);
  const int *type = atom->type;
  for (int i = 0; i < nlocal; i++) {
    const int t = type[i];
    const double w0 = pe[i].vol * kernel_w_s<KERNEL>(0.0, inv_cut[t][t]) * curv_has[i];
    const double num = kbar_sum[i][0] + w0 * curv[i];
    const double den = kbar_sum[i][1] + w0;
    curv[i] = (den > 0.0) ? num / den : 0.0;
  }
}

// the force lambda sigma V_i kappa_i n_i.  Its sum over all atoms is not zero (sum_i V_i kappa_i n_i
// vanishes only where kappa is uniform), nor its torque: with tension_conserve >= 1 the net force F
// is taken off again, from each atom in proportion to its share s_i = V_i |n_i| of the surface; with
// tension_conserve = 2 also the net torque T about the share-weighted centroid c, as the rigid
// rotation field s_i w x (x_i - c) with I w = T, I = sum_i s_i (|x_i - c|^2 1 - (x_i - c)(x_i - c)^T);
// the total momentum (and angular momentum) is then conserved to round-off
void PairSPHTabEOS::surface_force()
{
  double **f = atom->f;
  double **x = atom->x;
  const int nlocal = atom->nlocal;
  const double k = FREE_SURFACE_FACTOR * tension_sigma;
  double net[3] = {0.0, 0.0, 0.0}, omega[3] = {0.0, 0.0, 0.0}, c[3] = {0.0, 0.0, 0.0};
  if (tension_conserve) {
    // sums: F (3), W = sum s (1), sum s x (3), sum x cross f (3), sum s |x|^2 (1), sum s x x^T (6: xx xy xz yy yz zz)
    double local[17] = {0.0}, all[17];
    for (int i = 0; i < nlocal; i++) {
      const double a = k * peos[i].vol * curv[i];
      const double fs[3] = {a * cgrad[i][0], a * cgrad[i][1], a * cgrad[i][2]};
      const double s = peos[i].vol * std::sqrt(cgrad[i][0] * cgrad[i][0] + cgrad[i][1] * cgrad[i][1] + cgrad[i][2] * cgrad[i][2]);
      const double *xi = x[i];
      for (int d = 0; d < 3; d++) local[d] += fs[d];
      local[3] += s;
      for (int d = 0; d < 3; d++) local[4 + d] += s * xi[d];
      local[7] += xi[1] * fs[2] - xi[2] * fs[1];
      local[8] += xi[2] * fs[0] - xi[0] * fs[2];
      local[9] += xi[0] * fs[1] - xi[1] * fs[0];
      local[10] += s * (xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2]);
      local[11] += s * xi[0] * xi[0];
      local[12] += s * xi[0] * xi[1];
      local[13] += s * xi[0] * xi[2];
      local[14] += s * xi[1] * xi[1];
      local[15] += s * xi[1] * xi[2];
      local[16] += s * xi[2] * xi[2];
    }
    MPI_Allreduce(local, all, 17, MPI_DOUBLE, MPI_SUM, world);
    const double W = all[3];
    if (W > 0.0) {
      for (int d = 0; d < 3; d++) {
        net[d] = all[d] / W;
        c[d] = all[4 + d] / W;
      }
      if (tension_conserve == 2) {
        // torque about c of the forces less their mean share (which has none about c)
        const double T[3] = {all[7] - (c[1] * all[2] - c[2] * all[1]), all[8] - (c[2] * all[0] - c[0] * all[2]),
                             all[9] - (c[0] * all[1] - c[1] * all[0])};
        const double q = all[10] - W * (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
        // I = q 1 - (sum s x x^T - W c c^T), packed xx xy xz yy yz zz
        const double I[6] = {q - (all[11] - W * c[0] * c[0]), -(all[12] - W * c[0] * c[1]), -(all[13] - W * c[0] * c[2]),
                             q - (all[14] - W * c[1] * c[1]), -(all[15] - W * c[1] * c[2]), q - (all[16] - W * c[2] * c[2])};
        const SymAdjugate a = sym_adjugate(I);
        if (a.det > 1e-12 * a.tr * a.tr * a.tr) {
          omega[0] = (a.c00 * T[0] + a.c01 * T[1] + a.c02 * T[2]) / a.det;
          omega[1] = (a.c01 * T[0] + a.c11 * T[1] + a.c12 * T[2]) / a.det;
          omega[2] = (a.c02 * T[0] + a.c12 * T[1] + a.c22 * T[2]) / a.det;
        }
      }
    }
  }
  double energy = 0.0;
  for (int i = 0; i < nlocal; i++) {
    const double mag = std::sqrt(cgrad[i][0] * cgrad[i][0] + cgrad[i][1] * cgrad[i][1] + cgrad[i][2] * cgrad[i][2]);
    const double a = k * peos[i].vol * curv[i];
    const double share = peos[i].vol * mag;
    const double r[3] = {x[i][0] - c[0], x[i][1] - c[1], x[i][2] - c[2]};
    const double rot[3] = {omega[1] * r[2] - omega[2] * r[1], omega[2] * r[0] - omega[0] * r[2], omega[0] * r[1] - omega[1] * r[0]};
    for (int d = 0; d < 3; d++) f[i][d] += a * cgrad[i][d] - share * (net[d] + rot[d]);
    const double e = k * share;
    energy += e;    // the surface energy sigma A, A = lambda sum_i V_i |n_i|
    if (eflag_atom) eatom[i] += e;
  }
  if (eflag_global) eng_vdwl += energy;
}
