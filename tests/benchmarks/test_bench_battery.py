"""The battery benchmark runs at the small size and its answers agree (speed is for make bench, not tests)."""

import importlib.util


def test_bench_small(root):
    spec = importlib.util.spec_from_file_location("bench_battery", root / "benchmarks" / "bench_battery.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    rows = module.run(small=True)
    assert [r["name"] for r in rows] == ["battery-bisection", "battery-approx"]
    for row in rows:
        assert set(row) == {"name", "toolkit_s", "baseline", "baseline_s", "ratio", "n", "note"}
        assert row["n"] == 10_000 and row["toolkit_s"] > 0 and row["baseline_s"] > 0
        assert row["ratio"] == row["baseline_s"] / row["toolkit_s"]
    bis = rows[0]
    dm = float(bis["note"].split("max |dm_b| = ")[1].split(" kg")[0])
    assert dm <= 1e-6
