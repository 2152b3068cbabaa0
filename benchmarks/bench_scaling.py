"""Benchmark: 1 against 2 Dask workers on a search-kernel sweep, end to end (the dask engine's scaling).

The sweep is ``studies/specs/cost_vs_tjt.toml`` (30 scenarios, 1.7e6 designs with the search
kernel's exact battery optimum) with ``chunk_size = 2`` (15 tasks); ``small`` uses
``studies/specs/small.toml``. Each engine runs on a LocalCluster started beforehand (processes,
one thread each), so cluster start-up is not timed; the time is the manifest's
``timings_s.total``: every task computed and its files written, designs.parquet assembled (it
grows in chunk order while the workers compute) and pareto.csv written; no figures. Median of the
runs. The pareto.csv of every run is checked byte-identical to the local engine's, whose chunk
rate is the search kernel's designs/s. ratio = 1-worker time / 2-worker time, target >= 1.8 on
2 cores; the note says what limits it (the serial part: the driver's designs.parquet appends and
pareto.csv; the last task's tail when 15 tasks meet 2 workers; other load on the machine).
"""

from __future__ import annotations

import logging
import os
import statistics
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _spec(folder, small):
    from optim import sweep

    if small:
        return sweep.load_spec(ROOT / "studies" / "specs" / "small.toml")
    text = (ROOT / "studies" / "specs" / "cost_vs_tjt.toml").read_text().replace("chunk_size = 5", "chunk_size = 2")
    path = Path(folder) / "cost_vs_tjt_chunk2.toml"
    path.write_text(text)
    return sweep.load_spec(path)


def _timed(spec, out, **engine):
    from optim import sweep

    manifest = sweep.run_sweep(spec, out, progress=False, figures=False, **engine)
    return manifest, (Path(out) / "pareto.csv").read_bytes()


def run(small=False):
    from dask.distributed import Client, LocalCluster

    repeats = 1 if small else 3
    with tempfile.TemporaryDirectory() as tmp:
        spec = _spec(tmp, small)
        local, reference = _timed(spec, Path(tmp) / "local")
        result = {}
        for workers in (1, 2):
            with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0",
                              silence_logs=logging.ERROR) as cluster, Client(cluster):
                runs = []
                for k in range(repeats):
                    manifest, csv = _timed(spec, Path(tmp) / f"w{workers}-{k}", engine="dask",
                                           scheduler=cluster.scheduler_address)
                    if csv != reference:
                        raise AssertionError(f"pareto.csv of {workers} worker(s) differs from the local engine's")
                    runs.append((manifest["timings_s"]["total"], manifest["timings_s"]["chunks"]))
                result[workers] = (statistics.median(r[0] for r in runs), statistics.median(r[1] for r in runs))
    (one, one_chunks), (two, two_chunks) = result[1], result[2]
    speedup = one / two
    load = os.getloadavg()[0]
    limit = ("" if speedup >= 1.8 else
             f"; below target: serial part (designs.parquet appends + pareto.csv) {max(two - two_chunks, 0):.1f} s "
             f"of {two:.1f} s, {spec.n_chunks} tasks on 2 workers leave a tail, load average {load:.1f} on "
             f"{os.cpu_count()} cores")
    designs = local["counts"]["designs_rows"]
    return [{"name": "dask engine scaling, 1 vs 2 workers", "toolkit_s": two, "baseline": "1 worker",
             "baseline_s": one, "ratio": speedup, "n": spec.n_chunks,
             "note": f"{spec.path.name}, {spec.n_chunks} tasks, search kernel; speed-up {speedup:.2f}x end to end "
                     f"(target >= 1.8), chunk phase {one_chunks / two_chunks:.2f}x{limit}; pareto.csv byte-identical "
                     f"to local; local engine: {designs} designs at {local['timings_s']['designs_per_s']:.3g} "
                     "designs/s (search kernel, files written)"}]
