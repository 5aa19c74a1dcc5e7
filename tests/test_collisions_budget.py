"""validation/collisions/budget.py's tiny mode: the heat-by-term runs, their level-set areas and the
budget's sums (its physics is in validation/collisions/BUDGET.md)."""
from __future__ import annotations

import json
import math

import pytest

from conftest import load_study


@pytest.mark.slow
def test_budget_tiny_mode_measures_the_drops_and_closes_the_heat(tmp_path):
    mod = load_study("collisions", "budget")
    assert mod.main(["--tiny", "--work", str(tmp_path / "work"), "--out", str(tmp_path / "out")]) == 0
    res = json.loads((tmp_path / "out" / "budget.json").read_text())
    assert "We 29.5, 16 particles across" in (tmp_path / "out" / "BUDGET.md").read_text()
    spheres_um2 = 2 * 4 * math.pi * 150.0**2  # two 300 um drops
    for run in res["runs"]:
        rows = run["budget"]["rows"]
        # the level set of a kernel-smoothed sphere lies inside it, by more the wider the kernel:
        # -3.8 % at 12 across, -4.4 % at 16 (support 3.5 spacings); a wrong kernel or volume is off by far more
        assert -0.06 < rows[0]["area_um2"] / spheres_um2 - 1 < 0.0, run["ppd"]
        # the frames' heat adds up to the dump's own change of IE but for the rectangle rule's ends
        # against the integrator's trapezoid, one step's heating of the run's few hundred: 1 %
        heat = sum(sum(r["heat"]) for r in rows)
        d_ie = rows[-1]["ie"] - rows[0]["ie"]
        assert d_ie > 0 and abs(heat - d_ie) < 0.01 * d_ie, run["ppd"]
        assert all(r["heat"][1] >= 0 for r in rows)  # artificial viscosity only heats
        # the centre's thickness at the start: a cylinder about the impact axis through both drops, its mean
        # chord 0.993 of two diameters (radius a sixth of theirs); it holds a few columns of the packing:
        # +2.6 % measured at 12 and 16 across, bound 6 %
        assert rows[0]["centre_thickness_um"] == pytest.approx(2 * 300.0, rel=0.06), run["ppd"]


def test_set_overrides_reach_the_scenario_and_name_its_runs():
    """budget.py --set: each override is applied to the study's point and named in the run's name, so
    that two settings never share a run folder; without one the point is the study's own (its runs reused)."""
    mod = load_study("collisions", "budget")
    plain = mod.budget_scenario(29.5, 16.0, 460.0)
    level = mod.budget_scenario(29.5, 16.0, 460.0, overrides=["numerics.tension_curvature=level"])
    pairs = mod.budget_scenario(29.5, 16.0, 460.0, overrides=["numerics.tension_sheet_faces=false"])
    assert plain.name == mod.study.scenario(29.5, 1.0, 16.0, None, "water", 0.005, 0.0, True).name
    assert level.numerics.tension_curvature == "level" and plain.numerics.tension_curvature == "surface"
    assert pairs.numerics.tension_sheet_faces is False and plain.numerics.tension_sheet_faces is True
    assert len({plain.name, level.name, pairs.name}) == 3
    assert level.name == plain.name + "-tension_curvature-level"
    assert level.content_hash() != plain.content_hash()


def test_axis_cover_sees_a_hole_in_a_disc():
    """The share of a circle about the impact axis (x) that the level set covers: a flat disc of 4 layers
    across x (thicker than the support, 3.5 spacings, so its colour reaches 1) covers all of it, the same
    disc with a hole of radius a punched about the axis covers 1 - (a'/R)^2 of a circle of radius R, a'
    the hole's level-set radius; that lies within a spacing of a (a cut edge's level set stands about
    half a spacing from its last particles), and the test bounds it so."""
    import numpy as np

    from lammps_drops.reference import make_kernel

    mod = load_study("collisions", "budget")
    dx, support = 10.0, 35.0
    kernel = make_kernel("wendland")
    g = np.arange(-20, 21) * dx
    X, Y, Z = np.meshgrid((np.arange(4) - 1.5) * dx, g, g, indexing="ij")
    pts = np.column_stack([X.ravel(), Y.ravel(), Z.ravel()])
    rperp = np.hypot(pts[:, 1], pts[:, 2])
    disc = pts[rperp < 180.0]
    radius, hole = 100.0, 50.0
    whole = mod.axis_cover(*mod.colour_grid(disc, np.full(len(disc), dx**3), kernel, support, dx / 2), dx / 2, radius)
    assert whole == 1.0
    holed_pts = disc[np.hypot(disc[:, 1], disc[:, 2]) > hole]
    colour, lo = mod.colour_grid(holed_pts, np.full(len(holed_pts), dx**3), kernel, support, dx / 2)
    cover = mod.axis_cover(colour, lo, dx / 2, radius)
    assert 1 - ((hole + dx) / radius) ** 2 < cover < 1 - ((hole - dx) / radius) ** 2
