"""The benchmark suite's quick mode, so that it cannot rot (it reports numbers; it asserts none)."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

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
