/* lammps-drops: pair style sph/tabeos (see pair_sph_tabeos.h, docs/equations.md)
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "pair_sph_tabeos.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

using namespace LAMMPS_NS;

namespace {
// forward: SETUP (rho, esph, vest), RHO, NHAT (unit normals); reverse: DENSITY (the two
// re-initialisation sums), NORMAL (colour gradient), CURV (B and G of the curvature)
enum { COMM_SETUP = 0, COMM_RHO = 1, COMM_NHAT = 2, REV_DENSITY = 3, REV_NORMAL = 4, REV_CURV = 5 };
constexpr double NORMAL_EPS = 0.1;           // normals with |n| h below this are not used
constexpr double FREE_SURFACE_FACTOR = 2.0;  // lambda: the liquid holds half the smoothed interface
constexpr double CURV_MIN_DET = 1e-3;        // det(B) / tr(B)^3 below this: no curvature
constexpr double PI = 3.14159265358979323846;
constexpr int NCOEF = 12;    // 3 functions x 4 cubic coefficients per table interval
}    // namespace

/* ---------------------------------------------------------------------- */

PairSPHTabEOS::PairSPHTabEOS(LAMMPS *lmp) : Pair(lmp)
{
  if ((atom->esph_flag != 1) || (atom->rho_flag != 1) || (atom->vest_flag != 1))
    error->all(FLERR,
               "Pair sph/tabeos requires atom attributes energy, density and velocity "
               "estimates, as in atom_style sph");
  if (domain->dimension != 3) error->all(FLERR, "Pair sph/tabeos supports 3d only");

  restartinfo = 0;    // the deck re-issues pair_style and pair_coeff after read_restart
  single_enable = 0;
  comm_forward = 5;
  comm_reverse = 15;

  kernel = KERNEL_CUBIC;
  alpha = beta = 0.0;
  mu_visc = 0.0;
  csound_local = 1;
  csound_const = 0.0;
  astress_eps = 0.0;
  astress_n = 4.0;
  astress_dp = 0.0;
  delta_coeff = 0.0;
  tension_sigma = 0.0;
  reinit_every = 0;
  reinit_shepard = 0;
  store_state = 0;
  resume_pending = 0;
  courant_max = courant_dx = 0.0;
  for (int &k : state_index) k = -1;

  cut = hsmooth = inv_wdp = inv_cut = delta_pre = nullptr;
  ntab = 0;
  rho_lo = rho_hi = drho_tab = inv_drho_tab = 0.0;
  rho_ref = c_ref = 0.0;

  nmax = 0;
  pressure = rho_sum = vol_sum = curv = nullptr;
  cgrad = nhat = bmat = gmat = nullptr;
  comm_mode = COMM_SETUP;
}

PairSPHTabEOS::~PairSPHTabEOS()
{
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(cut);
    memory->destroy(hsmooth);
    memory->destroy(inv_wdp);
    memory->destroy(inv_cut);
    memory->destroy(delta_pre);
  }
  memory->destroy(pressure);
  memory->destroy(rho_sum);
  memory->destroy(vol_sum);
  memory->destroy(cgrad);
  memory->destroy(nhat);
  memory->destroy(bmat);
  memory->destroy(gmat);
  memory->destroy(curv);
}

/* ----------------------------------------------------------------------
   kernel W and F = (1/r) dW/dr together, for a kernel known at compile time;
   iH = 1/H, s = r/H < 1 (the caller checked r < H)
------------------------------------------------------------------------- */

namespace {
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

// F or W alone, from the one formula of each kernel (the unused other is optimised away)
template <int KERNEL> inline double kernel_f(double s, double iH)
{
  double f, w;
  Kernel<KERNEL>::fw(s, iH, f, w);
  return f;
}
template <int KERNEL> inline double kernel_w_s(double s, double iH)
{
  double f, w;
  Kernel<KERNEL>::fw(s, iH, f, w);
  return w;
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
  for (int k = 0; k < n; k++) {
    const double muij = hs * std::min(dvdr[k], 0.0) / (rsq[k] + eps);
    avterm[k] = (-alpha * csum[k] * muij + 2.0 * beta * muij * muij) / rhosum[k];
  }
}
}    // namespace

/* ----------------------------------------------------------------------
   kernels; H is the support radius (the LAMMPS cutoff), s = r/H.
   (the loops call Kernel<>::fw, kernel_f and kernel_w_s directly; F = (dW/dr)/r is finite at r = 0)
------------------------------------------------------------------------- */

double PairSPHTabEOS::smoothing_length(double H) const
{
  // cubic B-spline and Wendland C2 have support 2h; LAMMPS's SPH package
  // calls the Lucy kernel's support itself h, and so do we.
  return (kernel == KERNEL_LUCY) ? H : 0.5 * H;
}

double PairSPHTabEOS::kernel_w(double r, double H) const
{
  const double iH = 1.0 / H;
  const double s = r * iH;
  if (s >= 1.0) return 0.0;
  switch (kernel) {
    case KERNEL_LUCY:
      return kernel_w_s<KERNEL_LUCY>(s, iH);
    case KERNEL_WENDLAND:
      return kernel_w_s<KERNEL_WENDLAND>(s, iH);
    default:
      return kernel_w_s<KERNEL_CUBIC>(s, iH);
  }
}

/* ---------------------------------------------------------------------- */

void PairSPHTabEOS::grow_peratom()
{
  if (atom->nmax <= nmax) return;
  nmax = atom->nmax;
  patom.resize(nmax);
  peos.resize(nmax);
  pacc.resize(nmax);
  memory->destroy(pressure);
  memory->destroy(rho_sum);
  memory->destroy(vol_sum);
  memory->create(pressure, nmax, "sph/tabeos:pressure");
  memory->create(rho_sum, nmax, "sph/tabeos:rho_sum");
  memory->create(vol_sum, nmax, "sph/tabeos:vol_sum");
  if (tension_sigma > 0.0) {
    memory->destroy(cgrad);
    memory->destroy(nhat);
    memory->destroy(bmat);
    memory->destroy(gmat);
    memory->destroy(curv);
    memory->create(cgrad, nmax, 3, "sph/tabeos:cgrad");
    memory->create(nhat, nmax, 3, "sph/tabeos:nhat");
    memory->create(bmat, nmax, 6, "sph/tabeos:bmat");
    memory->create(gmat, nmax, 9, "sph/tabeos:gmat");
    memory->create(curv, nmax, "sph/tabeos:curv");
  }
}

/* ----------------------------------------------------------------------
   table values at rho (caller checks the range): direct index, cubic Hermite; both
   inlined into the per-atom EOS pass (GCC had kept them calls; inlined, the pass fell from
   3.8 to 3.1 % of the samples at 2 spacings)
------------------------------------------------------------------------- */

inline __attribute__((always_inline)) PairSPHTabEOS::TableValues PairSPHTabEOS::lookup(double rho) const
{
  int k = static_cast<int>((rho - rho_lo) * inv_drho_tab);
  if (k > ntab - 2) k = ntab - 2;
  const double t = (rho - rho_lo) * inv_drho_tab - k;
  const double *a = coef.data() + NCOEF * k;
  TableValues v;
  v.pref = a[0] + t * (a[1] + t * (a[2] + t * a[3]));
  v.dpref = (a[1] + t * (2.0 * a[2] + 3.0 * t * a[3])) * inv_drho_tab;
  v.gam = a[4] + t * (a[5] + t * (a[6] + t * a[7]));
  v.dgam = (a[5] + t * (2.0 * a[6] + 3.0 * t * a[7])) * inv_drho_tab;
  v.eref = a[8] + t * (a[9] + t * (a[10] + t * a[11]));
  v.deref = (a[9] + t * (2.0 * a[10] + 3.0 * t * a[11])) * inv_drho_tab;
  return v;
}

// c^2 = dP/drho at constant entropy = (dP/drho)_e + (P/rho^2) (dP/de)_rho
inline __attribute__((always_inline)) double PairSPHTabEOS::sound_speed_sq(const TableValues &v, double rho,
                                                                           double e, double p)
{
  const double de = e - v.eref;
  return v.dpref + (v.gam + rho * v.dgam) * de - v.gam * rho * v.deref + p * v.gam / rho;
}

/* ----------------------------------------------------------------------
   EOS for owned and ghost atoms: P_i, c_i, P_i/rho_i^2 and the artificial
   stress R_i, once per atom per step (hoisted out of the pair loop), written with
   the position and velocity into the pair loop's records (one pass over the atoms).
------------------------------------------------------------------------- */

void PairSPHTabEOS::eos_peratom(int nall)
{
  double *const *x = atom->x;
  double *const *vest = atom->vest;
  const double *rho = atom->rho;
  const double *esph = atom->esph;
  const double *mass = atom->mass;
  const double *rmass = atom->rmass;
  const int *type = atom->type;
  const tagint *tag = atom->tag;
  const int use_rmass = atom->rmass_flag;
  for (int i = 0; i < nall; i++) {
    const double rh = rho[i];
    if (!(rh >= rho_lo && rh <= rho_hi))
      error->one(FLERR,
                 "sph/tabeos: atom {} has density {} (pg/um^3) outside the EOS table range "
                 "[{}, {}] of {} at step {} (t = {:.6g} us): {}",
                 tag[i], rh, rho_lo, rho_hi, table_file, update->ntimestep, update->atime +
                 (update->ntimestep - update->atimestep) * update->dt,
                 std::isfinite(rh) ? "the run is unstable (lower numerics.cfl) or the table too narrow "
                                     "(widen numerics.table_rho_min/table_rho_max)"
                                   : "the run blew up (non-finite values); lower numerics.cfl");
    const TableValues v = lookup(rh);
    const double m = use_rmass ? rmass[i] : mass[type[i]];
    const double e = esph[i] / m;    // specific internal energy (um^2/us^2)
    const double p = v.pref + v.gam * rh * (e - v.eref);
    const double c2 = sound_speed_sq(v, rh, e, p);
    if (!(c2 > 0.0))
      error->one(FLERR,
                 "sph/tabeos: atom {} has c^2 = {} <= 0 (rho = {} pg/um^3, e = {} um^2/us^2) at step {}; "
                 "the EOS is not stable there{}",
                 tag[i], c2, rh, e, update->ntimestep,
                 std::isfinite(e) ? "" : " (non-finite energy: the run blew up; lower numerics.cfl)");
    pressure[i] = p;
    PairAtom &a = patom[i];    // the pair loop's records
    a.x = x[i][0];
    a.y = x[i][1];
    a.z = x[i][2];
    a.vx = vest[i][0];
    a.vy = vest[i][1];
    a.vz = vest[i][2];
    a.rho = rh;
    a.c = csound_local ? std::sqrt(c2) : csound_const;
    PairEOS &b = peos[i];
    b.m = m;
    b.vol = m / rh;
    b.pr = p / (rh * rh);
    b.R = (p < 0.0) ? -astress_eps * p / (rh * rh) : 0.0;
  }
}

/* ----------------------------------------------------------------------
   the neighbour loop of the passes before the pair loop (density summation, surface
   normals and curvature): on_atom(i, itype) for each listed atom, false skips its pairs;
   on_pair(i, j, itype, jtype, dx, dy, dz, rsq, to_j) for each pair within the cutoff, to_j
   when j's share is accumulated here (newton on, or j owned)
------------------------------------------------------------------------- */

template <typename PerAtom, typename PerPair> void PairSPHTabEOS::each_pair(PerAtom &&on_atom, PerPair &&on_pair)
{
  double **x = atom->x;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    if (!on_atom(i, itype)) continue;
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const int jtype = type[j];
      const double dx = x[i][0] - x[j][0];
      const double dy = x[i][1] - x[j][1];
      const double dz = x[i][2] - x[j][2];
      const double rsq = dx * dx + dy * dy + dz * dz;
      if (rsq >= cutsq[itype][jtype]) continue;
      on_pair(i, j, itype, jtype, dx, dy, dz, rsq, newton_pair || j < nlocal);
    }
  }
}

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

/* ---------------------------------------------------------------------- */

void PairSPHTabEOS::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  grow_peratom();

  // fix sph copies v into vest for owned atoms at setup, after the ghosts were
  // sent: refresh ghost rho, esph and vest so ranks see the same state.
  if (update->setupflag) {
    comm_mode = COMM_SETUP;
    comm->forward_comm(this, 5);
  }
  if (reinit_every > 0 && !update->setupflag && update->ntimestep % reinit_every == 0)
    reinit_density();

  // a resumed run: evaluate the state the interrupted run evaluated at this step (its
  // vest, and rho and esph at the half step), so that f, drho and desph are those it had
  std::vector<double> saved;
  const bool resuming = update->setupflag && resume_pending;
  if (resuming) swap_in_stored_state(atom->nlocal + atom->nghost, saved);
  if (store_state) store_evaluated_state();

  const int nall = atom->nlocal + atom->nghost;
  const bool one_type = (atom->ntypes == 1);    // type-pair constants are loop constants
  eos_peratom(nall);
  if (courant_max > 0.0) check_courant(atom->nlocal);

  // one-type runs take the loop compiled for their set of terms; the others the loop that
  // tests each term's switch at run time
  const int feat = one_type ? features() : FEAT_RUNTIME;
  switch (kernel) {
    // with surface tension the pair loop also sums the colour gradient (the normals' pass)
    case KERNEL_LUCY:
      run_pair_loop<KERNEL_LUCY>(feat);
      if (tension_sigma > 0.0) surface_geometry<KERNEL_LUCY>();
      break;
    case KERNEL_WENDLAND:
      run_pair_loop<KERNEL_WENDLAND>(feat);
      if (tension_sigma > 0.0) surface_geometry<KERNEL_WENDLAND>();
      break;
    default:
      run_pair_loop<KERNEL_CUBIC>(feat);
      if (tension_sigma > 0.0) surface_geometry<KERNEL_CUBIC>();
  }
  if (tension_sigma > 0.0) surface_force();

  if (vflag_fdotr) virial_fdotr_compute();

  if (resuming) {
    // back to the state at the end of the step (vest is set anew by fix sph each step)
    const int nall = atom->nlocal + atom->nghost;
    for (int i = 0; i < nall; i++) {
      atom->rho[i] = saved[2 * i];
      atom->esph[i] = saved[2 * i + 1];
    }
    resume_pending = 0;
  }
}


/* ----------------------------------------------------------------------
   surface tension: the continuum surface force (Brackbill et al. 1992; Morris 2000)
   at a free surface, docs/equations.md "Surface tension"; three steps:
   normals (colour gradient, summed in the pair loop; reverse comm; unit normals, forward comm), curvature
   (first-order consistent divergence of the unit normals, reverse comm), force.
------------------------------------------------------------------------- */

template <int KERNEL> void PairSPHTabEOS::surface_geometry()
{
  surface_normals();
  surface_curvature<KERNEL>();
}

// the colour gradient n_i = sum_j V_j r_ij F_ij was summed by the pair loop (into cgrad,
// ghosts' shares included): gather it to the owners, unit normals where reliable, to the ghosts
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
  each_pair([&](int i, int) { return reliable(i); },
            [&](int i, int j, int itype, int jtype, double dx, double dy, double dz, double rsq, bool to_j) {
              if (!reliable(j)) return;
              const double d[3] = {dx, dy, dz};
              const double iH = inv_cut[itype][jtype];
              const double F = kernel_f<KERNEL>(std::sqrt(rsq) * iH, iH);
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
    if (!reliable(i)) continue;
    const double *B = bmat[i];    // xx xy xz yy yz zz
    const double c00 = B[3] * B[5] - B[4] * B[4];
    const double c01 = B[2] * B[4] - B[1] * B[5];
    const double c02 = B[1] * B[4] - B[2] * B[3];
    const double c11 = B[0] * B[5] - B[2] * B[2];
    const double c12 = B[1] * B[2] - B[0] * B[4];
    const double c22 = B[0] * B[3] - B[1] * B[1];
    const double det = B[0] * c00 + B[1] * c01 + B[2] * c02;
    const double tr = B[0] + B[3] + B[5];
    // neighbours that do not span 3-D well (a sheet, a filament, a lone particle) give no
    // curvature: det/tr^3 is 1/27 for an isotropic neighbourhood, about 1e-2 at a flat surface
    if (!(std::fabs(det) > CURV_MIN_DET * tr * tr * tr)) continue;
    // div = tr(B^-1 G) = sum_ab Binv_ab G_ba, Binv = adj(B) / det (symmetric)
    const double *G = gmat[i];
    const double div = (c00 * G[0] + c11 * G[4] + c22 * G[8] + c01 * (G[1] + G[3]) +
                        c02 * (G[2] + G[6]) + c12 * (G[5] + G[7])) / det;
    // no curvature sharper than a sphere of radius h: what the kernel cannot resolve is noise
    const double kmax = 2.0 / hsmooth[type[i]][type[i]];
    curv[i] = std::max(-kmax, std::min(kmax, -div));
  }
}

void PairSPHTabEOS::surface_force()
{
  double **f = atom->f;
  const int nlocal = atom->nlocal;
  const double k = FREE_SURFACE_FACTOR * tension_sigma;
  double energy = 0.0;
  for (int i = 0; i < nlocal; i++) {
    const double a = k * peos[i].vol * curv[i];
    f[i][0] += a * cgrad[i][0];
    f[i][1] += a * cgrad[i][1];
    f[i][2] += a * cgrad[i][2];
    const double e = k * peos[i].vol * std::sqrt(cgrad[i][0] * cgrad[i][0] + cgrad[i][1] * cgrad[i][1] + cgrad[i][2] * cgrad[i][2]);
    energy += e;    // the surface energy sigma A, A = lambda sum_i V_i |n_i|
    if (eflag_atom) eatom[i] += e;
  }
  if (eflag_global) eng_vdwl += energy;
}

/* ----------------------------------------------------------------------
   which terms the pair loop computes, as FEAT_* bits; FEAT_RUNTIME where the loop
   compiled for that set does not exist (artificial stress with n != 4)
------------------------------------------------------------------------- */

int PairSPHTabEOS::features() const
{
  if (astress_eps != 0.0 && astress_n != 4.0) return FEAT_RUNTIME;
  return ((alpha != 0.0 || beta != 0.0) ? FEAT_AV : 0) | ((astress_eps != 0.0) ? FEAT_ASTRESS4 : 0) |
         ((delta_coeff != 0.0) ? FEAT_DELTA : 0) | ((mu_visc != 0.0) ? FEAT_MORRIS : 0) |
         ((tension_sigma > 0.0) ? FEAT_COLOUR : 0);
}

// the one-type pair loops of one kernel, indexed by their FEAT_* bits
template <int KERNEL, std::size_t... F>
constexpr std::array<void (PairSPHTabEOS::*)(), sizeof...(F)> PairSPHTabEOS::pair_loop_table(std::index_sequence<F...>)
{
  return {&PairSPHTabEOS::pair_loop<KERNEL, true, static_cast<int>(F)>...};
}

template <int KERNEL> void PairSPHTabEOS::run_pair_loop(int feat)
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
  const bool do_morris = RT ? (mu_visc != 0.0) : (FEAT & FEAT_MORRIS) != 0;
  const bool do_astress = RT ? (astress_eps != 0.0) : (FEAT & FEAT_ASTRESS4) != 0;
  const bool do_delta = RT ? (delta_coeff != 0.0) : (FEAT & FEAT_DELTA) != 0;
  const bool do_colour = RT ? (tension_sigma > 0.0) : (FEAT & FEAT_COLOUR) != 0;    // CSF colour gradient
  const double two_mu = 2.0 * mu_visc;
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

/* ----------------------------------------------------------------------
   Courant number dt (c_i + |v_i|) / dx over all atoms; above courant_max the explicit
   integration is unstable: stop, naming the atom, rather than produce garbage.
------------------------------------------------------------------------- */

void PairSPHTabEOS::check_courant(int nlocal)
{
  struct {
    double value;
    int rank;
  } mine = {0.0, comm->me}, all;
  int worst = -1;
  double **v = atom->v;
  for (int i = 0; i < nlocal; i++) {
    const double s = patom[i].c + std::sqrt(v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2]);
    if (!(s <= mine.value)) {    // also catches NaN
      mine.value = std::isfinite(s) ? s : HUGE_VAL;
      worst = i;
    }
  }
  mine.value *= update->dt / courant_dx;
  MPI_Allreduce(&mine, &all, 1, MPI_DOUBLE_INT, MPI_MAXLOC, world);
  if (all.value > courant_max) {
    if (comm->me == all.rank)
      error->one(FLERR,
                 "sph/tabeos: Courant number {:.4g} > {} at atom {} (|v| = {:.5g} m/s, c = {:.5g} m/s) "
                 "at step {}: the time step is no longer stable; lower numerics.cfl or set numerics.dt_us",
                 all.value, courant_max, atom->tag[worst],
                 std::sqrt(v[worst][0] * v[worst][0] + v[worst][1] * v[worst][1] + v[worst][2] * v[worst][2]),
                 patom[worst].c, update->ntimestep);
    error->all(FLERR, "sph/tabeos: Courant number {:.4g} > {}: the time step is no longer stable",
               all.value, courant_max);
  }
}

/* ----------------------------------------------------------------------
   the evaluated state, kept in fix property/atom d_tabeos_* (saved in restart files)
------------------------------------------------------------------------- */

void PairSPHTabEOS::find_state()
{
  static const char *names[5] = {"tabeos_vx", "tabeos_vy", "tabeos_vz", "tabeos_rho", "tabeos_esph"};
  for (int k = 0; k < 5; k++) {
    int flag = -1, cols = -1;
    state_index[k] = atom->find_custom(names[k], flag, cols);
    if (state_index[k] < 0 || flag != 1 || cols != 0)
      error->all(FLERR,
                 "pair_style sph/tabeos store/resume needs 'fix ID all property/atom d_tabeos_vx "
                 "d_tabeos_vy d_tabeos_vz d_tabeos_rho d_tabeos_esph ghost yes' (missing d_{})",
                 names[k]);
  }
}

void PairSPHTabEOS::store_evaluated_state()
{
  const int nlocal = atom->nlocal;
  double **vest = atom->vest;
  double *const *dv = atom->dvector;
  for (int i = 0; i < nlocal; i++) {
    dv[state_index[0]][i] = vest[i][0];
    dv[state_index[1]][i] = vest[i][1];
    dv[state_index[2]][i] = vest[i][2];
    dv[state_index[3]][i] = atom->rho[i];
    dv[state_index[4]][i] = atom->esph[i];
  }
}

void PairSPHTabEOS::swap_in_stored_state(int nall, std::vector<double> &saved)
{
  double **vest = atom->vest;
  double *const *dv = atom->dvector;
  saved.resize(2 * static_cast<size_t>(nall));
  for (int i = 0; i < nall; i++) {
    saved[2 * i] = atom->rho[i];
    saved[2 * i + 1] = atom->esph[i];
    vest[i][0] = dv[state_index[0]][i];
    vest[i][1] = dv[state_index[1]][i];
    vest[i][2] = dv[state_index[2]][i];
    atom->rho[i] = dv[state_index[3]][i];
    atom->esph[i] = dv[state_index[4]][i];
  }
}

/* ----------------------------------------------------------------------
   pair_style sph/tabeos TABLE [kernel cubic|lucy|wendland] [artificial ALPHA BETA]
     [morris MU] [csound local|C] [astress EPS N DP] [delta D] [tension SIGMA] [reinit N sum|shepard]
     [courant LIMIT DX] [store | resume]
------------------------------------------------------------------------- */

void PairSPHTabEOS::settings(int narg, char **arg)
{
  if (narg < 1) error->all(FLERR, "Illegal pair_style sph/tabeos command: missing EOS table file");
  table_file = arg[0];
  int iarg = 1;
  auto need = [&](int n, const char *kw) {
    if (iarg + n >= narg)
      error->all(FLERR, "Illegal pair_style sph/tabeos command: {} needs {} value(s)", kw, n);
  };
  while (iarg < narg) {
    const std::string kw = arg[iarg];
    if (kw == "kernel") {
      need(1, "kernel");
      const std::string k = arg[iarg + 1];
      if (k == "cubic") kernel = KERNEL_CUBIC;
      else if (k == "lucy") kernel = KERNEL_LUCY;
      else if (k == "wendland") kernel = KERNEL_WENDLAND;
      else error->all(FLERR, "pair_style sph/tabeos: unknown kernel {}; allowed: cubic, lucy, wendland", k);
      iarg += 2;
    } else if (kw == "artificial") {
      need(2, "artificial");
      alpha = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      beta = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      if (alpha < 0.0 || beta < 0.0) error->all(FLERR, "pair_style sph/tabeos: artificial alpha and beta must be >= 0");
      iarg += 3;
    } else if (kw == "morris") {
      need(1, "morris");
      mu_visc = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (mu_visc < 0.0) error->all(FLERR, "pair_style sph/tabeos: morris viscosity must be >= 0");
      iarg += 2;
    } else if (kw == "csound") {
      need(1, "csound");
      if (strcmp(arg[iarg + 1], "local") == 0) {
        csound_local = 1;
      } else {
        csound_local = 0;
        csound_const = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
        if (csound_const <= 0.0) error->all(FLERR, "pair_style sph/tabeos: csound must be 'local' or > 0");
      }
      iarg += 2;
    } else if (kw == "astress") {
      need(3, "astress");
      astress_eps = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      astress_n = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      astress_dp = utils::numeric(FLERR, arg[iarg + 3], false, lmp);
      if (astress_eps < 0.0 || astress_n <= 0.0 || astress_dp <= 0.0)
        error->all(FLERR, "pair_style sph/tabeos: astress needs EPS >= 0, N > 0, DP > 0");
      iarg += 4;
    } else if (kw == "delta") {
      need(1, "delta");
      delta_coeff = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (delta_coeff < 0.0) error->all(FLERR, "pair_style sph/tabeos: delta must be >= 0");
      iarg += 2;
    } else if (kw == "tension") {
      need(1, "tension");
      tension_sigma = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (tension_sigma < 0.0) error->all(FLERR, "pair_style sph/tabeos: tension SIGMA must be >= 0 (pg/us^2 = mN/m)");
      iarg += 2;
    } else if (kw == "reinit") {
      need(2, "reinit");
      reinit_every = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (reinit_every < 0) error->all(FLERR, "pair_style sph/tabeos: reinit must be >= 0 steps");
      if (strcmp(arg[iarg + 2], "sum") == 0) reinit_shepard = 0;
      else if (strcmp(arg[iarg + 2], "shepard") == 0) reinit_shepard = 1;
      else error->all(FLERR, "pair_style sph/tabeos: reinit N sum|shepard, not {}", arg[iarg + 2]);
      iarg += 3;
    } else if (kw == "courant") {
      need(2, "courant");
      courant_max = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      courant_dx = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      if (courant_max <= 0.0 || courant_dx <= 0.0)
        error->all(FLERR, "pair_style sph/tabeos: courant needs LIMIT > 0 and DX > 0");
      iarg += 3;
    } else if (kw == "store") {
      store_state = 1;
      iarg += 1;
    } else if (kw == "resume") {
      store_state = 1;
      resume_pending = 1;
      iarg += 1;
    } else {
      error->all(FLERR,
                 "pair_style sph/tabeos: unknown keyword {}; allowed: kernel, artificial, morris, "
                 "csound, astress, delta, tension, reinit, courant, store, resume",
                 kw);
    }
  }
  read_table(table_file);
}

/* ----------------------------------------------------------------------
   table file (written by lammps_drops.eos.table): '#' comments, then
     TABEOS 1
     N <n>
     RANGE <rho_lo> <rho_hi>
     RHO0 <rho_ref>
   and n rows: rho P_ref dP_ref/drho Gamma dGamma/drho e_ref de_ref/drho
------------------------------------------------------------------------- */

void PairSPHTabEOS::read_table(const std::string &file)
{
  std::vector<double> rows;
  double hdr[4] = {0.0, 0.0, 0.0, 0.0};    // n, lo, hi, rho0
  int ok = 1;
  std::string why;
  if (comm->me == 0) {
    std::ifstream in(file);
    if (!in) {
      ok = 0;
      why = "cannot open file";
    }
    std::string line;
    int n = -1, version = -1;
    while (ok && std::getline(in, line)) {
      const auto pos = line.find('#');
      if (pos != std::string::npos) line.erase(pos);
      std::istringstream ls(line);
      std::string key;
      if (!(ls >> key)) continue;
      if (key == "TABEOS") {
        ls >> version;
      } else if (key == "N") {
        ls >> n;
      } else if (key == "RANGE") {
        ls >> hdr[1] >> hdr[2];
      } else if (key == "RHO0") {
        ls >> hdr[3];
      } else {
        std::istringstream rs(line);
        double v;
        int cnt = 0;
        while (rs >> v) {
          rows.push_back(v);
          cnt++;
        }
        if (cnt != 7) {
          ok = 0;
          why = "a data row does not have 7 columns";
        }
      }
    }
    if (ok && version != 1) { ok = 0; why = "missing or unsupported 'TABEOS 1' header"; }
    if (ok && n < 2) { ok = 0; why = "N must be >= 2"; }
    if (ok && (int) rows.size() != 7 * n) { ok = 0; why = "row count differs from N"; }
    if (ok && !(hdr[2] > hdr[1])) { ok = 0; why = "RANGE must have rho_hi > rho_lo"; }
    if (ok && !(hdr[3] > 0.0)) { ok = 0; why = "RHO0 must be > 0"; }
    hdr[0] = n;
    if (ok) {
      const double d = (hdr[2] - hdr[1]) / (n - 1);
      for (int k = 0; k < n; k++)
        if (std::fabs(rows[7 * k] - (hdr[1] + k * d)) > 1e-9 * d) {
          ok = 0;
          why = "the rho column is not the uniform grid given by RANGE and N";
          break;
        }
    }
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, world);
  if (!ok) {
    if (comm->me == 0) error->one(FLERR, "pair_style sph/tabeos: bad EOS table {}: {}", file, why);
    error->all(FLERR, "pair_style sph/tabeos: bad EOS table {}", file);
  }
  MPI_Bcast(hdr, 4, MPI_DOUBLE, 0, world);
  ntab = static_cast<int>(hdr[0]);
  rows.resize(7 * ntab);
  MPI_Bcast(rows.data(), 7 * ntab, MPI_DOUBLE, 0, world);

  rho_lo = hdr[1];
  rho_hi = hdr[2];
  rho_ref = hdr[3];
  drho_tab = (rho_hi - rho_lo) / (ntab - 1);
  inv_drho_tab = 1.0 / drho_tab;

  // cubic Hermite coefficients in t = (rho - rho_k)/drho for each interval
  coef.assign(static_cast<size_t>(NCOEF) * (ntab - 1), 0.0);
  for (int k = 0; k < ntab - 1; k++) {
    const double *r0 = &rows[7 * k];
    const double *r1 = &rows[7 * (k + 1)];
    for (int fn = 0; fn < 3; fn++) {
      const double f0 = r0[1 + 2 * fn], d0 = r0[2 + 2 * fn] * drho_tab;
      const double f1 = r1[1 + 2 * fn], d1 = r1[2 + 2 * fn] * drho_tab;
      double *a = &coef[NCOEF * k + 4 * fn];
      a[0] = f0;
      a[1] = d0;
      a[2] = 3.0 * (f1 - f0) - 2.0 * d0 - d1;
      a[3] = 2.0 * (f0 - f1) + d0 + d1;
    }
  }
  if (!(rho_ref >= rho_lo && rho_ref <= rho_hi))
    error->all(FLERR, "pair_style sph/tabeos: RHO0 {} outside the table range", rho_ref);
  // reference sound speed at rho_ref and e = e_ref(rho_ref), for delta-SPH
  {
    const TableValues v = lookup(rho_ref);
    const double c2 = sound_speed_sq(v, rho_ref, v.eref, v.pref);
    if (!(c2 > 0.0)) error->all(FLERR, "pair_style sph/tabeos: c^2 <= 0 at RHO0 in {}", file);
    c_ref = csound_local ? std::sqrt(c2) : csound_const;
  }
}

/* ---------------------------------------------------------------------- */

void PairSPHTabEOS::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) setflag[i][j] = 0;
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  memory->create(cut, n + 1, n + 1, "pair:cut");
  memory->create(hsmooth, n + 1, n + 1, "pair:hsmooth");
  memory->create(inv_wdp, n + 1, n + 1, "pair:inv_wdp");
  memory->create(inv_cut, n + 1, n + 1, "pair:inv_cut");
  memory->create(delta_pre, n + 1, n + 1, "pair:delta_pre");

}

/* pair_coeff I J H   (H = kernel support radius, um) */

void PairSPHTabEOS::coeff(int narg, char **arg)
{
  if (narg != 3)
    error->all(FLERR, "Incorrect args for pair_coeff of sph/tabeos: expected I J H (support radius)");
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  const double cut_one = utils::numeric(FLERR, arg[2], false, lmp);
  if (cut_one <= 0.0) error->all(FLERR, "pair_coeff sph/tabeos: support radius must be > 0");
  if (astress_eps > 0.0 && astress_dp >= cut_one)
    error->all(FLERR, "pair_coeff sph/tabeos: astress spacing DP must be < the support radius");
  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      cut[i][j] = cut_one;
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients");
}

void PairSPHTabEOS::init_style()
{
  if (ntab < 2) error->all(FLERR, "pair_style sph/tabeos: no EOS table loaded");
  if (store_state) find_state();
  neighbor->add_request(this);
}

double PairSPHTabEOS::init_one(int i, int j)
{
  if (setflag[i][j] == 0)
    error->all(FLERR, "pair sph/tabeos: pair_coeff not set for types {} {}", i, j);
  cut[j][i] = cut[i][j];
  // per type-pair constants of the pair loop
  hsmooth[i][j] = hsmooth[j][i] = smoothing_length(cut[i][j]);
  const double wdp = (astress_eps > 0.0) ? kernel_w(astress_dp, cut[i][j]) : 0.0;
  inv_wdp[i][j] = inv_wdp[j][i] = (wdp > 0.0) ? 1.0 / wdp : 0.0;
  inv_cut[i][j] = inv_cut[j][i] = 1.0 / cut[i][j];
  delta_pre[i][j] = delta_pre[j][i] = 2.0 * delta_coeff * hsmooth[i][j] * c_ref;
  return cut[i][j];
}

/* ---------------------------------------------------------------------- */

int PairSPHTabEOS::pack_forward_comm(int n, int *list_, double *buf, int /*pbc_flag*/, int * /*pbc*/)
{
  int m = 0;
  const double *rho = atom->rho;
  if (comm_mode == COMM_RHO) {
    for (int ii = 0; ii < n; ii++) buf[m++] = rho[list_[ii]];
  } else if (comm_mode == COMM_NHAT) {
    for (int ii = 0; ii < n; ii++)
      for (int k = 0; k < 3; k++) buf[m++] = nhat[list_[ii]][k];
  } else {
    const double *esph = atom->esph;
    double **vest = atom->vest;
    for (int ii = 0; ii < n; ii++) {
      const int j = list_[ii];
      buf[m++] = rho[j];
      buf[m++] = esph[j];
      buf[m++] = vest[j][0];
      buf[m++] = vest[j][1];
      buf[m++] = vest[j][2];
    }
  }
  return m;
}

void PairSPHTabEOS::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  const int last = first + n;
  double *rho = atom->rho;
  if (comm_mode == COMM_RHO) {
    for (int i = first; i < last; i++) rho[i] = buf[m++];
  } else if (comm_mode == COMM_NHAT) {
    for (int i = first; i < last; i++)
      for (int k = 0; k < 3; k++) nhat[i][k] = buf[m++];
  } else {
    double *esph = atom->esph;
    double **vest = atom->vest;
    for (int i = first; i < last; i++) {
      rho[i] = buf[m++];
      esph[i] = buf[m++];
      vest[i][0] = buf[m++];
      vest[i][1] = buf[m++];
      vest[i][2] = buf[m++];
    }
  }
}

int PairSPHTabEOS::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  const int last = first + n;
  for (int i = first; i < last; i++) {
    if (comm_mode == REV_NORMAL) {
      for (int k = 0; k < 3; k++) buf[m++] = cgrad[i][k];
    } else if (comm_mode == REV_CURV) {
      for (int k = 0; k < 6; k++) buf[m++] = bmat[i][k];
      for (int k = 0; k < 9; k++) buf[m++] = gmat[i][k];
    } else {
      buf[m++] = rho_sum[i];
      buf[m++] = vol_sum[i];
    }
  }
  return m;
}

void PairSPHTabEOS::unpack_reverse_comm(int n, int *list_, double *buf)
{
  int m = 0;
  for (int ii = 0; ii < n; ii++) {
    const int j = list_[ii];
    if (comm_mode == REV_NORMAL) {
      for (int k = 0; k < 3; k++) cgrad[j][k] += buf[m++];
    } else if (comm_mode == REV_CURV) {
      for (int k = 0; k < 6; k++) bmat[j][k] += buf[m++];
      for (int k = 0; k < 9; k++) gmat[j][k] += buf[m++];
    } else {
      rho_sum[j] += buf[m++];
      vol_sum[j] += buf[m++];
    }
  }
}

/* per-atom pressure (kPa) for fix pair: fix ID all pair N sph/tabeos pressure 0 */

void *PairSPHTabEOS::extract_peratom(const char *name, int &ncol)
{
  if (strcmp(name, "pressure") == 0) {
    ncol = 0;
    return (void *) pressure;
  }
  return nullptr;
}

double PairSPHTabEOS::memory_usage()
{
  // pressure, rho_sum, vol_sum, the packed records and, with surface tension, the CSF arrays
  // (cgrad 3, nhat 3, bmat 6, gmat 9, curv 1 per atom, as grow_peratom allocates them)
  const double csf = (tension_sigma > 0.0) ? 22.0 * nmax * sizeof(double) : 0.0;
  return 3.0 * nmax * sizeof(double) + csf + coef.size() * sizeof(double) + patom.capacity() * sizeof(PairAtom) +
         peos.capacity() * sizeof(PairEOS) + pacc.capacity() * sizeof(PairAcc);
}
