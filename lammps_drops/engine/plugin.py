"""Finding and loading the sph/tabeos plugin and the MPI library the LAMMPS wheel needs.

The wheel's liblammps.so needs libmpi.so.12 from the ``mpich`` wheel, which is
not on its rpath.  :func:`preload_mpi` loads it with RTLD_GLOBAL before the first
LAMMPS instance is made, so ``import lammps_drops`` users set no environment
variable.  The plugin loader in LAMMPS checks nothing about ABI compatibility,
so :func:`check_lammps_version` compares the running LAMMPS with the one the
plugin was compiled for before ``plugin load``.
"""
from __future__ import annotations

import ctypes
import functools
import importlib.metadata as md
import logging
from pathlib import Path

from ..errors import PluginError

log = logging.getLogger(__name__)

#: the LAMMPS version (lammps.version() integer) the plugin is built for
LAMMPS_VERSION = 20250722
PAIR_STYLE = "sph/tabeos"
PLUGIN_NAME = "dropsplugin.so"


def plugin_dir() -> str:
    """Folder holding dropsplugin.so (the ``lammps.plugins`` entry point of the wheel's ``lmp``)."""
    return str(Path(__file__).resolve().parent / "lib")


def plugin_path() -> Path:
    """Path of the compiled plugin; PluginError if the package was installed without it."""
    p = Path(plugin_dir()) / PLUGIN_NAME
    if not p.is_file():
        raise PluginError(
            f"the sph/tabeos plugin {p} is missing: lammps-drops must be installed with pip "
            "(pip install -e . or pip install .), which compiles it")
    return p


@functools.cache
def mpi_library() -> Path:
    """libmpi.so.12 of the mpich wheel that the LAMMPS wheel was built against."""
    try:
        files = md.files("mpich") or []
    except md.PackageNotFoundError:
        raise PluginError("the mpich wheel is not installed (lammps[mpi] pulls it in)") from None
    for f in files:
        if str(f).endswith("libmpi.so.12"):
            return Path(f.locate()).resolve()
    raise PluginError("libmpi.so.12 not found in the mpich wheel")


@functools.cache
def mpi_bin(name: str = "mpirun") -> Path:
    """mpirun/mpiexec of the mpich wheel (next to the venv's python)."""
    for f in md.files("mpich") or []:
        if str(f).endswith(f"bin/{name}"):
            return Path(f.locate()).resolve()
    raise PluginError(f"{name} not found in the mpich wheel")


@functools.cache
def preload_mpi() -> None:
    """Load libmpi.so.12 globally so that liblammps.so resolves against it (idempotent)."""
    lib = mpi_library()
    ctypes.CDLL(str(lib), mode=ctypes.RTLD_GLOBAL)
    log.debug("preloaded %s", lib)


def check_lammps_version(lmp) -> None:
    ver = lmp.version()
    if ver != LAMMPS_VERSION:
        raise PluginError(
            f"LAMMPS {ver} is running, but the sph/tabeos plugin is built for {LAMMPS_VERSION}; "
            "reinstall lammps-drops against the running LAMMPS wheel")


def load_plugin(lmp) -> None:
    """``plugin load`` the sph/tabeos plugin into a LAMMPS instance, checking the version first."""
    check_lammps_version(lmp)
    if not lmp.has_style("pair", PAIR_STYLE):
        lmp.command(f"plugin load {plugin_path()}")
    if not lmp.has_style("pair", PAIR_STYLE):
        raise PluginError(f"plugin {plugin_path()} loaded, but pair style {PAIR_STYLE} is not available")
