"""Best design per chain length: a distance sweep collected into one DataFrame, plotted to PNG.

For each chain length the design search (drone x cell x panel x hops, optimal battery) runs once
with a payload of 0.1 kg (the panel is counted too, and the bundled drones publish no lift limit:
above 0.2 kg of payload and panel a design is "lift unverified"); the rows are collected into one table, the best design per distance
is picked, and TJT and cost are plotted against the distance.

Run ``python examples/distance_sweep.py [OUT_DIR]`` (a temporary folder by default). Writes
``designs.csv``, ``best.csv`` and ``distance_sweep.png``.
"""

import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

import optim  # noqa: E402

DISTANCES_KM = [10, 25, 50, 100, 200]


def main(out):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    tables = []
    for distance_km in DISTANCES_KM:
        result = optim.run_design(distance_km=distance_km, payload_kg=0.1, top=5)
        tables.append(result.best.assign(distance_km=distance_km))
    designs = pd.concat(tables, ignore_index=True)
    best = optim.best_per_scenario(designs, by="distance_km", objective="tjt")
    designs.to_csv(out / "designs.csv", index=False)
    best.to_csv(out / "best.csv", index=False)

    fig, (ax_t, ax_c) = plt.subplots(1, 2, figsize=(9, 3.5))
    ax_t.plot(best["distance_km"], best["tjt_h"], "o-")
    ax_t.set(xlabel="chain length [km]", ylabel="TJT of the best design [h]")
    ax_c.plot(best["distance_km"], best["cost_usd"], "s-", color="C1")
    ax_c.set(xlabel="chain length [km]", ylabel="its cost [USD]")
    for row in best.itertuples():
        ax_t.annotate(row.drone, (row.distance_km, row.tjt_h), fontsize=6)
    fig.tight_layout()
    fig.savefig(out / "distance_sweep.png", dpi=100)
    plt.close(fig)
    print(best[["distance_km", "drone", "cell_id", "hops", "tjt_h", "cost_usd"]].to_string(index=False))
    return out


if __name__ == "__main__":
    print("wrote", main(sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp(prefix="distance_sweep_")))
