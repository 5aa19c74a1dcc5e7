"""lammps-drops: colliding liquid drops with LAMMPS's SPH package.

The data flow, one module per arrow::

    Scenario (scenario.py) -> particles (geometry/) -> EOS table (eos/)
      -> deck (engine/deck.py, templates/) -> LAMMPS run (engine/runner.py, plugin sph/tabeos)
      -> dumps -> analysis -> results

Importing this package has no side effects: it neither imports ``lammps`` nor
loads MPI.  Units are LAMMPS ``micro`` throughout; see :mod:`lammps_drops.units`.

The public API (README, "Python")::

    from lammps_drops import Scenario, Drop, Material, Numerics, RunControl, preset, generate, run, analyze, Run

each name is imported from its module the first time it is used.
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

#: public name -> (module, attribute), imported on first use (PEP 562): no import cost until then
_API = {
    "Scenario": ("scenario", "Scenario"), "Drop": ("scenario", "Drop"), "Material": ("scenario", "Material"),
    "Numerics": ("scenario", "Numerics"), "RunControl": ("scenario", "RunControl"),
    "PAPER_SCHEME": ("scenario", "PAPER_SCHEME"),
    "preset": ("presets", "preset"), "preset_names": ("presets", "preset_names"),
    "generate": ("rundir", "generate"), "run": ("api", "run"), "analyze": ("api", "analyze"), "Run": ("api", "Run"),
    "extend": ("api", "extend"),
}


def __getattr__(name):
    if name in _API:
        import importlib

        module, attr = _API[name]
        value = getattr(importlib.import_module(f".{module}", __name__), attr)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_API))


__all__ = [
    *_API,
    "__version__",
    "LammpsDropsError",
    "ScenarioError",
    "EOSError",
    "PluginError",
    "LammpsRunError",
]
