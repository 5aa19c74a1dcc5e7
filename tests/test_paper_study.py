"""The paper study's tiny mode runs end to end (its physics is in validation/paper/REPORT.md)."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_paper_study_tiny(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "validation" / "paper" / "run.py"), "--tiny", "--work",
                        str(tmp_path / "work"), "--out", str(tmp_path / "out")], capture_output=True, text=True,
                       timeout=900)
    assert r.returncode == 0, r.stderr[-3000:]
    text = (tmp_path / "out" / "REPORT.md").read_text()
    res = json.loads((tmp_path / "out" / "results.json").read_text())
    assert set(res["cases"]) == {"coalescence@0.16", "fragmentation@0.16", "flocculation@0.16"}
    for case in res["cases"].values():  # every row filled from a run
        assert case["regime"] and case["speeds"]["interior_mps"] > 0 and case["particles"] > 4000
    assert "## Sensitivity" in text and "## Effective surface tension" in text
    assert len(res["tension"]) == 6
