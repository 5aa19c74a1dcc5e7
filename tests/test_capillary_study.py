"""The capillary study's tiny mode runs end to end (its physics is in validation/capillary/REPORT.md)."""
from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_capillary_study_tiny(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "validation" / "capillary" / "run.py"), "--tiny", "--work",
                        str(tmp_path / "work"), "--out", str(tmp_path / "out")], capture_output=True, text=True,
                       timeout=900)
    assert r.returncode == 0, r.stderr[-3000:]
    text = (tmp_path / "out" / "REPORT.md").read_text()
    res = json.loads((tmp_path / "out" / "results.json").read_text())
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
