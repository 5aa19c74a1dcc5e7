#!/usr/bin/env python
"""Performance of the LAMMPS path: sph/tabeos against sph/taitwater, scaling, ranks, end to end.

    python validation/performance/run.py           # the full benchmark, about 7 minutes on 2 cores
    python validation/performance/run.py --quick   # a one-minute version (the slow test runs it)
    python validation/performance/run.py --water-terms   # only the water scheme's terms (merged into results.json)

Regenerates REPORT.md, results.json and scaling.png beside this file (or in --out).  Every
comparison is measured in one process, alternating the contenders, several repeats; the
table shows the median and the spread (min-max).  Benchmarks report numbers: nothing here
passes or fails.
"""
from __future__ import annotations

import argparse
import json
import logging
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from lammps_drops.engine.datafile import system_commands, write_data_file
from lammps_drops.engine.session import open_lammps, run_commands
from lammps_drops.eos import TableGrid, make_eos, write_table
from lammps_drops.analysis.figures import save_png
from lammps_drops.io import atomic_write_text
from lammps_drops.rundir import make_particles

log = logging.getLogger("performance")
HERE = Path(__file__).resolve().parent
C0 = 1483.2


def _commit() -> str:
    r = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, cwd=HERE)
    return r.stdout.strip() or "unknown"


def two_drop_particles(n: int):
    """The issue's case: two equal drops head-on at 15 m/s each, about n particles in all."""
    from lammps_drops.scenario import Drop, Numerics, RunControl, Scenario

    sc = Scenario(name="two-drop", drops=(Drop(centre_um=(-10.5, 0, 0), diameter_um=20.0, velocity_mps=(15, 0, 0)),
                                          Drop(centre_um=(10.5, 0, 0), diameter_um=20.0, velocity_mps=(-15, 0, 0))),
                  numerics=Numerics(particles=n), run=RunControl(end_time_us=0.1))
    return sc, make_particles(sc)


def pair_lines(style: str, H: float, spacing: float, table: Path) -> str:
    """The pair style under test on the same particles and cutoff."""
    if style == "sph/taitwater":
        return f"pair_style sph/taitwater\npair_coeff 1 1 1.0 {C0} 0.1 {H!r}\n"
    if style == "tabeos-same-work":  # what sph/taitwater computes: Lucy, Tait table, constant c
        return (f"pair_style sph/tabeos {table}/tait.table kernel lucy artificial 0.1 0 csound {C0}\n"
                f"pair_coeff 1 1 {H!r}\n")
    if style == "tabeos-paper":  # the presets' options with the paper's EOS
        return (f"pair_style sph/tabeos {table}/paper.table kernel cubic artificial 0.1 0 astress 0.2 4 {spacing!r} "
                f"delta 0.1 reinit 30 shepard\npair_coeff 1 1 {H!r}\n")
    raise ValueError(style)


STYLES = ("sph/taitwater", "tabeos-same-work", "tabeos-paper")


SEGMENT_STEPS = 100  # thermo interval of the timed run: ms/step is also reported per segment


def _warmed_up(data: Path, lines: str, dt: float, skin: float) -> str:
    """The benchmark deck up to the timed run: the system, the pair style under test, 10 steps
    of warm-up, and the step counter back at 0 (so that segments start at multiples of 100)."""
    return system_commands(data) + f"""{lines}neighbor {skin!r} bin
neigh_modify every 1 delay 0 check yes
timestep {dt!r}
fix integrate all sph
thermo 0
run 10
reset_timestep 0
"""


def time_steps(data: Path, lines: str, steps: int, dt: float, skin: float) -> dict:
    """Wall time per step (s) of `steps` steps after a 10-step warm-up, and of each segment of
    SEGMENT_STEPS steps (from LAMMPS's own loop timer, printed with the thermo output)."""
    with tempfile.TemporaryDirectory() as tmp:
        logfile = Path(tmp) / "log.lammps"
        lmp = open_lammps(log_file=str(logfile))
        try:
            run_commands(lmp, _warmed_up(data, lines, dt, skin)
                         + f"thermo_style custom step cpu\nthermo {min(SEGMENT_STEPS, steps)}\n")
            t0 = time.perf_counter()
            run_commands(lmp, f"run {steps}")
            wall = time.perf_counter() - t0
        finally:
            lmp.close()
        cpu = _thermo_cpu(logfile.read_text())
    seg = [1e3 * (b[1] - a[1]) / (b[0] - a[0]) for a, b in zip(cpu, cpu[1:])]
    return {"step_s": wall / steps, "segment_ms": seg}


def _thermo_cpu(text: str) -> list[tuple[int, float]]:
    """(step, seconds since the run began) of the last run's thermo lines."""
    block = text.rsplit("   Step", 1)[1].split("Loop time", 1)[0]
    return [(int(a), float(b)) for a, b in (line.split() for line in block.splitlines()[1:] if line.strip())]


def approaching_fraction(data: Path, lines: str, H: float, steps: int, dt: float, skin: float) -> list:
    """(step, share of the pairs within H with dv.dr < 0) after each segment of the timed run:
    the sign sph/taitwater branches on.  Not timed; the same start as time_steps."""
    from scipy.spatial import cKDTree

    lmp = open_lammps()
    out = []
    try:
        run_commands(lmp, _warmed_up(data, lines, dt, skin) + "thermo_style custom step\n")
        seg = min(SEGMENT_STEPS, steps)
        for step in range(seg, steps + 1, seg):
            run_commands(lmp, f"run {seg} pre no post no")
            x = np.array(lmp.numpy.extract_atom("x"))
            v = np.array(lmp.numpy.extract_atom("vest"))
            p = cKDTree(x).query_pairs(H, output_type="ndarray")
            dvdr = np.einsum("ij,ij->i", x[p[:, 0]] - x[p[:, 1]], v[p[:, 0]] - v[p[:, 1]])
            out.append((step, float(np.mean(dvdr < 0))))
    finally:
        lmp.close()
    return out


def neighbour_count(particles, H: float) -> float:
    from scipy.spatial import cKDTree

    t = cKDTree(particles.x_um)
    return float(np.mean(t.query_ball_point(particles.x_um, H, return_length=True)) - 1)


def bench_styles(work: Path, n: int, cutoffs, repeats: int, steps: int) -> list[dict]:
    sc, ps = two_drop_particles(n)
    data = work / f"two-drop-{n}.data"
    write_data_file(data, ps, margin_um=8 * ps.spacing_um)
    write_table(make_eos("tait", c0_ref=C0), work / "tait.table", TableGrid.around(1.0))
    write_table(make_eos("paper"), work / "paper.table", TableGrid.around(1.0))
    dt = sc.timestep().dt_us
    rows = []
    for k in cutoffs:
        H = k * ps.spacing_um
        times = {s: [] for s in STYLES}
        segs = {s: [] for s in STYLES}
        for _ in range(repeats):
            for s in STYLES:  # alternating, so a slow spell of the machine hits all alike
                t = time_steps(data, pair_lines(s, H, ps.spacing_um, work), steps, dt, 0.3 * ps.spacing_um)
                times[s].append(t["step_s"])
                segs[s].append(t["segment_ms"])
        nn = neighbour_count(ps, H)
        # ms/step of the first and the last segment, median over the repeats
        first = {s: statistics.median(g[0] for g in segs[s]) for s in STYLES}
        last = {s: statistics.median(g[-1] for g in segs[s]) for s in STYLES}
        for s in STYLES:
            med = statistics.median(times[s])
            rows.append({"style": s, "support_spacings": k, "neighbours": nn, "particles": len(ps),
                         "step_ms": 1e3 * med, "min_ms": 1e3 * min(times[s]), "max_ms": 1e3 * max(times[s]),
                         "psps": len(ps) / med, "pairs_per_s": len(ps) * nn / 2 / med,
                         "ratio_to_builtin": statistics.median(times["sph/taitwater"]) / med,
                         "first_segment_ms": first[s], "last_segment_ms": last[s],
                         "first_ratio_to_builtin": first["sph/taitwater"] / first[s],
                         "last_ratio_to_builtin": last["sph/taitwater"] / last[s]})
            log.info("%s H=%.1f sp: %.2f ms/step (first %d steps %.2f, last %.2f)", s, k, 1e3 * med,
                     min(SEGMENT_STEPS, steps), first[s], last[s])
    return rows


#: the water scheme's terms, one at a time on top of the one before (docs/equations.md)
WATER_VARIANTS = (
    ("Tait, cubic 3 spacings, artificial 0.02, Morris 1 mPa s, delta, astress, reinit", "cubic", 3.0, "morris 1.0", ""),
    ("+ surface tension, reliable model", "cubic", 3.0, "morris 1.0", "tension 72.0 reliable"),
    ("+ layer model instead", "cubic", 3.0, "morris 1.0", "tension 72.0 layer"),
    ("+ Newtonian viscosity instead of Morris", "cubic", 3.0, "newtonian 1.0", "tension 72.0 layer"),
    ("+ Wendland C2 at 3.5 spacings (the water numerics)", "wendland", 3.5, "newtonian 1.0", "tension 72.0 layer"),
    ("+ particle shifting A = 2", "wendland", 3.5, "newtonian 1.0", "tension 72.0 layer shift 2.0 10.0 0.95 {dx}"),
    ("+ the surface force's net force removed (remove)", "wendland", 3.5, "newtonian 1.0",
     "tension 72.0 layer conserve shift 2.0 10.0 0.95 {dx}"),
    ("+ and its net torque (remove_torque, the default)", "wendland", 3.5, "newtonian 1.0",
     "tension 72.0 layer conserve_torque shift 2.0 10.0 0.95 {dx}"),
    ("+ the curvature referred to the surface (tension_curvature surface)", "wendland", 3.5, "newtonian 1.0",
     "tension 72.0 layer conserve_torque surface shift 2.0 10.0 0.95 {dx}"),
    ("+ opposed-normal pairs left out (tension_own_side)", "wendland", 3.5, "newtonian 1.0",
     "tension 72.0 layer conserve_torque surface ownside shift 2.0 10.0 0.95 {dx}"),
    ("+ only those across a sheet instead (tension_sheet_faces)", "wendland", 3.5, "newtonian 1.0",
     "tension 72.0 layer conserve_torque surface sheetfaces shift 2.0 10.0 0.95 {dx}"),
)


def bench_water_terms(work: Path, n: int, repeats: int, steps: int) -> list[dict]:
    """ms/step of a head-on water collision (two 20 um drops at 10 m/s, c0 100 m/s) with the water
    scheme's terms switched on one at a time, alternating the variants; same particles throughout."""
    sc, ps = two_drop_particles(n)
    data = work / f"water-{n}.data"
    write_data_file(data, ps, margin_um=8 * ps.spacing_um)
    write_table(make_eos("tait", c0_ref=100.0), work / "water.table", TableGrid.around(1.0))
    dx = ps.spacing_um
    dt = 0.25 * dx / 110.0
    lines = []
    for _, kern, k, visc, extra in WATER_VARIANTS:
        lines.append(f"pair_style sph/tabeos {work}/water.table kernel {kern} artificial 0.02 0 {visc} csound local "
                     f"astress 0.2 4 {dx!r} delta 0.1 reinit 30 shepard {extra.format(dx=repr(dx))}\n"
                     f"pair_coeff 1 1 {k * dx!r}\n")
    times = [[] for _ in WATER_VARIANTS]
    for _ in range(repeats):
        for v, text in enumerate(lines):
            times[v].append(time_steps(data, text, steps, dt, 0.3 * dx)["step_s"])
    rows = []
    for (label, kern, k, _, _), t in zip(WATER_VARIANTS, times):
        med = statistics.median(t)
        rows.append({"variant": label, "kernel": kern, "support_spacings": k, "neighbours": neighbour_count(ps, k * dx),
                     "particles": len(ps), "step_ms": 1e3 * med, "min_ms": 1e3 * min(t), "max_ms": 1e3 * max(t)})
        log.info("%s: %.2f ms/step", label, 1e3 * med)
    return rows


def bench_signs(work: Path, n: int, support_spacings: float, steps: int) -> dict:
    """approaching_fraction of each style on bench_styles's particles (its data file in work)."""
    sc, ps = two_drop_particles(n)
    H = support_spacings * ps.spacing_um
    return {"support_spacings": support_spacings,
            "styles": {s: approaching_fraction(work / f"two-drop-{n}.data", pair_lines(s, H, ps.spacing_um, work), H,
                                               steps, sc.timestep().dt_us, 0.3 * ps.spacing_um)
                       for s in ("sph/taitwater", "tabeos-paper")}}


def bench_reference(n: int, steps: int) -> dict:
    from lammps_drops.crossval import reference_speed

    return reference_speed(two_drop_particles(n)[0], steps)


def bench_scaling(work: Path, counts, min_steps: int, particle_steps: int = 2_000_000) -> list[dict]:
    """Preset options at 2.6 spacings, 1 and 2 ranks (mpirun, rcb balance), per particle count.

    At least ``min_steps`` steps and ``particle_steps`` particle-steps per run (a run of 20 steps of
    3,000 particles lasts 50 ms, which one slow neighbour rebuild doubles); up to 100,000
    particles the median of 3 runs on each rank count, alternating."""
    rows = []
    for n in counts:
        steps = max(min_steps, particle_steps // n)
        repeats = 3 if n <= 100_000 else 1
        sc, ps = two_drop_particles(n)
        data = work / f"scale-{n}.data"
        write_data_file(data, ps, margin_um=8 * ps.spacing_um)
        write_table(make_eos("paper"), work / "paper.table", TableGrid.around(1.0))
        deck = work / f"scale-{n}.lmp"
        lines = pair_lines("tabeos-paper", 2.6 * ps.spacing_um, ps.spacing_um, work)
        atomic_write_text(deck, _scaling_deck(data, lines, sc.timestep().dt_us, 0.3 * ps.spacing_um, steps))
        row = {"particles": len(ps), "steps": steps, "repeats": repeats}
        runs = {1: [], 2: []}
        for _ in range(repeats):
            for ranks in (1, 2):
                runs[ranks].append(_run_lmp(deck, ranks))
        for ranks in (1, 2):
            ms = [1e3 * o["loop_s"] / steps for o in runs[ranks]]
            row[f"step_ms_np{ranks}"] = statistics.median(ms)
            row[f"min_ms_np{ranks}"], row[f"max_ms_np{ranks}"] = min(ms), max(ms)
            row[f"rss_mb_np{ranks}"] = max(o["rss_mb"] for o in runs[ranks])
        row["speedup"] = row["step_ms_np1"] / row["step_ms_np2"]
        row["bytes_per_particle"] = row["rss_mb_np1"] * 2**20 / len(ps)
        rows.append(row)
        log.info("scaling n=%d: %.1f ms (1 rank), %.1f ms (2 ranks)", len(ps), row["step_ms_np1"], row["step_ms_np2"])
    return rows


def _scaling_deck(data, lines, dt, skin, steps) -> str:
    return system_commands(data, comm_tiled=True) + f"""{lines}neighbor {skin!r} bin
neigh_modify every 1 delay 0 check yes
balance 1.05 rcb
timestep {dt!r}
fix integrate all sph
thermo 0
run 10
run {steps}
"""


def _run_lmp(deck: Path, ranks: int) -> dict:
    """Run a deck under mpirun in a child process; the second run's loop time and the peak RSS."""
    from lammps_drops.engine.plugin import mpi_bin
    from lammps_drops.engine.runner import mpi_env

    code = ("import resource,sys\nfrom lammps_drops.engine.session import open_lammps\n"
            f"l=open_lammps(log_file={str(deck) + '.np' + str(ranks) + '.log'!r})\nl.file({str(deck)!r})\nl.close()\n"
            "print('RSS', resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, flush=True)\n")
    cmd = [str(mpi_bin("mpirun")), "-np", str(ranks), sys.executable, "-c", code]
    r = subprocess.run(cmd, capture_output=True, text=True, env=mpi_env(), timeout=3600)
    if r.returncode:
        raise RuntimeError(r.stdout[-2000:] + r.stderr[-2000:])
    loops = [float(line.split()[3]) for line in Path(str(deck) + f".np{ranks}.log").read_text().splitlines()
             if line.startswith("Loop time")]
    # every rank prints its own line; under mpirun two ranks' lines can arrive glued together
    rss = sum(int(k) for k in re.findall(r"RSS (\d+)", r.stdout)) / 1024
    return {"loop_s": loops[-1], "rss_mb": rss}


def bench_end_to_end(work: Path, particles: int | None, ranks: int = 1) -> dict:
    """`lammps-drops run coalescence --analyze --np RANKS`, with its split."""
    out = work / f"e2e-np{ranks}"
    cmd = [sys.executable, "-m", "lammps_drops.cli", "run", "coalescence", "-o", str(out), "--no-progress",
           "--analyze", "--force", "--np", str(ranks)]
    if particles:
        cmd += ["--set", f"numerics.particles={particles}"]
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True)
    wall = time.perf_counter() - t0
    m = json.loads((out / "manifest.json").read_text())
    return {"particles": m["particles"], "steps": m["steps"]["total"], "total_s": wall, "ranks": ranks,
            "generate_s": m["generate_wall_s"], "lammps_s": m["lammps_wall_s"], "analysis_s": m["analysis"]["wall_s"]}


def bench_pysph(n: int, steps: int) -> dict | None:
    """PySPH's WCSPH scheme on the two-drop case, if PySPH is installed (pip install '.[bench]')."""
    try:
        import pysph  # noqa: F401
    except ImportError:
        return None
    sys.path.insert(0, str(HERE))
    from pysph_two_drop import run_pysph  # beside this file

    run_pysph(n, 5)  # PySPH compiles its kernels on the first run: not part of the timing
    return run_pysph(n, steps)


def bench_profile(work: Path, n: int, support_spacings: float, steps: int) -> dict | None:
    """Where the time goes: ``perf record`` of the presets' options (one rank) in a child
    process, the share of each function among the samples in LAMMPS and the plugin.
    None where perf is missing or not allowed (perf_event_paranoid)."""
    perf = shutil.which("perf")
    if perf is None:
        return None
    data = work / "perf.data"
    code = (f"import sys; sys.path.insert(0, {str(HERE)!r})\n"
            "import run as r\n"
            f"sc, ps = r.two_drop_particles({n})\n"
            f"d = r.Path({str(work)!r}) / 'prof.data'\n"
            "r.write_data_file(d, ps, margin_um=8 * ps.spacing_um)\n"
            f"r.write_table(r.make_eos('paper'), r.Path({str(work)!r}) / 'paper.table', r.TableGrid.around(1.0))\n"
            f"lines = r.pair_lines('tabeos-paper', {support_spacings!r} * ps.spacing_um, ps.spacing_um, "
            f"r.Path({str(work)!r}))\n"
            f"r.time_steps(d, lines, {steps}, sc.timestep().dt_us, 0.3 * ps.spacing_um)\n")
    rec = subprocess.run([perf, "record", "-F", "999", "-o", str(data), sys.executable, "-c", code],
                         capture_output=True, text=True)
    if rec.returncode:
        return {"error": (rec.stderr or rec.stdout)[-300:]}
    rep = subprocess.run([perf, "report", "-i", str(data), "--stdio", "--sort", "dso,symbol"],
                         capture_output=True, text=True)
    rows = []
    for line in rep.stdout.splitlines():
        # "  71.78%  dropsplugin.so  [.] LAMMPS_NS::PairSPHTabEOS::pair_loop<0, true>   -  -"
        m = re.match(r"\s*([\d.]+)%\s+(dropsplugin\.so|liblammps\.so)\s+\[\.\]\s+(.*?)(\s+-\s+-)?\s*$", line)
        if m:
            rows.append((m[2], m[3], float(m[1])))
    total = sum(r[2] for r in rows)
    if not total:
        return {"error": "no samples in LAMMPS or the plugin"}
    return {"support_spacings": support_spacings, "particles": n, "steps": steps,
            "functions": [{"dso": d, "symbol": sym, "share": pct / total} for d, sym, pct in rows[:10]]}


# ----------------------------------------------------------------------------- report

def marginal_memory(scaling: list[dict]) -> list[tuple[int, float]]:
    """(upper size, bytes per extra particle) between consecutive sizes: the interpreter's and
    libraries' fixed memory cancels."""
    out = []
    for a, b in zip(scaling, scaling[1:]):
        dn = b["particles"] - a["particles"]
        out.append((b["particles"], (b["rss_mb_np1"] - a["rss_mb_np1"]) * 2**20 / dn))
    return out


def _figure(scaling: list[dict], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = np.array([r["particles"] for r in scaling])
    fig, ax = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    for ranks in (1, 2):
        t = np.array([r[f"step_ms_np{ranks}"] for r in scaling])
        ax[0].loglog(n, t, "o-", label=f"{ranks} rank{'s' if ranks > 1 else ''}")
    ax[0].loglog(n, scaling[0]["step_ms_np1"] * n / n[0], "k:", label="linear in N")
    ax[0].set(xlabel="particles", ylabel="time per step (ms)", title="cost against particle count")
    ax[1].semilogx(n, [r["bytes_per_particle"] / 1024 for r in scaling], "o-", label="whole process / N")
    marg = marginal_memory(scaling)
    if marg:
        ax[1].semilogx([m[0] for m in marg], [m[1] / 1024 for m in marg], "s--",
                       label="marginal: d(peak RSS) / dN between sizes")
    ax[1].legend(fontsize=8)
    ax[1].set(xlabel="particles", ylabel="peak memory per particle (KiB, 1 rank)", title="memory")
    for a in ax:
        a.grid(alpha=0.3, which="both")
    ax[0].legend(fontsize=8)
    fig.suptitle("sph/tabeos with the presets' options, two drops, 2.6-spacing support; two ranks with rcb balance")
    save_png(fig, path)
    plt.close(fig)


PAIR_LOOP_NOTES = [
    "How the pair loop is built (lammps_drops/engine/src/pair_sph_tabeos.cpp): the EOS (pressure over "
    "rho^2, sound speed, artificial stress, volume) is evaluated once per atom before the loop and written, "
    "beside the position and velocity copied each step, into two records per atom: one 64-byte cache line "
    "with what the cutoff test and the kernel pass read (position, velocity, density, sound speed) and 32 "
    "bytes with the rest (mass, volume, P/rho^2, artificial stress); what the loop adds to an atom (force, "
    "drho, desph) goes to one 64-byte record, so a neighbour costs two or three cache lines instead of eleven "
    "arrays and two pointer loads.  With one atom type the type-pair constants are loop constants, and the "
    "loop is compiled for the run's set of terms (32 instances per kernel, chosen through a table): a term "
    "switched off costs neither a test per pair nor the registers its sums would hold (at 2 spacings the "
    "loop that tests its switches at run time took 13 % longer).  Each atom's neighbours go through three "
    "passes, in chunks of 64 whose slots live on the stack: gather those inside the cutoff without a branch "
    "(every neighbour is written to the next slot, which only those inside keep: the test fails for a third "
    "of the listed pairs, at random, and a mispredicted branch cost more than the stores), then the kernel "
    "(W and (dW/dr)/r in one branch-free evaluation) and the artificial viscosity of every kept pair "
    "(zero where dv.dr >= 0, so no branch there either), which the compiler vectorises (square roots and "
    "divisions two at a time with the portable SSE2 baseline: `-O3 -fno-math-errno -fno-trapping-math`, "
    "neither of which changes a result), then the rest of each pair.  With surface tension the loop also "
    "sums the continuum surface force's colour gradient, so that only the curvature needs a pass of its "
    "own.  The cubic spline costs more per pair than the Lucy kernel of sph/taitwater: its (dW/dr)/r has a "
    "1/r in the outer piece, a division per pair that Lucy's and Wendland's polynomials do not need.",
    "",
    "Inside the loop (perf by source line, a build with -g, presets' options at 2 spacings, measured on "
    "2026-12-13 at b6a04c1, not regenerated by this script): pass 1 (fetch and cutoff test of every listed "
    "neighbour) 29 % of the loop's samples, pass 2 (gather of c and rho, kernel, artificial viscosity) 40 %, "
    "pass 3 (the rest of each pair and the scatter to j) 28 %, the final sums into LAMMPS's arrays 3 %.  "
    "Tried that day and left out, each against the same build, alternating, 300-step runs at 2 spacings "
    "unless said: an AVX2 build without FMA (bit-identical) 2 % faster, with FMA 5.5 % (results then differ "
    "in the last bits, so it stays the opt-in `LAMMPS_DROPS_CXXFLAGS=-march=native`); pass 1 two neighbours "
    "at a time in SSE2 intrinsics (bit-identical) 0.4 % faster at 2 spacings and 2 % slower at 3; prefetching "
    "j's EOS and accumulator records in pass 2, 3 % slower; skipping the artificial viscosity of a chunk in "
    "which no pair approaches, no faster in the quiet first 100 steps and 5 % slower after; the viscosity's "
    "two divisions folded into one, 1 % faster but no longer bit-identical; that and the cubic spline's 1/q "
    "over one division, 3 % slower.  As a ceiling, a deliberately wrong build with the kernel's square "
    "root and all three divisions per pair replaced by multiplications was 8 % faster (100-step runs).  "
    "So neither memory (prefetching lost) nor the divider (8 % at most) is what holds the loop back; what "
    "would help is fewer instructions per pair, which on the SSE2 baseline means fewer terms.",
    ""]


def _short_symbol(sym: str) -> str:
    """A lambda's instantiation spelt out is unreadable: its template arguments and the
    function it was written in say enough."""
    if len(sym) <= 60:
        return sym
    inner = re.search(r"(\w+)<\d+>\(\)::\{lambda", sym)
    return re.sub(r"<.*>", "<...>", sym) + (f" (in {inner[1]})" if inner else "")


def _terms_cost(rows) -> list[str]:
    """What the presets' terms cost over sph/taitwater's work, from the table's medians."""
    by = {(r["style"], r["support_spacings"]): r["step_ms"] for r in rows}
    ks = sorted({r["support_spacings"] for r in rows})
    if not all(("tabeos-paper", k) in by and ("tabeos-same-work", k) in by for k in ks):
        return []
    cost = ", ".join(f"{100 * (by['tabeos-paper', k] / by['tabeos-same-work', k] - 1):.0f} % at {k}" for k in ks)
    return ["The presets' terms (cubic spline instead of Lucy, the paper's EOS with a local sound speed, "
            "artificial stress, delta-SPH, re-initialisation every 30 steps) cost, in time per step over "
            f"our style doing sph/taitwater's work: {cost} spacings.", ""]


def _drift_notes(res: dict) -> list[str]:
    """What the first and last segments say, in figures (the table has them per row)."""
    rows = res["styles"]
    tw = [r for r in rows if r["style"] == "sph/taitwater"]
    ours = [r for r in rows if r["style"] == "tabeos-paper"]
    if not tw or res["steps"] <= SEGMENT_STEPS:  # one segment: nothing to compare
        return []

    def growth(rs):
        return ", ".join(f"{100 * (r['last_segment_ms'] / r['first_segment_ms'] - 1):+.0f} %" for r in rs)

    L = [f"The time per step is not constant over the run: from the first to the last {SEGMENT_STEPS} steps "
         f"sph/taitwater's grew by {growth(tw)} (the cutoffs in the order of the table), tabeos-paper's by "
         f"{growth(ours)}, on unchanged neighbour lists."]
    sg = res.get("signs")
    if sg:
        def shares(style):
            return ", ".join(f"{100 * f:.0f} % at step {st}" for st, f in sg["styles"][style])
        L[0] += (f"  The share of the pairs (within {sg['support_spacings']} spacings) that approach, dv.dr < 0, "
                 f"was {shares('sph/taitwater')} in sph/taitwater's run ({shares('tabeos-paper')} in "
                 "tabeos-paper's).")
    L[0] += ("  sph/taitwater computes its artificial viscosity under a branch on dv.dr < 0: while no pair "
             "approaches the branch always goes one way; once about half of them do, in no order a branch "
             "predictor can follow, it is mispredicted often (this machine's VM exposes no hardware counters "
             "to count it; the census and the timings are what was measured).  Our loop has no such branch "
             "(the AV term is evaluated for every pair, zero where dv.dr >= 0), so its time per step grows "
             "less.")
    if sg:
        mixed = [st for st, f in sg["styles"]["sph/taitwater"] if f > 0.1]
        e2e = res.get("end_to_end") or [{}]
        if mixed:
            L[0] += f"  Here the share first exceeds 10 % by step {mixed[0]}"
            L[0] += (f"; the coalescence preset runs {e2e[0]['steps']} steps, so it spends most of them in the "
                     "second regime." if "steps" in e2e[0] else ".")
    L[0] += "  The first segment is in the table so that nothing is hidden."
    return L + [""]


def report(res: dict) -> str:
    seg = min(SEGMENT_STEPS, res["steps"])
    window = " (the window of the issue's figures)" if res["steps"] == 500 else ""
    L = ["# Performance of sph/tabeos", "",
         f"Generated by `python validation/performance/run.py{' --quick' if res['quick'] else ''}` at commit "
         f"`{res['commit']}` on {res['date']} ({res['machine']}, {res['cpus']} cores); wall time "
         f"{res['wall_s']:.0f} s.  Medians over {res['repeats']} alternating repeats in one process; "
         "spread = min-max.", "",
         "## Pair styles on identical particles and neighbour lists (one rank)", "",
         f"Two drops of 20 um head-on, {res['styles'][0]['particles']} particles, {res['steps']} steps{window} after a "
         "10-step warm-up.  `tabeos-same-work`: our style doing what sph/taitwater "
         "does (Lucy kernel, Tait EOS from the table, constant c, alpha only); `tabeos-paper`: the presets' "
         "options (cubic spline, the paper's EOS, local c, artificial stress, delta-SPH, Shepard "
         "re-initialisation every 30 steps).", "",
         "| style | support (spacings) | neighbours | ms/step (spread) | particle-steps/s | pair interactions/s "
         f"| speed vs sph/taitwater | ms/step, first / last {seg} steps | speed vs sph/taitwater, "
         f"first / last {seg} steps |", "|---|---|---|---|---|---|---|---|---|"]
    for r in res["styles"]:
        L.append(f"| {r['style']} | {r['support_spacings']} | {r['neighbours']:.0f} | {r['step_ms']:.2f} "
                 f"({r['min_ms']:.2f}-{r['max_ms']:.2f}) | {r['psps']:.3g} | {r['pairs_per_s']:.3g} | "
                 f"{r['ratio_to_builtin']:.2f}x | {r['first_segment_ms']:.2f} / {r['last_segment_ms']:.2f} | "
                 f"{r['first_ratio_to_builtin']:.2f}x / {r['last_ratio_to_builtin']:.2f}x |")
    L += ["", "Pair interactions/s counts each pair once (N x neighbours / 2) per step.  The first and last "
          f"{seg} steps are timed by LAMMPS's loop timer (thermo `cpu`), medians over the repeats.", ""]
    L += _drift_notes(res)
    L += PAIR_LOOP_NOTES
    L += _terms_cost(res["styles"])
    prof = res.get("profile")
    if prof and "functions" in prof:
        L += [f"Where the time goes (`perf record`, presets' options, {prof['support_spacings']} spacings, "
              f"{prof['particles']} particles, {prof['steps']} steps; share of the samples in LAMMPS and the "
              "plugin, so Python's start-up is left out):", "", "| function | library | share |", "|---|---|---|"]
        L += [f"| `{_short_symbol(f['symbol'])}` | {f['dso']} | {100 * f['share']:.1f} % |" for f in prof["functions"]]
        L.append("")
    elif prof:
        L += [f"Profile not measured: perf failed ({prof['error']!r}).", ""]
    else:
        L += ["Profile not measured: `perf` is not installed here.", ""]
    L += ["## Cost against particle count, and two ranks", "",
          "Presets' options at 2.6 spacings under mpirun, rcb load balancing; the median of the runs (alternating "
          "one and two ranks) of each size, and their spread.  Two ranks on this 2-core machine share it with "
          "everything else that runs: a slow spell on one core stalls both ranks, so the two-rank spread is the "
          "wider one.", "",
          "| particles | steps x runs | ms/step, 1 rank | ms/step, 2 ranks | speed-up | peak memory per particle "
          "(1 rank) |", "|---|---|---|---|---|---|"]
    for r in res["scaling"]:
        def cell(ranks):
            med = f"{r[f'step_ms_np{ranks}']:.1f}"
            return med + (f" ({r[f'min_ms_np{ranks}']:.1f}-{r[f'max_ms_np{ranks}']:.1f})" if r["repeats"] > 1 else "")
        L.append(f"| {r['particles']} | {r['steps']} x {r['repeats']} | {cell(1)} | {cell(2)} | {r['speedup']:.2f} | "
                 f"{r['bytes_per_particle'] / 1024:.2f} KiB |")
    L += ["", "![scaling](scaling.png)", "",
          "Peak memory is the process's maximum resident set (Python, NumPy, LAMMPS and MPI included) over the "
          "particles: at small counts it is mostly the interpreter.  The marginal cost, the growth of the peak "
          "between two sizes over the particles added: "
          + ", ".join(f"{b / 1024:.2f} KiB up to {n}" for n, b in marginal_memory(res["scaling"])) + ".", ""]
    ref = res["reference"]
    L += ["## Other codes on the two-drop case", "", "| code | particles | particle-steps/s |", "|---|---|---|"]
    tw = next(r for r in res["styles"] if r["style"] == "sph/taitwater" and r["support_spacings"] == 3.0)
    tp = next(r for r in res["styles"] if r["style"] == "tabeos-paper" and r["support_spacings"] == 3.0)
    L.append(f"| LAMMPS sph/taitwater (3 spacings) | {tw['particles']} | {tw['psps']:.3g} |")
    L.append(f"| sph/tabeos, presets' options (3 spacings) | {tp['particles']} | {tp['psps']:.3g} |")
    L.append(f"| reference NumPy solver (presets' options, 2.6 spacings) | {ref['particles']} | {ref['psps']:.3g} |")
    if res.get("pysph") and "psps" in res["pysph"]:
        p = res["pysph"]
        L.append(f"| PySPH {p['version']} WCSPH, serial, support 2.6 spacings ({p['note']}) | {p['particles']} "
                 f"| {p['psps']:.3g} |")
    elif res.get("pysph"):
        L.append(f"| PySPH | - | failed: {res['pysph']['error'][-200:]!r} |")
    else:
        L.append("| PySPH | - | not measured: PySPH is not installed here (`pip install '.[bench]'`) |")
    L.append("| DualSPHysics 5.4 CPU, one thread (from ../shared/NOTES, not this run) | about 26,100 | 3.6e5 |")
    L += ["", "## End to end", "", "`lammps-drops run coalescence --analyze --np RANKS`; the rest is Python's "
          "start-up and imports.", "", "| ranks | particles | steps | total (s) | generate (s) | LAMMPS (s) | "
          "analysis (s) |", "|---|---|---|---|---|---|---|"]
    for e in res["end_to_end"]:
        L.append(f"| {e['ranks']} | {e['particles']} | {e['steps']} | {e['total_s']:.1f} | {e['generate_s']:.1f} "
                 f"| {e['lammps_s']:.1f} | {e['analysis_s']:.1f} |")
    L.append("")
    if res.get("water_terms"):
        L += _water_terms_lines(res["water_terms"])
    L += ["## Targets (issue 9) against what was reached", ""] + res["targets"] + [""]
    return "\n".join(L)


def _water_terms_lines(wt: dict) -> list[str]:
    """The report's section on the water scheme's terms (--water-terms), with the measurement it
    replaced beside it where there is one."""
    L = []
    rows = wt["rows"]
    base = rows[0]["step_ms"]
    prev = wt.get("previous")
    before = {r["variant"]: r["step_ms"] for r in prev["rows"]} if prev else {}
    L += ["## The water scheme's terms", "",
          f"Measured at commit `{wt['commit']}` on {wt['date']} (`--water-terms`): two 20 um water drops head-on, "
          f"{rows[0]['particles']} particles, Tait with c0 = 100 m/s, {wt['steps']} steps after a 10-step warm-up, "
          f"median of {wt['repeats']} alternating repeats, one rank; each row adds one term to the row above "
          "(docs/equations.md)."
          + (f"  Beside it the measurement it replaced, at commit `{prev['commit']}` on {prev['date']}, the same "
             "particles and steps." if prev else ""), "",
          "Besides the pair loop, the terms after the first row each walk the pairs in passes of their own "
          "(the viscous stress two, surface tension one to three, shifting two, XSPH one, the density "
          "re-initialisation one every 30 steps).  Since 2026-12-22 each pair's separation, distance and kernel "
          "values are gathered once per step for all of them, where two or more of those passes run "
          "(lammps_drops/engine/src/pair_sph_tabeos_impl.h, build_pair_geometry): before, every pass tested "
          "every listed neighbour against the cutoff and evaluated the kernel again.  Results are unchanged to "
          "the last bit (the same expressions in the same order).", "",
          "| variant | neighbours | ms/step (spread) | x the first row | x the row above |"
          + (f" ms/step at `{prev['commit']}` | speed-up |" if prev else ""),
          "|---|---|---|---|---|" + ("---|---|" if prev else "")]
    for k, r in enumerate(rows):
        above = rows[k - 1]["step_ms"] if k else r["step_ms"]
        row = (f"| {r['variant']} | {r['neighbours']:.0f} | {r['step_ms']:.1f} ({r['min_ms']:.1f}-{r['max_ms']:.1f}) | "
               f"{r['step_ms'] / base:.2f} | {r['step_ms'] / above:.2f} |")
        if prev:
            b = before.get(r["variant"])
            row += f" {b:.1f} | {b / r['step_ms']:.2f}x |" if b else " - | - |"
        L.append(row)
    L += [""]
    return L


def targets(res: dict) -> list[str]:
    seg = min(SEGMENT_STEPS, res["steps"])
    out = ["| target | reached |", "|---|---|"]
    paper = [r for r in res["styles"] if r["style"] == "tabeos-paper"]
    out.append("| sph/tabeos (paper EOS, presets' options) >= 1.0x sph/taitwater at every cutoff | "
               + ", ".join(f"{r['ratio_to_builtin']:.2f}x at {r['support_spacings']}" for r in paper)
               + f" over {res['steps']} steps; over the first {seg} only "
               + ", ".join(f"{r['first_ratio_to_builtin']:.2f}x" for r in paper) + " |")
    best = max(r["pairs_per_s"] for r in paper)
    same = max(r["pairs_per_s"] for r in res["styles"] if r["style"] == "tabeos-same-work")
    out.append(f"| 1e8 pair interactions/s per core | {best:.3g} (best cutoff; {same:.3g} doing sph/taitwater's "
               "work) |")
    tp = next(r for r in paper if r["support_spacings"] == 3.0)
    out.append(f"| >= 1.5 x DualSPHysics's 3.6e5 particle-steps/s (5.4e5) | {tp['psps']:.3g} |")
    if res.get("pysph") and "psps" in res["pysph"]:
        out.append(f"| >= 1.5 x PySPH | {tp['psps'] / res['pysph']['psps']:.2f} x |")
    big = res["scaling"][-1]
    marg = marginal_memory(res["scaling"])
    out.append(f"| memory < 2 KB per particle | {big['bytes_per_particle'] / 1024:.2f} KiB at {big['particles']} "
               "particles (whole process)" + (f"; marginal {marg[-1][1] / 1024:.2f} KiB" if marg else "") + " |")
    out.append("| 2-rank speed-up >= 1.8 on an idle 2-core machine | "
               + ", ".join(f"{r['speedup']:.2f} at {r['particles']}" for r in res["scaling"]) + " |")
    out.append("| coalescence preset end to end < 60 s | "
               + ", ".join(f"{e['total_s']:.1f} s ({e['ranks']} rank{'s' if e['ranks'] > 1 else ''})"
                           for e in res["end_to_end"]) + " |")
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--quick", action="store_true", help="small sizes and few steps")
    p.add_argument("--out", type=Path, default=HERE)
    p.add_argument("--from-json", type=Path, help="re-render REPORT.md and the figure from a results.json")
    p.add_argument("--water-terms", action="store_true",
                   help="measure only the water scheme's terms and merge them into --out's results.json")
    args = p.parse_args(argv)
    if args.water_terms:
        logging.basicConfig(level=logging.INFO, format="%(levelname)s %(name)s: %(message)s")
        old = args.out / "results.json"
        res = json.loads(old.read_text())
        t0 = time.perf_counter()
        prev = res.get("water_terms")
        with tempfile.TemporaryDirectory() as tmp:
            n, repeats, steps = (3000, 1, 20) if args.quick else (8000, 3, 100)
            res["water_terms"] = {"rows": bench_water_terms(Path(tmp), n, repeats, steps), "commit": _commit(),
                                  "date": time.strftime("%Y-%m-%d"), "steps": steps, "repeats": repeats,
                                  "wall_s": time.perf_counter() - t0}
        if prev and not args.quick and prev["rows"][0]["particles"] == res["water_terms"]["rows"][0]["particles"]:
            # the measurement this one replaces, kept beside it (one level: not the one before that)
            res["water_terms"]["previous"] = {k: prev[k] for k in ("commit", "date", "rows")}
        res["targets"] = targets(res)
        atomic_write_text(args.out / "REPORT.md", report(res))
        atomic_write_text(old, json.dumps(res, indent=1) + "\n")
        return 0
    if args.from_json:
        res = json.loads(args.from_json.read_text())
        res["targets"] = targets(res)
        _figure(res["scaling"], args.out / "scaling.png")
        atomic_write_text(args.out / "REPORT.md", report(res))
        return 0
    logging.basicConfig(level=logging.INFO, format="%(levelname)s %(name)s: %(message)s")
    logging.getLogger("MDAnalysis").setLevel(logging.ERROR)
    t0 = time.perf_counter()
    if args.quick:
        cfg = dict(n=3000, cutoffs=(2.0, 3.0), repeats=2, steps=20, scaling=(3000, 6000), scale_steps=10,
                   scale_work=100_000, ref_steps=3, e2e=4000)
    else:
        cfg = dict(n=26000, cutoffs=(2.0, 2.4, 3.0), repeats=3, steps=500,
                   scaling=(3000, 26000, 100_000, 300_000, 1_000_000), scale_steps=20, scale_work=2_000_000,
                   ref_steps=10, e2e=None)
    res = {"quick": args.quick, "commit": _commit(), "date": time.strftime("%Y-%m-%d"),
           "machine": platform.processor() or platform.machine(), "cpus": len(__import__("os").sched_getaffinity(0)),
           "repeats": cfg["repeats"], "steps": cfg["steps"]}
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        res["styles"] = bench_styles(work, cfg["n"], cfg["cutoffs"],
                                     cfg["repeats"], cfg["steps"])
        res["signs"] = bench_signs(work, cfg["n"], cfg["cutoffs"][0], cfg["steps"])
        res["reference"] = bench_reference(cfg["n"], cfg["ref_steps"])
        res["pysph"] = bench_pysph(cfg["n"], cfg["steps"])
        res["profile"] = bench_profile(work, cfg["n"], 3.0, cfg["steps"])
        res["scaling"] = bench_scaling(work, cfg["scaling"], cfg["scale_steps"], cfg["scale_work"])
        res["end_to_end"] = [bench_end_to_end(work, cfg["e2e"], ranks) for ranks in (1, 2)]
    res["wall_s"] = time.perf_counter() - t0
    res["targets"] = targets(res)
    args.out.mkdir(parents=True, exist_ok=True)
    _figure(res["scaling"], args.out / "scaling.png")
    atomic_write_text(args.out / "REPORT.md", report(res))
    atomic_write_text(args.out / "results.json", json.dumps(res, indent=1) + "\n")
    log.info("wrote %s in %.0f s", args.out / "REPORT.md", res["wall_s"])
    return 0


if __name__ == "__main__":
    sys.exit(main())
