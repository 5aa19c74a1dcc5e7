"""Contact between drops, and the zones of a velocity field, from positions and drop ids.

Contact: particles of drops a and b closer than ``cutoff_um`` to a particle of the
other drop (default 1.1 spacings, as for clusters), counting only each drop's *body*:
its particles in the cluster that holds most of it.  A particle that has left its drop
(a stray that crossed to the other drop, a satellite) does not make the drops touch.
The gap between two drops is the smallest distance between their bodies' particles.
The contact section's axis n is the line between the two drops' centres of mass; its
radius is sqrt(2 <rho^2>) + spacing/2, rho the distance of the contact particles from
their centroid across n (sqrt(2 <rho^2>) is exact for points spread uniformly over a
disk; the half spacing is the particles' own extent, so a single touching pair has a
contact radius of half a spacing).

Neck (bridge): the narrowest cross-section of drops a and b together between their
centres of mass: whole slabs one spacing thick across n, centred between the centres, each particle standing for a
volume spacing^3, so a slab holding N particles has a cross-section N spacing^2;
the neck radius is sqrt(min area / pi).  It is 0 without contact.  Two spheres
touching at a point still show a neck of about sqrt(R h) (h = half a spacing): the
caps inside the slab; it is a resolution-limited measure below a few spacings.

Penetration: 1 - d / (R_a + R_b), d the distance between the two drops' centres of
mass: 0 for spheres touching at a point, about 0.5 once two equal drops have merged
into one sphere.

Zones for velocity statistics: the contact zone holds the particles within two
spacings of a particle of another drop; the free surface, particles with fewer than
0.8 of the bulk's neighbours within the kernel support (bulk: the 90th percentile of
the counts); the interior, particles farther than two spacings from the surface and
outside the contact zone.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

CONTACT_CUTOFF_SPACINGS = 1.1


@dataclass(frozen=True)
class ContactSection:
    """n_a, n_b: contact particles of each drop; radius_um and neck_radius_um (0 without contact);
    centre_um the contact centroid; axis the unit vector from a's centre of mass to b's;
    distance_um between the two centres of mass; gap_um between the two bodies (inf if one
    has no particles)."""

    n_a: int
    n_b: int
    radius_um: float
    neck_radius_um: float
    centre_um: np.ndarray
    axis: np.ndarray
    distance_um: float
    gap_um: float = float("inf")

    @property
    def in_contact(self) -> bool:
        return self.n_a > 0 and self.n_b > 0


def _disk_radius(points: np.ndarray, centre: np.ndarray, axis: np.ndarray) -> float:
    d = points - centre
    perp = d - np.outer(d @ axis, axis)
    return float(np.sqrt(2.0 * np.mean(np.einsum("ij,ij->i", perp, perp)))) if len(points) else 0.0


def drop_bodies(labels: np.ndarray, mol: np.ndarray) -> np.ndarray:
    """True for each particle in its drop's body: the cluster (``labels``, one per particle)
    holding most of the particles of its drop (``mol``, ids from 1)."""
    body = np.zeros(len(mol), dtype=bool)
    for m in np.unique(mol):
        own = mol == m
        body[own] = labels[own] == np.bincount(labels[own]).argmax()
    return body


def contact_section(x_um, mol, a: int, b: int, cutoff_um: float, spacing_um: float,
                    body: np.ndarray | None = None) -> ContactSection:
    """The contact between drops ``a`` and ``b`` (ids from 1) in one frame; ``body`` (default: every
    particle) marks the particles that count for contact and gap (:func:`drop_bodies`)."""
    xa, xb = x_um[mol == a], x_um[mol == b]
    ca = xa.mean(axis=0)
    axis = xb.mean(axis=0) - ca
    dist = float(np.linalg.norm(axis))
    axis = axis / dist if dist > 0 else np.array([1.0, 0.0, 0.0])
    if body is not None:
        xa, xb = x_um[(mol == a) & body], x_um[(mol == b) & body]
    if len(xa) == 0 or len(xb) == 0:
        return ContactSection(0, 0, 0.0, 0.0, np.full(3, np.nan), axis, dist)
    ta, tb = cKDTree(xa), cKDTree(xb)
    da = np.asarray(tb.query(xa, workers=-1)[0])
    near_a = da < cutoff_um
    near_b = np.asarray(ta.query(xb, distance_upper_bound=cutoff_um, workers=-1)[0] < cutoff_um)
    na, nb, gap = int(near_a.sum()), int(near_b.sum()), float(da.min())
    if na == 0 or nb == 0:
        return ContactSection(na, nb, 0.0, 0.0, np.full(3, np.nan), axis, dist, gap)
    pts = np.concatenate([xa[near_a], xb[near_b]])
    centre = pts.mean(axis=0)
    radius = _disk_radius(pts, centre, axis) + 0.5 * spacing_um
    # whole slabs only, centred between the centres of mass: a partial slab at one end would hold
    # fewer particles for its thinness, not for a narrower neck
    nbins = max(1, int(dist // spacing_um))
    s = (np.concatenate([xa, xb]) - ca) @ axis - 0.5 * (dist - nbins * spacing_um)
    s = s[(s >= 0) & (s < nbins * spacing_um)]
    counts = np.bincount(np.minimum((s / spacing_um).astype(int), nbins - 1), minlength=nbins)
    neck = float(np.sqrt(counts.min() * spacing_um**2 / np.pi))
    return ContactSection(na, nb, radius, neck, centre, axis, dist, gap)


@dataclass(frozen=True)
class Zones:
    contact: np.ndarray
    surface: np.ndarray
    interior: np.ndarray


def zones(x_um, mol, spacing_um: float, support_um: float) -> Zones:
    """Boolean masks of the contact zone, the free surface and the interior (see the module text)."""
    tree = cKDTree(x_um)
    counts = tree.query_ball_point(x_um, support_um, return_length=True, workers=-1)  # all cores
    bulk = np.percentile(counts, 90)
    surface = counts < 0.8 * bulk
    contact = np.zeros(len(x_um), dtype=bool)
    for m in np.unique(mol):
        own, other = mol == m, mol != m
        if other.any():
            d = cKDTree(x_um[other]).query(x_um[own], distance_upper_bound=2.0 * spacing_um, workers=-1)[0]
            contact[np.flatnonzero(own)[d < np.inf]] = True
    if surface.any():
        dist_surface = cKDTree(x_um[surface]).query(x_um, workers=-1)[0]
    else:
        dist_surface = np.full(len(x_um), np.inf)
    interior = (dist_surface > 2.0 * spacing_um) & ~contact
    return Zones(contact, surface, interior)
