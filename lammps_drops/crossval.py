"""Cross-validation of the LAMMPS path against the reference solver.

The one module that imports both engines: it builds identical states, evaluates
them with ``sph/tabeos`` in LAMMPS and with :mod:`lammps_drops.reference`, and
measures the difference.  ``validation/cross_validation/`` and the tests use it.

Error measure of a per-atom field a against b: max |a - b| over the RMS of b.
"""
from __future__ import annotations

import itertools
import logging
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from .eos import TableGrid, make_eos, write_table
from .geometry import ParticleSet
from .geometry.lattice import lattice_points
from .reference import PairList, PairOptions, Rates, State

log = logging.getLogger(__name__)

#: EOS of the single-evaluation matrix: the paper's, Tait, and shock Mie-Grueneisen (which uses e)
EOS_CASES = {"paper": {}, "tait": {}, "shock-mg": {}}
VISCOSITY_CASES = ("artificial", "morris", "newtonian")


def rel_error(a, b) -> float:
    """max |a - b| / RMS(b)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    rms = float(np.sqrt(np.mean(b * b)))
    return float(np.max(np.abs(a - b)) / rms) if rms > 0 else float(np.max(np.abs(a - b)))


def perturbed_drops(n_target: int = 2000, spacing_um: float = 1.0, seed: int = 1, jitter: float = 0.1,
                    speed_mps: float = 5.0, drho: float = 5e-3, e_scale: float = 50.0,
                    rho0: float = 1.0) -> ParticleSet:
    """Two touching perturbed-lattice drops of about ``n_target`` particles in all.

    Positions jittered by +-jitter spacings, random velocities (normal, speed_mps per
    component), densities rho0 (1 +- drho) so that part of the particles are in
    tension (P < 0), specific energies uniform in [0, e_scale] um^2/us^2.
    """
    rng = np.random.default_rng(seed)
    r = spacing_um * (3 * n_target / 2 / (4 * np.pi)) ** (1 / 3)
    ball = lattice_points("sc", spacing_um, r + spacing_um)
    ball = ball[np.linalg.norm(ball, axis=1) <= r]
    shift = np.array([r + 0.5 * spacing_um, 0.0, 0.0])
    x = np.concatenate([ball - shift, ball + shift])
    n = len(x)
    x = x + rng.uniform(-jitter, jitter, x.shape) * spacing_um
    drop = np.repeat([0, 1], len(ball))
    return ParticleSet(x_um=x, v_mps=rng.normal(0.0, speed_mps, (n, 3)), drop=drop,
                       mass_pg=rho0 * spacing_um**3, rho=rho0 * (1 + rng.uniform(-drho, drho, n)),
                       e=rng.uniform(0.0, e_scale, n), spacing_um=spacing_um)


def pair_style_line(opt: PairOptions, table: str) -> str:
    """The pair_style and pair_coeff commands of sph/tabeos that ``opt`` describes."""
    words = ["pair_style sph/tabeos", table, "kernel", opt.kernel]
    if opt.alpha or opt.beta:
        words += ["artificial", repr(opt.alpha), repr(opt.beta)]
    if opt.mu:
        words += ["morris", repr(opt.mu)]
    if opt.mu_newton:
        words += ["newtonian", repr(opt.mu_newton)]
    words += ["csound", "local" if opt.csound_mps is None else repr(opt.csound_mps)]
    if opt.astress_eps:
        words += ["astress", repr(opt.astress_eps), repr(opt.astress_n), repr(opt.astress_dp_um)]
    if opt.delta:
        words += ["delta", repr(opt.delta)]
    if opt.tension:
        words += ["tension", repr(opt.tension), opt.tension_model] + ({1: ["conserve"], 2: ["conserve_torque"]}.get(int(opt.tension_conserve), []))
        words += ["surface"] if opt.tension_surface else []
        words += ["ownside"] if opt.tension_own_side else ["sheetfaces"] if opt.tension_sheet_faces else []
        words += ["smoothnormals"] if opt.tension_smooth_normals else []
    if opt.reinit_every:
        words += ["reinit", str(opt.reinit_every), opt.reinit_mode]
    if opt.xsph_eps:
        words += ["xsph", repr(opt.xsph_eps)]
    if opt.shift_coeff:
        words += ["shift", repr(opt.shift_coeff), repr(opt.shift_uref_mps), repr(opt.shift_threshold), repr(opt.shift_dp_um)]
        words += ["sheet"] if opt.shift_sheet_normal else []
    if opt.cavitation_rho:
        words += ["cavitation", repr(opt.cavitation_rho)]
    return " ".join(words) + f"\npair_coeff 1 1 {opt.support_um!r}\n"


def _sorted(lmp, name):
    ids = np.array(lmp.numpy.extract_atom("id"), dtype=np.int64)
    return np.array(lmp.numpy.extract_atom(name), dtype=float)[np.argsort(ids)]


def _fix_sorted(lmp, fix_id):
    """A fix's per-atom array (fix pair's columns, owned atoms) sorted by atom id."""
    from lammps import LMP_STYLE_ATOM, LMP_TYPE_ARRAY

    ids = np.array(lmp.numpy.extract_atom("id"), dtype=np.int64)
    return np.array(lmp.numpy.extract_fix(fix_id, LMP_STYLE_ATOM, LMP_TYPE_ARRAY), dtype=float)[np.argsort(ids)]


def lammps_state(particles: ParticleSet, opt: PairOptions, eos, workdir: Path, steps: int = 0,
                 dt_us: float = 1e-4, skin_um: float = 0.3, heat: bool = False) -> dict:
    """f, drho, desph, x, v, rho, esph sorted by atom id after ``steps`` steps (0: one evaluation);
    with ``heat`` also the last evaluation's desph split by term (fix pair ... heat 1: (n, 4), the
    columns pressure work, artificial viscosity, viscous stress, artificial stress)."""
    from .engine.datafile import system_commands, write_data_file
    from .engine.session import open_lammps, run_commands

    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    table = workdir / "eos.table"
    write_table(eos, table, TableGrid(opt.rho_min, opt.rho_max, 2001))
    data = workdir / "particles.data"
    write_data_file(data, particles, margin_um=2 * opt.support_um)
    # the XSPH correction of the last evaluation, through fix pair (owned atoms)
    xsph = "fix xsph all pair 1 sph/tabeos xsph 0\n" if opt.xsph_eps else ""
    if opt.shift_coeff:
        xsph += "fix shift all pair 1 sph/tabeos shift 0 surface 0\n"
    if heat:
        xsph += "fix heat all pair 1 sph/tabeos heat 1\n"
    lmp = open_lammps()
    try:
        run_commands(lmp, system_commands(data) + pair_style_line(opt, str(table)) + f"""
neighbor {skin_um!r} bin
neigh_modify every 1 delay 0 check yes
fix integrate all sph/drops
{xsph}timestep {dt_us!r}
run {steps}
""")
        out = {k: _sorted(lmp, k) for k in ("f", "drho", "desph", "x", "v", "rho", "esph")}
        out["pe"] = float(lmp.get_thermo("pe"))
        if opt.xsph_eps:
            out["xsph"] = _fix_sorted(lmp, "xsph")
        if opt.shift_coeff:
            sh = _fix_sorted(lmp, "shift")
            out["shift"], out["surface"] = sh[:, :3], sh[:, 3]
        if heat:
            out["heat"] = _fix_sorted(lmp, "heat")
        return out
    finally:
        lmp.close()


def reference_evaluation(particles: ParticleSet, opt: PairOptions, eos, skin_um: float = 0.3,
                         dt_us: float = 1e-4) -> dict:
    """f, drho, desph of one evaluation of the reference rates (vest = v, as at a LAMMPS setup)."""
    s = State.from_particles(particles)
    pairs = PairList(opt.support_um, skin_um)
    pairs.build(s.x)
    rates = Rates(opt, eos)
    f, drho, desph, _ = rates.evaluate(s.x, s.v, s.rho, s.esph, s.mass, pairs, s.ids)
    out = {"f": f, "drho": drho, "desph": desph, "pe": rates.pair_energy}
    if opt.xsph_eps:
        out["xsph"] = rates.xsph_correction(s.x, s.v, s.rho, s.mass, pairs)
    if opt.shift_coeff:
        out["shift"], out["surface"] = rates.shift(s.x, s.rho, s.mass, pairs, dt_us)
    return out


def reference_steps(particles: ParticleSet, opt: PairOptions, eos, steps: int, dt_us: float = 1e-4,
                    skin_um: float = 0.3) -> dict:
    """x, v, rho, esph, f after ``steps`` steps of the reference solver, and its MLS fallback count."""
    from .reference import Solver

    solver = Solver(State.from_particles(particles), opt, eos, dt_us, skin_um)
    solver.run(steps)
    s = solver.state
    return {"x": s.x, "v": s.v, "rho": s.rho, "esph": s.esph, "f": s.f,
            "mls_fallbacks": solver.rates.mls_fallbacks}


def compare_one_step(kernel: str, reinit_mode: str, particles: ParticleSet, workdir: Path) -> dict:
    """One step with a re-initialisation in it (reinit every step) and XSPH: per-field errors of
    LAMMPS against the reference for rho (the re-initialised density), x, v and f."""
    eos = make_eos("paper")
    opt = replace(EvalCase(kernel, "artificial", "paper").options(particles.spacing_um),
                  reinit_every=1, reinit_mode=reinit_mode, rho_min=0.25)  # the plain sum halves surface densities
    lam = lammps_state(particles, opt, eos, workdir, steps=1)
    ref = reference_steps(particles, opt, eos, 1)
    spacing = particles.spacing_um
    return {"rho": rel_error(lam["rho"], ref["rho"]), "f": rel_error(lam["f"], ref["f"]),
            "v": rel_error(lam["v"], ref["v"]), "dx_spacing": float(np.max(np.abs(lam["x"] - ref["x"])) / spacing),
            "mls_fallbacks": ref["mls_fallbacks"],
            "rho_change": float(np.max(np.abs(ref["rho"] / particles.rho - 1.0)))}


@dataclass(frozen=True)
class EvalCase:
    kernel: str
    viscosity: str
    eos: str

    def options(self, spacing_um: float, support_spacings: float = 2.6) -> PairOptions:
        """Every option switched on that the case allows: astress, delta, XSPH (eps' 0.5) and particle
        shifting (A 2, U 30 m/s) with every viscosity, beta with artificial viscosity; with Morris or the
        Newtonian stress, physical water's viscosity 1 mPa s and surface tension 72 mN/m (the CSF surface
        force, layer model with Morris, its curvature referred to the surface (numerics.tension_curvature
        "surface"), reliable with the Newtonian stress: both models are covered, and with the Newtonian
        stress its net force and torque removed, numerics.tension_net_force "remove_torque")."""
        H = support_spacings * spacing_um
        base = PairOptions(support_um=H, kernel=self.kernel, astress_eps=0.2, astress_n=4.0,
                           astress_dp_um=spacing_um, delta=0.1, xsph_eps=0.5, shift_coeff=2.0, shift_uref_mps=30.0,
                           shift_threshold=0.95, shift_dp_um=spacing_um, rho_min=0.5, rho_max=1.5)
        if self.viscosity == "artificial":
            return replace(base, alpha=0.1, beta=0.2)
        if self.viscosity == "newtonian":
            return replace(base, mu_newton=1.0, tension=72.0, tension_model="reliable", tension_conserve=2)
        return replace(base, mu=1.0, tension=72.0, tension_surface=True)


def evaluation_cases() -> list[EvalCase]:
    from .reference.kernels import KERNELS

    return [EvalCase(k, v, e) for k, v, e in itertools.product(KERNELS, VISCOSITY_CASES, EOS_CASES)]


def compare_one_evaluation(case: EvalCase, particles: ParticleSet, workdir: Path) -> dict:
    """Per-field errors (rel_error) of LAMMPS against the reference for one state."""
    eos = make_eos(case.eos, **EOS_CASES[case.eos])
    opt = case.options(particles.spacing_um)
    lam = lammps_state(particles, opt, eos, workdir)
    ref = reference_evaluation(particles, opt, eos)
    out = {k: rel_error(lam[k], ref[k]) for k in ("f", "drho", "desph", "xsph", "shift")}
    out["surface_mismatch"] = int(np.count_nonzero(lam["surface"] != ref["surface"]))
    out["surface_count"] = int(np.count_nonzero(ref["surface"] == 2))
    # the surface energy sigma A (zero without tension): relative difference of the totals
    out["pe"] = abs(lam["pe"] - ref["pe"]) / abs(ref["pe"]) if ref["pe"] else abs(lam["pe"])
    out["rms_f"] = float(np.sqrt(np.mean(ref["f"] ** 2)))
    out["tension_fraction"] = float(np.mean(particles.rho < eos.rho0))
    return out


# ----------------------------------------------------------------------------- trajectories

def head_on_scenario(particles: int = 2000, speed_mps: float = 15.0, steps: int = 500, dump_every: int = 50,
                     diameter_um: float = 10.0, gap_um: float = 1.0, material=None, **numerics):
    """Two equal drops on the x axis moving towards each other, ``steps`` steps, a dump every ``dump_every``
    (the paper's model unless ``material`` is given)."""
    from .scenario import Drop, Material, Numerics, RunControl, Scenario

    x = 0.5 * (diameter_um + gap_um)
    drops = (Drop(centre_um=(-x, 0.0, 0.0), diameter_um=diameter_um, velocity_mps=(speed_mps, 0.0, 0.0)),
             Drop(centre_um=(x, 0.0, 0.0), diameter_um=diameter_um, velocity_mps=(-speed_mps, 0.0, 0.0)))
    sc = Scenario(name="head-on", drops=drops, numerics=Numerics(particles=particles, **numerics),
                  material=material or Material(), run=RunControl(end_time_us=1.0))
    dt = sc.timestep().dt_us
    # end and dump times as whole multiples of dt (steps() rounds them back to these counts)
    # all 17 digits in the dumps, so that they resolve differences at round-off level
    return sc.with_overrides({"run.end_time_us": steps * dt, "run.dump_interval_us": dump_every * dt,
                              "run.thermo_interval_us": dump_every * dt, "run.dump_digits": 17})


def run_both(scenario, workdir: Path, ranks: int = 1, progress: bool = False) -> tuple[Path, Path]:
    """Generate the scenario twice and run it with LAMMPS (on ``ranks``) and with the reference."""
    from .engine.runner import run_folder
    from .reference.run import run_reference
    from .rundir import generate

    workdir = Path(workdir)
    lam = generate(scenario.with_overrides({"run.ranks": ranks}), workdir / f"lammps-np{ranks}", force=True)
    ref = generate(scenario, workdir / "reference", force=True)
    run_folder(lam, ranks=ranks, progress=progress)
    run_reference(ref, progress=progress)
    return lam, ref


def compare_dumps(lammps_dir: Path, reference_dir: Path) -> list[dict]:
    """Per dump frame: step, max |dx| / spacing, max |rho_a / rho_b - 1|, max |dv| / max |v|, and how
    far the particles have moved since the first frame (max, in spacings)."""
    from .analysis import frames
    from .rundir import read_manifest

    spacing = float(read_manifest(lammps_dir)["spacing_um"])
    rows, x0 = [], None
    for a, b in zip(frames(lammps_dir), frames(reference_dir), strict=True):
        if a.step != b.step:
            raise ValueError(f"dump steps differ: {a.step} vs {b.step}")
        x0 = b.x if x0 is None else x0
        rows.append({"step": a.step, "time_us": a.time_us,
                     "dx_spacing": float(np.max(np.abs(a.x - b.x)) / spacing),
                     "drho_rel": float(np.max(np.abs(a.rho / b.rho - 1.0))),
                     "dv_rel": float(np.max(np.abs(a.v - b.v)) / max(np.max(np.abs(b.v)), 1e-300)),
                     "moved_spacing": float(np.max(np.linalg.norm(b.x - x0, axis=1)) / spacing)})
    return rows


def histories(run_dir: Path) -> dict:
    """Time series (us) of KE, IE (thermo), max density (thermo) and per-drop centres of mass (dumps)."""
    from .analysis import frames
    from .io import read_thermo_csv

    th = read_thermo_csv(Path(run_dir) / "thermo.csv")
    out = {"thermo_time_us": np.array([r["Time"] for r in th]), "ke": np.array([r["KinEng"] for r in th]),
           "ie": np.array([r["c_ie"] for r in th]), "rho_max": np.array([r["c_rhomax"] for r in th])}
    t, com = [], []
    for fr in frames(run_dir):
        drops = np.unique(fr.mol)
        t.append(fr.time_us)
        com.append([fr.x[fr.mol == m].mean(axis=0) for m in drops])
    out["dump_time_us"] = np.array(t)
    out["com_um"] = np.array(com)  # (frames, drops, 3)
    return out


def compare_histories(a: dict, b: dict, diameters_um) -> dict:
    """Largest differences of the histories: energies relative to the largest |value| of b's history
    (KE and IE together, so an IE near 0 at t = 0 is not divided by 0), rho_max relative, the centres
    of mass relative to each drop's diameter."""
    scale_e = max(np.max(np.abs(b["ke"])), np.max(np.abs(b["ie"])))
    com = np.abs(a["com_um"] - b["com_um"]).max(axis=(0, 2)) / np.asarray(diameters_um)
    return {"ke": float(np.max(np.abs(a["ke"] - b["ke"])) / np.max(np.abs(b["ke"]))),
            "ie": float(np.max(np.abs(a["ie"] - b["ie"])) / scale_e),
            "rho_max": float(np.max(np.abs(a["rho_max"] / b["rho_max"] - 1))),
            "com": float(com.max())}


def speeds(scenario, workdir: Path, lammps_steps: int = 200, reference_steps: int = 20) -> dict:
    """Particle-steps/s of LAMMPS (one rank, in this process) and of the reference on one scenario."""

    from .engine.runner import run_in_process
    from .rundir import generate

    dt = scenario.timestep().dt_us
    sc = scenario.with_overrides({"run.end_time_us": lammps_steps * dt, "run.dump_interval_us": lammps_steps * dt,
                                  "run.thermo_interval_us": lammps_steps * dt})
    run_dir = generate(sc, Path(workdir) / f"speed-{scenario.name}", force=True)
    _, wall_lammps = run_in_process(run_dir)
    ref = reference_speed(scenario, reference_steps)
    n, wall_ref = ref["particles"], ref["wall_s"]
    return {"particles": n, "lammps_steps": lammps_steps, "lammps_wall_s": wall_lammps,
            "lammps_psps": n * lammps_steps / wall_lammps, "reference_steps": reference_steps,
            "reference_wall_s": wall_ref, "reference_psps": n * reference_steps / wall_ref}


def reference_speed(scenario, steps: int) -> dict:
    """Particle-steps/s of the reference solver on ``scenario``, over ``steps`` steps after setup."""
    import time

    from .reference.run import make_solver

    solver = make_solver(scenario)
    solver.setup()
    t0 = time.perf_counter()
    solver.run(steps)
    wall = time.perf_counter() - t0
    n = len(solver.state)
    return {"particles": n, "steps": steps, "wall_s": wall, "psps": n * steps / wall}
