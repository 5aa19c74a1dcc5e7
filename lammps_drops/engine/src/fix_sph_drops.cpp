/* lammps-drops: fix sph/drops (see fix_sph_drops.h, docs/equations.md "Time integration")
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "fix_sph_drops.h"

#include "atom.h"
#include "error.h"
#include "force.h"
#include "pair_sph_tabeos.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;

FixSPHDrops::FixSPHDrops(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg), dtv(0.0), dtf(0.0), tabeos(nullptr)
{
  if ((atom->esph_flag != 1) || (atom->rho_flag != 1) || (atom->vest_flag != 1))
    error->all(FLERR, "fix sph/drops needs atom attributes esph, rho and vest, as in atom_style sph");
  if (narg != 3) error->all(FLERR, "Illegal fix sph/drops command: it takes no arguments (fix ID group sph/drops)");
  time_integrate = 1;
}

int FixSPHDrops::setmask()
{
  return INITIAL_INTEGRATE | FINAL_INTEGRATE | PRE_FORCE;
}

void FixSPHDrops::init()
{
  reset_dt();
  // any pair style works; sph/tabeos (alone, not under hybrid) may add the XSPH drift
  tabeos = dynamic_cast<PairSPHTabEOS *>(force->pair_match("sph/tabeos", 1));
}

void FixSPHDrops::reset_dt()
{
  dtv = update->dt;
  dtf = 0.5 * update->dt * force->ftm2v;
}

// vest = v before the setup evaluation, as fix sph
void FixSPHDrops::setup_pre_force(int)
{
  double **v = atom->v;
  double **vest = atom->vest;
  const int *mask = atom->mask;
  const int nlocal = (igroup == atom->firstgroup) ? atom->nfirst : atom->nlocal;
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit)
      for (int k = 0; k < 3; k++) vest[i][k] = v[i][k];
}

void FixSPHDrops::initial_integrate(int)
{
  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  double **vest = atom->vest;
  double *rho = atom->rho;
  double *esph = atom->esph;
  const double *drho = atom->drho;
  const double *desph = atom->desph;
  const double *mass = atom->mass;
  const double *rmass = atom->rmass;
  const int rmass_flag = atom->rmass_flag;
  const int *type = atom->type;
  const int *mask = atom->mask;
  const int nlocal = (igroup == atom->firstgroup) ? atom->nfirst : atom->nlocal;
  // the XSPH correction of the last evaluation (this atom order: no exchange since then)
  const double *const *dvx = tabeos ? tabeos->xsph_correction() : nullptr;
  const double *const *dr = tabeos ? tabeos->shift_displacement() : nullptr;    // positions only
  const double rcav = tabeos ? tabeos->cavitation_density() : 0.0;

  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    // the same arithmetic as fix sph, so that without XSPH the two agree to the last bit
    const double dtfm = dtf / (rmass_flag ? rmass[i] : mass[type[i]]);
    esph[i] += dtf * desph[i];
    rho[i] = continuity(rho[i], drho[i], rcav);
    for (int k = 0; k < 3; k++) {
      vest[i][k] = v[i][k] + 2.0 * dtfm * f[i][k];
      v[i][k] += dtfm * f[i][k];
    }
    if (dvx)
      for (int k = 0; k < 3; k++) x[i][k] += dtv * (v[i][k] + dvx[i][k]);
    else
      for (int k = 0; k < 3; k++) x[i][k] += dtv * v[i][k];
    if (dr)
      for (int k = 0; k < 3; k++) x[i][k] += dr[i][k];
  }
}

void FixSPHDrops::final_integrate()
{
  double **v = atom->v;
  double **f = atom->f;
  double *rho = atom->rho;
  double *esph = atom->esph;
  const double *drho = atom->drho;
  const double *desph = atom->desph;
  const double *mass = atom->mass;
  const double *rmass = atom->rmass;
  const int rmass_flag = atom->rmass_flag;
  const int *type = atom->type;
  const int *mask = atom->mask;
  const int nlocal = (igroup == atom->firstgroup) ? atom->nfirst : atom->nlocal;
  const double rcav = tabeos ? tabeos->cavitation_density() : 0.0;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double dtfm = dtf / (rmass_flag ? rmass[i] : mass[type[i]]);
    for (int k = 0; k < 3; k++) v[i][k] += dtfm * f[i][k];
    esph[i] += dtf * desph[i];
    rho[i] = continuity(rho[i], drho[i], rcav);
  }
}
