"""The two-drop case in PySPH's WCSPH scheme, for the performance report (optional: needs PySPH).

Same particles as the LAMMPS benchmark (two 20 um drops head-on at 15 m/s, simple cubic
lattice), Tait EOS with c0 = 1483.2 m/s, alpha 0.1, h = 1.3 spacings (support 2.6
spacings with PySPH's cubic spline), units as in LAMMPS micro (um, us, pg).  Run in a
child process: ``python pysph_two_drop.py N STEPS`` prints one JSON line.
"""
from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def run_pysph(n: int, steps: int) -> dict | None:
    r = subprocess.run([sys.executable, str(Path(__file__)), str(n), str(steps)], capture_output=True, text=True,
                       timeout=3600)
    for line in r.stdout.splitlines()[::-1]:
        if line.startswith("{"):
            return json.loads(line)
    return {"error": (r.stderr or r.stdout)[-500:]}


def _main(n: int, steps: int) -> None:
    import numpy as np
    import pysph
    from pysph.base.utils import get_particle_array
    from pysph.solver.application import Application
    from pysph.sph.scheme import WCSPHScheme

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from run import two_drop_particles

    sc, ps = two_drop_particles(n)
    dx = ps.spacing_um
    dt = sc.timestep().dt_us
    h = 1.3 * dx

    class TwoDrop(Application):
        def create_particles(self):
            x, v = ps.x_um, ps.v_mps
            fluid = get_particle_array(name="fluid", x=x[:, 0], y=x[:, 1], z=x[:, 2], u=v[:, 0], v=v[:, 1],
                                       w=v[:, 2], m=np.full(len(x), ps.mass_pg), h=np.full(len(x), h),
                                       rho=np.ones(len(x)))
            self.scheme.setup_properties([fluid])
            return [fluid]

        def create_scheme(self):
            return WCSPHScheme(["fluid"], [], dim=3, rho0=1.0, c0=1483.2, h0=h, hdx=1.3, gamma=7.0, alpha=0.1,
                               beta=0.0)

        def configure_scheme(self):
            self.scheme.configure_solver(dt=dt, tf=(steps + 10) * dt, pfreq=10**9)

    with tempfile.TemporaryDirectory() as out:
        app = TwoDrop(fname="two_drop")
        t0 = time.perf_counter()
        app.run(["-d", out, "--disable-output", "-q"])
        wall = time.perf_counter() - t0
    print(json.dumps({"particles": len(ps.x_um), "steps": steps + 10, "wall_s": wall,
                      "psps": len(ps.x_um) * (steps + 10) / wall, "version": pysph.__version__,
                      "note": "wall time includes PySPH's set-up and code generation (cached after the first run)"}))


if __name__ == "__main__":
    _main(int(sys.argv[1]), int(sys.argv[2]))
