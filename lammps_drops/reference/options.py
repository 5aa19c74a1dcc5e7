"""The reference solver's options: one field for each keyword of ``pair_style sph/tabeos``."""
from __future__ import annotations

from dataclasses import dataclass

from ..errors import ScenarioError
from ..scenario import REINIT_MODES, TENSION_MODELS
from .kernels import KERNELS


@dataclass(frozen=True)
class PairOptions:
    """Every option of the pair style (docs/equations.md), micro units.

    support_um       H, the kernel support radius (pair_coeff cutoff), um
    kernel           cubic | lucy | wendland
    alpha, beta      Monaghan artificial viscosity (``artificial``)
    mu               Morris physical viscosity (``morris``), pg/(um us) = mPa s
    mu_newton        the Newtonian viscous stress's viscosity (``newtonian``), pg/(um us) = mPa s
    csound_mps       None: local EOS sound speed; a number: that constant (m/s)
    astress_eps, astress_n, astress_dp_um   artificial stress (``astress``)
    delta            delta-SPH coefficient (``delta``)
    tension          CSF surface tension (``tension``), pg/us^2 = mN/m
    tension_model    its force model, layer | reliable (docs/equations.md)
    tension_conserve 0: plain CSF, 1: its net force taken off again (``conserve``), 2: and its net
                     torque (``conserve_torque``)
    tension_surface  layer model: each source's curvature referred to the surface (``surface``)
    tension_own_side pairs with opposed unit normals left out of the curvature (``ownside``: a thin
                     sheet's faces each get their own)
    tension_sheet_faces  only those opposed pairs that face each other across liquid (``sheetfaces``)
    tension_smooth_normals  the curvature's unit normals from the same-side Shepard-smoothed colour
                     gradient (``smoothnormals``)
    reinit_every, reinit_mode   density re-initialisation every N steps, sum | shepard | mls
    xsph_eps         XSPH coefficient eps' of the paper's Eq. 7 (``xsph``; 0 = off)
    shift_coeff, shift_uref_mps, shift_threshold, shift_dp_um   particle shifting (``shift``; A 0 = off)
    shift_sheet_normal  where the liquid is thinner than the kernel, the projection's normal from the
                     moment matrix's deficient directions (``shift ... sheet``)
    cavitation_rho   the continuity equation does not lower a density below this (``cavitation``,
                     pg/um^3; 0 = off): the tension limit's (eos.TensionLimitedEOS.cavitation_density)
    rho_min, rho_max the EOS table range (pg/um^3); a density outside stops the run, as in LAMMPS
    """

    support_um: float
    kernel: str = "cubic"
    alpha: float = 0.0
    beta: float = 0.0
    mu: float = 0.0
    mu_newton: float = 0.0
    csound_mps: float | None = None
    astress_eps: float = 0.0
    astress_n: float = 4.0
    astress_dp_um: float = 0.0
    delta: float = 0.0
    tension: float = 0.0
    tension_model: str = "layer"
    tension_conserve: int = 0
    tension_surface: bool = False
    tension_own_side: bool = False
    tension_sheet_faces: bool = False
    tension_smooth_normals: bool = False
    reinit_every: int = 0
    reinit_mode: str = "shepard"
    xsph_eps: float = 0.0
    shift_coeff: float = 0.0
    shift_uref_mps: float = 1.0
    shift_threshold: float = 0.95
    shift_dp_um: float = 1.0
    shift_sheet_normal: bool = False
    cavitation_rho: float = 0.0
    rho_min: float = 0.0
    rho_max: float = float("inf")

    def __post_init__(self):
        def bad(field, value, allowed):
            raise ScenarioError(f"reference options: {field} = {value!r}: {allowed}")

        if not self.support_um > 0:
            bad("support_um", self.support_um, "must be > 0")
        if self.kernel not in KERNELS:
            bad("kernel", self.kernel, f"allowed: {', '.join(KERNELS)}")
        for name in ("alpha", "beta", "mu", "mu_newton", "astress_eps", "delta", "tension", "xsph_eps"):
            if not getattr(self, name) >= 0:
                bad(name, getattr(self, name), "must be >= 0")
        if self.csound_mps is not None and not self.csound_mps > 0:
            bad("csound_mps", self.csound_mps, "must be None (local) or > 0")
        if self.astress_eps > 0 and not (self.astress_n > 0 and 0 < self.astress_dp_um < self.support_um):
            bad("astress", (self.astress_n, self.astress_dp_um), "needs N > 0 and 0 < DP < support_um")
        if self.shift_coeff < 0 or (self.shift_coeff > 0 and not (self.shift_uref_mps > 0 and 0 < self.shift_threshold <= 1
                                                                and self.shift_dp_um > 0)):
            bad("shift", (self.shift_coeff, self.shift_uref_mps, self.shift_threshold, self.shift_dp_um),
                "needs A >= 0, U > 0, 0 < THRESHOLD <= 1, DP > 0")
        if self.mu and self.mu_newton:
            bad("mu_newton", self.mu_newton, "give mu (Morris) or mu_newton (Newtonian stress), not both")
        if self.tension_model not in TENSION_MODELS:
            bad("tension_model", self.tension_model, f"allowed: {', '.join(TENSION_MODELS)}")
        if self.tension_surface and self.tension_model != "layer":
            bad("tension_surface", self.tension_surface, "the surface-referred curvature needs tension_model 'layer'")
        if not self.cavitation_rho >= 0:
            bad("cavitation_rho", self.cavitation_rho, "must be >= 0 (0 = off)")
        if self.reinit_every < 0:
            bad("reinit_every", self.reinit_every, "must be >= 0 steps")
        if self.reinit_mode not in REINIT_MODES:
            bad("reinit_mode", self.reinit_mode, f"allowed: {', '.join(REINIT_MODES)}")

    @classmethod
    def from_scenario(cls, scenario) -> "PairOptions":
        """The options the deck gives sph/tabeos for this scenario (sph/taitwater mapped onto them)."""
        num, mat = scenario.numerics, scenario.material
        eos = scenario.eos()
        table = dict(rho_min=num.table_rho_min * eos.rho0, rho_max=num.table_rho_max * eos.rho0)
        if num.pair_style == "tabeos":
            return cls(support_um=num.support_um, kernel=num.kernel, alpha=num.alpha, beta=num.beta,
                       mu=mat.viscosity_mpas if num.viscosity_form == "morris" else 0.0,
                       mu_newton=mat.viscosity_mpas if num.viscosity_form == "newtonian" else 0.0, astress_eps=num.astress_eps, astress_n=num.astress_n,
                       astress_dp_um=num.spacing_um, delta=num.delta, tension=mat.surface_tension,
                       tension_model=num.tension_model, tension_conserve={"remove": 1, "remove_torque": 2}.get(num.tension_net_force, 0),
                       tension_surface=num.tension_curvature == "surface",
                       tension_own_side=num.tension_own_side,
                       tension_sheet_faces=num.tension_sheet_faces,
                       tension_smooth_normals=num.tension_smooth_normals, reinit_every=num.reinit_every,
                       reinit_mode=num.reinit_mode, xsph_eps=num.xsph_eps, shift_coeff=num.shifting,
                       shift_uref_mps=scenario.largest_expected_speed_mps(), shift_threshold=num.surface_threshold,
                       shift_dp_um=num.spacing_um, shift_sheet_normal=num.shift_sheet_normal,
                       cavitation_rho=scenario.cavitation_density() or 0.0, **table)
        if num.pair_style == "sph/taitwater":
            # LAMMPS's style: Lucy kernel, Tait EOS, artificial viscosity with the constant c0, nothing else
            return cls(support_um=num.support_um, kernel="lucy", alpha=num.alpha,
                       csound_mps=float(getattr(eos, "c0_ref", eos.c0)))
        raise ScenarioError(f"numerics.pair_style = {num.pair_style!r}: the reference engine implements "
                            "'tabeos' and 'sph/taitwater'")
