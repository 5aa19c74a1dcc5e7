#!/usr/bin/env python
"""How the surface force pulls back a free water sheet a few particles thick: Taylor-Culick
retraction with the collisions study's numerics.

    python validation/collisions/sheet.py                 # 2, 3, 4 and 6 layers at 32 across (about 1 h on 1 core)
    python validation/collisions/sheet.py --layers 2 3    # some of them (runs are reused)
    python validation/collisions/sheet.py --tiny          # a minute: checks the script, not the physics

Why: at 32 particles across, the head-on collision's disc (We 29.5, validation/collisions/BUDGET.md)
is about 3.7 spacings thick at its centre at the widest spread and thins to 1.1 spacings (10 um) while
it pulls back, and there the surface force returns 0.75 of the surface energy the disc gives up.  A
sheet that thin is narrower than the kernel's support (3.5 spacings), and the force on it is not
known to pull as a sheet's edge must.  This study measures it on the classic
case.  A flat sheet of thickness e, at rest, with a free edge, retracts: the edge gathers the
sheet's liquid into a rim pulled by the two faces' tension 2 sigma per unit length, and the rim
moves at Culick's speed V = sqrt(2 sigma / (rho e)) (Taylor 1959, Culick 1960), a momentum balance:
the rim's translation takes half the surface energy it frees, and the rest is lost to the inelastic
gathering (heat, and at a low viscosity the capillary waves ahead of the rim and its own oscillation,
which are kinetic energy too).

Each run is a circular sheet (radius R0 = 250 um, n square-lattice layers of the collisions study's
spacing at --ppd across the 300 um drop, jittered by 2 % of a spacing) with every option of the
collisions study's head-on point (validation/collisions/run.py's scenario, as budget.py makes it:
Wendland kernel, support 3.5 spacings, Tait water with the collision's reduced sound speed, the CSF
of the water presets with smoothed normals, particle shifting, the tension limit), run by the
reference solver (lammps_drops.reference, which agrees with the plugin to round-off on every one of
these terms: tests/test_reference.py, tests/test_tension.py), since the scenarios describe drops,
not sheets.  A circular rim is not a straight one: it gathers the liquid of a shrinking circle and
its own tube's tension pulls it inward too, so the comparison is with the momentum balance of that
rim, d(M V)/dt = 2 sigma 2 pi R + 2 pi^2 sigma a (M the liquid gathered, a the radius of the torus
tube that holds it), integrated from rest; its speed is Culick's while the rim is small against R.

Regenerates SHEET.md, sheet.json and figures/sheet.png beside this file (or in --out); each run's
series is kept in --work (default runs/collisions-sheet, not in git) and reused.
"""
from __future__ import annotations

import argparse
import json
import logging
import math
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(HERE))

from lammps_drops.io import atomic_write_text  # noqa: E402
from lammps_drops.reference import PairList, PairOptions, Solver, State, make_kernel, tension  # noqa: E402

import budget  # noqa: E402  (validation/collisions/budget.py: the study's head-on point)

log = logging.getLogger("collisions.sheet")
#: the sheet's radius at the start (um)
SHEET_RADIUS_UM = 250.0
#: the lattice's jitter, in spacings (a perfect lattice's faces are flatter than any flow leaves them)
JITTER_SPACINGS = 0.02
#: the rim's edge: this percentile of the particles' distances from the axis
EDGE_PERCENTILE = 99.5
#: the speed is fitted over the run's second half (the rim formed, still far from the axis)
FIT_FROM = 0.5
#: the flat sheets whose share of the surface energy the report tabulates (layers)
FLAT_LAYERS = (1, 2, 3, 4, 5, 6, 8)
#: the collision whose numerics the sheets take (budget.py's head-on point: We, its run's end in us)
COLLISION_WE, COLLISION_END_US = 29.5, 460.0


def collision_scenario(ppd: float, overrides: list[str] = ()):
    """The collisions study's head-on point at ``ppd`` across (budget.budget_scenario), whose numerics,
    EOS and time step every sheet takes."""
    return budget.budget_scenario(COLLISION_WE, ppd, COLLISION_END_US, overrides=overrides)


def sheet_state(layers: int, spacing_um: float, rho0: float, radius_um: float = SHEET_RADIUS_UM,
                seed: int = 1) -> State:
    """A circular sheet ``layers`` square-lattice layers thick in the x-y plane, at rest."""
    g = np.arange(-radius_um, radius_um + 0.5 * spacing_um, spacing_um)
    gx, gy = np.meshgrid(g, g, indexing="ij")
    inside = np.hypot(gx, gy) <= radius_um
    plane = np.c_[gx[inside], gy[inside]]
    x = np.vstack([np.c_[plane, np.full(len(plane), (k - (layers - 1) / 2) * spacing_um)] for k in range(layers)])
    x += np.random.default_rng(seed).uniform(-JITTER_SPACINGS, JITTER_SPACINGS, x.shape) * spacing_um
    n = len(x)
    return State(x=x, v=np.zeros_like(x), rho=np.full(n, rho0), esph=np.zeros(n), mass=np.full(n, rho0 * spacing_um**3),
                 mol=np.ones(n, dtype=np.int64), ids=np.arange(1, n + 1))


def _flat_sheet_csf(layers: int, ppd: float, radius_um: float, overrides: list[str]):
    """A flat sheet at rest (sheet_state) with the collision's numerics, and its CSF (reference solver)."""
    sc = collision_scenario(ppd, overrides)
    opt, dx = PairOptions.from_scenario(sc), sc.numerics.spacing_um
    state = sheet_state(layers, dx, sc.eos().rho0, radius_um)
    pairs = PairList(opt.support_um, 0.0)
    pairs.build(state.x)
    force, _, diag = tension.csf_at(state.x, state.rho, state.mass, pairs, make_kernel(opt.kernel), opt.support_um,
                                    opt.tension, model=opt.tension_model, conserve=opt.tension_conserve,
                                    surface_curvature=opt.tension_surface, own_side=opt.tension_own_side,
                                    sheet_faces=opt.tension_sheet_faces, smooth_normals=opt.tension_smooth_normals)
    return state, opt, dx, force, diag


def edge_pull(layers: int, ppd: float, radius_um: float = SHEET_RADIUS_UM, overrides: list[str] = ()) -> dict:
    """The surface force's pull on a flat sheet's cut edge at rest: minus its radial sum over the particles
    within three supports of the edge, per unit of the edge's length, over 2 sigma (what the two faces
    pull with), and the continuum's, 1 + pi e / (4 R): a circular edge, half the sheet thick in
    radius, is a torus whose own tension adds pi sigma (e/2) / R per length."""
    state, opt, dx, force, _ = _flat_sheet_csf(layers, ppd, radius_um, overrides)
    r = np.hypot(state.x[:, 0], state.x[:, 1])
    radial = np.einsum("ij,ij->i", force[:, :2], state.x[:, :2] / r[:, None])
    near = r > radius_um - 3 * opt.support_um
    e = layers * dx
    return {"pull": float(-radial[near].sum() / (2 * math.pi * radius_um) / (2 * opt.tension)),
            "continuum": 1.0 + math.pi * e / (4 * radius_um)}


def flat_sheet_share(layers: int, ppd: float, radius_um: float = 150.0, overrides: list[str] = ()) -> float:
    """The surface force's own area of a flat sheet at rest, lambda sum_i V_i |n_i| over the particles more
    than a support and a spacing from its edge, per unit of the two faces they cover: 1 where the
    force holds a sheet's surface energy in full (a thick sheet), less where the sheet is thinner
    than the kernel and its colour never reaches the liquid's (its tension is then that share of sigma)."""
    state, opt, dx, _, diag = _flat_sheet_csf(layers, ppd, radius_um, overrides)
    inner_um = radius_um - opt.support_um - dx
    inner = np.hypot(state.x[:, 0], state.x[:, 1]) < inner_um
    vol = state.mass / state.rho
    area = tension.FREE_SURFACE_FACTOR * np.sum(vol[inner] * np.linalg.norm(diag["normal"][inner], axis=1))
    return float(area / (2 * math.pi * inner_um**2))


def rim_model(thickness_um: float, rho0: float, sigma: float, radius_um: float, t_us: np.ndarray,
              edge_um: float) -> dict:
    """The circular rim's momentum balance from rest (module docstring): its centre R(t) (um), the
    outer edge R + a (um) and its speed (m/s) at the times ``t_us``; the rim starts as the sheet's
    outer ``edge_um`` of liquid."""
    def rhs(R, P):
        M = rho0 * thickness_um * math.pi * (radius_um**2 - R**2 + 2 * radius_um * edge_um)
        a = math.sqrt(M / (2 * math.pi**2 * rho0 * R))
        return -P / M, 4 * math.pi * sigma * R + 2 * math.pi**2 * sigma * a, a

    dt = float(t_us[-1]) / 20000  # the integration runs from rest at t = 0
    R, P, t, out = radius_um - edge_um, 0.0, 0.0, []
    for want in t_us:
        while t < want - 1e-12:  # RK2 (midpoint), steps of a twenty-thousandth of the last time asked for
            h = min(dt, want - t)
            dR1, dP1, _ = rhs(R, P)
            dR2, dP2, _ = rhs(R + 0.5 * h * dR1, P + 0.5 * h * dP1)
            R, P, t = R + h * dR2, P + h * dP2, t + h
        dR, _, a = rhs(R, P)
        out.append((R, R + a, -dR))
    arr = np.array(out)
    return {"centre_um": arr[:, 0], "edge_um": arr[:, 1], "speed_mps": arr[:, 2]}


def run_sheet(layers: int, ppd: float, end_us: float, work: Path, radius_um: float = SHEET_RADIUS_UM,
              every_us: float = 1.0, overrides: list[str] = ()) -> dict:
    """One sheet's series (reused from ``work`` when there): the edge's radius, KE, IE and the CSF's
    surface energy sigma A at every ``every_us``; ``overrides`` (--set KEY=VALUE words) change the
    collision's numerics (the run's name carries the scenario's hash)."""
    sc = collision_scenario(ppd, overrides)
    num = sc.numerics
    name = f"sheet-n{layers}-ppd{ppd:g}-r{radius_um:g}-to{end_us:g}us-{sc.content_hash()[:10]}"
    path = work / f"{name}.json"
    if path.is_file():
        log.info("%s: reused", name)
        return json.loads(path.read_text())
    eos, opt, dt = sc.eos(), PairOptions.from_scenario(sc), sc.timestep().dt_us
    state = sheet_state(layers, num.spacing_um, eos.rho0, radius_um)
    solver = Solver(state, opt, eos, dt, skin_um=num.skin_spacings * num.spacing_um)
    rows, wall = [], time.time()

    def record(s):
        r = np.hypot(s.x[:, 0], s.x[:, 1])
        rows.append({"t_us": s.step * dt, "edge_um": float(np.percentile(r, EDGE_PERCENTILE)),
                     "ke": s.kinetic_energy(), "ie": s.internal_energy(), "sigma_a": float(solver.rates.pair_energy),
                     "max_speed_mps": float(np.sqrt(np.einsum("ij,ij->i", s.v, s.v).max()))})
        log.info("%s: %.1f us, edge %.1f um, KE %.4g (%.0f s)", name, rows[-1]["t_us"], rows[-1]["edge_um"],
                 rows[-1]["ke"], time.time() - wall)

    solver.run(int(round(end_us / dt)), callback=record, every=max(1, int(round(every_us / dt))))
    out = {"name": name, "layers": layers, "ppd": ppd, "spacing_um": num.spacing_um, "radius_um": radius_um,
           "thickness_um": layers * num.spacing_um, "particles": len(state), "dt_us": dt, "rho0": eos.rho0,
           "sigma": sc.material.surface_tension, "support_um": num.support_um, "wall_s": time.time() - wall,
           "rows": rows}
    work.mkdir(parents=True, exist_ok=True)
    atomic_write_text(path, json.dumps(out) + "\n")
    return out


def measure(run: dict) -> dict:
    """The edge's speed over the run's second half against Culick's and the circular rim's, and the
    kinetic energy's share of the surface energy the faces gave up (Culick: 1/2)."""
    t = np.array([r["t_us"] for r in run["rows"]])
    edge = np.array([r["edge_um"] for r in run["rows"]])
    e, rho0, sigma, R0 = run["thickness_um"], run["rho0"], run["sigma"], run["radius_um"]
    culick = math.sqrt(2 * sigma / (rho0 * e))
    model = rim_model(e, rho0, sigma, R0, t, 0.5 * e)
    late = t >= FIT_FROM * t[-1]
    speed = -np.polyfit(t[late], edge[late], 1)[0]
    model_speed = -np.polyfit(t[late], model["edge_um"][late], 1)[0]
    freed = 2 * sigma * math.pi * (edge[0] ** 2 - edge[-1] ** 2)  # two faces of the ring the edge has left
    last = run["rows"][-1]
    return {"layers": run["layers"], "thickness_um": e, "thickness_over_support": e / run["support_um"],
            "particles": run["particles"], "culick_mps": culick, "speed_mps": float(speed),
            "model_speed_mps": float(model_speed), "speed_over_model": float(speed / model_speed),
            "ke_over_freed": float(last["ke"] / freed) if freed > 0 else None,
            "csf_energy_drop_over_freed": float((run["rows"][0]["sigma_a"] - last["sigma_a"]) / freed) if freed > 0 else None,
            # what the scheme made of energy, KE + IE + sigma A against its start (0 for a force that conserves it)
            "energy_gain_over_freed": float((last["ke"] + last["ie"] + last["sigma_a"] - run["rows"][0]["sigma_a"]) / freed)
            if freed > 0 else None,
            "max_speed_mps": max(r["max_speed_mps"] for r in run["rows"]), "wall_s": run["wall_s"],
            "window_us": [float(t[late][0]), float(t[-1])], "t_us": t.tolist(), "edge_um": edge.tolist(),
            "model_edge_um": model["edge_um"].tolist()}


def figure(results: list[dict], out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for k, m in enumerate(results):
        c = f"C{k}"
        ax.plot(m["t_us"], np.array(m["edge_um"]), color=c, label=f"{m['layers']} layers ({m['thickness_um']:.3g} um)")
        ax.plot(m["t_us"], np.array(m["model_edge_um"]), color=c, ls="--")
    ax.set_xlabel("time (us)")
    ax.set_ylabel("sheet edge: distance from the axis (um)")
    ax.set_title("A free water sheet pulls back: SPH (solid) and the rim's momentum balance (dashed)", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    out.mkdir(parents=True, exist_ok=True)
    fig.savefig(out / "sheet.png", dpi=110)
    plt.close(fig)


def report(res: dict) -> str:
    L = ["# A free water sheet pulling back: the surface force on sheets a few particles thick", "",
         f"Generated by `python validation/collisions/sheet.py{' ' + res['argv'] if res['argv'] else ''}`; the "
         "script's docstring says why and how.  The collisions study's numerics at "
         f"{res['ppd']:g} particles across the 300 um drop (spacing {res['spacing_um']:.4g} um, support "
         f"{res['support_um']:.4g} um); a circular sheet {res['radius_um']:g} um in radius, at rest, {res['end_us']:g} us.  "
         "Speeds are the edge's (the "
         f"{EDGE_PERCENTILE:g}th percentile of the distances from the axis), fitted over the run's second half; the "
         "model is the circular rim's momentum balance from rest (Culick's speed while the rim is small).  'KE / "
         "freed' is the kinetic energy over the surface energy of the two faces the edge has left (Culick's "
         "rim's translation: 1/2; waves and the rim's oscillation add to it); 'CSF energy drop / freed' the same for the surface force's own energy, sigma A "
         "(A = 2 sum_i V_i |n_i|), and 'energy made / freed' the change of KE + IE + sigma A (0 for a force that "
         "conserves its own energy)." + (f"  Overrides: {', '.join(res['overrides'])}." if res.get("overrides") else ""), "",
         "| layers | thickness (um; / support) | particles | Culick speed (m/s) | edge speed (m/s) | model's (m/s) | "
         "edge / model | KE / freed | CSF energy drop / freed | energy made / freed | largest speed (m/s) | wall |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for m in res["results"]:
        L.append(f"| {m['layers']} | {m['thickness_um']:.3g}; {m['thickness_over_support']:.2f} | {m['particles']} | "
                 f"{m['culick_mps']:.3f} | {m['speed_mps']:.3f} | {m['model_speed_mps']:.3f} | {m['speed_over_model']:.2f} | "
                 f"{m['ke_over_freed']:.2f} | {m['csf_energy_drop_over_freed']:.2f} | {m['energy_gain_over_freed']:+.2f} | "
                 f"{m['max_speed_mps']:.2f} | "
                 f"{m['wall_s']:.0f} s |")
    L += ["", "![sheet edges](figures/sheet.png)", "",
          "The surface force's own area of a flat sheet at rest (lambda sum_i V_i |n_i| away from the edge, the "
          "area its energy sigma A counts) per unit of the sheet's two faces, by the sheet's thickness: the share "
          "of sigma that the force's sheet carries, and the Culick speed that tension gives, as a share of the "
          "true one (its square root); and the force's pull on the cut edge of such a sheet "
          f"{res['radius_um']:g} um in radius (minus its radial sum within three supports of the edge, per length), over "
          "2 sigma, beside the continuum's (the two faces' 2 sigma and the circular edge's own hoop tension).", "",
          "| layers | thickness (um; / support) | area / two faces | Culick speed with it / true | edge pull / 2 sigma "
          "| continuum's |", "|---|---|---|---|---|---|"]
    for n, share, pull in res["flat"]:
        e = n * res["spacing_um"]
        L.append(f"| {n} | {e:.3g}; {e / res['support_um']:.2f} | {share:.3f} | {math.sqrt(max(share, 0.0)):.2f} | "
                 f"{pull['pull']:.2f} | {pull['continuum']:.2f} |")
    L.append("")
    return "\n".join(L) + "\n"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--layers", type=int, nargs="+", default=[2, 3, 4, 6])
    p.add_argument("--ppd", type=float, default=32.0, help="particles across the collision's 300 um drop (its spacing)")
    p.add_argument("--end-us", type=float, default=60.0)
    p.add_argument("--radius-um", type=float, default=SHEET_RADIUS_UM)
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", dest="overrides",
                   help="a scenario override of the collision's numerics for every sheet, e.g. numerics.shifting=0")
    p.add_argument("--tiny", action="store_true", help="2 layers, a 60 um sheet at 16 across, 4 us")
    p.add_argument("--work", type=Path, default=ROOT / "runs" / "collisions-sheet")
    p.add_argument("--out", type=Path, default=HERE)
    a = p.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(name)s: %(message)s")
    if a.tiny:
        a.layers, a.ppd, a.end_us, a.radius_um = [2], 16.0, 4.0, 60.0
    bad = [n for n in a.layers if n < 1]
    if bad or not (a.end_us > 0 and a.radius_um > 0 and a.ppd > 0):
        p.error(f"--layers must be >= 1 (got {bad}); --end-us, --radius-um and --ppd > 0")
    results = [measure(run_sheet(n, a.ppd, a.end_us, a.work, a.radius_um, overrides=a.overrides)) for n in a.layers]
    sc = collision_scenario(a.ppd, a.overrides)
    res = {"argv": " ".join(argv if argv is not None else sys.argv[1:]), "ppd": a.ppd, "end_us": a.end_us,
           "radius_um": a.radius_um, "spacing_um": sc.numerics.spacing_um, "support_um": sc.numerics.support_um,
           "overrides": a.overrides, "results": results,
           "flat": [(n, flat_sheet_share(n, a.ppd, overrides=a.overrides),
                     edge_pull(n, a.ppd, a.radius_um, overrides=a.overrides)) for n in FLAT_LAYERS]}
    a.out.mkdir(parents=True, exist_ok=True)
    figure(results, a.out / "figures")
    atomic_write_text(a.out / "sheet.json", json.dumps(res, indent=1) + "\n")
    atomic_write_text(a.out / "SHEET.md", report(res))
    log.info("wrote %s", a.out / "SHEET.md")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
