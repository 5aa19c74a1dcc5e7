"""A LAMMPS instance with MPI preloaded and the plugin loaded, as a context manager."""
from __future__ import annotations

import logging

from ..errors import LammpsRunError, PluginError
from .plugin import load_plugin, preload_mpi

log = logging.getLogger(__name__)

REQUIRED_STYLES = (("pair", "sph/taitwater"), ("fix", "sph"), ("fix", "pair"), ("fix", "external"))


def open_lammps(log_file: str | None = None, screen: bool = False, load: bool = True):
    """Create a ``lammps.lammps`` instance; the caller closes it (use it in a ``with`` block).

    ``log_file`` is LAMMPS's own log (None: none).  Errors in LAMMPS commands raise
    Python exceptions (the wheel is built with exceptions enabled).
    """
    preload_mpi()
    import lammps  # noqa: PLC0415  (lazy: importing lammps_drops must not load MPI)

    args = ["-nocite", "-log", log_file or "none"]
    if not screen:
        args += ["-screen", "none"]
    lmp = lammps.lammps(cmdargs=args)
    try:
        for kind, name in REQUIRED_STYLES:
            if not lmp.has_style(kind, name):
                raise PluginError(f"this LAMMPS lacks {kind} style {name}, which lammps-drops needs")
        if load:
            load_plugin(lmp)
    except BaseException:
        lmp.close()
        raise
    return lmp


def run_commands(lmp, text: str) -> None:
    """Run LAMMPS input text, turning LAMMPS errors into LammpsRunError with LAMMPS's message."""
    try:
        lmp.commands_string(text)
    except Exception as exc:  # lammps raises its own exception types (MPIAbortException, Exception)
        raise LammpsRunError(str(exc).strip()) from exc
