"""Reading a run folder's trajectory with MDAnalysis.

Topology from ``particles.data`` (atom_style sph: id type rho esph cv x y z), the
trajectory from ``traj.lammpstrj`` through MDAnalysis's LAMMPSDUMP reader with the
deck's extra columns (mol, rho, esph, e, p) as per-frame data.  MDAnalysis keeps
positions in float32 and shifted to a box origin at 0; :func:`frames` also reads
x, y, z, vx, vy, vz as float64 extra columns, in the simulation's own coordinates,
for comparisons at round-off level.  Times are in us (the run's dt is passed in).
"""
from __future__ import annotations

import json
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import TrajectoryError

DATA_ATOM_STYLE = "id type rho esph cv x y z"
EXTRA_COLUMNS = ["mol", "rho", "esph", "e", "p"]
EXACT_COLUMNS = ["x", "y", "z", "vx", "vy", "vz"]


def _dt_us(run_dir: Path) -> float:
    m = run_dir / "manifest.json"
    if not m.is_file():
        raise TrajectoryError(f"{run_dir}: no manifest.json, so the time step is unknown")
    return float(json.loads(m.read_text())["dt_us"])


def _simulation_coordinates(ts):
    """On-the-fly transformation: positions and velocities from the float64 columns, so that the
    Universe shows the simulation's coordinates (MDAnalysis would shift them to a box origin at 0,
    and the origin of a shrink-wrapped box moves)."""
    d = ts.data
    ts.positions = np.column_stack([d["x"], d["y"], d["z"]])
    ts.velocities = np.column_stack([d["vx"], d["vy"], d["vz"]])
    return ts


def open_universe(run_dir: str | Path, trajectory: str = "traj.lammpstrj", exact: bool = True):
    """An MDAnalysis Universe over the run folder's dump; ``ts.time`` in us.

    With ``exact`` (the default) positions and velocities are those of the simulation
    (um, m/s; float32 in ``ts.positions`` as MDAnalysis keeps them, float64 in ``ts.data``)."""
    import MDAnalysis as mda

    run_dir = Path(run_dir)
    traj = run_dir / trajectory
    if not traj.is_file():
        raise TrajectoryError(f"{run_dir}: no {trajectory}; run the folder first")
    cols = EXTRA_COLUMNS + (EXACT_COLUMNS if exact else [])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # MDAnalysis warns about guessed attributes
        u = mda.Universe(str(run_dir / "particles.data"), str(traj), format="LAMMPSDUMP",
                         atom_style=DATA_ATOM_STYLE, additional_columns=cols, dt=_dt_us(run_dir))
    if exact:
        u.trajectory.add_transformations(_simulation_coordinates)
    return u


@dataclass(frozen=True)
class Frame:
    """One dump frame, sorted by atom id, float64, the simulation's coordinates (um, m/s, us)."""

    step: int
    time_us: float
    x: np.ndarray
    v: np.ndarray
    mol: np.ndarray
    rho: np.ndarray
    esph: np.ndarray
    e: np.ndarray
    p: np.ndarray


def frames(run_dir: str | Path, trajectory: str = "traj.lammpstrj"):
    """Iterate over the frames of a run folder's dump as :class:`Frame` objects."""
    u = open_universe(run_dir, trajectory, exact=True)
    for ts in u.trajectory:
        d = ts.data
        yield Frame(step=int(d["step"]), time_us=float(ts.time),
                    x=np.column_stack([d["x"], d["y"], d["z"]]), v=np.column_stack([d["vx"], d["vy"], d["vz"]]),
                    mol=np.asarray(d["mol"]).astype(np.int64), rho=np.asarray(d["rho"], float),
                    esph=np.asarray(d["esph"], float), e=np.asarray(d["e"], float), p=np.asarray(d["p"], float))
