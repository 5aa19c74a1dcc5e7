"""Pair list with a skin (Verlet list), built with SciPy's cKDTree.

The list holds every pair i < j closer than H + skin when it was built; it stays
valid until some particle has moved more than skin/2 from where it was then (two
particles closing from opposite sides), and is rebuilt on the first check after
that, as LAMMPS's ``neigh_modify every 1 delay 0 check yes`` does.
"""
from __future__ import annotations

import logging

import numpy as np
from scipy.sparse import csr_matrix
from scipy.spatial import cKDTree

log = logging.getLogger(__name__)


class PairList:
    """Pairs (i, j), i < j, within ``cutoff_um + skin_um``; ``scatter`` sums pair values onto atoms."""

    def __init__(self, cutoff_um: float, skin_um: float):
        if not (cutoff_um > 0 and skin_um >= 0):
            raise ValueError("cutoff_um must be > 0 and skin_um >= 0")
        self.cutoff_um = cutoff_um
        self.skin_um = skin_um
        self.i = self.j = np.empty(0, dtype=np.intp)
        self.builds = 0
        self._x0 = None
        self._scatter = None
        self._buffers: dict[int, np.ndarray] = {}

    def __len__(self) -> int:
        return len(self.i)

    def update(self, x_um: np.ndarray) -> bool:
        """Rebuild if needed; returns True when it rebuilt."""
        if self._x0 is not None and len(self._x0) == len(x_um):
            d = x_um - self._x0
            d2 = np.einsum("ij,ij->i", d, d)
            if d2.max(initial=0.0) <= (0.5 * self.skin_um) ** 2:
                return False
        self.build(x_um)
        return True

    def build(self, x_um: np.ndarray) -> None:
        n = len(x_um)
        pairs = cKDTree(x_um).query_pairs(self.cutoff_um + self.skin_um, output_type="ndarray")
        pairs = pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]  # a fixed order, whatever the tree did
        self.i = np.ascontiguousarray(pairs[:, 0], dtype=np.intp)
        self.j = np.ascontiguousarray(pairs[:, 1], dtype=np.intp)
        npair = len(self.i)
        # one sparse matrix sums [values on i; values on j] onto atoms in a single pass
        rows = np.concatenate([self.i, self.j])
        cols = np.arange(2 * npair)
        self._scatter = csr_matrix((np.ones(2 * npair), (rows, cols)), shape=(n, 2 * npair))
        self._x0 = x_um.copy()
        self.builds += 1
        log.debug("pair list: %d pairs for %d atoms (%.1f per atom)", npair, n, 2 * npair / max(n, 1))

    def buffer(self, k: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """A reusable (2 npairs, k) array and its halves (values on i, values on j) for :meth:`scatter`."""
        buf = self._buffers.get(k)
        if buf is None or len(buf) != 2 * len(self.i):
            buf = self._buffers[k] = np.empty((2 * len(self.i), k))
        return buf, buf[: len(self.i)], buf[len(self.i):]

    def scatter(self, buf: np.ndarray) -> np.ndarray:
        """Per-atom sums of a :meth:`buffer`: row a gets the sum of the i-half rows of pairs with
        i = a plus the j-half rows of pairs with j = a; returns (natoms, k)."""
        return self._scatter @ buf
