"""The unit table of lammps-drops: LAMMPS ``units micro``, in one place.

Every quantity in the package is in these units unless its name says otherwise
(``speed_mps``, ``time_ms``).  ``convert(value, quantity, to=...)`` turns a value in
micro units into the named SI-like unit.

========== ================== ==========================================
quantity   micro unit         equals
========== ================== ==========================================
length     um                 1e-6 m
time       us                 1e-6 s = 1e-3 ms
mass       pg                 1e-15 kg
velocity   um/us              1 m/s = 1 mm/ms
density    pg/um^3            1000 kg/m^3 (water: 1.0)
pressure   pg/(um us^2)       1 kPa
energy     pg um^2/us^2       1e-15 J (specific: um^2/us^2 = 1 J/kg)
viscosity  pg/(um us)         1 mPa s (water: about 1.0)
surface t. pg/us^2            1 mN/m (water: 72)
========== ================== ==========================================
"""

from __future__ import annotations

#: factor from one micro unit of each quantity to the named unit
UNITS: dict[str, dict[str, float]] = {
    "length": {"um": 1.0, "m": 1e-6, "mm": 1e-3},
    "time": {"us": 1.0, "s": 1e-6, "ms": 1e-3},
    "mass": {"pg": 1.0, "kg": 1e-15},
    "velocity": {"um/us": 1.0, "m/s": 1.0, "mm/ms": 1.0},
    "density": {"pg/um^3": 1.0, "kg/m^3": 1000.0},
    "pressure": {"pg/(um us^2)": 1.0, "kPa": 1.0, "Pa": 1000.0},
    "energy": {"pg um^2/us^2": 1.0, "J": 1e-15},
    "specific_energy": {"um^2/us^2": 1.0, "J/kg": 1.0},
    "viscosity": {"pg/(um us)": 1.0, "Pa s": 1e-3, "mPa s": 1.0},
    "surface_tension": {"pg/us^2": 1.0, "N/m": 1e-3, "mN/m": 1.0},
}

#: the micro unit of each quantity, as written in file headers and HDF5 attributes
MICRO: dict[str, str] = {q: next(iter(u)) for q, u in UNITS.items()}


def convert(value, quantity: str, to: str, frm: str | None = None):
    """Convert ``value`` of ``quantity`` from unit ``frm`` (default: micro) to unit ``to``."""
    try:
        table = UNITS[quantity]
    except KeyError:
        raise KeyError(f"unknown quantity {quantity!r}; known: {', '.join(UNITS)}") from None
    frm = MICRO[quantity] if frm is None else frm
    for u in (frm, to):
        if u not in table:
            raise KeyError(f"unknown unit {u!r} for {quantity}; known: {', '.join(table)}")
    return value * (table[to] / table[frm])
