"""Equations of state and the table file the sph/tabeos pair style reads.

Every EOS here has the Mie-Grueneisen form

    P(rho, e) = P_ref(rho) + Gamma(rho) rho (e - e_ref(rho))

with rho in pg/um^3, e the specific internal energy in um^2/us^2 (= J/kg) and
P in kPa (micro units, :mod:`lammps_drops.units`).  The paper's polynomial EOS
and Tait have Gamma = 0; the shock Mie-Grueneisen form uses the energy term.
"""
from .models import EOS, PolynomialEOS, ShockMieGruneisenEOS, TaitEOS, TensionLimitedEOS, make_eos, EOS_NAMES
from .table import EOSTable, TableGrid, write_table, read_table

__all__ = [
    "EOS",
    "PolynomialEOS",
    "TaitEOS",
    "ShockMieGruneisenEOS",
    "TensionLimitedEOS",
    "make_eos",
    "EOS_NAMES",
    "EOSTable",
    "TableGrid",
    "write_table",
    "read_table",
]
