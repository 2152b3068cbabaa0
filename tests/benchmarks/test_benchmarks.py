"""The benchmark runner and every benchmark module run at a tiny size so they cannot rot."""

import json
import subprocess
import sys


def test_benchmarks_run_small(root, tmp_path):
    out = tmp_path / "bench.json"
    proc = subprocess.run([sys.executable, str(root / "benchmarks" / "run.py"), "--small", "--out", str(out)],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    doc = json.loads(out.read_text())
    assert doc["small"] is True
    rows = doc["rows"]
    modules = {r["module"] for r in rows}
    expected = {p.stem for p in (root / "benchmarks").glob("bench_*.py")}
    assert modules == expected and {"bench_sweep", "bench_scaling"} <= modules
    names = {r["name"] for r in rows}
    assert {"optim --help start-up", "optim design --distance 42, bundled catalogs",
            "design search, bundled catalogs, one scenario",
            "chain sweep (evaluation + feasibility + front) vs numpy a*b+c", "chain sweep vs plain Python loop",
            "dask engine scaling, 1 vs 2 workers"} <= names
    assert any(n.startswith("peak memory, ") for n in names)
    assert any(n.startswith("search kernel, one chunk of ") for n in names)
    for r in rows:
        assert r["toolkit_s"] > 0 and r["baseline_s"] > 0 and r["ratio"] > 0 and r["n"] > 0, r
    for name in names:
        assert name in proc.stdout  # the printed table
