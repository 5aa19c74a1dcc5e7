"""The capillary study's tiny mode runs end to end (its physics is in validation/capillary/REPORT.md)."""
from __future__ import annotations

import math

import pytest

from conftest import run_study_tiny


@pytest.mark.slow
def test_capillary_study_tiny(tmp_path):
    text, res = run_study_tiny("capillary", tmp_path)
    for part in ("laplace", "oscillation", "neck", "weber", "paper"):
        assert res[part], part
    # every row measured: a pressure, a frequency, outcomes of runs
    assert all(math.isfinite(row["dp_kpa"]) and row["dp_kpa"] > 0 for row in res["laplace"])
    assert all(math.isfinite(row["omega_0_rad_per_us"]) for row in res["oscillation"])
    assert all(row["outcome"] in ("coalescence", "reflexive separation", "disintegrated", "failed") for row in res["weber"])
    assert {row["case"] for row in res["paper"]} == {"coalescence", "fragmentation", "flocculation"}
    for heading in ("## 1. Laplace", "## 2. Oscillation", "## 3. Neck", "## 4. Head-on", "## 5. The paper"):
        assert heading in text
    assert (tmp_path / "out" / "figures" / "laplace.png").is_file()
