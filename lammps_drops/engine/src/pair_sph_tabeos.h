/* lammps-drops: pair style sph/tabeos
 *
 * SPH for atom_style sph with fix sph: continuity density, momentum and
 * internal-energy equations with a tabulated Mie-Grueneisen-form equation of
 * state P = P_ref(rho) + Gamma(rho) rho (e - e_ref(rho)).  The discrete
 * equations are written down in docs/equations.md; this file follows them.
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef LAMMPS_DROPS_PAIR_SPH_TABEOS_H
#define LAMMPS_DROPS_PAIR_SPH_TABEOS_H

#include "pair.h"

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace LAMMPS_NS {

class PairSPHTabEOS : public Pair {
 public:
  PairSPHTabEOS(class LAMMPS *);
  ~PairSPHTabEOS() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  void *extract_peratom(const char *, int &) override;
  void *extract(const char *, int &) override;
  double memory_usage() override;

  enum { KERNEL_CUBIC = 0, KERNEL_LUCY = 1, KERNEL_WENDLAND = 2 };
  enum { REINIT_SUM = 0, REINIT_SHEPARD = 1, REINIT_MLS = 2 };

  // the XSPH velocity correction of the last evaluation (owned atoms, um/us), or nullptr
  // when XSPH is off: fix sph/drops moves the atoms with v + this
  const double *const *xsph_correction() const { return (xsph_eps > 0.0) ? xsph_dv : nullptr; }
  // the particle shift of the last evaluation (owned atoms, um), or nullptr without shifting
  const double *const *shift_displacement() const { return (shift_coeff > 0.0) ? shift_dr : nullptr; }
  // the continuity equation does not lower a density below this (keyword cavitation; 0 = off)
  double cavitation_density() const { return rho_cav; }

 protected:
  // --- settings -----------------------------------------------------------
  std::string table_file;
  int kernel;              // one of KERNEL_*
  double alpha, beta;      // Monaghan artificial viscosity (dimensionless)
  double mu_visc;          // Newtonian dynamic viscosity (pg/(um us)), Morris form
  int csound_local;        // 1: c from the EOS per atom; 0: constant csound_const
  double csound_const;     // sound speed used in viscosity and delta-SPH (um/us)
  double astress_eps;      // Monaghan (2000) artificial stress: epsilon
  double astress_n;        // exponent n
  double astress_dp;       // initial particle spacing (um) for W(dp)
  double delta_coeff;      // delta-SPH (Molteni & Colagrossi 2009) coefficient
  double tension_sigma;    // CSF surface tension (pg/us^2 = mN/m), 0 = off
  double mu_newton;        // newtonian viscous stress: dynamic viscosity (pg/(um us) = mPa s), 0 = off
  int tension_conserve;    // 0: plain CSF; 1: its net force removed (momentum conserved); 2: also its net torque
  int tension_layer;       // 1: curvature carried to every particle (model layer), 0: reliable normals only
  int tension_surface;     // layer model: 1: each source's curvature referred to the surface (keyword surface)
  int tension_own_side;    // left out of the curvature: 1 pairs with opposed unit normals (keyword ownside),
                          // 2 those that also face each other across liquid (sheetfaces)
  int tension_smooth;      // layer model: 1: the curvature's unit normals from the same-side Shepard sum of
                          // the colour gradient (keyword smoothnormals)
  int reinit_every;        // summation re-initialisation interval in steps (0 = off)
  int reinit_mode;         // REINIT_SUM (paper Eq. 5), REINIT_SHEPARD, REINIT_MLS (paper Eq. 6)
  double xsph_eps;         // XSPH (paper Eq. 7) coefficient eps' (0 = off)
  double shift_coeff;      // particle shifting coefficient A (0 = off): dr = -A h U dt grad C
  double shift_uref;       // its reference speed U (um/us)
  double shift_threshold;  // free-surface candidates: smallest eigenvalue of B below this
  double shift_dp;         // the initial spacing (um): W(dp) of the tensile correction, the cap
  int shift_sheet;         // keyword sheet: where the liquid is thinner than the kernel, B's deficient
                           // directions are the ones the shift keeps out of (not only the colour gradient's)
  double courant_max;      // stop when dt (c + |v|) / courant_dx exceeds this (0 = off)
  double courant_dx;       // particle spacing for that check (um)
  double mach_max;         // stop when |v| / c_ref exceeds this (0 = off)
  double rho_cav;          // fix sph/drops keeps the continuity equation from lowering rho below this (0 = off)
  int store_state;         // keep each evaluation's vest, rho, esph in the per-atom properties below
  int resume_pending;      // the first setup evaluates the stored state, not the current one

  // --- per type-pair ------------------------------------------------------
  double **cut;        // kernel support radius H (um) = LAMMPS cutoff
  double **hsmooth;    // smoothing length h of the kernel with support cut (um)
  double **inv_wdp;    // 1 / W(astress_dp) for the artificial stress
  double **inv_cut;    // 1 / H
  double **delta_pre;  // 2 delta h c_ref of the delta-SPH term

  // --- EOS table: uniform grid in rho, cubic Hermite per interval ----------
  int ntab;
  double rho_lo, rho_hi, drho_tab, inv_drho_tab;
  double rho_ref;          // reference density from the table header
  double c_ref;            // sound speed at rho_ref, e = e_ref (um/us)
  // per interval k, for f in {P_ref, Gamma, e_ref}: f(t) = a0 + t (a1 + t (a2 + t a3))
  std::vector<double> coef;    // ntab-1 intervals x 12 coefficients

  // --- per-atom work arrays (owned + ghost) --------------------------------
  int nmax;
  double *pressure;       // P_i (kPa), exposed to fix pair / dumps
  double *rho_sum;        // summation density accumulator
  double *vol_sum;        // Shepard denominator sum_j (m_j/rho_j) W_ij
  double **cgrad;         // colour gradient n_i (1/um), CSF
  double **nhat;          // unit normal n_i/|n_i| where reliable, else 0
  double **bmat;          // first-moment matrix B_i (6 components, symmetric)
  double **gmat;          // normal-difference tensor G_i (9 components)
  double *curv;           // curvature kappa_i (1/um); with the layer model, then its Shepard average
  double *curv_has;       // 1 where kappa_i was computed (a reliable normal, neighbours spanning 3-D), else 0
  double **visc_sum;      // newtonian: B (6) and D (9) of the velocity gradient
  double **visc_tau;      // newtonian: T_i / rho_i^2, T = mu (L^T - 2/3 tr L I) (9, row-major)
  double **kbar_sum;      // layer model: sum_j V_j W_ij K_j kappa_j and sum_j V_j W_ij K_j
  double *colour;         // tension_surface: the colour sum_j V_j W_ij, j = i included
  std::vector<double> depth_table;    // tension_surface: the kernel's half-space colour phi(u), u = -1..1
  double **shift_sum;     // shifting gradient, colour gradient, B (SHIFT_NSUM per atom)
  double **shift_normal;  // outward unit normal of free-surface candidates, else 0
  double **shift_dr;      // the shift of the last evaluation (um)
  double *surface_flag;   // 0 inside, 1 near the free surface, 2 at it (the scan found it open)
  double *shift_covered;  // neighbours in a candidate's outward cone
  double **shift_inv_wdp; // 1 / W(shift_dp) per type pair
  double **xsph_dv;       // XSPH correction (eps'/2) sum_j m_j/rho_ij (v_j - v_i) W_ij (um/us)
  double **mls_sum;       // MLS re-initialisation: moment matrix (10) and mass moments (4)
  bigint mls_fallbacks;   // atoms re-initialised by Shepard since the start, MLS ill-conditioned
  bigint mls_warned_at;   // the count at the last warning (warned again when it doubles)
  int comm_mode;
  // the heating by term (fix pair ... sph/tabeos heat 1): on a step fix pair triggers (heat_flag), each
  // atom's desph split into HEAT_NCOL columns, pressure work, artificial viscosity, viscous stress
  // (Morris's term and the rest of the newtonian stress), artificial stress (pg um^2/us^3 a particle)
  int heat_flag;
  int heat_nmax;
  double **heat;
  void heat_by_term();                        // the columns (the newtonian remainder viscous_stress adds), reverse comm
  template <int KERNEL> void heat_terms();

  struct TableValues {
    double pref, dpref, gam, dgam, eref, deref;    // P_ref, Gamma, e_ref and their d/drho
  };
  TableValues lookup(double rho) const;
  static double sound_speed_sq(const TableValues &v, double rho, double e, double p);

  void allocate();
  void read_table(const std::string &file);
  void grow_peratom();
  void eos_peratom(int nall);
  void reinit_density();
  template <int KERNEL> void reinit_density_k();
  template <int KERNEL> void reinit_density_mls();
  void xsph_velocity();
  void shift_positions();
  template <int KERNEL> void shift_positions_k();
  template <int KERNEL> void xsph_velocity_k();
  // one pair within the cutoff, as the passes after the pair loop see it: r_ij = x_i - x_j, |r_ij|,
  // the kernel's F = (dW/dr)/r and W, j, and whether j's share is accumulated here (newton on, or j owned)
  struct PairGeom {
    double dx, dy, dz, r, F, W;
    int j, to_j;
    double set_separation(const double *xi, const double *xj);    // dx, dy, dz; returns |r_ij|^2
    template <int KERNEL> void set_kernel(double rsq, double iH);   // r, F, W
  };
  std::vector<PairGeom> pgeom;    // the pairs of this evaluation, atom by atom in neighbour-list order
  std::vector<int> pgeom_first;   // pgeom_first[ii] .. pgeom_first[ii + 1]: the pairs of ilist[ii]
  bool pgeom_valid;               // pgeom holds this evaluation's pairs (reset at the start of compute)
  template <int KERNEL> void build_pair_geometry();
  // the records pay where two or more passes walk the pairs each step (the viscous stress two, surface
  // tension one, three with the layer model, XSPH one, shifting two); with one, or with the density
  // re-initialisation alone (once every reinit_every steps), writing them costs more than they save
  // (the water-terms benchmark's reliable-model row, one pass, ran 0.81x with them, 2026-12-22)
  bool keeps_pair_records() const
  {
    const int passes = (mu_newton > 0.0 ? 2 : 0) + (tension_sigma > 0.0 ? (tension_layer ? 3 : 1) : 0) +
                       (xsph_eps > 0.0 ? 1 : 0) + (shift_coeff > 0.0 ? 2 : 0);
    return passes >= 2;
  }
  template <int KERNEL, typename PerAtom, typename PerPair> void each_pair(PerAtom &&on_atom, PerPair &&on_pair);
  void viscous_stress();    // the newtonian viscous stress: gradient, stress, force
  template <int KERNEL> void viscous_stress_k();
  void surface_terms();    // normals (summed by the pair loop), curvature, force
  void surface_normals();
  template <int KERNEL> void surface_smooth_normals();
  template <int KERNEL> void surface_curvature();
  template <int KERNEL> void surface_curvature_layer();
  template <int KERNEL> void surface_moments();
  template <int KERNEL> void build_depth_table();
  double depth_from_colour(double c, double H) const;
  bool other_side(int i, int j, double dx, double dy, double dz) const;    // ownside / sheetfaces
  void surface_force();
  int state_index[5];      // atom->dvector indices of d_tabeos_{vx,vy,vz,rho,esph}
  void find_state();
  void check_limits(int nlocal);    // Courant and Mach numbers
  // the terms of the pair loop, as bits; FEAT_RUNTIME: tested at run time
  enum { FEAT_AV = 1, FEAT_ASTRESS4 = 2, FEAT_DELTA = 4, FEAT_MORRIS = 8, FEAT_COLOUR = 16, FEAT_ALL = 31 };
  static constexpr int FEAT_RUNTIME = -1;
  int features() const;
  void run_pair_loop(int feat);    // the loop of this kernel and set of terms
  template <int KERNEL> void run_pair_loop_k(int feat);
  template <int KERNEL, bool ONETYPE, int FEAT> void pair_loop();
  template <int KERNEL, std::size_t... F>
  static constexpr std::array<void (PairSPHTabEOS::*)(), sizeof...(F)> pair_loop_table(std::index_sequence<F...>);
  // the pair loop's packed per-atom state and accumulators (owned + ghost)
  // what pass 1 reads of a neighbour, one cache line: position, velocity, density, sound speed
  struct alignas(64) PairAtom {
    double x, y, z, vx, vy, vz, rho, c;
  };
  // what the rest of the pair reads: mass, volume m/rho, P/rho^2, artificial stress R
  struct alignas(32) PairEOS {
    double m, vol, pr, R;
  };
  struct alignas(64) PairAcc {
    double fx, fy, fz, drho, desph, cgx, cgy, cgz;    // cg: the CSF colour gradient
  };
  // r_ij = x_i - x_j, |r_ij|^2 (returned) and dv.dr = (v_i - v_j) . r_ij of two packed atoms
  static double separation(const PairAtom &a, const PairAtom &b, double &dx, double &dy, double &dz, double &dvdr)
  {
    dx = a.x - b.x;
    dy = a.y - b.y;
    dz = a.z - b.z;
    dvdr = dx * (a.vx - b.vx) + dy * (a.vy - b.vy) + dz * (a.vz - b.vz);
    return dx * dx + dy * dy + dz * dz;
  }
  std::vector<PairAtom> patom;
  std::vector<PairEOS> peos;
  std::vector<PairAcc> pacc;
  static constexpr int CHUNK = 64;    // listed neighbours per chunk of the three-pass loop
  // the three-pass loop's slots for one chunk: on the stack, one base address for all rows
  struct alignas(64) Slots {
    double rsq[CHUNK], dvdr[CHUNK], csum[CHUNK], rhosum[CHUNK];
    double wfd[CHUNK], w[CHUNK], av[CHUNK];
    int j[CHUNK];
  };
  void store_evaluated_state();
  void swap_in_stored_state(int nall, std::vector<double> &saved);
  double kernel_w(double r, double h) const;
  double smoothing_length(double H) const;
};

}    // namespace LAMMPS_NS

#endif
