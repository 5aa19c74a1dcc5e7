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


#: Gauss-Legendre nodes and weights on [-1, 1], 6 points (exact for polynomials of degree 11:
#: every kernel piece times s (s - u) is of degree 7 or less); the plugin uses the same
_GL6_X = (-0.9324695142031521, -0.6612093864662645, -0.2386191860831909,
          0.2386191860831909, 0.6612093864662645, 0.9324695142031521)
_GL6_W = (0.1713244923791704, 0.3607615730481386, 0.4679139345726910,
          0.4679139345726910, 0.3607615730481386, 0.1713244923791704)
#: breakpoints of the kernels' pieces in s = r/H (the cubic spline's q = 1)
_BREAKS = {"cubic": (0.5,), "lucy": (), "wendland": ()}
#: nodes of the half-space colour table over u = d/H in [0, 1] (the other half by symmetry)
HALF_SPACE_NODES = 1000


def half_space_colour_table(kernel: Kernel, nodes: int = HALF_SPACE_NODES) -> np.ndarray:
    """phi(u) on u = d/H = -1 .. 1 in 2 nodes + 1 equal steps: the colour sum_j V_j W_ij a point
    would have at depth d below a flat free surface of a uniform liquid, in the continuum,
    phi(u) = 1 - 2 pi int_u^1 w(s) s (s - u) ds (u >= 0; the kernel's mass beyond the surface,
    by shells of radius s cut by the plane), phi(-u) = 1 - phi(u), w(s) = H^3 W(s H).
    phi(0) = 1/2, phi(1) = 1.  By Gauss-Legendre over each kernel piece (exact)."""
    u = np.arange(nodes + 1) / nodes
    out = np.empty_like(u)
    for k, uk in enumerate(u):
        edges = [uk] + [b for b in _BREAKS[kernel.name] if b > uk] + [1.0]
        total = 0.0
        for a, b in zip(edges[:-1], edges[1:]):
            for x, wt in zip(_GL6_X, _GL6_W):
                s = 0.5 * (a + b) + 0.5 * (b - a) * x
                total += 0.5 * (b - a) * wt * float(kernel.w(s, 1.0)) * s * (s - uk)
        out[k] = 1.0 - 2.0 * math.pi * total
    return np.concatenate((1.0 - out[:0:-1], out))


def depth_from_colour(table: np.ndarray, colour, H: float):
    """d (um) with phi(d/H) = colour: the depth below the free surface that a colour sum means,
    by linear interpolation in the table of :func:`half_space_colour_table` (clamped to +-H;
    the plugin does the same: the first node above the colour, then the line to the one below)."""
    c = np.asarray(colour, dtype=float)
    nodes = (len(table) - 1) // 2
    u = (np.arange(len(table)) - nodes) / nodes
    k = np.clip(np.searchsorted(table, c, side="right"), 1, len(table) - 1)
    lo, hi = table[k - 1], table[k]
    t = np.clip((c - lo) / np.where(hi > lo, hi - lo, 1.0), 0.0, 1.0)
    d = (u[k - 1] + t * (u[k] - u[k - 1])) * H
    return np.where(c <= table[0], -H, np.where(c >= table[-1], H, d))
