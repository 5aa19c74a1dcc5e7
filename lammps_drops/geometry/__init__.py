"""Particle geometry: lattices and drops carved from them (pure NumPy)."""
from .lattice import LATTICES, lattice_points
from .drops import PACKINGS, ParticleSet, box_bounds, carve_drop, build_particles, spacing_for_count, three_drop_layout

__all__ = ["LATTICES", "PACKINGS", "lattice_points", "ParticleSet", "box_bounds", "carve_drop", "build_particles",
           "spacing_for_count", "three_drop_layout"]
