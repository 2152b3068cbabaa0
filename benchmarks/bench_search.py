"""The joint design search on the bundled catalogs for one scenario, against the chain model."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import median_time  # noqa: E402  (benchmarks/timing.py)


def run(small=False):
    from optim import catalog
    from optim.model import chain
    from optim.design import search

    drones, cells = catalog.drones(), catalog.cells()
    sc = search.Scenario(objective="energy", max_tjt=60 * 3600.0, resize=(0.5, 2.0), payload=0.1, exponent=1.5)
    repeats = 2 if small else 7
    t_search, res = median_time(lambda: search.evaluate(drones, cells, sc), repeats)
    t_chain, grid = median_time(lambda: chain.chain_grid(drones, cells, 100e3, 0.1), repeats)
    return [{"name": "design search, bundled catalogs, one scenario", "toolkit_s": t_search,
             "baseline": "chain_grid of the same catalogs (closed form, stock battery)", "baseline_s": t_chain,
             "ratio": t_search / t_chain, "n": len(res.designs),
             "note": f"{len(res.designs)} designs with exact battery optimum, {len(res.designs) / t_search:.3g} designs/s"}]
