"""The benchmark suite's quick mode, so that it cannot rot (it reports numbers; it asserts none)."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from conftest import load_study

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_performance_benchmark_quick_mode(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "validation" / "performance" / "run.py"), "--quick", "--out",
                        str(tmp_path)], capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr[-3000:]
    text = (tmp_path / "REPORT.md").read_text()
    for heading in ("Pair styles on identical particles", "Cost against particle count", "End to end", "Targets"):
        assert heading in text
    assert (tmp_path / "scaling.png").stat().st_size > 10_000


def test_water_terms_report_sets_a_measurement_beside_the_one_it_replaced():
    """--water-terms keeps the measurement it replaces; the report gives both and the ratio, and a
    variant the older one lacks gets dashes, not a made-up ratio."""
    mod = load_study("performance")
    row = {"neighbours": 94.0, "particles": 7918, "min_ms": 1.0, "max_ms": 3.0}
    wt = {"commit": "new1234", "date": "2026-12-22", "steps": 100, "repeats": 3,
          "rows": [dict(row, variant="a", step_ms=10.0), dict(row, variant="b", step_ms=20.0)],
          "previous": {"commit": "old1234", "date": "2026-12-18",
                       "rows": [dict(row, variant="a", step_ms=15.0)]}}
    lines = mod._water_terms_lines(wt)
    assert "| a | 94 | 10.0 (1.0-3.0) | 1.00 | 1.00 | 15.0 | 1.50x |" in lines
    assert "| b | 94 | 20.0 (1.0-3.0) | 2.00 | 2.00 | - | - |" in lines
    assert any("`old1234` on 2026-12-18" in x for x in lines)
