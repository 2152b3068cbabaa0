"""A batch study from a script: a sweep built with numpy, queried with SQL, and its HTML report.

The question: for chains of 25-150 km with a 0.1 kg sensor, what is the cheapest chain that
arrives within each journey-time limit, and which drone gives it? The grid is built with numpy
(a dict spec takes numpy arrays as lists), the sweep is the cost-vs-TJT study's model (panel
area continuous with its catalog mass and price, exact per drone, cell and hop count), and the
answer is one SQL query over the sweep's folder. The report is the page a colleague opens.

Run ``python examples/sweep_and_query.py [OUT_DIR]`` (a temporary folder by default). Writes the
sweep's folder (``pareto.csv``, ``designs.parquet``, ``manifest.json``), ``cheapest.csv`` and
``report.html``.
"""

import sys
import tempfile
from pathlib import Path

import numpy as np

import optim

CHEAPEST = """
SELECT distance_km, max_tjt_h, drone, cell_id, hops, round(tjt_h, 2) AS tjt_h, cost_usd
FROM pareto
WHERE front = 'tjt-cost'
QUALIFY row_number() OVER (PARTITION BY distance_km, max_tjt_h ORDER BY cost_usd, tjt_h) = 1
ORDER BY distance_km, max_tjt_h
"""


def spec():
    """The sweep, as a dict [-]: 6 distances x 3 journey-time limits, one payload."""
    return {
        "grid": {"distance_km": np.arange(25, 151, 25), "payload_kg": [0.1], "max_tjt_h": np.array([12, 48, 200])},
        "model": {"objective": "cost", "panel_model": "catalog", "panel_area_range_cm2": [5, 2500],
                  "charging_cost_usd": 100, "max_hops": 60},
        "run": {"chunk_size": 6},
    }


def main(out):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    sweep = optim.run_sweep(spec(), out / "sweep")
    cheapest = optim.query_sweep(sweep.out, CHEAPEST)
    cheapest.to_csv(out / "cheapest.csv", index=False)
    optim.write_report(sweep.out, out / "report.html")
    print(cheapest.to_string(index=False))
    return out


if __name__ == "__main__":
    print("wrote", main(sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp(prefix="sweep_and_query_")))
