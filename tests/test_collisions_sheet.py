"""validation/collisions/sheet.py: the circular rim's momentum balance it compares with, and its tiny
mode (its physics is in validation/collisions/SHEET.md)."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from conftest import load_study


def test_a_straight_rim_moves_at_culicks_speed():
    """A sheet so wide that its rim is straight: the balance d(M V)/dt = 2 sigma gives V = V_TC / (1 +
    e / (2 V_TC t)) from the half-thickness of liquid the rim starts with, 0.4 % under Culick's speed at
    1 ms for a 20 um sheet; the torus's own tension adds pi a / 2R, 2e-3 here.  Bound 1 %."""
    mod = load_study("collisions", "sheet")
    e_um, rho, sigma = 20.0, 1.0, 72.0
    t = np.array([500.0, 1000.0])
    m = mod.rim_model(e_um, rho, sigma, 1.0e5, t, 0.5 * e_um)
    culick = math.sqrt(2 * sigma / (rho * e_um))
    assert m["speed_mps"][-1] == pytest.approx(culick, rel=0.01)
    # and from rest it is slower early on, as the liquid it starts with has to be set moving
    assert m["speed_mps"][0] < m["speed_mps"][-1]


def test_a_circular_rims_centre_outruns_culick_and_its_edge_lags():
    """Pulling in, a circular rim is a torus whose own tension pulls it in too (the hoop force sigma pi a
    per length over R): its centre runs faster than Culick's speed; its outer edge, R + a, slower, as the
    tube fattens with the liquid it gathers (a 20 um sheet 250 um across, 24-48 us in)."""
    mod = load_study("collisions", "sheet")
    e_um, rho, sigma, r0 = 20.0, 1.0, 72.0, 250.0
    culick = math.sqrt(2 * sigma / (rho * e_um))
    t = np.array([24.0, 48.0])
    m = mod.rim_model(e_um, rho, sigma, r0, t, 0.5 * e_um)
    assert np.all(m["speed_mps"] > culick)
    assert (m["edge_um"][0] - m["edge_um"][1]) / (t[1] - t[0]) < culick


@pytest.mark.slow
def test_sheet_tiny_mode_writes_the_tables(tmp_path):
    mod = load_study("collisions", "sheet")
    assert mod.main(["--tiny", "--work", str(tmp_path / "work"), "--out", str(tmp_path / "out")]) == 0
    res = json.loads((tmp_path / "out" / "sheet.json").read_text())
    text = (tmp_path / "out" / "SHEET.md").read_text()
    assert "| layers |" in text and (tmp_path / "out" / "figures" / "sheet.png").is_file()
    (run,) = res["results"]
    assert run["layers"] == 2 and run["particles"] > 0 and run["speed_mps"] > 0  # the edge moves in
    share = {row[0]: row[1] for row in res["flat"]}
    # a single layer's colour gradient cancels by symmetry (but for the 2 % jitter); a thick sheet's
    # two faces are each a half-space, which lambda = 2 is calibrated on: 0.970 measured at 8 layers,
    # 16 across (the sheet's inner part only 66 um in radius); bound 5 %
    assert share[1] < 0.05
    assert share[8] == pytest.approx(1.0, abs=0.05)
    assert share[1] < share[2] < share[3] < share[4]


def test_a_thick_sheets_cut_edge_is_pulled_with_two_sigma_and_its_hoop():
    """The CSF on the cut edge of a flat sheet 6 layers thick (1.7 supports) at the collisions study's 32-across
    numerics, at rest: its pull per length is the continuum's, the two faces' 2 sigma and the circular edge's
    hoop tension (1.18 x 2 sigma here): 0.99 of it measured (the thinner sheets' shortfall, 0.69 at 2 layers,
    is SHEET.md's finding, not asserted); bound 5 %: the surface-referred curvature reads a resting drop's
    pressure 3-4 % above 2 sigma / R (docs/equations.md), and the cut edge is no smoother."""
    mod = load_study("collisions", "sheet")
    pull = mod.edge_pull(6, 32.0)
    assert pull["pull"] == pytest.approx(pull["continuum"], rel=0.05)
