/* lammps-drops: pair style sph/tabeos, the EOS table: reading it, looking it up, the per-atom EOS pass (see pair_sph_tabeos.h, docs/equations.md)
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "pair_sph_tabeos_impl.h"

#include "comm.h"
#include "error.h"
#include "update.h"

#include <fstream>
#include <sstream>

using namespace LAMMPS_NS;
using namespace LAMMPS_NS::TabEOS;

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
