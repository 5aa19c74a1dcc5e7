"""One MPI rank of a run: ``mpirun -np N python -m lammps_drops.engine.worker RUN_DIR``."""
import sys

from .runner import main_worker

if __name__ == "__main__":
    sys.exit(main_worker())
