#!/usr/bin/env python
"""Reproduce the paper: its three cases, a resolution study, sensitivities, the effective surface tension.

    python validation/paper/run.py                 # paper resolution, 1/8 and 4x, sensitivities (hours)
    python validation/paper/run.py --scales 0.125 1 # a subset of the resolution study
    python validation/paper/run.py --tiny          # minutes: checks the study runs, not its physics
    python validation/paper/run.py --reuse-recorded # run only what results.json has no record of

Regenerates REPORT.md and its figures beside this file (or in --out).  Runs live in --work
(default runs/paper-study, not in git); a run whose folder already holds a finished,
analysed run of the same scenario is not run again, so an interrupted study continues.
Each case runs with the presets' options ("ours") and with the paper's whole scheme (XSPH,
Eq. 7, and MLS re-initialisation, Eq. 6; eps' = 0.5, and 0.25 at 1 x).  With
--reuse-recorded, a run whose folder is missing takes the observation results.json recorded
for it, if the recorded scenario hash is the one it would run (runs/ is not in git; a
4 x flocculation run takes 35 min on this machine).
"""
from __future__ import annotations

import argparse
import json
import logging
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lammps_drops.io import atomic_write_text
from lammps_drops.presets import DIAMETERS_UM, PAPER_PARTICLES, paper_case, preset
from lammps_drops.rundir import read_manifest
from lammps_drops.study import NotRun, run_and_analyze
from lammps_drops.scenario import PAPER_SCHEME, Drop, Numerics, RunControl, Scenario

log = logging.getLogger("paper")
HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]


@dataclass(frozen=True)
class PaperCase:
    """What the paper reports (times converted from ms to us; speeds mm/ms = m/s)."""

    name: str
    regime: str
    contact_us: float | None
    bridge_us: float | None
    speeds_at_us: float
    interior_mps: float
    contact_mps: float
    contact_label: str


#: the paper's figure numbers: (snapshot sequence, velocity field)
PAPER_FIGURES = {"coalescence": (1, 2), "fragmentation": (3, 4), "flocculation": (5, 6)}

PAPER = {
    "coalescence": PaperCase("coalescence", "coalescence", 0.13, 0.18, 0.27, 12.0, 17.0, "contact zone"),
    "fragmentation": PaperCase("fragmentation", "fragmentation", None, None, 0.20, 27.0, 35.0, "spreading edges"),
    "flocculation": PaperCase("flocculation", "flocculation", 2.0, None, 3.2, 0.4, 0.3, "contact zone"),
}

#: one-at-a-time changes of what the paper leaves unstated, at the study's smallest scale
SENSITIVITY = {
    "gap 0.5 um": {"gap_um": 0.5}, "gap 2 um": {"gap_um": 2.0},
    "alpha 0.03": {"numerics.alpha": 0.03}, "alpha 0.3": {"numerics.alpha": 0.3},
    "Wendland kernel": {"numerics.kernel": "wendland"},
    "support 2.2 spacings": {"numerics.support_spacings": 2.2}, "support 3.0 spacings": {"numerics.support_spacings": 3.0},
    "no re-initialisation": {"numerics.reinit_every": 0}, "re-initialise every 10": {"numerics.reinit_every": 10},
    "no artificial stress": {"numerics.astress_eps": 0.0}, "no delta-SPH": {"numerics.delta": 0.0},
}


#: the schemes each case runs with: the presets' options, and the paper's XSPH + MLS at two eps'
SCHEMES = {"ours": {}, "paper": PAPER_SCHEME, "paper-eps0.25": {**PAPER_SCHEME, "numerics.xsph_eps": 0.25}}
SCHEME_LABELS = {"ours": "ours (Shepard, no XSPH)", "paper": "paper's scheme, eps' 0.5",
                 "paper-eps0.25": "paper's scheme, eps' 0.25"}
#: eps' = 0.25 beside 0.5 at the paper's resolution only
SCHEME_SCALES = {"paper-eps0.25": (1.0,)}


def case_key(name: str, scale: float, scheme: str = "ours") -> str:
    return f"{name}@{scale:g}" + ("" if scheme == "ours" else f"@{scheme}")


def case_folder(work: Path, name: str, scale: float, scheme: str = "ours") -> Path:
    return work / (f"{name}-x{scale:g}" + ("" if scheme == "ours" else f"-{scheme}"))


def case_scenario(name: str, scale: float, changes: dict | None = None) -> Scenario:
    """A paper case at ``scale`` times the paper's particle count, with optional changes."""
    changes = dict(changes or {})
    gap = changes.pop("gap_um", None)
    base = preset(name)
    if gap is not None:
        speed = base.drops[0].speed_mps
        base = paper_case(name, speed, base.run.end_time_us, base.description, gap_um=gap)
    return base.with_overrides({"numerics.particles": int(round(PAPER_PARTICLES * scale)), **changes})


def _velocity_at(folder: Path, t_us: float) -> dict:
    import h5py

    with h5py.File(folder / "results.h5") as f:
        v = f["analysis/velocity"]
        t = v["time_us"][()]
        k = int(np.argmin(np.abs(t - t_us)))
        return {"time_us": float(t[k]), "interior_mps": float(v["interior_mean_mps"][k]),
                "contact_mps": float(v["contact_mean_mps"][k]), "contact_max_mps": float(v["contact_max_mps"][k])}


def _bridge_time(folder: Path) -> float | None:
    """First time any pair's neck reaches half the smaller drop's radius (regime.NECK_RATIO)."""
    import h5py

    from lammps_drops.analysis.regime import NECK_RATIO

    radii = np.asarray(DIAMETERS_UM) / 2
    with h5py.File(folder / "results.h5") as f:
        c = f["analysis/contact"]
        t, neck, pairs = c["time_us"][()], c["neck_radius_um"][()], c["pairs"][()]
    small = np.array([min(radii[a - 1], radii[b - 1]) for a, b in pairs])
    hit = np.flatnonzero((neck >= NECK_RATIO * small).any(axis=1))
    return float(t[hit[0]]) if len(hit) else None


def observe(name: str, folder: Path, summary: dict, sc: Scenario) -> dict:
    onsets = [v for v in summary["contact_onset_us"].values() if v is not None]
    m = read_manifest(folder)
    spacing = m["spacing_um"]
    gaps = {k: g for k, g in summary["final_gap_um"].items() if g is not None}
    close = min(gaps, key=gaps.get) if gaps else None
    return {"regime": summary["regime"], "contact_us": min(onsets) if onsets else None,
            "spacing_um": spacing, "closest_pair": close,
            "gap_sp": gaps[close] / spacing if close else None,
            "penetration": summary["final_penetration"][close] if close else None,
            "bridge_us": _bridge_time(folder), "speeds": _velocity_at(folder, PAPER[name].speeds_at_us),
            "fragments": summary["fragments"], "satellites": summary["satellites"],
            "particles": summary["particles"], "wall_s": m.get("lammps_wall_s"),
            "analysis_s": m.get("analysis", {}).get("wall_s"), "ranks": m.get("ranks"), "failed": summary.get("failed"),
            "commit": (m.get("versions", {}).get("git_commit") or "")[:7], "hash": sc.content_hash()}


class Record:
    """What the results.json being replaced recorded, reusable where its scenario hash matches."""

    def __init__(self, path: Path, enabled: bool):
        self.old = json.loads(path.read_text()) if enabled and path.is_file() else {}

    def case(self, key: str, sc: Scenario) -> dict | None:
        o = (self.old.get("cases") or {}).get(key)
        if o and o.get("hash") == sc.content_hash():
            return {**o, "recorded": True}
        return None

    def sensitivity(self, label: str, name: str, sc: Scenario) -> str | None:
        h = (self.old.get("sensitivity_hashes") or {}).get(label, {}).get(name)
        return self.old["sensitivity"][label][name] if h == sc.content_hash() else None

    def tension(self, sc: Scenario) -> dict | None:
        for t in self.old.get("tension") or []:
            if t.get("hash") == sc.content_hash():
                return {**t, "recorded": True}
        return None


def resting_drop_tension(diameter_um: float, scale: float, end_us: float, work: Path, reinit: str,
                         reuse_only: bool = False) -> dict | None:
    """sigma_eff = dP R / 2 of a resting drop of the paper's model: dP the mean pressure (kPa) of
    the particles within R/2 of the centre over the second half of the run; kPa um = mN/m.

    With Shepard re-initialisation (the presets) a lattice drop at rest keeps rho0 everywhere
    and nothing moves; the paper's plain summation (Eq. 5) lowers the surface density, and the
    tension branch of the EOS then pulls the drop together: its cohesion, if any, shows there."""
    import h5py

    sc = tension_scenario(diameter_um, scale, end_us, reinit)
    folder = work / f"resting-{diameter_um:g}-{reinit}-x{scale:g}"
    try:
        summary = run_and_analyze(sc, folder, 1, reuse_only)
    except NotRun:
        return None
    with h5py.File(folder / "results.h5") as f:
        x = f["observables/x/value"][()], f["observables/y/value"][()], f["observables/z/value"][()]
        p = f["observables/p/value"][()]
    r = np.sqrt(x[0] ** 2 + x[1] ** 2 + x[2] ** 2)
    R = diameter_um / 2
    half = p.shape[0] // 2
    inner = [p[k][r[k] < R / 2].mean() for k in range(half, p.shape[0])]
    dp = None if summary.get("failed") else float(np.mean(inner))  # a collapsing drop has no Laplace pressure
    return {"diameter_um": diameter_um, "reinit": reinit, "particles": read_manifest(folder)["particles"],
            "dp_kpa": dp, "dp_spread_kpa": float(np.std(inner)), "sigma_eff_mn_per_m": None if dp is None else dp * R / 2,
            "laplace_water_kpa": 2 * 72.0 / R, "failed": summary.get("failed"), "hash": sc.content_hash()}


def tension_scenario(diameter_um: float, scale: float, end_us: float, reinit: str) -> Scenario:
    """A resting drop of the paper's model, its share of the paper's particles at ``scale``."""
    n = int(round(PAPER_PARTICLES * scale * (diameter_um**3 / sum(d**3 for d in DIAMETERS_UM))))
    return Scenario(name=f"resting-{diameter_um:g}", drops=(Drop(centre_um=(0.0, 0.0, 0.0), diameter_um=diameter_um),),
                    numerics=Numerics(particles=max(n, 200), reinit_mode=reinit, table_rho_min=0.25),
                    run=RunControl(end_time_us=end_us))


# ----------------------------------------------------------------------------- report

def _fmt(v, unit="", digits=3):
    if v is None:
        return "-"
    return f"{v:.{digits}g}{unit}"


def _agree(ours, paper, rel=0.5) -> str:
    if ours is None or paper is None:
        return "-"
    return "yes" if abs(ours - paper) <= rel * abs(paper) else "no"


def report(res: dict) -> str:
    L = ["# The paper's three cases, reproduced", "",
         f"Generated by `python validation/paper/run.py {res['args']}` at commit `{res['commit']}` on {res['date']}, "
         "on this 2-core machine; the runs were made at commit(s) "
         + ", ".join(f"`{c}`" for c in sorted({o['commit'] for o in res['cases'].values() if o and o.get('commit')}))
         + " (an interrupted study reuses finished runs); the wall time of each run is in its row (LAMMPS; "
         "runs at 1 x and above on 2 MPI ranks, smaller ones on 1).", "",
         "Times in us (the paper's ms x 1000); speeds in m/s (= mm/ms).  'Agree' for a time or a speed: "
         "within 50 % of the paper's value (the paper gives one figure per observation, read off its plots).", ""]
    for scale in res["scales"]:
        L += [f"## At {scale:g} x the paper's particle count", "",
              "| case | observation | paper | ours | agree |", "|---|---|---|---|---|"]
        for name, pc in PAPER.items():
            o = res["cases"][f"{name}@{scale:g}"]
            if o is None:
                L.append(f"| {name} | (all) | - | not run in this study (see its note) | - |")
                continue
            sp = o["speeds"]
            rows = [("regime", pc.regime, o["regime"] + (f" (run failed: {o['failed']})" if o["failed"] else ""),
                     "yes" if o["regime"] == pc.regime else "no"),
                    ("first contact (us)", _fmt(pc.contact_us), _fmt(o["contact_us"]), _agree(o["contact_us"], pc.contact_us)),
                    ("bridge: neck >= R_small/2 (us)", _fmt(pc.bridge_us), _fmt(o["bridge_us"]), _agree(o["bridge_us"], pc.bridge_us)),
                    (f"interior speed at {sp['time_us']:.3g} us", _fmt(pc.interior_mps), _fmt(sp["interior_mps"]),
                     _agree(sp["interior_mps"], pc.interior_mps)),
                    (f"{pc.contact_label} speed (mean; max)", _fmt(pc.contact_mps),
                     f"{_fmt(sp['contact_mps'])}; {_fmt(sp['contact_max_mps'])}", _agree(sp["contact_mps"], pc.contact_mps)),
                    ("closest drops at the end: gap (spacings); penetration", "-",
                     f"{o['closest_pair']}: {_fmt(o['gap_sp'])}; {_fmt(o['penetration'], digits=2)}"
                     if o.get("closest_pair") else "-", "-"),
                    ("fragments, satellites at the end", "ligaments, satellites" if name == "fragmentation" else "-",
                     f"{o['fragments']}, {o['satellites']}", "-"),
                    ("particles; LAMMPS wall time (ranks); analysis", f"{PAPER_PARTICLES}",
                     f"{o['particles']}; {_fmt(o['wall_s'], ' s')} ({o.get('ranks')}); {_fmt(o.get('analysis_s'), ' s')}",
                     "-")]
            L += [f"| {name} | {a} | {b} | {c} | {d} |" for a, b, c, d in rows]
        L.append("")
    if any(res["cases"].get(f"{n}@1") for n in PAPER):
        L += ["## Figures at the paper's resolution, beside the paper's", ""]
        for name, (snap, vel) in PAPER_FIGURES.items():
            if res["cases"].get(f"{name}@1"):
                L += [f"**{name}**: snapshots as the paper's Fig. {snap}, velocity field as its Fig. {vel}; then the "
                      "time series of the contact sections and necks, the gap between the drops, the fragments and "
                      "the energy budget.", "",
                      f"![{name} snapshots](figures/{name}/snapshots.png)", "",
                      f"![{name} velocity](figures/{name}/velocity.png)", "",
                      f"![{name} time series](figures/{name}/timeseries.png)", ""]
    L += schemes_section(res)
    L += convergence(res)
    L += discussion(res)
    if res.get("sensitivity"):
        L += [f"## Sensitivity at {res['sensitivity_scale']:g} x the paper's particle count", "",
              "One change at a time from the presets; the regime each case ends in.", "",
              "| change | " + " | ".join(PAPER) + " |", "|---|" + "---|" * len(PAPER)]
        for label, row in res["sensitivity"].items():
            L.append(f"| {label} | " + " | ".join(row[n] for n in PAPER) + " |")
        L.append("")
    if res.get("tension"):
        L += ["## Effective surface tension of the paper's model", "",
              "A resting drop; dP = mean pressure within R/2 of the centre over the second half of the run; "
              "sigma_eff = dP R / 2 (kPa um = mN/m).  Water: 72 mN/m, Laplace pressure 2 sigma / R.", "",
              "| diameter (um) | re-initialisation | particles | dP (kPa) | sigma_eff (mN/m) | water's 2 sigma/R (kPa) |",
              "|---|---|---|---|---|---|"]
        for t in res["tension"]:
            if t.get("failed"):
                dp = "- (the drop collapsed: " + t["failed"].split("sph/tabeos: ")[-1].split(" (pg")[0] + ")"
            else:
                dp = f"{t['dp_kpa']:.3g} +- {t['dp_spread_kpa']:.2g}"
            L.append(f"| {t['diameter_um']:g} | {t['reinit']} | {t['particles']} | {dp} | "
                     f"{_fmt(t['sigma_eff_mn_per_m'])} | {t['laplace_water_kpa']:.3g} |")
        L += ["", "Water's head-on collisions (Ashgriz & Poo 1990) separate reflexively above We = rho U^2 d / sigma "
              "of about 19 for equal drops; the paper's speeds give, with water's sigma:", "",
              "| V_col (m/s) | We, 10 um drop | We, 30 um drop |", "|---|---|---|"]
        for v in (0.5, 15.0, 30.0):
            L.append(f"| {v:g} | {1000 * (2 * v) ** 2 * 10e-6 / 0.072:.3g} | {1000 * (2 * v) ** 2 * 30e-6 / 0.072:.3g} |")
        L.append("")
    return "\n".join(L)


def _observations(name: str, o: dict | None) -> list[tuple[str, str, str, str]]:
    """(observation, paper's value, ours, agree) rows of one run, as in the per-scale tables."""
    pc = PAPER[name]
    if o is None:
        return []
    sp = o["speeds"]
    return [("regime", pc.regime, o["regime"] + (" (failed)" if o["failed"] else ""), "yes" if o["regime"] == pc.regime else "no"),
            ("first contact (us)", _fmt(pc.contact_us), _fmt(o["contact_us"]), _agree(o["contact_us"], pc.contact_us)),
            ("bridge (us)", _fmt(pc.bridge_us), _fmt(o["bridge_us"]), _agree(o["bridge_us"], pc.bridge_us)),
            (f"interior speed at {sp['time_us']:.3g} us", _fmt(pc.interior_mps), _fmt(sp["interior_mps"]),
             _agree(sp["interior_mps"], pc.interior_mps)),
            (f"{pc.contact_label} speed, mean", _fmt(pc.contact_mps), _fmt(sp["contact_mps"]),
             _agree(sp["contact_mps"], pc.contact_mps)),
            ("fragments, satellites", "ligaments, satellites" if name == "fragmentation" else "-",
             f"{o['fragments']}, {o['satellites']}", "-"),
            ("LAMMPS wall time (ranks)", "-", f"{_fmt(o['wall_s'], ' s')} ({o.get('ranks')})", "-")]


def schemes_section(res: dict) -> list[str]:
    """The paper's whole scheme (XSPH + MLS) beside the presets' options, scale by scale."""
    schemes = [s for s in res.get("schemes", ["ours"]) if any(
        res["cases"].get(case_key(n, sc, s)) for n in PAPER for sc in res["scales"])]
    if len(schemes) < 2:
        return []
    recorded = sorted({o["commit"] for o in res["cases"].values() if o and o.get("recorded")})
    L = ["## The paper's whole scheme beside ours", "",
         "ours: the presets' options (Shepard re-initialisation every 30 steps, no XSPH, delta-SPH 0.1, artificial "
         "stress 0.2, alpha 0.1).  The paper's scheme: the same with the XSPH correction of its Eq. 7 and the "
         "first-order MLS re-initialisation of its Eq. 6 (`--scheme paper`; eps' of Eq. 7 is twice Monaghan's "
         "epsilon, whose usual 0.5 is eps' = 1; the paper gives no value).  'agree' as above: within 50 % of "
         "the paper's figure, the same regime."
         + (f"  Cells marked * are observations recorded at commit(s) {', '.join(recorded)} and reused because "
            "the scenario's content hash is the one this study would run (--reuse-recorded).  The plugin built at "
            "8053c1a and today's give the presets' options the same state to the last bit (SHA-1 of x, v, rho, "
            "esph and f after 300 steps of a perturbed two-drop state: 10621d2d98b893bf for both, checked "
            "2026-12-15)." if recorded else ""), ""]
    tally = {}
    for scale in res["scales"]:
        cols = [s for s in schemes if any(res["cases"].get(case_key(n, scale, s)) for n in PAPER)]
        if len(cols) < 2:
            continue
        L += [f"### At {scale:g} x", "",
              "| case | observation | paper | " + " | ".join(SCHEME_LABELS[c] for c in cols) + " |",
              "|---|---|---|" + "---|" * len(cols)]
        for name in PAPER:
            per = {c: _observations(name, res["cases"].get(case_key(name, scale, c))) for c in cols}
            ref = next(rows for rows in per.values() if rows)
            for k, (label, paper_value, _, _) in enumerate(ref):
                cells = []
                for c in cols:
                    rows = per[c]
                    if not rows:
                        cells.append("not run")
                        continue
                    star = "*" if res["cases"][case_key(name, scale, c)].get("recorded") else ""
                    _, _, ours, agree = rows[k]
                    cells.append(f"{ours}{star}" + (f" ({agree})" if agree != "-" else ""))
                    if agree != "-":
                        hit, total = tally.get((c, scale), (0, 0))
                        tally[(c, scale)] = (hit + (agree == "yes"), total + 1)
                L.append(f"| {name if k == 0 else ''} | {label} | {paper_value} | " + " | ".join(cells) + " |")
        L.append("")
    if tally:
        L += ["### Which of the paper's observations each scheme reproduces", "",
              "Count of 'agree' over the regimes, contact and bridge times and the two speeds the paper gives "
              "(observations it does not give are not counted).", "",
              "| scheme | " + " | ".join(f"{s:g} x" for s in res["scales"]) + " |", "|---|" + "---|" * len(res["scales"])]
        for c in schemes:
            cells = [f"{tally[(c, s)][0]} of {tally[(c, s)][1]}" if (c, s) in tally else "-" for s in res["scales"]]
            L.append(f"| {SCHEME_LABELS[c]} | " + " | ".join(cells) + " |")
        L.append("")
        for scale in res["scales"]:
            for name, pc in PAPER.items():
                got = {c: res["cases"].get(case_key(name, scale, c)) for c in schemes}
                regimes = {c: o["regime"] for c, o in got.items() if o}
                if len(set(regimes.values())) > 1:
                    L.append(f"- {name} at {scale:g} x (the paper: {pc.regime}): "
                             + "; ".join(f"{SCHEME_LABELS[c]} -> {r}" for c, r in regimes.items()) + ".")
                elif regimes and next(iter(regimes.values())) != pc.regime:
                    L.append(f"- {name} at {scale:g} x: every scheme run gives {next(iter(regimes.values()))}, "
                             f"the paper {pc.regime}: the full scheme does not recover it at this resolution.")
        L += ["- Wall times compare only within a column, and only between rows made in one session: the cells "
              "marked * were timed in other sessions, and the paper's scheme ran at 1 x and 4 x while other "
              "work shared the 2 cores.", ""]
    return L


def convergence(res: dict) -> list[str]:
    """Each observable at each scale; 'converged' when the two finest scales agree within 10 %
    (exactly, for the regime and the counts)."""
    scales = sorted(res["scales"])
    if len(scales) < 2:
        return []
    getters = {"regime": lambda o: o["regime"], "first contact (us)": lambda o: o["contact_us"],
               "bridge (us)": lambda o: o["bridge_us"], "interior speed (m/s)": lambda o: o["speeds"]["interior_mps"],
               "contact-zone speed, mean (m/s)": lambda o: o["speeds"]["contact_mps"],
               "closest drops' gap at the end (spacings)": lambda o: o.get("gap_sp"),
               "fragments": lambda o: o["fragments"], "satellites": lambda o: o["satellites"]}
    L = ["## Resolution study: does each observable converge?", "",
         "'never': the run did not reach it.  Converged: the two finest scales that ran agree within 10 % "
         "(exactly for the regime and the counts).", "",
         "| case | observable | " + " | ".join(f"{s:g} x" for s in scales) + " | converged (two finest) |",
         "|---|---|" + "---|" * len(scales) + "---|"]
    for name in PAPER:
        for label, get in getters.items():
            runs = [res["cases"].get(f"{name}@{s:g}") for s in scales]
            vals = [None if o is None else get(o) for o in runs]
            ran = [k for k, o in enumerate(runs) if o is not None]
            if len(ran) < 2:
                verdict = "not known"
            else:
                a, b = vals[ran[-2]], vals[ran[-1]]
                pair = f" ({scales[ran[-2]]:g}, {scales[ran[-1]]:g})" if ran[-1] != len(scales) - 1 else ""
                if a is None or b is None:
                    same = a is None and b is None  # 'never' at both
                elif isinstance(b, (str, int)):
                    same = a == b
                else:
                    same = abs(b - a) <= 0.1 * max(abs(b), 1e-300)
                verdict = ("yes" if same else "no") + pair
            cells = [("not run" if o is None else "never" if v is None else v if isinstance(v, str) else _fmt(v))
                     for o, v in zip(runs, vals)]
            L.append(f"| {name} | {label} | " + " | ".join(cells) + f" | {verdict} |")
    return L + [""]


def discussion(res: dict) -> list[str]:
    """What the measured rows say, written from them: agreement, convergence, what recovers the paper."""
    L = ["## What the rows say", ""]
    scales = sorted(res["scales"])
    for name, pc in PAPER.items():
        done = [s for s in scales if res["cases"][f"{name}@{s:g}"] is not None]
        if not done:
            continue
        top = done[-1]
        o = res["cases"][f"{name}@{top:g}"]
        line = f"- **{name}** at {top:g} x: our regime is {o['regime']}"
        line += " as in the paper." if o["regime"] == pc.regime else f", the paper's is {pc.regime}."
        if res.get("sensitivity"):
            sens = res["sensitivity"]
            base = sens.get("presets as they are", {}).get(name, "?")
            moved = [f"{label} -> {row[name]}" for label, row in sens.items()
                     if label != "presets as they are" and row[name] != base and row[name] != "not run"]
            line += (f" At {res['sensitivity_scale']:g} x the presets give {base}; "
                     + (f"these changes give another regime: {'; '.join(moved)}." if moved
                        else "no single change gives another regime."))
            if o["regime"] != pc.regime:
                line += (f" No sensitivity runs were made at {top:g} x, so which setting would recover the paper's "
                         "regime there is not known.")
        coarse = [s for s in done if res["cases"][f"{name}@{s:g}"]["regime"] != pc.regime]
        if coarse and len(done) > 2 and all(res["cases"][f"{name}@{s:g}"]["regime"] == pc.regime for s in done[-2:]):
            across = ", ".join(f"{min(DIAMETERS_UM) / res['cases'][f'{name}@{s:g}']['spacing_um']:.1f} at {s:g} x"
                               for s in done)
            line += (f" The presets miss the paper's regime only at {', '.join(f'{s:g}' for s in coarse)} x, where "
                     f"the drops are least resolved (spacings across the {min(DIAMETERS_UM):g} um drop: {across}): "
                     "the difference is resolution, and the presets recover the paper's regime from the next scale up.")
        if len(done) > 1:
            vals = [res["cases"][f"{name}@{s:g}"]["speeds"]["interior_mps"] for s in done]
            regimes = [res["cases"][f"{name}@{s:g}"]["regime"] for s in done]
            line += (f" Interior speed over the scales {', '.join(f'{s:g}' for s in done)}: "
                     f"{', '.join(f'{v:.3g}' for v in vals)} m/s; regimes: {', '.join(regimes)}"
                     + ("" if len(set(regimes)) == 1 else
                        " (the same at the two finest resolutions)" if regimes[-1] == regimes[-2] else
                        " (the regime still changes with the resolution: not converged)")
                     + ".")
        L.append(line)
    floc = [(s, res["cases"].get(f"flocculation@{s:g}")) for s in scales]
    floc = [(s, o) for s, o in floc if o and o.get("gap_sp") is not None]
    if floc:
        g = [o["gap_sp"] for _, o in floc]
        L.append("- **flocculation**: at the end the closest drops are "
                 + "; ".join(f"{o['gap_sp']:.3g} spacings ({o['gap_sp'] * o['spacing_um']:.2g} um) apart with "
                             f"penetration {o['penetration']:.2g} at {s:g} x" for s, o in floc)
                 + f": a film of {min(g):.3g}-{max(g):.3g} spacings, i.e. of the kernel's making, which thins in um as the "
                 "resolution grows, with the drops flattened against it (penetration > 0: their centres are closer than "
                 "the sum of their radii).  That film sits at the 1.1-spacing contact cutoff, so whether a pair counts "
                 "as touching is settled by hundredths of a spacing; the regime rule therefore counts two flattened "
                 "drops closer than the kernel support as pressed together, a floc (lammps_drops/analysis/regime.py).")
    touching = [s for s in scales for n in PAPER if res["cases"].get(f"{n}@{s:g}")
                and res["cases"][f"{n}@{s:g}"]["contact_us"] == 0.0]
    if touching:
        L.append(f"- At the scales {', '.join(sorted({f'{s:g}' for s in touching}))} the presets' 1 um gap is within "
                 "the contact cutoff (1.1 spacings) at t = 0: the first contact reads 0.")
    for name, pc in PAPER.items():
        if pc.contact_us is None:
            continue
        v = preset(name).drops[0].speed_mps
        L.append(f"- **{name}**: our first contact is the first particle pair of two drops' bodies within 1.1 spacings; the "
                 f"paper's {pc.contact_us:g} us is when a flat circular section is seen.  Drops moving to the origin at "
                 f"{v:g} m/s close at up to {2 * v:g} m/s, so the paper's time implies an initial gap of up to "
                 f"{2 * v * pc.contact_us:.2g} um, which it does not state; ours is 1 um (the sensitivity rows vary it).")
    t = [x for x in res.get("tension", []) if x["reinit"] == "shepard"]
    if t:
        L.append("- A resting drop of the paper's model with Shepard re-initialisation stays as it was built: "
                 f"dP = {', '.join(_fmt(x['dp_kpa']) for x in t)} kPa, so sigma_eff = 0: the model has no "
                 "surface tension at rest.  With the paper's plain summation the surface density drops and the "
                 "tension branch pulls the surface in; "
                 + ("the smaller drops collapse (densities above the table) within tens of steps."
                    if any(x.get("failed") for x in res["tension"] if x["reinit"] == "sum")
                    else "it gives no steady Laplace pressure of water's size either.")
                 + "  Water's Weber numbers at the paper's speeds (table below) are 125-1500 at 15 and 30 m/s, far "
                 "above the reflexive-separation threshold of about 19: water drops of these sizes would separate or "
                 "shatter, and at 0.5 m/s (We 0.1-0.4) coalesce; the paper's regimes are its model's, not water's.")
    L.append("")
    return L


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--scales", type=float, nargs="+", default=[0.125, 1.0, 4.0],
                   help="particle counts as multiples of the paper's 26,656")
    p.add_argument("--tiny", action="store_true", help="one small scale, short runs, two sensitivities")
    p.add_argument("--no-sensitivity", action="store_true")
    p.add_argument("--no-tension", action="store_true", help="skip the resting drops")
    p.add_argument("--reuse-only", action="store_true",
                   help="run nothing: report the finished runs in --work, and mark the others 'not run'")
    p.add_argument("--ranks", type=int, default=2, help="MPI ranks of the runs at scale >= 1")
    p.add_argument("--schemes", nargs="+", choices=list(SCHEMES), default=list(SCHEMES),
                   help="ours: the presets' options; paper, paper-eps0.25: the paper's XSPH + MLS (eps' 0.25 at 1 x only)")
    p.add_argument("--reuse-recorded", action="store_true",
                   help="where a run's folder is missing, take results.json's record of the same scenario (hash)")
    p.add_argument("--work", type=Path, default=ROOT / "runs" / "paper-study")
    p.add_argument("--out", type=Path, default=HERE)
    args = p.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(levelname)s %(name)s: %(message)s")
    logging.getLogger("MDAnalysis").setLevel(logging.ERROR)
    t0 = time.perf_counter()
    scales = [0.16] if args.tiny else args.scales
    end = {"coalescence": None, "fragmentation": None, "flocculation": 0.3} if args.tiny else {}
    res = {"args": " ".join(argv if argv is not None else sys.argv[1:]), "date": time.strftime("%Y-%m-%d"),
           "commit": subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                                    cwd=HERE).stdout.strip(), "scales": scales, "cases": {}}
    args.work.mkdir(parents=True, exist_ok=True)
    record = Record(args.out / "results.json", args.reuse_recorded)
    res["schemes"] = args.schemes
    # scale by scale, the finest last: an interrupted study has the cheap comparisons first
    for scale, scheme in [(sc_, sch) for sc_ in scales for sch in args.schemes]:
        if scheme in SCHEME_SCALES and (args.tiny or scale not in SCHEME_SCALES[scheme]):  # tiny: ours, paper
            continue
        for name in PAPER:
            sc = case_scenario(name, scale, SCHEMES[scheme])
            if end.get(name):
                sc = sc.with_overrides({"run.end_time_us": end[name]})
            folder = case_folder(args.work, name, scale, scheme)
            key = case_key(name, scale, scheme)
            old = record.case(key, sc) if not (folder / "manifest.json").is_file() else None
            if old is not None:
                log.info("%s: the observation recorded at %s (same scenario hash)", key, old["commit"])
                res["cases"][key] = old
                continue
            try:
                summary = run_and_analyze(sc, folder, args.ranks if scale >= 1 else 1, args.reuse_only)
            except NotRun:
                res["cases"][key] = None
                continue
            res["cases"][key] = observe(name, folder, summary, sc)
            if scale == 1.0 and scheme == "ours":
                fig = args.out / "figures" / name
                fig.mkdir(parents=True, exist_ok=True)
                for png in (folder / "figures").glob("*.png"):
                    shutil.copy(png, fig / png.name)
    if not args.no_sensitivity:
        s_scale = min(scales)
        res["sensitivity_scale"] = s_scale
        res["sensitivity"] = {}
        res["sensitivity_hashes"] = {}
        items = list(SENSITIVITY.items())[:2] if args.tiny else SENSITIVITY.items()
        for label, change in [("presets as they are", {})] + list(items):
            row, hashes = {}, {}
            for name in PAPER:
                sc = case_scenario(name, s_scale, change)
                if end.get(name):
                    sc = sc.with_overrides({"run.end_time_us": end[name]})
                hashes[name] = sc.content_hash()
                slug = label.replace(" ", "_").replace(".", "p")
                folder = args.work / f"sens-{name}-{slug}-x{s_scale:g}"
                old = record.sensitivity(label, name, sc) if not (folder / "manifest.json").is_file() else None
                if old is not None:
                    row[name] = old
                    res["recorded_parts"] = sorted(set(res.get("recorded_parts", [])) | {"sensitivity"})
                    continue
                try:
                    summary = run_and_analyze(sc, folder, 1, args.reuse_only)
                except NotRun:
                    row[name] = "not run"
                    continue
                row[name] = summary["regime"] + (" (failed)" if summary.get("failed") else "")
            res["sensitivity"][label] = row
            res["sensitivity_hashes"][label] = hashes
    res["tension"] = []
    t_scale, t_end = (min(scales), 0.05) if args.tiny else (1.0, 0.2)
    for reinit in ([] if args.no_tension else ("shepard", "sum")):
        for d in DIAMETERS_UM:
            folder = args.work / f"resting-{d:g}-{reinit}-x{t_scale:g}"
            old = (record.tension(tension_scenario(d, t_scale, t_end, reinit))
                   if not (folder / "manifest.json").is_file() else None)
            t = old or resting_drop_tension(d, t_scale, t_end, args.work, reinit, args.reuse_only)
            if t is not None:
                res["tension"].append(t)
    if any(t.get("recorded") for t in res["tension"]):
        res["recorded_parts"] = sorted(set(res.get("recorded_parts", [])) | {"tension"})
    res["wall_s"] = time.perf_counter() - t0
    args.out.mkdir(parents=True, exist_ok=True)
    atomic_write_text(args.out / "REPORT.md", report(res))
    atomic_write_text(args.out / "results.json", json.dumps(res, indent=1, default=float) + "\n")
    log.info("wrote %s in %.0f min", args.out / "REPORT.md", res["wall_s"] / 60)
    return 0


if __name__ == "__main__":
    sys.exit(main())
