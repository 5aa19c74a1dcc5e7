"""The three SPH kernels of docs/equations.md, vectorised over pairs.

H is the support radius (the LAMMPS pair_coeff cutoff), s = r/H, and every kernel
is zero for s >= 1.  ``w(r, H)`` is W (um^-3) and ``f(r, H)`` is F = (1/r) dW/dr
(um^-5), finite at r = 0.  Both return exactly 0 beyond the support, so a pair
list with a skin needs no masking.
"""
from __future__ import annotations

import math

import numpy as np

KERNELS = ("cubic", "lucy", "wendland")


class Kernel:
    """Base class; subclasses define ``w`` and ``f``."""

    name = "kernel"

    def smoothing_length(self, H: float) -> float:
        """h (um): H/2 for the cubic spline and Wendland (support 2h), H for Lucy."""
        return 0.5 * H

    def w(self, r, H: float):
        raise NotImplementedError

    def f(self, r, H: float):
        raise NotImplementedError


class CubicSpline(Kernel):
    """Monaghan's cubic B-spline, q = 2s: sigma [1 - 1.5 q^2 + 0.75 q^3] (q < 1),
    sigma 0.25 (2 - q)^3 (1 <= q < 2), sigma = 8/(pi H^3)."""

    name = "cubic"

    def w(self, r, H):
        q = 2.0 * np.asarray(r) / H
        sigma = 8.0 / (math.pi * H**3)
        u = np.maximum(2.0 - q, 0.0)
        inner = 1.0 - 1.5 * q * q + 0.75 * q * q * q
        return sigma * np.where(q < 1.0, inner, 0.25 * u * u * u)

    def f(self, r, H):
        q = 2.0 * np.asarray(r) / H
        sigma = 8.0 / (math.pi * H**3)
        iH2 = 1.0 / (H * H)
        u = np.maximum(2.0 - q, 0.0)
        inner = 4.0 * iH2 * (-3.0 + 2.25 * q)
        outer = -3.0 * iH2 * u * u / np.maximum(q, 1.0)
        return sigma * np.where(q < 1.0, inner, outer)


class Lucy(Kernel):
    """Lucy's kernel as in LAMMPS's SPH package: 105/(16 pi H^3) (1 + 3s)(1 - s)^3; h = H."""

    name = "lucy"

    def smoothing_length(self, H):
        return H

    def w(self, r, H):
        s = np.asarray(r) / H
        t = np.maximum(1.0 - s, 0.0)
        return 105.0 / (16.0 * math.pi * H**3) * (1.0 + 3.0 * s) * t * t * t

    def f(self, r, H):
        t = np.maximum(1.0 - np.asarray(r) / H, 0.0)
        return -315.0 / (4.0 * math.pi * H**5) * t * t


class WendlandC2(Kernel):
    """Wendland C2: 21/(2 pi H^3) (1 - s)^4 (1 + 4s)."""

    name = "wendland"

    def w(self, r, H):
        s = np.asarray(r) / H
        t = np.maximum(1.0 - s, 0.0)
        t2 = t * t
        return 21.0 / (2.0 * math.pi * H**3) * t2 * t2 * (1.0 + 4.0 * s)

    def f(self, r, H):
        t = np.maximum(1.0 - np.asarray(r) / H, 0.0)
        return -210.0 / (math.pi * H**5) * t * t * t


def make_kernel(name: str) -> Kernel:
    from ..errors import ScenarioError

    table = {"cubic": CubicSpline, "lucy": Lucy, "wendland": WendlandC2}
    try:
        return table[name]()
    except KeyError:
        raise ScenarioError(f"kernel = {name!r}: allowed: {', '.join(KERNELS)}") from None
