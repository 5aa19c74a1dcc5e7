/* lammps-drops: pair style sph/tabeos (see pair_sph_tabeos.h, docs/equations.md)
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "pair_sph_tabeos_impl.h"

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

using namespace LAMMPS_NS;
using namespace LAMMPS_NS::TabEOS;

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
  comm_forward = 9;    // the most: T/rho^2 of the newtonian stress
  comm_reverse = 15;

  kernel = KERNEL_CUBIC;
  alpha = beta = 0.0;
  mu_visc = 0.0;
  mu_newton = 0.0;
  csound_local = 1;
  csound_const = 0.0;
  astress_eps = 0.0;
  astress_n = 4.0;
  astress_dp = 0.0;
  delta_coeff = 0.0;
  tension_sigma = 0.0;
  tension_layer = 1;
  tension_conserve = 0;
  tension_surface = 0;
  tension_own_side = 0;
  tension_smooth = 0;
  reinit_every = 0;
  reinit_mode = REINIT_SUM;
  xsph_eps = 0.0;
  shift_coeff = shift_uref = shift_threshold = shift_dp = 0.0;
  shift_sheet = 0;
  mls_fallbacks = mls_warned_at = 0;
  pgeom_valid = false;
  // compute pair sph/tabeos: [1] atoms the MLS re-initialisation left to Shepard, since the start
  nextra = 1;
  pvector = new double[nextra];
  pvector[0] = 0.0;
  store_state = 0;
  resume_pending = 0;
  courant_max = courant_dx = mach_max = 0.0;
  rho_cav = 0.0;
  for (int &k : state_index) k = -1;

  cut = hsmooth = inv_wdp = inv_cut = delta_pre = nullptr;
  ntab = 0;
  rho_lo = rho_hi = drho_tab = inv_drho_tab = 0.0;
  rho_ref = c_ref = 0.0;

  nmax = 0;
  heat_flag = 0;
  heat_nmax = 0;
  heat = nullptr;
  pressure = rho_sum = vol_sum = curv = curv_has = colour = nullptr;
  cgrad = nhat = bmat = gmat = kbar_sum = visc_sum = visc_tau = xsph_dv = mls_sum = nullptr;
  shift_sum = shift_normal = shift_dr = shift_inv_wdp = nullptr;
  surface_flag = shift_covered = nullptr;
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
    memory->destroy(shift_inv_wdp);
  }
  memory->destroy(pressure);
  memory->destroy(heat);
  memory->destroy(rho_sum);
  memory->destroy(vol_sum);
  memory->destroy(cgrad);
  memory->destroy(nhat);
  memory->destroy(bmat);
  memory->destroy(gmat);
  memory->destroy(curv);
  memory->destroy(curv_has);
  memory->destroy(kbar_sum);
  memory->destroy(colour);
  memory->destroy(visc_sum);
  memory->destroy(visc_tau);
  memory->destroy(xsph_dv);
  memory->destroy(mls_sum);
  memory->destroy(shift_sum);
  memory->destroy(shift_normal);
  memory->destroy(shift_dr);
  memory->destroy(surface_flag);
  memory->destroy(shift_covered);
  delete[] pvector;
}

/* ----------------------------------------------------------------------
   kernels; H is the support radius (the LAMMPS cutoff), s = r/H.
   (the loops call Kernel<>::fw and kernel_w_s directly; F = (dW/dr)/r is finite at r = 0)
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
    memory->destroy(curv_has);
    memory->destroy(kbar_sum);
    memory->destroy(colour);
    memory->create(cgrad, nmax, 3, "sph/tabeos:cgrad");
    memory->create(nhat, nmax, 3, "sph/tabeos:nhat");
    memory->create(bmat, nmax, 6, "sph/tabeos:bmat");
    memory->create(gmat, nmax, 9, "sph/tabeos:gmat");
    memory->create(curv, nmax, "sph/tabeos:curv");
    memory->create(curv_has, nmax, "sph/tabeos:curv_has");
    memory->create(kbar_sum, nmax, 2, "sph/tabeos:kbar_sum");
    memory->create(colour, nmax, "sph/tabeos:colour");
  }
  if (mu_newton > 0.0) {
    memory->destroy(visc_sum);
    memory->destroy(visc_tau);
    memory->create(visc_sum, nmax, VISC_NSUM, "sph/tabeos:visc_sum");
    memory->create(visc_tau, nmax, 9, "sph/tabeos:visc_tau");
  }
  if (xsph_eps > 0.0) {
    memory->destroy(xsph_dv);
    memory->create(xsph_dv, nmax, 3, "sph/tabeos:xsph_dv");
  }
  if (shift_coeff > 0.0) {
    memory->destroy(shift_sum);
    memory->destroy(shift_normal);
    memory->destroy(shift_dr);
    memory->destroy(surface_flag);
    memory->destroy(shift_covered);
    memory->create(shift_sum, nmax, SHIFT_NSUM, "sph/tabeos:shift_sum");
    memory->create(shift_normal, nmax, 3, "sph/tabeos:shift_normal");
    memory->create(shift_dr, nmax, 3, "sph/tabeos:shift_dr");
    memory->create(surface_flag, nmax, "sph/tabeos:surface_flag");
    memory->create(shift_covered, nmax, "sph/tabeos:shift_covered");
  }
  if (reinit_mode == REINIT_MLS) {
    memory->destroy(mls_sum);
    memory->create(mls_sum, nmax, MLS_NSUM, "sph/tabeos:mls_sum");
  }
}

/* ---------------------------------------------------------------------- */

void PairSPHTabEOS::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  grow_peratom();
  pgeom_valid = false;    // the pairs of the passes besides the pair loop, gathered at the first of them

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
  if (courant_max > 0.0 || mach_max > 0.0) check_limits(atom->nlocal);

  // one-type runs take the loop compiled for their set of terms; the others the loop that
  // tests each term's switch at run time
  const int feat = one_type ? features() : FEAT_RUNTIME;
  const bool heat_now = heat_flag != 0;
  if (heat_now) {    // the split of desph by term, on the steps fix pair asks for it (before viscous_stress adds to it)
    if (heat_nmax < atom->nmax) {
      heat_nmax = atom->nmax;
      memory->destroy(heat);
      memory->create(heat, heat_nmax, HEAT_NCOL, "sph/tabeos:heat");
    }
    for (int i = 0; i < nall; i++)
      for (int k = 0; k < HEAT_NCOL; k++) heat[i][k] = 0.0;
  }
  run_pair_loop(feat);    // with surface tension it also sums the colour gradient
  if (mu_newton > 0.0) viscous_stress();
  if (heat_now) heat_by_term();
  if (tension_sigma > 0.0) surface_terms();
  if (xsph_eps > 0.0) xsph_velocity();
  if (shift_coeff > 0.0) shift_positions();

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
   Courant number dt (c_i + |v_i|) / dx and Mach number |v_i| / c_ref over all atoms: above
   courant_max the explicit integration is unstable, above mach_max the weakly compressible
   model no longer holds (density changes grow as Mach^2): stop, naming the atom, rather than
   produce garbage.  One pass over the atoms for both.
------------------------------------------------------------------------- */

void PairSPHTabEOS::check_limits(int nlocal)
{
  struct {
    double value;
    int rank;
  } mine[2] = {{0.0, comm->me}, {0.0, comm->me}}, all[2];
  int worst[2] = {-1, -1};
  double **v = atom->v;
  for (int i = 0; i < nlocal; i++) {
    const double speed = std::sqrt(v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2]);
    const double s = patom[i].c + speed;
    if (!(s <= mine[0].value)) {    // also catches NaN
      mine[0].value = std::isfinite(s) ? s : HUGE_VAL;
      worst[0] = i;
    }
    if (!(speed <= mine[1].value)) {
      mine[1].value = std::isfinite(speed) ? speed : HUGE_VAL;
      worst[1] = i;
    }
  }
  mine[0].value *= update->dt / courant_dx;
  mine[1].value /= c_ref;
  MPI_Allreduce(mine, all, 2, MPI_DOUBLE_INT, MPI_MAXLOC, world);
  auto speed_of = [&](int i) { return std::sqrt(v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2]); };
  if (courant_max > 0.0 && all[0].value > courant_max) {
    if (comm->me == all[0].rank)
      error->one(FLERR,
                 "sph/tabeos: Courant number {:.4g} > {} at atom {} (|v| = {:.5g} m/s, c = {:.5g} m/s) "
                 "at step {}: the time step is no longer stable; lower numerics.cfl or set numerics.dt_us",
                 all[0].value, courant_max, atom->tag[worst[0]], speed_of(worst[0]), patom[worst[0]].c,
                 update->ntimestep);
    error->all(FLERR, "sph/tabeos: Courant number {:.4g} > {}: the time step is no longer stable",
               all[0].value, courant_max);
  }
  if (mach_max > 0.0 && all[1].value > mach_max) {
    if (comm->me == all[1].rank)
      error->one(FLERR,
                 "sph/tabeos: Mach number {:.4g} > {} at atom {} (|v| = {:.5g} m/s, c_ref = {:.5g} m/s) at step {} "
                 "(t = {:.6g} us): the flow is no longer weakly compressible; raise material.sound_speed_mps "
                 "(or numerics.mach_limit, knowingly)",
                 all[1].value, mach_max, atom->tag[worst[1]], speed_of(worst[1]), c_ref, update->ntimestep,
                 update->atime + (update->ntimestep - update->atimestep) * update->dt);
    error->all(FLERR, "sph/tabeos: Mach number {:.4g} > {}: the flow is no longer weakly compressible",
               all[1].value, mach_max);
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
     [morris MU | newtonian MU] [csound local|C] [astress EPS N DP] [delta D] [tension SIGMA [layer|reliable] [conserve|conserve_torque] [surface] [ownside|sheetfaces]]
     [reinit N sum|shepard|mls] [xsph EPS]
     [shift A U THRESHOLD DP [sheet]] [courant LIMIT DX] [mach LIMIT] [store | resume]
   DP (astress, shift) and DX are type 1's spacing; pair_coeff I J H sets each type pair's support,
   and astress and shift scale DP by H_IJ / H_11 (docs/equations.md)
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
    } else if (kw == "newtonian") {
      need(1, "newtonian");
      mu_newton = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (mu_newton < 0.0) error->all(FLERR, "pair_style sph/tabeos: newtonian viscosity must be >= 0 (pg/(um us) = mPa s)");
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
      // the surface force model (docs/equations.md): layer (the default) or reliable
      if (iarg < narg && (strcmp(arg[iarg], "layer") == 0 || strcmp(arg[iarg], "reliable") == 0)) {
        tension_layer = (strcmp(arg[iarg], "layer") == 0) ? 1 : 0;
        iarg++;
      }
      // conserve: the net surface force is taken off again; conserve_torque: also its net torque (surface_force)
      if (iarg < narg && (strcmp(arg[iarg], "conserve") == 0 || strcmp(arg[iarg], "conserve_torque") == 0)) {
        tension_conserve = (strcmp(arg[iarg], "conserve") == 0) ? 1 : 2;
        iarg++;
      }
      // surface: the layer model's curvature referred to the surface (surface_curvature)
      if (iarg < narg && strcmp(arg[iarg], "surface") == 0) {
        if (!tension_layer) error->all(FLERR, "pair_style sph/tabeos: tension ... surface needs the layer model");
        tension_surface = 1;
        iarg++;
      }
      // ownside, sheetfaces: a thin sheet's two faces each their own curvature (other_side)
      if (iarg < narg && (strcmp(arg[iarg], "ownside") == 0 || strcmp(arg[iarg], "sheetfaces") == 0)) {
        tension_own_side = (strcmp(arg[iarg], "ownside") == 0) ? 1 : 2;
        iarg++;
      }
      // smoothnormals: the curvature from the same-side Shepard-smoothed colour gradient (surface_smooth_normals)
      if (iarg < narg && strcmp(arg[iarg], "smoothnormals") == 0) {
        if (!tension_layer) error->all(FLERR, "pair_style sph/tabeos: tension ... smoothnormals needs the layer model");
        tension_smooth = 1;
        iarg++;
      }
    } else if (kw == "reinit") {
      need(2, "reinit");
      reinit_every = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (reinit_every < 0) error->all(FLERR, "pair_style sph/tabeos: reinit must be >= 0 steps");
      if (strcmp(arg[iarg + 2], "sum") == 0) reinit_mode = REINIT_SUM;
      else if (strcmp(arg[iarg + 2], "shepard") == 0) reinit_mode = REINIT_SHEPARD;
      else if (strcmp(arg[iarg + 2], "mls") == 0) reinit_mode = REINIT_MLS;
      else error->all(FLERR, "pair_style sph/tabeos: reinit N sum|shepard|mls, not {}", arg[iarg + 2]);
      iarg += 3;
    } else if (kw == "xsph") {
      need(1, "xsph");
      xsph_eps = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (xsph_eps < 0.0) error->all(FLERR, "pair_style sph/tabeos: xsph EPS must be >= 0 (0 = off)");
      iarg += 2;
    } else if (kw == "courant") {
      need(2, "courant");
      courant_max = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      courant_dx = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      if (courant_max <= 0.0 || courant_dx <= 0.0)
        error->all(FLERR, "pair_style sph/tabeos: courant needs LIMIT > 0 and DX > 0");
      iarg += 3;
    } else if (kw == "shift") {
      need(4, "shift");
      shift_coeff = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      shift_uref = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      shift_threshold = utils::numeric(FLERR, arg[iarg + 3], false, lmp);
      shift_dp = utils::numeric(FLERR, arg[iarg + 4], false, lmp);
      if (shift_coeff < 0.0 || shift_uref <= 0.0 || !(shift_threshold > 0.0 && shift_threshold <= 1.0) || shift_dp <= 0.0)
        error->all(FLERR, "pair_style sph/tabeos: shift A U THRESHOLD DP needs A >= 0, U > 0 (um/us), "
                          "0 < THRESHOLD <= 1, DP > 0 (um)");
      iarg += 5;
      shift_sheet = 0;
      if (iarg < narg && strcmp(arg[iarg], "sheet") == 0) {
        shift_sheet = 1;
        iarg++;
      }
    } else if (kw == "mach") {
      need(1, "mach");
      mach_max = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (mach_max <= 0.0) error->all(FLERR, "pair_style sph/tabeos: mach LIMIT must be > 0");
      iarg += 2;
    } else if (kw == "cavitation") {
      need(1, "cavitation");
      rho_cav = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (rho_cav <= 0.0) error->all(FLERR, "pair_style sph/tabeos: cavitation RHO must be > 0 (pg/um^3)");
      iarg += 2;
    } else if (kw == "store") {
      store_state = 1;
      iarg += 1;
    } else if (kw == "resume") {
      store_state = 1;
      resume_pending = 1;
      iarg += 1;
    } else {
      error->all(FLERR,
                 "pair_style sph/tabeos: unknown keyword {}; allowed: kernel, artificial, morris, newtonian, "
                 "csound, astress, delta, tension, reinit, xsph, shift, courant, mach, cavitation, store, resume",
                 kw);
    }
  }
  if (mu_visc > 0.0 && mu_newton > 0.0)
    error->all(FLERR, "pair_style sph/tabeos: morris and newtonian are two forms of one viscosity; give one");
  read_table(table_file);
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
  memory->create(shift_inv_wdp, n + 1, n + 1, "pair:shift_inv_wdp");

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
  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      // DP is type 1's spacing, scaled by H_IJ / H_11 for the other pairs (init_one): DP < H_11 is the
      // condition for every pair
      if (i == 1 && j == 1 && astress_eps > 0.0 && astress_dp >= cut_one)
        error->all(FLERR, "pair_coeff sph/tabeos: astress spacing DP must be < the support radius of types 1 1");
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
  // per type-pair constants of the pair loop.  The spacings DP of astress and shift are type 1's; a type
  // pair's spacing is DP times its support over type 1's (particles of another size keep the same support
  // in spacings), so that W(dp) is the same share of W(0) for every pair; with one type the factor is 1
  // (LAMMPS calls init_one(1, 1) first, so cut[1][1] is set, or the check above has failed)
  const double dp_scale = cut[i][j] / cut[1][1];
  hsmooth[i][j] = hsmooth[j][i] = smoothing_length(cut[i][j]);
  const double wdp = (astress_eps > 0.0) ? kernel_w(astress_dp * dp_scale, cut[i][j]) : 0.0;
  inv_wdp[i][j] = inv_wdp[j][i] = (wdp > 0.0) ? 1.0 / wdp : 0.0;
  inv_cut[i][j] = inv_cut[j][i] = 1.0 / cut[i][j];
  delta_pre[i][j] = delta_pre[j][i] = 2.0 * delta_coeff * hsmooth[i][j] * c_ref;
  const double wsp = (shift_coeff > 0.0) ? kernel_w(shift_dp * dp_scale, cut[i][j]) : 0.0;
  shift_inv_wdp[i][j] = shift_inv_wdp[j][i] = (wsp > 0.0) ? 1.0 / wsp : 0.0;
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
  } else if (comm_mode == COMM_CGRAD) {
    for (int ii = 0; ii < n; ii++)
      for (int k = 0; k < 3; k++) buf[m++] = cgrad[list_[ii]][k];
  } else if (comm_mode == COMM_VISC) {
    for (int ii = 0; ii < n; ii++)
      for (int k = 0; k < 9; k++) buf[m++] = visc_tau[list_[ii]][k];
  } else if (comm_mode == COMM_CURV) {
    for (int ii = 0; ii < n; ii++) {
      buf[m++] = curv[list_[ii]];
      buf[m++] = curv_has[list_[ii]];
    }
  } else if (comm_mode == COMM_SHIFT) {
    for (int ii = 0; ii < n; ii++) {
      for (int k = 0; k < 3; k++) buf[m++] = shift_normal[list_[ii]][k];
      buf[m++] = surface_flag[list_[ii]];
    }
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
  } else if (comm_mode == COMM_CGRAD) {
    for (int i = first; i < last; i++)
      for (int k = 0; k < 3; k++) cgrad[i][k] = buf[m++];
  } else if (comm_mode == COMM_VISC) {
    for (int i = first; i < last; i++)
      for (int k = 0; k < 9; k++) visc_tau[i][k] = buf[m++];
  } else if (comm_mode == COMM_CURV) {
    for (int i = first; i < last; i++) {
      curv[i] = buf[m++];
      curv_has[i] = buf[m++];
    }
  } else if (comm_mode == COMM_SHIFT) {
    for (int i = first; i < last; i++) {
      for (int k = 0; k < 3; k++) shift_normal[i][k] = buf[m++];
      surface_flag[i] = buf[m++];
    }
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
    } else if (comm_mode == REV_BFULL) {
      for (int k = 0; k < 6; k++) buf[m++] = bmat[i][k];
      if (tension_surface) buf[m++] = colour[i];
    } else if (comm_mode == REV_VISC) {
      for (int k = 0; k < VISC_NSUM; k++) buf[m++] = visc_sum[i][k];
    } else if (comm_mode == REV_KBAR) {
      buf[m++] = kbar_sum[i][0];
      buf[m++] = kbar_sum[i][1];
    } else if (comm_mode == REV_NSMOOTH) {
      for (int k = 0; k < 3; k++) buf[m++] = gmat[i][k];
    } else if (comm_mode == REV_MLS) {
      for (int k = 0; k < MLS_NSUM; k++) buf[m++] = mls_sum[i][k];
    } else if (comm_mode == REV_XSPH) {
      for (int k = 0; k < 3; k++) buf[m++] = xsph_dv[i][k];
    } else if (comm_mode == REV_SHIFT) {
      for (int k = 0; k < SHIFT_NSUM; k++) buf[m++] = shift_sum[i][k];
    } else if (comm_mode == REV_COVER) {
      buf[m++] = shift_covered[i];
    } else if (comm_mode == REV_HEAT) {
      for (int k = 0; k < HEAT_NCOL; k++) buf[m++] = heat[i][k];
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
    } else if (comm_mode == REV_BFULL) {
      for (int k = 0; k < 6; k++) bmat[j][k] += buf[m++];
      if (tension_surface) colour[j] += buf[m++];
    } else if (comm_mode == REV_VISC) {
      for (int k = 0; k < VISC_NSUM; k++) visc_sum[j][k] += buf[m++];
    } else if (comm_mode == REV_KBAR) {
      kbar_sum[j][0] += buf[m++];
      kbar_sum[j][1] += buf[m++];
    } else if (comm_mode == REV_NSMOOTH) {
      for (int k = 0; k < 3; k++) gmat[j][k] += buf[m++];
    } else if (comm_mode == REV_MLS) {
      for (int k = 0; k < MLS_NSUM; k++) mls_sum[j][k] += buf[m++];
    } else if (comm_mode == REV_XSPH) {
      for (int k = 0; k < 3; k++) xsph_dv[j][k] += buf[m++];
    } else if (comm_mode == REV_SHIFT) {
      for (int k = 0; k < SHIFT_NSUM; k++) shift_sum[j][k] += buf[m++];
    } else if (comm_mode == REV_COVER) {
      shift_covered[j] += buf[m++];
    } else if (comm_mode == REV_HEAT) {
      for (int k = 0; k < HEAT_NCOL; k++) heat[j][k] += buf[m++];
    } else {
      rho_sum[j] += buf[m++];
      vol_sum[j] += buf[m++];
    }
  }
}

/* per-atom pressure (kPa) and XSPH correction (um/us, 3 columns) for fix pair */

void *PairSPHTabEOS::extract_peratom(const char *name, int &ncol)
{
  if (strcmp(name, "pressure") == 0) {
    ncol = 0;
    return (void *) pressure;
  }
  if (strcmp(name, "xsph") == 0 && xsph_eps > 0.0) {    // fix ID all pair N sph/tabeos xsph 0
    ncol = 3;
    return (void *) xsph_dv;
  }
  if (strcmp(name, "shift") == 0 && shift_coeff > 0.0) {    // the last evaluation's shift (um)
    ncol = 3;
    return (void *) shift_dr;
  }
  if (strcmp(name, "surface") == 0 && shift_coeff > 0.0) {    // 0 inside, 1 near, 2 at the free surface
    ncol = 0;
    return (void *) surface_flag;
  }
  if (strcmp(name, "heat") == 0) {    // fix ID all pair N sph/tabeos heat 1: desph by term (HEAT_NCOL columns)
    ncol = HEAT_NCOL;
    return (void *) heat;
  }
  return nullptr;
}

// fix pair's trigger for "heat": set on the steps it collects, cleared after
void *PairSPHTabEOS::extract(const char *name, int &dim)
{
  dim = 0;
  if (strcmp(name, "heat_flag") == 0) return (void *) &heat_flag;
  return nullptr;
}

double PairSPHTabEOS::memory_usage()
{
  // pressure, rho_sum, vol_sum, the packed records and, with surface tension, the CSF arrays
  // (cgrad 3, nhat 3, bmat 6, gmat 9, curv 1, curv_has 1, kbar_sum 2 per atom, as grow_peratom allocates them), the
  // XSPH correction (3) and the MLS sums (14) when those are on, and the passes' pair records
  const double csf = (tension_sigma > 0.0) ? 25.0 * nmax * sizeof(double) : 0.0;
  const double newton = (mu_newton > 0.0) ? double(VISC_NSUM + 9) * nmax * sizeof(double) : 0.0;
  const double xsph = (xsph_eps > 0.0) ? 3.0 * nmax * sizeof(double) : 0.0;
  const double mls = (reinit_mode == REINIT_MLS) ? double(MLS_NSUM) * nmax * sizeof(double) : 0.0;
  const double shift = (shift_coeff > 0.0) ? double(SHIFT_NSUM + 8) * nmax * sizeof(double) : 0.0;
  return 3.0 * nmax * sizeof(double) + csf + newton + xsph + mls + shift + coef.size() * sizeof(double) + patom.capacity() * sizeof(PairAtom) +
         peos.capacity() * sizeof(PairEOS) + pacc.capacity() * sizeof(PairAcc) + pgeom.capacity() * sizeof(PairGeom) +
         pgeom_first.capacity() * sizeof(int);
}
