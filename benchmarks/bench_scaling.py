"""Benchmark: 1 against 2 Dask workers on a search-kernel sweep, end to end (the dask engine's scaling).

The sweep is ``studies/specs/cost_vs_tjt.toml`` with a finer grid (distances 25-200 km in six
steps, payloads 0/0.1/0.2 kg: 126 scenarios, about 7.7e5 designs with the exact panel and battery)
and its shipped ``chunk_size = 4`` (32 tasks); ``small`` uses ``studies/specs/small.toml``. Each
engine runs on the LocalCluster the dask engine itself starts (:func:`optim.sweep.engines.local_cluster`:
processes, one thread each, glibc's malloc defaults), started beforehand and warmed by one untimed
sweep, so cluster start-up and the workers' first imports are not timed; the time is the
manifest's ``timings_s.total``: every task computed and its files written, designs.parquet
assembled (it grows in chunk order while the workers compute) and pareto.csv written; no figures.
Median of the runs. The pareto.csv of every run is checked byte-identical to the local engine's.
ratio = 1-worker time / 2-worker time, target >= 1.8 on 2 cores; the note says what limits it
(the driver's own work, which shares the two cores with the workers: dask's scheduling and
transfers, copying the chunk files' row groups into designs.parquet, pareto.csv; the tail when the
tasks meet 2 workers; other load on the machine).
"""

from __future__ import annotations

import resource
import os
import statistics
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _spec(folder, small):
    from optim import sweep

    if small:
        return sweep.load_spec(ROOT / "studies" / "specs" / "small.toml")
    text = (ROOT / "studies" / "specs" / "cost_vs_tjt.toml").read_text()
    finer = text.replace("distance_km = [25, 50, 100, 200]", "distance_km = [25, 50, 75, 100, 150, 200]").replace(
        "payload_kg = [0, 0.2]", "payload_kg = [0, 0.1, 0.2]")
    if finer == text or "chunk_size = 4" not in text:
        raise AssertionError("studies/specs/cost_vs_tjt.toml changed: update bench_scaling's grid")
    text = finer
    path = Path(folder) / "cost_vs_tjt_finer.toml"
    path.write_text(text)
    return sweep.load_spec(path)


driver_cpu = [0.0]  # CPU seconds of this process (the driver) in the last _timed run


def _cpu():
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def _timed(spec, out, **engine):
    from optim import sweep

    start = _cpu()
    manifest = sweep.run_sweep(spec, out, progress=False, figures=False, **engine)
    driver_cpu.append(_cpu() - start)
    return manifest, (Path(out) / "pareto.csv").read_bytes()


def run(small=False):
    from dask.distributed import Client

    from optim.sweep.engines import local_cluster

    repeats = 1 if small else 3
    with tempfile.TemporaryDirectory() as tmp:
        spec = _spec(tmp, small)
        local, reference = _timed(spec, Path(tmp) / "local")
        result = {}
        for workers in (1, 2):
            with local_cluster(workers) as cluster, Client(cluster):
                _timed(spec, Path(tmp) / f"w{workers}-warm-up", engine="dask", scheduler=cluster.scheduler_address)
                runs = []
                for k in range(repeats):
                    manifest, csv = _timed(spec, Path(tmp) / f"w{workers}-{k}", engine="dask",
                                           scheduler=cluster.scheduler_address)
                    if csv != reference:
                        raise AssertionError(f"pareto.csv of {workers} worker(s) differs from the local engine's")
                    runs.append((manifest["timings_s"]["total"], manifest["timings_s"]["chunks"], driver_cpu[-1]))
                result[workers] = tuple(statistics.median(r[k] for r in runs) for k in range(3))
    (one, one_chunks, _), (two, two_chunks, two_driver) = result[1], result[2]
    speedup = one / two
    load = os.getloadavg()[0]
    limit = ("" if speedup >= 1.8 else
             f"; below target: the driver's own work (dask's scheduling, row groups copied, pareto.csv) "
             f"took {two_driver:.2f} s of CPU beside the 2 workers on {os.cpu_count()} cores in {two:.2f} s, "
             f"{spec.n_chunks} tasks on 2 workers leave a tail, load average {load:.1f}")
    designs = local["counts"]["designs_rows"]
    return [{"name": "dask engine scaling, 1 vs 2 workers", "toolkit_s": two, "baseline": "1 worker",
             "baseline_s": one, "ratio": speedup, "n": spec.n_chunks,
             "note": f"{spec.path.name}, {spec.n_chunks} tasks, search kernel; speed-up {speedup:.2f}x end to end "
                     f"(target >= 1.8), chunk phase {one_chunks / two_chunks:.2f}x{limit}; pareto.csv byte-identical "
                     f"to local; local engine: {designs} designs at {local['timings_s']['designs_per_s']:.3g} "
                     "designs/s (search kernel, files written)"}]
