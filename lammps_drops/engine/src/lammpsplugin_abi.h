/* lammps-drops: the LAMMPS plugin ABI, written from its description.
 *
 * The LAMMPS wheel this project builds against does not ship lammpsplugin.h,
 * so the registration struct is declared here, field for field in the order
 * LAMMPS's plugin loader reads it.  The loader performs no ABI check: the
 * Python layer compares the LAMMPS version before it loads the plugin.
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef LAMMPS_DROPS_PLUGIN_ABI_H
#define LAMMPS_DROPS_PLUGIN_ABI_H

extern "C" {

typedef void *(lammpsplugin_factory1)(void *lmp);
typedef void *(lammpsplugin_factory2)(void *lmp, int narg, char **arg);

typedef struct {
  const char *version;    // LAMMPS version string the plugin was compiled for
  const char *style;      // "pair", "fix", ...
  const char *name;       // style name as used in the input
  const char *info;       // one line shown when the plugin loads
  const char *author;
  union {
    lammpsplugin_factory1 *v1;    // pair, bond, ..., command
    lammpsplugin_factory2 *v2;    // fix, compute, region
  } creator;
  void *handle;    // DSO handle, filled in by the loader's argument
} lammpsplugin_t;

typedef void (*lammpsplugin_regfunc)(lammpsplugin_t *, void *);

void lammpsplugin_init(void *lmp, void *handle, void *regfunc);
}

#endif
