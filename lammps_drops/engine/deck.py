"""Render the LAMMPS deck from templates/ (Jinja2, undefined variables are errors).

LAMMPS uses ``$x`` and ``${x}`` itself, so the templates use Jinja2's ``{{ }}``;
``StrictUndefined`` turns any misspelled or missing variable into an error
instead of a silently empty field.
"""
from __future__ import annotations

from importlib import resources
from pathlib import Path

import jinja2

from .. import __version__
from ..geometry import ParticleSet
from ..io.dump import HEAT_COLUMNS
from ..scenario import Scenario

DECK_TEMPLATE = "drops.lmp.j2"


def template_dir() -> Path:
    """templates/ shipped in the package (wheel) or at the top of a source checkout."""
    packaged = resources.files("lammps_drops") / "templates"
    if packaged.is_dir():
        return Path(str(packaged))
    src = Path(__file__).resolve().parents[2] / "templates"
    if src.is_dir():
        return src
    raise FileNotFoundError("lammps-drops templates/ not found (broken install?)")


def _env() -> jinja2.Environment:
    return jinja2.Environment(loader=jinja2.FileSystemLoader(str(template_dir())),
                              undefined=jinja2.StrictUndefined, keep_trailing_newline=True,
                              autoescape=False)


def deck_variables(scenario: Scenario, particles: ParticleSet, resume_from: str | None = None,
                   resume_step: int | None = None) -> dict:
    num, mat = scenario.numerics, scenario.material
    ts = scenario.timestep()
    steps = scenario.steps()
    eos = scenario.eos()
    rho_cav = scenario.cavitation_density()
    return {
        "name": scenario.name,
        "hash": scenario.content_hash(),
        "version": __version__,
        "n_particles": len(particles),
        "n_drops": len(scenario.drops),
        "spacing_um": repr(num.spacing_um),
        "mass_pg": repr(particles.mass_pg),
        "kernel": num.kernel,
        "support_um": repr(num.support_um),
        "support_spacings": num.support_spacings,
        "dt_us": repr(ts.dt_us),
        "dt_reason": ts.reason,
        "steps_total": steps["total"],
        "steps_dump": steps["dump"],
        "steps_thermo": steps["thermo"],
        "steps_restart": steps["restart"],
        "resume_from": resume_from,
        "resume_step": resume_step,
        "end_time_us": scenario.run.end_time_us,
        "balance": scenario.run.ranks > 1,
        "pair_style": num.pair_style,
        "alpha": repr(num.alpha),
        "beta": repr(num.beta),
        "viscosity": repr(mat.viscosity_mpas) if mat.viscosity_mpas else 0,
        "viscosity_form": num.viscosity_form,
        "astress_eps": repr(num.astress_eps) if num.astress_eps else 0,
        "astress_n": repr(num.astress_n),
        "delta": repr(num.delta) if num.delta else 0,
        "tension": repr(mat.surface_tension) if mat.surface_tension else 0,
        "tension_model": num.tension_model + {"remove": " conserve", "remove_torque": " conserve_torque"}.get(num.tension_net_force, "")
        + (" surface" if num.tension_curvature == "surface" else "") + (" ownside" if num.tension_own_side else " sheetfaces" if num.tension_sheet_faces else "")
        + (" smoothnormals" if num.tension_smooth_normals else ""),
        "reinit_every": num.reinit_every,
        "reinit_mode": num.reinit_mode,
        "xsph": repr(num.xsph_eps) if num.xsph_eps else 0,
        "shifting": repr(num.shifting) if num.shifting else 0,
        "shift_uref": repr(scenario.largest_expected_speed_mps()),
        "surface_threshold": repr(num.surface_threshold),
        "shift_sheet": num.shift_sheet_normal,
        "rho0": repr(eos.rho0),
        "c0": repr(getattr(eos, "c0_ref", eos.c0)),
        "seed": 12345,
        "dump_digits": scenario.run.dump_digits,
        "heat_columns": list(HEAT_COLUMNS) if scenario.run.heat_by_term else [],
        "courant_limit": repr(num.courant_limit),
        "mach_limit": repr(num.mach_limit),
        "cavitation": repr(rho_cav) if rho_cav else 0,
        "skin_um": repr(num.skin_spacings * num.spacing_um),
    }


def render_deck(scenario: Scenario, particles: ParticleSet, template: str = DECK_TEMPLATE,
                resume_from: str | None = None, resume_step: int | None = None) -> str:
    """The deck; with ``resume_from`` (a restart file) the deck that continues from it to the end."""
    return _env().get_template(template).render(**deck_variables(scenario, particles, resume_from, resume_step))
