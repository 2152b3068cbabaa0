"""A user's own drone catalog: write it, load it, rank the drones and design the chain.

The catalog format is the bundled one (``catalogs/drones.csv``): a ``# catalog: drones``
header, a version line, then one row per drone in datasheet units (mAh, V, min, km/h, kg, USD).

Run ``python examples/user_catalog.py [OUT_DIR]`` (a temporary folder by default). Writes
``my_drones.csv``, ``ranking.csv`` and ``designs.csv``.
"""

import sys
import tempfile
from pathlib import Path

import optim

CATALOG = """\
# catalog: drones
# version: 1
drone_id,model,battery_capacity_mAh,battery_voltage_V,flight_time_min,speed_kmh,mass_kg,price_usd,max_takeoff_mass_kg,max_payload_kg,source
1,Scout S1,3000,11.1,22,54,0.95,320,1.40,0.30,vendor datasheet
2,Scout S2,5200,14.8,30,60,1.60,610,2.50,0.60,vendor datasheet
3,Hopper H,1500,7.4,14,40,0.40,150,,,vendor datasheet
"""


def main(out):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / "my_drones.csv"
    path.write_text(CATALOG, encoding="utf-8")
    drones = optim.load_drones(path)

    ranking = optim.rank_drones(distance_km=30, payload_kg=0.1, drones=drones)
    ranking.to_csv(out / "ranking.csv", index=False)
    print(ranking[["rank", "drone", "hops", "tjt_h", "cost_usd"]].to_string(index=False))

    result = optim.run_design(distance_km=30, payload_kg=0.1, max_tjt_h=24, drones=path, top=5)
    result.best.to_csv(out / "designs.csv", index=False)
    print(result.best[["rank", "drone", "cell_id", "hops", "battery_mass_kg", "tjt_h", "cost_usd"]]
          .to_string(index=False))
    return out


if __name__ == "__main__":
    print("wrote", main(sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp(prefix="user_catalog_")))
