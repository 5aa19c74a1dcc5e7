"""A writer of LAMMPS text dumps (``dump custom``), for engines other than LAMMPS.

The reference solver writes its trajectory in exactly the layout of the deck's
``dump traj`` (columns id mol x y z vx vy vz rho esph e p, floats as %.10g or run.dump_digits, sorted
by id, box as ``boundary m m m`` shows it), so that one reader and one analysis
serve both engines.  Frames are appended to a temporary file that is renamed over
the destination when the run closes it, so a crash never leaves a dump that looks
complete under the final name.
"""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np

TRAJ_COLUMNS = ("id", "mol", "x", "y", "z", "vx", "vy", "vz", "rho", "esph", "e", "p")
FINAL_COLUMNS = ("id", "mol", "x", "y", "z", "vx", "vy", "vz", "rho", "esph")
#: run.heat_by_term: the plugin's heating by term, in the order of its columns (fix pair ... heat 1),
#: with the words figures and reports use; the dump's columns are q_<term> (pg um^2/us^3), the
#: analysis's sums <term>_heat (pg um^2/us^2)
HEAT_TERMS = (("pressure", "pressure work"), ("av", "artificial viscosity"), ("viscous", "viscous stress"),
              ("astress", "artificial stress"))
HEAT_COLUMNS = tuple(f"q_{term}" for term, _ in HEAT_TERMS)


def format_frame(step: int, box: np.ndarray, columns: dict, names=TRAJ_COLUMNS, fmt: str = "%.10g") -> str:
    """One dump frame as text; ``columns`` maps names to (n,) arrays ('id' and 'mol' integers)."""
    n = len(columns["id"])
    head = [f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{n}\nITEM: BOX BOUNDS mm mm mm\n"]
    head += [f"{lo:.16e} {hi:.16e}\n" for lo, hi in box]
    head.append("ITEM: ATOMS " + " ".join(names) + "\n")
    cols = [np.asarray(columns[k]) for k in names]
    order = np.argsort(cols[0], kind="stable")
    row_fmt = " ".join("%d" if np.issubdtype(c.dtype, np.integer) else fmt for c in cols)
    table = np.column_stack([c[order].astype(object) for c in cols])  # keeps ints as ints
    body = "\n".join(row_fmt % tuple(r) for r in table)
    return "".join(head) + body + "\n"


class DumpWriter:
    """Appends frames to ``path`` through ``path.tmp``; ``close()`` renames it into place."""

    def __init__(self, path: str | Path, fmt: str = "%.10g"):
        self.path = Path(path)
        self.fmt = fmt
        self.tmp = self.path.with_name(self.path.name + ".tmp")
        self._fh = open(self.tmp, "w")

    def write(self, step: int, box: np.ndarray, columns: dict) -> None:
        self._fh.write(format_frame(step, box, columns, fmt=self.fmt))
        self._fh.flush()

    def close(self) -> None:
        if self._fh.closed:
            return
        self._fh.flush()
        os.fsync(self._fh.fileno())
        self._fh.close()
        os.replace(self.tmp, self.path)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
