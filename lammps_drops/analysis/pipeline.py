"""``lammps-drops analyze RUN_DIR``: every analysis of a finished run folder, its files and summary.

Writes RUN_DIR/results.h5, RUN_DIR/figures/{snapshots,velocity,timeseries}.png and
RUN_DIR/summary.json, and records the analysis in the manifest.  Works the same on
folders run by either engine.
"""
from __future__ import annotations

import json
import logging
import math
import time
from pathlib import Path

import numpy as np

from ..errors import TrajectoryError
from ..io import read_thermo_csv
from ..io.dump import HEAT_TERMS
from ..rundir import read_manifest, update_manifest
from ..scenario import Scenario
from . import figures
from .analyses import AllAnalyses, ContactSections, DropMotion, EnergyBudget, Fragments, VelocityZones
from .clusters import CLUSTER_CUTOFF_SPACINGS, FrameLabels
from .regime import classify
from .results import write_results_h5, write_summary
from .trajectory import open_universe

log = logging.getLogger(__name__)

MIN_FRAGMENT_PARTICLES = 5
#: raised whenever what the analysis measures changes, so that a study re-analyses older summaries
#: (2: contact and gap between the drops' bodies, pressed-together flocs; 3: a binary separation named
#: by the liquids' relative velocity; 4: by how far the liquids got past each other, regime.classify_binary;
#: 5: that pass counted up to the merged drop's split only)
ANALYSIS_VERSION = 5


def _pair_energy(run_dir: Path):
    """(times_us, PotEng) from thermo.csv where the run has a pair energy (surface tension), else None."""
    path = run_dir / "thermo.csv"
    if not path.is_file():
        return None
    rows = read_thermo_csv(path)
    if not rows or not any(r.get("PotEng", 0.0) for r in rows):
        return None
    return [r["Time"] for r in rows], [r["PotEng"] for r in rows]


def _binary_outcome(scenario, fr, drops, last, counts, mass_pg: float) -> dict:
    """classify_binary on the last frame's fragments and the two liquids' motion over all frames
    (DropMotion ``drops``), with the collision's parameters."""
    from .regime import classify_binary, largest_pass_um, main_drops, split_frame

    small, large = scenario.drops
    x = drops.results.com_um
    impact = np.subtract(small.velocity_mps, large.velocity_mps)
    r = fr.results
    mains = [len(main_drops(r.fragment_mass_pg[r.fragment_frame == i], counts[0] * mass_pg)) for i in range(len(x))]
    split = split_frame(mains)
    passed = largest_pass_um(impact, x[:, 0] - x[:, 1], upto=split) / (0.5 * (small.radius_um + large.radius_um))
    outcome = classify_binary(masses_pg=fr.results.fragment_mass_pg[last],
                              small_counts=fr.results.fragment_drop_counts[last][:, 0],
                              small_drop_mass_pg=counts[0] * mass_pg, largest_pass_radii=passed)
    c = scenario.collision
    return {"outcome": outcome.regime, "reason": outcome.reason, "we": c.we, "b": c.b, "ratio": c.ratio,
            # how far the smaller drop's liquid got past the larger's along the impact, in mean radii (classify_binary)
            "largest_pass_radii": passed,
            # when the merged drop split (classify_binary counts the pass up to it); None where it did not
            "split_us": None if split is None else float(r.time_us[split]),
            "diameter_large_um": c.diameter_large_um,
            "relative_speed_mps": float(np.linalg.norm(impact)),
            "at_us": float(fr.results.time_us[-1])}


def analyze(run_dir: str | Path, figures_too: bool = True, movie: bool | str = False) -> dict:
    """Analyse a run folder; returns the summary.  ``movie`` (True or "drop", or "speed": the
    colouring) also writes figures/collision.mp4 or .gif (:mod:`lammps_drops.analysis.movie`)."""
    run_dir = Path(run_dir).resolve()
    manifest = read_manifest(run_dir)
    if not manifest:
        raise TrajectoryError(f"{run_dir}: no manifest.json; not a run folder")
    if manifest.get("status") not in ("finished", "failed"):
        raise TrajectoryError(f"{run_dir}: status is {manifest.get('status')!r}; run it first")
    t0 = time.perf_counter()
    scenario = Scenario.load(run_dir / "scenario.toml")
    spacing = float(manifest["spacing_um"])
    counts = manifest["particles_per_drop"]
    n_drops = len(counts)
    u = open_universe(run_dir)
    if u.trajectory.n_frames < 1:
        raise TrajectoryError(f"{run_dir}: the trajectory has no frames")

    labels = FrameLabels(CLUSTER_CUTOFF_SPACINGS * spacing)  # one clustering a frame for both
    ana = {
        "fragments": Fragments(u, spacing, n_drops, min(counts), min_particles=MIN_FRAGMENT_PARTICLES, labels=labels),
        "drops": DropMotion(u, n_drops),
        "contact": ContactSections(u, spacing, [d.radius_um for d in scenario.drops], labels=labels),
        "velocity": VelocityZones(u, spacing, scenario.numerics.support_um),
        "energy": EnergyBudget(u, pair_energy=_pair_energy(run_dir)),
    }
    log.info("%s: %s over %d frames", run_dir.name, ", ".join(ana), u.trajectory.n_frames)
    AllAnalyses(u, ana).run()

    fr, ct, vz, en = ana["fragments"], ana["contact"], ana["velocity"], ana["energy"]
    last = fr.final_fragments()
    outcome = classify(radii_um=[d.radius_um for d in scenario.drops],
                       final_drop_counts=fr.results.fragment_drop_counts[last],
                       n_satellites=int(fr.results.n_satellites[-1]), pairs=ct.pairs,
                       onset_us=ct.results.onset_us, final_neck_um=ct.results.neck_radius_um[-1],
                       final_penetration=ct.results.penetration[-1], final_gap_um=ct.results.gap_um[-1],
                       film_um=scenario.numerics.support_um)

    binary = (_binary_outcome(scenario, fr, ana["drops"], last, counts, float(manifest["mass_pg"]))
              if scenario.collision else None)

    v_top, c_ref = float(np.max(en.results.max_speed_mps)), scenario.eos().c0

    def finite(x):  # NaN (never, no particles) and inf (no gap: a drop without a body) as null
        x = float(x)
        return x if math.isfinite(x) else None

    summary = {
        "run_dir": str(run_dir),
        "scenario": scenario.name,
        "scenario_hash": manifest.get("scenario_hash"),
        "engine": manifest.get("engine", "lammps"),
        "status": manifest.get("status"),
        # a binary collision (scenario.collision) is named by classify_binary; the general rule stays beside it
        "regime": binary["outcome"] if binary else outcome.regime,
        "regime_reason": binary["reason"] if binary else outcome.reason,
        "regime_general": outcome.regime,
        "collision": binary,
        "pair_outcomes": outcome.pairs,
        "fragments": int(fr.results.n_fragments[-1]),
        "fragments_min_particles": MIN_FRAGMENT_PARTICLES,
        "satellites": int(fr.results.n_satellites[-1]),
        "contact_onset_us": {f"{a}-{b}": finite(t) for (a, b), t in zip(ct.pairs, ct.results.onset_us)},
        "final_contact_radius_um": {f"{a}-{b}": float(r) for (a, b), r in zip(ct.pairs, ct.results.radius_um[-1])},
        "final_neck_radius_um": {f"{a}-{b}": float(r) for (a, b), r in zip(ct.pairs, ct.results.neck_radius_um[-1])},
        "final_penetration": {f"{a}-{b}": float(r) for (a, b), r in zip(ct.pairs, ct.results.penetration[-1])},
        "final_gap_um": {f"{a}-{b}": finite(g) for (a, b), g in zip(ct.pairs, ct.results.gap_um[-1])},
        "max_speed_contact_mps": finite(np.nanmax(vz.results.contact_max_mps)) if np.isfinite(vz.results.contact_max_mps).any() else None,
        "mean_speed_contact_mps": finite(vz.results.contact_mean_mps[-1]),
        "mean_speed_interior_mps": finite(vz.results.interior_mean_mps[-1]),
        "energy_drift_rel": float(en.results.drift_rel[-1]),
        # run.heat_by_term: the heat each term made from the first frame to the last (pg um^2/us^2)
        **({"heat_by_term": {term: float(en.results[f"{term}_heat"][-1]) for term, _ in HEAT_TERMS}}
           if "pressure_heat" in en.results else {}),
        # the fastest particle over the reference sound speed: the weak-compressibility check
        "max_speed_mps": v_top,
        "mach_max": v_top / c_ref,
        "sound_speed_mps": c_ref,
        # physical, artificial (about alpha h c0 / 10) and effective viscosity, and the Ohnesorge
        # number of the smallest drop with each (null without surface tension): Scenario.viscosities_mpas
        "viscosity_mpas": scenario.viscosities_mpas(),
        "ohnesorge": scenario.ohnesorge(),
        "particles": int(u.atoms.n_atoms),
        "frames": int(u.trajectory.n_frames),
        "dump_interval_us": float(manifest["dt_us"]) * int(manifest["steps"]["dump"]),
        "t_end_us": float(fr.results.time_us[-1]),
        "analysis_version": ANALYSIS_VERSION,
        "notes": {
            "cluster_cutoff_um": fr.cutoff_um,
            "film_um": scenario.numerics.support_um,
            "contact_cutoff_um": ct.cutoff_um,
            "speeds": "at the last frame, lab frame; max_speed_contact_mps is the largest over all frames",
            "onset": "first dumped frame in contact: known to within one dump interval",
        },
    }
    provenance = {"scenario_hash": manifest.get("scenario_hash") or "", "engine": summary["engine"],
                  "versions": manifest.get("versions", {}), "run_dir": str(run_dir)}
    write_results_h5(run_dir / "results.h5", u, ana, provenance)
    if figures_too:
        fig_dir = run_dir / "figures"
        fig_dir.mkdir(exist_ok=True)
        title = f"{scenario.name} ({summary['particles']} particles, {summary['engine']})"
        figures.snapshots(u, fig_dir / "snapshots.png", n_drops, spacing, title)
        figures.velocity_fields(u, fig_dir / "velocity.png", spacing, title)
        figures.time_series(fig_dir / "timeseries.png", ct, fr, en, title, scenario.numerics.support_um)
    if movie:
        from .movie import write_movie

        fig_dir = run_dir / "figures"
        fig_dir.mkdir(exist_ok=True)
        summary["movie"] = str(write_movie(u, fig_dir, n_drops, spacing,
                                           f"{scenario.name} ({summary['particles']} particles, {summary['engine']})",
                                           colour_by="drop" if movie is True else movie))
    write_summary(run_dir / "summary.json", summary)
    wall = time.perf_counter() - t0
    update_manifest(run_dir, analysis={"wall_s": round(wall, 3), "regime": outcome.regime,
                                       "finished": time.strftime("%Y-%m-%dT%H:%M:%S%z")})
    log.info("%s: %s (%s); analysis %.1f s", run_dir.name, outcome.regime, outcome.reason, wall)
    return summary


def read_summary(run_dir: str | Path) -> dict:
    p = Path(run_dir) / "summary.json"
    if not p.is_file():
        raise TrajectoryError(f"{run_dir}: no summary.json; run `lammps-drops analyze {run_dir}`")
    return json.loads(p.read_text())
