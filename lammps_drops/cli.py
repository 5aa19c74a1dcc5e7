"""The ``lammps-drops`` command line.

Exit codes: 0 success, 2 bad input (scenario, arguments), 3 LAMMPS or plugin failure.
"""
from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path

from . import __version__
from .errors import LammpsDropsError, ScenarioError
from .presets import preset, preset_names
from .scenario import PAPER_SCHEME, Scenario, parse_override

#: --scheme: the project's default options, or the paper's whole scheme (XSPH and MLS, Eqs. 6-7)
SCHEMES = {"ours": {}, "paper": PAPER_SCHEME}

log = logging.getLogger("lammps_drops")

EXIT_INPUT, EXIT_RUN = 2, 3


def load_scenario(spec: str, overrides: list[str] | None = None, scheme: str = "ours") -> Scenario:
    """A preset name or a TOML file, with the scheme's options, then --set KEY=VALUE overrides, applied."""
    p = Path(spec)
    if p.suffix == ".toml" or p.is_file():
        scenario = Scenario.load(p)
    elif spec in preset_names():
        scenario = preset(spec)
    else:
        raise ScenarioError(f"{spec!r} is neither a TOML file nor a preset; presets: {', '.join(preset_names())}")
    if SCHEMES[scheme]:
        scenario = scenario.with_overrides(SCHEMES[scheme])
    if overrides:
        scenario = scenario.with_overrides(dict(parse_override(o) for o in overrides))
    return scenario


def _is_run_dir(spec: str) -> bool:
    p = Path(spec)
    return p.is_dir() and (p / "in.lammps").is_file() and (p / "scenario.toml").is_file()


def cmd_presets(args) -> int:
    for name in preset_names():
        sys.stdout.write(f"{name:20s} {preset(name).description}\n")
    return 0


def cmd_new(args) -> int:
    sys.stdout.write(load_scenario(args.preset, scheme=args.scheme).to_toml())
    return 0


def _generate(args) -> Path:
    from .rundir import generate

    overrides = list(args.set or [])
    if getattr(args, "np", None):
        overrides.append(f"run.ranks={args.np}")
    if args.output:
        overrides.append(f'run.output_dir="{args.output}"')
    scenario = load_scenario(args.scenario, overrides, args.scheme)
    return generate(scenario, force=args.force)


def cmd_generate(args) -> int:
    out = _generate(args)
    sys.stdout.write(f"{out}\n")
    return 0


def cmd_run(args) -> int:
    if args.engine == "reference" and args.np not in (None, 1):
        raise ScenarioError(f"--np {args.np}: the reference engine runs on one process; drop --np")
    if args.resume and not _is_run_dir(args.scenario):
        raise ScenarioError(f"--resume needs a run folder, not {args.scenario!r}")
    if args.resume and args.engine != "lammps":
        raise ScenarioError("--resume continues LAMMPS runs; the reference engine starts again instead")
    if _is_run_dir(args.scenario):
        if args.set or args.scheme != "ours":
            raise ScenarioError("--set and --scheme apply to a scenario, not to an existing run folder; edit scenario.toml "
                                "and run `lammps-drops generate` again")
        run_dir = Path(args.scenario)
    else:
        run_dir = _generate(args)
    if args.engine == "reference":
        from .reference.run import run_reference

        record = run_reference(run_dir, progress=not args.no_progress)
        log.info("finished %s: %d reference steps in %.1f s", record.run_dir, record.steps, record.wall_s)
    else:
        from .engine.runner import run_folder

        record = run_folder(run_dir, ranks=args.np, progress=not args.no_progress, resume=args.resume)
        log.info("finished %s: %d steps in %.1f s on %d rank(s)", record.run_dir, record.steps, record.wall_s,
                 record.ranks)
    if args.analyze:
        from .analysis.pipeline import analyze

        summary = analyze(record.run_dir)
        sys.stdout.write(_summary_line(summary))
    sys.stdout.write(f"{record.run_dir}\n")
    return 0


def cmd_extend(args) -> int:
    from .api import extend

    r = extend(args.run_dir, args.end_time_us, args.output, ranks=args.np, progress=not args.no_progress,
               force=args.force, analyze=args.analyze)
    if args.analyze:
        sys.stdout.write(_summary_line(r.summary))
    sys.stdout.write(f"{r.path}\n")
    return 0


def _summary_line(s: dict) -> str:
    onset = ", ".join(f"{k}: {'-' if v is None else f'{v:.3g} us'}" for k, v in s["contact_onset_us"].items())
    return (f"regime: {s['regime']} ({s['regime_reason']}); fragments {s['fragments']}, satellites "
            f"{s['satellites']}; contact onset {onset}; energy drift {s['energy_drift_rel']:.2e}\n")


def cmd_analyze(args) -> int:
    from .analysis.pipeline import analyze

    summary = analyze(args.run_dir, figures_too=not args.no_figures, movie=args.movie or False)
    sys.stdout.write(_summary_line(summary))
    sys.stdout.write(f"{Path(args.run_dir) / 'summary.json'}\n")
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="lammps-drops", description="Colliding liquid drops with LAMMPS's SPH package.")
    p.add_argument("--version", action="version", version=f"lammps-drops {__version__}")
    p.add_argument("-v", "--verbose", action="count", default=0, help="more log output (-vv for debug)")
    sub = p.add_subparsers(dest="command", required=True)

    def scheme_arg(s):
        s.add_argument("--scheme", choices=sorted(SCHEMES), default="ours",
                       help="ours (the presets' options) or paper: the paper's whole scheme, XSPH with eps' = "
                            "0.5 and MLS density re-initialisation (numerics.xsph_eps, numerics.reinit_mode); "
                            "applied before --set")

    s = sub.add_parser("presets", help="list the preset scenarios")
    s.set_defaults(func=cmd_presets)

    s = sub.add_parser("new", help="print an editable scenario TOML of a preset")
    s.add_argument("preset", choices=preset_names())
    scheme_arg(s)
    s.set_defaults(func=cmd_new)

    def scenario_args(s):
        s.add_argument("scenario", help="preset name or scenario TOML file")
        s.add_argument("-o", "--output", help="run folder (default: the scenario's run.output_dir)")
        s.add_argument("--set", action="append", metavar="KEY=VALUE",
                       help="override a scenario field by dotted key, e.g. numerics.particles=3000")
        s.add_argument("--force", action="store_true", help="overwrite a finished run folder")
        scheme_arg(s)

    s = sub.add_parser("generate", help="write the run folder (deck, particles, EOS table) without running")
    scenario_args(s)
    s.set_defaults(func=cmd_generate)

    s = sub.add_parser("run", help="generate and run a scenario, or run an existing run folder")
    scenario_args(s)
    s.add_argument("--np", type=int, default=None, help="MPI ranks (default: the scenario's run.ranks)")
    s.add_argument("--engine", default="lammps", choices=["lammps", "reference"],
                   help="lammps (the deck, serial or MPI) or reference (the NumPy solver, serial)")
    s.add_argument("--no-progress", action="store_true", help="no progress bar")
    s.add_argument("--analyze", action="store_true", help="analyse the run when it finishes (as `analyze`)")
    s.add_argument("--resume", action="store_true",
                   help="continue an interrupted run folder from its last restart file")
    s.set_defaults(func=cmd_run)

    s = sub.add_parser("extend", help="continue a finished run to a later end time, in a new folder, from its "
                       "last restart file")
    s.add_argument("run_dir", help="a finished LAMMPS run folder (kept as it is)")
    s.add_argument("--end-time-us", type=float, required=True, help="the new end time (us), after the run's own")
    s.add_argument("-o", "--output", required=True, help="the new run folder")
    s.add_argument("--np", type=int, default=None, help="MPI ranks (default: the finished run's)")
    s.add_argument("--force", action="store_true", help="overwrite a finished run in the new folder")
    s.add_argument("--no-progress", action="store_true", help="no progress bar")
    s.add_argument("--analyze", action="store_true", help="analyse the longer run when it finishes (as `analyze`)")
    s.set_defaults(func=cmd_extend)

    s = sub.add_parser("analyze", help="analyse a run folder: results.h5, figures/*.png, summary.json")
    s.add_argument("run_dir", help="a run folder that has run")
    s.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    s.add_argument("--movie", nargs="?", const="drop", choices=["drop", "speed"], default=None,
                   help="also write figures/collision.mp4 (ffmpeg) or .gif (Pillow), coloured by drop "
                        "(the default) or by speed")
    s.set_defaults(func=cmd_analyze)
    return p


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    level = logging.WARNING - 10 * min(args.verbose + 1, 2)
    logging.basicConfig(level=level, format="%(levelname)s %(name)s: %(message)s")
    # MDAnalysis reports every step of its readers and analyses at INFO; only -vv shows them
    logging.getLogger("MDAnalysis").setLevel(logging.DEBUG if args.verbose >= 2 else logging.ERROR)
    try:
        return args.func(args)
    except ScenarioError as exc:
        log.error("%s", exc)
        return EXIT_INPUT
    except LammpsDropsError as exc:
        log.error("%s", exc)
        return EXIT_RUN


if __name__ == "__main__":
    sys.exit(main())
