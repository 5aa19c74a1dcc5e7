"""Linear theory of a free viscous drop's shape oscillations, to set the oscillating-drop runs beside.

Rayleigh's frequency and Lamb's decay rate are the limits of small viscosity.  A 10 um water drop
is not in that limit (Ohnesorge number on the radius mu / sqrt(rho sigma R) = 0.053): its l = 2
mode decays at 0.87 of Lamb's rate.  This module solves the linearised problem exactly.

- :func:`normal_mode`: the complex rate s of the least damped mode, a root of the dispersion relation
  of a drop in vacuum (Reid 1960; Chandrasekhar 1961, ch. XI; Miller & Scriven 1968).
- :class:`InitialValueSolution`: the surface displacement after a start from a sphere with the
  mode's irrotational straining flow, as the capillary study's runs start.  It is the Laplace
  transform of the linear problem inverted by residues: the oscillating pair plus the real, purely
  viscous poles (Prosperetti 1977, 1980 solved the same initial-value problem another way).

Everything here is dimensionless: lengths in the radius R, time in the capillary time
t_c = sqrt(rho R^3 / sigma) (:func:`capillary_time_us`), and viscosity as ``oh`` = nu sqrt(rho / (sigma R)).

The velocity inside is u = grad phi + curl curl (r psi), with phi = a r^l P_l the irrotational part
(its pressure is -rho s phi) and psi = b j_l(q r) P_l the vortical one, q^2 = -s / nu.  The surface
r = R + zeta P_l carries three conditions: kinematic s zeta = u_r, no tangential stress, and the
normal stress -p + 2 mu du_r/dr = -sigma (l - 1)(l + 2) zeta / R^2.  Checked limits (tests): Lamb's
(l - 1)(2 l + 1) nu / R^2 as oh -> 0, the Stokes-flow relaxation rate 20/19 sigma / (mu R) of l = 2
as oh -> infinity (Rallison 1984's viscous drop), and the initial conditions recovered by the
residue sum (zeta(0) = 0, zeta'(0) = l a0).
"""
from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq
from scipy.special import spherical_jn

#: the real (viscous) poles are summed up to q R = this: at the first dump of an oscillation run
#: (t > 0.01 t_c) and oh > 1e-3 their terms carry exp(-oh 200^2 0.01) < 2e-18
_QR_MAX = 200.0


def capillary_time_us(radius_um: float, density_pg_per_um3: float, surface_tension_pg_per_us2: float) -> float:
    """t_c = sqrt(rho R^3 / sigma) in us (micro units: rho in pg/um^3, sigma in pg/us^2 = mN/m)."""
    return math.sqrt(density_pg_per_um3 * radius_um**3 / surface_tension_pg_per_us2)


def ohnesorge_radius(viscosity_pg_per_um_us: float, radius_um: float, density_pg_per_um3: float,
                     surface_tension_pg_per_us2: float) -> float:
    """oh = mu / sqrt(rho sigma R), the Ohnesorge number on the radius (1/sqrt(2) of the one on the diameter)."""
    return viscosity_pg_per_um_us / math.sqrt(density_pg_per_um3 * surface_tension_pg_per_us2 * radius_um)


def rayleigh_omega(l: int = 2) -> float:
    """Rayleigh's frequency sqrt(l (l - 1)(l + 2)) in 1/t_c (inviscid)."""
    return math.sqrt(l * (l - 1) * (l + 2))


def lamb_rate(oh: float, l: int = 2) -> float:
    """Lamb's decay rate (l - 1)(2 l + 1) nu / R^2 in 1/t_c (the limit oh -> 0)."""
    return (l - 1) * (2 * l + 1) * oh


def _terms(s, oh: float, l: int):
    """(numerator, determinant) of the transformed displacement zeta^(s) = num / det for a start
    from a sphere with a unit irrotational amplitude a0 = 1.  Both are entire in s away from 0."""
    s = np.asarray(s, dtype=complex)
    x = np.sqrt(-s / oh)
    j = spherical_jn(l, x)
    dj = spherical_jn(l, x, derivative=True)
    k = (l - 1) * (l + 2)
    # unknowns: P = a + a0/s (the whole irrotational amplitude: u0/s solves the transformed
    # equations with u0 harmonic) and b.  Rows: tangential stress, normal stress.
    m11 = 2.0 * (l - 1)
    m12 = (2 * l * l + 2 * l - 2 - x * x) * j - 2 * x * dj
    m21 = s + 2 * oh * l * (l - 1) + k * l / s
    m22 = 2 * oh * l * (l + 1) * (x * dj - j) + k * l * (l + 1) * j / s
    det = m11 * m22 - m12 * m21
    num = (-l * m12 + l * (l + 1) * j * m11) / s
    return num, det


def _newton(oh: float, l: int, s: complex) -> complex:
    for _ in range(200):
        f = _terms(s, oh, l)[1]
        h = 1e-7 * (1 + abs(s))
        step = f / ((_terms(s + h, oh, l)[1] - f) / h)
        s = s - complex(step)
        if abs(step) < 1e-14 * (1 + abs(s)):
            return s
    raise ArithmeticError(f"normal mode l = {l}, oh = {oh}: Newton did not converge")


def normal_mode(oh: float, l: int = 2) -> complex:
    """The least damped mode's rate s = -beta + i omega_d in 1/t_c, for 0 < oh < 0.7 (l = 2 stops
    oscillating near oh = 0.77).  Continued from Lamb's limit in small steps of oh."""
    if not 0 < oh < 0.7:
        raise ValueError(f"oh = {oh}: the oscillating mode is followed for 0 < oh < 0.7")
    s = complex(-lamb_rate(1e-4, l), rayleigh_omega(l))
    for o in np.geomspace(1e-4, oh, 12) if oh > 1e-4 else [oh]:
        s = _newton(float(o), l, s)
    return s


def _residue(s: complex, oh: float, l: int) -> complex:
    h = 1e-6 * (1 + abs(s))
    num, _ = _terms(s, oh, l)
    ddet = (_terms(s + h, oh, l)[1] - _terms(s - h, oh, l)[1]) / (2 * h)
    return complex(num / ddet)


def _real_poles(oh: float, l: int) -> np.ndarray:
    """The viscous modes: real negative s = -oh x^2, x the sign changes of the determinant."""
    xs = np.linspace(1e-3, _QR_MAX, 100_000)
    f = _terms(-oh * xs * xs, oh, l)[1].real
    roots = []
    for i in np.nonzero(np.sign(f[:-1]) != np.sign(f[1:]))[0]:
        xr = brentq(lambda x: float(_terms(-oh * x * x, oh, l)[1].real), xs[i], xs[i + 1], xtol=1e-14)
        roots.append(-oh * xr * xr)
    return np.array(roots)


class InitialValueSolution:
    """zeta(t) of a drop started as a sphere with the irrotational mode flow grad(a0 r^l P_l), a0 = 1:
    the residue sum over the oscillating pair and the viscous poles.  ``zeta(t)`` in units of a0 t_c / R^(l-2)."""

    def __init__(self, oh: float, l: int = 2):
        self.oh, self.l = oh, l
        self.mode = normal_mode(oh, l)
        self.mode_residue = _residue(self.mode, oh, l)
        self.real_poles = _real_poles(oh, l)
        self.real_residues = np.array([_residue(complex(p), oh, l).real for p in self.real_poles])

    def zeta(self, t) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        z = 2.0 * (self.mode_residue * np.exp(self.mode * t)).real
        return z + np.exp(np.multiply.outer(t, self.real_poles)) @ self.real_residues

    def zeta_rate(self, t) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        z = 2.0 * (self.mode * self.mode_residue * np.exp(self.mode * t)).real
        return z + np.exp(np.multiply.outer(t, self.real_poles)) @ (self.real_poles * self.real_residues)
