"""Run every benchmark (``benchmarks/bench_*.py``), print one table and write it as JSON.

Each module defines ``run(small=False) -> list[dict]`` whose rows measure the toolkit against a
baseline in the same process: ``name, toolkit_s, baseline, baseline_s, ratio, n, note``.

Modules with ``HUGE = True`` (``bench_huge``: minutes, a gigabyte of disk) run only with ``--huge``
(and, tiny, with ``--small``).

Usage: ``python benchmarks/run.py [--small] [--huge] [--only NAME] [--out benchmarks/results/bench.json]``.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import platform
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
COLUMNS = ("name", "toolkit_s", "baseline", "baseline_s", "ratio", "n", "note")


def modules(only=None, huge=False, small=False):
    for path in sorted(HERE.glob("bench_*.py")):
        if only and only not in path.stem:
            continue
        spec = importlib.util.spec_from_file_location(path.stem, path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        if getattr(module, "HUGE", False) and not (huge or small):  # --small runs it tiny
            continue
        yield path.stem, module


def collect(small=False, only=None, huge=False):
    rows = []
    for name, module in modules(only, huge, small):
        started = time.perf_counter()
        for row in module.run(small=small):
            rows.append({**{k: row.get(k) for k in COLUMNS}, "module": name})
        print(f"{name}: {time.perf_counter() - started:.1f} s", file=sys.stderr)
    return rows


def table(rows):
    def fmt(v):
        if isinstance(v, float):
            return f"{v:.4g}"
        return "" if v is None else str(v)

    cols = ("name", "toolkit_s", "baseline", "baseline_s", "ratio", "n", "note")
    widths = {c: max(len(c), *(len(fmt(r[c])) for r in rows)) if rows else len(c) for c in cols}
    lines = ["  ".join(c.ljust(widths[c]) for c in cols)]
    lines += ["  ".join(fmt(r[c]).ljust(widths[c]) for c in cols) for r in rows]
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description="optim benchmarks")
    parser.add_argument("--small", action="store_true", help="tiny sizes (seconds); used by the test suite")
    parser.add_argument("--only", help="run only modules whose name contains this")
    parser.add_argument("--huge", action="store_true", help="also the 1e9-design sweep (bench_huge: minutes, ~1 GB disk)")
    parser.add_argument("--out", default=str(HERE / "results" / "bench.json"), help="JSON output file")
    args = parser.parse_args(argv)
    rows = collect(args.small, args.only, args.huge)
    print(table(rows))
    from optim import io

    doc = {"python": platform.python_version(), "machine": platform.machine(), "small": args.small,
           "huge": args.huge, "load_average": list(__import__("os").getloadavg()), "rows": rows}
    io.write_text(Path(args.out), json.dumps(doc, indent=2, default=float) + "\n")
    print(f"wrote {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
