"""Clusters of particles (the pieces of liquid) and their shapes, from positions alone.

Two particles are connected when closer than ``cutoff_um``; a cluster is a connected
component of that graph (SciPy's connected_components over a cKDTree pair list).
The default cutoff, 1.1 particle spacings, joins nearest neighbours of the lattice
(1.0) and of liquid stretched to 0.75 rho0 ((1/0.75)^(1/3) = 1.10), and keeps apart
drops whose surfaces are more than 1.1 spacings apart.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

CLUSTER_CUTOFF_SPACINGS = 1.1


def cluster_labels(x_um: np.ndarray, cutoff_um: float) -> np.ndarray:
    """Label of each particle's cluster: 0 for the largest cluster, 1 for the next, ... (ties by lowest index)."""
    n = len(x_um)
    pairs = cKDTree(x_um).query_pairs(cutoff_um, output_type="ndarray")
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    _, raw = connected_components(graph, directed=False)
    sizes = np.bincount(raw)
    first = np.full(len(sizes), n)
    np.minimum.at(first, raw, np.arange(n))
    order = np.lexsort((first, -sizes))  # by size, descending, then by first particle
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    return rank[raw]


@dataclass(frozen=True)
class Shape:
    """Gyration tensor eigenvalues l1 >= l2 >= l3 (um^2), radius of gyration (um),
    asphericity b = l1 - (l2 + l3)/2 (um^2; 0 for a sphere) and relative shape anisotropy
    kappa^2 = 1 - 3 (l1 l2 + l2 l3 + l3 l1) / (l1 + l2 + l3)^2 (0 sphere, 1 rod)."""

    eigenvalues_um2: np.ndarray
    rg_um: float
    asphericity_um2: float
    kappa2: float


def shape(x_um: np.ndarray, mass: np.ndarray) -> Shape:
    """Mass-weighted gyration tensor S = sum m (x - c)(x - c)^T / sum m and its invariants."""
    m = np.asarray(mass, float)
    c = (m[:, None] * x_um).sum(axis=0) / m.sum()
    d = x_um - c
    S = (m[:, None, None] * d[:, :, None] * d[:, None, :]).sum(axis=0) / m.sum()
    lam = np.sort(np.linalg.eigvalsh(S))[::-1]
    tr = lam.sum()
    kappa2 = 1.0 - 3.0 * (lam[0] * lam[1] + lam[1] * lam[2] + lam[2] * lam[0]) / tr**2 if tr > 0 else 0.0
    return Shape(lam, float(np.sqrt(tr)), float(lam[0] - 0.5 * (lam[1] + lam[2])), float(kappa2))


@dataclass(frozen=True)
class Cluster:
    """One cluster: particle count, mass (pg), centre of mass (um), mean velocity (m/s),
    particles per drop id (drop_counts[k] for drop k + 1), and shape."""

    n_particles: int
    mass_pg: float
    centre_um: np.ndarray
    velocity_mps: np.ndarray
    drop_counts: np.ndarray
    shape: Shape

    @property
    def mixing(self) -> float:
        """1 - the largest drop's share: 0 for a cluster of one drop, up to 1 - 1/ndrops."""
        return float(1.0 - self.drop_counts.max() / self.drop_counts.sum())


class FrameLabels:
    """Cluster labels of the current frame at one cutoff, computed once for every analysis
    that needs them in a pass over the trajectory (fragments and contact both do)."""

    def __init__(self, cutoff_um: float):
        self.cutoff_um = cutoff_um
        self._frame = None
        self._labels = None

    def __call__(self, frame_index: int, x_um: np.ndarray) -> np.ndarray:
        if self._frame != frame_index or len(self._labels) != len(x_um):
            self._labels = cluster_labels(x_um, self.cutoff_um)
            self._frame = frame_index
        return self._labels


def clusters(x_um, v_mps, mass_pg, mol, cutoff_um: float, n_drops: int,
             labels: np.ndarray | None = None) -> list[Cluster]:
    """Clusters of one frame, largest first; mol holds drop ids from 1; ``labels`` those of
    :func:`cluster_labels` at ``cutoff_um`` if already known."""
    labels = cluster_labels(x_um, cutoff_um) if labels is None else labels
    out = []
    mass_pg = np.broadcast_to(np.asarray(mass_pg, float), (len(x_um),))
    for k in range(labels.max() + 1):
        sel = labels == k
        m = mass_pg[sel]
        mt = float(m.sum())
        out.append(Cluster(int(sel.sum()), mt, (m[:, None] * x_um[sel]).sum(axis=0) / mt,
                           (m[:, None] * v_mps[sel]).sum(axis=0) / mt,
                           np.bincount(np.asarray(mol)[sel] - 1, minlength=n_drops), shape(x_um[sel], m)))
    return out
