"""The paper study's tiny mode runs end to end (its physics is in validation/paper/REPORT.md)."""
from __future__ import annotations

import pytest

from conftest import run_study_tiny


@pytest.mark.slow
def test_paper_study_tiny(tmp_path):
    text, res = run_study_tiny("paper", tmp_path)
    cases = {"coalescence@0.16", "fragmentation@0.16", "flocculation@0.16"}
    assert set(res["cases"]) == cases | {f"{c}@paper" for c in cases}  # ours and the paper's whole scheme
    for case in res["cases"].values():  # every row filled from a run
        assert case["regime"] and case["speeds"]["interior_mps"] > 0 and case["particles"] > 4000
    assert "## Sensitivity" in text and "## Effective surface tension" in text
    assert "## The paper's whole scheme beside ours" in text and "reproduces" in text
    assert len(res["tension"]) == 6
