"""The first-moment matrix B_i = -sum_j V_j F_ij r_ij r_ij^T of the kernel gradient, shared by the
surface force (curvature, free-surface test) and the Newtonian stress: packing its six
components into a pair buffer and unpacking the per-atom sums."""
from __future__ import annotations

import numpy as np

#: the packed order of a symmetric 3x3 matrix: xx xy xz yy yz zz
UPPER = ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))


def pack_outer(out, F, d) -> None:
    """out[:, k] = -F d_a d_c for the k-th (a, c) of UPPER (the same at both ends of a pair)."""
    for k, (a, c) in enumerate(UPPER):
        out[:, k] = -F * d[:, a] * d[:, c]


def unpack_symmetric(sums) -> np.ndarray:
    """(n, 3, 3) from six packed columns."""
    B = np.empty((len(sums), 3, 3))
    for k, (a, c) in enumerate(UPPER):
        B[:, a, c] = B[:, c, a] = sums[:, k]
    return B


def first_moment(pairs, d, F, V) -> np.ndarray:
    """B_i over all neighbours (n, 3, 3), each weighted by the other end's volume V (um^3)."""
    buf, on_i, on_j = pairs.buffer(6)
    pack_outer(on_i, F, d)
    on_j[:] = on_i * V[pairs.i][:, None]
    on_i *= V[pairs.j][:, None]
    return unpack_symmetric(pairs.scatter(buf))
