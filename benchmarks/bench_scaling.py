"""Benchmark: 1 against 2 Dask workers on the same sweep (the dask engine's scaling).

The sweep is ``studies/specs/cost_vs_tjt.toml`` (30 scenarios, 1.7e6 designs with the search
kernel's exact battery optimum) with ``chunk_size = 2`` (15 tasks); ``small`` uses
``studies/specs/small.toml``. Each engine runs on a LocalCluster started beforehand (processes,
one thread each), so cluster start-up is not timed; the time is the manifest's chunk phase
(``timings_s.chunks``: every task computed and its files written), median of the runs. The
pareto.csv of every run is checked byte-identical to the local engine's. ratio = 1-worker time /
2-worker time, target >= 1.6 on 2 cores.
"""

from __future__ import annotations

import logging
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
    return manifest["timings_s"]["chunks"], manifest["timings_s"]["total"], (Path(out) / "pareto.csv").read_bytes()


def run(small=False):
    from dask.distributed import Client, LocalCluster

    repeats = 1 if small else 3
    with tempfile.TemporaryDirectory() as tmp:
        spec = _spec(tmp, small)
        _, _, reference = _timed(spec, Path(tmp) / "local")
        result = {}
        for workers in (1, 2):
            with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0",
                              silence_logs=logging.ERROR) as cluster, Client(cluster):
                runs = []
                for k in range(repeats):
                    chunks, total, csv = _timed(spec, Path(tmp) / f"w{workers}-{k}", engine="dask",
                                                scheduler=cluster.scheduler_address)
                    if csv != reference:
                        raise AssertionError(f"pareto.csv of {workers} worker(s) differs from the local engine's")
                    runs.append((chunks, total))
                result[workers] = (statistics.median(r[0] for r in runs), statistics.median(r[1] for r in runs))
    (one, one_total), (two, two_total) = result[1], result[2]
    return [{"name": "dask engine scaling, 1 vs 2 workers", "toolkit_s": two, "baseline": "1 worker",
             "baseline_s": one, "ratio": one / two, "n": spec.n_chunks,
             "note": f"{spec.path.name}, {spec.n_chunks} tasks; speed-up {one / two:.2f}x (target >= 1.6) on the chunk "
                     f"phase; end to end incl. serial designs.parquet assembly {one_total:.1f} s -> {two_total:.1f} s "
                     f"({one_total / two_total:.2f}x); pareto.csv byte-identical to local"}]
