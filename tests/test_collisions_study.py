"""The collisions study's tiny mode runs end to end (its physics is in validation/collisions/REPORT.md)."""
from __future__ import annotations

import pytest

from conftest import run_study_tiny


@pytest.mark.slow
def test_collisions_study_tiny(tmp_path):
    text, res = run_study_tiny("collisions", tmp_path)
    (t,) = res["thresholds"]
    assert t["ratio"] == 1.0 and t["ashgriz_poo_we"] == pytest.approx(18.7, abs=0.05)
    assert len(t["runs"]) == 2  # the first bracket, both ends
    for r in t["runs"]:  # each row is a run's outcome by the binary rule, or a failure that says why
        assert r["outcome"] in ("coalescence", "reflexive separation", "stretching separation", "disintegration",
                                "failed")
        assert r["oh_effective"] > r["oh_physical"] > 0
    assert "## Delta = 1, 8 particles across" in text and "Ashgriz & Poo" in text
