"""Benchmark: the cost-vs-TJT spec and study end to end, against their kernel.

Rows:

- ``cost_vs_tjt.toml from the spec``: ``optim sweep studies/specs/cost_vs_tjt.toml --no-report``
  (56 scenarios, 3.4e5 designs, exact battery and panel; every file and the front figures
  written) in a fresh subprocess, median of 3, against the spec's kernel in memory in this process:
  every chunk of the spec through :func:`optim.sweep.engines.run_chunk` (designs table and local
  fronts, no file), median of 3 after one warm-up;
- ``cost_vs_tjt.toml in process, no figures``: :func:`optim.sweep.run_sweep` of the same spec in
  this process (imports and compiled loops warm, ``figures=False``) against the same kernel: what
  the files cost;
- ``optim study cost-vs-tjt``: the study (the same sweep with its figures, then its own table and
  figure) in a subprocess, against its sweep's chunk phase (``timings_s.chunks`` of its manifest),
  so ratio - 1 is everything else: the figures, reading back designs.parquet, the study's outputs.

``small`` runs ``studies/specs/small.toml`` and ``--small``.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import median_time  # noqa: E402  (benchmarks/timing.py)

ROOT = Path(__file__).resolve().parents[1]


def _spec_rows(small, tmp):
    from optim import sweep
    from optim.sweep import engines

    path = ROOT / "studies" / "specs" / ("small.toml" if small else "cost_vs_tjt.toml")
    spec = sweep.load_spec(path)
    repeats = 1 if small else 3
    runs = iter(range(10 ** 6))

    def child():
        argv = [sys.executable, "-m", "optim", "sweep", str(path), "--out", str(Path(tmp) / f"spec-{next(runs)}"),
                "--quiet", "--no-report"]
        subprocess.run(argv, check=True, capture_output=True, cwd=ROOT)

    t_spec, _ = median_time(child, repeats)

    def kernel():
        for index in range(spec.n_chunks):
            engines.run_chunk(spec, index)

    kernel()  # warm-up: catalogs read, compiled loops loaded
    t_kernel, _ = median_time(kernel, repeats)
    t_files, manifest = median_time(lambda: sweep.run_sweep(spec, Path(tmp) / f"in-process-{next(runs)}",
                                                            progress=False, figures=False), repeats)
    designs = manifest["counts"]["designs_rows"]
    kernel_note = f"the kernel: every chunk's designs table and local fronts in memory, {spec.n_chunks} chunks"
    return [{"name": f"{path.name} from the spec (optim sweep, all files and figures)", "toolkit_s": t_spec,
             "baseline": "its kernel in memory", "baseline_s": t_kernel, "ratio": t_spec / t_kernel, "n": designs,
             "note": f"fresh process: start-up, the compiled loops' first load, chunks, files, figures; "
                     f"{kernel_note}"},
            {"name": f"{path.name} in process, no figures", "toolkit_s": t_files, "baseline": "its kernel in memory",
             "baseline_s": t_kernel, "ratio": t_files / t_kernel, "n": designs,
             "note": f"run_sweep(figures=False) with imports warm: chunk files, designs.parquet, pareto.csv, "
                     f"manifest; {kernel_note}"}]


def run(small=False):
    with tempfile.TemporaryDirectory() as tmp:
        rows = _spec_rows(small, tmp)
        argv = [sys.executable, "-m", "optim", "study", "cost-vs-tjt", "--out", str(Path(tmp) / "study")]
        t = time.perf_counter()
        subprocess.run(argv + (["--small"] if small else []), check=True, capture_output=True, cwd=ROOT)
        total = time.perf_counter() - t
        manifest = json.loads((Path(tmp) / "study" / "sweep" / "manifest.json").read_text())
    chunks, sweep_total = manifest["timings_s"]["chunks"], manifest["timings_s"]["total"]
    return rows + [{"name": "optim study cost-vs-tjt, end to end", "toolkit_s": total,
                    "baseline": "its sweep's chunk phase", "baseline_s": chunks, "ratio": total / chunks,
                    "n": manifest["counts"]["designs_rows"],
                    "note": f"sweep {sweep_total:.1f} s of which chunks {chunks:.1f} s and figures "
                            f"{sweep_total - chunks:.1f} s; the rest is start-up and the study's own table and figure"}]
