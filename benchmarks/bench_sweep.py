"""Benchmark: the chain sweep (evaluation + feasibility + front) and sweeps run from a spec.

Rows (times: median of several runs, ``time.perf_counter``, same process unless said):

- ``chain sweep vs numpy a*b+c``: :func:`optim.design.fastchain.sweep_front` over 4,000 scenarios x 54
  drones x 25 cells = 5.4e6 designs (blocks of 2^18 designs) against ``a*b+c`` on three float64
  arrays of the same length (the memory-bandwidth limit). ratio = toolkit / baseline, target <= 3.
- ``chain sweep vs Python loop``: the same kernel against a plain Python loop (the same model
  with :mod:`math`, design by design, then a sort-and-scan front per scenario) over the first 74 scenarios
  (99,900 designs), scaled per design; both fronts are checked equal first. ratio = speed-up,
  target >= 100.
- ``large.toml from the spec``: ``optim sweep studies/specs/large.toml --no-report`` (1.4e7
  designs, every file written) in a subprocess, against the in-memory kernel on the same designs.
- ``peak memory, 1e8-design sweep``: ``optim sweep`` of a 1.03e8-design chain spec in a
  subprocess, peak resident set size (``resource.getrusage(RUSAGE_CHILDREN).ru_maxrss`` of a
  fresh child per run) against the same sweep with 1/7 of the scenarios, same chunk size.
"""

from __future__ import annotations

import json
import math
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import median_time  # noqa: E402  (benchmarks/timing.py)

ROOT = Path(__file__).resolve().parents[1]
LARGE = ROOT / "studies" / "specs" / "large.toml"




def _scenarios(n, seed=2026):
    import numpy as np

    from optim.design import fastchain

    rng = np.random.default_rng(seed)
    return fastchain.Scenarios(distance=rng.uniform(10e3, 300e3, n), payload=rng.choice([0.0, 0.1, 0.2, 0.3], n),
                               max_tjt=np.full(n, 1000 * 3600.0), budget=rng.choice([np.inf, 5000.0, 20000.0], n),
                               panel_area=rng.choice([0.005, 0.01, 0.02], n))


def python_loop(cat, sc, opts):
    """The chain model and its per-scenario (tjt, cost) fronts, one design at a time.

    Returns the set of (scenario, drone index, cell index) on the fronts [-].
    """
    front = set()
    for s in range(len(sc)):
        D, m_p = float(sc.distance[s]), float(sc.payload[s])
        max_tjt, budget, area = float(sc.max_tjt[s]), float(sc.budget[s]), float(sc.panel_area[s])
        points = []
        for d in range(cat.drone_id.size):
            for c in range(cat.cell_id.size):  # one design at a time: the whole model per design
                v0, t0, m = float(cat.speed[d]), float(cat.flight_time[d]), float(cat.mass[d])
                lift, mtow = float(cat.lift[d]), float(cat.mtow[d])
                if not math.isfinite(v0) or (m_p > 0 and not math.isfinite(m)):
                    continue  # skipped: no range
                over = (math.isfinite(mtow) and math.isfinite(m) and m + m_p > mtow) or (
                    m_p > 0 and math.isfinite(lift) and m_p > lift) or (
                    not math.isfinite(lift) and not math.isfinite(mtow) and m_p > 0.2 * (1 + 1e-9))  # unverified
                v = v0 * (m / (m + m_p) if m_p > 0 else 1.0)
                q = D / (v * t0)
                near = round(q)
                n = float(near) if abs(q - near) <= 1e-9 * max(1.0, abs(near)) else float(math.ceil(q))
                cost = n * (float(cat.price[d]) + opts.charging_system_cost)
                p_c = float(cat.power_per_area[c]) * area * opts.irradiance_ratio
                tjt = D / v + (n - 1.0) * (float(cat.energy[d]) / p_c)
                feasible = (not over and not cost > budget and (opts.max_hops is None or n <= opts.max_hops)
                            and tjt <= max_tjt)
                if feasible and math.isfinite(cost):
                    points.append((tjt, cost, d, c))
        points.sort()
        best, last = math.inf, None
        for tjt, cost, d, c in points:
            if cost < best or (last is not None and (tjt, cost) == last[:2] and last[2]):
                front.add((s, d, c))
                last = (tjt, cost, True)
            else:
                last = (tjt, cost, False)
            best = min(best, cost)
    return front


def _chain_spec(folder, n_areas):
    """A copy of large.toml with ``n_areas`` panel areas (10, 20, ... cm^2) instead of 4 [-]."""
    areas = [10 * (k + 1) for k in range(n_areas)]
    text = LARGE.read_text().replace("panel_area_cm2 = [50, 100, 200, 400]", f"panel_area_cm2 = {areas}")
    path = Path(folder) / f"chain-{n_areas}-areas.toml"
    path.write_text(text)
    return path


def _sweep_child(spec, out, command=("sweep", "{spec}", "--out", "{out}", "--quiet", "--no-report")):
    """Wall time [s] and peak RSS [MiB] of ``optim sweep SPEC --out OUT --no-report`` (or ``command``,
    with ``{spec}`` and ``{out}`` filled in) in a fresh child."""
    argv = [part.format(spec=spec, out=out) for part in command]
    code = ("import resource, subprocess, sys, time; t = time.perf_counter(); "
            "subprocess.run([sys.executable, '-m', 'optim', *sys.argv[1:]], stdout=subprocess.DEVNULL, "
            "check=True); print(time.perf_counter() - t, "
            "resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024)")
    out_text = subprocess.run([sys.executable, "-c", code, *argv], check=True, capture_output=True,
                              text=True).stdout
    wall, rss = out_text.split()
    return float(wall), float(rss)


def _in_process(spec, tmp, t_front, designs, repeats):
    """run_sweep in this process (imports done) against the fronts-only kernel, the sweep's own
    chunk kernel in memory (every chunk's designs table and front, no file) and the Parquet write
    of the same designs table alone (the floor any sweep that writes designs.parquet pays)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    from optim import sweep
    from optim.sweep import engines, kernels, store

    kernel = kernels.kernel_of(spec)
    runs = iter(range(10 ** 6))
    t_sweep, _ = median_time(lambda: sweep.run_sweep(spec, Path(tmp) / f"in-process-{next(runs)}", progress=False,
                                                     figures=False), repeats)

    def chunks():
        tables = []
        for index in range(spec.n_chunks):
            table, front = engines.run_chunk(spec, index)
            tables.append(kernel.designs_table(table))
            kernel.merge([front])
        return tables

    t_chunks, tables = median_time(chunks, repeats)
    table = pa.concat_tables(tables)
    del tables
    options = store._parquet_options(table.schema, kernel.dictionary_columns)
    t_write, _ = median_time(lambda: pq.write_table(table, Path(tmp) / "floor.parquet",
                                                    row_group_size=spec.chunk_size * (designs // spec.n_scenarios),
                                                    **options), repeats)
    del table
    note = (f"end to end in this process {t_sweep:.2f} s: the fronts-only kernel {t_front:.3f} s, the chunk kernel "
            f"(designs tables + fronts, no file) {t_chunks:.2f} s, the Parquet write of designs.parquet alone "
            f"{t_write:.2f} s (in the sweep the chunks are encoded on two threads while the next ones compute)")
    return [{"name": f"{spec.path.name} end to end in process / fronts-only kernel", "toolkit_s": t_sweep,
             "baseline": "fastchain.sweep_front in memory", "baseline_s": t_front, "ratio": t_sweep / t_front,
             "n": designs, "note": "target <= 3; " + note},
            {"name": f"{spec.path.name} end to end in process / the sweep's chunk kernel in memory",
             "toolkit_s": t_sweep, "baseline": "every chunk's designs table and front, no file",
             "baseline_s": t_chunks, "ratio": t_sweep / t_chunks, "n": designs, "note": note},
            {"name": f"{spec.path.name} end to end in process / Parquet write of its designs alone",
             "toolkit_s": t_sweep, "baseline": "pyarrow write_table, the same settings", "baseline_s": t_write,
             "ratio": t_sweep / t_write, "n": designs, "note": note}]


def _kill_and_resume(spec_path, folder, spec, t_clean):
    """SIGKILL ``optim sweep`` once a third of its chunks exist, ``--resume``, compare with a clean run."""
    import signal

    clean, killed = folder / "large-0", folder / "killed"
    argv = [sys.executable, "-m", "optim", "sweep", str(spec_path), "--out", str(killed), "--quiet", "--no-report"]
    proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    target = max(1, spec.n_chunks // 3)
    deadline = time.monotonic() + 600
    while proc.poll() is None and time.monotonic() < deadline:
        if len(list((killed / "chunks").glob("front-*.parquet"))) >= target if (killed / "chunks").is_dir() else False:
            break
        time.sleep(0.005)
    was_running = proc.poll() is None
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    t = time.perf_counter()
    subprocess.run(argv + ["--resume"], check=True, capture_output=True)
    t_resume = time.perf_counter() - t
    same = (killed / "pareto.csv").read_bytes() == (clean / "pareto.csv").read_bytes()
    if not same:
        raise AssertionError("pareto.csv after kill + resume differs from the clean run")
    kept = json.loads((killed / "manifest.json").read_text())["counts"]["chunks_kept"]
    return {"name": f"{spec_path.name}: SIGKILL after {target} of {spec.n_chunks} chunks, then --resume",
            "toolkit_s": t_resume, "baseline": "clean run", "baseline_s": t_clean, "ratio": t_resume / t_clean,
            "n": spec.n_scenarios, "note": f"killed while running: {was_running}; {kept} chunks kept; pareto.csv "
                                            "byte-identical to the clean run"}


def _tiny_spec(folder, scenarios_per_axis):
    path = Path(folder) / f"tiny-{scenarios_per_axis}.toml"
    d = [10 * (k + 1) for k in range(scenarios_per_axis)]
    path.write_text(f'[grid]\ndistance_km = {d}\npayload_kg = [0, 0.2]\nmax_tjt_h = [500]\n\n'
                    f'[run]\nchunk_size = 4\nkernel = "chain"\n')
    return path


def run(small=False):
    import numpy as np

    from optim import catalog, sweep
    from optim.design import fastchain

    cat = fastchain.Catalog.from_frames(catalog.drones(), catalog.cells())
    opts = fastchain.Options()
    per = cat.designs_per_scenario
    n_sc = 40 if small else 4000
    repeats = 3 if small else 7
    sc = _scenarios(n_sc)
    fastchain.sweep_front(cat, sc, opts)
    t_kernel, res = median_time(lambda: fastchain.sweep_front(cat, sc, opts), repeats)
    n = res["designs"]
    rng = np.random.default_rng(1)
    a, b, c = rng.random(n), rng.random(n), rng.random(n)
    t_numpy, _ = median_time(lambda: a * b + c, repeats)
    del a, b, c
    rows = [{"name": "chain sweep (evaluation + feasibility + front) vs numpy a*b+c", "toolkit_s": t_kernel,
             "baseline": "numpy a*b+c, float64 arrays of the same length", "baseline_s": t_numpy,
             "ratio": t_kernel / t_numpy, "n": n,
             "note": f"ratio = toolkit/baseline, target <= 3: {t_kernel / t_numpy:.2f}x; "
                     f"{n / t_kernel / 1e6:.0f} M designs/s, {res['feasible']} feasible, {res['scenario'].size} on fronts"}]

    n_loop = 2 if small else 74
    sub = sc.block(0, n_loop)
    t_loop, loop_front = median_time(lambda: python_loop(cat, sub, opts), 1 if small else 3)
    mine = fastchain.sweep_front(cat, sub, opts)
    if set(zip(mine["scenario"].tolist(), mine["drone"].tolist(), mine["cell"].tolist())) != loop_front:
        raise AssertionError("the Python loop and the kernel disagree on the fronts")
    loop_scaled = t_loop / (n_loop * per) * n
    rows.append({"name": "chain sweep vs plain Python loop", "toolkit_s": t_kernel,
                 "baseline": f"Python loop over {n_loop * per} designs, scaled to {n}", "baseline_s": loop_scaled,
                 "ratio": loop_scaled / t_kernel, "n": n,
                 "note": f"ratio = speed-up, target >= 100: {loop_scaled / t_kernel:.0f}x "
                         f"(loop {n_loop * per / t_loop:.3g} designs/s); fronts checked equal"})

    with tempfile.TemporaryDirectory() as tmp:
        spec_path = _tiny_spec(tmp, 3) if small else LARGE
        spec = sweep.load_spec(spec_path)
        designs = spec.n_scenarios * per
        times = []
        for k in range(1 if small else 3):
            times.append(_sweep_child(spec_path, Path(tmp) / f"large-{k}")[0])
        t_spec = statistics.median(times)
        all_sc = sweep.chain_scenarios(spec, 0, spec.n_scenarios)[0]
        t_mem, _ = median_time(lambda: fastchain.sweep_front(cat, all_sc, sweep.chain_options(spec)), 3)
        rows.append({"name": f"{spec_path.name} from the spec (optim sweep, all files)", "toolkit_s": t_spec,
                     "baseline": "the kernel in memory on the same designs", "baseline_s": t_mem,
                     "ratio": t_spec / t_mem, "n": designs,
                     "note": f"{designs:.3g} designs, {designs / t_spec / 1e6:.2f} M designs/s end to end incl. "
                             "interpreter start-up, chunk checkpoints, designs.parquet, pareto.csv"})
        rows.extend(_in_process(spec, tmp, t_mem, designs, 1 if small else 3))

        rows.append(_kill_and_resume(spec_path, Path(tmp), spec, t_spec))

        if small:
            big_path, ref_path = _tiny_spec(tmp, 6), _tiny_spec(tmp, 2)
        else:
            big_path, ref_path = _chain_spec(tmp, 29), LARGE
        big, ref = sweep.load_spec(big_path), sweep.load_spec(ref_path)
        t_big, rss_big = _sweep_child(big_path, Path(tmp) / "big")
        t_ref, rss_ref = _sweep_child(ref_path, Path(tmp) / "ref")
        n_big, n_ref = big.n_scenarios * per, ref.n_scenarios * per
        rows.append({"name": f"peak memory, {n_big:.3g}-design sweep", "toolkit_s": t_big,
                     "baseline": f"same chunk size, {n_ref:.3g} designs", "baseline_s": t_ref,
                     "ratio": rss_big / rss_ref, "n": n_big,
                     "note": f"peak RSS {rss_big:.0f} MiB vs {rss_ref:.0f} MiB ({n_big / n_ref:.1f}x the designs; "
                             f"ratio = RSS ratio); chunk {big.chunk_size} scenarios = {big.chunk_size * per} designs"})
    return rows
