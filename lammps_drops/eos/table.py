"""The EOS table file read by the sph/tabeos pair style, and a NumPy reader of it.

Format (text; '#' starts a comment)::

    TABEOS 1
    N <n>
    RANGE <rho_lo> <rho_hi>
    RHO0 <rho0>
    rho P_ref dP_ref/drho Gamma dGamma/drho e_ref de_ref/drho      (n rows)

on a uniform grid in rho.  The plugin interpolates each of P_ref, Gamma, e_ref
with the cubic Hermite polynomial through the values and derivatives at the two
nodes of an interval (O(1) lookup by direct indexing).  A cubic Hermite
interpolant reproduces any cubic exactly, so the paper's piecewise-cubic EOS is
exact to round-off when a node sits at each branch point (rho0); for a smooth
EOS the error is at most max|f''''| drho^4 / 384.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import EOSError
from ..io import atomic_write_text
from .models import EOS

COLUMNS = ("rho", "p_ref", "dp_ref", "gamma", "dgamma", "e_ref", "de_ref")


@dataclass(frozen=True)
class TableGrid:
    """Uniform density grid of a table: rho_min..rho_max (pg/um^3), n nodes.

    The default, 0.5..1.5 rho0 with 2001 nodes (drho = 5e-4 rho0), keeps a node at
    rho0 and bounds the Tait interpolation error by about 2e-14 of A1.
    """

    rho_min: float
    rho_max: float
    n: int = 2001

    @classmethod
    def around(cls, rho0: float, lo: float = 0.5, hi: float = 1.5, n: int = 2001) -> "TableGrid":
        return cls(lo * rho0, hi * rho0, n)

    @property
    def spacing(self) -> float:
        return (self.rho_max - self.rho_min) / (self.n - 1)

    def nodes(self) -> np.ndarray:
        return self.rho_min + self.spacing * np.arange(self.n)

    def check(self, eos: EOS) -> None:
        if not (self.rho_min > 0 and self.rho_max > self.rho_min):
            raise EOSError(f"table range [{self.rho_min}, {self.rho_max}]: need 0 < rho_min < rho_max")
        if self.n < 2:
            raise EOSError(f"table n = {self.n}: must be >= 2")
        if not (self.rho_min <= eos.rho0 <= self.rho_max):
            raise EOSError(f"table range [{self.rho_min}, {self.rho_max}] does not contain rho0 = {eos.rho0}")
        for node in eos.nodes:
            k = (node - self.rho_min) / self.spacing
            if abs(k - round(k)) > 1e-9:
                raise EOSError(
                    f"table grid [{self.rho_min}, {self.rho_max}] with n = {self.n} has no node at the "
                    f"branch point rho = {node} of {eos.name}; choose rho_min, rho_max, n so that "
                    f"(rho - rho_min)/drho is an integer")


def _sample(eos: EOS, grid: TableGrid) -> np.ndarray:
    rho = grid.nodes()
    cols = [rho, np.real(eos.p_ref(rho)) + 0 * rho, eos.dp_ref(rho),
            np.real(eos.gamma(rho)) + 0 * rho, eos.dgamma(rho),
            np.real(eos.e_ref(rho)) + 0 * rho, eos.de_ref(rho)]
    return np.column_stack(cols)


def check_stable(eos: EOS, grid: TableGrid) -> None:
    """Refuse a range where c^2 <= 0 or dP/drho < 0 on the reference curve (nodes and midpoints)."""
    rho = np.sort(np.concatenate([grid.nodes(), grid.nodes()[:-1] + 0.5 * grid.spacing]))
    c2 = eos.sound_speed_sq(rho)
    bad = ~(c2 > 0)
    if bad.any():
        r = rho[bad]
        raise EOSError(f"{eos.name}: c^2 <= 0 for rho in [{r.min():.6g}, {r.max():.6g}] pg/um^3 "
                       f"inside the table range [{grid.rho_min}, {grid.rho_max}]; narrow the range")
    dp = eos.dp_ref(rho)
    bad = dp < 0
    if bad.any():
        r = rho[bad]
        raise EOSError(f"{eos.name}: dP/drho < 0 for rho in [{r.min():.6g}, {r.max():.6g}] pg/um^3 "
                       f"inside the table range [{grid.rho_min}, {grid.rho_max}]; narrow the range")


@dataclass(frozen=True)
class EOSTable:
    """A table as the plugin sees it; ``evaluate`` repeats the plugin's interpolation in NumPy."""

    data: np.ndarray  # (n, 7) in COLUMNS order
    rho0: float

    @property
    def grid(self) -> TableGrid:
        return TableGrid(float(self.data[0, 0]), float(self.data[-1, 0]), len(self.data))

    def evaluate(self, rho, e=None):
        """(P, c^2) from the table at density rho and specific energy e (default e_ref)."""
        rho = np.asarray(rho, dtype=float)
        g = self.grid
        h = g.spacing
        if np.any((rho < g.rho_min) | (rho > g.rho_max)):
            raise EOSError(f"density outside the table range [{g.rho_min}, {g.rho_max}]")
        k = np.minimum(((rho - g.rho_min) / h).astype(int), g.n - 2)
        t = (rho - g.rho_min) / h - k
        d0, d1 = self.data[k], self.data[k + 1]

        def herm(col):
            f0, f1 = d0[:, col], d1[:, col]
            s0, s1 = d0[:, col + 1] * h, d1[:, col + 1] * h
            a2 = 3 * (f1 - f0) - 2 * s0 - s1
            a3 = 2 * (f0 - f1) + s0 + s1
            return f0 + t * (s0 + t * (a2 + t * a3)), (s0 + t * (2 * a2 + 3 * t * a3)) / h

        pr, dpr = herm(1)
        gm, dgm = herm(3)
        er, der = herm(5)
        e = er if e is None else np.asarray(e, dtype=float)
        p = pr + gm * rho * (e - er)
        c2 = dpr + (gm + rho * dgm) * (e - er) - gm * rho * der + p * gm / rho
        return p, c2


def write_table(eos: EOS, path: str | Path, grid: TableGrid | None = None) -> EOSTable:
    """Check ``eos`` on ``grid`` and write the plugin's table file atomically."""
    grid = TableGrid.around(eos.rho0) if grid is None else grid
    grid.check(eos)
    check_stable(eos, grid)
    data = _sample(eos, grid)
    lines = [
        "# lammps-drops EOS table for pair style sph/tabeos",
        f"# eos: {eos.params()}",
        "# units (LAMMPS micro): rho pg/um^3, P kPa, Gamma 1, e um^2/us^2",
        "# columns: " + " ".join(COLUMNS),
        "TABEOS 1",
        f"N {grid.n}",
        f"RANGE {grid.rho_min!r} {grid.rho_max!r}",
        f"RHO0 {eos.rho0!r}",
    ]
    lines += [" ".join(f"{v:.17g}" for v in row) for row in data]
    atomic_write_text(path, "\n".join(lines) + "\n")
    return EOSTable(data, eos.rho0)


def read_table(path: str | Path) -> EOSTable:
    rho0 = None
    rows = []
    for line in Path(path).read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        key = line.split()[0]
        if key == "RHO0":
            rho0 = float(line.split()[1])
        elif key in ("TABEOS", "N", "RANGE"):
            continue
        else:
            rows.append([float(v) for v in line.split()])
    if rho0 is None or not rows:
        raise EOSError(f"{path}: not an sph/tabeos table")
    return EOSTable(np.array(rows), rho0)
