"""Study: does the simulated chain-building protocol of [1] (Fig. 2) reproduce Eq. 3?

Compares the discrete-event makespan of :func:`optim.model.schedule.simulate_chain` with Eq. 3 of [1],
TJT = D / v + (n - 1) t_c, over the whole drone catalog at D = 100 km (cell 25, constant sun) with
no airspace limit and with one drone airborne (K = 1, the paper's assumption), and over a grid of
chain lengths for a few drones; then ranks the catalog under the real sun of northern Norway in
March (clear sky, pvlib) starting at dawn. Writes only under ``out`` (atomically):

``catalog_100km.csv``, ``distance_grid.csv``, ``norway_march.csv``, ``difference.png``,
``gantt_k1.png``, ``gantt_norway.png`` and ``findings.md``.

Run ``python studies/eq3_check.py [--out DIR] [--small]``.

References
----------
.. [1] W. Woźniak, M. Jessa, "Selection of Solar Powered Unmanned Aerial Vehicles for a Long
   Range Data Acquisition Chain", Sensors 21 (2021) 2772.
"""

from __future__ import annotations

import argparse
import pathlib

OUT = pathlib.Path(__file__).resolve().parent / "output" / "eq3_check"
NORWAY = (69.65, 18.96)
NORWAY_DAY = "2025-03-15"
#: The study asks whether the protocol reproduces Eq. 3, so it simulates Eq. 3's chain: relays a flight
#: range apart (:data:`optim.model.schedule.SLOT_RULES`; the simulator's default is the design's even hops).
SLOTS = "range"


def _dawn(site, day):
    """First instant of ``day`` (UTC) with the sun above the horizon [-]."""
    import numpy as np
    import pandas as pd

    from optim.model import solar

    times = pd.date_range(pd.Timestamp(day, tz="UTC"), periods=1441, freq="1min")
    sky = solar.clear_sky_irradiance(site, times)
    return times[int(np.flatnonzero(sky["poa"].to_numpy() > 0)[0])]


def main(out=None, small=False):
    """Run the study and return the output folder.

    Parameters
    ----------
    out : str or Path, optional
        Output folder; ``studies/output/eq3_check/`` by default [-].
    small : bool
        A quick subset (fewer drones and distances) for tests [-].

    Returns
    -------
    pathlib.Path
        The output folder [-].
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    import pandas as pd

    from optim import catalog
    from optim.model import chain
    from optim.model import solar
    from optim.io import save_figure, write_csv, write_text
    from optim.model.schedule import journey_time, simulate_chain, single_airborne_makespan
    from optim.plots import gantt_chart

    out = pathlib.Path(out) if out is not None else OUT
    drones = catalog.load_drones()
    drones = drones[drones["speed"].notna()].reset_index(drop=True)
    cell = catalog.find_cell(catalog.load_cells(), 25)
    power = float(chain.panel_power(cell["power_per_area"]))
    if small:
        drones = drones[drones["drone_id"].isin([3, 13, 20, 24])].reset_index(drop=True)

    # 1. the catalog at D = 100 km
    rows = []
    for _, d in drones.iterrows():
        t_c = float(d["battery_energy"]) / power
        for rule in ("ceil", "paper"):
            free = simulate_chain(100e3, d["speed"], d["flight_time"], d["battery_energy"], power, hops=rule,
                                  slots=SLOTS)
            one = simulate_chain(100e3, d["speed"], d["flight_time"], d["battery_energy"], power, hops=rule,
                                 airborne_limit=1, slots=SLOTS)
            bound = float(single_airborne_makespan(100e3, d["speed"], d["flight_time"], t_c, rule, SLOTS))
            rows.append({
                "drone_id": int(d["drone_id"]), "model": d["model"], "hops_rule": rule, "hops": free.hops,
                "flights": free.flights, "flight_min": d["flight_time"] / 60.0, "charge_min": t_c / 60.0,
                "serial_flights_min": (free.hops - 1) * d["flight_time"] / 60.0,
                "eq3_h": free.tjt_h, "makespan_free_h": free.makespan_h,
                "free_minus_eq3_h": free.makespan_h - free.tjt_h,
                "makespan_k1_h": one.makespan_h, "k1_minus_eq3_h": one.makespan_h - one.tjt_h,
                "k1_bound_h": bound / 3600.0, "k1_minus_bound_h": one.makespan_h - bound / 3600.0,
            })
    table = pd.DataFrame(rows)
    write_csv(out / "catalog_100km.csv", table, float_format="%.9g")

    # 2. a grid of chain lengths for a few drones
    picks = [3, 13, 20, 24] if small else [3, 10, 13, 15, 17, 20, 24]
    distances_km = [10, 50, 100, 200] if small else [10, 25, 50, 75, 100, 150, 200]
    grid = []
    for drone_id in picks:
        d = catalog.find_drone(drones, drone_id)
        t_c = float(d["battery_energy"]) / power
        for D in distances_km:
            one = simulate_chain(D * 1e3, d["speed"], d["flight_time"], d["battery_energy"], power, airborne_limit=1,
                                 slots=SLOTS)
            bound = float(single_airborne_makespan(D * 1e3, d["speed"], d["flight_time"], t_c, slots=SLOTS))
            grid.append({"drone_id": drone_id, "model": d["model"], "distance_km": D, "hops": one.hops,
                         "eq3_h": one.tjt_h, "makespan_k1_h": one.makespan_h,
                         "k1_minus_eq3_h": one.makespan_h - one.tjt_h,
                         "k1_bound_h": bound / 3600.0})
    grid = pd.DataFrame(grid)
    write_csv(out / "distance_grid.csv", grid, float_format="%.9g")

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(12, 4.6), dpi=110)
    ceil = table[table["hops_rule"] == "ceil"]
    x = np.arange(len(ceil))
    a1.bar(x, ceil["k1_minus_eq3_h"], color="#1f77b4", label="K = 1")
    a1.plot(x, ceil["free_minus_eq3_h"], "o", color="#c62828", ms=3, label="K = n (no limit)")
    a1.set_xticks(x, ceil["drone_id"].astype(str), fontsize=6, rotation=90)
    a1.set_xlabel("drone id")
    a1.set_ylabel("simulated makespan - Eq. 3 [h]")
    a1.set_title("Catalog, D = 100 km, cell 25, constant sun")
    a1.legend(frameon=False)
    for drone_id, g in grid.groupby("drone_id"):
        a2.plot(g["distance_km"], g["k1_minus_eq3_h"], "o-", ms=3, label=f"{drone_id} {g['model'].iloc[0]}")
    a2.set_xlabel("chain length D [km]")
    a2.set_ylabel("K = 1 makespan - Eq. 3 [h]")
    a2.set_title("One drone airborne: excess over Eq. 3")
    a2.legend(fontsize=7, frameon=False)
    for ax in (a1, a2):
        ax.grid(color="#e0e0e0", lw=0.6)
        ax.set_axisbelow(True)
    fig.tight_layout()
    save_figure(out / "difference.png", fig)

    worst = ceil.loc[ceil["k1_minus_eq3_h"].idxmax()]
    d = catalog.find_drone(drones, int(worst["drone_id"]))
    gantt_chart(simulate_chain(100e3, d["speed"], d["flight_time"], d["battery_energy"], power, airborne_limit=1,
                               slots=SLOTS),
                out / "gantt_k1.png",
                title=f"{d['model']}, D = 100 km, cell 25, K = 1 (largest excess over Eq. 3)")

    # 3. real sun: northern Norway in March, from dawn
    site = solar.Site(*NORWAY)
    dawn = _dawn(site, NORWAY_DAY)
    sun = solar.PowerProfile(solar.ClearSkyIrradiance(site, dawn), float(cell["power_per_area"]))
    all_drones = drones
    tjt = journey_time(100e3, all_drones["speed"].to_numpy(), all_drones["flight_time"].to_numpy(),
                       all_drones["battery_energy"].to_numpy(), sun, slots=SLOTS)
    norway = pd.DataFrame({
        "drone_id": all_drones["drone_id"], "model": all_drones["model"],
        "hops": chain.hop_count(100e3, all_drones["flight_range"].to_numpy()),
        "eq3_h": chain.total_journey_time(100e3, all_drones["speed"], chain.hop_count(100e3, all_drones["flight_range"]),
                                          all_drones["battery_energy"] / power) / 3600.0,
        "real_sun_tjt_h": tjt / 3600.0,
    }).sort_values("real_sun_tjt_h", kind="stable").reset_index(drop=True)
    norway["rank_real_sun"] = np.arange(1, len(norway) + 1)
    norway["rank_eq3"] = norway["eq3_h"].rank(method="min").astype(int)
    best = norway.iloc[0]
    b = catalog.find_drone(drones, int(best["drone_id"]))
    best_sim = simulate_chain(100e3, b["speed"], b["flight_time"], b["battery_energy"], sun, slots=SLOTS)
    norway["simulated_h"] = np.nan
    norway.loc[0, "simulated_h"] = best_sim.makespan_h
    write_csv(out / "norway_march.csv", norway, float_format="%.9g")
    gantt_chart(best_sim, out / "gantt_norway.png",
                title=f"{b['model']}, 100 km at {NORWAY[0]} N {NORWAY[1]} E from {dawn:%Y-%m-%d %H:%M} UTC")
    daily = solar.daily_energy(site, NORWAY_DAY, float(cell["power_per_area"])) / 3600.0

    # 4. findings
    k1 = ceil["k1_minus_eq3_h"]
    differ = ceil[k1 > 1e-9]
    regime = ((ceil["charge_min"] >= ceil["serial_flights_min"]) == (k1 <= 1e-9)).all()
    at_bound = int((table["k1_minus_bound_h"].abs() <= 1e-9).sum())
    lines = [
        "# Simulated chain building vs Eq. 3 of the selection paper",
        "",
        "Cell 25 (constant sun, 1000 W/m2, 100 cm2), bundled catalog, drones with a speed"
        f" ({len(ceil)} drones){' - small subset' if small else ''}.",
        "",
        "## No airspace limit (K = n)",
        "",
        f"Largest |makespan - Eq. 3| over the catalog and both hop rules: "
        f"{table['free_minus_eq3_h'].abs().max():.3g} h. The lead makes n flights of total length D"
        " and n - 1 full recharges; with no airspace limit it never waits for the chain behind it,"
        " so the makespan is exactly D/v + (n - 1) t_c.",
        "",
        "## One drone airborne (K = 1)",
        "",
        f"{len(differ)} of {len(ceil)} drones (hops rule ceil) take longer than Eq. 3; the excess is"
        f" at most {k1.max():.3f} h ({worst['model']}, n = {int(worst['hops'])}), mean"
        f" {k1.mean():.3f} h. Eq. 3 is exact when t_c >= (n - 1) f (all n - 1 follower flights of a"
        " step fit into the lead's charge) - this separates the two groups exactly:"
        f" {'yes' if regime else 'no'}. With n (n + 1) / 2 flights sharing one airspace, many short"
        " hops and short charges serialise the flights: before the lead's (k + 1)-th departure"
        " k + k (k + 1) / 2 flights must have flown.",
        "",
        f"The lower bound L_(k+1) = max(L_k + f + t_c, (k + k(k+1)/2) f) is attained by the"
        f" simulated schedule in {at_bound} of {len(table)} cases (both hop rules); where it is not,"
        " the airspace is saturated, flights start on a grid of f and a charged lead waits for a"
        " follower's flight to end.",
        "",
        "Excess over Eq. 3 with K = 1 by chain length:",
        "",
        grid.pivot_table(index="distance_km", columns="drone_id", values="k1_minus_eq3_h").round(3).to_markdown()
        if _has_tabulate() else grid.to_string(index=False),
        "",
        "## Real sun: 100 km in northern Norway in March",
        "",
        f"Site {NORWAY[0]} N, {NORWAY[1]} E, clear sky (Ineichen, pvlib Linke turbidity), flat 100 cm2"
        f" panel of cell 25, start at dawn {dawn:%Y-%m-%d %H:%M} UTC; clear-sky daily energy"
        f" {daily:.2f} Wh (vs {power * 24:.1f} Wh under endless sunshine).",
        "",
        f"Fastest design: drone {int(best['drone_id'])} {best['model']} with {int(best['hops'])} drones,"
        f" {best['real_sun_tjt_h']:.1f} h (simulated: {best_sim.makespan_h:.1f} h; Eq. 3 under endless"
        f" sunshine {best['eq3_h']:.1f} h, rank {int(best['rank_eq3'])} there).",
        "",
        norway.head(5)[["rank_real_sun", "drone_id", "model", "hops", "eq3_h", "real_sun_tjt_h", "rank_eq3"]]
        .to_string(index=False, float_format=lambda v: f"{v:.2f}"),
        "",
    ]
    write_text(out / "findings.md", "\n".join(lines))
    return out


def _has_tabulate():
    try:
        import tabulate  # noqa: F401
    except ImportError:
        return False
    return True


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description="Simulated chain building vs Eq. 3 of the selection paper.")
    parser.add_argument("--out", help="output folder (default studies/output/eq3_check/)")
    parser.add_argument("--small", action="store_true", help="quick subset")
    ns = parser.parse_args()
    print(main(ns.out, ns.small))
