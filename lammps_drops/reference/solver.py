"""The reference solver: state, the fix sph integrator, and a stepping loop.

Time integration is that of LAMMPS's ``fix sph`` (docs/equations.md), dt_f = dt/2:

    E += dt_f dE/dt;  rho += dt_f drho/dt;  vest = v + dt f/m;  v += dt_f f/m;  x += dt (v + dv_xsph)
    (re-initialise rho every N steps; compute the rates and, with XSPH, dv_xsph)
    v += dt_f f/m;  E += dt_f dE/dt;  rho += dt_f drho/dt

At setup vest = v and the rates are computed once (no re-initialisation), as in a
LAMMPS ``run``.  Step n (from 1) re-initialises when n % N == 0.  dv_xsph (the paper's Eq. 7)
is that of the last evaluation, as in ``fix sph/drops``; without XSPH it is zero.  With particle
shifting, x += dr after the drift, dr also that of the last evaluation.
"""
from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np

from ..errors import ReferenceRunError
from .neighbours import PairList
from .options import PairOptions
from .rates import PerAtomEOS, Rates, pair_geometry

log = logging.getLogger(__name__)


@dataclass
class State:
    """Particles in micro units: x (um), v and vest (m/s), rho (pg/um^3), esph (pg um^2/us^2,
    internal energy per particle), mass (pg), mol (drop id from 1), ids (atom ids from 1)."""

    x: np.ndarray
    v: np.ndarray
    rho: np.ndarray
    esph: np.ndarray
    mass: np.ndarray
    mol: np.ndarray
    ids: np.ndarray
    vest: np.ndarray = None
    f: np.ndarray = None
    drho: np.ndarray = None
    desph: np.ndarray = None
    step: int = 0
    xsph: np.ndarray | None = None
    shift: np.ndarray | None = None
    eos_values: PerAtomEOS | None = field(default=None, repr=False)

    @classmethod
    def from_particles(cls, particles) -> "State":
        n = len(particles)
        return cls(x=np.array(particles.x_um, dtype=float), v=np.array(particles.v_mps, dtype=float),
                   rho=np.array(particles.rho, dtype=float), esph=particles.e * particles.mass_pg,
                   mass=np.full(n, float(particles.mass_pg)), mol=np.asarray(particles.drop) + 1,
                   ids=np.arange(1, n + 1))

    def __len__(self) -> int:
        return len(self.x)

    def kinetic_energy(self) -> float:
        """Sum of m v^2 / 2 (pg um^2/us^2), as LAMMPS's thermo ke."""
        return float(0.5 * np.dot(self.mass, np.einsum("ij,ij->i", self.v, self.v)))

    def internal_energy(self) -> float:
        return float(self.esph.sum())


class Solver:
    """Steps a :class:`State` with the reference rates and the fix sph integrator."""

    def __init__(self, state: State, options: PairOptions, eos, dt_us: float, skin_um: float):
        if not dt_us > 0:
            raise ValueError("dt_us must be > 0")
        self.state = state
        self.options = options
        self.rates = Rates(options, eos)
        self.dt = float(dt_us)
        self.pairs = PairList(options.support_um, skin_um)
        self._set_up = False

    def setup(self) -> None:
        s = self.state
        s.vest = s.v.copy()
        self.pairs.update(s.x)
        self._compute(reinit=False)
        self._set_up = True

    def _compute(self, reinit: bool) -> None:
        s = self.state
        if reinit:
            s.rho = self.rates.summed_density(s.x, s.rho, s.mass, self.pairs)
        geom = pair_geometry(s.x, self.pairs)  # once per state, for the rates, XSPH and the shift
        s.f, s.drho, s.desph, s.eos_values = self.rates.evaluate(s.x, s.vest, s.rho, s.esph, s.mass,
                                                                 self.pairs, s.ids, geom=geom)
        if self.options.xsph_eps:
            s.xsph = self.rates.xsph_correction(s.x, s.vest, s.rho, s.mass, self.pairs, geom=geom)
        if self.options.shift_coeff:
            s.shift = self.rates.shift(s.x, s.rho, s.mass, self.pairs, self.dt, geom=geom)[0]

    def step(self) -> None:
        if not self._set_up:
            self.setup()
        s = self.state
        dt, dtf = self.dt, 0.5 * self.dt
        acc = s.f / s.mass[:, None]
        s.esph += dtf * s.desph
        s.rho = self._continuity(s.rho, dtf * s.drho)
        s.vest = s.v + dt * acc
        s.v += dtf * acc
        s.x += dt * (s.v + s.xsph) if s.xsph is not None else dt * s.v
        if s.shift is not None:
            s.x += s.shift  # positions only: mass and momentum as they were
        s.step += 1
        self.pairs.update(s.x)
        n = self.options.reinit_every
        self._compute(reinit=bool(n) and s.step % n == 0)
        s.v += dtf * (s.f / s.mass[:, None])
        s.esph += dtf * s.desph
        s.rho = self._continuity(s.rho, dtf * s.drho)
        self._check()

    def _continuity(self, rho, step):
        """rho + step (fix sph/drops): with options.cavitation_rho, not below it where the step lowers rho
        (a density already below it is kept)."""
        nxt = rho + step
        c = self.options.cavitation_rho
        if not c:
            return nxt
        return np.where((step < 0) & (nxt < c), np.minimum(rho, c), nxt)

    def _check(self) -> None:
        s = self.state
        for name in ("x", "v", "rho", "esph"):
            a = getattr(s, name)
            if not np.all(np.isfinite(a)):
                bad = np.flatnonzero(~np.isfinite(a.reshape(len(s), -1)).all(axis=1))[0]
                raise ReferenceRunError(f"reference: atom {int(s.ids[bad])} has a non-finite {name} at step "
                                        f"{s.step} (t = {s.step * self.dt:.6g} us); reduce the time step")

    def run(self, steps: int, callback=None, every: int = 1) -> None:
        """Advance ``steps`` steps; ``callback(state)`` after setup and every ``every`` steps."""
        if not self._set_up:
            self.setup()
            if callback is not None:
                callback(self.state)
        for _ in range(steps):
            self.step()
            if callback is not None and self.state.step % every == 0:
                callback(self.state)
