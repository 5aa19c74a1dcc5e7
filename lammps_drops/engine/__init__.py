"""The LAMMPS path: plugin, data file, deck, runner.  The only subpackage that imports ``lammps``."""
