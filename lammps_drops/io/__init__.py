"""File writing helpers shared by every stage (atomic writes)."""
from .atomic import atomic_write_text, atomic_write_bytes, atomic_path
from .thermo import THERMO_COLUMNS, read_thermo_csv, write_thermo_csv

__all__ = ["atomic_write_text", "atomic_write_bytes", "atomic_path", "THERMO_COLUMNS", "read_thermo_csv",
           "write_thermo_csv"]
