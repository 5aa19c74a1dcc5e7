/* lammps-drops: plugin registration for pair style sph/tabeos and fix sph/drops
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "lammpsplugin_abi.h"

#include "fix_sph_drops.h"
#include "pair_sph_tabeos.h"

#ifndef LAMMPS_DROPS_LAMMPS_VERSION
#error "LAMMPS_DROPS_LAMMPS_VERSION (e.g. \"22 Jul 2025\") must be defined by the build"
#endif

using namespace LAMMPS_NS;

static Pair *sph_tabeos_creator(LAMMPS *lmp)
{
  return new PairSPHTabEOS(lmp);
}

static Fix *sph_drops_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixSPHDrops(lmp, argc, argv);
}

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  lammpsplugin_t plugin;
  auto register_plugin = (lammpsplugin_regfunc) regfunc;

  plugin.version = LAMMPS_DROPS_LAMMPS_VERSION;
  plugin.style = "pair";
  plugin.name = "sph/tabeos";
  plugin.info = "lammps-drops sph/tabeos: SPH with a tabulated Mie-Grueneisen-form EOS";
  plugin.author = "lammps-drops developers";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &sph_tabeos_creator;
  plugin.handle = handle;
  (*register_plugin)(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "sph/drops";
  plugin.info = "lammps-drops sph/drops: fix sph's integrator, with the XSPH drift of sph/tabeos";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &sph_drops_creator;
  (*register_plugin)(&plugin, lmp);
}
