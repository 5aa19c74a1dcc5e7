"""Scenarios: drops, material, numerics and run control, validated at construction.

A :class:`Scenario` is immutable; every default is resolved when it is made
(the particle spacing from a target count, drop velocities from "towards a
point at a speed", the time step from the CFL and viscous limits).  It loads
from and writes to TOML, and has a stable content hash.  Every error is a
:class:`~lammps_drops.errors.ScenarioError` naming the field, the value and what
is allowed, raised before any expensive work.

Units (micro, see :mod:`lammps_drops.units`) are in every field name.
"""
from __future__ import annotations

import copy
import dataclasses
import hashlib
import io
import json
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import numpy as np

from .errors import EOSError, ScenarioError
from .eos import EOS_NAMES, make_eos
from .eos.models import EOS, TensionLimitedEOS
from .eos.table import TableGrid, check_stable
from .geometry import LATTICES, PACKINGS, spacing_for_count
from .units import convert

KERNELS = ("cubic", "lucy", "wendland")
#: "sum": rho_i = sum_j m_j W_ij (paper Eq. 5); "shepard": divided by sum_j (m_j/rho_j) W_ij,
#: which keeps rho0 at a free surface where the plain sum misses the kernel's outer part;
#: "mls": the first-order moving-least-squares kernel of the paper's Eq. 6 (Shepard where its
#: moment matrix is ill-conditioned)
REINIT_MODES = ("shepard", "sum", "mls")
#: the surface force models of pair sph/tabeos's ``tension`` (docs/equations.md, "Surface tension")
TENSION_MODELS = ("layer", "reliable")
TENSION_CURVATURES = ("level", "surface")
TENSION_NET_FORCES = ("remove", "remove_torque", "keep")
#: the forms of the physical viscosity in pair sph/tabeos (docs/equations.md)
VISCOSITY_FORMS = ("morris", "newtonian")
#: the paper's whole scheme (Eqs. 6 and 7) as overrides of any scenario: XSPH with eps' = 0.5
#: and MLS re-initialisation (``--scheme paper`` on the command line)
PAPER_SCHEME = {"numerics.xsph_eps": 0.5, "numerics.reinit_mode": "mls"}
PAIR_STYLES = ("tabeos", "sph/taitwater", "sph/taitwater/morris", "sdpd/taitwater/isothermal")
#: the built-in styles hard-code Tait with gamma = 7 and the Lucy kernel
BUILTIN_STYLES = PAIR_STYLES[1:]
MIN_PARTICLES_PER_DROP = 100
#: a reduced sound speed must exceed the largest expected speed this many times (Mach <= 0.1)
MACH_FACTOR = 10.0
#: about 2 KB a particle in LAMMPS and the dumps' buffers: refuse what cannot fit in memory
MAX_PARTICLES = 5_000_000
#: resource limits, checked before anything is allocated (each refusal names its field and limit):
#: time steps of one run (1e8: about a week at 26,000 particles on this machine)
MAX_STEPS = 100_000_000
#: EOS table nodes (the default 2001 already interpolates to 1e-14; 200,001 is a 35 MB table file)
MAX_TABLE_N = 200_001
#: any particle speed (m/s): far above every SPH regime here, a bound that keeps dt from underflowing
MAX_SPEED_MPS = 1.0e5
#: lengths (um): drop diameters and positions up to 1 m, spacings up to 1 cm
MAX_LENGTH_UM = 1.0e6
MAX_SPACING_UM = 1.0e4
#: thermo rows of one run (thermo.csv and the log grow by a line each)
MAX_THERMO_ROWS = 1_000_000


# --------------------------------------------------------------------------- helpers

def capillary_speed_mps(sigma_npm: float, rho0: float, radius_um: float) -> float:
    """sqrt(2 sigma / (rho0 R)) (m/s): the speed whose dynamic pressure equals the Laplace
    pressure of a drop of radius R; sigma in N/m, rho0 in pg/um^3."""
    sigma = convert(sigma_npm, "surface_tension", "pg/us^2", frm="N/m")
    return math.sqrt(2.0 * sigma / (rho0 * radius_um))


def capillary_time_us(sigma_npm: float, rho0: float, diameter_um: float) -> float:
    """sqrt(rho0 d^3 / sigma) (us), the time scale of a drop's capillary motion; sigma in N/m,
    rho0 in pg/um^3 (Ashgriz & Poo's and Qian & Law's time unit, with d the smaller drop)."""
    sigma = convert(sigma_npm, "surface_tension", "pg/us^2", frm="N/m")
    return math.sqrt(rho0 * diameter_um**3 / sigma)


def reduced_sound_speed_mps(largest_speed_mps: float) -> float:
    """The reduced sound speed (m/s) of ``sound_speed_mps = "auto"`` and the water presets:
    MACH_FACTOR times the largest expected speed, rounded up to 10 m/s."""
    return 10.0 * math.ceil(MACH_FACTOR * largest_speed_mps / 10.0 - 1e-9)


def _particle_estimate(diameter_um: float, spacing_um: float) -> float:
    """About how many particles of spacing_um fill a drop of diameter_um: pi/6 (D/s)^3; inf where
    the cube would overflow (a spacing of 1e-160 um is positive, so the validator lets it through)."""
    ratio = diameter_um / spacing_um
    return math.pi / 6 * ratio**3 if ratio < 1e100 else math.inf


def _fail(path: str, value, allowed: str):
    raise ScenarioError(f"{path} = {value!r}: {allowed}")


def _num(path, value, *, gt=None, ge=None, le=None, integer=False):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        _fail(path, value, "must be a number" if not integer else "must be an integer")
    if integer and not float(value).is_integer():
        _fail(path, value, "must be an integer")
    if not math.isfinite(value):
        _fail(path, value, "must be finite")
    if gt is not None and not value > gt:
        _fail(path, value, f"must be > {gt}")
    if ge is not None and not value >= ge:
        _fail(path, value, f"must be >= {ge}")
    if le is not None and not value <= le:
        _fail(path, value, f"must be <= {le}")
    return int(value) if integer else float(value)


def _vec3(path, value, bound=None):
    """A 3-vector of finite numbers, each within +-bound if given."""
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if not isinstance(value, (list, tuple)) or len(value) != 3:
        _fail(path, value, "must be a list of 3 numbers")
    if bound is None:
        return tuple(_num(f"{path}[{i}]", v) for i, v in enumerate(value))
    return tuple(_num(f"{path}[{i}]", v, ge=-bound, le=bound) for i, v in enumerate(value))


def _flag(path, value):
    if not isinstance(value, bool):
        _fail(path, value, "must be true or false")
    return value


def _choice(path, value, allowed):
    if value not in allowed:
        _fail(path, value, f"must be one of {', '.join(map(str, allowed))}")
    return value


def _known_keys(path, data: dict, cls):
    names = {f.name for f in dataclasses.fields(cls) if f.init}
    unknown = set(data) - names
    if unknown:
        where = f"{path}." if path else ""
        raise ScenarioError(f"unknown key(s) {', '.join(where + k for k in sorted(unknown))}; "
                            f"allowed in {path or 'the top level'}: {', '.join(sorted(names))}")


# --------------------------------------------------------------------------- parts

@dataclass(frozen=True, eq=False)
class StoredField:
    """A velocity field (m/s) evaluated at a drop's particles, kept as a ``.npy`` file in the run
    folder (``file``, relative to scenario.toml) with the SHA-256 of its values (``sha256``).
    ``generate`` writes it for any Python field, so that a run folder holds all it came from."""

    file: str
    sha256: str
    values: np.ndarray = field(repr=False)

    @staticmethod
    def digest(values: np.ndarray) -> str:
        return hashlib.sha256(np.ascontiguousarray(values, dtype="<f8").tobytes()).hexdigest()

    @classmethod
    def load(cls, path: str, spec, base_dir: Path | None) -> "StoredField":
        """From its TOML table {file, sha256}; ScenarioError naming ``path`` if missing or altered."""
        if not isinstance(spec, dict) or set(spec) != {"file", "sha256"}:
            _fail(path, spec, "must be a table {file = \"NAME.npy\", sha256 = \"...\"} (Python: a callable or an (n, 3) array)")
        name, want = spec["file"], spec["sha256"]
        if not isinstance(name, str) or not isinstance(want, str):
            _fail(path, spec, "file and sha256 must be strings")
        where = Path(name) if base_dir is None else Path(base_dir) / name
        try:
            values = np.load(where, allow_pickle=False)
        except (OSError, ValueError) as exc:
            _fail(f"{path}.file", name, f"cannot be read from {where} ({exc.__class__.__name__}: {exc})")
        if cls.digest(values) != want:
            _fail(f"{path}.sha256", want, f"does not match the values in {where} ({cls.digest(values)[:16]}...): "
                  "the file was changed after the scenario was written")
        return cls(name, want, values)

    def to_toml(self) -> dict:
        return {"file": self.file, "sha256": self.sha256}


@dataclass(frozen=True)
class Drop:
    """One drop: centre (um), diameter (um), and its initial velocity.

    The velocity is either ``velocity_mps`` (a vector) or ``speed_mps`` towards the
    point ``towards_um``; ``angular_velocity_rad_per_us`` adds a rigid rotation about
    the centre, ``extension_rate_per_us`` an axisymmetric straining flow about the centre,
    v = rate (-x/2, -y/2, z) (1/us x um = m/s; divergence-free: the velocity field of the
    l = 2 shape mode, which sets a resting drop oscillating), and ``velocity_field`` adds any field:
    in Python a callable of the positions relative to the centre (um) returning m/s, or an (n, 3)
    array (m/s) in the drop's particle order; ``generate`` evaluates either and stores it in the run
    folder as a :class:`StoredField`, which is what scenario.toml refers to.
    """

    centre_um: tuple
    diameter_um: float
    velocity_mps: tuple | None = None
    towards_um: tuple | None = None
    speed_mps: float | None = None
    angular_velocity_rad_per_us: tuple = (0.0, 0.0, 0.0)
    extension_rate_per_us: float = 0.0
    velocity_field: Callable | np.ndarray | None = field(default=None, compare=False, repr=False)

    def _validate(self, path: str) -> "Drop":
        centre = _vec3(f"{path}.centre_um", self.centre_um, MAX_LENGTH_UM)
        diameter = _num(f"{path}.diameter_um", self.diameter_um, gt=0, le=MAX_LENGTH_UM)
        omega = _vec3(f"{path}.angular_velocity_rad_per_us", self.angular_velocity_rad_per_us, MAX_SPEED_MPS)
        rate = _num(f"{path}.extension_rate_per_us", self.extension_rate_per_us, ge=-MAX_SPEED_MPS, le=MAX_SPEED_MPS)
        towards, speed = self.towards_um, self.speed_mps
        if towards is not None or speed is not None:
            if towards is None or speed is None:
                raise ScenarioError(f"{path}: towards_um and speed_mps must be given together")
            towards = _vec3(f"{path}.towards_um", towards, MAX_LENGTH_UM)
            speed = _num(f"{path}.speed_mps", speed, ge=0, le=MAX_SPEED_MPS)
            d = np.subtract(towards, centre)
            n = np.linalg.norm(d)
            if n == 0:
                _fail(f"{path}.towards_um", list(towards), "must differ from the drop's centre")
            velocity = tuple(float(v) for v in d / n * speed)
            # a resolved drop carries the velocity it derived (dataclasses.replace keeps it): only a
            # different one is a contradiction
            if self.velocity_mps is not None and not np.allclose(
                    _vec3(f"{path}.velocity_mps", self.velocity_mps), velocity, rtol=1e-12, atol=1e-12 * (speed + 1)):
                raise ScenarioError(f"{path}: give either velocity_mps or towards_um with speed_mps, not both")
        elif self.velocity_mps is not None:
            velocity = _vec3(f"{path}.velocity_mps", self.velocity_mps, MAX_SPEED_MPS)
        else:
            velocity = (0.0, 0.0, 0.0)
        vf = self.velocity_field
        if isinstance(vf, dict):
            _fail(f"{path}.velocity_field", vf, "a stored field needs the scenario file's folder: use Scenario.load")
        if vf is not None and not callable(vf):
            stored = vf if isinstance(vf, StoredField) else None
            try:
                arr = np.asarray(stored.values if stored else vf, dtype=float)
            except (TypeError, ValueError):
                _fail(f"{path}.velocity_field", type(vf).__name__, "must be a callable, an (n, 3) array of numbers or a stored field")
            if arr.ndim != 2 or arr.shape[1] != 3 or not np.all(np.isfinite(arr)):
                _fail(f"{path}.velocity_field", f"array of shape {arr.shape}", "must be a finite (n, 3) array")
            vf = stored if stored else arr
        drop = Drop(centre, diameter, velocity, towards, speed, omega, rate, vf)
        top = drop.max_speed_mps()
        if not top <= MAX_SPEED_MPS:
            _fail(path, f"fastest particle {top:.3g} m/s", f"speeds must be <= {MAX_SPEED_MPS:g} m/s (velocity, "
                  "rotation times radius, extension rate times radius and the velocity field together)")
        return drop

    @property
    def radius_um(self) -> float:
        return 0.5 * self.diameter_um

    def velocities(self, x_um: np.ndarray) -> np.ndarray:
        """Initial velocities (m/s) of particles at absolute positions x_um (n,3)."""
        rel = x_um - np.asarray(self.centre_um)
        v = np.tile(np.asarray(self.velocity_mps, dtype=float), (len(x_um), 1))
        v += np.cross(np.asarray(self.angular_velocity_rad_per_us), rel)  # rad/us * um = m/s
        if self.extension_rate_per_us:
            v += self.extension_rate_per_us * rel * np.array([-0.5, -0.5, 1.0])
        if self.velocity_field is not None:
            v += self.field_values(x_um)
        return v

    def field_values(self, x_um: np.ndarray) -> np.ndarray:
        """The velocity_field's part of the velocities (m/s) of particles at x_um (n, 3)."""
        vf = self.velocity_field
        if callable(vf):
            try:
                extra = vf(x_um - np.asarray(self.centre_um))
            except Exception as exc:  # the user's code: name the field, keep the cause
                raise ScenarioError(f"velocity_field raised {exc.__class__.__name__}: {exc}") from exc
        else:
            extra = vf.values if isinstance(vf, StoredField) else vf
        try:
            extra = np.asarray(extra, dtype=float)
        except (TypeError, ValueError):
            raise ScenarioError(f"velocity_field gives {type(extra).__name__}, not an (n, 3) array of m/s") from None
        if extra.shape != (len(x_um), 3) or not np.all(np.isfinite(extra)):
            raise ScenarioError(f"velocity_field gives shape {extra.shape}"
                                f"{'' if np.all(np.isfinite(extra)) else ' with non-finite values'}; the drop has "
                                f"{len(x_um)} particles (a stored field is for the resolution it was made at)")
        return extra

    def max_speed_mps(self) -> float:
        s = float(np.linalg.norm(self.velocity_mps)) + float(np.linalg.norm(self.angular_velocity_rad_per_us)) * self.radius_um
        s += abs(self.extension_rate_per_us) * self.radius_um
        vf = self.velocity_field
        if vf is not None and not callable(vf):
            arr = vf.values if isinstance(vf, StoredField) else vf
            s += float(np.max(np.linalg.norm(arr, axis=1), initial=0.0))
        return s


@dataclass(frozen=True)
class Material:
    """Fluid: EOS by name with optional parameter overrides, and Newtonian viscosity.

    ``eos`` is one of lammps_drops.eos.EOS_NAMES ("paper" = the paper's polynomial
    EOS with its water constants); ``eos_params`` overrides its parameters
    (kPa, pg/um^3, um/us); ``viscosity_mpas`` is the dynamic viscosity in mPa s
    (the micro unit; water about 1.0) used by the Morris viscous term (0 = off).
    ``surface_tension_npm``: the surface tension (N/m; water 0.072) of the
    continuum surface force (docs/equations.md, "Surface tension"; 0 = off, the paper's model).
    ``sound_speed_mps``: a reduced sound speed (m/s) for long capillary runs, replacing
    the Tait EOS's c0 (tait only); it must be at least ``MACH_FACTOR`` times the
    largest speed expected (the initial speeds, the relative speed of any two drops, and
    the capillary speed sqrt(2 sigma / (rho0 R)) of the smallest drop), so that density
    changes stay below 1 %.  ``"auto"``: exactly that, rounded up to 10 m/s, resolved for each
    scenario (so that it follows a changed collision; scenario.toml keeps "auto").
    """

    eos: str = "paper"
    eos_params: dict = field(default_factory=dict)
    viscosity_mpas: float = 0.0
    surface_tension_npm: float = 0.0
    sound_speed_mps: float | None = None

    def _validate(self, path: str) -> "Material":
        _choice(f"{path}.eos", self.eos, EOS_NAMES)
        if not isinstance(self.eos_params, dict):
            _fail(f"{path}.eos_params", self.eos_params, "must be a table of numbers")
        params = {k: _num(f"{path}.eos_params.{k}", v) for k, v in sorted(self.eos_params.items())}
        try:
            make_eos(self.eos, **params)
        except EOSError as exc:
            raise ScenarioError(f"{path}.eos_params: {exc}") from None
        visc = _num(f"{path}.viscosity_mpas", self.viscosity_mpas, ge=0, le=1e6)  # honey: 1e4
        sigma = _num(f"{path}.surface_tension_npm", self.surface_tension_npm, ge=0, le=10.0)
        c = self.sound_speed_mps
        if c == "auto":  # resolved by the Scenario, which knows the drops
            if self.eos != "tait":
                _fail(f"{path}.sound_speed_mps", c, "'auto' is for eos 'tait' only")
        elif c is not None:
            c = _num(f"{path}.sound_speed_mps", c, gt=0, le=MAX_SPEED_MPS)
            if self.eos != "tait":
                _fail(f"{path}.sound_speed_mps", c, f"is implemented for eos 'tait' only (sets its c0_ref), "
                      f"not {self.eos!r}: leave it out or use eos = 'tait'")
            if "c0_ref" in params:
                _fail(f"{path}.eos_params.c0_ref", params["c0_ref"], "give either it or material.sound_speed_mps")
        return Material(self.eos, params, visc, sigma, c)

    @property
    def surface_tension(self) -> float:
        """The surface tension in micro units, pg/us^2 (= mN/m)."""
        return convert(self.surface_tension_npm, "surface_tension", "pg/us^2", frm="N/m")

    def make_eos(self) -> EOS:
        """The EOS; with sound_speed_mps = 'auto' (not yet resolved) its physical sound speed."""
        params = dict(self.eos_params)
        if self.sound_speed_mps is not None and self.sound_speed_mps != "auto":
            params["c0_ref"] = self.sound_speed_mps
        return make_eos(self.eos, **params)


@dataclass(frozen=True)
class Numerics:
    """Discretisation and the pair style's options.

    ``spacing_um`` (particle spacing, cube root of the volume per particle) or
    ``particles`` (a target total count; the spacing is solved for it).
    ``lattice``: sc, fcc or hcp, from which each drop is carved; ``packing``: "lattice" (default:
    the particles on it) or "relaxed" (the same particles jittered and relaxed as soft spheres in
    the ball of the drop's volume, geometry/packing.py: no lattice planes to tear along, no rows
    meeting nose to nose in a head-on collision; mass and volume N m / rho0 unchanged).
    ``support_spacings``: the kernel support radius H (= the LAMMPS cutoff) in
    spacings.  ``cfl``: the acoustic time step factor, dt = cfl * spacing / (c_max + v_max).
    ``alpha``, ``beta``: Monaghan artificial viscosity.  ``reinit_every``: density
    re-initialisation by summation every this many steps (0 = never), ``reinit_mode``
    "shepard" (default; normalised, exact for a uniform density up to a free surface),
    "sum" (the paper's Eq. 5, which lowers the density of surface particles by up to half) or
    "mls" (the paper's Eq. 6, first-order moving least squares, exact for a linear density).
    ``xsph_eps``: eps' of the paper's XSPH correction (Eq. 7), the particles move with
    v + (eps'/2) sum_j m_j/rho_ij (v_j - v_i) W_ij (0 = off; eps' = 2 x Monaghan's epsilon).
    ``shifting``: the particle-shifting coefficient A (0 = off): each step every particle moves by
    -A h U dt grad C (U the largest expected speed, grad C the kernel-sum gradient with its tensile
    correction), only along the surface where the smallest eigenvalue of the kernel's moment matrix
    is below ``surface_threshold`` (1 inside the liquid, about 0.5 at a free surface);
    positions only, so mass and momentum are unchanged.
    ``shift_sheet_normal``: False (default) removes only the part along the colour gradient's normal
    for that projection; True, where the liquid is thinner than the kernel in one direction (the
    moment matrix's smallest eigenvalue below 0.35, about 0.5 at a thick body's surface), also the
    part along the matrix's deficient directions beyond that normal (docs/equations.md): across a
    film one particle thick the colour gradient has no part across the film, and its in-plane
    remnant left the shift across it, pushing the film's particles out of its plane (a 32-across
    collision's centre).
    ``viscosity_form``: how sph/tabeos discretises the physical viscosity (docs/equations.md):
    "morris" (default; Morris et al. 1997, mu times a Laplacian of v: at a free surface it heats an
    irrotational flow at half the rate 2 mu e:e, so an oscillating drop decays at half Lamb's rate)
    or "newtonian" (the stress tau = mu (grad v + grad v^T - 2/3 div v I) from a first-order
    consistent velocity gradient; zero for a rigid rotation).
    ``tension_model``: the surface force with surface tension (docs/equations.md): "layer"
    (default: the curvature carried to every particle with a colour gradient, so the force fades
    into the liquid; an oscillating drop loses energy) or "reliable" (the force on the particles
    with a reliable normal only, as before 2026-12-15; an oscillating drop gains energy).
    ``tension_net_force``: "remove_torque" (default) takes the CSF's net force (sum_i V_i kappa_i
    n_i is zero only where the curvature is uniform) and its net torque off again, each particle
    in proportion to its share V_i |n_i| of the surface (the torque as a rigid rotation field on
    the same shares), so that momentum and angular momentum are conserved (measured: the CSF's
    torque spun a head-on collision's merged drop); "remove" takes off the net force only (the
    default of the studies run on 2026-12-15); "keep" leaves both (as before 2026-12-15: a
    deforming drop off a mirror-symmetric lattice drifts).
    ``tension_curvature`` (layer model): "level" (default) uses at each curvature source the
    curvature of its own level set of the colour, which lies inside the surface (on a resting drop
    the sources sit 0.74 spacings inside, and the pressure comes out 8-10 % above 2 sigma/R at 32
    per diameter); "surface" refers it to the surface, its depth from the colour sum_j V_j W_ij and
    the kernel's half-space profile (docs/equations.md; 3-4 % above 2 sigma/R, and an oscillating
    drop's frequency and decay within 1 % of the exact linear theory, validation/capillary; the
    water presets' choice, lammps_drops.presets.WATER_NUMERICS).
    ``tension_own_side``: False (default) takes the curvature's divergence over every pair of
    particles with reliable normals; True leaves out the pairs whose normals are more than 90
    degrees apart, there and in the layer model's Shepard average (docs/equations.md): the two
    faces of a sheet thinner than the kernel support are then each a flat surface, not one
    cylinder of the sheet's thickness (which squeezed a head-on collision's disc at We 60 until it
    tore, validation/capillary); but two drops' facing surfaces across a narrow gap have opposed
    normals too, and with it two drops at rest one spacing apart form no bridge.
    ``tension_sheet_faces``: True leaves out only those opposed pairs whose normals point at each
    other, r_ij . (nh_j - nh_i) > 0 with r_ij = x_i - x_j (the normals point into the liquid, so
    liquid lies between them: a sheet's faces), and keeps the pairs across a gap; not with
    ``tension_own_side`` (the water presets' choice, lammps_drops.presets.WATER_NUMERICS: with it
    a head-on collision's disc recoils and separates instead of being squeezed).
    ``tension_smooth_normals``: False (default) takes the curvature from the unit normals of each
    particle's own colour gradient; True from those of its Shepard average over the same-side
    neighbours (layer model; docs/equations.md): a disordered surface layer's raw normals bias the
    curvature upward by about (noise)^2 / h, so that at a finer resolution the same disorder in
    spacings adds more force (a ball of 16 spacings' radius jittered by 0.1 spacings: +20-23 %,
    smoothed +1.5-2 %; a 32-across collision at its first dump did 1.43 times the work its area
    growth took, smoothed 0.97).  Not yet the water presets' choice.
    ``pressure_floor_kpa``: None (default) or the tension the liquid can carry, a negative
    pressure P_f (kPa) or "auto", -rho0 U^2 with U the largest expected speed (the flow's dynamic
    pressure): the EOS is the base EOS down to P_f / 2 and bends over smoothly to P_f below it
    (eos.TensionLimitedEOS; docs/equations.md, "Tension limit"), and the integrator keeps the
    continuity equation from lowering a density below the cavitation density, where the base
    pressure is twice the floor: a ligament stretched thinner than the particles can resolve
    breaks instead of pulling back and snapping; tait or the paper's EOS, sph/tabeos only.
    ``astress_eps``, ``astress_n``: Monaghan (2000) artificial stress (eps 0 = off).
    ``delta``: delta-SPH density diffusion coefficient (0 = off).  The defaults (delta 0.1,
    artificial stress eps 0.2, n 4) keep a resting drop with the paper's EOS smooth; without
    delta-SPH a perturbed drop leaves the EOS table within a few thousand steps
    (tests/test_stability.py).
    ``dt_us``: an explicit time step; refused when above the stability limit.
    ``courant_limit``: sph/tabeos stops the run when dt (c + |v|) / spacing exceeds it at
    any particle (the step was stable at the start but no longer is); ``mach_limit``: it stops
    the run when a particle's |v| / c_ref exceeds it (weak compressibility lost; c_ref the EOS's
    sound speed at rho0, the reduced one for water).
    """

    lattice: str = "sc"
    packing: str = "lattice"
    spacing_um: float | None = None
    particles: int | None = None
    kernel: str = "cubic"
    support_spacings: float = 2.6
    cfl: float = 0.25
    alpha: float = 0.1
    beta: float = 0.0
    reinit_every: int = 30
    reinit_mode: str = "shepard"
    xsph_eps: float = 0.0
    shifting: float = 0.0
    surface_threshold: float = 0.95
    shift_sheet_normal: bool = False
    tension_model: str = "layer"
    tension_net_force: str = "remove_torque"
    tension_curvature: str = "level"
    tension_own_side: bool = False
    tension_sheet_faces: bool = False
    tension_smooth_normals: bool = False
    viscosity_form: str = "morris"
    pressure_floor_kpa: float | str | None = None
    astress_eps: float = 0.2
    astress_n: float = 4.0
    delta: float = 0.1
    pair_style: str = "tabeos"
    skin_spacings: float = 0.3
    dt_us: float | None = None
    table_rho_min: float = 0.5
    table_rho_max: float = 1.5
    table_n: int = 2001
    courant_limit: float = 1.0
    mach_limit: float = 0.3

    def _validate(self, path: str, diameters) -> "Numerics":
        d = {}
        d["lattice"] = _choice(f"{path}.lattice", self.lattice, LATTICES)
        d["packing"] = _choice(f"{path}.packing", self.packing, PACKINGS)
        d["kernel"] = _choice(f"{path}.kernel", self.kernel, KERNELS)
        d["pair_style"] = _choice(f"{path}.pair_style", self.pair_style, PAIR_STYLES)
        d["support_spacings"] = _num(f"{path}.support_spacings", self.support_spacings, gt=1.0, le=6.0)
        d["cfl"] = _num(f"{path}.cfl", self.cfl, gt=0, le=1.0)
        d["alpha"] = _num(f"{path}.alpha", self.alpha, ge=0)
        d["beta"] = _num(f"{path}.beta", self.beta, ge=0)
        d["reinit_every"] = _num(f"{path}.reinit_every", self.reinit_every, ge=0, integer=True)
        d["reinit_mode"] = _choice(f"{path}.reinit_mode", self.reinit_mode, REINIT_MODES)
        d["xsph_eps"] = _num(f"{path}.xsph_eps", self.xsph_eps, ge=0, le=2.0)
        d["shifting"] = _num(f"{path}.shifting", self.shifting, ge=0, le=20.0)
        d["surface_threshold"] = _num(f"{path}.surface_threshold", self.surface_threshold, gt=0, le=1.0)
        d["shift_sheet_normal"] = _flag(f"{path}.shift_sheet_normal", self.shift_sheet_normal)
        if d["shift_sheet_normal"] and not d["shifting"]:
            _fail(f"{path}.shift_sheet_normal", self.shift_sheet_normal, "true needs numerics.shifting > 0 (it shapes the shift)")
        d["tension_model"] = _choice(f"{path}.tension_model", self.tension_model, TENSION_MODELS)
        d["tension_net_force"] = _choice(f"{path}.tension_net_force", self.tension_net_force, TENSION_NET_FORCES)
        d["tension_curvature"] = _choice(f"{path}.tension_curvature", self.tension_curvature, TENSION_CURVATURES)
        if d["tension_curvature"] == "surface" and d["tension_model"] != "layer":
            _fail(f"{path}.tension_curvature", self.tension_curvature, "'surface' is for tension_model = 'layer'")
        d["tension_own_side"] = _flag(f"{path}.tension_own_side", self.tension_own_side)
        d["tension_sheet_faces"] = _flag(f"{path}.tension_sheet_faces", self.tension_sheet_faces)
        if d["tension_own_side"] and d["tension_sheet_faces"]:
            _fail(f"{path}.tension_sheet_faces", self.tension_sheet_faces,
                  "not with tension_own_side (which leaves out every opposed pair, these among them)")
        d["tension_smooth_normals"] = _flag(f"{path}.tension_smooth_normals", self.tension_smooth_normals)
        if d["tension_smooth_normals"] and d["tension_model"] != "layer":
            _fail(f"{path}.tension_smooth_normals", self.tension_smooth_normals, "true is for tension_model = 'layer'")
        d["viscosity_form"] = _choice(f"{path}.viscosity_form", self.viscosity_form, VISCOSITY_FORMS)
        floor = self.pressure_floor_kpa
        if floor is not None and floor != "auto":
            if isinstance(floor, str) or _num(f"{path}.pressure_floor_kpa", floor, ge=-1e7) >= 0:
                _fail(f"{path}.pressure_floor_kpa", floor, "must be a negative pressure (kPa), 'auto' or left out")
            floor = float(floor)
        d["pressure_floor_kpa"] = floor
        d["astress_eps"] = _num(f"{path}.astress_eps", self.astress_eps, ge=0)
        d["astress_n"] = _num(f"{path}.astress_n", self.astress_n, gt=0)
        d["delta"] = _num(f"{path}.delta", self.delta, ge=0)
        d["skin_spacings"] = _num(f"{path}.skin_spacings", self.skin_spacings, gt=0, le=2.0)
        d["table_rho_min"] = _num(f"{path}.table_rho_min", self.table_rho_min, gt=0)
        d["table_rho_max"] = _num(f"{path}.table_rho_max", self.table_rho_max, gt=d["table_rho_min"], le=100.0)
        d["table_n"] = _num(f"{path}.table_n", self.table_n, ge=2, le=MAX_TABLE_N, integer=True)
        d["dt_us"] = None if self.dt_us is None else _num(f"{path}.dt_us", self.dt_us, gt=0, le=1e6)
        d["courant_limit"] = _num(f"{path}.courant_limit", self.courant_limit, gt=d["cfl"], le=4.0)
        d["mach_limit"] = _num(f"{path}.mach_limit", self.mach_limit, gt=0, le=1.0)
        if d["pair_style"] in BUILTIN_STYLES and (d["xsph_eps"] or d["reinit_mode"] == "mls" or d["shifting"]
                                                   or d["viscosity_form"] != "morris"):
            _fail(f"{path}.pair_style", self.pair_style, "must be tabeos for xsph_eps > 0, shifting > 0, "
                  "viscosity_form = 'newtonian' or reinit_mode = 'mls' (only sph/tabeos and fix sph/drops have them)")
        if d["pair_style"] in BUILTIN_STYLES and d["kernel"] != "lucy":
            _fail(f"{path}.kernel", self.kernel, f"must be lucy with pair_style {d['pair_style']} (its fixed kernel)")
        particles = None if self.particles is None else _num(f"{path}.particles", self.particles, ge=1, integer=True)
        if self.spacing_um is not None:
            spacing = _num(f"{path}.spacing_um", self.spacing_um, gt=0, le=MAX_SPACING_UM)
        elif particles is not None:
            if particles > MAX_PARTICLES:
                _fail(f"{path}.particles", particles, f"must be <= {MAX_PARTICLES} (memory of this machine)")
            spacing = spacing_for_count(d["lattice"], diameters, particles)
        else:
            raise ScenarioError(f"{path}: give spacing_um or particles")
        d["spacing_um"] = spacing
        d["particles"] = particles
        return Numerics(**d)

    @property
    def support_um(self) -> float:
        """Kernel support radius H (um), the LAMMPS cutoff."""
        return self.support_spacings * self.spacing_um


@dataclass(frozen=True)
class Collision:
    """Two drops given by the parameters of binary-collision experiments (Ashgriz & Poo 1990;
    Qian & Law 1997) instead of by ``drops``: the larger drop's diameter ``diameter_large_um``,
    the diameter ratio ``ratio`` = d_s / d_l (<= 1), the Weber number ``we`` = rho0 U^2 d_s / sigma
    (U the relative speed, m/s) and the impact parameter ``b`` = offset / ((d_s + d_l) / 2), the
    offset of the centres normal to U.  The drops move along x, the smaller one from -x, the
    offset along y; the centre of mass is at the origin and at rest; before contact the surfaces
    are ``gap_um`` apart along x (default: one particle spacing).  Needs surface tension.
    ``oh``: the run's effective Ohnesorge number mu_eff / sqrt(rho0 sigma d_s), the numerical
    viscosity counted in it: material.viscosity_mpas becomes mu_eff less the artificial viscosity
    (Scenario.viscosities_mpas), so that the run's Oh is an experiment's; refused where the
    artificial viscosity alone is larger.  None (default): the material's viscosity as given."""

    diameter_large_um: float
    ratio: float = 1.0
    we: float = 10.0
    b: float = 0.0
    gap_um: float | None = None
    oh: float | None = None

    def _validate(self, path: str) -> "Collision":
        d = _num(f"{path}.diameter_large_um", self.diameter_large_um, gt=0, le=MAX_LENGTH_UM)
        ratio = _num(f"{path}.ratio", self.ratio, gt=0, le=1.0)
        we = _num(f"{path}.we", self.we, ge=0, le=1e5)
        b = _num(f"{path}.b", self.b, ge=0)
        if not b < 1.0:
            _fail(f"{path}.b", b, "must be < 1 (at b >= 1 the drops miss each other)")
        gap = None if self.gap_um is None else _num(f"{path}.gap_um", self.gap_um, gt=0, le=MAX_LENGTH_UM)
        oh = None if self.oh is None else _num(f"{path}.oh", self.oh, gt=0, le=100.0)
        return Collision(d, ratio, we, b, gap, oh)

    def diameters_um(self) -> tuple[float, float]:
        """(d_small, d_large) in um."""
        return self.ratio * self.diameter_large_um, self.diameter_large_um

    def relative_speed_mps(self, rho0: float, sigma_pg_us2: float) -> float:
        """U = sqrt(We sigma / (rho0 d_s)), micro units in and out (um/us = m/s)."""
        return math.sqrt(self.we * sigma_pg_us2 / (rho0 * self.diameters_um()[0]))

    def make_drops(self, rho0: float, sigma_pg_us2: float, spacing_um: float) -> tuple[Drop, Drop]:
        ds, dl = self.diameters_um()
        ms, ml = ds**3, dl**3
        M = ms + ml
        U = self.relative_speed_mps(rho0, sigma_pg_us2)
        offset = self.b * 0.5 * (ds + dl)
        gap = spacing_um if self.gap_um is None else self.gap_um
        dx = math.sqrt((0.5 * (ds + dl)) ** 2 - offset**2) + gap  # x distance of the centres
        small = Drop(centre_um=(-dx * ml / M, offset * ml / M, 0.0), diameter_um=ds, velocity_mps=(U * ml / M, 0.0, 0.0))
        large = Drop(centre_um=(dx * ms / M, -offset * ms / M, 0.0), diameter_um=dl, velocity_mps=(-U * ms / M, 0.0, 0.0))
        return small, large


@dataclass(frozen=True)
class RunControl:
    """End time (us), dump, thermo and restart-file intervals (us), output folder, MPI ranks, and
    the significant digits of floats in the trajectory dump (10: compact; 17: every bit of a double).
    Restart files (restart.STEP) are written every restart_interval_us (default: a tenth of the run).
    ``heat_by_term`` (sph/tabeos only; an output, not physics, so not in the scenario hash): the dump
    also carries each particle's heating split by term, averaged over the dump interval ending at that
    frame (pg um^2/us^3, the energy unit per us: columns q_pressure, q_av, q_viscous, q_astress, which
    sum to desph; docs/equations.md "Heating by term"); it costs a pass over the pairs every step."""

    end_time_us: float = 0.1
    dump_interval_us: float | None = None
    thermo_interval_us: float | None = None
    output_dir: str | None = None
    ranks: int = 1
    dump_digits: int = 10
    restart_interval_us: float | None = None
    heat_by_term: bool = False

    def _validate(self, path: str, name: str) -> "RunControl":
        end = _num(f"{path}.end_time_us", self.end_time_us, gt=0)
        dump = end / 20 if self.dump_interval_us is None else _num(f"{path}.dump_interval_us", self.dump_interval_us, gt=0)
        thermo = end / 100 if self.thermo_interval_us is None else _num(f"{path}.thermo_interval_us", self.thermo_interval_us, gt=0)
        if dump > end:
            _fail(f"{path}.dump_interval_us", dump, f"must be <= end_time_us = {end}")
        ranks = _num(f"{path}.ranks", self.ranks, ge=1, le=1024, integer=True)
        out = self.output_dir if self.output_dir is not None else f"runs/{name}"
        if not isinstance(out, str) or not out:
            _fail(f"{path}.output_dir", out, "must be a non-empty path")
        digits = _num(f"{path}.dump_digits", self.dump_digits, ge=6, le=17, integer=True)
        restart = end / 10 if self.restart_interval_us is None else _num(
            f"{path}.restart_interval_us", self.restart_interval_us, gt=0)
        if not isinstance(self.heat_by_term, bool):
            _fail(f"{path}.heat_by_term", self.heat_by_term, "must be true or false")
        return RunControl(end, dump, thermo, out, ranks, digits, restart, self.heat_by_term)


@dataclass(frozen=True)
class TimeStep:
    """The time step and the limits it came from (us)."""

    dt_us: float
    acoustic_us: float
    viscous_us: float
    c_max_mps: float
    v_max_mps: float
    reason: str
    capillary_us: float = math.inf


def _artificial_viscosity_mpas(num: "Numerics", eos: EOS) -> float:
    """Monaghan's artificial viscosity as a dynamic viscosity (mPa s): rho0 alpha h c0 / 10 in 3-D,
    h the pair styles' smoothing length, c0 the EOS's sound speed at rho0 (0 for SDPD, which has none)."""
    if num.pair_style == "sdpd/taitwater/isothermal":
        return 0.0
    h = num.support_um if num.kernel == "lucy" else 0.5 * num.support_um
    return eos.rho0 * num.alpha * h * eos.c0 / 10.0


# --------------------------------------------------------------------------- scenario

@dataclass(frozen=True)
class Scenario:
    """A scenario: ``drops``, or a binary ``collision`` (:class:`Collision`) that makes them."""

    name: str
    drops: tuple = ()
    material: Material = field(default_factory=Material)
    numerics: Numerics = field(default_factory=Numerics)
    run: RunControl = field(default_factory=RunControl)
    description: str = ""
    collision: Collision | None = None

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name.strip() or any(c in self.name for c in "/\\ \t\n"):
            _fail("name", self.name, "must be a non-empty word without spaces or slashes")
        drops = self._collision_drops() if self.collision is not None else self.drops
        if isinstance(drops, Drop):
            drops = (drops,)
        if not isinstance(drops, (list, tuple)) or not drops:
            _fail("drops", drops, "must be a non-empty list of drops, or give a collision instead")
        resolved = []
        for i, d in enumerate(drops):
            if isinstance(d, dict):
                _known_keys(f"drops[{i}]", d, Drop)
                for key in ("centre_um", "diameter_um"):
                    if key not in d:
                        raise ScenarioError(f"drops[{i}].{key}: missing; required in every drop (centre_um and diameter_um)")
                d = Drop(**d)
            if not isinstance(d, Drop):
                _fail(f"drops[{i}]", d, "must be a Drop or a table")
            resolved.append(d._validate(f"drops[{i}]"))
        for i in range(len(resolved)):
            for j in range(i + 1, len(resolved)):
                a, b = resolved[i], resolved[j]
                dist = float(np.linalg.norm(np.subtract(a.centre_um, b.centre_um)))
                if dist < a.radius_um + b.radius_um:
                    raise ScenarioError(
                        f"drops[{i}] and drops[{j}] overlap: centres {dist:.4g} um apart, radii sum "
                        f"{a.radius_um + b.radius_um:.4g} um; move them apart")
        mat = self.material if isinstance(self.material, Material) else self._part("material", self.material, Material)
        num = self.numerics if isinstance(self.numerics, Numerics) else self._part("numerics", self.numerics, Numerics)
        run = self.run if isinstance(self.run, RunControl) else self._part("run", self.run, RunControl)
        mat = mat._validate("material")
        num = num._validate("numerics", [d.diameter_um for d in resolved])
        run = run._validate("run", self.name)
        if num.pair_style in BUILTIN_STYLES and mat.eos != "tait":
            _fail("material.eos", mat.eos, f"must be tait with numerics.pair_style = {num.pair_style} (it hard-codes Tait)")
        if num.pair_style in BUILTIN_STYLES and mat.surface_tension_npm:
            _fail("material.surface_tension_npm", mat.surface_tension_npm,
                  f"must be 0 with numerics.pair_style = {num.pair_style} (only tabeos has surface tension)")
        if num.pressure_floor_kpa is not None and (num.pair_style != "tabeos" or mat.eos not in ("tait", "paper", "polynomial")):
            _fail("numerics.pressure_floor_kpa", num.pressure_floor_kpa,
                  f"needs pair_style tabeos and eos tait or paper (a pressure of the density alone), "
                  f"not {num.pair_style} with {mat.eos}")
        if run.heat_by_term and num.pair_style != "tabeos":
            _fail("run.heat_by_term", True, f"needs numerics.pair_style = tabeos (the split is the plugin's), not {num.pair_style}")
        if num.pair_style == "sph/taitwater" and mat.viscosity_mpas:
            _fail("material.viscosity_mpas", mat.viscosity_mpas, "must be 0 with sph/taitwater (use sph/taitwater/morris)")
        object.__setattr__(self, "_sound_auto", mat.sound_speed_mps == "auto")
        if mat.sound_speed_mps == "auto":
            v_ref, _ = self._largest_speed(resolved, mat)
            mat = dataclasses.replace(mat, sound_speed_mps=reduced_sound_speed_mps(v_ref))
        if mat.sound_speed_mps is not None:
            v_ref, why = self._largest_speed(resolved, mat)
            if mat.sound_speed_mps < MACH_FACTOR * v_ref * (1 - 1e-9):  # round-off of |v|
                _fail("material.sound_speed_mps", mat.sound_speed_mps,
                      f"must be >= {MACH_FACTOR:g} x the largest expected speed, {v_ref:.4g} m/s ({why}), "
                      f"i.e. >= {MACH_FACTOR * v_ref:.4g} m/s")
        if self.collision is not None and self.collision.oh is not None:
            mat = self._viscosity_for_oh(mat, num, min(d.diameter_um for d in resolved))
        for i, d in enumerate(resolved):
            est = _particle_estimate(d.diameter_um, num.spacing_um)
            if est < MIN_PARTICLES_PER_DROP:
                raise ScenarioError(
                    f"drops[{i}].diameter_um = {d.diameter_um}: about {est:.0f} particles at spacing "
                    f"{num.spacing_um:.4g} um; need >= {MIN_PARTICLES_PER_DROP} per drop: lower "
                    f"numerics.spacing_um or raise numerics.particles")
        total = sum(_particle_estimate(d.diameter_um, num.spacing_um) for d in resolved)
        if total > MAX_PARTICLES:
            raise ScenarioError(f"numerics: about {total:.3g} particles; must be <= {MAX_PARTICLES} (memory)")
        try:
            eos = self._limited(mat.make_eos(), num, lambda: self._largest_speed(resolved, mat)[0])
            grid = TableGrid(num.table_rho_min * eos.rho0, num.table_rho_max * eos.rho0, num.table_n)
            grid.check(eos)
        except EOSError as exc:
            raise ScenarioError(f"numerics.table_*: {exc}") from None
        try:
            check_stable(eos, grid)
        except EOSError as exc:
            raise ScenarioError(f"material (eos {mat.eos!r}, eos_params {mat.eos_params}) with numerics.table_rho_min/"
                                f"table_rho_max: {exc}") from None
        object.__setattr__(self, "drops", tuple(resolved))
        object.__setattr__(self, "material", mat)
        object.__setattr__(self, "numerics", num)
        object.__setattr__(self, "run", run)
        if not isinstance(self.description, str):
            _fail("description", self.description, "must be a string")
        ts = self._compute_timestep()
        object.__setattr__(self, "_timestep", ts)  # immutable scenario: computed once
        if num.dt_us is not None and num.dt_us > ts.dt_us * (1 + 1e-12):
            _fail("numerics.dt_us", num.dt_us, f"must be <= the stability limit {ts.dt_us:.4g} us ({ts.reason})")
        self._check_step_counts(ts.dt_us, ts.reason)

    def _check_step_counts(self, dt_us: float, why: str = "") -> None:
        """The resource limits that follow from the time step (``why``: its reason): steps, thermo rows."""
        run = self.run
        steps = run.end_time_us / dt_us
        if not steps <= MAX_STEPS:
            _fail("run.end_time_us", run.end_time_us, f"gives {steps:.3g} steps of {dt_us:.3g} us; at most {MAX_STEPS:g} "
                  f"steps in one run (shorten it, or coarsen numerics.spacing_um / numerics.particles; the time "
                  f"step is {why})")
        rows = run.end_time_us / max(run.thermo_interval_us, dt_us)
        if not rows <= MAX_THERMO_ROWS:
            _fail("run.thermo_interval_us", run.thermo_interval_us, f"gives {rows:.3g} thermo rows; at most {MAX_THERMO_ROWS:g}")

    def _collision_drops(self) -> tuple:
        """The two drops of ``collision`` (validated), from the material and the spacing."""
        coll = self.collision
        if isinstance(coll, dict):
            _known_keys("collision", coll, Collision)
            if "diameter_large_um" not in coll:
                raise ScenarioError("collision.diameter_large_um: missing; required in a collision")
            coll = Collision(**coll)
        if not isinstance(coll, Collision):
            _fail("collision", coll, "must be a table (diameter_large_um, ratio, we, b, gap_um)")
        if self.drops:
            _fail("drops", f"{len(self.drops)} drops", "give either drops or collision, not both")
        coll = coll._validate("collision")
        object.__setattr__(self, "collision", coll)
        mat = self.material if isinstance(self.material, Material) else self._part("material", self.material, Material)
        mat = mat._validate("material")
        if not mat.surface_tension_npm > 0:
            _fail("collision.we", coll.we, "needs material.surface_tension_npm > 0 (We = rho U^2 d / sigma)")
        num = self.numerics if isinstance(self.numerics, Numerics) else self._part("numerics", self.numerics, Numerics)
        num = num._validate("numerics", list(coll.diameters_um()))
        return coll.make_drops(mat.make_eos().rho0, mat.surface_tension, num.spacing_um)

    @staticmethod
    def _largest_speed(drops, mat) -> tuple[float, str]:
        """(m/s, reason): the largest speed the run is expected to see: a particle's initial speed,
        the relative speed of two drops (their impact: |v_a - v_b| plus both drops' rotation and
        straining speeds), or the capillary speed sqrt(2 sigma / (rho0 R)) of the smallest drop."""
        speeds = [d.max_speed_mps() for d in drops]
        fastest = int(np.argmax(speeds))
        best, why = speeds[fastest], f"the fastest initial particle speed, of drops[{fastest}]"
        for a in range(len(drops)):
            for b in range(a + 1, len(drops)):
                va, vb = np.asarray(drops[a].velocity_mps), np.asarray(drops[b].velocity_mps)
                own = (speeds[a] - float(np.linalg.norm(va))) + (speeds[b] - float(np.linalg.norm(vb)))
                rel = float(np.linalg.norm(va - vb)) + own
                if rel > best:
                    best, why = rel, f"the relative speed of drops[{a}] and drops[{b}], their impact"
        r_min = min(d.radius_um for d in drops)
        v_cap = capillary_speed_mps(mat.surface_tension_npm, mat.make_eos().rho0, r_min)
        if v_cap > best:
            return v_cap, f"capillary speed sqrt(2 sigma/(rho0 R)) of the {2 * r_min:g} um drop"
        return best, why

    def viscosities_mpas(self) -> dict:
        """Dynamic viscosities (mPa s): ``physical`` (material.viscosity_mpas, Morris's term or the Newtonian stress),
        ``artificial`` (Monaghan's term acts as a kinematic viscosity of about alpha h c0 / 10 in 3-D,
        h the smoothing length, c0 the EOS's sound speed at rho0; times rho0) and ``effective``, their
        sum.  Delta-SPH diffuses density, not momentum, and is not counted; neither is the
        smoothing that particle shifting adds, which has no closed form."""
        physical = self.material.viscosity_mpas
        artificial = _artificial_viscosity_mpas(self.numerics, self.eos())
        return {"physical": physical, "artificial": artificial, "effective": physical + artificial}

    def _viscosity_for_oh(self, mat: "Material", num: "Numerics", d_small_um: float) -> "Material":
        """``mat`` with the physical viscosity that gives the effective Oh collision.oh (mat's sound
        speed resolved)."""
        oh = self.collision.oh
        eos = mat.make_eos()
        scale = math.sqrt(eos.rho0 * mat.surface_tension * d_small_um)  # mPa s per unit Oh
        art = _artificial_viscosity_mpas(num, eos)
        if not oh * scale > art:
            _fail("collision.oh", oh, f"must be > {art / scale:.3g}, the Oh of the artificial viscosity alone "
                  f"({art:.3g} mPa s: alpha {num.alpha:g}, smoothing length and sound speed {eos.c0:.3g} m/s); "
                  f"or lower numerics.alpha or numerics.spacing_um")
        return dataclasses.replace(mat, viscosity_mpas=oh * scale - art)

    def ohnesorge(self) -> dict | None:
        """Oh = mu / sqrt(rho0 sigma d) of the smallest drop, physical and effective (with the
        artificial viscosity, viscosities_mpas); None without surface tension."""
        sigma = self.material.surface_tension
        if not sigma > 0:
            return None
        d = min(x.diameter_um for x in self.drops)
        scale = math.sqrt(self.eos().rho0 * sigma * d)
        mu = self.viscosities_mpas()
        return {"diameter_um": d, "physical": mu["physical"] / scale, "effective": mu["effective"] / scale}

    def largest_expected_speed_mps(self) -> float:
        """The largest speed the run is expected to see (m/s; see _largest_speed)."""
        return self._largest_speed(self.drops, self.material)[0]

    @staticmethod
    def _part(name, data, cls):
        if not isinstance(data, dict):
            _fail(name, data, "must be a table")
        _known_keys(name, data, cls)
        return cls(**data)

    # ------------------------------------------------------------------ derived
    def eos(self) -> EOS:
        """The material's EOS, tension-limited with numerics.pressure_floor_kpa."""
        return self._limited(self.material.make_eos(), self.numerics, self.largest_expected_speed_mps)

    def pressure_floor_kpa(self) -> float | None:
        """The tension limit P_f (kPa) of the EOS, numerics.pressure_floor_kpa resolved; None: none."""
        eos = self.eos()
        return eos.floor_kpa if isinstance(eos, TensionLimitedEOS) else None

    def cavitation_density(self) -> float | None:
        """With a tension limit, the density (pg/um^3) below which the continuity equation does not
        lower a particle's (TensionLimitedEOS.cavitation_density); None without one."""
        eos = self.eos()
        return eos.cavitation_density() if isinstance(eos, TensionLimitedEOS) else None

    @staticmethod
    def _limited(eos: EOS, num: "Numerics", speed_mps) -> EOS:
        """``eos`` with the tension limit of ``num``; ``speed_mps()`` the largest expected speed (m/s)."""
        floor = num.pressure_floor_kpa
        if floor is None:
            return eos
        if floor == "auto":  # the dynamic pressure rho0 U^2: pg/um^3 (um/us)^2 = kPa
            u = speed_mps()
            floor = -eos.rho0 * u * u
        return TensionLimitedEOS(base=eos, floor_kpa=floor)

    def timestep(self) -> TimeStep:
        """The time step and its reasons (see _compute_timestep)."""
        return self._timestep

    def _compute_timestep(self) -> TimeStep:
        """dt = min(cfl * spacing / (c_max + v_max), 0.125 spacing^2 rho0 / mu,
        0.25 sqrt(rho0 spacing^3 / (2 pi sigma))).

        c_max is the largest sound speed on the reference curve for 0.98..1.02 rho0
        (the water-hammer compression rho c v of a 30 m/s impact is about 2 %);
        v_max the largest initial particle speed.  The viscous limit applies only with
        a physical viscosity, the capillary one with surface tension.  An explicit numerics.dt_us is used if below the limit.
        """
        eos = self.eos()
        rho = eos.rho0 * np.linspace(0.98, 1.02, 41)
        c_max = float(np.sqrt(np.max(eos.sound_speed_sq(rho))))
        v_max = max(d.max_speed_mps() for d in self.drops)
        s = self.numerics.spacing_um
        acoustic = self.numerics.cfl * s / (c_max + v_max)
        mu = self.material.viscosity_mpas
        viscous = 0.125 * s * s * eos.rho0 / mu if mu > 0 else math.inf
        sigma = self.material.surface_tension
        # capillary waves of the spacing's wavelength (Brackbill et al. 1992; Morris 2000)
        capillary = 0.25 * math.sqrt(eos.rho0 * s**3 / (2.0 * math.pi * sigma)) if sigma > 0 else math.inf
        limit = min(acoustic, viscous, capillary)
        if limit == acoustic:
            reason = f"acoustic: {self.numerics.cfl} x spacing {s:.4g} um / (c_max {c_max:.5g} + v_max {v_max:.4g} m/s)"
        elif limit == viscous:
            reason = f"viscous: 0.125 spacing^2 rho0/mu, mu = material.viscosity_mpas = {mu} mPa s"
        else:
            reason = (f"capillary: 0.25 sqrt(rho0 spacing^3 / (2 pi sigma)), sigma = material.surface_tension_npm = "
                      f"{self.material.surface_tension_npm} N/m")
        dt = limit if self.numerics.dt_us is None else min(self.numerics.dt_us, limit)
        if self.numerics.dt_us is not None and self.numerics.dt_us <= limit:
            reason = f"numerics.dt_us given, below the limit {limit:.4g} us ({reason})"
        return TimeStep(dt, acoustic, viscous, c_max, v_max, reason, capillary)

    def steps(self) -> dict:
        """Step counts: total, dump and thermo intervals (at least 1)."""
        dt = self.timestep().dt_us
        total = max(1, math.ceil(self.run.end_time_us / dt - 1e-9))
        return {"total": total,
                "dump": max(1, round(self.run.dump_interval_us / dt)),
                "thermo": max(1, round(self.run.thermo_interval_us / dt)),
                "restart": max(1, round(self.run.restart_interval_us / dt))}

    # ------------------------------------------------------------------ (de)serialise
    def to_dict(self, portable: bool = True) -> dict:
        """The scenario as plain data.  ``portable``: what TOML can hold (a Python velocity field is
        refused; ``generate`` stores it first); otherwise the fields are kept as Python objects."""
        def clean(obj):
            if isinstance(obj, tuple):
                return [clean(v) for v in obj]
            if isinstance(obj, dict):
                return {k: clean(v) for k, v in obj.items() if v is not None}
            return obj

        drops = []
        for i, d in enumerate(self.drops):
            vf = d.velocity_field
            if portable and vf is not None and not isinstance(vf, StoredField):
                raise ScenarioError(f"drops[{i}].velocity_field is a Python object and cannot be written to TOML "
                                    "by itself: generate() stores it in the run folder (velocity_field.{i}.npy)")
            dd = {f.name: getattr(d, f.name) for f in dataclasses.fields(Drop) if f.name != "velocity_field"}
            if d.towards_um is not None:
                dd.pop("velocity_mps")  # derived from towards_um and speed_mps
            dd = clean(dd)
            if vf is not None:
                dd["velocity_field"] = vf.to_toml() if portable else vf
            drops.append(dd)
        out = {"name": self.name, "description": self.description}
        for part in ("material", "numerics", "run"):
            out[part] = clean(dataclasses.asdict(getattr(self, part)))
        if getattr(self, "_sound_auto", False):
            out["material"]["sound_speed_mps"] = "auto"
        if self.collision is not None:
            out["collision"] = clean(dataclasses.asdict(self.collision))  # the drops follow from it
        else:
            out["drops"] = drops
        return out

    @classmethod
    def from_dict(cls, data: dict, base_dir: str | Path | None = None) -> "Scenario":
        """From plain data (a TOML document); a stored velocity field's file is read from ``base_dir``."""
        if not isinstance(data, dict):
            raise ScenarioError("a scenario must be a table")
        _known_keys("", data, cls)
        for key in ("name", "drops"):
            if key not in data and not (key == "drops" and "collision" in data):
                raise ScenarioError(f"missing required key {key!r}" + (" (or collision)" if key == "drops" else ""))
        fields = {}
        if isinstance(data.get("drops"), list):  # Python objects (fields) are shared, not copied
            for i, d in enumerate(data["drops"]):
                if isinstance(d, dict) and "velocity_field" in d:
                    vf = d["velocity_field"]
                    fields[i] = StoredField.load(f"drops[{i}].velocity_field", vf, base_dir) if isinstance(vf, dict) else vf
        data = copy.deepcopy({**data, "drops": [{k: v for k, v in d.items() if k != "velocity_field"}
                                                if isinstance(d, dict) else d for d in data["drops"]]}
                             if fields else data)
        for i, vf in fields.items():
            data["drops"][i]["velocity_field"] = vf
        return cls(**data)

    def to_toml(self) -> str:
        import tomli_w

        return tomli_w.dumps(self.to_dict())

    @classmethod
    def from_toml(cls, text: str, base_dir: str | Path | None = None) -> "Scenario":
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise ScenarioError(f"malformed TOML: {exc}") from None
        return cls.from_dict(data, base_dir)

    @classmethod
    def load(cls, path: str | Path) -> "Scenario":
        p = Path(path)
        if not p.is_file():
            raise ScenarioError(f"scenario file {p} does not exist")
        return cls.from_toml(p.read_text(), base_dir=p.parent)

    def with_stored_fields(self, particles, out_dir: Path) -> "Scenario":
        """This scenario with every Python velocity field evaluated at its drop's particles and
        written to ``out_dir/velocity_field.{i}.npy`` (atomically); scenario.toml then refers to it."""
        from .io.atomic import atomic_write_bytes

        drops, changed = list(self.drops), False
        for i, d in enumerate(drops):
            vf = d.velocity_field
            if vf is None or isinstance(vf, StoredField):
                continue
            changed = True
            values = d.field_values(particles.x_um[particles.drop == i])
            name = f"velocity_field.{i}.npy"
            buf = io.BytesIO()
            np.save(buf, np.ascontiguousarray(values, dtype="<f8"), allow_pickle=False)
            atomic_write_bytes(Path(out_dir) / name, buf.getvalue())
            drops[i] = dataclasses.replace(d, velocity_field=StoredField(name, StoredField.digest(values), values))
        return dataclasses.replace(self, drops=tuple(drops)) if changed else self

    def content_hash(self) -> str:
        """SHA-256 (first 16 hex digits) of the canonical JSON of the resolved scenario.

        The output folder and the rank count do not change the physics and are left out.
        """
        d = self.to_dict_for_hash()
        blob = json.dumps(d, sort_keys=True, separators=(",", ":"), default=repr).encode()
        return hashlib.sha256(blob).hexdigest()[:16]

    def to_dict_for_hash(self) -> dict:
        if self.collision is not None:  # its drops have no velocity fields
            d = self.to_dict()
        else:
            d = dataclasses.replace(self, drops=tuple(dataclasses.replace(x, velocity_field=None)
                                                      for x in self.drops)).to_dict()
        if any(x.velocity_field is not None for x in self.drops):
            # a field by its values (array or stored: the same hash) or a callable's name
            d["velocity_fields"] = [_describe_field(x.velocity_field) for x in self.drops]
        d["run"].pop("output_dir", None)
        d["run"].pop("ranks", None)
        d["run"].pop("dump_digits", None)  # output precision, not physics
        d["run"].pop("restart_interval_us", None)
        d["run"].pop("heat_by_term", None)  # a diagnostic output: the trajectory is the same
        d["numerics"].pop("courant_limit", None)  # a check that stops a run, not a change to it
        d["numerics"].pop("mach_limit", None)
        for drop in d.get("drops", []):
            if not drop.get("extension_rate_per_us"):
                drop.pop("extension_rate_per_us", None)  # absent before it existed
        if d["numerics"].get("packing") == "lattice":
            d["numerics"].pop("packing", None)  # absent before it existed
        if not d["numerics"].get("xsph_eps"):
            d["numerics"].pop("xsph_eps", None)  # absent before it existed
        if not d["numerics"].get("shift_sheet_normal"):
            d["numerics"].pop("shift_sheet_normal", None)  # absent before it existed
        if not d["numerics"].get("shifting"):
            d["numerics"].pop("shifting", None)
            d["numerics"].pop("surface_threshold", None)
            d["numerics"].pop("shift_sheet_normal", None)
        if d["numerics"].get("pressure_floor_kpa") is not None:
            # the integrator's cavitation density came with it a commit later: runs made before had none
            d["numerics"]["cavitation"] = True
        if d["numerics"].get("viscosity_form") == "morris":
            d["numerics"].pop("viscosity_form", None)  # absent before it existed
        if not d["material"].get("surface_tension_npm"):
            d["material"].pop("surface_tension_npm", None)  # absent before it existed: keep those hashes
            d["numerics"].pop("tension_model", None)
            d["numerics"].pop("tension_net_force", None)
        if d["numerics"].get("tension_curvature") == "level":
            d["numerics"].pop("tension_curvature", None)  # absent before it existed
        for key in ("tension_own_side", "tension_sheet_faces", "tension_smooth_normals"):
            if not d["numerics"].get(key):
                d["numerics"].pop(key, None)  # absent before it existed
        if d["numerics"].get("tension_net_force") == "keep":
            d["numerics"].pop("tension_net_force", None)  # absent before it existed: the runs made then kept it
        # with surface tension the model is always hashed: runs made before it existed used "reliable"
        # and must not be taken for "layer" runs
        d.pop("description", None)
        return d

    def with_overrides(self, overrides: dict[str, Any]) -> "Scenario":
        """A new scenario with dotted-key overrides applied, e.g. {"numerics.particles": 3000}
        (velocity fields are kept as they are: a stored one fits only its own resolution)."""
        d = self.to_dict(portable=False)
        for key, value in overrides.items():
            parts = key.split(".")
            target = d
            for i, p in enumerate(parts[:-1]):
                if p.startswith("drops[") and p.endswith("]"):
                    idx = int(p[6:-1])
                    if idx >= len(d["drops"]):
                        raise ScenarioError(f"--set {key}: there are {len(d['drops'])} drops")
                    target = d["drops"][idx]
                elif p in target and isinstance(target[p], dict):
                    target = target[p]
                else:
                    raise ScenarioError(f"--set {key}: {'.'.join(parts[:i + 1])} is not a section of the scenario")
            leaf = parts[-1]
            target[leaf] = value
            if parts[:-1] == ["numerics"] and leaf == "particles":
                target.pop("spacing_um", None)
            if parts[:-1] == ["numerics"] and leaf == "spacing_um":
                target.pop("particles", None)
            if leaf == "velocity_mps":
                target.pop("towards_um", None)
                target.pop("speed_mps", None)
            if leaf in ("towards_um", "speed_mps"):
                target.pop("velocity_mps", None)
            if parts == ["run", "end_time_us"]:
                # intervals follow the new end time unless they are overridden too
                for interval in ("dump_interval_us", "thermo_interval_us"):
                    if f"run.{interval}" not in overrides:
                        d["run"].pop(interval, None)
        return Scenario.from_dict(d)


def _describe_field(vf):
    if vf is None:
        return None
    if callable(vf):
        return f"callable:{getattr(vf, '__module__', '')}.{getattr(vf, '__qualname__', repr(vf))}"
    return "array:" + (vf.sha256 if isinstance(vf, StoredField) else StoredField.digest(vf))[:16]


def parse_override(text: str) -> tuple[str, Any]:
    """'numerics.particles=3000' -> ('numerics.particles', 3000); values are TOML literals
    (numbers, true/false, "strings", [lists]); a bare word is taken as a string."""
    if "=" not in text:
        raise ScenarioError(f"--set {text!r}: expected KEY=VALUE")
    key, raw = text.split("=", 1)
    key, raw = key.strip(), raw.strip()
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    return key, value
