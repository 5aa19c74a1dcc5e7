"""Analytic equations of state (micro units: rho pg/um^3, e um^2/us^2, P kPa, c um/us).

Derivatives with respect to rho, needed for the table's cubic Hermite data and
for the sound speed, are taken by complex-step differentiation,
f'(x) = Im f(x + i h) / h with h = 1e-30, which is exact to round-off for the
analytic pieces (no subtraction, so no cancellation).  Piecewise EOS choose
their branch from the real part of the density, so a node at rho0 sees the
branch of the side it belongs to.
"""
from __future__ import annotations

from dataclasses import dataclass, asdict
from typing import ClassVar

import numpy as np

from ..errors import EOSError

_H_CS = 1e-30  # complex-step size (relative to O(1) densities)


def _cs_derivative(fun, rho):
    rho = np.asarray(rho, dtype=float)
    return np.imag(fun(rho + 1j * _H_CS)) / _H_CS


@dataclass(frozen=True)
class EOS:
    """Base class: subclasses define p_ref, gamma and e_ref as functions of rho."""

    rho0: float = 1.0  # reference density (pg/um^3)
    name: ClassVar[str] = "eos"

    # --- reference curves; accept complex arrays (complex-step derivatives) ---
    def p_ref(self, rho):  # kPa
        raise NotImplementedError

    def gamma(self, rho):  # dimensionless Grueneisen parameter
        return 0.0 * rho

    def e_ref(self, rho):  # um^2/us^2
        return 0.0 * rho

    # --- derived ---------------------------------------------------------
    def dp_ref(self, rho):
        return _cs_derivative(self.p_ref, rho)

    def dgamma(self, rho):
        return _cs_derivative(self.gamma, rho)

    def de_ref(self, rho):
        return _cs_derivative(self.e_ref, rho)

    def pressure(self, rho, e=None):
        """P(rho, e) in kPa; e defaults to the reference curve e_ref(rho)."""
        rho = np.asarray(rho, dtype=float)
        if e is None:
            return np.real(self.p_ref(rho)) + 0.0 * rho
        return np.real(self.p_ref(rho) + self.gamma(rho) * rho * (np.asarray(e) - self.e_ref(rho)))

    def sound_speed_sq(self, rho, e=None):
        """c^2 = (dP/drho)_e + (P/rho^2) (dP/de)_rho, in (um/us)^2."""
        rho = np.asarray(rho, dtype=float)
        er = np.real(self.e_ref(rho)) + 0.0 * rho
        e = er if e is None else np.asarray(e, dtype=float)
        g = np.real(self.gamma(rho)) + 0.0 * rho
        de = e - er
        p = self.pressure(rho, e)
        return (self.dp_ref(rho) + (g + rho * self.dgamma(rho)) * de
                - g * rho * self.de_ref(rho) + p * g / rho)

    def sound_speed(self, rho, e=None):
        c2 = self.sound_speed_sq(rho, e)
        if np.any(~(c2 > 0)):
            raise EOSError(f"{self.name}: c^2 <= 0 at some of the requested states")
        return np.sqrt(c2)

    @property
    def c0(self) -> float:
        """Sound speed at rho0 on the reference curve (um/us)."""
        return float(np.sqrt(self.sound_speed_sq(np.array([self.rho0]))[0]))

    @property
    def nodes(self) -> tuple[float, ...]:
        """Densities where the EOS changes branch; a table must have a node there."""
        return ()

    def params(self) -> dict:
        d = asdict(self)
        d["name"] = self.name
        return d


@dataclass(frozen=True)
class PolynomialEOS(EOS):
    """The paper's EOS (Acevedo-Malave 2013, Eqs. 18-19), mu = rho/rho0 - 1:

    P = A1 mu + A2 mu^2 + A3 mu^3   for mu > 0 (compression)
    P = C1 mu + C2 mu^2             for mu <= 0 (tension)

    Defaults are the paper's water constants in kPa (A1 = C1 = 2.20e6, A2 = 9.54e6,
    A3 = 1.46e7, C2 = 0), rho0 = 1 pg/um^3 (1000 kg/m^3).  Gamma = 0.
    """

    A1: float = 2.20e6
    A2: float = 9.54e6
    A3: float = 1.46e7
    C1: float = 2.20e6
    C2: float = 0.0
    name: ClassVar[str] = "polynomial"

    def p_ref(self, rho):
        mu = rho / self.rho0 - 1.0
        comp = self.A1 * mu + self.A2 * mu**2 + self.A3 * mu**3
        tens = self.C1 * mu + self.C2 * mu**2
        return np.where(np.real(mu) > 0, comp, tens)

    @property
    def nodes(self):
        return (self.rho0,)


@dataclass(frozen=True)
class TaitEOS(EOS):
    """Tait EOS as in LAMMPS's sph/taitwater: P = B ((rho/rho0)^gamma - 1),
    B = c0^2 rho0 / gamma, with gamma = 7 there.  Gamma (Grueneisen) = 0."""

    c0_ref: float = 1483.2  # um/us (sqrt(A1/rho0) of the paper's constants)
    exponent: float = 7.0
    name: ClassVar[str] = "tait"

    def p_ref(self, rho):
        B = self.c0_ref**2 * self.rho0 / self.exponent
        return B * ((rho / self.rho0) ** self.exponent - 1.0)


@dataclass(frozen=True)
class ShockMieGruneisenEOS(EOS):
    """Shock Mie-Grueneisen EOS with a linear Us-up Hugoniot, mu = rho/rho0 - 1:

    P_H = rho0 c^2 mu (1 + mu) / (1 - (s - 1) mu)^2    (mu > 0),   rho0 c^2 mu  (mu <= 0)
    e_H = P_H mu / (2 rho0 (1 + mu))                    (Rankine-Hugoniot energy)
    Gamma rho = Gamma0 rho0                             (so Gamma = Gamma0 rho0 / rho)
    P   = P_H + Gamma rho (e - e_H)

    The defaults (c = 1483.2 um/us, s = 1.79, Gamma0 = 0.1) are illustrative water-like
    values for testing the energy term, not a fitted water EOS.
    """

    c_bulk: float = 1483.2
    s: float = 1.79
    gamma0: float = 0.1
    name: ClassVar[str] = "shock-mg"

    def _mu(self, rho):
        return rho / self.rho0 - 1.0

    def p_ref(self, rho):
        mu = self._mu(rho)
        k = self.rho0 * self.c_bulk**2
        comp = k * mu * (1.0 + mu) / (1.0 - (self.s - 1.0) * mu) ** 2
        return np.where(np.real(mu) > 0, comp, k * mu)

    def gamma(self, rho):
        return self.gamma0 * self.rho0 / rho

    def e_ref(self, rho):
        mu = self._mu(rho)
        return self.p_ref(rho) * mu / (2.0 * self.rho0 * (1.0 + mu))

    @property
    def nodes(self):
        return (self.rho0,)


#: below the floor the limited EOS keeps this fraction of its base EOS's dP/drho, so that c^2 > 0
#: everywhere (a flat pressure would make it 0, and the table's cubic interpolation slightly negative)
FLOOR_RESIDUAL_SLOPE = 1e-3


@dataclass(frozen=True)
class TensionLimitedEOS(EOS):
    """A barotropic EOS (Gamma = 0) whose tension is limited: P_ref is the base EOS's down to
    half the floor, P_ref >= floor_kpa / 2, and below that bends over smoothly to the floor,

        P = P_k + (1 - s) (P_f - P_k) (1 - exp(-(P_b - P_k) / (P_f - P_k))) + s (P_b - P_k),   P_b < P_k

    with P_b the base pressure, P_f = floor_kpa < 0, P_k = P_f / 2 and s = FLOOR_RESIDUAL_SLOPE:
    continuous with its first derivative at P_k, approaching P_f (less s (P_f - P_k)) and then
    falling at s times the base's slope.  The pressure is still a function of rho alone, so the SPH energy equation
    integrates its work exactly as for the base EOS.  Why (docs/equations.md, "Tension limit"):
    a ligament one or two particles thick cannot thin any further, so when it is stretched its
    particles move apart, the continuity density falls, and the weakly compressible liquid pulls
    back with a tension hundreds of times the flow's dynamic pressure, stores it as elastic energy,
    and releases it as it snaps (validation/collisions/REPORT.md)."""

    base: EOS | None = None
    floor_kpa: float = -1.0
    name: ClassVar[str] = "tension-limited"

    def __post_init__(self):
        if not isinstance(self.base, (TaitEOS, PolynomialEOS)):
            raise EOSError(f"a tension limit needs a barotropic base EOS (tait or the paper's polynomial), "
                           f"not {type(self.base).__name__}")
        if not (np.isfinite(self.floor_kpa) and self.floor_kpa < 0):
            raise EOSError(f"floor_kpa = {self.floor_kpa!r}: must be a negative pressure (kPa)")
        object.__setattr__(self, "rho0", self.base.rho0)

    def p_ref(self, rho):
        pb = self.base.p_ref(rho)
        pf = self.floor_kpa
        pk = 0.5 * pf
        below = np.real(pb) < pk
        depth = np.where(below, (pb - pk) / (pf - pk), 0.0)  # >= 0; 0 above the knee (no overflow there)
        sl = FLOOR_RESIDUAL_SLOPE
        bent = pk + (1.0 - sl) * (pf - pk) * (1.0 - np.exp(-depth)) + sl * (pb - pk)
        return np.where(below, bent, pb)

    @property
    def nodes(self):
        return self.base.nodes

    def cavitation_density(self) -> float | None:
        """The density (pg/um^3) where the base pressure is twice the floor, the limited one within
        3 % of it (1 - exp(-3)): below it the liquid breaks rather than stretches, and the integrator
        keeps the continuity equation from lowering a density further (pair style keyword
        cavitation); None where the base EOS never pulls that hard (its tension at 0.01 rho0)."""
        from scipy.optimize import brentq

        def gap(r):
            return float(np.real(self.base.p_ref(np.array([r])))[0]) - 2.0 * self.floor_kpa

        lo = 0.01 * self.rho0
        if gap(lo) > 0:
            return None
        return brentq(gap, lo, self.rho0, xtol=1e-14 * self.rho0)

    def params(self) -> dict:
        return {"name": self.name, "floor_kpa": self.floor_kpa, "base": self.base.params()}


_REGISTRY = {"polynomial": PolynomialEOS, "paper": PolynomialEOS, "tait": TaitEOS,
             "shock-mg": ShockMieGruneisenEOS}
#: names accepted by :func:`make_eos` ("paper" is the polynomial EOS with the paper's constants)
EOS_NAMES = tuple(_REGISTRY)


def make_eos(name: str, **params) -> EOS:
    """Build an EOS by name; unknown names or parameters raise EOSError naming what is allowed."""
    try:
        cls = _REGISTRY[name]
    except KeyError:
        raise EOSError(f"unknown EOS {name!r}; allowed: {', '.join(EOS_NAMES)}") from None
    allowed = {f for f in cls.__dataclass_fields__}
    bad = set(params) - allowed
    if bad:
        raise EOSError(f"EOS {name!r} has no parameter(s) {sorted(bad)}; allowed: {sorted(allowed)}")
    try:
        return cls(**{k: float(v) for k, v in params.items()})
    except (TypeError, ValueError) as exc:
        raise EOSError(f"EOS {name!r}: bad parameter value ({exc})") from None
