"""lammps-drops: colliding liquid drops with LAMMPS's SPH package.

The data flow, one module per arrow::

    Scenario (scenario.py) -> particles (geometry/) -> EOS table (eos/)
      -> deck (engine/deck.py, templates/) -> LAMMPS run (engine/runner.py, plugin sph/tabeos)
      -> dumps -> analysis -> results

Importing this package has no side effects: it neither imports ``lammps`` nor
loads MPI.  Units are LAMMPS ``micro`` throughout; see :mod:`lammps_drops.units`.
"""
from importlib.metadata import PackageNotFoundError, version

from .errors import (
    EOSError,
    LammpsDropsError,
    LammpsRunError,
    PluginError,
    ScenarioError,
)

try:
    __version__ = version("lammps-drops")
except PackageNotFoundError:  # running from a checkout without install
    __version__ = "0+unknown"

__all__ = [
    "__version__",
    "LammpsDropsError",
    "ScenarioError",
    "EOSError",
    "PluginError",
    "LammpsRunError",
]
