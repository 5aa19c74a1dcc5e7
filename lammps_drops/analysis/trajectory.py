"""Reading a run folder's trajectory with MDAnalysis.

Topology from ``particles.data`` (atom_style sph: id type rho esph cv x y z), the
trajectory from ``traj.lammpstrj`` through MDAnalysis's LAMMPSDUMP reader with the
deck's extra columns (mol, rho, esph, e, p) as per-frame data.  MDAnalysis keeps
positions in float32 and shifted to a box origin at 0; :func:`frames` also reads
x, y, z, vx, vy, vz as float64 extra columns, in the simulation's own coordinates,
for comparisons at round-off level.  Times are in us (the run's dt is passed in).
"""
from __future__ import annotations

import functools
import json
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import TrajectoryError
from ..io.dump import HEAT_COLUMNS  # run.heat_by_term's columns, averaged over the dump interval ending at a frame

DATA_ATOM_STYLE = "id type rho esph cv x y z"
EXTRA_COLUMNS = ["mol", "rho", "esph", "e", "p"]
EXACT_COLUMNS = ["x", "y", "z", "vx", "vy", "vz"]


def dump_columns(path: str | Path) -> list[str]:
    """The per-atom columns a dump's first frame names (its ITEM: ATOMS line)."""
    with open(path) as fh:
        for line in fh:
            if line.startswith("ITEM: ATOMS"):
                return line.split()[2:]
    raise TrajectoryError(f"{path}: no ITEM: ATOMS line (not a LAMMPS dump?)")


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


#: the most memory the frame cache of :func:`open_universe` holds (bytes); frames beyond it are re-read
CACHE_BYTES = 1 << 30


@functools.lru_cache(maxsize=None)
def _cached_dump_reader():
    """MDAnalysis's LAMMPSDUMP reader with a cache of the parsed frames: the analysis pass, the
    figures and the results file each go through the trajectory, and parsing the text dump is
    most of an analysis's time (0.24 s per frame of 26,541 atoms).  The cache holds copies of
    what the parser filled in (before on-the-fly transformations) up to ``CACHE_BYTES``."""
    from MDAnalysis.coordinates.LAMMPS import DumpReader

    class CachedDumpReader(DumpReader):
        format = "LAMMPSDROPSDUMP"  # a name of its own, so that MDAnalysis's LAMMPSDUMP stays as it is

        def __init__(self, *args, **kwargs):
            self._frame_cache, self._cached_bytes = {}, 0
            super().__init__(*args, **kwargs)

        def _read_next_timestep(self):
            ts = self.ts
            k = ts.frame + 1
            hit = self._frame_cache.get(k)
            if hit is not None:
                pos, vel, dims, data = hit
                ts.frame = k
                ts.positions = pos
                ts.velocities = vel
                ts.dimensions = dims
                ts.data = {key: (v.copy() if isinstance(v, np.ndarray) else v) for key, v in data.items()}
                return ts
            offsets = getattr(self, "_offsets", None)  # None while the reader is being set up
            if offsets is not None and 0 <= k < len(offsets) and self._file.tell() != offsets[k]:
                self._file.seek(offsets[k])  # after frames served from the cache
            ts = super()._read_next_timestep()
            size = ts.positions.nbytes * 2 + sum(v.nbytes for v in ts.data.values() if isinstance(v, np.ndarray))
            if self._cached_bytes + size <= CACHE_BYTES:
                self._frame_cache[k] = (ts.positions.copy(), ts.velocities.copy(), np.array(ts.dimensions),
                                        {key: (v.copy() if isinstance(v, np.ndarray) else v)
                                         for key, v in ts.data.items()})
                self._cached_bytes += size
            return ts

    return CachedDumpReader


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
    if set(HEAT_COLUMNS) <= set(dump_columns(traj)):
        cols = cols + list(HEAT_COLUMNS)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # MDAnalysis warns about guessed attributes
        u = mda.Universe(str(run_dir / "particles.data"), str(traj), format=_cached_dump_reader(),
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
    #: (n, 4), HEAT_COLUMNS, where the run dumped them (run.heat_by_term), else None
    heat: np.ndarray | None = None


def frames(run_dir: str | Path, trajectory: str = "traj.lammpstrj"):
    """Iterate over the frames of a run folder's dump as :class:`Frame` objects."""
    u = open_universe(run_dir, trajectory, exact=True)
    for ts in u.trajectory:
        d = ts.data
        yield Frame(step=int(d["step"]), time_us=float(ts.time),
                    x=np.column_stack([d["x"], d["y"], d["z"]]), v=np.column_stack([d["vx"], d["vy"], d["vz"]]),
                    mol=np.asarray(d["mol"]).astype(np.int64), rho=np.asarray(d["rho"], float),
                    esph=np.asarray(d["esph"], float), e=np.asarray(d["e"], float), p=np.asarray(d["p"], float),
                    heat=np.column_stack([np.asarray(d[c], float) for c in HEAT_COLUMNS]) if HEAT_COLUMNS[0] in d else None)
