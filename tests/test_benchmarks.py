"""The benchmark runner itself runs at a tiny size so it cannot rot."""

import json
import subprocess
import sys


def test_benchmarks_run_small(root, tmp_path):
    out = tmp_path / "bench.json"
    proc = subprocess.run([sys.executable, str(root / "benchmarks" / "run.py"), "--small", "--only", "bench_s",
                           "--out", str(out)], capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    rows = json.loads(out.read_text())["rows"]
    names = {r["name"] for r in rows}
    assert {"optim --help start-up", "design search, bundled catalogs, one scenario"} <= names
    assert all(r["toolkit_s"] > 0 and r["baseline_s"] > 0 for r in rows)
