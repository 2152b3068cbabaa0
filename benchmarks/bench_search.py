"""The joint design search on the bundled catalogs: one scenario against the chain model, and the
sweep's search kernel on one chunk of many scenarios against the same chunk scenario by scenario."""

import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import median_time  # noqa: E402  (benchmarks/timing.py)

ROOT = Path(__file__).resolve().parents[1]
#: Target of the search kernel: designs per second on one core, end to end of a chunk [1/s].
TARGET = 1e6
#: Chunk specs: name -> the cost-vs-TJT study's grid and model (continuous panel), or a
#: fixed-panel question with a resized battery (exponent 1.5: bisections for the optimum).
CHUNKS = {
    "cost-vs-TJT grid, continuous panel": (ROOT / "studies" / "specs" / "cost_vs_tjt.toml").read_text(),
    "fixed panel, resized battery": (ROOT / "studies" / "specs" / "fixed_panel.toml").read_text(),
}


def _chunk_spec(tmp, name, text, small):
    """The spec with every scenario in one chunk (a quarter of the distances with ``small``)."""
    from optim import sweep

    lines = [line for line in text.splitlines() if not line.startswith("chunk_size") and line.strip() != "[run]"]
    text = "\n".join(lines)
    if small:
        text = text.replace("distance_km = [25, 50, 100, 200]", "distance_km = [50]")
    path = Path(tmp) / (name.split(",")[0].replace(" ", "_") + ".toml")
    path.write_text(text + "\n[run]\nchunk_size = 10000\n")
    return sweep.load_spec(path)


def _per_scenario(spec):
    """Today's per-scenario path of the same chunk: evaluate_scenario, one table, the fronts."""
    import pandas as pd

    from optim.sweep import kernels

    drones, cells = kernels.catalogs(spec)
    frame = kernels._typed(pd.concat([kernels.evaluate_scenario(spec, s, drones, cells)
                                      for s in range(spec.n_scenarios)], ignore_index=True))
    return kernels.SearchKernel().designs_table(frame), kernels.scenario_fronts(frame)


def _chunk_parts(spec):
    """Seconds of one chunk's steps (run_search_chunk's three calls): the solve (of it the exact
    panel area and the battery), the table, the fronts."""
    import time

    from optim.design import search, search_batch, search_panel
    from optim.sweep import search_kernel
    from optim.sweep.spec import catalogs

    spent = {}

    def timed(module, name):
        function = getattr(module, name)

        def wrapper(*args):
            start = time.perf_counter()
            out = function(*args)
            spent[name] = spent.get(name, 0.0) + time.perf_counter() - start
            return out
        return function, wrapper

    patched = [(m, n, *timed(m, n)) for m, n in ((search_panel, "panel_optimum"), (search, "_solve"))]
    try:
        for module, name, _, wrapper in patched:
            setattr(module, name, wrapper)
        drones, cells = catalogs(spec)
        first, stop = spec.chunk_range(0)
        values = spec.scenario_values()[first:stop]
        t0 = time.perf_counter()
        out = search_batch.evaluate_chunk(drones, cells, [spec.scenario(v) for v in values])
        t1 = time.perf_counter()
        table = search_kernel.chunk_table(first, values, *out)
        t2 = time.perf_counter()
        search_kernel.chunk_fronts(table)
        t3 = time.perf_counter()
    finally:
        for module, name, function, _ in patched:
            setattr(module, name, function)
    panel = f"panel area {spent['panel_optimum']:.3f} s, " if "panel_optimum" in spent else ""
    return (f"solve {t1 - t0:.3f} s ({panel}battery {spent.get('_solve', 0.0):.3f} s), table {t2 - t1:.3f} s, "
            f"fronts {t3 - t2:.3f} s")


def run(small=False):
    from optim import catalog
    from optim.design import search
    from optim.model import chain
    from optim.sweep import search_kernel

    drones, cells = catalog.drones(), catalog.cells()
    sc = search.Scenario(objective="energy", max_tjt=60 * 3600.0, resize=(0.5, 2.0), payload=0.1, exponent=1.5)
    repeats = 2 if small else 7
    t_search, res = median_time(lambda: search.evaluate(drones, cells, sc), repeats)
    t_chain, grid = median_time(lambda: chain.chain_grid(drones, cells, 100e3, 0.1), repeats)
    rows = [{"name": "design search, bundled catalogs, one scenario", "toolkit_s": t_search,
             "baseline": "chain_grid of the same catalogs (closed form, stock battery)", "baseline_s": t_chain,
             "ratio": t_search / t_chain, "n": len(res.designs),
             "note": f"{len(res.designs)} designs with exact battery optimum, {len(res.designs) / t_search:.3g} designs/s"}]
    with tempfile.TemporaryDirectory() as tmp:
        for name, text in CHUNKS.items():
            spec = _chunk_spec(tmp, name, text, small)
            search_kernel.run_search_chunk(spec, 0)  # warm: imports and the catalogs' cache
            t_chunk, (table, _) = median_time(lambda: search_kernel.run_search_chunk(spec, 0), 1 if small else 3)
            t_single, _ = median_time(lambda: _per_scenario(spec), 1)
            parts = _chunk_parts(spec)
            rate = table.num_rows / t_chunk
            rows.append({
                "name": f"search kernel, one chunk of {spec.n_scenarios} scenarios ({name})", "toolkit_s": t_chunk,
                "baseline": "target 1e6 designs/s/core (ratio = designs/s / 1e6); baseline_s: the same chunk "
                            "scenario by scenario", "baseline_s": t_single, "ratio": rate / TARGET,
                "n": table.num_rows,
                "note": f"{rate:.3g} designs/s, {rate:.3g} designs/s/core (one process), "
                        f"{t_single / t_chunk:.2f}x the per-scenario path; one run: {parts}"})
    return rows
