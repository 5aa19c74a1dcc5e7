"""thermo.csv: one row per thermo output, the columns of the deck's thermo_style.

Step, Time (us), KinEng, c_ie and PotEng (kinetic, internal and pair energy, the last
the surface energy sigma A of the CSF model, zero without surface tension; pg um^2/us^2), v_etot (their sum),
c_rhomin and c_rhomax (pg/um^3); both engines write it.
"""
from __future__ import annotations

import csv
import io
from pathlib import Path

from .atomic import atomic_write_text

THERMO_COLUMNS = ("Step", "Time", "KinEng", "c_ie", "PotEng", "v_etot", "c_rhomin", "c_rhomax")


def write_thermo_csv(path: Path, rows: list[dict]) -> None:
    if not rows:
        return
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(rows[0]))
    w.writeheader()
    w.writerows(rows)
    atomic_write_text(path, buf.getvalue())


def read_thermo_csv(path: Path) -> list[dict]:
    with open(path, newline="") as fh:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(fh)]
