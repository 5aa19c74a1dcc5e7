#!/usr/bin/env python
"""Binary water-drop collisions against experiments: the head-on reflexive-separation threshold
and the off-centre stretching-separation boundary.

    python validation/collisions/run.py --ppd 16         # Delta 1 and 0.5, 16 particles across the smaller drop
    python validation/collisions/run.py --ppd 32 48      # the issue's resolutions (hours on 2 cores)
    python validation/collisions/run.py --tiny           # minutes: checks the study runs, not its physics
    python validation/collisions/run.py --ppd 32 --oh water --alpha 0.01   # at water's Oh, numerical viscosity counted
    python validation/collisions/run.py --parts offcentre --offcentre-we 40   # one stretching boundary
    python validation/collisions/run.py --ppd 16 --check-ppd 24   # each bracket's ends again at 24 across
    python validation/collisions/run.py --parts offcentre --offcentre-capillary-times 3 6   # off centre, twice as long too
    python validation/collisions/run.py --ppd 16 --smooth-normals --out validation/collisions/smooth-normals
                                                          # the same study, the curvature from smoothed normals

For each size ratio Delta = d_s/d_l the study brackets the Weber number We = rho U^2 d_s / sigma
at which a head-on collision of two water drops stops coalescing and separates, by bisection
(geometric, in We) from a bracket around Ashgriz & Poo's (1990) criterion (moved a factor
BRACKET_FACTOR past an end where both ends fall on one side, --moves), and sets the bracket
beside that criterion.  The drops are the `binary` preset's: 300 um (the experiments' sizes),
water's viscosity and surface tension, artificial viscosity 0.02, particle shifting, relaxed
packings and a sheet's faces their own curvature (presets.WATER_NUMERICS), the liquid's tension
limited to the impact's dynamic pressure (numerics.pressure_floor_kpa 'auto'); every
run's effective Ohnesorge number (the artificial viscosity included) is in the tables, beside
water's.  The outcome of a run is issue 18's rule (lammps_drops.analysis.regime.classify_binary)
at its end, three capillary times sqrt(rho d_l^3 / sigma) of the larger drop after the start (for
equal drops either's; at Delta 0.5 the larger drop's is 2.8 times the smaller's).

Off centre, for equal drops at We 20, 40 and 80 (--offcentre-we), it brackets the impact parameter
B above which the drops separate by stretching, by bisection in B around Ashgriz & Poo's
stretching boundary (a first bracket whose ends both separate, or neither, moved past that end,
--moves), and draws every equal-drop run on a regime map over (We, B) with that
boundary.  Off centre the merged drop can turn and split after three capillary times: with
--offcentre-capillary-times each boundary is bisected again with runs that long (a point's
longer run continues its finished preset-length run from the last restart file,
lammps_drops.engine.extend), the points' outcomes at each length set side by side, and the map
drawn from the longest.  --parts picks head-on, off-centre or both (default).

Regenerates REPORT.md, results.json and figures/ beside this file (or in --out).  Runs live in
--work (default runs/collisions-study, not in git) and are reused, so an interrupted study
continues where it stopped; with --reuse-recorded a run whose folder is missing is the row the
results.json being replaced recorded for it, where the recorded scenario hash is the one this code
gives that point (a fresh clone keeps the study's hours of runs).
"""
from __future__ import annotations

import argparse
import functools
import json
import logging
import math
import shutil
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

from lammps_drops.analysis.regime import PASS_RADII
from lammps_drops.experiments import (ashgriz_poo_reflexive_b, ashgriz_poo_reflexive_we, ashgriz_poo_stretching_b,
                                      ashgriz_poo_stretching_we)
from lammps_drops.io import atomic_write_text, read_thermo_csv
from lammps_drops.eos import make_eos
from lammps_drops.errors import ScenarioError
from lammps_drops.presets import (BINARY_ALPHA, BINARY_CAPILLARY_TIMES, BINARY_DIAMETER_UM, WATER_SURFACE_TENSION_NPM,
                                 WATER_VISCOSITY_MPAS, binary)
from lammps_drops.rundir import read_manifest
from lammps_drops.scenario import capillary_time_us
from lammps_drops.study import NotRun, finished_run, run_and_analyze
from lammps_drops.units import convert

log = logging.getLogger("collisions")
HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]

RATIOS = (1.0, 0.5)
#: the first bracket: the experimental threshold divided and multiplied by this
BRACKET_FACTOR = 2.5
SEPARATED = ("reflexive separation", "stretching separation", "disintegration")
#: off centre: the Weber numbers of the stretching boundary (issue 18's), equal drops
OFFCENTRE_WE = (20.0, 40.0, 80.0)
#: the first bracket in B: Ashgriz & Poo's B_c -/+ this, within [B_MIN, B_MAX]
B_BRACKET, B_MIN, B_MAX = 0.2, 0.05, 0.9
#: the most steps a resolution check (check_resolution) walks beyond a bracket end that changed sides
MAX_WALK = 4
PARTS = ("headon", "offcentre")
#: the longest off-centre run the study accepts, in capillary times (--offcentre-capillary-times)
MAX_CAPILLARY_TIMES = 20.0
#: the Mach guard of the study's runs (numerics.mach_limit, 0.3 by default): head on at 32 across the
#: retracting disc's liquid meets at the centre (We 29.5: 2.8 U there at 367 us, the densest 1.11 rho0) and
#: throws one particle out at 3.75 U, Mach 0.33, which flies on alone: the default's stop would call that
#: a failed run.  A check, not a change to the run: out of the scenario hash, so every row made under 0.3
#: stands.  Each row's table gives the largest Mach in its dumps; a run that went past 0.3 only between two
#: dumps does not show it there (thermo has no Mach column).
MACH_LIMIT = 0.5


def _times(t: dict) -> float:
    """How long an off-centre bisection's runs last, in capillary times (recorded before
    --offcentre-capillary-times existed: the preset's)."""
    return t.get("capillary_times", BINARY_CAPILLARY_TIMES)


def _final_offcentre(res: dict) -> list[dict]:
    """The off-centre bisections of the longest runs (--offcentre-capillary-times): the regime map's
    (the resolution checks take every length); results recorded before the option existed are the
    preset's length."""
    off = res.get("offcentre", [])
    longest = max((_times(t) for t in off), default=None)
    return [t for t in off if _times(t) == longest]


def water_oh(ratio: float) -> float:
    """Water's Ohnesorge number mu / sqrt(rho sigma d_s) at the smaller drop of the binary preset's pair."""
    ds = ratio * BINARY_DIAMETER_UM
    return WATER_VISCOSITY_MPAS / math.sqrt(make_eos("tait").rho0 * convert(WATER_SURFACE_TENSION_NPM, "surface_tension", "pg/us^2", frm="N/m") * ds)


def scenario(we: float, ratio: float, ppd: float, end_capillary_times: float | None = None,
             oh: str | float | None = None, alpha: float | None = None, b: float = 0.0,
             smooth_normals: bool = False, shift_sheet: bool = False):
    """The binary preset's run at ``we`` and impact parameter ``b`` (0: head on); ``oh``: None
    (water's viscosity, the artificial one on top), "water" (the effective Oh water's own, the
    artificial viscosity counted in it) or a number (collision.oh); ``alpha``: the artificial
    viscosity (None: the preset's); ``end_capillary_times``: how long the run lasts, in capillary
    times of the larger drop, as the preset's (None: the preset's, BINARY_CAPILLARY_TIMES);
    ``smooth_normals``: the CSF curvature from smoothed normals (numerics.tension_smooth_normals,
    off in the preset); ``shift_sheet``: the particle shift kept out of the directions across a film
    (numerics.shift_sheet_normal, off in the preset).  The run's name carries each of these where it
    is set ("-sn" and "-ss" for the last two), so that runs of other settings are kept beside each other."""
    tag = ""
    over = {"numerics.mach_limit": MACH_LIMIT}
    if oh is not None:
        over["collision.oh"] = water_oh(ratio) if oh == "water" else float(oh)
        tag += f"-oh{over['collision.oh']:.3g}"
    if alpha is not None:
        over["numerics.alpha"] = float(alpha)
        tag += f"-a{alpha:g}"
    if smooth_normals:
        over["numerics.tension_smooth_normals"] = True
        tag += "-sn"
    if shift_sheet:
        over["numerics.shift_sheet_normal"] = True
        tag += "-ss"
    if end_capillary_times is not None:
        tag += f"-t{end_capillary_times:g}"
    kind = "headon" if b == 0 else "offc"
    where = "" if b == 0 else f"-b{b:.4g}"
    name = f"{kind}-r{ratio:g}-we{we:.4g}{where}-ppd{ppd:g}{tag}"
    sc = binary(we=we, b=b, ratio=ratio, particles_across=ppd, name=name)
    sc = sc.with_overrides(over)
    if end_capillary_times is not None:
        t_cap = capillary_time_us(sc.material.surface_tension_npm, sc.eos().rho0, sc.collision.diameter_large_um)
        over = {"run.end_time_us": end_capillary_times * t_cap}
        if end_capillary_times > BINARY_CAPILLARY_TIMES:
            # a longer run dumps as often as the preset's: up to the preset's end it is that run, which it can extend
            over.update({"run.dump_interval_us": sc.run.dump_interval_us, "run.thermo_interval_us": sc.run.thermo_interval_us})
        sc = sc.with_overrides(over)
    return sc


#: the widest deformation: the first minimum of the kinetic energy below this fraction of its largest so far
KE_DIP = 0.8


def heat_budget(folder: Path, summary: dict) -> dict:
    """How much of the energy a collision can spend the run has turned into heat by the drops'
    widest deformation, from thermo.csv: ``heat_frac`` is the internal energy then over the energy
    available, the kinetic energy at the start (the centre of mass at rest) plus the surface
    energy sigma A the drops give up when they merge into one sphere of their volume (sigma A at the
    start, thermo PotEng, times that sphere's area over the drops'); the widest deformation is the
    first minimum of the kinetic energy below KE_DIP of its largest value so far (thermo every 18 us
    at 16 across).  ``lamb_frac``: a yardstick, the share of an oscillation's energy that the
    merged drop's l = 2 mode loses over the same time at Lamb's rate 5 nu / R^2 with the run's
    effective viscosity (physical and artificial), 1 - exp(-10 nu t / R^2): what a viscosity of
    that size makes of an oscillation of the merged drop; a collision shears harder than that mode.
    None where the kinetic energy never dips."""
    rows = read_thermo_csv(folder / "thermo.csv")
    ke = [r["KinEng"] for r in rows]
    widest, largest = None, ke[0]
    for i in range(1, len(rows) - 1):
        if ke[i] < KE_DIP * largest and ke[i] <= ke[i + 1] and ke[i] < ke[i - 1]:
            widest = rows[i]
            break
        largest = max(largest, ke[i])
    if widest is None:
        return {"heat_frac": None, "lamb_frac": None, "t_widest_us": None}
    col = summary["collision"]
    d_l = col["diameter_large_um"]
    d_s = col["ratio"] * d_l
    merged = (d_l**3 + d_s**3) ** (2.0 / 3.0) / (d_l**2 + d_s**2)    # the merged sphere's area over the drops'
    available = rows[0]["KinEng"] + rows[0]["PotEng"] * (1.0 - merged)
    nu_um2_per_us = summary["viscosity_mpas"]["effective"] / make_eos("tait").rho0    # mPa s / (pg/um^3)
    r_merged = 0.5 * (d_l**3 + d_s**3) ** (1.0 / 3.0)
    t = widest["Time"]
    return {"heat_frac": widest["c_ie"] / available, "t_widest_us": t,
            "lamb_frac": 1.0 - math.exp(-10.0 * nu_um2_per_us * t / r_merged**2)}


def one_run(we: float, ratio: float, ppd: float, work: Path, ranks: int, reuse_only: bool,
            end_capillary_times: float | None, oh=None, alpha=None, b: float = 0.0,
            recorded: dict | None = None, smooth_normals: bool = False, shift_sheet: bool = False) -> dict | None:
    """The table row of one run (made, or reused from ``work``); None where --reuse-only finds it
    not run.  ``recorded`` (:func:`read_record`): rows of an earlier report by scenario hash; a
    run with no finished folder in ``work`` whose scenario hash is one of them is that row,
    marked ``recorded``, instead of being run again.  ``smooth_normals``, ``shift_sheet``: as
    :func:`scenario`'s (main() binds them for the whole study, as it binds ``recorded``)."""
    sc = scenario(we, ratio, ppd, end_capillary_times, oh, alpha, b, smooth_normals, shift_sheet)
    folder = work / sc.name
    row = (recorded or {}).get(sc.content_hash())
    if row is not None and finished_run(sc, folder) is None:
        log.info("%s: taken from the record (run at commit %s; its folder is not in %s)", sc.name, row["commit"], work)
        return dict(row, recorded=True)
    # a longer run continues the preset's (the same point to BINARY_CAPILLARY_TIMES) where that one has finished
    shorter = (work / scenario(we, ratio, ppd, None, oh, alpha, b, smooth_normals, shift_sheet).name
               if end_capillary_times is not None and end_capillary_times > BINARY_CAPILLARY_TIMES else None)
    try:
        s = run_and_analyze(sc, folder, ranks, reuse_only, extend_from=shorter)
    except NotRun:
        return None
    m = read_manifest(folder)
    failed = s.get("failed")
    outcome = "failed" if failed else s["regime"]
    return {"we": we, "b": b, "ratio": ratio, "ppd": ppd, "outcome": outcome, "failed": failed,
            "separated": None if failed else outcome in SEPARATED,
            "u_rel_mps": s["collision"]["relative_speed_mps"] if s.get("collision") else None,
            "largest_pass_radii": (s.get("collision") or {}).get("largest_pass_radii"),
            "fragments": s["fragments"], "satellites": s["satellites"], "mach_max": s["mach_max"],
            "oh_physical": (s.get("ohnesorge") or {}).get("physical"),
            "oh_effective": (s.get("ohnesorge") or {}).get("effective"),
            **heat_budget(folder, s),
            "particles": s["particles"], "t_end_us": s["t_end_us"], "wall_s": _wall_s(m),
            # a resumed run's manifest times its last segment only (an interrupted one records none)
            "wall_segments": 1 + len(m.get("resumed_from_steps") or []),
            "commit": (m.get("versions", {}).get("git_commit") or "")[:7], "folder": str(folder),
            "extended_from": Path(m["extended_from"]["folder"]).name if m.get("extended_from") else None,
            "hash": m.get("scenario_hash"), "recorded": False}


def _wall_s(m: dict) -> float | None:
    """A run's LAMMPS wall time (s) from its manifest ``m``: for a run that continued a shorter one
    (engine.extend), that run's time included, as the extension recorded it or, where it did not,
    as the shorter run's folder has it."""
    wall = m.get("lammps_wall_s")
    src = m.get("extended_from")
    if wall is None or not src:
        return wall
    before = src.get("lammps_wall_s")
    if before is None:
        before = read_manifest(Path(src["folder"])).get("lammps_wall_s")
    return None if before is None else wall + before


def read_record(path: Path) -> dict[str, dict]:
    """The rows of an earlier results.json (``path``) by their scenario's content hash (``hash``):
    every run of its head-on, off-centre and resolution-check tables that carries one.  A run's
    hash is what the scenario it ran was (lammps_drops.scenario.Scenario.content_hash), so a row
    whose hash this code's scenario for that point gives is that run's result, wherever it ran."""
    try:
        res = json.loads(Path(path).read_text())
        rows = [r for t in res["thresholds"] + res.get("offcentre", []) for r in t["runs"]]
        rows += [e["fine"] for c in res.get("checks", []) for e in c["ends"] if e["fine"]]
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise ScenarioError(f"--reuse-recorded: {path} is not a results.json of this study ({exc})") from exc
    return {r["hash"]: r for r in rows if r.get("hash")}


def first_bracket(ratio: float) -> tuple[float, float]:
    """The first bracket in We: Ashgriz & Poo's threshold divided and multiplied by BRACKET_FACTOR."""
    target = ashgriz_poo_reflexive_we(ratio)
    return target / BRACKET_FACTOR, target * BRACKET_FACTOR


def first_bracket_b(ratio: float, we: float) -> tuple[float, float]:
    """The first bracket in B: Ashgriz & Poo's stretching boundary B_c(We) -/+ B_BRACKET, kept
    within [B_MIN, B_MAX]."""
    target = ashgriz_poo_stretching_b(ratio, we)
    return max(B_MIN, target - B_BRACKET), min(B_MAX, target + B_BRACKET)


def search(at, lo: float, hi: float, steps: int, above, middle, what: str, moves: int = 0,
           move=None) -> tuple[float, float, str | None]:
    """Bracket a regime boundary in one parameter: ``at(x)`` runs the point x (a row, or None where
    --reuse-only found no run), ``above(row)`` says whether it lies beyond the boundary; [lo, hi]
    must hold lo below and hi above, and is halved at ``middle(lo, hi)`` ``steps`` times.  Where
    both ends lie on one side, the bracket moves past that end up to ``moves`` times:
    ``move(lo, hi, up)`` gives the point beyond hi (up) or below lo (None: no room), and the end it
    passed becomes the other end.  A failed run (a numerical stop) or a bracket that does not hold
    ends the search; the note (None when it succeeded) says which.  A bisection step that
    --reuse-only finds not run ends it too, with the bracket the finished runs give.  ``what``:
    the parameter's name in the note."""
    a, b = at(lo), at(hi)
    if a is None or b is None:
        return lo, hi, "not run (--reuse-only)"
    if a["failed"] or b["failed"]:
        return lo, hi, "a run of the first bracket stopped: " + (a["failed"] or b["failed"])[:160]
    def ends() -> str:
        return f"{what} = {lo:.3g} -> {a['outcome']}, {what} = {hi:.3g} -> {b['outcome']}"

    moved = 0
    while moved < moves and above(a) == above(b):
        up = not above(b)
        x = move(lo, hi, up)
        if x is None:
            break
        r = at(x)
        if r is None:
            return lo, hi, (f"{ends()}: the bracket does not hold, and the point past it, {what} = {x:.3g}, "
                            "was not run (--reuse-only)")
        if r["failed"]:
            return lo, hi, f"the run at {what} = {x:.3g} stopped: {r['failed'][:160]}"
        (lo, a, hi, b) = (hi, b, x, r) if up else (x, r, lo, a)
        moved += 1
    if above(a) or not above(b):
        return lo, hi, (f"the {'first ' if not moved else ''}bracket does not hold"
                        f"{f' (moved {moved} time(s))' if moved else ''}: {ends()}")
    for _ in range(steps):
        mid = middle(lo, hi)
        r = at(mid)
        if r is None:    # --reuse-only: the bracket the finished runs give
            return lo, hi, None
        if r["failed"]:
            return lo, hi, f"the run at {what} = {mid:.3g} stopped: {r['failed'][:160]}"
        lo, hi = (lo, mid) if above(r) else (mid, hi)
    return lo, hi, None


def move_b(lo: float, hi: float, up: bool) -> float | None:
    """Off centre, the point past a bracket in B that does not hold: B_BRACKET (the first bracket's
    half-width) beyond hi (up) or below lo, kept within [B_MIN, B_MAX]; None where that end is
    already at the limit.  ``lo`` and ``hi`` both given so that any bracket's ends can be moved."""
    if up:
        return None if hi >= B_MAX else min(B_MAX, hi + B_BRACKET)
    return None if lo <= B_MIN else max(B_MIN, lo - B_BRACKET)


def move_we(lo: float, hi: float, up: bool) -> float:
    """Head on, the point past a bracket in We that does not hold: hi times BRACKET_FACTOR (up), or
    lo over it; BRACKET_FACTOR is the first bracket's geometric half-width, as B_BRACKET is off
    centre's (:func:`move_b`)."""
    return hi * BRACKET_FACTOR if up else lo / BRACKET_FACTOR


def _collecting(runs: list, run_at):
    """``run_at`` (a point -> its row, or None) that also appends each row it returns to ``runs``."""
    def at(x):
        r = run_at(x)
        if r is not None:
            runs.append(r)
        return r
    return at


def bisect(ratio: float, ppd: float, steps: int, work: Path, ranks: int, reuse_only: bool,
           end_capillary_times: float | None, oh=None, alpha=None, moves: int = 0, run=None) -> dict:
    """Head on: bracket the reflexive-separation threshold in We, [lo, hi] with lo coalescing and
    hi separating, moved (move_we) up to ``moves`` times where the first bracket does not hold, and
    halved geometrically ``steps`` times (:func:`search`).  ``run``: one_run, or one that also
    takes rows from a record (main)."""
    run = run or one_run
    runs = []
    at = _collecting(runs, lambda we: run(we, ratio, ppd, work, ranks, reuse_only, end_capillary_times, oh, alpha))
    lo, hi, note = search(at, *first_bracket(ratio), steps, lambda r: r["separated"],
                          lambda a, b: math.sqrt(a * b), "We", moves, move_we)
    ok = note is None
    return {"ratio": ratio, "ppd": ppd, "ashgriz_poo_we": ashgriz_poo_reflexive_we(ratio),
            "runs": sorted(runs, key=lambda r: r["we"]),
            "bracket": [lo, hi] if ok else None, "threshold_we": math.sqrt(lo * hi) if ok else None,
            "note": note}


def bisect_b(we: float, ratio: float, ppd: float, steps: int, work: Path, ranks: int, reuse_only: bool,
             end_capillary_times: float | None, oh=None, alpha=None, moves: int = 0, run=None) -> dict:
    """Off centre at ``we``: bracket the stretching-separation boundary in B, [lo, hi] with lo not
    separating by stretching (coalescing, or separating reflexively) and hi separating by
    stretching, moved (move_b) up to ``moves`` times where the first bracket does not hold, and
    halved (arithmetically) ``steps`` times (:func:`search`).  ``run`` as for :func:`bisect`."""
    run = run or one_run
    runs = []
    at = _collecting(runs, lambda b: run(we, ratio, ppd, work, ranks, reuse_only, end_capillary_times, oh, alpha, b))
    lo, hi, note = search(at, *first_bracket_b(ratio, we), steps,
                          lambda r: r["outcome"] == "stretching separation", lambda a, b: 0.5 * (a + b), "B",
                          moves, move_b)
    ok = note is None
    return {"ratio": ratio, "ppd": ppd, "we": we, "ashgriz_poo_b": ashgriz_poo_stretching_b(ratio, we),
            "runs": sorted(runs, key=lambda r: r["b"]),
            "bracket": [lo, hi] if ok else None, "threshold_b": 0.5 * (lo + hi) if ok else None, "note": note}


#: where a threshold lies at a finer resolution, given its coarser bracket's ends run there
#: (resolution_verdict), in the report's words
VERDICT_WORDS = {"within": "still between the two ends", "above": "above the upper end: it moved up",
                 "below": "below the lower end: it moved down",
                 "inverted": "the ends swapped outcomes, so no one boundary lies between them",
                 "above, upper end only": "above the upper end, which no longer separates (the lower end not run: "
                                          "it would not separate either where the outcome is monotonic in the parameter)",
                 "below, lower end only": "below the lower end, which now separates (the upper end not run: it "
                                          "would separate too where the outcome is monotonic in the parameter)",
                 "upper end only, still separates": "below the upper end, which still separates (the lower end not "
                                                    "run, so not whether it moved down past the lower end)",
                 "lower end only, still does not": "above the lower end, which still does not separate (the upper "
                                                   "end not run, so not whether it moved up past the upper end)",
                 "not all run": "not known: an end was not run (or stopped)"}


def resolution_verdict(lo_separates: bool | None, hi_separates: bool | None) -> str:
    """Where a threshold lies at a finer resolution, from the outcomes there of the two ends of its
    bracket at the coarser one (lower end: did not separate, upper end: separated): True where
    that end separates at the finer resolution, False where not, None where it was not run or
    stopped.  One of VERDICT_WORDS's keys; with one end known, what that end alone says."""
    if lo_separates is None and hi_separates is False:
        return "above, upper end only"
    if hi_separates is None and lo_separates is True:
        return "below, lower end only"
    if lo_separates is None and hi_separates is True:
        return "upper end only, still separates"
    if hi_separates is None and lo_separates is False:
        return "lower end only, still does not"
    if lo_separates is None or hi_separates is None:
        return "not all run"
    if hi_separates:
        return "below" if lo_separates else "within"
    return "inverted" if lo_separates else "above"


def check_resolution(t: dict, ppd: float, work: Path, ranks: int, reuse_only: bool,
                     end_capillary_times: float | None, oh=None, alpha=None, run=None) -> dict | None:
    """The bracket of one threshold (a :func:`bisect` or :func:`bisect_b` result) checked at ``ppd``:
    its two ends run again at that resolution, and where the threshold lies there
    (:func:`resolution_verdict`).  Where an end has changed sides, the check steps on beyond it by
    the coarse bracket's width (:func:`walk_step`: B + (hi - lo), or We x hi / lo head on), at most
    MAX_WALK steps, until a point lies on the other side, which gives a bracket at ``ppd`` as
    narrow as the coarse one (``fine_bracket``; None where none is found, or a run is missing or
    stopped, and ``walk_stop`` says why: 'not run', 'bound' or 'limit'; ``walk`` is 'up', 'down' or
    None).  None where ``t`` has no bracket.  ``run`` stands in for one_run (tests)."""
    if not t["bracket"]:
        return None
    run = run or one_run
    offcentre = "threshold_b" in t
    coarse = {(r["b"] if offcentre else r["we"]): r for r in t["runs"]}
    made = {}

    def separates(x):
        if x not in made:
            r = (run(t["we"], t["ratio"], ppd, work, ranks, reuse_only, end_capillary_times, oh, alpha, x) if offcentre
                 else run(x, t["ratio"], ppd, work, ranks, reuse_only, end_capillary_times, oh, alpha))
            seps = None
            if r is not None and not r["failed"]:
                seps = r["outcome"] == "stretching separation" if offcentre else bool(r["separated"])
            made[x] = {"x": x, "coarse": coarse.get(x), "fine": r, "separates": seps}
        return made[x]["separates"]

    lo, hi = t["bracket"]
    step = walk_step(lo, hi, offcentre, coarse)
    verdict = resolution_verdict(separates(lo), separates(hi))
    walk = "up" if verdict in ("above", "above, upper end only") else (
        "down" if verdict in ("below", "below, lower end only") else None)
    walk_stop = None          # why a walk ended without a bracket: a point not run (or stopped), a bound, MAX_WALK
    if walk:
        sign, same_side = (+1, False) if walk == "up" else (-1, True)   # an end still on the side it moved to
        for k in range(MAX_WALK + 1):
            end = hi if walk == "up" else lo
            side = separates(end)
            if side is not same_side:
                walk_stop = "not run" if side is None else None
                break
            nxt = None if k == MAX_WALK else step(end, sign)
            if nxt is None:
                walk_stop = "limit" if k == MAX_WALK else "bound"
                break
            lo, hi = (end, nxt) if walk == "up" else (nxt, end)
    fine = [lo, hi] if verdict != "inverted" and separates(lo) is False and separates(hi) is True else None
    return {"ratio": t["ratio"], "we": t.get("we"), "offcentre": offcentre, "ppd": ppd, "coarse_ppd": t["ppd"],
            "ends": [made[x] for x in sorted(made)], "verdict": verdict, "fine_bracket": fine,
            "walk": walk, "walk_stop": walk_stop,
            "ashgriz_poo": t["ashgriz_poo_b"] if offcentre else t["ashgriz_poo_we"]}


def resolution_checks(res: dict, ppds, work: Path, ranks: int, reuse_only: bool, end: float | None,
                      end_of: dict, oh=None, alpha=None, run=None) -> list[dict]:
    """:func:`check_resolution` of every bracket in ``res`` (its head-on thresholds, then its
    off-centre boundaries at every length, the shortest first: the cheapest check) at each of
    ``ppds`` other than the bracket's own.  Head-on runs end at ``end`` (None: the preset's);
    an off-centre bracket's runs at its own length, ``end_of[capillary times]`` (the end argument
    main passes its bisection's runs), which the check records as ``capillary_times``."""
    checks = []
    for ppd in ppds:
        for t in res["thresholds"] + sorted(res["offcentre"], key=_times):
            if t["ppd"] == ppd or not t["bracket"]:
                continue
            log.info("resolution check at %g across of the %g-across bracket %s", ppd, t["ppd"], t["bracket"])
            offcentre = "threshold_b" in t
            c = check_resolution(t, ppd, work, ranks, reuse_only, end_of[_times(t)] if offcentre else end,
                                 oh, alpha, run)
            if offcentre:
                c["capillary_times"] = _times(t)
            checks.append(c)
    return checks


def walk_step(lo: float, hi: float, offcentre: bool, coarse) -> Callable[[float, int], float | None]:
    """The resolution check's step from an end x, up (+1) or down (-1), by the coarse bracket
    [lo, hi]'s width: x +/- (hi - lo) in B, kept within [B_MIN, B_MAX], or x times / divided by
    hi / lo in We (head on).  A step that lands on a coarse run's parameter (to 1e-9 relative,
    the round-off of the bracket's arithmetic) takes that parameter, so the two resolutions share
    their points and a finished run is reused.  None where the step cannot leave x (at a bound)."""
    def step(x: float, sign: int):
        y = (min(B_MAX, max(B_MIN, x + sign * (hi - lo))) if offcentre
             else x * (hi / lo) ** sign)
        if abs(y - x) <= 1e-9 * abs(x):
            return None
        return next((c for c in coarse if abs(c - y) <= 1e-9 * abs(y)), y)
    return step


# ----------------------------------------------------------------------------- report

#: each outcome's marker and colour in the figures, and the legend's words where not the outcome's name
MARKER = {"coalescence": ("o", "C0"), "reflexive separation": ("s", "C3"), "stretching separation": ("^", "C2"),
          "disintegration": ("x", "k"), "failed": ("X", "0.5")}
LABEL = {"failed": f"stopped (Mach > {MACH_LIMIT:g} or density out of the table)"}


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _we_axis(ax, lo: float, hi: float) -> None:
    """A logarithmic We axis from lo to hi with plain-number ticks."""
    from matplotlib.ticker import NullFormatter, ScalarFormatter

    ax.set_xscale("log")
    ax.xaxis.set_major_formatter(ScalarFormatter())
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xticks([t for t in (2, 5, 10, 20, 50, 100, 200, 500) if lo <= t <= hi])
    ax.set_xlim(lo, hi)


def figure(res: dict, path: Path) -> None:
    from lammps_drops.analysis.figures import save_png

    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 4.2), constrained_layout=True)
    seen = set()
    for k, t in enumerate(res["thresholds"]):
        y = t["ratio"] + 0.02 * (k % 3 - 1) * (len(res["ppds"]) > 1)
        for r in t["runs"]:
            m, c = MARKER[r["outcome"]]
            ax.plot(r["we"], y, m, color=c, ms=8,
                    label=LABEL.get(r["outcome"], r["outcome"]) if r["outcome"] not in seen else None)
            seen.add(r["outcome"])
        if t["bracket"]:
            ax.plot(t["bracket"], [y, y], "-", color="0.3", lw=3, alpha=0.5,
                    label=f"our bracket ({t['ppd']:g} across)" if f"br{t['ppd']}" not in seen else None)
            seen.add(f"br{t['ppd']}")
    for ratio in RATIOS:
        we = ashgriz_poo_reflexive_we(ratio)
        ax.plot([we, we], [ratio - 0.08, ratio + 0.08], "k--", lw=1.5,
                label="Ashgriz & Poo (1990), water, Oh ~ 0.003" if "ap" not in seen else None)
        seen.add("ap")
    across = ", ".join(f"{p:g}" for p in res["ppds"])
    ax.set(xscale="log", xlabel="We = rho U^2 d_s / sigma", ylabel="size ratio d_s / d_l", ylim=(0.3, 1.2),
           title=f"Head-on collisions of water drops, the larger {BINARY_DIAMETER_UM:g} um across: outcome against We\n"
                 f"({across} particles across the smaller drop; {_figure_setting(res)})")
    _we_axis(ax, min(ax.get_xlim()[0], 5.0), max(ax.get_xlim()[1], 100.0))  # the experiments' range at least
    ax.legend(fontsize=7, loc="center right")   # clear of the markers at ratio 0.5 and 1
    ax.grid(alpha=0.3, which="both")
    save_png(fig, path)
    plt.close(fig)


def _bracket_xy(we: float | None, bracket, shift: float):
    """The map's bar of a bracket: vertical in B at ``we`` (off centre) or, with ``we`` None, along
    B = 0 between the bracket's Weber numbers (head on); We times ``shift`` (resolutions side by side)."""
    if we is not None:
        return [we * shift] * 2, list(bracket)
    return [v * shift for v in bracket], [0.0, 0.0]


def figure_map(res: dict, path: Path) -> None:
    """The regime map of equal drops: every Delta = 1 run (head on at B = 0, off centre above) by
    outcome over (We, B), our brackets, and Ashgriz & Poo's boundaries (the stretching curve above
    which drops separate by stretching, the reflexive curve below which they separate reflexively;
    coalescence between)."""
    from lammps_drops.analysis.figures import save_png

    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 5.0), constrained_layout=True)
    seen = set()
    ppds = res["ppds"]
    shift = {p: 1.04 ** (k - (len(ppds) - 1) / 2) for k, p in enumerate(ppds)}  # resolutions side by side in We
    off = _final_offcentre(res)
    groups = [t for t in res["thresholds"] if t["ratio"] == 1.0] + off
    for t in groups:
        f = shift.get(t["ppd"], 1.0)
        for r in t["runs"]:
            m, c = MARKER[r["outcome"]]
            ax.plot(r["we"] * f, r.get("b", 0.0), m, color=c, ms=8,
                    label=LABEL.get(r["outcome"], r["outcome"]) if r["outcome"] not in seen else None)
            seen.add(r["outcome"])
        if t.get("bracket"):
            key = f"br{t['ppd']}"
            xs, ys = _bracket_xy(t["we"] if "threshold_b" in t else None, t["bracket"], f)
            ax.plot(xs, ys, "-", color="0.3", lw=3, alpha=0.5,
                    label=f"our bracket ({t['ppd']:g} across)" if key not in seen else None)
            seen.add(key)
    # the resolution check's runs, hollow, a little to the right of the bracket's end they repeat
    # (off centre only the checks of the map's own length)
    for c in (c for c in res.get("checks", []) if c["ratio"] == 1.0
              and not (c["offcentre"] and off and _times(c) != _times(off[0]))):
        for e in c["ends"]:
            r = e["fine"]
            if r is None:
                continue
            m, col = MARKER[r["outcome"]]
            if r["outcome"] not in seen:  # an outcome only the check has: its legend entry, filled
                ax.plot([], [], m, color=col, ms=8, label=LABEL.get(r["outcome"], r["outcome"]))
                seen.add(r["outcome"])
            key = f"check{c['ppd']}"
            ax.plot((c["we"] if c["offcentre"] else e["x"]) * 1.06, e["x"] if c["offcentre"] else 0.0, m, ms=9,
                    mfc="none", mec=col, mew=1.5,
                    label=f"hollow: run at {c['ppd']:g} across (resolution check; drawn at 1.06 x its We)"
                    if key not in seen else None)
            seen.add(key)
        if c.get("fine_bracket"):  # the bracket the check found, thin, beside its hollow runs
            key = f"fbr{c['ppd']}"
            fb = c["fine_bracket"]
            xs, ys = _bracket_xy(c["we"] if c["offcentre"] else None, fb, 1.06)
            ax.plot(xs, ys, "-", color="0.3", lw=1.5, alpha=0.8,
                    label=f"our bracket ({c['ppd']:g} across)" if key not in seen else None)
            seen.add(key)
    bs = [0.08 + 0.9 * k / 200 for k in range(201)]
    ax.plot([ashgriz_poo_stretching_we(1.0, b) for b in bs], bs, "k--", lw=1.5,
            label="Ashgriz & Poo (1990): stretching separation above")
    # their reflexive boundary, from the head-on threshold at B = 0 up to B_r(We) at the axis's top We (it never
    # passes B = 0.278, where their criterion's denominator vanishes)
    we_0 = ashgriz_poo_reflexive_we(1.0)
    wes_r = [we_0 * (1e3 / we_0) ** (k / 200) for k in range(201)]
    ax.plot(wes_r, [ashgriz_poo_reflexive_b(1.0, w) for w in wes_r], "k:", lw=1.8,
            label="Ashgriz & Poo: reflexive separation below")
    ax.set(xlabel="We = rho U^2 d_s / sigma", ylabel="impact parameter B", ylim=(-0.05, 1.0),
           title="Equal 300 um water drops: outcome over (We, B)\n"
                 f"({', '.join(f'{p:g}' for p in ppds)} particles across"
                 + "".join(sorted({f", hollow {c['ppd']:g}" for c in res.get("checks", [])}))
                 + (f"; off centre at {_times(off[0]):g} capillary times"
                    if off else "") + f")\nruns: {_figure_setting(res)}\nAshgriz & Poo's boundaries: water at Oh ~ 0.003")
    wes = [r["we"] for t in groups for r in t["runs"]]
    _we_axis(ax, min([5.0] + [0.8 * w for w in wes]), max([200.0] + [1.25 * w for w in wes]))
    ax.legend(fontsize=7, loc="upper right")
    ax.grid(alpha=0.3, which="both")
    save_png(fig, path)
    plt.close(fig)


def _f(v, digits=3):
    return "-" if v is None else f"{v:.{digits}g}"


#: the table columns every run has, after its We or B (:func:`_row`)
ROW_HEAD = ("outcome | largest pass | fragments (satellites) | Mach max in the dumps | heat at the widest (Lamb) | "
            "Oh of the physical mu | Oh effective | particles | wall |")


def _heat(r: dict) -> str:
    """The heat column: the fraction of the available energy turned into heat by the widest
    deformation, its time, and Lamb's yardstick (heat_budget)."""
    if r.get("heat_frac") is None:
        return "-"
    return f"{r['heat_frac']:.2f} at {r['t_widest_us']:.0f} us ({r['lamb_frac']:.2f})"


def _against_experiment(lo: float, hi: float, experiment: float, offcentre: bool) -> str:
    """A bracket's middle beside Ashgriz & Poo's value: off centre (B) the arithmetic middle and the
    difference, head on (We) the geometric middle and the relative difference (the bisections'
    own middles)."""
    if offcentre:
        mid = 0.5 * (lo + hi)
        return f"{mid:.3g} (middle), {mid - experiment:+.2f} from Ashgriz & Poo's {experiment:.3g}"
    mid = math.sqrt(lo * hi)
    return f"{mid:.3g} (geometric middle), {mid / experiment - 1:+.0%} from Ashgriz & Poo's {experiment:.3g}"


def _row(r: dict) -> str:
    """A run's outcome (a stop's reason in brackets) and the columns of ROW_HEAD ('largest pass': how far,
    at most up to the merged drop's split, the smaller drop's liquid got past the larger's along the impact,
    in mean radii, which names a separation stretching above PASS_RADII; '-' for a row recorded before it was
    kept)."""
    out = r["outcome"] + (f" ({r['failed'][:90]})" if r["failed"] else "")
    passed = r.get("largest_pass_radii")
    passed = "-" if passed is None else f"{passed:+.2f}"
    return (f"{out} | {passed} | {r['fragments']} ({r['satellites']}) | {r['mach_max']:.2f} | "
            f"{_heat(r)} | {_f(r['oh_physical'])} | "
            f"{_f(r['oh_effective'])} | {r['particles']} | {_f(r['wall_s'])} s{_wall_note(r)} |")


def _wall_note(r: dict) -> str:
    """What the wall column's time is, where it is not the whole run's made here: a row taken from
    the record, or a resumed run, whose manifest times its last segment only."""
    n = r.get("wall_segments") or 1
    return (" (recorded)" if r.get("recorded") else "") + (f" (the last of {n} segments)" if n > 1 else "")


def _figure_setting(res: dict) -> str:
    """The runs' viscosity and curvature in a few words for the figures' titles, so that the figures of
    studies made with other --oh or --smooth-normals (whose outcomes may coincide) tell which they are."""
    oh = res.get("oh")
    words = ("water's viscosity" if oh is None else "effective Oh water's own" if oh == "water"
             else f"effective Oh {oh:g}")
    return (words + (", smoothed normals" if res.get("smooth_normals") else "")
            + (", the shift kept out of a film's normal" if res.get("shift_sheet") else ""))


def _viscosity_words(res: dict) -> str:
    """How the report's runs chose their viscosity (--oh, --alpha)."""
    alpha = res.get("alpha") if res.get("alpha") is not None else BINARY_ALPHA
    oh = res.get("oh")
    if oh is None:
        return f"1 mPa s with the artificial viscosity alpha = {alpha:g} on top"
    what = "water's own at each drop size" if oh == "water" else f"{oh:g}"
    return (f"artificial viscosity alpha = {alpha:g} and the physical viscosity what it leaves of an effective Oh "
            f"{what} (collision.oh: the artificial viscosity alpha h c0 / 10 counted in it)")


#: what was measured beside the study's runs (scratch runs, not in the tables), dated; kept as written
TRIED = [
    "## What was tried (scratch runs beside the study's, not in its tables)", "",
    "2026-12-18, off centre at We 40 and B = 0.591 (Ashgriz & Poo's B_c 0.391 + 0.2), 16 particles across: the "
    "drops graze, pass each other and draw out a ligament between them, a stretching separation under way, and "
    "every run at that B stopped at the Mach limit as the ligament thinned: at water's Oh (alpha 0.005, the table's row) at "
    "523 us, |v| = 12.2 m/s; with the preset's alpha 0.02 (effective Oh about 0.025) at 482 us, |v| = 12.2 m/s, "
    "the ligament one particle thick in the last dump (459 us); with numerics.tension_sheet_faces (alpha 0.02) "
    "the ligament stayed several particles thick and the run went on to 783 us, |v| = 12.0 m/s, its two end drops "
    "apart by then and still joined; with c0 = 80 m/s (twice the `auto` value, alpha 0.02) it stopped sooner, at "
    "437 us with |v| = 25.2 m/s, so the speed runs away rather than the limit being too strict.  The relative speed "
    "of the impact is 3.1 m/s and c0 40 m/s, so the "
    "particles the limit stops are four times faster than the impact and six times the capillary speed "
    "sqrt(sigma / (rho dx)) of one spacing: most likely the surface force on a thread of one to a few particles, "
    "not the flow.  The same kind of failure as the thin disc of the 10 um head-on collisions at We 60 "
    "(validation/capillary/REPORT.md): a liquid thinner than the kernel support.  Until a ligament can pinch "
    "off without it, no off-centre boundary can be bracketed at these resolutions.", "",
    "Later on 2026-12-18, the water's-Oh run at B = 0.591 rerun from its restart at 367 us with a dump every 10 "
    "steps (the stop reproduced to the step: atom 3936, 523.0 us): the first particles to speed up sat where the "
    "ligament meets the drops (50-60 neighbours within the support against about 180 in the bulk); their density "
    "swung between 0.92 and 1.13 rho0 with a period of 30 steps and a growing amplitude, the pressure between "
    "-110 and +310 kPa, against the flow's dynamic pressure rho U^2 = 9.6 kPa, and by the stop the lowest density "
    "was 0.77 rho0 (-190 kPa).  The specific internal energy of the fastest particles fell from +0.1 to -39 um^2/us^2 "
    "as their kinetic energy rose (|v| 10 m/s is 50 um^2/us^2): the liquid, stretched along a ligament "
    "that cannot thin below a particle, pulled back with the tension of its reduced sound speed and released it "
    "as it snapped.  The same rerun with one term left out at a time stopped all the same: without density "
    "re-initialisation at 503.5 us, without artificial stress at 516.8 us, without particle shifting at 529.3 us, "
    "without surface tension at 520.4 us; with the EOS's tension limited to about -rho U^2 it ran on (two forms of the "
    "limit, each stopped by hand, at 793 and 575 us, with |v| at most 4.7 and 3.5 m/s).  So the earlier guess above "
    "(the surface force on a thread) was wrong: it is the "
    "liquid's tensile strength, and the `binary` preset now limits it (numerics.pressure_floor_kpa `auto`, "
    "docs/equations.md \"Tension limit\"); every run in the tables above has it.  What the rerun also showed "
    "and was left alone: KE + IE + sigma A rose by 8 % from 367 to 523 us (by 7 % to 575 us with the floor), "
    "and the surface force's power sum f . v, most of it on the particles with fewer than 70 neighbours, "
    "was about twice the rate at which sigma A fell: on a thread thinner than the support "
    "the CSF does more work than the surface energy it releases.  "
    "With the floor alone the study's run at B = 0.591 went on to 911 us and stopped with a density below the "
    "table's 0.5 rho0: nothing pulls a stretched particle's continuity density back up; with the table widened to "
    "0.1 rho0 it fell to 0.27 rho0, the swollen volumes m/rho upset their neighbours' colour and curvature, "
    "and the run stopped at the Mach limit at 1295 us (|v| 12.2 m/s).  Hence the cavitation density that comes "
    "with the floor (docs/equations.md, \"Tension limit\"): the continuity equation does not lower a density "
    "below the one where the EOS reaches twice the floor.", "",
    "Later on 2026-12-18, why head on at We 46.7 still coalesces: the first 184 us of the study's run (to the "
    "widest disc) made again with one term after another left out, the heat (the internal energy, KE + IE "
    "conserved to round-off without surface tension) at 165 us as a share of the energy available (the impact's "
    "kinetic energy and the surface energy the merging gives up, 47.0 M pg um^2/us^2): the study's run 0.30; "
    "without any viscosity, physical or artificial, 0.30 all the same; without surface tension 0.46 of the "
    "kinetic energy (0.44 without viscosity too, 0.43 without artificial stress as well); with the tension "
    "limited to -3 kPa 0.26, to -1 kPa 0.19 (0.14 without viscosity, and 0.11-0.16 leaving out in turn "
    "re-initialisation, delta-SPH, artificial stress or shifting).  Water's viscosity, at Lamb's rate for "
    "the merged drop, would have made 0.05 by then.  The heat sits in the surface: particles with fewer than "
    "90 neighbours in the support, an eighth of them, held 79 % of it at 92 us, with 2.4 um^2/us^2 each against "
    "their 1.4 of kinetic energy at the start.  It grows with the tension the EOS allows, but it is there "
    "without any surface tension or limit too (below); a first guess, that a stretching surface's particles "
    "see their continuity density fall and pull back, does not hold for a linear velocity field (a half "
    "kernel's moments give -rho div v / 2, zero in an incompressible flow).  Limiting the tension to -1 kPa (about "
    "the Laplace "
    "pressure 2 sigma / R, a ninth of `auto`'s -11.2 kPa) is no cure: the whole run still coalesces, and single "
    "surface particles fly off all through it (5 mm from the centre by the end, Mach 0.11).  Also seen: the "
    "drops' particles mix across the symmetry plane, which the flow never crosses (20 % of each drop's "
    "particles on the other side of the centre of mass at 92 us, most in the disc's outer half, 136-246 um "
    "from the axis of its 258, 43 % at the end).  "
    "So the effective Oh of the tables counts only the artificial viscosity; the scheme's own dissipation "
    "in a collision is several times water's, the tables' heat column measures it for every run, and it is "
    "the likeliest reason that no head-on run separates at 16 across.  The same collision's first 320 us at 24 "
    "across (14,306 particles, the effective Oh the same, less of it artificial): heat 0.23 of the available "
    "energy at 165 us (0.30 at 16 across) and 0.32 at 294 us (0.37): it falls with resolution, but more slowly than "
    "the surface layer's share of the particles (1/ppd would give 0.20 and 0.25), so 32 and 48 across alone are "
    "unlikely to bring it near water's 0.05.  Which term makes it, at 16 across without surface tension "
    "(KE + IE conserved to round-off, the heat a share of the kinetic energy): the pressure and delta-SPH alone "
    "(no viscosity, artificial stress, tension limit, re-initialisation or shifting) 0.45 at 165 us, and adding "
    "any one of re-initialisation, shifting or the tension limit back 0.42-0.45; delta 0.05 or 0.2 instead of "
    "0.1: 0.45 and 0.41; c0 80 m/s instead of 40 (alpha 0.001 to keep the Oh): 0.45; the artificial viscosity "
    "without the physical one: 0.47; without delta-SPH the pressure alone is unstable (the kinetic energy grew "
    "32 % by 74 us).  So the heat is neither acoustic (it does not fall with the Mach number) nor any one "
    "term's: the flow drives the particles' own arrangement, at the particle scale, at a rate the "
    "damping does not set (with less delta the density fluctuations grew until they carried the same heat, "
    "0.90-1.08 rho0 against 0.98-1.01).  The same two drops moving together at 1.67 m/s make no heat (0.000 of "
    "the KE at 165 us); at half the impact speed the heat is 0.26 of the KE at 165 us and 0.44 at 349 us, "
    "at the same deformation (U t) as the full speed's 0.45 at 165 us: the heat is a fixed share of the "
    "kinetic energy at a given deformation, whatever the speed, where a viscosity's share would double at half "
    "the speed; the scheme dissipates like a granular or plastic medium, not like a viscous liquid.  "
    "What would bring it down (a consistent, higher-order pressure "
    "gradient, a Riemann-type dissipation that vanishes in smooth flow, or resolution) was not tried.", "",
    "Later on 2026-12-18, off centre the drops separate by stretching at lower B than Ashgriz & Poo: at We 20 "
    "and 40 the whole bracket lies below their boundary, at We 80 it ends at it.  Whether the tension limit "
    "breaks the ligament too early: the study's We 40, "
    "B 0.291 run made again without it (no floor, no cavitation density) also separated by stretching (two main "
    "drops and a satellite in its last dump, 918 us) before it stopped at the Mach limit at 975 us (|v| 12.1 m/s, "
    "the ligament's runaway of the first paragraph).  So the limit is not what makes these drops separate.", "",
    "Later on 2026-12-18 (a second session), the head-on heat's source, on the same 184-us window at 16 across "
    "(heat as a share of the kinetic energy at the start, 38.9 M pg um^2/us^2, where the runs have no surface "
    "tension; the density fluctuations' elastic energy, c0^2 (rho - rho0)^2 / 2 per unit mass, is 0.002 of it, "
    "so the internal energy is heat).  A corrected divergence (a plugin prototype, not kept): the continuity "
    "equation's kernel gradient multiplied by L_i = B_i^-1, B_i = -(1/rho_i) sum_j m_j F_ij r_ij r_ij^T (the "
    "identity in a full ordered support, I/2 at a flat free surface; in these drops half the particles start "
    "with its smallest eigenvalue below 0.75), with the pressure force that conserves energy with it, -sum_j m_i "
    "m_j (P_i/rho_i^2 L_i + P_j/rho_j^2 L_j) grad_i W_ij (linear momentum pair by pair, and angular momentum, "
    "since L_i is a function of B_i), B_i's eigenvalues raised to a floor before inverting.  With the pressure "
    "and delta-SPH alone it cut the heat at 18 and 74 us from 0.034 and 0.222 to 0.016 and 0.083; with the "
    "floor at 0.5, 0.6, 0.7 and 0.8, to 0.131, 0.150, 0.180 and 0.188 at 74 us; at 0.9 (the surface "
    "particles left uncorrected) not at all (0.034 at 18 us), nor when L_i is one over B_i's mean eigenvalue, "
    "which keeps the force central (0.035).  So the heat is made where the support is anisotropic, at and near "
    "the surface, where the discrete divergence of a divergence-free flow is not zero.  But every corrected "
    "run of that kind stopped at the Mach limit, between 75 us (no floor) and 144 us (floor 0.8), with half "
    "the time step too (110 us): the first fast particles sat at the rim of the spreading disc with 40-50 "
    "neighbours, their density rising to 1.19 rho0.  With the rest of the scheme (artificial stress, "
    "shifting, re-initialisation, tension limit, viscosity; no surface tension) the floor-0.5 correction ran "
    "through the window: 0.37 at 165 us against 0.455, but KE + IE rose by 1.5 % by then (with no floor by 7 %, "
    "and 10 % by 184 us) "
    "where the uncorrected scheme keeps it to round-off, since the shift and the re-initialisation change "
    "positions and densities outside the corrected pairing; with surface tension as well, 0.359 of the "
    "kinetic energy against 0.365.  The particles' pairing is not the source: with the pressure and "
    "delta-SPH alone 2,311 of the 4,218 particles had a neighbour within half a spacing at 184 us (813 within "
    "5 um), with shifting 330 (18), and the heat was the same (0.45 and 0.42).  XSPH (the scheme's "
    "numerics.xsph, in both engines) lowers it: the study's run with eps 0.5 and 1.0 made 0.265 and 0.234 of "
    "the available energy at 165 us against 0.30, about what 24 across does (0.23); without surface tension "
    "eps 0.5 gives 0.425 against 0.455.  None of it is in the tables' runs.", "",
    "Later on 2026-12-18 (a third session), two more facts on that window, with the pressure and delta-SPH alone "
    "(heat as a share of the kinetic energy at the start): half the time step (3,460 steps) gives 0.450 at 165 us "
    "against 0.449, so the heat is the spatial discretisation's, not the time integration's; a wider Wendland "
    "support, 4.5 spacings instead of 3.5 (the same particles, twice the neighbours), makes more, 0.473 and 0.532 "
    "at 147 and 165 us against 0.404 and 0.449, and a narrower one, 3.0 spacings, less, 0.284 against 0.404 at "
    "147 us, until it stopped at the Mach limit at 166 us.  The heat grows with the depth of the layer in which "
    "the surface cuts the support, as the corrected divergence says, so a wider, smoother support is no cure.", "",
    "2026-12-21, whether the heat is the two drops' particles passing through each other (a fifth of each drop's "
    "particles on the other side of the symmetry plane, which the flow never crosses): the same 184-us window at 16 "
    "across with the whole scheme (surface tension, water's 1 mPa s, heat as a share of the energy available) and "
    "Monaghan's alpha 0.005, 0.05 and 0.2: the share of particles across the plane at 184 us 0.24, 0.10 and 0.02, "
    "the heat at 164 us 0.31, 0.34 and 0.55.  The artificial viscosity stops the interpenetration, as it was made "
    "to, but the heat rises with it: the particles' crossing is not where the heat is made, or the viscosity "
    "that stops it makes more heat than the crossing did.", "",
    "Later on 2026-12-21, the head-on heat at We 46.7 on a 250-us window at 16 across and a 184-us one at 32 (the"
    " study's scheme, water's Oh with alpha 0.005, dumps every 6.3 and 4.6 us; shares of the energy available).  "
    "Split at every dump into the EOS's stored compression work E_el, the sum of m times the integral of P / "
    "rho^2 from rho0 to rho, and the rest: E_el is at most 0.005 (at 44 us, the impact), so the internal energy "
    "is heat, 0.30 at 163 us.  Each term's rate of heating on those frames (the reference solver's rates with one"
    " term at a time, the heat rate being the energy rate less the sum of m P / rho^2 times the density rate; the"
    " pressure's own comes out at 1e-11 against 1e5, its work being E_el's change), in pg um^2/us^3 at 25, 44, "
    "100 and 163 us: delta-SPH 6.8e4, 1.6e5, 2.5e4, 2.2e3; the artificial viscosity 1.8e4, 2.4e4, 1.4e4, 7.8e3; "
    "the viscous stress 1.1e4, 1.6e4, 9.9e3, 5.8e3; the artificial stress 2.5e3, -5.5e3, 2.0e3, 5.3e2.  Delta-SPH"
    " makes most of it while the drops flatten, yet with one term left out the others take its share: the heat at"
    " 163 us without re-initialisation 0.27, without delta-SPH 0.25, without artificial stress 0.30, without "
    "artificial viscosity 0.31, without shifting 0.28.  A lower tension limit, -5.6, -1.12 and -0.3 kPa (a half, "
    "a tenth and a 37th of `auto`'s -11.2), gives 0.29, 0.19 and 0.15 at 163 us; the whole run at -0.3 kPa still "
    "coalesces (5 fragments, 4 of them satellites, Mach 0.12 in the dumps; heat at the widest 0.17 at 221 us "
    "against the table's 0.37 at 294 us), and single particles spray off the drop all through it, as at -1 kPa.  "
    "With resolution: the heat at 16, 24 and 32 across is 0.30, 0.23 and 0.196 at 163-166 us (32 across: 34,154 "
    "particles, 1,595 s on one core); 0.092 + 3.33 / (particles across), through the 16 and 32 values, gives "
    "0.231 at 24, so about 0.16 at 48 across and 0.09 in the limit; but the first 42-44 us, the impact, make "
    "0.100 and 0.102 of it at 16 and 32 across alike: that part does not fall with resolution, the spreading's "
    "after it does, as 1 / (particles across).  At 16 across and the same approach U t (about 140 um), We 7.47 "
    "(103 us) and 117 (26 us) make 0.14 and 0.086: the impact's share does not follow the surface energy the "
    "merging frees, a sixth of the energy available at We 46.7, half at 7.47 and 0.07 at 117.  It sits on the "
    "contact plane: of the heat at 44 us, 0.59 lies in the particles within one spacing of the plane and 0.42 "
    "between one and two (the rest, -0.01, deeper), and at 32 across (42 us) 0.61 and 0.32, so the layer that "
    "holds it thins with the spacing while the heat per unit of contact area stays; 0.79 and 0.78 of it is in the"
    " particles that started in the drops' outer shell (fewer than three quarters of the bulk's neighbours: 0.29 "
    "and 0.20 of the particles).  Nor is it the start's: with the drops 75 um apart (four spacings, beyond the "
    "support) instead of one spacing the heat is 0.104 after the same approach since contact, with unrelaxed "
    "simple cubic drops 0.104 and with relaxed hcp ones 0.101 at 44 us, against 0.100; nor acoustic: c0 80 m/s "
    "(alpha 0.0025, the same Oh) gives 0.103; and a Wendland support of 3.0 or 4.5 spacings instead of 3.5 gives "
    "0.102 and 0.093.  A guess, not measured: it is the energy that the root of the thin jet at the growing "
    "contact carries away in an impact (Wagner's problem), a share of the impact's energy set by the outer flow "
    "alone; a jet thinner than a spacing cannot form, so that energy is dissipated where the jet would start.  "
    "Also seen and left alone: KE + IE + sigma A_CSF, which the pair forces conserve, falls by 14 % of its start "
    "(0.24 of the energy available) by 168 us and rises again by 6 % of it by 230 us at 16 across: the surface "
    "force's work and the colour-gradient area sigma A_CSF counts part ways (taken apart two paragraphs below; "
    "the disc is then 307 um in radius and 95-115 um thick, 1.5-1.8 kernel supports).", "",
    "Later on 2026-12-21, what those two resolutions say together (the same runs, shares of each run's total KE +"
    " IE + sigma A_CSF at the start, 78.2 M and 84.5 M pg um^2/us^2, the kinetic energy KE0 39.0 M and 39.4 M): "
    "the kinetic energy falls nearly alike at 16 and 32 across, to 0.63 and 0.59 of KE0 by 92 and 89 us and 0.229"
    " and 0.238 by 153 and 156 us, while the heat at 153-156 us falls from 0.36 to 0.24 of KE0 and KE + IE + "
    "sigma A_CSF falls by 14 % and by 21 %: what the heat gives up with resolution the surface force's energy "
    "account takes, while the drops slow down nearly alike.  A loss that keeps its size when its mechanism "
    "changes is what Wildeman, Visser, Sun & Lohse (2016, J. Fluid Mech. 805, arXiv 1602.03782) find for fast "
    "impacts on a free-slip surface, which the symmetry plane of a head-on collision is: about half the initial "
    "kinetic energy becomes surface energy by the widest spread and the rest is lost, whatever the loss mechanism"
    " (a head loss, as in a pipe's sudden expansion); the widest spread they estimate from it agrees with "
    "experiments on head-on drop collisions, among others.  The heat at the widest in the tables, 0.30-0.43 of "
    "the energy available (0.45 of KE0 at We 46.7 and 16 across), is of that size, so it need not be the scheme's"
    " error it was taken for, nor what keeps the head-on runs from separating; Lamb's yardstick, an oscillation's"
    " viscous damping, is the wrong comparison for an impact.  Not measured: the drops' true surface area (sigma "
    "A_CSF is the colour gradient's, which also counts the interior's noise), without which the energy stored at "
    "the widest, which drives the recoil, is not known.", "",
    "Later on 2026-12-21, a geometric area for it, the convex hull of the particle centres pushed out by half a "
    "spacing (each drop alone at the start, 2 x 4 pi R^2 to 1-3 %; the merged drop after the neck has filled, a "
    "flattened, convex body): sigma A_hull at 16 across runs 39.6 M at the start, 42.6 M at 100 us and 53.9 M at "
    "175 us against sigma A_CSF's 39.2, 36.2 and 46.7 M, so on the disc, 1.5-1.8 supports thick, the colour "
    "gradient counts 13-15 % too little area, and KE + IE + sigma A_hull falls by only 6 % of its start by 175 "
    "us: at 16 across the heat is the loss.  At 32 across sigma A_hull and sigma A_CSF agree within 3 % from 18 "
    "us on (40.3 M and 45.1 M at the start, 48.8 M and 49.4 M at 166 us), and yet KE + IE + sigma A_hull falls by"
    " 17 % of its start (0.28 of the energy available) by 166 us: the surface force takes the flow's energy "
    "faster than the surface stores it.  Counting both, the flow has lost 0.49 and 0.58 of KE0 by 175 and 166 us "
    "at 16 and 32 across (its kinetic energy then 0.15 and 0.20 of KE0): about the half of the paragraph above, "
    "split differently between the two.  The surface force's power, sum f . v (reference solver's CSF on the "
    "frames, as the run had it): -2.3e5 pg um^2/us^3 at 74 us and -1.7e5 at 129 us at 32 across against sigma "
    "dA_hull/dt = 1.2e5 and 1.25e5 (1.9 and 1.4 times), at 16 across -1.69e5 and -2.22e5 against 1.72e5 and "
    "1.80e5 (0.98 and 1.23 times); all of it along the colour gradient (the rest 24-195 against 2e5), and the "
    "excess at the rim: the particles beyond 0.8 of the disc's radius take -4.1e5 at 32 across and -2.5e5 at 16, "
    "the faces within half the radius give back +1.1e5 at both; it is the surface particles' own (the layer "
    "model's sources: -2.0e5 and -1.5e5; the particles with |n| h < 0.1 add 600 and -500).  So a CSF that holds "
    "Laplace and Rayleigh on a "
    "drop drains a spreading disc's rim at up to twice the rate sigma dA/dt, and more so at the finer resolution;"
    " that is issue 17's 'surface tension that drains energy' in a collision, not yet taken apart: at the rim's "
    "equator the CSF's curvature is 1.33 and 1.28 times 2 / (rim thickness) + 1 / (disc radius) at 32 and 16 "
    "across (the particle centres 67 and 60 um apart across it, 237 and 234 um out at 74-75 us), so that excess "
    "alone does not make the "
    "difference; the rim's area weights V |n| and its particles' normal speeds are next.", "",
    "Later on 2026-12-21, the sheet rule (numerics.tension_sheet_faces, validation/capillary/REPORT.md: of the "
    "pairs with opposed unit normals those with liquid between them are left out of the curvature, so that a "
    "sheet's two faces each get their own and not a shared one of about 2 / thickness): the study's head-on "
    "run at We 46.7 (16 across, water's Oh, alpha 0.005) made again with it separated reflexively (two main "
    "drops and a satellite at 1.75 ms; heat at the widest 0.36 against 0.37 without it), where every head-on "
    "run without it had coalesced, up to We 117 at Delta 1 and 86.8 at Delta 0.5.  So the disc's recoil, not "
    "the heat, was what the squeeze took: with the faces' shared curvature the disc, thinner than the kernel "
    "support, was pulled together across its thickness and drained as it spread.  The rule became the water "
    "scheme's default (presets.WATER_NUMERICS) and the study's runs since use it; the tables above are its "
    "runs only.  The runs without it (the study's tables at commit 9ded72b, runs to 2026-12-21): head on "
    "coalescence at We 7.47, 46.7 and 117 (Delta 1) and 13.9 and 86.8 (Delta 0.5); off centre at 16 across the "
    "stretching boundary between B 0.22 and 0.32 at We 20, 0.19 and 0.29 at We 40, 0.085 and 0.285 at We 80 "
    "(Ashgriz & Poo 0.52, 0.39, 0.285), at 24 across between 0.62 and 0.72, 0.29 and 0.39, and below 0.085.  "
    "Head-on runs with the rule throw a few particles off each drop's rear pole along the axis (in the last "
    "dump at We 18.7-29.5 clusters of 1-20 particles 1.3-2.1 mm out, at 0.7-2.6 m/s against the impact's "
    "2.1-2.7): most likely the impact's pressure wave, reflected there as tension, spalls them (not measured); "
    "the reduced sound speed makes that wave's pressure rho c0 U / 2 five times the dynamic pressure rho U^2, "
    "and the tension limit lets the liquid part at rho U^2.  Left alone: they are counted as satellites and do "
    "not change an outcome, though they widen the snapshots' view.", "",
    "Later on 2026-12-21, off centre with the rule at We 40 (16 across): B 0.191, the first bracket's lower end, "
    "which coalesced without the rule, separates into two main drops, and issue 18's classifier names it a "
    "stretching separation, but its snapshots show the merged drop turning about half a turn before it "
    "splits, each main "
    "drop holding both drops' liquid: a near-head-on reflexive separation more than a graze.  Above the head-on "
    "threshold Ashgriz & Poo's map has reflexive separation at small B too, with coalescence only in a band "
    "between it and the stretching boundary; the bisection in B assumes coalescence below the boundary, so at "
    "We 40 and 80 its lower end has to lie in that band (their reflexive boundary in B is not in "
    "lammps_drops.experiments yet), and the classifier's 'past the other along the impact' cannot tell the two "
    "apart once the merged drop has turned.  Left for the next session: the study's walk goes on down to "
    "B 0.05.", "",
    "2026-12-22, the outcome rule.  At We 40 and B 0.191 (16 across) the drops stay one body from about 90 to "
    "1,000 us, turning about a right angle, then split across the impact into two main drops; the rule used until "
    "then (which side of the other the smaller drop's main drop ends on) called that a stretching separation by "
    "12 um out of the 631 between the main drops.  A rule on the liquids' relative velocity along the impact (a "
    "separation reflexive once it turned back below -0.05 U) was tried first: -0.18 U head on at We 29.5, -0.09 U "
    "at B 0.191, +0.13 U at B 0.591, but -0.04 U at B 0.491, a plain graze whose ligament all but stopped the drops "
    "before it broke: too close to call.  The rule kept reads positions: the largest, over the run, of the smaller "
    "drop's liquid's centre of mass past the larger's along the impact, in mean radii, is -0.20 head on at We "
    "29.5, +0.12 at B 0.191, +3.1 at B 0.491 and +9.3 at B 0.591 (and +1.27 in the coalescence at B 0.391, an "
    "elongated body that turned without splitting); above 1 a separation is a stretching one.  So B 0.191 is a "
    "reflexive separation, above Ashgriz & Poo's reflexive boundary at We 40 (B_r 0.139, "
    "lammps_drops.experiments.ashgriz_poo_reflexive_b, now drawn on the map), and the first bracket at We 40 holds.  "
    "The four runs whose names could change (the separations: B 0.191 and 0.591, head on We 29.5 and 46.7, "
    "whose largest pass is -0.13) were run again and gave the recorded numbers (to every digit, but the Mach "
    "number at B 0.591 in the 8th: round-off of a run made at another commit); the head-on coalescences are the "
    "record's rows, their rule (one main drop) unchanged.  Which liquid a main drop holds says little in this "
    "scheme: particle shifting interleaves the two drops' particles through the merged drop within 0.4 ms, and "
    "the main drops hold 58 and 42 % of the smaller drop's particles at B 0.191, 39 and 61 % head on at We 46.7.", "",
    "2026-12-22, the We 40 bracket (16 across): B 0.391 coalescence, 0.441 and 0.491 stretching separations, so "
    "0.391-0.441 (0.416 against Ashgriz & Poo's 0.391).  Near it the separations come late: at B 0.441 the first "
    "stretch (0.7 ms) pulls back without breaking, the merged drop turns about half a turn and splits into two main "
    "drops at about 1.75 ms, one dump before the end of the run (three capillary times, 1.84 ms); at B 0.391 the "
    "merged drop is still elongated and turning at the end (radius of gyration 200 um against 146 um for a sphere "
    "of its volume, relative shape anisotropy 0.52).  A longer run could split it and move the bracket down; the "
    "outcome is the one at three capillary times, as the rule says.", "",
    "2026-12-22, We 20 (16 across): B 0.32 and 0.37 coalescence, but at 0.32 the merged drop ends as a dumbbell with "
    "a thin neck; "
    "B 0.42, 0.52 and 0.72 stretching separations, the first two late (two main drops from about 1.56 and 1.5 ms, "
    "of 1.84, after the merged drop turned).  Off centre near the boundaries the merged drop turns and splits late, "
    "so three capillary times are too short to call it: the next off-centre runs should run longer (a new "
    "run.end_time_us, so new runs).", "",
    "2026-12-22, six capillary times (3.7 ms) off centre, 16 across (--offcentre-capillary-times 3 6): each point's "
    "longer run continued its three-capillary-time run from the last restart file (lammps-drops extend), 12-16 min "
    "a point on one core instead of 25-30.  At We 20, B 0.32, which ended as a dumbbell at three capillary times, "
    "splits at 1.93 ms into two main drops and 3 satellites after the merged drop has turned for 1.9 ms; its pass "
    "up to the split is +0.68, so a reflexive separation, where Ashgriz & Poo have coalescence (their reflexive "
    "boundary at We 20 is B 0.017).  B 0.37 is still one drop (7 satellites), so at We 20 the boundary stays "
    "0.37-0.42, now with a reflexive separation below it.  We 40 B 0.191 is still a reflexive separation, but "
    "counted over the whole run its pass had grown from +0.12 to +0.41 by 3.7 ms: after the split the main drops, "
    "holding 0.55 / 0.44 of the smaller drop's particles, fly apart, and the difference of the label centres is "
    "their separation times 0.11.  A long enough run would have named that split stretching, so since this change "
    "the pass counts up to the split only (regime.split_frame; analysis version 5); the runs on disk keep their "
    "names (up to the split, reflexive at most +0.68, stretching at least +1.58).  Which way the liquids went "
    "cannot be read from the particle labels once a merged drop has turned for a millisecond: at We 20 B 0.32 the "
    "main drop holding more of the smaller drop's particles (0.64 against 0.38) ends 4.1 mean radii behind the "
    "other along the impact, moving back at 0.15 U, while following the merged body's long axis frame by frame "
    "(a scratch script) counts more than a full turn, which its angular momentum (1.3-2.5 rad/ms for a body of its "
    "size, 150-290 degrees over 1.9 ms) does not allow: neither is a tracer.  A colour that the shifting carries "
    "with the liquid (corrected by dr . grad c) would be one; not built.  We 80, run to six capillary times only "
    "(each point 50-75 min on one core beside three others): B 0.085 coalescence with 8 satellites, where Ashgriz & "
    "Poo have reflexive separation (below their B_r 0.206), B 0.285 and 0.485 stretching separations (+1.80 and "
    "+4.80), so the boundary lies in 0.085-0.285; the next bisection point, B 0.185, was started and cut off at the "
    "session's end (where runs/ is kept, the study resumes it from its last restart file).", "",
    "Later on 2026-12-22 (a second session): the plugin's passes besides the pair loop (viscous stress, surface "
    "tension, shifting) now share one record of each pair per step, with results byte-identical "
    "(validation/performance/REPORT.md); We 80 B 0.185's last segment ran 15,163 steps in 476 s on one core "
    "beside another run, 32 steps/s against 16 before.  We 80 bisected on at six capillary times: B 0.185 "
    "coalescence (1 satellite), B 0.235 a separation (two main drops from 3.12 ms, after the merged drop turned; "
    "pass +0.84, so reflexive by the rule), so the stretching boundary lies in 0.235-0.285, 0.26 against Ashgriz & "
    "Poo's 0.285, and any separation begins between 0.185 and 0.235.  Whether 0.235 is reflexive or stretching the "
    "labels cannot say: its main drops hold 0.53 / 0.47 of one drop's particles.  How the labels mix, measured "
    "as the share of each drop's particles on its own side of the plane midway between the two label centres "
    "(1 while they are apart; for equal drops head on that plane is the symmetry plane, which no liquid "
    "crosses): at We 80 B 0.235 0.70 at 92 us and 0.65-0.67 from 184 us to 3.6 ms; head on at We 29.5 0.84, 0.71, "
    "0.67 and 0.63 at 92, 184, 276 and 367 us, then 0.63; grazing at We 80 B 0.485 0.81 at 92 us, then "
    "0.82-0.83.  So the labels mix in the impact, within the first 0.1-0.2 ms, while the drops flatten against "
    "each other, and not afterwards.  The first 0.74 ms of B 0.235 made again with a dump every 37 us gave, with "
    "XSPH (numerics.xsph_eps 0.5), 0.94, 0.78, 0.67 and 0.66 at 37, 74, 111 and 148 us, and without particle "
    "shifting the same four values, 0.66-0.68 after: neither is the cause, so the earlier paragraph's remedy, a "
    "colour carried through the shift, "
    "would not help; the particles pass through the contact plane with the flow's own velocities (the artificial "
    "viscosity, which stops it, makes more heat: alpha 0.2 left 0.02 across the plane on 2026-12-21).  The "
    "outcome's count of main drops does not depend on the labels; its reflexive / stretching name does, by a "
    "pass read from centres that mixing pulls together.  Head on at Delta = 0.5 (19,186 particles, 16 across the "
    "150 um drop; effective Oh 0.0096 at the smaller drop, with the sheet rule, first runs): We 13.9 and 86.8 "
    "coalesce at the end, 0.65 ms, three capillary times of the smaller drop, and so does We 34.7 (run ahead of the "
    "bisection, Mach 0.22 in its dumps), so the first bracket does not hold and the point past it, We 217 "
    "(34,865 steps), was not started.  But that end is one capillary time of the larger drop (0.61 ms), whose "
    "liquid makes most of the merged drop: at We 86.8 the merged drop's longest rms axis over its shortest grew "
    "to 4.8 by the end (4.7-4.8 over the last 0.15 ms), against 3.1 falling to 2.5 at We 34.7 and 2.7 falling "
    "to 2.2 at 13.9, so We 86.8 may still split.  For Delta 0.5 the outcome time should follow the larger drop "
    "(not done: the runs' end is the preset's); an extension of the We 86.8 run to 1.84 ms, three capillary "
    "times of the larger drop, was started at the session's end (lammps-drops extend, runs/collisions-study/"
    "headon-r0.5-we86.8-ppd16-oh0.00962-a0.005-to1837us, 62,725 steps, about 2.5 h on one core).", "",
    "Later on 2026-12-22 (a third session): the second session's commits did not land, and its runs/ folder went "
    "with its checkout, the We 86.8 extension too (about 28,900 of its 62,725 steps done); its code was "
    "committed again as it was (the rows it made cite its commits 167d101 and 24a558f, which are not in this "
    "history: the same code is 12b2ed4 and the commit after it).  The binary preset now runs three capillary "
    "times of the larger drop (1.84 ms at 300 um; for equal drops the same end and the same scenario hashes "
    "as before), so the Delta 0.5 rows above are new runs and the 0.65 ms ones are not the study's.  We 86.8 "
    "to 1.84 ms (62,725 steps, 2 ranks, 5,263 s): a reflexive separation, the merged drop split by the dump "
    "at 643 us into main drops of 14,361 and 4,756 particles (the smaller drop has 2,109, the larger 17,077) that "
    "stayed apart to "
    "the end, the smaller drop's liquid never past the larger's (largest pass -0.33 mean radii), 4 satellites, "
    "Mach 0.09 in the dumps.  The earlier run (1 rank, a dump every 32 us) still had one main drop at 650 us, "
    "its end, with the merged drop's long rms axis 4.8 times its short: the neck pinched within a few us of "
    "that time, where runs on 1 and 2 ranks, which sum in another order, may part.  So at Delta 0.5 the "
    "study's first bracket's top end separates, as Ashgriz & Poo's 34.7 says it should.  Its low end, We 13.9 "
    "(26,754 steps, 2 ranks, 2,595 s), coalesces: one drop of all 19,186 particles, no satellite, its long rms "
    "axis 1.5-2.2 times its short over 0.92-1.19 ms as it oscillates, Mach 0.08.  Its outcome is read at its "
    "last dump, 1,746 us, not at its end, 1,837 us: a dump every round(91.9 us / dt) = 1,338 steps leaves the "
    "twentieth after the last step (left alone: every run's row is its last dump's, t_end_us).  So the first "
    "bracket holds, 13.9-86.8 around Ashgriz & Poo's 34.7, and the next bisection point is We 34.7 (44,436 "
    "steps, about 65 min on 2 ranks: not run, it did not fit the session).", "",
    "Later on 2026-12-22 (a fourth session, whose machine kept the third's runs/ folder): We 34.7 at Delta 0.5 "
    "(44,436 steps, 2 ranks, 4,273 s, 10.4 steps/s at 19,186 particles) coalesces: one main drop of 19,168 "
    "particles at the end, no satellite, largest pass +0.02 mean radii.  The merged drop stretches along the "
    "impact to a radius of gyration of 177 um at 459 us (1.47 times a sphere's of its volume; relative shape "
    "anisotropy 0.57), pulls back to 126 um by 735 us and oscillates on (anisotropy 0.39 at 1,194 us, 0.21 at "
    "the end), where at We 86.8 the same stretch had split by 643 us.  Its Mach 0.22 in the dumps (0.08-0.09 "
    "in the other two) is one particle of the smaller drop, thrown off by 276 us and flying at 11.2 m/s "
    "(2.7 U) to the end, 18 mm out: a spalled particle as in the sheet rule's paragraph above, counted in no "
    "fragment.  So at 16 across the Delta 0.5 threshold lies in 34.7-86.8, its geometric middle 54.9, +58 % "
    "from Ashgriz & Poo's 34.7, beside +41 % at Delta 1 (23.5-29.5 against 18.7): at both size ratios the "
    "16-across threshold lies above the experiment's by more than the issue's 25 %, and at Delta 0.5 the "
    "bracket (a factor 2.5) is still too wide to say by how much.  The next bisection point, We 54.9, is "
    "53,485 steps (about 85 min on 2 ranks).", "",
    "Later on 2026-12-22 (the fourth session), the first resolution check (--check-ppd 32): the Delta 1 "
    "bracket's lower end, We 23.5, at 32 across (34,154 particles, 25,885 steps, 2 ranks, 4,188 s, 6.2 steps/s, "
    "a CI dry run beside it for 19 of its 70 min) coalesces as at 16 across: one drop of 34,153 of the 34,154 "
    "particles, no satellite (at 16 across 5 fragments, 4 of them satellites), largest pass -0.38 mean radii, "
    "Mach 0.15.  The merged drop stretches along the impact twice without breaking: 676 um long at 643-735 us "
    "(1.8 diameters of a sphere of its volume), a disc 209 um thick and about 490 um across at 1,102 us, and "
    "645 um long again at 1,561 us.  Its physical Oh is 0.0051 against 0.0035 at 16 across (the effective one "
    "water's 0.0068 at both: half the artificial viscosity), and its heat at the widest 0.23 of the energy "
    "available against 0.34.  So doubling the resolution did not bring the Delta 1 threshold below 23.5, +26 % "
    "from Ashgriz & Poo's 18.7: at 32 across the issue's 25 % is not met whatever the upper end gives.  The "
    "upper end, We 29.5 at 32 across (25,998 steps, about 62 min on 2 ranks), says whether the threshold moved "
    "up: started at the session's end and cut off there (its restart files, every 2,600 steps, the first at "
    "184 us, let the next session continue it where the machine keeps runs/).", "",
    "Later on 2026-12-22 (a fifth session): the upper end, We 29.5 at 32 across, coalesces too, where at 16 across "
    "it separated reflexively.  Continued from restart.2600, it stopped at step 5,217 (369 us) on the Mach guard, "
    "then 0.3: when the retracting disc's liquid meets at the centre the dump at 367 us has 7.4 m/s there (2.8 U) "
    "and the densest particle at 1.11 rho0 (1.01-1.04 on every other thermo row), and one particle is thrown out at "
    "9.98 m/s (3.75 U, Mach 0.33) to fly on alone, 14 mm out by the end, counted in no fragment.  The guard is a "
    "check, not a change to the run (out of the scenario hash), so the study's runs now stop at Mach 0.5 "
    "(MACH_LIMIT) and the run went on from restart.5200 under it (4,110 s for its last 20,798 steps on 2 ranks, a CI "
    "dry run beside it for 18 min).  One main drop of 34,120 of the 34,154 particles, one satellite of 12-19 "
    "particles thrown off one end of the merged drop along the impact (2 mm out at the end), largest pass -0.38 mean "
    "radii, heat at the widest 0.25 against 0.35 at 16 across.  The merged drop stretches to 646 um along the impact "
    "at 827 us (676 um at We 23.5), pulls back into a disc 210 um thick and 464-522 um across at 1,194 us, and "
    "stretches again to 592 um at 1,562 us without breaking.  So at 32 across the threshold moved up past the whole "
    "16-across bracket: above 29.5, more than +58 % from Ashgriz & Poo's 18.7 (16 across: 26.3, +41 %).  With less "
    "heat at the finer resolution (0.25 against 0.35, the artificial part of the viscosity halved and the physical "
    "part raised to keep the effective Oh) the merged drop still does not split, and at We 29.5 it stretches no "
    "further than at 23.5: what the finer resolution changes that keeps it together is not measured.  The walk "
    "up at 32 across, We 37.1 (29.5 x 29.5 / 23.5), was started next.  A fault found on the way: the study "
    "reused the summary of the stopped run (t_end 367 us) for the finished one, since it was of the same "
    "analysis version; a summary is now made again when its status is not the manifest's or the trajectory is "
    "newer (lammps_drops.study).", "",
    "2026-12-24 (a sixth session, on a machine that had not kept runs/, so the fifth session's cut-off We 37.1 run "
    "was made again from its start): the walk up at 32 across, We 37.1 (34,154 particles, 26,125 steps, 2 ranks, "
    "8,727 s, 1.7-4.4 steps/s with scratch analyses, a 16-across run and 20 min of a CI dry run beside it) "
    "coalesces: one main drop of 34,126 of the 34,154 particles in the last dump, one satellite, largest pass -0.34 "
    "mean radii, heat at the widest 0.27.  Its Mach 0.36 in the dumps is one particle thrown out of the merged drop "
    "by 459 us, flying at 10.9 m/s (3.65 U) to 15.7 mm out by the end, counted in no fragment (the study's guard is "
    "0.5).  So at 32 across the Delta 1 threshold is above 37.1, more than +98 % from Ashgriz & Poo's 18.7 (16 "
    "across: 26.3, +41 %): it moved further up, and the walk's next point is 46.7 (about 75-90 min on 2 ranks).  The "
    "16-across We 29.5 run made again on one rank (1,012 s beside it) gave its recorded row (reflexive separation, 5 "
    "fragments with 3 satellites, largest pass -0.20, Mach 0.15, heat at the widest 0.35).  Why the finer resolution "
    "keeps the merged drop together, on the two runs' dumps (scratch scripts; D0 = 300 um; length: the main body's "
    "along the impact, width: across it): at 16 across and We 29.5 the merged drop is 783 um long at 459 us and 805 "
    "um (2.68 D0) at 827 us, its waist thinning to 142 and 82 um at 827 and 918 us before it splits by 1,010 us; at "
    "32 across and We 37.1 it is 507 um long at 459 us and at most 635 um (2.12 D0, at 735 us), its narrowest slice "
    "270-290 um, a fat column without a waist, and by 1,102 us a disc again (472-531 um across).  Its recoil is "
    "weaker: when the disc's liquid meets at the centre (367 us) the kinetic energy is 0.40 of the impact's at 16 "
    "across (We 29.5) and 0.17 at 32 (We 37.1), though both discs are as wide at the widest (597-607 um at 184 us).  "
    "Not for more heat: the internal energy's rate (thermo) against water's own viscous dissipation, 2 mu e:e V with "
    "mu 1 mPa s on each dump's velocity field (its first-order consistent gradient), is 1.27 and 1.38 at 92 and 184 "
    "us at 32 across (5.3 and 2.1 at 16 across), 2.3-2.4 at 276 and 367 us (1.8 and 2.5 at 16), and 0.7-1.1 while "
    "the 16-across drop stretches.  What is missing is energy that is neither heat nor surface: KE + IE + sigma "
    "A_hull (A_hull the convex hull of each body pushed out by half a spacing; at 184, 276 and 367 us the surface "
    "force's dilation integral -sum_i f_i . (x_i - c) / (2 sigma), the area for an exact CSF by Minkowski's formula, "
    "is that hull's to 2 % at 32 across, and 1.005, 1.04 and 0.92 times it at 16) is 0.88, 0.86 and 0.83 of its "
    "start at 32 across (0.82 at 367 us with the dilation integral's area) against 0.99, 0.95 and 0.96 at 16 (0.99, "
    "0.97 and 0.90 with it): by the widest spread the 32-across run has lost 0.27 of the impact's kinetic energy "
    "(8.6 M pg um^2/us^2).  At 92 us the body, a lamella wider than the caps it joins, is not convex, the hull "
    "undercounts its area and the dilation integral is 1.15 times it, so when within the first 184 us the energy "
    "goes is not known.  The thermo's own KE + IE + pe (pe = sigma A_CSF, the colour gradient's area) says less "
    "about it: A_CSF also counts the interior's colour-gradient noise, 14 % of it at the start at 32 across (6 % at "
    "16; the relaxed packing), which the particle shift takes out within about 0.1 ms with no force doing work: at "
    "92 us the shift's rate of change of sigma A_CSF, -6.3e4 pg um^2/us^3 (89 % of it from shifting the particles "
    "whose smallest moment eigenvalue is at least 0.95, the interior), is the ledger's rate between the thermo rows "
    "around it, -6.5e4, while along the particles' velocities the force's power and sigma dA_CSF/dt agree to 2 %.  "
    "On a constructed disc (300 um to the rim, 64 um thick with a rounded rim; hcp jittered by 0.05 spacings) under "
    "a smooth biaxial extension v = a (x, y, -2z), the force's power is 1.055 times sigma dA/dt of the exact shape "
    "at 32 and 48 across (0.79 at 16, where A_CSF even falls as the sheet thins): a disc of the same thickness in "
    "spacings and a third of its radius in spacings (10 to the rim against 32) gives 1.004-1.012, now a test "
    "(tests/test_tension.py, where the level sets' "
    "curvature gives 1.25): for a smooth flow on a smooth body the CSF is consistent at 32 across, so the "
    "collision's loss lies in what that case lacks (the disorder, the lamella's junction with the caps, the flow's "
    "particle-scale part); not found.  For scale, off centre a merged drop separates by stretching once its length "
    "passes about 3.3 drop diameters (Al-Dirawi et al. 2021, J. Fluid Mech.; Baumgartner, Brenn & Planchette, arXiv "
    "2110.00333, an aspect ratio of 3.25), and Planchette et al. (2017, J. Fluid Mech. 814) model head-on "
    "fragmentation by a critical aspect ratio too: the 16-across split came at 2.68 D0.", "",
    "2026-12-24, later (a seventh session): the loss found, in part.  A marching-cubes area of the colour field's "
    "0.5 level (grid half a spacing; the two drops at the start 1.5 % under the exact spheres at 32 across, 4.4 % "
    "at 16; on the constructed disc its rate is 0.97 of the exact) counts a non-convex body's surface, so KE + IE + "
    "sigma A_mc is the energy account at every dump: at 92, 184, 276 and 367 us it is 0.923, 0.886, 0.887 and 0.857 "
    "of its start at 32 across (We 37.1) against 0.988, 0.939, 0.931 and 0.905 at 16 (We 29.5), so most of the "
    "32-across deficit is made in the first 92 us.  There the surface force's power, -1.70e5 pg um^2/us^3 (the "
    "thermo's d(KE + IE)/dt around it, -1.65e5), is 1.40-1.43 times sigma dA_mc/dt along the particles' velocities "
    "(1.19-1.22e5); the rim beyond 200 um from the axis takes 1.35 times its share, the caps 1.08 (16 across at 92 "
    "and 184 us: 0.81 and 1.13).  Under a smooth extension of the same frame it is still 1.28 and 1.14, but the same "
    "shape refilled with hcp points (jittered by 0.05 spacings, filled to the colour level that keeps 34,154) gives "
    "1.065 and 1.042: the excess is the particles' disorder, not the shape, and on the rim the disordered layer's "
    "curvature is 20 % above the refilled lattice's (median 0.0322 against 0.0269 per um).  A ball jittered by 0.1 "
    "spacings shows why it grows with resolution: its curvature is 20-23 % above the lattice's at 16 spacings' "
    "radius (a 300 um drop at 32 across) and 6-7 % at 8 (16 across).  The unit normals of a disordered layer are "
    "noisy, more so with depth, and the divergence reads their shortening mean as curvature of order noise^2 / h "
    "(docs/equations.md, 'Smoothed normals').  The particle shift is not the sink: without it (shifting 0, 0-184 us "
    "at 32 across) the account is 0.932 and 0.837 at 92 and 184 us, as the disorder grows unchecked.  The remedy, "
    "numerics.tension_smooth_normals (the curvature from the same-side Shepard average of the colour gradient; "
    "off in the presets, so that every recorded run keeps its hash), takes that ball's excess to 1.5-2 % and the "
    "first dump's power to 0.97 times sigma dA_mc/dt.  The 32-across We 37.1 run made again with it (2 ranks, "
    "extended in pieces with lammps-drops extend) keeps KE + IE + sigma A_mc at 0.956, 0.932, 0.919 and 0.893 of "
    "its start at 92, 184, 275 and 367 us, within 0.012 of the 16-across run's from 184 us on (0.032 under it at 92 "
    "us); its kinetic energy at 367 us is 0.22 of the "
    "impact's (0.17 before), and it stretches further: 570, 667 and 760 um long at 459, 551 and 642 us (before: "
    "497, 537 and 582, at most 635).  It split between 1,009 and 1,028 us (its neck, across the narrowest, 130 um at "
    "899 us, 80 at 954 and 20 at 1,009; the 16-across run without the smoothing split by 1,010 us), and "
    "`lammps-drops analyze` names it reflexive separation at 1,101 us: two main drops (17,320 and 16,775 particles, "
    "joined within 1.5 spacings), two satellites, the smaller drop's liquid never past the larger's (largest pass "
    "-0.32 mean radii), Mach 0.41 at most (the study's guard 0.5); 4,045 s to 1,102 us on 2 ranks (14 min of it "
    "beside the test suite), not the study's 1,837 us, so it is not a row of the tables.  So with the bias removed "
    "the 32-across threshold is below 37.1, where "
    "without the smoothing it was above: the threshold's climb with resolution (26.3 at 16 across, above 37.1 at 32) "
    "was in part this bias.  A 32-across run at We 29.5 with them (the same to 1,102 us) stretches to 739 um (2.46 "
    "D0) at 808-845 us, its neck narrows to 140 um at 882-900 us and then widens again (161, 183, 201 and 208 um at "
    "919, 955, 1,010 and 1,029 us), one body of 34,133 particles, and `lammps-drops analyze` names it coalescence at "
    "1,101 us (no satellite, largest "
    "pass -0.36, Mach 0.41 at most; 3,477 s on 2 ranks), so with the smoothing the 32-across threshold lies between "
    "We 29.5 and 37.1 (33.1, +77 % from Ashgriz & Poo's 18.7), and the climb from 16 across remains in most part "
    "(below).  The study made again with --smooth-normals "
    "(validation/collisions/smooth-normals/REPORT.md: the same five points at 16 across, 247-358 s each on 2 ranks, "
    "the heat at the widest 0.33-0.37, 0.33-0.36 without) brackets the 16-across head-on threshold between We 18.7 and 23.5 "
    "(20.9, +12 % from Ashgriz & Poo's 18.7; 26.3, +41 %, without): We 23.5 separates reflexively with the "
    "smoothing and coalesced without it, so the bias moves the threshold at 16 across too, where the jittered "
    "ball's excess is 6-7 %.  The smoothing so lowers the threshold at both resolutions, and from 16 to 32 across it "
    "still climbs "
    "from 20.9 to 33.1: what else moves it with resolution is not found.  The off-centre boundaries and Delta 0.5 "
    "are still to be made again with it, and every threshold at 32 (as study rows) and 48 across.", "",
    "2026-12-24, later still (an eighth session): what else moves the threshold with resolution, by elimination "
    "(smoothed normals throughout; scratch runs, not rows of the tables).  The viscosity's split: the artificial "
    "viscosity's share of the effective Oh halves from 16 to 32 across (it goes as h), and the oscillating drop "
    "(validation/capillary/REPORT.md, section 2c) is damped by it like 0.50-0.54 of the estimate the effective Oh "
    "counts, so at the same counted Oh the 32-across runs are the more viscous (0.88 against 0.75 mPa s, the "
    "artificial part counted at half).  At 16 across with alpha 0.0025, so that the physical viscosity is the "
    "32-across runs' 0.754 mPa s, We 23.5 still separates reflexively (4 fragments, 2 satellites, largest pass "
    "-0.22, Mach 0.14; 584 s on 2 ranks).  The particle shift's strength: at 16 across with A = 4 (twice the "
    "preset's), We 23.5 separates too (3 fragments, 1 satellite, largest pass -0.26, Mach 0.13); and the shift "
    "moves the particles alike at both resolutions: the positions' change between two dumps less the velocities' "
    "(trapezoidal) part is rms 1.8, 1.4 and 0.9 um in 18.4 us at 18-37, 184-202 and 367-386 us at 32 across (We "
    "29.5), 0.8 um in 11 us at 22-33 us at 16 across (the same point run to 400 us, dumping that often), on "
    "relaxed packings as uniform at the start (the interior's kernel density varies by 1.5-1.6 % at both, the "
    "nearest-neighbour distance by 0.024-0.026 spacings).  The "
    "experiment's Ohnesorge number: Ashgriz & Poo's water drops have Oh "
    "about 0.003, the study's runs water's own at 300 um, 0.0068; a 32-across run at Oh 0.003 (alpha 0.005, the "
    "physical part Oh 0.0013, 0.196 mPa s) and We 23.5, to 1,102 us (3,351 s on 2 ranks), coalesces: one main "
    "drop of 34,058 particles, 4 satellites of 18-21, largest pass -0.35, Mach 0.24; it stretches to 700 um "
    "(2.33 D0) at 880 us, its neck never under 195 um, and pulls back to 561 um by 1,102 us.  So at the "
    "experiment's own Oh too the 32-across threshold lies above We 23.5, beyond the issue's 25 %, where at 16 across the "
    "threshold does not move (validation/collisions/oh0.003/REPORT.md: the study's bisection at Oh 0.003, alpha "
    "0.0025, smoothed normals, 214-374 s a run on 2 ranks: 18.7-23.5, 20.9, as at water's Oh at 300 um; its "
    "coalesced drops shed 8-9 satellites of at least 5 particles at We 7.47 and 18.7, 1 and 0 at Oh 0.0068).  What "
    "does differ is the disc's central film.  At 32 across (We 29.5, the smoothed run of the paragraph above) the "
    "disc spreads to 284 um from the axis (the particles' centres; 304 um at 16 across) and its centre thins to "
    "3.0-3.6 spacings (28-34 um) from 257 to 331 us, then opens a hole, 44 um in radius at 367 us, that closes by "
    "404 us (so do the We 37.1 and the Oh 0.003 runs, by 331 us); at 16 across the centre stops at 3.0 spacings "
    "(56 um) at 276 us and thickens again without a hole.  The recoil's kinetic energy peaks at 0.35 of the "
    "impact's at 419-441 us against 0.48 at 367 us at 16 across; the heat made while the disc pulls back, 0.155 "
    "of the impact's kinetic energy from 257 to 441 us at 32 across against 0.069 from 276 to 367 us at 16, comes "
    "for more than half from the particles within a third of the disc's radius of the axis: 53 % from 2 % of the "
    "particles at 32 across (0.082), 57 % from 6 % at 16 (0.039).  The hole is the tension limit's: the same run "
    "continued from its restart file at 184 us to 460 us without the floor (its table and cavitation density) "
    "keeps the film whole, its density falling to 0.93 rho0, and its recoil peaks at 0.37 (0.35 with the floor); "
    "without the particle shift from 184 us, the hole as before and 0.325.  Neither the hole, nor the shift after "
    "184 us, nor the viscosity's split, nor the comparison's Oh is what holds the 32-across drop together, then; "
    "what is left to take apart is the heat that the thin centre of the disc makes as it pulls back, twice the "
    "16-across run's.", "",
    "2026-12-25 (a ninth session): that heat taken apart, and where the rest of the recoil's energy goes "
    "(validation/collisions/BUDGET.md, regenerated by validation/collisions/budget.py: We 29.5 head on, "
    "smoothed normals, water's Oh, alpha 0.005, 16 and 32 across to 460 us with run.heat_by_term, the plugin's "
    "heating split by term, and the surface area measured as the 0.5 level set of each run's colour field on one "
    "4.69 um grid).  From the start to the widest spread (253 us at both) the heat falls from 0.46 to 0.36 of the "
    "impact's kinetic energy KE0: the pressure work that the density's regularisers keep (its elastic part never "
    "above 0.006 KE0) halves, 0.288 to 0.138, the artificial viscosity's 0.071 to 0.039, while the viscous "
    "stress's doubles, 0.096 to 0.185 (its viscosity 0.508 and 0.754 mPa s).  The pressure work's heat is no "
    "one regulariser's: at 16 across to 460 us it is 0.344 KE0, 0.298 without delta-SPH, 0.332 without the "
    "re-initialisation, 0.341 without the tension floor and its cavitation density, and without all three the run "
    "runs away (Mach 0.48).  From the widest to the recoil's peak (369 us at 16 across, 436 at 32) the heat is "
    "0.077 against 0.147 KE0, pressure work 0.045 against 0.073 (0.041 and 0.060 of it within a third of the "
    "disc's radius of the axis: the liquid converging there, and at 32 across the hole's rim closing) and viscous "
    "stress 0.021 against 0.063; and the surface force returns as work (the change of KE + IE, which only it "
    "changes) 0.98 of the surface energy the level-set area gives up at 16 across (0.492 KE0), 0.75 of it at 32 "
    "(0.591): a quarter of what drives the recoil, 0.15 KE0, goes nowhere at 32 across.  The recoil's kinetic "
    "energy peaks at 0.48 and 0.36 KE0.  What holds the 32-across drop together, then, is first the surface "
    "force's energy error in the retraction, which grows with resolution (0.98 to 0.75), then the heat its "
    "thinner, faster flow makes.  With the raw normals (the preset's; validation/collisions/budget-raw-normals/"
    "BUDGET.md) the CSF takes 1.66 and 2.52 times the surface energy gained while the disc spreads (smoothed: "
    "1.53 and 1.59) and returns 0.85 and 0.78 of it in the retraction, the recoil peaking at 0.41 and 0.30 KE0: "
    "the smoothing mends the spreading and, at 16 across, the retraction, but not the 32-across retraction.  "
    "Both point at a surface force that conserves energy by construction (the negative gradient of the surface "
    "energy the plugin already reports, sigma lambda sum_i V_i |n_i|), not at another knob of the CSF.",
    "2026-12-25 (a tenth session): two surface forces that conserve KE + IE + their surface energy by "
    "construction, both built in the plugin and the reference solver, both failed, and neither is on main (the "
    "git branch experiment/energy-surface-forces keeps them, with the runs' reports).  First the gradient of "
    "the surface energy sigma lambda_v sum_i V_i phi(|g_i|) (g the colour gradient, phi a smooth ramp that "
    "counts |g| h >= 0.2 in full, so that the disordered interior's |g| h of about 0.04 is not area: a relaxed "
    "ball's plain sum is 0.975 and 1.112 of 4 pi R^2 at 16 and 32 across, the ramped one 0.961 and 1.014).  "
    "With V = m / rho0 it is a function of the positions, but it falls as the liquid expands, and a resting "
    "10 um drop's pressure came out 0.13 of 2 sigma / R; with V = m / rho and the volumes' rates from the "
    "continuity equation the force gains a central pair part, an isotropic tension of about sigma / h in the "
    "surface layer, and its power is -dE_s/dt to 1.4e-9 (finite differences), the two engines agreeing to "
    "1e-15.  KE + IE + E_s then holds to 3e-3 over 2 us on an oscillating drop, but the particles pair up "
    "under that tension (an 8 um drop at 12 across: median nearest neighbour 0.055 um from 0.666 um, E_s down "
    "30 %; Monaghan's artificial stress on it, in the reference solver, halved the pairing, no more), a "
    "resting drop's pressure is 1.7-2.1 x 2 sigma / R in shells of +-50 kPa, and the head-on collision at "
    "We 29.5, 16 across, falls apart (level-set area 5.4e5 to 9.1e5 um^2 without particle shifting; with it, "
    "1.1 KE0 of pressure-work heat by the widest spread).  Then a pair force with a potential, s V_i V_j "
    "cos(3 pi r / 2H) (Tartakovsky & Meakin 2005's form: repulsive inside H/3, so pairs do not collapse), s "
    "from a flat surface's continuum energy, its bulk cohesion (-7.056 sigma / H) balanced by a background "
    "pressure: KE + IE + pe holds to 2.1e-4 on an oscillating drop (the CSF: 6.8e-3), but a resting drop's "
    "pressure is 0.41 and 0.61 of 2 sigma / R at 16 and 24 per diameter (the continuum background "
    "over-compensates the discrete cohesion), and an l = 2 drop does not oscillate: its packing bears shear "
    "like a soft solid (d creeps from 0.04 to 0.004 at 16 per diameter and stays at 0.013 at 24, over three "
    "Rayleigh periods).  In the head-on collision (budget.py --tension-model pairwise --shifting 0 on the "
    "branch) its energy follows 0.50 and 0.31 of the level-set area's change at 16 and 32 across, so the disc "
    "spreads wider (sigma dA +0.55 and +0.67 KE0 against the CSF's +0.30) and recoils with 0.25 and 0.11 KE0 "
    "(CSF 0.48 and 0.36); particle shifting, which moves particles without work, added 0.53 KE0 of energy by "
    "373 us.  So conserving energy is not enough: each discrete energy also has to stay an area of a liquid "
    "under the flow's disorder, which neither did; the CSF stays, and its retraction deficit at 32 across is "
    "still the open lead.  It is not the curvature's referral to the surface: with each level set's own "
    "curvature (budget.py --set numerics.tension_curvature=level, validation/collisions/budget-level/BUDGET.md) "
    "the CSF returns 1.01 and 0.74 of the surface energy given up in the retraction at 16 and 32 across (with the "
    "referral 0.98 and 0.75), takes 3.59 and 2.93 times what the spreading gains (1.53 and 1.59), and the recoil "
    "peaks at 0.36 and 0.28 KE0 (0.48 and 0.36).  Nor is it the sheet rule: with every pair in the curvature "
    "(--set numerics.tension_sheet_faces=false, validation/collisions/budget-allpairs/BUDGET.md) the retraction "
    "returns 0.52 and 0.70, the recoil 0.26 and 0.31 KE0: the rule mends the 16-across retraction (0.52 to "
    "0.98) and barely the 32-across one (0.70 to 0.75).", "",
    "2026-12-25 (an eleventh session): where the 32-across retraction loses the surface energy, the disc's thin "
    "centre.  Between successive dumps the CSF returns 0.63-0.69 of the level-set area's energy from 276 to 390 us "
    "at 32 across (0.81 from 344 to 367 us, 0.87-0.94 after it, the centre filled again) against 0.92-1.03 from "
    "253 to 368 us at 16 across (validation/collisions/budget.json's rows), and those are the dumps at which the "
    "disc's centre is thinnest: its mean thickness within a sixth of the disc's radius of the axis (BUDGET.md, "
    "now under each table) is 3.72 spacings (34.9 um) at the widest spread and 1.09 (10.3 um) at 344 us at 32 "
    "across, 3.84 (71.9 um) and 2.40 (45.1 um) at 299 us at 16.  At the widest the centre is about 3.8 spacings "
    "thick at both resolutions: its thickness follows the particles, not the flow.  A scratch split of the "
    "force's power by thirds of the disc's radius (each third's particles moved along their velocities for the "
    "level-set area's rate) put the shortfall in the inner two thirds, the outer third returning 1.08 of its "
    "share from 276 to 413 us; but the same split of a smooth body (a 300 um drop stretched 1.2 times, 24 "
    "across, under an incompressible strain) gives 1.24-1.36 by region where the whole gives 1.11 (the moved "
    "region's edge compresses the colour), so it only points.  What the force makes of a sheet that thin is now "
    "measured (validation/collisions/sheet.py, SHEET.md: a free sheet 250 um in radius with the 32-across "
    "numerics, reference solver, against the circular rim's momentum balance).  A flat sheet at rest holds "
    "0.005, 0.554 and 0.779 of its two faces' surface energy in the force's own area (lambda sum_i V_i |n_i|) at "
    "1, 2 and 3 layers, 1.00-1.02 from 4 up: a one-layer film carries no tension and a two-layer one 0.55 sigma, "
    "and the two-layer sheet pulls back at 0.77 of the rim model's speed (the share's square root, 0.74); at "
    "rest the force pulls a cut edge with 0.00, 0.69, 0.83, 0.88 and 0.95 of the continuum's 2 sigma and hoop "
    "tension at 1 to 5 layers, 0.99 and 1.02 at 6 and 8.  The "
    "3-, 4- and 6-layer sheets pull back at 1.20, 1.14 and 1.17 of it, and the 3-layer one makes 0.55 of the "
    "surface energy it frees out of nothing (4 layers 0.19, 6 layers 0.02) while its rim goes hollow and sheds "
    "a skirt of mid-plane particles ahead of it (the cross-section of a scratch rerun at 55 us; the study keeps "
    "no positions).  That is the sheet rule's: without the particle shift (--set "
    "numerics.shifting=0) the 3-layer sheet still pulls back at 1.06 and makes 0.51, with each level set's own "
    "curvature at 1.32 and 0.84, without the tension limit (a scratch run of the reference solver with the base "
    "EOS and no cavitation density) with the same energy to 0.2 % by 44.5 us while its pressure falls to -30 kPa, "
    "and with every pair in the curvature (numerics.tension_sheet_faces=false) at "
    "0.49, losing 0.10 (2 and 4 layers: 0.16 and 0.73, losing 0.76 and 0.29; scratch runs of sheet.py --layers "
    "N --set ... --out elsewhere).  So at 32 across the "
    "disc's centre becomes a film the CSF cannot hold: thinned to one layer it has no surface energy in the "
    "force while the level set still counts its two faces, and what it gives up there is not returned; at two "
    "or three layers its tension is a half to four fifths of sigma, and the sheet rule that keeps a thicker "
    "disc from being squeezed makes energy at a three-layer sheet's edge.  A 48-across run, its centre likely "
    "about 3.8 spacings at the widest too, would not escape this by resolution alone: the surface force needs a "
    "sheet's tension where a sheet is thinner than its support (the flat sheets give the share to make up) "
    "before such runs are worth their 5 h each.", "",
    "2026-12-25 (a twelfth session): the film is not whole.  BUDGET.md now gives, frame by frame, the centre's "
    "thickness beside the share of the circle within a sixth of the disc's radius of the axis that the colour "
    "field's level set covers (figures/budget-film.png).  In um the two resolutions agree to 1-3 % up to 184 us "
    "(168 and 165 um) and to 7 % at 207 us; from 230 us the finer thins faster (69 against 91 um, 35 against 72 "
    "at the widest spread), and from 276 to 367 us its level set covers as little as 0.22 of the centre (0.97, "
    "0.39, 0.28, 0.22, 0.26), whole again at 390 us; at 16 across it covers all of it in every frame.  At 276 us "
    "the 32-across centre is one layer (lambda_min 0.05, median): B's least eigenvector lies within 45 degrees "
    "of the impact axis for 99 % of its particles, the colour gradient for 37 %, so the particle shift's "
    "projection along the colour gradient kept the part of the shift across the film, and by 322 us its "
    "particles spread over 3.6 spacings along the axis.  A shift that also keeps out of B's deficient "
    "directions (numerics.shift_sheet_normal, docs/equations.md) was built in both engines.  Its first form, "
    "which used B's directions instead of the colour gradient's, kept the film whole (1.66-1.84 spacings from "
    "276 to 322 us, covered throughout), returned 0.81 of the surface energy in the retraction (0.75 without) "
    "and recoiled with 0.42 KE0 (0.36), and the run, continued to three capillary times, separated "
    "(reflexive, 26 fragments); but it shed 3.6 % of its particles as spray of fewer than 5 by 184 us and "
    "6.3 % by 460 us (0.2 and 0.3 % without; 21 % at 1,814 us): at a thin rim the colour normal points out "
    "and B's deficient direction across the disc, and the shift pushed particles out of the liquid, as it "
    "filled the film's holes.  The form kept removes B's directions beyond the colour normal only (the part "
    "along the normal is the plain projection's): the spray is gone (0.17 % at 184 us, 0.25 % at 299; at 16 "
    "across 0.19-0.59 %, against 0.14-1.42 % without, and that budget alike: the retraction returns 1.02, the "
    "recoil 0.49 KE0), and so is the whole film: the 32-across centre thins to 0.60 spacings at 299 us and its "
    "level set covers 0.19, 0.17, 0.12 and 0.02 of it from 299 to 367 us (validation/collisions/budget-sheet-"
    "shift/BUDGET.md; 0.39, 0.28, 0.22 and 0.26 without), the retraction returns 0.76 of the surface energy and "
    "the recoil peaks at 0.357 KE0 (0.75 and 0.360 without).  So no shift that keeps particles inside the liquid holds a one-layer film together, and "
    "the first form's separation at 32 across says nothing about the threshold.  What would: a film that keeps "
    "its liquid as it thins below a layer, e.g. particles split where a sheet falls below two layers, or a "
    "surface force that holds a sheet that thin.", "",
    "2026-12-25 (a thirteenth session), a surface force that holds a sheet that thin, tried in the reference "
    "solver and not kept (the git branch experiment/film-stress keeps the scripts, with their figures in "
    "validation/collisions/film_stress/NOTES.md).  The CSF carries no tension in a film one layer thick (SHEET.md: "
    "its pull on a cut edge 0.00 of 2 sigma), so the particles whose moment matrix has lambda_min below 0.35 "
    "were given the two faces' tension smeared over the film, T_i = c w_i (2 sigma / dx_i)(1 - e e^T) with e B's "
    "least eigenvector and w a smoothstep from 1 at lambda_min 0 to 0 at 0.35, in the pairwise form "
    "sum_j V_i V_j (T_i + T_j) . grad_i W_ij (momentum conserved pair by pair).  At 32 across (9.375 um) c = 2.43 "
    "gives a flat one-layer sheet's cut edge the continuum's pull (1.03 of 2 sigma; 0.85 per layer at c = 2), "
    "and a free one-layer sheet 250 um in radius pulls back at 3.3 m/s from 12 to 24 us (the circular rim's "
    "model 3.5, Culick's speed 3.9; the CSF alone does not move it).  But the sheet's interior, more than 80 um "
    "inside the edge, which should stay at rest, moves at 0.98 m/s rms by 10 us, pairs (the 5th percentile of "
    "the nearest-neighbour distance 3.5 um from 9.1) and crumples out of its plane (rms 6.1 um at 20 us, from "
    "0.1); Monaghan's artificial stress on those pairs (eps 0.2 and 0.5) held the pairing off to 20 us, not the "
    "crumpling (4.8-5.4 um), and the tension ramped in over 15 us as well kept it flat to 10 us only (1.5 um at "
    "20, 5.9 at 30, paired again).  The projection leaves a particle pushed out of the plane without a "
    "restoring force (both ends' T remove the pair's part across the film); a central form, the same tension "
    "times the identity (a negative pressure in the film), kept it flat to 20 us but contracted the whole sheet "
    "(mean radial speed -0.74 m/s at 20 us) while its edge barely moved (0.57 m/s), then crumpled too (3.9 um "
    "at 30 us): a tension on the film's bulk, which the reduced sound speed (rho c0^2 = 1.0 MPa against the "
    "film's 37 kPa) answers by compressing it.  So a body stress on the film's particles is no substitute "
    "for the surface it has lost; what is left is to keep the film resolved (particles split where it thins, "
    "or a finer resolution there).", "",
    "Later on 2026-12-25 (the thirteenth session), the first off-centre resolution check, at We 20 and three "
    "capillary times (the resolution checks now run at each length the study ran; 3 costs half of 6, and at 16 "
    "across the boundary is the same at both lengths): at 32 across both ends of the 16-across bracket coalesce, "
    "B 0.37 (largest pass +1.09 mean radii; +1.22 at 16 across) and B 0.42 (+1.13, where at 16 across the drops "
    "passed +1.58 and separated by stretching), one drop of 34,148 and 34,149 of the 34,154 particles in the "
    "last dumps, Mach at most 0.06 (25,814 steps on 2 ranks, 4,723 and 3,447 s), the merged drop still "
    "elongated at the end (radius of gyration 176 and 182 um, 1.20 and 1.24 times a sphere's of its volume), "
    "so a longer run may still split it.  So at three capillary times the stretching boundary moved up with resolution, "
    "towards Ashgriz & Poo's 0.52 from the 16-across 0.395; the walk's next point, B 0.47 (about an hour on 2 "
    "ranks), was started at the session's end.  Head on the finer resolution also coalesces more, but there it "
    "moves the threshold away from the experiment's.", "",
    "2026-12-25 (a fourteenth session): the film's thinning is the flow's, and keeping the film whole does not bring "
    "the recoil back.  BUDGET.md now has the head-on budget at 24 across as well (budget.py --ppd 16 24 32).  The "
    "disc centre's mean thickness at 207, 230 and 253 us is 124, 90.8 and 71.9 um at 16 across, 114, 72.1 and 43.2 "
    "um at 24 and 116, 69.2 and 34.9 um at 32: the finer two agree to 2-4 % up to 230 us, where the coarsest is "
    "already 31 % thicker, and at the widest spread they differ by 8.3 um against 28.7 (a power law in the spacing "
    "through the three, which leaves no point to test it, would put the converged thickness at 27 um).  So the "
    "earlier reading of two resolutions, that the centre's thickness follows the particles (3.8 spacings at the "
    "widest at 16 and 32 across; 3.46 at 24), was a coincidence: the flow thins it, to below two spacings at both "
    "finer resolutions, and it tears at both (24 across: the level set covers 0.40 of the centre at 299 us and "
    "none of it at 322; the retraction returns 0.74 of the surface energy, 0.75 at 32 and 0.98 at 16, and the "
    "recoil peaks at 0.367, 0.361 and 0.486 KE0).  What thins it faster at the finer resolutions (scratch scripts "
    "on the runs' dumps): the centre's radial stretching rate u_r / r (fitted within a third of the disc's radius) "
    "rises from 0.0057 to 0.0195 per us between 161 and 253 us at 32 across (to 0.0128 at 24), where at 16 across "
    "it stays at 0.0054-0.0063, and the reference solver's rates on those frames put the outward push on the "
    "pressure (its radial acceleration per unit radius 3.5e-4, 1.3e-4, 5.1e-4 and 7.0e-4 per us^2 at 161, 184, "
    "207 and 230 us at 32 across, against 1.0e-4, 5.3e-5, 5.1e-5 and -1.5e-5 at 16; the surface force, the "
    "viscosities and the artificial stress each a tenth of it or less): at 32 across the centre is a bulge inside "
    "a thinner ring (at 184 us 169 um thick on the axis, 91 um at 105-135 um from it and 138 um beyond), whose "
    "higher pressure (1.6-1.9 kPa above the disc's mean at 207-230 us) drives its liquid outwards, where at 16 "
    "across the thickness falls steadily from the axis out.  The centre's liquid is each drop's rear axial "
    "column: of the particles within 0.4 of the disc's radius of the axis from 253 to 322 us at 32 across, 80-91 % "
    "started within 80 um of the axis and more than 180 um from the contact point (16 % of all the particles); "
    "the liquid near the contact point goes to the rim.", "",
    "Later on 2026-12-25 (the fourteenth session), that column made finer (the git branch experiment/refinement "
    "keeps the scratch scripts, with their NOTES.md): the 24-across budget point with each drop's rear axial "
    "column (within 80 um of the axis, beyond 180 um of the contact point) of particles half the spacing (6.25 "
    "um, a second atom type with half the support; 2,381 coarse particles replaced by 18,172 fine ones, 30,097 in "
    "all, the time step halved, 9,764 steps to 460 us, 44 min on 1-2 ranks).  For it the plugin now scales the "
    "spacing DP of the artificial stress and of the shift by a type pair's support over type 1's (docs/equations.md; "
    "the fine pairs' W(DP) was a fifth of its value before, and the run stopped at the Mach limit at 2.7 us).  "
    "The finer column keeps the film whole for longer: the centre is 18.0, 27.5 and 31.3 um thick at 299, 322 and "
    "345 us (uniform 24 across: 10.8, 0.3 and 1.8; 32: 11.2, 10.8 and 10.3) and its particles cover 0.97, 0.81 "
    "and 0.55 of it (uniform 24: 0.44, 0.02 and 0.18; 32: 0.42, 0.36 and 0.30; a ring 30-60 um from the axis "
    "still thins to 11-14 um and opens).  But the recoil peaks at 0.345 KE0 (at 435 us), as at uniform 24 and 32 "
    "across (0.367 and 0.361), not at 16's 0.486, and KE + IE + the surface energy has fallen by 20 % by then, as "
    "at 24 and 32 (20 and 21 %; 16 across 10 %; the refined run holds more heat, 0.58 KE0 against 0.49): the torn "
    "film is not what takes the finer runs' recoil energy, so splitting the particles of a thinning film, the "
    "lead the last two sessions left, would not by itself bring the head-on threshold back.  Whether the finer "
    "runs' recoil or the 16-across one is nearer the converged flow, no run here is fine enough to say.", "",
    "Later on 2026-12-25 (the fourteenth session), the off-centre walk's point B 0.47 at We 20, 32 across and three "
    "capillary times (resumed from its restart file at 184 us; 23,233 steps in 7,191 s on 2 ranks, paused for "
    "about 40 min of it) coalesces too: largest pass +1.13 mean radii, as at B 0.42, one drop of all 34,154 "
    "particles in the last dump (radius of gyration 171 um, 1.17 times a sphere's of its volume; by the same "
    "count, the largest cluster of particles within 1.5 spacings in the final dump, B 0.37 and 0.42 give 1.12 and "
    "1.31, where the paragraph above, by another, gave 1.20 and 1.24).  So at 32 "
    "across the boundary lies above 0.47, within 0.05 of Ashgriz & Poo's 0.52 or beyond it (16 across: 0.37-0.42); "
    "the walk's next point, B 0.52 (Ashgriz & Poo's boundary), was started at the session's end.", ""]


def _recorded_words(runs: list[dict]) -> str:
    """The header's words on the runs taken from the earlier results.json (--reuse-recorded), if any."""
    n = sum(1 for r in runs if r.get("recorded"))
    if not n:
        return ""
    return (f"; {n} of the {len(runs)} runs are the earlier results.json's record of them (--reuse-recorded: "
            "their folders are not on the machine that regenerated this report, and each one's recorded scenario "
            "hash is the one this code gives that point), marked 'recorded' in the wall column")


def _by_duration(res: dict) -> list[str]:
    """Where the off-centre boundaries were bisected at more than one duration: each point run at
    more than one, its outcome (and largest pass) at each, and each boundary at each."""
    off = res.get("offcentre", [])
    times = sorted({_times(t) for t in off})
    if len(times) < 2:
        return []
    head = " | ".join(f"at {x:g} capillary times" for x in times)
    L = ["## Off centre: the outcome against the run's length", "",
         "The same points run for each length (a longer run continues the shorter one from its last restart "
         "file: up to the shorter run's end it is that run, to round-off).", "",
         f"| We | across | B | {head} |", "|---|---|---|" + "---|" * len(times)]
    cells = {}
    for t in off:
        for r in t["runs"]:
            cells.setdefault((t["we"], t["ppd"], round(r["b"], 9)), {})[_times(t)] = r
    for (we, ppd, b), by in sorted(cells.items()):
        if len(by) < 2:
            continue
        row = " | ".join("-" if x not in by else f"{by[x]['outcome']} ({_f(by[x].get('largest_pass_radii'))})"
                         for x in times)
        L.append(f"| {we:.3g} | {ppd:g} | {b:.3g} | {row} |")
    L += ["", "In brackets the largest pass (mean radii).  The boundary (middle of the bracket, or why there is none):", ""]
    for we, ppd in sorted({(t["we"], t["ppd"]) for t in off}):
        words = []
        for x in times:
            t = next((t for t in off if (t["we"], t["ppd"]) == (we, ppd)
                      and _times(t) == x), None)
            if t is not None:
                words.append(f"{x:g}: " + (f"B {t['bracket'][0]:.3g}-{t['bracket'][1]:.3g}" if t["bracket"]
                                           else (t["note"] or "-")[:80]))
        L.append(f"- We {we:.3g}, {ppd:g} across, at each length (capillary times): " + "; ".join(words) + ".")
    return L + [""]


def _smooth_words(res: dict) -> str:
    """The header's words on the curvature's normals (--smooth-normals), if smoothed, and on the shift
    across a film (--shift-sheet-normal), if set."""
    words = ""
    if res.get("smooth_normals"):
        words += ("; the curvature from the same-side Shepard average of the colour gradient, "
                  "numerics.tension_smooth_normals (--smooth-normals; docs/equations.md, 'Smoothed normals'), not the "
                  "preset's raw unit normals")
    if res.get("shift_sheet"):
        words += ("; the particle shift kept out of the directions across a film thinner than the kernel, "
                  "numerics.shift_sheet_normal (--shift-sheet-normal; docs/equations.md, 'Particle shifting')")
    return words


def report(res: dict) -> str:
    runs = [r for t in res["thresholds"] + res.get("offcentre", []) for r in t["runs"]]
    runs += [e["fine"] for c in res.get("checks", []) for e in c["ends"] if e["fine"]]
    commits = sorted({r["commit"] for r in runs if r["commit"]})
    L = ["# Binary water-drop collisions against experiments", "",
         f"Generated by `python validation/collisions/run.py {res['args']}` at commit `{res['commit']}` on {res['date']}, "
         f"on this 2-core machine, in {res['wall_s'] / 60:.0f} min; runs made at commit(s) "
         + ", ".join(f"`{c}`" for c in commits)
         + " (finished runs are reused)" + _recorded_words(runs) + ".", "",
         "Collisions of two water drops, head on (B = 0) and off centre, the larger 300 um across: Tait water "
         "with a reduced sound speed (10 x the relative speed, `auto`), " + _viscosity_words(res) + ", 0.072 N/m (CSF, its net force and "
         "torque removed; since 2026-12-21 a sheet's two faces each their own curvature, "
         "numerics.tension_sheet_faces" + _smooth_words(res) + "), "
         "particle shifting A = 2, relaxed drop packings, the tension the liquid carries limited to "
         "the impact's dynamic pressure rho U^2 (numerics.pressure_floor_kpa `auto`, docs/equations.md \"Tension limit\"; "
         "the `binary` preset, presets.WATER_NUMERICS).  Outcome at the end of each run (head on three capillary times "
         "sqrt(rho d_l^3 / sigma) of the larger drop after the start, since 2026-12-22 (before, of the smaller drop: "
         "for equal drops the same), off centre as each section says), by issue 18's rule: main drops hold at least half the smaller "
         "drop's mass; one is coalescence, two or more a separation, stretching where the smaller drop's liquid got "
         f"more than {PASS_RADII:g} mean radius (R_s + R_l) / 2 past the larger's along the impact before the "
         "merged drop split (the centres of mass of each drop's particles, wherever they are; the tables' 'largest "
         "pass', in mean radii), reflexive where it never did (since 2026-12-22; before, by which side of the other "
         "the smaller drop's main drop ended on; until 2026-12-22's second change the pass counted after the split "
         "too, What was tried).  Oh = mu / sqrt(rho sigma d_s), of the physical "
         "viscosity mu the run has "
         "(water's 1 mPa s, or, with --oh, what the artificial viscosity leaves of the effective mu) and the "
         "effective one with the artificial viscosity alpha h c0 / 10 added (`summary.json`); the oscillating drop of "
         "validation/capillary/REPORT.md (section 2c) is damped by about half that estimate, so for a resting drop "
         "the effective Oh counted this way is an upper bound.  In a collision it is not: the column 'heat at the "
         "widest' is the internal energy at the drops' widest deformation (the first dip of the kinetic energy) as "
         "a share of the energy available (the impact's kinetic energy and the surface energy merging gives up), "
         "and in brackets Lamb's yardstick, what the run's effective viscosity takes from an oscillation of the "
         "merged drop over the same time (heat_budget); most of the heat appears with no viscosity at all (What "
         "was tried).  Lamb's yardstick counts an oscillation's viscous damping only: an impact loses more, whatever "
         "the viscosity (Wildeman, Visser, Sun & Lohse 2016, J. Fluid Mech. 805, arXiv 1602.03782: on a free-slip "
         "surface, which a head-on collision's symmetry plane is, about half the kinetic energy of a fast impact is "
         "lost by the widest spread, whatever the loss's mechanism), so the heat column is not all the scheme's "
         "error (What was tried).", "",
         "Ashgriz & Poo's threshold is for water drops in air with Oh about 0.003; viscosity raises it, so "
         "a run whose effective Oh is several times water's should separate only above it.  A run that stops "
         f"(Mach above {MACH_LIMIT:g}, the study's guard: MACH_LIMIT) stopped between two dumps: its table row shows "
         "its last dumped frame.", "",
         "Head on, the study brackets the Weber number above which the drops separate (geometric bisection from "
         f"Ashgriz & Poo's threshold divided and multiplied by {BRACKET_FACTOR:g}; where both ends fall on one side, it moves "
         f"a factor {BRACKET_FACTOR:g} past that end, --moves times).  Off centre (equal drops), it brackets the impact "
         "parameter above which they separate by stretching, at fixed We (bisection in B from Ashgriz & Poo's "
         f"stretching boundary B_c -/+ {B_BRACKET:g}, lammps_drops.experiments.ashgriz_poo_stretching_b: their energy "
         "balance of the stretching kinetic energy against the surface energy of the overlap region's ligament; "
         f"where both ends of that bracket fall on one side, it moves {B_BRACKET:g} past that end, --moves times).  "
         "A resolution check (--check-ppd) runs a bracket's two ends again at a finer resolution and, where an end "
         "has changed sides there, steps on beyond it by the coarser bracket's width (at most "
         f"{MAX_WALK} steps; in B arithmetically, in We geometrically) until a point lies on the other side; off "
         "centre at each length the study ran, the regime map drawing the checks of its own length.", ""]
    for t in res["thresholds"]:
        L += [f"## Delta = {t['ratio']:g}, {t['ppd']:g} particles across the smaller drop", ""]
        if not t["runs"]:    # no empty table, which a reader would search for rows (only --reuse-only leaves one)
            L += [f"- Not run: --reuse-only found no finished run of it.  Ashgriz & Poo: {t['ashgriz_poo_we']:.3g}.", ""]
            continue
        L += ["| We | U (m/s) | " + ROW_HEAD, "|---|---|" + "---|" * ROW_HEAD.count("|")]
        L += [f"| {r['we']:.3g} | {_f(r['u_rel_mps'])} | " + _row(r) for r in t["runs"]]
        if t["bracket"]:
            lo, hi = t["bracket"]
            L += ["", f"- Threshold between We = {lo:.3g} (coalescence) and {hi:.3g} (separation): "
                      f"{_against_experiment(lo, hi, t['ashgriz_poo_we'], False)}, known to a factor "
                      f"{math.sqrt(hi / lo):.2f} either way (half the bracket, geometrically"
                      + ("; the first bracket is centred on Ashgriz & Poo's value, so its middle says only that the "
                         "threshold lies within it" if len(t["runs"]) <= 2 else "") +
                      "); the issue asks for 25 % at the finer of two resolutions of at least 32 and 48 across."]
        else:
            L += ["", f"- No threshold: {t['note']}.  Ashgriz & Poo: {t['ashgriz_poo_we']:.3g}."]
        L.append("")
    if res["thresholds"]:
        L += ["![outcomes](figures/headon.png)", ""]
    for t in res.get("offcentre", []):
        times = _times(t)
        L += [f"## Off centre, Delta = {t['ratio']:g}, We = {t['we']:.3g}, {t['ppd']:g} particles across, "
              f"to {times:g} capillary times", ""]
        if not t["runs"]:
            L += [f"- Not run to {times:g} capillary times: --reuse-only found no finished run of that length.  "
                  f"Ashgriz & Poo: B = {t['ashgriz_poo_b']:.3g}.", ""]
            continue
        L += ["| B | " + ROW_HEAD, "|---|" + "---|" * ROW_HEAD.count("|")]
        L += [f"| {r['b']:.3g} | " + _row(r) for r in t["runs"]]
        if t["bracket"]:
            lo, hi = t["bracket"]
            L += ["", f"- Stretching boundary between B = {lo:.3g} (no stretching separation) and {hi:.3g} "
                      f"(stretching separation): {_against_experiment(lo, hi, t['ashgriz_poo_b'], True)}, "
                      f"known to +-{0.5 * (hi - lo):.2f} (half the bracket"
                      + ("; the first bracket is centred on Ashgriz & Poo's value, so its middle says only that the "
                         "boundary lies within it" if len(t["runs"]) <= 2 else "") +
                      "); the issue asks for 0.1 at the finer of two resolutions of at least 32 and 48 across."]
        else:
            L += ["", f"- No boundary: {t['note']}.  Ashgriz & Poo: B = {t['ashgriz_poo_b']:.3g}."]
        L.append("")
    L += _by_duration(res)
    for c in res.get("checks", []):
        what = (f"off centre, We = {c['we']:.3g}, B" if c["offcentre"] else f"head on, Delta = {c['ratio']:g}, We")
        length = f", to {_times(c):g} capillary times" if c["offcentre"] else ""
        L += [f"## Resolution check: {what} at the ends of the {c['coarse_ppd']:g}-across bracket, {c['ppd']:g} across"
              f"{length}", "",
              f"| {'B' if c['offcentre'] else 'We'} | outcome at {c['coarse_ppd']:g} across | at {c['ppd']:g}: " + ROW_HEAD,
              "|---|---|" + "---|" * ROW_HEAD.count("|")]
        for e in c["ends"]:
            coarse = e["coarse"]["outcome"] if e["coarse"] else "-"
            fine = _row(e["fine"]) if e["fine"] else "not run |" + " |" * (ROW_HEAD.count("|") - 1)
            L.append(f"| {e['x']:.3g} | {coarse} | {fine}")
        L += ["", f"- At {c['ppd']:g} across the threshold is {VERDICT_WORDS[c['verdict']]}."]
        if c.get("fine_bracket") and c["verdict"] != "within":
            flo, fhi = c["fine_bracket"]
            name = "B" if c["offcentre"] else "We"
            L.append(f"- Stepping on at {c['ppd']:g} across by the {c['coarse_ppd']:g}-across bracket's width brackets it "
                     f"between {name} = {flo:.3g} and {fhi:.3g} there: "
                     f"{_against_experiment(flo, fhi, c['ashgriz_poo'], c['offcentre'])}.")
        elif c.get("walk_stop"):
            last = c["ends"][-1 if c["walk"] == "up" else 0]
            L.append(f"- Stepping on at {c['ppd']:g} across by the {c['coarse_ppd']:g}-across bracket's width found no "
                     "bracket yet: " + {"not run": f"the next point, {last['x']:.3g}, was not run (or stopped)",
                                        "bound": "the step reached the end of the parameter's range",
                                        "limit": f"{MAX_WALK} steps did not reach the other side"}[c["walk_stop"]] + ".")
        L.append("")
    if res.get("map"):
        L += ["![regime map](figures/regime-map.png)", ""]
    for name in res.get("snapshots", []):
        L += [f"![{name}](figures/{name})", ""]
    L += TRIED if res.get("history", True) else [
        "## What was tried", "", "Scratch runs and what they showed are recorded in the study's own report, "
        "validation/collisions/REPORT.md (What was tried).", ""]
    return "\n".join(L)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--ppd", type=float, nargs="+", default=[16.0], help="particles across the smaller drop")
    p.add_argument("--steps", type=int, default=3, help="bisection steps after the first bracket")
    p.add_argument("--moves", type=int, default=1, help="how often a first bracket whose ends both separate (or "
                   "neither; off centre: by stretching) moves past that end, by half its width (head on: a factor "
                   f"{BRACKET_FACTOR:g} in We), before the search gives up (default 1)")
    p.add_argument("--ranks", type=int, default=2)
    p.add_argument("--ratios", type=float, nargs="+", default=list(RATIOS), help="size ratios d_s/d_l (default 1 0.5)")
    p.add_argument("--tiny", action="store_true", help="8 across, half a capillary time, first brackets only: head on "
                   f"at Delta 1, off centre at We {OFFCENTRE_WE[1]:g}")
    p.add_argument("--parts", nargs="+", choices=PARTS, default=list(PARTS), help="head-on thresholds, off-centre "
                   "boundaries, or both (default)")
    p.add_argument("--offcentre-we", type=float, nargs="+", default=list(OFFCENTRE_WE),
                   help="Weber numbers of the off-centre boundaries (equal drops; default 20 40 80)")
    p.add_argument("--offcentre-capillary-times", type=float, nargs="+", default=[BINARY_CAPILLARY_TIMES],
                   help="how long the off-centre runs last, in capillary times of the (equal) drops: each boundary is "
                        "bisected at each of these, the longest the regime map's (a longer run continues the "
                        f"preset's, {BINARY_CAPILLARY_TIMES:g}, where that has finished; default "
                        f"{BINARY_CAPILLARY_TIMES:g})")
    p.add_argument("--check-ppd", type=float, nargs="+", default=[], help="resolution check: the two ends of every "
                   "bracket found (off centre, at each length) run again at each of these resolutions (particles "
                   "across), and where the threshold lies there; where an end changed sides, points beyond it in steps of the "
                   "coarser bracket's width until one is on the other side (default none)")
    p.add_argument("--reuse-only", action="store_true", help="run nothing; report the finished runs")
    p.add_argument("--reuse-recorded", action="store_true", help="where a run's folder is missing, take the row "
                   "the results.json being replaced (in --out) recorded for the same scenario (hash), instead of "
                   "running it again: a report regenerated on a machine without the earlier runs' folders keeps "
                   "them (marked 'recorded' in the tables)")
    p.add_argument("--work", type=Path, default=ROOT / "runs" / "collisions-study")
    p.add_argument("--out", type=Path, default=HERE)
    p.add_argument("--oh", default=None, help="the runs' effective Ohnesorge number (collision.oh): 'water' (water's own at "
                   "each drop size, the artificial viscosity counted in it) or a number; default: water's viscosity "
                   "with the artificial viscosity on top")
    p.add_argument("--alpha", type=float, default=None, help=f"artificial viscosity (default the preset's, {BINARY_ALPHA:g})")
    p.add_argument("--smooth-normals", action="store_true", help="the CSF curvature from smoothed normals "
                   "(numerics.tension_smooth_normals; the runs' names end in -sn); with --out elsewhere, e.g. "
                   "validation/collisions/smooth-normals, its report stands beside the preset's")
    p.add_argument("--shift-sheet-normal", action="store_true", help="the particle shift kept out of the directions "
                   "across a film thinner than the kernel (numerics.shift_sheet_normal; the runs' names end in -ss); "
                   "with --out elsewhere")
    args = p.parse_args(argv)
    if args.oh not in (None, "water"):
        try:
            args.oh = float(args.oh)
        except ValueError:
            p.error(f"--oh {args.oh!r}: 'water' or a number")
    if args.steps < 0 or args.moves < 0:
        p.error(f"--steps {args.steps} / --moves {args.moves}: a count, 0 or more")
    for we in args.offcentre_we:
        if not 0 < we <= 1e4:
            p.error(f"--offcentre-we {we:g}: a Weber number in (0, 1e4]")
    for t in args.offcentre_capillary_times:
        if not 0 < t <= MAX_CAPILLARY_TIMES:
            p.error(f"--offcentre-capillary-times {t:g}: a duration in (0, {MAX_CAPILLARY_TIMES:g}] capillary times")
    logging.basicConfig(level=logging.INFO, format="%(levelname)s %(name)s: %(message)s")
    logging.getLogger("MDAnalysis").setLevel(logging.ERROR)
    t0 = time.perf_counter()
    if args.tiny:
        ppds, steps, end, ratios, off_we, check_ppds = [8.0], 0, 0.5, (1.0,), (OFFCENTRE_WE[1],), []
        off_ends = [(0.5, 0.5)]
    else:
        ppds, steps, end, ratios, off_we = args.ppd, args.steps, None, tuple(args.ratios), tuple(args.offcentre_we)
        check_ppds = args.check_ppd
        # (capillary times, the end passed to the runs: None for the preset's, whose runs keep their names)
        off_ends = [(t, None if t == BINARY_CAPILLARY_TIMES else t) for t in sorted(set(args.offcentre_capillary_times))]
    ratios = ratios if "headon" in args.parts else ()
    off_we = off_we if "offcentre" in args.parts else ()
    res = {"args": " ".join(argv if argv is not None else sys.argv[1:]), "date": time.strftime("%Y-%m-%d"),
           "commit": subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                                    cwd=HERE).stdout.strip(), "ppds": ppds, "thresholds": [], "offcentre": []}
    # every run's scenario is valid before any runs: the artificial viscosity grows with We (c0 follows U),
    # so the highest head-on point the search can reach (the first bracket's top moved up --moves times) and each
    # off-centre We is where a too small --oh is refused
    moves = 0 if args.tiny else args.moves
    checks = [(ratio, first_bracket(ratio)[1] * BRACKET_FACTOR**moves, 0.0, end) for ratio in ratios] + [
        (1.0, we, first_bracket_b(1.0, we)[1], e) for we in off_we for _, e in off_ends]
    for ppd in ppds + check_ppds:
        for ratio, we, b, e in checks:
            try:
                scenario(we, ratio, ppd, e, args.oh, args.alpha, b, args.smooth_normals, args.shift_sheet_normal)
            except ScenarioError as exc:
                p.error(f"--oh / --alpha at Delta {ratio:g}, {ppd:g} across, We {we:.3g}: {exc}")
    res["oh"], res["alpha"], res["smooth_normals"] = args.oh, args.alpha, args.smooth_normals
    res["shift_sheet"] = args.shift_sheet_normal
    # the record of what was tried belongs to the study's own report; another --out points to it
    res["history"] = args.out.resolve() == HERE.resolve()
    record = {}
    if args.reuse_recorded and (args.out / "results.json").is_file():
        try:
            record = read_record(args.out / "results.json")
        except ScenarioError as exc:
            p.error(str(exc))
        log.info("%d recorded runs in %s", len(record), args.out / "results.json")
    run = functools.partial(one_run, recorded=record, smooth_normals=args.smooth_normals,
                            shift_sheet=args.shift_sheet_normal)
    args.work.mkdir(parents=True, exist_ok=True)
    for ppd in ppds:
        for ratio in ratios:
            log.info("head-on, Delta %g, %g across: bisection in We", ratio, ppd)
            res["thresholds"].append(bisect(ratio, ppd, steps, args.work, args.ranks, args.reuse_only, end,
                                            args.oh, args.alpha, moves=moves, run=run))
        for times, e in off_ends:    # the longest last: the map's, and the one a snapshot is taken from first
            for we in off_we:
                log.info("off centre, We %g, %g across, %g capillary times: bisection in B", we, ppd, times)
                res["offcentre"].append(dict(bisect_b(we, 1.0, ppd, steps, args.work, args.ranks, args.reuse_only, e,
                                                      args.oh, args.alpha, moves=moves, run=run), capillary_times=times))
    res["checks"] = resolution_checks(res, check_ppds, args.work, args.ranks, args.reuse_only, end, dict(off_ends),
                                      args.oh, args.alpha, run)
    res["wall_s"] = time.perf_counter() - t0
    fig_dir = args.out / "figures"
    fig_dir.mkdir(parents=True, exist_ok=True)
    if res["thresholds"]:
        figure(res, fig_dir / "headon.png")
    res["map"] = bool(res["offcentre"]) or any(t["ratio"] == 1.0 for t in res["thresholds"])
    if res["map"]:
        figure_map(res, fig_dir / "regime-map.png")
    # one snapshot sequence per outcome seen (the finest resolution's), and of a run that stopped, up to its stop,
    # from its folder, or for a recorded run the copy an earlier report left in figures/; the others an earlier
    # report showed go, so that figures/ holds only what this report names
    res["snapshots"] = []
    for outcome in ("coalescence", "reflexive separation", "stretching separation", "disintegration", "failed"):
        for t in reversed(res["thresholds"] + res["offcentre"]):
            hit = next((r for r in t["runs"] if r["outcome"] == outcome), None)
            if hit is None:
                continue
            made, name = Path(hit["folder"]) / "figures" / "snapshots.png", f"{Path(hit['folder']).name}-snapshots.png"
            if made.is_file():
                shutil.copy(made, fig_dir / name)
            elif not hit.get("recorded"):
                continue
            if (fig_dir / name).is_file():
                res["snapshots"].append(name)
                break
    for old in fig_dir.glob("*-snapshots.png"):
        if old.name not in res["snapshots"]:
            old.unlink()
    args.out.mkdir(parents=True, exist_ok=True)
    atomic_write_text(args.out / "REPORT.md", report(res))
    atomic_write_text(args.out / "results.json", json.dumps(res, indent=1, default=float) + "\n")
    log.info("wrote %s in %.0f min", args.out / "REPORT.md", res["wall_s"] / 60)
    return 0


if __name__ == "__main__":
    sys.exit(main())
