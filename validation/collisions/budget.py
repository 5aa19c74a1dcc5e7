#!/usr/bin/env python
"""Where a head-on collision's energy goes, at two resolutions: the heat by term and the surface
force's work against the true surface area.

    python validation/collisions/budget.py                  # We 29.5, 16 and 32 across, to 460 us (about 35 min)
    python validation/collisions/budget.py --ppd 16 24 32   # BUDGET.md's three resolutions (about 45 min)
    python validation/collisions/budget.py --tiny           # a minute: checks the script, not the physics
    python validation/collisions/budget.py --raw-normals --out validation/collisions/budget-raw-normals
    python validation/collisions/budget.py --set numerics.tension_curvature=level --out DIR   # any override

Each run is the collisions study's head-on point (validation/collisions/run.py's scenario: equal
300 um drops, water's effective Oh, artificial viscosity 0.005, smoothed normals) with
run.heat_by_term on, so that its dump carries each particle's heating by term (docs/equations.md
"Heating by term").  The budget is read in two phases: from the start to the widest spread (the
frame of the largest surface area) and from there to the recoil (the frame of the largest kinetic
energy after it).  For each it gives the heat of each term, that of the particles within a third
of the disc's radius of the axis (the disc's radius the 99th percentile of the particles'
distances from it), and the surface force's work set against the surface energy the phase
gains or gives up.  Under each table, the mean thickness of the disc's centre (the particles' volume
within a sixth of the disc's radius of the axis over that circle's area) at the widest spread and at
its thinnest while the disc pulls back: a sheet thinner than the kernel's support (3.5 spacings)
holds less of its surface energy in the surface force than its area (validation/collisions/SHEET.md).

The area is the true one as far as a grid can tell: the 0.5 level set of the colour field
sum_j (m_j/rho_j) W(|x - x_j|) (each run's own kernel and support) on a grid of the same
spacing for every resolution (half the finest run's particle spacing), by marching cubes
(scikit-image: a level set's area is a job its mesh does better than a count of voxels, which was
off by 1-6 % against it here).  KE, IE, the discrete surface energy and the heat by term are the run's analysis
(results.h5, analysis/energy).  The surface force's work is the change of KE + IE: the pair terms
(pressure, viscosities, artificial stress) move energy between the two and the particle shift
moves neither, so KE + IE changes only by the CSF's work.  A surface force that conserves energy
with the true area does sigma dA of work as the area changes: the ratio below is 1 for it.

Regenerates BUDGET.md and budget.json beside this file (or in --out); runs live in --work
(default runs/collisions-budget, not in git) and are reused.
"""
from __future__ import annotations

import argparse
import json
import logging
import re
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(HERE))

from lammps_drops.analysis.figures import save_png  # noqa: E402
from lammps_drops.analysis.pipeline import analyze  # noqa: E402
from lammps_drops.analysis.trajectory import frames  # noqa: E402
from lammps_drops.io import atomic_write_text  # noqa: E402
from lammps_drops.io.dump import HEAT_TERMS  # noqa: E402
from lammps_drops.presets import WATER_SURFACE_TENSION_NPM  # noqa: E402
from lammps_drops.reference import make_kernel  # noqa: E402
from lammps_drops.scenario import Scenario, parse_override  # noqa: E402
from lammps_drops.study import run_and_analyze  # noqa: E402
from lammps_drops.units import convert  # noqa: E402

import run as study  # noqa: E402  (validation/collisions/run.py: the study's scenario)

log = logging.getLogger("collisions.budget")
TERMS = tuple(term for term, _ in HEAT_TERMS)
TERM_WORDS = dict(HEAT_TERMS)
#: the colour field's level that marks the surface (a flat free surface's colour in the continuum)
SURFACE_LEVEL = 0.5
#: the disc's centre for its thickness: within 1 / this of the disc's radius of the axis
FILM_RADIUS_DIVISOR = 6


def budget_scenario(we: float, ppd: float, end_us: float, smooth_normals: bool = True, overrides: list[str] = ()):
    """The study's head-on point (water's Oh, alpha 0.005, smoothed normals unless told) to ``end_us``,
    heat by term on; ``overrides``: --set KEY=VALUE words applied last, which also name the runs (the
    study's own keep theirs)."""
    sc = study.scenario(we, 1.0, ppd, None, "water", 0.005, 0.0, smooth_normals)
    sc = sc.with_overrides({"run.end_time_us": float(end_us), "run.heat_by_term": True})
    if not overrides:
        return sc
    pairs = [parse_override(o) for o in overrides]
    tag = "-".join(f"{key.rsplit('.', 1)[-1]}-{value}" for key, value in pairs)
    return sc.with_overrides({**dict(pairs), "name": f"{sc.name}-{re.sub(r'[^A-Za-z0-9_.-]', '', tag)}"})


def colour_grid(x_um: np.ndarray, vol_um3: np.ndarray, kernel, support_um: float, grid_um: float):
    """The colour field sum_j V_j W (``kernel``, the reference solver's, with the run's support) on a
    grid of ``grid_um``: the values, shape (nx, ny, nz), and the grid's origin (um)."""
    lo = x_um.min(axis=0) - support_um - 2 * grid_um
    n = np.ceil((x_um.max(axis=0) + support_um + 2 * grid_um - lo) / grid_um).astype(int) + 1
    colour = np.zeros(int(np.prod(n)))
    base = np.floor((x_um - lo) / grid_um).astype(int)
    reach = int(np.ceil(support_um / grid_um)) + 1
    offsets = np.arange(-reach, reach + 1)
    for ox in offsets:  # every particle's kernel splatted onto the grid, one (x, y) column of offsets at a time
        for oy in offsets:
            cell = base[:, None, :] + np.stack(np.broadcast_arrays(ox, oy, offsets), axis=-1)[None, :, :]
            r = np.linalg.norm(lo + cell * grid_um - x_um[:, None, :], axis=-1)
            w = np.where(r < support_um, kernel.w(r, support_um), 0.0) * vol_um3[:, None]
            keep = w > 0
            flat = np.ravel_multi_index(tuple(cell[keep].T), tuple(n))
            colour += np.bincount(flat, weights=w[keep], minlength=colour.size)
    return colour.reshape(n), lo


def level_set_area_um2(colour: np.ndarray, grid_um: float) -> float:
    """Area (um^2) of a colour grid's (colour_grid) SURFACE_LEVEL set, by marching cubes."""
    from skimage.measure import marching_cubes, mesh_surface_area

    verts, faces, _, _ = marching_cubes(colour, SURFACE_LEVEL, spacing=(grid_um,) * 3)
    return float(mesh_surface_area(verts, faces))


def axis_cover(colour: np.ndarray, lo_um: np.ndarray, grid_um: float, radius_um: float) -> float:
    """The share of the circle of ``radius_um`` about the x axis (the impact's) that the liquid's level set
    covers: of the colour grid's columns along x whose centres lie within it, those whose largest colour
    reaches SURFACE_LEVEL (1 for a whole disc, less where the disc has holes)."""
    y = lo_um[1] + grid_um * np.arange(colour.shape[1])
    z = lo_um[2] + grid_um * np.arange(colour.shape[2])
    inside = np.hypot(y[:, None], z[None, :]) < radius_um
    if not inside.any():
        return float("nan")
    return float(np.mean(colour.max(axis=0)[inside] >= SURFACE_LEVEL))


def run_budget(folder: Path, sigma: float, grid_um: float) -> dict:
    """The per-frame series of one finished, analysed heat-by-term run, and its two phases: KE, IE,
    the discrete surface energy and the heat by term are the analysis's (results.h5, analysis/energy);
    the frames give the centre's share of the heat and the level-set area."""
    import h5py

    man = json.loads((folder / "manifest.json").read_text())
    mass = float(man["mass_pg"])
    sc = Scenario.load(folder / "scenario.toml")
    if not sc.run.heat_by_term:
        raise SystemExit(f"{folder}: not a run.heat_by_term run")
    kernel, support = make_kernel(sc.numerics.kernel), sc.numerics.support_um
    with h5py.File(folder / "results.h5", "r") as h5:
        analysed = f"analysis/energy/{TERMS[0]}_heat" in h5
    if not analysed:  # analysed before the analysis summed the heat by term
        analyze(folder, figures_too=False)
    with h5py.File(folder / "results.h5", "r") as h5:
        en = {k: h5[f"analysis/energy/{k}"][()] for k in ("time_us", "kinetic", "internal", "pair")}
        cum = np.column_stack([h5[f"analysis/energy/{term}_heat"][()] for term in TERMS])
    ke0 = float(en["kinetic"][0])
    heat = np.vstack([np.zeros(len(TERMS)), np.diff(cum, axis=0)])  # each frame's heat since the frame before
    rows, prev_t = [], None
    for k, f in enumerate(frames(folder)):
        t = f.time_us
        rperp = np.hypot(f.x[:, 1], f.x[:, 2])  # the impact is along x
        radius = np.percentile(rperp, 99.0)  # the disc's
        centre = rperp < radius / 3.0
        qc = np.zeros(len(TERMS)) if prev_t is None else f.heat[centre].sum(axis=0) * (t - prev_t)
        vol = mass / f.rho
        colour, lo = colour_grid(f.x, vol, kernel, support, grid_um)
        area = level_set_area_um2(colour, grid_um)
        # the centre's mean thickness: the volume within 1/FILM_RADIUS_DIVISOR of the disc's radius of the
        # axis over that circle's area (the disc's own thickness once it has spread beyond the circle),
        # and the share of that circle the level set covers (below 1 where the film has holes)
        film_r = radius / FILM_RADIUS_DIVISOR
        film_um = float(vol[rperp < film_r].sum() / (np.pi * film_r**2))
        rows.append({"t_us": t, "ke": float(en["kinetic"][k]) / ke0, "ie": float(en["internal"][k]) / ke0,
                     "centre_thickness_um": film_um, "centre_cover": axis_cover(colour, lo, grid_um, film_r),
                     "area_um2": area, "sigma_a_discrete": float(en["pair"][k]) / ke0,
                     "sigma_a_level": sigma * area / ke0,
                     "heat": (heat[k] / ke0).tolist(), "heat_centre": (qc / ke0).tolist()})
        prev_t = t
        log.info("%s: %.1f us, area %.4g um^2", folder.name, t, area)
    # the widest spread: the largest area after the merging's first minimum of it (two drops' areas
    # fall as they merge, then the disc's grows); the recoil: the largest KE after that
    area = np.array([r["sigma_a_level"] for r in rows])
    merged = next((k for k in range(len(area) - 1) if area[k] <= area[k + 1]), len(area) - 1)
    widest = merged + int(np.argmax(area[merged:]))
    recoil = widest + int(np.argmax([r["ke"] for r in rows[widest:]]))
    phases = {}
    for name, a, b in (("spreading", 0, widest), ("retraction", widest, recoil)):
        if b <= a:
            phases[name] = None
            continue
        part = rows[a + 1:b + 1]
        d_mech = (rows[b]["ke"] + rows[b]["ie"]) - (rows[a]["ke"] + rows[a]["ie"])
        d_surf = rows[b]["sigma_a_level"] - rows[a]["sigma_a_level"]
        phases[name] = {"from_us": rows[a]["t_us"], "to_us": rows[b]["t_us"],
                        "heat": dict(zip(TERMS, np.sum([r["heat"] for r in part], axis=0).tolist())),
                        "heat_centre": dict(zip(TERMS, np.sum([r["heat_centre"] for r in part], axis=0).tolist())),
                        "csf_work": d_mech, "sigma_da_level": d_surf,
                        "sigma_da_discrete": rows[b]["sigma_a_discrete"] - rows[a]["sigma_a_discrete"],
                        # the CSF's work per unit of the surface energy the phase exchanges (taken while
                        # it gains, returned while it gives up): 1 conserves energy
                        "ratio": -d_mech / d_surf if d_surf else None,
                        "ke_end": rows[b]["ke"]}
    return {"rows": rows, "widest": widest, "recoil": recoil, "phases": phases, "ke0": ke0,
            "particles": int(man["particles"]), "spacing_um": float(man["spacing_um"])}


def report(res: dict) -> str:
    L = ["# Where a head-on collision's energy goes: heat by term and the surface force's work", "",
         f"Generated by `python validation/collisions/budget.py{' ' + res['argv'] if res['argv'] else ''}`; "
         "runs: validation/collisions/budget.py's "
         f"docstring says what each is and how the area is measured (grid {res['grid_um']:.4g} um for every run).  "
         "Energies are shares of the impact's kinetic energy KE0.  'CSF work / sigma dA' is the surface force's "
         "work (the change of KE + IE) per unit of the surface energy sigma A the phase gains (spreading: what the "
         "force takes) or gives up (retraction: what it returns), A the colour field's level-set area: 1 for a "
         "force that conserves energy.", ""]
    for r in res["runs"]:
        b = r["budget"]
        setting = ", ".join([f"{res.get('normals', 'smoothed')} normals"] + list(res.get("overrides", [])))
        L += [f"## We {res['we']:g}, {r['ppd']:g} particles across ({b['particles']} particles), {setting}, "
              f"physical viscosity {r['viscosity_mpas']['physical']:.3g} mPa s, artificial (counted) "
              f"{r['viscosity_mpas']['artificial']:.3g}", ""]
        L += ["| phase | from-to (us) | " + " | ".join(f"heat: {TERM_WORDS[t]} (centre)" for t in TERMS)
              + " | CSF work / sigma dA | sigma dA (level set; discrete) | KE at its end |",
              "|---|---|" + "---|" * len(TERMS) + "---|---|---|"]
        for name in ("spreading", "retraction"):
            p = b["phases"].get(name)
            if p is None:
                L.append(f"| {name} | not in the run | " + " | ".join("-" for _ in TERMS) + " | - | - | - |")
                continue
            ratio = "-" if p["ratio"] is None else f"{p['ratio']:.2f}"
            L.append(f"| {name} | {p['from_us']:.0f}-{p['to_us']:.0f} | "
                     + " | ".join(f"{p['heat'][t]:.3f} ({p['heat_centre'][t]:.3f})" for t in TERMS)
                     + f" | {ratio} | {p['sigma_da_level']:+.3f}; {p['sigma_da_discrete']:+.3f} | {p['ke_end']:.3f} |")
        L.append("")
        L += _film_line(b)
    L += _film_history(res)
    return "\n".join(L) + "\n"


def _film_line(b: dict) -> list[str]:
    """The centre's thickness at the widest spread and at its thinnest after it, and the least share of the
    centre the level set covers after the widest spread (runs budgeted since 2026-12-25; the cover since the
    26th)."""
    rows = b["rows"]
    if "centre_thickness_um" not in rows[0] or b["recoil"] <= b["widest"]:
        return []
    dx = b["spacing_um"]
    w = rows[b["widest"]]
    thin = min(rows[b["widest"]:b["recoil"] + 1], key=lambda r: r["centre_thickness_um"])
    line = (f"The disc's centre (within 1/{FILM_RADIUS_DIVISOR} of its radius of the axis), its mean thickness: "
            f"{w['centre_thickness_um']:.3g} um ({w['centre_thickness_um'] / dx:.2f} spacings) at the widest spread, "
            f"{thin['centre_thickness_um']:.3g} um ({thin['centre_thickness_um'] / dx:.2f} spacings) at its thinnest, "
            f"{thin['t_us']:.0f} us.")
    if "centre_cover" in rows[0]:
        after = rows[b["widest"]:]
        least = min(after, key=lambda r: r["centre_cover"])
        holed = [r["t_us"] for r in after if r["centre_cover"] < 1.0]
        line += (f"  After the widest spread the level set covers as little as {least['centre_cover']:.2f} of that "
                 f"circle ({least['t_us']:.0f} us) and less than all of it from {holed[0]:.0f} to {holed[-1]:.0f} us."
                 if holed else "  The level set covers the whole of that circle in every frame after the widest spread.")
    return [line, ""]


def _film_history(res: dict) -> list[str]:
    """The centre's thickness and level-set cover frame by frame, the runs side by side (frames matched to
    within 2 us); empty for budgets made before the cover was recorded."""
    runs = [r for r in res["runs"] if "centre_cover" in r["budget"]["rows"][0]]
    if not runs:
        return []
    times = sorted({round(row["t_us"]) for r in runs for row in r["budget"]["rows"]})
    merged = []  # the frame times, one per dump, however the runs' own times differ in their last digits
    for t in times:
        if not merged or t - merged[-1] > 2:
            merged.append(t)
    head = " | ".join(f"{r['ppd']:g} across: thickness um (spacings), cover" for r in runs)
    L = ["## The disc's centre, frame by frame", "",
         f"The mean thickness of the disc within 1/{FILM_RADIUS_DIVISOR} of its radius of the axis (as above), and "
         "the share of that circle the colour field's level set covers (its grid's columns along the impact whose "
         "largest colour reaches the level): below 1 where the film between the rims has holes in it.  "
         "figures/budget-film.png plots both.", "",
         f"| t (us) | {head} |", "|---|" + "---|" * len(runs)]
    for t in merged:
        cells = []
        for r in runs:
            row = next((x for x in r["budget"]["rows"] if abs(x["t_us"] - t) <= 2), None)
            dx = r["budget"]["spacing_um"]
            cells.append("-" if row is None else f"{row['centre_thickness_um']:.3g} ({row['centre_thickness_um'] / dx:.2f}), "
                         f"{row['centre_cover']:.2f}")
        L.append(f"| {t} | " + " | ".join(cells) + " |")
    return L + [""]


def film_figure(res: dict, path: Path) -> bool:
    """The centre's thickness (um) and level-set cover against time, a line per run; False (and no file)
    for budgets made before the cover was recorded."""
    runs = [r for r in res["runs"] if "centre_cover" in r["budget"]["rows"][0]]
    if not runs:
        return False
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4))
    for k, r in enumerate(runs):
        rows, dx = r["budget"]["rows"], r["budget"]["spacing_um"]
        t = [x["t_us"] for x in rows]
        label = f"{r['ppd']:g} across (spacing {dx:.3g} um)"
        ax.plot(t, [x["centre_thickness_um"] for x in rows], "o-", ms=3, color=f"C{k}", label=label)
        ax.axhline(dx, color=f"C{k}", ls=":", lw=1)
        bx.plot(t, [x["centre_cover"] for x in rows], "o-", ms=3, color=f"C{k}", label=label)
        for axis in (ax, bx):
            axis.axvline(rows[r["budget"]["widest"]]["t_us"], color=f"C{k}", ls="--", lw=0.8)
    ax.set_yscale("log")
    ax.set_xlabel("time (us)")
    ax.set_ylabel("mean thickness of the disc's centre (um)")
    ax.set_title("dotted: one particle spacing; dashed: the widest spread", fontsize=9)
    bx.set_xlabel("time (us)")
    bx.set_ylabel("share of the centre the level set covers")
    bx.set_ylim(-0.03, 1.05)
    bx.set_title(f"centre: within 1/{FILM_RADIUS_DIVISOR} of the disc's radius of the axis", fontsize=9)
    ax.legend(fontsize=8)
    fig.suptitle(f"Head-on collision, We {res['we']:g}: the film between the rims", fontsize=10)
    fig.tight_layout()
    save_png(fig, path)
    plt.close(fig)
    return True


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--we", type=float, default=29.5)
    p.add_argument("--ppd", type=float, nargs="+", default=[16.0, 32.0])
    p.add_argument("--end-us", type=float, default=460.0)
    p.add_argument("--ranks", type=int, default=2)
    p.add_argument("--tiny", action="store_true", help="12 and 16 across to 30 us on 1 rank")
    p.add_argument("--raw-normals", action="store_true", help="the curvature from the raw normals (the preset's; "
                   "the default here is the smoothed normals of validation/collisions/smooth-normals)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", dest="overrides",
                   help="a scenario override for every run (as lammps-drops new --set), e.g. "
                   "numerics.tension_curvature=level; the runs' names carry it")
    p.add_argument("--work", type=Path, default=ROOT / "runs" / "collisions-budget")
    p.add_argument("--out", type=Path, default=HERE)
    args = p.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(levelname)s %(name)s: %(message)s")
    shown = " ".join(argv if argv is not None else sys.argv[1:])
    if args.tiny:
        args.ppd, args.end_us, args.ranks = [12.0, 16.0], 30.0, 1
    sigma = convert(WATER_SURFACE_TENSION_NPM, "surface_tension", "pg/us^2", "N/m")
    runs = []
    for ppd in args.ppd:
        sc = budget_scenario(args.we, ppd, args.end_us, not args.raw_normals, args.overrides)
        runs.append((ppd, sc, args.work / f"{sc.name}-to{args.end_us:g}us"))
    # half the finest spacing (tiny: the finest spacing, eight times fewer cells to splat)
    grid = min(sc.numerics.spacing_um for _, sc, _ in runs) / (1.0 if args.tiny else 2.0)
    res = {"argv": shown, "we": args.we, "end_us": args.end_us, "grid_um": grid, "runs": [],
           "normals": "raw" if args.raw_normals else "smoothed", "overrides": args.overrides}
    for ppd, sc, folder in runs:
        summary = run_and_analyze(sc, folder, args.ranks, figures_too=False)
        res["runs"].append({"ppd": ppd, "folder": str(folder.relative_to(ROOT)) if folder.is_relative_to(ROOT) else str(folder),
                            "scenario_hash": sc.content_hash(), "regime": summary.get("regime"),
                            "viscosity_mpas": summary["viscosity_mpas"], "budget": run_budget(folder, sigma, grid)})
    args.out.mkdir(parents=True, exist_ok=True)
    film_figure(res, args.out / "figures" / "budget-film.png")
    atomic_write_text(args.out / "BUDGET.md", report(res))
    atomic_write_text(args.out / "budget.json", json.dumps(res, indent=1, default=float) + "\n")
    log.info("wrote %s", args.out / "BUDGET.md")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
