#!/usr/bin/env python
"""Cross-validation of the LAMMPS path (sph/tabeos) against the NumPy reference solver.

    python validation/cross_validation/run.py            # the full study, about 5 minutes on 2 cores
    python validation/cross_validation/run.py --tiny     # a minute-scale smoke version (the slow test)

Regenerates RESULTS.md, results.json and the PNG figures beside this file (or in --out):
  (a) one evaluation on identical states, every kernel x viscosity model x EOS: max error / RMS <= 1e-9
  (b) a 500-step head-on two-drop collision: positions within 1e-7 spacing, densities 1e-8 relative
  (c) the coalescence preset at about 4,000 particles (its 10 um drop needs 100) over the paper's 0.27 us: histories within 1 %
  (d) (b) with LAMMPS on 2 MPI ranks
  (e) (b) as physical water: Tait c0 = 300 m/s, Morris 1 mPa s, CSF layer model 0.072 N/m, cubic at
      3 spacings, particle shifting A = 2 (the Newtonian stress is in (a))
  (f) one step that re-initialises the density (sum, Shepard, first-order MLS), every kernel: <= 1e-9
  (g) (b) with the paper's whole scheme (XSPH eps' = 0.5, MLS re-initialisation), on 1 and 2 ranks
  and the reference solver's speed beside LAMMPS's on the same machine and run.
"""
from __future__ import annotations

import argparse
import json
import logging
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path


from lammps_drops import crossval as cv
from lammps_drops.analysis.figures import save_png
from lammps_drops.io import atomic_write_text
from lammps_drops.presets import preset

log = logging.getLogger("cross_validation")
HERE = Path(__file__).resolve().parent

# (a): both sides evaluate the same sums; they differ by the EOS table's interpolation (at most
# 4e-13 of A1 for 2001 nodes, docs: lammps_drops/eos/table.py) and by summation order (1e-16 x the
# number of neighbours): 1e-9 is the issue's bound, with two orders of magnitude to spare.
TOL_EVAL = 1e-9
# (b), (d): round-off differences grow over 500 steps of a collision; bounds from the issue
TOL_X_SPACING, TOL_RHO = 1e-7, 1e-8
# (c): over about 1,100 steps of a coalescence, round-off differences may grow chaotically; 1 %
TOL_HISTORY = 1e-2


def _commit() -> str:
    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                              cwd=HERE).stdout.strip() or "unknown"
    except OSError:
        return "unknown"


def part_a(work: Path, n: int) -> list[dict]:
    state = cv.perturbed_drops(n, seed=7)
    rows = []
    for case in cv.evaluation_cases():
        err = cv.compare_one_evaluation(case, state, work / f"a-{case.kernel}-{case.viscosity}-{case.eos}")
        rows.append({"kernel": case.kernel, "viscosity": case.viscosity, "eos": case.eos, **err,
                     "particles": len(state)})
    return rows


def part_f(work: Path, n: int) -> list[dict]:
    state = cv.perturbed_drops(n, seed=7)
    rows = []
    for kernel in ("cubic", "lucy", "wendland"):
        for mode in ("sum", "shepard", "mls"):
            err = cv.compare_one_step(kernel, mode, state, work / f"f-{kernel}-{mode}")
            rows.append({"kernel": kernel, "mode": mode, **err})
    return rows


def part_b(work: Path, n: int, steps: int, ranks: int, water: bool = False, paper_scheme: bool = False) -> list[dict]:
    material = None
    if water:
        from lammps_drops.scenario import Material

        material = Material(eos="tait", viscosity_mpas=1.0, surface_tension_npm=0.072, sound_speed_mps=300.0)
    # not the water presets' numerics (Wendland 3.5, Newtonian): with them this contact amplifies a
    # 1e-13 um perturbation of the reference alone to 1.7e-3 spacings by step 400 (measured), so no
    # two engines can agree to 1e-7 there; cubic 3 with Morris's term keeps the flow regular
    numerics = {"support_spacings": 3.0, "shifting": 2.0} if water else {}
    if paper_scheme:
        numerics.update(xsph_eps=0.5, reinit_mode="mls")
    sc = cv.head_on_scenario(n, steps=steps, dump_every=max(1, steps // 10), material=material, **numerics)
    key = "e" if water else ("g" if paper_scheme else "b")
    lam, ref = cv.run_both(sc, work / f"{key}-np{ranks}", ranks=ranks)
    return cv.compare_dumps(lam, ref)


def part_c(work: Path, n: int, end_time_us: float | None) -> dict:
    sc = preset("coalescence").with_overrides({"numerics.particles": n})
    if end_time_us is not None:
        sc = sc.with_overrides({"run.end_time_us": end_time_us})
    lam, ref = cv.run_both(sc, work / "c")
    ha, hb = cv.histories(lam), cv.histories(ref)
    diam = [d.diameter_um for d in sc.drops]
    return {"errors": cv.compare_histories(ha, hb, diam), "lammps": ha, "reference": hb,
            "particles": int(json.loads((lam / "manifest.json").read_text())["particles"]),
            "steps": sc.steps()["total"], "end_time_us": sc.run.end_time_us}


def part_speed(work: Path, counts: list[int], lammps_steps: int, reference_steps: int) -> list[dict]:
    rows = []
    for n in counts:
        sc = preset("coalescence").with_overrides({"numerics.particles": n})
        rows.append(cv.speeds(sc, work, lammps_steps, reference_steps))
    return rows


# ----------------------------------------------------------------------------- figures

def _figure_b(rows_by_ranks: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8), constrained_layout=True)
    for label, rows in rows_by_ranks.items():
        steps = [r["step"] for r in rows[1:]]
        axes[0].semilogy(steps, [max(r["dx_spacing"], 1e-18) for r in rows[1:]], "o-", label=f"LAMMPS on {label}")
        axes[1].semilogy(steps, [max(r["drho_rel"], 1e-18) for r in rows[1:]], "o-", label=f"LAMMPS on {label}")
    axes[0].axhline(TOL_X_SPACING, color="k", ls="--", label="tolerance")
    axes[1].axhline(TOL_RHO, color="k", ls="--", label="tolerance")
    axes[0].set(xlabel="step", ylabel="max |x_LAMMPS - x_ref| / spacing", title="(b, d, g) positions")
    axes[1].set(xlabel="step", ylabel="max |rho_LAMMPS / rho_ref - 1|", title="(b, d, g) densities")
    for ax in axes:
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    fig.suptitle("Head-on two-drop collision: LAMMPS sph/tabeos against the reference solver")
    save_png(fig, path)
    plt.close(fig)


def _figure_c(c: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    a, b = c["lammps"], c["reference"]
    fig, axes = plt.subplots(1, 3, figsize=(14, 4), constrained_layout=True)
    ax = axes[0]
    ax.plot(b["thermo_time_us"], b["ke"], "-", color="C0", lw=3, alpha=0.4, label="KE reference")
    ax.plot(a["thermo_time_us"], a["ke"], "--", color="C0", label="KE LAMMPS")
    ax.plot(b["thermo_time_us"], b["ie"], "-", color="C3", lw=3, alpha=0.4, label="internal reference")
    ax.plot(a["thermo_time_us"], a["ie"], "--", color="C3", label="internal LAMMPS")
    ax.set(xlabel="time (us)", ylabel="energy (pg um$^2$/us$^2$ = 1e-15 J)", title="energies")
    ax.legend(fontsize=8)
    ax = axes[1]
    ax.plot(b["thermo_time_us"], b["rho_max"], "-", lw=3, alpha=0.4, label="reference")
    ax.plot(a["thermo_time_us"], a["rho_max"], "--", label="LAMMPS")
    ax.set(xlabel="time (us)", ylabel="max density (pg/um$^3$ = 1000 kg/m$^3$)", title="maximum density")
    ax.legend(fontsize=8)
    ax = axes[2]
    for k in range(b["com_um"].shape[1]):
        ax.plot(b["dump_time_us"], b["com_um"][:, k, 0], "-", color=f"C{k}", lw=3, alpha=0.4,
                label=f"drop {k + 1} reference")
        ax.plot(a["dump_time_us"], a["com_um"][:, k, 0], "--", color=f"C{k}", label=f"drop {k + 1} LAMMPS")
    ax.set(xlabel="time (us)", ylabel="centre of mass x (um)", title="per-drop centre of mass (x)")
    ax.legend(fontsize=7)
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.suptitle(f"Coalescence preset, {c['particles']} particles, {c['steps']} steps: "
                 "thick = reference, dashed = LAMMPS")
    save_png(fig, path)
    plt.close(fig)


# ----------------------------------------------------------------------------- report

def _ok(value: float, tol: float) -> str:
    return "yes" if value <= tol else "**NO**"


def report(res: dict, out: Path) -> str:
    L = ["# Cross-validation: LAMMPS sph/tabeos against the NumPy reference solver", "",
         f"Generated by `python validation/cross_validation/run.py{' --tiny' if res['tiny'] else ''}` at commit "
         f"`{res['commit']}` on {res['date']} ({res['machine']}); wall time {res['wall_s']:.0f} s.",
         "Error of a per-atom field: max |LAMMPS - reference| / RMS(reference).", ""]
    a = res["a"]
    L += [f"## (a) One evaluation on identical states ({a[0]['particles']} particles, two touching perturbed-"
          "lattice drops, jitter 0.1 spacing, random velocities 5 m/s per component, densities 1 +- 0.005 rho0 "
          f"({100 * a[0]['tension_fraction']:.0f} % in tension), specific energies 0..50 um^2/us^2)", "",
          "Every option on: artificial stress (0.2, n = 4), delta-SPH 0.1, and either Monaghan viscosity "
          "(alpha 0.1, beta 0.2), or Morris viscosity (1 mPa s) with surface tension 72 mN/m (CSF, layer model, its curvature referred to the surface), "
          "or the Newtonian viscous stress (1 mPa s) with the CSF's reliable model, its net force and torque removed (the surface energy "
          "sigma A is the pe column, relative difference), and the paper's XSPH velocity "
          "correction (Eq. 7, eps' = 0.5; the xsph column, read from the pair style through fix pair), and "
          "particle shifting (A = 2, U = 30 m/s, dt = 1e-4 us; the shift column, and the free-surface flags: "
          "how many particles the engines flag differently, of how many at the surface). Tolerance 1e-9.", "",
          "| kernel | viscosity | EOS | f | drho | desph | xsph | shift | flags differing (at surface) | pe | "
          "RMS f (pg um/us^2) | within 1e-9 |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in a:
        worst = max(r["f"], r["drho"], r["desph"], r["xsph"], r["shift"], r.get("pe", 0.0))
        L.append(f"| {r['kernel']} | {r['viscosity']}{' + tension' if r['viscosity'] != 'artificial' else ''} | {r['eos']} | "
                 f"{r['f']:.1e} | {r['drho']:.1e} | {r['desph']:.1e} | {r['xsph']:.1e} | {r['shift']:.1e} | "
                 f"{r['surface_mismatch']} ({r['surface_count']}) | {r.get('pe', 0.0):.1e} | "
                 f"{r['rms_f']:.3g} | {_ok(worst, TOL_EVAL) if r['surface_mismatch'] == 0 else '**NO**'} |")
    L += ["", "The paper's EOS is exact in the table (node at rho0, cubic pieces), so its rows show summation "
          "order only (1e-13); Tait and shock Mie-Grueneisen add the table's Hermite interpolation of the "
          "sound speed (1e-11).", ""]
    f = res["f"]
    L += ["## (f) One step that re-initialises the density", "",
          f"The state of (a), the paper's EOS, artificial viscosity, astress, delta-SPH and XSPH as there; "
          "re-initialisation at step 1 (`reinit 1 MODE`): sum (Eq. 5), Shepard, first-order MLS (Eq. 6). "
          "Errors after the step; 'rho change' is how far the re-initialisation moved the densities (max "
          "relative), so that the comparison is not of unchanged values. Tolerance 1e-9.", "",
          "| kernel | mode | rho | f | v | max dx / spacing | rho change | MLS fallbacks | within 1e-9 |",
          "|---|---|---|---|---|---|---|---|---|"]
    for r in f:
        worst = max(r["rho"], r["f"], r["v"])
        L.append(f"| {r['kernel']} | {r['mode']} | {r['rho']:.1e} | {r['f']:.1e} | {r['v']:.1e} | {r['dx_spacing']:.1e} | "
                 f"{r['rho_change']:.2g} | {r['mls_fallbacks'] if r['mode'] == 'mls' else '-'} | {_ok(worst, TOL_EVAL)} |")
    L.append("")
    for key, title in (("b", "(b) Head-on two-drop collision, LAMMPS on 1 rank"),
                       ("d", "(d) The same collision, LAMMPS on 2 MPI ranks"),
                       ("e", "(e) The same collision as physical water (CSF surface tension 0.072 N/m, layer model, its net force and torque removed; "
                             "Morris 1 mPa s; Tait with c0 = 300 m/s: 10 x the drops' closing speed; cubic kernel at 3 "
                             "spacings; particle shifting A = 2 with free-surface detection), LAMMPS on 1 rank.  Not the "
                             "water presets' numerics (Wendland 3.5, Newtonian): with them this contact amplifies a "
                             "1e-13 um perturbation of the reference alone to 1.7e-3 spacings by step 400, and the "
                             "engines differ by 2e-5, inside that envelope"),
                       ("g1", "(g) The same collision with the paper's whole scheme (XSPH eps' = 0.5, MLS "
                              "re-initialisation every 30 steps), LAMMPS on 1 rank"),
                       ("g2", "(g) The paper's whole scheme, LAMMPS on 2 MPI ranks")):
        rows = res[key]
        L += [f"## {title}", "",
              f"{res['b_particles']} particles, two 10 um drops at 15 m/s each, {rows[-1]['step']} steps; "
              f"the particles moved up to {rows[-1]['moved_spacing']:.2f} spacings. Dumps with 17 digits.", "",
              "| step | time (us) | max dx / spacing | max drho / rho | max dv / max v | within tolerance |",
              "|---|---|---|---|---|---|"]
        for r in rows:
            ok = r["dx_spacing"] <= TOL_X_SPACING and r["drho_rel"] <= TOL_RHO
            L.append(f"| {r['step']} | {r['time_us']:.4g} | {r['dx_spacing']:.1e} | {r['drho_rel']:.1e} | "
                     f"{r['dv_rel']:.1e} | {'yes' if ok else '**NO**'} |")
        L.append("")
    L += ["![(b, d, g)](collision.png)", ""]
    c = res["c"]
    e = c["errors"]
    L += ["## (c) Coalescence preset at reduced resolution", "",
          f"{c['particles']} particles (the preset's smallest drop needs 100 particles, so not 3,000), "
          f"{c['steps']} steps to t = {c['end_time_us']} us. Largest difference over the whole history; "
          "tolerance 1 %.", "",
          "| quantity | measure | max difference | within 1 % |", "|---|---|---|---|",
          f"| kinetic energy | relative to max KE | {e['ke']:.1e} | {_ok(e['ke'], TOL_HISTORY)} |",
          f"| internal energy | relative to max(KE, IE) | {e['ie']:.1e} | {_ok(e['ie'], TOL_HISTORY)} |",
          f"| maximum density | relative | {e['rho_max']:.1e} | {_ok(e['rho_max'], TOL_HISTORY)} |",
          f"| per-drop centre of mass | relative to the drop's diameter | {e['com']:.1e} | "
          f"{_ok(e['com'], TOL_HISTORY)} |", "",
          "Energies and maximum density come from thermo.csv, written with the deck's 10 significant digits: "
          "a 0 there means the two engines agree to all 10; the centres of mass come from the 10-digit dumps.",
          "", "![(c)](coalescence.png)", ""]
    L += ["## Speed (same machine, same run; one core each)", "",
          "Coalescence preset at each resolution. LAMMPS: the deck on one rank in this process (setup "
          "included); reference: steps after setup.", "",
          "| particles | LAMMPS steps | LAMMPS particle-steps/s | reference steps | reference particle-steps/s "
          "| reference / LAMMPS |", "|---|---|---|---|---|---|"]
    for s in res["speed"]:
        L.append(f"| {s['particles']} | {s['lammps_steps']} | {s['lammps_psps']:.3g} | {s['reference_steps']} | "
                 f"{s['reference_psps']:.3g} | 1/{s['lammps_psps'] / s['reference_psps']:.1f} |")
    L.append("")
    return "\n".join(L)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--tiny", action="store_true", help="small and short: checks the study runs, not its figures")
    p.add_argument("--out", type=Path, default=HERE, help="where RESULTS.md and the figures go")
    p.add_argument("--work", type=Path, default=None, help="scratch folder for the runs (default: a temporary one)")
    args = p.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(levelname)s %(name)s: %(message)s")
    logging.getLogger("MDAnalysis").setLevel(logging.WARNING)
    t0 = time.perf_counter()
    if args.tiny:
        cfg = dict(a_n=600, b_n=600, b_steps=60, c_n=4000, c_end=0.02, speed=[4000], ls=20, rs=3)
    else:
        cfg = dict(a_n=2000, b_n=2000, b_steps=500, c_n=4000, c_end=None, speed=[4000, 26656], ls=200, rs=20)
    with tempfile.TemporaryDirectory() as tmp:
        work = args.work or Path(tmp)
        res = {"tiny": args.tiny, "commit": _commit(), "date": time.strftime("%Y-%m-%d"),
               "machine": f"{platform.node()}, {platform.processor() or platform.machine()}"}
        log.info("(a) one evaluation, %d cases", len(cv.evaluation_cases()))
        res["a"] = part_a(work, cfg["a_n"])
        log.info("(b) head-on collision, 1 rank")
        res["b"] = part_b(work, cfg["b_n"], cfg["b_steps"], 1)
        log.info("(d) head-on collision, 2 ranks")
        res["d"] = part_b(work, cfg["b_n"], cfg["b_steps"], 2)
        res["b_particles"] = int(json.loads((work / "b-np1" / "reference" / "manifest.json").read_text())["particles"])
        log.info("(e) head-on collision of water drops, 1 rank")
        res["e"] = part_b(work, cfg["b_n"], cfg["b_steps"], 1, water=True)
        log.info("(f) one re-initialising step, 9 cases")
        res["f"] = part_f(work, cfg["a_n"])
        log.info("(g) head-on collision with the paper's whole scheme, 1 and 2 ranks")
        res["g1"] = part_b(work, cfg["b_n"], cfg["b_steps"], 1, paper_scheme=True)
        res["g2"] = part_b(work, cfg["b_n"], cfg["b_steps"], 2, paper_scheme=True)
        log.info("(c) coalescence preset")
        res["c"] = part_c(work, cfg["c_n"], cfg["c_end"])
        log.info("speed")
        res["speed"] = part_speed(work, cfg["speed"], cfg["ls"], cfg["rs"])
    res["wall_s"] = time.perf_counter() - t0
    args.out.mkdir(parents=True, exist_ok=True)
    _figure_b({"1 rank": res["b"], "2 ranks": res["d"], "1 rank, paper's scheme": res["g1"],
               "2 ranks, paper's scheme": res["g2"]}, args.out / "collision.png")
    _figure_c(res["c"], args.out / "coalescence.png")
    atomic_write_text(args.out / "RESULTS.md", report(res, args.out))
    plain = {k: v for k, v in res.items() if k != "c"}
    plain["c"] = {"errors": res["c"]["errors"], "particles": res["c"]["particles"], "steps": res["c"]["steps"]}
    atomic_write_text(args.out / "results.json", json.dumps(plain, indent=1, default=float) + "\n")
    failed = _failures(res)
    for f in failed:
        log.error("outside tolerance: %s", f)
    log.info("wrote %s in %.0f s", args.out / "RESULTS.md", res["wall_s"])
    return 1 if failed else 0


def _failures(res: dict) -> list[str]:
    bad = [f"(a) {r['kernel']}/{r['viscosity']}/{r['eos']}" for r in res["a"]
           if max(r["f"], r["drho"], r["desph"], r["xsph"], r["shift"]) > TOL_EVAL or r["surface_mismatch"]]
    bad += [f"(f) {r['kernel']}/{r['mode']}" for r in res["f"] if max(r["rho"], r["f"], r["v"]) > TOL_EVAL]
    for key in ("b", "d", "e", "g1", "g2"):
        bad += [f"({key}) step {r['step']}" for r in res[key]
                if r["dx_spacing"] > TOL_X_SPACING or r["drho_rel"] > TOL_RHO]
    bad += [f"(c) {k}" for k, v in res["c"]["errors"].items() if v > TOL_HISTORY]
    return bad


if __name__ == "__main__":
    sys.exit(main())
