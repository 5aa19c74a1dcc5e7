/* lammps-drops: fix sph/drops, the SPH integrator of lammps-drops
 *
 * fix ID group sph/drops
 *
 * fix sph's scheme (docs/equations.md "Time integration"), step for step and bit for bit,
 * with the positions advanced by v + dv_xsph when pair sph/tabeos computes the XSPH
 * correction (its xsph keyword), and then shifted by its particle shift (its shift keyword);
 * the momentum equation keeps v, so neither changes mass or momentum.  With its cavitation
 * keyword, the continuity equation does not lower a density below that value (a particle
 * already below it keeps its density): the tension-limited liquid breaks, it does not stretch.
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef LAMMPS_DROPS_FIX_SPH_DROPS_H
#define LAMMPS_DROPS_FIX_SPH_DROPS_H

#include "fix.h"

namespace LAMMPS_NS {

class FixSPHDrops : public Fix {
 public:
  FixSPHDrops(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup_pre_force(int) override;
  void initial_integrate(int) override;
  void final_integrate() override;
  void reset_dt() override;

 protected:
  double dtv, dtf;
  // rho + dtf drho, not below rcav where drho < 0 (rcav 0: off; then exactly fix sph's rho += dtf drho)
  double continuity(double rho, double drho, double rcav) const
  {
    const double next = rho + dtf * drho;
    if (rcav > 0.0 && drho < 0.0 && next < rcav) return (rho < rcav) ? rho : rcav;
    return next;
  }
  class PairSPHTabEOS *tabeos;    // the pair style that provides the XSPH correction, or nullptr
};

}    // namespace LAMMPS_NS

#endif
