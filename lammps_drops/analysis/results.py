"""results.h5 (H5MD trajectory + analysis datasets) and summary.json, written atomically.

Layout of results.h5:

    /h5md, /particles/trajectory/{position,velocity,box}   H5MD, by MDAnalysis's H5MDWriter
    /observables/{mol,rho,esph,e,p,x,y,z,vx,vy,vz}/value   per-atom fields per frame (ts.data)
    /analysis/<analysis>/<result>                          every result array, attribute "unit"

Root attributes: scenario_hash, engine, versions (JSON), created.  Read the trajectory
back with ``MDAnalysis.Universe(particles.data, results.h5, format="H5MD",
atom_style=..., convert_units=False)``: lengths um, velocities um/us (= m/s), times us.
The trajectory's elements carry no H5MD ``unit`` attribute, because MDAnalysis's H5MD
reader refuses um and us (it knows A, nm, ps, ns ...); their units are in the JSON
attribute ``units`` of /particles/trajectory instead.
The file is written under a temporary name and renamed when complete.
"""
from __future__ import annotations

import json
import time

import numpy as np

from ..io import atomic_path, atomic_write_text

#: unit of a result, from the end of its name
_SUFFIX_UNITS = {"_um": "um", "_us": "us", "_mps": "m/s (= um/us)", "_pg": "pg", "_um2": "um^2",
                 "kinetic": "pg um^2/us^2 (1e-15 J)", "internal": "pg um^2/us^2 (1e-15 J)",
                 "total": "pg um^2/us^2 (1e-15 J)", "pair": "pg um^2/us^2 (1e-15 J)",
                 "_heat": "pg um^2/us^2 (1e-15 J)"}


def unit_of(name: str) -> str:
    for suffix, unit in _SUFFIX_UNITS.items():
        if name.endswith(suffix):
            return unit
    return "1"


def write_results_h5(path, universe, analyses: dict, provenance: dict) -> None:
    """The trajectory of ``universe`` as H5MD plus ``analyses`` (name -> AnalysisBase) under /analysis."""
    import h5py
    from MDAnalysis.coordinates.H5MD import H5MDWriter

    with atomic_path(path) as tmp:
        with H5MDWriter(str(tmp), universe.atoms.n_atoms, convert_units=False, velocities=True,
                        forces=False, author="lammps-drops") as w:
            for _ in universe.trajectory:
                w.write(universe.atoms)
        with h5py.File(tmp, "r+") as f:
            f["particles/trajectory"].attrs["units"] = json.dumps(
                {"position": "um", "velocity": "um us-1 (= m/s)", "box": "um", "time": "us"})
            for key, val in provenance.items():
                f.attrs[key] = val if isinstance(val, (str, int, float)) else json.dumps(val)
            f.attrs["created"] = time.strftime("%Y-%m-%dT%H:%M:%S%z")
            grp = f.create_group("analysis")
            for name, ana in analyses.items():
                g = grp.create_group(name)
                g.attrs["description"] = (type(ana).__doc__ or "").strip().split("\n\n")[0]
                for key, value in ana.results.items():
                    arr = np.asarray(value)
                    if arr.dtype == object:
                        continue
                    d = g.create_dataset(key, data=arr)
                    d.attrs["unit"] = unit_of(key)


def write_summary(path, summary: dict) -> None:
    atomic_write_text(path, json.dumps(summary, indent=2, sort_keys=True, default=_jsonable) + "\n")


def _jsonable(obj):
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    raise TypeError(f"not JSON serialisable: {type(obj)}")
