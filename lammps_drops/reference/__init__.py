"""An independent NumPy implementation of the equations of docs/equations.md.

It shares nothing with the LAMMPS path but the scenario, the particles and the
EOS formulas: it never imports the deck, the runner, the plugin or ``lammps``.
"""
from . import tension
from .kernels import KERNELS, make_kernel
from .neighbours import PairList
from .options import PairOptions
from .rates import PerAtomEOS, Rates
from .solver import Solver, State

__all__ = ["tension", "KERNELS", "make_kernel", "PairList", "PairOptions", "PerAtomEOS", "Rates", "Solver", "State"]
