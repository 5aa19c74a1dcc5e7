"""Run a scenario with the reference solver into a run folder, in the LAMMPS path's formats.

Reads ``scenario.toml`` of the folder, builds the same particles as the LAMMPS
path, and writes traj.lammpstrj (every dump interval, from step 0), thermo.csv
(every thermo interval and the last step), final.dump (%.17g) and the manifest
(engine "reference", status, wall time).  The dump's ``p`` column is the pressure
of the last force evaluation, as the deck's ``fix pair`` reports it.
"""
from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ScenarioError
from ..geometry import box_bounds
from ..io import atomic_write_text, write_thermo_csv
from ..io.dump import FINAL_COLUMNS, DumpWriter, format_frame
from ..progress import progress_bar
from ..rundir import make_particles, update_manifest
from ..scenario import Scenario
from .options import PairOptions
from .solver import Solver, State

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class ReferenceRecord:
    run_dir: Path
    steps: int
    wall_s: float
    thermo: list


def make_solver(scenario: Scenario) -> Solver:
    """A solver set up for ``scenario``: its particles, options, EOS formula and time step."""
    state = State.from_particles(make_particles(scenario))
    num = scenario.numerics
    return Solver(state, PairOptions.from_scenario(scenario), scenario.eos(), scenario.timestep().dt_us,
                  skin_um=num.skin_spacings * num.spacing_um)


def _thermo_row(state: State, dt_us: float, pe: float) -> dict:
    ke, ie = state.kinetic_energy(), state.internal_energy()
    row = {"Step": state.step, "Time": state.step * dt_us, "KinEng": ke, "c_ie": ie, "PotEng": pe,
           "v_etot": ke + ie + pe,
           "c_rhomin": float(state.rho.min()), "c_rhomax": float(state.rho.max())}
    return {k: float(f"{v:.10g}") for k, v in row.items()}  # the deck's thermo format, %.10g


class _Box:
    """The box as ``boundary m m m`` keeps it: the data file's box, grown to hold the atoms."""

    def __init__(self, x_um, margin_um):
        self.box = box_bounds(x_um, margin_um)

    def update(self, x_um) -> np.ndarray:
        self.box[:, 0] = np.minimum(self.box[:, 0], x_um.min(axis=0))
        self.box[:, 1] = np.maximum(self.box[:, 1], x_um.max(axis=0))
        return self.box


def _columns(state: State, with_eos: bool = True) -> dict:
    cols = {"id": state.ids, "mol": state.mol, "x": state.x[:, 0], "y": state.x[:, 1], "z": state.x[:, 2],
            "vx": state.v[:, 0], "vy": state.v[:, 1], "vz": state.v[:, 2], "rho": state.rho, "esph": state.esph}
    if with_eos:
        cols["e"] = state.esph / state.mass
        cols["p"] = state.eos_values.pressure
    return cols


def run_reference(run_dir: str | Path, progress: bool = True) -> ReferenceRecord:
    """Run the scenario of a run folder with the reference solver; the manifest records the outcome."""
    run_dir = Path(run_dir).resolve()
    if not (run_dir / "scenario.toml").is_file():
        raise ScenarioError(f"{run_dir} is not a run folder (no scenario.toml); generate it first")
    scenario = Scenario.load(run_dir / "scenario.toml")
    steps = scenario.steps()
    total, every_dump, every_thermo = steps["total"], steps["dump"], steps["thermo"]
    dt = scenario.timestep().dt_us
    solver = make_solver(scenario)
    state = solver.state
    box = _Box(state.x, 2 * scenario.numerics.support_um)
    update_manifest(run_dir, status="running", engine="reference", ranks=1,
                    started=time.strftime("%Y-%m-%dT%H:%M:%S%z"))
    bar, update = progress_bar(total, run_dir.name, dt, progress)
    rows: list[dict] = []
    t0 = time.perf_counter()
    writer = DumpWriter(run_dir / "traj.lammpstrj", fmt=f"%.{scenario.run.dump_digits}g")
    try:
        def output(s: State):
            if s.step % every_dump == 0:
                writer.write(s.step, box.update(s.x), _columns(s))
            if s.step % every_thermo == 0 or s.step == total:
                rows.append(_thermo_row(s, dt, solver.rates.pair_energy))
            update(s.step, time.perf_counter() - t0)

        solver.run(total, callback=output)
    except BaseException as exc:
        bar.close()
        writer.close()  # what was computed stays readable
        write_thermo_csv(run_dir / "thermo.csv", rows)
        update_manifest(run_dir, status="failed", reason=str(exc) or type(exc).__name__,
                        engine_wall_s=round(time.perf_counter() - t0, 3), failed_step=state.step)
        raise
    bar.close()
    writer.close()
    wall = time.perf_counter() - t0
    atomic_write_text(run_dir / "final.dump",
                      format_frame(state.step, box.update(state.x), _columns(state, with_eos=False),
                                   names=FINAL_COLUMNS, fmt="%.17g"))
    write_thermo_csv(run_dir / "thermo.csv", rows)
    update_manifest(run_dir, status="finished", reason=None, engine_wall_s=round(wall, 3),
                    pair_list_builds=solver.pairs.builds, finished=time.strftime("%Y-%m-%dT%H:%M:%S%z"))
    log.info("%s: %d reference steps in %.1f s (%.3g particle-steps/s)", run_dir, total, wall,
             len(state) * total / wall if wall > 0 else float("nan"))
    return ReferenceRecord(run_dir, total, wall, rows)
