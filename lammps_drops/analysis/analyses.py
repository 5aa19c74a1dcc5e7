"""The analyses of a run, as MDAnalysis ``AnalysisBase`` subclasses.

Each works on a Universe from :func:`lammps_drops.analysis.trajectory.open_universe`
(positions in the simulation's own coordinates, um; velocities m/s; times us; the
drop id, rho, esph, e and p of every atom in ``ts.data``).  Results are NumPy
arrays in ``.results``, one row per analysed frame, with the unit in the name.
"""
from __future__ import annotations

import itertools

import numpy as np
from MDAnalysis.analysis.base import AnalysisBase

from ..io.dump import HEAT_TERMS
from .clusters import CLUSTER_CUTOFF_SPACINGS, FrameLabels, clusters
from .contact import CONTACT_CUTOFF_SPACINGS, contact_section, drop_bodies, zones


class _RunAnalysis(AnalysisBase):
    def __init__(self, universe, **kwargs):
        super().__init__(universe.trajectory, **kwargs)
        self.u = universe
        self.mass_pg = np.asarray(universe.atoms.masses, dtype=float)

    def _frame(self):
        ts = self._ts
        return ts.positions.astype(float), ts.velocities.astype(float), np.asarray(ts.data["mol"]).astype(np.int64)

    def _prepare_times(self):
        self.results.time_us = np.zeros(self.n_frames)
        self.results.step = np.zeros(self.n_frames, dtype=np.int64)

    def _record_time(self):
        self.results.time_us[self._frame_index] = self._ts.time
        self.results.step[self._frame_index] = int(self._ts.data["step"])


class Fragments(_RunAnalysis):
    """Clusters of particles (pieces of liquid) per frame, with their shapes.

    Particles closer than ``cutoff_um`` (default 1.1 spacings,
    :mod:`lammps_drops.analysis.clusters`) belong to one cluster.  A *fragment* is a
    cluster of at least ``min_particles`` particles; a *satellite* is a fragment
    smaller than ``satellite_fraction`` of the smallest initial drop (in particles).

    Results: ``n_clusters``, ``n_fragments``, ``n_satellites`` per frame; and one row
    per fragment and frame in ``fragment_frame`` (frame index), ``fragment_particles``,
    ``fragment_mass_pg``, ``fragment_centre_um`` (k,3), ``fragment_velocity_mps`` (k,3),
    ``fragment_drop_counts`` (k, n_drops), ``fragment_mixing`` (1 - largest drop's
    share), ``fragment_rg_um``, ``fragment_asphericity_um2`` and ``fragment_kappa2``
    (gyration tensor invariants, :class:`lammps_drops.analysis.clusters.Shape`).
    """

    def __init__(self, universe, spacing_um: float, n_drops: int, smallest_drop_particles: int,
                 cutoff_um: float | None = None, min_particles: int = 5, satellite_fraction: float = 0.5,
                 labels: FrameLabels | None = None, **kw):
        super().__init__(universe, **kw)
        self.cutoff_um = CLUSTER_CUTOFF_SPACINGS * spacing_um if cutoff_um is None else cutoff_um
        self.labels = FrameLabels(self.cutoff_um) if labels is None else labels
        if self.labels.cutoff_um != self.cutoff_um:
            raise ValueError(f"labels at {self.labels.cutoff_um} um, clusters at {self.cutoff_um} um")
        self.n_drops = n_drops
        self.min_particles = min_particles
        self.satellite_below = satellite_fraction * smallest_drop_particles

    def _prepare(self):
        self._prepare_times()
        for k in ("n_clusters", "n_fragments", "n_satellites"):
            self.results[k] = np.zeros(self.n_frames, dtype=np.int64)
        self._rows = []

    def _single_frame(self):
        self._record_time()
        x, v, mol = self._frame()
        cl = clusters(x, v, self.mass_pg, mol, self.cutoff_um, self.n_drops, self.labels(self._frame_index, x))
        frag = [c for c in cl if c.n_particles >= self.min_particles]
        i = self._frame_index
        self.results.n_clusters[i] = len(cl)
        self.results.n_fragments[i] = len(frag)
        self.results.n_satellites[i] = sum(c.n_particles < self.satellite_below for c in frag)
        self._rows += [(i, c) for c in frag]

    def _conclude(self):
        r, rows = self.results, self._rows
        r.fragment_frame = np.array([i for i, _ in rows], dtype=np.int64)
        r.fragment_particles = np.array([c.n_particles for _, c in rows], dtype=np.int64)
        r.fragment_mass_pg = np.array([c.mass_pg for _, c in rows])
        r.fragment_centre_um = np.array([c.centre_um for _, c in rows]).reshape(-1, 3)
        r.fragment_velocity_mps = np.array([c.velocity_mps for _, c in rows]).reshape(-1, 3)
        r.fragment_drop_counts = np.array([c.drop_counts for _, c in rows], dtype=np.int64).reshape(-1, self.n_drops)
        r.fragment_mixing = np.array([c.mixing for _, c in rows])
        r.fragment_rg_um = np.array([c.shape.rg_um for _, c in rows])
        r.fragment_asphericity_um2 = np.array([c.shape.asphericity_um2 for _, c in rows])
        r.fragment_kappa2 = np.array([c.shape.kappa2 for _, c in rows])

    def final_fragments(self) -> np.ndarray:
        """Indices (rows) of the fragments of the last analysed frame."""
        return np.flatnonzero(self.results.fragment_frame == self.n_frames - 1)


class DropMotion(_RunAnalysis):
    """Centre of mass (um) and mean velocity (m/s) of each initial drop, by drop id:
    ``com_um`` and ``velocity_mps``, shape (frames, n_drops, 3), c = sum m x / sum m over the
    drop's particles wherever they are."""

    def __init__(self, universe, n_drops: int, **kw):
        super().__init__(universe, **kw)
        self.n_drops = n_drops

    def _prepare(self):
        self._prepare_times()
        self.results.com_um = np.zeros((self.n_frames, self.n_drops, 3))
        self.results.velocity_mps = np.zeros((self.n_frames, self.n_drops, 3))

    def _single_frame(self):
        self._record_time()
        x, v, mol = self._frame()
        for k in range(self.n_drops):
            sel = mol == k + 1
            m = self.mass_pg[sel]
            self.results.com_um[self._frame_index, k] = (m[:, None] * x[sel]).sum(axis=0) / m.sum()
            self.results.velocity_mps[self._frame_index, k] = (m[:, None] * v[sel]).sum(axis=0) / m.sum()


class ContactSections(_RunAnalysis):
    """The contact section and neck of each pair of drops per frame
    (:mod:`lammps_drops.analysis.contact`).

    Contact, gap and neck count each drop's body only (the cluster, at the clusters' cutoff,
    that holds most of the drop; :func:`lammps_drops.analysis.contact.drop_bodies`).

    Results, shape (frames, pairs) with ``pairs`` the list of (a, b) drop ids:
    ``contact_particles`` (both sides), ``radius_um`` (contact section), ``neck_radius_um``,
    ``gap_um`` (the smallest distance between the two bodies' particles), ``distance_um``
    (between the drops' centres of mass) and ``penetration`` (1 - distance / (R_a + R_b),
    with the initial radii ``radii_um``); and ``onset_us`` per pair: the time of the first
    analysed frame in contact (NaN if never), i.e. the onset is known to within one dump
    interval.
    """

    def __init__(self, universe, spacing_um: float, radii_um, cutoff_um: float | None = None,
                 labels: FrameLabels | None = None, **kw):
        super().__init__(universe, **kw)
        self.spacing_um = spacing_um
        self.radii_um = np.asarray(radii_um, float)
        n_drops = len(self.radii_um)
        self.cutoff_um = CONTACT_CUTOFF_SPACINGS * spacing_um if cutoff_um is None else cutoff_um
        self.labels = FrameLabels(CLUSTER_CUTOFF_SPACINGS * spacing_um) if labels is None else labels
        self.pairs = list(itertools.combinations(range(1, n_drops + 1), 2))

    def _prepare(self):
        self._prepare_times()
        shape = (self.n_frames, len(self.pairs))
        self.results.contact_particles = np.zeros(shape, dtype=np.int64)
        self.results.radius_um = np.zeros(shape)
        self.results.neck_radius_um = np.zeros(shape)
        self.results.gap_um = np.zeros(shape)
        self.results.distance_um = np.zeros(shape)

    def _single_frame(self):
        self._record_time()
        x, _, mol = self._frame()
        body = drop_bodies(self.labels(self._frame_index, x), mol)
        for k, (a, b) in enumerate(self.pairs):
            c = contact_section(x, mol, a, b, self.cutoff_um, self.spacing_um, body)
            self.results.gap_um[self._frame_index, k] = c.gap_um
            self.results.contact_particles[self._frame_index, k] = c.n_a + c.n_b if c.in_contact else 0
            self.results.radius_um[self._frame_index, k] = c.radius_um
            self.results.neck_radius_um[self._frame_index, k] = c.neck_radius_um
            self.results.distance_um[self._frame_index, k] = c.distance_um

    def _conclude(self):
        on = self.results.contact_particles > 0
        first = np.argmax(on, axis=0)
        self.results.onset_us = np.where(on.any(axis=0), self.results.time_us[first], np.nan)
        self.results.pairs = np.array(self.pairs, dtype=np.int64).reshape(-1, 2)
        rsum = np.array([self.radii_um[a - 1] + self.radii_um[b - 1] for a, b in self.pairs])
        self.results.penetration = 1.0 - self.results.distance_um / rsum


class VelocityZones(_RunAnalysis):
    """Speeds |v| (m/s, lab frame) in the contact zone and in the interior per frame
    (zones as in :func:`lammps_drops.analysis.contact.zones`): ``contact_mean_mps``,
    ``contact_max_mps``, ``interior_mean_mps``, ``interior_max_mps`` (NaN for an empty
    zone) and the zone sizes ``contact_particles``, ``interior_particles``."""

    def __init__(self, universe, spacing_um: float, support_um: float, **kw):
        super().__init__(universe, **kw)
        self.spacing_um, self.support_um = spacing_um, support_um

    def _prepare(self):
        self._prepare_times()
        for k in ("contact_mean_mps", "contact_max_mps", "interior_mean_mps", "interior_max_mps"):
            self.results[k] = np.full(self.n_frames, np.nan)
        self.results.contact_particles = np.zeros(self.n_frames, dtype=np.int64)
        self.results.interior_particles = np.zeros(self.n_frames, dtype=np.int64)

    def _single_frame(self):
        self._record_time()
        x, v, mol = self._frame()
        z = zones(x, mol, self.spacing_um, self.support_um)
        speed = np.linalg.norm(v, axis=1)
        i, r = self._frame_index, self.results
        for name, mask in (("contact", z.contact), ("interior", z.interior)):
            r[f"{name}_particles"][i] = int(mask.sum())
            if mask.any():
                r[f"{name}_mean_mps"][i] = float(speed[mask].mean())
                r[f"{name}_max_mps"][i] = float(speed[mask].max())


class EnergyBudget(_RunAnalysis):
    """Kinetic energy sum m v^2/2, internal energy sum esph, the surface energy sigma A
    and their total (pg um^2/us^2 = 1e-15 J) per frame: ``kinetic``, ``internal``, ``pair``,
    ``total``; ``drift_rel`` = (E(t) - E(0)) / E(0); and ``max_speed_mps``, the fastest
    particle of each frame (m/s).

    The dumps carry no pair energy; ``pair_energy`` = (times_us, values) from the thermo
    output (its PotEng column) is interpolated linearly to the frame times (exact where a
    frame falls on a thermo step).  Without it (no surface tension) the pair energy is 0.

    Where the dump carries the heating by term (run.heat_by_term), also the heat each term has
    made since the first frame, ``pressure_heat``, ``av_heat``, ``viscous_heat``, ``astress_heat``
    (pg um^2/us^2): a frame's columns are the rates averaged over the interval since the frame
    before, so each frame adds them times that interval.  Their sum follows ``internal`` to the
    trapezoid's end effects (of one step's heating); a run resumed between two dumps has zeros
    in the first frame after the resume (fix ave/atom starts a whole window), so that interval's
    heat is missing from the sums."""

    def __init__(self, universe, pair_energy=None, **kwargs):
        super().__init__(universe, **kwargs)
        self._pair = None if pair_energy is None else (np.asarray(pair_energy[0], float),
                                                       np.asarray(pair_energy[1], float))

    #: the dump's heating columns and the results they add up to
    HEAT = tuple((f"q_{term}", f"{term}_heat") for term, _ in HEAT_TERMS)

    def _prepare(self):
        self._prepare_times()
        for k in ("kinetic", "internal", "pair", "total", "max_speed_mps"):
            self.results[k] = np.zeros(self.n_frames)
        self._heat = None  # known at the first frame
        self._t_prev = None

    def _single_frame(self):
        self._record_time()
        _, v, _ = self._frame()
        i, r = self._frame_index, self.results
        v2 = np.einsum("ij,ij->i", v, v)
        r.kinetic[i] = 0.5 * float(np.dot(self.mass_pg, v2))
        r.max_speed_mps[i] = float(np.sqrt(v2.max()))
        r.internal[i] = float(np.sum(self._ts.data["esph"]))
        if self._pair is not None:
            r.pair[i] = float(np.interp(self._ts.time, *self._pair))
        r.total[i] = r.kinetic[i] + r.internal[i] + r.pair[i]
        if self._heat is None:
            self._heat = all(col in self._ts.data for col, _ in self.HEAT)
            if self._heat:
                for _, name in self.HEAT:
                    r[name] = np.zeros(self.n_frames)
        if self._heat:
            t = float(self._ts.time)
            for col, name in self.HEAT:
                before = r[name][i - 1] if i > 0 else 0.0
                gained = 0.0 if self._t_prev is None else float(np.sum(self._ts.data[col])) * (t - self._t_prev)
                r[name][i] = before + gained
            self._t_prev = t

    def _conclude(self):
        e0 = self.results.total[0]
        self.results.drift_rel = (self.results.total - e0) / e0 if e0 != 0 else np.zeros_like(self.results.total)


class AllAnalyses(AnalysisBase):
    """Several of the analyses above in one pass over the trajectory.

    Reading a text dump costs more than any of the analyses (0.3 s a frame at 26,000
    particles), so the pipeline reads it once and hands every frame to each part, through
    the attributes AnalysisBase documents for subclasses (``n_frames``, ``_ts``,
    ``_frame_index``).  Each part's ``results`` are as if it had been run alone.
    """

    def __init__(self, universe, parts: dict, **kw):
        super().__init__(universe.trajectory, **kw)
        self.parts = parts

    def _prepare(self):
        for part in self.parts.values():
            part.n_frames = self.n_frames
            part._prepare()

    def _single_frame(self):
        for part in self.parts.values():
            part._ts = self._ts
            part._frame_index = self._frame_index
            part._single_frame()

    def _conclude(self):
        for part in self.parts.values():
            part._conclude()
