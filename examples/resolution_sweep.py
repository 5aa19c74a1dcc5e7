#!/usr/bin/env python
"""The paper's coalescence case at three resolutions: regime, first contact and interior speed.

    python examples/resolution_sweep.py [OUTPUT_DIR] [PARTICLES ...]

Default particle counts 4,000, 8,000 and 16,000 (the paper used 26,656); each run is one
folder under OUTPUT_DIR, analysed, and the table printed at the end.
"""
import logging
import sys
from pathlib import Path

from lammps_drops import preset, run

logging.basicConfig(level=logging.INFO, format="%(levelname)s %(name)s: %(message)s")
out = Path(sys.argv[1] if len(sys.argv) > 1 else "runs/example-sweep")
counts = [int(n) for n in sys.argv[2:]] or [4000, 8000, 16000]

rows = []
for n in counts:
    sc = preset("coalescence").with_overrides({"numerics.particles": n})
    r = run(sc, out / f"coalescence-{n}", force=True, progress=False)
    s = r.analyze(figures=False)
    onset = min((t for t in s["contact_onset_us"].values() if t is not None), default=None)
    rows.append((s["particles"], s["regime"], onset, s["mean_speed_interior_mps"], r.manifest["lammps_wall_s"]))
print(f"{'particles':>10} {'regime':>14} {'contact (us)':>13} {'interior (m/s)':>15} {'wall (s)':>9}")
for p, regime, onset, v, wall in rows:
    print(f"{p:>10} {regime:>14} {'-' if onset is None else f'{onset:.3g}':>13} {v:>15.3g} {wall:>9.1f}")
