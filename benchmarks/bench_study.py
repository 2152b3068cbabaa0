"""Benchmark: ``optim study cost-vs-tjt`` end to end, against its sweep's chunk phase.

The study runs the search-kernel sweep ``studies/specs/cost_vs_tjt.toml`` (30 scenarios, 1.7e6
designs) with its figures, then its own table and figure. The time is the wall time of the command
in a subprocess (interpreter start-up included); the baseline is the sweep's chunk phase
(``timings_s.chunks`` of its manifest), so ratio - 1 is everything else: the figures, reading
back designs.parquet, the study's own outputs. ``small`` runs ``--small``.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def run(small=False):
    with tempfile.TemporaryDirectory() as tmp:
        argv = [sys.executable, "-m", "optim", "study", "cost-vs-tjt", "--out", str(Path(tmp) / "study")]
        t = time.perf_counter()
        subprocess.run(argv + (["--small"] if small else []), check=True, capture_output=True, cwd=ROOT)
        total = time.perf_counter() - t
        manifest = json.loads((Path(tmp) / "study" / "sweep" / "manifest.json").read_text())
    chunks, sweep_total = manifest["timings_s"]["chunks"], manifest["timings_s"]["total"]
    return [{"name": "optim study cost-vs-tjt, end to end", "toolkit_s": total, "baseline": "its sweep's chunk phase",
             "baseline_s": chunks, "ratio": total / chunks, "n": manifest["counts"]["designs_rows"],
             "note": f"sweep {sweep_total:.1f} s of which chunks {chunks:.1f} s and figures "
                     f"{sweep_total - chunks:.1f} s; the rest is start-up and the study's own table and figure"}]
